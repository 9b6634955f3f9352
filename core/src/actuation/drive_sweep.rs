//! A drive swept over a range of joint positions: its ratio, the joint
//! effort and speed an actuator's limits give through it, the ball-screw
//! knee's lever arm and stiffness (Zhu & Thomas 2023 eqs 5–8, Fig. 8), and
//! for the parallel ankle a grid of poses with reach, slider positions and
//! capability (Figs. 10–11).
//!
//! Every one-joint drive is swept the same way, from its own map: at a
//! position q the joint → actuator map of a unit joint speed gives the
//! ratio N(q) = ω_actuator / q̇ \[rad/rad | m/rad | 1\] and the actuator
//! position; the actuator → joint map of the actuator's peak effort at rest
//! gives the joint effort available, τ_max N(q) η_f \[N·m | N\]; the joint
//! speed available is ω_max / |N(q)| \[rad/s | m/s\].
//!
//! Positions are `n` evenly spaced samples from `range[0]` to `range[1]`,
//! the last exactly `range[1]`. Without a range a drive with a working
//! range of its own (the knee between its dead centres, a linear link
//! within its stroke) is swept over it with every open end — a dead
//! centre, where N vanishes — stepped inside by a millionth of the span.

use super::ball_screw_knee::MotorLimits;
use super::catalog::{Actuator, Ratings};
use super::linear_link::RangeEnd;
use super::parallel_ankle::{AnkleCapability, AnkleMotorLimits, AnkleReach};
use super::{ActuatorLoad, ActuatorState, Drive, DriveError, JointState, ParallelAnkle, SignedDrive};
use crate::cancel::{Cancel, Cancelled};
use std::fmt;

/// An actuator's peak effort \[N·m | N\] and peak speed \[rad/s | m/s\],
/// where it has one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakLimits {
    /// Peak effort at the actuator.
    pub effort: f64,
    /// Peak speed at the actuator.
    pub speed: Option<f64>,
}

/// An actuator's peak effort and speed at a supply voltage (the rating
/// [`Actuator::rating_for`] picks: the strongest when none is given or the
/// actuator has none at it).
pub fn peak_limits(a: &Actuator, supply_v: Option<f64>) -> PeakLimits {
    let (effort, speed) = match a.ratings() {
        Ratings::RotaryServo(_) | Ratings::JointDrive(_) => a
            .rating_for(supply_v)
            .map_or((0.0, None), |x| (x.torque_speed.peak_torque_nm(), x.torque_speed.max_speed_radps())),
        Ratings::LinearActuator(l) => (l.max_force_n, l.no_load_speed_mps),
    };
    PeakLimits { effort, speed }
}

/// Sample `k` of `n` evenly spaced from `range[0]` to `range[1]`, the
/// last exactly `range[1]`.
pub fn linspace(range: [f64; 2], n: usize, k: usize) -> f64 {
    if k + 1 == n { range[1] } else { range[0] + (range[1] - range[0]) * k as f64 / (n - 1) as f64 }
}

/// The positions a drive works in \[rad | m\]: the knee between its dead
/// centres, a linear link within its stroke; `None` for the others.
pub fn working_range(drive: &Drive) -> Option<[f64; 2]> {
    match drive {
        Drive::BallScrewKnee(k) => Some(k.working_range()),
        Drive::LinearLink(l) => {
            let r = l.joint_range();
            Some([r.min, r.max])
        }
        Drive::Gear(_) | Drive::ParallelAnkle(_) | Drive::Servo(_) => None,
    }
}

/// The range to sweep when none is given: the working range with its open
/// ends (dead centres) stepped inside by a millionth of its span; `None`
/// for a drive without one.
pub fn default_range(drive: &Drive) -> Option<[f64; 2]> {
    let w = working_range(drive)?;
    let inset = 1e-6 * (w[1] - w[0]);
    let open = |end: RangeEnd| if end == RangeEnd::DeadCentre { inset } else { 0.0 };
    Some(match drive {
        Drive::LinearLink(l) => {
            let r = l.joint_range();
            [r.min + open(r.min_end), r.max - open(r.max_end)]
        }
        _ => [w[0] + inset, w[1] - inset],
    })
}

/// A one-joint drive along its range.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveCurve {
    /// Joint positions \[rad | m\].
    pub positions: Vec<f64>,
    /// Actuator position: shaft angle from its angle at q = 0 \[rad\], or extension \[m\].
    pub actuator_positions: Vec<f64>,
    /// N(q) = actuator speed / joint speed.
    pub ratio: Vec<f64>,
    /// Whether the actuator (screw, rod) is outside its travel there.
    pub outside_travel: Vec<bool>,
    /// With limits: the joint effort the actuator's peak gives \[N·m | N\], motoring.
    pub max_joint_effort: Option<Vec<f64>>,
    /// With a peak speed: the joint speed it gives \[rad/s | m/s\].
    pub max_joint_speed: Option<Vec<f64>>,
    /// The ball-screw knee's own curves, for that drive.
    pub knee: Option<KneeCurves>,
    /// The drive's working range ([`working_range`]).
    pub working_range: Option<[f64; 2]>,
}

/// The ball-screw knee along the range.
#[derive(Debug, Clone, PartialEq)]
pub struct KneeCurves {
    /// Lever arm h \[m\], eq 5.
    pub lever_arm_m: Vec<f64>,
    /// Stiffness k_s h² \[N·m/rad\], eq 8.
    pub stiffness_nm_per_rad: Vec<f64>,
    /// The torque the spring's largest force allows \[N·m\].
    pub spring_limited_torque_nm: Vec<f64>,
    /// Where the lever arm peaks \[rad\] and its value \[m\].
    pub lever_arm_peak: [f64; 2],
}

/// Why a sweep stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepError {
    /// The drive could not map a position of the range.
    Drive(DriveError),
    /// The ratio vanishes inside the range (a dead centre): the joint
    /// speed is unbounded there.
    UnboundedSpeed,
    /// The caller's token was set.
    Cancelled,
}

impl From<DriveError> for SweepError {
    fn from(e: DriveError) -> Self {
        SweepError::Drive(e)
    }
}

impl From<Cancelled> for SweepError {
    fn from(_: Cancelled) -> Self {
        SweepError::Cancelled
    }
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SweepError::Drive(e) => e.fmt(f),
            SweepError::UnboundedSpeed => {
                f.write_str("the ratio vanishes inside the range (a dead centre): the joint speed is unbounded there")
            }
            SweepError::Cancelled => Cancelled.fmt(f),
        }
    }
}

impl std::error::Error for SweepError {}

/// Sweeps a one-joint drive over `n` ≥ 2 positions of `range`, carrying
/// `limits` (the actuator's peaks) to the joint; polls `cancel` once per
/// position.
pub fn sweep_curve(
    drive: &SignedDrive,
    range: [f64; 2],
    n: usize,
    limits: Option<PeakLimits>,
    cancel: &Cancel,
) -> Result<DriveCurve, SweepError> {
    let mut curve = DriveCurve {
        positions: Vec::with_capacity(n),
        actuator_positions: Vec::with_capacity(n),
        ratio: Vec::with_capacity(n),
        outside_travel: Vec::with_capacity(n),
        max_joint_effort: limits.map(|_| Vec::with_capacity(n)),
        max_joint_speed: limits.and_then(|l| l.speed).map(|_| Vec::with_capacity(n)),
        knee: None,
        working_range: working_range(&drive.drive),
    };
    let mut act = [ActuatorState::default()];
    let mut joint = [JointState::default()];
    for k in 0..n {
        cancel.check()?;
        let q = linspace(range, n, k);
        let unit = JointState { position: q, velocity: 1.0, effort: 0.0 };
        drive.to_actuators(&[unit], &mut act)?;
        let ratio = act[0].velocity;
        curve.positions.push(q);
        curve.actuator_positions.push(act[0].position);
        curve.ratio.push(ratio);
        curve.outside_travel.push(act[0].limits.travel);
        if let Some(PeakLimits { effort, speed }) = limits {
            drive.drive.joint_side_to(&[q], &[ActuatorLoad { velocity: 0.0, effort }], &mut joint)?;
            if let Some(v) = curve.max_joint_effort.as_mut() {
                v.push(joint[0].effort.abs());
            }
            if let (Some(v), Some(s)) = (curve.max_joint_speed.as_mut(), speed) {
                v.push(s / ratio.abs());
            }
        }
    }
    if let Drive::BallScrewKnee(knee) = &drive.drive {
        // The knee's own curve for the spring and stiffness; the motor
        // limits only scale its torque and speed columns, which come from
        // the generic maps above.
        let points = knee.curve(MotorLimits { torque_nm: 1.0, speed_rad_s: 1.0 }, range, n)?;
        let peak = knee.max_lever_arm();
        curve.knee = Some(KneeCurves {
            lever_arm_m: points.iter().map(|p| p.lever_arm_m).collect(),
            stiffness_nm_per_rad: points.iter().map(|p| p.stiffness_nm_per_rad).collect(),
            spring_limited_torque_nm: points.iter().map(|p| p.spring_limited_torque_nm).collect(),
            lever_arm_peak: [peak.position_rad, peak.lever_arm_m],
        });
    }
    if curve.max_joint_speed.as_ref().is_some_and(|v| v.iter().any(|x| !x.is_finite())) {
        return Err(SweepError::UnboundedSpeed);
    }
    Ok(curve)
}

/// One pose of the ankle's grid, in the robot's joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnklePose {
    /// The robot's (first, second) joint angles \[rad\].
    pub position_rad: [f64; 2],
    /// Assembly, singularity and slider travel there.
    pub reach: AnkleReach,
    /// With motor limits, where assembled and non-singular: the joint
    /// torques and speeds at the motors' peaks, in the robot's signs.
    pub capability: Option<AnkleCapability>,
}

/// The parallel ankle over the `n × n` grid of `range_1 × range_2` (the
/// robot's joints, carried into the paper's by `signs`), first joint outer;
/// with `motor`, the capability at every reachable pose. Polls `cancel`
/// once per pose.
pub fn sweep_ankle(
    ankle: &ParallelAnkle,
    signs: [f64; 2],
    ranges: [[f64; 2]; 2],
    n: usize,
    motor: Option<AnkleMotorLimits>,
    cancel: &Cancel,
) -> Result<Vec<AnklePose>, SweepError> {
    let s = signs;
    let signed = |v: [f64; 2]| [s[0] * v[0], s[1] * v[1]];
    let mut grid = Vec::with_capacity(n * n);
    for i in 0..n {
        for k in 0..n {
            cancel.check()?;
            let robot = [linspace(ranges[0], n, i), linspace(ranges[1], n, k)];
            let q = signed(robot);
            let reach = ankle.reach(q)?;
            let assembled = matches!(reach, AnkleReach::Reachable { .. } | AnkleReach::OutsideTravel { .. });
            let capability = match motor {
                Some(m) if assembled => ankle.capability(q, m).ok().map(|c| AnkleCapability {
                    torque_same_nm: signed(c.torque_same_nm),
                    torque_opposite_nm: signed(c.torque_opposite_nm),
                    velocity_same_rad_s: signed(c.velocity_same_rad_s),
                    velocity_opposite_rad_s: signed(c.velocity_opposite_rad_s),
                }),
                _ => None,
            };
            grid.push(AnklePose { position_rad: robot, reach, capability });
        }
    }
    Ok(grid)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::{
        AnkleParams, BallScrewKnee, Efficiency, GearDrive, GearParams, KneeParams, LinearLink, LinearLinkParams,
    };

    /// Five samples of [0, 1] are quarters, the last exactly 1.
    #[test]
    fn linspace_ends_on_the_range() {
        let v: Vec<f64> = (0..5).map(|k| linspace([0.0, 1.0], 5, k)).collect();
        assert_eq!(v, [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(linspace([0.1, 0.7], 3, 2), 0.7);
    }

    /// The knee's default range is its working range stepped in at both
    /// dead centres by 1e-6 of the span (exact to round-off, 1e-15 rad);
    /// a gear has none.
    #[test]
    fn default_ranges_step_inside_dead_centres() {
        let knee = Drive::BallScrewKnee(BallScrewKnee::new(KneeParams::default()).unwrap());
        let w = working_range(&knee).unwrap();
        let r = default_range(&knee).unwrap();
        let inset = 1e-6 * (w[1] - w[0]);
        assert!((r[0] - (w[0] + inset)).abs() < 1e-15 && (r[1] - (w[1] - inset)).abs() < 1e-15, "{r:?} {w:?}");
        // The prismatic L12 ends at its stroke, not at a dead centre: no inset.
        let link = Drive::LinearLink(LinearLink::new(LinearLinkParams::virgala2022_l12()).unwrap());
        assert_eq!(default_range(&link), working_range(&link));
        assert_eq!(default_range(&Drive::Gear(GearDrive::new(GearParams::ideal(5.0)).unwrap())), None);
    }

    /// A gear of ratio 100 carries 0.5 N·m and 10 rad/s to 50 N·m and
    /// 0.1 rad/s at every position (one product each: 1e-12).
    #[test]
    fn a_gear_sweep_scales_the_limits_by_its_ratio() {
        let gear = SignedDrive::new(Drive::Gear(GearDrive::new(GearParams::ideal(100.0)).unwrap()));
        let limits = PeakLimits { effort: 0.5, speed: Some(10.0) };
        let c = sweep_curve(&gear, [-1.0, 1.0], 3, Some(limits), Cancel::never()).unwrap();
        assert_eq!(c.positions, [-1.0, 0.0, 1.0]);
        assert!(c.ratio.iter().all(|&n| (n - 100.0).abs() < 1e-12));
        assert!(c.max_joint_effort.unwrap().iter().all(|&t| (t - 50.0).abs() < 1e-12));
        assert!(c.max_joint_speed.unwrap().iter().all(|&w| (w - 0.1).abs() < 1e-12));
        assert!(c.knee.is_none() && c.working_range.is_none());
        let stop = Cancel::new();
        stop.cancel();
        assert_eq!(sweep_curve(&gear, [-1.0, 1.0], 3, None, &stop), Err(SweepError::Cancelled));
    }

    /// Across the knee's dead centre the ratio vanishes: with a speed
    /// limit the sweep is refused rather than reporting an infinite speed.
    #[test]
    fn a_dead_centre_inside_the_range_is_refused() {
        let knee = BallScrewKnee::new(KneeParams { efficiency: Efficiency::IDEAL, ..KneeParams::default() }).unwrap();
        let w = knee.working_range();
        let drive = SignedDrive::new(Drive::BallScrewKnee(knee));
        let limits = PeakLimits { effort: 1.0, speed: Some(100.0) };
        let across = [w[0] - 0.1, w[0] + 0.1];
        let e = sweep_curve(&drive, across, 11, Some(limits), Cancel::never());
        assert!(matches!(e, Err(SweepError::Drive(_) | SweepError::UnboundedSpeed)), "{e:?}");
        let inside = sweep_curve(&drive, default_range(&drive.drive).unwrap(), 11, Some(limits), Cancel::never());
        assert!(inside.unwrap().knee.is_some());
    }

    /// The FORREST ankle's neutral pose is reachable with det J ≠ 0 and a
    /// capability with both motor limits; the grid is n² poses, first
    /// joint outer.
    #[test]
    fn the_ankle_grid_reaches_neutral() {
        let ankle = ParallelAnkle::new(AnkleParams::default()).unwrap();
        let motor = AnkleMotorLimits { torque_nm: [8.5; 2], speed_rad_s: [42.0; 2] };
        let signs = crate::actuation::parallel_ankle::PRESET_TO_PAPER_SIGNS;
        let g = sweep_ankle(&ankle, signs, [[-0.4, 0.4]; 2], 3, Some(motor), Cancel::never()).unwrap();
        assert_eq!(g.len(), 9);
        assert_eq!((g[1].position_rad, g[3].position_rad), ([-0.4, 0.0], [0.0, -0.4]));
        assert_eq!(g[4].position_rad, [0.0, 0.0]);
        assert!(matches!(g[4].reach, AnkleReach::Reachable { det_jacobian, .. } if det_jacobian != 0.0));
        assert!(g[4].capability.is_some());
    }
}
