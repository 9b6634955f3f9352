//! The parallelogram biped's per-sample calls — the configuration solve
//! (two-pass and exact, either stance, flat and sloped), the forward
//! kinematics and the actuator loads (single and double support) —
//! allocate nothing once the model is built, so the gait allocates only
//! its output. Counted with dhat's heap-testing mode in a process of its
//! own (`harness = false`), as the other allocation checks.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_core::model::Side;
use gaitlab_core::parallelogram::loads::{Contact, loads};
use gaitlab_core::parallelogram::{
    ConfigurationInput, Coordinates, Method, ParallelogramModel, configuration, forward,
};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

fn parallelogram_samples_allocate_nothing() {
    let _profiler = dhat::Profiler::builder().testing().build();
    let model = ParallelogramModel::preset();
    let mut checksum = 0.0;
    let sample = |k: usize| {
        let t = k as f64 * 0.01;
        let slope = 0.14 * (0.3 * t).sin();
        let (support, y_p, v_z) =
            if k.is_multiple_of(2) { (Side::Left, 0.01, 0.09) } else { (Side::Right, -0.01, 0.08) };
        let x_p = 0.03 * (0.5 * t).sin();
        let input =
            ConfigurationInput { x_p, y_p, v_z, x_t: if support == Side::Left { 0.0 } else { x_p }, slope, support };
        let method = if k.is_multiple_of(3) { Method::Exact } else { Method::TwoPass };
        let c = configuration(&model, &input, method).unwrap();
        let pose = forward(&model, c.coordinates, slope).unwrap();
        let rates = Coordinates { alpha: 0.1, beta: -0.1, v_l: 0.01, v_p: 0.0 };
        let contact = [Contact::Double, Contact::Left, Contact::Right][k % 3];
        let l = loads(&model, &c.coordinates, &rates, &rates, slope, contact);
        pose.ground.cog.x + l.quasi_static.alpha + c.cog_deviation
    };
    checksum += sample(0);
    let before = dhat::HeapStats::get();
    for k in 1..3000 {
        checksum += sample(k);
    }
    let after = dhat::HeapStats::get();
    dhat::assert_eq!(after.total_blocks, before.total_blocks);
    assert!(checksum.is_finite());
}

/// Runs the check (`harness = false`) and reports it in the harness's
/// format, so `./dev.sh test` counts it.
fn main() {
    parallelogram_samples_allocate_nothing();
    println!(
        "test parallelogram_samples_allocate_nothing ... ok\n\ntest result: ok. 1 passed; 0 failed; 0 ignored; 0 measured; 0 filtered out"
    );
}
