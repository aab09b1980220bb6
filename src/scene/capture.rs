//! Writing a scene back: what a spawned [`PhongScene`] looks like now, after
//! its materials, lights, objects and the global settings were changed at run
//! time (the room's live parameters), as a scene file again.

use bevy::light::{NotShadowCaster, NotShadowReceiver};
use bevy::prelude::*;

use super::format::{PhongScene, SceneLight, SceneLighting, SceneMaterial, SceneTransform, rgb};
use crate::{
    Attenuation, LightingToggles, PhongDirectionalLight, PhongGlobalLighting, PhongMaterial,
    PhongPointLight, PhongShading, PhongSpotLight, reference::color_index::ColorIndices,
};

/// Which entry of its scene file a spawned entity is (added by
/// [`PhongScene::spawn`]): the index into `objects` or into `lights`.
#[derive(Component, Reflect, Debug, Clone, Copy, PartialEq, Eq)]
#[reflect(Component, Debug, Clone, PartialEq)]
pub enum PhongSceneItem {
    /// `objects[i]`.
    Object(usize),
    /// `lights[i]`.
    Light(usize),
}

fn attenuation(a: Attenuation) -> [f32; 3] {
    [a.constant, a.linear, a.quadratic]
}

impl SceneMaterial {
    /// This material with the values of `m`. Its texture path is kept (a
    /// loaded handle names no path), and so is the absence of colour indices
    /// where `m` still has those the file's palette gave it (`ramp`, see
    /// [`PhongScene::palette`]), or the defaults where it got none.
    pub fn with_values_of(&self, m: &PhongMaterial, ramp: Option<ColorIndices>) -> Self {
        let given = ramp.unwrap_or_default();
        Self {
            texture: self.texture.clone(),
            color_indices: (self.color_indices.is_some() || m.color_indices != given)
                .then_some(m.color_indices),
            ..SceneMaterial::from(m)
        }
    }
}

impl SceneTransform {
    /// A transform as a file writes it (rotation as degrees about X, Y, Z,
    /// the order [`to_transform`](Self::to_transform) reads them in).
    pub fn from_transform(t: &Transform) -> Self {
        let (z, y, x) = t.rotation.to_euler(EulerRot::ZYX);
        Self {
            translation: t.translation.to_array(),
            rotation_degrees: [x, y, z].map(f32::to_degrees),
            scale: t.scale.to_array(),
        }
    }
}

impl SceneLight {
    /// This light with the values of the components of `entity` (those of
    /// its own kind; a light whose kind changed keeps what the file said).
    fn with_values_of(&self, entity: EntityRef) -> Self {
        let transform = entity.get::<Transform>().copied().unwrap_or_default();
        let forward = transform.forward().as_vec3().to_array();
        match self {
            Self::Point(file) => match entity.get::<PhongPointLight>() {
                Some(l) => {
                    let mut out = *file;
                    out.position = transform.translation.to_array();
                    out.color = rgb(l.color);
                    out.intensity = l.intensity;
                    out.attenuation = attenuation(l.attenuation);
                    out.range = l.range;
                    out.range_falloff = l.range_falloff;
                    out.ambient = rgb(l.ambient_color);
                    out.diffuse = l.diffuse_color.map(rgb);
                    out.specular = l.specular_color.map(rgb);
                    out.shadows = l.shadows;
                    out.shadow_depth_bias = l.shadow_depth_bias;
                    out.shadow_normal_bias = l.shadow_normal_bias;
                    Self::Point(out)
                }
                None => self.clone(),
            },
            Self::Spot(file) => match entity.get::<PhongSpotLight>() {
                Some(l) => {
                    let mut out = *file;
                    out.position = transform.translation.to_array();
                    out.direction = forward;
                    out.color = rgb(l.color);
                    out.intensity = l.intensity;
                    out.attenuation = attenuation(l.attenuation);
                    out.range = l.range;
                    out.range_falloff = l.range_falloff;
                    out.exponent = l.exponent;
                    out.cutoff_degrees = l.cutoff_angle.to_degrees();
                    out.ambient = rgb(l.ambient_color);
                    out.diffuse = l.diffuse_color.map(rgb);
                    out.specular = l.specular_color.map(rgb);
                    out.shadows = l.shadows;
                    out.shadow_depth_bias = l.shadow_depth_bias;
                    out.shadow_normal_bias = l.shadow_normal_bias;
                    Self::Spot(out)
                }
                None => self.clone(),
            },
            Self::Directional(file) => match entity.get::<PhongDirectionalLight>() {
                Some(l) => {
                    let mut out = *file;
                    out.direction = forward;
                    out.color = rgb(l.color);
                    out.intensity = l.intensity;
                    out.ambient = rgb(l.ambient_color);
                    out.diffuse = l.diffuse_color.map(rgb);
                    out.specular = l.specular_color.map(rgb);
                    out.shadows = l.shadows;
                    out.shadow_depth_bias = l.shadow_depth_bias;
                    out.shadow_normal_bias = l.shadow_normal_bias;
                    Self::Directional(out)
                }
                None => self.clone(),
            },
        }
    }
}

impl PhongScene {
    /// This scene as the world now shows the copy spawned under `root`: each
    /// object's transform and material values (a material shared by several
    /// objects takes the values of the first one found), each light's
    /// components and placement, and the global settings from the
    /// resources. Entries whose entities are gone keep the file's values;
    /// the camera, meshes, palette and fog are the file's. It says the
    /// current [`FORMAT_VERSION`](Self::FORMAT_VERSION).
    pub fn captured(&self, world: &mut World, root: Entity) -> PhongScene {
        let mut items = world.query::<(EntityRef, &PhongSceneItem, &ChildOf)>();
        let world = &*world;
        let mut out = self.clone();
        out.version = super::format::SceneVersion::default();
        out.lighting = SceneLighting::from(world.resource::<PhongGlobalLighting>());
        out.shading = world.resource::<PhongShading>().into();
        out.toggles = *world.resource::<LightingToggles>();
        let materials = world.resource::<Assets<PhongMaterial>>();
        let (_, ramps) = self.palette();
        let mut materials_done = std::collections::BTreeSet::new();
        for (entity, item, parent) in items.iter(world) {
            if parent.parent() != root {
                continue;
            }
            match *item {
                PhongSceneItem::Object(i) => {
                    let Some(object) = out.objects.get_mut(i) else {
                        continue;
                    };
                    if let Some(t) = entity.get::<Transform>() {
                        object.transform = SceneTransform::from_transform(t);
                    }
                    object.cast_shadows = !entity.contains::<NotShadowCaster>();
                    object.receive_shadows = !entity.contains::<NotShadowReceiver>();
                    let name = object.material.clone();
                    let material = entity
                        .get::<MeshMaterial3d<PhongMaterial>>()
                        .and_then(|m| materials.get(&m.0));
                    let ramp = ramps.get(name.as_str()).copied();
                    if let (Some(m), Some(file)) = (material, out.materials.get_mut(&name))
                        && materials_done.insert(name)
                    {
                        *file = file.with_values_of(m, ramp);
                    }
                }
                PhongSceneItem::Light(i) => {
                    if let Some(light) = out.lights.get_mut(i) {
                        *light = light.with_values_of(entity);
                    }
                }
            }
        }
        out
    }

    /// The scene as a `.phong.ron` file that [`from_ron`](Self::from_ron)
    /// reads back as it is (every field written out, but a material's
    /// `pinned` settings where it pins none).
    pub fn to_ron(&self) -> Result<String, ron::Error> {
        let config = ron::ser::PrettyConfig::new()
            .extensions(ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES)
            .struct_names(false);
        ron::ser::to_string_pretty(self, config)
    }
}
