//! glTF's metallic-roughness parameters read as the equation's
//! reflectivities, per texel: the mapping `interop::gltf` documents for a
//! material's factors, with a metallic-roughness texture's texel (roughness
//! in its green channel, metalness in its blue one) times the factors.
//!
//! `K_D = base (1 - m)`, `K_A = ambient_factor K_D`, `n = 2 / α² - 2` with
//! `α = r²` (kept in `[1, MAX_SHININESS]`), and
//! `K_S = min(F0 (n + 8) / 8, 1)` with `F0` the dielectric's reflectance
//! blended towards the base colour by `m`.

use bevy::math::Vec3;

/// The largest shininess a roughness maps to (a roughness of 0 reaches it).
pub const MAX_SHININESS: f32 = 10_000.0;

/// The reflectance at normal incidence of a dielectric without
/// `KHR_materials_specular`: glTF's 4 %.
pub const DIELECTRIC_REFLECTANCE: f32 = 0.04;

/// The Blinn-Phong exponent whose lobe matches Beckmann's of roughness
/// `α = roughness²` (Walter et al. 2007): `2 / α² - 2`, in
/// `[1, MAX_SHININESS]` (a roughness of 0, or one so small that `α²` is 0,
/// gives [`MAX_SHININESS`]). `roughness` is clamped to `[0, 1]` first.
pub fn shininess_for_roughness(roughness: f32) -> f32 {
    let roughness = roughness.clamp(0.0, 1.0);
    let alpha = roughness * roughness;
    let alpha_squared = alpha * alpha;
    if alpha_squared > 0.0 {
        (2.0 / alpha_squared - 2.0).clamp(1.0, MAX_SHININESS)
    } else {
        MAX_SHININESS
    }
}

/// A metallic-roughness material's parameters, linear (glTF's
/// `pbrMetallicRoughness`, with `KHR_materials_specular`'s factors in the
/// dielectric's reflectance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetallicRoughness {
    /// The base colour factor (`baseColorFactor.rgb`).
    pub base_color: Vec3,
    /// The metalness factor `metallicFactor`, in `[0, 1]`.
    pub metallic: f32,
    /// The perceptual roughness factor `roughnessFactor`, in `[0, 1]`.
    pub roughness: f32,
    /// `F0` of the dielectric: `0.04 × specularFactor × specularColorFactor`.
    pub dielectric_reflectance: Vec3,
    /// `K_A = ambient_factor × K_D`.
    pub ambient_factor: f32,
}

/// What [`MetallicRoughness::at_texel`] gives: the equation's
/// reflectivities at one texel, linear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TexelReflectivities {
    /// `K_A`.
    pub ambient: Vec3,
    /// `K_D`.
    pub diffuse: Vec3,
    /// `K_S`.
    pub specular: Vec3,
    /// `n`.
    pub shininess: f32,
}

impl MetallicRoughness {
    /// The reflectivities at a texel. `texel`: the metallic-roughness
    /// texture's (linear; `g` roughness, `b` metalness, each times its
    /// factor; `Vec3::ONE` where there is no texture). `base_texel`: what
    /// multiplies the base colour there (the base-colour texture's texel
    /// times the vertex colour; `Vec3::ONE` without either), which reaches
    /// the metal's `F0` only: `K_A` and `K_D` leave it out, for the diffuse
    /// texel multiplies them afterwards as in every material
    /// ([`Texels::diffuse`](super::Texels::diffuse)).
    ///
    /// With both texels 1 this is the factors' mapping exactly (the same
    /// operations in the same order).
    pub fn at_texel(&self, texel: Vec3, base_texel: Vec3) -> TexelReflectivities {
        let metallic = (self.metallic * texel.z).clamp(0.0, 1.0);
        let shininess = shininess_for_roughness(self.roughness * texel.y);
        let f0 = self
            .dielectric_reflectance
            .lerp(self.base_color * base_texel, metallic);
        let diffuse = self.base_color * (1.0 - metallic);
        TexelReflectivities {
            ambient: self.ambient_factor * diffuse,
            diffuse,
            specular: (f0 * (shininess + 8.0) / 8.0).min(Vec3::ONE),
            shininess,
        }
    }
}
