//! Inverse dynamics ([`gaitlab_core::dynamics`]) on FORREST and on the URDF
//! test biped `tests/data/biped12.urdf`:
//!
//! - RNEA per sample, fixed base, at the configuration of the first moving
//!   case of `tests/reference/pinocchio_forrest.json` (q, q̇, q̈), the one
//!   `tests/reference/pinocchio_bench.py` times through Pinocchio;
//! - RNEA per sample, floating base with two contact wrenches at the soles
//!   (same case: its base motion and external wrenches);
//! - one inverse-dynamics sample (forward pass, ground wrench, distribution,
//!   backward pass) in single support and in double support (the Clarabel
//!   QP);
//! - the whole pipeline on a 10 s FORREST walk at 200 Hz (2001 samples:
//!   8 straight steps of 0.2 m, 0.24 m wide, 0.8 s single and 0.2 s double
//!   support, 1 s of double support before the first step and 1.2 s after
//!   the last; CoM at 0.70 m; extended capture point and Newton CoM IK,
//!   built outside the timed loop).
//!
//! The biped12 configuration is `q_j = 0.3 sin(1.7 j)`, `q̇_j = cos(j)`,
//! `q̈_j = 2 sin(0.5 j)` by joint index, as in the Python script (the cost
//! does not depend on the values).
//!
//! Measured on the 2-core development machine (Xeon 2.6 GHz, shared: load
//! average 3 from other work during the runs), medians: RNEA fixed base
//! 1.05 µs (FORREST) and 0.97 µs (biped12), floating base with two contact
//! wrenches 0.99 µs and 0.98 µs; one inverse-dynamics sample 1.5 µs in
//! single support and 72 µs in double support (the QP); the 10 s walk
//! 60 ms. Pinocchio 4.1.0 (`tests/reference/pinocchio_bench.py --cxx`, same
//! machine, same calls): 1.59 / 1.61 µs and 1.59 / 1.60 µs from C++, 1.66 /
//! 1.67 µs and 1.86 / 1.91 µs from Python.

#![allow(clippy::unwrap_used)] // a bench's setup failing is a bench failing

use criterion::{Criterion, criterion_group, criterion_main};
use gaitlab_core::STANDARD_GRAVITY as G;
use gaitlab_core::api::Cancel;
use gaitlab_core::dynamics::contact::ContactParams;
use gaitlab_core::dynamics::inverse::{
    InverseDynamicsInput, inverse_dynamics_sample, inverse_dynamics_trajectory, supports,
};
use gaitlab_core::dynamics::{BaseMotion, ExternalWrench, RneaData, rnea_fixed, rnea_floating};
use gaitlab_core::gait::extended_capture_point::EcpParams;
use gaitlab_core::gait::footsteps::WalkParameters;
use gaitlab_core::gait::joints::{ComIkSettings, joint_trajectory};
use gaitlab_core::gait::solve::{GaitSettings, Generator, solve};
use gaitlab_core::gait::timeline::Support;
use gaitlab_core::kinematics::com_ik::NewtonConfig;
use gaitlab_core::model::presets::preset;
use gaitlab_core::model::urdf::{UrdfFoot, import};
use gaitlab_core::model::{Data, Model, Side};
use gaitlab_core::stability::multibody_zmp::SampledMotion;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde_json::Value;
use std::hint::black_box;

const REFERENCE: &str = include_str!("../../tests/reference/pinocchio_forrest.json");
const BIPED12: &str = include_str!("../../tests/data/biped12.urdf");

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn vector(v: &Value) -> Vector3<f64> {
    let x = floats(v);
    Vector3::new(x[0], x[1], x[2])
}

/// The bench case of the reference JSON, in our joint order: (q, q̇, q̈),
/// base motion, contact wrenches.
fn forrest_case(model: &Model) -> ([Vec<f64>; 3], BaseMotion, Vec<ExternalWrench>) {
    let reference: Value = serde_json::from_str(REFERENCE).unwrap();
    let names: Vec<usize> = reference["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| model.joint_index(n.as_str().unwrap()).unwrap())
        .collect();
    let case = &reference["cases"][1];
    let ours = |key: &str| {
        let mut v = vec![0.0; model.nq()];
        for (k, x) in floats(&case[key]).into_iter().enumerate() {
            v[names[k]] = x;
        }
        v
    };
    let b = &case["floating"]["base"];
    let quat = floats(&b["quaternion_xyzw"]);
    let base = BaseMotion {
        placement: Isometry3::from_parts(
            Translation3::from(vector(&b["position"])),
            UnitQuaternion::from_quaternion(Quaternion::new(quat[3], quat[0], quat[1], quat[2])),
        ),
        linear_velocity: vector(&b["linear_velocity"]),
        angular_velocity: vector(&b["angular_velocity"]),
        linear_acceleration: vector(&b["linear_acceleration"]),
        angular_acceleration: vector(&b["angular_acceleration"]),
    };
    let external = case["floating"]["external"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| ExternalWrench::at(model, w["frame"].as_str().unwrap(), vector(&w["force"]), vector(&w["moment"])))
        .collect::<Option<Vec<_>>>()
        .unwrap();
    ([ours("q"), ours("v"), ours("a")], base, external)
}

fn per_sample(
    c: &mut Criterion,
    name: &str,
    model: &Model,
    joints: &[Vec<f64>; 3],
    base: &BaseMotion,
    ext: &[ExternalWrench],
) {
    let (mut data, mut rnea) = (Data::new(model), RneaData::new(model));
    let mut tau = vec![0.0; model.nq()];
    let [q, qd, qdd] = joints;
    c.bench_function(&format!("{name}/rnea/fixed"), |b| {
        b.iter(|| black_box(rnea_fixed(model, &mut data, &mut rnea, q, qd, qdd, G, &mut tau)))
    });
    c.bench_function(&format!("{name}/rnea/floating_two_contacts"), |b| {
        b.iter(|| black_box(rnea_floating(model, &mut data, &mut rnea, base, q, qd, qdd, G, ext, &mut tau)))
    });
}

fn rnea(c: &mut Criterion) {
    let forrest = preset("forrest").unwrap();
    let (joints, base, external) = forrest_case(forrest);
    per_sample(c, "forrest", forrest, &joints, &base, &external);

    let feet = [
        UrdfFoot { side: Side::Left, link: "l_sole".into(), sole: None },
        UrdfFoot { side: Side::Right, link: "r_sole".into(), sole: None },
    ];
    let (biped, _) = import(BIPED12, &feet, None, &gaitlab_core::api::urdf::URDF_CAPS, &Default::default()).unwrap();
    let nq = biped.nq();
    let by_index = |f: fn(f64) -> f64| (0..nq).map(|j| f(j as f64)).collect::<Vec<f64>>();
    let joints12 = [by_index(|j| 0.3 * (1.7 * j).sin()), by_index(f64::cos), by_index(|j| 2.0 * (0.5 * j).sin())];
    let soles: Vec<ExternalWrench> = biped
        .feet()
        .iter()
        .map(|f| ExternalWrench {
            frame: f.sole_frame,
            force: Vector3::new(1.0, -2.0, 45.0),
            moment: Vector3::new(0.3, -0.2, 0.1),
        })
        .collect();
    per_sample(c, "biped12_urdf", &biped, &joints12, &base, &soles);

    // One inverse-dynamics sample on the walk, single and double support.
    let walk = WalkParameters { final_double_support: 1.2, ..WalkParameters::straight(8, 0.2, 0.24) };
    let settings = GaitSettings {
        dt: 0.005,
        com_height: 0.7,
        step_height: 0.05,
        gravity: G,
        generator: Generator::ExtendedCapturePoint(EcpParams::default(), None),
    };
    let pattern = solve(forrest, &walk.plan(), &settings, Cancel::never()).unwrap().pattern;
    let traj =
        joint_trajectory(forrest, &pattern, &ComIkSettings::Newton(NewtonConfig::default()), Cancel::never()).unwrap();
    let n = pattern.timeline.samples;
    assert_eq!(n, 2001, "a 10 s plan at 200 Hz");
    let support = supports(&pattern.timeline);
    let input = InverseDynamicsInput { motion: SampledMotion::of(&traj, pattern.timeline.dt), support: &support };
    let params = ContactParams::default();
    let out = inverse_dynamics_trajectory(forrest, &input, &params, G, Cancel::never()).unwrap();
    eprintln!(
        "forrest walk: {n} samples, max base residual {:.2e}, {} unrealisable samples",
        out.max_base_residual,
        out.unrealisable.len()
    );
    for peak in &out.peaks {
        let joint = &forrest.joints()[peak.joint];
        eprintln!(
            "  {:<14} peak {:>7.1} N·m (Table 2: {:.0} N·m)",
            joint.name,
            peak.torque,
            joint.limits.effort.unwrap_or(f64::NAN)
        );
    }
    let (mut data, mut rnea) = (Data::new(forrest), RneaData::new(forrest));
    let mut tau = vec![0.0; forrest.nq()];
    let nq = forrest.nq();
    for (label, wanted) in [("single_support", false), ("double_support", true)] {
        let k = (0..n).find(|&k| matches!(support[k], Support::Double) == wanted && k > 300).unwrap();
        let j = k * nq..(k + 1) * nq;
        let joints = (&traj.q[j.clone()], &traj.qd[j.clone()], &traj.qdd[j]);
        let p = traj.base[k];
        let base = BaseMotion::at_rest(Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), traj.base_yaw[k]),
        ));
        c.bench_function(&format!("forrest/inverse_dynamics/sample_{label}"), |b| {
            b.iter(|| {
                black_box(
                    inverse_dynamics_sample(
                        forrest,
                        &mut data,
                        &mut rnea,
                        &base,
                        joints,
                        support[k],
                        &params,
                        G,
                        &mut tau,
                        Cancel::never(),
                    )
                    .unwrap(),
                )
            })
        });
    }
    let mut group = c.benchmark_group("forrest/inverse_dynamics");
    group.sample_size(10);
    group.bench_function(format!("trajectory_{n}_samples"), |b| {
        b.iter(|| black_box(inverse_dynamics_trajectory(forrest, &input, &params, G, Cancel::never()).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, rnea);
criterion_main!(benches);
