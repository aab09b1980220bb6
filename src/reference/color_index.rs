//! OpenGL 1.x colour-index lighting (the specification's section "Color
//! Index Lighting"; `../shared/SPEC.md` §6): the lecture's "available in both
//! color index and RGBA mode".
//!
//! A material has three colour indices instead of colours, `a_m`, `d_m` and
//! `s_m` ([`ColorIndices`]). The lights' diffuse and specular colours count
//! through their [`luminance`] `lum(c) = 0.30 R + 0.59 G + 0.11 B`:
//!
//! ```text
//! d  = sum_i att_i spot_i lum(diffuse_i) max(N.L_i, 0)
//! s  = sum_i att_i spot_i lum(specular_i) f_i (N.H_i)^n     (f_i = 1 where N.L_i > 0)
//! s' = min(s, 1)
//! c  = a_m + d (1 - s') (d_m - a_m) + s' (s_m - a_m),  at most s_m
//! ```
//!
//! and the index `c` selects a colour of a palette (a ramp from `a_m` to
//! `s_m`), rounded to the nearest entry ([`palette_entry`]).
//!
//! What differs from OpenGL, all documented choices:
//! - the specular factor is the material's [`SpecularModel`](super::SpecularModel):
//!   OpenGL's `(N.H)^n` with [`SpecularModel::Blinn`](super::SpecularModel::Blinn),
//!   the textbook `(V.R)^n` with the default;
//! - the diffuse and specular [`Toggles`](super::Toggles) and the light-kind
//!   toggles apply (`d` or `s` is 0 when its term is off); there is no
//!   ambient or emissive term in colour-index mode (`a_m` plays that part), so
//!   those toggles do nothing;
//! - texture maps are not applied (OpenGL leaves texturing in colour-index
//!   mode to the implementation);
//! - fog, where there is any, blends the palette's colour, as in RGBA mode.
//!
//! Gouraud shading interpolates the vertices' indices `c` (OpenGL's "the
//! lit colour index" per vertex), and each pixel rounds the interpolated
//! index; flat and Phong shading compute `c` per face or per pixel.

use bevy::math::Vec3;
use bevy::reflect::{Reflect, std_traits::ReflectDefault};
use serde::{Deserialize, Serialize};

use super::{
    Light, Lighting, SurfaceMaterial, SurfacePoint, Viewer, light_contribution, shading_normal,
};

/// OpenGL's luminance weights of red, green and blue for colour-index
/// lighting.
pub const LUMINANCE_WEIGHTS: Vec3 = Vec3::new(0.30, 0.59, 0.11);

/// `0.30 R + 0.59 G + 0.11 B`, the luminance through which a light's colour
/// counts in colour-index lighting.
pub fn luminance(color: Vec3) -> f32 {
    color.dot(LUMINANCE_WEIGHTS)
}

/// A material's three colour indices, OpenGL's `GL_COLOR_INDEXES`: where its
/// ramp in the palette starts (unlit), where full diffuse light takes it,
/// and where it ends (the highlight).
///
/// The default, `(0, 204, 255)`, suits the default palette (a grey ramp of
/// 256 entries, entry `i` the grey `i/255`): a default material (`K_D` 0.8,
/// so 204/255) looks in colour-index mode much as it does in RGBA mode.
#[derive(Debug, Clone, Copy, PartialEq, Reflect, Serialize, Deserialize)]
#[reflect(Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct ColorIndices {
    /// `a_m`, the index of an unlit surface.
    pub ambient: f32,
    /// `d_m`, the index full diffuse light gives.
    pub diffuse: f32,
    /// `s_m`, the index of a full highlight; the lit index is at most this.
    pub specular: f32,
}

impl Default for ColorIndices {
    fn default() -> Self {
        Self::new(0.0, 204.0, 255.0)
    }
}

impl ColorIndices {
    /// The indices `a_m`, `d_m`, `s_m`.
    pub const fn new(ambient: f32, diffuse: f32, specular: f32) -> Self {
        Self {
            ambient,
            diffuse,
            specular,
        }
    }

    /// `c = a_m + d (1 - s') (d_m - a_m) + s' (s_m - a_m)` with
    /// `s' = min(s, 1)`, at most `s_m`.
    pub fn lit_index(&self, sums: IndexSums) -> f32 {
        let s = sums.specular.min(1.0);
        let c = self.ambient
            + sums.diffuse * (1.0 - s) * (self.diffuse - self.ambient)
            + s * (self.specular - self.ambient);
        c.min(self.specular)
    }
}

/// The two sums colour-index lighting takes from the lights at a point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IndexSums {
    /// `d = sum att spot lum(diffuse) max(N.L, 0)`.
    pub diffuse: f32,
    /// `s = sum att spot lum(specular) f (N.H)^n` (not yet clamped).
    pub specular: f32,
}

/// `d` and `s` at `point` seen from `eye`, with the material's shininess and
/// specular model, the lighting's two-sided setting and toggles.
pub fn index_sums(
    material: &SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
) -> IndexSums {
    let v = eye.into().view_vector(point.position, point.normal);
    let n = shading_normal(point, v, lighting.two_sided);
    let toggles = &lighting.toggles;
    let mut sums = IndexSums::default();
    for light in lights
        .iter()
        .filter(|light| toggles.light_kind_enabled(light.kind))
    {
        // What the light brings is linear in its colours, so the luminance
        // of its contribution is the luminance of its colour times the same
        // factors.
        let c = light_contribution(
            light,
            point.position,
            n,
            v,
            material.shininess,
            material.specular_model,
        );
        sums.diffuse += luminance(c.diffuse);
        sums.specular += luminance(c.specular);
    }
    if !toggles.diffuse {
        sums.diffuse = 0.0;
    }
    if !toggles.specular {
        sums.specular = 0.0;
    }
    sums
}

/// The lit colour index at `point` (before rounding to a palette entry).
pub fn color_index(
    material: &SurfaceMaterial,
    indices: ColorIndices,
    lights: &[Light],
    lighting: &Lighting,
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
) -> f32 {
    indices.lit_index(index_sums(material, lights, lighting, point, eye))
}

/// The palette entry an index selects in a palette of `len` entries: the
/// nearest, `floor(c + 1/2)`, clamped to the palette (0 for NaN or an empty
/// palette).
pub fn palette_entry(index: f32, len: usize) -> usize {
    let rounded = (index + 0.5).floor();
    if rounded.is_nan() || rounded <= 0.0 || len == 0 {
        return 0;
    }
    (rounded as usize).min(len - 1)
}

/// The colour an index shows through `palette` (in the working colour
/// space); black for an empty palette.
pub fn palette_color(palette: &[Vec3], index: f32) -> Vec3 {
    palette
        .get(palette_entry(index, palette.len()))
        .copied()
        .unwrap_or(Vec3::ZERO)
}
