//! Scene files: a camera, meshes with [`PhongMaterial`](crate::PhongMaterial)s,
//! lights of the three kinds and the scene-wide settings, in RON.
//!
//! Load one as an asset (extension `.phong.ron`, hot-reloaded where Bevy's
//! file watcher is on) and spawn it with a [`PhongSceneRoot`], or parse it
//! with [`PhongScene::from_ron`] (errors give line and column) and spawn it
//! into a world with [`PhongScene::spawn`]. Every field has a default — for
//! materials, lights and global settings the default of the component or
//! resource it becomes — so a file names only what it changes; unknown
//! fields are errors. Colours are sRGB triples as written (`(0.5, 0.5, 0.5)`
//! is `Color::srgb(0.5, 0.5, 0.5)`), angles are in degrees. Every field, with
//! its default: `assets/scenes/every_field.phong.ron`. A file may say which
//! version of the format it is written in (`version: 1`,
//! [`PhongScene::FORMAT_VERSION`]); every older file keeps loading (the
//! committed scenes of past versions are in `tests/scenes/old/`), a newer
//! one is refused naming both versions, and a UTF-8 byte-order mark is
//! skipped.
//!
//! - [`format`](mod@format): the serde types, and parsing;
//! - `validate`: what a well-formed file can still get wrong;
//! - [`limits`]: what one file may ask for;
//! - [`gltf_check`]: a glTF mesh's file checked before Bevy's loader reads it;
//! - [`loader`]: the asset loader;
//! - `spawn`: spawning into a world, [`PhongSceneRoot`] and its systems;
//! - `capture`: the spawned scene as the world now has it, written back to
//!   RON ([`PhongScene::captured`], [`PhongScene::to_ron`]);
//! - [`save`](mod@save): a file saved so that no failure loses the one
//!   already there ([`PhongScene::save`]).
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

mod capture;
mod entry;
pub mod format;
pub mod gltf_check;
pub mod limits;
pub mod loader;
pub mod save;
pub(crate) mod spawn;
mod validate;

pub use capture::PhongSceneItem;
pub use format::{
    DEFAULT_SCENE_LIGHT_DIRECTION, PhongScene, Rgb, SceneAlphaMode, SceneCamera, SceneCascades,
    SceneDirectionalLight, SceneError, SceneLight, SceneMaterial, SceneMesh, SceneObject,
    ScenePointLight, SceneSpotLight, SceneTransform, SceneVersion,
};
pub use loader::{PhongSceneLoader, SceneLoadError};
pub use save::SceneSaveError;
pub use spawn::{PhongSceneInstance, PhongSceneRoot, PhongSceneRootSpawned, SceneSettings};
pub(crate) use spawn::{
    mark_reloaded_phong_scenes, report_failed_phong_scenes, spawn_phong_scenes,
};
pub use validate::{asset_path_problem, mesh_vertex_count};
