//! Which shadowed lights cast when more ask than a device holds: the
//! limits worked out by hand, the rule (directional lights first, then the
//! nearest to the camera), re-chosen as the camera moves, warned once.

use bevy::prelude::*;
use bevy_phong::{
    PhongGatheredLights, PhongPlugin, PhongPointLight, PhongShadowCasters, PhongShadowStandIn,
    tools::shadows::{CasterLimits, CasterMap, CasterRequest, choose_casters},
};
use bevy_phong_scanline::headless::cpu_only_plugins;

const MIB: u64 = 1 << 20;

/// Bevy's default map sizes (cube 1024, cascades and spots 2048), a device
/// of 2048 layers, the default budget of 512 MiB.
fn default_limits() -> CasterLimits {
    CasterLimits::new(2048, 1024, 2048, 512 * MIB)
}

fn entities(n: u32) -> Vec<Entity> {
    (1..=n).map(|i| Entity::from_raw_u32(i).unwrap()).collect()
}

fn request(entity: Entity, map: CasterMap, distance: f32) -> CasterRequest {
    CasterRequest {
        entity,
        map,
        distance,
    }
}

#[test]
fn the_limits_by_hand() {
    let limits = default_limits();
    // A cube map: 6 faces of 1024 x 1024 texels of 4 bytes = 25 165 824
    // bytes (24 MiB); a cascade or spot map: 2048 x 2048 x 4 = 16 777 216
    // (16 MiB). 2048 layers hold 2048 / 6 = 341 cube maps.
    assert_eq!(limits.cube_bytes, 25_165_824);
    assert_eq!(limits.layer_bytes, 16_777_216);
    assert_eq!(limits.cube_maps, 341);
    assert_eq!(limits.array_layers, 2048);
    // The caster table's 16, Bevy's 10 directional lights of 4 cascades.
    assert_eq!(limits.casters, 16);
    assert_eq!(limits.directional, 10);
    assert_eq!(limits.cascades_per_light, 4);
    // The app's own lights take theirs: 2 cube maps, 3 spot maps and 4
    // directional lights of which 1 has maps (4 layers).
    let less = limits.less_app_lights(2, 3, 4, 1);
    assert_eq!(less.cube_maps, 339);
    assert_eq!(less.directional, 6);
    assert_eq!(less.array_layers, 2048 - 3 - 4);
}

#[test]
fn directional_lights_first_then_the_nearest_to_the_camera() {
    let e = entities(5);
    // e[2] and e[4] are as near: Bevy's order of entities decides.
    let (tied_first, tied_second) = (e[2].min(e[4]), e[2].max(e[4]));
    let mut requests = vec![
        request(e[0], CasterMap::Cube, 5.0),
        request(e[1], CasterMap::Cube, 1.0),
        request(e[2], CasterMap::Spot, 3.0),
        request(e[3], CasterMap::Directional { cascades: 4 }, 100.0),
        request(e[4], CasterMap::Spot, 3.0),
    ];
    let limits = CasterLimits {
        casters: 3,
        ..default_limits()
    };
    assert_eq!(
        choose_casters(&mut requests, &limits),
        [e[3], e[1], tied_first]
    );
    let limits = CasterLimits {
        casters: 5,
        ..default_limits()
    };
    assert_eq!(
        choose_casters(&mut requests, &limits),
        [e[3], e[1], tied_first, tied_second, e[0]]
    );
}

#[test]
fn a_hundred_bulbs_give_sixteen_casters() {
    // 100 shadowed bulbs at distances 1..100: the caster table holds 16,
    // the nearest; their cube maps are 16 x 24 = 384 MiB, within 512.
    let e = entities(100);
    let mut requests: Vec<_> = e
        .iter()
        .rev()
        .enumerate()
        .map(|(i, &entity)| request(entity, CasterMap::Cube, 100.0 - i as f32))
        .collect();
    let chosen = choose_casters(&mut requests, &default_limits());
    assert_eq!(chosen, e[..16]);
}

#[test]
fn the_budget_bounds_the_bytes() {
    // 40 shadowed suns of 4 cascades: 64 MiB each, 512 / 64 = 8 fit the
    // budget (Bevy would hold 10). Directional lights go in Bevy's order of
    // entities.
    let mut e = entities(40);
    e.sort();
    let mut suns: Vec<_> = e
        .iter()
        .map(|&entity| request(entity, CasterMap::Directional { cascades: 4 }, 0.0))
        .collect();
    assert_eq!(choose_casters(&mut suns, &default_limits()), e[..8]);
    // With a budget of 4 GiB Bevy's 10 directional lights are the bound.
    let large = CasterLimits {
        max_bytes: 4096 * MIB,
        ..default_limits()
    };
    assert_eq!(choose_casters(&mut suns, &large), e[..10]);
    // A sun of one cascade costs 16 MiB: 10 of them fit 512 MiB.
    let mut thin: Vec<_> = e
        .iter()
        .map(|&entity| request(entity, CasterMap::Directional { cascades: 1 }, 0.0))
        .collect();
    assert_eq!(choose_casters(&mut thin, &default_limits()), e[..10]);
    // 60 MiB: two bulbs (48 MiB), then neither a third bulb (72) nor a spot
    // map (64) fits; a nearer spot taken first leaves room for 1 bulb
    // (16 + 24 = 40, + 24 = 64 > 60).
    let small = CasterLimits {
        max_bytes: 60 * MIB,
        ..default_limits()
    };
    let mut mixed = vec![
        request(e[0], CasterMap::Cube, 1.0),
        request(e[1], CasterMap::Cube, 2.0),
        request(e[2], CasterMap::Spot, 3.0),
        request(e[3], CasterMap::Cube, 4.0),
    ];
    assert_eq!(choose_casters(&mut mixed, &small), [e[0], e[1]]);
    mixed[2].distance = 0.5;
    assert_eq!(choose_casters(&mut mixed, &small), [e[2], e[0]]);
}

#[test]
fn the_device_s_layers_bound_the_maps() {
    // 12 layers: 2 cube maps; a sun's 4 cascades leave 8 layers for spot
    // maps, a second sun 4.
    let limits = CasterLimits::new(12, 1024, 2048, 4096 * MIB);
    assert_eq!(limits.cube_maps, 2);
    let e = entities(8);
    let mut bulbs: Vec<_> = (0..3)
        .map(|i| request(e[i], CasterMap::Cube, i as f32))
        .collect();
    assert_eq!(choose_casters(&mut bulbs, &limits), e[..2]);
    let mut lights = vec![request(e[0], CasterMap::Directional { cascades: 4 }, 0.0)];
    lights.extend((1..8).map(|i| request(e[i], CasterMap::Spot, i as f32)));
    let chosen = choose_casters(&mut lights, &limits);
    // The sun, then 7 spot maps in the 8 layers it leaves.
    assert_eq!(chosen, e[..8]);
    lights.push(request(
        Entity::from_raw_u32(99).unwrap(),
        CasterMap::Directional { cascades: 4 },
        0.0,
    ));
    let chosen = choose_casters(&mut lights, &limits);
    // Two suns: 8 layers, 4 left for the 4 nearest spots.
    assert_eq!(chosen.len(), 2 + 4);
    assert_eq!(chosen[2..], e[1..5]);
}

#[test]
fn the_nearest_bulbs_cast_and_are_chosen_again_as_the_camera_moves() {
    crate::warnings::counting(|warnings| {
        let mut app = App::new();
        app.add_plugins((cpu_only_plugins(), PhongPlugin::default()));
        crate::warnings::single_threaded(&mut app);
        app.finish();
        app.cleanup();
        // 30 shadowed bulbs along x = 1, 2, ..., 30, one unshadowed.
        let bulbs: Vec<Entity> = (1..=30)
            .map(|x| {
                app.world_mut()
                    .spawn((
                        PhongPointLight {
                            shadows: true,
                            intensity: 0.01,
                            ..default()
                        },
                        Transform::from_xyz(x as f32, 3.0, 0.0),
                    ))
                    .id()
            })
            .collect();
        app.world_mut().spawn((
            PhongPointLight::default(),
            Transform::from_xyz(0.5, 3.0, 0.0),
        ));
        let camera = app
            .world_mut()
            .spawn((Camera3d::default(), Transform::from_xyz(0.0, 3.0, 0.0)))
            .id();
        let casting = |app: &mut App| {
            // The gathered lights (what the shader and the CPU renderer
            // read) cast as chosen. (No renderer here, so no stand-in: the
            // GPU test in `shadows` counts those.)
            app.update();
            let world = app.world_mut();
            let stand_ins = world.query::<&PhongShadowStandIn>().iter(world).count();
            assert_eq!(stand_ins, 0);
            let gathered = world.resource::<PhongGatheredLights>();
            let mut gathered: Vec<Entity> = gathered
                .casters()
                .iter()
                .map(|&i| gathered.entities()[i as usize])
                .collect();
            gathered.sort();
            let casters = world.resource::<PhongShadowCasters>();
            assert_eq!(casters.asked(), 30);
            assert_eq!(casters.len(), 16);
            assert!(gathered.iter().all(|&e| casters.casts(e)));
            gathered
        };
        // The first frame's lights are not visible yet (visibility is
        // propagated after the choice): none casts.
        app.update();
        // At x = 0 the bulbs at 1..=16 are the nearest.
        let mut near: Vec<Entity> = bulbs[..16].to_vec();
        near.sort();
        assert_eq!(casting(&mut app), near);
        // At x = 31: 15..=30.
        app.world_mut()
            .entity_mut(camera)
            .insert(Transform::from_xyz(31.0, 3.0, 0.0));
        app.update();
        let mut far: Vec<Entity> = bulbs[14..].to_vec();
        far.sort();
        assert_eq!(casting(&mut app), far);
        // One warning of the cap, however many frames (beside the one that
        // Gouraud shades only 4 casters with their shadows).
        let messages = warnings.messages();
        let cap = messages
            .iter()
            .filter(|m| m.contains("30 lights cast shadows; 16 do") && m.contains("nearest"))
            .count();
        assert_eq!(cap, 1, "warned once: {messages:#?}");
    });
}
