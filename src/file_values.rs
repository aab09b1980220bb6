//! How the components' values are written in scene files, for their serde
//! derives (`#[serde(with = "crate::file_values::srgb")]`): colours as sRGB
//! triples `(r, g, b)`, angles in degrees. The components are the scene
//! format's one source: a field added to one is in the file with them.

use bevy::{
    color::{Color, ColorToComponents, Srgba},
    math::Affine2,
    mesh::UvChannel,
};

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

/// Whether `v` is 1 (a default not written).
/// Whether a value is its type's default (not written).
pub(crate) fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

pub(crate) fn is_one(v: &f32) -> bool {
    *v == 1.0
}

/// Whether `channel` is the first UV set (the default, not written).
pub(crate) fn is_first_uv_set(channel: &UvChannel) -> bool {
    *channel == UvChannel::Uv0
}

/// Whether `t` is the identity (the default, not written).
pub(crate) fn is_identity(t: &Affine2) -> bool {
    *t == Affine2::IDENTITY
}

/// A mesh's UV set as `Uv0` or `Uv1` (Bevy's `UvChannel`).
pub(crate) mod uv_channel {
    use bevy::mesh::UvChannel;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// The file's names.
    #[derive(Serialize, Deserialize)]
    enum UvSet {
        Uv0,
        Uv1,
    }

    pub(crate) fn serialize<S: Serializer>(channel: &UvChannel, s: S) -> Result<S::Ok, S::Error> {
        match channel {
            UvChannel::Uv0 => UvSet::Uv0,
            UvChannel::Uv1 => UvSet::Uv1,
        }
        .serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<UvChannel, D::Error> {
        UvSet::deserialize(d).map(|set| match set {
            UvSet::Uv0 => UvChannel::Uv0,
            UvSet::Uv1 => UvChannel::Uv1,
        })
    }
}

/// A 2D affine map as `Some((xx, xy, yx, yy, tx, ty))`, the 2 × 3 matrix
/// by columns (`None`: the identity).
pub(crate) mod uv_transform {
    use bevy::math::Affine2;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub(crate) fn serialize<S: Serializer>(t: &Affine2, s: S) -> Result<S::Ok, S::Error> {
        (*t != Affine2::IDENTITY)
            .then(|| {
                let [xx, xy, yx, yy] = t.matrix2.to_cols_array();
                let [tx, ty] = t.translation.to_array();
                [xx, xy, yx, yy, tx, ty]
            })
            .serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Affine2, D::Error> {
        <Option<[f32; 6]>>::deserialize(d)
            .map(|t| t.map_or(Affine2::IDENTITY, |cols| Affine2::from_cols_array(&cols)))
    }
}
