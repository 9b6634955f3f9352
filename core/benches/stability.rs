//! Checking 10⁶ ZMP samples against their support polygons (a walk's
//! worth: 21 polygons, single-support soles and double-support hulls, a
//! ZMP wandering around the polygon centres).

use criterion::{Criterion, criterion_group, criterion_main};
use gaitlab_core::api::Cancel;
use gaitlab_core::stability::polygon::convex_hull;
use gaitlab_core::stability::zmp_check::check_series;
use nalgebra::Point2;
use std::hint::black_box;

fn polygons() -> Vec<Vec<Point2<f64>>> {
    let sole = |x: f64, y: f64| {
        vec![
            Point2::new(x - 0.09, y - 0.06),
            Point2::new(x + 0.15, y - 0.06),
            Point2::new(x + 0.15, y + 0.06),
            Point2::new(x - 0.09, y + 0.06),
        ]
    };
    (0..21)
        .map(|i| {
            let x = 0.1 * i as f64;
            if i % 2 == 0 {
                let mut both = sole(x, 0.12);
                both.extend(sole(x + 0.1, -0.12));
                convex_hull(&both)
            } else {
                sole(x, if i % 4 == 1 { 0.12 } else { -0.12 })
            }
        })
        .collect()
}

fn stability(c: &mut Criterion) {
    let polygons = polygons();
    let n = 1_000_000;
    let of_sample: Vec<usize> = (0..n).map(|k| k * polygons.len() / n).collect();
    let points: Vec<Point2<f64>> = (0..n)
        .map(|k| {
            let t = k as f64 * 1e-4;
            let i = of_sample[k];
            Point2::new(0.1 * i as f64 + 0.03 + 0.1 * (7.0 * t).sin(), 0.08 * (3.0 * t).cos())
        })
        .collect();
    let mut group = c.benchmark_group("zmp_check");
    group.sample_size(10);
    group.bench_function("1e6_samples", |b| {
        b.iter(|| black_box(check_series(&points, &of_sample, &polygons, Some(0.02), Cancel::never())))
    });
    group.finish();
}

criterion_group!(benches, stability);
criterion_main!(benches);
