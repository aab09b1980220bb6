//! The colour map of colour-index mode ([`ColorMode::Index`](crate::ColorMode::Index)):
//! the colours the lit indices select, OpenGL's `glIndex` colour map, and the
//! ramps a material's [`ColorIndices`] point into.

use bevy::{
    color::{LinearRgba, Srgba},
    prelude::*,
};

use crate::{
    limits::{UNIFORM_BUFFERS, UNIFORM_PALETTE_CAPACITY},
    reference::{color_index::ColorIndices, sanitize::Sanitizer},
    settings::PhongColorSpace,
};

/// How many entries the GPU palette holds (OpenGL's 12-bit colour indices;
/// [`UNIFORM_PALETTE_CAPACITY`],
/// 4092 packed entries, with the `uniform_buffers` feature); entries past it are left out
/// with a warning.
pub const PALETTE_CAPACITY: usize = if UNIFORM_BUFFERS {
    UNIFORM_PALETTE_CAPACITY
} else {
    4096
};

/// The steps of the ramp a scene file gives each material that names no
/// colour indices: 32 from unlit to full diffuse light, 16 from there to a
/// full highlight (49 entries).
pub const SCENE_RAMP_STEPS: [usize; 2] = [32, 16];

/// The entries of the default palette: a grey ramp, entry `i` the grey
/// `i / 255` (sRGB).
pub const GREY_RAMP_LEN: usize = 256;

/// The palette colour-index mode shows indices through.
///
/// An index selects its nearest entry, clamped to the palette
/// ([`reference::color_index::palette_entry`](crate::reference::color_index::palette_entry)).
/// The default is a grey ramp of [`GREY_RAMP_LEN`] entries, which the
/// default [`ColorIndices`] `(0, 204, 255)` shade through in grey. Give
/// materials ramps of their own colours with [`push_ramp`](Self::push_ramp)
/// (scene files do this for every material that names no indices).
///
/// At most [`PALETTE_CAPACITY`] entries reach the GPU; a non-finite or
/// negative channel is drawn as 0 (both with a warning).
#[derive(Resource, Debug, Clone, PartialEq, Reflect)]
#[reflect(Resource, Default, Debug, Clone, PartialEq)]
pub struct ColorIndexPalette {
    /// The entries, index 0 first.
    pub colors: Vec<Color>,
}

impl Default for ColorIndexPalette {
    fn default() -> Self {
        Self::grey_ramp()
    }
}

impl ColorIndexPalette {
    /// The default palette: entry `i` of [`GREY_RAMP_LEN`] is the sRGB grey
    /// `i / 255`.
    pub fn grey_ramp() -> Self {
        let last = (GREY_RAMP_LEN - 1) as f32;
        Self {
            colors: (0..GREY_RAMP_LEN)
                .map(|i| {
                    let v = i as f32 / last;
                    Color::srgb(v, v, v)
                })
                .collect(),
        }
    }

    /// A palette with no entries (every index shows black until ramps are
    /// pushed).
    pub fn empty() -> Self {
        Self { colors: Vec::new() }
    }

    /// Appends a ramp and returns the indices of a material that uses it: from
    /// `unlit` (index `a_m`, the first entry) through `diffuse_steps` steps to
    /// `lit` (`d_m`), then through `specular_steps` steps to `highlight`
    /// (`s_m`, the last entry), interpolated linearly in `space` (the working
    /// colour space, so that the ramp follows the equation's sums). This is
    /// the OpenGL programming guide's layout (e.g. indices 16, 47, 79).
    /// `None`, with nothing appended, when the ramp would not fit in
    /// [`PALETTE_CAPACITY`] or a step count is 0.
    pub fn push_ramp(
        &mut self,
        [unlit, lit, highlight]: [Color; 3],
        [diffuse_steps, specular_steps]: [usize; 2],
        space: PhongColorSpace,
    ) -> Option<ColorIndices> {
        if diffuse_steps == 0
            || specular_steps == 0
            || self.colors.len() + diffuse_steps + specular_steps + 1 > PALETTE_CAPACITY
        {
            return None;
        }
        let start = self.colors.len();
        let color = |rgb: Vec3| working_color(rgb, space);
        let [a, d, s] = [unlit, lit, highlight].map(|c| space.rgb(c));
        for i in 0..diffuse_steps {
            self.colors
                .push(color(a.lerp(d, i as f32 / diffuse_steps as f32)));
        }
        for i in 0..=specular_steps {
            self.colors
                .push(color(d.lerp(s, i as f32 / specular_steps as f32)));
        }
        let indices = |k: usize| (start + k) as f32;
        Some(ColorIndices::new(
            indices(0),
            indices(diffuse_steps),
            indices(diffuse_steps + specular_steps),
        ))
    }

    /// The entries as the equation sees them, in `space`, sanitized (at most
    /// [`PALETTE_CAPACITY`] of them); problems go to `s`.
    pub fn working_colors(&self, space: PhongColorSpace, s: &mut Sanitizer) -> Vec<Vec3> {
        if self.colors.len() > PALETTE_CAPACITY {
            s.report(format!(
                "the palette has {} entries; the first {PALETTE_CAPACITY} are used",
                self.colors.len()
            ));
        }
        self.colors
            .iter()
            .take(PALETTE_CAPACITY)
            .enumerate()
            .map(|(i, &c)| s.color(&format!("colors[{i}]"), space.rgb(c)))
            .collect()
    }
}

/// The colour whose channels in `space` are `rgb`.
pub(crate) fn working_color(rgb: Vec3, space: PhongColorSpace) -> Color {
    match space {
        PhongColorSpace::Linear => Color::from(LinearRgba::rgb(rgb.x, rgb.y, rgb.z)),
        PhongColorSpace::Display => Color::from(Srgba::rgb(rgb.x, rgb.y, rgb.z)),
    }
}
