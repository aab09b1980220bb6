#define_import_path bevy_phong::bindings

#import bevy_phong::types::{PhongLights, PhongMaterial, PhongPalette}
#import bevy_phong::lighting::{is_non_finite, non_finite_components}

// Binding numbers mirror `PhongMaterialBindings` in `src/material.rs`.
@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> material: PhongMaterial;
@group(#{MATERIAL_BIND_GROUP}) @binding(1) var diffuse_texture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(2) var diffuse_sampler: sampler;
// The shared buffers (3, 4 and 11) are storage buffers, or uniform buffers of
// fixed size with PHONG_UNIFORM_BUFFERS (`render::shared_buffers`: WebGL2).
// The light grid: per cell (offset, count) into this same array, then the
// global list and the cells' lists of indices into `lights.lights`; read
// through `grid_word`.
#ifdef PHONG_UNIFORM_BUFFERS
@group(#{MATERIAL_BIND_GROUP}) @binding(3) var<uniform> lights: PhongLights;
// A uniform array's stride is 16 bytes: the words four by four.
@group(#{MATERIAL_BIND_GROUP}) @binding(4) var<uniform> light_grid: array<vec4<u32>, #{PHONG_UNIFORM_GRID_VEC4S}u>;
#else
@group(#{MATERIAL_BIND_GROUP}) @binding(3) var<storage, read> lights: PhongLights;
@group(#{MATERIAL_BIND_GROUP}) @binding(4) var<storage, read> light_grid: array<u32>;
#endif
// The texture maps: tangent-space normals (linear), emission and specular
// reflectivity (sRGB).
@group(#{MATERIAL_BIND_GROUP}) @binding(5) var normal_map: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(6) var normal_map_sampler: sampler;
@group(#{MATERIAL_BIND_GROUP}) @binding(7) var emissive_texture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(8) var emissive_sampler: sampler;
@group(#{MATERIAL_BIND_GROUP}) @binding(9) var specular_texture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(10) var specular_sampler: sampler;
// The palette colour-index mode shows its indices through.
#ifdef PHONG_UNIFORM_BUFFERS
@group(#{MATERIAL_BIND_GROUP}) @binding(11) var<uniform> palette: PhongPalette;
#else
@group(#{MATERIAL_BIND_GROUP}) @binding(11) var<storage, read> palette: PhongPalette;
#endif
// The ambient-occlusion map (linear; its red channel).
@group(#{MATERIAL_BIND_GROUP}) @binding(12) var occlusion_texture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(13) var occlusion_sampler: sampler;
// The metallic-roughness texture (linear; roughness in green, metalness in
// blue), read by both stages.
@group(#{MATERIAL_BIND_GROUP}) @binding(14) var metallic_roughness_texture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(15) var metallic_roughness_sampler: sampler;

// The occlusion factor of the occlusion map's red `red`
// (`reference::occlusion_factor`): 1 + strength (red - 1) in [0, 1]; a red
// that is not finite is 1.
fn occlusion_factor(red: f32) -> f32 {
    let r = select(red, 1.0, is_non_finite(red));
    return saturate(1.0 + material.occlusion_strength * (r - 1.0));
}

// A mesh UV as every map samples it: through the material's `uv_transform`
// (`PhongMaterial::uv_transform`, glTF's KHR_texture_transform).
fn map_uv(uv: vec2<f32>) -> vec2<f32> {
    return (material.uv_transform * vec3(uv, 1.0)).xy;
}

// A vertex colour as the equation takes it (`reference::usable_vertex_color`):
// a NaN or infinite component is 1 (the mesh's check warns of it), a
// negative one 0.
fn usable_vertex_color(color: vec4<f32>) -> vec4<f32> {
    return max(select(color, vec4(1.0), non_finite_components(color)), vec4(0.0));
}

// The material's alpha with the vertex colour's `a`
// (`reference::VertexColorMode::alpha`): times it (glTF's COLOR_0), the
// vertex's where the vertex colour is the diffuse colour (OpenGL's colour
// material), else the material's.
fn alpha_with_vertex(a: f32) -> f32 {
#ifdef PHONG_VERTEX_COLOR_DIFFUSE
    return a;
#else ifdef PHONG_VERTEX_COLOR_REPLACES
    return material.alpha;
#else
    return material.alpha * a;
#endif
}

// Word `i` of the light grid (`LightGrid::to_words`).
fn grid_word(i: u32) -> u32 {
#ifdef PHONG_UNIFORM_BUFFERS
    return light_grid[i / 4u][i % 4u];
#else
    return light_grid[i];
#endif
}
