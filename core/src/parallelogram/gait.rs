//! The static gait of Virgala et al. 2022 (§6.2 and §7, Fig. 10): the six phases of
//! a step, generated from step length, step height, base height, slope
//! and phase durations, solved for α, β, v_L, v_P at every sample so that
//! the CoG's vertical projection stays where the phase wants it and the
//! base stays level at a constant height.
//!
//! # The phases (Fig. 10's legend; the swing foot W, the stance foot S)
//!
//! ```text
//! 1  CoG over S (a hold: it is already there)       both feet down
//! 2  W rises to the step height h                   S alone
//! 3  W moves forward to beside S (legs vertical)    S alone, W at h
//! 4  W moves on to its landing point, down to h/2   S alone
//! 5  W lowers to the ground                         S alone
//! 6  the CoG moves over W, the new stance foot      both feet down
//! ```
//!
//! Every move is the quintic `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵` of its phase's
//! local time τ ∈ \[0, 1\], so position, rate and acceleration are
//! continuous and zero at every phase boundary: a static gait, slow and
//! without jerks. The figure gives neither the split of the descent
//! between phases 4 and 5 nor the foot's path; halving the height in
//! phase 4 and landing vertically in phase 5 (the sole comes down flat,
//! without sliding) is our reading.
//!
//! # Footsteps
//!
//! Both feet start side by side at x = 0 of the ground frame (along the
//! slope; z along its normal, origin at the initial left sole centre).
//! Step k (from 1) lands W at k·L, L the step length, ahead of S at
//! (k − 1)·L: the first step is half a stride (W starts beside S), the
//! others a whole one (W starts L behind). The first swing foot is a
//! parameter (the paper swings the left first).
//!
//! # What is solved at each sample
//!
//! The feet (x, z) in the ground frame and the CoG target x_T give
//! [`super::configuration`]'s inputs relative to the left sole:
//! `x_P = x_R − x_L`, `y_P = z_R − z_L`, `v_Z = H − z_L` (H the base
//! height above the ground plane), x_T − x_L, and the stance foot's sole
//! as the projection plane. In phases 2–5, x_T is the stance sole centre
//! (Fig. 15: "exactly in the middle above the foot"); in phase 6 it moves
//! to the new stance sole. The rates and accelerations of α, β, v_L, v_P
//! are central differences over the samples (O(dt²); the gait starts and
//! ends at rest), and the loads follow by [`mod@super::loads`].
//!
//! # Static stability
//!
//! The support polygon is the stance sole (single support) or the hull of
//! both (double support). The feet pass each other side by side and each
//! covers the robot's centre line ("overpassed" feet, §3): laterally the
//! CoG is always inside, and the check of the stability issue's support
//! polygon reduces to the sagittal interval: the margin is the distance
//! of the CoG's vertical projection to the nearer end of the soles in
//! contact, negative outside.
//!
//! # The base height
//!
//! The base height is an input of every sample's inverse kinematics (eq
//! 45), so it holds by construction; [`Gait::base_height_range`] measures
//! it back from the forward kinematics of the solved coordinates, which
//! is the honest check (on the preset it varies by less than 1e-16 m).
//!
//! Units: metres, radians, seconds; the slope > 0 uphill (the paper's −φ).

use super::error::{ParallelogramError, Quantity, check_slope, checked, finite};
use super::forward::{Coordinates, FramePoints, Joint, SagittalPoint};
use super::loads::{Contact, Loads, loads};
use super::model::{PRESET_BASE_HEIGHT_M, ParallelogramModel};
use super::slope::{Configuration, ConfigurationInput, Method, configuration};
use crate::cancel::Cancel;
use crate::model::Side;

/// Most samples in one gait.
pub const MAX_GAIT_SAMPLES: usize = 100_000;
/// Most steps in one gait.
pub const MAX_GAIT_STEPS: usize = 100;

/// What a gait is generated from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitParams {
    /// L: how far each landing foot ends ahead of the stance foot \[m\], > 0.
    pub step_length: f64,
    /// h: the swing foot's lift above the ground \[m\], > 0.
    pub step_height: f64,
    /// H: the base (point Z) above the ground plane, along its normal \[m\].
    pub base_height: f64,
    /// The slope in the walking direction \[rad\], > 0 uphill, |slope| < π/2.
    pub slope: f64,
    /// Number of steps, 1 to [`MAX_GAIT_STEPS`].
    pub steps: usize,
    /// The foot that swings first (the paper's: the left).
    pub first_swing: Side,
    /// Durations of phases 1–6 \[s\]: phases 1 and 6 ≥ 0, phases 2–5 > 0.
    pub phase_durations: [f64; 6],
    /// Sample period \[s\], > 0, at most [`MAX_GAIT_SAMPLES`] samples.
    pub dt: f64,
    /// How each sample's configuration is solved.
    pub method: Method,
}

impl GaitParams {
    /// A gait for the preset: 40 mm steps 20 mm high at its standing base
    /// height, 11 s a step (1, 2, 2, 2, 2, 2 s: the paper's step takes about
    /// ten seconds, its peak ankle torque comes "within 9.95 s"; 2 s for
    /// the lift keeps the L12 below its 25 mm/s no-load speed), two steps
    /// swinging the left foot first, on flat ground, 50 samples a second,
    /// the two-pass method.
    pub fn preset() -> GaitParams {
        GaitParams {
            step_length: 0.04,
            step_height: 0.02,
            base_height: PRESET_BASE_HEIGHT_M,
            slope: 0.0,
            steps: 2,
            first_swing: Side::Left,
            phase_durations: [1.0, 2.0, 2.0, 2.0, 2.0, 2.0],
            dt: 0.02,
            method: Method::TwoPass,
        }
    }

    /// One step's duration \[s\].
    pub fn step_duration(&self) -> f64 {
        self.phase_durations.iter().sum()
    }

    /// The number of samples: the gait's duration in whole `dt`s, plus the
    /// first (the last sample is at the end exactly).
    pub fn sample_count(&self) -> usize {
        let total = self.step_duration() * self.steps as f64;
        (total / self.dt - 1e-9).ceil().max(0.0) as usize + 1
    }

    /// Checks every parameter (what [`gait`] does first).
    pub fn check(&self) -> Result<(), ParallelogramError> {
        let above_zero = [0.0, f64::MAX];
        checked(self.step_length, Quantity::StepLength, above_zero, |x| x > 0.0)?;
        checked(self.step_height, Quantity::StepHeight, above_zero, |x| x > 0.0)?;
        finite(self.base_height, Quantity::BaseHeight)?;
        check_slope(self.slope)?;
        let steps = [1.0, MAX_GAIT_STEPS as f64];
        checked(self.steps as f64, Quantity::Steps, steps, |n| n >= steps[0] && n <= steps[1])?;
        for (i, &d) in self.phase_durations.iter().enumerate() {
            // Phases 1 and 6 may be skipped; the foot's moves take time.
            checked(d, Quantity::PhaseDuration, above_zero, |d| if i == 0 || i == 5 { d >= 0.0 } else { d > 0.0 })?;
        }
        checked(self.dt, Quantity::Dt, above_zero, |x| x > 0.0)?;
        let total = self.step_duration() * self.steps as f64;
        let dt_range = [total / (MAX_GAIT_SAMPLES - 1) as f64, f64::MAX];
        // total and dt are finite and > 0: the ratio is a number or +∞.
        checked(self.dt, Quantity::Dt, dt_range, |dt| total / dt < MAX_GAIT_SAMPLES as f64)?;
        Ok(())
    }
}

/// One sample of a gait.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitSample {
    /// Time \[s\].
    pub t: f64,
    /// The step, from 1.
    pub step: usize,
    /// The phase of Fig. 10, 1–6.
    pub phase: u8,
    /// The feet on the ground.
    pub contact: Contact,
    /// The stance foot of this step (in phases 1 and 6 too).
    pub stance: Side,
    /// The sole centres in the ground frame, left and right \[m\].
    pub feet: [SagittalPoint; 2],
    /// Where the CoG's projection should be, along the ground \[m\].
    pub target: f64,
    /// What was solved, relative to the left sole.
    pub input: ConfigurationInput,
    /// The solved configuration (its pose relative to the left sole).
    pub configuration: Configuration,
    /// α̇, β̇, v̇_L, v̇_P \[rad/s, m/s\].
    pub rates: Coordinates,
    /// α̈, β̈, v̈_L, v̈_P \[rad/s², m/s²\].
    pub accelerations: Coordinates,
    /// Every point in the ground frame \[m\].
    pub ground: FramePoints,
    /// Every point in the gravity frame (same origin, x horizontal) \[m\].
    pub gravity: FramePoints,
    /// The CoG's vertical projection on the ground, along it \[m\].
    pub cog_projection: f64,
    /// The soles in contact along the ground, rear and front ends \[m\].
    pub support: [f64; 2],
    /// Signed distance of the projection to the nearer end \[m\] (< 0 outside).
    pub margin: f64,
    /// The actuator loads.
    pub loads: Loads,
}

/// A generated gait.
#[derive(Debug, Clone, PartialEq)]
pub struct Gait {
    /// The samples, every `dt` from 0 to the end.
    pub samples: Vec<GaitSample>,
    /// The base's height above the ground plane, measured back from the
    /// forward kinematics: \[lowest, highest\] \[m\].
    pub base_height_range: [f64; 2],
    /// The smallest margin \[m\] and its sample.
    pub min_margin: (f64, usize),
    /// The largest |CoG projection − target| \[m\] and its sample.
    pub max_cog_deviation: (f64, usize),
    /// The largest friction coefficient the feet need.
    pub max_friction_needed: f64,
}

fn smooth(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

/// Where a time falls: step (from 1), phase (1–6), local τ ∈ \[0, 1\].
fn locate(params: &GaitParams, t: f64) -> (usize, u8, f64) {
    let step_t = params.step_duration();
    let k = ((t / step_t).floor().max(0.0) as usize).min(params.steps - 1);
    let local = t - k as f64 * step_t;
    let mut start = 0.0;
    for (p, &d) in params.phase_durations.iter().enumerate() {
        if local < start + d || p == 5 {
            let tau = if d > 0.0 { (local - start) / d } else { 1.0 };
            return (k + 1, p as u8 + 1, tau.clamp(0.0, 1.0));
        }
        start += d;
    }
    (k + 1, 6, 1.0)
}

/// The feet, the target and the contact of step `step`, phase `phase`, τ.
fn plan(params: &GaitParams, step: usize, phase: u8, tau: f64) -> ([SagittalPoint; 2], f64, Contact, Side) {
    let swing = if step % 2 == 1 { params.first_swing } else { params.first_swing.other() };
    let stance = swing.other();
    let l = params.step_length;
    let h = params.step_height;
    let stance_x = (step - 1) as f64 * l;
    let start = step.saturating_sub(2) as f64 * l;
    let end = step as f64 * l;
    let s = smooth(tau);
    let (w, target) = match phase {
        1 => (SagittalPoint::new(start, 0.0), stance_x),
        2 => (SagittalPoint::new(start, h * s), stance_x),
        3 => (SagittalPoint::new(start + (stance_x - start) * s, h), stance_x),
        4 => (SagittalPoint::new(stance_x + (end - stance_x) * s, h - 0.5 * h * s), stance_x),
        5 => (SagittalPoint::new(end, 0.5 * h * (1.0 - s)), stance_x),
        _ => (SagittalPoint::new(end, 0.0), stance_x + (end - stance_x) * s),
    };
    let st = SagittalPoint::new(stance_x, 0.0);
    let feet = match stance {
        Side::Left => [st, w],
        Side::Right => [w, st],
    };
    let contact = match (phase, stance) {
        (1 | 6, _) => Contact::Double,
        (_, Side::Left) => Contact::Left,
        (_, Side::Right) => Contact::Right,
    };
    (feet, target, contact, stance)
}

fn offset(points: &FramePoints, by: SagittalPoint) -> FramePoints {
    let add = |p: SagittalPoint| SagittalPoint::new(p.x + by.x, p.z + by.z);
    FramePoints { joints: points.joints.map(add), parts: points.parts.map(add), cog: add(points.cog) }
}

/// Generates the static gait of `params` for `model` (module doc). The
/// first configuration that cannot be solved is the error, with its step,
/// phase and time. Polls `cancel` at every sample.
pub fn gait(model: &ParallelogramModel, params: &GaitParams, cancel: &Cancel) -> Result<Gait, ParallelogramError> {
    params.check()?;
    let n = params.sample_count();
    let total = params.step_duration() * params.steps as f64;
    let half = 0.5 * model.params().sole_length;
    let tan = params.slope.tan();
    let mut samples: Vec<GaitSample> = Vec::with_capacity(n);
    for k in 0..n {
        cancel.check()?;
        let t = (k as f64 * params.dt).min(total);
        let (step, phase, tau) = locate(params, t);
        let (feet, target, contact, stance) = plan(params, step, phase, tau);
        let [left, right] = feet;
        let input = ConfigurationInput {
            x_p: right.x - left.x,
            y_p: right.z - left.z,
            v_z: params.base_height - left.z,
            x_t: target - left.x,
            slope: params.slope,
            support: stance,
        };
        let c = configuration(model, &input, params.method).map_err(|e| ParallelogramError::AtSample {
            step,
            phase,
            t,
            error: Box::new(e),
        })?;
        let ground = offset(&c.pose.ground, left);
        let gravity = ground.rotated(params.slope);
        let cog_projection = ground.cog.x - ground.cog.z * tan;
        let support = match contact {
            Contact::Double => [left.x.min(right.x) - half, left.x.max(right.x) + half],
            _ => {
                let s = if stance == Side::Left { left.x } else { right.x };
                [s - half, s + half]
            }
        };
        let margin = (cog_projection - support[0]).min(support[1] - cog_projection);
        samples.push(GaitSample {
            t,
            step,
            phase,
            contact,
            stance,
            feet,
            target,
            input,
            configuration: c,
            rates: Coordinates::default(),
            accelerations: Coordinates::default(),
            ground,
            gravity,
            cog_projection,
            support,
            margin,
            loads: Loads::default(),
        });
    }
    differentiate(&mut samples, params.dt);
    for s in &mut samples {
        cancel.check()?;
        s.loads = loads(model, &s.configuration.coordinates, &s.rates, &s.accelerations, params.slope, s.contact);
    }
    Ok(summarise(samples))
}

/// Central differences of the coordinates; zero at the two ends (the gait
/// starts and ends at rest).
fn differentiate(samples: &mut [GaitSample], dt: f64) {
    let n = samples.len();
    for k in 1..n.saturating_sub(1) {
        let [a, b, c] = [k - 1, k, k + 1].map(|i| samples[i].configuration.coordinates);
        let d = |f: fn(&Coordinates) -> f64| ((f(&c) - f(&a)) / (2.0 * dt), (f(&c) - 2.0 * f(&b) + f(&a)) / (dt * dt));
        let (ra, aa) = d(|q| q.alpha);
        let (rb, ab) = d(|q| q.beta);
        let (rl, al) = d(|q| q.v_l);
        let (rp, ap) = d(|q| q.v_p);
        samples[k].rates = Coordinates { alpha: ra, beta: rb, v_l: rl, v_p: rp };
        samples[k].accelerations = Coordinates { alpha: aa, beta: ab, v_l: al, v_p: ap };
    }
}

fn summarise(samples: Vec<GaitSample>) -> Gait {
    let mut base = [f64::INFINITY, f64::NEG_INFINITY];
    let mut min_margin = (f64::INFINITY, 0);
    let mut max_dev = (0.0, 0);
    let mut friction = 0.0f64;
    for (k, s) in samples.iter().enumerate() {
        let z = s.ground.joint(Joint::Base).z;
        base = [base[0].min(z), base[1].max(z)];
        if s.margin < min_margin.0 {
            min_margin = (s.margin, k);
        }
        let dev = (s.cog_projection - s.target).abs();
        if dev > max_dev.0 {
            max_dev = (dev, k);
        }
        friction = friction.max(s.loads.friction_needed);
    }
    Gait { samples, base_height_range: base, min_margin, max_cog_deviation: max_dev, max_friction_needed: friction }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parallelogram::model::ParallelogramModel;

    fn preset_on(slope_deg: f64) -> Gait {
        let m = ParallelogramModel::preset();
        let p = GaitParams { slope: slope_deg.to_radians(), ..GaitParams::preset() };
        gait(&m, &p, Cancel::never()).unwrap_or_else(|e| panic!("{slope_deg}°: {e}"))
    }

    #[test]
    fn phases_follow_fig_10() {
        let p = GaitParams::preset();
        // 0.5 s is in phase 1 of step 1; 2 s in phase 2; 11 s starts step 2.
        assert_eq!(locate(&p, 0.5), (1, 1, 0.5));
        assert_eq!(locate(&p, 2.0), (1, 2, 0.5));
        assert_eq!(locate(&p, 11.0), (2, 1, 0.0));
        assert_eq!(locate(&p, 22.0).1, 6);
        // Step 1 swings the left foot: the right one stands.
        let (feet, target, contact, stance) = plan(&p, 1, 3, 0.5);
        assert_eq!((stance, contact), (Side::Right, Contact::Right));
        assert_eq!((feet[1].x, target), (0.0, 0.0));
        assert_eq!(feet[0].z, p.step_height);
        // Step 2's swing (the right foot) goes from 0 to 2L, around the left at L.
        let (feet, _, _, stance) = plan(&p, 2, 4, 1.0);
        assert_eq!(stance, Side::Left);
        assert!((feet[1].x - 2.0 * p.step_length).abs() < 1e-15 && (feet[1].z - 0.5 * p.step_height).abs() < 1e-15);
    }

    #[test]
    fn base_height_is_constant_and_the_cog_stays_over_the_stance_foot() {
        // Flat and ±8° (Figs. 7–9): the base height measured back from the
        // FK equals the requested one to rounding (1e-15 m); in single
        // support the CoG projects on the stance sole centre within the
        // method's deviation (two-pass on the preset: below 20 µm on
        // ±8°, slope module), so the margin stays within 20 µm of half
        // the sole (60 mm); it is never negative.
        for slope in [0.0, 8.0, -8.0] {
            let g = preset_on(slope);
            let h = GaitParams::preset().base_height;
            assert!(
                (g.base_height_range[0] - h).abs() < 1e-15 && (g.base_height_range[1] - h).abs() < 1e-15,
                "{slope}°: {:?}",
                g.base_height_range
            );
            assert!(g.max_cog_deviation.0 < 2e-5, "{slope}°: {:?}", g.max_cog_deviation);
            assert!(g.min_margin.0 > 0.0, "{slope}°: {:?}", g.min_margin);
            for s in g.samples.iter().filter(|s| s.contact != Contact::Double) {
                let stance_x = if s.stance == Side::Left { s.feet[0].x } else { s.feet[1].x };
                assert!((s.cog_projection - stance_x).abs() < 2e-5, "{slope}° t = {}", s.t);
                assert!((s.margin - 0.06).abs() < 2e-5);
            }
            if slope == 0.0 {
                // Flat: eq 54 is exact, the deviation is rounding.
                assert!(g.max_cog_deviation.0 < 1e-15, "{:?}", g.max_cog_deviation);
            }
        }
    }

    #[test]
    fn exact_method_puts_the_projection_on_the_target() {
        let m = ParallelogramModel::preset();
        let p = GaitParams { slope: 8f64.to_radians(), method: Method::Exact, ..GaitParams::preset() };
        let g = gait(&m, &p, Cancel::never()).unwrap();
        // Newton–bisection to 4ε in α: 1e-15 m.
        assert!(g.max_cog_deviation.0 < 1e-15, "{:?}", g.max_cog_deviation);
    }

    #[test]
    fn ground_and_gravity_frames_agree_with_the_inputs() {
        // The solved chain puts each sole where the plan wants it (IK
        // exact: 1e-15 m), and the gravity frame is the ground frame
        // turned by the slope.
        let g = preset_on(8.0);
        for s in &g.samples {
            let l = s.ground.joint(Joint::LeftSole);
            let r = s.ground.joint(Joint::RightSole);
            for (a, b) in [(l, s.feet[0]), (r, s.feet[1])] {
                assert!((a.x - b.x).abs() < 1e-15 && (a.z - b.z).abs() < 1e-15, "t = {}", s.t);
            }
            let c = s.ground.cog.rotated(8f64.to_radians());
            assert!((c.x - s.gravity.cog.x).abs() < 1e-15 && (c.z - s.gravity.cog.z).abs() < 1e-15);
        }
    }

    #[test]
    fn rates_match_the_plan() {
        // In phase 2 only v of the swing leg (and the stance leg's
        // compensation) moves: the swing foot rises h in T = 2 s with the
        // quintic, peak rate 1.875 h/T at τ = ½; the central difference at
        // dt = 0.02 s falls short of it by its truncation,
        // dt²/6·|s'''(½)|·h/T³ = dt²/6·30·h/8 against 1.875h/2: 2.7e-4
        // relative; 5e-4 leaves room for α's small change.
        let g = preset_on(0.0);
        let s = g.samples.iter().find(|s| s.step == 1 && s.phase == 2 && (s.t - 2.0).abs() < 1e-9).unwrap();
        // Left foot lifted: y_P = −z_L, v_Z = H − z_L; v_L = l cos α + n − v_Z rises with z_L.
        let h = GaitParams::preset().step_height;
        let expected = 1.875 * h / 2.0;
        let vl = s.rates.v_l;
        assert!((vl - expected).abs() < 5e-4 * expected, "{vl} vs {expected}");
    }

    #[test]
    fn bad_parameters_name_the_quantity() {
        let m = ParallelogramModel::preset();
        let cases: [(GaitParams, Quantity); 7] = [
            (GaitParams { step_length: 0.0, ..GaitParams::preset() }, Quantity::StepLength),
            (GaitParams { step_height: f64::NAN, ..GaitParams::preset() }, Quantity::StepHeight),
            (GaitParams { base_height: f64::INFINITY, ..GaitParams::preset() }, Quantity::BaseHeight),
            (GaitParams { steps: 0, ..GaitParams::preset() }, Quantity::Steps),
            (
                GaitParams { phase_durations: [1.0, 0.0, 1.0, 1.0, 1.0, 1.0], ..GaitParams::preset() },
                Quantity::PhaseDuration,
            ),
            (GaitParams { dt: 1e-6, ..GaitParams::preset() }, Quantity::Dt),
            (GaitParams { slope: 2.0, ..GaitParams::preset() }, Quantity::Slope),
        ];
        for (p, q) in cases {
            match gait(&m, &p, Cancel::never()) {
                Err(ParallelogramError::OutOfRange { quantity, .. } | ParallelogramError::NonFinite { quantity }) => {
                    assert_eq!(quantity, q)
                }
                other => panic!("{q:?}: {other:?}"),
            }
        }
        // A step too long for the legs: the error names the sample.
        let p = GaitParams { step_length: 0.3, ..GaitParams::preset() };
        match gait(&m, &p, Cancel::never()) {
            Err(ParallelogramError::AtSample { step: 1, phase, .. }) => assert!(phase >= 3),
            other => panic!("{other:?}"),
        }
    }
}
