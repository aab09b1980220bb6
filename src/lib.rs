#![doc = include_str!("../README.md")]
//!
//! # Crate layout
//!
//! - [`reference`](mod@reference) — the equation on the CPU (glam only), the source of truth.
//! - [`light`] — [`PhongPointLight`], [`PhongDirectionalLight`], [`PhongSpotLight`], [`RangeFalloff`].
//! - [`material`] — [`PhongMaterial`].
//! - [`settings`] — [`PhongGlobalLighting`] (`I_AL`, two-sided lighting, colour space).
//! - [`shading`] — [`ShadingMode`] (flat, Gouraud, Phong) and the scene-wide [`PhongShading`].
//! - [`normals`] — vertex normals: the course's unweighted average, area and angle weighted.
//! - [`toggles`] and [`input`] — [`LightingToggles`] and the keys that flip them.
//! - [`sanitize`] — what bad input becomes.
//! - [`render`] — light gathering, the shared GPU light buffer, the light grid, the WGSL.
//! - [`headless`] — rendering to an image without a window.
//! - [`scene`] — scene files in RON, loaded as assets.

pub mod headless;
pub mod input;
pub mod light;
pub mod material;
pub mod normals;
pub mod reference;
pub mod render;
pub mod sanitize;
pub mod scene;
pub mod settings;
pub mod shading;
pub mod toggles;

pub use input::{KeyBinding, PhongAction, PhongKeyBindings};
pub use light::{
    Attenuation, PhongDirectionalLight, PhongPointLight, PhongSpotLight, RangeFalloff,
};
pub use material::{PhongMaterial, PhongMaterialKey, SpecularModel};
pub use render::PhongGatheredLights;
pub use settings::{PhongColorSpace, PhongGlobalLighting};
pub use shading::{PhongInterpolation, PhongShading, ShadingMode};
pub use toggles::{LightingToggle, LightingToggles};

/// `use bevy_phong::prelude::*;` brings the plugin, the lights, the material
/// and the settings into scope.
pub mod prelude {
    pub use crate::{
        Attenuation, LightingToggle, LightingToggles, PhongAction, PhongColorSpace,
        PhongDirectionalLight, PhongGlobalLighting, PhongInterpolation, PhongKeyBindings,
        PhongLightingPlugin, PhongMaterial, PhongPlugin, PhongPointLight, PhongShading,
        PhongSpotLight, PhongSystems, RangeFalloff, ShadingMode, SpecularModel,
    };
}

use bevy::{
    camera::visibility::VisibilitySystems, pbr::MaterialPlugin, prelude::*,
    render::storage::ShaderBuffer, transform::TransformSystems,
};

/// How many lights the GPU buffer holds by default.
pub const DEFAULT_MAX_LIGHTS: usize = 1024;

/// The system sets of the plugin, for ordering your systems against them.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PhongSystems {
    /// `Update`: key presses flip [`LightingToggles`] and cycle
    /// [`PhongShading`] ([`input::apply_key_bindings`]).
    Input,
    /// `PostUpdate`, after transform and visibility propagation: lights are
    /// gathered ([`render::gather_phong_lights`]) and, with [`PhongPlugin`],
    /// written to the GPU buffer ([`render::upload_phong_lights`]).
    GatherLights,
    /// `Update`: loaded or changed [`scene::PhongScene`] assets are spawned
    /// under their [`scene::PhongSceneRoot`] ([`scene::collect_phong_scene_changes`],
    /// [`scene::spawn_phong_scenes`]).
    Scenes,
    /// `PostUpdate`: invalid materials are reported, failed textures dropped,
    /// a changed [`PhongShading`] applied ([`material::warn_invalid_phong_materials`],
    /// [`material::drop_failed_textures`], [`shading::apply_phong_shading`]).
    ValidateMaterials,
}

/// The CPU side of the lighting, without rendering: the settings and toggles
/// resources, the key bindings and the light gathering into
/// [`PhongGatheredLights`]. [`PhongPlugin`] adds it; add it alone to use the
/// lights with the [`reference`](mod@reference) (a CPU ray tracer, tests) in an app without
/// a renderer.
///
/// Resources (all `init_resource`, so insert your own before or after):
/// [`PhongGlobalLighting`], [`LightingToggles`], [`PhongKeyBindings`],
/// [`PhongShading`], [`PhongGatheredLights`].
///
/// Systems:
/// - `Update`, [`PhongSystems::Input`]: [`input::apply_key_bindings`] (only
///   where `ButtonInput<KeyCode>` exists).
/// - `PostUpdate`, [`PhongSystems::GatherLights`]: [`render::gather_phong_lights`].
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
            .insert_resource(PhongGatheredLights::with_capacity(self.max_lights))
            .register_type::<PhongPointLight>()
            .register_type::<PhongDirectionalLight>()
            .register_type::<PhongSpotLight>()
            .register_type::<RangeFalloff>()
            .register_type::<PhongGlobalLighting>()
            .register_type::<LightingToggles>()
            .register_type::<PhongKeyBindings>()
            .register_type::<PhongShading>()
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
/// Bevy's `MaterialPlugin`), the shared GPU light buffer and the embedded WGSL.
/// Add it after `DefaultPlugins`.
///
/// On top of [`PhongLightingPlugin`]'s resources and systems it adds:
/// - the [`scene::PhongScene`] asset and its `.phong.ron` loader;
/// - `Update`, [`PhongSystems::Scenes`]: [`scene::collect_phong_scene_changes`]
///   and [`scene::spawn_phong_scenes`];
/// - `PostUpdate`, [`PhongSystems::GatherLights`], after gathering:
///   [`render::upload_phong_lights`] (rewrites the light buffer when lights,
///   toggles or settings changed).
/// - `PostUpdate`, [`PhongSystems::ValidateMaterials`]:
///   [`material::warn_invalid_phong_materials`],
///   [`material::drop_failed_textures`] and [`shading::apply_phong_shading`]
///   (re-specializes every material when [`PhongShading`] changed).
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
    /// ([`LightGridLimits::for_lights`](render::LightGridLimits::for_lights):
    /// about 390 KiB for 1024 lights).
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
        render::embed_shaders(app);
        app.add_plugins((
            PhongLightingPlugin {
                max_lights: self.max_lights,
            },
            MaterialPlugin::<PhongMaterial>::default(),
        ))
        .init_asset::<scene::PhongScene>()
        .init_asset_loader::<scene::PhongSceneLoader>()
        .init_resource::<scene::PendingPhongScenes>()
        .add_systems(
            Update,
            (
                scene::collect_phong_scene_changes,
                scene::spawn_phong_scenes,
            )
                .chain()
                .in_set(PhongSystems::Scenes),
        )
        .add_systems(
            PostUpdate,
            render::upload_phong_lights
                .in_set(PhongSystems::GatherLights)
                .after(render::gather_phong_lights),
        )
        .add_systems(
            PostUpdate,
            (
                material::warn_invalid_phong_materials,
                material::drop_failed_textures,
                shading::apply_phong_shading,
            )
                .in_set(PhongSystems::ValidateMaterials),
        );

        // Both buffers at their full, fixed size from the start.
        let mut scratch = render::UploadScratch::default();
        let (lights, words) = scratch.prepare(app.world().resource::<PhongGatheredLights>());
        let (lights, words) = (ShaderBuffer::from(lights), ShaderBuffer::from(words));
        let mut buffers = app.world_mut().resource_mut::<Assets<ShaderBuffer>>();
        for (handle, buffer) in [
            (&material::PHONG_LIGHTS_BUFFER, lights),
            (&material::PHONG_LIGHT_GRID_BUFFER, words),
        ] {
            buffers
                .insert(handle, buffer)
                .expect("a UUID asset id is always valid");
        }
    }
}
