//! The on-screen help: every key binding and the state of every toggle.

use bevy::prelude::*;
use bevy_phong::prelude::*;

/// The help and status text.
#[derive(Component)]
pub struct Overlay;

pub fn spawn_overlay(mut commands: Commands) {
    commands.spawn((
        Overlay,
        Text::default(),
        TextFont {
            font_size: FontSize::Px(16.0),
            ..default()
        },
        TextColor(Color::WHITE),
        Node {
            position_type: PositionType::Absolute,
            top: px(10),
            left: px(10),
            padding: UiRect::all(px(8)),
            ..default()
        },
        BackgroundColor(Color::srgba(0.0, 0.0, 0.0, 0.6)),
    ));
}

pub fn update_overlay(
    toggles: Res<LightingToggles>,
    shading: Res<PhongShading>,
    bindings: Res<PhongKeyBindings>,
    side: Res<crate::compare::SideBySide>,
    mut overlay: Query<&mut Text, With<Overlay>>,
) {
    if !toggles.is_changed()
        && !shading.is_changed()
        && !bindings.is_changed()
        && !side.is_changed()
    {
        return;
    }
    let keys_for = |action| {
        let keys: Vec<String> = bindings.keys_for(action).map(key_label).collect();
        if keys.is_empty() {
            "-".to_string()
        } else {
            keys.join("/")
        }
    };
    let mut text = String::from("bevy_phong: the room\n");
    for toggle in LightingToggle::ALL {
        let state = if toggles.get(toggle) { "on" } else { "off" };
        text.push_str(&format!(
            "[{}] {:<18} {state}\n",
            keys_for(PhongAction::Toggle(toggle)),
            toggle.label()
        ));
    }
    let mode = match shading.override_mode {
        None => "per material".to_string(),
        Some(mode) => mode.label().to_string(),
    };
    text.push_str(&format!(
        "[{}] shading           {mode}\n",
        keys_for(PhongAction::CycleShadingMode)
    ));
    text.push_str(&format!(
        "[{}] colour mode       {}\n",
        keys_for(PhongAction::ToggleColorMode),
        shading.color_mode.label()
    ));
    text.push_str(&format!(
        "[{}] debug view        {}\n",
        keys_for(PhongAction::CycleDebugView),
        shading.debug_view.label()
    ));
    text.push_str("[P] the equation under the cursor\n");
    text.push_str(&format!(
        "[C] side by side      {}\n",
        side.comparison.map_or("off", |c| c.short_label())
    ));
    text.push_str("[L] light gizmos\n");
    text.push_str("\nW A S D, E/Q: move   drag mouse: look\n[F12] screenshot   [Ctrl+Q] quit");
    for mut overlay in &mut overlay {
        overlay.0.clone_from(&text);
    }
}

/// `Digit1` → `1`, `KeyG` → `G`, other keys by their name.
fn key_label(key: KeyCode) -> String {
    let name = format!("{key:?}");
    name.strip_prefix("Digit")
        .or_else(|| name.strip_prefix("Key"))
        .map(str::to_string)
        .unwrap_or(name)
}
