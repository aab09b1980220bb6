//! What the GPU-against-CPU tests share: both renderers on one world, and
//! the check that their pictures agree.

use std::sync::{
    Once,
    atomic::{AtomicUsize, Ordering},
};

use bevy::prelude::*;
use bevy_phong_scanline::{
    headless::{Comparison, Frame, HeadlessRenderer},
    scanline::render,
    world_raster::scene_from_world,
};

/// The GPU's next frame of `r`'s world and the CPU renderer's picture of
/// the same world seen by `camera`, both `width` × `height`.
pub(crate) fn render_both(
    r: &mut HeadlessRenderer,
    camera: Entity,
    width: u32,
    height: u32,
) -> (Frame, Frame) {
    let gpu = r.render().expect("a frame");
    let raster = scene_from_world(r.world_mut(), camera, width, height).expect("a raster scene");
    (gpu, Frame::from(render(&raster, 2)))
}

/// Writes `gpu`, `cpu` and their heat map as `LABEL_gpu.png`,
/// `LABEL_cpu.png` and `LABEL_diff.png` into the temp folder's
/// `bevy_phong_DIR`, prints their comparison and returns it.
pub(crate) fn compare_and_save(gpu: &Frame, cpu: &Frame, dir: &str, label: &str) -> Comparison {
    let dir = std::env::temp_dir().join(format!("bevy_phong_{dir}"));
    std::fs::create_dir_all(&dir).ok();
    gpu.save_png(dir.join(format!("{label}_gpu.png"))).ok();
    cpu.save_png(dir.join(format!("{label}_cpu.png"))).ok();
    let c = gpu.compare(cpu);
    c.heat_map
        .save_png(dir.join(format!("{label}_diff.png")))
        .ok();
    println!("{label}: {c}");
    c
}

/// [`compare_and_save`], asserting that at least 99.9 % of the pixels are
/// within 1/255 on every channel (what differs beyond lies on hard edges,
/// where a pixel's coverage rounds differently in the two rasterizers).
pub(crate) fn assert_gpu_matches_cpu(
    gpu: &Frame,
    cpu: &Frame,
    dir: &str,
    label: &str,
) -> Comparison {
    let c = compare_and_save(gpu, cpu, dir, label);
    assert!(
        c.within_one >= 0.999,
        "{label}: the GPU against the CPU renderer: {c}"
    );
    c
}

/// How many GPU checks this run skipped (`BEVY_PHONG_SKIP_GPU_TESTS`).
static GPU_SKIPS: AtomicUsize = AtomicUsize::new(0);

// The C library's `atexit`: the count is printed when the test binary
// exits, after the harness's summary (libtest has no hook of its own).
unsafe extern "C" {
    fn atexit(callback: extern "C" fn()) -> core::ffi::c_int;
}

extern "C" fn report_gpu_skips() {
    eprintln!(
        "bevy_phong: {} GPU checks skipped (no adapter; BEVY_PHONG_SKIP_GPU_TESTS is set): \
         their tests passed without rendering",
        GPU_SKIPS.load(Ordering::Relaxed)
    );
}

/// The GPU `what` needs is not there (`why`). With
/// `BEVY_PHONG_SKIP_GPU_TESTS` set, the check is skipped and counted (the
/// count is printed as the test binary exits); without, the test fails
/// saying how to skip.
pub(crate) fn skip_gpu_check(what: &str, why: impl core::fmt::Display) {
    if std::env::var_os("BEVY_PHONG_SKIP_GPU_TESTS").is_none() {
        panic!("{why}. To skip the GPU tests instead, set BEVY_PHONG_SKIP_GPU_TESTS=1.");
    }
    static REPORT: Once = Once::new();
    // SAFETY: `atexit` takes a function of no arguments, called once at exit.
    REPORT.call_once(|| unsafe {
        atexit(report_gpu_skips);
    });
    GPU_SKIPS.fetch_add(1, Ordering::Relaxed);
    eprintln!("skipping {what} (BEVY_PHONG_SKIP_GPU_TESTS is set): {why}");
}
