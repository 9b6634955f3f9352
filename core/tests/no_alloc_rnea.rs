//! RNEA — fixed base, floating base with two contact wrenches, and the
//! single-support inverse-dynamics sample (forward pass, ground wrench,
//! stance-foot wrench and CoP, backward pass) — allocates nothing per sample
//! once `Data` and `RneaData` are sized (STYLE.md: Pinocchio's Model/Data
//! split). The double-support QP is excluded: Clarabel builds its solver per
//! call. Counted with dhat's heap-testing mode, which needs a process of its
//! own: hence this file holds exactly one check, run without the test
//! harness (whose own thread could allocate inside the counted window).

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_core::STANDARD_GRAVITY;
use gaitlab_core::api::Cancel;
use gaitlab_core::dynamics::contact::ContactParams;
use gaitlab_core::dynamics::inverse::inverse_dynamics_sample;
use gaitlab_core::dynamics::{BaseMotion, ExternalWrench, RneaData, rnea_fixed, rnea_floating};
use gaitlab_core::gait::timeline::Support;
use gaitlab_core::model::presets::preset;
use gaitlab_core::model::{Data, Side};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

fn rnea_and_single_support_inverse_dynamics_allocate_nothing_per_sample() {
    let _profiler = dhat::Profiler::builder().testing().build();
    let mut checksum = 0.0;
    for id in ["forrest", "itu-biped"] {
        let model = preset(id).expect("preset");
        let mut data = Data::new(model);
        let mut rnea = RneaData::new(model);
        let nq = model.nq();
        let (mut q, mut qd, mut qdd, mut tau) = (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]);
        let soles = [model.foot(Side::Left).unwrap().sole_frame, model.foot(Side::Right).unwrap().sole_frame];
        let params = ContactParams::default();
        let mut sample = |k: usize, data: &mut Data, rnea: &mut RneaData| {
            let t = k as f64 * 0.005;
            for j in 0..nq {
                let w = 1.0 + 0.3 * j as f64;
                q[j] = 0.3 * (w * t).sin();
                qd[j] = 0.3 * w * (w * t).cos();
                qdd[j] = -0.3 * w * w * (w * t).sin();
            }
            let base = BaseMotion {
                placement: Isometry3::from_parts(
                    Translation3::new(0.2 * t, 0.02 * t.sin(), 0.8),
                    UnitQuaternion::from_euler_angles(0.0, 0.0, 0.1 * t),
                ),
                linear_velocity: Vector3::new(0.2, 0.02 * t.cos(), 0.0),
                angular_velocity: Vector3::new(0.0, 0.0, 0.1),
                linear_acceleration: Vector3::new(0.0, -0.02 * t.sin(), 0.0),
                angular_acceleration: Vector3::zeros(),
            };
            let g = STANDARD_GRAVITY;
            let mount = rnea_fixed(model, data, rnea, &q, &qd, &qdd, g, &mut tau);
            let contacts = soles.map(|frame| ExternalWrench {
                frame,
                force: Vector3::new(1.0, 0.0, 150.0),
                moment: Vector3::new(0.0, 2.0, 0.1),
            });
            let residual = rnea_floating(model, data, rnea, &base, &q, &qd, &qdd, g, &contacts, &mut tau);
            let stance = if k.is_multiple_of(2) { Side::Left } else { Side::Right };
            let joints = (&q[..], &qd[..], &qdd[..]);
            let one = inverse_dynamics_sample(
                model,
                data,
                rnea,
                &base,
                joints,
                Support::Single(stance),
                &params,
                g,
                &mut tau,
                Cancel::never(),
            )
            .unwrap();
            mount.force.z + residual.force.z + one.base_residual.force.norm() + tau[0]
        };
        // Warm-up outside the count (the presets' OnceLock).
        checksum += sample(0, &mut data, &mut rnea);
        let before = dhat::HeapStats::get();
        for k in 1..1000 {
            checksum += sample(k, &mut data, &mut rnea);
        }
        let after = dhat::HeapStats::get();
        dhat::assert_eq!(after.total_blocks, before.total_blocks);
    }
    assert!(checksum.is_finite());
}

/// Runs the check (`harness = false`) and reports it in the harness's
/// format, so `./dev.sh test` counts it.
fn main() {
    rnea_and_single_support_inverse_dynamics_allocate_nothing_per_sample();
    println!(
        "test rnea_and_single_support_inverse_dynamics_allocate_nothing_per_sample ... ok\n\ntest result: ok. 1 passed; 0 failed; 0 ignored; 0 measured; 0 filtered out"
    );
}
