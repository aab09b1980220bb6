//! Flat, Gouraud and Phong shading: the scan-line formulas by hand, the
//! reference's modes, and the scene-wide override.

use bevy::{pbr::EntitiesNeedingSpecialization, prelude::*};
use bevy_phong::{
    PhongSceneKey,
    prelude::*,
    reference::{self, *},
};
use bevy_phong_scanline::headless::cpu_only_plugins;

use crate::{assert_close3, reference::white_material};

// Pixel-level compositions of the reference's formulas that only these
// tests (and `raster`'s) use: they live here, not in the library.

/// Screen-space barycentric interpolation of `values` at `p` (inside or not).
pub(crate) fn barycentric_interpolate(
    screen: [Vec2; 3],
    values: [Vec3; 3],
    p: Vec2,
) -> Option<Vec3> {
    let w = screen_barycentric(screen, p)?;
    Some(w.x * values[0] + w.y * values[1] + w.z * values[2])
}

/// Gouraud shading of the pixel `p`: the vertex colours, interpolated along
/// the scan line.
pub(crate) fn gouraud_pixel(
    material: &reference::SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    vertices: &[TriangleVertex; 3],
    eye: impl Into<Viewer>,
    front_facing: bool,
    p: Vec2,
) -> Option<Vec3> {
    let colors = gouraud_vertex_colors(material, lights, lighting, vertices, eye, front_facing);
    scanline_interpolate(vertices.map(|v| v.screen), colors, p)
}

/// Phong shading of the pixel `p`: the normal interpolated along the scan
/// line and renormalized; the world position (given, e.g. by the
/// perspective-correct interpolation the GPU uses for it) shaded with it.
#[allow(clippy::too_many_arguments)]
pub(crate) fn phong_pixel(
    material: &reference::SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    vertices: &[TriangleVertex; 3],
    world_position: Vec3,
    eye: impl Into<Viewer>,
    front_facing: bool,
    p: Vec2,
) -> Option<Vec3> {
    let normal = scanline_interpolate(vertices.map(|v| v.screen), vertices.map(|v| v.normal), p)?;
    let point = SurfacePoint {
        position: world_position,
        normal,
        front_facing,
    };
    Some(shade(material, lights, lighting, &point, eye, Vec3::ONE))
}

/// The course's configuration: V1 = (0, 4), V2 = (2, 0), V3 = (4, 4), vertex 2
/// shared by the two edges every scan line between y = 0 and 4 crosses.
const SCREEN: [Vec2; 3] = [
    Vec2::new(0.0, 4.0),
    Vec2::new(2.0, 0.0),
    Vec2::new(4.0, 4.0),
];

#[test]
fn scanline_formulas_on_a_hand_worked_triangle() {
    // I1 = 1, I2 = 0, I3 = 0.4; pixel p = (1.5, 2) on the scan line y = 2.
    // Edge 1-2 at y = 2: (y4-y2)/(y1-y2) = 2/4 = 0.5, x4 = 1, I4 = 0.5*1 + 0.5*0 = 0.5.
    // Edge 3-2: (y5-y2)/(y3-y2) = 0.5, x5 = 3, I5 = 0.5*0.4 + 0.5*0 = 0.2.
    // Ip = (x5-xp)/(x5-x4) I4 + (xp-x4)/(x5-x4) I5 = 0.75*0.5 + 0.25*0.2 = 0.425.
    let values = [Vec3::splat(1.0), Vec3::splat(0.0), Vec3::splat(0.4)];
    let i = scanline_interpolate(SCREEN, values, Vec2::new(1.5, 2.0)).unwrap();
    assert_close3(i, Vec3::splat(0.425), 1e-6);
    // Barycentric check by hand: p = a V1 + b V2 + c V3 with a + c = 0.5 (y),
    // 2b + 4c = 1.5 (x), b = 0.5: c = 0.125, a = 0.375; 0.375 + 0.125*0.4 = 0.425.
    let w = screen_barycentric(SCREEN, Vec2::new(1.5, 2.0)).unwrap();
    assert_close3(w, Vec3::new(0.375, 0.5, 0.125), 1e-6);
    // Outside the triangle: nothing.
    assert!(scanline_interpolate(SCREEN, values, Vec2::new(0.2, 1.0)).is_none());
    assert!(scanline_interpolate(SCREEN, values, Vec2::new(1.0, 5.0)).is_none());
}

#[test]
fn scanline_equals_screen_space_barycentric() {
    // An independent method: the scan-line form against barycentric weights,
    // on triangles of every orientation and pixels spread over them.
    let triangles = [
        SCREEN,
        [
            Vec2::new(10.0, 3.0),
            Vec2::new(-4.0, 8.0),
            Vec2::new(2.5, -6.0),
        ],
        [
            Vec2::new(0.0, 0.0),
            Vec2::new(100.0, 0.5),
            Vec2::new(30.0, 70.0),
        ],
        [
            Vec2::new(5.0, 5.0),
            Vec2::new(5.5, 40.0),
            Vec2::new(-20.0, 22.0),
        ],
    ];
    let values = [
        Vec3::new(1.0, 0.0, 0.2),
        Vec3::new(0.0, 1.0, 0.5),
        Vec3::new(0.3, 0.3, 1.0),
    ];
    let mut checked = 0;
    for tri in triangles {
        for i in 1..20 {
            for j in 1..(20 - i) {
                // A point with barycentric weights (i, j, 20 - i - j) / 20.
                let (a, b) = (i as f32 / 20.0, j as f32 / 20.0);
                let p = a * tri[0] + b * tri[1] + (1.0 - a - b) * tri[2];
                let scan = scanline_interpolate(tri, values, p)
                    .unwrap_or_else(|| panic!("{p} is inside {tri:?}"));
                let bary = barycentric_interpolate(tri, values, p).unwrap();
                assert_close3(scan, bary, 1e-4);
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 4 * 171);
}

fn diffuse_lighting() -> Lighting {
    let mut toggles = Toggles::ALL_ON;
    toggles.ambient = false;
    toggles.specular = false;
    toggles.emissive = false;
    Lighting {
        global_ambient: Vec3::ZERO,
        two_sided: false,
        toggles,
        ..Default::default()
    }
}

fn sun_from_above() -> reference::Light {
    reference::Light {
        kind: LightKind::Directional,
        direction: Vec3::NEG_Y,
        ..Default::default()
    }
}

/// A triangle whose vertex normals are N1 = +Y, N2 = (1,1,0)/sqrt 2, N3 = +X.
fn bent_triangle() -> [TriangleVertex; 3] {
    let n2 = Vec3::new(1.0, 1.0, 0.0).normalize();
    [
        TriangleVertex {
            position: Vec3::new(0.0, 0.0, 0.0),
            normal: Vec3::Y,
            screen: SCREEN[0],
        },
        TriangleVertex {
            position: Vec3::new(1.0, 0.0, 0.0),
            normal: n2,
            screen: SCREEN[1],
        },
        TriangleVertex {
            position: Vec3::new(0.0, 0.0, -1.0),
            normal: Vec3::X,
            screen: SCREEN[2],
        },
    ]
}

#[test]
fn gouraud_interpolates_colours_phong_interpolates_normals() {
    // Light along +Y, K_D = 1, diffuse only: vertex intensities N.L =
    // 1, 1/sqrt 2 = 0.70711, 0. At p = (1.5, 2), weights (0.375, 0.5, 0.125):
    // Gouraud: 0.375*1 + 0.5*0.70711 + 0.125*0 = 0.72855.
    // Phong: N = 0.375 (0,1,0) + 0.5 (0.70711, 0.70711, 0) + 0.125 (1,0,0)
    //          = (0.47855, 0.72855, 0), |N| = sqrt(0.22901 + 0.53079) = 0.87167,
    //        N.L = 0.72855 / 0.87167 = 0.83581.
    let tri = bent_triangle();
    let light = [sun_from_above()];
    let eye = Vec3::new(0.0, 10.0, 0.0);
    let p = Vec2::new(1.5, 2.0);
    let colors = gouraud_vertex_colors(
        &white_material(),
        &light,
        &diffuse_lighting(),
        &tri,
        eye,
        true,
    );
    assert_close3(colors[0], Vec3::ONE, 1e-6);
    assert_close3(
        colors[1],
        Vec3::splat(core::f32::consts::FRAC_1_SQRT_2),
        1e-6,
    );
    assert_close3(colors[2], Vec3::ZERO, 1e-6);
    let gouraud = gouraud_pixel(
        &white_material(),
        &light,
        &diffuse_lighting(),
        &tri,
        eye,
        true,
        p,
    )
    .unwrap();
    assert_close3(gouraud, Vec3::splat(0.728_553), 1e-5);
    let world = Vec3::ZERO; // a directional light does not depend on the position
    let phong = phong_pixel(
        &white_material(),
        &light,
        &diffuse_lighting(),
        &tri,
        world,
        eye,
        true,
        p,
    )
    .unwrap();
    assert_close3(phong, Vec3::splat(0.835_81), 1e-4);
}

#[test]
fn gouraud_misses_a_highlight_between_vertices() {
    // Specular only, n = 100, mirror direction: sun from straight above, eye
    // straight above. Vertex normals tilt 30 degrees either way, N = (+-sin 30,
    // cos 30, 0): V.R = cos 60 = 0.5 at both vertices, 0.5^100 ~ 8e-31, so
    // Gouraud is ~0 everywhere between them. Phong's interpolated normal
    // halfway is +Y: V.R = 1, the full highlight K_S I_L = 1.
    let (s, c) = (30f32.to_radians().sin(), 30f32.to_radians().cos());
    let screen = [
        Vec2::new(0.0, 0.0),
        Vec2::new(10.0, 0.0),
        Vec2::new(5.0, 10.0),
    ];
    let tri = [
        TriangleVertex {
            position: Vec3::ZERO,
            normal: Vec3::new(-s, c, 0.0),
            screen: screen[0],
        },
        TriangleVertex {
            position: Vec3::X,
            normal: Vec3::new(s, c, 0.0),
            screen: screen[1],
        },
        TriangleVertex {
            position: Vec3::Z,
            normal: Vec3::new(0.0, c, s),
            screen: screen[2],
        },
    ];
    let mut lighting = diffuse_lighting();
    lighting.toggles.diffuse = false;
    lighting.toggles.specular = true;
    let material = reference::SurfaceMaterial {
        shininess: 100.0,
        ..white_material()
    };
    let light = [sun_from_above()];
    let eye = Vec3::new(0.5, 1.0e6, 0.0);
    // Halfway along the bottom edge, just inside.
    let p = Vec2::new(5.0, 1.0e-3);
    let gouraud = gouraud_pixel(&material, &light, &lighting, &tri, eye, true, p).unwrap();
    assert!(gouraud.max_element() < 1e-6, "{gouraud}");
    let phong = phong_pixel(
        &material,
        &light,
        &lighting,
        &tri,
        Vec3::new(0.5, 0.0, 0.0),
        eye,
        true,
        p,
    )
    .unwrap();
    assert!(phong.min_element() > 0.99, "{phong}");
}

#[test]
fn flat_uses_the_face_normal_at_the_first_vertex() {
    // The triangle (0,0,0), (1,0,0), (0,0,-1) lies in y = 0, counter-clockwise
    // from above: face normal (1,0,0) x (0,0,-1) = (0, 1, 0), whatever the
    // vertex normals. A point light at (0, 2, 0), kq = 0.25: at the first vertex
    // d = 2, N.L = 1, 1 / (1 + 0.25*4) = 0.5, the same across the face.
    let tri = bent_triangle();
    assert_close3(face_normal(&tri), Vec3::Y, 1e-6);
    let light = [reference::Light {
        kind: LightKind::Point,
        position: Vec3::new(0.0, 2.0, 0.0),
        attenuation: Vec3::new(1.0, 0.0, 0.25),
        ..Default::default()
    }];
    let color = flat_color(
        &white_material(),
        &light,
        &diffuse_lighting(),
        &tri,
        Vec3::new(0.0, 5.0, 0.0),
        true,
        Texels::NONE,
    );
    assert_close3(color, Vec3::splat(0.5), 1e-6);
}

#[test]
fn textured_gouraud_clamps_each_part_at_the_vertex() {
    // A white material under a bulb of intensity 1.4 straight above the
    // vertices (N.L = 1, no attenuation) and K_S = 0.3 seen from above
    // ((V.R)^n = 1): at every vertex K_D (N.L) I_L = 1.4 and the specular
    // 0.3 * 1.4 = 0.42; the global ambient is 0.
    let material = reference::SurfaceMaterial {
        ambient: Vec3::ZERO,
        diffuse: Vec3::ONE,
        specular: Vec3::splat(0.3),
        emissive: Vec3::ZERO,
        shininess: 1.0,
        specular_model: SpecularModel::Phong,
    };
    let light = [reference::Light {
        kind: LightKind::Directional,
        direction: Vec3::NEG_Y,
        diffuse: Vec3::splat(1.4),
        specular: Vec3::splat(1.4),
        ..Default::default()
    }];
    let lighting = Lighting {
        global_ambient: Vec3::ZERO,
        two_sided: false,
        toggles: Toggles::ALL_ON,
        ..Default::default()
    };
    let at = |x: f32, z: f32| TriangleVertex {
        position: Vec3::new(x, 0.0, z),
        normal: Vec3::Y,
        screen: Vec2::ZERO,
    };
    let tri = [at(0.0, 0.0), at(1.0, 0.0), at(0.0, -1.0)];
    // The eye straight above the first vertex: V = N = R there.
    let terms = gouraud_textured_vertex_terms(
        &material,
        &light,
        &lighting,
        &tri,
        Vec3::new(0.0, 5.0, 0.0),
        true,
    );
    // 1.4 clamps to 1 at the vertex; 0.42 does not.
    assert_close3(terms[0].ambient_diffuse, Vec3::ONE, 1e-6);
    assert_close3(terms[0].specular, Vec3::splat(0.42), 1e-5);
    assert_close3(terms[0].emissive, Vec3::ZERO, 0.0);
    // With a texel of 0.5: 1 * 0.5 + 0.42 = 0.92 (not 1.4 * 0.5 + 0.42 = 1.12,
    // clamped to 1, as clamping only per fragment would give).
    let color = gouraud_textured_color(terms[0], Texels::diffuse(Vec3::splat(0.5)));
    assert_close3(color, Vec3::splat(0.92), 1e-5);
    // A specular map of 0.5 halves the specular part: 1 * 0.5 + 0.21 = 0.71.
    let maps = Texels {
        diffuse: Vec3::splat(0.5),
        specular: Vec3::splat(0.5),
        ..Texels::NONE
    };
    assert_close3(
        gouraud_textured_color(terms[0], maps),
        Vec3::splat(0.71),
        1e-5,
    );
    // The sum of clamped parts is clamped again: texel 1 gives 1.42 -> 1.
    assert_close3(
        gouraud_textured_color(terms[0], Texels::NONE),
        Vec3::ONE,
        1e-6,
    );
}

#[test]
fn the_cycle_key_steps_through_the_modes() {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, PhongLightingPlugin::default()))
        .init_resource::<ButtonInput<KeyCode>>();
    let expected = [
        Some(ShadingMode::Flat),
        Some(ShadingMode::Gouraud),
        Some(ShadingMode::Phong),
        None,
        Some(ShadingMode::Flat),
    ];
    for mode in expected {
        app.world_mut()
            .resource_mut::<ButtonInput<KeyCode>>()
            .press(KeyCode::KeyG);
        app.update();
        let mut keys = app.world_mut().resource_mut::<ButtonInput<KeyCode>>();
        keys.release(KeyCode::KeyG);
        keys.clear();
        assert_eq!(app.world().resource::<PhongShading>().override_mode, mode);
        // Nothing else changes.
        assert_eq!(
            *app.world().resource::<LightingToggles>(),
            LightingToggles::default()
        );
        assert_eq!(
            app.world().resource::<PhongShading>().interpolation,
            PhongInterpolation::ScreenLinear
        );
    }
}

#[test]
fn a_scene_wide_change_marks_the_meshes_and_touches_no_material() {
    // The plugin without a GPU: the main world's half of the resolution.
    let mut app = App::new();
    app.add_plugins((cpu_only_plugins(), PhongPlugin::default()));
    app.finish();
    app.cleanup();
    let original = PhongMaterial::default().with_shading(ShadingMode::Flat);
    let phong = app
        .world_mut()
        .resource_mut::<Assets<PhongMaterial>>()
        .add(original.clone());
    let mesh = app
        .world_mut()
        .resource_mut::<Assets<Mesh>>()
        .add(Cuboid::default());
    let mut drawn: Vec<Entity> = (0..3)
        .map(|_| {
            app.world_mut()
                .spawn((Mesh3d(mesh.clone()), MeshMaterial3d(phong.clone())))
                .id()
        })
        .collect();
    drawn.sort();
    let standard = app
        .world_mut()
        .resource_mut::<Assets<StandardMaterial>>()
        .add(StandardMaterial::default());
    app.world_mut()
        .spawn((Mesh3d(mesh), MeshMaterial3d(standard)));
    for _ in 0..3 {
        app.update();
    }
    let needing = |app: &App| {
        let mut changed = app
            .world()
            .resource::<EntitiesNeedingSpecialization<PhongMaterial>>()
            .changed
            .clone();
        changed.sort();
        changed
    };
    // A steady frame marks nothing.
    assert_eq!(needing(&app), []);
    app.world_mut()
        .resource_mut::<Messages<AssetEvent<PhongMaterial>>>()
        .clear();

    // G: the three meshes drawn with the PhongMaterial, and nothing else,
    // are marked for re-specialization; the material is neither modified nor
    // changed.
    app.world_mut()
        .resource_mut::<PhongShading>()
        .cycle_override();
    app.update();
    assert_eq!(needing(&app), drawn);
    let modified = app
        .world_mut()
        .resource_mut::<Messages<AssetEvent<PhongMaterial>>>()
        .drain()
        .filter(|e| matches!(e, AssetEvent::Modified { .. }))
        .count();
    assert_eq!(modified, 0);
    assert_eq!(
        app.world().resource::<Assets<PhongMaterial>>().get(&phong),
        Some(&original)
    );
    // The frame after: nothing again.
    app.update();
    assert_eq!(needing(&app), []);
    // Two-sided lighting is a scene-wide key too.
    app.world_mut()
        .resource_mut::<PhongGlobalLighting>()
        .two_sided = true;
    app.update();
    assert_eq!(needing(&app), drawn);
    // A change of another setting (the ambient light) is no key.
    app.world_mut()
        .resource_mut::<PhongGlobalLighting>()
        .ambient = Color::WHITE;
    app.update();
    assert_eq!(needing(&app), []);
}

#[test]
fn the_scene_settings_resolve_into_the_key() {
    let flat = PhongMaterial::default().with_shading(ShadingMode::Flat);
    let double_sided = PhongMaterial {
        double_sided: true,
        pinned: PinnedShading {
            interpolation: Some(PhongInterpolation::ScreenLinear),
            viewer: Some(ViewerModel::Local),
            color_control: None,
        },
        ..default()
    };
    // Made in the main world: the default scene, the material's own mode.
    assert_eq!(flat.key().shading(), ShadingMode::Flat);
    assert_eq!(flat.key().interpolation(), PhongInterpolation::ScreenLinear);
    let scene = PhongSceneKey::new(
        PhongShading {
            override_mode: Some(ShadingMode::Gouraud),
            interpolation: PhongInterpolation::Perspective,
            color_mode: ColorMode::Index,
            debug_view: DebugView::Off,
            provoking_vertex: ProvokingVertex::Last,
        },
        true,
    );
    // In a scene overriding the mode with Gouraud, perspective-correct,
    // colour-index and two-sided: both are Gouraud and colour-index; the
    // one-sided material is not two-sided (its back faces are culled), the
    // double-sided one is; the pinned interpolation and viewer win.
    let k = flat.key().in_scene(scene);
    assert_eq!(k.shading(), ShadingMode::Gouraud);
    assert_eq!(k.interpolation(), PhongInterpolation::Perspective);
    assert!(!k.two_sided());
    assert!(k.color_index());
    let defs = format!("{:?}", k.shader_defs());
    for def in [
        "PHONG_SHADING_GOURAUD",
        "PHONG_INTERPOLATE_PERSPECTIVE",
        "PHONG_COLOR_INDEX",
    ] {
        assert!(defs.contains(def), "{def} in {defs}");
    }
    assert!(!defs.contains("PHONG_TWO_SIDED"), "{defs}");
    let k = double_sided.key().in_scene(scene);
    assert!(k.two_sided());
    assert_eq!(k.interpolation(), PhongInterpolation::ScreenLinear);
    assert_eq!(k.viewer(), Some(ViewerModel::Local));
    let defs = format!("{:?}", k.shader_defs());
    assert!(defs.contains("PHONG_TWO_SIDED"), "{defs}");
    assert!(defs.contains("PHONG_VIEWER_LOCAL"), "{defs}");
    assert!(!defs.contains("PHONG_INTERPOLATE_PERSPECTIVE"), "{defs}");
    // Back in the default scene: the material's own key again.
    assert_eq!(k.in_scene(PhongSceneKey::default()), double_sided.key());
}

#[test]
fn a_normal_map_turns_the_normal_in_the_tangent_frame() {
    // N = +Z, T = +X, right-handed: B = w (N x T) = (0, 0, 1) x (1, 0, 0) = +Y.
    let (n, t) = (Vec3::Z, bevy::math::Vec4::new(1.0, 0.0, 0.0, 1.0));
    // The flat texel (0.5, 0.5, 1) is (0, 0, 1): N itself.
    assert_close3(mapped_normal(n, t, Vec3::new(0.5, 0.5, 1.0)), Vec3::Z, 1e-6);
    // (1, 0.5, 0.5) is (1, 0, 0): the tangent; (0.5, 1, 0.5) the bitangent.
    assert_close3(mapped_normal(n, t, Vec3::new(1.0, 0.5, 0.5)), Vec3::X, 1e-6);
    assert_close3(mapped_normal(n, t, Vec3::new(0.5, 1.0, 0.5)), Vec3::Y, 1e-6);
    // Left-handed (w = -1): the bitangent is -Y.
    let left = bevy::math::Vec4::new(1.0, 0.0, 0.0, -1.0);
    assert_close3(
        mapped_normal(n, left, Vec3::new(0.5, 1.0, 0.5)),
        Vec3::NEG_Y,
        1e-6,
    );
    // (1, 0.5, 1) is (1, 0, 1): halfway, normalized (1, 0, 1) / sqrt(2).
    let half = Vec3::new(1.0, 0.0, 1.0) / 2f32.sqrt();
    assert_close3(mapped_normal(n, t, Vec3::new(1.0, 0.5, 1.0)), half, 1e-6);
    // No tangent and a flat texel: N (a zero tangent gives x T + y B = 0).
    assert_close3(
        mapped_normal(n, bevy::math::Vec4::ZERO, Vec3::new(0.5, 0.5, 1.0)),
        Vec3::Z,
        1e-6,
    );
}

#[test]
fn a_material_prepared_frames_after_it_was_added_gets_the_scene_settings() {
    use bevy::render::render_resource::TextureFormat;
    use bevy_phong_scanline::headless::{Frame, HeadlessRenderer};
    // A cube's face lit from close in front: Phong shows the highlight in
    // its middle, Gouraud (the corners' colours blended) does not. `own`:
    // the material's own shading mode; `scene`: the scene-wide override.
    fn scene(
        r: &mut HeadlessRenderer,
        own: ShadingMode,
        scene: Option<ShadingMode>,
        texture: Handle<Image>,
    ) {
        r.world_mut().resource_mut::<PhongShading>().override_mode = scene;
        let camera = r.camera_bundle(Transform::from_xyz(0.0, 0.0, 3.0));
        r.world_mut().spawn(camera);
        r.world_mut().spawn((
            PhongPointLight::default(),
            Transform::from_xyz(0.0, 0.0, 1.2),
        ));
        let material = r
            .world_mut()
            .resource_mut::<Assets<PhongMaterial>>()
            .add(PhongMaterial {
                diffuse_texture: Some(texture),
                ..PhongMaterial::from(Color::srgb(0.2, 0.3, 0.6))
                    .with_specular(Color::WHITE, 32.0)
                    .with_shading(own)
            });
        let mesh = r
            .world_mut()
            .resource_mut::<Assets<Mesh>>()
            .add(Cuboid::default());
        r.world_mut()
            .spawn((Mesh3d(mesh), MeshMaterial3d(material)));
    }
    let white_texel =
        || crate::paths::texture_of([255, 255, 255, 255], TextureFormat::Rgba8UnormSrgb);
    // The expected pictures: the material's own mode, no override (the
    // key the asset makes has the mode, whatever resolves the scene).
    let render_at_once = |own: ShadingMode| -> Option<Frame> {
        let mut r = crate::parity::renderer()?;
        let texture = r
            .world_mut()
            .resource_mut::<Assets<Image>>()
            .add(white_texel());
        scene(&mut r, own, None, texture);
        Some(r.render().expect("a frame"))
    };
    let (Some(gouraud), Some(phong)) = (
        render_at_once(ShadingMode::Gouraud),
        render_at_once(ShadingMode::Phong),
    ) else {
        return;
    };
    // The scene tells the modes apart.
    assert!(
        gouraud.compare(&phong).max > 8,
        "{}",
        gouraud.compare(&phong)
    );

    // A Phong material in a scene that overrides the mode with flat
    // shading, whose texture is not there yet: Bevy cannot prepare it (its
    // bind group waits for the image) and tries again every frame; the
    // cube is not drawn.
    let mut r = crate::parity::renderer().expect("it rendered above");
    let texture = r.world().resource::<Assets<Image>>().reserve_handle();
    scene(
        &mut r,
        ShadingMode::Phong,
        Some(ShadingMode::Flat),
        texture.clone(),
    );
    let waiting = r.render().expect("a frame");
    let (centre, corner) = (
        waiting.pixel(crate::parity::WIDTH / 2, crate::parity::HEIGHT / 2),
        waiting.pixel(0, 0),
    );
    assert_eq!(
        centre, corner,
        "the cube is drawn before its texture is there"
    );
    // While it waits, the scene changes to Gouraud.
    r.world_mut().resource_mut::<PhongShading>().override_mode = Some(ShadingMode::Gouraud);
    for _ in 0..3 {
        r.app_mut().update();
    }
    // Then the texture arrives.
    r.world_mut()
        .resource_mut::<Assets<Image>>()
        .insert(&texture, white_texel())
        .expect("a reserved handle's id is valid");
    let late = r.render().expect("a frame");
    // Prepared late, it has the scene's Gouraud in its key, not its own
    // Phong nor the flat shading of the scene when it was added.
    let c = late.compare(&gouraud);
    assert!(c.max <= 1, "late against Gouraud at once: {c}");
    assert!(late.compare(&phong).max > 8, "{}", late.compare(&phong));
}
