//! Meshes' vertex colours (`Mesh::ATTRIBUTE_COLOR`, glTF's `COLOR_0`): on
//! the GPU against the CPU scan-line renderer in every mode, and against the
//! same picture made with the material's colours instead (a uniform vertex
//! colour `c` is the material with `K_A c` and `K_D c`).

use bevy::prelude::*;
use bevy_phong::{
    PhongColorSpace, PhongMaterial, PhongShading, ProvokingVertex, ShadingMode, VertexColorMode,
    scene::PhongScene,
};
use bevy_phong_scanline::headless::Frame;

use crate::common::{assert_gpu_matches_cpu, render_both};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

/// The room without shadows (their edges are `shadows.rs`'s), in `space`.
fn room(space: PhongColorSpace) -> PhongScene {
    let mut scene =
        PhongScene::from_ron(include_str!("../../assets/scenes/room.phong.ron")).unwrap();
    scene.toggles.shadows = false;
    scene.lighting.color_space = space;
    scene
}

/// Gives every drawn mesh of the world a copy of its own with vertex
/// colours `color(position)`.
fn color_every_mesh(world: &mut World, color: impl Fn(Vec3) -> [f32; 4]) {
    crate::raster::swap_every_mesh(world, |mesh| {
        let colors: Vec<[f32; 4]> = mesh
            .attribute(Mesh::ATTRIBUTE_POSITION)
            .and_then(|p| p.as_float3())
            .expect("positions of three floats")
            .iter()
            .map(|p| color(Vec3::from_array(*p)))
            .collect();
        mesh.clone()
            .with_inserted_attribute(Mesh::ATTRIBUTE_COLOR, colors)
    });
}

/// A colour that varies across every mesh, by the vertex's local position,
/// so that each mode's interpolation of it shows.
fn varying_color(p: Vec3) -> [f32; 4] {
    [
        0.55 + 0.45 * (3.0 * p.x).sin(),
        0.55 + 0.45 * (2.0 * p.y + 1.0).sin(),
        0.55 + 0.45 * (5.0 * p.z + 2.0).sin(),
        1.0,
    ]
}

/// The world's materials and the meshes its entities draw, to put back.
struct Snapshot {
    materials: Vec<(AssetId<PhongMaterial>, PhongMaterial)>,
    meshes: Vec<(Entity, Mesh3d)>,
}

impl Snapshot {
    fn take(world: &mut World) -> Self {
        let materials = world
            .resource::<Assets<PhongMaterial>>()
            .iter()
            .map(|(id, m)| (id, m.clone()))
            .collect();
        let meshes = world
            .query::<(Entity, &Mesh3d)>()
            .iter(world)
            .map(|(e, m)| (e, m.clone()))
            .collect();
        Self { materials, meshes }
    }

    /// Every material as it was, then changed by `change`.
    fn restore_materials(&self, world: &mut World, change: impl Fn(&mut PhongMaterial)) {
        let mut materials = world.resource_mut::<Assets<PhongMaterial>>();
        for (id, m) in &self.materials {
            let mut restored = m.clone();
            change(&mut restored);
            *materials.get_mut(*id).unwrap() = restored;
        }
    }

    /// The materials and the meshes as they were.
    fn restore(&self, world: &mut World) {
        self.restore_materials(world, |_| {});
        for (entity, mesh) in &self.meshes {
            world.entity_mut(*entity).insert(mesh.clone());
        }
    }
}

fn save(frame: &Frame, name: &str) {
    let dir = std::env::temp_dir().join("bevy_phong_vertex_colors");
    std::fs::create_dir_all(&dir).ok();
    frame.save_png(dir.join(format!("{name}.png"))).ok();
}

#[test]
fn vertex_colours_agree_on_the_gpu_and_the_cpu_in_every_mode() {
    // The room with a colour that varies across every mesh (by the vertex's
    // local position), so that each mode's interpolation of it shows: flat
    // takes the first vertex's, Gouraud lights each vertex with its own and
    // interpolates the lit colour, Phong interpolates the colour.
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    let scene = room(PhongColorSpace::Linear);
    let (_, camera) = crate::raster::spawn_with_camera(&mut r, &scene, WIDTH, HEIGHT);
    let plain = r.render().expect("a frame");
    color_every_mesh(r.world_mut(), varying_color);
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        let (gpu, cpu) = render_both(&mut r, camera, WIDTH, HEIGHT);
        assert_gpu_matches_cpu(&gpu, &cpu, "vertex_colors", &format!("{mode:?}"));
        // And the colours show: most of the picture is not the plain room.
        if mode == ShadingMode::Phong {
            let unchanged = gpu.compare(&plain);
            assert!(
                unchanged.within_one < 0.5,
                "the colours change the room: {unchanged}"
            );
        }
    }
}

#[test]
fn a_uniform_vertex_colour_draws_what_the_material_times_it_draws() {
    // c = (0.6, 0.3, 0.9) on every vertex, against no vertex colours and
    // every material's K_A and K_D multiplied by c (linear space, where the
    // equation multiplies them as they are); then the coloured meshes with
    // every material ignoring its vertex colours, against the plain room.
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    let c = Vec3::new(0.6, 0.3, 0.9);
    let scene = room(PhongColorSpace::Linear);
    crate::raster::spawn_with_camera(&mut r, &scene, WIDTH, HEIGHT);
    let times = |color: Color| {
        let l = color.to_linear();
        Color::LinearRgba(LinearRgba::new(
            l.red * c.x,
            l.green * c.y,
            l.blue * c.z,
            l.alpha,
        ))
    };
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        let plain = r.render().expect("a frame");
        let before = Snapshot::take(r.world_mut());
        for (_, m) in r
            .world_mut()
            .resource_mut::<Assets<PhongMaterial>>()
            .iter_mut()
        {
            m.ambient = times(m.ambient);
            m.diffuse = times(m.diffuse);
        }
        let by_material = r.render().expect("a frame");
        // The materials back, the colour on the meshes.
        before.restore_materials(r.world_mut(), |_| {});
        color_every_mesh(r.world_mut(), |_| [c.x, c.y, c.z, 1.0]);
        let by_vertex = r.render().expect("a frame");
        save(&by_material, &format!("{mode:?}_by_material"));
        save(&by_vertex, &format!("{mode:?}_by_vertex"));
        let same = by_vertex.compare(&by_material);
        println!("uniform vertex colour against the material's, {mode:?}: {same}");
        assert!(same.within_one >= 0.999, "{mode:?}: {same}");
        assert!(
            by_vertex.compare(&plain).within_one < 0.5,
            "{mode:?}: the colour changes the room"
        );
        // Ignored: the plain room again.
        before.restore_materials(r.world_mut(), |m| m.ignore_vertex_colors = true);
        let ignored = r.render().expect("a frame");
        let back = ignored.compare(&plain);
        assert!(back.within_one >= 0.999, "{mode:?}, ignored: {back}");
        // The room as it was for the next mode.
        before.restore(r.world_mut());
    }
}

/// Sets every material's colour-material mode to `mode`.
fn every_material_takes(world: &mut World, mode: VertexColorMode) {
    for (_, m) in world.resource_mut::<Assets<PhongMaterial>>().iter_mut() {
        m.vertex_color_mode = mode;
    }
}

#[test]
fn opengl_colour_material_agrees_on_the_gpu_and_the_cpu_in_every_mode() {
    // glColorMaterial: the varying colours of the first test become each of
    // the material's colours in turn, in each shading mode.
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    let scene = room(PhongColorSpace::Linear);
    let (_, camera) = crate::raster::spawn_with_camera(&mut r, &scene, WIDTH, HEIGHT);
    color_every_mesh(r.world_mut(), varying_color);
    for mode in VertexColorMode::ALL.into_iter().filter(|m| m.replaces()) {
        every_material_takes(r.world_mut(), mode);
        for shading in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
            r.world_mut().resource_mut::<PhongShading>().override_mode = Some(shading);
            let (gpu, cpu) = render_both(&mut r, camera, WIDTH, HEIGHT);
            assert_gpu_matches_cpu(
                &gpu,
                &cpu,
                "vertex_colors",
                &format!("{mode:?}_{shading:?}"),
            );
        }
    }
}

#[test]
fn a_uniform_colour_material_draws_the_material_of_that_colour() {
    // A second method: c = (0.6, 0.3, 0.9) on every vertex in each mode that
    // replaces a colour, against no vertex colours and every material with
    // that colour set to c (emission, ambient, diffuse, specular, or ambient
    // and diffuse), in Gouraud and Phong shading.
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    let c = Vec3::new(0.6, 0.3, 0.9);
    let colour = Color::linear_rgb(c.x, c.y, c.z);
    let scene = room(PhongColorSpace::Linear);
    crate::raster::spawn_with_camera(&mut r, &scene, WIDTH, HEIGHT);
    let before = Snapshot::take(r.world_mut());
    for mode in VertexColorMode::ALL.into_iter().filter(|m| m.replaces()) {
        for shading in [ShadingMode::Gouraud, ShadingMode::Phong] {
            r.world_mut().resource_mut::<PhongShading>().override_mode = Some(shading);
            // The materials with their colour set to c, no vertex colours.
            for (_, m) in r
                .world_mut()
                .resource_mut::<Assets<PhongMaterial>>()
                .iter_mut()
            {
                match mode {
                    VertexColorMode::Emission => m.emissive = colour,
                    VertexColorMode::Ambient => m.ambient = colour,
                    VertexColorMode::Diffuse => m.diffuse = colour.with_alpha(m.diffuse.alpha()),
                    VertexColorMode::Specular => m.specular = colour,
                    VertexColorMode::AmbientAndDiffuse => {
                        m.ambient = colour;
                        m.diffuse = colour.with_alpha(m.diffuse.alpha());
                    }
                    VertexColorMode::Multiply => unreachable!(),
                }
            }
            let by_material = r.render().expect("a frame");
            // The materials back, taking the vertex colour c for that colour.
            before.restore_materials(r.world_mut(), |m| m.vertex_color_mode = mode);
            color_every_mesh(r.world_mut(), |_| [c.x, c.y, c.z, 1.0]);
            let by_vertex = r.render().expect("a frame");
            save(&by_material, &format!("{mode:?}_{shading:?}_by_material"));
            save(&by_vertex, &format!("{mode:?}_{shading:?}_by_vertex"));
            let same = by_vertex.compare(&by_material);
            println!("colour material {mode:?}, {shading:?}: {same}");
            assert!(same.within_one >= 0.999, "{mode:?}, {shading:?}: {same}");
            // The room as it was.
            before.restore(r.world_mut());
        }
    }
}

#[test]
fn flat_vertex_colours_come_from_the_provoking_vertex() {
    // Flat shading takes a face's vertex colour from its first vertex or,
    // under OpenGL's convention, its last: the room with varying colours in
    // both, GPU against CPU, and the two pictures differ.
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    let scene = room(PhongColorSpace::Linear);
    let (_, camera) = crate::raster::spawn_with_camera(&mut r, &scene, WIDTH, HEIGHT);
    color_every_mesh(r.world_mut(), varying_color);
    r.world_mut().resource_mut::<PhongShading>().override_mode = Some(ShadingMode::Flat);
    let mut frames = Vec::new();
    for provoking in [ProvokingVertex::First, ProvokingVertex::Last] {
        r.world_mut()
            .resource_mut::<PhongShading>()
            .provoking_vertex = provoking;
        let (gpu, cpu) = render_both(&mut r, camera, WIDTH, HEIGHT);
        assert_gpu_matches_cpu(
            &gpu,
            &cpu,
            "vertex_colors",
            &format!("flat_{}", provoking.label()),
        );
        frames.push(gpu);
    }
    let same = frames[0].compare(&frames[1]);
    println!("flat vertex colours, first against last vertex: {same}");
    assert!(
        same.within_one < 0.8,
        "the vertex changes the colours: {same}"
    );
}
