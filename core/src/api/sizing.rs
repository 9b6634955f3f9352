//! `POST /v1/actuators/size`: every joint's torque, speed and power along a
//! motion, carried through its drive to its actuator and held against the
//! actuator's ratings, with a verdict, a margin and a reason per check, and
//! the lightest catalogue actuator that passes.
//!
//! Pipeline: the motion (a gait plan or a joint trajectory) → inverse
//! dynamics (joint efforts) — or joint loads given directly (a paper's,
//! a simulation's) — → [`crate::actuation::group_sizing`] (joint groups
//! through their drives, the sizing checks, the recommendation, the
//! totals). This module reads and checks the request, naming the field,
//! and maps the result to the reply ([`sizing_response`], which the
//! parallelogram's gait and turn share). Groups come back in request
//! order.

use super::catalog::catalog;
use super::drives::{ActuatorRef, DriveSpec, DriveType};
use super::dynamics::{ContactIn, UnrealisableOut, gravity, solve_dynamics, unrealisable_reason};
use super::gait::GaitPlanRequest;
use super::limits::SAFETY_FACTOR;
use super::limits::{MAX_OUTPUT_VALUES, admit_output, output_values};
use super::memory::Work;
use super::motion::{JointTrajectoryIn, resolve_motion};
use super::problem::Problem;
use super::units::Unit;
use super::validate::{Bound, finite};
use super::{Ctx, Warning, WarningCode};
use crate::actuation::EffortKind;
use crate::actuation::catalog::ActuatorKind;
use crate::actuation::group_sizing::{
    GroupError, GroupSpec, GroupsSized, JointLoads, SizeGroupsError, Walk, actuator_fits, energy_totals, group_columns,
    size_groups,
};
use crate::actuation::sizing::{CheckKind, SizingReport, SizingSettings, Verdict, envelope_points};
use crate::model::JointKind;
use serde::{Deserialize, Serialize};

/// Default safety factor: a common design rule for actuators.
pub const DEFAULT_SAFETY_FACTOR: f64 = 1.5;

/// [`DEFAULT_SAFETY_FACTOR`], as serde and the schema take a default.
pub(crate) fn default_safety_factor() -> f64 {
    DEFAULT_SAFETY_FACTOR
}

/// `true`, as serde and the schema take a default.
fn yes() -> bool {
    true
}

/// One joint (or the two joints of a parallel ankle) with its drive and actuator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct JointSizingIn {
    /// The joint, or for a `parallel_ankle` its two joints (first, second).
    pub joints: Vec<String>,
    /// The drive; default `direct`.
    #[serde(default)]
    pub drive: Option<DriveSpec>,
    /// The actuator: a catalogue id or inline; without one, only a recommendation.
    #[serde(default)]
    pub actuator: Option<ActuatorRef>,
}

/// What to size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "plan": {
        "robot": {"preset": "forrest"},
        "walk": {"steps": 4, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2},
        "com_height_m": 0.7,
        "generator": {"type": "extended_capture_point"}
    },
    "joints": [
        {"joints": ["l_knee"], "actuator": "forrest_knee"},
        {"joints": ["l_hip_pitch"], "drive": {"type": "gear", "ratio": 100.0, "efficiency": {"forward": 0.8, "backward": 0.7}},
         "actuator": {"kind": "rotary_servo", "id": "motor", "name": "A 3 N·m motor",
                      "ratings": [{"supply_v": 48.0, "stall_torque_nm": 3.0, "no_load_speed_radps": 400.0}]}}
    ],
    "safety_factor": 1.5
})))]
#[serde(deny_unknown_fields)]
pub struct SizingRequest {
    /// A gait plan request (Newton CoM IK unless `com_ik` says otherwise). Give `plan` or `trajectory`.
    #[serde(default)]
    pub plan: Option<Box<GaitPlanRequest>>,
    /// An explicit joint trajectory.
    #[serde(default)]
    pub trajectory: Option<Box<JointTrajectoryIn>>,
    /// Joint efforts given directly (from a simulation, a paper, a
    /// measurement): no robot model and no inverse dynamics. Give one of
    /// `plan`, `trajectory`, `loads`.
    #[serde(default)]
    pub loads: Option<Box<JointLoadsIn>>,
    /// The joints to size; default every joint, direct drive, recommendation only.
    #[serde(default)]
    pub joints: Vec<JointSizingIn>,
    /// Multiplies every demand (≥ 1).
    #[serde(default = "default_safety_factor")]
    #[cfg_attr(feature = "openapi", schema(default = default_safety_factor, minimum = 1.0))]
    pub safety_factor: f64,
    /// Supply voltage (V): picks the rating; default each actuator's strongest.
    #[serde(default)]
    pub supply_v: Option<f64>,
    /// Recommend the lightest passing catalogue actuator per joint.
    #[serde(default = "yes")]
    #[cfg_attr(feature = "openapi", schema(default = yes))]
    pub recommend: bool,
    /// Include the per-sample joint and actuator series (for plots).
    #[serde(default = "yes")]
    #[cfg_attr(feature = "openapi", schema(default = yes))]
    pub series: bool,
    /// Gravity (m/s², along −z), in [0, 100].
    #[serde(default = "crate::standard_gravity")]
    #[cfg_attr(feature = "openapi", schema(default = crate::standard_gravity, minimum = 0.0, maximum = 100.0))]
    pub gravity_mps2: f64,
    /// Contact settings of the inverse dynamics.
    #[serde(default)]
    pub contact: Option<ContactIn>,
}

/// Joint efforts, speeds and positions given per sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct JointLoadsIn {
    /// Sample period (s), in (0, 1].
    pub dt_s: f64,
    /// Joint names: the columns of the arrays.
    pub joints: Vec<String>,
    /// Effort per sample and joint (N·m, or N for a linear drive), at most 100,000 samples.
    pub effort: Vec<Vec<f64>>,
    /// Velocity per sample and joint (rad/s | m/s); default 0 (holding).
    #[serde(default)]
    pub velocity: Option<Vec<Vec<f64>>>,
    /// Position per sample and joint (rad | m), for drives whose ratio varies; default 0.
    #[serde(default)]
    pub position: Option<Vec<Vec<f64>>>,
}

/// Which check: peak effort, RMS effort, the torque–speed envelope, peak
/// speed, duty cycle, or holding while still.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum CheckName {
    /// Peak effort against the peak rating.
    Peak,
    /// RMS effort against the continuous rating.
    Rms,
    /// Every sample against the torque–speed envelope.
    TorqueSpeed,
    /// Peak speed against the no-load speed.
    Speed,
    /// Time moving against the duty-cycle limit.
    DutyCycle,
    /// Load while still against the back-drive force.
    Holding,
}

impl From<CheckKind> for CheckName {
    fn from(k: CheckKind) -> Self {
        match k {
            CheckKind::Peak => Self::Peak,
            CheckKind::Rms => Self::Rms,
            CheckKind::TorqueSpeed => Self::TorqueSpeed,
            CheckKind::Speed => Self::Speed,
            CheckKind::DutyCycle => Self::DutyCycle,
            CheckKind::Holding => Self::Holding,
        }
    }
}

/// A check's or an actuator's verdict: within its ratings, beyond them, or
/// `not_rated` (the datasheet gives no number for it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum CheckVerdict {
    /// Within the rating.
    Pass,
    /// Beyond it.
    Fail,
    /// No rating to hold it against.
    NotRated,
}

impl From<Verdict> for CheckVerdict {
    fn from(v: Verdict) -> Self {
        match v {
            Verdict::Pass => Self::Pass,
            Verdict::Fail => Self::Fail,
            Verdict::NotRated => Self::NotRated,
        }
    }
}

/// A joint group's or the whole sizing's verdict: `not_sized` when no
/// actuator was given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum SizingVerdict {
    /// Every given actuator passes.
    Pass,
    /// An actuator fails (or the drive's own parts leave their range).
    Fail,
    /// No actuator given.
    NotSized,
}

impl From<Verdict> for SizingVerdict {
    /// A group's or sizing's verdict from its actuators': not rated is not a failure.
    fn from(v: Verdict) -> Self {
        match v {
            Verdict::Fail => Self::Fail,
            Verdict::Pass | Verdict::NotRated => Self::Pass,
        }
    }
}

/// One check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CheckOut {
    /// Which check.
    pub check: CheckName,
    /// Its verdict.
    pub verdict: CheckVerdict,
    /// The demand, safety factor included (N·m | N | rad/s | m/s | fraction).
    pub demand: f64,
    /// What the actuator offers.
    pub available: Option<f64>,
    /// available / demand: ≥ 1 passes.
    pub margin: Option<f64>,
    /// Time of the worst sample (s), for per-sample checks.
    pub worst_t_s: Option<f64>,
    /// The actuator's speed at the worst sample (rad/s | m/s), for per-sample checks.
    pub worst_speed: Option<f64>,
    /// Unit of demand and available.
    pub unit: Unit,
    /// Why, in a sentence.
    pub reason: String,
}

/// One actuator held against its ratings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ActuatorReportOut {
    /// The checks.
    pub checks: Vec<CheckOut>,
    /// `pass` or `fail` (`not_rated` checks do not fail an actuator).
    pub verdict: CheckVerdict,
    /// The smallest margin of the rated checks.
    pub margin: Option<f64>,
    /// Largest |effort| (N·m | N, no safety factor).
    pub peak_effort: f64,
    /// Its time (s).
    pub peak_effort_t_s: f64,
    /// RMS effort over the motion (N·m | N).
    pub rms_effort: f64,
    /// Largest |speed| (rad/s | m/s).
    pub peak_speed: f64,
    /// Largest |mechanical power| (W).
    pub peak_power_w: f64,
    /// Energy (J): positive mechanical work, plus copper losses where motor constants are known.
    pub energy_j: f64,
    /// Whether `energy_j` includes copper losses.
    pub energy_includes_losses: bool,
    /// Fraction of the time it moves.
    pub duty_cycle: f64,
    /// Mean power while still (W): 0 for a self-locking actuator that holds unpowered.
    pub holding_power_w: Option<f64>,
}

/// The actuator of a joint group.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ActuatorUsed {
    /// Its id.
    pub id: String,
    /// Its name.
    pub name: String,
    /// Its mass (kg), where known.
    pub mass_kg: Option<f64>,
    /// What kind of actuator.
    pub kind: ActuatorKindOut,
    /// The supply voltage of the rating used (V), where the rating names one.
    pub rating_supply_v: Option<f64>,
    /// The torque–speed (force–speed) envelope's corners (speed, effort), for plots.
    pub envelope: Vec<[f64; 2]>,
    /// Its continuous rating (N·m), where published.
    pub continuous_torque_nm: Option<f64>,
}

/// What kind of actuator was sized.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum ActuatorKindOut {
    /// A hobby servo rated at its output shaft.
    RotaryServo,
    /// A linear actuator rated at its rod.
    LinearActuator,
    /// A robot joint's whole drive rated at the joint.
    JointDrive,
}

impl From<ActuatorKind> for ActuatorKindOut {
    fn from(k: ActuatorKind) -> ActuatorKindOut {
        match k {
            ActuatorKind::RotaryServo => ActuatorKindOut::RotaryServo,
            ActuatorKind::LinearActuator => ActuatorKindOut::LinearActuator,
            ActuatorKind::JointDrive => ActuatorKindOut::JointDrive,
        }
    }
}

/// A recommended catalogue actuator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RecommendationOut {
    /// Its id.
    pub id: String,
    /// Its name.
    pub name: String,
    /// Its mass (kg), where known.
    pub mass_kg: Option<f64>,
    /// Its smallest margin on this joint.
    pub margin: Option<f64>,
}

/// One joint group sized.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct JointSizingOut {
    /// The joints.
    pub joints: Vec<String>,
    /// The drive type.
    pub drive: DriveType,
    /// Unit of the actuator's effort (`N·m` or `N`) and speed (`rad/s` or `m/s`).
    pub actuator_units: [Unit; 2],
    /// The actuator, if one was given.
    pub actuator: Option<ActuatorUsed>,
    /// One report per actuator of the drive (two for the ankle), if one was given.
    pub reports: Vec<ActuatorReportOut>,
    /// `pass` or `fail` with an actuator, `not_sized` without.
    pub verdict: SizingVerdict,
    /// In a sentence: the verdict and what limits it.
    pub reason: String,
    /// Samples where the drive's own parts are out of range (screw or rod travel, spring force).
    pub drive_limit_samples: usize,
    /// The lightest passing catalogue actuator, if any passes.
    pub recommendation: Option<RecommendationOut>,
    /// Per joint, the joint effort per sample (N·m | N), with `series`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_effort: Option<Vec<Vec<f64>>>,
    /// Per joint, the joint speed per sample (rad/s | m/s), with `series`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_speed: Option<Vec<Vec<f64>>>,
    /// Per actuator, its effort per sample (losses included), with `series`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuator_effort: Option<Vec<Vec<f64>>>,
    /// Per actuator, its speed per sample, with `series`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuator_speed: Option<Vec<Vec<f64>>>,
}

/// The sizing report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SizingResponse {
    /// The safety factor every demand was multiplied by.
    pub safety_factor: f64,
    /// The supply voltage used (V), if given.
    pub supply_v: Option<f64>,
    /// Number of samples.
    pub samples: usize,
    /// Sample period (s).
    pub dt_s: f64,
    /// Per joint group.
    pub joints: Vec<JointSizingOut>,
    /// `pass` if every given actuator passes, `fail` if any fails, `not_sized` if none was given.
    pub verdict: SizingVerdict,
    /// Energy of the given actuators over the motion (J).
    pub energy_j: f64,
    /// Per step (J), for a plan.
    pub energy_per_step_j: Option<f64>,
    /// Per metre walked (J/m), for a plan.
    pub energy_per_metre_j: Option<f64>,
    /// Cost of transport E / (m g d), for a plan.
    pub cost_of_transport: Option<f64>,
    /// The robot's mass (kg); not with `loads`.
    pub mass_kg: Option<f64>,
    /// Steps and distance (m) walked, for a plan.
    pub steps: Option<usize>,
    /// Distance the CoM travels (m), for a plan.
    pub distance_m: Option<f64>,
    /// The samples the feet cannot carry as planned (their torques are still sized).
    pub unrealisable: Vec<UnrealisableOut>,
    /// Things to know.
    pub warnings: Vec<Warning>,
}

fn report_out(r: &SizingReport, speed: &[f64], dt: f64, units: [Unit; 2]) -> ActuatorReportOut {
    ActuatorReportOut {
        checks: r
            .checks
            .iter()
            .map(|c| CheckOut {
                check: c.kind.into(),
                verdict: c.verdict.into(),
                demand: c.demand,
                available: c.available,
                margin: c.margin,
                worst_t_s: c.worst_sample.map(|k| k as f64 * dt),
                worst_speed: c.worst_sample.and_then(|k| speed.get(k)).map(|w| w.abs()),
                unit: match c.kind {
                    CheckKind::Speed => units[1],
                    CheckKind::DutyCycle => Unit::Fraction,
                    CheckKind::Peak | CheckKind::Rms | CheckKind::TorqueSpeed | CheckKind::Holding => units[0],
                },
                reason: c.reason.clone(),
            })
            .collect(),
        verdict: r.overall.into(),
        margin: r.margin,
        peak_effort: r.peak_effort.0,
        peak_effort_t_s: r.peak_effort.1 as f64 * dt,
        rms_effort: r.rms_effort,
        peak_speed: r.peak_speed.0,
        peak_power_w: r.peak_power.0,
        energy_j: r.energy,
        energy_includes_losses: r.energy_includes_losses,
        duty_cycle: r.duty_cycle,
        holding_power_w: r.holding_power,
    }
}

/// The safety factor (default 1.5) and supply voltage of a sizing, checked;
/// problems point under `at` (`""` for a sizing request itself).
pub(crate) fn check_settings(sf: f64, supply_v: Option<f64>, at: &str) -> Result<f64, Problem> {
    Bound::positive("V").check_opt(&format!("{at}/supply_v"), supply_v)?;
    SAFETY_FACTOR.check(&format!("{at}/safety_factor"), sf)
}

/// A group's joints that do not fit its drive, at `/joints/{i}` (`at`).
fn group_problem(e: GroupError, at: &str, spec: &DriveSpec, names: &[String], joints: &[String]) -> Problem {
    let name = |index: usize| joints.get(index).map_or("", String::as_str);
    match e {
        GroupError::JointCount { need, given } => Problem::invalid(
            format!("{at}/joints"),
            format!("a {} drive moves {need} joint(s); {given} given", spec.type_name().name()),
        ),
        GroupError::UnknownJoint { index } => Problem::invalid(
            format!("{at}/joints/{index}"),
            format!("no joint '{}'; the joints are {names:?}", name(index)),
        ),
        GroupError::SizedTwice { index } => {
            Problem::invalid(format!("{at}/joints/{index}"), format!("joint '{}' is sized twice", name(index)))
        }
        GroupError::WrongJointKind { index, prismatic } => Problem::invalid(
            format!("{at}/drive"),
            format!(
                "joint '{}' is {}; this drive moves a {} joint",
                name(index),
                if prismatic { "prismatic" } else { "revolute" },
                if prismatic { "revolute" } else { "prismatic" }
            ),
        ),
    }
}

/// What a sizing reply is made of: the groups as sized and what they were sized on.
pub(crate) struct SizingReply<'a> {
    /// The joint names: the loads' columns.
    pub names: &'a [String],
    /// Per group, its drive's wire name.
    pub drive_types: &'a [DriveType],
    /// The groups.
    pub groups: &'a [GroupSpec],
    /// The loads they were sized on.
    pub loads: &'a JointLoads<'a>,
    /// The result.
    pub sized: GroupsSized<'a>,
    /// The safety factor and supply voltage used.
    pub settings: SizingSettings,
    /// Whether to include the per-sample series.
    pub series: bool,
    /// The robot's mass (kg), with a model.
    pub mass: Option<f64>,
    /// What was walked, for a plan.
    pub walk: Option<Walk>,
    /// Gravity (m/s²).
    pub g: f64,
    /// The samples the feet cannot carry as planned.
    pub unrealisable: Vec<UnrealisableOut>,
}

/// The reply of a sizing: per group its reports, verdict, reason and
/// recommendation; the totals and the warnings.
pub(crate) fn sizing_response(r: SizingReply) -> SizingResponse {
    let (n, dt, supply_v, series) = (r.loads.samples, r.loads.dt, r.settings.supply_v, r.series);
    let mut joints = Vec::with_capacity(r.groups.len());
    for (i, (g, res)) in r.groups.iter().zip(r.sized.groups).enumerate() {
        let linear = g.drive.drive.actuator_effort() == EffortKind::Force;
        let kind = if linear { JointKind::Prismatic } else { JointKind::Revolute };
        let units = [Unit::effort(kind), Unit::speed(kind)];
        let (reports, verdict) = match &res.sizing {
            Some(s) => (
                s.reports.iter().zip(&res.mapped.speed).map(|(x, w)| report_out(x, w, dt, units)).collect(),
                s.verdict.into(),
            ),
            None => (Vec::new(), SizingVerdict::NotSized),
        };
        let actuator = g.actuator.as_ref().map(|a| ActuatorUsed {
            id: a.id().into(),
            name: a.name().into(),
            mass_kg: a.mass_kg(),
            kind: a.kind().into(),
            rating_supply_v: a.rating_for(supply_v).and_then(|x| x.supply_v),
            envelope: envelope_points(a, supply_v),
            continuous_torque_nm: a.rotary().and_then(|x| x.continuous_torque_nm),
        });
        joints.push(JointSizingOut {
            joints: g.columns.iter().map(|&j| r.names[j].clone()).collect(),
            drive: r.drive_types[i],
            actuator_units: units,
            actuator,
            reports,
            verdict,
            reason: res.reason,
            drive_limit_samples: res.mapped.limit_samples,
            recommendation: res.recommendation.map(|x| RecommendationOut {
                id: x.actuator.id().into(),
                name: x.actuator.name().into(),
                mass_kg: x.actuator.mass_kg(),
                margin: x.margin,
            }),
            joint_effort: series.then(|| g.columns.iter().map(|&j| r.loads.effort_of(j)).collect()),
            joint_speed: series.then(|| g.columns.iter().map(|&j| r.loads.speed_of(j)).collect()),
            actuator_effort: series.then(|| res.mapped.effort.clone()),
            actuator_speed: series.then_some(res.mapped.speed),
        });
    }
    let verdict = r.sized.verdict.map_or(SizingVerdict::NotSized, SizingVerdict::from);
    let mut warnings = Vec::new();
    if let Some(v) = supply_v {
        for (i, g) in r.groups.iter().enumerate() {
            if let Some(a) = &g.actuator
                && a.rotary().is_some()
                && a.rating_at(v).is_none()
            {
                let used = a.rating_for(Some(v)).and_then(|x| x.supply_v);
                warnings.push(Warning::at(
                    WarningCode::NoRatingAtSupplyVoltage,
                    format!("/joints/{i}/actuator"),
                    format!(
                        "{} has no rating at {v} V; its {} rating was used",
                        a.name(),
                        used.map_or("only".to_string(), |u| format!("{u} V"))
                    ),
                ));
            }
        }
    }
    if !r.unrealisable.is_empty() {
        warnings.push(Warning::general(
            WarningCode::UnrealisableSamples,
            format!(
                "the feet cannot carry the motion as planned on {} of {n} samples; the torques there are what the plan would need",
                r.unrealisable.len()
            ),
        ));
    }
    let energy = r.sized.energy;
    let totals = energy_totals(energy, r.walk, r.mass, r.g);
    SizingResponse {
        safety_factor: r.settings.safety_factor,
        supply_v,
        samples: n,
        dt_s: dt,
        joints,
        verdict,
        energy_j: energy,
        energy_per_step_j: totals.per_step,
        energy_per_metre_j: totals.per_metre,
        cost_of_transport: totals.cost_of_transport,
        mass_kg: r.mass,
        steps: r.walk.map(|w| w.steps),
        distance_m: r.walk.map(|w| w.distance_m),
        unrealisable: r.unrealisable,
        warnings,
    }
}

/// Sizes the actuators of a plan, a trajectory or given joint loads.
pub fn size_actuators(req: SizingRequest, ctx: &Ctx) -> Result<SizingResponse, Problem> {
    let sf = check_settings(req.safety_factor, req.supply_v, "")?;
    let g = gravity(req.gravity_mps2)?;
    let params = req.contact.unwrap_or_default().params("/contact")?;
    // The reply's series per sample: each sized joint's effort and speed,
    // its actuators' (at most one per joint), and an unrealisable entry.
    let series = req.series;
    let per_sample = |joints: usize| {
        let sized = if req.joints.is_empty() { joints } else { req.joints.iter().map(|g| g.joints.len()).sum() };
        3 + if series { 4 * sized } else { 0 }
    };
    let source = if let Some(l) = &req.loads {
        if req.plan.is_some() || req.trajectory.is_some() {
            return Err(Problem::invalid("/loads", "give one of plan, trajectory and loads"));
        }
        let per = per_sample(l.joints.len()).max(1);
        admit_output(
            ctx,
            output_values(l.effort.len(), per, 0),
            l.effort.len(),
            Work::Series,
            "/loads/effort",
            &format!(
                "{} samples × {per} numbers: give at most {} samples, or series: false",
                l.effort.len(),
                MAX_OUTPUT_VALUES / per
            ),
        )?;
        Source::Given(given(l)?)
    } else {
        let reply_per_sample = |model: &crate::model::Model| per_sample(model.nq());
        Source::Motion(Box::new(resolve_motion(
            req.plan.as_deref(),
            req.trajectory.as_deref(),
            &reply_per_sample,
            ctx,
        )?))
    };
    // The joints: names and, with a model, whether each is prismatic.
    let (names, prismatic): (Vec<String>, Option<Vec<bool>>) = match &source {
        Source::Motion(m) => (
            m.model.joints().iter().map(|j| j.name.clone()).collect(),
            Some(m.model.joints().iter().map(|j| j.kind == JointKind::Prismatic).collect()),
        ),
        Source::Given(l) => (l.names.clone(), None),
    };
    let groups: Vec<JointSizingIn> = if req.joints.is_empty() {
        names.iter().map(|j| JointSizingIn { joints: vec![j.clone()], drive: None, actuator: None }).collect()
    } else {
        req.joints.clone()
    };
    if groups.len() > names.len() {
        return Err(Problem::invalid("/joints", format!("{} groups for {} joints", groups.len(), names.len())));
    }
    // Resolve every group before the dynamics: bad input fails fast.
    let mut seen = vec![false; names.len()];
    let mut specs = Vec::with_capacity(groups.len());
    let mut drive_types = Vec::with_capacity(groups.len());
    for (i, gin) in groups.iter().enumerate() {
        let at = format!("/joints/{i}");
        let spec = gin.drive.clone().unwrap_or(DriveSpec::Direct { mounting_offset_rad: 0.0 });
        let drive = spec.resolve(&format!("{at}/drive"))?;
        let columns = group_columns(&names, prismatic.as_deref(), &drive.drive, &gin.joints, &mut seen)
            .map_err(|e| group_problem(e, &at, &spec, &names, &gin.joints))?;
        let actuator = match &gin.actuator {
            Some(a) => {
                let a = a.resolve(&format!("{at}/actuator"))?;
                actuator_fits(a.kind(), &drive.drive).map_err(|e| Problem::invalid(format!("{at}/actuator"), e))?;
                Some(a)
            }
            None => None,
        };
        drive_types.push(spec.type_name());
        specs.push(GroupSpec { drive, columns, actuator });
    }

    let mut inertia = Vec::new();
    let (loads, mass, walk, unrealisable) = match source {
        Source::Motion(m) => {
            let d = solve_dynamics(&m, &params, g, ctx.cancel)?;
            let unrealisable = d
                .unrealisable
                .iter()
                .map(|(k, u)| UnrealisableOut { sample: *k, t_s: *k as f64 * m.dt, reason: unrealisable_reason(u) })
                .collect();
            let walk = m.walked.map(|w| Walk { steps: w.steps, distance_m: w.distance_m });
            let loads = Given { names, n: m.samples(), dt: m.dt, q: m.q, qd: m.qd, tau: d.tau };
            inertia = super::inertia_warnings(&m.model);
            (loads, Some(m.model.total_mass()), walk, unrealisable)
        }
        Source::Given(l) => (l, None, None, Vec::new()),
    };
    let view = JointLoads {
        samples: loads.n,
        joints: loads.names.len(),
        dt: loads.dt,
        q: &loads.q,
        qd: &loads.qd,
        tau: &loads.tau,
    };
    let settings = SizingSettings { safety_factor: sf, supply_v: req.supply_v, dt: loads.dt };
    let candidates = req.recommend.then(catalog);
    let sized = size_groups(&specs, &view, &settings, candidates, ctx.cancel).map_err(|e| match e {
        SizeGroupsError::Drive { group, error } => {
            Problem::invalid(format!("/joints/{group}/drive"), error.to_string())
        }
        SizeGroupsError::Cancelled => super::cancel::cancelled(),
    })?;
    let mut out = sizing_response(SizingReply {
        names: &loads.names,
        drive_types: &drive_types,
        groups: &specs,
        loads: &view,
        sized,
        settings,
        series,
        mass,
        walk,
        g,
        unrealisable,
    });
    out.warnings.extend(inertia);
    Ok(out)
}

/// Where the joint loads come from.
enum Source {
    /// A motion, through inverse dynamics.
    Motion(Box<super::motion::ResolvedMotion>),
    /// Given directly.
    Given(Given),
}

/// Joint loads, sample-major (`x[k * joints + j]`).
struct Given {
    names: Vec<String>,
    n: usize,
    dt: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    tau: Vec<f64>,
}

/// Checks and flattens given loads.
fn given(l: &JointLoadsIn) -> Result<Given, Problem> {
    let (n, nj) = (l.effort.len(), l.joints.len());
    super::limits::SAMPLE_PERIOD.check("/loads/dt_s", l.dt_s)?;
    if nj == 0 {
        return Err(Problem::invalid("/loads/joints", "name at least one joint"));
    }
    if let Some(k) = (1..nj).find(|&k| l.joints[..k].contains(&l.joints[k])) {
        return Err(Problem::invalid(format!("/loads/joints/{k}"), format!("'{}' is named twice", l.joints[k])));
    }
    if n == 0 || n > super::limits::MAX_TRAJECTORY_SAMPLES {
        return Err(Problem::invalid(
            "/loads/effort",
            format!("{n} samples; give 1 to {}", super::limits::MAX_TRAJECTORY_SAMPLES),
        ));
    }
    let flatten = |field: &str, rows: Option<&Vec<Vec<f64>>>| -> Result<Vec<f64>, Problem> {
        let Some(rows) = rows else { return Ok(vec![0.0; n * nj]) };
        if rows.len() != n {
            return Err(Problem::invalid(
                format!("/loads/{field}"),
                format!("{} samples where effort has {n}", rows.len()),
            ));
        }
        let mut out = Vec::with_capacity(n * nj);
        for (k, row) in rows.iter().enumerate() {
            if row.len() != nj {
                return Err(Problem::invalid(
                    format!("/loads/{field}/{k}"),
                    format!("{} values for {nj} joints", row.len()),
                ));
            }
            finite(&format!("/loads/{field}/{k}"), row)?;
            out.extend_from_slice(row);
        }
        Ok(out)
    };
    Ok(Given {
        names: l.joints.clone(),
        n,
        dt: l.dt_s,
        tau: flatten("effort", Some(&l.effort))?,
        qd: flatten("velocity", l.velocity.as_ref())?,
        q: flatten("position", l.position.as_ref())?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::group_sizing::{MappedGroup, recommend};
    use crate::cancel::Cancel;

    fn walk() -> serde_json::Value {
        serde_json::json!({
            "robot": {"preset": "forrest"},
            "walk": {"steps": 4, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2},
            "com_height_m": 0.7,
            "generator": {"type": "extended_capture_point"}
        })
    }

    fn run(v: serde_json::Value) -> Result<SizingResponse, Problem> {
        size_actuators(serde_json::from_value(v).unwrap(), &Ctx::detached())
    }

    fn group<'a>(r: &'a SizingResponse, joint: &str) -> &'a JointSizingOut {
        r.joints.iter().find(|j| j.joints[0] == joint).unwrap()
    }

    fn check(g: &JointSizingOut, name: CheckName) -> &CheckOut {
        g.reports[0].checks.iter().find(|c| c.check == name).unwrap()
    }

    /// Zhu & Thomas 2023's walk on FORREST against its own Table 2: the hip roll
    /// (107 N·m, 2.08 rad/s) carries it; the peak check's margin is
    /// 107 / (S · peak) with the peak of POST /v1/dynamics/inverse — the
    /// same motion, the same dynamics, so to round-off (1e-12).
    #[test]
    fn forrest_hip_roll_passes_with_the_inverse_dynamics_peak() {
        let r = run(serde_json::json!({"plan": walk(), "series": false, "safety_factor": 1.5,
            "joints": [{"joints": ["l_hip_roll"], "actuator": "forrest_hip_2"}]}))
        .unwrap();
        let dynamics = super::super::dynamics::inverse_dynamics(
            serde_json::from_value(serde_json::json!({"plan": walk()})).unwrap(),
            &Ctx::detached(),
        )
        .unwrap();
        let peak = dynamics.peaks.iter().find(|p| p.joint == "l_hip_roll").unwrap().effort.abs();
        let g = group(&r, "l_hip_roll");
        assert_eq!(g.verdict, SizingVerdict::Pass);
        assert_eq!(r.verdict, SizingVerdict::Pass);
        let c = check(g, CheckName::Peak);
        assert!((c.margin.unwrap() - 107.0 / (1.5 * peak)).abs() < 1e-12, "{c:?} vs {peak}");
        assert!((g.reports[0].peak_effort - peak).abs() < 1e-12);
    }

    /// The same walk asks the knee for more speed than Table 2's
    /// 15.8 rpm = 1.6546 rad/s: the speed check fails with the joint's own
    /// largest |q̇| as its demand (the direct drive passes speed through).
    #[test]
    fn forrest_knee_runs_out_of_speed() {
        let r =
            run(serde_json::json!({"plan": walk(), "joints": [{"joints": ["l_knee"], "actuator": "forrest_knee"}]}))
                .unwrap();
        let g = group(&r, "l_knee");
        let peak_qd = g.joint_speed.as_ref().unwrap()[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let c = check(g, CheckName::Speed);
        assert_eq!(c.verdict, CheckVerdict::Fail);
        assert!((c.demand - peak_qd).abs() < 1e-15 && peak_qd > 1.6546, "{c:?}");
        assert_eq!(g.verdict, SizingVerdict::Fail);
        assert!(g.reason.contains("fails"), "{}", g.reason);
    }

    /// Through an ideal ball-screw knee the actuator's positive work equals
    /// the joint's, sample by sample (ω_m τ_m = q̇ τ for a lossless drive),
    /// so the energies agree to round-off (1e-9 J on ~10 J).
    #[test]
    fn an_ideal_knee_conserves_power() {
        let motor = serde_json::json!({"kind": "rotary_servo", "id": "m", "name": "knee motor",
            "ratings": [{"supply_v": 48.0, "stall_torque_nm": 2.0, "no_load_speed_radps": 600.0}]});
        let r = run(serde_json::json!({"plan": walk(), "joints": [{"joints": ["l_knee"],
            "drive": {"type": "ball_screw_knee", "efficiency": {"forward": 1.0, "backward": 1.0}}, "actuator": motor}]}))
        .unwrap();
        let g = group(&r, "l_knee");
        let (tau, qd) = (&g.joint_effort.as_ref().unwrap()[0], &g.joint_speed.as_ref().unwrap()[0]);
        let joint_work: f64 = tau.iter().zip(qd).map(|(t, w)| (t * w).max(0.0) * r.dt_s).sum();
        assert!((g.reports[0].energy_j - joint_work).abs() < 1e-9, "{} vs {joint_work}", g.reports[0].energy_j);
        assert!(joint_work > 1.0, "the knee does work: {joint_work} J");
        // Energy per step and per metre follow from the total.
        let steps = r.steps.unwrap() as f64;
        assert!((r.energy_per_step_j.unwrap() * steps - r.energy_j).abs() < 1e-12);
    }

    /// The lightest passing actuator: 20 mN·m at rest suits the HS-82MG
    /// (19 g) and the HS-645MG (55 g), so the HS-82MG; 0.5 N·m only the
    /// HS-645MG among the servos; behind a linear link, the first L12.
    #[test]
    fn recommendation_is_the_lightest_that_passes() {
        let settings = SizingSettings { safety_factor: 1.0, supply_v: Some(6.0), dt: 0.01 };
        let direct = DriveSpec::Direct { mounting_offset_rad: 0.0 }.resolve("").unwrap().drive;
        let series = |e: f64| MappedGroup { effort: vec![vec![e; 10]], speed: vec![vec![0.0; 10]], limit_samples: 0 };
        let pick = |d: &crate::actuation::Drive, e: f64| {
            recommend(catalog(), d, &series(e), &settings, Cancel::never()).map(|r| r.actuator.id())
        };
        assert_eq!(pick(&direct, 0.02), Some("hitec_hs82mg"));
        assert_eq!(pick(&direct, 0.5), Some("hitec_hs645mg"));
        let link =
            DriveSpec::LinearLink { geometry: None, stroke_m: None, efficiency: None }.resolve("").unwrap().drive;
        assert_eq!(pick(&link, 12.0), Some("actuonix_l12_100_50"));
        assert_eq!(pick(&direct, 1e4), None);
    }

    /// A supply voltage the actuator is not rated at: its strongest rating
    /// is used, said in the answer and in a warning; a joint that does not
    /// move gets no speed margin (not ×10³⁰).
    #[test]
    fn the_rating_used_is_reported() {
        let r = run(serde_json::json!({
            "loads": {"dt_s": 0.01, "joints": ["ankle"], "effort": [[0.3], [0.3]], "velocity": [[1e-29], [0.0]]},
            "joints": [{"joints": ["ankle"], "actuator": "hitec_hs645mg"}], "supply_v": 5.0, "safety_factor": 1.0}))
        .unwrap();
        let g = &r.joints[0];
        assert_eq!(g.actuator.as_ref().unwrap().rating_supply_v, Some(6.0));
        assert_eq!(r.warnings[0].code, super::super::WarningCode::NoRatingAtSupplyVoltage);
        assert!(r.warnings[0].message.contains("6 V"), "{}", r.warnings[0].message);
        assert_eq!(check(g, CheckName::Speed).margin, None);
        assert!((check(g, CheckName::Peak).margin.unwrap() - 0.9414384 / 0.3).abs() < 1e-12);
        assert!(!check(g, CheckName::Speed).reason.contains("safety factor"), "{}", check(g, CheckName::Speed).reason);
    }

    /// Bad requests name the field and say what is allowed.
    #[test]
    fn rejections_name_the_field() {
        let cases = [
            (serde_json::json!({"plan": walk(), "safety_factor": 0.5}), "/safety_factor"),
            (serde_json::json!({"plan": walk(), "joints": [{"joints": ["nope"]}]}), "/joints/0/joints/0"),
            (
                serde_json::json!({"plan": walk(), "joints": [{"joints": ["l_knee"]}, {"joints": ["l_knee"]}]}),
                "/joints/1/joints/0",
            ),
            (
                serde_json::json!({"plan": walk(), "joints": [{"joints": ["l_knee"], "drive": {"type": "parallel_ankle"}}]}),
                "/joints/0/joints",
            ),
            (
                serde_json::json!({"plan": walk(), "joints": [{"joints": ["l_knee"], "drive": {"type": "gear", "ratio": 50.0}, "actuator": "forrest_knee"}]}),
                "/joints/0/actuator",
            ),
            (
                serde_json::json!({"plan": walk(), "joints": [{"joints": ["l_knee"], "actuator": "actuonix_l12_100_50"}]}),
                "/joints/0/actuator",
            ),
            (
                serde_json::json!({"plan": walk(), "joints": [{"joints": ["l_knee"], "actuator": "nope"}]}),
                "/joints/0/actuator",
            ),
            (
                serde_json::json!({"plan": walk(), "joints": [{"joints": ["l_knee"], "drive": {"type": "linear_link"}}]}),
                "/joints/0/drive",
            ),
            (serde_json::json!({"plan": walk(), "supply_v": -6.0}), "/supply_v"),
        ];
        for (req, pointer) in cases {
            let p = run(req.clone()).unwrap_err();
            assert_eq!(p.errors[0].pointer, pointer, "{req}: {p:?}");
        }
    }
}
