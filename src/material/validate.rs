//! Reports on [`PhongMaterial`] assets: invalid values and failed textures.

use bevy::{asset::AssetLoadFailedEvent, platform::collections::HashMap, prelude::*};

use super::PhongMaterial;
use crate::{sanitize::Sanitizer, settings::PhongColorSpace};

/// Logs one warning per added or modified [`PhongMaterial`] whose values are
/// invalid (NaN, infinite or negative colours, bad shininess), again only
/// when what is wrong with it changes (a material re-specialized for a new
/// scene-wide shading is not reported twice). The values are sanitized where
/// the material is prepared for the GPU; see [`crate::sanitize`].
///
/// Runs in `PostUpdate`, in [`PhongSystems::ValidateMaterials`](crate::PhongSystems::ValidateMaterials).
pub fn warn_invalid_phong_materials(
    mut events: MessageReader<AssetEvent<PhongMaterial>>,
    materials: Res<Assets<PhongMaterial>>,
    mut reported: Local<HashMap<AssetId<PhongMaterial>, Vec<String>>>,
) {
    for event in events.read() {
        match event {
            AssetEvent::Added { id } | AssetEvent::Modified { id } => {
                let Some(material) = materials.get(*id) else {
                    continue;
                };
                let mut s = Sanitizer::new();
                material.to_reference(PhongColorSpace::Linear, &mut s);
                if reported.get(id).map(Vec::as_slice) != Some(s.problems()) {
                    s.warn(&format!("PhongMaterial {id}"));
                    reported.insert(*id, s.problems().to_vec());
                }
            }
            AssetEvent::Removed { id } | AssetEvent::Unused { id } => {
                reported.remove(id);
            }
            AssetEvent::LoadedWithDependencies { .. } => {}
        }
    }
}

/// Resets `diffuse_texture` to `None` (with a warning) on every material whose
/// texture failed to load, so the mesh is drawn untextured instead of not at all.
///
/// Runs in `PostUpdate`, in [`PhongSystems::ValidateMaterials`](crate::PhongSystems::ValidateMaterials).
pub fn drop_failed_textures(
    mut failures: MessageReader<AssetLoadFailedEvent<Image>>,
    mut materials: ResMut<Assets<PhongMaterial>>,
) {
    for failure in failures.read() {
        let affected: Vec<_> = materials
            .iter()
            .filter(|(_, m)| m.diffuse_texture.as_ref().map(Handle::id) == Some(failure.id))
            .map(|(id, _)| id)
            .collect();
        for id in affected {
            warn!(
                "bevy_phong: PhongMaterial {id}: diffuse texture `{}` failed to load ({}); drawing without it",
                failure.path, failure.error
            );
            if let Some(mut material) = materials.get_mut(id) {
                material.diffuse_texture = None;
            }
        }
    }
}
