//! A world-space grid of cells, each listing the lights that can reach into
//! it, so that a surface point considers only the lights near it.
//!
//! Only an acceleration structure: a light is left out of a cell only when its
//! reach (its [`range`](crate::reference::Light::range), or its cut-off
//! distance) misses the whole cell, and the shader still tests the distance to
//! each listed light, so the result is the same as looping over every light.
//! Lights without a finite reach (directional lights, unattenuated bulbs
//! without a range) are on the *global* list that every point considers.
//!
//! The grid does not depend on the view: it is rebuilt only when the lights
//! change, in the main world, into buffers of fixed size ([`LightGridLimits`]).
//! Many lights are built in parallel on Bevy's [`ComputeTaskPool`]: cells are
//! stored z-major, so a slab of z layers is a contiguous range of the cell
//! table and of the lists, and each slab is counted and filled by one task
//! that walks the lights whose sphere meets it (in light order, so the lists
//! are the same however many tasks there are).

use core::ops::Range;

use bevy::math::{UVec3, Vec3};
use bevy::tasks::{ComputeTaskPool, TaskPool};

use crate::limits::{UNIFORM_BUFFERS, UNIFORM_GRID_CELLS, UNIFORM_GRID_WORDS, UNIFORM_MAX_LIGHTS};

/// How big the grid may get, in cells and in light indices; the GPU buffer
/// holds `CELL_WORDS * max_cells + max_lights + max_indices` 32-bit words.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LightGridLimits {
    /// Most cells (each [`CELL_WORDS`] words in the buffer).
    pub max_cells: u32,
    /// Most light indices in all the cells' lists together.
    pub max_indices: u32,
    /// Most lights (the global list holds at most this many).
    pub max_lights: u32,
    /// Fewest lights with a finite reach that get a grid: below this many,
    /// testing the distance to each costs about what a cell lookup saves.
    pub min_bounded_lights: u32,
    /// Fewest lights with a finite reach whose grid is built in parallel, in
    /// slabs on Bevy's [`ComputeTaskPool`]; fewer are built on the calling
    /// thread (`u32::MAX`: always). The grid is the same either way.
    pub min_parallel_lights: u32,
}

impl LightGridLimits {
    /// The limits used for a light buffer of `max_lights` lights: 64 cells
    /// per light (16 384 to 1 048 576), 384 indices per light (at least
    /// 65 536), a grid from 16 lights with a finite reach. A light's sphere
    /// touches about 200 cells a quarter of its reach wide, the finest cells
    /// the grid makes (a cell lists lights that touch it, not only those that
    /// reach each of its points: the finer, the closer the two).
    pub fn for_lights(max_lights: usize) -> Self {
        let max_lights = u32::try_from(max_lights).unwrap_or(u32::MAX / 256);
        Self {
            max_cells: max_lights.saturating_mul(64).clamp(16_384, 1 << 20),
            max_indices: max_lights.saturating_mul(384).max(65_536),
            max_lights,
            min_bounded_lights: 16,
            min_parallel_lights: MIN_PARALLEL_LIGHTS,
        }
    }

    /// The limits of the uniform path's grid (the `uniform_buffers`
    /// feature), which must fit [`UNIFORM_GRID_WORDS`] words:
    /// [`UNIFORM_GRID_CELLS`] cells, the rest for the lists (at most
    /// [`UNIFORM_MAX_LIGHTS`] lights).
    pub fn for_uniform_buffer(max_lights: usize) -> Self {
        let max_lights = max_lights.min(UNIFORM_MAX_LIGHTS) as u32;
        Self {
            max_cells: UNIFORM_GRID_CELLS,
            max_indices: UNIFORM_GRID_WORDS as u32 - CELL_WORDS * UNIFORM_GRID_CELLS - max_lights,
            max_lights,
            min_bounded_lights: 16,
            min_parallel_lights: MIN_PARALLEL_LIGHTS,
        }
    }

    /// The limits of the grid in the plugin's shared buffer: those of
    /// [`for_uniform_buffer`](Self::for_uniform_buffer) with the
    /// `uniform_buffers` feature, of [`for_lights`](Self::for_lights)
    /// without.
    pub fn for_shared_buffer(max_lights: usize) -> Self {
        if UNIFORM_BUFFERS {
            Self::for_uniform_buffer(max_lights)
        } else {
            Self::for_lights(max_lights)
        }
    }

    /// Length in 32-bit words of the GPU buffer holding a grid.
    pub fn buffer_words(&self) -> usize {
        CELL_WORDS as usize * self.max_cells as usize
            + self.max_lights as usize
            + self.max_indices as usize
    }
}

/// Cells are never made smaller than this fraction of the mean reach: smaller
/// cells would list each light in many more cells for little gain. At a
/// quarter, a point walks about 1.7 times the lights that reach it (the
/// volume of a cube of side `R/4` grown by `R`, over the ball's: Steiner's
/// formula `c³ + 6c²R + 3πcR² + 4πR³/3` over `4πR³/3`).
const MIN_CELL_PER_REACH: f32 = 0.25;

/// Fewest bounded lights whose grid is built in parallel by default: below
/// this, handing slabs to the task pool costs about what it saves.
const MIN_PARALLEL_LIGHTS: u32 = 256;

/// Slabs per thread of the task pool: more slabs than threads, so that a
/// thread that finishes early takes another (lights are seldom spread evenly
/// over z).
const SLABS_PER_THREAD: u32 = 4;

/// The grid of one set of lights.
///
/// Cells are cubes of side `1 / inverse_cell_size` from `origin`, `dims` of
/// them along x, y and z (x fastest). When `dims` is zero there is no grid:
/// the global list holds every light.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LightGrid {
    /// The corner of cell `(0, 0, 0)` with the smallest coordinates.
    pub origin: Vec3,
    /// One over the side of a cell.
    pub inverse_cell_size: f32,
    /// Number of cells along each axis; zero when there is no grid.
    pub dims: UVec3,
    /// Indices of the lights every point considers (every light when there
    /// is no grid).
    pub global: Vec<u32>,
    /// Per cell: where its list starts in `indices` and how long it is.
    pub cells: Vec<[u32; 2]>,
    /// The cells' lists of light indices, one after the other.
    pub indices: Vec<u32>,
}

impl LightGrid {
    /// Rebuilds the grid for lights given as `(position, reach)`: light `i`
    /// lights nothing farther than `reach` world units from `position`
    /// (`f32::INFINITY` or `f32::MAX`: everywhere; 0: nowhere). Reuses this
    /// grid's storage.
    ///
    /// Cells are sized to `max_cells` over the box the lights reach, but no
    /// smaller than a quarter of the mean reach, and grown until the lists fit
    /// `max_indices`. With one cell, or fewer bounded lights than
    /// `min_bounded_lights`, there is no grid. Lights past
    /// `limits.max_lights` are left out (the gathered lights never are).
    pub fn rebuild(&mut self, lights: &[(Vec3, f32)], limits: LightGridLimits) {
        // The buffer holds `max_lights` lights: any past them are left out.
        let lights = &lights[..lights.len().min(limits.max_lights as usize)];
        self.global.clear();
        self.cells.clear();
        self.indices.clear();
        self.dims = UVec3::ZERO;
        self.origin = Vec3::ZERO;
        self.inverse_cell_size = 0.0;

        let (mut low, mut high) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
        let (mut bounded, mut reach_sum) = (0usize, 0.0f64);
        // The sums of the reaches' squares and cubes, for the estimate below.
        let (mut reach_sum2, mut reach_sum3) = (0.0f64, 0.0f64);
        for (i, &(p, r)) in lights.iter().enumerate() {
            if is_everywhere(r) {
                self.global.push(i as u32);
            } else if is_bounded(r) {
                low = low.min(p - r);
                high = high.max(p + r);
                bounded += 1;
                reach_sum += f64::from(r);
                reach_sum2 += f64::from(r).powi(2);
                reach_sum3 += f64::from(r).powi(3);
            }
            // A reach of 0 (or less) lights nothing: in no list at all.
        }
        if bounded == 0 || bounded < limits.min_bounded_lights as usize {
            self.global_is_every_light(lights.len());
            return;
        }
        // Float error of `p - origin` and of the cell index is covered by
        // growing each reach and the box by this margin.
        let magnitude = low.abs().max(high.abs()).max_element();
        let extent = (high - low).max(Vec3::splat(f32::MIN_POSITIVE));
        let mut cell = (extent.x * extent.y * extent.z / limits.max_cells as f32)
            .cbrt()
            .max(MIN_CELL_PER_REACH * (reach_sum / bounded as f64) as f32);
        // A ball of radius R touches about (c³ + 6c²R + 3πcR² + 4πR³/3) / c³
        // cubes of side c (Steiner's formula for the ball grown by a cube):
        // grow the cells until the lists' estimated length fits the cap, so
        // that the exact count below seldom has to be redone.
        let cap = f64::from(limits.max_indices);
        let estimate = |c: f64| {
            use core::f64::consts::PI;
            bounded as f64
                + 6.0 * reach_sum / c
                + 3.0 * PI * reach_sum2 / (c * c)
                + 4.0 / 3.0 * PI * reach_sum3 / (c * c * c)
        };
        while estimate(f64::from(cell)) > 0.9 * cap {
            cell *= 1.1;
        }
        // The pool's threads and the calling one, which helps while it waits.
        let slabs = if bounded >= limits.min_parallel_lights as usize {
            (ComputeTaskPool::get_or_init(TaskPool::default).thread_num() as u32 + 1)
                * SLABS_PER_THREAD
        } else {
            1
        };
        loop {
            let margin = 1e-3 * cell + 1e-5 * magnitude;
            let origin = low - margin;
            let dims = ((extent + 2.0 * margin) / cell)
                .ceil()
                .max(Vec3::ONE)
                .as_uvec3();
            let at = Placement {
                origin,
                cell,
                dims,
                margin,
            };
            // Saturating: lights far apart (a file's nodes at 1e30) with a
            // small cell make each side up to u32::MAX cells.
            let volume = |n: UVec3| {
                u64::from(n.x)
                    .saturating_mul(u64::from(n.y))
                    .saturating_mul(u64::from(n.z))
            };
            let cells = volume(dims);
            if cells <= 1 {
                // One cell would list every light: that is no grid.
                self.global_is_every_light(lights.len());
                return;
            }
            if cells <= u64::from(limits.max_cells) {
                // The lists' length is at most the cells of each light's
                // bounding box, and a sphere touches about half of them:
                // where the boxes could fit, count exactly (a count costs at
                // most four times the cap).
                let bound: u64 = lights
                    .iter()
                    .filter(|&&(_, r)| is_bounded(r))
                    .map(|&(p, r)| {
                        let (a, b) = at.span(p, r + margin);
                        volume(b - a + UVec3::ONE)
                    })
                    .fold(0, u64::saturating_add);
                let cap = u64::from(limits.max_indices);
                if bound <= 4 * cap {
                    // Slabs of whole z layers, a few per thread.
                    let layers_per_slab = dims.z.div_ceil(slabs.min(dims.z));
                    let totals = self.count(lights, at, layers_per_slab);
                    if totals.iter().sum::<u64>() <= cap {
                        self.fill(lights, at, layers_per_slab, &totals);
                        return;
                    }
                }
            }
            cell *= 1.5;
        }
    }

    /// No grid: every light (lighting nothing or not) is on the global list.
    fn global_is_every_light(&mut self, count: usize) {
        // A count of a grid that did not fit may have been left.
        self.cells.clear();
        self.global.clear();
        self.global.extend(0..count as u32);
    }

    /// Counts, per cell (in `cells[c][1]`), the lights whose sphere touches
    /// it, slab by slab of `layers_per_slab` z layers; returns each slab's
    /// total.
    fn count(&mut self, lights: &[(Vec3, f32)], at: Placement, layers_per_slab: u32) -> Vec<u64> {
        let layer = (at.dims.x * at.dims.y) as usize;
        self.cells.clear();
        self.cells.resize(layer * at.dims.z as usize, [0, 0]);
        let count_slab = |slab: usize, cells: &mut [[u32; 2]]| {
            let (base, layers) = slab_layers(slab, layers_per_slab, layer, cells.len());
            // Each row adds one at its first cell and takes one away past its
            // last; the running sum is then every cell's count (wrapping: a
            // partial sum may dip below zero, no count does).
            let mut total = 0u64;
            for_each_overlapping_row(lights, at, layers, |first, len, _| {
                let first = first - base;
                cells[first][1] = cells[first][1].wrapping_add(1);
                if let Some(past) = cells.get_mut(first + len) {
                    past[1] = past[1].wrapping_sub(1);
                }
                total += len as u64;
            });
            let mut running = 0u32;
            for entry in cells {
                running = running.wrapping_add(entry[1]);
                entry[1] = running;
            }
            total
        };
        let slab_cells = layer * layers_per_slab as usize;
        if slab_cells >= self.cells.len() {
            return vec![count_slab(0, &mut self.cells)];
        }
        let count_slab = &count_slab;
        ComputeTaskPool::get_or_init(TaskPool::default).scope(|scope| {
            for (slab, cells) in self.cells.chunks_mut(slab_cells).enumerate() {
                scope.spawn(async move { count_slab(slab, cells) });
            }
        })
    }

    /// Lays out the lists counted by [`count`](Self::count) (`totals`: each
    /// slab's) and fills them, slab by slab.
    fn fill(
        &mut self,
        lights: &[(Vec3, f32)],
        at: Placement,
        layers_per_slab: u32,
        totals: &[u64],
    ) {
        self.origin = at.origin;
        self.inverse_cell_size = 1.0 / at.cell;
        self.dims = at.dims;
        let layer = (at.dims.x * at.dims.y) as usize;
        self.indices.clear();
        self.indices.resize(totals.iter().sum::<u64>() as usize, 0);
        // `indices` holds this slab's lists, which start at `offset` in the
        // whole grid's.
        let fill_slab = |slab: usize, offset: u32, cells: &mut [[u32; 2]], indices: &mut [u32]| {
            let (base, layers) = slab_layers(slab, layers_per_slab, layer, cells.len());
            let mut start = offset;
            for entry in cells.iter_mut() {
                let count = entry[1];
                *entry = [start, 0];
                start += count;
            }
            // The indices, in light order within each cell.
            for_each_overlapping_row(lights, at, layers, |first, len, light| {
                for [start, count] in &mut cells[first - base..first - base + len] {
                    indices[(*start - offset + *count) as usize] = light;
                    *count += 1;
                }
            });
        };
        let slab_cells = layer * layers_per_slab as usize;
        if slab_cells >= self.cells.len() {
            fill_slab(0, 0, &mut self.cells, &mut self.indices);
            return;
        }
        let fill_slab = &fill_slab;
        ComputeTaskPool::get_or_init(TaskPool::default).scope(|scope| {
            let (mut rest, mut offset) = (&mut self.indices[..], 0u32);
            for ((slab, cells), &total) in self.cells.chunks_mut(slab_cells).enumerate().zip(totals)
            {
                let (indices, after) = core::mem::take(&mut rest).split_at_mut(total as usize);
                rest = after;
                scope.spawn(async move { fill_slab(slab, offset, cells, indices) });
                offset += total as u32;
            }
        });
    }

    /// The lights a surface point at `position` considers: the global list,
    /// then its cell's list. The same lookup as `phong_shading.wgsl`.
    pub fn lights_at(&self, position: Vec3) -> Vec<u32> {
        let mut out = self.global.clone();
        if let Some(c) = self.cell_at(position) {
            let [start, len] = self.cells[c];
            out.extend_from_slice(&self.indices[start as usize..(start + len) as usize]);
        }
        out
    }

    /// The index of the cell holding `position`, if it is inside the grid.
    pub fn cell_at(&self, position: Vec3) -> Option<usize> {
        let f = ((position - self.origin) * self.inverse_cell_size).floor();
        if !(f.cmpge(Vec3::ZERO).all() && f.cmplt(self.dims.as_vec3()).all()) {
            return None;
        }
        Some(cell_index(f.as_uvec3(), self.dims))
    }

    /// The grid as the shader reads it: the cell table ([`CELL_WORDS`] per
    /// cell: where its list starts, counted from the start of the buffer,
    /// then how many of its lights are point lights and how many spot
    /// lights), the global list, the cells' lists. The lights
    /// `0..point_lights` are point lights: the light buffer holds point,
    /// then directional, then spot lights, and every list is in light
    /// order, so a cell's point lights come first (a cell holds no
    /// directional light: they reach everywhere). The shader walks each kind
    /// in a loop of its own. Only the
    /// words in use: the buffer (`limits.buffer_words()` long) is written
    /// from its start, and the shader reads nothing past them.
    pub fn to_words(&self, words: &mut Vec<u32>, point_lights: u32) {
        words.clear();
        let lists = self.global_offset() + self.global.len() as u32;
        for &[start, len] in &self.cells {
            let list = &self.indices[start as usize..(start + len) as usize];
            let points = list.partition_point(|&i| i < point_lights) as u32;
            words.extend([lists + start, points, len - points]);
        }
        words.extend_from_slice(&self.global);
        words.extend_from_slice(&self.indices);
    }

    /// Where the global list starts in [`to_words`](Self::to_words)' output.
    pub fn global_offset(&self) -> u32 {
        CELL_WORDS * self.cells.len() as u32
    }
}

/// Words per cell in the cell table ([`LightGrid::to_words`]): where its
/// list starts, its point lights, its spot lights.
pub const CELL_WORDS: u32 = 3;

/// Whether a reach stands for "everywhere".
fn is_everywhere(reach: f32) -> bool {
    !reach.is_finite() || reach == f32::MAX
}

/// Whether a light with this reach goes into the cells: it lights something,
/// and not everywhere.
fn is_bounded(reach: f32) -> bool {
    reach > 0.0 && !is_everywhere(reach)
}

/// Where cell `c` is in the cell table (x fastest, then y, then z).
fn cell_index(c: UVec3, dims: UVec3) -> usize {
    (c.x + dims.x * (c.y + dims.y * c.z)) as usize
}

/// Where a grid lies: its cells are cubes of side `cell` from `origin`,
/// `dims` of them, and every reach is grown by `margin`.
#[derive(Debug, Clone, Copy)]
struct Placement {
    origin: Vec3,
    cell: f32,
    dims: UVec3,
    margin: f32,
}

impl Placement {
    /// The first and last cell (clamped to the grid) of the box around a
    /// sphere.
    fn span(&self, p: Vec3, r: f32) -> (UVec3, UVec3) {
        let last = self.dims - UVec3::ONE;
        // Truncating a non-negative value is its floor (and, unlike `floor`
        // on x86-64's baseline, needs no call into libm).
        let corner = |q: Vec3| {
            ((q - self.origin) / self.cell)
                .max(Vec3::ZERO)
                .as_uvec3()
                .min(last)
        };
        (corner(p - r), corner(p + r))
    }
}

/// Where slab `slab` of `cells` cells starts in the cell table, and its z
/// layers (`layers_per_slab` of `layer` cells each; the last slab may be
/// shorter).
fn slab_layers(
    slab: usize,
    layers_per_slab: u32,
    layer: usize,
    cells: usize,
) -> (usize, Range<u32>) {
    let first = slab as u32 * layers_per_slab;
    let base = first as usize * layer;
    (base, first..first + (cells / layer) as u32)
}

/// Calls `visit(first, len, light)` for every row of cells (along x) in the
/// z layers `layers` that a bounded light's sphere (grown by the margin)
/// touches: the cells `first .. first + len` of the table, lights in order.
/// A cell touches the sphere when its nearest point is within the radius: in
/// a row `dy`, `dz` from the centre (0 inside), the cells whose x interval
/// meets `p.x ± w`, `w = sqrt(r² - dy² - dz²)`; no test per cell.
fn for_each_overlapping_row(
    lights: &[(Vec3, f32)],
    at: Placement,
    layers: Range<u32>,
    mut visit: impl FnMut(usize, usize, u32),
) {
    let Placement {
        origin,
        cell,
        dims,
        margin,
    } = at;
    for (i, &(p, r)) in lights.iter().enumerate() {
        if !is_bounded(r) {
            continue;
        }
        let r = r + margin;
        let (a, b) = at.span(p, r);
        for z in a.z.max(layers.start)..=b.z.min(layers.end.saturating_sub(1)) {
            let dz = gap(p.z, origin.z + z as f32 * cell, cell);
            for y in a.y..=b.y {
                let dy = gap(p.y, origin.y + y as f32 * cell, cell);
                let rest = r * r - dy * dy - dz * dz;
                if rest < 0.0 {
                    continue;
                }
                let w = rest.sqrt();
                // In cells from the grid's start; truncated once non-negative.
                let low = (p.x - w - origin.x) / cell;
                let high = (p.x + w - origin.x) / cell;
                if high < 0.0 {
                    continue;
                }
                let (x0, x1) = ((low.max(0.0) as u32).max(a.x), (high as u32).min(b.x));
                if x0 <= x1 {
                    let first = cell_index(UVec3::new(x0, y, z), dims);
                    visit(first, (x1 - x0 + 1) as usize, i as u32);
                }
            }
        }
    }
}

/// How far `p` is from the interval `[low, low + side]` (0 inside it).
fn gap(p: f32, low: f32, side: f32) -> f32 {
    (low - p).max(p - (low + side)).max(0.0)
}
