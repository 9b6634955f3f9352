//! Virgala et al. 2022's parallelogram biped on the preset:
//!
//! - `configuration/two_pass` and `configuration/exact`: one configuration
//!   solve on an 8° slope standing on the right foot with the left lifted
//!   (α from the CoG condition, β, v_L, v_P, limits, the pose in both
//!   frames, the CoG's deviation) — what the gait does at every sample;
//! - `loads/double`: one sample's actuator loads in double support (the
//!   least-effort split), static and with inertia;
//! - `gait/preset`: the preset gait (two steps, 1101 samples at 50 Hz) on
//!   an 8° slope: configurations, differences, loads, summary;
//! - `api/gait` and `api/turn`: the same through `core::api` as the server
//!   and the WASM bundle call it, with the four actuators (or the pad
//!   servo) sized and the response built.
//!
//! Medians on this machine are in the closing notes.

#![allow(clippy::unwrap_used)] // a bench's setup failing is a bench failing

use criterion::{Criterion, criterion_group, criterion_main};
use gaitlab_core::api::parallelogram::{parallelogram_gait, parallelogram_turn};
use gaitlab_core::api::{Cancel, Ctx};
use gaitlab_core::model::Side;
use gaitlab_core::parallelogram::gait::{GaitParams, gait};
use gaitlab_core::parallelogram::loads::{Contact, loads};
use gaitlab_core::parallelogram::{ConfigurationInput, Coordinates, Method, ParallelogramModel, configuration};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let model = ParallelogramModel::preset();
    let slope = 8f64.to_radians();
    let input = ConfigurationInput { x_p: 0.03, y_p: -0.02, v_z: 0.07, x_t: 0.03, slope, support: Side::Right };
    for (name, method) in [("two_pass", Method::TwoPass), ("exact", Method::Exact)] {
        c.bench_function(&format!("configuration/{name}"), |b| {
            b.iter(|| configuration(&model, black_box(&input), method).unwrap())
        });
    }
    let q = configuration(&model, &input, Method::Exact).unwrap().coordinates;
    let rates = Coordinates { alpha: 0.1, beta: -0.1, v_l: 0.01, v_p: 0.0 };
    c.bench_function("loads/double", |b| {
        b.iter(|| loads(&model, black_box(&q), &rates, &rates, slope, Contact::Double))
    });
    let params = GaitParams { slope, ..GaitParams::preset() };
    c.bench_function("gait/preset", |b| b.iter(|| gait(&model, black_box(&params), Cancel::never()).unwrap()));
    c.bench_function("api/gait", |b| {
        b.iter(|| {
            parallelogram_gait(
                serde_json::from_str(r#"{"slope_rad": 0.1396, "points": false}"#).unwrap(),
                &Ctx::detached(),
            )
            .unwrap()
        })
    });
    c.bench_function("api/turn", |b| {
        b.iter(|| parallelogram_turn(serde_json::from_str("{}").unwrap(), &Ctx::detached()).unwrap())
    });
}

criterion_group!(parallelogram, benches);
criterion_main!(parallelogram);
