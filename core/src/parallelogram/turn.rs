//! Turning on the rotating foot pad (Virgala et al. 2022 §4 Fig. 2, §7.1 Figs 17–18):
//! the robot stands on one foot, the pad servo (Hitec HS-82MG) under that
//! foot turns the foot relative to the pad, the pad stays on the ground, so
//! the whole robot yaws; what torque the pad servo must give, and whether
//! the pad would slip.
//!
//! The paper turns the robot by 30° in 2 s standing on its right foot with
//! both legs vertical and the left foot lifted (Fig. 17), and reads a
//! largest torque of 28.5 N·mm from its SolidWorks Motion run (Fig. 18)
//! against the HS-82MG's 3.4 kg·cm = 333.4 N·mm at 6 V (the paper writes
//! 333.5 N·mm). [`TurnParams::paper`] is that case on our model.
//!
//! # Frames, units and signs
//!
//! SI units and radians. The ground frame is g0 of [`mod@super::forward`]
//! extended to 3-D by REP 103: x along the ground in the walking direction,
//! y lateral (left), z normal to the ground (the sagittal points' `z`). The
//! pad axis is the stance sole's normal through the stance sole centre
//! `s = (x_s, y_s)`. ψ is the pad servo's angle (the foot relative to the
//! pad, the pad fixed on the ground), **ψ > 0 counter-clockwise seen from
//! above** (from +z: a left turn). The torque τ is what the servo exerts on
//! the foot, and so on the robot, about +z; the ground takes −τ through the
//! pad. The slope is the parallelogram module's: > 0 uphill in the
//! walking direction ([`super`]).
//!
//! # The stance pose
//!
//! Both legs stand parallel (x_P = 0), the other foot lifted by `lift`,
//! solved by [`super::configuration`] so that the CoG's vertical projection
//! falls on the stance sole centre:
//!
//! ```text
//! right stance:  y_P = −lift,  v_Z = base_height − lift,  x_T = 0,  support Right   (the paper's)
//! left stance:   y_P = +lift,  v_Z = base_height,         x_T = 0,  support Left
//! ```
//!
//! (v_Z is measured from the left sole's plane; `base_height` from the
//! stance sole's.) The legs are vertical up to the small α that places the
//! CoG (α = β since x_P = 0). The pose is solved once, at ψ = 0: turning
//! does not change it.
//!
//! # The equations
//!
//! **Profile** (rest to rest from 0 to `angle` = A in `duration` = T,
//! closed forms, no numerical differentiation; [`TurnProfile`]):
//!
//! ```text
//! Quintic:    u = t/T,  ψ = A (10u³ − 15u⁴ + 6u⁵),  ψ̇ = (A/T)(30u² − 60u³ + 30u⁴),
//!             ψ̈ = (A/T²)(60u − 180u² + 120u³)
//!             max|ψ̇| = (15/8)|A|/T at u = 1/2;  max|ψ̈| = (10/√3)|A|/T² ≈ 5.7735|A|/T² at u = (3 ∓ √3)/6
//! Trapezoid:  ω = A/(T − r),  a = ω/r   (ramp r, 0 < r ≤ T/2)
//!             0 ≤ t < r:        ψ = a t²/2,         ψ̇ = a t,        ψ̈ = a
//!             r ≤ t < T − r:    ψ = ω (t − r/2),    ψ̇ = ω,          ψ̈ = 0
//!             T − r ≤ t ≤ T:    ψ = A − a (T−t)²/2, ψ̇ = a (T − t),  ψ̈ = −a
//!             max|ψ̇| = |ω|,  max|ψ̈| = |ω|/r
//! ```
//!
//! The quintic is C², zero rate and acceleration at both ends. The
//! trapezoid models a servo commanded by a linear angle ramp that gets up
//! to speed in r seconds (SolidWorks Motion's "data points" motor function
//! with linear interpolation is a constant-rate command: r → 0). Its ψ̈ is
//! a step function; at t = 0 it is +a and at t = T it is −a (the command
//! starts at 0 and stops at T), so the first and last samples always carry
//! the full acceleration whatever dt is.
//!
//! **Yaw inertia** about the pad axis ([`yaw_inertia`]): the eight parts as
//! point masses at their CoGs in g0 (x from the pose, along the ground) and
//! at a lateral y: the left leg's parts (CH_L, N_L, U_L) at +track/2, the
//! right leg's (U_P, N_P, CH_P) at −track/2, the base's (Z, H) at 0; the
//! stance sole centre at y_s = ±track/2 (left +, right −):
//!
//! ```text
//! I_point = Σ m_i ((x_i − x_s)² + (y_i − y_s)²)
//! I_soles = (m_CHL + m_CHP)(L² + W²)/12          L = sole_length (model), W = sole_width (input)
//! I       = I_point + I_soles,   or the given `yaw_inertia` (a CAD value) instead
//! r0      = (x_c − x_s, y_c − y_s) = Σ m_i (x_i − x_s, y_i − y_s) / m      the CoG from the axis
//! ```
//!
//! The parts' own yaw inertias are unknown (the paper gives none): only the
//! feet get one, each as a uniform plate L × W about its own CoG; the
//! levers, uppers, base and H stay point masses, so the computed I is a
//! **lower bound**. The height of a part (its z) does not enter a yaw
//! inertia.
//!
//! **Torque** ([`gravity_moment`]): the robot turns as one rigid body about
//! a fixed axis, so the axial moment balance is `I ψ̈ = τ + M_g` (the
//! centripetal and Coriolis terms of a fixed-axis rotation have no moment
//! about that axis). Gravity's component along the ground is
//! F = (−m g sin(slope), 0) in the ground plane (the normal component is
//! parallel to the axis), acting at the CoG, whose ground-plane offset from
//! the axis turns with the robot, r(ψ) = R(ψ) r0:
//!
//! ```text
//! M_g(ψ) = r_x F_y − r_y F_x = m g sin(slope) (r0_x sin ψ + r0_y cos ψ)
//! τ(t)   = I ψ̈(t) − M_g(ψ(t))              (flat ground: τ = I ψ̈)
//! ```
//!
//! g = [`crate::STANDARD_GRAVITY`] = 9.80665 m/s².
//!
//! **Slip** of the pad on the ground: a disc of radius R under uniform
//! pressure transmits at most `τ_slip = μ N (2/3) R` about its axis,
//! N = m g cos(slope) (the whole robot stands on the pad). The margin is
//! `τ_slip / max|τ|` (`None` when max|τ| = 0) and the pad slips when
//! max|τ| > τ_slip. This is the pure-torsion limit: on a slope the pad
//! also holds m g sin(slope) along the ground, which uses up part of the
//! same friction (the combined force–moment limit surface), so on a slope
//! the margin is an upper bound; with tan|slope| > μ the robot slides
//! whatever the pad does.
//!
//! **Samples**: n = max(1, ⌈T/dt − 1e-9⌉) intervals, t_k = min(k dt, T)
//! for k < n and t_n = T exactly (time is a sample index times dt, never
//! accumulated), at most [`MAX_TURN_SAMPLES`] samples. The peak |τ| and its
//! time are over the samples (the quintic's sampled peak at dt = 0.01 s is
//! 3.2e-5 below its continuous peak on the paper's case; the trapezoid's is exact, its ψ̈
//! being constant over each phase); [`Turn::peak_inertial_torque`] is the
//! continuous I·max|ψ̈|, in closed form. The RMS is the time RMS by the
//! trapezoidal rule over the samples, `√(∫τ² dt / T)`.
//!
//! # Assumptions (each ours; the paper states none of them)
//!
//! - **Track, sole width and pad radius** are not given in the paper;
//!   [`TurnParams::paper`]'s 0.06 m, 0.08 m and 0.02 m are our choices for
//!   a robot of the preset's size (feet side by side, each 80 mm sole
//!   reaching 10 mm past the centre line — the "overpassed" feet of §3,
//!   which the static gait's lateral reading needs — and a pad of 40 mm
//!   diameter under it). The lateral positions (each leg's parts
//!   on its foot's line, the base on the centre line) are a reading of
//!   Fig. 1; the paper's model is planar.
//! - μ = 0.8 is the paper's static coefficient for rubber on dry concrete
//!   (§7.2, for the inclined-plane step); it is applied here to the pad.
//! - Pad bearing friction, the servo's own rotor inertia (reflected through
//!   its gearbox; it loads the motor, not the output), pad compliance and
//!   the swing of the lifted leg are not modelled. The robot is rigid in
//!   the stance pose during the turn.
//! - The lateral balance on one foot is not checked here: with a symmetric
//!   robot the CoG is track/2 beside the stance sole centre (r0_y =
//!   ±track/2), inside the sole only when the sole is wider than the track
//!   (the preset's: 10 mm to spare; the paper's planar model has no
//!   lateral dimension). On a slope the pose is not re-solved as the
//!   robot turns, though the slope's direction turns relative to it.
//!
//! # Measured on the preset (test `paper_case_on_the_preset`)
//!
//! [`TurnParams::paper`] on [`ParallelogramModel::preset`] (0.902 kg):
//! right stance, π/6 in 2 s, dt = 0.01 s, flat, the two-pass method (on
//! flat ground exact), base 0.09 m, lift 0.02 m, track 0.06 m, sole width
//! 0.08 m, pad radius 0.02 m, μ = 0.8. Numbers printed by the test with
//! `cargo test -p gaitlab-core --lib parallelogram::turn -- --nocapture`:
//!
//! | case | peak \|τ\| | slip margin |
//! | --- | --- | --- |
//! | I_point = 1.2500e-3, I_soles = 0.3952e-3, I = 1.6452e-3 kg·m²; r0 = (0, 0.030) m | | |
//! | quintic (at t = 0.42 s; continuous I·max\|ψ̈\| = 1.2433 N·mm at 0.4226 s; RMS 0.8916 N·mm; max ψ̇ = 0.4909 rad/s) | 1.2433 N·mm | 75.9 |
//! | trapezoid r = 0.5 s | 1.1486 N·mm | 82.1 |
//! | trapezoid r = 0.1 s | 4.5338 N·mm | 20.8 |
//! | trapezoid r = 0.01 s | 43.287 N·mm | 2.18 |
//! | trapezoid r = 15.23 ms: the paper's 28.5 N·mm | 28.5 N·mm | 3.31 |
//! | trapezoid r = 1.293 ms: the HS-82MG's 333.4 N·mm | 333.4 N·mm | 0.28: slips |
//! | quintic on an 8° uphill slope (at t = 1.51 s) | 41.240 N·mm | 2.27 |
//!
//! τ_slip = 94.353 N·mm. The ramp for a given peak τ* is the closed form of
//! `I A / ((T − r) r) = τ*`, `r = (T − √(T² − 4 I A/τ*))/2`, checked
//! through [`turn`] in the test.
//!
//! **Why our quintic peak is 23 times below the paper's 28.5 N·mm:**
//! (1) our inertia from point masses and sole plates is a lower bound (the
//! base's own yaw inertia alone, its 378 g spread over a 120 × 80 mm plate,
//! would add m(a² + b²)/12 ≈ 0.66e-3 kg·m², 40 %; still 16 times short);
//! (2) the paper's motor was driven by a data-point motor function, which
//! with linear interpolation is a command that jumps to constant speed:
//! its acceleration at the start is bounded only by the solver and the
//! joint's stiffness, and a ramp of 15 ms already needs 28.5 N·mm — the
//! paper's peak reads as such a start transient; (3) the pad bearing's
//! friction, which SolidWorks Motion may include, is not modelled. The
//! quintic is the profile to command: its peak is 0.37 % of the HS-82MG's
//! 333.4 N·mm. At the HS-82MG's full torque the pad would slip
//! (τ_slip = 94.4 N·mm < 333.4 N·mm), so the servo is not the limit of a
//! fast turn, the pad's grip is. On a slope the gravity moment
//! m g sin(slope)·|r0| dominates (8°: up to 40.0 N·mm with r0 = (12.5,
//! 30) mm), and it rests on the lateral reading r0_y = track/2 above.

use super::error::{ModelField, ParallelogramError, ParameterProblem, Quantity, check_slope, checked};
use super::forward::{Joint, Part, Pose};
use super::model::{PRESET_BASE_HEIGHT_M, ParallelogramModel};
use super::slope::{Configuration, ConfigurationInput, Method, configuration};
use crate::STANDARD_GRAVITY;
use crate::cancel::Cancel;
use crate::model::Side;
use std::f64::consts::{FRAC_PI_6, PI};

/// The most samples a turn may have (t = 0 and t = T included).
pub const MAX_TURN_SAMPLES: usize = 100_000;
/// The shortest turn duration accepted \[s\] (an overflow guard: the
/// acceleration grows as 1/T²).
pub const MIN_TURN_DURATION_S: f64 = 1e-3;
/// The shortest trapezoid ramp accepted, as a fraction of the duration (an
/// overflow guard: the acceleration grows as 1/r).
pub const MIN_RAMP_FRACTION: f64 = 1e-9;
/// The largest track, sole width, pad radius, |base height| and lift
/// accepted \[m\] (an overflow guard, far beyond any walking robot).
pub const MAX_TURN_LENGTH_M: f64 = 1e3;
/// The largest friction coefficient the turn takes (an overflow guard; the
/// API caps requests at its own `MAX_FRICTION_COEFFICIENT`, 10, first).
pub const FRICTION_COEFFICIENT_GUARD: f64 = 1e3;
/// The largest given yaw inertia accepted \[kg·m²\] (an overflow guard).
pub const MAX_YAW_INERTIA_KG_M2: f64 = 1e6;

/// How ψ goes from 0 to the turn's angle (module doc for the equations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TurnProfile {
    /// The quintic `10u³ − 15u⁴ + 6u⁵`: zero rate and acceleration at
    /// both ends (C²).
    Quintic,
    /// Constant acceleration for `ramp`, constant rate, constant
    /// deceleration for `ramp`.
    Trapezoid {
        /// The ramp time r \[s\], MIN_RAMP_FRACTION·T ≤ r ≤ T/2.
        ramp: f64,
    },
}

/// The pad servo's angle and its derivatives at one time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ProfileState {
    /// ψ \[rad\].
    pub psi: f64,
    /// ψ̇ \[rad/s\].
    pub rate: f64,
    /// ψ̈ \[rad/s²\].
    pub acceleration: f64,
}

impl TurnProfile {
    /// ψ, ψ̇, ψ̈ at time `t` \[s\] of a turn by `angle` \[rad\] in `duration`
    /// \[s\] (closed forms). Before 0 the robot rests at 0, after `duration`
    /// at `angle`; for the inputs [`turn`] accepts the result is finite.
    pub fn state(self, angle: f64, duration: f64, t: f64) -> ProfileState {
        if t < 0.0 {
            return ProfileState::default();
        }
        if t > duration {
            return ProfileState { psi: angle, rate: 0.0, acceleration: 0.0 };
        }
        match self {
            TurnProfile::Quintic => {
                let u = t / duration;
                let u2 = u * u;
                ProfileState {
                    psi: angle * u2 * u * (10.0 + u * (-15.0 + 6.0 * u)),
                    rate: angle / duration * 30.0 * u2 * (1.0 + u * (-2.0 + u)),
                    acceleration: angle / (duration * duration) * 60.0 * u * (1.0 + u * (-3.0 + 2.0 * u)),
                }
            }
            TurnProfile::Trapezoid { ramp } => {
                let omega = angle / (duration - ramp);
                let a = omega / ramp;
                if t < ramp {
                    ProfileState { psi: 0.5 * a * t * t, rate: a * t, acceleration: a }
                } else if t < duration - ramp {
                    ProfileState { psi: omega * (t - 0.5 * ramp), rate: omega, acceleration: 0.0 }
                } else {
                    let left = duration - t;
                    ProfileState { psi: angle - 0.5 * a * left * left, rate: a * left, acceleration: -a }
                }
            }
        }
    }

    /// max|ψ̇| \[rad/s\]: (15/8)|A|/T or |A|/(T − r).
    pub fn peak_rate(self, angle: f64, duration: f64) -> f64 {
        match self {
            TurnProfile::Quintic => 1.875 * angle.abs() / duration,
            TurnProfile::Trapezoid { ramp } => angle.abs() / (duration - ramp),
        }
    }

    /// max|ψ̈| \[rad/s²\]: (10/√3)|A|/T² or |A|/((T − r) r).
    pub fn peak_acceleration(self, angle: f64, duration: f64) -> f64 {
        match self {
            TurnProfile::Quintic => 10.0 / 3.0f64.sqrt() * angle.abs() / (duration * duration),
            TurnProfile::Trapezoid { ramp } => angle.abs() / ((duration - ramp) * ramp),
        }
    }
}

/// What a turn is computed for (module doc). [`TurnParams::paper`] is the
/// paper's case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnParams {
    /// The foot that stands on its pad (the paper: right).
    pub stance: Side,
    /// A, the turn \[rad\], 0 < |A| ≤ π; > 0 is a left turn
    /// (counter-clockwise from above).
    pub angle: f64,
    /// T, the turn's duration \[s\], ≥ [`MIN_TURN_DURATION_S`].
    pub duration: f64,
    /// How ψ goes from 0 to A.
    pub profile: TurnProfile,
    /// The sample period \[s\], > 0, with at most [`MAX_TURN_SAMPLES`]
    /// samples.
    pub dt: f64,
    /// The base's height v_Z above the stance sole's plane \[m\],
    /// |·| ≤ [`MAX_TURN_LENGTH_M`].
    pub base_height: f64,
    /// How high the other foot is lifted \[m\], 0 ≤ lift ≤
    /// [`MAX_TURN_LENGTH_M`] (reported as [`Quantity::StepHeight`]).
    pub lift: f64,
    /// The slope in the walking direction at ψ = 0 \[rad\], > 0 uphill,
    /// |slope| < π/2.
    pub slope: f64,
    /// How the stance configuration is solved on a slope.
    pub method: Method,
    /// The lateral distance between the sole centres \[m\], 0 < track ≤
    /// [`MAX_TURN_LENGTH_M`] (ours: the paper gives none).
    pub track: f64,
    /// Each sole's width \[m\], 0 < W ≤ [`MAX_TURN_LENGTH_M`], for the feet's
    /// own yaw inertia (ours: the paper gives none).
    pub sole_width: f64,
    /// The rotating pad's radius R \[m\], 0 < R ≤ [`MAX_TURN_LENGTH_M`]
    /// (ours: the paper gives none).
    pub pad_radius: f64,
    /// μ between pad and ground, 0 < μ ≤ [`FRICTION_COEFFICIENT_GUARD`].
    pub friction_coefficient: f64,
    /// A yaw inertia about the pad axis to use instead of the computed
    /// lower bound \[kg·m²\] (e.g. from CAD), 0 < I ≤
    /// [`MAX_YAW_INERTIA_KG_M2`].
    pub yaw_inertia: Option<f64>,
}

impl TurnParams {
    /// The paper's case (§7.1): standing on the right foot, π/6 (30°) in
    /// 2 s, quintic, dt = 0.01 s, base at [`PRESET_BASE_HEIGHT_M`], the
    /// left foot lifted 0.02 m, flat ground, the two-pass method; track
    /// 0.06 m, sole width 0.05 m, pad radius 0.02 m (ours: the paper gives
    /// none), μ = 0.8 (§7.2, rubber on dry concrete), the computed yaw
    /// inertia. It needs no model: every number is fixed.
    pub fn paper() -> TurnParams {
        TurnParams {
            stance: Side::Right,
            angle: FRAC_PI_6,
            duration: 2.0,
            profile: TurnProfile::Quintic,
            dt: 0.01,
            base_height: PRESET_BASE_HEIGHT_M,
            lift: 0.02,
            slope: 0.0,
            method: Method::TwoPass,
            track: 0.06,
            sole_width: 0.08,
            pad_radius: 0.02,
            friction_coefficient: 0.8,
            yaw_inertia: None,
        }
    }

    /// The stance configuration's input (module doc): x_P = 0, the other
    /// foot lifted, the CoG over the stance sole centre.
    pub fn stance_input(&self) -> ConfigurationInput {
        let (y_p, v_z) = match self.stance {
            Side::Right => (-self.lift, self.base_height - self.lift),
            Side::Left => (self.lift, self.base_height),
        };
        ConfigurationInput { x_p: 0.0, y_p, v_z, x_t: 0.0, slope: self.slope, support: self.stance }
    }

    /// Checks every field (in declaration order) and returns the number of
    /// sample intervals n. Each error names the field's quantity, with one
    /// reading forced by the quantities that exist: the angle's range
    /// `[0, π]` is that of |angle| (either sign, not 0). A bound with
    /// no limit is reported as `f64::MAX` (no infinity crosses the wire).
    pub fn check(&self) -> Result<usize, ParallelogramError> {
        checked(self.angle, Quantity::TurnAngle, [0.0, PI], |a| a != 0.0 && a.abs() <= PI)?;
        let t = checked(self.duration, Quantity::TurnDuration, [MIN_TURN_DURATION_S, f64::MAX], |t| {
            t >= MIN_TURN_DURATION_S
        })?;
        if let TurnProfile::Trapezoid { ramp } = self.profile {
            let range = [MIN_RAMP_FRACTION * t, 0.5 * t];
            checked(ramp, Quantity::RampTime, range, |r| r >= range[0] && r <= range[1])?;
        }
        let max_intervals = (MAX_TURN_SAMPLES - 1) as f64;
        let dt_range = [t / max_intervals, f64::MAX];
        let dt = checked(self.dt, Quantity::Dt, dt_range, |dt| dt > 0.0)?;
        let ratio = t / dt - 1e-9;
        // t and dt are finite and > 0: the ratio is a number or +∞, never NaN.
        if ratio > max_intervals {
            return Err(ParallelogramError::OutOfRange { quantity: Quantity::Dt, value: dt, range: dt_range });
        }
        let length = [-MAX_TURN_LENGTH_M, MAX_TURN_LENGTH_M];
        checked(self.base_height, Quantity::BaseHeight, length, |h| h.abs() <= MAX_TURN_LENGTH_M)?;
        let positive = [0.0, MAX_TURN_LENGTH_M];
        checked(self.lift, Quantity::StepHeight, positive, |l| (0.0..=MAX_TURN_LENGTH_M).contains(&l))?;
        check_slope(self.slope)?;
        let within = |x: f64| x > 0.0 && x <= MAX_TURN_LENGTH_M;
        checked(self.track, Quantity::Track, positive, within)?;
        checked(self.sole_width, Quantity::SoleWidth, positive, within)?;
        checked(self.pad_radius, Quantity::PadRadius, positive, within)?;
        let mu = [0.0, FRICTION_COEFFICIENT_GUARD];
        checked(self.friction_coefficient, Quantity::Friction, mu, |m| m > 0.0 && m <= FRICTION_COEFFICIENT_GUARD)?;
        if let Some(i) = self.yaw_inertia {
            let range = [0.0, MAX_YAW_INERTIA_KG_M2];
            checked(i, Quantity::YawInertia, range, |i| i > 0.0 && i <= MAX_YAW_INERTIA_KG_M2)?;
        }
        // ratio ≤ 99 999 here; for dt > T it is just below 0, where `as`
        // saturates to 0 and max(1) keeps the one interval [0, T].
        Ok((ratio.ceil() as usize).max(1))
    }
}

impl Default for TurnParams {
    /// [`TurnParams::paper`].
    fn default() -> TurnParams {
        TurnParams::paper()
    }
}

/// The yaw inertia about the pad axis and the CoG's offset from it, from
/// one pose (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YawInertia {
    /// I_point = Σ m_i ((x_i − x_s)² + (y_i − y_s)²) \[kg·m²\].
    pub point_masses: f64,
    /// I_soles = (m_CHL + m_CHP)(L² + W²)/12 \[kg·m²\].
    pub soles: f64,
    /// r0 = (x_c − x_s, y_c − y_s), the CoG from the pad axis in the ground
    /// plane at ψ = 0 \[m\].
    pub cog_offset: [f64; 2],
    /// m, the total mass \[kg\].
    pub mass: f64,
}

impl YawInertia {
    /// I_point + I_soles \[kg·m²\]: a lower bound of the robot's yaw inertia.
    pub fn total(&self) -> f64 {
        self.point_masses + self.soles
    }
}

/// The lateral position of a part's CoG \[m\]: its leg's foot line, the
/// base on the centre line.
fn part_lateral(part: Part, track: f64) -> f64 {
    match part {
        Part::LeftFoot | Part::LeftLever | Part::LeftUpper => 0.5 * track,
        Part::Base | Part::BaseTop => 0.0,
        Part::RightUpper | Part::RightLever | Part::RightFoot => -0.5 * track,
    }
}

/// The yaw inertia of `pose` about the normal through the `stance` sole
/// centre, with the legs `track` \[m\] apart and soles `sole_width` \[m\]
/// wide (module doc). Allocates nothing.
pub fn yaw_inertia(model: &ParallelogramModel, pose: &Pose, stance: Side, track: f64, sole_width: f64) -> YawInertia {
    let p = model.params();
    let (sole, y_s) = match stance {
        Side::Left => (Joint::LeftSole, 0.5 * track),
        Side::Right => (Joint::RightSole, -0.5 * track),
    };
    let x_s = pose.ground.joint(sole).x;
    let masses = p.masses.to_array();
    let (mut inertia, mut mx, mut my) = (0.0, 0.0, 0.0);
    for ((part, m), c) in Part::ALL.iter().zip(masses).zip(&pose.ground.parts) {
        let dx = c.x - x_s;
        let dy = part_lateral(*part, track) - y_s;
        inertia += m * (dx * dx + dy * dy);
        mx += m * dx;
        my += m * dy;
    }
    let total = model.sums().total;
    let l = p.sole_length;
    YawInertia {
        point_masses: inertia,
        soles: (p.masses.ch_l + p.masses.ch_p) * (l * l + sole_width * sole_width) / 12.0,
        cog_offset: [mx / total, my / total],
        mass: total,
    }
}

/// Gravity's moment about the pad axis \[N·m\] at ψ \[rad\] for a robot of
/// `mass` \[kg\] whose CoG is `cog_offset` (r0, \[m\]) from the axis at
/// ψ = 0, on `slope` \[rad\]: `m g sin(slope) (r0_x sin ψ + r0_y cos ψ)`.
pub fn gravity_moment(mass: f64, slope: f64, cog_offset: [f64; 2], psi: f64) -> f64 {
    let (sp, cp) = psi.sin_cos();
    let r_y = cog_offset[0] * sp + cog_offset[1] * cp;
    // F = (−m g sin(slope), 0) in the ground plane; M_z = r_x F_y − r_y F_x.
    let f_x = -mass * STANDARD_GRAVITY * slope.sin();
    -r_y * f_x
}

/// Where the yaw inertia used came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum YawInertiaSource {
    /// The point masses and the sole plates ([`YawInertia::total`]): a
    /// lower bound.
    Computed,
    /// [`TurnParams::yaw_inertia`].
    Given,
}

/// One sample of a turn.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TurnSample {
    /// t \[s\].
    pub t: f64,
    /// ψ \[rad\].
    pub psi: f64,
    /// ψ̇ \[rad/s\].
    pub rate: f64,
    /// ψ̈ \[rad/s²\].
    pub acceleration: f64,
    /// τ = I ψ̈ − M_g(ψ), the pad servo's torque on the robot \[N·m\].
    pub torque: f64,
}

/// A computed turn.
#[derive(Debug, Clone, PartialEq)]
pub struct Turn {
    /// The samples, t from 0 to T.
    pub samples: Vec<TurnSample>,
    /// The stance configuration (solved once, at ψ = 0).
    pub stance: Configuration,
    /// The computed inertia's parts and the CoG's offset from the axis
    /// (also when a yaw inertia is given).
    pub inertia: YawInertia,
    /// The yaw inertia used \[kg·m²\].
    pub yaw_inertia: f64,
    /// Where it came from.
    pub yaw_inertia_source: YawInertiaSource,
    /// max|τ| over the samples \[N·m\].
    pub peak_torque: f64,
    /// The first sample's time at which |τ| is largest \[s\].
    pub peak_torque_time: f64,
    /// I·max|ψ̈|, the continuous peak of the inertial torque (closed form)
    /// \[N·m\]; on flat ground the continuous peak of |τ|.
    pub peak_inertial_torque: f64,
    /// √(∫τ² dt / T) by the trapezoidal rule \[N·m\].
    pub rms_torque: f64,
    /// τ_slip = μ m g cos(slope) (2/3) R \[N·m\].
    pub slip_torque: f64,
    /// τ_slip / max|τ| (`None` when max|τ| = 0; saturates at `f64::MAX`).
    pub slip_margin: Option<f64>,
    /// max|τ| > τ_slip: the pad would turn on the ground.
    pub slips: bool,
    /// max|ψ̇| (closed form) \[rad/s\].
    pub peak_rate: f64,
    /// max|ψ̈| (closed form) \[rad/s²\].
    pub peak_acceleration: f64,
}

/// The torque the pad servo needs to turn the robot as `params` says
/// (module doc). Errors: an input out of its range or not finite (the
/// quantity named; [`TurnParams::check`]), the stance configuration's own
/// errors unchanged, and [`ParallelogramError::InvalidModel`] on field
/// `masses` for a model so heavy or large that a torque overflows. Allocates
/// only the samples, once. Polls `cancel` at every sample.
pub fn turn(model: &ParallelogramModel, params: &TurnParams, cancel: &Cancel) -> Result<Turn, ParallelogramError> {
    let intervals = params.check()?;
    let stance = configuration(model, &params.stance_input(), params.method)?;
    let inertia = yaw_inertia(model, &stance.pose, params.stance, params.track, params.sole_width);
    let (yaw, source) = match params.yaw_inertia {
        Some(i) => (i, YawInertiaSource::Given),
        None => (inertia.total(), YawInertiaSource::Computed),
    };
    let (angle, duration, profile) = (params.angle, params.duration, params.profile);
    let mut samples = Vec::with_capacity(intervals + 1);
    let (mut peak, mut peak_time, mut finite_torques) = (0.0f64, 0.0, true);
    for k in 0..=intervals {
        cancel.check()?;
        let t = if k == intervals { duration } else { (k as f64 * params.dt).min(duration) };
        let s = profile.state(angle, duration, t);
        let torque = yaw * s.acceleration - gravity_moment(inertia.mass, params.slope, inertia.cog_offset, s.psi);
        finite_torques &= torque.is_finite();
        if torque.abs() > peak {
            peak = torque.abs();
            peak_time = t;
        }
        samples.push(TurnSample { t, psi: s.psi, rate: s.rate, acceleration: s.acceleration, torque });
    }
    // ∫(τ/peak)² dt by the trapezoidal rule, scaled so that it cannot overflow.
    let mut integral = 0.0;
    if peak > 0.0 {
        for w in samples.windows(2) {
            let (a, b) = (w[0].torque / peak, w[1].torque / peak);
            integral += 0.5 * (a * a + b * b) * (w[1].t - w[0].t);
        }
    }
    let rms_torque = peak * (integral / duration).sqrt();
    let peak_acceleration = profile.peak_acceleration(angle, duration);
    let slip_torque = params.friction_coefficient
        * inertia.mass
        * STANDARD_GRAVITY
        * params.slope.cos()
        * (2.0 / 3.0)
        * params.pad_radius;
    let turn = Turn {
        samples,
        stance,
        inertia,
        yaw_inertia: yaw,
        yaw_inertia_source: source,
        peak_torque: peak,
        peak_torque_time: peak_time,
        peak_inertial_torque: yaw * peak_acceleration,
        rms_torque,
        slip_torque,
        slip_margin: (peak > 0.0).then(|| (slip_torque / peak).min(f64::MAX)),
        slips: peak > slip_torque,
        peak_rate: profile.peak_rate(angle, duration),
        peak_acceleration,
    };
    let summary = [
        turn.inertia.point_masses,
        turn.inertia.soles,
        turn.yaw_inertia,
        turn.peak_torque,
        turn.peak_inertial_torque,
        turn.rms_torque,
        turn.slip_torque,
        turn.peak_rate,
        turn.peak_acceleration,
    ];
    if !(finite_torques && summary.iter().all(|v| v.is_finite())) {
        return Err(ParallelogramError::InvalidModel {
            problems: vec![ParameterProblem {
                field: ModelField::Masses,
                value: inertia.mass,
                expected: "small enough (with the dimensions) that the turn's inertia and torques are finite",
            }],
        });
    }
    Ok(turn)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parallelogram::model::{CogOffsets, Dimensions, Masses, ParallelogramParams};
    use crate::parallelogram::test_model;

    const EPS: f64 = f64::EPSILON;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }

    /// Quintic: ψ(T) = A and ψ(0) = 0 to 1e-12 (a few roundings of terms up
    /// to 15|A|); ψ̇ and ψ̈ equal central differences of the closed forms
    /// (step h = 1e-5 s) within the Taylor remainder h²/6·max|f‴| plus the
    /// round-off 100ε·(largest term)/h; the peak acceleration 10/√3·|A|/T²
    /// is reached at u = (3 − √3)/6 (to 1e-14 relative), the peak rate
    /// 15/8·|A|/T at u = 1/2, and nothing beyond either on a fine grid.
    #[test]
    fn quintic_profile_closed_forms() {
        let p = TurnProfile::Quintic;
        for (a, t_end) in [(FRAC_PI_6, 2.0), (-1.0, 0.5), (PI, 7.0)] {
            assert!((p.state(a, t_end, t_end).psi - a).abs() < 1e-12 * a.abs().max(1.0));
            let zero = p.state(a, t_end, 0.0);
            assert_eq!((zero.psi, zero.rate, zero.acceleration), (0.0, 0.0, 0.0));
            let end = p.state(a, t_end, t_end);
            assert!(end.rate.abs() < 1e-12 && end.acceleration.abs() < 1e-12 * a.abs() / (t_end * t_end));
            let h = 1e-5;
            let (rate_scale, acc_scale) = (a.abs() / t_end, a.abs() / (t_end * t_end));
            let tol_rate = h * h / 6.0 * 60.0 * a.abs() / t_end.powi(3) + 100.0 * EPS * 15.0 * a.abs() / h;
            let tol_acc = h * h / 6.0 * 360.0 * a.abs() / t_end.powi(4) + 100.0 * EPS * 60.0 * rate_scale / h;
            for i in 1..10 {
                let t = t_end * i as f64 / 10.0;
                let s = p.state(a, t_end, t);
                let fd_rate = (p.state(a, t_end, t + h).psi - p.state(a, t_end, t - h).psi) / (2.0 * h);
                let fd_acc = (p.state(a, t_end, t + h).rate - p.state(a, t_end, t - h).rate) / (2.0 * h);
                assert!((s.rate - fd_rate).abs() <= tol_rate, "t = {t}: {} vs {fd_rate}", s.rate);
                assert!((s.acceleration - fd_acc).abs() <= tol_acc, "t = {t}: {} vs {fd_acc}", s.acceleration);
            }
            let peak_acc = p.peak_acceleration(a, t_end);
            assert!(rel(peak_acc, 5.773502691896258 * acc_scale) < 1e-15);
            let at = p.state(a, t_end, t_end * (3.0 - 3.0f64.sqrt()) / 6.0);
            assert!(rel(at.acceleration.abs(), peak_acc) < 1e-14, "{} {peak_acc}", at.acceleration);
            assert!(rel(p.state(a, t_end, 0.5 * t_end).rate.abs(), p.peak_rate(a, t_end)) < 1e-15);
            for i in 0..=10_000 {
                let s = p.state(a, t_end, t_end * i as f64 / 10_000.0);
                assert!(s.acceleration.abs() <= peak_acc * (1.0 + 1e-14));
                assert!(s.rate.abs() <= p.peak_rate(a, t_end) * (1.0 + 1e-14));
            }
        }
    }

    /// Trapezoid: ψ(T) = A to 1e-12; ψ and ψ̇ continuous at the two
    /// breakpoints (to 1e-12: the two sides' closed forms); ψ̇ and ψ̈ equal
    /// central differences (h = 1e-5 s, points at least 2h from a
    /// breakpoint, where ψ is a quadratic and the difference is exact but
    /// for round-off 100ε·|A|/h); ψ̈ = ω/r = A/((T − r) r) in the ramps,
    /// +a at t = 0 and −a at t = T; the triangle r = T/2 too.
    #[test]
    fn trapezoid_profile_closed_forms() {
        for (a, t_end, ramp) in [(FRAC_PI_6, 2.0, 0.5), (-1.0, 0.5, 0.1), (2.0, 3.0, 1.5), (0.3, 2.0, 0.01)] {
            let p = TurnProfile::Trapezoid { ramp };
            let omega = a / (t_end - ramp);
            let acc = omega / ramp;
            assert!((p.state(a, t_end, t_end).psi - a).abs() < 1e-12);
            assert!(rel(p.peak_acceleration(a, t_end), acc.abs()) < 1e-15);
            assert!(rel(p.peak_rate(a, t_end), omega.abs()) < 1e-15);
            assert_eq!(p.state(a, t_end, 0.0).acceleration, acc);
            assert_eq!(p.state(a, t_end, t_end).acceleration, -acc);
            assert_eq!(p.state(a, t_end, 0.5 * ramp).acceleration, acc);
            assert_eq!(p.state(a, t_end, t_end - 0.5 * ramp).acceleration, -acc);
            for b in [ramp, t_end - ramp] {
                let (before, after) = (p.state(a, t_end, b * (1.0 - 1e-15)), p.state(a, t_end, b));
                assert!((before.psi - after.psi).abs() < 1e-12 && (before.rate - after.rate).abs() < 1e-12);
            }
            let h = 1e-5;
            let tol = 100.0 * EPS * a.abs().max(1.0) / h;
            for i in 0..=200 {
                let t = t_end * i as f64 / 200.0;
                let away = [0.0, ramp, t_end - ramp, t_end].iter().all(|b| (t - b).abs() > 2.0 * h);
                if !away {
                    continue;
                }
                let s = p.state(a, t_end, t);
                let fd_rate = (p.state(a, t_end, t + h).psi - p.state(a, t_end, t - h).psi) / (2.0 * h);
                let fd_acc = (p.state(a, t_end, t + h).rate - p.state(a, t_end, t - h).rate) / (2.0 * h);
                assert!((s.rate - fd_rate).abs() <= tol, "t = {t}: {} vs {fd_rate}", s.rate);
                assert!((s.acceleration - fd_acc).abs() <= tol * acc.abs().max(1.0), "t = {t}");
            }
        }
    }

    /// A model with α = 0 at the stance (k_0 = 0: the feet's CoG 0.02 m
    /// behind the ankles is balanced by the base's 0.01 m ahead, 0.2·0.02 =
    /// 0.4·0.01) and h = 0, so every x is simple.
    fn simple_model() -> ParallelogramModel {
        let mut p = ParallelogramParams::preset();
        p.dimensions = Dimensions { n: 0.04, h: 0.0, l: 0.1 };
        p.cog_offsets =
            CogOffsets { ch_x: 0.02, ch_y: 0.02, u_x: 0.0, u_y: -0.04, z_x: -0.01, z_y: 0.01, h_x: 0.0, h_y: 0.015 };
        p.masses = Masses { ch_l: 0.1, n_l: 0.05, u_l: 0.08, z: 0.4, h: 0.06, u_p: 0.08, n_p: 0.05, ch_p: 0.1 };
        ParallelogramModel::new(p).expect("valid")
    }

    /// The simple model by hand (track 0.06 m, so the other leg's parts
    /// are 0.06 m and the base's 0.03 m from the stance axis; the feet at
    /// x = −0.02, Z at +0.01, the rest at 0):
    ///
    /// ```text
    /// CH (other) 0.1 (0.02² + 0.06²) = 0.0004     N (other) 0.05·0.06² = 0.00018
    /// U (other)  0.08·0.06² = 0.000288           Z 0.4 (0.01² + 0.03²) = 0.0004
    /// H          0.06·0.03² = 0.000054           CH (stance) 0.1·0.02² = 0.00004
    /// I_point = 0.001362;  I_soles = 0.2 (0.12² + 0.08²)/12 = 0.000346666…
    /// r0 = (0, ±0.03): x_c = (−0.004 + 0.004)/0.92 = 0, y_c = 0
    /// ```
    ///
    /// The same for both stances (the model's legs are alike); tolerance
    /// 1e-15 kg·m² (α is 0 up to rounding, 1e-17).
    #[test]
    fn yaw_inertia_by_hand() {
        let model = simple_model();
        for (stance, r_y) in [(Side::Right, 0.03), (Side::Left, -0.03)] {
            let params = TurnParams { stance, ..TurnParams::paper() };
            let c = configuration(&model, &params.stance_input(), Method::Exact).unwrap();
            assert!(c.coordinates.alpha.abs() < 1e-15, "{}", c.coordinates.alpha);
            let y = yaw_inertia(&model, &c.pose, stance, 0.06, 0.08);
            assert!((y.point_masses - 0.001362).abs() < 1e-15, "{stance:?}: {}", y.point_masses);
            assert!((y.soles - 0.2 * (0.0144 + 0.0064) / 12.0).abs() < 1e-18);
            assert!(y.cog_offset[0].abs() < 1e-16 && (y.cog_offset[1] - r_y).abs() < 1e-16, "{:?}", y.cog_offset);
            assert!((y.mass - 0.92).abs() < 1e-15);
            let t = turn(&model, &params, Cancel::never()).unwrap();
            assert_eq!((t.yaw_inertia, t.yaw_inertia_source), (y.total(), YawInertiaSource::Computed));
            let given = turn(&model, &TurnParams { yaw_inertia: Some(0.01), ..params }, Cancel::never()).unwrap();
            assert_eq!((given.yaw_inertia, given.yaw_inertia_source), (0.01, YawInertiaSource::Given));
            assert_eq!(given.inertia, t.inertia);
        }
    }

    /// On flat ground τ = I ψ̈ at every sample (1e-12 relative; in fact
    /// exactly: M_g is 0·r), for both profiles and stances; the RMS of the
    /// quintic equals I·(A/T²)·√(120/7) (∫₀¹ (60u − 180u² + 120u³)² du =
    /// 120/7) to 1e-7 relative: the trapezoidal rule's error is
    /// h⁴/720·Δg‴ ≈ 1.3e-8 of the integral here since g = f² has g′ = 0 at
    /// both ends (Euler–Maclaurin).
    #[test]
    fn flat_ground_torque_is_inertia_times_acceleration() {
        let model = test_model();
        for stance in Side::BOTH {
            for profile in [TurnProfile::Quintic, TurnProfile::Trapezoid { ramp: 0.3 }] {
                let params = TurnParams { stance, profile, lift: 0.01, ..TurnParams::paper() };
                let t = turn(&model, &params, Cancel::never()).unwrap();
                assert_eq!(t.samples.len(), 201);
                for s in &t.samples {
                    let want = t.yaw_inertia * s.acceleration;
                    assert!((s.torque - want).abs() <= 1e-12 * want.abs(), "{s:?}");
                }
                assert!(rel(t.peak_inertial_torque, t.yaw_inertia * profile.peak_acceleration(FRAC_PI_6, 2.0)) < 1e-15);
                if profile == TurnProfile::Quintic {
                    let want = t.yaw_inertia * FRAC_PI_6 / 4.0 * (120.0f64 / 7.0).sqrt();
                    assert!(rel(t.rms_torque, want) < 1e-7, "{} vs {want}", t.rms_torque);
                    assert!(t.peak_torque <= t.peak_inertial_torque && t.peak_torque > 0.9999 * t.peak_inertial_torque);
                } else {
                    // ψ̈ is ±a over 2r of T, 0 elsewhere: RMS a√(2r/T); the sampled
                    // steps are off by at most a sample each, dt/T of the integral.
                    let a = profile.peak_acceleration(FRAC_PI_6, 2.0);
                    let want = t.yaw_inertia * a * (0.6f64 / 2.0).sqrt();
                    assert!(rel(t.rms_torque, want) < 0.02, "{} vs {want}", t.rms_torque);
                    assert!(rel(t.peak_torque, t.peak_inertial_torque) < 1e-15);
                }
            }
        }
    }

    /// On an 8° uphill slope, τ(0) = −M_g(0) = −m g sin(slope)·r0_y (the
    /// quintic starts at rest: ψ̈(0) = 0) with r0_y from the point masses'
    /// lateral positions by hand (the test model's legs differ in mass),
    /// and τ(T) = −m g sin(slope)(r0_x sin A + r0_y cos A), r0_x the CoG's
    /// ground x from the pose; both to 1e-15 N·m. Uphill the CoG beside
    /// the right foot (r0_y > 0) is pulled back, a left-turning moment, so
    /// the servo holds back at the start (τ(0) < 0). The torque is
    /// continuous: no step between samples exceeds dt·max|τ̇|, with
    /// |τ̇| ≤ I·max|ψ⃛| + m g sin(slope)|r0|·max|ψ̇| (ψ⃛ ≤ 60|A|/T³).
    #[test]
    fn slope_gravity_moment_by_hand_and_continuous_torque() {
        let model = test_model();
        let m = model.params().masses;
        let total = m.total();
        let slope = 8f64.to_radians();
        for stance in Side::BOTH {
            let params = TurnParams { stance, slope, ..TurnParams::paper() };
            let t = turn(&model, &params, Cancel::never()).unwrap();
            let left = m.ch_l + m.n_l + m.u_l;
            let right = m.u_p + m.n_p + m.ch_p;
            let y_c = 0.03 * (left - right) / total;
            let r_y = match stance {
                Side::Right => y_c + 0.03,
                Side::Left => y_c - 0.03,
            };
            assert!((t.inertia.cog_offset[1] - r_y).abs() < 1e-16);
            let g = total * STANDARD_GRAVITY * slope.sin();
            let first = t.samples[0];
            assert!((first.torque + g * r_y).abs() < 1e-15, "{stance:?}: {} vs {}", first.torque, -g * r_y);
            assert_eq!(first.torque.signum(), -r_y.signum());
            let sole = match stance {
                Side::Right => Joint::RightSole,
                Side::Left => Joint::LeftSole,
            };
            let r_x = t.stance.pose.ground.cog.x - t.stance.pose.ground.joint(sole).x;
            assert!(r_x.abs() > 1e-3, "uphill the CoG sits ahead of the sole centre: {r_x}");
            let last = t.samples[t.samples.len() - 1];
            let want = -g * (r_x * FRAC_PI_6.sin() + r_y * FRAC_PI_6.cos());
            assert!((last.torque - want).abs() < 1e-15, "{} vs {want}", last.torque);
            let r = r_x.hypot(r_y);
            let bound = (t.yaw_inertia * 60.0 * FRAC_PI_6 / 8.0 + g * r * t.peak_rate) * params.dt;
            for w in t.samples.windows(2) {
                assert!((w[1].torque - w[0].torque).abs() <= bound * (1.0 + 1e-9), "{:?}", w);
            }
        }
    }

    /// τ_slip = μ m g cos(slope)·(2/3) R by hand: the preset (0.902 kg),
    /// μ = 0.8, R = 0.02 m, flat: 0.8·0.902·9.80665·(2/3)·0.02 = 0.0943530…
    /// N·m; on 8° times cos 8° = 0.990268; to 1e-15 N·m. The margin is
    /// τ_slip / peak, and a tiny pad slips.
    #[test]
    fn slip_limit_by_hand() {
        let model = ParallelogramModel::preset();
        let flat = turn(&model, &TurnParams::paper(), Cancel::never()).unwrap();
        let want = 0.8 * 0.902 * 9.80665 * 2.0 / 3.0 * 0.02;
        assert!((flat.slip_torque - want).abs() < 1e-15 && (want - 0.0943530).abs() < 1e-7, "{}", flat.slip_torque);
        assert_eq!(flat.slip_margin, Some(flat.slip_torque / flat.peak_torque));
        assert!(!flat.slips);
        let slope = 8f64.to_radians();
        let sloped = turn(&model, &TurnParams { slope, ..TurnParams::paper() }, Cancel::never()).unwrap();
        assert!((sloped.slip_torque - want * slope.cos()).abs() < 1e-15);
        let tiny = turn(&model, &TurnParams { pad_radius: 1e-6, ..TurnParams::paper() }, Cancel::never()).unwrap();
        assert!(tiny.slips && tiny.slip_margin.is_some_and(|m| m < 1.0));
    }

    /// Samples: n = ⌈T/dt − 1e-9⌉ intervals, t_k = k dt, the last exactly
    /// T; a dt that does not divide T ends with a shorter interval; one
    /// that divides it but for rounding (T/dt = 200 + 1e-12) gives no
    /// extra sample; dt > T gives the two ends. The samples are allocated
    /// once (capacity = length).
    #[test]
    fn sample_times() {
        let model = ParallelogramModel::preset();
        for (dt, n) in [(0.01, 200), (0.03, 67), (2.0 / (200.0 + 1e-12), 200), (5.0, 1), (2.0 / 99_999.0, 99_999)] {
            let t = turn(&model, &TurnParams { dt, ..TurnParams::paper() }, Cancel::never()).unwrap();
            assert_eq!(t.samples.len(), n + 1, "dt = {dt}");
            assert_eq!(t.samples.capacity(), n + 1);
            assert_eq!(t.samples[n].t, 2.0);
            assert_eq!(t.samples[0].t, 0.0);
            if n > 1 {
                assert_eq!(t.samples[1].t, dt);
            }
            assert!(t.samples.windows(2).all(|w| w[1].t > w[0].t));
        }
    }

    /// Each field's bad values give the error naming its quantity, the
    /// value and the allowed range, before any solving; the stance
    /// configuration's errors pass through unchanged.
    #[test]
    fn bad_inputs_name_the_quantity() {
        let model = ParallelogramModel::preset();
        let base = TurnParams::paper();
        let trapezoid = |ramp| TurnParams { profile: TurnProfile::Trapezoid { ramp }, ..base };
        let cases: Vec<(TurnParams, Quantity)> = vec![
            (TurnParams { angle: 0.0, ..base }, Quantity::TurnAngle),
            (TurnParams { angle: -3.2, ..base }, Quantity::TurnAngle),
            (TurnParams { duration: 0.0, ..base }, Quantity::TurnDuration),
            (TurnParams { duration: -1.0, ..base }, Quantity::TurnDuration),
            (TurnParams { duration: 1e-4, ..base }, Quantity::TurnDuration),
            (trapezoid(0.0), Quantity::RampTime),
            (trapezoid(1.0 + 1e-12), Quantity::RampTime),
            (trapezoid(-0.1), Quantity::RampTime),
            (trapezoid(1e-12), Quantity::RampTime),
            (TurnParams { dt: 0.0, ..base }, Quantity::Dt),
            (TurnParams { dt: -0.01, ..base }, Quantity::Dt),
            (TurnParams { dt: 2.0 / 100_000.0, ..base }, Quantity::Dt),
            (TurnParams { dt: 1e-300, ..base }, Quantity::Dt),
            (TurnParams { base_height: 2e3, ..base }, Quantity::BaseHeight),
            (TurnParams { lift: -0.01, ..base }, Quantity::StepHeight),
            (TurnParams { lift: 1e4, ..base }, Quantity::StepHeight),
            (TurnParams { slope: 1.6, ..base }, Quantity::Slope),
            (TurnParams { track: 0.0, ..base }, Quantity::Track),
            (TurnParams { track: 1e4, ..base }, Quantity::Track),
            (TurnParams { sole_width: -0.05, ..base }, Quantity::SoleWidth),
            (TurnParams { pad_radius: 0.0, ..base }, Quantity::PadRadius),
            (TurnParams { friction_coefficient: 0.0, ..base }, Quantity::Friction),
            (TurnParams { friction_coefficient: 1e4, ..base }, Quantity::Friction),
            (TurnParams { yaw_inertia: Some(0.0), ..base }, Quantity::YawInertia),
            (TurnParams { yaw_inertia: Some(-1.0), ..base }, Quantity::YawInertia),
            (TurnParams { yaw_inertia: Some(1e7), ..base }, Quantity::YawInertia),
        ];
        for (params, quantity) in cases {
            match turn(&model, &params, Cancel::never()) {
                Err(ParallelogramError::OutOfRange { quantity: q, value, range }) => {
                    assert_eq!(q, quantity, "{params:?}");
                    assert!(range[0] <= range[1] && range.iter().all(|r| r.is_finite()), "{range:?}");
                    assert!(value.is_finite());
                }
                other => panic!("{params:?}: {other:?}"),
            }
        }
        let e = turn(&model, &TurnParams { dt: 1e-6, ..base }, Cancel::never()).unwrap_err();
        assert_eq!(
            e,
            ParallelogramError::OutOfRange { quantity: Quantity::Dt, value: 1e-6, range: [2.0 / 99_999.0, f64::MAX] }
        );
        // Lifting the left foot 80 mm needs v_L = n + l − (v_Z) > the 0.1 m stroke.
        let high = TurnParams { lift: 0.08, ..base };
        let want = configuration(&model, &high.stance_input(), Method::TwoPass).unwrap_err();
        assert!(matches!(want, ParallelogramError::Limit { quantity: Quantity::VL, .. }), "{want}");
        assert_eq!(turn(&model, &high, Cancel::never()).unwrap_err(), want);
    }

    /// NaN and ±∞ in each field give NonFinite naming its quantity; huge,
    /// tiny and boundary values in every field, and a model of 1e307 kg
    /// parts, give an error or finite results, never a panic.
    #[test]
    fn non_finite_and_extreme_inputs_never_panic() {
        let model = ParallelogramModel::preset();
        let base = TurnParams::paper();
        type Set = fn(&mut TurnParams, f64);
        let fields: [(Set, Quantity); 12] = [
            (|p, v| p.angle = v, Quantity::TurnAngle),
            (|p, v| p.duration = v, Quantity::TurnDuration),
            (|p, v| p.profile = TurnProfile::Trapezoid { ramp: v }, Quantity::RampTime),
            (|p, v| p.dt = v, Quantity::Dt),
            (|p, v| p.base_height = v, Quantity::BaseHeight),
            (|p, v| p.lift = v, Quantity::StepHeight),
            (|p, v| p.slope = v, Quantity::Slope),
            (|p, v| p.track = v, Quantity::Track),
            (|p, v| p.sole_width = v, Quantity::SoleWidth),
            (|p, v| p.pad_radius = v, Quantity::PadRadius),
            (|p, v| p.friction_coefficient = v, Quantity::Friction),
            (|p, v| p.yaw_inertia = Some(v), Quantity::YawInertia),
        ];
        for (set, quantity) in fields {
            for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut p = base;
                set(&mut p, v);
                assert_eq!(
                    turn(&model, &p, Cancel::never()).unwrap_err(),
                    ParallelogramError::NonFinite { quantity },
                    "{p:?}"
                );
            }
            for v in [-1e308, -1.0, -1e-300, 0.0, 5e-324, 1e-300, 1e-3, 0.005, 0.5, 1.0, PI, 1e3, 1e308, f64::MAX] {
                for stance in Side::BOTH {
                    let mut p = TurnParams { stance, ..base };
                    set(&mut p, v);
                    if let Ok(t) = turn(&model, &p, Cancel::never()) {
                        assert!(
                            t.samples
                                .iter()
                                .all(|s| [s.t, s.psi, s.rate, s.acceleration, s.torque].iter().all(|x| x.is_finite()))
                        );
                        assert!(t.slip_margin.is_none_or(f64::is_finite) && t.rms_torque.is_finite());
                    }
                }
            }
        }
        let mut heavy = ParallelogramParams::preset();
        heavy.masses =
            Masses { ch_l: 1e307, n_l: 1e307, u_l: 1e307, z: 1e307, h: 1e307, u_p: 1e307, n_p: 1e307, ch_p: 1e307 };
        let heavy = ParallelogramModel::new(heavy).unwrap();
        let e = turn(&heavy, &base, Cancel::never()).unwrap_err();
        assert!(
            matches!(&e, ParallelogramError::InvalidModel { problems } if problems[0].field == ModelField::Masses),
            "{e}"
        );
    }

    /// The paper's case (§7.1) on the preset: the module doc's table.
    /// Prints the numbers (run with `--nocapture`); asserts the quintic
    /// peak at the value printed to 1e-9 relative (closed forms of a fixed
    /// pose: only a change of the model or the method moves it), the
    /// ramps that give 28.5 N·mm and the HS-82MG's 333.4 N·mm (the
    /// closed-form r, checked through [`turn`] to 1e-9), and that no case
    /// slips on μ = 0.8 but the r = 0.01 s ramp's margin is the smallest.
    #[test]
    fn paper_case_on_the_preset() {
        let model = ParallelogramModel::preset();
        let paper = TurnParams::paper();
        let q = turn(&model, &paper, Cancel::never()).unwrap();
        let y = q.inertia;
        eprintln!(
            "I_point = {:.6e}, I_soles = {:.6e}, I = {:.6e} kg·m², r0 = {:?} m, m = {} kg",
            y.point_masses, y.soles, q.yaw_inertia, y.cog_offset, y.mass
        );
        eprintln!(
            "quintic: peak {:.6} N·mm at t = {} s; continuous I·max|ψ̈| = {:.6} N·mm; RMS {:.6} N·mm; peak rate {:.6} rad/s, peak acc {:.6} rad/s²",
            q.peak_torque * 1e3,
            q.peak_torque_time,
            q.peak_inertial_torque * 1e3,
            q.rms_torque * 1e3,
            q.peak_rate,
            q.peak_acceleration
        );
        eprintln!("slip torque {:.4} N·mm, quintic margin {:?}", q.slip_torque * 1e3, q.slip_margin);
        let mut margins = Vec::new();
        for ramp in [0.5, 0.1, 0.01] {
            let t = turn(&model, &TurnParams { profile: TurnProfile::Trapezoid { ramp }, ..paper }, Cancel::never())
                .unwrap();
            eprintln!(
                "trapezoid r = {ramp} s: peak {:.6} N·mm, rate {:.6} rad/s, margin {:?}",
                t.peak_torque * 1e3,
                t.peak_rate,
                t.slip_margin
            );
            assert!(!t.slips);
            margins.push(t.slip_margin.unwrap_or(0.0));
        }
        assert!(margins[2] < margins[1] && margins[1] < margins[0]);
        let (i, a, t_end) = (q.yaw_inertia, FRAC_PI_6, 2.0);
        for target in [28.5e-3, 3.4 * 9.80665e-3 * 10.0] {
            let ramp = 0.5 * (t_end - (t_end * t_end - 4.0 * i * a / target).sqrt());
            let t = turn(&model, &TurnParams { profile: TurnProfile::Trapezoid { ramp }, ..paper }, Cancel::never())
                .unwrap();
            eprintln!(
                "ramp for {:.2} N·mm: {:.6} ms (peak through turn(Cancel::never()): {:.6} N·mm, slips: {})",
                target * 1e3,
                ramp * 1e3,
                t.peak_torque * 1e3,
                t.slips
            );
            assert!(rel(t.peak_torque, target) < 1e-9);
        }
        let sloped = turn(&model, &TurnParams { slope: 8f64.to_radians(), ..paper }, Cancel::never()).unwrap();
        eprintln!(
            "quintic on 8° uphill: r0 = {:?} m, peak {:.6} N·mm at t = {} s, margin {:?}",
            sloped.inertia.cog_offset,
            sloped.peak_torque * 1e3,
            sloped.peak_torque_time,
            sloped.slip_margin
        );
        let measured = 1.2433063874141854e-3;
        assert!(rel(q.peak_torque, measured) < 1e-9, "{}", q.peak_torque);
    }

    /// The paper's parameters are those §7.1 and our assumptions say.
    #[test]
    fn paper_params() {
        let p = TurnParams::paper();
        assert_eq!(p, TurnParams::default());
        assert_eq!(
            (p.stance, p.angle, p.duration, p.profile, p.dt),
            (Side::Right, FRAC_PI_6, 2.0, TurnProfile::Quintic, 0.01)
        );
        assert_eq!((p.base_height, p.lift, p.slope, p.method), (0.09, 0.02, 0.0, Method::TwoPass));
        assert_eq!((p.track, p.sole_width, p.pad_radius, p.friction_coefficient), (0.06, 0.08, 0.02, 0.8));
        assert_eq!(p.check(), Ok(200));
        let input = p.stance_input();
        assert_eq!((input.x_p, input.y_p, input.x_t, input.support), (0.0, -0.02, 0.0, Side::Right));
        assert!((input.v_z - 0.07).abs() < 1e-16, "v_Z = base − lift from the left sole's plane: {}", input.v_z);
        let left = TurnParams { stance: Side::Left, ..p }.stance_input();
        assert_eq!((left.y_p, left.v_z, left.support), (0.02, 0.09, Side::Left));
    }
}
