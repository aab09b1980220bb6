//! OpenGL's last provoking vertex for flat shading
//! ([`ProvokingVertex::Last`], [`PhongShading::provoking_vertex`]), by
//! drawing rotated copies of the meshes.
//!
//! A workaround: the GPU takes a flat value from a triangle's first vertex,
//! and Bevy 0.19 offers no other. WGSL's `@interpolate(flat)` samples
//! `first` (or `either`; the WGSL spec has no `last`), and wgpu's
//! `PrimitiveState` (which Bevy's mesh pipeline fills) has no provoking
//! vertex field: Vulkan's `VK_EXT_provoking_vertex` is not exposed. So under
//! `Last` each mesh drawn flat with a [`PhongMaterial`] is drawn with a copy
//! whose triangles' vertices are rotated, `(a, b, c)` to `(c, a, b)`: the
//! same triangles, the same winding, each one's last vertex now its first.
//! The copy has no indices: each triangle has its three vertices (every
//! attribute, and the morph targets, copied in that order), as flat shading
//! per vertex expects (it lights every third vertex). The entity's
//! [`Mesh3d`] holds the copy while it is drawn flat under `Last`, and
//! [`PhongProvokedMesh`] the mesh it had, which comes back when the setting
//! or the material's mode changes. A mesh whose data is not kept in the
//! main world (`RenderAssetUsages::RENDER_WORLD` alone) or is not a
//! triangle list stays as it is, with one warning.

use bevy::{
    asset::AssetEvent,
    mesh::{Indices, PrimitiveTopology},
    pbr::MeshMaterial3d,
    platform::collections::{HashMap, HashSet},
    prelude::*,
};

use crate::{
    material::PhongMaterial,
    reference::{ProvokingVertex, ShadingMode},
    shading::PhongShading,
};

/// On an entity drawn with a rotated copy of its mesh
/// ([`ProvokingVertex::Last`]): the mesh it had, which
/// [`Mesh3d`] gets back when the entity is no longer drawn flat under
/// `Last`. The CPU renderer reads the original (and applies `Last` itself).
#[derive(Component, Debug, Clone, Reflect)]
#[reflect(Component, Debug, Clone)]
pub struct PhongProvokedMesh {
    /// The entity's own mesh.
    pub original: Handle<Mesh>,
    /// The rotated copy its [`Mesh3d`] holds.
    pub rotated: Handle<Mesh>,
}

/// The rotated copies, by the mesh they copy; emptied when no entity is
/// drawn under `Last` any more.
#[derive(Resource, Default)]
pub(crate) struct RotatedMeshes {
    copies: HashMap<AssetId<Mesh>, Handle<Mesh>>,
    /// Meshes that cannot be rotated, warned about once.
    refused: HashSet<AssetId<Mesh>>,
}

/// `mesh` with its triangles' vertices in the order that puts `provoking`
/// first ([`ProvokingVertex::provoking_first`]), or why it cannot be: not a
/// triangle list, or its vertex data gone from the main world.
pub fn with_provoking_vertex_first(
    mesh: &Mesh,
    provoking: ProvokingVertex,
) -> Result<Mesh, &'static str> {
    if mesh.primitive_topology() != PrimitiveTopology::TriangleList {
        return Err("is not a triangle list");
    }
    let count = mesh
        .attribute(Mesh::ATTRIBUTE_POSITION)
        .map(|p| p.len())
        .ok_or("has no positions in the main world (RenderAssetUsages::RENDER_WORLD alone)")?;
    let indices: Vec<u32> = match mesh.indices() {
        Some(indices) => indices.iter().map(|i| i as u32).collect(),
        None => (0..count as u32).collect(),
    };
    if indices.iter().any(|&i| i as usize >= count) {
        return Err("has an index past its vertices");
    }
    // The vertices each triangle takes, in the new order.
    let order: Vec<u32> = indices
        .chunks_exact(3)
        .flat_map(|t| provoking.provoking_first([t[0], t[1], t[2]]))
        .collect();
    let mut copy = mesh.clone();
    copy.insert_indices(Indices::U32(order.clone()));
    copy.try_duplicate_vertices()
        .map_err(|_| "has no vertex data in the main world")?;
    // The morph targets, target after target, each with a displacement per
    // vertex (as Bevy's morph shader reads them): in the same order.
    if let Some(targets) = mesh.get_morph_targets()
        && count > 0
    {
        let permuted = targets
            .chunks_exact(count)
            .flat_map(|target| order.iter().map(|&i| target[i as usize]))
            .collect();
        copy.set_morph_targets(permuted);
    }
    Ok(copy)
}

/// Gives every entity drawn flat with a [`PhongMaterial`] under
/// [`ProvokingVertex::Last`] a rotated copy of its mesh, and the others
/// their own back (see the module docs). Runs in `PostUpdate`, before the
/// asset events go out (a copy made this frame is drawn this frame) and the
/// bounds are computed; does nothing while the setting is `First` and no
/// copy is drawn.
#[allow(clippy::type_complexity)]
pub(crate) fn apply_provoking_vertex(
    mut commands: Commands,
    shading: Res<PhongShading>,
    materials: Res<Assets<PhongMaterial>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut rotated: ResMut<RotatedMeshes>,
    mut mesh_events: MessageReader<AssetEvent<Mesh>>,
    drawn: Query<(
        Entity,
        &Mesh3d,
        &MeshMaterial3d<PhongMaterial>,
        Option<&PhongProvokedMesh>,
    )>,
) {
    // A copied mesh that changed: copy it again.
    for event in mesh_events.read() {
        if let AssetEvent::Modified { id } = event
            && let Some(copy) = rotated.copies.get(id).cloned()
            && let Some(mesh) = meshes.get(*id)
            && let Ok(again) = with_provoking_vertex_first(mesh, ProvokingVertex::Last)
        {
            meshes.insert(copy.id(), again).ok();
        }
    }
    let last = shading.provoking_vertex == ProvokingVertex::Last;
    if !last && rotated.copies.is_empty() {
        return;
    }
    let mut any_drawn = false;
    for (entity, mesh, material, provoked) in &drawn {
        let flat = materials
            .get(&material.0)
            .is_some_and(|m| shading.effective_mode(m.shading) == ShadingMode::Flat);
        let wants = last && flat;
        // The entity's own mesh: the one it had, unless the app gave it
        // another since.
        let own = match provoked {
            Some(p) if p.rotated.id() == mesh.id() => {
                if wants {
                    any_drawn = true;
                    continue;
                }
                commands
                    .entity(entity)
                    .insert(Mesh3d(p.original.clone()))
                    .remove::<PhongProvokedMesh>();
                continue;
            }
            Some(_) => {
                commands.entity(entity).remove::<PhongProvokedMesh>();
                mesh.0.clone()
            }
            None => mesh.0.clone(),
        };
        if !wants {
            continue;
        }
        let copy = match rotated.copies.get(&own.id()) {
            Some(copy) => copy.clone(),
            None => {
                if rotated.refused.contains(&own.id()) {
                    continue;
                }
                // Not loaded yet: on a later frame.
                let Some(data) = meshes.get(&own) else {
                    continue;
                };
                match with_provoking_vertex_first(data, ProvokingVertex::Last) {
                    Ok(copy) => {
                        let copy = meshes.add(copy);
                        rotated.copies.insert(own.id(), copy.clone());
                        copy
                    }
                    Err(why) => {
                        warn!(
                            "bevy_phong: the mesh of {entity} {why}: flat shading takes its \
                             first vertex, not the last (PhongShading::provoking_vertex)"
                        );
                        rotated.refused.insert(own.id());
                        continue;
                    }
                }
            }
        };
        any_drawn = true;
        commands.entity(entity).insert((
            Mesh3d(copy.clone()),
            PhongProvokedMesh {
                original: own,
                rotated: copy,
            },
        ));
    }
    // No copy drawn any more: drop them (an entity given one this frame
    // keeps its handle).
    if !any_drawn {
        rotated.copies.clear();
    }
}
