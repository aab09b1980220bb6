//! Where the equation is evaluated: flat, Gouraud or Phong shading, per
//! material or for the whole scene at once.
//!
//! The mode is chosen by pipeline specialization (the material key becomes
//! shader defs), not by a branch evaluated for every fragment: a Gouraud
//! fragment only interpolates and writes a colour.

use bevy::prelude::*;

/// Where the illumination equation is evaluated.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Deserialize, serde::Serialize,
)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum ShadingMode {
    /// Once per face: the equation with the face normal (from the triangle's
    /// geometry) at the face's first (provoking) vertex, so the colour is
    /// constant across the face. (The fragment stage evaluates it for every
    /// pixel of the face, each time with the same inputs: the normal from
    /// screen-space derivatives of the world position, the position of the
    /// provoking vertex.)
    Flat,
    /// At each vertex, with the vertex normal; the colour, clamped to
    /// `[0, 1]` at the vertex (as OpenGL clamps the vertex colour), is
    /// interpolated across the triangle. A textured material's vertex gives
    /// two colours, each clamped there: the ambient + diffuse part, which the
    /// texel multiplies per pixel, and the emissive + specular part (OpenGL's
    /// separate specular colour), added after; the sum is clamped again
    /// ([`reference::gouraud_textured_vertex_terms`](crate::reference::gouraud_textured_vertex_terms)).
    Gouraud,
    /// Normals are interpolated and renormalized, the equation runs per pixel.
    #[default]
    Phong,
}

impl ShadingMode {
    /// The three modes, in the order the cycle key visits them.
    pub const ALL: [Self; 3] = [Self::Flat, Self::Gouraud, Self::Phong];

    /// "flat", "Gouraud" or "Phong".
    pub fn label(self) -> &'static str {
        match self {
            Self::Flat => "flat",
            Self::Gouraud => "Gouraud",
            Self::Phong => "Phong",
        }
    }
}

/// How the values of the vertices are interpolated across a triangle.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Deserialize, serde::Serialize,
)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum PhongInterpolation {
    /// The course's scan-line interpolation: linear in screen space (WGSL's
    /// `@interpolate(linear)`), the formulas of
    /// [`reference::scanline_interpolate`](crate::reference::scanline_interpolate).
    #[default]
    ScreenLinear,
    /// Perspective-correct interpolation (WGSL's default), linear in world
    /// space. It differs from screen-linear where a triangle spans a range of
    /// depths, e.g. a large floor seen at a grazing angle.
    Perspective,
}

/// Scene-wide shading: an override of every material's [`ShadingMode`], and
/// the interpolation.
///
/// Changing it re-specializes every [`PhongMaterial`](crate::PhongMaterial)
/// once: the plugin resolves it into each material's
/// [`computed`](crate::PhongMaterial::computed) shading, which the pipeline
/// key reads ([`resolve_phong_shading`](crate::material::resolve_phong_shading)).
/// Each app has its own: two apps in one process do not share it.
#[derive(Resource, Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect)]
#[reflect(Resource, Default, Debug, Clone, PartialEq, Hash)]
pub struct PhongShading {
    /// `Some(mode)`: every material is shaded in `mode`. `None` (the
    /// default): each material's own [`PhongMaterial::shading`](crate::PhongMaterial::shading).
    pub override_mode: Option<ShadingMode>,
    /// Screen-linear (the default) or perspective-correct interpolation of
    /// Gouraud colours and Phong normals. World positions are always
    /// interpolated perspective-correctly.
    pub interpolation: PhongInterpolation,
}

impl PhongShading {
    /// The next override in the cycle: per material → flat → Gouraud → Phong →
    /// per material.
    pub fn cycle_override(&mut self) {
        self.override_mode = match self.override_mode {
            None => Some(ShadingMode::Flat),
            Some(ShadingMode::Flat) => Some(ShadingMode::Gouraud),
            Some(ShadingMode::Gouraud) => Some(ShadingMode::Phong),
            Some(ShadingMode::Phong) => None,
        };
    }

    /// The mode a material whose own mode is `own` is shaded in.
    pub fn effective_mode(&self, own: ShadingMode) -> ShadingMode {
        self.override_mode.unwrap_or(own)
    }
}
