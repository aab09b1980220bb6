//! What the diffuse texture multiplies: the ambient and diffuse terms (glTF's
//! base colour texture, three.js's `map`; the default), or, as OpenGL's
//! `GL_MODULATE` texturing does after lighting, the whole lit colour
//! (`GL_LIGHT_MODEL_COLOR_CONTROL`'s `GL_SINGLE_COLOR`) or all of it but the
//! highlight (`GL_SEPARATE_SPECULAR_COLOR`).

use bevy::math::Vec3;
use bevy::reflect::{Reflect, std_traits::ReflectDefault};

use super::{ShadedTerms, Texels};

/// What the diffuse texture `T` multiplies, with `E`, `A`, `D` and `S` the
/// emissive, ambient, diffuse and specular terms, `T_E`, `T_S` the emissive
/// and specular maps' texels (1 without):
///
/// | rule | colour |
/// |---|---|
/// | [`AmbientDiffuse`](Self::AmbientDiffuse) (default) | `E T_E + T (A + D) + S T_S` |
/// | [`SingleColor`](Self::SingleColor) | `T (E T_E + A + D + S T_S)` |
/// | [`SeparateSpecularColor`](Self::SeparateSpecularColor) | `T (E T_E + A + D) + S T_S` |
///
/// clamped to `[0, 1]`. Without a diffuse texture (`T = 1`) the three are
/// the same colour, but for Gouraud shading's clamp at the vertices
/// ([`ShadedTerms::folded`]). Colour-index mode and the debug views apply no
/// map, so no rule.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Serialize, serde::Deserialize,
)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum ColorControl {
    /// The texture multiplies `K_A` and `K_D` only: a coloured texture
    /// leaves the emission and a white highlight as they are (glTF, three.js,
    /// Bevy's `StandardMaterial`).
    #[default]
    AmbientDiffuse,
    /// OpenGL 1.1's `GL_MODULATE` (1.2's `GL_SINGLE_COLOR`): the texture
    /// multiplies the lit colour, the highlight included (a white highlight
    /// on a dark texel is dark).
    SingleColor,
    /// OpenGL 1.2's `GL_SEPARATE_SPECULAR_COLOR`: the texture multiplies the
    /// emissive, ambient and diffuse terms; the highlight is added after it.
    SeparateSpecularColor,
}

impl ColorControl {
    /// Whether the diffuse texture multiplies the emissive term.
    pub fn textures_emission(self) -> bool {
        self != Self::AmbientDiffuse
    }

    /// Whether the diffuse texture multiplies the specular term.
    pub fn textures_specular(self) -> bool {
        self == Self::SingleColor
    }

    /// The texels with which [`ShadedTerms::combine`] gives this rule's
    /// colour: the diffuse texture's own texel `texture` (in the working
    /// colour space; `texels.diffuse` may hold more, e.g. a vertex colour
    /// multiplying `K_A` and `K_D`) also multiplies the emissive texel, and
    /// under [`SingleColor`](Self::SingleColor) the specular one.
    pub fn texels(self, texels: Texels, texture: Vec3) -> Texels {
        Texels {
            emissive: if self.textures_emission() {
                texels.emissive * texture
            } else {
                texels.emissive
            },
            specular: if self.textures_specular() {
                texels.specular * texture
            } else {
                texels.specular
            },
            ..texels
        }
    }

    /// A short name for the inspector and the probe.
    pub fn label(self) -> &'static str {
        match self {
            Self::AmbientDiffuse => "texture × ambient and diffuse",
            Self::SingleColor => "single colour",
            Self::SeparateSpecularColor => "separate specular",
        }
    }
}

impl ShadedTerms {
    /// The parts as Gouraud shading clamps them at a vertex under `control`
    /// on a material with a diffuse texture: a term the texture multiplies
    /// and no map of its own (`emissive_map`, `specular_map`) is added to the
    /// ambient and diffuse part, so that the clamp is of their sum, as
    /// OpenGL clamps the vertex colour (one colour under `SINGLE_COLOR`, the
    /// primary and the secondary colours under `SEPARATE_SPECULAR_COLOR`)
    /// before the texture multiplies it. A part with a map of its own stays
    /// apart (its texel multiplies it per pixel). The unclamped colour is
    /// the same ([`combine`](Self::combine) with the rule's
    /// [`ColorControl::texels`], whose texels are 1 where there is no map).
    pub fn folded(self, control: ColorControl, emissive_map: bool, specular_map: bool) -> Self {
        let mut terms = self;
        if control.textures_emission() && !emissive_map {
            terms.ambient_diffuse += terms.emissive;
            terms.emissive = Vec3::ZERO;
        }
        if control.textures_specular() && !specular_map {
            terms.ambient_diffuse += terms.specular;
            terms.specular = Vec3::ZERO;
        }
        terms
    }
}
