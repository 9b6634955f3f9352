//! ZMP preview control (Kajita et al. 2003, "Biped walking pattern
//! generation by using preview control of zero-moment point", ICRA 2003),
//! built on the preview servo of Katayama et al. 1985
//! ("Design of an optimal controller for a discrete-time system subject to
//! previewable demand", Int. J. Control 41(3)).
//!
//! # Model and controller
//!
//! Each horizontal axis is the cart-table triple integrator of
//! [`super::cart_table`]: `s_{k+1} = A s_k + B u_k`, ZMP `p_k = C s_k`, jerk
//! `u` \[m/s³\]. With the ZMP error `e_k = p_k − p_ref,k` and increments
//! `Δs_k = s_k − s_{k−1}`, `Δu_k = u_k − u_{k−1}`, `Δp_ref,k = p_ref,k − p_ref,k−1`,
//! the augmented (servo) system is
//!
//! ```text
//! X_k = [e_k; Δs_k],   X_{k+1} = Ã X_k + B̃ Δu_k − Ĩ Δp_ref,k+1,
//! Ã = [[1, C A], [0, A]],   B̃ = [C B; B],   Ĩ = [1, 0, 0, 0]ᵀ,
//! ```
//!
//! and the controller minimises `J = Σ Qe e_k² + Δs_kᵀ Qx Δs_k + R Δu_k²`
//! (Kajita 2003's cost; note that `R` weighs the jerk *increment*). With
//! `P` the stabilising solution of the discrete algebraic Riccati equation
//!
//! ```text
//! P = Q̃ + ÃᵀPÃ − ÃᵀPB̃ (R + B̃ᵀPB̃)⁻¹ B̃ᵀPÃ,   Q̃ = diag(Qe, Qx),
//! ```
//!
//! and `S = R + B̃ᵀPB̃`, `[G_I, G_x] = S⁻¹ B̃ᵀPÃ`, `A_c = Ã − B̃ [G_I, G_x]`,
//! the preview gains are `G_d(1) = −G_I`, `G_d(j) = −S⁻¹ B̃ᵀ (A_cᵀ)^{j−1} P Ĩ`
//! (`j = 1 … N_L`), and Kajita's control law is
//!
//! ```text
//! u_k = −G_I Σ_{i=0}^{k} e_i − G_x s_k − Σ_{j=1}^{N_L} G_d(j) p_ref,k+j.
//! ```
//!
//! This module runs the same law in Katayama's incremental form,
//! `Δu_k = −G_I e_k − G_x Δs_k − Σ_j G_d(j) Δp_ref,k+j`, which is the summed
//! law above plus the constant that makes it exact for any start: the plan
//! starts from the caller's initial state with a jerk-free past
//! (`u_{−1} = 0`, `s_{−1} = A⁻¹ s_0`), so a robot at rest on a constant
//! reference stays at rest wherever it stands, and no integrator has to
//! unwind a truncated-horizon offset. The reference beyond the last sample
//! is held at its last value. Both axes use the same gains.
//!
//! # Riccati solution
//!
//! The DARE is solved once per [`PreviewGains::new`], in two stages.
//!
//! 1. Structure-preserving doubling (SDA; Lin & Xu 2006, "Convergence
//!    analysis of structure-preserving doubling algorithms for Riccati-type
//!    matrix equations", SIAM J. Matrix Anal. Appl. 28(1)):
//!    `A₀ = Ã, G₀ = B̃R⁻¹B̃ᵀ, H₀ = Q̃`, `W = I + G_k H_k`,
//!    `A_{k+1} = A_k W⁻¹ A_k`, `G_{k+1} = G_k + A_k W⁻¹ G_k A_kᵀ`,
//!    `H_{k+1} = H_k + A_kᵀ H_k W⁻¹ A_k → P`, quadratically. (The plain
//!    fixed-point iteration `P ← …` converges only linearly, at the square
//!    of the slowest closed-loop pole, 0.983 at Kajita's setting: thousands
//!    of iterations.)
//! 2. Newton–Hewer polishing (Hewer 1971, "An iterative technique for the
//!    computation of the steady state gains for the discrete optimal
//!    regulator", IEEE TAC 16(4)): with the gain `K` of the current `P`,
//!    solve the Stein equation `P = A_cᵀ P A_c + Q̃ + Kᵀ R K` (a 16×16 linear
//!    system). This is needed: the closed loop has a nearly repeated pole
//!    (0.983 ± 1e-5 i at Kajita's setting), the DARE is ill-conditioned, and
//!    the doubling alone stalls at a relative residual of 2e-4; two Newton
//!    steps then reach 1e-16.
//!
//! Convergence is the relative Riccati residual `‖res(P)‖_F / ‖P‖_F`
//! falling below [`PreviewParams::riccati_tolerance`] within
//! [`PreviewParams::riccati_max_iterations`] iterations of both stages
//! together (about 14 at Kajita's setting); otherwise the call fails with
//! [`PreviewError::RiccatiNotConverged`] carrying the residual and the
//! count. At Kajita's setting `G_I = 621.1`, `G_x = [72408, 21284, 175.75]`.
//!
//! # Units and frame
//!
//! SI: metres, seconds; world x forward, y left (REP 103) — the paper's
//! horizontal axes, so nothing is converted. Only the ratios of the
//! weights matter; `Qe` is per m², `R` per (m/s³)².

use super::cart_table::{CartState, CartTable, CartTableError, CartTrajectory, check_plan};
use crate::cancel::{Cancel, Cancelled};
use nalgebra::{Matrix3, Matrix4, RowVector3, RowVector4, SMatrix, SVector, Vector3, Vector4};
use std::fmt;

/// Default preview horizon \[s\]: Kajita 2003 previews 1.6 s. At z_c = 0.8 m,
/// dt = 5 ms the last preview gain is 0.8 % of the first, and a 3 s horizon
/// changes the ZMP tracking of a walk by under 1 mm.
pub const DEFAULT_PREVIEW_TIME: f64 = 1.6;
/// Default ZMP-error weight Qe \[1/m²\] (Kajita 2003: 1).
pub const DEFAULT_QE: f64 = 1.0;
/// Default jerk-increment weight R \[1/(m/s³)²\] (Kajita 2003: 1e-6 with
/// Qe = 1, at dt = 5 ms, z_c ≈ 0.8 m): ZMP tracking within 3 mm in steady
/// walking; smaller values track closer with larger jerks.
pub const DEFAULT_R: f64 = 1e-6;
/// Default cap on Riccati iterations (doubling and Newton together): both
/// converge quadratically, 12 + 2 iterations at Kajita's setting; 100 leaves
/// room for badly scaled weights.
pub const DEFAULT_RICCATI_MAX_ITERATIONS: usize = 100;
/// Default relative Riccati residual tolerance: the round-off floor of the
/// residual is about 1e-16 at Kajita's setting; 1e-12 leaves four orders
/// for worse-conditioned weights and is passed in one more Newton step.
pub const DEFAULT_RICCATI_TOLERANCE: f64 = 1e-12;
/// Doubling stops (and Newton–Hewer takes over) once an iteration changes
/// `H` by less than this, relative: four orders above f64 round-off, where
/// the doubling has converged as far as its conditioning lets it.
const DOUBLING_STALL: f64 = 1e-12;
/// Longest accepted preview horizon \[samples\]: the preview term costs
/// O(N_L) per sample; 100 000 samples (500 s at dt = 5 ms) is far beyond
/// any useful horizon and bounds memory and time.
pub const MAX_PREVIEW_SAMPLES: usize = 100_000;

/// Parameters of the preview servo; see the module doc for the cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreviewParams {
    /// Preview horizon \[s\] (≥ 0); N_L = round(preview_time / dt) samples.
    pub preview_time: f64,
    /// ZMP-error weight Qe \[1/m²\] (> 0).
    pub qe: f64,
    /// Diagonal of the state-increment weight Qx, for (x, ẋ, ẍ) (each ≥ 0).
    pub qx: [f64; 3],
    /// Jerk-increment weight R \[1/(m/s³)²\] (> 0).
    pub r: f64,
    /// Cap on the Riccati solve's iterations, doubling and Newton (≥ 1).
    pub riccati_max_iterations: usize,
    /// Relative Riccati residual at which the solve has converged (> 0).
    pub riccati_tolerance: f64,
}

impl Default for PreviewParams {
    fn default() -> Self {
        Self {
            preview_time: DEFAULT_PREVIEW_TIME,
            qe: DEFAULT_QE,
            // Kajita 2003: Qx = 0, only the ZMP error and the jerk count.
            qx: [0.0; 3],
            r: DEFAULT_R,
            riccati_max_iterations: DEFAULT_RICCATI_MAX_ITERATIONS,
            riccati_tolerance: DEFAULT_RICCATI_TOLERANCE,
        }
    }
}

/// A field of [`PreviewParams`], for an error that names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PreviewParam {
    /// [`PreviewParams::preview_time`].
    PreviewTime,
    /// [`PreviewParams::qe`].
    Qe,
    /// [`PreviewParams::qx`]`[i]`.
    Qx(usize),
    /// [`PreviewParams::r`].
    R,
    /// [`PreviewParams::riccati_max_iterations`].
    RiccatiMaxIterations,
    /// [`PreviewParams::riccati_tolerance`].
    RiccatiTolerance,
}

impl std::fmt::Display for PreviewParam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::PreviewTime => f.write_str("preview_time"),
            Self::Qe => f.write_str("qe"),
            Self::Qx(i) => write!(f, "qx[{i}]"),
            Self::R => f.write_str("r"),
            Self::RiccatiMaxIterations => f.write_str("riccati_max_iterations"),
            Self::RiccatiTolerance => f.write_str("riccati_tolerance"),
        }
    }
}

/// Why a preview-control plan cannot be generated.
#[derive(Debug, Clone, PartialEq)]
pub enum PreviewError {
    /// The plan's common inputs are invalid.
    Input(CartTableError),
    /// A [`PreviewParams`] field is out of range.
    Parameter {
        /// The field.
        name: PreviewParam,
        /// The rejected value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// `preview_time / dt` exceeds [`MAX_PREVIEW_SAMPLES`].
    HorizonTooLong {
        /// The requested horizon \[samples\].
        samples: f64,
        /// The cap \[samples\].
        max: usize,
    },
    /// The Riccati solve did not reach the tolerance.
    RiccatiNotConverged {
        /// Iterations done (doubling and Newton).
        iterations: usize,
        /// The last relative residual (NaN or infinite if it blew up).
        residual: f64,
    },
    /// The generated trajectory is not finite from this sample on.
    NonFiniteResult {
        /// The first non-finite sample.
        sample: usize,
    },
    /// The caller's [`Cancel`] was set.
    Cancelled,
}

impl From<Cancelled> for PreviewError {
    fn from(_: Cancelled) -> Self {
        Self::Cancelled
    }
}

impl fmt::Display for PreviewError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Input(e) => e.fmt(f),
            Self::Parameter { name, value, requirement } => write!(f, "{name} must be {requirement}, got {value}"),
            Self::HorizonTooLong { samples, max } => {
                write!(f, "the preview horizon is {samples} samples, more than the {max} allowed")
            }
            Self::RiccatiNotConverged { iterations, residual } => write!(
                f,
                "the Riccati equation did not converge: relative residual {residual:e} after {iterations} iterations"
            ),
            Self::NonFiniteResult { sample } => write!(f, "the trajectory is not finite from sample {sample} on"),
            Self::Cancelled => Cancelled.fmt(f),
        }
    }
}

impl std::error::Error for PreviewError {}

impl From<CartTableError> for PreviewError {
    fn from(e: CartTableError) -> Self {
        Self::Input(e)
    }
}

/// The preview servo's gains for one cart table and parameter set: the
/// Riccati equation is solved once here, and [`PreviewGains::generate_to`]
/// then runs any number of plans.
#[derive(Debug, Clone, PartialEq)]
pub struct PreviewGains {
    cart: CartTable,
    riccati: Matrix4<f64>,
    gi: f64,
    gx: RowVector3<f64>,
    gd: Vec<f64>,
    riccati_iterations: usize,
    riccati_residual: f64,
}

impl PreviewGains {
    /// Solves the Riccati equation and computes `G_I`, `G_x` and
    /// `G_d(1…N_L)` for `cart` and `params`.
    pub fn new(cart: &CartTable, params: &PreviewParams) -> Result<Self, PreviewError> {
        let horizon = check_params(cart, params)?;
        let (a, b, q) = augmented(cart, params);
        let (p, riccati_iterations, riccati_residual) =
            solve_dare(&a, &b, &q, params.r, params.riccati_max_iterations, params.riccati_tolerance)?;
        let s = params.r + (b.transpose() * p * b)[0];
        let k: RowVector4<f64> = b.transpose() * p * a / s;
        let ac = a - b * k;
        let mut gd = Vec::with_capacity(horizon);
        let mut x = p.column(0).into_owned();
        for _ in 0..horizon {
            gd.push(-(b.transpose() * x)[0] / s);
            x = ac.transpose() * x;
        }
        Ok(Self {
            cart: *cart,
            riccati: p,
            gi: k[0],
            gx: RowVector3::new(k[1], k[2], k[3]),
            gd,
            riccati_iterations,
            riccati_residual,
        })
    }

    /// The stabilising Riccati solution `P` of the augmented system
    /// (4×4, state `[e, Δx, Δẋ, Δẍ]`).
    pub fn riccati_solution(&self) -> &Matrix4<f64> {
        &self.riccati
    }

    /// Iterations (doubling and Newton) the Riccati solve took.
    pub fn riccati_iterations(&self) -> usize {
        self.riccati_iterations
    }

    /// The relative Riccati residual reached.
    pub fn riccati_residual(&self) -> f64 {
        self.riccati_residual
    }

    /// Integral gain `G_I` \[1/s³\]: jerk per metre of summed ZMP error.
    pub fn integral_gain(&self) -> f64 {
        self.gi
    }

    /// State gain `G_x` for `(x, ẋ, ẍ)` \[1/s³, 1/s², 1/s\].
    pub fn state_gain(&self) -> RowVector3<f64> {
        self.gx
    }

    /// Preview gains `G_d(j)` \[1/s³\], `j = 1 … N_L` (element `j − 1`), in
    /// Kajita's sign convention (`G_d(1) = −G_I`).
    pub fn preview_gains(&self) -> &[f64] {
        &self.gd
    }

    /// The cart table the gains were computed for.
    pub fn cart(&self) -> &CartTable {
        &self.cart
    }

    /// Runs the preview servo over `zmp_ref` (one `[x, y]` per sample, \[m\])
    /// from `initial`, writing one entry per sample into `out` (its buffers
    /// are cleared and grown once; the per-sample loop allocates nothing).
    /// Polls `cancel` at every sample: a sample costs O(N_L), at most
    /// [`MAX_PREVIEW_SAMPLES`] multiply-adds per axis (≈ 0.1 ms).
    pub fn generate_to(
        &self,
        zmp_ref: &[[f64; 2]],
        initial: &CartState,
        out: &mut CartTrajectory,
        cancel: &Cancel,
    ) -> Result<(), PreviewError> {
        check_plan(zmp_ref, initial)?;
        let n = zmp_ref.len();
        out.reset(n);
        let (a, b, c) = (self.cart.a(), self.cart.b(), self.cart.c());
        let dt = self.cart.dt();
        // A⁻¹: the state one jerk-free sample before the start.
        let a_inv = Matrix3::new(1.0, -dt, dt * dt / 2.0, 0.0, 1.0, -dt, 0.0, 0.0, 1.0);
        let mut s = [initial.axis(0), initial.axis(1)];
        let mut s_prev = [a_inv * s[0], a_inv * s[1]];
        let mut u = [0.0; 2];
        for k in 0..n {
            cancel.check()?;
            out.push(&self.cart, &s[0], &s[1]);
            if k + 1 == n {
                break;
            }
            // −Σ_j G_d(j) Δp_ref,k+j; the held reference adds nothing past the end.
            let mut preview = [0.0; 2];
            let ahead = self.gd.len().min(n - 1 - k);
            for (j, gd) in self.gd[..ahead].iter().enumerate() {
                let (next, prev) = (&zmp_ref[k + j + 1], &zmp_ref[k + j]);
                preview[0] -= gd * (next[0] - prev[0]);
                preview[1] -= gd * (next[1] - prev[1]);
            }
            for axis in 0..2 {
                let e = (c * s[axis])[0] - zmp_ref[k][axis];
                let ds: Vector3<f64> = s[axis] - s_prev[axis];
                u[axis] += -self.gi * e - (self.gx * ds)[0] + preview[axis];
                s_prev[axis] = s[axis];
                s[axis] = a * s[axis] + b * u[axis];
            }
        }
        if !out.is_finite() {
            let sample = (0..n).find(|&k| !sample_is_finite(out, k)).unwrap_or(0);
            return Err(PreviewError::NonFiniteResult { sample });
        }
        Ok(())
    }
}

fn sample_is_finite(out: &CartTrajectory, k: usize) -> bool {
    [out.pos[k], out.vel[k], out.acc[k], out.zmp[k]].iter().flatten().all(|v| v.is_finite())
}

/// CoM trajectory by ZMP preview control (see the module doc): solves the
/// Riccati equation once, then tracks `zmp_ref` (one `[x, y]` per sample
/// `k` at time `k·dt`, \[m\]) from `initial`.
pub fn preview_control(
    cart: &CartTable,
    params: &PreviewParams,
    zmp_ref: &[[f64; 2]],
    initial: &CartState,
    cancel: &Cancel,
) -> Result<CartTrajectory, PreviewError> {
    check_plan(zmp_ref, initial)?;
    let gains = PreviewGains::new(cart, params)?;
    let mut out = CartTrajectory::default();
    gains.generate_to(zmp_ref, initial, &mut out, cancel)?;
    Ok(out)
}

/// Validates `params` and returns the horizon N_L \[samples\].
fn check_params(cart: &CartTable, params: &PreviewParams) -> Result<usize, PreviewError> {
    let bad = |name, value, requirement| Err(PreviewError::Parameter { name, value, requirement });
    let finite_at_least = |v: f64, min: f64| v.is_finite() && v >= min;
    if !finite_at_least(params.preview_time, 0.0) {
        return bad(PreviewParam::PreviewTime, params.preview_time, "finite and ≥ 0");
    }
    if !(finite_at_least(params.qe, 0.0) && params.qe > 0.0) {
        return bad(PreviewParam::Qe, params.qe, "finite and > 0");
    }
    for (i, v) in params.qx.into_iter().enumerate() {
        if !finite_at_least(v, 0.0) {
            return bad(PreviewParam::Qx(i), v, "finite and ≥ 0");
        }
    }
    if !(finite_at_least(params.r, 0.0) && params.r > 0.0) {
        return bad(PreviewParam::R, params.r, "finite and > 0");
    }
    if params.riccati_max_iterations == 0 {
        return bad(PreviewParam::RiccatiMaxIterations, 0.0, "≥ 1");
    }
    if !(finite_at_least(params.riccati_tolerance, 0.0) && params.riccati_tolerance > 0.0) {
        return bad(PreviewParam::RiccatiTolerance, params.riccati_tolerance, "finite and > 0");
    }
    let samples = (params.preview_time / cart.dt()).round();
    if samples > MAX_PREVIEW_SAMPLES as f64 {
        return Err(PreviewError::HorizonTooLong { samples, max: MAX_PREVIEW_SAMPLES });
    }
    Ok(samples as usize)
}

/// `(Ã, B̃, Q̃)` of the servo system (module doc).
fn augmented(cart: &CartTable, params: &PreviewParams) -> (Matrix4<f64>, Vector4<f64>, Matrix4<f64>) {
    let (a, b, c) = (cart.a(), cart.b(), cart.c());
    let ca = c * a;
    let mut aa = Matrix4::zeros();
    aa[(0, 0)] = 1.0;
    aa.fixed_view_mut::<1, 3>(0, 1).copy_from(&ca);
    aa.fixed_view_mut::<3, 3>(1, 1).copy_from(&a);
    let bb = Vector4::new((c * b)[0], b.x, b.y, b.z);
    let q = Matrix4::from_diagonal(&Vector4::new(params.qe, params.qx[0], params.qx[1], params.qx[2]));
    (aa, bb, q)
}

/// Relative residual `‖Q + AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA − P‖_F / ‖P‖_F`.
pub(crate) fn dare_residual(a: &Matrix4<f64>, b: &Vector4<f64>, q: &Matrix4<f64>, r: f64, p: &Matrix4<f64>) -> f64 {
    let pa = p * a;
    let bpa: RowVector4<f64> = b.transpose() * pa;
    let s = r + (b.transpose() * p * b)[0];
    let res = q + a.transpose() * pa - bpa.transpose() * bpa / s - p;
    res.norm() / p.norm()
}

/// Doubling, then Newton–Hewer polishing (module doc). Returns `(P,
/// iterations, relative residual)`.
fn solve_dare(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
    max_iterations: usize,
    tolerance: f64,
) -> Result<(Matrix4<f64>, usize, f64), PreviewError> {
    let not_converged = |iterations, residual| Err(PreviewError::RiccatiNotConverged { iterations, residual });
    let (mut ak, mut gk, mut hk) = (*a, b * b.transpose() / r, *q);
    let mut residual = f64::INFINITY;
    let mut iteration = 0;
    // Doubling: quadratic convergence to the stabilising solution, until
    // H stops changing (in f64) or the residual is met.
    while iteration < max_iterations {
        iteration += 1;
        let Some(w_inv) = (Matrix4::identity() + gk * hk).try_inverse() else {
            return not_converged(iteration, residual);
        };
        let aw = ak * w_inv;
        let g_next = gk + aw * gk * ak.transpose();
        let h_next = hk + ak.transpose() * hk * w_inv * ak;
        ak = aw * ak;
        // G and H are symmetric; re-symmetrising stops round-off from
        // accumulating an antisymmetric part.
        gk = (g_next + g_next.transpose()) / 2.0;
        let h_next = (h_next + h_next.transpose()) / 2.0;
        let change = (h_next - hk).norm() / h_next.norm();
        hk = h_next;
        residual = dare_residual(a, b, q, r, &hk);
        if !residual.is_finite() {
            return not_converged(iteration, residual);
        }
        if residual <= tolerance {
            return Ok((hk, iteration, residual));
        }
        if change <= DOUBLING_STALL {
            break;
        }
    }
    // Newton–Hewer: P ← the solution of the Stein equation
    // P = A_cᵀ P A_c + Q + Kᵀ R K for the current gain K (16×16 solve).
    let mut p = hk;
    while iteration < max_iterations {
        iteration += 1;
        let s = r + (b.transpose() * p * b)[0];
        let k: RowVector4<f64> = b.transpose() * p * a / s;
        let act = (a - b * k).transpose();
        let m = q + k.transpose() * k * r;
        let stein = SMatrix::<f64, 16, 16>::identity() - act.kronecker(&act);
        let Some(vec_p) = stein.lu().solve(&SVector::<f64, 16>::from_column_slice(m.as_slice())) else {
            return not_converged(iteration, residual);
        };
        let next = Matrix4::from_column_slice(vec_p.as_slice());
        p = (next + next.transpose()) / 2.0;
        residual = dare_residual(a, b, q, r, &p);
        if !residual.is_finite() {
            return not_converged(iteration, residual);
        }
        if residual <= tolerance {
            return Ok((p, iteration, residual));
        }
    }
    not_converged(iteration, residual)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::STANDARD_GRAVITY;
    use crate::gait::cart_table::test_walk::walk;

    /// Kajita 2003's setting: dt = 5 ms, z_c = 0.8 m.
    fn kajita_cart() -> CartTable {
        CartTable::new(0.005, 0.8, STANDARD_GRAVITY).expect("valid cart table")
    }

    fn max_error(traj: &CartTrajectory, zmp_ref: &[[f64; 2]], range: std::ops::Range<usize>) -> f64 {
        range
            .map(|k| {
                let (p, r) = (traj.zmp[k], zmp_ref[k]);
                (p[0] - r[0]).abs().max((p[1] - r[1]).abs())
            })
            .fold(0.0, f64::max)
    }

    /// The solution satisfies the DARE to 1e-9 relative (the solver stops at
    /// 1e-12; round-off in the residual is ~1e-16), and agrees with the
    /// plain fixed-point Riccati iteration, an independent oracle: it
    /// converges linearly at the squared slowest closed-loop pole (0.983²),
    /// so 20 000 steps take it to round-off (measured 5e-15 relative; the
    /// bound 1e-9 allows for the DARE's condition number, ~1e5 here).
    #[test]
    fn riccati_solution_satisfies_the_dare_and_matches_the_plain_iteration() {
        let cart = kajita_cart();
        let params = PreviewParams::default();
        let gains = PreviewGains::new(&cart, &params).expect("converges");
        let (a, b, q) = augmented(&cart, &params);
        let p = gains.riccati_solution();
        assert!(dare_residual(&a, &b, &q, params.r, p) <= 1e-9);
        assert!(gains.riccati_iterations() < 40, "{} doublings", gains.riccati_iterations());

        let mut plain = q;
        for _ in 0..20_000 {
            let bpa: RowVector4<f64> = b.transpose() * plain * a;
            let s = params.r + (b.transpose() * plain * b)[0];
            plain = q + a.transpose() * plain * a - bpa.transpose() * bpa / s;
            plain = (plain + plain.transpose()) / 2.0;
        }
        assert!((plain - p).norm() <= 1e-9 * p.norm(), "{}", (plain - p).norm() / p.norm());
        // Kajita's relation between the integral and the first preview gain.
        assert_eq!(gains.preview_gains()[0], -gains.integral_gain());
        assert_eq!(gains.preview_gains().len(), 320);
    }

    /// Started at rest at the origin with a constant reference elsewhere,
    /// the CoM settles on the reference: after 6 s (many closed-loop time
    /// constants of ~0.3 s) position within 1 µm, velocity within 1 µm/s.
    #[test]
    fn constant_reference_the_com_converges_to_it() {
        let cart = kajita_cart();
        let target = [0.05, -0.03];
        let zmp_ref = vec![target; 1200];
        let traj = preview_control(
            &cart,
            &PreviewParams::default(),
            &zmp_ref,
            &CartState::at_rest([0.0, 0.0]),
            Cancel::never(),
        )
        .expect("generates");
        let last = traj.len() - 1;
        for (axis, t) in target.iter().enumerate() {
            assert!((traj.pos[last][axis] - t).abs() < 1e-6, "{:?}", traj.pos[last]);
            assert!(traj.vel[last][axis].abs() < 1e-6);
            assert!((traj.zmp[last][axis] - t).abs() < 1e-6);
        }
        // At rest on a constant reference nothing moves at all.
        let still =
            preview_control(&cart, &PreviewParams::default(), &zmp_ref, &CartState::at_rest(target), Cancel::never())
                .expect("generates");
        assert!(still.pos.iter().all(|p| (p[0] - target[0]).abs() < 1e-12 && (p[1] - target[1]).abs() < 1e-12));
    }

    /// Kajita's setting on a 10-step walk (0.2 m steps, 0.8 s single +
    /// 0.2 s double support, feet at y = ±0.1 m). From the first single
    /// support on, the cart-table ZMP stays within 3.5 mm of the reference
    /// (measured 2.9 mm; the error sits at the corners of the linear
    /// transfers and is the price of R = 1e-6: R = 1e-8 gives 0.4 mm). The
    /// first transfer is worse, ≤ 1 cm (measured 8.8 mm, lateral): the plan
    /// starts at rest only 0.8 s before the ZMP must move 0.1 m sideways,
    /// and the cart table's unstable mode (ω = √(g/z_c) = 3.5 /s) needs
    /// e^{−0.8 ω} ≈ 6 % of that move as an opposite ZMP excursion.
    #[test]
    fn steady_walking_tracks_the_footstep_reference_within_millimetres() {
        let cart = kajita_cart();
        let w = walk(10, cart.dt());
        let traj = preview_control(
            &cart,
            &PreviewParams::default(),
            &w.zmp_ref,
            &CartState::at_rest(w.zmp_ref[0]),
            Cancel::never(),
        )
        .expect("generates");
        assert_eq!(traj.len(), w.zmp_ref.len());
        let first_single = w.single_support[0].0;
        let steady = max_error(&traj, &w.zmp_ref, first_single..w.zmp_ref.len());
        let anywhere = max_error(&traj, &w.zmp_ref, 0..w.zmp_ref.len());
        eprintln!("preview control walk: from the first single support {steady:.2e} m, anywhere {anywhere:.2e} m");
        assert!(steady <= 3.5e-3, "{steady}");
        assert!(anywhere <= 1e-2, "{anywhere}");
        // 1 s after the last transfer the CoM is within 2 mm of the final
        // reference (measured 1.0 mm, lateral): 1 s is 3.4 time constants
        // of the slowest closed-loop pole (0.983 per sample, τ = 0.29 s).
        let last = traj.len() - 1;
        for axis in 0..2 {
            assert!((traj.pos[last][axis] - w.zmp_ref[last][axis]).abs() < 2e-3, "{:?}", traj.pos[last]);
        }
    }

    /// With no preview (N_L = 0) the servo only reacts to the error it
    /// already has: on the same walk its worst ZMP error is more than ten
    /// times the previewed one (measured 0.30 m against 8.7 mm: without preview the
    /// CoM starts each shift only once the ZMP error has appeared).
    #[test]
    fn without_preview_tracking_is_much_worse() {
        let cart = kajita_cart();
        let w = walk(10, cart.dt());
        let initial = CartState::at_rest(w.zmp_ref[0]);
        let run = |preview_time| {
            let params = PreviewParams { preview_time, ..PreviewParams::default() };
            let traj = preview_control(&cart, &params, &w.zmp_ref, &initial, Cancel::never()).expect("generates");
            max_error(&traj, &w.zmp_ref, 0..w.zmp_ref.len())
        };
        let (with, without) = (run(DEFAULT_PREVIEW_TIME), run(0.0));
        eprintln!("preview 1.6 s: {with:.2e} m, no preview: {without:.2e} m");
        assert!(without > 10.0 * with, "{without} vs {with}");
    }

    /// One doubling iteration cannot reach 1e-12: the error carries the
    /// iteration count and the residual reached.
    #[test]
    fn riccati_iteration_cap_gives_an_error_with_the_residual() {
        let params = PreviewParams { riccati_max_iterations: 1, ..PreviewParams::default() };
        match PreviewGains::new(&kajita_cart(), &params) {
            Err(PreviewError::RiccatiNotConverged { iterations: 1, residual }) => {
                assert!(residual > params.riccati_tolerance && residual.is_finite())
            }
            other => panic!("{other:?}"),
        }
    }

    /// A jerk weight so small that B̃R⁻¹B̃ᵀ overflows makes the doubling
    /// blow up: an error with a non-finite residual, never NaN gains.
    #[test]
    fn overflowing_weights_give_an_error_not_nan() {
        let params = PreviewParams { r: 1e-300, qe: 1e300, ..PreviewParams::default() };
        let err = PreviewGains::new(&kajita_cart(), &params).expect_err("cannot converge");
        assert!(matches!(err, PreviewError::RiccatiNotConverged { .. }), "{err}");
    }

    #[test]
    fn bad_inputs_are_typed_errors() {
        assert!(matches!(CartTable::new(0.0, 0.8, 9.8), Err(CartTableError::Parameter { name: "dt", .. })));
        assert!(matches!(
            CartTable::new(0.005, f64::NAN, 9.8),
            Err(CartTableError::Parameter { name: "com_height", .. })
        ));
        let cart = kajita_cart();
        let p = PreviewParams::default();
        let rest = CartState::at_rest([0.0; 2]);
        assert_eq!(
            preview_control(&cart, &p, &[], &rest, Cancel::never()),
            Err(PreviewError::Input(CartTableError::EmptyReference))
        );
        assert_eq!(
            preview_control(&cart, &p, &[[0.0, 0.0], [f64::INFINITY, 0.0]], &rest, Cancel::never()),
            Err(PreviewError::Input(CartTableError::NonFiniteReference { sample: 1 }))
        );
        let bad_r = PreviewParams { r: -1.0, ..p };
        assert!(matches!(
            preview_control(&cart, &bad_r, &[[0.0; 2]], &rest, Cancel::never()),
            Err(PreviewError::Parameter { name: PreviewParam::R, .. })
        ));
        let long = PreviewParams { preview_time: 1e9, ..p };
        assert!(matches!(
            preview_control(&cart, &long, &[[0.0; 2]], &rest, Cancel::never()),
            Err(PreviewError::HorizonTooLong { .. })
        ));
    }
}
