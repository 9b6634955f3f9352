//! The multibody ZMP ([`gaitlab_core::stability::multibody_zmp`]) on
//! FORREST: one sample (forward pass of body velocities and accelerations,
//! momentum rate, ZMP), and a whole 10 s plan at 200 Hz (2001 samples:
//! 8 straight steps of 0.2 m, 0.24 m wide, 0.8 s single and 0.2 s double
//! support, 1 s of double support before the first step and 1.2 s after the
//! last (which has no 0.2 s double support of its own); CoM at 0.70 m; extended capture point and Newton CoM IK,
//! built outside the timed loop), including the base's differences and
//! the comparison with the plan's cart-table ZMP.

use criterion::{Criterion, criterion_group, criterion_main};
use gaitlab_core::STANDARD_GRAVITY;
use gaitlab_core::api::Cancel;
use gaitlab_core::dynamics::{BaseMotion, MotionData, forward_motion};
use gaitlab_core::gait::extended_capture_point::EcpParams;
use gaitlab_core::gait::footsteps::WalkParameters;
use gaitlab_core::gait::joints::{ComIkSettings, joint_trajectory};
use gaitlab_core::gait::solve::{GaitSettings, Generator, solve};
use gaitlab_core::kinematics::com_ik::NewtonConfig;
use gaitlab_core::model::Data;
use gaitlab_core::model::presets::preset;
use gaitlab_core::stability::multibody_zmp::{SampledMotion, multibody_zmp, multibody_zmp_trajectory};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::hint::black_box;

fn multibody(c: &mut Criterion) {
    let model = preset("forrest").expect("preset");
    let walk = WalkParameters { final_double_support: 1.2, ..WalkParameters::straight(8, 0.2, 0.24) };
    let settings = GaitSettings {
        dt: 0.005,
        com_height: 0.7,
        step_height: 0.05,
        gravity: STANDARD_GRAVITY,
        generator: Generator::ExtendedCapturePoint(EcpParams::default(), None),
    };
    let pattern = solve(model, &walk.plan(), &settings, Cancel::never()).expect("the walk plans").pattern;
    let traj = joint_trajectory(model, &pattern, &ComIkSettings::Newton(NewtonConfig::default()), Cancel::never())
        .expect("CoM IK");
    let motion = SampledMotion::of(&traj, pattern.timeline.dt);
    let n = pattern.timeline.samples;
    assert_eq!(n, 2001, "a 10 s plan at 200 Hz");
    let out = multibody_zmp_trajectory(model, &motion, &pattern.zmp_implied, STANDARD_GRAVITY, Cancel::never())
        .expect("valid");
    let d = out.deviation;
    eprintln!(
        "forrest: {n} samples; multibody ZMP vs cart-table ZMP: max {:.4} m (sample {:?}), RMS {:.4} m",
        d.max, d.worst_sample, d.rms
    );

    let (mut data, mut scratch) = (Data::new(model), MotionData::new(model));
    let nq = model.nq();
    let mut k = 0;
    // One sample as the trajectory computes it; the base velocities are left
    // at zero here (the cost does not depend on the values).
    c.bench_function("forrest/multibody_zmp/sample", |b| {
        b.iter(|| {
            k = (k + 1) % n;
            let p = traj.base[k];
            let base = BaseMotion {
                placement: Isometry3::from_parts(
                    Translation3::new(p[0], p[1], p[2]),
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), traj.base_yaw[k]),
                ),
                ..BaseMotion::at_rest(Isometry3::identity())
            };
            let j = k * nq..(k + 1) * nq;
            forward_motion(
                model,
                &mut data,
                &mut scratch,
                &base,
                &traj.q[j.clone()],
                &traj.qd[j.clone()],
                &traj.qdd[j],
            );
            black_box(multibody_zmp(model, &data, &scratch, STANDARD_GRAVITY))
        })
    });
    c.bench_function(&format!("forrest/multibody_zmp/trajectory_{n}_samples"), |b| {
        b.iter(|| {
            black_box(multibody_zmp_trajectory(model, &motion, &pattern.zmp_implied, STANDARD_GRAVITY, Cancel::never()))
        })
    });
}

criterion_group!(benches, multibody);
criterion_main!(benches);
