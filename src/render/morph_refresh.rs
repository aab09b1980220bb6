//! A workaround for Bevy 0.19.1's morph targets: a mesh instance whose
//! morph weights reach the render world after its first extraction is drawn
//! unmorphed for good.
//!
//! Bevy writes a mesh instance's `MeshInputUniform`, which holds the index
//! of its morph descriptor, only when the instance changes
//! (`bevy_pbr::render::mesh::extract_meshes_for_gpu_building` re-extracts on
//! `Changed<Mesh3d>`, `Changed<ViewVisibility>` and the like), and
//! `prepare_morph_descriptors` (`bevy_pbr::render::morph`) makes the
//! descriptor only for an instance that is already extracted and visible
//! (`extract_morphs` skips invisible ones, and the descriptor of an
//! instance that turns invisible is freed). So an entity spawned before it
//! is visible (every glTF scene's), given a morphed mesh later, or culled
//! and seen again keeps `morph_descriptor_index: u32::MAX`:
//! `StandardMaterial` and [`PhongMaterial`](crate::PhongMaterial) alike draw
//! the rest pose.
//!
//! [`refresh_morphed_meshes`] marks the `Mesh3d` of each entity with
//! `MeshMorphWeights` changed on the two frames after it becomes visible
//! (each time it does) and after its mesh changes, which makes Bevy
//! re-extract the instance once its descriptor exists. It touches nothing
//! else, and nothing at all while no morphed entity has just appeared.

use bevy::{ecs::entity::EntityHashMap, mesh::morph::MeshMorphWeights, prelude::*};

/// How many frames after an entity becomes visible its mesh is
/// marked changed: the first re-extraction may still come before the
/// render world made the descriptor.
const REFRESH_FRAMES: u8 = 2;

/// Per morphed entity: the mesh it was refreshed for, and how many frames
/// of refreshing it has had.
#[derive(Default)]
pub struct MorphRefreshes(EntityHashMap<(AssetId<Mesh>, u8)>);

/// Marks the `Mesh3d` of each entity with `MeshMorphWeights` changed on the
/// two frames after it becomes visible (each time it does) and after its
/// mesh changes, so that Bevy 0.19.1 re-extracts it once its morph descriptor
/// exists and draws it morphed: Bevy writes a mesh instance's morph
/// descriptor index only when the instance changes, and makes the
/// descriptor only for an instance already extracted and visible, so an
/// entity spawned before it is visible (every glTF scene's) would keep its
/// rest pose, with `StandardMaterial` too.
pub fn refresh_morphed_meshes(
    mut meshes: Query<(Entity, &mut Mesh3d, &ViewVisibility), With<MeshMorphWeights>>,
    mut removed: RemovedComponents<MeshMorphWeights>,
    mut state: Local<MorphRefreshes>,
) {
    for entity in removed.read() {
        state.0.remove(&entity);
    }
    for (entity, mut mesh, visibility) in &mut meshes {
        // Hidden (culled), Bevy frees the descriptor: shown again, the
        // entity needs refreshing again.
        if !visibility.get() {
            state.0.remove(&entity);
            continue;
        }
        let id = mesh.id();
        let (seen_for, frames) = state.0.entry(entity).or_insert((id, 0));
        if *seen_for != id {
            *seen_for = id;
            *frames = 0;
        }
        if *frames < REFRESH_FRAMES {
            *frames += 1;
            mesh.set_changed();
        }
    }
}
