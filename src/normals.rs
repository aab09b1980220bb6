//! Vertex normals for Gouraud and Phong shading.
//!
//! The course's vertex normal is the normalized, unweighted average of the unit
//! normals of the faces that share the vertex: `N_v = sum N_i / |sum N_i|`.
//! Vertices are welded by position (within a tolerance) first, so that a mesh
//! whose faces do not share vertex entries (a flat-shaded export, a UV seam)
//! still gets smooth normals. Area- and angle-weighted averages are offered for
//! comparison.
//!
//! Degenerate (zero-area) triangles are ignored; a vertex that only they touch
//! gets a zero normal (the shader then falls back to the view vector), never NaN.

use std::collections::HashMap;

use bevy::{
    math::Vec3,
    mesh::{Indices, Mesh, PrimitiveTopology, VertexAttributeValues},
};

/// How the unit normals of the faces around a vertex are averaged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum NormalWeighting {
    /// The course's `N_v = sum N_i / |sum N_i|`: every face counts the same.
    /// Triangles of one planar polygon (equal unit normals) count as one face,
    /// so a quad counts once whichever way it is split into triangles.
    #[default]
    Unweighted,
    /// Each face counts in proportion to its area.
    Area,
    /// Each face counts in proportion to its angle at the vertex.
    Angle,
}

/// Default welding tolerance, in mesh units.
pub const DEFAULT_WELD_TOLERANCE: f32 = 1.0e-5;

/// Two unit face normals whose dot product is within this of 1 belong to one
/// planar polygon.
const SAME_FACE_COSINE_GAP: f32 = 1.0e-6;

/// Triangles whose doubled area is below this are degenerate and ignored.
const MIN_DOUBLE_AREA: f32 = 1.0e-12;

/// Why a mesh's normals could not be computed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NormalsError {
    /// The mesh has no `Mesh::ATTRIBUTE_POSITION`.
    NoPositions,
    /// The positions are not `Float32x3`.
    PositionsNotFloat32x3,
    /// Normals need triangles; the mesh has another topology.
    NotTriangleList(PrimitiveTopology),
    /// The number of indices (or of vertices, without indices) is not a
    /// multiple of 3.
    IncompleteTriangle(usize),
    /// An index points past the last vertex.
    IndexOutOfRange {
        /// The offending index.
        index: u32,
        /// How many vertices the mesh has.
        vertex_count: usize,
    },
}

impl core::fmt::Display for NormalsError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::NoPositions => write!(f, "the mesh has no positions"),
            Self::PositionsNotFloat32x3 => write!(f, "the mesh positions are not Float32x3"),
            Self::NotTriangleList(t) => {
                write!(
                    f,
                    "vertex normals need a triangle list, the mesh is a {t:?}"
                )
            }
            Self::IncompleteTriangle(n) => {
                write!(f, "{n} indices (or vertices) do not make whole triangles")
            }
            Self::IndexOutOfRange {
                index,
                vertex_count,
            } => write!(
                f,
                "index {index} is out of range for {vertex_count} vertices"
            ),
        }
    }
}

impl std::error::Error for NormalsError {}

/// Vertex normals for `positions` and triangles `indices` (three per
/// triangle, counter-clockwise front faces; `None` for a non-indexed list),
/// welding vertices closer than `weld_tolerance`.
pub fn vertex_normals(
    positions: &[Vec3],
    indices: Option<&[u32]>,
    weighting: NormalWeighting,
    weld_tolerance: f32,
) -> Result<Vec<Vec3>, NormalsError> {
    let triangles: Vec<[usize; 3]> = match indices {
        Some(indices) => {
            if !indices.len().is_multiple_of(3) {
                return Err(NormalsError::IncompleteTriangle(indices.len()));
            }
            if let Some(&index) = indices.iter().find(|&&i| i as usize >= positions.len()) {
                return Err(NormalsError::IndexOutOfRange {
                    index,
                    vertex_count: positions.len(),
                });
            }
            indices
                .chunks_exact(3)
                .map(|t| [t[0] as usize, t[1] as usize, t[2] as usize])
                .collect()
        }
        None => {
            if !positions.len().is_multiple_of(3) {
                return Err(NormalsError::IncompleteTriangle(positions.len()));
            }
            (0..positions.len() / 3)
                .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
                .collect()
        }
    };

    let welded = weld(positions, weld_tolerance);
    let group_count = welded.iter().copied().max().map_or(0, |m| m + 1);
    let mut sums = vec![Vec3::ZERO; group_count];
    // Unweighted: the distinct face normals seen so far around each vertex.
    let mut distinct: Vec<Vec<Vec3>> = vec![Vec::new(); group_count];
    for [a, b, c] in triangles {
        let (pa, pb, pc) = (positions[a], positions[b], positions[c]);
        let cross = (pb - pa).cross(pc - pa);
        let double_area = cross.length();
        if double_area < MIN_DOUBLE_AREA || !double_area.is_finite() {
            continue;
        }
        let unit = cross / double_area;
        for (vertex, p, q, r) in [(a, pa, pb, pc), (b, pb, pc, pa), (c, pc, pa, pb)] {
            let group = welded[vertex];
            let weight = match weighting {
                NormalWeighting::Unweighted => {
                    let seen = &mut distinct[group];
                    if seen
                        .iter()
                        .any(|n| n.dot(unit) > 1.0 - SAME_FACE_COSINE_GAP)
                    {
                        continue;
                    }
                    seen.push(unit);
                    1.0
                }
                NormalWeighting::Area => 0.5 * double_area,
                NormalWeighting::Angle => (q - p).angle_between(r - p),
            };
            sums[group] += unit * weight;
        }
    }
    Ok(welded
        .iter()
        .map(|&group| sums[group].normalize_or_zero())
        .collect())
}

/// Groups of positions closer than `tolerance` (per axis): the group of each
/// vertex, numbered from 0.
fn weld(positions: &[Vec3], tolerance: f32) -> Vec<usize> {
    let cell_size = tolerance.max(f32::MIN_POSITIVE);
    let cell = |p: Vec3| (p / cell_size).floor().as_ivec3();
    // One representative position per group, found through the 27 cells
    // around a vertex's own cell.
    let mut grid: HashMap<bevy::math::IVec3, Vec<(Vec3, usize)>> = HashMap::new();
    let mut groups = Vec::with_capacity(positions.len());
    let mut group_count = 0;
    for &p in positions {
        let home = cell(p);
        let mut found = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let key = home + bevy::math::IVec3::new(dx, dy, dz);
                    if let Some(entries) = grid.get(&key)
                        && let Some(&(_, group)) = entries
                            .iter()
                            .find(|(q, _)| (*q - p).abs().max_element() <= tolerance)
                    {
                        found = Some(group);
                        break 'search;
                    }
                }
            }
        }
        let group = found.unwrap_or_else(|| {
            grid.entry(home).or_default().push((p, group_count));
            group_count += 1;
            group_count - 1
        });
        groups.push(group);
    }
    groups
}

/// Vertex normals of a Bevy triangle-list `mesh` (indexed or not).
pub fn mesh_vertex_normals(
    mesh: &Mesh,
    weighting: NormalWeighting,
    weld_tolerance: f32,
) -> Result<Vec<Vec3>, NormalsError> {
    if mesh.primitive_topology() != PrimitiveTopology::TriangleList {
        return Err(NormalsError::NotTriangleList(mesh.primitive_topology()));
    }
    let positions = match mesh.attribute(Mesh::ATTRIBUTE_POSITION) {
        None => return Err(NormalsError::NoPositions),
        Some(VertexAttributeValues::Float32x3(p)) => {
            p.iter().copied().map(Vec3::from).collect::<Vec<_>>()
        }
        Some(_) => return Err(NormalsError::PositionsNotFloat32x3),
    };
    let indices: Option<Vec<u32>> = mesh.indices().map(|indices| match indices {
        Indices::U16(i) => i.iter().map(|&i| u32::from(i)).collect(),
        Indices::U32(i) => i.clone(),
    });
    vertex_normals(&positions, indices.as_deref(), weighting, weld_tolerance)
}

/// Replaces `mesh`'s `Mesh::ATTRIBUTE_NORMAL` with [`mesh_vertex_normals`].
pub fn insert_vertex_normals(
    mesh: &mut Mesh,
    weighting: NormalWeighting,
    weld_tolerance: f32,
) -> Result<(), NormalsError> {
    let normals = mesh_vertex_normals(mesh, weighting, weld_tolerance)?;
    let normals: Vec<[f32; 3]> = normals.iter().map(Vec3::to_array).collect();
    mesh.insert_attribute(Mesh::ATTRIBUTE_NORMAL, normals);
    Ok(())
}

/// A copy of the triangle-list `mesh` for flat shading per vertex
/// ([`PhongMaterial::flat_vertex_normals`](crate::PhongMaterial::flat_vertex_normals)):
/// no indices, each triangle its own three vertices (every attribute
/// copied), whose `Mesh::ATTRIBUTE_NORMAL` is the triangle's unit normal
/// `(b - a) × (c - a)` (front faces wind counter-clockwise). A degenerate
/// triangle's normal is zero (the shader then falls back to the view vector),
/// never NaN.
pub fn with_face_normals(mesh: &Mesh) -> Result<Mesh, NormalsError> {
    if mesh.primitive_topology() != PrimitiveTopology::TriangleList {
        return Err(NormalsError::NotTriangleList(mesh.primitive_topology()));
    }
    let mut flat = mesh.clone();
    if flat.indices().is_some() {
        flat.duplicate_vertices();
    }
    let positions: Vec<Vec3> = match flat.attribute(Mesh::ATTRIBUTE_POSITION) {
        None => return Err(NormalsError::NoPositions),
        Some(VertexAttributeValues::Float32x3(p)) => p.iter().copied().map(Vec3::from).collect(),
        Some(_) => return Err(NormalsError::PositionsNotFloat32x3),
    };
    let mut normals = vec![[0.0; 3]; positions.len()];
    for (triangle, out) in positions.chunks_exact(3).zip(normals.chunks_exact_mut(3)) {
        let [a, b, c] = [triangle[0], triangle[1], triangle[2]];
        let n = (b - a).cross(c - a).normalize_or_zero().to_array();
        out.fill(n);
    }
    flat.insert_attribute(Mesh::ATTRIBUTE_NORMAL, normals);
    Ok(flat)
}

/// Two unit normals closer than this (the cosine of about 2.6°) are one.
const SAME_NORMAL_COSINE: f32 = 0.999;

/// How many triangles of the triangle list `mesh` (indexed or not) have a
/// first vertex (the one flat interpolation takes its value from) whose
/// normal is missing or not the triangle's face normal `(b - a) × (c - a)`;
/// zero-area triangles are left out. `None` where the mesh has no positions
/// or normals of three floats, or is not a triangle list.
pub fn faces_off_their_first_normal(mesh: &Mesh) -> Option<usize> {
    if mesh.primitive_topology() != bevy::mesh::PrimitiveTopology::TriangleList {
        return None;
    }
    let (
        Some(VertexAttributeValues::Float32x3(positions)),
        Some(VertexAttributeValues::Float32x3(normals)),
    ) = (
        mesh.attribute(Mesh::ATTRIBUTE_POSITION),
        mesh.attribute(Mesh::ATTRIBUTE_NORMAL),
    )
    else {
        return None;
    };
    let corners: Vec<usize> = match mesh.indices() {
        Some(indices) => indices.iter().collect(),
        None => (0..positions.len()).collect(),
    };
    let at = |i: usize| positions.get(i).map(|p| Vec3::from_array(*p));
    let off = corners
        .chunks_exact(3)
        .filter(|t| {
            let (Some(a), Some(b), Some(c)) = (at(t[0]), at(t[1]), at(t[2])) else {
                return false;
            };
            let Some(face) = (b - a).cross(c - a).try_normalize() else {
                return false;
            };
            let first = normals
                .get(t[0])
                .and_then(|n| Vec3::from_array(*n).try_normalize());
            first.is_none_or(|n| n.dot(face) < SAME_NORMAL_COSINE)
        })
        .count();
    Some(off)
}
