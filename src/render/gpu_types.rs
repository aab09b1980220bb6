//! The layout of the light buffer, mirrored by `phong_types.wgsl`.

use bevy::{
    math::{UVec3, Vec3},
    render::render_resource::ShaderType,
};

use crate::reference::{Light, LightKind};

/// Bits of [`GpuPhongLights::flags`]; the same constants are in `phong_types.wgsl`.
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
    /// The equation works on display (sRGB-encoded) values.
    pub const DISPLAY_SPACE: u32 = 1 << 5;
}

/// `GpuPhongLight::kind` of a point light.
pub const KIND_POINT: u32 = 0;
/// `GpuPhongLight::kind` of a directional light.
pub const KIND_DIRECTIONAL: u32 = 1;
/// `GpuPhongLight::kind` of a spot light.
pub const KIND_SPOT: u32 = 2;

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
        }
    }
}

/// The whole light buffer: scene-wide values, where the
/// [`LightGrid`](super::LightGrid) is, then the lights.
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
    /// Always `capacity` entries long, so the buffer never changes size.
    #[shader(size(runtime))]
    pub lights: Vec<GpuPhongLight>,
}
