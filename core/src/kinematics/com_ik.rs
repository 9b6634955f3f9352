//! Centre-of-mass inverse kinematics on the pelvis position.
//!
//! **Problem.** Given a CoM target `c*` (world), both sole target poses
//! (world) and the base orientation `R` (given; a gait passes a level
//! orientation with a yaw), find the base position `p` with
//! `c(q(p)) = c*`, where `q(p)` are the two legs' inverse-kinematics
//! solutions ([`LegIk`]) for the base at `(p, R)`; any other joints keep the
//! caller's values. Both methods below warm-start from the base position the
//! caller passes (the previous sample's), write the joint angles into the
//! caller's `q` and return the achieved CoM, the residual `|c − c*|` \[m\],
//! the iteration count and the base position. After [`ComIk::new`] nothing is
//! allocated per call: the scratch (a [`Data`]) lives in [`ComIk`], the 6 × 6
//! and 3 × 3 Jacobian blocks on the stack.
//!
//! # `ccgd`: Şanlıtürk & Kocabaş 2024's Converging CoG Difference algorithm (section 2.6)
//!
//! As published (eqs 18–20, Table 2): solve both legs at the current pelvis,
//! compute the CoG (eq 17, [`center_of_mass`]), `G_error = G_ref − G_robot`
//! (eq 18); while `|G_error| ≥ ε`, move the pelvis by `a · G_error / |G_error|`
//! (eqs 19–20), solve both legs (eqs 5–10) and recompute the CoG. Defaults
//! a = ε = 0.001 m (Table 3). [`ComIkSolution::iterations`] counts pelvis
//! moves. Readings:
//! - Eq 20 moves "the hip connected to the foot in contact" and Table 2 line
//!   12 places the other hip at `∓2 [0 y₀ 0]` from it, then lines 22–24 swap
//!   the fixed and moving indices every iteration. With a rigid pelvis of
//!   fixed orientation both hips move by the same `a·Ĝ`, so this is a pelvis
//!   translation and the swap changes nothing (docs/papers.md; the test
//!   `table_2_literally_gives_the_same_iterates` replays Table 2 hip by hip
//!   and finds the same iterates to round-off). Line 12's offset is written
//!   in world axes; it is right only with zero yaw (the pelvis frame's y axis
//!   is meant), which moving the pelvis as a rigid body gets right for any yaw.
//! - The step has a fixed length `a`, and the CoG moves by about `k·a` per
//!   step, `k ≈ |∂c/∂p · Ĝ| < 1` (the diagonal of `J_eff` below is ≈ 0.75 on
//!   FORREST and ≈ 0.5 on the ITU Biped at the tested stances: the feet stay,
//!   so the legs' mass follows the pelvis only partly). So the method cannot
//!   resolve the CoG much below `k·a`: with `ε = a` it stops just inside `ε`
//!   (residuals up to 0.99 mm along the tested trajectories), and with
//!   `ε = a/100` it circles the target until the iteration cap (best residual
//!   0.06–0.1 mm on the presets; tested), the error reporting the best
//!   residual. It steps along `Ĝ` in pelvis space although `∂c/∂p` is not a
//!   multiple of the identity, and a start with the pelvis `d` metres from
//!   its solution takes about `d/a` iterations (the CoG error `≈ k·d` shrinks
//!   by `≈ k·a` per step; 87–89 from 8.7 cm, tested).
//!
//! # `newton`: Newton's method with the exact Jacobian
//!
//! With the soles held fixed and the base orientation given, a base velocity
//! `v` forces the leg joint rates `q̇_leg = −J_foot,leg⁻¹ J_foot,base_lin v`
//! (6 × 6 sole-frame Jacobian of the leg's joints, the leg's columns of
//! [`crate::kinematics::frame_jacobian_to`] by [`frame_jacobian_columns_to`];
//! `J_foot,base_lin = [I; 0]`), so the CoM moves with
//!
//! `J_eff = ∂c/∂p = J_c,base_lin + Σ_legs J_c,leg (−J_foot,leg⁻¹ J_foot,base_lin)`
//!
//! (3 × 3, [`com_jacobian`]; `J_c,base_lin = I`). Each iteration solves
//! `J_eff Δp = c* − c`, halving the step while a leg target becomes
//! unreachable or the residual does not decrease (if ten halvings do not
//! help, the error reports the best point). Convergence is quadratic: from
//! the previous sample (≈ 0.5 mm away at 200 Hz) the residuals go
//! 5e-4 → 1e-7 → 1e-14 m, two iterations. A leg Jacobian or `J_eff` whose
//! elimination pivots span more than [`SINGULAR_PIVOT_RATIO`] (straight knees:
//! the leg cannot lengthen) is a [`ComIkError::Singular`], not NaN. The 6 × 6
//! and 3 × 3 systems are solved by Gaussian elimination with partial pivoting
//! on the stack (no allocation, several times faster than a general LU).
//!
//! # Cancellation and cost
//!
//! Both methods poll the caller's [`Cancel`] once per iteration and stop
//! with [`ComIkError::Cancelled`] once it is set. An iteration of `ccgd` is
//! one evaluation of `c(p)` (both legs' IK, FK, the CoM); one of `newton` is
//! at most `max_halvings + 1` evaluations and a `J_eff`, which costs about
//! one more. An evaluation costs about as much as FK of `links + 16` links
//! (the leg IK being the 16): 1.3 µs on FORREST's 13 links and 12.6 µs on a
//! 253-link model, release build on the development machine — so a poll
//! comes at least every 0.2 ms. `core::api` caps a request's total
//! (`api::limits::MAX_COM_IK_WORK`).
//!
//! Units: metres, radians.

use crate::cancel::{Cancel, Cancelled};
use crate::kinematics::leg_ik::{LegIkConfig, LegIkError, LegIkSetupError, LegIkSolution};
use crate::kinematics::{LegIk, center_of_mass, com_jacobian, forward_kinematics, frame_jacobian_columns_to};
use crate::model::{Data, Model, Side};
use nalgebra::{Isometry3, Matrix3, Matrix6, Point3, Translation3, UnitQuaternion, Vector3};
use std::fmt;

/// A matrix is treated as singular when its smallest LU pivot is below this
/// fraction of its largest \[1\]. The leg IK resolves a straight knee only to
/// √ε_machine ≈ 1e-8 rad (the half-angle form's `√((L₁+L₂)² − D²)` of a
/// round-off distance), and a knee bent by θ gives a pivot ratio ≈ θ: 1e-6
/// catches a straight knee through that round-off, while a knee bent by
/// 1e-4 rad (J_eff ≈ 1e4) is still solved. The leg Jacobians mix metres and
/// radians; on a leg of about 1 m both are O(1).
pub const SINGULAR_PIVOT_RATIO: f64 = 1e-6;

/// What the CoM IK has to meet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComIkTarget {
    /// CoM target c* (world) \[m\].
    pub com: Point3<f64>,
    /// Left sole frame target (world).
    pub left_sole: Isometry3<f64>,
    /// Right sole frame target (world).
    pub right_sole: Isometry3<f64>,
    /// Base orientation (world), held fixed.
    pub base_orientation: UnitQuaternion<f64>,
}

impl ComIkTarget {
    /// The sole target on `side`.
    pub fn sole(&self, side: Side) -> &Isometry3<f64> {
        match side {
            Side::Left => &self.left_sole,
            Side::Right => &self.right_sole,
        }
    }

    fn is_finite(&self) -> bool {
        let iso =
            |t: &Isometry3<f64>| t.translation.vector.iter().chain(t.rotation.coords.iter()).all(|v| v.is_finite());
        self.com.iter().all(|v| v.is_finite())
            && iso(&self.left_sole)
            && iso(&self.right_sole)
            && self.base_orientation.coords.iter().all(|v| v.is_finite())
    }
}

/// Parameters of [`ComIk::ccgd`] (Şanlıtürk & Kocabaş 2024, Table 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CcgdConfig {
    /// Pelvis step `a` per iteration \[m\]: 0.001 (Table 3).
    pub step: f64,
    /// Stop when `|G_error| < ε` \[m\]: 0.001 (Table 3, `G_prec`).
    pub tolerance: f64,
    /// Iteration cap: 500, i.e. 0.5 m of pelvis travel at the default
    /// step — more than a start from the zero pose's base offset needs (87
    /// iterations from 8.7 cm, tested), and beyond what the presets' legs
    /// reach, so hitting it means the method oscillates (`ε` too small for
    /// `a`) or the step is too small for the start. (10 000 until the API
    /// capped a request's total work, `api::limits::MAX_COM_IK_WORK`:
    /// at 10 000 a 2 000-sample trajectory's cap alone exceeded it.)
    pub max_iterations: usize,
}

impl Default for CcgdConfig {
    fn default() -> Self {
        CcgdConfig { step: 0.001, tolerance: 0.001, max_iterations: 500 }
    }
}

/// Parameters of [`ComIk::newton`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonConfig {
    /// Stop when `|c − c*| < tolerance` \[m\]: 1e-9 (round-off of the CoM is
    /// ≈ 1e-16 m, so this is far from the floor and far below any mechanical
    /// tolerance).
    pub tolerance: f64,
    /// Iteration cap: 20 (a warm start needs 2–3, a cold start of 10 cm 4–6).
    pub max_iterations: usize,
    /// Step halvings allowed per iteration when a leg target becomes
    /// unreachable or the residual grows: 10 (down to 1/1024 of the step).
    pub max_halvings: usize,
}

impl Default for NewtonConfig {
    fn default() -> Self {
        NewtonConfig { tolerance: 1e-9, max_iterations: 20, max_halvings: 10 }
    }
}

/// A CoM IK result; the joint angles are in the caller's `q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComIkSolution {
    /// Achieved CoM (world) \[m\].
    pub com: Point3<f64>,
    /// `|c − c*|` \[m\].
    pub residual: f64,
    /// Iterations taken (pelvis moves for ccgd, Newton steps for newton).
    pub iterations: usize,
    /// Base position (world) of the solution \[m\].
    pub base_position: Vector3<f64>,
    /// The left leg's solution (method, joint-limit violations).
    pub left: LegIkSolution,
    /// The right leg's solution.
    pub right: LegIkSolution,
}

impl ComIkSolution {
    /// The leg solution on `side`.
    pub fn leg(&self, side: Side) -> &LegIkSolution {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }
}

/// Which matrix was singular.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SingularMatrix {
    /// The 6 × 6 sole Jacobian of a leg's joints (a straight knee, or a
    /// hip or ankle gimbal lock).
    Leg(Side),
    /// `J_eff = ∂c/∂p`.
    Effective,
}

/// Which CoM IK method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ComIkMethod {
    /// Şanlıtürk & Kocabaş 2024's Converging CoG Difference.
    Ccgd,
    /// Newton with the exact Jacobian.
    Newton,
}

/// Why a CoM IK solve failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ComIkError {
    /// A leg could not reach its sole target from a base position the method
    /// had to evaluate (the start, or every halving of a Newton step).
    Leg {
        /// The base position (world) \[m\].
        base_position: Vector3<f64>,
        /// The leg's error.
        error: LegIkError,
    },
    /// The tolerance was not reached within the iteration cap.
    NotConverged {
        /// Method.
        method: ComIkMethod,
        /// Iterations taken.
        iterations: usize,
        /// Smallest `|c − c*|` reached \[m\].
        best_residual: f64,
        /// Base position (world) where it was reached \[m\].
        best_base_position: Vector3<f64>,
    },
    /// A Jacobian is singular (pivot ratio below [`SINGULAR_PIVOT_RATIO`]).
    Singular {
        /// Which matrix.
        matrix: SingularMatrix,
        /// Iterations taken before.
        iterations: usize,
        /// `|c − c*|` at that point \[m\].
        residual: f64,
        /// Base position (world) there \[m\].
        base_position: Vector3<f64>,
    },
    /// Newton needs square leg Jacobians: this leg does not have 6 joints.
    UnsupportedLeg(Side),
    /// A target, the start position or a parameter is not finite or not
    /// positive.
    InvalidInput(&'static str),
    /// The caller's [`Cancel`] was set; `q` holds the last iterate.
    Cancelled,
}

impl From<Cancelled> for ComIkError {
    fn from(_: Cancelled) -> ComIkError {
        ComIkError::Cancelled
    }
}

impl fmt::Display for ComIkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ComIkError::Leg { base_position: p, error } => {
                write!(f, "with the base at ({:.4}, {:.4}, {:.4}) m: {error}", p.x, p.y, p.z)
            }
            ComIkError::NotConverged { method, iterations, best_residual, .. } => write!(
                f,
                "CoM IK ({}) did not converge in {iterations} iterations; best CoM error {best_residual:.3e} m",
                match method {
                    ComIkMethod::Ccgd => "ccgd",
                    ComIkMethod::Newton => "newton",
                }
            ),
            ComIkError::Singular { matrix, iterations, residual, .. } => write!(
                f,
                "CoM IK: singular {} after {iterations} iterations (CoM error {residual:.3e} m); straight knees cannot move the CoM",
                match matrix {
                    SingularMatrix::Leg(side) => format!("{} leg Jacobian", side.name()),
                    SingularMatrix::Effective => "CoM-to-base Jacobian".to_string(),
                }
            ),
            ComIkError::UnsupportedLeg(side) => {
                write!(f, "CoM IK (newton) needs 6-joint legs; the {} leg has another count", side.name())
            }
            ComIkError::InvalidInput(what) => write!(f, "CoM IK: {what}"),
            ComIkError::Cancelled => write!(f, "CoM IK: {Cancelled}"),
        }
    }
}

impl std::error::Error for ComIkError {}

/// CoM inverse kinematics for one model: both legs' IK and all scratch,
/// set up once ("only contains temporary working memory" besides the legs).
#[derive(Debug, Clone)]
pub struct ComIk {
    legs: [LegIk; 2],
    data: Data,
}

/// One evaluation of `c(p)`: the CoM and both leg solutions.
struct Evaluation {
    com: Point3<f64>,
    legs: [LegIkSolution; 2],
}

impl ComIk {
    /// Sets up both legs of `model` with the default [`LegIkConfig`].
    pub fn new(model: &Model) -> Result<ComIk, LegIkSetupError> {
        ComIk::with_config(model, LegIkConfig::default())
    }

    /// Sets up both legs of `model` with `config`.
    pub fn with_config(model: &Model, config: LegIkConfig) -> Result<ComIk, LegIkSetupError> {
        Ok(ComIk {
            legs: [LegIk::with_config(model, Side::Left, config)?, LegIk::with_config(model, Side::Right, config)?],
            data: Data::new(model),
        })
    }

    /// The leg IK on `side`.
    pub fn leg(&self, side: Side) -> &LegIk {
        &self.legs[side_index(side)]
    }

    /// Kinematics of the last evaluated configuration (the returned solution
    /// after a successful solve): body placements, CoM, CoM Jacobian.
    pub fn data(&self) -> &Data {
        &self.data
    }

    /// Şanlıtürk & Kocabaş 2024's CCGD (module doc): moves the base from `base_position` in
    /// steps of `config.step` until `|c − c*| < config.tolerance`, writing the
    /// legs' joints into `q` (length `model.nq()`; other joints are kept).
    ///
    /// # Panics
    /// If `q.len() != model.nq()` or `model` is not the one this was set up
    /// with (caller bugs).
    pub fn ccgd(
        &mut self,
        model: &Model,
        target: &ComIkTarget,
        config: &CcgdConfig,
        base_position: &Vector3<f64>,
        q: &mut [f64],
        cancel: &Cancel,
    ) -> Result<ComIkSolution, ComIkError> {
        check_inputs(target, base_position)?;
        if !(config.step > 0.0 && config.step.is_finite() && config.tolerance > 0.0 && config.tolerance.is_finite()) {
            return Err(ComIkError::InvalidInput("the CCGD step and tolerance must be positive and finite"));
        }
        let mut p = *base_position;
        let mut eval = self.evaluate(model, target, &p, q)?;
        let (mut best, mut best_p) = (f64::INFINITY, p);
        let mut iterations = 0;
        loop {
            // Eq 18.
            let error = target.com - eval.com;
            let residual = error.norm();
            if residual < best {
                (best, best_p) = (residual, p);
            }
            if residual < config.tolerance {
                return Ok(self.solution(eval, residual, iterations, p));
            }
            if iterations >= config.max_iterations {
                return Err(ComIkError::NotConverged {
                    method: ComIkMethod::Ccgd,
                    iterations,
                    best_residual: best,
                    best_base_position: best_p,
                });
            }
            cancel.check()?;
            // Eqs 19–20 (and Table 2 line 12: the other hip follows rigidly).
            p += error * (config.step / residual);
            eval = self.evaluate(model, target, &p, q)?;
            iterations += 1;
        }
    }

    /// Newton on the base position with the exact `J_eff` (module doc), to
    /// `|c − c*| < config.tolerance`, from `base_position`; writes the legs'
    /// joints into `q` (length `model.nq()`; other joints are kept).
    ///
    /// # Panics
    /// As [`ComIk::ccgd`].
    pub fn newton(
        &mut self,
        model: &Model,
        target: &ComIkTarget,
        config: &NewtonConfig,
        base_position: &Vector3<f64>,
        q: &mut [f64],
        cancel: &Cancel,
    ) -> Result<ComIkSolution, ComIkError> {
        check_inputs(target, base_position)?;
        if !(config.tolerance > 0.0 && config.tolerance.is_finite()) {
            return Err(ComIkError::InvalidInput("the Newton tolerance must be positive and finite"));
        }
        self.check_square_legs()?;
        let mut p = *base_position;
        let mut eval = self.evaluate(model, target, &p, q)?;
        let mut error = target.com - eval.com;
        let mut residual = error.norm();
        let mut iterations = 0;
        loop {
            if residual < config.tolerance {
                return Ok(self.solution(eval, residual, iterations, p));
            }
            if iterations >= config.max_iterations {
                return Err(ComIkError::NotConverged {
                    method: ComIkMethod::Newton,
                    iterations,
                    best_residual: residual,
                    best_base_position: p,
                });
            }
            cancel.check()?;
            let singular = |matrix| ComIkError::Singular { matrix, iterations, residual, base_position: p };
            let j_eff = self.effective_jacobian_here(model).map_err(singular)?;
            let step = solve_checked(j_eff.transpose().into(), [[error.x], [error.y], [error.z]])
                .map(|x| Vector3::new(x[0][0], x[1][0], x[2][0]))
                .ok_or(singular(SingularMatrix::Effective))?;
            // Halve until the legs reach and the residual decreases.
            let mut scale = 1.0;
            let mut accepted = None;
            for _ in 0..=config.max_halvings {
                let trial = p + step * scale;
                match self.evaluate(model, target, &trial, q) {
                    Ok(e) if (target.com - e.com).norm() < residual => {
                        accepted = Some((trial, e));
                        break;
                    }
                    Ok(_) | Err(ComIkError::Leg { .. }) => scale *= 0.5,
                    Err(other) => return Err(other),
                }
            }
            iterations += 1;
            let Some((trial, e)) = accepted else {
                // No descent along the Newton direction (a target at the edge
                // of the workspace, or round-off above the tolerance): put q
                // and data back at the best point and report it.
                self.evaluate(model, target, &p, q)?;
                return Err(ComIkError::NotConverged {
                    method: ComIkMethod::Newton,
                    iterations,
                    best_residual: residual,
                    best_base_position: p,
                });
            };
            (p, eval) = (trial, e);
            error = target.com - eval.com;
            residual = error.norm();
        }
    }

    /// `J_eff = ∂c/∂p` (3 × 3) with the soles on their targets, at base
    /// position `base_position`; writes the legs' joints into `q` like the
    /// solvers.
    pub fn effective_jacobian(
        &mut self,
        model: &Model,
        target: &ComIkTarget,
        base_position: &Vector3<f64>,
        q: &mut [f64],
    ) -> Result<Matrix3<f64>, ComIkError> {
        check_inputs(target, base_position)?;
        self.check_square_legs()?;
        let eval = self.evaluate(model, target, base_position, q)?;
        let residual = (target.com - eval.com).norm();
        self.effective_jacobian_here(model).map_err(|matrix| ComIkError::Singular {
            matrix,
            iterations: 0,
            residual,
            base_position: *base_position,
        })
    }

    fn check_square_legs(&self) -> Result<(), ComIkError> {
        match self.legs.iter().find(|l| l.joints().len() != 6) {
            Some(leg) => Err(ComIkError::UnsupportedLeg(leg.side())),
            None => Ok(()),
        }
    }

    /// Solves both legs for the base at `(p, R)`, then FK and CoM.
    fn evaluate(
        &mut self,
        model: &Model,
        target: &ComIkTarget,
        p: &Vector3<f64>,
        q: &mut [f64],
    ) -> Result<Evaluation, ComIkError> {
        let base = Isometry3::from_parts(Translation3::from(*p), target.base_orientation);
        let leg = |ik: &LegIk, q: &mut [f64]| {
            ik.solve(model, &base, target.sole(ik.side()), q)
                .map_err(|error| ComIkError::Leg { base_position: *p, error })
        };
        let left = leg(&self.legs[0], q)?;
        let right = leg(&self.legs[1], q)?;
        forward_kinematics(model, &mut self.data, &base, q);
        Ok(Evaluation { com: center_of_mass(model, &mut self.data), legs: [left, right] })
    }

    /// `J_eff` at the last evaluation.
    fn effective_jacobian_here(&mut self, model: &Model) -> Result<Matrix3<f64>, SingularMatrix> {
        com_jacobian(model, &mut self.data);
        let mut j_eff = Matrix3::identity();
        for leg in &self.legs {
            let mut j_leg = Matrix6::zeros();
            frame_jacobian_columns_to(model, &self.data, leg.sole_frame(), leg.joints(), &mut j_leg);
            // q̇_leg = −J_leg⁻¹ [I; 0] v.
            let mut rhs = [[0.0; 3]; 6];
            for (i, row) in rhs.iter_mut().take(3).enumerate() {
                row[i] = -1.0;
            }
            let x = solve_checked(j_leg.transpose().into(), rhs).ok_or(SingularMatrix::Leg(leg.side()))?;
            for (k, &j) in leg.joints().iter().enumerate() {
                let column = self.data.com_jacobian.fixed_view::<3, 1>(0, 6 + j);
                for (c, xk) in x[k].iter().enumerate() {
                    j_eff.fixed_view_mut::<3, 1>(0, c).axpy(*xk, &column, 1.0);
                }
            }
        }
        Ok(j_eff)
    }

    fn solution(&self, eval: Evaluation, residual: f64, iterations: usize, p: Vector3<f64>) -> ComIkSolution {
        let [left, right] = eval.legs;
        ComIkSolution { com: eval.com, residual, iterations, base_position: p, left, right }
    }
}

fn side_index(side: Side) -> usize {
    match side {
        Side::Left => 0,
        Side::Right => 1,
    }
}

fn check_inputs(target: &ComIkTarget, base_position: &Vector3<f64>) -> Result<(), ComIkError> {
    if !target.is_finite() {
        return Err(ComIkError::InvalidInput("the CoM target, a sole target or the base orientation is not finite"));
    }
    if !base_position.iter().all(|v| v.is_finite()) {
        return Err(ComIkError::InvalidInput("the start base position is not finite"));
    }
    Ok(())
}

/// Solves `a x = b` (`a` N × N as rows, `b` N × M as rows) by Gaussian
/// elimination with partial pivoting on the stack — several times faster
/// than a general LU for these tiny systems. `None` when the smallest pivot
/// is below [`SINGULAR_PIVOT_RATIO`] times the largest, or the result is not
/// finite.
fn solve_checked<const N: usize, const M: usize>(mut a: [[f64; N]; N], mut b: [[f64; M]; N]) -> Option<[[f64; M]; N]> {
    let (mut largest, mut smallest) = (0.0_f64, f64::INFINITY);
    for col in 0..N {
        let (mut pivot, mut size) = (col, a[col][col].abs());
        for (i, row) in a.iter().enumerate().skip(col + 1) {
            if row[col].abs() > size {
                (pivot, size) = (i, row[col].abs());
            }
        }
        if size == 0.0 || !size.is_finite() {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        (largest, smallest) = (largest.max(size), smallest.min(size));
        let (pivot_row, pivot_rhs) = (a[col], b[col]);
        // One division per pivot; the eliminations and the back substitution
        // multiply by its reciprocal (kept in place of the pivot).
        let inverse = 1.0 / pivot_row[col];
        a[col][col] = inverse;
        for (row, rhs) in a.iter_mut().zip(b.iter_mut()).skip(col + 1) {
            let f = row[col] * inverse;
            if f == 0.0 {
                continue;
            }
            for (x, p) in row.iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
            for (x, p) in rhs.iter_mut().zip(pivot_rhs) {
                *x -= f * p;
            }
        }
    }
    if smallest <= SINGULAR_PIVOT_RATIO * largest {
        return None;
    }
    for col in (0..N).rev() {
        let mut x = b[col];
        for j in col + 1..N {
            for (xk, bj) in x.iter_mut().zip(b[j]) {
                *xk -= a[col][j] * bj;
            }
        }
        for xk in &mut x {
            *xk *= a[col][col];
        }
        b[col] = x;
    }
    b.iter().flatten().all(|v| v.is_finite()).then_some(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::presets::preset;
    use std::f64::consts::PI;

    /// A preset standing on level ground: soles at z = 0 under the hips,
    /// the CoM height of the trajectories \[m\] (with bent knees) and a start
    /// base position.
    struct Stance {
        id: &'static str,
        hip_y: f64,
        com_z: f64,
        start: Vector3<f64>,
    }

    /// FORREST: standing straight its CoM is 0.7736 m above the soles, so
    /// 0.75 m bends the knees (≈ 0.6 rad). ITU Biped: Şanlıtürk & Kocabaş 2024's CoG height
    /// 0.45 m, which the preset reaches with bent knees (standing straight
    /// its CoG is 0.4724 m; see `sanliturk2024_cog_height_is_reached_with_bent_knees`).
    const STANCES: [Stance; 2] = [
        Stance { id: "forrest", hip_y: 0.12, com_z: 0.75, start: Vector3::new(0.0, 0.0, 0.88) },
        Stance { id: "itu-biped", hip_y: 0.0325, com_z: 0.45, start: Vector3::new(0.0, 0.0, 0.85) },
    ];

    fn target(stance: &Stance, com: Point3<f64>, yaw: f64) -> ComIkTarget {
        let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
        let sole = |y: f64| Isometry3::from_parts(Translation3::from(r * Vector3::new(0.0, y, 0.0)), r);
        ComIkTarget { com, left_sole: sole(stance.hip_y), right_sole: sole(-stance.hip_y), base_orientation: r }
    }

    /// Sample k of n of a sideways sway of ±3 cm with a forward shift of
    /// 0…3 cm at the stance's CoM height.
    fn sway(stance: &Stance, k: usize, n: usize) -> Point3<f64> {
        let s = k as f64 / n as f64;
        Point3::new(0.03 * s, 0.03 * (2.0 * PI * s).sin(), stance.com_z)
    }

    /// An independent FK of the returned q and base (fresh Data): CoM error
    /// \[m\], worst sole position \[m\] and angle \[rad\] error.
    fn check_result(model: &Model, target: &ComIkTarget, sol: &ComIkSolution, q: &[f64]) -> (f64, f64, f64) {
        let mut d = Data::new(model);
        let base = Isometry3::from_parts(Translation3::from(sol.base_position), target.base_orientation);
        forward_kinematics(model, &mut d, &base, q);
        let c = center_of_mass(model, &mut d);
        let (mut dp, mut dr) = (0.0_f64, 0.0_f64);
        for foot in model.feet() {
            let at = d.frame_placement(model, foot.sole_frame);
            let goal = target.sole(foot.side);
            dp = dp.max((at.translation.vector - goal.translation.vector).norm());
            dr = dr.max((at.rotation * goal.rotation.inverse()).angle());
        }
        ((c - target.com).norm(), dp, dr)
    }

    const SAMPLES: usize = 60;

    /// Newton reaches 1e-9 m (its tolerance) on every sample; an independent
    /// FK confirms the CoM to 1e-9 m and both soles to 1e-9 m / 1e-9 rad (the
    /// analytic leg IK is exact to round-off). Warm-started, every sample
    /// after the first takes at most 3 iterations (quadratic convergence
    /// from ≤ 3.2 mm away).
    #[test]
    fn newton_tracks_a_sway_and_forward_shift_on_both_presets() {
        for stance in &STANCES {
            let m = preset(stance.id).unwrap();
            let mut ik = ComIk::new(m).unwrap();
            let mut q = vec![0.0; m.nq()];
            let mut p = stance.start;
            let mut counts = Vec::new();
            for k in 0..=SAMPLES {
                let t = target(stance, sway(stance, k, SAMPLES), 0.0);
                let sol = ik.newton(m, &t, &NewtonConfig::default(), &p, &mut q, Cancel::never()).unwrap();
                assert!(sol.residual <= 1e-9, "{} sample {k}: {:e}", stance.id, sol.residual);
                let (dc, dp, dr) = check_result(m, &t, &sol, &q);
                assert!(dc <= 1e-9 && dp <= 1e-9 && dr <= 1e-9, "{} sample {k}: {dc:e} {dp:e} {dr:e}", stance.id);
                for side in Side::BOTH {
                    assert!(sol.leg(side).violations.is_empty(), "{} {k}: {:?}", stance.id, sol.leg(side));
                    let knee = q[ik.leg(side).joints()[3]];
                    assert!(knee.abs() > 0.2, "{} sample {k}: knee {knee} is nearly straight", stance.id);
                }
                counts.push(sol.iterations);
                p = sol.base_position;
            }
            let warm = counts[1..].iter().max().copied().unwrap_or(0);
            eprintln!(
                "{}: newton iterations first {} then max {warm}, total {}",
                stance.id,
                counts[0],
                counts.iter().sum::<usize>()
            );
            assert!(counts[0] <= 8 && warm <= 3, "{}: {counts:?}", stance.id);
        }
    }

    /// CCGD stops inside ε = 1 mm (its criterion; the independent FK agrees
    /// to 1e-12 m) with both soles on their targets to 1e-9.
    #[test]
    fn ccgd_tracks_the_same_trajectory_within_epsilon() {
        for stance in &STANCES {
            let m = preset(stance.id).unwrap();
            let mut ik = ComIk::new(m).unwrap();
            let cfg = CcgdConfig::default();
            let mut q = vec![0.0; m.nq()];
            let mut p = stance.start;
            let mut counts = Vec::new();
            let mut worst: f64 = 0.0;
            for k in 0..=SAMPLES {
                let t = target(stance, sway(stance, k, SAMPLES), 0.0);
                let sol = ik.ccgd(m, &t, &cfg, &p, &mut q, Cancel::never()).unwrap();
                assert!(sol.residual < cfg.tolerance, "{} sample {k}: {}", stance.id, sol.residual);
                let (dc, dp, dr) = check_result(m, &t, &sol, &q);
                assert!((dc - sol.residual).abs() < 1e-12 && dp <= 1e-9 && dr <= 1e-9, "{} {k}", stance.id);
                counts.push(sol.iterations);
                worst = worst.max(sol.residual);
                p = sol.base_position;
            }
            eprintln!(
                "{}: ccgd iterations first {} then max {}, total {}, worst residual {worst:.2e} m",
                stance.id,
                counts[0],
                counts[1..].iter().max().unwrap(),
                counts.iter().sum::<usize>()
            );
            // Samples are ≤ 3.2 mm apart: a few steps of ≈ k · 1 mm each.
            assert!(counts[1..].iter().all(|&n| n <= 10), "{}: {counts:?}", stance.id);
        }
    }

    /// From 5 cm off in x, y and −z (8.7 cm; up would overstretch the legs),
    /// CCGD needs about 0.087 m / 1 mm steps, Newton a handful: the counts
    /// are asserted loosely (they document the methods' behaviour, printed by
    /// the test).
    #[test]
    fn from_a_cold_start_ccgd_takes_about_distance_over_step_iterations_and_newton_a_few() {
        for stance in &STANCES {
            let m = preset(stance.id).unwrap();
            let mut ik = ComIk::new(m).unwrap();
            let mut q = vec![0.0; m.nq()];
            let t = target(stance, sway(stance, 0, 1), 0.0);
            let exact = ik
                .newton(m, &t, &NewtonConfig::default(), &stance.start, &mut q, Cancel::never())
                .unwrap()
                .base_position;
            let start = exact + Vector3::new(0.05, 0.05, -0.05);
            let ccgd = ik.ccgd(m, &t, &CcgdConfig::default(), &start, &mut q, Cancel::never()).unwrap();
            let newton = ik.newton(m, &t, &NewtonConfig::default(), &start, &mut q, Cancel::never()).unwrap();
            eprintln!(
                "{}: cold start 8.7 cm: ccgd {} iterations (residual {:.2e} m, base {:.2e} m from the exact one), newton {} (residual {:.1e} m)",
                stance.id,
                ccgd.iterations,
                ccgd.residual,
                (ccgd.base_position - exact).norm(),
                newton.iterations,
                newton.residual
            );
            assert!((60..400).contains(&ccgd.iterations) && newton.iterations <= 6, "{ccgd:?} {newton:?}");
            // Newton's solution is unique here: back to the same base (1e-9 m
            // of CoM through J_eff⁻¹ ≈ 2 is well inside 1e-8 m).
            assert!((newton.base_position - exact).norm() < 1e-8);
        }
    }

    /// With ε = a/100 the fixed-length step cannot get close enough: CCGD
    /// circles the target until the cap and reports its best residual, which
    /// is above ε and below a (module doc).
    #[test]
    fn ccgd_cannot_resolve_the_com_below_its_step() {
        for stance in &STANCES {
            let m = preset(stance.id).unwrap();
            let mut ik = ComIk::new(m).unwrap();
            let mut q = vec![0.0; m.nq()];
            let t = target(stance, sway(stance, 7, SAMPLES), 0.0);
            let cfg = CcgdConfig { step: 1e-3, tolerance: 1e-5, max_iterations: 500 };
            match ik.ccgd(m, &t, &cfg, &stance.start, &mut q, Cancel::never()) {
                Err(ComIkError::NotConverged { method: ComIkMethod::Ccgd, iterations, best_residual, .. }) => {
                    eprintln!("{}: ccgd with ε = 1e-5, a = 1e-3: best residual {best_residual:.2e} m", stance.id);
                    assert_eq!(iterations, 500);
                    assert!(best_residual > 1e-5 && best_residual < 1e-3, "{best_residual}");
                }
                other => panic!("{}: {other:?}", stance.id),
            }
        }
    }

    /// Table 2 replayed hip by hip on the ITU Biped (zero yaw, so line 12's
    /// world-axis offset is right): move the fixed leg's hip by a·Ĝ, put the
    /// moving leg's hip at `hip_fixed − (−1)^moving 2 [0 y₀ 0]`, solve, swap
    /// the indices. Same iteration count, and the final pelvis equals `ccgd`'s
    /// to 1e-12 m (round-off of a different summation order, ≈ 1e-16 m per
    /// step): the swap changes nothing.
    #[test]
    fn table_2_literally_gives_the_same_iterates() {
        let stance = &STANCES[1];
        let m = preset(stance.id).unwrap();
        let mut ik = ComIk::new(m).unwrap();
        let t = target(stance, sway(stance, 10, SAMPLES), 0.0);
        let cfg = CcgdConfig::default();
        let mut q = vec![0.0; m.nq()];
        let ours = ik.ccgd(m, &t, &cfg, &stance.start, &mut q, Cancel::never()).unwrap();
        // Literal Table 2 (index 1 = left, 2 = right; hips in the world).
        let hip_offset = |side: Side| ik.leg(side).analytic().unwrap().hip;
        let y0 = hip_offset(Side::Left).y;
        let (mut fixed, mut moving) = (1_i32, 2_i32);
        let mut hips = [stance.start + hip_offset(Side::Left), stance.start + hip_offset(Side::Right)];
        let mut d = Data::new(m);
        let legs = [LegIk::new(m, Side::Left).unwrap(), LegIk::new(m, Side::Right).unwrap()];
        let com_at = |hips: &[Vector3<f64>; 2], q: &mut [f64], d: &mut Data| {
            // The pelvis follows the left hip (line 12 keeps the other hip rigidly placed).
            let base = Isometry3::from(Translation3::from(hips[0] - hip_offset(Side::Left)));
            for leg in &legs {
                leg.solve(m, &base, t.sole(leg.side()), q).unwrap();
            }
            forward_kinematics(m, d, &base, q);
            center_of_mass(m, d)
        };
        let mut g = com_at(&hips, &mut q, &mut d);
        let mut iterations = 0;
        while (t.com - g).norm() >= cfg.tolerance {
            assert!(iterations < cfg.max_iterations);
            let error = t.com - g;
            let (f, mv) = ((fixed - 1) as usize, (moving - 1) as usize);
            hips[f] += error * (cfg.step / error.norm());
            hips[mv] = hips[f] - Vector3::new(0.0, 2.0 * y0, 0.0) * f64::from((-1_i32).pow(moving as u32));
            g = com_at(&hips, &mut q, &mut d);
            (fixed, moving) = (moving, fixed);
            iterations += 1;
        }
        let literal = hips[0] - hip_offset(Side::Left);
        eprintln!(
            "Table 2 literal: {iterations} iterations, ours {}; pelvis differs by {:.1e} m",
            ours.iterations,
            (literal - ours.base_position).norm()
        );
        assert_eq!(iterations, ours.iterations);
        assert!((literal - ours.base_position).norm() < 1e-12, "{literal} vs {}", ours.base_position);
    }

    /// `J_eff` against central differences of c(p) through both legs' IK
    /// (h = 1e-5 m: truncation ≈ h² |c‴| ≈ 1e-10, round-off ≈ 1e-16 / h ≈
    /// 1e-11; 1e-7 leaves margin and still catches a wrong term, which is
    /// O(0.1)), at a swayed, yawed stance on both presets.
    #[test]
    fn effective_jacobian_matches_finite_differences_through_the_ik() {
        for stance in &STANCES {
            let m = preset(stance.id).unwrap();
            let mut ik = ComIk::new(m).unwrap();
            let mut q = vec![0.0; m.nq()];
            let t = target(stance, sway(stance, 13, SAMPLES), 0.4);
            let start = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.4) * stance.start;
            let p = ik.newton(m, &t, &NewtonConfig::default(), &start, &mut q, Cancel::never()).unwrap().base_position;
            let j = ik.effective_jacobian(m, &t, &p, &mut q).unwrap();
            let h = 1e-5;
            let mut fd = Matrix3::zeros();
            for i in 0..3 {
                let dp = Vector3::ith(i, h);
                let plus = ik.evaluate(m, &t, &(p + dp), &mut q).unwrap().com;
                let minus = ik.evaluate(m, &t, &(p - dp), &mut q).unwrap().com;
                fd.set_column(i, &((plus - minus) / (2.0 * h)));
            }
            eprintln!("{}: J_eff = {j:.4}", stance.id);
            assert!((j - fd).abs().max() < 1e-7, "{}: {j} vs {fd}", stance.id);
        }
    }

    /// Straight knees: the leg cannot lengthen, its Jacobian is singular —
    /// a typed error, never NaN.
    #[test]
    fn straight_knees_are_a_singular_error_not_nan() {
        let m = preset("itu-biped").unwrap();
        let mut ik = ComIk::new(m).unwrap();
        let mut q = vec![0.0; m.nq()];
        let stance = &STANCES[1];
        let t = target(stance, Point3::new(0.0, 0.0, 0.47), 0.0);
        // Base at the straight-legged height: hip 0.05 m below it, then
        // thigh + shank + ankle-to-sole = 0.87 m (the preset's lengths).
        let leg = ik.leg(Side::Left).analytic().unwrap();
        let height = -leg.hip.z + leg.thigh + leg.shank + leg.ankle_in_sole.translation.z;
        let straight = Vector3::new(0.0, 0.0, height);
        match ik.effective_jacobian(m, &t, &straight, &mut q) {
            Err(ComIkError::Singular { matrix: SingularMatrix::Leg(Side::Left), residual, .. }) => {
                assert!(residual.is_finite());
            }
            other => panic!("{other:?}"),
        }
        match ik.newton(m, &t, &NewtonConfig::default(), &straight, &mut q, Cancel::never()) {
            Err(ComIkError::Singular { .. }) => {}
            other => panic!("{other:?}"),
        }
    }

    /// Şanlıtürk & Kocabaş 2024's CoG height 0.45 m on the ITU Biped preset: reached with
    /// bent knees and the hips near the paper's 0.826 m (the preset's walking
    /// posture, hips at 0.826 m with the ankles under them, has its CoG at
    /// 0.45 m ± 1 mm and knees at 2 acos(0.756 / 0.84) = 0.902 rad; centring
    /// the CoG over the feet shifts the pelvis a little, hence ± 1.5 cm and
    /// ± 0.1 rad). Above the straight-legged CoG (0.4916 m) both methods
    /// fail with typed errors and finite numbers.
    #[test]
    fn sanliturk2024_cog_height_is_reached_with_bent_knees() {
        let m = preset("itu-biped").unwrap();
        let stance = &STANCES[1];
        let mut ik = ComIk::new(m).unwrap();
        let mut q = vec![0.0; m.nq()];
        let t = target(stance, Point3::new(0.0, 0.0, 0.45), 0.0);
        let sol = ik.newton(m, &t, &NewtonConfig::default(), &stance.start, &mut q, Cancel::never()).unwrap();
        let knee = q[ik.leg(Side::Left).joints()[3]];
        let hip = sol.base_position.z + ik.leg(Side::Left).analytic().unwrap().hip.z;
        eprintln!("itu CoG 0.45 m: hips at {hip:.4} m, knee {knee:.4} rad after {} iterations", sol.iterations);
        assert!(sol.residual < 1e-9 && (hip - 0.826).abs() < 0.015 && (knee - 0.902).abs() < 0.1, "{hip} {knee}");
        let t = target(stance, Point3::new(0.0, 0.0, 0.50), 0.0);
        let newton = ik.newton(m, &t, &NewtonConfig::default(), &stance.start, &mut q, Cancel::never());
        let ccgd = ik.ccgd(m, &t, &CcgdConfig::default(), &stance.start, &mut q, Cancel::never());
        eprintln!("itu CoG 0.50 m: newton {newton:?}\nccgd {ccgd:?}");
        for r in [newton, ccgd] {
            match r {
                Err(ComIkError::NotConverged { best_residual, .. }) => assert!(best_residual.is_finite()),
                Err(ComIkError::Leg { error: LegIkError::Unreachable { distance, max, .. }, .. }) => {
                    assert!(distance > max)
                }
                Err(ComIkError::Singular { residual, .. }) => assert!(residual.is_finite()),
                other => panic!("{other:?}"),
            }
        }
    }

    /// A yawed stance (the gait's case): both methods meet their tolerances
    /// and the soles their targets to 1e-9 (as above).
    #[test]
    fn a_yawed_base_and_feet_are_solved_alike() {
        for stance in &STANCES {
            let m = preset(stance.id).unwrap();
            let mut ik = ComIk::new(m).unwrap();
            let mut q = vec![0.0; m.nq()];
            let yaw = 0.7;
            let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
            let t = target(stance, r * sway(stance, 20, SAMPLES), yaw);
            let start = r * stance.start;
            let newton = ik.newton(m, &t, &NewtonConfig::default(), &start, &mut q, Cancel::never()).unwrap();
            let (dc, dp, dr) = check_result(m, &t, &newton, &q);
            assert!(dc <= 1e-9 && dp <= 1e-9 && dr <= 1e-9, "{}: {dc:e} {dp:e} {dr:e}", stance.id);
            let ccgd = ik.ccgd(m, &t, &CcgdConfig::default(), &start, &mut q, Cancel::never()).unwrap();
            let (dc, dp, dr) = check_result(m, &t, &ccgd, &q);
            assert!(dc < 1e-3 && dp <= 1e-9 && dr <= 1e-9, "{}: {dc:e} {dp:e} {dr:e}", stance.id);
        }
    }

    #[test]
    fn non_finite_inputs_are_errors() {
        let m = preset("forrest").unwrap();
        let mut ik = ComIk::new(m).unwrap();
        let mut q = vec![0.0; m.nq()];
        let stance = &STANCES[0];
        let mut t = target(stance, Point3::new(0.0, 0.0, f64::NAN), 0.0);
        let r = ik.newton(m, &t, &NewtonConfig::default(), &stance.start, &mut q, Cancel::never());
        assert!(matches!(r, Err(ComIkError::InvalidInput(_))), "{r:?}");
        t.com.z = 0.75;
        let r = ik.ccgd(m, &t, &CcgdConfig::default(), &Vector3::new(0.0, f64::INFINITY, 0.0), &mut q, Cancel::never());
        assert!(matches!(r, Err(ComIkError::InvalidInput(_))), "{r:?}");
        let r = ik.ccgd(m, &t, &CcgdConfig { step: 0.0, ..Default::default() }, &stance.start, &mut q, Cancel::never());
        assert!(matches!(r, Err(ComIkError::InvalidInput(_))), "{r:?}");
    }

    /// The stack solver against nalgebra's LU on a fixed, well-conditioned
    /// 6 × 6 system (agreement to 1e-12: both are backward stable and the
    /// matrix is diagonally dominant), and a rank-deficient matrix → `None`.
    #[test]
    fn the_small_solver_agrees_with_lu_and_refuses_singular_matrices() {
        let a = Matrix6::from_fn(|i, j| if i == j { 4.0 } else { ((i * 6 + j) as f64 * 0.7).sin() });
        let b = nalgebra::Matrix6x3::from_fn(|i, j| (i as f64 - j as f64 * 0.5).cos());
        let ours = solve_checked(a.transpose().into(), b.transpose().into()).unwrap();
        let theirs = a.lu().solve(&b).unwrap();
        for i in 0..6 {
            for j in 0..3 {
                assert!((ours[i][j] - theirs[(i, j)]).abs() < 1e-12, "{i} {j}");
            }
        }
        let mut singular = a;
        let row = singular.row(0) * 2.0;
        singular.set_row(3, &row);
        assert!(solve_checked(singular.transpose().into(), b.transpose().into()).is_none());
    }

    /// Legs without the analytic structure go through DLS inside both
    /// methods; the arm joint (on no leg) keeps the caller's value exactly.
    /// Tolerances as for the presets: Newton 1e-9 m (the DLS soles are exact
    /// to 1e-10, their tolerance, which moves the CoM by far less), CCGD ε.
    #[test]
    fn both_methods_work_with_dls_legs_and_keep_other_joints() {
        let m = crate::kinematics::leg_ik::tests::offset_hip_biped();
        let mut ik = ComIk::new(&m).unwrap();
        assert!(ik.leg(Side::Left).analytic().is_none());
        let arm = m.joint_index("arm_pitch").unwrap();
        let mut q = vec![0.0; m.nq()];
        q[arm] = 0.3;
        // Start from bent knees so that DLS stays on the forward-knee branch.
        for side in Side::BOTH {
            for (&j, v) in ik.leg(side).joints().iter().zip([0.0, 0.0, -0.4, 0.8, -0.4, 0.0]) {
                q[j] = v;
            }
        }
        // Straight-legged the CoM is ≈ 0.51 m above the soles (base 0.70 m up): 0.47 m bends the knees.
        let stance = Stance { id: "offset-hip", hip_y: 0.11, com_z: 0.47, start: Vector3::new(0.0, 0.0, 0.66) };
        let mut p = stance.start;
        for k in 0..=20 {
            let t = target(&stance, sway(&stance, k, 20), 0.0);
            let newton = ik.newton(&m, &t, &NewtonConfig::default(), &p, &mut q, Cancel::never()).unwrap();
            let (dc, dp, dr) = check_result(&m, &t, &newton, &q);
            assert!(newton.residual < 1e-9 && dc < 1e-9 && dp < 1e-9 && dr < 1e-9, "{k}: {dc:e} {dp:e} {dr:e}");
            assert!(matches!(newton.left.method, crate::kinematics::leg_ik::LegIkMethod::Dls { .. }));
            let ccgd = ik.ccgd(&m, &t, &CcgdConfig::default(), &p, &mut q, Cancel::never()).unwrap();
            let (dc, dp, dr) = check_result(&m, &t, &ccgd, &q);
            assert!(dc < 1e-3 && dp < 1e-9 && dr < 1e-9, "{k}: {dc:e} {dp:e} {dr:e}");
            assert_eq!(q[arm], 0.3);
            p = newton.base_position;
        }
    }

    /// Both methods poll their token inside the iteration loop: a set token
    /// stops a solve that has iterations to do with `Cancelled`, one that
    /// is already converged still returns its solution, and a fresh token
    /// gives the same solution as none.
    #[test]
    fn a_set_token_stops_both_methods_inside_their_loops() {
        let stance = &STANCES[0];
        let m = preset(stance.id).unwrap();
        let mut ik = ComIk::new(m).unwrap();
        let mut q = vec![0.0; m.nq()];
        let t = target(stance, sway(stance, 3, SAMPLES), 0.0);
        let set = Cancel::new();
        set.cancel();
        let cfg = CcgdConfig::default();
        assert_eq!(ik.ccgd(m, &t, &cfg, &stance.start, &mut q, &set), Err(ComIkError::Cancelled));
        assert_eq!(ik.newton(m, &t, &NewtonConfig::default(), &stance.start, &mut q, &set), Err(ComIkError::Cancelled));
        let solved = ik.newton(m, &t, &NewtonConfig::default(), &stance.start, &mut q, Cancel::never()).unwrap();
        let q_solved = q.clone();
        let again = ik.newton(m, &t, &NewtonConfig::default(), &solved.base_position, &mut q, &set).unwrap();
        assert_eq!(again.iterations, 0);
        let fresh = ik.newton(m, &t, &NewtonConfig::default(), &stance.start, &mut q, &Cancel::new()).unwrap();
        assert_eq!((fresh, &q), (solved, &q_solved));
    }
}
