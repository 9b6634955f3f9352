//! Caps on requests, enforced by `core::api` and documented in the OpenAPI
//! spec. They bound the work one request can cause and the size of its
//! reply; the server adds its own body-size, concurrency and time limits on
//! top, and stops a solve past its deadline through the request's
//! [`super::Cancel`] token. Also the ranges of the physical constants a
//! request may set (gravity, friction, sample period), so that none is
//! taken at a value no robot meets.
//!
//! # Sizes, work and time
//!
//! Sizes are capped where they are parsed (samples, targets, steps, model
//! items: the constants below, and the few the domain enforces itself, such
//! as a plan's steps). [`CAPS`] lists every one of them with the physical
//! ranges; the spec's limits are generated from it, and a test fails on a
//! `MAX_…` constant of the crate that it lacks. Where the work
//! is not proportional to the size, it has a cap of its own, checked before
//! solving from the request's own numbers:
//!
//! - CoM IK (`com_ik`, and every gait plan with `com_ik`, which the
//!   multibody ZMP, inverse dynamics and sizing of a plan run with Newton):
//!   [`MAX_COM_IK_WORK`] over targets × iteration cap × the cost of an
//!   iteration on the robot.
//! - The ZMP QP: [`MAX_ZMP_QP_SAMPLES`], which bounds its solver's set-up
//!   and iterations, neither of which a cancel can interrupt.
//! - The reply: [`MAX_OUTPUT_VALUES`].
//!
//! The rest is linear in capped sizes. Measured at the caps (release build,
//! single-threaded, on the 2-core development machine shared with other
//! work, so ±50 %; `examples/cancel_latency.rs --full` reruns them): CoM IK
//! at the work cap 18–25 s (CCGD at a 1 µm step: 60,000 targets × 257
//! iterations, or 155 × 100,000); Newton on 60,000 targets 0.8 s; preview
//! control with a 58,401-sample plan and a 400 s horizon 2.0–2.4 s (its
//! preview sum, O(samples × horizon), is bounded by samples² / 2); inverse
//! dynamics and sizing of a 58,401-sample FORREST plan 2.1–3.0 s;
//! `zmp-check` of 1,000,000 points against a 256-vertex polygon 2.0 s; F/T
//! ZMP of 200,000 readings 1.0 s; the parallelogram gait of 60 steps at
//! 59,460 samples (exact) 0.5 s.
//!
//! # Stopping
//!
//! A solve stops within about 50 ms of its token being set for any request
//! these caps allow: every long loop polls the token once per sample or
//! iteration, and the longest stretch between two polls is the set-up of
//! the ZMP QP at [`MAX_ZMP_QP_SAMPLES`]. Measured with
//! `examples/cancel_latency.rs` (release, cancelled at 3–15 moments each):
//! the ZMP QP at 2,401 samples waited at most 36–40 ms; serialising a
//! 58,401-sample plan 27 ms; a 99,502-sample parallelogram turn 25 ms;
//! CoM IK (CCGD or Newton, 60,000 targets) 6–20 ms, all of it the
//! request's JSON parsing (not interrupted; at most the server's 2 MiB
//! body); preview control, inverse dynamics, sizing, multibody ZMP, push
//! bisection, zmp-check, F/T, the parallelogram gait and the ankle grid
//! 0.1–9 ms.

use super::Ctx;
use super::memory::{self, Work};
use super::problem::Problem;
use super::validate::Bound;
use crate::gait::joints::ComIkSettings;
use crate::model::Model;

/// Most links in a model.
pub const MAX_LINKS: usize = 256;
/// Most joints in a model.
pub const MAX_JOINTS: usize = 255;
/// Most extra named frames in a model.
pub const MAX_FRAMES: usize = 512;
/// Most vertices in a sole polygon.
pub const MAX_POLYGON_VERTICES: usize = 64;
/// Longest URDF text accepted (bytes) (inline meshes are ignored, so
/// real humanoid URDFs are far smaller).
pub const MAX_URDF_BYTES: usize = 1_500_000;
/// Deepest element nesting accepted in a URDF, the `<robot>` root being
/// level 1. Real URDFs nest about 6 deep (`robot › link › visual ›
/// geometry › mesh`; Gazebo plugin blocks a few more); the XML parsers
/// behind the import recurse once per level and overflowed the stack near
/// 3,000 levels, so 32 keeps two orders of magnitude between the two.
pub const MAX_URDF_DEPTH: usize = 32;
/// Most XML elements in a URDF. A decorated link (inertial, visual and
/// collision with their origins and geometry) is about 15 elements and a
/// joint about 8: 20,000 covers a URDF at the link and joint caps below,
/// while a real humanoid URDF has 200 to 3,000.
pub const MAX_URDF_ELEMENTS: usize = 20_000;
/// Most `<link>` elements in a URDF: every link becomes either a body
/// (at most [`MAX_LINKS`]) or, merged through a fixed joint, a named frame
/// (at most [`MAX_FRAMES`]), plus one massless `world` root that is dropped.
pub const MAX_URDF_LINKS: usize = MAX_LINKS + MAX_FRAMES + 1;
/// Most `<joint>` elements in a URDF: the moving joints (at most
/// [`MAX_JOINTS`]), the fixed joints of merged links (at most
/// [`MAX_FRAMES`]) and the `world` root's floating joint.
pub const MAX_URDF_JOINTS: usize = MAX_JOINTS + MAX_FRAMES + 1;
/// Default cap on a request body the server accepts (bytes).
pub const DEFAULT_MAX_BODY_BYTES: usize = 2 * 1024 * 1024;

/// Largest gravity accepted (m/s²): ten times Jupiter's 24.8, and far
/// below what makes a result overflow (1e308 did, and was reported as a
/// non-finite number in the response).
pub const MAX_GRAVITY_MPS2: f64 = 100.0;
/// Largest friction coefficient accepted: real sole–ground pairs are below
/// 2 (sticky rubber); 10 already means "never slips".
pub const MAX_FRICTION_COEFFICIENT: f64 = 10.0;
/// Longest sample period accepted (s): a slower sampling resolves no
/// step, and sample times `k·dt` stay finite.
pub const MAX_SAMPLE_PERIOD_S: f64 = 1.0;

/// Most samples a gait plan request may produce (the response holds every
/// sample: 60,000 samples is 5 minutes at 5 ms).
pub const MAX_PLAN_SAMPLES: usize = 60_000;
/// Most CoM targets in one CoM IK request.
pub const MAX_COM_TARGETS: usize = 60_000;
/// Most samples in an explicit joint trajectory (100 s at 1 kHz).
pub const MAX_TRAJECTORY_SAMPLES: usize = 100_000;
/// Most F/T readings in one request (JSON or CSV).
pub const MAX_FT_SAMPLES: usize = 200_000;
/// Most points in one series checked against support polygons.
pub const MAX_SERIES_SAMPLES: usize = 1_000_000;
/// Most support polygons in one series check.
pub const MAX_POLYGONS: usize = 10_000;
/// Most vertices of one support polygon in a series check.
pub const MAX_VERTICES: usize = 256;
/// Most samples along a drive curve.
pub const MAX_CURVE_SAMPLES: usize = 10_000;
/// Most samples per axis of the parallel ankle's grid.
pub const MAX_GRID_SAMPLES: usize = 200;
/// States of one batched request (RNEA, mass matrix, Jacobian): each costs
/// one forward and one backward pass over the links (~1 µs per 10 links)
/// and, for the mass matrix, a walk up each joint's path; the reply's
/// numbers are capped apart ([`MAX_OUTPUT_VALUES`]).
pub const MAX_BATCH_STATES: usize = 10_000;

/// One cap a request meets, as the spec lists it.
#[derive(Debug, Clone, Copy)]
pub struct Cap {
    /// The constant that holds it (`MAX_PLAN_SAMPLES`), wherever it is
    /// enforced: a test finds every `MAX_` constant of the crate here.
    pub name: &'static str,
    /// What it bounds, as a user reads it.
    pub what: &'static str,
    /// The largest value allowed.
    pub max: f64,
    /// Its unit (`""` for a count).
    pub unit: &'static str,
}

/// Every cap on a request's size and work, and the range of every physical
/// constant a request may set, in the order the spec lists them (its
/// "Limits" section is generated from this table). A request over one is a
/// 422 `invalid_request` naming the field to shrink, before anything is
/// solved. The server's own limits (body size, time, concurrency,
/// connections) are its flags, described beside these.
pub const CAPS: &[Cap] = &[
    Cap { name: "MAX_LINKS", what: "links of a model", max: MAX_LINKS as f64, unit: "" },
    Cap { name: "MAX_JOINTS", what: "joints of a model", max: MAX_JOINTS as f64, unit: "" },
    Cap { name: "MAX_FRAMES", what: "frames of a model", max: MAX_FRAMES as f64, unit: "" },
    Cap {
        name: "MAX_POLYGON_VERTICES",
        what: "vertices of a sole polygon",
        max: MAX_POLYGON_VERTICES as f64,
        unit: "",
    },
    Cap { name: "MAX_URDF_BYTES", what: "URDF text", max: MAX_URDF_BYTES as f64, unit: "bytes" },
    Cap { name: "MAX_URDF_DEPTH", what: "nesting depth of URDF elements", max: MAX_URDF_DEPTH as f64, unit: "" },
    Cap { name: "MAX_URDF_ELEMENTS", what: "elements of a URDF", max: MAX_URDF_ELEMENTS as f64, unit: "" },
    Cap {
        name: "MAX_URDF_LINKS",
        what: "`<link>` elements of a URDF (links merged through fixed joints become frames)",
        max: MAX_URDF_LINKS as f64,
        unit: "",
    },
    Cap { name: "MAX_URDF_JOINTS", what: "`<joint>` elements of a URDF", max: MAX_URDF_JOINTS as f64, unit: "" },
    Cap { name: "MAX_STEPS", what: "steps of a gait plan", max: crate::gait::footsteps::MAX_STEPS as f64, unit: "" },
    Cap { name: "MAX_PLAN_SAMPLES", what: "samples of a gait plan", max: MAX_PLAN_SAMPLES as f64, unit: "" },
    Cap {
        name: "MAX_SAMPLES",
        what: "samples of a plan's timeline (any plan, including the ones push tests and checks build)",
        max: crate::gait::timeline::MAX_SAMPLES as f64,
        unit: "",
    },
    Cap {
        name: "MAX_ZMP_QP_SAMPLES",
        what: "samples of a plan with the `zmp_qp` generator",
        max: MAX_ZMP_QP_SAMPLES as f64,
        unit: "",
    },
    Cap {
        name: "MAX_PREVIEW_SAMPLES",
        what: "preview horizon of preview control, in samples",
        max: crate::gait::preview_control::MAX_PREVIEW_SAMPLES as f64,
        unit: "",
    },
    Cap { name: "MAX_COM_TARGETS", what: "CoM targets of a CoM IK request", max: MAX_COM_TARGETS as f64, unit: "" },
    Cap {
        name: "MAX_COM_IK_WORK",
        what: "CoM IK work: CoM targets (or plan samples) × evaluations at the iteration cap (CCGD: 1 per \
               iteration; Newton: max_halvings + 2) × (the robot's links + 16)",
        max: MAX_COM_IK_WORK as f64,
        unit: "link evaluations",
    },
    Cap {
        name: "MAX_TRAJECTORY_SAMPLES",
        what: "samples of an explicit joint trajectory, or of given joint loads",
        max: MAX_TRAJECTORY_SAMPLES as f64,
        unit: "",
    },
    Cap { name: "MAX_FT_SAMPLES", what: "F/T readings of one request", max: MAX_FT_SAMPLES as f64, unit: "" },
    Cap { name: "MAX_SERIES_SAMPLES", what: "points of a ZMP check series", max: MAX_SERIES_SAMPLES as f64, unit: "" },
    Cap { name: "MAX_POLYGONS", what: "support polygons of a ZMP check series", max: MAX_POLYGONS as f64, unit: "" },
    Cap {
        name: "MAX_VERTICES",
        what: "vertices of one support polygon of a ZMP check",
        max: MAX_VERTICES as f64,
        unit: "",
    },
    Cap {
        name: "MAX_BATCH_STATES",
        what: "states of a batched RNEA, mass-matrix or Jacobian request",
        max: MAX_BATCH_STATES as f64,
        unit: "",
    },
    Cap { name: "MAX_CURVE_SAMPLES", what: "samples of a drive curve", max: MAX_CURVE_SAMPLES as f64, unit: "" },
    Cap {
        name: "MAX_GRID_SAMPLES",
        what: "samples per axis of a parallel-ankle grid",
        max: MAX_GRID_SAMPLES as f64,
        unit: "",
    },
    Cap {
        name: "MAX_GAIT_STEPS",
        what: "steps of a parallelogram gait",
        max: crate::parallelogram::gait::MAX_GAIT_STEPS as f64,
        unit: "",
    },
    Cap {
        name: "MAX_GAIT_SAMPLES",
        what: "samples of a parallelogram gait",
        max: crate::parallelogram::gait::MAX_GAIT_SAMPLES as f64,
        unit: "",
    },
    Cap {
        name: "MAX_TURN_SAMPLES",
        what: "samples of a parallelogram turn",
        max: crate::parallelogram::turn::MAX_TURN_SAMPLES as f64,
        unit: "",
    },
    Cap {
        name: "MAX_TURN_LENGTH_M",
        what: "track, sole width, pad radius, |base height| and lift of a parallelogram turn",
        max: crate::parallelogram::turn::MAX_TURN_LENGTH_M,
        unit: "m",
    },
    Cap {
        name: "MAX_YAW_INERTIA_KG_M2",
        what: "given yaw inertia of a parallelogram turn",
        max: crate::parallelogram::turn::MAX_YAW_INERTIA_KG_M2,
        unit: "kg·m²",
    },
    Cap {
        name: "MAX_OUTPUT_VALUES",
        what: "numbers in one reply (samples × fields; about 40 MB of JSON)",
        max: MAX_OUTPUT_VALUES as f64,
        unit: "",
    },
    Cap { name: "MAX_GRAVITY_MPS2", what: "gravity", max: MAX_GRAVITY_MPS2, unit: "m/s²" },
    Cap { name: "MAX_FRICTION_COEFFICIENT", what: "a friction coefficient", max: MAX_FRICTION_COEFFICIENT, unit: "" },
    Cap { name: "MAX_SAMPLE_PERIOD_S", what: "a sample period", max: MAX_SAMPLE_PERIOD_S, unit: "s" },
];

impl Cap {
    /// The spec's line for it: `samples of a gait plan: ≤ 60,000`.
    pub fn line(&self) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        format!("{}: ≤ {}{unit}", self.what, grouped(self.max))
    }
}

/// `60000` as `60,000`, `1e6` as `1,000,000`, `0.5` as `0.5`.
fn grouped(v: f64) -> String {
    if v.fract() != 0.0 || v.abs() >= 1e15 {
        return format!("{v}");
    }
    let digits = format!("{}", v.abs() as u64);
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// Gravity (m/s²): (0, 100].
pub(crate) const GRAVITY: Bound = Bound::range(0.0, true, MAX_GRAVITY_MPS2, "m/s²");
/// Gravity where zero means a weightless motion (inverse dynamics): [0, 100].
pub(crate) const GRAVITY_OR_ZERO: Bound = Bound::range(0.0, false, MAX_GRAVITY_MPS2, "m/s²");
/// A friction coefficient: (0, 10].
pub(crate) const FRICTION: Bound = Bound::range(0.0, true, MAX_FRICTION_COEFFICIENT, "");
/// A safety factor on the loads: ≥ 1.
pub(crate) const SAFETY_FACTOR: Bound = Bound::at_least(1.0, "").meaning("1 = no margin");
/// A sample period (s): (0, 1].
pub(crate) const SAMPLE_PERIOD: Bound = Bound::range(0.0, true, MAX_SAMPLE_PERIOD_S, "s");

/// Most CoM IK work one request may ask for, in link-evaluations: the
/// targets (or plan samples) × the evaluations each may take at its
/// iteration cap × the links one evaluation costs ([`com_ik_work`]).
///
/// An evaluation (both legs' IK, FK, the CoM) costs about as much as FK of
/// the model's links plus [`COM_IK_LEG_LINKS`]: measured 1.3 µs on FORREST
/// (13 + 16 = 29 units, 0.046 µs per unit) and 12.6 µs on a 253-link model
/// (269 units, 0.047 µs per unit), CCGD at a 1 µm step, release build,
/// single-threaded on the development machine. So the largest request
/// allowed takes about 450 M × 0.047 µs ≈ 21 s there (measured 18–25 s on
/// the shared machine: 60,000 targets × 257 iterations, or 155 × 100,000).
/// The cap admits Newton's defaults (20 iterations) at the plan's sample
/// cap on the presets (60,000 × 241 × 29 ≈ 419 M) and CCGD's (500
/// iterations) on 20,000 samples.
pub const MAX_COM_IK_WORK: u64 = 450_000_000;

/// What the two legs' IK adds to a CoM IK evaluation, in links of FK
/// (measured: see [`MAX_COM_IK_WORK`]).
pub const COM_IK_LEG_LINKS: u64 = 16;

/// Most samples of a plan with the `zmp_qp` generator: 12.5 s at 5 ms (a
/// 10-step walk with a second of standing at each end, 2,401 samples,
/// fits). A cancel waits for Clarabel's set-up or one interior-point
/// iteration, neither of which can be interrupted, and both grow with the
/// samples. Measured (release, CPU time of the solving thread on the
/// development machine): set-up 15–37 ms and iterations ≤ 13 ms at 1,961
/// samples, 29–45 ms and ≤ 16 ms at 2,761–2,801, 41–59 ms and ≤ 25 ms at
/// 3,961; a cancel at the worst moment of a 2,401-sample plan waited
/// 36–40 ms. 2,500 keeps it within the ~50 ms every solve is held to
/// ([`super::cancel`]); 4,000 and 3,000 did not, with room to spare.
pub const MAX_ZMP_QP_SAMPLES: usize = 2_500;

/// Most numbers one reply may hold: every value of every series (samples ×
/// fields), checked before solving from the request's own sizes, so that
/// no request makes the server write (and a client parse) an unbounded
/// document. 2.5 million numbers are about 40 MB of JSON (a gait plan's
/// numbers take 16 bytes each with their separators: 67 MB for 4.15
/// million measured), written in about 0.1 s. Every preset example and
/// golden case is far below it (the largest, a FORREST walk with joint
/// trajectories, holds about 60,000); a 290-step walk with CoM IK (58,401
/// samples × 71 fields) is over it.
pub const MAX_OUTPUT_VALUES: usize = 2_500_000;

/// CoM IK evaluations one target may take at `settings`' iteration cap:
/// CCGD evaluates once per iteration; a Newton iteration evaluates up to
/// `max_halvings + 1` trial steps and builds `J_eff`, which costs about one
/// more; both evaluate the start once.
pub fn com_ik_evaluations(settings: &ComIkSettings) -> u64 {
    let per_iteration = match settings {
        ComIkSettings::Ccgd(_) => 1,
        ComIkSettings::Newton(c) => c.max_halvings as u64 + 2,
    };
    1 + max_iterations(settings) as u64 * per_iteration
}

/// The CoM IK work of `targets` solves at `settings` on `model`
/// ([`MAX_COM_IK_WORK`]'s units).
pub fn com_ik_work(targets: usize, settings: &ComIkSettings, model: &Model) -> u64 {
    (targets as u64).saturating_mul(com_ik_evaluations(settings)).saturating_mul(link_cost(model))
}

fn link_cost(model: &Model) -> u64 {
    model.bodies().len() as u64 + COM_IK_LEG_LINKS
}

fn max_iterations(settings: &ComIkSettings) -> usize {
    match settings {
        ComIkSettings::Ccgd(c) => c.max_iterations,
        ComIkSettings::Newton(c) => c.max_iterations,
    }
}

/// Checks [`MAX_COM_IK_WORK`] for `targets` CoM IK solves at `settings` on
/// `model`. Over the cap, the problem points at `{ik}/max_iterations` with
/// the range that fits, or at `targets_at` when not even one iteration per
/// target fits; `targets_what` names the targets ("CoM targets", "samples").
pub fn check_com_ik_work(
    targets: usize,
    settings: &ComIkSettings,
    model: &Model,
    ik: &str,
    targets_at: &str,
    targets_what: &str,
) -> Result<(), Problem> {
    let work = com_ik_work(targets, settings, model);
    if work <= MAX_COM_IK_WORK {
        return Ok(());
    }
    let links = model.bodies().len();
    let per_iteration = com_ik_evaluations(settings).saturating_sub(1) / max_iterations(settings).max(1) as u64;
    let per_target_budget = MAX_COM_IK_WORK / (targets.max(1) as u64 * link_cost(model));
    let fitting = per_target_budget.saturating_sub(1) / per_iteration.max(1);
    let method = match settings {
        ComIkSettings::Ccgd(_) => "CCGD",
        ComIkSettings::Newton(_) => "Newton",
    };
    let what = format!(
        "{targets} {targets_what} × {} {method} iterations on a {links}-link robot are {work} units of CoM IK work, \
         over the cap of {MAX_COM_IK_WORK} (targets × evaluations at the iteration cap × (links + {COM_IK_LEG_LINKS}))",
        max_iterations(settings)
    );
    if fitting >= 1 {
        Err(Problem::invalid(format!("{ik}/max_iterations"), format!("{what}; give max_iterations 1 to {fitting}")))
    } else {
        let most = MAX_COM_IK_WORK / ((1 + per_iteration) * link_cost(model));
        Err(Problem::invalid(targets_at, format!("{what}; give at most {most} {targets_what}")))
    }
}

/// Checks [`MAX_OUTPUT_VALUES`]: `values` numbers in the reply, the
/// problem pointing at `at`, the field to shrink; `how` says how (a
/// clause: "plan fewer steps or a larger dt_s"). Returns `values`.
pub fn check_output(values: usize, at: &str, how: &str) -> Result<usize, Problem> {
    if values <= MAX_OUTPUT_VALUES {
        return Ok(values);
    }
    Err(Problem::invalid(
        at,
        format!(
            "the reply would hold {values} numbers, over the cap of {MAX_OUTPUT_VALUES} numbers (about 40 MB of JSON) \
             per reply; {how}"
        ),
    ))
}

/// [`check_output`], then the solve's memory reserved from `ctx`
/// ([`memory::admit`]): `samples` samples of `work`.
pub fn admit_output(ctx: &Ctx, values: usize, samples: usize, work: Work, at: &str, how: &str) -> Result<(), Problem> {
    check_output(values, at, how)?;
    memory::admit(ctx, values, samples, work, at, how)
}

/// `samples × per_sample + fixed`, saturating: the numbers in a reply of
/// per-sample series.
pub fn output_values(samples: usize, per_sample: usize, fixed: usize) -> usize {
    samples.saturating_mul(per_sample).saturating_add(fixed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::com_ik::{CcgdConfig, NewtonConfig};
    use crate::model::presets::preset;

    /// Algorithm constants named `MAX_…` that bound no request: iteration
    /// counts of a bisection, and how many violations a message lists.
    const NOT_REQUEST_CAPS: &[&str] = &["MAX_DOUBLINGS", "MAX_BISECTIONS", "MAX_REPORTED_VIOLATIONS"];

    /// Every `pub const MAX_…` of the crate, wherever it is enforced, is in
    /// [`CAPS`] (so in the spec's limits), with the value the code holds.
    #[test]
    fn every_cap_of_the_crate_is_in_the_table() {
        fn walk(dir: &std::path::Path, out: &mut Vec<(String, String)>) {
            for entry in std::fs::read_dir(dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    walk(&path, out);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    for line in std::fs::read_to_string(&path).unwrap().lines() {
                        if let Some(rest) = line.trim_start().strip_prefix("pub const MAX_") {
                            let name = format!("MAX_{}", rest.split(':').next().unwrap().trim());
                            out.push((name, path.display().to_string()));
                        }
                    }
                }
            }
        }
        let mut found = Vec::new();
        walk(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut found);
        assert!(found.len() > 30, "the scan found only {} caps", found.len());
        let missing: Vec<_> = found
            .iter()
            .filter(|(name, _)| !NOT_REQUEST_CAPS.contains(&name.as_str()) && !CAPS.iter().any(|c| c.name == name))
            .collect();
        assert!(missing.is_empty(), "caps missing from limits::CAPS (and so from the spec): {missing:?}");
        let mut names: Vec<_> = CAPS.iter().map(|c| c.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), CAPS.len(), "a cap is listed twice");
        let plan = CAPS.iter().find(|c| c.name == "MAX_PLAN_SAMPLES").unwrap();
        assert_eq!(plan.line(), "samples of a gait plan: ≤ 60,000");
        assert_eq!(CAPS.iter().find(|c| c.name == "MAX_SAMPLE_PERIOD_S").unwrap().line(), "a sample period: ≤ 1 s");
        let work = CAPS.iter().find(|c| c.name == "MAX_COM_IK_WORK").unwrap();
        assert!(
            work.what.ends_with(&format!("+ {COM_IK_LEG_LINKS})")),
            "the text restates COM_IK_LEG_LINKS: {}",
            work.what
        );
    }

    /// The documented fits: Newton's defaults at the plan cap on both
    /// presets, CCGD's defaults on 20,000 samples; and the pointers and
    /// ranges of the rejections.
    #[test]
    fn com_ik_work_admits_the_defaults_and_names_the_field_to_shrink() {
        let newton = ComIkSettings::Newton(NewtonConfig::default());
        let ccgd = ComIkSettings::Ccgd(CcgdConfig::default());
        for id in ["forrest", "itu-biped"] {
            let m = preset(id).unwrap();
            assert_eq!(com_ik_work(1, &newton, m), 241 * (m.bodies().len() as u64 + 16));
            check_com_ik_work(60_000, &newton, m, "/ik", "/com_m", "CoM targets").unwrap();
            check_com_ik_work(20_000, &ccgd, m, "/ik", "/com_m", "CoM targets").unwrap();
        }
        let m = preset("forrest").unwrap();
        let p = check_com_ik_work(60_000, &ccgd, m, "/com_ik", "/dt_s", "samples").unwrap_err();
        assert_eq!(p.errors[0].pointer, "/com_ik/max_iterations", "{}", p.detail);
        // 450e6 / (60,000 × 29) = 258 evaluations: the start and 257 iterations.
        assert!(p.detail.ends_with("give max_iterations 1 to 257"), "{}", p.detail);
        let fits = ComIkSettings::Ccgd(CcgdConfig { max_iterations: 257, ..CcgdConfig::default() });
        check_com_ik_work(60_000, &fits, m, "/com_ik", "/dt_s", "samples").unwrap();
        let over = ComIkSettings::Ccgd(CcgdConfig { max_iterations: 258, ..CcgdConfig::default() });
        assert!(check_com_ik_work(60_000, &over, m, "/com_ik", "/dt_s", "samples").is_err());
        // Not even one iteration per target: the targets are the field.
        let p = check_com_ik_work(10_000_000, &newton, m, "/ik", "/com_m", "CoM targets").unwrap_err();
        assert_eq!(p.errors[0].pointer, "/com_m", "{}", p.detail);
        assert!(p.detail.ends_with("give at most 1193633 CoM targets"), "{}", p.detail);
    }

    #[test]
    fn the_output_cap_names_the_field_and_the_cap() {
        check_output(MAX_OUTPUT_VALUES, "/com_m", "give fewer targets").unwrap();
        let p = check_output(MAX_OUTPUT_VALUES + 1, "/com_m", "give fewer targets").unwrap_err();
        assert_eq!((p.status, p.errors[0].pointer.as_str()), (422, "/com_m"));
        assert!(p.detail.contains("2500001 numbers") && p.detail.contains("cap of 2500000"), "{}", p.detail);
        assert_eq!(output_values(usize::MAX, 2, 1), usize::MAX);
    }

    /// The reply budget of the operations whose input is data, checked
    /// before any work (these requests are too large for the server's
    /// default body cap; they reach core through the WASM bundle or a
    /// server with a larger one).
    #[test]
    fn data_heavy_requests_over_the_reply_budget_point_at_their_data() {
        use crate::api::{self, Ctx};
        use serde_json::{from_value, json};
        let pointer = |r: Result<(), Problem>| {
            let p = r.unwrap_err();
            assert!(p.detail.contains("over the cap of 2500000 numbers"), "{}", p.detail);
            p.errors[0].pointer.clone()
        };
        let ctx = Ctx::detached();
        // 900,000 points × (margin, edge, polygon) = 2.7 M.
        let mut z: api::ZmpCheckRequest =
            from_value(json!({"points": {"points_m": [[0.0, 0.0]], "polygons_m": [[[0, 0], [1, 0], [0, 1]]]}}))
                .unwrap();
        let points = z.points.as_mut().unwrap();
        points.points_m = vec![[0.1, 0.1]; 900_000];
        assert_eq!(pointer(api::zmp_check(z.clone(), &ctx).map(drop)), "/points/points_m");
        // 5,000 polygons of 256 vertices: 2.56 M numbers echoed back.
        let points = z.points.as_mut().unwrap();
        points.points_m.truncate(1);
        points.polygons_m = vec![(0..256).map(|i| [f64::from(i), f64::from(i * i)]).collect(); 5_000];
        assert_eq!(pointer(api::zmp_check(z, &ctx).map(drop)), "/points/polygons_m");
        // 160,000 readings × 16 numbers with μ; without μ (12) they fit.
        let mut f: api::FtZmpRequest = from_value(json!({"setup": {"mu": 0.8}, "readings": [{}]})).unwrap();
        f.readings = vec![f.readings[0]; 160_000];
        assert_eq!(pointer(api::ft_zmp(f.clone(), &ctx).map(drop)), "/readings");
        f.setup.as_mut().unwrap().mu = None;
        f.readings.truncate(4);
        assert!(api::ft_zmp(f, &ctx).is_ok());
        let mut csv = String::from("left_fx_n,left_fy_n,left_fz_n,left_mx_nm,left_my_nm,left_mz_nm\n");
        csv.push_str(&"0,0,100,0,0,0\n".repeat(160_000));
        let query = api::FtCsvQuery { mu: Some(0.8), ..Default::default() };
        assert_eq!(pointer(api::ft_zmp_csv(&csv, &query, &ctx).map(drop)), "");
        // A 100,000-sample trajectory: FORREST's 12 efforts + 25 numbers each.
        let tr = |n: usize| {
            json!({"robot": {"preset": "forrest"}, "dt_s": 0.001, "joints": [], "q": vec![Vec::<f64>::new(); n],
                   "base_m": vec![[0.0, 0.0, 0.8]; n]})
        };
        let d: api::InverseDynamicsRequest = from_value(json!({"trajectory": tr(100_000)})).unwrap();
        assert_eq!(pointer(api::inverse_dynamics(d, &ctx).map(drop)), "/trajectory/q");
        // Given loads of 10 joints × 100,000 samples: (3 + 4 × 10) each.
        let names: Vec<String> = (0..10).map(|j| format!("j{j}")).collect();
        let l: api::SizingRequest = from_value(
            json!({"loads": {"dt_s": 0.001, "joints": names, "effort": [vec![0.0; 10]]}, "recommend": false}),
        )
        .unwrap();
        let mut l = l;
        l.loads.as_mut().unwrap().effort = vec![vec![0.0; 10]; 100_000];
        assert_eq!(pointer(api::size_actuators(l.clone(), &ctx).map(drop)), "/loads/effort");
        l.series = false;
        assert!(api::size_actuators(l, &ctx).is_ok(), "without its series the reply fits");
    }
}
