//! Scene files: a camera, meshes with [`PhongMaterial`]s, lights of the three
//! kinds and the scene-wide settings, in RON.
//!
//! Load one as an asset (extension `.phong.ron`, hot-reloaded where Bevy's
//! file watcher is on) and spawn it with a [`PhongSceneRoot`], or parse it
//! with [`PhongScene::from_ron`] (errors give line and column) and spawn it
//! into a world with [`PhongScene::spawn`]. Every field has a default, so a
//! file names only what it changes; unknown fields are errors. Colours are
//! sRGB triples as written (`(0.5, 0.5, 0.5)` is `Color::srgb(0.5, 0.5, 0.5)`),
//! angles are in degrees. A complete example: `assets/scenes/room.phong.ron`.
//!
//! ```
//! let scene = bevy_phong::scene::PhongScene::from_ron(r#"(
//!     camera: (position: (0, 2, 6), target: (0, 0, 0)),
//!     materials: { "red": (diffuse: (0.8, 0.1, 0.1), ambient: (0.8, 0.1, 0.1)) },
//!     objects: [(mesh: Sphere(radius: 1.0), material: "red")],
//!     lights: [Point(position: (2, 3, 2))],
//! )"#).unwrap();
//! assert_eq!(scene.objects.len(), 1);
//! ```

use std::collections::BTreeMap;

use bevy::{
    asset::{AssetLoader, LoadContext, io::Reader},
    gltf::GltfAssetLabel,
    prelude::*,
};
use serde::Deserialize;

use crate::{
    Attenuation, LightingToggles, PhongColorSpace, PhongDirectionalLight, PhongGlobalLighting,
    PhongInterpolation, PhongMaterial, PhongPointLight, PhongShading, PhongSpotLight, RangeFalloff,
    ShadingMode, SpecularModel,
};

/// An sRGB colour as written, `(r, g, b)`.
pub type Rgb = [f32; 3];

fn srgb(c: Rgb) -> Color {
    Color::srgb(c[0], c[1], c[2])
}

fn v3(v: [f32; 3]) -> Vec3 {
    Vec3::from_array(v)
}

/// A whole scene.
#[derive(Asset, TypePath, Deserialize, Debug, Clone, PartialEq, Default)]
#[serde(deny_unknown_fields, default)]
pub struct PhongScene {
    /// Where the camera is and what it sees.
    pub camera: SceneCamera,
    /// Global ambient light, two-sided lighting, colour space.
    pub lighting: SceneLighting,
    /// The scene-wide shading override and interpolation.
    pub shading: SceneShading,
    /// Which light types and terms are on (all by default).
    pub toggles: LightingToggles,
    /// Materials by name, used by `objects`.
    pub materials: BTreeMap<String, SceneMaterial>,
    /// The meshes.
    pub objects: Vec<SceneObject>,
    /// The lights.
    pub lights: Vec<SceneLight>,
}

/// The camera.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SceneCamera {
    /// Eye position. Default `(0, 2, 8)`.
    pub position: [f32; 3],
    /// The point looked at. Default the origin.
    pub target: [f32; 3],
    /// Up direction. Default `+Y`.
    pub up: [f32; 3],
    /// Vertical field of view in degrees, in `(0, 180)`. Default 45.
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

/// Scene-wide lighting.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SceneLighting {
    /// `I_AL`. Default `(0.2, 0.2, 0.2)`.
    pub ambient: Rgb,
    /// Two-sided lighting. Default off.
    pub two_sided: bool,
    /// `Linear` (default) or `Display`.
    pub color_space: PhongColorSpace,
}

impl Default for SceneLighting {
    fn default() -> Self {
        Self {
            ambient: [0.2; 3],
            two_sided: false,
            color_space: PhongColorSpace::Linear,
        }
    }
}

/// Scene-wide shading.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SceneShading {
    /// `Some(mode)` shades every object in `mode`; `None` (default): each
    /// material's own.
    pub mode: Option<ShadingMode>,
    /// `ScreenLinear` (default) or `Perspective`.
    pub interpolation: PhongInterpolation,
}

/// A specular model, as named in a file.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SceneSpecularModel {
    /// [`SpecularModel::Phong`].
    #[default]
    Phong,
    /// [`SpecularModel::Blinn`].
    Blinn,
}

/// A [`PhongMaterial`].
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SceneMaterial {
    /// `K_A`. Default `(0.8, 0.8, 0.8)`.
    pub ambient: Rgb,
    /// `K_D`. Default `(0.8, 0.8, 0.8)`.
    pub diffuse: Rgb,
    /// `K_S`. Default `(0.5, 0.5, 0.5)`.
    pub specular: Rgb,
    /// `n`. Default 32.
    pub shininess: f32,
    /// `I_E`. Default black.
    pub emissive: Rgb,
    /// `Phong` (default) or `Blinn`.
    pub specular_model: SceneSpecularModel,
    /// No back-face culling. Default off.
    pub double_sided: bool,
    /// `Flat`, `Gouraud` or `Phong` (default).
    pub shading: ShadingMode,
    /// A diffuse texture, an asset path. Default none.
    pub texture: Option<String>,
}

impl Default for SceneMaterial {
    fn default() -> Self {
        Self {
            ambient: [0.8; 3],
            diffuse: [0.8; 3],
            specular: [0.5; 3],
            shininess: crate::material::DEFAULT_SHININESS,
            emissive: [0.0; 3],
            specular_model: SceneSpecularModel::Phong,
            double_sided: false,
            shading: ShadingMode::Phong,
            texture: None,
        }
    }
}

/// A mesh.
#[derive(Deserialize, Debug, Clone, PartialEq)]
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

/// Translation, rotation (Euler angles in degrees, applied X then Y then Z) and scale.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq)]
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
        Self {
            translation: [0.0; 3],
            rotation_degrees: [0.0; 3],
            scale: [1.0; 3],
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
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneObject {
    /// The mesh.
    pub mesh: SceneMesh,
    /// The name of a material in `materials`.
    pub material: String,
    /// Where it is.
    #[serde(default)]
    pub transform: SceneTransform,
}

fn default_white() -> Rgb {
    [1.0; 3]
}

fn default_one() -> f32 {
    1.0
}

fn default_attenuation() -> [f32; 3] {
    [1.0, 0.0, 0.0]
}

fn default_down() -> [f32; 3] {
    [0.0, -1.0, 0.0]
}

fn default_exponent() -> f32 {
    crate::light::DEFAULT_SPOT_EXPONENT
}

fn default_cutoff() -> f32 {
    90.0
}

/// A light.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum SceneLight {
    /// A [`PhongPointLight`].
    Point {
        /// Position.
        position: [f32; 3],
        /// Colour of `I0` (default white).
        #[serde(default = "default_white")]
        color: Rgb,
        /// Multiplier (default 1).
        #[serde(default = "default_one")]
        intensity: f32,
        /// `(kc, kl, kq)` (default `(1, 0, 0)`).
        #[serde(default = "default_attenuation")]
        attenuation: [f32; 3],
        /// Reach in world units (default `None`: no limit); see
        /// [`PhongPointLight::range`].
        #[serde(default)]
        range: Option<f32>,
        /// `Hard` (default) or `Smooth`; see [`RangeFalloff`].
        #[serde(default)]
        range_falloff: RangeFalloff,
        /// Per-light ambient (default black).
        #[serde(default)]
        ambient: Rgb,
        /// Diffuse colour instead of `color`.
        #[serde(default)]
        diffuse: Option<Rgb>,
        /// Specular colour instead of `color`.
        #[serde(default)]
        specular: Option<Rgb>,
    },
    /// A [`PhongDirectionalLight`].
    Directional {
        /// The direction the light travels (default straight down).
        #[serde(default = "default_down")]
        direction: [f32; 3],
        /// Colour of `I0` (default white).
        #[serde(default = "default_white")]
        color: Rgb,
        /// Multiplier (default 1).
        #[serde(default = "default_one")]
        intensity: f32,
        /// Per-light ambient (default black).
        #[serde(default)]
        ambient: Rgb,
        /// Diffuse colour instead of `color`.
        #[serde(default)]
        diffuse: Option<Rgb>,
        /// Specular colour instead of `color`.
        #[serde(default)]
        specular: Option<Rgb>,
    },
    /// A [`PhongSpotLight`].
    Spot {
        /// Position.
        position: [f32; 3],
        /// The direction it points (default straight down).
        #[serde(default = "default_down")]
        direction: [f32; 3],
        /// Colour of `I0` (default white).
        #[serde(default = "default_white")]
        color: Rgb,
        /// Multiplier (default 1).
        #[serde(default = "default_one")]
        intensity: f32,
        /// `(kc, kl, kq)` (default `(1, 0, 0)`).
        #[serde(default = "default_attenuation")]
        attenuation: [f32; 3],
        /// Reach in world units (default `None`: no limit); see
        /// [`PhongPointLight::range`].
        #[serde(default)]
        range: Option<f32>,
        /// `Hard` (default) or `Smooth`; see [`RangeFalloff`].
        #[serde(default)]
        range_falloff: RangeFalloff,
        /// Spot exponent (default 1).
        #[serde(default = "default_exponent")]
        exponent: f32,
        /// Cut-off half-angle in degrees, in `(0, 90]` (default 90).
        #[serde(default = "default_cutoff")]
        cutoff_degrees: f32,
        /// Per-light ambient (default black).
        #[serde(default)]
        ambient: Rgb,
        /// Diffuse colour instead of `color`.
        #[serde(default)]
        diffuse: Option<Rgb>,
        /// Specular colour instead of `color`.
        #[serde(default)]
        specular: Option<Rgb>,
    },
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

fn look_rotation(direction: [f32; 3]) -> Transform {
    let d = v3(direction);
    let up = if d.normalize_or_zero().y.abs() > 0.99 {
        Vec3::Z
    } else {
        Vec3::Y
    };
    Transform::default().looking_to(d, up)
}

impl PhongScene {
    /// Parses and validates a scene.
    pub fn from_ron(text: &str) -> Result<Self, SceneError> {
        let scene: Self = ron::de::from_str(text).map_err(|e| SceneError::Syntax {
            message: e.code.to_string(),
            line: e.span.start.line,
            column: e.span.start.col,
        })?;
        scene.validate()?;
        Ok(scene)
    }

    /// Checks the values a file can get wrong: unknown material names, mesh
    /// sizes, the camera, non-finite numbers. (Light and material values are
    /// sanitized, with warnings, where they are used; see [`crate::sanitize`].)
    pub fn validate(&self) -> Result<(), SceneError> {
        let mut problems = Vec::new();
        let c = &self.camera;
        if !(c.fov_y_degrees > 0.0 && c.fov_y_degrees < 180.0) {
            problems.push(format!(
                "camera.fov_y_degrees is {}, not in (0, 180)",
                c.fov_y_degrees
            ));
        }
        if c.size[0] == 0 || c.size[1] == 0 {
            problems.push(format!("camera.size is {:?}, not at least 1 x 1", c.size));
        }
        if v3(c.position) == v3(c.target)
            || !v3(c.position).is_finite()
            || !v3(c.target).is_finite()
        {
            problems.push("camera.position and camera.target must be finite and differ".into());
        }
        for (i, object) in self.objects.iter().enumerate() {
            if !self.materials.contains_key(&object.material) {
                problems.push(format!(
                    "objects[{i}]: no material named \"{}\"",
                    object.material
                ));
            }
            let positive = |v: f32| v.is_finite() && v > 0.0;
            let ok = match &object.mesh {
                SceneMesh::Cube { size } => size.iter().all(|&v| positive(v)),
                SceneMesh::Sphere {
                    radius,
                    sectors,
                    stacks,
                } => positive(*radius) && *sectors >= 3 && *stacks >= 2,
                SceneMesh::Plane { size, .. } => size.iter().all(|&v| positive(v)),
                SceneMesh::Cylinder {
                    radius,
                    height,
                    resolution,
                } => positive(*radius) && positive(*height) && *resolution >= 3,
                SceneMesh::Torus {
                    minor_radius,
                    major_radius,
                    minor_resolution,
                    major_resolution,
                } => {
                    positive(*minor_radius)
                        && positive(*major_radius)
                        && *minor_resolution >= 3
                        && *major_resolution >= 3
                }
                SceneMesh::Cone {
                    radius,
                    height,
                    resolution,
                } => positive(*radius) && positive(*height) && *resolution >= 3,
                SceneMesh::Tetrahedron => true,
                SceneMesh::Gltf { path } => !path.is_empty(),
            };
            if !ok {
                problems.push(format!(
                    "objects[{i}]: {:?} needs positive finite sizes (and at least 3 segments)",
                    object.mesh
                ));
            }
            let t = &object.transform;
            if !(v3(t.translation).is_finite()
                && v3(t.rotation_degrees).is_finite()
                && v3(t.scale).is_finite())
            {
                problems.push(format!("objects[{i}]: the transform is not finite"));
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(SceneError::Invalid(problems))
        }
    }

    /// The asset paths of the files the scene refers to (glTF meshes and
    /// textures), to check that they exist before loading.
    pub fn asset_paths(&self) -> Vec<&str> {
        let meshes = self.objects.iter().filter_map(|o| match &o.mesh {
            SceneMesh::Gltf { path } => Some(path.as_str()),
            _ => None,
        });
        let textures = self.materials.values().filter_map(|m| m.texture.as_deref());
        meshes.chain(textures).collect()
    }

    /// The scene-wide settings as the plugin's resources.
    pub fn resources(&self) -> (PhongGlobalLighting, PhongShading, LightingToggles) {
        let l = &self.lighting;
        (
            PhongGlobalLighting {
                ambient: srgb(l.ambient),
                two_sided: l.two_sided,
                color_space: l.color_space,
            },
            PhongShading {
                override_mode: self.shading.mode,
                interpolation: self.shading.interpolation,
            },
            self.toggles,
        )
    }

    /// The material named `name` as a [`PhongMaterial`] (textures loaded with `assets`).
    fn material(m: &SceneMaterial, assets: &AssetServer) -> PhongMaterial {
        PhongMaterial {
            ambient: srgb(m.ambient),
            diffuse: srgb(m.diffuse),
            specular: srgb(m.specular),
            shininess: m.shininess,
            emissive: srgb(m.emissive),
            diffuse_texture: m.texture.as_ref().map(|path| assets.load(path.clone())),
            specular_model: match m.specular_model {
                SceneSpecularModel::Phong => SpecularModel::Phong,
                SceneSpecularModel::Blinn => SpecularModel::Blinn,
            },
            double_sided: m.double_sided,
            shading: m.shading,
        }
    }

    fn mesh(mesh: &SceneMesh, meshes: &mut Assets<Mesh>, assets: &AssetServer) -> Handle<Mesh> {
        match mesh {
            SceneMesh::Cube { size } => meshes.add(Cuboid::from_size(v3(*size))),
            SceneMesh::Sphere {
                radius,
                sectors,
                stacks,
            } => meshes.add(Sphere::new(*radius).mesh().uv(*sectors, *stacks)),
            SceneMesh::Plane { size, subdivisions } => meshes.add(
                Plane3d::default()
                    .mesh()
                    .size(size[0], size[1])
                    .subdivisions(*subdivisions),
            ),
            SceneMesh::Cylinder {
                radius,
                height,
                resolution,
            } => meshes.add(
                Cylinder::new(*radius, *height)
                    .mesh()
                    .resolution(*resolution),
            ),
            SceneMesh::Torus {
                minor_radius,
                major_radius,
                minor_resolution,
                major_resolution,
            } => meshes.add(
                Torus::new(*minor_radius, *major_radius)
                    .mesh()
                    .minor_resolution(*minor_resolution as usize)
                    .major_resolution(*major_resolution as usize),
            ),
            SceneMesh::Cone {
                radius,
                height,
                resolution,
            } => meshes.add(Cone::new(*radius, *height).mesh().resolution(*resolution)),
            SceneMesh::Tetrahedron => meshes.add(Tetrahedron::default().mesh()),
            SceneMesh::Gltf { path } => assets.load(
                GltfAssetLabel::Primitive {
                    mesh: 0,
                    primitive: 0,
                }
                .from_asset(path.clone()),
            ),
        }
    }

    /// Spawns the objects and lights as children of `parent`, and inserts
    /// the scene-wide resources; returns the entities spawned. The camera is
    /// not spawned: use [`SceneCamera::transform`] and [`SceneCamera::projection`].
    pub fn spawn(&self, world: &mut World, parent: Entity) -> Vec<Entity> {
        let mut spawned = Vec::new();
        let (lighting, shading, toggles) = self.resources();
        world.insert_resource(lighting);
        world.insert_resource(shading);
        world.insert_resource(toggles);
        let assets = world.resource::<AssetServer>().clone();
        let materials: BTreeMap<&str, Handle<PhongMaterial>> = self
            .materials
            .iter()
            .map(|(name, m)| {
                let material = Self::material(m, &assets);
                (
                    name.as_str(),
                    world.resource_mut::<Assets<PhongMaterial>>().add(material),
                )
            })
            .collect();
        for object in &self.objects {
            let Some(material) = materials.get(object.material.as_str()) else {
                warn!(
                    "bevy_phong: scene object uses unknown material \"{}\"; skipped",
                    object.material
                );
                continue;
            };
            let mesh = Self::mesh(
                &object.mesh,
                &mut world.resource_mut::<Assets<Mesh>>(),
                &assets,
            );
            let entity = world.spawn((
                Mesh3d(mesh),
                MeshMaterial3d(material.clone()),
                object.transform.to_transform(),
                ChildOf(parent),
            ));
            spawned.push(entity.id());
        }
        for light in &self.lights {
            let mut entity = world.spawn(ChildOf(parent));
            spawned.push(entity.id());
            match light {
                SceneLight::Point {
                    position,
                    color,
                    intensity,
                    attenuation,
                    range,
                    range_falloff,
                    ambient,
                    diffuse,
                    specular,
                } => entity.insert((
                    PhongPointLight {
                        color: srgb(*color),
                        intensity: *intensity,
                        attenuation: Attenuation::new(
                            attenuation[0],
                            attenuation[1],
                            attenuation[2],
                        ),
                        range: *range,
                        range_falloff: *range_falloff,
                        ambient_color: srgb(*ambient),
                        diffuse_color: diffuse.map(srgb),
                        specular_color: specular.map(srgb),
                    },
                    Transform::from_translation(v3(*position)),
                )),
                SceneLight::Directional {
                    direction,
                    color,
                    intensity,
                    ambient,
                    diffuse,
                    specular,
                } => entity.insert((
                    PhongDirectionalLight {
                        color: srgb(*color),
                        intensity: *intensity,
                        ambient_color: srgb(*ambient),
                        diffuse_color: diffuse.map(srgb),
                        specular_color: specular.map(srgb),
                    },
                    look_rotation(*direction),
                )),
                SceneLight::Spot {
                    position,
                    direction,
                    color,
                    intensity,
                    attenuation,
                    range,
                    range_falloff,
                    exponent,
                    cutoff_degrees,
                    ambient,
                    diffuse,
                    specular,
                } => entity.insert((
                    PhongSpotLight {
                        color: srgb(*color),
                        intensity: *intensity,
                        attenuation: Attenuation::new(
                            attenuation[0],
                            attenuation[1],
                            attenuation[2],
                        ),
                        range: *range,
                        range_falloff: *range_falloff,
                        exponent: *exponent,
                        cutoff_angle: cutoff_degrees.to_radians(),
                        ambient_color: srgb(*ambient),
                        diffuse_color: diffuse.map(srgb),
                        specular_color: specular.map(srgb),
                    },
                    Transform {
                        translation: v3(*position),
                        ..look_rotation(*direction)
                    },
                )),
            };
        }
        spawned
    }
}

/// Loads `.phong.ron` files as [`PhongScene`] assets.
#[derive(Default, TypePath)]
pub struct PhongSceneLoader;

impl AssetLoader for PhongSceneLoader {
    type Asset = PhongScene;
    type Settings = ();
    type Error = SceneLoadError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _settings: &(),
        load_context: &mut LoadContext<'_>,
    ) -> Result<PhongScene, SceneLoadError> {
        let mut bytes = Vec::new();
        reader
            .read_to_end(&mut bytes)
            .await
            .map_err(|e| SceneLoadError(format!("{}: {e}", load_context.path())))?;
        let text = String::from_utf8(bytes)
            .map_err(|e| SceneLoadError(format!("{}: {e}", load_context.path())))?;
        PhongScene::from_ron(&text)
            .map_err(|e| SceneLoadError(format!("{}:{e}", load_context.path())))
    }

    fn extensions(&self) -> &[&str] {
        &["phong.ron"]
    }
}

/// Why a scene asset failed to load (the file, line and column, what is wrong).
#[derive(Debug)]
pub struct SceneLoadError(pub String);

impl core::fmt::Display for SceneLoadError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SceneLoadError {}

/// Spawns a [`PhongScene`] asset under this entity, and again each time the
/// asset changes (hot reloading).
#[derive(Component, Debug, Clone)]
#[require(Transform, Visibility)]
pub struct PhongSceneRoot(pub Handle<PhongScene>);

/// Marks what a [`PhongSceneRoot`] spawned, so that a reload replaces it.
#[derive(Component, Debug, Clone, Copy)]
pub struct PhongSceneRootSpawned;

/// Scenes loaded or changed since the last [`spawn_phong_scenes`].
#[derive(Resource, Debug, Default)]
pub struct PendingPhongScenes(pub Vec<AssetId<PhongScene>>);

/// Collects the scenes that were loaded or changed.
///
/// Runs in `Update`, in [`PhongSystems::Scenes`](crate::PhongSystems::Scenes).
pub fn collect_phong_scene_changes(
    mut events: MessageReader<AssetEvent<PhongScene>>,
    mut pending: ResMut<PendingPhongScenes>,
) {
    for event in events.read() {
        if let AssetEvent::Added { id }
        | AssetEvent::LoadedWithDependencies { id }
        | AssetEvent::Modified { id } = event
        {
            pending.0.push(*id);
        }
    }
}

/// (Re)spawns every [`PhongSceneRoot`] whose scene was loaded or changed:
/// what it spawned before is despawned first.
///
/// Runs in `Update`, in [`PhongSystems::Scenes`](crate::PhongSystems::Scenes),
/// after [`collect_phong_scene_changes`].
pub fn spawn_phong_scenes(world: &mut World) {
    let mut changed = core::mem::take(&mut world.resource_mut::<PendingPhongScenes>().0);
    changed.dedup();
    if changed.is_empty() {
        return;
    }
    let roots: Vec<(Entity, Handle<PhongScene>)> = world
        .query::<(Entity, &PhongSceneRoot)>()
        .iter(world)
        .filter(|(_, root)| changed.contains(&root.0.id()))
        .map(|(e, root)| (e, root.0.clone()))
        .collect();
    for (root, handle) in roots {
        let old: Vec<Entity> = world
            .query_filtered::<(Entity, &ChildOf), With<PhongSceneRootSpawned>>()
            .iter(world)
            .filter(|(_, parent)| parent.parent() == root)
            .map(|(e, _)| e)
            .collect();
        for e in old {
            world.despawn(e);
        }
        let Some(scene) = world.resource::<Assets<PhongScene>>().get(&handle).cloned() else {
            continue;
        };
        for e in scene.spawn(world, root) {
            world.entity_mut(e).insert(PhongSceneRootSpawned);
        }
    }
}
