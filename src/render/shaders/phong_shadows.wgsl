#define_import_path bevy_phong::shadows

// A light's visibility S at a fragment (`SPEC.md` §7), from the shadow maps
// Bevy renders for it (`light::shadows`: a stand-in Bevy light, or the Bevy
// light the Phong light was bridged from), sampled with `bevy_pbr::shadows`
// and filtered by the camera's `ShadowFilteringMethod`. Only the fragment
// stage can read Bevy's shadow bindings; the vertex stage sees S = 1.

#import bevy_phong::types::{
    PhongLight, SHADOW_INDEX_MASK, SHADOW_SOURCE_SHIFT, SHADOW_SOURCE_CUBE, SHADOW_SOURCE_SPOT,
    SHADOW_SOURCE_DIRECTIONAL, SHADOW_SLOT_SHIFT, SHADOW_CASTS,
}
#ifdef PHONG_SHADOWS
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
// window position (for the filters' noise), and whether shadows apply at
// all (the shadow toggle is on and the mesh receives shadows).
struct ShadowSite {
    position: vec3<f32>,
    normal: vec3<f32>,
    frag_coord: vec2<f32>,
    on: bool,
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
    return i32((light.shadow >> SHADOW_SLOT_SHIFT) & 7u) - 1;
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
// light's: how a directional light finds its stand-in among the view's.
const SAME_DIRECTION: f32 = 0.9999;

// S of `light` at `site`: 1 where it has no shadow map (yet, or past
// Bevy's limits), or where shadows do not apply.
fn visibility(light: PhongLight, site: ShadowSite) -> f32 {
#ifdef PHONG_SHADOWS
#ifndef PHONG_VERTEX_STAGE
    if !site.on || !casts(light) {
        return 1.0;
    }
    let source = (light.shadow >> SHADOW_SOURCE_SHIFT) & 3u;
    let id = light.shadow & SHADOW_INDEX_MASK;
    let p = vec4(site.position, 1.0);
    if source == SHADOW_SOURCE_CUBE || source == SHADOW_SOURCE_SPOT {
        let bevy_light = &view_bindings::clustered_lights.data[id];
        if ((*bevy_light).flags & POINT_LIGHT_FLAGS_SHADOWS_ENABLED_BIT) == 0u {
            return 1.0;
        }
        if source == SHADOW_SOURCE_CUBE {
            return shadows::fetch_point_shadow(id, p, site.normal, site.frag_coord);
        }
        return shadows::fetch_spot_shadow(
            id,
            p,
            site.normal,
            (*bevy_light).shadow_map_near_z,
            site.frag_coord,
        );
    }
    if source == SHADOW_SOURCE_DIRECTIONAL {
        // Bevy's directional lights are listed per view (filtered by render
        // layers): the one with shadows shining the same way.
        let to_light = -light.direction;
        for (var i = 0u; i < view_bindings::lights.n_directional_lights; i += 1u) {
            let d = &view_bindings::lights.directional_lights[i];
            if ((*d).flags & DIRECTIONAL_LIGHT_FLAGS_SHADOWS_ENABLED_BIT) != 0u
                && dot((*d).direction_to_light, to_light) > SAME_DIRECTION {
                let m = view_bindings::view.view_from_world;
                let view_z = dot(vec4(m[0].z, m[1].z, m[2].z, m[3].z), p);
                return shadows::fetch_directional_shadow(i, p, site.normal, view_z, site.frag_coord);
            }
        }
    }
#endif
#endif
    return 1.0;
}
