//! Scene files: parsing, defaults, errors with line and column, validation,
//! and what spawning one puts in the world.

use bevy::{asset::AssetPlugin, prelude::*};
use bevy_phong::{
    prelude::*,
    scene::{PhongSceneInstance, PhongSceneRootSpawned, SceneError, SceneLight, SceneMesh},
    tools::systems::{mark_reloaded_phong_scenes, spawn_phong_scenes},
};

use crate::assert_close3;

const ROOM: &str = include_str!("../../assets/scenes/room.phong.ron");

#[test]
fn the_room_scene_parses_and_validates() {
    let scene = PhongScene::from_ron(ROOM).expect("the committed room scene is valid");
    let kinds = |f: fn(&SceneLight) -> bool| scene.lights.iter().filter(|l| f(l)).count();
    assert_eq!(kinds(|l| matches!(l, SceneLight::Point(_))), 2);
    assert_eq!(kinds(|l| matches!(l, SceneLight::Directional(_))), 1);
    assert_eq!(kinds(|l| matches!(l, SceneLight::Spot(_))), 1);
    assert!(scene.objects.len() > 40);
    assert!(
        scene
            .materials
            .values()
            .any(|m| srgb_of(m.material.emissive) != [0.0; 3])
    );
}

#[test]
fn an_empty_scene_takes_every_default() {
    let scene = PhongScene::from_ron("()").unwrap();
    assert_eq!(scene, PhongScene::default());
    assert_eq!(scene.camera.fov_y_degrees, 45.0);
    assert_eq!(scene.camera.size, [1280, 720]);
    assert_eq!(srgb_of(scene.lighting.ambient), [0.2; 3]);
    assert!(scene.toggles.specular && scene.toggles.emissive);
    // A light names only its position; the rest are the documented defaults.
    let scene = PhongScene::from_ron("(lights: [Spot(position: (0, 3, 0))])").unwrap();
    let SceneLight::Spot(spot) = &scene.lights[0] else {
        panic!("a spot");
    };
    let light = &spot.light;
    assert_eq!(
        (spot.direction, srgb_of(light.color), light.intensity),
        ([0.0, -1.0, 0.0], [1.0; 3], 1.0)
    );
    assert_eq!(
        (light.attenuation, light.exponent, light.cutoff_angle),
        (
            Attenuation::new(1.0, 0.0, 0.0),
            1.0,
            core::f32::consts::FRAC_PI_2
        )
    );
}

/// A colour's sRGB channels, as a file writes them.
fn srgb_of(color: Color) -> [f32; 3] {
    let c = color.to_srgba();
    [c.red, c.green, c.blue]
}

#[test]
fn a_light_is_its_components_fields_beside_its_placement() {
    // The component's fields and the placement in one struct, in any
    // order; a placement given twice is an error, as any field is.
    let scene = PhongScene::from_ron(
        "(lights: [Spot(intensity: 0.5, position: (1, 2, 3), ambient: (0.5, 0, 0), direction: (0, 0, -1))])",
    )
    .unwrap();
    let SceneLight::Spot(spot) = &scene.lights[0] else {
        panic!("a spot");
    };
    assert_eq!(
        (spot.position, spot.direction),
        ([1.0, 2.0, 3.0], [0.0, 0.0, -1.0])
    );
    assert_eq!(spot.light.intensity, 0.5);
    assert_eq!(srgb_of(spot.light.ambient_color), [0.5, 0.0, 0.0]);
    for twice in [
        "(lights: [Point(position: (0, 1, 0), position: (0, 2, 0))])",
        "(lights: [Point(intensity: 1, intensity: 2)])",
    ] {
        match PhongScene::from_ron(twice) {
            Err(SceneError::Syntax { message, .. }) => {
                assert!(message.contains("duplicate"), "{message}")
            }
            other => panic!("{twice}: expected a duplicate-field error, got {other:?}"),
        }
    }
    // A placement of another kind is an unknown field: a point light has no
    // direction.
    assert!(PhongScene::from_ron("(lights: [Point(direction: (0, 1, 0))])").is_err());
    // A material the same way: the file's own fields (paths, alpha, colour
    // indices) beside `PhongMaterial`'s, in any order, each once.
    let scene = PhongScene::from_ron(
        r#"(materials: { "m": (shininess: 8, texture: Some("a.png"), diffuse: (1, 0, 0), alpha_cutoff: Some(0.25)) })"#,
    )
    .unwrap();
    let m = &scene.materials["m"];
    assert_eq!(m.texture.as_deref(), Some("a.png"));
    assert_eq!(m.material.shininess, 8.0);
    assert_eq!(srgb_of(m.material.diffuse), [1.0, 0.0, 0.0]);
    assert_eq!(m.to_material_values().alpha_mode, AlphaMode::Mask(0.25));
    for (text, says) in [
        (
            r#"(materials: { "m": (texture: None, shininess: 2, texture: None) })"#,
            "duplicate",
        ),
        (r#"(materials: { "m": (difuse: (1, 0, 0)) })"#, "difuse"),
    ] {
        match PhongScene::from_ron(text) {
            Err(SceneError::Syntax { message, .. }) => assert!(message.contains(says), "{message}"),
            other => panic!("{text}: expected an error naming {says}, got {other:?}"),
        }
    }
}

#[test]
fn a_spot_cutoff_is_written_in_the_degrees_it_was_read_in() {
    // 30° is read as 30 · π / 180 rad; written, it is 30.0 again (not
    // 30.0000001 from the f32 radians), and it reads back as the same f32.
    let mut scene = PhongScene::from_ron("(lights: [Spot(cutoff_degrees: 30.0)])").unwrap();
    let text = scene.to_ron().unwrap();
    assert!(text.contains("cutoff_degrees: 30.0,"), "{text}");
    // Angles set in code (f32 arithmetic, not the file's) read back exactly.
    for angle in [
        20f32.to_radians(),
        1.0e-7,
        1.234_567_8,
        core::f32::consts::FRAC_PI_2,
    ] {
        let SceneLight::Spot(spot) = &mut scene.lights[0] else {
            panic!("a spot");
        };
        spot.light.cutoff_angle = angle;
        let back = PhongScene::from_ron(&scene.to_ron().unwrap()).unwrap();
        assert_eq!(back, scene, "{angle}");
    }
}

#[test]
fn a_syntax_error_names_its_line_and_column() {
    // Line 3, column 32: the `]` where the third number should be.
    let text = "(\n    lights: [\n        Point(position: (1, 2, ]),\n    ],\n)";
    match PhongScene::from_ron(text) {
        Err(SceneError::Syntax { line, column, .. }) => assert_eq!((line, column), (3, 32)),
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

#[test]
fn an_unknown_field_is_an_error() {
    let text = "(\n  lights: [Point(position: (1, 2, 3), colour: (1, 1, 1))],\n)";
    match PhongScene::from_ron(text) {
        Err(SceneError::Syntax { message, line, .. }) => {
            assert_eq!(line, 2);
            assert!(message.contains("colour"), "{message}");
        }
        other => panic!("expected an unknown-field error, got {other:?}"),
    }
}

#[test]
fn invalid_values_are_each_reported() {
    let text = r#"(
        camera: (fov_y_degrees: 200.0, size: (0, 10)),
        materials: { "m": () },
        objects: [
            (mesh: Sphere(radius: -1.0), material: "m"),
            (mesh: Cube(size: (1, 1, 1)), material: "missing"),
            (mesh: Torus(minor_radius: 0.1, major_radius: 1.0, minor_resolution: 2), material: "m"),
        ],
    )"#;
    match PhongScene::from_ron(text) {
        Err(SceneError::Invalid(problems)) => assert_eq!(problems.len(), 5, "{problems:#?}"),
        other => panic!("expected invalid values, got {other:?}"),
    }
}

#[test]
fn referenced_files_are_listed() {
    let text = r#"(
        materials: { "t": (texture: Some("textures/wood.png")) },
        objects: [(mesh: Gltf(path: "models/teapot.glb"), material: "t")],
    )"#;
    let scene = PhongScene::from_ron(text).unwrap();
    let mut paths = scene.asset_paths();
    paths.sort();
    assert_eq!(paths, ["models/teapot.glb", "textures/wood.png"]);
    assert!(matches!(scene.objects[0].mesh, SceneMesh::Gltf { .. }));
}

#[test]
fn settings_become_the_plugin_resources() {
    let text = "(
        lighting: (ambient: (0.5, 0.5, 0.5), two_sided: true, color_space: Display),
        shading: (mode: Some(Gouraud), interpolation: Perspective),
        toggles: (spot: false, specular: false),
    )";
    let settings = PhongScene::from_ron(text).unwrap().settings();
    let (lighting, shading, toggles) = (settings.lighting, settings.shading, settings.toggles);
    assert_eq!(lighting.ambient, Color::srgb(0.5, 0.5, 0.5));
    assert!(lighting.two_sided);
    assert_eq!(lighting.color_space, PhongColorSpace::Display);
    assert_eq!(shading.override_mode, Some(ShadingMode::Gouraud));
    assert_eq!(shading.interpolation, PhongInterpolation::Perspective);
    assert!(!toggles.spot && !toggles.specular && toggles.point && toggles.emissive);
}

#[test]
fn a_material_pins_the_viewer_and_interpolation_and_writes_them_back() {
    let text = r#"(
        materials: {
            "far": (pinned: (viewer: Some(Infinite))),
            "both": (pinned: (viewer: Some(Local), interpolation: Some(Perspective))),
            "single": (pinned: (color_control: Some(SingleColor))),
            "plain": (),
        },
        lighting: (color_control: SeparateSpecularColor),
    )"#;
    let scene = PhongScene::from_ron(text).unwrap();
    let far = scene.materials["far"].to_material_values();
    assert_eq!(far.pinned.viewer, Some(ViewerModel::Infinite));
    assert_eq!(far.pinned.interpolation, None);
    let both = scene.materials["both"].to_material_values();
    assert_eq!(
        both.pinned,
        PinnedShading {
            viewer: Some(ViewerModel::Local),
            interpolation: Some(PhongInterpolation::Perspective),
            color_control: None,
        }
    );
    // The colour control: the scene's, and a material's own.
    assert_eq!(
        scene.lighting.color_control,
        ColorControl::SeparateSpecularColor
    );
    let single = scene.materials["single"].to_material_values();
    assert_eq!(single.pinned.color_control, Some(ColorControl::SingleColor));
    let in_scene =
        bevy_phong::PhongSceneKey::default().with_color_control(scene.lighting.color_control);
    assert_eq!(
        single.key().in_scene(in_scene).color_control(),
        ColorControl::SingleColor
    );
    assert_eq!(
        both.key().in_scene(in_scene).color_control(),
        ColorControl::SeparateSpecularColor
    );
    assert!(scene.materials["plain"].material.pinned.is_none());
    // The pipeline key: the pinned interpolation wins over the scene's
    // (screen-linear by default), the viewer becomes a key of its own.
    let key = both.key();
    assert_eq!(key.interpolation(), PhongInterpolation::Perspective);
    assert_eq!(key.viewer(), Some(ViewerModel::Local));
    assert_eq!(
        scene.materials["plain"].to_material_values().key().viewer(),
        None
    );
    // Written back: the pinned settings are there, a plain material writes
    // none.
    let written = scene.to_ron().unwrap();
    assert_eq!(written.matches("pinned").count(), 3, "{written}");
    assert!(written.contains("SeparateSpecularColor"), "{written}");
    let again = PhongScene::from_ron(&written).unwrap();
    assert_eq!(again.materials, scene.materials);
}

#[test]
fn spawning_puts_the_objects_and_lights_in_the_world() {
    let text = r#"(
        materials: { "m": (diffuse: (1, 0, 0), shading: Flat) },
        objects: [
            (mesh: Cube(size: (1, 2, 3)), material: "m", transform: (translation: (1, 2, 3), rotation_degrees: (0, 90, 0))),
            (mesh: Plane(size: (4, 4)), material: "m"),
        ],
        lights: [
            Point(position: (0, 3, 0), attenuation: (1, 0.5, 0.25)),
            Spot(position: (1, 4, 0), direction: (0, -2, 0), cutoff_degrees: 30.0, exponent: 8.0, range: Some(6.5)),
            Directional(direction: (1, -1, 0), intensity: 0.5),
        ],
    )"#;
    let scene = PhongScene::from_ron(text).unwrap();
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, AssetPlugin::default()))
        .init_asset::<Mesh>()
        .init_asset::<Image>()
        .init_asset::<PhongMaterial>();
    let root = app
        .world_mut()
        .spawn((Transform::default(), Visibility::default()))
        .id();
    let spawned = scene.spawn(app.world_mut(), root);
    assert_eq!(spawned.len(), 5);
    let world = app.world_mut();
    let cube = world.entity(spawned[0]);
    let t = cube.get::<Transform>().unwrap();
    assert_close3(t.translation, Vec3::new(1.0, 2.0, 3.0), 1e-6);
    // 90 degrees about Y turns +X into -Z.
    assert_close3(t.rotation * Vec3::X, Vec3::NEG_Z, 1e-6);
    let material = cube
        .get::<MeshMaterial3d<PhongMaterial>>()
        .unwrap()
        .0
        .clone();
    let material = world
        .resource::<Assets<PhongMaterial>>()
        .get(&material)
        .unwrap();
    assert_eq!(material.shading, ShadingMode::Flat);
    assert_eq!(material.diffuse, Color::srgb(1.0, 0.0, 0.0));

    let point = world.entity(spawned[2]).get::<PhongPointLight>().unwrap();
    assert_eq!(point.attenuation, Attenuation::new(1.0, 0.5, 0.25));
    assert_eq!(point.range, None, "no range by default");
    let spot = world.entity(spawned[3]);
    let spot_light = spot.get::<PhongSpotLight>().unwrap();
    assert!((spot_light.cutoff_angle - 30f32.to_radians()).abs() < 1e-6);
    assert_eq!(spot_light.exponent, 8.0);
    assert_eq!(spot_light.range, Some(6.5));
    // The spot points along its forward axis: (0, -2, 0) normalized.
    assert_close3(
        spot.get::<Transform>().unwrap().forward().as_vec3(),
        Vec3::NEG_Y,
        1e-6,
    );
    let sun = world.entity(spawned[4]);
    assert_close3(
        sun.get::<Transform>().unwrap().forward().as_vec3(),
        Vec3::new(1.0, -1.0, 0.0).normalize(),
        1e-6,
    );
    assert!(
        spawned
            .iter()
            .all(|&e| world.entity(e).get::<ChildOf>().unwrap().parent() == root)
    );
}

/// An app with the scene systems and what spawning needs, no renderer.
fn scene_app() -> App {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, AssetPlugin::default()))
        .init_asset::<Mesh>()
        .init_asset::<Image>()
        .init_asset::<PhongMaterial>()
        .init_asset::<PhongScene>()
        .init_resource::<PhongGlobalLighting>()
        .init_resource::<PhongShading>()
        .init_resource::<LightingToggles>()
        .add_systems(
            Update,
            (mark_reloaded_phong_scenes, spawn_phong_scenes).chain(),
        );
    app
}

fn add_scene(app: &mut App, text: &str) -> Handle<PhongScene> {
    let scene = PhongScene::from_ron(text).unwrap();
    app.world_mut()
        .resource_mut::<Assets<PhongScene>>()
        .add(scene)
}

/// How many entities the scene root `root` shows.
fn shown_by(app: &mut App, root: Entity) -> usize {
    app.world_mut()
        .query_filtered::<&ChildOf, With<PhongSceneRootSpawned>>()
        .iter(app.world())
        .filter(|parent| parent.parent() == root)
        .count()
}

const TWO_LIGHTS: &str = "(lights: [Point(position: (0, 1, 0)), Directional()])";

#[test]
fn a_scene_root_spawns_and_respawns_when_the_asset_changes() {
    let mut app = scene_app();
    let handle = add_scene(&mut app, TWO_LIGHTS);
    let root = app
        .world_mut()
        .spawn(PhongSceneRoot::new(handle.clone()))
        .id();
    app.update();
    assert_eq!(shown_by(&mut app, root), 2);
    let instance = app.world().get::<PhongSceneInstance>(root).unwrap();
    assert_eq!(instance.scene(), handle.id());
    // The file changes (a hot reload): what was spawned is replaced.
    app.world_mut()
        .resource_mut::<Assets<PhongScene>>()
        .get_mut(&handle)
        .unwrap()
        .lights
        .truncate(1);
    app.update();
    app.update();
    assert_eq!(shown_by(&mut app, root), 1);
    let mut lights = app.world_mut().query::<&PhongPointLight>();
    assert_eq!(lights.iter(app.world()).count(), 1);
}

#[test]
fn a_root_added_after_its_scene_loaded_spawns_its_own_copy() {
    let mut app = scene_app();
    let handle = add_scene(&mut app, TWO_LIGHTS);
    let first = app
        .world_mut()
        .spawn(PhongSceneRoot::new(handle.clone()))
        .id();
    app.update();
    app.update();
    // The asset has long been loaded, no event is due: a second copy.
    let second = app
        .world_mut()
        .spawn(PhongSceneRoot::new(handle.clone()))
        .id();
    app.update();
    assert_eq!(shown_by(&mut app, first), 2);
    assert_eq!(shown_by(&mut app, second), 2);
    let mut points = app.world_mut().query::<&PhongPointLight>();
    assert_eq!(points.iter(app.world()).count(), 2, "one bulb per copy");
    // A reload respawns both.
    app.world_mut()
        .resource_mut::<Assets<PhongScene>>()
        .get_mut(&handle)
        .unwrap()
        .lights
        .truncate(1);
    app.update();
    app.update();
    assert_eq!(shown_by(&mut app, first), 1);
    assert_eq!(shown_by(&mut app, second), 1);
    // Despawned and spawned again (a state change): a fresh copy.
    app.world_mut().entity_mut(second).despawn();
    let third = app.world_mut().spawn(PhongSceneRoot::new(handle)).id();
    app.update();
    assert_eq!(shown_by(&mut app, third), 1);
    assert_eq!(points.iter(app.world()).count(), 2);
}

#[test]
fn a_root_whose_handle_changes_shows_the_new_scene() {
    let mut app = scene_app();
    let two = add_scene(&mut app, TWO_LIGHTS);
    let three = add_scene(
        &mut app,
        "(lights: [Point(), Point(), Spot()], toggles: (ambient: false))",
    );
    let root = app.world_mut().spawn(PhongSceneRoot::new(two)).id();
    app.update();
    assert_eq!(shown_by(&mut app, root), 2);
    app.world_mut()
        .get_mut::<PhongSceneRoot>(root)
        .unwrap()
        .scene = three.clone();
    app.update();
    assert_eq!(shown_by(&mut app, root), 3);
    assert_eq!(
        app.world().get::<PhongSceneInstance>(root).unwrap().scene(),
        three.id()
    );
    assert!(!app.world().resource::<LightingToggles>().ambient);
}

#[test]
fn a_reload_keeps_what_was_changed_at_run_time_unless_the_file_changed_it() {
    let mut app = scene_app();
    let handle = add_scene(&mut app, TWO_LIGHTS);
    app.world_mut().spawn(PhongSceneRoot::new(handle.clone()));
    app.update();
    // The user presses 6 (specular off) and 4 (ambient off).
    {
        let mut toggles = app.world_mut().resource_mut::<LightingToggles>();
        toggles.specular = false;
        toggles.ambient = false;
    }
    // The file's lights change, its settings do not: the toggles stay.
    app.world_mut()
        .resource_mut::<Assets<PhongScene>>()
        .get_mut(&handle)
        .unwrap()
        .lights
        .truncate(1);
    app.update();
    app.update();
    let toggles = *app.world().resource::<LightingToggles>();
    assert!(!toggles.specular && !toggles.ambient, "{toggles:?}");
    // Now the file's toggles change: the file's toggles are applied, and the
    // lighting, which the file did not change, is left as the user set it.
    app.world_mut()
        .resource_mut::<PhongGlobalLighting>()
        .two_sided = true;
    app.world_mut()
        .resource_mut::<Assets<PhongScene>>()
        .get_mut(&handle)
        .unwrap()
        .toggles
        .point = false;
    app.update();
    app.update();
    let toggles = *app.world().resource::<LightingToggles>();
    assert!(
        !toggles.point && toggles.specular && toggles.ambient,
        "{toggles:?}"
    );
    assert!(app.world().resource::<PhongGlobalLighting>().two_sided);
}

#[test]
fn a_root_without_settings_leaves_the_resources_alone() {
    let mut app = scene_app();
    let handle = add_scene(
        &mut app,
        "(lighting: (ambient: (0.5, 0.5, 0.5)), toggles: (point: false), shading: (mode: Some(Flat)))",
    );
    let root = app
        .world_mut()
        .spawn(PhongSceneRoot::new(handle).without_settings())
        .id();
    app.update();
    assert!(app.world().get::<PhongSceneInstance>(root).is_some());
    assert_eq!(
        *app.world().resource::<PhongGlobalLighting>(),
        PhongGlobalLighting::default()
    );
    assert_eq!(
        *app.world().resource::<LightingToggles>(),
        LightingToggles::default()
    );
    assert_eq!(
        *app.world().resource::<PhongShading>(),
        PhongShading::default()
    );
}

#[test]
fn what_a_file_leaves_out_is_the_components_default() {
    // The scene format takes its defaults from the components and resources:
    // empty entries spawn exactly `Default::default()`.
    let text = r#"(
        materials: { "m": () },
        objects: [(mesh: Tetrahedron, material: "m")],
        lights: [Point(), Directional(), Spot()],
    )"#;
    let scene = PhongScene::from_ron(text).unwrap();
    let settings = scene.settings();
    assert_eq!(settings.lighting, PhongGlobalLighting::default());
    assert_eq!(settings.shading, PhongShading::default());
    assert_eq!(settings.toggles, LightingToggles::default());
    let mut app = scene_app();
    let root = app
        .world_mut()
        .spawn((Transform::default(), Visibility::default()))
        .id();
    let spawned = scene.spawn(app.world_mut(), root);
    let world = app.world();
    let handle = &world
        .get::<MeshMaterial3d<PhongMaterial>>(spawned[0])
        .unwrap()
        .0;
    let material = world
        .resource::<Assets<PhongMaterial>>()
        .get(handle)
        .unwrap();
    // All but the colour indices: a material naming none gets a ramp after
    // the default palette's 256 entries, 32 + 16 steps (256, 288, 304).
    assert_eq!(
        material.color_indices,
        bevy_phong::reference::color_index::ColorIndices::new(256.0, 288.0, 304.0)
    );
    assert_eq!(
        PhongMaterial {
            color_indices: default(),
            ..material.clone()
        },
        PhongMaterial::default()
    );
    assert_eq!(settings.palette.colors.len(), 256 + 49);
    assert_eq!(
        *world.get::<PhongPointLight>(spawned[1]).unwrap(),
        PhongPointLight::default()
    );
    assert_eq!(
        world.get::<Transform>(spawned[1]).unwrap().translation,
        Vec3::ZERO
    );
    assert_eq!(
        *world.get::<PhongDirectionalLight>(spawned[2]).unwrap(),
        PhongDirectionalLight::default()
    );
    assert_eq!(
        *world.get::<PhongSpotLight>(spawned[3]).unwrap(),
        PhongSpotLight::default()
    );
    // The one default of the format's own: lights in files point straight
    // down (a component has no direction, its transform's -Z by default).
    let down = world.get::<Transform>(spawned[3]).unwrap().forward();
    assert_close3(down.as_vec3(), Vec3::NEG_Y, 1e-6);
}

#[test]
fn the_every_field_scene_parses_and_its_defaults_are_the_documented_ones() {
    let text = include_str!("../../assets/scenes/every_field.phong.ron");
    let scene = PhongScene::from_ron(text).expect("valid");
    // The file writes out every default: they must be what the code uses.
    let defaults = PhongScene::default();
    assert_eq!(scene.camera, defaults.camera);
    assert_eq!(scene.lighting, defaults.lighting);
    assert_eq!(scene.shading, defaults.shading);
    assert_eq!(scene.toggles, defaults.toggles);
    assert_eq!(scene.palette, defaults.palette);
    assert_eq!(
        scene.materials["default"],
        bevy_phong::scene::SceneMaterial::default()
    );
    assert_eq!(scene.objects.len(), 7);
    assert!(scene.objects[0].cast_shadows && scene.objects[0].receive_shadows);
    assert_eq!(scene.lights.len(), 3);
    assert_eq!(
        scene.lights[1],
        SceneLight::Directional(bevy_phong::scene::SceneDirectionalLight::default())
    );
}

#[test]
fn files_of_older_versions_keep_loading() {
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/old");
    let mut files: Vec<_> = std::fs::read_dir(&folder)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.to_string_lossy().ends_with(".phong.ron"))
        .collect();
    files.sort();
    // The first room, its BOM copy, and eight every_field versions.
    assert_eq!(files.len(), 10, "{files:?}");
    let mut rooms = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let scene = PhongScene::from_ron(&text)
            .unwrap_or_else(|e| panic!("{} no longer loads: {e}", path.display()));
        if path.to_string_lossy().contains("room_e1ed734") {
            rooms.push(scene);
        }
    }
    // The byte-order mark changes nothing.
    assert_eq!(rooms.len(), 2);
    assert_eq!(rooms[0], rooms[1]);
}

#[test]
fn a_file_names_its_version_and_a_newer_one_is_refused() {
    let v1 = PhongScene::from_ron("(version: 1)").unwrap();
    assert_eq!(v1.version.0, 1);
    // A file without a version is read as the current one, 1.
    assert_eq!(PhongScene::from_ron("()").unwrap().version.0, 1);
    assert_eq!(PhongScene::FORMAT_VERSION, 1);
    let problem = the_problem("(version: 2)");
    assert!(
        problem.contains("version 2") && problem.contains("version 1 to 1"),
        "{problem}"
    );
    let problem = the_problem("(version: 0)");
    assert!(problem.contains("version 0"), "{problem}");
    // A byte-order mark before a syntax error: the position is still the
    // one an editor shows (line 1, column 2 is the `x`).
    match PhongScene::from_ron("\u{feff}(x: 1)") {
        Err(SceneError::Syntax { line, column, .. }) => assert_eq!((line, column), (1, 2)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_old_optional_syntax_is_refused_with_the_fix() {
    // `Some((r, g, b))`, what older files wrote, now reads as a tuple in a
    // tuple: the error says how to write it.
    let Err(SceneError::Syntax { message, line, .. }) = PhongScene::from_ron(
        "(lights: [\n    Point(position: (0, 1, 0), diffuse: Some((1, 0.5, 0))),\n])",
    ) else {
        panic!("refused")
    };
    assert_eq!(line, 2);
    assert!(message.contains("`Some(1.0, 0.5, 0.0)`, not"), "{message}");
    // Another syntax error says nothing of it.
    let Err(SceneError::Syntax { message, .. }) =
        PhongScene::from_ron("(lights: [Point(position: (0, 1, ]))")
    else {
        panic!("refused")
    };
    assert!(!message.contains("Some("), "{message}");
}

#[test]
fn cascades_in_a_scene_file_become_bevys_cascade_config() {
    use bevy::light::CascadeShadowConfig;
    // Bevy's builder: one cascade reaches the maximum distance; n cascades
    // from the first bound f to the maximum m grow by (m / f)^(1 / (n - 1)):
    // three from 1 to 100 end at 1, 10 and 100.
    let scene = PhongScene::from_ron(
        "(lights: [
            Directional(shadows: true, cascades: Some(count: 1, maximum_distance: 15.0)),
            Directional(cascades: Some(count: 3, first_far_bound: 1.0, maximum_distance: 100.0)),
            Directional(),
        ])",
    )
    .unwrap();
    let mut app = crate::ecs::app_with(bevy_phong::PhongLightingPlugin::default());
    app.init_asset::<Image>().init_asset::<PhongMaterial>();
    let root = app
        .world_mut()
        .spawn((Transform::default(), Visibility::default()))
        .id();
    let spawned = scene.spawn(app.world_mut(), root);
    let bounds = |i: usize| {
        app.world()
            .get::<CascadeShadowConfig>(spawned[i])
            .map(|c| c.bounds.clone())
    };
    assert_eq!(bounds(0), Some(vec![15.0]));
    let three = bounds(1).expect("a config");
    for (got, want) in three.iter().zip([1.0, 10.0, 100.0]) {
        assert!((got - want).abs() < 1e-3, "{three:?}");
    }
    // None: Bevy's own default for a light without a config.
    assert_eq!(bounds(2), None);

    // What Bevy's builder would panic on is refused, naming the light.
    for (cascades, says) in [
        ("count: 0", "0 cascades"),
        ("count: 5", "5 cascades"),
        ("maximum_distance: 0.05", "more than 0.1"),
        (
            "count: 2, first_far_bound: 20.0, maximum_distance: 15.0",
            "first cascade",
        ),
        ("count: 2, first_far_bound: 0.0", "first cascade"),
    ] {
        let problem = the_problem(&format!(
            "(lights: [Point(), Directional(cascades: Some({cascades}))])"
        ));
        assert!(problem.starts_with("lights[1]: cascades"), "{problem}");
        assert!(problem.contains(says), "{cascades}: {problem}");
    }
}

#[test]
#[cfg_attr(
    feature = "uniform_buffers",
    ignore = "400 bulbs; the uniform buffers hold 128"
)]
fn the_many_lights_scene_puts_its_bulbs_in_a_light_grid() {
    let text = include_str!("../../assets/scenes/many_lights.phong.ron");
    let scene = PhongScene::from_ron(text).expect("valid");
    assert_eq!(scene.lights.len(), 400);
    let mut app = crate::ecs::app_with(bevy_phong::PhongLightingPlugin::default());
    app.init_asset::<Image>().init_asset::<PhongMaterial>();
    let root = app
        .world_mut()
        .spawn((Transform::default(), Visibility::default()))
        .id();
    scene.spawn(app.world_mut(), root);
    app.update();
    let gathered = app.world().resource::<bevy_phong::PhongGatheredLights>();
    assert_eq!(gathered.lights().len(), 400);
    assert!(
        gathered
            .lights()
            .iter()
            .all(|l| l.range == 1.1 && l.smooth_range)
    );
    let mut grid = bevy_phong::tools::gpu::LightGrid::default();
    gathered.build_grid(&mut grid, &mut Vec::new());
    assert_ne!(grid.dims, UVec3::ZERO);
    // Bulbs 0.35 above the floor reach sqrt(1.1^2 - 0.35^2) = 1.04 along it:
    // about pi 1.04^2 / 0.8^2 = 5.3 of them light a floor point. The grid
    // must list far fewer than the 400 for the floor points under the bulbs.
    let mut listed = 0;
    for i in 0..=40 {
        for j in 0..=40 {
            let p = Vec3::new(-8.0 + 0.4 * i as f32, 0.0, -8.0 + 0.4 * j as f32);
            listed += grid.lights_at(p).len();
        }
    }
    let mean = listed as f64 / (41.0 * 41.0);
    assert!(mean < 40.0, "{mean} lights per floor point");
}

/// The problems `text` is rejected for, one per line.
fn the_problem(text: &str) -> String {
    match PhongScene::from_ron(text) {
        Err(SceneError::Invalid(problems)) => problems.join("\n"),
        other => panic!("expected an invalid scene, got {other:?}"),
    }
}

#[test]
fn what_would_exhaust_memory_is_rejected_naming_the_limit() {
    use bevy_phong::scene::limits;
    let object = |mesh: &str| {
        format!(r#"(materials: {{ "m": () }}, objects: [(mesh: {mesh}, material: "m")])"#)
    };
    // (2^20 + 1) (2^20 + 1) vertices: the 32 GB sphere that used to abort.
    let problem = the_problem(&object(
        "Sphere(radius: 1, sectors: 1048576, stacks: 1048576)",
    ));
    assert!(
        problem.contains("1099513724929 vertices")
            && problem.contains(&limits::MAX_MESH_VERTICES.to_string()),
        "{problem}"
    );
    // u32::MAX segments: counted in 64 bits, no overflow.
    let problem = the_problem(&object(
        "Cylinder(radius: 1, height: 1, resolution: 4294967295)",
    ));
    assert!(problem.contains("17179869184 vertices"), "{problem}");
    let problem = the_problem(&object("Plane(size: (1, 1), subdivisions: 2000)"));
    assert!(problem.contains("4008004 vertices"), "{problem}");
    // Many meshes under the per-mesh limit, over the per-scene one: 5 spheres
    // of 1025 * 1001 = 1 026 025 vertices are 5 130 125.
    let sphere = r#"(mesh: Sphere(radius: 1, sectors: 1024, stacks: 1000), material: "m")"#;
    let five = format!(
        r#"(materials: {{ "m": () }}, objects: [{}])"#,
        [sphere; 5].join(", ")
    );
    let problem = the_problem(&five);
    assert!(
        problem.contains("5130125 vertices in all")
            && problem.contains(&limits::MAX_SCENE_VERTICES.to_string()),
        "{problem}"
    );
    // An image beyond the limit.
    let problem = the_problem("(camera: (size: (20000, 100)))");
    assert!(problem.contains("16384"), "{problem}");
    // Coordinates: 1e39 is not a finite f32; 1e7 is finite but absurd.
    let problem = the_problem(&object("Cube(size: (1e39, 1, 1))"));
    assert!(
        problem.contains("positive finite sizes up to 1000000"),
        "{problem}"
    );
    let problem = the_problem("(lights: [Point(position: (1e7, 0, 0))])");
    assert!(problem.contains("beyond ±1000000"), "{problem}");
    let problem = the_problem("(camera: (position: (0, 0, 1e7)))");
    assert!(problem.contains("within ±1000000"), "{problem}");
}

#[test]
fn asset_paths_must_stay_in_the_asset_folder() {
    use bevy_phong::scene::asset_path_problem;
    for good in [
        "models/duck.glb",
        "./a.png",
        "a/../b.png",
        "models/duck.glb#Mesh0/Primitive0",
    ] {
        assert_eq!(asset_path_problem(good), None, "{good}");
    }
    for (bad, why) in [
        ("../secret.png", "climbs out"),
        ("models/../../x.glb", "climbs out"),
        ("/etc/passwd", "absolute"),
        ("embedded://bevy_phong/x.wgsl", "asset source"),
        ("", "empty"),
        ("models/..", "names no file"),
    ] {
        let problem = asset_path_problem(bad).unwrap_or_else(|| panic!("{bad} accepted"));
        assert!(problem.contains(why), "{bad}: {problem}");
    }
    let problem = the_problem(r#"(materials: { "m": (texture: Some("../../outside.png")) })"#);
    assert!(
        problem.contains("outside.png") && problem.contains("climbs out"),
        "{problem}"
    );
}

#[test]
fn an_invalid_reload_keeps_the_last_good_scene_and_a_fix_respawns_it() {
    use bevy::asset::AssetLoadFailedEvent;
    use bevy_phong::scene::PhongSceneLoader;
    let dir = std::env::temp_dir().join(format!("bevy_phong_reload_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("s.phong.ron");
    std::fs::write(&file, TWO_LIGHTS).unwrap();

    #[derive(Resource, Default)]
    struct Failures(Vec<String>);
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin {
            file_path: dir.to_string_lossy().into_owned(),
            ..default()
        },
    ))
    .init_asset::<Mesh>()
    .init_asset::<Image>()
    .init_asset::<PhongMaterial>()
    .init_asset::<PhongScene>()
    .init_asset_loader::<PhongSceneLoader>()
    .init_resource::<PhongGlobalLighting>()
    .init_resource::<PhongShading>()
    .init_resource::<LightingToggles>()
    .init_resource::<Failures>()
    .add_systems(
        Update,
        (
            (mark_reloaded_phong_scenes, spawn_phong_scenes).chain(),
            |mut failed: MessageReader<AssetLoadFailedEvent<PhongScene>>,
             mut failures: ResMut<Failures>| {
                failures
                    .0
                    .extend(failed.read().map(|f| f.error.to_string()));
            },
        ),
    );
    let handle: Handle<PhongScene> = app.world().resource::<AssetServer>().load("s.phong.ron");
    let root = app.world_mut().spawn(PhongSceneRoot::new(handle)).id();
    let run_until = |app: &mut App, done: &dyn Fn(&mut App) -> bool| {
        for _ in 0..2000 {
            app.update();
            if done(app) {
                return;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        panic!("timed out");
    };
    run_until(&mut app, &|app| shown_by(app, root) == 2);

    // The file breaks (line 3, column 32: a `]` where a number should be).
    std::fs::write(
        &file,
        "(\n    lights: [\n        Point(position: (0, 1, ]),\n    ],\n)",
    )
    .unwrap();
    app.world().resource::<AssetServer>().reload("s.phong.ron");
    run_until(&mut app, &|app| {
        !app.world().resource::<Failures>().0.is_empty()
    });
    for _ in 0..20 {
        app.update();
    }
    // Bevy tries a reload twice (the handle's loader, then any loader), each
    // failure with the file, line and column (`report_failed_phong_scenes`
    // warns once for both: the `warnings` tests count it).
    let failures = &app.world().resource::<Failures>().0;
    assert!(!failures.is_empty() && failures.len() <= 2, "{failures:?}");
    assert!(failures[0].contains("s.phong.ron:3:32"), "{}", failures[0]);
    assert_eq!(shown_by(&mut app, root), 2, "the last good scene stays");

    // Fixed: the new scene replaces it.
    std::fs::write(&file, "(lights: [Spot()])").unwrap();
    app.world().resource::<AssetServer>().reload("s.phong.ron");
    run_until(&mut app, &|app| shown_by(app, root) == 1);
    let mut spots = app.world_mut().query::<&PhongSpotLight>();
    assert_eq!(spots.iter(app.world()).count(), 1);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn fog_in_a_scene_file_becomes_bevys_fog() {
    let scene = PhongScene::from_ron(
        "(fog: Some(color: (0.5, 0.6, 0.7), falloff: ExponentialSquared(density: 0.2)))",
    )
    .unwrap();
    let fog = scene.fog.expect("fog").to_component();
    assert_eq!(fog.color, Color::srgba(0.5, 0.6, 0.7, 1.0));
    assert!(matches!(
        fog.falloff,
        bevy::pbr::FogFalloff::ExponentialSquared { density } if density == 0.2
    ));
    // A linear fog must end after it starts.
    let problem = the_problem("(fog: Some(color: (1, 1, 1), falloff: Linear(start: 5, end: 2)))");
    assert!(problem.contains("start < end"), "{problem}");
}

#[test]
fn every_fog_falloff_reads_from_a_file_and_crosses_to_bevy_and_back() {
    // One enum for the reference and the files (`reference::fog::FogFalloff`),
    // Bevy's beside it: each variant written in a file, turned into Bevy's
    // `DistanceFog` and back must be the variant with the file's numbers.
    use bevy::pbr::FogFalloff as Bevy;
    use bevy_phong::reference::fog::FogFalloff;
    let cases = [
        (
            "Linear(start: 5, end: 20)",
            FogFalloff::Linear {
                start: 5.0,
                end: 20.0,
            },
        ),
        (
            "Exponential(density: 0.25)",
            FogFalloff::Exponential { density: 0.25 },
        ),
        (
            "ExponentialSquared(density: 0.5)",
            FogFalloff::ExponentialSquared { density: 0.5 },
        ),
        (
            "Atmospheric(extinction: (0.1, 0.2, 0.3), inscattering: (0.4, 0.5, 0.75))",
            FogFalloff::Atmospheric {
                extinction: Vec3::new(0.1, 0.2, 0.3),
                inscattering: Vec3::new(0.4, 0.5, 0.75),
            },
        ),
    ];
    for (text, expected) in cases {
        let scene =
            PhongScene::from_ron(&format!("(fog: Some(color: (1, 1, 1), falloff: {text}))"))
                .unwrap_or_else(|e| panic!("{text}: {e}"));
        let fog = scene.fog.expect("fog");
        assert_eq!(fog.falloff, expected, "{text}");
        let bevy = fog.to_component().falloff;
        let same_in_bevy = match (&bevy, expected) {
            (Bevy::Linear { start, end }, FogFalloff::Linear { start: s, end: e }) => {
                (*start, *end) == (s, e)
            }
            (Bevy::Exponential { density }, FogFalloff::Exponential { density: d })
            | (
                Bevy::ExponentialSquared { density },
                FogFalloff::ExponentialSquared { density: d },
            ) => *density == d,
            (
                Bevy::Atmospheric {
                    extinction,
                    inscattering,
                },
                FogFalloff::Atmospheric {
                    extinction: e,
                    inscattering: i,
                },
            ) => (*extinction, *inscattering) == (e, i),
            _ => false,
        };
        assert!(same_in_bevy, "{text} became {bevy:?}");
        assert_eq!(FogFalloff::from(&bevy), expected, "{text} back from Bevy");
    }
    // A negative extinction is refused like a negative density.
    let problem = the_problem(
        "(fog: Some(color: (1, 1, 1), falloff: Atmospheric(extinction: (-1, 0, 0), inscattering: (0, 0, 0))))",
    );
    assert!(problem.contains("densities >= 0"), "{problem}");
}

#[test]
fn an_optional_colour_is_written_as_some_of_its_channels() {
    // RON's unwrapped newtype variants: `Some(r, g, b)`, as `every_field`
    // says; `Some((r, g, b))` is a syntax error.
    let scene =
        PhongScene::from_ron("(lights: [Point(position: (0, 1, 0), diffuse: Some(1, 0.5, 0))])")
            .expect("Some(r, g, b) parses");
    let SceneLight::Point(point) = &scene.lights[0] else {
        panic!("a point light");
    };
    assert_eq!(
        point.light.diffuse_color.map(srgb_of),
        Some([1.0, 0.5, 0.0])
    );
    assert!(
        PhongScene::from_ron("(lights: [Point(position: (0, 1, 0), diffuse: Some((1, 0.5, 0)))])")
            .is_err()
    );
}

/// The committed scenes under `assets/scenes/` (the exercises are
/// `crate::exercises::EXERCISES`), by name: what the tests read and render
/// each of.
pub(crate) const COMMITTED_SCENES: [(&str, &str); 8] = [
    ("room", include_str!("../../assets/scenes/room.phong.ron")),
    (
        "every_field",
        include_str!("../../assets/scenes/every_field.phong.ron"),
    ),
    (
        "many_lights",
        include_str!("../../assets/scenes/many_lights.phong.ron"),
    ),
    ("fog", include_str!("../../assets/scenes/fog.phong.ron")),
    (
        "color_index",
        include_str!("../../assets/scenes/color_index.phong.ron"),
    ),
    (
        "color_control",
        include_str!("../../assets/scenes/color_control.phong.ron"),
    ),
    (
        "back_material",
        include_str!("../../assets/scenes/back_material.phong.ron"),
    ),
    (
        "flat_last_vertex",
        include_str!("../../assets/scenes/flat_last_vertex.phong.ron"),
    ),
];

#[test]
fn every_committed_scene_is_written_back_as_it_was_read() {
    // `to_ron` writes what `from_ron` reads back to the same value.
    for (name, text) in COMMITTED_SCENES
        .into_iter()
        .chain(crate::exercises::EXERCISES)
    {
        let scene = PhongScene::from_ron(text).expect("a committed scene");
        let written = scene.to_ron().expect("it serializes");
        let back = PhongScene::from_ron(&written)
            .unwrap_or_else(|e| panic!("{name}: the written file does not parse: {e}\n{written}"));
        assert_eq!(back, scene, "{name}");
    }
}

#[test]
fn a_captured_scene_has_the_values_changed_at_run_time() {
    use bevy_phong::scene::{PhongSceneItem, SceneTransform};
    let scene = PhongScene::from_ron(
        r#"(
            materials: { "m": (texture: Some("textures/wood.png")), "n": () },
            objects: [
                (mesh: Cube(size: (1, 1, 1)), material: "m"),
                (mesh: Cube(size: (1, 1, 1)), material: "n"),
            ],
            lights: [Point(position: (0, 3, 0)), Spot(position: (0, 2, 0), direction: (0, -1, 0))],
        )"#,
    )
    .unwrap();
    let mut app = scene_app();
    let root = app
        .world_mut()
        .spawn((Transform::default(), Visibility::default()))
        .id();
    let spawned = scene.spawn(app.world_mut(), root);
    let world = app.world_mut();
    // The first object's material, the point light, the spot light and the
    // second object's place change; so do the toggles.
    let handle = world
        .get::<MeshMaterial3d<PhongMaterial>>(spawned[0])
        .unwrap()
        .0
        .clone();
    world
        .resource_mut::<Assets<PhongMaterial>>()
        .get_mut(&handle)
        .unwrap()
        .diffuse = Color::srgb(0.1, 0.2, 0.3);
    world
        .get_mut::<PhongPointLight>(spawned[2])
        .unwrap()
        .intensity = 0.5;
    world.get_mut::<Transform>(spawned[2]).unwrap().translation = Vec3::new(1.0, 2.0, 3.0);
    {
        let mut spot = world.get_mut::<PhongSpotLight>(spawned[3]).unwrap();
        spot.cutoff_angle = 20f32.to_radians();
        spot.exponent = 4.0;
    }
    *world.get_mut::<Transform>(spawned[1]).unwrap() =
        Transform::from_xyz(4.0, 0.0, 0.0).with_rotation(Quat::from_rotation_y(90f32.to_radians()));
    world.resource_mut::<LightingToggles>().0.specular = false;
    assert_eq!(
        world.get::<PhongSceneItem>(spawned[3]),
        Some(&PhongSceneItem::Light(1))
    );

    let captured = scene.captured(world, root);
    let m = &captured.materials["m"];
    assert_close3(
        Vec3::from_array(srgb_of(m.material.diffuse)),
        Vec3::new(0.1, 0.2, 0.3),
        1e-6,
    );
    assert_eq!(m.texture.as_deref(), Some("textures/wood.png"));
    assert_eq!(captured.materials["n"], scene.materials["n"]);
    let SceneLight::Point(point) = &captured.lights[0] else {
        panic!("a point light");
    };
    assert_eq!(point.light.intensity, 0.5);
    assert_eq!(point.position, [1.0, 2.0, 3.0]);
    let SceneLight::Spot(spot) = &captured.lights[1] else {
        panic!("a spot light");
    };
    assert_eq!(spot.light.cutoff_angle, 20f32.to_radians());
    assert_eq!(spot.light.exponent, 4.0);
    assert_close3(Vec3::from_array(spot.direction), Vec3::NEG_Y, 1e-6);
    // 90 degrees about Y, written as degrees about X, Y, Z.
    let t: &SceneTransform = &captured.objects[1].transform;
    assert_eq!(t.translation, [4.0, 0.0, 0.0]);
    assert_close3(
        Vec3::from_array(t.rotation_degrees),
        Vec3::new(0.0, 90.0, 0.0),
        1e-3,
    );
    assert!(!captured.toggles.specular);
    // What is written reads back as the captured scene.
    let back = PhongScene::from_ron(&captured.to_ron().unwrap()).unwrap();
    assert_eq!(back, captured);
}

#[test]
fn a_material_crosses_a_file_and_back_with_every_value() {
    // Every field away from its default, in a literal without `..default()`
    // (a field added to the material must be added here too, and the file
    // format must carry it for the last assertion to hold). The maps are
    // handles, which a file holds as paths: none here, their paths below.
    use bevy_phong::{reference::color_index::ColorIndices, scene::SceneMaterial};
    let material = PhongMaterial {
        ambient: Color::srgb(0.125, 0.25, 0.375),
        diffuse: Color::srgb(0.5, 0.625, 0.75),
        specular: Color::srgb(0.875, 0.0625, 0.1875),
        shininess: 7.5,
        emissive: Color::srgb(0.3125, 0.4375, 0.5625),
        diffuse_texture: None,
        normal_map: None,
        emissive_texture: None,
        specular_texture: None,
        occlusion_texture: None,
        occlusion_strength: 0.625,
        occlusion_channel: bevy::mesh::UvChannel::Uv1,
        // (Its texture is the file's `metallic_roughness_texture` path.)
        metallic_roughness: Some(bevy_phong::PhongMetallicRoughness {
            texture: Handle::default(),
            base_color: Color::srgb(0.25, 0.5, 0.125),
            metallic: 0.75,
            roughness: 0.375,
            dielectric_reflectance: Color::srgb(0.0625, 0.125, 0.25),
            ambient_factor: 0.5,
        }),
        alpha_mode: AlphaMode::Mask(0.25),
        specular_model: SpecularModel::Blinn,
        double_sided: true,
        color_indices: ColorIndices {
            ambient: 3.0,
            diffuse: 9.0,
            specular: 20.0,
        },
        shading: ShadingMode::Flat,
        flat_vertex_normals: true,
        ignore_vertex_colors: true,
        vertex_color_mode: bevy_phong::VertexColorMode::AmbientAndDiffuse,
        uv_transform: bevy::math::Affine2::from_cols_array(&[0.5, 0.25, -0.25, 2.0, 0.125, -1.5]),
        pinned: PinnedShading {
            viewer: Some(ViewerModel::Infinite),
            interpolation: Some(PhongInterpolation::Perspective),
            color_control: Some(ColorControl::SingleColor),
        },
        back: Some(PhongBackMaterial {
            ambient: Color::srgb(0.1, 0.2, 0.3),
            diffuse: Color::srgb(0.4, 0.5, 0.6),
            specular: Color::srgb(0.7, 0.8, 0.9),
            shininess: 7.5,
            emissive: Color::srgb(0.05, 0.0, 0.1),
            color_indices: Some(ColorIndices {
                ambient: 30.0,
                diffuse: 40.0,
                specular: 50.0,
            }),
        }),
    };
    assert_ne!(material, PhongMaterial::default());
    let mut file = SceneMaterial::from(&material);
    file.texture = Some("textures/checker.png".into());
    file.normal_map = Some("textures/normal.png".into());
    file.emissive_texture = Some("textures/glow.png".into());
    file.specular_texture = Some("textures/shine.png".into());
    file.occlusion_texture = Some("textures/occlusion.png".into());
    file.metallic_roughness_texture = Some("textures/metal_rough.png".into());
    let scene = PhongScene {
        materials: [("m".to_string(), file)].into_iter().collect(),
        ..default()
    };
    let text = scene.to_ron().expect("writes");
    let read = PhongScene::from_ron(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let read = &read.materials["m"];
    assert_eq!(read.to_material_values(), material, "{text}");
    let paths: Vec<_> = read.map_paths().into_iter().map(|(_, p)| p).collect();
    assert_eq!(
        paths,
        [
            Some("textures/checker.png"),
            Some("textures/normal.png"),
            Some("textures/glow.png"),
            Some("textures/shine.png"),
            Some("textures/occlusion.png"),
            Some("textures/metal_rough.png"),
        ]
    );
}

#[test]
fn a_file_takes_every_alpha_mode_and_a_cutoff_only_for_a_mask() {
    use bevy_phong::scene::SceneMaterial;
    let material = |text: &str| -> SceneMaterial {
        let scene = PhongScene::from_ron(&format!("(materials: {{ \"m\": {text} }})")).unwrap();
        scene.materials["m"].clone()
    };
    for (text, mode) in [
        ("()", AlphaMode::Opaque),
        // As files wrote a mask before `alpha_mode`.
        ("(alpha_cutoff: Some(0.25))", AlphaMode::Mask(0.25)),
        ("(alpha_mode: Some(Mask))", AlphaMode::Mask(0.5)),
        (
            "(alpha_mode: Some(Mask), alpha_cutoff: Some(0.75))",
            AlphaMode::Mask(0.75),
        ),
        ("(alpha_mode: Some(Blend))", AlphaMode::Blend),
        (
            "(alpha_mode: Some(Premultiplied))",
            AlphaMode::Premultiplied,
        ),
        ("(alpha_mode: Some(Add))", AlphaMode::Add),
        ("(alpha_mode: Some(Multiply))", AlphaMode::Multiply),
        (
            "(alpha_mode: Some(AlphaToCoverage))",
            AlphaMode::AlphaToCoverage,
        ),
    ] {
        let m = material(text);
        assert_eq!(m.to_alpha_mode(), mode, "{text}");
        // And back: the material's mode written as the file gives it.
        let values = m.to_material_values();
        assert_eq!(values.alpha_mode, mode, "{text}");
        assert_eq!(SceneMaterial::from(&values).to_alpha_mode(), mode, "{text}");
    }
    // from_ron validates: the contradiction is refused, naming it.
    match PhongScene::from_ron(
        r#"(materials: { "m": (alpha_mode: Some(Blend), alpha_cutoff: Some(0.5)) })"#,
    ) {
        Err(SceneError::Invalid(problems)) => {
            assert_eq!(problems.len(), 1, "{problems:#?}");
            assert!(
                problems[0].contains("alpha_cutoff is a mask's"),
                "{problems:#?}"
            );
        }
        other => panic!("expected the contradiction to be refused, got {other:?}"),
    }
}

#[test]
fn a_material_reads_its_back_material_and_writes_it_back() {
    // glMaterial(GL_BACK) in a file: the back's own fields, the others at
    // their defaults (the front's), written back as read; an unknown field
    // in it is an error.
    let text = r#"(
        materials: {
            "two_faced": (diffuse: (0.9, 0.1, 0.1), double_sided: true,
                          back: Some(diffuse: (0.1, 0.2, 0.9), shininess: 4.0)),
            "plain": (),
        },
        lighting: (two_sided: true),
    )"#;
    let scene = PhongScene::from_ron(text).unwrap();
    let m = scene.materials["two_faced"].to_material_values();
    let back = m.back.expect("a back material");
    assert_eq!(back.diffuse, Color::srgb(0.1, 0.2, 0.9));
    assert_eq!(back.shininess, 4.0);
    assert_eq!(back.ambient, PhongBackMaterial::default().ambient);
    assert_eq!(back.color_indices, None);
    assert!(
        m.key()
            .in_scene(bevy_phong::PhongSceneKey::new(default(), true))
            .back_material()
    );
    // One-sided lighting: no back material in the pipeline.
    assert!(!m.key().back_material());
    assert_eq!(scene.materials["plain"].to_material_values().back, None);
    let written = scene.to_ron().unwrap();
    assert_eq!(written.matches("back:").count(), 1, "{written}");
    assert_eq!(
        PhongScene::from_ron(&written).unwrap().materials,
        scene.materials
    );
    let problem = PhongScene::from_ron(r#"(materials: { "m": (back: Some(colour: (1, 0, 0))) })"#)
        .unwrap_err()
        .to_string();
    assert!(problem.contains("colour"), "{problem}");
}
