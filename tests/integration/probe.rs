//! The room's probe (key `P`): the CPU renderer's trace of a pixel against
//! the GPU's pixel, and the point it finds against Bevy's mesh ray cast.

use bevy::{
    ecs::system::SystemState,
    picking::mesh_picking::ray_cast::{MeshRayCast, MeshRayCastSettings},
    prelude::*,
};
use bevy_phong::{PhongGatheredLights, ShadingMode, reference::Light, scene::PhongScene};
use bevy_phong_scanline::{
    scanline::trace,
    world_raster::{scene_from_world, trace_pixel},
};

const ROOM: &str = include_str!("../../assets/scenes/room.phong.ron");
const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

/// The distance from `p` to the line through `a` and `b`.
fn distance_to_line(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let d = b - a;
    if d.length() < 1e-6 {
        return p.distance(a);
    }
    (d.perp_dot(p - a) / d.length()).abs()
}

/// Whether `p` is within 1/1000 of a range of the hard edge of a light's
/// range (where f32 can put it either side).
fn on_a_range_edge(lights: &[Light], p: Vec3) -> bool {
    lights.iter().any(|l| {
        !l.smooth_range
            && l.range.is_finite()
            && (l.position.distance(p) - l.range).abs() < 1e-3 * l.range
    })
}

#[test]
fn the_probe_s_reference_colour_is_the_gpu_s_pixel_inside_faces() {
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    let mut scene = PhongScene::from_ron(ROOM).expect("the room scene");
    // Without shadows: on a shadow edge the shadow map and the probe's
    // shadow ray may disagree (`shadows.rs` leaves those edges out).
    scene.toggles.shadows = false;
    let (_, camera) = crate::raster::spawn_with_camera(&mut r, &scene, WIDTH, HEIGHT);
    let frame = r.render().expect("a frame");
    let world = r.world_mut();
    let lights = world.resource::<PhongGatheredLights>().lights().to_vec();
    let mut ray_cast: SystemState<(MeshRayCast, Query<(&Camera, &GlobalTransform)>)> =
        SystemState::new(world);

    // The probe's trace of one pixel is the scan-line renderer's trace of
    // the world's scene; the others are traced on that scene directly.
    let scene = scene_from_world(world, camera, WIDTH, HEIGHT).expect("the room converts");
    assert_eq!(
        trace_pixel(world, camera, (WIDTH, HEIGHT), (160, 120)).expect("the room converts"),
        trace(&scene, 160, 120)
    );
    let (mut compared, mut max, mut points, mut worst_point) = (0, 0u8, 0, 0.0f32);
    for y in (5..HEIGHT).step_by(19) {
        for x in (5..WIDTH).step_by(19) {
            let Some(trace) = trace(&scene, x, y) else {
                continue;
            };
            // Inside its face: at least 1.5 pixels from each edge of the
            // (clipped) triangle on screen, off every hard range edge.
            let centre = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let [a, b, c] = trace.screen;
            let inside = [(a, b), (b, c), (c, a)]
                .iter()
                .all(|&(p, q)| distance_to_line(centre, p, q) >= 1.5);
            let position = trace.equations[0].position;
            if !inside || on_a_range_edge(&lights, position) {
                continue;
            }
            let gpu = frame.pixel(x, y);
            let error = (0..3)
                .map(|i| trace.bytes[i].abs_diff(gpu[i]))
                .max()
                .unwrap_or(0);
            assert!(
                error <= 1,
                "pixel ({x}, {y}): the probe says {:?}, the GPU wrote {gpu:?}\n{trace}",
                trace.bytes
            );
            max = max.max(error);
            compared += 1;

            // Bevy's mesh ray cast through the pixel's centre hits the point
            // the scan line interpolated (Phong shading: the equation at the
            // pixel's own point).
            if trace.shading == ShadingMode::Phong {
                let (mut cast, cameras) =
                    ray_cast.get_mut(world).expect("the ray cast's parameters");
                let (cam, transform) = cameras.get(camera).expect("the camera");
                let ray = cam
                    .viewport_to_world(transform, centre)
                    .expect("a ray through the pixel");
                let hit = cast
                    .cast_ray(ray, &MeshRayCastSettings::default())
                    .first()
                    .map(|(_, hit)| hit.point)
                    .expect("Bevy's ray cast hits what the pixel shows");
                let off = hit.distance(position) / ray.origin.distance(position);
                worst_point = worst_point.max(off);
                assert!(
                    off < 1e-3,
                    "pixel ({x}, {y}): Bevy's ray cast hit {hit}, the probe's point is {position}"
                );
                points += 1;
            }
        }
    }
    println!(
        "probe: {compared} pixels inside faces, largest difference {max}/255; \
         {points} points against Bevy's ray cast, at worst {worst_point:.2e} of the distance"
    );
    assert!(compared > 80, "only {compared} pixels compared");
    assert!(points > 60, "only {points} points compared");
}
