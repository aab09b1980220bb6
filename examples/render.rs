//! Renders one frame of a scene file to a PNG, headless, and exits.
//!
//! ```text
//! cargo run --release --example render -- assets/scenes/room.phong.ron --out room.png [--size 640x360]
//! ```
//!
//! Asset paths in the scene (glTF meshes, textures) are relative to the
//! asset folder: `--assets DIR` if given, else the nearest folder named
//! `assets` above the scene file (so `assets/scenes/room.phong.ron` finds
//! `assets/`), else the scene file's own folder. The same folder is checked
//! and loaded from, whether the example runs through `cargo run`, as its
//! built binary, or on a scene kept anywhere else.
//! `--terms` and `--lights` switch on only the terms and light types listed
//! (the scene's other toggles go off), `--shading` overrides the scene-wide
//! shading mode: `docs/pictures.sh` makes the README's pictures this way.
//!
//! A bad file (a syntax error, with its line and column; an unknown field; a
//! missing, refused or broken mesh or texture file; a texture or an image
//! larger than the adapter takes; an invalid value or one past the scene
//! limits) is reported and the exit status is 1; bad arguments exit with 2.
//! It needs a GPU adapter (Mesa's `mesa-vulkan-drivers` will do), not a
//! display.

use std::{
    path::{Path, PathBuf},
    process::ExitCode,
};

use bevy::prelude::*;
use bevy_phong::{
    headless::{self, HeadlessRenderer},
    prelude::*,
    scene::{PhongScene, SceneError},
};

const USAGE: &str = "usage: render SCENE.phong.ron --out OUT.png [--size WxH] [--assets DIR]
              [--terms ambient,diffuse,specular,emissive] [--lights point,directional,spot]
              [--shading flat|gouraud|phong]";

struct Args {
    scene: PathBuf,
    out: PathBuf,
    assets: Option<PathBuf>,
    size: Option<(u32, u32)>,
    terms: Option<Vec<String>>,
    lights: Option<Vec<String>>,
    shading: Option<ShadingMode>,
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

fn parse_args() -> Result<Args, String> {
    let mut args = std::env::args().skip(1);
    let (mut scene, mut out, mut size, mut assets) = (None, None, None, None);
    let (mut terms, mut lights, mut shading) = (None, None, None);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => out = Some(PathBuf::from(args.next().ok_or("--out needs a path")?)),
            "--assets" => {
                assets = Some(PathBuf::from(args.next().ok_or("--assets needs a folder")?))
            }
            "--size" => {
                let text = args.next().ok_or("--size needs WxH")?;
                let (w, h) = text
                    .split_once('x')
                    .ok_or(format!("--size: `{text}` is not WxH"))?;
                let parse = |v: &str| v.parse::<u32>().ok().filter(|&v| v > 0);
                size = Some(
                    parse(w)
                        .zip(parse(h))
                        .ok_or(format!("--size: `{text}` is not two positive numbers"))?,
                );
            }
            "--terms" => {
                let text = args.next().ok_or("--terms needs a list")?;
                terms = Some(list(
                    text,
                    &["ambient", "diffuse", "specular", "emissive"],
                    "--terms",
                )?);
            }
            "--lights" => {
                let text = args.next().ok_or("--lights needs a list")?;
                lights = Some(list(text, &["point", "directional", "spot"], "--lights")?);
            }
            "--shading" => {
                shading = Some(
                    match args.next().ok_or("--shading needs a mode")?.as_str() {
                        "flat" => ShadingMode::Flat,
                        "gouraud" => ShadingMode::Gouraud,
                        "phong" => ShadingMode::Phong,
                        other => return Err(format!("--shading: unknown mode `{other}`")),
                    },
                )
            }
            other if other.starts_with("--") => return Err(format!("unknown option `{other}`")),
            path if scene.is_none() => scene = Some(PathBuf::from(path)),
            extra => return Err(format!("unexpected argument `{extra}`")),
        }
    }
    Ok(Args {
        scene: scene.ok_or("no scene file given")?,
        out: out.ok_or("no --out given")?,
        assets,
        size,
        terms,
        lights,
        shading,
    })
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

fn run(args: &Args) -> Result<(), String> {
    let shown = args.scene.display();
    let text = std::fs::read_to_string(&args.scene).map_err(|e| format!("{shown}: {e}"))?;
    let scene = PhongScene::from_ron(&text).map_err(|e| match e {
        // file:line:column: message
        SceneError::Syntax { .. } => format!("{shown}:{e}"),
        SceneError::Invalid(_) => format!("{shown}: {e}"),
    })?;
    let assets = asset_root(&args.scene, args.assets.as_deref())?;
    for path in scene.asset_paths() {
        let file = assets.join(path.split('#').next().unwrap_or(path));
        if !file.is_file() {
            return Err(format!(
                "{shown}: the file `{path}` does not exist (looked for {})",
                file.display()
            ));
        }
    }
    let (width, height) = args
        .size
        .unwrap_or((scene.camera.size[0], scene.camera.size[1]));
    let mut app = App::new();
    app.add_plugins((
        headless::default_plugins().set(AssetPlugin {
            file_path: assets.to_string_lossy().into_owned(),
            ..default()
        }),
        PhongPlugin::default(),
    ));
    let mut renderer = HeadlessRenderer::from_app(app, width, height).map_err(|e| e.to_string())?;
    // Textures the GPU cannot hold, read from their headers before loading.
    let limit = renderer.max_texture_side();
    for path in scene
        .materials
        .values()
        .filter_map(|m| m.texture.as_deref())
    {
        let (w, h) = image::image_dimensions(assets.join(path))
            .map_err(|e| format!("{shown}: the texture `{path}`: {e}"))?;
        if w > limit || h > limit {
            return Err(format!(
                "{shown}: the texture `{path}` is {w} x {h} pixels, more than the adapter's \
                 limit of {limit} a side"
            ));
        }
    }
    let root = renderer
        .world_mut()
        .spawn((Transform::default(), Visibility::default()))
        .id();
    let spawned = scene.spawn(renderer.world_mut(), root);
    scene.settings().insert_into(renderer.world_mut());
    // Every file the scene loads must load: a refused or broken one is an error.
    let handles = loaded_handles(renderer.world(), &spawned);
    renderer
        .wait_for_assets(&handles)
        .map_err(|e| format!("{shown}: {e}"))?;
    let world = renderer.world_mut();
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
    world.insert_resource(toggles);
    if let Some(mode) = args.shading {
        world.resource_mut::<PhongShading>().override_mode = Some(mode);
    }
    let camera = renderer.camera_bundle_with(scene.camera.transform(), scene.camera.projection());
    renderer.world_mut().spawn(camera);
    let frame = renderer.render().map_err(|e| e.to_string())?;
    frame
        .save_png(&args.out)
        .map_err(|e| format!("{}: {e}", args.out.display()))?;
    println!("render: wrote {} ({width}x{height})", args.out.display());
    Ok(())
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
