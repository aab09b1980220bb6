//! Debug views: the quantities inside the equation drawn as pictures (key
//! `V` in the room), each evaluated where the shading mode evaluates the
//! equation (per pixel in Phong shading, per vertex and interpolated in
//! Gouraud shading, per face in flat shading).
//!
//! Every view is written as it is, `round(255 v)` per channel, whatever the
//! colour space, and without fog:
//!
//! | view | what a pixel shows |
//! |---|---|
//! | [`DebugView::Normals`] | the shading normal `N` (after two-sided reversal): `0.5 N + 0.5` |
//! | [`DebugView::NDotL`] | `sum max(N.L, 0)` over the lights that reach the point, clamped to 1 (grey) |
//! | [`DebugView::Attenuation`] | `sum att * spot` (with the range window) over the point and spot lights that reach it, clamped to 1 (grey; a directional light has none) |
//! | [`DebugView::Specular`] | `sum (V.R)^n` or `(N.H)^n` over them where `N.L > 0`, clamped to 1 (grey) |
//! | [`DebugView::LightCount`] | how many lights are walked for the point, as a [`heat_map`] |
//!
//! The sums take the lights as they are, not their colours or intensities,
//! and ignore the term toggles; the light-type toggles apply, so keys 1 to 3
//! isolate one kind of light (with several lights `N.L` soon sums past 1). On the GPU a
//! point or spot light is walked only within its reach (where it could still
//! bring more than its share of the cut-off: see
//! [`PhongGatheredLights::reach`](crate::PhongGatheredLights::reach)), so a
//! far, weak light is missing from the GPU's sums where the reference, which
//! takes every light, still counts its `N.L`. [`DebugView::LightCount`]
//! shows the lights the GPU's light grid lists; the CPU renderers, which walk
//! every light, show them all.

use bevy::reflect::{Reflect, std_traits::ReflectDefault};
use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::{
    Light, LightKind, Lighting, Material, SurfacePoint, Viewer, light_arrival, shading_normal,
    specular_factor,
};

/// What the picture shows: the lit scene, or one quantity of the equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, Serialize, Deserialize)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum DebugView {
    /// The picture: the illumination equation (the default).
    #[default]
    Off,
    /// The shading normal as a colour, `0.5 N + 0.5`.
    Normals,
    /// `sum max(N.L, 0)`, grey.
    NDotL,
    /// `sum att * spot`, grey.
    Attenuation,
    /// The specular factor `sum (V.R)^n` (or `(N.H)^n`), grey.
    Specular,
    /// The number of lights walked, a heat map.
    LightCount,
}

impl DebugView {
    /// Every view, in the order the cycle key visits them.
    pub const ALL: [Self; 6] = [
        Self::Off,
        Self::Normals,
        Self::NDotL,
        Self::Attenuation,
        Self::Specular,
        Self::LightCount,
    ];

    /// The next view in [`ALL`](Self::ALL), after the last the first.
    pub fn next(self) -> Self {
        let at = Self::ALL.iter().position(|&v| v == self).unwrap_or(0);
        Self::ALL[(at + 1) % Self::ALL.len()]
    }

    /// What the view shows, in a few words.
    pub fn label(self) -> &'static str {
        match self {
            Self::Off => "off (the picture)",
            Self::Normals => "normals",
            Self::NDotL => "N.L",
            Self::Attenuation => "attenuation x spot",
            Self::Specular => "specular factor",
            Self::LightCount => "lights walked (heat map)",
        }
    }
}

/// How many lights walked make the [`heat_map`] red.
pub const HEAT_MAP_FULL: usize = 16;

/// The colour of `count` lights walked: black for none, then from blue
/// (one) through green (half of [`HEAT_MAP_FULL`]) to red (all of it or
/// more): with `t = min(count / HEAT_MAP_FULL, 1)`, `(t, 1 - |2t - 1|, 1 - t)`.
pub fn heat_map(count: usize) -> Vec3 {
    if count == 0 {
        return Vec3::ZERO;
    }
    let t = (count as f32 / HEAT_MAP_FULL as f32).min(1.0);
    Vec3::new(t, 1.0 - (2.0 * t - 1.0).abs(), 1.0 - t)
}

/// The three sums of the grey views at one point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DebugSums {
    /// `sum max(N.L, 0)` over the lights that reach the point.
    pub n_dot_l: f32,
    /// `sum att * spot` over the point and spot lights among them.
    pub attenuation: f32,
    /// `sum (V.R)^n` (or `(N.H)^n`) over them, where `N.L > 0`.
    pub specular: f32,
}

/// The shading normal and the [`DebugSums`] at `point` seen from `eye`, with
/// the material's shininess and specular model.
pub fn debug_sums(
    material: &Material,
    lights: &[Light],
    lighting: &Lighting,
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
) -> (Vec3, DebugSums) {
    let v = eye.into().view_vector(point.position, point.normal);
    let n = shading_normal(point, v, lighting.two_sided);
    let mut sums = DebugSums::default();
    for light in lights
        .iter()
        .filter(|light| lighting.toggles.light_kind_enabled(light.kind))
    {
        let Some((l, factor)) = light_arrival(light, point.position) else {
            continue;
        };
        let n_dot_l = n.dot(l);
        if light.kind != LightKind::Directional {
            sums.attenuation += factor;
        }
        if n_dot_l > 0.0 {
            sums.n_dot_l += n_dot_l;
            sums.specular += specular_factor(material.specular_model, n, l, v, material.shininess);
        }
    }
    (n, sums)
}

/// What `view` shows at `point` ([`DebugView::Off`]: black; the picture is
/// the equation's), with `walked` the number of lights walked there (for
/// [`DebugView::LightCount`]).
pub fn debug_color(
    view: DebugView,
    material: &Material,
    lights: &[Light],
    lighting: &Lighting,
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
    walked: usize,
) -> Vec3 {
    let grey = |x: f32| Vec3::splat(x.clamp(0.0, 1.0));
    match view {
        DebugView::Off => Vec3::ZERO,
        DebugView::LightCount => heat_map(walked),
        _ => {
            let (n, sums) = debug_sums(material, lights, lighting, point, eye);
            match view {
                DebugView::Normals => 0.5 * n + Vec3::splat(0.5),
                DebugView::NDotL => grey(sums.n_dot_l),
                DebugView::Attenuation => grey(sums.attenuation),
                _ => grey(sums.specular),
            }
        }
    }
}
