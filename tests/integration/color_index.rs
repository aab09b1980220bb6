//! Colour-index lighting: the GL 1.x formula against values worked out by
//! hand, the palette's rounding and ramps, scene files' palettes, and the
//! GPU against the reference and the CPU renderer.

use bevy::prelude::*;
use bevy_phong::{
    ColorIndexPalette, ColorMode, GREY_RAMP_LEN, PALETTE_CAPACITY, PhongColorSpace, PhongMaterial,
    reference::{
        Light, LightKind, Lighting, SpecularModel, SurfaceMaterial, SurfacePoint, Toggles, Viewer,
        color_index::{
            ColorIndices, IndexSums, color_index, index_sums, luminance, palette_color,
            palette_entry,
        },
    },
    scene::PhongScene,
};

use crate::{assert_close, assert_close3};

const EPS: f32 = 1e-5;

/// A directional light shining towards `-L` with diffuse colour `diffuse`
/// and specular colour `specular`.
fn sun(l: Vec3, diffuse: Vec3, specular: Vec3) -> Light {
    Light {
        kind: LightKind::Directional,
        direction: -l.normalize(),
        diffuse,
        specular,
        ..Default::default()
    }
}

fn blinn(shininess: f32) -> SurfaceMaterial {
    SurfaceMaterial {
        shininess,
        specular_model: SpecularModel::Blinn,
        ..Default::default()
    }
}

fn lighting(toggles: Toggles) -> Lighting {
    Lighting {
        toggles,
        ..Default::default()
    }
}

/// The origin, facing +Z.
fn facing_z() -> SurfacePoint {
    SurfacePoint {
        position: Vec3::ZERO,
        normal: Vec3::Z,
        front_facing: true,
    }
}

/// The viewer at infinity along +Z: V = (0, 0, 1) everywhere.
const FROM_Z: Viewer = Viewer::Towards(Vec3::Z);

#[test]
fn luminance_weighs_red_green_and_blue_as_opengl() {
    // 0.30 * 1 + 0.59 * 0.5 + 0.11 * 0 = 0.595
    assert_close(luminance(Vec3::new(1.0, 0.5, 0.0)), 0.595, EPS);
    assert_close(luminance(Vec3::ONE), 1.0, EPS);
    assert_close(luminance(Vec3::Z), 0.11, EPS);
}

#[test]
fn the_lit_index_is_the_gl_formula() {
    // L = (0, 0.6, 0.8): N.L = 0.8. Diffuse colour (1, 0.5, 0), luminance
    // 0.595: d = 0.8 * 0.595 = 0.476. Specular colour white (luminance 1),
    // Blinn with n = 2 and V = (0, 0, 1): H = (0, 0.6, 1.8) / sqrt(3.6),
    // N.H = 1.8 / sqrt(3.6), (N.H)^2 = 3.24 / 3.6 = 0.9 = s = s'.
    let light = sun(
        Vec3::new(0.0, 0.6, 0.8),
        Vec3::new(1.0, 0.5, 0.0),
        Vec3::ONE,
    );
    let sums = index_sums(
        &blinn(2.0),
        &[light],
        &lighting(Toggles::ALL_ON),
        &facing_z(),
        FROM_Z,
    );
    assert_close(sums.diffuse, 0.476, EPS);
    assert_close(sums.specular, 0.9, EPS);
    // The OpenGL programming guide's indices (16, 47, 79):
    // c = 16 + 0.476 (1 - 0.9) (47 - 16) + 0.9 (79 - 16)
    //   = 16 + 1.4756 + 56.7 = 74.1756, entry 74.
    let indices = ColorIndices::new(16.0, 47.0, 79.0);
    let index_with = |toggles: Toggles| {
        color_index(
            &blinn(2.0),
            indices,
            &[light],
            &lighting(toggles),
            &facing_z(),
            FROM_Z,
        )
    };
    let c = index_with(Toggles::ALL_ON);
    assert_close(c, 74.1756, 1e-4);
    assert_eq!(palette_entry(c, 256), 74);
    // With the specular term off: s = 0, c = 16 + 0.476 * 31 = 30.756.
    let c = index_with(Toggles {
        specular: false,
        ..Toggles::ALL_ON
    });
    assert_close(c, 30.756, 1e-4);
    // With the diffuse term off: d = 0, c = 16 + 56.7 = 72.7.
    let c = index_with(Toggles {
        diffuse: false,
        ..Toggles::ALL_ON
    });
    assert_close(c, 72.7, 1e-4);
    // With directional lights switched off there is no light: c = a_m.
    let c = index_with(Toggles {
        directional: false,
        ..Toggles::ALL_ON
    });
    assert_close(c, 16.0, EPS);
}

#[test]
fn the_textbook_specular_model_and_attenuation_count_too() {
    // A point light 2 units above the origin, kc = 0, kq = 0.25: attenuation
    // 1 / (0.25 * 4) = 1; L = N = (0, 0, 1), N.L = 1. Diffuse colour
    // (0, 0, 1), luminance 0.11: d = 0.11. Phong (V.R)^n with V = R = N:
    // 1; specular colour (0.5, 0.5, 0.5), luminance 0.5: s = 0.5.
    let light = Light {
        kind: LightKind::Point,
        position: Vec3::new(0.0, 0.0, 2.0),
        diffuse: Vec3::Z,
        specular: Vec3::splat(0.5),
        attenuation: Vec3::new(0.0, 0.0, 0.25),
        ..Default::default()
    };
    let phong = SurfaceMaterial {
        shininess: 10.0,
        ..Default::default()
    };
    let sums = index_sums(
        &phong,
        &[light],
        &lighting(Toggles::ALL_ON),
        &facing_z(),
        FROM_Z,
    );
    assert_close(sums.diffuse, 0.11, EPS);
    assert_close(sums.specular, 0.5, EPS);
    // Indices (0, 100, 200): c = 0 + 0.11 * 0.5 * 100 + 0.5 * 200 = 105.5.
    let c = ColorIndices::new(0.0, 100.0, 200.0).lit_index(sums);
    assert_close(c, 105.5, 1e-4);
    // Rounded to the nearest entry: floor(105.5 + 0.5) = 106.
    assert_eq!(palette_entry(c, 256), 106);
}

#[test]
fn the_index_is_clamped_to_the_highlight_and_s_to_one() {
    // s = 1.8 is taken as s' = 1: c = a_m + (s_m - a_m) = s_m whatever d is.
    let indices = ColorIndices::new(16.0, 47.0, 79.0);
    let c = indices.lit_index(IndexSums {
        diffuse: 0.7,
        specular: 1.8,
    });
    assert_close(c, 79.0, EPS);
    // d = 2 (two full lights) with no highlight: 16 + 2 * 31 = 78, below 79.
    let c = indices.lit_index(IndexSums {
        diffuse: 2.0,
        specular: 0.0,
    });
    assert_close(c, 78.0, EPS);
    // d = 3: 16 + 93 = 109, clamped to s_m = 79.
    let c = indices.lit_index(IndexSums {
        diffuse: 3.0,
        specular: 0.0,
    });
    assert_close(c, 79.0, EPS);
}

#[test]
fn an_index_selects_its_nearest_palette_entry() {
    assert_eq!(palette_entry(2.5, 10), 3);
    assert_eq!(palette_entry(2.499, 10), 2);
    assert_eq!(palette_entry(0.0, 10), 0);
    assert_eq!(palette_entry(-3.0, 10), 0);
    assert_eq!(palette_entry(9.6, 10), 9);
    assert_eq!(palette_entry(1.0e30, 10), 9);
    assert_eq!(palette_entry(f32::NAN, 10), 0);
    assert_eq!(palette_entry(f32::INFINITY, 10), 9);
    assert_eq!(palette_entry(5.0, 0), 0);
    let palette = [Vec3::ZERO, Vec3::X, Vec3::Y];
    assert_eq!(palette_color(&palette, 1.4), Vec3::X);
    assert_eq!(palette_color(&palette, 7.0), Vec3::Y);
    assert_eq!(palette_color(&[], 1.0), Vec3::ZERO);
}

#[test]
fn the_default_palette_is_a_grey_ramp_and_the_default_indices_fit_it() {
    let palette = ColorIndexPalette::default();
    assert_eq!(palette.colors.len(), GREY_RAMP_LEN);
    // Entry 51 is the sRGB grey 51/255 = 0.2.
    let working = palette.working_colors(PhongColorSpace::Display, &mut Default::default());
    assert_close3(working[51], Vec3::splat(0.2), 1e-6);
    assert_close3(working[255], Vec3::ONE, 1e-6);
    assert_eq!(
        PhongMaterial::default().color_indices,
        ColorIndices::new(0.0, 204.0, 255.0)
    );
}

#[test]
fn a_ramp_runs_from_unlit_through_lit_to_the_highlight() {
    let mut palette = ColorIndexPalette::empty();
    palette.colors.push(Color::WHITE);
    // Two steps each, linear: entries 1..=5 are black, half red, red,
    // (1, 0.5, 0.5), white; the indices are (1, 3, 5).
    let indices = palette
        .push_ramp(
            [
                Color::LinearRgba(LinearRgba::BLACK),
                Color::LinearRgba(LinearRgba::RED),
                Color::LinearRgba(LinearRgba::WHITE),
            ],
            [2, 2],
            PhongColorSpace::Linear,
        )
        .expect("room for 5 entries");
    assert_eq!(indices, ColorIndices::new(1.0, 3.0, 5.0));
    let linear = palette.working_colors(PhongColorSpace::Linear, &mut Default::default());
    let expected = [
        Vec3::ONE,
        Vec3::ZERO,
        Vec3::new(0.5, 0.0, 0.0),
        Vec3::X,
        Vec3::new(1.0, 0.5, 0.5),
        Vec3::ONE,
    ];
    assert_eq!(linear.len(), expected.len());
    for (seen, want) in linear.iter().zip(expected) {
        assert_close3(*seen, want, 1e-6);
    }
    // No step, or no room: nothing is added.
    assert_eq!(
        palette.push_ramp([Color::BLACK; 3], [0, 2], PhongColorSpace::Linear),
        None
    );
    let mut full = ColorIndexPalette {
        colors: vec![Color::BLACK; PALETTE_CAPACITY - 2],
    };
    assert_eq!(
        full.push_ramp([Color::BLACK; 3], [1, 1], PhongColorSpace::Linear),
        None
    );
    assert_eq!(full.colors.len(), PALETTE_CAPACITY - 2);
}

#[test]
fn a_material_ramp_follows_what_rgba_mode_shows() {
    // In display values: K_A = 0.5 under I_AL = 0.2 gives 0.1 unlit; plus
    // K_D = 0.4, 0.5; plus K_S = 0.3, 0.8. One step each: 0.1, 0.5, 0.8.
    let material = PhongMaterial {
        ambient: Color::srgb(0.5, 0.5, 0.5),
        diffuse: Color::srgb(0.4, 0.4, 0.4),
        specular: Color::srgb(0.3, 0.3, 0.3),
        ..default()
    };
    let mut palette = ColorIndexPalette::empty();
    let indices = palette
        .push_material_ramp(
            &material,
            Color::srgb(0.2, 0.2, 0.2),
            [1, 1],
            PhongColorSpace::Display,
        )
        .unwrap();
    assert_eq!(indices, ColorIndices::new(0.0, 1.0, 2.0));
    let display = palette.working_colors(PhongColorSpace::Display, &mut Default::default());
    for (seen, want) in display.iter().zip([0.1, 0.5, 0.8]) {
        assert_close3(*seen, Vec3::splat(want), 1e-6);
    }
    // A bright material: 0.1 + 0.9 + 0.5 is clamped to 1.
    let bright = PhongMaterial {
        diffuse: Color::srgb(0.9, 0.9, 0.9),
        ..material.clone()
    };
    let mut palette = ColorIndexPalette::empty();
    palette.push_material_ramp(
        &bright,
        Color::srgb(0.2, 0.2, 0.2),
        [1, 1],
        PhongColorSpace::Display,
    );
    let display = palette.working_colors(PhongColorSpace::Display, &mut Default::default());
    assert_close3(display[2], Vec3::ONE, 1e-6);
    // Emission lifts the whole ramp: I_E = 0.25 makes it 0.35, 0.75, 1.
    let glowing = PhongMaterial {
        emissive: Color::srgb(0.25, 0.25, 0.25),
        ..material
    };
    let mut palette = ColorIndexPalette::empty();
    palette.push_material_ramp(
        &glowing,
        Color::srgb(0.2, 0.2, 0.2),
        [1, 1],
        PhongColorSpace::Display,
    );
    let display = palette.working_colors(PhongColorSpace::Display, &mut Default::default());
    for (seen, want) in display.iter().zip([0.35, 0.75, 1.0]) {
        assert_close3(*seen, Vec3::splat(want), 1e-6);
    }
}

#[test]
fn bad_palette_entries_are_drawn_black_and_reported() {
    let palette = ColorIndexPalette {
        colors: vec![Color::srgb(f32::NAN, 0.5, 0.5), Color::WHITE],
    };
    let mut s = bevy_phong::reference::sanitize::Sanitizer::new();
    let working = palette.working_colors(PhongColorSpace::Display, &mut s);
    assert_close3(working[0], Vec3::new(0.0, 0.5, 0.5), 1e-6);
    assert!(!s.is_clean());
    // A material's indices that are not finite numbers >= 0 fall back to the
    // defaults, each with a problem reported.
    let material = PhongMaterial {
        color_indices: ColorIndices::new(f32::NAN, -1.0, f32::INFINITY),
        ..default()
    };
    let mut s = bevy_phong::reference::sanitize::Sanitizer::new();
    assert_eq!(
        material.sanitized_color_indices(&mut s),
        ColorIndices::default()
    );
    assert_eq!(s.problems().len(), 3);
}

#[test]
fn a_scene_file_gives_ramps_to_materials_without_indices() {
    let scene = PhongScene::from_ron(
        r#"(
            lighting: (ambient: (0.2, 0.2, 0.2), color_space: Display),
            shading: (color_mode: Index),
            materials: {
                "a": (ambient: (0.5, 0.5, 0.5), diffuse: (0.4, 0.4, 0.4), specular: (0.3, 0.3, 0.3)),
                "b": (color_indices: Some(ambient: 1, diffuse: 2, specular: 3)),
                "c": (),
            },
        )"#,
    )
    .expect("a valid scene");
    assert_eq!(scene.shading.color_mode, ColorMode::Index);
    let (palette, ramps) = scene.palette();
    // The grey ramp (256 entries), then 49-entry ramps for "a" and "c" in
    // name order: a at 256, 288, 304; c at 305, 337, 353.
    assert_eq!(palette.colors.len(), 256 + 2 * 49);
    assert_eq!(ramps["a"], ColorIndices::new(256.0, 288.0, 304.0));
    assert_eq!(ramps["c"], ColorIndices::new(305.0, 337.0, 353.0));
    assert!(!ramps.contains_key("b"));
    // a's ramp: 0.1 unlit, 0.5 lit (entry 288), 0.8 highlight (304).
    let display = palette.working_colors(PhongColorSpace::Display, &mut Default::default());
    assert_close3(display[256], Vec3::splat(0.1), 1e-6);
    assert_close3(display[288], Vec3::splat(0.5), 1e-6);
    assert_close3(display[304], Vec3::splat(0.8), 1e-6);
    // Half way along the diffuse part: 0.1 + 16/32 * 0.4 = 0.3.
    assert_close3(display[272], Vec3::splat(0.3), 1e-6);

    // The file's own palette replaces the grey ramp.
    let scene = PhongScene::from_ron(
        r#"(palette: Some([(1, 0, 0), (0, 1, 0)]), materials: {"b": (color_indices: Some(ambient: 0, diffuse: 1, specular: 1))})"#,
    )
    .unwrap();
    let (palette, ramps) = scene.palette();
    assert_eq!(palette.colors.len(), 2);
    assert!(ramps.is_empty());
    // Too long a palette is refused.
    let long = format!(
        "(palette: Some([{}]))",
        "(0, 0, 0),".repeat(PALETTE_CAPACITY + 1)
    );
    let error = PhongScene::from_ron(&long).unwrap_err().to_string();
    // 4096 + 1 entries; 4092 + 1 in the uniform buffer of `uniform_buffers`.
    let entries = if bevy_phong::render::UNIFORM_BUFFERS {
        4093
    } else {
        4097
    };
    assert!(
        error.contains(&format!("palette has {entries} entries")),
        "{error}"
    );
}

#[test]
fn the_rooms_colour_index_picture_has_every_ramp_and_is_the_cpu_renderers() {
    // The room's 28 materials each get a ramp of 49 entries after the 256
    // greys: 256 + 28 * 49 = 1628 entries, which fit both paths' palettes
    // (4096 floats; the uniform path's, WebGL2's, 4092 packed entries). In
    // colour-index mode the GPU draws what the CPU renderer draws: with
    // `uniform_buffers` (CI runs this module so), the web page's palette.
    let mut scene =
        PhongScene::from_ron(include_str!("../../assets/scenes/room.phong.ron")).unwrap();
    let (palette, ramps) = scene.palette();
    assert_eq!(scene.materials.len(), 28);
    assert_eq!(ramps.len(), 28, "every material has its ramp");
    assert_eq!(palette.colors.len(), 256 + 28 * 49);
    assert!(palette.colors.len() <= PALETTE_CAPACITY);
    scene.shading.color_mode = ColorMode::Index;
    // Without shadows: their edges are `shadows.rs`'s.
    scene.toggles.shadows = false;
    let Some(mut r) = crate::parity::renderer_of_size(320, 180) else {
        return;
    };
    let (gpu, cpu) = crate::raster::both_of(&mut r, &scene, 320, 180);
    crate::common::assert_gpu_matches_cpu(&gpu, &cpu, "color_index", "room_index");
}
