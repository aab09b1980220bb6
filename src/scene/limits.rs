//! What one scene file may ask for, so that no file can exhaust memory or
//! the GPU: each is checked by [`PhongScene::validate`](super::PhongScene::validate),
//! before anything is generated, and a file beyond one is rejected with a
//! message naming it.

/// Most vertices one generated mesh may have (a sphere's
/// `(sectors + 1) (stacks + 1)`, a plane's `(subdivisions + 2)^2`, ...):
/// about 48 MiB of positions, normals, UVs and indices.
pub const MAX_MESH_VERTICES: u64 = 1 << 20;

/// Most vertices the generated meshes of one scene may have in all.
pub const MAX_SCENE_VERTICES: u64 = 1 << 22;

/// Most objects (meshes) in one scene.
pub const MAX_OBJECTS: usize = 100_000;

/// Most lights in one scene file. (The GPU buffer holds
/// [`PhongPlugin::max_lights`](crate::PhongPlugin::max_lights); those past
/// it are left out with a warning.)
pub const MAX_SCENE_LIGHTS: usize = 100_000;

/// Most named materials in one scene.
pub const MAX_MATERIALS: usize = 10_000;

/// The largest absolute value of a coordinate, size, scale or angle in a
/// scene: beyond it (1e6 world units), `f32` positions lose the precision
/// the equation needs and products of them overflow.
pub const MAX_COORDINATE: f32 = 1.0e6;

/// The largest image side a scene may ask for (`camera.size`); the headless
/// renderer also checks the image against the adapter's own limit.
pub const MAX_IMAGE_SIDE: u32 = 16_384;
