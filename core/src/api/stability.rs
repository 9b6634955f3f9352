//! `POST /v1/stability/…`: is the ZMP (or a CoP, or the capture point)
//! inside the support polygon, and by how much.

use super::Ctx;
use super::Warning;
use super::cancel::{Cancelled, cancelled};
use super::gait::{GaitPlanRequest, per_sample_reply, solve_request};
use super::limits::{self, MAX_OUTPUT_VALUES, output_values};
use super::limits::{MAX_POLYGONS, MAX_SERIES_SAMPLES, MAX_VERTICES};
use super::memory::Work;
use super::motion::{JointTrajectoryIn, resolve_motion};
use super::problem::Problem;
use super::validate::{FINITE, finite_points};
use crate::stability::multibody_zmp::{MotionError, ZmpTrajectory, multibody_zmp_trajectory};
use crate::stability::polygon::{GEOMETRY_TOLERANCE, convex_hull, signed_area};
use crate::stability::zmp_check::{SeriesCheck, check_series};
use nalgebra::Point2;
use serde::{Deserialize, Serialize};

/// What a series of points is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum PointKind {
    /// A zero-moment point.
    Zmp,
    /// A centre of pressure.
    Cop,
    /// A capture point (inside: the robot can stop without a step).
    CapturePoint,
}

/// Points to check against given polygons.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct PointsIn {
    /// What the points are (default `zmp`).
    #[serde(default = "default_kind")]
    #[cfg_attr(feature = "openapi", schema(default = default_kind))]
    pub kind: PointKind,
    /// The points (world x–y, m): one, or a time series (at most 1,000,000).
    pub points_m: Vec<[f64; 2]>,
    /// Sample period of the series (s), in (0, 1], for the time spent outside; default 0.005.
    #[serde(default = "super::gait::default_dt")]
    #[cfg_attr(feature = "openapi", schema(default = super::gait::default_dt, exclusive_minimum = 0.0, maximum = 1.0))]
    pub dt_s: f64,
    /// Support polygons (world x–y, m), each of 3 to 256 vertices spanning
    /// a positive area; each is replaced by its convex hull (so any vertex
    /// order, and non-convex outlines, are accepted).
    pub polygons_m: Vec<Vec<[f64; 2]>>,
    /// Index into `polygons_m` per point; may be omitted when there is one polygon.
    #[serde(default)]
    pub polygon_of_sample: Option<Vec<usize>>,
}

fn default_kind() -> PointKind {
    PointKind::Zmp
}

/// What to check: given points, or a gait plan's implied ZMP and capture point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "points": {
        "kind": "zmp",
        "points_m": [[0.02, 0.0], [0.05, 0.01], [0.12, 0.02], [0.16, 0.03]],
        "dt_s": 0.01,
        "polygons_m": [[[-0.09, -0.06], [0.15, -0.06], [0.15, 0.06], [-0.09, 0.06]]]
    },
    "required_margin_m": 0.02
})))]
#[serde(deny_unknown_fields)]
pub struct ZmpCheckRequest {
    /// Points with their polygons (give `points` or `plan`).
    #[serde(default)]
    pub points: Option<PointsIn>,
    /// A gait plan request: its implied ZMP and its capture point are
    /// checked against its support polygons.
    #[serde(default)]
    pub plan: Option<Box<GaitPlanRequest>>,
    /// Required margin (m): with it, each check also gives a pass/fail verdict.
    #[serde(default)]
    pub required_margin_m: Option<f64>,
}

/// One series checked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SeriesCheckOut {
    /// What the points are.
    pub kind: PointKind,
    /// Number of samples.
    pub samples: usize,
    /// Whether every point is inside (margin ≥ 0).
    pub inside: bool,
    /// With `required_margin_m`: whether every margin meets it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub passes: Option<bool>,
    /// Signed margin per sample (m): distance to the nearest edge inside, minus the distance outside.
    pub margins_m: Vec<f64>,
    /// Nearest edge per sample: edge i runs from vertex i to vertex i + 1 of that sample's polygon.
    pub nearest_edge: Vec<usize>,
    /// The smallest margin (m).
    pub worst_margin_m: f64,
    /// Its sample.
    pub worst_sample: usize,
    /// Its time (s).
    pub worst_t_s: f64,
    /// The edge it is nearest, as its two end points (m).
    pub worst_edge_m: [[f64; 2]; 2],
    /// Time spent outside (s): samples outside × dt.
    pub time_outside_s: f64,
}

/// The checks and the (hulled) polygons they used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ZmpCheckResponse {
    /// One check per series (given points: one; a plan: the implied ZMP, then the capture point).
    pub checks: Vec<SeriesCheckOut>,
    /// The support polygons (world x–y, m), counter-clockwise.
    pub polygons_m: Vec<Vec<[f64; 2]>>,
    /// Polygon index per sample.
    pub polygon_of_sample: Vec<usize>,
}

fn to_points(v: &[[f64; 2]]) -> Vec<Point2<f64>> {
    v.iter().map(|&[x, y]| Point2::new(x, y)).collect()
}

fn out(kind: PointKind, c: SeriesCheck, dt: f64, polygons: &[Vec<Point2<f64>>], of_sample: &[usize]) -> SeriesCheckOut {
    let (worst, k, edge) = c.worst;
    let poly = &polygons[of_sample[k]];
    let (a, b) = (poly[edge], poly[(edge + 1) % poly.len()]);
    SeriesCheckOut {
        kind,
        samples: c.margins.len(),
        inside: c.samples_outside == 0,
        passes: c.passes,
        worst_margin_m: worst,
        worst_sample: k,
        worst_t_s: k as f64 * dt,
        worst_edge_m: [[a.x, a.y], [b.x, b.y]],
        time_outside_s: c.samples_outside as f64 * dt,
        margins_m: c.margins,
        nearest_edge: c.edges,
    }
}

/// Numbers per sample of a plan's check: two series' margin and edge, and
/// the polygon index.
const PLAN_CHECK_FIELDS_PER_SAMPLE: usize = 5;

/// Checks points, or a gait plan, against support polygons.
pub fn zmp_check(req: ZmpCheckRequest, ctx: &Ctx) -> Result<ZmpCheckResponse, Problem> {
    FINITE.meaning("negative allows that much outside").check_opt("/required_margin_m", req.required_margin_m)?;
    match (req.points, req.plan) {
        (Some(p), None) => check_points(p, req.required_margin_m, ctx),
        (None, Some(plan)) => {
            let per_sample = |_: &crate::model::Model| PLAN_CHECK_FIELDS_PER_SAMPLE;
            let polygons = |model: &crate::model::Model, steps: usize| {
                (2 * steps + 1) * 2 * model.feet().iter().map(|f| f.polygon.len()).sum::<usize>()
            };
            let reply = |model: &crate::model::Model, footsteps: &crate::gait::footsteps::FootstepPlan, n| {
                per_sample_reply(&plan, &per_sample, polygons(model, footsteps.steps.len()))(model, footsteps, n)
            };
            let (_, settings, solved) =
                solve_request(&plan, None, &|_| Work::Plan, &reply, ctx).map_err(|p| p.under("/plan"))?;
            let pattern = &solved.pattern;
            let of_sample: Vec<usize> = pattern
                .timeline
                .phases
                .iter()
                .enumerate()
                .flat_map(|(i, ph)| std::iter::repeat_n(i, ph.len()))
                .collect();
            let checks = [(PointKind::Zmp, &pattern.zmp_implied), (PointKind::CapturePoint, &pattern.capture_point)]
                .into_iter()
                .map(|(kind, series)| {
                    let points = to_points(series);
                    let c = check_series(&points, &of_sample, &pattern.polygons, req.required_margin_m, ctx.cancel)?;
                    Ok(out(kind, c, settings.dt, &pattern.polygons, &of_sample))
                })
                .collect::<Result<_, Cancelled>>()?;
            Ok(ZmpCheckResponse {
                checks,
                polygons_m: pattern.polygons.iter().map(|p| p.iter().map(|v| [v.x, v.y]).collect()).collect(),
                polygon_of_sample: of_sample,
            })
        }
        (Some(_), Some(_)) => Err(Problem::invalid("/plan", "give either points or plan, not both")),
        (None, None) => Err(Problem::invalid("/points", "give points (with polygons) or a gait plan request (plan)")),
    }
}

fn check_points(p: PointsIn, required: Option<f64>, ctx: &Ctx) -> Result<ZmpCheckResponse, Problem> {
    let n = p.points_m.len();
    if n == 0 || n > MAX_SERIES_SAMPLES {
        return Err(Problem::invalid("/points/points_m", format!("{n} points; give 1 to {MAX_SERIES_SAMPLES}")));
    }
    finite_points("/points/points_m", &p.points_m)?;
    limits::SAMPLE_PERIOD.check("/points/dt_s", p.dt_s)?;
    if p.polygons_m.is_empty() || p.polygons_m.len() > MAX_POLYGONS {
        return Err(Problem::invalid(
            "/points/polygons_m",
            format!("{} polygons; give 1 to {MAX_POLYGONS}", p.polygons_m.len()),
        ));
    }
    // The reply: margin, edge and polygon index per point, the polygons.
    let vertices: usize = p.polygons_m.iter().map(Vec::len).sum();
    let (per_point, fixed) = (3, 2 * vertices);
    let (at, how) = if 2 * vertices > MAX_OUTPUT_VALUES / 2 {
        ("/points/polygons_m", "give fewer polygon vertices".to_string())
    } else {
        ("/points/points_m", format!("give at most {} points", (MAX_OUTPUT_VALUES - fixed) / per_point))
    };
    limits::admit_output(ctx, output_values(n, per_point, fixed), n, Work::Series, at, &how)?;
    let mut polygons = Vec::with_capacity(p.polygons_m.len());
    for (i, poly) in p.polygons_m.iter().enumerate() {
        let at = format!("/points/polygons_m/{i}");
        if poly.len() < 3 || poly.len() > MAX_VERTICES {
            return Err(Problem::invalid(
                at,
                format!("{} vertices; a support polygon needs 3 to {MAX_VERTICES}", poly.len()),
            ));
        }
        finite_points(&at, poly)?;
        let hull = convex_hull(&to_points(poly));
        if hull.len() < 3 || signed_area(&hull) <= GEOMETRY_TOLERANCE {
            return Err(Problem::invalid(
                at,
                "the vertices are collinear (or coincide): a support polygon needs a positive area",
            ));
        }
        polygons.push(hull);
    }
    let of_sample = match p.polygon_of_sample {
        Some(v) => {
            if v.len() != n {
                return Err(Problem::invalid(
                    "/points/polygon_of_sample",
                    format!("{} entries for {n} points; give one polygon index per point", v.len()),
                ));
            }
            if let Some(k) = v.iter().position(|&i| i >= polygons.len()) {
                return Err(Problem::invalid(
                    format!("/points/polygon_of_sample/{k}"),
                    format!("polygon {} does not exist; there are {}", v[k], polygons.len()),
                ));
            }
            v
        }
        None if polygons.len() == 1 => vec![0; n],
        None => {
            return Err(Problem::invalid(
                "/points/polygon_of_sample",
                "with more than one polygon, give the polygon index of every point",
            ));
        }
    };
    let c = check_series(&to_points(&p.points_m), &of_sample, &polygons, required, ctx.cancel)?;
    Ok(ZmpCheckResponse {
        checks: vec![out(p.kind, c, p.dt_s, &polygons, &of_sample)],
        polygons_m: polygons.iter().map(|p| p.iter().map(|v| [v.x, v.y]).collect()).collect(),
        polygon_of_sample: of_sample,
    })
}

/// A motion whose full multibody ZMP to compute.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "plan": {
        "robot": {"preset": "forrest"},
        "walk": {"steps": 4, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2},
        "com_height_m": 0.7,
        "generator": {"type": "extended_capture_point"}
    }
})))]
#[serde(deny_unknown_fields)]
pub struct MultibodyZmpRequest {
    /// A gait plan request: its joint trajectory (Newton CoM IK unless
    /// `com_ik` says otherwise) is evaluated and compared with the plan's
    /// cart-table ZMP. Give `plan` or `trajectory`.
    #[serde(default)]
    pub plan: Option<Box<GaitPlanRequest>>,
    /// An explicit joint trajectory.
    #[serde(default)]
    pub trajectory: Option<Box<JointTrajectoryIn>>,
    /// Gravity (m/s²), in (0, 100], default 9.80665.
    #[serde(default = "crate::standard_gravity")]
    #[cfg_attr(feature = "openapi", schema(default = crate::standard_gravity, exclusive_minimum = 0.0, maximum = 100.0))]
    pub gravity_mps2: f64,
}

/// The ZMP of the whole multibody motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct MultibodyZmpResponse {
    /// Number of samples.
    pub samples: usize,
    /// Sample period (s).
    pub dt_s: f64,
    /// Multibody ZMP per sample (m, world ground plane), from the rates of
    /// linear and angular momentum; `null` where the ground pushes nothing
    /// (free fall).
    pub zmp_m: Vec<Option<[f64; 2]>>,
    /// The planned ZMP compared with (the plan's cart-table ZMP), if any (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planned_zmp_m: Option<Vec<[f64; 2]>>,
    /// |multibody − planned| per sample (m); `null` without a ZMP or a plan.
    pub distance_m: Vec<Option<f64>>,
    /// Largest distance (m).
    pub max_distance_m: f64,
    /// Its time (s), if any was compared.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_distance_t_s: Option<f64>,
    /// RMS distance over the compared samples (m).
    pub rms_distance_m: f64,
    /// Samples without a ZMP.
    pub samples_without_zmp: usize,
    /// What deserves attention (a link whose kept inertia is not physical).
    pub warnings: Vec<Warning>,
}

fn multibody_out(t: ZmpTrajectory, dt: f64, planned: Option<Vec<[f64; 2]>>) -> MultibodyZmpResponse {
    let d = t.deviation;
    MultibodyZmpResponse {
        samples: t.zmp.len(),
        dt_s: dt,
        zmp_m: t.zmp.iter().map(|z| z.as_ref().ok().map(|z| [z.point.x, z.point.y])).collect(),
        max_distance_m: d.max,
        max_distance_t_s: d.worst_sample.map(|k| k as f64 * dt),
        rms_distance_m: d.rms,
        samples_without_zmp: d.without_zmp,
        warnings: Vec::new(),
        distance_m: if planned.is_some() { t.distance } else { vec![None; t.zmp.len()] },
        planned_zmp_m: planned,
    }
}

/// Numbers per sample of a multibody ZMP reply: the ZMP, the planned one
/// and their distance.
const MULTIBODY_FIELDS_PER_SAMPLE: usize = 5;

/// The ZMP of the full multibody motion of a plan or a joint trajectory.
pub fn multibody_zmp(req: MultibodyZmpRequest, ctx: &Ctx) -> Result<MultibodyZmpResponse, Problem> {
    let gravity = limits::GRAVITY.check("/gravity_mps2", req.gravity_mps2)?;
    let per_sample = |_: &crate::model::Model| MULTIBODY_FIELDS_PER_SAMPLE;
    let m = resolve_motion(req.plan.as_deref(), req.trajectory.as_deref(), &per_sample, ctx)?;
    let compare = m.planned_zmp.clone().unwrap_or_else(|| vec![[0.0; 2]; m.samples()]);
    let t = multibody_zmp_trajectory(&m.model, &m.sampled(), &compare, gravity, ctx.cancel).map_err(|e| {
        let field = match (&e, m.at) {
            (MotionError::Cancelled, _) => return cancelled(),
            (MotionError::TooFewSamples { .. }, "/trajectory") => "/trajectory/q",
            _ => m.at,
        };
        Problem::invalid(field, e.to_string())
    })?;
    let planned = m.planned_zmp;
    let compared = planned.is_some();
    let mut out = multibody_out(t, m.dt, planned);
    out.warnings = super::inertia_warnings(&m.model);
    if !compared {
        (out.max_distance_m, out.max_distance_t_s, out.rms_distance_m) = (0.0, None, 0.0);
    }
    Ok(out)
}
