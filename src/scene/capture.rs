//! Writing a scene back: what a spawned [`PhongScene`] looks like now, after
//! its materials, lights, objects and the global settings were changed at run
//! time (the room's live parameters), as a scene file again.

use bevy::light::{NotShadowCaster, NotShadowReceiver};
use bevy::prelude::*;

use super::format::{
    PhongScene, SceneDirectionalLight, SceneLight, SceneMaterial, ScenePointLight, SceneSpotLight,
    SceneTransform,
};
use crate::{
    light::{PhongDirectionalLight, PhongPointLight, PhongSpotLight},
    material::PhongMaterial,
    reference::color_index::ColorIndices,
    settings::PhongGlobalLighting,
    shading::PhongShading,
    toggles::LightingToggles,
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

impl SceneMaterial {
    /// This material with the values of `m`. Its texture and map paths are
    /// kept (a loaded handle names no path), and so is the absence of colour indices
    /// where `m` still has those the file's palette gave it (`ramp`, see
    /// [`PhongScene::palette`]), or the defaults where it got none.
    pub fn with_values_of(&self, m: &PhongMaterial, ramp: Option<ColorIndices>) -> Self {
        let given = ramp.unwrap_or_default();
        Self {
            texture: self.texture.clone(),
            normal_map: self.normal_map.clone(),
            emissive_texture: self.emissive_texture.clone(),
            specular_texture: self.specular_texture.clone(),
            occlusion_texture: self.occlusion_texture.clone(),
            metallic_roughness_texture: self.metallic_roughness_texture.clone(),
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
    /// This light with the components of `entity` (its own kind's; a light
    /// whose kind changed keeps what the file said) and its placement.
    fn with_values_of(&self, entity: EntityRef) -> Self {
        let transform = entity.get::<Transform>().copied().unwrap_or_default();
        let position = transform.translation.to_array();
        let direction = transform.forward().as_vec3().to_array();
        match self {
            Self::Point(_) => match entity.get::<PhongPointLight>() {
                Some(&light) => Self::Point(ScenePointLight { position, light }),
                None => self.clone(),
            },
            Self::Spot(_) => match entity.get::<PhongSpotLight>() {
                Some(&light) => Self::Spot(SceneSpotLight {
                    position,
                    direction,
                    light,
                }),
                None => self.clone(),
            },
            Self::Directional(file) => match entity.get::<PhongDirectionalLight>() {
                Some(&light) => Self::Directional(SceneDirectionalLight {
                    direction,
                    light,
                    ..*file
                }),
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
        out.lighting = *world.resource::<PhongGlobalLighting>();
        out.shading = *world.resource::<PhongShading>();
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
