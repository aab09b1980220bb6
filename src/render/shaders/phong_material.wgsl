// PhongMaterial: the vertex stage places the mesh, the fragment stage evaluates
// the illumination equation per pixel (Phong shading).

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

struct PhongVertexOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) world_position: vec3<f32>,
    @location(1) world_normal: vec3<f32>,
#ifdef VERTEX_UVS_A
    @location(2) uv: vec2<f32>,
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
    out.world_normal = vec3(0.0);
#endif
#ifdef VERTEX_UVS_A
    out.uv = vertex.uv;
#endif
    return out;
}

@fragment
fn fragment(in: PhongVertexOutput, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
#ifdef VERTEX_NORMALS
    let normal = in.world_normal;
#else
    // No vertex normals: the face normal from screen-space derivatives. It
    // faces the viewer, so on a back face the front normal is its opposite.
    let towards_viewer = cross(dpdy(in.world_position), dpdx(in.world_position));
    let normal = select(-towards_viewer, towards_viewer, is_front);
#endif

    var texel = vec3(1.0);
#ifdef PHONG_DIFFUSE_TEXTURE
#ifdef VERTEX_UVS_A
    texel = textureSample(diffuse_texture, diffuse_sampler, in.uv).rgb;
#endif
#endif

    let color = shading::shade(
        shading::reflectivities(texel),
        in.world_position,
        normal,
        is_front,
        view.world_position,
    );
    return shading::encode_output(color);
}
