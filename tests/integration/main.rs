//! The one integration test binary (every test binary links all of Bevy).
//!
//! - `common`: what the GPU-against-CPU tests share (`assert_gpu_matches_cpu`).
//! - `reference`: the CPU equation against values worked out by hand.
//! - `sanitize`: bad input becomes the documented fallback, never NaN.
//! - `ecs`: key bindings, light gathering and the GPU buffer layout.
//! - `layers`: the crate's layers hold, read from its sources.
//! - `light_grid`: the cells list every light that reaches into them.
//! - `shaders`: the WGSL composed with naga_oil and validated by naga.
//! - `normals`: vertex normals worked out by hand.
//! - `shading`: flat, Gouraud and Phong shading, the scan-line formulas.
//! - `warnings`: bad input is reported once per entity or asset.
//! - `scene`: scene files: parsing, errors, spawning, limits.
//! - `save`: saving scene files so that no failure loses the last save.
//! - `interop`: Bevy's lights through the bridge, glTF scenes.
//! - `gltf`: the Khronos sample models, converted as they load.
//! - `fuzz`: thousands of mutated scene files, none may panic or hang.
//! - `gltf_fuzz`: thousands of mutated glTF files through the pre-check and Bevy's loader.
//! - `parity`: frames rendered on a GPU against the reference, pixel by pixel.
//! - `plugin`: the plugin in either order, two apps in one process.
//! - `raster`: the CPU scan-line renderer, and the GPU against it.
//! - `paths`: every shader path (modes, textures, back faces, skinning) on the GPU.
//! - `exercises`: the exercise scenes show what their captions say.
//! - `color_index`: OpenGL's colour-index lighting, by hand and on the GPU.
//! - `debug_views`: the debug views, by hand and on the GPU.
//! - `probe`: the room's probe against the GPU and Bevy's mesh ray cast.
//! - `shadows`: shadow rays by hand, the vertex shadow slots, shadow maps against shadow rays.
//! - `shadow_casters`: which shadowed lights cast when more ask than a device holds.
//! - `vertex_colors`: meshes' vertex colours on the GPU against the CPU and against material colours.
//! - `morph`: morph targets on the GPU against the CPU and against displacements added by hand.
//! - `transparency`: each blend mode by hand, overlapping transparent objects on the GPU against the CPU.
//! - `uv_transform`: materials' UV transforms on the GPU against the CPU and against transformed UVs.

mod color_index;
mod common;
mod debug_views;
mod ecs;
mod exercises;
mod fuzz;
mod gltf;
mod gltf_fuzz;
mod interop;
mod layers;
mod light_grid;
mod metal_rough;
mod morph;
mod normals;
mod occlusion;
mod parity;
mod paths;
mod plugin;
mod probe;
mod raster;
mod reference;
mod sanitize;
mod save;
mod scene;
mod shaders;
mod shading;
mod shadow_casters;
mod shadows;
mod transparency;
mod uv_transform;
mod vertex_colors;
mod warnings;

use std::{
    alloc::{GlobalAlloc, Layout, System},
    sync::atomic::{AtomicUsize, Ordering},
};

/// The most bytes one allocation may ask for: unbounded unless a test sets
/// it (the glTF fuzz's child process does, alone in its process).
pub static ALLOCATION_CAP: AtomicUsize = AtomicUsize::new(usize::MAX);

/// The system's allocator, refusing an allocation past [`ALLOCATION_CAP`]:
/// the process then aborts, with the size it asked for ("memory allocation
/// of N bytes failed"), where it would otherwise exhaust the machine.
struct CappedAllocator;

// SAFETY: every call is the system allocator's, or a null pointer (a
// refused allocation, as `GlobalAlloc` allows).
unsafe impl GlobalAlloc for CappedAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if layout.size() > ALLOCATION_CAP.load(Ordering::Relaxed) {
            return std::ptr::null_mut();
        }
        // SAFETY: the caller's layout, passed on.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if layout.size() > ALLOCATION_CAP.load(Ordering::Relaxed) {
            return std::ptr::null_mut();
        }
        // SAFETY: as `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > ALLOCATION_CAP.load(Ordering::Relaxed) {
            return std::ptr::null_mut();
        }
        // SAFETY: `ptr` came from `System` with `layout`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: CappedAllocator = CappedAllocator;

/// Asserts that two floats are within `eps`.
#[track_caller]
pub fn assert_close(actual: f32, expected: f32, eps: f32) {
    assert!(
        (actual - expected).abs() <= eps,
        "expected {expected}, got {actual} (difference {})",
        (actual - expected).abs()
    );
}

/// Asserts that two colours are within `eps` per channel.
#[track_caller]
pub fn assert_close3(actual: bevy::math::Vec3, expected: bevy::math::Vec3, eps: f32) {
    assert!(
        (actual - expected).abs().max_element() <= eps,
        "expected {expected}, got {actual}"
    );
}
