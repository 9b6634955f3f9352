//! `POST /v1/parallelogram/turn`: the turn on the rotating foot pad
//! (Virgala et al. 2022 §7.1), its pad servo sized.

use super::super::WarningCode;
use super::super::drives::ActuatorRef;
use super::super::drives::DriveType;
use super::super::json;
use super::super::limits::FRICTION;
use super::super::model::SideName;
use super::super::problem::Problem;
use super::super::sizing::SizingResponse;
use super::super::{Ctx, Warning};
use super::common::{MethodName, ParallelogramModelIn, problem, resolve_model};
use super::configuration::{ConfigurationResponse, configuration_out, contact_of};
use super::sizing::{PAPER_PAD_SERVO, SeriesColumn, actuator_for, direct_drive, paper_supply_v, settings, size_series};
use crate::parallelogram::Quantity;
use crate::parallelogram::turn::{TurnParams, TurnProfile, YawInertiaSource, turn};
use serde::{Deserialize, Serialize};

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
    #[serde(default = "turn_stance")]
    #[cfg_attr(feature = "openapi", schema(default = turn_stance))]
    pub stance: SideName,
    /// The turn (rad), > 0 to the left, 0 < |angle| ≤ π; default π/6.
    #[serde(default = "turn_angle_rad")]
    #[cfg_attr(feature = "openapi", schema(default = turn_angle_rad))]
    pub angle_rad: f64,
    /// Its duration (s), ≥ 0.001; default 2.
    #[serde(default = "turn_duration_s")]
    #[cfg_attr(feature = "openapi", schema(default = turn_duration_s))]
    pub duration_s: f64,
    /// The profile; default quintic.
    #[serde(default)]
    pub profile: Option<TurnProfileIn>,
    /// Sample period (s), in (0, 1], at most 100,000 samples; default 0.01.
    #[serde(default = "turn_dt_s")]
    #[cfg_attr(feature = "openapi", schema(default = turn_dt_s))]
    pub dt_s: f64,
    /// The base above the stance sole's plane (m); default 0.09.
    #[serde(default = "turn_base_height_m")]
    #[cfg_attr(feature = "openapi", schema(default = turn_base_height_m))]
    pub base_height_m: f64,
    /// The other foot's lift (m), ≥ 0; default 0.02.
    #[serde(default = "turn_lift_m")]
    #[cfg_attr(feature = "openapi", schema(default = turn_lift_m))]
    pub lift_m: f64,
    /// The slope (rad), > 0 uphill; default 0.
    #[serde(default = "turn_slope_rad")]
    #[cfg_attr(feature = "openapi", schema(default = turn_slope_rad))]
    pub slope_rad: f64,
    /// How the stance pose is solved; default `two_pass`.
    #[serde(default = "turn_method")]
    #[cfg_attr(feature = "openapi", schema(default = turn_method))]
    pub method: MethodName,
    /// The lateral distance between the sole centres (m); default 0.06 (ours: the paper gives none).
    #[serde(default = "turn_track_m")]
    #[cfg_attr(feature = "openapi", schema(default = turn_track_m))]
    pub track_m: f64,
    /// Each sole's width (m), for the feet's own yaw inertia; default 0.08.
    #[serde(default = "turn_sole_width_m")]
    #[cfg_attr(feature = "openapi", schema(default = turn_sole_width_m))]
    pub sole_width_m: f64,
    /// The pad's radius (m), for its grip; default 0.02.
    #[serde(default = "turn_pad_radius_m")]
    #[cfg_attr(feature = "openapi", schema(default = turn_pad_radius_m))]
    pub pad_radius_m: f64,
    /// μ between pad and ground, in (0, 10]; default 0.8 (Virgala et al. 2022 §7.2).
    #[serde(default = "turn_friction_coefficient")]
    #[cfg_attr(feature = "openapi", schema(default = turn_friction_coefficient))]
    pub friction_coefficient: f64,
    /// A yaw inertia about the pad axis (kg·m²) to use instead of the computed lower bound (a CAD value).
    #[serde(default)]
    pub yaw_inertia_kg_m2: Option<f64>,
    /// The pad servo: a catalogue id or inline; default `hitec_hs82mg` (the paper's).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!(PAPER_PAD_SERVO)))]
    pub actuator: Option<ActuatorRef>,
    /// Multiplies every demand (≥ 1).
    #[serde(default = "super::super::sizing::default_safety_factor")]
    #[cfg_attr(feature = "openapi", schema(default = super::super::sizing::default_safety_factor, minimum = 1.0))]
    pub safety_factor: f64,
    /// Supply voltage (V), > 0; default 6.
    #[serde(default = "paper_supply_v")]
    #[cfg_attr(feature = "openapi", schema(default = paper_supply_v, exclusive_minimum = 0.0))]
    pub supply_v: f64,
}

fn turn_stance() -> SideName {
    TurnParams::paper().stance.into()
}

fn turn_angle_rad() -> f64 {
    TurnParams::paper().angle
}

fn turn_duration_s() -> f64 {
    TurnParams::paper().duration
}

fn turn_dt_s() -> f64 {
    TurnParams::paper().dt
}

fn turn_base_height_m() -> f64 {
    TurnParams::paper().base_height
}

fn turn_lift_m() -> f64 {
    TurnParams::paper().lift
}

fn turn_slope_rad() -> f64 {
    TurnParams::paper().slope
}

fn turn_method() -> MethodName {
    TurnParams::paper().method.into()
}

fn turn_track_m() -> f64 {
    TurnParams::paper().track
}

fn turn_sole_width_m() -> f64 {
    TurnParams::paper().sole_width
}

fn turn_pad_radius_m() -> f64 {
    TurnParams::paper().pad_radius
}

fn turn_friction_coefficient() -> f64 {
    TurnParams::paper().friction_coefficient
}

/// Where a turn's yaw inertia comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum YawInertiaSourceOut {
    /// From the model's point masses and sole plates: a lower bound.
    Computed,
    /// Given in the request.
    Given,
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
    pub yaw_inertia_source: YawInertiaSourceOut,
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

/// The request field of each input quantity, and of the stance pose's inputs.
fn turn_pointer(q: Quantity) -> Option<&'static str> {
    match q {
        Quantity::YP => Some("/lift_m"),
        Quantity::VZ => Some("/base_height_m"),
        Quantity::Slope => Some("/slope_rad"),
        Quantity::StepHeight => Some("/lift_m"),
        Quantity::BaseHeight => Some("/base_height_m"),
        Quantity::Dt => Some("/dt_s"),
        Quantity::TurnAngle => Some("/angle_rad"),
        Quantity::TurnDuration => Some("/duration_s"),
        Quantity::RampTime => Some("/profile/ramp_s"),
        Quantity::Track => Some("/track_m"),
        Quantity::PadRadius => Some("/pad_radius_m"),
        Quantity::Friction => Some("/friction_coefficient"),
        Quantity::YawInertia => Some("/yaw_inertia_kg_m2"),
        Quantity::SoleWidth => Some("/sole_width_m"),
        Quantity::Alpha
        | Quantity::Beta
        | Quantity::VL
        | Quantity::VP
        | Quantity::XP
        | Quantity::XT
        | Quantity::StepLength
        | Quantity::Steps
        | Quantity::PhaseDuration => None,
    }
}

/// Turns the robot on its pad and sizes the pad servo.
pub fn parallelogram_turn(req: ParallelogramTurnRequest, ctx: &Ctx) -> Result<ParallelogramTurnResponse, Problem> {
    let model = resolve_model(&req.model)?;
    let params = TurnParams {
        stance: req.stance.into(),
        angle: req.angle_rad,
        duration: req.duration_s,
        profile: match req.profile {
            None | Some(TurnProfileIn::Quintic) => TurnProfile::Quintic,
            Some(TurnProfileIn::Trapezoid { ramp_s }) => TurnProfile::Trapezoid { ramp: ramp_s },
        },
        dt: req.dt_s,
        base_height: req.base_height_m,
        lift: req.lift_m,
        slope: req.slope_rad,
        method: req.method.into(),
        track: req.track_m,
        sole_width: req.sole_width_m,
        pad_radius: req.pad_radius_m,
        friction_coefficient: req.friction_coefficient,
        yaw_inertia: req.yaw_inertia_kg_m2,
    };
    super::super::limits::SAMPLE_PERIOD.check("/dt_s", params.dt)?;
    FRICTION.check("/friction_coefficient", params.friction_coefficient)?;
    let t = turn(&model, &params, ctx.cancel).map_err(|e| problem(e, &turn_pointer))?;
    let s = &t.samples;
    let torque: Vec<f64> = s.iter().map(|x| x.torque).collect();
    let rate: Vec<f64> = s.iter().map(|x| x.rate).collect();
    let angle: Vec<f64> = s.iter().map(|x| x.psi).collect();
    let dt = params.dt.min(params.duration);
    let settings = settings(req.safety_factor, req.supply_v, "")?;
    let actuator = req.actuator.clone().unwrap_or_else(|| ActuatorRef::Id(PAPER_PAD_SERVO.into()));
    let direct = direct_drive().map_err(|e| Problem::invalid("/actuator", e.to_string()))?;
    let actuator = actuator_for(&actuator, &direct, "/actuator", "/joints/0/actuator")?;
    let sizing = size_series(
        dt,
        vec![SeriesColumn {
            name: "pad",
            effort: &torque,
            speed: &rate,
            position: &angle,
            actuator,
            drive: direct,
            drive_type: DriveType::Direct,
            at: "/actuator",
        }],
        settings,
        ctx,
    )?;
    let mut warnings = Vec::new();
    if t.slips {
        warnings.push(Warning::at(
            WarningCode::PadSlips,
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
            WarningCode::YawInertiaLowerBound,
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
            YawInertiaSource::Computed => YawInertiaSourceOut::Computed,
            YawInertiaSource::Given => YawInertiaSourceOut::Given,
        },
        yaw_inertia_points_kg_m2: t.inertia.point_masses,
        yaw_inertia_soles_kg_m2: t.inertia.soles,
        cog_offset_m: t.inertia.cog_offset,
        stance: configuration_out(&model, &t.stance, req.method, contact),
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
    use crate::api::sizing::SizingVerdict;

    #[test]
    fn turn_is_the_cores_and_the_hs82mg_passes() {
        // The paper's case: the core's measured quintic peak (turn.rs,
        // closed form, 1e-9 relative), and the HS-82MG's verdict.
        let r = parallelogram_turn(serde_json::from_str("{}").unwrap(), &Ctx::detached()).unwrap();
        assert!((r.peak_torque_nm / 1.2433063874141854e-3 - 1.0).abs() < 1e-9, "{}", r.peak_torque_nm);
        assert_eq!(r.sizing.joints[0].verdict, SizingVerdict::Pass, "{}", r.sizing.joints[0].reason);
        assert!(!r.pad_slips);
        assert_eq!(r.yaw_inertia_source, YawInertiaSourceOut::Computed);
    }
}
