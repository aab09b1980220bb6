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
}

impl LightingToggle {
    /// Every toggle, in the order of the default keys `1` to `7`.
    pub const ALL: [Self; 7] = [
        Self::Directional,
        Self::Point,
        Self::Spot,
        Self::Ambient,
        Self::Diffuse,
        Self::Specular,
        Self::Emissive,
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
        }
    }
}

/// Which light types and terms are on. Everything is on by default.
///
/// Light types that are off are left out when lights are gathered; terms that
/// are off are skipped by the shader. Changing this resource touches no
/// material asset: it only rewrites the shared light buffer.
#[derive(Resource, Debug, Clone, Copy, PartialEq, Eq, Reflect, serde::Deserialize)]
#[reflect(Resource, Default, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct LightingToggles {
    /// Directional lights contribute (default key `1`).
    pub directional: bool,
    /// Point lights contribute (default key `2`).
    pub point: bool,
    /// Spot lights contribute (default key `3`).
    pub spot: bool,
    /// Ambient terms are added (default key `4`).
    pub ambient: bool,
    /// Diffuse terms are added (default key `5`).
    pub diffuse: bool,
    /// Specular terms are added (default key `6`).
    pub specular: bool,
    /// The emissive term is added (default key `7`).
    pub emissive: bool,
}

impl Default for LightingToggles {
    fn default() -> Self {
        Self::from(reference::Toggles::ALL_ON)
    }
}

impl LightingToggles {
    /// Whether `toggle` is on.
    pub fn get(&self, toggle: LightingToggle) -> bool {
        match toggle {
            LightingToggle::Directional => self.directional,
            LightingToggle::Point => self.point,
            LightingToggle::Spot => self.spot,
            LightingToggle::Ambient => self.ambient,
            LightingToggle::Diffuse => self.diffuse,
            LightingToggle::Specular => self.specular,
            LightingToggle::Emissive => self.emissive,
        }
    }

    /// Sets `toggle` to `on`.
    pub fn set(&mut self, toggle: LightingToggle, on: bool) {
        let field = match toggle {
            LightingToggle::Directional => &mut self.directional,
            LightingToggle::Point => &mut self.point,
            LightingToggle::Spot => &mut self.spot,
            LightingToggle::Ambient => &mut self.ambient,
            LightingToggle::Diffuse => &mut self.diffuse,
            LightingToggle::Specular => &mut self.specular,
            LightingToggle::Emissive => &mut self.emissive,
        };
        *field = on;
    }

    /// Flips `toggle`.
    pub fn toggle(&mut self, toggle: LightingToggle) {
        self.set(toggle, !self.get(toggle));
    }

    /// The same switches as the CPU reference takes them.
    pub fn to_reference(&self) -> reference::Toggles {
        reference::Toggles {
            directional: self.directional,
            point: self.point,
            spot: self.spot,
            ambient: self.ambient,
            diffuse: self.diffuse,
            specular: self.specular,
            emissive: self.emissive,
        }
    }
}

impl From<reference::Toggles> for LightingToggles {
    fn from(t: reference::Toggles) -> Self {
        Self {
            directional: t.directional,
            point: t.point,
            spot: t.spot,
            ambient: t.ambient,
            diffuse: t.diffuse,
            specular: t.specular,
            emissive: t.emissive,
        }
    }
}
