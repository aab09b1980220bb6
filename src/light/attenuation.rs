use bevy::prelude::*;

/// Distance attenuation `1 / (kc + kl*d + kq*d^2)` of a point or spot light.
///
/// Each factor must be finite and `>= 0`, and not all may be zero; see
/// [`crate::reference::sanitize`] for the fallbacks.
#[derive(Debug, Clone, Copy, PartialEq, Reflect, serde::Serialize, serde::Deserialize)]
#[reflect(Debug, Clone, PartialEq, Default)]
// Written `(kc, kl, kq)` in scene files.
#[serde(from = "[f32; 3]", into = "[f32; 3]")]
pub struct Attenuation {
    /// `kc`, the constant factor. Default 1.
    pub constant: f32,
    /// `kl`, the factor of the distance `d` (per world unit). Default 0.
    pub linear: f32,
    /// `kq`, the factor of `d^2` (per square world unit). Default 0.
    pub quadratic: f32,
}

impl From<[f32; 3]> for Attenuation {
    /// `[kc, kl, kq]`.
    fn from([constant, linear, quadratic]: [f32; 3]) -> Self {
        Self::new(constant, linear, quadratic)
    }
}

impl From<Attenuation> for [f32; 3] {
    /// `[kc, kl, kq]`.
    fn from(a: Attenuation) -> Self {
        [a.constant, a.linear, a.quadratic]
    }
}

impl Attenuation {
    /// No attenuation: `kc = 1, kl = kq = 0`, OpenGL's default.
    pub const NONE: Self = Self::new(1.0, 0.0, 0.0);

    /// Attenuation with the factors `kc, kl, kq`.
    pub const fn new(constant: f32, linear: f32, quadratic: f32) -> Self {
        Self {
            constant,
            linear,
            quadratic,
        }
    }

    /// The distance at which the attenuation factor `1 / (kc + kl d + kq d^2)`
    /// has fallen to `fraction` (e.g. `1.0 / 256.0`): a natural
    /// [`range`](crate::PhongPointLight::range) for the light. 0 when it is
    /// below `fraction` already at the light, `f32::INFINITY` when it never
    /// falls (no `kl`, no `kq`) or `fraction` is not `> 0`.
    pub fn distance_at(&self, fraction: f32) -> f32 {
        if fraction.is_nan() || fraction <= 0.0 {
            return f32::INFINITY;
        }
        crate::reference::distance_where_denominator_reaches(
            Vec3::new(self.constant, self.linear, self.quadratic),
            1.0 / fraction,
        )
    }

    /// Physically-motivated inverse-square falloff: `kq = 1` only.
    pub const INVERSE_SQUARE: Self = Self::new(0.0, 0.0, 1.0);
}

impl Default for Attenuation {
    fn default() -> Self {
        Self::NONE
    }
}
