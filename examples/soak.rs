//! A soak run: headless, a small target, many frames in which everything the
//! plugin handles comes and goes, to show that nothing leaks, floods the log
//! or crashes.
//!
//! ```text
//! cargo run --release --example soak -- [--frames N] [--max-growth PERCENT] [--max-warnings N]
//! ```
//!
//! Every frame, following a fixed schedule: lights are spawned and despawned
//! (their number swings from 0 past the light buffer's capacity of 64 and
//! back every 600 frames), materials are added and dropped, meshes spawned
//! and despawned, scene roots replaced, toggles flipped, the scene-wide
//! shading override cycled, and the scene file rewritten and reloaded (every
//! third time with a syntax error, which must leave the last good scene).
//!
//! It prints the resident memory at the end of the warm-up (the first 20 %
//! of the frames, at least one full cycle of every change), in the middle
//! and at the end, the entity and asset counts there, and the warnings and
//! errors logged. It exits with status 1 when memory grew by more than
//! `--max-growth` percent (default 5) from the warm-up's end, when the counts
//! grew, or when more than `--max-warnings` (default: one per 100 frames,
//! plus 20) were logged.

use std::{
    path::PathBuf,
    process::ExitCode,
    sync::atomic::{AtomicUsize, Ordering},
    time::Instant,
};

use bevy::{
    log::{
        BoxedLayer, LogPlugin,
        tracing::{Event, Level, Subscriber},
        tracing_subscriber::{Layer, layer::Context},
    },
    prelude::*,
};
use bevy_phong::{
    prelude::*,
    tools::headless::{self, HeadlessRenderer},
};

/// Warnings and errors logged, by any crate.
static WARNINGS: AtomicUsize = AtomicUsize::new(0);
static ERRORS: AtomicUsize = AtomicUsize::new(0);

/// Counts warnings and errors as they are logged.
struct CountingLayer;

impl<S: Subscriber> Layer<S> for CountingLayer {
    fn on_event(&self, event: &Event<'_>, _: Context<'_, S>) {
        match *event.metadata().level() {
            Level::WARN => WARNINGS.fetch_add(1, Ordering::Relaxed),
            Level::ERROR => ERRORS.fetch_add(1, Ordering::Relaxed),
            _ => 0,
        };
    }
}

fn counting_layer(_: &mut App) -> Option<BoxedLayer> {
    Some(Box::new(CountingLayer))
}

struct Options {
    frames: u64,
    max_growth: f64,
    max_warnings: Option<usize>,
}

fn parse_args() -> Result<Options, String> {
    let mut options = Options {
        frames: 20_000,
        max_growth: 5.0,
        max_warnings: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match arg.as_str() {
            "--frames" => {
                options.frames = value("--frames")?
                    .parse()
                    .map_err(|_| "--frames: not a number")?
            }
            "--max-growth" => {
                options.max_growth = value("--max-growth")?
                    .parse()
                    .map_err(|_| "--max-growth: not a number")?
            }
            "--max-warnings" => {
                options.max_warnings = Some(
                    value("--max-warnings")?
                        .parse()
                        .map_err(|_| "--max-warnings: not a number")?,
                )
            }
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    if options.frames < 1000 {
        return Err("--frames: at least 1000 (the warm-up needs a full cycle)".into());
    }
    Ok(options)
}

/// Resident memory in bytes, from `/proc/self/statm` (0 where there is none).
fn resident_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1)?.parse::<u64>().ok())
        .map_or(0, |pages| pages * 4096)
}

/// What is in the app at one moment.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sample {
    frame: u64,
    resident: u64,
    entities: u32,
    meshes: usize,
    materials: usize,
    images: usize,
    warnings: usize,
    errors: usize,
}

fn sample(world: &World, frame: u64) -> Sample {
    Sample {
        frame,
        resident: resident_bytes(),
        entities: world.entities().count_spawned(),
        meshes: world.resource::<Assets<Mesh>>().len(),
        materials: world.resource::<Assets<PhongMaterial>>().len(),
        images: world.resource::<Assets<Image>>().len(),
        warnings: WARNINGS.load(Ordering::Relaxed),
        errors: ERRORS.load(Ordering::Relaxed),
    }
}

/// xorshift64: the same schedule every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn unit(&mut self) -> f32 {
        (self.next() % 10_000) as f32 / 10_000.0
    }
}

/// The two scene files the run alternates, and a broken one.
const SCENE_A: &str = r#"(
    materials: { "m": (diffuse: (0.8, 0.3, 0.2)) },
    objects: [(mesh: Sphere(radius: 0.5, sectors: 12, stacks: 8), material: "m")],
    lights: [Point(position: (1, 2, 2)), Directional()],
)"#;
const SCENE_B: &str = r#"(
    materials: { "m": (diffuse: (0.2, 0.3, 0.8), shading: Gouraud) },
    objects: [
        (mesh: Cube(size: (0.6, 0.6, 0.6)), material: "m", transform: (translation: (-0.8, 0, 0))),
        (mesh: Torus(minor_radius: 0.1, major_radius: 0.3), material: "m", transform: (translation: (0.8, 0, 0))),
    ],
    lights: [Spot(position: (0, 3, 1))],
)"#;
const SCENE_BROKEN: &str = "(\n    lights: [Point(position: (1, 2, ]),\n)";

/// The light buffer holds this many; the run swings past it.
const CAPACITY: usize = 64;

/// What the run keeps spawned, oldest first.
#[derive(Default)]
struct Spawned {
    lights: Vec<Entity>,
    meshes: Vec<Entity>,
    roots: Vec<Entity>,
}

fn main() -> ExitCode {
    let options = match parse_args() {
        Ok(options) => options,
        Err(message) => {
            eprintln!("soak: {message}");
            return ExitCode::from(2);
        }
    };
    match run(&options) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("soak: FAIL: {message}");
            ExitCode::from(1)
        }
    }
}

fn run(options: &Options) -> Result<(), String> {
    let assets: PathBuf =
        std::env::temp_dir().join(format!("bevy_phong_soak_{}", std::process::id()));
    std::fs::create_dir_all(&assets).map_err(|e| e.to_string())?;
    let scene_file = assets.join("soak.phong.ron");
    std::fs::write(&scene_file, SCENE_A).map_err(|e| e.to_string())?;

    let mut app = App::new();
    app.add_plugins((
        headless::default_plugins()
            .set(AssetPlugin {
                file_path: assets.to_string_lossy().into_owned(),
                ..default()
            })
            .set(LogPlugin {
                custom_layer: counting_layer,
                ..default()
            }),
        PhongPlugin {
            max_lights: CAPACITY,
        },
    ));
    let mut renderer = HeadlessRenderer::from_app(app, 64, 64).map_err(|e| e.to_string())?;
    let camera =
        renderer.camera_bundle(Transform::from_xyz(0.0, 1.5, 5.0).looking_at(Vec3::ZERO, Vec3::Y));
    renderer.world_mut().spawn(camera);
    let scene: Handle<PhongScene> = renderer
        .world()
        .resource::<AssetServer>()
        .load("soak.phong.ron");

    let warm_up = options.frames / 5;
    let middle = warm_up + (options.frames - warm_up) / 2;
    let mut rng = Rng(0x50a4_2026);
    let mut spawned = Spawned::default();
    let mut samples = Vec::new();
    let started = Instant::now();
    for frame in 1..=options.frames {
        step(
            &mut renderer,
            frame,
            &mut rng,
            &mut spawned,
            &scene,
            &scene_file,
        )?;
        renderer.app_mut().update();
        if frame == warm_up || frame == middle || frame == options.frames {
            samples.push(sample(renderer.world(), frame));
        }
    }
    let seconds = started.elapsed().as_secs_f64();
    std::fs::remove_dir_all(&assets).ok();

    println!(
        "soak: {} frames in {seconds:.1} s ({:.2} ms a frame)",
        options.frames,
        1000.0 * seconds / options.frames as f64
    );
    println!("frame,resident_mib,entities,meshes,materials,images,warnings,errors");
    for s in &samples {
        println!(
            "{},{:.1},{},{},{},{},{},{}",
            s.frame,
            s.resident as f64 / (1024.0 * 1024.0),
            s.entities,
            s.meshes,
            s.materials,
            s.images,
            s.warnings,
            s.errors
        );
    }
    let (start, end) = (samples[0], samples[samples.len() - 1]);
    let growth = 100.0 * (end.resident as f64 - start.resident as f64) / start.resident as f64;
    println!(
        "memory growth after the warm-up: {growth:+.2} % (limit {} %)",
        options.max_growth
    );
    if growth > options.max_growth {
        return Err(format!("memory grew by {growth:.2} % after the warm-up"));
    }
    // The schedule is periodic: the counts at the end are those of a
    // frame in the same phase, so they may not exceed the warm-up's much.
    let grew = |a: usize, b: usize| b > a + a / 10 + 8;
    if grew(start.entities as usize, end.entities as usize)
        || grew(start.meshes, end.meshes)
        || grew(start.materials, end.materials)
        || grew(start.images, end.images)
    {
        return Err(format!("the counts grew: {start:?} -> {end:?}"));
    }
    let logged = end.warnings + end.errors;
    let limit = options
        .max_warnings
        .unwrap_or(options.frames as usize / 100 + 20);
    if logged > limit {
        return Err(format!(
            "{logged} warnings and errors logged, more than {limit} (a flood)"
        ));
    }
    Ok(())
}

/// One frame's changes.
fn step(
    renderer: &mut HeadlessRenderer,
    frame: u64,
    rng: &mut Rng,
    spawned: &mut Spawned,
    scene: &Handle<PhongScene>,
    scene_file: &std::path::Path,
) -> Result<(), String> {
    let world = renderer.world_mut();
    // Lights: the target swings 0 -> 150 -> 0 every 600 frames (past the
    // capacity of 64 and back); three a frame come and go towards it.
    let phase = (frame % 600) as f32 / 600.0;
    let target = (150.0 * (1.0 - (2.0 * phase - 1.0).abs())) as usize;
    for _ in 0..3 {
        if spawned.lights.len() < target {
            let p = Vec3::new(
                rng.unit() * 6.0 - 3.0,
                rng.unit() * 3.0,
                rng.unit() * 6.0 - 3.0,
            );
            let light = match rng.next() % 3 {
                0 => world
                    .spawn((
                        PhongPointLight {
                            intensity: 0.3,
                            attenuation: Attenuation::new(1.0, 0.5, 0.5),
                            range: Some(3.0),
                            ..default()
                        },
                        Transform::from_translation(p),
                    ))
                    .id(),
                1 => world
                    .spawn((
                        PhongSpotLight {
                            intensity: 0.5,
                            cutoff_angle: 0.5,
                            ..default()
                        },
                        Transform::from_translation(p).looking_at(Vec3::ZERO, Vec3::Y),
                    ))
                    .id(),
                _ => world
                    .spawn((
                        PhongDirectionalLight {
                            intensity: 0.05,
                            ..default()
                        },
                        Transform::default().looking_to(-p, Vec3::Y),
                    ))
                    .id(),
            };
            spawned.lights.push(light);
        } else if spawned.lights.len() > target {
            let light = spawned.lights.remove(0);
            world.despawn(light);
        }
    }
    // Meshes with their own material: one every 5 frames, at most 20.
    if frame.is_multiple_of(5) {
        let sectors = 6 + (rng.next() % 20) as u32;
        let mesh = world
            .resource_mut::<Assets<Mesh>>()
            .add(Sphere::new(0.2).mesh().uv(sectors, sectors / 2 + 2));
        let material = world.resource_mut::<Assets<PhongMaterial>>().add(
            PhongMaterial::from(Color::srgb(rng.unit(), rng.unit(), rng.unit()))
                .with_shading(ShadingMode::ALL[(rng.next() % 3) as usize]),
        );
        let at = Vec3::new(
            rng.unit() * 4.0 - 2.0,
            rng.unit() * 2.0 - 1.0,
            rng.unit() - 0.5,
        );
        let entity = world
            .spawn((
                Mesh3d(mesh),
                MeshMaterial3d(material),
                Transform::from_translation(at),
            ))
            .id();
        spawned.meshes.push(entity);
        if spawned.meshes.len() > 20 {
            let old = spawned.meshes.remove(0);
            world.despawn(old);
        }
    }
    // A material changed in place every 3 frames.
    if frame.is_multiple_of(3)
        && let Some(&entity) = spawned.meshes.last()
        && let Some(handle) = world
            .get::<MeshMaterial3d<PhongMaterial>>(entity)
            .map(|m| m.0.clone())
        && let Some(mut material) = world
            .resource_mut::<Assets<PhongMaterial>>()
            .get_mut(&handle)
    {
        material.shininess = 1.0 + (frame % 100) as f32;
    }
    // Scene roots: a new one every 150 frames replaces the oldest of two.
    if frame % 150 == 1 {
        let root = world.spawn(PhongSceneRoot::new(scene.clone())).id();
        spawned.roots.push(root);
        if spawned.roots.len() > 2 {
            let old = spawned.roots.remove(0);
            world.despawn(old);
        }
    }
    // Toggles and the shading override.
    if frame.is_multiple_of(7) {
        let toggle = LightingToggle::ALL[(rng.next() % LightingToggle::ALL.len() as u64) as usize];
        world.resource_mut::<LightingToggles>().toggle(toggle);
    }
    if frame.is_multiple_of(50) {
        world.resource_mut::<PhongShading>().cycle_override();
    }
    // The scene file rewritten and reloaded: A, B, broken, A, B, broken, ...
    if frame.is_multiple_of(300) {
        let text = [SCENE_B, SCENE_BROKEN, SCENE_A][(frame / 300 % 3) as usize];
        std::fs::write(scene_file, text).map_err(|e| e.to_string())?;
        world.resource::<AssetServer>().reload("soak.phong.ron");
    }
    Ok(())
}
