//! CoM IK per sample, `ccgd` and `newton`, on both presets along seed
//! 001's walk (6 steps of 0.3 m, 0.075 m step height; each robot at its own
//! step width and CoM height: ITU Biped 0.065 m and 0.45 m as in the paper,
//! FORREST 0.24 m and 0.70 m), planned by the extended capture point at
//! 200 Hz (dt = 5 ms), feet moving as planned. Each measured solve is warm
//! started from the previous sample's solution, as in a real trajectory.
//! Şanlıtürk & Kocabaş 2024 reports 2415 solves/s (MATLAB, ε = 1 mm); the target for
//! `newton` at 1e-9 m is ≥ 250 000 samples/s (≤ 4 µs per sample).

use criterion::{Criterion, criterion_group, criterion_main};
use gaitlab_core::api::Cancel;
use gaitlab_core::gait::extended_capture_point::EcpParams;
use gaitlab_core::gait::footsteps::WalkParameters;
use gaitlab_core::gait::joints::initial_base;
use gaitlab_core::gait::solve::{GaitSettings, Generator, solve};
use gaitlab_core::kinematics::ComIk;
use gaitlab_core::kinematics::com_ik::{CcgdConfig, ComIkTarget, NewtonConfig};
use gaitlab_core::model::Model;
use gaitlab_core::model::presets::preset;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use std::hint::black_box;

/// The Şanlıtürk & Kocabaş 2024 walk's CoM and feet at every sample, as CoM IK targets.
fn targets(model: &Model, width: f64, com_height: f64) -> Vec<ComIkTarget> {
    let walk = WalkParameters::straight(6, 0.3, width);
    let settings = GaitSettings {
        dt: 0.005,
        com_height,
        step_height: 0.075,
        gravity: gaitlab_core::STANDARD_GRAVITY,
        generator: Generator::ExtendedCapturePoint(EcpParams::default(), None),
    };
    let pattern = solve(model, &walk.plan(), &settings, Cancel::never()).expect("the walk plans").pattern;
    let sole = |f: &gaitlab_core::gait::swing::FootPose| {
        Isometry3::from_parts(Translation3::new(f.x, f.y, f.z), UnitQuaternion::from_euler_angles(0.0, 0.0, f.yaw))
    };
    (0..pattern.timeline.samples)
        .map(|k| {
            let c = pattern.com.pos[k];
            ComIkTarget {
                com: Point3::new(c[0], c[1], c[2]),
                left_sole: sole(&pattern.feet[0][k]),
                right_sole: sole(&pattern.feet[1][k]),
                base_orientation: UnitQuaternion::identity(),
            }
        })
        .collect()
}

#[derive(Clone, Copy)]
enum Method {
    Ccgd,
    Newton,
}

fn com_ik(c: &mut Criterion) {
    for (id, width, com_z) in [("forrest", 0.24, 0.70), ("itu-biped", 0.065, 0.45)] {
        let model = preset(id).expect("preset");
        let targets = targets(model, width, com_z);
        let n = targets.len();
        for method in [Method::Newton, Method::Ccgd] {
            let mut ik = ComIk::new(model).expect("both legs");
            let (newton, ccgd) = (NewtonConfig::default(), CcgdConfig::default());
            let mut solve = |k: usize, start: &Vector3<f64>, q: &mut [f64]| {
                match method {
                    Method::Newton => ik.newton(model, &targets[k], &newton, start, q, Cancel::never()),
                    Method::Ccgd => ik.ccgd(model, &targets[k], &ccgd, start, q, Cancel::never()),
                }
                .expect("the walk is reachable")
            };
            // A first pass stores every sample's solution, to warm-start from.
            let mut q = vec![0.0; model.nq()];
            let mut p = initial_base(model, &targets[0].com.coords);
            let (mut bases, mut qs) = (Vec::with_capacity(n), Vec::with_capacity(n));
            let (mut total, mut worst, mut residual) = (0, 0, 0.0_f64);
            for k in 0..n {
                let sol = solve(k, &p, &mut q);
                p = sol.base_position;
                bases.push(p);
                qs.push(q.clone());
                if k > 0 {
                    total += sol.iterations;
                    worst = worst.max(sol.iterations);
                }
                residual = residual.max(sol.residual);
            }
            let name = match method {
                Method::Newton => "newton",
                Method::Ccgd => "ccgd",
            };
            eprintln!(
                "{id}/{name}: {n} samples, {:.2} iterations per warm-started sample, at most {worst}; worst residual {residual:.2e} m",
                total as f64 / (n - 1) as f64
            );
            let mut k = 0;
            c.bench_function(&format!("{id}/com_ik/{name}"), |b| {
                b.iter(|| {
                    k = k % (n - 1) + 1;
                    q.copy_from_slice(&qs[k - 1]);
                    black_box(solve(k, &bases[k - 1], &mut q));
                })
            });
        }
    }
}

criterion_group!(benches, com_ik);
criterion_main!(benches);
