#define_import_path bevy_phong::shadows

// A light's visibility S at a fragment (`SPEC.md` §7), from the shadow maps
// Bevy renders for it (`light::shadows`: a stand-in Bevy light, or the Bevy
// light the Phong light was bridged from), sampled with `bevy_pbr::shadows`
// and filtered by the camera's `ShadowFilteringMethod`. Only the fragment
// stage can read Bevy's shadow bindings; the vertex stage sees S = 1.
//
// A fragment looks each casting light's map up once, before the light loop
// (`shadow_site`), in one loop per kind of map over the header's caster
// table: a GPU (and a software rasterizer, whose branches run both sides)
// then runs each fetch once per caster, not the three kinds' fetches for
// every light the loop visits.

#import bevy_phong::types::{
    PhongLight, SHADOW_INDEX_MASK, SHADOW_SLOT_SHIFT, SHADOW_SLOT_MASK, SHADOW_CASTER_SHIFT,
    SHADOW_CASTER_MASK, SHADOW_CASTS, MAX_SHADOW_CASTERS, SLOT_COUNT_BITS,
}
#ifdef PHONG_SHADOWS
#import bevy_phong::bindings::lights
#import bevy_pbr::{
    mesh_bindings::mesh,
    mesh_types::MESH_FLAGS_SHADOW_RECEIVER_BIT,
}
#ifndef PHONG_VERTEX_STAGE
#import bevy_pbr::{
    mesh_view_bindings as view_bindings,
    mesh_view_types::{POINT_LIGHT_FLAGS_SHADOWS_ENABLED_BIT, DIRECTIONAL_LIGHT_FLAGS_SHADOWS_ENABLED_BIT},
    shadows,
}
#endif
#endif

// Where a fragment's visibility is looked up: the world position, the unit
// normal the lookup is biased along (the shading normal before any normal
// map, on the light's side under two-sided lighting), the fragment's
// window position (for the filters' noise), whether shadows apply at all
// (the shadow toggle is on and the mesh receives shadows), and the S of
// each light of the caster table there (`shadow_site`).
struct ShadowSite {
    position: vec3<f32>,
    normal: vec3<f32>,
    frag_coord: vec2<f32>,
    on: bool,
    s: array<f32, MAX_SHADOW_CASTERS>,
}

// A site where no shadow falls (the vertex stage, a mesh that does not
// receive shadows, shadows toggled off).
fn no_shadows() -> ShadowSite {
    var site: ShadowSite;
    site.position = vec3(0.0);
    site.normal = vec3(0.0, 0.0, 1.0);
    site.frag_coord = vec2(0.0);
    site.on = false;
    return site;
}

// Whether the light casts shadows (its `shadows` is on).
fn casts(light: PhongLight) -> bool {
    return (light.shadow & SHADOW_CASTS) != 0u;
}

// The light's vertex-lighting slot (0 to 3), or -1.
fn shadow_slot(light: PhongLight) -> i32 {
    return i32((light.shadow >> SHADOW_SLOT_SHIFT) & SHADOW_SLOT_MASK) - 1;
}

// The light's slot in the caster table (0 to MAX_SHADOW_CASTERS - 1), or -1
// where it has no shadow map (yet, or past the table).
fn caster_slot(light: PhongLight) -> i32 {
    return i32((light.shadow >> SHADOW_CASTER_SHIFT) & SHADOW_CASTER_MASK) - 1;
}

// Whether the mesh drawn as instance `instance_index` receives shadows
// (Bevy's `NotShadowReceiver` clears the flag); in either stage.
fn receives_shadows(instance_index: u32) -> bool {
#ifdef PHONG_SHADOWS
    return (mesh[instance_index].flags & MESH_FLAGS_SHADOW_RECEIVER_BIT) != 0u;
#else
    return false;
#endif
}

// Two unit directions this close (the cosine of about 0.8°) are the same
// light's: how a Phong light bridged from a Bevy directional light (no
// stand-in, no tag) finds that light among the view's.
const SAME_DIRECTION: f32 = 0.9999;

#ifdef PHONG_SHADOWS
#ifndef PHONG_VERTEX_STAGE
// The light buffer's index of the light in caster slot `slot`.
fn caster_light(slot: u32) -> u32 {
    return lights.caster_lights[slot / 4u][slot % 4u];
}

// Bevy's index, among the view's directional lights with shadows, of the
// one that renders `light`'s maps: its stand-in, whose sun-disk intensity
// the render world set to minus the tag in the light's shadow word
// (`shadow_sources.rs`); with no tag (a bridged Bevy light), the untagged
// one that shines as `light` does. The view's count where none does.
fn bevy_directional(light: PhongLight) -> u32 {
    let tag = light.shadow & SHADOW_INDEX_MASK;
    let to_light = -light.direction;
    let count = view_bindings::lights.n_directional_lights;
    var found = count;
    for (var i = 0u; i < count; i += 1u) {
        let d = &view_bindings::lights.directional_lights[i];
        let tagged = (*d).sun_disk_intensity < 0.0;
        let same = select(
            !tagged && dot((*d).direction_to_light, to_light) > SAME_DIRECTION,
            (*d).sun_disk_intensity == -f32(tag),
            tag != 0u
        );
        if found == count && ((*d).flags & DIRECTIONAL_LIGHT_FLAGS_SHADOWS_ENABLED_BIT) != 0u && same {
            found = i;
        }
    }
    return found;
}
#endif
#endif

#ifdef PHONG_SHADOWS
#ifndef PHONG_VERTEX_STAGE
// Whether a point or spot light can reach `position` (its `range`, as
// `lighting::point_arrival` tells it first).
fn within_reach(light: PhongLight, position: vec3<f32>) -> bool {
    let to_light = light.position - position;
    return dot(to_light, to_light) <= light.range * light.range;
}
#endif
#endif

// The site of a fragment at `position` with the lookup normal `normal` and
// window position `frag_coord`, with the S of every light of the caster
// table (1 where Bevy has no map for it); `on` false: no shadows at all.
fn shadow_site(position: vec3<f32>, normal: vec3<f32>, frag_coord: vec2<f32>, on: bool) -> ShadowSite {
    var site: ShadowSite;
    site.position = position;
    site.normal = normal;
    site.frag_coord = frag_coord;
    site.on = on;
#ifdef PHONG_SHADOWS
#ifndef PHONG_VERTEX_STAGE
    let p = vec4(position, 1.0);
    // No lookup at all where shadows do not apply.
    let counts = select(vec4(0u), lights.caster_counts, on);
    let spots_start = counts.x;
    let directionals_start = counts.x + counts.y;
#ifdef PHONG_SHADOW_SLOTS
    // The vertex-lighting modes shade only the slots' lights with their S:
    // only theirs are looked up, the first of each kind in the table.
    let bits = counts.w;
    let mask = (1u << SLOT_COUNT_BITS) - 1u;
    let points_end = bits & mask;
    let spots_end = spots_start + ((bits >> SLOT_COUNT_BITS) & mask);
    let end = min(directionals_start + ((bits >> (2u * SLOT_COUNT_BITS)) & mask), MAX_SHADOW_CASTERS);
#else
    let points_end = counts.x;
    let spots_end = directionals_start;
    let end = min(directionals_start + counts.z, MAX_SHADOW_CASTERS);
#endif
    // A point or spot caster's map is looked up only within the light's
    // reach: beyond it the light brings nothing, whatever S is.
    for (var slot = 0u; slot < points_end; slot += 1u) {
        let light = &lights.lights[caster_light(slot)];
        let id = (*light).shadow & SHADOW_INDEX_MASK;
        site.s[slot] = 1.0;
        if (view_bindings::clustered_lights.data[id].flags & POINT_LIGHT_FLAGS_SHADOWS_ENABLED_BIT) != 0u
            && within_reach(*light, position) {
            site.s[slot] = shadows::fetch_point_shadow(id, p, normal, frag_coord);
        }
    }
    for (var slot = spots_start; slot < spots_end; slot += 1u) {
        let light = &lights.lights[caster_light(slot)];
        let id = (*light).shadow & SHADOW_INDEX_MASK;
        let bevy_light = &view_bindings::clustered_lights.data[id];
        site.s[slot] = 1.0;
        if ((*bevy_light).flags & POINT_LIGHT_FLAGS_SHADOWS_ENABLED_BIT) != 0u && within_reach(*light, position) {
            site.s[slot] = shadows::fetch_spot_shadow(id, p, normal, (*bevy_light).shadow_map_near_z, frag_coord);
        }
    }
    for (var slot = directionals_start; slot < end; slot += 1u) {
        let i = bevy_directional(lights.lights[caster_light(slot)]);
        site.s[slot] = 1.0;
        if i < view_bindings::lights.n_directional_lights {
            let m = view_bindings::view.view_from_world;
            let view_z = dot(vec4(m[0].z, m[1].z, m[2].z, m[3].z), p);
            site.s[slot] = shadows::fetch_directional_shadow(i, p, normal, view_z, frag_coord);
        }
    }
#endif
#endif
    return site;
}

// S of `light` at `site`: 1 where it has no shadow map (yet, or past
// Bevy's limits or the caster table), or where shadows do not apply. The
// site comes by pointer: a copy of its array for each light cost more than
// the lookup.
fn visibility(light: PhongLight, site: ptr<function, ShadowSite>) -> f32 {
    let slot = caster_slot(light);
    if !(*site).on || slot < 0 {
        return 1.0;
    }
    return (*site).s[slot];
}
