//! Real glTF models in the room, converted to `PhongMaterial` as they load
//! (Khronos sample models: the duck on the table with its texture, the
//! clear-coat test panel with its normal maps on the back wall; and on the
//! floor the crate's own features scene: vertex colours, a morph target, a
//! transformed texture, an occlusion map on the second UV set and a
//! blended pane), and the light gizmos (key `L`).

use core::time::Duration;

use bevy::platform::collections::HashSet;

use bevy::{
    asset::{DependencyLoadState, LoadState},
    gizmos::config::GizmoConfigStore,
    gltf::GltfAssetLabel,
    prelude::*,
    world_serialization::WorldInstanceReady,
};
use bevy_phong::{
    SCENE_RAMP_STEPS, gizmos::PhongLightGizmos, prelude::*, reference::color_index::ColorIndices,
};

use crate::cli::Options;

/// The models' scenes, to know when they are ready.
#[derive(Resource, Default)]
pub struct Models(pub Vec<Handle<WorldAsset>>);

/// Each model: its file and where it goes.
const MODELS: [(&str, Transform); 3] = [
    (
        "models/khronos/Duck.gltf",
        Transform {
            translation: Vec3::new(0.45, 0.79, -1.55),
            rotation: Quat::from_xyzw(0.0, 0.38268343, 0.0, 0.9238795),
            scale: Vec3::splat(0.25),
        },
    ),
    (
        "models/khronos/ClearCoatTest/ClearCoatTest.gltf",
        Transform {
            translation: Vec3::new(-1.75, 2.25, -4.85),
            rotation: Quat::IDENTITY,
            scale: Vec3::splat(0.16),
        },
    ),
    (
        "models/features/Features.gltf",
        Transform {
            translation: Vec3::new(2.3, 0.01, -1.7),
            // Turned about 38° to face the camera.
            rotation: Quat::from_xyzw(0.0, 0.3255, 0.0, 0.9455),
            scale: Vec3::splat(0.25),
        },
    ),
];

pub fn spawn_models(mut commands: Commands, assets: Res<AssetServer>, mut models: ResMut<Models>) {
    for (path, transform) in MODELS {
        let scene = assets.load(GltfAssetLabel::Scene(0).from_asset(path));
        models.0.push(scene.clone());
        commands
            .spawn((WorldAssetRoot(scene), transform))
            .observe(switch_off_cameras);
    }
}

/// The models' own cameras (the duck has one) stay off: the room's camera
/// draws the window.
fn switch_off_cameras(
    ready: On<WorldInstanceReady>,
    children: Query<&Children>,
    mut cameras: Query<&mut Camera>,
) {
    for entity in children.iter_descendants(ready.entity) {
        if let Ok(mut camera) = cameras.get_mut(entity) {
            camera.is_active = false;
        }
    }
}

/// How long the automated runs wait for the models before counting frames
/// anyway (with a warning): a stuck or very slow load must not hang CI.
const MODEL_LOAD_WAIT: Duration = Duration::from_secs(120);

/// Whether every model has settled: loaded with its dependencies, or failed
/// (itself or a dependency; the asset server logs why). The automated runs
/// count their frames from then on, so that a screenshot shows them.
///
/// A scene's *direct* dependencies (its meshes, materials) are what is
/// checked, not the recursive state: with Bevy 0.19.1 the clear-coat
/// panel's `Scene0` sometimes stays `RecursiveDependencyLoadState::Loading`
/// for good although its own state, its dependencies' and every texture of
/// the file (checked one by one) are `Loaded`: about one run in two here.
pub fn models_loaded(
    models: Res<Models>,
    assets: Res<AssetServer>,
    time: Res<Time<Real>>,
    mut gave_up: Local<bool>,
) -> bool {
    let settled = models.0.iter().all(|model| {
        assets.recursive_dependency_load_state(model).is_failed()
            || matches!(
                (
                    assets.load_state(model),
                    assets.dependency_load_state(model)
                ),
                (LoadState::Loaded, DependencyLoadState::Loaded)
            )
    });
    if settled || *gave_up {
        return true;
    }
    if time.elapsed() > MODEL_LOAD_WAIT {
        warn!(
            "the glTF models have not loaded after {} s; counting frames without them",
            MODEL_LOAD_WAIT.as_secs()
        );
        *gave_up = true;
    }
    *gave_up
}

/// The gizmos start off (on with `--gizmos`).
pub fn configure_gizmos(options: Res<Options>, mut store: ResMut<GizmoConfigStore>) {
    store.config_mut::<PhongLightGizmos>().0.enabled = options.gizmos;
}

/// `L` shows or hides the light gizmos.
pub fn toggle_gizmos(keys: Res<ButtonInput<KeyCode>>, mut store: ResMut<GizmoConfigStore>) {
    if keys.just_pressed(KeyCode::KeyL) {
        let config = store.config_mut::<PhongLightGizmos>().0;
        config.enabled = !config.enabled;
    }
}

/// Colour-index mode (key `I`): the materials the glTF models bring name no
/// colour indices, so each gets a ramp of its own colours in the palette as
/// the scene file's materials do, and again when something else replaces the
/// palette (the scene file spawning or reloading).
pub fn give_ramps_to_model_materials(
    mut materials: ResMut<Assets<PhongMaterial>>,
    mut palette: ResMut<ColorIndexPalette>,
    lighting: Res<PhongGlobalLighting>,
    mut given: Local<HashSet<AssetId<PhongMaterial>>>,
    mut left_as: Local<Vec<Color>>,
    mut due: Local<Vec<AssetId<PhongMaterial>>>,
) {
    // The palette is not what this system left: the ramps it gave are gone.
    let replaced = palette.is_changed() && palette.colors != *left_as;
    due.clear();
    due.extend(
        materials
            .iter()
            .filter(|(id, m)| {
                m.color_indices == ColorIndices::default() || (replaced && given.contains(id))
            })
            .map(|(id, _)| id),
    );
    for &id in due.iter() {
        let Some(values) = materials.get(id).cloned() else {
            continue;
        };
        // A full palette is left as it is (not marked changed, so not
        // uploaded again every frame); the material keeps its indices.
        let Some(indices) = palette.bypass_change_detection().push_material_ramp(
            &values,
            lighting.ambient,
            SCENE_RAMP_STEPS,
            lighting.color_space,
        ) else {
            continue;
        };
        palette.set_changed();
        given.insert(id);
        if let Some(mut material) = materials.get_mut(id) {
            material.color_indices = indices;
        }
    }
    if palette.is_changed() {
        left_as.clone_from(&palette.colors);
    }
}
