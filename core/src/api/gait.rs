//! `POST /v1/gait/plan`: footsteps (or walk parameters) + robot +
//! generator → the walking pattern, its diagnostics and, on request, the
//! joint trajectories; as JSON or as CSV (one row per sample).

use super::cancel::cancelled;
use super::json;
use super::limits::MAX_PLAN_SAMPLES;
use super::limits::{MAX_ZMP_QP_SAMPLES, check_com_ik_work, check_output, output_values};
use super::memory::{self, Work};
use super::model::{RobotRef, SideName};
use super::problem::{Problem, ProblemKind};
use super::units::Unit;
use super::validate::Bound;
use super::{Ctx, Warning, WarningCode};
use crate::gait::extended_capture_point::EcpParams;
use crate::gait::footsteps::{FootPlacement, FootstepPlan, Step, WalkParameters};
use crate::gait::joints::{ComIkSettings, JointTrajectory, JointTrajectoryError, joint_trajectory};
use crate::gait::preview_control::{PreviewError, PreviewParam, PreviewParams};
use crate::gait::solve::{GaitError, GaitSettings, Generator, SolvedGait, SolverKind, solve};
use crate::gait::timeline::{MAX_SAMPLES, Support, TimelineError};
use crate::gait::zmp_qp::{ZmpQpError, ZmpQpParam, ZmpQpParams};
use crate::kinematics::com_ik::{CcgdConfig, NewtonConfig};
use crate::model::Model;
use crate::model::Side;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

fn default_initial_double_support() -> f64 {
    1.0
}

fn default_first_swing() -> SideName {
    SideName::Right
}

/// A walk described by a few numbers; see `FootstepsIn` for explicit steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct WalkIn {
    /// Number of steps, 1–1000; the last one closes the feet side by side.
    #[cfg_attr(feature = "openapi", schema(minimum = 1, maximum = 1000))]
    pub steps: usize,
    /// Distance between successive footprints along the path (m).
    pub step_length_m: f64,
    /// Lateral distance between the feet (m), > 0.
    #[cfg_attr(feature = "openapi", schema(exclusive_minimum = 0.0))]
    pub step_width_m: f64,
    /// Heading change per step (rad), within ±π/2; 0 walks straight.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = 0.0))]
    pub turn_rad: f64,
    /// Single-support duration (s), > 0.
    #[cfg_attr(feature = "openapi", schema(exclusive_minimum = 0.0))]
    pub single_support_s: f64,
    /// Double-support duration between steps (s), > 0.
    #[cfg_attr(feature = "openapi", schema(exclusive_minimum = 0.0))]
    pub double_support_s: f64,
    /// The foot that swings first (default right, as in Şanlıtürk & Kocabaş 2024).
    #[serde(default = "default_first_swing")]
    #[cfg_attr(feature = "openapi", schema(default = default_first_swing))]
    pub first_swing: SideName,
    /// Double support before the first step (s), default 1.
    #[serde(default = "default_initial_double_support")]
    #[cfg_attr(feature = "openapi", schema(default = default_initial_double_support, exclusive_minimum = 0.0))]
    pub initial_double_support_s: f64,
    /// Double support after the last step (s), default 1.
    #[serde(default = "default_initial_double_support")]
    #[cfg_attr(feature = "openapi", schema(default = default_initial_double_support, exclusive_minimum = 0.0))]
    pub final_double_support_s: f64,
}

/// A sole placement on the ground (world frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct PlacementIn {
    /// Sole frame origin x (m).
    pub x_m: f64,
    /// Sole frame origin y (m).
    pub y_m: f64,
    /// Yaw about world z (rad).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = 0.0))]
    pub yaw_rad: f64,
}

/// One explicit step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct StepIn {
    /// The swinging foot.
    pub side: SideName,
    /// Landing sole origin x (m).
    pub x_m: f64,
    /// Landing sole origin y (m).
    pub y_m: f64,
    /// Landing yaw (rad).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = 0.0))]
    pub yaw_rad: f64,
    /// Lift-off time (s), after the previous touch-down.
    pub liftoff_s: f64,
    /// Touch-down time (s), after the lift-off.
    pub touchdown_s: f64,
}

/// Explicit footsteps with their timing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct FootstepsIn {
    /// Initial left sole placement.
    pub initial_left: PlacementIn,
    /// Initial right sole placement.
    pub initial_right: PlacementIn,
    /// The steps in time order, at most 1000.
    pub steps: Vec<StepIn>,
    /// End of the plan (s), after the last touch-down.
    pub end_s: f64,
}

fn default_preview_horizon() -> f64 {
    PreviewParams::default().preview_time
}
fn default_preview_zmp_weight() -> f64 {
    PreviewParams::default().qe
}
fn default_preview_jerk_weight() -> f64 {
    PreviewParams::default().r
}

/// The pattern generator and its settings.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum GeneratorIn {
    /// 3D linear inverted pendulum, solved in closed form per phase as one
    /// boundary-value problem (at rest at both ends).
    Lipm,
    /// Kajita et al. 2003 ZMP preview control on the cart-table model.
    PreviewControl {
        /// Preview horizon (s), default 1.6.
        #[serde(default = "default_preview_horizon")]
        #[cfg_attr(feature = "openapi", schema(default = default_preview_horizon))]
        preview_horizon_s: f64,
        /// ZMP tracking-error weight Qe (1/m²), default 1.
        #[serde(default = "default_preview_zmp_weight")]
        #[cfg_attr(feature = "openapi", schema(default = default_preview_zmp_weight))]
        zmp_weight: f64,
        /// Jerk weight R, default 1e-6.
        #[serde(default = "default_preview_jerk_weight")]
        #[cfg_attr(feature = "openapi", schema(default = default_preview_jerk_weight))]
        jerk_weight: f64,
    },
    /// Englsberger et al. 2011: constant ZMP per step, capture point
    /// planned backwards, CoM from the capture point.
    CapturePoint,
    /// Zhu & Thomas 2023's extended capture point (three-phase ZMP per step).
    ExtendedCapturePoint {
        /// T1, the ZMP ramp at the start of each single support (s);
        /// default the double-support duration, capped at half the single support.
        #[serde(default)]
        ramp_in_s: Option<f64>,
        /// Initial CoM height (m): the CoM moves from it to `com_height_m`
        /// during the initial double support (default: no change).
        #[serde(default)]
        initial_com_height_m: Option<f64>,
    },
    /// ZMP-constrained quadratic program (Wieber 2006 style) over the whole
    /// plan: CoM jerk per sample, the ZMP kept inside each support polygon
    /// shrunk by `margin_m` as hard constraints, solved with Clarabel.
    ZmpQp {
        /// Inward margin on every support-polygon edge (m), default 0.01.
        #[serde(default = "default_qp_margin")]
        #[cfg_attr(feature = "openapi", schema(default = default_qp_margin))]
        margin_m: f64,
        /// ZMP tracking weight (1/m²), default 1.
        #[serde(default = "default_qp_zmp_weight")]
        #[cfg_attr(feature = "openapi", schema(default = default_qp_zmp_weight))]
        zmp_weight: f64,
        /// Jerk weight, default 1e-8.
        #[serde(default = "default_qp_jerk_weight")]
        #[cfg_attr(feature = "openapi", schema(default = default_qp_jerk_weight))]
        jerk_weight: f64,
    },
}

/// [`GeneratorIn`] read externally tagged ([`json::InternallyTagged`]).
#[derive(Serialize, Deserialize)]
#[serde(remote = "GeneratorIn", rename_all = "snake_case", deny_unknown_fields)]
enum GeneratorInTwin {
    Lipm,
    PreviewControl {
        #[serde(default = "default_preview_horizon")]
        preview_horizon_s: f64,
        #[serde(default = "default_preview_zmp_weight")]
        zmp_weight: f64,
        #[serde(default = "default_preview_jerk_weight")]
        jerk_weight: f64,
    },
    CapturePoint,
    ExtendedCapturePoint {
        #[serde(default)]
        ramp_in_s: Option<f64>,
        #[serde(default)]
        initial_com_height_m: Option<f64>,
    },
    ZmpQp {
        #[serde(default = "default_qp_margin")]
        margin_m: f64,
        #[serde(default = "default_qp_zmp_weight")]
        zmp_weight: f64,
        #[serde(default = "default_qp_jerk_weight")]
        jerk_weight: f64,
    },
}

json::deserialize_internally_tagged!(GeneratorIn, "type", GeneratorInTwin);

fn default_qp_margin() -> f64 {
    ZmpQpParams::default().margin
}
fn default_qp_zmp_weight() -> f64 {
    ZmpQpParams::default().zmp_weight
}
fn default_qp_jerk_weight() -> f64 {
    ZmpQpParams::default().jerk_weight
}

/// CoM IK method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum ComIkMethodIn {
    /// Newton on the pelvis position with the exact CoM Jacobian (default tolerance 1e-9 m).
    Newton,
    /// Şanlıtürk & Kocabaş 2024's Converging CoG Difference (step a and tolerance ε, defaults 0.001 m).
    Ccgd,
}

/// Joint trajectories by CoM inverse kinematics at every sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ComIkIn {
    /// The method.
    pub method: ComIkMethodIn,
    /// Stop when |c − c*| is below this (m): default 1e-9 (newton), 0.001 (ccgd).
    #[serde(default)]
    pub tolerance_m: Option<f64>,
    /// CCGD pelvis step a (m), default 0.001.
    #[serde(default)]
    pub step_m: Option<f64>,
    /// Iteration cap per sample: default 20 (newton), 500 (ccgd). Bounded
    /// with the number of samples (or targets) by the CoM IK work cap (see
    /// Limits in the API description).
    #[serde(default)]
    pub max_iterations: Option<usize>,
}

impl ComIkIn {
    /// The core settings, or the problem with a pointer under `at`.
    pub(crate) fn settings(&self, at: &str) -> Result<ComIkSettings, Problem> {
        for (field, v) in [("tolerance_m", self.tolerance_m), ("step_m", self.step_m)] {
            Bound::positive("m").check_opt(&format!("{at}/{field}"), v)?;
        }
        if self.max_iterations.is_some_and(|m| m == 0 || m > 100_000) {
            return Err(Problem::invalid(format!("{at}/max_iterations"), "must be between 1 and 100000"));
        }
        Ok(match self.method {
            ComIkMethodIn::Newton => {
                let d = NewtonConfig::default();
                ComIkSettings::Newton(NewtonConfig {
                    tolerance: self.tolerance_m.unwrap_or(d.tolerance),
                    max_iterations: self.max_iterations.unwrap_or(d.max_iterations),
                    ..d
                })
            }
            ComIkMethodIn::Ccgd => {
                let d = CcgdConfig::default();
                ComIkSettings::Ccgd(CcgdConfig {
                    step: self.step_m.unwrap_or(d.step),
                    tolerance: self.tolerance_m.unwrap_or(d.tolerance),
                    max_iterations: self.max_iterations.unwrap_or(d.max_iterations),
                })
            }
        })
    }
}

fn default_step_height() -> f64 {
    0.05
}
/// The sample period of a request that gives none (s): of plans, of
/// point series and of F/T readings.
pub const DEFAULT_SAMPLE_PERIOD_S: f64 = 0.005;

pub(crate) fn default_dt() -> f64 {
    DEFAULT_SAMPLE_PERIOD_S
}
fn default_generator() -> GeneratorIn {
    GeneratorIn::Lipm
}

/// A gait to plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "robot": {"preset": "itu-biped"},
    "walk": {"steps": 6, "step_length_m": 0.3, "step_width_m": 0.065, "single_support_s": 0.8, "double_support_s": 0.2},
    "com_height_m": 0.45,
    "step_height_m": 0.075,
    "dt_s": 0.005,
    "generator": {"type": "extended_capture_point"}
})))]
#[serde(deny_unknown_fields)]
pub struct GaitPlanRequest {
    /// The robot.
    pub robot: RobotRef,
    /// Walk parameters (give exactly one of `walk` and `footsteps`).
    #[serde(default)]
    pub walk: Option<WalkIn>,
    /// Explicit footsteps (give exactly one of `walk` and `footsteps`).
    #[serde(default)]
    pub footsteps: Option<FootstepsIn>,
    /// Walking CoM height above the ground (m).
    #[cfg_attr(feature = "openapi", schema(exclusive_minimum = 0.0))]
    pub com_height_m: f64,
    /// Swing-foot apex height (m), default 0.05.
    #[serde(default = "default_step_height")]
    #[cfg_attr(feature = "openapi", schema(default = default_step_height))]
    #[cfg_attr(feature = "openapi", schema(minimum = 0.0))]
    pub step_height_m: f64,
    /// Sample period (s), in (0, 1], default 0.005; the plan may have at most 60,000 samples.
    #[serde(default = "default_dt")]
    #[cfg_attr(feature = "openapi", schema(default = default_dt, exclusive_minimum = 0.0, maximum = 1.0))]
    pub dt_s: f64,
    /// The generator (default `{"type": "lipm"}`).
    #[serde(default = "default_generator")]
    #[cfg_attr(feature = "openapi", schema(default = default_generator))]
    pub generator: GeneratorIn,
    /// Gravity (m/s²), in (0, 100], default 9.80665.
    #[serde(default = "crate::standard_gravity")]
    #[cfg_attr(feature = "openapi", schema(default = crate::standard_gravity, exclusive_minimum = 0.0, maximum = 100.0))]
    pub gravity_mps2: f64,
    /// Also compute joint trajectories by CoM IK (default: no).
    #[serde(default)]
    pub com_ik: Option<ComIkIn>,
}

/// Which feet carry the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum SupportName {
    /// Both feet.
    Double,
    /// The left foot only.
    Left,
    /// The right foot only.
    Right,
}

impl From<Support> for SupportName {
    fn from(s: Support) -> SupportName {
        match s {
            Support::Double => SupportName::Double,
            Support::Single(Side::Left) => SupportName::Left,
            Support::Single(Side::Right) => SupportName::Right,
        }
    }
}

/// A sole placement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PlacementOut {
    /// x (m).
    pub x_m: f64,
    /// y (m).
    pub y_m: f64,
    /// Yaw (rad).
    pub yaw_rad: f64,
}

impl From<FootPlacement> for PlacementOut {
    fn from(p: FootPlacement) -> Self {
        PlacementOut { x_m: p.x, y_m: p.y, yaw_rad: p.yaw }
    }
}

/// A step as walked.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FootstepOut {
    /// The swinging foot.
    pub side: SideName,
    /// Landing sole origin x (m).
    pub x_m: f64,
    /// Landing sole origin y (m).
    pub y_m: f64,
    /// Landing yaw (rad).
    pub yaw_rad: f64,
    /// Lift-off (s).
    pub liftoff_s: f64,
    /// Touch-down (s).
    pub touchdown_s: f64,
}

/// One support phase and its support polygon.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PhaseOut {
    /// Which feet carry the robot.
    pub support: SupportName,
    /// First sample.
    pub start_sample: usize,
    /// One past the last sample.
    pub end_sample: usize,
    /// Start time (s).
    pub start_s: f64,
    /// Time of the last sample (s).
    pub end_s: f64,
    /// For single support, the index of the step being swung.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<usize>,
    /// Support polygon (world x–y, m), counter-clockwise.
    pub support_polygon_m: Vec<[f64; 2]>,
}

/// Every sample of the pattern, as parallel arrays.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct TrajectoryOut {
    /// Sample times k·dt (s).
    pub t_s: Vec<f64>,
    /// Support phase per sample.
    pub support: Vec<SupportName>,
    /// CoM position (m, world).
    pub com_m: Vec<[f64; 3]>,
    /// CoM velocity (m/s).
    pub com_velocity_mps: Vec<[f64; 3]>,
    /// CoM acceleration (m/s²).
    pub com_acceleration_mps2: Vec<[f64; 3]>,
    /// The generator's reference ZMP (m).
    pub zmp_reference_m: Vec<[f64; 2]>,
    /// The ZMP implied by the CoM motion, p = c − z/(g + z̈)·c̈ (m).
    pub zmp_implied_m: Vec<[f64; 2]>,
    /// Signed margin of the implied ZMP in the support polygon (m; < 0 outside).
    pub zmp_margin_m: Vec<f64>,
    /// Capture point ξ = c + ċ/ω (m).
    pub capture_point_m: Vec<[f64; 2]>,
    /// Left sole: x, y, z (m), yaw (rad).
    pub left_foot: Vec<[f64; 4]>,
    /// Right sole: x, y, z (m), yaw (rad).
    pub right_foot: Vec<[f64; 4]>,
}

/// The capture-point error at the end of one step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CaptureErrorOut {
    /// Step index.
    pub step: usize,
    /// When it is measured (s): the start of the next single support, or the end.
    pub t_s: f64,
    /// |ξ − the next stance sole's centre (or the final midpoint)| (m).
    pub error_m: f64,
}

/// How good the plan is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct DiagnosticsOut {
    /// Largest |implied ZMP − reference ZMP| (m).
    pub max_zmp_error_m: f64,
    /// When it happens (s).
    pub max_zmp_error_t_s: f64,
    /// Smallest signed margin of the implied ZMP in the support polygon (m; < 0: outside).
    pub worst_zmp_margin_m: f64,
    /// When it happens (s).
    pub worst_zmp_margin_t_s: f64,
    /// Time the implied ZMP spends outside the support polygon (s).
    pub time_outside_s: f64,
    /// Capture-point error at the end of each step.
    pub capture_point_errors: Vec<CaptureErrorOut>,
    /// CoM speed at the start (m/s).
    pub com_speed_start_mps: f64,
    /// CoM speed at the end (m/s).
    pub com_speed_end_mps: f64,
    /// Wall-clock time of the solve (s), measured where it ran; not part of
    /// the deterministic result.
    pub solve_time_s: f64,
    /// The iterative solver's report (preview_control: the Riccati
    /// equation; zmp_qp: Clarabel).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<SolverOut>,
}

/// An iterative solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum SolverName {
    /// The discrete Riccati equation of preview control, iterated to convergence.
    Riccati,
    /// The Clarabel interior-point QP solver (`zmp_qp`).
    Clarabel,
}

/// A pattern generator, by its `type` in [`GeneratorIn`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum GeneratorName {
    /// `{"type": "lipm"}`.
    Lipm,
    /// `{"type": "preview_control"}`.
    PreviewControl,
    /// `{"type": "capture_point"}`.
    CapturePoint,
    /// `{"type": "extended_capture_point"}`.
    ExtendedCapturePoint,
    /// `{"type": "zmp_qp"}`.
    ZmpQp,
}

impl From<&Generator> for GeneratorName {
    fn from(g: &Generator) -> GeneratorName {
        match g {
            Generator::Lipm => GeneratorName::Lipm,
            Generator::PreviewControl(_) => GeneratorName::PreviewControl,
            Generator::CapturePoint => GeneratorName::CapturePoint,
            Generator::ExtendedCapturePoint(..) => GeneratorName::ExtendedCapturePoint,
            Generator::ZmpQp(_) => GeneratorName::ZmpQp,
        }
    }
}

/// An iterative solver's report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SolverOut {
    /// The solver.
    pub name: SolverName,
    /// Final status: `converged` (Riccati), or Clarabel's status (`Solved`, `AlmostSolved`, `MaxIterations`, …).
    pub status: String,
    /// Iterations.
    pub iterations: usize,
    /// Final residual (Riccati: relative; Clarabel: primal).
    pub residual: f64,
}

/// A closed-form piece of the CoM motion: for τ = t − t_start in
/// \[0, t_end − t_start\], per axis, ZMP p(τ) = zmp + zmp_rate·τ and
/// x(τ) = p(τ) + (com − zmp)·cosh(ωτ) + (com_velocity − zmp_rate)·sinh(ωτ)/ω.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SegmentOut {
    /// Start time (s).
    pub t_start_s: f64,
    /// End time (s).
    pub t_end_s: f64,
    /// ZMP at the start (m), x and y.
    #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
    pub zmp_m: [f64; 2],
    /// ZMP velocity (m/s).
    #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
    pub zmp_rate_mps: [f64; 2],
    /// CoM at the start (m).
    #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
    pub com_m: [f64; 2],
    /// CoM velocity at the start (m/s).
    #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
    pub com_velocity_mps: [f64; 2],
}

/// The analytic generators' closed form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SegmentsOut {
    /// ω = √(g / z_c) (1/s).
    pub omega_per_s: f64,
    /// The pieces, covering the whole plan.
    pub items: Vec<SegmentOut>,
}

/// One transfer of the extended capture point: ZMP P0 → P1 (over T1),
/// P1 (T2), P1 → P2 (T3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct TransferOut {
    /// Start (s).
    pub t_start_s: f64,
    /// End of T1 (s).
    pub t1_end_s: f64,
    /// End of T2 (s).
    pub t2_end_s: f64,
    /// End of T3 (s).
    pub t_end_s: f64,
    /// P0 (m).
    #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
    pub p0_m: [f64; 2],
    /// P1 from Zhu & Thomas 2023 eq 48 (m).
    #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
    pub p1_m: [f64; 2],
    /// P2 (m).
    #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
    pub p2_m: [f64; 2],
}

/// Joint trajectories from CoM IK at every sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct JointsOut {
    /// `newton` or `ccgd`.
    pub method: ComIkMethodIn,
    /// Joint names, in model order (the columns of `q`, `qd`, `qdd`).
    pub names: Vec<String>,
    /// Unit of each joint's position: `rad` (revolute) or `m` (prismatic).
    pub units: Vec<Unit>,
    /// Positions per sample (rad | m).
    pub q: Vec<Vec<f64>>,
    /// Velocities per sample (rad/s | m/s): central differences of `q`, second order in dt.
    pub qd: Vec<Vec<f64>>,
    /// Accelerations per sample (rad/s² | m/s²): central differences of `q`, second order in dt.
    pub qdd: Vec<Vec<f64>>,
    /// Base (pelvis) position per sample (m, world).
    pub base_m: Vec<[f64; 3]>,
    /// Base yaw per sample (rad; roll and pitch are zero).
    pub base_yaw_rad: Vec<f64>,
    /// The CoM the joint angles achieve, per sample (m, world).
    pub com_achieved_m: Vec<[f64; 3]>,
    /// |achieved CoM − target| per sample (m).
    pub com_residual_m: Vec<f64>,
    /// CoM IK iterations per sample.
    pub iterations: Vec<usize>,
    /// Largest residual (m).
    pub max_residual_m: f64,
    /// Mean iterations per sample.
    pub mean_iterations: f64,
}

/// A planned gait.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GaitPlanResponse {
    /// The robot's name.
    pub robot: String,
    /// The generator used.
    pub generator: GeneratorName,
    /// Sample period (s).
    pub dt_s: f64,
    /// Number of samples.
    pub samples: usize,
    /// Initial sole placements.
    pub initial_left: PlacementOut,
    /// Initial right sole placement.
    pub initial_right: PlacementOut,
    /// The steps.
    pub footsteps: Vec<FootstepOut>,
    /// Support phases with their polygons.
    pub phases: Vec<PhaseOut>,
    /// Every sample.
    pub trajectory: TrajectoryOut,
    /// How good the plan is.
    pub diagnostics: DiagnosticsOut,
    /// Closed-form CoM pieces (lipm, capture_point, extended_capture_point).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segments: Option<SegmentsOut>,
    /// Extended capture point transfers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transfers: Option<Vec<TransferOut>>,
    /// Joint trajectories, when `com_ik` was requested.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joints: Option<JointsOut>,
    /// Valid but noteworthy: the ZMP leaving its polygon, thin margins.
    pub warnings: Vec<Warning>,
}

/// Converts the request into a footstep plan and settings, or the problems.
fn prepare(req: &GaitPlanRequest) -> Result<(FootstepPlan, GaitSettings), Problem> {
    let plan = match (&req.walk, &req.footsteps) {
        (Some(w), None) => {
            let params = WalkParameters {
                steps: w.steps,
                step_length: w.step_length_m,
                step_width: w.step_width_m,
                turn: w.turn_rad,
                single_support: w.single_support_s,
                double_support: w.double_support_s,
                first_swing: w.first_swing.into(),
                initial_double_support: w.initial_double_support_s,
                final_double_support: w.final_double_support_s,
            };
            let problems = params.check();
            if !problems.is_empty() {
                return Err(many(problems.into_iter().map(|(f, m)| (format!("/walk/{f}"), m))));
            }
            params.plan()
        }
        (None, Some(f)) => {
            let place = |p: &PlacementIn| FootPlacement { x: p.x_m, y: p.y_m, yaw: p.yaw_rad };
            let plan = FootstepPlan {
                initial_left: place(&f.initial_left),
                initial_right: place(&f.initial_right),
                steps: f
                    .steps
                    .iter()
                    .map(|s| Step {
                        swing: s.side.into(),
                        target: FootPlacement { x: s.x_m, y: s.y_m, yaw: s.yaw_rad },
                        liftoff: s.liftoff_s,
                        touchdown: s.touchdown_s,
                    })
                    .collect(),
                end: f.end_s,
            };
            let problems = plan.check();
            if !problems.is_empty() {
                return Err(many(problems.into_iter().map(|(i, f, m)| match i {
                    Some(i) => (format!("/footsteps/steps/{i}/{}", if f == "target" { "x_m" } else { f }), m),
                    None => (format!("/footsteps/{f}"), m),
                })));
            }
            plan
        }
        (Some(_), Some(_)) => return Err(Problem::invalid("/footsteps", "give either walk or footsteps, not both")),
        (None, None) => {
            return Err(Problem::invalid("/walk", "give walk parameters (walk) or explicit footsteps (footsteps)"));
        }
    };
    let gravity = req.gravity_mps2;
    super::limits::SAMPLE_PERIOD.check("/dt_s", req.dt_s)?;
    super::limits::GRAVITY.check("/gravity_mps2", gravity)?;
    Bound::positive("m").check("/com_height_m", req.com_height_m)?;
    Bound::non_negative("m").check("/step_height_m", req.step_height_m)?;
    if plan.end / req.dt_s >= MAX_PLAN_SAMPLES.min(MAX_SAMPLES) as f64 {
        return Err(Problem::invalid(
            "/dt_s",
            format!(
                "a {} s plan at dt = {} s has {} samples; at most {MAX_PLAN_SAMPLES} are allowed (increase dt_s or shorten the walk)",
                plan.end,
                req.dt_s,
                (plan.end / req.dt_s).round() + 1.0
            ),
        ));
    }
    if matches!(req.generator, GeneratorIn::ZmpQp { .. }) && plan.end / req.dt_s >= MAX_ZMP_QP_SAMPLES as f64 {
        return Err(Problem::invalid(
            samples_pointer(req),
            format!(
                "a {} s plan at dt = {} s has {} samples; the zmp_qp generator takes at most {MAX_ZMP_QP_SAMPLES} \
                 (its solver's set-up and iterations cannot be interrupted; plan fewer steps or increase dt_s)",
                plan.end,
                req.dt_s,
                (plan.end / req.dt_s).round() + 1.0
            ),
        ));
    }
    let generator = match &req.generator {
        GeneratorIn::Lipm => Generator::Lipm,
        GeneratorIn::CapturePoint => Generator::CapturePoint,
        GeneratorIn::PreviewControl { preview_horizon_s, zmp_weight, jerk_weight } => {
            Generator::PreviewControl(PreviewParams {
                preview_time: *preview_horizon_s,
                qe: *zmp_weight,
                r: *jerk_weight,
                ..PreviewParams::default()
            })
        }
        GeneratorIn::ExtendedCapturePoint { ramp_in_s, initial_com_height_m } => {
            Bound::positive("s").check_opt("/generator/ramp_in_s", *ramp_in_s)?;
            Bound::positive("m").check_opt("/generator/initial_com_height_m", *initial_com_height_m)?;
            Generator::ExtendedCapturePoint(EcpParams { ramp_in: *ramp_in_s }, *initial_com_height_m)
        }
        GeneratorIn::ZmpQp { margin_m, zmp_weight, jerk_weight } => Generator::ZmpQp(ZmpQpParams {
            margin: *margin_m,
            zmp_weight: *zmp_weight,
            jerk_weight: *jerk_weight,
            ..ZmpQpParams::default()
        }),
    };
    Ok((
        plan,
        GaitSettings { dt: req.dt_s, com_height: req.com_height_m, step_height: req.step_height_m, gravity, generator },
    ))
}

/// The field that sets a plan's length: `/walk/steps` or `/footsteps`.
fn samples_pointer(req: &GaitPlanRequest) -> &'static str {
    if req.walk.is_some() { "/walk/steps" } else { "/footsteps" }
}

/// Samples of a checked plan of `end` seconds at `dt` (as the timeline
/// counts them).
fn plan_samples(end: f64, dt: f64) -> usize {
    (end / dt).round() as usize + 1
}

/// Numbers in a gait plan's reply, per sample: t, support, CoM position,
/// velocity and acceleration, both ZMPs, the margin, the capture point and
/// both feet.
pub(crate) const PLAN_FIELDS_PER_SAMPLE: usize = 26;

/// Numbers per sample of a joint trajectory in a reply: q, q̇, q̈ per joint,
/// the base position and yaw, the CoM reached, its residual and the
/// iteration count.
pub(crate) fn joint_fields_per_sample(model: &Model) -> usize {
    3 * model.nq() + 9
}

/// Numbers per support phase of a plan's reply, at most: its fields, its
/// polygon (both soles' vertices), and a segment or a transfer.
fn phase_fields(model: &Model) -> usize {
    let vertices: usize = model.feet().iter().map(|f| f.polygon.len()).sum();
    6 + 2 * vertices + 14
}

/// Checks the reply of `req` (with joint trajectories when `joints`)
/// against [`super::limits::MAX_OUTPUT_VALUES`] before anything is solved;
/// the numbers it holds.
fn check_plan_output(
    req: &GaitPlanRequest,
    plan: &FootstepPlan,
    model: &Model,
    joints: bool,
) -> Result<usize, Problem> {
    let samples = plan_samples(plan.end, req.dt_s);
    let per_sample = PLAN_FIELDS_PER_SAMPLE + if joints { joint_fields_per_sample(model) } else { 0 };
    let phases = 2 * plan.steps.len() + 1;
    let fixed = phases * phase_fields(model) + plan.steps.len() * 6;
    let most = super::limits::MAX_OUTPUT_VALUES.saturating_sub(fixed) / per_sample;
    check_output(
        output_values(samples, per_sample, fixed),
        samples_pointer(req),
        &format!(
            "{samples} samples × {per_sample} numbers{}: plan fewer steps or increase dt_s (at most {most} samples{})",
            if joints { " (with the joint trajectories)" } else { "" },
            if joints { ", or leave out com_ik" } else { "" }
        ),
    )
}

fn many(problems: impl Iterator<Item = (String, String)>) -> Problem {
    let errors: Vec<_> = problems.map(|(pointer, message)| super::FieldError { pointer, message }).collect();
    let mut p =
        Problem::new(ProblemKind::InvalidRequest, errors.first().map(|e| e.message.clone()).unwrap_or_default());
    p.errors = errors;
    p
}

/// The problem for a gait that cannot be solved.
fn gait_problem(e: GaitError, req: &GaitPlanRequest) -> Problem {
    let steps_pointer = |k: usize| {
        if req.walk.is_some() { "/walk/step_length_m".to_string() } else { format!("/footsteps/steps/{k}/x_m") }
    };
    match e {
        GaitError::Cancelled | GaitError::Preview(PreviewError::Cancelled) | GaitError::Qp(ZmpQpError::Cancelled) => {
            cancelled()
        }
        GaitError::Timeline(TimelineError::BadDt(dt)) => Problem::invalid("/dt_s", format!("dt = {dt} s must be > 0")),
        GaitError::Timeline(TimelineError::TooManySamples { samples }) => {
            Problem::invalid("/dt_s", format!("{samples} samples; at most {MAX_PLAN_SAMPLES} are allowed"))
        }
        GaitError::Timeline(TimelineError::PhaseTooShort { step, what }) => {
            let pointer = match (&req.walk, step) {
                (Some(_), _) if what.starts_with("initial") => "/walk/initial_double_support_s".to_string(),
                (Some(_), _) if what.starts_with("final") => "/walk/final_double_support_s".to_string(),
                (Some(_), _) if what == "single support" => "/walk/single_support_s".to_string(),
                (Some(_), _) => "/walk/double_support_s".to_string(),
                (None, Some(k)) => format!("/footsteps/steps/{k}/liftoff_s"),
                (None, None) => "/footsteps/end_s".to_string(),
            };
            let message = format!(
                "the {what}{} lasts less than the {} sample(s) it needs at dt = {} s",
                step.map_or(String::new(), |k| format!(" of step {k}")),
                if what.starts_with("initial") || what.starts_with("final") { 4 } else { 1 },
                req.dt_s
            );
            // Either the phase is too short or the sample period too long.
            many([(pointer, message.clone()), ("/dt_s".to_string(), message)].into_iter())
        }
        GaitError::ComHeight { requested, max } => Problem::invalid(
            "/com_height_m",
            format!("a CoM height of {requested} m is above the {max:.4} m the robot reaches with straight legs"),
        ),
        GaitError::Unreachable { step, span, reach } => Problem::invalid(
            step.map_or("/footsteps/initial_right".to_string(), steps_pointer),
            format!(
                "{}: the legs would have to span {span:.4} m between the soles, but at a CoM height of {} m they reach {reach:.4} m",
                step.map_or("the initial stance".to_string(), |k| format!("step {k}")),
                req.com_height_m
            ),
        ),
        GaitError::Preview(PreviewError::Parameter { name, value, requirement }) => {
            // The wire sets these three; the rest keep their defaults.
            let at = match name {
                PreviewParam::PreviewTime => "/generator/preview_horizon_s",
                PreviewParam::Qe => "/generator/zmp_weight",
                PreviewParam::R => "/generator/jerk_weight",
                PreviewParam::Qx(_) | PreviewParam::RiccatiMaxIterations | PreviewParam::RiccatiTolerance => {
                    "/generator"
                }
            };
            Problem::invalid(at, format!("{value} is invalid: {requirement}"))
        }
        GaitError::Preview(PreviewError::HorizonTooLong { samples, max }) => Problem::invalid(
            "/generator/preview_horizon_s",
            format!(
                "the horizon is {samples} samples at dt = {} s; at most {max} are allowed (shorten it or increase dt_s)",
                req.dt_s
            ),
        ),
        GaitError::Preview(other) => {
            Problem::field(ProblemKind::Infeasible, "/generator", format!("preview control failed: {other}"))
        }
        GaitError::Qp(ZmpQpError::Parameter { name, value, requirement }) => {
            // The wire sets these three; the rest keep their defaults.
            let at = match name {
                ZmpQpParam::Margin => "/generator/margin_m",
                ZmpQpParam::ZmpWeight => "/generator/zmp_weight",
                ZmpQpParam::JerkWeight => "/generator/jerk_weight",
                ZmpQpParam::MaxIterations | ZmpQpParam::Tolerance => "/generator",
            };
            Problem::invalid(at, format!("{value} is invalid: it must be {requirement}"))
        }
        GaitError::Qp(ZmpQpError::MarginTooLarge { sample, margin, .. }) => Problem::invalid(
            "/generator/margin_m",
            format!(
                "shrinking the support polygon at t = {:.3} s by {margin} m leaves nothing; use a smaller margin",
                sample as f64 * req.dt_s
            ),
        ),
        GaitError::Qp(other) => {
            Problem::field(ProblemKind::Infeasible, "/generator", format!("the ZMP QP has no solution: {other}"))
        }
    }
}

/// A check of a reply's size against [`super::limits::MAX_OUTPUT_VALUES`],
/// given the model, the footstep plan and its number of samples, returning
/// the numbers the reply holds; its problem's pointers are relative to the
/// gait request.
pub(crate) type ReplyCheck<'a> = &'a dyn Fn(&Model, &FootstepPlan, usize) -> Result<usize, Problem>;

/// The model, settings and solved pattern of a gait request (without
/// joint trajectories). Before solving it checks the caps: the CoM IK work
/// of `ik` (the settings of the joint trajectory the caller will compute,
/// and the pointer of their field), and the caller's reply size
/// (`reply`); then it reserves the memory of the whole operation from
/// `ctx`: the reply and `work` at every sample (or the ZMP QP's, when that
/// is the generator). Polls `ctx.cancel`.
pub(crate) fn solve_request(
    req: &GaitPlanRequest,
    ik: Option<(&ComIkSettings, &str)>,
    work: &dyn Fn(&Model) -> Work,
    reply: ReplyCheck,
    ctx: &Ctx,
) -> Result<(Cow<'static, Model>, GaitSettings, SolvedGait), Problem> {
    let model = req.robot.resolve("/robot")?;
    let (plan, settings) = prepare(req)?;
    let samples = plan_samples(plan.end, req.dt_s);
    if let Some((ik, at)) = ik {
        check_com_ik_work(samples, ik, &model, at, samples_pointer(req), "samples")?;
    }
    let values = reply(&model, &plan, samples)?;
    let work = if matches!(req.generator, GeneratorIn::ZmpQp { .. }) { Work::ZmpQp } else { work(&model) };
    memory::admit(ctx, values, samples, work, samples_pointer(req), "plan fewer steps or increase dt_s")?;
    let solved = solve(&model, &plan, &settings, ctx.cancel).map_err(|e| gait_problem(e, req))?;
    Ok((model, settings, solved))
}

/// A [`ReplyCheck`] for `per_sample(model)` numbers per sample of `req`'s
/// plan (plus `fixed`), pointing at the field that sets its length.
pub(crate) fn per_sample_reply<'a>(
    req: &'a GaitPlanRequest,
    per_sample: &'a dyn Fn(&Model) -> usize,
    fixed: usize,
) -> impl Fn(&Model, &FootstepPlan, usize) -> Result<usize, Problem> + 'a {
    move |model, _, samples| {
        let per = per_sample(model).max(1);
        check_output(
            output_values(samples, per, fixed),
            samples_pointer(req),
            &format!(
                "{samples} samples × {per} numbers: plan fewer steps or increase dt_s (at most {} samples)",
                super::limits::MAX_OUTPUT_VALUES.saturating_sub(fixed) / per
            ),
        )
    }
}

/// Plans a gait.
pub fn gait_plan(req: GaitPlanRequest, ctx: &Ctx) -> Result<GaitPlanResponse, Problem> {
    let started = ctx.clock.now_s();
    let ik = req.com_ik.map(|c| c.settings("/com_ik").map(|s| (c.method, s))).transpose()?;
    let with_joints = ik.is_some();
    let reply = |model: &Model, plan: &FootstepPlan, _: usize| check_plan_output(&req, plan, model, with_joints);
    let work = |model: &Model| if with_joints { Work::Joints { nq: model.nq() } } else { Work::Plan };
    let (model, settings, solved) = solve_request(&req, ik.as_ref().map(|(_, s)| (s, "/com_ik")), &work, &reply, ctx)?;
    let joints = match ik {
        Some((method, s)) => {
            let traj =
                joint_trajectory(&model, &solved.pattern, &s, ctx.cancel).map_err(|e| ik_problem(e, settings.dt))?;
            Some((method, traj))
        }
        None => None,
    };
    Ok(response(&model, &settings, solved, joints, ctx.clock.now_s() - started))
}

/// The problem for a joint trajectory that cannot be computed.
pub(crate) fn ik_problem(e: JointTrajectoryError, dt: f64) -> Problem {
    match e {
        JointTrajectoryError::Cancelled => cancelled(),
        JointTrajectoryError::Setup(e) => {
            Problem::field(ProblemKind::Infeasible, "/com_ik", format!("CoM IK cannot be set up for this robot: {e}"))
        }
        JointTrajectoryError::Sample { sample, target, error } => Problem::field(
            ProblemKind::Infeasible,
            "/com_ik",
            format!(
                "CoM IK failed at sample {sample} (t = {:.3} s) for the CoM target ({:.4}, {:.4}, {:.4}) m: {error}",
                sample as f64 * dt,
                target[0],
                target[1],
                target[2]
            ),
        ),
    }
}

/// The wire form of a joint trajectory.
fn joints_out(model: &crate::model::Model, method: ComIkMethodIn, t: JointTrajectory) -> JointsOut {
    let rows = |v: &[f64]| v.chunks(t.nq.max(1)).map(<[f64]>::to_vec).collect::<Vec<_>>();
    let n = t.residual.len().max(1);
    JointsOut {
        method,
        names: model.joints().iter().map(|j| j.name.clone()).collect(),
        units: model.joints().iter().map(|j| Unit::position(j.kind)).collect(),
        q: rows(&t.q),
        qd: rows(&t.qd),
        qdd: rows(&t.qdd),
        max_residual_m: t.residual.iter().copied().fold(0.0, f64::max),
        mean_iterations: t.iterations.iter().sum::<usize>() as f64 / n as f64,
        base_m: t.base,
        base_yaw_rad: t.base_yaw,
        com_achieved_m: t.com,
        com_residual_m: t.residual,
        iterations: t.iterations,
    }
}

fn response(
    model: &crate::model::Model,
    settings: &GaitSettings,
    solved: SolvedGait,
    joints: Option<(ComIkMethodIn, JointTrajectory)>,
    solve_time: f64,
) -> GaitPlanResponse {
    let p = &solved.pattern;
    let dt = settings.dt;
    let t = |k: usize| k as f64 * dt;
    let d = &p.diagnostics;
    let mut warnings = Vec::new();
    if d.time_outside > 0.0 {
        warnings.push(Warning::general(
            WarningCode::ZmpOutsideSupport,
            format!(
                "the implied ZMP leaves the support polygon for {:.3} s (worst {:.4} m outside at t = {:.3} s)",
                d.time_outside,
                -d.worst_margin.0,
                t(d.worst_margin.1)
            ),
        ));
    }
    if let Some((_, traj)) = &joints {
        for (k, v) in &traj.limit_violations {
            let j = &model.joints()[v.joint];
            warnings.push(Warning::general(
                WarningCode::JointOutsideLimits,
                format!(
                    "{} = {:.4} at t = {:.3} s is outside its limits [{}, {}] (first time)",
                    j.name,
                    v.value,
                    t(*k),
                    v.lower.map_or("-∞".into(), |x| x.to_string()),
                    v.upper.map_or("∞".into(), |x| x.to_string())
                ),
            ));
        }
    }
    let foot = |f: &crate::gait::swing::FootPose| [f.x, f.y, f.z, f.yaw];
    GaitPlanResponse {
        robot: model.name().to_string(),
        generator: (&settings.generator).into(),
        dt_s: dt,
        samples: p.timeline.samples,
        initial_left: p.plan.initial_left.into(),
        initial_right: p.plan.initial_right.into(),
        footsteps: p
            .plan
            .steps
            .iter()
            .map(|s| FootstepOut {
                side: s.swing.into(),
                x_m: s.target.x,
                y_m: s.target.y,
                yaw_rad: s.target.yaw,
                liftoff_s: s.liftoff,
                touchdown_s: s.touchdown,
            })
            .collect(),
        phases: p
            .timeline
            .phases
            .iter()
            .zip(&p.polygons)
            .map(|(ph, poly)| PhaseOut {
                support: ph.support.into(),
                start_sample: ph.start,
                end_sample: ph.end,
                start_s: t(ph.start),
                end_s: t(ph.end - 1),
                step: ph.step,
                support_polygon_m: poly.iter().map(|v| [v.x, v.y]).collect(),
            })
            .collect(),
        trajectory: TrajectoryOut {
            t_s: (0..p.timeline.samples).map(t).collect(),
            support: p
                .timeline
                .phases
                .iter()
                .flat_map(|ph| std::iter::repeat_n(SupportName::from(ph.support), ph.len()))
                .collect(),
            com_m: p.com.pos.clone(),
            com_velocity_mps: p.com.vel.clone(),
            com_acceleration_mps2: p.com.acc.clone(),
            zmp_reference_m: p.zmp_reference.clone(),
            zmp_implied_m: p.zmp_implied.clone(),
            zmp_margin_m: p.margins.clone(),
            capture_point_m: p.capture_point.clone(),
            left_foot: p.feet[0].iter().map(foot).collect(),
            right_foot: p.feet[1].iter().map(foot).collect(),
        },
        diagnostics: DiagnosticsOut {
            max_zmp_error_m: d.max_zmp_error.0,
            max_zmp_error_t_s: t(d.max_zmp_error.1),
            worst_zmp_margin_m: d.worst_margin.0,
            worst_zmp_margin_t_s: t(d.worst_margin.1),
            time_outside_s: d.time_outside,
            capture_point_errors: d
                .capture_errors
                .iter()
                .map(|e| CaptureErrorOut { step: e.step, t_s: t(e.sample), error_m: e.error })
                .collect(),
            com_speed_start_mps: d.com_speed_start_end.0,
            com_speed_end_mps: d.com_speed_start_end.1,
            solve_time_s: solve_time,
            solver: solved.solver.as_ref().map(|s| SolverOut {
                name: match s.solver {
                    SolverKind::Riccati => SolverName::Riccati,
                    SolverKind::Clarabel => SolverName::Clarabel,
                },
                status: s.status.clone(),
                iterations: s.iterations,
                residual: s.residual,
            }),
        },
        segments: solved.segments.as_ref().map(|segs| SegmentsOut {
            omega_per_s: solved.omega,
            items: segs
                .iter()
                .map(|s| SegmentOut {
                    t_start_s: t(s.start),
                    t_end_s: t(s.end.min(p.timeline.samples - 1).max(s.start)),
                    zmp_m: s.zmp,
                    zmp_rate_mps: s.zmp_rate,
                    com_m: s.com,
                    com_velocity_mps: s.com_velocity,
                })
                .collect(),
        }),
        transfers: solved.transfers.as_ref().map(|ts| {
            ts.iter()
                .map(|tr| TransferOut {
                    t_start_s: t(tr.bounds[0]),
                    t1_end_s: t(tr.bounds[1]),
                    t2_end_s: t(tr.bounds[2]),
                    t_end_s: t(tr.bounds[3].min(p.timeline.samples - 1)),
                    p0_m: tr.p0,
                    p1_m: tr.p1,
                    p2_m: tr.p2,
                })
                .collect()
        }),
        joints: joints.map(|(method, traj)| joints_out(model, method, traj)),
        warnings,
    }
}

/// The plan as CSV: a header of unit-suffixed column names, then one row
/// per sample.
pub fn gait_plan_csv(req: GaitPlanRequest, ctx: &Ctx) -> Result<String, Problem> {
    let r = gait_plan(req, ctx)?;
    super::json::finite(&r)?;
    let tr = &r.trajectory;
    let mut out = String::with_capacity(r.samples * 300);
    out.push_str(
        "t_s,support,com_x_m,com_y_m,com_z_m,com_vx_mps,com_vy_mps,com_vz_mps,com_ax_mps2,com_ay_mps2,com_az_mps2,\
         zmp_ref_x_m,zmp_ref_y_m,zmp_x_m,zmp_y_m,zmp_margin_m,cp_x_m,cp_y_m,\
         left_x_m,left_y_m,left_z_m,left_yaw_rad,right_x_m,right_y_m,right_z_m,right_yaw_rad",
    );
    if let Some(j) = &r.joints {
        use std::fmt::Write;
        for (name, unit) in j.names.iter().zip(&j.units) {
            let (unit, rate) = if *unit == Unit::Radian { ("rad", "radps") } else { ("m", "mps") };
            let _ = write!(out, ",q_{name}_{unit},qd_{name}_{rate},qdd_{name}_{rate}2");
        }
    }
    out.push('\n');
    use std::fmt::Write;
    for k in 0..r.samples {
        ctx.cancel.check()?;
        let support = match tr.support[k] {
            SupportName::Double => "double",
            SupportName::Left => "left",
            SupportName::Right => "right",
        };
        let _ = write!(out, "{},{support}", tr.t_s[k]);
        let numbers = tr.com_m[k]
            .iter()
            .chain(&tr.com_velocity_mps[k])
            .chain(&tr.com_acceleration_mps2[k])
            .chain(&tr.zmp_reference_m[k])
            .chain(&tr.zmp_implied_m[k])
            .chain(std::iter::once(&tr.zmp_margin_m[k]))
            .chain(&tr.capture_point_m[k])
            .chain(&tr.left_foot[k])
            .chain(&tr.right_foot[k]);
        for v in numbers {
            let _ = write!(out, ",{v}");
        }
        if let Some(j) = &r.joints {
            for i in 0..j.names.len() {
                let _ = write!(out, ",{},{},{}", j.q[k][i], j.qd[k][i], j.qdd[k][i]);
            }
        }
        out.push('\n');
    }
    Ok(out)
}
