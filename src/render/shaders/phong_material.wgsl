// PhongMaterial: flat, Gouraud or Phong shading, chosen by shader defs.
//
// - Phong (no def): the vertex stage places the mesh, the fragment stage
//   interpolates the normal, renormalizes it and evaluates the equation.
// - PHONG_SHADING_GOURAUD: the vertex stage evaluates the whole equation (both
//   faces under two-sided lighting) and clamps what it outputs; the fragment
//   stage only picks the face's interpolated colour (textured: multiplies the
//   interpolated ambient + diffuse by the texel, adds emissive + specular and
//   clamps the sum).
// - PHONG_SHADING_FLAT: the equation with the face normal at the face's first
//   (provoking) vertex, constant across the face.
// - PHONG_INTERPOLATE_PERSPECTIVE: perspective-correct interpolation of
//   colours and normals instead of the course's screen-linear interpolation
//   (see `PhongVertexOutput`).

#import bevy_pbr::{
    forward_io::Vertex,
    mesh_functions,
    mesh_view_bindings::view,
    view_transformations::position_world_to_clip,
}
#ifdef SKINNED
#import bevy_pbr::skinning
#endif
#import bevy_phong::shading
#import bevy_phong::bindings::{diffuse_texture, diffuse_sampler}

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
    @location(0) world_position: vec3<f32>,
    // Times w in screen-linear mode (direction only matters: it is normalized).
    @location(1) world_normal: vec3<f32>,
#ifdef VERTEX_UVS_A
    @location(2) uv: vec2<f32>,
#endif
#ifdef PHONG_SHADING_GOURAUD
    // Times w in screen-linear mode.
    @location(3) front_color: vec3<f32>,
    @location(4) back_color: vec3<f32>,
#ifdef PHONG_DIFFUSE_TEXTURE
    @location(5) front_specular: vec3<f32>,
    @location(6) back_specular: vec3<f32>,
#endif
#endif
#ifdef PHONG_SHADING_FLAT
    @location(7) @interpolate(flat) flat_position: vec3<f32>,
#endif
#ifndef PHONG_INTERPOLATE_PERSPECTIVE
    @location(8) clip_w: f32,
#endif
}

@vertex
fn vertex(vertex: Vertex) -> PhongVertexOutput {
    var out: PhongVertexOutput;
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
    out.world_position = world_position.xyz;
    out.position = position_world_to_clip(world_position.xyz);
#ifdef VERTEX_NORMALS
#ifdef SKINNED
    out.world_normal = skinning::skin_normals(world_from_local, vertex.normal);
#else
    out.world_normal = mesh_functions::mesh_normal_local_to_world(vertex.normal, vertex.instance_index);
#endif
#else
    // No vertex normals: Phong and flat shading use the face normal; Gouraud
    // falls back to the view vector.
    out.world_normal = vec3(0.0);
#endif
#ifdef VERTEX_UVS_A
    out.uv = vertex.uv;
#endif

#ifdef PHONG_SHADING_GOURAUD
    // The whole equation at the vertex, with the vertex normal.
    let eye = view.world_position;
    let r = shading::reflectivities(vec3(1.0));
#ifdef PHONG_DIFFUSE_TEXTURE
    // Textured: keep the terms the texel multiplies apart, so that the
    // fragment stage can apply the texel (emissive rides with specular, as
    // OpenGL's separate specular colour). Each part is clamped here, at the
    // vertex, as the untextured colour is (`reference::gouraud_textured_vertex_terms`).
    let front = shading::shade_terms(r, out.world_position, out.world_normal, true, eye);
    out.front_color = saturate(front.ambient_diffuse);
    out.front_specular = saturate(front.emissive + front.specular);
    out.back_color = out.front_color;
    out.back_specular = out.front_specular;
    if shading::two_sided() {
        let back = shading::shade_terms(r, out.world_position, out.world_normal, false, eye);
        out.back_color = saturate(back.ambient_diffuse);
        out.back_specular = saturate(back.emissive + back.specular);
    }
#else
    out.front_color = shading::shade(r, out.world_position, out.world_normal, true, eye);
    out.back_color = out.front_color;
    if shading::two_sided() {
        out.back_color = shading::shade(r, out.world_position, out.world_normal, false, eye);
    }
#endif
#endif

#ifdef PHONG_SHADING_FLAT
    out.flat_position = out.world_position;
#endif

#ifndef PHONG_INTERPOLATE_PERSPECTIVE
    let w = out.position.w;
    out.clip_w = w;
    out.world_normal *= w;
#ifdef PHONG_SHADING_GOURAUD
    out.front_color *= w;
    out.back_color *= w;
#ifdef PHONG_DIFFUSE_TEXTURE
    out.front_specular *= w;
    out.back_specular *= w;
#endif
#endif
#endif
    return out;
}

// The front normal of the face, from screen-space derivatives of the world
// position. The derivative normal faces the viewer, so on a back face the front
// normal is its opposite.
fn face_normal(world_position: vec3<f32>, is_front: bool) -> vec3<f32> {
    let towards_viewer = cross(dpdy(world_position), dpdx(world_position));
    return select(-towards_viewer, towards_viewer, is_front);
}

@fragment
fn fragment(in: PhongVertexOutput, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    var texel = vec3(1.0);
#ifdef PHONG_DIFFUSE_TEXTURE
#ifdef VERTEX_UVS_A
    texel = textureSample(diffuse_texture, diffuse_sampler, in.uv).rgb;
#endif
#endif

#ifdef PHONG_SHADING_GOURAUD
#ifdef PHONG_INTERPOLATE_PERSPECTIVE
    let unscale = 1.0;
#else
    let unscale = 1.0 / in.clip_w;
#endif
#ifdef PHONG_DIFFUSE_TEXTURE
    let ambient_diffuse = select(in.back_color, in.front_color, is_front) * unscale;
    let emissive_specular = select(in.back_specular, in.front_specular, is_front) * unscale;
    let color = clamp(
        ambient_diffuse * shading::working_texel(texel) + emissive_specular,
        vec3(0.0),
        vec3(1.0),
    );
#else
    let color = select(in.back_color, in.front_color, is_front) * unscale;
#endif
#else
#ifdef PHONG_SHADING_FLAT
    let normal = face_normal(in.world_position, is_front);
    let position = in.flat_position;
#else
#ifdef VERTEX_NORMALS
    let normal = in.world_normal;
#else
    let normal = face_normal(in.world_position, is_front);
#endif
    let position = in.world_position;
#endif
    let color = shading::shade(
        shading::reflectivities(texel),
        position,
        normal,
        is_front,
        view.world_position,
    );
#endif
    return shading::encode_output(color);
}
