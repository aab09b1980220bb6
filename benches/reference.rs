//! Shading calls per second of the CPU reference (`bevy_phong::reference`).
//!
//! ```text
//! cargo bench --bench reference
//! ```
//!
//! One call is the whole equation at one surface point: every light, every
//! term, clamped. Criterion reports the time per call; calls per second are
//! its inverse (and the "thrpt" line, in elements per second).

use std::hint::black_box;

use bevy::math::Vec3;
use bevy_phong::reference::{
    Light, LightKind, Lighting, SpecularModel, SurfaceMaterial, SurfacePoint, Toggles, shade,
};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn lights(count: usize) -> Vec<Light> {
    (0..count)
        .map(|i| {
            let kind = match i % 3 {
                0 => LightKind::Point,
                1 => LightKind::Directional,
                _ => LightKind::Spot,
            };
            let a = i as f32 * 0.7;
            Light {
                kind,
                position: Vec3::new(a.cos() * 4.0, 3.0, a.sin() * 4.0),
                direction: Vec3::new(-a.cos(), -2.0, -a.sin()).normalize(),
                ambient: Vec3::splat(0.02),
                diffuse: Vec3::splat(0.5),
                specular: Vec3::splat(0.5),
                attenuation: Vec3::new(1.0, 0.1, 0.02),
                spot_exponent: 4.0,
                spot_cos_cutoff: 0.7,
                ..Light::default()
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let material = SurfaceMaterial {
        specular_model: SpecularModel::Phong,
        ..SurfaceMaterial::default()
    };
    let lighting = Lighting {
        global_ambient: Vec3::splat(0.1),
        two_sided: false,
        toggles: Toggles::ALL_ON,
        ..Default::default()
    };
    let mut group = c.benchmark_group("shade");
    for count in [1, 8, 64] {
        let lights = lights(count);
        // 256 points on a tilted plane, so the branches vary.
        let points: Vec<SurfacePoint> = (0..256)
            .map(|i| SurfacePoint {
                position: Vec3::new(
                    (i % 16) as f32 * 0.3 - 2.4,
                    0.0,
                    (i / 16) as f32 * 0.3 - 2.4,
                ),
                normal: Vec3::new(0.1, 1.0, 0.05).normalize(),
                front_facing: true,
            })
            .collect();
        group.throughput(Throughput::Elements(points.len() as u64));
        group.bench_function(format!("{count} lights, 256 points"), |b| {
            b.iter(|| {
                let mut sum = Vec3::ZERO;
                for p in &points {
                    sum += shade(
                        black_box(&material),
                        black_box(&lights),
                        &lighting,
                        p,
                        Vec3::new(0.0, 3.0, 6.0),
                        Vec3::ONE,
                    );
                }
                sum
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
