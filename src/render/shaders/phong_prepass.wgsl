// PhongMaterial in Bevy's prepass and shadow passes (the vertex stage is
// Bevy's prepass shader). A masked or blended material (PHONG_SHADOW_CUTOUT:
// all alpha modes but Opaque and Multiply; the cut-off 0.05 for the blended
// ones) discards
// where its alpha, the diffuse colour's times the diffuse texture's, is below
// the cut-off (times the vertex colour's alpha), as its main pass does: what it cuts out neither writes depth
// nor casts a shadow.

#import bevy_pbr::prepass_io
#import bevy_phong::bindings::{
    material, diffuse_texture, diffuse_sampler, map_uv, usable_vertex_color, alpha_with_vertex,
}

// Whether the fragment is cut out.
fn cut_out(in: prepass_io::VertexOutput) -> bool {
#ifdef PHONG_SHADOW_CUTOUT
    var alpha = material.alpha;
#ifdef PHONG_VERTEX_COLORS
    alpha = alpha_with_vertex(usable_vertex_color(in.color).a);
#endif
#ifdef VERTEX_UVS_A
#ifdef PHONG_DIFFUSE_TEXTURE
    alpha *= textureSample(diffuse_texture, diffuse_sampler, map_uv(in.uv)).a;
#endif
#endif
    return alpha < material.alpha_cutoff;
#else
    return false;
#endif
}

#ifdef PREPASS_FRAGMENT
@fragment
fn fragment(
    in: prepass_io::VertexOutput,
    @builtin(front_facing) is_front: bool,
) -> prepass_io::FragmentOutput {
    if cut_out(in) {
        discard;
    }
    var out: prepass_io::FragmentOutput;
#ifdef UNCLIPPED_DEPTH_ORTHO_EMULATION
    out.frag_depth = in.unclipped_depth;
#endif
#ifdef NORMAL_PREPASS
    // The interpolated normal, towards the viewer on a back face.
    let n = normalize(in.world_normal);
    out.normal = vec4(select(-n, n, is_front) * 0.5 + vec3(0.5), 1.0);
#endif
#ifdef MOTION_VECTOR_PREPASS
    // No motion: the material has no motion vectors of its own.
    out.motion_vector = vec2(0.0);
#endif
    return out;
}
#else
@fragment
fn fragment(in: prepass_io::VertexOutput) {
    if cut_out(in) {
        discard;
    }
}
#endif
