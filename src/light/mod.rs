//! The three light sources of the course: point, directional and spot.
//!
//! Each is an ordinary component; position and direction come from the
//! entity's `GlobalTransform` (a light shines along its local `-Z`, its
//! "forward", as Bevy's own lights do). A light whose `InheritedVisibility` is
//! hidden gives no light.

mod attenuation;
mod directional;
mod point;
pub mod shadow_casters;
pub mod shadows;
mod spot;

pub use attenuation::Attenuation;
pub use directional::PhongDirectionalLight;
pub use point::PhongPointLight;
pub use shadow_casters::{
    DEFAULT_SHADOW_MAP_BYTES, PhongShadowBudget, PhongShadowCasters, SHADOW_TEXEL_BYTES,
};
pub use shadows::{CUBE_SPOT_CUTOFF, MAX_STAND_IN_RANGE, PhongLightStandIn, PhongShadowStandIn};
pub use spot::PhongSpotLight;

use bevy::prelude::*;

use crate::{
    reference::{self, sanitize::Sanitizer},
    settings::PhongColorSpace,
};

/// Default light colour: white, `srgb(1, 1, 1)` (written in sRGB, as scene
/// files write colours, so that a file's default is exactly this value).
pub const DEFAULT_LIGHT_COLOR: Color = Color::srgb(1.0, 1.0, 1.0);
/// Default intensity `I0` multiplier: 1.
pub const DEFAULT_LIGHT_INTENSITY: f32 = 1.0;
/// Default per-light ambient colour: black (no per-light ambient, as in the course).
pub const DEFAULT_LIGHT_AMBIENT: Color = Color::srgb(0.0, 0.0, 0.0);
/// Default spot exponent `e` in `(D . L')^e`: 1, the course's spot.
pub const DEFAULT_SPOT_EXPONENT: f32 = 1.0;
/// Default spot cut-off angle: 90° (`π/2` radians), the course's spot.
pub const DEFAULT_SPOT_CUTOFF: f32 = core::f32::consts::FRAC_PI_2;

/// How a point or spot light with a `range` ends there.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Deserialize, serde::Serialize,
)]
#[reflect(Debug, Clone, PartialEq, Default)]
pub enum RangeFalloff {
    /// The textbook attenuation, cut off at the range: exact, but it shows
    /// an edge wherever the light is still visible there.
    #[default]
    Hard,
    /// The attenuation times a window that reaches 0 at the range,
    /// `(1 - (d / range)^4)^2` ([`reference::range_window`]): no edge, as
    /// Bevy's own lights; not the textbook equation near the range.
    Smooth,
}

/// The colour fields every light has, borrowed for sanitizing.
pub(crate) struct LightColors {
    pub color: Color,
    pub intensity: f32,
    pub ambient_color: Color,
    pub diffuse_color: Option<Color>,
    pub specular_color: Option<Color>,
}

impl LightColors {
    /// Sanitized `(ambient, diffuse, specular)` intensities in `space`, each
    /// colour times `intensity`.
    pub(crate) fn resolve(&self, space: PhongColorSpace, s: &mut Sanitizer) -> (Vec3, Vec3, Vec3) {
        let intensity = s.non_negative("intensity", self.intensity, 0.0);
        let color = s.color("color", space.rgb(self.color));
        let ambient = s.color("ambient_color", space.rgb(self.ambient_color));
        let diffuse = match self.diffuse_color {
            Some(c) => s.color("diffuse_color", space.rgb(c)),
            None => color,
        };
        let specular = match self.specular_color {
            Some(c) => s.color("specular_color", space.rgb(c)),
            None => color,
        };
        (
            ambient * intensity,
            diffuse * intensity,
            specular * intensity,
        )
    }
}

/// Where a light is and where it points, from its `GlobalTransform`.
pub(crate) fn light_pose(transform: &GlobalTransform, s: &mut Sanitizer) -> (Vec3, Vec3) {
    let forward = transform.affine().matrix3 * Vec3::NEG_Z;
    (
        transform.translation(),
        s.direction("forward direction of the transform", forward),
    )
}

/// A light ready for the reference and the GPU, or `None` when its position is
/// not finite.
pub(crate) fn finish_light(light: reference::Light, s: &mut Sanitizer) -> Option<reference::Light> {
    if light.kind != reference::LightKind::Directional && !light.position.is_finite() {
        s.report(format!(
            "the position {} is not finite; the light is left out",
            light.position
        ));
        return None;
    }
    Some(light)
}
