//! The equation under the cursor (key `P`): Bevy's mesh ray cast finds the
//! object and the point the cursor points at; the CPU scan-line renderer
//! traces that pixel (the triangle, the interpolation the shading mode uses,
//! the equation term by term, the colour) and a screenshot reads back what
//! the GPU wrote there, so the panel shows the lecture's equation with the
//! numbers in it and the difference between the two.

use core::time::Duration;

use bevy::{
    picking::mesh_picking::ray_cast::{MeshRayCast, MeshRayCastSettings},
    prelude::*,
    render::view::screenshot::{Screenshot, ScreenshotCaptured},
    window::PrimaryWindow,
};
use bevy_phong_scanline::world_raster::trace_pixel;

use crate::{camera::FlyCamera, overlay::Overlay};

/// How often the probe follows a moving cursor.
const PROBE_INTERVAL: Duration = Duration::from_millis(250);

/// How often it traces a still cursor's pixel again (the scene changes: keys,
/// models loading, a moving camera).
const PROBE_REFRESH: Duration = Duration::from_secs(1);

/// What the probe shows.
#[derive(Resource, Default)]
pub struct Probe {
    /// Key `P` turns it on and off.
    pub on: bool,
    /// Probe this pixel rather than the cursor's (`--probe X,Y`).
    pub fixed: Option<UVec2>,
    /// The pixel (physical) it traced last.
    pixel: Option<UVec2>,
    /// When it traced last.
    traced_at: Option<Duration>,
    /// Bevy's ray cast through the pixel's centre: the entity and the point.
    hit: Option<(Entity, Vec3, Option<usize>)>,
    /// The CPU renderer's bytes there.
    reference: Option<[u8; 4]>,
    /// What the GPU wrote there (read back from a screenshot).
    gpu: Option<[u8; 4]>,
    /// The trace, as text.
    trace: String,
}

/// The probe's panel.
#[derive(Component)]
pub struct ProbePanel;

pub fn spawn_probe_panel(mut commands: Commands) {
    commands.spawn((
        ProbePanel,
        Text::new(""),
        TextFont {
            font_size: FontSize::Px(11.0),
            ..default()
        },
        Node {
            position_type: PositionType::Absolute,
            top: Val::Px(10.0),
            right: Val::Px(10.0),
            width: Val::Percent(48.0),
            padding: UiRect::all(Val::Px(8.0)),
            ..default()
        },
        BackgroundColor(Color::srgba(0.0, 0.0, 0.0, 0.75)),
        Visibility::Hidden,
    ));
}

pub fn toggle_probe(keys: Res<ButtonInput<KeyCode>>, mut probe: ResMut<Probe>) {
    if keys.just_pressed(KeyCode::KeyP) {
        probe.on = !probe.on;
        probe.pixel = None;
    }
}

/// The physical pixel probed: the fixed one, else the one under the cursor;
/// `None` outside the window.
fn probed_pixel(window: &Window, fixed: Option<UVec2>) -> Option<UVec2> {
    let p = match fixed {
        Some(p) => p.as_vec2(),
        None => window.physical_cursor_position()?,
    };
    let size = window.physical_size();
    (p.x >= 0.0 && p.y >= 0.0 && (p.x as u32) < size.x && (p.y as u32) < size.y)
        .then(|| UVec2::new(p.x as u32, p.y as u32))
}

/// `--probe X,Y`: the probe starts on, on that pixel.
pub fn start_probe(options: Res<crate::cli::Options>, mut probe: ResMut<Probe>) {
    if let Some(pixel) = options.probe {
        probe.on = true;
        probe.fixed = Some(pixel);
    }
}

/// Bevy's mesh ray cast through the centre of the cursor's pixel.
pub fn ray_cast_cursor(
    windows: Query<&Window, With<PrimaryWindow>>,
    cameras: Query<(&Camera, &GlobalTransform), With<FlyCamera>>,
    mut ray_cast: MeshRayCast,
    mut probe: ResMut<Probe>,
) {
    if !probe.on {
        return;
    }
    let (Ok(window), Ok((camera, transform))) = (windows.single(), cameras.single()) else {
        return;
    };
    let Some(pixel) = probed_pixel(window, probe.fixed) else {
        probe.hit = None;
        return;
    };
    let centre = (pixel.as_vec2() + Vec2::splat(0.5)) / window.scale_factor();
    let Ok(ray) = camera.viewport_to_world(transform, centre) else {
        return;
    };
    probe.hit = ray_cast
        .cast_ray(ray, &MeshRayCastSettings::default())
        .first()
        .map(|(entity, hit)| (*entity, hit.point, hit.triangle_index));
}

/// Traces the cursor's pixel on the CPU and asks for a screenshot to read
/// the GPU's bytes there, when the cursor moved (at most every
/// [`PROBE_INTERVAL`]) and every [`PROBE_REFRESH`] while it stays.
pub fn trace_cursor(world: &mut World) {
    let now = world.resource::<Time<Real>>().elapsed();
    let probe = world.resource::<Probe>();
    if !probe.on {
        return;
    }
    let last = (probe.pixel, probe.traced_at);
    let fixed = probe.fixed;
    let mut windows = world.query_filtered::<&Window, With<PrimaryWindow>>();
    let Ok(window) = windows.single(world) else {
        return;
    };
    let size = window.physical_size();
    let Some(pixel) = probed_pixel(window, fixed) else {
        return;
    };
    if world
        .resource::<crate::compare::SideBySide>()
        .comparison
        .is_some()
    {
        // Two half-width views, each of its own copies: the trace is of the
        // one whole view.
        let mut probe = world.resource_mut::<Probe>();
        let text = "the probe traces the one view: press C until side by side is off";
        if probe.trace != text {
            probe.trace = text.to_string();
            probe.pixel = None;
            probe.reference = None;
            probe.gpu = None;
        }
        return;
    }
    let since = last.1.map(|t| now - t);
    if since.is_some_and(|s| s < PROBE_INTERVAL)
        || (last.0 == Some(pixel) && since.is_some_and(|s| s < PROBE_REFRESH))
    {
        return;
    }
    let mut cameras = world.query_filtered::<Entity, With<FlyCamera>>();
    let Ok(camera) = cameras.single(world) else {
        return;
    };
    let traced = trace_pixel(world, camera, (size.x, size.y), (pixel.x, pixel.y));
    let mut probe = world.resource_mut::<Probe>();
    probe.pixel = Some(pixel);
    probe.traced_at = Some(now);
    probe.gpu = None;
    match traced {
        Ok(Some(trace)) => {
            probe.reference = Some(trace.bytes);
            probe.trace = trace.to_string();
        }
        Ok(None) => {
            probe.reference = None;
            probe.trace = format!(
                "pixel ({}, {}): no triangle; the clear colour",
                pixel.x, pixel.y
            );
        }
        Err(e) => {
            probe.reference = None;
            probe.trace = format!("pixel ({}, {}): {e}", pixel.x, pixel.y);
        }
    }
    // One screenshot of the window at a time (a second one in the same frame
    // may be dropped): if one is pending, the next refresh asks again.
    let mut pending = world.query_filtered::<(), With<Screenshot>>();
    if pending.iter(world).next().is_none() {
        world
            .spawn(Screenshot::primary_window())
            .observe(read_gpu_pixel(pixel));
    }
}

/// Reads the bytes at `pixel` of a screenshot into the probe.
fn read_gpu_pixel(pixel: UVec2) -> impl FnMut(On<ScreenshotCaptured>, ResMut<Probe>) {
    move |captured, mut probe| {
        if probe.pixel != Some(pixel) {
            return;
        }
        if let Ok(color) = captured.image.get_color_at(pixel.x, pixel.y) {
            let c = color.to_srgba();
            let byte = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
            probe.gpu = Some([byte(c.red), byte(c.green), byte(c.blue), 255]);
        }
    }
}

/// Shows the probe's panel on the half of the window away from the cursor
/// (so that the GPU's pixel read back is the scene's, not the panel's), and
/// hides the keys' overlay meanwhile.
pub fn update_probe_panel(
    probe: Res<Probe>,
    windows: Query<&Window, With<PrimaryWindow>>,
    mut panel: Query<(&mut Text, &mut Visibility, &mut Node), With<ProbePanel>>,
    mut overlay: Query<&mut Visibility, (With<Overlay>, Without<ProbePanel>)>,
) {
    if !probe.is_changed() {
        return;
    }
    let Ok((mut text, mut visibility, mut node)) = panel.single_mut() else {
        return;
    };
    let (shown, hidden) = (Visibility::Inherited, Visibility::Hidden);
    *visibility = if probe.on { shown } else { hidden };
    for mut v in &mut overlay {
        *v = if probe.on { hidden } else { shown };
    }
    if !probe.on {
        return;
    }
    let width = windows.single().map_or(0, |w| w.physical_width());
    let cursor_on_the_right = probe.pixel.is_some_and(|p| p.x >= width / 2);
    (node.left, node.right) = if cursor_on_the_right {
        (Val::Px(10.0), Val::Auto)
    } else {
        (Val::Auto, Val::Px(10.0))
    };
    let mut out = String::from("[P] the equation under the cursor (P again: the keys)\n");
    match probe.hit {
        Some((entity, point, triangle)) => out.push_str(&format!(
            "Bevy's mesh ray cast: {entity} at ({:.3}, {:.3}, {:.3}), triangle {}\n",
            point.x,
            point.y,
            point.z,
            triangle.map_or("-".to_string(), |t| t.to_string())
        )),
        None => out.push_str("Bevy's mesh ray cast: no mesh under the cursor\n"),
    }
    out.push_str(&probe.trace);
    out.push('\n');
    match (probe.reference, probe.gpu) {
        (Some(r), Some(g)) => {
            let d = (0..3).map(|c| r[c].abs_diff(g[c])).max().unwrap_or(0);
            out.push_str(&format!(
                "the GPU wrote ({}, {}, {}): difference {d}/255",
                g[0], g[1], g[2]
            ));
        }
        (_, Some(g)) => out.push_str(&format!("the GPU wrote ({}, {}, {})", g[0], g[1], g[2])),
        // Nothing traced (side by side): no pixel is read back either.
        (None, None) if probe.pixel.is_none() => {}
        (_, None) => out.push_str("the GPU's pixel: reading back..."),
    }
    text.0 = out;
}
