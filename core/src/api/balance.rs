//! `POST /v1/stability/static` (a pose on a slope) and
//! `POST /v1/stability/push` (a push during a planned walk).

use super::cancel::cancelled;
use super::gait::{GaitPlanRequest, per_sample_reply, solve_request};
use super::kinematics::{finite_origin, joint_vector};
use super::memory::Work;
use super::model::{RobotRef, SideName};
use super::problem::{Problem, ProblemKind};
use super::validate::{Bound, finite, finite_points};
use super::{Ctx, Warning, WarningCode};
use crate::kinematics::{center_of_mass, forward_kinematics};
use crate::model::{Data, Side};
use crate::stability::friction::RUBBER_ON_DRY_CONCRETE;
use crate::stability::incline::{InclineError, InclineInput, InclineInputName, SlopeLimitKind, incline_check};
use crate::stability::push::{
    DEFAULT_SETTLE_TIME, Push, PushController, PushError, PushOutcome, PushParam, PushPlan, PushTrace, largest_push,
    simulate_push_to,
};
use crate::stability::support_polygon::SupportPolygon;
use nalgebra::{Point2, Point3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

fn default_mu() -> f64 {
    RUBBER_ON_DRY_CONCRETE
}

fn both_feet() -> Vec<SideName> {
    vec![SideName::Left, SideName::Right]
}

/// A robot pose standing on the slope (the pose's world frame is the slope
/// frame: x along the slope in the walking direction, z normal to it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct PoseIn {
    /// The robot.
    pub robot: RobotRef,
    /// Joint positions by name (rad | m); others at 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!({})))]
    pub joint_positions: BTreeMap<String, f64>,
    /// Base pose in the slope frame; default: placed so that the lowest
    /// contact sole rests on the slope, base level with it.
    #[serde(default)]
    pub base: Option<super::model::Origin>,
    /// Feet on the slope (default both).
    #[serde(default = "both_feet")]
    #[cfg_attr(feature = "openapi", schema(default = both_feet))]
    pub contact: Vec<SideName>,
}

/// A static pose on a slope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "pose": {"robot": {"preset": "forrest"}, "joint_positions": {"l_knee": -0.4, "r_knee": -0.4, "l_hip_pitch": 0.2, "r_hip_pitch": 0.2, "l_ankle_pitch": 0.2, "r_ankle_pitch": 0.2}},
    "slope_rad": 0.08,
    "mu": 0.8
})))]
#[serde(deny_unknown_fields)]
pub struct StaticRequest {
    /// A robot pose (give `pose`, or `cog_m` with `support_polygon_m`).
    #[serde(default)]
    pub pose: Option<PoseIn>,
    /// CoG in the slope frame (m), with `support_polygon_m`.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub cog_m: Option<[f64; 3]>,
    /// Support polygon on the slope (slope frame x–y, m); hulled.
    #[serde(default)]
    pub support_polygon_m: Option<Vec<[f64; 2]>>,
    /// Slope angle φ (rad) in the walking direction, |φ| < π/2: φ > 0
    /// walks uphill (gravity in the slope frame is g (−sin φ, 0, −cos φ)).
    pub slope_rad: f64,
    /// Friction coefficient, in (0, 10], default 0.8 (Virgala et al. 2022: rubber on dry concrete).
    #[serde(default = "default_mu")]
    #[cfg_attr(feature = "openapi", schema(default = default_mu))]
    pub mu: f64,
}

/// What sets a slope limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum SlopeBinding {
    /// The CoG's projection leaves the support polygon over its front edge.
    TipForward,
    /// The CoG's projection leaves the support polygon over its back edge.
    TipBackward,
    /// The soles slide: the slope's tangent exceeds the friction coefficient.
    Slip,
}

/// A slope limit and what sets it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SlopeLimitOut {
    /// The slope (rad).
    pub slope_rad: f64,
    /// What sets it.
    pub binding: SlopeBinding,
}

/// The static check on the slope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct StaticResponse {
    /// The CoG (m, slope frame).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub cog_m: [f64; 3],
    /// The support polygon (m, slope frame x–y), counter-clockwise.
    pub support_polygon_m: Vec<[f64; 2]>,
    /// Gravity's direction in the slope frame (unit).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub gravity_direction: [f64; 3],
    /// The CoG projected along gravity onto the slope (m).
    #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
    pub projection_m: [f64; 2],
    /// Signed margin of the projection (m; < 0 outside): the tip-over margin.
    pub margin_m: f64,
    /// The nearest support-polygon edge (its two end points, m).
    pub nearest_edge_m: [[f64; 2]; 2],
    /// Virgala et al. 2022 eq 55: the shift x_N = h tan φ (along +x) the CoG needs to stay over the same point (m).
    pub cog_shift_m: f64,
    /// The slope at which the pose tips forward (rad), if it can tip along x.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_forward_rad: Option<f64>,
    /// The slope at which it tips backward (rad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_backward_rad: Option<f64>,
    /// Slip limit atan μ (rad).
    pub slip_limit_rad: f64,
    /// Steepest uphill slope the pose stands on, and what limits it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steepest_uphill: Option<SlopeLimitOut>,
    /// Steepest downhill slope (negative), and what limits it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steepest_downhill: Option<SlopeLimitOut>,
    /// The projection leaves the polygon at this slope.
    pub tips_over: bool,
    /// tan|φ| > μ.
    pub slips: bool,
    /// Neither.
    pub stands: bool,
    /// E.g. a contact sole not on the slope.
    pub warnings: Vec<Warning>,
}

fn binding(b: SlopeLimitKind) -> SlopeBinding {
    match b {
        SlopeLimitKind::TipForward => SlopeBinding::TipForward,
        SlopeLimitKind::TipBackward => SlopeBinding::TipBackward,
        SlopeLimitKind::Slip => SlopeBinding::Slip,
    }
}

/// Static stability of a pose on a slope.
pub fn static_check(req: StaticRequest, _ctx: &Ctx) -> Result<StaticResponse, Problem> {
    let mut warnings = Vec::new();
    let (cog, support) = match (&req.pose, req.cog_m, &req.support_polygon_m) {
        (Some(p), None, None) => pose_support(p, &mut warnings)?,
        (None, Some(c), Some(poly)) => {
            finite("/cog_m", &c)?;
            finite_points("/support_polygon_m", poly)?;
            (Point3::from(c), poly.iter().map(|&[x, y]| Point2::new(x, y)).collect())
        }
        _ => return Err(Problem::invalid("/pose", "give a pose, or cog_m with support_polygon_m")),
    };
    super::limits::FRICTION.check("/mu", req.mu)?;
    let check = incline_check(&InclineInput { cog, support: &support, slope: req.slope_rad, friction: req.mu })
        .map_err(|e| {
            let on_pose = req.pose.is_some();
            let at = match e {
                InclineError::NonFinite { field: InclineInputName::Slope } | InclineError::Slope { .. } => "/slope_rad",
                InclineError::NonFinite { field: InclineInputName::Friction } | InclineError::Friction { .. } => "/mu",
                InclineError::CogHeight { .. } | InclineError::NonFinite { field: InclineInputName::Cog } => {
                    if on_pose { "/pose" } else { "/cog_m" }
                }
                InclineError::NonFinite { field: InclineInputName::Support } | InclineError::DegenerateSupport => {
                    if on_pose {
                        "/pose/contact"
                    } else {
                        "/support_polygon_m"
                    }
                }
            };
            Problem::invalid(at, e.to_string())
        })?;
    let hull = &check.hull;
    let (a, b) = (hull[check.nearest_edge], hull[(check.nearest_edge + 1) % hull.len()]);
    Ok(StaticResponse {
        cog_m: cog.coords.into(),
        support_polygon_m: hull.iter().map(|p| [p.x, p.y]).collect(),
        gravity_direction: check.gravity_direction.into(),
        projection_m: [check.projection.x, check.projection.y],
        margin_m: check.margin,
        nearest_edge_m: [[a.x, a.y], [b.x, b.y]],
        cog_shift_m: check.cog_shift,
        tip_forward_rad: check.tip_slopes.map(|t| t.forward),
        tip_backward_rad: check.tip_slopes.map(|t| t.backward),
        slip_limit_rad: check.slip_limit,
        steepest_uphill: check
            .standing_range
            .map(|r| SlopeLimitOut { slope_rad: r.highest.slope, binding: binding(r.highest.binding) }),
        steepest_downhill: check
            .standing_range
            .map(|r| SlopeLimitOut { slope_rad: r.lowest.slope, binding: binding(r.lowest.binding) }),
        tips_over: check.tips_over,
        slips: check.slips,
        stands: check.stands,
        warnings,
    })
}

/// The CoG and the support polygon of a pose, in the slope frame.
fn pose_support(p: &PoseIn, warnings: &mut Vec<Warning>) -> Result<(Point3<f64>, Vec<Point2<f64>>), Problem> {
    let model = p.robot.resolve("/pose/robot")?;
    let q = joint_vector(&model, &p.joint_positions, "/pose/joint_positions", warnings)?;
    let contact: Vec<Side> = p.contact.iter().map(|&s| s.into()).collect();
    if contact.is_empty() {
        return Err(Problem::invalid("/pose/contact", "at least one foot must be on the slope"));
    }
    let mut data = Data::new(&model);
    let mut base = match &p.base {
        Some(o) => finite_origin(o, "/pose/base")?,
        None => nalgebra::Isometry3::identity(),
    };
    forward_kinematics(&model, &mut data, &base, &q);
    let lowest = model
        .feet()
        .iter()
        .filter(|f| contact.contains(&f.side))
        .map(|f| data.frame_placement(&model, f.sole_frame).translation.z)
        .fold(f64::INFINITY, f64::min);
    if p.base.is_none() {
        base.translation.z -= lowest;
        forward_kinematics(&model, &mut data, &base, &q);
    }
    for foot in model.feet().iter().filter(|f| contact.contains(&f.side)) {
        let z = data.frame_placement(&model, foot.sole_frame).translation.z;
        if z.abs() > 1e-3 {
            warnings.push(Warning::general(
                WarningCode::SoleOffSlope,
                format!(
                    "the {} sole is {z:.4} m from the slope plane; the support polygon is its projection",
                    foot.side.name()
                ),
            ));
        }
    }
    let com = center_of_mass(&model, &mut data);
    let mut support = SupportPolygon::default();
    support.update(&model, &data, &contact);
    Ok((com, support.vertices().to_vec()))
}

/// A push during a planned walk.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct PushIn {
    /// Impulse (N·s) ≥ 0: the CoM velocity jumps by impulse / mass.
    pub impulse_ns: f64,
    /// Direction of the push in the ground plane (rad from world +x; π/2 pushes to the left).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = 0.0))]
    pub direction_rad: f64,
    /// When (s), rounded to a sample of the plan.
    pub t_s: f64,
}

/// A push test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "plan": {
        "robot": {"preset": "forrest"},
        "walk": {"steps": 4, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2},
        "com_height_m": 0.7,
        "generator": {"type": "extended_capture_point"}
    },
    "push": {"impulse_ns": 5.0, "direction_rad": 1.5, "t_s": 2.4},
    "find_limit": true
})))]
#[serde(deny_unknown_fields)]
pub struct PushRequest {
    /// The plan the robot follows (its CoM, capture point, ZMP and support polygons).
    pub plan: Box<GaitPlanRequest>,
    /// The push.
    pub push: PushIn,
    /// Capture-point feedback gain k (1/s) of Zhu & Thomas 2023 eq 49; default 3ω.
    #[serde(default)]
    pub gain_per_s: Option<f64>,
    /// Mass (kg), default the robot's total mass.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(exclusive_minimum = 0.0))]
    pub mass_kg: Option<f64>,
    /// Also find the largest push in that direction at that instant by bisection (default false).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = false))]
    pub find_limit: bool,
}

/// The largest survivable push.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PushLimitOut {
    /// The largest impulse found to recover (N·s).
    pub largest_recovered_ns: f64,
    /// The smallest impulse found to fail (N·s).
    pub smallest_failing_ns: f64,
    /// Simulations run.
    pub evaluations: usize,
}

/// How a push ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum PushOutcomeOut {
    /// The capture-point error settled back within tolerance.
    Recovered,
    /// Still catchable, but not back on the plan by the end.
    NotSettled,
    /// The capture point left the support polygon for good.
    Fell,
}

/// How the robot fared.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PushResponse {
    /// How the push ended.
    pub outcome: PushOutcomeOut,
    /// Whether it recovered.
    pub recovered: bool,
    /// From when the capture-point error stays within tolerance (s), if it recovered.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settled_t_s: Option<f64>,
    /// When the capture point left the reachable support for good (s), if it fell.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fell_t_s: Option<f64>,
    /// Time the commanded ZMP was clipped to the support polygon (s).
    pub saturation_time_s: f64,
    /// First saturated instant (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_saturated_t_s: Option<f64>,
    /// Largest CoM deviation from the plan (m) and when (s).
    pub max_com_deviation_m: f64,
    /// When it happens (s).
    pub max_com_deviation_t_s: f64,
    /// Capture-point error at the end of the simulation (m).
    pub final_capture_point_error_m: f64,
    /// The gain used (1/s) and the mass (kg).
    pub gain_per_s: f64,
    /// The mass used (kg).
    pub mass_kg: f64,
    /// The largest push at that instant and direction, when asked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limit: Option<PushLimitOut>,
    /// The simulated motion per sample (the plan's, then 2 s of settling).
    pub t_s: Vec<f64>,
    /// CoM (m).
    pub com_m: Vec<[f64; 2]>,
    /// Capture point (m).
    pub capture_point_m: Vec<[f64; 2]>,
    /// Realised (clipped) ZMP (m).
    pub zmp_m: Vec<[f64; 2]>,
    /// Whether the commanded ZMP was clipped.
    pub saturated: Vec<bool>,
}

fn push_problem(e: PushError) -> Problem {
    match e {
        PushError::Cancelled => cancelled(),
        PushError::Gain { value, max } => Problem::invalid(
            "/gain_per_s",
            format!("gain {value} 1/s makes the sampled loop unstable; at most {max:.3}"),
        ),
        PushError::PushSample { samples, .. } => {
            Problem::invalid("/push/t_s", format!("the push is after the plan's end ({samples} samples)"))
        }
        PushError::Direction => Problem::invalid("/push/direction_rad", "must be a finite number"),
        PushError::Parameter { name, value, requirement } => {
            // Mass, gain and impulse come from the request; the rest from
            // the plan (dt, ω) or the defaults (tolerance, settling).
            let at = match name {
                PushParam::Mass => "/mass_kg",
                PushParam::Gain => "/gain_per_s",
                PushParam::Impulse => "/push/impulse_ns",
                PushParam::Dt | PushParam::Omega | PushParam::Tolerance | PushParam::SettleTime => "/push",
            };
            Problem::invalid(at, format!("{name} = {value} must be {requirement}"))
        }
        PushError::NominalNotRecovered(_) => Problem::field(
            ProblemKind::Infeasible,
            "/plan",
            "without a push the controller does not track this plan, so there is no limit to find",
        ),
        other => Problem::field(ProblemKind::Infeasible, "/plan", other.to_string()),
    }
}

/// Numbers per simulated sample of a push test's reply: t, CoM, capture
/// point, ZMP, saturated.
const PUSH_FIELDS_PER_SAMPLE: usize = 8;

/// Simulates a push during a planned walk.
pub fn push_test(req: PushRequest, ctx: &Ctx) -> Result<PushResponse, Problem> {
    // The reply holds the plan's samples and the settling ones after it.
    let settle = (DEFAULT_SETTLE_TIME / req.plan.dt_s).round();
    let settle = if settle.is_finite() && settle >= 0.0 { settle as usize } else { 0 };
    let per_sample = |_: &crate::model::Model| PUSH_FIELDS_PER_SAMPLE;
    let reply = per_sample_reply(&req.plan, &per_sample, settle.saturating_mul(PUSH_FIELDS_PER_SAMPLE));
    let (model, settings, solved) =
        solve_request(&req.plan, None, &|_| Work::Plan, &reply, ctx).map_err(|p| p.under("/plan"))?;
    let omega = solved.omega;
    let plan = PushPlan::from_pattern(&solved.pattern, omega).map_err(push_problem)?;
    let mut controller = PushController::new(omega, req.mass_kg.unwrap_or(model.total_mass()));
    if let Some(k) = req.gain_per_s {
        controller.gain = k;
    }
    let p = &req.push;
    Bound::non_negative("s").check("/push/t_s", p.t_s)?;
    Bound::non_negative("N·s").check("/push/impulse_ns", p.impulse_ns)?;
    let sample = (p.t_s / settings.dt).round() as usize;
    let direction = [p.direction_rad.cos(), p.direction_rad.sin()];
    let mut trace = PushTrace::default();
    let push = Push { impulse: p.impulse_ns, direction, sample };
    let report = simulate_push_to(&plan, &controller, &push, &mut trace, ctx.cancel).map_err(push_problem)?;
    let limit = if req.find_limit {
        let l = largest_push(&plan, &controller, sample, direction, ctx.cancel).map_err(push_problem)?;
        Some(PushLimitOut {
            largest_recovered_ns: l.impulse,
            smallest_failing_ns: l.failing,
            evaluations: l.evaluations,
        })
    } else {
        None
    };
    let t = |k: usize| k as f64 * settings.dt;
    let (outcome, settled, fell) = match report.outcome {
        PushOutcome::Recovered { settled } => (PushOutcomeOut::Recovered, Some(t(settled)), None),
        PushOutcome::NotSettled => (PushOutcomeOut::NotSettled, None, None),
        PushOutcome::Fell { sample } => (PushOutcomeOut::Fell, None, Some(t(sample))),
    };
    // The last simulated sample has no commanded ZMP of its own: it repeats
    // the one before, so every series has one entry per time.
    let n = trace.com.len();
    let (mut zmp, mut saturated) = (trace.zmp, trace.saturated);
    if let Some(&last) = zmp.last() {
        zmp.resize(n, last);
    }
    if let Some(&last) = saturated.last() {
        saturated.resize(n, last);
    }
    Ok(PushResponse {
        outcome,
        recovered: report.recovered(),
        settled_t_s: settled,
        fell_t_s: fell,
        saturation_time_s: report.saturation_time,
        first_saturated_t_s: report.first_saturated.map(t),
        max_com_deviation_m: report.max_com_deviation.0,
        max_com_deviation_t_s: t(report.max_com_deviation.1),
        final_capture_point_error_m: report.final_error,
        gain_per_s: controller.gain,
        mass_kg: controller.mass,
        limit,
        t_s: (0..n).map(t).collect(),
        com_m: trace.com,
        capture_point_m: trace.capture_point,
        zmp_m: zmp,
        saturated,
    })
}
