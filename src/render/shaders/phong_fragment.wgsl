// PhongMaterial's fragment stage: the maps' texels, the shadow lookups, the
// equation per pixel (Phong, flat) or the vertex's colours picked by face
// (Gouraud, flat per vertex), fog and the blend; what it reads is
// `bevy_phong::io::PhongVertexOutput`.

#import bevy_pbr::mesh_view_bindings::view
// Bevy's mesh pipeline binds the fog uniform for a view with `DistanceFog`.
#ifdef DISTANCE_FOG
#import bevy_pbr::{
    fog::{linear_fog, exponential_fog, exponential_squared_fog, atmospheric_fog},
    mesh_view_bindings::fog,
    mesh_view_types::{FOG_MODE_OFF, FOG_MODE_LINEAR, FOG_MODE_EXPONENTIAL, FOG_MODE_EXPONENTIAL_SQUARED},
}
#endif
#import bevy_phong::shading
#import bevy_phong::shadows::{no_shadows, receives_shadows, shadow_site}
#import bevy_phong::types::DEBUG_VISIBILITY
#import bevy_phong::lighting::normalize_or
#import bevy_phong::bindings::{
    material, diffuse_texture, diffuse_sampler, normal_map, normal_map_sampler,
    emissive_texture, emissive_sampler, specular_texture, specular_sampler,
    occlusion_texture, occlusion_sampler, occlusion_factor, alpha_with_vertex,
}
#ifdef PHONG_METALLIC_ROUGHNESS
#import bevy_phong::bindings::{metallic_roughness_texture, metallic_roughness_sampler}
#endif
#import bevy_phong::io::{PhongVertexOutput, camera_viewer, vertex_part, side_times}
// (Only the vertex-lighting modes have the sides' members.)
#ifdef PHONG_VERTEX_LIGHTING
#import bevy_phong::io::drawn_side
#endif

// The colour seen through the camera's `DistanceFog`, as OpenGL fogs (and
// `reference::fog::apply_fog`): C = f C_lit + (1 - f) C_fog, with f from the
// distance to the eye, the fog colour's alpha scaling the fog. Bevy's
// formulas (`bevy_pbr::fog`) on the fog's colour in the working colour
// space, its alpha clamped to [0, 1], no sun scattering (the model's fog
// has one colour), and the parameters the reference reads its own way kept
// from Bevy's formulas, which divide by zero or grow without them: a linear
// fog that ends where it starts (or before) is a step at its end, a
// negative or NaN density is no fog.
fn fogged(color: vec3<f32>, world_position: vec3<f32>) -> vec3<f32> {
#ifndef DISTANCE_FOG
    return color;
#else
    if fog.mode == FOG_MODE_OFF {
        return color;
    }
    var params = fog;
    params.base_color = vec4(shading::working_texel(fog.base_color.rgb), clamp(fog.base_color.a, 0.0, 1.0));
    params.directional_light_color = vec4(0.0);
    let z = length(world_position - view.world_position);
    let lit = vec4(color, 1.0);
    let no_scattering = vec3(0.0);
    let density = select(0.0, fog.be.x, fog.be.x > 0.0);
    if fog.mode == FOG_MODE_LINEAR {
        if !(fog.be.y > fog.be.x) {
            let covered = select(params.base_color.a, 0.0, z < fog.be.y);
            return mix(color, params.base_color.rgb, covered);
        }
        return linear_fog(params, lit, z, no_scattering).rgb;
    }
    if fog.mode == FOG_MODE_EXPONENTIAL {
        params.be.x = density;
        return exponential_fog(params, lit, z, no_scattering).rgb;
    }
    if fog.mode == FOG_MODE_EXPONENTIAL_SQUARED {
        params.be.x = density;
        return exponential_squared_fog(params, lit, z, no_scattering).rgb;
    }
    // Bevy's atmospheric fog: extinction and in-scattering per channel.
    return atmospheric_fog(params, lit, z, no_scattering).rgb;
#endif
}

// The front normal of the face, from screen-space derivatives of the world
// position. The derivative normal faces the viewer, so on a back face the front
// normal is its opposite.
fn face_normal(world_position: vec3<f32>, is_front: bool) -> vec3<f32> {
    let towards_viewer = cross(dpdy(world_position), dpdx(world_position));
    return select(-towards_viewer, towards_viewer, is_front);
}

// The unit normal a shadow lookup is biased along: the interpolated vertex
// normal (before any normal map), else the face's, on the side the viewer
// sees (Bevy's `prepare_world_normal` for double-sided materials).
#ifdef PHONG_SHADOWS
fn site_normal(in: PhongVertexOutput, is_front: bool) -> vec3<f32> {
    // The face normal, front face: towards the viewer on a front face.
    let face = normalize_or(face_normal(in.world_position, is_front), vec3(0.0, 0.0, 1.0));
#ifdef PHONG_FRAGMENT_NORMAL
    let n = normalize_or(in.world_normal, face);
#else
    let n = face;
#endif
    return select(-n, n, is_front);
}
#endif

@fragment
fn fragment(in: PhongVertexOutput, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    // The maps' texels, as sampled (linear), and the alpha.
    var diffuse_texel = vec3(1.0);
    var emissive_texel = vec3(1.0);
    var specular_texel = vec3(1.0);
    var occlusion = 1.0;
    var alpha = material.alpha;
#ifdef PHONG_INTERPOLATE_PERSPECTIVE
    let unscale = 1.0;
#else ifdef PHONG_FLAT_PER_VERTEX
    let unscale = 1.0;
#else
    let unscale = 1.0 / in.clip_w;
#endif
#ifdef PHONG_VERTEX_COLORS
#ifdef PHONG_SHADING_FLAT
    let vertex_color = in.color;
#else
    let vertex_color = in.color * unscale;
#endif
    alpha = alpha_with_vertex(vertex_color.a);
#endif
#ifdef VERTEX_UVS_A
#ifdef PHONG_DIFFUSE_TEXTURE
    let diffuse_sample = textureSample(diffuse_texture, diffuse_sampler, in.uv.xy);
    diffuse_texel = diffuse_sample.rgb;
    alpha *= diffuse_sample.a;
#endif
#ifdef PHONG_EMISSIVE_TEXTURE
    emissive_texel = textureSample(emissive_texture, emissive_sampler, in.uv.xy).rgb;
#endif
#ifdef PHONG_SPECULAR_TEXTURE
    specular_texel = textureSample(specular_texture, specular_sampler, in.uv.xy).rgb;
#endif
#ifdef PHONG_OCCLUSION_TEXTURE
#ifdef PHONG_OCCLUSION_UV_B
    let occlusion_uv = in.uv.zw;
#else
    let occlusion_uv = in.uv.xy;
#endif
    occlusion = occlusion_factor(textureSample(occlusion_texture, occlusion_sampler, occlusion_uv).r);
#endif
#ifdef PHONG_APPLY_NORMAL_MAP
    let normal_texel = textureSample(normal_map, normal_map_sampler, in.uv.xy).rgb;
#endif
#endif
    // The metallic-roughness texel (roughness in g, metalness in b): 1
    // without UVs, the factors alone.
#ifdef PHONG_METALLIC_ROUGHNESS
    var metal_texel = vec3(1.0);
#ifdef VERTEX_UVS_A
    metal_texel = textureSample(metallic_roughness_texture, metallic_roughness_sampler, in.uv.xy).rgb;
#endif
#endif
    // The diffuse texture's own texel, which the colour control multiplies
    // the emissive and specular terms by (`reference::ColorControl`).
    let texture_texel = diffuse_texel;
    // The vertex colour times the diffuse texel (glTF's base colour times
    // COLOR_0), in the per-fragment modes; the vertex-lighting modes have it
    // in their colours already (and in the shadow slots' reflectivities).
#ifdef PHONG_VERTEX_COLORS
#ifndef PHONG_VERTEX_LIGHTING
    diffuse_texel *= shading::vertex_color_tint(vertex_color.rgb);
#endif
#endif
#ifdef PHONG_ALPHA_MASK
    if alpha < material.alpha_cutoff {
        discard;
    }
#endif


    // Where shadows are looked up: this fragment, biased along the normal
    // facing the viewer's side.
#ifdef PHONG_SHADOWS
    var site = shadow_site(
        in.world_position,
        site_normal(in, is_front),
        in.position.xy,
        shading::shadows_on() && receives_shadows(in.instance_index),
    );
#else
    var site = no_shadows();
#endif

#ifdef PHONG_VERTEX_LIGHTING
    // The face's side: its own colours under two-sided lighting, else the
    // front's for both; back to their values (screen-linear: over w).
    let side = side_times(drawn_side(in, is_front), unscale);
#ifdef PHONG_SHADOW_SLOTS
    // What the slots' lights bring here, scaled by their visibility.
    // A metallic-roughness material's at this pixel's texel (the diffuse
    // and specular texels multiply the slots' terms below).
#ifdef PHONG_VERTEX_COLORS
    let slot_color = vertex_color.rgb;
#else
    let slot_color = vec3(1.0);
#endif
#ifdef PHONG_METALLIC_ROUGHNESS
    let slot_texel = metal_texel;
#else
    let slot_texel = vec3(1.0);
#endif
    var slot_reflectivities = shading::vertex_lighting_reflectivities(slot_texel, diffuse_texel, slot_color);
#ifdef PHONG_BACK_MATERIAL
    // A back face: the back material's.
    if !is_front {
        slot_reflectivities = shading::vertex_lighting_back_reflectivities(slot_color);
    }
#endif
    let slots = shading::slot_terms(slot_reflectivities, side.slot_diffuse, side.slot_specular, &site);
#endif
#ifdef PHONG_DEBUG_VIEW
    var color = side.color;
#ifdef PHONG_SHADOWS
    // The visibility view, per fragment (the vertex saw no shadow).
    if shading::DEBUG_VIEW == DEBUG_VISIBILITY {
        color = shading::debug_color(in.world_position, site.normal, true, camera_viewer(), &site);
    }
#endif
#else ifdef PHONG_COLOR_INDEX
    let color = shading::palette_color(side.color.x);
#else ifdef PHONG_VERTEX_PARTS
    var terms: shading::ShadedTerms;
#ifdef PHONG_VERTEX_AMBIENT
    // The diffuse part and the ambient part apart; the emissive term from
    // the material, as the vertex would have sent it.
    terms.ambient = side.emissive;
    terms.ambient_diffuse = side.color + terms.ambient;
#ifdef PHONG_VERTEX_COLORS
    // (Or the vertex colour, where it is I_E: interpolated as the vertex
    // sent it.)
    terms.emissive = vertex_part(shading::emissive_term(
        shading::with_vertex_color(shading::reflectivities(vec3(1.0)), vertex_color.rgb, vec3(1.0), vec3(1.0), vec3(1.0)),
    ));
#else
    terms.emissive = vertex_part(shading::emissive_term(shading::reflectivities(vec3(1.0))));
#endif
#ifdef PHONG_BACK_MATERIAL
    // (The back material's on a back face.)
    if !is_front {
#ifdef PHONG_VERTEX_COLORS
        terms.emissive = vertex_part(shading::emissive_term(shading::vertex_lighting_back_reflectivities(vertex_color.rgb)));
#else
        terms.emissive = vertex_part(shading::emissive_term(shading::vertex_lighting_back_reflectivities(vec3(1.0))));
#endif
    }
#endif
#ifdef PHONG_FOLD_EMISSIVE
    // (Or nothing, where the vertex added it to the diffuse part.)
    terms.emissive = vec3(0.0);
#endif
#else
    terms.ambient_diffuse = side.color;
    terms.ambient = vec3(0.0);
    terms.emissive = side.emissive;
#endif
    terms.specular = side.specular;
#ifdef PHONG_SHADOW_SLOTS
    terms = shading::add_terms(terms, slots);
#endif
    let color = shading::combine(
        terms,
        shading::working_texel(diffuse_texel),
        shading::working_texel(emissive_texel) * shading::emission_texture_factor(texture_texel),
        shading::working_texel(specular_texel) * shading::specular_texture_factor(texture_texel),
        occlusion,
    );
#else ifdef PHONG_SHADOW_SLOTS
    // The vertex's clamped colour plus the slots' lights, clamped.
    let color = saturate(side.color + slots.ambient_diffuse + slots.specular);
#else
    let color = side.color;
#endif
#else
#ifdef PHONG_SHADING_FLAT
    let normal = face_normal(in.world_position, is_front);
    let position = in.flat_position;
#else
#ifdef VERTEX_NORMALS
    var normal = in.world_normal;
#ifdef PHONG_APPLY_NORMAL_MAP
#ifdef VERTEX_UVS_A
    // The mikktspace mapping needs the normal and tangent at their true
    // (relative) lengths: undo the screen-linear scaling of both.
    normal = shading::mapped_normal(
        in.world_normal * unscale,
        vec4(in.world_tangent.xyz * unscale, in.world_tangent.w * unscale),
        normal_texel,
    );
#endif
#endif
#else
    let normal = face_normal(in.world_position, is_front);
#endif
    let position = in.world_position;
#endif
#ifdef PHONG_DEBUG_VIEW
    let color = shading::debug_color(position, normal, is_front, camera_viewer(), &site);
#else ifdef PHONG_COLOR_INDEX
    let color = shading::palette_color(shading::color_index(position, normal, is_front, camera_viewer(), &site));
#else
#ifdef PHONG_METALLIC_ROUGHNESS
    let material_reflectivities = shading::metallic_roughness_reflectivities(
        metal_texel, diffuse_texel, diffuse_texel, emissive_texel, specular_texel,
    );
#else
    let material_reflectivities = shading::reflectivities_mapped(diffuse_texel, emissive_texel, specular_texel);
#endif
    // A back face under two-sided lighting: the back material's, if any.
    let face_reflectivities = shading::face_reflectivities(
        material_reflectivities, is_front, diffuse_texel, emissive_texel, specular_texel,
    );
    // OpenGL's colour material: the vertex colour one of the colours.
#ifdef PHONG_VERTEX_COLORS
    let reflectivities = shading::with_vertex_color(
        face_reflectivities, vertex_color.rgb, diffuse_texel, emissive_texel, specular_texel,
    );
#else
    let reflectivities = face_reflectivities;
#endif
    let color = shading::shade(
        shading::color_controlled(reflectivities, texture_texel),
        position,
        normal,
        is_front,
        camera_viewer(),
        &site,
        occlusion,
    );
#endif
#endif
#ifdef PHONG_DEBUG_VIEW
    // As computed, byte = round(255 v), no fog; the alpha taken as 1.
    return blended(shading::encode_display(color), 1.0);
#else
#ifdef PHONG_COLOR_INDEX
    // Colour-index mode: the alpha taken as 1.
    let coverage = 1.0;
#else
    let coverage = alpha;
#endif
#ifdef DISTANCE_FOG
    return blended(shading::encode_output(fogged(color, in.world_position)), coverage);
#else
    return blended(shading::encode_output(color), coverage);
#endif
#endif
}

// What the target's blend state (Bevy's, by the material's alpha mode) takes
// for the colour `out` (as written to the target) and the alpha `a`: opaque
// and masked, alpha 1; Blend and Premultiplied `(C, a)`; Add `(a C, 0)`;
// Multiply `(a C, a)` (`bevy_phong_scanline::scanline`'s blending).
fn blended(out: vec4<f32>, a: f32) -> vec4<f32> {
    let alpha = saturate(a);
#ifdef PHONG_BLEND_ALPHA
    return vec4(out.rgb, alpha);
#else ifdef PHONG_BLEND_PREMULTIPLIED
    return vec4(out.rgb, alpha);
#else ifdef PHONG_BLEND_ADD
    return vec4(out.rgb * alpha, 0.0);
#else ifdef PHONG_BLEND_MULTIPLY
    return vec4(out.rgb * alpha, alpha);
#else
    return vec4(out.rgb, 1.0);
#endif
}
