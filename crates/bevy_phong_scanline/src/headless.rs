//! Rendering to an image without a window: deterministic frames for tests,
//! pictures and comparisons with the [`reference`](mod@bevy_phong::reference).
//!
//! [`HeadlessRenderer`] builds an app with Bevy's `DefaultPlugins` minus the
//! windowing, [`PhongPlugin`] and synchronous pipeline
//! compilation; you spawn a scene into its world and a camera with
//! [`HeadlessRenderer::camera_bundle`] (no MSAA, no HDR, no tonemapping, a
//! fixed-size sRGB image target), then [`HeadlessRenderer::render`] returns the
//! frame's pixels.
//!
//! ```no_run
//! use bevy::prelude::*;
//! use bevy_phong::prelude::*;
//! use bevy_phong_scanline::headless::HeadlessRenderer;
//!
//! let mut renderer = HeadlessRenderer::new(320, 240).expect("a Vulkan adapter");
//! let world = renderer.world_mut();
//! world.spawn((PhongDirectionalLight::default(), Transform::default().looking_to(Vec3::NEG_Y, Vec3::Z)));
//! let camera = renderer.camera_bundle(Transform::from_xyz(0.0, 0.0, 5.0));
//! renderer.world_mut().spawn(camera);
//! let frame = renderer.render().unwrap();
//! frame.save_png("out.png").unwrap();
//! ```

use std::sync::{Arc, Mutex};

use bevy::{
    app::{PluginGroupBuilder, PluginsState},
    asset::LoadState,
    asset::RenderAssetUsages,
    camera::RenderTarget,
    core_pipeline::tonemapping::{DebandDither, Tonemapping},
    prelude::*,
    render::{
        RenderPlugin,
        render_resource::{TextureFormat, TextureUsages},
        renderer::RenderDevice,
        view::screenshot::{Screenshot, ScreenshotCaptured},
    },
    window::ExitCondition,
    winit::WinitPlugin,
};

use bevy_phong::PhongPlugin;

/// How a headless render failed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum HeadlessError {
    /// No GPU adapter (hardware or software) was found.
    NoAdapter(String),
    /// The frame was not captured within the given number of updates.
    NotCaptured(usize),
    /// The captured image could not be converted or written.
    Image(String),
    /// An asset failed to load, or did not finish loading in time: the path
    /// and why.
    Asset(String),
    /// The image asked for is larger than the adapter can render: each side
    /// must be between 1 and `limit` pixels.
    TooLarge {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
        /// The adapter's largest 2D texture side.
        limit: u32,
    },
}

impl core::fmt::Display for HeadlessError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::NoAdapter(why) => write!(f, "{why}"),
            Self::NotCaptured(n) => write!(f, "no frame was captured in {n} updates"),
            Self::Image(why) => write!(f, "image: {why}"),
            Self::Asset(why) => write!(f, "{why}"),
            Self::TooLarge {
                width,
                height,
                limit,
            } => write!(
                f,
                "an image of {width} x {height} pixels: each side must be from 1 to {limit} \
                 pixels, the adapter's limit"
            ),
        }
    }
}

impl std::error::Error for HeadlessError {}

/// How many updates [`HeadlessRenderer::new`] waits for the shaders to load.
const MAX_LOAD_UPDATES: usize = 1000;

/// What to install when no adapter is found.
pub const NO_ADAPTER_HELP: &str = "no GPU adapter found: install a Vulkan driver, for example \
     Mesa's software renderer lavapipe (`apt-get install mesa-vulkan-drivers` on Debian)";

/// The name of the first GPU adapter wgpu finds, or why there is none.
pub fn find_adapter() -> Result<String, HeadlessError> {
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapters = bevy::tasks::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
    adapters
        .first()
        .map(|adapter| adapter.get_info().name)
        .ok_or_else(|| HeadlessError::NoAdapter(NO_ADAPTER_HELP.to_string()))
}

/// The adapter's largest 2D texture side (WebGPU's minimum, 8192, where no
/// device is known).
fn max_texture_side(world: &World) -> u32 {
    world
        .get_resource::<RenderDevice>()
        .map_or(8192, |device| device.limits().max_texture_dimension_2d)
}

/// A rendered frame: `width * height` RGBA pixels, rows top to bottom, as the
/// sRGB target stores them (bytes).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA bytes, row-major, top row first.
    pub pixels: Vec<[u8; 4]>,
}

impl Frame {
    /// The pixel at column `x`, row `y` (row 0 at the top).
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        self.pixels[(y * self.width + x) as usize]
    }

    /// Writes the frame as a PNG file.
    pub fn save_png(&self, path: impl AsRef<std::path::Path>) -> Result<(), HeadlessError> {
        let bytes: Vec<u8> = self.pixels.iter().flatten().copied().collect();
        let image = image::RgbaImage::from_raw(self.width, self.height, bytes)
            .ok_or_else(|| HeadlessError::Image("pixel count does not match the size".into()))?;
        image
            .save(path)
            .map_err(|e| HeadlessError::Image(e.to_string()))
    }
}

/// Bevy's `DefaultPlugins` set up for rendering without a window: no winit,
/// no primary window, an app that never exits by itself, and pipelines
/// compiled on the frame they are asked for (so that every mesh is drawn on
/// its first frame). Bevy's logger is left out when a logger is installed
/// already (a second renderer in one process, an app with its own).
pub fn default_plugins() -> PluginGroupBuilder {
    let mut plugins = DefaultPlugins
        .set(WindowPlugin {
            primary_window: None,
            exit_condition: ExitCondition::DontExit,
            close_when_requested: false,
            ..default()
        })
        .set(RenderPlugin {
            synchronous_pipeline_compilation: true,
            ..default()
        })
        .disable::<WinitPlugin>();
    if bevy::log::tracing::dispatcher::has_been_set() {
        plugins = plugins.disable::<bevy::log::LogPlugin>();
    }
    plugins
}

/// Runs `app`'s frames until every asset of `handles` that is loaded from a
/// file has loaded, or fails with the first that did not (its path and the
/// loader's reason; a path Bevy refuses, e.g. one outside the asset folder,
/// fails too). Assets added in code count as loaded. Works on any app with
/// Bevy's asset plugin, with or without a GPU.
pub fn wait_for_assets(app: &mut App, handles: &[UntypedHandle]) -> Result<(), HeadlessError> {
    for _ in 0..MAX_LOAD_UPDATES {
        let server = app.world().resource::<AssetServer>();
        let mut pending = false;
        for handle in handles.iter().filter(|h| h.path().is_some()) {
            match server.get_load_state(handle.id()) {
                Some(LoadState::Failed(error)) => {
                    let path = handle.path().map(ToString::to_string).unwrap_or_default();
                    // The reason, without the backtrace Bevy's errors carry.
                    let error = error.to_string();
                    let reason = error.lines().next().unwrap_or_default();
                    return Err(HeadlessError::Asset(format!("`{path}`: {reason}")));
                }
                Some(LoadState::Loaded) => {}
                _ => pending = true,
            }
        }
        if !pending {
            return Ok(());
        }
        app.update();
    }
    Err(HeadlessError::Asset(format!(
        "assets still loading after {MAX_LOAD_UPDATES} updates"
    )))
}

/// [`default_plugins`] without a GPU backend: the assets load, the lights
/// are gathered and the materials resolved, nothing is rendered. For the
/// CPU renderer ([`scanline`](crate::scanline)) on a
/// machine without a Vulkan adapter.
pub fn cpu_only_plugins() -> PluginGroupBuilder {
    let plugins = default_plugins().set(RenderPlugin {
        render_creation: bevy::render::settings::WgpuSettings {
            backends: None,
            ..default()
        }
        .into(),
        ..default()
    });
    if plugins.enabled::<bevy::log::LogPlugin>() {
        // Without a render app, Bevy's camera plugin reports (as an error)
        // that it has nowhere to extract the clear colour to: expected here.
        plugins.set(bevy::log::LogPlugin {
            filter: format!(
                "{},bevy_render::extract_resource=off",
                bevy::log::DEFAULT_FILTER
            ),
            ..default()
        })
    } else {
        plugins
    }
}

/// An app that renders [`PhongPlugin`] scenes into an image, without a window.
pub struct HeadlessRenderer {
    app: App,
    target: Handle<Image>,
    width: u32,
    height: u32,
}

impl HeadlessRenderer {
    /// A renderer of `width` × `height` frames, with the default
    /// [`PhongPlugin`]. Fails when no GPU adapter exists.
    pub fn new(width: u32, height: u32) -> Result<Self, HeadlessError> {
        Self::with_plugin(width, height, PhongPlugin::default())
    }

    /// A renderer with a configured [`PhongPlugin`].
    pub fn with_plugin(
        width: u32,
        height: u32,
        plugin: PhongPlugin,
    ) -> Result<Self, HeadlessError> {
        Self::with_setup(width, height, plugin, |_| {})
    }

    /// A renderer with a configured [`PhongPlugin`], and `setup` run on the
    /// app before it is finished: the last moment to add systems to the
    /// render sub-app, which then moves to its own thread.
    pub fn with_setup(
        width: u32,
        height: u32,
        plugin: PhongPlugin,
        setup: impl FnOnce(&mut App),
    ) -> Result<Self, HeadlessError> {
        find_adapter()?;
        let mut app = App::new();
        app.add_plugins((default_plugins(), plugin));
        setup(&mut app);
        Self::from_app(app, width, height)
    }

    /// A renderer around an app you assembled and have not finished yet:
    /// [`default_plugins`] and, after them, a [`PhongPlugin`], and whatever
    /// else you need.
    pub fn from_app(mut app: App, width: u32, height: u32) -> Result<Self, HeadlessError> {
        find_adapter()?;
        while app.plugins_state() == PluginsState::Adding {
            bevy::tasks::tick_global_task_pools_on_main_thread();
        }
        app.finish();
        app.cleanup();
        let limit = max_texture_side(app.world());
        if width == 0 || height == 0 || width > limit || height > limit {
            return Err(HeadlessError::TooLarge {
                width,
                height,
                limit,
            });
        }

        // The material's WGSL loads asynchronously: wait for both stages and
        // their imports.
        let stages: [Handle<bevy::shader::Shader>; 2] = [
            bevy_phong::PHONG_VERTEX_SHADER_PATH,
            bevy_phong::PHONG_FRAGMENT_SHADER_PATH,
        ]
        .map(|path| app.world().resource::<AssetServer>().load(path));
        for _ in 0..MAX_LOAD_UPDATES {
            let server = app.world().resource::<AssetServer>();
            if stages.iter().all(|s| server.is_loaded_with_dependencies(s)) {
                break;
            }
            app.update();
        }

        let mut image =
            Image::new_target_texture(width, height, TextureFormat::Rgba8UnormSrgb, None);
        image.texture_descriptor.usage |= TextureUsages::COPY_SRC;
        image.asset_usage = RenderAssetUsages::default();
        let target = app.world_mut().resource_mut::<Assets<Image>>().add(image);
        Ok(Self {
            app,
            target,
            width,
            height,
        })
    }

    /// Runs frames until every asset of `handles` that is loaded from a file
    /// has loaded, or fails with the first that did not; see
    /// [`wait_for_assets`].
    pub fn wait_for_assets(&mut self, handles: &[UntypedHandle]) -> Result<(), HeadlessError> {
        wait_for_assets(&mut self.app, handles)
    }

    /// The largest image or texture side the adapter renders.
    pub fn max_texture_side(&self) -> u32 {
        max_texture_side(self.app.world())
    }

    /// The app's world, to read resources.
    pub fn world(&self) -> &World {
        self.app.world()
    }

    /// The app's world, to spawn the scene into and change resources.
    pub fn world_mut(&mut self) -> &mut World {
        self.app.world_mut()
    }

    /// The app itself.
    pub fn app_mut(&mut self) -> &mut App {
        &mut self.app
    }

    /// A camera at `transform` rendering into the renderer's image: a
    /// perspective projection with Bevy's default vertical field of view
    /// (π/4), no MSAA, no HDR, no tonemapping, no dithering.
    pub fn camera_bundle(&self, transform: Transform) -> impl Bundle {
        self.camera_bundle_with(transform, PerspectiveProjection::default())
    }

    /// [`camera_bundle`](Self::camera_bundle) with a given projection (its
    /// aspect ratio is set from the image size).
    pub fn camera_bundle_with(
        &self,
        transform: Transform,
        projection: PerspectiveProjection,
    ) -> impl Bundle {
        (
            Camera3d::default(),
            RenderTarget::Image(self.target.clone().into()),
            Projection::Perspective(PerspectiveProjection {
                aspect_ratio: self.width as f32 / self.height as f32,
                ..projection
            }),
            Msaa::Off,
            Tonemapping::None,
            DebandDither::Disabled,
            transform,
        )
    }

    /// Runs frames until two captured in a row are the same (the shaders,
    /// which load asynchronously, and the pipelines are ready), and returns it.
    pub fn render(&mut self) -> Result<Frame, HeadlessError> {
        const MAX_CAPTURES: usize = 20;
        let mut previous: Option<Frame> = None;
        for _ in 0..MAX_CAPTURES {
            let frame = self.capture()?;
            if previous.as_ref() == Some(&frame) {
                return Ok(frame);
            }
            previous = Some(frame);
        }
        previous.ok_or(HeadlessError::NotCaptured(0))
    }

    /// Runs frames until one is captured, and returns it (it may be one in
    /// which some pipeline was not ready yet: see [`render`](Self::render)).
    pub fn capture(&mut self) -> Result<Frame, HeadlessError> {
        const MAX_UPDATES: usize = 200;
        let captured: Arc<Mutex<Option<Image>>> = Arc::default();
        // A warm-up frame: transforms, lights and assets reach the GPU.
        self.app.update();
        let sink = captured.clone();
        self.app
            .world_mut()
            .spawn(Screenshot::image(self.target.clone()))
            .observe(move |event: On<ScreenshotCaptured>| {
                *sink.lock().unwrap() = Some(event.image.clone());
            });
        for _ in 0..MAX_UPDATES {
            self.app.update();
            if let Some(image) = captured.lock().unwrap().take() {
                return self.to_frame(image);
            }
        }
        Err(HeadlessError::NotCaptured(MAX_UPDATES))
    }

    fn to_frame(&self, image: Image) -> Result<Frame, HeadlessError> {
        let dynamic = image
            .try_into_dynamic()
            .map_err(|e| HeadlessError::Image(e.to_string()))?;
        let rgba = dynamic.to_rgba8();
        Ok(Frame {
            width: rgba.width(),
            height: rgba.height(),
            pixels: rgba.pixels().map(|p| p.0).collect(),
        })
    }
}

impl From<crate::scanline::RasterImage> for Frame {
    fn from(image: crate::scanline::RasterImage) -> Self {
        Self {
            width: image.width,
            height: image.height,
            pixels: image.pixels,
        }
    }
}

/// How two frames of the same size differ, per pixel the largest channel
/// difference.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The largest difference of any channel, in steps of 1/255.
    pub max: u8,
    /// The share of pixels within 1/255 on every channel, from 0 to 1.
    pub within_one: f64,
    /// How many pixels differ at all.
    pub differing: usize,
    /// A picture of the differences: black where equal, blue for 1/255,
    /// yellow for 2 or 3, red (brighter for more) beyond.
    pub heat_map: Frame,
}

impl core::fmt::Display for Comparison {
    /// `max N/255, P % of pixels within 1/255, K pixels differ`.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "max {}/255, {:.3} % of pixels within 1/255, {} pixels differ",
            self.max,
            100.0 * self.within_one,
            self.differing
        )
    }
}

impl Frame {
    /// How `self` and `other` differ. Frames of different sizes differ
    /// everywhere (`max` 255).
    pub fn compare(&self, other: &Frame) -> Comparison {
        if (self.width, self.height) != (other.width, other.height) {
            return Comparison {
                max: 255,
                within_one: 0.0,
                differing: self.pixels.len().max(other.pixels.len()),
                heat_map: self.clone(),
            };
        }
        let mut max = 0;
        let (mut within, mut differing) = (0, 0);
        let heat: Vec<[u8; 4]> = self
            .pixels
            .iter()
            .zip(&other.pixels)
            .map(|(a, b)| {
                let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
                max = max.max(d);
                within += usize::from(d <= 1);
                differing += usize::from(d > 0);
                match d {
                    0 => [0, 0, 0, 255],
                    1 => [40, 80, 255, 255],
                    2 | 3 => [255, 220, 0, 255],
                    _ => [255, (80u8).saturating_sub(d / 4), 0, 255],
                }
            })
            .collect();
        Comparison {
            max,
            within_one: within as f64 / self.pixels.len().max(1) as f64,
            differing,
            heat_map: Frame {
                width: self.width,
                height: self.height,
                pixels: heat,
            },
        }
    }
}
