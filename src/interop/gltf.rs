//! glTF scenes lit by the textbook model: each glTF material becomes a
//! [`PhongMaterial`], each `KHR_lights_punctual` light a Phong light, as the
//! file loads (a `GltfExtensionHandler`, the hook Bevy's own glTF loader
//! offers, which `bevy_pbr` uses to make its `StandardMaterial`s).
//!
//! Add [`PhongGltfPlugin`] after `DefaultPlugins` and [`PhongPlugin`](crate::PhongPlugin).
//! With [`GltfScope::All`], every glTF scene the app spawns
//! (`WorldAssetRoot(asset_server.load(GltfAssetLabel::Scene(0).from_asset(path)))`)
//! is drawn with `PhongMaterial`; with [`GltfScope::Marked`], only those
//! whose root carries [`PhongGltf`] (the others keep their
//! `StandardMaterial`s and Bevy lights). [`PhongGltf`] also overrides
//! materials by their glTF name. Apps without this plugin are untouched.
//!
//! # The material mapping
//!
//! From a glTF material (its factors times its textures; colours linear):
//!
//! | `PhongMaterial` | from |
//! |---|---|
//! | `diffuse` `K_D` | `baseColorFactor.rgb × (1 − metallicFactor)` (metals reflect no diffuse light), alpha `baseColorFactor.a` |
//! | `diffuse_texture` | `baseColorTexture` |
//! | `ambient` `K_A` | `ambient_factor × K_D` ([`GltfMaterialMapping::ambient_factor`], default 1) |
//! | `shininess` `n` | `2 / α² − 2` with `α = roughnessFactor²`, the Blinn-Phong exponent whose lobe matches Beckmann's of roughness `α` (Walter et al. 2007), kept in `[1, 10 000]` |
//! | `specular_model` | Blinn (the correspondence is Blinn-Phong's) |
//! | `specular` `K_S` | `F0 × (n + 8) / 8`, at most 1: the reflectance at normal incidence, `F0 = ((ior − 1) / (ior + 1))² × specularFactor × specularColorFactor` for a dielectric ([`dielectric_reflectance`]: `KHR_materials_ior`, 0.04 at its default 1.5; `KHR_materials_specular`, 1 and white without it) and `baseColorFactor.rgb` for a metal, blended by `metallicFactor`; times the Blinn-Phong lobe's normalization against Lambert's diffuse, `(n + 8) / (8π)` over `1 / π` (Akenine-Möller et al., *Real-Time Rendering*) |
//! | `metallic_roughness` | `metallicRoughnessTexture` with the factors above ([`PhongMetallicRoughness`]): `K_A`, `K_D`, `K_S` and `n` as in the rows above per texel, `metallicFactor × b` and `roughnessFactor × g` of the texel, the base colour texture's texel reaching a metal's `F0` (`K_S = base` for `m = 1`); the material's own `K_A`, `K_D`, `K_S`, `n` are the factors' (colour-index mode and the debug views use them) |
//! | `specular_texture` | `KHR_materials_specular.specularColorTexture` |
//! | `emissive` `I_E` | `emissiveFactor × emissiveStrength` (`KHR_materials_emissive_strength`; with an `emissiveTexture` too, which multiplies it as glTF's `emissive = factor × strength × texel` does) |
//! | `emissive_texture` | `emissiveTexture` |
//! | `normal_map` | `normalTexture` (Bevy's loader generates the tangents when the primitive has none) |
//! | `occlusion_texture`, `occlusion_strength`, `occlusion_channel` | `occlusionTexture`, its `strength` (default 1; Bevy's `StandardMaterial` leaves it out) and its `texCoord` (`TEXCOORD_1`: the mesh's `Mesh::ATTRIBUTE_UV_1`): the factor `1 + strength (r − 1)` scales the ambient terms only; its UVs go through `uv_transform` too (the occlusion map's own `KHR_texture_transform` is not read, as in Bevy's loader) |
//! | `alpha_mode` | `alphaMode`: `OPAQUE`, `MASK` at `alphaCutoff` (default 0.5), `BLEND` (Bevy's `AlphaMode::Blend`: drawn back to front over the opaque objects) |
//! | `double_sided` | `doubleSided` |
//! | `KHR_materials_unlit` | `I_E` = the base colour (and texture), `K_A = K_D = K_S = 0` |
//! | `uv_transform` | `KHR_texture_transform` of `baseColorTexture`, for every map (Bevy's loader reads that one only and warns where another map's differs) |
//! | the mesh's `COLOR_0` | kept on the mesh (`Mesh::ATTRIBUTE_COLOR`, linear RGBA); it multiplies `K_A`, `K_D` and the alpha per vertex, glTF's `baseColor × COLOR_0` ([`PhongMaterial::ignore_vertex_colors`](crate::PhongMaterial::ignore_vertex_colors) leaves it out) |
//!
//! Not mapped, with one warning per material naming them
//! ([`unmapped_gltf_fields`]), and the nearest Phong reading of each, left
//! out because it would not be honest:
//!
//! | glTF | the nearest Phong reading, and why not |
//! |---|---|
//! | `KHR_materials_transmission` | alpha blending at `1 − transmission`: but blending fades the highlight and the emission with the surface, where transmission keeps them and lets the light behind through |
//! | `KHR_materials_volume` | none: the model has no path length inside a surface |
//! | `KHR_materials_clearcoat` | a second specular term `K_S2 (N.H)^n2`: the model has one lobe, and adding a term changes the equation the course teaches |
//! | `KHR_materials_anisotropy` | an anisotropic lobe (Ashikhmin-Shirley): not in the model |
//! | `KHR_materials_specular.specularTexture` | its alpha times `specularFactor` per texel: a map of its own beside `specularColorTexture`'s (which is mapped); left for a round that binds it |
//! | `KHR_materials_sheen`, `KHR_materials_iridescence` | none in the model (Bevy's loader does not read them either) |
//! | maps on `TEXCOORD_1` but the occlusion map | the map on the second UV set: only the occlusion map has one here; the others read `TEXCOORD_0` |
//!
//! Meshes, as Bevy's loader reads them into `Mesh` attributes (the CPU
//! renderer reads the same):
//!
//! | glTF | what happens |
//! |---|---|
//! | `POSITION`, `NORMAL` | the vertices and the normals the modes light with (no normals: the face normal in flat and Phong shading, the view vector in Gouraud's, with a warning) |
//! | `TANGENT` | the normal map's frame (Bevy's loader makes tangents where a normal-mapped primitive has none) |
//! | `TEXCOORD_0` | every map's UVs, through `uv_transform` |
//! | `TEXCOORD_1` | the occlusion map's UVs where its `texCoord` is 1 (`Mesh::ATTRIBUTE_UV_1`); other maps on it are warned of and read `TEXCOORD_0` |
//! | `COLOR_0` | see the table above |
//! | `JOINTS_0`, `WEIGHTS_0` and the skin | skinning, in every mode and in the shadow maps |
//! | `targets` and `weights` | morph targets (POSITION, NORMAL and TANGENT displacements, with the mesh's or node's default `weights` and the animations that change them), applied in every mode before skinning, as Bevy's own mesh shader does |
//! | `mode` | the mesh's topology as Bevy's loader sets it (triangles, triangle strips, points, lines, line strips; it refuses fans and line loops); the CPU renderer draws triangle lists and refuses a scene with another, naming the entity |
//!
//! # The light mapping
//!
//! glTF lights are photometric: point and spot lights in candela (lm/sr),
//! directional lights in lux. A Phong light's `I_L` is the illuminance over
//! [`REFERENCE_ILLUMINANCE`], the illuminance whose Lambertian reflection
//! off a white surface Bevy's default camera exposure shows as 1
//! (`π × 1.2 × 2^9.7 ≈ 3136` lux, EV100 9.7), so a converted scene is about
//! as bright as Bevy draws it:
//!
//! | Phong light | from |
//! |---|---|
//! | `color` | `color` (linear) |
//! | `intensity` `I0` | `intensity / REFERENCE_ILLUMINANCE` |
//! | `attenuation` | point and spot: `kc = kl = 0, kq = 1` (the inverse square law, `d` in metres) |
//! | `range`, `range_falloff` | `range` with [`RangeFalloff::Smooth`] (the spec's window); none where the file gives none |
//! | `cutoff_angle` | `outerConeAngle` |
//! | `exponent` `e` | the `(D.L')^e` that equals the spec's falloff `t²`, `t = (cos θ − cos θo) / (cos θi − cos θo)`, halfway between the cones (1 where the cones leave none) |

use bevy::{
    asset::LoadContext,
    gltf::{
        GltfAssetLabel, GltfLoaderSettings, GltfMaterial, GltfMaterialName,
        extensions::{ErasedGltfExtensionHandler, GltfExtensionHandler, GltfExtensionHandlers},
        gltf as gltf_types,
    },
    mesh::UvChannel,
    platform::collections::HashMap,
    prelude::*,
    world_serialization::WorldInstanceReady,
};
use gltf::{Node, json::Value, khr_lights_punctual::Kind};

use crate::{
    light::{Attenuation, PhongDirectionalLight, PhongPointLight, PhongSpotLight, RangeFalloff},
    material::{PhongMaterial, PhongMetallicRoughness},
    reference::{
        SpecularModel,
        metallic_roughness::{DIELECTRIC_REFLECTANCE, MetallicRoughness},
    },
};

/// The illuminance (lux) a Phong light of intensity 1 stands for: the one
/// whose reflection off a white Lambertian surface Bevy's default exposure
/// (EV100 9.7: `exposure = 1 / (1.2 × 2^9.7)`) shows as 1, `π / exposure`.
pub const REFERENCE_ILLUMINANCE: f32 = core::f32::consts::PI * 1.2 * 831.746_8;

/// The largest shininess a glTF roughness maps to.
pub const MAX_GLTF_SHININESS: f32 = crate::reference::metallic_roughness::MAX_SHININESS;

/// Which glTF scenes [`PhongGltfPlugin`] converts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Reflect)]
pub enum GltfScope {
    /// Every glTF scene the app loads.
    #[default]
    All,
    /// Only those spawned under a root with [`PhongGltf`].
    Marked,
}

/// How glTF materials become [`PhongMaterial`]s (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Reflect)]
pub struct GltfMaterialMapping {
    /// `K_A = ambient_factor × K_D`. Default 1.
    pub ambient_factor: f32,
}

impl Default for GltfMaterialMapping {
    fn default() -> Self {
        Self {
            ambient_factor: 1.0,
        }
    }
}

/// Converts glTF scenes as they load: materials to [`PhongMaterial`], lights
/// to Phong lights (see the module docs for the mappings).
#[derive(Debug, Clone, Default)]
pub struct PhongGltfPlugin {
    /// Which scenes.
    pub scope: GltfScope,
    /// How materials map.
    pub mapping: GltfMaterialMapping,
}

impl Plugin for PhongGltfPlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<PhongGltf>()
            .register_type::<GltfPhongMaterial>()
            .register_type::<GltfPhongLight>()
            .add_observer(convert_marked_scene);
    }

    fn finish(&self, app: &mut App) {
        // In `finish`, after `bevy_pbr` added its handler in `build`: ours
        // runs after it and replaces its `StandardMaterial`.
        let handler = PhongGltfHandler {
            scope: self.scope,
            mapping: self.mapping,
        };
        let Some(handlers) = app.world().get_resource::<GltfExtensionHandlers>() else {
            warn!(
                "bevy_phong: PhongGltfPlugin needs Bevy's GltfPlugin; glTF scenes are not converted"
            );
            return;
        };
        #[cfg(not(target_family = "wasm"))]
        handlers.0.write_blocking().push(Box::new(handler));
        #[cfg(target_family = "wasm")]
        bevy::tasks::block_on(async { handlers.0.write().await.push(Box::new(handler)) });
    }
}

/// On the root of a glTF scene (the entity with `WorldAssetRoot`): convert
/// it (with [`GltfScope::Marked`]) and override materials by name.
#[derive(Component, Reflect, Debug, Clone)]
#[reflect(Component, Debug, Clone, Default)]
pub struct PhongGltf {
    /// Materials to use instead of the converted ones, by glTF material name.
    pub overrides: HashMap<String, Handle<PhongMaterial>>,
    /// Whether the file's lights become Phong lights. Default `true`.
    pub lights: bool,
}

impl Default for PhongGltf {
    /// Convert the scene, materials and lights, with no overrides (what
    /// [`PhongGltf::new`] gives).
    fn default() -> Self {
        Self {
            overrides: HashMap::default(),
            lights: true,
        }
    }
}

impl PhongGltf {
    /// Convert the scene, materials and lights, with no overrides: the
    /// [`Default`].
    pub fn new() -> Self {
        Self::default()
    }

    /// Draws the glTF material named `name` with `material`.
    pub fn with_override(
        mut self,
        name: impl Into<String>,
        material: Handle<PhongMaterial>,
    ) -> Self {
        self.overrides.insert(name.into(), material);
        self
    }
}

/// On each glTF mesh primitive: its material, converted (whether drawn with
/// it yet or not: see [`GltfScope`]).
#[derive(Component, Reflect, Debug, Clone)]
#[reflect(Component, Debug, Clone)]
pub struct GltfPhongMaterial(pub Handle<PhongMaterial>);

/// On each glTF light: the Phong light it converts to (with
/// [`GltfScope::Marked`], until its scene root is marked).
#[derive(Component, Reflect, Debug, Clone, Copy, PartialEq)]
#[reflect(Component, Debug, Clone, PartialEq)]
pub enum GltfPhongLight {
    /// A point light.
    Point(PhongPointLight),
    /// A directional light.
    Directional(PhongDirectionalLight),
    /// A spot light.
    Spot(PhongSpotLight),
}

/// The converted material's label, beside the glTF material's.
fn phong_label(material_label: &str) -> String {
    format!("{material_label}/phong")
}

/// A number of a glTF JSON extension object.
fn number(object: &Value, key: &str) -> Option<f32> {
    object.get(key)?.as_f64().map(|v| v as f32)
}

/// The Phong material of a glTF material (`raw`: its JSON, for the
/// extensions Bevy's loader does not read; `asset`: what Bevy's loader made
/// of it, with the texture handles).
pub fn phong_from_gltf(
    raw: Option<&gltf_types::Material>,
    asset: &GltfMaterial,
    mapping: &GltfMaterialMapping,
    load_context: Option<&mut LoadContext<'_>>,
) -> PhongMaterial {
    let base = asset.base_color.to_linear();
    let base_rgb = Vec3::new(base.red, base.green, base.blue);
    let metallic = asset.metallic.clamp(0.0, 1.0);
    // KHR_materials_specular, from the JSON.
    let specular = raw.and_then(|m| m.extensions()?.get("KHR_materials_specular").cloned());
    let factor = specular
        .as_ref()
        .and_then(|s| number(s, "specularFactor"))
        .unwrap_or(1.0);
    let color_factor = specular
        .as_ref()
        .and_then(|s| s.get("specularColorFactor")?.as_array().cloned())
        .and_then(|c| {
            let v: Vec<f32> = c
                .iter()
                .filter_map(|x| x.as_f64().map(|x| x as f32))
                .collect();
            (v.len() == 3).then(|| Vec3::new(v[0], v[1], v[2]))
        })
        .unwrap_or(Vec3::ONE);
    let specular_texture = specular
        .as_ref()
        .and_then(|s| s.get("specularColorTexture")?.get("index")?.as_u64())
        .zip(load_context)
        .map(|(index, lc)| {
            lc.get_label_handle::<Image>(GltfAssetLabel::Texture(index as usize).to_string())
        });
    let parameters = MetallicRoughness {
        base_color: base_rgb,
        metallic,
        roughness: asset.perceptual_roughness.clamp(0.0, 1.0),
        dielectric_reflectance: dielectric_reflectance(asset.ior) * factor * color_factor,
        ambient_factor: mapping.ambient_factor,
    };
    // The factors' reflectivities (what the material's own fields hold:
    // colour-index mode and the debug views use them, and every mode
    // without the texture).
    let factors = parameters.at_texel(Vec3::ONE, Vec3::ONE);
    let linear = |c: Vec3, a: f32| Color::linear_rgba(c.x, c.y, c.z, a);
    let emissive = Vec3::new(
        asset.emissive.red,
        asset.emissive.green,
        asset.emissive.blue,
    );
    // glTF's OPAQUE, MASK and BLEND, as Bevy's loader read them.
    let alpha_mode = asset.alpha_mode;
    // The occlusion map's strength, which Bevy's loader does not keep.
    let occlusion_strength = raw
        .and_then(|m| m.occlusion_texture())
        .map_or(1.0, |t| t.strength());
    if asset.unlit {
        return PhongMaterial {
            ambient: Color::BLACK,
            diffuse: linear(Vec3::ZERO, base.alpha),
            specular: Color::BLACK,
            emissive: linear(base_rgb, 1.0),
            emissive_texture: asset.base_color_texture.clone(),
            alpha_mode,
            double_sided: asset.double_sided,
            uv_transform: asset.uv_transform,
            ..default()
        };
    }
    let metallic_roughness =
        asset
            .metallic_roughness_texture
            .clone()
            .map(|texture| PhongMetallicRoughness {
                texture,
                base_color: linear(parameters.base_color, 1.0),
                metallic: parameters.metallic,
                roughness: parameters.roughness,
                dielectric_reflectance: linear(parameters.dielectric_reflectance, 1.0),
                ambient_factor: parameters.ambient_factor,
            });
    PhongMaterial {
        ambient: linear(factors.ambient, 1.0),
        diffuse: linear(factors.diffuse, base.alpha),
        specular: linear(factors.specular, 1.0),
        shininess: factors.shininess,
        metallic_roughness,
        emissive: linear(emissive, 1.0),
        diffuse_texture: asset.base_color_texture.clone(),
        normal_map: asset.normal_map_texture.clone(),
        emissive_texture: asset.emissive_texture.clone(),
        specular_texture,
        occlusion_texture: asset.occlusion_texture.clone(),
        occlusion_strength,
        occlusion_channel: asset.occlusion_channel.clone(),
        alpha_mode,
        specular_model: SpecularModel::Blinn,
        double_sided: asset.double_sided,
        uv_transform: asset.uv_transform,
        ..default()
    }
}

/// The reflectance at normal incidence of a dielectric of index of
/// refraction `ior` (`KHR_materials_ior`): `((ior - 1) / (ior + 1))²`, glTF's
/// 4 % at its default 1.5 (exactly [`DIELECTRIC_REFLECTANCE`]), 1 at the
/// extension's 0 (an infinite index); an `ior` that is neither 0 nor at
/// least 1 (or not a number) reads as 1.5.
pub fn dielectric_reflectance(ior: f32) -> f32 {
    if ior == 1.5 || !(ior == 0.0 || ior >= 1.0) {
        return DIELECTRIC_REFLECTANCE;
    }
    if ior.is_infinite() {
        return 1.0;
    }
    let r = (ior - 1.0) / (ior + 1.0);
    r * r
}

/// What a glTF material has that the conversion leaves out (named as the
/// glTF file names it): transmission, volume, clearcoat and anisotropy (by
/// their factors: Bevy's loader reads their textures only with features
/// this crate leaves off), `KHR_materials_specular`'s `specularTexture`,
/// sheen and iridescence (from the material's JSON, `raw`: Bevy's loader
/// does not read them), and the maps but the occlusion map on a second UV
/// set (the converted maps read `TEXCOORD_0`). Each converted material with
/// any logs one warning naming them; the module docs say what the nearest
/// Phong reading of each would be, and why it is not made.
pub fn unmapped_gltf_fields(
    raw: Option<&gltf_types::Material>,
    asset: &GltfMaterial,
) -> Vec<&'static str> {
    let extension = |name: &str| raw.and_then(|m| m.extensions()?.get(name).cloned());
    let specular_texture =
        extension("KHR_materials_specular").is_some_and(|s| s.get("specularTexture").is_some());
    let mut unmapped = Vec::new();
    for (present, field) in [
        (
            asset.specular_transmission > 0.0,
            "KHR_materials_transmission",
        ),
        (asset.thickness > 0.0, "KHR_materials_volume"),
        (asset.clearcoat > 0.0, "KHR_materials_clearcoat"),
        (asset.anisotropy_strength > 0.0, "KHR_materials_anisotropy"),
        (specular_texture, "KHR_materials_specular.specularTexture"),
        (
            extension("KHR_materials_sheen").is_some(),
            "KHR_materials_sheen",
        ),
        (
            extension("KHR_materials_iridescence").is_some(),
            "KHR_materials_iridescence",
        ),
        (
            [
                (
                    asset.base_color_texture.is_some(),
                    &asset.base_color_channel,
                ),
                (
                    asset.metallic_roughness_texture.is_some(),
                    &asset.metallic_roughness_channel,
                ),
                (asset.emissive_texture.is_some(), &asset.emissive_channel),
                (
                    asset.normal_map_texture.is_some(),
                    &asset.normal_map_channel,
                ),
            ]
            .iter()
            .any(|(mapped, channel)| *mapped && **channel != UvChannel::Uv0),
            "texCoord 1 (a second UV set)",
        ),
    ] {
        if present {
            unmapped.push(field);
        }
    }
    unmapped
}

/// The spot exponent whose `(cos θ)^e` equals the glTF falloff `t²` halfway
/// between the inner and outer cones (1 where there is no such angle). Cones
/// outside glTF's `0 <= inner < outer <= π/2` are clamped into it first (a
/// file's angles may be anything: negative, NaN).
pub fn spot_exponent_for_cones(inner: f32, outer: f32) -> f32 {
    let finite_or = |x: f32, fallback: f32| if x.is_finite() { x } else { fallback };
    let outer =
        finite_or(outer, core::f32::consts::FRAC_PI_4).clamp(0.0, core::f32::consts::FRAC_PI_2);
    let inner = finite_or(inner, 0.0).clamp(0.0, outer);
    let middle = 0.5 * (inner + outer);
    let (ci, co, cm) = (inner.cos(), outer.cos(), middle.cos());
    if ci - co < 1e-6 || cm >= 1.0 || cm <= 0.0 {
        return 1.0;
    }
    let t = ((cm - co) / (ci - co)).clamp(0.0, 1.0);
    let e = (t * t).ln() / cm.ln();
    if e.is_finite() && e > 0.0 { e } else { 1.0 }
}

/// The Phong light of a glTF `KHR_lights_punctual` light.
pub fn phong_light_from_gltf(light: &gltf::khr_lights_punctual::Light) -> GltfPhongLight {
    let [r, g, b] = light.color();
    let color = Color::linear_rgb(r, g, b);
    let intensity = light.intensity() / REFERENCE_ILLUMINANCE;
    let range = light.range();
    let range_falloff = RangeFalloff::Smooth;
    match light.kind() {
        Kind::Directional => GltfPhongLight::Directional(PhongDirectionalLight {
            color,
            intensity,
            ..default()
        }),
        Kind::Point => GltfPhongLight::Point(PhongPointLight {
            color,
            intensity,
            attenuation: Attenuation::INVERSE_SQUARE,
            range,
            range_falloff,
            ..default()
        }),
        Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => GltfPhongLight::Spot(PhongSpotLight {
            color,
            intensity,
            attenuation: Attenuation::INVERSE_SQUARE,
            range,
            range_falloff,
            exponent: spot_exponent_for_cones(inner_cone_angle, outer_cone_angle),
            cutoff_angle: outer_cone_angle,
            ..default()
        }),
    }
}

impl GltfPhongLight {
    /// Puts the light on `entity` instead of Bevy's.
    fn replace_bevy_light(self, entity: &mut EntityWorldMut) {
        entity.remove::<(
            bevy::light::PointLight,
            bevy::light::SpotLight,
            bevy::light::DirectionalLight,
        )>();
        match self {
            Self::Point(l) => entity.insert(l),
            Self::Directional(l) => entity.insert(l),
            Self::Spot(l) => entity.insert(l),
        };
    }
}

/// The load-time hook: every glTF material gets its Phong version, labelled
/// `"{material}/phong"`, every primitive and light its converted component.
#[derive(Debug, Clone)]
struct PhongGltfHandler {
    scope: GltfScope,
    mapping: GltfMaterialMapping,
}

impl GltfExtensionHandler for PhongGltfHandler {
    fn dyn_clone(&self) -> Box<dyn ErasedGltfExtensionHandler> {
        Box::new(self.clone())
    }

    fn on_root(
        &mut self,
        load_context: &mut LoadContext<'_>,
        _gltf: &gltf_types::Gltf,
        _settings: &GltfLoaderSettings,
    ) {
        let label = phong_label(&GltfAssetLabel::DefaultMaterial.to_string());
        let material = phong_from_gltf(None, &GltfMaterial::default(), &self.mapping, None);
        load_context.add_labeled_asset(label, material);
    }

    fn on_material(
        &mut self,
        load_context: &mut LoadContext<'_>,
        gltf_material: &gltf_types::Material,
        _material: Handle<GltfMaterial>,
        material_asset: &GltfMaterial,
        material_label: &str,
    ) {
        let unmapped = unmapped_gltf_fields(Some(gltf_material), material_asset);
        if !unmapped.is_empty() {
            warn!(
                "bevy_phong: glTF material {material_label} of {}: {} not mapped to PhongMaterial \
                 (drawn without)",
                load_context.path(),
                unmapped.join(", ")
            );
        }
        let material = phong_from_gltf(
            Some(gltf_material),
            material_asset,
            &self.mapping,
            Some(load_context),
        );
        load_context.add_labeled_asset(phong_label(material_label), material);
    }

    fn on_spawn_mesh_and_material(
        &mut self,
        load_context: &mut LoadContext<'_>,
        _primitive: &gltf_types::Primitive,
        _mesh: &gltf_types::Mesh,
        _material: &gltf_types::Material,
        entity: &mut EntityWorldMut,
        material_label: &str,
    ) {
        let handle = load_context.get_label_handle::<PhongMaterial>(phong_label(material_label));
        entity.insert(GltfPhongMaterial(handle.clone()));
        if self.scope == GltfScope::All {
            entity
                .remove::<MeshMaterial3d<StandardMaterial>>()
                .insert(MeshMaterial3d(handle));
        }
    }

    fn on_spawn_light_directional(
        &mut self,
        _lc: &mut LoadContext<'_>,
        node: &Node,
        entity: &mut EntityWorldMut,
    ) {
        self.light(node, entity);
    }

    fn on_spawn_light_point(
        &mut self,
        _lc: &mut LoadContext<'_>,
        node: &Node,
        entity: &mut EntityWorldMut,
    ) {
        self.light(node, entity);
    }

    fn on_spawn_light_spot(
        &mut self,
        _lc: &mut LoadContext<'_>,
        node: &Node,
        entity: &mut EntityWorldMut,
    ) {
        self.light(node, entity);
    }
}

impl PhongGltfHandler {
    fn light(&self, node: &Node, entity: &mut EntityWorldMut) {
        let Some(light) = node.light() else {
            return;
        };
        let phong = phong_light_from_gltf(&light);
        entity.insert(phong);
        if self.scope == GltfScope::All {
            phong.replace_bevy_light(entity);
        }
    }
}

/// When a glTF scene under a [`PhongGltf`] root is ready: its primitives get
/// their converted material (or the override for their material's name),
/// and its lights become Phong lights.
fn convert_marked_scene(
    ready: On<WorldInstanceReady>,
    roots: Query<&PhongGltf>,
    children: Query<&Children>,
    primitives: Query<(&GltfPhongMaterial, Option<&GltfMaterialName>)>,
    lights: Query<&GltfPhongLight>,
    mut commands: Commands,
) {
    let Ok(root) = roots.get(ready.entity) else {
        return;
    };
    for entity in children.iter_descendants(ready.entity) {
        if let Ok((converted, name)) = primitives.get(entity) {
            let material = name
                .and_then(|n| root.overrides.get(&n.0))
                .unwrap_or(&converted.0)
                .clone();
            commands
                .entity(entity)
                .remove::<MeshMaterial3d<StandardMaterial>>()
                .insert(MeshMaterial3d(material));
        }
        if root.lights
            && let Ok(&light) = lights.get(entity)
        {
            commands
                .entity(entity)
                .queue(move |mut e: EntityWorldMut| light.replace_bevy_light(&mut e));
        }
    }
}
