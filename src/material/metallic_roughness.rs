//! [`PhongMetallicRoughness`]: a metallic-roughness texture and the factors
//! it multiplies, from which a [`PhongMaterial`](super::PhongMaterial)'s
//! `K_A`, `K_D`, `K_S` and `n` are worked out per texel.

use bevy::prelude::*;

use crate::reference::{
    metallic_roughness::{DIELECTRIC_REFLECTANCE, MetallicRoughness},
    sanitize::Sanitizer,
};

/// glTF's `pbrMetallicRoughness` with its `metallicRoughnessTexture`: on a
/// [`PhongMaterial`](super::PhongMaterial), the reflectivities are worked
/// out per texel from these instead of taken from the material's `ambient`,
/// `diffuse`, `specular` and `shininess`
/// ([`reference::metallic_roughness`](crate::reference::metallic_roughness)):
/// with the texture's roughness `g` and metalness `b` at the point,
/// `m = metallic × b`, `r = roughness × g`, `K_D = base_color × (1 - m)`,
/// `K_A = ambient_factor × K_D`, `n = 2 / r⁴ - 2` (in `[1, 10 000]`) and
/// `K_S = min(F0 (n + 8) / 8, 1)`, `F0` the dielectric reflectance blended
/// by `m` towards the base colour times the diffuse texture's texel (and the
/// vertex colour): a metal's highlight takes the base colour texture's
/// colour. The diffuse texture still multiplies `K_A` and `K_D`, the
/// specular map `K_S`, as in every material.
///
/// Where it is read: per pixel in Phong and flat shading, at the vertex's
/// UV in Gouraud's and flat per-vertex shading (the vertex stage samples
/// the texture there, mip level 0); the shadow slots of those modes (the
/// lights whose shadows a vertex-lit mesh receives) take the texel at the
/// pixel. Colour-index mode and the debug views use the material's own
/// fields, as [`PhongGltfPlugin`](crate::interop::gltf::PhongGltfPlugin) sets
/// them from the factors alone. If the texture fails to load (or is larger
/// than the GPU takes), a warning is logged and the whole field is reset to
/// `None`: the material's own fields are drawn.
///
/// In scene files: `metallic_roughness: Some((base_color: (1, 1, 1),
/// metallic: 1, roughness: 0.5))` (colours as sRGB triples, as every file
/// colour; each field missing its default), its texture the material's
/// `metallic_roughness_texture` path.
#[derive(Reflect, Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[reflect(Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields, default)]
pub struct PhongMetallicRoughness {
    /// The metallic-roughness texture, a linear (not sRGB) image: roughness
    /// in green, metalness in blue (glTF's `metallicRoughnessTexture`; Bevy's
    /// glTF loader loads it linear). Default `Handle::default()`, Bevy's
    /// white image: every texel 1, the factors alone.
    #[serde(skip)]
    pub texture: Handle<Image>,
    /// The base colour factor (glTF's `baseColorFactor`, its RGB). Default
    /// white.
    #[serde(with = "crate::file_values::srgb")]
    pub base_color: Color,
    /// The metalness factor, in `[0, 1]` (glTF's `metallicFactor`; above 1
    /// is 1). Default 1, glTF's.
    pub metallic: f32,
    /// The perceptual roughness factor, in `[0, 1]` (glTF's
    /// `roughnessFactor`; above 1 is 1). Default 1, glTF's.
    pub roughness: f32,
    /// `F0` of the non-metal: glTF's 4 % times `KHR_materials_specular`'s
    /// `specularFactor` and `specularColorFactor`. Default
    /// `Color::linear_rgb(0.04, 0.04, 0.04)`.
    #[serde(with = "crate::file_values::srgb")]
    pub dielectric_reflectance: Color,
    /// `K_A = ambient_factor × K_D` ([`GltfMaterialMapping::ambient_factor`](crate::interop::gltf::GltfMaterialMapping::ambient_factor)).
    /// Default 1.
    pub ambient_factor: f32,
}

impl Default for PhongMetallicRoughness {
    /// glTF's defaults: a white base, metallic and roughness 1, a 4 %
    /// dielectric, the ambient as the diffuse; Bevy's white image.
    fn default() -> Self {
        let f0 = DIELECTRIC_REFLECTANCE;
        Self {
            texture: Handle::default(),
            base_color: Color::WHITE,
            metallic: 1.0,
            roughness: 1.0,
            dielectric_reflectance: Color::linear_rgb(f0, f0, f0),
            ambient_factor: 1.0,
        }
    }
}

impl PhongMetallicRoughness {
    /// The parameters as the reference takes them, linear: factors that are
    /// not finite become glTF's defaults (metallic and roughness 1, the
    /// ambient factor 1), colours are sanitized as the material's are; each
    /// problem goes to `s`.
    pub fn to_reference(&self, s: &mut Sanitizer) -> MetallicRoughness {
        let linear = |c: Color| {
            let c = c.to_linear();
            Vec3::new(c.red, c.green, c.blue)
        };
        let mut unit = |name: &str, v: f32| s.non_negative(name, v, 1.0).min(1.0);
        let metallic = unit("metallic_roughness.metallic", self.metallic);
        let roughness = unit("metallic_roughness.roughness", self.roughness);
        MetallicRoughness {
            base_color: s.color("metallic_roughness.base_color", linear(self.base_color)),
            metallic,
            roughness,
            dielectric_reflectance: s.color(
                "metallic_roughness.dielectric_reflectance",
                linear(self.dielectric_reflectance),
            ),
            ambient_factor: s.non_negative(
                "metallic_roughness.ambient_factor",
                self.ambient_factor,
                1.0,
            ),
        }
    }
}
