//! Renders one frame of a scene file to a PNG, headless, and exits.
//!
//! ```text
//! cargo run --release --example render -- assets/scenes/room.phong.ron --out room.png [--size 640x360]
//! ```
//!
//! Asset paths in the scene (glTF meshes, textures) are relative to `assets/`.
//! `--terms` and `--lights` switch on only the terms and light types listed
//! (the scene's other toggles go off), `--shading` overrides the scene-wide
//! shading mode: `docs/pictures.sh` makes the README's pictures this way.
//!
//! A bad file (a syntax error, with its line and column; an unknown field; a
//! missing mesh or texture file; an invalid value) is reported and the exit
//! status is 1; bad arguments exit with 2. It needs a GPU adapter (Mesa's
//! `mesa-vulkan-drivers` will do), not a display.

use std::{path::PathBuf, process::ExitCode};

use bevy::prelude::*;
use bevy_phong::{
    headless::HeadlessRenderer,
    prelude::*,
    scene::{PhongScene, SceneError},
};

const USAGE: &str = "usage: render SCENE.phong.ron --out OUT.png [--size WxH]
              [--terms ambient,diffuse,specular,emissive] [--lights point,directional,spot]
              [--shading flat|gouraud|phong]";

struct Args {
    scene: PathBuf,
    out: PathBuf,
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
    let (mut scene, mut out, mut size) = (None, None, None);
    let (mut terms, mut lights, mut shading) = (None, None, None);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => out = Some(PathBuf::from(args.next().ok_or("--out needs a path")?)),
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

fn run(args: &Args) -> Result<(), String> {
    let shown = args.scene.display();
    let text = std::fs::read_to_string(&args.scene).map_err(|e| format!("{shown}: {e}"))?;
    let scene = PhongScene::from_ron(&text).map_err(|e| match e {
        // file:line:column: message
        SceneError::Syntax { .. } => format!("{shown}:{e}"),
        SceneError::Invalid(_) => format!("{shown}: {e}"),
    })?;
    let assets = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/assets"));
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
    let mut renderer = HeadlessRenderer::new(width, height).map_err(|e| e.to_string())?;
    let root = renderer
        .world_mut()
        .spawn((Transform::default(), Visibility::default()))
        .id();
    scene.spawn(renderer.world_mut(), root);
    scene.settings().insert_into(renderer.world_mut());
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
