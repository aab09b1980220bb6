#define_import_path bevy_phong::bindings

#import bevy_phong::types::{PhongLights, PhongMaterial}

// Binding numbers mirror `PhongMaterialBindings` in `src/material.rs`.
@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> material: PhongMaterial;
@group(#{MATERIAL_BIND_GROUP}) @binding(1) var diffuse_texture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(2) var diffuse_sampler: sampler;
@group(#{MATERIAL_BIND_GROUP}) @binding(3) var<storage, read> lights: PhongLights;
