//! `POST /v1/dynamics/inverse`: the joint torques a motion needs, the
//! ground wrench on each foot and each foot's CoP
//! ([`crate::dynamics::inverse`]: floating-base RNEA with the contact
//! wrenches of Zhu & Thomas 2023 eqs 54–56).

use super::Ctx;
use super::Warning;
use super::cancel::{Cancel, cancelled};
use super::gait::GaitPlanRequest;
use super::motion::{JointTrajectoryIn, ResolvedMotion, resolve_motion};
use super::problem::{Problem, ProblemKind};
use super::units::Unit;
use super::validate::Bound;
use crate::dynamics::contact::{ContactParams, FootWrench};
use crate::dynamics::inverse::{
    InverseDynamicsError, InverseDynamicsInput, InverseDynamicsTrajectory, Unrealisable, inverse_dynamics_trajectory,
};
use crate::model::Model;
use crate::stability::multibody_zmp::MotionError;
use serde::{Deserialize, Serialize};

fn default_friction() -> f64 {
    ContactParams::default().friction
}
fn default_min_normal_force() -> f64 {
    ContactParams::default().min_normal_force
}

/// Contact settings of the double-support split.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ContactIn {
    /// Friction coefficient μ, in (0, 10], default 0.8 (rubber on dry concrete, Virgala et al. 2022 §7.2).
    #[serde(default = "default_friction")]
    #[cfg_attr(feature = "openapi", schema(default = default_friction, exclusive_minimum = 0.0, maximum = 10.0))]
    pub friction: f64,
    /// Least normal force on a foot in double support (N, ≥ 0), default 5.
    #[serde(default = "default_min_normal_force")]
    #[cfg_attr(feature = "openapi", schema(default = default_min_normal_force, minimum = 0.0))]
    pub min_normal_force_n: f64,
}

impl Default for ContactIn {
    fn default() -> ContactIn {
        ContactIn { friction: default_friction(), min_normal_force_n: default_min_normal_force() }
    }
}

impl ContactIn {
    pub(crate) fn params(&self, at: &str) -> Result<ContactParams, Problem> {
        let d = ContactParams::default();
        let p = ContactParams { friction: self.friction, min_normal_force: self.min_normal_force_n, ..d };
        super::limits::FRICTION.check(&format!("{at}/friction"), p.friction)?;
        Bound::non_negative("N").check(&format!("{at}/min_normal_force_n"), p.min_normal_force)?;
        Ok(p)
    }
}

/// A motion whose inverse dynamics to compute.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "plan": {
        "robot": {"preset": "forrest"},
        "walk": {"steps": 4, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2},
        "com_height_m": 0.7,
        "generator": {"type": "extended_capture_point"}
    }
})))]
#[serde(deny_unknown_fields)]
pub struct InverseDynamicsRequest {
    /// A gait plan request: its joint trajectory (Newton CoM IK unless
    /// `com_ik` says otherwise) and its support phases. Give `plan` or `trajectory`.
    #[serde(default)]
    pub plan: Option<Box<GaitPlanRequest>>,
    /// An explicit joint trajectory.
    #[serde(default)]
    pub trajectory: Option<Box<JointTrajectoryIn>>,
    /// Gravity (m/s², along −z), in [0, 100], default 9.80665.
    #[serde(default = "crate::standard_gravity")]
    #[cfg_attr(feature = "openapi", schema(default = crate::standard_gravity, minimum = 0.0, maximum = 100.0))]
    pub gravity_mps2: f64,
    /// Contact settings.
    #[serde(default)]
    pub contact: Option<ContactIn>,
}

/// The ground's wrench on one foot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FootWrenchOut {
    /// Force of the ground on the foot (N, world).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub force_n: [f64; 3],
    /// Its moment about the sole origin (N·m, world axes).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub moment_nm: [f64; 3],
    /// Normal force (N, sole frame).
    pub normal_force_n: f64,
    /// Centre of pressure (m, world); `null` without a positive normal force.
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub cop_m: Option<[f64; 3]>,
    /// Signed distance of the CoP to the sole outline (m, positive inside).
    pub cop_margin_m: Option<f64>,
    /// |tangential| / normal force, to compare with μ.
    pub friction_ratio: Option<f64>,
}

/// A sample whose motion cannot happen as planned.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct UnrealisableOut {
    /// The sample.
    pub sample: usize,
    /// Its time (s).
    pub t_s: f64,
    /// Why, in a sentence.
    pub reason: String,
}

/// A joint's largest torque.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct JointPeakOut {
    /// The joint.
    pub joint: String,
    /// The torque (N·m) or force (N) of largest magnitude, signed.
    pub effort: f64,
    /// When (s).
    pub t_s: f64,
}

/// Torques, wrenches and CoPs along the motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct InverseDynamicsResponse {
    /// Number of samples.
    pub samples: usize,
    /// Sample period (s).
    pub dt_s: f64,
    /// The joints: the columns of `effort`.
    pub joints: Vec<String>,
    /// Unit per joint: `N·m` (revolute) or `N` (prismatic).
    pub effort_units: Vec<Unit>,
    /// Joint efforts per sample: the torque (force) the drive applies along +q.
    pub effort: Vec<Vec<f64>>,
    /// Per sample, the left foot's wrench (`null` off the ground).
    pub left_foot: Vec<Option<FootWrenchOut>>,
    /// Per sample, the right foot's wrench.
    pub right_foot: Vec<Option<FootWrenchOut>>,
    /// Per joint, its largest effort.
    pub peaks: Vec<JointPeakOut>,
    /// Largest base wrench residual max(|f| N, |n| N·m) over the realisable
    /// samples: 0 to round-off when the feet supply what the motion needs.
    pub max_base_residual: f64,
    /// The samples the feet cannot carry as planned.
    pub unrealisable: Vec<UnrealisableOut>,
    /// What deserves attention (a link whose kept inertia is not physical).
    pub warnings: Vec<Warning>,
}

/// Gravity for inverse dynamics, standard gravity when not given (sizing's
/// request still carries it as an `Option`).
pub(crate) fn gravity(g: f64) -> Result<f64, Problem> {
    super::limits::GRAVITY_OR_ZERO.check("/gravity_mps2", g)
}

/// Inverse dynamics of a resolved motion, with the error as a problem.
pub(crate) fn solve_dynamics(
    m: &ResolvedMotion,
    params: &ContactParams,
    gravity: f64,
    cancel: &Cancel,
) -> Result<InverseDynamicsTrajectory, Problem> {
    let input = InverseDynamicsInput { motion: m.sampled(), support: &m.support };
    inverse_dynamics_trajectory(&m.model, &input, params, gravity, cancel).map_err(|e| match e {
        InverseDynamicsError::Cancelled | InverseDynamicsError::Motion(MotionError::Cancelled) => cancelled(),
        InverseDynamicsError::Motion(MotionError::TooFewSamples { .. }) => {
            Problem::invalid(if m.at == "/trajectory" { "/trajectory/q" } else { m.at }, e.to_string())
        }
        InverseDynamicsError::Sample { .. } => Problem::field(ProblemKind::Infeasible, m.at, e.to_string()),
        _ => Problem::invalid(m.at, e.to_string()),
    })
}

pub(crate) fn unrealisable_reason(u: &Unrealisable) -> String {
    match u {
        Unrealisable::StanceFoot { side, realisability: r, cop_margin } => {
            let mut why = Vec::new();
            if !r.cop_inside {
                why.push(match cop_margin {
                    Some(m) => format!("its CoP is {:.1} mm outside the sole", -m * 1e3),
                    None => "it would have to pull on the ground".to_string(),
                });
            }
            if !r.normal_force && r.cop_inside {
                why.push("its normal force is below the minimum".into());
            }
            if !r.friction {
                why.push("it needs more friction than μ allows".into());
            }
            format!("the {} foot alone cannot carry the motion: {}", side.name(), why.join(", "))
        }
        Unrealisable::Feet { residual, .. } => format!(
            "both feet together cannot carry the motion (the ZMP leaves the support polygon, or μ is too small): \
             {:.1} N and {:.1} N·m are missing",
            residual.force.norm(),
            residual.moment.norm()
        ),
    }
}

fn foot_out(w: &FootWrench) -> FootWrenchOut {
    FootWrenchOut {
        force_n: w.force.into(),
        moment_nm: w.moment.into(),
        normal_force_n: w.normal_force,
        cop_m: w.cop.map(|p| p.coords.into()),
        cop_margin_m: w.cop_margin,
        friction_ratio: w.friction_ratio,
    }
}

/// Numbers per sample of an inverse-dynamics reply besides the joint
/// efforts: both feet's wrench, normal force, CoP, margin and friction
/// ratio, and an unrealisable entry.
const DYNAMICS_FIELDS_PER_SAMPLE: usize = 25;

/// The joint torques, foot wrenches and CoPs of a plan or a trajectory.
pub fn inverse_dynamics(req: InverseDynamicsRequest, ctx: &Ctx) -> Result<InverseDynamicsResponse, Problem> {
    let g = gravity(req.gravity_mps2)?;
    let params = req.contact.unwrap_or_default().params("/contact")?;
    let per_sample = |model: &Model| model.nq() + DYNAMICS_FIELDS_PER_SAMPLE;
    let m = resolve_motion(req.plan.as_deref(), req.trajectory.as_deref(), &per_sample, ctx)?;
    let d = solve_dynamics(&m, &params, g, ctx.cancel)?;
    let model = &m.model;
    let nq = d.nq;
    Ok(InverseDynamicsResponse {
        samples: m.samples(),
        dt_s: m.dt,
        joints: model.joints().iter().map(|j| j.name.clone()).collect(),
        effort_units: model.joints().iter().map(|j| Unit::effort(j.kind)).collect(),
        effort: d.tau.chunks(nq.max(1)).map(<[f64]>::to_vec).collect(),
        left_foot: d.feet.iter().map(|f| f[0].as_ref().map(foot_out)).collect(),
        right_foot: d.feet.iter().map(|f| f[1].as_ref().map(foot_out)).collect(),
        peaks: d
            .peaks
            .iter()
            .map(|p| JointPeakOut {
                joint: model.joints()[p.joint].name.clone(),
                effort: p.torque,
                t_s: p.sample as f64 * m.dt,
            })
            .collect(),
        max_base_residual: d.max_base_residual,
        unrealisable: d
            .unrealisable
            .iter()
            .map(|(k, u)| UnrealisableOut { sample: *k, t_s: *k as f64 * m.dt, reason: unrealisable_reason(u) })
            .collect(),
        warnings: super::inertia_warnings(model),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::WarningCode;
    use crate::api::model::{InertiaHandling, RobotModel};
    use crate::model::presets::preset;
    use serde_json::json;

    fn standing(model: &RobotModel) -> InverseDynamicsRequest {
        serde_json::from_value(json!({"trajectory": {"robot": {"model": model}, "dt_s": 0.01, "joints": ["l_knee"],
            "q": vec![[0.0]; 4], "base_m": vec![[0.0, 0.0, 0.915]; 4]}}))
        .unwrap()
    }

    #[test]
    fn a_kept_unphysical_inertia_is_a_warning_of_the_dynamics() {
        let mut wire = RobotModel::from_model(preset("forrest").unwrap());
        let physical = inverse_dynamics(standing(&wire), &Ctx::detached()).unwrap();
        assert!(physical.warnings.is_empty(), "{:?}", physical.warnings);
        // Ixx far above Iyy + Izz: a tensor no rigid body has, kept as given.
        wire.inertia = InertiaHandling::Keep;
        wire.links[3].inertia_kgm2.ixx = 5.0;
        let name = wire.links[3].name.clone();
        let kept = inverse_dynamics(standing(&wire), &Ctx::detached()).unwrap();
        assert_eq!(kept.warnings.len(), 1, "{:?}", kept.warnings);
        assert_eq!(kept.warnings[0].code, WarningCode::UnphysicalInertia);
        assert!(kept.warnings[0].message.contains(&format!("'{name}'")), "{}", kept.warnings[0].message);
    }
}
