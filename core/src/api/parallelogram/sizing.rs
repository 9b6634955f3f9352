//! The gait's and the turn's actuators sized: each actuator's series (its
//! effort, speed and position per sample) through its drive against its
//! actuator, by [`crate::actuation::group_sizing`], with the reply of
//! `POST /v1/actuators/size` ([`super::super::sizing::sizing_response`]).
//! The actuators are the request's, their problems at its own fields.

use super::super::catalog::catalog;
use super::super::drives::ActuatorRef;
use super::super::drives::DriveType;
use super::super::limits::{admit_output, output_values};
use super::super::memory::Work;
use super::super::problem::Problem;
use super::super::sizing::{SizingReply, SizingResponse, check_settings, sizing_response};
use super::super::{Ctx, cancel::cancelled};
use crate::actuation::catalog::Actuator;
use crate::actuation::group_sizing::{GroupSpec, JointLoads, SizeGroupsError, actuator_fits, size_groups};
use crate::actuation::sizing::SizingSettings;
use crate::actuation::{
    Drive, DriveError, LinearLink, LinearLinkParams, LinkGeometry, ServoDrive, ServoParams, SignedDrive,
};

/// The paper's ankle servos (α, β), the default.
pub(super) const PAPER_ANKLE_SERVO: &str = "hitec_hs645mg";
/// The default linear actuators (v_L, v_P): the L12 with the paper's mass and stroke.
pub(super) const PAPER_LINEAR_ACTUATOR: &str = "actuonix_l12_100_50";
/// The paper's pad servo, the default.
pub(super) const PAPER_PAD_SERVO: &str = "hitec_hs82mg";

/// The default supply of the paper's checks (V).
pub(super) fn paper_supply_v() -> f64 {
    6.0
}

/// The ankle and pad servos' drive: direct, no offset.
pub(super) fn direct_drive() -> Result<Drive, DriveError> {
    Ok(Drive::Servo(ServoDrive::new(ServoParams { mounting_offset_rad: 0.0 })?))
}

/// The linear actuators' drive: prismatic, v = extension + min stroke, the
/// model's stroke, the L12's efficiency.
pub(super) fn prismatic_link(stroke_range: [f64; 2]) -> Result<Drive, DriveError> {
    let [s0, s1] = stroke_range;
    let l12 = LinearLinkParams::virgala2022_l12();
    Ok(Drive::LinearLink(LinearLink::new(LinearLinkParams {
        geometry: LinkGeometry::Prismatic { extension_at_zero_m: -s0 },
        stroke_m: s1 - s0,
        efficiency: l12.efficiency,
    })?))
}

/// One actuator's series to size.
pub(super) struct SeriesColumn<'a> {
    /// Its name (the sizing's joint name).
    pub name: &'static str,
    /// Effort per sample (N·m | N).
    pub effort: &'a [f64],
    /// Speed per sample (rad/s | m/s).
    pub speed: &'a [f64],
    /// Position per sample (rad | m).
    pub position: &'a [f64],
    /// The actuator.
    pub actuator: Actuator,
    /// Its drive.
    pub drive: Drive,
    /// The drive's wire name.
    pub drive_type: DriveType,
    /// The request field of its actuator.
    pub at: &'static str,
}

/// The actuator `r` names, fitting `drive`; problems point at `at`, an
/// inline actuator's detail naming `described` (the sizing request's
/// field for it, `/joints/{k}/actuator`: the detail these operations have
/// always sent).
pub(super) fn actuator_for(r: &ActuatorRef, drive: &Drive, at: &str, described: &str) -> Result<Actuator, Problem> {
    let a = r.actuator().map_err(|e| e.problem_described(at, described))?;
    actuator_fits(a.kind(), drive).map_err(|e| Problem::invalid(at, e))?;
    Ok(a)
}

/// The safety factor and supply voltage (default the paper's 6 V), checked
/// under `at`.
pub(super) fn settings(safety_factor: f64, supply_v: f64, at: &str) -> Result<(f64, f64), Problem> {
    Ok((check_settings(safety_factor, Some(supply_v), at)?, supply_v))
}

/// Sizes the columns, sampled every `dt`, with the lightest passing
/// catalogue actuator recommended per column and no series in the reply.
pub(super) fn size_series(
    dt: f64,
    columns: Vec<SeriesColumn>,
    (safety_factor, supply_v): (f64, f64),
    ctx: &Ctx,
) -> Result<SizingResponse, Problem> {
    let (n, nq) = (columns.first().map_or(0, |c| c.effort.len()), columns.len());
    // The sizing's own share of the solve's memory, as for given loads
    // without series: 3 numbers per sample (within the operation's own
    // admission, so never refused by the cap).
    admit_output(ctx, output_values(n, 3, 0), n, Work::Series, "/dt_s", "increase dt_s")?;
    let (mut q, mut qd, mut tau) = (Vec::with_capacity(n * nq), Vec::with_capacity(n * nq), Vec::with_capacity(n * nq));
    for k in 0..n {
        for c in &columns {
            q.push(c.position[k]);
            qd.push(c.speed[k]);
            tau.push(c.effort[k]);
        }
    }
    let names: Vec<String> = columns.iter().map(|c| c.name.to_string()).collect();
    let drive_types: Vec<DriveType> = columns.iter().map(|c| c.drive_type).collect();
    let at: Vec<&'static str> = columns.iter().map(|c| c.at).collect();
    let groups: Vec<GroupSpec> = columns
        .into_iter()
        .enumerate()
        .map(|(j, c)| GroupSpec { drive: SignedDrive::new(c.drive), columns: vec![j], actuator: Some(c.actuator) })
        .collect();
    let loads = JointLoads { samples: n, joints: nq, dt, q: &q, qd: &qd, tau: &tau };
    let settings = SizingSettings { safety_factor, supply_v: Some(supply_v), dt };
    let sized = size_groups(&groups, &loads, &settings, Some(catalog()), ctx.cancel).map_err(|e| match e {
        SizeGroupsError::Drive { group, error } => Problem::invalid(at[group], error.to_string()),
        SizeGroupsError::Cancelled => cancelled(),
    })?;
    Ok(sizing_response(SizingReply {
        names: &names,
        drive_types: &drive_types,
        groups: &groups,
        loads: &loads,
        sized,
        settings,
        series: false,
        mass: None,
        walk: None,
        g: crate::STANDARD_GRAVITY,
        unrealisable: Vec::new(),
    }))
}
