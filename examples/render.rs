//! Renders one frame of a scene file to a PNG, headless, on the GPU or on
//! the CPU with the lecture's scan-line algorithm; compares the two; traces
//! one pixel through the algorithm.
//!
//! ```text
//! cargo run --release --example render -- assets/scenes/room.phong.ron --out room.png [--size 640x360]
//! cargo run --release --example render -- assets/scenes/room.phong.ron --renderer cpu --out cpu.png
//! cargo run --release --example render -- assets/scenes/room.phong.ron --compare out/ [--max-error 1]
//! cargo run --release --example render -- assets/scenes/room.phong.ron --renderer cpu --trace 640,500
//! cargo run --release --example render -- path/to/model.glb --out model.png [--camera 0]
//! cargo run --release --example render -- path/to/model.glb --compare-standard out/
//! ```
//!
//! A glTF model (`.gltf`, `.glb`, from any path; its folder is the asset
//! folder unless `--assets` says otherwise) is drawn with its materials and
//! lights converted (`bevy_phong::interop::gltf`), from a camera that frames
//! its bounds (or the file's camera number `--camera N`), under a
//! three-light rig (key, fill and rim) where the file has no lights.
//!
//! - `--renderer gpu` (default) draws with the GPU (a Vulkan adapter: Mesa's
//!   `mesa-vulkan-drivers` will do); `--renderer cpu` with
//!   `bevy_phong_scanline::scanline`, which needs no GPU at all;
//!   `--renderer standard` the same scene or model with Bevy's
//!   `StandardMaterial` and Bevy's lights (`bevy_phong::interop::to_bevy`),
//!   to see beside the Phong picture what Bevy's PBR makes of it; by design
//!   they differ in the specular lobe (Bevy's GGX with Fresnel), the
//!   falloff (Bevy's inverse square) and the ambient (Bevy's reflects off
//!   the base colour); tonemapping is off in both.
//! - `--compare-standard DIR` draws the Phong and the `StandardMaterial`
//!   pictures and writes `phong.png`, `standard.png` and `side_by_side.png`.
//! - `--compare DIR` draws both and writes `gpu.png`, `cpu.png` and a heat
//!   map of their difference, `diff.png` (black equal, blue 1/255, yellow 2
//!   or 3, red more), and prints `max N/255, P % of pixels within 1/255, K
//!   pixels differ`; with `--max-error N` it exits 1 when the largest
//!   difference is above `N`.
//! - `--trace X,Y` prints, for that pixel, the triangle the CPU renderer
//!   finds there, the scan line's edge intersections and values
//!   (`x4`, `x5`, `I4`, `I5` or `N4`, `N5`), the interpolation along it and
//!   the equation's terms: the lecture's worked example with the scene's
//!   numbers (and, with the GPU, the bytes it wrote there).
//!
//! Asset paths in the scene (glTF meshes, textures) are relative to the
//! asset folder: `--assets DIR` if given, else the nearest folder named
//! `assets` above the scene file (so `assets/scenes/room.phong.ron` finds
//! `assets/`), else the scene file's own folder. The same folder is checked
//! and loaded from, whether the example runs through `cargo run`, as its
//! built binary, or on a scene kept anywhere else. `--terms` and `--lights`
//! switch on only the terms and light types listed (the scene's other
//! toggles go off), `--shading` overrides the scene-wide shading mode,
//! `--viewer` the viewer model (OpenGL's infinite viewer or the local one),
//! `--color-mode` RGBA or colour-index lighting, `--shadows off` draws no
//! shadow (key `H`), `--debug-view` a debug view
//! instead of the picture: `docs/pictures.sh` makes the README's pictures
//! this way.
//!
//! A bad file (a syntax error, with its line and column; an unknown field; a
//! missing, refused or broken mesh or texture file; a texture or an image
//! larger than the adapter takes; an invalid value or one past the scene
//! limits) is reported and the exit status is 1; bad arguments exit with 2.

use std::{
    path::{Path, PathBuf},
    process::ExitCode,
    time::Instant,
};

use bevy::{
    core_pipeline::tonemapping::Tonemapping,
    gltf::GltfAssetLabel,
    image::{CompressedImageFormatSupport, CompressedImageFormats},
    prelude::*,
    world_serialization::WorldAsset,
};
use bevy_phong::{
    interop::PhongGltfPlugin,
    prelude::*,
    scene::{PhongScene, SceneError},
};
use bevy_phong_scanline::{
    headless::{self, Frame, HeadlessRenderer},
    scanline as raster,
    world_raster::scene_from_world,
};

const USAGE: &str =
    "usage: render SCENE.phong.ron|MODEL.gltf|MODEL.glb [--out OUT.png] [--size WxH]
              [--assets DIR] [--camera N]
              [--renderer gpu|cpu|standard] [--compare DIR [--max-error N]]
              [--compare-standard DIR] [--trace X,Y] [--threads N]
              [--terms ambient,diffuse,specular,emissive] [--lights point,directional,spot]
              [--shading flat|gouraud|phong] [--viewer local|infinite]
              [--color-mode rgba|index] [--shadows on|off]
              [--debug-view off|normals|ndotl|attenuation|specular|lights|visibility]";

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Renderer {
    Gpu,
    Cpu,
    /// The same scene with Bevy's `StandardMaterial` and Bevy's lights.
    Standard,
}

struct Args {
    scene: PathBuf,
    out: Option<PathBuf>,
    assets: Option<PathBuf>,
    size: Option<(u32, u32)>,
    renderer: Renderer,
    compare: Option<PathBuf>,
    /// `--compare-standard DIR`: the Phong and the `StandardMaterial`
    /// pictures and the two side by side.
    compare_standard: Option<PathBuf>,
    max_error: Option<u8>,
    trace: Option<(u32, u32)>,
    camera: Option<usize>,
    threads: usize,
    terms: Option<Vec<String>>,
    lights: Option<Vec<String>>,
    shadows: Option<bool>,
    shading: Option<ShadingMode>,
    /// `--viewer`: the viewer model over the scene's.
    viewer: Option<ViewerModel>,
    /// `--color-mode`: RGBA or colour-index lighting over the scene's.
    color_mode: Option<ColorMode>,
    /// `--debug-view`: a debug view over the scene's.
    debug_view: Option<DebugView>,
}

impl Args {
    /// Whether the GPU draws (alone or to compare).
    fn needs_gpu(&self) -> bool {
        self.renderer != Renderer::Cpu || self.compare.is_some() || self.compare_standard.is_some()
    }

    /// Whether the `StandardMaterial` picture is drawn.
    fn needs_standard(&self) -> bool {
        self.renderer == Renderer::Standard || self.compare_standard.is_some()
    }
}

fn list(text: String, allowed: &[&str], option: &str) -> Result<Vec<String>, String> {
    let items: Vec<String> = text.split(',').map(str::to_string).collect();
    match items.iter().find(|i| !allowed.contains(&i.as_str())) {
        Some(bad) => Err(format!(
            "{option}: `{bad}` is not one of {}",
            allowed.join(", ")
        )),
        None => Ok(items),
    }
}

/// `A<sep>B` as two numbers.
fn pair(text: &str, sep: char, option: &str) -> Result<(u32, u32), String> {
    let (a, b) = text
        .split_once(sep)
        .ok_or(format!("{option}: `{text}` is not A{sep}B"))?;
    let parse = |v: &str| v.trim().parse::<u32>().ok();
    parse(a)
        .zip(parse(b))
        .ok_or(format!("{option}: `{text}` is not two numbers"))
}

fn parse_args() -> Result<Args, String> {
    let mut args = std::env::args().skip(1);
    let mut parsed = Args {
        scene: PathBuf::new(),
        out: None,
        assets: None,
        size: None,
        renderer: Renderer::Gpu,
        compare: None,
        compare_standard: None,
        max_error: None,
        trace: None,
        camera: None,
        threads: std::thread::available_parallelism().map_or(2, |n| n.get()),
        terms: None,
        lights: None,
        shadows: None,
        shading: None,
        viewer: None,
        color_mode: None,
        debug_view: None,
    };
    let mut scene = None;
    while let Some(arg) = args.next() {
        let mut value = |what: &str| args.next().ok_or(format!("{arg} needs {what}"));
        match arg.as_str() {
            "--out" => parsed.out = Some(PathBuf::from(value("a path")?)),
            "--assets" => parsed.assets = Some(PathBuf::from(value("a folder")?)),
            "--compare" => parsed.compare = Some(PathBuf::from(value("a folder")?)),
            "--compare-standard" => {
                parsed.compare_standard = Some(PathBuf::from(value("a folder")?))
            }
            "--size" => {
                let size = pair(&value("WxH")?, 'x', "--size")?;
                if size.0 == 0 || size.1 == 0 {
                    return Err("--size: each side at least 1".into());
                }
                parsed.size = Some(size);
            }
            "--trace" => parsed.trace = Some(pair(&value("X,Y")?, ',', "--trace")?),
            "--camera" => {
                parsed.camera = Some(
                    value("a number")?
                        .parse()
                        .map_err(|_| "--camera: the number of a camera of the glTF file")?,
                )
            }
            "--max-error" => {
                parsed.max_error = Some(
                    value("a number")?
                        .parse()
                        .map_err(|_| "--max-error: a number from 0 to 255")?,
                )
            }
            "--threads" => {
                parsed.threads = value("a number")?
                    .parse::<usize>()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or("--threads: a number from 1")?
            }
            "--renderer" => {
                parsed.renderer = match value("gpu, cpu or standard")?.as_str() {
                    "gpu" => Renderer::Gpu,
                    "cpu" => Renderer::Cpu,
                    "standard" => Renderer::Standard,
                    other => {
                        return Err(format!("--renderer: `{other}` is not gpu, cpu or standard"));
                    }
                }
            }
            "--terms" => {
                let allowed = ["ambient", "diffuse", "specular", "emissive"];
                parsed.terms = Some(list(value("a list")?, &allowed, "--terms")?);
            }
            "--lights" => {
                let allowed = ["point", "directional", "spot"];
                parsed.lights = Some(list(value("a list")?, &allowed, "--lights")?);
            }
            "--shadows" => {
                parsed.shadows = Some(match value("on or off")?.as_str() {
                    "on" => true,
                    "off" => false,
                    other => return Err(format!("--shadows: `{other}`, not on or off")),
                })
            }
            "--shading" => {
                parsed.shading = Some(match value("a mode")?.as_str() {
                    "flat" => ShadingMode::Flat,
                    "gouraud" => ShadingMode::Gouraud,
                    "phong" => ShadingMode::Phong,
                    other => return Err(format!("--shading: unknown mode `{other}`")),
                })
            }
            "--debug-view" => {
                let name = value("a debug view")?;
                parsed.debug_view = Some(
                    debug_view_named(&name)
                        .ok_or(format!("--debug-view: unknown view `{name}`"))?,
                );
            }
            "--color-mode" => {
                parsed.color_mode = Some(match value("a colour mode")?.as_str() {
                    "rgba" => ColorMode::Rgba,
                    "index" => ColorMode::Index,
                    other => return Err(format!("--color-mode: unknown mode `{other}`")),
                });
            }
            "--viewer" => {
                parsed.viewer = Some(match value("a viewer")?.as_str() {
                    "local" => ViewerModel::Local,
                    "infinite" => ViewerModel::Infinite,
                    other => return Err(format!("--viewer: unknown viewer `{other}`")),
                })
            }
            other if other.starts_with("--") => return Err(format!("unknown option `{other}`")),
            path if scene.is_none() => scene = Some(PathBuf::from(path)),
            extra => return Err(format!("unexpected argument `{extra}`")),
        }
    }
    parsed.scene = scene.ok_or("no scene file given")?;
    if parsed.out.is_none()
        && parsed.compare.is_none()
        && parsed.compare_standard.is_none()
        && parsed.trace.is_none()
    {
        return Err("nothing to do: give --out, --compare, --compare-standard or --trace".into());
    }
    if parsed.max_error.is_some() && parsed.compare.is_none() {
        return Err("--max-error goes with --compare".into());
    }
    Ok(parsed)
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(args) => args,
        Err(message) => {
            eprintln!("render: {message}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("render: {message}");
            ExitCode::from(1)
        }
    }
}

/// The folder the scene's asset paths are relative to: `explicit`, else the
/// nearest folder named `assets` above the scene file, else its folder.
fn asset_root(scene: &Path, explicit: Option<&Path>) -> Result<PathBuf, String> {
    let root = match explicit {
        Some(dir) => dir.to_path_buf(),
        None => {
            let folder = scene.parent().unwrap_or(Path::new("."));
            let folder = if folder.as_os_str().is_empty() {
                Path::new(".")
            } else {
                folder
            };
            folder
                .ancestors()
                .find(|a| a.file_name().is_some_and(|n| n == "assets"))
                .unwrap_or(folder)
                .to_path_buf()
        }
    };
    root.canonicalize()
        .map_err(|e| format!("the asset folder {}: {e}", root.display()))
}

/// The app the scene is loaded into: a headless GPU renderer, or (for the
/// CPU renderer alone) an app with no GPU backend at all.
enum Loaded {
    Gpu(HeadlessRenderer),
    Cpu(App),
}

impl Loaded {
    fn world_mut(&mut self) -> &mut World {
        match self {
            Self::Gpu(r) => r.world_mut(),
            Self::Cpu(app) => app.world_mut(),
        }
    }

    fn app_mut(&mut self) -> &mut App {
        match self {
            Self::Gpu(r) => r.app_mut(),
            Self::Cpu(app) => app,
        }
    }
}

/// What is rendered: a scene file, or a glTF model.
enum Source {
    Scene(Box<PhongScene>),
    /// The model's asset path, inside the asset folder.
    Model(String),
}

/// Whether `path` names a glTF model (`.gltf`, `.glb`).
fn is_model(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// The scene file, parsed and checked, or the model's path in the asset folder.
fn read_source(args: &Args, assets: &Path) -> Result<Source, String> {
    let shown = args.scene.display();
    if is_model(&args.scene) {
        let file = args
            .scene
            .canonicalize()
            .map_err(|e| format!("{shown}: {e}"))?;
        let inside = file.strip_prefix(assets).map_err(|_| {
            format!(
                "{shown}: outside the asset folder {} (give --assets)",
                assets.display()
            )
        })?;
        let inside = inside.to_string_lossy().replace('\\', "/");
        bevy_phong::scene::gltf_check::check_gltf_on_disk(assets, &inside)?;
        return Ok(Source::Model(inside));
    }
    let text = std::fs::read_to_string(&args.scene).map_err(|e| format!("{shown}: {e}"))?;
    let scene = PhongScene::from_ron(&text).map_err(|e| match e {
        // file:line:column: message
        SceneError::Syntax { .. } => format!("{shown}:{e}"),
        SceneError::Invalid(_) => format!("{shown}: {e}"),
    })?;
    for path in scene.asset_paths() {
        let file = assets.join(path.split('#').next().unwrap_or(path));
        if file.is_dir() {
            return Err(format!(
                "{shown}: `{path}` is a folder, not a file ({})",
                file.display()
            ));
        }
        if !file.is_file() {
            return Err(format!(
                "{shown}: the file `{path}` does not exist (looked for {})",
                file.display()
            ));
        }
    }
    for object in &scene.objects {
        if let bevy_phong::scene::SceneMesh::Gltf { path } = &object.mesh {
            let file = path.split('#').next().unwrap_or(path);
            bevy_phong::scene::gltf_check::check_gltf_on_disk(assets, file)
                .map_err(|e| format!("{shown}: {e}"))?;
        }
    }
    Ok(Source::Scene(Box::new(scene)))
}

fn run(args: &Args) -> Result<(), String> {
    let shown = args.scene.display();
    // A model's asset folder is its own folder, unless given.
    let assets = if is_model(&args.scene) && args.assets.is_none() {
        let folder = args.scene.parent().filter(|p| !p.as_os_str().is_empty());
        asset_root(&args.scene, Some(folder.unwrap_or(Path::new("."))))?
    } else {
        asset_root(&args.scene, args.assets.as_deref())?
    };
    let source = read_source(args, &assets)?;
    let (width, height) = args.size.unwrap_or(match &source {
        Source::Scene(scene) => (scene.camera.size[0], scene.camera.size[1]),
        Source::Model(_) => (1280, 720),
    });
    let asset_plugin = AssetPlugin {
        file_path: assets.to_string_lossy().into_owned(),
        ..default()
    };
    let mut app = App::new();
    let gltf = PhongGltfPlugin::default();
    let (mut loaded, limit) = if args.needs_gpu() {
        app.add_plugins((
            headless::default_plugins().set(asset_plugin),
            PhongPlugin::default(),
            gltf,
        ));
        let renderer = HeadlessRenderer::from_app(app, width, height).map_err(|e| e.to_string())?;
        let limit = renderer.max_texture_side();
        (Loaded::Gpu(renderer), limit)
    } else {
        // No GPU: no compressed texture formats to offer the image loaders.
        app.insert_resource(CompressedImageFormatSupport(CompressedImageFormats::NONE))
            .add_plugins((
                headless::cpu_only_plugins().set(asset_plugin),
                PhongPlugin::default(),
                gltf,
            ));
        app.finish();
        app.cleanup();
        (Loaded::Cpu(app), bevy_phong::scene::limits::MAX_IMAGE_SIDE)
    };
    let fog = match &source {
        Source::Scene(scene) => scene.fog.map(|f| f.to_component()),
        Source::Model(_) => None,
    };
    let (view, projection) = match &source {
        Source::Scene(scene) => {
            // Textures the GPU cannot hold, read from their headers before loading.
            for path in scene
                .materials
                .values()
                .filter_map(|m| m.texture.as_deref())
            {
                let (w, h) = image::image_dimensions(assets.join(path))
                    .map_err(|e| format!("{shown}: the texture `{path}`: {e}"))?;
                if w > limit || h > limit {
                    return Err(format!(
                        "{shown}: the texture `{path}` is {w} x {h} pixels, more than the \
                         adapter's limit of {limit} a side"
                    ));
                }
            }
            let world = loaded.world_mut();
            let root = world
                .spawn((Transform::default(), Visibility::default()))
                .id();
            let spawned = scene.spawn(world, root);
            scene.settings().insert_into(world);
            apply_overrides(world, args);
            // Every file the scene loads must load: a refused or broken one is an error.
            let handles = loaded_handles(loaded.world_mut(), &spawned);
            headless::wait_for_assets(loaded.app_mut(), &handles)
                .map_err(|e| format!("{shown}: {e}"))?;
            (scene.camera.transform(), scene.camera.projection())
        }
        Source::Model(path) => {
            let framing = load_model(&mut loaded, path, args.camera, width, height)
                .map_err(|e| format!("{shown}: {e}"))?;
            apply_overrides(loaded.world_mut(), args);
            framing
        }
    };

    let (camera, gpu) = match &mut loaded {
        Loaded::Gpu(renderer) => {
            let bundle = renderer.camera_bundle_with(view, projection);
            let camera = renderer.world_mut().spawn(bundle).id();
            if let Some(fog) = fog.clone() {
                renderer.world_mut().entity_mut(camera).insert(fog);
            }
            let frame = renderer.render().map_err(|e| e.to_string())?;
            (camera, Some(frame))
        }
        Loaded::Cpu(app) => {
            let projection = PerspectiveProjection {
                aspect_ratio: width as f32 / height as f32,
                ..projection
            };
            let camera = app
                .world_mut()
                .spawn((
                    Camera3d::default(),
                    Projection::Perspective(projection),
                    Tonemapping::None,
                    view,
                ))
                .id();
            if let Some(fog) = fog.clone() {
                app.world_mut().entity_mut(camera).insert(fog);
            }
            // Lights gathered, materials resolved, transforms propagated.
            app.update();
            app.update();
            (camera, None)
        }
    };
    let cpu_scene =
        (args.renderer == Renderer::Cpu || args.compare.is_some() || args.trace.is_some())
            .then(|| scene_from_world(loaded.world_mut(), camera, width, height))
            .transpose()
            .map_err(|e| format!("{shown}: {e}"))?;
    let cpu = cpu_scene.as_ref().map(|s| {
        let started = Instant::now();
        let image = Frame::from(raster::render(s, args.threads));
        let took = started.elapsed();
        println!(
            "render: the CPU renderer drew {width}x{height} in {:.1} ms ({} threads, {} objects)",
            took.as_secs_f64() * 1000.0,
            args.threads,
            s.objects.len()
        );
        image
    });

    // Last: it swaps the scene's materials and lights for Bevy's.
    let standard = match &mut loaded {
        Loaded::Gpu(renderer) if args.needs_standard() => {
            Some(draw_with_standard_material(renderer, camera)?)
        }
        _ => None,
    };

    if let Some(out) = &args.out {
        let frame = match args.renderer {
            Renderer::Gpu => gpu.as_ref(),
            Renderer::Cpu => cpu.as_ref(),
            Renderer::Standard => standard.as_ref(),
        }
        .expect("drawn above");
        frame
            .save_png(out)
            .map_err(|e| format!("{}: {e}", out.display()))?;
        println!("render: wrote {} ({width}x{height})", out.display());
    }
    if let (Some(scene), Some((x, y))) = (&cpu_scene, args.trace) {
        if x >= width || y >= height {
            return Err(format!(
                "--trace {x},{y}: outside the {width}x{height} image"
            ));
        }
        match raster::trace(scene, x, y) {
            Some(trace) => println!("{trace}"),
            None => println!("pixel ({x}, {y}): no triangle; the clear colour"),
        }
        if let Some(frame) = &gpu {
            let p = frame.pixel(x, y);
            println!("the GPU wrote ({}, {}, {}) there", p[0], p[1], p[2]);
        }
    }
    if let (Some(dir), Some(gpu), Some(cpu)) = (&args.compare, &gpu, &cpu) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let comparison = gpu.compare(cpu);
        for (name, frame) in [("gpu", gpu), ("cpu", cpu), ("diff", &comparison.heat_map)] {
            let path = dir.join(format!("{name}.png"));
            frame
                .save_png(&path)
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
        println!("{comparison}");
        if let Some(limit) = args.max_error
            && comparison.max > limit
        {
            return Err(format!(
                "the GPU and the CPU differ by up to {}/255, more than --max-error {limit}",
                comparison.max
            ));
        }
    }
    if let (Some(dir), Some(phong), Some(standard)) = (&args.compare_standard, &gpu, &standard) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        for (name, frame) in [
            ("phong", phong),
            ("standard", standard),
            ("side_by_side", &side_by_side(phong, standard)),
        ] {
            let path = dir.join(format!("{name}.png"));
            frame
                .save_png(&path)
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
        println!(
            "render: wrote phong.png, standard.png and side_by_side.png in {}",
            dir.display()
        );
    }
    Ok(())
}

/// `left` and `right` side by side, in one picture as wide as both.
fn side_by_side(left: &Frame, right: &Frame) -> Frame {
    let (width, height) = (left.width + right.width, left.height.max(right.height));
    let mut pixels = vec![[0, 0, 0, 255]; (width * height) as usize];
    for (frame, x0) in [(left, 0), (right, left.width)] {
        for y in 0..frame.height {
            for x in 0..frame.width {
                pixels[(y * width + x0 + x) as usize] = frame.pixel(x, y);
            }
        }
    }
    Frame {
        width,
        height,
        pixels,
    }
}

/// Draws the scene again with Bevy's physically based renderer
/// (`bevy_phong::interop::to_bevy::swap_to_standard`: the nearest
/// `StandardMaterial`s and Bevy's lights; tonemapping off, as for the Phong
/// picture).
fn draw_with_standard_material(
    renderer: &mut HeadlessRenderer,
    camera: Entity,
) -> Result<Frame, String> {
    bevy_phong::interop::to_bevy::swap_to_standard(renderer.world_mut(), camera);
    renderer.render().map_err(|e| e.to_string())
}

/// The debug view a `--debug-view` value names.
fn debug_view_named(name: &str) -> Option<DebugView> {
    Some(match name {
        "off" => DebugView::Off,
        "normals" => DebugView::Normals,
        "ndotl" => DebugView::NDotL,
        "attenuation" => DebugView::Attenuation,
        "specular" => DebugView::Specular,
        "lights" => DebugView::LightCount,
        "visibility" => DebugView::Visibility,
        _ => return None,
    })
}

/// `--terms`, `--lights`, `--shading`, `--viewer`, `--color-mode` and
/// `--debug-view` over the scene's own settings.
fn apply_overrides(world: &mut World, args: &Args) {
    let mut toggles = *world.resource::<LightingToggles>();
    if let Some(terms) = &args.terms {
        let on = |name: &str| terms.iter().any(|t| t == name);
        toggles.ambient = on("ambient");
        toggles.diffuse = on("diffuse");
        toggles.specular = on("specular");
        toggles.emissive = on("emissive");
    }
    if let Some(lights) = &args.lights {
        let on = |name: &str| lights.iter().any(|l| l == name);
        toggles.point = on("point");
        toggles.directional = on("directional");
        toggles.spot = on("spot");
    }
    if let Some(shadows) = args.shadows {
        toggles.shadows = shadows;
    }
    world.insert_resource(toggles);
    if let Some(mode) = args.shading {
        world.resource_mut::<PhongShading>().override_mode = Some(mode);
    }
    if let Some(viewer) = args.viewer {
        world.resource_mut::<PhongGlobalLighting>().viewer = viewer;
    }
    if let Some(color_mode) = args.color_mode {
        world.resource_mut::<PhongShading>().color_mode = color_mode;
    }
    if let Some(view) = args.debug_view {
        world.resource_mut::<PhongShading>().debug_view = view;
    }
}

/// The handles of what `entities` draw: their meshes and their materials'
/// textures (those loaded from files are checked by `wait_for_assets`).
fn loaded_handles(world: &World, entities: &[Entity]) -> Vec<UntypedHandle> {
    let materials = world.resource::<Assets<PhongMaterial>>();
    let mut handles = Vec::new();
    for &e in entities {
        if let Some(mesh) = world.get::<Mesh3d>(e) {
            handles.push(mesh.0.clone().untyped());
        }
        if let Some(material) = world
            .get::<MeshMaterial3d<PhongMaterial>>(e)
            .and_then(|m| materials.get(&m.0))
            && let Some(texture) = &material.diffuse_texture
        {
            handles.push(texture.clone().untyped());
        }
    }
    handles
}

/// Loads scene 0 of the glTF model at `path` (converted to `PhongMaterial`
/// and Phong lights as it loads), lights it with a three-light rig where the
/// file has no lights, switches the file's cameras off, and returns the view:
/// the file's camera number `camera`, or one framing the model's bounds.
fn load_model(
    loaded: &mut Loaded,
    path: &str,
    camera: Option<usize>,
    width: u32,
    height: u32,
) -> Result<(Transform, PerspectiveProjection), String> {
    let handle: Handle<WorldAsset> = loaded
        .app_mut()
        .world()
        .resource::<AssetServer>()
        .load(GltfAssetLabel::Scene(0).from_asset(path.to_string()));
    let root = loaded
        .world_mut()
        .spawn(WorldAssetRoot(handle.clone()))
        .id();
    headless::wait_for_assets(loaded.app_mut(), &[handle.untyped()]).map_err(|e| e.to_string())?;
    // The instance spawns on a following frame.
    for _ in 0..100 {
        if loaded.world_mut().get::<Children>(root).is_some() {
            break;
        }
        loaded.app_mut().update();
    }
    for _ in 0..3 {
        loaded.app_mut().update();
    }
    let world = loaded.world_mut();
    let mut cameras = world.query::<(Entity, &GlobalTransform, &Projection, &mut Camera)>();
    let mut file_cameras = Vec::new();
    for (entity, transform, projection, mut c) in cameras.iter_mut(world) {
        c.is_active = false;
        file_cameras.push((entity, transform.compute_transform(), projection.clone()));
    }
    // The node order of the file: entities spawn in it.
    file_cameras.sort_by_key(|(e, _, _)| *e);
    let lights = world.query::<&PhongPointLight>().iter(world).count()
        + world.query::<&PhongSpotLight>().iter(world).count()
        + world.query::<&PhongDirectionalLight>().iter(world).count();
    if lights == 0 {
        // Key, fill and rim, as a photographer lights a subject.
        for (intensity, towards) in [
            (0.8, Vec3::new(-0.6, -0.8, -0.9)),
            (0.3, Vec3::new(0.9, -0.3, -0.6)),
            (0.5, Vec3::new(0.2, -0.6, 1.0)),
        ] {
            world.spawn((
                PhongDirectionalLight {
                    intensity,
                    ..default()
                },
                Transform::default().looking_to(towards, Vec3::Y),
            ));
        }
    }
    if let Some(n) = camera {
        let Some((_, transform, projection)) = file_cameras.get(n) else {
            return Err(format!(
                "--camera {n}: the file has {} cameras",
                file_cameras.len()
            ));
        };
        let Projection::Perspective(p) = projection else {
            return Err(format!("--camera {n}: not a perspective camera"));
        };
        return Ok((*transform, p.clone()));
    }
    // Frame the bounds of every mesh: a view from the front, above and to
    // the right, far enough for the bounding sphere to fit the narrower field.
    let mut meshes = world.query::<(&GlobalTransform, &bevy::camera::primitives::Aabb)>();
    let (mut low, mut high) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
    for (transform, aabb) in meshes.iter(world) {
        let (c, h) = (Vec3::from(aabb.center), Vec3::from(aabb.half_extents));
        for corner in 0..8 {
            let sign = Vec3::new(
                if corner & 1 == 0 { -1.0 } else { 1.0 },
                if corner & 2 == 0 { -1.0 } else { 1.0 },
                if corner & 4 == 0 { -1.0 } else { 1.0 },
            );
            let p = transform.transform_point(c + sign * h);
            low = low.min(p);
            high = high.max(p);
        }
    }
    if !low.is_finite() || !high.is_finite() {
        return Err("the model has no mesh to frame".into());
    }
    let center = 0.5 * (low + high);
    let radius = (0.5 * (high - low).length()).max(1e-3);
    let projection = PerspectiveProjection::default();
    let aspect = width as f32 / height as f32;
    let half = (0.5 * projection.fov).min((aspect * (0.5 * projection.fov).tan()).atan());
    let distance = 1.1 * radius / half.sin();
    let eye = center + distance * Vec3::new(0.45, 0.35, 0.82).normalize();
    let near = (distance - radius)
        .max(distance * 1e-3)
        .min(projection.near);
    Ok((
        Transform::from_translation(eye).looking_at(center, Vec3::Y),
        PerspectiveProjection { near, ..projection },
    ))
}
