#define_import_path bevy_phong::lighting

// The equation for one light, term for term as in `src/reference.rs`.

#import bevy_phong::types::{
    PhongLight, KIND_DIRECTIONAL, KIND_SPOT, min_distance, min_attenuation_denominator,
}

struct LightContribution {
    // Per-light ambient, scaled by attenuation and spot factor (times K_A).
    ambient: vec3<f32>,
    // (N.L) I_L (times K_D).
    diffuse: vec3<f32>,
    // (V.R)^n I_L or (N.H)^n I_L (times K_S).
    specular: vec3<f32>,
}

// x^n with x clamped at 0 and x^0 = 1 (WGSL's pow(0, 0) is undefined).
fn clamped_pow(x: f32, n: f32) -> f32 {
    if n == 0.0 {
        return 1.0;
    }
    if x <= 0.0 {
        return 0.0;
    }
    return pow(x, n);
}

// An f32's exponent bits: all set in an infinity or a NaN.
const EXPONENT_BITS: u32 = 0x7f800000u;

// Whether `x` is infinite or NaN, from its bits: a shader compiler may
// assume comparisons with NaN never happen, and a comparison with the
// literal f32::MAX does not reach a browser (naga writes it back as a
// decimal beyond f32 that Chromium's WGSL compiler refuses).
fn is_non_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & EXPONENT_BITS) == EXPONENT_BITS;
}

// `is_non_finite` per component.
fn non_finite_components(v: vec4<f32>) -> vec4<bool> {
    return (bitcast<vec4<u32>>(v) & vec4(EXPONENT_BITS)) == vec4(EXPONENT_BITS);
}

// v / |v|, or `fallback` when |v| is below the minimum distance or not finite,
// as `reference::normalize_or`.
fn normalize_or(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let len = length(v);
    if len < min_distance() || is_non_finite(len) {
        return fallback;
    }
    return v / len;
}

fn attenuation_factor(light: PhongLight, distance: f32) -> f32 {
    let denominator = light.constant + light.linear * distance + light.quadratic * distance * distance;
    return 1.0 / max(denominator, min_attenuation_denominator());
}

// (1 - x^4)^2 clamped at 0 for x = d / range, as `reference::range_window`.
fn range_window(x: f32) -> f32 {
    let x2 = x * x;
    let w = max(1.0 - x2 * x2, 0.0);
    return w * w;
}

// (D . L')^e inside the cut-off cone, 0 outside; `to_point` is L'.
fn spot_factor(light: PhongLight, to_point: vec3<f32>) -> f32 {
    let cos_angle = dot(light.direction, to_point);
    if cos_angle < light.spot_cos_cutoff {
        return 0.0;
    }
    return clamped_pow(cos_angle, light.spot_exponent);
}

// (V.R)^n (Phong, the default) or (N.H)^n (Blinn), for N.L > 0.
fn specular_factor(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, shininess: f32) -> f32 {
#ifdef PHONG_SPECULAR_BLINN
    let h = normalize_or(l + v, n);
    return clamped_pow(dot(n, h), shininess);
#else
    let r = 2.0 * dot(n, l) * n - l;
    return clamped_pow(dot(v, r), shininess);
#endif
}

// How a light arrives at a point (`reference::light_arrival`): the unit
// vector L towards it and the factor its colours are scaled by there
// (attenuation, range window, spot factor); `reaches` is false where it
// brings nothing. One function per kind, so that a loop over one kind of
// light runs only its own arithmetic (a software rasterizer runs both sides
// of every branch); `light_arrival` chooses by the light's kind.
struct Arrival {
    l: vec3<f32>,
    factor: f32,
    reaches: bool,
}

// A directional light: from -D, unattenuated, everywhere.
fn directional_arrival(light: PhongLight) -> Arrival {
    var out: Arrival;
    out.l = -light.direction;
    out.factor = 1.0;
    out.reaches = true;
    return out;
}

// A point light: attenuated with the distance, within its range, faded by
// its range window.
fn point_arrival(light: PhongLight, position: vec3<f32>) -> Arrival {
    var out: Arrival;
    out.l = vec3(0.0);
    out.factor = 0.0;
    out.reaches = false;
    let to_light = light.position - position;
    // Beyond its reach (most of a grid cell's lights, for most points),
    // told from the squared distance, before any square root.
    let distance_squared = dot(to_light, to_light);
    if distance_squared > light.range * light.range {
        return out;
    }
    let distance = sqrt(distance_squared);
    // Nothing there, or less than its share of the cut-off.
    if distance < min_distance() || distance > light.range {
        return out;
    }
    out.l = to_light / distance;
    var factor = attenuation_factor(light, distance);
    if light.window_inverse_range > 0.0 {
        factor *= range_window(distance * light.window_inverse_range);
    }
    out.factor = factor;
    out.reaches = true;
    return out;
}

// A spot light: a point light times the spot factor.
fn spot_arrival(light: PhongLight, position: vec3<f32>) -> Arrival {
    var out = point_arrival(light, position);
    if out.reaches {
        out.factor *= spot_factor(light, -out.l);
    }
    return out;
}

fn light_arrival(light: PhongLight, position: vec3<f32>) -> Arrival {
    if light.kind == KIND_DIRECTIONAL {
        return directional_arrival(light);
    }
    if light.kind == KIND_SPOT {
        return spot_arrival(light, position);
    }
    return point_arrival(light, position);
}

// What a light that arrives as `arrival` brings with the unit normal `n`
// and view vector `v`.
fn light_contribution(
    light: PhongLight,
    arrival: Arrival,
    n: vec3<f32>,
    v: vec3<f32>,
    shininess: f32,
) -> LightContribution {
    var out: LightContribution;
    out.ambient = vec3(0.0);
    out.diffuse = vec3(0.0);
    out.specular = vec3(0.0);
    if !arrival.reaches {
        return out;
    }
    let l = arrival.l;
    let factor = arrival.factor;

    out.ambient = light.ambient * factor;
    let n_dot_l = dot(n, l);
    if n_dot_l > 0.0 {
        out.diffuse = light.diffuse * (n_dot_l * factor);
        out.specular = light.specular * (specular_factor(n, l, v, shininess) * factor);
    }
    return out;
}

// The sRGB transfer function (IEC 61966-2-1), as the CPU's
// (`bevy_color`'s `Srgba::gamma_function_inverse`).
fn linear_to_srgb(linear: vec3<f32>) -> vec3<f32> {
    let low = linear * 12.92;
    let high = 1.055 * pow(max(linear, vec3(0.0)), vec3(1.0 / 2.4)) - 0.055;
    return select(high, low, linear <= vec3(0.0031308));
}

// The inverse sRGB transfer function, as the CPU's (`Srgba::gamma_function`).
fn srgb_to_linear(encoded: vec3<f32>) -> vec3<f32> {
    let low = encoded / 12.92;
    let high = pow((max(encoded, vec3(0.0)) + 0.055) / 1.055, vec3(2.4));
    return select(high, low, encoded <= vec3(0.04045));
}
