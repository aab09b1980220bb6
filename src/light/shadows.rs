//! Shadows: where a light's visibility `S` (`SPEC.md` §7) comes from on the
//! GPU.
//!
//! Bevy renders the shadow maps. Every Phong light with `shadows` on gets a
//! *stand-in*: a child entity carrying a Bevy light of zero intensity (it
//! lights nothing) with `shadow_maps_enabled` and the Phong light's biases:
//! - a point light: a `PointLight` (a cube map);
//! - a spot light: a `SpotLight` whose cone is the cut-off, or a `PointLight`
//!   cube where the cut-off is wider than [`CUBE_SPOT_CUTOFF`] (a spot's
//!   single map cannot cover the course's 90° spot, and beyond about 63° a
//!   cube face has the finer texels);
//! - a directional light: a `DirectionalLight` with cascades (the Phong
//!   light's entity's `CascadeShadowConfig` if it has one, else Bevy's
//!   default).
//!
//! So Bevy culls and draws the casters (`NotShadowCaster` honoured,
//! alpha-masked materials cut out by their prepass), sizes the maps
//! (`PointLightShadowMap`, `DirectionalLightShadowMap`) and filters them (the
//! camera's `ShadowFilteringMethod`: `Hardware2x2`, `Gaussian` (Bevy's
//! default) or `Temporal`); [`PhongMaterial`](crate::PhongMaterial) samples
//! them with `bevy_pbr::shadows`. A stand-in's point or spot light reaches
//! the Phong light's `range` (or, unranged, where its attenuation has fallen
//! below what one output step can show), and it is on the Phong light's
//! `RenderLayers`, or on every layer a camera renders where the Phong light
//! has none.
//!
//! While shadows are toggled off scene-wide
//! ([`LightingToggle::Shadows`](crate::LightingToggle::Shadows), key `H`)
//! there are no stand-ins, so no map is rendered for a Phong light.
//!
//! An entity with both a Bevy light and a Phong light of the same kind (what
//! [`PhongBevyLightsPlugin`](crate::interop::bevy_lights::PhongBevyLightsPlugin)
//! makes) gets no stand-in: the Bevy light's own shadow map is used, with its
//! own settings.
//!
//! Stand-ins are ordinary Bevy lights: `Query<&PointLight>` sees them; filter
//! them out with `Without<PhongShadowStandIn>`. Their cost to
//! `StandardMaterial` meshes is a shadow lookup per fragment they reach.

use bevy::{
    camera::visibility::RenderLayers,
    ecs::entity::EntityHashMap,
    light::{CascadeShadowConfig, DirectionalLight, PointLight, SpotLight},
    prelude::*,
};

use super::{PhongDirectionalLight, PhongPointLight, PhongSpotLight};
use crate::reference;

/// Spot lights whose cut-off is wider than this (radians, 60°) cast from a
/// cube map instead of a spot map: `2 tan(cutoff)` over the spot map's 2048
/// texels is coarser than the cube's 2 over 1024 from about 63.4°, and a
/// spot map cannot reach 90°.
pub const CUBE_SPOT_CUTOFF: f32 = core::f32::consts::FRAC_PI_3;

/// How far a stand-in of an unranged point or spot light reaches at most
/// (world units): its shadow map is culled beyond it.
pub const MAX_STAND_IN_RANGE: f32 = 1.0e4;

/// Marks the Bevy light that renders a Phong light's shadow maps (see the
/// module docs); `light` is the Phong light's entity, its parent.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq, Reflect)]
#[reflect(Component, Debug, Clone, PartialEq)]
pub struct PhongShadowStandIn {
    /// The Phong light it stands in for.
    pub light: Entity,
}

/// Which Bevy light a stand-in is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum StandInKind {
    Cube,
    Spot { cutoff: f32 },
    Directional,
}

/// Everything a stand-in is made from, to see whether it must change.
#[derive(Debug, Clone, PartialEq)]
struct StandInParams {
    kind: StandInKind,
    range: f32,
    depth_bias: f32,
    normal_bias: f32,
    layers: RenderLayers,
    cascades: Option<(Vec<f32>, f32, f32)>,
}

impl StandInParams {
    /// The Bevy light with these parameters.
    fn spawn(&self, commands: &mut Commands, light: Entity) -> Entity {
        let mut stand_in = commands.spawn((
            PhongShadowStandIn { light },
            Transform::IDENTITY,
            self.layers.clone(),
            ChildOf(light),
        ));
        match self.kind {
            StandInKind::Cube => {
                stand_in.insert(PointLight {
                    color: Color::BLACK,
                    intensity: 0.0,
                    range: self.range,
                    radius: 0.0,
                    shadow_maps_enabled: true,
                    shadow_depth_bias: self.depth_bias,
                    shadow_normal_bias: self.normal_bias,
                    ..default()
                });
            }
            StandInKind::Spot { cutoff } => {
                stand_in.insert(SpotLight {
                    color: Color::BLACK,
                    intensity: 0.0,
                    range: self.range,
                    radius: 0.0,
                    shadow_maps_enabled: true,
                    shadow_depth_bias: self.depth_bias,
                    shadow_normal_bias: self.normal_bias,
                    inner_angle: cutoff,
                    outer_angle: cutoff,
                    ..default()
                });
            }
            StandInKind::Directional => {
                let mut config = CascadeShadowConfig::default();
                if let Some((bounds, overlap, minimum)) = &self.cascades {
                    config = CascadeShadowConfig {
                        bounds: bounds.clone(),
                        overlap_proportion: *overlap,
                        minimum_distance: *minimum,
                    };
                }
                stand_in.insert((
                    DirectionalLight {
                        color: Color::BLACK,
                        illuminance: 0.0,
                        shadow_maps_enabled: true,
                        shadow_depth_bias: self.depth_bias,
                        shadow_normal_bias: self.normal_bias,
                        ..default()
                    },
                    config,
                ));
            }
        }
        stand_in.id()
    }
}

/// A bias as the stand-in takes it: finite and `>= 0`, else Bevy's default.
fn bias(value: f32, default: f32) -> f32 {
    if value.is_finite() && value >= 0.0 {
        value
    } else {
        default
    }
}

/// How far a stand-in of a point or spot light reaches: the range, or where
/// the attenuated light falls below one output step (see the module docs).
fn stand_in_range(range: Option<f32>, attenuation: crate::Attenuation, peak: f32) -> f32 {
    let reach = match range {
        Some(r) if r.is_finite() && r > 0.0 => r,
        _ => {
            let light = reference::Light {
                attenuation: Vec3::new(
                    attenuation.constant,
                    attenuation.linear,
                    attenuation.quadratic,
                ),
                diffuse: Vec3::splat(peak.max(0.0)),
                specular: Vec3::ZERO,
                ..default()
            };
            reference::cutoff_range(&light, reference::LINEAR_CUTOFF)
        }
    };
    if reach.is_finite() {
        reach.clamp(1.0e-3, MAX_STAND_IN_RANGE)
    } else {
        MAX_STAND_IN_RANGE
    }
}

/// The largest linear channel of a light's colours times its intensity.
fn peak_intensity(intensity: f32, colors: [Option<Color>; 3]) -> f32 {
    colors
        .into_iter()
        .flatten()
        .map(|c| {
            let c = c.to_linear();
            c.red.max(c.green).max(c.blue)
        })
        .fold(0.0f32, f32::max)
        * intensity
}

/// What [`sync_shadow_stand_ins`] keeps: each Phong light's stand-in and
/// what it was made from.
#[derive(Default)]
pub(crate) struct StandIns {
    by_light: EntityHashMap<(Entity, StandInParams)>,
    wanted: EntityHashMap<StandInParams>,
}

type PhongLights<'w, 's, L, B> = Query<
    'w,
    's,
    (Entity, &'static L, Option<&'static RenderLayers>, Has<B>),
    Without<PhongShadowStandIn>,
>;

/// Spawns, updates and despawns the stand-ins (see the module docs): one
/// per Phong light with `shadows` on and no Bevy light of its kind on its
/// entity.
///
/// Runs in `PostUpdate`, before transform propagation, so that a new
/// stand-in is placed, culled and drawn into on its first frame.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sync_shadow_stand_ins(
    mut commands: Commands,
    points: PhongLights<PhongPointLight, PointLight>,
    spots: PhongLights<PhongSpotLight, SpotLight>,
    directionals: PhongLights<PhongDirectionalLight, DirectionalLight>,
    cascades: Query<&CascadeShadowConfig, Without<PhongShadowStandIn>>,
    cameras: Query<Option<&RenderLayers>, With<Camera>>,
    toggles: Res<crate::LightingToggles>,
    existing: Query<(), With<PhongShadowStandIn>>,
    mut state: Local<StandIns>,
    mut map: ResMut<crate::render::ShadowStandInMap>,
) {
    // Every layer a camera renders: where a light without layers casts.
    let camera_layers = cameras.iter().fold(RenderLayers::none(), |all, layers| {
        all.union(layers.unwrap_or(&RenderLayers::default()))
    });
    let camera_layers = if camera_layers == RenderLayers::none() {
        RenderLayers::default()
    } else {
        camera_layers
    };
    let layers_of = |layers: Option<&RenderLayers>| layers.unwrap_or(&camera_layers).clone();
    let state = &mut *state;
    state.wanted.clear();
    // Shadows toggled off: no light wants a map.
    let on = toggles.0.shadows;
    for (entity, light, layers, bridged) in &points {
        if on && light.shadows && !bridged {
            let peak = peak_intensity(
                light.intensity,
                [Some(light.color), light.diffuse_color, light.specular_color],
            );
            state.wanted.insert(
                entity,
                StandInParams {
                    kind: StandInKind::Cube,
                    range: stand_in_range(light.range, light.attenuation, peak),
                    depth_bias: bias(
                        light.shadow_depth_bias,
                        PointLight::DEFAULT_SHADOW_DEPTH_BIAS,
                    ),
                    normal_bias: bias(
                        light.shadow_normal_bias,
                        PointLight::DEFAULT_SHADOW_NORMAL_BIAS,
                    ),
                    layers: layers_of(layers),
                    cascades: None,
                },
            );
        }
    }
    for (entity, light, layers, bridged) in &spots {
        if on && light.shadows && !bridged {
            let peak = peak_intensity(
                light.intensity,
                [Some(light.color), light.diffuse_color, light.specular_color],
            );
            let cutoff = if light.cutoff_angle.is_finite() {
                light.cutoff_angle
            } else {
                crate::light::DEFAULT_SPOT_CUTOFF
            };
            let kind = if cutoff > CUBE_SPOT_CUTOFF {
                StandInKind::Cube
            } else {
                StandInKind::Spot {
                    cutoff: cutoff.max(1.0e-3),
                }
            };
            state.wanted.insert(
                entity,
                StandInParams {
                    kind,
                    range: stand_in_range(light.range, light.attenuation, peak),
                    depth_bias: bias(
                        light.shadow_depth_bias,
                        SpotLight::DEFAULT_SHADOW_DEPTH_BIAS,
                    ),
                    normal_bias: bias(
                        light.shadow_normal_bias,
                        SpotLight::DEFAULT_SHADOW_NORMAL_BIAS,
                    ),
                    layers: layers_of(layers),
                    cascades: None,
                },
            );
        }
    }
    for (entity, light, layers, bridged) in &directionals {
        if on && light.shadows && !bridged {
            let cascades = cascades
                .get(entity)
                .ok()
                .map(|c| (c.bounds.clone(), c.overlap_proportion, c.minimum_distance));
            state.wanted.insert(
                entity,
                StandInParams {
                    kind: StandInKind::Directional,
                    range: f32::INFINITY,
                    depth_bias: bias(
                        light.shadow_depth_bias,
                        DirectionalLight::DEFAULT_SHADOW_DEPTH_BIAS,
                    ),
                    normal_bias: bias(
                        light.shadow_normal_bias,
                        DirectionalLight::DEFAULT_SHADOW_NORMAL_BIAS,
                    ),
                    layers: layers_of(layers),
                    cascades,
                },
            );
        }
    }

    // Stand-ins no longer wanted, or made from other parameters, go (a
    // despawned light took its child with it).
    state.by_light.retain(|light, (stand_in, params)| {
        let keep = state.wanted.get(light) == Some(params);
        if !keep && existing.contains(*stand_in) {
            commands.entity(*stand_in).despawn();
        }
        keep && existing.contains(*stand_in)
    });
    for (light, params) in state.wanted.drain() {
        if let bevy::platform::collections::hash_map::Entry::Vacant(slot) =
            state.by_light.entry(light)
        {
            let stand_in = params.spawn(&mut commands, light);
            slot.insert((stand_in, params));
        }
    }
    // What the render world reads to find each light's shadow maps.
    let differs = map.0.len() != state.by_light.len()
        || state
            .by_light
            .iter()
            .any(|(light, (stand_in, _))| map.0.get(light) != Some(stand_in));
    if differs {
        map.0.clear();
        map.0.extend(
            state
                .by_light
                .iter()
                .map(|(&light, (stand_in, _))| (light, *stand_in)),
        );
    }
}
