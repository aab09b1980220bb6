// PhongMaterial's vertex stage: it places the mesh (morphed, skinned) and,
// in the vertex-lighting modes (Gouraud, flat per vertex), evaluates the
// equation; what it sends is `bevy_phong::io::PhongVertexOutput`, whose
// module says what each shader def does.

#import bevy_pbr::{
    forward_io::Vertex,
    mesh_bindings,
    mesh_functions,
    view_transformations::position_world_to_clip,
}
#ifdef SKINNED
#import bevy_pbr::skinning
#endif
// Bevy's mesh pipeline binds the morph targets and weights of a mesh that has
// them (`MeshPipelineKey::MORPH_TARGETS`).
#ifdef MORPH_TARGETS
#import bevy_pbr::morph
#endif
#import bevy_phong::shading
#import bevy_phong::shadows::{no_shadows, receives_shadows}
#import bevy_phong::types::Reflectivities
#import bevy_phong::bindings::{map_uv, usable_vertex_color}
#ifdef PHONG_METALLIC_ROUGHNESS
#import bevy_phong::bindings::{
    diffuse_texture, diffuse_sampler, metallic_roughness_texture, metallic_roughness_sampler,
}
#endif
#import bevy_phong::io::{PhongVertexOutput, FaceSide, camera_viewer, vertex_part, side_times}
// (Only the vertex-lighting modes have the sides' members.)
#ifdef PHONG_VERTEX_LIGHTING
#import bevy_phong::io::send_sides
#endif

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
    var front: FaceSide;
    var back: FaceSide;
    if seen {
        let viewer = camera_viewer();
        // The vertex colour multiplies K_A and K_D here (the lit vertex
        // colour is interpolated), or replaces a colour of the material.
#ifdef PHONG_VERTEX_COLORS
        let color = vertex_color.rgb;
#else
        let color = vec3(1.0);
#endif
        // A metallic-roughness material: its reflectivities at the vertex's
        // texel (mip level 0), the base colour texture's there reaching a
        // metal's F0 (the diffuse texel multiplies per pixel).
        var metal_texel = vec3(1.0);
        var diffuse_texel = vec3(1.0);
#ifdef PHONG_METALLIC_ROUGHNESS
#ifdef VERTEX_UVS_A
        let uv = map_uv(vertex.uv);
        metal_texel = textureSampleLevel(metallic_roughness_texture, metallic_roughness_sampler, uv, 0.0).rgb;
#ifdef PHONG_DIFFUSE_TEXTURE
        diffuse_texel = textureSampleLevel(diffuse_texture, diffuse_sampler, uv, 0.0).rgb;
#endif
#endif
#endif
        let r = shading::vertex_lighting_reflectivities(metal_texel, diffuse_texel, color);
        // With shadow slots, a mesh that receives shadows under the shadow
        // toggle sends the slots' factors apart (else, and without slots,
        // every light is in the colours).
#ifdef PHONG_SHADOW_SLOTS
        let split = shading::shadows_on() && receives_shadows(vertex.instance_index);
#else
        let split = false;
#endif
#ifdef PHONG_TWO_SIDED
#ifdef PHONG_BACK_MATERIAL
        let r_back = shading::vertex_lighting_back_reflectivities(color);
#else
        let r_back = r;
#endif
        let sides = lit_sides(r, r_back, world_position.xyz, world_normal, viewer, split);
        front = sides.front;
        back = sides.back;
#else
        front = lit_side(r, world_position.xyz, world_normal, true, viewer, split);
#endif
    }
#ifdef PHONG_SHADING_GOURAUD
#ifndef PHONG_INTERPOLATE_PERSPECTIVE
    // Interpolated screen-linearly: times w (see `PhongVertexOutput`).
    front = side_times(front, out.position.w);
    back = side_times(back, out.position.w);
#endif
#endif
    send_sides(&out, front, back);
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
#endif
    return out;
}

// What one face side sends from a vertex (`lit_side` of the vertex's
// mode): the debug view's colour, the colour index (in `x`), the parts of
// the equation the maps multiply, or the lit colour; and with shadow slots
// and `split`, the slots' factors apart (`shading::shade_terms_split`).
fn lit_side(
    r: Reflectivities,
    p: vec3<f32>,
    normal: vec3<f32>,
    front_facing: bool,
    viewer: vec4<f32>,
    split: bool,
) -> FaceSide {
    var side: FaceSide;
    // The vertex stage sees no shadow (S looked up per fragment).
    var site = no_shadows();
#ifdef PHONG_DEBUG_VIEW
    // A debug view: its colour at the vertex, interpolated.
    side.color = shading::debug_color(p, normal, front_facing, viewer, &site);
#else ifdef PHONG_COLOR_INDEX
    // Colour-index mode: the vertex's lit index, interpolated (in `x`) and
    // rounded per pixel.
    side.color = vec3(shading::color_index(p, normal, front_facing, viewer, &site), 0.0, 0.0);
#else
    side = side_of(shading::shade_terms_split(r, p, normal, front_facing, viewer, &site, split));
#endif
    return side;
}

// Both sides (two-sided lighting): in the picture, from one walk of the
// lights (`shading::shade_terms_both_sides`); a debug view or colour index,
// side by side.
struct Sides {
    front: FaceSide,
    back: FaceSide,
}

// `r_back`: the back face's reflectivities (the back material's, or the
// front's).
fn lit_sides(r: Reflectivities, r_back: Reflectivities, p: vec3<f32>, normal: vec3<f32>, viewer: vec4<f32>, split: bool) -> Sides {
#ifdef PHONG_DEBUG_VIEW
    return Sides(lit_side(r, p, normal, true, viewer, split), lit_side(r_back, p, normal, false, viewer, split));
#else ifdef PHONG_COLOR_INDEX
    return Sides(lit_side(r, p, normal, true, viewer, split), lit_side(r_back, p, normal, false, viewer, split));
#else
    var site = no_shadows();
    let both = shading::shade_terms_both_sides(r, r_back, p, normal, viewer, &site, split);
    return Sides(side_of(both.front), side_of(both.back));
#endif
}

// What a side sends of its lit terms (`lit_side`).
fn side_of(lit: shading::SplitTerms) -> FaceSide {
    var side: FaceSide;
    side.slot_diffuse = lit.diffuse;
    side.slot_specular = lit.specular;
    // The colour control's terms that the diffuse texture multiplies and no
    // map of their own join the ambient and diffuse part, to be clamped
    // with it (`reference::ShadedTerms::folded`).
    var terms = lit.terms;
#ifdef PHONG_FOLD_EMISSIVE
    terms.ambient_diffuse += terms.emissive;
    terms.emissive = vec3(0.0);
#endif
#ifdef PHONG_FOLD_SPECULAR
    terms.ambient_diffuse += terms.specular;
    terms.specular = vec3(0.0);
#endif
#ifdef PHONG_VERTEX_AMBIENT
    // With an occlusion map: the diffuse and ambient parts apart
    // (`reference::ShadedTerms::clamped_apart`), the ambient one where the
    // emissive one goes otherwise.
    side.color = vertex_part(terms.ambient_diffuse - terms.ambient);
    side.emissive = vertex_part(terms.ambient);
    side.specular = vertex_part(terms.specular);
#else ifdef PHONG_VERTEX_PARTS
    // Textured: the parts the maps multiply, apart (see `vertex_part`).
    side.color = vertex_part(terms.ambient_diffuse);
    side.emissive = vertex_part(terms.emissive);
    side.specular = vertex_part(terms.specular);
#else
    side.color = shading::combine(lit.terms, vec3(1.0), vec3(1.0), vec3(1.0), 1.0);
#endif
    return side;
}
