//! Inverse dynamics of a walking robot, one sample or a sampled trajectory:
//! joint motion and support → the ground wrench → its split over the feet →
//! floating-base RNEA → joint torques.
//!
//! Per sample k, with the base pose, velocity and acceleration and the
//! joints' `(q, q̇, q̈)`:
//! 1. the forward pass ([`crate::dynamics::forward_motion`]) places every
//!    body (and so both soles: the sole poses are those of the model's
//!    forward kinematics at `q`, which for a joint trajectory from
//!    [`crate::gait::joints::joint_trajectory`] are the planned ones to 1e-9 m)
//!    and gives every body's velocities and accelerations;
//! 2. the ground must supply `(Ṗ − M g⃗, L̇ − M c × g⃗)`
//!    ([`crate::dynamics::rnea::required_ground_wrench`]);
//! 3. the feet in contact (from the support timeline) share it
//!    ([`crate::dynamics::contact::distribute`]: the stance foot in single
//!    support, the QP of Zhu & Thomas 2023 eqs 54–56 in double support);
//! 4. floating-base RNEA's backward pass with those wrenches at the soles
//!    ([`crate::dynamics::rnea_backward`]) gives the joint torques, and the
//!    base wrench residual, which is zero (to round-off and the QP's
//!    tolerance) when the feet supply the required wrench.
//!
//! This is Zhu & Thomas 2023's eq 58 (`τ = invdyn(q, q̇, q̈, F_l, F_r)`) with the
//! contact wrenches from eqs 54–56, here open loop on a planned motion: the
//! paper's Cartesian PD feedback (eq 52) and the acceleration resolution of
//! eq 57 are a controller's business and not modelled.
//!
//! A sample whose wrench the feet cannot supply is **reported, not
//! dropped** ([`Unrealisable`]): in single support the stance foot still
//! takes the whole wrench (its CoP outside the sole, say), so the torques
//! are those the planned motion needs; in double support the torques use
//! the closest wrench the feet can supply, and what is missing shows as the
//! base residual. Either way the motion as planned cannot happen on that
//! sample.
//!
//! Over a trajectory ([`inverse_dynamics_trajectory`]), the base motion comes
//! from the sampled base position and yaw by the same second-order central
//! differences as the joints (`multibody_zmp`'s `base_motions`, roll and
//! pitch zero).
//!
//! Units: N·m (revolute) or N (prismatic) for the torques; N, N·m, m.

use crate::cancel::{Cancel, Cancelled};
use crate::dynamics::contact::{
    ContactDistribution, ContactError, ContactParams, FootContact, FootWrench, Realisability, distribute,
};
use crate::dynamics::rnea::{ExternalWrench, RneaData, SpatialWrench, required_ground_wrench, rnea_backward};
use crate::dynamics::{BaseMotion, forward_motion};
use crate::gait::timeline::{Support, Timeline};
use crate::model::{Data, Model, Side};
use crate::stability::multibody_zmp::{MotionError, SampledMotion, base_motions};
use nalgebra::Vector3;
use std::fmt;

/// Why a sample's motion cannot happen as planned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Unrealisable {
    /// Single support: the stance foot cannot supply the whole wrench (its
    /// CoP outside the sole, too little or negative normal force, or a
    /// friction demand outside the pyramid).
    StanceFoot {
        /// The stance foot.
        side: Side,
        /// Which conditions hold.
        realisability: Realisability,
        /// Signed distance of its CoP to the sole outline \[m\] (positive
        /// inside; `None` without a positive normal force).
        cop_margin: Option<f64>,
    },
    /// Double support: the feet cannot supply the required wrench (its ZMP
    /// outside the support polygon, say); the torques use the closest one.
    Feet {
        /// Required minus supplied, about the midpoint of the soles.
        residual: SpatialWrench,
        /// Its scaled norm ([`crate::dynamics::contact`]).
        scaled_residual: f64,
    },
}

/// One sample's inverse dynamics, besides the torques.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleDynamics {
    /// The ground wrench over the feet (the closest the feet can supply when
    /// `unrealisable` is [`Unrealisable::Feet`]).
    pub distribution: ContactDistribution,
    /// The wrench still missing at the base (world axes, about the base
    /// origin): ≈ 0 when the feet supply the required wrench.
    pub base_residual: SpatialWrench,
    /// Why the motion cannot happen as planned, if it cannot.
    pub unrealisable: Option<Unrealisable>,
}

/// The feet in contact for `support`: a buffer and how many of it are in
/// use (no allocation).
fn contacts<'a>(model: &'a Model, data: &Data, support: Support) -> Result<([FootContact<'a>; 2], usize), Side> {
    let of = |side| FootContact::of(model, data, side).ok_or(side);
    Ok(match support {
        Support::Single(side) => {
            let stance = of(side)?;
            ([stance, stance], 1)
        }
        Support::Double => ([of(Side::Left)?, of(Side::Right)?], 2),
    })
}

/// Why one sample's inverse dynamics cannot be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum SampleError {
    /// The support names a foot the model does not have.
    NoFoot(Side),
    /// The contact distribution failed (bad parameters, solver trouble; a
    /// wrench the feet cannot supply is reported as [`Unrealisable`]
    /// instead).
    Contact(ContactError),
}

impl fmt::Display for SampleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoFoot(side) => {
                write!(f, "the support needs the {} foot, which the model does not have", side.name())
            }
            Self::Contact(error) => error.fmt(f),
        }
    }
}

impl std::error::Error for SampleError {}

/// Why a trajectory's inverse dynamics cannot be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum InverseDynamicsError {
    /// The motion, its support or the gravity is unusable (gravity must be
    /// finite and ≥ 0).
    Motion(MotionError),
    /// A contact parameter is out of range.
    Parameters(ContactError),
    /// Sample `sample` failed.
    Sample {
        /// The sample.
        sample: usize,
        /// What failed.
        error: SampleError,
    },
    /// The caller's [`Cancel`] was set.
    Cancelled,
}

impl From<Cancelled> for InverseDynamicsError {
    fn from(_: Cancelled) -> Self {
        Self::Cancelled
    }
}

impl fmt::Display for InverseDynamicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Motion(error) => error.fmt(f),
            Self::Parameters(error) => error.fmt(f),
            Self::Sample { sample, error } => write!(f, "sample {sample}: {error}"),
            Self::Cancelled => Cancelled.fmt(f),
        }
    }
}

impl std::error::Error for InverseDynamicsError {}

/// Inverse dynamics of one sample (module doc): base motion `base` (world,
/// [`BaseMotion`]), joints `q`, `qd`, `qdd` (length `model.nq()`), the feet
/// in contact `support`, contact settings `params`, gravity `gravity`
/// \[m/s², positive, along −z\]. Writes the joint torques \[N·m | N\] into
/// `tau_out`. In single support nothing is allocated; the double-support QP
/// allocates its solver and polls `cancel` once per iteration.
///
/// # Panics
/// On vectors of the wrong length or scratch made for another model.
#[allow(clippy::too_many_arguments)] // the RNEA signature plus support and contact settings
pub fn inverse_dynamics_sample(
    model: &Model,
    data: &mut Data,
    rnea: &mut RneaData,
    base: &BaseMotion,
    (q, qd, qdd): (&[f64], &[f64], &[f64]),
    support: Support,
    params: &ContactParams,
    gravity: f64,
    tau_out: &mut [f64],
    cancel: &Cancel,
) -> Result<SampleDynamics, SampleError> {
    forward_motion(model, data, &mut rnea.motion, base, q, qd, qdd);
    let required = required_ground_wrench(model, data, rnea, gravity);
    let (feet, n) = contacts(model, data, support).map_err(SampleError::NoFoot)?;
    let (distribution, unrealisable) = match distribute(&required, &feet[..n], params, cancel) {
        Ok(d) => {
            let why = match support {
                Support::Single(side) if !d.is_realisable() => Some(Unrealisable::StanceFoot {
                    side,
                    realisability: d.realisability,
                    cop_margin: d.foot(side).and_then(|f| f.cop_margin),
                }),
                _ => None,
            };
            (d, why)
        }
        Err(ContactError::Infeasible { residual, scaled_residual, best }) => {
            (*best, Some(Unrealisable::Feet { residual, scaled_residual }))
        }
        Err(error) => return Err(SampleError::Contact(error)),
    };
    let placeholder = ExternalWrench { frame: 0, force: Vector3::zeros(), moment: Vector3::zeros() };
    let mut external = [placeholder; 2];
    let mut m = 0;
    for w in distribution.external().into_iter().flatten() {
        external[m] = w;
        m += 1;
    }
    let base_residual = rnea_backward(model, data, rnea, gravity, &external[..m], tau_out);
    Ok(SampleDynamics { distribution, base_residual, unrealisable })
}

/// Sampled motion and the support at every sample: what
/// [`inverse_dynamics_trajectory`] needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InverseDynamicsInput<'a> {
    /// Joint and base motion at a fixed period (as for the multibody ZMP).
    pub motion: SampledMotion<'a>,
    /// The feet in contact at each sample ([`supports`] expands a timeline).
    pub support: &'a [Support],
}

/// The support at every sample of `timeline`.
pub fn supports(timeline: &Timeline) -> Vec<Support> {
    (0..timeline.samples).map(|k| timeline.phase_at(k).support).collect()
}

/// A joint's largest torque magnitude over a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointPeak {
    /// The joint (index into [`Model::joints`]).
    pub joint: usize,
    /// The torque of largest magnitude, with its sign \[N·m | N\].
    pub torque: f64,
    /// Where (the first sample, on a tie).
    pub sample: usize,
}

/// Inverse dynamics along a trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct InverseDynamicsTrajectory {
    /// Joints per sample (`model.nq()`).
    pub nq: usize,
    /// Joint torques, sample-major: `tau[k * nq + j]` \[N·m | N\].
    pub tau: Vec<f64>,
    /// Per sample, each foot's share of the ground wrench (left, right;
    /// `None` off the ground), with its CoP.
    pub feet: Vec<[Option<FootWrench>; 2]>,
    /// Per sample, the base wrench residual (world axes, about the base
    /// origin).
    pub base_residual: Vec<SpatialWrench>,
    /// The samples whose motion cannot happen as planned, and why.
    pub unrealisable: Vec<(usize, Unrealisable)>,
    /// Largest `max(|f|, |n|)` of the base residual over the samples the
    /// feet can supply \[N | N·m\] (0 if there are none).
    pub max_base_residual: f64,
    /// Where.
    pub worst_residual_sample: Option<usize>,
    /// Per joint, its largest torque.
    pub peaks: Vec<JointPeak>,
}

fn check(model: &Model, input: &InverseDynamicsInput, gravity: f64) -> Result<(), MotionError> {
    input.motion.check(model)?;
    if !(gravity.is_finite() && gravity >= 0.0) {
        return Err(MotionError::BadGravity(gravity));
    }
    let n = input.motion.samples();
    if input.support.len() != n {
        return Err(MotionError::Length { what: "support", expected: n, found: input.support.len() });
    }
    Ok(())
}

/// Inverse dynamics at every sample of `input` (module doc) with contact
/// settings `params` under gravity `gravity` \[m/s², positive, along −z\].
/// Allocates the result, the base motions and the double-support QPs; the
/// RNEA passes allocate nothing. Polls `cancel` at every sample and every
/// iteration of the double-support QP.
pub fn inverse_dynamics_trajectory(
    model: &Model,
    input: &InverseDynamicsInput,
    params: &ContactParams,
    gravity: f64,
    cancel: &Cancel,
) -> Result<InverseDynamicsTrajectory, InverseDynamicsError> {
    check(model, input, gravity).map_err(InverseDynamicsError::Motion)?;
    params.check().map_err(InverseDynamicsError::Parameters)?;
    let (n, nq) = (input.motion.samples(), model.nq());
    let bases = base_motions(&input.motion);
    let (mut data, mut rnea) = (Data::new(model), RneaData::new(model));
    let mut out = InverseDynamicsTrajectory {
        nq,
        tau: vec![0.0; n * nq],
        feet: Vec::with_capacity(n),
        base_residual: Vec::with_capacity(n),
        unrealisable: Vec::new(),
        max_base_residual: 0.0,
        worst_residual_sample: None,
        peaks: (0..nq).map(|joint| JointPeak { joint, torque: 0.0, sample: 0 }).collect(),
    };
    let m = &input.motion;
    for (k, base) in bases.iter().enumerate() {
        cancel.check()?;
        let j = k * nq..(k + 1) * nq;
        let joints = (&m.q[j.clone()], &m.qd[j.clone()], &m.qdd[j.clone()]);
        let tau = &mut out.tau[j];
        let support = input.support[k];
        let sample =
            inverse_dynamics_sample(model, &mut data, &mut rnea, base, joints, support, params, gravity, tau, cancel)
                .map_err(|error| match error {
                SampleError::Contact(ContactError::Cancelled) => InverseDynamicsError::Cancelled,
                error => InverseDynamicsError::Sample { sample: k, error },
            })?;
        for (peak, &t) in out.peaks.iter_mut().zip(tau.iter()) {
            if t.abs() > peak.torque.abs() {
                (peak.torque, peak.sample) = (t, k);
            }
        }
        match sample.unrealisable {
            Some(why) => out.unrealisable.push((k, why)),
            None => {
                let r = sample.base_residual.max_norm();
                if out.worst_residual_sample.is_none() || r > out.max_base_residual {
                    (out.max_base_residual, out.worst_residual_sample) = (r, Some(k));
                }
            }
        }
        out.feet.push(sample.distribution.feet);
        out.base_residual.push(sample.base_residual);
    }
    Ok(out)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::STANDARD_GRAVITY as G;
    use crate::dynamics::contact::side_index;
    use crate::gait::extended_capture_point::EcpParams;
    use crate::gait::footsteps::WalkParameters;
    use crate::gait::joints::{ComIkSettings, JointTrajectory, joint_trajectory};
    use crate::gait::plan::GaitPattern;
    use crate::gait::solve::{GaitSettings, Generator, solve};
    use crate::kinematics::com_ik::NewtonConfig;
    use crate::kinematics::{center_of_mass, com_jacobian, frame_jacobian_to};
    use crate::model::presets::preset;
    use nalgebra::{Isometry3, Matrix6xX, Translation3, UnitQuaternion, Vector6};

    /// Zhu & Thomas 2023's walk on FORREST (0.2 m steps, 0.24 m wide, 0.8 s single
    /// and 0.2 s double support, CoM at 0.70 m, extended capture point,
    /// Newton CoM IK at 200 Hz).
    pub(crate) fn forrest_walk(walk: &WalkParameters) -> (GaitPattern, JointTrajectory) {
        let model = preset("forrest").unwrap();
        let settings = GaitSettings {
            dt: 0.005,
            com_height: 0.7,
            step_height: 0.05,
            gravity: G,
            generator: Generator::ExtendedCapturePoint(EcpParams::default(), None),
        };
        let pattern = solve(model, &walk.plan(), &settings, Cancel::never()).unwrap().pattern;
        let traj = joint_trajectory(model, &pattern, &ComIkSettings::Newton(NewtonConfig::default()), Cancel::never())
            .unwrap();
        (pattern, traj)
    }

    /// A static pose in double support, checked against the floating-base
    /// equation of motion written with Jacobians instead of recursions:
    /// at rest `τ = G(q) − Σ_i J_iᵀ w_i` over the joint columns, with
    /// `G_j = M g ∂c_z/∂q_j` from the CoM Jacobian and `J_i` the sole
    /// Jacobians (world-aligned, at the sole origins; `kinematics/`) applied
    /// to each foot's wrench `w_i = (f_i, n_i)` about its sole origin. The
    /// base rows give the other half: `0 = M g ẑ-row − Σ J_{i,base}ᵀ w_i`,
    /// i.e. the residual. Crouched FORREST leaning forward and left, the
    /// soles level on the ground. 1e-8 N·m: round-off on ~100 N·m plus the
    /// QP's 1e-9 scaled tolerance (it only moves the wrenches along the
    /// directions the base rows check).
    #[test]
    fn a_static_pose_in_double_support_obeys_the_jacobian_transpose_identity() {
        let model = preset("forrest").unwrap();
        let (mut data, mut rnea) = (Data::new(model), RneaData::new(model));
        let mut q = [0.0; 12];
        for side in Side::BOTH {
            let leg = &model.leg(side).unwrap().joints;
            q[leg[2]] = 0.4; // hip pitch
            q[leg[3]] = -0.8; // knee
            q[leg[4]] = 0.4; // ankle pitch: the sole level again
        }
        // Base placed so that the left sole is at the world origin, level.
        crate::kinematics::forward_kinematics(model, &mut data, &Isometry3::identity(), &q);
        let sole = data.frame_placement(model, model.foot(Side::Left).unwrap().sole_frame);
        let base = BaseMotion::at_rest(Isometry3::from_parts(
            Translation3::from(-sole.translation.vector),
            UnitQuaternion::identity(),
        ));
        let zero = [0.0; 12];
        let mut tau = [0.0; 12];
        let sample = inverse_dynamics_sample(
            model,
            &mut data,
            &mut rnea,
            &base,
            (&q, &zero, &zero),
            Support::Double,
            &ContactParams::default(),
            G,
            &mut tau,
            Cancel::never(),
        )
        .unwrap();
        assert!(sample.unrealisable.is_none());
        assert!(sample.base_residual.max_norm() < 1e-6, "{:?}", sample.base_residual);
        center_of_mass(model, &mut data);
        com_jacobian(model, &mut data);
        let weight = model.total_mass() * G;
        let mut generalised = nalgebra::DVector::from_iterator(18, data.com_jacobian.row(2).iter().map(|v| v * weight));
        let mut jac = Matrix6xX::zeros(18);
        for foot in sample.distribution.feet.iter().flatten() {
            frame_jacobian_to(model, &data, foot.frame, &mut jac);
            let w = Vector6::new(foot.force.x, foot.force.y, foot.force.z, foot.moment.x, foot.moment.y, foot.moment.z);
            generalised -= jac.transpose() * w;
        }
        for j in 0..12 {
            assert!((tau[j] - generalised[6 + j]).abs() < 1e-8, "joint {j}: {} vs {}", tau[j], generalised[6 + j]);
        }
        assert!(generalised.rows(0, 6).norm() < 1e-6, "base rows {:?}", generalised.rows(0, 6));
        assert!(tau.iter().any(|t| t.abs() > 5.0), "the crouch loads the knees");
    }

    /// End to end on Zhu & Thomas 2023's walk (4 steps here; the bench runs 8): the
    /// base residual stays at the QP's tolerance at every sample the feet can
    /// supply, Σ contact wrenches = Ṗ − M g⃗ (that is what a zero residual
    /// says), every realisable foot's CoP is inside its sole, and the peak
    /// torques are printed against Table 2's ratings and held to them
    /// loosely (below the rating; the sagittal joints visibly loaded).
    #[test]
    fn forrest_walk_inverse_dynamics() {
        let model = preset("forrest").unwrap();
        let (pattern, traj) = forrest_walk(&WalkParameters::straight(4, 0.2, 0.24));
        let support = supports(&pattern.timeline);
        let input = InverseDynamicsInput { motion: SampledMotion::of(&traj, pattern.timeline.dt), support: &support };
        let out = inverse_dynamics_trajectory(model, &input, &ContactParams::default(), G, Cancel::never()).unwrap();
        let n = pattern.timeline.samples;
        assert_eq!((out.tau.len(), out.feet.len(), out.base_residual.len()), (n * 12, n, n));
        eprintln!(
            "FORREST walk, {n} samples: max base residual {:.2e} (sample {:?}); {} unrealisable samples",
            out.max_base_residual,
            out.worst_residual_sample,
            out.unrealisable.len()
        );
        for (k, why) in out.unrealisable.iter().take(5) {
            eprintln!("  sample {k} (t = {:.3} s): {why:?}", *k as f64 * pattern.timeline.dt);
        }
        assert!(out.max_base_residual < 1e-6, "{}", out.max_base_residual);
        for (k, feet) in out.feet.iter().enumerate() {
            let realisable = !out.unrealisable.iter().any(|(s, _)| *s == k);
            for side in Side::BOTH {
                let in_contact = match support[k] {
                    Support::Double => true,
                    Support::Single(s) => s == side,
                };
                let foot = &feet[side_index(side)];
                assert_eq!(foot.is_some(), in_contact, "sample {k} {side:?}");
                if let (Some(f), true) = (foot, realisable) {
                    assert!(f.cop_margin.unwrap() >= -1e-9, "sample {k} {side:?}: {:?}", f.cop_margin);
                }
            }
        }
        eprintln!("  joint          peak τ [N·m]   at t [s]   Table 2 [N·m]");
        for peak in &out.peaks {
            let joint = &model.joints()[peak.joint];
            let limit = joint.limits.effort.unwrap();
            eprintln!(
                "  {:<14} {:>10.1}   {:>8.3}   {:>8.0}  ({:.0} %)",
                joint.name,
                peak.torque,
                peak.sample as f64 * pattern.timeline.dt,
                limit,
                100.0 * peak.torque.abs() / limit
            );
            assert!(peak.torque.abs() < limit, "{} peak {} above Table 2's {limit}", joint.name, peak.torque);
        }
        for name in ["l_hip_pitch", "l_knee", "l_ankle_pitch", "l_hip_roll", "l_ankle_roll"] {
            let peak = out.peaks[model.joint_index(name).unwrap()];
            assert!(peak.torque.abs() > 5.0, "{name}: {peak:?}");
        }
    }

    #[test]
    fn bad_trajectory_inputs_are_typed_errors() {
        let model = preset("forrest").unwrap();
        let n = 6;
        let q = vec![0.0; 12 * n];
        let base = vec![[0.0, 0.0, 0.9]; n];
        let yaw = vec![0.0; n];
        let support = vec![Support::Double; n];
        let motion = SampledMotion { nq: 12, q: &q, qd: &q, qdd: &q, base: &base, base_yaw: &yaw, dt: 0.01 };
        let ok = InverseDynamicsInput { motion, support: &support };
        let p = ContactParams::default();
        assert!(inverse_dynamics_trajectory(model, &ok, &p, G, Cancel::never()).is_ok());
        let mut nan = q.clone();
        nan[12 * 4 + 3] = f64::NAN;
        let cases = [
            (
                InverseDynamicsInput { support: &support[1..], ..ok },
                InverseDynamicsError::Motion(MotionError::Length { what: "support", expected: 6, found: 5 }),
            ),
            (
                InverseDynamicsInput { motion: SampledMotion { qdd: &nan, ..motion }, ..ok },
                InverseDynamicsError::Motion(MotionError::NonFinite { what: "qdd", sample: 4 }),
            ),
            (
                InverseDynamicsInput { motion: SampledMotion { dt: -1.0, ..motion }, ..ok },
                InverseDynamicsError::Motion(MotionError::BadDt(-1.0)),
            ),
        ];
        for (input, want) in cases {
            assert_eq!(
                inverse_dynamics_trajectory(model, &input, &p, G, Cancel::never()),
                Err(want.clone()),
                "{want:?}"
            );
        }
        assert!(
            matches!(inverse_dynamics_trajectory(model, &ok, &p, f64::NAN, Cancel::never()), Err(InverseDynamicsError::Motion(MotionError::BadGravity(g))) if g.is_nan())
        );
        let bad = ContactParams { friction: -1.0, ..p };
        assert!(matches!(
            inverse_dynamics_trajectory(model, &ok, &bad, G, Cancel::never()),
            Err(InverseDynamicsError::Parameters(ContactError::Parameter { name: "friction", .. }))
        ));
    }
}
