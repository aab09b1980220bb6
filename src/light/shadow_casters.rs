//! Which of the shadowed lights cast (the rule is documented on
//! [`PhongShadowBudget`]).

use bevy::{ecs::entity::EntityHashSet, prelude::*};

/// The default of [`PhongShadowBudget::max_bytes`]: 512 MiB, the maps of
/// 16 bulbs at Bevy's default cube size of 1024 (384 MiB) and a sun's four
/// cascades at 2048 (64 MiB), with room to spare.
pub const DEFAULT_SHADOW_MAP_BYTES: u64 = 512 << 20;

/// The bytes of one depth texel of Bevy's shadow maps (`Depth32Float`).
pub const SHADOW_TEXEL_BYTES: u64 = 4;

/// The most memory the Phong lights' shadow maps may take. Lower it for a
/// small device, raise it for many shadowed lights on a large one; it is
/// read every frame.
///
/// # Which shadowed lights cast
///
/// Never more than the caster table, Bevy and the device hold, within a
/// memory budget, chosen by one rule.
///
/// Every shadow-casting light costs Bevy a map: a cube map (six layers of
/// `PointLightShadowMap::size`² depth texels) for a point light or a wide
/// spot, one layer of `DirectionalLightShadowMap::size`² for a spot light,
/// and one such layer per cascade for a directional light, 4 bytes a texel.
/// Bevy allocates them for every light that asks, however many: 100
/// shadowed bulbs at Bevy's default size are 2.4 GB of cube maps, past what
/// a device holds, and wgpu's out-of-memory error quits the app. So each
/// frame, before any stand-in is made, [`choose_casters`] takes the shadowed
/// lights in the order of the rule, and each that still fits casts:
///
/// - **the rule**: directional lights first (they reach every point; in
///   entity order), then point and spot lights, nearest to the camera
///   first (ties in entity order), re-chosen every frame as they and the
///   camera move;
/// - **what fits** ([`CasterLimits`]): the shader's caster table
///   ([`MAX_SHADOW_CASTERS`]); Bevy's directional lights
///   ([`MAX_DIRECTIONAL_LIGHTS`], less the app's own directional lights)
///   and cascades ([`MAX_CASCADES_PER_LIGHT`]); the device's texture array
///   layers (`max_texture_array_layers`: its cube maps are a sixth of them,
///   the cascades and spot maps share them; one layer on Bevy's WebGL2
///   path), less the maps of the app's own shadowed Bevy lights; and the
///   bytes of [`PhongShadowBudget`] (wgpu tells no device's free memory,
///   so the budget is a setting, 512 MiB by default).
///
/// A light that does not fit casts no shadow on the GPU and in the CPU
/// reference alike (its `S` is 1), and gets no stand-in. One warning (once
/// per app) names how many asked, how many cast, the limits and the rule.
///
/// [`MAX_SHADOW_CASTERS`]: crate::tools::gpu::MAX_SHADOW_CASTERS
/// [`MAX_DIRECTIONAL_LIGHTS`]: bevy::pbr::MAX_DIRECTIONAL_LIGHTS
/// [`MAX_CASCADES_PER_LIGHT`]: bevy::pbr::MAX_CASCADES_PER_LIGHT
#[derive(Resource, Debug, Clone, Copy, PartialEq, Eq, Reflect)]
#[reflect(Resource, Debug, Clone, PartialEq, Default)]
pub struct PhongShadowBudget {
    /// Bytes of shadow maps, at most (default [`DEFAULT_SHADOW_MAP_BYTES`]).
    pub max_bytes: u64,
}

impl Default for PhongShadowBudget {
    fn default() -> Self {
        Self {
            max_bytes: DEFAULT_SHADOW_MAP_BYTES,
        }
    }
}

/// What one frame's shadow maps may hold: the caster table, Bevy's counts,
/// the device's layers and the budget (see [`PhongShadowBudget`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CasterLimits {
    /// Casting lights in all (the shader's caster table).
    pub casters: usize,
    /// Cube maps (the device's layers over 6, less the app's own).
    pub cube_maps: usize,
    /// Layers of the array that holds the cascades and the spot maps.
    pub array_layers: usize,
    /// Directional lights with maps (Bevy's, less the app's own).
    pub directional: usize,
    /// Cascades Bevy renders per directional light, at most.
    pub cascades_per_light: usize,
    /// Bytes of maps, at most.
    pub max_bytes: u64,
    /// The bytes of one cube map.
    pub cube_bytes: u64,
    /// The bytes of one layer of the cascades' and spot maps' array.
    pub layer_bytes: u64,
}

impl CasterLimits {
    /// The limits of a device with `array_layers` texture array layers, the
    /// given map sizes (texels on a side) and budget, with Bevy's counts and
    /// the caster table's.
    pub fn new(array_layers: usize, cube_size: u32, layer_size: u32, max_bytes: u64) -> Self {
        let texels = |size: u32| u64::from(size) * u64::from(size);
        // Bevy's WebGL2 path holds one layer of each (`MAX_CASCADES_PER_LIGHT`
        // is 1 there only), whatever the device says.
        let webgl = bevy::pbr::MAX_CASCADES_PER_LIGHT == 1;
        let array_layers = if webgl { 1 } else { array_layers };
        Self {
            casters: crate::limits::MAX_SHADOW_CASTERS,
            cube_maps: if webgl { 1 } else { array_layers / 6 },
            array_layers,
            directional: bevy::pbr::MAX_DIRECTIONAL_LIGHTS,
            cascades_per_light: bevy::pbr::MAX_CASCADES_PER_LIGHT,
            max_bytes,
            cube_bytes: 6 * texels(cube_size) * SHADOW_TEXEL_BYTES,
            layer_bytes: texels(layer_size) * SHADOW_TEXEL_BYTES,
        }
    }

    /// These limits less what the app's own shadowed Bevy lights (not
    /// stand-ins) take: `cubes` cube maps, `spots` spot maps and
    /// `directional` directional lights (each counts against Bevy's
    /// directional lights; `directional_shadowed` of them with cascades).
    pub fn less_app_lights(
        mut self,
        cubes: usize,
        spots: usize,
        directional: usize,
        directional_shadowed: usize,
    ) -> Self {
        self.cube_maps = self.cube_maps.saturating_sub(cubes);
        self.directional = self.directional.saturating_sub(directional);
        self.array_layers = self
            .array_layers
            .saturating_sub(spots + directional_shadowed * self.cascades_per_light);
        self
    }
}

/// Which of Bevy's maps a light asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CasterMap {
    /// A cube map (point lights, wide spot lights).
    Cube,
    /// One spot map.
    Spot,
    /// A directional light's cascades (as many as it is configured with).
    Directional {
        /// Its cascades.
        cascades: usize,
    },
}

/// One light that asks to cast shadows this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CasterRequest {
    /// The Phong light.
    pub entity: Entity,
    /// The map it needs.
    pub map: CasterMap,
    /// Its distance from the camera (unused for directional lights).
    pub distance: f32,
}

/// The lights of `requests` that cast, in the order of the rule (see
/// [`PhongShadowBudget`]): each, in that order, that still fits `limits`.
pub fn choose_casters(requests: &mut [CasterRequest], limits: &CasterLimits) -> Vec<Entity> {
    requests.sort_by(|a, b| {
        let rank = |r: &CasterRequest| !matches!(r.map, CasterMap::Directional { .. });
        rank(a)
            .cmp(&rank(b))
            .then(a.distance.total_cmp(&b.distance))
            .then(a.entity.cmp(&b.entity))
    });
    let (mut cubes, mut spots, mut directional, mut bytes) = (0usize, 0usize, 0usize, 0u64);
    let mut chosen = Vec::new();
    for request in requests.iter() {
        if chosen.len() >= limits.casters {
            break;
        }
        let fits = match request.map {
            CasterMap::Cube => {
                let cost = limits.cube_bytes;
                (cubes < limits.cube_maps && bytes + cost <= limits.max_bytes).then(|| {
                    cubes += 1;
                    cost
                })
            }
            // Bevy holds the spot maps in the layers the cascades leave.
            CasterMap::Spot => {
                let cost = limits.layer_bytes;
                let layers = spots + 1 + directional * limits.cascades_per_light;
                (layers <= limits.array_layers && bytes + cost <= limits.max_bytes).then(|| {
                    spots += 1;
                    cost
                })
            }
            CasterMap::Directional { cascades } => {
                let cascades = cascades.clamp(1, limits.cascades_per_light) as u64;
                let cost = cascades * limits.layer_bytes;
                let layers = (directional + 1) * limits.cascades_per_light + spots;
                (directional < limits.directional
                    && layers <= limits.array_layers
                    && bytes + cost <= limits.max_bytes)
                    .then(|| {
                        directional += 1;
                        cost
                    })
            }
        };
        if let Some(cost) = fits {
            bytes += cost;
            chosen.push(request.entity);
        }
    }
    chosen
}

/// The lights that cast shadows this frame (see [`PhongShadowBudget`]), chosen
/// by the stand-in system before the lights are gathered; the gathered
/// lights of the others say `shadows: false`.
#[derive(Resource, Reflect, Debug, Default, Clone)]
#[reflect(Resource, Debug, Default, Clone)]
pub struct PhongShadowCasters {
    chosen: EntityHashSet,
    asked: usize,
}

impl PhongShadowCasters {
    /// Whether the light `entity` casts shadows this frame.
    pub fn casts(&self, entity: Entity) -> bool {
        self.chosen.contains(&entity)
    }

    /// How many lights cast.
    pub fn len(&self) -> usize {
        self.chosen.len()
    }

    /// Whether none does.
    pub fn is_empty(&self) -> bool {
        self.chosen.is_empty()
    }

    /// How many lights asked to (with `shadows` on, visible, of a kind
    /// toggled on, shadows toggled on).
    pub fn asked(&self) -> usize {
        self.asked
    }

    /// Replaces the choice (only a real change marks the resource changed:
    /// the caller compares first).
    pub(crate) fn set(&mut self, chosen: &[Entity], asked: usize) {
        self.chosen.clear();
        self.chosen.extend(chosen.iter().copied());
        self.asked = asked;
    }

    /// Whether the choice is `chosen` of `asked` already.
    pub(crate) fn is(&self, chosen: &[Entity], asked: usize) -> bool {
        self.asked == asked
            && self.chosen.len() == chosen.len()
            && chosen.iter().all(|e| self.chosen.contains(e))
    }
}
