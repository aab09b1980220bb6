//! The lecture's scan-line algorithm as a CPU renderer for
//! [`bevy_phong`](https://docs.rs/bevy_phong): every pixel from the
//! reference equation (`bevy_phong::reference`), walked triangle by
//! triangle as the Gouraud and Phong slides walk it, with the GPU's
//! rasterization rules, so that a picture can be checked against the GPU's
//! pixel by pixel and any pixel traced back to its terms.
//!
//! - [`scanline`] — the renderer: a [`RasterScene`](scanline::RasterScene)
//!   of meshes, materials, lights and a camera drawn into a
//!   [`RasterImage`](scanline::RasterImage) ([`render`](scanline::render)),
//!   one pixel explained ([`trace`](scanline::trace)).
//! - [`world_raster`] — the same on a Bevy world: the scene a camera of an
//!   app with the Phong plugin sees, turned into a `RasterScene`
//!   ([`scene_from_world`](world_raster::scene_from_world)).
//! - `headless` (crate feature `headless`, not on the web) — the GPU's
//!   picture without a window: an app with the plugin rendering to an image
//!   whose pixels are read back, to put beside the CPU's.
//!
//! The plugin's tests, its `render` CLI, its benchmark and its teaching
//! room are built on it; an app that only draws with the plugin does not
//! need it.

#[cfg(all(feature = "headless", not(target_arch = "wasm32")))]
pub mod headless;
pub mod scanline;
pub mod world_raster;
