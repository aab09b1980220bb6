//! The scene format: what a `.phong.ron` file holds, as serde types.
//!
//! Every field has a default, and the defaults of materials, lights and
//! global settings are those of the crate's own components and resources
//! ([`PhongMaterial::default`], [`PhongPointLight::default`], ...), so a
//! file names only what it changes and means what the same values in code
//! mean. Unknown fields are errors.

use std::collections::BTreeMap;

use bevy::prelude::*;
use serde::{Deserialize, Serialize, de::MapAccess, ser::SerializeStruct};

use super::entry::{self, FileEntry};
use crate::{
    file_values,
    light::{PhongDirectionalLight, PhongPointLight, PhongSpotLight},
    material::{PhongMaterial, PhongMetallicRoughness},
    reference::{color_index::ColorIndices, fog::FogFalloff},
    settings::PhongGlobalLighting,
    shading::PhongShading,
    toggles::LightingToggles,
};

/// An sRGB colour as written, `(r, g, b)`.
pub type Rgb = [f32; 3];

pub(crate) fn v3(v: [f32; 3]) -> Vec3 {
    Vec3::from_array(v)
}

/// The serde of the entries, through [`entry`].
macro_rules! entry_serde {
    ($entry:ty) => {
        impl Serialize for $entry {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                entry::serialize(self, s)
            }
        }

        impl<'de> Deserialize<'de> for $entry {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                entry::deserialize(d)
            }
        }
    };
}

/// A whole scene.
#[derive(Asset, TypePath, Serialize, Deserialize, Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields, default)]
pub struct PhongScene {
    /// The version of the format the file is written in (`version: 1`):
    /// [`PhongScene::FORMAT_VERSION`] or older. Default the current one. A
    /// newer version is refused with a message naming both.
    pub version: SceneVersion,
    /// Where the camera is and what it sees.
    pub camera: SceneCamera,
    /// Global ambient light, two-sided lighting, colour space, viewer:
    /// `lighting: (ambient: (0.2, 0.2, 0.2), two_sided: false, color_space:
    /// Linear, viewer: Local)`, the resource's fields.
    pub lighting: PhongGlobalLighting,
    /// The scene-wide shading override, interpolation, colour mode, debug
    /// view: `shading: (mode: Some(Flat), interpolation: ScreenLinear,
    /// color_mode: Rgba, debug_view: Off)`, the resource's fields.
    pub shading: PhongShading,
    /// Which light types and terms are on (all by default).
    pub toggles: LightingToggles,
    /// Materials by name, used by `objects`.
    pub materials: BTreeMap<String, SceneMaterial>,
    /// The meshes.
    pub objects: Vec<SceneObject>,
    /// The lights.
    pub lights: Vec<SceneLight>,
    /// Fog on the camera (Bevy's `DistanceFog`, OpenGL's `GL_FOG`). Default
    /// none.
    pub fog: Option<SceneFog>,
    /// The palette of colour-index mode (`shading: (color_mode: Index)`),
    /// entry 0 first, at most [`PALETTE_CAPACITY`](crate::palette::PALETTE_CAPACITY)
    /// entries. Default none: the default palette's grey ramp of 256
    /// entries. Either way, each material that names no `color_indices` gets
    /// a ramp of its own colours after it
    /// ([`ColorIndexPalette::push_material_ramp`](crate::ColorIndexPalette::push_material_ramp)).
    pub palette: Option<Vec<Rgb>>,
}

/// The version of the scene format a file is written in: `version: 1`.
#[derive(Serialize, Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(transparent)]
pub struct SceneVersion(pub u32);

impl Default for SceneVersion {
    /// The current version, [`PhongScene::FORMAT_VERSION`].
    fn default() -> Self {
        Self(PhongScene::FORMAT_VERSION)
    }
}

/// Fog: `fog: Some(color: (r, g, b), alpha: 1.0, falloff: Linear(start: 5, end: 20))`,
/// or `Exponential(density: 0.1)`, `ExponentialSquared(density: 0.1)`,
/// `Atmospheric(extinction: (r, g, b), inscattering: (r, g, b))` (Bevy's).
#[derive(Serialize, Deserialize, Debug, Clone, Copy, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneFog {
    /// The fog's colour (sRGB, as every colour of the file).
    pub color: Rgb,
    /// How much it covers at most, `[0, 1]`. Default 1.
    #[serde(default = "one")]
    pub alpha: f32,
    /// How it thickens with the distance from the eye.
    pub falloff: FogFalloff,
}

fn one() -> f32 {
    1.0
}

impl SceneFog {
    /// As Bevy's fog, for the camera.
    pub fn to_component(&self) -> bevy::pbr::DistanceFog {
        bevy::pbr::DistanceFog {
            color: file_values::from_srgb_triple(self.color).with_alpha(self.alpha),
            falloff: self.falloff.into(),
            ..default()
        }
    }
}

/// The camera (not spawned by a [`PhongSceneRoot`](super::PhongSceneRoot):
/// the render CLI and the examples place their own from it).
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SceneCamera {
    /// Eye position. Default `(0, 2, 8)`.
    pub position: [f32; 3],
    /// The point looked at. Default the origin.
    pub target: [f32; 3],
    /// Up direction. Default `+Y`.
    pub up: [f32; 3],
    /// Vertical field of view in degrees, in `(0, 180)`. Default 45
    /// (Bevy's `PerspectiveProjection` default, π/4).
    pub fov_y_degrees: f32,
    /// Image width and height in pixels (for headless rendering). Default 1280 × 720.
    pub size: [u32; 2],
}

impl Default for SceneCamera {
    fn default() -> Self {
        Self {
            position: [0.0, 2.0, 8.0],
            target: [0.0; 3],
            up: [0.0, 1.0, 0.0],
            fov_y_degrees: 45.0,
            size: [1280, 720],
        }
    }
}

impl SceneCamera {
    /// The camera's transform.
    pub fn transform(&self) -> Transform {
        Transform::from_translation(v3(self.position)).looking_at(v3(self.target), v3(self.up))
    }

    /// The camera's projection (aspect ratio from `size`).
    pub fn projection(&self) -> PerspectiveProjection {
        PerspectiveProjection {
            fov: self.fov_y_degrees.to_radians(),
            aspect_ratio: self.size[0] as f32 / self.size[1].max(1) as f32,
            ..default()
        }
    }
}

/// A [`PhongMaterial`] as a file writes it: the material's values (its
/// serde fields: `ambient`, `diffuse`, `specular`, `shininess`, `emissive`
/// as sRGB triples and numbers, `specular_model`, `double_sided`,
/// `shading`, `occlusion_strength`, `occlusion_channel`, `flat_vertex_normals`,
/// `ignore_vertex_colors`, `vertex_color_mode`, `uv_transform`, `pinned`,
/// `metallic_roughness`; each default the
/// material's) beside the file's own fields below, in one struct:
/// `(diffuse: (1, 0, 0), texture: Some("wood.png"), alpha_cutoff: Some(0.5))`.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneMaterial {
    /// A diffuse texture, an asset path. Default none.
    pub texture: Option<String>,
    /// A tangent-space normal map ([`PhongMaterial::normal_map`]), an asset
    /// path. Default none (and not written).
    pub normal_map: Option<String>,
    /// An emissive map ([`PhongMaterial::emissive_texture`]), an asset path.
    /// Default none (and not written).
    pub emissive_texture: Option<String>,
    /// A specular map ([`PhongMaterial::specular_texture`]), an asset path.
    /// Default none (and not written).
    pub specular_texture: Option<String>,
    /// An ambient-occlusion map ([`PhongMaterial::occlusion_texture`]), an
    /// asset path, loaded as linear data (not sRGB). Default none (and not
    /// written).
    pub occlusion_texture: Option<String>,
    /// The metallic-roughness texture of the material's `metallic_roughness`
    /// ([`PhongMetallicRoughness::texture`](crate::PhongMetallicRoughness::texture)),
    /// an asset path, loaded as linear data (not sRGB); with no
    /// `metallic_roughness`, it reads with glTF's default factors
    /// ([`PhongMetallicRoughness::default`](crate::PhongMetallicRoughness::default)).
    /// Default none (and not written).
    pub metallic_roughness_texture: Option<String>,
    /// How the alpha is used ([`PhongMaterial::alpha_mode`]): `Opaque`,
    /// `Mask`, `Blend`, `Premultiplied`, `Add`, `Multiply` or
    /// `AlphaToCoverage`. Default none (and not written): `Mask` where
    /// `alpha_cutoff` is given (as files before it wrote), else `Opaque`.
    pub alpha_mode: Option<SceneAlphaMode>,
    /// A mask's cut-off: where the alpha is below it, the material is not
    /// drawn and casts no shadow. Only with `alpha_mode` `Mask` or none;
    /// default none (and not written): 0.5 for a `Mask`.
    pub alpha_cutoff: Option<f32>,
    /// Colour-index mode's `a_m`, `d_m`, `s_m`, indices into the scene's
    /// `palette`: `color_indices: Some(ambient: 16, diffuse: 47, specular: 79)`.
    /// Default none: a ramp of the material's own colours is added to the
    /// palette for it.
    pub color_indices: Option<ColorIndices>,
    /// The material's values; its maps, alpha mode and colour indices are
    /// the fields above (a loaded handle names no path), and stay at their
    /// defaults here.
    pub material: PhongMaterial,
}

impl Default for SceneMaterial {
    fn default() -> Self {
        Self::from(&PhongMaterial::default())
    }
}

/// [`PhongMaterial::alpha_mode`] in a file (Bevy's `AlphaMode`, a mask's
/// cut-off apart in `alpha_cutoff`).
#[derive(Serialize, Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneAlphaMode {
    /// Alpha ignored.
    Opaque,
    /// Cut out below `alpha_cutoff` (0.5 without).
    Mask,
    /// `a C + (1 - a) C_behind`.
    Blend,
    /// `C + (1 - a) C_behind`.
    Premultiplied,
    /// `a C + C_behind`.
    Add,
    /// `C_behind (a C + 1 - a)`.
    Multiply,
    /// Alpha to coverage (a mask at 0.5 without multisampling).
    AlphaToCoverage,
}

impl SceneMaterial {
    /// The material's alpha mode: `alpha_mode` with `alpha_cutoff` (a mask
    /// where only the cut-off is given; 0.5 for a mask without one).
    pub fn to_alpha_mode(&self) -> AlphaMode {
        let cutoff = self.alpha_cutoff.unwrap_or(0.5);
        match self.alpha_mode {
            None if self.alpha_cutoff.is_some() => AlphaMode::Mask(cutoff),
            None | Some(SceneAlphaMode::Opaque) => AlphaMode::Opaque,
            Some(SceneAlphaMode::Mask) => AlphaMode::Mask(cutoff),
            Some(SceneAlphaMode::Blend) => AlphaMode::Blend,
            Some(SceneAlphaMode::Premultiplied) => AlphaMode::Premultiplied,
            Some(SceneAlphaMode::Add) => AlphaMode::Add,
            Some(SceneAlphaMode::Multiply) => AlphaMode::Multiply,
            Some(SceneAlphaMode::AlphaToCoverage) => AlphaMode::AlphaToCoverage,
        }
    }

    /// The asset paths of its texture and maps, each after the name a
    /// message gives it (`texture`, `normal_map`, ...).
    pub fn map_paths(&self) -> [(&'static str, Option<&str>); 6] {
        [
            ("texture", self.texture.as_deref()),
            ("normal_map", self.normal_map.as_deref()),
            ("emissive_texture", self.emissive_texture.as_deref()),
            ("specular_texture", self.specular_texture.as_deref()),
            ("occlusion_texture", self.occlusion_texture.as_deref()),
            (
                "metallic_roughness_texture",
                self.metallic_roughness_texture.as_deref(),
            ),
        ]
    }
}

impl From<&PhongMaterial> for SceneMaterial {
    /// The material's values (its maps, handles, are not paths: `None`).
    fn from(m: &PhongMaterial) -> Self {
        Self {
            texture: None,
            normal_map: None,
            emissive_texture: None,
            specular_texture: None,
            occlusion_texture: None,
            metallic_roughness_texture: None,
            // A mask as files before `alpha_mode` wrote it (the cut-off
            // alone).
            alpha_mode: match m.alpha_mode {
                AlphaMode::Opaque | AlphaMode::Mask(_) => None,
                AlphaMode::Blend => Some(SceneAlphaMode::Blend),
                AlphaMode::Premultiplied => Some(SceneAlphaMode::Premultiplied),
                AlphaMode::Add => Some(SceneAlphaMode::Add),
                AlphaMode::Multiply => Some(SceneAlphaMode::Multiply),
                AlphaMode::AlphaToCoverage => Some(SceneAlphaMode::AlphaToCoverage),
            },
            alpha_cutoff: match m.alpha_mode {
                AlphaMode::Mask(cutoff) => Some(cutoff),
                _ => None,
            },
            color_indices: (m.color_indices != ColorIndices::default()).then_some(m.color_indices),
            material: PhongMaterial {
                diffuse_texture: None,
                normal_map: None,
                emissive_texture: None,
                specular_texture: None,
                occlusion_texture: None,
                metallic_roughness: m
                    .metallic_roughness
                    .clone()
                    .map(|mr| PhongMetallicRoughness {
                        texture: Handle::default(),
                        ..mr
                    }),
                alpha_mode: AlphaMode::Opaque,
                color_indices: ColorIndices::default(),
                ..m.clone()
            },
        }
    }
}

entry_serde!(SceneMaterial);

impl FileEntry for SceneMaterial {
    type Component = PhongMaterial;
    const NAME: &'static str = "SceneMaterial";
    const OWN: &'static [&'static str] = &[
        "texture",
        "normal_map",
        "emissive_texture",
        "specular_texture",
        "occlusion_texture",
        "metallic_roughness_texture",
        "alpha_mode",
        "alpha_cutoff",
        "color_indices",
    ];
    const OWN_FIRST: bool = false;

    fn component(&self) -> &PhongMaterial {
        &self.material
    }

    fn component_mut(&mut self) -> &mut PhongMaterial {
        &mut self.material
    }

    fn read_own<'de, A: MapAccess<'de>>(&mut self, key: &str, map: &mut A) -> Result<(), A::Error> {
        match key {
            "texture" => self.texture = map.next_value()?,
            "normal_map" => self.normal_map = map.next_value()?,
            "emissive_texture" => self.emissive_texture = map.next_value()?,
            "specular_texture" => self.specular_texture = map.next_value()?,
            "occlusion_texture" => self.occlusion_texture = map.next_value()?,
            "metallic_roughness_texture" => self.metallic_roughness_texture = map.next_value()?,
            "alpha_mode" => self.alpha_mode = map.next_value()?,
            "alpha_cutoff" => self.alpha_cutoff = map.next_value()?,
            _ => self.color_indices = map.next_value()?,
        }
        Ok(())
    }

    fn write_own<S: SerializeStruct>(&self, out: &mut S) -> Result<(), S::Error> {
        // The texture and the colour indices always; the rest where given.
        out.serialize_field("texture", &self.texture)?;
        for (key, path) in [
            ("normal_map", &self.normal_map),
            ("emissive_texture", &self.emissive_texture),
            ("specular_texture", &self.specular_texture),
            ("occlusion_texture", &self.occlusion_texture),
            (
                "metallic_roughness_texture",
                &self.metallic_roughness_texture,
            ),
        ] {
            entry::serialize_if_some(out, key, path)?;
        }
        entry::serialize_if_some(out, "alpha_mode", &self.alpha_mode)?;
        entry::serialize_if_some(out, "alpha_cutoff", &self.alpha_cutoff)?;
        out.serialize_field("color_indices", &self.color_indices)
    }
}

/// A mesh.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum SceneMesh {
    /// A box of `size`.
    Cube {
        /// Width, height, depth.
        size: [f32; 3],
    },
    /// A UV sphere.
    Sphere {
        /// Radius.
        radius: f32,
        /// Segments around (default 32).
        #[serde(default = "default_sectors")]
        sectors: u32,
        /// Segments from pole to pole (default 16).
        #[serde(default = "default_stacks")]
        stacks: u32,
    },
    /// A plane facing `+Y`.
    Plane {
        /// Width (x) and depth (z).
        size: [f32; 2],
        /// Subdivisions along each side (default 0: two triangles).
        #[serde(default)]
        subdivisions: u32,
    },
    /// A cylinder along `Y`.
    Cylinder {
        /// Radius.
        radius: f32,
        /// Height.
        height: f32,
        /// Segments around (default 32).
        #[serde(default = "default_sectors")]
        resolution: u32,
    },
    /// A torus around `Y`.
    Torus {
        /// Radius of the tube.
        minor_radius: f32,
        /// Radius of the ring.
        major_radius: f32,
        /// Segments around the tube (default 24).
        #[serde(default = "default_minor_resolution")]
        minor_resolution: u32,
        /// Segments around the ring (default 32).
        #[serde(default = "default_sectors")]
        major_resolution: u32,
    },
    /// A cone along `Y`, its tip up.
    Cone {
        /// Radius of the base.
        radius: f32,
        /// Height.
        height: f32,
        /// Segments around (default 32).
        #[serde(default = "default_sectors")]
        resolution: u32,
    },
    /// A regular tetrahedron (Bevy's default one).
    Tetrahedron,
    /// The first primitive of the first mesh of a glTF file (an asset path).
    Gltf {
        /// The `.gltf` / `.glb` asset path.
        path: String,
    },
}

fn default_sectors() -> u32 {
    32
}

fn default_stacks() -> u32 {
    16
}

fn default_minor_resolution() -> u32 {
    24
}

/// Translation, rotation (Euler angles in degrees, applied X then Y then Z)
/// and scale; the defaults are `Transform::default()`'s.
#[derive(Serialize, Deserialize, Debug, Clone, Copy, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SceneTransform {
    /// Position. Default the origin.
    pub translation: [f32; 3],
    /// Rotation in degrees about X, Y, Z. Default none.
    pub rotation_degrees: [f32; 3],
    /// Scale. Default 1.
    pub scale: [f32; 3],
}

impl Default for SceneTransform {
    fn default() -> Self {
        let t = Transform::default();
        Self {
            translation: t.translation.to_array(),
            rotation_degrees: [0.0; 3],
            scale: t.scale.to_array(),
        }
    }
}

impl SceneTransform {
    /// As a Bevy transform.
    pub fn to_transform(&self) -> Transform {
        let [x, y, z] = self.rotation_degrees.map(f32::to_radians);
        Transform {
            translation: v3(self.translation),
            rotation: Quat::from_euler(EulerRot::ZYX, z, y, x),
            scale: v3(self.scale),
        }
    }
}

/// A mesh with a material.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneObject {
    /// The mesh.
    pub mesh: SceneMesh,
    /// The name of a material in `materials`.
    pub material: String,
    /// Where it is.
    #[serde(default)]
    pub transform: SceneTransform,
    /// Whether it casts shadows (else it gets Bevy's `NotShadowCaster`).
    /// Default `true`.
    #[serde(default = "yes", skip_serializing_if = "is_yes")]
    pub cast_shadows: bool,
    /// Whether shadows fall on it (else it gets Bevy's
    /// `NotShadowReceiver`). Default `true`.
    #[serde(default = "yes", skip_serializing_if = "is_yes")]
    pub receive_shadows: bool,
}

fn yes() -> bool {
    true
}

fn is_yes(value: &bool) -> bool {
    *value
}

/// A light: `Point(..)`, `Directional(..)` or `Spot(..)` with the fields of
/// the light written inside the parentheses.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub enum SceneLight {
    /// A [`PhongPointLight`].
    Point(ScenePointLight),
    /// A [`PhongDirectionalLight`].
    Directional(SceneDirectionalLight),
    /// A [`PhongSpotLight`].
    Spot(SceneSpotLight),
}

/// The default direction of directional and spot lights in files: straight
/// down. (A light component has no direction of its own: it shines along its
/// transform's forward, `-Z` by default.)
pub const DEFAULT_SCENE_LIGHT_DIRECTION: [f32; 3] = [0.0, -1.0, 0.0];

/// A point light as a file writes it: `position` beside the fields of
/// [`PhongPointLight`] (its serde names: `ambient`, `diffuse`, `specular`
/// for the colours, `attenuation: (kc, kl, kq)`), each default the
/// component's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ScenePointLight {
    /// Position. Default the origin.
    pub position: [f32; 3],
    /// The light.
    pub light: PhongPointLight,
}

/// A directional light as a file writes it: `direction` and `cascades`
/// beside the fields of [`PhongDirectionalLight`], each default the
/// component's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneDirectionalLight {
    /// The direction the light travels. Default straight down
    /// ([`DEFAULT_SCENE_LIGHT_DIRECTION`]).
    pub direction: [f32; 3],
    /// The shadow cascades: `cascades: Some(count: 1, maximum_distance: 15.0)`
    /// suits a room, whose far wall is near. Default `None`: Bevy's
    /// (`CascadeShadowConfigBuilder::default()`: 4 cascades to 150 m, the
    /// first to 10 m; 1 on WebGL2).
    pub cascades: Option<SceneCascades>,
    /// The light.
    pub light: PhongDirectionalLight,
}

impl Default for SceneDirectionalLight {
    fn default() -> Self {
        Self {
            direction: DEFAULT_SCENE_LIGHT_DIRECTION,
            cascades: None,
            light: default(),
        }
    }
}

/// A spot light as a file writes it: `position` and `direction` beside the
/// fields of [`PhongSpotLight`] (its cut-off as `cutoff_degrees`), each
/// default the component's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneSpotLight {
    /// Position. Default the origin.
    pub position: [f32; 3],
    /// The direction it points. Default straight down
    /// ([`DEFAULT_SCENE_LIGHT_DIRECTION`]).
    pub direction: [f32; 3],
    /// The light.
    pub light: PhongSpotLight,
}

impl Default for SceneSpotLight {
    fn default() -> Self {
        Self {
            position: [0.0; 3],
            direction: DEFAULT_SCENE_LIGHT_DIRECTION,
            light: default(),
        }
    }
}

entry_serde!(ScenePointLight);
entry_serde!(SceneDirectionalLight);
entry_serde!(SceneSpotLight);

impl FileEntry for ScenePointLight {
    type Component = PhongPointLight;
    const NAME: &'static str = "ScenePointLight";
    const OWN: &'static [&'static str] = &["position"];
    const OWN_FIRST: bool = true;

    fn component(&self) -> &PhongPointLight {
        &self.light
    }

    fn component_mut(&mut self) -> &mut PhongPointLight {
        &mut self.light
    }

    fn read_own<'de, A: MapAccess<'de>>(&mut self, _: &str, map: &mut A) -> Result<(), A::Error> {
        self.position = map.next_value()?;
        Ok(())
    }

    fn write_own<S: SerializeStruct>(&self, out: &mut S) -> Result<(), S::Error> {
        out.serialize_field("position", &self.position)
    }
}

impl FileEntry for SceneDirectionalLight {
    type Component = PhongDirectionalLight;
    const NAME: &'static str = "SceneDirectionalLight";
    const OWN: &'static [&'static str] = &["direction", "cascades"];
    const OWN_FIRST: bool = true;

    fn component(&self) -> &PhongDirectionalLight {
        &self.light
    }

    fn component_mut(&mut self) -> &mut PhongDirectionalLight {
        &mut self.light
    }

    fn read_own<'de, A: MapAccess<'de>>(&mut self, key: &str, map: &mut A) -> Result<(), A::Error> {
        match key {
            "direction" => self.direction = map.next_value()?,
            _ => self.cascades = map.next_value()?,
        }
        Ok(())
    }

    fn write_own<S: SerializeStruct>(&self, out: &mut S) -> Result<(), S::Error> {
        out.serialize_field("direction", &self.direction)?;
        out.serialize_field("cascades", &self.cascades)
    }
}

impl FileEntry for SceneSpotLight {
    type Component = PhongSpotLight;
    const NAME: &'static str = "SceneSpotLight";
    const OWN: &'static [&'static str] = &["position", "direction"];
    const OWN_FIRST: bool = true;

    fn component(&self) -> &PhongSpotLight {
        &self.light
    }

    fn component_mut(&mut self) -> &mut PhongSpotLight {
        &mut self.light
    }

    fn read_own<'de, A: MapAccess<'de>>(&mut self, key: &str, map: &mut A) -> Result<(), A::Error> {
        match key {
            "position" => self.position = map.next_value()?,
            _ => self.direction = map.next_value()?,
        }
        Ok(())
    }

    fn write_own<S: SerializeStruct>(&self, out: &mut S) -> Result<(), S::Error> {
        out.serialize_field("position", &self.position)?;
        out.serialize_field("direction", &self.direction)
    }
}

/// A directional light's shadow cascades, as Bevy's
/// `CascadeShadowConfigBuilder` takes them (its minimum distance, 0.1, and
/// overlap, 0.2, kept): the spawned light gets the `CascadeShadowConfig` it
/// builds. Each default is the builder's.
#[derive(Serialize, Deserialize, Debug, Clone, Copy, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SceneCascades {
    /// How many cascades, 1 to 4 (fewer maps to render; Bevy keeps at most
    /// one on WebGL2). Default 4.
    pub count: usize,
    /// Where the first cascade ends, in world units from the camera (with 2
    /// or more). Default 10.
    pub first_far_bound: f32,
    /// How far from the camera the last cascade reaches: no shadow beyond.
    /// Default 150.
    pub maximum_distance: f32,
}

impl Default for SceneCascades {
    fn default() -> Self {
        Self {
            count: 4,
            first_far_bound: 10.0,
            maximum_distance: 150.0,
        }
    }
}

impl SceneCascades {
    /// Most cascades a light has (Bevy's `MAX_CASCADES_PER_LIGHT` natively).
    pub const MAX_COUNT: usize = 4;
    /// Where Bevy's cascades start (the builder's default minimum distance).
    pub const MINIMUM_DISTANCE: f32 = 0.1;

    /// Why Bevy's builder would refuse these (it panics), if it would.
    pub fn problem(&self) -> Option<String> {
        let finite = self.first_far_bound.is_finite() && self.maximum_distance.is_finite();
        if !(1..=Self::MAX_COUNT).contains(&self.count) {
            Some(format!(
                "{} cascades: 1 to {} are possible",
                self.count,
                Self::MAX_COUNT
            ))
        } else if !finite || self.maximum_distance <= Self::MINIMUM_DISTANCE {
            Some(format!(
                "the maximum distance must be finite and more than {}",
                Self::MINIMUM_DISTANCE
            ))
        } else if self.count > 1
            && !(Self::MINIMUM_DISTANCE < self.first_far_bound
                && self.first_far_bound < self.maximum_distance)
        {
            Some(format!(
                "the first cascade must end between {} and the maximum distance",
                Self::MINIMUM_DISTANCE
            ))
        } else {
            None
        }
    }

    /// Bevy's cascade configuration for these.
    pub fn to_config(self) -> bevy::light::CascadeShadowConfig {
        bevy::light::CascadeShadowConfigBuilder {
            num_cascades: self.count,
            minimum_distance: Self::MINIMUM_DISTANCE,
            maximum_distance: self.maximum_distance,
            first_cascade_far_bound: self.first_far_bound,
            ..Default::default()
        }
        .build()
    }
}

/// Why a scene could not be used.
#[derive(Debug, Clone, PartialEq)]
pub enum SceneError {
    /// Not valid RON, or not the scene's shape (unknown field, wrong type):
    /// the message, line and column (1-based).
    Syntax {
        /// What is wrong.
        message: String,
        /// Line, from 1.
        line: usize,
        /// Column, from 1.
        column: usize,
    },
    /// Well-formed, but a value is not allowed (each problem, one line).
    Invalid(Vec<String>),
}

impl core::fmt::Display for SceneError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Syntax {
                message,
                line,
                column,
            } => write!(f, "{line}:{column}: {message}"),
            Self::Invalid(problems) => write!(f, "invalid scene: {}", problems.join("; ")),
        }
    }
}

impl std::error::Error for SceneError {}

impl PhongScene {
    /// The newest version of the format this crate reads and writes (in
    /// [`version`](Self::version)). Every file of an older version keeps
    /// loading (`tests/scenes/old/`).
    pub const FORMAT_VERSION: u32 = 1;

    /// Parses and validates a scene. A UTF-8 byte-order mark (what some
    /// Windows editors put first) is skipped.
    pub fn from_ron(text: &str) -> Result<Self, SceneError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let scene: Self = ron::Options::default()
            // `Point(position: ..)` rather than `Point((position: ..))`.
            .with_default_extension(ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES)
            .from_str(text)
            .map_err(|e| SceneError::Syntax {
                message: syntax_message(text, &e),
                line: e.span.start.line,
                column: e.span.start.col,
            })?;
        scene.validate()?;
        Ok(scene)
    }
}

/// RON's message for a syntax error, with the fix where the line holds a
/// construct of another format: `Some((r, g, b))`, which the format's
/// unwrapped newtypes read as `Some(r, g, b)`.
fn syntax_message(text: &str, error: &ron::error::SpannedError) -> String {
    let line = text
        .lines()
        .nth(error.span.start.line.saturating_sub(1))
        .unwrap_or("");
    let mut message = error.code.to_string();
    if line.replace(' ', "").contains("Some((") {
        message.push_str(
            " (an optional value is written without its own parentheses: \
             `Some(1.0, 0.5, 0.0)`, not `Some((1.0, 0.5, 0.0))`, and \
             `Some(count: 1)`, not `Some((count: 1))`)",
        );
    }
    message
}
