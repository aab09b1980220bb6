#define_import_path bevy_phong::types

// Mirrors `src/render/gpu_types.rs` and `src/material.rs`.

const KIND_POINT: u32 = 0u;
const KIND_DIRECTIONAL: u32 = 1u;
const KIND_SPOT: u32 = 2u;

const FLAG_AMBIENT: u32 = 1u;
const FLAG_DIFFUSE: u32 = 2u;
const FLAG_SPECULAR: u32 = 4u;
const FLAG_EMISSIVE: u32 = 8u;
const FLAG_TWO_SIDED: u32 = 16u;
const FLAG_DISPLAY_SPACE: u32 = 32u;

// Same as `reference::MIN_DISTANCE` and `reference::MIN_ATTENUATION_DENOMINATOR`.
const MIN_DISTANCE: f32 = 1.0e-6;
const MIN_ATTENUATION_DENOMINATOR: f32 = 1.0e-6;

struct PhongLight {
    position: vec3<f32>,
    kind: u32,
    direction: vec3<f32>,
    spot_exponent: f32,
    ambient: vec3<f32>,
    spot_cos_cutoff: f32,
    diffuse: vec3<f32>,
    constant: f32,
    specular: vec3<f32>,
    linear: f32,
    quadratic: f32,
    // Beyond this distance the light is skipped (`reference::cutoff_range`).
    range: f32,
    // One over the range it fades out towards (`reference::range_window`);
    // 0 for a light that does not fade.
    window_inverse_range: f32,
}

struct PhongLights {
    // I_AL in the working colour space.
    ambient: vec3<f32>,
    count: u32,
    // The light grid (`src/render/light_grid.rs`): cubic cells from
    // `grid_origin`, `grid_dims` of them; no grid when `grid_dims.x` is 0.
    grid_origin: vec3<f32>,
    grid_inverse_cell_size: f32,
    grid_dims: vec3<u32>,
    flags: u32,
    // Where the global list starts in `light_grid`, and its length.
    grid_global_offset: u32,
    grid_global_count: u32,
    lights: array<PhongLight>,
}

struct PhongMaterial {
    linear_ambient: vec3<f32>,
    shininess: f32,
    linear_diffuse: vec3<f32>,
    linear_specular: vec3<f32>,
    linear_emissive: vec3<f32>,
    display_ambient: vec3<f32>,
    display_diffuse: vec3<f32>,
    display_specular: vec3<f32>,
    display_emissive: vec3<f32>,
}

// The material's reflectivities in the working colour space.
struct Reflectivities {
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    emissive: vec3<f32>,
    shininess: f32,
}
