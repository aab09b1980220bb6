//! How the components' values are written in scene files, for their serde
//! derives (`#[serde(with = "crate::file_values::srgb")]`): colours as sRGB
//! triples `(r, g, b)`, angles in degrees. The components are the scene
//! format's one source: a field added to one is in the file with them.

use bevy::color::{Color, ColorToComponents, Srgba};

/// A colour as a file writes it: its sRGB channels (alpha is not written).
pub(crate) fn to_srgb_triple(color: Color) -> [f32; 3] {
    color.to_srgba().to_f32_array_no_alpha()
}

/// The colour `(r, g, b)` as written in a file.
pub(crate) fn from_srgb_triple(c: [f32; 3]) -> Color {
    Color::Srgba(Srgba::from_f32_array_no_alpha(c))
}

/// A [`Color`] as `(r, g, b)`, sRGB.
pub(crate) mod srgb {
    use bevy::color::Color;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use crate::file_values::{from_srgb_triple, to_srgb_triple};

    pub(crate) fn serialize<S: Serializer>(color: &Color, s: S) -> Result<S::Ok, S::Error> {
        to_srgb_triple(*color).serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Color, D::Error> {
        <[f32; 3]>::deserialize(d).map(from_srgb_triple)
    }
}

/// An optional [`Color`] as `Some(r, g, b)` or `None`.
pub(crate) mod srgb_option {
    use bevy::color::Color;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use crate::file_values::{from_srgb_triple, to_srgb_triple};

    pub(crate) fn serialize<S: Serializer>(color: &Option<Color>, s: S) -> Result<S::Ok, S::Error> {
        color.map(to_srgb_triple).serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Color>, D::Error> {
        <Option<[f32; 3]>>::deserialize(d).map(|c| c.map(from_srgb_triple))
    }
}

/// An angle held in radians (`f32`), written in degrees: the shortest
/// decimal number of degrees that reads back as the same `f32` (so `30.0`
/// read and written stays `30.0`, and nothing is lost either way).
pub(crate) mod degrees {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// The angle of `degrees`, in radians (through `f64`, so that what
    /// [`serialize`] writes reads back exactly).
    fn radians(degrees: f64) -> f32 {
        degrees.to_radians() as f32
    }

    /// The shortest decimal degrees that [`radians`] turns back into
    /// `angle`; non-finite angles as they are.
    pub(crate) fn shortest(angle: f32) -> f64 {
        let exact = f64::from(angle).to_degrees();
        (0..=12)
            .map(|digits| {
                let scale = 10f64.powi(digits);
                (exact * scale).round() / scale
            })
            .find(|&d| radians(d) == angle)
            .unwrap_or(exact)
    }

    pub(crate) fn serialize<S: Serializer>(angle: &f32, s: S) -> Result<S::Ok, S::Error> {
        shortest(*angle).serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f32, D::Error> {
        f64::deserialize(d).map(radians)
    }
}
