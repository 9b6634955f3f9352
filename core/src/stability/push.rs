//! Push test of a plan: the linear inverted pendulum (LIPM) follows a
//! walking plan under Zhu & Thomas 2023's capture-point control with the ZMP held
//! inside the support polygon; a push (an impulse) hits it at one sample.
//! Does it recover, how long is the ZMP saturated, and what is the largest
//! push it survives at that instant in that direction?
//!
//! # The controller (Zhu & Thomas 2023 §6.1, eqs 49–51)
//!
//! Zhu & Thomas 2023 asks the capture-point error to decay, `ξ̇_d − ξ̇ = −k(ξ_d − ξ)`
//! with k > 0 (eq 49); with the capture-point dynamics `ξ̇ = ω(ξ − p)`
//! (eq 42) this gives the commanded ZMP
//!
//! ```text
//! p_c = p_d + (1 + k/ω)(ξ − ξ_d)     (50)
//! ```
//!
//! (checked: substituting ξ̇ = ω(ξ − p_c) and ξ̇_d = ω(ξ_d − p_d) into
//! eq 49 gives eq 50). Eq 51, `ẍ^f = ω²(x_d − p_c)`, is the feed-forward of
//! the paper's Cartesian PD controller (it uses the *desired* CoM); here the
//! pendulum itself is simulated, so the CoM obeys `ẍ = ω²(x − p)` with the
//! ZMP `p` the robot actually realises: `p_c` projected onto the support
//! polygon of the sample ([`closest_point`]), since no ZMP outside the
//! polygon can be produced.
//!
//! # The simulation
//!
//! The controller runs once per sample: at sample j it measures ξ_j and
//! holds the feedback term `(1 + k/ω)(ξ_j − ξ_d,j)` over the sample; the
//! feed-forward `p_d` moves linearly from `p_d,j` to `p_d,j+1` as the plan's
//! piecewise-linear ZMP does, and both ends of that ramp are clipped to
//! sample j's polygon (a segment between two points of a convex polygon
//! stays in it). Between samples the LIPM with that ramp ZMP is integrated
//! in closed form ([`evaluate`]). On a plan whose ZMP is linear between
//! samples this reproduces the plan exactly when nothing pushes (a constant
//! ZMP per sample instead would leave a tracking error of order
//! `ω ṗ_d dt / (2k)`, up to a millimetre in a fast double support); a ZMP
//! that jumps between two samples is smeared over one sample. The loop's
//! feedback is a zero-order hold, so its error obeys
//! `e_{j+1} = (c − (c − 1) e^{ωdt}) e_j` with `c = 1 + k/ω` while
//! unsaturated: stable for `c < (e^{ωdt} + 1)/(e^{ωdt} − 1)`, checked.
//!
//! A plan ends, the robot does not: after the plan's last sample the
//! simulation goes on for a settling time ([`DEFAULT_SETTLE_TIME`] = 2 s, a
//! parameter) with the last sample's reference and polygon held, so that a
//! push late in the plan is judged on whether the robot recovers, not on how
//! much plan is left. Holding is consistent when the plan ends at rest with
//! ξ_d on p_d (the analytic generators do); otherwise the zero push does not
//! recover and [`largest_push`] says so. The desired CoM, which the
//! controller does not use, is continued as the CoM under the held capture
//! point, `x_d = ξ_d + (x_d,end − ξ_d,end) e^{−ωt}`, for the deviation.
//!
//! The simulation starts on the plan, `x_0 = x_d,0`,
//! `ẋ_0 = ω(ξ_d,0 − x_d,0)`. The push, an impulse `J` \[N·s\] along a
//! horizontal unit direction `u` at sample `k_p`, adds `Δv = (J/m) u` to the
//! CoM velocity at that sample, before the controller measures it (the
//! capture point jumps by `Δv/ω`).
//!
//! # Outcomes, precisely
//!
//! - **Fell** at sample j: ξ_j is more than [`LOST_TOLERANCE`] outside the
//!   convex hull of the support polygons of samples j to the end. From then
//!   on no realisable ZMP can bring it back: for a convex set H holding
//!   every future ZMP, `ξ̇ = ω(ξ − p)` makes the distance from ξ to H grow
//!   at least as `e^{ωt}`. The simulation stops there.
//! - **Recovered**: not fallen, and the error `|ξ − ξ_d|` is at most the
//!   tolerance ([`RECOVERY_TOLERANCE`] = 1 mm by default) from some sample
//!   on until the end of the settling time (that sample is reported; it may
//!   lie past the plan's last sample).
//! - **Not settled**: neither — the error at the end of the settling time is
//!   above the tolerance although ξ is still catchable (e.g. stuck on an
//!   edge).
//!
//! Reported with it: the time the commanded ZMP was saturated (samples whose
//! ramp had to be clipped by more than [`SATURATION_TOLERANCE`], times dt),
//! the largest CoM deviation `|x − x_d|` and the final capture-point error
//! (at the last simulated sample).
//!
//! # The largest push
//!
//! [`largest_push`] bisects on J at a given sample and direction: the zero
//! push must recover; the upper bound starts at `m ω D` (the push that moves
//! ξ by the polygon's diameter D) and doubles until it fails (at most
//! [`MAX_DOUBLINGS`] times); then bisection until the bracket is within
//! [`BISECTION_TOLERANCE`] = 1e-3 of its upper end (at most
//! [`MAX_BISECTIONS`] steps). Recovery is assumed monotonic in J along a
//! direction (true for a standing robot; along a walk a larger push can in
//! principle be rescued by a later step, and the bisection then finds one
//! boundary). For a robot standing still with its ZMP and ξ at the centre
//! of a polygon whose edge is d away, the limit is `J* = m ω d`: ξ pushed
//! past the edge is lost, and short of it the ZMP on the edge pulls it back
//! (the tests check this). The finite settling time makes the bisected limit
//! a little smaller: a ξ that starts ε inside the edge needs `ln(d/ε)/ω` to
//! come back, so 2 s at ω ≈ 3.5 s⁻¹ costs `ε/d ≈ e^{−7}` ≈ 1e-3 of it at
//! most, and less the more plan is left after the push.
//!
//! Units: metres, seconds, kilograms, newton-seconds; ω and k in 1/s.

use super::polygon::{GEOMETRY_TOLERANCE, closest_point, convex_hull, is_strictly_convex_ccw, margin};
use crate::cancel::{Cancel, Cancelled};
use crate::gait::pendulum::evaluate;
use crate::gait::plan::GaitPattern;
use crate::gait::timeline::MAX_SAMPLES;
use crate::gait::zmp_qp::SupportSchedule;
use nalgebra::Point2;
use std::fmt;

/// Default gain k = 3ω, per unit ω: the ZMP feedback gain `1 + k/ω` is 4
/// (the proportional DCM gain of mc_rtc's LIPM stabilizer example for the
/// JVRC-1 humanoid, which adds integral and derivative terms we do not
/// have). The error then decays with time constant 1/(3ω) ≈ 0.1 s at
/// ω ≈ 3.5 s⁻¹, a third of the pendulum's own, while the discrete loop
/// stays far from its stability limit (k < ≈ 2/dt = 400 s⁻¹ at 5 ms).
pub const DEFAULT_GAIN_PER_OMEGA: f64 = 3.0;

/// Default recovery tolerance on `|ξ − ξ_d|` \[m\]: 1 mm, far below any
/// sole dimension and far above the error of a tracked plan without a push
/// (round-off, below 1e-9 m on the FORREST walk of the tests).
pub const RECOVERY_TOLERANCE: f64 = 1e-3;

/// How far \[m\] outside the hull of the remaining polygons ξ must be to
/// count as lost: 1 nm, above round-off and far below any real margin.
pub const LOST_TOLERANCE: f64 = 1e-9;

/// How far \[m\] the commanded ZMP must be moved by clipping for the sample
/// to count as saturated: 1 nm (a plan's ZMP on an edge is not saturation).
pub const SATURATION_TOLERANCE: f64 = 1e-9;

/// Default settling time after the plan's end \[s\]: 2 s, about 7 time
/// constants 1/ω of a 0.8 m pendulum (e^{−7} ≈ 1e-3).
pub const DEFAULT_SETTLE_TIME: f64 = 2.0;

/// Relative width of the final bisection bracket.
pub const BISECTION_TOLERANCE: f64 = 1e-3;

/// Cap on the doublings of the upper bound (2⁶⁰ times the first guess).
pub const MAX_DOUBLINGS: usize = 60;

/// Cap on the bisection steps (2⁻⁶⁰ of the bracket; 1e-3 needs 10).
pub const MAX_BISECTIONS: usize = 60;

/// A plan to push: desired CoM, capture point and ZMP per sample, the
/// support polygons, and the remaining-support hulls the fall test uses.
#[derive(Debug, Clone, PartialEq)]
pub struct PushPlan {
    com: Vec<[f64; 2]>,
    capture_point: Vec<[f64; 2]>,
    zmp: Vec<[f64; 2]>,
    polygons: Vec<Vec<Point2<f64>>>,
    polygon_of_sample: Vec<usize>,
    /// Hull of the polygons of samples k.. (index per sample into `reach`).
    reach_of_sample: Vec<usize>,
    reach: Vec<Vec<Point2<f64>>>,
    dt: f64,
    omega: f64,
}

/// The controller and the robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushController {
    /// Capture-point gain k \[1/s\], > 0 (default [`DEFAULT_GAIN_PER_OMEGA`]·ω).
    pub gain: f64,
    /// Robot mass \[kg\], > 0.
    pub mass: f64,
    /// Recovery tolerance on `|ξ − ξ_d|` \[m\], > 0 (default [`RECOVERY_TOLERANCE`]).
    pub tolerance: f64,
    /// Time simulated after the plan's end with its last reference held
    /// \[s\], ≥ 0 (default [`DEFAULT_SETTLE_TIME`]).
    pub settle_time: f64,
}

impl PushController {
    /// The default controller for pendulum constant `omega` \[1/s\] and a
    /// robot of `mass` \[kg\].
    pub fn new(omega: f64, mass: f64) -> PushController {
        PushController {
            gain: DEFAULT_GAIN_PER_OMEGA * omega,
            mass,
            tolerance: RECOVERY_TOLERANCE,
            settle_time: DEFAULT_SETTLE_TIME,
        }
    }
}

/// A push: an impulse along a horizontal direction at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    /// Impulse J \[N·s\], ≥ 0.
    pub impulse: f64,
    /// Direction in the world x–y plane (any length > 0; normalised).
    pub direction: [f64; 2],
    /// The sample at which it lands.
    pub sample: usize,
}

/// How a push test ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PushOutcome {
    /// The error is within the tolerance from `settled` to the end.
    Recovered {
        /// First sample from which the error stays within the tolerance.
        settled: usize,
    },
    /// The plan ended with the error above the tolerance, ξ still catchable.
    NotSettled,
    /// ξ left the hull of the remaining support at `sample`: lost for good.
    Fell {
        /// The sample.
        sample: usize,
    },
}

/// What a push test reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushReport {
    /// How it ended.
    pub outcome: PushOutcome,
    /// Time the commanded ZMP was clipped to the polygon \[s\].
    pub saturation_time: f64,
    /// The first saturated sample.
    pub first_saturated: Option<usize>,
    /// Largest `|x − x_d|` \[m\] and its sample.
    pub max_com_deviation: (f64, usize),
    /// `|ξ − ξ_d|` at the last simulated sample \[m\].
    pub final_error: f64,
    /// The last simulated sample (the end of the settling time unless it
    /// fell; samples from [`PushPlan::samples`] on are the settling time).
    pub last_sample: usize,
}

impl PushReport {
    /// True when it recovered.
    pub fn recovered(&self) -> bool {
        matches!(self.outcome, PushOutcome::Recovered { .. })
    }
}

/// The simulated motion, per sample up to the last simulated one
/// (settling samples included).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PushTrace {
    /// CoM \[m\].
    pub com: Vec<[f64; 2]>,
    /// Capture point \[m\].
    pub capture_point: Vec<[f64; 2]>,
    /// The realised (clipped) ZMP at the start of each sample \[m\] (the
    /// last simulated sample has none: the simulation ends there).
    pub zmp: Vec<[f64; 2]>,
    /// Whether each sample's commanded ZMP was clipped.
    pub saturated: Vec<bool>,
}

/// The largest survivable push at one sample along one direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushLimit {
    /// The largest impulse found to recover \[N·s\].
    pub impulse: f64,
    /// The smallest impulse found to fail \[N·s\].
    pub failing: f64,
    /// Simulations run.
    pub evaluations: usize,
    /// The report at `impulse`.
    pub at_limit: PushReport,
    /// The report at `failing`.
    pub beyond: PushReport,
}

/// What is wrong with an input, or why no limit was found.
#[derive(Debug, Clone, PartialEq)]
pub enum PushError {
    /// A per-sample series has the wrong length (`expected` = the CoM's).
    Length {
        /// `"capture_point"`, `"zmp"` or `"polygon_of_sample"`.
        field: &'static str,
        /// Samples of the CoM series.
        expected: usize,
        /// Samples given.
        got: usize,
    },
    /// Fewer than two samples.
    TooFewSamples {
        /// Samples given.
        samples: usize,
    },
    /// A number is NaN or infinite, at a sample if it is a series.
    NonFinite {
        /// The input.
        field: &'static str,
        /// The sample, for a series.
        sample: Option<usize>,
    },
    /// A parameter is out of range.
    Parameter {
        /// Which.
        name: PushParam,
        /// The value given.
        value: f64,
        /// What it must be.
        requirement: &'static str,
    },
    /// `polygon_of_sample[sample]` is not a polygon index.
    PolygonIndex {
        /// The sample.
        sample: usize,
        /// The index given.
        index: usize,
        /// How many polygons there are.
        polygons: usize,
    },
    /// A polygon in use is not finite, strictly convex and counter-clockwise.
    InvalidPolygon {
        /// Its index.
        polygon: usize,
    },
    /// The gain makes the sampled loop unstable.
    Gain {
        /// The gain given \[1/s\].
        value: f64,
        /// The largest stable gain at this ω and dt \[1/s\].
        max: f64,
    },
    /// The push sample is past the plan.
    PushSample {
        /// The sample given.
        sample: usize,
        /// Samples in the plan.
        samples: usize,
    },
    /// The push direction is zero or not finite.
    Direction,
    /// Without a push the plan does not recover: no limit to bisect.
    NominalNotRecovered(PushReport),
    /// Even the largest impulse tried recovers \[N·s\].
    NoFailingPush {
        /// The largest impulse tried.
        impulse: f64,
    },
    /// The caller's [`Cancel`] was set.
    Cancelled,
}

impl From<Cancelled> for PushError {
    fn from(_: Cancelled) -> Self {
        Self::Cancelled
    }
}

impl fmt::Display for PushError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Length { field, expected, got } => write!(f, "{field} has {got} samples, the CoM {expected}"),
            Self::TooFewSamples { samples } => write!(f, "a push test needs at least 2 samples, got {samples}"),
            Self::NonFinite { field, sample: Some(k) } => write!(f, "{field} is not finite at sample {k}"),
            Self::NonFinite { field, sample: None } => write!(f, "{field} is not finite"),
            Self::Parameter { name, value, requirement } => write!(f, "{name} must be {requirement}, got {value}"),
            Self::PolygonIndex { sample, index, polygons } => {
                write!(f, "polygon_of_sample[{sample}] = {index}, but there are {polygons} polygons")
            }
            Self::InvalidPolygon { polygon } => {
                write!(f, "polygon {polygon} is not finite, strictly convex and counter-clockwise")
            }
            Self::Gain { value, max } => {
                write!(f, "the gain {value} 1/s makes the sampled loop unstable; it must be below {max} 1/s")
            }
            Self::PushSample { sample, samples } => {
                write!(f, "the push sample {sample} is past the plan ({samples} samples)")
            }
            Self::Direction => write!(f, "the push direction must be finite and non-zero"),
            Self::NominalNotRecovered(r) => write!(
                f,
                "the plan does not recover without a push (final capture-point error {} m): no limit to bisect",
                r.final_error
            ),
            Self::NoFailingPush { impulse } => write!(f, "even an impulse of {impulse} N·s recovers"),
            Self::Cancelled => Cancelled.fmt(f),
        }
    }
}

impl std::error::Error for PushError {}

fn finite2(series: &[[f64; 2]], field: &'static str) -> Result<(), PushError> {
    match series.iter().position(|p| !(p[0].is_finite() && p[1].is_finite())) {
        Some(k) => Err(PushError::NonFinite { field, sample: Some(k) }),
        None => Ok(()),
    }
}

/// A parameter of a push test, for an error that names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PushParam {
    /// The sample period.
    Dt,
    /// The pendulum's ω.
    Omega,
    /// [`PushController::gain`].
    Gain,
    /// [`PushController::mass`].
    Mass,
    /// [`PushController::tolerance`].
    Tolerance,
    /// [`PushController::settle_time`].
    SettleTime,
    /// [`Push::impulse`].
    Impulse,
}

impl std::fmt::Display for PushParam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Dt => "dt",
            Self::Omega => "omega",
            Self::Gain => "gain",
            Self::Mass => "mass",
            Self::Tolerance => "tolerance",
            Self::SettleTime => "settle_time",
            Self::Impulse => "impulse",
        })
    }
}

fn positive(name: PushParam, value: f64) -> Result<(), PushError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PushError::Parameter { name, value, requirement: "finite and > 0" })
    }
}

impl PushPlan {
    /// A plan from per-sample desired CoM `com`, capture point
    /// `capture_point` and ZMP `zmp` (world x–y \[m\]), the support polygons
    /// with their index per sample (`support`), the sample period `dt`
    /// \[s\] and the pendulum constant `omega` \[1/s\]. Checks everything and
    /// precomputes the hulls of the remaining support.
    pub fn new<P: AsRef<[Point2<f64>]>>(
        com: &[[f64; 2]],
        capture_point: &[[f64; 2]],
        zmp: &[[f64; 2]],
        support: &SupportSchedule<P>,
        dt: f64,
        omega: f64,
    ) -> Result<PushPlan, PushError> {
        let n = com.len();
        if n < 2 {
            return Err(PushError::TooFewSamples { samples: n });
        }
        for (field, got) in [
            ("capture_point", capture_point.len()),
            ("zmp", zmp.len()),
            ("polygon_of_sample", support.polygon_of_sample.len()),
        ] {
            if got != n {
                return Err(PushError::Length { field, expected: n, got });
            }
        }
        finite2(com, "com")?;
        finite2(capture_point, "capture_point")?;
        finite2(zmp, "zmp")?;
        positive(PushParam::Dt, dt)?;
        positive(PushParam::Omega, omega)?;
        let count = support.polygons.len();
        let mut used = vec![false; count];
        for (sample, &index) in support.polygon_of_sample.iter().enumerate() {
            let Some(u) = used.get_mut(index) else {
                return Err(PushError::PolygonIndex { sample, index, polygons: count });
            };
            *u = true;
        }
        for (i, polygon) in support.polygons.iter().enumerate() {
            let polygon = polygon.as_ref();
            let finite = polygon.iter().all(|p| p.x.is_finite() && p.y.is_finite());
            if used[i] && !(finite && is_strictly_convex_ccw(polygon)) {
                return Err(PushError::InvalidPolygon { polygon: i });
            }
        }
        // Hulls of the remaining support, built backwards once per change
        // of polygon.
        let mut reach: Vec<Vec<Point2<f64>>> = Vec::new();
        let mut reach_of_sample = vec![0; n];
        let mut points: Vec<Point2<f64>> = Vec::new();
        let mut previous = None;
        for k in (0..n).rev() {
            let index = support.polygon_of_sample[k];
            if previous != Some(index) {
                points.extend_from_slice(support.polygons[index].as_ref());
                let hull = convex_hull(&points);
                points.clone_from(&hull);
                reach.push(hull);
                previous = Some(index);
            }
            reach_of_sample[k] = reach.len() - 1;
        }
        Ok(PushPlan {
            com: com.to_vec(),
            capture_point: capture_point.to_vec(),
            zmp: zmp.to_vec(),
            polygons: support.polygons.iter().map(|p| p.as_ref().to_vec()).collect(),
            polygon_of_sample: support.polygon_of_sample.to_vec(),
            reach_of_sample,
            reach,
            dt,
            omega,
        })
    }

    /// The plan of a solved gait: its CoM, capture point, reference ZMP and
    /// support polygon per phase, with pendulum constant `omega` \[1/s\]
    /// (`SolvedGait::omega`). The capture point is `c + ċ/ω` of the
    /// pattern's CoM, so it is consistent with the CoM for any generator;
    /// the analytic generators' reference ZMP is the one their CoM realises.
    pub fn from_pattern(pattern: &GaitPattern, omega: f64) -> Result<PushPlan, PushError> {
        let com: Vec<[f64; 2]> = pattern.com.pos.iter().map(|c| [c[0], c[1]]).collect();
        let polygon_of_sample: Vec<usize> =
            pattern.timeline.phases.iter().enumerate().flat_map(|(i, p)| std::iter::repeat_n(i, p.len())).collect();
        let support = SupportSchedule { polygons: &pattern.polygons, polygon_of_sample: &polygon_of_sample };
        PushPlan::new(&com, &pattern.capture_point, &pattern.zmp_reference, &support, pattern.timeline.dt, omega)
    }

    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.com.len()
    }

    /// Pendulum constant ω \[1/s\].
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// Sample period \[s\].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The largest stable gain k \[1/s\] of the sampled loop (see the module doc).
    pub fn max_gain(&self) -> f64 {
        let a = (self.omega * self.dt).exp();
        self.omega * ((a + 1.0) / (a - 1.0) - 1.0)
    }

    fn check_controller(&self, controller: &PushController) -> Result<(), PushError> {
        positive(PushParam::Gain, controller.gain)?;
        positive(PushParam::Mass, controller.mass)?;
        positive(PushParam::Tolerance, controller.tolerance)?;
        let settle = controller.settle_time / self.dt;
        if !(controller.settle_time >= 0.0 && settle <= MAX_SAMPLES as f64) {
            return Err(PushError::Parameter {
                name: PushParam::SettleTime,
                value: controller.settle_time,
                requirement: "≥ 0 and at most MAX_SAMPLES samples",
            });
        }
        let max = self.max_gain();
        if controller.gain >= max {
            return Err(PushError::Gain { value: controller.gain, max });
        }
        Ok(())
    }

    fn direction(direction: [f64; 2]) -> Result<[f64; 2], PushError> {
        let norm = direction[0].hypot(direction[1]);
        if !(norm.is_finite() && norm > 0.0) {
            return Err(PushError::Direction);
        }
        Ok([direction[0] / norm, direction[1] / norm])
    }

    fn check_push(&self, controller: &PushController, push: &Push) -> Result<[f64; 2], PushError> {
        self.check_controller(controller)?;
        if !(push.impulse.is_finite() && push.impulse >= 0.0) {
            return Err(PushError::Parameter {
                name: PushParam::Impulse,
                value: push.impulse,
                requirement: "finite and ≥ 0",
            });
        }
        if push.sample >= self.samples() {
            return Err(PushError::PushSample { sample: push.sample, samples: self.samples() });
        }
        let u = Self::direction(push.direction)?;
        let dv = [0, 1].map(|i| push.impulse / controller.mass * u[i]);
        if !(dv[0].is_finite() && dv[1].is_finite()) {
            return Err(PushError::Parameter {
                name: PushParam::Impulse,
                value: push.impulse,
                requirement: "J/m finite",
            });
        }
        Ok(dv)
    }

    /// The simulation of the module doc with velocity change `dv` at
    /// `push_sample`, writing the motion into `trace` if given; polls
    /// `cancel` at every sample.
    fn run(
        &self,
        controller: &PushController,
        dv: [f64; 2],
        push_sample: usize,
        mut trace: Option<&mut PushTrace>,
        cancel: &Cancel,
    ) -> Result<PushReport, Cancelled> {
        let (w, dt, n) = (self.omega, self.dt, self.samples());
        // Checked: at most MAX_SAMPLES settling samples.
        let total = n + (controller.settle_time / dt).round() as usize;
        let c = 1.0 + controller.gain / w;
        let mut x = self.com[0];
        let mut v = [0, 1].map(|i| w * (self.capture_point[0][i] - self.com[0][i]));
        let mut saturated_samples = 0usize;
        let mut first_saturated = None;
        let mut max_dev = (0.0f64, 0usize);
        let mut last_over: Option<usize> = None;
        let mut error = 0.0;
        let mut fell = None;
        let mut last = total - 1;
        for k in 0..total {
            cancel.check()?;
            if k == push_sample {
                v = [v[0] + dv[0], v[1] + dv[1]];
            }
            // Past the plan, its last sample is held.
            let (r, r_next) = (k.min(n - 1), (k + 1).min(n - 1));
            let xi = [x[0] + v[0] / w, x[1] + v[1] / w];
            let e = [xi[0] - self.capture_point[r][0], xi[1] - self.capture_point[r][1]];
            error = e[0].hypot(e[1]);
            // Written so that a NaN error also counts as over.
            let within = error <= controller.tolerance;
            if !within {
                last_over = Some(k);
            }
            // Past the plan the desired CoM follows the held capture point,
            // ẋ_d = ω(ξ_d − x_d): x_d = ξ_d + (x_d,end − ξ_d,end) e^{−ω t}.
            let com_ref = if k < n {
                self.com[k]
            } else {
                let decay = (-w * (k - (n - 1)) as f64 * dt).exp();
                let (c_end, xi_end) = (self.com[n - 1], self.capture_point[n - 1]);
                [0, 1].map(|i| xi_end[i] + (c_end[i] - xi_end[i]) * decay)
            };
            let dev = (x[0] - com_ref[0]).hypot(x[1] - com_ref[1]);
            if dev > max_dev.0 {
                max_dev = (dev, k);
            }
            if let Some(t) = trace.as_deref_mut() {
                t.com.push(x);
                t.capture_point.push(xi);
            }
            let lost = margin(&Point2::from(xi), &self.reach[self.reach_of_sample[r]])
                .is_none_or(|m| m.distance < -LOST_TOLERANCE || m.distance.is_nan());
            if lost {
                fell = Some(k);
                last = k;
                break;
            }
            if k + 1 == total {
                break;
            }
            // The commanded ZMP ramp over [k, k + 1), clipped to sample k's polygon.
            let polygon = &self.polygons[self.polygon_of_sample[r]];
            let ends = [self.zmp[r], self.zmp[r_next]].map(|p| Point2::new(p[0] + c * e[0], p[1] + c * e[1]));
            let clipped = ends.map(|p| closest_point(&p, polygon).unwrap_or(p));
            let saturated = (0..2).any(|i| (clipped[i] - ends[i]).norm() > SATURATION_TOLERANCE);
            if saturated {
                saturated_samples += 1;
                first_saturated.get_or_insert(k);
            }
            if let Some(t) = trace.as_deref_mut() {
                t.zmp.push([clipped[0].x, clipped[0].y]);
                t.saturated.push(saturated);
            }
            for axis in 0..2 {
                let (p0, p1) = (clipped[0][axis], clipped[1][axis]);
                let s = evaluate(w, p0, (p1 - p0) / dt, x[axis], v[axis], dt);
                (x[axis], v[axis]) = (s.x, s.v);
            }
        }
        let outcome = match (fell, last_over) {
            (Some(sample), _) => PushOutcome::Fell { sample },
            (None, Some(k)) if k + 1 >= total => PushOutcome::NotSettled,
            (None, over) => PushOutcome::Recovered { settled: over.map_or(0, |k| k + 1) },
        };
        Ok(PushReport {
            outcome,
            saturation_time: saturated_samples as f64 * dt,
            first_saturated,
            max_com_deviation: max_dev,
            final_error: error,
            last_sample: last,
        })
    }
}

/// Pushes the plan once (see the module doc), polling `cancel` at every
/// sample. Allocates nothing.
pub fn simulate_push(
    plan: &PushPlan,
    controller: &PushController,
    push: &Push,
    cancel: &Cancel,
) -> Result<PushReport, PushError> {
    let dv = plan.check_push(controller, push)?;
    Ok(plan.run(controller, dv, push.sample, None, cancel)?)
}

/// [`simulate_push`] also writing the motion into `trace` (cleared first);
/// allocates only if its buffers are too small.
pub fn simulate_push_to(
    plan: &PushPlan,
    controller: &PushController,
    push: &Push,
    trace: &mut PushTrace,
    cancel: &Cancel,
) -> Result<PushReport, PushError> {
    let dv = plan.check_push(controller, push)?;
    trace.com.clear();
    trace.capture_point.clear();
    trace.zmp.clear();
    trace.saturated.clear();
    Ok(plan.run(controller, dv, push.sample, Some(trace), cancel)?)
}

/// The largest push at `sample` along `direction` that the plan survives,
/// by bisection (see the module doc). Every simulation polls `cancel` at
/// every sample, so a cancel is seen within one sample whichever of the up
/// to 2 + [`MAX_DOUBLINGS`] + [`MAX_BISECTIONS`] simulations runs.
pub fn largest_push(
    plan: &PushPlan,
    controller: &PushController,
    sample: usize,
    direction: [f64; 2],
    cancel: &Cancel,
) -> Result<PushLimit, PushError> {
    let push = |impulse| Push { impulse, direction, sample };
    let nominal = simulate_push(plan, controller, &push(0.0), cancel)?;
    if !nominal.recovered() {
        return Err(PushError::NominalNotRecovered(nominal));
    }
    let polygon = &plan.polygons[plan.polygon_of_sample[sample]];
    let diameter =
        polygon.iter().flat_map(|a| polygon.iter().map(move |b| (a - b).norm())).fold(GEOMETRY_TOLERANCE, f64::max);
    let mut evaluations = 1;
    let (mut lo, mut at_lo) = (0.0, nominal);
    let mut hi = controller.mass * plan.omega * diameter;
    let mut at_hi = simulate_push(plan, controller, &push(hi), cancel)?;
    evaluations += 1;
    let mut doublings = 0;
    while at_hi.recovered() {
        if doublings == MAX_DOUBLINGS {
            return Err(PushError::NoFailingPush { impulse: hi });
        }
        (lo, at_lo) = (hi, at_hi);
        hi *= 2.0;
        at_hi = simulate_push(plan, controller, &push(hi), cancel)?;
        evaluations += 1;
        doublings += 1;
    }
    for _ in 0..MAX_BISECTIONS {
        if hi - lo <= BISECTION_TOLERANCE * hi {
            break;
        }
        let mid = 0.5 * (lo + hi);
        let r = simulate_push(plan, controller, &push(mid), cancel)?;
        evaluations += 1;
        if r.recovered() {
            (lo, at_lo) = (mid, r);
        } else {
            (hi, at_hi) = (mid, r);
        }
    }
    Ok(PushLimit { impulse: lo, failing: hi, evaluations, at_limit: at_lo, beyond: at_hi })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::extended_capture_point::EcpParams;
    use crate::gait::footsteps::WalkParameters;
    use crate::gait::solve::{GaitSettings, Generator, SolvedGait, solve};

    /// A robot standing still for `seconds` with CoM, ξ and ZMP at the
    /// centre of a square foot of half-size `d`.
    fn standing(d: f64, seconds: f64, dt: f64, omega: f64) -> PushPlan {
        let n = (seconds / dt).round() as usize;
        let square = [vec![Point2::new(-d, -d), Point2::new(d, -d), Point2::new(d, d), Point2::new(-d, d)]];
        let zeros = vec![[0.0; 2]; n];
        let index = vec![0; n];
        PushPlan::new(
            &zeros,
            &zeros,
            &zeros,
            &SupportSchedule { polygons: &square, polygon_of_sample: &index },
            dt,
            omega,
        )
        .unwrap()
    }

    /// FORREST walking Zhu & Thomas 2023's 4 steps of 0.2 m, feet 0.24 m apart, CoM
    /// 0.7 m, extended capture point, 5 ms samples.
    fn forrest_walk() -> SolvedGait {
        let model = crate::model::presets::preset("forrest").unwrap();
        let settings = GaitSettings {
            dt: 0.005,
            com_height: 0.7,
            step_height: 0.05,
            gravity: crate::STANDARD_GRAVITY,
            generator: Generator::ExtendedCapturePoint(EcpParams::default(), None),
        };
        solve(model, &WalkParameters::straight(4, 0.2, 0.24).plan(), &settings, Cancel::never()).unwrap()
    }

    /// Standing still (30 kg, CoM 0.8 m, ω = √(9.80665/0.8) = 3.5012 s⁻¹,
    /// square foot of half-size d = 0.1 m), pushed forward at 0.5 s: the
    /// limit is ξ reaching the front edge, J* = m ω d = 10.504 N·s; along
    /// the diagonal it is the corner, √2 m ω d. Tolerance 2e-3 relative:
    /// the bisection's 1e-3 plus the finite horizon (a ξ that starts ε
    /// inside the edge needs ln(d/ε)/ω to come back; with 3.5 s left
    /// ε/d ≈ e^{−12}).
    #[test]
    fn standing_limit_is_m_omega_d() {
        let omega = (crate::STANDARD_GRAVITY / 0.8).sqrt();
        let plan = standing(0.1, 4.0, 0.005, omega);
        let ctrl = PushController::new(omega, 30.0);
        let expected = 30.0 * omega * 0.1;
        let limit = largest_push(&plan, &ctrl, 100, [1.0, 0.0], Cancel::never()).unwrap();
        assert!(((limit.impulse - expected) / expected).abs() < 2e-3, "{} vs {expected}", limit.impulse);
        assert!(limit.failing > limit.impulse && limit.failing - limit.impulse <= 1e-3 * limit.failing);
        let diagonal = largest_push(&plan, &ctrl, 100, [1.0, 1.0], Cancel::never()).unwrap();
        let expected = expected * 2f64.sqrt();
        assert!(((diagonal.impulse - expected) / expected).abs() < 2e-3, "{} vs {expected}", diagonal.impulse);
    }

    /// Standing, a push of half the limit: ξ jumps by J/(mω) = 0.05 m, the
    /// commanded ZMP p_c = 4 · 0.05 = 0.2 m is beyond the edge (0.1 m), so it
    /// saturates at once; the error then decays, within 1 mm well before
    /// the end. A push 5 % past the limit falls.
    #[test]
    fn standing_push_saturates_then_recovers() {
        let omega = (crate::STANDARD_GRAVITY / 0.8).sqrt();
        let plan = standing(0.1, 4.0, 0.005, omega);
        let ctrl = PushController::new(omega, 30.0);
        let j = 0.5 * 30.0 * omega * 0.1;
        let mut trace = PushTrace::default();
        let r = simulate_push_to(
            &plan,
            &ctrl,
            &Push { impulse: j, direction: [1.0, 0.0], sample: 100 },
            &mut trace,
            Cancel::never(),
        )
        .unwrap();
        assert!(r.recovered() && r.final_error < 1e-6, "{r:?}");
        assert_eq!(r.first_saturated, Some(100));
        assert!(r.saturation_time > 0.0 && r.saturation_time < 1.0);
        assert!((trace.capture_point[100][0] - 0.05).abs() < 1e-12);
        assert!((trace.zmp[100][0] - 0.1).abs() < 1e-15 && trace.saturated[100]);
        assert_eq!(trace.com.len(), plan.samples() + 400, "2 s of settling at 5 ms");
        let over = simulate_push(
            &plan,
            &ctrl,
            &Push { impulse: 2.1 * j, direction: [1.0, 0.0], sample: 100 },
            Cancel::never(),
        )
        .unwrap();
        assert!(matches!(over.outcome, PushOutcome::Fell { .. }), "{over:?}");
    }

    /// FORREST's walk: without a push it tracks its own plan to round-off
    /// (1e-9 m: the first-order hold reproduces the piecewise-linear ZMP
    /// exactly) and never saturates; an enormous push (10⁴ N·s on 32.5 kg)
    /// falls at once; the bisected limit for a forward push at mid single
    /// support sits between the two, recovers at the limit and fails just
    /// past it.
    #[test]
    fn forrest_walk_zero_push_recovers_enormous_push_falls() {
        let solved = forrest_walk();
        let plan = PushPlan::from_pattern(&solved.pattern, solved.omega).unwrap();
        let mass = crate::model::presets::preset("forrest").unwrap().total_mass();
        let ctrl = PushController::new(solved.omega, mass);
        let k = solved.pattern.timeline.phases[3].start + 80;
        let none =
            simulate_push(&plan, &ctrl, &Push { impulse: 0.0, direction: [1.0, 0.0], sample: k }, Cancel::never())
                .unwrap();
        assert!(none.recovered() && none.final_error < 1e-9 && none.max_com_deviation.0 < 1e-9, "{none:?}");
        assert_eq!(none.saturation_time, 0.0);
        let huge =
            simulate_push(&plan, &ctrl, &Push { impulse: 1e4, direction: [1.0, 0.0], sample: k }, Cancel::never())
                .unwrap();
        assert_eq!(huge.outcome, PushOutcome::Fell { sample: k });
        let limit = largest_push(&plan, &ctrl, k, [1.0, 0.0], Cancel::never()).unwrap();
        assert!(limit.impulse > 0.0 && limit.failing < 1e4);
        assert!(limit.at_limit.recovered() && !limit.beyond.recovered());
        assert!(limit.failing - limit.impulse <= 1e-3 * limit.failing);
        let at = |j| {
            simulate_push(&plan, &ctrl, &Push { impulse: j, direction: [1.0, 0.0], sample: k }, Cancel::never())
                .unwrap()
        };
        assert!(at(0.5 * limit.impulse).recovered());
        assert!(!at(1.01 * limit.failing).recovered());
        assert!(limit.at_limit.saturation_time > 0.0);
        // Late in the plan (mid final double support, 0.5 s before its
        // end) the settling time judges recovery: 10 N·s forward recovers
        // after the plan's last sample.
        let late = solved.pattern.timeline.phases[8];
        let r = at_sample(&plan, &ctrl, late.start + late.len() / 2, 10.0);
        assert!(r.recovered() && r.last_sample >= plan.samples(), "{r:?}");
        assert!(matches!(r.outcome, PushOutcome::Recovered { settled } if settled >= plan.samples()));
    }

    fn at_sample(plan: &PushPlan, ctrl: &PushController, sample: usize, impulse: f64) -> PushReport {
        simulate_push(plan, ctrl, &Push { impulse, direction: [1.0, 0.0], sample }, Cancel::never()).unwrap()
    }

    #[test]
    fn bad_inputs_are_errors() {
        let omega = 3.5;
        let plan = standing(0.1, 1.0, 0.005, omega);
        let ctrl = PushController::new(omega, 30.0);
        let push = Push { impulse: 1.0, direction: [1.0, 0.0], sample: 10 };
        let err = |c: &PushController, p: &Push| simulate_push(&plan, c, p, Cancel::never()).unwrap_err();
        assert_eq!(err(&ctrl, &Push { sample: 200, ..push }), PushError::PushSample { sample: 200, samples: 200 });
        assert_eq!(err(&ctrl, &Push { direction: [0.0, 0.0], ..push }), PushError::Direction);
        assert!(matches!(
            err(&PushController { mass: -1.0, ..ctrl }, &push),
            PushError::Parameter { name: PushParam::Mass, .. }
        ));
        let max = plan.max_gain();
        assert!(max > 390.0 && max < 410.0, "{max}");
        assert!(matches!(err(&PushController { gain: 1e4, ..ctrl }, &push), PushError::Gain { .. }));
        let zeros = vec![[0.0; 2]; 3];
        let tri = [vec![Point2::new(0.0, 0.0), Point2::new(0.0, 1.0), Point2::new(1.0, 0.0)]]; // clockwise
        let schedule = SupportSchedule { polygons: &tri, polygon_of_sample: &[0, 0, 0] };
        assert_eq!(
            PushPlan::new(&zeros, &zeros, &zeros, &schedule, 0.01, omega),
            Err(PushError::InvalidPolygon { polygon: 0 })
        );
        let schedule = SupportSchedule { polygons: &tri, polygon_of_sample: &[0, 1, 0] };
        assert_eq!(
            PushPlan::new(&zeros, &zeros, &zeros, &schedule, 0.01, omega),
            Err(PushError::PolygonIndex { sample: 1, index: 1, polygons: 1 })
        );
    }
}
