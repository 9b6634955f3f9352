//! Joint trajectories: CoM inverse kinematics at every sample of a
//! walking pattern ([`crate::kinematics::com_ik`]).
//!
//! At sample k the targets are the pattern's CoM c_k and both sole poses
//! (level, at their sampled position and yaw); the base orientation is
//! level with the feet's mean yaw (the circular mean, so a turn through
//! ±π is handled). Each solve is warm-started from the previous sample's
//! base position; the first from the CoM target plus the base-to-CoM offset
//! of the zero pose.
//!
//! Joint velocities and accelerations are **central differences of the
//! sampled angles**, second order in dt:
//! `q̇_k = (q_{k+1} − q_{k−1}) / 2dt`, `q̈_k = (q_{k+1} − 2q_k + q_{k−1}) / dt²`,
//! with the second-order one-sided formulas at the ends
//! (`q̇_0 = (−3q_0 + 4q_1 − q_2) / 2dt`, `q̈_0 = (2q_0 − 5q_1 + 4q_2 − q_3) / dt²`).
//! Differences amplify the IK's tolerance: with `ccgd`'s 1 mm the rates
//! are noisy (on Şanlıtürk & Kocabaş 2024's walk, knee accelerations of ≈ 11,000 °/s²
//! against ≈ 4,000 °/s² with `newton` at 1e-9 m) — use `newton` for
//! velocities, accelerations and anything computed from them.

use super::plan::GaitPattern;
use super::swing::wrap;
use crate::cancel::{Cancel, Cancelled};
use crate::kinematics::com_ik::{CcgdConfig, ComIk, ComIkError, ComIkMethod, ComIkTarget, NewtonConfig};
use crate::kinematics::leg_ik::{LegIkSetupError, LimitViolation};
use crate::kinematics::{center_of_mass, forward_kinematics};
use crate::model::{Data, Model, Side};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// Which CoM IK method, with its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ComIkSettings {
    /// Şanlıtürk & Kocabaş 2024's Converging CoG Difference.
    Ccgd(CcgdConfig),
    /// Newton with the exact Jacobian.
    Newton(NewtonConfig),
}

impl ComIkSettings {
    /// The method.
    pub fn method(&self) -> ComIkMethod {
        match self {
            ComIkSettings::Ccgd(_) => ComIkMethod::Ccgd,
            ComIkSettings::Newton(_) => ComIkMethod::Newton,
        }
    }
}

/// Joint angles and the CoM IK's report at every sample.
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrajectory {
    /// Joints per sample (`model.nq()`).
    pub nq: usize,
    /// Positions, sample-major: `q[k * nq + j]` \[rad | m\].
    pub q: Vec<f64>,
    /// Velocities, same layout \[rad/s | m/s\].
    pub qd: Vec<f64>,
    /// Accelerations, same layout \[rad/s² | m/s²\].
    pub qdd: Vec<f64>,
    /// Base position (world) \[m\].
    pub base: Vec<[f64; 3]>,
    /// Base yaw \[rad\] (roll and pitch are zero).
    pub base_yaw: Vec<f64>,
    /// CoM the solution reaches (world) \[m\].
    pub com: Vec<[f64; 3]>,
    /// |c − c*| \[m\].
    pub residual: Vec<f64>,
    /// Iterations per sample.
    pub iterations: Vec<usize>,
    /// The first sample at which each joint leaves its limits, with the
    /// value there.
    pub limit_violations: Vec<(usize, LimitViolation)>,
}

/// Why the joint trajectory cannot be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum JointTrajectoryError {
    /// A leg cannot be set up for IK (not six joints, no foot).
    Setup(LegIkSetupError),
    /// The CoM IK failed at `sample`, whose CoM target was `target`.
    Sample {
        /// The sample.
        sample: usize,
        /// Its CoM target \[m\].
        target: [f64; 3],
        /// What failed, with the best residual where there is one.
        error: ComIkError,
    },
    /// The caller's [`Cancel`] was set.
    Cancelled,
}

impl From<Cancelled> for JointTrajectoryError {
    fn from(_: Cancelled) -> JointTrajectoryError {
        JointTrajectoryError::Cancelled
    }
}

/// A starting base position for a CoM IK solve with no previous solution:
/// the CoM target plus the base-to-CoM offset of the zero pose (with the
/// walking CoM below the straight-legged one, the legs start bent).
pub fn initial_base(model: &Model, com_target: &Vector3<f64>) -> Vector3<f64> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &Isometry3::identity(), &vec![0.0; model.nq()]);
    com_target - center_of_mass(model, &mut data).coords
}

/// The mean of two angles along the shorter arc.
fn mean_yaw(a: f64, b: f64) -> f64 {
    a + wrap(b - a) / 2.0
}

/// Solves the CoM IK at every sample of `pattern`, polling `cancel` at
/// every sample and every CoM IK iteration.
pub fn joint_trajectory(
    model: &Model,
    pattern: &GaitPattern,
    settings: &ComIkSettings,
    cancel: &Cancel,
) -> Result<JointTrajectory, JointTrajectoryError> {
    let mut ik = ComIk::new(model).map_err(JointTrajectoryError::Setup)?;
    let (n, nq) = (pattern.timeline.samples, model.nq());
    let dt = pattern.timeline.dt;

    let zero = vec![0.0; nq];
    let mut base = initial_base(model, &Vector3::from(pattern.com.pos[0]));

    let mut out = JointTrajectory {
        nq,
        q: vec![0.0; n * nq],
        qd: vec![0.0; n * nq],
        qdd: vec![0.0; n * nq],
        base: Vec::with_capacity(n),
        base_yaw: Vec::with_capacity(n),
        com: Vec::with_capacity(n),
        residual: Vec::with_capacity(n),
        iterations: Vec::with_capacity(n),
        limit_violations: Vec::new(),
    };
    let mut q = zero;
    let sole = |f: &super::swing::FootPose| {
        Isometry3::from_parts(Translation3::new(f.x, f.y, f.z), UnitQuaternion::from_euler_angles(0.0, 0.0, f.yaw))
    };
    for k in 0..n {
        cancel.check()?;
        let (l, r) = (&pattern.feet[0][k], &pattern.feet[1][k]);
        let yaw = mean_yaw(l.yaw, r.yaw);
        let c = pattern.com.pos[k];
        let target = ComIkTarget {
            com: Point3::new(c[0], c[1], c[2]),
            left_sole: sole(l),
            right_sole: sole(r),
            base_orientation: UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
        };
        let solved = match settings {
            ComIkSettings::Ccgd(cfg) => ik.ccgd(model, &target, cfg, &base, &mut q, cancel),
            ComIkSettings::Newton(cfg) => ik.newton(model, &target, cfg, &base, &mut q, cancel),
        }
        .map_err(|error| match error {
            ComIkError::Cancelled => JointTrajectoryError::Cancelled,
            error => JointTrajectoryError::Sample { sample: k, target: c, error },
        })?;
        base = solved.base_position;
        out.q[k * nq..(k + 1) * nq].copy_from_slice(&q);
        out.base.push(base.into());
        out.base_yaw.push(yaw);
        out.com.push(solved.com.coords.into());
        out.residual.push(solved.residual);
        out.iterations.push(solved.iterations);
        for side in Side::BOTH {
            for v in solved.leg(side).violations.iter() {
                if !out.limit_violations.iter().any(|(_, w)| w.joint == v.joint) {
                    out.limit_violations.push((k, *v));
                }
            }
        }
    }
    differentiate(&out.q, nq, n, dt, &mut out.qd, &mut out.qdd);
    Ok(out)
}

/// Central differences (second order; one-sided second order at the
/// ends) of sample-major `q` into `qd` and `qdd`.
pub(crate) fn differentiate(q: &[f64], nq: usize, n: usize, dt: f64, qd: &mut [f64], qdd: &mut [f64]) {
    let at = |k: usize, j: usize| q[k * nq + j];
    for j in 0..nq {
        for k in 0..n {
            let (v, a) = if n < 4 {
                (0.0, 0.0)
            } else if k == 0 {
                (
                    (-3.0 * at(0, j) + 4.0 * at(1, j) - at(2, j)) / (2.0 * dt),
                    (2.0 * at(0, j) - 5.0 * at(1, j) + 4.0 * at(2, j) - at(3, j)) / (dt * dt),
                )
            } else if k == n - 1 {
                (
                    (3.0 * at(k, j) - 4.0 * at(k - 1, j) + at(k - 2, j)) / (2.0 * dt),
                    (2.0 * at(k, j) - 5.0 * at(k - 1, j) + 4.0 * at(k - 2, j) - at(k - 3, j)) / (dt * dt),
                )
            } else {
                ((at(k + 1, j) - at(k - 1, j)) / (2.0 * dt), (at(k + 1, j) - 2.0 * at(k, j) + at(k - 1, j)) / (dt * dt))
            };
            qd[k * nq + j] = v;
            qdd[k * nq + j] = a;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The difference formulas are exact for cubics (velocity) and
    /// quadratics at the ends / cubics inside (acceleration): q = t³.
    #[test]
    fn differences_are_exact_on_polynomials() {
        let (n, dt) = (10, 0.1);
        let q: Vec<f64> = (0..n).map(|k| (k as f64 * dt).powi(2) * 3.0 + (k as f64 * dt) * 2.0).collect();
        let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
        differentiate(&q, 1, n, dt, &mut qd, &mut qdd);
        for k in 0..n {
            let t = k as f64 * dt;
            assert!((qd[k] - (6.0 * t + 2.0)).abs() < 1e-12, "qd[{k}]");
            assert!((qdd[k] - 6.0).abs() < 1e-9, "qdd[{k}]");
        }
    }

    /// Zhu & Thomas 2023's walk on FORREST (0.2 m steps, 1 s per step, CoM 0.70 m)
    /// through the extended capture point and Newton CoM IK: at every
    /// sample FK of the joint angles puts the CoM on its target and both
    /// soles on their sampled poses to 1e-9 (Newton's tolerance; the feet
    /// are exact to round-off by the analytic leg IK).
    #[test]
    fn fk_of_every_sample_meets_the_pattern() {
        use crate::gait::extended_capture_point::EcpParams;
        use crate::gait::footsteps::WalkParameters;
        use crate::gait::solve::{GaitSettings, Generator, solve};
        let model = crate::model::presets::preset("forrest").unwrap();
        let walk = WalkParameters {
            steps: 4,
            step_length: 0.2,
            step_width: 0.24,
            turn: 0.1,
            single_support: 0.8,
            double_support: 0.2,
            first_swing: Side::Right,
            initial_double_support: 1.0,
            final_double_support: 1.0,
        };
        let settings = GaitSettings {
            dt: 0.005,
            com_height: 0.7,
            step_height: 0.05,
            gravity: crate::STANDARD_GRAVITY,
            generator: Generator::ExtendedCapturePoint(EcpParams::default(), None),
        };
        let solved = solve(model, &walk.plan(), &settings, Cancel::never()).unwrap();
        let traj =
            joint_trajectory(model, &solved.pattern, &ComIkSettings::Newton(NewtonConfig::default()), Cancel::never())
                .unwrap();
        let mut data = Data::new(model);
        let nq = model.nq();
        for k in 0..solved.pattern.timeline.samples {
            let b = traj.base[k];
            let base = Isometry3::from_parts(
                Translation3::new(b[0], b[1], b[2]),
                UnitQuaternion::from_euler_angles(0.0, 0.0, traj.base_yaw[k]),
            );
            forward_kinematics(model, &mut data, &base, &traj.q[k * nq..(k + 1) * nq]);
            let c = center_of_mass(model, &mut data);
            let target = solved.pattern.com.pos[k];
            assert!((c.coords - Vector3::from(target)).norm() < 1e-9, "CoM at sample {k}");
            for (side, feet) in Side::BOTH.into_iter().zip(&solved.pattern.feet) {
                let sole = data.frame_placement(model, model.foot(side).unwrap().sole_frame);
                let f = &feet[k];
                let want = Isometry3::from_parts(
                    Translation3::new(f.x, f.y, f.z),
                    UnitQuaternion::from_euler_angles(0.0, 0.0, f.yaw),
                );
                let d = (sole.to_homogeneous() - want.to_homogeneous()).abs().max();
                assert!(d < 1e-9, "{side:?} sole at sample {k}: {d}");
            }
        }
        assert!(traj.residual.iter().all(|r| *r < 1e-9));
    }

    #[test]
    fn mean_yaw_takes_the_short_arc() {
        assert!((mean_yaw(3.0, -3.0) - std::f64::consts::PI).abs() < 0.2);
        assert!((mean_yaw(0.2, 0.4) - 0.3).abs() < 1e-15);
    }
}
