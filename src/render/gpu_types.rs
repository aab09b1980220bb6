//! The layout of the GPU buffers, mirrored by `phong_types.wgsl`, and the
//! constants the WGSL gets from here as shader defs
//! ([`shader_constant_defs`]).

use bevy::{
    math::{Affine2, Mat3, UVec3, UVec4, Vec3, Vec4},
    render::render_resource::ShaderType,
    shader::ShaderDefVal,
};

use crate::limits::{
    MAX_SHADOW_CASTERS, UNIFORM_BUFFERS, UNIFORM_GRID_WORDS, UNIFORM_MAX_LIGHTS,
    UNIFORM_PALETTE_CAPACITY,
};
use crate::reference::{self, Light, LightKind, debug::DebugView};

/// Bits of [`GpuPhongLights::flags`]; `phong_types.wgsl` gets them as shader
/// defs ([`shader_constant_defs`]).
pub mod flags {
    /// The ambient terms are on.
    pub const AMBIENT: u32 = 1;
    /// The diffuse terms are on.
    pub const DIFFUSE: u32 = 1 << 1;
    /// The specular terms are on.
    pub const SPECULAR: u32 = 1 << 2;
    /// The emissive term is on.
    pub const EMISSIVE: u32 = 1 << 3;
    /// Two-sided lighting.
    pub const TWO_SIDED: u32 = 1 << 4;
    // (1 << 5 was the display colour space, now the pipeline key's
    // `PHONG_DISPLAY_SPACE`.)
    /// OpenGL's infinite viewer: `V` is the camera's backward axis.
    pub const INFINITE_VIEWER: u32 = 1 << 6;
    /// Shadows are on ([`LightingToggle::Shadows`](crate::LightingToggle::Shadows)).
    pub const SHADOWS: u32 = 1 << 7;
}

/// The fields of [`GpuPhongLight::shadow`]: where the light's shadow map is,
/// which slot of the fragment's visibilities holds its S and which
/// vertex-lighting slot it has. `phong_types.wgsl` gets them as shader defs
/// ([`shader_constant_defs`]).
pub mod shadow_word {
    /// The light's index in Bevy's clustered lights (its stand-in's, or the
    /// Bevy light's own): the `light_id` of `bevy_pbr::shadows`'s
    /// `fetch_point_shadow` and `fetch_spot_shadow`; for a directional
    /// light, its stand-in's tag (0: its own Bevy light).
    pub const INDEX_MASK: u32 = 0xffff;
    /// Where the caster slot plus one (0: none) starts, 5 bits: the light's
    /// place in the header's caster table ([`MAX_SHADOW_CASTERS`](crate::tools::gpu::MAX_SHADOW_CASTERS)),
    /// where the fragment stage keeps its S.
    pub const CASTER_SHIFT: u32 = 16;
    /// The caster slot's 5 bits, after [`CASTER_SHIFT`].
    pub const CASTER_MASK: u32 = 31;
    /// Where the source (below) starts.
    pub const SOURCE_SHIFT: u32 = 24;
    /// No shadow map (yet): the light reaches everywhere.
    pub const SOURCE_NONE: u32 = 0;
    /// A cube map: `fetch_point_shadow`.
    pub const SOURCE_CUBE: u32 = 1;
    /// A spot light's map: `fetch_spot_shadow`.
    pub const SOURCE_SPOT: u32 = 2;
    /// A directional light's cascades: the shader finds the Bevy directional
    /// light in the view's lights by the index bits, its stand-in's tag
    /// (`sun_disk_intensity` = minus the tag), or where they are 0 (a
    /// bridged Bevy light, the user's own) as the untagged one with shadows
    /// that shines the same way.
    pub const SOURCE_DIRECTIONAL: u32 = 3;
    /// Where the vertex-lighting slot plus one (0: none) starts, 3 bits.
    pub const SLOT_SHIFT: u32 = 28;
    /// The vertex-lighting slot's 3 bits, after [`SLOT_SHIFT`].
    pub const SLOT_MASK: u32 = 7;
    /// The bits of one entry of [`GpuPhongLights::shadow_slots`](super::GpuPhongLights::shadow_slots)
    /// (the light in a vertex-lighting slot plus one, two to a word).
    pub const SLOT_LIGHT_BITS: u32 = 16;
    /// The mask of one entry of `shadow_slots`.
    pub const SLOT_LIGHT_MASK: u32 = (1 << SLOT_LIGHT_BITS) - 1;
    /// The bits of each of the three counts in
    /// [`GpuPhongLights::caster_counts`](super::GpuPhongLights::caster_counts)'
    /// `w`: how many of the cube-map, spot-map and cascade casters (the
    /// first of each) are in a vertex-lighting slot.
    pub const SLOT_COUNT_BITS: u32 = 8;
    /// The light casts shadows (its `shadows` is on).
    pub const CASTS: u32 = 1 << 31;

    /// The word of a light that casts shadows, with source `source`, Bevy
    /// index `index` and vertex slot `slot`.
    pub fn encode(source: u32, index: u32, slot: Option<u32>) -> u32 {
        CASTS
            | (index & INDEX_MASK)
            | ((source & 3) << SOURCE_SHIFT)
            | (slot.map_or(0, |s| (s + 1) & SLOT_MASK) << SLOT_SHIFT)
    }

    /// The word with caster slot `caster` (`None`: no slot, S = 1).
    pub fn with_caster(word: u32, caster: Option<u32>) -> u32 {
        (word & !(CASTER_MASK << CASTER_SHIFT))
            | (caster.map_or(0, |c| (c + 1) & CASTER_MASK) << CASTER_SHIFT)
    }
}

/// Where the lights start in the light buffer: the size of its header
/// (`PhongLights` before `lights`, std430 and std140 alike).
pub const LIGHTS_HEADER_BYTES: u64 = 160;
/// Where the caster table ([`GpuPhongLights::caster_counts`] and
/// [`GpuPhongLights::caster_lights`]) is in the header: the render world
/// writes it there alone, with the lights' shadow words.
pub const CASTER_TABLE_OFFSET: u64 = 80;
/// One light's size in the light buffer ([`GpuPhongLight`]).
pub const LIGHT_BYTES: u64 = 96;
/// Where [`GpuPhongLight::shadow`] is in a light: the render world writes
/// it there alone when Bevy's index of the light's shadow map changes.
pub const LIGHT_SHADOW_OFFSET: u64 = 92;

/// How many shadow-casting lights the vertex-lighting modes shade with
/// their visibility (the reference's).
pub use crate::reference::visibility::VERTEX_SHADOW_SLOTS;

/// The number `PHONG_DEBUG_VIEW` carries for each [`DebugView`] (0 for
/// [`DebugView::Off`], which sets no def); `phong_types.wgsl` gets them as
/// `PHONG_DEBUG_*` shader defs.
pub fn debug_view_id(view: DebugView) -> u32 {
    match view {
        DebugView::Off => 0,
        DebugView::Normals => 1,
        DebugView::NDotL => 2,
        DebugView::Attenuation => 3,
        DebugView::Specular => 4,
        DebugView::LightCount => 5,
        DebugView::Visibility => 6,
    }
}

/// `GpuPhongLight::kind` of a point light.
pub const KIND_POINT: u32 = 0;
/// `GpuPhongLight::kind` of a directional light.
pub const KIND_DIRECTIONAL: u32 = 1;
/// `GpuPhongLight::kind` of a spot light.
pub const KIND_SPOT: u32 = 2;

/// The shader defs through which `phong_types.wgsl` gets the constants it
/// shares with Rust: the light kinds (`PHONG_KIND_*`), the [`flags`] bits
/// (`PHONG_FLAG_*`), the debug views' numbers ([`debug_view_id`],
/// `PHONG_DEBUG_*`) and the heat map's scale, and [`reference::MIN_DISTANCE`] and
/// [`reference::MIN_ATTENUATION_DENOMINATOR`] as the bits of their `f32`
/// (`PHONG_*_BITS`; shader defs carry no floats). The plugin loads the WGSL
/// module with them, so every shader that imports `bevy_phong::types` sees
/// the same values.
pub fn shader_constant_defs() -> Vec<ShaderDefVal> {
    let uint = |name: &str, value: u32| ShaderDefVal::UInt(name.into(), value);
    let mut defs = vec![
        uint("PHONG_KIND_POINT", KIND_POINT),
        uint("PHONG_KIND_DIRECTIONAL", KIND_DIRECTIONAL),
        uint("PHONG_KIND_SPOT", KIND_SPOT),
        uint("PHONG_FLAG_AMBIENT", flags::AMBIENT),
        uint("PHONG_FLAG_DIFFUSE", flags::DIFFUSE),
        uint("PHONG_FLAG_SPECULAR", flags::SPECULAR),
        uint("PHONG_FLAG_EMISSIVE", flags::EMISSIVE),
        uint("PHONG_FLAG_TWO_SIDED", flags::TWO_SIDED),
        uint("PHONG_FLAG_INFINITE_VIEWER", flags::INFINITE_VIEWER),
        uint("PHONG_FLAG_SHADOWS", flags::SHADOWS),
        uint("PHONG_SHADOW_INDEX_MASK", shadow_word::INDEX_MASK),
        uint("PHONG_SHADOW_SOURCE_SHIFT", shadow_word::SOURCE_SHIFT),
        uint("PHONG_SHADOW_SOURCE_CUBE", shadow_word::SOURCE_CUBE),
        uint("PHONG_SHADOW_SOURCE_SPOT", shadow_word::SOURCE_SPOT),
        uint(
            "PHONG_SHADOW_SOURCE_DIRECTIONAL",
            shadow_word::SOURCE_DIRECTIONAL,
        ),
        uint("PHONG_SHADOW_SLOT_SHIFT", shadow_word::SLOT_SHIFT),
        uint("PHONG_SHADOW_CASTER_SHIFT", shadow_word::CASTER_SHIFT),
        uint("PHONG_SHADOW_CASTER_MASK", shadow_word::CASTER_MASK),
        uint("PHONG_SHADOW_SLOT_MASK", shadow_word::SLOT_MASK),
        uint("PHONG_SLOT_LIGHT_BITS", shadow_word::SLOT_LIGHT_BITS),
        uint("PHONG_SLOT_LIGHT_MASK", shadow_word::SLOT_LIGHT_MASK),
        uint("PHONG_SLOT_COUNT_BITS", shadow_word::SLOT_COUNT_BITS),
        uint("PHONG_MAX_SHADOW_CASTERS", MAX_SHADOW_CASTERS as u32),
        uint(
            "PHONG_GRID_CELL_WORDS",
            crate::render::light_grid::CELL_WORDS,
        ),
        uint("PHONG_SHADOW_CASTS", shadow_word::CASTS),
        uint("PHONG_DEBUG_NORMALS", debug_view_id(DebugView::Normals)),
        uint("PHONG_DEBUG_N_DOT_L", debug_view_id(DebugView::NDotL)),
        uint(
            "PHONG_DEBUG_ATTENUATION",
            debug_view_id(DebugView::Attenuation),
        ),
        uint("PHONG_DEBUG_SPECULAR", debug_view_id(DebugView::Specular)),
        uint(
            "PHONG_DEBUG_LIGHT_COUNT",
            debug_view_id(DebugView::LightCount),
        ),
        uint(
            "PHONG_DEBUG_VISIBILITY",
            debug_view_id(DebugView::Visibility),
        ),
        uint(
            "PHONG_DEBUG_HEAT_MAP_FULL",
            reference::debug::HEAT_MAP_FULL as u32,
        ),
        uint("PHONG_MIN_DISTANCE_BITS", reference::MIN_DISTANCE.to_bits()),
        uint(
            "PHONG_MIN_ATTENUATION_DENOMINATOR_BITS",
            reference::MIN_ATTENUATION_DENOMINATOR.to_bits(),
        ),
        uint(
            "PHONG_MAX_SHININESS_BITS",
            reference::metallic_roughness::MAX_SHININESS.to_bits(),
        ),
        // The uniform path's array lengths (`render::UNIFORM_*`).
        uint("PHONG_UNIFORM_MAX_LIGHTS", UNIFORM_MAX_LIGHTS as u32),
        uint("PHONG_UNIFORM_GRID_VEC4S", UNIFORM_GRID_WORDS as u32 / 4),
        uint(
            "PHONG_UNIFORM_PALETTE_VEC4S",
            UNIFORM_PALETTE_CAPACITY as u32 / 4,
        ),
    ];
    if UNIFORM_BUFFERS {
        defs.push(ShaderDefVal::Bool("PHONG_UNIFORM_BUFFERS".into(), true));
    }
    defs
}

/// A [`PhongMaterial`](crate::PhongMaterial)'s uniform: its sanitized
/// reflectivities in both colour spaces, so that switching spaces touches
/// no material. Mirrors `PhongMaterial` in `phong_types.wgsl`.
#[derive(ShaderType, Debug, Clone, Copy, PartialEq, Default)]
pub struct GpuPhongMaterial {
    /// `K_A`, linear.
    pub linear_ambient: Vec3,
    /// `n`.
    pub shininess: f32,
    /// `K_D`, linear.
    pub linear_diffuse: Vec3,
    /// `K_S`, linear.
    pub linear_specular: Vec3,
    /// `I_E`, linear.
    pub linear_emissive: Vec3,
    /// `K_A`, display values.
    pub display_ambient: Vec3,
    /// `K_D`, display values.
    pub display_diffuse: Vec3,
    /// `K_S`, display values.
    pub display_specular: Vec3,
    /// `I_E`, display values.
    pub display_emissive: Vec3,
    /// The diffuse colour's alpha.
    pub alpha: f32,
    /// Pixels whose alpha is below this are not drawn (with
    /// `PHONG_ALPHA_MASK`).
    pub alpha_cutoff: f32,
    /// The colour indices `a_m`, `d_m`, `s_m` (colour-index mode).
    pub color_indices: Vec3,
    /// Every map's UVs go through it, as `(u, v, 1)`
    /// ([`PhongMaterial::uv_transform`](crate::PhongMaterial::uv_transform)).
    pub uv_transform: Mat3,
    /// The occlusion map's strength, finite
    /// ([`PhongMaterial::occlusion_strength`](crate::PhongMaterial::occlusion_strength)).
    pub occlusion_strength: f32,
    /// The metallic-roughness parameters (`PHONG_METALLIC_ROUGHNESS`,
    /// [`PhongMaterial::metallic_roughness`](crate::PhongMaterial::metallic_roughness)):
    /// the base colour factor, linear.
    pub base_color: Vec3,
    /// The metalness factor.
    pub metallic: f32,
    /// The dielectric's `F0`, linear.
    pub dielectric_reflectance: Vec3,
    /// The roughness factor.
    pub roughness: f32,
    /// `K_A = ambient_factor × K_D`.
    pub ambient_factor: f32,
    /// The back material's `K_A`, linear (with `PHONG_BACK_MATERIAL`,
    /// [`PhongMaterial::back`](crate::PhongMaterial::back); the front's
    /// without one).
    pub back_linear_ambient: Vec3,
    /// The back's `n`.
    pub back_shininess: f32,
    /// The back's `K_D`, linear.
    pub back_linear_diffuse: Vec3,
    /// The back's `K_S`, linear.
    pub back_linear_specular: Vec3,
    /// The back's `I_E`, linear.
    pub back_linear_emissive: Vec3,
    /// The back's `K_A`, display values.
    pub back_display_ambient: Vec3,
    /// The back's `K_D`, display values.
    pub back_display_diffuse: Vec3,
    /// The back's `K_S`, display values.
    pub back_display_specular: Vec3,
    /// The back's `I_E`, display values.
    pub back_display_emissive: Vec3,
    /// The back's colour indices.
    pub back_color_indices: Vec3,
}

impl GpuPhongMaterial {
    /// The uniform of a material given in both spaces (the shininess is the
    /// same in both), its alpha and alpha cut-off.
    pub fn new(
        linear: &reference::SurfaceMaterial,
        display: &reference::SurfaceMaterial,
        alpha: f32,
        alpha_cutoff: f32,
    ) -> Self {
        Self {
            linear_ambient: linear.ambient,
            shininess: linear.shininess,
            linear_diffuse: linear.diffuse,
            linear_specular: linear.specular,
            linear_emissive: linear.emissive,
            display_ambient: display.ambient,
            display_diffuse: display.diffuse,
            display_specular: display.specular,
            display_emissive: display.emissive,
            alpha,
            alpha_cutoff,
            color_indices: indices_vec3(reference::color_index::ColorIndices::default()),
            uv_transform: Mat3::IDENTITY,
            occlusion_strength: 1.0,
            base_color: Vec3::ZERO,
            metallic: 0.0,
            dielectric_reflectance: Vec3::ZERO,
            roughness: 0.0,
            ambient_factor: 0.0,
            back_linear_ambient: linear.ambient,
            back_shininess: linear.shininess,
            back_linear_diffuse: linear.diffuse,
            back_linear_specular: linear.specular,
            back_linear_emissive: linear.emissive,
            back_display_ambient: display.ambient,
            back_display_diffuse: display.diffuse,
            back_display_specular: display.specular,
            back_display_emissive: display.emissive,
            back_color_indices: indices_vec3(reference::color_index::ColorIndices::default()),
        }
    }

    /// The same with the back material given in both spaces and its colour
    /// indices (without one the back fields are the front's).
    pub fn with_back(
        mut self,
        linear: &reference::SurfaceMaterial,
        display: &reference::SurfaceMaterial,
        indices: reference::color_index::ColorIndices,
    ) -> Self {
        self.back_linear_ambient = linear.ambient;
        self.back_shininess = linear.shininess;
        self.back_linear_diffuse = linear.diffuse;
        self.back_linear_specular = linear.specular;
        self.back_linear_emissive = linear.emissive;
        self.back_display_ambient = display.ambient;
        self.back_display_diffuse = display.diffuse;
        self.back_display_specular = display.specular;
        self.back_display_emissive = display.emissive;
        self.back_color_indices = indices_vec3(indices);
        self
    }

    /// The same with the metallic-roughness parameters `parameters` (none:
    /// all zero, unread).
    pub fn with_metallic_roughness(
        mut self,
        parameters: Option<reference::metallic_roughness::MetallicRoughness>,
    ) -> Self {
        if let Some(p) = parameters {
            self.base_color = p.base_color;
            self.metallic = p.metallic;
            self.dielectric_reflectance = p.dielectric_reflectance;
            self.roughness = p.roughness;
            self.ambient_factor = p.ambient_factor;
        }
        self
    }

    /// The same with the occlusion map's strength `strength`.
    pub fn with_occlusion_strength(mut self, strength: f32) -> Self {
        self.occlusion_strength = strength;
        self
    }

    /// The same with the UV transform `transform`.
    pub fn with_uv_transform(mut self, transform: Affine2) -> Self {
        self.uv_transform = Mat3::from(transform);
        self
    }

    /// The same with the colour indices `indices`.
    pub fn with_color_indices(mut self, indices: reference::color_index::ColorIndices) -> Self {
        self.color_indices = indices_vec3(indices);
        self.back_color_indices = self.color_indices;
        self
    }
}

fn indices_vec3(indices: reference::color_index::ColorIndices) -> Vec3 {
    Vec3::new(indices.ambient, indices.diffuse, indices.specular)
}

/// One light as the shader reads it (96 bytes, std430).
#[derive(ShaderType, Debug, Clone, Copy, PartialEq, Default)]
pub struct GpuPhongLight {
    /// World position (point, spot).
    pub position: Vec3,
    /// 0 point, 1 directional, 2 spot.
    pub kind: u32,
    /// Unit direction the light travels along (directional, spot).
    pub direction: Vec3,
    /// Spot exponent `e`.
    pub spot_exponent: f32,
    /// Per-light ambient intensity.
    pub ambient: Vec3,
    /// Cosine of the spot cut-off angle.
    pub spot_cos_cutoff: f32,
    /// Diffuse intensity `I_L`.
    pub diffuse: Vec3,
    /// Attenuation `kc`.
    pub constant: f32,
    /// Specular intensity `I_L`.
    pub specular: Vec3,
    /// Attenuation `kl`.
    pub linear: f32,
    /// Attenuation `kq`.
    pub quadratic: f32,
    /// Beyond this distance the light is skipped (point and spot lights; see
    /// [`reference::cutoff_range`](crate::reference::cutoff_range)).
    pub range: f32,
    /// One over the light's own range where it fades out towards it
    /// ([`reference::range_window`](crate::reference::range_window)), 0
    /// where it does not.
    pub window_inverse_range: f32,
    /// Its shadow map and vertex slot ([`shadow_word`]); 0 for a light
    /// without shadows.
    pub shadow: u32,
}

impl GpuPhongLight {
    /// The light as the shader reads it, skipped beyond `range`.
    pub fn new(light: &Light, range: f32) -> Self {
        Self {
            position: light.position,
            kind: match light.kind {
                LightKind::Point => KIND_POINT,
                LightKind::Directional => KIND_DIRECTIONAL,
                LightKind::Spot => KIND_SPOT,
            },
            direction: light.direction,
            spot_exponent: light.spot_exponent,
            ambient: light.ambient,
            spot_cos_cutoff: light.spot_cos_cutoff,
            diffuse: light.diffuse,
            constant: light.attenuation.x,
            specular: light.specular,
            linear: light.attenuation.y,
            quadratic: light.attenuation.z,
            range,
            window_inverse_range: if light.smooth_range {
                1.0 / light.range
            } else {
                0.0
            },
            shadow: 0,
        }
    }
}

/// The whole light buffer: scene-wide values, where the
/// [`LightGrid`](crate::tools::gpu::LightGrid) is, then the lights.
#[derive(ShaderType, Debug, Clone, PartialEq, Default)]
pub struct GpuPhongLights {
    /// `I_AL`, the global ambient light, in the working colour space.
    pub ambient: Vec3,
    /// How many entries of `lights` are in use.
    pub count: u32,
    /// The grid's corner with the smallest coordinates.
    pub grid_origin: Vec3,
    /// One over the side of a grid cell.
    pub grid_inverse_cell_size: f32,
    /// Grid cells along x, y, z; zero when there is no grid (every point
    /// considers every light).
    pub grid_dims: UVec3,
    /// [`flags`] bits.
    pub flags: u32,
    /// Where the global light list starts in the grid buffer.
    pub grid_global_offset: u32,
    /// How many lights are on the global list.
    pub grid_global_count: u32,
    /// How many of the global list's lights are point lights (they come
    /// first) and how many directional lights (next; spot lights after
    /// them): the shader walks each kind in a loop of its own.
    pub grid_global_points: u32,
    /// See [`grid_global_points`](Self::grid_global_points).
    pub grid_global_directionals: u32,
    /// How many of `lights` are point lights (the first ones) and how many
    /// directional lights (next; spot lights after them): what the uniform
    /// path's vertex stage, which walks `lights` without the grid, needs.
    pub point_lights: u32,
    /// See [`point_lights`](Self::point_lights).
    pub directional_lights: u32,
    /// The lights in the [`VERTEX_SHADOW_SLOTS`] vertex-lighting slots, each
    /// as its index plus one in 16 bits (0: the slot is empty), two per word.
    pub shadow_slots: bevy::math::UVec2,
    /// How many lights of the caster table cast through a cube map (x), a
    /// spot light's map (y) and a directional light's cascades (z); `w`:
    /// how many of each (the first ones) are in a vertex-lighting slot,
    /// [`shadow_word::SLOT_COUNT_BITS`] bits each, the only ones the
    /// vertex-lighting modes look up. Written by the render world
    /// (`render::shadow_sources`).
    pub caster_counts: UVec4,
    /// The caster table: the light buffer's indices of the lights whose
    /// maps the fragment stage looks up, cube maps first, then spot maps,
    /// then cascades (the counts above), within each kind those in a
    /// vertex-lighting slot first, four per vector.
    pub caster_lights: [UVec4; MAX_SHADOW_CASTERS / 4],
    /// Always `capacity` entries long, so the buffer never changes size.
    #[shader(size(runtime))]
    pub lights: Vec<GpuPhongLight>,
}

/// The palette of colour-index mode as the shader reads it: its entries in
/// the working colour space, always [`PALETTE_CAPACITY`](crate::palette::PALETTE_CAPACITY)
/// long so that the buffer never changes size.
#[derive(ShaderType, Debug, Clone, PartialEq, Default)]
pub struct GpuPhongPalette {
    /// How many entries are in use (an index selects one of these).
    pub count: u32,
    /// The entries (`w` unused).
    #[shader(size(runtime))]
    pub colors: Vec<Vec4>,
}

impl GpuPhongPalette {
    /// The buffer's contents for `colors` (in the working colour space; those
    /// past the capacity are left out).
    pub fn new(colors: &[Vec3]) -> Self {
        let count = colors.len().min(crate::palette::PALETTE_CAPACITY);
        let mut entries: Vec<Vec4> = colors[..count].iter().map(|c| c.extend(1.0)).collect();
        entries.resize(crate::palette::PALETTE_CAPACITY, Vec4::ZERO);
        Self {
            count: count as u32,
            colors: entries,
        }
    }
}

/// The palette as the uniform path's shader reads it (`uniform_buffers`,
/// WebGL2): each entry its colour's display bytes `round(255 c)` (the
/// sRGB encoding of a linear colour) in one word, red in the low byte, four
/// entries to a vector; the shader decodes the bytes into the working
/// space. A colour on screen is its display bytes, so an entry drawn as it
/// is writes the same bytes as the storage path's floats (fog, which mixes
/// in the working space, may move one by 1/255).
#[derive(ShaderType, Debug, Clone, PartialEq, Default)]
pub struct GpuPhongPackedPalette {
    /// How many entries are in use.
    pub count: u32,
    /// The entries, four to a vector, [`UNIFORM_PALETTE_CAPACITY`] in all.
    #[shader(size(runtime))]
    pub words: Vec<UVec4>,
}

impl GpuPhongPackedPalette {
    /// The buffer's contents for `colors` in the working colour space
    /// (`display_space`: display values, else linear; those past the
    /// capacity are left out).
    pub fn new(colors: &[Vec3], display_space: bool) -> Self {
        let count = colors.len().min(UNIFORM_PALETTE_CAPACITY);
        let mut words = vec![UVec4::ZERO; UNIFORM_PALETTE_CAPACITY / 4];
        for (i, c) in colors[..count].iter().enumerate() {
            words[i / 4][i % 4] = packed_entry(*c, display_space);
        }
        Self {
            count: count as u32,
            words,
        }
    }
}

/// One entry's word: the colour's display bytes, red in the low byte, an
/// opaque alpha in the high one.
pub fn packed_entry(color: Vec3, display_space: bool) -> u32 {
    let byte = |i: f32| u32::from(reference::output_byte(i.clamp(0.0, 1.0), display_space));
    byte(color.x) | byte(color.y) << 8 | byte(color.z) << 16 | 0xff << 24
}
