//! Degenerate geometry drawn with a [`PhongMaterial`]: one warning for each
//! case ([`warn_degenerate_geometry`]'s docs list what is drawn instead).

use bevy::{
    ecs::entity::EntityHashSet,
    mesh::{Mesh, VertexAttributeValues},
    platform::collections::HashSet,
    prelude::*,
};

use crate::{material::PhongMaterial, normals::faces_off_their_first_normal};

/// What is wrong with a mesh's own data, as lines for a warning (empty when
/// nothing is): missing or bad normals, missing UVs when `textured`, and
/// faces whose first vertex normal is not theirs when `flat_vertex_normals`
/// (see [`faces_off_their_first_normal`]).
pub fn mesh_problems(mesh: &Mesh, textured: bool, flat_vertex_normals: bool) -> Vec<String> {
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
    if let Some(VertexAttributeValues::Float32x4(colors)) = mesh.attribute(Mesh::ATTRIBUTE_COLOR) {
        let bad = colors
            .iter()
            .filter(|c| !Vec4::from_array(**c).is_finite())
            .count();
        if bad > 0 {
            problems.push(format!(
                "has {bad} vertex colours with a NaN or infinite component: 1 is used for it"
            ));
        }
    }
    if textured && mesh.attribute(Mesh::ATTRIBUTE_UV_0).is_none() {
        problems.push("has no UVs but its material a texture: drawn untextured".to_string());
    }
    if flat_vertex_normals && let Some(off) = faces_off_their_first_normal(mesh).filter(|&n| n > 0)
    {
        problems.push(format!(
            "has {off} triangles whose first vertex normal is not their face normal, but its \
             material sets `flat_vertex_normals`: those faces are lit with that vertex's normal \
             (give it `normals::with_face_normals`, or leave `flat_vertex_normals` off)"
        ));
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
    /// (mesh, textured, flat vertex normals) looked at.
    meshes: HashSet<(AssetId<Mesh>, bool, bool)>,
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

/// Degenerate geometry drawn with a [`PhongMaterial`]: what the shader falls
/// back on, and one warning for each case.
///
/// | input | what is drawn |
/// |---|---|
/// | a mesh without vertex normals | Phong and flat shading: the face normal (from the triangle's geometry); Gouraud: the normal is the view direction `V` at each vertex |
/// | a vertex normal that is NaN or infinite | the view direction `V` there (Gouraud: at that vertex; Phong: across the triangles that share it, whose interpolated normal is not finite) |
/// | a zero vertex normal (not reported: Bevy's cone gives its tip one on purpose) | Phong: nothing changes, the zero only weights the interpolation (the normal is renormalized); Gouraud: `V` at that vertex |
/// | a zero-area triangle | nothing (the rasterizer covers no pixel); flat shading of a face whose normal is zero uses `V` |
/// | a vertex colour with a NaN or infinite component | that component is 1 (a negative one, not reported, is 0): [`usable_vertex_color`](crate::reference::usable_vertex_color) |
/// | a textured material on a mesh without UVs | the texture is not sampled: a texel of 1 (the material's own colours) |
/// | a material with `flat_vertex_normals` on a mesh whose triangles' first vertex has another normal than the face's (a smooth mesh) | flat shading per vertex lights each such face with that vertex's normal, not the face's: use [`normals::with_face_normals`](crate::normals::with_face_normals) |
/// | a zero, NaN or infinite scale in the entity's `GlobalTransform` | a zero scale draws nothing; a non-finite transform draws nothing (its vertices are not finite, the rasterizer drops them) |
/// | a light at a NaN or infinite position | the light is left out ([`crate::reference::sanitize`]) |
///
/// Each case is reported once: per mesh asset (until it changes) for the
/// mesh's own data, per entity (until its transform changes again) for the
/// transform.
///
/// This system logs one warning for each mesh drawn with a [`PhongMaterial`]
/// whose data is degenerate and for each such entity whose transform is (the
/// table above says what is drawn instead). It looks only at what changed (an entity's mesh,
/// material or transform; on a mesh asset's change, the entities drawing
/// that mesh), so a still scene costs nothing, and it forgets the entities
/// that are no longer drawn with a [`PhongMaterial`].
///
/// Runs in `PostUpdate`, in [`PhongSystems::ValidateMaterials`](crate::PhongSystems::ValidateMaterials).
pub fn warn_degenerate_geometry(
    changed: DrawnQuery<DrawnChanged>,
    all: DrawnQuery<()>,
    meshes: Res<Assets<Mesh>>,
    materials: Res<Assets<PhongMaterial>>,
    mut mesh_events: MessageReader<AssetEvent<Mesh>>,
    mut undrawn: RemovedComponents<MeshMaterial3d<PhongMaterial>>,
    mut reported: Local<ReportedGeometry>,
) {
    let mut modified = HashSet::<AssetId<Mesh>>::default();
    for event in mesh_events.read() {
        if let AssetEvent::Modified { id } | AssetEvent::Removed { id } = event {
            reported.meshes.retain(|(mesh, _, _)| mesh != id);
            modified.insert(*id);
        }
    }
    let reported = &mut *reported;
    for entity in undrawn.read() {
        reported.transforms.remove(&entity);
        reported.pending.remove(&entity);
    }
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
        let material = materials.get(&material.0);
        let textured = material.is_some_and(|m| m.diffuse_texture.is_some());
        let flat_vertex_normals = material.is_some_and(|m| m.flat_vertex_normals);
        let key = (mesh.id(), textured, flat_vertex_normals);
        if reported.meshes.contains(&key) {
            return;
        }
        let Some(data) = meshes.get(&mesh.0) else {
            still_pending.insert(entity);
            return;
        };
        reported.meshes.insert(key);
        let problems = mesh_problems(data, textured, flat_vertex_normals);
        if !problems.is_empty() {
            warn!(
                "bevy_phong: mesh {} (on {entity}) {}",
                mesh.id(),
                problems.join("; ")
            );
        }
    };
    changed.iter().for_each(&mut look);
    if !modified.is_empty() {
        all.iter()
            .filter(|(_, mesh, _, _)| modified.contains(&mesh.id()))
            .for_each(&mut look);
    }
    for entity in pending {
        if let Ok(item) = all.get(entity) {
            look(item);
        }
    }
    reported.pending = still_pending;
}
