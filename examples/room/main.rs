//! The course assignment: a room made of simple solids, lit by a point light
//! (a bulb), a directional light (sunlight through the window) and a spot
//! light (a desk lamp), with glowing objects and a camera you move.
//!
//! ```text
//! cargo run --release --example room
//! ```
//!
//! In a browser (WebGL2 or WebGPU): `bash web/build.sh` builds the page
//! (see the README's "In the browser").
//!
//! Keys: `1` directional, `2` point, `3` spot, `4` ambient, `5` diffuse,
//! `6` specular, `7` emissive, `G` shading mode, `I` colour-index lighting,
//! `V` debug views, `P` the equation under the cursor, `L` light gizmos;
//! `C` side by side; `Tab` (or a click) selects a light or an object, the
//! arrows change its parameters, `Ctrl+S` saves the room, `F12` saves a
//! screenshot (`room-N.png`), `Ctrl+Q` quits. Move with `W A S D`, `E`/`Space` up,
//! `Q`/`Shift` down; hold a mouse button and drag to look around.
//!
//! `G` cycles the shading of the whole scene: per material, flat, Gouraud,
//! Phong. The three spheres on pedestals are, left to right, flat, Gouraud and
//! Phong shaded. Two Khronos glTF sample models sit in the room, converted
//! to `PhongMaterial` as they load: the duck on the table (its texture) and
//! the clear-coat test panel on the back wall (its normal maps).
//!
//! `I` switches between RGBA and OpenGL's colour-index lighting: each
//! material of the scene file shades through a ramp of its own colours in the
//! palette; the glTF models' materials get one too when they load.
//!
//! `V` cycles the debug views: normals, `N·L`, attenuation × spot, the
//! specular factor, the lights walked per pixel (a heat map of the light
//! grid), and back to the picture.
//!
//! `P` shows, for the pixel under the cursor, what makes its colour: Bevy's
//! mesh ray cast names the object and the point; the CPU scan-line renderer
//! traces the pixel (the triangle, the interpolation of the shading mode,
//! `N`, `V`, each light's `L`, `d`, attenuation, spot factor, `N·L`, `R`,
//! `(V·R)^n` and its terms, the totals, the colour) and a screenshot reads
//! back the GPU's bytes there, with the difference.
//!
//! `C` splits the window: the same camera's view twice, Gouraud | Phong
//! shading, then Phong | Blinn specular, then back to one view.
//!
//! Live parameters: `Tab` selects the scene file's lights and objects in
//! turn (a click on an object selects it); the up and down arrows pick one
//! of its parameters (an object's material: `K_A`, `K_D`, `K_S` per channel,
//! `n`, `I_E`; a light: `I0`, `kc`, `kl`, `kq`, spot exponent and cut-off,
//! position), left and right change it (`Page Up`/`Page Down` ten steps),
//! and the bottom panel shows the values. `Ctrl+S` writes the room as it now
//! is to `assets/scenes/room.edited.phong.ron`.
//!
//! For CI, pictures and timing: `--frames N` exits after `N` frames,
//! `--seconds S` after `S` seconds,
//! `--screenshot FILE.png` saves a screenshot at that frame,
//! `--screenshot-dir DIR` is where `F12` saves its screenshots, `--window
//! WxH` sizes the window, `--view
//! room|spheres|floor` picks the camera, `--shading flat|gouraud|phong` and
//! `--interpolation linear|perspective` and `--color-mode rgba|index` set the
//! scene-wide shading, `--probe X,Y` starts with the probe on that pixel,
//! `--side-by-side gouraud-phong|phong-blinn` with the window split, and
//! `--benchmark N` prints each mode's median frame time over `N` frames,
//! with the scene's shadows and without them.

mod camera;
mod cli;
mod compare;
mod edit;
mod models;
mod overlay;
mod probe;

use bevy::{asset::AssetMetaCheck, prelude::*, render::RenderPlugin, window::WindowResolution};
use bevy_phong::{gizmos::PhongLightGizmoPlugin, interop::PhongGltfPlugin, prelude::*};

/// Exits with the app's status: an error exit when an automated run failed.
fn main() -> AppExit {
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
                        resolution: options
                            .window
                            .map_or(WindowResolution::new(1280, 720), |size| {
                                WindowResolution::new(size.x, size.y)
                            }),
                        // In a browser: the page's canvas, filling its box.
                        #[cfg(target_arch = "wasm32")]
                        canvas: Some("#room".into()),
                        #[cfg(target_arch = "wasm32")]
                        fit_canvas_to_parent: true,
                        ..default()
                    }),
                    ..default()
                })
                .set(AssetPlugin {
                    // The scene file, wherever the binary is started from;
                    // in a browser, the page's `assets/` folder.
                    file_path: if cfg!(target_arch = "wasm32") {
                        "assets".into()
                    } else {
                        concat!(env!("CARGO_MANIFEST_DIR"), "/assets").into()
                    },
                    // No `.meta` files: a server would answer 404 for each
                    // asset (logged as errors by the browser).
                    meta_check: AssetMetaCheck::Never,
                    ..default()
                })
                .set(RenderPlugin {
                    // Automated runs (CI, pictures, timing) show every mesh
                    // from the first frame on.
                    synchronous_pipeline_compilation: options.automated(),
                    ..default()
                }),
            PhongPlugin::default(),
            PhongGltfPlugin::default(),
            PhongLightGizmoPlugin,
        ))
        .insert_resource(options)
        .init_resource::<models::Models>()
        .init_resource::<probe::Probe>()
        .init_resource::<edit::Editing>()
        .init_resource::<compare::SideBySide>()
        .add_systems(
            Startup,
            (
                spawn_scene,
                models::spawn_models,
                models::configure_gizmos,
                camera::spawn_camera,
                overlay::spawn_overlay,
                probe::spawn_probe_panel,
                probe::start_probe,
                edit::spawn_edit_panel,
            ),
        )
        .add_systems(
            Update,
            (
                camera::fly_camera,
                overlay::update_overlay.after(PhongSystems::Input),
                cli::run_for_frames.run_if(models::models_loaded),
                models::toggle_gizmos,
                models::give_ramps_to_model_materials,
                (
                    probe::toggle_probe,
                    probe::ray_cast_cursor,
                    probe::trace_cursor,
                    probe::update_probe_panel,
                )
                    .chain()
                    .after(camera::fly_camera)
                    .after(PhongSystems::Input)
                    // After `--screenshot` asks for its picture, so that the
                    // probe sees it pending and does not ask in the same
                    // frame (Bevy drops a second screenshot of a window).
                    .after(cli::run_for_frames),
                (
                    compare::start,
                    compare::cycle,
                    compare::apply,
                    compare::copy_new_meshes,
                    compare::follow,
                    compare::follow_lights,
                )
                    .chain()
                    .after(camera::fly_camera)
                    .after(PhongSystems::Scenes),
                (
                    edit::select,
                    edit::edit,
                    edit::save,
                    edit::update_edit_panel,
                )
                    .chain(),
                // After the scene file (which sets the scene-wide shading) is spawned.
                cli::apply_start_options.after(PhongSystems::Scenes),
                cli::benchmark_modes.before(PhongSystems::Input),
                // One screenshot of the window at a time: after
                // `--screenshot`'s request, before the probe's (the frame it
                // captures shows what every system of the frame changed).
                cli::screenshot_on_key
                    .after(cli::run_for_frames)
                    .before(probe::toggle_probe),
                cli::quit_on_key,
            ),
        )
        .run()
}

/// The room, its lights and its settings, from a scene file.
fn spawn_scene(mut commands: Commands, assets: Res<AssetServer>) {
    commands.spawn(PhongSceneRoot::new(assets.load(ROOM_SCENE)));
}

/// The scene file (under `assets/`): edit its lights without recompiling.
const ROOM_SCENE: &str = "scenes/room.phong.ron";
