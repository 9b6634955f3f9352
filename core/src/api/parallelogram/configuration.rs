//! `POST /v1/parallelogram/configuration`: α, β, v_L, v_P so that the CoG
//! projects on a target (Virgala et al. 2022 §6), with the pose and the
//! static loads that hold it.

use super::super::Ctx;
use super::super::model::SideName;
use super::super::problem::{Problem, ProblemKind};
use super::common::{
    CoordinatesWire, EffortsOut, MethodName, ParallelogramModelIn, PointNames, PoseOut, point_names, problem,
    resolve_model,
};
use crate::parallelogram::loads::{Contact, loads};
use crate::parallelogram::{
    Configuration, ConfigurationInput, Coordinates, MethodDetail, ParallelogramModel, Quantity, configuration,
};
use serde::{Deserialize, Serialize};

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
    #[cfg_attr(feature = "openapi", schema(default = 0.0))]
    pub y_p_m: f64,
    /// v_Z: the base (point Z) above the left sole's plane (m).
    pub v_z_m: f64,
    /// x_T: where the CoG's vertical projection should meet the support
    /// sole's plane, along the ground from the left sole centre (m).
    pub x_t_m: f64,
    /// The slope in the walking direction (rad), > 0 uphill, |slope| < π/2; default 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = 0.0))]
    pub slope_rad: f64,
    /// The standing foot whose sole plane the projection is onto (default
    /// `left`, the paper's; `right` for a right stance with the left foot lifted).
    #[serde(default = "default_support")]
    #[cfg_attr(feature = "openapi", schema(default = default_support))]
    pub support: SideName,
    /// `two_pass` (default, the paper's) or `exact`.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = MethodName::default))]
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

/// The request field of each input quantity.
fn configuration_pointer(q: Quantity) -> Option<&'static str> {
    match q {
        Quantity::XP => Some("/x_p_m"),
        Quantity::YP => Some("/y_p_m"),
        Quantity::VZ => Some("/v_z_m"),
        Quantity::XT => Some("/x_t_m"),
        Quantity::Slope => Some("/slope_rad"),
        Quantity::Alpha
        | Quantity::Beta
        | Quantity::VL
        | Quantity::VP
        | Quantity::StepLength
        | Quantity::StepHeight
        | Quantity::BaseHeight
        | Quantity::Steps
        | Quantity::PhaseDuration
        | Quantity::Dt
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

pub(super) fn contact_of(y_p: f64, support: crate::model::Side) -> Contact {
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
    loads(model, q, &zero, &zero, slope, contact).at_rest.into()
}

pub(super) fn configuration_out(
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
                super::super::validate::short(req.x_p_m),
                -reach
            ),
        ));
    }
    let c = configuration(&model, &input, req.method.into()).map_err(|e| problem(e, &configuration_pointer))?;
    Ok(configuration_out(&model, &c, req.method, contact_of(req.y_p_m, support)))
}
