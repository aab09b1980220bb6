//! Which of Bevy's shadow maps each shadow-casting Phong light samples: the
//! render world finds its stand-in (or its own Bevy light) among Bevy's
//! lights of the frame and writes where it is into the light's
//! [`shadow_word`] in the light buffer.
//!
//! Point and spot lights: their index in Bevy's clustered lights
//! (`GlobalClusterableObjectMeta::entity_to_index`, refilled every frame by
//! Bevy's `prepare_lights`), the same in every view. Directional lights are
//! listed per view, filtered by render layers, so no index fits every view:
//! the render world tags each directional stand-in (its extracted
//! `sun_disk_intensity`, set to minus its tag: a stand-in's colour is zero,
//! and Bevy's sun disk skips a negative intensity, so no picture changes)
//! and writes the tag into the Phong light's word, and the shader looks the
//! tag up among the view's directional lights (`phong_shadows.wgsl`). A
//! Bevy directional light bridged into a Phong light is the app's own, not
//! tagged: the shader takes the view's untagged light with shadows that
//! shines the same way.

use bevy::{
    light::{DirectionalLight, PointLight, SpotLight},
    pbr::{ExtractedDirectionalLight, GlobalClusterableObjectMeta},
    prelude::*,
    render::{
        Extract, render_asset::RenderAssets, renderer::RenderQueue, storage::GpuShaderBuffer,
        sync_world::RenderEntity,
    },
};

use super::{
    PendingLightUpload,
    gpu_types::{
        CASTER_TABLE_OFFSET, LIGHT_BYTES, LIGHT_SHADOW_OFFSET, LIGHTS_HEADER_BYTES, shadow_word,
    },
};
use super::{gather::PhongGatheredLights, shared_buffers::PHONG_LIGHTS_BUFFER};
use crate::{light::shadows::PhongLightStandIn, limits::MAX_SHADOW_CASTERS};

/// One shadow-casting light as the render world sees it this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Source {
    /// Its index in the light buffer.
    light: u32,
    /// Its vertex-lighting slot.
    slot: Option<u32>,
    /// Which of Bevy's lights renders its maps, and what kind it is.
    bevy: Option<(Entity, u32)>,
    /// That Bevy light is the Phong light's stand-in (not its own).
    stand_in: bool,
}

/// The tag of the directional stand-in of the `order`-th shadow source
/// (the index bits of its light's [`shadow_word`]): 1 and up; 0 is none.
fn directional_tag(order: usize) -> u32 {
    order as u32 + 1
}

/// The render world's shadow sources of the frame, the words last written
/// (light index, word) and the caster table.
#[derive(Resource, Debug, Default)]
pub(crate) struct ShadowSources {
    sources: Vec<Source>,
    written: Vec<(u32, u32)>,
    current: Vec<(u32, u32)>,
    table: CasterTable,
    written_table: CasterTable,
}

/// Every Bevy light's render entity and kind.
type BevyLightKinds<'w, 's> = Query<
    'w,
    's,
    (
        &'static RenderEntity,
        Has<PointLight>,
        Has<SpotLight>,
        Has<DirectionalLight>,
    ),
>;

/// Finds, for every light that casts shadows, the render entity of the Bevy
/// light that renders its maps and which kind of map it is.
pub(crate) fn extract_shadow_sources(
    gathered: Extract<Res<PhongGatheredLights>>,
    stand_ins: Extract<Query<&PhongLightStandIn>>,
    bevy_lights: Extract<BevyLightKinds>,
    mut sources: ResMut<ShadowSources>,
) {
    let sources = &mut *sources;
    sources.sources.clear();
    for (order, &light) in gathered.casters().iter().enumerate() {
        let entity = gathered.entities()[light as usize];
        let stand_in = stand_ins.get(entity).ok().map(PhongLightStandIn::stand_in);
        let source = stand_in.unwrap_or(entity);
        let bevy = bevy_lights
            .get(source)
            .ok()
            .and_then(|(render, point, spot, directional)| {
                let kind = if point {
                    shadow_word::SOURCE_CUBE
                } else if spot {
                    shadow_word::SOURCE_SPOT
                } else if directional {
                    shadow_word::SOURCE_DIRECTIONAL
                } else {
                    return None;
                };
                Some((render.id(), kind))
            });
        sources.sources.push(Source {
            light,
            slot: (order < super::VERTEX_SHADOW_SLOTS).then_some(order as u32),
            bevy,
            stand_in: stand_in.is_some(),
        });
    }
}

/// Tags the extracted light of each directional stand-in with its source's
/// [`directional_tag`]: `sun_disk_intensity` is minus the tag (see the
/// module docs), so that the fragment stage finds the stand-in among the
/// view's directional lights whatever else shines the same way.
///
/// Runs in the render world's `CreateViews` step, before Bevy's
/// `prepare_lights` writes the view's directional lights.
pub(crate) fn tag_directional_stand_ins(
    sources: Res<ShadowSources>,
    mut lights: Query<&mut ExtractedDirectionalLight>,
) {
    for (order, source) in sources.sources.iter().enumerate() {
        if let (true, Some((entity, shadow_word::SOURCE_DIRECTIONAL))) =
            (source.stand_in, source.bevy)
            && let Ok(mut light) = lights.get_mut(entity)
        {
            light.sun_disk_intensity = -(directional_tag(order) as f32);
        }
    }
}

/// Writes each shadow-casting light's [`shadow_word`] into the light buffer
/// where it changed, or everywhere after the buffer was rewritten: Bevy's
/// index of its light this frame (point and spot), or "directional" and its
/// stand-in's tag, or
/// "no map" where Bevy has none for it (not extracted, hidden), and its
/// caster slot; and the header's caster table, the lights with a map
/// ordered by kind (cube maps, spot maps, cascades) so that the fragment
/// stage looks each up once in a loop of its kind (`phong_shadows.wgsl`).
///
/// Runs in the render world's `PrepareResources` step, after Bevy's
/// `prepare_lights` and after the light buffer's upload.
pub(crate) fn write_shadow_words(
    mut sources: ResMut<ShadowSources>,
    clustered: Res<GlobalClusterableObjectMeta>,
    buffers: Res<RenderAssets<GpuShaderBuffer>>,
    queue: Res<RenderQueue>,
    mut upload: ResMut<PendingLightUpload>,
) {
    let Some(buffer) = buffers.get(&PHONG_LIGHTS_BUFFER) else {
        return;
    };
    let rewritten = core::mem::take(&mut upload.written);
    let ShadowSources {
        sources,
        written,
        current,
        table,
        written_table,
    } = &mut *sources;
    current.clear();
    current.extend(sources.iter().enumerate().map(|(order, s)| {
        let (kind, index) = match s.bevy {
            Some((_, shadow_word::SOURCE_DIRECTIONAL)) => (
                shadow_word::SOURCE_DIRECTIONAL,
                if s.stand_in {
                    directional_tag(order)
                } else {
                    0
                },
            ),
            Some((entity, kind)) => clustered
                .entity_to_index
                .get(&entity)
                .filter(|&&index| index <= shadow_word::INDEX_MASK as usize)
                .map_or((shadow_word::SOURCE_NONE, 0), |&index| (kind, index as u32)),
            None => (shadow_word::SOURCE_NONE, 0),
        };
        (s.light, shadow_word::encode(kind, index, s.slot))
    }));
    *table = CasterTable::default();
    for (kind, count) in [
        shadow_word::SOURCE_CUBE,
        shadow_word::SOURCE_SPOT,
        shadow_word::SOURCE_DIRECTIONAL,
    ]
    .into_iter()
    .zip(0..)
    {
        // The lights in a vertex-lighting slot first: the vertex-lighting
        // modes look up only theirs (`slot_counts`).
        for in_slot in [true, false] {
            for (light, word) in current.iter_mut() {
                let source = (*word >> shadow_word::SOURCE_SHIFT) & 3;
                let slot = (*word >> shadow_word::SLOT_SHIFT) & shadow_word::SLOT_MASK;
                if source != kind || (slot != 0) != in_slot || table.len >= MAX_SHADOW_CASTERS {
                    continue;
                }
                *word = shadow_word::with_caster(*word, Some(table.len as u32));
                table.lights[table.len] = *light;
                table.counts[count] += 1;
                if in_slot {
                    table.slot_counts[count] += 1;
                }
                table.len += 1;
            }
        }
    }
    for (i, &(light, word)) in current.iter().enumerate() {
        if rewritten || written.get(i) != Some(&(light, word)) {
            let offset = LIGHTS_HEADER_BYTES + LIGHT_BYTES * light as u64 + LIGHT_SHADOW_OFFSET;
            if offset + 4 <= buffer.buffer.size() {
                queue.write_buffer(&buffer.buffer, offset, &word.to_le_bytes());
            }
        }
    }
    if rewritten || table != written_table {
        queue.write_buffer(&buffer.buffer, CASTER_TABLE_OFFSET, &table.to_bytes());
        *written_table = *table;
    }
    core::mem::swap(written, current);
}

/// The header's caster table as the render world last built it:
/// [`GpuPhongLights::caster_counts`](super::GpuPhongLights::caster_counts)
/// and [`caster_lights`](super::GpuPhongLights::caster_lights).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct CasterTable {
    /// How many lights cast through cube maps, spot maps, cascades.
    counts: [u32; 3],
    /// How many of each kind's (the first ones) are in a vertex-lighting
    /// slot.
    slot_counts: [u32; 3],
    /// The lights' indices in the light buffer, in that order.
    lights: [u32; MAX_SHADOW_CASTERS],
    /// How many entries of `lights` are in use.
    len: usize,
}

impl CasterTable {
    /// The table's bytes as the header holds them: the counts as a
    /// `vec4<u32>` (`w`: the slot counts, [`shadow_word::SLOT_COUNT_BITS`]
    /// bits each), then the lights.
    fn to_bytes(self) -> [u8; 16 + 4 * MAX_SHADOW_CASTERS] {
        let mut bytes = [0; 16 + 4 * MAX_SHADOW_CASTERS];
        let slots = self.slot_counts.iter().zip(0..).fold(0, |w, (&n, k)| {
            w | (n << (k * shadow_word::SLOT_COUNT_BITS))
        });
        let words = self.counts.into_iter().chain([slots]).chain(self.lights);
        for (chunk, word) in bytes.chunks_exact_mut(4).zip(words) {
            chunk.copy_from_slice(&word.to_le_bytes());
        }
        bytes
    }
}
