//! Group sizing: the joints of a motion grouped into drives, every group
//! carried through its drive at every sample and held against its
//! actuator's ratings ([`super::sizing`]), with a verdict and a reason per
//! group, the lightest passing candidate actuator, the overall verdict and
//! the energy totals.
//!
//! Input: joint loads sampled every `dt` \[s\], sample-major
//! (`x[k · joints + j]`): positions q \[rad | m\], velocities q̇
//! \[rad/s | m/s\] and efforts τ \[N·m | N\]. A group is one joint (two for a
//! parallel ankle) with its [`SignedDrive`] and, optionally, an actuator.
//! Per group:
//!
//! ```text
//! (ω_a, τ_a)[k] = drive.to_actuators(s ⊙ (q, q̇, τ)[k])      every sample k, every actuator a of the drive
//! report_a      = size(actuator, τ_a, ω_a, S)               peak, RMS, torque–speed, speed, duty, holding, energy
//! verdict       = fail if any report fails or the drive's parts leave their range on any sample, else pass
//! margin        = min over the reports' rated margins
//! ```
//!
//! The drive is mapped once; every candidate of the recommendation is sized
//! on the same actuator series. Recommendation: the lightest passing
//! candidate of known mass that fits the drive ([`actuator_fits`]);
//! actuators without a published mass (the FORREST joint drives) are not
//! ranked.
//!
//! Totals: the energy E \[J\] is the sum of the sized actuators' energies;
//! for a walk of `steps` steps over `d` metres, E/steps \[J\], E/d \[J/m\] and
//! the cost of transport E / (m g d) (dimensionless) with the robot's mass
//! m \[kg\] and gravity g \[m/s²\].

use super::catalog::{Actuator, ActuatorKind};
use super::sizing::{CheckKind, SizingReport, SizingSettings, Verdict, size};
use super::{ActuatorState, Drive, DriveError, EffortKind, JointState, SignedDrive};
use crate::cancel::{Cancel, Cancelled};
use std::fmt;

/// Whether an actuator of `kind` can sit behind `drive`: a linear actuator
/// needs a linear link, a joint drive (rated at the joint) the direct
/// drive; a servo or motor fits any rotary drive. The error says why not.
pub fn actuator_fits(kind: ActuatorKind, drive: &Drive) -> Result<(), &'static str> {
    match (kind, drive) {
        (ActuatorKind::LinearActuator, Drive::LinearLink(_)) => Ok(()),
        (ActuatorKind::LinearActuator, _) => Err("a linear actuator needs a linear_link drive"),
        (_, Drive::LinearLink(_)) => Err("a linear_link drive needs a linear actuator"),
        (ActuatorKind::JointDrive, Drive::Servo(_)) => Ok(()),
        (ActuatorKind::JointDrive, _) => {
            Err("a joint drive is rated at the joint: use the direct drive, or give the motor's own ratings inline")
        }
        (ActuatorKind::RotaryServo, _) => Ok(()),
    }
}

/// Joint loads, sample-major (`x[k * joints + j]`).
#[derive(Debug, Clone, Copy)]
pub struct JointLoads<'a> {
    /// Samples.
    pub samples: usize,
    /// Joints per sample (the columns).
    pub joints: usize,
    /// Sample period \[s\].
    pub dt: f64,
    /// Positions \[rad | m\].
    pub q: &'a [f64],
    /// Velocities \[rad/s | m/s\].
    pub qd: &'a [f64],
    /// Efforts \[N·m | N\].
    pub tau: &'a [f64],
}

impl JointLoads<'_> {
    /// Column `j`'s effort at every sample.
    pub fn effort_of(&self, j: usize) -> Vec<f64> {
        (0..self.samples).map(|k| self.tau[k * self.joints + j]).collect()
    }

    /// Column `j`'s speed at every sample.
    pub fn speed_of(&self, j: usize) -> Vec<f64> {
        (0..self.samples).map(|k| self.qd[k * self.joints + j]).collect()
    }
}

/// Why a group's joints do not fit its drive.
#[derive(Debug, Clone, PartialEq)]
pub enum GroupError {
    /// The drive moves `need` joints; `given` were named.
    JointCount {
        /// Joints the drive moves.
        need: usize,
        /// Joints named.
        given: usize,
    },
    /// The group's joint `index` is no joint of the motion.
    UnknownJoint {
        /// Its place in the group.
        index: usize,
    },
    /// The group's joint `index` is already in an earlier group.
    SizedTwice {
        /// Its place in the group.
        index: usize,
    },
    /// The group's joint `index` is prismatic (`true`) or revolute where
    /// the drive moves the other kind.
    WrongJointKind {
        /// Its place in the group.
        index: usize,
        /// Whether the joint is prismatic.
        prismatic: bool,
    },
}

/// The columns of a group's joints, checking that the drive moves that
/// many joints, that every name is a joint of the motion, that none is in
/// an earlier group (`seen`, one flag per joint, is updated) and, where the
/// joint kinds are known (`prismatic`), that the drive moves that kind.
pub fn group_columns(
    names: &[String],
    prismatic: Option<&[bool]>,
    drive: &Drive,
    joints: &[String],
    seen: &mut [bool],
) -> Result<Vec<usize>, GroupError> {
    let need = drive.joint_count();
    if joints.len() != need {
        return Err(GroupError::JointCount { need, given: joints.len() });
    }
    let mut columns = Vec::with_capacity(need);
    for (index, name) in joints.iter().enumerate() {
        let j = names.iter().position(|n| n == name).ok_or(GroupError::UnknownJoint { index })?;
        if std::mem::replace(&mut seen[j], true) {
            return Err(GroupError::SizedTwice { index });
        }
        if let Some(p) = prismatic.map(|p| p[j])
            && p != (drive.joint_effort() == EffortKind::Force)
        {
            return Err(GroupError::WrongJointKind { index, prismatic: p });
        }
        columns.push(j);
    }
    Ok(columns)
}

/// A joint group mapped through its drive: the actuator series.
#[derive(Debug, Clone, PartialEq)]
pub struct MappedGroup {
    /// Per actuator, its effort per sample (losses included) \[N·m | N\].
    pub effort: Vec<Vec<f64>>,
    /// Per actuator, its speed per sample \[rad/s | m/s\].
    pub speed: Vec<Vec<f64>>,
    /// Samples where the drive's own parts are out of range (screw or rod
    /// travel, spring force).
    pub limit_samples: usize,
}

/// The drive could not map a sample.
#[derive(Debug, Clone, PartialEq)]
pub struct MapError {
    /// The sample.
    pub sample: usize,
    /// Its time \[s\].
    pub t: f64,
    /// What the drive said.
    pub error: DriveError,
}

impl fmt::Display for MapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "at t = {:.3} s (sample {}): {}", self.t, self.sample, self.error)
    }
}

impl std::error::Error for MapError {}

/// The drive's joint → actuator map at every sample of the group's columns.
pub fn map_group(drive: &SignedDrive, columns: &[usize], loads: &JointLoads) -> Result<MappedGroup, MapError> {
    let (count, n, nq) = (columns.len(), loads.samples, loads.joints);
    let mut mapped = MappedGroup {
        effort: vec![Vec::with_capacity(n); count],
        speed: vec![Vec::with_capacity(n); count],
        limit_samples: 0,
    };
    let mut joints = [JointState::default(); 2];
    let mut act = [ActuatorState::default(); 2];
    for k in 0..n {
        for (c, &j) in columns.iter().enumerate() {
            let i = k * nq + j;
            joints[c] = JointState { position: loads.q[i], velocity: loads.qd[i], effort: loads.tau[i] };
        }
        drive.to_actuators(&joints[..count], &mut act[..count]).map_err(|error| MapError {
            sample: k,
            t: k as f64 * loads.dt,
            error,
        })?;
        if act[..count].iter().any(|a| a.limits.any()) {
            mapped.limit_samples += 1;
        }
        for (c, a) in act[..count].iter().enumerate() {
            mapped.effort[c].push(a.effort);
            mapped.speed[c].push(a.velocity);
        }
    }
    Ok(mapped)
}

/// A group held against one actuator.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupSizing {
    /// One report per actuator of the drive (two for the ankle).
    pub reports: Vec<SizingReport>,
    /// Fail if a report fails or the drive's parts leave their range; else pass.
    pub verdict: Verdict,
    /// The smallest margin of the reports.
    pub margin: Option<f64>,
}

/// Sizes every actuator of a group against `a`.
pub fn size_group(a: &Actuator, mapped: &MappedGroup, settings: &SizingSettings) -> GroupSizing {
    let reports: Vec<SizingReport> =
        mapped.effort.iter().zip(&mapped.speed).map(|(e, s)| size(a, e, s, settings)).collect();
    let fail = reports.iter().any(|r| r.overall == Verdict::Fail) || mapped.limit_samples > 0;
    let margin = reports.iter().filter_map(|r| r.margin).reduce(f64::min);
    GroupSizing { reports, verdict: if fail { Verdict::Fail } else { Verdict::Pass }, margin }
}

/// A sentence on a group's verdict: the binding check of the worst report
/// (for a failure every failing check is named, and the most telling one
/// explained: a speed or peak shortfall says more than the torque–speed
/// sample it causes), and the drive's own parts out of range.
pub fn reason(a: &Actuator, sizing: &GroupSizing, mapped: &MappedGroup, dt: f64) -> String {
    let verdict = sizing.verdict;
    let checks = || sizing.reports.iter().flat_map(|r| &r.checks);
    let mut s = if verdict == Verdict::Pass || checks().all(|c| c.verdict != Verdict::Fail) {
        let tightest = checks()
            .filter(|c| c.margin.is_some())
            .min_by(|x, y| x.margin.unwrap_or(f64::INFINITY).total_cmp(&y.margin.unwrap_or(f64::INFINITY)));
        match tightest {
            Some(c) if verdict == Verdict::Pass => format!(
                "{} passes; the tightest check is {} with margin ×{:.2}",
                a.name(),
                c.kind.name(),
                c.margin.unwrap_or(0.0)
            ),
            _ if verdict == Verdict::Pass => format!("{} passes every rated check", a.name()),
            _ => format!("{} fails", a.name()),
        }
    } else {
        let mut failing: Vec<_> = checks().filter(|c| c.verdict == Verdict::Fail).collect();
        let rank = |k: CheckKind| {
            [CheckKind::Speed, CheckKind::Peak, CheckKind::Rms, CheckKind::TorqueSpeed]
                .iter()
                .position(|&x| x == k)
                .unwrap_or(4)
        };
        failing.sort_by_key(|c| rank(c.kind));
        failing.dedup_by_key(|c| c.kind);
        let names: Vec<&str> = failing.iter().map(|c| c.kind.name()).collect();
        let c = failing[0];
        let at = c.worst_sample.map_or(String::new(), |k| format!(" at t = {:.3} s", k as f64 * dt));
        format!("{} fails {}; {}{at}: {}", a.name(), names.join(", "), c.kind.name(), c.reason)
    };
    if mapped.limit_samples > 0 {
        s.push_str(&format!(
            "; the drive's own parts are out of range (travel or spring force) on {} samples",
            mapped.limit_samples
        ));
    }
    s
}

/// The sentence for a group without an actuator: the recommendation, if
/// one was asked for.
pub fn unsized_reason(recommendation: Option<&Recommendation>, recommended: bool) -> String {
    match recommendation {
        Some(r) => format!("no actuator given; the lightest catalogued one that passes is {}", r.actuator.name()),
        None if recommended => "no actuator given, and no catalogued one of known mass passes".into(),
        None => "no actuator given".into(),
    }
}

/// The lightest passing candidate for a group.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Recommendation<'c> {
    /// The actuator.
    pub actuator: &'c Actuator,
    /// Its smallest margin on the group.
    pub margin: Option<f64>,
}

/// The lightest candidate of known mass that fits the drive and passes
/// (candidates of unknown mass are not ranked; of equal masses the first).
/// Stops early once `cancel` is set (the caller then reports the
/// cancellation).
pub fn recommend<'c>(
    candidates: &'c [Actuator],
    drive: &Drive,
    mapped: &MappedGroup,
    settings: &SizingSettings,
    cancel: &Cancel,
) -> Option<Recommendation<'c>> {
    candidates
        .iter()
        .take_while(|_| !cancel.is_cancelled())
        .filter(|a| a.mass_kg().is_some() && actuator_fits(a.kind(), drive).is_ok())
        .filter_map(|a| {
            let g = size_group(a, mapped, settings);
            (g.verdict == Verdict::Pass).then_some(Recommendation { actuator: a, margin: g.margin })
        })
        .min_by(|a, b| a.actuator.mass_kg().unwrap_or(0.0).total_cmp(&b.actuator.mass_kg().unwrap_or(0.0)))
}

/// One group to size.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupSpec {
    /// Its drive.
    pub drive: SignedDrive,
    /// Its joints' columns in the loads ([`group_columns`]).
    pub columns: Vec<usize>,
    /// Its actuator; without one, only a recommendation.
    pub actuator: Option<Actuator>,
}

/// One group sized.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupResult<'c> {
    /// The actuator series.
    pub mapped: MappedGroup,
    /// Against the group's actuator, if it has one.
    pub sizing: Option<GroupSizing>,
    /// In a sentence: the verdict and what limits it.
    pub reason: String,
    /// The lightest passing candidate, if recommendations were asked for and one passes.
    pub recommendation: Option<Recommendation<'c>>,
}

/// Every group sized.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupsSized<'c> {
    /// Per group, in order.
    pub groups: Vec<GroupResult<'c>>,
    /// Fail if any sized group fails, pass if all pass, `None` if none had an actuator.
    pub verdict: Option<Verdict>,
    /// The sized actuators' energy over the motion \[J\].
    pub energy: f64,
}

/// Why sizing stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum SizeGroupsError {
    /// Group `group`'s drive could not map a sample.
    Drive {
        /// The group.
        group: usize,
        /// Where and why.
        error: MapError,
    },
    /// The caller's token was set.
    Cancelled,
}

impl From<Cancelled> for SizeGroupsError {
    fn from(_: Cancelled) -> Self {
        SizeGroupsError::Cancelled
    }
}

/// Sizes every group on `loads`; with `candidates`, recommends the
/// lightest passing one per group. Polls `cancel` before and after each
/// group (and between candidates).
pub fn size_groups<'c>(
    groups: &[GroupSpec],
    loads: &JointLoads,
    settings: &SizingSettings,
    candidates: Option<&'c [Actuator]>,
    cancel: &Cancel,
) -> Result<GroupsSized<'c>, SizeGroupsError> {
    let mut out = Vec::with_capacity(groups.len());
    let mut energy = 0.0;
    let mut verdicts = Vec::new();
    for (i, g) in groups.iter().enumerate() {
        cancel.check()?;
        let mapped =
            map_group(&g.drive, &g.columns, loads).map_err(|error| SizeGroupsError::Drive { group: i, error })?;
        let sizing = g.actuator.as_ref().map(|a| size_group(a, &mapped, settings));
        let mut why = String::new();
        if let (Some(a), Some(s)) = (&g.actuator, &sizing) {
            energy += s.reports.iter().map(|r| r.energy).sum::<f64>();
            verdicts.push(s.verdict);
            why = reason(a, s, &mapped, loads.dt);
        }
        let recommendation = candidates.and_then(|c| recommend(c, &g.drive.drive, &mapped, settings, cancel));
        cancel.check()?;
        if g.actuator.is_none() {
            why = unsized_reason(recommendation.as_ref(), candidates.is_some());
        }
        out.push(GroupResult { mapped, sizing, reason: why, recommendation });
    }
    Ok(GroupsSized { groups: out, verdict: overall_verdict(&verdicts), energy })
}

/// Fail if any verdict fails, pass if all pass, `None` if there are none.
pub fn overall_verdict(verdicts: &[Verdict]) -> Option<Verdict> {
    if verdicts.is_empty() {
        None
    } else if verdicts.contains(&Verdict::Fail) {
        Some(Verdict::Fail)
    } else {
        Some(Verdict::Pass)
    }
}

/// What a walk covered: steps and distance \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walk {
    /// Steps taken.
    pub steps: usize,
    /// Distance the CoM travels \[m\].
    pub distance_m: f64,
}

/// A motion's energy per step, per metre and its cost of transport.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnergyTotals {
    /// E / steps \[J\], for a walk of at least one step.
    pub per_step: Option<f64>,
    /// E / d \[J/m\], for a walk of d > 0.
    pub per_metre: Option<f64>,
    /// E / (m g d), for a walk of d > 0 with m > 0 and g > 0.
    pub cost_of_transport: Option<f64>,
}

/// The totals of energy `energy` \[J\] over `walk`, with the robot's mass
/// \[kg\] and gravity `g` \[m/s²\].
pub fn energy_totals(energy: f64, walk: Option<Walk>, mass: Option<f64>, g: f64) -> EnergyTotals {
    let per = |x: Option<f64>| x.filter(|&x| x > 0.0).map(|x| energy / x);
    EnergyTotals {
        per_step: per(walk.map(|w| w.steps as f64)),
        per_metre: per(walk.map(|w| w.distance_m)),
        cost_of_transport: walk
            .zip(mass)
            .filter(|(w, m)| w.distance_m > 0.0 && g > 0.0 && *m > 0.0)
            .map(|(w, m)| energy / (m * g * w.distance_m)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::catalog::{Linear, Ratings, Rotary, RotaryRating, TorqueSpeed};
    use crate::actuation::{GearDrive, GearParams, LinearLink, LinearLinkParams, ServoDrive, ServoParams};

    fn servo(id: &str, mass: Option<f64>, stall: f64, speed: f64) -> Actuator {
        let rating = RotaryRating {
            supply_v: Some(6.0),
            torque_speed: TorqueSpeed::Line { stall_torque_nm: stall, no_load_speed_radps: speed },
        };
        let ratings = Ratings::RotaryServo(Rotary { ratings: vec![rating], continuous_torque_nm: None, motor: None });
        Actuator::custom(id, id, mass, ratings).unwrap()
    }

    fn linear(id: &str, mass: f64, force: f64) -> Actuator {
        let l = Linear {
            gear_ratio: None,
            stroke_m: None,
            closed_length_m: None,
            rated_supply_v: vec![],
            max_force_n: force,
            stall_force_n: None,
            max_static_force_n: None,
            no_load_speed_mps: Some(0.02),
            peak_power: None,
            back_drive_force_n: None,
            duty_cycle_limit: None,
            self_locking: false,
        };
        Actuator::custom(id, id, Some(mass), Ratings::LinearActuator(l)).unwrap()
    }

    fn direct() -> SignedDrive {
        SignedDrive::new(Drive::Servo(ServoDrive::new(ServoParams { mounting_offset_rad: 0.0 }).unwrap()))
    }

    fn gear(ratio: f64) -> SignedDrive {
        SignedDrive::new(Drive::Gear(GearDrive::new(GearParams::ideal(ratio)).unwrap()))
    }

    fn series(effort: f64, speed: f64) -> MappedGroup {
        MappedGroup { effort: vec![vec![effort; 10]], speed: vec![vec![speed; 10]], limit_samples: 0 }
    }

    const SETTINGS: SizingSettings = SizingSettings { safety_factor: 1.0, supply_v: Some(6.0), dt: 0.01 };

    /// Which actuator fits which drive, as the module doc says.
    #[test]
    fn actuator_kinds_fit_their_drives() {
        let link = Drive::LinearLink(LinearLink::new(LinearLinkParams::virgala2022_l12()).unwrap());
        assert!(actuator_fits(ActuatorKind::LinearActuator, &link).is_ok());
        assert!(actuator_fits(ActuatorKind::LinearActuator, &direct().drive).is_err());
        assert!(actuator_fits(ActuatorKind::RotaryServo, &link).is_err());
        assert!(actuator_fits(ActuatorKind::JointDrive, &direct().drive).is_ok());
        assert!(actuator_fits(ActuatorKind::JointDrive, &gear(10.0).drive).is_err());
        assert!(actuator_fits(ActuatorKind::RotaryServo, &gear(10.0).drive).is_ok());
    }

    /// Columns by name; a joint named twice, an unknown one, a count the
    /// drive does not move and a prismatic joint on a rotary drive are
    /// refused at the group's index.
    #[test]
    fn groups_find_their_columns() {
        let names: Vec<String> = ["a", "b", "c"].map(String::from).to_vec();
        let mut seen = vec![false; 3];
        let d = direct().drive;
        assert_eq!(group_columns(&names, None, &d, &["c".into()], &mut seen), Ok(vec![2]));
        assert_eq!(group_columns(&names, None, &d, &["c".into()], &mut seen), Err(GroupError::SizedTwice { index: 0 }));
        assert_eq!(
            group_columns(&names, None, &d, &["x".into()], &mut seen),
            Err(GroupError::UnknownJoint { index: 0 })
        );
        assert_eq!(
            group_columns(&names, None, &d, &["a".into(), "b".into()], &mut seen),
            Err(GroupError::JointCount { need: 1, given: 2 })
        );
        let prismatic = [false, true, false];
        assert_eq!(
            group_columns(&names, Some(&prismatic), &d, &["b".into()], &mut seen),
            Err(GroupError::WrongJointKind { index: 0, prismatic: true })
        );
    }

    /// Through an ideal gear of ratio 10 the actuator sees τ/10 and 10 q̇,
    /// exactly (one multiplication each: 1e-15 relative).
    #[test]
    fn a_gear_group_maps_every_sample() {
        let (q, qd, tau) = ([0.0, 0.1, 0.2, 0.3], [1.0, 2.0, -1.0, 0.5], [5.0, -3.0, 2.0, 8.0]);
        // Two joints, two samples: the gear moves the second column.
        let loads = JointLoads { samples: 2, joints: 2, dt: 0.5, q: &q, qd: &qd, tau: &tau };
        let m = map_group(&gear(10.0), &[1], &loads).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs();
        assert!(close(m.effort[0][0], -0.3) && close(m.effort[0][1], 0.8), "{m:?}");
        assert!(close(m.speed[0][0], 20.0) && close(m.speed[0][1], 5.0), "{m:?}");
        assert_eq!(m.limit_samples, 0);
        assert_eq!(loads.effort_of(1), vec![-3.0, 8.0]);
        assert_eq!(loads.speed_of(0), vec![1.0, -1.0]);
        // A non-finite effort is the drive's error at its sample and time.
        let bad = [5.0, -3.0, 2.0, f64::NAN];
        let loads = JointLoads { tau: &bad, ..loads };
        let e = map_group(&gear(10.0), &[1], &loads).unwrap_err();
        assert_eq!((e.sample, e.t), (1, 0.5));
        assert!(e.to_string().starts_with("at t = 0.500 s (sample 1): "), "{e}");
    }

    /// A 1 N·m servo on 0.5 N·m at rest passes with a peak margin of 2
    /// (1 / 0.5, exact); on 2 N·m it fails and the reason names the peak.
    #[test]
    fn a_group_passes_or_fails_with_its_reason() {
        let a = servo("s", Some(0.05), 1.0, 5.0);
        let ok = size_group(&a, &series(0.5, 0.0), &SETTINGS);
        assert_eq!(ok.verdict, Verdict::Pass);
        assert_eq!(ok.margin, Some(2.0));
        assert!(reason(&a, &ok, &series(0.5, 0.0), 0.01).starts_with("s passes; the tightest check is"));
        let over = series(2.0, 0.0);
        let bad = size_group(&a, &over, &SETTINGS);
        assert_eq!(bad.verdict, Verdict::Fail);
        let why = reason(&a, &bad, &over, 0.01);
        assert!(why.starts_with("s fails peak"), "{why}");
        // The drive's parts out of range fail a group whose reports pass.
        let limited = MappedGroup { limit_samples: 3, ..series(0.5, 0.0) };
        let g = size_group(&a, &limited, &SETTINGS);
        assert_eq!(g.verdict, Verdict::Fail);
        assert!(reason(&a, &g, &limited, 0.01).ends_with("on 3 samples"));
    }

    /// The lightest passing candidate of known mass that fits: of a 10 g
    /// servo of 0.1 N·m, a 20 g one of 1 N·m and a massless-unknown 5 N·m
    /// one, 0.05 N·m picks the 10 g, 0.5 N·m the 20 g, 3 N·m none; a
    /// linear actuator never sits on the direct drive.
    #[test]
    fn the_recommendation_is_the_lightest_that_passes() {
        let candidates = [
            linear("rod", 0.001, 100.0),
            servo("heavy", Some(0.02), 1.0, 5.0),
            servo("light", Some(0.01), 0.1, 5.0),
            servo("unknown", None, 5.0, 5.0),
        ];
        let d = direct().drive;
        let pick = |e: f64| recommend(&candidates, &d, &series(e, 0.0), &SETTINGS, Cancel::never());
        assert_eq!(pick(0.05).map(|r| r.actuator.id()), Some("light"));
        let r = pick(0.5).unwrap();
        assert_eq!(r.actuator.id(), "heavy");
        assert_eq!(r.margin, Some(2.0));
        assert_eq!(pick(3.0), None);
        let stop = Cancel::new();
        stop.cancel();
        assert_eq!(recommend(&candidates, &d, &series(0.05, 0.0), &SETTINGS, &stop), None);
        assert_eq!(
            unsized_reason(pick(0.05).as_ref(), true),
            "no actuator given; the lightest catalogued one that passes is light"
        );
        assert_eq!(unsized_reason(None, false), "no actuator given");
    }

    /// Two groups, one sized, one recommended: the energy is the sized
    /// one's, the verdict its verdict; a set token stops before the first.
    #[test]
    fn groups_are_sized_in_order() {
        let (q, qd, tau) = ([0.0; 4], [1.0, 1.0, 1.0, 1.0], [0.2, 0.1, 0.2, 0.1]);
        let loads = JointLoads { samples: 2, joints: 2, dt: 0.5, q: &q, qd: &qd, tau: &tau };
        let candidates = [servo("light", Some(0.01), 1.0, 5.0)];
        let groups = [
            GroupSpec { drive: direct(), columns: vec![0], actuator: Some(servo("s", Some(0.05), 1.0, 5.0)) },
            GroupSpec { drive: direct(), columns: vec![1], actuator: None },
        ];
        let r = size_groups(&groups, &loads, &SETTINGS, Some(&candidates), Cancel::never()).unwrap();
        assert_eq!(r.verdict, Some(Verdict::Pass));
        // Positive work τ q̇ dt = 0.2 × 1 × 0.01 per sample (the settings'
        // period), two samples (1e-15: two sums).
        assert!((r.energy - 0.004).abs() < 1e-15, "{}", r.energy);
        assert_eq!(r.groups[1].recommendation.map(|x| x.actuator.id()), Some("light"));
        assert!(r.groups[1].sizing.is_none());
        let stop = Cancel::new();
        stop.cancel();
        assert_eq!(size_groups(&groups, &loads, &SETTINGS, None, &stop), Err(SizeGroupsError::Cancelled));
        assert_eq!(overall_verdict(&[]), None);
        assert_eq!(overall_verdict(&[Verdict::Pass, Verdict::Fail]), Some(Verdict::Fail));
    }

    /// 30 J over 4 steps and 0.8 m by a 10 kg robot at g = 10: 7.5 J per
    /// step, 37.5 J/m, CoT 30 / (10 · 10 · 0.8) = 0.375 (exact in binary
    /// to 1e-15); nothing without a walk, no CoT without a mass.
    #[test]
    fn energy_totals_per_step_metre_and_cost_of_transport() {
        let walk = Some(Walk { steps: 4, distance_m: 0.8 });
        let t = energy_totals(30.0, walk, Some(10.0), 10.0);
        assert_eq!(t.per_step, Some(7.5));
        assert!((t.per_metre.unwrap() - 37.5).abs() < 1e-12);
        assert!((t.cost_of_transport.unwrap() - 0.375).abs() < 1e-15);
        assert_eq!(energy_totals(30.0, None, Some(10.0), 10.0), EnergyTotals::default());
        assert_eq!(energy_totals(30.0, walk, None, 10.0).cost_of_transport, None);
        assert_eq!(energy_totals(30.0, Some(Walk { steps: 0, distance_m: 0.0 }), None, 10.0).per_step, None);
    }
}
