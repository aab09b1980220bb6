//! A material's back faces under two-sided lighting (OpenGL's
//! `glMaterial(GL_BACK, …)`): their own reflectivities, shininess and colour
//! indices.

use bevy::prelude::*;

use crate::{
    material::{DEFAULT_SHININESS, PhongMaterial},
    reference::{self, SpecularModel, color_index::ColorIndices, sanitize::Sanitizer},
    settings::PhongColorSpace,
};

/// The colours a [`PhongMaterial`](crate::PhongMaterial)'s back faces are
/// lit with under two-sided lighting
/// ([`PhongGlobalLighting::two_sided`](crate::PhongGlobalLighting::two_sided)),
/// OpenGL's back material: `K_A`, `K_D`, `K_S`, `n`, `I_E` and the colour
/// indices, with the reversed normal. Without two-sided lighting (OpenGL's
/// rule) and on a material that is not double-sided (no back face is
/// drawn) it is not used. What the front material has besides (the alpha,
/// the specular model, the maps, which multiply both faces' colours, the
/// vertex colours' mode) is shared; a metallic-roughness texture
/// ([`PhongMaterial::metallic_roughness`](crate::PhongMaterial::metallic_roughness))
/// works out the front's reflectivities only.
#[derive(Reflect, Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[reflect(Default, Debug, Clone, PartialEq)]
// A scene file's `back: Some(diffuse: (0.2, 0.4, 0.9), ..)`.
#[serde(deny_unknown_fields, default)]
pub struct PhongBackMaterial {
    /// `K_A` of the back. Default `srgb(0.8, 0.8, 0.8)`, as the front's.
    #[serde(with = "crate::file_values::srgb")]
    pub ambient: Color,
    /// `K_D` of the back (its alpha is not used: the front's is the
    /// material's). Default `srgb(0.8, 0.8, 0.8)`.
    #[serde(with = "crate::file_values::srgb")]
    pub diffuse: Color,
    /// `K_S` of the back. Default `srgb(0.5, 0.5, 0.5)`.
    #[serde(with = "crate::file_values::srgb")]
    pub specular: Color,
    /// `n` of the back, `>= 0`. Default [`DEFAULT_SHININESS`].
    pub shininess: f32,
    /// `I_E` of the back. Default black.
    #[serde(with = "crate::file_values::srgb")]
    pub emissive: Color,
    /// The back's colour indices `a_m`, `d_m`, `s_m` (colour-index mode);
    /// `None` (the default): the front's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color_indices: Option<ColorIndices>,
}

impl Default for PhongBackMaterial {
    /// The front material's defaults ([`PhongMaterial::default`]), the
    /// front's colour indices.
    fn default() -> Self {
        let front = PhongMaterial::default();
        Self {
            ambient: front.ambient,
            diffuse: front.diffuse,
            specular: front.specular,
            shininess: front.shininess,
            emissive: front.emissive,
            color_indices: None,
        }
    }
}

impl From<Color> for PhongBackMaterial {
    /// A back with `K_A = K_D = color`, the other fields at their defaults.
    fn from(color: Color) -> Self {
        Self {
            ambient: color,
            diffuse: color,
            ..default()
        }
    }
}

impl PhongBackMaterial {
    /// The sanitized reflectivities in `space` with the front's specular
    /// model (problems go to `s`, named `back.…`).
    pub fn to_reference(
        &self,
        space: PhongColorSpace,
        specular_model: SpecularModel,
        s: &mut Sanitizer,
    ) -> reference::SurfaceMaterial {
        reference::SurfaceMaterial {
            ambient: s.color("back.ambient", space.rgb(self.ambient)),
            diffuse: s.color("back.diffuse", space.rgb(self.diffuse)),
            specular: s.color("back.specular", space.rgb(self.specular)),
            emissive: s.color("back.emissive", space.rgb(self.emissive)),
            shininess: s.non_negative("back.shininess", self.shininess, DEFAULT_SHININESS),
            specular_model,
        }
    }

    /// The colour indices, the front's `front` where it has none, each
    /// finite and `>= 0` (else the default's, with the problem in `s`).
    pub fn sanitized_color_indices(&self, front: ColorIndices, s: &mut Sanitizer) -> ColorIndices {
        let Some(c) = self.color_indices else {
            return front;
        };
        let d = ColorIndices::default();
        ColorIndices::new(
            s.non_negative("back.color_indices.ambient", c.ambient, d.ambient),
            s.non_negative("back.color_indices.diffuse", c.diffuse, d.diffuse),
            s.non_negative("back.color_indices.specular", c.specular, d.specular),
        )
    }
}
