//! Textures as the equation samples them: linear RGBA texels read as a GPU
//! sampler reads them (bilinear or nearest, with an address mode), for the
//! CPU renderer's maps and the shadow rays' alpha masks.

use bevy::math::{Vec2, Vec3, Vec4, Vec4Swizzles};

/// What a texture coordinate outside `[0, 1]` reads (a sampler's address mode).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TextureAddress {
    /// The edge texel (Bevy's default).
    #[default]
    ClampToEdge,
    /// The texture repeats.
    Repeat,
    /// The texture repeats, mirrored every other time.
    MirrorRepeat,
}

impl TextureAddress {
    /// The texel index `i` of a row or column of `n` texels reads.
    fn wrap(self, i: i64, n: i64) -> i64 {
        match self {
            Self::ClampToEdge => i.clamp(0, n - 1),
            Self::Repeat => i.rem_euclid(n),
            Self::MirrorRepeat => {
                let m = i.rem_euclid(2 * n);
                if m < n { m } else { 2 * n - 1 - m }
            }
        }
    }
}

/// A texture, as linear RGBA texels (row 0 at `v = 0`), sampled as a GPU
/// sampler does; the defaults are Bevy's default sampler: bilinear
/// filtering, clamped to the edge, no mipmaps.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RasterTexture {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// `width * height` linear RGBA values, row-major.
    pub texels: Vec<Vec4>,
    /// Address modes along `u` and `v`.
    pub address: [TextureAddress; 2],
    /// Nearest-texel sampling instead of bilinear filtering.
    pub nearest: bool,
}

impl RasterTexture {
    /// The sampled linear RGB at `uv` (white where there is nothing to sample).
    pub fn sample(&self, uv: Vec2) -> Vec3 {
        self.sample4(uv).xyz()
    }

    /// The sampled linear RGBA at `uv` (opaque white where there is nothing
    /// to sample).
    pub fn sample4(&self, uv: Vec2) -> Vec4 {
        if self.width == 0 || self.height == 0 || !uv.is_finite() {
            return Vec4::ONE;
        }
        let (w, h) = (self.width as i64, self.height as i64);
        let texel = |i: i64, j: i64| {
            let (i, j) = (self.address[0].wrap(i, w), self.address[1].wrap(j, h));
            self.texels[(j * w + i) as usize]
        };
        let x = uv.x as f64 * w as f64;
        let y = uv.y as f64 * h as f64;
        if self.nearest {
            return texel(x.floor() as i64, y.floor() as i64);
        }
        let (x, y) = (x - 0.5, y - 0.5);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
        let (i, j) = (x0 as i64, y0 as i64);
        let top = texel(i, j).lerp(texel(i + 1, j), fx);
        let bottom = texel(i, j + 1).lerp(texel(i + 1, j + 1), fx);
        top.lerp(bottom, fy)
    }
}
