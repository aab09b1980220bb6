//! What kind of GPU buffer the three shared buffers (lights, light grid,
//! palette) are: storage buffers by default, uniform buffers with the crate
//! feature `uniform_buffers`.
//!
//! WebGL2 has no storage buffers, so a WebGL2 build needs the uniform path;
//! it runs natively too, so the same pixels are tested on any adapter. A
//! uniform block has a fixed size (WebGL2 guarantees 16 KiB each), so the
//! path holds at most [`UNIFORM_MAX_LIGHTS`] lights, a grid of
//! [`UNIFORM_GRID_WORDS`](crate::render::UNIFORM_GRID_WORDS) words and
//! [`UNIFORM_PALETTE_CAPACITY`](crate::render::UNIFORM_PALETTE_CAPACITY) palette
//! entries. The bytes are the same either way: every array the shader reads
//! has a 16-byte stride in both layouts (the grid's words are read as
//! `vec4<u32>`s), so only the declarations in `phong_bindings.wgsl` and
//! `phong_types.wgsl` and the buffers' usage change. One difference in the
//! work, none in the colours: on this path the vertex stage (Gouraud, flat
//! per vertex) walks every light instead of its grid cell's, since lavapipe
//! (Mesa 22.3.6) aborts compiling a vertex stage that reads the grid's
//! uniform block.

use bevy::render::{
    render_resource::{
        BindGroupLayoutEntry, BindingType, BufferBindingType, BufferUsages, ShaderStages,
    },
    storage::ShaderBuffer,
};

use bevy::asset::{Handle, uuid_handle};

use super::{gpu_types::LIGHTS_HEADER_BYTES, light_grid::LightGridLimits};
use crate::limits::{UNIFORM_BUFFERS, UNIFORM_MAX_LIGHTS};

/// Length in bytes of the uniform path's light buffer: the header of
/// `PhongLights` (160 bytes: ambient and count, the grid's origin and cell
/// size, its dimensions and the flags, the global list's offset, length and
/// counts by kind, the lights' counts by kind, the vertex shadow slots, the
/// caster table) and [`UNIFORM_MAX_LIGHTS`]
/// lights of 96 bytes.
pub const UNIFORM_LIGHTS_BYTES: usize = LIGHTS_HEADER_BYTES as usize + 96 * UNIFORM_MAX_LIGHTS;

/// The storage binding every adapter allows, in bytes: WebGPU's baseline
/// `maxStorageBufferBindingSize` (wgpu's `Limits::default()`), 128 MiB.
/// The plugin sizes its buffers in `build`, before Bevy's render plugin has
/// a device whose own limit it could read, so it keeps within this one.
pub const GUARANTEED_STORAGE_BINDING_BYTES: u64 = 128 << 20;

/// The most lights whose light buffer (the header and 96 bytes a light) and
/// light grid buffer ([`LightGridLimits::for_lights`](crate::tools::gpu::LightGridLimits::for_lights))
/// each fit in `bytes`.
pub fn max_lights_within(bytes: u64) -> usize {
    let fits = |n: usize| {
        let lights = LIGHTS_HEADER_BYTES + 96 * n as u64;
        let grid = 4 * LightGridLimits::for_lights(n).buffer_words() as u64;
        lights <= bytes && grid <= bytes
    };
    // Both sizes grow with `n`: the largest `n` that fits, by bisection.
    let (mut low, mut high) = (0usize, u32::MAX as usize);
    while low + 1 < high {
        let mid = low + (high - low) / 2;
        if fits(mid) {
            low = mid;
        } else {
            high = mid;
        }
    }
    low
}

/// The one light buffer every [`PhongMaterial`](crate::PhongMaterial) binds; the plugin rewrites it
/// when the lights change (see [`crate::render`]).
pub(crate) const PHONG_LIGHTS_BUFFER: Handle<ShaderBuffer> =
    uuid_handle!("3f6b1f8e-5a0c-4d55-9a43-7f2e2b9c6d10");

/// The one light-grid buffer every [`PhongMaterial`](crate::PhongMaterial) binds (a
/// [`LightGrid`](crate::tools::gpu::LightGrid) as 32-bit words), rewritten with
/// [`PHONG_LIGHTS_BUFFER`].
pub(crate) const PHONG_LIGHT_GRID_BUFFER: Handle<ShaderBuffer> =
    uuid_handle!("8d2c4a71-0e6b-4f39-b5d8-1a9c3e7f5b24");

/// The one palette buffer every [`PhongMaterial`](crate::PhongMaterial) binds: the
/// [`ColorIndexPalette`](crate::palette::ColorIndexPalette) of colour-index
/// mode, rewritten when it changes.
pub(crate) const PHONG_PALETTE_BUFFER: Handle<ShaderBuffer> =
    uuid_handle!("c1e4a9d2-7b36-4f0e-8a5c-2d9b6e1f3a47");

/// The bindings of the shared buffers in the material's bind group (mirrors
/// `phong_bindings.wgsl`).
pub(crate) const SHARED_BINDINGS: [u32; 3] = [3, 4, PALETTE_BINDING];

/// The palette's binding.
const PALETTE_BINDING: u32 = 11;

/// A shared buffer holding `data`, at least `min_len` bytes long (a uniform
/// block must be as long as the shader declares it), with the usage of the
/// path in use. Its contents are rewritten in place (`COPY_DST`).
pub(crate) fn shared_buffer(mut data: Vec<u8>, min_len: usize) -> ShaderBuffer {
    if data.len() < min_len {
        data.resize(min_len, 0);
    }
    let mut buffer = ShaderBuffer::new(&data, Default::default());
    if UNIFORM_BUFFERS {
        buffer.buffer_description.usage =
            BufferUsages::UNIFORM | BufferUsages::COPY_DST | BufferUsages::COPY_SRC;
    }
    buffer
}

/// Turns the storage bindings of the shared buffers in a layout derived for
/// storage buffers into uniform bindings, on the uniform path.
pub(crate) fn adapt_layout(entries: &mut [BindGroupLayoutEntry]) {
    if !UNIFORM_BUFFERS {
        return;
    }
    for entry in entries {
        // Only the fragment stage reads the palette: one uniform block fewer
        // for the vertex stage (WebGL2 guarantees 12 per stage).
        if entry.binding == PALETTE_BINDING {
            entry.visibility = ShaderStages::FRAGMENT;
        }
        if SHARED_BINDINGS.contains(&entry.binding) {
            entry.ty = BindingType::Buffer {
                ty: BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            };
        }
    }
}
