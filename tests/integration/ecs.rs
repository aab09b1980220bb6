//! The plugin the Bevy way: an `App`, key presses, `app.update()`, resources.

use bevy::{asset::AssetPlugin, camera::visibility::VisibilityPlugin, prelude::*};
use bevy_phong::{
    PhongGatheredLights,
    prelude::*,
    reference::LightKind,
    tools::{
        gpu::{LightGrid, PhongLightUpload, flags},
        systems::upload_phong_lights,
    },
};

use crate::{assert_close, assert_close3};

/// An app with the CPU side of the plugin, transform and visibility
/// propagation, and keyboard input driven by hand.
/// An app with the lighting plugin and what it needs (also used by `scene`).
pub(crate) fn app_with(plugin: PhongLightingPlugin) -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin::default(),
        TransformPlugin,
        VisibilityPlugin,
        plugin,
    ))
    .init_asset::<Mesh>()
    .init_asset::<bevy::mesh::skinning::SkinnedMeshInverseBindposes>()
    .init_resource::<ButtonInput<KeyCode>>();
    app
}

fn app() -> App {
    app_with(PhongLightingPlugin::default())
}

/// Presses `key` for one frame (what `InputPlugin` would do), then releases it.
fn tap(app: &mut App, key: KeyCode) {
    app.world_mut()
        .resource_mut::<ButtonInput<KeyCode>>()
        .press(key);
    app.update();
    let mut keys = app.world_mut().resource_mut::<ButtonInput<KeyCode>>();
    keys.release(key);
    keys.clear();
}

#[test]
fn each_default_key_flips_its_toggle_and_nothing_else() {
    let keys = [
        (KeyCode::Digit1, LightingToggle::Directional),
        (KeyCode::Digit2, LightingToggle::Point),
        (KeyCode::Digit3, LightingToggle::Spot),
        (KeyCode::Digit4, LightingToggle::Ambient),
        (KeyCode::Digit5, LightingToggle::Diffuse),
        (KeyCode::Digit6, LightingToggle::Specular),
        (KeyCode::Digit7, LightingToggle::Emissive),
    ];
    for (key, toggle) in keys {
        let mut app = app();
        app.update();
        tap(&mut app, key);
        let toggles = *app.world().resource::<LightingToggles>();
        for other in LightingToggle::ALL {
            assert_eq!(
                toggles.get(other),
                other != toggle,
                "after pressing {key:?}, {other:?} should be {}",
                if other == toggle { "off" } else { "on" }
            );
        }
        // Pressing again switches it back on.
        tap(&mut app, key);
        assert_eq!(
            *app.world().resource::<LightingToggles>(),
            LightingToggles::default()
        );
    }
}

#[test]
fn holding_a_key_flips_once() {
    let mut app = app();
    app.world_mut()
        .resource_mut::<ButtonInput<KeyCode>>()
        .press(KeyCode::Digit4);
    app.update();
    // Still held (no longer "just pressed") for two more frames.
    app.world_mut()
        .resource_mut::<ButtonInput<KeyCode>>()
        .clear();
    app.update();
    app.update();
    assert!(!app.world().resource::<LightingToggles>().ambient);
}

#[test]
fn keys_can_be_rebound_and_cleared() {
    let mut app = app();
    app.world_mut()
        .resource_mut::<PhongKeyBindings>()
        .bind(KeyCode::KeyL, PhongAction::Toggle(LightingToggle::Specular))
        .unbind_key(KeyCode::Digit6);
    tap(&mut app, KeyCode::Digit6);
    assert!(
        app.world().resource::<LightingToggles>().specular,
        "6 is unbound"
    );
    tap(&mut app, KeyCode::KeyL);
    assert!(
        !app.world().resource::<LightingToggles>().specular,
        "L flips specular"
    );

    app.world_mut().resource_mut::<PhongKeyBindings>().clear();
    for key in [KeyCode::Digit1, KeyCode::Digit2, KeyCode::KeyL] {
        tap(&mut app, key);
    }
    let toggles = app.world().resource::<LightingToggles>();
    assert!(toggles.directional && toggles.point && !toggles.specular);
}

#[test]
fn a_user_resource_replaces_the_default_bindings() {
    let mut app = App::new();
    app.insert_resource(PhongKeyBindings::empty());
    app.add_plugins((MinimalPlugins, PhongLightingPlugin::default()))
        .init_resource::<ButtonInput<KeyCode>>();
    tap(&mut app, KeyCode::Digit1);
    assert!(app.world().resource::<LightingToggles>().directional);
}

fn gathered(app: &App) -> &PhongGatheredLights {
    app.world().resource::<PhongGatheredLights>()
}

#[test]
fn gathered_lights_hold_what_the_components_say() {
    let mut app = app();
    let point = app
        .world_mut()
        .spawn((
            PhongPointLight {
                color: Color::linear_rgb(1.0, 0.5, 0.25),
                intensity: 2.0,
                attenuation: Attenuation::new(1.0, 0.1, 0.01),
                ..default()
            },
            Transform::from_xyz(1.0, 2.0, 3.0),
        ))
        .id();
    // A parent that moves and scales the spot light: the gathered position
    // and direction come from the GlobalTransform, the direction normalized.
    let parent = app
        .world_mut()
        .spawn(Transform::from_xyz(0.0, 1.0, 0.0).with_scale(Vec3::splat(3.0)))
        .id();
    let spot = app
        .world_mut()
        .spawn((
            PhongSpotLight {
                exponent: 4.0,
                cutoff_angle: 60f32.to_radians(),
                ambient_color: Color::linear_rgb(0.1, 0.1, 0.1),
                specular_color: Some(Color::linear_rgb(0.0, 1.0, 0.0)),
                ..default()
            },
            Transform::from_xyz(1.0, 0.0, 0.0).looking_to(Vec3::new(0.0, -1.0, -1.0), Vec3::Y),
            ChildOf(parent),
        ))
        .id();
    app.update();

    let g = gathered(&app);
    assert_eq!(g.entities(), [point, spot]);
    let p = &g.lights()[0];
    assert_eq!(p.kind, LightKind::Point);
    assert_close3(p.position, Vec3::new(1.0, 2.0, 3.0), 1e-6);
    // I0 = colour * intensity = (2, 1, 0.5) for both terms.
    assert_close3(p.diffuse, Vec3::new(2.0, 1.0, 0.5), 1e-6);
    assert_close3(p.specular, Vec3::new(2.0, 1.0, 0.5), 1e-6);
    assert_eq!(p.attenuation, Vec3::new(1.0, 0.1, 0.01));

    let s = &g.lights()[1];
    assert_eq!(s.kind, LightKind::Spot);
    // Parent at (0,1,0) scaled by 3: child (1,0,0) -> (3,1,0).
    assert_close3(s.position, Vec3::new(3.0, 1.0, 0.0), 1e-5);
    // (0,-1,-1)/sqrt 2, unit length despite the scale of 3.
    assert_close3(s.direction, Vec3::new(0.0, -1.0, -1.0) / 2f32.sqrt(), 1e-5);
    assert_close(s.spot_cos_cutoff, 0.5, 1e-6);
    assert_eq!(s.spot_exponent, 4.0);
    assert_close3(s.ambient, Vec3::splat(0.1), 1e-6);
    assert_close3(s.diffuse, Vec3::ONE, 1e-6);
    assert_close3(s.specular, Vec3::new(0.0, 1.0, 0.0), 1e-6);
}

#[test]
fn hidden_lights_and_disabled_types_are_left_out() {
    let mut app = app();
    let visible = app
        .world_mut()
        .spawn((PhongDirectionalLight::default(), Transform::default()))
        .id();
    app.world_mut()
        .spawn((PhongDirectionalLight::default(), Visibility::Hidden));
    // A light under a hidden parent is hidden too.
    let hidden_parent = app
        .world_mut()
        .spawn((Transform::default(), Visibility::Hidden))
        .id();
    app.world_mut()
        .spawn((PhongPointLight::default(), ChildOf(hidden_parent)));
    let spot = app.world_mut().spawn(PhongSpotLight::default()).id();
    app.update();
    assert_eq!(gathered(&app).entities(), [visible, spot]);

    tap(&mut app, KeyCode::Digit3);
    app.update();
    assert_eq!(
        gathered(&app).entities(),
        vec![visible],
        "spot lights are off"
    );
    tap(&mut app, KeyCode::Digit1);
    app.update();
    assert!(
        gathered(&app).lights().is_empty(),
        "directional lights are off too"
    );
}

#[test]
fn lights_past_capacity_are_dropped() {
    let mut app = app_with(PhongLightingPlugin { max_lights: 2 });
    for x in 0..3 {
        app.world_mut().spawn((
            PhongPointLight::default(),
            Transform::from_xyz(x as f32, 0.0, 0.0),
        ));
    }
    app.update();
    let g = gathered(&app);
    assert_eq!(g.lights().len(), 2);
    assert_eq!(g.dropped(), 1);
    assert_eq!(g.capacity(), 2);
}

#[test]
fn gathered_values_are_sanitized() {
    let mut app = app();
    app.world_mut().spawn((
        PhongSpotLight {
            intensity: f32::NAN,
            attenuation: Attenuation::new(0.0, 0.0, 0.0),
            cutoff_angle: 3.0,
            ..default()
        },
        Transform::default().with_scale(Vec3::ZERO),
    ));
    app.update();
    let l = &gathered(&app).lights()[0];
    assert_eq!(l.diffuse, Vec3::ZERO);
    assert_eq!(l.attenuation, Vec3::X);
    assert_eq!(l.spot_cos_cutoff, 0.0);
    assert_eq!(l.direction, Vec3::NEG_Y);
}

#[test]
fn settings_and_toggles_reach_the_gathered_lighting() {
    let mut app = app();
    app.insert_resource(PhongGlobalLighting {
        ambient: Color::srgb(0.5, 0.5, 0.5),
        two_sided: true,
        color_space: PhongColorSpace::Display,
        viewer: ViewerModel::Infinite,
        color_control: ColorControl::SingleColor,
    });
    tap(&mut app, KeyCode::Digit6);
    app.update();
    let g = gathered(&app);
    // Display space: srgb(0.5) is used as written.
    assert_eq!(g.lighting().global_ambient, Vec3::splat(0.5));
    assert!(g.lighting().two_sided);
    assert_eq!(g.lighting().viewer, ViewerModel::Infinite);
    assert!(!g.lighting().toggles.specular);
    let gpu = g.to_gpu(&LightGrid::default());
    assert_eq!(
        gpu.flags,
        flags::AMBIENT
            | flags::DIFFUSE
            | flags::EMISSIVE
            | flags::SHADOWS
            | flags::TWO_SIDED
            | flags::INFINITE_VIEWER
    );
    // The colour space is no flag: it chooses the shader variant
    // (`PHONG_DISPLAY_SPACE`).
    let scene_key = |app: &App| {
        bevy_phong::PhongSceneKey::of(
            app.world().resource::<PhongShading>(),
            app.world().get_resource::<PhongGlobalLighting>(),
            None,
        )
    };
    assert!(scene_key(&app).display_space());

    // Linear space: ((0.5 + 0.055) / 1.055)^2.4 = 0.214041.
    app.world_mut()
        .resource_mut::<PhongGlobalLighting>()
        .color_space = PhongColorSpace::Linear;
    app.update();
    assert_close3(
        gathered(&app).lighting().global_ambient,
        Vec3::splat(0.214_041),
        1e-5,
    );
    assert!(!scene_key(&app).display_space());
}

#[test]
fn unchanged_lights_do_not_mark_the_resource_changed() {
    let mut app = app();
    app.world_mut().spawn(PhongPointLight::default());
    app.update();
    app.update();
    let tick = app
        .world()
        .resource_ref::<PhongGatheredLights>()
        .last_changed();
    app.update();
    assert_eq!(
        app.world()
            .resource_ref::<PhongGatheredLights>()
            .last_changed(),
        tick
    );
}

fn read_f32(bytes: &[u8], offset: usize) -> f32 {
    f32::from_le_bytes(bytes[offset..offset + 4].try_into().unwrap())
}

fn read_u32(bytes: &[u8], offset: usize) -> u32 {
    u32::from_le_bytes(bytes[offset..offset + 4].try_into().unwrap())
}

/// An app that also encodes the gathered lights for the GPU (what
/// `PhongPlugin` adds to the main world, without a renderer).
fn upload_app(max_lights: usize) -> App {
    let mut app = app_with(PhongLightingPlugin { max_lights });
    app.init_resource::<PhongLightUpload>().add_systems(
        PostUpdate,
        upload_phong_lights.after(PhongSystems::GatherLights),
    );
    app
}

#[test]
fn upload_writes_the_wgsl_layout() {
    // The buffer the shader reads, decoded with the WGSL (std430) layout worked
    // out by hand from `phong_types.wgsl`:
    // PhongLights: ambient vec3 @0, count u32 @12, grid_origin vec3 @16,
    // grid_inverse_cell_size @28, grid_dims vec3<u32> @32, flags @44,
    // grid_global_offset @48, grid_global_count @52, grid_global_points @56,
    // grid_global_directionals @60, point_lights @64, directional_lights @68,
    // shadow_slots vec2<u32> @72, caster_counts vec4<u32> @80, caster_lights
    // array<vec4<u32>, 4> @96 (64 bytes), lights @160 (array of a 16-aligned
    // struct).
    // PhongLight, stride 96: position @0, kind @12, direction @16,
    // spot_exponent @28, ambient @32, spot_cos_cutoff @44, diffuse @48,
    // constant @60, specular @64, linear @76, quadratic @80, range @84,
    // window_inverse_range @88, shadow @92 (size 96).
    let mut app = upload_app(4);
    app.world_mut().spawn((
        PhongSpotLight {
            color: Color::linear_rgb(0.25, 0.5, 0.75),
            attenuation: Attenuation::new(1.0, 0.5, 0.25),
            exponent: 2.0,
            ..default()
        },
        Transform::from_xyz(1.0, 2.0, 3.0).looking_to(Vec3::NEG_Y, Vec3::X),
    ));
    app.update();

    let bytes = app.world().resource::<PhongLightUpload>().lights.clone();
    // Only what is in use is uploaded: not the 4 lights of the capacity.
    assert_eq!(bytes.len(), 160 + 96, "header plus the one light");
    assert_eq!(read_u32(&bytes, 12), 1, "count");
    // Ambient, diffuse, specular, emissive (bits 0 to 3) and shadows (bit 7).
    assert_eq!(
        read_u32(&bytes, 44),
        0b1000_1111,
        "ambient|diffuse|specular|emissive|shadows"
    );
    // One light (fewer than 16 with a finite reach): no grid, the global
    // list holds every light.
    assert_eq!(read_u32(&bytes, 32), 0, "no grid");
    assert_eq!(read_u32(&bytes, 52), 1, "global count");
    // The one light is a spot light: no point or directional light, on the
    // global list or in the buffer.
    assert_eq!(read_u32(&bytes, 56), 0, "global points");
    assert_eq!(read_u32(&bytes, 60), 0, "global directionals");
    assert_eq!(read_u32(&bytes, 64), 0, "point lights");
    assert_eq!(read_u32(&bytes, 68), 0, "directional lights");
    // Default global ambient srgb(0.2) in linear space: ((0.2+0.055)/1.055)^2.4 = 0.033105.
    assert_close(read_f32(&bytes, 0), 0.033_105, 1e-5);
    let light = 160;
    assert_eq!(
        [
            read_f32(&bytes, light),
            read_f32(&bytes, light + 4),
            read_f32(&bytes, light + 8)
        ],
        [1.0, 2.0, 3.0]
    );
    assert_eq!(read_u32(&bytes, light + 12), 2, "kind spot");
    assert_close(read_f32(&bytes, light + 20), -1.0, 1e-6);
    assert_eq!(read_f32(&bytes, light + 28), 2.0, "exponent");
    assert_eq!(read_f32(&bytes, light + 44), 0.0, "cos 90 degrees");
    assert_eq!(
        [
            read_f32(&bytes, light + 48),
            read_f32(&bytes, light + 52),
            read_f32(&bytes, light + 56)
        ],
        [0.25, 0.5, 0.75]
    );
    assert_eq!(read_f32(&bytes, light + 60), 1.0, "kc");
    assert_eq!(read_f32(&bytes, light + 64), 0.25, "specular r");
    assert_eq!(read_f32(&bytes, light + 76), 0.5, "kl");
    assert_eq!(read_f32(&bytes, light + 80), 0.25, "kq");
    // range @84: one light gets the whole linear cut-off t = 1/(2*255*12.92)
    // = 1.51763e-4; M = largest channel of diffuse + specular = 0.75 + 0.75 = 1.5;
    // 1 + 0.5 d + 0.25 d^2 = 1.5 / t = 9883.8 -> d = 197.827.
    crate::assert_close(read_f32(&bytes, light + 84), 197.827, 1e-2);
    // window_inverse_range @88: the light does not fade out.
    assert_eq!(read_f32(&bytes, light + 88), 0.0);
}

#[test]
#[cfg_attr(
    feature = "uniform_buffers",
    ignore = "worked out for the storage buffers' grid limits"
)]
fn upload_writes_the_light_grid() {
    // 16 bulbs of range 1 at x = 0, 4, ..., 60 and a sun, worked out by hand:
    // the box the bulbs reach is (-1, -1, -1) to (61, 1, 1), volume 248; 16 384
    // cells would have side cbrt(248 / 16384) = 0.247, less than a quarter of
    // the mean reach: side 0.25, margin 1e-3 * 0.25 + 1e-5 * 61 = 0.00086,
    // ceil(62.0017 / 0.25) = 249 by ceil(2.0017 / 0.25) = 9 by 9 = 20 169
    // cells: too many. Side 0.375, margin m = 0.000375 + 0.00061 = 0.000985:
    // ceil(62.002 / 0.375) = 166 by ceil(2.002 / 0.375) = 6 by 6 = 5976 cells,
    // the table 3 x 5976 = 17 928 words long; the bulbs' boxes (at most 7 x 6
    // x 6 cells each, 4032 in all) fit the 65 536 indices.
    let mut app = upload_app(32);
    for i in 0..16 {
        app.world_mut().spawn((
            PhongPointLight {
                range: Some(1.0),
                ..default()
            },
            Transform::from_xyz(4.0 * i as f32, 0.0, 0.0),
        ));
    }
    app.world_mut().spawn(PhongDirectionalLight::default());
    app.update();

    let upload = app.world().resource::<PhongLightUpload>();
    let header = &upload.lights;
    assert_eq!(read_u32(header, 12), 17, "count");
    for axis in 0..3 {
        assert_close(read_f32(header, 16 + 4 * axis), -1.000985, 1e-5);
    }
    assert_close(read_f32(header, 28), 1.0 / 0.375, 1e-5);
    assert_eq!(
        [
            read_u32(header, 32),
            read_u32(header, 36),
            read_u32(header, 40)
        ],
        [166, 6, 6]
    );
    // The global list (the sun, gathered after the point lights: index 16)
    // right after the table: no point light on it, one directional light.
    assert_eq!(read_u32(header, 48), 17_928, "global offset");
    assert_eq!(read_u32(header, 52), 1, "global count");
    assert_eq!(read_u32(header, 56), 0, "global points");
    assert_eq!(read_u32(header, 60), 1, "global directionals");
    // In the buffer: 16 point lights, then 1 directional light.
    assert_eq!(read_u32(header, 64), 16, "point lights");
    assert_eq!(read_u32(header, 68), 1, "directional lights");

    let word = |i: usize| upload.grid[i];
    assert_eq!(word(17_928), 16, "the sun");
    // The origin (0, 0, 0) is in cell floor(1.000985 / 0.375) = 2 along each
    // axis: index 2 + 166 * (2 + 6 * 2) = 2326, table words 6978 to 6980
    // (start, point lights, spot lights). Only bulb 0 reaches it (the cell
    // ends at x = 0.124; bulb 1 is 3.876 units from it).
    let (start, points, spots) = (word(6978) as usize, word(6979), word(6980));
    assert_eq!((points, spots), (1, 0));
    assert_eq!(word(start), 0);
    // x = 30 is halfway between bulbs 7 and 8: cell floor(31.000985 / 0.375)
    // = 82, x in [29.749, 30.124], 1.749 and 1.876 from them: index
    // 82 + 2324 = 2406, empty.
    assert_eq!((word(3 * 2406 + 1), word(3 * 2406 + 2)), (0, 0));
}
