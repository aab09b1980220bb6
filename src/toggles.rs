//! Switching light types and terms of the equation on and off at run time.

use bevy::prelude::*;

use crate::reference;

/// One switch of [`LightingToggles`]: a light type or a term of the equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Reflect)]
#[reflect(Debug, Clone, PartialEq, Hash)]
pub enum LightingToggle {
    /// Every [`PhongDirectionalLight`](crate::PhongDirectionalLight).
    Directional,
    /// Every [`PhongPointLight`](crate::PhongPointLight).
    Point,
    /// Every [`PhongSpotLight`](crate::PhongSpotLight).
    Spot,
    /// The ambient terms: `K_A * I_AL` and each light's own ambient.
    Ambient,
    /// The diffuse terms `K_D (N.L) I_L`.
    Diffuse,
    /// The specular terms `K_S (V.R)^n I_L`.
    Specular,
    /// The emissive term `I_E`.
    Emissive,
    /// Shadows: the visibility `S` of the lights whose `shadows` is on
    /// (off: every light reaches everywhere, as in the course).
    Shadows,
}

impl LightingToggle {
    /// Every toggle, in the order of the default keys `1` to `7`, then `H`.
    pub const ALL: [Self; 8] = [
        Self::Directional,
        Self::Point,
        Self::Spot,
        Self::Ambient,
        Self::Diffuse,
        Self::Specular,
        Self::Emissive,
        Self::Shadows,
    ];

    /// A short human-readable name ("directional light", "ambient", ...).
    pub fn label(self) -> &'static str {
        match self {
            Self::Directional => "directional light",
            Self::Point => "point light",
            Self::Spot => "spot light",
            Self::Ambient => "ambient",
            Self::Diffuse => "diffuse",
            Self::Specular => "specular",
            Self::Emissive => "emissive",
            Self::Shadows => "shadows",
        }
    }
}

/// Which light types and terms are on. Everything is on by default.
///
/// The switches are the reference's [`Toggles`](reference::Toggles), which
/// this resource wraps and dereferences to (`toggles.specular = false`).
/// Light types that are off are left out when lights are gathered; terms that
/// are off are skipped by the shader. Changing this resource touches no
/// material asset: it only rewrites the shared light buffer.
#[derive(
    Resource,
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    Deref,
    DerefMut,
    Reflect,
    serde::Deserialize,
    serde::Serialize,
)]
#[reflect(Resource, Default, Debug, Clone, PartialEq)]
#[serde(transparent)]
pub struct LightingToggles(pub reference::Toggles);

impl LightingToggles {
    /// Every light type and every term on.
    pub const ALL_ON: Self = Self(reference::Toggles::ALL_ON);

    /// Whether `toggle` is on.
    pub fn get(&self, toggle: LightingToggle) -> bool {
        let t = &self.0;
        match toggle {
            LightingToggle::Directional => t.directional,
            LightingToggle::Point => t.point,
            LightingToggle::Spot => t.spot,
            LightingToggle::Ambient => t.ambient,
            LightingToggle::Diffuse => t.diffuse,
            LightingToggle::Specular => t.specular,
            LightingToggle::Emissive => t.emissive,
            LightingToggle::Shadows => t.shadows,
        }
    }

    /// Sets `toggle` to `on`.
    pub fn set(&mut self, toggle: LightingToggle, on: bool) {
        let t = &mut self.0;
        let field = match toggle {
            LightingToggle::Directional => &mut t.directional,
            LightingToggle::Point => &mut t.point,
            LightingToggle::Spot => &mut t.spot,
            LightingToggle::Ambient => &mut t.ambient,
            LightingToggle::Diffuse => &mut t.diffuse,
            LightingToggle::Specular => &mut t.specular,
            LightingToggle::Emissive => &mut t.emissive,
            LightingToggle::Shadows => &mut t.shadows,
        };
        *field = on;
    }

    /// Flips `toggle`.
    pub fn toggle(&mut self, toggle: LightingToggle) {
        self.set(toggle, !self.get(toggle));
    }
}

impl From<reference::Toggles> for LightingToggles {
    fn from(t: reference::Toggles) -> Self {
        Self(t)
    }
}
