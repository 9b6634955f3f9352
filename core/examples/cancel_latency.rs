//! How long after its token is set each long request stops: the worst
//! cases the caps of `core::api::limits` allow, run through `api::call` as
//! the server runs them, cancelled after several delays; prints the longest
//! wait per case. Run it in release:
//!
//! ```text
//! cargo run --release -p gaitlab-core --example cancel_latency [CASE …]
//! ```
//!
//! `--full` also times each case uncancelled (minutes). Besides the wall
//! clock it reports the CPU time the solving thread spent between the
//! token and its return (Linux's `/proc/…/schedstat`), which does not grow
//! with the machine's load.

use gaitlab_core::api::{self, Cancel, Ctx, NoClock, Reply};
use serde_json::{Value, json};
use std::time::{Duration, Instant};

type Op = fn(&[u8], &Ctx) -> Reply;

struct Case {
    name: &'static str,
    body: Value,
    op: Op,
    /// When to set the token after the call starts \[ms\].
    delays_ms: &'static [u64],
}

fn walk(steps: usize) -> Value {
    json!({"steps": steps, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2})
}

fn plan(generator: Value, steps: usize, dt: f64) -> Value {
    json!({"robot": {"preset": "forrest"}, "walk": walk(steps), "com_height_m": 0.7, "dt_s": dt, "generator": generator})
}

fn sway(n: usize, amplitude: f64) -> Vec<[f64; 3]> {
    (0..n).map(|k| [0.03, if k % 2 == 0 { amplitude } else { -amplitude }, 0.7]).collect()
}

fn com_ik(ik: Value, com: Vec<[f64; 3]>) -> Value {
    json!({"robot": {"preset": "forrest"}, "ik": ik, "left_sole": {"xyz_m": [0.0, 0.12, 0.0]},
           "right_sole": {"xyz_m": [0.0, -0.12, 0.0]}, "com_m": com})
}

/// The base position that solves `com_ik`'s first target (Newton), to
/// start a fine-stepped CCGD on its solution.
fn solved_base(com: [f64; 3]) -> Value {
    let body = serde_json::to_vec(&com_ik(json!({"method": "newton"}), vec![com])).expect("json");
    let r = api::call(&body, &Ctx::detached(), api::com_ik);
    let v: Value = serde_json::from_str(&r.body).expect("a reply");
    v["results"][0]["base_m"].clone()
}

fn cases() -> Vec<Case> {
    const EARLY: &[u64] = &[5, 20, 50, 200, 1000];
    let walk_290 = plan(json!({"type": "lipm"}), 290, 0.005);
    let polygon: Vec<[f64; 2]> = (0..256)
        .map(|i| {
            let a = i as f64 / 256.0 * std::f64::consts::TAU;
            [0.1 * a.cos(), 0.1 * a.sin()]
        })
        .collect();
    // Inputs that come as data are as large as the server's default body
    // cap (2 MiB) allows: parsing them is not interrupted.
    let points: Vec<[f64; 2]> = (0..100_000).map(|k| [(k % 200) as f64 * 0.001 - 0.1, 0.0]).collect();
    let reading = json!({"left": {"force_n": [2.0, 0.0, 150.0], "torque_nm": [0.5, -3.0, 0.1]},
                         "right": {"force_n": [-2.0, 0.0, 160.0], "torque_nm": [-0.4, -2.5, 0.0]}});
    vec![
        Case {
            // Targets 0.18 mm apart at a 1 µm step and tolerance: each takes
            // about 240 of its 257 iterations (the most that fit 60,000
            // targets in the work cap).
            name: "com_ik ccgd, 60,000 targets at a 1 µm step, 257 iterations",
            body: {
                let mut b = com_ik(
                    json!({"method": "ccgd", "step_m": 1e-6, "tolerance_m": 1e-6, "max_iterations": 257}),
                    sway(60_000, 0.00009),
                );
                b["initial_base_m"] = solved_base([0.03, 0.00009, 0.7]);
                b
            },
            op: |b, c| api::call(b, c, api::com_ik),
            delays_ms: EARLY,
        },
        Case {
            name: "com_ik ccgd, 155 targets 7.4 cm apart at a 1 µm step, 100,000 iterations (the work cap)",
            body: com_ik(json!({"method": "ccgd", "step_m": 1e-6, "max_iterations": 100_000}), sway(155, 0.037)),
            op: |b, c| api::call(b, c, api::com_ik),
            delays_ms: EARLY,
        },
        Case {
            name: "com_ik newton, 60,000 targets",
            body: com_ik(json!({"method": "newton"}), sway(60_000, 0.01)),
            op: |b, c| api::call(b, c, api::com_ik),
            delays_ms: &[5, 20, 50, 100, 200, 400],
        },
        Case {
            name: "gait zmp_qp, 2,401 samples (10 steps at 5 ms)",
            body: plan(json!({"type": "zmp_qp"}), 10, 0.005),
            op: |b, c| api::call(b, c, api::gait_plan),
            delays_ms: &[2, 5, 10, 15, 20, 25, 30, 40, 50, 60, 70, 80, 100, 150, 200],
        },
        Case {
            name: "gait preview_control, 58,401 samples, 400 s horizon",
            body: plan(json!({"type": "preview_control", "preview_horizon_s": 400.0}), 290, 0.005),
            op: |b, c| api::call(b, c, api::gait_plan),
            delays_ms: EARLY,
        },
        Case {
            name: "gait lipm, 58,401 samples (the reply's serialisation)",
            body: walk_290.clone(),
            op: |b, c| api::call(b, c, api::gait_plan),
            delays_ms: &[10, 20, 30, 40, 60],
        },
        Case {
            name: "inverse dynamics, 58,401-sample plan (Newton IK, RNEA, contact QP)",
            body: json!({"plan": walk_290.clone()}),
            op: |b, c| api::call(b, c, api::inverse_dynamics),
            delays_ms: &[50, 200, 500, 1000, 1500],
        },
        Case {
            name: "multibody ZMP, 58,401-sample plan",
            body: json!({"plan": walk_290.clone()}),
            op: |b, c| api::call(b, c, api::multibody_zmp),
            delays_ms: &[50, 200, 300],
        },
        Case {
            name: "sizing, 58,401-sample plan, no series",
            body: json!({"plan": walk_290.clone(), "series": false}),
            op: |b, c| api::call(b, c, api::size_actuators),
            delays_ms: &[50, 500, 1000, 1500, 2000],
        },
        Case {
            name: "push with find_limit, 58,401-sample plan",
            body: json!({"plan": plan(json!({"type": "extended_capture_point"}), 290, 0.005),
                         "push": {"impulse_ns": 5.0, "direction_rad": 1.5, "t_s": 200.0}, "find_limit": true}),
            op: |b, c| api::call(b, c, api::push_test),
            delays_ms: &[20, 50, 100],
        },
        Case {
            name: "zmp_check, 100,000 points, a 256-vertex polygon",
            body: json!({"points": {"points_m": points, "polygons_m": [polygon]}}),
            op: |b, c| api::call(b, c, api::zmp_check),
            delays_ms: &[50, 200, 400, 800],
        },
        Case {
            name: "ft_zmp, 14,000 readings with mu",
            body: json!({"setup": {"mu": 0.8}, "readings": vec![reading; 14_000]}),
            op: |b, c| api::call(b, c, api::ft_zmp),
            delays_ms: &[50, 200, 400],
        },
        Case {
            name: "parallelogram gait, 60 steps, 59,460 samples, exact, no points",
            body: json!({"steps": 60, "dt_s": 0.0111, "method": "exact", "points": false}),
            op: |b, c| api::call(b, c, api::parallelogram::parallelogram_gait),
            delays_ms: &[20, 100, 300, 600],
        },
        Case {
            name: "parallelogram turn, 99,502 samples",
            body: json!({"duration_s": 2.0, "dt_s": 0.0000201}),
            op: |b, c| api::call(b, c, api::parallelogram::parallelogram_turn),
            delays_ms: &[5, 20, 40],
        },
        Case {
            name: "drive ankle grid, 200 × 200 poses",
            body: json!({"drive": {"type": "parallel_ankle"}, "range": [-0.5, 0.5], "samples": 200,
                         "actuator_limits": {"effort": 1.0, "speed": 10.0}}),
            op: |b, c| api::call(b, c, api::evaluate_drive),
            delays_ms: &[5, 20, 40],
        },
    ]
}

/// CPU time a thread has run \[ns\] (Linux's schedstat), so that the
/// numbers do not depend on what else the machine runs.
fn cpu_ns(thread: &str) -> Option<u64> {
    std::fs::read_to_string(format!("{thread}/schedstat")).ok()?.split_whitespace().next()?.parse().ok()
}

/// The solving thread's `/proc` directory.
fn this_thread() -> String {
    std::fs::read_link("/proc/thread-self")
        .map(|p| format!("/proc/{}", p.display()))
        .unwrap_or_else(|_| "/proc/thread-self".into())
}

/// Runs `op` on `body` with a fresh token set after `delay`; the wall-clock
/// time from setting it to the call's return, the CPU time the solving
/// thread spent in between, and the reply.
fn cancelled_after(op: Op, body: &[u8], delay: Duration) -> (Option<(Duration, Duration)>, Reply) {
    let cancel = Cancel::new();
    std::thread::scope(|s| {
        let token = cancel.clone();
        let (tx, rx) = std::sync::mpsc::channel();
        let call = s.spawn(move || {
            let _ = tx.send(this_thread());
            let reply = op(body, &Ctx::new(&NoClock, &token));
            (Instant::now(), cpu_ns("/proc/thread-self"), reply)
        });
        let thread = rx.recv().expect("the solving thread starts");
        std::thread::sleep(delay);
        let cpu_at_set = cpu_ns(&thread);
        let set = Instant::now();
        cancel.cancel();
        let (done, cpu_at_return, reply) = call.join().expect("the call returns");
        let cpu = match (cpu_at_set, cpu_at_return) {
            (Some(a), Some(b)) => Duration::from_nanos(b.saturating_sub(a)),
            _ => Duration::ZERO,
        };
        (done.checked_duration_since(set).map(|wall| (wall, cpu)), reply)
    })
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let full = args.iter().any(|a| a == "--full");
    let wanted: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
    for case in cases() {
        if !wanted.is_empty() && !wanted.iter().any(|w| case.name.contains(w.as_str())) {
            continue;
        }
        let body = serde_json::to_vec(&case.body).expect("json");
        println!("{}: {} bytes of request", case.name, body.len());
        if full {
            let started = Instant::now();
            let r = (case.op)(&body, &Ctx::detached());
            println!(
                "{}: uncancelled {:.3} s, status {}, {} bytes",
                case.name,
                started.elapsed().as_secs_f64(),
                r.status,
                r.body.len()
            );
        }
        let (mut worst, mut worst_cpu) = (Duration::ZERO, Duration::ZERO);
        let mut report = Vec::new();
        for &d in case.delays_ms {
            let (latency, reply) = cancelled_after(case.op, &body, Duration::from_millis(d));
            match latency {
                Some((wall, cpu)) if reply.status == 503 => {
                    (worst, worst_cpu) = (worst.max(wall), worst_cpu.max(cpu));
                    report.push(format!(
                        "{d} ms → {:.1} ms ({:.1} ms CPU)",
                        wall.as_secs_f64() * 1e3,
                        cpu.as_secs_f64() * 1e3
                    ));
                }
                Some(_) => report.push(format!("{d} ms → {} before the token", reply.status)),
                None => report.push(format!(
                    "{d} ms → returned before the token ({}{})",
                    reply.status,
                    if reply.is_problem() {
                        format!(": {}", &reply.body[..reply.body.len().min(300)])
                    } else {
                        String::new()
                    }
                )),
            }
        }
        println!(
            "{}: longest wait {:.1} ms, {:.1} ms of CPU [{}]",
            case.name,
            worst.as_secs_f64() * 1e3,
            worst_cpu.as_secs_f64() * 1e3,
            report.join(", ")
        );
    }
}
