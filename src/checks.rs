//! Degenerate geometry drawn with a [`PhongMaterial`]: what the shader falls
//! back on, and one warning for each case.
//!
//! | input | what is drawn |
//! |---|---|
//! | a mesh without vertex normals | Phong and flat shading: the face normal (from the triangle's geometry); Gouraud: the normal is the view direction `V` at each vertex |
//! | a vertex normal that is NaN or infinite | the view direction `V` there (Gouraud: at that vertex; Phong: across the triangles that share it, whose interpolated normal is not finite) |
//! | a zero vertex normal (not reported: Bevy's cone gives its tip one on purpose) | Phong: nothing changes, the zero only weights the interpolation (the normal is renormalized); Gouraud: `V` at that vertex |
//! | a zero-area triangle | nothing (the rasterizer covers no pixel); flat shading of a face whose normal is zero uses `V` |
//! | a textured material on a mesh without UVs | the texture is not sampled: a texel of 1 (the material's own colours) |
//! | a zero, NaN or infinite scale in the entity's `GlobalTransform` | a zero scale draws nothing; a non-finite transform draws nothing (its vertices are not finite, the rasterizer drops them) |
//! | a light at a NaN or infinite position | the light is left out ([`crate::sanitize`]) |
//!
//! Each case is reported once: per mesh asset (until it changes) for the
//! mesh's own data, per entity (until its transform changes again) for the
//! transform.

use bevy::{
    ecs::entity::EntityHashSet,
    mesh::{Mesh, VertexAttributeValues},
    platform::collections::HashSet,
    prelude::*,
};

use crate::PhongMaterial;

/// What is wrong with a mesh's own data, as lines for a warning (empty when
/// nothing is): missing or bad normals, and missing UVs when `textured`.
pub fn mesh_problems(mesh: &Mesh, textured: bool) -> Vec<String> {
    let mut problems = Vec::new();
    match mesh.attribute(Mesh::ATTRIBUTE_NORMAL) {
        None => problems.push(
            "has no vertex normals: Phong and flat shading use the face normal, Gouraud the \
             view direction"
                .to_string(),
        ),
        Some(VertexAttributeValues::Float32x3(normals)) => {
            let bad = normals
                .iter()
                .filter(|n| !Vec3::from_array(**n).is_finite())
                .count();
            if bad > 0 {
                problems.push(format!(
                    "has {bad} NaN or infinite vertex normals: the view direction is used there"
                ));
            }
        }
        Some(_) => {}
    }
    if textured && mesh.attribute(Mesh::ATTRIBUTE_UV_0).is_none() {
        problems.push("has no UVs but its material a texture: drawn untextured".to_string());
    }
    problems
}

/// Whether a transform's scale is zero or not finite along some axis.
pub fn degenerate_scale(transform: &GlobalTransform) -> bool {
    let m = transform.affine().matrix3;
    let determinant = m.determinant();
    !determinant.is_finite() || determinant == 0.0 || !transform.translation().is_finite()
}

/// What [`warn_degenerate_geometry`] has reported already, and what it has
/// yet to look at.
#[derive(Default)]
pub struct ReportedGeometry {
    meshes: HashSet<(AssetId<Mesh>, bool)>,
    transforms: EntityHashSet,
    /// Entities whose mesh was not loaded yet when they were looked at.
    pending: EntityHashSet,
}

type DrawnQuery<'w, 's, F> = Query<
    'w,
    's,
    (
        Entity,
        &'static Mesh3d,
        &'static MeshMaterial3d<PhongMaterial>,
        Ref<'static, GlobalTransform>,
    ),
    F,
>;

/// An entity's mesh, material or transform changed.
type DrawnChanged = Or<(
    Changed<Mesh3d>,
    Changed<MeshMaterial3d<PhongMaterial>>,
    Changed<GlobalTransform>,
)>;

/// Logs one warning for each mesh drawn with a [`PhongMaterial`] whose data
/// is degenerate ([`mesh_problems`]) and for each such entity whose
/// transform is ([`degenerate_scale`]); see the table in the module docs for
/// what is drawn instead. It looks only at what changed (an entity's mesh,
/// material or transform, a mesh asset), so a still scene costs nothing.
///
/// Runs in `PostUpdate`, in [`PhongSystems::ValidateMaterials`](crate::PhongSystems::ValidateMaterials).
pub fn warn_degenerate_geometry(
    changed: DrawnQuery<DrawnChanged>,
    all: DrawnQuery<()>,
    meshes: Res<Assets<Mesh>>,
    materials: Res<Assets<PhongMaterial>>,
    mut mesh_events: MessageReader<AssetEvent<Mesh>>,
    mut reported: Local<ReportedGeometry>,
) {
    let mut modified = false;
    for event in mesh_events.read() {
        if let AssetEvent::Modified { id } | AssetEvent::Removed { id } = event {
            reported.meshes.retain(|(mesh, _)| mesh != id);
            modified = true;
        }
    }
    let reported = &mut *reported;
    // Taken out while `look` holds the rest.
    let pending = core::mem::take(&mut reported.pending);
    let mut still_pending = EntityHashSet::default();
    let mut look = |(entity, mesh, material, transform): (
        Entity,
        &Mesh3d,
        &MeshMaterial3d<PhongMaterial>,
        Ref<GlobalTransform>,
    )| {
        if degenerate_scale(&transform) {
            if transform.is_changed() && reported.transforms.insert(entity) {
                warn!(
                    "bevy_phong: {entity} is drawn with a zero or non-finite transform \
                     (scale {}): nothing of it is drawn",
                    transform.to_scale_rotation_translation().0
                );
            }
        } else {
            reported.transforms.remove(&entity);
        }
        let textured = materials
            .get(&material.0)
            .is_some_and(|m| m.diffuse_texture.is_some());
        let key = (mesh.id(), textured);
        if reported.meshes.contains(&key) {
            return;
        }
        let Some(data) = meshes.get(&mesh.0) else {
            still_pending.insert(entity);
            return;
        };
        reported.meshes.insert(key);
        let problems = mesh_problems(data, textured);
        if !problems.is_empty() {
            warn!(
                "bevy_phong: mesh {} (on {entity}) {}",
                mesh.id(),
                problems.join("; ")
            );
        }
    };
    if modified {
        all.iter().for_each(&mut look);
    } else {
        changed.iter().for_each(&mut look);
        for entity in pending {
            if let Ok(item) = all.get(entity) {
                look(item);
            }
        }
    }
    reported.pending = still_pending;
}
