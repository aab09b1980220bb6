// PhongMaterial: flat, Gouraud or Phong shading, chosen by shader defs.
//
// - Phong (no def): the vertex stage places the mesh, the fragment stage
//   interpolates the normal, renormalizes it and evaluates the equation.
// - PHONG_SHADING_GOURAUD: the vertex stage evaluates the whole equation (both
//   faces under two-sided lighting, PHONG_TWO_SIDED) and clamps what it
//   outputs; the fragment
//   stage only picks the face's interpolated colour. With a texture map, the
//   vertex sends the equation's three parts (ambient + diffuse, emissive,
//   specular), each clamped; the fragment stage multiplies each by its map's
//   texel and clamps the sum.
// - PHONG_SHADING_FLAT: the equation with the face normal at the face's first
//   (provoking) vertex, constant across the face but for the texture maps.
//   With PHONG_FLAT_PER_VERTEX (the material says the mesh's normals are its
//   faces', `PhongMaterial::flat_vertex_normals`) the vertex stage evaluates
//   it, as Gouraud does, and the face shows its provoking vertex's value
//   (`@interpolate(flat)`); else the fragment stage evaluates it with the
//   normal from the position's derivatives.
// - PHONG_INTERPOLATE_PERSPECTIVE: perspective-correct interpolation of
//   colours and normals instead of the course's screen-linear interpolation
//   (see `PhongVertexOutput`).
// - PHONG_DIFFUSE_TEXTURE, PHONG_EMISSIVE_TEXTURE, PHONG_SPECULAR_TEXTURE:
//   maps multiplying K_A and K_D, I_E, K_S; PHONG_NORMAL_MAP (with the mesh's
//   tangents, Phong shading only: PHONG_APPLY_NORMAL_MAP): a tangent-space
//   normal map; PHONG_OCCLUSION_TEXTURE: an ambient-occlusion map scaling
//   the ambient terms (on the mesh's second UV set with
//   PHONG_OCCLUSION_UV_B; Gouraud and flat per vertex send the ambient part
//   apart, PHONG_VERTEX_AMBIENT);
//   PHONG_ALPHA_MASK: pixels whose alpha is below the cut-off are discarded.
// - PHONG_DEBUG_VIEW (a number, `render::debug_view_id`): a debug view
//   (`reference::debug`) instead of the picture, evaluated where the mode
//   evaluates the equation, written as it is.
// - PHONG_COLOR_INDEX: OpenGL's colour-index lighting: each mode computes the
//   lit index instead of the colour (Gouraud: per vertex, interpolated) and
//   shows it through the palette; the texture maps are not applied.
// - PHONG_SHADOWS: some light casts shadows. The fragment stage looks up each
//   shadow-casting light's visibility S at the fragment (`bevy_phong::shadows`)
//   and scales the light's diffuse and specular terms by it. The vertex stage
//   cannot read Bevy's shadow maps: with PHONG_SHADOW_SLOTS (Gouraud and flat
//   per vertex, RGBA, no debug view) it leaves the direct terms of the lights
//   in the four shadow slots out of the colours it sends and sends their
//   diffuse and specular factors apart, for the fragment stage to scale by S
//   (`shading::slot_terms`).

#import bevy_pbr::{
    forward_io::Vertex,
    mesh_bindings,
    mesh_functions,
    mesh_view_bindings::view,
    view_transformations::position_world_to_clip,
}
// Bevy's mesh pipeline binds the fog uniform for a view with `DistanceFog`.
#ifdef DISTANCE_FOG
#import bevy_pbr::{
    mesh_view_bindings::fog,
    mesh_view_types::{FOG_MODE_OFF, FOG_MODE_LINEAR, FOG_MODE_EXPONENTIAL, FOG_MODE_EXPONENTIAL_SQUARED},
}
#endif
#ifdef SKINNED
#import bevy_pbr::skinning
#endif
// Bevy's mesh pipeline binds the morph targets and weights of a mesh that has
// them (`MeshPipelineKey::MORPH_TARGETS`).
#ifdef MORPH_TARGETS
#import bevy_pbr::morph
#endif
#import bevy_phong::shading
#import bevy_phong::shadows::{no_shadows, receives_shadows, shadow_site}
#import bevy_phong::types::{Reflectivities, DEBUG_VISIBILITY}
#import bevy_phong::lighting::normalize_or
#import bevy_phong::bindings::{
    material, diffuse_texture, diffuse_sampler, normal_map, normal_map_sampler,
    emissive_texture, emissive_sampler, specular_texture, specular_sampler,
    occlusion_texture, occlusion_sampler, occlusion_factor, map_uv, usable_vertex_color,
}

// Set from Rust (`PhongMaterialKey`): PHONG_VERTEX_LIGHTING, the vertex stage
// evaluates the equation (Gouraud, flat per vertex); PHONG_VERTEX_PARTS, it
// does with any texture map and sends the three parts of the equation;
// PHONG_FRAGMENT_POSITION (flat and Phong shading) and PHONG_FRAGMENT_NORMAL
// (Phong shading): the fragment stage reads the world position (also with
// fog) and normal, else they are not sent;
// PHONG_APPLY_NORMAL_MAP, a normal map in Phong shading on a mesh with
// tangents, perturbs the normal.

// Screen-linear interpolation (the course's scan lines, no def) is computed
// from the rasterizer's perspective-correct interpolation: a vertex value I is
// sent as I * w (w: the vertex's clip-space w) next to w itself, and
// interpolated(I * w) / interpolated(w) = sum(b_i I_i) with b_i the
// screen-space barycentric weights, exactly `@interpolate(linear)`. Unlike
// `@interpolate(linear)`, it stays defined for triangles the near plane clips,
// whose vertices behind the camera have no screen position.
struct PhongVertexOutput {
    @builtin(position) position: vec4<f32>,
    // World positions are always interpolated perspective-correctly.
#ifdef PHONG_FRAGMENT_POSITION
    @location(0) world_position: vec3<f32>,
#else ifdef DISTANCE_FOG
    @location(0) world_position: vec3<f32>,
#endif
#ifdef PHONG_FRAGMENT_NORMAL
    // Times w in screen-linear mode.
    @location(1) world_normal: vec3<f32>,
#endif
#ifdef VERTEX_UVS_A
#ifdef PHONG_OCCLUSION_UV_B
    // The first UV set in xy, the second (the occlusion map's) in zw.
    @location(2) uv: vec4<f32>,
#else
    @location(2) uv: vec2<f32>,
#endif
#endif
    // The equation evaluated per vertex. With texture maps: the ambient +
    // diffuse part, then the specular and emissive parts; with an occlusion
    // map (PHONG_VERTEX_AMBIENT) the diffuse part, the specular part and
    // the ambient part in the emissive's place (the fragment stage takes
    // the emissive term from the material: it is the same everywhere). The
    // back face's only with two-sided lighting. Gouraud: interpolated, times w in
    // screen-linear mode; flat: the provoking vertex's.
#ifdef PHONG_FLAT_PER_VERTEX
    @location(3) @interpolate(flat) front_color: vec3<f32>,
#ifdef PHONG_TWO_SIDED
    @location(4) @interpolate(flat) back_color: vec3<f32>,
#endif
#ifdef PHONG_VERTEX_PARTS
    @location(5) @interpolate(flat) front_specular: vec3<f32>,
    @location(10) @interpolate(flat) front_emissive: vec3<f32>,
#ifdef PHONG_TWO_SIDED
    @location(6) @interpolate(flat) back_specular: vec3<f32>,
    @location(11) @interpolate(flat) back_emissive: vec3<f32>,
#endif
#endif
#else ifdef PHONG_SHADING_GOURAUD
    @location(3) front_color: vec3<f32>,
#ifdef PHONG_TWO_SIDED
    @location(4) back_color: vec3<f32>,
#endif
#ifdef PHONG_VERTEX_PARTS
    @location(5) front_specular: vec3<f32>,
    @location(10) front_emissive: vec3<f32>,
#ifdef PHONG_TWO_SIDED
    @location(6) back_specular: vec3<f32>,
    @location(11) back_emissive: vec3<f32>,
#endif
#endif
#endif
#ifdef PHONG_SHADING_FLAT
#ifndef PHONG_FLAT_PER_VERTEX
    @location(7) @interpolate(flat) flat_position: vec3<f32>,
#endif
#endif
#ifndef PHONG_INTERPOLATE_PERSPECTIVE
    @location(8) clip_w: f32,
#endif
#ifdef PHONG_APPLY_NORMAL_MAP
    // Times w in screen-linear mode, as the normal.
    @location(9) world_tangent: vec4<f32>,
#endif
#ifdef PHONG_SHADOWS
    // Whose mesh flags say whether it receives shadows.
    @location(12) @interpolate(flat) instance_index: u32,
#endif
    // The shadow slots' diffuse and specular factors (slot k in component
    // k), per face side; as the colours are interpolated. Locations 7 and 9
    // are free in the vertex-lighting modes.
    // The mesh's vertex colour (`Mesh::ATTRIBUTE_COLOR`, linear RGBA), which
    // multiplies K_A, K_D and the alpha as the diffuse texel does: flat
    // shading takes the provoking vertex's, the others interpolate it as
    // they interpolate the normal (times w in screen-linear mode).
#ifdef PHONG_VERTEX_COLORS
#ifdef PHONG_SHADING_FLAT
    @location(15) @interpolate(flat) color: vec4<f32>,
#else
    @location(15) color: vec4<f32>,
#endif
#endif
#ifdef PHONG_SHADOW_SLOTS
#ifdef PHONG_FLAT_PER_VERTEX
    @location(13) @interpolate(flat) front_slot_diffuse: vec4<f32>,
    @location(14) @interpolate(flat) front_slot_specular: vec4<f32>,
#ifdef PHONG_TWO_SIDED
    @location(7) @interpolate(flat) back_slot_diffuse: vec4<f32>,
    @location(9) @interpolate(flat) back_slot_specular: vec4<f32>,
#endif
#else
    @location(13) front_slot_diffuse: vec4<f32>,
    @location(14) front_slot_specular: vec4<f32>,
#ifdef PHONG_TWO_SIDED
    @location(7) back_slot_diffuse: vec4<f32>,
    @location(9) back_slot_specular: vec4<f32>,
#endif
#endif
#endif
}

#ifdef MORPH_TARGETS
// The vertex displaced by the mesh's morph targets, each by its weight
// (`MeshMorphWeights`): positions, normals and tangents, in the mesh's own
// space, before skinning (as Bevy's mesh and prepass shaders morph it, so that
// the shadow maps see the same shape); `bevy_phong_scanline::world_raster` does the same on
// the CPU.
fn morphed(unmorphed: Vertex) -> Vertex {
    var v = unmorphed;
    let instance = unmorphed.instance_index;
    let index = unmorphed.index - mesh_bindings::mesh[instance].first_vertex_index;
    for (var i = 0u; i < morph::layer_count(instance); i++) {
        let weight = morph::weight_at(i, instance);
        if weight == 0.0 {
            continue;
        }
        v.position += weight * morph::morph_position(index, i, instance);
#ifdef VERTEX_NORMALS
        v.normal += weight * morph::morph_normal(index, i, instance);
#endif
#ifdef VERTEX_TANGENTS
        v.tangent += vec4(weight * morph::morph_tangent(index, i, instance), 0.0);
#endif
    }
    return v;
}
#endif

@vertex
fn vertex(
    unmorphed: Vertex,
#ifdef PHONG_FLAT_PER_VERTEX
#ifndef MORPH_TARGETS
    // (With morph targets, Bevy's `Vertex` has it as `index`.)
    @builtin(vertex_index) vertex_index: u32,
#endif
#endif
) -> PhongVertexOutput {
    var out: PhongVertexOutput;
#ifdef MORPH_TARGETS
    let vertex = morphed(unmorphed);
#ifdef PHONG_FLAT_PER_VERTEX
    let vertex_index = unmorphed.index;
#endif
#else
    let vertex = unmorphed;
#endif
#ifdef SKINNED
    let world_from_local = skinning::skin_model(
        vertex.joint_indices,
        vertex.joint_weights,
        vertex.instance_index,
    );
#else
    let world_from_local = mesh_functions::get_world_from_local(vertex.instance_index);
#endif
    let world_position = mesh_functions::mesh_position_local_to_world(
        world_from_local,
        vec4(vertex.position, 1.0),
    );
    out.position = position_world_to_clip(world_position.xyz);
#ifdef VERTEX_NORMALS
#ifdef SKINNED
    let world_normal = skinning::skin_normals(world_from_local, vertex.normal);
#else
    let world_normal = mesh_functions::mesh_normal_local_to_world(vertex.normal, vertex.instance_index);
#endif
#else
    // No vertex normals: Phong and flat shading use the face normal; Gouraud
    // falls back to the view vector.
    let world_normal = vec3(0.0);
#endif
#ifdef PHONG_FRAGMENT_POSITION
    out.world_position = world_position.xyz;
#else ifdef DISTANCE_FOG
    out.world_position = world_position.xyz;
#endif
#ifdef PHONG_FRAGMENT_NORMAL
    out.world_normal = world_normal;
#endif
#ifdef VERTEX_UVS_A
    // Through the material's UV transform here: an affine map commutes with
    // the interpolation.
#ifdef PHONG_OCCLUSION_UV_B
    out.uv = vec4(map_uv(vertex.uv), map_uv(vertex.uv_b));
#else
    out.uv = map_uv(vertex.uv);
#endif
#endif
#ifdef PHONG_SHADOWS
    out.instance_index = vertex.instance_index;
#endif
#ifdef PHONG_VERTEX_COLORS
    let vertex_color = usable_vertex_color(vertex.color);
    out.color = vertex_color;
#endif
#ifdef PHONG_APPLY_NORMAL_MAP
    out.world_tangent = mesh_functions::mesh_tangent_local_to_world(
        world_from_local,
        vertex.tangent,
        vertex.instance_index,
    );
#endif

#ifdef PHONG_VERTEX_LIGHTING
#ifdef PHONG_FLAT_PER_VERTEX
    // Only a triangle's first (provoking) vertex is seen: in a mesh without
    // indices, every third from the mesh's first; the others skip the
    // equation.
    let first = mesh_bindings::mesh[vertex.instance_index].first_vertex_index;
    let seen = (vertex_index - first) % 3u == 0u;
#else
    let seen = true;
#endif
    // The whole equation at the vertex, with the vertex normal; for the back
    // face too under two-sided lighting.
    if seen {
    let viewer = camera_viewer();
    // The vertex colour multiplies K_A and K_D here: the lit vertex colour
    // is interpolated.
#ifdef PHONG_VERTEX_COLORS
    let r = shading::reflectivities(vertex_color.rgb);
#else
    let r = shading::reflectivities(vec3(1.0));
#endif
    let p = world_position.xyz;
    // The vertex stage sees no shadow (S looked up per fragment).
    let site = no_shadows();
#ifdef PHONG_DEBUG_VIEW
    // A debug view: its colour at the vertex, interpolated.
    out.front_color = shading::debug_color(p, world_normal, true, viewer, site);
#ifdef PHONG_TWO_SIDED
    out.back_color = shading::debug_color(p, world_normal, false, viewer, site);
#endif
#else ifdef PHONG_COLOR_INDEX
    // Colour-index mode: the vertex's lit index, interpolated (in `x`) and
    // rounded per pixel.
    out.front_color = vec3(shading::color_index(p, world_normal, true, viewer, site), 0.0, 0.0);
#ifdef PHONG_TWO_SIDED
    out.back_color = vec3(shading::color_index(p, world_normal, false, viewer, site), 0.0, 0.0);
#endif
#else
    // With shadow slots, a mesh that receives shadows under the shadow
    // toggle sends the slots' factors apart (else, and without slots, every
    // light is in the colours).
#ifdef PHONG_SHADOW_SLOTS
    let split = shading::shadows_on() && receives_shadows(vertex.instance_index);
#else
    let split = false;
#endif
    let front = vertex_terms(r, p, world_normal, true, viewer, split);
#ifdef PHONG_SHADOW_SLOTS
    out.front_slot_diffuse = front.diffuse;
    out.front_slot_specular = front.specular;
#endif
#ifdef PHONG_TWO_SIDED
    let back = vertex_terms(r, p, world_normal, false, viewer, split);
#ifdef PHONG_SHADOW_SLOTS
    out.back_slot_diffuse = back.diffuse;
    out.back_slot_specular = back.specular;
#endif
#endif
#ifdef PHONG_VERTEX_AMBIENT
    // With an occlusion map: the diffuse and ambient parts apart
    // (`reference::ShadedTerms::clamped_apart`), the ambient one where the
    // emissive one goes otherwise.
    out.front_color = vertex_part(front.terms.ambient_diffuse - front.terms.ambient);
    out.front_emissive = vertex_part(front.terms.ambient);
    out.front_specular = vertex_part(front.terms.specular);
#ifdef PHONG_TWO_SIDED
    out.back_color = vertex_part(back.terms.ambient_diffuse - back.terms.ambient);
    out.back_emissive = vertex_part(back.terms.ambient);
    out.back_specular = vertex_part(back.terms.specular);
#endif
#else ifdef PHONG_VERTEX_PARTS
    // Textured: the parts the maps multiply, apart (see `vertex_part`).
    out.front_color = vertex_part(front.terms.ambient_diffuse);
    out.front_emissive = vertex_part(front.terms.emissive);
    out.front_specular = vertex_part(front.terms.specular);
#ifdef PHONG_TWO_SIDED
    out.back_color = vertex_part(back.terms.ambient_diffuse);
    out.back_emissive = vertex_part(back.terms.emissive);
    out.back_specular = vertex_part(back.terms.specular);
#endif
#else
    out.front_color = shading::combine(front.terms, vec3(1.0), vec3(1.0), vec3(1.0), 1.0);
#ifdef PHONG_TWO_SIDED
    out.back_color = shading::combine(back.terms, vec3(1.0), vec3(1.0), vec3(1.0), 1.0);
#endif
#endif
#endif
    }
#endif

#ifdef PHONG_SHADING_FLAT
#ifndef PHONG_FLAT_PER_VERTEX
    out.flat_position = world_position.xyz;
#endif
#endif

#ifndef PHONG_INTERPOLATE_PERSPECTIVE
    let w = out.position.w;
    out.clip_w = w;
#ifdef PHONG_FRAGMENT_NORMAL
    out.world_normal *= w;
#endif
#ifdef PHONG_APPLY_NORMAL_MAP
    out.world_tangent *= w;
#endif
#ifdef PHONG_VERTEX_COLORS
#ifndef PHONG_SHADING_FLAT
    out.color *= w;
#endif
#endif
#ifdef PHONG_SHADING_GOURAUD
    out.front_color *= w;
#ifdef PHONG_VERTEX_PARTS
    out.front_emissive *= w;
    out.front_specular *= w;
#endif
#ifdef PHONG_SHADOW_SLOTS
    out.front_slot_diffuse *= w;
    out.front_slot_specular *= w;
#endif
#ifdef PHONG_TWO_SIDED
    out.back_color *= w;
#ifdef PHONG_VERTEX_PARTS
    out.back_emissive *= w;
    out.back_specular *= w;
#endif
#ifdef PHONG_SHADOW_SLOTS
    out.back_slot_diffuse *= w;
    out.back_slot_specular *= w;
#endif
#endif
#endif
#endif
    return out;
}

// The terms of one face at a vertex (`shade_terms`), and with shadow slots
// and `split` the slots' factors apart (`shading::shade_terms_split`).
fn vertex_terms(
    r: Reflectivities,
    p: vec3<f32>,
    normal: vec3<f32>,
    front_facing: bool,
    viewer: vec4<f32>,
    split: bool,
) -> shading::SplitTerms {
#ifdef PHONG_SHADOW_SLOTS
    return shading::shade_terms_split(r, p, normal, front_facing, viewer, split);
#else
    var out: shading::SplitTerms;
    out.terms = shading::shade_terms(r, p, normal, front_facing, viewer, no_shadows());
    out.diffuse = vec4(0.0);
    out.specular = vec4(0.0);
    return out;
#endif
}

// A part of the equation as the vertex sends it with texture maps: Gouraud
// clamps each at the vertex, as the untextured colour is
// (`reference::gouraud_textured_vertex_terms`); flat sends it as it is, for
// the fragment stage to multiply by the texels and clamp the sum, what the
// per-fragment equation gives.
fn vertex_part(part: vec3<f32>) -> vec3<f32> {
#ifdef PHONG_FLAT_PER_VERTEX
    return part;
#else
    return saturate(part);
#endif
}

// The camera as the equation's viewer: its position, or under the infinite
// viewer its backward axis.
fn camera_viewer() -> vec4<f32> {
    return shading::viewer(view.world_position, view.world_from_view[2].xyz);
}

// The colour seen through the camera's `DistanceFog`, as OpenGL fogs (and
// `reference::fog::apply_fog`): C = f C_lit + (1 - f) C_fog, with f from the
// distance to the eye, the fog colour's alpha scaling the fog, in the
// working colour space.
fn fogged(color: vec3<f32>, world_position: vec3<f32>) -> vec3<f32> {
#ifndef DISTANCE_FOG
    return color;
#else
    if fog.mode == FOG_MODE_OFF {
        return color;
    }
    let z = length(world_position - view.world_position);
    let fog_color = shading::working_texel(fog.base_color.rgb);
    let alpha = clamp(fog.base_color.a, 0.0, 1.0);
    if fog.mode == FOG_MODE_LINEAR {
        let start = fog.be.x;
        let end = fog.be.y;
        var f = select(0.0, 1.0, z < end);
        if end > start {
            f = clamp((end - z) / (end - start), 0.0, 1.0);
        }
        return mix(color, fog_color, alpha * (1.0 - f));
    }
    if fog.mode == FOG_MODE_EXPONENTIAL {
        let f = clamp(exp(-fog.be.x * z), 0.0, 1.0);
        return mix(color, fog_color, alpha * (1.0 - f));
    }
    if fog.mode == FOG_MODE_EXPONENTIAL_SQUARED {
        let dz = fog.be.x * z;
        let f = clamp(exp(-dz * dz), 0.0, 1.0);
        return mix(color, fog_color, alpha * (1.0 - f));
    }
    // Bevy's atmospheric fog: extinction and in-scattering per channel.
    let extinction = vec3(1.0) - exp(-fog.be * z);
    let inscattering = vec3(1.0) - exp(-fog.bi * z);
    return color * (vec3(1.0) - extinction * alpha) + fog_color * inscattering * alpha;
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
    alpha *= vertex_color.a;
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
    // The vertex colour times the diffuse texel (glTF's base colour times
    // COLOR_0), in the per-fragment modes; the vertex-lighting modes have it
    // in their colours already (and in the shadow slots' reflectivities).
#ifdef PHONG_VERTEX_COLORS
#ifndef PHONG_VERTEX_LIGHTING
    diffuse_texel *= vertex_color.rgb;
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
    let site = shadow_site(
        in.world_position,
        site_normal(in, is_front),
        in.position.xy,
        shading::shadows_on() && receives_shadows(in.instance_index),
    );
#else
    let site = no_shadows();
#endif

#ifdef PHONG_VERTEX_LIGHTING
    // The face's side: its own colours under two-sided lighting, else the
    // front's for both.
#ifdef PHONG_TWO_SIDED
    let side_color = select(in.back_color, in.front_color, is_front);
#ifdef PHONG_VERTEX_PARTS
    let side_emissive = select(in.back_emissive, in.front_emissive, is_front);
    let side_specular = select(in.back_specular, in.front_specular, is_front);
#endif
#else
    let side_color = in.front_color;
#ifdef PHONG_VERTEX_PARTS
    let side_emissive = in.front_emissive;
    let side_specular = in.front_specular;
#endif
#endif
#ifdef PHONG_SHADOW_SLOTS
    // What the slots' lights bring here, scaled by their visibility.
#ifdef PHONG_TWO_SIDED
    let slot_diffuse = select(in.back_slot_diffuse, in.front_slot_diffuse, is_front) * unscale;
    let slot_specular = select(in.back_slot_specular, in.front_slot_specular, is_front) * unscale;
#else
    let slot_diffuse = in.front_slot_diffuse * unscale;
    let slot_specular = in.front_slot_specular * unscale;
#endif
#ifdef PHONG_VERTEX_COLORS
    let slot_reflectivities = shading::reflectivities(vertex_color.rgb);
#else
    let slot_reflectivities = shading::reflectivities(vec3(1.0));
#endif
    let slots = shading::slot_terms(slot_reflectivities, slot_diffuse, slot_specular, site);
#endif
#ifdef PHONG_DEBUG_VIEW
    var color = side_color * unscale;
#ifdef PHONG_SHADOWS
    // The visibility view, per fragment (the vertex saw no shadow).
    if shading::DEBUG_VIEW == DEBUG_VISIBILITY {
        color = shading::debug_color(in.world_position, site.normal, true, camera_viewer(), site);
    }
#endif
#else ifdef PHONG_COLOR_INDEX
    let color = shading::palette_color(side_color.x * unscale);
#else ifdef PHONG_VERTEX_PARTS
    var terms: shading::ShadedTerms;
#ifdef PHONG_VERTEX_AMBIENT
    // The diffuse part and the ambient part apart; the emissive term from
    // the material, as the vertex would have sent it.
    terms.ambient = side_emissive * unscale;
    terms.ambient_diffuse = side_color * unscale + terms.ambient;
    terms.emissive = vertex_part(shading::emissive_term(shading::reflectivities(vec3(1.0))));
#else
    terms.ambient_diffuse = side_color * unscale;
    terms.ambient = vec3(0.0);
    terms.emissive = side_emissive * unscale;
#endif
    terms.specular = side_specular * unscale;
#ifdef PHONG_SHADOW_SLOTS
    terms = shading::add_terms(terms, slots);
#endif
    let color = shading::combine(
        terms,
        shading::working_texel(diffuse_texel),
        shading::working_texel(emissive_texel),
        shading::working_texel(specular_texel),
        occlusion,
    );
#else ifdef PHONG_SHADOW_SLOTS
    // The vertex's clamped colour plus the slots' lights, clamped.
    let color = saturate(side_color * unscale + slots.ambient_diffuse + slots.specular);
#else
    let color = side_color * unscale;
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
    let color = shading::debug_color(position, normal, is_front, camera_viewer(), site);
#else ifdef PHONG_COLOR_INDEX
    let color = shading::palette_color(shading::color_index(position, normal, is_front, camera_viewer(), site));
#else
    let color = shading::shade(
        shading::reflectivities_mapped(diffuse_texel, emissive_texel, specular_texel),
        position,
        normal,
        is_front,
        camera_viewer(),
        site,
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
