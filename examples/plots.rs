//! Pictures to look at, not read: the attenuation curves of a scene's lights
//! and the specular lobe for several shininess exponents, as PNG plots.
//!
//! ```text
//! cargo run --example plots -- [SCENE.phong.ron] [--out DIR]
//! ```
//!
//! Writes `DIR/attenuation.png`: `1 / (kc + kl d + kq d^2)` of every point and
//! spot light of the scene (default `assets/scenes/room.phong.ron`) over the
//! distance `d`, each up to its range if it has one; and
//! `DIR/specular_lobe.png`: `(V.R)^n` against the angle between `V` and `R`
//! for `n` = 1, 4, 16, 64, 256. The values are the reference's own functions
//! (`reference::attenuation_factor`, `reference::clamped_pow`). Default `DIR`:
//! `docs/pictures`. The text uses Bevy's default font (Fira Mono).

use std::{path::PathBuf, process::ExitCode};

use bevy::math::Vec3;
use bevy_phong::{
    reference::{attenuation_factor, clamped_pow},
    scene::{PhongScene, SceneLight},
};
use plotters::{
    prelude::*,
    style::{FontStyle, register_font},
};

const USAGE: &str = "usage: plots [SCENE.phong.ron] [--out DIR]";
const SIZE: (u32, u32) = (800, 450);

/// One curve: its label and points.
struct Curve {
    label: String,
    points: Vec<(f32, f32)>,
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("plots: {message}");
            eprintln!("{USAGE}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let mut scene_path = PathBuf::from("assets/scenes/room.phong.ron");
    let mut out = PathBuf::from("docs/pictures");
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => out = args.next().ok_or("--out needs a folder")?.into(),
            other if !other.starts_with("--") => scene_path = other.into(),
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    let text = std::fs::read_to_string(&scene_path)
        .map_err(|e| format!("{}: {e}", scene_path.display()))?;
    let scene =
        PhongScene::from_ron(&text).map_err(|e| format!("{}: {e}", scene_path.display()))?;
    register_font(
        "sans-serif",
        FontStyle::Normal,
        bevy::text::DEFAULT_FONT_DATA,
    )
    .map_err(|_| "Bevy's default font does not load")?;
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;

    let curves = attenuation_curves(&scene);
    if curves.is_empty() {
        return Err(format!(
            "{} has no point or spot light to plot",
            scene_path.display()
        ));
    }
    let path = out.join("attenuation.png");
    plot(
        &path,
        &format!(
            "Attenuation 1 / (kc + kl d + kq d^2): {}",
            file_name(&scene_path)
        ),
        ("distance d", "attenuation"),
        &curves,
    )?;
    println!("plots: wrote {}", path.display());

    let path = out.join("specular_lobe.png");
    plot(
        &path,
        "The specular lobe (V.R)^n = cos^n(angle between V and R)",
        ("angle between V and R, degrees", "(V.R)^n"),
        &specular_lobes(),
    )?;
    println!("plots: wrote {}", path.display());
    Ok(())
}

fn file_name(path: &std::path::Path) -> String {
    path.file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
}

/// `1 / (kc + kl d + kq d^2)` of each point and spot light, for `d` from 0 to
/// 10 (or to its range).
fn attenuation_curves(scene: &PhongScene) -> Vec<Curve> {
    let mut curves = Vec::new();
    for (i, light) in scene.lights.iter().enumerate() {
        let (kind, attenuation, range) = match light {
            SceneLight::Point(l) => ("point", l.light.attenuation, l.light.range),
            SceneLight::Spot(l) => ("spot", l.light.attenuation, l.light.range),
            SceneLight::Directional(_) => continue,
        };
        let end = range.unwrap_or(10.0).clamp(0.1, 10.0);
        let [kc, kl, kq]: [f32; 3] = attenuation.into();
        let points = (0..=400)
            .map(|k| {
                let d = end * k as f32 / 400.0;
                (d, attenuation_factor(Vec3::new(kc, kl, kq), d))
            })
            .collect();
        curves.push(Curve {
            label: format!("light {i} ({kind}): kc {kc}, kl {kl}, kq {kq}"),
            points,
        });
    }
    curves
}

/// `cos^n` of the angle from -90 to 90 degrees, for several `n`.
fn specular_lobes() -> Vec<Curve> {
    [1.0, 4.0, 16.0, 64.0, 256.0]
        .into_iter()
        .map(|n: f32| Curve {
            label: format!("n = {n}"),
            points: (-180..=180)
                .map(|k| {
                    let degrees = k as f32 / 2.0;
                    (degrees, clamped_pow(degrees.to_radians().cos(), n))
                })
                .collect(),
        })
        .collect()
}

/// Draws `curves` into a PNG at `path`.
fn plot(
    path: &std::path::Path,
    title: &str,
    (x_label, y_label): (&str, &str),
    curves: &[Curve],
) -> Result<(), String> {
    let (w, h) = SIZE;
    let mut buffer = vec![0u8; (w * h * 3) as usize];
    let all = curves.iter().flat_map(|c| c.points.iter());
    let (x_min, x_max) = all
        .clone()
        .fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let y_max = all.fold(0.0f32, |m, p| m.max(p.1)).max(1e-3) * 1.05;
    {
        let root = BitMapBackend::with_buffer(&mut buffer, SIZE).into_drawing_area();
        let error = |e: &dyn std::fmt::Display| format!("drawing {}: {e}", path.display());
        root.fill(&WHITE).map_err(|e| error(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(x_min..x_max, 0f32..y_max)
            .map_err(|e| error(&e))?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| error(&e))?;
        for (i, curve) in curves.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    curve.points.iter().copied(),
                    color.stroke_width(2),
                ))
                .map_err(|e| error(&e))?
                .label(curve.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| error(&e))?;
        root.present().map_err(|e| error(&e))?;
    }
    image::save_buffer(path, &buffer, w, h, image::ColorType::Rgb8)
        .map_err(|e| format!("{}: {e}", path.display()))
}
