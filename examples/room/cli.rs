//! Command-line options for CI, pictures and timing, and the systems that
//! carry them out.

use core::time::Duration;

use bevy::{
    prelude::*,
    render::view::screenshot::{Screenshot, ScreenshotCaptured, save_to_disk},
};
use bevy_phong::{prelude::*, scene::PhongSceneRootSpawned};

pub const USAGE: &str =
    "usage: room [--frames N] [--seconds S] [--screenshot FILE.png] [--screenshot-dir DIR] [--window WxH]
            [--view room|spheres|floor]
            [--shading flat|gouraud|phong] [--interpolation linear|perspective]
            [--color-mode rgba|index] [--probe X,Y] [--side-by-side gouraud-phong|phong-blinn|local-infinite|linear-perspective|phong-standard]
            [--benchmark FRAMES] [--gizmos]";

/// Where the camera starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum View {
    /// The whole room.
    #[default]
    Room,
    /// A close-up of the three low-poly spheres (flat, Gouraud, Phong).
    Spheres,
    /// Across the floor at a grazing angle (interpolation differences).
    Floor,
}

/// Command-line options.
#[derive(Resource, Debug, Default)]
pub struct Options {
    /// Exit after this many frames.
    pub frames: Option<u32>,
    /// Exit after this many seconds (with `frames`: after both), counted
    /// like the frames from when the models have loaded: what CI uses while
    /// it presses keys, whatever a frame takes on the machine.
    pub seconds: Option<f32>,
    /// Save a screenshot here at the last frame, then exit.
    pub screenshot: Option<String>,
    /// Where `F12` saves its screenshots (`None`: the working directory).
    pub screenshot_dir: Option<String>,
    /// The window's size in logical pixels (default 1280 x 720).
    pub window: Option<UVec2>,
    /// The camera's starting view.
    pub view: View,
    /// The scene-wide shading override to start with.
    pub shading: Option<ShadingMode>,
    /// The interpolation to start with.
    pub interpolation: PhongInterpolation,
    /// The colour mode to start with (`None`: the scene file's).
    pub color_mode: Option<ColorMode>,
    /// Time each shading mode over this many frames, print the medians, exit.
    pub benchmark: Option<u32>,
    /// Start with the light gizmos shown.
    pub gizmos: bool,
    /// Start with the probe (key `P`) on this pixel instead of the cursor.
    pub probe: Option<UVec2>,
    /// Start side by side (key `C`).
    pub side_by_side: Option<crate::compare::Comparison>,
}

impl Options {
    /// Whether the run is automated (then pipelines compile synchronously, so
    /// that every frame shows every mesh).
    pub fn automated(&self) -> bool {
        self.frames.is_some() || self.seconds.is_some() || self.benchmark.is_some()
    }

    pub fn from_args(mut args: impl Iterator<Item = String>) -> Result<Self, String> {
        let mut options = Self::default();
        let value = |name: &str, args: &mut dyn Iterator<Item = String>| {
            args.next().ok_or(format!("{name} needs a value"))
        };
        let number = |name: &str, text: String| {
            text.parse::<u32>()
                .map_err(|_| format!("{name}: `{text}` is not a number"))
        };
        while let Some(arg) = args.next() {
            match arg.as_str() {
                "--frames" => {
                    options.frames = Some(number("--frames", value("--frames", &mut args)?)?)
                }
                "--seconds" => {
                    let text = value("--seconds", &mut args)?;
                    options.seconds = Some(
                        text.parse::<f32>()
                            .ok()
                            .filter(|s| s.is_finite() && *s >= 0.0)
                            .ok_or(format!("--seconds: `{text}` is not a number of seconds"))?,
                    );
                }
                "--benchmark" => {
                    options.benchmark =
                        Some(number("--benchmark", value("--benchmark", &mut args)?)?)
                }
                "--screenshot" => options.screenshot = Some(value("--screenshot", &mut args)?),
                "--screenshot-dir" => {
                    options.screenshot_dir = Some(value("--screenshot-dir", &mut args)?)
                }
                "--window" => {
                    let text = value("--window", &mut args)?;
                    let (w, h) = text
                        .split_once('x')
                        .ok_or(format!("--window: `{text}` is not WIDTHxHEIGHT"))?;
                    let size = UVec2::new(
                        number("--window", w.to_string())?,
                        number("--window", h.to_string())?,
                    );
                    if size.min_element() == 0 || size.max_element() > 16_384 {
                        return Err(format!("--window: `{text}`: each side from 1 to 16384"));
                    }
                    options.window = Some(size);
                }
                "--gizmos" => options.gizmos = true,
                "--view" => {
                    options.view = match value("--view", &mut args)?.as_str() {
                        "room" => View::Room,
                        "spheres" => View::Spheres,
                        "floor" => View::Floor,
                        other => return Err(format!("--view: unknown view `{other}`")),
                    }
                }
                "--shading" => {
                    options.shading = Some(match value("--shading", &mut args)?.as_str() {
                        "flat" => ShadingMode::Flat,
                        "gouraud" => ShadingMode::Gouraud,
                        "phong" => ShadingMode::Phong,
                        other => return Err(format!("--shading: unknown mode `{other}`")),
                    })
                }
                "--interpolation" => {
                    options.interpolation = match value("--interpolation", &mut args)?.as_str() {
                        "linear" => PhongInterpolation::ScreenLinear,
                        "perspective" => PhongInterpolation::Perspective,
                        other => return Err(format!("--interpolation: unknown `{other}`")),
                    }
                }
                "--side-by-side" => {
                    let name = value("--side-by-side", &mut args)?;
                    options.side_by_side = Some(
                        crate::compare::Comparison::from_name(&name)
                            .ok_or(format!("--side-by-side: unknown `{name}`"))?,
                    );
                }
                "--probe" => {
                    let text = value("--probe", &mut args)?;
                    let (x, y) = text
                        .split_once(',')
                        .ok_or(format!("--probe: `{text}` is not X,Y"))?;
                    options.probe = Some(UVec2::new(
                        number("--probe", x.to_string())?,
                        number("--probe", y.to_string())?,
                    ));
                }
                "--color-mode" => {
                    options.color_mode = Some(match value("--color-mode", &mut args)?.as_str() {
                        "rgba" => ColorMode::Rgba,
                        "index" => ColorMode::Index,
                        other => return Err(format!("--color-mode: unknown `{other}`")),
                    })
                }
                other => return Err(format!("unknown argument `{other}`")),
            }
        }
        if options.screenshot.is_some() && options.frames.is_none() && options.seconds.is_none() {
            options.frames = Some(30);
        }
        Ok(options)
    }
}

/// Applies the starting shading options once the scene file is spawned
/// (it sets the scene-wide shading too).
pub fn apply_start_options(
    options: Res<Options>,
    spawned: Query<(), Added<PhongSceneRootSpawned>>,
    mut shading: ResMut<PhongShading>,
) {
    if spawned.is_empty()
        || (options.shading.is_none()
            && options.interpolation == PhongInterpolation::default()
            && options.color_mode.is_none())
    {
        return;
    }
    shading.override_mode = options.shading.or(shading.override_mode);
    shading.interpolation = options.interpolation;
    shading.color_mode = options.color_mode.unwrap_or(shading.color_mode);
}

/// How long `--screenshot` waits for the capture before it gives up with an
/// error (instead of hanging an automated run).
const SCREENSHOT_WAIT: Duration = Duration::from_secs(60);

/// Counts frames and seconds (once the glTF models have loaded); takes the
/// screenshot and exits when asked to: with an error if the picture was not
/// written.
#[allow(clippy::too_many_arguments)]
pub fn run_for_frames(
    mut commands: Commands,
    options: Res<Options>,
    time: Res<Time<Real>>,
    mut frame: Local<u32>,
    mut started_at: Local<Option<Duration>>,
    mut requested_at: Local<Option<Duration>>,
    pending: Query<(), With<Screenshot>>,
    mut exit: MessageWriter<AppExit>,
) {
    if options.frames.is_none() && options.seconds.is_none() {
        return;
    }
    *frame += 1;
    if *frame == 1 {
        // What CI waits for before its first picture.
        info!("room: the models have loaded; counting frames and seconds from here");
    }
    let started = *started_at.get_or_insert(time.elapsed());
    let frames_done = options.frames.is_none_or(|frames| *frame >= frames);
    let seconds_done = options
        .seconds
        .is_none_or(|seconds| time.elapsed() - started >= Duration::from_secs_f32(seconds));
    if !(frames_done && seconds_done) {
        return;
    }
    let Some(path) = &options.screenshot else {
        exit.write(AppExit::Success);
        return;
    };
    match *requested_at {
        // One screenshot of the window at a time (the probe takes some).
        None if !pending.is_empty() => {}
        None => {
            // So that an old file is not taken for this run's picture.
            std::fs::remove_file(path).ok();
            *requested_at = Some(time.elapsed());
            commands
                .spawn(Screenshot::primary_window())
                .observe(save_to_disk(path.clone()));
        }
        // The screenshot entity lives until the image is saved (Bevy
        // despawns it the frame after; a failed save only logs an error).
        Some(_) if pending.is_empty() => {
            if std::path::Path::new(path).is_file() {
                exit.write(AppExit::Success);
            } else {
                error!("the screenshot was not written to {path}");
                exit.write(AppExit::error());
            }
        }
        Some(at) if time.elapsed() - at > SCREENSHOT_WAIT => {
            error!(
                "the screenshot was not captured within {} s",
                SCREENSHOT_WAIT.as_secs()
            );
            exit.write(AppExit::error());
        }
        Some(_) => {}
    }
}

/// Frames shown before timing a mode: its pipelines compile, caches warm up.
const WARM_UP_FRAMES: usize = 60;

/// What `--benchmark` times, in order: each shading mode with the scene's
/// shadows, then without them (key `H`: no shadow map is rendered).
const TIMED: [(ShadingMode, bool); 6] = [
    (ShadingMode::Flat, true),
    (ShadingMode::Gouraud, true),
    (ShadingMode::Phong, true),
    (ShadingMode::Flat, false),
    (ShadingMode::Gouraud, false),
    (ShadingMode::Phong, false),
];

/// What `--benchmark` has recorded so far.
#[derive(Default)]
pub struct BenchmarkState {
    /// The frame times of the row being timed, in milliseconds.
    samples: Vec<f64>,
    /// Each row timed: its mode, whether shadows were on, median and p95.
    results: Vec<(ShadingMode, bool, f64, f64)>,
    /// Frames since the benchmark began.
    frame: usize,
}

/// `--benchmark N`: shows each shading mode, with shadows and without, for a
/// warm-up, then records the wall time of `N` frames, prints the median and
/// p95 of each (and what shadows cost each mode, as the ratio of the
/// medians), and exits.
pub fn benchmark_modes(
    options: Res<Options>,
    time: Res<Time<Real>>,
    mut shading: ResMut<PhongShading>,
    mut toggles: ResMut<LightingToggles>,
    mut state: Local<BenchmarkState>,
    mut exit: MessageWriter<AppExit>,
) {
    let Some(frames) = options.benchmark else {
        return;
    };
    let BenchmarkState {
        samples,
        results,
        frame,
    } = &mut *state;
    let per_mode = WARM_UP_FRAMES + frames as usize;
    let mode_index = *frame / per_mode;
    let in_mode = *frame % per_mode;
    *frame += 1;
    let Some(&(mode, shadows)) = TIMED.get(mode_index) else {
        println!("mode,shadows,frames,median_ms,p95_ms,shadowed_over_unshadowed");
        for &(mode, shadows, median, p95) in results.iter() {
            let unshadowed = results.iter().find(|r| r.0 == mode && !r.1).map(|r| r.2);
            let ratio = unshadowed.map_or(String::new(), |u| format!("{:.3}", median / u));
            println!(
                "{},{shadows},{frames},{median:.3},{p95:.3},{}",
                mode.label(),
                if shadows { ratio } else { String::new() }
            );
        }
        exit.write(AppExit::Success);
        return;
    };
    if shading.override_mode != Some(mode) {
        shading.override_mode = Some(mode);
    }
    if toggles.get(LightingToggle::Shadows) != shadows {
        toggles.set(LightingToggle::Shadows, shadows);
    }
    if in_mode >= WARM_UP_FRAMES {
        samples.push(time.delta_secs_f64() * 1000.0);
    }
    if in_mode + 1 == per_mode {
        samples.sort_by(f64::total_cmp);
        let median = samples[samples.len() / 2];
        let p95 = samples[(samples.len() * 95 / 100).min(samples.len() - 1)];
        results.push((mode, shadows, median, p95));
        samples.clear();
    }
}

/// `F12`: saves a screenshot of the window as `room-N.png` (the first `N`
/// from 1 with no such file yet) in `--screenshot-dir` or the working
/// directory, and says where in the log. The picture is written under
/// another name and renamed once whole, so that a `room-N.png` is always
/// complete (CI waits for it before it presses the next key). Presses while
/// a screenshot is pending wait their turn (Bevy drops a second screenshot
/// of a window asked for in the same frame); runs before the probe, which
/// asks again later when one is pending.
pub fn screenshot_on_key(
    mut commands: Commands,
    keys: Res<ButtonInput<KeyCode>>,
    options: Res<Options>,
    pending: Query<(), With<Screenshot>>,
    mut waiting: Local<u32>,
) {
    if keys.just_pressed(KeyCode::F12) {
        *waiting += 1;
    }
    if *waiting == 0 || !pending.is_empty() {
        return;
    }
    *waiting -= 1;
    let folder = std::path::PathBuf::from(options.screenshot_dir.as_deref().unwrap_or("."));
    let Some(path) = (1..=u32::MAX)
        .map(|n| folder.join(format!("room-{n}.png")))
        .find(|path| !path.exists())
    else {
        return;
    };
    // Still a PNG by its extension (Bevy picks the format from it). In a
    // browser Bevy hands the picture to the page as a download by its name:
    // no file to rename there.
    let partial = if cfg!(target_arch = "wasm32") {
        path.clone()
    } else {
        path.with_extension("partial.png")
    };
    let mut save = save_to_disk(partial.clone());
    commands.spawn(Screenshot::primary_window()).observe(
        move |captured: On<ScreenshotCaptured>| {
            save(captured);
            if partial == path {
                return;
            }
            match std::fs::rename(&partial, &path) {
                Ok(()) => info!("room: screenshot saved to {}", path.display()),
                Err(e) => error!(
                    "room: the screenshot was not written to {}: {e}",
                    path.display()
                ),
            }
        },
    );
}

/// Whether Ctrl is held or went down this frame (a fast chord, as typed
/// through XTEST, presses and releases Ctrl within one frame).
pub fn ctrl(keys: &ButtonInput<KeyCode>) -> bool {
    let ctrl = [KeyCode::ControlLeft, KeyCode::ControlRight];
    keys.any_pressed(ctrl) || keys.any_just_pressed(ctrl)
}

/// `Ctrl+Q`: quits (also what CI presses once it has its pictures).
pub fn quit_on_key(keys: Res<ButtonInput<KeyCode>>, mut exit: MessageWriter<AppExit>) {
    if ctrl(&keys) && keys.just_pressed(KeyCode::KeyQ) {
        exit.write(AppExit::Success);
    }
}
