//! The light grid: cells list every light that can reach into them, checked
//! against a brute-force distance test, and its buffer layout by hand.

use bevy::math::{UVec3, Vec3};
use bevy_phong::tools::gpu::{LightGrid, LightGridLimits};

/// A small deterministic generator (a 64-bit LCG), so the test needs no crate.
struct Lcg(u64);

impl Lcg {
    /// Uniform in `[0, 1)`.
    fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    fn range(&mut self, low: f32, high: f32) -> f32 {
        low + (high - low) * self.next()
    }

    fn point(&mut self, low: f32, high: f32) -> Vec3 {
        Vec3::new(
            self.range(low, high),
            self.range(low, high),
            self.range(low, high),
        )
    }
}

/// Checks, at `samples` random points, that the lights a point considers are
/// all different and include every light whose sphere holds the point;
/// returns the mean number considered.
fn assert_complete(
    grid: &LightGrid,
    lights: &[(Vec3, f32)],
    rng: &mut Lcg,
    low: f32,
    high: f32,
    samples: usize,
) -> f64 {
    let mut considered = 0usize;
    for _ in 0..samples {
        let p = rng.point(low, high);
        let mut listed = grid.lights_at(p);
        considered += listed.len();
        listed.sort_unstable();
        assert!(
            listed.windows(2).all(|w| w[0] != w[1]),
            "a light listed twice at {p}"
        );
        for (i, &(position, reach)) in lights.iter().enumerate() {
            if position.distance(p) <= reach {
                assert!(
                    listed.binary_search(&(i as u32)).is_ok(),
                    "light {i} at {position} reaches {reach} and lights {p} \
                     (distance {}), but the grid leaves it out",
                    position.distance(p)
                );
            }
        }
    }
    considered as f64 / samples as f64
}

/// The default limits, but a grid for even one bounded light.
fn small_scene_limits(lights: usize) -> LightGridLimits {
    LightGridLimits {
        min_bounded_lights: 1,
        ..LightGridLimits::for_lights(lights)
    }
}

#[test]
fn two_bulbs_and_a_sun_by_hand() {
    // Bulbs of reach 1 at x = 0 and x = 10, a sun (reach infinite) and a
    // bulb of reach 0 (it lights nothing).
    let lights = [
        (Vec3::ZERO, 1.0),
        (Vec3::new(10.0, 0.0, 0.0), 1.0),
        (Vec3::new(5.0, 0.0, 0.0), f32::INFINITY),
        (Vec3::new(3.0, 0.0, 0.0), 0.0),
    ];
    let mut grid = LightGrid::default();
    grid.rebuild(&lights, small_scene_limits(4));
    assert_ne!(grid.dims, UVec3::ZERO, "two bulbs 10 apart make a grid");
    assert_eq!(grid.global, vec![2]);
    assert_eq!(grid.lights_at(Vec3::new(0.5, 0.0, 0.0)), vec![2, 0]);
    assert_eq!(grid.lights_at(Vec3::new(10.0, 0.5, 0.0)), vec![2, 1]);
    // Halfway, 5 from both bulbs: only the sun. Far outside the grid: the sun.
    assert_eq!(grid.lights_at(Vec3::new(5.0, 0.0, 0.0)), vec![2]);
    assert_eq!(grid.lights_at(Vec3::splat(1000.0)), vec![2]);
    assert_eq!(grid.lights_at(Vec3::splat(f32::NAN)), vec![2]);
}

#[test]
fn no_bounded_light_or_one_cell_means_no_grid() {
    let mut grid = LightGrid::default();
    let suns = [(Vec3::ZERO, f32::INFINITY), (Vec3::ONE, f32::MAX)];
    grid.rebuild(&suns, LightGridLimits::for_lights(2));
    assert_eq!(grid.dims, UVec3::ZERO);
    // No grid: every light, in order.
    assert_eq!(grid.lights_at(Vec3::ZERO), vec![0, 1]);
    // Room for one cell only: that cell would list every light, which is
    // what looping over all of them does without a grid.
    let limits = LightGridLimits {
        max_cells: 1,
        ..small_scene_limits(1)
    };
    grid.rebuild(&[(Vec3::ZERO, 1.0)], limits);
    assert_eq!(grid.dims, UVec3::ZERO, "one cell allowed: no grid");
    assert_eq!(grid.lights_at(Vec3::ZERO), vec![0]);
    // By default, 15 bounded lights get no grid, 16 do.
    let bulbs: Vec<(Vec3, f32)> = (0..16).map(|i| (Vec3::X * (4 * i) as f32, 1.0)).collect();
    grid.rebuild(&bulbs[..15], LightGridLimits::for_lights(16));
    assert_eq!(grid.dims, UVec3::ZERO);
    grid.rebuild(&bulbs, LightGridLimits::for_lights(16));
    assert_ne!(grid.dims, UVec3::ZERO);
}

#[test]
fn every_light_that_reaches_a_point_is_listed_for_it() {
    let mut rng = Lcg(7);
    // 500 small bulbs in a box of side 40, 20 suns / unbounded bulbs, 10
    // bulbs with a large reach and 5 that light nothing.
    let mut lights: Vec<(Vec3, f32)> = (0..500)
        .map(|_| (rng.point(-20.0, 20.0), rng.range(0.2, 3.0)))
        .collect();
    lights.extend((0..20).map(|_| (rng.point(-20.0, 20.0), f32::INFINITY)));
    lights.extend((0..10).map(|_| (rng.point(-20.0, 20.0), rng.range(10.0, 30.0))));
    lights.extend((0..5).map(|_| (rng.point(-20.0, 20.0), 0.0)));
    let mut grid = LightGrid::default();
    grid.rebuild(&lights, LightGridLimits::for_lights(lights.len()));
    assert_ne!(grid.dims, UVec3::ZERO);
    // Inside the lights' box and well outside it.
    let mean = assert_complete(&grid, &lights, &mut rng, -25.0, 25.0, 20_000);
    // A point is lit by about 20 + 10 * (share of the box a big reach covers)
    // + 500 * (4/3 pi 1.6^3 / 40^3) ~ 20 + 5 + 0.1 lights; the grid must list
    // far fewer than all 535.
    println!(
        "mean lights considered per point: {mean:.1} of {}",
        lights.len()
    );
    assert!(mean < 100.0, "mean {mean}");
}

#[test]
fn a_grid_that_would_overflow_its_buffer_gets_coarser_and_stays_complete() {
    let mut rng = Lcg(11);
    let lights: Vec<(Vec3, f32)> = (0..200)
        .map(|_| (rng.point(-10.0, 10.0), rng.range(1.0, 4.0)))
        .collect();
    let limits = LightGridLimits {
        max_cells: 512,
        max_indices: 2_000,
        ..LightGridLimits::for_lights(200)
    };
    let mut grid = LightGrid::default();
    grid.rebuild(&lights, limits);
    let cells = grid.dims.x * grid.dims.y * grid.dims.z;
    assert!(cells <= 512, "{cells} cells");
    assert!(
        grid.indices.len() <= 2_000,
        "{} indices",
        grid.indices.len()
    );
    assert_complete(&grid, &lights, &mut rng, -15.0, 15.0, 5_000);
    let mut words = Vec::new();
    grid.to_words(&mut words, 100);
    assert!(words.len() <= limits.buffer_words());
}

#[test]
fn the_buffer_layout_by_hand() {
    // In the light buffer's order: a point light of reach 1 at x = 0, a
    // sun, a spot light of reach 1 at x = 10.
    let lights = [
        (Vec3::ZERO, 1.0),
        (Vec3::ZERO, f32::INFINITY),
        (Vec3::new(10.0, 0.0, 0.0), 1.0),
    ];
    let limits = LightGridLimits {
        max_cells: 8,
        max_indices: 16,
        ..small_scene_limits(3)
    };
    let mut grid = LightGrid::default();
    grid.rebuild(&lights, limits);
    // Box (-1, -1, -1) to (11, 1, 1) (plus a margin m = 1e-3 * side + 1e-5 * 11,
    // under 0.004), volume 12 * 2 * 2 = 48, 8 cells: side cbrt(6) = 1.817
    // (more than a quarter of the mean reach, 0.25). The estimated lists,
    // 2 balls of radius 1: 2 + 6 * 2 / c + 3 pi * 2 / c^2 + (4 pi / 3) * 2 / c^3,
    // are 15.7 at c = 1.817, over 0.9 * 16 = 14.4; 13.8 at c * 1.1 = 1.999.
    // Then ceil(12.006 / 1.999) = 7 by ceil(2.006 / 1.999) = 2 by 2 = 28 cells:
    // too many; side * 1.5 = 2.998: 5 x 1 x 1 cells. Measured from the origin
    // (-1 - m), light 0 spans [0, 2 + 2m]: cell 0; light 2 spans [10 + m,
    // 12 + m], cells 3 ([8.99, 11.99)) and 4.
    assert_eq!(grid.dims, UVec3::new(5, 1, 1));
    let mut words = Vec::new();
    // Light 0 is the one point light.
    grid.to_words(&mut words, 1);
    // The words in use: the table (3 * 5), the global list (1), the cells'
    // lists (1 + 1 + 1) = 19, under the buffer's 3 * 8 cells + 3 lights + 16
    // indices = 43 words.
    assert_eq!(limits.buffer_words(), 43);
    assert_eq!(words.len(), 19);
    // Cell table (offset, point lights, spot lights) of the 5 cells, offsets
    // from the buffer's start: the global list at 15, then the lists of
    // cells 0 (the point light), 3 and 4 (the spot light).
    assert_eq!(
        &words[..15],
        &[16, 1, 0, 17, 0, 0, 17, 0, 0, 17, 0, 1, 18, 0, 1]
    );
    assert_eq!(grid.global_offset(), 15);
    assert_eq!(&words[15..19], &[1, 0, 2, 2]);
}

/// Lights walked against lights that reach, per point, for bulbs laid out as
/// the benchmark's (a square grid of spacing `s` over 20 × 20 at height
/// `s + 0.8`, reaching `3 s`), at random points of the slab under them
/// (0 ≤ y ≤ 0.8, where the benchmark's spheres are): the grid's lists against
/// a brute-force distance test.
fn walked_and_reaching(count: usize) -> (f64, f64) {
    let side = (count as f32).sqrt().ceil();
    let spacing = 20.0 / side;
    let reach = 3.0 * spacing;
    let lights: Vec<(Vec3, f32)> = (0..count)
        .map(|i| {
            let (x, z) = ((i % side as usize) as f32, (i / side as usize) as f32);
            let p = Vec3::new(
                -10.0 + spacing * (x + 0.5),
                0.8 + spacing,
                -10.0 + spacing * (z + 0.5),
            );
            (p, reach)
        })
        .collect();
    let mut grid = LightGrid::default();
    grid.rebuild(&lights, LightGridLimits::for_lights(count.max(1024)));
    let mut rng = Lcg(7);
    let (mut walked, mut reaching, samples) = (0usize, 0usize, 4000);
    for _ in 0..samples {
        let p = Vec3::new(
            rng.range(-10.0, 10.0),
            rng.range(0.0, 0.8),
            rng.range(-10.0, 10.0),
        );
        walked += grid.lights_at(p).len();
        reaching += lights.iter().filter(|(l, r)| l.distance(p) <= *r).count();
    }
    (
        walked as f64 / samples as f64,
        reaching as f64 / samples as f64,
    )
}

#[test]
fn a_point_walks_at_most_twice_the_lights_that_reach_it() {
    // Issue 12's bound for the benchmark's layout. With cells half the reach
    // wide and 64 indices per light (the grid before it) 1024 lights gave
    // 50.7 walked for 18.2 reaching (2.8 times); cells down to a quarter of
    // the reach, 64 cells and 384 indices per light: 33.8 for 18.2.
    for count in [64, 256, 1024] {
        let (walked, reaching) = walked_and_reaching(count);
        assert!(reaching > 5.0, "{count} lights: {reaching} reach a point");
        assert!(
            walked <= 2.0 * reaching,
            "{count} lights: {walked:.1} walked for {reaching:.1} reaching"
        );
    }
}

/// Every cell's list against a brute-force test of that cell: it holds each
/// light whose sphere touches the cell's box, holds none whose sphere
/// (grown by a hundredth of a cell, the grid's float margin) misses it, and
/// is in light order. Enough lights that the grid is built in slabs of z
/// layers on the task pool, so that a slab's lists put at another slab's
/// place, or a light cut off at a slab's edge, fail here.
fn assert_every_cell_exact(grid: &LightGrid, lights: &[(Vec3, f32)]) {
    assert_ne!(grid.dims, UVec3::ZERO, "no grid");
    let side = 1.0 / grid.inverse_cell_size;
    let slack = 0.01 * side;
    let d = grid.dims;
    let mut listed_total = 0;
    for z in 0..d.z {
        for y in 0..d.y {
            for x in 0..d.x {
                let low = grid.origin + UVec3::new(x, y, z).as_vec3() * side;
                let high = low + Vec3::splat(side);
                let c = (x + d.x * (y + d.y * z)) as usize;
                let [start, len] = grid.cells[c];
                let list = &grid.indices[start as usize..(start + len) as usize];
                listed_total += list.len();
                assert!(
                    list.windows(2).all(|w| w[0] < w[1]),
                    "cell {c}: not in light order: {list:?}"
                );
                for (i, &(p, r)) in lights.iter().enumerate() {
                    // The distance from the light to the box's nearest point.
                    let gap = p.clamp(low, high).distance(p);
                    // Suns (an infinite or `f32::MAX` reach) are on the global
                    // list, not in the cells.
                    let bounded = r > 0.0 && r.is_finite() && r != f32::MAX;
                    let touches = bounded && gap <= r;
                    let near = bounded && gap <= r + slack;
                    let on_list = list.contains(&(i as u32));
                    assert!(
                        !touches || on_list,
                        "cell {c} ({x}, {y}, {z}): light {i} touches it, not listed"
                    );
                    assert!(
                        near || !on_list,
                        "cell {c} ({x}, {y}, {z}): light {i} listed, {gap} away, reach {r}"
                    );
                }
            }
        }
    }
    // The lists are the cells' lists, one after the other, and nothing else.
    assert_eq!(listed_total, grid.indices.len());
}

#[test]
fn a_grid_built_in_slabs_lists_exactly_the_lights_touching_each_cell() {
    let mut rng = Lcg(23);
    // 600 bulbs in a flat box (few z layers: fewer layers than slabs), and
    // 600 spread over a tall one (many layers, most slabs hold several),
    // each with a few suns and dark bulbs among them.
    let mut flat: Vec<(Vec3, f32)> = (0..600)
        .map(|_| {
            let p = rng.point(-30.0, 30.0);
            (Vec3::new(p.x, p.y, 0.1 * p.z), rng.range(0.5, 2.5))
        })
        .collect();
    flat.extend((0..3).map(|_| (rng.point(-1.0, 1.0), f32::INFINITY)));
    flat.extend((0..3).map(|_| (rng.point(-1.0, 1.0), 0.0)));
    let mut tall: Vec<(Vec3, f32)> = (0..600)
        .map(|_| {
            let p = rng.point(-10.0, 10.0);
            (Vec3::new(p.x, p.y, 4.0 * p.z), rng.range(0.5, 3.0))
        })
        .collect();
    tall.push((Vec3::ZERO, f32::MAX));
    let mut grid = LightGrid::default();
    for lights in [&flat, &tall] {
        grid.rebuild(lights, LightGridLimits::for_lights(lights.len()));
        println!(
            "{} lights: {} cells, {} indices",
            lights.len(),
            grid.cells.len(),
            grid.indices.len()
        );
        assert_every_cell_exact(&grid, lights);
        let global: Vec<u32> = lights
            .iter()
            .enumerate()
            .filter(|(_, (_, r))| !r.is_finite() || *r == f32::MAX)
            .map(|(i, _)| i as u32)
            .collect();
        assert_eq!(grid.global, global);
    }
    // Rebuilt into the same storage, then from scratch on one thread: the
    // same grid.
    grid.rebuild(&flat, LightGridLimits::for_lights(flat.len()));
    let mut one_thread = LightGrid::default();
    let limits = LightGridLimits {
        min_parallel_lights: u32::MAX,
        ..LightGridLimits::for_lights(flat.len())
    };
    one_thread.rebuild(&flat, limits);
    assert_eq!(grid, one_thread);
}

#[test]
fn the_uniform_buffers_grid_fits_its_16_kib() {
    // 768 cells (3 words each: 2304), 128 lights on the global list at
    // most, and 4096 - 2304 - 128 = 1664 indices: 4096 words, 16 384 bytes.
    let limits = LightGridLimits::for_uniform_buffer(128);
    assert_eq!(
        (limits.max_cells, limits.max_lights, limits.max_indices),
        (768, 128, 1664)
    );
    assert_eq!(limits.buffer_words(), 4096);
    // More lights than the buffer holds: 128 of them.
    assert_eq!(LightGridLimits::for_uniform_buffer(1000), limits);
    // 128 bulbs on an 8 x 4 x 4 lattice 2 apart, reach 1.5: a grid, within
    // the limits, and complete.
    let lights: Vec<(Vec3, f32)> = (0..128)
        .map(|i| {
            let at = Vec3::new((i % 8) as f32, (i / 8 % 4) as f32, (i / 32) as f32);
            (2.0 * at, 1.5)
        })
        .collect();
    let mut grid = LightGrid::default();
    grid.rebuild(&lights, limits);
    assert_ne!(grid.dims, UVec3::ZERO);
    assert!(grid.cells.len() <= 768 && grid.indices.len() <= 1664);
    let mut words = Vec::new();
    grid.to_words(&mut words, 128);
    assert!(words.len() <= 4096);
    assert_complete(&grid, &lights, &mut Lcg(5), -2.0, 16.0, 5_000);
}

#[test]
fn max_lights_keeps_both_buffers_within_a_binding() {
    use bevy_phong::render::{GUARANTEED_STORAGE_BINDING_BYTES, max_lights_within};
    // The grid's buffer is the larger: 3 max_cells + n + max_indices words,
    // max_cells = clamp(64 n, 16 384, 2^20), max_indices = max(384 n, 65 536).
    // In 128 MiB = 33 554 432 words, for large n: 3 x 2^20 + 385 n <=
    // 33 554 432, n <= 30 408 704 / 385 = 78 983.6 (the lights' own buffer,
    // 160 + 96 n bytes, is 7.6 MB then).
    assert_eq!(GUARANTEED_STORAGE_BINDING_BYTES, 134_217_728);
    assert_eq!(max_lights_within(GUARANTEED_STORAGE_BINDING_BYTES), 78_983);
    // In 1 MiB = 262 144 words: 3 x 64 n + n + 384 n = 577 n <= 262 144,
    // n <= 454.3 (454: 261 958 words; 455: 262 535).
    assert_eq!(max_lights_within(1 << 20), 454);
    // Less than the smallest grid (3 x 16 384 + 65 536 words): none.
    assert_eq!(max_lights_within(1000), 0);
}
