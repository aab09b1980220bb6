//! Spawning scenes: [`PhongScene`] into a world, and the [`PhongSceneRoot`]
//! component that spawns its own copy of a scene asset whenever it is added,
//! its handle changes or the file is reloaded.

use std::collections::BTreeMap;

use bevy::{
    asset::AssetLoadFailedEvent,
    ecs::query::QueryState,
    gltf::GltfAssetLabel,
    image::ImageLoaderSettings,
    light::{NotShadowCaster, NotShadowReceiver},
    platform::collections::HashMap,
    prelude::*,
};

use super::{
    capture::PhongSceneItem,
    format::{
        PhongScene, SceneDirectionalLight, SceneLight, SceneMaterial, SceneMesh, ScenePointLight,
        SceneSpotLight, v3,
    },
};
use crate::{
    file_values,
    light::{PhongDirectionalLight, PhongPointLight, PhongSpotLight},
    material::{PhongMaterial, PhongMetallicRoughness},
    palette::{ColorIndexPalette, SCENE_RAMP_STEPS},
    reference::color_index::ColorIndices,
    settings::PhongGlobalLighting,
    shading::PhongShading,
    toggles::LightingToggles,
};

/// A scene file's global settings as the plugin's resources.
#[derive(Debug, Clone, PartialEq, Reflect)]
#[reflect(Debug, Clone, PartialEq)]
pub struct SceneSettings {
    /// Global ambient light, two-sided lighting, colour space.
    pub lighting: PhongGlobalLighting,
    /// The scene-wide shading override and interpolation.
    pub shading: PhongShading,
    /// Which light types and terms are on.
    pub toggles: LightingToggles,
    /// The palette of colour-index mode ([`PhongScene::palette`]).
    pub palette: ColorIndexPalette,
}

impl SceneSettings {
    /// Inserts the four resources.
    pub fn insert_into(&self, world: &mut World) {
        world.insert_resource(self.lighting);
        world.insert_resource(self.shading);
        world.insert_resource(self.toggles);
        world.insert_resource(self.palette.clone());
    }

    /// Inserts those of the four resources that differ from `previous`
    /// (all of them when there is none), so that what the user changed at
    /// run time in the others survives a reload.
    fn insert_changed(&self, previous: Option<&Self>, world: &mut World) {
        if previous.is_none_or(|p| p.lighting != self.lighting) {
            world.insert_resource(self.lighting);
        }
        if previous.is_none_or(|p| p.shading != self.shading) {
            world.insert_resource(self.shading);
        }
        if previous.is_none_or(|p| p.toggles != self.toggles) {
            world.insert_resource(self.toggles);
        }
        if previous.is_none_or(|p| p.palette != self.palette) {
            world.insert_resource(self.palette.clone());
        }
    }
}

fn look_rotation(direction: [f32; 3]) -> Transform {
    let d = v3(direction);
    let up = if d.normalize_or_zero().y.abs() > 0.99 {
        Vec3::Z
    } else {
        Vec3::Y
    };
    Transform::default().looking_to(d, up)
}

impl SceneMaterial {
    /// As a [`PhongMaterial`] (its texture and maps loaded with `assets`).
    /// Its colour indices are the file's, or the default where it names none
    /// (see [`PhongScene::palette`] for the ramps a scene gives those).
    pub fn to_material(&self, assets: &AssetServer) -> PhongMaterial {
        let load = |path: &Option<String>| path.as_ref().map(|path| assets.load(path.clone()));
        // Normals and occlusion are data, not colours: not sRGB-decoded.
        let load_linear = |path: &Option<String>| {
            path.as_ref().map(|path| {
                assets
                    .load_builder()
                    .with_settings(|s: &mut ImageLoaderSettings| s.is_srgb = false)
                    .load(path.clone())
            })
        };
        PhongMaterial {
            diffuse_texture: load(&self.texture),
            normal_map: load_linear(&self.normal_map),
            emissive_texture: load(&self.emissive_texture),
            specular_texture: load(&self.specular_texture),
            occlusion_texture: load_linear(&self.occlusion_texture),
            metallic_roughness: match (
                load_linear(&self.metallic_roughness_texture),
                &self.material.metallic_roughness,
            ) {
                (Some(texture), given) => Some(PhongMetallicRoughness {
                    texture,
                    ..given.clone().unwrap_or_default()
                }),
                (None, given) => given.clone(),
            },
            ..self.to_material_values()
        }
    }

    /// As a [`PhongMaterial`] without its texture and maps (nothing loaded).
    pub fn to_material_values(&self) -> PhongMaterial {
        PhongMaterial {
            color_indices: self.color_indices.unwrap_or_default(),
            alpha_mode: self.to_alpha_mode(),
            ..self.material.clone()
        }
    }
}

impl SceneMesh {
    /// The mesh, made or loaded (glTF).
    pub fn to_mesh(&self, meshes: &mut Assets<Mesh>, assets: &AssetServer) -> Handle<Mesh> {
        match self {
            Self::Cube { size } => meshes.add(Cuboid::from_size(v3(*size))),
            Self::Sphere {
                radius,
                sectors,
                stacks,
            } => meshes.add(Sphere::new(*radius).mesh().uv(*sectors, *stacks)),
            Self::Plane { size, subdivisions } => meshes.add(
                Plane3d::default()
                    .mesh()
                    .size(size[0], size[1])
                    .subdivisions(*subdivisions),
            ),
            Self::Cylinder {
                radius,
                height,
                resolution,
            } => meshes.add(
                Cylinder::new(*radius, *height)
                    .mesh()
                    .resolution(*resolution),
            ),
            Self::Torus {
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
            Self::Cone {
                radius,
                height,
                resolution,
            } => meshes.add(Cone::new(*radius, *height).mesh().resolution(*resolution)),
            Self::Tetrahedron => meshes.add(Tetrahedron::default().mesh()),
            Self::Gltf { path } => assets.load(
                GltfAssetLabel::Primitive {
                    mesh: 0,
                    primitive: 0,
                }
                .from_asset(path.clone()),
            ),
        }
    }
}

impl ScenePointLight {
    /// The component and where it is.
    pub fn to_component(&self) -> (PhongPointLight, Transform) {
        (self.light, Transform::from_translation(v3(self.position)))
    }
}

impl SceneSpotLight {
    /// The component and where it is.
    pub fn to_component(&self) -> (PhongSpotLight, Transform) {
        (
            self.light,
            Transform {
                translation: v3(self.position),
                ..look_rotation(self.direction)
            },
        )
    }
}

impl SceneDirectionalLight {
    /// The component and which way it shines.
    pub fn to_component(&self) -> (PhongDirectionalLight, Transform) {
        (self.light, look_rotation(self.direction))
    }
}

impl PhongScene {
    /// The palette of colour-index mode and the indices of the materials that
    /// name none: the file's `palette` (or the default grey ramp), then, for
    /// each such material in name order, a ramp of its colours
    /// ([`ColorIndexPalette::push_material_ramp`] with [`SCENE_RAMP_STEPS`],
    /// under the file's ambient light, in its colour space). A material whose
    /// ramp does not fit keeps the default indices (with one warning).
    pub fn palette(&self) -> (ColorIndexPalette, BTreeMap<&str, ColorIndices>) {
        let mut palette = match &self.palette {
            Some(colors) => ColorIndexPalette {
                colors: colors
                    .iter()
                    .map(|&c| file_values::from_srgb_triple(c))
                    .collect(),
            },
            None => ColorIndexPalette::default(),
        };
        let lighting = self.lighting;
        let mut ramps = BTreeMap::new();
        let mut left_out = 0;
        for (name, m) in self
            .materials
            .iter()
            .filter(|(_, m)| m.color_indices.is_none())
        {
            let material = m.to_material_values();
            match palette.push_material_ramp(
                &material,
                lighting.ambient,
                SCENE_RAMP_STEPS,
                lighting.color_space,
            ) {
                Some(indices) => {
                    ramps.insert(name.as_str(), indices);
                }
                None => left_out += 1,
            }
        }
        if left_out > 0 {
            warn!(
                "bevy_phong: the palette has no room for the colour ramps of {left_out} \
                 materials; they keep the default colour indices"
            );
        }
        (palette, ramps)
    }

    /// The file's global settings as the plugin's resources.
    pub fn settings(&self) -> SceneSettings {
        SceneSettings {
            lighting: self.lighting,
            shading: self.shading,
            toggles: self.toggles,
            palette: self.palette().0,
        }
    }

    /// Spawns the objects and lights as children of `parent` and returns the
    /// entities spawned. Neither the camera nor the global settings are
    /// touched: use [`SceneCamera::transform`](super::SceneCamera::transform),
    /// [`SceneCamera::projection`](super::SceneCamera::projection) and
    /// [`settings`](Self::settings) for them.
    pub fn spawn(&self, world: &mut World, parent: Entity) -> Vec<Entity> {
        let mut spawned = Vec::new();
        let assets = world.resource::<AssetServer>().clone();
        let (_, ramps) = self.palette();
        let materials: BTreeMap<&str, Handle<PhongMaterial>> = self
            .materials
            .iter()
            .map(|(name, m)| {
                let mut material = m.to_material(&assets);
                if let Some(&indices) = ramps.get(name.as_str()) {
                    material.color_indices = indices;
                }
                (
                    name.as_str(),
                    world.resource_mut::<Assets<PhongMaterial>>().add(material),
                )
            })
            .collect();
        for (i, object) in self.objects.iter().enumerate() {
            let Some(material) = materials.get(object.material.as_str()) else {
                warn!(
                    "bevy_phong: scene object uses unknown material \"{}\"; skipped",
                    object.material
                );
                continue;
            };
            let mesh = object
                .mesh
                .to_mesh(&mut world.resource_mut::<Assets<Mesh>>(), &assets);
            let mut entity = world.spawn((
                Mesh3d(mesh),
                MeshMaterial3d(material.clone()),
                object.transform.to_transform(),
                ChildOf(parent),
                PhongSceneItem::Object(i),
                // How the trace and the probe name what casts a shadow.
                Name::new(format!("object {i} ({})", object.material)),
            ));
            if !object.cast_shadows {
                entity.insert(NotShadowCaster);
            }
            if !object.receive_shadows {
                entity.insert(NotShadowReceiver);
            }
            spawned.push(entity.id());
        }
        for (i, light) in self.lights.iter().enumerate() {
            let mut entity = world.spawn((ChildOf(parent), PhongSceneItem::Light(i)));
            spawned.push(entity.id());
            match light {
                SceneLight::Point(light) => entity.insert(light.to_component()),
                SceneLight::Directional(light) => entity.insert(light.to_component()),
                SceneLight::Spot(light) => entity.insert(light.to_component()),
            };
            if let SceneLight::Directional(SceneDirectionalLight {
                cascades: Some(cascades),
                ..
            }) = light
                && cascades.problem().is_none()
            {
                entity.insert(cascades.to_config());
            }
        }
        spawned
    }
}

/// Spawns a [`PhongScene`] asset under this entity: its own copy, as soon as
/// the asset is loaded, whenever the component is added (a second root of the
/// same file, a respawn) or its handle changes, and again when the file is
/// reloaded (Bevy's file watcher), what it spawned before despawned first.
///
/// With [`apply_settings`](Self::apply_settings) (the default) it also sets
/// [`PhongGlobalLighting`], [`PhongShading`], [`LightingToggles`] and the
/// [`ColorIndexPalette`] from the file when it spawns; on a reload, only those
/// of the four the file itself
/// changed, so that toggles flipped at run time (keys 1–7) stay as they are.
#[derive(Component, Reflect, Debug, Clone, PartialEq)]
#[reflect(Component, Debug, Clone, PartialEq)]
#[require(Transform, Visibility)]
pub struct PhongSceneRoot {
    /// The scene file.
    pub scene: Handle<PhongScene>,
    /// Whether the file's global settings (lighting, shading, toggles) are
    /// applied to the app's resources. Default `true`.
    pub apply_settings: bool,
}

impl PhongSceneRoot {
    /// A root that spawns `scene` and applies its settings.
    pub fn new(scene: Handle<PhongScene>) -> Self {
        Self {
            scene,
            apply_settings: true,
        }
    }

    /// The same root, leaving the app's resources alone.
    pub fn without_settings(mut self) -> Self {
        self.apply_settings = false;
        self
    }
}

/// What a [`PhongSceneRoot`] has spawned: which scene asset, and the
/// settings it applied. Added by the plugin; read it to know whether (and
/// which) scene a root shows.
#[derive(Component, Reflect, Debug, Clone, PartialEq)]
#[reflect(Component, Debug, Clone, PartialEq)]
pub struct PhongSceneInstance {
    scene: AssetId<PhongScene>,
    settings: SceneSettings,
    stale: bool,
}

impl PhongSceneInstance {
    /// The scene asset spawned.
    pub fn scene(&self) -> AssetId<PhongScene> {
        self.scene
    }

    /// The file's settings when it was spawned.
    pub fn settings(&self) -> &SceneSettings {
        &self.settings
    }
}

/// Marks what a [`PhongSceneRoot`] spawned, so that a reload replaces it.
#[derive(Component, Reflect, Debug, Clone, Copy)]
#[reflect(Component, Debug, Clone)]
pub struct PhongSceneRootSpawned;

/// Marks the copies of every reloaded scene asset stale (modified, or added
/// again after a failed load removed it), so that [`spawn_phong_scenes`]
/// spawns them again. A reload that fails changes nothing: the last good
/// scene stays on screen.
///
/// Runs in `Update`, in [`PhongSystems::Scenes`](crate::PhongSystems::Scenes).
pub fn mark_reloaded_phong_scenes(
    mut events: MessageReader<AssetEvent<PhongScene>>,
    mut instances: Query<&mut PhongSceneInstance>,
) {
    for event in events.read() {
        if let AssetEvent::Modified { id }
        | AssetEvent::Added { id }
        | AssetEvent::LoadedWithDependencies { id } = event
        {
            for mut instance in &mut instances {
                if instance.scene == *id {
                    instance.stale = true;
                }
            }
        }
    }
}

/// Logs one warning for each scene file that failed to load or reload (Bevy
/// logs its own error too, once per attempt; a reload is attempted twice):
/// the file, line and column and what is wrong, and that what was on screen
/// stays. Again only when the error changes; a good load clears it.
///
/// Runs in `Update`, in [`PhongSystems::Scenes`](crate::PhongSystems::Scenes).
pub fn report_failed_phong_scenes(
    mut failures: MessageReader<AssetLoadFailedEvent<PhongScene>>,
    mut loads: MessageReader<AssetEvent<PhongScene>>,
    mut reported: Local<HashMap<AssetId<PhongScene>, String>>,
) {
    for event in loads.read() {
        if let AssetEvent::LoadedWithDependencies { id } | AssetEvent::Removed { id } = event {
            reported.remove(id);
        }
    }
    for failure in failures.read() {
        // Bevy's error carries a backtrace: the first line is the reason.
        let error = failure.error.to_string();
        let reason = error.lines().next().unwrap_or_default().to_string();
        if reported.get(&failure.id) != Some(&reason) {
            warn!(
                "bevy_phong: the scene `{}` did not load ({reason}); what it showed stays on \
                 screen until the file is fixed",
                failure.path
            );
            reported.insert(failure.id, reason);
        }
    }
}

/// Spawns every [`PhongSceneRoot`] whose scene is loaded and that shows no
/// copy of it yet (new, with a changed handle, or stale after a reload):
/// what it spawned before is despawned first.
///
/// Runs in `Update`, in [`PhongSystems::Scenes`](crate::PhongSystems::Scenes),
/// after [`mark_reloaded_phong_scenes`].
pub fn spawn_phong_scenes(
    world: &mut World,
    roots: &mut QueryState<(Entity, &PhongSceneRoot, Option<&PhongSceneInstance>)>,
    children: &mut QueryState<(Entity, &ChildOf), With<PhongSceneRootSpawned>>,
) {
    let due: Vec<(Entity, PhongSceneRoot, Option<SceneSettings>)> = roots
        .iter(world)
        .filter(|(_, root, instance)| {
            instance.is_none_or(|i| i.stale || i.scene != root.scene.id())
        })
        .map(|(entity, root, instance)| {
            (entity, root.clone(), instance.map(|i| i.settings.clone()))
        })
        .collect();
    for (root, component, previous) in due {
        let Some(scene) = world
            .resource::<Assets<PhongScene>>()
            .get(&component.scene)
            .cloned()
        else {
            continue;
        };
        let old: Vec<Entity> = children
            .iter(world)
            .filter(|(_, parent)| parent.parent() == root)
            .map(|(e, _)| e)
            .collect();
        for e in old {
            world.despawn(e);
        }
        let settings = scene.settings();
        if component.apply_settings {
            settings.insert_changed(previous.as_ref(), world);
        }
        for e in scene.spawn(world, root) {
            world.entity_mut(e).insert(PhongSceneRootSpawned);
        }
        world.entity_mut(root).insert(PhongSceneInstance {
            scene: component.scene.id(),
            settings,
            stale: false,
        });
    }
}
