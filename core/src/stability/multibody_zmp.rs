//! The ZMP of the full multibody motion, from the rates of change of the
//! whole body's linear and angular momentum — not the cart-table (point
//! mass) approximation — and how far it is from a planned ZMP: the honest
//! answer to "does the pendulum model hold for this robot?".
//!
//! # Momentum and its rate
//!
//! From the forward pass [`crate::dynamics::forward_motion`] (per body i:
//! mass `m_i`, CoM `c_i`, its velocity `ċ_i` and acceleration `c̈_i`, angular
//! velocity `ω_i` and acceleration `ω̇_i`, inertia about the CoM in the world
//! `I_iʷ = R_i I_i R_iᵀ`), all in the world frame, about the world origin O:
//! ```text
//! P   = Σ m_i ċ_i                      L_O = Σ (c_i × m_i ċ_i + I_iʷ ω_i)
//! Ṗ   = Σ m_i c̈_i                      L̇_O = Σ (c_i × m_i c̈_i + I_iʷ ω̇_i + ω_i × I_iʷ ω_i)
//! ```
//! (`d/dt (I_iʷ ω_i) = I_iʷ ω̇_i + ω_i × I_iʷ ω_i`, since `İ_iʷ = [ω_i]× I_iʷ − I_iʷ [ω_i]×`.)
//!
//! # The ZMP
//!
//! Gravity is `g⃗ = −g ẑ` (g > 0, a parameter). Newton and Euler for the
//! whole robot give the wrench `(f, n_O)` the ground must exert, about O:
//! ```text
//! f   = Ṗ − M g⃗            = Ṗ + M g ẑ
//! n_O = L̇_O − M c × g⃗      = L̇_O + M g (c_y, −c_x, 0)
//! ```
//! with `M = Σ m_i` and `M c = Σ m_i c_i`. (The gravito-inertial wrench is
//! its opposite, `(M g⃗ − Ṗ, M c × g⃗ − L̇_O)`; both have the same zero-moment
//! point.) The ZMP is the point p = (p_x, p_y, 0) of the ground plane z = 0
//! about which the horizontal components of the moment vanish:
//! `n_p = n_O − p × f`, so `n_{p,x} = n_{O,x} − p_y f_z = 0` and
//! `n_{p,y} = n_{O,y} + p_x f_z = 0`:
//! ```text
//! p_x = −n_{O,y} / f_z = (M g c_x − L̇_{O,y}) / (M g + Ṗ_z)
//! p_y =  n_{O,x} / f_z = (M g c_y + L̇_{O,x}) / (M g + Ṗ_z)
//! ```
//! (Kajita et al., *Introduction to Humanoid Robotics*, Springer 2014, ch. 3:
//! the ZMP from the rates of the linear and angular momentum, there with a
//! ground height `p_z`, here 0.) This is derived from `Ṗ` and `L̇` about the
//! world origin; no small-angle or constant-height assumption enters.
//! For point masses (`I_i = 0`) this is
//! `p_x = Σ m_i (g x_i − z_i ẍ_i + x_i z̈_i) / Σ m_i (g + z̈_i)`, and for a
//! single point mass the cart-table ZMP `p = c_xy − z / (g + z̈) · c̈_xy`
//! ([`crate::gait::plan`]). The moment left about p is vertical:
//! `τ_z = n_{O,z} − (p_x f_y − p_y f_x)`, the free moment the soles' friction
//! must supply about the vertical.
//!
//! With `f_z ≤ 0` there is no ZMP: the robot is in free fall (`f_z = 0`) or
//! the ground would have to pull it down (`f_z < 0`, the body accelerating
//! downwards faster than g). That is a typed result, [`NoZmp`], never a NaN
//! or an infinity; a normal force below [`MIN_NORMAL_FORCE_FRACTION`] of the
//! weight counts as zero.
//!
//! # ZMP and centre of pressure
//!
//! Sardain & Bessonnet (*Forces acting on a biped robot. Center of
//! pressure—zero moment point*, IEEE Trans. SMC-A 34(5), 2004): when every
//! contact is on the one plane z = 0, the ZMP computed here is the centre of
//! pressure of the total ground reaction (both feet in double support) —
//! provided it lies inside the support polygon. A point computed outside it
//! is no CoP: the real CoP sits on the polygon's edge and the foot tips
//! (Vukobratović's "fictitious ZMP"); its distance outside measures by how
//! much. On uneven ground or with hand contacts the formula does not apply.
//!
//! # Over a trajectory
//!
//! [`multibody_zmp_trajectory`] takes sampled joint motion (q, q̇, q̈ per
//! sample, as [`crate::gait::joints::JointTrajectory`] gives it), the base
//! position and yaw per sample (roll and pitch zero) at a fixed dt, and
//! differentiates the base with the same second-order central differences
//! as the joints (`crate::gait::joints::differentiate`; one-sided at the
//! ends): base linear velocity and acceleration, yaw rate and acceleration,
//! so `ω₀ = ψ̇ ẑ` and `ω̇₀ = ψ̈ ẑ` (the yaw is unwrapped first). Per sample it
//! returns the multibody ZMP and its distance to a planned ZMP, and
//! summarises the distances: largest (and where), RMS.
//!
//! # What it shows for FORREST
//!
//! On Zhu & Thomas 2023's walk (0.2 m steps, 0.24 m wide, 1 s per step, CoM at
//! 0.70 m, extended capture point, Newton CoM IK at 200 Hz) the multibody
//! ZMP is up to 5.6 cm from the plan's cart-table ZMP (RMS 2.2 cm over 4
//! steps, 2.7 cm over 8), mid swing; all but ≈ 1 mm of it is the rate of the
//! angular momentum about the CoM (the legs carry 28 of the 32.5 kg), the
//! rest the differencing of the IK's CoM. Against 0.12 m wide soles, the
//! LIPM is a fair first plan but not a margin to trust to the centimetre
//! (test `forrest_walk_multibody_zmp_against_the_cart_table_plan`).
//!
//! Units: kg, m, s, N, N·m; ZMP in metres on the world ground plane.

use crate::cancel::{Cancel, Cancelled};
use crate::dynamics::{BaseMotion, MotionData, forward_motion};
use crate::gait::joints::{JointTrajectory, differentiate};
use crate::gait::swing::wrap;
use crate::model::{Data, Model};
use nalgebra::{Isometry3, Point2, Translation3, UnitQuaternion, Vector3};
use std::fmt;

/// Smallest normal force, as a fraction of the weight `M g`, for which a
/// ZMP is reported: below it the ZMP would lie more than 10⁹ times the
/// moment's lever arm away — the robot is in free fall for all practical
/// purposes.
pub const MIN_NORMAL_FORCE_FRACTION: f64 = 1e-9;

/// The whole robot's linear momentum and its angular momentum about the
/// world origin (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Momentum {
    /// `P = Σ m_i ċ_i` \[kg·m/s\].
    pub linear: Vector3<f64>,
    /// `L_O = Σ (c_i × m_i ċ_i + I_iʷ ω_i)` \[kg·m²/s\].
    pub angular: Vector3<f64>,
}

/// The rates of change of [`Momentum`] (world frame, about the world origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MomentumRate {
    /// `Ṗ = Σ m_i c̈_i` \[N\].
    pub linear: Vector3<f64>,
    /// `L̇_O = Σ (c_i × m_i c̈_i + I_iʷ ω̇_i + ω_i × I_iʷ ω_i)` \[N·m\].
    pub angular: Vector3<f64>,
}

/// The wrench the ground must exert on the robot for its motion, about the
/// world origin (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactWrench {
    /// `f = Ṗ + M g ẑ` \[N\].
    pub force: Vector3<f64>,
    /// `n_O = L̇_O + M g (c_y, −c_x, 0)` \[N·m\].
    pub moment: Vector3<f64>,
}

/// A zero-moment point on the ground plane z = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zmp {
    /// The point (world x, y) \[m\].
    pub point: Point2<f64>,
    /// The normal force `f_z` \[N\], > 0.
    pub normal_force: f64,
    /// The vertical moment left about the point, `τ_z` \[N·m\] (the free
    /// moment friction must supply).
    pub yaw_moment: f64,
}

/// Why a sample has no ZMP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoZmp {
    /// The ground would carry no weight (free fall, `f_z ≈ 0`) or would
    /// have to pull the robot down (`f_z < 0`): `f_z` at most
    /// [`MIN_NORMAL_FORCE_FRACTION`] of the weight.
    NoNormalForce {
        /// The normal force the motion needs \[N\].
        normal_force: f64,
    },
    /// The wrench is not finite (non-finite motion input).
    NonFinite,
}

/// Per body `I_iʷ = R_i I_i R_iᵀ` applied to `w`, without forming the
/// world inertia: `R_i (I_i (R_iᵀ w))`.
fn world_inertia_times(data: &Data, model: &Model, b: usize, w: &Vector3<f64>) -> Vector3<f64> {
    let rotation = &data.body_placements[b].rotation;
    rotation * (model.bodies()[b].inertia * rotation.inverse_transform_vector(w))
}

/// The whole robot's momentum from the last [`forward_motion`] call
/// (`data` and `motion` from the same call). Allocates nothing.
pub fn momentum(model: &Model, data: &Data, motion: &MotionData) -> Momentum {
    let mut m = Momentum { linear: Vector3::zeros(), angular: Vector3::zeros() };
    for (b, body) in model.bodies().iter().enumerate() {
        let p = motion.com_velocity[b] * body.mass;
        m.linear += p;
        m.angular +=
            data.body_coms[b].coords.cross(&p) + world_inertia_times(data, model, b, &motion.angular_velocity[b]);
    }
    m
}

/// The rates of change of the whole robot's momentum from the last
/// [`forward_motion`] call. Allocates nothing.
pub fn momentum_rate(model: &Model, data: &Data, motion: &MotionData) -> MomentumRate {
    let mut r = MomentumRate { linear: Vector3::zeros(), angular: Vector3::zeros() };
    for (b, body) in model.bodies().iter().enumerate() {
        let f = motion.com_acceleration[b] * body.mass;
        let w = &motion.angular_velocity[b];
        r.linear += f;
        r.angular += data.body_coms[b].coords.cross(&f)
            + world_inertia_times(data, model, b, &motion.angular_acceleration[b])
            + w.cross(&world_inertia_times(data, model, b, w));
    }
    r
}

/// The wrench the ground must exert for the motion of the last
/// [`forward_motion`] call, under gravity `gravity` \[m/s², positive, along
/// −z\], about the world origin. Pass a `motion` computed **without**
/// [`BaseMotion::with_gravity`]: gravity is added here.
pub fn contact_wrench(model: &Model, data: &Data, motion: &MotionData, gravity: f64) -> ContactWrench {
    let rate = momentum_rate(model, data, motion);
    let first_moment =
        model.bodies().iter().zip(&data.body_coms).fold(Vector3::zeros(), |s, (body, c)| s + c.coords * body.mass);
    let weight = model.total_mass() * gravity;
    ContactWrench {
        force: rate.linear + Vector3::z() * weight,
        moment: rate.angular + Vector3::new(first_moment.y, -first_moment.x, 0.0) * gravity,
    }
}

/// The zero-moment point of `wrench` on the ground plane z = 0 (module
/// doc); `weight` = M g \[N\] sets the threshold below which the normal
/// force counts as zero.
pub fn zmp_of_wrench(wrench: &ContactWrench, weight: f64) -> Result<Zmp, NoZmp> {
    let (f, n) = (&wrench.force, &wrench.moment);
    if !(f.iter().chain(n.iter()).all(|v| v.is_finite()) && weight.is_finite()) {
        return Err(NoZmp::NonFinite);
    }
    if f.z <= MIN_NORMAL_FORCE_FRACTION * weight.abs() {
        return Err(NoZmp::NoNormalForce { normal_force: f.z });
    }
    let point = Point2::new(-n.y / f.z, n.x / f.z);
    let yaw_moment = n.z - (point.x * f.y - point.y * f.x);
    if !(point.x.is_finite() && point.y.is_finite() && yaw_moment.is_finite()) {
        return Err(NoZmp::NonFinite);
    }
    Ok(Zmp { point, normal_force: f.z, yaw_moment })
}

/// The multibody ZMP of the motion of the last [`forward_motion`] call
/// (computed without gravity folded in) under gravity `gravity` \[m/s²,
/// positive, along −z\]. Allocates nothing.
pub fn multibody_zmp(model: &Model, data: &Data, motion: &MotionData, gravity: f64) -> Result<Zmp, NoZmp> {
    zmp_of_wrench(&contact_wrench(model, data, motion, gravity), model.total_mass() * gravity)
}

/// Sampled joint and base motion at a fixed period, borrowed: what
/// [`multibody_zmp_trajectory`] needs. Joint arrays are sample-major
/// (`q[k * nq + j]`), as in [`JointTrajectory`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledMotion<'a> {
    /// Joints per sample (must be `model.nq()`).
    pub nq: usize,
    /// Joint positions \[rad | m\].
    pub q: &'a [f64],
    /// Joint velocities \[rad/s | m/s\].
    pub qd: &'a [f64],
    /// Joint accelerations \[rad/s² | m/s²\].
    pub qdd: &'a [f64],
    /// Base origin position per sample (world) \[m\].
    pub base: &'a [[f64; 3]],
    /// Base yaw per sample \[rad\]; roll and pitch are zero.
    pub base_yaw: &'a [f64],
    /// Sample period \[s\].
    pub dt: f64,
}

impl<'a> SampledMotion<'a> {
    /// A joint trajectory from [`crate::gait::joints::joint_trajectory`],
    /// sampled every `dt` \[s\] (its pattern's `timeline.dt`).
    pub fn of(trajectory: &'a JointTrajectory, dt: f64) -> SampledMotion<'a> {
        SampledMotion {
            nq: trajectory.nq,
            q: &trajectory.q,
            qd: &trajectory.qd,
            qdd: &trajectory.qdd,
            base: &trajectory.base,
            base_yaw: &trajectory.base_yaw,
            dt,
        }
    }

    /// Number of samples (the base positions').
    pub fn samples(&self) -> usize {
        self.base.len()
    }
}

/// How far a multibody ZMP trajectory is from the planned one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpDeviation {
    /// Largest |multibody ZMP − planned ZMP| \[m\] (0 if no sample has a ZMP).
    pub max: f64,
    /// The sample where it is largest.
    pub worst_sample: Option<usize>,
    /// Root mean square of the distance over the samples with a ZMP \[m\].
    pub rms: f64,
    /// Samples with a ZMP (the ones compared).
    pub compared: usize,
    /// Samples without one ([`NoZmp`]).
    pub without_zmp: usize,
    /// The first sample without one.
    pub first_without_zmp: Option<usize>,
}

/// The base's pose, velocity and acceleration at every sample of a checked
/// `motion`: position and unwrapped yaw differentiated by the joints'
/// central differences; roll and pitch zero, so `ω₀ = ψ̇ ẑ`, `ω̇₀ = ψ̈ ẑ`.
pub(crate) fn base_motions(motion: &SampledMotion) -> Vec<BaseMotion> {
    let (n, dt) = (motion.samples(), motion.dt);
    let position: Vec<f64> = motion.base.iter().flatten().copied().collect();
    let mut yaw = Vec::with_capacity(n);
    let mut previous = motion.base_yaw[0];
    yaw.push(previous);
    for k in 1..n {
        previous += wrap(motion.base_yaw[k] - motion.base_yaw[k - 1]);
        yaw.push(previous);
    }
    let (mut velocity, mut acceleration) = (vec![0.0; 3 * n], vec![0.0; 3 * n]);
    differentiate(&position, 3, n, dt, &mut velocity, &mut acceleration);
    let (mut yaw_rate, mut yaw_acceleration) = (vec![0.0; n], vec![0.0; n]);
    differentiate(&yaw, 1, n, dt, &mut yaw_rate, &mut yaw_acceleration);
    (0..n)
        .map(|k| {
            let at = |v: &[f64]| Vector3::new(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
            BaseMotion {
                placement: Isometry3::from_parts(
                    Translation3::from(at(&position)),
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw[k]),
                ),
                linear_velocity: at(&velocity),
                angular_velocity: Vector3::z() * yaw_rate[k],
                linear_acceleration: at(&acceleration),
                angular_acceleration: Vector3::z() * yaw_acceleration[k],
            }
        })
        .collect()
}

/// The multibody ZMP at every sample and its distance to the plan.
#[derive(Debug, Clone, PartialEq)]
pub struct ZmpTrajectory {
    /// Per sample, the ZMP or why there is none.
    pub zmp: Vec<Result<Zmp, NoZmp>>,
    /// Per sample, |multibody ZMP − planned ZMP| \[m\] (`None` without a ZMP).
    pub distance: Vec<Option<f64>>,
    /// Summary of `distance`.
    pub deviation: ZmpDeviation,
}

/// Why a sampled motion cannot be used ([`SampledMotion::check`]), or,
/// for [`multibody_zmp_trajectory`], its gravity or planned ZMP.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionError {
    /// An array has the wrong length.
    Length {
        /// Which input (`"q"`, `"qd"`, `"qdd"`, `"base_yaw"`, `"planned"`, `"nq"`).
        what: &'static str,
        /// Length it must have.
        expected: usize,
        /// Length it has.
        found: usize,
    },
    /// A non-finite number in an input.
    NonFinite {
        /// Which input.
        what: &'static str,
        /// The sample.
        sample: usize,
    },
    /// Fewer samples than the difference scheme needs.
    TooFewSamples {
        /// Samples given.
        samples: usize,
        /// Samples needed.
        min: usize,
    },
    /// `dt` is not a finite positive number \[s\].
    BadDt(f64),
    /// Gravity is not a finite positive number \[m/s²\].
    BadGravity(f64),
    /// The caller's [`Cancel`] was set.
    Cancelled,
}

impl From<Cancelled> for MotionError {
    fn from(_: Cancelled) -> Self {
        Self::Cancelled
    }
}

/// Fewest samples: the one-sided second differences at the ends use four.
pub const MIN_SAMPLES: usize = 4;

impl fmt::Display for MotionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Length { what, expected, found } => write!(f, "{what}: {found} values where {expected} are needed"),
            Self::NonFinite { what, sample } => write!(f, "{what} is not finite at sample {sample}"),
            Self::TooFewSamples { samples, min } => write!(f, "{samples} samples; at least {min} are needed"),
            Self::BadDt(dt) => write!(f, "dt = {dt} s must be finite and > 0"),
            Self::BadGravity(g) => write!(f, "gravity {g} m/s² is out of range"),
            Self::Cancelled => Cancelled.fmt(f),
        }
    }
}

impl std::error::Error for MotionError {}

impl SampledMotion<'_> {
    /// Checks the motion against `model`: `nq` joints, at least
    /// [`MIN_SAMPLES`] samples, a positive `dt`, every array as long as the
    /// samples and finite.
    pub fn check(&self, model: &Model) -> Result<(), MotionError> {
        let n = self.samples();
        let nq = model.nq();
        if self.nq != nq {
            return Err(MotionError::Length { what: "nq", expected: nq, found: self.nq });
        }
        if n < MIN_SAMPLES {
            return Err(MotionError::TooFewSamples { samples: n, min: MIN_SAMPLES });
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(MotionError::BadDt(self.dt));
        }
        for (what, values) in [("q", self.q), ("qd", self.qd), ("qdd", self.qdd)] {
            if values.len() != n * nq {
                return Err(MotionError::Length { what, expected: n * nq, found: values.len() });
            }
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(MotionError::NonFinite { what, sample: i / nq.max(1) });
            }
        }
        if self.base_yaw.len() != n {
            return Err(MotionError::Length { what: "base_yaw", expected: n, found: self.base_yaw.len() });
        }
        non_finite("base", self.base.iter().position(|p| p.iter().any(|v| !v.is_finite())))?;
        non_finite("base_yaw", self.base_yaw.iter().position(|v| !v.is_finite()))
    }
}

fn non_finite(what: &'static str, bad: Option<usize>) -> Result<(), MotionError> {
    bad.map_or(Ok(()), |sample| Err(MotionError::NonFinite { what, sample }))
}

fn check(motion: &SampledMotion, model: &Model, planned: &[[f64; 2]], gravity: f64) -> Result<(), MotionError> {
    motion.check(model)?;
    if !(gravity.is_finite() && gravity > 0.0) {
        return Err(MotionError::BadGravity(gravity));
    }
    let n = motion.samples();
    if planned.len() != n {
        return Err(MotionError::Length { what: "planned", expected: n, found: planned.len() });
    }
    non_finite("planned", planned.iter().position(|p| p.iter().any(|v| !v.is_finite())))
}

/// The multibody ZMP at every sample of `motion` under gravity `gravity`
/// \[m/s², positive, along −z\], and its distance to `planned` (one planned
/// ZMP per sample, world x–y \[m\]; e.g. the pattern's `zmp_implied`, the
/// cart-table ZMP of the planned CoM, or its `zmp_reference`).
///
/// The base's velocity and acceleration come from central differences of
/// its sampled position and (unwrapped) yaw (module doc). Allocates the
/// result and one set of difference buffers, nothing per sample. Polls
/// `cancel` at every sample.
pub fn multibody_zmp_trajectory(
    model: &Model,
    motion: &SampledMotion,
    planned: &[[f64; 2]],
    gravity: f64,
    cancel: &Cancel,
) -> Result<ZmpTrajectory, MotionError> {
    check(motion, model, planned, gravity)?;
    let (n, nq) = (motion.samples(), model.nq());
    let bases = base_motions(motion);
    let mut data = Data::new(model);
    let mut scratch = MotionData::new(model);
    let mut out = ZmpTrajectory {
        zmp: Vec::with_capacity(n),
        distance: Vec::with_capacity(n),
        deviation: ZmpDeviation {
            max: 0.0,
            worst_sample: None,
            rms: 0.0,
            compared: 0,
            without_zmp: 0,
            first_without_zmp: None,
        },
    };
    let mut sum_of_squares = 0.0;
    for (k, base) in bases.iter().enumerate() {
        cancel.check()?;
        let joints = k * nq..(k + 1) * nq;
        forward_motion(
            model,
            &mut data,
            &mut scratch,
            base,
            &motion.q[joints.clone()],
            &motion.qd[joints.clone()],
            &motion.qdd[joints],
        );
        let zmp = multibody_zmp(model, &data, &scratch, gravity);
        let distance = zmp.as_ref().ok().map(|z| (z.point - Point2::from(planned[k])).norm());
        let dev = &mut out.deviation;
        match distance {
            Some(d) => {
                dev.compared += 1;
                sum_of_squares += d * d;
                if dev.worst_sample.is_none() || d > dev.max {
                    (dev.max, dev.worst_sample) = (d, Some(k));
                }
            }
            None => {
                dev.without_zmp += 1;
                dev.first_without_zmp.get_or_insert(k);
            }
        }
        out.zmp.push(zmp);
        out.distance.push(distance);
    }
    if out.deviation.compared > 0 {
        out.deviation.rms = (sum_of_squares / out.deviation.compared as f64).sqrt();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::STANDARD_GRAVITY as G;
    use crate::dynamics::motion::tests::{SmoothMotion, telescopic_biped};
    use crate::kinematics::center_of_mass;
    use crate::model::presets::{PRESETS, preset};
    use crate::model::{FootSpec, JointKind, JointLimits, JointSpec, LinkSpec, ModelBuilder, Side};
    use nalgebra::Matrix3;

    /// A robot whose only mass is its base: `mass` \[kg\] with inertia
    /// `inertia` about its CoM at `com` (base frame), and two massless
    /// one-joint legs (a model needs two feet).
    fn lumped(mass: f64, com: [f64; 3], inertia: Matrix3<f64>) -> Model {
        let mut b = ModelBuilder::new("lumped", "base");
        b.link(LinkSpec { name: "base".into(), mass, com: Vector3::from(com), inertia });
        for (side, y) in [(Side::Left, 0.1), (Side::Right, -0.1)] {
            let name = format!("{}_leg", side.name());
            b.link(LinkSpec { name: name.clone(), mass: 0.0, com: Vector3::zeros(), inertia: Matrix3::zeros() });
            b.joint(JointSpec {
                name: format!("{}_hip", side.name()),
                kind: JointKind::Revolute,
                parent: "base".into(),
                child: name.clone(),
                placement: Isometry3::translation(0.0, y, -0.1),
                axis: Vector3::y(),
                limits: JointLimits::default(),
            });
            b.foot(FootSpec {
                side,
                link: name.clone(),
                frame: format!("{name}_sole"),
                placement: Isometry3::translation(0.0, 0.0, -0.6),
                polygon: vec![
                    Point2::new(0.1, 0.05),
                    Point2::new(-0.1, 0.05),
                    Point2::new(-0.1, -0.05),
                    Point2::new(0.1, -0.05),
                ],
            });
        }
        b.build().unwrap()
    }

    fn zmp_of(model: &Model, base: &BaseMotion, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Zmp, NoZmp> {
        let (mut data, mut motion) = (Data::new(model), MotionData::new(model));
        forward_motion(model, &mut data, &mut motion, base, q, qd, qdd);
        multibody_zmp(model, &data, &motion, G)
    }

    /// (a) A static pose: Ṗ = L̇ = 0 exactly, so p = M g c_xy / M g; only
    /// the division's round-off remains (≈ 1e-16 m): 1e-12 m.
    #[test]
    fn a_static_pose_has_its_zmp_at_the_com_ground_projection() {
        for p in PRESETS {
            let model = preset(p.id).unwrap();
            let mut data = Data::new(model);
            for s in 0..5 {
                let q: Vec<f64> = (0..model.nq()).map(|i| 0.4 * ((i + 3 * s) as f64 * 0.7).sin()).collect();
                let zero = vec![0.0; model.nq()];
                let placement = Isometry3::from_parts(
                    Translation3::new(0.3 * s as f64, -0.1, 0.85),
                    UnitQuaternion::from_euler_angles(0.1 * s as f64, -0.05, 0.6 * s as f64),
                );
                let z = zmp_of(model, &BaseMotion::at_rest(placement), &q, &zero, &zero).unwrap();
                forward_kinematics_com(model, &mut data, &placement, &q);
                let c = data.com;
                assert!((z.point.x - c.x).abs() < 1e-12 && (z.point.y - c.y).abs() < 1e-12, "{}: {z:?} vs {c:?}", p.id);
                assert!((z.normal_force - model.total_mass() * G).abs() < 1e-9);
                assert!(z.yaw_moment.abs() < 1e-12);
            }
        }
    }

    fn forward_kinematics_com(model: &Model, data: &mut Data, base: &Isometry3<f64>, q: &[f64]) {
        crate::kinematics::forward_kinematics(model, data, base, q);
        center_of_mass(model, data);
    }

    /// (b) One point mass (all mass in the base, zero inertia; the legs are
    /// massless and move arbitrarily): the multibody ZMP is the cart-table
    /// ZMP `p = c_xy − z / (g + z̈) c̈_xy`, with `c̈ = a₀` when the CoM is on a
    /// base that does not rotate, or at the base origin of one that does.
    /// Same arithmetic up to association: 1e-12 m.
    #[test]
    fn a_point_mass_has_the_cart_table_zmp() {
        let legs = |t: f64| ([0.3 * t.sin(), -0.5 * t], [0.7 * t.cos(), 1.1], [-2.0 * t, 0.4 * t.sin()]);
        for (com, spin) in [([0.03, -0.02, 0.1], false), ([0.0, 0.0, 0.0], true)] {
            let model = lumped(12.0, com, Matrix3::zeros());
            for (i, acc) in [[1.5, -0.7, 0.0], [-2.0, 0.4, 3.0], [0.8, 1.2, -4.0]].into_iter().enumerate() {
                let mut base = BaseMotion::at_rest(Isometry3::from_parts(
                    Translation3::new(0.2, -0.3, 0.75),
                    UnitQuaternion::from_euler_angles(0.0, 0.0, if spin { 0.3 } else { 0.0 }),
                ));
                base.linear_velocity = Vector3::new(0.4, -0.1, 0.2);
                base.linear_acceleration = Vector3::from(acc);
                if spin {
                    base.angular_velocity = Vector3::new(0.5, -1.0, 2.0);
                    base.angular_acceleration = Vector3::new(-3.0, 1.0, 0.5);
                }
                let (q, qd, qdd) = legs(i as f64 + 0.5);
                let z = zmp_of(&model, &base, &q, &qd, &qdd).unwrap();
                let c = base.placement * nalgebra::Point3::from(Vector3::from(com));
                let a = base.linear_acceleration;
                let scale = c.z / (G + a.z);
                let want = Point2::new(c.x - scale * a.x, c.y - scale * a.y);
                assert!((z.point - want).norm() < 1e-12, "spin {spin}, a = {acc:?}: {:?} vs {want:?}", z.point);
                assert!((z.normal_force - 12.0 * (G + a.z)).abs() < 1e-9);
            }
        }
    }

    /// Free fall (c̈_z = −g) has no ZMP, nor does a robot pulled down
    /// faster than g; neither gives a NaN.
    #[test]
    fn free_fall_and_a_pull_have_no_zmp() {
        let model = lumped(5.0, [0.0; 3], Matrix3::zeros());
        for (az, negative) in [(-G, false), (-2.0 * G, true)] {
            let mut base = BaseMotion::at_rest(Isometry3::translation(0.0, 0.0, 0.7));
            base.linear_acceleration = Vector3::new(1.0, 0.0, az);
            match zmp_of(&model, &base, &[0.1, 0.2], &[0.0; 2], &[0.0; 2]) {
                Err(NoZmp::NoNormalForce { normal_force }) => {
                    assert_eq!(normal_force < -1.0, negative, "f_z = {normal_force}");
                    assert!(normal_force.is_finite());
                }
                other => panic!("a_z = {az}: {other:?}"),
            }
        }
        let wrench = ContactWrench { force: Vector3::new(0.0, 0.0, f64::NAN), moment: Vector3::zeros() };
        assert_eq!(zmp_of_wrench(&wrench, 10.0), Err(NoZmp::NonFinite));
    }

    /// (c) The angular-momentum term on one rigid body (base only, CoM at
    /// its origin (0.1, −0.2, 0.8), inertia diag(0.3, 0.2, 0.1) kg·m², 10 kg),
    /// by hand:
    /// - tilting from rest with ω̇ = (α, 0, 0), the body yawed by π/2 so that
    ///   its y axis is along world −x: `I_xxʷ = I_yy = 0.2`, `L̇_x = 0.2 α`,
    ///   `p_y = c_y + 0.2 α / (M g)`, `p_x = c_x`;
    /// - spinning at constant ω = (Ω_x, 0, Ω_z), body aligned with the world:
    ///   `L̇ = ω × I ω = (0, Ω_x Ω_z (I_xx − I_zz), 0)`, so
    ///   `p_x = c_x − Ω_x Ω_z (I_xx − I_zz) / (M g)`, `p_y = c_y`.
    ///
    /// Tolerance 1e-12 m: the same few products.
    #[test]
    fn the_angular_momentum_term_of_a_tilting_and_a_spinning_body() {
        let inertia = Matrix3::from_diagonal(&Vector3::new(0.3, 0.2, 0.1));
        let (m, c) = (10.0, Vector3::new(0.1, -0.2, 0.8));
        let model = lumped(m, [0.0; 3], inertia);
        let (alpha, wx, wz) = (4.0, 3.0, 10.0);
        let mut tilt = BaseMotion::at_rest(Isometry3::from_parts(
            Translation3::from(c),
            UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2),
        ));
        tilt.angular_acceleration = Vector3::new(alpha, 0.0, 0.0);
        let z = zmp_of(&model, &tilt, &[0.0; 2], &[0.0; 2], &[0.0; 2]).unwrap();
        let want = Point2::new(c.x, c.y + 0.2 * alpha / (m * G));
        assert!((z.point - want).norm() < 1e-12, "tilt: {:?} vs {want:?}", z.point);

        let mut spin = BaseMotion::at_rest(Isometry3::translation(c.x, c.y, c.z));
        spin.angular_velocity = Vector3::new(wx, 0.0, wz);
        let z = zmp_of(&model, &spin, &[0.0; 2], &[0.0; 2], &[0.0; 2]).unwrap();
        let want = Point2::new(c.x - wx * wz * (0.3 - 0.1) / (m * G), c.y);
        assert!((z.point - want).norm() < 1e-12, "spin: {:?} vs {want:?}", z.point);
        assert!((z.point.x - c.x).abs() > 0.05, "the gyroscopic term is visible: {:?}", z.point);
    }

    /// The momentum rate against central differences of the momentum along
    /// a smooth motion (step 1e-5 s: truncation O(h² · L‴) ≈ 1e-10 · 10³,
    /// round-off ≈ 1e-16 · |L| / h ≈ 1e-10): 1e-6 N and N·m, on both
    /// presets and the telescopic model. This checks the ω × Iω and I ω̇
    /// terms of every body of a real tree.
    #[test]
    fn the_momentum_rate_is_the_derivative_of_the_momentum() {
        let h = 1e-5;
        let mut models: Vec<Model> = PRESETS.iter().map(|p| preset(p.id).unwrap().clone()).collect();
        models.push(telescopic_biped());
        for model in &models {
            let smooth = SmoothMotion::new(model);
            let (mut data, mut motion) = (Data::new(model), MotionData::new(model));
            let at = |t: f64, data: &mut Data, motion: &mut MotionData| {
                let (q, qd, qdd) = smooth.joints(t);
                forward_motion(model, data, motion, &smooth.base(t), &q, &qd, &qdd);
            };
            for t in [0.1, 0.9] {
                at(t + h, &mut data, &mut motion);
                let plus = momentum(model, &data, &motion);
                at(t - h, &mut data, &mut motion);
                let minus = momentum(model, &data, &motion);
                at(t, &mut data, &mut motion);
                let rate = momentum_rate(model, &data, &motion);
                let linear = (plus.linear - minus.linear) / (2.0 * h);
                let angular = (plus.angular - minus.angular) / (2.0 * h);
                let e = (linear - rate.linear).norm().max((angular - rate.angular).norm());
                assert!(e < 1e-6, "{}: t = {t}: error {e:e} ({angular:?} vs {:?})", model.name(), rate.angular);
                assert!(rate.angular.norm() > 1.0, "{}: the motion is not trivial", model.name());
            }
        }
    }

    /// The trajectory wiring: a point mass whose base moves on a quadratic
    /// (position and yaw), which the central differences reproduce exactly
    /// (velocity and acceleration exact for quadratics, to round-off
    /// ≈ 1e-16 / dt² ≈ 1e-11 m/s²), planned at its cart-table ZMP: every
    /// distance is below 1e-9 m. The yaw crosses ±π and is unwrapped.
    #[test]
    fn a_sampled_point_mass_meets_its_cart_table_zmp() {
        let model = lumped(8.0, [0.0; 3], Matrix3::zeros());
        let (n, dt) = (50, 0.01);
        let acc = [0.6, -1.1, 0.8];
        let (mut base, mut yaw, mut planned) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..n {
            let t = k as f64 * dt;
            let p = [0.1 + 0.3 * t + 0.5 * acc[0] * t * t, -0.2 + 0.5 * acc[1] * t * t, 0.7 + 0.5 * acc[2] * t * t];
            let s = p[2] / (G + acc[2]);
            planned.push([p[0] - s * acc[0], p[1] - s * acc[1]]);
            base.push(p);
            yaw.push(wrap(3.0 + 2.0 * t + 1.5 * t * t));
        }
        let q = vec![0.2; 2 * n];
        let zero = vec![0.0; 2 * n];
        let motion = SampledMotion { nq: 2, q: &q, qd: &zero, qdd: &zero, base: &base, base_yaw: &yaw, dt };
        let out = multibody_zmp_trajectory(&model, &motion, &planned, G, Cancel::never()).unwrap();
        assert_eq!(out.deviation.compared, n);
        assert!(out.deviation.max < 1e-9, "{:?}", out.deviation);
        assert!(out.deviation.rms <= out.deviation.max);
    }

    /// Each bad input is a typed error naming it.
    #[test]
    fn bad_trajectory_inputs_are_typed_errors() {
        let model = lumped(8.0, [0.0; 3], Matrix3::zeros());
        let n = 6;
        let (q, base, yaw, planned) = (vec![0.0; 2 * n], vec![[0.0, 0.0, 0.7]; n], vec![0.0; n], vec![[0.0; 2]; n]);
        let ok = SampledMotion { nq: 2, q: &q, qd: &q, qdd: &q, base: &base, base_yaw: &yaw, dt: 0.01 };
        assert!(multibody_zmp_trajectory(&model, &ok, &planned, G, Cancel::never()).is_ok());
        let mut nan = q.clone();
        nan[7] = f64::NAN;
        let cases: [(SampledMotion, &[[f64; 2]], f64, MotionError); 6] = [
            (
                SampledMotion { qd: &q[1..], ..ok },
                &planned,
                G,
                MotionError::Length { what: "qd", expected: 12, found: 11 },
            ),
            (SampledMotion { qdd: &nan, ..ok }, &planned, G, MotionError::NonFinite { what: "qdd", sample: 3 }),
            (ok, &planned[1..], G, MotionError::Length { what: "planned", expected: 6, found: 5 }),
            (SampledMotion { dt: 0.0, ..ok }, &planned, G, MotionError::BadDt(0.0)),
            (ok, &planned, -1.0, MotionError::BadGravity(-1.0)),
            (
                SampledMotion { base: &base[..3], base_yaw: &yaw[..3], q: &q[..6], qd: &q[..6], qdd: &q[..6], ..ok },
                &planned[..3],
                G,
                MotionError::TooFewSamples { samples: 3, min: 4 },
            ),
        ];
        for (motion, planned, g, want) in cases {
            assert_eq!(
                multibody_zmp_trajectory(&model, &motion, planned, g, Cancel::never()),
                Err(want.clone()),
                "{want:?}"
            );
        }
    }

    /// (e) Zhu & Thomas 2023's walk on FORREST (4 steps of 0.2 m, 0.24 m wide, 1 s
    /// per step, CoM at 0.70 m, extended capture point, Newton CoM IK at
    /// 200 Hz): the multibody ZMP of the joint motion against the plan's
    /// cart-table ZMP (`zmp_implied`). FORREST's legs carry 28 of its
    /// 32.5 kg, so the swing leg's momentum moves the ZMP by centimetres.
    ///
    /// The deviation splits exactly into two parts, printed separately:
    /// with `c̈ = Ṗ / M` the CoM acceleration of the multibody motion,
    /// `p = c_xy − z / (g + z̈) c̈_xy + (−L̇_{G,y}, L̇_{G,x}) / (M (g + z̈))`, so
    /// - the point-mass ZMP of the achieved CoM minus the plan's: the CoM IK
    ///   meets the planned CoM to 1e-9 m, so this is the central
    ///   differences' error (O(dt²), larger where the plan's CoM jerk jumps);
    /// - the multibody ZMP minus that point-mass ZMP: the rate of the angular
    ///   momentum about the CoM, `L̇_G`, which the LIPM neglects.
    ///
    /// Asserted loosely: every sample has a ZMP, the deviation is below
    /// 0.15 m at worst and 0.05 m RMS (the soles are 0.12 m wide), it is not
    /// zero, and most of it is the angular-momentum part.
    #[test]
    fn forrest_walk_multibody_zmp_against_the_cart_table_plan() {
        use crate::gait::extended_capture_point::EcpParams;
        use crate::gait::footsteps::WalkParameters;
        use crate::gait::joints::{ComIkSettings, joint_trajectory};
        use crate::gait::solve::{GaitSettings, Generator, solve};
        use crate::kinematics::com_ik::NewtonConfig;
        let model = preset("forrest").unwrap();
        let walk = WalkParameters::straight(4, 0.2, 0.24);
        let settings = GaitSettings {
            dt: 0.005,
            com_height: 0.7,
            step_height: 0.05,
            gravity: G,
            generator: Generator::ExtendedCapturePoint(EcpParams::default(), None),
        };
        let solved = solve(model, &walk.plan(), &settings, Cancel::never()).unwrap();
        let pattern = &solved.pattern;
        let traj =
            joint_trajectory(model, pattern, &ComIkSettings::Newton(NewtonConfig::default()), Cancel::never()).unwrap();
        let motion = SampledMotion::of(&traj, pattern.timeline.dt);
        let out = multibody_zmp_trajectory(model, &motion, &pattern.zmp_implied, G, Cancel::never()).unwrap();
        let d = out.deviation;

        // The split: the point-mass ZMP of the achieved CoM motion.
        let (mut data, mut scratch) = (Data::new(model), MotionData::new(model));
        let (nq, mass) = (model.nq(), model.total_mass());
        let (mut differencing, mut angular) = (Stats::default(), Stats::default());
        for (k, base) in base_motions(&motion).iter().enumerate() {
            let j = k * nq..(k + 1) * nq;
            forward_motion(model, &mut data, &mut scratch, base, &traj.q[j.clone()], &traj.qd[j.clone()], &traj.qdd[j]);
            let c = center_of_mass(model, &mut data);
            let a = momentum_rate(model, &data, &scratch).linear / mass;
            let s = c.z / (G + a.z);
            let point_mass = Point2::new(c.x - s * a.x, c.y - s * a.y);
            let multibody = out.zmp[k].unwrap().point;
            differencing.add((point_mass - Point2::from(pattern.zmp_implied[k])).norm(), k);
            angular.add((multibody - point_mass).norm(), k);
        }
        let dt = pattern.timeline.dt;
        let t = |s: Option<usize>| s.map_or(f64::NAN, |k| k as f64 * dt);
        eprintln!(
            "FORREST, {} samples: multibody ZMP − cart-table ZMP: max {:.4} m at t = {:.3} s, RMS {:.4} m\n  \
             of which angular momentum about the CoM: max {:.4} m at t = {:.3} s, RMS {:.4} m\n  \
             and CoM-acceleration differencing: max {:.4} m at t = {:.3} s, RMS {:.4} m",
            pattern.timeline.samples,
            d.max,
            t(d.worst_sample),
            d.rms,
            angular.max,
            t(angular.at),
            angular.rms(),
            differencing.max,
            t(differencing.at),
            differencing.rms(),
        );
        assert_eq!(d.compared, pattern.timeline.samples);
        assert!(d.max < 0.15 && d.rms < 0.05, "{d:?}");
        assert!(d.rms > 1e-3, "{d:?}");
        assert!(angular.rms() > differencing.rms(), "{angular:?} vs {differencing:?}");
    }

    /// Largest value, where, and the running sum of squares.
    #[derive(Debug, Default)]
    struct Stats {
        max: f64,
        at: Option<usize>,
        sum_of_squares: f64,
        count: usize,
    }

    impl Stats {
        fn add(&mut self, v: f64, k: usize) {
            if self.at.is_none() || v > self.max {
                (self.max, self.at) = (v, Some(k));
            }
            self.sum_of_squares += v * v;
            self.count += 1;
        }

        fn rms(&self) -> f64 {
            (self.sum_of_squares / self.count.max(1) as f64).sqrt()
        }
    }
}
