//! The illumination equation on the CPU, with glam only (`bevy::math`).
//!
//! This module is the source of truth of the crate: the WGSL in
//! `src/render/shaders/phong_lighting.wgsl` mirrors it term for term, the tests
//! compare against it, and it can be used on its own (by a CPU ray tracer, for
//! instance). It takes the same inputs as the shader, *after* sanitizing (see
//! [`crate::reference::sanitize`]): finite colours, unit directions, valid attenuation.
//!
//! For one light, at a surface point with unit normal `N`, unit vector `L`
//! towards the light, unit vector `V` towards the viewer and `R = 2(N.L)N - L`:
//!
//! ```text
//! I = I_E + K_A * I_AL + K_D * (N.L) * I_L + K_S * (V.R)^n * I_L
//! ```
//!
//! summed over the lights, with each light's own ambient term (OpenGL style,
//! scaled by attenuation and spot factor) added to `I_AL`. `N.L` and `V.R` are
//! clamped at 0, the specular term is 0 where `N.L <= 0`, and the result is
//! clamped to `[0, 1]` per channel. A point or spot light with a finite
//! [`Light::range`] gives nothing farther than `range` from it (and with
//! [`Light::smooth_range`], fades out towards it by [`range_window`]).
//!
//! The one difference from the shader: the shader skips a point or spot light
//! beyond its [`cutoff_range`], where what it could still bring is below a
//! share of [`LINEAR_CUTOFF`] (or [`DISPLAY_CUTOFF`]); the reference evaluates
//! every light. Together the skipped lights move no output byte.
//!
//! The equation needs nothing but glam; the plain data types also derive
//! `Reflect` and serde's traits, so that the Bevy side (resources, the
//! inspector, scene files) uses them as they are instead of copies.

mod color_control;
pub mod color_index;
mod color_material;
pub mod debug;
pub mod explain;
pub mod fog;
pub mod metallic_roughness;
mod modes;
pub mod sanitize;
pub mod texture;
pub mod visibility;

pub use color_control::ColorControl;
pub use color_material::VertexColorMode;
pub use modes::{PhongInterpolation, ProvokingVertex, ShadingMode};

use bevy::color::Srgba;
use bevy::math::{Vec2, Vec3};
use bevy::reflect::{Reflect, std_traits::ReflectDefault};
use serde::{Deserialize, Serialize};

/// Distances (world units) below which a direction is treated as undefined.
///
/// A light closer than this to the surface point gives nothing at that point
/// (its direction `L` is undefined there); a normal or view vector shorter than
/// this falls back to a documented replacement.
pub const MIN_DISTANCE: f32 = 1.0e-6;

/// Smallest attenuation denominator `kc + kl*d + kq*d^2` used.
///
/// With `kc = 0` the denominator reaches 0 at the light's position; flooring it
/// keeps the intensity finite (it is clamped to 1 on output anyway).
pub const MIN_ATTENUATION_DENOMINATOR: f32 = 1.0e-6;

/// How the specular term is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, Serialize, Deserialize)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum SpecularModel {
    /// The textbook model: `(V . R)^n` with `R = 2(N.L)N - L`.
    #[default]
    Phong,
    /// OpenGL fixed-function's model: `(N . H)^n` with `H = normalize(L + V)`.
    Blinn,
}

/// Where the view vector `V` points from, OpenGL's
/// `GL_LIGHT_MODEL_LOCAL_VIEWER`: the scene-wide choice ([`Lighting::viewer`]);
/// a renderer turns it into a [`Viewer`] with its camera
/// ([`ViewerModel::viewer`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, Serialize, Deserialize)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum ViewerModel {
    /// The textbook's viewer (`GL_LIGHT_MODEL_LOCAL_VIEWER` true):
    /// `V = normalize(eye - P)`, a different direction at every point.
    #[default]
    Local,
    /// OpenGL's default viewer (`GL_LIGHT_MODEL_LOCAL_VIEWER` false), at
    /// infinity: `V` is the camera's backward axis (`(0, 0, 1)` in eye
    /// coordinates) at every point. Highlights are cheaper and flatter: on a
    /// plane under a directional light `(V . R)` is the same everywhere.
    Infinite,
}

impl ViewerModel {
    /// The viewer of a camera at `eye` whose backward axis (its local `+Z`,
    /// the opposite of where it looks) is `backward`.
    pub fn viewer(self, eye: Vec3, backward: Vec3) -> Viewer {
        match self {
            Self::Local => Viewer::At(eye),
            Self::Infinite => Viewer::Towards(backward),
        }
    }
}

/// The viewer a point is seen from: what the view vector `V` is computed from.
/// A `Vec3` converts to [`Viewer::At`], the local viewer at that position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Viewer {
    /// A viewer at this position: `V = normalize(eye - P)`.
    At(Vec3),
    /// A viewer at infinity in this direction (towards the viewer; any
    /// length): `V` is the same at every point.
    Towards(Vec3),
}

impl Viewer {
    /// The unit view vector at `position`; `fallback` where it has no
    /// direction (the eye on the point, a zero direction).
    pub fn view_vector(self, position: Vec3, fallback: Vec3) -> Vec3 {
        match self {
            Self::At(eye) => normalize_or(eye - position, fallback),
            Self::Towards(direction) => normalize_or(direction, fallback),
        }
    }
}

impl From<Vec3> for Viewer {
    fn from(eye: Vec3) -> Self {
        Self::At(eye)
    }
}

/// The kind of a [`Light`] and the geometry that goes with it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect)]
#[reflect(Debug, Clone, PartialEq, Default)]
pub enum LightKind {
    /// A bulb at `position`, shining in every direction, attenuated with distance.
    #[default]
    Point,
    /// A light at infinity shining along `direction`, not attenuated.
    Directional,
    /// A bulb at `position` shining along `direction`, attenuated, with a cone.
    Spot,
}

/// One light, sanitized and in the working colour space.
#[derive(Debug, Clone, Copy, PartialEq, Reflect)]
#[reflect(Debug, Clone, PartialEq, Default)]
pub struct Light {
    /// Point, directional or spot.
    pub kind: LightKind,
    /// World position (point and spot lights).
    pub position: Vec3,
    /// Unit direction the light travels along, `D` (directional and spot lights).
    pub direction: Vec3,
    /// Per-light ambient intensity (OpenGL's `GL_AMBIENT` of a light), RGB.
    pub ambient: Vec3,
    /// Intensity `I_L` used by the diffuse term, RGB.
    pub diffuse: Vec3,
    /// Intensity `I_L` used by the specular term, RGB.
    pub specular: Vec3,
    /// Attenuation factors `(kc, kl, kq)`: `1 / (kc + kl*d + kq*d^2)`. Ignored
    /// for directional lights.
    pub attenuation: Vec3,
    /// Spot exponent `e` in `(D . L')^e`.
    pub spot_exponent: f32,
    /// Cosine of the spot cut-off angle: outside the cone the spot gives nothing.
    pub spot_cos_cutoff: f32,
    /// Reach of a point or spot light: farther than this from the light, a
    /// surface point gets nothing from it. `f32::INFINITY` (the default and
    /// the textbook model) for no limit. Ignored for directional lights.
    pub range: f32,
    /// Whether the light fades out towards its `range` (the attenuation is
    /// multiplied by [`range_window`]) instead of stopping there.
    pub smooth_range: bool,
    /// Whether the light casts shadows: its diffuse and specular terms are
    /// scaled by its visibility `S` at the point ([`visibility`]).
    pub shadows: bool,
}

impl Default for Light {
    /// A white point light at the origin without attenuation, no ambient.
    fn default() -> Self {
        Self {
            kind: LightKind::Point,
            position: Vec3::ZERO,
            direction: Vec3::NEG_Y,
            ambient: Vec3::ZERO,
            diffuse: Vec3::ONE,
            specular: Vec3::ONE,
            attenuation: Vec3::X,
            spot_exponent: 1.0,
            spot_cos_cutoff: 0.0,
            range: f32::INFINITY,
            smooth_range: false,
            shadows: false,
        }
    }
}

/// Surface reflectivities of a material, in the working colour space.
#[derive(Debug, Clone, Copy, PartialEq, Reflect)]
#[reflect(Debug, Clone, PartialEq, Default)]
pub struct SurfaceMaterial {
    /// `K_A`, ambient reflectivity.
    pub ambient: Vec3,
    /// `K_D`, diffuse reflectivity.
    pub diffuse: Vec3,
    /// `K_S`, specular reflectivity.
    pub specular: Vec3,
    /// `I_E`, emitted light.
    pub emissive: Vec3,
    /// Shininess exponent `n`, `>= 0`.
    pub shininess: f32,
    /// Phong `(V.R)^n` or Blinn `(N.H)^n`.
    pub specular_model: SpecularModel,
}

impl Default for SurfaceMaterial {
    /// Grey, matte-ish: `K_A = K_D = 0.8`, `K_S = 0.5`, `n = 32`, no emission.
    fn default() -> Self {
        Self {
            ambient: Vec3::splat(0.8),
            diffuse: Vec3::splat(0.8),
            specular: Vec3::splat(0.5),
            emissive: Vec3::ZERO,
            shininess: 32.0,
            specular_model: SpecularModel::Phong,
        }
    }
}

/// Which parts of the equation are on (keys 1 to 7 of the course assignment).
///
/// In scene files (`toggles: (specular: false)`), every switch missing from
/// the file is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Reflect, Serialize, Deserialize)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Toggles {
    /// Directional lights contribute.
    pub directional: bool,
    /// Point lights contribute.
    pub point: bool,
    /// Spot lights contribute.
    pub spot: bool,
    /// The ambient terms (global and per-light) are added.
    pub ambient: bool,
    /// The diffuse terms are added.
    pub diffuse: bool,
    /// The specular terms are added.
    pub specular: bool,
    /// The emissive term is added.
    pub emissive: bool,
    /// The lights whose `shadows` is on cast them: their diffuse and
    /// specular terms are scaled by their visibility `S` ([`visibility`]).
    pub shadows: bool,
}

impl Default for Toggles {
    /// Everything on.
    fn default() -> Self {
        Self::ALL_ON
    }
}

impl Toggles {
    /// Every light type and every term on.
    pub const ALL_ON: Self = Self {
        directional: true,
        point: true,
        spot: true,
        ambient: true,
        diffuse: true,
        specular: true,
        emissive: true,
        shadows: true,
    };

    /// Whether lights of `kind` contribute.
    pub fn light_kind_enabled(&self, kind: LightKind) -> bool {
        match kind {
            LightKind::Point => self.point,
            LightKind::Directional => self.directional,
            LightKind::Spot => self.spot,
        }
    }
}

/// Scene-wide lighting parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default, Reflect)]
#[reflect(Debug, Clone, PartialEq, Default)]
pub struct Lighting {
    /// `I_AL`, the global ambient light.
    pub global_ambient: Vec3,
    /// Back faces are lit with the normal reversed.
    pub two_sided: bool,
    /// Which light types and terms are on.
    pub toggles: Toggles,
    /// Local or infinite viewer. The shading functions take the [`Viewer`]
    /// itself; renderers build it from this and their camera.
    pub viewer: ViewerModel,
}

/// A point on a surface, as the fragment (or vertex) stage sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// World position.
    pub position: Vec3,
    /// Normal of the front face (need not be unit length; it is normalized).
    pub normal: Vec3,
    /// Whether the front face is the one seen.
    pub front_facing: bool,
}

/// What one light brings to a surface point, before the material's
/// reflectivities multiply it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LightContribution {
    /// Per-light ambient, scaled by attenuation and spot factor (multiplies `K_A`).
    pub ambient: Vec3,
    /// `(N.L) * I_L` (multiplies `K_D`).
    pub diffuse: Vec3,
    /// `(V.R)^n * I_L` or `(N.H)^n * I_L` (multiplies `K_S`).
    pub specular: Vec3,
}

/// The largest contribution of the lights a renderer may leave out in total,
/// in the working colour space, when the equation works on linear values:
/// half an output step after the sRGB encoding at its steepest (slope 12.92
/// near black), `1 / (2 * 255 * 12.92)`, so that no output byte moves by more
/// than 1. (Assumes reflectivities `K <= 1`.)
pub const LINEAR_CUTOFF: f32 = 1.0 / (2.0 * 255.0 * 12.92);

/// [`LINEAR_CUTOFF`] when the equation works on display values: half an
/// output step, `1 / 510`.
pub const DISPLAY_CUTOFF: f32 = 1.0 / 510.0;

/// The distance from a point or spot light beyond which all it can bring to a
/// surface point (ambient, diffuse and specular, with reflectivities <= 1 and
/// `N.L`, `V.R`, spot factor <= 1) stays below `threshold`: the largest `d`
/// with `M / (kc + kl d + kq d^2) >= threshold`, `M` the largest channel of
/// `ambient + diffuse + specular`. 0 for a light that brings nothing,
/// `f32::MAX` for one that never falls below (no attenuation). A renderer
/// that skips each of `n` lights beyond `cutoff_range(light, total / n)`
/// changes no colour by more than `total`.
pub fn cutoff_range(light: &Light, threshold: f32) -> f32 {
    let m = (light.ambient + light.diffuse + light.specular).max_element();
    if m <= 0.0 {
        return 0.0;
    }
    let d =
        distance_where_denominator_reaches(light.attenuation, m / threshold.max(f32::MIN_POSITIVE));
    if d.is_finite() { d } else { f32::MAX }
}

/// The distance `d >= 0` at which the attenuation denominator
/// `kc + kl d + kq d^2` (factors `attenuation`, each `>= 0`) reaches `target`:
/// 0 if it is there already at `d = 0`, `f32::INFINITY` if it never gets there
/// (`kl = kq = 0`).
pub fn distance_where_denominator_reaches(attenuation: Vec3, target: f32) -> f32 {
    let [kc, kl, kq] = attenuation.to_array();
    if kc >= target {
        0.0
    } else if kq > 0.0 {
        ((kl * kl + 4.0 * kq * (target - kc)).sqrt() - kl) / (2.0 * kq)
    } else if kl > 0.0 {
        (target - kc) / kl
    } else {
        f32::INFINITY
    }
}

/// `x^n` with the conventions of the equation: `x` is clamped at 0, and
/// `x^0 = 1` even for `x = 0` (WGSL's `pow(0, 0)` is undefined, so both sides
/// spell it out).
pub fn clamped_pow(x: f32, n: f32) -> f32 {
    if n == 0.0 {
        1.0
    } else if x <= 0.0 {
        0.0
    } else {
        x.powf(n)
    }
}

/// A mesh's vertex colour (linear RGBA) as the equation takes it: a NaN or
/// infinite component is 1, a negative one 0. The colour's RGB multiplies
/// `K_A` and `K_D` as a diffuse texel does (glTF's `baseColor × COLOR_0`),
/// its alpha the material's. The shader does the same.
pub fn usable_vertex_color(color: bevy::math::Vec4) -> bevy::math::Vec4 {
    bevy::math::Vec4::from_array(
        color
            .to_array()
            .map(|c| if c.is_finite() { c.max(0.0) } else { 1.0 }),
    )
}

/// `v / |v|`, or `fallback` when `|v| < MIN_DISTANCE` or `|v|` is not
/// finite (a NaN or infinite component). The shader does the same.
pub fn normalize_or(v: Vec3, fallback: Vec3) -> Vec3 {
    let length = v.length();
    if length < MIN_DISTANCE || !length.is_finite() {
        fallback
    } else {
        v / length
    }
}

/// The attenuation factor `1 / (kc + kl*d + kq*d^2)`, denominator floored at
/// [`MIN_ATTENUATION_DENOMINATOR`].
pub fn attenuation_factor(attenuation: Vec3, distance: f32) -> f32 {
    let denominator =
        attenuation.x + attenuation.y * distance + attenuation.z * distance * distance;
    1.0 / denominator.max(MIN_ATTENUATION_DENOMINATOR)
}

/// The window that fades a light with a smooth range out to 0 at `range`:
/// `(1 - (d / range)^4)^2`, clamped at 0 (the window of Karis, "Real Shading
/// in Unreal Engine 4", 2013, which Bevy's lights use too). 1 at the light,
/// 1 everywhere for an infinite range.
pub fn range_window(distance: f32, range: f32) -> f32 {
    let x = distance / range;
    let x2 = x * x;
    let w = (1.0 - x2 * x2).max(0.0);
    w * w
}

/// The cosine cut-off of a spot light of cut-off 180° (OpenGL's "not a
/// spot", `GL_SPOT_CUTOFF` 180): below every cosine, so the light reaches
/// every direction; its exponent is taken as 0 (OpenGL ignores it there), so
/// its spot factor is 1 everywhere.
pub const NOT_A_SPOT_COS_CUTOFF: f32 = -2.0;

/// Whether a spot cut-off angle (radians) is 180°, OpenGL's "not a spot":
/// within 1e-5 of π (180 degrees in radians, as `f32` rounds it).
pub fn is_not_a_spot(cutoff_angle: f32) -> bool {
    (cutoff_angle - core::f32::consts::PI).abs() <= 1e-5
}

/// The spot factor `(D . L')^e` for the unit direction `to_point` from the
/// light to the surface point: 0 outside the cut-off cone.
pub fn spot_factor(light: &Light, to_point: Vec3) -> f32 {
    let cos_angle = light.direction.dot(to_point);
    if cos_angle < light.spot_cos_cutoff {
        0.0
    } else {
        clamped_pow(cos_angle, light.spot_exponent)
    }
}

/// The specular factor `(V.R)^n` or `(N.H)^n` for unit `n`, `l`, `v`, where
/// `N.L > 0`.
pub fn specular_factor(model: SpecularModel, n: Vec3, l: Vec3, v: Vec3, shininess: f32) -> f32 {
    match model {
        SpecularModel::Phong => {
            let r = 2.0 * n.dot(l) * n - l;
            clamped_pow(v.dot(r), shininess)
        }
        SpecularModel::Blinn => {
            // L + V is zero only when the viewer is exactly opposite the light,
            // where N.L > 0 makes the highlight impossible anyway.
            let h = normalize_or(l + v, n);
            clamped_pow(n.dot(h), shininess)
        }
    }
}

/// How a light arrives at a point, its factors apart: what
/// [`light_arrival`] multiplies, and what [`explain`](explain::explain)
/// shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrival {
    /// `L`, the unit vector towards the light (zero on the light itself).
    pub l: Vec3,
    /// `d`, the distance to the light (infinite for a directional light).
    pub distance: f32,
    /// `1 / (kc + kl d + kq d^2)`, times the range window of a smooth
    /// range; 1 for a directional light; 0 beyond the range or on the light
    /// itself.
    pub attenuation: f32,
    /// `(D . L')^e` inside a spot's cone, 0 outside; 1 for other lights.
    pub spot: f32,
}

/// The factors of `light`'s arrival at the point `position`.
pub fn arrival(light: &Light, position: Vec3) -> Arrival {
    match light.kind {
        LightKind::Directional => Arrival {
            l: -light.direction,
            distance: f32::INFINITY,
            attenuation: 1.0,
            spot: 1.0,
        },
        LightKind::Point | LightKind::Spot => {
            let to_light = light.position - position;
            let distance = to_light.length();
            let on_light = distance < MIN_DISTANCE;
            let l = if on_light {
                Vec3::ZERO
            } else {
                to_light / distance
            };
            let mut attenuation = if on_light || distance > light.range {
                0.0
            } else {
                attenuation_factor(light.attenuation, distance)
            };
            if light.smooth_range {
                attenuation *= range_window(distance, light.range);
            }
            let spot = if light.kind == LightKind::Spot {
                spot_factor(light, -l)
            } else {
                1.0
            };
            Arrival {
                l,
                distance,
                attenuation,
                spot,
            }
        }
    }
}

/// How `light` arrives at the point `position`: the unit vector `L` towards
/// it and the factor its colours are scaled by there (attenuation, range
/// window and spot factor; 1 for a directional light). `None` where it
/// brings nothing: beyond its range, or on the point itself.
pub fn light_arrival(light: &Light, position: Vec3) -> Option<(Vec3, f32)> {
    let a = arrival(light, position);
    if light.kind != LightKind::Directional
        && (a.distance < MIN_DISTANCE || a.distance > light.range)
    {
        return None;
    }
    Some((a.l, a.attenuation * a.spot))
}

/// What `light` brings to the point `position` with unit normal `n`, seen
/// along the unit vector `v` (towards the viewer).
pub fn light_contribution(
    light: &Light,
    position: Vec3,
    n: Vec3,
    v: Vec3,
    shininess: f32,
    specular_model: SpecularModel,
) -> LightContribution {
    let Some((l, factor)) = light_arrival(light, position) else {
        return LightContribution::default();
    };
    let mut contribution = LightContribution {
        ambient: light.ambient * factor,
        ..Default::default()
    };
    let n_dot_l = n.dot(l);
    if n_dot_l > 0.0 {
        contribution.diffuse = light.diffuse * (n_dot_l * factor);
        contribution.specular =
            light.specular * (specular_factor(specular_model, n, l, v, shininess) * factor);
    }
    contribution
}

/// The shading normal at `point`: normalized, reversed on a back face when
/// two-sided lighting is on. A zero normal falls back to the view vector.
pub fn shading_normal(point: &SurfacePoint, v: Vec3, two_sided: bool) -> Vec3 {
    let n = normalize_or(point.normal, v);
    if two_sided && !point.front_facing {
        -n
    } else {
        n
    }
}

/// The illumination equation at `point`, seen from `eye`, clamped to `[0, 1]`.
///
/// `eye` is the viewer: a position (a `Vec3`, the local viewer) or a
/// [`Viewer`] (see [`ViewerModel`]).
///
/// `texel` multiplies `K_A` and `K_D` (pass `Vec3::ONE` for an untextured material).
pub fn shade(
    material: &SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
    texel: Vec3,
) -> Vec3 {
    shade_unclamped(material, lights, lighting, point, eye, texel).clamp(Vec3::ZERO, Vec3::ONE)
}

/// [`shade`] before the final clamp to `[0, 1]`.
pub fn shade_unclamped(
    material: &SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
    texel: Vec3,
) -> Vec3 {
    shade_terms(material, lights, lighting, point, eye).combine(Texels::diffuse(texel))
}

/// What a material's texture maps give at one point: each multiplies its
/// part of the equation (`Vec3::ONE` where there is no map).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Texels {
    /// The diffuse texture's colour: multiplies `K_A` and `K_D`.
    pub diffuse: Vec3,
    /// The emissive map's colour: multiplies `I_E`.
    pub emissive: Vec3,
    /// The specular map's colour: multiplies `K_S`.
    pub specular: Vec3,
    /// The occlusion map's factor, `1 + strength (texel.r - 1)` (glTF's
    /// `occlusionTexture`, three.js's `aoMap`; [`occlusion_factor`]): it
    /// scales the ambient terms only (`K_A I_AL` and the per-light
    /// ambients), not the direct light. 1: no map.
    pub occlusion: f32,
}

impl Texels {
    /// No maps: every texel 1.
    pub const NONE: Self = Self {
        diffuse: Vec3::ONE,
        emissive: Vec3::ONE,
        specular: Vec3::ONE,
        occlusion: 1.0,
    };

    /// A diffuse texel alone.
    pub fn diffuse(texel: Vec3) -> Self {
        Self {
            diffuse: texel,
            ..Self::NONE
        }
    }
}

impl Default for Texels {
    fn default() -> Self {
        Self::NONE
    }
}

/// The occlusion factor of an occlusion map's texel (its red channel) at
/// `strength`, as glTF defines it: `1 + strength (red - 1)`, clamped to
/// `[0, 1]` (a strength above 1 cannot make light). A strength that is not
/// finite counts as 1; a red that is not finite as 1 (no occlusion).
pub fn occlusion_factor(red: f32, strength: f32) -> f32 {
    let strength = if strength.is_finite() { strength } else { 1.0 };
    let red = if red.is_finite() { red } else { 1.0 };
    (1.0 + strength * (red - 1.0)).clamp(0.0, 1.0)
}

/// The equation's terms at a point, each multiplied by its reflectivity and
/// gated by its toggle, before any clamp, in the three parts the texture
/// maps multiply.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShadedTerms {
    /// `K_A (I_AL + sum of per-light ambients) + K_D sum (N.L) I_L`: what the
    /// diffuse texel multiplies.
    pub ambient_diffuse: Vec3,
    /// The ambient part of [`ambient_diffuse`](Self::ambient_diffuse) alone,
    /// `K_A (I_AL + sum of per-light ambients)`: what the occlusion factor
    /// scales.
    pub ambient: Vec3,
    /// `I_E`: what the emissive texel multiplies.
    pub emissive: Vec3,
    /// `K_S sum (V.R)^n I_L`: what the specular texel multiplies (OpenGL's
    /// separate specular colour).
    pub specular: Vec3,
}

impl ShadedTerms {
    /// `(ambient_diffuse + (occlusion - 1) ambient) * diffuse + emissive *
    /// emissive + specular * specular`, unclamped: the occlusion factor
    /// scales the ambient part, the diffuse texel both.
    pub fn combine(&self, texels: Texels) -> Vec3 {
        // Without occlusion the sum as it is (an infinite ambient part must
        // not become 0 * inf).
        let ambient_diffuse = if texels.occlusion == 1.0 {
            self.ambient_diffuse
        } else {
            self.ambient_diffuse + (texels.occlusion - 1.0) * self.ambient
        };
        ambient_diffuse * texels.diffuse
            + self.emissive * texels.emissive
            + self.specular * texels.specular
    }

    /// Each part clamped to `[0, 1]`, as Gouraud shading of a textured
    /// material without an occlusion map outputs them at a vertex (the
    /// ambient part is clamped on its own too, but only an occlusion map
    /// would use it: [`clamped_apart`](Self::clamped_apart)).
    pub fn clamped(&self) -> Self {
        let clamp = |c: Vec3| c.clamp(Vec3::ZERO, Vec3::ONE);
        Self {
            ambient_diffuse: clamp(self.ambient_diffuse),
            ambient: clamp(self.ambient),
            emissive: clamp(self.emissive),
            specular: clamp(self.specular),
        }
    }

    /// Each part clamped to `[0, 1]` with the ambient and the diffuse parts
    /// clamped apart, as Gouraud shading of a material with an occlusion
    /// map outputs them at a vertex (the map, per pixel, scales the ambient
    /// part alone).
    pub fn clamped_apart(&self) -> Self {
        let clamp = |c: Vec3| c.clamp(Vec3::ZERO, Vec3::ONE);
        let ambient = clamp(self.ambient);
        Self {
            ambient_diffuse: clamp(self.ambient_diffuse - self.ambient) + ambient,
            ambient,
            emissive: clamp(self.emissive),
            specular: clamp(self.specular),
        }
    }
}

/// [`shade`] with every texture map's texel at the point, clamped.
pub fn shade_mapped(
    material: &SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
    texels: Texels,
) -> Vec3 {
    shade_terms(material, lights, lighting, point, eye)
        .combine(texels)
        .clamp(Vec3::ZERO, Vec3::ONE)
}

/// The normal a tangent-space normal map gives, the mikktspace way (as
/// Bevy's `apply_normal_mapping`): with the interpolated normal `n` (not
/// renormalized first), tangent `tangent.xyz` and handedness `tangent.w`, and
/// the map's texel `texel` in `[0, 1]`,
/// `normalize(x T + y B + z N)` where `(x, y, z) = 2 texel - 1` and
/// `B = tangent.w (N x T)`. Falls back to `n` where that is zero or not
/// finite (e.g. no tangents).
pub fn mapped_normal(n: Vec3, tangent: bevy::math::Vec4, texel: Vec3) -> Vec3 {
    let t = tangent.truncate();
    let b = tangent.w * n.cross(t);
    let m = 2.0 * texel - Vec3::ONE;
    normalize_or(m.x * t + m.y * b + m.z * n, n)
}

/// The equation's terms at `point`, seen from `eye` (untextured: a texel
/// multiplies [`ShadedTerms::ambient_diffuse`] afterwards).
pub fn shade_terms(
    material: &SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
) -> ShadedTerms {
    let v = eye.into().view_vector(point.position, point.normal);
    let n = shading_normal(point, v, lighting.two_sided);
    let toggles = &lighting.toggles;

    let mut ambient = lighting.global_ambient;
    let mut diffuse = Vec3::ZERO;
    let mut specular = Vec3::ZERO;
    for light in lights
        .iter()
        .filter(|light| toggles.light_kind_enabled(light.kind))
    {
        let c = light_contribution(
            light,
            point.position,
            n,
            v,
            material.shininess,
            material.specular_model,
        );
        ambient += c.ambient;
        diffuse += c.diffuse;
        specular += c.specular;
    }

    let mut terms = ShadedTerms::default();
    if toggles.emissive {
        terms.emissive += material.emissive;
    }
    if toggles.ambient {
        terms.ambient = material.ambient * ambient;
        terms.ambient_diffuse += terms.ambient;
    }
    if toggles.diffuse {
        terms.ambient_diffuse += material.diffuse * diffuse;
    }
    if toggles.specular {
        terms.specular += material.specular * specular;
    }
    terms
}

/// The 8-bit value written for a channel intensity `i` (already clamped to
/// `[0, 1]`) on an sRGB target: `round(255 * i)` when the equation works on
/// display values, `round(255 * srgb(i))` when it works on linear values.
pub fn output_byte(i: f32, display_space: bool) -> u8 {
    let encoded = if display_space {
        i
    } else {
        Srgba::gamma_function_inverse(i)
    };
    (encoded.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// A triangle vertex as Gouraud and flat shading see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleVertex {
    /// World position.
    pub position: Vec3,
    /// Vertex normal (need not be unit length).
    pub normal: Vec3,
    /// Position on screen, in pixels.
    pub screen: Vec2,
}

/// Gouraud shading, step one: the equation at each vertex with its own normal
/// (clamped, as the vertex stage computes it).
pub fn gouraud_vertex_colors(
    material: &SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    vertices: &[TriangleVertex; 3],
    eye: impl Into<Viewer>,
    front_facing: bool,
) -> [Vec3; 3] {
    let eye: Viewer = eye.into();
    vertices.map(|v| {
        let point = SurfacePoint {
            position: v.position,
            normal: v.normal,
            front_facing,
        };
        shade(material, lights, lighting, &point, eye, Vec3::ONE)
    })
}

/// The face normal of a counter-clockwise triangle, `(p1 - p0) x (p2 - p0)`
/// normalized (zero for a degenerate triangle).
pub fn face_normal(vertices: &[TriangleVertex; 3]) -> Vec3 {
    let [a, b, c] = vertices.map(|v| v.position);
    normalize_or((b - a).cross(c - a), Vec3::ZERO)
}

/// Gouraud shading of a textured material, step one: at each vertex the
/// three parts of the equation ([`ShadedTerms`]), each clamped to `[0, 1]`
/// (the vertex stage clamps what it outputs, as OpenGL clamps the vertex
/// colour). Step two, per pixel: the parts interpolated, each multiplied by
/// its map's texel, the sum clamped ([`gouraud_textured_color`]).
pub fn gouraud_textured_vertex_terms(
    material: &SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    vertices: &[TriangleVertex; 3],
    eye: impl Into<Viewer>,
    front_facing: bool,
) -> [ShadedTerms; 3] {
    let eye: Viewer = eye.into();
    vertices.map(|v| {
        let point = SurfacePoint {
            position: v.position,
            normal: v.normal,
            front_facing,
        };
        shade_terms(material, lights, lighting, &point, eye).clamped()
    })
}

/// Gouraud shading of a textured material, step two: the interpolated parts
/// (as [`gouraud_textured_vertex_terms`] gives them at the vertices) and the
/// texels at a pixel, `clamp(ambient_diffuse * diffuse + emissive * emissive
/// + specular * specular)`.
pub fn gouraud_textured_color(interpolated: ShadedTerms, texels: Texels) -> Vec3 {
    interpolated.combine(texels).clamp(Vec3::ZERO, Vec3::ONE)
}

/// Flat shading: the equation once for the face, with the face normal, at
/// the first (provoking) vertex, as the shader does; `texels` are the maps'
/// at the pixel ([`Texels::NONE`] untextured).
pub fn flat_color(
    material: &SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    vertices: &[TriangleVertex; 3],
    eye: impl Into<Viewer>,
    front_facing: bool,
    texels: Texels,
) -> Vec3 {
    let point = SurfacePoint {
        position: vertices[0].position,
        normal: face_normal(vertices),
        front_facing,
    };
    shade_mapped(material, lights, lighting, &point, eye, texels)
}

/// The course's scan-line interpolation of the per-vertex `values` at the
/// pixel `p` of the triangle `screen`, or `None` outside it.
///
/// With vertex 2 the one shared by the two edges the scan line `y = p.y`
/// crosses, and 1 and 3 the others:
///
/// ```text
/// I4 = (y4-y2)/(y1-y2) I1 + (y1-y4)/(y1-y2) I2      (on edge 1-2)
/// I5 = (y5-y2)/(y3-y2) I3 + (y3-y5)/(y3-y2) I2      (on edge 3-2)
/// Ip = (x5-xp)/(x5-x4) I4 + (xp-x4)/(x5-x4) I5
/// ```
///
/// This is linear interpolation in screen space (WGSL's `@interpolate(linear)`).
pub fn scanline_interpolate(screen: [Vec2; 3], values: [Vec3; 3], p: Vec2) -> Option<Vec3> {
    let y = p.y;
    // Vertex 2: its two edges both cross the scan line. Prefer a vertex off the
    // scan line (one through a vertex also crosses the opposite edge); only an
    // apex exactly on it is its own vertex 2.
    let crosses = |k: usize, strict: bool| {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let yk = screen[k].y;
        screen[i].y != yk
            && screen[j].y != yk
            && (!strict || yk != y)
            && (screen[i].y - y) * (yk - y) <= 0.0
            && (screen[j].y - y) * (yk - y) <= 0.0
    };
    let k = (0..3)
        .find(|&k| crosses(k, true))
        .or_else(|| (0..3).find(|&k| crosses(k, false)))?;
    let (i1, i3) = ((k + 1) % 3, (k + 2) % 3);
    let (v1, v2, v3) = (screen[i1], screen[k], screen[i3]);
    let (c1, c2, c3) = (values[i1], values[k], values[i3]);

    let w4 = (y - v2.y) / (v1.y - v2.y);
    let x4 = w4 * v1.x + (1.0 - w4) * v2.x;
    let i4 = w4 * c1 + (v1.y - y) / (v1.y - v2.y) * c2;
    let w5 = (y - v2.y) / (v3.y - v2.y);
    let x5 = w5 * v3.x + (1.0 - w5) * v2.x;
    let i5 = w5 * c3 + (v3.y - y) / (v3.y - v2.y) * c2;

    let span = x5 - x4;
    let tolerance = 1.0e-4 * (1.0 + span.abs());
    if (p.x - x4) * (p.x - x5) > tolerance {
        return None;
    }
    if span.abs() < 1.0e-6 {
        return Some(i4);
    }
    Some((x5 - p.x) / span * i4 + (p.x - x4) / span * i5)
}

/// The barycentric weights of `p` in the screen triangle, or `None` when the
/// triangle is degenerate.
pub fn screen_barycentric(screen: [Vec2; 3], p: Vec2) -> Option<Vec3> {
    let [a, b, c] = screen;
    let area = (b - a).perp_dot(c - a);
    if area.abs() < 1.0e-12 {
        return None;
    }
    let wa = (b - p).perp_dot(c - p) / area;
    let wb = (c - p).perp_dot(a - p) / area;
    Some(Vec3::new(wa, wb, 1.0 - wa - wb))
}
