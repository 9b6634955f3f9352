//! CoM pattern generators on a synthetic straight walk at dt = 5 ms:
//! preview control and the ZMP QP, 10 steps (≈ 2 400 samples) and 100 steps
//! (≈ 20 400 samples), to check that the cost grows linearly with the plan.
//!
//! The walk: feet side by side at y = ±0.1 m, 0.2 × 0.1 m rectangular
//! soles, 0.2 m steps, 0.8 s single + 0.2 s double support (the ZMP moves
//! linearly between the feet), 1 s standing at each end; support polygons
//! are the sole in single support and the hull of both soles otherwise.

use criterion::{Criterion, criterion_group, criterion_main};
use gaitlab_core::STANDARD_GRAVITY;
use gaitlab_core::api::Cancel;
use gaitlab_core::gait::cart_table::{CartState, CartTable};
use gaitlab_core::gait::preview_control::{PreviewParams, preview_control};
use gaitlab_core::gait::zmp_qp::{SupportSchedule, ZmpQpParams, zmp_qp};
use gaitlab_core::stability::polygon::convex_hull;
use nalgebra::Point2;
use std::hint::black_box;

const DT: f64 = 0.005;
const STEP: f64 = 0.2;
const HALF_WIDTH: f64 = 0.1;
const SOLE: (f64, f64) = (0.2, 0.1);
const SINGLE: f64 = 0.8;
const DOUBLE: f64 = 0.2;

struct Walk {
    zmp_ref: Vec<[f64; 2]>,
    polygons: Vec<Vec<Point2<f64>>>,
    support: Vec<usize>,
}

fn sole(c: [f64; 2]) -> Vec<Point2<f64>> {
    let (hx, hy) = (SOLE.0 / 2.0, SOLE.1 / 2.0);
    vec![
        Point2::new(c[0] - hx, c[1] - hy),
        Point2::new(c[0] + hx, c[1] - hy),
        Point2::new(c[0] + hx, c[1] + hy),
        Point2::new(c[0] - hx, c[1] + hy),
    ]
}

fn hull(a: [f64; 2], b: [f64; 2]) -> Vec<Point2<f64>> {
    let mut pts = sole(a);
    pts.extend(sole(b));
    convex_hull(&pts)
}

/// Support foot i (1-based, the right one first) at x = STEP·(i − 1),
/// alternating sides; the last swing foot lands beside the last support.
fn walk(steps: usize) -> Walk {
    let side_y = |i: usize| if i % 2 == 1 { -HALF_WIDTH } else { HALF_WIDTH };
    let mut feet = vec![[0.0, HALF_WIDTH], [0.0, -HALF_WIDTH]];
    let mut supports = vec![[0.0, 0.0]];
    for i in 1..=steps {
        let foot = [STEP * (i - 1) as f64, side_y(i)];
        supports.push(foot);
        if i > 1 {
            feet.push(foot);
        }
    }
    let last = feet[feet.len() - 1];
    feet.push([last[0], -last[1]]);
    supports.push([last[0], 0.0]);
    let mut polygons = vec![hull(feet[0], feet[1])];
    let mut phases = vec![(SINGLE, supports[0], supports[0], 0), (DOUBLE, supports[0], supports[1], 0)];
    for i in 1..=steps {
        polygons.push(sole(supports[i]));
        phases.push((SINGLE, supports[i], supports[i], polygons.len() - 1));
        polygons.push(hull(supports[i], feet[i + 1]));
        phases.push((DOUBLE, supports[i], supports[i + 1], polygons.len() - 1));
    }
    phases.push((1.0, supports[steps + 1], supports[steps + 1], polygons.len() - 1));
    let mut w = Walk { zmp_ref: Vec::new(), polygons, support: Vec::new() };
    for (duration, from, to, polygon) in phases {
        let m = (duration / DT).round() as usize;
        for j in 0..m {
            let s = j as f64 / m as f64;
            w.zmp_ref.push([from[0] + s * (to[0] - from[0]), from[1] + s * (to[1] - from[1])]);
            w.support.push(polygon);
        }
    }
    w.zmp_ref.push(supports[steps + 1]);
    w.support.push(w.polygons.len() - 1);
    w
}

fn generators(c: &mut Criterion) {
    let cart = CartTable::new(DT, 0.8, STANDARD_GRAVITY).expect("cart table");
    let mut group = c.benchmark_group("generators");
    group.sample_size(10);
    for steps in [10, 100] {
        let w = walk(steps);
        let initial = CartState::at_rest(w.zmp_ref[0]);
        let n = w.zmp_ref.len();
        group.bench_function(format!("preview_control/{steps}_steps_{n}_samples"), |b| {
            b.iter(|| {
                preview_control(&cart, &PreviewParams::default(), black_box(&w.zmp_ref), &initial, Cancel::never())
                    .expect("ok")
            })
        });
        let support = SupportSchedule { polygons: &w.polygons, polygon_of_sample: &w.support };
        group.bench_function(format!("zmp_qp/{steps}_steps_{n}_samples"), |b| {
            b.iter(|| {
                zmp_qp(&cart, &ZmpQpParams::default(), black_box(&w.zmp_ref), &support, &initial, Cancel::never())
                    .expect("ok")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, generators);
criterion_main!(benches);
