#define_import_path bevy_phong::bindings

#import bevy_phong::types::{PhongLights, PhongMaterial, PhongPalette}

// Binding numbers mirror `PhongMaterialBindings` in `src/material.rs`.
@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> material: PhongMaterial;
@group(#{MATERIAL_BIND_GROUP}) @binding(1) var diffuse_texture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(2) var diffuse_sampler: sampler;
@group(#{MATERIAL_BIND_GROUP}) @binding(3) var<storage, read> lights: PhongLights;
// The light grid: per cell (offset, count) into this same array, then the
// global list and the cells' lists of indices into `lights.lights`.
@group(#{MATERIAL_BIND_GROUP}) @binding(4) var<storage, read> light_grid: array<u32>;
// The texture maps: tangent-space normals (linear), emission and specular
// reflectivity (sRGB).
@group(#{MATERIAL_BIND_GROUP}) @binding(5) var normal_map: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(6) var normal_map_sampler: sampler;
@group(#{MATERIAL_BIND_GROUP}) @binding(7) var emissive_texture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(8) var emissive_sampler: sampler;
@group(#{MATERIAL_BIND_GROUP}) @binding(9) var specular_texture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(10) var specular_sampler: sampler;
// The palette colour-index mode shows its indices through.
@group(#{MATERIAL_BIND_GROUP}) @binding(11) var<storage, read> palette: PhongPalette;
