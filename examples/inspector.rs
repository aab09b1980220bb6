//! The room with bevy-inspector-egui: edit its lights, materials and the
//! global settings while it runs.
//!
//! ```text
//! cargo run --release --example inspector
//! ```
//!
//! The window on the left is the world inspector: open an entity (the lights
//! are named after the scene file's lights) and change its `PhongPointLight`,
//! `PhongSpotLight` or `PhongDirectionalLight`, or open `Assets` →
//! `PhongMaterial` to change a material's `K_A`, `K_D`, `K_S`, `n` and `I_E`.
//! The window on the right holds the scene-wide settings:
//! `PhongGlobalLighting` (`I_AL`, two-sided lighting, colour space, viewer),
//! `PhongShading` and `LightingToggles`. Every change shows in the next frame.
//! Keys 1 to 7 and `G` work as in the room (also while typing in a field:
//! the plugin's key bindings do not know about egui). The camera is an
//! entity too: edit its `Transform` to move it.
//!
//! `--frames N` exits after `N` frames (CI runs it that way under Xvfb).

use bevy::{core_pipeline::tonemapping::Tonemapping, prelude::*, window::WindowResolution};
use bevy_inspector_egui::{
    bevy_egui::{EguiContext, EguiPlugin, EguiPrimaryContextPass, PrimaryEguiContext, egui},
    bevy_inspector,
    quick::WorldInspectorPlugin,
};
use bevy_phong::prelude::*;

/// Exits with the app's status: an error exit when an automated run failed.
fn main() -> AppExit {
    let frames = match frames_from_args() {
        Ok(frames) => frames,
        Err(message) => {
            eprintln!("inspector: {message}\nusage: inspector [--frames N]");
            std::process::exit(2);
        }
    };
    App::new()
        .add_plugins((
            DefaultPlugins
                .set(WindowPlugin {
                    primary_window: Some(Window {
                        title: "bevy_phong — inspector".into(),
                        resolution: WindowResolution::new(1280, 720),
                        ..default()
                    }),
                    ..default()
                })
                .set(AssetPlugin {
                    // The scene file, wherever the binary is started from.
                    file_path: concat!(env!("CARGO_MANIFEST_DIR"), "/assets").into(),
                    ..default()
                }),
            PhongPlugin::default(),
            EguiPlugin::default(),
            WorldInspectorPlugin::new(),
        ))
        .insert_resource(FrameLimit(frames))
        .add_systems(Startup, setup)
        .add_systems(EguiPrimaryContextPass, settings_window)
        .add_systems(Update, exit_after_frames)
        .run()
}

/// The room's scene file (its lights, materials, objects and settings).
fn setup(mut commands: Commands, assets: Res<AssetServer>) {
    commands.spawn(PhongSceneRoot::new(assets.load("scenes/room.phong.ron")));
    commands.spawn((
        Camera3d::default(),
        // The material writes the clamped equation; no tonemapping on top.
        Tonemapping::None,
        // The room example's overall view.
        Transform::from_xyz(3.6, 2.5, 4.4).looking_at(Vec3::new(-1.2, 1.3, -1.6), Vec3::Y),
    ));
}

/// The scene-wide settings, each edited through its reflection.
fn settings_window(world: &mut World) -> Result {
    let Ok(egui_context) = world
        .query_filtered::<&mut EguiContext, With<PrimaryEguiContext>>()
        .single(world)
    else {
        return Ok(());
    };
    let mut egui_context = egui_context.clone();
    egui::Window::new("Scene-wide settings")
        .default_pos([960.0, 20.0])
        .show(egui_context.get_mut(), |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                // Each under its own id: the inspector's grids would clash.
                ui.heading("PhongGlobalLighting");
                ui.push_id("PhongGlobalLighting", |ui| {
                    bevy_inspector::ui_for_resource::<PhongGlobalLighting>(world, ui);
                });
                ui.heading("PhongShading");
                ui.push_id("PhongShading", |ui| {
                    bevy_inspector::ui_for_resource::<PhongShading>(world, ui);
                });
                ui.heading("LightingToggles");
                ui.push_id("LightingToggles", |ui| {
                    bevy_inspector::ui_for_resource::<LightingToggles>(world, ui);
                });
            });
        });
    Ok(())
}

/// `--frames N`: exit after that many frames.
#[derive(Resource)]
struct FrameLimit(Option<u32>);

fn frames_from_args() -> Result<Option<u32>, String> {
    let mut args = std::env::args().skip(1);
    let mut frames = None;
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--frames" => {
                let text = args.next().ok_or("--frames needs a value")?;
                frames = Some(
                    text.parse()
                        .map_err(|_| format!("--frames: `{text}` is not a number"))?,
                );
            }
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    Ok(frames)
}

fn exit_after_frames(
    limit: Res<FrameLimit>,
    mut count: Local<u32>,
    mut exit: MessageWriter<AppExit>,
) {
    *count += 1;
    if limit.0.is_some_and(|frames| *count >= frames) {
        exit.write(AppExit::Success);
    }
}
