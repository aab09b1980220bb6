//! The textbook model in a normal Bevy app: glTF scenes converted as they
//! load ([`gltf`](mod@gltf)), Bevy's own lights lighting `PhongMaterial`
//! ([`bevy_lights`]); and the other way, Bevy's `StandardMaterial` and
//! lights made from Phong ones, to compare the two ([`to_bevy`]).

pub mod bevy_lights;
pub mod gltf;
pub mod to_bevy;

pub use bevy_lights::PhongBevyLightsPlugin;
pub use gltf::{GltfMaterialMapping, GltfScope, PhongGltf, PhongGltfPlugin};
