//! Reports on [`PhongMaterial`] assets: invalid values, and textures that
//! failed to load or that the GPU cannot hold.

use bevy::{
    asset::{AssetLoadFailedEvent, RenderAssetUsages},
    platform::collections::HashMap,
    prelude::*,
    render::renderer::RenderDevice,
};

use super::PhongMaterial;
use crate::{reference::sanitize::Sanitizer, settings::PhongColorSpace};

/// Logs one warning per added or modified [`PhongMaterial`] whose values are
/// invalid (NaN, infinite or negative colours, bad shininess), again only
/// when what is wrong with it changes (a material re-specialized for a new
/// scene-wide shading is not reported twice). The values are sanitized where
/// the material is prepared for the GPU; see [`crate::reference::sanitize`].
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
                let indices = material.sanitized_color_indices(&mut s);
                if let Some(back) = &material.back {
                    back.to_reference(PhongColorSpace::Linear, material.specular_model, &mut s);
                    back.sanitized_color_indices(indices, &mut s);
                }
                material.sanitized_uv_transform(&mut s);
                material.sanitized_occlusion_strength(&mut s);
                if let Some(mr) = &material.metallic_roughness {
                    mr.to_reference(&mut s);
                }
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

/// The texture maps of a material, by name, for the fallbacks below.
fn maps_mut(m: &mut PhongMaterial) -> [(&'static str, &mut Option<Handle<Image>>); 5] {
    [
        ("diffuse texture", &mut m.diffuse_texture),
        ("normal map", &mut m.normal_map),
        ("emissive texture", &mut m.emissive_texture),
        ("specular texture", &mut m.specular_texture),
        ("occlusion texture", &mut m.occlusion_texture),
    ]
}

/// Whether any of the material's maps is the image `image`.
fn uses(m: &PhongMaterial, image: AssetId<Image>) -> bool {
    [
        &m.diffuse_texture,
        &m.normal_map,
        &m.emissive_texture,
        &m.specular_texture,
        &m.occlusion_texture,
    ]
    .iter()
    .any(|map| map.as_ref().map(Handle::id) == Some(image))
        || m.metallic_roughness
            .as_ref()
            .is_some_and(|mr| mr.texture.id() == image)
}

/// Sets every map of the materials using `image` to `None`, with one
/// warning per material and map saying `why`; returns how many maps.
fn drop_image_from_materials(
    materials: &mut Assets<PhongMaterial>,
    image: AssetId<Image>,
    why: &str,
) -> usize {
    let affected: Vec<AssetId<PhongMaterial>> = materials
        .iter()
        .filter(|(_, m)| uses(m, image))
        .map(|(id, _)| id)
        .collect();
    let mut dropped = 0;
    for id in affected {
        let Some(mut material) = materials.get_mut(id) else {
            continue;
        };
        for (name, map) in maps_mut(&mut material) {
            if map.as_ref().map(Handle::id) == Some(image) {
                warn!("bevy_phong: PhongMaterial {id}: {name} {why}; drawing without it");
                *map = None;
                dropped += 1;
            }
        }
        // The metallic-roughness texture goes with its parameters: the
        // material's own reflectivities are drawn.
        if material
            .metallic_roughness
            .as_ref()
            .is_some_and(|mr| mr.texture.id() == image)
        {
            warn!(
                "bevy_phong: PhongMaterial {id}: metallic-roughness texture {why}; \
                 drawing its own reflectivities"
            );
            material.metallic_roughness = None;
            dropped += 1;
        }
    }
    dropped
}

/// Resets to `None` (with a warning) every map (diffuse, normal, emissive,
/// specular, occlusion, and the metallic-roughness texture with its
/// parameters) of every material whose image failed to load, so the mesh is
/// drawn without that map instead of not at all (its bind group would wait
/// for the image forever).
///
/// Runs in `PostUpdate`, in [`PhongSystems::ValidateMaterials`](crate::PhongSystems::ValidateMaterials).
pub fn drop_failed_textures(
    mut failures: MessageReader<AssetLoadFailedEvent<Image>>,
    mut materials: ResMut<Assets<PhongMaterial>>,
) {
    for failure in failures.read() {
        drop_image_from_materials(
            &mut materials,
            failure.id,
            &format!("`{}` failed to load ({})", failure.path, failure.error),
        );
    }
}

/// Keeps every image larger than the GPU's largest texture side off the
/// GPU, where creating it would fail and stop rendering: the image stays in
/// `Assets<Image>` (its pixels for whoever else reads them), its
/// `asset_usage` loses `RENDER_WORLD`, one warning is logged, and the maps
/// of the materials using it are reset to `None` (drawn without them). Only
/// images added or modified this frame are looked at, and materials only
/// for such an image. (Without a GPU device, e.g. in a CPU-only app,
/// nothing is checked.)
///
/// Runs in `PostUpdate`, after Bevy sends the frame's asset events and
/// before the frame's images are extracted.
pub fn drop_oversized_textures(
    device: Option<Res<RenderDevice>>,
    mut events: MessageReader<AssetEvent<Image>>,
    mut images: ResMut<Assets<Image>>,
    mut materials: ResMut<Assets<PhongMaterial>>,
) {
    let Some(device) = device else {
        events.clear();
        return;
    };
    let limit = device.limits().max_texture_dimension_2d;
    for event in events.read() {
        let (AssetEvent::Added { id } | AssetEvent::Modified { id }) = *event else {
            continue;
        };
        let Some(image) = images.get(id) else {
            continue;
        };
        let size = image.size();
        if (size.x <= limit && size.y <= limit)
            || !image.asset_usage.contains(RenderAssetUsages::RENDER_WORLD)
        {
            continue;
        }
        warn!(
            "bevy_phong: image {id} is {} x {} pixels, more than the GPU's limit of {limit} \
             a side; it is kept off the GPU and the materials using it are drawn without it",
            size.x, size.y
        );
        if let Some(mut image) = images.get_mut(id) {
            image.asset_usage.remove(RenderAssetUsages::RENDER_WORLD);
            image.asset_usage.insert(RenderAssetUsages::MAIN_WORLD);
        }
        drop_image_from_materials(
            &mut materials,
            id,
            &format!("is larger than the GPU's limit of {limit} a side"),
        );
    }
}
