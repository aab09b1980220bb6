//! Uploading the [`ColorIndexPalette`] to the shared palette buffer.

use bevy::{
    prelude::*,
    render::{
        Extract, render_asset::RenderAssets, render_resource::encase, renderer::RenderQueue,
        storage::GpuShaderBuffer,
    },
};

use super::gpu_types::{GpuPhongPackedPalette, GpuPhongPalette};
use crate::{
    limits::UNIFORM_BUFFERS,
    palette::ColorIndexPalette,
    reference::sanitize::Sanitizer,
    render::PHONG_PALETTE_BUFFER,
    settings::{PhongColorSpace, PhongGlobalLighting},
};

/// The palette buffer's bytes for `palette` in `space`, in the WGSL layout
/// of `PhongPalette` (the storage path's floats, [`GpuPhongPalette`], or
/// the uniform path's packed bytes, [`GpuPhongPackedPalette`]), with the
/// problems of its entries in `s`.
pub(crate) fn palette_buffer(
    palette: &ColorIndexPalette,
    space: PhongColorSpace,
    s: &mut Sanitizer,
) -> Vec<u8> {
    let colors = palette.working_colors(space, s);
    let mut writer = encase::StorageBuffer::new(Vec::new());
    let written = if UNIFORM_BUFFERS {
        writer.write(&GpuPhongPackedPalette::new(
            &colors,
            space == PhongColorSpace::Display,
        ))
    } else {
        writer.write(&GpuPhongPalette::new(&colors))
    };
    written.expect("a Vec<u8> grows to whatever is written");
    writer.into_inner()
}

/// What the render world writes over the shared palette buffer when the
/// palette or the colour space changes: the whole buffer (it keeps its
/// size), in the WGSL layout of `PhongPalette` (`palette_buffer`).
#[derive(Resource, Reflect, Debug, Clone, Default, PartialEq)]
#[reflect(Resource, Debug, Clone, Default, PartialEq)]
pub struct PhongPaletteUpload {
    /// The buffer's bytes.
    pub bytes: Vec<u8>,
}

/// Encodes the [`ColorIndexPalette`], in the working colour space, into
/// [`PhongPaletteUpload`] when it or the colour space changed; its problems
/// (too many entries, bad colours) are warned once per change. The render
/// world then writes it into the shared buffer in place, as it writes the
/// lights (`write_phong_palette_upload`).
///
/// Runs in `PostUpdate`, in [`PhongSystems::GatherLights`](crate::PhongSystems::GatherLights).
pub fn upload_phong_palette(
    palette: Res<ColorIndexPalette>,
    settings: Res<PhongGlobalLighting>,
    mut upload: ResMut<PhongPaletteUpload>,
    mut uploaded: Local<Option<PhongColorSpace>>,
) {
    let space = settings.color_space;
    if !palette.is_changed() && *uploaded == Some(space) {
        return;
    }
    let mut s = Sanitizer::new();
    let bytes = palette_buffer(&palette, space, &mut s);
    if palette.is_changed() && !s.is_clean() {
        s.warn("ColorIndexPalette");
    }
    upload.bytes = bytes;
    *uploaded = Some(space);
}

/// The render world's copy of [`PhongPaletteUpload`], while it still has to
/// be written (the buffer may not be on the GPU yet).
#[derive(Resource, Default)]
pub(crate) struct PendingPaletteUpload {
    bytes: Vec<u8>,
    pending: bool,
}

/// Copies a changed [`PhongPaletteUpload`] into the render world.
pub(crate) fn extract_phong_palette_upload(
    main: Extract<Res<PhongPaletteUpload>>,
    mut render: ResMut<PendingPaletteUpload>,
) {
    if main.is_changed() && !main.bytes.is_empty() {
        render.bytes.clone_from(&main.bytes);
        render.pending = true;
    }
}

/// Writes the extracted palette over the palette buffer, in place, once it
/// is on the GPU.
pub(crate) fn write_phong_palette_upload(
    mut pending: ResMut<PendingPaletteUpload>,
    buffers: Res<RenderAssets<GpuShaderBuffer>>,
    queue: Res<RenderQueue>,
) {
    if !pending.pending {
        return;
    }
    let Some(palette) = buffers.get(&PHONG_PALETTE_BUFFER) else {
        return;
    };
    // The same size by construction (`palette_buffer`).
    if pending.bytes.len() as u64 <= palette.buffer.size() {
        queue.write_buffer(&palette.buffer, 0, &pending.bytes);
    }
    pending.pending = false;
}
