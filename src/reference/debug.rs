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
//! | [`DebugView::Visibility`] | the mean shadow visibility `S` of the shadow-casting lights that light the point (`att * spot > 0`, `N.L > 0`), 1 where none does (grey; per pixel in every mode: a vertex cannot look up a shadow) |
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

use bevy::math::Vec3;
use bevy::reflect::{Reflect, std_traits::ReflectDefault};
use serde::{Deserialize, Serialize};

use super::{
    Light, LightKind, Lighting, SurfaceMaterial, SurfacePoint, Viewer, light_arrival,
    shading_normal, specular_factor,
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
    /// The visibility `S` of the shadow-casting lights, grey: its mean over
    /// those that reach the point with `N.L > 0` (white where none does).
    Visibility,
}

impl DebugView {
    /// Every view, in the order the cycle key visits them.
    pub const ALL: [Self; 7] = [
        Self::Off,
        Self::Normals,
        Self::NDotL,
        Self::Attenuation,
        Self::Specular,
        Self::LightCount,
        Self::Visibility,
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
            Self::Visibility => "shadow visibility S",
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
    material: &SurfaceMaterial,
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

/// The mean visibility `S` of the shadow-casting lights (with the shadow
/// toggle on) that light `point` (attenuation times spot factor above 0,
/// `N.L > 0`), each `visibility(i, light)`; 1 where none does
/// ([`DebugView::Visibility`]).
pub fn mean_visibility(
    lights: &[Light],
    lighting: &Lighting,
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
    mut visibility: impl FnMut(usize, &Light) -> f32,
) -> f32 {
    let v = eye.into().view_vector(point.position, point.normal);
    let n = shading_normal(point, v, lighting.two_sided);
    let (mut sum, mut count) = (0.0, 0usize);
    for (i, light) in lights.iter().enumerate() {
        if !(light.shadows && lighting.toggles.light_kind_enabled(light.kind)) {
            continue;
        }
        let Some((l, factor)) = light_arrival(light, point.position) else {
            continue;
        };
        if factor > 0.0 && n.dot(l) > 0.0 {
            sum += if lighting.toggles.shadows {
                visibility(i, light)
            } else {
                1.0
            };
            count += 1;
        }
    }
    if count == 0 { 1.0 } else { sum / count as f32 }
}

/// What `view` shows at `point` ([`DebugView::Off`]: black; the picture is
/// the equation's), with `walked` the number of lights walked there (for
/// [`DebugView::LightCount`]) and `visibility(i, light)` each shadow-casting
/// light's `S` there (for [`DebugView::Visibility`]).
#[allow(clippy::too_many_arguments)]
pub fn debug_color(
    view: DebugView,
    material: &SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
    walked: usize,
    visibility: impl FnMut(usize, &Light) -> f32,
) -> Vec3 {
    let grey = |x: f32| Vec3::splat(x.clamp(0.0, 1.0));
    match view {
        DebugView::Off => Vec3::ZERO,
        DebugView::LightCount => heat_map(walked),
        DebugView::Visibility => grey(mean_visibility(lights, lighting, point, eye, visibility)),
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
