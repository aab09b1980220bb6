//! Machinery for tools and tests built on the crate, not the plugin's API.
//!
//! An app needs none of this: it adds the plugins, orders its systems
//! against [`PhongSystems`](crate::PhongSystems), and reads and writes the
//! components and resources. What is here serves the crate's own tests and
//! examples (the `render` CLI, the benchmark, the soak run) and anyone
//! building such tools: the layouts of the GPU buffers and the plugin's
//! system functions (to run one alone in a test app). The CPU scan-line
//! renderer, its bridge from a Bevy world and headless rendering are a crate
//! of their own, `bevy_phong_scanline` (in this workspace). It follows the
//! crate's needs and may change in any release; the CHANGELOG says when.

/// The GPU side's layouts, as the WGSL declares them: the buffers' Rust
/// mirrors (checked against the shader through naga in the tests), the
/// flag bits and light kinds, the shadow words, the light grid, and the
/// bytes of one upload.
pub mod gpu {
    pub use crate::limits::MAX_SHADOW_CASTERS;
    pub use crate::render::{
        gather::PhongLightUpload,
        gpu_types::{
            CASTER_TABLE_OFFSET, GpuPhongLight, GpuPhongLights, GpuPhongMaterial,
            GpuPhongPackedPalette, GpuPhongPalette, KIND_DIRECTIONAL, KIND_POINT, KIND_SPOT,
            LIGHT_BYTES, LIGHT_SHADOW_OFFSET, LIGHTS_HEADER_BYTES, debug_view_id, flags,
            packed_entry, shader_constant_defs, shadow_word,
        },
        light_grid::{CELL_WORDS, LightGrid, LightGridLimits},
        palette::PhongPaletteUpload,
    };
}

/// The rule that chooses which shadowed lights cast (documented on
/// [`PhongShadowBudget`](crate::PhongShadowBudget)), to run it alone.
pub mod shadows {
    pub use crate::light::shadow_casters::{
        CasterLimits, CasterMap, CasterRequest, choose_casters,
    };
}

/// The plugin's systems, to run one alone in a test app (an app orders its
/// own systems against [`PhongSystems`](crate::PhongSystems) instead).
pub mod systems {
    pub use crate::material::checks::warn_degenerate_geometry;
    pub use crate::{
        input::apply_key_bindings,
        material::validate::{
            drop_failed_textures, drop_oversized_textures, warn_invalid_phong_materials,
        },
        render::{
            gather::{gather_phong_lights, upload_phong_lights},
            morph_refresh::refresh_morphed_meshes,
            palette::upload_phong_palette,
        },
        scene::spawn::{
            mark_reloaded_phong_scenes, report_failed_phong_scenes, spawn_phong_scenes,
        },
    };
}
