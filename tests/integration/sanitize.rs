//! Bad input: each case becomes its documented fallback, with a problem
//! reported, and nothing downstream is NaN.

use bevy::prelude::*;
use bevy_phong::{
    PhongColorSpace, PhongDirectionalLight, PhongMaterial, PhongPointLight, PhongSpotLight,
    prelude::Attenuation,
    reference::sanitize::Sanitizer,
    reference::{self, LightKind, SpecularModel},
};

const SPACE: PhongColorSpace = PhongColorSpace::Linear;

fn at(position: Vec3) -> GlobalTransform {
    GlobalTransform::from(Transform::from_translation(position))
}

#[test]
fn bad_colour_channels_become_zero() {
    let mut s = Sanitizer::new();
    let c = s.color("c", Vec3::new(f32::NAN, -1.0, f32::INFINITY));
    assert_eq!(c, Vec3::ZERO);
    assert_eq!(s.problems().len(), 1);
    let mut s = Sanitizer::new();
    assert_eq!(
        s.color("c", Vec3::new(0.5, 2.0, 0.0)),
        Vec3::new(0.5, 2.0, 0.0)
    );
    assert!(
        s.is_clean(),
        "values above 1 are allowed: {:?}",
        s.problems()
    );
}

#[test]
fn bad_intensity_switches_the_light_off() {
    for intensity in [f32::NAN, -2.0, f32::INFINITY] {
        let light = PhongPointLight {
            intensity,
            ..default()
        };
        let mut s = Sanitizer::new();
        let l = light.to_reference(&at(Vec3::Y), SPACE, &mut s).unwrap();
        assert_eq!(
            (l.ambient, l.diffuse, l.specular),
            (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO)
        );
        assert!(!s.is_clean());
    }
}

#[test]
fn bad_light_colours_become_zero() {
    let light = PhongSpotLight {
        color: Color::linear_rgb(f32::NAN, 0.5, 1.0),
        specular_color: Some(Color::linear_rgb(-1.0, 0.25, 0.0)),
        ..default()
    };
    let mut s = Sanitizer::new();
    let l = light.to_reference(&at(Vec3::Y), SPACE, &mut s).unwrap();
    assert_eq!(l.diffuse, Vec3::new(0.0, 0.5, 1.0));
    assert_eq!(l.specular, Vec3::new(0.0, 0.25, 0.0));
    assert_eq!(s.problems().len(), 2, "{:?}", s.problems());
}

#[test]
fn negative_or_nan_attenuation_factors_become_zero() {
    let light = PhongPointLight {
        attenuation: Attenuation::new(1.0, -0.5, f32::NAN),
        ..default()
    };
    let mut s = Sanitizer::new();
    let l = light.to_reference(&at(Vec3::Y), SPACE, &mut s).unwrap();
    assert_eq!(l.attenuation, Vec3::new(1.0, 0.0, 0.0));
    assert_eq!(s.problems().len(), 2, "{:?}", s.problems());
}

#[test]
fn all_zero_attenuation_becomes_no_attenuation() {
    let light = PhongSpotLight {
        attenuation: Attenuation::new(0.0, 0.0, 0.0),
        ..default()
    };
    let mut s = Sanitizer::new();
    let l = light.to_reference(&at(Vec3::Y), SPACE, &mut s).unwrap();
    assert_eq!(l.attenuation, Vec3::new(1.0, 0.0, 0.0));
    assert_eq!(s.problems().len(), 1);
}

#[test]
fn bad_shininess_becomes_the_default() {
    for shininess in [-1.0, f32::NAN, f32::INFINITY] {
        let m = PhongMaterial {
            shininess,
            ..default()
        };
        let mut s = Sanitizer::new();
        assert_eq!(m.to_reference(SPACE, &mut s).shininess, 32.0);
        assert_eq!(s.problems().len(), 1);
    }
    let mut s = Sanitizer::new();
    let m = PhongMaterial {
        shininess: 0.0,
        ..default()
    };
    assert_eq!(m.to_reference(SPACE, &mut s).shininess, 0.0);
    assert!(s.is_clean());
}

#[test]
fn a_bad_back_material_becomes_the_defaults_naming_the_back() {
    // A NaN shininess and a negative colour index of the back: the
    // defaults (32; index 0 for a_m), each problem naming the back's field;
    // no back indices: the front's.
    let back = bevy_phong::PhongBackMaterial {
        shininess: f32::NAN,
        color_indices: Some(bevy_phong::reference::color_index::ColorIndices::new(
            -4.0, 5.0, 6.0,
        )),
        ..default()
    };
    let mut s = Sanitizer::new();
    let r = back.to_reference(SPACE, SpecularModel::Blinn, &mut s);
    assert_eq!(r.shininess, 32.0);
    assert_eq!(r.specular_model, SpecularModel::Blinn);
    let front = bevy_phong::reference::color_index::ColorIndices::new(1.0, 2.0, 3.0);
    let indices = back.sanitized_color_indices(front, &mut s);
    assert_eq!(
        (indices.ambient, indices.diffuse, indices.specular),
        (0.0, 5.0, 6.0)
    );
    assert_eq!(s.problems().len(), 2, "{:?}", s.problems());
    assert!(
        s.problems().iter().all(|p| p.contains("back.")),
        "{:?}",
        s.problems()
    );
    let mut s = Sanitizer::new();
    let none = bevy_phong::PhongBackMaterial::default();
    assert_eq!(none.sanitized_color_indices(front, &mut s), front);
    assert!(s.is_clean());
}

#[test]
fn bad_material_colours_become_zero() {
    let m = PhongMaterial {
        diffuse: Color::linear_rgb(f32::NAN, 0.5, 0.5),
        emissive: Color::linear_rgb(0.1, f32::NEG_INFINITY, 0.0),
        ..default()
    };
    let mut s = Sanitizer::new();
    let r = m.to_reference(SPACE, &mut s);
    assert_eq!(r.diffuse, Vec3::new(0.0, 0.5, 0.5));
    assert_eq!(r.emissive, Vec3::new(0.1, 0.0, 0.0));
    assert_eq!(s.problems().len(), 2);
}

#[test]
fn spot_cutoff_outside_range_becomes_90_degrees() {
    for angle in [0.0, -0.3, 2.0, f32::NAN, f32::INFINITY] {
        let light = PhongSpotLight {
            cutoff_angle: angle,
            ..default()
        };
        let mut s = Sanitizer::new();
        let l = light.to_reference(&at(Vec3::Y), SPACE, &mut s).unwrap();
        assert_eq!(l.spot_cos_cutoff, 0.0, "angle {angle}");
        assert_eq!(s.problems().len(), 1, "angle {angle}");
    }
    // 90 degrees exactly is valid, and 60 degrees gives cos 60 = 0.5.
    let mut s = Sanitizer::new();
    let l = PhongSpotLight::default()
        .to_reference(&at(Vec3::Y), SPACE, &mut s)
        .unwrap();
    assert_eq!(l.spot_cos_cutoff, 0.0);
    let l = PhongSpotLight {
        cutoff_angle: 60f32.to_radians(),
        ..default()
    }
    .to_reference(&at(Vec3::Y), SPACE, &mut s)
    .unwrap();
    crate::assert_close(l.spot_cos_cutoff, 0.5, 1e-6);
    assert!(s.is_clean());
}

#[test]
fn negative_spot_exponent_becomes_one() {
    let light = PhongSpotLight {
        exponent: -3.0,
        ..default()
    };
    let mut s = Sanitizer::new();
    let l = light.to_reference(&at(Vec3::Y), SPACE, &mut s).unwrap();
    assert_eq!(l.spot_exponent, 1.0);
    assert_eq!(s.problems().len(), 1);
}

#[test]
fn zero_length_direction_points_down() {
    // A zero scale collapses the forward direction to zero length.
    let transform =
        GlobalTransform::from(Transform::from_xyz(0.0, 2.0, 0.0).with_scale(Vec3::ZERO));
    let mut s = Sanitizer::new();
    let l = PhongDirectionalLight::default()
        .to_reference(&transform, SPACE, &mut s)
        .unwrap();
    assert_eq!(l.direction, Vec3::NEG_Y);
    assert_eq!(s.problems().len(), 1);
    let mut s = Sanitizer::new();
    let l = PhongSpotLight::default()
        .to_reference(&transform, SPACE, &mut s)
        .unwrap();
    assert_eq!(l.direction, Vec3::NEG_Y);
    assert_eq!(s.problems().len(), 1);
}

#[test]
fn non_finite_position_leaves_the_light_out() {
    let mut s = Sanitizer::new();
    let light =
        PhongPointLight::default().to_reference(&at(Vec3::new(f32::NAN, 0.0, 0.0)), SPACE, &mut s);
    assert!(light.is_none());
    assert_eq!(s.problems().len(), 1);
}

#[test]
fn sanitized_bad_input_never_shades_to_nan() {
    // Every bad light and material above, together, through the reference.
    let mut s = Sanitizer::new();
    let bad_transform =
        GlobalTransform::from(Transform::from_xyz(0.0, 1.0, 0.0).with_scale(Vec3::ZERO));
    let lights: Vec<reference::Light> = [
        PhongPointLight {
            intensity: f32::NAN,
            attenuation: Attenuation::new(0.0, 0.0, 0.0),
            ..default()
        }
        .to_reference(&at(Vec3::Y), SPACE, &mut s),
        PhongSpotLight {
            exponent: f32::NEG_INFINITY,
            cutoff_angle: f32::NAN,
            attenuation: Attenuation::new(-1.0, f32::NAN, 0.0),
            color: Color::linear_rgb(f32::INFINITY, 1.0, 1.0),
            ..default()
        }
        .to_reference(&bad_transform, SPACE, &mut s),
        PhongDirectionalLight {
            ambient_color: Color::linear_rgb(f32::NAN, f32::NAN, f32::NAN),
            ..default()
        }
        .to_reference(&bad_transform, SPACE, &mut s),
    ]
    .into_iter()
    .flatten()
    .collect();
    assert_eq!(lights.len(), 3);
    assert!(lights.iter().any(|l| l.kind == LightKind::Spot));
    let material = PhongMaterial {
        ambient: Color::linear_rgb(f32::NAN, 0.0, 0.0),
        shininess: -5.0,
        ..default()
    }
    .to_reference(SPACE, &mut s);
    let lighting = reference::Lighting {
        global_ambient: Vec3::splat(0.2),
        two_sided: true,
        toggles: reference::Toggles::ALL_ON,
        ..Default::default()
    };
    for normal in [Vec3::Y, Vec3::NEG_Y, Vec3::ZERO, Vec3::X] {
        for position in [Vec3::ZERO, Vec3::Y, Vec3::new(3.0, -1.0, 2.0)] {
            let point = reference::SurfacePoint {
                position,
                normal,
                front_facing: normal != Vec3::X,
            };
            let c = reference::shade(
                &material,
                &lights,
                &lighting,
                &point,
                Vec3::new(0.0, 5.0, 5.0),
                Vec3::ONE,
            );
            assert!(c.is_finite(), "NaN at {position} {normal}: {c}");
        }
    }
}

#[test]
fn a_bad_range_becomes_no_range() {
    for range in [f32::NAN, 0.0, -1.0, f32::NEG_INFINITY] {
        let light = PhongPointLight {
            range: Some(range),
            ..default()
        };
        let mut s = Sanitizer::new();
        let l = light.to_reference(&at(Vec3::Y), SPACE, &mut s).unwrap();
        assert_eq!(l.range, f32::INFINITY, "range {range}");
        assert_eq!(s.problems().len(), 1, "range {range}: {:?}", s.problems());
    }
    // No range, an infinite one, a positive one: used as they are, silently.
    for (range, expected) in [
        (None, f32::INFINITY),
        (Some(f32::INFINITY), f32::INFINITY),
        (Some(2.5), 2.5),
    ] {
        let light = PhongSpotLight { range, ..default() };
        let mut s = Sanitizer::new();
        let l = light.to_reference(&at(Vec3::Y), SPACE, &mut s).unwrap();
        assert_eq!(l.range, expected);
        assert!(s.is_clean(), "{:?}", s.problems());
    }
}

#[test]
fn attenuation_distance_at_by_hand() {
    // 1 / (1 + 0 d + 3 d^2) = 1/4 at 3 d^2 = 3, d = 1.
    crate::assert_close(Attenuation::new(1.0, 0.0, 3.0).distance_at(0.25), 1.0, 1e-6);
    // No fall-off, or a meaningless fraction: never.
    assert_eq!(Attenuation::NONE.distance_at(0.25), f32::INFINITY);
    assert_eq!(
        Attenuation::new(1.0, 0.0, 3.0).distance_at(0.0),
        f32::INFINITY
    );
    assert_eq!(
        Attenuation::new(1.0, 0.0, 3.0).distance_at(f32::NAN),
        f32::INFINITY
    );
}
