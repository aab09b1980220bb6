//! Bevy's own lights light [`PhongMaterial`](crate::PhongMaterial): an
//! existing Bevy scene (and glTF lights spawned by Bevy's loader) needs no
//! rewrite.
//!
//! With [`PhongBevyLightsPlugin`], every entity with a `PointLight`,
//! `SpotLight` or `DirectionalLight` also gets the equivalent Phong light
//! (kept up to date, removed with it), and Bevy's ambient light
//! (`GlobalAmbientLight`, or an `AmbientLight` on the camera) sets
//! [`PhongGlobalLighting::ambient`]. The Phong light is an ordinary
//! component on the same entity, so visibility works as for Bevy's lights.
//! `RenderLayers` are not honoured per mesh: one light buffer serves every
//! view (a light whose layers miss the first camera's is left out).
//!
//! # The unit conversion
//!
//! Bevy's lights are photometric (lumens, lux, cd/m²) and its camera
//! multiplies what it renders by the exposure `E = 2^-ev100 / 1.2`
//! (`Exposure`, EV100 9.7 by default). A white Lambertian surface lit head
//! on by Bevy's point light of `Φ` lumens at distance `d` shows
//! `E × (1 / π) × (Φ / 4π) / d²`, so the textbook light that shows the same
//! ([`phong_point_light`]) is:
//!
//! | Phong | from Bevy |
//! |---|---|
//! | `I0` (point, spot) | `E × (Φ / 4π) / π` (candela times the exposure over π) |
//! | `I0` (directional) | `E × illuminance / π` |
//! | `kc, kl, kq` | `0, 0, 1` (Bevy's inverse square law; Bevy floors `d²` at `1e-4`, this crate the denominator at `1e-6`) |
//! | `range` | `range`, with [`RangeFalloff::Smooth`]: Bevy's window `(1 − (d/r)^4)^2` exactly |
//! | `cutoff_angle` | `outer_angle` |
//! | `exponent` | fitted to Bevy's falloff halfway between the cones ([`spot_exponent_for_cones`]) |
//! | `I_AL` | `E × color × brightness` |
//!
//! What is not the same: Bevy's spot falloff between the cones (a squared
//! ramp in `cos θ`, here `(D.L')^e`), its specular term (GGX, not Phong) and
//! its light radius. Shadows are: a Bevy light's `shadow_maps_enabled` and
//! biases become the Phong light's, and its own shadow map is the one the
//! Phong light samples (see [`PhongShadowStandIn`]).

use bevy::{
    camera::{Exposure, visibility::RenderLayers},
    light::{AmbientLight, DirectionalLight, GlobalAmbientLight, PointLight, SpotLight},
    prelude::*,
};

use super::gltf::spot_exponent_for_cones;
use crate::{
    light::{
        Attenuation, PhongDirectionalLight, PhongPointLight, PhongShadowStandIn, PhongSpotLight,
        RangeFalloff,
    },
    schedule::PhongSystems,
    settings::PhongGlobalLighting,
};

/// The exposure Bevy's camera applies (`2^-ev100 / 1.2`).
pub fn exposure_factor(exposure: &Exposure) -> f32 {
    exposure.exposure()
}

/// The Phong light equal to Bevy's `light` under `exposure` (see the module
/// docs).
pub fn phong_point_light(light: &PointLight, exposure: f32) -> PhongPointLight {
    PhongPointLight {
        color: light.color,
        intensity: candela(light.intensity) * exposure / core::f32::consts::PI,
        attenuation: Attenuation::INVERSE_SQUARE,
        range: Some(light.range),
        range_falloff: RangeFalloff::Smooth,
        shadows: light.shadow_maps_enabled,
        shadow_depth_bias: light.shadow_depth_bias,
        shadow_normal_bias: light.shadow_normal_bias,
        ..default()
    }
}

/// The Phong spot light equal to Bevy's `light` under `exposure`.
pub fn phong_spot_light(light: &SpotLight, exposure: f32) -> PhongSpotLight {
    PhongSpotLight {
        color: light.color,
        intensity: candela(light.intensity) * exposure / core::f32::consts::PI,
        attenuation: Attenuation::INVERSE_SQUARE,
        range: Some(light.range),
        range_falloff: RangeFalloff::Smooth,
        exponent: spot_exponent_for_cones(light.inner_angle, light.outer_angle),
        cutoff_angle: light.outer_angle,
        shadows: light.shadow_maps_enabled,
        shadow_depth_bias: light.shadow_depth_bias,
        shadow_normal_bias: light.shadow_normal_bias,
        ..default()
    }
}

/// The Phong directional light equal to Bevy's `light` under `exposure`.
pub fn phong_directional_light(light: &DirectionalLight, exposure: f32) -> PhongDirectionalLight {
    PhongDirectionalLight {
        color: light.color,
        intensity: light.illuminance * exposure / core::f32::consts::PI,
        shadows: light.shadow_maps_enabled,
        shadow_depth_bias: light.shadow_depth_bias,
        shadow_normal_bias: light.shadow_normal_bias,
        ..default()
    }
}

/// `I_AL` for Bevy's ambient light of `color` and `brightness` (cd/m²).
pub fn phong_ambient(color: Color, brightness: f32, exposure: f32) -> Color {
    let c = color.to_linear();
    let k = brightness * exposure;
    Color::linear_rgb(c.red * k, c.green * k, c.blue * k)
}

/// Lumens to candela, for an isotropic light: `Φ / 4π`.
fn candela(lumens: f32) -> f32 {
    lumens / (4.0 * core::f32::consts::PI)
}

/// Marks the Phong lights the bridge made, so that it removes them with
/// Bevy's.
#[derive(Component, Reflect, Debug, Clone, Copy, Default)]
#[reflect(Component, Debug, Clone, Default)]
pub struct BridgedLight;

/// Lights `PhongMaterial` with Bevy's lights and ambient light (see the
/// module docs). Add it after [`PhongPlugin`](crate::PhongPlugin).
///
/// Systems (`PostUpdate`, before [`PhongSystems::GatherLights`]):
/// `bridge_bevy_lights`, `bridge_bevy_ambient`.
#[derive(Debug, Clone, Copy, Default)]
pub struct PhongBevyLightsPlugin;

impl Plugin for PhongBevyLightsPlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<BridgedLight>().add_systems(
            PostUpdate,
            (bridge_bevy_lights, bridge_bevy_ambient).before(PhongSystems::GatherLights),
        );
    }
}

/// The exposure of the first camera (Bevy's default where it has none).
fn camera_exposure(cameras: &Query<Option<&Exposure>, With<Camera>>) -> f32 {
    cameras
        .iter()
        .next()
        .flatten()
        .copied()
        .unwrap_or_default()
        .exposure()
}

/// Whether a light with `layers` lights what the first camera sees.
fn in_view(layers: Option<&RenderLayers>, camera_layers: Option<&RenderLayers>) -> bool {
    let default = RenderLayers::default();
    layers
        .unwrap_or(&default)
        .intersects(camera_layers.unwrap_or(&default))
}

type BevyLights<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        Option<Ref<'static, PointLight>>,
        Option<Ref<'static, SpotLight>>,
        Option<Ref<'static, DirectionalLight>>,
        Option<&'static RenderLayers>,
        Has<PhongPointLight>,
        Has<PhongSpotLight>,
        Has<PhongDirectionalLight>,
    ),
    (
        Or<(With<PointLight>, With<SpotLight>, With<DirectionalLight>)>,
        Without<PhongShadowStandIn>,
    ),
>;

/// Keeps a Phong light beside every Bevy light, converted under the first
/// camera's exposure; removes those whose Bevy light is gone. An entity
/// whose Phong light the user put there (it has no [`BridgedLight`]) keeps
/// it: the bridge leaves it alone (its Bevy light still renders the shadow
/// maps of a Phong light of its kind).
pub(crate) fn bridge_bevy_lights(
    mut commands: Commands,
    lights: BevyLights,
    bridged: Query<Entity, With<BridgedLight>>,
    cameras: Query<Option<&Exposure>, With<Camera>>,
    camera_layers: Query<Option<&RenderLayers>, With<Camera>>,
    exposure_changed: Query<(), (With<Camera>, Changed<Exposure>)>,
    mut last_exposure: Local<Option<f32>>,
) {
    let exposure = camera_exposure(&cameras);
    let all = *last_exposure != Some(exposure) || !exposure_changed.is_empty();
    *last_exposure = Some(exposure);
    let view_layers = camera_layers.iter().next().flatten();
    for (entity, point, spot, directional, layers, has_point, has_spot, has_directional) in &lights
    {
        if (has_point || has_spot || has_directional) && !bridged.contains(entity) {
            continue;
        }
        let changed = all
            || point.as_ref().is_some_and(|l| l.is_changed())
            || spot.as_ref().is_some_and(|l| l.is_changed())
            || directional.as_ref().is_some_and(|l| l.is_changed())
            || !bridged.contains(entity);
        if !changed {
            continue;
        }
        let mut e = commands.entity(entity);
        e.remove::<(PhongPointLight, PhongSpotLight, PhongDirectionalLight)>();
        if !in_view(layers, view_layers) {
            e.insert(BridgedLight);
            continue;
        }
        if let Some(l) = point {
            e.insert((phong_point_light(&l, exposure), BridgedLight));
        } else if let Some(l) = spot {
            e.insert((phong_spot_light(&l, exposure), BridgedLight));
        } else if let Some(l) = directional {
            e.insert((phong_directional_light(&l, exposure), BridgedLight));
        }
    }
    for entity in &bridged {
        if !lights.contains(entity) {
            commands.entity(entity).remove::<(
                PhongPointLight,
                PhongSpotLight,
                PhongDirectionalLight,
                BridgedLight,
            )>();
        }
    }
}

/// Sets `I_AL` from Bevy's ambient light: the first camera's
/// `AmbientLight`, else the `GlobalAmbientLight` resource.
pub(crate) fn bridge_bevy_ambient(
    global: Option<Res<GlobalAmbientLight>>,
    cameras: Query<(Option<&AmbientLight>, Option<&Exposure>), With<Camera>>,
    mut lighting: ResMut<PhongGlobalLighting>,
) {
    let (camera_ambient, exposure) = cameras.iter().next().unwrap_or((None, None));
    let exposure = exposure.copied().unwrap_or_default().exposure();
    let ambient = match (camera_ambient, global.as_deref()) {
        (Some(a), _) => phong_ambient(a.color, a.brightness, exposure),
        (None, Some(g)) => phong_ambient(g.color, g.brightness, exposure),
        (None, None) => return,
    };
    if lighting.ambient != ambient {
        lighting.ambient = ambient;
    }
}
