//! The debug views: their quantities worked out by hand, the GPU against the
//! reference on a quad (every view, the heat map against the light grid),
//! and the GPU against the CPU renderer in every shading mode.

use bevy::prelude::*;
use bevy_phong::{
    DebugView, PhongGatheredLights,
    prelude::*,
    reference::{
        self, Light, LightKind, Lighting, SurfaceMaterial, SurfacePoint, Toggles, Viewer,
        debug::{HEAT_MAP_FULL, debug_color, debug_sums, heat_map},
    },
    tools::gpu::LightGrid,
};
use bevy_phong_scanline::headless::Frame;

use crate::{assert_close, assert_close3};

const EPS: f32 = 1e-6;

fn up_at_origin() -> SurfacePoint {
    SurfacePoint {
        position: Vec3::ZERO,
        normal: Vec3::Y,
        front_facing: true,
    }
}

#[test]
fn the_views_sum_what_each_light_brings_by_hand() {
    // A sun 60 degrees from the normal: L = (sin 60, cos 60, 0), N.L = 0.5.
    let sun = Light {
        kind: LightKind::Directional,
        direction: -Vec3::new(60f32.to_radians().sin(), 0.5, 0.0),
        ..Default::default()
    };
    // A point light 2 above, kc = 1, kq = 0.25: att = 1 / (1 + 0.25 * 4) = 0.5,
    // N.L = 1.
    let bulb = Light {
        kind: LightKind::Point,
        position: Vec3::new(0.0, 2.0, 0.0),
        attenuation: Vec3::new(1.0, 0.0, 0.25),
        ..Default::default()
    };
    // The viewer straight above. Phong, n = 2: for the bulb R = N = V,
    // (V.R)^2 = 1; for the sun R = 2 (0.5) N - L = (-sin 60, 0.5, 0),
    // V.R = 0.5, (V.R)^2 = 0.25.
    let material = SurfaceMaterial {
        shininess: 2.0,
        ..Default::default()
    };
    let lighting = Lighting::default();
    let eye = Vec3::new(0.0, 5.0, 0.0);
    let (n, sums) = debug_sums(&material, &[sun, bulb], &lighting, &up_at_origin(), eye);
    assert_close3(n, Vec3::Y, EPS);
    assert_close(sums.n_dot_l, 1.5, 1e-5);
    // The bulb's 0.5 (a directional light has no attenuation).
    assert_close(sums.attenuation, 0.5, 1e-5);
    assert_close(sums.specular, 1.25, 1e-5);
    // The grey views clamp to 1; the normals view is 0.5 N + 0.5.
    let color = |view, lights: &[Light]| {
        debug_color(
            view,
            &material,
            lights,
            &lighting,
            &up_at_origin(),
            eye,
            3,
            |_, _| 1.0,
        )
    };
    assert_close3(color(DebugView::NDotL, &[sun, bulb]), Vec3::ONE, EPS);
    assert_close3(color(DebugView::NDotL, &[sun]), Vec3::splat(0.5), 1e-5);
    assert_close3(
        color(DebugView::Attenuation, &[bulb]),
        Vec3::splat(0.5),
        1e-5,
    );
    assert_close3(color(DebugView::Specular, &[sun]), Vec3::splat(0.25), 1e-5);
    assert_close3(
        color(DebugView::Normals, &[]),
        Vec3::new(0.5, 1.0, 0.5),
        EPS,
    );
    assert_close3(color(DebugView::LightCount, &[]), heat_map(3), EPS);

    // A light below the surface: it arrives (attenuation counts), but N.L
    // < 0 gives neither N.L nor a highlight.
    let below = Light {
        position: Vec3::new(0.0, -2.0, 0.0),
        ..bulb
    };
    let (_, sums) = debug_sums(&material, &[below], &lighting, &up_at_origin(), eye);
    assert_close(sums.n_dot_l, 0.0, EPS);
    assert_close(sums.specular, 0.0, EPS);
    assert_close(sums.attenuation, 0.5, 1e-5);
    // A light type switched off is left out; a light beyond its range too.
    let mut toggles = Toggles::ALL_ON;
    toggles.directional = false;
    let only_points = Lighting {
        toggles,
        ..Default::default()
    };
    let far = Light { range: 1.0, ..bulb };
    let (_, sums) = debug_sums(&material, &[sun, far], &only_points, &up_at_origin(), eye);
    assert_eq!(sums, Default::default());
    // Under two-sided lighting a back face shows the reversed normal.
    let two_sided = Lighting {
        two_sided: true,
        ..Default::default()
    };
    let back = SurfacePoint {
        front_facing: false,
        ..up_at_origin()
    };
    let (n, _) = debug_sums(&material, &[], &two_sided, &back, Viewer::At(-eye));
    assert_close3(n, -Vec3::Y, EPS);
}

#[test]
fn the_heat_map_runs_from_blue_through_green_to_red() {
    assert_eq!(heat_map(0), Vec3::ZERO);
    // t = 1/16: (1/16, 1/8, 15/16).
    assert_close3(heat_map(1), Vec3::new(0.0625, 0.125, 0.9375), EPS);
    // t = 1/2: (0.5, 1, 0.5).
    assert_close3(heat_map(HEAT_MAP_FULL / 2), Vec3::new(0.5, 1.0, 0.5), EPS);
    assert_close3(heat_map(HEAT_MAP_FULL), Vec3::X, EPS);
    assert_close3(heat_map(10 * HEAT_MAP_FULL), Vec3::X, EPS);
}

#[test]
fn the_view_key_cycles_through_every_view_and_back() {
    let mut view = DebugView::Off;
    let mut seen = vec![view];
    for _ in 0..DebugView::ALL.len() {
        view = view.next();
        seen.push(view);
    }
    assert_eq!(&seen[..7], &DebugView::ALL);
    assert_eq!(seen[7], DebugView::Off);
}

/// A floor quad seen from above, lit by a bulb and a desk lamp: attenuated,
/// but bright enough that their reach (hundreds of units) covers every
/// pixel, so the GPU's sums are the reference's.
fn floor_scene(
    r: &mut bevy_phong_scanline::headless::HeadlessRenderer,
    view: DebugView,
    lamps: bool,
) -> Entity {
    let world = r.world_mut();
    world.insert_resource(PhongShading {
        debug_view: view,
        ..default()
    });
    world.insert_resource(PhongGlobalLighting::default());
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(Plane3d::default().mesh().size(200.0, 200.0));
    let material = world
        .resource_mut::<Assets<PhongMaterial>>()
        .add(PhongMaterial {
            shininess: 8.0,
            ..default()
        });
    world.spawn((DebugCase, Mesh3d(mesh), MeshMaterial3d(material)));
    if lamps {
        spawn_lamps(world);
    }
    let camera = r.camera_bundle(
        Transform::from_xyz(0.0, 3.0, 4.0).looking_at(Vec3::new(0.0, 0.0, -1.0), Vec3::Y),
    );
    r.world_mut().spawn((DebugCase, camera)).id()
}

fn spawn_lamps(world: &mut World) {
    // A low sun (N.L = 0.29): it counts in N.L and the specular factor, not
    // in the attenuation view.
    world.spawn((
        DebugCase,
        PhongDirectionalLight::default(),
        Transform::default().looking_to(Vec3::new(1.0, -0.3, 0.0), Vec3::Y),
    ));
    world.spawn((
        DebugCase,
        PhongPointLight {
            attenuation: Attenuation::new(1.0, 0.2, 0.1),
            ..default()
        },
        Transform::from_xyz(-1.0, 1.5, -0.5),
    ));
    world.spawn((
        DebugCase,
        PhongSpotLight {
            attenuation: Attenuation::new(1.0, 0.1, 0.05),
            exponent: 2.0,
            cutoff_angle: 25f32.to_radians(),
            ..default()
        },
        Transform::from_xyz(0.5, 2.0, -1.0).looking_to(Vec3::new(-0.2, -1.0, 0.1), Vec3::X),
    ));
}

#[derive(Component)]
struct DebugCase;

fn clear(r: &mut bevy_phong_scanline::headless::HeadlessRenderer) {
    let world = r.world_mut();
    let stale: Vec<Entity> = world
        .query_filtered::<Entity, With<DebugCase>>()
        .iter(world)
        .collect();
    for e in stale {
        world.despawn(e);
    }
}

#[test]
fn every_view_on_the_gpu_is_the_reference_within_one_step() {
    let Some(mut r) = crate::parity::renderer() else {
        return;
    };
    let eye = crate::parity::Eye {
        position: Vec3::new(0.0, 3.0, 4.0),
        target: Vec3::new(0.0, 0.0, -1.0),
    };
    for view in DebugView::ALL.into_iter().skip(1) {
        clear(&mut r);
        floor_scene(&mut r, view, true);
        let frame: Frame = r.render().expect("a frame");
        let world = r.world_mut();
        let gathered = world.resource::<PhongGatheredLights>().clone();
        let mut grid = LightGrid::default();
        gathered.build_grid(&mut grid, &mut Vec::new());
        let material = PhongMaterial {
            shininess: 8.0,
            ..default()
        }
        .to_reference(PhongColorSpace::Linear, &mut Default::default());
        let mut max = 0;
        let mut pixels = 0;
        let mut values = std::collections::BTreeSet::new();
        for y in 0..frame.height {
            for x in 0..frame.width {
                let Some(hit) = crate::parity::floor_hit(&eye, x, y) else {
                    continue;
                };
                let point = SurfacePoint {
                    position: hit,
                    normal: Vec3::Y,
                    front_facing: true,
                };
                let expected = debug_color(
                    view,
                    &material,
                    gathered.lights(),
                    gathered.lighting(),
                    &point,
                    eye.position,
                    grid.lights_at(hit).len(),
                    |_, _| 1.0,
                );
                let seen = frame.pixel(x, y);
                for c in 0..3 {
                    let want = reference::output_byte(expected[c], true);
                    max = max.max(want.abs_diff(seen[c]));
                }
                values.insert(seen[1]);
                pixels += 1;
            }
        }
        println!(
            "{view:?}: {pixels} pixels, {} values, largest error {max}/255",
            values.len()
        );
        assert!(pixels > (frame.width * frame.height / 2) as usize);
        // The grey views are pictures, not one flat value (the normal of
        // the floor is one value, and without bulbs so is the light count).
        if matches!(
            view,
            DebugView::NDotL | DebugView::Attenuation | DebugView::Specular
        ) {
            assert!(values.len() > 20, "{view:?}: {} values", values.len());
        }
        assert!(max <= 1, "{view:?}: off by {max}/255");
    }
}

#[test]
fn the_heat_map_shows_the_light_grid_s_lists() {
    // 64 bulbs of range 0.9 over the floor: the grid lists a few per cell,
    // different from cell to cell; the GPU's heat map must show exactly the
    // number the grid lists at each pixel.
    let Some(mut r) = crate::parity::renderer() else {
        return;
    };
    clear(&mut r);
    floor_scene(&mut r, DebugView::LightCount, false);
    let world = r.world_mut();
    for i in 0..64 {
        let (x, z) = ((i % 8) as f32 - 3.5, (i / 8) as f32 - 5.0);
        world.spawn((
            DebugCase,
            PhongPointLight {
                range: Some(0.9),
                ..default()
            },
            Transform::from_xyz(x * 0.7, 0.3, z * 0.7),
        ));
    }
    let frame: Frame = r.render().expect("a frame");
    let gathered = r.world_mut().resource::<PhongGatheredLights>().clone();
    let mut grid = LightGrid::default();
    gathered.build_grid(&mut grid, &mut Vec::new());
    let eye = crate::parity::Eye {
        position: Vec3::new(0.0, 3.0, 4.0),
        target: Vec3::new(0.0, 0.0, -1.0),
    };
    let mut counts = std::collections::BTreeSet::new();
    let (mut max, mut pixels, mut on_cell_edges) = (0, 0, 0);
    for y in 0..frame.height {
        for x in 0..frame.width {
            let Some(hit) = crate::parity::floor_hit(&eye, x, y) else {
                continue;
            };
            // A pixel whose point lies on a cell's border can fall in either
            // cell in f32.
            let cell = (hit - grid.origin) * grid.inverse_cell_size;
            if (cell - cell.round()).abs().min_element() < 1e-3 {
                on_cell_edges += 1;
                continue;
            }
            let walked = grid.lights_at(hit).len();
            counts.insert(walked);
            let expected = heat_map(walked);
            let seen = frame.pixel(x, y);
            for c in 0..3 {
                max = max.max(reference::output_byte(expected[c], true).abs_diff(seen[c]));
            }
            pixels += 1;
        }
    }
    println!(
        "heat map: {pixels} pixels ({on_cell_edges} on cell edges left out), counts {counts:?}, largest error {max}/255"
    );
    assert!(counts.len() >= 3, "the counts vary: {counts:?}");
    assert!(max <= 1, "the heat map is off by {max}/255");
}

#[test]
fn the_gpu_and_the_cpu_renderer_agree_on_every_view_and_mode() {
    // The exercise scenes' lights are unattenuated, so the GPU walks them
    // everywhere: every view but the light count (which the CPU renderer
    // counts as all lights) matches, per vertex in Gouraud shading too.
    let Some(mut r) = crate::parity::renderer_of_size(160, 90) else {
        return;
    };
    let mut worst = 1.0f64;
    for (name, text) in crate::exercises::EXERCISES {
        for view in [
            DebugView::Normals,
            DebugView::NDotL,
            DebugView::Attenuation,
            DebugView::Specular,
        ] {
            for mode in ShadingMode::ALL {
                let mut scene = PhongScene::from_ron(text).expect("a valid scene");
                scene.shading.override_mode = Some(mode);
                scene.shading.debug_view = view;
                let (gpu, cpu) = crate::raster::both_of(&mut r, &scene, 160, 90);
                let c = gpu.compare(&cpu);
                worst = worst.min(c.within_one);
                assert!(c.within_one >= 0.999, "{name}, {view:?}, {mode:?}: {c}");
            }
        }
    }
    println!(
        "every exercise, view and mode: at worst {:.3} % within 1/255",
        100.0 * worst
    );
}
