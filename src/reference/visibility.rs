//! The exact shadow test of `SPEC.md` §7: a light's visibility `S` at a lit
//! point is 0 where the segment from the point towards the light meets a
//! triangle of a shadow-casting mesh, else 1. A shadow map estimates it; this
//! is what the estimate is checked against.
//!
//! The segment starts at the point moved [`SHADOW_RAY_OFFSET`] along the
//! face's geometric normal, on the side the light is on, so that the face
//! holding the point does not shadow it. It ends [`SHADOW_RAY_OFFSET`] short
//! of a point or spot light's position (a mesh touching the light, a bulb's
//! cord, does not shadow everything); for a directional light it is a ray
//! along `−direction`. Every
//! triangle of a casting mesh blocks, whichever way it faces (a shadow map
//! drawn with back faces culled lets light through an open surface that faces
//! away from the light; closed solids are the same either way).
//!
//! A triangle of an alpha-masked material blocks only where its alpha (the
//! material's times the diffuse texture's at the hit point) is at least the
//! cut-off ([`Cutout`]), as its prepass discards on the GPU.
//!
//! The triangles are kept in a bounding-volume hierarchy (boxes split at the
//! median of the longest axis), so a test costs about the logarithm of the
//! triangle count.

use std::sync::Arc;

use bevy::math::{Vec2, Vec3};

use super::{
    Light, LightKind, Lighting, ShadedTerms, SurfaceMaterial, SurfacePoint, Toggles, Viewer,
    light_arrival, shading_normal, specular_factor,
};
use crate::reference::texture::RasterTexture;

/// How far (world units) the shadow ray starts off the surface, along the
/// face's geometric normal towards the light's side.
pub const SHADOW_RAY_OFFSET: f32 = 1.0e-3;

/// Which triangle of which object blocks a light.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct OccluderId {
    /// The object, as numbered by whoever built the [`Occluders`].
    pub object: u32,
    /// The triangle within the object's mesh (its index in the triangle list).
    pub triangle: u32,
}

/// Where a triangle of an alpha-masked material lets light through: its
/// corners' texture coordinates, the material's alpha and cut-off, and the
/// diffuse texture whose alpha multiplies the material's.
#[derive(Debug, Clone, PartialEq)]
pub struct Cutout {
    /// The texture coordinates at the triangle's three corners.
    pub uv: [Vec2; 3],
    /// The alpha of the corners' vertex colours (1 without), which
    /// multiplies `alpha`.
    pub corner_alpha: [f32; 3],
    /// The material's alpha.
    pub alpha: f32,
    /// Below this alpha the triangle lets light through.
    pub cutoff: f32,
    /// The diffuse texture, whose alpha multiplies `alpha`.
    pub texture: Option<Arc<RasterTexture>>,
}

impl Cutout {
    /// Whether the point at barycentric `(u, v)` (weights of corners 1 and 2)
    /// is cut out.
    fn lets_through(&self, u: f32, v: f32) -> bool {
        let uv = self.uv[0] * (1.0 - u - v) + self.uv[1] * u + self.uv[2] * v;
        let [a0, a1, a2] = self.corner_alpha;
        let corner = a0 * (1.0 - u - v) + a1 * u + a2 * v;
        let alpha = self.alpha * corner * self.texture.as_ref().map_or(1.0, |t| t.sample4(uv).w);
        alpha < self.cutoff
    }
}

/// Whether a light reaches a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShadowRay {
    /// Nothing is in the way: `S = 1`.
    Lit,
    /// The nearest triangle in the way, at `distance` from the ray's start:
    /// `S = 0`.
    Shadowed {
        /// The triangle that blocks the light.
        occluder: OccluderId,
        /// From the (offset) start of the ray to the triangle.
        distance: f32,
    },
}

impl ShadowRay {
    /// `S`: 1 lit, 0 shadowed.
    pub fn factor(&self) -> f32 {
        match self {
            Self::Lit => 1.0,
            Self::Shadowed { .. } => 0.0,
        }
    }
}

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bounds {
    min: Vec3,
    max: Vec3,
}

impl Bounds {
    const EMPTY: Self = Self {
        min: Vec3::INFINITY,
        max: Vec3::NEG_INFINITY,
    };

    fn grow(self, p: Vec3) -> Self {
        Self {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// The slab test: whether the ray `origin + t / inverse_direction` meets
    /// the box for some `t` in `[0, max_t]`.
    fn hit(&self, origin: Vec3, inverse_direction: Vec3, max_t: f32) -> bool {
        let t0 = (self.min - origin) * inverse_direction;
        let t1 = (self.max - origin) * inverse_direction;
        // NaN (0 × ∞ on a box face) is dropped by min/max.
        let near = t0.min(t1).max_element().max(0.0);
        let far = t0.max(t1).min_element().min(max_t);
        near <= far
    }
}

/// A node of the hierarchy: a box, and either two children (`count == 0`,
/// `first` the second child; the first follows the node) or `count`
/// triangles from `first` in the sorted triangle list.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Node {
    bounds: Bounds,
    first: u32,
    count: u32,
}

/// Triangles per leaf at most.
const LEAF_SIZE: usize = 4;

/// The triangles of the shadow-casting meshes, in world space, ready for
/// shadow rays.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Occluders {
    triangles: Vec<[Vec3; 3]>,
    ids: Vec<OccluderId>,
    cutouts: Vec<Option<Arc<Cutout>>>,
    nodes: Vec<Node>,
}

impl Occluders {
    /// The hierarchy of `triangles` (world-space corners and who they belong
    /// to), each blocking wherever it is. Triangles with a non-finite corner
    /// are left out.
    pub fn new(triangles: impl IntoIterator<Item = ([Vec3; 3], OccluderId)>) -> Self {
        Self::with_cutouts(triangles.into_iter().map(|(t, id)| (t, id, None)))
    }

    /// The same with a [`Cutout`] for the triangles of alpha-masked
    /// materials.
    pub fn with_cutouts(
        triangles: impl IntoIterator<Item = ([Vec3; 3], OccluderId, Option<Arc<Cutout>>)>,
    ) -> Self {
        let mut corners = Vec::new();
        let mut ids = Vec::new();
        let mut cutouts = Vec::new();
        for (t, id, cutout) in triangles {
            if t.iter().all(|c| c.is_finite()) {
                corners.push(t);
                ids.push(id);
                cutouts.push(cutout);
            }
        }
        let mut order: Vec<u32> = (0..corners.len() as u32).collect();
        let centroids: Vec<Vec3> = corners.iter().map(|t| (t[0] + t[1] + t[2]) / 3.0).collect();
        let mut nodes = Vec::with_capacity(2 * corners.len() / LEAF_SIZE + 1);
        if !corners.is_empty() {
            build(&corners, &centroids, &mut order, 0, &mut nodes);
        }
        Self {
            triangles: order.iter().map(|&i| corners[i as usize]).collect(),
            ids: order.iter().map(|&i| ids[i as usize]).collect(),
            cutouts: order.iter().map(|&i| cutouts[i as usize].clone()).collect(),
            nodes,
        }
    }

    /// How many triangles cast.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// Whether nothing casts.
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// The nearest triangle the ray `origin + t direction` meets for `t` in
    /// `(0, max_t)` (`direction` need not be unit length; `t` is in its
    /// units), with its `t`.
    pub fn nearest_hit(
        &self,
        origin: Vec3,
        direction: Vec3,
        max_t: f32,
    ) -> Option<(f32, OccluderId)> {
        if self.nodes.is_empty() || !origin.is_finite() || !direction.is_finite() {
            return None;
        }
        let inverse = direction.recip();
        let mut best: Option<(f32, u32)> = None;
        let mut stack = vec![0u32];
        while let Some(index) = stack.pop() {
            let node = self.nodes[index as usize];
            let limit = best.map_or(max_t, |(t, _)| t);
            if !node.bounds.hit(origin, inverse, limit) {
                continue;
            }
            if node.count == 0 {
                stack.push(node.first);
                stack.push(index + 1);
                continue;
            }
            for i in node.first..node.first + node.count {
                let limit = best.map_or(max_t, |(t, _)| t);
                if let Some((t, u, v)) =
                    ray_triangle(origin, direction, &self.triangles[i as usize])
                    && t < limit
                    && !self.cutouts[i as usize]
                        .as_ref()
                        .is_some_and(|c| c.lets_through(u, v))
                {
                    best = Some((t, i));
                }
            }
        }
        best.map(|(t, i)| (t, self.ids[i as usize]))
    }

    /// Whether `light` reaches `position` on a face with geometric normal
    /// `face_normal` (either orientation; the ray leaves on the light's
    /// side), and if not, what blocks it (see the module docs).
    pub fn visibility(&self, light: &Light, position: Vec3, face_normal: Vec3) -> ShadowRay {
        let towards = match light.kind {
            LightKind::Directional => -light.direction,
            LightKind::Point | LightKind::Spot => light.position - position,
        };
        let n = face_normal.normalize_or_zero();
        let side = if n.dot(towards) < 0.0 { -1.0 } else { 1.0 };
        let origin = position + side * SHADOW_RAY_OFFSET * n;
        // To infinity (directional), or from the offset start to the light,
        // stopping SHADOW_RAY_OFFSET short of it (what touches the light
        // itself does not shadow it).
        let (direction, max_t) = match light.kind {
            LightKind::Directional => (towards, f32::INFINITY),
            LightKind::Point | LightKind::Spot => {
                let to_light = light.position - origin;
                let length = to_light.length();
                if length <= SHADOW_RAY_OFFSET {
                    return ShadowRay::Lit;
                }
                (to_light, 1.0 - SHADOW_RAY_OFFSET / length)
            }
        };
        match self.nearest_hit(origin, direction, max_t) {
            None => ShadowRay::Lit,
            Some((t, occluder)) => ShadowRay::Shadowed {
                occluder,
                distance: t * direction.length(),
            },
        }
    }
}

/// Builds the subtree of the triangles `order[..]` (indices into `corners`),
/// whose first index in the final list is `offset`: pushes its node and its
/// children's, sorting `order` in place.
fn build(
    corners: &[[Vec3; 3]],
    centroids: &[Vec3],
    order: &mut [u32],
    offset: u32,
    nodes: &mut Vec<Node>,
) {
    let bounds = order.iter().fold(Bounds::EMPTY, |b, &i| {
        let t = corners[i as usize];
        b.grow(t[0]).grow(t[1]).grow(t[2])
    });
    // A little larger: a ray lying in a face's plane of an axis-aligned box
    // (0 × ∞ in the slab test) is then strictly inside that slab.
    let pad = Vec3::splat(1.0e-5 * (1.0 + bounds.min.abs().max(bounds.max.abs()).max_element()));
    let bounds = Bounds {
        min: bounds.min - pad,
        max: bounds.max + pad,
    };
    let here = nodes.len();
    nodes.push(Node {
        bounds,
        first: offset,
        count: order.len() as u32,
    });
    if order.len() <= LEAF_SIZE {
        return;
    }
    let centre_bounds = order
        .iter()
        .fold(Bounds::EMPTY, |b, &i| b.grow(centroids[i as usize]));
    let extent = centre_bounds.max - centre_bounds.min;
    if extent.max_element() <= 0.0 {
        // Every centroid in one place: no split separates them.
        return;
    }
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let middle = order.len() / 2;
    order.select_nth_unstable_by(middle, |&a, &b| {
        centroids[a as usize][axis].total_cmp(&centroids[b as usize][axis])
    });
    let (left, right) = order.split_at_mut(middle);
    build(corners, centroids, left, offset, nodes);
    let second = nodes.len() as u32;
    build(corners, centroids, right, offset + middle as u32, nodes);
    nodes[here].count = 0;
    nodes[here].first = second;
}

/// Möller–Trumbore: the `t > 0` at which the ray `origin + t direction`
/// meets the triangle (either side), with the barycentric weights `(u, v)`
/// of corners 1 and 2 there, or `None`.
fn ray_triangle(origin: Vec3, direction: Vec3, t: &[Vec3; 3]) -> Option<(f32, f32, f32)> {
    let e1 = t[1] - t[0];
    let e2 = t[2] - t[0];
    let p = direction.cross(e2);
    let det = e1.dot(p);
    if det.abs() <= f32::MIN_POSITIVE {
        return None;
    }
    let inverse = 1.0 / det;
    let s = origin - t[0];
    let u = s.dot(p) * inverse;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = direction.dot(q) * inverse;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let hit = e2.dot(q) * inverse;
    (hit > 0.0).then_some((hit, u, v))
}

/// How many shadow-casting lights the vertex-lighting modes (Gouraud, and
/// flat shading per vertex on the GPU) shade with their visibility: the
/// first ones in light order each have a *slot*. The vertex leaves their
/// direct terms out of its colours and sends their diffuse and specular
/// factors apart; the pixel scales them by `S` there ([`slot_terms`]).
/// Casters past the slots are lit there as if nothing were in the way.
pub const VERTEX_SHADOW_SLOTS: usize = 4;

/// The lights the equation sees at a point where each shadow-casting light
/// (with the shadow toggle on) has the visibility `visibility(i, light)`:
/// its diffuse and specular intensities scaled by it, its ambient not
/// (`SPEC.md` §7), written into `out`.
pub fn shadowed_lights(
    lights: &[Light],
    toggles: &Toggles,
    mut visibility: impl FnMut(usize, &Light) -> f32,
    out: &mut Vec<Light>,
) {
    out.clear();
    out.extend(lights.iter().enumerate().map(|(i, light)| {
        if !(toggles.shadows && light.shadows) {
            return *light;
        }
        let s = visibility(i, light);
        Light {
            diffuse: light.diffuse * s,
            specular: light.specular * s,
            ..*light
        }
    }));
}

/// The lights in the vertex shadow slots: the first
/// [`VERTEX_SHADOW_SLOTS`] that cast shadows (indices into `lights`).
pub fn vertex_shadow_slots(lights: &[Light]) -> Vec<usize> {
    lights
        .iter()
        .enumerate()
        .filter(|(_, l)| l.shadows)
        .map(|(i, _)| i)
        .take(VERTEX_SHADOW_SLOTS)
        .collect()
}

/// `lights` as a vertex with shadow slots sums them into its colours: the
/// slots' lights without their direct terms (their ambient stays).
pub fn without_slot_direct_terms(lights: &[Light], slots: &[usize]) -> Vec<Light> {
    lights
        .iter()
        .enumerate()
        .map(|(i, light)| {
            if slots.contains(&i) {
                Light {
                    diffuse: Vec3::ZERO,
                    specular: Vec3::ZERO,
                    ..*light
                }
            } else {
                *light
            }
        })
        .collect()
}

/// The factors a vertex sends for its shadow slots: slot `k`'s diffuse
/// factor `(N.L) att spot` and specular factor `(V.R)^n att spot` (both 0
/// where `N.L <= 0` or the light does not reach), at `point` seen from `eye`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SlotFactors {
    /// The diffuse factor of each slot.
    pub diffuse: [f32; VERTEX_SHADOW_SLOTS],
    /// The specular factor of each slot.
    pub specular: [f32; VERTEX_SHADOW_SLOTS],
}

/// The [`SlotFactors`] of `slots` (indices into `lights`) at `point` seen
/// from `eye`, with the material's shininess and specular model.
pub fn slot_factors(
    material: &SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    slots: &[usize],
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
) -> SlotFactors {
    let v = eye.into().view_vector(point.position, point.normal);
    let n = shading_normal(point, v, lighting.two_sided);
    let mut out = SlotFactors::default();
    for (k, &i) in slots.iter().enumerate().take(VERTEX_SHADOW_SLOTS) {
        let Some((l, factor)) = light_arrival(&lights[i], point.position) else {
            continue;
        };
        let n_dot_l = n.dot(l);
        if n_dot_l > 0.0 {
            out.diffuse[k] = n_dot_l * factor;
            out.specular[k] =
                specular_factor(material.specular_model, n, l, v, material.shininess) * factor;
        }
    }
    out
}

/// What the slots' lights bring at a pixel with the interpolated `factors`
/// and their visibilities `s` there: `K_D I_d f_d S` (diffuse part) and
/// `K_S I_s f_s S` (specular part), gated by the term toggles.
pub fn slot_terms(
    material: &SurfaceMaterial,
    lights: &[Light],
    toggles: &Toggles,
    slots: &[usize],
    factors: &SlotFactors,
    s: [f32; VERTEX_SHADOW_SLOTS],
) -> ShadedTerms {
    let mut out = ShadedTerms::default();
    for (k, &i) in slots.iter().enumerate().take(VERTEX_SHADOW_SLOTS) {
        let light = &lights[i];
        if toggles.diffuse {
            out.ambient_diffuse += material.diffuse * light.diffuse * (factors.diffuse[k] * s[k]);
        }
        if toggles.specular {
            out.specular += material.specular * light.specular * (factors.specular[k] * s[k]);
        }
    }
    out
}
