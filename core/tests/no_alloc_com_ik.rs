//! CoM IK allocates nothing per sample once `ComIk::new` has sized its
//! scratch (STYLE.md: Pinocchio's Model/Data split). Counted with dhat's
//! heap-testing mode, which needs a process of its own: hence this file
//! holds exactly one check, run without the test harness (whose own thread
//! could allocate inside the counted window).

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_core::api::Cancel;
use gaitlab_core::kinematics::ComIk;
use gaitlab_core::kinematics::com_ik::{CcgdConfig, ComIkTarget, NewtonConfig};
use gaitlab_core::model::presets::preset;
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

fn ccgd_and_newton_allocate_nothing_per_sample() {
    let _profiler = dhat::Profiler::builder().testing().build();
    let mut solves = 0;
    for id in ["forrest", "itu-biped"] {
        let model = preset(id).expect("preset");
        let (hip_y, com_z, start) = if id == "forrest" { (0.12, 0.75, 0.88) } else { (0.0325, 0.45, 0.85) };
        let mut ik = ComIk::new(model).unwrap();
        let mut q = vec![0.0; model.nq()];
        let target = |k: usize| ComIkTarget {
            com: Point3::new(0.01 * (k as f64 * 0.05).sin(), 0.03 * (k as f64 * 0.1).sin(), com_z),
            left_sole: Isometry3::translation(0.0, hip_y, 0.0),
            right_sole: Isometry3::translation(0.0, -hip_y, 0.0),
            base_orientation: UnitQuaternion::identity(),
        };
        let mut p = Vector3::new(0.0, 0.0, start);
        // Warm-up outside the count (the presets' OnceLock, lazy statics).
        p = ik.newton(model, &target(0), &NewtonConfig::default(), &p, &mut q, Cancel::never()).unwrap().base_position;
        let before = dhat::HeapStats::get();
        for k in 1..300 {
            let t = target(k);
            p = ik.newton(model, &t, &NewtonConfig::default(), &p, &mut q, Cancel::never()).unwrap().base_position;
            p = ik.ccgd(model, &t, &CcgdConfig::default(), &p, &mut q, Cancel::never()).unwrap().base_position;
            // An error path too: a CCGD that cannot converge.
            let tight = CcgdConfig { tolerance: 1e-6, max_iterations: 20, ..Default::default() };
            let off = p + Vector3::new(0.005, 0.0, 0.0);
            assert!(ik.ccgd(model, &t, &tight, &off, &mut q, Cancel::never()).is_err());
            solves += 3;
        }
        let after = dhat::HeapStats::get();
        dhat::assert_eq!(after.total_blocks, before.total_blocks);
    }
    assert_eq!(solves, 2 * 3 * 299);
}

/// Runs the check (`harness = false`) and reports it in the harness's
/// format, so `./dev.sh test` counts it.
fn main() {
    ccgd_and_newton_allocate_nothing_per_sample();
    println!(
        "test ccgd_and_newton_allocate_nothing_per_sample ... ok\n\ntest result: ok. 1 passed; 0 failed; 0 ignored; 0 measured; 0 filtered out"
    );
}
