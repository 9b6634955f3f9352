//! The memory a solve reserves before it starts (`api::memory`) bounds the
//! heap it then uses, and is not far above it: the server admits solves by
//! this estimate, so an estimate below the peak would let the solves in
//! flight exceed the server's budget, and one far above it would turn work
//! away for nothing.
//!
//! Each case runs in a child process of its own (this binary, run with
//! `--case N`), where dhat measures the peak heap of the one call; the
//! call's context records what the operation reserved. The cases are each
//! sized operation at a small and a large size, on the presets. Bound:
//! `peak ≤ estimate ≤ 3 × peak + FIXED_BYTES`: the estimate is a sum of
//! worst cases per sample and per number (the longest JSON number, the
//! reply string's doubling), and the fixed term covers what small solves
//! hold whatever their size.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_core::api::memory::FIXED_BYTES;
use gaitlab_core::api::{self, Cancel, Ctx, Refused, SolveMemory};
use serde_json::{Value, json};
use std::sync::atomic::{AtomicU64, Ordering};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

/// Grants every reservation and adds up what was asked.
struct Recorder(AtomicU64);

impl SolveMemory for Recorder {
    fn reserve(&self, bytes: u64, _: &Cancel) -> Result<(), Refused> {
        self.0.fetch_add(bytes, Ordering::Relaxed);
        Ok(())
    }
}

type Op = fn(&[u8], &Ctx) -> api::Reply;

/// A walk of `steps` steps on a preset (FORREST, 0.7 m CoM, or the
/// smaller ITU biped).
fn plan(robot: &str, steps: usize) -> Value {
    let (length, width, height) = if robot == "forrest" { (0.2, 0.24, 0.7) } else { (0.1, 0.12, 0.45) };
    json!({"robot": {"preset": robot}, "com_height_m": height, "walk": {"steps": steps, "step_length_m": length,
        "step_width_m": width, "single_support_s": 0.8, "double_support_s": 0.2}})
}

fn with(mut v: Value, key: &str, value: Value) -> Value {
    v[key] = value;
    v
}

fn cases() -> Vec<(String, Value, Op)> {
    let mut c: Vec<(String, Value, Op)> = Vec::new();
    for steps in [4, 40] {
        c.push((format!("gait plan, lipm, {steps} steps"), plan("forrest", steps), |b, x| {
            api::call(b, x, api::gait_plan)
        }));
        let newton = json!({"method": "newton"});
        for robot in ["forrest", "itu-biped"] {
            c.push((
                format!("gait plan with Newton CoM IK, {robot}, {steps} steps"),
                with(plan(robot, steps), "com_ik", newton.clone()),
                |b, x| api::call(b, x, api::gait_plan),
            ));
        }
    }
    for steps in [3, 10] {
        c.push((
            format!("gait plan, zmp_qp, {steps} steps"),
            with(plan("forrest", steps), "generator", json!({"type": "zmp_qp"})),
            |b, x| api::call(b, x, api::gait_plan),
        ));
    }
    for n in [100, 20_000] {
        let targets: Vec<Value> = (0..n).map(|i| json!([0.01, 0.0001 * (i % 100) as f64, 0.68])).collect();
        c.push((
            format!("CoM IK, {n} targets"),
            json!({"robot": {"preset": "forrest"}, "ik": {"method": "newton"}, "com_m": targets,
                   "left_sole": {"xyz_m": [0.0, 0.12, 0.0]}, "right_sole": {"xyz_m": [0.0, -0.12, 0.0]}}),
            |b, x| api::call(b, x, api::com_ik),
        ));
    }
    for steps in [4, 20] {
        let p = plan("forrest", steps);
        let sized = json!({"plan": p, "joints": [{"joints": ["l_knee"], "actuator": "forrest_knee"}]});
        c.push((format!("sizing, {steps} steps"), sized, |b, x| api::call(b, x, api::size_actuators)));
        c.push((format!("multibody ZMP, {steps} steps"), json!({"plan": p}), |b, x| {
            api::call(b, x, api::multibody_zmp)
        }));
        c.push((format!("inverse dynamics, {steps} steps"), json!({"plan": p}), |b, x| {
            api::call(b, x, api::inverse_dynamics)
        }));
        c.push((format!("ZMP check, {steps} steps"), json!({"plan": p}), |b, x| api::call(b, x, api::zmp_check)));
        c.push((format!("parallelogram gait, {steps} steps"), json!({"steps": steps}), |b, x| {
            api::call(b, x, api::parallelogram::parallelogram_gait)
        }));
    }
    c
}

/// Runs case `i` under dhat: prints its peak heap and its reservation.
fn measure(i: usize) {
    let (name, body, op) = cases().swap_remove(i);
    let bytes = serde_json::to_vec(&body).unwrap();
    drop(body);
    let recorder = Recorder(AtomicU64::new(0));
    let _profiler = dhat::Profiler::builder().testing().build();
    let reply = op(&bytes, &Ctx::detached().with_memory(&recorder));
    let peak = dhat::HeapStats::get().max_bytes;
    assert_eq!(reply.status, 200, "{name}: {}", reply.body);
    println!("{} {peak}", recorder.0.load(Ordering::Relaxed));
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--case") {
        measure(args[i + 1].parse().unwrap());
        return;
    }
    let mut failed = Vec::new();
    for (i, (name, _, _)) in cases().iter().enumerate() {
        let out = std::process::Command::new(&args[0]).args(["--case", &i.to_string()]).output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        let nums: Vec<u64> = text.split_whitespace().filter_map(|w| w.parse().ok()).collect();
        let [estimate, peak] = nums[..] else {
            failed.push(format!("{name}: {text} {}", String::from_utf8_lossy(&out.stderr)));
            continue;
        };
        let ok = peak <= estimate && estimate <= 3 * peak + FIXED_BYTES;
        println!(
            "{} {name}: peak {:.2} MB, estimate {:.2} MB ({:.2}×)",
            if ok { "ok  " } else { "FAIL" },
            peak as f64 / 1e6,
            estimate as f64 / 1e6,
            estimate as f64 / peak as f64
        );
        if !ok {
            failed.push(name.clone());
        }
    }
    assert!(failed.is_empty(), "estimates out of bounds: {failed:?}");
}
