//! The CPU reference against values worked out by hand.

use bevy::{color::Srgba, math::Vec3};
use bevy_phong::reference::*;

use crate::{assert_close, assert_close3};

const EPS: f32 = 1e-6;

fn only(terms: &[&str]) -> Toggles {
    let mut t = Toggles::ALL_ON;
    t.ambient = terms.contains(&"ambient");
    t.diffuse = terms.contains(&"diffuse");
    t.specular = terms.contains(&"specular");
    t.emissive = terms.contains(&"emissive");
    t
}

fn lighting(toggles: Toggles) -> Lighting {
    Lighting {
        global_ambient: Vec3::ZERO,
        two_sided: false,
        toggles,
        ..Default::default()
    }
}

/// K_A = K_D = K_S = 1, n = 1, no emission (also used by `shading`).
pub(crate) fn white_material() -> SurfaceMaterial {
    SurfaceMaterial {
        ambient: Vec3::ONE,
        diffuse: Vec3::ONE,
        specular: Vec3::ONE,
        emissive: Vec3::ZERO,
        shininess: 1.0,
        specular_model: SpecularModel::Phong,
    }
}

fn up_facing_origin() -> SurfacePoint {
    SurfacePoint {
        position: Vec3::ZERO,
        normal: Vec3::Y,
        front_facing: true,
    }
}

fn directional(direction: Vec3, intensity: f32) -> Light {
    Light {
        kind: LightKind::Directional,
        direction: direction.normalize(),
        diffuse: Vec3::splat(intensity),
        specular: Vec3::splat(intensity),
        ..Default::default()
    }
}

fn point(position: Vec3, intensity: f32, attenuation: Vec3) -> Light {
    Light {
        kind: LightKind::Point,
        position,
        diffuse: Vec3::splat(intensity),
        specular: Vec3::splat(intensity),
        attenuation,
        ..Default::default()
    }
}

fn spot(position: Vec3, direction: Vec3, exponent: f32, cutoff_degrees: f32) -> Light {
    Light {
        kind: LightKind::Spot,
        position,
        direction: direction.normalize(),
        spot_exponent: exponent,
        spot_cos_cutoff: if cutoff_degrees == 90.0 {
            0.0
        } else {
            cutoff_degrees.to_radians().cos()
        },
        ..Default::default()
    }
}

fn diffuse_only(material: &SurfaceMaterial, light: Light, point: &SurfacePoint) -> Vec3 {
    shade(
        material,
        &[light],
        &lighting(only(&["diffuse"])),
        point,
        Vec3::new(0.0, 10.0, 0.0),
        Vec3::ONE,
    )
}

#[test]
fn directional_diffuse_head_on() {
    // N = L = +Y, N.L = 1; K_D * 1 * I_L = (0.5, 0.25, 1.0) * 0.8 = (0.4, 0.2, 0.8).
    let material = SurfaceMaterial {
        diffuse: Vec3::new(0.5, 0.25, 1.0),
        ..white_material()
    };
    let c = diffuse_only(
        &material,
        directional(Vec3::NEG_Y, 0.8),
        &up_facing_origin(),
    );
    assert_close3(c, Vec3::new(0.4, 0.2, 0.8), EPS);
}

#[test]
fn directional_diffuse_at_45_degrees() {
    // L = (0, 1, 1)/sqrt 2, N.L = 1/sqrt 2 = 0.70710678.
    let c = diffuse_only(
        &white_material(),
        directional(Vec3::new(0.0, -1.0, -1.0), 1.0),
        &up_facing_origin(),
    );
    // 1/sqrt 2 = 0.70710678 (std's FRAC_1_SQRT_2).
    assert_close3(c, Vec3::splat(core::f32::consts::FRAC_1_SQRT_2), EPS);
}

#[test]
fn directional_light_is_not_attenuated() {
    // The attenuation factors of a directional light are ignored: I_L = I0.
    let mut light = directional(Vec3::NEG_Y, 0.6);
    light.attenuation = Vec3::new(5.0, 5.0, 5.0);
    let c = diffuse_only(&white_material(), light, &up_facing_origin());
    assert_close3(c, Vec3::splat(0.6), EPS);
}

#[test]
fn point_light_attenuation_near() {
    // d = 3, kc + kl d + kq d^2 = 1 + 0.5*3 + 0.25*9 = 4.75; N.L = 1; 1/4.75 = 0.21052632.
    let light = point(Vec3::new(0.0, 3.0, 0.0), 1.0, Vec3::new(1.0, 0.5, 0.25));
    let c = diffuse_only(&white_material(), light, &up_facing_origin());
    assert_close3(c, Vec3::splat(0.210_526_32), EPS);
}

#[test]
fn point_light_attenuation_far_and_oblique() {
    // Light at (0,3,0), point at (4,0,0): d = 5, L = (-4,3,0)/5, N.L = 0.6;
    // denominator 1 + 0 + 0.04*25 = 2; 0.6 / 2 = 0.3.
    let light = point(Vec3::new(0.0, 3.0, 0.0), 1.0, Vec3::new(1.0, 0.0, 0.04));
    let p = SurfacePoint {
        position: Vec3::new(4.0, 0.0, 0.0),
        ..up_facing_origin()
    };
    assert_close3(
        diffuse_only(&white_material(), light, &p),
        Vec3::splat(0.3),
        EPS,
    );
}

#[test]
fn point_light_with_only_quadratic_attenuation() {
    // kq = 1 only, d = 2: 1/4 = 0.25.
    let light = point(Vec3::new(0.0, 2.0, 0.0), 1.0, Vec3::new(0.0, 0.0, 1.0));
    let c = diffuse_only(&white_material(), light, &up_facing_origin());
    assert_close3(c, Vec3::splat(0.25), EPS);
}

#[test]
fn spot_light_course_default_cone() {
    // Light at (0,4,0) pointing down, point at (3,0,0): L' = (3,-4,0)/5,
    // D.L' = 0.8; L = (-3,4,0)/5, N.L = 0.8; exponent 1: 0.8 * 0.8 = 0.64.
    let light = spot(Vec3::new(0.0, 4.0, 0.0), Vec3::NEG_Y, 1.0, 90.0);
    let p = SurfacePoint {
        position: Vec3::new(3.0, 0.0, 0.0),
        ..up_facing_origin()
    };
    assert_close3(
        diffuse_only(&white_material(), light, &p),
        Vec3::splat(0.64),
        EPS,
    );
}

#[test]
fn spot_light_exponent() {
    // As above with e = 2: 0.8^2 * 0.8 = 0.512.
    let light = spot(Vec3::new(0.0, 4.0, 0.0), Vec3::NEG_Y, 2.0, 90.0);
    let p = SurfacePoint {
        position: Vec3::new(3.0, 0.0, 0.0),
        ..up_facing_origin()
    };
    assert_close3(
        diffuse_only(&white_material(), light, &p),
        Vec3::splat(0.512),
        EPS,
    );
}

#[test]
fn spot_light_cone_edge() {
    // The point sits at acos(0.8) = 36.87 degrees off the spot axis.
    // Cut-off 40 degrees: inside, 0.64 as above. Cut-off 35 degrees: outside, 0.
    let p = SurfacePoint {
        position: Vec3::new(3.0, 0.0, 0.0),
        ..up_facing_origin()
    };
    let inside = spot(Vec3::new(0.0, 4.0, 0.0), Vec3::NEG_Y, 1.0, 40.0);
    let outside = spot(Vec3::new(0.0, 4.0, 0.0), Vec3::NEG_Y, 1.0, 35.0);
    assert_close3(
        diffuse_only(&white_material(), inside, &p),
        Vec3::splat(0.64),
        EPS,
    );
    assert_close3(
        diffuse_only(&white_material(), outside, &p),
        Vec3::ZERO,
        0.0,
    );
}

#[test]
fn spot_light_gives_nothing_behind_or_beside_it() {
    // Beside: D.L' = 0, 0^1 = 0. Behind (point above the light): D.L' < 0, clamped.
    let light = spot(Vec3::new(0.0, 4.0, 0.0), Vec3::NEG_Y, 1.0, 90.0);
    for position in [Vec3::new(5.0, 4.0, 0.0), Vec3::new(1.0, 6.0, 0.0)] {
        let p = SurfacePoint {
            position,
            ..up_facing_origin()
        };
        assert_eq!(diffuse_only(&white_material(), light, &p), Vec3::ZERO);
    }
}

#[test]
fn a_spot_of_180_degrees_lights_every_way_as_a_point_light() {
    use bevy::prelude::{GlobalTransform, Transform};
    use bevy_phong::{PhongColorSpace, PhongSpotLight, reference::sanitize::Sanitizer};
    // OpenGL's GL_SPOT_CUTOFF 180: not a spot. 180 degrees in radians as f32
    // rounds it is accepted without a warning, the exponent ignored.
    let mut s = Sanitizer::new();
    assert_eq!(
        s.spot_cos_cutoff("c", 180f32.to_radians()),
        NOT_A_SPOT_COS_CUTOFF
    );
    assert_eq!(
        s.spot_cos_cutoff("c", core::f32::consts::PI),
        NOT_A_SPOT_COS_CUTOFF
    );
    assert!(s.is_clean(), "{:?}", s.problems());
    // Between 90 and 180 degrees: 90, with a warning.
    assert_eq!(s.spot_cos_cutoff("c", 120f32.to_radians()), 0.0);
    assert_eq!(s.problems().len(), 1);
    // A spot pointing up, 2 above a floor point, kc = 1, kq = 0.25: with a
    // cut-off of 180 degrees the point below it (D.L' = -1) is lit as by a
    // point light: N.L = 1, 1 / (1 + 0.25 * 4) = 0.5 (the exponent 10 would
    // give 0 inside any cone).
    let spot = PhongSpotLight {
        attenuation: bevy_phong::Attenuation::new(1.0, 0.0, 0.25),
        exponent: 10.0,
        cutoff_angle: 180f32.to_radians(),
        ..Default::default()
    };
    let at = GlobalTransform::from(Transform::from_xyz(0.0, 2.0, 0.0).looking_to(Vec3::Y, Vec3::X));
    let mut s = Sanitizer::new();
    let light = spot
        .to_reference(&at, PhongColorSpace::Linear, &mut s)
        .expect("a light");
    assert!(s.is_clean(), "{:?}", s.problems());
    assert_eq!(
        (light.spot_exponent, light.spot_cos_cutoff),
        (0.0, NOT_A_SPOT_COS_CUTOFF)
    );
    let below = up_facing_origin();
    assert_close3(
        diffuse_only(&white_material(), light, &below),
        Vec3::splat(0.5),
        EPS,
    );
    let point = spot
        .as_point_light()
        .to_reference(&at, PhongColorSpace::Linear, &mut s)
        .expect("a light");
    assert_eq!(
        diffuse_only(&white_material(), light, &below),
        diffuse_only(&white_material(), point, &below)
    );
}

#[test]
fn spot_light_attenuation() {
    // Straight below at d = 2: D.L' = 1; denominator 1 + 0.5*2 = 2; N.L = 1: 0.5.
    let mut light = spot(Vec3::new(0.0, 2.0, 0.0), Vec3::NEG_Y, 3.0, 20.0);
    light.attenuation = Vec3::new(1.0, 0.5, 0.0);
    assert_close3(
        diffuse_only(&white_material(), light, &up_facing_origin()),
        Vec3::splat(0.5),
        EPS,
    );
}

#[test]
fn specular_phong_vs_blinn() {
    // L = (1,1,0)/sqrt 2, N = +Y, V = +Y (eye straight above).
    // Phong: R = 2(N.L)N - L = (-1,1,0)/sqrt 2, V.R = cos 45 = 0.70710678, n = 2: 0.5.
    // Blinn: H = normalize(L + V) is 22.5 degrees off N: N.H = cos 22.5,
    // n = 2: cos^2 22.5 = (1 + cos 45)/2 = 0.85355339.
    let light = directional(Vec3::new(-1.0, -1.0, 0.0), 1.0);
    let eye = Vec3::new(0.0, 10.0, 0.0);
    let mut material = SurfaceMaterial {
        shininess: 2.0,
        ..white_material()
    };
    let spec = |m: &SurfaceMaterial| {
        shade(
            m,
            &[light],
            &lighting(only(&["specular"])),
            &up_facing_origin(),
            eye,
            Vec3::ONE,
        )
    };
    assert_close3(spec(&material), Vec3::splat(0.5), EPS);
    material.specular_model = SpecularModel::Blinn;
    assert_close3(spec(&material), Vec3::splat(0.853_553_4), EPS);
}

#[test]
fn infinite_viewer_sees_every_point_along_one_direction() {
    // Directional light travelling (-1,-1,0)/sqrt 2: L = (1,1,0)/sqrt 2 on
    // the floor (N = +Y), R = 2(N.L)N - L = (-1,1,0)/sqrt 2; n = 2, only the
    // specular term.
    // Infinite viewer along +Y: V = +Y at every point, V.R = 1/sqrt 2,
    // (V.R)^2 = 0.5 at x = 0 and at x = 5 alike.
    // Local viewer at (0, 5, 0): at x = 0, V = +Y again (0.5); at x = 5,
    // V = normalize(-5, 5, 0) = R, so V.R = 1 (1.0).
    // Blinn, infinite: H = normalize(L + V) is 22.5 degrees off N:
    // cos^2 22.5 = 0.85355339 at both points.
    let light = directional(Vec3::new(-1.0, -1.0, 0.0), 1.0);
    let material = SurfaceMaterial {
        shininess: 2.0,
        ..white_material()
    };
    let spec = |m: &SurfaceMaterial, x: f32, viewer: Viewer| {
        let point = SurfacePoint {
            position: Vec3::new(x, 0.0, 0.0),
            ..up_facing_origin()
        };
        shade(
            m,
            &[light],
            &lighting(only(&["specular"])),
            &point,
            viewer,
            Vec3::ONE,
        )
    };
    let eye = Vec3::new(0.0, 5.0, 0.0);
    let infinite = ViewerModel::Infinite.viewer(eye, Vec3::Y);
    assert_eq!(infinite, Viewer::Towards(Vec3::Y));
    assert_eq!(ViewerModel::Local.viewer(eye, Vec3::Y), Viewer::At(eye));
    assert_close3(spec(&material, 0.0, infinite), Vec3::splat(0.5), EPS);
    assert_close3(spec(&material, 5.0, infinite), Vec3::splat(0.5), EPS);
    assert_close3(spec(&material, 0.0, Viewer::At(eye)), Vec3::splat(0.5), EPS);
    assert_close3(spec(&material, 5.0, Viewer::At(eye)), Vec3::ONE, EPS);
    // A direction of any length is normalized; a zero one falls back to N.
    assert_close3(
        spec(&material, 5.0, Viewer::Towards(Vec3::new(0.0, 7.0, 0.0))),
        Vec3::splat(0.5),
        EPS,
    );
    assert_close3(
        spec(&material, 5.0, Viewer::Towards(Vec3::ZERO)),
        Vec3::splat(0.5),
        EPS,
    );
    let blinn = SurfaceMaterial {
        specular_model: SpecularModel::Blinn,
        ..material
    };
    assert_close3(spec(&blinn, 0.0, infinite), Vec3::splat(0.853_553_4), EPS);
    assert_close3(spec(&blinn, 5.0, infinite), Vec3::splat(0.853_553_4), EPS);
    // Towards R itself, (-1, 1, 0) (any length): V.R = 1 at both points; and
    // Blinn's H = normalize(L + R) = normalize(0, sqrt 2, 0) = N: N.H = 1.
    let towards_r = Viewer::Towards(Vec3::new(-3.0, 3.0, 0.0));
    for x in [0.0, 5.0] {
        assert_close3(spec(&material, x, towards_r), Vec3::ONE, EPS);
        assert_close3(spec(&blinn, x, towards_r), Vec3::ONE, EPS);
    }
}

#[test]
fn specular_peak_in_the_mirror_direction() {
    // D = (1,-1,0)/sqrt 2, so L = (-1,1,0)/sqrt 2 and R = 2(N.L)N - L = (1,1,0)/sqrt 2.
    // Eye along R: V.R = 1 whatever n; K_S = (0.2, 0.4, 0.6).
    let light = directional(Vec3::new(1.0, -1.0, 0.0), 1.0);
    let material = SurfaceMaterial {
        specular: Vec3::new(0.2, 0.4, 0.6),
        shininess: 50.0,
        ..white_material()
    };
    let c = shade(
        &material,
        &[light],
        &lighting(only(&["specular"])),
        &up_facing_origin(),
        Vec3::new(5.0, 5.0, 0.0),
        Vec3::ONE,
    );
    assert_close3(c, Vec3::new(0.2, 0.4, 0.6), 1e-5);
}

#[test]
fn no_highlight_on_the_unlit_side() {
    // Light from below: N.L = -1 <= 0. An eye below would see V.R = 1, but the
    // gate makes both diffuse and specular 0.
    let light = directional(Vec3::Y, 1.0);
    let c = shade(
        &white_material(),
        &[light],
        &lighting(only(&["diffuse", "specular"])),
        &up_facing_origin(),
        Vec3::new(0.0, -10.0, 0.0),
        Vec3::ONE,
    );
    assert_eq!(c, Vec3::ZERO);
}

#[test]
fn ambient_global_and_per_light() {
    // K_A * I_AL = 0.5 * (0.2, 0.4, 0.6) = (0.1, 0.2, 0.3).
    // Plus a point light's ambient 1 at d = 2 with kq = 0.25: 1/(1 + 0.25*4) = 0.5,
    // times K_A 0.5 = 0.25 per channel: (0.35, 0.45, 0.55).
    let material = SurfaceMaterial {
        ambient: Vec3::splat(0.5),
        ..white_material()
    };
    let mut l = lighting(only(&["ambient"]));
    l.global_ambient = Vec3::new(0.2, 0.4, 0.6);
    let eye = Vec3::new(0.0, 10.0, 0.0);
    let c = shade(&material, &[], &l, &up_facing_origin(), eye, Vec3::ONE);
    assert_close3(c, Vec3::new(0.1, 0.2, 0.3), EPS);
    let mut light = point(Vec3::new(0.0, 2.0, 0.0), 1.0, Vec3::new(1.0, 0.0, 0.25));
    light.ambient = Vec3::ONE;
    let c = shade(&material, &[light], &l, &up_facing_origin(), eye, Vec3::ONE);
    assert_close3(c, Vec3::new(0.35, 0.45, 0.55), EPS);
}

#[test]
fn emissive_alone_needs_no_light() {
    let material = SurfaceMaterial {
        emissive: Vec3::new(0.3, 0.6, 0.9),
        ..white_material()
    };
    let c = shade(
        &material,
        &[],
        &lighting(only(&["emissive"])),
        &up_facing_origin(),
        Vec3::new(0.0, 10.0, 0.0),
        Vec3::ONE,
    );
    assert_close3(c, Vec3::new(0.3, 0.6, 0.9), EPS);
}

/// One light of each kind straight above the point, all head-on (N.L = 1,
/// V.R = 1 with the eye above): I_L 0.05 directional, 0.1 point, 0.2 spot.
/// K_A = K_D = 1, K_S = 0.5, n = 1, I_AL = 0.03, I_E = 0.01.
/// All on: 0.01 + 0.03 + (0.05 + 0.1 + 0.2) + 0.5 * 0.35 = 0.565.
fn each_toggle_scene(toggles: Toggles) -> f32 {
    let lights = [
        directional(Vec3::NEG_Y, 0.05),
        point(Vec3::new(0.0, 2.0, 0.0), 0.1, Vec3::X),
        Light {
            diffuse: Vec3::splat(0.2),
            specular: Vec3::splat(0.2),
            ..spot(Vec3::new(0.0, 2.0, 0.0), Vec3::NEG_Y, 1.0, 30.0)
        },
    ];
    let material = SurfaceMaterial {
        specular: Vec3::splat(0.5),
        emissive: Vec3::splat(0.01),
        ..white_material()
    };
    let l = Lighting {
        global_ambient: Vec3::splat(0.03),
        two_sided: false,
        toggles,
        ..Default::default()
    };
    let c = shade(
        &material,
        &lights,
        &l,
        &up_facing_origin(),
        Vec3::new(0.0, 10.0, 0.0),
        Vec3::ONE,
    );
    assert!(c.x == c.y && c.y == c.z, "grey in, grey out: {c}");
    c.x
}

#[test]
fn each_toggle_removes_exactly_its_part() {
    assert_close(each_toggle_scene(Toggles::ALL_ON), 0.565, EPS);
    type SwitchOff = fn(&mut Toggles);
    let cases: [(SwitchOff, f32); 7] = [
        // 0.565 - 0.01
        (|t| t.emissive = false, 0.555),
        // 0.565 - 0.03
        (|t| t.ambient = false, 0.535),
        // 0.565 - 0.35
        (|t| t.diffuse = false, 0.215),
        // 0.565 - 0.175
        (|t| t.specular = false, 0.39),
        // 0.565 - 0.05 - 0.5*0.05
        (|t| t.directional = false, 0.49),
        // 0.565 - 0.1 - 0.5*0.1
        (|t| t.point = false, 0.415),
        // 0.565 - 0.2 - 0.5*0.2
        (|t| t.spot = false, 0.265),
    ];
    for (switch_off, expected) in cases {
        let mut t = Toggles::ALL_ON;
        switch_off(&mut t);
        assert_close(each_toggle_scene(t), expected, EPS);
    }
}

#[test]
fn final_colour_is_clamped() {
    // Two head-on lights of 0.8 on K_D = 1: 1.6 before the clamp, 1 after.
    let lights = [directional(Vec3::NEG_Y, 0.8), directional(Vec3::NEG_Y, 0.8)];
    let l = lighting(only(&["diffuse"]));
    let eye = Vec3::new(0.0, 10.0, 0.0);
    let p = up_facing_origin();
    let m = white_material();
    assert_close3(
        shade_unclamped(&m, &lights, &l, &p, eye, Vec3::ONE),
        Vec3::splat(1.6),
        EPS,
    );
    assert_eq!(shade(&m, &lights, &l, &p, eye, Vec3::ONE), Vec3::ONE);
}

#[test]
fn two_sided_lighting_reverses_back_face_normals() {
    // A back face whose front normal is +Y, lit from below (L = -Y).
    // Two-sided: N = -Y, N.L = 1. One-sided (OpenGL's default): N = +Y, N.L = -1 -> 0.
    let light = directional(Vec3::Y, 1.0);
    let back = SurfacePoint {
        front_facing: false,
        ..up_facing_origin()
    };
    let eye = Vec3::new(0.0, -10.0, 0.0);
    let mut l = lighting(only(&["diffuse"]));
    l.two_sided = true;
    let m = white_material();
    assert_close3(
        shade(&m, &[light], &l, &back, eye, Vec3::ONE),
        Vec3::ONE,
        EPS,
    );
    l.two_sided = false;
    assert_eq!(shade(&m, &[light], &l, &back, eye, Vec3::ONE), Vec3::ZERO);
    // A front face is never reversed.
    l.two_sided = true;
    assert_eq!(
        shade(&m, &[light], &l, &up_facing_origin(), eye, Vec3::ONE),
        Vec3::ZERO
    );
}

#[test]
fn texture_multiplies_ambient_and_diffuse_only() {
    // texel 0.5: ambient 1 * 0.5 * I_AL 0.2 = 0.1, diffuse 1 * 0.5 * 1 = 0.5: 0.6.
    // Specular alone (eye above, V.R = 1): K_S 1 * 1 = 1, the texel does not apply.
    let light = directional(Vec3::NEG_Y, 1.0);
    let mut l = lighting(only(&["ambient", "diffuse"]));
    l.global_ambient = Vec3::splat(0.2);
    let eye = Vec3::new(0.0, 10.0, 0.0);
    let p = up_facing_origin();
    let m = white_material();
    let c = shade(&m, &[light], &l, &p, eye, Vec3::splat(0.5));
    assert_close3(c, Vec3::splat(0.6), EPS);
    l.toggles = only(&["specular"]);
    assert_close3(
        shade(&m, &[light], &l, &p, eye, Vec3::splat(0.5)),
        Vec3::ONE,
        EPS,
    );
}

#[test]
fn display_versus_linear_output() {
    // Display space: the byte is round(255 * I): 0.5 -> round(127.5) = 128, 0.25 -> 64.
    assert_eq!(output_byte(0.5, true), 128);
    assert_eq!(output_byte(0.25, true), 64);
    // Linear space: round(255 * srgb(I)); srgb(0.5) = 1.055 * 0.5^(1/2.4) - 0.055
    // = 1.055 * 0.749154 - 0.055 = 0.735357 -> 187.52 -> 188.
    assert_eq!(output_byte(0.5, false), 188);
    // The same material K_D = srgb 0.5 under N.L = 0.5:
    // display: 0.5 * 0.5 = 0.25 -> 64;
    // linear: K_D = ((0.5 + 0.055)/1.055)^2.4 = 0.214041, * 0.5 = 0.107021,
    // srgb(0.107021) = 1.055 * 0.394088 - 0.055 = 0.360763 -> 91.99 -> 92.
    assert_close(Srgba::gamma_function(0.5), 0.214_041_14, 1e-6);
    assert_eq!(output_byte(0.5 * 0.5, true), 64);
    assert_eq!(output_byte(Srgba::gamma_function(0.5) * 0.5, false), 92);
    // The two transfer functions invert each other.
    for i in 0..=255 {
        let encoded = i as f32 / 255.0;
        assert_close(
            Srgba::gamma_function_inverse(Srgba::gamma_function(encoded)),
            encoded,
            1e-5,
        );
    }
}

#[test]
fn clamped_pow_conventions() {
    assert_eq!(clamped_pow(0.0, 0.0), 1.0);
    assert_eq!(clamped_pow(-0.5, 0.0), 1.0);
    assert_eq!(clamped_pow(-0.5, 3.0), 0.0);
    assert_eq!(clamped_pow(0.0, 2.0), 0.0);
    assert_close(clamped_pow(0.5, 3.0), 0.125, EPS);
}

#[test]
fn degenerate_geometry_stays_finite() {
    // A point light exactly at the surface point, a zero normal, the eye at the
    // point: every case has a documented fallback and gives a finite colour.
    let light = point(Vec3::ZERO, 1.0, Vec3::new(0.0, 0.0, 1.0));
    let p = SurfacePoint {
        position: Vec3::ZERO,
        normal: Vec3::ZERO,
        front_facing: true,
    };
    let l = lighting(Toggles::ALL_ON);
    let c = shade(&white_material(), &[light], &l, &p, Vec3::ZERO, Vec3::ONE);
    assert!(c.is_finite(), "{c}");
    // The light at the point gives nothing there.
    assert_eq!(c, Vec3::ZERO);
    // With kc = 0 the attenuation denominator is floored, never 1/0.
    assert!(attenuation_factor(Vec3::new(0.0, 1.0, 0.0), 0.0).is_finite());
}

#[test]
fn cutoff_range_by_hand() {
    let light = |attenuation: Vec3| Light {
        diffuse: Vec3::new(1.0, 0.5, 0.0),
        specular: Vec3::ZERO,
        attenuation,
        ..Default::default()
    };
    // M = 1 (largest channel of ambient + diffuse + specular), threshold 0.01:
    // 1 / (1 + d^2) = 0.01 at d^2 = 99, d = 9.9498744.
    crate::assert_close(
        cutoff_range(&light(Vec3::new(1.0, 0.0, 1.0)), 0.01),
        9.949_874,
        1e-4,
    );
    // Linear only: 1 / (1 + 2 d) = 0.1 at d = 4.5.
    crate::assert_close(
        cutoff_range(&light(Vec3::new(1.0, 2.0, 0.0)), 0.1),
        4.5,
        1e-5,
    );
    // No attenuation: never below. Already below at d = 0: range 0.
    assert_eq!(cutoff_range(&light(Vec3::X), 0.01), f32::MAX);
    assert_eq!(cutoff_range(&light(Vec3::new(200.0, 0.0, 1.0)), 0.01), 0.0);
    // A light that brings nothing is always skipped.
    let dark = Light {
        diffuse: Vec3::ZERO,
        specular: Vec3::ZERO,
        ..light(Vec3::X)
    };
    assert_eq!(cutoff_range(&dark, 0.01), 0.0);
    // The cut-offs: half an output step, through sRGB's steepest slope (12.92).
    crate::assert_close(LINEAR_CUTOFF, 1.0 / 6589.2, 1e-9);
    crate::assert_close(DISPLAY_CUTOFF, 1.0 / 510.0, 1e-9);
}

#[test]
fn a_light_gives_nothing_beyond_its_range() {
    // Diffuse only, a white bulb of range 2 straight above the origin, no
    // attenuation: N.L = 1 at height h, so I = 1 while h <= 2, then 0.
    let lighting = lighting(only(&["diffuse"]));
    let at_height = |h: f32| {
        let light = Light {
            range: 2.0,
            ..point(Vec3::new(0.0, h, 0.0), 1.0, Vec3::X)
        };
        shade(
            &white_material(),
            &[light],
            &lighting,
            &up_facing_origin(),
            Vec3::new(0.0, 5.0, 0.0),
            Vec3::ONE,
        )
    };
    assert_close3(at_height(1.9), Vec3::ONE, 1e-6);
    assert_close3(at_height(2.0), Vec3::ONE, 1e-6);
    assert_eq!(at_height(2.1), Vec3::ZERO);
    // A range has no effect on a directional light.
    let sun = Light {
        kind: LightKind::Directional,
        direction: Vec3::NEG_Y,
        range: 0.5,
        ..Default::default()
    };
    let c = shade(
        &white_material(),
        &[sun],
        &lighting,
        &up_facing_origin(),
        Vec3::new(0.0, 5.0, 0.0),
        Vec3::ONE,
    );
    assert_close3(c, Vec3::ONE, 1e-6);
}

#[test]
fn distance_where_the_denominator_reaches_a_target_by_hand() {
    // 1 + 0.5 d + 0.25 d^2 = 4  ->  d^2 + 2 d - 12 = 0  ->  d = -1 + sqrt(13) = 2.6055513.
    assert_close(
        distance_where_denominator_reaches(Vec3::new(1.0, 0.5, 0.25), 4.0),
        2.605_551,
        1e-5,
    );
    // Linear only: 2 + 4 d = 10 at d = 2. Already there at d = 0: 0.
    assert_close(
        distance_where_denominator_reaches(Vec3::new(2.0, 4.0, 0.0), 10.0),
        2.0,
        1e-6,
    );
    assert_eq!(
        distance_where_denominator_reaches(Vec3::new(5.0, 1.0, 1.0), 4.0),
        0.0
    );
    assert_eq!(
        distance_where_denominator_reaches(Vec3::X, 4.0),
        f32::INFINITY
    );
}

#[test]
fn a_smooth_range_fades_the_light_out_by_hand() {
    // The window (1 - (d/r)^4)^2 with r = 2: d = 1 gives (1 - 1/16)^2 =
    // 0.87890625; d = 2 gives 0; d = 0 gives 1; no range gives 1.
    assert_close(range_window(1.0, 2.0), 0.878_906_25, 1e-7);
    assert_eq!(range_window(2.0, 2.0), 0.0);
    assert_eq!(range_window(3.0, 2.0), 0.0);
    assert_eq!(range_window(0.0, 2.0), 1.0);
    assert_eq!(range_window(5.0, f32::INFINITY), 1.0);
    // Diffuse only, a white bulb 1 above the origin, attenuation 1 / (1 + d^2)
    // = 1/2, range 2, smooth: I = 0.5 * 0.87890625 = 0.439453125.
    let light = Light {
        range: 2.0,
        smooth_range: true,
        ..point(Vec3::Y, 1.0, Vec3::new(1.0, 0.0, 1.0))
    };
    let c = shade(
        &white_material(),
        &[light],
        &lighting(only(&["diffuse"])),
        &up_facing_origin(),
        Vec3::new(0.0, 5.0, 0.0),
        Vec3::ONE,
    );
    assert_close3(c, Vec3::splat(0.439_453_1), 1e-6);
}

#[test]
fn fog_by_hand() {
    use bevy_phong::reference::fog::{Fog, FogFalloff, apply_fog, fog_factor};
    // GL_LINEAR from 4 to 12: at z = 6, f = (12 - 6) / (12 - 4) = 0.75; before
    // the start 1, past the end 0.
    let linear = FogFalloff::Linear {
        start: 4.0,
        end: 12.0,
    };
    assert_close(fog_factor(&linear, 6.0), 0.75, 1e-6);
    assert_close(fog_factor(&linear, 1.0), 1.0, 0.0);
    assert_close(fog_factor(&linear, 20.0), 0.0, 0.0);
    // GL_EXP, density 0.5 at z = 2: e^-1 = 0.367879; GL_EXP2 at z = 2:
    // e^-(0.5 x 2)^2 = e^-1 too, and at z = 4: e^-4 = 0.0183156.
    assert_close(
        fog_factor(&FogFalloff::Exponential { density: 0.5 }, 2.0),
        0.367_879,
        1e-6,
    );
    let exp2 = FogFalloff::ExponentialSquared { density: 0.5 };
    assert_close(fog_factor(&exp2, 2.0), 0.367_879, 1e-6);
    assert_close(fog_factor(&exp2, 4.0), 0.018_315_6, 1e-7);
    // C = f C_lit + (1 - f) C_fog: 0.75 x 0.8 + 0.25 x 0.2 = 0.65; with the
    // fog's alpha 0.5 the fog's share halves: 0.875 x 0.8 + 0.125 x 0.2 = 0.725.
    let mut fog = Fog {
        color: Vec3::splat(0.2),
        alpha: 1.0,
        falloff: linear,
    };
    assert_close3(
        apply_fog(Vec3::splat(0.8), &fog, 6.0),
        Vec3::splat(0.65),
        1e-6,
    );
    fog.alpha = 0.5;
    assert_close3(
        apply_fog(Vec3::splat(0.8), &fog, 6.0),
        Vec3::splat(0.725),
        1e-6,
    );
}

// E = 0.1, A = 0.2, D = 0.3, S = 0.5 (grey); T = 0.5, no other map.
fn control_terms() -> ShadedTerms {
    ShadedTerms {
        ambient_diffuse: Vec3::splat(0.5),
        ambient: Vec3::splat(0.2),
        emissive: Vec3::splat(0.1),
        specular: Vec3::splat(0.5),
    }
}

fn controlled_colour(control: ColorControl) -> f32 {
    let t = Vec3::splat(0.5);
    control_terms()
        .combine(control.texels(Texels::diffuse(t), t))
        .x
}

#[test]
fn colour_control_each_rule_multiplies_its_terms_by_the_texture() {
    // AmbientDiffuse: 0.1 + 0.5 (0.2 + 0.3) + 0.5 = 0.85.
    assert!((controlled_colour(ColorControl::AmbientDiffuse) - 0.85).abs() < 1e-6);
    // SingleColor: 0.5 (0.1 + 0.2 + 0.3 + 0.5) = 0.55.
    assert!((controlled_colour(ColorControl::SingleColor) - 0.55).abs() < 1e-6);
    // SeparateSpecularColor: 0.5 (0.1 + 0.2 + 0.3) + 0.5 = 0.8.
    assert!((controlled_colour(ColorControl::SeparateSpecularColor) - 0.8).abs() < 1e-6);
}

#[test]
fn colour_control_folding_moves_the_textured_terms_into_one_clamp() {
    // Single colour, no other map: 0.5 + 0.1 + 0.5 = 1.1 in one part.
    let f = control_terms().folded(ColorControl::SingleColor, false, false);
    assert_eq!(f.ambient_diffuse, Vec3::splat(1.1));
    assert_eq!((f.emissive, f.specular), (Vec3::ZERO, Vec3::ZERO));
    // Clamped at the vertex, then T = 0.5: 0.5 (OpenGL's
    // T clamp(E + A + D + S)); apart it would be 0.5 (0.5 + 0.1 + 0.5).
    let t = Vec3::splat(0.5);
    let c = f
        .clamped()
        .combine(ColorControl::SingleColor.texels(Texels::diffuse(t), t));
    assert!((c.x - 0.5).abs() < 1e-6);
    // A specular map keeps the specular part apart.
    let f = control_terms().folded(ColorControl::SingleColor, false, true);
    assert_eq!(f.ambient_diffuse, Vec3::splat(0.6));
    assert_eq!(f.specular, Vec3::splat(0.5));
    // Separate specular: the emission joins, the highlight stays.
    let f = control_terms().folded(ColorControl::SeparateSpecularColor, false, false);
    assert_eq!(f.ambient_diffuse, Vec3::splat(0.6));
    assert_eq!(f.specular, Vec3::splat(0.5));
    // The default folds nothing.
    assert_eq!(
        control_terms().folded(ColorControl::AmbientDiffuse, false, false),
        control_terms()
    );
}
