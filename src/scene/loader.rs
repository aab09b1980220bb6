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
