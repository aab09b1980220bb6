//! The other way round: Bevy's `StandardMaterial` and lights that show, as
//! near as Bevy's physically based model allows, what a [`PhongMaterial`]
//! under Phong lights shows; for putting the two renderers side by side
//! under the same lights (the room's key `C`). Each function inverts the
//! conversion this crate makes in the other direction: the lights'
//! of [`bevy_lights`](super::bevy_lights), the material's of
//! [`gltf`](super::gltf).
//!
//! | Bevy | from Phong |
//! |---|---|
//! | `PointLight::intensity` (lumens) | `4π × π × I0 / E` (`E` the camera's exposure) |
//! | `SpotLight::outer_angle`, `inner_angle` | `cutoff_angle`; the inner cone whose falloff [`spot_exponent_for_cones`] fits closest to `exponent` |
//! | `DirectionalLight::illuminance` (lux) | `π × I0 / E` |
//! | `range` | `range`, or where `I0 / d²` falls to 1/255 (Bevy's lights need one) |
//! | light `color` | the light's diffuse colour (its specular and ambient colours have no counterpart) |
//! | ambient `color`, `brightness` | `I_AL`, `1 / E` |
//! | `base_color` | `K_D` (alpha kept), `base_color_texture` the diffuse texture (each value sanitized as the shader's) |
//! | `perceptual_roughness` | `(2 / (n' + 2))^¼`, Beckmann's roughness whose lobe is Blinn-Phong's of exponent `n'`: `n' = n` for Blinn's `(N·H)^n`, `4n` for Phong's `(V·R)^n` (about `(N·H)^4n`) |
//! | `reflectance`, `specular_tint` | `F0 = K_S × 8 / (n' + 8)`: `reflectance = √(max F0 / 0.16)` (at most 1), the tint `√(F0 / max F0)` (Bevy's `F0 = 0.16 (tint × reflectance)²`) |
//! | `emissive` | `I_E`, with `emissive_exposure_weight` 0 (not scaled by the exposure) |
//! | `metallic`, `perceptual_roughness`, `metallic_roughness_texture`, `base_color` | with a [`PhongMetallicRoughness`](crate::PhongMetallicRoughness): its factors and texture as they are (the glTF file's); `reflectance` and `specular_tint` from its dielectric `F0` as above |
//! | `occlusion_texture`, `occlusion_channel` | the occlusion map and its UV set (Bevy's PBR scales its ambient light by the map's red at strength 1: `occlusion_strength` has no counterpart) |
//!
//! What cannot be the same: Bevy's inverse-square falloff replaces
//! `1 / (kc + kl d + kq d²)`, its spot falloff lies between two cones
//! (only some exponents have a match: the nearest is taken), its specular
//! term is GGX with Fresnel, `K_A` and the lights' own ambient colours have
//! no counterpart (Bevy's ambient light reflects off the diffuse colour),
//! a dielectric's `F0` is at most 0.16.

use bevy::{
    light::{DirectionalLight, PointLight, SpotLight},
    pbr::StandardMaterial,
    platform::collections::HashMap,
    prelude::*,
    render::render_resource::Face,
};

use super::gltf::spot_exponent_for_cones;
use crate::{
    light::{DEFAULT_SPOT_EXPONENT, PhongDirectionalLight, PhongPointLight, PhongSpotLight},
    material::PhongMaterial,
    reference::{SpecularModel, sanitize::Sanitizer},
    settings::{PhongColorSpace, PhongGlobalLighting},
};

const PI: f32 = core::f32::consts::PI;

/// A point or spot light's range for Bevy when the Phong light has none:
/// where `I0 / d²` falls to 1/255, at least 1.
fn range_or_reach(range: Option<f32>, intensity: f32) -> f32 {
    match range {
        Some(r) if r.is_finite() && r > 0.0 => r,
        _ => (255.0 * intensity).sqrt().max(1.0),
    }
}

/// Lumens of a Bevy point or spot light that lights a surface as a Phong
/// light of intensity `i0` does at distance 1 under exposure `exposure`.
fn lumens(i0: f32, exposure: f32) -> f32 {
    4.0 * PI * PI * i0 / exposure.max(f32::MIN_POSITIVE)
}

/// A light's diffuse colour and intensity as the shader takes them (bad
/// values become the documented fallbacks of [`crate::reference::sanitize`]).
fn diffuse_and_intensity(color: Color, diffuse: Option<Color>, intensity: f32) -> (Color, f32) {
    let mut s = Sanitizer::new();
    let c = diffuse.unwrap_or(color).to_linear();
    let c = s.color("diffuse", Vec3::new(c.red, c.green, c.blue));
    let i0 = s.non_negative("intensity", intensity, 0.0);
    (Color::linear_rgb(c.x, c.y, c.z), i0)
}

/// Bevy's point light for `light` under `exposure` (see the module docs).
pub fn bevy_point_light(light: &PhongPointLight, exposure: f32) -> PointLight {
    let (color, i0) = diffuse_and_intensity(light.color, light.diffuse_color, light.intensity);
    PointLight {
        color,
        intensity: lumens(i0, exposure),
        range: range_or_reach(light.range, i0),
        radius: 0.0,
        ..default()
    }
}

/// The inner cone angle whose falloff [`spot_exponent_for_cones`] fits
/// closest to `exponent` inside the outer cone `outer`: searched over 256
/// angles from 0 to `outer` (the fit has no closed-form inverse, and only a
/// band of exponents has a match). The inner cone at the outer one, a hard
/// edge, counts as exponent 1 (the fit's value there): the nearest for the
/// small exponents below the band, whose `(cos θ)^e` hardly falls inside
/// the cone.
pub fn inner_angle_for_exponent(exponent: f32, outer: f32) -> f32 {
    const STEPS: u32 = 256;
    let miss = |inner: f32| (spot_exponent_for_cones(inner, outer) - exponent).abs();
    (0..=STEPS)
        .map(|k| outer * k as f32 / STEPS as f32)
        .min_by(|a, b| miss(*a).total_cmp(&miss(*b)))
        .unwrap_or(0.0)
}

/// Bevy's spot light for `light` under `exposure` (see the module docs).
pub fn bevy_spot_light(light: &PhongSpotLight, exposure: f32) -> SpotLight {
    let (color, i0) = diffuse_and_intensity(light.color, light.diffuse_color, light.intensity);
    let mut s = Sanitizer::new();
    // Bevy's spot needs `outer_angle < π/2` (it clamps, with a warning); a
    // spot of 180° is a point light ([`swap_to_standard`] spawns one).
    let outer = s
        .spot_cos_cutoff("cutoff_angle", light.cutoff_angle)
        .max(0.0)
        .acos()
        .min(core::f32::consts::FRAC_PI_2 - 1e-4);
    let exponent = s.non_negative("exponent", light.exponent, DEFAULT_SPOT_EXPONENT);
    SpotLight {
        color,
        intensity: lumens(i0, exposure),
        range: range_or_reach(light.range, i0),
        radius: 0.0,
        outer_angle: outer,
        inner_angle: inner_angle_for_exponent(exponent, outer),
        ..default()
    }
}

/// Bevy's directional light for `light` under `exposure`.
pub fn bevy_directional_light(light: &PhongDirectionalLight, exposure: f32) -> DirectionalLight {
    let (color, i0) = diffuse_and_intensity(light.color, light.diffuse_color, light.intensity);
    DirectionalLight {
        color,
        illuminance: PI * i0 / exposure.max(f32::MIN_POSITIVE),
        ..default()
    }
}

/// Bevy's ambient light (`color`, `brightness`) for the global ambient light
/// `ambient` (`I_AL`) under `exposure`.
pub fn bevy_ambient(ambient: Color, exposure: f32) -> (Color, f32) {
    (ambient, 1.0 / exposure.max(f32::MIN_POSITIVE))
}

/// The `StandardMaterial` nearest to `m` (see the module docs); its maps
/// are shared.
pub fn standard_material_like(m: &PhongMaterial) -> StandardMaterial {
    // The values as the shader sees them: finite, in range (NaN and the like
    // take their documented fallbacks), linear.
    let r = m.to_reference(PhongColorSpace::Linear, &mut Sanitizer::new());
    // The mapping is Blinn-Phong's: Phong's (V.R)^n is about (N.H)^(4n).
    let n = match m.specular_model {
        SpecularModel::Blinn => r.shininess,
        SpecularModel::Phong => 4.0 * r.shininess,
    };
    let f0 = r.specular * 8.0 / (n + 8.0);
    let f0_max = f0.max_element();
    // Bevy's F0 is 0.16 (tint × reflectance)² per channel: the tint is the
    // square root of each channel's share.
    let tint = if f0_max > 0.0 {
        (f0 / f0_max).map(f32::sqrt)
    } else {
        Vec3::ONE
    };
    let mut standard = StandardMaterial {
        base_color: Color::linear_rgba(r.diffuse.x, r.diffuse.y, r.diffuse.z, m.alpha()),
        base_color_texture: m.diffuse_texture.clone(),
        perceptual_roughness: (2.0 / (n + 2.0)).powf(0.25).clamp(0.089, 1.0),
        metallic: 0.0,
        reflectance: (f0_max / 0.16).sqrt().min(1.0),
        specular_tint: Color::linear_rgb(tint.x, tint.y, tint.z),
        // With an exposure weight of 0, Bevy adds the emission as it is.
        emissive: LinearRgba::rgb(r.emissive.x, r.emissive.y, r.emissive.z),
        emissive_exposure_weight: 0.0,
        emissive_texture: m.emissive_texture.clone(),
        normal_map_texture: m.normal_map.clone(),
        // Bevy's PBR scales its ambient (indirect) light by the map's red
        // channel, at strength 1 only.
        occlusion_texture: m.occlusion_texture.clone(),
        occlusion_channel: m.occlusion_channel.clone(),
        double_sided: m.double_sided,
        cull_mode: (!m.double_sided).then_some(Face::Back),
        alpha_mode: Material::alpha_mode(m),
        uv_transform: m.sanitized_uv_transform(&mut crate::reference::sanitize::Sanitizer::new()),
        ..default()
    };
    // A metallic-roughness material: the parameters it was made from, as
    // they are, its texture Bevy's.
    if let Some(mr) = &m.metallic_roughness {
        let p = mr.to_reference(&mut Sanitizer::new());
        let f0 = p.dielectric_reflectance;
        let f0_max = f0.max_element();
        let tint = if f0_max > 0.0 {
            (f0 / f0_max).map(f32::sqrt)
        } else {
            Vec3::ONE
        };
        let b = p.base_color;
        standard.base_color = Color::linear_rgba(b.x, b.y, b.z, m.alpha());
        standard.metallic = p.metallic;
        standard.perceptual_roughness = p.roughness;
        standard.metallic_roughness_texture = Some(mr.texture.clone());
        standard.reflectance = (f0_max / 0.16).sqrt().min(1.0);
        standard.specular_tint = Color::linear_rgb(tint.x, tint.y, tint.z);
    }
    standard
}

/// Swaps the world's Phong picture for Bevy's physically based one, for
/// drawing the same scene both ways (`render --renderer standard`): each
/// `PhongMaterial` of a mesh for the `StandardMaterial` nearest to it
/// ([`standard_material_like`]: for a glTF material with a
/// metallic-roughness texture, the file's own parameters), each Phong light
/// joined by a Bevy light that lights as it does, where it is (the Phong
/// light and its shadow stand-in stay: the `StandardMaterial`s ignore
/// them), the global ambient light as Bevy's `AmbientLight` on `camera`,
/// all under `camera`'s exposure. What differs by design: Bevy's GGX
/// specular with Fresnel, its inverse-square falloff (no `kc`, `kl`, `kq`),
/// its spot cones, no `K_A` or per-light ambient colours (see the module
/// docs).
pub fn swap_to_standard(world: &mut World, camera: Entity) {
    let exposure = world
        .get::<bevy::camera::Exposure>(camera)
        .copied()
        .unwrap_or_default()
        .exposure();
    let drawn: Vec<(Entity, Handle<PhongMaterial>)> = world
        .query::<(Entity, &MeshMaterial3d<PhongMaterial>)>()
        .iter(world)
        .map(|(e, m)| (e, m.0.clone()))
        .collect();
    // One StandardMaterial per PhongMaterial, shared as the Phong one was.
    let mut converted: HashMap<AssetId<PhongMaterial>, Handle<StandardMaterial>> =
        HashMap::default();
    for (entity, handle) in drawn {
        let standard = match converted.get(&handle.id()) {
            Some(standard) => standard.clone(),
            None => {
                let Some(phong) = world.resource::<Assets<PhongMaterial>>().get(&handle) else {
                    continue;
                };
                let standard = standard_material_like(phong);
                let standard = world
                    .resource_mut::<Assets<StandardMaterial>>()
                    .add(standard);
                converted.insert(handle.id(), standard.clone());
                standard
            }
        };
        world
            .entity_mut(entity)
            .remove::<MeshMaterial3d<PhongMaterial>>()
            .insert(MeshMaterial3d(standard));
    }
    // Each Phong light's Bevy light, where the Phong light is (its own
    // entity keeps the Phong light and its shadow stand-in).
    spawn_bevy_lights::<PhongPointLight>(world, |light, bevy| {
        bevy.insert(bevy_point_light(light, exposure));
    });
    spawn_bevy_lights::<PhongSpotLight>(world, |light, bevy| {
        if crate::reference::is_not_a_spot(light.cutoff_angle) {
            // 180°: light in every direction, as Bevy's point light.
            bevy.insert(bevy_point_light(&light.as_point_light(), exposure));
        } else {
            bevy.insert(bevy_spot_light(light, exposure));
        }
    });
    spawn_bevy_lights::<PhongDirectionalLight>(world, |light, bevy| {
        bevy.insert(bevy_directional_light(light, exposure));
    });
    let ambient = world.resource::<PhongGlobalLighting>().ambient;
    let (color, brightness) = bevy_ambient(ambient, exposure);
    world.entity_mut(camera).insert(AmbientLight {
        color,
        brightness,
        ..default()
    });
}

/// For each entity with the Phong light `L`, an entity placed where it is
/// (its `GlobalTransform`) that `insert` gives the Bevy light of.
fn spawn_bevy_lights<L: Component + Copy>(
    world: &mut World,
    insert: impl Fn(&L, &mut EntityWorldMut),
) {
    let placed: Vec<(L, Transform)> = world
        .query::<(&L, Option<&GlobalTransform>)>()
        .iter(world)
        .map(|(light, at)| {
            let at = at.map_or_else(Transform::default, GlobalTransform::compute_transform);
            (*light, at)
        })
        .collect();
    for (light, at) in placed {
        insert(&light, &mut world.spawn(at));
    }
}
