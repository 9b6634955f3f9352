//! `POST /v1/kinematics/com-ik`: a CoM target (or a trajectory of them)
//! and both sole poses → joint angles, by Şanlıtürk & Kocabaş 2024's CCGD or Newton.

use super::cancel::cancelled;
use super::gait::{ComIkIn, ComIkMethodIn};
use super::kinematics::finite_origin;
use super::limits::MAX_COM_TARGETS;
use super::limits::{MAX_OUTPUT_VALUES, admit_output, check_com_ik_work, output_values};
use super::memory::Work;
use super::model::{Origin, RobotRef};
use super::problem::{Problem, ProblemKind};
use super::validate::{finite, finite_points};
use super::{Ctx, Warning, WarningCode};
use crate::gait::joints::{ComIkSettings, initial_base};
use crate::kinematics::com_ik::{ComIk, ComIkError, ComIkTarget};
use crate::model::Side;
use nalgebra::{Point3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// CoM targets with fixed feet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "robot": {"preset": "forrest"},
    "ik": {"method": "newton"},
    "left_sole": {"xyz_m": [0.0, 0.12, 0.0]},
    "right_sole": {"xyz_m": [0.0, -0.12, 0.0]},
    "com_m": [[0.03, 0.0, 0.70], [0.03, 0.02, 0.70], [0.03, 0.04, 0.70]]
})))]
#[serde(deny_unknown_fields)]
pub struct ComIkRequest {
    /// The robot.
    pub robot: RobotRef,
    /// The method and its settings.
    pub ik: ComIkIn,
    /// Left sole frame pose (world).
    pub left_sole: Origin,
    /// Right sole frame pose (world).
    pub right_sole: Origin,
    /// Base orientation (world), held fixed; default level, yaw 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!([0.0, 0.0, 0.0]), min_items = 3, max_items = 3))]
    pub base_rpy_rad: [f64; 3],
    /// Where to start the first solve (m, world); default the first target
    /// plus the zero pose's base-to-CoM offset. Later targets start from the
    /// previous solution.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub initial_base_m: Option<[f64; 3]>,
    /// CoM targets (m, world), 1 to 60,000, solved in order; with the
    /// method's iteration cap they must stay within the CoM IK work cap.
    pub com_m: Vec<[f64; 3]>,
}

/// One solved target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ComIkSampleOut {
    /// Joint positions in model order (rad | m).
    pub q: Vec<f64>,
    /// Base position (m, world).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub base_m: [f64; 3],
    /// The CoM reached (m, world).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub com_m: [f64; 3],
    /// |reached − target| (m).
    pub residual_m: f64,
    /// Iterations.
    pub iterations: usize,
}

/// The joint angles for every target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ComIkResponse {
    /// The robot's name.
    pub robot: String,
    /// `newton` or `ccgd`.
    pub method: ComIkMethodIn,
    /// Joint names (the order of each `q`).
    pub joints: Vec<String>,
    /// One result per target.
    pub results: Vec<ComIkSampleOut>,
    /// Joint limits left, and the like.
    pub warnings: Vec<Warning>,
}

/// Numbers per target of the reply besides its joint angles: the base,
/// the CoM reached, the residual and the iteration count.
const FIELDS_PER_TARGET: usize = 8;

/// Solves the CoM IK for every target, polling `ctx.cancel` at every
/// target and every iteration.
pub fn com_ik(req: ComIkRequest, ctx: &Ctx) -> Result<ComIkResponse, Problem> {
    let model = req.robot.resolve("/robot")?;
    let settings = req.ik.settings("/ik")?;
    let n = req.com_m.len();
    if n == 0 || n > MAX_COM_TARGETS {
        return Err(Problem::invalid("/com_m", format!("{n} targets; give 1 to {MAX_COM_TARGETS}")));
    }
    check_com_ik_work(n, &settings, &model, "/ik", "/com_m", "CoM targets")?;
    let per = model.nq() + FIELDS_PER_TARGET;
    admit_output(
        ctx,
        output_values(n, per, model.nq()),
        n,
        Work::Series,
        "/com_m",
        &format!("{n} targets × {per} numbers: give at most {} targets", MAX_OUTPUT_VALUES / per),
    )?;
    finite_points("/com_m", &req.com_m)?;
    let left = finite_origin(&req.left_sole, "/left_sole")?;
    let right = finite_origin(&req.right_sole, "/right_sole")?;
    finite("/base_rpy_rad", &req.base_rpy_rad)?;
    let base_rotation = Origin { xyz_m: [0.0; 3], rpy_rad: req.base_rpy_rad }.to_isometry().rotation;
    let mut ik = ComIk::new(&model)
        .map_err(|e| Problem::field(ProblemKind::Infeasible, "/robot", format!("CoM IK cannot be set up: {e}")))?;
    let mut base = match req.initial_base_m {
        Some(b) => {
            finite("/initial_base_m", &b)?;
            Vector3::from(b)
        }
        None => initial_base(&model, &Vector3::from(req.com_m[0])),
    };
    let mut q = vec![0.0; model.nq()];
    let mut results = Vec::with_capacity(req.com_m.len());
    let mut warnings = Vec::new();
    for (k, c) in req.com_m.iter().enumerate() {
        ctx.cancel.check()?;
        let target = ComIkTarget {
            com: Point3::from(*c),
            left_sole: left,
            right_sole: right,
            base_orientation: UnitQuaternion::from(base_rotation),
        };
        let solved = match &settings {
            ComIkSettings::Ccgd(cfg) => ik.ccgd(&model, &target, cfg, &base, &mut q, ctx.cancel),
            ComIkSettings::Newton(cfg) => ik.newton(&model, &target, cfg, &base, &mut q, ctx.cancel),
        }
        .map_err(|e| match e {
            ComIkError::Cancelled => cancelled(),
            e => Problem::field(
                ProblemKind::Infeasible,
                format!("/com_m/{k}"),
                format!("CoM target {k} ({:.4}, {:.4}, {:.4}) m: {e}", c[0], c[1], c[2]),
            ),
        })?;
        base = solved.base_position;
        for side in Side::BOTH {
            for v in solved.leg(side).violations.iter() {
                warnings.push(Warning::at(
                    WarningCode::JointOutsideLimits,
                    format!("/com_m/{k}"),
                    format!("{} = {:.4} is outside its limits", model.joints()[v.joint].name, v.value),
                ));
            }
        }
        results.push(ComIkSampleOut {
            q: q.clone(),
            base_m: base.into(),
            com_m: solved.com.coords.into(),
            residual_m: solved.residual,
            iterations: solved.iterations,
        });
    }
    warnings.truncate(100);
    Ok(ComIkResponse {
        robot: model.name().to_string(),
        method: req.ik.method,
        joints: model.joints().iter().map(|j| j.name.clone()).collect(),
        results,
        warnings,
    })
}
