//! Gathering light components into [`PhongGatheredLights`] and the GPU buffer.

use bevy::{
    ecs::entity::EntityHashSet,
    prelude::*,
    render::{
        Extract,
        render_asset::RenderAssets,
        render_resource::encase,
        renderer::RenderQueue,
        storage::{GpuShaderBuffer, ShaderBuffer},
    },
};

use super::{
    gpu_types::{GpuPhongLight, GpuPhongLights, VERTEX_SHADOW_SLOTS, flags, shadow_word},
    light_grid::{LightGrid, LightGridLimits},
    shared_buffers::{UNIFORM_LIGHTS_BYTES, shared_buffer},
};
use crate::{
    light::{
        PhongDirectionalLight, PhongPointLight, PhongSpotLight, shadow_casters::PhongShadowCasters,
    },
    limits::{MAX_SHADOW_CASTERS, UNIFORM_BUFFERS, UNIFORM_GRID_WORDS},
    reference::{self, Light, ViewerModel, sanitize::Sanitizer},
    render::{PHONG_LIGHT_GRID_BUFFER, PHONG_LIGHTS_BUFFER},
    settings::{PhongColorSpace, PhongGlobalLighting},
    toggles::LightingToggles,
};

/// The lights of this frame, sanitized and in the working colour space,
/// exactly as the shader sees them (also usable with [`reference::shade`]).
///
/// On the GPU, a point or spot light is evaluated only within its
/// [`reach`](Self::reach): its range, or less where it brings less than its
/// share of the cut-off ([`reference::LINEAR_CUTOFF`] or
/// [`reference::DISPLAY_CUTOFF`]; together, the skipped lights move no output
/// byte). The [`LightGrid`] built from those reaches decides which lights a
/// surface point loops over.
///
/// Left out: hidden lights (`InheritedVisibility`), light types switched off
/// in [`LightingToggles`], lights with a non-finite position, and lights past
/// [`capacity`](Self::capacity): those beyond it are dropped in query order
/// (point, then directional, then spot lights) and a warning is logged once.
#[derive(Resource, Debug, Clone, PartialEq, Reflect)]
#[reflect(Resource, Debug, Clone, PartialEq)]
pub struct PhongGatheredLights {
    lights: Vec<Light>,
    entities: Vec<Entity>,
    /// Which of `lights` cast shadows, in order.
    casters: Vec<u32>,
    lighting: reference::Lighting,
    color_space: PhongColorSpace,
    capacity: usize,
    dropped: usize,
}

impl PhongGatheredLights {
    /// An empty set of lights for a buffer of `capacity` lights.
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            lights: Vec::with_capacity(capacity),
            entities: Vec::with_capacity(capacity),
            casters: Vec::new(),
            lighting: reference::Lighting::default(),
            color_space: PhongColorSpace::default(),
            capacity,
            dropped: 0,
        }
    }

    /// A set of lights made by hand (for a CPU renderer, a benchmark, a
    /// test), as if gathered from entities that do not exist
    /// ([`Entity::PLACEHOLDER`]): put in the gathered order (point, then
    /// directional, then spot lights, each kind in the order given), and
    /// past `capacity` dropped.
    pub fn from_lights(
        mut lights: Vec<Light>,
        lighting: reference::Lighting,
        color_space: PhongColorSpace,
        capacity: usize,
    ) -> Self {
        lights.sort_by_key(|l| kind_order(l.kind));
        let dropped = lights.len().saturating_sub(capacity);
        lights.truncate(capacity);
        let mut casters = Vec::new();
        collect_casters(&lights, &mut casters);
        Self {
            entities: vec![Entity::PLACEHOLDER; lights.len()],
            casters,
            lights,
            lighting,
            color_space,
            capacity,
            dropped,
        }
    }

    /// The lights, point lights first, then directional, then spot lights.
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }

    /// The entity each of [`lights`](Self::lights) comes from.
    pub fn entities(&self) -> &[Entity] {
        &self.entities
    }

    /// The indices (in [`lights`](Self::lights)) of the lights that cast
    /// shadows, in order.
    pub fn casters(&self) -> &[u32] {
        &self.casters
    }

    /// Whether any light casts shadows.
    pub fn casts_shadows(&self) -> bool {
        !self.casters.is_empty()
    }

    /// The lights of the vertex-lighting shadow slots: the first
    /// [`VERTEX_SHADOW_SLOTS`] that cast shadows.
    pub fn vertex_shadow_slots(&self) -> &[u32] {
        &self.casters[..self.casters.len().min(VERTEX_SHADOW_SLOTS)]
    }

    /// The vertex-lighting shadow slot of light `index`, if it has one.
    pub fn vertex_shadow_slot(&self, index: usize) -> Option<u32> {
        self.vertex_shadow_slots()
            .iter()
            .position(|&i| i as usize == index)
            .map(|slot| slot as u32)
    }

    /// The scene-wide parameters in the working colour space.
    pub fn lighting(&self) -> &reference::Lighting {
        &self.lighting
    }

    /// The working colour space.
    pub fn color_space(&self) -> PhongColorSpace {
        self.color_space
    }

    /// How many lights the GPU buffer holds.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// How many visible, enabled lights did not fit this frame.
    pub fn dropped(&self) -> usize {
        self.dropped
    }

    /// The light buffer's whole contents (all [`capacity`](Self::capacity)
    /// entries), for these lights and their `grid` (built by
    /// [`build_grid`](Self::build_grid)).
    pub fn to_gpu(&self, grid: &LightGrid) -> GpuPhongLights {
        let mut out = GpuPhongLights::default();
        self.write_gpu_in_use(grid, &mut out);
        out.lights
            .resize(self.capacity.max(1), GpuPhongLight::default());
        out
    }

    /// The part of the light buffer in use: as [`to_gpu`](Self::to_gpu) but
    /// with only the lights gathered, written into `out` (its storage reused).
    pub fn write_gpu_in_use(&self, grid: &LightGrid, out: &mut GpuPhongLights) {
        let t = &self.lighting.toggles;
        let mut bits = 0;
        for (on, bit) in [
            (t.ambient, flags::AMBIENT),
            (t.diffuse, flags::DIFFUSE),
            (t.specular, flags::SPECULAR),
            (t.emissive, flags::EMISSIVE),
            (t.shadows, flags::SHADOWS),
            (self.lighting.two_sided, flags::TWO_SIDED),
            (
                self.lighting.viewer == ViewerModel::Infinite,
                flags::INFINITE_VIEWER,
            ),
        ] {
            if on {
                bits |= bit;
            }
        }
        out.lights.clear();
        out.lights.extend(
            self.lights
                .iter()
                .map(|light| GpuPhongLight::new(light, self.reach(light))),
        );
        // The casters' words before the render world knows their shadow
        // maps (`render::shadow_sources`): casting, their slot, no map yet.
        for (i, &light) in self.casters.iter().enumerate() {
            let slot = (i < VERTEX_SHADOW_SLOTS).then_some(i as u32);
            out.lights[light as usize].shadow =
                shadow_word::encode(shadow_word::SOURCE_NONE, 0, slot);
        }
        let slot_word = |k: usize| -> u32 {
            let entry = |slot: usize| {
                self.casters
                    .get(slot)
                    .filter(|_| slot < VERTEX_SHADOW_SLOTS)
                    .map_or(0, |&i| (i + 1).min(shadow_word::SLOT_LIGHT_MASK))
            };
            entry(2 * k) | (entry(2 * k + 1) << shadow_word::SLOT_LIGHT_BITS)
        };
        out.shadow_slots = bevy::math::UVec2::new(slot_word(0), slot_word(1));
        out.ambient = self.lighting.global_ambient;
        out.count = self.lights.len() as u32;
        out.grid_origin = grid.origin;
        out.grid_inverse_cell_size = grid.inverse_cell_size;
        out.grid_dims = grid.dims;
        out.flags = bits;
        out.grid_global_offset = grid.global_offset();
        out.grid_global_count = grid.global.len() as u32;
        let (points, directionals) = self.kind_counts();
        out.point_lights = points;
        out.directional_lights = directionals;
        // The global list is in light order: its point lights first, then
        // its directional lights, then its spot lights.
        out.grid_global_points = grid.global.partition_point(|&i| i < points) as u32;
        out.grid_global_directionals = grid.global.partition_point(|&i| i < points + directionals)
            as u32
            - out.grid_global_points;
    }

    /// How many of [`lights`](Self::lights) are point lights (the first
    /// ones) and how many directional lights (the next ones).
    pub fn kind_counts(&self) -> (u32, u32) {
        let points = self
            .lights
            .partition_point(|l| l.kind == reference::LightKind::Point);
        let directionals =
            self.lights[points..].partition_point(|l| l.kind == reference::LightKind::Directional);
        (points as u32, directionals as u32)
    }

    /// How far from a light the GPU evaluates it: its
    /// [`range`](reference::Light::range), or less where what it could still
    /// bring drops below its share of the cut-off ([`reference::LINEAR_CUTOFF`]
    /// or [`reference::DISPLAY_CUTOFF`] divided by the number of lights), so
    /// that all the skipped remainders together move no output byte.
    /// `f32::INFINITY` for a directional light.
    pub fn reach(&self, light: &Light) -> f32 {
        if light.kind == reference::LightKind::Directional {
            return f32::INFINITY;
        }
        let total = match self.color_space {
            PhongColorSpace::Linear => reference::LINEAR_CUTOFF,
            PhongColorSpace::Display => reference::DISPLAY_CUTOFF,
        };
        let share = total / self.lights.len().max(1) as f32;
        light.range.min(reference::cutoff_range(light, share))
    }

    /// Rebuilds `grid` for these lights and their [`reach`](Self::reach).
    pub fn build_grid(&self, grid: &mut LightGrid, scratch: &mut Vec<(Vec3, f32)>) {
        scratch.clear();
        scratch.extend(self.lights.iter().map(|l| (l.position, self.reach(l))));
        grid.rebuild(scratch, LightGridLimits::for_shared_buffer(self.capacity));
    }
}

/// Where a light of this kind stands in the gathered order (point,
/// directional, spot), which the shader's loops rely on.
fn kind_order(kind: reference::LightKind) -> u8 {
    match kind {
        reference::LightKind::Point => 0,
        reference::LightKind::Directional => 1,
        reference::LightKind::Spot => 2,
    }
}

/// Writes the indices of the lights that cast shadows into `out` (its
/// storage reused).
fn collect_casters(lights: &[Light], out: &mut Vec<u32>) {
    out.clear();
    out.extend((0..lights.len() as u32).filter(|&i| lights[i as usize].shadows));
}

/// Scratch space reused from frame to frame, so that gathering allocates
/// nothing in steady state.
#[derive(Default)]
pub struct GatherScratch {
    lights: Vec<Light>,
    entities: Vec<Entity>,
    warned: EntityHashSet,
    warned_capacity: bool,
    warned_slots: bool,
    warned_casters: bool,
}

impl GatherScratch {
    fn push(
        &mut self,
        entity: Entity,
        changed: bool,
        what: &str,
        light: impl FnOnce(&mut Sanitizer) -> Option<Light>,
    ) {
        let mut s = Sanitizer::new();
        let light = light(&mut s);
        if changed {
            self.warned.remove(&entity);
        }
        if !s.is_clean() && self.warned.insert(entity) {
            s.warn(&format!("{what} on {entity}"));
        }
        if let Some(light) = light {
            self.lights.push(light);
            self.entities.push(entity);
        }
    }
}

type LightQuery<'w, 's, L> = Query<
    'w,
    's,
    (
        Entity,
        Ref<'static, L>,
        &'static GlobalTransform,
        &'static InheritedVisibility,
    ),
>;

/// Collects every visible, enabled light into [`PhongGatheredLights`].
///
/// Runs in `PostUpdate`, in [`PhongSystems::GatherLights`](crate::PhongSystems::GatherLights),
/// after transform propagation and visibility propagation.
#[allow(clippy::too_many_arguments)]
pub fn gather_phong_lights(
    settings: Res<PhongGlobalLighting>,
    toggles: Res<LightingToggles>,
    points: LightQuery<PhongPointLight>,
    directionals: LightQuery<PhongDirectionalLight>,
    spots: LightQuery<PhongSpotLight>,
    casters: Option<Res<PhongShadowCasters>>,
    mut gathered: ResMut<PhongGatheredLights>,
    mut scratch: Local<GatherScratch>,
) {
    let space = settings.color_space;
    scratch.lights.clear();
    scratch.entities.clear();

    if toggles.point {
        for (entity, light, transform, visibility) in &points {
            if visibility.get() {
                scratch.push(entity, light.is_changed(), "PhongPointLight", |s| {
                    light.to_reference(transform, space, s)
                });
            }
        }
    }
    if toggles.directional {
        for (entity, light, transform, visibility) in &directionals {
            if visibility.get() {
                scratch.push(entity, light.is_changed(), "PhongDirectionalLight", |s| {
                    light.to_reference(transform, space, s)
                });
            }
        }
    }
    if toggles.spot {
        for (entity, light, transform, visibility) in &spots {
            if visibility.get() {
                scratch.push(entity, light.is_changed(), "PhongSpotLight", |s| {
                    light.to_reference(transform, space, s)
                });
            }
        }
    }

    let capacity = gathered.capacity;
    let dropped = scratch.lights.len().saturating_sub(capacity);
    if dropped > 0 {
        scratch.lights.truncate(capacity);
        scratch.entities.truncate(capacity);
        if !scratch.warned_capacity {
            scratch.warned_capacity = true;
            warn!(
                "bevy_phong: {} lights are visible but the light buffer holds {capacity}; \
                 the last {dropped} (in point, directional, spot order) are left out. \
                 Raise `PhongPlugin::max_lights` to fit them. (Warned once.)",
                capacity + dropped
            );
        }
    }

    // Only the lights chosen to cast (`light::shadow_casters`: what fits the
    // device, by its rule) cast, for the reference as for the GPU. Without
    // the stand-in system (no `PhongPlugin`), past the caster table's room
    // a light casts no shadow.
    let mut casting = 0;
    let mut uncast = 0;
    let GatherScratch {
        lights, entities, ..
    } = &mut *scratch;
    for (light, entity) in lights
        .iter_mut()
        .zip(entities.iter())
        .filter(|(l, _)| l.shadows)
    {
        casting += 1;
        let casts = match &casters {
            Some(casters) => casters.casts(*entity),
            None => casting <= MAX_SHADOW_CASTERS,
        };
        if !casts {
            light.shadows = false;
            uncast += 1;
        }
    }
    if casters.is_none() && uncast > 0 && !scratch.warned_casters {
        scratch.warned_casters = true;
        warn!(
            "bevy_phong: {casting} lights cast shadows; at most {MAX_SHADOW_CASTERS} do at \
             once, the last {uncast} (in point, directional, spot order) cast none. (Warned once.)"
        );
    }

    let mut s = Sanitizer::new();
    let lighting = reference::Lighting {
        global_ambient: s.color("ambient", space.rgb(settings.ambient)),
        two_sided: settings.two_sided,
        toggles: toggles.0,
        viewer: settings.viewer,
    };
    if settings.is_changed() {
        s.warn("PhongGlobalLighting");
    }

    // Only a real difference marks the resource changed (and re-uploads it).
    let differs = {
        let current = gathered.bypass_change_detection();
        current.lights != scratch.lights
            || current.entities != scratch.entities
            || current.lighting != lighting
            || current.color_space != space
            || current.dropped != dropped
    };
    if differs {
        let gathered = gathered.into_inner();
        let scratch = &mut *scratch;
        core::mem::swap(&mut gathered.lights, &mut scratch.lights);
        core::mem::swap(&mut gathered.entities, &mut scratch.entities);
        collect_casters(&gathered.lights, &mut gathered.casters);
        if gathered.casters.len() > VERTEX_SHADOW_SLOTS && !scratch.warned_slots {
            scratch.warned_slots = true;
            warn!(
                "bevy_phong: {} lights cast shadows; Gouraud and flat-per-vertex shading \
                 shade the first {VERTEX_SHADOW_SLOTS} (in point, directional, spot order) \
                 with their shadows and light with the others as if nothing were in the way \
                 (Phong and flat-per-pixel shading shade them all). (Warned once.)",
                gathered.casters.len()
            );
        }
        gathered.lighting = lighting;
        gathered.color_space = space;
        gathered.dropped = dropped;
    }
}

/// What the render world writes to the start of the two shared buffers
/// (the light buffer and the grid buffer) when the lights change: only what
/// is in use. The buffers keep their full, fixed size; the shader reads
/// nothing past these bytes (the count and the grid's offsets say where they
/// end).
#[derive(Resource, Reflect, Debug, Clone, Default, PartialEq)]
#[reflect(Resource, Debug, Clone, Default, PartialEq)]
pub struct PhongLightUpload {
    /// The light buffer's header and the gathered lights, in the WGSL
    /// (std430) layout of `PhongLights`.
    pub lights: Vec<u8>,
    /// The grid words in use ([`LightGrid::to_words`]).
    pub grid: Vec<u32>,
}

/// What [`upload_phong_lights`] keeps from frame to frame, so that a change of
/// lights allocates only when the lights outgrow what was there.
#[derive(Default)]
pub struct UploadScratch {
    grid: LightGrid,
    spheres: Vec<(Vec3, f32)>,
    lights: GpuPhongLights,
}

impl UploadScratch {
    /// Rebuilds the light grid of `gathered` and writes what is in use of the
    /// two buffers into `upload` (its storage reused).
    pub(crate) fn prepare(
        &mut self,
        gathered: &PhongGatheredLights,
        upload: &mut PhongLightUpload,
    ) {
        gathered.build_grid(&mut self.grid, &mut self.spheres);
        self.grid
            .to_words(&mut upload.grid, gathered.kind_counts().0);
        gathered.write_gpu_in_use(&self.grid, &mut self.lights);
        upload.lights.clear();
        let mut writer = encase::StorageBuffer::new(core::mem::take(&mut upload.lights));
        writer
            .write(&self.lights)
            .expect("a Vec<u8> grows to whatever is written");
        upload.lights = writer.into_inner();
    }
}

/// Encodes [`PhongGatheredLights`] and its [`LightGrid`] into
/// [`PhongLightUpload`] when the lights changed; the render world then writes
/// it into the shared buffers (a system of the render world's `Prepare` step).
///
/// Runs in `PostUpdate`, in [`PhongSystems::GatherLights`](crate::PhongSystems::GatherLights),
/// after [`gather_phong_lights`].
pub fn upload_phong_lights(
    gathered: Res<PhongGatheredLights>,
    mut upload: ResMut<PhongLightUpload>,
    mut scratch: Local<UploadScratch>,
) {
    if !gathered.is_changed() {
        return;
    }
    scratch.prepare(&gathered, &mut upload);
}

/// The render world's copy of [`PhongLightUpload`], and whether it still has
/// to be written (the buffers may not be on the GPU yet).
#[derive(Resource, Default)]
pub(crate) struct PendingLightUpload {
    lights: Vec<u8>,
    grid: Vec<u8>,
    pending: bool,
    /// The light buffer was rewritten this frame (the shadow words then
    /// have to be written again, `render::shadow_sources`).
    pub(crate) written: bool,
}

/// Copies a changed [`PhongLightUpload`] into the render world (into storage
/// kept from frame to frame).
pub(crate) fn extract_phong_light_upload(
    main: Extract<Res<PhongLightUpload>>,
    render: ResMut<PendingLightUpload>,
) {
    if main.is_changed() {
        let render = render.into_inner();
        render.lights.clone_from(&main.lights);
        render.grid.clear();
        render
            .grid
            .extend(main.grid.iter().flat_map(|word| word.to_le_bytes()));
        render.pending = true;
    }
}

/// Writes the extracted upload to the start of the light and grid buffers,
/// in place, once they are on the GPU.
pub(crate) fn write_phong_light_upload(
    mut pending: ResMut<PendingLightUpload>,
    buffers: Res<RenderAssets<GpuShaderBuffer>>,
    queue: Res<RenderQueue>,
) {
    if !pending.pending {
        return;
    }
    let (Some(lights), Some(grid)) = (
        buffers.get(&PHONG_LIGHTS_BUFFER),
        buffers.get(&PHONG_LIGHT_GRID_BUFFER),
    ) else {
        return;
    };
    // Both fit by construction (at most `capacity` lights, at most the
    // limits' words); a write past the end would be a wgpu validation error.
    if pending.lights.len() as u64 <= lights.buffer.size()
        && pending.grid.len() as u64 <= grid.buffer.size()
    {
        queue.write_buffer(&lights.buffer, 0, &pending.lights);
        queue.write_buffer(&grid.buffer, 0, &pending.grid);
        pending.written = true;
    }
    pending.pending = false;
}

/// The two shared buffers as they start: `gathered`'s lights (none yet) and
/// their grid, at their full, fixed size (on the uniform path, the size the
/// shader declares).
pub(crate) fn initial_buffers(gathered: &PhongGatheredLights) -> (ShaderBuffer, ShaderBuffer) {
    let (mut grid, mut spheres, mut words) = (LightGrid::default(), Vec::new(), Vec::new());
    gathered.build_grid(&mut grid, &mut spheres);
    grid.to_words(&mut words, gathered.kind_counts().0);
    words.resize(
        LightGridLimits::for_shared_buffer(gathered.capacity)
            .buffer_words()
            .max(1),
        0,
    );
    let mut lights = encase::StorageBuffer::new(Vec::new());
    lights
        .write(&gathered.to_gpu(&grid))
        .expect("a Vec<u8> grows to whatever is written");
    let (lights_len, grid_len) = if UNIFORM_BUFFERS {
        (UNIFORM_LIGHTS_BYTES, 4 * UNIFORM_GRID_WORDS)
    } else {
        (0, 0)
    };
    (
        shared_buffer(lights.into_inner(), lights_len),
        shared_buffer(
            words.iter().flat_map(|word| word.to_le_bytes()).collect(),
            grid_len,
        ),
    )
}
