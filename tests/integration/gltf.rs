//! glTF scenes converted as they load: real files nobody here made (the
//! Khronos sample models in `assets/models/khronos`), their materials
//! checked by hand against the files' factors, one drawn on the GPU and
//! compared with the CPU renderer; the light mapping on a small file of
//! `KHR_lights_punctual` lights.

use bevy::{
    asset::AssetPlugin,
    gltf::{GltfAssetLabel, GltfMaterialName},
    image::{CompressedImageFormatSupport, CompressedImageFormats},
    prelude::*,
};
use bevy_phong::{
    interop::{
        GltfScope, PhongGltf, PhongGltfPlugin,
        gltf::{GltfPhongMaterial, REFERENCE_ILLUMINANCE},
    },
    prelude::*,
};
use bevy_phong_scanline::headless::{Frame, HeadlessRenderer, cpu_only_plugins, default_plugins};

use crate::{assert_close, assert_close3};

pub(crate) const ASSETS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets");

/// An app that loads glTF files from `assets/` and converts them, no GPU.
pub(crate) fn gltf_app(scope: GltfScope) -> App {
    gltf_app_in(std::path::Path::new(ASSETS), scope)
}

/// An app that loads glTF files from the asset folder `folder` and
/// converts them, no GPU (the glTF fuzz's too).
pub(crate) fn gltf_app_in(folder: &std::path::Path, scope: GltfScope) -> App {
    let mut app = App::new();
    app.insert_resource(CompressedImageFormatSupport(CompressedImageFormats::NONE))
        .add_plugins((
            cpu_only_plugins().set(AssetPlugin {
                file_path: folder.to_string_lossy().into_owned(),
                ..default()
            }),
            PhongPlugin::default(),
            PhongGltfPlugin { scope, ..default() },
        ));
    app.finish();
    app.cleanup();
    app
}

/// A GPU renderer of `width` × `height` that loads glTF files from
/// `assets/` and converts them (`None`, counted, where there is no GPU and
/// the GPU checks are skipped).
pub(crate) fn gltf_renderer(width: u32, height: u32) -> Option<HeadlessRenderer> {
    let mut app = App::new();
    app.add_plugins((
        default_plugins().set(AssetPlugin {
            file_path: ASSETS.into(),
            ..default()
        }),
        PhongPlugin::default(),
        PhongGltfPlugin::default(),
    ));
    crate::parity::or_skip(HeadlessRenderer::from_app(app, width, height))
}

/// Spawns scene 0 of `path` under a root with `extra`, and runs the app
/// until its meshes are there.
pub(crate) fn spawn_scene(app: &mut App, path: &str, extra: impl Bundle) -> Entity {
    let handle = app
        .world()
        .resource::<AssetServer>()
        .load(GltfAssetLabel::Scene(0).from_asset(path.to_string()));
    let world = app.world_mut();
    let before = world.query::<&Mesh3d>().iter(world).count();
    let root = world.spawn((WorldAssetRoot(handle), extra)).id();
    for _ in 0..2000 {
        app.update();
        let world = app.world_mut();
        let meshes = world.query::<&Mesh3d>().iter(world).count();
        if meshes > before {
            // The materials and textures too.
            for _ in 0..50 {
                app.update();
            }
            return root;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    panic!("{path} did not load");
}

/// The Phong materials the scene's primitives are drawn with.
fn drawn_materials(app: &mut App) -> Vec<(Option<String>, PhongMaterial)> {
    let world = app.world_mut();
    let mut q = world.query::<(&MeshMaterial3d<PhongMaterial>, Option<&GltfMaterialName>)>();
    let handles: Vec<_> = q
        .iter(world)
        .map(|(m, name)| (name.map(|n| n.0.clone()), m.0.clone()))
        .collect();
    let materials = world.resource::<Assets<PhongMaterial>>();
    handles
        .into_iter()
        .map(|(name, h)| (name, materials.get(&h).expect("loaded").clone()))
        .collect()
}

fn rgb(c: Color) -> Vec3 {
    let c = c.to_linear();
    Vec3::new(c.red, c.green, c.blue)
}

#[test]
fn the_box_is_a_rough_red_metal() {
    // Box.gltf: baseColorFactor (0.8, 0, 0, 1), no metallicFactor or
    // roughnessFactor: glTF's defaults, both 1. A metal: K_D = base (1 - 1)
    // = 0, F0 = base = (0.8, 0, 0); alpha = 1^2 = 1, n = 2/1 - 2 = 0, kept
    // at 1; K_S = F0 (1 + 8)/8 = (0.9, 0, 0).
    // Box.glb is the same file in the binary container.
    for path in ["models/khronos/Box.gltf", "models/khronos/Box.glb"] {
        let mut app = gltf_app(GltfScope::All);
        spawn_scene(&mut app, path, ());
        let materials = drawn_materials(&mut app);
        assert_eq!(
            materials.len(),
            1,
            "{path}: one primitive, drawn with PhongMaterial"
        );
        let (_, m) = &materials[0];
        assert_close3(rgb(m.diffuse), Vec3::ZERO, 1e-6);
        assert_close3(rgb(m.ambient), Vec3::ZERO, 1e-6);
        assert_close3(rgb(m.specular), Vec3::new(0.9, 0.0, 0.0), 1e-6);
        assert_close(m.shininess, 1.0, 0.0);
        assert_eq!(m.specular_model, SpecularModel::Blinn);
        assert_close3(rgb(m.emissive), Vec3::ZERO, 0.0);
        // No StandardMaterial left, no Bevy light.
        let world = app.world_mut();
        let standard = world
            .query::<&MeshMaterial3d<StandardMaterial>>()
            .iter(world)
            .count();
        assert_eq!(standard, 0, "{path}");
    }
}

#[test]
fn the_duck_is_a_rough_textured_dielectric() {
    // Duck.gltf, material "blinn3-fx": a baseColorTexture, metallicFactor 0,
    // roughness 1 (default): K_D = K_A = (1, 1, 1) times the texture;
    // F0 = 0.04, n = 1, K_S = 0.04 x 9/8 = 0.045.
    let mut app = gltf_app(GltfScope::All);
    spawn_scene(&mut app, "models/khronos/Duck.gltf", ());
    let materials = drawn_materials(&mut app);
    assert_eq!(materials.len(), 1);
    let (name, m) = &materials[0];
    assert_eq!(name.as_deref(), Some("blinn3-fx"));
    assert_close3(rgb(m.diffuse), Vec3::ONE, 1e-6);
    assert_close3(rgb(m.ambient), Vec3::ONE, 1e-6);
    assert_close3(rgb(m.specular), Vec3::splat(0.045), 1e-6);
    assert!(m.diffuse_texture.is_some(), "the base colour texture");
    assert!(m.normal_map.is_none() && m.emissive_texture.is_none());
}

#[test]
fn clear_coat_test_brings_normal_and_emissive_maps() {
    // ClearCoatTest: five materials with a normalTexture, one with an
    // emissiveTexture and emissiveFactor (1, 1, 1); Bevy's loader makes the
    // tangents the normal maps need.
    let mut app = gltf_app(GltfScope::All);
    spawn_scene(
        &mut app,
        "models/khronos/ClearCoatTest/ClearCoatTest.gltf",
        (),
    );
    let materials = drawn_materials(&mut app);
    assert!(materials.len() >= 19, "{} primitives", materials.len());
    let normal_mapped = materials
        .iter()
        .filter(|(_, m)| m.normal_map.is_some())
        .count();
    assert!(
        normal_mapped >= 5,
        "{normal_mapped} normal-mapped primitives"
    );
    let emissive = materials
        .iter()
        .find(|(_, m)| m.emissive_texture.is_some())
        .expect("the label material");
    assert_close3(rgb(emissive.1.emissive), Vec3::ONE, 1e-6);
    let world = app.world_mut();
    let mut tangents = 0;
    let mut q = world.query::<(&Mesh3d, &MeshMaterial3d<PhongMaterial>)>();
    let pairs: Vec<_> = q
        .iter(world)
        .map(|(m, p)| (m.0.clone(), p.0.clone()))
        .collect();
    let meshes = world.resource::<Assets<Mesh>>();
    let phong = world.resource::<Assets<PhongMaterial>>();
    for (mesh, material) in pairs {
        if phong.get(&material).unwrap().normal_map.is_some()
            && meshes
                .get(&mesh)
                .unwrap()
                .attribute(Mesh::ATTRIBUTE_TANGENT)
                .is_some()
        {
            tangents += 1;
        }
    }
    assert_eq!(
        tangents, normal_mapped,
        "every normal-mapped primitive has tangents"
    );
}

#[test]
fn only_marked_roots_are_converted_with_their_overrides() {
    let mut app = gltf_app(GltfScope::Marked);
    // Unmarked: Bevy's StandardMaterial stays.
    spawn_scene(&mut app, "models/khronos/Box.gltf", ());
    let world = app.world_mut();
    assert_eq!(
        world
            .query::<&MeshMaterial3d<StandardMaterial>>()
            .iter(world)
            .count(),
        1
    );
    assert_eq!(
        world
            .query::<&MeshMaterial3d<PhongMaterial>>()
            .iter(world)
            .count(),
        0
    );
    // Marked, with the duck's material overridden by name.
    let yellow = world
        .resource_mut::<Assets<PhongMaterial>>()
        .add(PhongMaterial::from(Color::srgb(1.0, 0.9, 0.0)));
    // `Default` and `new` are one: lights converted, no override.
    let default = PhongGltf::default();
    assert!(default.lights && default.overrides.is_empty());
    let mark = PhongGltf::new().with_override("blinn3-fx", yellow.clone());
    spawn_scene(&mut app, "models/khronos/Duck.gltf", mark);
    for _ in 0..5 {
        app.update();
    }
    let world = app.world_mut();
    let drawn: Vec<Handle<PhongMaterial>> = world
        .query::<&MeshMaterial3d<PhongMaterial>>()
        .iter(world)
        .map(|m| m.0.clone())
        .collect();
    assert_eq!(drawn, vec![yellow], "the duck, with the override");
    // The box (not marked) is still in StandardMaterial, and has its
    // converted material ready.
    assert_eq!(
        world
            .query::<&MeshMaterial3d<StandardMaterial>>()
            .iter(world)
            .count(),
        1
    );
    assert_eq!(world.query::<&GltfPhongMaterial>().iter(world).count(), 2);
}

/// A glTF of three `KHR_lights_punctual` lights (no geometry): a point light
/// of 1000 cd with a range of 5, a spot of 500 cd with cones of 0.2 and 0.6
/// rad, a directional light of 4000 lux.
const LIGHTS: &str = r#"{
  "asset": {"version": "2.0"},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {"KHR_lights_punctual": {"lights": [
    {"type": "point", "color": [1.0, 0.5, 0.25], "intensity": 1000.0, "range": 5.0},
    {"type": "spot", "intensity": 500.0, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
    {"type": "directional", "intensity": 4000.0}
  ]}},
  "scene": 0,
  "scenes": [{"nodes": [0, 1, 2]}],
  "nodes": [
    {"translation": [0.0, 3.0, 0.0], "extensions": {"KHR_lights_punctual": {"light": 0}}},
    {"translation": [1.0, 2.0, 0.0], "extensions": {"KHR_lights_punctual": {"light": 1}}},
    {"extensions": {"KHR_lights_punctual": {"light": 2}}}
  ]
}"#;

#[test]
fn punctual_lights_become_phong_lights() {
    let dir = std::env::temp_dir().join(format!("bevy_phong_lights_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("lights.gltf"), LIGHTS).unwrap();
    let mut app = App::new();
    app.insert_resource(CompressedImageFormatSupport(CompressedImageFormats::NONE))
        .add_plugins((
            cpu_only_plugins().set(AssetPlugin {
                file_path: dir.to_string_lossy().into_owned(),
                ..default()
            }),
            PhongPlugin::default(),
            PhongGltfPlugin::default(),
        ));
    app.finish();
    app.cleanup();
    let handle = app
        .world()
        .resource::<AssetServer>()
        .load(GltfAssetLabel::Scene(0).from_asset("lights.gltf"));
    app.world_mut().spawn(WorldAssetRoot(handle));
    let mut found = false;
    for _ in 0..2000 {
        app.update();
        let world = app.world_mut();
        if world.query::<&PhongPointLight>().iter(world).count() > 0 {
            found = true;
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    assert!(found, "the lights were spawned");
    let world = app.world_mut();
    // Point: I0 = 1000 cd / 3135.6 lx = 0.318918; colour linear; kq = 1;
    // the range, smooth. (REFERENCE_ILLUMINANCE = pi x 1.2 x 2^9.7.)
    assert_close(REFERENCE_ILLUMINANCE, 3135.6, 0.1);
    let point = *world.query::<&PhongPointLight>().single(world).unwrap();
    assert_close(point.intensity, 1000.0 / 3135.6, 1e-5);
    assert_close3(rgb(point.color), Vec3::new(1.0, 0.5, 0.25), 1e-6);
    assert_eq!(point.attenuation, Attenuation::INVERSE_SQUARE);
    assert_eq!(
        (point.range, point.range_falloff),
        (Some(5.0), RangeFalloff::Smooth)
    );
    // Spot: the outer cone is the cut-off; the exponent meets the spec's
    // falloff halfway (0.4 rad): t = (cos 0.4 - cos 0.6) / (cos 0.2 - cos
    // 0.6) = (0.921061 - 0.825336) / (0.980067 - 0.825336) = 0.618657,
    // t^2 = 0.382736, e = ln 0.382736 / ln 0.921061 = -0.960409 / -0.082229
    // = 11.6797. No range.
    let spot = *world.query::<&PhongSpotLight>().single(world).unwrap();
    assert_close(spot.cutoff_angle, 0.6, 1e-6);
    assert_close(spot.exponent, 11.6797, 1e-3);
    assert_close(spot.intensity, 500.0 / 3135.6, 1e-5);
    assert_eq!(spot.range, None);
    // Directional: 4000 lx / 3135.6 = 1.275673.
    let sun = *world
        .query::<&PhongDirectionalLight>()
        .single(world)
        .unwrap();
    assert_close(sun.intensity, 4000.0 / 3135.6, 1e-4);
    // Bevy's own lights are gone from the converted entities.
    let bevy_lights = world
        .query::<&bevy::light::PointLight>()
        .iter(world)
        .count()
        + world.query::<&bevy::light::SpotLight>().iter(world).count()
        + world
            .query::<&bevy::light::DirectionalLight>()
            .iter(world)
            .count();
    assert_eq!(bevy_lights, 0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_duck_on_the_gpu_matches_the_cpu_renderer() {
    let Some(mut r) = gltf_renderer(160, 120) else {
        return;
    };
    spawn_scene(r.app_mut(), "models/khronos/Duck.gltf", ());
    let world = r.world_mut();
    world.spawn((
        PhongDirectionalLight {
            intensity: 0.8,
            ..default()
        },
        Transform::default().looking_to(Vec3::new(-0.5, -1.0, -0.7), Vec3::Y),
    ));
    world.spawn((
        PhongPointLight {
            intensity: 2.0,
            attenuation: Attenuation::INVERSE_SQUARE,
            ..default()
        },
        Transform::from_xyz(1.5, 2.0, 1.5),
    ));
    // The file's own camera stays off: ours renders into the image.
    let world = r.world_mut();
    let file_cameras: Vec<Entity> = world
        .query_filtered::<Entity, With<Camera>>()
        .iter(world)
        .collect();
    for e in file_cameras {
        world.get_mut::<Camera>(e).unwrap().is_active = false;
    }
    let camera = r.camera_bundle(
        Transform::from_xyz(1.3, 1.5, 2.8).looking_at(Vec3::new(0.13, 0.8, 0.0), Vec3::Y),
    );
    let camera = r.world_mut().spawn(camera).id();
    let gpu = r.render().expect("a frame");
    let background = gpu.pixel(0, 0);
    let duck = gpu.pixels.iter().filter(|&&p| p != background).count();
    assert!(duck > 3000, "the duck covers {duck} pixels");
    let c = crate::parity::against_cpu_from(&mut r, camera, &gpu);
    let dir = std::env::temp_dir().join("bevy_phong_gltf");
    std::fs::create_dir_all(&dir).ok();
    gpu.save_png(dir.join("duck_gpu.png")).ok();
    c.heat_map.save_png(dir.join("duck_diff.png")).ok();
    println!("the duck, GPU against CPU: {c}");
    // Textured: the GPU filters with its own fixed-point weights, a step
    // either way at some texels.
    assert!(c.within_one >= 0.999, "{c}");
    let _: &Frame = &gpu;
}

/// A glTF of one triangle mesh whose 36-byte buffer (three positions of 12
/// bytes, zeros, in a base64 `data:` URI of 48 characters) is buffer 0, with
/// `buffer`, `accessor` and `images` spliced in.
fn small_gltf(buffer: &str, accessor: &str, images: &str) -> String {
    let data = "A".repeat(48);
    let buffer = buffer.replace(
        "DATA",
        &format!("data:application/octet-stream;base64,{data}"),
    );
    format!(
        r#"{{"asset": {{"version": "2.0"}},
            "buffers": [{buffer}],
            "bufferViews": [{{"buffer": 0, "byteLength": 36}}],
            "accessors": [{accessor}],
            "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}}}]}}]{images}}}"#
    )
}

const GOOD_BUFFER: &str = r#"{"byteLength": 36, "uri": "DATA"}"#;
const GOOD_ACCESSOR: &str = r#"{"bufferView": 0, "componentType": 5126, "count": 3,
    "type": "VEC3", "min": [0, 0, 0], "max": [0, 0, 0]}"#;

/// What `gltf_check` says of `text` as the file `models/x.gltf`, with the
/// external buffers `lengths` long (zeros).
fn gltf_problem(text: &str, lengths: &[usize]) -> Result<(), String> {
    use bevy_phong::scene::gltf_check::{check_gltf_bounds, parse_gltf};
    let file = parse_gltf("models/x.gltf", text.as_bytes())?;
    let external: Vec<Vec<u8>> = lengths.iter().map(|&n| vec![0; n]).collect();
    check_gltf_bounds("models/x.gltf", &file, &external)
}

#[test]
fn a_gltf_that_lies_or_climbs_out_is_refused_naming_what() {
    // The good file: 3 elements of 12 bytes end at byte 36 of the 36-byte
    // view, the view at byte 36 of the 36-byte buffer, whose base64 (48
    // characters, no padding) holds 48 / 4 x 3 = 36 bytes.
    assert_eq!(
        gltf_problem(&small_gltf(GOOD_BUFFER, GOOD_ACCESSOR, ""), &[]),
        Ok(())
    );
    // 10^9 vertices over those 36 bytes: 12 x (10^9 - 1) + 12 = 12 x 10^9.
    let lying = GOOD_ACCESSOR.replace(r#""count": 3"#, r#""count": 1000000000"#);
    assert_eq!(
        gltf_problem(&small_gltf(GOOD_BUFFER, &lying, ""), &[]),
        Err(
            "models/x.gltf: accessor 0 claims 1000000000 elements of 12 bytes (ending at byte \
             12000000000), but its buffer view 0 holds 36 bytes"
                .into()
        )
    );
    // A stride of 16: 16 x 2 + 12 = 44 > 36.
    let strided = small_gltf(GOOD_BUFFER, GOOD_ACCESSOR, "").replace(
        r#""byteLength": 36}]"#,
        r#""byteLength": 36, "byteStride": 16}]"#,
    );
    assert!(
        gltf_problem(&strided, &[])
            .unwrap_err()
            .contains("ending at byte 44")
    );
    // A buffer that declares more than its data holds.
    let short = GOOD_BUFFER.replace("36", "48");
    assert_eq!(
        gltf_problem(&small_gltf(&short, GOOD_ACCESSOR, ""), &[]),
        Err("models/x.gltf: buffer 0 declares 48 bytes, but its data holds 36".into())
    );
    // URIs: a buffer file beside the glTF is fine (36 bytes there)...
    let beside = r#"{"byteLength": 36, "uri": "x.bin"}"#;
    assert_eq!(
        gltf_problem(&small_gltf(beside, GOOD_ACCESSOR, ""), &[36]),
        Ok(())
    );
    // ...and too short when it holds 20.
    assert!(gltf_problem(&small_gltf(beside, GOOD_ACCESSOR, ""), &[20]).is_err());
    // One that climbs out of the asset folder (models/../../ is above it).
    let out = r#"{"byteLength": 36, "uri": "../../secret.bin"}"#;
    assert_eq!(
        gltf_problem(&small_gltf(out, GOOD_ACCESSOR, ""), &[]),
        Err(
            "models/x.gltf: buffer 0's uri \"../../secret.bin\" climbs out of the asset \
             folder (`..`)"
                .into()
        )
    );
    // An image at an absolute path.
    let image = r#", "images": [{"uri": "/etc/x.png"}]"#;
    let problem = gltf_problem(&small_gltf(GOOD_BUFFER, GOOD_ACCESSOR, image), &[]).unwrap_err();
    assert!(
        problem.contains("image 0's uri \"/etc/x.png\" is absolute"),
        "{problem}"
    );
    // Not glTF at all.
    let problem = gltf_problem("garbage", &[]).unwrap_err();
    assert!(
        problem.starts_with("models/x.gltf: invalid glTF file"),
        "{problem}"
    );
}

#[test]
fn what_made_bevys_loader_panic_is_refused_naming_the_part() {
    use bevy_phong::scene::gltf_check::parse_gltf;
    // A GLB whose header gives a length of 8 bytes: the `gltf` crate takes
    // the header's own 12 from it (an overflow).
    let mut glb = b"glTF".to_vec();
    glb.extend(2u32.to_le_bytes());
    glb.extend(8u32.to_le_bytes());
    assert_eq!(
        parse_gltf("models/x.glb", &glb).err(),
        Some(
            "models/x.glb: the GLB header gives the file's length as 8 bytes, less than the \
             header's own 12"
                .into()
        )
    );
    // A URI that climbs out only once %-decoded, as Bevy's loader reads it:
    // models/ + ../../secret.bin is above the asset folder.
    let encoded = r#"{"byteLength": 36, "uri": "%2e%2e/%2e%2e/secret.bin"}"#;
    assert_eq!(
        gltf_problem(&small_gltf(encoded, GOOD_ACCESSOR, ""), &[]),
        Err(
            "models/x.gltf: buffer 0's uri \"%2e%2e/%2e%2e/secret.bin\" climbs out of the \
             asset folder (`..`)"
                .into()
        )
    );
    // No elements (the crate's readers take count - 1).
    let empty = GOOD_ACCESSOR.replace(r#""count": 3"#, r#""count": 0"#);
    assert_eq!(
        gltf_problem(&small_gltf(GOOD_BUFFER, &empty, ""), &[]),
        Err("models/x.gltf: accessor 0 has no elements (count 0; glTF asks for 1 or more)".into())
    );
    // Three vertices (36 bytes of zeros) and the u16 indices 0, 1, 7 (and
    // two bytes' padding): 44 bytes; index 7 is past the 3 vertices (Bevy
    // works the missing normals out through the indices and panics there).
    let mut bytes = vec![0u8; 36];
    for i in [0u16, 1, 7] {
        bytes.extend(i.to_le_bytes());
    }
    bytes.extend([0, 0]);
    let data = crate::gltf_fuzz::base64(&bytes);
    let text = format!(
        r#"{{"asset": {{"version": "2.0"}},
            "buffers": [{{"byteLength": 44, "uri": "data:application/octet-stream;base64,{data}"}}],
            "bufferViews": [{{"buffer": 0, "byteLength": 36}},
                            {{"buffer": 0, "byteOffset": 36, "byteLength": 6}}],
            "accessors": [{GOOD_ACCESSOR},
                          {{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}}],
            "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}}]}}"#
    );
    assert_eq!(
        gltf_problem(&text, &[]),
        Err("models/x.gltf: mesh 0 primitive 0: an index is 7, but POSITION has 3 vertices".into())
    );
    // The same file with index 2 instead is fine.
    let fine = text.replace(
        &data,
        &crate::gltf_fuzz::base64(&{
            let mut b = bytes.clone();
            b[40] = 2;
            b
        }),
    );
    assert_eq!(gltf_problem(&fine, &[]), Ok(()));
}

#[test]
fn a_scene_naming_a_lying_gltf_fails_to_load_with_the_reason() {
    use bevy::asset::LoadState;
    use bevy_phong::scene::{PhongScene, PhongSceneLoader};
    let folder = std::env::temp_dir().join(format!("bevy_phong_gltf_{}", std::process::id()));
    std::fs::create_dir_all(folder.join("models")).unwrap();
    let lying = GOOD_ACCESSOR.replace(r#""count": 3"#, r#""count": 1000000000"#);
    std::fs::write(
        folder.join("models/lying.gltf"),
        small_gltf(GOOD_BUFFER, &lying, ""),
    )
    .unwrap();
    std::fs::write(
        folder.join("s.phong.ron"),
        r#"(materials: {"m": ()}, objects: [(mesh: Gltf(path: "models/lying.gltf"), material: "m")])"#,
    )
    .unwrap();
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin {
            file_path: folder.to_string_lossy().into_owned(),
            ..default()
        },
    ))
    .init_asset::<PhongScene>()
    .init_asset_loader::<PhongSceneLoader>();
    let handle: Handle<PhongScene> = app.world().resource::<AssetServer>().load("s.phong.ron");
    let mut state = LoadState::Loading;
    for _ in 0..500 {
        app.update();
        state = app.world().resource::<AssetServer>().load_state(&handle);
        if !matches!(state, LoadState::Loading | LoadState::NotLoaded) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    std::fs::remove_dir_all(&folder).ok();
    let LoadState::Failed(error) = state else {
        panic!("the scene did not fail: {state:?}")
    };
    let message = error.to_string();
    assert!(
        message.contains("models/lying.gltf: accessor 0 claims 1000000000 elements"),
        "{message}"
    );
}

#[test]
fn what_a_gltf_material_has_that_is_not_mapped_is_named() {
    use bevy::{gltf::GltfMaterial, mesh::UvChannel};
    use bevy_phong::interop::gltf::unmapped_gltf_fields;
    // The default material has nothing left out.
    assert!(unmapped_gltf_fields(None, &GltfMaterial::default()).is_empty());
    // Clearcoat and a base colour map on the second UV set: each named; a
    // metallic-roughness map and a map on the first set are not, nor the
    // occlusion map on the second (it is mapped there).
    let material = GltfMaterial {
        metallic_roughness_texture: Some(Handle::default()),
        occlusion_texture: Some(Handle::default()),
        occlusion_channel: UvChannel::Uv1,
        clearcoat: 0.5,
        base_color_texture: Some(Handle::default()),
        base_color_channel: UvChannel::Uv1,
        ..default()
    };
    assert_eq!(
        unmapped_gltf_fields(None, &material),
        ["KHR_materials_clearcoat", "texCoord 1 (a second UV set)"]
    );
    let first_set = GltfMaterial {
        base_color_texture: Some(Handle::default()),
        ..default()
    };
    assert!(unmapped_gltf_fields(None, &first_set).is_empty());
    // A metallic-roughness map on the second set is named too (it is read
    // on the first).
    let second_set_metal = GltfMaterial {
        metallic_roughness_texture: Some(Handle::default()),
        metallic_roughness_channel: UvChannel::Uv1,
        ..default()
    };
    assert_eq!(
        unmapped_gltf_fields(None, &second_set_metal),
        ["texCoord 1 (a second UV set)"]
    );
    // What Bevy's loader does not read, from the material's JSON: the
    // specular extension's specularTexture (its specularColorTexture is
    // mapped), sheen and iridescence.
    let json = r#"{"asset": {"version": "2.0"},
        "materials": [{"extensions": {
            "KHR_materials_specular": {"specularTexture": {"index": 0},
                                       "specularColorTexture": {"index": 0}},
            "KHR_materials_sheen": {"sheenColorFactor": [1, 1, 1]},
            "KHR_materials_iridescence": {"iridescenceFactor": 1}}}],
        "textures": [{"source": 0}], "images": [{"uri": "x.png"}]}"#;
    let file = gltf::Gltf::from_slice(json.as_bytes()).expect("a glTF");
    let raw = file.materials().next().expect("a material");
    assert_eq!(
        unmapped_gltf_fields(Some(&raw), &GltfMaterial::default()),
        [
            "KHR_materials_specular.specularTexture",
            "KHR_materials_sheen",
            "KHR_materials_iridescence"
        ]
    );
}

#[test]
fn an_index_of_refraction_sets_the_dielectrics_reflectance() {
    use bevy::gltf::GltfMaterial;
    use bevy_phong::interop::gltf::{GltfMaterialMapping, dielectric_reflectance, phong_from_gltf};
    // ((ior - 1) / (ior + 1))^2: 1.5 gives glTF's 0.04 exactly (the
    // constant, so that no default material changes), 2 gives (1/3)^2 =
    // 0.111111, 0 (KHR_materials_ior's infinite index) and infinity 1;
    // an index below 1 (but 0), or NaN, reads as 1.5.
    assert_eq!(dielectric_reflectance(1.5), 0.04);
    assert_close(dielectric_reflectance(2.0), 1.0 / 9.0, 1e-7);
    assert_eq!(dielectric_reflectance(0.0), 1.0);
    assert_eq!(dielectric_reflectance(f32::INFINITY), 1.0);
    assert_eq!(dielectric_reflectance(0.5), 0.04);
    assert_eq!(dielectric_reflectance(f32::NAN), 0.04);
    // A white dielectric of ior 2 and roughness 0.5: n = 2 / 0.5^4 - 2 = 30,
    // K_S = F0 (n + 8) / 8 = 0.111111 x 4.75 = 0.527778.
    let m = phong_from_gltf(
        None,
        &GltfMaterial {
            ior: 2.0,
            metallic: 0.0,
            perceptual_roughness: 0.5,
            ..default()
        },
        &GltfMaterialMapping::default(),
        None,
    );
    assert_close(m.shininess, 30.0, 1e-4);
    assert_close3(rgb(m.specular), Vec3::splat(0.527_778), 1e-5);
}

/// `assets/models/features/Features.gltf` (made for these tests by
/// `make_features.py` beside it): vertex colours, a morph target at its
/// default weight, a texture moved by `KHR_texture_transform`, an occlusion
/// map on `TEXCOORD_1` and a `BLEND` pane.
#[test]
fn the_features_scene_on_the_gpu_matches_the_cpu_renderer_in_every_mode() {
    let (width, height) = (320, 180);
    let Some(mut r) = gltf_renderer(width, height) else {
        return;
    };
    spawn_scene(r.app_mut(), "models/features/Features.gltf", ());
    // The file's own camera stays off: ours renders into the image.
    let world = r.world_mut();
    let file_cameras: Vec<Entity> = world
        .query_filtered::<Entity, With<Camera>>()
        .iter(world)
        .collect();
    for e in file_cameras {
        world.get_mut::<Camera>(e).unwrap().is_active = false;
    }
    world.insert_resource(PhongGlobalLighting {
        ambient: Color::linear_rgb(0.35, 0.35, 0.35),
        ..default()
    });
    world.spawn((
        PhongDirectionalLight {
            intensity: 0.7,
            ..default()
        },
        Transform::default().looking_to(Vec3::new(-0.4, -1.0, -0.6), Vec3::Y),
    ));
    world.spawn((
        PhongPointLight {
            intensity: 3.0,
            attenuation: Attenuation::INVERSE_SQUARE,
            ..default()
        },
        Transform::from_xyz(1.0, 2.5, 2.0),
    ));
    let camera = r.camera_bundle(
        Transform::from_xyz(0.6, 2.6, 5.2).looking_at(Vec3::new(0.0, 0.4, 0.0), Vec3::Y),
    );
    let camera = r.world_mut().spawn(camera).id();
    let dir = std::env::temp_dir().join("bevy_phong_gltf");
    std::fs::create_dir_all(&dir).ok();
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        let gpu = r.render().expect("a frame");
        let c = crate::parity::against_cpu_from(&mut r, camera, &gpu);
        gpu.save_png(dir.join(format!("features_{mode:?}_gpu.png")))
            .ok();
        c.heat_map
            .save_png(dir.join(format!("features_{mode:?}_diff.png")))
            .ok();
        println!("the features scene, {mode:?}, GPU against CPU: {c}");
        assert!(c.within_one >= 0.999, "{mode:?}: {c}");
    }
}

#[test]
fn the_features_scene_maps_its_colours_morph_transform_occlusion_and_blend() {
    use bevy::mesh::{UvChannel, morph::MeshMorphWeights};
    let mut app = gltf_app(GltfScope::All);
    spawn_scene(&mut app, "models/features/Features.gltf", ());
    let materials = drawn_materials(&mut app);
    let by_name = |name: &str| -> PhongMaterial {
        materials
            .iter()
            .find(|(n, _)| n.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("material {name}"))
            .1
            .clone()
    };
    // FloorOccluded: its KHR_texture_transform, offset (0.25, 0.1), rotation
    // r = 0.3, scale (1.2, 0.9), is T R S with glTF's R = [[cos r, sin r],
    // [-sin r, cos r]] (rows): columns (1.2 cos r, -1.2 sin r) =
    // (1.146404, -0.354624) and (0.9 sin r, 0.9 cos r) = (0.265968, 0.859803).
    let floor = by_name("FloorOccluded");
    let t = floor.uv_transform;
    assert_close3(
        t.matrix2.x_axis.extend(0.0),
        Vec3::new(1.146404, -0.354624, 0.0),
        1e-5,
    );
    assert_close3(
        t.matrix2.y_axis.extend(0.0),
        Vec3::new(0.265968, 0.859803, 0.0),
        1e-5,
    );
    assert_close3(t.translation.extend(0.0), Vec3::new(0.25, 0.1, 0.0), 1e-6);
    // Its occlusionTexture: texCoord 1, strength 0.8.
    assert!(floor.occlusion_texture.is_some());
    assert_eq!(floor.occlusion_channel, UvChannel::Uv1);
    assert_close(floor.occlusion_strength, 0.8, 1e-6);
    // Glass: BLEND, alpha 0.45, double-sided.
    let glass = by_name("Glass");
    assert_eq!(glass.alpha_mode, AlphaMode::Blend);
    assert_close(glass.alpha(), 0.45, 1e-6);
    assert!(glass.double_sided);
    // VertexColoured: white, its colours kept on the mesh; MorphingBox: one
    // target at the mesh's default weight 0.75.
    assert_close3(rgb(by_name("VertexColoured").diffuse), Vec3::ONE, 1e-6);
    let world = app.world_mut();
    let handles: Vec<Handle<Mesh>> = world
        .query::<&Mesh3d>()
        .iter(world)
        .map(|m| m.0.clone())
        .collect();
    let meshes = world.resource::<Assets<Mesh>>();
    let colored = handles
        .iter()
        .filter(|m| {
            meshes
                .get(*m)
                .is_some_and(|mesh| mesh.attribute(Mesh::ATTRIBUTE_COLOR).is_some())
        })
        .count();
    assert_eq!(colored, 1, "the coloured box's COLOR_0");
    let weights: Vec<Vec<f32>> = world
        .query::<&bevy::mesh::morph::MorphWeights>()
        .iter(world)
        .map(|w| w.weights().to_vec())
        .collect();
    assert_eq!(weights, [vec![0.75]]);
    let morphed = world.query::<&MeshMorphWeights>().iter(world).count();
    assert_eq!(morphed, 1);
}
