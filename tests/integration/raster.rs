//! The CPU scan-line renderer: its walk against hand-worked cases, the
//! reference's scan-line formulas and a barycentric evaluation; and the GPU
//! against it, pixel by pixel, on every committed scene.

use bevy::prelude::*;
use bevy_phong::scene::PhongScene;
use bevy_phong_scanline::{headless::Frame, scanline::render, world_raster::scene_from_world};

/// Renders a committed scene on the GPU at `width` × `height`, and the same
/// world on the CPU; returns both.
fn both(text: &str, width: u32, height: u32) -> Option<(Frame, Frame)> {
    let mut r = crate::parity::renderer_of_size(width, height)?;
    let scene = PhongScene::from_ron(text).expect("a committed scene is valid");
    Some(both_of(&mut r, &scene, width, height))
}

/// Spawns `scene` under a new root with its settings, and its camera for a
/// `width` × `height` image; returns the root and the camera.
pub(crate) fn spawn_with_camera(
    r: &mut bevy_phong_scanline::headless::HeadlessRenderer,
    scene: &PhongScene,
    width: u32,
    height: u32,
) -> (Entity, Entity) {
    let root = r
        .world_mut()
        .spawn((Transform::default(), Visibility::default()))
        .id();
    scene.spawn(r.world_mut(), root);
    scene.settings().insert_into(r.world_mut());
    let mut projection = scene.camera.projection();
    projection.aspect_ratio = width as f32 / height as f32;
    let camera = r.camera_bundle_with(scene.camera.transform(), projection);
    let camera = r.world_mut().spawn(camera).id();
    (root, camera)
}

/// The drawn entities of the world and their meshes (the room's: more than
/// five).
pub(crate) fn drawn_meshes(world: &mut World) -> Vec<(Entity, Handle<Mesh>)> {
    let meshes: Vec<(Entity, Handle<Mesh>)> = world
        .query::<(Entity, &Mesh3d)>()
        .iter(world)
        .map(|(e, m)| (e, m.0.clone()))
        .collect();
    assert!(meshes.len() > 5, "the room's objects");
    meshes
}

/// Gives every drawn entity of the world a mesh of its own, `make` of its
/// mesh (shared meshes stay as they were).
pub(crate) fn swap_every_mesh(world: &mut World, make: impl Fn(&Mesh) -> Mesh) {
    for (entity, handle) in drawn_meshes(world) {
        let mut assets = world.resource_mut::<Assets<Mesh>>();
        let made = make(assets.get(&handle).expect("the meshes are made"));
        let made = assets.add(made);
        world.entity_mut(entity).insert(Mesh3d(made));
    }
}

/// Renders `scene` with `r` (made for `width` × `height`) on the GPU, and
/// the same world on the CPU; returns both and despawns the scene again.
pub(crate) fn both_of(
    r: &mut bevy_phong_scanline::headless::HeadlessRenderer,
    scene: &PhongScene,
    width: u32,
    height: u32,
) -> (Frame, Frame) {
    both_of_after(r, scene, width, height, None)
}

/// [`both_of`], where `between` (if any) changes the world after a first
/// frame of the scene, and the frame after it is the GPU's.
pub(crate) fn both_of_after(
    r: &mut bevy_phong_scanline::headless::HeadlessRenderer,
    scene: &PhongScene,
    width: u32,
    height: u32,
    between: Option<fn(&mut World)>,
) -> (Frame, Frame) {
    let (root, camera) = spawn_with_camera(r, scene, width, height);
    if let Some(between) = between {
        r.render().expect("a first frame");
        between(r.world_mut());
    }
    let (gpu, cpu) = crate::common::render_both(r, camera, width, height);
    r.world_mut().despawn(root);
    r.world_mut().despawn(camera);
    (gpu, cpu)
}

#[test]
fn gpu_and_cpu_agree_on_every_committed_scene() {
    for (name, text) in crate::scene::COMMITTED_SCENES
        .into_iter()
        .chain(crate::exercises::EXERCISES)
    {
        // Without shadows: where a shadow map and a shadow ray disagree is on
        // shadow edges, which `shadows.rs` leaves out of its comparison.
        let mut scene = PhongScene::from_ron(text).expect("a committed scene is valid");
        scene.toggles.shadows = false;
        let Some(mut r) = crate::parity::renderer_of_size(320, 180) else {
            return;
        };
        let (gpu, cpu) = both_of(&mut r, &scene, 320, 180);
        // What remains above 1/255 lies on hard edges, where a float rounding
        // puts a pixel centre on the other side on one of the two: range
        // edges and silhouettes in the room, the spot's cut-off circle in
        // `spot_edge` (a lit pixel of 177 against a dark one).
        crate::common::assert_gpu_matches_cpu(&gpu, &cpu, "raster", name);
    }
}

/// Three double-sided planes, flat, Gouraud and Phong, seen from below with
/// a bulb below them: only two-sided lighting lights what the camera sees
/// (the back faces), with the normal reversed.
const TWO_SIDED_PLANES: &str = r#"(
    camera: (position: (0.0, -3.0, 3.0), target: (0.0, 0.0, 0.0), size: (320, 180)),
    lighting: (ambient: (0.05, 0.05, 0.05), two_sided: true, color_space: Linear),
    materials: {
        "flat": (diffuse: (0.8, 0.6, 0.4), specular: (0.5, 0.5, 0.5), shininess: 20.0, shading: Flat, double_sided: true),
        "gouraud": (diffuse: (0.8, 0.6, 0.4), specular: (0.5, 0.5, 0.5), shininess: 20.0, shading: Gouraud, double_sided: true),
        "phong": (diffuse: (0.8, 0.6, 0.4), specular: (0.5, 0.5, 0.5), shininess: 20.0, shading: Phong, double_sided: true),
    },
    objects: [
        (mesh: Plane(size: (1.8, 3.0), subdivisions: 3), material: "flat", transform: (translation: (-2.0, 0.0, 0.0))),
        (mesh: Plane(size: (1.8, 3.0), subdivisions: 3), material: "gouraud"),
        (mesh: Plane(size: (1.8, 3.0), subdivisions: 3), material: "phong", transform: (translation: (2.0, 0.0, 0.0))),
    ],
    lights: [
        Point(position: (0.0, -1.2, 0.5), intensity: 1.5, attenuation: (1.0, 0.3, 0.2)),
    ],
)"#;

#[test]
fn two_sided_back_faces_agree_on_the_gpu_and_the_cpu_in_every_mode() {
    // Two-sided lighting is a pipeline key of double-sided materials
    // (`PHONG_TWO_SIDED`): Gouraud sends the back face's colour only with it.
    let Some((gpu, cpu)) = both(TWO_SIDED_PLANES, 320, 180) else {
        return;
    };
    crate::common::assert_gpu_matches_cpu(&gpu, &cpu, "raster", "two_sided");
    // The back faces are lit: the middle of each plane is brighter than the
    // ambient alone (0.05 * 0.8 = 0.04, byte 10 in linear space after the
    // sRGB encoding: 56).
    for x in [60, 160, 260] {
        let [r, _, _, _] = gpu.pixel(x, 90);
        assert!(r > 90, "pixel ({x}, 90): red {r}");
    }
}

#[test]
fn flat_shading_per_vertex_draws_the_per_pixel_picture() {
    // The room in flat shading, evaluated per pixel (the face normal from
    // the position's derivatives), then with every mesh swapped for its
    // face-normal copy and every material's `flat_vertex_normals` set (the
    // equation per vertex, the provoking vertex's value across the face):
    // the same picture, and the CPU's.
    use bevy_phong::{PhongMaterial, PhongShading, ShadingMode, normals::with_face_normals};
    let (width, height) = (320, 180);
    let Some(mut r) = crate::parity::renderer_of_size(width, height) else {
        return;
    };
    let mut scene =
        PhongScene::from_ron(include_str!("../../assets/scenes/room.phong.ron")).unwrap();
    // Without shadows (their edges are `shadows.rs`'s).
    scene.toggles.shadows = false;
    let (_, camera) = spawn_with_camera(&mut r, &scene, width, height);
    r.world_mut().resource_mut::<PhongShading>().override_mode = Some(ShadingMode::Flat);
    let per_pixel = r.render().expect("a frame");

    let world = r.world_mut();
    swap_every_mesh(world, |mesh| with_face_normals(mesh).unwrap());
    for (_, material) in world.resource_mut::<Assets<PhongMaterial>>().iter_mut() {
        material.flat_vertex_normals = true;
    }
    let (per_vertex, cpu) = crate::common::render_both(&mut r, camera, width, height);
    // As the other scenes: what differs beyond 1/255 is on hard edges.
    let same = crate::common::compare_and_save(
        &per_vertex,
        &per_pixel,
        "raster",
        "flat_per_vertex_against_per_pixel",
    );
    assert!(same.within_one >= 0.999, "{same}");
    crate::common::assert_gpu_matches_cpu(&per_vertex, &cpu, "raster", "flat_per_vertex");
}

#[test]
fn the_trace_prints_the_slides_quantities_for_a_pixel_of_the_room() {
    use bevy::image::{CompressedImageFormatSupport, CompressedImageFormats};
    use bevy_phong::{PhongPlugin, PhongShading, ShadingMode};
    use bevy_phong_scanline::headless::cpu_only_plugins;
    // No GPU at all: the CPU renderer on an app without a render backend.
    let mut app = App::new();
    app.insert_resource(CompressedImageFormatSupport(CompressedImageFormats::NONE))
        .add_plugins((cpu_only_plugins(), PhongPlugin::default()));
    app.finish();
    app.cleanup();
    let scene = PhongScene::from_ron(include_str!("../../assets/scenes/room.phong.ron")).unwrap();
    let world = app.world_mut();
    let root = world
        .spawn((Transform::default(), Visibility::default()))
        .id();
    scene.spawn(world, root);
    scene.settings().insert_into(world);
    let (width, height) = (320, 180);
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
    for (mode, value) in [(ShadingMode::Phong, "N"), (ShadingMode::Gouraud, "I")] {
        app.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        app.update();
        app.update();
        let raster = scene_from_world(app.world_mut(), camera, width, height).unwrap();
        // A pixel of the floor in front of the table.
        let trace = bevy_phong_scanline::scanline::trace(&raster, 160, 150).expect("the floor");
        let text = trace.to_string();
        println!("{text}");
        for part in [
            "scan line y = 150.5".to_string(),
            "x4 = ".into(),
            "x5 = ".into(),
            format!("{value}1 = "),
            format!("{value}4 = "),
            format!("{value}5 = "),
            format!("{value}p = (x5 - xp)/(x5 - x4) {value}4 + (xp - x4)/(x5 - x4) {value}5"),
            "N.L = ".into(),
            "I = I_E + K_A I_AL".into(),
        ] {
            assert!(text.contains(&part), "{part:?} missing from:\n{text}");
        }
        // The trace's colour is the one the renderer draws there.
        let image = render(&raster, 2);
        assert_eq!(image.pixel(160, 150), trace.bytes);
    }
}

mod walk {
    //! The walk on hand-worked triangles, without a GPU. The camera sits at
    //! the origin looking down `-Z` with a 90° field of view on a 16 × 16
    //! image, so the screen point `(xs, ys)` is the world point
    //! `(xs / 8 - 1, 1 - ys / 8, -1)`.

    use bevy::math::{Mat4, Vec2, Vec3};
    use bevy_phong::reference::{
        self, Light, LightKind, Lighting, PhongInterpolation, ShadingMode, SpecularModel,
        SurfaceMaterial, Toggles, ViewerModel,
    };
    use bevy_phong_scanline::scanline::{
        RasterCamera, RasterMaterial, RasterMesh, RasterObject, RasterScene, render, trace,
    };

    const SIZE: u32 = 16;

    fn world(screen: Vec2, depth: f32) -> Vec3 {
        Vec3::new(
            (screen.x / 8.0 - 1.0) * depth,
            (1.0 - screen.y / 8.0) * depth,
            -depth,
        )
    }

    fn glowing() -> SurfaceMaterial {
        SurfaceMaterial {
            ambient: Vec3::ZERO,
            diffuse: Vec3::ZERO,
            specular: Vec3::ZERO,
            emissive: Vec3::ONE,
            shininess: 1.0,
            specular_model: SpecularModel::Phong,
        }
    }

    /// One object of the given world triangles, double-sided.
    fn scene(
        triangles: &[[Vec3; 3]],
        material: SurfaceMaterial,
        shading: ShadingMode,
    ) -> RasterScene {
        let positions: Vec<Vec3> = triangles.iter().flatten().copied().collect();
        let mesh = RasterMesh {
            normals: Some(vec![Vec3::Z; positions.len()]),
            uvs: None,
            uvs_b: None,
            tangents: None,
            colors: None,
            indices: (0..positions.len() as u32).collect(),
            positions,
        };
        RasterScene {
            meshes: vec![mesh],
            textures: vec![],
            objects: vec![RasterObject {
                mesh: 0,
                world_from_local: Mat4::IDENTITY,
                material: RasterMaterial {
                    material,
                    texture: None,
                    normal_map: None,
                    emissive_texture: None,
                    specular_texture: None,
                    occlusion_texture: None,
                    occlusion_strength: 1.0,
                    occlusion_uv_b: false,
                    alpha: 1.0,
                    alpha_cutoff: None,
                    blend: None,
                    double_sided: true,
                    shading,
                    color_indices: Default::default(),
                    viewer: None,
                    interpolation: None,
                    color_control: bevy_phong::ColorControl::AmbientDiffuse,
                    back: None,
                    vertex_colors: true,
                    uv_transform: bevy::math::Affine2::IDENTITY,
                    metallic_roughness: None,
                    vertex_color_mode: bevy_phong::VertexColorMode::Multiply,
                },
                receive_shadows: true,
                sort_center: Vec3::ZERO,
            }],
            lights: vec![],
            lighting: Lighting {
                global_ambient: Vec3::ZERO,
                two_sided: false,
                toggles: Toggles::ALL_ON,
                ..Default::default()
            },
            interpolation: PhongInterpolation::ScreenLinear,
            provoking_vertex: bevy_phong::ProvokingVertex::First,
            display_space: true,
            clear: [0, 0, 0, 255],
            fog: None,
            palette: None,
            debug_view: Default::default(),
            camera: RasterCamera {
                world_from_view: Mat4::IDENTITY,
                fov_y: core::f32::consts::FRAC_PI_2,
                near: 0.1,
                width: SIZE,
                height: SIZE,
            },
            occluders: Default::default(),
            occluder_names: Vec::new(),
        }
    }

    /// The pixels a scene covers (not the clear colour).
    fn covered(scene: &RasterScene) -> Vec<(u32, u32)> {
        let image = render(scene, 2);
        (0..SIZE)
            .flat_map(|y| (0..SIZE).map(move |x| (x, y)))
            .filter(|&(x, y)| image.pixel(x, y) != [0, 0, 0, 255])
            .collect()
    }

    fn on_screen(points: [(f32, f32); 3]) -> [Vec3; 3] {
        points.map(|(x, y)| world(Vec2::new(x, y), 1.0))
    }

    #[test]
    fn a_pinned_interpolation_draws_as_the_scene_wide_one() {
        // A Gouraud triangle from depth 1 to depth 4 under a point light by
        // its near corner: the vertices' colours differ, and so do their
        // screen-linear and perspective-correct interpolations inside (the
        // case checks that it tells them apart). A material that pins one
        // under a scene set to the other draws exactly as the scene-wide one.
        let triangle = [
            world(Vec2::new(1.0, 1.0), 1.0),
            world(Vec2::new(15.0, 2.0), 4.0),
            world(Vec2::new(3.0, 15.0), 1.5),
        ];
        let diffuse_only = SurfaceMaterial {
            diffuse: Vec3::ONE,
            emissive: Vec3::ZERO,
            ..glowing()
        };
        let mut s = scene(&[triangle], diffuse_only, ShadingMode::Gouraud);
        s.lights = vec![Light {
            kind: LightKind::Point,
            position: triangle[0] + Vec3::new(0.0, 0.0, 0.5),
            diffuse: Vec3::ONE,
            attenuation: Vec3::new(1.0, 0.0, 1.0),
            ..Default::default()
        }];
        let (linear, perspective) = (
            PhongInterpolation::ScreenLinear,
            PhongInterpolation::Perspective,
        );
        s.interpolation = linear;
        let scene_linear = render(&s, 2);
        s.interpolation = perspective;
        let scene_perspective = render(&s, 2);
        let differing = scene_linear
            .pixels
            .iter()
            .zip(&scene_perspective.pixels)
            .filter(|(a, b)| a != b)
            .count();
        assert!(differing > 20, "{differing} pixels differ");
        s.objects[0].material.interpolation = Some(linear);
        assert_eq!(render(&s, 2), scene_linear, "pinned screen-linear");
        s.interpolation = linear;
        s.objects[0].material.interpolation = Some(perspective);
        assert_eq!(render(&s, 2), scene_perspective, "pinned perspective");
    }

    #[test]
    fn the_infinite_viewer_gives_a_flat_mirror_one_highlight_value() {
        // A quad facing the camera at z = -1 (N = +Z) fills the screen; a
        // sun travelling (0, -1, -1)/sqrt 2, so L = (0, 1, 1)/sqrt 2 and
        // R = 2(N.L)N - L = (0, -1, 1)/sqrt 2; only K_S = 1, n = 1.
        // Infinite viewer: V = the camera's backward axis +Z at every pixel,
        // V.R = 1/sqrt 2 = 0.70711, byte round(255 * 0.70711) = 180,
        // whatever the shading mode. The local viewer at the origin sees each
        // pixel along its own ray: the values spread.
        let (a, b, c, d) = ((0.0, 0.0), (16.0, 0.0), (16.0, 16.0), (0.0, 16.0));
        let specular_only = SurfaceMaterial {
            specular: Vec3::ONE,
            emissive: Vec3::ZERO,
            ..glowing()
        };
        for shading in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
            let mut quad = scene(
                &[on_screen([a, d, c]), on_screen([a, c, b])],
                specular_only,
                shading,
            );
            quad.lights = vec![Light {
                kind: LightKind::Directional,
                direction: Vec3::new(0.0, -1.0, -1.0).normalize(),
                diffuse: Vec3::ONE,
                specular: Vec3::ONE,
                ..Default::default()
            }];
            quad.lighting.viewer = ViewerModel::Infinite;
            let image = render(&quad, 2);
            assert!(
                image.pixels.iter().all(|p| *p == [180, 180, 180, 255]),
                "{shading:?}: {:?}",
                image.pixels.iter().find(|p| **p != [180, 180, 180, 255])
            );
            // The same when the material pins the infinite viewer under a
            // local-viewer scene.
            quad.lighting.viewer = ViewerModel::Local;
            for object in &mut quad.objects {
                object.material.viewer = Some(ViewerModel::Infinite);
            }
            let pinned = render(&quad, 2);
            assert!(
                pinned.pixels.iter().all(|p| *p == [180, 180, 180, 255]),
                "{shading:?}, pinned: {:?}",
                pinned.pixels.iter().find(|p| **p != [180, 180, 180, 255])
            );
            for object in &mut quad.objects {
                object.material.viewer = None;
            }
            if shading == ShadingMode::Phong {
                let image = render(&quad, 2);
                let mut reds: Vec<u8> = image.pixels.iter().map(|p| p[0]).collect();
                reds.sort_unstable();
                reds.dedup();
                assert!(reds.len() > 8, "the local viewer spreads: {reds:?}");
            }
        }
    }

    #[test]
    fn a_triangle_with_a_horizontal_top_edge_through_pixel_centres() {
        // (2.5, 2.5), (10.5, 2.5), (6.5, 8.5): the top edge runs through the
        // centres of row 2 and is included (top-left rule), the left edge
        // x = 2.5 + (yc - 2.5) 4/6 included, the right edge
        // x = 10.5 - (yc - 2.5) 4/6 excluded, the bottom vertex's row excluded:
        // row 2: [2.5, 10.5) -> 8 centres; row 3: [3.17, 9.83) -> 7;
        // row 4: [3.83, 9.17) -> 5; row 5: [4.5, 8.5) -> 4; row 6:
        // [5.17, 7.83) -> 3; row 7: [5.83, 7.17) -> 1. In all 28.
        let tri = on_screen([(2.5, 2.5), (10.5, 2.5), (6.5, 8.5)]);
        let pixels = covered(&scene(&[tri], glowing(), ShadingMode::Flat));
        assert_eq!(pixels.len(), 28);
        let row = |y| pixels.iter().filter(|p| p.1 == y).count();
        assert_eq!([2, 3, 4, 5, 6, 7, 8].map(row), [8, 7, 5, 4, 3, 1, 0]);
        assert!(pixels.contains(&(2, 2)) && !pixels.contains(&(10, 2)));
        // Upside down, the horizontal edge at the bottom is excluded: the
        // same centres reflected, less the 8 of the (now bottom) row 8.5,
        // plus the apex row: rows 3..=8 at yc = 3.5..8.5 mirror rows 7..=2.
        let flipped = on_screen([(6.5, 2.5), (2.5, 8.5), (10.5, 8.5)]);
        let pixels = covered(&scene(&[flipped], glowing(), ShadingMode::Flat));
        let row = |y| pixels.iter().filter(|p| p.1 == y).count();
        // Row 2 (yc 2.5) is the apex: on the apex, both edges start: the
        // span [6.5, 6.5) is empty. Then x from 6.5 -/+ (yc - 2.5) 4/6.
        assert_eq!([2, 3, 4, 5, 6, 7, 8].map(row), [0, 1, 3, 4, 5, 7, 0]);
    }

    #[test]
    fn a_sliver_covers_the_centres_inside_it() {
        // From (2.2, 1) and (2.7, 1) down to (2.45, 14): only the column of
        // centres x = 2.5 can be inside; it is while 2.5 < 2.7 - 0.25 (yc - 1)
        // / 13, i.e. yc < 11.4: rows 1 to 10, ten pixels.
        let tri = on_screen([(2.2, 1.0), (2.7, 1.0), (2.45, 14.0)]);
        let pixels = covered(&scene(&[tri], glowing(), ShadingMode::Flat));
        assert_eq!(pixels, (1..=10).map(|y| (2, y)).collect::<Vec<_>>());
    }

    #[test]
    fn two_triangles_sharing_an_edge_cover_every_pixel_once() {
        // A square from (2.5, 2.5) to (12.5, 12.5) cut along its diagonal,
        // which runs through pixel centres: between them the two halves cover
        // the 10 x 10 centres x, y in 2.5..=11.5, each exactly once.
        let (a, b, c, d) = ((2.5, 2.5), (12.5, 2.5), (12.5, 12.5), (2.5, 12.5));
        let upper = covered(&scene(
            &[on_screen([a, b, c])],
            glowing(),
            ShadingMode::Flat,
        ));
        let lower = covered(&scene(
            &[on_screen([a, c, d])],
            glowing(),
            ShadingMode::Flat,
        ));
        let both: Vec<_> = upper.iter().filter(|p| lower.contains(p)).collect();
        assert!(both.is_empty(), "drawn twice: {both:?}");
        let mut all = [upper.clone(), lower.clone()].concat();
        all.sort();
        let square: Vec<(u32, u32)> = (2..12).flat_map(|y| (2..12).map(move |x| (x, y))).collect();
        let mut expected = square.clone();
        expected.sort();
        assert_eq!(all, expected, "every pixel of the square, none missed");
        // The diagonal's centres (k + .5, k + .5) go to the triangle on their
        // right (the diagonal is its left edge): the upper one.
        assert!((2..12).all(|k| upper.contains(&(k, k))));
    }

    #[test]
    fn a_floor_through_the_near_plane_is_clipped() {
        // The plane y = -1 from z = 5 (behind the camera) to z = -1000, wider
        // than the view: clipped at the near plane, it covers what lies below
        // the horizon (screen y = 8): the rows whose centre is below the far
        // edge's y = (1 + 1/1000) 8 = 8.008, rows 8 to 15, 8 x 16 = 128
        // pixels; without clipping, the vertices behind the camera would
        // project upside down over the top half.
        let corners = [
            Vec3::new(-2000.0, -1.0, 5.0),
            Vec3::new(2000.0, -1.0, 5.0),
            Vec3::new(2000.0, -1.0, -1000.0),
            Vec3::new(-2000.0, -1.0, -1000.0),
        ];
        let triangles = [
            [corners[0], corners[1], corners[2]],
            [corners[0], corners[2], corners[3]],
        ];
        let pixels = covered(&scene(&triangles, glowing(), ShadingMode::Flat));
        assert_eq!(pixels.len(), 128);
        assert!(pixels.iter().all(|&(_, y)| y >= 8));
    }

    /// xorshift64.
    struct Rng(u64);
    impl Rng {
        fn unit(&mut self) -> f32 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 % 1_000_000) as f32 / 1_000_000.0
        }
    }

    #[test]
    fn the_walk_equals_the_slides_formulas_and_barycentrics_on_random_triangles() {
        // Gouraud colours of random triangles (a bulb near them makes the
        // three vertex colours differ), walked along the scan line: at every
        // covered pixel, the walk's Ip equals the reference's scan-line
        // formulas and a barycentric evaluation on the same screen triangle.
        let mut rng = Rng(0x7ea5_u64 << 20 | 0x1234);
        let mut compared = 0;
        let material = SurfaceMaterial {
            ambient: Vec3::ZERO,
            diffuse: Vec3::new(0.9, 0.6, 0.3),
            specular: Vec3::ZERO,
            emissive: Vec3::ZERO,
            shininess: 1.0,
            specular_model: SpecularModel::Phong,
        };
        for _ in 0..40 {
            let tri = [0, 1, 2].map(|_| {
                let screen = Vec2::new(rng.unit() * 16.0, rng.unit() * 16.0);
                world(screen, 1.0 + 3.0 * rng.unit())
            });
            let mut s = scene(&[tri], material, ShadingMode::Gouraud);
            s.lights = vec![reference::Light {
                position: Vec3::new(rng.unit() - 0.5, rng.unit() - 0.5, 0.5),
                attenuation: Vec3::new(0.2, 0.0, 1.0),
                ..Default::default()
            }];
            for y in 0..SIZE {
                for x in 0..SIZE {
                    let Some(t) = trace(&s, x, y) else {
                        continue;
                    };
                    let (vertices, _, _, walked) = t.values.unwrap();
                    let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                    let slides = reference::scanline_interpolate(t.screen, vertices, p)
                        .expect("the pixel is inside the triangle");
                    let barycentric =
                        crate::shading::barycentric_interpolate(t.screen, vertices, p).unwrap();
                    assert!(
                        (walked - slides).abs().max_element() < 1e-4,
                        "walk {walked} vs slides {slides}"
                    );
                    assert!((walked - barycentric).abs().max_element() < 1e-4);
                    compared += 1;
                }
            }
        }
        assert!(compared > 500, "{compared} pixels compared");
    }

    #[test]
    fn a_vertex_colour_multiplies_the_ambient_reflectivity_by_hand() {
        // A screen-filling pair of triangles lit by the global ambient alone:
        // K_A = 1, K_D = K_S = I_E = 0, I_AL = 0.4, every vertex coloured
        // c = (1, 0.5, 0.2), the equation in linear space. I = K_A c I_AL =
        // (0.4, 0.2, 0.08), encoded sRGB (1.055 v^(1/2.4) - 0.055):
        // 0.4 -> 0.66516 -> byte 169.6 = 170, 0.2 -> 0.48452 -> 123.6 = 124,
        // 0.08 -> 0.31330 -> 79.9 = 80. In every mode alike (a uniform colour
        // interpolates to itself).
        let material = SurfaceMaterial {
            ambient: Vec3::ONE,
            diffuse: Vec3::ZERO,
            specular: Vec3::ZERO,
            emissive: Vec3::ZERO,
            shininess: 1.0,
            specular_model: SpecularModel::Phong,
        };
        let quad = [
            on_screen([(0.0, 0.0), (16.0, 16.0), (16.0, 0.0)]),
            on_screen([(0.0, 0.0), (0.0, 16.0), (16.0, 16.0)]),
        ];
        for shading in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
            let mut s = scene(&quad, material, shading);
            s.display_space = false;
            s.lighting.global_ambient = Vec3::splat(0.4);
            s.meshes[0].colors = Some(vec![bevy::math::Vec4::new(1.0, 0.5, 0.2, 1.0); 6]);
            let image = render(&s, 2);
            for (x, y) in [(2, 2), (8, 8), (13, 5)] {
                let [r, g, b, _] = image.pixel(x, y);
                assert!(
                    r.abs_diff(170) <= 1 && g.abs_diff(124) <= 1 && b.abs_diff(80) <= 1,
                    "{shading:?} ({x}, {y}): {r} {g} {b}"
                );
            }
            // Ignored by the material: K_A I_AL = 0.4 in every channel.
            s.objects[0].material.vertex_colors = false;
            let [r, g, b, _] = render(&s, 2).pixel(8, 8);
            assert!(
                [r, g, b].iter().all(|c| c.abs_diff(170) <= 1),
                "{r} {g} {b}"
            );
            // The colour's alpha multiplies the material's: 1 x 0.3 is under a
            // cut-off of 0.5, so nothing is drawn.
            s.objects[0].material.vertex_colors = true;
            s.objects[0].material.alpha_cutoff = Some(0.5);
            s.meshes[0].colors = Some(vec![bevy::math::Vec4::new(1.0, 0.5, 0.2, 0.3); 6]);
            assert_eq!(render(&s, 2).pixel(8, 8), [0, 0, 0, 255], "{shading:?}");
        }
    }

    #[test]
    fn a_vertex_colour_that_is_not_finite_is_white_and_a_negative_one_black() {
        use bevy::math::Vec4;
        let usable = reference::usable_vertex_color;
        assert_eq!(
            usable(Vec4::new(f32::NAN, 0.5, -0.25, f32::INFINITY)),
            Vec4::new(1.0, 0.5, 0.0, 1.0)
        );
        assert_eq!(
            usable(Vec4::new(2.0, 0.0, 1.0, 0.5)),
            Vec4::new(2.0, 0.0, 1.0, 0.5)
        );
    }
}
