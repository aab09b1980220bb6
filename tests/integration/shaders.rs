//! The WGSL composed with naga_oil and validated by naga, so that a shader
//! error fails `cargo test` and not just the example.
//!
//! Two levels: the crate's own modules alone (the equation, with every shader
//! def that changes it), and the whole material shader composed with Bevy's
//! own WGSL modules, read from the `bevy_pbr` / `bevy_render` sources that
//! cargo downloaded, for every variant `PhongMaterialKey` and the mesh can
//! produce.

use std::{
    collections::{BTreeMap, HashMap},
    path::{Path, PathBuf},
    process::Command,
};

use bevy_phong::{PhongInterpolation, PhongMaterialKey, ShadingMode, SpecularModel};
use naga_oil::compose::{
    ComposableModuleDescriptor, Composer, NagaModuleDescriptor, ShaderDefValue, ShaderLanguage,
    ShaderType, get_preprocessor_data,
};

const SHADER_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/src/render/shaders");
const CRATE_MODULES: [&str; 4] = [
    "phong_types.wgsl",
    "phong_bindings.wgsl",
    "phong_lighting.wgsl",
    "phong_shading.wgsl",
];

/// A WGSL module: its import path, source and file.
struct Module {
    source: String,
    file: String,
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// The crate's own modules, by import path.
fn crate_modules() -> BTreeMap<String, Module> {
    CRATE_MODULES
        .iter()
        .map(|name| {
            let file = format!("{SHADER_DIR}/{name}");
            let source = read(Path::new(&file));
            let (import_path, _, _) = get_preprocessor_data(&source);
            (
                import_path.expect("every crate module has an import path"),
                Module { source, file },
            )
        })
        .collect()
}

/// Where cargo put the sources of Bevy's crates, from `cargo metadata`.
fn bevy_crate_dirs() -> Vec<PathBuf> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--offline",
            "--manifest-path",
        ])
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        output.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let json = String::from_utf8(output.stdout).unwrap();
    let dirs: Vec<PathBuf> = json
        .split("\"manifest_path\":\"")
        .skip(1)
        .filter_map(|rest| rest.split('"').next())
        .filter(|manifest| {
            [
                "bevy_pbr-",
                "bevy_render-",
                "bevy_core_pipeline-",
                "bevy_light-",
                "bevy_shader-",
            ]
            .iter()
            .any(|name| manifest.contains(name))
        })
        .map(|manifest| Path::new(manifest).parent().unwrap().join("src"))
        .collect();
    assert!(
        dirs.len() >= 3,
        "Bevy's crate sources not found via cargo metadata: {dirs:?}"
    );
    dirs
}

fn wgsl_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            wgsl_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "wgsl") {
            out.push(path);
        }
    }
}

/// Bevy's importable WGSL modules, by import path.
fn bevy_modules() -> BTreeMap<String, Module> {
    let mut files = Vec::new();
    for dir in bevy_crate_dirs() {
        wgsl_files(&dir, &mut files);
    }
    files
        .into_iter()
        .filter_map(|path| {
            let source = read(&path);
            let (import_path, _, _) = get_preprocessor_data(&source);
            import_path.map(|p| {
                (
                    p,
                    Module {
                        source,
                        file: path.display().to_string(),
                    },
                )
            })
        })
        .collect()
}

/// Adds `import_path` and, first, everything it imports.
fn add_with_imports(
    composer: &mut Composer,
    modules: &BTreeMap<String, Module>,
    import_path: &str,
    defs: &HashMap<String, ShaderDefValue>,
) {
    if composer.contains_module(import_path) {
        return;
    }
    let module = modules
        .get(import_path)
        .unwrap_or_else(|| panic!("no WGSL module `{import_path}`"));
    for import in imported_modules(modules, &module.source) {
        add_with_imports(composer, modules, &import, defs);
    }
    let added = composer
        .add_composable_module(ComposableModuleDescriptor {
            source: &module.source,
            file_path: &module.file,
            language: ShaderLanguage::Wgsl,
            shader_defs: defs.clone(),
            ..Default::default()
        })
        .map(|_| ());
    if let Err(e) = added {
        panic!("{import_path}: {}", e.emit_to_string(composer));
    }
}

/// The known modules `source` imports (an import names a module or an item in one).
fn imported_modules(modules: &BTreeMap<String, Module>, source: &str) -> Vec<String> {
    let (_, imports, _) = get_preprocessor_data(source);
    imports
        .iter()
        .filter_map(|import| {
            let mut path = import.import.as_str();
            loop {
                if modules.contains_key(path) {
                    return Some(path.to_string());
                }
                path = &path[..path.rfind("::")?];
            }
        })
        .collect()
}

fn compose_and_validate(
    modules: &BTreeMap<String, Module>,
    source: &str,
    file: &str,
    defs: HashMap<String, ShaderDefValue>,
) -> naga::Module {
    let mut composer = Composer::default();
    for import in imported_modules(modules, source) {
        add_with_imports(&mut composer, modules, &import, &defs);
    }
    let module = composer
        .make_naga_module(NagaModuleDescriptor {
            source,
            file_path: file,
            shader_type: ShaderType::Wgsl,
            shader_defs: defs.clone(),
            ..Default::default()
        })
        .unwrap_or_else(|e| panic!("{file} with {defs:?}: {}", e.emit_to_string(&composer)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("{file} with {defs:?} does not validate: {e:?}"));
    module
}

fn defs(names: &[&str], values: &[(&str, u32)]) -> HashMap<String, ShaderDefValue> {
    names
        .iter()
        .map(|n| (n.to_string(), ShaderDefValue::Bool(true)))
        .chain(
            values
                .iter()
                .map(|(n, v)| (n.to_string(), ShaderDefValue::UInt(*v))),
        )
        .collect()
}

/// Every key the material can have.
fn all_keys() -> Vec<PhongMaterialKey> {
    let mut keys = Vec::new();
    for specular_model in [SpecularModel::Phong, SpecularModel::Blinn] {
        for double_sided in [false, true] {
            for textured in [false, true] {
                for shading in ShadingMode::ALL {
                    for interpolation in [
                        PhongInterpolation::ScreenLinear,
                        PhongInterpolation::Perspective,
                    ] {
                        keys.push(PhongMaterialKey {
                            specular_model,
                            double_sided,
                            textured,
                            shading,
                            interpolation,
                        });
                    }
                }
            }
        }
    }
    keys
}

fn key_defs(key: &PhongMaterialKey) -> Vec<String> {
    key.shader_defs()
        .into_iter()
        .map(|d| match d {
            bevy::shader::ShaderDefVal::Bool(name, _) => name,
            other => panic!("unexpected def {other:?}"),
        })
        .collect()
}

/// An entry point that exercises the crate's modules alone.
const CRATE_ENTRY: &str = r#"
#import bevy_phong::shading
#import bevy_phong::lighting::{light_contribution, clamped_pow}
#import bevy_phong::bindings::lights

@fragment
fn fragment(@location(0) p: vec3<f32>, @location(1) n: vec3<f32>, @builtin(front_facing) f: bool) -> @location(0) vec4<f32> {
    let r = shading::reflectivities(vec3(1.0));
    let c = shading::shade(r, p, n, f, vec3(0.0, 5.0, 5.0));
    let one = light_contribution(lights.lights[0], p, normalize(n), vec3(0.0, 1.0, 0.0), clamped_pow(0.5, 2.0));
    return shading::encode_output(c + one.diffuse * 0.0);
}

@vertex
fn vertex(@location(0) p: vec3<f32>, @location(1) n: vec3<f32>) -> @builtin(position) vec4<f32> {
    // The equation in the vertex stage too (Gouraud shading needs it there).
    let c = shading::shade(shading::reflectivities(vec3(1.0)), p, n, true, vec3(0.0));
    return vec4(p + c * 0.0, 1.0);
}
"#;

#[test]
fn crate_modules_compose_and_validate_for_every_key() {
    let modules = crate_modules();
    for key in all_keys() {
        let names = key_defs(&key);
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let module = compose_and_validate(
            &modules,
            CRATE_ENTRY,
            "crate_entry.wgsl",
            defs(&names, &[("MATERIAL_BIND_GROUP", 3)]),
        );
        assert_eq!(module.entry_points.len(), 2);
    }
}

#[test]
fn the_documented_import_paths_are_the_crate_modules() {
    let mut documented = bevy_phong::render::SHADER_IMPORT_PATHS.to_vec();
    documented.sort();
    let modules = crate_modules();
    let found: Vec<&str> = modules.keys().map(String::as_str).collect();
    assert_eq!(found, documented);
}

#[test]
fn blinn_def_changes_the_shader() {
    // The specular model is chosen by specialization: the two variants differ.
    let modules = crate_modules();
    let phong = compose_and_validate(
        &modules,
        CRATE_ENTRY,
        "e.wgsl",
        defs(&[], &[("MATERIAL_BIND_GROUP", 3)]),
    );
    let blinn = compose_and_validate(
        &modules,
        CRATE_ENTRY,
        "e.wgsl",
        defs(&["PHONG_SPECULAR_BLINN"], &[("MATERIAL_BIND_GROUP", 3)]),
    );
    assert_ne!(
        format!("{:?}", phong.functions),
        format!("{:?}", blinn.functions)
    );
}

#[test]
fn material_shader_composes_with_bevy_modules_for_every_variant() {
    let mut modules = bevy_modules();
    modules.extend(crate_modules());
    let file = format!("{SHADER_DIR}/phong_material.wgsl");
    let source = read(Path::new(&file));
    // The mesh attribute variants Bevy's mesh pipeline sets, with and without
    // UVs and normals, and skinning.
    let mesh_variants: [&[&str]; 4] = [
        &["VERTEX_POSITIONS", "VERTEX_NORMALS", "VERTEX_UVS_A"],
        &["VERTEX_POSITIONS", "VERTEX_NORMALS"],
        &["VERTEX_POSITIONS"],
        &[
            "VERTEX_POSITIONS",
            "VERTEX_NORMALS",
            "VERTEX_UVS_A",
            "SKINNED",
        ],
    ];
    let values = [
        ("MATERIAL_BIND_GROUP", 3),
        ("MAX_DIRECTIONAL_LIGHTS", 10),
        ("MAX_CASCADES_PER_LIGHT", 4),
        ("MAX_RECT_LIGHTS", 4),
        ("AVAILABLE_STORAGE_BUFFER_BINDINGS", 8),
    ];
    for key in all_keys() {
        for mesh in mesh_variants {
            let mut names: Vec<String> = key_defs(&key);
            names.extend(mesh.iter().map(|s| s.to_string()));
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            let module = compose_and_validate(&modules, &source, &file, defs(&names, &values));
            let stages: Vec<_> = module.entry_points.iter().map(|e| e.stage).collect();
            assert_eq!(
                stages,
                [naga::ShaderStage::Vertex, naga::ShaderStage::Fragment]
            );
        }
    }
}
