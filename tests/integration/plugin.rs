//! The plugin in an app: after `DefaultPlugins` (before, it says so), two apps in
//! one process that each keep their own settings (frames rendered headless).

use bevy::prelude::*;
use bevy_phong::prelude::*;
use bevy_phong_scanline::headless::{Frame, HeadlessRenderer, default_plugins};

const WIDTH: u32 = 80;
const HEIGHT: u32 = 60;

/// `Some(result)`, or `None` when the GPU tests are skipped on purpose.
pub(crate) fn or_skip(
    r: Result<HeadlessRenderer, bevy_phong_scanline::headless::HeadlessError>,
) -> Option<HeadlessRenderer> {
    match r {
        Ok(r) => Some(r),
        Err(e) => {
            crate::common::skip_gpu_check("a GPU rendering", e);
            None
        }
    }
}

/// A coarse sphere (where flat, Gouraud and Phong shading differ at almost
/// every pixel) under a bulb and the sun, and the camera.
fn spawn_sphere(r: &mut HeadlessRenderer, own_mode: ShadingMode) {
    let world = r.world_mut();
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(Sphere::new(1.0).mesh().uv(10, 6));
    let material = world.resource_mut::<Assets<PhongMaterial>>().add(
        PhongMaterial::from(Color::srgb(0.8, 0.3, 0.2))
            .with_specular(Color::WHITE, 20.0)
            .with_shading(own_mode),
    );
    world.spawn((Mesh3d(mesh), MeshMaterial3d(material)));
    world.spawn((
        PhongPointLight {
            attenuation: Attenuation::new(1.0, 0.1, 0.05),
            ..default()
        },
        Transform::from_xyz(1.5, 2.0, 2.5),
    ));
    world.spawn((
        PhongDirectionalLight {
            intensity: 0.4,
            ..default()
        },
        Transform::default().looking_to(Vec3::new(-1.0, -0.5, -1.0), Vec3::Y),
    ));
    let camera =
        r.camera_bundle(Transform::from_xyz(0.0, 0.5, 3.5).looking_at(Vec3::ZERO, Vec3::Y));
    r.world_mut().spawn(camera);
}

fn with_override(mut r: HeadlessRenderer, mode: Option<ShadingMode>) -> HeadlessRenderer {
    r.world_mut().resource_mut::<PhongShading>().override_mode = mode;
    r
}

/// Pixels that are not the clear colour.
fn lit_pixels(frame: &Frame) -> usize {
    let background = frame.pixel(0, 0);
    frame.pixels.iter().filter(|&&p| p != background).count()
}

#[test]
fn two_apps_in_one_process_each_render_their_own_override() {
    let Some(flat) = or_skip(HeadlessRenderer::new(WIDTH, HEIGHT)) else {
        return;
    };
    let mut flat = with_override(flat, Some(ShadingMode::Flat));
    let mut gouraud = with_override(
        HeadlessRenderer::new(WIDTH, HEIGHT).unwrap(),
        Some(ShadingMode::Gouraud),
    );
    // The second app renders first; the first spawns its scene only after
    // that, so its materials are prepared while the other app's override is
    // the latest one set in the process.
    spawn_sphere(&mut gouraud, ShadingMode::Phong);
    let gouraud_frame = gouraud.render().unwrap();
    spawn_sphere(&mut flat, ShadingMode::Phong);
    let flat_frame = flat.render().unwrap();
    let gouraud_again = gouraud.render().unwrap();

    // The same scenes with the mode on the material and no override.
    let mut own = HeadlessRenderer::new(WIDTH, HEIGHT).unwrap();
    spawn_sphere(&mut own, ShadingMode::Flat);
    let expected_flat = own.render().unwrap();
    let mut own = HeadlessRenderer::new(WIDTH, HEIGHT).unwrap();
    spawn_sphere(&mut own, ShadingMode::Gouraud);
    let expected_gouraud = own.render().unwrap();

    assert!(lit_pixels(&expected_flat) > 500, "the sphere is on screen");
    assert_ne!(expected_flat, expected_gouraud, "the modes differ");
    assert!(
        flat_frame == expected_flat,
        "the flat app shows flat shading"
    );
    assert!(
        gouraud_frame == expected_gouraud,
        "the Gouraud app shows Gouraud shading"
    );
    assert!(gouraud_again == expected_gouraud, "and keeps it");
}

#[test]
fn a_scene_wide_change_after_the_first_frame_reaches_the_gpu() {
    let Some(mut r) = or_skip(HeadlessRenderer::new(WIDTH, HEIGHT)) else {
        return;
    };
    spawn_sphere(&mut r, ShadingMode::Phong);
    let phong = r.render().unwrap();
    // The same scene with Gouraud shading on the material, no override.
    let mut own = HeadlessRenderer::new(WIDTH, HEIGHT).unwrap();
    spawn_sphere(&mut own, ShadingMode::Gouraud);
    let expected_gouraud = own.render().unwrap();
    assert_ne!(phong, expected_gouraud, "the modes differ");

    // The override set once the material is prepared and drawn: resolved in
    // the render world, the material asset untouched.
    r.world_mut().resource_mut::<PhongShading>().override_mode = Some(ShadingMode::Gouraud);
    assert!(r.render().unwrap() == expected_gouraud, "Gouraud under G");
    // A material prepared while the override is on gets it too: the sphere
    // drawn with a new copy of its material.
    let world = r.world_mut();
    let (entity, handle) = world
        .query::<(Entity, &MeshMaterial3d<PhongMaterial>)>()
        .single(world)
        .map(|(e, m)| (e, m.0.clone()))
        .unwrap();
    let mut materials = world.resource_mut::<Assets<PhongMaterial>>();
    let copy = materials.get(&handle).unwrap().clone();
    let copy = materials.add(copy);
    world.entity_mut(entity).insert(MeshMaterial3d(copy));
    assert!(
        r.render().unwrap() == expected_gouraud,
        "a new material too"
    );
    // And back to the material's own mode.
    r.world_mut().resource_mut::<PhongShading>().override_mode = None;
    assert!(
        r.render().unwrap() == phong,
        "Phong again without the override"
    );
}

#[test]
fn added_before_default_plugins_the_plugin_says_to_add_it_after() {
    // Bevy finishes only the plugins present when `App::finish` starts, so
    // the material cannot wait for a render plugin added later: the plugin
    // refuses at once, naming the fix (it needs no GPU to say so).
    let result = std::panic::catch_unwind(|| {
        App::new().add_plugins((PhongPlugin::default(), default_plugins()));
    });
    let payload = result.expect_err("PhongPlugin before DefaultPlugins must panic");
    let message = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .expect("a text message");
    assert!(
        message.contains("must be added after Bevy's AssetPlugin and RenderPlugin")
            && message.contains("(DefaultPlugins, PhongPlugin::default())"),
        "{message}"
    );
}

#[test]
fn every_public_component_resource_and_asset_is_reflected() {
    use bevy::{
        asset::ReflectAsset,
        ecs::reflect::{ReflectComponent, ReflectResource},
        render::{RenderPlugin, settings::WgpuSettings},
    };
    // The whole plugin in an app without a GPU backend.
    let mut app = App::new();
    app.add_plugins((
        default_plugins().set(RenderPlugin {
            render_creation: WgpuSettings {
                backends: None,
                ..default()
            }
            .into(),
            ..default()
        }),
        PhongPlugin::default(),
        bevy_phong::interop::PhongGltfPlugin::default(),
        bevy_phong::interop::PhongBevyLightsPlugin,
    ));
    app.finish();
    let registry = app.world().resource::<AppTypeRegistry>().read();
    // Every public component and resource the sources derive, read from
    // them (so that a new one cannot be left out of a list), must be in the
    // registry with its reflect data.
    let reflected = |data: &dyn Fn(std::any::TypeId) -> bool| -> Vec<String> {
        registry
            .iter()
            .filter(|r| r.type_info().type_path().starts_with("bevy_phong::") && data(r.type_id()))
            .map(|r| {
                r.type_info()
                    .type_path_table()
                    .ident()
                    .unwrap_or_default()
                    .to_string()
            })
            .collect()
    };
    let components = reflected(&|t| registry.get_type_data::<ReflectComponent>(t).is_some());
    let resources = reflected(&|t| registry.get_type_data::<ReflectResource>(t).is_some());
    let derived = public_derives(&["Component", "Resource"]);
    assert!(
        derived.len() >= 15,
        "read {} derives: {derived:?}",
        derived.len()
    );
    for (name, derive) in &derived {
        let found = match derive.as_str() {
            "Component" => components.contains(name),
            _ => resources.contains(name),
        };
        assert!(
            found,
            "the public {derive} {name} is not registered with its reflect data"
        );
    }
    let asset = registry
        .get(std::any::TypeId::of::<PhongMaterial>())
        .is_some_and(|r| r.data::<ReflectAsset>().is_some());
    assert!(
        asset,
        "PhongMaterial is not registered as a reflected asset"
    );
}

/// The public types of the crate's sources (`pub struct` or `pub enum`,
/// not `pub(crate)`) that derive one of `derives`, with the derive: read
/// from `src/`, as a new type would be written.
fn public_derives(derives: &[&str]) -> Vec<(String, String)> {
    let mut found = Vec::new();
    for (_, text) in crate::layers::crate_sources() {
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let line = line.trim();
            let Some(list) = line.strip_prefix("#[derive(") else {
                continue;
            };
            let Some(derive) = derives
                .iter()
                .find(|d| list.split([',', ')', ' ']).any(|w| w == **d))
            else {
                continue;
            };
            // The item after the attributes and doc comments.
            let item = lines[i + 1..]
                .iter()
                .map(|l| l.trim())
                .find(|l| !l.starts_with("#[") && !l.starts_with("///"));
            let Some(item) = item else { continue };
            let name = ["pub struct ", "pub enum "]
                .iter()
                .find_map(|p| item.strip_prefix(p));
            if let Some(name) = name {
                let name: String = name
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                found.push((name, derive.to_string()));
            }
        }
    }
    found.sort();
    found
}

#[test]
fn a_map_that_fails_to_load_or_is_too_large_is_dropped_and_the_mesh_drawn() {
    use bevy::{
        asset::RenderAssetUsages,
        render::render_resource::{Extent3d, TextureDimension, TextureFormat},
    };
    let Some(mut r) = or_skip(HeadlessRenderer::new(WIDTH, HEIGHT)) else {
        return;
    };
    // A normal map whose file does not exist, and an emissive map one texel
    // wider than the GPU's largest texture side.
    let limit = r.max_texture_side();
    let world = r.world_mut();
    let missing: Handle<Image> = world
        .resource::<AssetServer>()
        .load("textures/no_such_normal_map.png");
    let huge = world.resource_mut::<Assets<Image>>().add(Image::new_fill(
        Extent3d {
            width: limit + 1,
            height: 1,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        &[255, 255, 255, 255],
        TextureFormat::Rgba8UnormSrgb,
        RenderAssetUsages::default(),
    ));
    let material = world
        .resource_mut::<Assets<PhongMaterial>>()
        .add(PhongMaterial {
            normal_map: Some(missing.clone()),
            emissive_texture: Some(huge.clone()),
            metallic_roughness: Some(bevy_phong::PhongMetallicRoughness {
                texture: missing.clone(),
                ..default()
            }),
            ..PhongMaterial::from(Color::srgb(0.8, 0.3, 0.2))
        });
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(Sphere::new(1.0).mesh().uv(16, 8));
    world.spawn((Mesh3d(mesh), MeshMaterial3d(material.clone())));
    world.spawn((
        PhongPointLight::default(),
        Transform::from_xyz(1.5, 2.0, 2.5),
    ));
    let camera =
        r.camera_bundle(Transform::from_xyz(0.0, 0.5, 3.5).looking_at(Vec3::ZERO, Vec3::Y));
    r.world_mut().spawn(camera);
    let mut frame = r.render().unwrap();
    for _ in 0..20 {
        if lit_pixels(&frame) > 500 {
            break;
        }
        frame = r.render().unwrap();
    }
    // The sphere is drawn, without either map.
    assert!(
        lit_pixels(&frame) > 500,
        "{} pixels drawn",
        lit_pixels(&frame)
    );
    let world = r.world();
    let m = world
        .resource::<Assets<PhongMaterial>>()
        .get(&material)
        .unwrap();
    assert!(m.normal_map.is_none() && m.emissive_texture.is_none());
    // The metallic-roughness texture went with its parameters.
    assert!(m.metallic_roughness.is_none());
    // The large image is still there, for whoever else uses it, kept off the
    // GPU.
    let image = world.resource::<Assets<Image>>().get(&huge).expect("kept");
    assert!(!image.asset_usage.contains(RenderAssetUsages::RENDER_WORLD));
}
