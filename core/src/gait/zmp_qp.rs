//! ZMP-constrained quadratic program for the CoM (Wieber 2006, "Trajectory
//! free linear model predictive control for stable walking in the presence
//! of strong perturbations", Humanoids 2006; PlaCo's walk pattern generator
//! solves the same kind of problem). Where preview control
//! ([`super::preview_control`]) only *tracks* the reference ZMP, this
//! generator *guarantees* that the cart-table ZMP stays inside the support
//! polygon, shrunk by a safety margin, at every sample. Wieber solves the
//! QP over a receding horizon, once per control period; a pattern
//! generator knows the whole plan, so this module solves it once over all
//! samples (with the terminal rest constraint in place of a horizon end).
//!
//! # Problem
//!
//! Each horizontal axis is the cart-table triple integrator of
//! [`super::cart_table`] (`s_{k+1} = A s_k + B u_k`, ZMP `p_k = C s_k`). Over
//! the whole plan, `k = 0 … n−1`, both axes together:
//!
//! ```text
//! minimise   Σ_k Qz ‖p_k − p_ref,k‖² + Σ_{k<n−1} R ‖u_k‖²
//! subject to s_0 = initial state,
//!            s_{k+1} = A s_k + B u_k                      (k < n−1),
//!            n_eᵀ p_k ≤ h_e − margin  for every edge e of the
//!              support polygon of sample k                 (1 ≤ k ≤ n−1),
//!            ẋ_{n−1} = ẍ_{n−1} = 0                         (ends at rest).
//! ```
//!
//! `n_e` is edge `e`'s outward unit normal and `h_e = n_eᵀ a_e` for a vertex
//! `a_e` on it, so moving every edge inward by `margin` is exactly the
//! shrunk polygon. Sample 0 is fixed by the initial state; its ZMP is
//! checked up front instead ([`ZmpQpError::InitialZmpOutside`]).
//! No velocity or acceleration regularisation is needed: the terminal
//! rest constraint and the jerk cost make the problem well posed.
//!
//! # Formulation (sparse, linear cost in n)
//!
//! The states are decision variables next to the jerks and the dynamics are
//! equality constraints, so every matrix is block-banded in time and the
//! solver's sparse LDLᵀ factorisation (AMD-ordered) costs O(n) per
//! interior-point iteration, where a condensed formulation (jerks only)
//! would be dense and O(n³). Measured (`benches/generators.rs`, 2 cores):
//! 0.10 s for a 10-step walk (2 401 samples, 7 iterations), 1.3 s for 100
//! steps (20 401 samples, 8 iterations) — 12.6× the time for 8.5× the
//! samples: one more iteration, and a per-iteration cost growing somewhat
//! faster than n at that size (memory traffic of the larger factor). Variables per sample `k`: `(d, ẋ, ẍ)` for x then y, then the two
//! jerks (none at the last sample): `8n − 2` in all. The position variable
//! is the deviation `d_k = x_k − p_ref,k` from the reference, not `x_k`:
//! then the ZMP error is `C (d, ẋ, ẍ)` (no linear cost term), and every
//! number the solver sees is of the order of the walk's ZMP excursions
//! (~0.1 m) however far the plan walks — a 100-step plan ending 20 m away
//! is as well scaled as a 1-step one, so the solver's relative tolerance
//! is a tolerance in metres.
//!
//! # Solver
//!
//! Clarabel (Goulart & Chen 2024, interior point, sparse QDLDL), with
//! `verbose = false`, tolerances `tol_feas = tol_gap_abs = tol_gap_rel =`
//! [`ZmpQpParams::tolerance`] (default 1e-8, Clarabel's own), iteration cap
//! [`ZmpQpParams::max_iterations`] (default 200, Clarabel's own; the test
//! walks take 7–9) and no time limit: the result never depends on the
//! clock (Clarabel reads one for its statistics only). Statuses map to
//! [`ZmpQpError`]: primal infeasible → [`ZmpQpError::Infeasible`]; the
//! iteration cap → [`ZmpQpError::MaxIterations`]; everything else that is
//! not `Solved` or `AlmostSolved` → [`ZmpQpError::NumericalTrouble`]; each
//! carries the solver's [`SolverReport`]. A solution is returned only after
//! it is checked: finite, and every ZMP inside its shrunk polygon within
//! `10 × tolerance` metres ([`ZmpQpError::ConstraintViolated`] otherwise).
//!
//! # Units and frame
//!
//! SI: metres, seconds; world x forward, y left (REP 103), polygons
//! counter-clockwise in the world x–y plane. Only the weights' ratio
//! matters: `Qz` is per m², `R` per (m/s³)².

use super::cart_table::{CartState, CartTable, CartTableError, CartTrajectory, check_plan};
use crate::cancel::{Cancel, Cancelled};
use crate::stability::polygon::{GEOMETRY_TOLERANCE, is_strictly_convex_ccw, signed_area};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolution, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{Point2, Vector2, Vector3};
use std::fmt;

/// Default ZMP-tracking weight Qz \[1/m²\]: the reference unit; only R/Qz
/// matters.
pub const DEFAULT_ZMP_WEIGHT: f64 = 1.0;
/// Default jerk weight R \[1/(m/s³)²\]: 1e-8 relative to Qz tracks a
/// feasible footstep reference within 0.3 mm in steady walking at
/// dt = 5 ms, z_c = 0.8 m, with peak jerks of about 20 m/s³. (1e-6,
/// preview control's R — there it weighs the jerk *increment* — lets the
/// ZMP cut the transfer corners by 6 mm here.)
pub const DEFAULT_JERK_WEIGHT: f64 = 1e-8;
/// Default safety margin \[m\] by which every support-polygon edge is moved
/// inward: 1 cm, a tenth of a small biped's sole width, keeps the ZMP off
/// the edges, where the foot starts to tip, while leaving most of the
/// polygon usable.
pub const DEFAULT_MARGIN: f64 = 0.01;
/// Default interior-point iteration cap (Clarabel's default).
pub const DEFAULT_MAX_ITERATIONS: u32 = 200;
/// Default solver tolerance (Clarabel's default for feasibility and the
/// duality gap).
pub const DEFAULT_TOLERANCE: f64 = 1e-8;

/// Weights, margin and solver settings of the ZMP QP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpQpParams {
    /// ZMP-tracking weight Qz \[1/m²\] (> 0).
    pub zmp_weight: f64,
    /// Jerk weight R \[1/(m/s³)²\] (> 0).
    pub jerk_weight: f64,
    /// Inward margin on every support-polygon edge \[m\] (≥ 0).
    pub margin: f64,
    /// Interior-point iteration cap (≥ 1).
    pub max_iterations: u32,
    /// Solver feasibility and gap tolerance (finite, in (0, 1e-3]); the
    /// returned ZMPs are checked inside their shrunk polygons to
    /// `10 × tolerance` m.
    pub tolerance: f64,
}

impl Default for ZmpQpParams {
    fn default() -> Self {
        Self {
            zmp_weight: DEFAULT_ZMP_WEIGHT,
            jerk_weight: DEFAULT_JERK_WEIGHT,
            margin: DEFAULT_MARGIN,
            max_iterations: DEFAULT_MAX_ITERATIONS,
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

/// The support polygons of a plan: a list of distinct convex
/// counter-clockwise polygons (world x–y \[m\]) and, per sample, the index of
/// its polygon — a 2 000-sample walk over 20 footholds stores 20 polygons,
/// not 2 000.
#[derive(Debug, Clone, Copy)]
pub struct SupportSchedule<'a, P: AsRef<[Point2<f64>]>> {
    /// Distinct support polygons, each strictly convex and counter-clockwise.
    pub polygons: &'a [P],
    /// `polygons` index per sample (one per reference sample).
    pub polygon_of_sample: &'a [usize],
}

/// What the solver reported.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverReport {
    /// Clarabel's status (`"Solved"`, `"PrimalInfeasible"`, …).
    pub status: String,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Primal objective (the cost above) \[dimensionless\].
    pub objective: f64,
    /// Primal residual, as Clarabel scales it.
    pub primal_residual: f64,
    /// Dual residual, as Clarabel scales it.
    pub dual_residual: f64,
}

impl SolverReport {
    /// What a finished Clarabel solve says about itself.
    pub(crate) fn of(solution: &DefaultSolution<f64>) -> SolverReport {
        SolverReport {
            status: format!("{:?}", solution.status),
            iterations: solution.iterations,
            objective: solution.obj_val,
            primal_residual: solution.r_prim,
            dual_residual: solution.r_dual,
        }
    }
}

/// A solved plan: the CoM trajectory and how the solve went.
#[derive(Debug, Clone, PartialEq)]
pub struct ZmpQpSolution {
    /// CoM and cart-table ZMP per sample.
    pub trajectory: CartTrajectory,
    /// The solver's report.
    pub report: SolverReport,
}

/// A field of [`ZmpQpParams`], for an error that names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ZmpQpParam {
    /// [`ZmpQpParams::zmp_weight`].
    ZmpWeight,
    /// [`ZmpQpParams::jerk_weight`].
    JerkWeight,
    /// [`ZmpQpParams::margin`].
    Margin,
    /// [`ZmpQpParams::max_iterations`].
    MaxIterations,
    /// [`ZmpQpParams::tolerance`].
    Tolerance,
}

impl std::fmt::Display for ZmpQpParam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::ZmpWeight => "zmp_weight",
            Self::JerkWeight => "jerk_weight",
            Self::Margin => "margin",
            Self::MaxIterations => "max_iterations",
            Self::Tolerance => "tolerance",
        })
    }
}

/// Why a ZMP-QP plan cannot be generated.
#[derive(Debug, Clone, PartialEq)]
pub enum ZmpQpError {
    /// The plan's common inputs are invalid.
    Input(CartTableError),
    /// A [`ZmpQpParams`] field is out of range.
    Parameter {
        /// The field.
        name: ZmpQpParam,
        /// The rejected value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The plan has fewer than two samples (no dynamics to optimise).
    TooFewSamples {
        /// The number of samples.
        samples: usize,
    },
    /// `polygon_of_sample` does not have one entry per reference sample.
    SupportLength {
        /// Reference samples.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// `polygon_of_sample[sample]` is not an index into `polygons`.
    PolygonIndex {
        /// The sample.
        sample: usize,
        /// The index given.
        index: usize,
        /// The number of polygons.
        polygons: usize,
    },
    /// A polygon in use is not finite, strictly convex and counter-clockwise.
    InvalidPolygon {
        /// The polygon's index.
        polygon: usize,
        /// The first sample using it.
        sample: usize,
    },
    /// Shrinking a polygon by the margin leaves nothing (no area).
    MarginTooLarge {
        /// The first sample whose polygon is affected.
        sample: usize,
        /// The polygon's index.
        polygon: usize,
        /// The margin \[m\].
        margin: f64,
    },
    /// The initial state's ZMP is outside sample 0's shrunk polygon.
    InitialZmpOutside {
        /// The initial cart-table ZMP \[m\].
        zmp: [f64; 2],
        /// Its worst edge slack \[m\] (negative: outside by that much).
        slack: f64,
    },
    /// The solver could not build the problem (a bug if it ever happens).
    Setup(String),
    /// The solver proved the problem infeasible: no ZMP trajectory inside
    /// the shrunk polygons joins the initial state to rest.
    Infeasible(SolverReport),
    /// The solver hit the iteration cap.
    MaxIterations(SolverReport),
    /// The solver stopped on numerical trouble.
    NumericalTrouble(SolverReport),
    /// The returned solution leaves a shrunk polygon by more than the
    /// tolerance (or is not finite: NaN slack).
    ConstraintViolated {
        /// The sample.
        sample: usize,
        /// The worst edge slack \[m\] (negative).
        slack: f64,
        /// The solver's report.
        report: SolverReport,
    },
    /// The caller's [`Cancel`] was set.
    Cancelled,
}

impl From<Cancelled> for ZmpQpError {
    fn from(_: Cancelled) -> Self {
        Self::Cancelled
    }
}

impl fmt::Display for ZmpQpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let solver = |f: &mut fmt::Formatter<'_>, what: &str, r: &SolverReport| {
            write!(
                f,
                "{what}: solver status {} after {} iterations (primal residual {:e}, dual residual {:e})",
                r.status, r.iterations, r.primal_residual, r.dual_residual
            )
        };
        match self {
            Self::Input(e) => e.fmt(f),
            Self::Parameter { name, value, requirement } => write!(f, "{name} must be {requirement}, got {value}"),
            Self::TooFewSamples { samples } => write!(f, "the plan needs at least 2 samples, got {samples}"),
            Self::SupportLength { expected, got } => {
                write!(f, "polygon_of_sample has {got} entries for {expected} reference samples")
            }
            Self::PolygonIndex { sample, index, polygons } => {
                write!(f, "polygon_of_sample[{sample}] = {index}, but there are {polygons} polygons")
            }
            Self::InvalidPolygon { polygon, sample } => write!(
                f,
                "polygon {polygon} (first used at sample {sample}) is not finite, strictly convex and counter-clockwise"
            ),
            Self::MarginTooLarge { sample, polygon, margin } => write!(
                f,
                "the support polygon of sample {sample} (polygon {polygon}) shrunk by the margin {margin} m is empty"
            ),
            Self::InitialZmpOutside { zmp, slack } => write!(
                f,
                "the initial ZMP ({}, {}) m is {:e} m outside the shrunk support polygon of sample 0",
                zmp[0], zmp[1], -slack
            ),
            Self::Setup(message) => write!(f, "the QP solver rejected the problem: {message}"),
            Self::Infeasible(r) => solver(f, "no ZMP trajectory inside the shrunk support polygons exists", r),
            Self::MaxIterations(r) => solver(f, "the QP solver hit its iteration cap", r),
            Self::NumericalTrouble(r) => solver(f, "the QP solver failed numerically", r),
            Self::ConstraintViolated { sample, slack, report } => solver(
                f,
                &format!("the solution's ZMP at sample {sample} is {:e} m outside its shrunk polygon", -slack),
                report,
            ),
            Self::Cancelled => Cancelled.fmt(f),
        }
    }
}

impl std::error::Error for ZmpQpError {}

impl From<CartTableError> for ZmpQpError {
    fn from(e: CartTableError) -> Self {
        Self::Input(e)
    }
}

/// An edge's half-plane `nᵀ p ≤ h` (outward unit normal `n`, offset `h` \[m\]).
#[derive(Debug, Clone, Copy)]
struct HalfPlane {
    n: Vector2<f64>,
    h: f64,
}

impl HalfPlane {
    /// `h − nᵀ p` \[m\]: positive inside.
    fn slack(&self, p: &Point2<f64>) -> f64 {
        self.h - self.n.dot(&p.coords)
    }
}

/// The edges of a CCW polygon as half-planes moved inward by `margin`.
fn shrunk_half_planes(polygon: &[Point2<f64>], margin: f64) -> Vec<HalfPlane> {
    let m = polygon.len();
    (0..m)
        .map(|i| {
            let (a, b) = (polygon[i], polygon[(i + 1) % m]);
            let t = (b - a).normalize();
            let n = Vector2::new(t.y, -t.x);
            HalfPlane { n, h: n.dot(&a.coords) - margin }
        })
        .collect()
}

/// Worst (smallest) slack of `p` over `planes` \[m\].
fn worst_slack(planes: &[HalfPlane], p: &Point2<f64>) -> f64 {
    planes.iter().map(|hp| hp.slack(p)).fold(f64::INFINITY, f64::min)
}

/// Area \[m²\] of `polygon` clipped by every half-plane (Sutherland–Hodgman;
/// exact for convex polygons): the shrunk polygon's area.
fn clipped_area(polygon: &[Point2<f64>], planes: &[HalfPlane]) -> f64 {
    let mut poly = polygon.to_vec();
    let mut next = Vec::with_capacity(poly.len() + planes.len());
    for hp in planes {
        next.clear();
        for i in 0..poly.len() {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            let (sa, sb) = (hp.slack(&a), hp.slack(&b));
            if sa >= 0.0 {
                next.push(a);
            }
            if (sa >= 0.0) != (sb >= 0.0) {
                next.push(a + (b - a) * (sa / (sa - sb)));
            }
        }
        std::mem::swap(&mut poly, &mut next);
        if poly.is_empty() {
            return 0.0;
        }
    }
    signed_area(&poly)
}

/// Validates everything up front; returns the shrunk half-planes of every
/// polygon in use (empty for unused ones).
fn check_inputs<P: AsRef<[Point2<f64>]>>(
    cart: &CartTable,
    params: &ZmpQpParams,
    zmp_ref: &[[f64; 2]],
    support: &SupportSchedule<P>,
    initial: &CartState,
) -> Result<Vec<Vec<HalfPlane>>, ZmpQpError> {
    let bad = |name, value, requirement| Err(ZmpQpError::Parameter { name, value, requirement });
    if !(params.zmp_weight.is_finite() && params.zmp_weight > 0.0) {
        return bad(ZmpQpParam::ZmpWeight, params.zmp_weight, "finite and > 0");
    }
    if !(params.jerk_weight.is_finite() && params.jerk_weight > 0.0) {
        return bad(ZmpQpParam::JerkWeight, params.jerk_weight, "finite and > 0");
    }
    if !(params.margin.is_finite() && params.margin >= 0.0) {
        return bad(ZmpQpParam::Margin, params.margin, "finite and ≥ 0");
    }
    if params.max_iterations == 0 {
        return bad(ZmpQpParam::MaxIterations, 0.0, "≥ 1");
    }
    if !(params.tolerance > 0.0 && params.tolerance <= 1e-3) {
        return bad(ZmpQpParam::Tolerance, params.tolerance, "in (0, 1e-3]");
    }
    check_plan(zmp_ref, initial)?;
    let n = zmp_ref.len();
    if n < 2 {
        return Err(ZmpQpError::TooFewSamples { samples: n });
    }
    if support.polygon_of_sample.len() != n {
        return Err(ZmpQpError::SupportLength { expected: n, got: support.polygon_of_sample.len() });
    }
    let count = support.polygons.len();
    let mut first_use = vec![None; count];
    for (sample, &index) in support.polygon_of_sample.iter().enumerate() {
        let Some(first) = first_use.get_mut(index) else {
            return Err(ZmpQpError::PolygonIndex { sample, index, polygons: count });
        };
        first.get_or_insert(sample);
    }
    let mut planes = vec![Vec::new(); count];
    for (polygon, first) in first_use.iter().enumerate() {
        let Some(sample) = *first else { continue };
        let vertices = support.polygons[polygon].as_ref();
        let finite = vertices.iter().all(|v| v.x.is_finite() && v.y.is_finite());
        if !(finite && is_strictly_convex_ccw(vertices)) {
            return Err(ZmpQpError::InvalidPolygon { polygon, sample });
        }
        let shrunk = shrunk_half_planes(vertices, params.margin);
        if clipped_area(vertices, &shrunk) <= GEOMETRY_TOLERANCE {
            return Err(ZmpQpError::MarginTooLarge { sample, polygon, margin: params.margin });
        }
        planes[polygon] = shrunk;
    }
    let zmp0 = [cart.zmp(&initial.axis(0)), cart.zmp(&initial.axis(1))];
    let slack = worst_slack(&planes[support.polygon_of_sample[0]], &Point2::new(zmp0[0], zmp0[1]));
    if slack < -10.0 * params.tolerance {
        return Err(ZmpQpError::InitialZmpOutside { zmp: zmp0, slack });
    }
    Ok(planes)
}

/// Index of state component `i` (0: d, 1: ẋ, 2: ẍ) of `axis` at sample `k`.
fn state(k: usize, axis: usize, i: usize) -> usize {
    8 * k + 3 * axis + i
}

/// Index of the jerk of `axis` at sample `k < n − 1`.
fn jerk(k: usize, axis: usize) -> usize {
    8 * k + 6 + axis
}

/// Sparse matrix in triplet form.
struct Triplets {
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
}

impl Triplets {
    fn with_capacity(nnz: usize) -> Self {
        Self { rows: Vec::with_capacity(nnz), cols: Vec::with_capacity(nnz), vals: Vec::with_capacity(nnz) }
    }

    fn push(&mut self, row: usize, col: usize, val: f64) {
        self.rows.push(row);
        self.cols.push(col);
        self.vals.push(val);
    }

    fn into_csc(self, m: usize, n: usize) -> CscMatrix<f64> {
        CscMatrix::new_from_triplets(m, n, self.rows, self.cols, self.vals)
    }
}

/// Constraint rows `A z + s = b` under construction.
struct Constraints {
    a: Triplets,
    b: Vec<f64>,
}

impl Constraints {
    fn with_capacity(rows: usize, nnz: usize) -> Self {
        Self { a: Triplets::with_capacity(nnz), b: Vec::with_capacity(rows) }
    }

    /// Appends the row `Σ val·z[col] (+ s) = value`, dropping zero entries.
    fn row(&mut self, entries: &[(usize, f64)], value: f64) {
        let row = self.b.len();
        for &(col, val) in entries.iter().filter(|e| e.1 != 0.0) {
            self.a.push(row, col, val);
        }
        self.b.push(value);
    }
}

/// CoM trajectory from the ZMP-constrained QP (see the module doc): tracks
/// `zmp_ref` (one `[x, y]` per sample `k` at time `k·dt`, \[m\]) with the
/// cart-table ZMP kept inside each sample's support polygon shrunk by
/// `params.margin`, from `initial` to rest.
///
/// Polls `cancel` between the set-up stages and, through Clarabel's
/// termination callback, once per interior-point iteration; a cancelled
/// solve is [`ZmpQpError::Cancelled`]. Clarabel's own set-up (equilibration,
/// ordering, symbolic factorisation) cannot be interrupted: it and one
/// iteration are what a cancel may wait for (both grow with the samples;
/// `core::api` caps them, `api::limits::MAX_ZMP_QP_SAMPLES`).
pub fn zmp_qp<P: AsRef<[Point2<f64>]>>(
    cart: &CartTable,
    params: &ZmpQpParams,
    zmp_ref: &[[f64; 2]],
    support: &SupportSchedule<P>,
    initial: &CartState,
    cancel: &Cancel,
) -> Result<ZmpQpSolution, ZmpQpError> {
    let planes = check_inputs(cart, params, zmp_ref, support, initial)?;
    cancel.check()?;
    let n = zmp_ref.len();
    let nvar = 8 * (n - 1) + 6;
    let (a, b, kappa) = (cart.a(), cart.b(), cart.zmp_factor());

    // Cost ½ zᵀ P z with P upper triangular: 2·Qz·CᵀC per sample and axis on
    // (d, ẍ), 2·R per jerk.
    let (qz, r) = (params.zmp_weight, params.jerk_weight);
    let mut cost = Triplets::with_capacity(8 * n);
    for k in 0..n {
        for axis in 0..2 {
            let (d, acc) = (state(k, axis, 0), state(k, axis, 2));
            cost.push(d, d, 2.0 * qz);
            cost.push(d, acc, -2.0 * qz * kappa);
            cost.push(acc, acc, 2.0 * qz * kappa * kappa);
            if k + 1 < n {
                cost.push(jerk(k, axis), jerk(k, axis), 2.0 * r);
            }
        }
    }

    cancel.check()?;
    // Constraints A z + s = b: equalities (zero cone) first, then the
    // polygon edges (s ≥ 0).
    let edges: usize = support.polygon_of_sample[1..].iter().map(|&i| planes[i].len()).sum();
    let n_eq = 6 + 6 * (n - 1) + 4;
    let mut con = Constraints::with_capacity(n_eq + edges, 6 + 6 * (n - 1) * 4 + 4 + 4 * edges);
    for (axis, r0) in zmp_ref[0].iter().enumerate() {
        let s0 = initial.axis(axis);
        let start = [s0.x - r0, s0.y, s0.z];
        for (i, value) in start.into_iter().enumerate() {
            con.row(&[(state(0, axis, i), 1.0)], value);
        }
    }
    for (k, pair) in zmp_ref.windows(2).enumerate() {
        for (axis, (now, next)) in pair[0].iter().zip(&pair[1]).enumerate() {
            for i in 0..3 {
                // d + p_ref follows the dynamics, so the position row of
                // s_{k+1} − A s_k − B u_k equals p_ref,k − p_ref,k+1 (A e₁ = e₁).
                let value = if i == 0 { now - next } else { 0.0 };
                let entries = [
                    (state(k + 1, axis, i), 1.0),
                    (state(k, axis, 0), -a[(i, 0)]),
                    (state(k, axis, 1), -a[(i, 1)]),
                    (state(k, axis, 2), -a[(i, 2)]),
                    (jerk(k, axis), -b[i]),
                ];
                con.row(&entries, value);
            }
        }
    }
    for axis in 0..2 {
        con.row(&[(state(n - 1, axis, 1), 1.0)], 0.0);
        con.row(&[(state(n - 1, axis, 2), 1.0)], 0.0);
    }
    debug_assert_eq!(con.b.len(), n_eq);
    for k in 1..n {
        let pref = Point2::new(zmp_ref[k][0], zmp_ref[k][1]);
        for hp in &planes[support.polygon_of_sample[k]] {
            let entries = [
                (state(k, 0, 0), hp.n.x),
                (state(k, 0, 2), -kappa * hp.n.x),
                (state(k, 1, 0), hp.n.y),
                (state(k, 1, 2), -kappa * hp.n.y),
            ];
            con.row(&entries, hp.slack(&pref));
        }
    }
    cancel.check()?;
    let m = n_eq + edges;
    let p_mat = cost.into_csc(nvar, nvar);
    let a_mat = con.a.into_csc(m, nvar);
    cancel.check()?;
    let q = vec![0.0; nvar];
    let cones = [SupportedConeT::ZeroConeT(n_eq), SupportedConeT::NonnegativeConeT(edges)];
    let settings = DefaultSettings {
        verbose: false,
        max_iter: params.max_iterations,
        time_limit: f64::INFINITY,
        tol_feas: params.tolerance,
        tol_gap_abs: params.tolerance,
        tol_gap_rel: params.tolerance,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p_mat, &q, &a_mat, &con.b, &cones, settings)
        .map_err(|e| ZmpQpError::Setup(e.to_string()))?;
    cancel.check()?;
    solve_polling(&mut solver, cancel);
    let sol = &solver.solution;
    let report = SolverReport::of(sol);
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        SolverStatus::CallbackTerminated => return Err(ZmpQpError::Cancelled),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            return Err(ZmpQpError::Infeasible(report));
        }
        SolverStatus::MaxIterations => return Err(ZmpQpError::MaxIterations(report)),
        _ => return Err(ZmpQpError::NumericalTrouble(report)),
    }

    let x = &sol.x;
    let mut trajectory = CartTrajectory::default();
    trajectory.reset(n);
    for (k, pref) in zmp_ref.iter().enumerate() {
        let axis_state =
            |axis: usize| Vector3::new(x[state(k, axis, 0)] + pref[axis], x[state(k, axis, 1)], x[state(k, axis, 2)]);
        trajectory.push(cart, &axis_state(0), &axis_state(1));
    }
    let allowed = -10.0 * params.tolerance;
    for (k, zmp) in trajectory.zmp.iter().enumerate().skip(1) {
        let slack = worst_slack(&planes[support.polygon_of_sample[k]], &Point2::new(zmp[0], zmp[1]));
        // NaN slack (a non-finite solution) fails this test too.
        if slack.is_nan() || slack < allowed {
            return Err(ZmpQpError::ConstraintViolated { sample: k, slack, report });
        }
    }
    if !trajectory.is_finite() {
        return Err(ZmpQpError::NumericalTrouble(report));
    }
    Ok(ZmpQpSolution { trajectory, report })
}

/// Runs Clarabel with `cancel` polled once per iteration (its termination
/// callback: status `CallbackTerminated`).
fn solve_polling(solver: &mut DefaultSolver<f64>, cancel: &Cancel) {
    let token = cancel.clone();
    solver.set_termination_callback(move |_| token.is_cancelled());
    solver.solve();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::STANDARD_GRAVITY;
    use crate::gait::cart_table::test_walk::{Walk, walk};

    /// Solver feasibility tolerance 1e-8 on data of order 0.1 m (the
    /// variables are deviations from the reference), so a constraint can be
    /// violated by ~1e-8 m; 1e-7 m leaves an order of margin (and is what
    /// the generator itself checks, 10 × tolerance).
    const INSIDE_TOL: f64 = 1e-7;

    fn cart() -> CartTable {
        CartTable::new(0.005, 0.8, STANDARD_GRAVITY).expect("valid cart table")
    }

    fn rect(x0: f64, x1: f64, y0: f64, y1: f64) -> Vec<Point2<f64>> {
        vec![Point2::new(x0, y0), Point2::new(x1, y0), Point2::new(x1, y1), Point2::new(x0, y1)]
    }

    fn solve(w: &Walk, params: &ZmpQpParams) -> Result<ZmpQpSolution, ZmpQpError> {
        let support = SupportSchedule { polygons: &w.polygons, polygon_of_sample: &w.support };
        zmp_qp(&cart(), params, &w.zmp_ref, &support, &CartState::at_rest(w.zmp_ref[0]), Cancel::never())
    }

    /// Signed distance to the shrunk polygon's nearest edge line, computed
    /// here independently of the generator (positive inside).
    fn slack(polygon: &[Point2<f64>], margin: f64, p: [f64; 2]) -> f64 {
        let m = polygon.len();
        (0..m)
            .map(|i| {
                let (a, b) = (polygon[i], polygon[(i + 1) % m]);
                let e = b - a;
                (e.x * (p[1] - a.y) - e.y * (p[0] - a.x)) / e.norm() - margin
            })
            .fold(f64::INFINITY, f64::min)
    }

    fn max_error(traj: &CartTrajectory, zmp_ref: &[[f64; 2]], range: std::ops::Range<usize>) -> f64 {
        range
            .map(|k| (traj.zmp[k][0] - zmp_ref[k][0]).abs().max((traj.zmp[k][1] - zmp_ref[k][1]).abs()))
            .fold(0.0, f64::max)
    }

    /// A 10-step walk on its real sole polygons (0.2 × 0.1 m soles) with a
    /// 4.5 cm margin, which leaves a 1 cm wide strip in single support, and
    /// R = 1e-6, with which the unconstrained ZMP would cut the transfer
    /// corners by 6 mm: the constraints bind, every cart-table ZMP is inside
    /// its shrunk polygon, the plan starts from the given state, and the CoM
    /// ends at rest (to the solver's equality tolerance, ~1e-8; asserted
    /// 1e-7).
    #[test]
    fn walk_zmp_stays_inside_the_shrunk_polygons_and_ends_at_rest() {
        let w = walk(10, 0.005);
        let params = ZmpQpParams { margin: 0.045, jerk_weight: 1e-6, ..ZmpQpParams::default() };
        let sol = solve(&w, &params).expect("solves");
        let traj = &sol.trajectory;
        assert_eq!(traj.len(), w.zmp_ref.len());
        let worst = (0..traj.len())
            .map(|k| slack(&w.polygons[w.support[k]], params.margin, traj.zmp[k]))
            .fold(f64::INFINITY, f64::min);
        assert!(worst >= -INSIDE_TOL, "{worst}");
        // The start is an equality constraint: exact to the solver's 1e-8.
        for axis in 0..2 {
            assert!((traj.pos[0][axis] - w.zmp_ref[0][axis]).abs() <= 1e-9, "{:?}", traj.pos[0]);
        }
        let last = traj.len() - 1;
        for axis in 0..2 {
            assert!(traj.vel[last][axis].abs() <= 1e-7, "{:?}", traj.vel[last]);
            assert!(traj.acc[last][axis].abs() <= 1e-7, "{:?}", traj.acc[last]);
        }
        let error = max_error(traj, &w.zmp_ref, 0..traj.len());
        // The test is not vacuous: some constraints are active.
        let binding =
            (0..traj.len()).filter(|&k| slack(&w.polygons[w.support[k]], params.margin, traj.zmp[k]) < 1e-6).count();
        assert!(binding > 0);
        eprintln!(
            "zmp qp walk: {} iterations, {binding} samples on an edge, worst slack {worst:.2e} m, max ZMP error {error:.2e} m",
            sol.report.iterations
        );
    }

    /// With one polygon far larger than the walk the constraints never bind.
    /// From the first single support to the second-last sample the ZMP is
    /// within 0.5 mm of the reference (measured 0.39 mm; 0.27 mm in steady
    /// walking — the price of R = 1e-8). The first transfer is worse, ≤ 1 cm
    /// (measured 8.1 mm), for the same reason as in preview control: the
    /// plan starts at rest only 0.8 s before a 0.1 m lateral shift and the
    /// cart table's unstable mode needs an opposite ZMP excursion. The last
    /// sample, where rest is imposed, is off by 2 mm: one sample's error
    /// costs less than the jerk to remove it.
    #[test]
    fn generous_polygon_tracks_the_reference_closely() {
        let mut w = walk(10, 0.005);
        w.polygons = vec![rect(-2.0, 4.0, -2.0, 2.0)];
        w.support = vec![0; w.zmp_ref.len()];
        let sol = solve(&w, &ZmpQpParams::default()).expect("solves");
        let n = w.zmp_ref.len();
        let error = |range: std::ops::Range<usize>| max_error(&sol.trajectory, &w.zmp_ref, range);
        let (steady, anywhere) = (error(w.single_support[0].0..n - 1), error(0..n));
        eprintln!(
            "zmp qp generous polygon: max ZMP error {steady:.2e} m from the first single support, {anywhere:.2e} m anywhere"
        );
        assert!(steady <= 5e-4, "{steady}");
        assert!(anywhere <= 1e-2, "{anywhere}");
    }

    /// A reference 0.2 m ahead of a 0.2 × 0.1 m sole centred at the origin
    /// (outside even the unshrunk sole): the ZMP presses against the shrunk
    /// front edge x = 0.09 m and never crosses it.
    #[test]
    fn reference_outside_the_polygon_the_constraint_binds() {
        let polygons = [rect(-0.1, 0.1, -0.05, 0.05)];
        let n = 400;
        let zmp_ref = vec![[0.2, 0.0]; n];
        let support = SupportSchedule { polygons: &polygons, polygon_of_sample: &vec![0; n] };
        let params = ZmpQpParams::default();
        let sol = zmp_qp(&cart(), &params, &zmp_ref, &support, &CartState::at_rest([0.0, 0.0]), Cancel::never())
            .expect("solves");
        let max_x = sol.trajectory.zmp.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
        assert!(max_x <= 0.09 + INSIDE_TOL, "{max_x}");
        assert!(max_x >= 0.09 - 1e-6, "{max_x}: the constraint should bind");
        // It comes to rest within 1 mm of the edge (measured 0.28 mm short:
        // as in the walk, the last sample's error is cheaper than the jerk).
        let last = sol.trajectory.pos[n - 1];
        assert!((last[0] - 0.09).abs() <= 1e-3, "{last:?}");
    }

    /// A margin of half the sole width leaves the single-support polygons
    /// without area: the error names the first single-support sample.
    #[test]
    fn margin_too_large_names_the_sample() {
        let w = walk(3, 0.005);
        let params = ZmpQpParams { margin: 0.05, ..ZmpQpParams::default() };
        let first_single = w.single_support[0].0;
        assert_eq!(
            solve(&w, &params),
            Err(ZmpQpError::MarginTooLarge { sample: first_single, polygon: w.support[first_single], margin: 0.05 })
        );
    }

    /// Moving at 1 m/s over a 0.2 m sole, the capture point x + ẋ/ω
    /// (ω = √(g/z_c) = 3.5 /s) is 0.29 m ahead, beyond the shrunk edge at
    /// 0.09 m: no ZMP inside the polygon can stop the CoM, and the solver
    /// says so.
    #[test]
    fn an_unstoppable_start_is_infeasible() {
        let polygons = [rect(-0.1, 0.1, -0.05, 0.05)];
        let n = 200;
        let zmp_ref = vec![[0.0, 0.0]; n];
        let support = SupportSchedule { polygons: &polygons, polygon_of_sample: &vec![0; n] };
        let initial = CartState { vel: [1.0, 0.0], ..CartState::at_rest([0.0, 0.0]) };
        match zmp_qp(&cart(), &ZmpQpParams::default(), &zmp_ref, &support, &initial, Cancel::never()) {
            Err(ZmpQpError::Infeasible(report)) => assert!(report.status.contains("Infeasible"), "{report:?}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn iteration_cap_is_a_typed_error() {
        let w = walk(2, 0.005);
        let params = ZmpQpParams { max_iterations: 1, ..ZmpQpParams::default() };
        match solve(&w, &params) {
            Err(ZmpQpError::MaxIterations(report)) => assert_eq!(report.iterations, 1),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn bad_inputs_are_typed_errors() {
        let w = walk(2, 0.005);
        let c = cart();
        let p = ZmpQpParams::default();
        let rest = CartState::at_rest(w.zmp_ref[0]);
        let run = |polygons: &[Vec<Point2<f64>>], of: &[usize], zmp_ref: &[[f64; 2]], initial: &CartState| {
            zmp_qp(&c, &p, zmp_ref, &SupportSchedule { polygons, polygon_of_sample: of }, initial, Cancel::never())
        };
        let short = &w.support[..w.support.len() - 1];
        assert!(matches!(run(&w.polygons, short, &w.zmp_ref, &rest), Err(ZmpQpError::SupportLength { .. })));
        let mut bad_index = w.support.clone();
        bad_index[7] = 99;
        assert!(matches!(
            run(&w.polygons, &bad_index, &w.zmp_ref, &rest),
            Err(ZmpQpError::PolygonIndex { sample: 7, index: 99, .. })
        ));
        let mut clockwise = w.polygons.clone();
        clockwise[0].reverse();
        assert!(matches!(
            run(&clockwise, &w.support, &w.zmp_ref, &rest),
            Err(ZmpQpError::InvalidPolygon { polygon: 0, sample: 0 })
        ));
        let outside = CartState::at_rest([0.5, 0.0]);
        assert!(matches!(
            run(&w.polygons, &w.support, &w.zmp_ref, &outside),
            Err(ZmpQpError::InitialZmpOutside { .. })
        ));
        assert!(matches!(
            run(&w.polygons, &w.support[..1], &w.zmp_ref[..1], &rest),
            Err(ZmpQpError::TooFewSamples { samples: 1 })
        ));
        let bad = ZmpQpParams { jerk_weight: f64::NAN, ..p };
        let support = SupportSchedule { polygons: &w.polygons, polygon_of_sample: &w.support };
        assert!(matches!(
            zmp_qp(&c, &bad, &w.zmp_ref, &support, &rest, Cancel::never()),
            Err(ZmpQpError::Parameter { name: ZmpQpParam::JerkWeight, .. })
        ));
    }

    /// Clarabel stops at its first iteration on a set token (the callback,
    /// not a check around it), and the generator reports it as
    /// [`ZmpQpError::Cancelled`]; with a fresh token the same walk solves
    /// to the same trajectory as with none.
    #[test]
    fn a_set_token_stops_the_solver_through_its_callback() {
        let w = walk(3, 0.005);
        let cancelled = Cancel::new();
        cancelled.cancel();
        // min x² s.t. x ≥ 1: one variable, one inequality.
        let p = CscMatrix::new_from_triplets(1, 1, vec![0], vec![0], vec![2.0]);
        let a = CscMatrix::new_from_triplets(1, 1, vec![0], vec![0], vec![-1.0]);
        let cones = [SupportedConeT::NonnegativeConeT(1)];
        let run = |cancel: &Cancel| {
            let settings = DefaultSettings { verbose: false, ..DefaultSettings::default() };
            let mut solver = DefaultSolver::new(&p, &[0.0], &a, &[-1.0], &cones, settings).unwrap();
            solve_polling(&mut solver, cancel);
            solver
        };
        assert_eq!(run(&cancelled).solution.status, SolverStatus::CallbackTerminated);
        let solved = run(&Cancel::new());
        assert_eq!(solved.solution.status, SolverStatus::Solved);
        assert!((solved.solution.x[0] - 1.0).abs() < 1e-7);
        let support = SupportSchedule { polygons: &w.polygons, polygon_of_sample: &w.support };
        let run = |cancel: &Cancel| {
            zmp_qp(&cart(), &ZmpQpParams::default(), &w.zmp_ref, &support, &CartState::at_rest(w.zmp_ref[0]), cancel)
        };
        assert_eq!(run(&cancelled), Err(ZmpQpError::Cancelled));
        assert_eq!(run(&Cancel::new()), run(Cancel::never()));
    }
}
