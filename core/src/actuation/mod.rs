//! Drive models: how a joint's torque and speed reach the actuator that
//! moves it, and back.
//!
//! Every drive maps the **joint side** — position q, velocity q̇ and the
//! effort τ the drive applies to the joint along +q (the torque or force
//! inverse dynamics asks of the joint) — to the **actuator side**: motor
//! shaft angle, speed and torque, or a linear actuator's extension, speed
//! and force. At a position q a one-joint drive is a transmission ratio
//! `N(q) = dθ_actuator/dq`:
//!
//! ```text
//! ω_actuator = N(q) q̇                         (kinematics: lossless)
//! τ_ideal    = τ / N(q)                        (virtual work: τ q̇ = τ_ideal ω)
//! motoring     (P = τ q̇ ≥ 0):  τ_actuator = τ_ideal / η_f,  P_actuator = P / η_f
//! back-driven  (P = τ q̇ < 0):  τ_actuator = τ_ideal · η_b,  P_actuator = P · η_b
//! reflected inertia at the joint: N(q)² J_actuator
//! ```
//!
//! When the joint power is negative the load drives the actuator and the
//! drive's losses work against the load, so the actuator sees less than
//! the ideal effort. Holding at zero speed counts as motoring (the
//! conservative choice for a motor that must hold). Losses appear as
//! effort, never as speed. The inverse map (actuator → joint) takes the
//! power flow from the sign of the actuator power and is the exact inverse.
//! The two-joint [`ParallelAnkle`] does the same per slider with its
//! Jacobian: `ẋ = J q̇`, `τ = Jᵀ f`.
//!
//! | drive | file | ratio N(q) | source |
//! | --- | --- | --- | --- |
//! | gear, harmonic drive | [`gear`] | constant | — |
//! | ball-screw knee | [`ball_screw_knee`] | 2π J_AB(q)/p | Zhu & Thomas 2023 eqs 1–9 |
//! | two-slider parallel ankle | [`parallel_ankle`] | (2/r) J(q), 2×2 | Zhu & Thomas 2023 eqs 10–17 |
//! | linear actuator on a link | [`linear_link`] | 1 or dℓ/dq | Virgala et al. 2022 (Firgelli L12) |
//! | hobby servo, direct | [`servo`] | 1 | Virgala et al. 2022 (HS-645MG, HS-82MG) |
//!
//! [`Drive`] is the one type the sizing code needs: it treats all drives
//! alike through slices of [`JointState`] and [`ActuatorState`] and writes
//! into the caller's buffers (`…_to(out)`), allocating nothing. Actuator
//! ratings (torque–speed curves, rotor inertias) are the catalogue's; the
//! drives only know geometry, ratios, efficiencies and the limits of their
//! own parts (screw and slider travel, spring forces), which they report
//! as [`LimitFlags`] on a valid result rather than as errors.
//!
//! Units: SI throughout; angles in radians. Actuator efforts are N·m for
//! a motor shaft and N for a linear actuator ([`EffortKind`]).

use std::fmt;

pub mod ball_screw_knee;
pub mod catalog;
pub mod drive_sweep;
pub mod gear;
pub mod group_sizing;
pub mod linear_link;
pub mod parallel_ankle;
pub mod servo;
pub mod sizing;
mod triangle;

pub use ball_screw_knee::{BallScrewKnee, KneeParams};
pub use gear::{GearDrive, GearParams};
pub use linear_link::{LinearLink, LinearLinkParams, LinkGeometry};
pub use parallel_ankle::{AnkleParams, ParallelAnkle};
pub use servo::{ServoDrive, ServoParams};

/// One joint as a drive sees it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointState {
    /// Position q \[rad\] (revolute) or \[m\] (prismatic).
    pub position: f64,
    /// Velocity q̇ \[rad/s\] or \[m/s\].
    pub velocity: f64,
    /// Effort the drive applies to the joint along +q: torque \[N·m\] or
    /// force \[N\].
    pub effort: f64,
}

impl JointState {
    /// Joint power `τ q̇` \[W\]: positive when the drive does work on the
    /// load.
    pub fn power(&self) -> f64 {
        self.effort * self.velocity
    }
}

/// Velocity and effort at an actuator, without its position: the input of
/// the actuator → joint maps.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActuatorLoad {
    /// Shaft speed \[rad/s\] or rod speed \[m/s\].
    pub velocity: f64,
    /// Shaft torque \[N·m\] or rod force \[N\] the actuator produces.
    pub effort: f64,
}

/// Which way power flows through a drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PowerFlow {
    /// The actuator drives the load (joint power ≥ 0); also holding.
    #[default]
    Motoring,
    /// The load drives the actuator (joint power < 0).
    BackDriven,
}

/// Limits of the drive's own parts exceeded at this sample (`true` =
/// exceeded). A result with a flag set is still exact; it says the
/// mechanism, as parametrised, cannot do it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LimitFlags {
    /// The actuator (screw, slider, rod) is outside its travel.
    pub travel: bool,
    /// A transmission element carries more than its rated force (the
    /// knee's compression spring, an ankle extension spring).
    pub force: bool,
}

impl LimitFlags {
    /// True when any limit is exceeded.
    pub fn any(&self) -> bool {
        self.travel || self.force
    }
}

/// One actuator as a drive maps it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActuatorState {
    /// Shaft angle \[rad\] relative to its angle at the joint's zero, or a
    /// linear actuator's extension from fully retracted \[m\].
    pub position: f64,
    /// Shaft speed \[rad/s\] or rod speed \[m/s\].
    pub velocity: f64,
    /// Shaft torque \[N·m\] or rod force \[N\] the actuator must produce,
    /// losses included.
    pub effort: f64,
    /// Whether the actuator drives the load or the load drives it.
    pub flow: PowerFlow,
    /// Limits of the drive's parts exceeded here.
    pub limits: LimitFlags,
}

impl ActuatorState {
    /// Actuator power `effort × velocity` \[W\].
    pub fn power(&self) -> f64 {
        self.effort * self.velocity
    }

    /// Velocity and effort, for the inverse map.
    pub fn load(&self) -> ActuatorLoad {
        ActuatorLoad { velocity: self.velocity, effort: self.effort }
    }
}

/// Whether an effort is a torque or a force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EffortKind {
    /// Torque \[N·m\], with angles \[rad\] and speeds \[rad/s\].
    Torque,
    /// Force \[N\], with positions \[m\] and speeds \[m/s\].
    Force,
}

/// The efficiencies of a drive in both directions of power flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Efficiency {
    /// Motoring efficiency η_f ∈ (0, 1]: actuator power = joint power / η_f.
    pub forward: f64,
    /// Back-driven efficiency η_b ∈ (0, 1]: actuator power = joint power
    /// × η_b. Self-locking drives (η_b ≤ 0) are out of scope: lowering a
    /// load through them needs actuator power, which this model cannot
    /// express invertibly.
    pub backward: f64,
}

impl Efficiency {
    /// A lossless drive.
    pub const IDEAL: Efficiency = Efficiency { forward: 1.0, backward: 1.0 };

    /// Checks both efficiencies are in (0, 1]; `field` names the parameter
    /// in the error.
    pub fn validate(&self, field: DriveParam) -> Result<(), DriveError> {
        for value in [self.forward, self.backward] {
            if !(value.is_finite() && value > 0.0 && value <= 1.0) {
                return Err(DriveError::Parameter { field, value, expected: "an efficiency in (0, 1]" });
            }
        }
        Ok(())
    }

    /// The actuator effort for the lossless effort `ideal` when the joint
    /// (ideal) power is `joint_power`.
    pub fn actuator_effort(&self, ideal: f64, joint_power: f64) -> (f64, PowerFlow) {
        if joint_power >= 0.0 {
            (ideal / self.forward, PowerFlow::Motoring)
        } else {
            (ideal * self.backward, PowerFlow::BackDriven)
        }
    }

    /// The joint-side effort for the lossless effort `ideal` (the
    /// actuator's effort carried through the ratio) when the actuator
    /// power is `actuator_power`: the inverse of
    /// [`Efficiency::actuator_effort`].
    pub fn joint_effort(&self, ideal: f64, actuator_power: f64) -> (f64, PowerFlow) {
        if actuator_power >= 0.0 {
            (ideal * self.forward, PowerFlow::Motoring)
        } else {
            (ideal / self.backward, PowerFlow::BackDriven)
        }
    }
}

/// A drive parameter an error names: a typed quantity, so that the API
/// maps each to its field of the request with one exhaustive match.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DriveParam {
    /// A gear's ratio.
    Ratio,
    /// A drive's forward/backward efficiency.
    Efficiency,
    /// The servo horn's mounting offset \[rad\].
    MountingOffset,
    /// The knee screw's pitch \[m\].
    ScrewPitch,
    /// A spring's stiffness \[N/m\].
    SpringStiffness,
    /// A spring's largest force \[N\].
    SpringMaxForce,
    /// The knee screw's length range \[m\].
    ScrewLengthRange,
    /// The knee screw's pivot on the thigh \[m\].
    ThighPoint,
    /// The knee screw's pivot on the calf \[m\].
    CalfPoint,
    /// A linear actuator's stroke \[m\].
    Stroke,
    /// A prismatic link's extension at q = 0 \[m\].
    ExtensionAtZero,
    /// A revolute link's pin on the parent \[m\].
    ParentPoint,
    /// A revolute link's pin on the child \[m\].
    ChildPoint,
    /// A revolute link's pin-to-pin length, retracted \[m\].
    RetractedLength,
    /// The ankle's rod attachment points on the foot \[m\].
    FootPoints,
    /// The ankle's slider lines \[m\].
    SliderLines,
    /// The ankle's rod length \[m\].
    RodLength,
    /// The ankle's drum radii \[m\].
    DrumRadius,
    /// The ankle's slider travel \[m\].
    SliderTravel,
    /// A motor's torque limit \[N·m\].
    MotorTorque,
    /// A motor's speed limit \[rad/s\].
    MotorSpeed,
    /// The ankle motors' torque and speed limits.
    MotorLimits,
    /// A sample count.
    Samples,
    /// An actuator's rotor inertia or moving mass.
    ActuatorInertia,
}

impl DriveParam {
    /// Its name in messages (`"screw_pitch_m"`).
    pub fn name(self) -> &'static str {
        match self {
            DriveParam::Ratio => "ratio",
            DriveParam::Efficiency => "efficiency",
            DriveParam::MountingOffset => "mounting_offset_rad",
            DriveParam::ScrewPitch => "screw_pitch_m",
            DriveParam::SpringStiffness => "spring_stiffness_n_per_m",
            DriveParam::SpringMaxForce => "spring_max_force_n",
            DriveParam::ScrewLengthRange => "screw_length_range_m",
            DriveParam::ThighPoint => "thigh_point_m",
            DriveParam::CalfPoint => "calf_point_m",
            DriveParam::Stroke => "stroke_m",
            DriveParam::ExtensionAtZero => "extension_at_zero_m",
            DriveParam::ParentPoint => "parent_point_m",
            DriveParam::ChildPoint => "child_point_m",
            DriveParam::RetractedLength => "retracted_length_m",
            DriveParam::FootPoints => "foot_points_m",
            DriveParam::SliderLines => "slider_lines_m",
            DriveParam::RodLength => "rod_length_m",
            DriveParam::DrumRadius => "drum_radius_m",
            DriveParam::SliderTravel => "slider_travel_m",
            DriveParam::MotorTorque => "motor.torque_nm",
            DriveParam::MotorSpeed => "motor.speed_rad_s",
            DriveParam::MotorLimits => "motor limits",
            DriveParam::Samples => "samples",
            DriveParam::ActuatorInertia => "actuator_inertia",
        }
    }
}

/// What is wrong with a drive's parameters or inputs, or why a pose
/// cannot be mapped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DriveError {
    /// A parameter is out of its domain.
    Parameter {
        /// The parameter.
        field: DriveParam,
        /// The value given (one coordinate for a point).
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// An input is NaN or infinite.
    NonFinite {
        /// The input (`"joint"`, `"actuator"`, `"position"`, …).
        field: &'static str,
    },
    /// A slice has the wrong length for this drive.
    Dimension {
        /// The argument.
        field: &'static str,
        /// The length this drive needs.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A revolute linkage (the knee's screw, a linear actuator on a link)
    /// is at or beyond a dead centre: the lever arm vanishes, the actuator
    /// cannot move or hold the joint. Its working range is the open
    /// interval `range`.
    DeadCentre {
        /// The joint position \[rad\].
        position: f64,
        /// The working range between the two dead centres \[rad\].
        range: [f64; 2],
    },
    /// An ankle rod cannot reach its slider's line (eq 12's square root is
    /// imaginary).
    NoAssembly {
        /// The slider, 0 or 1.
        slider: usize,
        /// The ankle joints (q11, q12) \[rad\].
        position: [f64; 2],
    },
    /// The ankle's Jacobian is singular here.
    AnkleSingular {
        /// The ankle joints (q11, q12) \[rad\].
        position: [f64; 2],
        /// Which singularity.
        kind: AnkleSingularity,
    },
    /// A result is not finite (a pose too close to a singularity, or
    /// inputs too large).
    Overflow {
        /// The result.
        field: &'static str,
    },
}

/// The two ways the two-slider ankle becomes singular.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AnkleSingularity {
    /// A rod is perpendicular to its slide (eq 12's root is 0): the slider
    /// would move infinitely fast; the edge of the assembly.
    RodPerpendicular {
        /// The slider, 0 or 1.
        slider: usize,
    },
    /// det J = 0: the foot can move with both sliders locked, and no pair
    /// of slider forces resists a torque about that direction.
    Jacobian,
}

impl fmt::Display for DriveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Parameter { field, value, expected } => {
                write!(f, "{} must be {expected}, got {value}", field.name())
            }
            Self::NonFinite { field } => write!(f, "{field} is not finite"),
            Self::Dimension { field, expected, got } => {
                write!(f, "{field} needs {expected} entries for this drive, got {got}")
            }
            Self::DeadCentre { position, range } => write!(
                f,
                "the linkage is at or beyond a dead centre at q = {position} rad: it works only in ({}, {}) rad",
                range[0], range[1]
            ),
            Self::NoAssembly { slider, position } => write!(
                f,
                "ankle rod {} cannot reach its slider at (q11, q12) = ({}, {}) rad",
                slider + 1,
                position[0],
                position[1]
            ),
            Self::AnkleSingular { position, kind } => {
                let what = match kind {
                    AnkleSingularity::RodPerpendicular { slider } => {
                        format!("rod {} is perpendicular to its slide", slider + 1)
                    }
                    AnkleSingularity::Jacobian => "det J = 0".to_string(),
                };
                write!(f, "the ankle is singular at (q11, q12) = ({}, {}) rad: {what}", position[0], position[1])
            }
            Self::Overflow { field } => write!(f, "{field} is not finite (too close to a singularity?)"),
        }
    }
}

impl std::error::Error for DriveError {}

/// Any drive, so the sizing code can treat them alike. One-joint drives
/// take and return slices of length 1, the ankle of length 2.
#[derive(Debug, Clone, PartialEq)]
pub enum Drive {
    /// Gear or harmonic drive.
    Gear(GearDrive),
    /// Zhu & Thomas 2023's ball-screw knee.
    BallScrewKnee(BallScrewKnee),
    /// Zhu & Thomas 2023's two-slider cable-driven ankle (two joints, two motors),
    /// in the paper's joints (q11, q12): map the FORREST preset's (pitch,
    /// roll) with [`ParallelAnkle::paper_from_preset`].
    ParallelAnkle(ParallelAnkle),
    /// A linear actuator on a prismatic or revolute joint.
    LinearLink(LinearLink),
    /// A hobby servo driving its joint directly.
    Servo(ServoDrive),
}

impl Drive {
    /// How many joints (and actuators) the drive couples: 2 for the ankle,
    /// 1 otherwise.
    pub fn joint_count(&self) -> usize {
        match self {
            Drive::ParallelAnkle(_) => 2,
            _ => 1,
        }
    }

    /// Whether the actuator produces a torque or a force.
    pub fn actuator_effort(&self) -> EffortKind {
        match self {
            Drive::LinearLink(_) => EffortKind::Force,
            _ => EffortKind::Torque,
        }
    }

    /// Whether the joint takes a torque or a force.
    pub fn joint_effort(&self) -> EffortKind {
        match self {
            Drive::LinearLink(link) => link.joint_effort(),
            _ => EffortKind::Torque,
        }
    }

    /// Joint side → actuator side: `joints` and `out` both of length
    /// [`Drive::joint_count`].
    pub fn actuator_side_to(&self, joints: &[JointState], out: &mut [ActuatorState]) -> Result<(), DriveError> {
        let n = self.joint_count();
        check_len("joints", joints.len(), n)?;
        check_len("out", out.len(), n)?;
        match self {
            Drive::Gear(d) => out[0] = d.to_actuator(joints[0])?,
            Drive::BallScrewKnee(d) => out[0] = d.to_actuator(joints[0])?,
            Drive::LinearLink(d) => out[0] = d.to_actuator(joints[0])?,
            Drive::Servo(d) => out[0] = d.to_actuator(joints[0])?,
            Drive::ParallelAnkle(d) => {
                let a = d.to_actuator([joints[0], joints[1]])?;
                out.copy_from_slice(&a);
            }
        }
        Ok(())
    }

    /// Actuator side → joint side at joint `positions`: `positions`,
    /// `actuators` and `out` all of length [`Drive::joint_count`].
    pub fn joint_side_to(
        &self,
        positions: &[f64],
        actuators: &[ActuatorLoad],
        out: &mut [JointState],
    ) -> Result<(), DriveError> {
        let n = self.joint_count();
        check_len("positions", positions.len(), n)?;
        check_len("actuators", actuators.len(), n)?;
        check_len("out", out.len(), n)?;
        match self {
            Drive::Gear(d) => out[0] = d.to_joint(positions[0], actuators[0])?,
            Drive::BallScrewKnee(d) => out[0] = d.to_joint(positions[0], actuators[0])?,
            Drive::LinearLink(d) => out[0] = d.to_joint(positions[0], actuators[0])?,
            Drive::Servo(d) => out[0] = d.to_joint(positions[0], actuators[0])?,
            Drive::ParallelAnkle(d) => {
                let j = d.to_joint([positions[0], positions[1]], [actuators[0], actuators[1]])?;
                out.copy_from_slice(&j);
            }
        }
        Ok(())
    }

    /// The actuators' inertia reflected to the joints at `positions`:
    /// `actuator_inertia` holds each actuator's rotor inertia \[kg·m²\] (or
    /// moving mass \[kg\] for a linear actuator), `out` receives the
    /// `n × n` joint-space inertia, row-major (\[kg·m²\] for revolute
    /// joints, \[kg\] for prismatic ones). It is `Gᵀ diag(J_a) G` with
    /// `G = ∂θ_actuator/∂q`; the velocity-product term `J_a Ġ q̇` of a
    /// position-dependent ratio is left out.
    pub fn reflected_inertia_to(
        &self,
        positions: &[f64],
        actuator_inertia: &[f64],
        out: &mut [f64],
    ) -> Result<(), DriveError> {
        let n = self.joint_count();
        check_len("positions", positions.len(), n)?;
        check_len("actuator_inertia", actuator_inertia.len(), n)?;
        check_len("out", out.len(), n * n)?;
        match self {
            Drive::Gear(d) => out[0] = d.reflected_inertia(actuator_inertia[0])?,
            Drive::BallScrewKnee(d) => out[0] = d.reflected_inertia(positions[0], actuator_inertia[0])?,
            Drive::LinearLink(d) => out[0] = d.reflected_inertia(positions[0], actuator_inertia[0])?,
            Drive::Servo(d) => out[0] = d.reflected_inertia(actuator_inertia[0])?,
            Drive::ParallelAnkle(d) => {
                let m =
                    d.reflected_inertia([positions[0], positions[1]], [actuator_inertia[0], actuator_inertia[1]])?;
                out.copy_from_slice(&[m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]]);
            }
        }
        Ok(())
    }
}

/// A drive with the signs that carry a robot's joints into the drive's own
/// convention (the parallel ankle's paper joints against a preset's; 1
/// otherwise): the drive sees `sign · (q, q̇, τ)` of each joint.
#[derive(Debug, Clone, PartialEq)]
pub struct SignedDrive {
    /// The drive.
    pub drive: Drive,
    /// Per joint, 1 or −1.
    pub signs: [f64; 2],
}

impl SignedDrive {
    /// `drive` with the robot's joints in its own convention.
    pub fn new(drive: Drive) -> SignedDrive {
        SignedDrive { drive, signs: [1.0; 2] }
    }

    /// Maps joint states (in the robot's convention) to the actuators.
    pub fn to_actuators(&self, joints: &[JointState], out: &mut [ActuatorState]) -> Result<(), DriveError> {
        let mut j = [JointState::default(); 2];
        for (k, s) in joints.iter().enumerate() {
            let sign = self.signs[k];
            j[k] = JointState { position: sign * s.position, velocity: sign * s.velocity, effort: sign * s.effort };
        }
        self.drive.actuator_side_to(&j[..joints.len()], out)
    }
}

fn check_len(field: &'static str, got: usize, expected: usize) -> Result<(), DriveError> {
    if got == expected { Ok(()) } else { Err(DriveError::Dimension { field, expected, got }) }
}

/// Checks a joint state is finite.
pub(crate) fn check_joint(joint: &JointState) -> Result<(), DriveError> {
    if joint.position.is_finite() && joint.velocity.is_finite() && joint.effort.is_finite() {
        Ok(())
    } else {
        Err(DriveError::NonFinite { field: "joint" })
    }
}

/// Checks an actuator load and a joint position are finite.
pub(crate) fn check_load(position: f64, load: &ActuatorLoad) -> Result<(), DriveError> {
    if !position.is_finite() {
        return Err(DriveError::NonFinite { field: "position" });
    }
    if load.velocity.is_finite() && load.effort.is_finite() {
        Ok(())
    } else {
        Err(DriveError::NonFinite { field: "actuator" })
    }
}

/// Checks an actuator inertia is finite and ≥ 0.
pub(crate) fn check_inertia(value: f64) -> Result<(), DriveError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(DriveError::Parameter { field: DriveParam::ActuatorInertia, value, expected: "finite and ≥ 0" })
    }
}

/// A finite result, or [`DriveError::Overflow`].
pub(crate) fn finite(value: f64, field: &'static str) -> Result<f64, DriveError> {
    if value.is_finite() { Ok(value) } else { Err(DriveError::Overflow { field }) }
}

/// A positive finite parameter.
pub(crate) fn positive(value: f64, field: DriveParam) -> Result<(), DriveError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(DriveError::Parameter { field, value, expected: "finite and > 0" })
    }
}

/// The one-joint map through ratio `ratio` (actuator displacement per
/// joint displacement, non-zero): the module doc's equations.
pub(crate) fn ratio_to_actuator(
    ratio: f64,
    efficiency: Efficiency,
    joint: JointState,
    position: f64,
    limits: LimitFlags,
) -> Result<ActuatorState, DriveError> {
    let velocity = finite(ratio * joint.velocity, "actuator velocity")?;
    let (effort, flow) = efficiency.actuator_effort(joint.effort / ratio, joint.power());
    let effort = finite(effort, "actuator effort")?;
    Ok(ActuatorState { position: finite(position, "actuator position")?, velocity, effort, flow, limits })
}

/// The inverse of [`ratio_to_actuator`] at joint position `position`.
pub(crate) fn ratio_to_joint(
    ratio: f64,
    efficiency: Efficiency,
    position: f64,
    load: ActuatorLoad,
) -> Result<JointState, DriveError> {
    let velocity = finite(load.velocity / ratio, "joint velocity")?;
    let (effort, _) = efficiency.joint_effort(load.effort * ratio, load.effort * load.velocity);
    Ok(JointState { position, velocity, effort: finite(effort, "joint effort")? })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// η_f = 0.8, η_b = 0.5 on an ideal effort of 10: motoring gives
    /// 10/0.8 = 12.5, back-driven 10·0.5 = 5; the inverse maps undo both;
    /// holding (zero power) is motoring.
    #[test]
    fn efficiency_by_hand_and_inverse() {
        let e = Efficiency { forward: 0.8, backward: 0.5 };
        assert_eq!(e.actuator_effort(10.0, 3.0), (12.5, PowerFlow::Motoring));
        assert_eq!(e.actuator_effort(10.0, -3.0), (5.0, PowerFlow::BackDriven));
        assert_eq!(e.actuator_effort(10.0, 0.0).1, PowerFlow::Motoring);
        assert_eq!(e.joint_effort(12.5, 1.0), (10.0, PowerFlow::Motoring));
        assert_eq!(e.joint_effort(5.0, -1.0), (10.0, PowerFlow::BackDriven));
        assert!(e.validate(DriveParam::Efficiency).is_ok());
        for bad in [0.0, -0.1, 1.1, f64::NAN] {
            let err = Efficiency { forward: 0.9, backward: bad }.validate(DriveParam::Efficiency);
            assert!(matches!(err, Err(DriveError::Parameter { field: DriveParam::Efficiency, .. })), "{bad}");
        }
    }

    /// The enum dispatches to each drive and checks the slice lengths.
    #[test]
    fn drive_enum_dispatches_and_checks_dimensions() {
        let knee = BallScrewKnee::forrest();
        let joint = JointState { position: -0.5, velocity: 1.0, effort: 50.0 };
        let drive = Drive::BallScrewKnee(knee.clone());
        let mut out = [ActuatorState::default()];
        drive.actuator_side_to(&[joint], &mut out).unwrap();
        assert_eq!(out[0], knee.to_actuator(joint).unwrap());
        let mut back = [JointState::default()];
        drive.joint_side_to(&[joint.position], &[out[0].load()], &mut back).unwrap();
        assert!((back[0].effort - joint.effort).abs() < 1e-9 && (back[0].velocity - joint.velocity).abs() < 1e-12);
        let err = drive.actuator_side_to(&[joint, joint], &mut out);
        assert_eq!(err, Err(DriveError::Dimension { field: "joints", expected: 1, got: 2 }));

        let ankle = Drive::ParallelAnkle(ParallelAnkle::forrest());
        assert_eq!(ankle.joint_count(), 2);
        let mut two = [ActuatorState::default(); 2];
        ankle.actuator_side_to(&[joint, JointState::default()], &mut two).unwrap();
        let mut inertia = [0.0; 4];
        ankle.reflected_inertia_to(&[0.0, 0.0], &[1e-4, 1e-4], &mut inertia).unwrap();
        assert!(inertia[0] > 0.0 && (inertia[1] - inertia[2]).abs() < 1e-15);
        let err = ankle.reflected_inertia_to(&[0.0, 0.0], &[1e-4, 1e-4], &mut [0.0; 2]);
        assert_eq!(err, Err(DriveError::Dimension { field: "out", expected: 4, got: 2 }));

        let link = Drive::LinearLink(LinearLink::virgala2022_l12());
        assert_eq!((link.actuator_effort(), link.joint_effort()), (EffortKind::Force, EffortKind::Force));
        let servo = Drive::Servo(ServoDrive::default());
        assert_eq!((servo.actuator_effort(), servo.joint_effort()), (EffortKind::Torque, EffortKind::Torque));
        let gear = Drive::Gear(GearDrive::new(GearParams::harmonic(100.0)).unwrap());
        let mut m = [0.0];
        gear.reflected_inertia_to(&[0.3], &[1e-5], &mut m).unwrap();
        assert!((m[0] - 0.1).abs() < 1e-12);
    }
}
