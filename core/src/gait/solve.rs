//! One gait solve: footsteps + robot + generator → a checked, sampled
//! walking pattern.
//!
//! Before any generator runs, the request is checked against the robot: a
//! CoM height the straight legs cannot reach, or a step the legs cannot
//! span, is an error naming the step. The reach estimate: each leg's
//! length L (hip point to sole at the zero pose); the hip height h during
//! the walk is the CoM height plus the hip's height above the CoM at the
//! zero pose; a leg then reaches r = √(L² − h²) horizontally, and a
//! step is reachable when the landing sole, seen from the stance sole and
//! corrected by the hips' lateral offset, is within 2r.

use super::capture_point::capture_point;
use super::cart_table::{CartState, CartTable, CartTrajectory};
use super::extended_capture_point::{EcpParams, Transfer, extended_capture_point, height};
use super::footsteps::FootstepPlan;
use super::lipm::lipm;
use super::pendulum::Segment;
use super::plan::{ComMotion, GaitPattern, assemble, segment_zmp};
use super::preview_control::{PreviewError, PreviewGains, PreviewParams};
use super::reference::{Soles, phase_polygons, reference_ramps, sample_ramps};
use super::timeline::{Timeline, TimelineError};
use super::zmp_qp::{SupportSchedule, ZmpQpError, ZmpQpParams, zmp_qp};
use crate::cancel::{Cancel, Cancelled};
use crate::kinematics::forward_kinematics;
use crate::model::{Data, Model, Side};
use nalgebra::{Isometry3, Vector2};

/// Which pattern generator, with its settings.
#[derive(Debug, Clone, PartialEq)]
pub enum Generator {
    /// The LIPM solved as one boundary-value problem ([`super::lipm`]).
    Lipm,
    /// Kajita 2003 ZMP preview control ([`super::preview_control`]).
    PreviewControl(PreviewParams),
    /// Englsberger 2011 traditional capture point ([`super::capture_point`]).
    CapturePoint,
    /// Zhu & Thomas 2023's extended capture point ([`super::extended_capture_point`]),
    /// with an optional initial CoM height \[m\].
    ExtendedCapturePoint(EcpParams, Option<f64>),
    /// The ZMP-constrained QP ([`super::zmp_qp`]).
    ZmpQp(ZmpQpParams),
}

impl Generator {
    /// The wire name.
    pub fn name(&self) -> &'static str {
        match self {
            Generator::Lipm => "lipm",
            Generator::PreviewControl(_) => "preview_control",
            Generator::CapturePoint => "capture_point",
            Generator::ExtendedCapturePoint(..) => "extended_capture_point",
            Generator::ZmpQp(_) => "zmp_qp",
        }
    }
}

/// Settings common to every generator.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitSettings {
    /// Sample period \[s\].
    pub dt: f64,
    /// Walking CoM height above the ground \[m\].
    pub com_height: f64,
    /// Swing-foot apex height \[m\].
    pub step_height: f64,
    /// Gravity \[m/s²\], positive.
    pub gravity: f64,
    /// The generator.
    pub generator: Generator,
}

/// Why a gait cannot be solved.
#[derive(Debug, Clone, PartialEq)]
pub enum GaitError {
    /// The timeline cannot be built.
    Timeline(TimelineError),
    /// The CoM height is out of the robot's range.
    ComHeight {
        /// Requested height \[m\].
        requested: f64,
        /// Highest feasible height (straight legs) \[m\].
        max: f64,
    },
    /// A step the legs cannot span (`step` = `None`: the initial stance).
    Unreachable {
        /// Step index.
        step: Option<usize>,
        /// Required horizontal span \[m\].
        span: f64,
        /// What two legs reach at this CoM height \[m\].
        reach: f64,
    },
    /// Preview control failed (e.g. the Riccati equation did not converge).
    Preview(PreviewError),
    /// The ZMP QP failed (infeasible, a margin too large, the solver gave up).
    Qp(ZmpQpError),
    /// The caller's [`Cancel`] was set.
    Cancelled,
}

impl From<Cancelled> for GaitError {
    fn from(_: Cancelled) -> GaitError {
        GaitError::Cancelled
    }
}

/// An iterative generator's solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverKind {
    /// The preview-control Riccati iteration.
    Riccati,
    /// Clarabel (zmp_qp).
    Clarabel,
}

/// What an iterative generator's solver reports.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverInfo {
    /// Which solver.
    pub solver: SolverKind,
    /// Its status (`"converged"`, or Clarabel's status).
    pub status: String,
    /// Iterations taken.
    pub iterations: usize,
    /// Final residual (Riccati: relative; Clarabel: primal residual).
    pub residual: f64,
}

/// A solved gait: the pattern plus what the generator reports.
#[derive(Debug, Clone, PartialEq)]
pub struct SolvedGait {
    /// The sampled pattern with diagnostics.
    pub pattern: GaitPattern,
    /// The footsteps as requested (the pattern's may be modified).
    pub nominal: FootstepPlan,
    /// Closed-form segments (analytic generators).
    pub segments: Option<Vec<Segment>>,
    /// Extended capture point transfers (P0, P1, P2).
    pub transfers: Option<Vec<Transfer>>,
    /// Pendulum constant ω = √(g / z_c) \[1/s\].
    pub omega: f64,
    /// The iterative solver's report (preview control, zmp_qp).
    pub solver: Option<SolverInfo>,
}

/// Robot geometry the reach check needs, from FK at the zero pose.
struct LegGeometry {
    /// Leg length (hip point to sole) per side \[m\].
    length: [f64; 2],
    /// Hip points' lateral offset, right hip relative to left, base frame x–y \[m\].
    hip_offset: Vector2<f64>,
    /// Hip height above the CoM at the zero pose \[m\].
    hip_above_com: f64,
    /// CoM height above the soles at the zero pose \[m\].
    max_com_height: f64,
}

fn leg_geometry(model: &Model) -> LegGeometry {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &Isometry3::identity(), &vec![0.0; model.nq()]);
    let com = crate::kinematics::center_of_mass(model, &mut data);
    let mut hips = [nalgebra::Point3::origin(); 2];
    let mut length = [0.0; 2];
    let mut sole_z = f64::INFINITY;
    for (i, side) in Side::BOTH.into_iter().enumerate() {
        let (Some(leg), Some(foot)) = (model.leg(side), model.foot(side)) else { continue };
        let sole = data.frame_placement(model, foot.sole_frame).translation.vector;
        let hip =
            leg.joints.first().map_or(sole, |&j| data.body_placements[model.joints()[j].child].translation.vector);
        hips[i] = nalgebra::Point3::from(hip);
        length[i] = (hip - sole).norm();
        sole_z = sole_z.min(sole.z);
    }
    let hip_z = (hips[0].z + hips[1].z) / 2.0;
    LegGeometry {
        length,
        hip_offset: Vector2::new(hips[1].x - hips[0].x, hips[1].y - hips[0].y),
        hip_above_com: hip_z - com.z,
        max_com_height: com.z - sole_z,
    }
}

/// Checks the CoM height and every step's span against the robot.
pub fn check_reach(model: &Model, plan: &FootstepPlan, com_height: f64) -> Result<(), GaitError> {
    let g = leg_geometry(model);
    if com_height > g.max_com_height {
        return Err(GaitError::ComHeight { requested: com_height, max: g.max_com_height });
    }
    let h = com_height + g.hip_above_com;
    let reach: f64 = g.length.iter().map(|l| (l * l - h * h).max(0.0).sqrt()).sum();
    let mut feet = [plan.initial(Side::Left), plan.initial(Side::Right)];
    let span = |feet: &[super::footsteps::FootPlacement; 2]| {
        let yaw = (feet[0].yaw + feet[1].yaw) / 2.0;
        let (s, c) = yaw.sin_cos();
        let offset = Vector2::new(c * g.hip_offset.x - s * g.hip_offset.y, s * g.hip_offset.x + c * g.hip_offset.y);
        (feet[1].position() - feet[0].position() - offset).norm()
    };
    // Slack for round-off in the geometry, far below any real step.
    let ok = |s: f64| s <= reach * (1.0 + 1e-9) + 1e-9;
    let initial = span(&feet);
    if !ok(initial) {
        return Err(GaitError::Unreachable { step: None, span: initial, reach });
    }
    for (k, step) in plan.steps.iter().enumerate() {
        feet[super::reference::index(step.swing)] = step.target;
        let s = span(&feet);
        if !ok(s) {
            return Err(GaitError::Unreachable { step: Some(k), span: s, reach });
        }
    }
    Ok(())
}

/// Solves a gait for a checked `plan` ([`FootstepPlan::check`]), polling
/// `cancel` between the stages and inside the iterative generators (preview
/// control per sample, the ZMP QP per iteration). The analytic generators
/// and the assembly are linear in the samples with small constants (under
/// 30 ms for 60,000 samples) and are not interrupted.
pub fn solve(
    model: &Model,
    plan: &FootstepPlan,
    settings: &GaitSettings,
    cancel: &Cancel,
) -> Result<SolvedGait, GaitError> {
    let timeline = Timeline::new(plan, settings.dt).map_err(GaitError::Timeline)?;
    check_reach(model, plan, settings.com_height)?;
    cancel.check()?;
    let soles = Soles::of(model);
    let z = settings.com_height;
    let omega = (settings.gravity / z).sqrt();
    let dt = settings.dt;
    let flat = |_: usize| (z, 0.0, 0.0);
    let mut solver = None;
    let (walked, com, zmp_reference, segments, transfers) = match &settings.generator {
        Generator::Lipm => {
            let segments = lipm(&reference_ramps(plan, &timeline, &soles), dt, omega);
            let com = ComMotion::from_segments(&segments, omega, dt, flat);
            let zmp = segment_zmp(&segments, dt);
            (plan.clone(), com, zmp, Some(segments), None)
        }
        Generator::CapturePoint => {
            let segments = capture_point(plan, &timeline, &soles, omega);
            let com = ComMotion::from_segments(&segments, omega, dt, flat);
            let zmp = segment_zmp(&segments, dt);
            (plan.clone(), com, zmp, Some(segments), None)
        }
        Generator::ExtendedCapturePoint(params, initial_height) => {
            let pattern = extended_capture_point(plan, &timeline, &soles, omega, *params);
            let n0 = timeline.phases[0].len();
            let z0 = initial_height.unwrap_or(z);
            let com = ComMotion::from_segments(&pattern.segments, omega, dt, |k| height(z0, z, n0, dt, k));
            let zmp = segment_zmp(&pattern.segments, dt);
            (plan.clone(), com, zmp, Some(pattern.segments), Some(pattern.transfers))
        }
        Generator::PreviewControl(params) => {
            let zmp = reference_zmp(plan, &timeline, &soles);
            let cart =
                CartTable::new(dt, z, settings.gravity).map_err(|e| GaitError::Preview(PreviewError::Input(e)))?;
            let gains = PreviewGains::new(&cart, params).map_err(GaitError::Preview)?;
            let mut traj = CartTrajectory::default();
            gains.generate_to(&zmp, &CartState::at_rest(zmp[0]), &mut traj, cancel).map_err(GaitError::Preview)?;
            solver = Some(SolverInfo {
                solver: SolverKind::Riccati,
                status: "converged".into(),
                iterations: gains.riccati_iterations(),
                residual: gains.riccati_residual(),
            });
            (plan.clone(), cart_motion(&traj, z), zmp, None, None)
        }
        Generator::ZmpQp(params) => {
            let zmp = reference_zmp(plan, &timeline, &soles);
            let cart = CartTable::new(dt, z, settings.gravity).map_err(|e| GaitError::Qp(ZmpQpError::Input(e)))?;
            let polygons = phase_polygons(plan, &timeline, &soles);
            let polygon_of_sample: Vec<usize> =
                timeline.phases.iter().enumerate().flat_map(|(i, p)| std::iter::repeat_n(i, p.len())).collect();
            let schedule = SupportSchedule { polygons: &polygons, polygon_of_sample: &polygon_of_sample };
            let solution =
                zmp_qp(&cart, params, &zmp, &schedule, &CartState::at_rest(zmp[0]), cancel).map_err(GaitError::Qp)?;
            let r = &solution.report;
            solver = Some(SolverInfo {
                solver: SolverKind::Clarabel,
                status: r.status.clone(),
                iterations: r.iterations as usize,
                residual: r.primal_residual,
            });
            (plan.clone(), cart_motion(&solution.trajectory, z), zmp, None, None)
        }
    };
    cancel.check()?;
    let pattern = assemble(walked, timeline, &soles, com, zmp_reference, settings);
    Ok(SolvedGait { pattern, nominal: plan.clone(), segments, transfers, omega, solver })
}

/// The piecewise-linear reference ZMP at every sample.
fn reference_zmp(plan: &FootstepPlan, timeline: &Timeline, soles: &Soles) -> Vec<[f64; 2]> {
    let mut zmp = Vec::with_capacity(timeline.samples);
    sample_ramps(&reference_ramps(plan, timeline, soles), &mut zmp);
    zmp
}

/// A cart-table trajectory as CoM motion at constant height `z`.
fn cart_motion(traj: &CartTrajectory, z: f64) -> ComMotion {
    ComMotion {
        pos: traj.pos.iter().map(|p| [p[0], p[1], z]).collect(),
        vel: traj.vel.iter().map(|v| [v[0], v[1], 0.0]).collect(),
        acc: traj.acc.iter().map(|a| [a[0], a[1], 0.0]).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::footsteps::WalkParameters;
    use crate::model::presets::preset;

    /// Şanlıtürk & Kocabaş 2024's walk: 6 steps of 0.3 m, 0.065 m width, CoG 0.45 m, step
    /// height 0.075 m (timing not given: 0.8 s single, 0.2 s double support).
    fn itu_walk() -> WalkParameters {
        WalkParameters::straight(6, 0.3, 0.065)
    }

    fn settings(generator: Generator) -> GaitSettings {
        GaitSettings { dt: 0.005, com_height: 0.45, step_height: 0.075, gravity: crate::STANDARD_GRAVITY, generator }
    }

    fn solve_itu(generator: Generator) -> SolvedGait {
        let model = preset("itu-biped").unwrap();
        solve(model, &itu_walk().plan(), &settings(generator), Cancel::never()).unwrap()
    }

    /// The QP keeps every implied ZMP inside its support polygon shrunk by
    /// the margin (1 cm): the plan's margin never drops below it, within
    /// 1e-7 m (10× the solver's feasibility tolerance).
    #[test]
    fn zmp_qp_keeps_the_zmp_inside_the_shrunk_polygons() {
        let params = ZmpQpParams::default();
        let s = solve_itu(Generator::ZmpQp(params));
        let worst = s.pattern.margins.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(worst >= params.margin - 1e-7, "worst margin {worst}");
        assert_eq!(s.solver.as_ref().map(|i| i.solver), Some(SolverKind::Clarabel));
    }

    /// The analytic generators' implied ZMP is their reference exactly (the
    /// CoM is the LIPM closed form for that ZMP): only round-off remains.
    #[test]
    fn analytic_generators_realise_their_reference_zmp() {
        for g in [Generator::Lipm, Generator::CapturePoint, Generator::ExtendedCapturePoint(EcpParams::default(), None)]
        {
            let name = g.name();
            let s = solve_itu(g);
            assert!(s.pattern.diagnostics.max_zmp_error.0 < 1e-9, "{name}: {:?}", s.pattern.diagnostics.max_zmp_error);
        }
    }

    /// The segments are continuous: each starts where the previous ended
    /// (1e-9 m, 1e-9 m/s: the closed form evaluated at T vs the next start).
    #[test]
    fn segments_chain_continuously() {
        for g in [Generator::Lipm, Generator::CapturePoint, Generator::ExtendedCapturePoint(EcpParams::default(), None)]
        {
            let s = solve_itu(g);
            let segs = s.segments.unwrap();
            for w in segs.windows(2) {
                assert_eq!(w[0].end, w[1].start);
                for axis in 0..2 {
                    let e = w[0].at(s.omega, axis, w[0].duration(0.005));
                    assert!((e.x - w[1].com[axis]).abs() < 1e-9 && (e.v - w[1].com_velocity[axis]).abs() < 1e-9);
                }
            }
        }
    }

    /// ξ = x + ẋ/ω, checked against the sampled CoM (it is computed that
    /// way: this pins the definition), and the extended capture point ends
    /// every step on the next ZMP point to 1e-9 m.
    #[test]
    fn extended_capture_point_ends_every_step_on_the_zmp() {
        let s = solve_itu(Generator::ExtendedCapturePoint(EcpParams::default(), None));
        for e in &s.pattern.diagnostics.capture_errors {
            assert!(e.error < 1e-9, "step {}: {}", e.step, e.error);
        }
        for t in s.transfers.unwrap() {
            let k = t.bounds[3] - 1;
            let xi = s.pattern.capture_point[k];
            // One sample before the end the CP is within ω·|ξ − p|·dt of P2.
            assert!((xi[0] - t.p2[0]).abs() < 0.01 && (xi[1] - t.p2[1]).abs() < 0.01);
        }
    }

    #[test]
    fn unreachable_steps_and_heights_are_errors() {
        let model = preset("itu-biped").unwrap();
        let mut long = itu_walk();
        long.step_length = 1.5;
        assert!(matches!(
            solve(model, &long.plan(), &settings(Generator::CapturePoint), Cancel::never()),
            Err(GaitError::Unreachable { step: Some(0), .. })
        ));
        let mut s = settings(Generator::CapturePoint);
        s.com_height = 2.0;
        assert!(matches!(solve(model, &itu_walk().plan(), &s, Cancel::never()), Err(GaitError::ComHeight { .. })));
    }

    /// The LIPM boundary conditions: at rest at the first and the last
    /// sample (round-off only), and the CoM starts within a few millimetres
    /// of the initial ZMP (the 0.5 s initial hold lets the future motion
    /// decay by e^{−ω·0.5} ≈ 0.1 before t = 0).
    #[test]
    fn lipm_starts_and_ends_at_rest() {
        let s = solve_itu(Generator::Lipm);
        let d = &s.pattern.diagnostics;
        assert!(d.com_speed_start_end.0 < 1e-12 && d.com_speed_start_end.1 < 1e-12, "{:?}", d.com_speed_start_end);
        let (c, z) = (s.pattern.com.pos[0], s.pattern.zmp_reference[0]);
        let offset = ((c[0] - z[0]).powi(2) + (c[1] - z[1]).powi(2)).sqrt();
        assert!(offset < 0.005, "initial CoM {offset} m from the ZMP");
    }

    /// Mid-walk, the LIPM solution is the periodic walking primitive: a
    /// 20-step walk's CoM at the start of single support 10, relative to
    /// the stance centre, matches [`primitive`] for the sagittal step and
    /// (antiperiodic) the lateral one to 1e-6 m and 1e-6 m/s (the end
    /// effects decay as e^{−ωT} per step, e^{−4.7·10} here).
    #[test]
    fn lipm_mid_walk_is_the_walking_primitive() {
        let model = preset("itu-biped").unwrap();
        let walk = WalkParameters { steps: 20, ..itu_walk() };
        let s = solve(model, &walk.plan(), &settings(Generator::Lipm), Cancel::never()).unwrap();
        let k = 10;
        let phase = s.pattern.timeline.phases[2 * k + 1];
        let soles = Soles::of(model);
        let stance = s.pattern.plan.steps[k - 1];
        let centre = soles.centre(&stance.target, stance.swing);
        let next = s.pattern.plan.steps[k];
        let next_centre = soles.centre(&next.target, next.swing);
        let (omega, dt) = (s.omega, 0.005);
        let t_ss = phase.len() as f64 * dt;
        let t_ds = s.pattern.timeline.phases[2 * k + 2].len() as f64 * dt;
        let (xb, vb) = crate::gait::lipm::primitive(omega, t_ss, t_ds, next_centre[0] - centre[0], false);
        let (yb, wb) = crate::gait::lipm::primitive(omega, t_ss, t_ds, next_centre[1] - centre[1], true);
        let (c, v) = (s.pattern.com.pos[phase.start], s.pattern.com.vel[phase.start]);
        assert!(
            (c[0] - centre[0] - xb).abs() < 1e-6 && (v[0] - vb).abs() < 1e-6,
            "x: {} {} vs {xb} {vb}",
            c[0] - centre[0],
            v[0]
        );
        assert!(
            (c[1] - centre[1] - yb).abs() < 1e-6 && (v[1] - wb).abs() < 1e-6,
            "y: {} {} vs {yb} {wb}",
            c[1] - centre[1],
            v[1]
        );
    }
}
