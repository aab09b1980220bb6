//! Vertex normals on a cube, a tetrahedron and a grid, worked out by hand.

use bevy::{
    asset::RenderAssetUsages,
    math::Vec3,
    mesh::{Indices, Mesh, PrimitiveTopology},
    prelude::Cuboid,
};
use bevy_phong::normals::*;

use crate::assert_close3;

const TOL: f32 = DEFAULT_WELD_TOLERANCE;

#[test]
fn cube_corners_average_three_faces() {
    // Bevy's cuboid has 4 vertices per face (24), with per-face normals. Welded,
    // each corner touches three faces with normals +-X, +-Y, +-Z: the course's
    // N_v = (sx, sy, sz) / sqrt 3 = 0.57735 per axis, signs of the corner.
    let mesh = Mesh::from(Cuboid::new(2.0, 2.0, 2.0));
    for weighting in [NormalWeighting::Unweighted, NormalWeighting::Angle] {
        let normals = mesh_vertex_normals(&mesh, weighting, TOL).unwrap();
        let positions = match mesh.attribute(Mesh::ATTRIBUTE_POSITION).unwrap() {
            bevy::mesh::VertexAttributeValues::Float32x3(p) => p.clone(),
            _ => unreachable!(),
        };
        assert_eq!(normals.len(), 24);
        for (p, n) in positions.iter().zip(&normals) {
            let expected = Vec3::from(*p).signum() / 3f32.sqrt();
            assert_close3(*n, expected, 1e-6);
        }
    }
}

/// A regular tetrahedron: vertices (1,1,1), (1,-1,-1), (-1,1,-1), (-1,-1,1),
/// faces counter-clockwise seen from outside (orientation checked by hand:
/// (v2 - v0) x (v3 - v0) = (-4, 4, 4) for the face 0,2,3, along -v1, outward).
fn tetrahedron() -> (Vec<Vec3>, Vec<u32>) {
    let positions = vec![
        Vec3::new(1.0, 1.0, 1.0),
        Vec3::new(1.0, -1.0, -1.0),
        Vec3::new(-1.0, 1.0, -1.0),
        Vec3::new(-1.0, -1.0, 1.0),
    ];
    let indices = vec![1, 3, 2, 0, 2, 3, 0, 3, 1, 0, 1, 2];
    (positions, indices)
}

#[test]
fn tetrahedron_vertices_point_away_from_the_centre() {
    // The face opposite v_k has normal -v_k / sqrt 3. At v0 the three other
    // faces sum to -(v1 + v2 + v3) / sqrt 3 = v0 / sqrt 3 (the vertices sum to
    // 0), so N_v0 = v0 / |v0| = (1,1,1) / sqrt 3; likewise for every vertex,
    // whatever the weighting (all faces and angles are equal).
    let (positions, indices) = tetrahedron();
    for weighting in [
        NormalWeighting::Unweighted,
        NormalWeighting::Area,
        NormalWeighting::Angle,
    ] {
        let normals = vertex_normals(&positions, Some(&indices), weighting, TOL).unwrap();
        for (p, n) in positions.iter().zip(&normals) {
            assert_close3(*n, *p / 3f32.sqrt(), 1e-6);
        }
    }
}

#[test]
fn non_indexed_tetrahedron_is_welded() {
    // The same 4 faces as 12 separate vertices: welding by position gives
    // every copy of a corner the corner's normal.
    let (positions, indices) = tetrahedron();
    let soup: Vec<Vec3> = indices.iter().map(|&i| positions[i as usize]).collect();
    let normals = vertex_normals(&soup, None, NormalWeighting::Unweighted, TOL).unwrap();
    for (p, n) in soup.iter().zip(&normals) {
        assert_close3(*n, *p / 3f32.sqrt(), 1e-6);
    }
    // Move each triangle apart (a translation keeps its plane): nothing welds,
    // and each copy keeps its own face normal. The second triangle is the face
    // opposite v1: normal -v1 / sqrt 3 = (-1, 1, 1) / sqrt 3.
    let apart: Vec<Vec3> = soup
        .iter()
        .enumerate()
        .map(|(i, p)| *p + Vec3::splat((i / 3) as f32 * 0.01))
        .collect();
    let normals = vertex_normals(&apart, None, NormalWeighting::Unweighted, TOL).unwrap();
    for n in &normals[3..6] {
        assert_close3(*n, Vec3::new(-1.0, 1.0, 1.0) / 3f32.sqrt(), 1e-6);
    }
}

/// A roof: vertices x in {-1, 0, 1}, z in {0, 1}, y = 1 - |x| (the ridge at
/// x = 0), each slope a quad split into two triangles. The left slope's
/// normal is (-1, 1, 0)/sqrt 2, the right one's (1, 1, 0)/sqrt 2.
fn roof() -> (Vec<Vec3>, Vec<u32>) {
    let mut positions = Vec::new();
    for z in [0.0, 1.0] {
        for x in [-1.0f32, 0.0, 1.0] {
            positions.push(Vec3::new(x, 1.0 - x.abs(), z));
        }
    }
    // Indices: row z=0 is 0,1,2; row z=1 is 3,4,5. Counter-clockwise from above.
    let indices = vec![0, 3, 1, 1, 3, 4, 1, 4, 2, 2, 4, 5];
    (positions, indices)
}

#[test]
fn grid_ridge_averages_both_slopes() {
    // Ridge vertices (x = 0): ((-1,1,0) + (1,1,0)) / sqrt 2 = (0, sqrt 2, 0) ->
    // normalized (0, 1, 0). Eave vertices keep their slope's normal.
    let (positions, indices) = roof();
    let s = 1.0 / 2f32.sqrt();
    for weighting in [NormalWeighting::Unweighted, NormalWeighting::Angle] {
        let n = vertex_normals(&positions, Some(&indices), weighting, TOL).unwrap();
        for i in [1, 4] {
            assert_close3(n[i], Vec3::Y, 1e-6);
        }
        for i in [0, 3] {
            assert_close3(n[i], Vec3::new(-s, s, 0.0), 1e-6);
        }
        for i in [2, 5] {
            assert_close3(n[i], Vec3::new(s, s, 0.0), 1e-6);
        }
    }
}

#[test]
fn area_weighting_differs_from_the_course_average() {
    // Stretch the right slope: vertices 2 and 5 move to x = 3, y = -2, still
    // on its plane y = 1 - x, so its triangles have three times the area.
    let (mut positions, indices) = roof();
    positions[2] = Vec3::new(3.0, -2.0, 0.0);
    positions[5] = Vec3::new(3.0, -2.0, 1.0);
    let s = 1.0 / 2f32.sqrt();
    // Unweighted: still one left and one right face: (0, 1, 0).
    let n = vertex_normals(&positions, Some(&indices), NormalWeighting::Unweighted, TOL).unwrap();
    assert_close3(n[1], Vec3::Y, 1e-6);
    // Area: at vertex 1 the left triangles (0,3,1) and (1,3,4) have areas
    // sqrt 2 / 2 each; on the right only (1,4,2) touches vertex 1, area
    // |(p4-p1) x (p2-p1)| / 2 = |(0,0,1) x (3,-3,0)| / 2 =
    // |(3, 3, 0)| / 2 = 3 sqrt 2 / 2. Sum: sqrt 2 * L + (3 sqrt 2 / 2) * R with
    // L = (-s, s, 0), R = (s, s, 0): (-1 + 1.5, 1 + 1.5, 0) = (0.5, 2.5, 0),
    // normalized (0.196116, 0.980581, 0).
    let n = vertex_normals(&positions, Some(&indices), NormalWeighting::Area, TOL).unwrap();
    assert_close3(n[1], Vec3::new(0.196_116_1, 0.980_580_7, 0.0), 1e-5);
    assert_close3(n[2], Vec3::new(s, s, 0.0), 1e-6);
}

#[test]
fn degenerate_triangles_are_ignored_without_nan() {
    // A zero-area triangle (three collinear points) on top of the roof: it
    // changes no normal, and its own lone vertex gets a zero normal, not NaN.
    let (mut positions, mut indices) = roof();
    positions.push(Vec3::new(5.0, 5.0, 5.0));
    indices.extend([6, 6, 6, 0, 1, 0]);
    let n = vertex_normals(&positions, Some(&indices), NormalWeighting::Unweighted, TOL).unwrap();
    assert!(n.iter().all(|n| n.is_finite()));
    assert_eq!(n[6], Vec3::ZERO);
    assert_close3(n[1], Vec3::Y, 1e-6);
}

#[test]
fn meshes_that_cannot_be_handled_are_reported() {
    let lines = Mesh::new(PrimitiveTopology::LineList, RenderAssetUsages::default())
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, vec![[0.0f32; 3]; 2]);
    assert_eq!(
        mesh_vertex_normals(&lines, NormalWeighting::Unweighted, TOL),
        Err(NormalsError::NotTriangleList(PrimitiveTopology::LineList))
    );
    let empty = Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    );
    assert_eq!(
        mesh_vertex_normals(&empty, NormalWeighting::Unweighted, TOL),
        Err(NormalsError::NoPositions)
    );
    let bad_index = Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, vec![[0.0f32; 3]; 3])
    .with_inserted_indices(Indices::U16(vec![0, 1, 7]));
    assert_eq!(
        mesh_vertex_normals(&bad_index, NormalWeighting::Unweighted, TOL),
        Err(NormalsError::IndexOutOfRange {
            index: 7,
            vertex_count: 3
        })
    );
    let partial: Vec<Vec3> = vec![Vec3::ZERO; 4];
    assert_eq!(
        vertex_normals(&partial, None, NormalWeighting::Unweighted, TOL),
        Err(NormalsError::IncompleteTriangle(4))
    );
}

#[test]
fn insert_vertex_normals_writes_the_attribute() {
    let mut mesh = Mesh::from(Cuboid::new(1.0, 1.0, 1.0));
    insert_vertex_normals(&mut mesh, NormalWeighting::Unweighted, TOL).unwrap();
    let normals = match mesh.attribute(Mesh::ATTRIBUTE_NORMAL).unwrap() {
        bevy::mesh::VertexAttributeValues::Float32x3(n) => n.clone(),
        _ => unreachable!(),
    };
    // Every corner normal has |component| = 1/sqrt 3.
    assert!(
        normals
            .iter()
            .flatten()
            .all(|c| (c.abs() - 1.0 / 3f32.sqrt()).abs() < 1e-6)
    );
}

#[test]
fn face_normal_copies_by_hand() {
    // An indexed square in the xy plane (counter-clockwise from +z: normal
    // +z), a triangle tilted about x, and a degenerate one (three points on
    // a line): 4 triangles, 12 vertices, no indices after the copy.
    // Tilted: (0,0,0), (1,0,0), (0,1,1): (1,0,0) x (0,1,1) = (0,-1,1)/sqrt 2.
    let positions: Vec<[f32; 3]> = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 1.0, 1.0],
        [2.0, 0.0, 0.0],
    ];
    let mut mesh = Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    );
    mesh.insert_attribute(Mesh::ATTRIBUTE_POSITION, positions);
    mesh.insert_indices(Indices::U32(vec![0, 1, 2, 0, 2, 3, 0, 1, 4, 0, 1, 5]));
    let flat = with_face_normals(&mesh).unwrap();
    assert!(flat.indices().is_none());
    let Some(bevy::mesh::VertexAttributeValues::Float32x3(normals)) =
        flat.attribute(Mesh::ATTRIBUTE_NORMAL)
    else {
        panic!("normals");
    };
    assert_eq!(normals.len(), 12);
    let s = core::f32::consts::FRAC_1_SQRT_2;
    for (i, n) in normals.iter().enumerate() {
        let expected = match i / 3 {
            0 | 1 => Vec3::Z,
            2 => Vec3::new(0.0, -s, s),
            _ => Vec3::ZERO,
        };
        assert_close3(Vec3::from(*n), expected, 1e-6);
    }
    // Not a triangle list: an error, not a panic.
    let lines = Mesh::new(PrimitiveTopology::LineList, RenderAssetUsages::default());
    assert!(with_face_normals(&lines).is_err());
}
