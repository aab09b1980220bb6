#![doc = include_str!("../README.md")]
//!
//! # Crate layout
//!
//! The modules stand in layers; each imports only its own layer and those
//! below it (the integration test `layers` reads the sources and fails
//! otherwise), and inside the crate a name is imported from the module that
//! defines it, not through the root's re-exports. From the bottom up:
//!
//! 1. [`reference`](mod@reference) — the equation on the CPU (glam only), the source of
//!    truth: shading, fog, colour index, debug quantities, shadow rays,
//!    textures as a sampler reads them, and [`reference::sanitize`], what bad
//!    input becomes. It imports nothing else of the crate.
//! 2. Settings: `settings` ([`PhongGlobalLighting`]: `I_AL`, two-sided
//!    lighting, colour space), `shading` (the scene-wide [`PhongShading`]),
//!    `toggles` ([`LightingToggles`]), the key bindings
//!    ([`PhongKeyBindings`]), [`normals`] (the course's unweighted average,
//!    area and angle weighted), the GPU buffers' capacities, the system
//!    sets ([`PhongSystems`]) and how values are written in scene files.
//! 3. `light` — [`PhongPointLight`], [`PhongDirectionalLight`],
//!    [`PhongSpotLight`], [`RangeFalloff`], the shadow stand-ins
//!    ([`PhongShadowStandIn`]) and casters ([`PhongShadowBudget`]); and
//!    `palette` ([`ColorIndexPalette`]).
//! 4. [`render`] — the lights' GPU side: [`PhongGatheredLights`], the light
//!    grid, the shared buffers and their limits, the shadow sources, the
//!    WGSL's import paths.
//! 5. `material` — [`PhongMaterial`], its pipeline key with the
//!    scene-wide shading resolved into it, its checks on meshes.
//! 6. [`scene`] — scene files in RON: format, validation, loading,
//!    spawning; [`interop`] — glTF scenes and Bevy's lights converted to the
//!    model.
//! 7. The plugins ([`PhongPlugin`], [`PhongLightingPlugin`]); `gizmos` (crate
//!    feature `gizmos`), the lights drawn with Bevy's gizmos; and [`tools`] —
//!    not the plugin's API, but what the crate's tools and tests are built
//!    on: the GPU layouts ([`tools::gpu`]) and the systems
//!    ([`tools::systems`]).
//!
//! The modules in code font are private: what they define is named at the
//! crate root, one path per item (as `bevy_pbr` names its own). The public
//! modules are namespaces of their own: [`reference`](mod@reference) (whose
//! modes, [`ShadingMode`] and its kin, the root names too, for apps),
//! [`render`], [`scene`], [`interop`], [`normals`] and [`tools`].
//!
//! Beside the plugin, in its workspace, the crate `bevy_phong_scanline`
//! holds the lecture's scan-line algorithm as a CPU renderer (`scanline`),
//! the same on a Bevy world (`world_raster`) and rendering to an image
//! without a window (`headless`): the plugin's tests, its `render` CLI, its
//! benchmark and its room are built on it.

mod file_values;
#[cfg(feature = "gizmos")]
pub mod gizmos;
mod input;
pub mod interop;
mod light;
mod limits;
mod material;
pub mod normals;
mod palette;
pub mod reference;
pub mod render;
pub mod scene;
mod schedule;
mod settings;
mod shading;
mod toggles;
pub mod tools;

pub use input::{KeyBinding, PhongAction, PhongKeyBindings};
pub use light::{
    Attenuation, CUBE_SPOT_CUTOFF, DEFAULT_LIGHT_AMBIENT, DEFAULT_LIGHT_COLOR,
    DEFAULT_LIGHT_INTENSITY, DEFAULT_SHADOW_MAP_BYTES, DEFAULT_SPOT_CUTOFF, DEFAULT_SPOT_EXPONENT,
    MAX_STAND_IN_RANGE, PhongDirectionalLight, PhongLightStandIn, PhongPointLight,
    PhongShadowBudget, PhongShadowCasters, PhongShadowStandIn, PhongSpotLight, RangeFalloff,
    SHADOW_TEXEL_BYTES,
};
pub use material::{
    BLEND_SHADOW_CUTOFF, DEFAULT_SHININESS, PHONG_FRAGMENT_SHADER_PATH, PHONG_PREPASS_SHADER_PATH,
    PHONG_VERTEX_SHADER_PATH, PhongBackMaterial, PhongBlend, PhongMaterial, PhongMaterialKey,
    PhongMetallicRoughness, PhongProvokedMesh, PhongSceneKey, with_provoking_vertex_first,
};
pub use palette::{ColorIndexPalette, GREY_RAMP_LEN, PALETTE_CAPACITY, SCENE_RAMP_STEPS};
// The model's modes are the equation's (`reference`), named here for apps.
pub use reference::{
    ColorControl, PhongInterpolation, ProvokingVertex, ShadingMode, SpecularModel, VertexColorMode,
    ViewerModel, debug::DebugView,
};
pub use render::gather::PhongGatheredLights;
pub use schedule::PhongSystems;
pub use settings::{DEFAULT_GLOBAL_AMBIENT, PhongColorSpace, PhongGlobalLighting};
pub use shading::{ColorMode, PhongShading, PinnedShading};
pub use toggles::{LightingToggle, LightingToggles};

/// `use bevy_phong::prelude::*;` brings into scope what an app writes: the
/// plugins and their system sets, the lights, the material, the settings and
/// toggles, the key bindings and scene roots.
pub mod prelude {
    pub use crate::{
        Attenuation, ColorControl, ColorIndexPalette, ColorMode, DebugView, LightingToggle,
        LightingToggles, PhongAction, PhongBackMaterial, PhongColorSpace, PhongDirectionalLight,
        PhongGlobalLighting, PhongInterpolation, PhongKeyBindings, PhongLightingPlugin,
        PhongMaterial, PhongPlugin, PhongPointLight, PhongShading, PhongSpotLight, PhongSystems,
        PinnedShading, ProvokingVertex, RangeFalloff, ShadingMode, SpecularModel, ViewerModel,
        scene::{PhongScene, PhongSceneRoot},
    };
}

use bevy::{
    asset::AssetEventSystems,
    camera::visibility::VisibilitySystems,
    pbr::{MaterialPlugin, MeshMaterial3d, check_entities_needing_specialization},
    prelude::*,
    render::{
        ExtractSchedule, Render, RenderApp, RenderPlugin, RenderSystems,
        erased_render_asset::prepare_erased_assets, storage::ShaderBuffer,
    },
    transform::TransformSystems,
};

/// How many lights the GPU buffer holds by default: 1024, or
/// [`render::UNIFORM_MAX_LIGHTS`] (128) with the `uniform_buffers` feature.
pub const DEFAULT_MAX_LIGHTS: usize = if render::UNIFORM_BUFFERS {
    render::UNIFORM_MAX_LIGHTS
} else {
    1024
};

/// The CPU side of the lighting, without rendering: the settings and toggles
/// resources, the key bindings and the light gathering into
/// [`PhongGatheredLights`]. [`PhongPlugin`] adds it; add it alone to use the
/// lights with the [`reference`](mod@reference) (a CPU ray tracer, tests) in an app without
/// a renderer. It needs no other plugin.
///
/// Resources (all `init_resource`, so insert your own before or after):
/// [`PhongGlobalLighting`], [`LightingToggles`], [`PhongKeyBindings`],
/// [`PhongShading`], [`PhongGatheredLights`]. Every public component and
/// resource of the crate is registered for reflection.
///
/// Systems:
/// - `Update`, [`PhongSystems::Input`]: [`apply_key_bindings`](tools::systems::apply_key_bindings) (only
///   where `ButtonInput<KeyCode>` exists).
/// - `PostUpdate`, [`PhongSystems::GatherLights`]: [`gather_phong_lights`](tools::systems::gather_phong_lights).
pub struct PhongLightingPlugin {
    /// How many lights [`PhongGatheredLights`] keeps; the rest are dropped
    /// with a warning.
    pub max_lights: usize,
}

impl Default for PhongLightingPlugin {
    fn default() -> Self {
        Self {
            max_lights: DEFAULT_MAX_LIGHTS,
        }
    }
}

impl Plugin for PhongLightingPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<PhongGlobalLighting>()
            .init_resource::<LightingToggles>()
            .init_resource::<PhongKeyBindings>()
            .init_resource::<PhongShading>()
            .init_resource::<ColorIndexPalette>()
            .insert_resource(PhongGatheredLights::with_capacity(self.max_lights))
            .register_type::<PhongPointLight>()
            .register_type::<PhongDirectionalLight>()
            .register_type::<PhongSpotLight>()
            .register_type::<RangeFalloff>()
            .register_type::<PhongGlobalLighting>()
            .register_type::<LightingToggles>()
            .register_type::<PhongKeyBindings>()
            .register_type::<PhongShading>()
            .register_type::<ColorMode>()
            .register_type::<DebugView>()
            .register_type::<ColorIndexPalette>()
            .register_type::<reference::color_index::ColorIndices>()
            .register_type::<PhongGatheredLights>()
            .register_type::<scene::PhongSceneRoot>()
            .register_type::<scene::PhongSceneInstance>()
            .register_type::<scene::PhongSceneItem>()
            .register_type::<scene::PhongSceneRootSpawned>()
            .configure_sets(
                PostUpdate,
                PhongSystems::GatherLights
                    .after(TransformSystems::Propagate)
                    .after(VisibilitySystems::VisibilityPropagate),
            )
            .add_systems(
                Update,
                input::apply_key_bindings
                    .in_set(PhongSystems::Input)
                    .run_if(resource_exists::<ButtonInput<KeyCode>>),
            )
            .add_systems(
                PostUpdate,
                render::gather_phong_lights.in_set(PhongSystems::GatherLights),
            );
    }
}

/// The whole plugin: [`PhongLightingPlugin`], the [`PhongMaterial`] (with
/// Bevy's `MaterialPlugin`), the shared GPU light buffers, the embedded WGSL
/// and scene files. Add it after `DefaultPlugins` (or after Bevy's
/// `AssetPlugin` and `RenderPlugin`, which it builds on): added before them,
/// it panics saying so.
///
/// On top of [`PhongLightingPlugin`]'s resources and systems it adds:
/// - the [`PhongMaterial`] and [`PhongScene`](scene::PhongScene) assets (both reflected), the
///   `.phong.ron` loader;
/// - `Update`, [`PhongSystems::Scenes`]: [`report_failed_phong_scenes`](tools::systems::report_failed_phong_scenes),
///   [`mark_reloaded_phong_scenes`](tools::systems::mark_reloaded_phong_scenes) and [`spawn_phong_scenes`](tools::systems::spawn_phong_scenes);
/// - `PostUpdate`, [`PhongSystems::GatherLights`], after gathering:
///   [`upload_phong_lights`](tools::systems::upload_phong_lights) (rewrites the light buffers when lights,
///   toggles or settings changed);
/// - `PostUpdate`, after Bevy's `check_entities_needing_specialization`: a
///   change of the scene-wide settings ([`PhongShading`], two-sided
///   lighting) marks the meshes drawn with a [`PhongMaterial`] for
///   re-specialization; the render world resolves the settings into the
///   prepared materials' keys (see [`material::PhongSceneKey`]) and no
///   material asset is touched;
/// - `PostUpdate`, [`PhongSystems::ValidateMaterials`] (before Bevy's
///   `AssetEventSystems`): [`warn_invalid_phong_materials`](tools::systems::warn_invalid_phong_materials),
///   [`drop_failed_textures`](tools::systems::drop_failed_textures)
///   and [`warn_degenerate_geometry`](tools::systems::warn_degenerate_geometry);
/// - `PostUpdate`, after `AssetEventSystems`: [`drop_oversized_textures`](tools::systems::drop_oversized_textures)
///   (images added or modified this frame);
/// - `PostUpdate`, before transform propagation: the shadow stand-ins of
///   the lights whose `shadows` is on ([`PhongShadowStandIn`]);
/// - `PostUpdate`, after visibility: [`refresh_morphed_meshes`](tools::systems::refresh_morphed_meshes),
///   a workaround that makes Bevy 0.19.1 draw a morphed mesh morphed when
///   its entity was spawned before it was visible (every glTF scene's).
///
/// ```no_run
/// use bevy::prelude::*;
/// use bevy_phong::prelude::*;
///
/// App::new()
///     .add_plugins((DefaultPlugins, PhongPlugin::default()))
///     .insert_resource(PhongGlobalLighting { two_sided: true, ..default() })
///     .run();
/// ```
pub struct PhongPlugin {
    /// How many lights the GPU buffer holds (its size is fixed, so material
    /// bind groups never need rebuilding). Lights past it are dropped with one
    /// warning. Default [`DEFAULT_MAX_LIGHTS`] (1024, 96 bytes each). The
    /// light grid's buffer is sized from it too
    /// ([`LightGridLimits::for_lights`](tools::gpu::LightGridLimits::for_lights):
    /// about 2 MiB for 1024 lights, of which only the words in use are written).
    /// With the `uniform_buffers` feature at most
    /// [`UNIFORM_MAX_LIGHTS`](render::UNIFORM_MAX_LIGHTS) (128; more is
    /// lowered to it with a warning); otherwise at most what keeps both
    /// buffers within the storage binding every GPU allows
    /// ([`render::max_lights_within`] of
    /// [`GUARANTEED_STORAGE_BINDING_BYTES`](render::GUARANTEED_STORAGE_BINDING_BYTES):
    /// 78 983 lights, lowered with a warning).
    pub max_lights: usize,
}

impl Default for PhongPlugin {
    fn default() -> Self {
        Self {
            max_lights: DEFAULT_MAX_LIGHTS,
        }
    }
}

impl Plugin for PhongPlugin {
    fn build(&self, app: &mut App) {
        // Bevy finishes only the plugins that were there when `App::finish`
        // began, so the material's (`MaterialPlugin` adds a plugin with work
        // in `finish`) cannot wait for a render plugin added later: the
        // order is required, and said.
        assert!(
            app.is_plugin_added::<RenderPlugin>(),
            "PhongPlugin must be added after Bevy's AssetPlugin and RenderPlugin: \
             `app.add_plugins((DefaultPlugins, PhongPlugin::default()))`. For the lighting \
             alone, without rendering, add PhongLightingPlugin"
        );
        let mut max_lights = self.max_lights;
        if render::UNIFORM_BUFFERS && max_lights > render::UNIFORM_MAX_LIGHTS {
            warn!(
                "bevy_phong: PhongPlugin::max_lights is {max_lights}, but the uniform buffers \
                 of the `uniform_buffers` feature hold {}; using that",
                render::UNIFORM_MAX_LIGHTS
            );
            max_lights = render::UNIFORM_MAX_LIGHTS;
        }
        let fitting = render::max_lights_within(render::GUARANTEED_STORAGE_BINDING_BYTES);
        if max_lights > fitting {
            warn!(
                "bevy_phong: PhongPlugin::max_lights is {max_lights}, but the light and grid \
                 buffers of more than {fitting} lights would pass the {} MiB storage binding \
                 every GPU allows; using {fitting}",
                render::GUARANTEED_STORAGE_BINDING_BYTES >> 20
            );
            max_lights = fitting;
        }
        app.add_plugins(PhongLightingPlugin { max_lights })
            .init_resource::<render::PhongLightUpload>()
            .init_resource::<render::PhongPaletteUpload>()
            .register_type::<light::PhongShadowStandIn>()
            .register_type::<light::PhongLightStandIn>()
            .init_resource::<light::PhongShadowCasters>()
            .register_type::<light::PhongShadowCasters>()
            .register_type::<render::PhongLightUpload>()
            .register_type::<render::PhongPaletteUpload>()
            .register_type::<material::PhongSceneKey>()
            .init_resource::<light::PhongShadowBudget>()
            .register_type::<light::PhongShadowBudget>()
            .configure_sets(
                PostUpdate,
                PhongSystems::ValidateMaterials.before(AssetEventSystems),
            )
            .add_systems(
                Update,
                (
                    scene::report_failed_phong_scenes,
                    scene::mark_reloaded_phong_scenes,
                    scene::spawn_phong_scenes,
                )
                    .chain()
                    .in_set(PhongSystems::Scenes),
            )
            .add_systems(
                PostUpdate,
                (
                    render::upload_phong_lights.after(render::gather_phong_lights),
                    render::upload_phong_palette,
                )
                    .in_set(PhongSystems::GatherLights),
            )
            .add_systems(
                PostUpdate,
                light::shadows::sync_shadow_stand_ins.before(TransformSystems::Propagate),
            )
            .add_systems(
                PostUpdate,
                (
                    material::warn_invalid_phong_materials,
                    material::drop_failed_textures,
                    material::checks::warn_degenerate_geometry,
                )
                    .chain()
                    .in_set(PhongSystems::ValidateMaterials),
            )
            .add_systems(
                PostUpdate,
                material::drop_oversized_textures.after(AssetEventSystems),
            )
            .init_resource::<material::RotatedMeshes>()
            .register_type::<material::PhongProvokedMesh>()
            .add_systems(
                PostUpdate,
                // Before the asset events go out, so that a copy made this
                // frame is prepared this frame.
                material::apply_provoking_vertex
                    .before(AssetEventSystems)
                    .before(VisibilitySystems::CalculateBounds),
            )
            .add_systems(
                PostUpdate,
                render::morph_refresh::refresh_morphed_meshes
                    .after(bevy::camera::visibility::VisibilitySystems::CheckVisibility),
            );
        self.add_assets_and_material(app);
    }
}

impl PhongPlugin {
    /// What needs Bevy's asset server and render plugin: the WGSL, the
    /// material, the scene asset and the three shared buffers.
    fn add_assets_and_material(&self, app: &mut App) {
        render::embed_shaders(app);
        app.add_plugins(MaterialPlugin::<PhongMaterial>::default())
            .register_asset_reflect::<PhongMaterial>()
            .add_systems(
                PostUpdate,
                material::respecialize_on_scene_change
                    .after(PhongSystems::GatherLights)
                    .after(check_entities_needing_specialization::<PhongMaterial>),
            )
            .init_asset::<scene::PhongScene>()
            .init_asset_loader::<scene::PhongSceneLoader>();

        // The buffers at their full, fixed size from the start.
        let (lights, words) =
            render::initial_buffers(app.world().resource::<PhongGatheredLights>());
        let palette = render::shared_buffer(
            render::palette_buffer(
                app.world().resource::<ColorIndexPalette>(),
                app.world().resource::<PhongGlobalLighting>().color_space,
                &mut reference::sanitize::Sanitizer::new(),
            ),
            0,
        );
        let mut buffers = app.world_mut().resource_mut::<Assets<ShaderBuffer>>();
        for (handle, buffer) in [
            (&render::PHONG_LIGHTS_BUFFER, lights),
            (&render::PHONG_LIGHT_GRID_BUFFER, words),
            (&render::PHONG_PALETTE_BUFFER, palette),
        ] {
            buffers
                .insert(handle, buffer)
                .expect("a UUID asset id is always valid");
        }
        // Shadow maps need a renderer: without one (a CPU-only app) no
        // stand-in is spawned (Bevy's render-world sync of a despawned light
        // needs the render app).
        if app.get_sub_app(RenderApp).is_some() {
            app.init_resource::<light::shadows::ShadowMapsRendered>();
        }
        // Changed lights are written into those buffers in place, only what
        // is in use.
        if let Some(render_app) = app.get_sub_app_mut(RenderApp) {
            render_app
                .init_resource::<render::PendingLightUpload>()
                .init_resource::<render::PendingPaletteUpload>()
                .init_resource::<material::PhongSceneKey>()
                .init_resource::<material::UnresolvedPhongMaterials>()
                .init_resource::<render::ShadowSources>()
                .add_systems(
                    ExtractSchedule,
                    (
                        render::extract_phong_light_upload,
                        render::extract_phong_palette_upload,
                        material::extract_phong_scene_key,
                        render::extract_shadow_sources,
                    ),
                )
                .add_systems(
                    Render,
                    (
                        material::collect_unresolved_phong_materials
                            .in_set(RenderSystems::PrepareAssets)
                            .before(prepare_erased_assets::<MeshMaterial3d<PhongMaterial>>),
                        material::resolve_phong_material_keys
                            .in_set(RenderSystems::PrepareAssets)
                            .after(prepare_erased_assets::<MeshMaterial3d<PhongMaterial>>),
                        render::tag_directional_stand_ins
                            .in_set(RenderSystems::CreateViews)
                            .before(bevy::pbr::prepare_lights),
                        (
                            (render::write_phong_light_upload, render::write_shadow_words).chain(),
                            render::write_phong_palette_upload,
                        )
                            .in_set(RenderSystems::PrepareResources),
                    ),
                );
        }
    }
}
