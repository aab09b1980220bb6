//! Where the lights are and how far they reach, drawn with Bevy's gizmos
//! (crate feature `gizmos`), as `bevy_light` draws Bevy's own lights:
//!
//! - a point light: a small marker, and the sphere of its `range`, or where
//!   there is none, of the distance at which its attenuation has fallen to
//!   [`PhongLightGizmos::reach_fraction`] (1/256 by default: about where it
//!   stops moving an output byte);
//! - a spot light: the marker and its cut-off cone out to the same distance
//!   (a disc for the course's 90° spot);
//! - a directional light: an arrow along its direction.
//!
//! Add [`PhongLightGizmoPlugin`]; switch the drawing on and off, and choose
//! the colours, with Bevy's `GizmoConfigStore` for [`PhongLightGizmos`]
//! (drawing needs Bevy's `bevy_gizmos_render` feature in the app).

use bevy::{
    gizmos::{
        AppGizmoBuilder,
        config::{GizmoConfigGroup, GizmoConfigStore},
        gizmos::Gizmos,
    },
    prelude::*,
    transform::TransformSystems,
};

use crate::light::{PhongDirectionalLight, PhongPointLight, PhongSpotLight};

/// The gizmo group of the Phong lights.
#[derive(Clone, Reflect, GizmoConfigGroup)]
#[reflect(Clone, Default)]
pub struct PhongLightGizmos {
    /// Where a light without a range is drawn to: the distance at which its
    /// attenuation `1 / (kc + kl d + kq d²)` falls to this fraction. Default
    /// 1/256.
    pub reach_fraction: f32,
    /// The colour of every gizmo; `None` (the default): each light's own.
    pub color: Option<Color>,
    /// How far an unattenuated light's cone or a directional light's arrow
    /// reaches, in world units. Default 1.
    pub length: f32,
}

impl Default for PhongLightGizmos {
    fn default() -> Self {
        Self {
            reach_fraction: 1.0 / 256.0,
            color: None,
            length: 1.0,
        }
    }
}

/// Draws the Phong lights' gizmos (see the module docs).
///
/// Systems: `PostUpdate`, after transform propagation: `draw_phong_light_gizmos`.
#[derive(Debug, Clone, Copy, Default)]
pub struct PhongLightGizmoPlugin;

impl Plugin for PhongLightGizmoPlugin {
    fn build(&self, app: &mut App) {
        app.init_gizmo_group::<PhongLightGizmos>().add_systems(
            PostUpdate,
            draw_phong_light_gizmos.after(TransformSystems::Propagate),
        );
    }
}

/// How far a point or spot light reaches: its range, or where its
/// attenuation falls to `fraction`, or `fallback` when it never does.
pub fn gizmo_reach(
    range: Option<f32>,
    attenuation: crate::light::Attenuation,
    fraction: f32,
    fallback: f32,
) -> f32 {
    match range {
        Some(r) if r.is_finite() && r > 0.0 => r,
        _ => {
            let d = attenuation.distance_at(fraction);
            if d.is_finite() && d > 0.0 {
                d
            } else {
                fallback
            }
        }
    }
}

/// Draws every visible Phong light.
pub(crate) fn draw_phong_light_gizmos(
    mut gizmos: Gizmos<PhongLightGizmos>,
    store: Res<GizmoConfigStore>,
    points: Query<(&PhongPointLight, &GlobalTransform, &InheritedVisibility)>,
    spots: Query<(&PhongSpotLight, &GlobalTransform, &InheritedVisibility)>,
    directionals: Query<(
        &PhongDirectionalLight,
        &GlobalTransform,
        &InheritedVisibility,
    )>,
) {
    let (config, group) = store.config::<PhongLightGizmos>();
    if !config.enabled {
        return;
    }
    let color = |own: Color| group.color.unwrap_or(own.with_alpha(1.0));
    const MARKER: f32 = 0.05;
    for (light, transform, visible) in &points {
        if !visible.get() {
            continue;
        }
        let c = color(light.color);
        let p = transform.translation();
        gizmos.sphere(Isometry3d::from_translation(p), MARKER, c);
        let reach = gizmo_reach(light.range, light.attenuation, group.reach_fraction, 0.0);
        if reach > 0.0 {
            gizmos
                .sphere(Isometry3d::from_translation(p), reach, c)
                .resolution(32);
        }
    }
    for (light, transform, visible) in &spots {
        if !visible.get() {
            continue;
        }
        let c = color(light.color);
        let (_, rotation, p) = transform.to_scale_rotation_translation();
        gizmos.sphere(Isometry3d::from_translation(p), MARKER, c);
        let reach = gizmo_reach(
            light.range,
            light.attenuation,
            group.reach_fraction,
            group.length,
        );
        let cutoff = light.cutoff_angle.clamp(0.0, core::f32::consts::FRAC_PI_2);
        // The cone's base: at the reach along the axis, the cut-off's circle.
        let (along, radius) = if cutoff >= core::f32::consts::FRAC_PI_2 - 1e-4 {
            (0.0, reach)
        } else {
            (reach * cutoff.cos(), reach * cutoff.sin())
        };
        let axis = rotation * Vec3::NEG_Z;
        let center = p + axis * along;
        gizmos.circle(Isometry3d::new(center, rotation), radius, c);
        for k in 0..4 {
            let angle = k as f32 * core::f32::consts::FRAC_PI_2;
            let rim = rotation * Vec3::new(angle.cos(), angle.sin(), 0.0) * radius;
            gizmos.line(p, center + rim, c);
        }
    }
    for (light, transform, visible) in &directionals {
        if !visible.get() {
            continue;
        }
        let (_, rotation, p) = transform.to_scale_rotation_translation();
        gizmos
            .arrow(
                p,
                p + rotation * Vec3::NEG_Z * group.length,
                color(light.color),
            )
            .with_tip_length(0.3 * group.length);
    }
}
