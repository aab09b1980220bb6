//! A colour-index ramp made from a [`PhongMaterial`]'s colours: the
//! palette's method that needs the material, kept beside the material so
//! that the palette (a setting) does not import it.

use bevy::prelude::*;

use super::PhongMaterial;
use crate::{
    palette::{ColorIndexPalette, working_color},
    reference::color_index::ColorIndices,
    settings::PhongColorSpace,
};

impl ColorIndexPalette {
    /// Appends a ramp that follows what RGBA mode shows of `material` under
    /// one white light of intensity 1, with the global ambient light
    /// `global_ambient`, and returns its indices: from `U = I_E + K_A I_AL`
    /// (unlit, `a_m`; colour-index lighting has no emission of its own, so
    /// the ramp carries it) through `diffuse_steps` steps to `U + K_D` (full
    /// diffuse light, `d_m`), then through `specular_steps` steps to
    /// `U + K_D + K_S` (a full highlight, `s_m`), each clamped to 1,
    /// in the working colour space `space` (see [`push_ramp`](Self::push_ramp)).
    /// `None` when it does not fit.
    pub fn push_material_ramp(
        &mut self,
        material: &PhongMaterial,
        global_ambient: Color,
        steps: [usize; 2],
        space: PhongColorSpace,
    ) -> Option<ColorIndices> {
        let rgb = |c: Color| space.rgb(c);
        let unlit = rgb(material.emissive) + rgb(material.ambient) * rgb(global_ambient);
        let lit = unlit + rgb(material.diffuse);
        let highlight = lit + rgb(material.specular);
        let stops = [unlit, lit, highlight].map(|c| working_color(c.min(Vec3::ONE), space));
        self.push_ramp(stops, steps, space)
    }
}
