#define_import_path bevy_phong::shading

// The whole equation at one surface point: all lights, all terms, all toggles.
// The fragment stage calls it for Phong shading; a vertex stage can call it too.

#import bevy_phong::types::{
    PhongLight, Reflectivities, FLAG_AMBIENT, FLAG_DIFFUSE, FLAG_SPECULAR, FLAG_EMISSIVE, FLAG_TWO_SIDED,
    FLAG_INFINITE_VIEWER, DEBUG_NORMALS, DEBUG_N_DOT_L, DEBUG_ATTENUATION,
    DEBUG_SPECULAR, DEBUG_LIGHT_COUNT, DEBUG_VISIBILITY, DEBUG_HEAT_MAP_FULL, KIND_DIRECTIONAL,
    FLAG_SHADOWS, SLOT_LIGHT_BITS, SLOT_LIGHT_MASK, GRID_CELL_WORDS, max_shininess,
}
#import bevy_phong::bindings::{material, lights, grid_word, palette}
#import bevy_phong::lighting::{
    Arrival, light_arrival, directional_arrival, point_arrival, spot_arrival, light_contribution,
    normalize_or, specular_factor, linear_to_srgb, srgb_to_linear,
}
#import bevy_phong::shadows::{ShadowSite, visibility, casts, shadow_slot}

fn has_flag(flag: u32) -> bool {
    return (lights.flags & flag) != 0u;
}

// Whether the equation works on display (sRGB-encoded) values: a pipeline
// key (`PhongSceneKey`), not a flag, so that a linear picture pays for no
// transfer function.
fn display_space() -> bool {
#ifdef PHONG_DISPLAY_SPACE
    return true;
#else
    return false;
#endif
}

// The material's reflectivities in the working colour space; `texel` (the
// diffuse texture's colour as sampled, linear) multiplies K_A and K_D.
fn reflectivities(texel: vec3<f32>) -> Reflectivities {
    return reflectivities_mapped(texel, vec3(1.0), vec3(1.0));
}

// The reflectivities with every map's texel (as sampled, linear): the
// diffuse one multiplies K_A and K_D, the emissive one I_E, the specular one
// K_S (`reference::Texels`).
fn reflectivities_mapped(
    diffuse_texel: vec3<f32>,
    emissive_texel: vec3<f32>,
    specular_texel: vec3<f32>,
) -> Reflectivities {
    var r: Reflectivities;
    let t = working_texel(diffuse_texel);
    let e = working_texel(emissive_texel);
    let s = working_texel(specular_texel);
    if display_space() {
        r.ambient = material.display_ambient * t;
        r.diffuse = material.display_diffuse * t;
        r.specular = material.display_specular * s;
        r.emissive = material.display_emissive * e;
    } else {
        r.ambient = material.linear_ambient * t;
        r.diffuse = material.linear_diffuse * t;
        r.specular = material.linear_specular * s;
        r.emissive = material.linear_emissive * e;
    }
    r.shininess = material.shininess;
    return r;
}

// The back material's reflectivities with every map's texel (as
// `reflectivities_mapped`), `PhongMaterial::back`.
fn back_reflectivities_mapped(
    diffuse_texel: vec3<f32>,
    emissive_texel: vec3<f32>,
    specular_texel: vec3<f32>,
) -> Reflectivities {
    var r: Reflectivities;
    let t = working_texel(diffuse_texel);
    let e = working_texel(emissive_texel);
    let s = working_texel(specular_texel);
    if display_space() {
        r.ambient = material.back_display_ambient * t;
        r.diffuse = material.back_display_diffuse * t;
        r.specular = material.back_display_specular * s;
        r.emissive = material.back_display_emissive * e;
    } else {
        r.ambient = material.back_linear_ambient * t;
        r.diffuse = material.back_linear_diffuse * t;
        r.specular = material.back_linear_specular * s;
        r.emissive = material.back_linear_emissive * e;
    }
    r.shininess = material.back_shininess;
    return r;
}

// The reflectivities a face is lit with: `front_r` (the front material's,
// maps applied), or on a back face with a back material
// (PHONG_BACK_MATERIAL) the back's with the same texels.
fn face_reflectivities(
    front_r: Reflectivities,
    front_facing: bool,
    diffuse_texel: vec3<f32>,
    emissive_texel: vec3<f32>,
    specular_texel: vec3<f32>,
) -> Reflectivities {
#ifdef PHONG_BACK_MATERIAL
    if !front_facing {
        return back_reflectivities_mapped(diffuse_texel, emissive_texel, specular_texel);
    }
#endif
    return front_r;
}

// The shininess and colour indices a face's colour index uses: the front
// material's, or on a back face with a back material the back's.
fn face_shininess(front_facing: bool) -> f32 {
#ifdef PHONG_BACK_MATERIAL
    return select(material.back_shininess, material.shininess, front_facing);
#else
    return material.shininess;
#endif
}

fn face_color_indices(front_facing: bool) -> vec3<f32> {
#ifdef PHONG_BACK_MATERIAL
    return select(material.back_color_indices, material.color_indices, front_facing);
#else
    return material.color_indices;
#endif
}

// What the colour control (`reference::ColorControl`) multiplies the
// emissive term by besides its own map: the diffuse texture's texel
// `texture` (as sampled) under single colour and separate specular, else 1.
fn emission_texture_factor(texture: vec3<f32>) -> vec3<f32> {
#ifdef PHONG_COLOR_SINGLE
    return working_texel(texture);
#else ifdef PHONG_COLOR_SEPARATE_SPECULAR
    return working_texel(texture);
#else
    return vec3(1.0);
#endif
}

// The same for the specular term: the texel under single colour, else 1.
fn specular_texture_factor(texture: vec3<f32>) -> vec3<f32> {
#ifdef PHONG_COLOR_SINGLE
    return working_texel(texture);
#else
    return vec3(1.0);
#endif
}

// The reflectivities `r` (their maps applied) with the colour control's
// diffuse texel `texture` also multiplying I_E and K_S where the rule says
// so: the per-fragment modes' `ColorControl::texels`.
fn color_controlled(r_in: Reflectivities, texture: vec3<f32>) -> Reflectivities {
    var r = r_in;
    r.emissive *= emission_texture_factor(texture);
    r.specular *= specular_texture_factor(texture);
    return r;
}

// What the vertex colour `color` multiplies K_A and K_D by
// (`reference::VertexColorMode::tint`): itself, unless it replaces a colour
// of the material (OpenGL's colour material).
fn vertex_color_tint(color: vec3<f32>) -> vec3<f32> {
#ifdef PHONG_VERTEX_COLOR_REPLACES
    return vec3(1.0);
#else
    return color;
#endif
}

// `r` with the vertex colour `color` (as sampled, linear) where the
// material's colour-material mode puts it (`reference::VertexColorMode::apply`),
// in the working colour space and times the texel that multiplies that part
// (1 where the vertex stage lights: the texels multiply there per pixel);
// `r` as it is where the colour multiplies (no PHONG_VERTEX_COLOR_* def).
fn with_vertex_color(
    r_in: Reflectivities,
    color: vec3<f32>,
    diffuse_texel: vec3<f32>,
    emissive_texel: vec3<f32>,
    specular_texel: vec3<f32>,
) -> Reflectivities {
    var r = r_in;
    let c = working_texel(color);
#ifdef PHONG_VERTEX_COLOR_EMISSION
    r.emissive = c * working_texel(emissive_texel);
#endif
#ifdef PHONG_VERTEX_COLOR_AMBIENT
    r.ambient = c * working_texel(diffuse_texel);
#endif
#ifdef PHONG_VERTEX_COLOR_DIFFUSE
    r.diffuse = c * working_texel(diffuse_texel);
#endif
#ifdef PHONG_VERTEX_COLOR_SPECULAR
    r.specular = c * working_texel(specular_texel);
#endif
    return r;
}

// The reflectivities the vertex-lighting modes light with, in the vertex
// stage and for the fragment stage's shadow slots (the maps' texels multiply
// per pixel there): the material's, with the vertex colour `vertex_color`
// (1 without one) tinting K_A and K_D (`vertex_color_tint`); a
// metallic-roughness material's at `metal_texel`, the diffuse texel
// `diffuse_texel` times that tint in a metal's F0; then the vertex colour
// where colour material puts it (`with_vertex_color`).
fn vertex_lighting_reflectivities(
    metal_texel: vec3<f32>,
    diffuse_texel: vec3<f32>,
    vertex_color: vec3<f32>,
) -> Reflectivities {
#ifdef PHONG_VERTEX_COLORS
    let tint = vertex_color_tint(vertex_color);
#else
    let tint = vec3(1.0);
#endif
#ifdef PHONG_METALLIC_ROUGHNESS
    let material_r = metallic_roughness_reflectivities(metal_texel, diffuse_texel * tint, tint, vec3(1.0), vec3(1.0));
#else
    let material_r = reflectivities(tint);
#endif
#ifdef PHONG_VERTEX_COLORS
    return with_vertex_color(material_r, vertex_color, vec3(1.0), vec3(1.0), vec3(1.0));
#else
    return material_r;
#endif
}

// The back material's reflectivities in the vertex-lighting modes (as
// `vertex_lighting_reflectivities`): its own colours (a metallic-roughness
// texture works out the front's only), the vertex colour tinting K_A and
// K_D or replacing a colour as on the front.
fn vertex_lighting_back_reflectivities(vertex_color: vec3<f32>) -> Reflectivities {
#ifdef PHONG_VERTEX_COLORS
    let r = back_reflectivities_mapped(vertex_color_tint(vertex_color), vec3(1.0), vec3(1.0));
    return with_vertex_color(r, vertex_color, vec3(1.0), vec3(1.0), vec3(1.0));
#else
    return back_reflectivities_mapped(vec3(1.0), vec3(1.0), vec3(1.0));
#endif
}

// The Blinn-Phong exponent of a roughness
// (`reference::metallic_roughness::shininess_for_roughness`): 2 / r^4 - 2 in
// [1, max_shininess()], the maximum where r^4 is 0.
fn shininess_for_roughness(roughness: f32) -> f32 {
    let r = clamp(roughness, 0.0, 1.0);
    let alpha = r * r;
    let alpha_squared = alpha * alpha;
    let top = max_shininess();
    return select(top, clamp(2.0 / max(alpha_squared, 1e-30) - 2.0, 1.0, top), alpha_squared > 0.0);
}

// The reflectivities of a metallic-roughness material at a texel
// (`reference::metallic_roughness::MetallicRoughness::at_texel`, linear,
// then in the working colour space): `metal_texel` (the texture's: roughness
// in g, metalness in b) and `base_texel` (what multiplies the base colour in
// a metal's F0: the diffuse texel and the vertex colour, linear); the
// diffuse, emissive and specular texels multiply as in
// `reflectivities_mapped`.
fn metallic_roughness_reflectivities(
    metal_texel: vec3<f32>,
    base_texel: vec3<f32>,
    diffuse_texel: vec3<f32>,
    emissive_texel: vec3<f32>,
    specular_texel: vec3<f32>,
) -> Reflectivities {
    var r = reflectivities_mapped(diffuse_texel, emissive_texel, specular_texel);
    let metallic = clamp(material.metallic * metal_texel.z, 0.0, 1.0);
    let shininess = shininess_for_roughness(material.roughness * metal_texel.y);
    let f0 = mix(material.dielectric_reflectance, material.base_color * base_texel, metallic);
    let diffuse = material.base_color * (1.0 - metallic);
    let t = working_texel(diffuse_texel);
    r.ambient = working_texel(material.ambient_factor * diffuse) * t;
    r.diffuse = working_texel(diffuse) * t;
    r.specular = working_texel(min(f0 * (shininess + 8.0) / 8.0, vec3(1.0))) * working_texel(specular_texel);
    r.shininess = shininess;
    return r;
}

// The normal a tangent-space normal map gives, the mikktspace way, as
// `reference::mapped_normal`: `n` and `tangent` as interpolated (not
// renormalized), `texel` the map's value in [0, 1].
fn mapped_normal(n: vec3<f32>, tangent: vec4<f32>, texel: vec3<f32>) -> vec3<f32> {
    let t = tangent.xyz;
    let b = tangent.w * cross(n, t);
    let m = 2.0 * texel - vec3(1.0);
    return normalize_or(m.x * t + m.y * b + m.z * n, n);
}

// Normalized, reversed on a back face under two-sided lighting; a zero normal
// falls back to the view vector.
fn shading_normal(normal: vec3<f32>, v: vec3<f32>, front_facing: bool) -> vec3<f32> {
    let n = normalize_or(normal, v);
    if has_flag(FLAG_TWO_SIDED) && !front_facing {
        return -n;
    }
    return n;
}

// The equation's terms at one point, each multiplied by its reflectivity and
// gated by its toggle, before the final clamp.
struct ShadedTerms {
    emissive: vec3<f32>,
    // K_A (I_AL + sum of per-light ambients) + K_D sum (N.L) I_L
    ambient_diffuse: vec3<f32>,
    // Its ambient part alone, K_A (I_AL + sum of per-light ambients): what
    // an occlusion map scales.
    ambient: vec3<f32>,
    // K_S sum (V.R)^n I_L
    specular: vec3<f32>,
}

// The viewer (`reference::Viewer`) of a camera at `eye` whose backward axis
// (local +Z) is `backward`: the eye (w = 1), or under the infinite viewer
// the direction towards it (w = 0).
// A material that pins its viewer model (`PinnedShading::viewer`) has it as
// a shader def; otherwise the scene's is a flag of the light buffer.
fn viewer(eye: vec3<f32>, backward: vec3<f32>) -> vec4<f32> {
#ifdef PHONG_VIEWER_INFINITE
    return vec4(backward, 0.0);
#else
#ifdef PHONG_VIEWER_LOCAL
    return vec4(eye, 1.0);
#else
    if has_flag(FLAG_INFINITE_VIEWER) {
        return vec4(backward, 0.0);
    }
    return vec4(eye, 1.0);
#endif
#endif
}

// The unit view vector at `position` (`reference::Viewer::view_vector`).
fn view_vector(viewer: vec4<f32>, position: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    if viewer.w == 0.0 {
        return normalize_or(viewer.xyz, fallback);
    }
    return normalize_or(viewer.xyz - position, fallback);
}

// The terms at `position` (world), front-face normal `normal`, seen by
// `viewer` (see `viewer`), each shadow-casting light's direct terms scaled
// by its visibility at `site`.
fn shade_terms(
    r: Reflectivities,
    position: vec3<f32>,
    normal: vec3<f32>,
    front_facing: bool,
    viewer: vec4<f32>,
    site: ptr<function, ShadowSite>,
) -> ShadedTerms {
    return shade_terms_split(r, position, normal, front_facing, viewer, site, false).terms;
}

// The reflectivities times what the lights bring, each term gated by its
// toggle.
fn terms_of(r: Reflectivities, sums: LightSums) -> ShadedTerms {
    let ambient = sums.ambient;
    let diffuse = sums.diffuse;
    let specular = sums.specular;

    var out: ShadedTerms;
    out.emissive = emissive_term(r);
    out.ambient_diffuse = vec3(0.0);
    out.ambient = vec3(0.0);
    if has_flag(FLAG_AMBIENT) {
        out.ambient = r.ambient * ambient;
        out.ambient_diffuse += out.ambient;
    }
    if has_flag(FLAG_DIFFUSE) {
        out.ambient_diffuse += r.diffuse * diffuse;
    }
    out.specular = select(vec3(0.0), r.specular * specular, has_flag(FLAG_SPECULAR));
    return out;
}

// The emissive term I_E, gated by its toggle: the same at every point of a
// material (no light, normal or vertex colour changes it).
fn emissive_term(r: Reflectivities) -> vec3<f32> {
    return select(vec3(0.0), r.emissive, has_flag(FLAG_EMISSIVE));
}

// What the lights reaching `position` bring, summed, before the
// reflectivities multiply it: I_AL plus the per-light ambients (summed in
// that order, as the reference does), (N.L) I_L and the specular factor
// times I_L.
struct LightSums {
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
}

// The sums at `position` with the unit normal `n` and view vector `v`: the
// one walk of the lights, per pixel and per vertex. Each shadow-casting
// light's direct terms are scaled by its visibility S at `site` (the
// ambient terms are not; the vertex stage's site has S = 1 everywhere).
// With shadow slots and `split` (the vertex stage of Gouraud and flat per
// vertex, shadows on, a mesh that receives them), the lights in a slot
// leave their direct terms out of the sums and send their diffuse factor
// (N.L) att spot and specular factor apart, by slot, for the fragment stage
// to scale by S (`slot_terms`).
struct SplitSums {
    sums: LightSums,
    diffuse: vec4<f32>,
    specular: vec4<f32>,
}

fn light_sums(
    position: vec3<f32>,
    n: vec3<f32>,
    v: vec3<f32>,
    shininess: f32,
    site: ptr<function, ShadowSite>,
    split: bool,
) -> SplitSums {
    // One walk for one side: `light_sums_sides` with `both` false, which
    // leaves the back's sums out (a constant the shader compiler folds).
    return light_sums_sides(position, n, n, v, vec2(shininess), site, split, false).front;
}

// The sums before any light: I_AL.
fn no_sums() -> SplitSums {
    var out: SplitSums;
    out.sums.ambient = lights.ambient;
    out.sums.diffuse = vec3(0.0);
    out.sums.specular = vec3(0.0);
    out.diffuse = vec4(0.0);
    out.specular = vec4(0.0);
    return out;
}

// The front face's sums and, with `both` (two-sided lighting in a vertex
// stage), the back face's in the same walk: one loop per kind (the lists
// hold point, directional, spot lights in that order), each running only its
// own kind's arithmetic, each light's arrival computed once for both unit
// normals (`n_front`, `n_back`); each side's the same as a walk of its own,
// term for term and in the same order.
struct BothSums {
    front: SplitSums,
    back: SplitSums,
}

fn light_sums_sides(
    position: vec3<f32>,
    n_front: vec3<f32>,
    n_back: vec3<f32>,
    v: vec3<f32>,
    // The front's shininess, the back's.
    shininess: vec2<f32>,
    site: ptr<function, ShadowSite>,
    split: bool,
    both: bool,
) -> BothSums {
    var front = no_sums();
    var back = no_sums();
    let walk = light_walk(position);
    for (var k = 0u; k < walk_points(walk); k += 1u) {
        let light = walked_point(walk, k);
        add_to_sides(&front, &back, light, point_arrival(light, position), n_front, n_back, v, shininess, site, split, both);
    }
    for (var k = 0u; k < walk.global_directionals; k += 1u) {
        let light = walked_directional(walk, k);
        add_to_sides(&front, &back, light, directional_arrival(light), n_front, n_back, v, shininess, site, split, both);
    }
    for (var k = 0u; k < walk_spots(walk); k += 1u) {
        let light = walked_spot(walk, k);
        add_to_sides(&front, &back, light, spot_arrival(light, position), n_front, n_back, v, shininess, site, split, both);
    }
    return BothSums(front, back);
}

// Adds what `light` brings to the front's sums and, with `both`, to the
// back's (`light_sums_sides`).
fn add_to_sides(
    front: ptr<function, SplitSums>,
    back: ptr<function, SplitSums>,
    light: PhongLight,
    arrival: Arrival,
    n_front: vec3<f32>,
    n_back: vec3<f32>,
    v: vec3<f32>,
    shininess: vec2<f32>,
    site: ptr<function, ShadowSite>,
    split: bool,
    both: bool,
) {
    add_light(front, light, arrival, n_front, v, shininess.x, site, split);
    if both {
        add_light(back, light, arrival, n_back, v, shininess.y, site, split);
    }
}

// Adds what `light`, arriving as `arrival`, brings to `out` (`light_sums`).
fn add_light(
    out: ptr<function, SplitSums>,
    light: PhongLight,
    arrival: Arrival,
    n: vec3<f32>,
    v: vec3<f32>,
    shininess: f32,
    site: ptr<function, ShadowSite>,
    split: bool,
) {
#ifdef PHONG_SHADOW_SLOTS
    let slot = shadow_slot(light);
    if split && slot >= 0 {
        if !arrival.reaches {
            return;
        }
        (*out).sums.ambient += light.ambient * arrival.factor;
        let n_dot_l = dot(n, arrival.l);
        if n_dot_l > 0.0 {
            (*out).diffuse[slot] = n_dot_l * arrival.factor;
            (*out).specular[slot] = specular_factor(n, arrival.l, v, shininess) * arrival.factor;
        }
        return;
    }
#endif
    let c = light_contribution(light, arrival, n, v, shininess);
    (*out).sums.ambient += c.ambient;
#ifdef PHONG_SHADOWS
    let s = visibility(light, site);
    (*out).sums.diffuse += c.diffuse * s;
    (*out).sums.specular += c.specular * s;
#else
    (*out).sums.diffuse += c.diffuse;
    (*out).sums.specular += c.specular;
#endif
}

// The terms (`shade_terms`) and, with `split`, the shadow slots' factors
// apart (`light_sums`).
struct SplitTerms {
    terms: ShadedTerms,
    diffuse: vec4<f32>,
    specular: vec4<f32>,
}

fn shade_terms_split(
    r: Reflectivities,
    position: vec3<f32>,
    normal: vec3<f32>,
    front_facing: bool,
    viewer: vec4<f32>,
    site: ptr<function, ShadowSite>,
    split: bool,
) -> SplitTerms {
    let v = view_vector(viewer, position, normal);
    let n = shading_normal(normal, v, front_facing);
    return split_terms(r, light_sums(position, n, v, r.shininess, site, split));
}

// The terms of `sums`, the slots' factors kept apart.
fn split_terms(r: Reflectivities, sums: SplitSums) -> SplitTerms {
    var out: SplitTerms;
    out.terms = terms_of(r, sums.sums);
    out.diffuse = sums.diffuse;
    out.specular = sums.specular;
    return out;
}

// Both faces' split terms (`shade_terms_split` of each) in one walk of the
// lights (`light_sums_sides`): two-sided lighting in a vertex stage.
struct BothSides {
    front: SplitTerms,
    back: SplitTerms,
}

fn shade_terms_both_sides(
    r: Reflectivities,
    r_back: Reflectivities,
    position: vec3<f32>,
    normal: vec3<f32>,
    viewer: vec4<f32>,
    site: ptr<function, ShadowSite>,
    split: bool,
) -> BothSides {
    let v = view_vector(viewer, position, normal);
    let n_front = shading_normal(normal, v, true);
    let n_back = shading_normal(normal, v, false);
    let shininess = vec2(r.shininess, r_back.shininess);
    let both = light_sums_sides(position, n_front, n_back, v, shininess, site, split, true);
    return BothSides(split_terms(r, both.front), split_terms(r_back, both.back));
}

// The light in shadow slot `slot` (0 to 3), plus one; 0 for an empty slot.
fn slot_light(slot: u32) -> u32 {
    let word = select(lights.shadow_slots.y, lights.shadow_slots.x, slot < 2u);
    return (word >> (SLOT_LIGHT_BITS * (slot % 2u))) & SLOT_LIGHT_MASK;
}

// What the slots' lights bring at a fragment: each light's interpolated
// diffuse and specular factors times its colours and the reflectivities,
// scaled by its visibility at `site`, gated by the term toggles (their
// ambient terms are in the vertex's base).
fn slot_terms(
    r: Reflectivities,
    diffuse: vec4<f32>,
    specular: vec4<f32>,
    site: ptr<function, ShadowSite>,
) -> ShadedTerms {
    var out: ShadedTerms;
    out.emissive = vec3(0.0);
    out.ambient_diffuse = vec3(0.0);
    out.ambient = vec3(0.0);
    out.specular = vec3(0.0);
    for (var slot = 0u; slot < 4u; slot += 1u) {
        let index = slot_light(slot);
        if index == 0u || index > lights.count {
            continue;
        }
        let light = lights.lights[index - 1u];
        let s = visibility(light, site);
        if has_flag(FLAG_DIFFUSE) {
            out.ambient_diffuse += r.diffuse * light.diffuse * (diffuse[slot] * s);
        }
        if has_flag(FLAG_SPECULAR) {
            out.specular += r.specular * light.specular * (specular[slot] * s);
        }
    }
    return out;
}

// The sum of two sets of terms.
fn add_terms(a: ShadedTerms, b: ShadedTerms) -> ShadedTerms {
    var out: ShadedTerms;
    out.emissive = a.emissive + b.emissive;
    out.ambient_diffuse = a.ambient_diffuse + b.ambient_diffuse;
    out.ambient = a.ambient + b.ambient;
    out.specular = a.specular + b.specular;
    return out;
}

// Whether the shadow toggle is on.
fn shadows_on() -> bool {
    return has_flag(FLAG_SHADOWS);
}

// The lights a point walks, kind by kind: the global list's point lights,
// then its cell's; the global list's directional lights (a cell holds
// none); the global list's spot lights, then its cell's. The global list
// and each cell's list hold point, directional and spot lights in that
// order (`LightGrid::to_words`, the header's counts). Without a grid the
// global list holds every light. Indices written by `LightGrid::to_words`,
// all below `lights.count` (and wgpu bounds-checks every access anyway).
struct LightWalk {
    global_start: u32,
    global_points: u32,
    global_directionals: u32,
    global_spots: u32,
    cell_start: u32,
    cell_points: u32,
    cell_spots: u32,
}

fn light_walk(position: vec3<f32>) -> LightWalk {
    var walk: LightWalk;
    walk.cell_start = 0u;
    walk.cell_points = 0u;
    walk.cell_spots = 0u;
#ifdef PHONG_UNIFORM_BUFFERS
#ifdef PHONG_VERTEX_STAGE
    // The uniform path's vertex stage walks every light (at most 128), not
    // the grid: lavapipe (Mesa 22.3.6) aborts compiling a vertex stage that
    // reads the grid's uniform block. The grid only skips lights that reach
    // nowhere near, which `light_arrival` skips too: the same colours.
    // (`listed_light` reads `lights.lights` directly.)
    walk.global_start = 0u;
    walk.global_points = lights.point_lights;
    walk.global_directionals = lights.directional_lights;
    walk.global_spots = lights.count - lights.point_lights - lights.directional_lights;
    return walk;
#endif
#endif
    walk.global_start = lights.grid_global_offset;
    walk.global_points = lights.grid_global_points;
    walk.global_directionals = lights.grid_global_directionals;
    walk.global_spots = lights.grid_global_count - lights.grid_global_points - lights.grid_global_directionals;
    let cell = grid_cell(position);
    if cell >= 0 {
        let entry = GRID_CELL_WORDS * u32(cell);
        walk.cell_start = grid_word(entry);
        walk.cell_points = grid_word(entry + 1u);
        walk.cell_spots = grid_word(entry + 2u);
    }
    return walk;
}

// How many lights the walk visits.
fn walk_len(walk: LightWalk) -> u32 {
    return walk_points(walk) + walk.global_directionals + walk_spots(walk);
}

// How many point lights it visits, and spot lights.
fn walk_points(walk: LightWalk) -> u32 {
    return walk.global_points + walk.cell_points;
}

fn walk_spots(walk: LightWalk) -> u32 {
    return walk.global_spots + walk.cell_spots;
}

// The light at word `at` of the grid's lists.
fn listed_light(at: u32) -> PhongLight {
#ifdef PHONG_UNIFORM_BUFFERS
#ifdef PHONG_VERTEX_STAGE
    return lights.lights[at];
#endif
#endif
    return lights.lights[grid_word(at)];
}

// The walk's point light `k` (below `walk_points`), directional light `k`
// (below `global_directionals`) and spot light `k` (below `walk_spots`).
fn walked_point(walk: LightWalk, k: u32) -> PhongLight {
    let g = walk.global_points;
    return listed_light(select(walk.cell_start + (k - g), walk.global_start + k, k < g));
}

fn walked_directional(walk: LightWalk, k: u32) -> PhongLight {
    return listed_light(walk.global_start + walk.global_points + k);
}

fn walked_spot(walk: LightWalk, k: u32) -> PhongLight {
    let g = walk.global_spots;
    let global = walk.global_start + walk.global_points + walk.global_directionals;
    return listed_light(select(walk.cell_start + walk.cell_points + (k - g), global + k, k < g));
}

// The walk's light `k` of any kind (below `walk_len`), in the order of the
// three loops: for what walks every light alike (the debug views).
fn walked_light(walk: LightWalk, k: u32) -> PhongLight {
    let points = walk_points(walk);
    let directionals = walk.global_directionals;
    if k < points {
        return walked_point(walk, k);
    }
    if k < points + directionals {
        return walked_directional(walk, k - points);
    }
    return walked_spot(walk, k - points - directionals);
}

// The grid cell holding `position` (x fastest), or -1 outside the grid; the
// same lookup as `LightGrid::cell_at`.
fn grid_cell(position: vec3<f32>) -> i32 {
    let f = floor((position - lights.grid_origin) * lights.grid_inverse_cell_size);
    let dims = vec3<f32>(lights.grid_dims);
    if !(all(f >= vec3(0.0)) && all(f < dims)) {
        return -1;
    }
    let c = vec3<u32>(f);
    return i32(c.x + lights.grid_dims.x * (c.y + lights.grid_dims.y * c.z));
}

// The sum of the terms, each multiplied by its texel (as the equation uses
// it: `working_texel`), the ambient part also by the occlusion factor
// `occlusion` (`reference::ShadedTerms::combine`), clamped to [0, 1].
// Gouraud shading of a textured material calls it per pixel on the
// interpolated terms; pass vec3(1.0) (and 1.0) where the terms already hold
// the texels.
fn combine(
    terms: ShadedTerms,
    diffuse: vec3<f32>,
    emissive: vec3<f32>,
    specular: vec3<f32>,
    occlusion: f32,
) -> vec3<f32> {
    // Without occlusion the sum as it is (an infinite ambient part must not
    // become 0 * inf).
    let ambient_diffuse = select(
        terms.ambient_diffuse + (occlusion - 1.0) * terms.ambient,
        terms.ambient_diffuse,
        occlusion == 1.0,
    );
    return clamp(
        terms.emissive * emissive + ambient_diffuse * diffuse + terms.specular * specular,
        vec3(0.0),
        vec3(1.0),
    );
}

// The equation at `position` (world), front-face normal `normal`, seen by
// `viewer`, its ambient terms scaled by the occlusion factor `occlusion`
// (1: none), clamped to [0, 1].
fn shade(
    r: Reflectivities,
    position: vec3<f32>,
    normal: vec3<f32>,
    front_facing: bool,
    viewer: vec4<f32>,
    site: ptr<function, ShadowSite>,
    occlusion: f32,
) -> vec3<f32> {
    return combine(shade_terms(r, position, normal, front_facing, viewer, site), vec3(1.0), vec3(1.0), vec3(1.0), occlusion);
}

// A texel as the equation uses it: as sampled (linear), or in display space
// its sRGB-encoded value.
fn working_texel(texel: vec3<f32>) -> vec3<f32> {
    if display_space() {
        return linear_to_srgb(texel);
    }
    return texel;
}

// Whether back faces are lit with the normal reversed.
fn two_sided() -> bool {
    return has_flag(FLAG_TWO_SIDED);
}

// What to write to an sRGB target so that it stores the intended byte: the
// linear intensity as is, or, in display space, the value decoded so that the
// target's encoding gives back `round(255 * I)`.
fn encode_output(color: vec3<f32>) -> vec4<f32> {
    if display_space() {
        return vec4(srgb_to_linear(color), 1.0);
    }
    return vec4(color, 1.0);
}

// OpenGL's luminance weights (`reference::color_index::LUMINANCE_WEIGHTS`).
const LUMINANCE_WEIGHTS: vec3<f32> = vec3(0.30, 0.59, 0.11);

// The lit colour index at `position` (`reference::color_index::color_index`):
// c = a_m + d (1 - s') (d_m - a_m) + s' (s_m - a_m), at most s_m, with d and s
// the lights' luminance-weighted diffuse and specular sums, s' = min(s, 1).
fn color_index(
    position: vec3<f32>,
    normal: vec3<f32>,
    front_facing: bool,
    viewer: vec4<f32>,
    site: ptr<function, ShadowSite>,
) -> f32 {
    let v = view_vector(viewer, position, normal);
    let n = shading_normal(normal, v, front_facing);
    let sums = light_sums(position, n, v, face_shininess(front_facing), site, false).sums;
    let d = select(0.0, dot(sums.diffuse, LUMINANCE_WEIGHTS), has_flag(FLAG_DIFFUSE));
    let s = min(select(0.0, dot(sums.specular, LUMINANCE_WEIGHTS), has_flag(FLAG_SPECULAR)), 1.0);
    let c = face_color_indices(front_facing);
    return min(c.x + d * (1.0 - s) * (c.y - c.x) + s * (c.z - c.x), c.z);
}

// The palette colour an index shows: the nearest entry, floor(c + 1/2),
// clamped to the palette (`reference::color_index::palette_color`).
fn palette_color(index: f32) -> vec3<f32> {
    let count = palette.count;
    if count == 0u {
        return vec3(0.0);
    }
    let rounded = floor(index + 0.5);
    var entry = 0u;
    if rounded > 0.0 {
        entry = u32(min(rounded, f32(count - 1u)));
    }
#ifdef PHONG_UNIFORM_BUFFERS
    // The entry's display bytes (`GpuPhongPackedPalette`), decoded into
    // the working space.
    let word = palette.colors[entry / 4u][entry % 4u];
    let display = vec3(f32(word & 0xffu), f32((word >> 8u) & 0xffu), f32((word >> 16u) & 0xffu)) / 255.0;
    if display_space() {
        return display;
    }
    return srgb_to_linear(display);
#else
    return palette.colors[entry].rgb;
#endif
}

// What to write to an sRGB target so that it stores `round(255 * color)`,
// whatever the colour space (the debug views).
fn encode_display(color: vec3<f32>) -> vec4<f32> {
    return vec4(srgb_to_linear(color), 1.0);
}

#ifdef PHONG_DEBUG_VIEW
// The debug view the pipeline is specialized on (`reference::debug`).
const DEBUG_VIEW: u32 = #{PHONG_DEBUG_VIEW}u;

// `reference::debug::heat_map`: black for none, blue, green, red at
// HEAT_MAP_FULL and more.
fn heat_map(count: u32) -> vec3<f32> {
    if count == 0u {
        return vec3(0.0);
    }
    let t = min(f32(count) / f32(DEBUG_HEAT_MAP_FULL), 1.0);
    return vec3(t, 1.0 - abs(2.0 * t - 1.0), 1.0 - t);
}

// What the debug view shows at `position` (`reference::debug::debug_color`),
// the visibility view's S looked up at `site`.
fn debug_color(
    position: vec3<f32>,
    normal: vec3<f32>,
    front_facing: bool,
    viewer: vec4<f32>,
    site: ptr<function, ShadowSite>,
) -> vec3<f32> {
    let v = view_vector(viewer, position, normal);
    let n = shading_normal(normal, v, front_facing);
    if DEBUG_VIEW == DEBUG_NORMALS {
        return 0.5 * n + vec3(0.5);
    }
    let walk = light_walk(position);
    if DEBUG_VIEW == DEBUG_LIGHT_COUNT {
        return heat_map(walk_len(walk));
    }
    if DEBUG_VIEW == DEBUG_VISIBILITY {
        // The mean S of the shadow-casting lights that light the point
        // (att spot > 0, N.L > 0); 1 where none does.
        var sum = 0.0;
        var count = 0u;
        for (var k = 0u; k < walk_len(walk); k += 1u) {
            let light = walked_light(walk, k);
            let arrival = light_arrival(light, position);
            if casts(light) && arrival.reaches && arrival.factor > 0.0 && dot(n, arrival.l) > 0.0 {
                sum += visibility(light, site);
                count += 1u;
            }
        }
        return vec3(select(sum / f32(count), 1.0, count == 0u));
    }
    var n_dot_l = 0.0;
    var attenuation = 0.0;
    var specular = 0.0;
    for (var k = 0u; k < walk_len(walk); k += 1u) {
        let light = walked_light(walk, k);
        let arrival = light_arrival(light, position);
        if !arrival.reaches {
            continue;
        }
        if light.kind != KIND_DIRECTIONAL {
            attenuation += arrival.factor;
        }
        let d = dot(n, arrival.l);
        if d > 0.0 {
            n_dot_l += d;
            specular += specular_factor(n, arrival.l, v, face_shininess(front_facing));
        }
    }
    if DEBUG_VIEW == DEBUG_N_DOT_L {
        return vec3(saturate(n_dot_l));
    }
    if DEBUG_VIEW == DEBUG_ATTENUATION {
        return vec3(saturate(attenuation));
    }
    return vec3(saturate(specular));
}
#endif
