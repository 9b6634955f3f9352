//! What the parallelogram's operations share: the model on the wire, the
//! points and coordinates of a pose, and the core's errors as problems —
//! each operation maps the [`Quantity`]s it takes to its request fields in
//! one exhaustive `match`, and [`model_pointer`] maps the model's
//! parameters.

use super::super::cancel::cancelled;
use super::super::problem::{FieldError, Problem, ProblemKind};
use crate::parallelogram::loads::Efforts;
use crate::parallelogram::{
    CogOffsets, Coordinates, Dimensions, FramePoints, Joint, Masses, Method, ModelField, ParallelogramError,
    ParallelogramModel, ParallelogramParams, Part, Pose, Quantity,
};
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
    pub(super) fn params(&self) -> ParallelogramParams {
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

/// A model parameter's request field.
fn model_pointer(field: ModelField) -> &'static str {
    match field {
        ModelField::DimensionN => "/model/dimensions_m/n",
        ModelField::DimensionH => "/model/dimensions_m/h",
        ModelField::DimensionL => "/model/dimensions_m/l",
        ModelField::CogChX => "/model/cog_offsets_m/ch_x",
        ModelField::CogChY => "/model/cog_offsets_m/ch_y",
        ModelField::CogUX => "/model/cog_offsets_m/u_x",
        ModelField::CogUY => "/model/cog_offsets_m/u_y",
        ModelField::CogZX => "/model/cog_offsets_m/z_x",
        ModelField::CogZY => "/model/cog_offsets_m/z_y",
        ModelField::CogHX => "/model/cog_offsets_m/h_x",
        ModelField::CogHY => "/model/cog_offsets_m/h_y",
        ModelField::MassChL => "/model/masses_kg/ch_l",
        ModelField::MassNL => "/model/masses_kg/n_l",
        ModelField::MassUL => "/model/masses_kg/u_l",
        ModelField::MassZ => "/model/masses_kg/z",
        ModelField::MassH => "/model/masses_kg/h",
        ModelField::MassUP => "/model/masses_kg/u_p",
        ModelField::MassNP => "/model/masses_kg/n_p",
        ModelField::MassChP => "/model/masses_kg/ch_p",
        ModelField::Masses => "/model/masses_kg",
        ModelField::AngleMin => "/model/angle_range_rad/0",
        ModelField::AngleMax => "/model/angle_range_rad/1",
        ModelField::StrokeMin => "/model/stroke_range_m/0",
        ModelField::StrokeMax => "/model/stroke_range_m/1",
        ModelField::SoleLength => "/model/sole_length_m",
    }
}

/// The model of a request: given, or the preset.
pub(super) fn resolve_model(model: &Option<ParallelogramModelIn>) -> Result<ParallelogramModel, Problem> {
    match model {
        None => Ok(ParallelogramModel::preset()),
        Some(m) => ParallelogramModel::new(m.params()).map_err(|e| problem(e, &|_| None)),
    }
}

/// A core error as a problem; `pointer` maps an input quantity to its
/// request field.
pub(super) fn problem(e: ParallelogramError, pointer: &dyn Fn(Quantity) -> Option<&'static str>) -> Problem {
    match &e {
        ParallelogramError::Cancelled => cancelled(),
        ParallelogramError::InvalidModel { problems } => {
            let mut p = Problem::new(
                ProblemKind::InvalidModel,
                format!("{} problem(s) in the parallelogram model", problems.len()),
            );
            p.errors = problems
                .iter()
                .map(|q| FieldError { pointer: model_pointer(q.field).into(), message: q.to_string() })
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
    let causes = quantity.follows_from();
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

impl From<Method> for MethodName {
    fn from(m: Method) -> MethodName {
        match m {
            Method::TwoPass => MethodName::TwoPass,
            Method::Exact => MethodName::Exact,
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

pub(super) fn point_names() -> PointNames {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_round_trips_through_the_wire_type() {
        let p = ParallelogramParams::preset();
        assert_eq!(ParallelogramModelIn::from(&p).params(), p);
        assert_eq!(model_pointer(ModelField::MassZ), "/model/masses_kg/z");
        assert_eq!(model_pointer(ModelField::SoleLength), "/model/sole_length_m");
    }
}
