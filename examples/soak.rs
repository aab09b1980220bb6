//! A soak run: headless, a small target, many frames in which everything the
//! plugin handles comes and goes, to show that nothing leaks, floods the log
//! or crashes.
//!
//! ```text
//! cargo run --release --example soak -- [--frames N] [--max-growth PERCENT] [--max-warnings N]
//!     [--shadows] [--gltf] [--keys hgvi] [--all]
//! ```
//!
//! Every frame, following a fixed schedule: lights are spawned and despawned
//! (their number swings from 0 past the light buffer's capacity of 64 and
//! back every 600 frames, every tenth of them shadowed, so that more ask for
//! shadow maps than cast them), a shadowed bulb is added and the last
//! frame's removed, materials (every other one blended) are added and
//! dropped, meshes spawned and despawned, scene roots replaced, a glTF scene
//! (`Features.gltf`: vertex colours, a morph target, a blended pane) kept
//! with its morph weight animated and respawned every 1000 frames, toggles
//! flipped, the keys `H` (shadows), `G` (shading), `V` (debug views) and
//! `I` (colour index) pressed (`H` in every frame of some stretches), and
//! the scene file rewritten and reloaded (every third time with a syntax
//! error, which must leave the last good scene). A sun, a bulb and a spot
//! cast shadows throughout.
//!
//! It prints the resident memory at the end of the warm-up (the first 20 %
//! of the frames, at least one full cycle of every change), in the middle
//! and at the end, the entity and asset counts there, the frame time and the
//! resident memory of the first and the last tenth of the frames, and the
//! warnings and errors logged, the most repeated by where they come from.
//! It exits with status 1 when memory grew by more than `--max-growth`
//! percent (default 5) from the warm-up's end, when the counts grew, when
//! more than `--max-warnings` (default: one per 100 frames, plus 20) were
//! logged, or when one place logged in more than one frame in 100 (a
//! warning repeated per frame). On lavapipe (software Vulkan) the GPU's
//! buffers and textures are the process's memory: the resident memory
//! counts them too.

use std::{
    alloc::{GlobalAlloc, Layout, System},
    collections::BTreeMap,
    path::PathBuf,
    process::ExitCode,
    sync::{
        Mutex,
        atomic::{AtomicUsize, Ordering},
    },
    time::Instant,
};

use bevy::{
    gltf::GltfAssetLabel,
    input::{
        ButtonState,
        keyboard::{Key, KeyboardInput},
    },
    light::{DirectionalLightShadowMap, PointLightShadowMap},
    log::{
        BoxedLayer, LogPlugin,
        tracing::{Event, Level, Subscriber},
        tracing_subscriber::{Layer, layer::Context},
    },
    prelude::*,
    render::{Render, RenderApp, render_resource::PipelineCache},
};
use bevy_phong::{interop::PhongGltfPlugin, prelude::*};
use bevy_phong_scanline::headless::{self, HeadlessRenderer};

/// The bytes Rust code holds on the heap (this app's, Bevy's, wgpu's):
/// what the process holds apart from the driver's own allocations (on
/// lavapipe: its GPU memory and its compiled shaders, C code's `malloc`).
static RUST_HEAP: AtomicUsize = AtomicUsize::new(0);

/// The system allocator, counting what Rust code holds.
struct CountingAllocator;

// SAFETY: every call is the system allocator's; the count is a side note.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's layout, passed on.
        let ptr = unsafe { System.alloc(layout) };
        if !ptr.is_null() {
            RUST_HEAP.fetch_add(layout.size(), Ordering::Relaxed);
        }
        ptr
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        RUST_HEAP.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: `ptr` came from `System` with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: `ptr` came from `System` with `layout`.
        let new = unsafe { System.realloc(ptr, layout, new_size) };
        if !new.is_null() {
            RUST_HEAP.fetch_add(new_size, Ordering::Relaxed);
            RUST_HEAP.fetch_sub(layout.size(), Ordering::Relaxed);
        }
        new
    }
}

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// glibc's `struct mallinfo2`: what `malloc` holds for everyone (Rust and
/// the driver's C code), apart from what the process maps itself (a JIT's
/// code pages).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[repr(C)]
#[derive(Default)]
struct MallInfo2 {
    arena: usize,
    ordblks: usize,
    smblks: usize,
    hblks: usize,
    hblkhd: usize,
    usmblks: usize,
    fsmblks: usize,
    uordblks: usize,
    fordblks: usize,
    keepcost: usize,
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
unsafe extern "C" {
    fn mallinfo2() -> MallInfo2;
}

/// The bytes `malloc` has handed out and not had back (0 where unknown).
fn malloc_in_use() -> usize {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // SAFETY: glibc's mallinfo2 takes nothing and returns a struct.
        let info = unsafe { mallinfo2() };
        info.uordblks + info.hblkhd
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    0
}

/// Warnings and errors logged, by any crate.
static WARNINGS: AtomicUsize = AtomicUsize::new(0);
static ERRORS: AtomicUsize = AtomicUsize::new(0);

/// Warnings and errors by where they are logged (the callsite's file and
/// line): one place logging every frame is a flood even under the total.
static BY_PLACE: Mutex<BTreeMap<String, usize>> = Mutex::new(BTreeMap::new());

/// Counts warnings and errors as they are logged.
struct CountingLayer;

impl<S: Subscriber> Layer<S> for CountingLayer {
    fn on_event(&self, event: &Event<'_>, _: Context<'_, S>) {
        let metadata = event.metadata();
        match *metadata.level() {
            Level::WARN => WARNINGS.fetch_add(1, Ordering::Relaxed),
            Level::ERROR => ERRORS.fetch_add(1, Ordering::Relaxed),
            _ => return,
        };
        let place = format!(
            "{}:{}",
            metadata.file().unwrap_or(metadata.target()),
            metadata.line().unwrap_or(0)
        );
        if let Ok(mut by_place) = BY_PLACE.lock() {
            *by_place.entry(place).or_default() += 1;
        }
    }
}

fn counting_layer(_: &mut App) -> Option<BoxedLayer> {
    Some(Box::new(CountingLayer))
}

struct Options {
    frames: u64,
    max_growth: f64,
    max_warnings: Option<usize>,
    /// Shadowed lights of every kind (`--shadows`).
    shadows: bool,
    /// The glTF scene with its morph weight animated (`--gltf`).
    gltf: bool,
    /// Which of the keys `h`, `g`, `v`, `i` are pressed (`--keys hgvi`).
    keys: String,
}

fn parse_args() -> Result<Options, String> {
    let mut options = Options {
        frames: 20_000,
        max_growth: 5.0,
        max_warnings: None,
        shadows: false,
        gltf: false,
        keys: String::new(),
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
            "--shadows" => options.shadows = true,
            "--gltf" => options.gltf = true,
            "--keys" => {
                options.keys = value("--keys")?;
                if let Some(c) = options.keys.chars().find(|c| !"hgvi".contains(*c)) {
                    return Err(format!("--keys: `{c}` is none of h, g, v, i"));
                }
            }
            "--all" => {
                options.shadows = true;
                options.gltf = true;
                options.keys = "hgvi".into();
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
    /// Render pipelines compiled (each shader variant met once).
    pipelines: usize,
    /// What Rust code holds on the heap ([`RUST_HEAP`]).
    rust_heap: usize,
    /// What `malloc` has handed out to anyone ([`malloc_in_use`]).
    malloc: usize,
}

/// The render world's pipeline count, as the render thread last saw it.
static PIPELINES: AtomicUsize = AtomicUsize::new(0);

fn count_pipelines(cache: Res<PipelineCache>) {
    PIPELINES.store(cache.pipelines().count(), Ordering::Relaxed);
}

fn sample(app: &App, frame: u64) -> Sample {
    let world = app.world();
    Sample {
        frame,
        resident: resident_bytes(),
        pipelines: PIPELINES.load(Ordering::Relaxed),
        rust_heap: RUST_HEAP.load(Ordering::Relaxed),
        malloc: malloc_in_use(),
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

/// The glTF scene the run keeps (made for the tests by
/// `assets/models/features/make_features.py`).
const FEATURES_GLTF: &str = include_str!("../assets/models/features/Features.gltf");

/// The light buffer holds this many; the run swings past it.
const CAPACITY: usize = 64;

/// What the run keeps spawned, oldest first.
#[derive(Default)]
struct Spawned {
    lights: Vec<Entity>,
    meshes: Vec<Entity>,
    roots: Vec<Entity>,
    /// The shadowed bulb added this frame, removed the next.
    flicker: Option<Entity>,
    /// The glTF scene's root.
    gltf: Option<Entity>,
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
    // The glTF scene (self-contained: its buffer and textures are data URIs).
    std::fs::write(assets.join("features.gltf"), FEATURES_GLTF).map_err(|e| e.to_string())?;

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
        PhongGltfPlugin::default(),
    ));
    app.sub_app_mut(RenderApp)
        .add_systems(Render, count_pipelines);
    app
        // Small shadow maps: software rendering draws every face of every map.
        .insert_resource(PointLightShadowMap { size: 64 })
        .insert_resource(DirectionalLightShadowMap { size: 128 });
    let mut renderer = HeadlessRenderer::from_app(app, 64, 64).map_err(|e| e.to_string())?;
    let camera =
        renderer.camera_bundle(Transform::from_xyz(0.0, 1.5, 5.0).looking_at(Vec3::ZERO, Vec3::Y));
    renderer.world_mut().spawn(camera);
    let scene: Handle<PhongScene> = renderer
        .world()
        .resource::<AssetServer>()
        .load("soak.phong.ron");
    // A sun, a bulb and a spot that cast shadows throughout.
    let world = renderer.world_mut();
    let shadows = options.shadows;
    world.spawn((
        PhongDirectionalLight {
            intensity: 0.3,
            shadows,
            ..default()
        },
        Transform::default().looking_to(Vec3::new(-0.3, -1.0, -0.4), Vec3::Y),
    ));
    world.spawn((
        PhongPointLight {
            intensity: 0.4,
            shadows,
            range: Some(8.0),
            ..default()
        },
        Transform::from_xyz(1.0, 2.5, 1.5),
    ));
    world.spawn((
        PhongSpotLight {
            intensity: 0.5,
            cutoff_angle: 0.6,
            shadows,
            ..default()
        },
        Transform::from_xyz(-1.5, 3.0, 1.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));

    let warm_up = options.frames / 5;
    let middle = warm_up + (options.frames - warm_up) / 2;
    let mut rng = Rng(0x50a4_2026);
    let mut spawned = Spawned::default();
    let mut samples = Vec::new();
    // Each frame's time, and the resident memory at the end of each tenth.
    let mut frame_ms = Vec::with_capacity(options.frames as usize);
    let mut tenths = Vec::new();
    let tenth = options.frames / 10;
    let started = Instant::now();
    for frame in 1..=options.frames {
        let frame_started = Instant::now();
        step(
            &mut renderer,
            options,
            frame,
            &mut rng,
            &mut spawned,
            &scene,
            &scene_file,
        )?;
        renderer.app_mut().update();
        frame_ms.push(1000.0 * frame_started.elapsed().as_secs_f64());
        if frame == warm_up || frame == middle || frame == options.frames {
            samples.push(sample(renderer.app_mut(), frame));
        }
        if frame.is_multiple_of(tenth) {
            tenths.push(sample(renderer.app_mut(), frame));
        }
    }
    let seconds = started.elapsed().as_secs_f64();
    std::fs::remove_dir_all(&assets).ok();

    println!(
        "soak: {} frames in {seconds:.1} s ({:.2} ms a frame)",
        options.frames,
        1000.0 * seconds / options.frames as f64
    );
    let mean = |ms: &[f64]| ms.iter().sum::<f64>() / ms.len() as f64;
    let mib = |bytes: u64| bytes as f64 / (1024.0 * 1024.0);
    let last = frame_ms.len() - tenth as usize;
    println!(
        "frame time: first tenth {:.2} ms, last tenth {:.2} ms; resident memory at the end of \
         the first tenth {:.1} MiB, of the last {:.1} MiB",
        mean(&frame_ms[..tenth as usize]),
        mean(&frame_ms[last..]),
        mib(tenths[0].resident),
        mib(tenths[tenths.len() - 1].resident)
    );
    println!("by tenths: frame,resident_mib,malloc_mib,rust_heap_mib,pipelines,mean_frame_ms");
    for (k, t) in tenths.iter().enumerate() {
        let ms = &frame_ms[k * tenth as usize..(k + 1) * tenth as usize];
        println!(
            "tenth {},{:.1},{:.1},{:.1},{},{:.2}",
            t.frame,
            mib(t.resident),
            mib(t.malloc as u64),
            mib(t.rust_heap as u64),
            t.pipelines,
            mean(ms)
        );
    }
    println!("frame,resident_mib,pipelines,entities,meshes,materials,images,warnings,errors");
    for s in &samples {
        println!(
            "{},{:.1},{},{},{},{},{},{},{}",
            s.frame,
            s.resident as f64 / (1024.0 * 1024.0),
            s.pipelines,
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
    let by_place = BY_PLACE.lock().map(|m| m.clone()).unwrap_or_default();
    let mut places: Vec<(&String, &usize)> = by_place.iter().collect();
    places.sort_by(|a, b| b.1.cmp(a.1));
    for (place, count) in places.iter().take(5) {
        println!("logged {count} times at {place}");
    }
    if logged > limit {
        return Err(format!(
            "{logged} warnings and errors logged, more than {limit} (a flood)"
        ));
    }
    let per_place = options.frames as usize / 100;
    if let Some((place, count)) = places.first().filter(|&&(_, &n)| n > per_place) {
        return Err(format!(
            "{count} warnings or errors logged at {place}, more than one frame in 100 (a \
             warning repeated per frame)"
        ));
    }
    Ok(())
}

/// One frame's changes.
fn step(
    renderer: &mut HeadlessRenderer,
    options: &Options,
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
            let shadows = options.shadows && spawned.lights.len().is_multiple_of(10);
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
                            shadows,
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
                            shadows,
                            ..default()
                        },
                        Transform::from_translation(p).looking_at(Vec3::ZERO, Vec3::Y),
                    ))
                    .id(),
                _ => world
                    .spawn((
                        PhongDirectionalLight {
                            intensity: 0.05,
                            shadows,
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
        // Every other one blended, half transparent.
        let blended = frame.is_multiple_of(10);
        let material = world
            .resource_mut::<Assets<PhongMaterial>>()
            .add(PhongMaterial {
                alpha_mode: if blended {
                    AlphaMode::Blend
                } else {
                    AlphaMode::Opaque
                },
                ..PhongMaterial::from(Color::srgba(
                    rng.unit(),
                    rng.unit(),
                    rng.unit(),
                    if blended { 0.5 } else { 1.0 },
                ))
                .with_shading(ShadingMode::ALL[(rng.next() % 3) as usize])
            });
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
    // A shadowed bulb added, and the last frame's removed.
    if options.shadows {
        if let Some(old) = spawned.flicker.take() {
            world.despawn(old);
        }
        let at = Vec3::new(
            rng.unit() * 4.0 - 2.0,
            1.0 + rng.unit(),
            rng.unit() * 4.0 - 2.0,
        );
        let flicker = PhongPointLight {
            intensity: 0.2,
            range: Some(4.0),
            shadows: true,
            ..default()
        };
        spawned.flicker = Some(world.spawn((flicker, Transform::from_translation(at))).id());
    }
    // The glTF scene: respawned every 1000 frames, its morph weight swung.
    if options.gltf && frame % 1000 == 1 {
        if let Some(old) = spawned.gltf.take() {
            world.despawn(old);
        }
        let features = world
            .resource::<AssetServer>()
            .load(GltfAssetLabel::Scene(0).from_asset("features.gltf"));
        let root = (
            WorldAssetRoot(features),
            Transform::from_xyz(0.0, -0.5, -1.0),
        );
        spawned.gltf = Some(world.spawn(root).id());
    }
    let weight = 0.5 + 0.5 * (frame as f32 / 30.0).sin();
    for mut weights in world.query::<&mut MorphWeights>().iter_mut(world) {
        weights.weights_mut().iter_mut().for_each(|w| *w = weight);
    }
    // Keys, as a window would send them: H (shadows) in every frame of the
    // first 50 of each 1000, else every 71 frames; G, V and I on their own
    // periods. Pressed and released in one frame: each frame a press.
    let mut keys = Vec::new();
    if frame % 1000 < 50 || frame.is_multiple_of(71) {
        keys.push((KeyCode::KeyH, "h"));
    }
    for (period, key, text) in [
        (97, KeyCode::KeyG, "g"),
        (89, KeyCode::KeyV, "v"),
        (113, KeyCode::KeyI, "i"),
    ] {
        if frame.is_multiple_of(period) {
            keys.push((key, text));
        }
    }
    keys.retain(|(_, text)| options.keys.contains(text));
    for (key_code, text) in keys {
        for state in [ButtonState::Pressed, ButtonState::Released] {
            world.write_message(KeyboardInput {
                key_code,
                logical_key: Key::Character(text.into()),
                state,
                text: None,
                repeat: false,
                window: Entity::PLACEHOLDER,
            });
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
