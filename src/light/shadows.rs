//! Shadows: the stand-in lights that render a Phong light's shadow maps
//! (documented on [`PhongShadowStandIn`]).

use bevy::{
    camera::visibility::RenderLayers,
    ecs::{entity::EntityHashMap, system::SystemParam},
    light::{
        CascadeShadowConfig, DirectionalLight, DirectionalLightShadowMap, PointLight,
        PointLightShadowMap, SpotLight,
    },
    prelude::*,
    render::renderer::RenderDevice,
};

use super::{
    PhongDirectionalLight, PhongPointLight, PhongSpotLight,
    shadow_casters::{
        CasterLimits, CasterMap, CasterRequest, PhongShadowBudget, PhongShadowCasters,
        choose_casters,
    },
};
use crate::reference;

/// Spot lights whose cut-off is wider than this (radians, 60°) cast from a
/// cube map instead of a spot map: `2 tan(cutoff)` over the spot map's 2048
/// texels is coarser than the cube's 2 over 1024 from about 63.4°, and a
/// spot map cannot reach 90°.
pub const CUBE_SPOT_CUTOFF: f32 = core::f32::consts::FRAC_PI_3;

/// How far a stand-in of an unranged point or spot light reaches at most
/// (world units): its shadow map is culled beyond it.
pub const MAX_STAND_IN_RANGE: f32 = 1.0e4;

/// Marks the Bevy light that renders a Phong light's shadow maps: a
/// relationship whose target, on the Phong light (also its parent), is
/// [`PhongLightStandIn`]; Bevy keeps the two sides in step and despawns the
/// stand-in with its light.
///
/// # Where a light's visibility `S` (`SPEC.md` §7) comes from on the GPU
///
/// Bevy renders the shadow maps. Every Phong light with `shadows` on gets a
/// *stand-in*: a child entity carrying a Bevy light of zero intensity (it
/// lights nothing) with `shadow_maps_enabled` and the Phong light's biases,
/// tied to its light by a Bevy relationship ([`PhongShadowStandIn`] on the
/// stand-in, [`PhongLightStandIn`] on the light, despawned with it):
/// - a point light: a `PointLight` (a cube map);
/// - a spot light: a `SpotLight` whose cone is the cut-off, or a `PointLight`
///   cube where the cut-off is wider than [`CUBE_SPOT_CUTOFF`] (a spot's
///   single map cannot cover the course's 90° spot, and beyond about 63° a
///   cube face has the finer texels);
/// - a directional light: a `DirectionalLight` with cascades (the Phong
///   light's entity's `CascadeShadowConfig` if it has one, else Bevy's
///   default).
///
/// So Bevy culls and draws the casters (`NotShadowCaster` honoured,
/// alpha-masked materials cut out by their prepass), sizes the maps
/// (`PointLightShadowMap`, `DirectionalLightShadowMap`) and filters them (the
/// camera's `ShadowFilteringMethod`: `Hardware2x2`, `Gaussian` (Bevy's
/// default) or `Temporal`); [`PhongMaterial`](crate::PhongMaterial) samples
/// them with `bevy_pbr::shadows`. A stand-in's point or spot light reaches
/// the Phong light's `range` (or, unranged, where its attenuation has fallen
/// below what one output step can show), and it is on the Phong light's
/// `RenderLayers`, or on every layer a camera renders where the Phong light
/// has none.
///
/// Only the lights that fit the device, Bevy and the shadow budget get
/// stand-ins, chosen each frame by a stated rule
/// ([`PhongShadowBudget`](crate::PhongShadowBudget)).
///
/// While shadows are toggled off scene-wide
/// ([`LightingToggle::Shadows`](crate::LightingToggle::Shadows), key `H`)
/// there are no stand-ins, so no map is rendered for a Phong light.
///
/// An entity with both a Bevy light and a Phong light of the same kind (what
/// [`PhongBevyLightsPlugin`](crate::interop::bevy_lights::PhongBevyLightsPlugin)
/// makes) gets no stand-in: the Bevy light's own shadow map is used, with its
/// own settings.
///
/// Stand-ins are ordinary Bevy lights: `Query<&PointLight>` sees them; filter
/// them out with `Without<PhongShadowStandIn>`. Their cost to
/// `StandardMaterial` meshes is a shadow lookup per fragment they reach.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq, Reflect)]
#[relationship(relationship_target = PhongLightStandIn)]
#[reflect(Component, Debug, Clone, PartialEq)]
pub struct PhongShadowStandIn {
    /// The Phong light it stands in for.
    #[relationship]
    pub light: Entity,
}

/// On a Phong light that casts through a stand-in: that stand-in (the
/// other side of [`PhongShadowStandIn`], kept by Bevy). A light without it
/// is its own source (a bridged Bevy light) or casts none. The render
/// world reads it to find the light's shadow maps.
#[derive(Component, Debug, Reflect)]
#[relationship_target(relationship = PhongShadowStandIn, linked_spawn)]
#[reflect(Component, Debug)]
pub struct PhongLightStandIn(Entity);

impl PhongLightStandIn {
    /// The stand-in's entity.
    pub fn stand_in(&self) -> Entity {
        self.0
    }
}

/// Which Bevy light a stand-in is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum StandInKind {
    Cube,
    Spot { cutoff: f32 },
    Directional,
}

/// Everything a stand-in is made from, kept on it, to see whether it must
/// change.
#[derive(Component, Debug, Clone, PartialEq)]
pub(crate) struct StandInParams {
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
            self.clone(),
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
/// the attenuated light falls below one output step (see [`PhongShadowStandIn`]).
fn stand_in_range(range: Option<f32>, attenuation: crate::light::Attenuation, peak: f32) -> f32 {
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

/// Present where a render app renders Bevy's shadow maps: without it the
/// casters are still chosen (the CPU reference casts their shadow rays), but
/// no stand-in is spawned.
#[derive(Resource, Debug, Default)]
pub(crate) struct ShadowMapsRendered;

type PhongLights<'w, 's, L, B> = Query<
    'w,
    's,
    (
        Entity,
        &'static L,
        &'static GlobalTransform,
        &'static InheritedVisibility,
        Option<&'static RenderLayers>,
        Has<B>,
    ),
    Without<PhongShadowStandIn>,
>;

/// What bounds the shadow maps of a frame (see
/// [`PhongShadowBudget`]): the device, Bevy's map sizes,
/// the budget, and the app's own shadowed Bevy lights (neither stand-ins nor
/// Phong lights).
#[derive(SystemParam)]
pub(crate) struct ShadowLimits<'w, 's> {
    device: Option<Res<'w, RenderDevice>>,
    cube_map: Option<Res<'w, PointLightShadowMap>>,
    layer_map: Option<Res<'w, DirectionalLightShadowMap>>,
    budget: Option<Res<'w, PhongShadowBudget>>,
    app_points: Query<'w, 's, &'static PointLight, AppLight<PhongPointLight>>,
    app_spots: Query<'w, 's, &'static SpotLight, AppLight<PhongSpotLight>>,
    app_directionals: Query<'w, 's, &'static DirectionalLight, AppLight<PhongDirectionalLight>>,
}

/// A Bevy light of the app's own: not a stand-in, no Phong light beside it.
type AppLight<L> = (Without<PhongShadowStandIn>, Without<L>);

impl ShadowLimits<'_, '_> {
    /// This frame's limits.
    fn limits(&self) -> CasterLimits {
        // Without a device (no renderer): what every wgpu device has.
        let layers = self
            .device
            .as_ref()
            .map_or(256, |d| d.limits().max_texture_array_layers as usize);
        let cube = self
            .cube_map
            .as_ref()
            .map_or(PointLightShadowMap::default().size, |m| m.size) as u32;
        let layer =
            self.layer_map
                .as_ref()
                .map_or(DirectionalLightShadowMap::default().size, |m| m.size) as u32;
        let budget = self.budget.as_deref().copied().unwrap_or_default();
        let (mut directional, mut directional_shadowed) = (0, 0);
        for light in &self.app_directionals {
            directional += 1;
            directional_shadowed += usize::from(light.shadow_maps_enabled);
        }
        CasterLimits::new(layers, cube, layer, budget.max_bytes).less_app_lights(
            self.app_points
                .iter()
                .filter(|l| l.shadow_maps_enabled)
                .count(),
            self.app_spots
                .iter()
                .filter(|l| l.shadow_maps_enabled)
                .count(),
            directional,
            directional_shadowed,
        )
    }
}

/// Chooses the lights that cast this frame
/// ([`PhongShadowBudget`]), then spawns, updates and
/// despawns the stand-ins (see [`PhongShadowStandIn`]): one per chosen Phong light
/// with no Bevy light of its kind on its entity.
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
    cameras: Query<(Entity, &Camera, &GlobalTransform, Option<&RenderLayers>)>,
    toggles: Res<crate::toggles::LightingToggles>,
    stand_ins: Query<(Entity, &PhongShadowStandIn, &StandInParams)>,
    limits: ShadowLimits,
    mut warned: Local<bool>,
    mut casters: ResMut<PhongShadowCasters>,
    rendered: Option<Res<ShadowMapsRendered>>,
) {
    let (camera_layers, eye) = camera_view(&cameras);
    let layers_of = |layers: Option<&RenderLayers>| layers.unwrap_or(&camera_layers).clone();
    // Every light that asks to cast, with what its stand-in would be (none
    // where it is bridged).
    let mut asking: EntityHashMap<Option<StandInParams>> = EntityHashMap::default();
    let mut requests = Vec::new();
    let t = &toggles.0;
    // Shadows toggled off: no light asks for a map.
    let on = t.shadows;
    let mut ask =
        |entity: Entity, transform: &GlobalTransform, bridged: bool, params: StandInParams| {
            let map = match params.kind {
                StandInKind::Cube => CasterMap::Cube,
                StandInKind::Spot { .. } => CasterMap::Spot,
                StandInKind::Directional => CasterMap::Directional {
                    cascades: params.cascades.as_ref().map_or(
                        CascadeShadowConfig::default().bounds.len(),
                        |(bounds, _, _)| bounds.len(),
                    ),
                },
            };
            requests.push(CasterRequest {
                entity,
                map,
                distance: transform.translation().distance(eye),
            });
            asking.insert(entity, (!bridged).then_some(params));
        };
    for (entity, light, transform, visible, layers, bridged) in &points {
        if on && t.point && light.shadows && visible.get() {
            ask(
                entity,
                transform,
                bridged,
                StandInParams::of_point(light, layers_of(layers)),
            );
        }
    }
    for (entity, light, transform, visible, layers, bridged) in &spots {
        if on && t.spot && light.shadows && visible.get() {
            ask(
                entity,
                transform,
                bridged,
                StandInParams::of_spot(light, layers_of(layers)),
            );
        }
    }
    for (entity, light, transform, visible, layers, bridged) in &directionals {
        if on && t.directional && light.shadows && visible.get() {
            let params =
                StandInParams::of_directional(light, cascades.get(entity).ok(), layers_of(layers));
            ask(entity, transform, bridged, params);
        }
    }

    // The casters of this frame: what fits, by the rule.
    let limits = limits.limits();
    let asked = requests.len();
    let chosen = choose_casters(&mut requests, &limits);
    if chosen.len() < asked && !*warned {
        *warned = true;
        warn_casters_left_out(asked, chosen.len(), &limits);
    }
    if !casters.is(&chosen, asked) {
        casters.set(&chosen, asked);
    }
    if rendered.is_none() {
        return;
    }
    let mut wanted: EntityHashMap<StandInParams> = chosen
        .into_iter()
        .filter_map(|light| Some((light, asking.remove(&light)??)))
        .collect();
    // A stand-in stays while its light wants one made from the same
    // parameters (a light's first match only); the others go. (A despawned
    // light took its stand-in with it: `linked_spawn`.)
    for (stand_in, of, params) in &stand_ins {
        if wanted.get(&of.light) == Some(params) {
            wanted.remove(&of.light);
        } else {
            commands.entity(stand_in).despawn();
        }
    }
    for (light, params) in wanted {
        params.spawn(&mut commands, light);
    }
}

/// Every layer a camera renders (where a light without layers casts; the
/// default layer where none is given) and where the camera the caster rule
/// measures from stands: the active one drawn first.
fn camera_view(
    cameras: &Query<(Entity, &Camera, &GlobalTransform, Option<&RenderLayers>)>,
) -> (RenderLayers, Vec3) {
    let layers = cameras
        .iter()
        .fold(RenderLayers::none(), |all, (_, _, _, layers)| {
            all.union(layers.unwrap_or(&RenderLayers::default()))
        });
    let layers = if layers == RenderLayers::none() {
        RenderLayers::default()
    } else {
        layers
    };
    let eye = cameras
        .iter()
        .filter(|(_, camera, _, _)| camera.is_active)
        .min_by_key(|(entity, camera, _, _)| (camera.order, *entity))
        .map_or(Vec3::ZERO, |(_, _, transform, _)| transform.translation());
    (layers, eye)
}

/// The one warning when fewer lights cast than ask.
fn warn_casters_left_out(asked: usize, chosen: usize, limits: &CasterLimits) {
    warn!(
        "bevy_phong: {asked} lights cast shadows; {} do, as many as fit: at most {} \
         casters, {} cube maps, {} directional lights and {} layers of cascades and spot \
         maps on this device, {} MiB of maps (`PhongShadowBudget`; a cube map is {} MiB, \
         a cascade or spot map {} MiB). Chosen: directional lights first, then the point \
         and spot lights nearest to the camera, again every frame; the others cast none. \
         (Warned once.)",
        chosen,
        limits.casters,
        limits.cube_maps,
        limits.directional,
        limits.array_layers,
        limits.max_bytes >> 20,
        limits.cube_bytes as f64 / f64::from(1 << 20),
        limits.layer_bytes as f64 / f64::from(1 << 20),
    );
}

impl StandInParams {
    /// A point light's stand-in: a cube map reaching its range.
    fn of_point(light: &PhongPointLight, layers: RenderLayers) -> Self {
        let peak = peak_intensity(
            light.intensity,
            [Some(light.color), light.diffuse_color, light.specular_color],
        );
        Self {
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
            layers,
            cascades: None,
        }
    }

    /// A spot light's stand-in: a spot map of its cut-off, or a cube map
    /// past [`CUBE_SPOT_CUTOFF`].
    fn of_spot(light: &PhongSpotLight, layers: RenderLayers) -> Self {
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
        Self {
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
            layers,
            cascades: None,
        }
    }

    /// A directional light's stand-in: cascades as the light's entity's
    /// `cascades` (Bevy's default without).
    fn of_directional(
        light: &PhongDirectionalLight,
        cascades: Option<&CascadeShadowConfig>,
        layers: RenderLayers,
    ) -> Self {
        Self {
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
            layers,
            cascades: cascades
                .map(|c| (c.bounds.clone(), c.overlap_proportion, c.minimum_distance)),
        }
    }
}
