//! `POST /v1/parallelogram/gait`: Fig. 10's static gait with its actuator
//! loads, sized against the ankle servos and the linear actuators.

use super::super::WarningCode;
use super::super::drives::ActuatorRef;
use super::super::drives::DriveType;
use super::super::limits::FRICTION;
use super::super::limits::{MAX_OUTPUT_VALUES, admit_output, output_values};
use super::super::memory::Work;
use super::super::model::SideName;
use super::super::problem::Problem;
use super::super::sizing::SizingResponse;
use super::super::units::Unit;
use super::super::{Ctx, Warning};
use super::common::{MethodName, ParallelogramModelIn, PointNames, point_names, problem, resolve_model};
use super::sizing::{
    PAPER_ANKLE_SERVO, PAPER_LINEAR_ACTUATOR, SeriesColumn, actuator_for, direct_drive, paper_supply_v, prismatic_link,
    settings, size_series,
};
use crate::actuation::Drive;
use crate::actuation::catalog::Actuator;
use crate::parallelogram::gait::{GaitParams, GaitSample, gait};
use crate::parallelogram::loads::{Contact, Efforts};
use crate::parallelogram::{Coordinates, Joint, Part, Quantity, SagittalPoint};
use crate::stability::friction::RUBBER_ON_DRY_CONCRETE;
use serde::{Deserialize, Serialize};

/// The actuators to size a gait's loads against.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ParallelogramActuatorsIn {
    /// The two ankle servos (α, β): a catalogue id or inline; default `hitec_hs645mg` (the paper's).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!(PAPER_ANKLE_SERVO)))]
    pub ankle: Option<ActuatorRef>,
    /// The two linear actuators (v_L, v_P); default `actuonix_l12_100_50`
    /// (the L12 with the paper's 56 g and 100 mm stroke; `firgelli_l12_virgala2022`
    /// is the paper's own 24.5 N rating).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!(PAPER_LINEAR_ACTUATOR)))]
    pub linear: Option<ActuatorRef>,
    /// Multiplies every demand (≥ 1).
    #[serde(default = "super::super::sizing::default_safety_factor")]
    #[cfg_attr(feature = "openapi", schema(default = super::super::sizing::default_safety_factor, minimum = 1.0))]
    pub safety_factor: f64,
    /// Supply voltage (V), > 0; default 6 (the paper's ratings are at 6 V).
    #[serde(default = "paper_supply_v")]
    #[cfg_attr(feature = "openapi", schema(default = paper_supply_v, exclusive_minimum = 0.0))]
    pub supply_v: f64,
}

impl Default for ParallelogramActuatorsIn {
    /// The paper's actuators at the default safety factor: what an absent
    /// `actuators` means.
    fn default() -> Self {
        Self {
            ankle: None,
            linear: None,
            safety_factor: super::super::sizing::default_safety_factor(),
            supply_v: paper_supply_v(),
        }
    }
}

/// A static gait (Fig. 10): every field has the preset gait's default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "step_length_m": 0.04, "step_height_m": 0.02, "base_height_m": 0.09, "slope_rad": 0.1396, "steps": 2,
    "phase_durations_s": [1.0, 2.0, 2.0, 2.0, 2.0, 2.0], "dt_s": 0.02, "method": "two_pass"
})))]
#[serde(deny_unknown_fields)]
pub struct ParallelogramGaitRequest {
    /// The robot; default the preset.
    #[serde(default)]
    pub model: Option<ParallelogramModelIn>,
    /// How far each landing foot ends ahead of the stance foot (m), > 0; default 0.04.
    #[serde(default = "gait_step_length_m")]
    #[cfg_attr(feature = "openapi", schema(default = gait_step_length_m))]
    pub step_length_m: f64,
    /// The swing foot's lift (m), > 0; default 0.02.
    #[serde(default = "gait_step_height_m")]
    #[cfg_attr(feature = "openapi", schema(default = gait_step_height_m))]
    pub step_height_m: f64,
    /// The base above the ground plane (m); default the preset's standing height, 0.09.
    #[serde(default = "gait_base_height_m")]
    #[cfg_attr(feature = "openapi", schema(default = gait_base_height_m))]
    pub base_height_m: f64,
    /// The slope (rad), > 0 uphill; default 0.
    #[serde(default = "gait_slope_rad")]
    #[cfg_attr(feature = "openapi", schema(default = gait_slope_rad))]
    pub slope_rad: f64,
    /// Number of steps, 1–100; default 2.
    #[serde(default = "gait_steps")]
    #[cfg_attr(feature = "openapi", schema(default = gait_steps))]
    pub steps: usize,
    /// The foot that swings first; default `left` (the paper's).
    #[serde(default = "gait_first_swing")]
    #[cfg_attr(feature = "openapi", schema(default = gait_first_swing))]
    pub first_swing: SideName,
    /// Durations of Fig. 10's phases 1–6 (s): 1 and 6 ≥ 0, 2–5 > 0; default [1, 2, 2, 2, 2, 2].
    #[serde(default = "gait_phase_durations_s")]
    #[cfg_attr(feature = "openapi", schema(default = gait_phase_durations_s, min_items = 6, max_items = 6))]
    pub phase_durations_s: [f64; 6],
    /// Sample period (s), in (0, 1], at most 100,000 samples; default 0.02.
    #[serde(default = "gait_dt_s")]
    #[cfg_attr(feature = "openapi", schema(default = gait_dt_s))]
    pub dt_s: f64,
    /// `two_pass` (default) or `exact`.
    #[serde(default = "gait_method")]
    #[cfg_attr(feature = "openapi", schema(default = gait_method))]
    pub method: MethodName,
    /// μ to check the friction the feet need against, in (0, 10]; default 0.8 (Virgala et al. 2022 §7.2).
    #[serde(default = "gait_friction_coefficient")]
    #[cfg_attr(feature = "openapi", schema(default = gait_friction_coefficient))]
    pub friction_coefficient: f64,
    /// The actuators to size against; default the paper's.
    #[serde(default)]
    pub actuators: Option<ParallelogramActuatorsIn>,
    /// Include every point of every sample (`joints_m`, `parts_m`), default true.
    #[serde(default = "gait_points")]
    #[cfg_attr(feature = "openapi", schema(default = gait_points))]
    pub points: bool,
}

fn gait_step_length_m() -> f64 {
    GaitParams::preset().step_length
}

fn gait_step_height_m() -> f64 {
    GaitParams::preset().step_height
}

fn gait_base_height_m() -> f64 {
    GaitParams::preset().base_height
}

fn gait_slope_rad() -> f64 {
    GaitParams::preset().slope
}

fn gait_steps() -> usize {
    GaitParams::preset().steps
}

fn gait_first_swing() -> SideName {
    GaitParams::preset().first_swing.into()
}

fn gait_phase_durations_s() -> [f64; 6] {
    GaitParams::preset().phase_durations
}

fn gait_dt_s() -> f64 {
    GaitParams::preset().dt
}

fn gait_method() -> MethodName {
    GaitParams::preset().method.into()
}

fn gait_friction_coefficient() -> f64 {
    RUBBER_ON_DRY_CONCRETE
}

fn gait_points() -> bool {
    true
}

/// Four actuator-effort series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct EffortSeries {
    /// The left ankle servo (N·m).
    pub alpha_nm: Vec<f64>,
    /// The right ankle servo (N·m).
    pub beta_nm: Vec<f64>,
    /// The left linear actuator (N).
    pub v_l_n: Vec<f64>,
    /// The right one (N).
    pub v_p_n: Vec<f64>,
}

/// The four coordinates along the gait.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CoordinateSeries {
    /// α, the left ankle servo (rad).
    pub alpha_rad: Vec<f64>,
    /// β, the right ankle servo (rad).
    pub beta_rad: Vec<f64>,
    /// v_L, the left linear actuator (m).
    pub v_l_m: Vec<f64>,
    /// v_P, the right linear actuator (m).
    pub v_p_m: Vec<f64>,
}

/// The coordinates' rates, central differences.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RateSeries {
    /// dα/dt (rad/s).
    pub alpha_radps: Vec<f64>,
    /// dβ/dt (rad/s).
    pub beta_radps: Vec<f64>,
    /// dv_L/dt (m/s).
    pub v_l_mps: Vec<f64>,
    /// dv_P/dt (m/s).
    pub v_p_mps: Vec<f64>,
}

/// The coordinates' accelerations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AccelerationSeries {
    /// d²α/dt² (rad/s²).
    pub alpha_radps2: Vec<f64>,
    /// d²β/dt² (rad/s²).
    pub beta_radps2: Vec<f64>,
    /// d²v_L/dt² (m/s²).
    pub v_l_mps2: Vec<f64>,
    /// d²v_P/dt² (m/s²).
    pub v_p_mps2: Vec<f64>,
}

/// α, β, v_L, v_P of each sample, as four columns.
fn columns(qs: impl Iterator<Item = Coordinates>) -> [Vec<f64>; 4] {
    let mut c: [Vec<f64>; 4] = Default::default();
    for q in qs {
        for (col, v) in c.iter_mut().zip([q.alpha, q.beta, q.v_l, q.v_p]) {
            col.push(v);
        }
    }
    c
}

impl CoordinateSeries {
    fn of(qs: impl Iterator<Item = Coordinates>) -> CoordinateSeries {
        let [alpha_rad, beta_rad, v_l_m, v_p_m] = columns(qs);
        CoordinateSeries { alpha_rad, beta_rad, v_l_m, v_p_m }
    }
}

impl RateSeries {
    fn of(qs: impl Iterator<Item = Coordinates>) -> RateSeries {
        let [alpha_radps, beta_radps, v_l_mps, v_p_mps] = columns(qs);
        RateSeries { alpha_radps, beta_radps, v_l_mps, v_p_mps }
    }
}

impl AccelerationSeries {
    fn of(qs: impl Iterator<Item = Coordinates>) -> AccelerationSeries {
        let [alpha_radps2, beta_radps2, v_l_mps2, v_p_mps2] = columns(qs);
        AccelerationSeries { alpha_radps2, beta_radps2, v_l_mps2, v_p_mps2 }
    }
}

impl EffortSeries {
    fn of(es: impl Iterator<Item = Efforts>) -> EffortSeries {
        let mut s = EffortSeries { alpha_nm: vec![], beta_nm: vec![], v_l_n: vec![], v_p_n: vec![] };
        for e in es {
            s.alpha_nm.push(e.alpha);
            s.beta_nm.push(e.beta);
            s.v_l_n.push(e.v_l);
            s.v_p_n.push(e.v_p);
        }
        s
    }
}

/// One of the biped's four actuators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub enum ParallelogramActuator {
    /// α, the left ankle servo.
    #[serde(rename = "alpha")]
    Alpha,
    /// β, the right ankle servo.
    #[serde(rename = "beta")]
    Beta,
    /// v_L, the left linear actuator.
    #[serde(rename = "v_l")]
    VL,
    /// v_P, the right linear actuator.
    #[serde(rename = "v_p")]
    VP,
}

/// Which feet are on the ground.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum ContactOut {
    /// Both.
    Double,
    /// The left only.
    Left,
    /// The right only.
    Right,
}

/// One actuator's peak load along the gait.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PeakLoad {
    /// Which actuator.
    pub actuator: ParallelogramActuator,
    /// Largest |effort| with the motion's inertia (N·m | N).
    pub quasi_static: f64,
    /// Its time (s).
    pub quasi_static_t_s: f64,
    /// Largest |effort| holding each pose at rest (N·m | N).
    pub at_rest: f64,
    /// `N·m` or `N`.
    pub unit: Unit,
}

/// A static gait with its loads and sizing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ParallelogramGaitResponse {
    /// Sample times (s).
    pub t_s: Vec<f64>,
    /// The step of each sample, from 1.
    pub step: Vec<usize>,
    /// The phase of Fig. 10, 1–6.
    pub phase: Vec<u8>,
    /// Feet on the ground.
    pub contact: Vec<ContactOut>,
    /// α, β, v_L, v_P.
    pub coordinates: CoordinateSeries,
    /// Their rates, central differences.
    pub rates: RateSeries,
    /// Their accelerations.
    pub accelerations: AccelerationSeries,
    /// The left sole centre `[x, z]` in the ground frame (m).
    pub left_foot_m: Vec<[f64; 2]>,
    /// The right sole centre (m).
    pub right_foot_m: Vec<[f64; 2]>,
    /// The base (point Z) in the ground frame (m).
    pub base_m: Vec<[f64; 2]>,
    /// The CoG in the ground frame (m).
    pub cog_m: Vec<[f64; 2]>,
    /// The CoG in the gravity frame (m).
    pub cog_gravity_m: Vec<[f64; 2]>,
    /// Where the CoG's projection should be, along the ground (m).
    pub target_m: Vec<f64>,
    /// Where its vertical projection is (m).
    pub cog_projection_m: Vec<f64>,
    /// The soles in contact, rear and front ends along the ground (m).
    pub support_m: Vec<[f64; 2]>,
    /// Static-stability margin: distance of the projection to the nearer end (m), < 0 outside.
    pub margin_m: Vec<f64>,
    /// The friction coefficient the feet need.
    pub friction_needed: Vec<f64>,
    /// The actuator efforts with the motion's inertia.
    pub loads: EffortSeries,
    /// The efforts holding each pose at rest.
    pub static_loads: EffortSeries,
    /// Every joint point per sample, ground frame (m), with `points`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joints_m: Option<Vec<Vec<[f64; 2]>>>,
    /// Every part's CoG per sample, ground frame (m), with `points`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parts_m: Option<Vec<Vec<[f64; 2]>>>,
    /// The base's height above the ground plane measured back from the FK: \[lowest, highest\] (m).
    pub base_height_range_m: [f64; 2],
    /// The smallest margin (m) and its time (s).
    pub min_margin_m: f64,
    /// Its time (s).
    pub min_margin_t_s: f64,
    /// The largest |projection − target| (m).
    pub max_cog_deviation_m: f64,
    /// The largest friction coefficient needed.
    pub max_friction_needed: f64,
    /// Per actuator, its peak load.
    pub peak_loads: Vec<PeakLoad>,
    /// The four actuators sized against their ratings (`POST /v1/actuators/size` with `loads`).
    pub sizing: SizingResponse,
    /// The slope (rad).
    pub slope_rad: f64,
    /// Things to know.
    pub warnings: Vec<Warning>,
    /// Names of the points.
    #[serde(flatten)]
    pub names: PointNames,
}

/// The request field of each input quantity, and of the configuration
/// inputs a gait's samples set: the base height, the swing foot's lift and
/// advance, the CoG over the stance foot.
fn gait_pointer(q: Quantity) -> Option<&'static str> {
    match q {
        Quantity::XP => Some("/step_length_m"),
        Quantity::YP => Some("/step_height_m"),
        Quantity::VZ => Some("/base_height_m"),
        Quantity::XT => Some("/step_length_m"),
        Quantity::Slope => Some("/slope_rad"),
        Quantity::StepLength => Some("/step_length_m"),
        Quantity::StepHeight => Some("/step_height_m"),
        Quantity::BaseHeight => Some("/base_height_m"),
        Quantity::Steps => Some("/steps"),
        Quantity::PhaseDuration => Some("/phase_durations_s"),
        Quantity::Dt => Some("/dt_s"),
        Quantity::Alpha
        | Quantity::Beta
        | Quantity::VL
        | Quantity::VP
        | Quantity::TurnAngle
        | Quantity::TurnDuration
        | Quantity::RampTime
        | Quantity::Track
        | Quantity::PadRadius
        | Quantity::Friction
        | Quantity::YawInertia
        | Quantity::SoleWidth => None,
    }
}

/// Numbers per sample of a parallelogram gait's reply without its points:
/// step, phase, contact, the coordinates, their rates and accelerations,
/// both loads, the feet, base and CoGs, target, projection, support,
/// margin, friction and time.
const PARALLELOGRAM_GAIT_FIELDS_PER_SAMPLE: usize = 40;

/// Numbers per sample of the points (`joints_m`, `parts_m`).
const PARALLELOGRAM_POINT_FIELDS_PER_SAMPLE: usize = 2 * (Joint::ALL.len() + Part::ALL.len());

/// Generates a static gait and sizes its actuators.
pub fn parallelogram_gait(req: ParallelogramGaitRequest, ctx: &Ctx) -> Result<ParallelogramGaitResponse, Problem> {
    let model = resolve_model(&req.model)?;
    let params = GaitParams {
        step_length: req.step_length_m,
        step_height: req.step_height_m,
        base_height: req.base_height_m,
        slope: req.slope_rad,
        steps: req.steps,
        first_swing: req.first_swing.into(),
        phase_durations: req.phase_durations_s,
        dt: req.dt_s,
        method: req.method.into(),
    };
    let mu = FRICTION.check("/friction_coefficient", req.friction_coefficient)?;
    super::super::limits::SAMPLE_PERIOD.check("/dt_s", params.dt)?;
    params.check().map_err(|e| problem(e, &gait_pointer))?;
    let points = req.points;
    let per_sample =
        PARALLELOGRAM_GAIT_FIELDS_PER_SAMPLE + if points { PARALLELOGRAM_POINT_FIELDS_PER_SAMPLE } else { 0 };
    let n = params.sample_count();
    admit_output(
        ctx,
        output_values(n, per_sample, 0),
        n,
        Work::Series,
        "/dt_s",
        &format!(
            "{n} samples × {per_sample} numbers: increase dt_s, take fewer steps{} (at most {} samples)",
            if points { " or leave out the points (points: false)" } else { "" },
            MAX_OUTPUT_VALUES / per_sample
        ),
    )?;
    let g = gait(&model, &params, ctx.cancel).map_err(|e| problem(e, &gait_pointer))?;
    let s = &g.samples;
    let pts = |f: &dyn Fn(&GaitSample) -> SagittalPoint| s.iter().map(f).map(|p| [p.x, p.z]).collect::<Vec<[f64; 2]>>();
    let quasi = EffortSeries::of(s.iter().map(|x| x.loads.quasi_static));
    let stat = EffortSeries::of(s.iter().map(|x| x.loads.at_rest));
    let coordinates = CoordinateSeries::of(s.iter().map(|x| x.configuration.coordinates));
    let rates = RateSeries::of(s.iter().map(|x| x.rates));
    let t: Vec<f64> = s.iter().map(|x| x.t).collect();
    let peak = |name: ParallelogramActuator, q: &[f64], st: &[f64], unit: Unit| {
        let (k, v) =
            q.iter().enumerate().fold((0, 0.0f64), |acc, (k, v)| if v.abs() > acc.1 { (k, v.abs()) } else { acc });
        PeakLoad {
            actuator: name,
            quasi_static: v,
            quasi_static_t_s: t.get(k).copied().unwrap_or(0.0),
            at_rest: st.iter().fold(0.0f64, |a, v| a.max(v.abs())),
            unit,
        }
    };
    let peak_loads = vec![
        peak(ParallelogramActuator::Alpha, &quasi.alpha_nm, &stat.alpha_nm, Unit::NewtonMetre),
        peak(ParallelogramActuator::Beta, &quasi.beta_nm, &stat.beta_nm, Unit::NewtonMetre),
        peak(ParallelogramActuator::VL, &quasi.v_l_n, &stat.v_l_n, Unit::Newton),
        peak(ParallelogramActuator::VP, &quasi.v_p_n, &stat.v_p_n, Unit::Newton),
    ];
    let acts = req.actuators.clone().unwrap_or_default();
    let settings = settings(acts.safety_factor, acts.supply_v, "/actuators")?;
    let ankle = acts.ankle.clone().unwrap_or_else(|| ActuatorRef::Id(PAPER_ANKLE_SERVO.into()));
    let linear = acts.linear.clone().unwrap_or_else(|| ActuatorRef::Id(PAPER_LINEAR_ACTUATOR.into()));
    let at_model = |e: crate::actuation::DriveError| Problem::invalid("/model/stroke_range_m", e.to_string());
    let (direct, link) =
        (direct_drive().map_err(at_model)?, prismatic_link(model.params().stroke_range).map_err(at_model)?);
    let ankle = actuator_for(&ankle, &direct, "/actuators/ankle", "/joints/0/actuator")?;
    let linear = actuator_for(&linear, &link, "/actuators/linear", "/joints/2/actuator")?;
    let column = |name, effort, speed, position, actuator: &Actuator, drive: &Drive, at| SeriesColumn {
        name,
        effort,
        speed,
        position,
        actuator: actuator.clone(),
        drive: drive.clone(),
        drive_type: if matches!(drive, Drive::LinearLink(_)) { DriveType::LinearLink } else { DriveType::Direct },
        at,
    };
    let sizing = size_series(
        params.dt,
        vec![
            column(
                "alpha",
                &quasi.alpha_nm,
                &rates.alpha_radps,
                &coordinates.alpha_rad,
                &ankle,
                &direct,
                "/actuators/ankle",
            ),
            column(
                "beta",
                &quasi.beta_nm,
                &rates.beta_radps,
                &coordinates.beta_rad,
                &ankle,
                &direct,
                "/actuators/ankle",
            ),
            column("v_l", &quasi.v_l_n, &rates.v_l_mps, &coordinates.v_l_m, &linear, &link, "/actuators/linear"),
            column("v_p", &quasi.v_p_n, &rates.v_p_mps, &coordinates.v_p_m, &linear, &link, "/actuators/linear"),
        ],
        settings,
        ctx,
    )?;
    let mut warnings = Vec::new();
    if g.max_friction_needed > mu {
        warnings.push(Warning::at(
            WarningCode::FeetSlip,
            "/friction_coefficient",
            format!(
                "the feet need μ = {:.3} at the worst sample, more than the {mu} given: they would slip",
                g.max_friction_needed
            ),
        ));
    }
    let (min_margin, kmin) = g.min_margin;
    Ok(ParallelogramGaitResponse {
        step: s.iter().map(|x| x.step).collect(),
        phase: s.iter().map(|x| x.phase).collect(),
        contact: s
            .iter()
            .map(|x| match x.contact {
                Contact::Double => ContactOut::Double,
                Contact::Left => ContactOut::Left,
                Contact::Right => ContactOut::Right,
            })
            .collect(),
        accelerations: AccelerationSeries::of(s.iter().map(|x| x.accelerations)),
        left_foot_m: pts(&|x| x.feet[0]),
        right_foot_m: pts(&|x| x.feet[1]),
        base_m: pts(&|x| x.ground.joint(Joint::Base)),
        cog_m: pts(&|x| x.ground.cog),
        cog_gravity_m: pts(&|x| x.gravity.cog),
        target_m: s.iter().map(|x| x.target).collect(),
        cog_projection_m: s.iter().map(|x| x.cog_projection).collect(),
        support_m: s.iter().map(|x| x.support).collect(),
        margin_m: s.iter().map(|x| x.margin).collect(),
        friction_needed: s.iter().map(|x| x.loads.friction_needed).collect(),
        joints_m: points.then(|| s.iter().map(|x| x.ground.joints.iter().map(|p| [p.x, p.z]).collect()).collect()),
        parts_m: points.then(|| s.iter().map(|x| x.ground.parts.iter().map(|p| [p.x, p.z]).collect()).collect()),
        base_height_range_m: g.base_height_range,
        min_margin_m: min_margin,
        min_margin_t_s: t.get(kmin).copied().unwrap_or(0.0),
        max_cog_deviation_m: g.max_cog_deviation.0,
        max_friction_needed: g.max_friction_needed,
        peak_loads,
        sizing,
        slope_rad: params.slope,
        warnings,
        names: point_names(),
        coordinates,
        rates,
        loads: quasi,
        static_loads: stat,
        t_s: t,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::sizing::SizingVerdict;

    #[test]
    fn gait_sizes_the_four_actuators_on_the_same_loads() {
        // The sizing runs on the gait's own series: its peak effort per
        // actuator is the gait's peak quasi-static load, to rounding.
        let r = parallelogram_gait(serde_json::from_str("{}").unwrap(), &Ctx::detached()).unwrap();
        assert_eq!(r.sizing.joints.len(), 4);
        for (j, peak) in r.sizing.joints.iter().zip(&r.peak_loads) {
            assert_eq!(serde_json::to_value(&j.joints).unwrap(), serde_json::json!([peak.actuator]));
            let e = j.reports[0].peak_effort;
            assert!((e - peak.quasi_static).abs() < 1e-12 * peak.quasi_static.max(1.0), "{e} vs {peak:?}");
        }
        // The paper's ankle servo holds the preset's ankle loads.
        assert_eq!(r.sizing.joints[0].verdict, SizingVerdict::Pass, "{}", r.sizing.joints[0].reason);
        assert!(r.min_margin_m > 0.0 && r.base_height_range_m[1] - r.base_height_range_m[0] < 1e-15);
    }
}
