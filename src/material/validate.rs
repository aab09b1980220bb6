//! Reports on [`PhongMaterial`] assets: invalid values, and textures that
//! failed to load or that the GPU cannot hold.

use bevy::{
    asset::AssetLoadFailedEvent, platform::collections::HashMap, prelude::*,
    render::renderer::RenderDevice,
};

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
                material.sanitized_color_indices(&mut s);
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

/// Drops (with one warning) every diffuse texture larger than the GPU's
/// largest texture side: it is reset to `None` on the materials that use it
/// and removed from `Assets<Image>` before it is sent to the GPU, where
/// creating it would fail and stop rendering. The material is drawn
/// untextured. (Without a GPU device, e.g. in a CPU-only app, nothing is
/// checked.)
///
/// Runs in `PostUpdate`, in [`PhongSystems::ValidateMaterials`](crate::PhongSystems::ValidateMaterials),
/// before the frame's images are extracted.
pub fn drop_oversized_textures(
    device: Option<Res<RenderDevice>>,
    mut images: ResMut<Assets<Image>>,
    mut materials: ResMut<Assets<PhongMaterial>>,
) {
    let Some(device) = device else {
        return;
    };
    let limit = device.limits().max_texture_dimension_2d;
    let oversized: Vec<(AssetId<PhongMaterial>, AssetId<Image>, UVec2)> = materials
        .iter()
        .filter_map(|(id, material)| {
            let texture = material.diffuse_texture.as_ref()?;
            let size = images.get(texture)?.size();
            (size.x > limit || size.y > limit).then_some((id, texture.id(), size))
        })
        .collect();
    for (material, image, size) in oversized {
        if images.remove(image).is_some() {
            warn!(
                "bevy_phong: diffuse texture {image} is {} x {} pixels, more than the GPU's \
                 limit of {limit} a side; it is dropped and the materials using it are drawn \
                 without it",
                size.x, size.y
            );
        }
        if let Some(mut material) = materials.get_mut(material) {
            material.diffuse_texture = None;
        }
    }
}
