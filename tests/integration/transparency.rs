//! Transparency (`PhongMaterial::alpha_mode`): each blend mode by hand over
//! an opaque wall, and overlapping transparent objects on the GPU against the
//! CPU scan-line renderer (which blends in Bevy's order) in every mode.

use bevy::prelude::*;
use bevy_phong::{PhongMaterial, PhongShading, ShadingMode, scene::PhongScene};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 90;

/// A wall that only emits `(0.32, 0.45, 1.0)` behind a box that only emits
/// `(0.8, 0.4, 0.2)`, seen head on, no lights, in display space (the
/// equation sees the colours as written, an opaque pixel's byte is
/// `round(255 I)`).
const PANE_OVER_WALL: &str = r#"(
    camera: (position: (0.0, 0.0, 6.0), target: (0.0, 0.0, 0.0), size: (160, 90)),
    lighting: (ambient: (0.0, 0.0, 0.0), color_space: Display),
    materials: {
        "wall": (ambient: (0.0, 0.0, 0.0), diffuse: (0.0, 0.0, 0.0), specular: (0.0, 0.0, 0.0), emissive: (0.32, 0.45, 1.0)),
        "pane": (ambient: (0.0, 0.0, 0.0), diffuse: (0.0, 0.0, 0.0), specular: (0.0, 0.0, 0.0), emissive: (0.8, 0.4, 0.2)),
    },
    objects: [
        (mesh: Cube(size: (20.0, 20.0, 0.1)), material: "wall", transform: (translation: (0.0, 0.0, -2.0))),
        (mesh: Cube(size: (2.0, 2.0, 0.1)), material: "pane"),
    ],
    lights: [],
)"#;

/// Sets the pane's material (the one emitting more than 0.5 red) to `mode`
/// with alpha `alpha`.
fn set_pane(world: &mut World, mode: AlphaMode, alpha: f32) {
    for (_, m) in world.resource_mut::<Assets<PhongMaterial>>().iter_mut() {
        if m.emissive.to_srgba().red > 0.5 {
            m.alpha_mode = mode;
            m.diffuse = m.diffuse.with_alpha(alpha);
        }
    }
}

#[test]
fn each_blend_mode_over_a_wall_by_hand() {
    // The wall's bytes first: round(255 (0.32, 0.45, 1)) = (82, 115, 255)
    // (81.6, 114.75, 255). The target is sRGB: the blend reads them back as
    // linear d = (0.08438, 0.17144, 1) and takes the pane as written,
    // s = srgb_to_linear(0.8, 0.4, 0.2) = (0.60383, 0.13287, 0.03310), a = 0.5:
    // - Blend a s + (1 - a) d = (0.34410, 0.15215, 0.51655) -> (158.5, 108.7, 190.3)
    // - Premultiplied s + (1 - a) d = (0.64602, 0.21859, 0.53310) -> (210.2, 128.8, 193.0)
    // - Add a s + d = (0.38629, 0.23788, 1.01655) -> (167.0, 133.9, 255)
    // - Multiply d (a s) + (1 - a) d = (0.06766, 0.09711, 0.51655) -> (73.6, 87.8, 190.3)
    // (bytes: round(255 (1.055 v^(1/2.4) - 0.055)), at most 255). Opaque,
    // and a mask the alpha passes, draw the pane itself: (204, 102, 51).
    let cases = [
        (AlphaMode::Blend, [158, 109, 190]),
        (AlphaMode::Premultiplied, [210, 129, 193]),
        (AlphaMode::Add, [167, 134, 255]),
        (AlphaMode::Multiply, [74, 88, 190]),
        (AlphaMode::Opaque, [204, 102, 51]),
        (AlphaMode::Mask(0.4), [204, 102, 51]),
    ];
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    let scene = PhongScene::from_ron(PANE_OVER_WALL).unwrap();
    let (_, camera) = crate::raster::spawn_with_camera(&mut r, &scene, WIDTH, HEIGHT);
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        for (alpha_mode, expected) in cases {
            set_pane(r.world_mut(), alpha_mode, 0.5);
            let (gpu, cpu) = crate::common::render_both(&mut r, camera, WIDTH, HEIGHT);
            for (name, frame) in [("GPU", &gpu), ("CPU", &cpu)] {
                let [r, g, b, _] = frame.pixel(WIDTH / 2, HEIGHT / 2);
                let close = [r, g, b]
                    .iter()
                    .zip(expected)
                    .all(|(&got, want)| got.abs_diff(want) <= 1);
                assert!(
                    close,
                    "{mode:?} {alpha_mode:?} {name}: ({r}, {g}, {b}), expected {expected:?}"
                );
            }
        }
        // A mask above the alpha: cut out, the wall shows (82, 115, 255).
        set_pane(r.world_mut(), AlphaMode::Mask(0.6), 0.5);
        let [r_, g, b, _] = r.render().expect("a frame").pixel(WIDTH / 2, HEIGHT / 2);
        assert_eq!(
            [r_, g, b],
            [82, 115, 255],
            "{mode:?}: the mask cuts the pane out"
        );
    }
}

/// Four overlapping lit boxes, one per blend mode, at different depths in
/// front of a lit opaque room corner, two lights.
const OVERLAPPING: &str = r#"(
    camera: (position: (1.5, 1.2, 7.0), target: (0.0, 0.3, 0.0), size: (320, 180)),
    lighting: (ambient: (0.1, 0.1, 0.1), color_space: Linear),
    materials: {
        "floor": (diffuse: (0.6, 0.55, 0.5), specular: (0.2, 0.2, 0.2), shininess: 10.0),
        "red": (diffuse: (0.9, 0.2, 0.1), specular: (0.8, 0.8, 0.8), shininess: 40.0),
        "green": (diffuse: (0.2, 0.8, 0.3), specular: (0.5, 0.5, 0.5), shininess: 20.0, emissive: (0.05, 0.1, 0.0)),
        "blue": (diffuse: (0.2, 0.3, 0.9), specular: (0.6, 0.6, 0.6), shininess: 60.0),
        "white": (diffuse: (0.9, 0.9, 0.8), specular: (0.3, 0.3, 0.3), shininess: 15.0),
    },
    objects: [
        (mesh: Plane(size: (12.0, 12.0)), material: "floor", transform: (translation: (0.0, -1.0, 0.0))),
        (mesh: Cube(size: (12.0, 6.0, 0.2)), material: "floor", transform: (translation: (0.0, 2.0, -3.0))),
        (mesh: Sphere(radius: 0.9), material: "red", transform: (translation: (-1.2, 0.0, -1.0))),
        (mesh: Cube(size: (1.6, 1.6, 1.6)), material: "green", transform: (translation: (0.3, 0.1, 0.2), rotation_degrees: (10.0, 30.0, 0.0))),
        (mesh: Torus(minor_radius: 0.25, major_radius: 0.8), material: "blue", transform: (translation: (1.3, 0.4, 1.3), rotation_degrees: (70.0, 0.0, 0.0))),
        (mesh: Cylinder(radius: 0.5, height: 2.0), material: "white", transform: (translation: (-0.2, 0.0, 2.4))),
    ],
    lights: [
        Point(position: (3.0, 4.0, 4.0), intensity: 1.2),
        Directional(direction: (-0.3, -1.0, -0.5), intensity: 0.5),
    ],
)"#;

#[test]
fn overlapping_transparent_objects_agree_on_the_gpu_and_the_cpu_in_every_mode() {
    let (width, height) = (320, 180);
    let Some(mut r) = crate::parity::renderer_of_size(width, height) else {
        return;
    };
    let scene = PhongScene::from_ron(OVERLAPPING).unwrap();
    let (_, camera) = crate::raster::spawn_with_camera(&mut r, &scene, width, height);
    let opaque = r.render().expect("a frame");
    // Each coloured object a blend mode of its own, alpha 0.6.
    let modes = [
        ("red", AlphaMode::Blend),
        ("green", AlphaMode::Premultiplied),
        ("blue", AlphaMode::Add),
        ("white", AlphaMode::Multiply),
    ];
    let world = r.world_mut();
    for (_, m) in world.resource_mut::<Assets<PhongMaterial>>().iter_mut() {
        let d = m.diffuse.to_srgba();
        let mode = match (d.red, d.green, d.blue) {
            (r, g, _) if r > 0.85 && g < 0.3 => Some(modes[0].1),
            (_, g, _) if g > 0.75 && d.red < 0.3 => Some(modes[1].1),
            (_, _, b) if b > 0.85 && d.red < 0.3 => Some(modes[2].1),
            (r, g, b) if r > 0.85 && g > 0.85 && b < 0.85 => Some(modes[3].1),
            _ => None,
        };
        if let Some(mode) = mode {
            m.alpha_mode = mode;
            m.diffuse = m.diffuse.with_alpha(0.6);
        }
    }
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        let (gpu, cpu) = crate::common::render_both(&mut r, camera, width, height);
        let c = crate::common::compare_and_save(&gpu, &cpu, "transparency", &format!("{mode:?}"));
        // Each blended layer is rounded to the target's 8-bit sRGB bytes
        // and read back by the next: the GPU's conversions there (lavapipe's)
        // are off the exact curve by up to a byte, which two or three
        // layers (and Multiply's product) make 2 or 3 on a few per cent of
        // the pixels behind the boxes; a wrong order or blend would be tens.
        assert!(c.within_one >= 0.99 && c.max <= 3, "{mode:?}: {c}");
        if mode == ShadingMode::Phong {
            let changed = gpu.compare(&opaque);
            assert!(changed.within_one < 0.9, "the blending shows: {changed}");
        }
    }
}
