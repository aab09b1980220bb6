use bevy::{light::SpotLight, prelude::*};

use super::{
    Attenuation, DEFAULT_LIGHT_AMBIENT, DEFAULT_LIGHT_COLOR, DEFAULT_LIGHT_INTENSITY,
    DEFAULT_SPOT_CUTOFF, DEFAULT_SPOT_EXPONENT, LightColors, RangeFalloff,
};
use crate::{
    reference::{self, sanitize::Sanitizer},
    settings::PhongColorSpace,
};

/// A spot light (a desk lamp): intensity `I0` at the entity's position,
/// pointing along its forward direction `D` (`-Z` of its `GlobalTransform`),
/// `I_L = I0 * (D . L')^e / (kc + kl*d + kq*d^2)` inside the cut-off cone and 0
/// outside, with `L'` the unit vector from the light to the lit point.
///
/// The defaults (`e = 1`, cut-off 90°) are the course's spot.
#[derive(
    Component, Reflect, Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize,
)]
#[reflect(Component, Default, Debug, Clone, PartialEq)]
#[require(Transform, Visibility)]
// The fields of a scene file's light, each default the component's
// (`scene::format`).
#[serde(deny_unknown_fields, default)]
pub struct PhongSpotLight {
    /// Colour of `I0`. Default white.
    #[serde(with = "crate::file_values::srgb")]
    pub color: Color,
    /// Scalar multiplier of every colour of the light, `>= 0`. Default 1.
    pub intensity: f32,
    /// Attenuation factors `kc, kl, kq`. Default none (`1, 0, 0`).
    pub attenuation: Attenuation,
    /// Reach of the light in world units: surface points farther than this
    /// from it get nothing from it (a hard edge, part of the model: the CPU
    /// reference applies it too). Lets the renderer consider only the lights
    /// that reach a pixel, which is what makes many lights cheap; choose it
    /// where the attenuated light is negligible (see
    /// [`Attenuation::distance_at`]) or the edge shows. Default `None`: no
    /// limit, the textbook light.
    pub range: Option<f32>,
    /// Whether the light stops at its `range` (default) or fades out towards
    /// it. Ignored without a range.
    pub range_falloff: RangeFalloff,
    /// Spot exponent `e` (`GL_SPOT_EXPONENT`), `>= 0`. Default 1.
    pub exponent: f32,
    /// Cut-off half-angle in radians (`GL_SPOT_CUTOFF`), in `(0, π/2]`, or
    /// π (180°: OpenGL's "not a spot", light in every direction and the
    /// exponent ignored, as a point light lights; its shadows from a cube
    /// map). Another angle is π/2, with a warning. Default `π/2` (90°).
    #[serde(rename = "cutoff_degrees", with = "crate::file_values::degrees")]
    pub cutoff_angle: f32,
    /// OpenGL-style per-light ambient colour, multiplied by `K_A`,
    /// attenuation, spot factor and `intensity`. Default black.
    #[serde(rename = "ambient", with = "crate::file_values::srgb")]
    pub ambient_color: Color,
    /// Colour used by the diffuse term instead of `color`. Default `None`.
    #[serde(rename = "diffuse", with = "crate::file_values::srgb_option")]
    pub diffuse_color: Option<Color>,
    /// Colour used by the specular term instead of `color`. Default `None`.
    #[serde(rename = "specular", with = "crate::file_values::srgb_option")]
    pub specular_color: Option<Color>,
    /// Whether the light casts shadows: its visibility `S` (0 where
    /// something lies between it and the point) scales its diffuse and
    /// specular terms, `SPEC.md` §7. Estimated from a shadow map that Bevy renders for a stand-in light (a cube map beyond a 60° cut-off, see [`PhongShadowStandIn`](crate::PhongShadowStandIn)).
    /// Default `false`: the course's model has no shadows.
    pub shadows: bool,
    /// How far (world units) the shadow-map lookup moves the point towards
    /// the light, against shadow acne (Bevy's `shadow_depth_bias`). Default
    /// 0.02 (`bevy::light::SpotLight::DEFAULT_SHADOW_DEPTH_BIAS`).
    pub shadow_depth_bias: f32,
    /// How far the lookup moves the point along its normal, in shadow-map
    /// texels at the point (Bevy's `shadow_normal_bias`). Default 1.8
    /// (`bevy::light::SpotLight::DEFAULT_SHADOW_NORMAL_BIAS`).
    pub shadow_normal_bias: f32,
}

impl Default for PhongSpotLight {
    fn default() -> Self {
        Self {
            color: DEFAULT_LIGHT_COLOR,
            intensity: DEFAULT_LIGHT_INTENSITY,
            attenuation: Attenuation::NONE,
            range: None,
            range_falloff: RangeFalloff::Hard,
            exponent: DEFAULT_SPOT_EXPONENT,
            cutoff_angle: DEFAULT_SPOT_CUTOFF,
            ambient_color: DEFAULT_LIGHT_AMBIENT,
            diffuse_color: None,
            specular_color: None,
            shadows: false,
            shadow_depth_bias: SpotLight::DEFAULT_SHADOW_DEPTH_BIAS,
            shadow_normal_bias: SpotLight::DEFAULT_SHADOW_NORMAL_BIAS,
        }
    }
}

impl PhongSpotLight {
    /// The point light that lights as this spot does where its cut-off is
    /// 180° (OpenGL's "not a spot"): the same colours, intensity,
    /// attenuation, range, shadows and biases.
    pub fn as_point_light(&self) -> super::PhongPointLight {
        super::PhongPointLight {
            color: self.color,
            intensity: self.intensity,
            attenuation: self.attenuation,
            range: self.range,
            range_falloff: self.range_falloff,
            ambient_color: self.ambient_color,
            diffuse_color: self.diffuse_color,
            specular_color: self.specular_color,
            shadows: self.shadows,
            shadow_depth_bias: self.shadow_depth_bias,
            shadow_normal_bias: self.shadow_normal_bias,
        }
    }

    /// The sanitized light at `transform`, as the reference and the GPU use it.
    pub fn to_reference(
        &self,
        transform: &GlobalTransform,
        space: PhongColorSpace,
        s: &mut Sanitizer,
    ) -> Option<reference::Light> {
        let (ambient, diffuse, specular) = LightColors {
            color: self.color,
            intensity: self.intensity,
            ambient_color: self.ambient_color,
            diffuse_color: self.diffuse_color,
            specular_color: self.specular_color,
        }
        .resolve(space, s);
        let (position, direction) = super::light_pose(transform, s);
        let a = self.attenuation;
        super::finish_light(
            reference::Light {
                kind: reference::LightKind::Spot,
                position,
                direction,
                ambient,
                diffuse,
                specular,
                attenuation: s.attenuation(a.constant, a.linear, a.quadratic),
                // OpenGL ignores the exponent of a spot that is not one.
                spot_exponent: if reference::is_not_a_spot(self.cutoff_angle) {
                    0.0
                } else {
                    s.non_negative("exponent", self.exponent, DEFAULT_SPOT_EXPONENT)
                },
                spot_cos_cutoff: s.spot_cos_cutoff("cutoff_angle", self.cutoff_angle),
                range: s.range("range", self.range),
                smooth_range: self.range_falloff == RangeFalloff::Smooth,
                shadows: self.shadows,
            },
            s,
        )
    }
}
