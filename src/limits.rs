//! The capacities of the GPU buffers every layer sizes against: whether the
//! shared buffers are uniform blocks (the `uniform_buffers` feature) and
//! what those blocks hold. Public through [`crate::render`].

/// Whether the shared buffers are uniform buffers (the `uniform_buffers`
/// feature).
pub const UNIFORM_BUFFERS: bool = cfg!(feature = "uniform_buffers");

/// Most lights the uniform path holds: the header and 128 lights of 96 bytes
/// are 12 448 bytes, under WebGL2's 16 KiB per uniform block.
pub const UNIFORM_MAX_LIGHTS: usize = 128;

/// Length of the uniform path's light grid in 32-bit words: 16 KiB.
pub const UNIFORM_GRID_WORDS: usize = 4096;

/// Cells of the uniform path's light grid at most (three words each: 2304);
/// the rest of [`UNIFORM_GRID_WORDS`] holds the global list and the cells'
/// lists.
pub const UNIFORM_GRID_CELLS: u32 = 768;

/// Palette entries the uniform path holds: each entry is its colour's four
/// display bytes (what the picture shows of it), four entries to a 16-byte
/// vector, so the count's 16 bytes and 4092 entries are 16 KiB, WebGL2's
/// guaranteed block (the storage path keeps 4096 entries as floats).
pub const UNIFORM_PALETTE_CAPACITY: usize = 4092;

/// How many lights cast shadows at once: the fragment stage looks up each
/// one's shadow map once (kind by kind, through the header's caster table)
/// and keeps its visibility S in a slot of its own. A light past these casts
/// none (the gather warns once).
pub const MAX_SHADOW_CASTERS: usize = 16;
