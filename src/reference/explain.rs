//! The equation at one surface point, term by term: every quantity of the
//! lecture's formula with its value, for a trace or a probe that shows a
//! student why a pixel has its colour. It is computed with the same
//! functions as [`shade`], and its colour is `shade`'s.

use core::fmt;

use bevy::math::Vec3;

use super::{
    Light, LightKind, Lighting, SpecularModel, SurfaceMaterial, SurfacePoint, Viewer, arrival,
    light_contribution, normalize_or, shade, shading_normal, specular_factor,
    visibility::shadowed_lights,
};

/// One light's share of the equation at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightTerms {
    /// Point, directional or spot.
    pub kind: LightKind,
    /// `L`, the unit vector towards the light (zero where it is undefined).
    pub l: Vec3,
    /// `d`, the distance to the light (infinite for a directional light).
    pub distance: f32,
    /// `1 / (kc + kl d + kq d^2)` (times the range window of a smooth range),
    /// 1 for a directional light, 0 beyond the range.
    pub attenuation: f32,
    /// `(D . L')^e` inside the cone, 0 outside; 1 for other lights.
    pub spot: f32,
    /// `N . L`, not clamped.
    pub n_dot_l: f32,
    /// `R = 2 (N.L) N - L` (Phong) or `H = normalize(L + V)` (Blinn).
    pub reflection: Vec3,
    /// `(V . R)^n` or `(N . H)^n` where `N . L > 0`, else 0.
    pub specular_factor: f32,
    /// `S`, the light's visibility at the point (`SPEC.md` §7): 1 where it
    /// casts no shadow, the shadow toggle is off or no shadow is looked up.
    pub visibility: f32,
    /// `K_A * ambient_i * attenuation * spot` (before the toggle; `S` does
    /// not scale it).
    pub ambient: Vec3,
    /// `S K_D (N.L) I_L * attenuation * spot`.
    pub diffuse: Vec3,
    /// `S K_S (V.R)^n I_L * attenuation * spot`.
    pub specular: Vec3,
}

/// The whole equation at a point.
#[derive(Debug, Clone, PartialEq)]
pub struct Explanation {
    /// The surface point.
    pub position: Vec3,
    /// `N`, the unit shading normal (reversed on a back face under two-sided
    /// lighting).
    pub n: Vec3,
    /// `V`, the unit vector towards the viewer.
    pub v: Vec3,
    /// Phong or Blinn.
    pub specular_model: SpecularModel,
    /// `n`.
    pub shininess: f32,
    /// Each light that is on, in order.
    pub lights: Vec<LightTerms>,
    /// `I_E` (0 when the emissive term is off).
    pub emissive: Vec3,
    /// `K_A I_AL` (0 when the ambient term is off).
    pub global_ambient: Vec3,
    /// The sum of the lights' ambient terms (0 when off).
    pub ambient: Vec3,
    /// The sum of the diffuse terms (0 when off).
    pub diffuse: Vec3,
    /// The sum of the specular terms (0 when off).
    pub specular: Vec3,
    /// The texel that multiplied `K_A` and `K_D`.
    pub texel: Vec3,
    /// The colour, clamped to `[0, 1]`: [`shade`]'s.
    pub color: Vec3,
}

/// The equation at `point` seen from `eye`, term by term (`texel` multiplies
/// `K_A` and `K_D`), with no shadow: every `S` is 1.
pub fn explain(
    material: &SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
    texel: Vec3,
) -> Explanation {
    explain_shadowed(material, lights, lighting, point, eye, texel, |_, _| 1.0)
}

/// [`explain`] where each shadow-casting light (with the shadow toggle on)
/// has the visibility `visibility(i, light)` at the point: its `S` is shown,
/// and scales its diffuse and specular terms, as in the colour
/// ([`shadowed_lights`]), so that the terms add up to it.
pub fn explain_shadowed(
    material: &SurfaceMaterial,
    lights: &[Light],
    lighting: &Lighting,
    point: &SurfacePoint,
    eye: impl Into<Viewer>,
    texel: Vec3,
    mut visibility: impl FnMut(usize, &Light) -> f32,
) -> Explanation {
    let eye: Viewer = eye.into();
    let v = eye.view_vector(point.position, point.normal);
    let n = shading_normal(point, v, lighting.two_sided);
    let toggles = &lighting.toggles;
    let (ka, kd) = (material.ambient * texel, material.diffuse * texel);
    // Each light's S, and the lights with their direct terms scaled by it.
    let mut seen = vec![1.0; lights.len()];
    let mut shadowed = Vec::new();
    shadowed_lights(
        lights,
        toggles,
        |i, light| {
            seen[i] = visibility(i, light);
            seen[i]
        },
        &mut shadowed,
    );
    let mut terms = Vec::new();
    for (light, &s) in shadowed
        .iter()
        .zip(&seen)
        .filter(|(light, _)| toggles.light_kind_enabled(light.kind))
    {
        let c = light_contribution(
            light,
            point.position,
            n,
            v,
            material.shininess,
            material.specular_model,
        );
        // The factors `light_contribution` multiplies, shown apart.
        let arrival = arrival(light, point.position);
        let l = arrival.l;
        let n_dot_l = n.dot(l);
        let reflection = match material.specular_model {
            SpecularModel::Phong => 2.0 * n_dot_l * n - l,
            SpecularModel::Blinn => normalize_or(l + v, n),
        };
        let specular_factor = if n_dot_l > 0.0 {
            specular_factor(material.specular_model, n, l, v, material.shininess)
        } else {
            0.0
        };
        terms.push(LightTerms {
            kind: light.kind,
            l,
            distance: arrival.distance,
            attenuation: arrival.attenuation,
            spot: arrival.spot,
            n_dot_l,
            reflection,
            specular_factor,
            visibility: s,
            ambient: ka * c.ambient,
            diffuse: kd * c.diffuse,
            specular: material.specular * c.specular,
        });
    }
    let sum = |f: fn(&LightTerms) -> Vec3| terms.iter().map(f).fold(Vec3::ZERO, |a, b| a + b);
    let on = |on: bool, value: Vec3| if on { value } else { Vec3::ZERO };
    Explanation {
        position: point.position,
        n,
        v,
        specular_model: material.specular_model,
        shininess: material.shininess,
        emissive: on(toggles.emissive, material.emissive),
        global_ambient: on(toggles.ambient, ka * lighting.global_ambient),
        ambient: on(toggles.ambient, sum(|t| t.ambient)),
        diffuse: on(toggles.diffuse, sum(|t| t.diffuse)),
        specular: on(toggles.specular, sum(|t| t.specular)),
        texel,
        color: shade(material, &shadowed, lighting, point, eye, texel),
        lights: terms,
    }
}

/// A vector displayed as `(r, g, b)` with three decimals, as the traces
/// print colours and directions.
pub struct Rgb(pub Vec3);

impl fmt::Display for Rgb {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({:.3}, {:.3}, {:.3})", self.0.x, self.0.y, self.0.z)
    }
}

impl fmt::Display for Explanation {
    /// The lecture's equation with this point's numbers in it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (r, dot) = match self.specular_model {
            SpecularModel::Phong => ("R", "V.R"),
            SpecularModel::Blinn => ("H", "N.H"),
        };
        writeln!(
            f,
            "point {}  N = {}  V = {}",
            Rgb(self.position),
            Rgb(self.n),
            Rgb(self.v)
        )?;
        for (i, t) in self.lights.iter().enumerate() {
            writeln!(
                f,
                "light {i} ({:?}): L = {}  d = {:.3}  att = {:.4}  spot = {:.4}  N.L = {:.4}  {r} = {}  ({dot})^{} = {:.4}  S = {:.3}",
                t.kind,
                Rgb(t.l),
                t.distance,
                t.attenuation,
                t.spot,
                t.n_dot_l,
                Rgb(t.reflection),
                self.shininess,
                t.specular_factor,
                t.visibility,
            )?;
            writeln!(
                f,
                "    ambient {}  diffuse S K_D (N.L) I_L = {}  specular S K_S ({dot})^n I_L = {}",
                Rgb(t.ambient),
                Rgb(t.diffuse),
                Rgb(t.specular)
            )?;
        }
        writeln!(
            f,
            "I = I_E + K_A I_AL + sum(ambient) + sum(S K_D (N.L) I_L) + sum(S K_S ({dot})^n I_L)"
        )?;
        write!(
            f,
            "  = {} + {} + {} + {} + {} = {} (clamped)",
            Rgb(self.emissive),
            Rgb(self.global_ambient),
            Rgb(self.ambient),
            Rgb(self.diffuse),
            Rgb(self.specular),
            Rgb(self.color)
        )
    }
}
