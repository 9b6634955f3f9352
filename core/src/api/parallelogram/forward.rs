//! `POST /v1/parallelogram/forward`: every point of given coordinates
//! (eqs 1–38).

use super::super::problem::Problem;
use super::super::{Ctx, Warning};
use super::common::{CoordinatesWire, ParallelogramModelIn, PointNames, PoseOut, point_names, problem, resolve_model};
use crate::parallelogram::error::within;
use crate::parallelogram::{Coordinates, Joint, Quantity, forward};
use serde::{Deserialize, Serialize};

/// The request field of each input quantity.
fn forward_pointer(q: Quantity) -> Option<&'static str> {
    match q {
        Quantity::Alpha => Some("/coordinates/alpha_rad"),
        Quantity::Beta => Some("/coordinates/beta_rad"),
        Quantity::VL => Some("/coordinates/v_l_m"),
        Quantity::VP => Some("/coordinates/v_p_m"),
        Quantity::Slope => Some("/slope_rad"),
        Quantity::XP
        | Quantity::YP
        | Quantity::VZ
        | Quantity::XT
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
    #[cfg_attr(feature = "openapi", schema(default = 0.0))]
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
    let pointer = forward_pointer;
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
