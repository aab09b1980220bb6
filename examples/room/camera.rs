//! A camera flown with the keyboard and the mouse, and the preset views.

use bevy::{
    core_pipeline::tonemapping::Tonemapping, input::mouse::AccumulatedMouseMotion, prelude::*,
};

use crate::cli::{Options, View};

/// A camera flown with `W A S D`, `E`/`Space`, `Q`/`Shift` and a mouse drag.
#[derive(Component)]
pub struct FlyCamera {
    yaw: f32,
    pitch: f32,
}

/// Where a view puts the camera: its position and the point it looks at.
fn view_pose(view: View) -> (Vec3, Vec3) {
    match view {
        View::Room => (Vec3::new(3.6, 2.5, 4.4), Vec3::new(-1.2, 1.3, -1.6)),
        View::Spheres => (Vec3::new(-1.6, 1.35, 4.3), Vec3::new(-1.6, 0.85, 2.1)),
        View::Floor => (Vec3::new(3.7, 1.1, 4.9), Vec3::new(3.7, 0.0, -3.0)),
    }
}

pub fn spawn_camera(mut commands: Commands, options: Res<Options>) {
    let (position, target) = view_pose(options.view);
    let transform = Transform::from_translation(position).looking_at(target, Vec3::Y);
    let (yaw, pitch, _) = transform.rotation.to_euler(EulerRot::YXZ);
    commands.spawn((
        Camera3d::default(),
        // The material writes the clamped equation; no tonemapping on top.
        Tonemapping::None,
        // Shadow maps filtered by 2x2 hardware PCF, the cheapest filter (the
        // room runs on software Vulkan in CI); Bevy's default is Gaussian.
        bevy::light::ShadowFilteringMethod::Hardware2x2,
        transform,
        FlyCamera { yaw, pitch },
    ));
}

pub fn fly_camera(
    time: Res<Time>,
    keys: Res<ButtonInput<KeyCode>>,
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    mut cameras: Query<(&mut Transform, &mut FlyCamera)>,
) {
    const SPEED: f32 = 2.5;
    const SENSITIVITY: f32 = 0.003;
    for (mut transform, mut camera) in &mut cameras {
        if buttons.any_pressed([MouseButton::Left, MouseButton::Right])
            && motion.delta != Vec2::ZERO
        {
            camera.yaw -= motion.delta.x * SENSITIVITY;
            camera.pitch = (camera.pitch - motion.delta.y * SENSITIVITY).clamp(-1.5, 1.5);
            transform.rotation = Quat::from_euler(EulerRot::YXZ, camera.yaw, camera.pitch, 0.0);
        }
        // Ctrl+S saves the room (the live parameters), Ctrl+Q quits: no
        // move then.
        if crate::cli::ctrl(&keys) {
            continue;
        }
        let forward = Vec3::new(-camera.yaw.sin(), 0.0, -camera.yaw.cos());
        let right = Vec3::new(camera.yaw.cos(), 0.0, -camera.yaw.sin());
        let mut step = Vec3::ZERO;
        for (key, direction) in [
            (KeyCode::KeyW, forward),
            (KeyCode::KeyS, -forward),
            (KeyCode::KeyD, right),
            (KeyCode::KeyA, -right),
            (KeyCode::KeyE, Vec3::Y),
            (KeyCode::Space, Vec3::Y),
            (KeyCode::KeyQ, -Vec3::Y),
            (KeyCode::ShiftLeft, -Vec3::Y),
        ] {
            if keys.pressed(key) {
                step += direction;
            }
        }
        if step != Vec3::ZERO {
            transform.translation += step.normalize() * SPEED * time.delta_secs();
        }
    }
}
