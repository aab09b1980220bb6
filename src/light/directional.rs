use bevy::{light::DirectionalLight, prelude::*};

use super::{DEFAULT_LIGHT_AMBIENT, DEFAULT_LIGHT_COLOR, DEFAULT_LIGHT_INTENSITY, LightColors};
use crate::{
    reference::{self, sanitize::Sanitizer},
    settings::PhongColorSpace,
};

/// A directional light (the sun, a light at infinity): intensity `I0` along
/// the entity's forward direction (`-Z` of its `GlobalTransform`), `I_L = I0`,
/// no attenuation.
#[derive(
    Component, Reflect, Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize,
)]
#[reflect(Component, Default, Debug, Clone, PartialEq)]
#[require(Transform, Visibility)]
// The fields of a scene file's light, each default the component's
// (`scene::format`).
#[serde(deny_unknown_fields, default)]
pub struct PhongDirectionalLight {
    /// Colour of `I0`. Default white.
    #[serde(with = "crate::file_values::srgb")]
    pub color: Color,
    /// Scalar multiplier of every colour of the light, `>= 0`. Default 1.
    pub intensity: f32,
    /// OpenGL-style per-light ambient colour (`GL_AMBIENT`), multiplied by
    /// `K_A` and `intensity`. Default black.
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
    /// specular terms, `SPEC.md` §7. Estimated from the cascaded shadow maps Bevy renders for a stand-in light ([`PhongShadowStandIn`](crate::PhongShadowStandIn); a `CascadeShadowConfig` on the light's entity sets the cascades).
    /// Default `false`: the course's model has no shadows.
    pub shadows: bool,
    /// How far (world units) the shadow-map lookup moves the point towards
    /// the light, against shadow acne (Bevy's `shadow_depth_bias`). Default
    /// 0.02 (`bevy::light::DirectionalLight::DEFAULT_SHADOW_DEPTH_BIAS`).
    pub shadow_depth_bias: f32,
    /// How far the lookup moves the point along its normal, in shadow-map
    /// texels at the point (Bevy's `shadow_normal_bias`). Default 1.8
    /// (`bevy::light::DirectionalLight::DEFAULT_SHADOW_NORMAL_BIAS`).
    pub shadow_normal_bias: f32,
}

impl Default for PhongDirectionalLight {
    fn default() -> Self {
        Self {
            color: DEFAULT_LIGHT_COLOR,
            intensity: DEFAULT_LIGHT_INTENSITY,
            ambient_color: DEFAULT_LIGHT_AMBIENT,
            diffuse_color: None,
            specular_color: None,
            shadows: false,
            shadow_depth_bias: DirectionalLight::DEFAULT_SHADOW_DEPTH_BIAS,
            shadow_normal_bias: DirectionalLight::DEFAULT_SHADOW_NORMAL_BIAS,
        }
    }
}

impl PhongDirectionalLight {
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
        let (_, direction) = super::light_pose(transform, s);
        super::finish_light(
            reference::Light {
                kind: reference::LightKind::Directional,
                position: Vec3::ZERO,
                direction,
                ambient,
                diffuse,
                specular,
                attenuation: Vec3::X,
                spot_exponent: 0.0,
                spot_cos_cutoff: -1.0,
                range: f32::INFINITY,
                smooth_range: false,
                shadows: self.shadows,
            },
            s,
        )
    }
}
