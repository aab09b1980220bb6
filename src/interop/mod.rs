//! The textbook model in a normal Bevy app: glTF scenes converted as they
//! load ([`gltf`](mod@gltf)), Bevy's own lights lighting `PhongMaterial`
//! ([`bevy_lights`]).

pub mod bevy_lights;
pub mod gltf;

pub use bevy_lights::PhongBevyLightsPlugin;
pub use gltf::{GltfMaterialMapping, GltfScope, PhongGltf, PhongGltfPlugin};
