//! Where the equation is evaluated: flat, Gouraud or Phong shading, per
//! material or for the whole scene at once.
//!
//! The mode is chosen by pipeline specialization (the material key becomes
//! shader defs), not by a branch evaluated for every fragment: a Gouraud
//! fragment only interpolates and writes a colour.

use core::sync::atomic::{AtomicU32, Ordering};

use bevy::prelude::*;

use crate::material::PhongMaterial;

/// Where the illumination equation is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Deserialize)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum ShadingMode {
    /// Once per face, with the face normal (from the triangle's geometry), at
    /// the face's first (provoking) vertex: the colour is constant across the face.
    Flat,
    /// At each vertex, with the vertex normal; the colours are interpolated
    /// across the triangle.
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Deserialize)]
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
/// Changing it re-specializes every [`PhongMaterial`] once (each is marked
/// modified on that frame only). Bevy computes a material's pipeline key from
/// the material alone, so the current value is mirrored in a process-wide
/// variable: apps that run side by side in one process share it.
#[derive(Resource, Debug, Clone, Copy, PartialEq, Eq, Default, Reflect)]
#[reflect(Resource, Default, Debug, Clone, PartialEq)]
pub struct PhongShading {
    /// `Some(mode)`: every material is shaded in `mode`. `None` (the
    /// default): each material's own [`PhongMaterial::shading`].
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

    fn encode(&self) -> u32 {
        let mode = match self.override_mode {
            None => 0,
            Some(ShadingMode::Flat) => 1,
            Some(ShadingMode::Gouraud) => 2,
            Some(ShadingMode::Phong) => 3,
        };
        let perspective = u32::from(self.interpolation == PhongInterpolation::Perspective);
        mode | perspective << 2
    }

    fn decode(bits: u32) -> Self {
        Self {
            override_mode: match bits & 3 {
                1 => Some(ShadingMode::Flat),
                2 => Some(ShadingMode::Gouraud),
                3 => Some(ShadingMode::Phong),
                _ => None,
            },
            interpolation: if bits & 4 != 0 {
                PhongInterpolation::Perspective
            } else {
                PhongInterpolation::ScreenLinear
            },
        }
    }
}

/// The process-wide mirror of [`PhongShading`], read where material keys are made.
static CURRENT_SHADING: AtomicU32 = AtomicU32::new(0);

/// The [`PhongShading`] material keys are made with.
pub fn current_shading() -> PhongShading {
    PhongShading::decode(CURRENT_SHADING.load(Ordering::Relaxed))
}

/// Mirrors a changed [`PhongShading`] for the material keys and marks every
/// [`PhongMaterial`] modified, so that each is specialized again.
///
/// Runs in `PostUpdate`, in [`PhongSystems::ValidateMaterials`](crate::PhongSystems::ValidateMaterials).
pub fn apply_phong_shading(
    shading: Res<PhongShading>,
    mut materials: ResMut<Assets<PhongMaterial>>,
) {
    let bits = shading.encode();
    if CURRENT_SHADING.swap(bits, Ordering::Relaxed) == bits {
        return;
    }
    let ids: Vec<_> = materials.ids().collect();
    for id in ids {
        if let Some(material) = materials.get_mut(id) {
            material.into_inner();
        }
    }
}
