//! The textbook model in a normal Bevy app: Bevy's lights through the
//! bridge, glTF scenes converted as they load.

use bevy::{
    light::{DirectionalLight, GlobalAmbientLight, PointLight, SpotLight},
    prelude::*,
};
use bevy_phong::{
    interop::bevy_lights::{
        PhongBevyLightsPlugin, phong_ambient, phong_directional_light, phong_point_light,
        phong_spot_light,
    },
    interop::{gltf::spot_exponent_for_cones, to_bevy},
    prelude::*,
};
use bevy_phong_scanline::headless::{Frame, HeadlessRenderer};

use crate::assert_close;

/// Bevy's default exposure, EV100 9.7: `2^-9.7 / 1.2 = 1 / (1.2 x 831.7468)
/// = 1.001906e-3`.
const EXPOSURE: f32 = 1.001_906e-3;

#[test]
fn bevy_light_units_convert_as_documented() {
    // 1000 lm: 1000 / 4pi = 79.5775 cd; over pi 25.3303; times the
    // exposure 0.0253786.
    let point = phong_point_light(
        &PointLight {
            intensity: 1000.0,
            range: 10.0,
            ..default()
        },
        EXPOSURE,
    );
    assert_close(point.intensity, 0.025_378_6, 1e-7);
    assert_eq!(point.attenuation, Attenuation::INVERSE_SQUARE);
    assert_eq!(point.range, Some(10.0));
    assert_eq!(point.range_falloff, RangeFalloff::Smooth);
    // 10 000 lux: 10 000 x 1.001906e-3 / pi = 3.18916.
    let sun = phong_directional_light(
        &DirectionalLight {
            illuminance: 10_000.0,
            ..default()
        },
        EXPOSURE,
    );
    assert_close(sun.intensity, 3.189_16, 1e-4);
    // Cones of 0.3 and 0.6 rad: the cut-off is the outer one; halfway, at
    // 0.45 rad, Bevy's falloff is t^2 with t = (cos 0.45 - cos 0.6) /
    // (cos 0.3 - cos 0.6) = (0.900447 - 0.825336) / (0.955336 - 0.825336)
    // = 0.577777, t^2 = 0.333826, and cos(0.45)^e = 0.333826 gives
    // e = ln 0.333826 / ln 0.900447 = -1.097135 / -0.104862 = 10.4625.
    let spot = phong_spot_light(
        &SpotLight {
            intensity: 1000.0,
            inner_angle: 0.3,
            outer_angle: 0.6,
            ..default()
        },
        EXPOSURE,
    );
    assert_close(spot.cutoff_angle, 0.6, 0.0);
    assert_close(spot.exponent, 10.4625, 2e-3);
    assert_close(spot.intensity, point.intensity, 1e-9);
    // 80 cd/m^2 of white: 80 x 1.001906e-3 = 0.0801525.
    let ambient = phong_ambient(Color::WHITE, 80.0, EXPOSURE).to_linear();
    assert_close(ambient.red, 0.080_152_5, 1e-6);
}

#[test]
fn phong_lights_and_materials_convert_to_bevy_as_documented() {
    let e = 0.5;
    // A point light of I0 = 2 under exposure 0.5: 4 pi^2 x 2 / 0.5 =
    // 157.9137 lm; the bridge, the other way, reads back I0 = 2.
    let point = PhongPointLight {
        intensity: 2.0,
        range: Some(6.0),
        diffuse_color: Some(Color::srgb(1.0, 0.5, 0.25)),
        ..default()
    };
    let bevy_point = to_bevy::bevy_point_light(&point, e);
    assert_close(bevy_point.intensity, 157.913_67, 1e-3);
    assert_eq!(bevy_point.range, 6.0);
    let color = bevy_point.color.to_srgba();
    assert_close(color.green, 0.5, 1e-6);
    assert_close(color.blue, 0.25, 1e-6);
    assert_close(phong_point_light(&bevy_point, e).intensity, 2.0, 1e-6);
    // No range: where I0 / d^2 = 1/255, d = sqrt(255 x 2) = 22.583.
    let unranged = to_bevy::bevy_point_light(
        &PhongPointLight {
            range: None,
            ..point
        },
        e,
    );
    assert_close(unranged.range, 22.583_18, 1e-4);
    // A sun of I0 = 0.5 under 0.25: pi x 0.5 / 0.25 = 2 pi = 6.283185 lux.
    let sun = to_bevy::bevy_directional_light(
        &PhongDirectionalLight {
            intensity: 0.5,
            ..default()
        },
        0.25,
    );
    assert_close(sun.illuminance, core::f32::consts::TAU, 1e-5);
    // Ambient: brightness 1 / E, which the bridge turns back into I_AL.
    let (color, brightness) = to_bevy::bevy_ambient(Color::linear_rgb(0.1, 0.2, 0.3), e);
    assert_close(brightness, 2.0, 0.0);
    let back = phong_ambient(color, brightness, e).to_linear();
    assert_close(back.green, 0.2, 1e-7);
    // A spot of exponent 10.4625 in a 0.6 rad cone: the cones 0.3 and 0.6
    // rad give that exponent (worked out in the test above), so the inner
    // cone found is 0.3 within the search's step 0.6 / 256 = 0.0023.
    let spot = to_bevy::bevy_spot_light(
        &PhongSpotLight {
            exponent: 10.4625,
            cutoff_angle: 0.6,
            ..default()
        },
        e,
    );
    assert_close(spot.outer_angle, 0.6, 1e-6);
    assert_close(spot.inner_angle, 0.3, 0.0024);
    // Bad values take the shader's fallbacks: no light for a NaN intensity,
    // a 90 degree cone for a NaN cut-off.
    let bad = to_bevy::bevy_spot_light(
        &PhongSpotLight {
            intensity: f32::NAN,
            cutoff_angle: f32::NAN,
            exponent: f32::INFINITY,
            ..default()
        },
        e,
    );
    assert_eq!(bad.intensity, 0.0);
    // (just below 90 degrees: Bevy's spot needs outer_angle < pi/2).
    assert_close(bad.outer_angle, core::f32::consts::FRAC_PI_2 - 1e-4, 1e-6);
    assert!(bad.inner_angle.is_finite() && bad.range >= 1.0);
    // Exponent 0 lights the whole cone evenly: a hard edge, inner = outer.
    assert_close(to_bevy::inner_angle_for_exponent(0.0, 0.6), 0.6, 0.0);
    // Exponent 12 in a 30 degree cone lies in the band that has a match
    // (from 9.6377 = ln 0.25 / ln cos 30 degrees, inner cone at the outer,
    // to about 16.9 with no inner cone): the fit is within 0.1.
    let outer = 30f32.to_radians();
    let inner = to_bevy::inner_angle_for_exponent(12.0, outer);
    assert_close(spot_exponent_for_cones(inner, outer), 12.0, 0.1);
    // Cones a file may hold that glTF forbids (the glTF fuzz found the
    // first: an outer cone below 0 made the inner cone's clamp panic): each
    // clamped into 0 <= inner <= outer <= pi/2 (a NaN outer cone is glTF's
    // default pi/4), so each comes out as an exponent of the same cones in
    // range, worked out the same way.
    let quarter = core::f32::consts::FRAC_PI_4;
    for (inner, outer, clamped_inner, clamped_outer) in [
        (0.0, -0.4, 0.0, 0.0),
        (-1.0, 0.5, 0.0, 0.5),
        (0.9, 0.5, 0.5, 0.5),
        (0.2, 9.0, 0.2, core::f32::consts::FRAC_PI_2),
        (f32::NAN, 0.5, 0.0, 0.5),
        (0.2, f32::NAN, 0.2, quarter),
        (0.2, f32::INFINITY, 0.2, quarter),
    ] {
        let e = spot_exponent_for_cones(inner, outer);
        assert!(e.is_finite() && e > 0.0, "{inner} {outer}: {e}");
        assert_eq!(e, spot_exponent_for_cones(clamped_inner, clamped_outer));
    }

    // The material, Blinn's (N.H)^n: K_S = srgb 0.5 = linear 0.214041,
    // n = 32: F0 = 0.214041 x 8 / 40 = 0.0428082, reflectance
    // sqrt(F0 / 0.16) = 0.517254; perceptual roughness (2 / 34)^(1/4) =
    // 0.492479 (squared, Beckmann's alpha 0.242536, whose 2 / alpha^2 - 2
    // is n = 32 again); I_E linear (0.2, 0.1, 0) is added as it is
    // (exposure weight 0).
    let m = PhongMaterial {
        emissive: Color::linear_rgb(0.2, 0.1, 0.0),
        specular_model: SpecularModel::Blinn,
        ..PhongMaterial::from(Color::srgb(0.8, 0.7, 0.6))
    };
    let standard = to_bevy::standard_material_like(&m);
    assert_close(standard.reflectance, 0.517_254, 1e-5);
    assert_close(standard.perceptual_roughness, 0.492_479, 1e-5);
    assert_close(standard.base_color.to_srgba().green, 0.7, 1e-6);
    assert_eq!(standard.specular_tint, Color::linear_rgb(1.0, 1.0, 1.0));
    assert_close(standard.emissive.red, 0.2, 1e-6);
    assert_close(standard.emissive.green, 0.1, 1e-6);
    assert_eq!(standard.emissive_exposure_weight, 0.0);
    assert_eq!(standard.metallic, 0.0);
    // Phong's (V.R)^n is about Blinn's (N.H)^(4n): n' = 128, F0 = 0.214041
    // x 8 / 136 = 0.0125907, reflectance 0.280520, roughness (2 / 130)^(1/4)
    // = 0.352186.
    let phong_model = to_bevy::standard_material_like(&PhongMaterial {
        specular_model: SpecularModel::Phong,
        ..m.clone()
    });
    assert_close(phong_model.reflectance, 0.280_520, 1e-5);
    assert_close(phong_model.perceptual_roughness, 0.352_186, 1e-5);
    // A coloured K_S, linear (0.4, 0.1, 0), Blinn n = 32: F0 = (0.08, 0.02,
    // 0), reflectance sqrt(0.08 / 0.16) = 0.707107, tint sqrt(F0 / 0.08) =
    // (1, 0.5, 0), so that Bevy's 0.16 (tint x reflectance)^2 is F0 again.
    let coloured = to_bevy::standard_material_like(&PhongMaterial {
        specular: Color::linear_rgb(0.4, 0.1, 0.0),
        ..m.clone()
    });
    assert_close(coloured.reflectance, core::f32::consts::FRAC_1_SQRT_2, 1e-5);
    let tint = coloured.specular_tint.to_linear();
    assert_close(tint.green, 0.5, 1e-6);
    assert_close(
        0.16 * (tint.green * coloured.reflectance).powi(2),
        0.02,
        1e-6,
    );
    assert_close(tint.blue, 0.0, 0.0);
    // A shininess the material cannot have (NaN) takes the default 32.
    let bad = to_bevy::standard_material_like(&PhongMaterial {
        shininess: f32::NAN,
        ..m.clone()
    });
    assert_eq!(bad.perceptual_roughness, standard.perceptual_roughness);
}

/// A sphere on a floor, in PhongMaterial, and the camera.
fn spawn_objects(r: &mut HeadlessRenderer) {
    let world = r.world_mut();
    let sphere = world
        .resource_mut::<Assets<Mesh>>()
        .add(Sphere::new(0.8).mesh().uv(48, 24));
    let floor = world
        .resource_mut::<Assets<Mesh>>()
        .add(Plane3d::default().mesh().size(8.0, 8.0));
    let material = world
        .resource_mut::<Assets<PhongMaterial>>()
        .add(PhongMaterial::from(Color::srgb(0.8, 0.7, 0.6)).with_specular(Color::WHITE, 30.0));
    world.spawn((
        Mesh3d(sphere),
        MeshMaterial3d(material.clone()),
        Transform::from_xyz(0.0, 0.8, 0.0),
    ));
    world.spawn((Mesh3d(floor), MeshMaterial3d(material)));
    let camera = r.camera_bundle(
        Transform::from_xyz(0.0, 2.5, 5.0).looking_at(Vec3::new(0.0, 0.5, 0.0), Vec3::Y),
    );
    r.world_mut().spawn(camera);
}

#[test]
fn bevy_lights_render_as_their_phong_equivalents() {
    bridged_against_written(false);
}

#[test]
fn bridged_bevy_lights_cast_the_shadows_of_their_phong_equivalents() {
    // Bevy's lights with `shadow_maps_enabled` through the bridge sample
    // their own maps; the Phong lights written by hand get stand-ins with
    // the same range and biases: the same shadows.
    bridged_against_written(true);
}

/// Bevy's point, spot and directional lights through the bridge against
/// the same lights written as Phong lights, with or without shadows.
fn bridged_against_written(shadows: bool) {
    let point = PointLight {
        intensity: 400_000.0,
        range: 9.0,
        color: Color::srgb(1.0, 0.9, 0.8),
        shadow_maps_enabled: shadows,
        ..default()
    };
    let spot = SpotLight {
        intensity: 600_000.0,
        range: 12.0,
        inner_angle: 0.2,
        outer_angle: 0.5,
        shadow_maps_enabled: shadows,
        ..default()
    };
    let sun = DirectionalLight {
        illuminance: 2_000.0,
        shadow_maps_enabled: shadows,
        ..default()
    };
    let at = |x, y, z| Transform::from_xyz(x, y, z).looking_at(Vec3::ZERO, Vec3::Y);
    let (point_at, spot_at, sun_at) = (at(1.5, 2.5, 1.5), at(-2.0, 3.0, 1.0), at(1.0, 3.0, -2.0));

    // Bevy's lights, through the bridge.
    let Some(mut bevy) = crate::parity::or_skip(HeadlessRenderer::with_setup(
        96,
        72,
        PhongPlugin::default(),
        |app| {
            app.add_plugins(PhongBevyLightsPlugin)
                .insert_resource(GlobalAmbientLight {
                    color: Color::WHITE,
                    brightness: 150.0,
                    ..default()
                });
        },
    )) else {
        return;
    };
    spawn_objects(&mut bevy);
    let world = bevy.world_mut();
    world.spawn((point, point_at));
    world.spawn((spot, spot_at));
    world.spawn((sun, sun_at));
    // A hidden Bevy light lights nothing, as in Bevy.
    world.spawn((
        PointLight::default(),
        Transform::from_xyz(0.0, 1.0, 2.0),
        Visibility::Hidden,
    ));
    let through_bridge = bevy.render().unwrap();

    // The same lights written as Phong lights, under the camera's exposure.
    let exposure = bevy::camera::Exposure::default().exposure();
    assert_close(exposure, EXPOSURE, 1e-8);
    let mut phong = HeadlessRenderer::new(96, 72).unwrap();
    spawn_objects(&mut phong);
    let world = phong.world_mut();
    world.spawn((phong_point_light(&point, exposure), point_at));
    world.spawn((phong_spot_light(&spot, exposure), spot_at));
    world.spawn((phong_directional_light(&sun, exposure), sun_at));
    world.resource_mut::<PhongGlobalLighting>().ambient =
        phong_ambient(Color::WHITE, 150.0, exposure);
    let written = phong.render().unwrap();

    let a = bevy.world().resource::<bevy_phong::PhongGatheredLights>();
    let b = phong.world().resource::<bevy_phong::PhongGatheredLights>();
    assert_eq!(a.lights(), b.lights(), "the same lights");
    assert_eq!(a.lighting(), b.lighting(), "the same lighting");
    let lit = |f: &Frame| f.pixels.iter().filter(|p| p[0] > 30).count();
    assert!(lit(&written) > 2000, "the scene is lit");
    let c = through_bridge.compare(&written);
    assert!(c.max == 0, "Bevy's lights and their Phong equivalents: {c}");
    if shadows {
        // The sphere's shadows are on the floor: darker than without.
        let mut unshadowed = HeadlessRenderer::new(96, 72).unwrap();
        spawn_objects(&mut unshadowed);
        let world = unshadowed.world_mut();
        world.insert_resource(bevy_phong::LightingToggles(
            bevy_phong::reference::Toggles {
                shadows: false,
                ..Default::default()
            },
        ));
        world.spawn((phong_point_light(&point, exposure), point_at));
        world.spawn((phong_spot_light(&spot, exposure), spot_at));
        world.spawn((phong_directional_light(&sun, exposure), sun_at));
        world.resource_mut::<PhongGlobalLighting>().ambient =
            phong_ambient(Color::WHITE, 150.0, exposure);
        let off = unshadowed.render().unwrap();
        assert!(written.compare(&off).differing > 200, "the shadows show");
    }
}

#[test]
fn light_gizmos_reach_as_far_as_the_light() {
    use bevy_phong::gizmos::gizmo_reach;
    // A range wins.
    assert_close(
        gizmo_reach(Some(3.5), Attenuation::INVERSE_SQUARE, 1.0 / 256.0, 1.0),
        3.5,
        0.0,
    );
    // Inverse square: 1 / d^2 = 1/256 at d = 16.
    assert_close(
        gizmo_reach(None, Attenuation::INVERSE_SQUARE, 1.0 / 256.0, 1.0),
        16.0,
        1e-4,
    );
    // 1 + 0.5 d + 0.5 d^2 = 256: d^2 + d - 510 = 0, d = (-1 + sqrt 2041) / 2 = 22.0886.
    let a = Attenuation::new(1.0, 0.5, 0.5);
    assert_close(gizmo_reach(None, a, 1.0 / 256.0, 1.0), 22.0886, 1e-3);
    // No attenuation: never falls; the fallback length.
    assert_close(
        gizmo_reach(None, Attenuation::NONE, 1.0 / 256.0, 2.0),
        2.0,
        0.0,
    );
}

#[test]
fn the_light_gizmo_group_is_registered_and_draws() {
    use bevy::gizmos::config::GizmoConfigStore;
    use bevy_phong::gizmos::{PhongLightGizmoPlugin, PhongLightGizmos};
    let mut app = App::new();
    app.add_plugins((
        bevy_phong_scanline::headless::cpu_only_plugins(),
        PhongLightGizmoPlugin,
    ));
    app.finish();
    app.cleanup();
    app.world_mut().spawn(PhongPointLight::default());
    app.world_mut().spawn(PhongSpotLight {
        cutoff_angle: 0.5,
        ..default()
    });
    app.world_mut().spawn(PhongDirectionalLight::default());
    app.update();
    let store = app.world().resource::<GizmoConfigStore>();
    let (config, group) = store.config::<PhongLightGizmos>();
    assert!(config.enabled);
    assert_close(group.reach_fraction, 1.0 / 256.0, 0.0);
}

#[test]
fn the_bridge_leaves_a_phong_light_the_user_put_beside_a_bevy_light() {
    use bevy_phong::{PhongLightingPlugin, interop::bevy_lights::BridgedLight};
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        PhongLightingPlugin::default(),
        PhongBevyLightsPlugin,
    ));
    // The user's own Phong light beside a Bevy light: kept as written.
    let own = PhongPointLight {
        intensity: 0.42,
        ..default()
    };
    let both = app.world_mut().spawn((PointLight::default(), own)).id();
    // A Bevy light alone: bridged.
    let alone = app.world_mut().spawn(PointLight::default()).id();
    for _ in 0..3 {
        app.update();
    }
    let world = app.world();
    assert_eq!(world.get::<PhongPointLight>(both), Some(&own));
    assert!(world.get::<BridgedLight>(both).is_none());
    assert!(world.get::<BridgedLight>(alone).is_some());
    // The bridged light is Bevy's default light under Bevy's default
    // exposure (no camera), not the user's 0.42.
    let bridged = world.get::<PhongPointLight>(alone).expect("bridged");
    let exposure = bevy::camera::Exposure::default().exposure();
    assert_eq!(
        bridged.intensity,
        phong_point_light(&PointLight::default(), exposure).intensity
    );
}
