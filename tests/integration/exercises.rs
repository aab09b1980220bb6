//! The exercise scenes (`assets/scenes/exercises`) show what their captions
//! say, with the numbers worked out by hand in each file: drawn by the CPU
//! renderer in each shading mode, without a GPU. (With a GPU, `raster`
//! compares them with the CPU renderer too.)

use bevy::{
    image::{CompressedImageFormatSupport, CompressedImageFormats},
    prelude::*,
};
use bevy_phong::{PhongPlugin, PhongShading, ShadingMode, scene::PhongScene};
use bevy_phong_scanline::{
    headless::cpu_only_plugins,
    scanline::{RasterImage, render},
    world_raster::scene_from_world,
};

/// The exercises, as `raster` compares them on the GPU.
pub const EXERCISES: [(&str, &str); 4] = [
    (
        "floor_lamp",
        include_str!("../../assets/scenes/exercises/floor_lamp.phong.ron"),
    ),
    (
        "coarse_sphere",
        include_str!("../../assets/scenes/exercises/coarse_sphere.phong.ron"),
    ),
    (
        "spot_edge",
        include_str!("../../assets/scenes/exercises/spot_edge.phong.ron"),
    ),
    (
        "mach_bands",
        include_str!("../../assets/scenes/exercises/mach_bands.phong.ron"),
    ),
];

/// The scene drawn on the CPU at its own size with every material in `mode`.
fn draw(text: &str, mode: ShadingMode) -> RasterImage {
    let mut app = App::new();
    app.insert_resource(CompressedImageFormatSupport(CompressedImageFormats::NONE))
        .add_plugins((cpu_only_plugins(), PhongPlugin::default()));
    app.finish();
    app.cleanup();
    let scene = PhongScene::from_ron(text).expect("a committed scene is valid");
    let [width, height] = scene.camera.size;
    let world = app.world_mut();
    let root = world
        .spawn((Transform::default(), Visibility::default()))
        .id();
    scene.spawn(world, root);
    scene.settings().insert_into(world);
    world.resource_mut::<PhongShading>().override_mode = Some(mode);
    let camera = world
        .spawn((
            Camera3d::default(),
            Projection::Perspective(PerspectiveProjection {
                aspect_ratio: width as f32 / height as f32,
                ..scene.camera.projection()
            }),
            scene.camera.transform(),
        ))
        .id();
    app.update();
    app.update();
    let raster = scene_from_world(app.world_mut(), camera, width, height).expect("a raster scene");
    render(&raster, 2)
}

fn grey(image: &RasterImage, x: u32, y: u32) -> u8 {
    let [r, g, b, _] = image.pixel(x, y);
    assert!(r == g && g == b, "a grey scene: {r} {g} {b}");
    r
}

fn brightest(image: &RasterImage) -> u8 {
    image.pixels.iter().map(|p| p[0]).max().unwrap()
}

#[track_caller]
fn assert_byte(actual: u8, expected: u8) {
    assert!(
        actual.abs_diff(expected) <= 1,
        "{actual}, expected {expected} (within 1)"
    );
}

#[test]
fn gouraud_misses_the_pool_of_light_under_a_lamp() {
    let (_, text) = EXERCISES[0];
    // Under the lamp: Phong I = K_D = 0.8, byte 204; Gouraud 0.8/3, byte 68
    // (the file's arithmetic); nowhere is Gouraud brighter than a corner.
    let phong = draw(text, ShadingMode::Phong);
    let gouraud = draw(text, ShadingMode::Gouraud);
    assert_byte(grey(&phong, 160, 90), 204);
    assert_byte(grey(&gouraud, 160, 90), 68);
    assert_byte(brightest(&gouraud), 68);
    // Flat: the equation at a corner, 68 as well.
    assert_byte(grey(&draw(text, ShadingMode::Flat), 160, 90), 68);
}

#[test]
fn a_coarse_spheres_highlight_between_vertices_is_lost_by_gouraud() {
    let (_, text) = EXERCISES[1];
    // On the edge's middle: Phong K_D + K_S = 1, byte 255; Gouraud at most
    // its brightest vertex, 0.3 cos 22.5 = 0.277, byte 71 (the file's
    // arithmetic).
    let phong = draw(text, ShadingMode::Phong);
    let gouraud = draw(text, ShadingMode::Gouraud);
    assert_byte(grey(&phong, 160, 90), 255);
    assert_byte(grey(&gouraud, 160, 90), 71);
    assert_byte(brightest(&gouraud), 71);
}

#[test]
fn a_spot_cone_edge_is_a_circle_with_phong_and_lost_by_the_others() {
    let (_, text) = EXERCISES[2];
    let phong = draw(text, ShadingMode::Phong);
    // Under the spot: N.L = 1, I = 0.8, byte 204; the edge between columns
    // 202 (byte 177) and 203 (dark), and mirrored on the left: column
    // 160 - 42 = 118 lit (its centre 42 pixels from the middle, as 202's),
    // 117 dark; the same up and down (rows 90 -/+ 42).
    assert_byte(grey(&phong, 160, 90), 204);
    assert_byte(grey(&phong, 202, 90), 177);
    assert_eq!(grey(&phong, 203, 90), 0);
    assert_byte(grey(&phong, 118, 90), 177);
    assert_eq!(grey(&phong, 117, 90), 0);
    assert_byte(grey(&phong, 160, 48), 177);
    assert_eq!(grey(&phong, 160, 47), 0);
    // Every corner is outside the cone: Gouraud and flat shading draw the
    // floor black.
    for mode in [ShadingMode::Gouraud, ShadingMode::Flat] {
        let image = draw(text, mode);
        for (x, y) in [(160, 90), (202, 90), (140, 70)] {
            assert_eq!(grey(&image, x, y), 0, "{mode:?} at {x}, {y}");
        }
    }
}

#[test]
fn a_flat_shaded_cylinder_is_a_staircase_of_bands() {
    let (_, text) = EXERCISES[3];
    // The middle row, left to right, in runs of one value: the background,
    // then the sides at 165, 135, 105 + 75 (equal), 45 and 15 degrees:
    // 0.8 sin(angle) = bytes 53, 144, 197, 144, 53 (the file's arithmetic).
    let flat = draw(text, ShadingMode::Flat);
    let background = flat.pixel(0, 90);
    let mut runs: Vec<[u8; 4]> = Vec::new();
    for x in 0..flat.width {
        let value = flat.pixel(x, 90);
        if runs.last() != Some(&value) {
            runs.push(value);
        }
    }
    let opaque_grey = |v: u8| [v, v, v, 255];
    assert_eq!(
        runs,
        [
            background,
            opaque_grey(53),
            opaque_grey(144),
            opaque_grey(197),
            opaque_grey(144),
            opaque_grey(53),
            background
        ]
    );
    // On the vertex at 90 degrees (N = +z), Gouraud and Phong: 0.8, byte 204;
    // and the row is smooth: far more values than the five bands.
    for mode in [ShadingMode::Gouraud, ShadingMode::Phong] {
        let image = draw(text, mode);
        assert_byte(grey(&image, 160, 90), 204);
        let mut values: Vec<[u8; 4]> = (0..image.width).map(|x| image.pixel(x, 90)).collect();
        values.sort_unstable();
        values.dedup();
        assert!(values.len() > 30, "{mode:?}: {values:?}");
    }
}
