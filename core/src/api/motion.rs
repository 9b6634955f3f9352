//! A whole-body motion from a request: a gait plan (its joint trajectory
//! by CoM IK) or an explicit joint trajectory. The multibody ZMP, inverse
//! dynamics and actuator sizing all start here.

use super::Ctx;
use super::cancel::{Cancel, Cancelled};
use super::gait::{ComIkIn, ComIkMethodIn, GaitPlanRequest, ik_problem, per_sample_reply, solve_request};
use super::limits::MAX_TRAJECTORY_SAMPLES;
use super::limits::{MAX_OUTPUT_VALUES, admit_output, output_values};
use super::memory::Work;
use super::model::RobotRef;
use super::problem::Problem;
use super::validate::{finite, finite_points};
use crate::gait::joints::{differentiate, joint_trajectory};
use crate::gait::timeline::Support;
use crate::kinematics::forward_kinematics;
use crate::model::{Data, Model, Side};
use crate::stability::multibody_zmp::SampledMotion;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// Which feet are on the ground.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum SupportIn {
    /// Both feet.
    Double,
    /// The left foot only.
    Left,
    /// The right foot only.
    Right,
}

/// An explicit joint trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct JointTrajectoryIn {
    /// The robot.
    pub robot: RobotRef,
    /// Sample period (s), in (0, 1].
    pub dt_s: f64,
    /// Joint names: the columns of `q` (joints not named stay at 0).
    pub joints: Vec<String>,
    /// Joint positions per sample (rad | m), at most 100,000 samples;
    /// velocities and accelerations are taken by central differences
    /// (second order in dt).
    pub q: Vec<Vec<f64>>,
    /// Base position per sample (m, world).
    pub base_m: Vec<[f64; 3]>,
    /// Base yaw per sample (rad; roll and pitch zero); default all 0.
    #[serde(default)]
    pub base_yaw_rad: Option<Vec<f64>>,
    /// The planned ZMP per sample to compare with (m, world); default: no
    /// comparison. Multibody ZMP only.
    #[serde(default)]
    pub planned_zmp_m: Option<Vec<[f64; 2]>>,
    /// The feet on the ground per sample, for inverse dynamics and sizing;
    /// default: a foot whose sole is within 1 mm of the lowest sole.
    #[serde(default)]
    pub support: Option<Vec<SupportIn>>,
}

/// A sole within this of the lowest one counts as on the ground when the
/// support is inferred \[m\]: a millimetre, well above round-off and well
/// below any swing foot's clearance.
pub const CONTACT_HEIGHT_M: f64 = 1e-3;

/// What was walked, for energy per step and per metre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Walked {
    /// Steps taken.
    pub steps: usize,
    /// Horizontal distance of the CoM from the first to the last sample \[m\].
    pub distance_m: f64,
}

/// A motion ready for the multibody computations.
pub(crate) struct ResolvedMotion {
    pub model: Cow<'static, Model>,
    pub nq: usize,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    pub base: Vec<[f64; 3]>,
    pub base_yaw: Vec<f64>,
    pub dt: f64,
    /// The plan's ZMP, or the trajectory's `planned_zmp_m`.
    pub planned_zmp: Option<Vec<[f64; 2]>>,
    pub support: Vec<Support>,
    /// With a plan.
    pub walked: Option<Walked>,
    /// Where the motion came from in the request (`/plan`, `/trajectory`).
    pub at: &'static str,
}

impl ResolvedMotion {
    pub fn samples(&self) -> usize {
        self.base.len()
    }

    pub fn sampled(&self) -> SampledMotion<'_> {
        SampledMotion {
            nq: self.nq,
            q: &self.q,
            qd: &self.qd,
            qdd: &self.qdd,
            base: &self.base,
            base_yaw: &self.base_yaw,
            dt: self.dt,
        }
    }
}

/// The motion of `plan` (Newton CoM IK unless its `com_ik` says otherwise)
/// or of `trajectory`: exactly one must be given. Before anything is
/// solved, the caller's reply of `reply_per_sample(model)` numbers per
/// sample is checked against [`super::limits::MAX_OUTPUT_VALUES`], and a
/// plan's CoM IK work against [`super::limits::MAX_COM_IK_WORK`]. Polls
/// `cancel` at every sample.
pub(crate) fn resolve_motion(
    plan: Option<&GaitPlanRequest>,
    trajectory: Option<&JointTrajectoryIn>,
    reply_per_sample: &dyn Fn(&Model) -> usize,
    ctx: &Ctx,
) -> Result<ResolvedMotion, Problem> {
    match (plan, trajectory) {
        (Some(plan), None) => from_plan(plan, reply_per_sample, ctx),
        (None, Some(tr)) => from_trajectory(tr, reply_per_sample, ctx),
        (Some(_), Some(_)) => Err(Problem::invalid("/trajectory", "give either plan or trajectory, not both")),
        (None, None) => {
            Err(Problem::invalid("/plan", "give a gait plan request (plan) or a joint trajectory (trajectory)"))
        }
    }
}

fn from_plan(
    plan: &GaitPlanRequest,
    reply_per_sample: &dyn Fn(&Model) -> usize,
    ctx: &Ctx,
) -> Result<ResolvedMotion, Problem> {
    let ik = plan.com_ik.unwrap_or(ComIkIn {
        method: ComIkMethodIn::Newton,
        tolerance_m: None,
        step_m: None,
        max_iterations: None,
    });
    let settings = ik.settings("/plan/com_ik")?;
    let reply = per_sample_reply(plan, reply_per_sample, 0);
    let (model, gait, solved) =
        solve_request(plan, Some((&settings, "/com_ik")), &|m| Work::Dynamics { nq: m.nq() }, &reply, ctx)
            .map_err(|p| p.under("/plan"))?;
    let joints = joint_trajectory(&model, &solved.pattern, &settings, ctx.cancel)
        .map_err(|e| ik_problem(e, gait.dt).under("/plan"))?;
    let pattern = &solved.pattern;
    let support = (0..pattern.timeline.samples).map(|k| pattern.timeline.phase_at(k).support).collect();
    let com = &pattern.com.pos;
    let distance_m = match (com.first(), com.last()) {
        (Some(a), Some(b)) => (b[0] - a[0]).hypot(b[1] - a[1]),
        _ => 0.0,
    };
    Ok(ResolvedMotion {
        nq: joints.nq,
        q: joints.q,
        qd: joints.qd,
        qdd: joints.qdd,
        base: joints.base,
        base_yaw: joints.base_yaw,
        dt: gait.dt,
        planned_zmp: Some(pattern.zmp_implied.clone()),
        support,
        walked: Some(Walked { steps: pattern.plan.steps.len(), distance_m }),
        at: "/plan",
        model,
    })
}

fn from_trajectory(
    tr: &JointTrajectoryIn,
    reply_per_sample: &dyn Fn(&Model) -> usize,
    ctx: &Ctx,
) -> Result<ResolvedMotion, Problem> {
    let model = tr.robot.resolve("/trajectory/robot")?;
    let n = tr.q.len();
    if n > MAX_TRAJECTORY_SAMPLES {
        return Err(Problem::invalid("/trajectory/q", format!("{n} samples; at most {MAX_TRAJECTORY_SAMPLES}")));
    }
    let per = reply_per_sample(&model).max(1);
    admit_output(
        ctx,
        output_values(n, per, 0),
        n,
        Work::Dynamics { nq: model.nq() },
        "/trajectory/q",
        &format!("{n} samples × {per} numbers: give fewer samples (at most {})", MAX_OUTPUT_VALUES / per),
    )?;
    let nq = model.nq();
    let mut columns = Vec::with_capacity(tr.joints.len());
    for (i, name) in tr.joints.iter().enumerate() {
        let j = model.joint_index(name).ok_or_else(|| {
            Problem::invalid(
                format!("/trajectory/joints/{i}"),
                format!("no joint '{}' in robot '{}'", name, model.name()),
            )
        })?;
        columns.push(j);
    }
    let mut q = vec![0.0; n * nq];
    for (k, row) in tr.q.iter().enumerate() {
        if row.len() != columns.len() {
            return Err(Problem::invalid(
                format!("/trajectory/q/{k}"),
                format!("{} values for {} joints", row.len(), columns.len()),
            ));
        }
        finite(&format!("/trajectory/q/{k}"), row)?;
        for (&j, &v) in columns.iter().zip(row) {
            q[k * nq + j] = v;
        }
    }
    let base_yaw = tr.base_yaw_rad.clone().unwrap_or_else(|| vec![0.0; n]);
    let lengths = [
        ("base_m", Some(tr.base_m.len())),
        ("base_yaw_rad", Some(base_yaw.len())),
        ("planned_zmp_m", tr.planned_zmp_m.as_ref().map(Vec::len)),
        ("support", tr.support.as_ref().map(Vec::len)),
    ];
    for (field, len) in lengths {
        if let Some(len) = len.filter(|&l| l != n) {
            return Err(Problem::invalid(format!("/trajectory/{field}"), format!("{len} samples where q has {n}")));
        }
    }
    super::limits::SAMPLE_PERIOD.check("/trajectory/dt_s", tr.dt_s)?;
    finite_points("/trajectory/base_m", &tr.base_m)?;
    finite("/trajectory/base_yaw_rad", &base_yaw)?;
    let (mut qd, mut qdd) = (vec![0.0; n * nq], vec![0.0; n * nq]);
    differentiate(&q, nq, n, tr.dt_s, &mut qd, &mut qdd);
    let support = match &tr.support {
        Some(s) => s
            .iter()
            .map(|s| match s {
                SupportIn::Double => Support::Double,
                SupportIn::Left => Support::Single(Side::Left),
                SupportIn::Right => Support::Single(Side::Right),
            })
            .collect(),
        None => infer_support(&model, &q, &tr.base_m, &base_yaw, ctx.cancel)?,
    };
    Ok(ResolvedMotion {
        nq,
        q,
        qd,
        qdd,
        base: tr.base_m.clone(),
        base_yaw,
        dt: tr.dt_s,
        planned_zmp: tr.planned_zmp_m.clone(),
        support,
        walked: None,
        at: "/trajectory",
        model,
    })
}

/// Per sample, the feet whose soles are within [`CONTACT_HEIGHT_M`] of the
/// lower one (both when the model has fewer than two feet: the contact
/// code then says what is missing).
fn infer_support(
    model: &Model,
    q: &[f64],
    base: &[[f64; 3]],
    yaw: &[f64],
    cancel: &Cancel,
) -> Result<Vec<Support>, Cancelled> {
    let (Some(left), Some(right)) = (model.foot(Side::Left), model.foot(Side::Right)) else {
        return Ok(vec![Support::Double; base.len()]);
    };
    let nq = model.nq();
    let mut data = Data::new(model);
    (0..base.len())
        .map(|k| {
            cancel.check()?;
            let [x, y, z] = base[k];
            let pose =
                Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(0.0, 0.0, yaw[k]));
            forward_kinematics(model, &mut data, &pose, &q[k * nq..(k + 1) * nq]);
            let zl = data.frame_placement(model, left.sole_frame).translation.z;
            let zr = data.frame_placement(model, right.sole_frame).translation.z;
            Ok(if (zl - zr).abs() <= CONTACT_HEIGHT_M {
                Support::Double
            } else if zl < zr {
                Support::Single(Side::Left)
            } else {
                Support::Single(Side::Right)
            })
        })
        .collect()
}
