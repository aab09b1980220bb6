//! Uploading the [`ColorIndexPalette`] to the shared palette buffer.

use bevy::{prelude::*, render::storage::ShaderBuffer};

use super::gpu_types::GpuPhongPalette;
use crate::{
    palette::ColorIndexPalette,
    reference::sanitize::Sanitizer,
    render::PHONG_PALETTE_BUFFER,
    settings::{PhongColorSpace, PhongGlobalLighting},
};

/// The palette buffer's contents for `palette` in `space`, with the problems
/// of its entries in `s`.
pub(crate) fn palette_buffer(
    palette: &ColorIndexPalette,
    space: PhongColorSpace,
    s: &mut Sanitizer,
) -> GpuPhongPalette {
    GpuPhongPalette::new(&palette.working_colors(space, s))
}

/// Writes the [`ColorIndexPalette`] into the shared palette buffer, in the
/// working colour space, when it or the colour space changed; its problems
/// (too many entries, bad colours) are warned once per change.
///
/// Runs in `PostUpdate`, in [`PhongSystems::GatherLights`](crate::PhongSystems::GatherLights).
pub fn upload_phong_palette(
    palette: Res<ColorIndexPalette>,
    settings: Res<PhongGlobalLighting>,
    mut buffers: ResMut<Assets<ShaderBuffer>>,
    mut uploaded: Local<Option<PhongColorSpace>>,
) {
    let space = settings.color_space;
    if !palette.is_changed() && *uploaded == Some(space) {
        return;
    }
    let mut s = Sanitizer::new();
    let contents = palette_buffer(&palette, space, &mut s);
    if palette.is_changed() && !s.is_clean() {
        s.warn("ColorIndexPalette");
    }
    if let Some(mut buffer) = buffers.get_mut(&PHONG_PALETTE_BUFFER) {
        buffer.set_data(contents);
        *uploaded = Some(space);
    }
}
