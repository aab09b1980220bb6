//! The plugin's system sets, for ordering an app's systems against them.

use bevy::prelude::*;

/// The system sets of the plugin, for ordering your systems against them.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PhongSystems {
    /// `Update`: key presses flip [`LightingToggles`](crate::LightingToggles) and cycle
    /// [`PhongShading`](crate::PhongShading) ([`apply_key_bindings`](crate::tools::systems::apply_key_bindings)).
    Input,
    /// `PostUpdate`, after transform and visibility propagation: lights are
    /// gathered ([`gather_phong_lights`](crate::tools::systems::gather_phong_lights)) and, with [`PhongPlugin`](crate::PhongPlugin),
    /// written to the GPU buffers ([`upload_phong_lights`](crate::tools::systems::upload_phong_lights)).
    GatherLights,
    /// `Update`: every [`PhongSceneRoot`](crate::scene::PhongSceneRoot) whose scene is loaded and not yet
    /// spawned (a new root, a changed handle, a reloaded file) spawns its
    /// copy ([`mark_reloaded_phong_scenes`](crate::tools::systems::mark_reloaded_phong_scenes),
    /// [`spawn_phong_scenes`](crate::tools::systems::spawn_phong_scenes)).
    Scenes,
    /// `PostUpdate`, before Bevy sends this frame's asset events: invalid
    /// materials are reported, the maps whose image failed to load dropped
    /// ([`warn_invalid_phong_materials`](crate::tools::systems::warn_invalid_phong_materials),
    /// [`drop_failed_textures`](crate::tools::systems::drop_failed_textures)),
    /// and degenerate meshes and transforms reported
    /// ([`warn_degenerate_geometry`](crate::tools::systems::warn_degenerate_geometry)).
    ValidateMaterials,
}
