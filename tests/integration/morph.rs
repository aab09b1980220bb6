//! Morph targets (blend shapes): on the GPU against the CPU scan-line
//! renderer in every mode, and a mesh with weights against the same mesh
//! with the displacements added to its vertices by hand.

use bevy::{
    mesh::{
        VertexAttributeValues,
        morph::{MeshMorphWeights, MorphAttributes},
    },
    prelude::*,
};
use bevy_phong::{PhongColorSpace, PhongShading, ShadingMode, scene::PhongScene};
use bevy_phong_scanline::headless::{Frame, HeadlessRenderer};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

/// The weights of the two targets (a weight below zero and one above one's
/// half, so that neither is a special case).
const WEIGHTS: [f32; 2] = [0.7, -0.45];

/// The two targets' displacements of a vertex at `p` with normal `n`: a
/// bulge along the normal with the normal tilted, and a wave sideways with
/// the tangent turned.
fn targets(p: Vec3, n: Vec3) -> [MorphAttributes; 2] {
    [
        MorphAttributes::new(
            0.12 * n,
            Vec3::new(0.3, 0.0, -0.2),
            Vec3::new(0.0, 0.2, 0.0),
        ),
        MorphAttributes::new(
            Vec3::new(0.1 * (4.0 * p.y).sin(), 0.05, 0.1 * (3.0 * p.x).cos()),
            Vec3::new(0.0, -0.25, 0.15),
            Vec3::new(0.1, 0.0, 0.0),
        ),
    ]
}

fn float3(mesh: &Mesh, attribute: bevy::mesh::MeshVertexAttribute) -> Option<Vec<Vec3>> {
    match mesh.attribute(attribute)? {
        VertexAttributeValues::Float32x3(v) => {
            Some(v.iter().map(|p| Vec3::from_array(*p)).collect())
        }
        _ => None,
    }
}

/// The room (no shadows: their edges are `shadows.rs`'s) in linear space.
fn room(r: &mut HeadlessRenderer) -> Entity {
    let mut scene =
        PhongScene::from_ron(include_str!("../../assets/scenes/room.phong.ron")).unwrap();
    scene.toggles.shadows = false;
    scene.lighting.color_space = PhongColorSpace::Linear;
    crate::raster::spawn_with_camera(r, &scene, WIDTH, HEIGHT).1
}

/// Every drawn mesh of the world swapped for `make(mesh)`; with `weights`,
/// on a new copy of its entity that has them (a fresh entity, morphed from
/// its first frame; the plugin's `refresh_morphed_meshes` is what makes
/// Bevy 0.19.1 morph an entity that was extracted before it had its
/// weights, such as a glTF scene's, which `gltf.rs` checks).
fn swap_meshes(world: &mut World, make: impl Fn(&Mesh) -> Mesh, weights: Option<&[f32]>) {
    let Some(weights) = weights else {
        crate::raster::swap_every_mesh(world, make);
        return;
    };
    for (entity, handle) in crate::raster::drawn_meshes(world) {
        let mut assets = world.resource_mut::<Assets<Mesh>>();
        let made = make(assets.get(&handle).expect("the room's meshes are made"));
        let made = assets.add(made);
        let copy = world.entity_mut(entity).clone_and_spawn();
        world.entity_mut(copy).insert((
            Mesh3d(made),
            MeshMorphWeights::Value {
                weights: weights.to_vec(),
            },
        ));
        world.despawn(entity);
    }
}

/// `mesh` with the two [`targets`] (target by target, vertex by vertex, as
/// Bevy lays them out).
fn with_targets(mesh: &Mesh) -> Mesh {
    let positions = float3(mesh, Mesh::ATTRIBUTE_POSITION).expect("positions");
    let normals =
        float3(mesh, Mesh::ATTRIBUTE_NORMAL).unwrap_or_else(|| vec![Vec3::Y; positions.len()]);
    let per_vertex: Vec<[MorphAttributes; 2]> = positions
        .iter()
        .zip(&normals)
        .map(|(&p, &n)| targets(p, n))
        .collect();
    let flat = (0..2)
        .flat_map(|t| per_vertex.iter().map(move |d| d[t]))
        .collect();
    mesh.clone().with_morph_targets(flat)
}

/// `mesh` displaced by hand: each vertex's position, normal and tangent plus
/// the weighted sum of its [`targets`], no morph targets.
fn displaced_by_hand(mesh: &Mesh) -> Mesh {
    let positions = float3(mesh, Mesh::ATTRIBUTE_POSITION).expect("positions");
    let normals = float3(mesh, Mesh::ATTRIBUTE_NORMAL);
    let n_or_y = |i: usize| normals.as_ref().map_or(Vec3::Y, |n| n[i]);
    let d = |i: usize| targets(positions[i], n_or_y(i));
    let sum = |i: usize, part: fn(&MorphAttributes) -> Vec3| {
        let [a, b] = d(i);
        WEIGHTS[0] * part(&a) + WEIGHTS[1] * part(&b)
    };
    let mut out = mesh.clone();
    let moved: Vec<[f32; 3]> = (0..positions.len())
        .map(|i| (positions[i] + sum(i, |m| m.position)).to_array())
        .collect();
    out.insert_attribute(Mesh::ATTRIBUTE_POSITION, moved);
    if normals.is_some() {
        let turned: Vec<[f32; 3]> = (0..positions.len())
            .map(|i| (n_or_y(i) + sum(i, |m| m.normal)).to_array())
            .collect();
        out.insert_attribute(Mesh::ATTRIBUTE_NORMAL, turned);
    }
    if let Some(VertexAttributeValues::Float32x4(tangents)) =
        mesh.attribute(Mesh::ATTRIBUTE_TANGENT)
    {
        let turned: Vec<[f32; 4]> = tangents
            .iter()
            .enumerate()
            .map(|(i, t)| (Vec4::from_array(*t) + sum(i, |m| m.tangent).extend(0.0)).to_array())
            .collect();
        out.insert_attribute(Mesh::ATTRIBUTE_TANGENT, turned);
    }
    out
}

fn save(frame: &Frame, name: &str) {
    let dir = std::env::temp_dir().join("bevy_phong_morph");
    std::fs::create_dir_all(&dir).ok();
    frame.save_png(dir.join(format!("{name}.png"))).ok();
}

#[test]
fn morph_targets_agree_on_the_gpu_and_the_cpu_in_every_mode() {
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    let camera = room(&mut r);
    let rest = r.render().expect("a frame");
    swap_meshes(r.world_mut(), with_targets, Some(&WEIGHTS));
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        let (gpu, cpu) = crate::common::render_both(&mut r, camera, WIDTH, HEIGHT);
        crate::common::assert_gpu_matches_cpu(&gpu, &cpu, "morph", &format!("{mode:?}"));
        if mode == ShadingMode::Phong {
            let moved = gpu.compare(&rest);
            assert!(
                moved.within_one < 0.7,
                "the weights change the room: {moved}"
            );
        }
    }
}

#[test]
fn weights_draw_what_displacements_added_by_hand_draw() {
    // Per mode: the room whose meshes carry the displacements in their own
    // vertices, against the room morphed by WEIGHTS; on the GPU and on the
    // CPU. And all weights zero draw the rest pose.
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
            return;
        };
        r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        let camera = room(&mut r);
        let rest = r.render().expect("a frame");
        let originals: Vec<(Entity, Mesh3d)> = r
            .world_mut()
            .query::<(Entity, &Mesh3d)>()
            .iter(r.world())
            .map(|(e, m)| (e, m.clone()))
            .collect();
        swap_meshes(r.world_mut(), displaced_by_hand, None);
        let (by_hand, by_hand_cpu) = crate::common::render_both(&mut r, camera, WIDTH, HEIGHT);
        for (entity, mesh) in originals {
            r.world_mut().entity_mut(entity).insert(mesh);
        }
        swap_meshes(r.world_mut(), with_targets, Some(&WEIGHTS));
        let (morphed, morphed_cpu) = crate::common::render_both(&mut r, camera, WIDTH, HEIGHT);
        save(&by_hand, &format!("{mode:?}_by_hand"));
        save(&morphed, &format!("{mode:?}_morphed"));
        let gpu = morphed.compare(&by_hand);
        let cpu = morphed_cpu.compare(&by_hand_cpu);
        println!("morphed against by hand, {mode:?}: GPU {gpu}; CPU {cpu}");
        assert!(gpu.within_one >= 0.999, "{mode:?}, GPU: {gpu}");
        assert!(cpu.within_one >= 0.999, "{mode:?}, CPU: {cpu}");
        // Zero weights: the rest pose.
        for mut w in r
            .world_mut()
            .query::<&mut MeshMorphWeights>()
            .iter_mut(r.world_mut())
        {
            *w = MeshMorphWeights::Value {
                weights: vec![0.0, 0.0],
            };
        }
        let zero = r.render().expect("a frame");
        let same = zero.compare(&rest);
        assert!(same.within_one >= 0.999, "{mode:?}, zero weights: {same}");
    }
}
