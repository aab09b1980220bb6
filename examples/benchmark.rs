//! Frame times of PhongMaterial (Phong, Gouraud, flat) against Bevy's own
//! `StandardMaterial` lit by Bevy's lights at the same positions, rendered
//! headless in one process run, one CSV line per configuration.
//!
//! ```text
//! cargo run --release --example benchmark -- [--frames N] [--warmup W] [--quick]
//!     [--config LIGHTS,OBJECTS,WxH[,unranged]]... [--save DIR]
//! ```
//!
//! Configurations vary one factor at a time around a base of 8 lights, 100
//! objects (spheres sharing one mesh and one material) and 1280×720: the
//! number of lights (1, 8, 64, 256, 1024, at 640×360 to keep the software
//! renderer's run short), of objects (1, 100, 10 000), and the resolution
//! (640×360, 1280×720, 1920×1080), and once 1024 lights without a range.
//! The lights sit on a grid over the spheres and reach three grid spacings
//! (Bevy's lights get the same `range`), so that about as many lights reach
//! each point whatever their number; `ranged` is false for the row whose
//! lights reach everywhere. Each is shown for `W` frames, then `N`
//! frames are timed (wall time per frame: `App::update`, which waits for the
//! previous frame's rendering). `ratio_to_standard` divides by the
//! `StandardMaterial` time of the same configuration. Where the device has
//! timestamp queries inside passes (Mesa's lavapipe has), the `gpu_*` columns
//! give the same from the GPU's clock: the sum of Bevy's top-level render
//! passes (`RenderDiagnosticsPlugin`), each frame counted once when its
//! timestamps come back; they are empty elsewhere. `batch_sets` is the
//! number of multi-draw batch sets (draw calls) Bevy's opaque phase held in
//! the last frame and `unbatched` the entities it drew one by one. `--quick`
//! runs only the base configuration; `--config LIGHTS,OBJECTS,WxH[,unranged]`
//! (repeatable) runs the configurations given instead.
//!
//! It first measures the CPU side: the time and the heap allocations per
//! frame of gathering 10 000 lights. `--save DIR` writes the last frame of each
//! configuration as a PNG, to check what was timed.

use std::{
    alloc::{GlobalAlloc, Layout, System},
    sync::atomic::{AtomicUsize, Ordering},
    time::{Duration, Instant},
};

/// Counts heap allocations, to show that gathering lights allocates nothing
/// per frame in steady state.
struct CountingAllocator;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, only counting calls.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract is passed on unchanged.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract is passed on unchanged.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// What the last frame's opaque phase held, from the render world: batch sets
/// (one multi-draw call each) and the entities left unbatched.
static OPAQUE_BATCH_SETS: AtomicUsize = AtomicUsize::new(0);
static OPAQUE_UNBATCHED: AtomicUsize = AtomicUsize::new(0);

/// Records how Bevy batched the opaque phase of every view.
fn count_batches(phases: Res<ViewBinnedRenderPhases<Opaque3d>>) {
    let (mut sets, mut unbatched) = (0, 0);
    for phase in phases.values() {
        sets += phase.multidrawable_meshes.len() + phase.batchable_meshes.len();
        unbatched += phase
            .unbatchable_meshes
            .values()
            .map(|bin| bin.entities.len())
            .sum::<usize>();
    }
    OPAQUE_BATCH_SETS.store(sets, Ordering::Relaxed);
    OPAQUE_UNBATCHED.store(unbatched, Ordering::Relaxed);
}

use bevy::{
    core_pipeline::core_3d::Opaque3d,
    diagnostic::DiagnosticsStore,
    light::PointLight as BevyPointLight,
    prelude::*,
    render::{
        Render, RenderApp, RenderSystems, diagnostic::RenderDiagnosticsPlugin,
        render_phase::ViewBinnedRenderPhases, renderer::RenderDevice, settings::WgpuFeatures,
    },
};
use bevy_phong::{
    PhongGatheredLights, PhongLightingPlugin, PhongPlugin, headless::HeadlessRenderer, prelude::*,
    reference::Light, render::LightGrid,
};

/// The material of one configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Standard,
    Phong,
    Gouraud,
    Flat,
}

impl Kind {
    fn label(self) -> &'static str {
        match self {
            Self::Standard => "standard",
            Self::Phong => "phong",
            Self::Gouraud => "gouraud",
            Self::Flat => "flat",
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Config {
    lights: usize,
    objects: usize,
    width: u32,
    height: u32,
    /// Whether the lights have a range (three grid spacings); without one
    /// every light reaches every pixel, the textbook model.
    ranged: bool,
}

#[derive(Component)]
struct BenchEntity;

fn configs(quick: bool) -> Vec<Config> {
    let base = Config {
        lights: 8,
        objects: 100,
        width: 1280,
        height: 720,
        ranged: true,
    };
    if quick {
        return vec![base];
    }
    let mut out = vec![base];
    for lights in [1, 64, 256, 1024] {
        out.push(Config {
            lights,
            width: 640,
            height: 360,
            ..base
        });
    }
    // The base again at 640×360, so that the lights sweep has its 8.
    out.push(Config {
        width: 640,
        height: 360,
        ..base
    });
    // What the light grid saves: the most lights, without a range.
    out.push(Config {
        lights: 1024,
        width: 640,
        height: 360,
        ranged: false,
        ..base
    });
    for objects in [1, 10_000] {
        out.push(Config { objects, ..base });
    }
    // 640×360 is the base of the lights sweep above.
    out.push(Config {
        width: 1920,
        height: 1080,
        ..base
    });
    out
}

/// A point on a grid of `count` cells over a square of side `size`.
fn grid(i: usize, count: usize, size: f32) -> Vec2 {
    let side = (count as f32).sqrt().ceil().max(1.0) as usize;
    let (x, z) = (i % side, i / side);
    let step = size / side as f32;
    Vec2::new(
        -size / 2.0 + step * (x as f32 + 0.5),
        -size / 2.0 + step * (z as f32 + 0.5),
    )
}

fn spawn(world: &mut World, config: Config, kind: Kind) {
    let stale: Vec<Entity> = world
        .query_filtered::<Entity, With<BenchEntity>>()
        .iter(world)
        .collect();
    for e in stale {
        world.despawn(e);
    }
    const AREA: f32 = 20.0;
    let radius = 0.4 * AREA / (config.objects as f32).sqrt().ceil();
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(Sphere::new(radius).mesh().uv(32, 16));
    let phong = world
        .resource_mut::<Assets<PhongMaterial>>()
        .add(PhongMaterial::from(Color::srgb(0.7, 0.5, 0.3)).with_specular(Color::WHITE, 32.0));
    let standard = world
        .resource_mut::<Assets<StandardMaterial>>()
        .add(StandardMaterial::from(Color::srgb(0.7, 0.5, 0.3)));
    for i in 0..config.objects {
        let p = grid(i, config.objects, AREA);
        let transform = Transform::from_xyz(p.x, radius, p.y);
        if kind == Kind::Standard {
            world.spawn((
                BenchEntity,
                Mesh3d(mesh.clone()),
                MeshMaterial3d(standard.clone()),
                transform,
            ));
        } else {
            world.spawn((
                BenchEntity,
                Mesh3d(mesh.clone()),
                MeshMaterial3d(phong.clone()),
                transform,
            ));
        }
    }
    // Lights on a grid of spacing `s`, `s` above the spheres' tops, reaching
    // three spacings: about the same number of lights reach each point
    // whatever their count, as in any many-lights scene. The attenuation
    // 1 / (1 + 100 d^2 / range^2) is down to 1/101 at the range, so its edge
    // hardly shows; unranged lights keep it.
    let side = (config.lights as f32).sqrt().ceil().max(1.0);
    let spacing = AREA / side;
    let reach = 3.0 * spacing;
    for i in 0..config.lights {
        let p = grid(i, config.lights, AREA);
        let transform = Transform::from_xyz(p.x, 2.0 * radius + spacing, p.y);
        if kind == Kind::Standard {
            world.spawn((
                BenchEntity,
                BevyPointLight {
                    // Lumens per light scaled with the floor area it covers.
                    intensity: 30_000.0 * (spacing / 2.5).powi(2),
                    range: if config.ranged { reach } else { 1.0e4 },
                    shadow_maps_enabled: false,
                    ..default()
                },
                transform,
            ));
        } else {
            world.spawn((
                BenchEntity,
                PhongPointLight {
                    intensity: 1.5,
                    attenuation: Attenuation::new(1.0, 0.0, 100.0 / (reach * reach)),
                    range: config.ranged.then_some(reach),
                    ..default()
                },
                transform,
            ));
        }
    }
    world.resource_mut::<PhongShading>().override_mode = match kind {
        Kind::Standard | Kind::Phong => Some(ShadingMode::Phong),
        Kind::Gouraud => Some(ShadingMode::Gouraud),
        Kind::Flat => Some(ShadingMode::Flat),
    };
}

/// `LIGHTS,OBJECTS,WIDTHxHEIGHT[,unranged]`, e.g. `1024,100,640x360`.
fn parse_config(text: &str) -> Option<Config> {
    let parts: Vec<&str> = text.split(',').collect();
    let (width, height) = parts.get(2)?.split_once('x')?;
    let ranged = match parts.get(3) {
        None => true,
        Some(&"unranged") => false,
        Some(_) => return None,
    };
    (parts.len() <= 4).then_some(())?;
    Some(Config {
        lights: parts[0].parse().ok()?,
        objects: parts[1].parse().ok()?,
        width: width.parse().ok().filter(|&w| w > 0)?,
        height: height.parse().ok().filter(|&h| h > 0)?,
        ranged,
    })
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() as f64 * p) as usize).min(sorted.len() - 1)]
}

/// Median and 95th percentile, in milliseconds, of one configuration.
struct Timing {
    /// Wall time per frame.
    wall: (f64, f64),
    /// GPU time per frame, where the device reports timestamps.
    gpu: Option<(f64, f64)>,
}

/// GPU time of the latest frame whose timestamps came back, in milliseconds,
/// and when it came: the sum of the `elapsed_gpu` of Bevy's top-level render
/// passes (`render/<pass>/elapsed_gpu`), counting only measurements taken
/// after `since` (a pass of the previous configuration keeps its last value).
fn gpu_frame_ms(world: &World, since: Instant) -> Option<(f64, Instant)> {
    let store = world.get_resource::<DiagnosticsStore>()?;
    let mut total: Option<(f64, Instant)> = None;
    for diagnostic in store.iter() {
        let mut parts = diagnostic.path().components();
        let top_level = parts.next() == Some("render")
            && parts.next().is_some()
            && parts.next() == Some("elapsed_gpu")
            && parts.next().is_none();
        if let Some(m) = diagnostic
            .measurement()
            .filter(|m| top_level && m.time > since)
        {
            let (sum, newest) = total.get_or_insert((0.0, m.time));
            *sum += m.value;
            *newest = (*newest).max(m.time);
        }
    }
    total
}

fn median_and_p95(mut times: Vec<f64>) -> (f64, f64) {
    times.sort_by(f64::total_cmp);
    (percentile(&times, 0.5), percentile(&times, 0.95))
}

/// Shows `warmup` frames, then times `frames`.
fn time_frames(r: &mut HeadlessRenderer, warmup: usize, frames: usize) -> Timing {
    for _ in 0..warmup {
        r.app_mut().update();
    }
    let mut since = Instant::now();
    let (mut wall, mut gpu) = (Vec::new(), Vec::new());
    for _ in 0..frames {
        let start = Instant::now();
        r.app_mut().update();
        wall.push(start.elapsed().as_secs_f64() * 1000.0);
        // Timestamps come back a frame or two late: each is counted once.
        if let Some((ms, at)) = gpu_frame_ms(r.world(), since) {
            gpu.push(ms);
            since = at;
        }
    }
    Timing {
        wall: median_and_p95(wall),
        gpu: (!gpu.is_empty()).then(|| median_and_p95(gpu)),
    }
}

/// CPU time of building the light grid for `count` ranged point lights
/// spread like the benchmark's (what a frame pays when lights move): the
/// median of `runs` builds, after one that sizes the buffers, and the mean
/// number of lights listed per cell.
fn grid_cost(count: usize, runs: usize) -> (Duration, f64) {
    let side = (count as f32).sqrt().ceil();
    let reach = 3.0 * 20.0 / side;
    let lights = (0..count)
        .map(|i| {
            let p = grid(i, count, 20.0);
            Light {
                position: Vec3::new(p.x, 2.0, p.y),
                attenuation: Vec3::new(1.0, 0.0, 100.0 / (reach * reach)),
                range: reach,
                ..default()
            }
        })
        .collect();
    let gathered = PhongGatheredLights::from_lights(lights, default(), default(), count);
    let (mut light_grid, mut scratch) = (LightGrid::default(), Vec::new());
    gathered.build_grid(&mut light_grid, &mut scratch);
    let mut times: Vec<Duration> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            gathered.build_grid(&mut light_grid, &mut scratch);
            start.elapsed()
        })
        .collect();
    times.sort();
    let per_cell = light_grid.indices.len() as f64 / light_grid.cells.len().max(1) as f64;
    (times[times.len() / 2], per_cell)
}

/// CPU time and heap allocations per frame of gathering `count` lights: the
/// median of `frames` updates of an app with only the lighting plugin, minus
/// the same app with no light (Bevy's own per-frame work).
fn gather_cost(count: usize, frames: usize) -> (Duration, f64) {
    let run = |lights: usize| {
        let mut app = App::new();
        app.add_plugins((MinimalPlugins, PhongLightingPlugin { max_lights: count }));
        for i in 0..lights {
            let p = grid(i, lights, 100.0);
            app.world_mut().spawn((
                PhongPointLight::default(),
                GlobalTransform::from_xyz(p.x, 3.0, p.y),
                InheritedVisibility::VISIBLE,
            ));
        }
        for _ in 0..10 {
            app.update();
        }
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        let mut times: Vec<Duration> = (0..frames)
            .map(|_| {
                let start = Instant::now();
                app.update();
                start.elapsed()
            })
            .collect();
        let allocations = (ALLOCATIONS.load(Ordering::Relaxed) - before) as f64 / frames as f64;
        times.sort();
        (times[times.len() / 2], allocations)
    };
    let (with, with_allocations) = run(count);
    let (without, without_allocations) = run(0);
    (
        with.saturating_sub(without),
        with_allocations - without_allocations,
    )
}

fn main() {
    let mut args = std::env::args().skip(1);
    let (mut frames, mut warmup, mut quick) = (30usize, 10usize, false);
    let mut save: Option<std::path::PathBuf> = None;
    let mut chosen: Vec<Config> = Vec::new();
    while let Some(arg) = args.next() {
        let mut number = |name: &str| -> usize {
            args.next().and_then(|v| v.parse().ok()).unwrap_or_else(|| {
                eprintln!("benchmark: {name} needs a number");
                std::process::exit(2)
            })
        };
        match arg.as_str() {
            "--frames" => frames = number("--frames").max(1),
            "--warmup" => warmup = number("--warmup"),
            "--quick" => quick = true,
            "--config" => {
                let text = args.next().unwrap_or_default();
                chosen.push(parse_config(&text).unwrap_or_else(|| {
                    eprintln!(
                        "benchmark: --config needs LIGHTS,OBJECTS,WIDTHxHEIGHT[,unranged], not `{text}`"
                    );
                    std::process::exit(2)
                }));
            }
            "--save" => save = args.next().map(Into::into),
            other => {
                eprintln!("benchmark: unknown argument `{other}`");
                std::process::exit(2);
            }
        }
    }

    // The CPU side first, while no renderer (no render thread, no pending
    // GPU readback on the shared task pools) is running.
    let (time, allocations) = gather_cost(10_000, 50);
    println!(
        "# gathering 10000 lights: {:.3} ms of CPU per frame (median of 50), \
         {allocations:.1} heap allocations per frame",
        time.as_secs_f64() * 1000.0
    );
    for count in [1024, 10_000] {
        let (time, per_cell) = grid_cost(count, 20);
        println!(
            "# building the light grid for {count} moving lights: {:.3} ms of CPU per change \
             (median of 20), {per_cell:.1} lights listed per cell",
            time.as_secs_f64() * 1000.0
        );
    }
    println!(
        "material,lights,ranged,objects,width,height,frames,median_ms,p95_ms,ratio_to_standard,gpu_median_ms,gpu_p95_ms,gpu_ratio_to_standard,batch_sets,unbatched"
    );
    let mut renderer: Option<(u32, u32, HeadlessRenderer)> = None;
    let run = if chosen.is_empty() {
        configs(quick)
    } else {
        chosen
    };
    for config in run {
        let size = (config.width, config.height);
        if renderer.as_ref().map(|(w, h, _)| (*w, *h)) != Some(size) {
            let plugin = PhongPlugin { max_lights: 1024 };
            let r = HeadlessRenderer::with_setup(size.0, size.1, plugin, |app| {
                // GPU time per render pass, where the device has timestamp queries.
                app.add_plugins(RenderDiagnosticsPlugin);
                app.sub_app_mut(RenderApp).add_systems(
                    Render,
                    count_batches
                        .after(RenderSystems::QueueSweep)
                        .before(RenderSystems::PhaseSort),
                );
            })
            .unwrap_or_else(|e| {
                eprintln!("benchmark: {e}");
                std::process::exit(1)
            });
            if renderer.is_none() {
                let features = r.world().resource::<RenderDevice>().features();
                let inside_passes =
                    WgpuFeatures::TIMESTAMP_QUERY | WgpuFeatures::TIMESTAMP_QUERY_INSIDE_PASSES;
                println!(
                    "# GPU timestamps inside render passes: {}",
                    if features.contains(inside_passes) {
                        "yes (gpu_* columns: Bevy's render diagnostics)"
                    } else {
                        "not supported by this device (gpu_* columns empty)"
                    }
                );
            }
            renderer = Some((size.0, size.1, r));
        }
        let r = &mut renderer.as_mut().unwrap().2;
        let eye = Transform::from_xyz(0.0, 14.0, 16.0).looking_at(Vec3::ZERO, Vec3::Y);
        let (mut standard_median, mut standard_gpu) = (f64::NAN, f64::NAN);
        for kind in [Kind::Standard, Kind::Phong, Kind::Gouraud, Kind::Flat] {
            spawn(r.world_mut(), config, kind);
            let camera = r.camera_bundle(eye);
            r.world_mut().spawn((BenchEntity, camera));
            let timing = time_frames(r, warmup, frames);
            let (median, p95) = timing.wall;
            if let Some(dir) = &save {
                let name = format!(
                    "{}_{}{}lights_{}objects_{}x{}.png",
                    kind.label(),
                    if config.ranged { "" } else { "unranged_" },
                    config.lights,
                    config.objects,
                    config.width,
                    config.height
                );
                let saved = r.capture().and_then(|f| f.save_png(dir.join(name)));
                if let Err(e) = saved {
                    eprintln!("benchmark: {e}");
                }
            }
            if kind == Kind::Standard {
                standard_median = median;
                standard_gpu = timing.gpu.map_or(f64::NAN, |(m, _)| m);
            }
            let gpu = match timing.gpu {
                Some((m, p)) => format!("{m:.3},{p:.3},{:.3}", m / standard_gpu),
                None => ",,".to_string(),
            };
            println!(
                "{},{},{},{},{},{},{frames},{median:.3},{p95:.3},{:.3},{gpu},{},{}",
                kind.label(),
                config.lights,
                config.ranged,
                config.objects,
                config.width,
                config.height,
                median / standard_median,
                OPAQUE_BATCH_SETS.load(Ordering::Relaxed),
                OPAQUE_UNBATCHED.load(Ordering::Relaxed),
            );
        }
    }
}
