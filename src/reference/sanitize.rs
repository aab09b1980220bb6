//! Bad input becomes a documented fallback and a warning, never a panic or a NaN.
//!
//! | input | fallback |
//! |---|---|
//! | a colour channel that is NaN, infinite or negative | `0` |
//! | an intensity that is NaN, infinite or negative | `0` (the light gives nothing) |
//! | an attenuation factor that is NaN, infinite or negative | `0` |
//! | attenuation factors that are all zero (division by zero) | `kc = 1, kl = kq = 0` (no attenuation) |
//! | a shininess that is NaN, infinite or negative | [`DEFAULT_SHININESS`](crate::material::DEFAULT_SHININESS) |
//! | a spot exponent that is NaN, infinite or negative | [`DEFAULT_SPOT_EXPONENT`](crate::light::DEFAULT_SPOT_EXPONENT) |
//! | a spot cut-off outside `(0°, 90°]` or NaN | 90° (the course's spot) |
//! | a zero-length or non-finite light direction (e.g. a zero scale) | straight down, `-Y` |
//! | a non-finite light position | the light is left out |
//! | a light `range` that is NaN, zero or negative | no range (the light reaches everywhere) |
//!
//! Each case is reported with one `warn!` per entity or asset (again only
//! after the component or asset changes).

use bevy::prelude::*;

/// Collects what was wrong with one component or asset while sanitizing it.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Sanitizer {
    problems: Vec<String>,
}

impl Sanitizer {
    /// A sanitizer that has found nothing yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// One human-readable line per problem found, with the fallback used.
    pub fn problems(&self) -> &[String] {
        &self.problems
    }

    /// Records a problem that has no value to replace (e.g. a light left out).
    pub fn report(&mut self, problem: String) {
        self.problems.push(problem);
    }

    /// Whether nothing was wrong.
    pub fn is_clean(&self) -> bool {
        self.problems.is_empty()
    }

    /// `rgb` with every NaN, infinite or negative channel replaced by 0.
    pub fn color(&mut self, field: &str, rgb: Vec3) -> Vec3 {
        let clean = Vec3::from_array(
            rgb.to_array()
                .map(|c| if c.is_finite() && c >= 0.0 { c } else { 0.0 }),
        );
        if clean != rgb {
            self.problems.push(format!(
                "`{field}` has a NaN, infinite or negative channel {rgb}; using {clean}"
            ));
        }
        clean
    }

    /// `value` if it is finite and `>= 0`, else `fallback`.
    pub fn non_negative(&mut self, field: &str, value: f32, fallback: f32) -> f32 {
        if value.is_finite() && value >= 0.0 {
            value
        } else {
            self.problems.push(format!(
                "`{field}` is {value}, not a finite number >= 0; using {fallback}"
            ));
            fallback
        }
    }

    /// Attenuation factors `(kc, kl, kq)` of the field `attenuation`: each
    /// finite and `>= 0`, not all zero.
    pub fn attenuation(&mut self, kc: f32, kl: f32, kq: f32) -> Vec3 {
        let clean = Vec3::new(
            self.non_negative("attenuation.constant", kc, 0.0),
            self.non_negative("attenuation.linear", kl, 0.0),
            self.non_negative("attenuation.quadratic", kq, 0.0),
        );
        if clean == Vec3::ZERO {
            self.problems.push(
                "`attenuation` is all zero (division by zero); using constant = 1, no attenuation"
                    .to_string(),
            );
            Vec3::X
        } else {
            clean
        }
    }

    /// The reach of a point or spot light: `range` if it is `> 0` (`+inf`
    /// included), `f32::INFINITY` (no limit) for `None` and for a NaN, zero or
    /// negative `range`.
    pub fn range(&mut self, field: &str, range: Option<f32>) -> f32 {
        match range {
            None => f32::INFINITY,
            Some(r) if r > 0.0 => r,
            Some(r) => {
                self.problems.push(format!(
                    "`{field}` is {r}, not a number > 0; using no range (the light reaches everywhere)"
                ));
                f32::INFINITY
            }
        }
    }

    /// The cosine of a spot cut-off angle in radians, which must lie in
    /// `(0, π/2]` or be π (180°, OpenGL's "not a spot": within 1e-5 rad, so
    /// that 180 degrees converted to radians counts): then
    /// [`NOT_A_SPOT_COS_CUTOFF`](crate::reference::NOT_A_SPOT_COS_CUTOFF),
    /// below every cosine.
    pub fn spot_cos_cutoff(&mut self, field: &str, angle: f32) -> f32 {
        if crate::reference::is_not_a_spot(angle) {
            crate::reference::NOT_A_SPOT_COS_CUTOFF
        } else if angle > 0.0 && angle < core::f32::consts::FRAC_PI_2 {
            angle.cos()
        } else {
            if angle != core::f32::consts::FRAC_PI_2 {
                self.problems.push(format!(
                    "`{field}` is {angle} rad, neither in (0, π/2] nor π (180°); using π/2 (90°)"
                ));
            }
            // Exactly 0: `cos(π/2)` in f32 is -4.4e-8, which would let the cone
            // reach a hair past 90°.
            0.0
        }
    }

    /// `direction` normalized, or `-Y` when it is zero-length or not finite.
    pub fn direction(&mut self, field: &str, direction: Vec3) -> Vec3 {
        let length = direction.length();
        if length.is_finite() && length > crate::reference::MIN_DISTANCE {
            direction / length
        } else {
            self.problems.push(format!(
                "`{field}` is {direction}, zero-length or not finite (a zero scale?); pointing the light straight down (-Y)"
            ));
            Vec3::NEG_Y
        }
    }

    /// Logs the problems found, if any, as one warning naming `what`.
    pub fn warn(&self, what: &str) {
        if !self.is_clean() {
            warn!("bevy_phong: {what}: {}", self.problems.join("; "));
        }
    }
}
