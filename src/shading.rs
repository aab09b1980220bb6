//! Where the equation is evaluated: flat, Gouraud or Phong shading, per
//! material or for the whole scene at once; and whether it gives colours
//! (RGBA mode) or colour indices (OpenGL's colour-index mode).
//!
//! The mode is chosen by pipeline specialization (the material key becomes
//! shader defs), not by a branch evaluated for every fragment: a Gouraud
//! fragment only interpolates and writes a colour.

use bevy::prelude::*;

use crate::reference::{ColorControl, ViewerModel};
use crate::reference::{PhongInterpolation, ProvokingVertex, ShadingMode, debug::DebugView};

/// Scene-wide shading: an override of every material's [`ShadingMode`], the
/// interpolation and the colour mode.
///
/// Changing it re-specializes the meshes drawn with a
/// [`PhongMaterial`](crate::PhongMaterial) once; the render world resolves it
/// into the prepared materials' pipeline keys
/// ([`PhongSceneKey`](crate::PhongSceneKey)) and no material asset is
/// modified, so no bind group is prepared again. Each app has its own: two
/// apps in one process do not share it.
#[derive(
    Resource,
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    Default,
    Reflect,
    serde::Serialize,
    serde::Deserialize,
)]
#[reflect(Resource, Default, Debug, Clone, PartialEq, Hash)]
// A scene file's `shading: (mode: Some(Flat), ..)`.
#[serde(deny_unknown_fields, default)]
pub struct PhongShading {
    /// `Some(mode)`: every material is shaded in `mode`. `None` (the
    /// default): each material's own [`PhongMaterial::shading`](crate::PhongMaterial::shading).
    /// A scene file's `mode`.
    #[serde(rename = "mode")]
    pub override_mode: Option<ShadingMode>,
    /// Screen-linear (the default) or perspective-correct interpolation of
    /// Gouraud colours and Phong normals. World positions are always
    /// interpolated perspective-correctly.
    pub interpolation: PhongInterpolation,
    /// RGBA lighting (the default) or OpenGL's colour-index lighting
    /// ([`ColorMode::Index`]).
    pub color_mode: ColorMode,
    /// The picture (the default) or a debug view of one quantity of the
    /// equation ([`DebugView`]); a debug view replaces both colour modes.
    pub debug_view: DebugView,
    /// Which vertex of a triangle flat shading takes its values from: the
    /// first (the GPU's, the default) or OpenGL's last
    /// ([`ProvokingVertex::Last`]: drawn with rotated copies of the flat
    /// meshes, see [`PhongProvokedMesh`](crate::PhongProvokedMesh)).
    pub provoking_vertex: ProvokingVertex,
}

/// What the lighting computes: colours, or colour indices into the
/// [`ColorIndexPalette`](crate::palette::ColorIndexPalette).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Deserialize, serde::Serialize,
)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum ColorMode {
    /// RGBA mode: the illumination equation, a colour per channel.
    #[default]
    Rgba,
    /// OpenGL 1.x colour-index mode: each material's
    /// [`color_indices`](crate::PhongMaterial::color_indices), the lights'
    /// luminance, an index into the palette
    /// ([`reference::color_index`](crate::reference::color_index)).
    Index,
}

impl ColorMode {
    /// The other mode.
    pub fn toggled(self) -> Self {
        match self {
            Self::Rgba => Self::Index,
            Self::Index => Self::Rgba,
        }
    }

    /// "RGBA" or "colour index".
    pub fn label(self) -> &'static str {
        match self {
            Self::Rgba => "RGBA",
            Self::Index => "colour index",
        }
    }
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

/// Scene-wide settings one material keeps its own value of, whatever the
/// scene says ([`PhongMaterial::pinned`](crate::PhongMaterial::pinned)):
/// what lets two materials in one frame differ in a setting that is
/// otherwise the whole scene's, as a side-by-side comparison of that setting
/// needs. `None` (the default): the scene's value.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Deserialize, serde::Serialize,
)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
#[serde(deny_unknown_fields, default)]
pub struct PinnedShading {
    /// The local or infinite viewer instead of
    /// [`PhongGlobalLighting::viewer`](crate::PhongGlobalLighting::viewer)
    /// (a pipeline key: `PHONG_VIEWER_LOCAL` or `PHONG_VIEWER_INFINITE`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub viewer: Option<ViewerModel>,
    /// Screen-linear or perspective-correct interpolation instead of
    /// [`PhongShading::interpolation`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub interpolation: Option<PhongInterpolation>,
    /// What the diffuse texture multiplies instead of
    /// [`PhongGlobalLighting::color_control`](crate::PhongGlobalLighting::color_control)
    /// (a pipeline key: `PHONG_COLOR_SINGLE`, `PHONG_COLOR_SEPARATE_SPECULAR`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color_control: Option<ColorControl>,
}

impl PinnedShading {
    /// Whether nothing is pinned (the scene decides everything).
    pub fn is_none(&self) -> bool {
        *self == Self::default()
    }

    /// The viewer model under a scene whose own is `scene`.
    pub fn viewer_or(&self, scene: ViewerModel) -> ViewerModel {
        self.viewer.unwrap_or(scene)
    }

    /// The interpolation under a scene whose own is `scene`.
    pub fn interpolation_or(&self, scene: PhongInterpolation) -> PhongInterpolation {
        self.interpolation.unwrap_or(scene)
    }

    /// The colour control under a scene whose own is `scene`.
    pub fn color_control_or(&self, scene: ColorControl) -> ColorControl {
        self.color_control.unwrap_or(scene)
    }
}
