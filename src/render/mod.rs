//! The GPU side: lights gathered once per frame into one storage buffer that
//! every [`PhongMaterial`](crate::PhongMaterial) shares (a uniform buffer with
//! the `uniform_buffers` feature: [`UNIFORM_BUFFERS`]), and the embedded WGSL.
//!
//! The buffer has a fixed capacity, set by
//! [`PhongPlugin::max_lights`](crate::PhongPlugin::max_lights), so its GPU
//! allocation never changes and the material bind groups that point at it
//! stay valid; it is rewritten in place only when the gathered data changes.
//! A second buffer of fixed size holds a [`LightGrid`](crate::tools::gpu::LightGrid): world-space cells,
//! each listing the lights that reach into it, so that a surface point loops
//! over the lights near it instead of all of them.

pub(crate) mod gather;
pub(crate) mod gpu_types;
pub(crate) mod light_grid;
pub(crate) mod morph_refresh;
pub(crate) mod palette;
mod shadow_sources;
mod shared_buffers;

// The GPU layouts, the grid and the systems are the crate's own (and
// `crate::tools`' for tests and tools), not the API.
pub use crate::limits::{
    UNIFORM_BUFFERS, UNIFORM_GRID_CELLS, UNIFORM_GRID_WORDS, UNIFORM_MAX_LIGHTS,
    UNIFORM_PALETTE_CAPACITY,
};
pub(crate) use gather::{
    PendingLightUpload, PhongLightUpload, extract_phong_light_upload, gather_phong_lights,
    initial_buffers, upload_phong_lights, write_phong_light_upload,
};
pub(crate) use gpu_types::{
    GpuPhongMaterial, VERTEX_SHADOW_SLOTS, debug_view_id, shader_constant_defs,
};
pub(crate) use palette::{
    PendingPaletteUpload, PhongPaletteUpload, extract_phong_palette_upload, palette_buffer,
    upload_phong_palette, write_phong_palette_upload,
};
pub(crate) use shadow_sources::{
    ShadowSources, extract_shadow_sources, tag_directional_stand_ins, write_shadow_words,
};
pub use shared_buffers::{
    GUARANTEED_STORAGE_BINDING_BYTES, UNIFORM_LIGHTS_BYTES, max_lights_within,
};
pub(crate) use shared_buffers::{
    PHONG_LIGHT_GRID_BUFFER, PHONG_LIGHTS_BUFFER, PHONG_PALETTE_BUFFER, adapt_layout, shared_buffer,
};

use bevy::{
    app::App,
    asset::embedded_asset,
    shader::{ShaderSettings, load_shader_library},
};

/// The import paths of the WGSL modules, for users writing their own shaders
/// on top of the crate's.
pub const SHADER_IMPORT_PATHS: [&str; 6] = [
    "bevy_phong::types",
    "bevy_phong::bindings",
    "bevy_phong::lighting",
    "bevy_phong::shadows",
    "bevy_phong::shading",
    "bevy_phong::io",
];

/// Embeds the WGSL in the binary: a user needs no files in their `assets/`.
pub(crate) fn embed_shaders(app: &mut App) {
    // The constants shared with Rust reach the WGSL as the module's own shader
    // defs, so every shader importing it gets them.
    load_shader_library!(
        app,
        "shaders/phong_types.wgsl",
        |settings: &mut ShaderSettings| settings.shader_defs = shader_constant_defs()
    );
    load_shader_library!(
        app,
        "shaders/phong_bindings.wgsl",
        |settings: &mut ShaderSettings| settings.shader_defs = shader_constant_defs()
    );
    load_shader_library!(app, "shaders/phong_lighting.wgsl");
    load_shader_library!(app, "shaders/phong_shadows.wgsl");
    load_shader_library!(app, "shaders/phong_shading.wgsl");
    load_shader_library!(app, "shaders/phong_io.wgsl");
    embedded_asset!(app, "shaders/phong_vertex.wgsl");
    embedded_asset!(app, "shaders/phong_fragment.wgsl");
    embedded_asset!(app, "shaders/phong_prepass.wgsl");
}
