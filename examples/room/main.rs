//! The course assignment: a room made of simple solids, lit by a point light
//! (a bulb), a directional light (sunlight through the window) and a spot
//! light (a desk lamp), with glowing objects and a camera you move.
//!
//! ```text
//! cargo run --release --example room
//! ```
//!
//! Keys: `1` directional, `2` point, `3` spot, `4` ambient, `5` diffuse,
//! `6` specular, `7` emissive, `G` shading mode. Move with `W A S D`, `E`/`Space` up,
//! `Q`/`Shift` down; hold a mouse button and drag to look around.
//!
//! `G` cycles the shading of the whole scene: per material, flat, Gouraud,
//! Phong. The three spheres on pedestals are, left to right, flat, Gouraud and
//! Phong shaded.
//!
//! For CI, pictures and timing: `--frames N` exits after `N` frames,
//! `--screenshot FILE.png` saves a screenshot at that frame, `--view
//! room|spheres|floor` picks the camera, `--shading flat|gouraud|phong` and
//! `--interpolation linear|perspective` set the scene-wide shading, and
//! `--benchmark N` prints each mode's median frame time over `N` frames.

mod camera;
mod cli;
mod overlay;

use bevy::{prelude::*, render::RenderPlugin, window::WindowResolution};
use bevy_phong::prelude::*;

fn main() {
    let options = match cli::Options::from_args(std::env::args().skip(1)) {
        Ok(options) => options,
        Err(message) => {
            eprintln!("room: {message}");
            eprintln!("{}", cli::USAGE);
            std::process::exit(2);
        }
    };
    App::new()
        .add_plugins((
            DefaultPlugins
                .set(WindowPlugin {
                    primary_window: Some(Window {
                        title: "bevy_phong — the room".into(),
                        resolution: WindowResolution::new(1280, 720),
                        ..default()
                    }),
                    ..default()
                })
                .set(RenderPlugin {
                    // Automated runs (CI, pictures, timing) show every mesh
                    // from the first frame on.
                    synchronous_pipeline_compilation: options.automated(),
                    ..default()
                }),
            PhongPlugin::default(),
        ))
        .insert_resource(PhongGlobalLighting {
            ambient: Color::srgb(0.25, 0.25, 0.28),
            ..default()
        })
        .insert_resource(options)
        .add_systems(
            Startup,
            (
                spawn_room,
                spawn_shading_stand,
                spawn_rug,
                spawn_lights,
                camera::spawn_camera,
                overlay::spawn_overlay,
                cli::apply_start_options,
            ),
        )
        .add_systems(
            Update,
            (
                camera::fly_camera,
                overlay::update_overlay.after(PhongSystems::Input),
                cli::run_for_frames,
                cli::benchmark_modes.before(PhongSystems::Input),
            ),
        )
        .run();
}

/// Room size: x and z in [-HALF, HALF], y in [0, HEIGHT].
const HALF: f32 = 5.0;
const HEIGHT: f32 = 4.0;
const WALL: f32 = 0.1;

/// The window in the left wall (x = -HALF): z and y ranges of the opening.
const WINDOW_Z: (f32, f32) = (-1.6, 1.6);
const WINDOW_Y: (f32, f32) = (1.2, 3.0);

fn spawn_room(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<PhongMaterial>>,
) {
    let floor = materials.add(
        PhongMaterial::from(Color::srgb(0.55, 0.42, 0.30))
            .with_specular(Color::srgb(0.2, 0.2, 0.2), 16.0),
    );
    let wall = materials.add(
        PhongMaterial::from(Color::srgb(0.80, 0.78, 0.72))
            .with_specular(Color::srgb(0.05, 0.05, 0.05), 4.0),
    );
    let ceiling = materials
        .add(PhongMaterial::from(Color::srgb(0.9, 0.9, 0.9)).with_specular(Color::BLACK, 1.0));
    let wood = materials.add(
        PhongMaterial::from(Color::srgb(0.45, 0.28, 0.15))
            .with_specular(Color::srgb(0.3, 0.3, 0.3), 32.0),
    );
    let chair_wood = materials.add(
        PhongMaterial::from(Color::srgb(0.30, 0.45, 0.55))
            .with_specular(Color::srgb(0.2, 0.2, 0.2), 8.0),
    );
    let metal = materials.add(
        PhongMaterial::from(Color::srgb(0.25, 0.25, 0.27))
            .with_specular(Color::srgb(0.9, 0.9, 0.9), 96.0),
    );

    // Floor and ceiling (thin boxes, so both sides have proper normals).
    spawn_box(
        &mut commands,
        &mut meshes,
        &floor,
        Vec3::new(2.0 * HALF, WALL, 2.0 * HALF),
        Vec3::new(0.0, -WALL / 2.0, 0.0),
    );
    spawn_box(
        &mut commands,
        &mut meshes,
        &ceiling,
        Vec3::new(2.0 * HALF, WALL, 2.0 * HALF),
        Vec3::new(0.0, HEIGHT + WALL / 2.0, 0.0),
    );
    // Back, front and right walls.
    for z in [-HALF - WALL / 2.0, HALF + WALL / 2.0] {
        spawn_box(
            &mut commands,
            &mut meshes,
            &wall,
            Vec3::new(2.0 * HALF, HEIGHT, WALL),
            Vec3::new(0.0, HEIGHT / 2.0, z),
        );
    }
    spawn_box(
        &mut commands,
        &mut meshes,
        &wall,
        Vec3::new(WALL, HEIGHT, 2.0 * HALF),
        Vec3::new(HALF + WALL / 2.0, HEIGHT / 2.0, 0.0),
    );
    // Left wall, in four pieces around the window.
    let x = -HALF - WALL / 2.0;
    let (z0, z1) = WINDOW_Z;
    let (y0, y1) = WINDOW_Y;
    spawn_box(
        &mut commands,
        &mut meshes,
        &wall,
        Vec3::new(WALL, HEIGHT, z0 + HALF),
        Vec3::new(x, HEIGHT / 2.0, (-HALF + z0) / 2.0),
    );
    spawn_box(
        &mut commands,
        &mut meshes,
        &wall,
        Vec3::new(WALL, HEIGHT, HALF - z1),
        Vec3::new(x, HEIGHT / 2.0, (z1 + HALF) / 2.0),
    );
    spawn_box(
        &mut commands,
        &mut meshes,
        &wall,
        Vec3::new(WALL, y0, z1 - z0),
        Vec3::new(x, y0 / 2.0, 0.0),
    );
    spawn_box(
        &mut commands,
        &mut meshes,
        &wall,
        Vec3::new(WALL, HEIGHT - y1, z1 - z0),
        Vec3::new(x, (y1 + HEIGHT) / 2.0, 0.0),
    );
    // The sky seen through the window: an emissive panel outside.
    let sky = materials.add(PhongMaterial {
        ambient: Color::BLACK,
        diffuse: Color::BLACK,
        specular: Color::BLACK,
        emissive: Color::srgb(0.55, 0.75, 1.0),
        ..default()
    });
    spawn_box(
        &mut commands,
        &mut meshes,
        &sky,
        Vec3::new(WALL, 4.0, 6.0),
        Vec3::new(-HALF - 1.5, 2.0, 0.0),
    );

    // The table: a top and four legs.
    let table_center = Vec3::new(0.0, 0.0, -1.5);
    let (top_w, top_d, top_y) = (2.4, 1.4, 0.75);
    spawn_box(
        &mut commands,
        &mut meshes,
        &wood,
        Vec3::new(top_w, 0.08, top_d),
        table_center + Vec3::new(0.0, top_y, 0.0),
    );
    for (sx, sz) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
        let leg = Vec3::new(
            sx * (top_w / 2.0 - 0.1),
            (top_y - 0.04) / 2.0,
            sz * (top_d / 2.0 - 0.1),
        );
        spawn_box(
            &mut commands,
            &mut meshes,
            &wood,
            Vec3::new(0.08, top_y - 0.04, 0.08),
            table_center + leg,
        );
    }

    // Two chairs: a seat, four legs, a backrest.
    for (center, facing) in [
        (Vec3::new(-0.6, 0.0, -0.35), 1.0),
        (Vec3::new(0.7, 0.0, -0.3), 1.0),
    ] {
        let seat_y = 0.45;
        spawn_box(
            &mut commands,
            &mut meshes,
            &chair_wood,
            Vec3::new(0.5, 0.05, 0.5),
            center + Vec3::new(0.0, seat_y, 0.0),
        );
        for (sx, sz) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
            let leg = Vec3::new(sx * 0.21, seat_y / 2.0, sz * 0.21);
            spawn_box(
                &mut commands,
                &mut meshes,
                &chair_wood,
                Vec3::new(0.05, seat_y, 0.05),
                center + leg,
            );
        }
        spawn_box(
            &mut commands,
            &mut meshes,
            &chair_wood,
            Vec3::new(0.5, 0.55, 0.05),
            center + Vec3::new(0.0, seat_y + 0.3, facing * 0.23),
        );
    }

    // A shelf against the back wall, with spheres of rising shininess.
    let shelf_z = -HALF + 0.3;
    let shelf_x = 2.4;
    for x in [shelf_x - 1.1, shelf_x + 1.1] {
        spawn_box(
            &mut commands,
            &mut meshes,
            &wood,
            Vec3::new(0.06, 2.2, 0.5),
            Vec3::new(x, 1.1, shelf_z),
        );
    }
    let sphere_mesh = meshes.add(Sphere::new(0.22).mesh().uv(48, 24));
    let sphere_colors = [
        Color::srgb(0.8, 0.15, 0.15),
        Color::srgb(0.15, 0.7, 0.2),
        Color::srgb(0.2, 0.3, 0.85),
        Color::srgb(0.85, 0.75, 0.2),
    ];
    for (row, y) in [0.4, 1.1, 1.8].into_iter().enumerate() {
        spawn_box(
            &mut commands,
            &mut meshes,
            &wood,
            Vec3::new(2.2, 0.05, 0.5),
            Vec3::new(shelf_x, y, shelf_z),
        );
        if row == 2 {
            continue;
        }
        for (i, color) in sphere_colors.iter().enumerate() {
            // Shininess 4, 16, 64, 256 along the bottom shelf; 8 .. 512 above.
            let shininess = 4.0 * 4f32.powi(i as i32) * if row == 0 { 1.0 } else { 2.0 };
            let material = materials.add(
                PhongMaterial::from(*color).with_specular(Color::srgb(0.8, 0.8, 0.8), shininess),
            );
            commands.spawn((
                Mesh3d(sphere_mesh.clone()),
                MeshMaterial3d(material),
                Transform::from_xyz(shelf_x - 0.8 + 0.53 * i as f32, y + 0.245, shelf_z + 0.02),
            ));
        }
    }

    // Tori of different shininess on the table, and a big sphere on the floor.
    let torus_mesh = meshes.add(
        Torus::new(0.09, 0.22)
            .mesh()
            .minor_resolution(24)
            .major_resolution(48),
    );
    for (i, (color, shininess)) in [
        (Color::srgb(0.85, 0.45, 0.1), 8.0),
        (Color::srgb(0.6, 0.2, 0.7), 128.0),
    ]
    .into_iter()
    .enumerate()
    {
        let material =
            materials.add(PhongMaterial::from(color).with_specular(Color::WHITE, shininess));
        commands.spawn((
            Mesh3d(torus_mesh.clone()),
            MeshMaterial3d(material),
            Transform::from_translation(
                table_center + Vec3::new(-0.7 + 0.6 * i as f32, top_y + 0.13, 0.2),
            )
            .with_rotation(Quat::from_rotation_x(0.4 + 0.8 * i as f32)),
        ));
    }
    let ball = materials
        .add(PhongMaterial::from(Color::srgb(0.9, 0.9, 0.92)).with_specular(Color::WHITE, 64.0));
    commands.spawn((
        Mesh3d(meshes.add(Sphere::new(0.5).mesh().uv(64, 32))),
        MeshMaterial3d(ball),
        Transform::from_xyz(-3.0, 0.5, -2.6),
    ));

    // The desk lamp's body (its light is spawned in `spawn_lights`).
    let lamp_base = LAMP + Vec3::new(0.0, -LAMP.y + table_center.y + top_y + 0.04, 0.0);
    spawn_box(
        &mut commands,
        &mut meshes,
        &metal,
        Vec3::new(0.3, 0.04, 0.3),
        lamp_base + Vec3::new(0.0, 0.02, 0.0),
    );
    spawn_box(
        &mut commands,
        &mut meshes,
        &metal,
        Vec3::new(0.04, LAMP.y - lamp_base.y, 0.04),
        (lamp_base + LAMP) / 2.0,
    );
    commands.spawn((
        Mesh3d(meshes.add(Cone::new(0.16, 0.2).mesh().resolution(32))),
        MeshMaterial3d(metal.clone()),
        Transform::from_translation(LAMP + Vec3::new(0.0, 0.05, 0.0)),
    ));
}

/// Three low-poly spheres on pedestals, left to right flat, Gouraud and Phong
/// shaded: the facets of flat shading, and highlights that fall between
/// vertices, missed by Gouraud and caught by Phong.
fn spawn_shading_stand(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<PhongMaterial>>,
) {
    let pedestal = materials
        .add(PhongMaterial::from(Color::srgb(0.7, 0.7, 0.72)).with_specular(Color::BLACK, 1.0));
    let sphere = meshes.add(Sphere::new(0.3).mesh().uv(12, 8));
    for (i, mode) in ShadingMode::ALL.into_iter().enumerate() {
        let x = -2.4 + 0.8 * i as f32;
        spawn_box(
            &mut commands,
            &mut meshes,
            &pedestal,
            Vec3::new(0.4, 0.6, 0.4),
            Vec3::new(x, 0.3, 2.1),
        );
        let material = PhongMaterial::from(Color::srgb(0.2, 0.45, 0.85))
            .with_specular(Color::WHITE, 80.0)
            .with_shading(mode);
        commands.spawn((
            Mesh3d(sphere.clone()),
            MeshMaterial3d(materials.add(material)),
            Transform::from_xyz(x, 0.9, 2.1),
        ));
    }
}

/// The rug's centre line.
const RUG_X: f32 = 3.7;

/// A rug along the right wall: one quad, two triangles.
fn spawn_rug(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<PhongMaterial>>,
) {
    commands.spawn((
        Mesh3d(meshes.add(Plane3d::default().mesh().size(1.2, 8.6))),
        MeshMaterial3d(materials.add(
            PhongMaterial::from(Color::srgb(0.85, 0.82, 0.75)).with_specular(Color::BLACK, 1.0),
        )),
        Transform::from_xyz(RUG_X, 0.005, 0.0),
    ));
}

/// An axis-aligned box of `size` centred at `center`.
fn spawn_box(
    commands: &mut Commands,
    meshes: &mut Assets<Mesh>,
    material: &Handle<PhongMaterial>,
    size: Vec3,
    center: Vec3,
) {
    commands.spawn((
        Mesh3d(meshes.add(Cuboid::from_size(size))),
        MeshMaterial3d(material.clone()),
        Transform::from_translation(center),
    ));
}

/// Where the desk lamp's bulb hangs.
const LAMP: Vec3 = Vec3::new(0.75, 1.45, -1.75);
/// Where the ceiling bulb hangs.
const BULB: Vec3 = Vec3::new(0.0, 3.3, 0.0);

fn spawn_lights(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<PhongMaterial>>,
) {
    let glow = |color: Color| PhongMaterial {
        ambient: Color::BLACK,
        diffuse: Color::BLACK,
        specular: Color::BLACK,
        emissive: color,
        ..default()
    };

    // The ceiling bulb: a point light inside an emissive sphere, on a cord.
    let bulb_color = Color::srgb(1.0, 0.92, 0.75);
    commands.spawn((
        PhongPointLight {
            color: bulb_color,
            intensity: 1.3,
            attenuation: Attenuation::new(1.0, 0.14, 0.07),
            ..default()
        },
        Transform::from_translation(BULB),
        Mesh3d(meshes.add(Sphere::new(0.12).mesh().uv(24, 12))),
        MeshMaterial3d(materials.add(glow(bulb_color))),
    ));
    commands.spawn((
        Mesh3d(meshes.add(Cylinder::new(0.01, HEIGHT - BULB.y))),
        MeshMaterial3d(materials.add(glow(Color::srgb(0.05, 0.05, 0.05)))),
        Transform::from_translation(Vec3::new(BULB.x, (BULB.y + HEIGHT) / 2.0, BULB.z)),
    ));

    // Sunlight through the window in the left wall, falling into the room.
    commands.spawn((
        PhongDirectionalLight {
            color: Color::srgb(1.0, 0.93, 0.78),
            intensity: 0.7,
            ..default()
        },
        Transform::default().looking_to(Vec3::new(1.0, -0.75, 0.25), Vec3::Y),
    ));

    // The desk lamp: a spot pointing down at the table, with a glowing bulb.
    let lamp_color = Color::srgb(1.0, 0.85, 0.6);
    commands.spawn((
        PhongSpotLight {
            color: lamp_color,
            intensity: 3.0,
            attenuation: Attenuation::new(1.0, 0.35, 0.45),
            exponent: 10.0,
            cutoff_angle: 40f32.to_radians(),
            ..default()
        },
        Transform::from_translation(LAMP).looking_to(Vec3::new(-0.35, -1.0, 0.15), Vec3::X),
        Mesh3d(meshes.add(Sphere::new(0.05).mesh().uv(16, 8))),
        MeshMaterial3d(materials.add(glow(lamp_color))),
    ));

    // A small floor lamp at the far end of the rug: the rug is two long
    // triangles, so it shows how Gouraud colours are interpolated
    // (`--view floor`, screen-linear or perspective-correct).
    let floor_lamp = Vec3::new(RUG_X, 0.35, -3.9);
    commands.spawn((
        PhongPointLight {
            color: Color::srgb(1.0, 0.6, 0.3),
            intensity: 1.2,
            attenuation: Attenuation::new(0.2, 0.8, 1.5),
            ..default()
        },
        Transform::from_translation(floor_lamp),
        Mesh3d(meshes.add(Sphere::new(0.06).mesh().uv(16, 8))),
        MeshMaterial3d(materials.add(glow(Color::srgb(1.0, 0.6, 0.3)))),
    ));

    // A glowing crystal on the table, lit only by itself.
    commands.spawn((
        Mesh3d(meshes.add(Tetrahedron::default().mesh())),
        MeshMaterial3d(materials.add(glow(Color::srgb(0.2, 0.95, 0.6)))),
        Transform::from_xyz(-0.95, 0.95, -1.05).with_scale(Vec3::splat(0.2)),
    ));
}
