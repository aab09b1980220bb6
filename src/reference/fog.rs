//! Fog, applied after the equation as OpenGL applies it (`GL_FOG`):
//! `C = f C_lit + (1 − f) C_fog`, with `f` from the distance `z` between the
//! eye and the point (OpenGL's "eye-coordinate distance", which Bevy's
//! `DistanceFog` uses too):
//!
//! | falloff | `f` | OpenGL |
//! |---|---|---|
//! | [`FogFalloff::Linear`] | `(end − z) / (end − start)` | `GL_LINEAR` |
//! | [`FogFalloff::Exponential`] | `e^(−density z)` | `GL_EXP` |
//! | [`FogFalloff::ExponentialSquared`] | `e^(−(density z)²)` | `GL_EXP2` |
//!
//! `f` is clamped to `[0, 1]`; the fog colour's alpha scales how much fog
//! there is (`1 − f` becomes `alpha (1 − f)`, as in Bevy). Bevy's
//! `Atmospheric` falloff (separate extinction and in-scattering per channel)
//! is supported as Bevy computes it.

use bevy::math::Vec3;
use bevy::reflect::{Reflect, std_traits::ReflectDefault};
use serde::{Deserialize, Serialize};

/// How fog thickens with distance: Bevy's `FogFalloff`, variant for variant
/// (the conversions both ways are below), as the reference and scene files
/// (`falloff: Linear(start: 5, end: 20)`) write it.
#[derive(Debug, Clone, Copy, PartialEq, Reflect, Serialize, Deserialize)]
#[reflect(Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub enum FogFalloff {
    /// No fog before `start`, full fog from `end` on, linear between.
    Linear {
        /// Where the fog starts.
        start: f32,
        /// Where it is complete.
        end: f32,
    },
    /// `f = e^(−density z)`.
    Exponential {
        /// Per world unit.
        density: f32,
    },
    /// `f = e^(−(density z)²)`.
    ExponentialSquared {
        /// Per world unit.
        density: f32,
    },
    /// Bevy's atmospheric fog: the lit colour fades by `e^(−extinction z)`
    /// and the fog colour grows by `1 − e^(−inscattering z)`, per channel.
    Atmospheric {
        /// Per channel, per world unit.
        extinction: Vec3,
        /// Per channel, per world unit.
        inscattering: Vec3,
    },
}

impl Default for FogFalloff {
    fn default() -> Self {
        Self::Linear {
            start: 0.0,
            end: 100.0,
        }
    }
}

impl From<&bevy::pbr::FogFalloff> for FogFalloff {
    fn from(falloff: &bevy::pbr::FogFalloff) -> Self {
        use bevy::pbr::FogFalloff as Bevy;
        match *falloff {
            Bevy::Linear { start, end } => Self::Linear { start, end },
            Bevy::Exponential { density } => Self::Exponential { density },
            Bevy::ExponentialSquared { density } => Self::ExponentialSquared { density },
            Bevy::Atmospheric {
                extinction,
                inscattering,
            } => Self::Atmospheric {
                extinction,
                inscattering,
            },
        }
    }
}

impl From<FogFalloff> for bevy::pbr::FogFalloff {
    fn from(falloff: FogFalloff) -> Self {
        match falloff {
            FogFalloff::Linear { start, end } => Self::Linear { start, end },
            FogFalloff::Exponential { density } => Self::Exponential { density },
            FogFalloff::ExponentialSquared { density } => Self::ExponentialSquared { density },
            FogFalloff::Atmospheric {
                extinction,
                inscattering,
            } => Self::Atmospheric {
                extinction,
                inscattering,
            },
        }
    }
}

/// Fog of one colour, in the working colour space.
#[derive(Debug, Clone, Copy, PartialEq, Default, Reflect)]
#[reflect(Debug, Clone, PartialEq, Default)]
pub struct Fog {
    /// `C_fog`.
    pub color: Vec3,
    /// How much the fog covers at most, `[0, 1]` (the fog colour's alpha).
    pub alpha: f32,
    /// How it thickens.
    pub falloff: FogFalloff,
}

/// The share `f` of the lit colour that a point at distance `z` keeps, for
/// the three OpenGL falloffs (for [`FogFalloff::Atmospheric`], the share of
/// the first channel's extinction).
pub fn fog_factor(falloff: &FogFalloff, z: f32) -> f32 {
    let f = match *falloff {
        FogFalloff::Linear { start, end } => {
            if end > start {
                (end - z) / (end - start)
            } else if z < end {
                1.0
            } else {
                0.0
            }
        }
        FogFalloff::Exponential { density } => (-density * z).exp(),
        FogFalloff::ExponentialSquared { density } => (-(density * z) * (density * z)).exp(),
        FogFalloff::Atmospheric { extinction, .. } => (-extinction.x * z).exp(),
    };
    if f.is_nan() { 1.0 } else { f.clamp(0.0, 1.0) }
}

/// `color` (clamped, lit) seen through `fog` at distance `z`.
pub fn apply_fog(color: Vec3, fog: &Fog, z: f32) -> Vec3 {
    let alpha = fog.alpha.clamp(0.0, 1.0);
    match fog.falloff {
        FogFalloff::Atmospheric {
            extinction,
            inscattering,
        } => {
            let fade = |k: f32| 1.0 - (-k * z).exp();
            let e = Vec3::new(fade(extinction.x), fade(extinction.y), fade(extinction.z));
            let i = Vec3::new(
                fade(inscattering.x),
                fade(inscattering.y),
                fade(inscattering.z),
            );
            color * (Vec3::ONE - e * alpha) + fog.color * i * alpha
        }
        _ => {
            let amount = alpha * (1.0 - fog_factor(&fog.falloff, z));
            color.lerp(fog.color, amount)
        }
    }
}
