//! Key bindings: keys that flip [`LightingToggles`], cycle the shading mode
//! and switch the colour mode.

use bevy::prelude::*;

use crate::{
    shading::PhongShading,
    toggles::{LightingToggle, LightingToggles},
};

/// What a bound key does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Reflect)]
#[reflect(Debug, Clone, PartialEq, Hash)]
pub enum PhongAction {
    /// Flip one of the [`LightingToggles`].
    Toggle(LightingToggle),
    /// Cycle the scene-wide shading override: per material → flat →
    /// Gouraud → Phong → per material ([`PhongShading::cycle_override`]).
    CycleShadingMode,
    /// Switch between RGBA and colour-index lighting
    /// ([`PhongShading::color_mode`]).
    ToggleColorMode,
    /// Cycle the debug views: the picture → normals → `N.L` → attenuation ×
    /// spot → specular factor → lights walked → the picture
    /// ([`PhongShading::debug_view`]).
    CycleDebugView,
}

/// One key and the action it triggers when it is pressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Reflect)]
#[reflect(Debug, Clone, PartialEq)]
pub struct KeyBinding {
    /// The key, by its physical position.
    pub key: KeyCode,
    /// What pressing it does.
    pub action: PhongAction,
}

/// The keys the plugin listens to.
///
/// Defaults, as in the course assignment: `1` directional, `2` point, `3` spot,
/// `4` ambient, `5` diffuse, `6` specular, plus `7` emissive, `G` to cycle
/// the shading mode ([`PhongAction::CycleShadingMode`]), `I` to switch
/// between RGBA and colour-index lighting ([`PhongAction::ToggleColorMode`])
/// and `V` to cycle the debug views ([`PhongAction::CycleDebugView`]). Insert your own
/// resource, or use [`bind`](Self::bind), [`unbind_key`](Self::unbind_key)
/// and [`clear`](Self::clear), to change them. Several keys may trigger the
/// same action.
#[derive(Resource, Debug, Clone, PartialEq, Reflect)]
#[reflect(Resource, Default, Debug, Clone, PartialEq)]
pub struct PhongKeyBindings {
    /// The bindings, checked in order every frame.
    pub bindings: Vec<KeyBinding>,
}

impl Default for PhongKeyBindings {
    fn default() -> Self {
        let keys = [
            KeyCode::Digit1,
            KeyCode::Digit2,
            KeyCode::Digit3,
            KeyCode::Digit4,
            KeyCode::Digit5,
            KeyCode::Digit6,
            KeyCode::Digit7,
            KeyCode::KeyH,
        ];
        let mut bindings: Vec<KeyBinding> = keys
            .into_iter()
            .zip(LightingToggle::ALL)
            .map(|(key, toggle)| KeyBinding {
                key,
                action: PhongAction::Toggle(toggle),
            })
            .collect();
        bindings.push(KeyBinding {
            key: KeyCode::KeyG,
            action: PhongAction::CycleShadingMode,
        });
        bindings.push(KeyBinding {
            key: KeyCode::KeyI,
            action: PhongAction::ToggleColorMode,
        });
        bindings.push(KeyBinding {
            key: KeyCode::KeyV,
            action: PhongAction::CycleDebugView,
        });
        Self { bindings }
    }
}

impl PhongKeyBindings {
    /// No key bound: the plugin reads no input.
    pub fn empty() -> Self {
        Self {
            bindings: Vec::new(),
        }
    }

    /// Binds `key` to `action`, replacing what `key` did before.
    pub fn bind(&mut self, key: KeyCode, action: PhongAction) -> &mut Self {
        self.unbind_key(key);
        self.bindings.push(KeyBinding { key, action });
        self
    }

    /// Removes every binding of `key`.
    pub fn unbind_key(&mut self, key: KeyCode) -> &mut Self {
        self.bindings.retain(|binding| binding.key != key);
        self
    }

    /// Removes every binding that triggers `action`.
    pub fn unbind_action(&mut self, action: PhongAction) -> &mut Self {
        self.bindings.retain(|binding| binding.action != action);
        self
    }

    /// Removes every binding.
    pub fn clear(&mut self) -> &mut Self {
        self.bindings.clear();
        self
    }

    /// The keys bound to `action`, in binding order.
    pub fn keys_for(&self, action: PhongAction) -> impl Iterator<Item = KeyCode> + '_ {
        self.bindings
            .iter()
            .filter(move |binding| binding.action == action)
            .map(|binding| binding.key)
    }
}

/// Turns key presses (`just_pressed`) into toggle flips and shading-mode
/// changes; the next frame shows them.
///
/// Runs in `Update`, in [`PhongSystems::Input`](crate::PhongSystems::Input),
/// only where a `ButtonInput<KeyCode>` resource exists.
pub fn apply_key_bindings(
    keys: Res<ButtonInput<KeyCode>>,
    bindings: Res<PhongKeyBindings>,
    mut toggles: ResMut<LightingToggles>,
    mut shading: ResMut<PhongShading>,
) {
    for binding in &bindings.bindings {
        if keys.just_pressed(binding.key) {
            match binding.action {
                PhongAction::Toggle(toggle) => toggles.toggle(toggle),
                PhongAction::CycleShadingMode => shading.cycle_override(),
                PhongAction::ToggleColorMode => {
                    shading.color_mode = shading.color_mode.toggled();
                }
                PhongAction::CycleDebugView => shading.debug_view = shading.debug_view.next(),
            }
        }
    }
}
