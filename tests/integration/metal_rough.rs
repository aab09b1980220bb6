//! glTF's metallic-roughness texture read per texel: the reference's
//! arithmetic by hand, and two files made for these tests
//! (`assets/models/metal_rough/make_metal_rough.py`): a grid of metalness ×
//! roughness after Khronos's MetalRoughSpheres, whose spheres must follow
//! both axes, and four textured props as exporters write them
//! (`metallicFactor` 1, the texture's blue channel making leather, wood and
//! plastic non-metal), each drawn on the GPU against the CPU renderer, the
//! props also beside what Bevy's `StandardMaterial` makes of the same file.

use bevy::{core_pipeline::tonemapping::Tonemapping, prelude::*};
use bevy_phong::{
    LightingToggles, PhongMetallicRoughness,
    interop::{GltfScope, to_bevy::swap_to_standard},
    prelude::*,
    reference::{
        self,
        metallic_roughness::{MAX_SHININESS, MetallicRoughness, shininess_for_roughness},
    },
};
use bevy_phong_scanline::{headless::Frame, scanline::render, world_raster::scene_from_world};

use crate::{
    assert_close, assert_close3,
    gltf::{gltf_app, gltf_renderer, spawn_scene},
};

const GRID: &str = "models/metal_rough/MetalRoughGrid.gltf";
const PROPS: &str = "models/metal_rough/TexturedProps.gltf";

#[test]
fn a_texel_gives_the_reflectivities_worked_out_by_hand() {
    // Roughness r to n = 2 / r^4 - 2 in [1, 10 000]: r = 0.5: 2 / 0.0625 - 2
    // = 30; r = 0.25: 2 / 0.00390625 - 2 = 510; r = 1: 0, kept at 1; r = 0:
    // the maximum.
    assert_close(shininess_for_roughness(0.5), 30.0, 1e-4);
    assert_close(shininess_for_roughness(0.25), 510.0, 1e-2);
    assert_eq!(shininess_for_roughness(1.0), 1.0);
    assert_eq!(shininess_for_roughness(0.0), MAX_SHININESS);
    assert_eq!(shininess_for_roughness(f32::NAN), MAX_SHININESS);
    let parameters = MetallicRoughness {
        base_color: Vec3::new(0.8, 0.6, 0.2),
        metallic: 1.0,
        roughness: 1.0,
        dielectric_reflectance: Vec3::splat(0.04),
        ambient_factor: 0.5,
    };
    // The texel's metalness b = 0.25 and roughness g = 0.5: m = 0.25, n = 30;
    // the base texel (0.5, 1, 1) makes the metal's colour (0.4, 0.6, 0.2):
    // F0 = 0.04 + 0.25 (c - 0.04) = (0.13, 0.18, 0.08); K_S = F0 (30 + 8) / 8
    // = 4.75 F0 = (0.6175, 0.855, 0.38); K_D = 0.75 base = (0.6, 0.45, 0.15)
    // (without the base texel: the diffuse texture multiplies it later);
    // K_A = 0.5 K_D.
    let r = parameters.at_texel(Vec3::new(0.9, 0.5, 0.25), Vec3::new(0.5, 1.0, 1.0));
    assert_close(r.shininess, 30.0, 1e-4);
    assert_close3(r.specular, Vec3::new(0.6175, 0.855, 0.38), 1e-5);
    assert_close3(r.diffuse, Vec3::new(0.6, 0.45, 0.15), 1e-6);
    assert_close3(r.ambient, Vec3::new(0.3, 0.225, 0.075), 1e-6);
    // A full metal (b = 1): no diffuse, K_S the base colour times (n + 8) / 8
    // = 4.75, at most 1: (1, 1, 0.95).
    let metal = parameters.at_texel(Vec3::new(0.0, 0.5, 1.0), Vec3::ONE);
    assert_eq!(metal.diffuse, Vec3::ZERO);
    assert_close3(metal.specular, Vec3::new(1.0, 1.0, 0.95), 1e-6);
    // A factor that is not finite is glTF's default, with a warning.
    let mut s = reference::sanitize::Sanitizer::new();
    let odd = PhongMetallicRoughness {
        metallic: f32::NAN,
        roughness: 2.0,
        ..default()
    }
    .to_reference(&mut s);
    assert_eq!((odd.metallic, odd.roughness), (1.0, 1.0));
    assert_eq!(s.problems().len(), 1, "{:?}", s.problems());
}

/// The grid's lights: a sun from the upper left in front, a dim ambient.
fn light_the_grid(world: &mut World) {
    world.insert_resource(PhongGlobalLighting {
        ambient: Color::linear_rgb(0.05, 0.05, 0.05),
        ..default()
    });
    world.spawn((
        PhongDirectionalLight {
            intensity: 1.0,
            ..default()
        },
        Transform::default().looking_to(Vec3::new(0.5, -0.4, -1.0), Vec3::Y),
    ));
}

/// Where the grid is seen from: straight on from far away (70 units, so
/// that every sphere is seen from within 2.4° of the same direction and the
/// rows and columns compare as the same geometry), the 5 x 5 spheres (1
/// apart, radius 0.42) filling a square picture.
fn grid_view() -> Transform {
    Transform::from_xyz(0.0, 0.0, GRID_DISTANCE).looking_at(Vec3::ZERO, Vec3::Y)
}

const GRID_DISTANCE: f32 = 70.0;
/// Half the height the grid's picture spans at the grid: 2.9 units.
const GRID_HALF_HEIGHT: f32 = 2.9;

/// The grid's field of view: `GRID_HALF_HEIGHT` at `GRID_DISTANCE`.
fn grid_projection() -> PerspectiveProjection {
    PerspectiveProjection {
        fov: 2.0 * (GRID_HALF_HEIGHT / GRID_DISTANCE).atan(),
        ..default()
    }
}

const GRID_SIZE: u32 = 300;

/// The pixels inside sphere (row, column) of the grid as `grid_view` sees
/// it: its centre's projection, out to 0.8 of its projected radius.
fn sphere_pixels(row: usize, column: usize) -> Vec<(u32, u32)> {
    let scale = GRID_SIZE as f32 / 2.0 / GRID_HALF_HEIGHT;
    let centre = Vec2::new(column as f32 - 2.0, 2.0 - row as f32) * scale;
    let radius = 0.8 * 0.42 * scale;
    let mut pixels = Vec::new();
    for y in 0..GRID_SIZE {
        for x in 0..GRID_SIZE {
            let p = Vec2::new(
                x as f32 + 0.5 - GRID_SIZE as f32 / 2.0,
                GRID_SIZE as f32 / 2.0 - (y as f32 + 0.5),
            );
            if p.distance(centre) <= radius {
                pixels.push((x, y));
            }
        }
    }
    pixels
}

/// The CPU renderer's picture of the grid with only the terms `toggles`
/// lets through.
fn grid_picture(app: &mut App, camera: Entity, toggles: reference::Toggles) -> Frame {
    app.world_mut().insert_resource(LightingToggles(toggles));
    app.update();
    let scene = scene_from_world(app.world_mut(), camera, GRID_SIZE, GRID_SIZE).expect("a scene");
    Frame::from(render(&scene, 2))
}

#[test]
// Rows and columns index the grid's arrays together.
#[expect(clippy::needless_range_loop)]
fn the_grid_follows_metalness_down_and_roughness_across() {
    let mut app = gltf_app(GltfScope::All);
    spawn_scene(&mut app, GRID, ());
    light_the_grid(app.world_mut());
    let camera = app
        .world_mut()
        .spawn((
            Camera3d::default(),
            Projection::Perspective(grid_projection()),
            Tonemapping::None,
            grid_view(),
        ))
        .id();
    app.update();
    let only = |diffuse: bool, specular: bool| reference::Toggles {
        ambient: false,
        emissive: false,
        diffuse,
        specular,
        ..reference::Toggles::ALL_ON
    };
    let diffuse = grid_picture(&mut app, camera, only(true, false));
    let specular = grid_picture(&mut app, camera, only(false, true));
    let dir = std::env::temp_dir().join("bevy_phong_metal_rough");
    std::fs::create_dir_all(&dir).ok();
    diffuse.save_png(dir.join("grid_diffuse_cpu.png")).ok();
    specular.save_png(dir.join("grid_specular_cpu.png")).ok();
    let channels = |frame: &Frame, (x, y): (u32, u32)| {
        let p = frame.pixel(x, y);
        Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)
    };
    // The bytes decoded to linear light, where the equation is linear in K_D.
    let linear = |frame: &Frame, p: (u32, u32)| {
        (channels(frame, p) / 255.0).map(bevy::color::Srgba::gamma_function)
    };
    // Per sphere: the mean diffuse light (linear); the specular highlight's
    // size (pixels at least half its brightest) and its colour there.
    let mut mean_diffuse = [[Vec3::ZERO; 5]; 5];
    let mut highlight = [[0usize; 5]; 5];
    let mut highlight_color = [[Vec3::ZERO; 5]; 5];
    for row in 0..5 {
        for column in 0..5 {
            let pixels = sphere_pixels(row, column);
            let sum: Vec3 = pixels.iter().map(|&p| linear(&diffuse, p)).sum();
            mean_diffuse[row][column] = sum / pixels.len() as f32;
            let peak = pixels
                .iter()
                .map(|&p| channels(&specular, p).max_element())
                .fold(0.0, f32::max);
            let bright: Vec<_> = pixels
                .iter()
                .filter(|&&p| peak > 0.0 && channels(&specular, p).max_element() >= 0.5 * peak)
                .collect();
            highlight[row][column] = bright.len();
            highlight_color[row][column] = bright
                .iter()
                .map(|&&p| channels(&specular, p))
                .sum::<Vec3>()
                / bright.len().max(1) as f32;
        }
    }
    println!(
        "mean diffuse (linear) by row (metal 1 to 0) and column (rough 0 to 1): {mean_diffuse:?}"
    );
    println!("highlight sizes: {highlight:?}");
    println!("highlight colours: {highlight_color:?}");
    for column in 0..5 {
        // K_D = base (1 - m): none for the metals of the top row; below, the
        // same sphere's diffuse light over the non-metal's of the bottom row
        // is 1 - m, m the texel's blue byte over 255 (the rows' bytes 191,
        // 128, 64: 1 - m = 0.251, 0.498, 0.749), whatever the roughness.
        assert_eq!(
            mean_diffuse[0][column],
            Vec3::ZERO,
            "a metal has no diffuse light"
        );
        for (row, expected) in [(1, 64.0 / 255.0), (2, 127.0 / 255.0), (3, 191.0 / 255.0)] {
            let ratio = mean_diffuse[row][column].x / mean_diffuse[4][column].x;
            assert!(
                (ratio - expected).abs() < 0.02,
                "row {row}, column {column}: diffuse {ratio} of the non-metal's, not {expected}"
            );
        }
    }
    for row in 0..5 {
        // The highlight widens as the roughness grows (the smoothest one, n
        // = 10 000, may fall between pixels).
        assert!(
            highlight[row][0] <= highlight[row][1],
            "row {row}: {:?}",
            highlight[row]
        );
        for column in 2..5 {
            assert!(
                highlight[row][column] > highlight[row][column - 1],
                "row {row}: the highlight grows with the roughness: {:?}",
                highlight[row]
            );
        }
    }
    // The metal's highlight takes the base colour texture's gold (blue well
    // below red) where K_S = gold (n + 8) / 8 stays below 1: from roughness
    // 0.5 (n = 30; the sharper lobes' K_S is clamped to 1 in red and green);
    // the non-metal's is white (a 4 % F0 of every colour) at every roughness.
    for column in 2..5 {
        let metal = highlight_color[0][column];
        assert!(
            metal.z < 0.4 * metal.x,
            "column {column}: a gold highlight: {metal}"
        );
    }
    for column in 0..5 {
        let plastic = highlight_color[4][column];
        assert!(
            plastic.z > 0.9 * plastic.x,
            "column {column}: a white highlight: {plastic}"
        );
    }
}

#[test]
fn the_converted_grid_keeps_the_factors_and_the_texture() {
    let mut app = gltf_app(GltfScope::All);
    spawn_scene(&mut app, GRID, ());
    let world = app.world_mut();
    let handles: Vec<Handle<PhongMaterial>> = world
        .query::<&MeshMaterial3d<PhongMaterial>>()
        .iter(world)
        .map(|m| m.0.clone())
        .collect();
    assert_eq!(handles.len(), 25);
    let materials = world.resource::<Assets<PhongMaterial>>();
    let m = materials.get(&handles[0]).expect("loaded");
    let mr = m
        .metallic_roughness
        .as_ref()
        .expect("the texture is mapped");
    // glTF's defaults: metallic and roughness 1, a white base, 4 %.
    assert_eq!((mr.metallic, mr.roughness), (1.0, 1.0));
    assert_eq!(mr.base_color.to_linear(), LinearRgba::WHITE);
    assert_close3(
        Vec3::from_array(
            mr.dielectric_reflectance
                .to_linear()
                .to_f32_array_no_alpha(),
        ),
        Vec3::splat(0.04),
        1e-7,
    );
    // The material's own fields are the factors' (what colour-index mode
    // uses): m = 1, r = 1, so no diffuse, n = 1 and K_S = min(1 × 9 / 8, 1) = 1.
    assert_eq!(m.diffuse.to_linear(), LinearRgba::BLACK);
    assert_eq!(m.specular.to_linear(), LinearRgba::WHITE);
    assert_eq!(m.shininess, 1.0);
    assert!(m.diffuse_texture.is_some());
}

#[test]
fn the_grid_on_the_gpu_matches_the_cpu_renderer_in_every_mode() {
    let Some(mut r) = gltf_renderer(GRID_SIZE, GRID_SIZE) else {
        return;
    };
    spawn_scene(r.app_mut(), GRID, ());
    light_the_grid(r.world_mut());
    let camera = r.camera_bundle_with(grid_view(), grid_projection());
    let camera = r.world_mut().spawn(camera).id();
    for mode in ShadingMode::ALL {
        r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        let (gpu, cpu) = crate::common::render_both(&mut r, camera, GRID_SIZE, GRID_SIZE);
        crate::common::assert_gpu_matches_cpu(&gpu, &cpu, "metal_rough", &format!("grid_{mode:?}"));
    }
}

const PROPS_SIZE: (u32, u32) = (320, 160);

/// The props' lights: a sun from the upper left in front, a point light at
/// the right, a dim ambient.
fn light_the_props(world: &mut World) {
    world.insert_resource(PhongGlobalLighting {
        ambient: Color::linear_rgb(0.08, 0.08, 0.08),
        ..default()
    });
    world.spawn((
        PhongDirectionalLight {
            intensity: 0.9,
            ..default()
        },
        Transform::default().looking_to(Vec3::new(0.6, -0.8, -1.0), Vec3::Y),
    ));
    world.spawn((
        PhongPointLight {
            intensity: 4.0,
            attenuation: Attenuation::INVERSE_SQUARE,
            ..default()
        },
        Transform::from_xyz(2.5, 2.0, 2.5),
    ));
}

/// Each prop's pixels: around the projection of its middle (the props
/// stand 1.2 apart along x at about 0.45 up), a disc of 0.3 units.
fn prop_pixels(camera: &Camera, view: &GlobalTransform, at: Vec3) -> Vec<(u32, u32)> {
    let centre = camera.world_to_viewport(view, at).expect("in view");
    let edge = camera
        .world_to_viewport(view, at + 0.3 * Vec3::X)
        .expect("in view");
    let radius = centre.distance(edge);
    let (width, height) = PROPS_SIZE;
    let mut pixels = Vec::new();
    for y in 0..height {
        for x in 0..width {
            if Vec2::new(x as f32 + 0.5, y as f32 + 0.5).distance(centre) <= radius {
                pixels.push((x, y));
            }
        }
    }
    pixels
}

/// The mean colour of `pixels` in `frame`, bytes over 255.
fn mean_color(frame: &Frame, pixels: &[(u32, u32)]) -> Vec3 {
    let sum: Vec3 = pixels
        .iter()
        .map(|&(x, y)| {
            let p = frame.pixel(x, y);
            Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)
        })
        .sum();
    sum / (255.0 * pixels.len() as f32)
}

#[test]
fn the_props_keep_their_colours_on_the_gpu_the_cpu_and_beside_standard_material() {
    let (width, height) = PROPS_SIZE;
    let Some(mut r) = gltf_renderer(width, height) else {
        return;
    };
    spawn_scene(r.app_mut(), PROPS, ());
    light_the_props(r.world_mut());
    let camera = r.camera_bundle(
        Transform::from_xyz(0.0, 1.6, 5.0).looking_at(Vec3::new(0.0, 0.45, 0.0), Vec3::Y),
    );
    let camera = r.world_mut().spawn(camera).id();
    let (gpu, cpu) = crate::common::render_both(&mut r, camera, width, height);
    let c = crate::common::compare_and_save(&gpu, &cpu, "metal_rough", "props_phong");
    assert!(c.within_one >= 0.99, "the props, GPU against CPU: {c}");
    swap_to_standard(r.world_mut(), camera);
    let standard = r.render().expect("a frame");
    standard
        .save_png(std::env::temp_dir().join("bevy_phong_metal_rough/props_standard.png"))
        .ok();
    let world = r.world_mut();
    let (view, cam) = world
        .query::<(&GlobalTransform, &Camera)>()
        .get(world, camera)
        .expect("the camera");
    let props = [
        ("leather", Vec3::new(-1.8, 0.5, 0.0)),
        ("wood", Vec3::new(-0.6, 0.45, 0.0)),
        ("plastic", Vec3::new(0.6, 0.4, 0.0)),
        ("brass", Vec3::new(1.8, 0.5, 0.0)),
    ];
    for (name, at) in props {
        let pixels = prop_pixels(cam, view, at);
        let phong = mean_color(&gpu, &pixels);
        let bevy = mean_color(&standard, &pixels);
        let distance = phong.distance(bevy);
        println!("{name}: Phong {phong}, StandardMaterial {bevy}: {distance:.3} apart");
        // In its colours, not a white metal (which has red and blue alike):
        // red well above blue, as every base texture here has it (brown,
        // wood, red, brass).
        assert!(
            phong.x > 1.2 * phong.z,
            "{name}: {phong} is not in its colours"
        );
        // Near Bevy's picture: the dielectrics within 0.1; the brass within
        // 0.2, for Bevy's ambient light also reflects off a metal (its
        // specular part) where the Phong mapping's K_A = K_D = 0 reflects
        // none.
        let within = if name == "brass" { 0.2 } else { 0.1 };
        assert!(
            distance < within,
            "{name}: Phong {phong} against StandardMaterial {bevy}: {distance} apart"
        );
    }
}
