#define_import_path bevy_phong::io

// What PhongMaterial's two stages agree on: the vertex stage's output, which
// the fragment stage reads (`phong_vertex.wgsl`, `phong_fragment.wgsl`), and
// the helpers both call.
//
// Flat, Gouraud or Phong shading, chosen by shader defs:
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

#import bevy_pbr::mesh_view_bindings::view
#import bevy_phong::shading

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

// What the vertex stage sends for one face side in the vertex-lighting
// modes, and what the fragment stage gets back for the side it draws: the
// colour (or the debug view's, or the colour index in `x`); with texture
// maps the emissive and specular parts (with an occlusion map the ambient
// part in the emissive's place); with shadow slots the slots' diffuse and
// specular factors (slot k in component k). Members the variant does not
// send stay 0. `send_sides` and `drawn_side` are the one place where the
// front's and the back's members of `PhongVertexOutput` are named.
struct FaceSide {
    color: vec3<f32>,
    emissive: vec3<f32>,
    specular: vec3<f32>,
    slot_diffuse: vec4<f32>,
    slot_specular: vec4<f32>,
}

// `side` with every member times `k` (screen-linear interpolation: times w
// at the vertex, times 1 / w at the fragment).
fn side_times(side: FaceSide, k: f32) -> FaceSide {
    return FaceSide(
        side.color * k,
        side.emissive * k,
        side.specular * k,
        side.slot_diffuse * k,
        side.slot_specular * k,
    );
}

#ifdef PHONG_VERTEX_LIGHTING
// Writes the front side (and under two-sided lighting the back) into the
// vertex's output.
fn send_sides(out: ptr<function, PhongVertexOutput>, front: FaceSide, back: FaceSide) {
    (*out).front_color = front.color;
#ifdef PHONG_VERTEX_PARTS
    (*out).front_emissive = front.emissive;
    (*out).front_specular = front.specular;
#endif
#ifdef PHONG_SHADOW_SLOTS
    (*out).front_slot_diffuse = front.slot_diffuse;
    (*out).front_slot_specular = front.slot_specular;
#endif
#ifdef PHONG_TWO_SIDED
    (*out).back_color = back.color;
#ifdef PHONG_VERTEX_PARTS
    (*out).back_emissive = back.emissive;
    (*out).back_specular = back.specular;
#endif
#ifdef PHONG_SHADOW_SLOTS
    (*out).back_slot_diffuse = back.slot_diffuse;
    (*out).back_slot_specular = back.slot_specular;
#endif
#endif
}

// The side of the face the fragment belongs to, as interpolated: the back's
// under two-sided lighting on a back face, else the front's (picked member
// by member, no branch).
fn drawn_side(in: PhongVertexOutput, is_front: bool) -> FaceSide {
    var front: FaceSide;
    var back: FaceSide;
    front.color = in.front_color;
#ifdef PHONG_VERTEX_PARTS
    front.emissive = in.front_emissive;
    front.specular = in.front_specular;
#endif
#ifdef PHONG_SHADOW_SLOTS
    front.slot_diffuse = in.front_slot_diffuse;
    front.slot_specular = in.front_slot_specular;
#endif
#ifdef PHONG_TWO_SIDED
    back.color = in.back_color;
#ifdef PHONG_VERTEX_PARTS
    back.emissive = in.back_emissive;
    back.specular = in.back_specular;
#endif
#ifdef PHONG_SHADOW_SLOTS
    back.slot_diffuse = in.back_slot_diffuse;
    back.slot_specular = in.back_slot_specular;
#endif
#else
    back = front;
#endif
    return FaceSide(
        select(back.color, front.color, is_front),
        select(back.emissive, front.emissive, is_front),
        select(back.specular, front.specular, is_front),
        select(back.slot_diffuse, front.slot_diffuse, is_front),
        select(back.slot_specular, front.slot_specular, is_front),
    );
}
#endif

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
