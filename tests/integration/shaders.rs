//! The WGSL as the app gets it, composed with naga_oil and validated by naga,
//! so that a shader error fails `cargo test` and not just the example.
//!
//! The shaders are Bevy's embedded shader assets and the crate's, loaded by
//! an `App` with the real plugins and no GPU backend (nothing read from
//! cargo's folders), and composed the way Bevy's shader cache composes them
//! (each module with its own shader defs). They are validated with the
//! capabilities of the adapter the tests run on (Mesa's lavapipe in CI), as
//! the device would validate them.
//!
//! Three levels: the crate's own modules alone, for every def that changes
//! them; the whole material shader composed with Bevy's modules, for every
//! variant `PhongMaterialKey` and the mesh can produce; and the layout of the
//! WGSL structs against the Rust `ShaderType`s that fill them.

use std::{collections::HashMap, sync::OnceLock};

use bevy::{
    app::PluginsState,
    log::LogPlugin,
    math::{UVec2, UVec3, UVec4, Vec3, Vec4},
    prelude::*,
    render::{
        RenderPlugin,
        render_resource::encase::{StorageBuffer, UniformBuffer},
        settings::WgpuSettings,
    },
    shader::{Shader, ShaderDefVal},
    window::ExitCondition,
    winit::WinitPlugin,
};
use bevy_phong::{
    ColorControl, ColorMode, DebugView, PHONG_FRAGMENT_SHADER_PATH, PHONG_VERTEX_SHADER_PATH,
    PhongBlend, PhongInterpolation, PhongMaterial, PhongMaterialKey, PhongPlugin, PhongSceneKey,
    PhongShading, PinnedShading, ShadingMode, SpecularModel, VertexColorMode, ViewerModel,
    render::SHADER_IMPORT_PATHS,
    tools::gpu::{
        self, CASTER_TABLE_OFFSET, GpuPhongLight, GpuPhongLights, GpuPhongMaterial,
        GpuPhongPackedPalette, GpuPhongPalette, LIGHT_BYTES, LIGHT_SHADOW_OFFSET,
        LIGHTS_HEADER_BYTES,
    },
};
use naga::valid::Capabilities;
use naga_oil::compose::{
    ComposableModuleDescriptor, Composer, NagaModuleDescriptor, ShaderDefValue,
};

/// The shaders an app with the plugin loads, by import path, and the
/// material's two stages.
struct AppShaders {
    modules: HashMap<String, Shader>,
    vertex: Shader,
    fragment: Shader,
}

/// Loaded once for every test of this module.
fn app_shaders() -> &'static AppShaders {
    static SHADERS: OnceLock<AppShaders> = OnceLock::new();
    SHADERS.get_or_init(load_app_shaders)
}

/// Runs an app with `DefaultPlugins` (no window, no GPU backend) and
/// [`PhongPlugin`] until every shader it asked for is loaded.
fn load_app_shaders() -> AppShaders {
    let mut app = App::new();
    app.add_plugins((
        DefaultPlugins
            .set(WindowPlugin {
                primary_window: None,
                exit_condition: ExitCondition::DontExit,
                close_when_requested: false,
                ..default()
            })
            .set(RenderPlugin {
                render_creation: WgpuSettings {
                    backends: None,
                    ..default()
                }
                .into(),
                ..default()
            })
            .disable::<WinitPlugin>()
            .disable::<LogPlugin>(),
        PhongPlugin::default(),
    ));
    while app.plugins_state() == PluginsState::Adding {
        bevy::tasks::tick_global_task_pools_on_main_thread();
    }
    app.finish();
    app.cleanup();
    let [vertex, fragment]: [Handle<Shader>; 2] =
        [PHONG_VERTEX_SHADER_PATH, PHONG_FRAGMENT_SHADER_PATH]
            .map(|path| app.world().resource::<AssetServer>().load(path));
    // The libraries' loads started when the plugins were built; wait until
    // the material is loaded and the number of shaders stops growing.
    let (mut count, mut steady) = (0, 0);
    for _ in 0..5000 {
        app.update();
        let server = app.world().resource::<AssetServer>();
        let loaded = server.is_loaded(&vertex) && server.is_loaded(&fragment);
        let now = app.world().resource::<Assets<Shader>>().len();
        steady = if loaded && now == count {
            steady + 1
        } else {
            0
        };
        count = now;
        if steady == 50 {
            break;
        }
    }
    assert_eq!(steady, 50, "the app's shaders did not finish loading");
    let shaders = app.world().resource::<Assets<Shader>>();
    let modules = shaders
        .iter()
        .filter_map(|(_, shader)| match &shader.import_path {
            bevy::shader::ShaderImport::Custom(path) => Some((path.clone(), shader.clone())),
            bevy::shader::ShaderImport::AssetPath(_) => None,
        })
        .collect();
    AppShaders {
        modules,
        vertex: shaders.get(&vertex).expect("loaded above").clone(),
        fragment: shaders.get(&fragment).expect("loaded above").clone(),
    }
}

/// What the device the tests run on lets a shader use, as wgpu maps its
/// features for naga (and Bevy's shader cache does). `None` where the GPU
/// tests are skipped on purpose.
fn device_capabilities() -> Option<Capabilities> {
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapters = bevy::tasks::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
    match adapters.first() {
        Some(adapter) => Some(wgpu_naga_bridge::features_to_naga_capabilities(
            adapter.features(),
            adapter.get_downlevel_capabilities().flags,
        )),
        None => {
            crate::common::skip_gpu_check(
                "a shader validation",
                bevy_phong_scanline::headless::NO_ADAPTER_HELP,
            );
            None
        }
    }
}

/// Adds `import` and, first, everything it imports, as Bevy's shader cache
/// does (each module with the shader defs it was loaded with).
fn add_with_imports(composer: &mut Composer, shaders: &AppShaders, import: &str) {
    if composer.contains_module(import) {
        return;
    }
    let shader = shaders
        .modules
        .get(import)
        .unwrap_or_else(|| panic!("no WGSL module `{import}` among the app's shaders"));
    for dependency in &shader.imports {
        add_with_imports(composer, shaders, &dependency.module_name());
    }
    if let Err(e) = composer.add_composable_module(ComposableModuleDescriptor::from(shader)) {
        panic!("{import}: {}", e.emit_to_string(composer));
    }
}

fn def_values(names: &[String], values: &[(&str, u32)]) -> HashMap<String, ShaderDefValue> {
    names
        .iter()
        .map(|n| (n.clone(), ShaderDefValue::Bool(true)))
        .chain(
            values
                .iter()
                .map(|(n, v)| (n.to_string(), ShaderDefValue::UInt(*v))),
        )
        .collect()
}

/// A naga_oil composer of the app's modules for one device's capabilities,
/// kept across the compositions of a test as Bevy's shader cache keeps its
/// one composer: each module is added once, and naga_oil builds an imported
/// module once for each set of the defs it reads, instead of a new composer
/// parsing all of Bevy's modules again for every variant.
struct ShaderComposer<'a> {
    shaders: &'a AppShaders,
    composer: Composer,
    capabilities: Capabilities,
}

impl<'a> ShaderComposer<'a> {
    fn new(shaders: &'a AppShaders, capabilities: Capabilities) -> Self {
        Self {
            shaders,
            composer: Composer::default().with_capabilities(capabilities),
            capabilities,
        }
    }

    /// `source` composed against the app's modules with `defs`, and
    /// validated with the composer's capabilities.
    fn compose_and_validate(
        &mut self,
        source: &str,
        file: &str,
        defs: HashMap<String, ShaderDefValue>,
    ) -> naga::Module {
        let (_, imports, _) = naga_oil::compose::get_preprocessor_data(source);
        for import in imports {
            // An import names a module, or an item in one.
            let mut path = import.import.as_str();
            while !self.shaders.modules.contains_key(path) {
                path = &path[..path
                    .rfind("::")
                    .unwrap_or_else(|| panic!("no module for {path}"))];
            }
            add_with_imports(&mut self.composer, self.shaders, path);
        }
        let module = self
            .composer
            .make_naga_module(NagaModuleDescriptor {
                source,
                file_path: file,
                shader_defs: defs.clone(),
                ..Default::default()
            })
            .unwrap_or_else(|e| {
                panic!("{file} with {defs:?}: {}", e.emit_to_string(&self.composer))
            });
        let info =
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), self.capabilities)
                .validate(&module)
                .unwrap_or_else(|e| panic!("{file} with {defs:?} does not validate: {e:?}"));
        // What a browser's WebGPU gets: wgpu writes the module back as WGSL.
        let wgsl =
            naga::back::wgsl::write_string(&module, &info, naga::back::wgsl::WriterFlags::empty())
                .unwrap_or_else(|e| panic!("{file} with {defs:?}: no WGSL written: {e}"));
        if let Some(literal) = out_of_range_f32_literal(&wgsl) {
            panic!(
                "{file} with {defs:?}: the WGSL written for the browser has the f32 literal \
                 {literal}, beyond f32's range (Chromium refuses the module)"
            );
        }
        module
    }
}

/// The first `f`-suffixed literal in `wgsl` whose decimal value is beyond
/// f32's largest finite value, which WGSL compilers refuse ("value cannot be
/// represented as 'f32'"). naga writes f32::MAX as
/// `340282350000000000000000000000000000000f`, the shortest decimal that
/// rounds to it, which is larger than it: a shader must not write f32::MAX
/// as a literal. Read with Rust's own f64 parser, not naga's.
fn out_of_range_f32_literal(wgsl: &str) -> Option<&str> {
    let bytes = wgsl.as_bytes();
    let is_word = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let mut i = 0;
    while i < bytes.len() {
        let starts_number = bytes[i].is_ascii_digit() && (i == 0 || !is_word(bytes[i - 1]));
        if !starts_number {
            i += 1;
            continue;
        }
        let start = i;
        while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
            i += 1;
        }
        if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
            i += 1;
            if i < bytes.len() && (bytes[i] == b'+' || bytes[i] == b'-') {
                i += 1;
            }
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
        }
        let number = &wgsl[start..i];
        if i < bytes.len() && bytes[i] == b'f' {
            let value: f64 = number.parse().expect("a decimal literal");
            if value > f64::from(f32::MAX) {
                return Some(number);
            }
        }
        while i < bytes.len() && is_word(bytes[i]) {
            i += 1;
        }
    }
    None
}

#[test]
fn the_browser_literal_check_finds_f32_max_as_naga_writes_it() {
    // 3.4028235e38 > 3.4028234663852886e38 = f32::MAX; 3.4028234e38 is
    // below it; an identifier's digits, an integer or an f64 are no f32
    // literal.
    assert_eq!(
        out_of_range_f32_literal("let a = x <= 340282350000000000000000000000000000000f;"),
        Some("340282350000000000000000000000000000000")
    );
    assert_eq!(
        out_of_range_f32_literal("let b = vec4(3.4028235e38f);"),
        Some("3.4028235e38")
    );
    assert_eq!(
        out_of_range_f32_literal("let c = 3.4028234e38f + 1f;"),
        None
    );
    assert_eq!(
        out_of_range_f32_literal("let x1e39f = 5u; let d = 4e39; let e = 0.5f;"),
        None
    );
}

/// The default material's key (opaque, its vertex colours used, nothing
/// pinned, the default scene) with every map, the alpha mask and face
/// normals on where `all_maps`: what the variants below vary from, so that
/// a new key field has one default here.
fn key_with_maps(all_maps: bool) -> PhongMaterialKey {
    PhongMaterialKey {
        textured: all_maps,
        normal_mapped: all_maps,
        emissive_textured: all_maps,
        specular_textured: all_maps,
        occlusion_textured: all_maps,
        metallic_roughness_textured: all_maps,
        alpha_mask: all_maps,
        flat_vertex_normals: all_maps,
        ..PhongMaterial::default().key()
    }
}

/// The keys the material can have: every shading mode, interpolation and
/// specular model, with and without double-siding, each with no map, the
/// diffuse texture alone, each other map alone, and every map with alpha
/// masking (every def appears with every other it can meet in a branch of
/// the shader).
fn all_keys() -> Vec<PhongMaterialKey> {
    // The scene's settings, two-sided (a key of the double-sided materials).
    let scene = |interpolation, color_mode, debug_view| {
        PhongSceneKey::new(
            PhongShading {
                override_mode: None,
                interpolation,
                color_mode,
                debug_view,
                ..default()
            },
            true,
        )
    };
    // (diffuse, normal, emissive, specular, occlusion, alpha mask,
    // metallic-roughness); the occlusion map alone on the second UV set
    // (where the mesh has one), with every map on the first; the
    // metallic-roughness texture alone and with the diffuse texture (which
    // the vertex stage then samples too).
    let maps = [
        (false, false, false, false, false, false, false),
        (true, false, false, false, false, false, false),
        (false, true, false, false, false, false, false),
        (false, false, true, false, false, false, false),
        (false, false, false, true, false, false, false),
        (false, false, false, false, true, false, false),
        (false, false, false, false, false, false, true),
        (true, false, false, false, false, false, true),
        (true, true, true, true, true, true, true),
    ];
    let mut keys = Vec::new();
    for specular_model in [SpecularModel::Phong, SpecularModel::Blinn] {
        for double_sided in [false, true] {
            for (
                textured,
                normal_mapped,
                emissive_textured,
                specular_textured,
                occlusion_textured,
                alpha_mask,
                metallic_roughness_textured,
            ) in maps
            {
                for shading in ShadingMode::ALL {
                    for interpolation in [
                        PhongInterpolation::ScreenLinear,
                        PhongInterpolation::Perspective,
                    ] {
                        keys.push(PhongMaterialKey {
                            specular_model,
                            double_sided,
                            textured,
                            normal_mapped,
                            emissive_textured,
                            specular_textured,
                            occlusion_textured,
                            occlusion_uv_b: occlusion_textured && !textured,
                            metallic_roughness_textured,
                            alpha_mask,
                            own_shading: shading,
                            flat_vertex_normals: specular_model == SpecularModel::Blinn,
                            scene: scene(interpolation, ColorMode::Rgba, DebugView::Off),
                            ..key_with_maps(false)
                        });
                    }
                }
            }
        }
    }
    // Colour-index mode: each shading mode and interpolation, with no map
    // and with every map (which it ignores), one- and two-sided.
    for double_sided in [false, true] {
        for all_maps in [false, true] {
            for shading in ShadingMode::ALL {
                for interpolation in [
                    PhongInterpolation::ScreenLinear,
                    PhongInterpolation::Perspective,
                ] {
                    keys.push(PhongMaterialKey {
                        specular_model: SpecularModel::Blinn,
                        double_sided,
                        own_shading: shading,
                        scene: scene(interpolation, ColorMode::Index, DebugView::Off),
                        ..key_with_maps(all_maps)
                    });
                }
            }
        }
    }
    // Each debug view in each shading mode, with no map and with every map
    // (the normals view applies the normal map), two-sided.
    for view in DebugView::ALL.into_iter().skip(1) {
        for all_maps in [false, true] {
            for shading in ShadingMode::ALL {
                keys.push(PhongMaterialKey {
                    specular_model: SpecularModel::Phong,
                    double_sided: true,
                    own_shading: shading,
                    scene: scene(PhongInterpolation::ScreenLinear, ColorMode::Rgba, view),
                    ..key_with_maps(all_maps)
                });
            }
        }
    }
    // A pinned viewer (local or infinite) in each shading mode, with no map
    // and with every map, in RGBA and colour-index mode and a debug view.
    for viewer in [ViewerModel::Local, ViewerModel::Infinite] {
        for all_maps in [false, true] {
            for shading in ShadingMode::ALL {
                for (color_mode, debug_view) in [
                    (ColorMode::Rgba, DebugView::Off),
                    (ColorMode::Index, DebugView::Off),
                    (ColorMode::Rgba, DebugView::Specular),
                ] {
                    keys.push(PhongMaterialKey {
                        specular_model: SpecularModel::Phong,
                        double_sided: true,
                        own_shading: shading,
                        pinned: PinnedShading {
                            viewer: Some(viewer),
                            ..default()
                        },
                        scene: scene(PhongInterpolation::Perspective, color_mode, debug_view),
                        ..key_with_maps(all_maps)
                    });
                }
            }
        }
    }
    // Shadows (PHONG_SHADOWS, and the vertex modes' PHONG_SHADOW_SLOTS): every
    // shading mode and interpolation, one- and two-sided, with no map and
    // with every map, flat per pixel and per vertex; and colour-index mode
    // and the visibility view in each mode.
    for double_sided in [false, true] {
        for all_maps in [false, true] {
            for shading in ShadingMode::ALL {
                for interpolation in [
                    PhongInterpolation::ScreenLinear,
                    PhongInterpolation::Perspective,
                ] {
                    for (color_mode, debug_view) in [
                        (ColorMode::Rgba, DebugView::Off),
                        (ColorMode::Index, DebugView::Off),
                        (ColorMode::Rgba, DebugView::Visibility),
                    ] {
                        let key = PhongMaterialKey {
                            specular_model: SpecularModel::Phong,
                            double_sided,
                            own_shading: shading,
                            scene: scene(interpolation, color_mode, debug_view).with_shadows(true),
                            ..key_with_maps(all_maps)
                        };
                        keys.push(key);
                        // Every map but the metallic-roughness texture (with
                        // it, flat shading is per pixel): flat per vertex
                        // with maps.
                        if all_maps {
                            keys.push(PhongMaterialKey {
                                metallic_roughness_textured: false,
                                ..key
                            });
                        }
                    }
                }
            }
        }
    }
    // OpenGL's colour material: each mode that replaces a colour, in each
    // shading mode, with no map and with every map, with and without
    // shadows (double-sided Blinn: the vertex-coloured mesh's variant below).
    for mode in VertexColorMode::ALL.into_iter().filter(|m| m.replaces()) {
        for all_maps in [false, true] {
            for shading in ShadingMode::ALL {
                for shadows in [false, true] {
                    keys.push(PhongMaterialKey {
                        specular_model: SpecularModel::Blinn,
                        double_sided: true,
                        own_shading: shading,
                        vertex_color_mode: mode,
                        scene: scene(
                            PhongInterpolation::ScreenLinear,
                            ColorMode::Rgba,
                            DebugView::Off,
                        )
                        .with_shadows(shadows),
                        ..key_with_maps(all_maps)
                    });
                }
            }
        }
    }
    // The colour control (PHONG_COLOR_SINGLE, PHONG_COLOR_SEPARATE_SPECULAR,
    // and the vertex modes' PHONG_FOLD_EMISSIVE, PHONG_FOLD_SPECULAR): each
    // rule in each shading mode, the diffuse texture alone, with emissive and
    // specular maps, with an occlusion map (its ambient part sent apart),
    // with every map and every map but the metallic-roughness texture (flat
    // per vertex), with and without shadows; pinned by the material for
    // single colour, the scene's for separate specular.
    for control in [
        ColorControl::SingleColor,
        ColorControl::SeparateSpecularColor,
    ] {
        for (emissive, specular, occlusion, all) in [
            (false, false, false, false),
            (true, true, false, false),
            (false, false, true, false),
            (true, true, true, true),
        ] {
            for metallic_roughness in [false, true] {
                if metallic_roughness && !all {
                    continue;
                }
                for shading in ShadingMode::ALL {
                    for shadows in [false, true] {
                        let pinned = control == ColorControl::SingleColor;
                        let scene = scene(
                            PhongInterpolation::ScreenLinear,
                            ColorMode::Rgba,
                            DebugView::Off,
                        )
                        .with_shadows(shadows)
                        .with_color_control(if pinned {
                            ColorControl::AmbientDiffuse
                        } else {
                            control
                        });
                        keys.push(PhongMaterialKey {
                            specular_model: SpecularModel::Phong,
                            double_sided: true,
                            own_shading: shading,
                            textured: true,
                            emissive_textured: emissive,
                            specular_textured: specular,
                            occlusion_textured: occlusion,
                            metallic_roughness_textured: metallic_roughness,
                            pinned: PinnedShading {
                                color_control: pinned.then_some(control),
                                ..default()
                            },
                            scene,
                            ..key_with_maps(all)
                        });
                    }
                }
            }
        }
    }
    // A back material (PHONG_BACK_MATERIAL, two-sided double-sided keys):
    // each shading mode, with no map, every map and every map but the
    // metallic-roughness texture (flat per vertex), in RGBA, colour-index
    // mode and a debug view, with and without shadows.
    for all_maps in [false, true] {
        for metallic_roughness in [false, true] {
            if metallic_roughness && !all_maps {
                continue;
            }
            for shading in ShadingMode::ALL {
                for (color_mode, debug_view) in [
                    (ColorMode::Rgba, DebugView::Off),
                    (ColorMode::Index, DebugView::Off),
                    (ColorMode::Rgba, DebugView::Specular),
                ] {
                    for shadows in [false, true] {
                        keys.push(PhongMaterialKey {
                            specular_model: SpecularModel::Phong,
                            double_sided: true,
                            own_shading: shading,
                            back_material: true,
                            metallic_roughness_textured: metallic_roughness,
                            scene: scene(PhongInterpolation::ScreenLinear, color_mode, debug_view)
                                .with_shadows(shadows),
                            ..key_with_maps(all_maps)
                        });
                    }
                }
            }
        }
    }
    // Each way of blending, on the double-sided keys with every map in RGBA
    // and the picture, screen-linear, each mode (not masked: a material has
    // one alpha mode; the blending is the fragment stage's last line, which
    // meets no other def).
    let with_every_map: Vec<PhongMaterialKey> = keys
        .iter()
        .filter(|k| {
            k.textured
                && k.alpha_mask
                && k.double_sided
                && !k.color_index()
                && k.debug_view() == DebugView::Off
                && k.interpolation() == PhongInterpolation::ScreenLinear
                && !k.shadows()
        })
        .copied()
        .collect();
    for key in with_every_map {
        for blend in [
            PhongBlend::Alpha,
            PhongBlend::Premultiplied,
            PhongBlend::Add,
            PhongBlend::Multiply,
        ] {
            keys.push(PhongMaterialKey {
                alpha_mask: false,
                blend: Some(blend),
                ..key
            });
        }
    }
    keys
}

/// The key's boolean shader defs by name, and its valued ones (the debug
/// view's number) with their values.
fn key_defs(key: &PhongMaterialKey) -> (Vec<String>, Vec<(&'static str, u32)>) {
    let mut valued = Vec::new();
    let bools = key
        .shader_defs()
        .into_iter()
        .filter_map(|d| match d {
            ShaderDefVal::Bool(name, _) => Some(name),
            ShaderDefVal::UInt(name, value) if name == "PHONG_DEBUG_VIEW" => {
                valued.push(("PHONG_DEBUG_VIEW", value));
                None
            }
            other => panic!("unexpected def {other:?}"),
        })
        .collect();
    (bools, valued)
}

fn names(defs: Vec<ShaderDefVal>) -> Vec<String> {
    defs.into_iter()
        .map(|d| match d {
            ShaderDefVal::Bool(name, _) => name,
            other => panic!("unexpected def {other:?}"),
        })
        .collect()
}

/// An entry point that exercises the crate's modules alone.
const CRATE_ENTRY: &str = r#"
#import bevy_phong::shading
#import bevy_phong::shadows::no_shadows
#import bevy_phong::lighting::{light_arrival, light_contribution, clamped_pow}
#import bevy_phong::bindings::lights

@fragment
fn fragment(@location(0) p: vec3<f32>, @location(1) n: vec3<f32>, @builtin(front_facing) f: bool) -> @location(0) vec4<f32> {
    let r = shading::reflectivities(vec3(1.0));
    var site = no_shadows();
    let c = shading::shade(r, p, n, f, shading::viewer(vec3(0.0, 5.0, 5.0), vec3(0.0, 0.0, 1.0)), &site, 1.0);
    let light = lights.lights[0];
    let one = light_contribution(light, light_arrival(light, p), normalize(n), vec3(0.0, 1.0, 0.0), clamped_pow(0.5, 2.0));
    return shading::encode_output(c + one.diffuse * 0.0);
}

@vertex
fn vertex(@location(0) p: vec3<f32>, @location(1) n: vec3<f32>) -> @builtin(position) vec4<f32> {
    // The equation in the vertex stage too (Gouraud shading needs it there).
    var site = no_shadows();
    let c = shading::shade(shading::reflectivities(vec3(1.0)), p, n, true, vec4(0.0, 0.0, 0.0, 1.0), &site, 1.0);
    return vec4(p + c * 0.0, 1.0);
}
"#;

#[test]
fn crate_modules_compose_and_validate_for_every_key() {
    let Some(capabilities) = device_capabilities() else {
        return;
    };
    let shaders = app_shaders();
    let mut composer = ShaderComposer::new(shaders, capabilities);
    for key in all_keys() {
        let (names, mut values) = key_defs(&key);
        values.push(("MATERIAL_BIND_GROUP", 3));
        // Shadows import Bevy's view bindings, which need the mesh
        // pipeline's defs.
        values.extend(MESH_PIPELINE_VALUES);
        let module = composer.compose_and_validate(
            CRATE_ENTRY,
            "crate_entry.wgsl",
            def_values(&names, &values),
        );
        assert_eq!(module.entry_points.len(), 2);
    }
}

#[test]
fn the_documented_import_paths_are_the_crate_modules() {
    // What the app loaded under `bevy_phong::`, against the list in the docs.
    let mut loaded: Vec<&str> = app_shaders()
        .modules
        .keys()
        .map(String::as_str)
        .filter(|path| path.starts_with("bevy_phong::"))
        .collect();
    loaded.sort();
    let mut documented = SHADER_IMPORT_PATHS.to_vec();
    documented.sort();
    assert_eq!(loaded, documented);
}

#[test]
fn blinn_def_changes_the_shader() {
    // The specular model is chosen by specialization: the two variants differ.
    let Some(capabilities) = device_capabilities() else {
        return;
    };
    let shaders = app_shaders();
    let mut composer = ShaderComposer::new(shaders, capabilities);
    let group = [("MATERIAL_BIND_GROUP", 3)];
    let phong = composer.compose_and_validate(CRATE_ENTRY, "e.wgsl", def_values(&[], &group));
    let blinn = composer.compose_and_validate(
        CRATE_ENTRY,
        "e.wgsl",
        def_values(&["PHONG_SPECULAR_BLINN".into()], &group),
    );
    assert_ne!(
        format!("{:?}", phong.functions),
        format!("{:?}", blinn.functions)
    );
}

/// The valued defs Bevy's mesh pipeline passes; the defs Bevy's modules
/// carry themselves (e.g. `MAX_RECT_LIGHTS`) come with them.
const MESH_PIPELINE_VALUES: [(&str, u32); 4] = [
    ("MATERIAL_BIND_GROUP", 3),
    ("MAX_DIRECTIONAL_LIGHTS", 10),
    ("MAX_CASCADES_PER_LIGHT", 4),
    ("AVAILABLE_STORAGE_BUFFER_BINDINGS", 8),
];

#[test]
fn material_shader_composes_with_bevy_modules_for_every_variant() {
    let Some(capabilities) = device_capabilities() else {
        return;
    };
    let shaders = app_shaders();
    let mut composer = ShaderComposer::new(shaders, capabilities);
    // The mesh attribute variants Bevy's mesh pipeline sets, with and without
    // UVs and normals, and skinning.
    let mesh_variants: [&[&str]; 7] = [
        &["VERTEX_POSITIONS", "VERTEX_NORMALS", "VERTEX_UVS_A"],
        &["VERTEX_POSITIONS", "VERTEX_NORMALS"],
        &["VERTEX_POSITIONS"],
        &[
            "VERTEX_POSITIONS",
            "VERTEX_NORMALS",
            "VERTEX_UVS_A",
            "SKINNED",
        ],
        &[
            "VERTEX_POSITIONS",
            "VERTEX_NORMALS",
            "VERTEX_UVS_A",
            "VERTEX_TANGENTS",
            // A view with Bevy's `DistanceFog`.
            "DISTANCE_FOG",
        ],
        // Vertex colours (Bevy's `VERTEX_COLORS`: `Vertex::color`), and a
        // second UV set (`VERTEX_UVS_B`: `Vertex::uv_b`).
        &[
            "VERTEX_POSITIONS",
            "VERTEX_NORMALS",
            "VERTEX_UVS_A",
            "VERTEX_UVS_B",
            "VERTEX_COLORS",
        ],
        // Morph targets on a skinned mesh with tangents (Bevy's
        // `MORPH_TARGETS`: `bevy_pbr::morph` and `Vertex::index`).
        &[
            "VERTEX_POSITIONS",
            "VERTEX_NORMALS",
            "VERTEX_UVS_A",
            "VERTEX_TANGENTS",
            "SKINNED",
            "MORPH_TARGETS",
        ],
    ];
    for key in all_keys() {
        for (m, mesh) in mesh_variants.iter().enumerate() {
            // The vertex colours' and morph targets' variants (the last two)
            // on the double-sided Blinn keys (every mode and path of the
            // RGBA picture, where alone they apply), to keep the test's time.
            if m >= 5 && !(key.double_sided && key.specular_model == SpecularModel::Blinn) {
                continue;
            }
            let (mut names, mut values) = key_defs(&key);
            values.extend(MESH_PIPELINE_VALUES);
            names.extend(mesh.iter().map(|s| s.to_string()));
            // As `PhongMaterial::specialize` adds them for this mesh.
            names.extend(super::shaders::names(key.mesh_shader_defs(
                mesh.contains(&"VERTEX_TANGENTS"),
                mesh.contains(&"VERTEX_COLORS"),
                mesh.contains(&"VERTEX_UVS_A") && mesh.contains(&"VERTEX_UVS_B"),
            )));
            // Each stage with its defs: the vertex stage's get
            // PHONG_VERTEX_STAGE, as `PhongMaterial::specialize` adds it.
            for (shader, stage) in [
                (&shaders.vertex, naga::ShaderStage::Vertex),
                (&shaders.fragment, naga::ShaderStage::Fragment),
            ] {
                let mut names = names.clone();
                if stage == naga::ShaderStage::Vertex {
                    names.push("PHONG_VERTEX_STAGE".into());
                }
                let module = composer.compose_and_validate(
                    shader.source.as_str(),
                    &shader.path,
                    def_values(&names, &values),
                );
                let stages: Vec<_> = module.entry_points.iter().map(|e| e.stage).collect();
                assert_eq!(stages, [stage]);
            }
        }
    }
}

/// The locations the vertex stage writes (its outputs but the position).
fn vertex_output_locations(module: &naga::Module) -> Vec<u32> {
    let vertex = &module.entry_points[0].function;
    let result = vertex.result.as_ref().expect("the vertex stage returns");
    let naga::TypeInner::Struct { members, .. } = &module.types[result.ty].inner else {
        panic!("the vertex stage returns a struct");
    };
    let mut locations: Vec<u32> = members
        .iter()
        .filter_map(|m| match m.binding {
            Some(naga::Binding::Location { location, .. }) => Some(location),
            _ => None,
        })
        .collect();
    locations.sort_unstable();
    locations
}

#[test]
fn the_vertex_stage_sends_only_what_the_fragment_stage_reads() {
    let Some(capabilities) = device_capabilities() else {
        return;
    };
    let shaders = app_shaders();
    let mut composer = ShaderComposer::new(shaders, capabilities);
    let base = PhongMaterial::default()
        .with_shading(ShadingMode::Gouraud)
        .key();
    let mut outputs = |key: PhongMaterialKey, fog: bool| {
        let (mut names, mut values) = key_defs(&key);
        values.extend(MESH_PIPELINE_VALUES);
        names.extend(["VERTEX_POSITIONS", "VERTEX_NORMALS"].map(String::from));
        if fog {
            names.push("DISTANCE_FOG".into());
        }
        names.push("PHONG_VERTEX_STAGE".into());
        let module = composer.compose_and_validate(
            shaders.vertex.source.as_str(),
            &shaders.vertex.path,
            def_values(&names, &values),
        );
        vertex_output_locations(&module)
    };
    // Locations (see `PhongVertexOutput`): 0 world position, 1 world normal,
    // 3 front colour, 4 back colour, 7 flat position, 8 clip w.
    // Gouraud, one-sided, no fog: the front colour and w, nothing else.
    assert_eq!(outputs(base, false), [3, 8]);
    // Two-sided: the back colour too; with fog, the world position.
    let two_sided = PhongMaterialKey {
        double_sided: true,
        ..base
    }
    .in_scene(PhongSceneKey::new(PhongShading::default(), true));
    assert_eq!(outputs(two_sided, false), [3, 4, 8]);
    assert_eq!(outputs(base, true), [0, 3, 8]);
    // Flat: the position (for the face normal) and the provoking vertex's.
    let flat = PhongMaterialKey {
        own_shading: ShadingMode::Flat,
        ..base
    };
    assert_eq!(outputs(flat, false), [0, 7, 8]);
    // Flat per vertex: the provoking vertex's colour (and w, unread).
    let flat_per_vertex = PhongMaterialKey {
        flat_vertex_normals: true,
        ..flat
    };
    assert_eq!(outputs(flat_per_vertex, false), [3, 8]);
    // Phong: the position and the normal.
    let phong = PhongMaterialKey {
        own_shading: ShadingMode::Phong,
        ..base
    };
    assert_eq!(outputs(phong, false), [0, 1, 8]);
}

/// Uses each struct the crate's buffers fill, so that naga lays them out.
const LAYOUT_ENTRY: &str = r#"
#import bevy_phong::types::{PhongLights, PhongMaterial, PhongPalette}

@group(0) @binding(0) var<storage, read> lights: PhongLights;
@group(0) @binding(1) var<uniform> material: PhongMaterial;
@group(0) @binding(2) var<storage, read> palette: PhongPalette;

@fragment
fn fragment() -> @location(0) vec4<f32> {
    return vec4(lights.lights[0].position + material.linear_ambient + vec3<f32>(palette.colors[0].rgb), lights.ambient.x);
}
"#;

/// The members of the crate's WGSL struct `name` as naga laid it out:
/// `(member, byte offset)`, and the struct's size.
fn wgsl_layout(module: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
    let decorated = Composer::decorated_name(Some("bevy_phong::types"), name);
    let ty = module
        .types
        .iter()
        .find(|(_, ty)| ty.name.as_deref() == Some(decorated.as_str()))
        .unwrap_or_else(|| panic!("no struct {name} in the composed module"))
        .1;
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("{name} is not a struct");
    };
    let members = members
        .iter()
        .map(|m| (m.name.clone().unwrap(), m.offset))
        .collect();
    (members, *span)
}

/// The 32-bit words of `bytes` from `offset`.
fn words_at(bytes: &[u8], offset: u32, count: usize) -> Vec<u32> {
    (0..count)
        .map(|i| {
            let at = offset as usize + 4 * i;
            u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap())
        })
        .collect()
}

fn f(values: &[f32]) -> Vec<u32> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// Checks that every member of the WGSL struct `name` holds, at the offset
/// naga gives it, the words `expected` lists for it: the Rust type wrote
/// them there. Each Rust field has a value no other field has, so a field
/// moved on either side puts another's value (or padding) at that offset.
fn assert_layout(module: &naga::Module, name: &str, bytes: &[u8], expected: &[(&str, Vec<u32>)]) {
    let (members, _) = wgsl_layout(module, name);
    let names: Vec<&str> = members.iter().map(|(m, _)| m.as_str()).collect();
    let listed: Vec<&str> = expected.iter().map(|(m, _)| *m).collect();
    assert_eq!(names, listed, "{name}: the WGSL members");
    for ((member, offset), (_, words)) in members.iter().zip(expected) {
        assert_eq!(
            &words_at(bytes, *offset, words.len()),
            words,
            "{name}.{member} at byte {offset}"
        );
    }
}

#[test]
fn wgsl_structs_have_the_layout_of_the_rust_types() {
    let shaders = app_shaders();
    // Layout does not depend on the device: WebGPU's baseline will do.
    let module = ShaderComposer::new(shaders, Capabilities::default()).compose_and_validate(
        LAYOUT_ENTRY,
        "layout.wgsl",
        HashMap::new(),
    );

    // Every field a different value: 1, 2, 3, ... (floats), 100+ (integers).
    let light = GpuPhongLight {
        position: Vec3::new(1.0, 2.0, 3.0),
        kind: 104,
        direction: Vec3::new(5.0, 6.0, 7.0),
        spot_exponent: 8.0,
        ambient: Vec3::new(9.0, 10.0, 11.0),
        spot_cos_cutoff: 12.0,
        diffuse: Vec3::new(13.0, 14.0, 15.0),
        constant: 16.0,
        specular: Vec3::new(17.0, 18.0, 19.0),
        linear: 20.0,
        quadratic: 21.0,
        range: 22.0,
        window_inverse_range: 23.0,
        shadow: 124,
    };
    let light_words = [
        ("position", f(&[1.0, 2.0, 3.0])),
        ("kind", vec![104]),
        ("direction", f(&[5.0, 6.0, 7.0])),
        ("spot_exponent", f(&[8.0])),
        ("ambient", f(&[9.0, 10.0, 11.0])),
        ("spot_cos_cutoff", f(&[12.0])),
        ("diffuse", f(&[13.0, 14.0, 15.0])),
        ("constant", f(&[16.0])),
        ("specular", f(&[17.0, 18.0, 19.0])),
        ("linear", f(&[20.0])),
        ("quadratic", f(&[21.0])),
        ("range", f(&[22.0])),
        ("window_inverse_range", f(&[23.0])),
        ("shadow", vec![124]),
    ];
    let mut buffer = StorageBuffer::new(Vec::<u8>::new());
    buffer.write(&light).unwrap();
    let bytes = buffer.into_inner();
    assert_layout(&module, "PhongLight", &bytes, &light_words);
    let (_, span) = wgsl_layout(&module, "PhongLight");
    assert_eq!(span as usize, bytes.len(), "PhongLight's size");

    let lights = GpuPhongLights {
        ambient: Vec3::new(31.0, 32.0, 33.0),
        count: 134,
        grid_origin: Vec3::new(35.0, 36.0, 37.0),
        grid_inverse_cell_size: 38.0,
        grid_dims: UVec3::new(139, 140, 141),
        flags: 142,
        grid_global_offset: 143,
        grid_global_count: 144,
        grid_global_points: 145,
        grid_global_directionals: 146,
        point_lights: 147,
        directional_lights: 148,
        shadow_slots: UVec2::new(149, 150),
        caster_counts: UVec4::new(151, 152, 153, 154),
        caster_lights: [
            UVec4::new(155, 156, 157, 158),
            UVec4::new(159, 160, 161, 162),
            UVec4::new(163, 164, 165, 166),
            UVec4::new(167, 168, 169, 170),
        ],
        lights: vec![light, GpuPhongLight::default()],
    };
    let mut buffer = StorageBuffer::new(Vec::<u8>::new());
    buffer.write(&lights).unwrap();
    let bytes = buffer.into_inner();
    assert_layout(
        &module,
        "PhongLights",
        &bytes,
        &[
            ("ambient", f(&[31.0, 32.0, 33.0])),
            ("count", vec![134]),
            ("grid_origin", f(&[35.0, 36.0, 37.0])),
            ("grid_inverse_cell_size", f(&[38.0])),
            ("grid_dims", vec![139, 140, 141]),
            ("flags", vec![142]),
            ("grid_global_offset", vec![143]),
            ("grid_global_count", vec![144]),
            ("grid_global_points", vec![145]),
            ("grid_global_directionals", vec![146]),
            ("point_lights", vec![147]),
            ("directional_lights", vec![148]),
            ("shadow_slots", vec![149, 150]),
            ("caster_counts", vec![151, 152, 153, 154]),
            ("caster_lights", (155..=170).collect()),
            // The array starts with the first light's position.
            ("lights", f(&[1.0, 2.0, 3.0])),
        ],
    );
    // Where the render world writes a light's shadow word: the header is
    // 3 x 16 bytes of vec3 + scalar, then 2 + 4 + 2 words (80), the caster
    // table's 4 + 16 words (80 more: 160), a light 96 bytes, its last word
    // at 92: light 1's at 160 + 96 + 92 = 348. The caster table at 80.
    assert_eq!(LIGHTS_HEADER_BYTES, 160);
    assert_eq!(CASTER_TABLE_OFFSET, 80);
    assert_eq!(LIGHT_BYTES, 96);
    assert_eq!(LIGHT_SHADOW_OFFSET, 92);
    let mut two = lights.clone();
    two.lights[1].shadow = 0xabcd_1234;
    let mut buffer = StorageBuffer::new(Vec::<u8>::new());
    buffer.write(&two).unwrap();
    let bytes = buffer.into_inner();
    let at = (LIGHTS_HEADER_BYTES + LIGHT_BYTES + LIGHT_SHADOW_OFFSET) as usize;
    assert_eq!(bytes[at..at + 4], 0xabcd_1234u32.to_le_bytes());

    let material = GpuPhongMaterial {
        linear_ambient: Vec3::new(51.0, 52.0, 53.0),
        shininess: 54.0,
        linear_diffuse: Vec3::new(55.0, 56.0, 57.0),
        linear_specular: Vec3::new(58.0, 59.0, 60.0),
        linear_emissive: Vec3::new(61.0, 62.0, 63.0),
        display_ambient: Vec3::new(64.0, 65.0, 66.0),
        display_diffuse: Vec3::new(67.0, 68.0, 69.0),
        display_specular: Vec3::new(70.0, 71.0, 72.0),
        display_emissive: Vec3::new(73.0, 74.0, 75.0),
        alpha: 76.0,
        alpha_cutoff: 77.0,
        color_indices: Vec3::new(78.0, 79.0, 80.0),
        uv_transform: bevy::math::Mat3::from_cols_array(&[
            81.0, 82.0, 83.0, 84.0, 85.0, 86.0, 87.0, 88.0, 89.0,
        ]),
        occlusion_strength: 90.0,
        base_color: Vec3::new(91.0, 92.0, 93.0),
        metallic: 94.0,
        dielectric_reflectance: Vec3::new(95.0, 96.0, 97.0),
        roughness: 98.0,
        ambient_factor: 99.0,
        back_linear_ambient: Vec3::new(100.0, 101.0, 102.0),
        back_shininess: 103.0,
        back_linear_diffuse: Vec3::new(104.0, 105.0, 106.0),
        back_linear_specular: Vec3::new(107.0, 108.0, 109.0),
        back_linear_emissive: Vec3::new(110.0, 111.0, 112.0),
        back_display_ambient: Vec3::new(113.0, 114.0, 115.0),
        back_display_diffuse: Vec3::new(116.0, 117.0, 118.0),
        back_display_specular: Vec3::new(119.0, 120.0, 121.0),
        back_display_emissive: Vec3::new(122.0, 123.0, 124.0),
        back_color_indices: Vec3::new(125.0, 126.0, 127.0),
    };
    let mut buffer = UniformBuffer::new(Vec::<u8>::new());
    buffer.write(&material).unwrap();
    let bytes = buffer.into_inner();
    assert_layout(
        &module,
        "PhongMaterial",
        &bytes,
        &[
            ("linear_ambient", f(&[51.0, 52.0, 53.0])),
            ("shininess", f(&[54.0])),
            ("linear_diffuse", f(&[55.0, 56.0, 57.0])),
            ("linear_specular", f(&[58.0, 59.0, 60.0])),
            ("linear_emissive", f(&[61.0, 62.0, 63.0])),
            ("display_ambient", f(&[64.0, 65.0, 66.0])),
            ("display_diffuse", f(&[67.0, 68.0, 69.0])),
            ("display_specular", f(&[70.0, 71.0, 72.0])),
            ("display_emissive", f(&[73.0, 74.0, 75.0])),
            ("alpha", f(&[76.0])),
            ("alpha_cutoff", f(&[77.0])),
            ("color_indices", f(&[78.0, 79.0, 80.0])),
            // Its first column (each column is padded to 16 bytes).
            ("uv_transform", f(&[81.0, 82.0, 83.0])),
            ("occlusion_strength", f(&[90.0])),
            ("base_color", f(&[91.0, 92.0, 93.0])),
            ("metallic", f(&[94.0])),
            ("dielectric_reflectance", f(&[95.0, 96.0, 97.0])),
            ("roughness", f(&[98.0])),
            ("ambient_factor", f(&[99.0])),
            ("back_linear_ambient", f(&[100.0, 101.0, 102.0])),
            ("back_shininess", f(&[103.0])),
            ("back_linear_diffuse", f(&[104.0, 105.0, 106.0])),
            ("back_linear_specular", f(&[107.0, 108.0, 109.0])),
            ("back_linear_emissive", f(&[110.0, 111.0, 112.0])),
            ("back_display_ambient", f(&[113.0, 114.0, 115.0])),
            ("back_display_diffuse", f(&[116.0, 117.0, 118.0])),
            ("back_display_specular", f(&[119.0, 120.0, 121.0])),
            ("back_display_emissive", f(&[122.0, 123.0, 124.0])),
            ("back_color_indices", f(&[125.0, 126.0, 127.0])),
        ],
    );
    let (_, span) = wgsl_layout(&module, "PhongMaterial");
    assert_eq!(span as usize, bytes.len(), "PhongMaterial's size");

    // The palette: its count, then the entries (the first one's colour).
    let palette = GpuPhongPalette {
        count: 181,
        colors: vec![Vec4::new(82.0, 83.0, 84.0, 85.0), Vec4::ZERO],
    };
    let mut buffer = StorageBuffer::new(Vec::<u8>::new());
    buffer.write(&palette).unwrap();
    let bytes = buffer.into_inner();
    assert_layout(
        &module,
        "PhongPalette",
        &bytes,
        &[
            ("count", vec![181]),
            ("colors", f(&[82.0, 83.0, 84.0, 85.0])),
        ],
    );
    // The uniform path's packed entries at the same place: four words.
    let packed = GpuPhongPackedPalette {
        count: 181,
        words: vec![bevy::math::UVec4::new(1, 2, 3, 4)],
    };
    let mut buffer = StorageBuffer::new(Vec::<u8>::new());
    buffer.write(&packed).unwrap();
    let bytes = buffer.into_inner();
    assert_layout(
        &module,
        "PhongPalette",
        &bytes,
        &[("count", vec![181]), ("colors", vec![1, 2, 3, 4])],
    );
}

#[test]
fn a_packed_palette_entry_is_its_display_bytes() {
    // Display space, (1, 0.5, 0): bytes 255, round(127.5) = 128, 0 and an
    // opaque alpha, red lowest: 0xff00_80ff. Linear (1, 0.2, 0): 0.2 is
    // 1.055 * 0.2^(1/2.4) - 0.055 = 0.48450 encoded, 123.55, byte 124
    // (0x7c): 0xff00_7cff. Past 1 and below 0: clamped.
    assert_eq!(
        gpu::packed_entry(Vec3::new(1.0, 0.5, 0.0), true),
        0xff00_80ff
    );
    assert_eq!(
        gpu::packed_entry(Vec3::new(1.0, 0.2, 0.0), false),
        0xff00_7cff
    );
    assert_eq!(
        gpu::packed_entry(Vec3::new(3.0, -1.0, 0.0), true),
        0xff00_00ff
    );
    // Entry 5 of a palette is the second vector's second word.
    let colors = [
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::ONE,
    ];
    let palette = GpuPhongPackedPalette::new(&colors, true);
    assert_eq!(palette.count, 6);
    assert_eq!(palette.words.len(), 1023);
    assert_eq!(palette.words[1].y, 0xffff_ffff);
    assert_eq!(palette.words[1].x, 0xff00_0000);
}

#[test]
fn wgsl_constants_are_the_rust_values() {
    // The constants reach the WGSL as shader defs of `bevy_phong::types`.
    let types = &app_shaders().modules["bevy_phong::types"];
    let defs: HashMap<String, u32> = types
        .shader_defs
        .iter()
        .map(|d| match d {
            ShaderDefVal::UInt(name, v) => (name.clone(), *v),
            ShaderDefVal::Bool(name, true) if name == "PHONG_UNIFORM_BUFFERS" => (name.clone(), 1),
            other => panic!("unexpected def {other:?}"),
        })
        .collect();
    use bevy_phong::{reference, render};
    assert_eq!(
        defs.contains_key("PHONG_UNIFORM_BUFFERS"),
        render::UNIFORM_BUFFERS
    );
    for (name, value) in [
        ("PHONG_KIND_POINT", gpu::KIND_POINT),
        ("PHONG_KIND_DIRECTIONAL", gpu::KIND_DIRECTIONAL),
        ("PHONG_KIND_SPOT", gpu::KIND_SPOT),
        ("PHONG_FLAG_AMBIENT", gpu::flags::AMBIENT),
        ("PHONG_FLAG_DIFFUSE", gpu::flags::DIFFUSE),
        ("PHONG_FLAG_SPECULAR", gpu::flags::SPECULAR),
        ("PHONG_FLAG_EMISSIVE", gpu::flags::EMISSIVE),
        ("PHONG_FLAG_TWO_SIDED", gpu::flags::TWO_SIDED),
        ("PHONG_FLAG_INFINITE_VIEWER", gpu::flags::INFINITE_VIEWER),
        ("PHONG_FLAG_SHADOWS", gpu::flags::SHADOWS),
        ("PHONG_SHADOW_INDEX_MASK", gpu::shadow_word::INDEX_MASK),
        ("PHONG_SHADOW_SOURCE_SHIFT", gpu::shadow_word::SOURCE_SHIFT),
        ("PHONG_SHADOW_SOURCE_CUBE", gpu::shadow_word::SOURCE_CUBE),
        ("PHONG_SHADOW_SOURCE_SPOT", gpu::shadow_word::SOURCE_SPOT),
        (
            "PHONG_SHADOW_SOURCE_DIRECTIONAL",
            gpu::shadow_word::SOURCE_DIRECTIONAL,
        ),
        ("PHONG_SHADOW_SLOT_SHIFT", gpu::shadow_word::SLOT_SHIFT),
        ("PHONG_SHADOW_CASTER_SHIFT", gpu::shadow_word::CASTER_SHIFT),
        ("PHONG_SHADOW_CASTER_MASK", gpu::shadow_word::CASTER_MASK),
        ("PHONG_SHADOW_SLOT_MASK", gpu::shadow_word::SLOT_MASK),
        ("PHONG_SLOT_LIGHT_BITS", gpu::shadow_word::SLOT_LIGHT_BITS),
        ("PHONG_SLOT_LIGHT_MASK", gpu::shadow_word::SLOT_LIGHT_MASK),
        ("PHONG_SLOT_COUNT_BITS", gpu::shadow_word::SLOT_COUNT_BITS),
        ("PHONG_MAX_SHADOW_CASTERS", gpu::MAX_SHADOW_CASTERS as u32),
        ("PHONG_GRID_CELL_WORDS", gpu::CELL_WORDS),
        ("PHONG_SHADOW_CASTS", gpu::shadow_word::CASTS),
        (
            "PHONG_DEBUG_VISIBILITY",
            gpu::debug_view_id(DebugView::Visibility),
        ),
        (
            "PHONG_DEBUG_NORMALS",
            gpu::debug_view_id(DebugView::Normals),
        ),
        ("PHONG_DEBUG_N_DOT_L", gpu::debug_view_id(DebugView::NDotL)),
        (
            "PHONG_DEBUG_ATTENUATION",
            gpu::debug_view_id(DebugView::Attenuation),
        ),
        (
            "PHONG_DEBUG_SPECULAR",
            gpu::debug_view_id(DebugView::Specular),
        ),
        (
            "PHONG_DEBUG_LIGHT_COUNT",
            gpu::debug_view_id(DebugView::LightCount),
        ),
        (
            "PHONG_DEBUG_HEAT_MAP_FULL",
            reference::debug::HEAT_MAP_FULL as u32,
        ),
        ("PHONG_MIN_DISTANCE_BITS", reference::MIN_DISTANCE.to_bits()),
        (
            "PHONG_MIN_ATTENUATION_DENOMINATOR_BITS",
            reference::MIN_ATTENUATION_DENOMINATOR.to_bits(),
        ),
        // 10 000 as an f32's bits: 0x461c4000.
        ("PHONG_MAX_SHININESS_BITS", 0x461c_4000),
        // The uniform path's arrays: 128 lights, 4096 / 4 grid vec4s, 4092 / 4
        // palette vec4s of four packed entries (16 KiB blocks at most,
        // WebGL2's guarantee).
        ("PHONG_UNIFORM_MAX_LIGHTS", 128),
        ("PHONG_UNIFORM_GRID_VEC4S", 1024),
        ("PHONG_UNIFORM_PALETTE_VEC4S", 1023),
    ] {
        assert_eq!(defs.get(name), Some(&value), "{name}");
    }
    // And the switch itself, with the `uniform_buffers` feature.
    let uniform = usize::from(bevy_phong::render::UNIFORM_BUFFERS);
    assert_eq!(
        defs.len() + 1 - uniform,
        39,
        "every def the module gets is checked"
    );
    // The debug views' numbers tell them apart, and none is 0 (no view).
    let mut ids: Vec<u32> = DebugView::ALL.map(gpu::debug_view_id).to_vec();
    ids.sort();
    ids.dedup();
    assert_eq!(ids, [0, 1, 2, 3, 4, 5, 6]);
    assert_eq!(gpu::debug_view_id(DebugView::Off), 0);
    // The bindings module gets the same, and the two use every one of them.
    let bindings = &app_shaders().modules["bevy_phong::bindings"];
    assert_eq!(bindings.shader_defs, types.shader_defs);
    let source = format!("{}{}", types.source.as_str(), bindings.source.as_str());
    for name in defs.keys() {
        assert!(
            source.contains(&format!("#{{{name}}}")) || source.contains(&format!("#ifdef {name}")),
            "{name} is unused"
        );
    }
}

/// The app's shaders as the `uniform_buffers` feature loads them: the
/// crate's `types` and `bindings` modules with `PHONG_UNIFORM_BUFFERS` on
/// (whichever way this test binary was built).
fn uniform_path_shaders() -> AppShaders {
    let shaders = app_shaders();
    let mut modules = shaders.modules.clone();
    for path in ["bevy_phong::types", "bevy_phong::bindings"] {
        let shader = modules.get_mut(path).expect("the crate's module");
        shader.shader_defs.retain(
            |d| !matches!(d, ShaderDefVal::Bool(name, _) if name == "PHONG_UNIFORM_BUFFERS"),
        );
        shader
            .shader_defs
            .push(ShaderDefVal::Bool("PHONG_UNIFORM_BUFFERS".into(), true));
    }
    AppShaders {
        modules,
        vertex: shaders.vertex.clone(),
        fragment: shaders.fragment.clone(),
    }
}

#[test]
fn the_uniform_path_declares_blocks_the_size_of_its_buffers() {
    let Some(capabilities) = device_capabilities() else {
        return;
    };
    let shaders = uniform_path_shaders();
    let mut composer = ShaderComposer::new(&shaders, capabilities);
    // Every variant of the material, with the mesh Bevy's pipeline gives a
    // mesh with normals and UVs: composes and validates.
    let mut module = None;
    for key in all_keys() {
        // As the vertex stage (with PHONG_VERTEX_STAGE, which makes it walk
        // every light) and the fragment stage get it; the fragment stage's
        // module, composed last, binds all three buffers.
        for (shader, stage) in [
            (&shaders.vertex, Some("PHONG_VERTEX_STAGE")),
            (&shaders.fragment, None),
        ] {
            let (mut names, mut values) = key_defs(&key);
            values.extend(MESH_PIPELINE_VALUES);
            names.extend(
                [
                    "VERTEX_POSITIONS",
                    "VERTEX_NORMALS",
                    "VERTEX_UVS_A",
                    "VERTEX_COLORS",
                ]
                .map(String::from),
            );
            names.extend(super::shaders::names(
                key.mesh_shader_defs(false, true, false),
            ));
            names.extend(stage.map(String::from));
            module = Some(composer.compose_and_validate(
                shader.source.as_str(),
                &shader.path,
                def_values(&names, &values),
            ));
        }
    }
    let module = module.expect("at least one key");
    // The three shared buffers are uniform blocks, as long as the buffers
    // the plugin makes for them: 160 + 96 * 128 = 12 448 bytes of lights,
    // 4 * 4096 = 16 384 of grid, 16 + 16 * 1023 = 16 384 of palette (WebGL2
    // guarantees 16 384 per block).
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).unwrap();
    // The crate's bindings, by their names as naga_oil decorates them.
    let ours = Composer::decorated_name(Some("bevy_phong::bindings"), "");
    let crate_globals: Vec<(String, naga::AddressSpace, u32)> = module
        .global_variables
        .iter()
        .filter_map(|(_, v)| {
            let name = v.name.as_deref()?.strip_suffix(ours.as_str())?;
            Some((name.to_string(), v.space, layouter[v.ty].size))
        })
        .collect();
    let block = |name: &str| {
        let (_, space, size) = crate_globals
            .iter()
            .find(|(n, _, _)| n == name)
            .unwrap_or_else(|| panic!("no binding {name} among {crate_globals:?}"));
        assert_eq!(*space, naga::AddressSpace::Uniform, "{name}");
        *size
    };
    // 160 bytes of header and 128 lights of 96 bytes.
    assert_eq!(block("lights"), 12_448);
    assert_eq!(bevy_phong::render::UNIFORM_LIGHTS_BYTES, 12_448);
    assert_eq!(block("light_grid"), 16_384);
    assert_eq!(4 * bevy_phong::render::UNIFORM_GRID_WORDS, 16_384);
    // The count's 16 bytes and 4092 entries of 4 bytes.
    assert_eq!(block("palette"), 16_384);
    assert_eq!(bevy_phong::render::UNIFORM_PALETTE_CAPACITY, 4092);
    // No storage buffer of the crate's is left (WebGL2 has none).
    assert!(
        !crate_globals
            .iter()
            .any(|(_, space, _)| matches!(space, naga::AddressSpace::Storage { .. })),
        "a storage buffer on the uniform path: {crate_globals:?}"
    );
}

/// The binding numbers are written in three places: the `AsBindGroup`
/// attributes on `PhongMaterial` (`#[uniform(0)]`, `#[texture(1)]`, ...),
/// the shared buffers' bindings that the uniform path turns from storage into
/// uniform (`render/shared_buffers.rs`), and `phong_bindings.wgsl`'s
/// `@binding(N)`. The material's layout, as Bevy builds it from the first two
/// on the device the tests run on, must be what the WGSL declares in the
/// material's group: the same numbers, each the same kind of resource.
#[test]
fn the_material_layout_is_what_the_wgsl_binds() {
    use bevy::render::{
        render_resource::{AsBindGroup, BindingType, BufferBindingType},
        renderer::RenderDevice,
    };
    let Some(capabilities) = device_capabilities() else {
        return;
    };
    let Some(r) =
        crate::plugin::or_skip(bevy_phong_scanline::headless::HeadlessRenderer::new(8, 8))
    else {
        return;
    };
    let device = r.world().resource::<RenderDevice>();
    let mut rust: Vec<(u32, &str)> = PhongMaterial::bind_group_layout_entries(device, false)
        .iter()
        .map(|entry| {
            let kind = match entry.ty {
                BindingType::Buffer {
                    ty: BufferBindingType::Uniform,
                    ..
                } => "uniform",
                BindingType::Buffer {
                    ty: BufferBindingType::Storage { .. },
                    ..
                } => "storage",
                BindingType::Texture { .. } => "texture",
                BindingType::Sampler(_) => "sampler",
                _ => "other",
            };
            (entry.binding, kind)
        })
        .collect();
    rust.sort();

    // The bindings module as the shader itself (so that nothing it declares
    // is pruned as unused), with the defs the plugin gives it.
    let shaders = app_shaders();
    let bindings = &shaders.modules["bevy_phong::bindings"];
    let mut defs: HashMap<String, ShaderDefValue> = gpu::shader_constant_defs()
        .into_iter()
        .map(|def| match def {
            ShaderDefVal::Bool(name, on) => (name, ShaderDefValue::Bool(on)),
            ShaderDefVal::Int(name, value) => (name, ShaderDefValue::Int(value)),
            ShaderDefVal::UInt(name, value) => (name, ShaderDefValue::UInt(value)),
        })
        .collect();
    defs.insert("MATERIAL_BIND_GROUP".into(), ShaderDefValue::UInt(3));
    let module = ShaderComposer::new(shaders, capabilities).compose_and_validate(
        bindings.source.as_str(),
        &bindings.path,
        defs,
    );
    let mut wgsl: Vec<(u32, &str)> = module
        .global_variables
        .iter()
        .filter_map(|(_, var)| {
            let binding = var.binding.as_ref().filter(|b| b.group == 3)?;
            let kind = match var.space {
                naga::AddressSpace::Uniform => "uniform",
                naga::AddressSpace::Storage { .. } => "storage",
                naga::AddressSpace::Handle => match module.types[var.ty].inner {
                    naga::TypeInner::Image { .. } => "texture",
                    naga::TypeInner::Sampler { .. } => "sampler",
                    _ => "other",
                },
                _ => "other",
            };
            Some((binding.binding, kind))
        })
        .collect();
    wgsl.sort();
    assert_eq!(
        rust, wgsl,
        "PhongMaterial's layout (left) against the WGSL (right)"
    );
    // 16 bindings: the material, three shared buffers, six maps with
    // their samplers.
    assert_eq!(rust.len(), 16);
}
