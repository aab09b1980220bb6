//! Scene-wide lighting parameters: global ambient light, two-sided lighting,
//! the colour space the equation works in and the viewer model.

use bevy::prelude::*;

use crate::reference::{ColorControl, ViewerModel};

/// The colour space the equation is evaluated in.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Deserialize, serde::Serialize,
)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum PhongColorSpace {
    /// Bevy's way: colours are converted to linear RGB, the equation runs on
    /// linear values, and the sRGB target encodes the result, so an output
    /// intensity `I` becomes the byte `round(255 * srgb(I))`.
    #[default]
    Linear,
    /// OpenGL fixed-function's way: colour values are used as they are written
    /// (`Color::srgb(0.5, ..)` is `0.5`), and the output byte is
    /// `round(255 * I)` with no linear → sRGB conversion, so results compare
    /// one-to-one with OpenGL output.
    Display,
}

impl PhongColorSpace {
    /// The RGB channels of `color` as the equation uses them in this space.
    pub fn rgb(self, color: Color) -> Vec3 {
        match self {
            Self::Linear => {
                let c = color.to_linear();
                Vec3::new(c.red, c.green, c.blue)
            }
            Self::Display => {
                let c = color.to_srgba();
                Vec3::new(c.red, c.green, c.blue)
            }
        }
    }
}

/// Global lighting parameters (OpenGL's `glLightModel`).
///
/// For output that is exactly the equation, clamped to `[0, 1]`, render with a
/// camera that is not HDR (no `Hdr` component), `Tonemapping::None`,
/// `DebandDither::Disabled`, no bloom or other post-processing; MSAA only
/// changes pixels on triangle edges (turn it off, `Msaa::Off`, to compare
/// every pixel). [`PhongMaterial`](crate::PhongMaterial) applies no
/// tonemapping itself.
#[derive(
    Resource, Debug, Clone, Copy, PartialEq, Reflect, serde::Serialize, serde::Deserialize,
)]
#[reflect(Resource, Default, Debug, Clone, PartialEq)]
// A scene file's `lighting: (ambient: (0.2, 0.2, 0.2), ..)`.
#[serde(deny_unknown_fields, default)]
pub struct PhongGlobalLighting {
    /// `I_AL`, the global ambient light, multiplied by each material's `K_A`.
    /// Default: `Color::srgb(0.2, 0.2, 0.2)` ([`DEFAULT_GLOBAL_AMBIENT`]).
    #[serde(with = "crate::file_values::srgb")]
    pub ambient: Color,
    /// Two-sided lighting: back faces are lit with the normal reversed. When
    /// off (the default), a visible back face is lit with the front normal,
    /// as in OpenGL. Back faces are only visible on double-sided materials.
    pub two_sided: bool,
    /// The colour space of the equation. Default: [`PhongColorSpace::Linear`].
    pub color_space: PhongColorSpace,
    /// Where the view vector `V` points from: the eye (the textbook's
    /// [`ViewerModel::Local`], the default) or OpenGL's default viewer at
    /// infinity ([`ViewerModel::Infinite`], `GL_LIGHT_MODEL_LOCAL_VIEWER`
    /// false), which sees every point along the camera's backward axis.
    pub viewer: ViewerModel,
    /// What a diffuse texture multiplies (`GL_LIGHT_MODEL_COLOR_CONTROL`
    /// with OpenGL's `GL_MODULATE`): `K_A` and `K_D` (the default, glTF's
    /// rule), the whole lit colour ([`ColorControl::SingleColor`]), or all of
    /// it but the highlight ([`ColorControl::SeparateSpecularColor`]); a
    /// material's own in [`PinnedShading::color_control`](crate::PinnedShading::color_control).
    /// A shader variant: changing it re-specializes the textured materials.
    pub color_control: ColorControl,
}

/// The default global ambient light, OpenGL's `GL_LIGHT_MODEL_AMBIENT` (0.2, 0.2, 0.2).
pub const DEFAULT_GLOBAL_AMBIENT: Color = Color::srgb(0.2, 0.2, 0.2);

impl Default for PhongGlobalLighting {
    fn default() -> Self {
        Self {
            ambient: DEFAULT_GLOBAL_AMBIENT,
            two_sided: false,
            color_space: PhongColorSpace::Linear,
            viewer: ViewerModel::Local,
            color_control: ColorControl::AmbientDiffuse,
        }
    }
}
