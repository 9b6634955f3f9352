//! `…/v1/parallelogram/…`: Virgala et al. 2022's parallelogram biped
//! ([`crate::parallelogram`]): the preset, the configuration solver, the
//! forward kinematics, the static gait with its actuator loads and
//! sizing, and the turn on the rotating pads.
//!
//! Frames on the wire: points are `[x, z]` in the robot's sagittal plane.
//! The **ground frame** has x along the ground in the walking direction and
//! z along its normal; the **gravity frame** has the same origin, x
//! horizontal and z up. For `configuration` and `forward` the origin is the
//! left sole centre (the paper's g0); for `gait` it is the left sole
//! centre at the start, fixed to the ground. The slope is > 0 uphill (the
//! paper's φ is −slope).

use super::cancel::cancelled;
use super::drives::{ActuatorRef, DriveSpec};
use super::json;
use super::limits::{MAX_OUTPUT_VALUES, admit_output, output_values};
use super::memory::Work;
use super::model::SideName;
use super::problem::{FieldError, Problem, ProblemKind};
use super::sizing::{JointLoadsIn, JointSizingIn, SizingRequest, SizingResponse, size_actuators};
use super::{Ctx, Warning};
use crate::parallelogram::error::within;
use crate::parallelogram::gait::{GaitParams, GaitSample, gait};
use crate::parallelogram::loads::{Contact, Efforts, loads};
use crate::parallelogram::model::PRESET_BASE_HEIGHT_M;
use crate::parallelogram::turn::{TurnParams, TurnProfile, YawInertiaSource, turn};
use crate::parallelogram::{
    CogOffsets, Configuration, ConfigurationInput, Coordinates, Dimensions, FramePoints, Joint, Masses, Method,
    MethodDetail, ParallelogramError, ParallelogramModel, ParallelogramParams, Part, Pose, Quantity, SagittalPoint,
    configuration, forward,
};
use crate::stability::friction::RUBBER_ON_DRY_CONCRETE;
use serde::{Deserialize, Serialize};

/// The dimensional constants of Fig. 4 (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct DimensionsIn {
    /// n: the ankle pivot's height above its sole centre, ≥ 0.
    pub n: f64,
    /// h: the ankle pivot's offset along x from its sole centre.
    pub h: f64,
    /// l: the rocker-lever length, > 0.
    pub l: f64,
}

/// The parts' CoG offsets from their reference points, in the paper's
/// signs: positive puts a CoG behind and below its point (H: above) (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct CogOffsetsIn {
    /// A foot's CoG behind its ankle pivot.
    pub ch_x: f64,
    /// A foot's CoG below its ankle pivot.
    pub ch_y: f64,
    /// U's CoG behind its top pivot.
    pub u_x: f64,
    /// U's CoG below its top pivot.
    pub u_y: f64,
    /// The base's CoG behind point Z.
    pub z_x: f64,
    /// The base's CoG below point Z.
    pub z_y: f64,
    /// H's CoG behind point Z.
    pub h_x: f64,
    /// H's CoG above point Z.
    pub h_y: f64,
}

/// The eight parts' masses (kg), each ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct MassesIn {
    /// CH_L, the left foot (with its ankle and pad servos).
    pub ch_l: f64,
    /// N_L, the left rocker levers.
    pub n_l: f64,
    /// U_L, the left upper part (with its linear actuator).
    pub u_l: f64,
    /// Z, the base.
    pub z: f64,
    /// H, the part on the base.
    pub h: f64,
    /// U_P, the right upper part.
    pub u_p: f64,
    /// N_P, the right rocker levers.
    pub n_p: f64,
    /// CH_P, the right foot.
    pub ch_p: f64,
}

/// A parallelogram biped (Virgala et al. 2022 §5, Fig. 4): every number of it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ParallelogramModelIn {
    /// n, h, l (m).
    pub dimensions_m: DimensionsIn,
    /// The CoG offsets (m).
    pub cog_offsets_m: CogOffsetsIn,
    /// The part masses (kg).
    pub masses_kg: MassesIn,
    /// \[min, max\] of α and β (rad), within (−π/2, π/2).
    #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
    pub angle_range_rad: [f64; 2],
    /// \[min, max\] of v_L and v_P, the linear actuators' extensions (m).
    #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
    pub stroke_range_m: [f64; 2],
    /// Each sole's length along x (m), > 0.
    pub sole_length_m: f64,
}

impl From<&ParallelogramParams> for ParallelogramModelIn {
    fn from(p: &ParallelogramParams) -> Self {
        let (d, o, m) = (p.dimensions, p.cog_offsets, p.masses);
        ParallelogramModelIn {
            dimensions_m: DimensionsIn { n: d.n, h: d.h, l: d.l },
            cog_offsets_m: CogOffsetsIn {
                ch_x: o.ch_x,
                ch_y: o.ch_y,
                u_x: o.u_x,
                u_y: o.u_y,
                z_x: o.z_x,
                z_y: o.z_y,
                h_x: o.h_x,
                h_y: o.h_y,
            },
            masses_kg: MassesIn {
                ch_l: m.ch_l,
                n_l: m.n_l,
                u_l: m.u_l,
                z: m.z,
                h: m.h,
                u_p: m.u_p,
                n_p: m.n_p,
                ch_p: m.ch_p,
            },
            angle_range_rad: p.angle_range,
            stroke_range_m: p.stroke_range,
            sole_length_m: p.sole_length,
        }
    }
}

impl ParallelogramModelIn {
    fn params(&self) -> ParallelogramParams {
        let (d, o, m) = (self.dimensions_m, self.cog_offsets_m, self.masses_kg);
        ParallelogramParams {
            dimensions: Dimensions { n: d.n, h: d.h, l: d.l },
            cog_offsets: CogOffsets {
                ch_x: o.ch_x,
                ch_y: o.ch_y,
                u_x: o.u_x,
                u_y: o.u_y,
                z_x: o.z_x,
                z_y: o.z_y,
                h_x: o.h_x,
                h_y: o.h_y,
            },
            masses: Masses {
                ch_l: m.ch_l,
                n_l: m.n_l,
                u_l: m.u_l,
                z: m.z,
                h: m.h,
                u_p: m.u_p,
                n_p: m.n_p,
                ch_p: m.ch_p,
            },
            angle_range: self.angle_range_rad,
            stroke_range: self.stroke_range_m,
            sole_length: self.sole_length_m,
        }
    }
}

/// The model's field path (core) → the request's JSON pointer.
fn model_pointer(field: &str) -> String {
    let mut parts = field.splitn(2, '/');
    let head = parts.next().unwrap_or("");
    let wire = match head {
        "dimensions" => "dimensions_m",
        "cog_offsets" => "cog_offsets_m",
        "masses" => "masses_kg",
        "angle_range" => "angle_range_rad",
        "stroke_range" => "stroke_range_m",
        "sole_length" => "sole_length_m",
        other => other,
    };
    match parts.next() {
        Some(rest) => format!("/model/{wire}/{rest}"),
        None => format!("/model/{wire}"),
    }
}

/// The model of a request: given, or the preset.
fn resolve_model(model: &Option<ParallelogramModelIn>) -> Result<ParallelogramModel, Problem> {
    match model {
        None => Ok(ParallelogramModel::preset()),
        Some(m) => ParallelogramModel::new(m.params()).map_err(|e| problem(e, &|_| None)),
    }
}

/// A core error as a problem; `pointer` maps an input quantity to its
/// request field.
fn problem(e: ParallelogramError, pointer: &dyn Fn(Quantity) -> Option<&'static str>) -> Problem {
    match &e {
        ParallelogramError::Cancelled => cancelled(),
        ParallelogramError::InvalidModel { problems } => {
            let mut p = Problem::new(
                ProblemKind::InvalidModel,
                format!("{} problem(s) in the parallelogram model", problems.len()),
            );
            p.errors = problems
                .iter()
                .map(|q| FieldError { pointer: model_pointer(q.field), message: q.to_string() })
                .collect();
            p
        }
        ParallelogramError::NonFinite { quantity } | ParallelogramError::OutOfRange { quantity, .. } => {
            match pointer(*quantity) {
                Some(at) => Problem::invalid(at, e.to_string()),
                None => Problem::new(ProblemKind::InvalidRequest, e.to_string()),
            }
        }
        ParallelogramError::Unreachable { .. }
        | ParallelogramError::Limit { .. }
        | ParallelogramError::AtSample { .. }
        | ParallelogramError::NotConverged { .. } => {
            let mut p = Problem::new(ProblemKind::Infeasible, e.to_string());
            p.errors = infeasible_pointers(&e, pointer)
                .into_iter()
                .map(|at| FieldError { pointer: at.into(), message: e.to_string() })
                .collect();
            p
        }
    }
}

/// The request fields that make `e` infeasible: the quantity's own field
/// if it is an input, else the inputs it follows from (eqs 43, 45, 48: α
/// from the CoG's target x_T, β from x_P, v_L from v_Z, v_P from v_Z and
/// y_P; the exact CoG solve from x_T); `""` (the whole request) if none is
/// a field of this operation.
fn infeasible_pointers(
    e: &ParallelogramError,
    pointer: &dyn Fn(Quantity) -> Option<&'static str>,
) -> Vec<&'static str> {
    let quantity = match e {
        ParallelogramError::AtSample { error, .. } => return infeasible_pointers(error, pointer),
        ParallelogramError::NonFinite { quantity }
        | ParallelogramError::OutOfRange { quantity, .. }
        | ParallelogramError::Limit { quantity, .. }
        | ParallelogramError::Unreachable { quantity, .. } => *quantity,
        ParallelogramError::NotConverged { .. } => Quantity::XT,
        ParallelogramError::InvalidModel { .. } | ParallelogramError::Cancelled => return vec![""],
    };
    let causes: &[Quantity] = match quantity {
        Quantity::Alpha => &[Quantity::XT],
        Quantity::Beta => &[Quantity::XP],
        Quantity::VL => &[Quantity::VZ],
        Quantity::VP => &[Quantity::YP, Quantity::VZ],
        _ => &[],
    };
    let found: Vec<&'static str> = match pointer(quantity) {
        Some(at) => vec![at],
        None => causes.iter().filter_map(|&c| pointer(c)).collect(),
    };
    if found.is_empty() { vec![""] } else { found }
}

/// `two_pass` (Virgala et al. 2022 §6.2) or `exact`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum MethodName {
    /// The paper's two closed-form passes (v_P neglected, then substituted).
    #[default]
    TwoPass,
    /// The same condition solved to machine precision.
    Exact,
}

impl From<MethodName> for Method {
    fn from(m: MethodName) -> Method {
        match m {
            MethodName::TwoPass => Method::TwoPass,
            MethodName::Exact => Method::Exact,
        }
    }
}

/// The generalised coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct CoordinatesWire {
    /// α: the left lever's angle at the left ankle (rad), counter-clockwise
    /// from the ground normal (> 0: the base behind the left foot).
    pub alpha_rad: f64,
    /// β: the right lever's angle (rad), same sense (> 0: the right foot
    /// ahead of the base).
    pub beta_rad: f64,
    /// v_L: the left linear actuator's extension (m).
    pub v_l_m: f64,
    /// v_P: the right one's (m).
    pub v_p_m: f64,
}

impl From<Coordinates> for CoordinatesWire {
    fn from(q: Coordinates) -> Self {
        CoordinatesWire { alpha_rad: q.alpha, beta_rad: q.beta, v_l_m: q.v_l, v_p_m: q.v_p }
    }
}

/// Every point of one configuration in one frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FrameOut {
    /// The joint points `[x, z]` (m), in `joint_names` order.
    pub joints_m: Vec<[f64; 2]>,
    /// Each part's CoG `[x, z]` (m), in `part_names` order.
    pub parts_m: Vec<[f64; 2]>,
    /// The total CoG `[x, z]` (m).
    pub cog_m: [f64; 2],
}

impl From<&FramePoints> for FrameOut {
    fn from(f: &FramePoints) -> Self {
        FrameOut {
            joints_m: f.joints.iter().map(|p| [p.x, p.z]).collect(),
            parts_m: f.parts.iter().map(|p| [p.x, p.z]).collect(),
            cog_m: [f.cog.x, f.cog.z],
        }
    }
}

/// A configuration's points in the ground and gravity frames, with the
/// names of the points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PoseOut {
    /// In the ground frame (g0: x along the ground, z its normal).
    pub ground: FrameOut,
    /// In the gravity frame (gG: x horizontal, z up).
    pub gravity: FrameOut,
}

impl From<&Pose> for PoseOut {
    fn from(p: &Pose) -> Self {
        PoseOut { ground: (&p.ground).into(), gravity: (&p.gravity).into() }
    }
}

/// Names of the points in every [`FrameOut`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PointNames {
    /// The joint points: left_sole, left_ankle, left_top, base, right_top, right_ankle, right_sole.
    pub joint_names: Vec<String>,
    /// The parts: left_foot, left_lever, left_upper, base, base_top, right_upper, right_lever, right_foot.
    pub part_names: Vec<String>,
    /// The parts' symbols in the paper: CH_L, N_L, U_L, Z, H, U_P, N_P, CH_P.
    pub part_symbols: Vec<String>,
}

fn point_names() -> PointNames {
    PointNames {
        joint_names: Joint::ALL.iter().map(|j| j.name().to_string()).collect(),
        part_names: Part::ALL.iter().map(|p| p.name().to_string()).collect(),
        part_symbols: Part::ALL.iter().map(|p| p.symbol().to_string()).collect(),
    }
}

/// The actuator efforts of one pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct EffortsOut {
    /// The left ankle servo's torque on its lever (N·m), +α.
    pub alpha_nm: f64,
    /// The right ankle servo's (N·m), +β.
    pub beta_nm: f64,
    /// The left linear actuator's force (N), > 0 pushing (extending).
    pub v_l_n: f64,
    /// The right one's (N).
    pub v_p_n: f64,
}

impl From<Efforts> for EffortsOut {
    fn from(e: Efforts) -> Self {
        EffortsOut { alpha_nm: e.alpha, beta_nm: e.beta, v_l_n: e.v_l, v_p_n: e.v_p }
    }
}

/// `GET /v1/parallelogram/preset`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ParallelogramPreset {
    /// The preset: the paper's bought parts (Firgelli L12 56 g, HS-645MG
    /// 55 g, HS-82MG 19 g, two 159 g batteries) in a robot of our
    /// dimensions (every number's reason: the core's `parallelogram::model` docs).
    pub model: ParallelogramModelIn,
    /// A standing base height for it (m): both actuators at mid-stroke with the legs vertical.
    pub base_height_m: f64,
    /// Its total mass (kg).
    pub total_mass_kg: f64,
    /// The point names used in every pose.
    #[serde(flatten)]
    pub names: PointNames,
}

/// The preset parallelogram biped.
pub fn parallelogram_preset() -> ParallelogramPreset {
    let m = ParallelogramModel::preset();
    ParallelogramPreset {
        model: m.params().into(),
        base_height_m: PRESET_BASE_HEIGHT_M,
        total_mass_kg: m.params().masses.total(),
        names: point_names(),
    }
}

fn default_support() -> SideName {
    SideName::Left
}

/// Solve α, β, v_L, v_P so that the CoG projects on x_T (Virgala et al. 2022 §6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "x_p_m": 0.03, "y_p_m": 0.0, "v_z_m": 0.09, "x_t_m": 0.015, "slope_rad": 0.1396, "method": "two_pass"
})))]
#[serde(deny_unknown_fields)]
pub struct ConfigurationRequest {
    /// The robot; default the preset (`GET /v1/parallelogram/preset`).
    #[serde(default)]
    pub model: Option<ParallelogramModelIn>,
    /// x_P: the right sole centre along the ground from the left one (m).
    pub x_p_m: f64,
    /// y_P: its height above the left sole's plane (m); < 0 when the left foot is lifted.
    #[serde(default)]
    pub y_p_m: f64,
    /// v_Z: the base (point Z) above the left sole's plane (m).
    pub v_z_m: f64,
    /// x_T: where the CoG's vertical projection should meet the support
    /// sole's plane, along the ground from the left sole centre (m).
    pub x_t_m: f64,
    /// The slope in the walking direction (rad), > 0 uphill, |slope| < π/2; default 0.
    #[serde(default)]
    pub slope_rad: f64,
    /// The standing foot whose sole plane the projection is onto (default
    /// `left`, the paper's; `right` for a right stance with the left foot lifted).
    #[serde(default = "default_support")]
    pub support: SideName,
    /// `two_pass` (default, the paper's) or `exact`.
    #[serde(default)]
    pub method: MethodName,
}

/// A solved configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ConfigurationResponse {
    /// α, β, v_L, v_P, within the model's ranges.
    pub coordinates: CoordinatesWire,
    /// Every point, in g0 and gG (origin: the left sole centre).
    pub pose: PoseOut,
    /// Where the CoG's vertical meets the support sole's plane, along the ground (m).
    pub cog_projection_m: f64,
    /// cog_projection − x_T (m): the method's miss.
    pub cog_deviation_m: f64,
    /// The method used.
    pub method: MethodName,
    /// Two-pass: the configuration after pass 1 (v_P neglected; limits not checked).
    pub first_pass: Option<CoordinatesWire>,
    /// Two-pass: the CoG deviation after pass 1 and after pass 2 (m).
    pub pass_deviations_m: Option<[f64; 2]>,
    /// Exact: Newton–bisection iterations.
    pub iterations: Option<u32>,
    /// The actuator efforts that hold this pose at rest (both feet down
    /// when y_P = 0, else standing on `support`).
    pub static_loads: EffortsOut,
    /// The total mass (kg).
    pub total_mass_kg: f64,
    /// Names of the pose's points.
    #[serde(flatten)]
    pub names: PointNames,
}

fn configuration_pointer(q: Quantity) -> Option<&'static str> {
    Some(match q {
        Quantity::XP => "/x_p_m",
        Quantity::YP => "/y_p_m",
        Quantity::VZ => "/v_z_m",
        Quantity::XT => "/x_t_m",
        Quantity::Slope => "/slope_rad",
        _ => return None,
    })
}

fn contact_of(y_p: f64, support: crate::model::Side) -> Contact {
    if y_p.abs() < 1e-12 {
        Contact::Double
    } else {
        match support {
            crate::model::Side::Left => Contact::Left,
            crate::model::Side::Right => Contact::Right,
        }
    }
}

fn static_loads(model: &ParallelogramModel, q: &Coordinates, slope: f64, contact: Contact) -> EffortsOut {
    let zero = Coordinates::default();
    loads(model, q, &zero, &zero, slope, contact).static_.into()
}

fn configuration_out(
    model: &ParallelogramModel,
    c: &Configuration,
    method: MethodName,
    contact: Contact,
) -> ConfigurationResponse {
    let (first_pass, pass_deviations_m, iterations) = match c.detail {
        MethodDetail::TwoPass { first_pass, pass_deviations } => (Some(first_pass.into()), Some(pass_deviations), None),
        MethodDetail::Exact { iterations } => (None, None, Some(iterations)),
    };
    ConfigurationResponse {
        coordinates: c.coordinates.into(),
        pose: (&c.pose).into(),
        cog_projection_m: c.cog_projection,
        cog_deviation_m: c.cog_deviation,
        method,
        first_pass,
        pass_deviations_m,
        iterations,
        static_loads: static_loads(model, &c.coordinates, c.pose.slope, contact),
        total_mass_kg: model.params().masses.total(),
        names: point_names(),
    }
}

/// Solves a configuration.
///
/// One solve, at most [`crate::parallelogram::slope::EXACT_MAX_ITERATIONS`]
/// iterations (microseconds): `ctx` is taken for uniformity, not polled.
pub fn parallelogram_configuration(req: ConfigurationRequest, _ctx: &Ctx) -> Result<ConfigurationResponse, Problem> {
    let model = resolve_model(&req.model)?;
    let support = req.support.into();
    let input = ConfigurationInput {
        x_p: req.x_p_m,
        y_p: req.y_p_m,
        v_z: req.v_z_m,
        x_t: req.x_t_m,
        slope: req.slope_rad,
        support,
    };
    // x_P = l (sin β − sin α) with α and β in the angle range: a foot
    // beyond that is out of reach whatever the CoG (checked here: the
    // solver would first find the CoG's target x_T unreachable for it).
    let p = model.params();
    let reach = p.dimensions.l * (p.angle_range[1].sin() - p.angle_range[0].sin());
    if req.x_p_m.abs() > reach {
        return Err(Problem::field(
            ProblemKind::Infeasible,
            "/x_p_m",
            format!(
                "x_P = {} m cannot be reached: with the legs within their angle range it must be within [{}, {reach}] m",
                super::limits::short(req.x_p_m),
                -reach
            ),
        ));
    }
    let c = configuration(&model, &input, req.method.into()).map_err(|e| problem(e, &configuration_pointer))?;
    Ok(configuration_out(&model, &c, req.method, contact_of(req.y_p_m, support)))
}

/// Every point of given coordinates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "coordinates": {"alpha_rad": 0.2, "beta_rad": 0.1, "v_l_m": 0.05, "v_p_m": 0.05}, "slope_rad": 0.0
})))]
#[serde(deny_unknown_fields)]
pub struct ParallelogramForwardRequest {
    /// The robot; default the preset.
    #[serde(default)]
    pub model: Option<ParallelogramModelIn>,
    /// α, β, v_L, v_P, within the model's ranges (`angle_range_rad` for
    /// α and β, `stroke_range_m` for v_L and v_P).
    pub coordinates: CoordinatesWire,
    /// The slope (rad), > 0 uphill, |slope| < π/2; default 0.
    #[serde(default)]
    pub slope_rad: f64,
}

/// The points of a configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ParallelogramForwardResponse {
    /// Every point, in g0 and gG (origin: the left sole centre).
    pub pose: PoseOut,
    /// The right sole centre (x_P, y_P) in g0 (m).
    pub right_sole_m: [f64; 2],
    /// v_Z: the base above the left sole's plane (m).
    pub v_z_m: f64,
    /// Where the CoG's vertical meets the left sole's plane, along the ground (m).
    pub cog_projection_m: f64,
    /// The total mass (kg).
    pub total_mass_kg: f64,
    /// Things to know (none at present: coordinates outside the model's
    /// ranges are refused).
    pub warnings: Vec<Warning>,
    /// Names of the pose's points.
    #[serde(flatten)]
    pub names: PointNames,
}

/// Forward kinematics (eqs 1–38).
///
/// Closed form: `ctx` is taken for uniformity, not polled.
pub fn parallelogram_forward(
    req: ParallelogramForwardRequest,
    _ctx: &Ctx,
) -> Result<ParallelogramForwardResponse, Problem> {
    let model = resolve_model(&req.model)?;
    let c = req.coordinates;
    let q = Coordinates { alpha: c.alpha_rad, beta: c.beta_rad, v_l: c.v_l_m, v_p: c.v_p_m };
    let pointer = |q: Quantity| {
        Some(match q {
            Quantity::Alpha => "/coordinates/alpha_rad",
            Quantity::Beta => "/coordinates/beta_rad",
            Quantity::VL => "/coordinates/v_l_m",
            Quantity::VP => "/coordinates/v_p_m",
            Quantity::Slope => "/slope_rad",
            _ => return None,
        })
    };
    let p = model.params();
    // The actuators cannot leave their ranges (the servos' angle, the
    // linear actuators' stroke): a pose beyond them is no pose of the robot.
    for (value, range, quantity) in [
        (q.alpha, p.angle_range, Quantity::Alpha),
        (q.beta, p.angle_range, Quantity::Beta),
        (q.v_l, p.stroke_range, Quantity::VL),
        (q.v_p, p.stroke_range, Quantity::VP),
    ] {
        within(value, range, quantity).map_err(|e| Problem::invalid(pointer(quantity).unwrap_or(""), e.to_string()))?;
    }
    let pose = forward(&model, q, req.slope_rad).map_err(|e| problem(e, &pointer))?;
    let warnings = Vec::new();
    let sole = pose.ground.joint(Joint::RightSole);
    Ok(ParallelogramForwardResponse {
        pose: (&pose).into(),
        right_sole_m: [sole.x, sole.z],
        v_z_m: pose.ground.joint(Joint::Base).z,
        cog_projection_m: pose.cog_projection(crate::model::Side::Left),
        total_mass_kg: p.masses.total(),
        warnings,
        names: point_names(),
    })
}

/// The actuators to size a gait's loads against.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ParallelogramActuatorsIn {
    /// The two ankle servos (α, β): a catalogue id or inline; default `hitec_hs645mg` (the paper's).
    #[serde(default)]
    pub ankle: Option<ActuatorRef>,
    /// The two linear actuators (v_L, v_P); default `actuonix_l12_100_50`
    /// (the L12 with the paper's 56 g and 100 mm stroke; `firgelli_l12_virgala2022`
    /// is the paper's own 24.5 N rating).
    #[serde(default)]
    pub linear: Option<ActuatorRef>,
    /// Multiplies every demand (≥ 1), default 1.5.
    #[serde(default)]
    pub safety_factor: Option<f64>,
    /// Supply voltage (V), default 6 (the paper's ratings are at 6 V).
    #[serde(default)]
    pub supply_v: Option<f64>,
}

/// The default supply of the paper's checks (V).
const PAPER_SUPPLY_V: f64 = 6.0;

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
    #[serde(default)]
    pub step_length_m: Option<f64>,
    /// The swing foot's lift (m), > 0; default 0.02.
    #[serde(default)]
    pub step_height_m: Option<f64>,
    /// The base above the ground plane (m); default the preset's standing height, 0.09.
    #[serde(default)]
    pub base_height_m: Option<f64>,
    /// The slope (rad), > 0 uphill; default 0.
    #[serde(default)]
    pub slope_rad: Option<f64>,
    /// Number of steps, 1–100; default 2.
    #[serde(default)]
    pub steps: Option<usize>,
    /// The foot that swings first; default `left` (the paper's).
    #[serde(default)]
    pub first_swing: Option<SideName>,
    /// Durations of Fig. 10's phases 1–6 (s): 1 and 6 ≥ 0, 2–5 > 0; default [1, 2, 2, 2, 2, 2].
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 6, max_items = 6))]
    pub phase_durations_s: Option<[f64; 6]>,
    /// Sample period (s), in (0, 1], at most 100,000 samples; default 0.02.
    #[serde(default)]
    pub dt_s: Option<f64>,
    /// `two_pass` (default) or `exact`.
    #[serde(default)]
    pub method: Option<MethodName>,
    /// μ to check the friction the feet need against, in (0, 10]; default 0.8 (Virgala et al. 2022 §7.2).
    #[serde(default)]
    pub friction_coefficient: Option<f64>,
    /// The actuators to size against; default the paper's.
    #[serde(default)]
    pub actuators: Option<ParallelogramActuatorsIn>,
    /// Include every point of every sample (`joints_m`, `parts_m`), default true.
    #[serde(default)]
    pub points: Option<bool>,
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

/// Four coordinate series (rad | m, or their rates).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CoordinateSeries {
    /// α (rad, rad/s, rad/s²).
    pub alpha: Vec<f64>,
    /// β.
    pub beta: Vec<f64>,
    /// v_L (m, m/s, m/s²).
    pub v_l: Vec<f64>,
    /// v_P.
    pub v_p: Vec<f64>,
}

impl CoordinateSeries {
    fn of(qs: impl Iterator<Item = Coordinates>) -> CoordinateSeries {
        let mut s = CoordinateSeries { alpha: vec![], beta: vec![], v_l: vec![], v_p: vec![] };
        for q in qs {
            s.alpha.push(q.alpha);
            s.beta.push(q.beta);
            s.v_l.push(q.v_l);
            s.v_p.push(q.v_p);
        }
        s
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

/// One actuator's peak load along the gait.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PeakLoad {
    /// `alpha`, `beta`, `v_l` or `v_p`.
    pub actuator: String,
    /// Largest |effort| with the motion's inertia (N·m | N).
    pub quasi_static: f64,
    /// Its time (s).
    pub quasi_static_t_s: f64,
    /// Largest |effort| holding each pose at rest (N·m | N).
    pub static_: f64,
    /// `N·m` or `N`.
    pub unit: String,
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
    /// Feet on the ground: `double`, `left` or `right`.
    pub contact: Vec<String>,
    /// α, β, v_L, v_P (rad | m).
    pub coordinates: CoordinateSeries,
    /// Their rates (rad/s | m/s), central differences.
    pub rates: CoordinateSeries,
    /// Their accelerations (rad/s² | m/s²).
    pub accelerations: CoordinateSeries,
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

fn gait_pointer(q: Quantity) -> Option<&'static str> {
    Some(match q {
        Quantity::StepLength => "/step_length_m",
        Quantity::StepHeight => "/step_height_m",
        Quantity::BaseHeight => "/base_height_m",
        Quantity::Slope => "/slope_rad",
        Quantity::Steps => "/steps",
        Quantity::PhaseDuration => "/phase_durations_s",
        Quantity::Dt => "/dt_s",
        // The configuration inputs a gait's samples set: the base height,
        // the swing foot's lift and advance, the CoG over the stance foot.
        Quantity::VZ => "/base_height_m",
        Quantity::YP => "/step_height_m",
        Quantity::XP | Quantity::XT => "/step_length_m",
        _ => return None,
    })
}

fn positive_mu(mu: Option<f64>, at: &str) -> Result<f64, Problem> {
    super::limits::FRICTION.check(at, mu.unwrap_or(RUBBER_ON_DRY_CONCRETE))
}

/// One actuator's series to size.
pub(crate) struct SeriesColumn<'a> {
    /// Its name (the sizing's joint name).
    pub name: &'a str,
    /// Effort per sample (N·m | N).
    pub effort: &'a [f64],
    /// Speed per sample (rad/s | m/s).
    pub speed: &'a [f64],
    /// Position per sample (rad | m).
    pub position: &'a [f64],
    /// The actuator.
    pub actuator: ActuatorRef,
    /// Its drive.
    pub drive: DriveSpec,
}

/// Sizes series against their actuators through `POST /v1/actuators/size`'s
/// given-loads path; problems are moved under `prefix`.
pub(crate) fn size_series(
    dt: f64,
    columns: &[SeriesColumn],
    safety_factor: Option<f64>,
    supply_v: Option<f64>,
    prefix: &str,
    ctx: &Ctx,
) -> Result<SizingResponse, Problem> {
    let n = columns.first().map_or(0, |c| c.effort.len());
    let rows = |f: for<'b> fn(&'b SeriesColumn<'b>) -> &'b [f64]| -> Vec<Vec<f64>> {
        (0..n).map(|k| columns.iter().map(|c| f(c)[k]).collect()).collect()
    };
    let req = SizingRequest {
        plan: None,
        trajectory: None,
        loads: Some(Box::new(JointLoadsIn {
            dt_s: dt,
            joints: columns.iter().map(|c| c.name.to_string()).collect(),
            effort: rows(|c| c.effort),
            velocity: Some(rows(|c| c.speed)),
            position: Some(rows(|c| c.position)),
        })),
        joints: columns
            .iter()
            .map(|c| JointSizingIn {
                joints: vec![c.name.to_string()],
                drive: Some(c.drive.clone()),
                actuator: Some(c.actuator.clone()),
            })
            .collect(),
        safety_factor,
        supply_v: Some(supply_v.unwrap_or(PAPER_SUPPLY_V)),
        recommend: Some(true),
        series: Some(false),
        gravity_mps2: None,
        contact: None,
    };
    size_actuators(req, ctx).map_err(|p| p.under(prefix))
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
    let d = GaitParams::preset();
    let params = GaitParams {
        step_length: req.step_length_m.unwrap_or(d.step_length),
        step_height: req.step_height_m.unwrap_or(d.step_height),
        base_height: req.base_height_m.unwrap_or(d.base_height),
        slope: req.slope_rad.unwrap_or(d.slope),
        steps: req.steps.unwrap_or(d.steps),
        first_swing: req.first_swing.map_or(d.first_swing, Into::into),
        phase_durations: req.phase_durations_s.unwrap_or(d.phase_durations),
        dt: req.dt_s.unwrap_or(d.dt),
        method: req.method.map_or(d.method, Into::into),
    };
    let mu = positive_mu(req.friction_coefficient, "/friction_coefficient")?;
    super::limits::SAMPLE_PERIOD.check("/dt_s", params.dt)?;
    params.check().map_err(|e| problem(e, &gait_pointer))?;
    let points = req.points.unwrap_or(true);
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
    let stat = EffortSeries::of(s.iter().map(|x| x.loads.static_));
    let coordinates = CoordinateSeries::of(s.iter().map(|x| x.configuration.coordinates));
    let rates = CoordinateSeries::of(s.iter().map(|x| x.rates));
    let t: Vec<f64> = s.iter().map(|x| x.t).collect();
    let peak = |name: &str, q: &[f64], st: &[f64], unit: &str| {
        let (k, v) =
            q.iter().enumerate().fold((0, 0.0f64), |acc, (k, v)| if v.abs() > acc.1 { (k, v.abs()) } else { acc });
        PeakLoad {
            actuator: name.into(),
            quasi_static: v,
            quasi_static_t_s: t.get(k).copied().unwrap_or(0.0),
            static_: st.iter().fold(0.0f64, |a, v| a.max(v.abs())),
            unit: unit.into(),
        }
    };
    let peak_loads = vec![
        peak("alpha", &quasi.alpha_nm, &stat.alpha_nm, "N·m"),
        peak("beta", &quasi.beta_nm, &stat.beta_nm, "N·m"),
        peak("v_l", &quasi.v_l_n, &stat.v_l_n, "N"),
        peak("v_p", &quasi.v_p_n, &stat.v_p_n, "N"),
    ];
    let acts = req.actuators.clone().unwrap_or_default();
    let ankle = acts.ankle.clone().unwrap_or_else(|| ActuatorRef::Id("hitec_hs645mg".into()));
    let linear = acts.linear.clone().unwrap_or_else(|| ActuatorRef::Id("actuonix_l12_100_50".into()));
    let [s0, s1] = model.params().stroke_range;
    let link = DriveSpec::LinearLink {
        geometry: Some(super::drives::LinkGeometrySpec::Prismatic { extension_at_zero_m: -s0 }),
        stroke_m: Some(s1 - s0),
        efficiency: None,
    };
    let direct = DriveSpec::Direct { mounting_offset_rad: 0.0 };
    let column = |name, effort, speed, position, actuator: &ActuatorRef, drive: &DriveSpec| SeriesColumn {
        name,
        effort,
        speed,
        position,
        actuator: actuator.clone(),
        drive: drive.clone(),
    };
    let sizing = size_series(
        params.dt,
        &[
            column("alpha", &quasi.alpha_nm, &rates.alpha, &coordinates.alpha, &ankle, &direct),
            column("beta", &quasi.beta_nm, &rates.beta, &coordinates.beta, &ankle, &direct),
            column("v_l", &quasi.v_l_n, &rates.v_l, &coordinates.v_l, &linear, &link),
            column("v_p", &quasi.v_p_n, &rates.v_p, &coordinates.v_p, &linear, &link),
        ],
        acts.safety_factor,
        acts.supply_v,
        "/actuators",
        ctx,
    )
    .map_err(|p| rename_actuator_pointers(p, &["ankle", "ankle", "linear", "linear"]))?;
    let mut warnings = Vec::new();
    if g.max_friction_needed > mu {
        warnings.push(Warning::at(
            "feet_slip",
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
                Contact::Double => "double",
                Contact::Left => "left",
                Contact::Right => "right",
            })
            .map(String::from)
            .collect(),
        accelerations: CoordinateSeries::of(s.iter().map(|x| x.accelerations)),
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

/// Sizing problems point at `…/joints/K/actuator`; the request's fields
/// are `/actuators/ankle` and `/actuators/linear` (gait), `/actuator` (turn: field "").
fn rename_actuator_pointers(mut p: Problem, fields: &[&str]) -> Problem {
    for e in &mut p.errors {
        for (k, field) in fields.iter().enumerate() {
            let (from, to) = if field.is_empty() {
                (format!("/joints/{k}/actuator"), "/actuator".to_string())
            } else {
                (format!("/actuators/joints/{k}/actuator"), format!("/actuators/{field}"))
            };
            if let Some(rest) = e.pointer.strip_prefix(&from) {
                e.pointer = format!("{to}{rest}");
            }
        }
    }
    p
}

/// A turn profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum TurnProfileIn {
    /// Rest to rest with zero rate and acceleration at both ends (C²).
    Quintic,
    /// Constant acceleration for `ramp_s`, constant rate, constant
    /// deceleration: a servo commanded by a linear angle ramp that gets up
    /// to speed in `ramp_s` (0 < ramp_s ≤ duration/2).
    Trapezoid {
        /// The ramp time (s).
        ramp_s: f64,
    },
}

/// [`TurnProfileIn`] read externally tagged ([`json::InternallyTagged`]).
#[derive(Serialize, Deserialize)]
#[serde(remote = "TurnProfileIn", rename_all = "snake_case", deny_unknown_fields)]
enum TurnProfileInTwin {
    Quintic,
    Trapezoid { ramp_s: f64 },
}

json::deserialize_internally_tagged!(TurnProfileIn, "type", TurnProfileInTwin);

/// A turn on the rotating foot pad (Virgala et al. 2022 §7.1); every field has the
/// paper's case as its default (30° in 2 s on the right foot).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "stance": "right", "angle_rad": 0.5235987755982988, "duration_s": 2.0, "profile": {"type": "quintic"},
    "dt_s": 0.01, "track_m": 0.06, "pad_radius_m": 0.02, "actuator": "hitec_hs82mg"
})))]
#[serde(deny_unknown_fields)]
pub struct ParallelogramTurnRequest {
    /// The robot; default the preset.
    #[serde(default)]
    pub model: Option<ParallelogramModelIn>,
    /// The standing foot whose pad turns; default `right` (the paper's).
    #[serde(default)]
    pub stance: Option<SideName>,
    /// The turn (rad), > 0 to the left, 0 < |angle| ≤ π; default π/6.
    #[serde(default)]
    pub angle_rad: Option<f64>,
    /// Its duration (s), ≥ 0.001; default 2.
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// The profile; default quintic.
    #[serde(default)]
    pub profile: Option<TurnProfileIn>,
    /// Sample period (s), in (0, 1], at most 100,000 samples; default 0.01.
    #[serde(default)]
    pub dt_s: Option<f64>,
    /// The base above the stance sole's plane (m); default 0.09.
    #[serde(default)]
    pub base_height_m: Option<f64>,
    /// The other foot's lift (m), ≥ 0; default 0.02.
    #[serde(default)]
    pub lift_m: Option<f64>,
    /// The slope (rad), > 0 uphill; default 0.
    #[serde(default)]
    pub slope_rad: Option<f64>,
    /// How the stance pose is solved; default `two_pass`.
    #[serde(default)]
    pub method: Option<MethodName>,
    /// The lateral distance between the sole centres (m); default 0.06 (ours: the paper gives none).
    #[serde(default)]
    pub track_m: Option<f64>,
    /// Each sole's width (m), for the feet's own yaw inertia; default 0.08.
    #[serde(default)]
    pub sole_width_m: Option<f64>,
    /// The pad's radius (m), for its grip; default 0.02.
    #[serde(default)]
    pub pad_radius_m: Option<f64>,
    /// μ between pad and ground, in (0, 10]; default 0.8 (Virgala et al. 2022 §7.2).
    #[serde(default)]
    pub friction_coefficient: Option<f64>,
    /// A yaw inertia about the pad axis (kg·m²) to use instead of the computed lower bound (a CAD value).
    #[serde(default)]
    pub yaw_inertia_kg_m2: Option<f64>,
    /// The pad servo: a catalogue id or inline; default `hitec_hs82mg` (the paper's).
    #[serde(default)]
    pub actuator: Option<ActuatorRef>,
    /// Multiplies every demand (≥ 1), default 1.5.
    #[serde(default)]
    pub safety_factor: Option<f64>,
    /// Supply voltage (V), default 6.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(exclusive_minimum = 0.0))]
    pub supply_v: Option<f64>,
}

/// A turn: the pad servo's angle and torque over time and its sizing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ParallelogramTurnResponse {
    /// Sample times (s).
    pub t_s: Vec<f64>,
    /// The pad servo's angle ψ (rad): the foot relative to the pad, > 0 turning left.
    pub pad_angle_rad: Vec<f64>,
    /// Its rate (rad/s).
    pub pad_rate_radps: Vec<f64>,
    /// Its acceleration (rad/s²).
    pub pad_acceleration_radps2: Vec<f64>,
    /// The torque the pad servo gives (N·m): I ψ̈ minus gravity's moment on a slope.
    pub torque_nm: Vec<f64>,
    /// The yaw inertia used (kg·m²).
    pub yaw_inertia_kg_m2: f64,
    /// `computed` (point masses and sole plates: a lower bound) or `given`.
    pub yaw_inertia_source: String,
    /// The point masses' part of the computed inertia (kg·m²).
    pub yaw_inertia_points_kg_m2: f64,
    /// The sole plates' part (kg·m²).
    pub yaw_inertia_soles_kg_m2: f64,
    /// The CoG's offset from the pad axis in the ground plane `[x, y]` (m).
    pub cog_offset_m: [f64; 2],
    /// The stance pose (solved once; turning does not change it).
    pub stance: ConfigurationResponse,
    /// Largest |torque| over the samples (N·m).
    pub peak_torque_nm: f64,
    /// Its time (s).
    pub peak_torque_t_s: f64,
    /// The continuous peak of I·|ψ̈| (N·m), closed form.
    pub peak_inertial_torque_nm: f64,
    /// RMS torque over the turn (N·m).
    pub rms_torque_nm: f64,
    /// The largest torque the pad's grip transmits, μ m g cos(slope)·(2/3) R (N·m).
    pub slip_torque_nm: f64,
    /// slip_torque / peak_torque (none when the torque is 0).
    pub slip_margin: Option<f64>,
    /// Whether the pad would spin on the ground.
    pub pad_slips: bool,
    /// Largest |ψ̇| (rad/s).
    pub peak_rate_radps: f64,
    /// Largest |ψ̈| (rad/s²).
    pub peak_acceleration_radps2: f64,
    /// The pad servo sized against its ratings.
    pub sizing: SizingResponse,
    /// Things to know.
    pub warnings: Vec<Warning>,
}

fn turn_pointer(q: Quantity) -> Option<&'static str> {
    Some(match q {
        Quantity::TurnAngle => "/angle_rad",
        Quantity::TurnDuration => "/duration_s",
        Quantity::RampTime => "/profile/ramp_s",
        Quantity::Dt => "/dt_s",
        Quantity::BaseHeight => "/base_height_m",
        Quantity::StepHeight => "/lift_m",
        Quantity::Slope => "/slope_rad",
        Quantity::Track => "/track_m",
        Quantity::SoleWidth => "/sole_width_m",
        Quantity::PadRadius => "/pad_radius_m",
        Quantity::Friction => "/friction_coefficient",
        Quantity::YawInertia => "/yaw_inertia_kg_m2",
        // The stance pose's inputs.
        Quantity::VZ => "/base_height_m",
        Quantity::YP => "/lift_m",
        _ => return None,
    })
}

/// Turns the robot on its pad and sizes the pad servo.
pub fn parallelogram_turn(req: ParallelogramTurnRequest, ctx: &Ctx) -> Result<ParallelogramTurnResponse, Problem> {
    let model = resolve_model(&req.model)?;
    let d = TurnParams::paper();
    let params = TurnParams {
        stance: req.stance.map_or(d.stance, Into::into),
        angle: req.angle_rad.unwrap_or(d.angle),
        duration: req.duration_s.unwrap_or(d.duration),
        profile: match req.profile {
            None | Some(TurnProfileIn::Quintic) => TurnProfile::Quintic,
            Some(TurnProfileIn::Trapezoid { ramp_s }) => TurnProfile::Trapezoid { ramp: ramp_s },
        },
        dt: req.dt_s.unwrap_or(d.dt),
        base_height: req.base_height_m.unwrap_or(d.base_height),
        lift: req.lift_m.unwrap_or(d.lift),
        slope: req.slope_rad.unwrap_or(d.slope),
        method: req.method.map_or(d.method, Into::into),
        track: req.track_m.unwrap_or(d.track),
        sole_width: req.sole_width_m.unwrap_or(d.sole_width),
        pad_radius: req.pad_radius_m.unwrap_or(d.pad_radius),
        friction_coefficient: req.friction_coefficient.unwrap_or(d.friction_coefficient),
        yaw_inertia: req.yaw_inertia_kg_m2,
    };
    super::limits::SAMPLE_PERIOD.check("/dt_s", params.dt)?;
    positive_mu(Some(params.friction_coefficient), "/friction_coefficient")?;
    let t = turn(&model, &params, ctx.cancel).map_err(|e| problem(e, &turn_pointer))?;
    let s = &t.samples;
    let torque: Vec<f64> = s.iter().map(|x| x.torque).collect();
    let rate: Vec<f64> = s.iter().map(|x| x.rate).collect();
    let angle: Vec<f64> = s.iter().map(|x| x.psi).collect();
    let dt = params.dt.min(params.duration);
    let actuator = req.actuator.clone().unwrap_or_else(|| ActuatorRef::Id("hitec_hs82mg".into()));
    let sizing = size_series(
        dt,
        &[SeriesColumn {
            name: "pad",
            effort: &torque,
            speed: &rate,
            position: &angle,
            actuator,
            drive: DriveSpec::Direct { mounting_offset_rad: 0.0 },
        }],
        req.safety_factor,
        req.supply_v,
        "",
        ctx,
    )
    .map_err(|p| rename_actuator_pointers(p, &[""]))?;
    let mut warnings = Vec::new();
    if t.slips {
        warnings.push(Warning::at(
            "pad_slips",
            "/pad_radius_m",
            format!(
                "the turn needs {:.1} N·mm, more than the {:.1} N·mm the pad's grip transmits: it would spin on the ground",
                t.peak_torque * 1e3,
                t.slip_torque * 1e3
            ),
        ));
    }
    if t.yaw_inertia_source == YawInertiaSource::Computed {
        warnings.push(Warning::general(
            "yaw_inertia_lower_bound",
            "the yaw inertia is computed from the parts as point masses and the soles as plates: a lower bound; give yaw_inertia_kg_m2 from CAD for the real value",
        ));
    }
    let contact = contact_of(t.stance.pose.foot_target().y_p, params.stance);
    Ok(ParallelogramTurnResponse {
        pad_angle_rad: angle,
        pad_rate_radps: rate,
        pad_acceleration_radps2: s.iter().map(|x| x.acceleration).collect(),
        t_s: s.iter().map(|x| x.t).collect(),
        torque_nm: torque,
        yaw_inertia_kg_m2: t.yaw_inertia,
        yaw_inertia_source: match t.yaw_inertia_source {
            YawInertiaSource::Computed => "computed",
            YawInertiaSource::Given => "given",
        }
        .into(),
        yaw_inertia_points_kg_m2: t.inertia.point_masses,
        yaw_inertia_soles_kg_m2: t.inertia.soles,
        cog_offset_m: t.inertia.cog_offset,
        stance: configuration_out(&model, &t.stance, req.method.unwrap_or_default(), contact),
        peak_torque_nm: t.peak_torque,
        peak_torque_t_s: t.peak_torque_time,
        peak_inertial_torque_nm: t.peak_inertial_torque,
        rms_torque_nm: t.rms_torque,
        slip_torque_nm: t.slip_torque,
        slip_margin: t.slip_margin,
        pad_slips: t.slips,
        peak_rate_radps: t.peak_rate,
        peak_acceleration_radps2: t.peak_acceleration,
        sizing,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gait_sizes_the_four_actuators_on_the_same_loads() {
        // The sizing runs on the gait's own series: its peak effort per
        // actuator is the gait's peak quasi-static load, to rounding.
        let r = parallelogram_gait(serde_json::from_str("{}").unwrap(), &Ctx::detached()).unwrap();
        assert_eq!(r.sizing.joints.len(), 4);
        for (j, peak) in r.sizing.joints.iter().zip(&r.peak_loads) {
            assert_eq!(j.joints, vec![peak.actuator.clone()]);
            let e = j.reports[0].peak_effort;
            assert!((e - peak.quasi_static).abs() < 1e-12 * peak.quasi_static.max(1.0), "{e} vs {peak:?}");
        }
        // The paper's ankle servo holds the preset's ankle loads.
        assert_eq!(r.sizing.joints[0].verdict, "pass", "{}", r.sizing.joints[0].reason);
        assert!(r.min_margin_m > 0.0 && r.base_height_range_m[1] - r.base_height_range_m[0] < 1e-15);
    }

    #[test]
    fn turn_is_the_cores_and_the_hs82mg_passes() {
        // The paper's case: the core's measured quintic peak (turn.rs,
        // closed form, 1e-9 relative), and the HS-82MG's verdict.
        let r = parallelogram_turn(serde_json::from_str("{}").unwrap(), &Ctx::detached()).unwrap();
        assert!((r.peak_torque_nm / 1.2433063874141854e-3 - 1.0).abs() < 1e-9, "{}", r.peak_torque_nm);
        assert_eq!(r.sizing.joints[0].verdict, "pass", "{}", r.sizing.joints[0].reason);
        assert!(!r.pad_slips);
        assert_eq!(r.yaw_inertia_source, "computed");
    }

    #[test]
    fn model_round_trips_through_the_wire_type() {
        let p = ParallelogramParams::preset();
        assert_eq!(ParallelogramModelIn::from(&p).params(), p);
        assert_eq!(model_pointer("masses/z"), "/model/masses_kg/z");
        assert_eq!(model_pointer("sole_length"), "/model/sole_length_m");
    }
}
