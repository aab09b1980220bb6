#define_import_path bevy_phong::types

// Mirrors `src/render/gpu_types.rs`; the constants come from there as shader
// defs (`render::shader_constant_defs`), which the plugin attaches to this
// module.

const KIND_POINT: u32 = #{PHONG_KIND_POINT}u;
const KIND_DIRECTIONAL: u32 = #{PHONG_KIND_DIRECTIONAL}u;
const KIND_SPOT: u32 = #{PHONG_KIND_SPOT}u;

const FLAG_AMBIENT: u32 = #{PHONG_FLAG_AMBIENT}u;
const FLAG_DIFFUSE: u32 = #{PHONG_FLAG_DIFFUSE}u;
const FLAG_SPECULAR: u32 = #{PHONG_FLAG_SPECULAR}u;
const FLAG_EMISSIVE: u32 = #{PHONG_FLAG_EMISSIVE}u;
const FLAG_TWO_SIDED: u32 = #{PHONG_FLAG_TWO_SIDED}u;
const FLAG_INFINITE_VIEWER: u32 = #{PHONG_FLAG_INFINITE_VIEWER}u;
const FLAG_SHADOWS: u32 = #{PHONG_FLAG_SHADOWS}u;

// The fields of `PhongLight::shadow` (`render::shadow_word`).
const SHADOW_INDEX_MASK: u32 = #{PHONG_SHADOW_INDEX_MASK}u;
const SHADOW_SOURCE_SHIFT: u32 = #{PHONG_SHADOW_SOURCE_SHIFT}u;
const SHADOW_SOURCE_CUBE: u32 = #{PHONG_SHADOW_SOURCE_CUBE}u;
const SHADOW_SOURCE_SPOT: u32 = #{PHONG_SHADOW_SOURCE_SPOT}u;
const SHADOW_SOURCE_DIRECTIONAL: u32 = #{PHONG_SHADOW_SOURCE_DIRECTIONAL}u;
const SHADOW_SLOT_SHIFT: u32 = #{PHONG_SHADOW_SLOT_SHIFT}u;
const SHADOW_CASTER_SHIFT: u32 = #{PHONG_SHADOW_CASTER_SHIFT}u;
const SHADOW_CASTER_MASK: u32 = #{PHONG_SHADOW_CASTER_MASK}u;
const SHADOW_SLOT_MASK: u32 = #{PHONG_SHADOW_SLOT_MASK}u;
const SLOT_LIGHT_BITS: u32 = #{PHONG_SLOT_LIGHT_BITS}u;
const SLOT_LIGHT_MASK: u32 = #{PHONG_SLOT_LIGHT_MASK}u;
// The bits of each count of the caster table's slot counts (`caster_counts.w`).
const SLOT_COUNT_BITS: u32 = #{PHONG_SLOT_COUNT_BITS}u;
// Words per cell in the light grid's cell table (`light_grid::CELL_WORDS`):
// where its list starts, its point lights, its spot lights.
const GRID_CELL_WORDS: u32 = #{PHONG_GRID_CELL_WORDS}u;
// How many lights' visibilities a fragment keeps (`render::MAX_SHADOW_CASTERS`).
const MAX_SHADOW_CASTERS: u32 = #{PHONG_MAX_SHADOW_CASTERS}u;
const SHADOW_CASTS: u32 = #{PHONG_SHADOW_CASTS}u;

// The debug views (`PHONG_DEBUG_VIEW`), `render::debug_view_id`.
const DEBUG_NORMALS: u32 = #{PHONG_DEBUG_NORMALS}u;
const DEBUG_N_DOT_L: u32 = #{PHONG_DEBUG_N_DOT_L}u;
const DEBUG_ATTENUATION: u32 = #{PHONG_DEBUG_ATTENUATION}u;
const DEBUG_SPECULAR: u32 = #{PHONG_DEBUG_SPECULAR}u;
const DEBUG_LIGHT_COUNT: u32 = #{PHONG_DEBUG_LIGHT_COUNT}u;
const DEBUG_VISIBILITY: u32 = #{PHONG_DEBUG_VISIBILITY}u;
const DEBUG_HEAT_MAP_FULL: u32 = #{PHONG_DEBUG_HEAT_MAP_FULL}u;

// `reference::MIN_DISTANCE` and `reference::MIN_ATTENUATION_DENOMINATOR`,
// from the bits of the Rust `f32` (shader defs carry no floats, and WGSL
// constant expressions cannot bitcast).
fn min_distance() -> f32 {
    return bitcast<f32>(#{PHONG_MIN_DISTANCE_BITS}u);
}

fn min_attenuation_denominator() -> f32 {
    return bitcast<f32>(#{PHONG_MIN_ATTENUATION_DENOMINATOR_BITS}u);
}

// `reference::metallic_roughness::MAX_SHININESS`, likewise.
fn max_shininess() -> f32 {
    return bitcast<f32>(#{PHONG_MAX_SHININESS_BITS}u);
}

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
    // Its shadow map, caster slot and vertex slot (`render::shadow_word`);
    // 0 without shadows.
    shadow: u32,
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
    // How many of the global list's lights are point lights (first) and
    // directional lights (next; spot lights after them).
    grid_global_points: u32,
    grid_global_directionals: u32,
    // How many of `lights` are point lights (first) and directional lights
    // (next): the uniform path's vertex stage walks `lights` itself.
    point_lights: u32,
    directional_lights: u32,
    // The lights of the vertex-lighting shadow slots, index + 1 in 16 bits
    // (0: empty), slots 0 and 1 in `x`, 2 and 3 in `y`.
    shadow_slots: vec2<u32>,
    // The caster table (`render::shadow_sources`): how many of
    // `caster_lights` sample a cube map (x), a spot map (y), cascades (z),
    // how many of each (the first ones) are in a vertex-lighting slot (w,
    // SLOT_COUNT_BITS each), and the lights' indices in that order, four per
    // vector.
    caster_counts: vec4<u32>,
    caster_lights: array<vec4<u32>, #{PHONG_MAX_SHADOW_CASTERS}u / 4u>,
#ifdef PHONG_UNIFORM_BUFFERS
    lights: array<PhongLight, #{PHONG_UNIFORM_MAX_LIGHTS}u>,
#else
    lights: array<PhongLight>,
#endif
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
    // The diffuse colour's alpha, and the alpha below which a pixel is not
    // drawn (with PHONG_ALPHA_MASK).
    alpha: f32,
    alpha_cutoff: f32,
    // a_m, d_m, s_m of colour-index mode (`reference::color_index`).
    color_indices: vec3<f32>,
    // Every map's UVs go through it (KHR_texture_transform): (x, y, 1).
    uv_transform: mat3x3<f32>,
    // The occlusion map's strength: its factor is 1 + strength (red - 1)
    // (`reference::occlusion_factor`).
    occlusion_strength: f32,
    // The metallic-roughness parameters (PHONG_METALLIC_ROUGHNESS,
    // `reference::metallic_roughness::MetallicRoughness`), linear.
    base_color: vec3<f32>,
    metallic: f32,
    dielectric_reflectance: vec3<f32>,
    roughness: f32,
    ambient_factor: f32,
    // The back material (PHONG_BACK_MATERIAL, `PhongMaterial::back`): the
    // back faces' colours under two-sided lighting.
    back_linear_ambient: vec3<f32>,
    back_shininess: f32,
    back_linear_diffuse: vec3<f32>,
    back_linear_specular: vec3<f32>,
    back_linear_emissive: vec3<f32>,
    back_display_ambient: vec3<f32>,
    back_display_diffuse: vec3<f32>,
    back_display_specular: vec3<f32>,
    back_display_emissive: vec3<f32>,
    back_color_indices: vec3<f32>,
}

// The palette of colour-index mode (`ColorIndexPalette`), in the working
// colour space: `count` entries in use.
struct PhongPalette {
    count: u32,
#ifdef PHONG_UNIFORM_BUFFERS
    // Four entries to a vector, each its display bytes, red in the low
    // byte (`GpuPhongPackedPalette`).
    colors: array<vec4<u32>, #{PHONG_UNIFORM_PALETTE_VEC4S}u>,
#else
    colors: array<vec4<f32>>,
#endif
}

// The material's reflectivities in the working colour space.
struct Reflectivities {
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    emissive: vec3<f32>,
    shininess: f32,
}
