//! Loading `.phong.ron` files as [`PhongScene`] assets.

use bevy::asset::{AssetLoader, LoadContext, io::Reader};
use bevy::reflect::TypePath;

use super::format::PhongScene;

/// Loads `.phong.ron` files as [`PhongScene`] assets (parsed and validated:
/// a bad file fails to load with its path, line and column).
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
        let scene = PhongScene::from_ron(&text)
            .map_err(|e| SceneLoadError(format!("{}:{e}", load_context.path())))?;
        // Each glTF file the meshes name, checked before Bevy's glTF loader
        // reads it (`gltf_check`). One that cannot be read is left to that
        // loader, which reports it.
        let mut files: Vec<String> = scene
            .objects
            .iter()
            .filter_map(|o| match &o.mesh {
                super::SceneMesh::Gltf { path } => path.split('#').next().map(str::to_string),
                _ => None,
            })
            .collect();
        files.sort();
        files.dedup();
        for file in files {
            let Ok(bytes) = load_context.read_asset_bytes(file.clone()).await else {
                continue;
            };
            let scene_path = load_context.path().to_string();
            let parsed = super::gltf_check::parse_gltf(&file, &bytes)
                .map_err(|e| SceneLoadError(format!("{scene_path}: {e}")))?;
            let mut external = Vec::new();
            for (_, buffer) in &parsed.external_buffers {
                let bytes = load_context
                    .read_asset_bytes(buffer.clone())
                    .await
                    .unwrap_or_default();
                external.push(bytes);
            }
            super::gltf_check::check_gltf_bounds(&file, &parsed, &external)
                .map_err(|e| SceneLoadError(format!("{scene_path}: {e}")))?;
        }
        Ok(scene)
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
