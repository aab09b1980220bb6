//! Shadows: the exact visibility by ray casting (worked out by hand and
//! against a brute-force search), the shadow slots of the vertex-lighting
//! modes, and what the GPU's shadow maps give against the CPU renderer's
//! shadow rays.

use bevy::math::Vec3;
use bevy_phong::reference::{
    Light, LightKind, Lighting, ShadedTerms, SurfaceMaterial, SurfacePoint, Toggles, Viewer,
    shade_terms,
    visibility::{
        OccluderId, Occluders, SHADOW_RAY_OFFSET, ShadowRay, SlotFactors, VERTEX_SHADOW_SLOTS,
        shadowed_lights, slot_factors, slot_terms, vertex_shadow_slots, without_slot_direct_terms,
    },
};

use crate::{assert_close, assert_close3};

/// The square `[-1, 1]²` in the plane `z = 0`, as two triangles of object 7.
fn square() -> Occluders {
    let (a, b, c, d) = (
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    );
    Occluders::new([
        (
            [a, b, c],
            OccluderId {
                object: 7,
                triangle: 0,
            },
        ),
        (
            [a, c, d],
            OccluderId {
                object: 7,
                triangle: 1,
            },
        ),
    ])
}

fn bulb_at(position: Vec3) -> Light {
    Light {
        position,
        shadows: true,
        ..Default::default()
    }
}

#[test]
fn a_square_shadows_what_is_behind_it_from_a_bulb() {
    let occluders = square();
    let bulb = bulb_at(Vec3::new(0.0, 0.0, 5.0));
    // (0, 0, -2): the segment to the bulb crosses z = 0 at (0, 0, 0), inside
    // the square. The ray starts SHADOW_RAY_OFFSET off the point along the
    // normal, on the bulb's side (+z): the square is 2 - 0.001 away.
    match occluders.visibility(&bulb, Vec3::new(0.0, 0.0, -2.0), Vec3::Z) {
        ShadowRay::Shadowed { occluder, distance } => {
            assert_eq!(occluder.object, 7);
            assert_close(distance, 2.0 - SHADOW_RAY_OFFSET, 1e-5);
        }
        ShadowRay::Lit => panic!("behind the square is in its shadow"),
    }
    // (3, 0, -2): the segment reaches z = 0 at t = 2/7 of the way, where
    // x = 3 - 3 (2/7) = 15/7 = 2.14 > 1: past the square's edge, lit.
    assert_eq!(
        occluders.visibility(&bulb, Vec3::new(3.0, 0.0, -2.0), Vec3::Z),
        ShadowRay::Lit
    );
    // (0.9, 0, -0.1): crosses z = 0 at t = 0.1/5.1, x = 0.9 (1 - 1/51) =
    // 0.882 < 1: shadowed, just inside the edge.
    assert!(matches!(
        occluders.visibility(&bulb, Vec3::new(0.9, 0.0, -0.1), Vec3::Z),
        ShadowRay::Shadowed { .. }
    ));
    // In front of the square, between it and the bulb: lit.
    assert_eq!(
        occluders.visibility(&bulb, Vec3::new(0.0, 0.0, 1.0), Vec3::Z),
        ShadowRay::Lit
    );
    // On the square itself, facing the bulb: the offset keeps its own face
    // from shadowing it (either orientation of the normal).
    for normal in [Vec3::Z, Vec3::NEG_Z] {
        assert_eq!(
            occluders.visibility(&bulb, Vec3::new(0.2, 0.3, 0.0), normal),
            ShadowRay::Lit
        );
    }
    // Beyond the bulb the segment ends at the bulb: a point above the bulb
    // (z = 6) is lit though the square lies below both.
    assert_eq!(
        occluders.visibility(&bulb, Vec3::new(0.0, 0.0, 6.0), Vec3::Z),
        ShadowRay::Lit
    );
}

#[test]
fn a_square_shadows_a_directional_light_along_its_direction() {
    let occluders = square();
    // Shining down -z: the ray from a point goes up +z, to infinity.
    let sun = Light {
        kind: LightKind::Directional,
        direction: Vec3::NEG_Z,
        shadows: true,
        ..Default::default()
    };
    assert!(matches!(
        occluders.visibility(&sun, Vec3::new(0.5, 0.5, -100.0), Vec3::Z),
        ShadowRay::Shadowed { .. }
    ));
    assert_eq!(
        occluders.visibility(&sun, Vec3::new(1.5, 0.0, -1.0), Vec3::Z),
        ShadowRay::Lit
    );
    // Slanted, (1, 0, -1)/√2: from (1.5, 0, -1) the ray goes along
    // (-1, 0, 1)/√2 and reaches z = 0 at x = 0.5: shadowed.
    let slanted = Light {
        direction: Vec3::new(1.0, 0.0, -1.0).normalize(),
        ..sun
    };
    assert!(matches!(
        occluders.visibility(&slanted, Vec3::new(1.5, 0.0, -1.0), Vec3::Z),
        ShadowRay::Shadowed { .. }
    ));
}

/// A small deterministic generator (64-bit LCG), for reproducible scenes.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    fn point(&mut self, scale: f32) -> Vec3 {
        Vec3::new(self.next(), self.next(), self.next()) * 2.0 * scale - Vec3::splat(scale)
    }
}

/// The nearest hit by testing every triangle (Möller–Trumbore written out
/// again here, independently of the hierarchy).
fn brute_force(triangles: &[[Vec3; 3]], origin: Vec3, direction: Vec3) -> Option<(f32, usize)> {
    let mut best: Option<(f32, usize)> = None;
    for (i, t) in triangles.iter().enumerate() {
        let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
        let p = direction.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-12 {
            continue;
        }
        let s = origin - t[0];
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = direction.dot(q) / det;
        let hit = e2.dot(q) / det;
        if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && hit > 0.0 && best.is_none_or(|(b, _)| hit < b) {
            best = Some((hit, i));
        }
    }
    best
}

#[test]
fn the_hierarchy_finds_the_nearest_triangle_a_brute_force_search_finds() {
    let mut rng = Lcg(0x5eed);
    // 2000 small triangles scattered in a box of side 20.
    let triangles: Vec<[Vec3; 3]> = (0..2000)
        .map(|_| {
            let centre = rng.point(10.0);
            [
                centre + rng.point(0.6),
                centre + rng.point(0.6),
                centre + rng.point(0.6),
            ]
        })
        .collect();
    let occluders = Occluders::new(triangles.iter().enumerate().map(|(i, t)| {
        (
            *t,
            OccluderId {
                object: 0,
                triangle: i as u32,
            },
        )
    }));
    assert_eq!(occluders.len(), 2000);
    let (mut hits, mut misses) = (0, 0);
    for _ in 0..3000 {
        let origin = rng.point(12.0);
        let direction = rng.point(1.0);
        let expected = brute_force(&triangles, origin, direction);
        let found = occluders.nearest_hit(origin, direction, f32::INFINITY);
        match (expected, found) {
            (None, None) => misses += 1,
            (Some((t, i)), Some((found_t, id))) => {
                assert_close(found_t, t, 1e-4 * t.max(1.0));
                // The same triangle, unless two are hit at the same distance.
                if id.triangle as usize != i {
                    assert_close(found_t, t, 1e-6 * t.max(1.0));
                }
                hits += 1;
            }
            (e, f) => panic!("from {origin} along {direction}: expected {e:?}, found {f:?}"),
        }
    }
    // Both cases are exercised.
    assert!(hits > 300 && misses > 300, "{hits} hits, {misses} misses");
}

#[test]
fn shadowed_lights_scale_only_the_direct_terms() {
    let lights = [
        Light {
            ambient: Vec3::splat(0.2),
            diffuse: Vec3::new(0.8, 0.6, 0.4),
            specular: Vec3::ONE,
            shadows: true,
            ..Default::default()
        },
        // No shadows: untouched whatever the visibility says.
        Light {
            diffuse: Vec3::splat(0.5),
            ..Default::default()
        },
    ];
    let mut out = Vec::new();
    shadowed_lights(&lights, &Toggles::ALL_ON, |_, _| 0.25, &mut out);
    // 0.25 (0.8, 0.6, 0.4) = (0.2, 0.15, 0.1); specular 0.25; ambient kept.
    assert_close3(out[0].diffuse, Vec3::new(0.2, 0.15, 0.1), 1e-6);
    assert_close3(out[0].specular, Vec3::splat(0.25), 1e-6);
    assert_close3(out[0].ambient, Vec3::splat(0.2), 0.0);
    assert_eq!(out[1], lights[1]);
    // With the shadow toggle off, nothing changes.
    let off = Toggles {
        shadows: false,
        ..Toggles::ALL_ON
    };
    shadowed_lights(&lights, &off, |_, _| 0.0, &mut out);
    assert_eq!(out, lights);
}

#[test]
fn a_vertex_sends_the_slots_factors_apart() {
    // A white material lit by a bulb straight above (0, 2, 0) at a point
    // with normal +Y at the origin, seen from (0, 0, 2): L = +Y, N.L = 1,
    // attenuation 1 / (1 + 0.5 * 2) = 0.5.
    let material = SurfaceMaterial {
        ambient: Vec3::splat(0.5),
        diffuse: Vec3::splat(0.8),
        specular: Vec3::splat(0.6),
        shininess: 1.0,
        ..Default::default()
    };
    let bulb = Light {
        position: Vec3::new(0.0, 2.0, 0.0),
        attenuation: Vec3::new(1.0, 0.5, 0.0),
        ambient: Vec3::splat(0.1),
        diffuse: Vec3::splat(1.0),
        specular: Vec3::splat(1.0),
        shadows: true,
        ..Default::default()
    };
    let lights = [bulb];
    let lighting = Lighting {
        toggles: Toggles::ALL_ON,
        ..Default::default()
    };
    let point = SurfacePoint {
        position: Vec3::ZERO,
        normal: Vec3::Y,
        front_facing: true,
    };
    let eye = Viewer::At(Vec3::new(0.0, 0.0, 2.0));
    let slots = vertex_shadow_slots(&lights);
    assert_eq!(slots, [0]);
    let factors = slot_factors(&material, &lights, &lighting, &slots, &point, eye);
    // Diffuse factor N.L att = 1 x 0.5. V = (0, 0, 1), R = 2 (N.L) N - L =
    // (0, 1, 0): V.R = 0, so (V.R)^1 = 0.
    assert_close(factors.diffuse[0], 0.5, 1e-6);
    assert_close(factors.specular[0], 0.0, 1e-6);
    // The base has the light's ambient (0.1 x 0.5 = 0.05, times K_A = 0.5:
    // 0.025) and no direct term.
    let base = shade_terms(
        &material,
        &without_slot_direct_terms(&lights, &slots),
        &lighting,
        &point,
        eye,
    );
    assert_close3(base.ambient_diffuse, Vec3::splat(0.025), 1e-6);
    // The pixel: K_D I_d f_d S = 0.8 x 1 x 0.5 x S; with S = 1 the base plus
    // the slot is the whole equation, 0.025 + 0.4 = 0.425.
    let lit = slot_terms(
        &material,
        &lights,
        &Toggles::ALL_ON,
        &slots,
        &factors,
        [1.0; VERTEX_SHADOW_SLOTS],
    );
    assert_close3(lit.ambient_diffuse, Vec3::splat(0.4), 1e-6);
    let whole = shade_terms(&material, &lights, &lighting, &point, eye);
    assert_close3(
        base.ambient_diffuse + lit.ambient_diffuse,
        whole.ambient_diffuse,
        1e-6,
    );
    // In shadow (S = 0) only the base is left; half lit, half the slot.
    let dark = slot_terms(
        &material,
        &lights,
        &Toggles::ALL_ON,
        &slots,
        &factors,
        [0.0; VERTEX_SHADOW_SLOTS],
    );
    assert_eq!(dark, ShadedTerms::default());
    let half = slot_terms(
        &material,
        &lights,
        &Toggles::ALL_ON,
        &slots,
        &factors,
        [0.5; VERTEX_SHADOW_SLOTS],
    );
    assert_close3(half.ambient_diffuse, Vec3::splat(0.2), 1e-6);
    // The diffuse toggle off: no diffuse slot term.
    let no_diffuse = Toggles {
        diffuse: false,
        ..Toggles::ALL_ON
    };
    let off = slot_terms(&material, &lights, &no_diffuse, &slots, &factors, [1.0; 4]);
    assert_eq!(off.ambient_diffuse, Vec3::ZERO);
}

#[test]
fn only_the_first_casters_get_slots() {
    let caster = Light {
        shadows: true,
        ..Default::default()
    };
    let plain = Light::default();
    let lights = [plain, caster, caster, plain, caster, caster, caster];
    // Casters at 1, 2, 4, 5, 6: the first four have slots.
    assert_eq!(vertex_shadow_slots(&lights), [1, 2, 4, 5]);
    let factors = SlotFactors::default();
    assert_eq!(factors.diffuse.len(), VERTEX_SHADOW_SLOTS);
}

mod gpu {
    //! The GPU's shadow maps against the CPU renderer's shadow rays, on the
    //! committed shadow scenes and the room, in every mode.

    use bevy::prelude::*;
    use bevy_phong::{DebugView, ShadingMode, scene::PhongScene};
    use bevy_phong_scanline::headless::Frame;

    use crate::raster::{both_of, both_of_after};

    const WIDTH: u32 = 320;
    const HEIGHT: u32 = 180;

    /// Pixels within this many (in x or y) of a shadow edge of the
    /// reference are left out of the comparison: there a shadow map's texels
    /// and filter decide, not the geometry.
    const EDGE_BAND: i64 = 2;

    /// What one scene in one mode gives.
    struct Report {
        /// The share of the pixels within the band around the reference's
        /// shadow edges.
        band: f64,
        /// The share of the pixels outside the band within 1/255.
        within_one: f64,
        /// Pixels outside the band that one side has in shadow and the
        /// other lit (the visibility views differ by more than half):
        /// acne, peter-panning, light leaks.
        flipped: usize,
    }

    impl Report {
        /// Prints what `case` gave, and adds it to `failures` unless at
        /// least 99 % of the pixels outside the band are within 1/255 and
        /// none is shadowed on one side and lit on the other.
        fn check(&self, case: &str, failures: &mut Vec<String>) {
            let line = format!(
                "{case}: {:.2} % of the pixels in the band around the reference's shadow \
                 edges; outside it {:.3} % within 1/255, {} pixels shadowed on one side and \
                 lit on the other",
                100.0 * self.band,
                100.0 * self.within_one,
                self.flipped
            );
            println!("{line}");
            if self.within_one < 0.99 || self.flipped > 0 {
                failures.push(line);
            }
        }
    }

    /// The grey level of a visibility view's pixel.
    fn grey(frame: &Frame, x: u32, y: u32) -> i32 {
        frame.pixel(x, y)[1] as i32
    }

    /// Which pixels lie within [`EDGE_BAND`] of a pixel whose visibility
    /// differs from a neighbour's (by more than 2 steps) in `visibility`.
    fn edge_band(visibility: &Frame) -> Vec<bool> {
        let (w, h) = (visibility.width as i64, visibility.height as i64);
        let at = |x: i64, y: i64| (y * w + x) as usize;
        // Both pixels of each pair of neighbours that differ.
        let mut edge = vec![false; (w * h) as usize];
        for y in 0..h {
            for x in 0..w {
                let here = grey(visibility, x as u32, y as u32);
                for (nx, ny) in [(x + 1, y), (x, y + 1)] {
                    if nx < w && ny < h && (grey(visibility, nx as u32, ny as u32) - here).abs() > 2
                    {
                        edge[at(x, y)] = true;
                        edge[at(nx, ny)] = true;
                    }
                }
            }
        }
        let mut band = vec![false; (w * h) as usize];
        for y in 0..h {
            for x in 0..w {
                if !edge[at(x, y)] {
                    continue;
                }
                for by in (y - EDGE_BAND).max(0)..=(y + EDGE_BAND).min(h - 1) {
                    for bx in (x - EDGE_BAND).max(0)..=(x + EDGE_BAND).min(w - 1) {
                        band[at(bx, by)] = true;
                    }
                }
            }
        }
        band
    }

    /// Renders `text` in `mode` with shadows on the GPU and the CPU, the
    /// picture and the visibility view, and compares them outside the band;
    /// `between` (if any) changes the world after a first frame of each.
    fn compare(
        name: &str,
        text: &str,
        mode: ShadingMode,
        between: Option<fn(&mut World)>,
    ) -> Option<Report> {
        let mut r = crate::parity::renderer_of_size(WIDTH, HEIGHT)?;
        let scene = PhongScene::from_ron(text).expect("a committed scene is valid");
        let [(gpu, cpu), (gpu_s, cpu_s)] = [DebugView::Off, DebugView::Visibility]
            .map(|view| scene_in_mode(&mut r, &scene, mode, view, between));
        let dir = std::env::temp_dir().join("bevy_phong_shadows");
        std::fs::create_dir_all(&dir).ok();
        let label = format!("{name}_{}", mode.label().to_lowercase());
        gpu.save_png(dir.join(format!("{label}_gpu.png"))).ok();
        cpu.save_png(dir.join(format!("{label}_cpu.png"))).ok();
        gpu_s.save_png(dir.join(format!("{label}_gpu_s.png"))).ok();
        gpu.compare(&cpu)
            .heat_map
            .save_png(dir.join(format!("{label}_diff.png")))
            .ok();
        cpu_s.save_png(dir.join(format!("{label}_cpu_s.png"))).ok();
        let band = edge_band(&cpu_s);
        let (mut outside, mut within, mut flipped) = (0usize, 0usize, 0usize);
        for y in 0..HEIGHT {
            for x in 0..WIDTH {
                if band[(y * WIDTH + x) as usize] {
                    continue;
                }
                outside += 1;
                let (a, b) = (gpu.pixel(x, y), cpu.pixel(x, y));
                if (0..3).all(|c| a[c].abs_diff(b[c]) <= 1) {
                    within += 1;
                }
                if (grey(&gpu_s, x, y) - grey(&cpu_s, x, y)).abs() > 127 {
                    flipped += 1;
                }
            }
        }
        let total = (WIDTH * HEIGHT) as f64;
        Some(Report {
            band: (total - outside as f64) / total,
            within_one: within as f64 / outside.max(1) as f64,
            flipped,
        })
    }

    /// One frame of `scene` in `mode` showing `view`, on both renderers.
    fn scene_in_mode(
        r: &mut bevy_phong_scanline::headless::HeadlessRenderer,
        scene: &PhongScene,
        mode: ShadingMode,
        view: DebugView,
        between: Option<fn(&mut World)>,
    ) -> (Frame, Frame) {
        let mut scene = scene.clone();
        scene.shading.override_mode = Some(mode);
        scene.shading.debug_view = view;
        both_of_after(r, &scene, WIDTH, HEIGHT, between)
    }

    /// The shadow scenes and the room.
    const SCENES: [(&str, &str); 5] = [
        (
            "point",
            include_str!("../../assets/scenes/shadows/point.phong.ron"),
        ),
        (
            "spot",
            include_str!("../../assets/scenes/shadows/spot.phong.ron"),
        ),
        (
            "directional",
            include_str!("../../assets/scenes/shadows/directional.phong.ron"),
        ),
        (
            "cutout",
            include_str!("../../assets/scenes/shadows/cutout.phong.ron"),
        ),
        ("room", include_str!("../../assets/scenes/room.phong.ron")),
    ];

    #[test]
    fn shadow_maps_agree_with_shadow_rays_in_every_mode() {
        let mut failures = Vec::new();
        for (name, text) in SCENES {
            for mode in ShadingMode::ALL {
                let Some(report) = compare(name, text, mode, None) else {
                    return;
                };
                report.check(&format!("{name}, {}", mode.label()), &mut failures);
            }
        }
        assert!(failures.is_empty(), "{failures:#?}");
    }

    #[test]
    fn a_bevy_sun_shining_the_same_way_leaves_the_phong_sun_its_own_maps() {
        // The directional scene's sun casts through its stand-in. Beside it,
        // an app's own Bevy `DirectionalLight` with shadows, 0.3° off the
        // sun's direction (cos 0.3° = 0.999986, over the 0.9999 within which
        // the shader once took two lights for one), with one cascade that
        // ends 0.05 units in front of the camera: its map covers none of the
        // scene, and a fragment that sampled it would be lit everywhere
        // (past the last cascade `fetch_directional_shadow` gives 1). It is
        // spawned after a first frame, once the stand-in is in the render
        // world, so that Bevy lists it first (among lights with shadows
        // Bevy sorts by entity, and of two render entities the later comes
        // first: `Entity::to_bits` holds the index inverted): the direction
        // match took it then (tried). It lights no Phong material (those
        // read the Phong lights), so the picture must still be the sun's,
        // shadows and all: GPU = CPU.
        #[derive(Component)]
        struct AppSun;
        fn own_sun(world: &mut World) {
            use bevy::light::{CascadeShadowConfigBuilder, DirectionalLight};
            let old: Vec<Entity> = world
                .query_filtered::<Entity, With<AppSun>>()
                .iter(world)
                .collect();
            for entity in old {
                world.despawn(entity);
            }
            let sun = Vec3::new(-0.5, -1.0, -0.35).normalize();
            let axis = sun.any_orthonormal_vector();
            let direction = Quat::from_axis_angle(axis, 0.3_f32.to_radians()) * sun;
            assert!(direction.dot(sun) > 0.9999 && direction.dot(sun) < 0.99999);
            world.spawn((
                AppSun,
                DirectionalLight {
                    shadow_maps_enabled: true,
                    illuminance: 10_000.0,
                    ..default()
                },
                Transform::default().looking_to(direction, Vec3::Y),
                CascadeShadowConfigBuilder {
                    num_cascades: 1,
                    minimum_distance: 0.01,
                    maximum_distance: 0.05,
                    first_cascade_far_bound: 0.05,
                    overlap_proportion: 0.2,
                }
                .build(),
            ));
        }
        let mut failures = Vec::new();
        for mode in [ShadingMode::Phong, ShadingMode::Gouraud] {
            let Some(report) = compare("beside_own_sun", SCENES[2].1, mode, Some(own_sun)) else {
                return;
            };
            report.check(
                &format!("beside an app's sun, {}", mode.label()),
                &mut failures,
            );
        }
        assert!(failures.is_empty(), "{failures:#?}");
    }

    #[test]
    fn the_floor_in_a_shadow_keeps_only_its_ambient_term() {
        // The point scene's floor, K_A = srgb(0.6, 0.6, 0.55), under I_AL =
        // srgb(0.2), the equation on linear values: ((0.6 + 0.055) / 1.055)^2.4
        // = 0.31855, ((0.55 + 0.055) / 1.055)^2.4 = 0.26330, ((0.2 + 0.055) /
        // 1.055)^2.4 = 0.03310. Where the sphere or the cube hides the bulb
        // only K_A I_AL = (0.010544, 0.010544, 0.008715) is left; encoded,
        // 1.055 x 0.010544^(1/2.4) - 0.055 = 0.10329 and 1.055 x
        // 0.008715^(1/2.4) - 0.055 = 0.09122: bytes (26, 26, 23). With
        // shadows off (key H) the bulb lights the whole floor (it is above
        // it, N.L > 0): no pixel is that dark.
        let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
            return;
        };
        let scene = PhongScene::from_ron(SCENES[0].1).unwrap();
        let in_shadow = |frame: &Frame| {
            frame
                .pixels
                .iter()
                .filter(|p| {
                    [26u8, 26, 23]
                        .iter()
                        .zip(p.iter())
                        .all(|(want, got)| want.abs_diff(*got) <= 1)
                })
                .count()
        };
        let (gpu, cpu) = both_of(&mut r, &scene, WIDTH, HEIGHT);
        let mut off = scene.clone();
        off.toggles.shadows = false;
        let (gpu_off, cpu_off) = both_of(&mut r, &off, WIDTH, HEIGHT);
        println!(
            "floor pixels in the sphere's and the cube's shadows: GPU {}, CPU {}",
            in_shadow(&gpu),
            in_shadow(&cpu)
        );
        assert!(in_shadow(&gpu) > 1000, "{}", in_shadow(&gpu));
        assert!(in_shadow(&cpu) > 1000, "{}", in_shadow(&cpu));
        assert_eq!(in_shadow(&gpu_off), 0);
        assert_eq!(in_shadow(&cpu_off), 0);

        // The sphere (object 1) made no caster (`NotShadowCaster`): only the
        // cube's shadow is left, smaller.
        let mut no_sphere = scene.clone();
        no_sphere.objects[1].cast_shadows = false;
        let (gpu_cube, cpu_cube) = both_of(&mut r, &no_sphere, WIDTH, HEIGHT);
        println!(
            "with the sphere casting none: GPU {}, CPU {}",
            in_shadow(&gpu_cube),
            in_shadow(&cpu_cube)
        );
        for (only_cube, both) in [(&gpu_cube, &gpu), (&cpu_cube, &cpu)] {
            assert!(in_shadow(only_cube) > 30, "the cube still casts");
            assert!(
                in_shadow(only_cube) + 500 < in_shadow(both),
                "the sphere's shadow is gone"
            );
        }
        // The floor (object 0) made no receiver (`NotShadowReceiver`): no
        // shadow on it, though both still cast.
        let mut no_floor = scene.clone();
        no_floor.objects[0].receive_shadows = false;
        let (gpu_floor, cpu_floor) = both_of(&mut r, &no_floor, WIDTH, HEIGHT);
        assert_eq!(in_shadow(&gpu_floor), 0);
        assert_eq!(in_shadow(&cpu_floor), 0);
        assert!(gpu_floor.compare(&gpu_off).within_one > 0.999);
    }

    /// The point scene's floor, sphere and cube under `lights`.
    fn under(lights: &[String]) -> String {
        let point = SCENES[0].1;
        let start = point
            .find("    lights: [")
            .expect("the point scene's lights");
        format!(
            "{}    lights: [\n{}\n    ],\n)\n",
            &point[..start],
            lights.join(",\n")
        )
    }

    #[test]
    fn more_shadowed_lights_than_the_device_holds_render_and_agree() {
        // More shadowed lights of each kind than fit (light::shadow_casters):
        // 100 bulbs over a 10 x 10 grid (16 cast: the caster table), 40 suns
        // (8 cast: 8 x 4 cascades x 16 MiB = 512 MiB, the budget; Bevy
        // holds 10), 40 spots of 40 degrees (16 cast, 256 MiB). Each renders
        // (all of them asked Bevy for maps once, 2.4 GB of cube maps for the
        // bulbs, and wgpu's out-of-memory error quit the app), and the GPU
        // and the CPU renderer agree on which cast, as on one light.
        let grid = |make: &dyn Fn(f32, f32) -> String| -> Vec<String> {
            (0..100)
                .map(|i| make(-4.5 + (i % 10) as f32, -4.5 + (i / 10) as f32))
                .collect()
        };
        let bulbs = grid(&|x, z| {
            format!(
                "Point(position: ({x}, 3.0, {z}), intensity: 0.012, \
                 attenuation: (1.0, 0.05, 0.02), shadows: true)"
            )
        });
        let suns: Vec<String> = (0..40)
            .map(|k| {
                let a = (k as f32 * 9.0).to_radians();
                format!(
                    "Directional(direction: ({:.4}, -2.0, {:.4}), intensity: 0.025, shadows: true)",
                    a.cos(),
                    a.sin()
                )
            })
            .collect();
        let spots: Vec<String> = grid(&|x, z| {
            format!(
                "Spot(position: ({x}, 3.2, {z}), direction: (0.0, -1.0, 0.0), intensity: 0.05, \
                 attenuation: (1.0, 0.05, 0.02), cutoff_degrees: 40.0, shadows: true)"
            )
        })
        .into_iter()
        .step_by(2)
        .take(40)
        .collect();
        let mut failures = Vec::new();
        for (name, lights) in [("100 bulbs", bulbs), ("40 suns", suns), ("40 spots", spots)] {
            let text = under(&lights);
            let Some(report) = compare(name, &text, ShadingMode::Phong, None) else {
                return;
            };
            report.check(name, &mut failures);
        }
        assert!(failures.is_empty(), "{failures:#?}");
    }

    #[test]
    fn vertex_lighting_looks_up_the_slots_lights_of_each_kind() {
        // Seven shadowed lights, in the light buffer's order three bulbs,
        // two suns, two spots: the first four casters (the bulbs and the
        // first sun) have the vertex-lighting slots. The caster table puts
        // each kind's slot lights first and counts them
        // (`render::shadow_sources`), so Gouraud's fragment stage looks up
        // three cube maps and one sun's cascades, not the spots' maps or the
        // second sun's, and shades the four with S, as the CPU renderer's
        // slots do; a wrong count would leave a slot light unshadowed (or
        // black, S = 0) and the pictures apart.
        let lights: Vec<String> = [(-2.0, -1.0), (0.0, 1.0), (2.0, -1.0)]
            .iter()
            .map(|(x, z)| {
                format!(
                    "Point(position: ({x}, 3.0, {z}), intensity: 0.3, \
                     attenuation: (1.0, 0.05, 0.02), shadows: true)"
                )
            })
            .chain([(0.3, 0.2), (-0.4, -0.1)].iter().map(|(x, z)| {
                format!("Directional(direction: ({x}, -2.0, {z}), intensity: 0.2, shadows: true)")
            }))
            .chain([(-1.0, 1.0), (1.0, -1.0)].iter().map(|(x, z)| {
                format!(
                    "Spot(position: ({x}, 3.2, {z}), direction: (0.0, -1.0, 0.0), intensity: 0.4, \
                     attenuation: (1.0, 0.05, 0.02), cutoff_degrees: 40.0, shadows: true)"
                )
            }))
            .collect();
        let text = under(&lights);
        let Some(report) = compare("seven casters", &text, ShadingMode::Gouraud, None) else {
            return;
        };
        let mut failures = Vec::new();
        report.check("seven casters, Gouraud", &mut failures);
        assert!(failures.is_empty(), "{failures:#?}");
    }

    #[test]
    fn shadows_toggled_off_render_no_shadow_maps() {
        // Key H off: the Phong lights' stand-ins go (Bevy renders no map for
        // them); on again: they come back. The point scene has one bulb
        // casting shadows.
        use bevy::prelude::*;
        use bevy_phong::{LightingToggles, PhongShadowStandIn};
        let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
            return;
        };
        let scene = PhongScene::from_ron(SCENES[0].1).unwrap();
        crate::raster::spawn_with_camera(&mut r, &scene, WIDTH, HEIGHT);
        let stand_ins = |r: &mut bevy_phong_scanline::headless::HeadlessRenderer, shadows: bool| {
            r.world_mut().resource_mut::<LightingToggles>().0.shadows = shadows;
            let frame = r.render().expect("a frame");
            let world = r.world_mut();
            let count = world
                .query_filtered::<(), With<PhongShadowStandIn>>()
                .iter(world)
                .count();
            (count, frame)
        };
        let (on, shadowed) = stand_ins(&mut r, true);
        let (off, unshadowed) = stand_ins(&mut r, false);
        let (again, reshadowed) = stand_ins(&mut r, true);
        assert_eq!((on, off, again), (1, 0, 1));
        assert!(
            shadowed.compare(&unshadowed).within_one < 0.99,
            "H changes the picture"
        );
        assert_eq!(shadowed.compare(&reshadowed).max, 0, "and back");
    }

    #[test]
    fn the_trace_names_what_blocks_each_light() {
        use bevy::prelude::*;
        use bevy_phong::PhongPlugin;
        use bevy_phong_scanline::{headless::cpu_only_plugins, world_raster::trace_pixel};
        // No GPU: the CPU renderer's trace on an app without a render backend.
        let mut app = App::new();
        app.add_plugins((cpu_only_plugins(), PhongPlugin::default()));
        app.finish();
        app.cleanup();
        let scene = PhongScene::from_ron(SCENES[0].1).unwrap();
        let world = app.world_mut();
        let root = world
            .spawn((Transform::default(), Visibility::default()))
            .id();
        scene.spawn(world, root);
        scene.settings().insert_into(world);
        let camera = world
            .spawn((
                Camera3d::default(),
                Projection::Perspective(PerspectiveProjection {
                    aspect_ratio: WIDTH as f32 / HEIGHT as f32,
                    ..scene.camera.projection()
                }),
                scene.camera.transform(),
            ))
            .id();
        app.update();
        app.update();
        // The floor behind the sphere, away from the bulb: (-1.786, 0,
        // -0.429) is where the line from the bulb (1.5, 3, 1) through the
        // sphere's centre (-0.8, 0.9, 0) meets the floor (t = 3 / 2.1 along
        // (-2.3, -2.1, -1)). Its pixel, through the camera:
        let projection = scene.camera.projection();
        let raster_camera = bevy_phong_scanline::scanline::RasterCamera {
            world_from_view: scene.camera.transform().to_matrix(),
            fov_y: projection.fov,
            near: projection.near,
            width: WIDTH,
            height: HEIGHT,
        };
        let pixel_of = |point: Vec3| {
            let clip = raster_camera.clip_from_world() * point.extend(1.0);
            let (x, y) = (clip.x / clip.w, clip.y / clip.w);
            (
                ((x + 1.0) / 2.0 * WIDTH as f32) as u32,
                ((1.0 - y) / 2.0 * HEIGHT as f32) as u32,
            )
        };
        let pixel = pixel_of(Vec3::new(-1.7857, 0.0, -0.4286));
        let world = app.world_mut();
        let trace = trace_pixel(world, camera, (WIDTH, HEIGHT), pixel)
            .unwrap()
            .expect("the floor covers it");
        let text = trace.to_string();
        println!("{text}");
        assert!(
            text.contains("shadow ray to light 0: blocked by object 1 (red)"),
            "{text}"
        );
        // The equation printed says S = 0 for the bulb (which faces the
        // floor there: N.L > 0), its direct terms are 0, and the printed
        // terms add up to the colour, the colour drawn (SPEC.md §7).
        let equation = &trace.equations[0];
        let bulb = &equation.lights[0];
        assert_eq!(bulb.visibility, 0.0);
        assert!(
            bulb.n_dot_l > 0.0,
            "the bulb faces the floor: {}",
            bulb.n_dot_l
        );
        assert_eq!((bulb.diffuse, bulb.specular), (Vec3::ZERO, Vec3::ZERO));
        assert!(text.contains("S = 0.000"), "{text}");
        let sum = equation.emissive
            + equation.global_ambient
            + equation.ambient
            + equation.diffuse
            + equation.specular;
        crate::assert_close3(sum.clamp(Vec3::ZERO, Vec3::ONE), equation.color, 1e-6);
        crate::assert_close3(equation.color, trace.color, 1e-6);
        // A floor point in front of everything, near the camera: lit.
        let near = pixel_of(Vec3::new(0.0, 0.0, 2.5));
        let trace = trace_pixel(world, camera, (WIDTH, HEIGHT), near)
            .unwrap()
            .unwrap();
        assert!(
            trace
                .to_string()
                .contains("shadow ray to light 0: lit (S = 1)"),
            "{trace}"
        );
        assert_eq!(trace.equations[0].lights[0].visibility, 1.0);
    }
}
