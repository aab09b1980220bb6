//! What a mesh's vertex colour does to a material: multiply `K_A` and `K_D`
//! (glTF's `baseColor × COLOR_0`), or replace one of its colours (OpenGL's
//! `glColorMaterial`).

use bevy::math::Vec3;
use bevy::reflect::{Reflect, std_traits::ReflectDefault};

use super::SurfaceMaterial;

/// What a mesh's vertex colour does to the material it is drawn with:
/// glTF's `COLOR_0` multiplies `K_A`, `K_D` and the alpha (the default);
/// OpenGL's colour material (`glColorMaterial(face, mode)` with
/// `GL_COLOR_MATERIAL` on) makes it one of the material's colours instead.
/// Each shading mode takes the vertex colour as it interpolates the rest
/// (flat: the first vertex's; Gouraud: each vertex lit with its own; Phong:
/// interpolated), and a texture map still multiplies its part.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Serialize, serde::Deserialize,
)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum VertexColorMode {
    /// The colour multiplies `K_A` and `K_D` as a diffuse texel does, its
    /// alpha the material's (glTF's `baseColor × COLOR_0`).
    #[default]
    Multiply,
    /// `GL_EMISSION`: the colour is `I_E`; its alpha is not used.
    Emission,
    /// `GL_AMBIENT`: the colour is `K_A`; its alpha is not used.
    Ambient,
    /// `GL_DIFFUSE`: the colour is `K_D`, its alpha the diffuse alpha (the
    /// material's alpha is not used).
    Diffuse,
    /// `GL_SPECULAR`: the colour is `K_S`; its alpha is not used.
    Specular,
    /// `GL_AMBIENT_AND_DIFFUSE` (OpenGL's mode once `GL_COLOR_MATERIAL` is
    /// on): the colour is `K_A` and `K_D`, its alpha the diffuse alpha.
    AmbientAndDiffuse,
}

impl VertexColorMode {
    /// Every mode, `Multiply` first.
    pub const ALL: [Self; 6] = [
        Self::Multiply,
        Self::Emission,
        Self::Ambient,
        Self::Diffuse,
        Self::Specular,
        Self::AmbientAndDiffuse,
    ];

    /// Whether the colour replaces a colour of the material (every mode but
    /// `Multiply`).
    pub fn replaces(self) -> bool {
        self != Self::Multiply
    }

    /// `material` with the vertex colour `color` (in the working colour
    /// space) where this mode puts it; `Multiply` leaves the material as it
    /// is (the colour multiplies as a texel: [`tint`](Self::tint)).
    pub fn apply(self, material: &SurfaceMaterial, color: Vec3) -> SurfaceMaterial {
        let mut m = *material;
        match self {
            Self::Multiply => {}
            Self::Emission => m.emissive = color,
            Self::Ambient => m.ambient = color,
            Self::Diffuse => m.diffuse = color,
            Self::Specular => m.specular = color,
            Self::AmbientAndDiffuse => {
                m.ambient = color;
                m.diffuse = color;
            }
        }
        m
    }

    /// What multiplies `K_A` and `K_D` as a diffuse texel: the colour with
    /// `Multiply`, 1 with the others.
    pub fn tint(self, color: Vec3) -> Vec3 {
        if self.replaces() { Vec3::ONE } else { color }
    }

    /// The alpha of a material of alpha `material` with a vertex colour of
    /// alpha `vertex`: their product with `Multiply`, the vertex's where it
    /// is the diffuse colour, the material's otherwise.
    pub fn alpha(self, material: f32, vertex: f32) -> f32 {
        match self {
            Self::Multiply => material * vertex,
            Self::Diffuse | Self::AmbientAndDiffuse => vertex,
            Self::Emission | Self::Ambient | Self::Specular => material,
        }
    }
}
