//! Frame times of PhongMaterial (Phong, Gouraud, flat per vertex and per
//! pixel) against Bevy's own `StandardMaterial` lit by Bevy's lights at the
//! same positions, next to a constant-colour floor and a clear-only frame,
//! rendered headless in one process run, one CSV line per configuration and
//! kind. `docs/PERFORMANCE.md` explains the columns; `bash docs/benchmark.sh`
//! regenerates it and `docs/benchmark.csv`.
//!
//! ```text
//! cargo run --release --example benchmark -- [--frames N] [--warmup W] [--repeat R]
//!     [--budget SECONDS] [--quick]
//!     [--config LIGHTS,OBJECTS,WxH[,unranged][,moving][,defaults][,shadows][,hardware2x2][,two_sided][,own_materials|,changing_materials][,many_lights|,many_cubes|,many_morph_targets]]...
//!     [--save DIR] [--markdown FILE] [--key-change OBJECTS]
//! ```
//!
//! Configurations vary one factor at a time around a base of 8 lights, 100
//! objects (spheres sharing one mesh and one material) and 1280×720: the
//! number of lights (1 to 1024 at 640×360, and 10 000), still or moving, of
//! objects (1, 100, 1000, 10 000), a material per object for 1000 (still,
//! or each changed every frame: Bevy's `many_materials`), the resolution, shadows,
//! Bevy's camera defaults, and 1024 lights without a range; and three more
//! of Bevy's stress tests as scenes of their own (`many_lights`,
//! `many_cubes` with a material per cube, `many_morph_targets`: the `Scene` enum). Each run shows `W` frames, then times `N`
//! (wall time per frame, `App::update`, which waits for the previous frame's
//! rendering; and the GPU's own clock where the device has timestamp queries
//! inside passes), or what fits `--budget` seconds; the whole run is repeated
//! `R` times with the kinds' order rotated (`--kinds phong,gouraud`: only
//! those, with the floor and `standard`). It first measures the CPU side of
//! a change of lights. `--key-change OBJECTS` measures only the frame of a
//! scene-wide shading change (key `G`) on that many objects, against the
//! frames around it and against a `StandardMaterial` key change. `--save DIR` writes the last frame of each
//! configuration and kind as a PNG, to check what was timed.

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
    asset::uuid_handle,
    core_pipeline::{
        core_3d::Opaque3d,
        tonemapping::{DebandDither, Tonemapping},
    },
    diagnostic::DiagnosticsStore,
    light::{
        PointLight as BevyPointLight,
        cluster::{ClusterableObjects, Clusters, GlobalClusterSettings},
    },
    mesh::{
        VertexAttributeValues,
        morph::{MeshMorphWeights, MorphAttributes},
    },
    pbr::{
        GPU_CLUSTERING_INITIAL_INDEX_LIST_CAPACITY, GPU_CLUSTERING_INITIAL_Z_SLICE_LIST_CAPACITY,
        Material, MaterialPlugin,
    },
    prelude::*,
    render::{
        Render, RenderApp, RenderSystems,
        diagnostic::RenderDiagnosticsPlugin,
        render_phase::ViewBinnedRenderPhases,
        render_resource::AsBindGroup,
        renderer::{RenderAdapterInfo, RenderDevice},
        settings::WgpuFeatures,
    },
    shader::{Shader, ShaderRef},
    tasks::ComputeTaskPool,
};
use bevy_phong::{
    PhongGatheredLights, PhongLightingPlugin, PhongPlugin,
    normals::with_face_normals,
    prelude::*,
    reference::Light,
    tools::{
        gpu::{LightGrid, LightGridLimits, PhongLightUpload},
        systems::upload_phong_lights,
    },
};
use bevy_phong_scanline::headless::HeadlessRenderer;

/// What one run draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// Nothing: the camera clears its target (the frame's fixed cost).
    Clear,
    /// The objects in [`FloorMaterial`] (a constant colour through Bevy's
    /// mesh pipeline), no light: the floor under every lit material.
    Floor,
    Standard,
    Phong,
    Gouraud,
    /// Flat shading per vertex: the spheres' face-normal copy
    /// (`normals::with_face_normals`) and `flat_vertex_normals`.
    Flat,
    /// Flat shading per pixel: the indexed spheres, the face normal from the
    /// position's derivatives.
    FlatPerPixel,
}

impl Kind {
    /// Every kind, in the order of a configuration's first repetition (the
    /// later ones rotate it, so that no kind always runs first or last).
    const ALL: [Self; 7] = [
        Self::Clear,
        Self::Floor,
        Self::Standard,
        Self::Phong,
        Self::Gouraud,
        Self::Flat,
        Self::FlatPerPixel,
    ];

    fn label(self) -> &'static str {
        match self {
            Self::Clear => "clear",
            Self::Floor => "floor",
            Self::Standard => "standard",
            Self::Phong => "phong",
            Self::Gouraud => "gouraud",
            Self::Flat => "flat",
            Self::FlatPerPixel => "flat_per_pixel",
        }
    }

    /// Whether it is lit (and has lights to walk).
    fn lit(self) -> bool {
        !matches!(self, Self::Clear | Self::Floor)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Config {
    lights: usize,
    objects: usize,
    width: u32,
    height: u32,
    /// Whether the lights have a range (three grid spacings); without one
    /// every light reaches every pixel, the textbook model.
    ranged: bool,
    /// Whether every light moves every frame.
    moving: bool,
    /// Bevy's camera defaults (MSAA ×4, TonyMcMapface tonemapping,
    /// debanding) instead of none of them.
    bevy_defaults: bool,
    /// Every light casts shadows (Phong: `shadows`; Bevy:
    /// `shadow_maps_enabled`), over a floor under the objects.
    shadows: bool,
    /// Two-sided lighting on double-sided materials (`two_sided` in a
    /// `--config`): the vertex-lighting modes light both faces of every
    /// vertex.
    two_sided: bool,
    /// The camera's shadow filter: Bevy's default `Gaussian`, or
    /// `Hardware2x2` (`hardware2x2` in a `--config`).
    hardware_filter: bool,
    /// One material shared by every object, or one each.
    materials: Materials,
    /// What is drawn: the spheres under a grid of lights, or one of Bevy's
    /// stress tests.
    scene: Scene,
}

/// The scene of a configuration. Bevy's stress tests open a 1920×1080
/// window; their configurations here draw at the base's 1280×720.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scene {
    /// `OBJECTS` spheres on a square grid under `LIGHTS` point lights on a
    /// grid above them, seen from above at an angle.
    Spheres,
    /// Bevy's `many_lights` (`examples/stress_tests/many_lights.rs`): the
    /// camera at the centre of an inside-out sphere of radius 50 (an
    /// icosphere of 9 subdivisions), `LIGHTS` point lights of range 0.3 on
    /// it (a Fibonacci spiral, hues of their own) and a cube of side 5 at its
    /// top. Differences: Bevy's 100 000 lights are 78 983 in the default
    /// configurations (the most `PhongPlugin` holds), the hues follow the
    /// golden angle instead of a random generator, and the camera stands
    /// still (Bevy's turns).
    ManyLights,
    /// Bevy's `many_cubes` with `--vary-material-data-per-instance`:
    /// `OBJECTS` cubes on a Fibonacci sphere, each facing its centre, the
    /// camera at the centre, one directional light and an inside-out box
    /// around them. Bevy's 1.6 million cubes on a radius of 500 are
    /// `OBJECTS` here at the same spacing (radius `500 √(OBJECTS / 1.6
    /// million)`). Differences: Bevy's cubes have random half sizes from 0.25
    /// to 0.75 and materials drawn at random (with replacement) from as many
    /// as there are cubes; here every cube is a unit cube (half size 0.5,
    /// their mean) with a material of its own (`own_materials`) or all one.
    ManyCubes,
    /// After Bevy's `many_morph_targets`: `OBJECTS` copies of a mesh with
    /// eight morph targets (as `MorphStressTest.gltf`) on a square grid,
    /// every copy's weights changed every frame. Differences: Bevy loads
    /// Khronos's `MorphStressTest.gltf`, which this repository does not
    /// hold (here a UV sphere, 32 × 16, whose targets are bumps of its
    /// own), spawns 1024 copies in a vertical grid lit by one directional
    /// light and animates the weights with an `AnimationPlayer`; here 256
    /// copies in the spheres' scene (their grid, camera and `LIGHTS` point
    /// lights), the weights set by a system.
    ManyMorphTargets,
}

impl Scene {
    fn label(self) -> &'static str {
        match self {
            Self::Spheres => "spheres",
            Self::ManyLights => "many_lights",
            Self::ManyCubes => "many_cubes",
            Self::ManyMorphTargets => "many_morph_targets",
        }
    }

    /// Where the camera stands.
    fn eye(self) -> Transform {
        match self {
            Self::Spheres | Self::ManyMorphTargets => {
                Transform::from_xyz(0.0, 14.0, 16.0).looking_at(Vec3::ZERO, Vec3::Y)
            }
            // As Bevy's: at the centre, looking down −Z (its camera turns
            // slowly; this one stands still, for frames alike).
            Self::ManyLights | Self::ManyCubes => Transform::IDENTITY,
        }
    }
}

/// How the objects hold their materials.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Materials {
    /// One material shared by every object (and one mesh).
    Shared,
    /// A material of its own for each object, each a slightly other colour.
    PerObject,
    /// A material each, and every material's colour changed every frame
    /// (Bevy's `many_materials` stress test).
    Changing,
}

impl Materials {
    fn label(self) -> &'static str {
        match self {
            Self::Shared => "shared",
            Self::PerObject => "per_object",
            Self::Changing => "changing",
        }
    }
}

impl Config {
    /// Whether the configuration draws `kind`: those with a material per
    /// object draw the floor, `StandardMaterial`, Phong and Gouraud (the
    /// material's path is the same in every shading mode; flat per vertex
    /// at 10 000 objects takes tens of seconds a frame here).
    fn draws(&self, kind: Kind) -> bool {
        self.materials == Materials::Shared || !matches!(kind, Kind::Flat | Kind::FlatPerPixel)
    }

    /// The light capacity the configuration needs (`PhongPlugin::max_lights`
    /// and the light buffer).
    fn max_lights(&self) -> usize {
        self.lights.max(1024)
    }
}

#[derive(Component)]
struct BenchEntity;

/// The floor: one constant colour, through Bevy's mesh pipeline (its vertex
/// shader, the same bindings and draw path as any mesh material) and a
/// fragment shader that only returns it. Bevy's unlit `StandardMaterial` is
/// no floor: on lavapipe it costs more than the lit `PhongMaterial` (191.6
/// against 158.7 ms at the base configuration, `bash docs/benchmark.sh
/// --budget 1.5` of 2026-12-14), all of its PBR shader but the lights.
#[derive(Asset, TypePath, AsBindGroup, Clone)]
struct FloorMaterial {
    #[uniform(0)]
    color: LinearRgba,
}

/// `FloorMaterial`'s fragment shader.
const FLOOR_SHADER: Handle<Shader> = uuid_handle!("5b0e2c1a-8f47-4d3b-9e61-2a7c4f9d0b13");

const FLOOR_WGSL: &str = "
#import bevy_pbr::forward_io::VertexOutput
@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> color: vec4<f32>;
@fragment
fn fragment(in: VertexOutput) -> @location(0) vec4<f32> {
    return color;
}
";

impl Material for FloorMaterial {
    fn fragment_shader() -> ShaderRef {
        FLOOR_SHADER.into()
    }
}

fn configs(quick: bool) -> Vec<Config> {
    let base = Config {
        lights: 8,
        objects: 100,
        width: 1280,
        height: 720,
        ranged: true,
        moving: false,
        bevy_defaults: false,
        shadows: false,
        hardware_filter: false,
        two_sided: false,
        materials: Materials::Shared,
        scene: Scene::Spheres,
    };
    if quick {
        return vec![base];
    }
    let small = Config {
        width: 640,
        height: 360,
        ..base
    };
    let mut out = vec![
        base,
        // What users run: Bevy's camera defaults, for both materials.
        Config {
            bevy_defaults: true,
            ..base
        },
        // Shadows from every light, over a floor, with Bevy's default
        // filter and with the cheapest.
        Config {
            shadows: true,
            ..base
        },
        Config {
            shadows: true,
            hardware_filter: true,
            ..base
        },
        // Two-sided lighting: the vertex-lighting modes light both faces.
        Config {
            two_sided: true,
            ..base
        },
    ];
    for lights in [1, 8, 64, 256, 1024] {
        out.push(Config { lights, ..small });
    }
    // Moving lights, against the still ones of the sweep above (and 10 000
    // of each, with the light buffer raised to hold them).
    for lights in [64, 1024] {
        out.push(Config {
            lights,
            moving: true,
            ..small
        });
    }
    for moving in [false, true] {
        out.push(Config {
            lights: 10_000,
            moving,
            ..small
        });
    }
    // What the light grid saves: the most lights, without a range.
    out.push(Config {
        lights: 1024,
        ranged: false,
        ..small
    });
    for objects in [1, 1000, 10_000] {
        out.push(Config { objects, ..base });
    }
    // A material per object, still and changed every frame, against the
    // shared material of the rows above. Not 10 000 spheres each with its
    // own, all in view: more than 18 s a frame here (one batch set per
    // material without bindless, docs/PERFORMANCE.md); `many_cubes` below
    // has 10 000 materials, most of them out of view as in Bevy's.
    for materials in [Materials::PerObject, Materials::Changing] {
        out.push(Config {
            objects: 1000,
            materials,
            ..base
        });
    }
    // 640×360 is the base of the lights sweep above.
    out.push(Config {
        width: 1920,
        height: 1080,
        ..base
    });
    // Bevy's stress tests, sized to what lavapipe draws in a few seconds a
    // frame. `many_lights` has Bevy's 100 000 lights lowered to the most
    // that `PhongPlugin` holds in the storage binding every GPU allows
    // (both materials get the same lights).
    out.push(Config {
        lights: many_lights(),
        objects: 1,
        scene: Scene::ManyLights,
        ..base
    });
    out.push(Config {
        lights: 1,
        objects: 10_000,
        materials: Materials::PerObject,
        scene: Scene::ManyCubes,
        ..base
    });
    out.push(Config {
        lights: 8,
        objects: 256,
        scene: Scene::ManyMorphTargets,
        ..base
    });
    out
}

/// The lights of the `many_lights` configuration: Bevy's 100 000, or the
/// most `PhongPlugin` holds if fewer.
const MANY_LIGHTS: usize = 100_000;

/// [`MANY_LIGHTS`] within what `PhongPlugin` holds.
fn many_lights() -> usize {
    MANY_LIGHTS.min(bevy_phong::render::max_lights_within(
        bevy_phong::render::GUARANTEED_STORAGE_BINDING_BYTES,
    ))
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

/// A light that circles its place: a quarter of the grid spacing away,
/// once every 64 frames, each light at its own phase.
#[derive(Component)]
struct Orbit {
    home: Vec3,
    radius: f32,
    phase: f32,
}

/// Whether [`change_materials`] changes every material every frame.
#[derive(Resource, Default)]
struct ChangingMaterials(bool);

/// The colour of material `i` at frame `frame`: a hue of its own, turning a
/// little each frame (as Bevy's `many_materials`).
fn material_color(i: usize, frame: u32) -> Color {
    let hue = (i as f32 * 37.0 + frame as f32 * 3.0) % 360.0;
    Color::hsl(hue, 0.5, 0.5)
}

/// Gives every `PhongMaterial` and `StandardMaterial` the colour of its
/// place in its `Assets` at `frame`, which marks each one changed.
fn recolor_materials(world: &mut World, frame: u32) {
    for (i, (_, m)) in world
        .resource_mut::<Assets<PhongMaterial>>()
        .iter_mut()
        .enumerate()
    {
        m.diffuse = material_color(i, frame);
        m.ambient = m.diffuse;
    }
    for (i, (_, m)) in world
        .resource_mut::<Assets<StandardMaterial>>()
        .iter_mut()
        .enumerate()
    {
        m.base_color = material_color(i, frame);
    }
}

/// Changes every material every frame, where [`ChangingMaterials`] says so.
fn change_materials(world: &mut World, mut frame: Local<u32>) {
    if !world.resource::<ChangingMaterials>().0 {
        return;
    }
    *frame = frame.wrapping_add(1);
    recolor_materials(world, *frame);
}

/// Moves every orbiting light one step (every frame: each light changes).
fn move_lights(mut lights: Query<(&Orbit, &mut Transform)>, mut frame: Local<u32>) {
    *frame = frame.wrapping_add(1);
    let t = *frame as f32 * core::f32::consts::TAU / 64.0;
    for (orbit, mut transform) in &mut lights {
        let a = t + orbit.phase;
        transform.translation = orbit.home + orbit.radius * Vec3::new(a.cos(), 0.0, a.sin());
    }
}

fn spawn(world: &mut World, config: Config, kind: Kind) {
    let stale: Vec<Entity> = world
        .query_filtered::<Entity, With<BenchEntity>>()
        .iter(world)
        .collect();
    for e in stale {
        world.despawn(e);
    }
    if kind == Kind::Clear {
        return;
    }
    world.resource_mut::<ChangingMaterials>().0 = config.materials == Materials::Changing;
    world.resource_mut::<MorphingWeights>().0 = config.scene == Scene::ManyMorphTargets;
    set_shading(world, config, kind);
    match config.scene {
        Scene::Spheres => spawn_spheres(world, config, kind),
        Scene::ManyLights => spawn_many_lights(world, config, kind),
        Scene::ManyCubes => spawn_many_cubes(world, config, kind),
        Scene::ManyMorphTargets => spawn_many_morph_targets(world, config, kind),
    }
}

/// The scene-wide settings of `kind`: its shading mode, and two-sided
/// lighting where the configuration has it.
fn set_shading(world: &mut World, config: Config, kind: Kind) {
    world.resource_mut::<PhongGlobalLighting>().two_sided = config.two_sided;
    world.resource_mut::<PhongShading>().override_mode = match kind {
        Kind::Gouraud => Some(ShadingMode::Gouraud),
        Kind::Flat | Kind::FlatPerPixel => Some(ShadingMode::Flat),
        _ => Some(ShadingMode::Phong),
    };
}

/// A material of the kind's type, to give to an entity.
#[derive(Clone)]
enum KindMaterial {
    Standard(Handle<StandardMaterial>),
    Floor(Handle<FloorMaterial>),
    Phong(Handle<PhongMaterial>),
}

impl KindMaterial {
    /// A new material of `color` for `kind` (Phong's with a white
    /// highlight of shininess 32; flat per vertex with its face normals).
    fn new(world: &mut World, kind: Kind, color: Color) -> Self {
        match kind {
            Kind::Standard => Self::Standard(
                world
                    .resource_mut::<Assets<StandardMaterial>>()
                    .add(StandardMaterial::from(color)),
            ),
            Kind::Floor | Kind::Clear => Self::Floor(
                world
                    .resource_mut::<Assets<FloorMaterial>>()
                    .add(FloorMaterial {
                        color: color.into(),
                    }),
            ),
            _ => Self::Phong(
                world
                    .resource_mut::<Assets<PhongMaterial>>()
                    .add(PhongMaterial {
                        flat_vertex_normals: kind == Kind::Flat,
                        ..PhongMaterial::from(color).with_specular(Color::WHITE, 32.0)
                    }),
            ),
        }
    }

    fn insert(&self, mut entity: EntityWorldMut<'_>) {
        match self {
            Self::Standard(h) => entity.insert(MeshMaterial3d(h.clone())),
            Self::Floor(h) => entity.insert(MeshMaterial3d(h.clone())),
            Self::Phong(h) => entity.insert(MeshMaterial3d(h.clone())),
        };
    }
}

/// `mesh` as `kind` draws it (flat per vertex: the face-normal copy), added.
fn kind_mesh(world: &mut World, kind: Kind, mesh: Mesh) -> Handle<Mesh> {
    let mesh = if kind == Kind::Flat {
        with_face_normals(&mesh).expect("the benchmark's meshes are triangle lists")
    } else {
        mesh
    };
    world.resource_mut::<Assets<Mesh>>().add(mesh)
}

/// A point on a Fibonacci spiral over the unit sphere, point `i` of `n`
/// (Bevy's stress tests' `fibonacci_spiral_on_sphere`, with its offset
/// 0.36, and `spherical_polar_to_cartesian`).
fn fibonacci_on_sphere(i: usize, n: usize) -> Vec3 {
    const EPSILON: f64 = 0.36;
    let golden_ratio = 0.5 * (1.0 + 5.0f64.sqrt());
    let theta = core::f64::consts::TAU * (i as f64 / golden_ratio);
    let phi = (1.0 - 2.0 * (i as f64 + EPSILON) / (n as f64 - 1.0 + 2.0 * EPSILON))
        .clamp(-1.0, 1.0)
        .acos();
    let (sin_theta, cos_theta) = theta.sin_cos();
    let (sin_phi, cos_phi) = phi.sin_cos();
    Vec3::new(
        (cos_theta * sin_phi) as f32,
        (sin_theta * sin_phi) as f32,
        cos_phi as f32,
    )
}

/// The radius of `many_lights`' sphere.
const MANY_LIGHTS_RADIUS: f32 = 50.0;

/// Bevy's `many_lights` (see [`Scene::ManyLights`]).
fn spawn_many_lights(world: &mut World, config: Config, kind: Kind) {
    const LIGHT_RANGE: f32 = 0.3;
    let sphere = Sphere::new(MANY_LIGHTS_RADIUS)
        .mesh()
        .ico(9)
        .expect("9 subdivisions are within the icosphere's limit");
    let sphere = kind_mesh(world, kind, sphere);
    let white = KindMaterial::new(world, kind, Color::WHITE);
    let inside_out = world
        .spawn((
            BenchEntity,
            Mesh3d(sphere),
            Transform::from_scale(Vec3::NEG_ONE),
        ))
        .id();
    white.insert(world.entity_mut(inside_out));
    let cube = kind_mesh(world, kind, Cuboid::default().mesh().build());
    let pink = KindMaterial::new(world, kind, Color::srgb_u8(255, 20, 147));
    let top = world
        .spawn((
            BenchEntity,
            Mesh3d(cube),
            Transform::from_xyz(0.0, MANY_LIGHTS_RADIUS, 0.0).with_scale(Vec3::splat(5.0)),
        ))
        .id();
    pink.insert(world.entity_mut(top));
    if !kind.lit() {
        return;
    }
    let n = config.lights;
    let lights: Vec<_> = (0..n)
        .map(|i| {
            let transform =
                Transform::from_translation(MANY_LIGHTS_RADIUS * fibonacci_on_sphere(i, n));
            // A hue of its own (Bevy's are random): the golden angle apart.
            let color = Color::hsl((i as f32 * 137.507_76) % 360.0, 1.0, 0.5);
            (BenchEntity, transform, color)
        })
        .collect();
    if kind == Kind::Standard {
        world.spawn_batch(lights.into_iter().map(|(marker, transform, color)| {
            (
                marker,
                transform,
                BevyPointLight {
                    range: LIGHT_RANGE,
                    intensity: 1000.0,
                    color,
                    ..default()
                },
            )
        }));
    } else {
        world.spawn_batch(lights.into_iter().map(|(marker, transform, color)| {
            (
                marker,
                transform,
                PhongPointLight {
                    color,
                    intensity: 1.5,
                    attenuation: Attenuation::new(1.0, 0.0, 100.0 / (LIGHT_RANGE * LIGHT_RANGE)),
                    range: Some(LIGHT_RANGE),
                    ..default()
                },
            )
        }));
    }
}

/// Bevy's `many_cubes --vary-material-data-per-instance` (see
/// [`Scene::ManyCubes`]).
fn spawn_many_cubes(world: &mut World, config: Config, kind: Kind) {
    let n = config.objects;
    let radius = 500.0 * (n as f32 / 1.6e6).sqrt();
    let cube = kind_mesh(world, kind, Cuboid::default().mesh().build());
    let shared = KindMaterial::new(world, kind, Color::WHITE);
    for i in 0..n {
        let material = if config.materials == Materials::Shared {
            shared.clone()
        } else {
            // Bevy's are random bytes; these, a hue each.
            KindMaterial::new(world, kind, material_color(i, 0))
        };
        let entity = world
            .spawn((
                BenchEntity,
                Mesh3d(cube.clone()),
                Transform::from_translation(radius * fibonacci_on_sphere(i, n))
                    .looking_at(Vec3::ZERO, Vec3::Y),
            ))
            .id();
        material.insert(world.entity_mut(entity));
    }
    let box_mesh = kind_mesh(
        world,
        kind,
        Cuboid::from_size(Vec3::splat(radius * 2.2)).mesh().build(),
    );
    let around = world
        .spawn((
            BenchEntity,
            Mesh3d(box_mesh),
            Transform::from_scale(-Vec3::ONE),
        ))
        .id();
    shared.insert(world.entity_mut(around));
    if !kind.lit() {
        return;
    }
    let transform = Transform::IDENTITY.looking_at(Vec3::new(0.0, -1.0, -1.0), Vec3::Y);
    if kind == Kind::Standard {
        world.spawn((BenchEntity, DirectionalLight::default(), transform));
    } else {
        world.spawn((
            BenchEntity,
            PhongDirectionalLight {
                intensity: 1.0,
                ..default()
            },
            transform,
        ));
    }
}

/// The eight morph targets of `many_morph_targets`' sphere: target `t`
/// lifts the vertices around its own direction along their normals (a bump
/// of height 0.3 radius) and tilts their normals.
fn bump_targets(mesh: &Mesh, radius: f32) -> Vec<MorphAttributes> {
    let Some(VertexAttributeValues::Float32x3(positions)) =
        mesh.attribute(Mesh::ATTRIBUTE_POSITION)
    else {
        return Vec::new();
    };
    (0..MORPH_TARGETS)
        .flat_map(|t| {
            let centre = fibonacci_on_sphere(t, MORPH_TARGETS);
            positions.iter().map(move |p| {
                let n = Vec3::from_array(*p).normalize_or_zero();
                let closeness = n.dot(centre).max(0.0).powi(8);
                MorphAttributes::new(
                    0.3 * radius * closeness * n,
                    0.5 * closeness * (centre - n),
                    Vec3::ZERO,
                )
            })
        })
        .collect()
}

/// How many morph targets `many_morph_targets`' mesh has.
const MORPH_TARGETS: usize = 8;

/// Bevy's `many_morph_targets` (see [`Scene::ManyMorphTargets`]).
fn spawn_many_morph_targets(world: &mut World, config: Config, kind: Kind) {
    const AREA: f32 = 20.0;
    let radius = 0.4 * AREA / (config.objects as f32).sqrt().ceil();
    let sphere = Sphere::new(radius).mesh().uv(32, 16);
    let targets = bump_targets(&sphere, radius);
    // The face-normal copy first (it splits the vertices), then the
    // targets of its vertices.
    let sphere = if kind == Kind::Flat {
        with_face_normals(&sphere).expect("a sphere is a triangle list")
    } else {
        sphere
    };
    let targets = if kind == Kind::Flat {
        bump_targets(&sphere, radius)
    } else {
        targets
    };
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(sphere.with_morph_targets(targets));
    let material = KindMaterial::new(world, kind, Color::srgb(0.7, 0.5, 0.3));
    for i in 0..config.objects {
        let p = grid(i, config.objects, AREA);
        let entity = world
            .spawn((
                BenchEntity,
                Mesh3d(mesh.clone()),
                Transform::from_xyz(p.x, radius, p.y),
                MeshMorphWeights::Value {
                    weights: vec![0.0; MORPH_TARGETS],
                },
                MorphPhase(i as f32 * 0.37),
            ))
            .id();
        material.insert(world.entity_mut(entity));
    }
    if kind.lit() {
        spawn_grid_lights(world, config, kind, radius);
    }
}

/// Whether [`change_morph_weights`] changes the weights every frame.
#[derive(Resource, Default)]
struct MorphingWeights(bool);

/// A copy's phase in the weights' cycle.
#[derive(Component)]
struct MorphPhase(f32);

/// Turns every copy's morph weights one step (every frame, each copy
/// changes): target `t`'s weight rises and falls once every 64 frames,
/// the targets an eighth of the cycle apart.
fn change_morph_weights(
    morphing: Res<MorphingWeights>,
    mut copies: Query<(&MorphPhase, &mut MeshMorphWeights)>,
    mut frame: Local<u32>,
) {
    if !morphing.0 {
        return;
    }
    *frame = frame.wrapping_add(1);
    let t = *frame as f32 * core::f32::consts::TAU / 64.0;
    for (phase, mut weights) in &mut copies {
        if let MeshMorphWeights::Value { weights } = weights.as_mut() {
            for (k, w) in weights.iter_mut().enumerate() {
                let a = t + phase.0 + k as f32 * core::f32::consts::TAU / MORPH_TARGETS as f32;
                *w = 0.5 + 0.5 * a.sin();
            }
        }
    }
}

/// The spheres of the base scene (see [`Scene::Spheres`]).
fn spawn_spheres(world: &mut World, config: Config, kind: Kind) {
    const AREA: f32 = 20.0;
    let radius = 0.4 * AREA / (config.objects as f32).sqrt().ceil();
    let sphere = Sphere::new(radius).mesh().uv(32, 16);
    let sphere = if kind == Kind::Flat {
        with_face_normals(&sphere).expect("a sphere is a triangle list")
    } else {
        sphere
    };
    let mesh = world.resource_mut::<Assets<Mesh>>().add(sphere);
    let color = Color::srgb(0.7, 0.5, 0.3);
    let phong = world
        .resource_mut::<Assets<PhongMaterial>>()
        .add(PhongMaterial {
            flat_vertex_normals: kind == Kind::Flat,
            double_sided: config.two_sided,
            ..PhongMaterial::from(color).with_specular(Color::WHITE, 32.0)
        });
    let standard = world
        .resource_mut::<Assets<StandardMaterial>>()
        .add(StandardMaterial {
            double_sided: config.two_sided,
            cull_mode: (!config.two_sided).then_some(bevy::render::render_resource::Face::Back),
            ..StandardMaterial::from(color)
        });
    let floor = world
        .resource_mut::<Assets<FloorMaterial>>()
        .add(FloorMaterial {
            color: color.into(),
        });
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
        } else if kind == Kind::Floor {
            world.spawn((
                BenchEntity,
                Mesh3d(mesh.clone()),
                MeshMaterial3d(floor.clone()),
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
    if config.materials != Materials::Shared {
        give_each_object_its_material(world);
        recolor_materials(world, 0);
    }
    if config.shadows {
        // The floor the shadows fall on, in each kind's material.
        let floor_mesh = world
            .resource_mut::<Assets<Mesh>>()
            .add(Plane3d::default().mesh().size(AREA * 1.2, AREA * 1.2));
        let mut entity = world.spawn((BenchEntity, Mesh3d(floor_mesh), Transform::IDENTITY));
        match kind {
            Kind::Standard => entity.insert(MeshMaterial3d(standard.clone())),
            Kind::Floor => entity.insert(MeshMaterial3d(floor.clone())),
            _ => entity.insert(MeshMaterial3d(phong.clone())),
        };
    }
    if kind.lit() {
        spawn_grid_lights(world, config, kind, radius);
    }
}

/// The configuration's point lights over objects of `radius`.
fn spawn_grid_lights(world: &mut World, config: Config, kind: Kind, radius: f32) {
    const AREA: f32 = 20.0;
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
        let mut light = if kind == Kind::Standard {
            world.spawn((
                BenchEntity,
                BevyPointLight {
                    // Lumens per light scaled with the floor area it covers.
                    intensity: 30_000.0 * (spacing / 2.5).powi(2),
                    range: if config.ranged { reach } else { 1.0e4 },
                    shadow_maps_enabled: config.shadows,
                    ..default()
                },
                transform,
            ))
        } else {
            world.spawn((
                BenchEntity,
                PhongPointLight {
                    intensity: 1.5,
                    attenuation: Attenuation::new(1.0, 0.0, 100.0 / (reach * reach)),
                    range: config.ranged.then_some(reach),
                    shadows: config.shadows,
                    ..default()
                },
                transform,
            ))
        };
        if config.moving {
            light.insert(Orbit {
                home: transform.translation,
                radius: 0.25 * spacing,
                phase: i as f32 * 0.7,
            });
        }
    }
}

/// `LIGHTS,OBJECTS,WIDTHxHEIGHT[,unranged][,moving][,defaults][,shadows][,hardware2x2][,two_sided][,own_materials|,changing_materials][,many_lights|,many_cubes|,many_morph_targets]`, e.g.
/// `1024,100,640x360,moving`.
fn parse_config(text: &str) -> Option<Config> {
    let parts: Vec<&str> = text.split(',').collect();
    let (width, height) = parts.get(2)?.split_once('x')?;
    let mut config = Config {
        lights: parts[0].parse().ok()?,
        objects: parts[1].parse().ok()?,
        width: width.parse().ok().filter(|&w| w > 0)?,
        height: height.parse().ok().filter(|&h| h > 0)?,
        ranged: true,
        moving: false,
        bevy_defaults: false,
        shadows: false,
        hardware_filter: false,
        two_sided: false,
        materials: Materials::Shared,
        scene: Scene::Spheres,
    };
    for flag in &parts[3..] {
        match *flag {
            "unranged" => config.ranged = false,
            "moving" => config.moving = true,
            "defaults" => config.bevy_defaults = true,
            "shadows" => config.shadows = true,
            "hardware2x2" => config.hardware_filter = true,
            "two_sided" => config.two_sided = true,
            "own_materials" => config.materials = Materials::PerObject,
            "changing_materials" => config.materials = Materials::Changing,
            "many_lights" => config.scene = Scene::ManyLights,
            "many_cubes" => config.scene = Scene::ManyCubes,
            "many_morph_targets" => config.scene = Scene::ManyMorphTargets,
            _ => return None,
        }
    }
    // Bevy's stress tests have their own lights and no floor: the flags of
    // the spheres' lights and shadows would label rows with what they do
    // not do. Only `many_cubes` has materials to give each object.
    let stress = config.scene != Scene::Spheres;
    let lights_flags = config.moving || !config.ranged || config.shadows || config.two_sided;
    let own = config.materials != Materials::Shared;
    if stress && (lights_flags || (own && config.scene != Scene::ManyCubes)) {
        return None;
    }
    Some(config)
}

/// Sizes Bevy's GPU clustering lists for a camera about to be spawned (each
/// view starts with the sizes set when it appears). They start at 1024 Z
/// slices and 65 536 indices; when a frame overflows them, Bevy warns and
/// grows them ("the scene lighting may have been corrupted for a few
/// frames", `bevy_pbr::cluster::gpu`), as it does from 256 lights here. From
/// 256 lights they are sized up front, as that warning advises; below, left
/// at Bevy's defaults.
fn size_bevy_clustering(world: &mut World, lights: usize) {
    let Some(mut settings) = world.get_resource_mut::<GlobalClusterSettings>() else {
        return;
    };
    if let Some(gpu) = settings.gpu_clustering.as_mut() {
        let many = lights >= 256;
        gpu.initial_z_slice_list_capacity = if many {
            1 << 16
        } else {
            GPU_CLUSTERING_INITIAL_Z_SLICE_LIST_CAPACITY
        };
        gpu.initial_index_list_capacity = if many {
            // 1 << 20 overflowed for 1024 lights without a range (Bevy's
            // warning asked for 4 194 304).
            1 << 22
        } else {
            GPU_CLUSTERING_INITIAL_INDEX_LIST_CAPACITY
        };
    }
}

/// The `p` quantile of `sorted` by nearest rank: the smallest sample with at
/// least a share `p` of the samples at or below it (rank `ceil(p n)`).
fn nearest_rank(sorted: &[f64], p: f64) -> f64 {
    let rank = ((p * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

/// The median of `sorted` (the mean of the middle two of an even count).
fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

fn sorted(mut values: Vec<f64>) -> Vec<f64> {
    values.sort_by(f64::total_cmp);
    values
}

/// The frames of one run of one configuration and kind, in milliseconds.
#[derive(Default)]
struct Timing {
    /// Wall time per frame.
    wall: Vec<f64>,
    /// GPU time per frame, where the device reports timestamps.
    gpu: Vec<f64>,
    /// Warnings logged during the run (warm-up included).
    warnings: usize,
    /// From spawning the scene to its first frame rendered (the first two
    /// updates: extracting it, then rendering it, preparing its materials
    /// and pipelines), in milliseconds.
    first_frame: Option<f64>,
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

/// How long one run lasts: at least `warmup` frames shown and `frames`
/// timed, each cut short once `budget` has passed (but never below 2
/// warm-up and 5 timed frames), for the configurations whose frames take
/// seconds on a software renderer.
#[derive(Clone, Copy)]
struct RunLength {
    warmup: usize,
    frames: usize,
    budget: Option<Duration>,
}

/// Despawns the benchmark's entities and runs one update, in which the
/// previous scene's last frame finishes rendering: the next scene's first
/// frame (`Timing::first_frame`) then does not wait for it.
fn clear_scene(r: &mut HeadlessRenderer) {
    let stale: Vec<Entity> = r
        .world_mut()
        .query_filtered::<Entity, With<BenchEntity>>()
        .iter(r.world())
        .collect();
    for e in stale {
        r.world_mut().despawn(e);
    }
    r.app_mut().update();
}

/// Shows the warm-up frames, then times frames, as `length` says.
fn time_frames(r: &mut HeadlessRenderer, length: RunLength) -> Timing {
    let warnings = WARNINGS.load(Ordering::Relaxed);
    let over = |start: Instant, done: usize, least: usize| {
        done >= least && length.budget.is_some_and(|b| start.elapsed() > b)
    };
    let start = Instant::now();
    // Rendering is pipelined: an update extracts the world and waits for the
    // frame the previous one extracted. The scene's first frame is rendered
    // when its second update returns (the caller emptied the scene and let
    // the previous one finish, see `clear_scene`).
    let mut first_frame = 0.0;
    for done in 0..length.warmup {
        if over(start, done, 2) {
            break;
        }
        let frame = Instant::now();
        r.app_mut().update();
        if done < 2 {
            first_frame += frame.elapsed().as_secs_f64() * 1000.0;
        }
    }
    // (Fewer than two warm-up frames: not measured.)
    let first_frame = (length.warmup >= 2).then_some(first_frame);
    let mut since = Instant::now();
    let mut timing = Timing::default();
    let start = Instant::now();
    for done in 0..length.frames {
        if over(start, done, 5) {
            break;
        }
        let frame = Instant::now();
        r.app_mut().update();
        timing.wall.push(frame.elapsed().as_secs_f64() * 1000.0);
        // Timestamps come back a frame or two late: each is counted once.
        if let Some((ms, at)) = gpu_frame_ms(r.world(), since) {
            timing.gpu.push(ms);
            since = at;
        }
    }
    timing.warnings = WARNINGS.load(Ordering::Relaxed) - warnings;
    timing.first_frame = first_frame;
    timing
}

/// Counts the warnings and errors logged (Bevy's among them), to show that
/// no run logged one (a cluster overflow, a lost device).
struct WarningCounter;

static WARNINGS: AtomicUsize = AtomicUsize::new(0);

impl<S: tracing::Subscriber> bevy::log::tracing_subscriber::Layer<S> for WarningCounter {
    fn on_event(
        &self,
        event: &tracing::Event<'_>,
        _: bevy::log::tracing_subscriber::layer::Context<'_, S>,
    ) {
        if *event.metadata().level() <= tracing::Level::WARN {
            WARNINGS.fetch_add(1, Ordering::Relaxed);
        }
    }
}

/// Logs warnings and errors to stderr and counts them (the headless
/// renderer then leaves Bevy's `LogPlugin` out).
fn log_and_count_warnings() {
    use bevy::log::tracing_subscriber::{
        Layer, filter::LevelFilter, fmt, layer::SubscriberExt, registry,
    };
    let subscriber = registry()
        .with(
            fmt::layer()
                .with_writer(std::io::stderr)
                .with_filter(LevelFilter::WARN),
        )
        .with(WarningCounter);
    if tracing::subscriber::set_global_default(subscriber).is_err() {
        eprintln!("benchmark: a logger is already set; warnings are not counted");
    }
}

/// CPU time of building the light grid for `count` ranged point lights
/// spread like the benchmark's (what a frame pays when lights move): the
/// medians of `runs` builds as the plugin makes them (in parallel from 256
/// lights) and on one thread, after one that sizes the buffers, and the mean
/// number of lights listed per cell.
fn grid_cost(count: usize, runs: usize) -> (Duration, Duration, f64) {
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
    let (mut light_grid, mut spheres) = (LightGrid::default(), Vec::new());
    // Leaves each light's (position, reach) in `spheres`.
    gathered.build_grid(&mut light_grid, &mut spheres);
    let limits = LightGridLimits::for_lights(count);
    let mut median = |limits: LightGridLimits| {
        let mut times: Vec<Duration> = (0..runs)
            .map(|_| {
                let start = Instant::now();
                light_grid.rebuild(&spheres, limits);
                start.elapsed()
            })
            .collect();
        times.sort();
        times[times.len() / 2]
    };
    let parallel = median(limits);
    let one_thread = median(LightGridLimits {
        min_parallel_lights: u32::MAX,
        ..limits
    });
    let per_cell = light_grid.indices.len() as f64 / light_grid.cells.len().max(1) as f64;
    (parallel, one_thread, per_cell)
}

/// CPU time and heap allocations per frame of gathering `count` lights: the
/// median of `frames` updates of an app with the lighting plugin and the
/// main-world half of the upload, minus
/// the same app without what is measured. Still lights: minus the plugin
/// with no light (Bevy's own per-frame work). Moving lights (every light
/// moves every frame): minus the same lights moving without the plugin, so
/// what is left is what a change costs the crate in the main world
/// (gathering, sanitizing, building the grid, encoding what is uploaded).
fn gather_cost(count: usize, frames: usize, moving: bool) -> (Duration, f64) {
    let run = |lights: usize, plugin: bool| {
        let mut app = App::new();
        // Transforms propagate, so that a moved light changes what is gathered.
        app.add_plugins((MinimalPlugins, TransformPlugin));
        if plugin {
            // The lighting and what `PhongPlugin` adds to the main world for
            // the GPU: the grid and the encoded bytes of a change.
            app.add_plugins(PhongLightingPlugin { max_lights: count })
                .init_resource::<PhongLightUpload>()
                .add_systems(
                    PostUpdate,
                    upload_phong_lights.after(PhongSystems::GatherLights),
                );
        }
        app.add_systems(Update, move_lights);
        // Ranged as in `grid_cost`, so that a change rebuilds the grid.
        let reach = 3.0 * 100.0 / (lights as f32).sqrt().ceil();
        for i in 0..lights {
            let p = grid(i, lights, 100.0);
            let home = Vec3::new(p.x, 3.0, p.y);
            let mut light = app.world_mut().spawn((
                PhongPointLight {
                    range: Some(reach),
                    ..default()
                },
                Transform::from_translation(home),
                GlobalTransform::from_translation(home),
                InheritedVisibility::VISIBLE,
            ));
            if moving {
                light.insert(Orbit {
                    home,
                    radius: 0.5,
                    phase: i as f32 * 0.7,
                });
            }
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
    let (with, with_allocations) = run(count, true);
    let (without, without_allocations) = if moving {
        run(count, false)
    } else {
        run(0, true)
    };
    (
        with.saturating_sub(without),
        with_allocations - without_allocations,
    )
}

/// Lights walked against lights that reach, per surface point: for this
/// crate, the lights the grid lists where a point is (what the shader
/// walks) and those whose reach includes it, averaged over points on the
/// spheres' upper halves (the top and four points at 45 degrees).
fn grid_walk(world: &World, config: Config) -> (f64, f64) {
    let gathered = world.resource::<PhongGatheredLights>();
    let (mut light_grid, mut scratch) = (LightGrid::default(), Vec::new());
    gathered.build_grid(&mut light_grid, &mut scratch);
    let points = walk_points(config);
    let (mut walked, mut reaching) = (0usize, 0usize);
    for &point in &points {
        walked += light_grid.lights_at(point).len();
        reaching += gathered
            .lights()
            .iter()
            .filter(|l| l.position.distance(point) < gathered.reach(l))
            .count();
    }
    let n = points.len().max(1) as f64;
    (walked as f64 / n, reaching as f64 / n)
}

/// Surface points of the configuration's scene where [`grid_walk`] counts
/// lights: on the spheres (at most ~2000 points, a sample of the spheres
/// when there are many), on `many_lights`' sphere just inside its surface;
/// the cubes' points are their centres.
fn walk_points(config: Config) -> Vec<Vec3> {
    const AREA: f32 = 20.0;
    match config.scene {
        Scene::Spheres | Scene::ManyMorphTargets => {
            let radius = 0.4 * AREA / (config.objects as f32).sqrt().ceil();
            let s = core::f32::consts::FRAC_1_SQRT_2;
            let directions = [
                Vec3::Y,
                Vec3::new(s, s, 0.0),
                Vec3::new(-s, s, 0.0),
                Vec3::new(0.0, s, s),
                Vec3::new(0.0, s, -s),
            ];
            let step = (config.objects / 400).max(1);
            (0..config.objects)
                .step_by(step)
                .flat_map(|i| {
                    let p = grid(i, config.objects, AREA);
                    let centre = Vec3::new(p.x, radius, p.y);
                    directions.map(|d| centre + radius * d)
                })
                .collect()
        }
        Scene::ManyLights => (0..2000)
            .map(|i| (MANY_LIGHTS_RADIUS - 0.05) * fibonacci_on_sphere(i, 2000))
            .collect(),
        Scene::ManyCubes => {
            let radius = 500.0 * (config.objects as f32 / 1.6e6).sqrt();
            let step = (config.objects / 2000).max(1);
            (0..config.objects)
                .step_by(step)
                .map(|i| radius * fibonacci_on_sphere(i, config.objects))
                .collect()
        }
    }
}

/// For Bevy: the mean number of lights in the clusters of the camera that
/// hold any (what a fragment in them walks), and the cluster grid's size.
fn cluster_walk(world: &mut World) -> Option<(f64, UVec3)> {
    let mut clusters = world.query::<&Clusters>();
    let clusters = clusters.iter(world).next()?;
    let ClusterableObjects::Cpu(cells) = &clusters.clusterable_objects else {
        // GPU clustering: the CPU does not know the lists.
        eprintln!("benchmark: Bevy clusters on the GPU; no light counts per cluster");
        return None;
    };
    let counts: Vec<u32> = cells
        .iter()
        .map(|c| c.counts.point_lights + c.counts.spot_lights)
        .filter(|&n| n > 0)
        .collect();
    let mean = counts.iter().map(|&n| n as f64).sum::<f64>() / counts.len().max(1) as f64;
    Some((mean, clusters.dimensions))
}

/// What is printed for one configuration and kind, over its repetitions.
struct Row {
    config: Config,
    kind: Kind,
    /// One timing per repetition.
    runs: Vec<Timing>,
    /// Lights walked and reaching per surface point (see [`grid_walk`] and
    /// [`cluster_walk`]).
    walk: Option<(f64, f64)>,
    /// Bevy's cluster grid, for `standard`.
    clusters: Option<UVec3>,
    batch_sets: usize,
    unbatched: usize,
}

impl Row {
    /// The median of the repetitions' medians, and their spread (max - min)
    /// over it, in percent.
    fn median_and_spread(&self, gpu: bool) -> Option<(f64, f64)> {
        let medians: Vec<f64> = self
            .runs
            .iter()
            .map(|t| if gpu { &t.gpu } else { &t.wall })
            .filter(|v| !v.is_empty())
            .map(|v| median(&sorted(v.clone())))
            .collect();
        if medians.is_empty() {
            return None;
        }
        let medians = sorted(medians);
        let m = median(&medians);
        let spread = (medians[medians.len() - 1] - medians[0]) / m * 100.0;
        Some((m, spread))
    }

    /// The median over the repetitions of the first frame after spawning.
    fn first_frame(&self) -> Option<f64> {
        let firsts: Vec<f64> = self.runs.iter().filter_map(|t| t.first_frame).collect();
        (!firsts.is_empty()).then(|| median(&sorted(firsts)))
    }

    /// The 95th percentile by nearest rank over every timed frame, and how
    /// many there were.
    fn p95(&self, gpu: bool) -> (f64, usize) {
        let all: Vec<f64> = self
            .runs
            .iter()
            .flat_map(|t| if gpu { t.gpu.clone() } else { t.wall.clone() })
            .collect();
        let n = all.len();
        if n == 0 {
            return (f64::NAN, 0);
        }
        (nearest_rank(&sorted(all), 0.95), n)
    }
}

const HEADER: &str = "material,lights,ranged,moving,bevy_defaults,shadows,shadow_filter,two_sided,materials,objects,width,height,\
samples,median_ms,p95_ms,spread_pct,ratio_to_standard,above_floor_ms,lighting_ratio,first_frame_ms,\
gpu_samples,gpu_median_ms,gpu_p95_ms,gpu_spread_pct,gpu_ratio_to_standard,\
batch_sets,unbatched,lights_walked,lights_reaching,bevy_clusters,warnings,scene";

const USAGE: &str =
    "usage: benchmark [--frames N] [--warmup W] [--repeat R] [--budget SECONDS] [--quick]
    [--config LIGHTS,OBJECTS,WxH[,unranged][,moving][,defaults][,shadows][,hardware2x2][,two_sided][,own_materials|,changing_materials][,many_lights|,many_cubes|,many_morph_targets]]...
    [--kinds KIND,...] [--save DIR] [--markdown FILE] [--key-change OBJECTS]
  KIND: clear, floor, standard, phong, gouraud, flat, flat_per_pixel";

fn main() {
    let mut args = std::env::args().skip(1);
    let mut length = RunLength {
        warmup: 30,
        frames: 100,
        budget: None,
    };
    let (mut repeat, mut quick) = (3usize, false);
    // `--kinds`: only these kinds (and the floor and `standard`, which the
    // ratios need).
    let mut only: Option<Vec<Kind>> = None;
    let mut save: Option<std::path::PathBuf> = None;
    let mut markdown: Option<std::path::PathBuf> = None;
    let mut chosen: Vec<Config> = Vec::new();
    while let Some(arg) = args.next() {
        let mut value = |name: &str| -> String {
            args.next().unwrap_or_else(|| {
                eprintln!("benchmark: {name} needs a value\n{USAGE}");
                std::process::exit(2)
            })
        };
        let mut number = |name: &str| -> f64 {
            let text = value(name);
            text.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v >= 0.0)
                .unwrap_or_else(|| {
                    eprintln!("benchmark: {name} needs a number, not `{text}`\n{USAGE}");
                    std::process::exit(2)
                })
        };
        match arg.as_str() {
            "--frames" => length.frames = (number("--frames") as usize).max(1),
            "--warmup" => length.warmup = number("--warmup") as usize,
            "--repeat" => repeat = (number("--repeat") as usize).max(1),
            "--budget" => length.budget = Some(Duration::from_secs_f64(number("--budget"))),
            "--quick" => quick = true,
            "--kinds" => {
                let text = value("--kinds");
                let kinds: Option<Vec<Kind>> = text
                    .split(',')
                    .map(|label| Kind::ALL.into_iter().find(|k| k.label() == label))
                    .collect();
                only = Some(kinds.unwrap_or_else(|| {
                    eprintln!("benchmark: bad --kinds `{text}`\n{USAGE}");
                    std::process::exit(2)
                }));
            }
            "--config" => {
                let text = value("--config");
                chosen.push(parse_config(&text).unwrap_or_else(|| {
                    eprintln!("benchmark: bad --config `{text}`\n{USAGE}");
                    std::process::exit(2)
                }));
            }
            "--save" => save = Some(value("--save").into()),
            "--markdown" => markdown = Some(value("--markdown").into()),
            "--key-change" => {
                key_change(number("--key-change") as usize);
                return;
            }
            other => {
                eprintln!("benchmark: unknown argument `{other}`\n{USAGE}");
                std::process::exit(2);
            }
        }
    }
    log_and_count_warnings();
    let started = Instant::now();

    // The CPU side first, while no renderer (no render thread, no pending
    // GPU readback on the shared task pools) is running.
    let mut notes: Vec<String> = Vec::new();
    let mut note = |line: String| {
        println!("# {line}");
        notes.push(line);
    };
    let (time, allocations) = gather_cost(10_000, 50, false);
    note(format!(
        "gathering 10000 still lights: {:.3} ms of CPU per frame (median of 50), \
         {allocations:.1} heap allocations per frame",
        time.as_secs_f64() * 1000.0
    ));
    for count in [1024, 10_000] {
        let (gather, allocations) = gather_cost(count, 50, true);
        let (build, one_thread, per_cell) = grid_cost(count, 20);
        note(format!(
            "{count} moving lights, CPU per frame: gathering, building the grid and \
             encoding the upload {:.3} ms ({allocations:.1} heap allocations), of which \
             building the light grid alone {:.3} ms on {threads} threads, {:.3} ms on one \
             ({per_cell:.1} lights listed per cell); medians of 50 and 20",
            gather.as_secs_f64() * 1000.0,
            build.as_secs_f64() * 1000.0,
            one_thread.as_secs_f64() * 1000.0,
            threads = ComputeTaskPool::get().thread_num() + 1,
        ));
    }

    let run = if chosen.is_empty() {
        configs(quick)
    } else {
        chosen
    };
    let mut rows: Vec<Row> = run
        .iter()
        .flat_map(|&config| {
            Kind::ALL.map(|kind| Row {
                config,
                kind,
                runs: Vec::new(),
                walk: None,
                clusters: None,
                batch_sets: 0,
                unbatched: 0,
            })
        })
        .collect();
    let mut renderer: Option<((u32, u32, usize), HeadlessRenderer)> = None;
    let mut timestamps_reported = false;
    // Every configuration once per repetition, its kinds in an order that
    // rotates with the repetition: slow drift of the machine (heat, other
    // work) falls on every kind alike.
    for repetition in 0..repeat {
        for (c, config) in run.iter().enumerate() {
            let key = (config.width, config.height, config.max_lights());
            if renderer.as_ref().map(|(k, _)| *k) != Some(key) {
                // The old renderer goes first (its device and frames).
                drop(renderer.take());
                let plugin = PhongPlugin {
                    max_lights: config.max_lights(),
                };
                let r = bench_renderer(key.0, key.1, plugin);
                if !timestamps_reported {
                    timestamps_reported = true;
                    let features = r.world().resource::<RenderDevice>().features();
                    let inside_passes =
                        WgpuFeatures::TIMESTAMP_QUERY | WgpuFeatures::TIMESTAMP_QUERY_INSIDE_PASSES;
                    note(format!(
                        "GPU timestamps inside render passes: {}",
                        if features.contains(inside_passes) {
                            "yes (gpu_* columns: Bevy's render diagnostics)"
                        } else {
                            "not supported by this device (gpu_* columns empty)"
                        }
                    ));
                    // A material per object batches only where Bevy's
                    // materials are bindless (one batch set per slab of
                    // materials instead of one per material).
                    let bindless =
                        StandardMaterial::bindless_supported(r.world().resource::<RenderDevice>());
                    note(format!(
                        "bindless materials (StandardMaterial): {}",
                        if bindless {
                            "yes"
                        } else {
                            "not supported by this device (one batch set per material)"
                        }
                    ));
                    let adapter = r.world().resource::<RenderAdapterInfo>();
                    note(format!(
                        "adapter: {} ({}, {}); CPU: {}, {} threads",
                        adapter.name,
                        adapter.driver,
                        adapter.driver_info,
                        cpu_model(),
                        std::thread::available_parallelism().map_or(0, |n| n.get()),
                    ));
                }
                renderer = Some((key, r));
            }
            let r = &mut renderer.as_mut().unwrap().1;
            let mut kinds = Kind::ALL;
            kinds.rotate_left(repetition % Kind::ALL.len());
            let chosen = |k: Kind| {
                only.as_ref().is_none_or(|only| {
                    only.contains(&k) || matches!(k, Kind::Floor | Kind::Standard)
                })
            };
            for kind in kinds.into_iter().filter(|&k| config.draws(k) && chosen(k)) {
                eprintln!(
                    "[{:6.0} s] repetition {}/{repeat}, configuration {}/{}, {}",
                    started.elapsed().as_secs_f64(),
                    repetition + 1,
                    c + 1,
                    run.len(),
                    kind.label()
                );
                clear_scene(r);
                spawn(r.world_mut(), *config, kind);
                size_bevy_clustering(r.world_mut(), config.lights);
                let camera = r.camera_bundle(config.scene.eye());
                // The camera is where shadow LODs are measured from (Bevy
                // warns when no camera renders to a window and none is).
                let mut camera =
                    r.world_mut()
                        .spawn((BenchEntity, camera, bevy::camera::ShadowLodOrigin));
                if config.hardware_filter {
                    camera.insert(bevy::light::ShadowFilteringMethod::Hardware2x2);
                }
                if config.bevy_defaults {
                    camera.insert((
                        Msaa::Sample4,
                        Tonemapping::TonyMcMapface,
                        DebandDither::Enabled,
                    ));
                }
                let timing = time_frames(r, length);
                let row = &mut rows
                    [c * Kind::ALL.len() + Kind::ALL.iter().position(|k| *k == kind).unwrap()];
                row.runs.push(timing);
                row.batch_sets = OPAQUE_BATCH_SETS.load(Ordering::Relaxed);
                row.unbatched = OPAQUE_UNBATCHED.load(Ordering::Relaxed);
                if repetition == 0 {
                    match kind {
                        Kind::Phong | Kind::Gouraud | Kind::Flat | Kind::FlatPerPixel => {
                            row.walk = Some(grid_walk(r.world(), *config));
                        }
                        Kind::Standard => {
                            if let Some((walked, dims)) = cluster_walk(r.world_mut()) {
                                let reaching = grid_walk(r.world(), *config).1;
                                row.walk = Some((walked, reaching));
                                row.clusters = Some(dims);
                            }
                        }
                        _ => {}
                    }
                    if let Some(dir) = &save {
                        let name = format!(
                            "{}_{}{}{}{}{}{}{}{}lights_{}objects_{}x{}.png",
                            kind.label(),
                            match config.scene {
                                Scene::Spheres => String::new(),
                                scene => format!("{}_", scene.label()),
                            },
                            if config.ranged { "" } else { "unranged_" },
                            if config.moving { "moving_" } else { "" },
                            if config.bevy_defaults {
                                "defaults_"
                            } else {
                                ""
                            },
                            match (config.shadows, config.hardware_filter) {
                                (false, _) => "",
                                (true, false) => "shadows_",
                                (true, true) => "shadows_hardware2x2_",
                            },
                            if config.two_sided { "two_sided_" } else { "" },
                            match config.materials {
                                Materials::Shared => "",
                                Materials::PerObject => "own_materials_",
                                Materials::Changing => "changing_materials_",
                            },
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
                }
            }
        }
    }
    print_rows(&rows);
    note(format!(
        "{} configurations x {} kinds x {repeat} repetitions in {:.0} s (warm-up {} frames, \
         {} timed{})",
        run.len(),
        Kind::ALL.len(),
        started.elapsed().as_secs_f64(),
        length.warmup,
        length.frames,
        length.budget.map_or(String::new(), |b| format!(
            ", each cut at {:.1} s",
            b.as_secs_f64()
        )),
    ));
    if let Some(path) = markdown
        && let Err(e) = std::fs::write(&path, markdown_tables(&rows, &notes))
    {
        eprintln!("benchmark: {}: {e}", path.display());
        std::process::exit(1);
    }
}

/// What a scene-wide key change costs the frame it happens in: `objects`
/// triangles (at the spheres' places: one triangle each, so that the frame
/// is Bevy's and the crate's CPU work, not the GPU's) at 320×180 with 8
/// lights, the shading override
/// flipped between Phong and Gouraud (key `G`) 10 times, each followed by 3
/// steady frames (both
/// pipelines are compiled in the warm-up, so the press frame pays for
/// re-specializing and whatever else the change touches, not for a
/// compilation). Printed for one material shared by every sphere and for a
/// material per sphere, with a `StandardMaterial` key change (its `unlit`
/// flipped on every material) in the same run for scale.
fn key_change(objects: usize) {
    log_and_count_warnings();
    const PRESSES: usize = 10;
    const STEADY: usize = 3;
    let mut r = bench_renderer(320, 180, PhongPlugin::default());
    let eye = Transform::from_xyz(0.0, 14.0, 16.0).looking_at(Vec3::ZERO, Vec3::Y);
    let config = Config {
        lights: 8,
        objects,
        width: 320,
        height: 180,
        ranged: true,
        moving: false,
        bevy_defaults: false,
        shadows: false,
        hardware_filter: false,
        two_sided: false,
        materials: Materials::Shared,
        scene: Scene::Spheres,
    };
    for kind in [Kind::Phong, Kind::Standard] {
        for own_materials in [false, true] {
            spawn(r.world_mut(), config, kind);
            let cube = r
                .world_mut()
                .query::<&Mesh3d>()
                .iter(r.world())
                .next()
                .map(|m| m.id());
            if let Some(id) = cube {
                r.world_mut()
                    .resource_mut::<Assets<Mesh>>()
                    .insert(
                        id,
                        Triangle3d::new(
                            Vec3::new(-0.2, 0.0, 0.0),
                            Vec3::new(0.2, 0.0, 0.0),
                            Vec3::new(0.0, 0.3, 0.0),
                        )
                        .into(),
                    )
                    .expect("the spheres' mesh id is valid");
            }
            if own_materials {
                give_each_object_its_material(r.world_mut());
            }
            let camera = r.camera_bundle(eye);
            r.world_mut().spawn((BenchEntity, camera));
            let flip = |world: &mut World, on: bool| match kind {
                Kind::Standard => {
                    let mut materials = world.resource_mut::<Assets<StandardMaterial>>();
                    for (_, material) in materials.iter_mut() {
                        material.unlit = on;
                    }
                }
                _ => {
                    world.resource_mut::<PhongShading>().override_mode = Some(if on {
                        ShadingMode::Gouraud
                    } else {
                        ShadingMode::Phong
                    });
                }
            };
            // Both variants compiled and in use before anything is timed.
            let warm = Instant::now();
            for on in [true, false, true, false] {
                flip(r.world_mut(), on);
                for _ in 0..5 {
                    r.app_mut().update();
                }
            }
            eprintln!("key change: warm-up {:.1} s", warm.elapsed().as_secs_f64());
            let (mut press, mut steady) = (Vec::new(), Vec::new());
            for i in 0..PRESSES {
                flip(r.world_mut(), i % 2 == 0);
                let start = Instant::now();
                r.app_mut().update();
                press.push(start.elapsed().as_secs_f64() * 1000.0);
                for _ in 0..STEADY {
                    let start = Instant::now();
                    r.app_mut().update();
                    steady.push(start.elapsed().as_secs_f64() * 1000.0);
                }
            }
            let (press, steady) = (median(&sorted(press)), median(&sorted(steady)));
            println!(
                "# key change, {} with {objects} objects and {}: {press:.2} ms the frame \
                 of the change, {steady:.2} ms the frames after ({:.2}x; medians of \
                 {PRESSES} and {})",
                if kind == Kind::Standard {
                    "StandardMaterial (unlit flipped)"
                } else {
                    "PhongMaterial (G: Phong | Gouraud)"
                },
                if own_materials {
                    "a material each"
                } else {
                    "one material"
                },
                press / steady,
                PRESSES * STEADY,
            );
        }
    }
}

/// The renderer every run uses: the floor material, the GPU time per
/// render pass (where the device has timestamp queries), the moving lights
/// and the batch counts.
fn bench_renderer(width: u32, height: u32, plugin: PhongPlugin) -> HeadlessRenderer {
    HeadlessRenderer::with_setup(width, height, plugin, |app| {
        app.add_plugins((
            RenderDiagnosticsPlugin,
            MaterialPlugin::<FloorMaterial>::default(),
        ))
        .init_resource::<ChangingMaterials>()
        .init_resource::<MorphingWeights>()
        .add_systems(
            Update,
            (move_lights, change_materials, change_morph_weights),
        );
        app.world_mut()
            .resource_mut::<Assets<Shader>>()
            .insert(&FLOOR_SHADER, Shader::from_wgsl(FLOOR_WGSL, "floor.wgsl"))
            .expect("a UUID asset id is always valid");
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
    })
}

/// Gives every benchmark object a copy of its material of its own.
fn give_each_object_its_material(world: &mut World) {
    let phong: Vec<(Entity, Handle<PhongMaterial>)> = world
        .query::<(Entity, &MeshMaterial3d<PhongMaterial>)>()
        .iter(world)
        .map(|(e, m)| (e, m.0.clone()))
        .collect();
    for (entity, handle) in phong {
        let mut materials = world.resource_mut::<Assets<PhongMaterial>>();
        let copy = materials.get(&handle).cloned().unwrap_or_default();
        let own = materials.add(copy);
        world.entity_mut(entity).insert(MeshMaterial3d(own));
    }
    let standard: Vec<(Entity, Handle<StandardMaterial>)> = world
        .query::<(Entity, &MeshMaterial3d<StandardMaterial>)>()
        .iter(world)
        .map(|(e, m)| (e, m.0.clone()))
        .collect();
    for (entity, handle) in standard {
        let mut materials = world.resource_mut::<Assets<StandardMaterial>>();
        let copy = materials.get(&handle).cloned().unwrap_or_default();
        let own = materials.add(copy);
        world.entity_mut(entity).insert(MeshMaterial3d(own));
    }
}

/// The CPU's model name (Linux), or "unknown".
fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|text| {
            text.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, name)| name.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into())
}

/// The run as Markdown tables for `docs/PERFORMANCE.md`: the notes, then one
/// line per configuration.
fn markdown_tables(rows: &[Row], notes: &[String]) -> String {
    let mut out = String::new();
    for line in notes {
        out.push_str(&format!("    {line}\n"));
    }
    out.push_str(
        "\n| lights | range | moving | camera | shadows | materials | objects | size | clear | floor | standard | \
         phong (ratio) | gouraud (ratio) | flat (ratio) | flat per pixel (ratio) | \
         lighting: phong / gouraud / flat | \
         spread % (standard / phong) | first frame: standard / phong | frames | lights walked / reaching |\n",
    );
    out.push_str(
        "|---:|---|---|---|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---|---|---|---:|---|\n",
    );
    for chunk in rows.chunks(Kind::ALL.len()) {
        let of = |kind: Kind| chunk.iter().find(|r| r.kind == kind);
        let stats = |kind: Kind| of(kind).and_then(|r| r.median_and_spread(false));
        let ms = |kind: Kind| stats(kind).map_or("-".to_string(), |(m, _)| format!("{m:.1}"));
        let (Some(c), Some((standard, standard_spread))) =
            (of(Kind::Standard).map(|r| r.config), stats(Kind::Standard))
        else {
            continue;
        };
        let floor = stats(Kind::Floor).map(|s| s.0);
        let with_ratio = |kind: Kind| {
            stats(kind).map_or("-".to_string(), |(m, _)| {
                format!("{m:.1} ({:.2})", m / standard)
            })
        };
        let lighting = [Kind::Phong, Kind::Gouraud, Kind::Flat]
            .map(|k| match (stats(k), floor) {
                (Some((m, _)), Some(f)) => format!("{:.2}", (m - f) / (standard - f)),
                _ => "-".into(),
            })
            .join(" / ");
        let phong_spread = stats(Kind::Phong).map_or(f64::NAN, |s| s.1);
        let frames = of(Kind::Phong).map_or(0, |r| r.p95(false).1);
        let first = |kind: Kind| {
            of(kind)
                .and_then(Row::first_frame)
                .map_or("-".to_string(), |m| format!("{m:.0}"))
        };
        let walk = of(Kind::Phong)
            .and_then(|r| r.walk)
            .map_or("-".to_string(), |(w, r)| format!("{w:.1} / {r:.1}"));
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {}×{} | {} | {} | {standard:.1} | {} | {} | {} | {} | {lighting} | \
             {standard_spread:.0} / {phong_spread:.0} | {} / {} | {frames} | {walk} |\n",
            c.lights,
            match (c.scene, c.ranged) {
                (Scene::ManyLights, _) => "0.3",
                (Scene::ManyCubes, _) => "directional",
                (_, true) => "3 spacings",
                (_, false) => "none",
            },
            if c.moving { "yes" } else { "no" },
            match (c.bevy_defaults, c.two_sided) {
                (false, false) => "bare",
                (false, true) => "bare, two-sided",
                (true, false) => "Bevy's defaults",
                (true, true) => "Bevy's defaults, two-sided",
            },
            match (c.shadows, c.hardware_filter) {
                (false, _) => "no",
                (true, false) => "every light (Gaussian)",
                (true, true) => "every light (Hardware2x2)",
            },
            match c.materials {
                Materials::Shared => "one",
                Materials::PerObject => "one each",
                Materials::Changing => "one each, changed every frame",
            },
            match c.scene {
                Scene::Spheres => c.objects.to_string(),
                scene => format!("{} ({})", c.objects, scene.label()),
            },
            c.width,
            c.height,
            ms(Kind::Clear),
            ms(Kind::Floor),
            with_ratio(Kind::Phong),
            with_ratio(Kind::Gouraud),
            with_ratio(Kind::Flat),
            with_ratio(Kind::FlatPerPixel),
            first(Kind::Standard),
            first(Kind::Phong),
        ));
    }
    out
}

/// The CSV: one line per configuration and kind.
fn print_rows(rows: &[Row]) {
    println!("{HEADER}");
    for chunk in rows.chunks(Kind::ALL.len()) {
        let of = |kind: Kind| chunk.iter().find(|r| r.kind == kind);
        let wall = |kind: Kind| {
            of(kind)
                .and_then(|r| r.median_and_spread(false))
                .map(|m| m.0)
        };
        let gpu = |kind: Kind| {
            of(kind)
                .and_then(|r| r.median_and_spread(true))
                .map(|m| m.0)
        };
        let (standard, floor) = (wall(Kind::Standard), wall(Kind::Floor));
        let standard_gpu = gpu(Kind::Standard);
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.3}"));
        for row in chunk {
            let c = row.config;
            let Some((median, spread)) = row.median_and_spread(false) else {
                continue;
            };
            let (p95, samples) = row.p95(false);
            let above = floor.filter(|_| row.kind.lit()).map(|f| median - f);
            let lighting = match (row.kind.lit(), standard, floor) {
                (true, Some(s), Some(f)) => Some((median - f) / (s - f)),
                _ => None,
            };
            let (gpu_p95, gpu_samples) = row.p95(true);
            let gpu_columns = match row.median_and_spread(true) {
                Some((m, sp)) => format!(
                    "{gpu_samples},{m:.3},{gpu_p95:.3},{sp:.1},{}",
                    opt(standard_gpu.map(|s| m / s))
                ),
                None => "0,,,,".to_string(),
            };
            let (walked, reaching) = row.walk.map_or((String::new(), String::new()), |(w, r)| {
                (format!("{w:.1}"), format!("{r:.1}"))
            });
            let clusters = row
                .clusters
                .map_or(String::new(), |d| format!("{}x{}x{}", d.x, d.y, d.z));
            println!(
                "{},{},{},{},{},{},{},{},{},{},{},{},{samples},{median:.3},{p95:.3},{spread:.1},{},{},{},{},{gpu_columns},{},{},{walked},{reaching},{clusters},{},{}",
                row.kind.label(),
                c.lights,
                c.ranged,
                c.moving,
                c.bevy_defaults,
                c.shadows,
                if c.hardware_filter {
                    "hardware2x2"
                } else {
                    "gaussian"
                },
                c.two_sided,
                c.materials.label(),
                c.objects,
                c.width,
                c.height,
                opt(standard.map(|s| median / s)),
                opt(above),
                opt(lighting),
                opt(row.first_frame()),
                row.batch_sets,
                row.unbatched,
                row.runs.iter().map(|t| t.warnings).sum::<usize>(),
                c.scene.label(),
            );
        }
    }
}
