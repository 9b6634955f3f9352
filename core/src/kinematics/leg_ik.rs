//! Inverse kinematics of one leg: the joint angles that put a sole frame on
//! a target pose, for a given base pose.
//!
//! # Analytic solution (Şanlıtürk & Kocabaş 2024, section 2.2, eqs 5–10)
//!
//! [`LegIk::new`] runs forward kinematics of the leg at q = 0 (base at the
//! origin) and recognises the structure of Şanlıtürk & Kocabaş 2024's ITU Biped (and of
//! FORREST): six revolute joints whose axes, in the base frame, are
//! `s₀ z, s₁ x, s₂ y, s₃ y, s₄ y, s₅ x` (hip yaw, hip roll, hip pitch, knee,
//! ankle pitch, ankle roll) with signs `s_k = ±1`; the three hip axes meet in
//! one point **h** and the two ankle axes in one point **a**; the knee axis
//! crosses the segment from h straight down to a (thigh and shank straight and
//! parallel, hanging along −z). Tolerance: [`STRUCTURE_TOLERANCE`]. The joints'
//! own frames may be oriented in any way (FORREST's have x down); only the
//! axis lines matter. In canonical angles `φ_k = s_k q_k` the sole pose in the
//! base frame is then (product of exponentials with the zero pose `T₀`)
//!
//! `T(φ) = Tr(h) Rz(φ₀) Rx(φ₁) Ry(φ₂) Tr(−L₁ z) Ry(φ₃) Tr(−L₂ z) Ry(φ₄) Rx(φ₅) E⁻¹`,
//!
//! with `L₁ = |h − k|`, `L₂ = |k − a|` (k the knee point) and
//! `E = T₀⁻¹ Tr(a)` the ankle frame (origin at the ankle point, axes of the
//! base at q = 0) in the sole frame. Given the sole target in the base frame
//! `T*`, the ankle frame is `W = T* E` and the hip seen from the ankle,
//! in the ankle frame, is `r = R_Wᵀ (h − p_W)` with `D = |r|` (cf. Şanlıtürk & Kocabaş 2024:
//! "the transformation matrix from the ankle to the hip"):
//!
//! - **knee** (eq 5, *garbled in the text*, re-derived here from the law of
//!   cosines `D² = L₁² + L₂² + 2 L₁ L₂ cos φ₃`): in the cancellation-free
//!   half-angle form `φ₃ = ±2 atan2(√((L₁+L₂)² − D²), √(D² − (L₁−L₂)²))`,
//!   `+` for [`KneeBranch::Forward`];
//! - **ankle roll** (eq 7): `φ₅ = atan2(r_y, r_z)`;
//! - **ankle pitch** (eq 6): `φ₄ = atan2(−L₁ sin φ₃, L₁ cos φ₃ + L₂) −
//!   atan2(r_x, r_y sin φ₅ + r_z cos φ₅)`;
//! - **hip** (eqs 8–10): `R_hip = Rz(φ₀) Rx(φ₁) Ry(φ₂) = R_W Rx(−φ₅) Ry(−φ₃ − φ₄)`,
//!   whose z-x-y angles are `φ₁ = atan2(R₂₁, √(R₀₁² + R₁₁²))` (the branch
//!   |φ₁| ≤ π/2), `φ₀ = atan2(−R₀₁, R₁₁)`, `φ₂ = atan2(−R₂₀, R₂₂)`.
//!
//! The code evaluates these with the sines and cosines read off the geometry
//! (`cos φ₃`, `sin φ₃` from the two factors of the law of cosines, `φ₄` as one
//! atan2 of the difference of the two angles), so each joint angle costs one
//! atan2 and no sin/cos. Şanlıtürk & Kocabaş 2024 numbers the joints θ1…θ6 in eqs 5–10 for
//! Table 1's θ0…θ5 (its θ4 is the knee) and writes one-argument arctangents
//! and a `−√` in eq 8, which fix a quadrant each; the atan2 forms above pick
//! the same branches (hip roll within ±π/2, hip above the ankle in the ankle
//! frame) without losing the quadrant. Units: metres and radians.
//!
//! The knee branch: [`KneeBranch::Forward`] (the default) bends the knee
//! forward like a human's, `φ₃ ≥ 0`, which is a **negative** knee angle on
//! FORREST (axis −y) and a positive one on the ITU Biped (axis +y).
//! Targets with `D > L₁ + L₂` or `D < |L₁ − L₂|` are [`LegIkError::Unreachable`];
//! only an overshoot within [`REACH_CLAMP`] (relative) is clamped. Joint
//! limits are not enforced: violations are reported in
//! [`LegIkSolution::violations`].
//!
//! # Damped least squares (any other leg)
//!
//! Legs without that structure (offset hip axes, a leg that is not 6 joints)
//! are solved by damped least squares on the leg's joints, started from the
//! joint values the caller passes in:
//! `Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e`, with `J` the 6 × n sole-frame Jacobian of the
//! leg joints (world-aligned, [`crate::kinematics::frame_jacobian_to`]) and
//! `e = [p* − p; log(R* Rᵀ)]` (position error \[m\], orientation error as a
//! rotation vector \[rad\], world frame). Parameters in [`DlsConfig`]
//! (λ = 1e-3, tolerance 1e-10 m and 1e-10 rad, at most 100 iterations, each
//! error part clipped to 0.1 m or rad per iteration); when it does not
//! converge the error reports the residual reached.

use crate::kinematics::joint_motion;
use crate::model::{JointKind, Model, Side};
use nalgebra::{Isometry3, Matrix3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};
use std::fmt;

/// Tolerance of the structure detection at q = 0 \[m, and rad for the axis
/// directions\]: far above the round-off of a model built from exact
/// rotations (1e-16), far below any real mechanical offset (≥ 1e-4 m).
pub const STRUCTURE_TOLERANCE: f64 = 1e-9;

/// Largest relative overshoot of the hip–ankle distance beyond its limits
/// that is clamped rather than reported as unreachable: round-off of a target
/// computed from a straight-legged pose, not a real request.
pub const REACH_CLAMP: f64 = 1e-12;

/// Which of the two knee solutions to return.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KneeBranch {
    /// The knee bends forward (human-like): canonical knee angle ≥ 0.
    #[default]
    Forward,
    /// The knee bends backward (bird-like): canonical knee angle ≤ 0.
    Backward,
}

/// Parameters of the damped-least-squares fallback, with units and reasons.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DlsConfig {
    /// Damping λ \[m or rad\]: keeps the step bounded near singularities;
    /// at 1e-3 it slows the convergence by λ²/(σ² + λ²) ≈ 1e-4 for a leg
    /// singular value σ ≈ 0.1 — still a few iterations to 1e-10.
    pub damping: f64,
    /// Convergence tolerance on the position \[m\] and on the orientation
    /// \[rad\] error, each: 1e-10.
    pub tolerance: f64,
    /// Iteration cap: 100 (a converging solve needs about 5–20).
    pub max_iterations: usize,
    /// Largest position \[m\] and orientation \[rad\] error used in one step,
    /// each: 0.1 (larger errors are scaled down, so a far start approaches
    /// along a straight line instead of jumping).
    pub max_step: f64,
}

impl Default for DlsConfig {
    fn default() -> Self {
        DlsConfig { damping: 1e-3, tolerance: 1e-10, max_iterations: 100, max_step: 0.1 }
    }
}

/// How a [`LegIk`] solves.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegIkConfig {
    /// Knee branch of the analytic solution (the DLS keeps the branch of its
    /// start).
    pub knee: KneeBranch,
    /// Parameters of the damped-least-squares fallback.
    pub dls: DlsConfig,
}

/// The recognised analytic leg (see the module doc): everything the closed
/// form needs, read from forward kinematics at q = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyticLeg {
    /// `s_k`: the leg's joint axes at q = 0 are `s₀ z, s₁ x, s₂ y, s₃ y, s₄ y,
    /// s₅ x` in the base frame; canonical angle `φ_k = s_k q_k`.
    pub signs: [f64; 6],
    /// Thigh length L₁, hip point to knee axis \[m\].
    pub thigh: f64,
    /// Shank length L₂, knee axis to ankle point \[m\].
    pub shank: f64,
    /// Intersection of the hip axes, in the base frame \[m\].
    pub hip: Vector3<f64>,
    /// The ankle frame (origin at the intersection of the ankle axes, axes
    /// of the base frame at q = 0) in the sole frame; its translation is the
    /// ankle point in the sole frame \[m\].
    pub ankle_in_sole: Isometry3<f64>,
}

/// A joint outside its position limits in a returned solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitViolation {
    /// Index into [`Model::joints`].
    pub joint: usize,
    /// The solution's value \[rad | m\].
    pub value: f64,
    /// The joint's lower limit, if any \[rad | m\].
    pub lower: Option<f64>,
    /// The joint's upper limit, if any \[rad | m\].
    pub upper: Option<f64>,
}

/// Capacity of [`LimitViolations`]: every joint of a six-joint leg.
pub const MAX_REPORTED_VIOLATIONS: usize = 6;

/// The joints of a solution outside their limits, without allocating: the
/// first [`MAX_REPORTED_VIOLATIONS`] in leg order are kept, all are counted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitViolations {
    items: [LimitViolation; MAX_REPORTED_VIOLATIONS],
    kept: usize,
    total: usize,
}

impl Default for LimitViolations {
    fn default() -> Self {
        let none = LimitViolation { joint: 0, value: 0.0, lower: None, upper: None };
        LimitViolations { items: [none; MAX_REPORTED_VIOLATIONS], kept: 0, total: 0 }
    }
}

impl LimitViolations {
    /// No joint is outside its limits.
    pub fn is_empty(&self) -> bool {
        self.total == 0
    }

    /// How many joints are outside their limits (possibly more than are kept).
    pub fn len(&self) -> usize {
        self.total
    }

    /// The kept violations, in leg order.
    pub fn iter(&self) -> impl Iterator<Item = &LimitViolation> {
        self.items[..self.kept].iter()
    }

    fn push(&mut self, v: LimitViolation) {
        if self.kept < MAX_REPORTED_VIOLATIONS {
            self.items[self.kept] = v;
            self.kept += 1;
        }
        self.total += 1;
    }
}

/// Which method produced a solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LegIkMethod {
    /// The closed form (exact up to round-off).
    Analytic,
    /// Damped least squares.
    Dls {
        /// Iterations taken.
        iterations: usize,
        /// Remaining sole position error \[m\].
        position_error: f64,
        /// Remaining sole orientation error \[rad\].
        orientation_error: f64,
    },
}

/// A leg solution; the joint angles themselves are written into the
/// caller's `q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegIkSolution {
    /// How it was found.
    pub method: LegIkMethod,
    /// Joints of the solution outside their position limits.
    pub violations: LimitViolations,
}

/// Why a leg could not be solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LegIkError {
    /// The hip–ankle distance the target needs is outside what the leg can
    /// span.
    Unreachable {
        /// Which leg.
        side: Side,
        /// Hip point to ankle point distance the target needs \[m\].
        distance: f64,
        /// Shortest span, |L₁ − L₂| \[m\].
        min: f64,
        /// Longest span, L₁ + L₂ \[m\].
        max: f64,
    },
    /// Damped least squares did not reach the tolerance.
    NotConverged {
        /// Which leg.
        side: Side,
        /// Iterations taken.
        iterations: usize,
        /// Sole position error reached \[m\].
        position_error: f64,
        /// Sole orientation error reached \[rad\].
        orientation_error: f64,
    },
    /// The base pose, the target or a start value is not finite.
    NonFinite {
        /// Which leg.
        side: Side,
    },
}

impl fmt::Display for LegIkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            LegIkError::Unreachable { side, distance, min, max } => write!(
                f,
                "{} foot target unreachable: it needs {distance:.6} m between hip and ankle, the leg spans {min:.6}…{max:.6} m",
                side.name()
            ),
            LegIkError::NotConverged { side, iterations, position_error, orientation_error } => write!(
                f,
                "{} leg IK did not converge in {iterations} iterations: sole error {position_error:.3e} m, {orientation_error:.3e} rad",
                side.name()
            ),
            LegIkError::NonFinite { side } => {
                write!(f, "{} leg IK: the base pose, the target or a joint value is not finite", side.name())
            }
        }
    }
}

impl std::error::Error for LegIkError {}

/// Why a [`LegIk`] could not be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegIkSetupError {
    /// The model has no leg on that side.
    NoLeg(Side),
    /// The leg has no joints (the foot is on the base).
    EmptyLeg(Side),
}

impl fmt::Display for LegIkSetupError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LegIkSetupError::NoLeg(side) => write!(f, "the model has no {} leg", side.name()),
            LegIkSetupError::EmptyLeg(side) => {
                write!(f, "the {} foot is fixed to the base: its leg has no joints", side.name())
            }
        }
    }
}

impl std::error::Error for LegIkSetupError {}

/// Inverse kinematics of one leg, set up once per model and side: the
/// analytic solver when the leg has the structure of the module doc, damped
/// least squares otherwise. Holds no per-solve scratch; solving allocates
/// nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct LegIk {
    side: Side,
    joints: Vec<usize>,
    sole_frame: usize,
    analytic: Option<AnalyticLeg>,
    not_analytic: Option<&'static str>,
    config: LegIkConfig,
}

impl LegIk {
    /// Sets up the leg on `side` with the default [`LegIkConfig`].
    pub fn new(model: &Model, side: Side) -> Result<LegIk, LegIkSetupError> {
        LegIk::with_config(model, side, LegIkConfig::default())
    }

    /// Sets up the leg on `side` with `config`.
    pub fn with_config(model: &Model, side: Side, config: LegIkConfig) -> Result<LegIk, LegIkSetupError> {
        let mut ik = LegIk::dls(model, side, config)?;
        match detect(model, &ik.joints, ik.sole_frame) {
            Ok(leg) => {
                ik.analytic = Some(leg);
                ik.not_analytic = None;
            }
            Err(reason) => ik.not_analytic = Some(reason),
        }
        Ok(ik)
    }

    /// Sets up the leg on `side` for damped least squares even if it has the
    /// analytic structure (to compare the two).
    pub fn dls(model: &Model, side: Side, config: LegIkConfig) -> Result<LegIk, LegIkSetupError> {
        let leg = model.leg(side).ok_or(LegIkSetupError::NoLeg(side))?;
        let foot = model.foot(side).ok_or(LegIkSetupError::NoLeg(side))?;
        if leg.joints.is_empty() {
            return Err(LegIkSetupError::EmptyLeg(side));
        }
        Ok(LegIk {
            side,
            joints: leg.joints.clone(),
            sole_frame: foot.sole_frame,
            analytic: None,
            not_analytic: Some("damped least squares was requested"),
            config,
        })
    }

    /// Which leg.
    pub fn side(&self) -> Side {
        self.side
    }

    /// The leg's joint indices, hip first.
    pub fn joints(&self) -> &[usize] {
        &self.joints
    }

    /// Index into [`Model::frames`] of the sole frame.
    pub fn sole_frame(&self) -> usize {
        self.sole_frame
    }

    /// The recognised analytic structure, or `None` for a DLS leg.
    pub fn analytic(&self) -> Option<&AnalyticLeg> {
        self.analytic.as_ref()
    }

    /// Why the leg is solved by DLS (`None` when it is analytic).
    pub fn not_analytic_reason(&self) -> Option<&'static str> {
        self.not_analytic
    }

    /// The configuration.
    pub fn config(&self) -> &LegIkConfig {
        &self.config
    }

    /// Writes into `q` (length `model.nq()`, only this leg's entries are
    /// touched) the joint values that put the sole frame on `sole_target`
    /// (world) with the base at `base` (world). The DLS starts from the leg's
    /// values in `q`; the analytic solve ignores them.
    ///
    /// On an error the analytic solve leaves `q` unchanged; the DLS leaves its
    /// last iterate.
    ///
    /// # Panics
    /// If `q.len() != model.nq()` or `model` is not the model this was set up
    /// with (caller bugs).
    pub fn solve(
        &self,
        model: &Model,
        base: &Isometry3<f64>,
        sole_target: &Isometry3<f64>,
        q: &mut [f64],
    ) -> Result<LegIkSolution, LegIkError> {
        assert_eq!(q.len(), model.nq(), "q has {} entries, the model {} joints", q.len(), model.nq());
        if !is_finite(base) || !is_finite(sole_target) {
            return Err(LegIkError::NonFinite { side: self.side });
        }
        let method = match &self.analytic {
            Some(leg) => {
                let phi = leg.solve(self.side, &(base.inverse() * sole_target), self.config.knee)?;
                for ((&j, s), p) in self.joints.iter().zip(leg.signs).zip(phi) {
                    q[j] = s * p;
                }
                LegIkMethod::Analytic
            }
            None => self.solve_dls(model, base, sole_target, q)?,
        };
        Ok(LegIkSolution { method, violations: self.violations(model, q) })
    }

    /// The joints of this leg in `q` outside their position limits.
    pub fn violations(&self, model: &Model, q: &[f64]) -> LimitViolations {
        let mut out = LimitViolations::default();
        for &j in &self.joints {
            let limits = model.joints()[j].limits;
            let v = q[j];
            if limits.lower.is_some_and(|lo| v < lo) || limits.upper.is_some_and(|hi| v > hi) {
                out.push(LimitViolation { joint: j, value: v, lower: limits.lower, upper: limits.upper });
            }
        }
        out
    }

    /// The sole placement (world) for base `base` and the leg's values in
    /// `q`, by forward kinematics along the leg only; `visit(k, axis, origin)`
    /// sees each leg joint's world axis and a point on it, hip first.
    fn chain(
        &self,
        model: &Model,
        base: &Isometry3<f64>,
        q: &[f64],
        mut visit: impl FnMut(usize, &Vector3<f64>, &Vector3<f64>),
    ) -> Isometry3<f64> {
        let joints = model.joints();
        let mut t = *base;
        for (k, &j) in self.joints.iter().enumerate() {
            let joint = &joints[j];
            t *= joint.placement;
            visit(k, &(t.rotation * joint.axis.into_inner()), &t.translation.vector);
            t *= joint_motion(joint, q[j]);
        }
        t * model.frames()[self.sole_frame].placement
    }

    fn solve_dls(
        &self,
        model: &Model,
        base: &Isometry3<f64>,
        target: &Isometry3<f64>,
        q: &mut [f64],
    ) -> Result<LegIkMethod, LegIkError> {
        let cfg = &self.config.dls;
        if self.joints.iter().any(|&j| !q[j].is_finite()) {
            return Err(LegIkError::NonFinite { side: self.side });
        }
        let joints = model.joints();
        let column = |kind: JointKind, axis: &Vector3<f64>, origin: &Vector3<f64>, p: &Vector3<f64>| match kind {
            JointKind::Revolute => {
                let l = axis.cross(&(p - origin));
                Vector6::new(l.x, l.y, l.z, axis.x, axis.y, axis.z)
            }
            JointKind::Prismatic => Vector6::new(axis.x, axis.y, axis.z, 0.0, 0.0, 0.0),
        };
        let mut iterations = 0;
        loop {
            let sole = self.chain(model, base, q, |_, _, _| {});
            let ep = target.translation.vector - sole.translation.vector;
            let er = (target.rotation * sole.rotation.inverse()).scaled_axis();
            let (position_error, orientation_error) = (ep.norm(), er.norm());
            if !(position_error.is_finite() && orientation_error.is_finite()) {
                return Err(LegIkError::NonFinite { side: self.side });
            }
            if position_error < cfg.tolerance && orientation_error < cfg.tolerance {
                return Ok(LegIkMethod::Dls { iterations, position_error, orientation_error });
            }
            if iterations >= cfg.max_iterations {
                return Err(LegIkError::NotConverged {
                    side: self.side,
                    iterations,
                    position_error,
                    orientation_error,
                });
            }
            let clip = |e: Vector3<f64>, n: f64| if n > cfg.max_step { e * (cfg.max_step / n) } else { e };
            let (ep, er) = (clip(ep, position_error), clip(er, orientation_error));
            let e = Vector6::new(ep.x, ep.y, ep.z, er.x, er.y, er.z);
            let p = sole.translation.vector;
            let mut jjt = Matrix6::identity() * (cfg.damping * cfg.damping);
            self.chain(model, base, q, |k, axis, origin| {
                let c = column(joints[self.joints[k]].kind, axis, origin, &p);
                jjt += c * c.transpose();
            });
            let Some(y) = jjt.cholesky().map(|c| c.solve(&e)) else {
                // J Jᵀ + λ² I is positive definite for λ > 0; only a zero or
                // non-finite damping gets here.
                return Err(LegIkError::NotConverged {
                    side: self.side,
                    iterations,
                    position_error,
                    orientation_error,
                });
            };
            // Δq_k = J_kᵀ y, applied after J_k's placement used the old q_k.
            let mut t = *base;
            for &j in &self.joints {
                let joint = &joints[j];
                t *= joint.placement;
                let c = column(joint.kind, &(t.rotation * joint.axis.into_inner()), &t.translation.vector, &p);
                t *= joint_motion(joint, q[j]);
                q[j] += c.dot(&y);
            }
            iterations += 1;
        }
    }
}

impl AnalyticLeg {
    /// The canonical angles φ (module doc) putting the sole on `target`, the
    /// sole pose in the base frame.
    fn solve(&self, side: Side, target: &Isometry3<f64>, knee: KneeBranch) -> Result<[f64; 6], LegIkError> {
        let (l1, l2) = (self.thigh, self.shank);
        let w = target * self.ankle_in_sole;
        let r = w.rotation.inverse_transform_vector(&(self.hip - w.translation.vector));
        let d = r.norm();
        let (max, min) = (l1 + l2, (l1 - l2).abs());
        // (L₁+L₂)² − D² ∝ 1 − cos φ₃ and D² − (L₁−L₂)² ∝ 1 + cos φ₃, factored
        // so that a straight or folded knee loses no digits.
        let mut extension = (max - d) * (max + d);
        let mut fold = (d - min) * (d + min);
        let clamp = REACH_CLAMP * max;
        if extension < 0.0 && d - max <= clamp {
            extension = 0.0;
        }
        if fold < 0.0 && min - d <= clamp {
            fold = 0.0;
        }
        if extension < 0.0 || fold < 0.0 {
            return Err(LegIkError::Unreachable { side, distance: d, min, max });
        }
        let sign = match knee {
            KneeBranch::Forward => 1.0,
            KneeBranch::Backward => -1.0,
        };
        // The closed form below is written with sines and cosines taken
        // straight from the geometry, so that each joint angle costs one
        // atan2 and nothing else (no sin_cos of an angle just computed):
        // 1 ± cos φ₃ = fold / (2 L₁ L₂) or extension / (2 L₁ L₂), so
        // cos φ₃ = (fold − extension) / (4 L₁ L₂), sin φ₃ = ±√(fold · extension) / (2 L₁ L₂).
        let (s3, c3) = (sign * (extension * fold).sqrt() / (2.0 * l1 * l2), (fold - extension) / (4.0 * l1 * l2));
        let knee = s3.atan2(c3);
        // Ankle roll: r = Rx(−φ₅) v with v in the x–z plane, v_z = ρ ≥ 0.
        let rho = (r.y * r.y + r.z * r.z).sqrt();
        let ankle_roll = r.y.atan2(r.z);
        let (s5, c5) = if rho > 0.0 { (r.y / rho, r.z / rho) } else { (0.0, 1.0) };
        // Ankle pitch: φ₄ = atan2(−L₁ s₃, L₁ c₃ + L₂) − atan2(r_x, ρ), as one
        // atan2 of the difference; both vectors have length D, so the
        // difference's sine and cosine are the cross and dot products over D².
        let (x1, y1, x2, y2) = (l1 * c3 + l2, -l1 * s3, rho, r.x);
        let d2 = d * d;
        let (s4, c4) = if d2 > 0.0 { ((y1 * x2 - x1 * y2) / d2, (x1 * x2 + y1 * y2) / d2) } else { (0.0, 1.0) };
        let ankle_pitch = s4.atan2(c4);
        // Hip: R_hip = R_W Rx(−φ₅) Ry(−(φ₃ + φ₄)).
        let (s34, c34) = (s3 * c4 + c3 * s4, c3 * c4 - s3 * s4);
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, c5, s5, 0.0, -s5, c5);
        let ry = Matrix3::new(c34, 0.0, -s34, 0.0, 1.0, 0.0, s34, 0.0, c34);
        let m = w.rotation.to_rotation_matrix().into_inner() * (rx * ry);
        // √(a² + b²) rather than hypot: both are entries of a rotation, no
        // overflow is possible, and hypot is several times slower.
        let hip_roll = m[(2, 1)].atan2((m[(0, 1)] * m[(0, 1)] + m[(1, 1)] * m[(1, 1)]).sqrt());
        let hip_yaw = (-m[(0, 1)]).atan2(m[(1, 1)]);
        let hip_pitch = (-m[(2, 0)]).atan2(m[(2, 2)]);
        Ok([hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll])
    }
}

fn is_finite(t: &Isometry3<f64>) -> bool {
    t.translation.vector.iter().chain(t.rotation.coords.iter()).all(|v| v.is_finite())
}

/// Recognises the analytic structure from forward kinematics of the leg at
/// q = 0 with the base at the origin; the error says what is missing.
fn detect(model: &Model, leg: &[usize], sole_frame: usize) -> Result<AnalyticLeg, &'static str> {
    if leg.len() != 6 {
        return Err("the leg does not have exactly 6 joints");
    }
    let joints = model.joints();
    if leg.iter().any(|&j| joints[j].kind != JointKind::Revolute) {
        return Err("a leg joint is not revolute");
    }
    let expected = [Vector3::z(), Vector3::x(), Vector3::y(), Vector3::y(), Vector3::y(), Vector3::x()];
    let mut signs = [0.0; 6];
    let mut origins = [Vector3::zeros(); 6];
    let mut t = Isometry3::identity();
    for (k, &j) in leg.iter().enumerate() {
        t *= joints[j].placement;
        let axis = t.rotation * joints[j].axis.into_inner();
        let s = axis.dot(&expected[k]).signum();
        if (axis - expected[k] * s).norm() > STRUCTURE_TOLERANCE {
            return Err(
                "the leg's joint axes at q = 0 are not ±z, ±x, ±y, ±y, ±y, ±x (hip yaw, roll, pitch, knee, ankle pitch, roll)",
            );
        }
        signs[k] = s;
        origins[k] = t.translation.vector;
        // q = 0: the joint motion is the identity.
    }
    let sole0 = t * model.frames()[sole_frame].placement;
    let close = |a: f64, b: f64| (a - b).abs() <= STRUCTURE_TOLERANCE;
    let [o0, o1, o2, o3, o4, o5] = origins;
    // Lines: yaw {x = o0.x, y = o0.y}, roll {y = o1.y, z = o1.z}, pitch
    // {x = o2.x, z = o2.z}: they meet in one point iff these agree.
    if !(close(o0.x, o2.x) && close(o0.y, o1.y) && close(o1.z, o2.z)) {
        return Err("the three hip axes do not intersect in one point");
    }
    let hip = Vector3::new(o0.x, o0.y, o1.z);
    // Ankle pitch {x = o4.x, z = o4.z}, roll {y = o5.y, z = o5.z}.
    if !close(o4.z, o5.z) {
        return Err("the two ankle axes do not intersect");
    }
    let ankle = Vector3::new(o4.x, o5.y, o4.z);
    if !(close(ankle.x, hip.x) && close(ankle.y, hip.y) && close(o3.x, hip.x)) {
        return Err("at q = 0 the ankle is not straight below the hip, or the knee axis is off the hip–ankle line");
    }
    let (thigh, shank) = (hip.z - o3.z, o3.z - ankle.z);
    if thigh <= STRUCTURE_TOLERANCE || shank <= STRUCTURE_TOLERANCE {
        return Err("at q = 0 the knee axis is not between the hip and the ankle below it");
    }
    let ankle_in_sole = sole0.inverse() * Isometry3::from_parts(Translation3::from(ankle), UnitQuaternion::identity());
    Ok(AnalyticLeg { signs, thigh, shank, hip, ankle_in_sole })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::kinematics::forward_kinematics;
    use crate::model::presets::preset;
    use crate::model::{Data, FootSpec, JointLimits, JointSpec, LinkSpec, ModelBuilder};
    use nalgebra::{Matrix3, Point2};

    /// A fixed pseudo-random sequence in [−1, 1) (no RNG in core): a Weyl
    /// sequence with the golden ratio.
    fn weyl(seed: f64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = (state + 0.618_033_988_749_894_9) % 1.0;
            2.0 * state - 1.0
        }
    }

    /// Pose error between two placements: position \[m\] and angle \[rad\].
    fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
        ((a.translation.vector - b.translation.vector).norm(), (a.rotation * b.rotation.inverse()).angle())
    }

    /// A random configuration of both legs of a preset inside its joint
    /// limits, in canonical angles (hip yaw, roll, pitch, knee, ankle pitch,
    /// roll) within ranges where the closed form's branch is the only one:
    /// knee bent forward by 0.2…1.5 rad (away from the straight-knee
    /// singularity, where the angles are ill-conditioned though the pose is
    /// not), hip above the ankle in the ankle frame.
    fn random_leg_q(model: &Model, next: &mut impl FnMut() -> f64) -> Vec<f64> {
        const RANGES: [(f64, f64); 6] = [(-0.8, 0.8), (-0.5, 0.5), (-1.2, 0.5), (0.2, 1.5), (-0.5, 0.5), (-0.4, 0.4)];
        let mut q = vec![0.0; model.nq()];
        for side in Side::BOTH {
            let ik = LegIk::new(model, side).unwrap();
            let signs = ik.analytic().unwrap().signs;
            for ((&j, s), (lo, hi)) in ik.joints().iter().zip(signs).zip(RANGES) {
                q[j] = s * (lo + (hi - lo) * 0.5 * (next() + 1.0));
            }
        }
        q
    }

    #[test]
    fn both_presets_are_recognised_as_analytic_with_their_documented_geometry() {
        // Axes from the presets' module docs; lengths and offsets from their constants.
        let cases = [
            ("forrest", [1.0, -1.0, -1.0, -1.0, -1.0, 1.0], 0.405, 0.405, 0.12, 0.0, 0.105),
            ("itu-biped", [1.0; 6], 0.42, 0.42, 0.0325, -0.05, 0.07),
        ];
        for (id, signs, l1, l2, y, z, foot) in cases {
            let m = preset(id).unwrap();
            for side in Side::BOTH {
                let ik = LegIk::new(m, side).unwrap();
                let leg = ik.analytic().unwrap_or_else(|| panic!("{id} {side:?}: {:?}", ik.not_analytic_reason()));
                let y = if side == Side::Left { y } else { -y };
                assert_eq!(leg.signs, signs, "{id} {side:?}");
                // Tolerance: exact decimals through products of exact rotations.
                assert!((leg.thigh - l1).abs() < 1e-12 && (leg.shank - l2).abs() < 1e-12, "{id}: {leg:?}");
                assert!((leg.hip - Vector3::new(0.0, y, z)).norm() < 1e-12, "{id}: {}", leg.hip);
                // The ankle point is straight above the sole origin.
                let a = leg.ankle_in_sole.translation.vector;
                assert!((a - Vector3::new(0.0, 0.0, foot)).norm() < 1e-12, "{id}: {a}");
            }
        }
    }

    /// FK ∘ IK = identity, and IK ∘ FK = identity on the forward-knee branch
    /// inside the joint limits (where the solution is unique). 1e-9 m and
    /// 1e-9 rad: the closed form is exact, round-off is ≈ 1e-15; the angles
    /// are compared to 1e-8 rad since a knee near 0.2 rad amplifies round-off
    /// by 1/sin(0.2) at most.
    #[test]
    fn fk_of_the_analytic_solution_puts_the_soles_on_random_targets() {
        for id in ["forrest", "itu-biped"] {
            let m = preset(id).unwrap();
            let mut d = Data::new(m);
            let iks = Side::BOTH.map(|s| LegIk::new(m, s).unwrap());
            let mut next = weyl(0.3);
            for _ in 0..500 {
                let q = random_leg_q(m, &mut next);
                let base = Isometry3::from_parts(
                    Translation3::new(next(), next(), next()),
                    UnitQuaternion::from_euler_angles(0.3 * next(), 0.3 * next(), 3.0 * next()),
                );
                forward_kinematics(m, &mut d, &base, &q);
                let targets = m.feet().iter().map(|f| d.frame_placement(m, f.sole_frame)).collect::<Vec<_>>();
                let mut solved = vec![0.0; m.nq()];
                for (ik, target) in iks.iter().zip(&targets) {
                    let sol = ik.solve(m, &base, target, &mut solved).unwrap();
                    assert_eq!(sol.method, LegIkMethod::Analytic);
                    assert!(sol.violations.is_empty(), "{id}: {:?}", sol.violations);
                }
                forward_kinematics(m, &mut d, &base, &solved);
                for (foot, target) in m.feet().iter().zip(&targets) {
                    let (dp, dr) = pose_error(&d.frame_placement(m, foot.sole_frame), target);
                    assert!(dp < 1e-9 && dr < 1e-9, "{id} {:?}: {dp:e} m, {dr:e} rad", foot.side);
                }
                let dq = q.iter().zip(&solved).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                assert!(dq < 1e-8, "{id}: {q:?} vs {solved:?}");
            }
        }
    }

    #[test]
    fn the_knee_bends_forward_by_default_and_backward_on_request() {
        for (id, forward_sign) in [("forrest", -1.0), ("itu-biped", 1.0)] {
            let m = preset(id).unwrap();
            let mut d = Data::new(m);
            let base = Isometry3::translation(0.0, 0.0, 0.0);
            let mut q = vec![0.0; m.nq()];
            // Lower the sole 5 cm less than straight: the knee must bend.
            let foot = m.foot(Side::Left).unwrap();
            forward_kinematics(m, &mut d, &base, &q);
            let target = Isometry3::translation(0.0, 0.0, 0.05) * d.frame_placement(m, foot.sole_frame);
            let knee = m.joint_index("l_knee").unwrap();
            for (branch, sign) in [(KneeBranch::Forward, forward_sign), (KneeBranch::Backward, -forward_sign)] {
                let ik = LegIk::with_config(m, Side::Left, LegIkConfig { knee: branch, ..Default::default() }).unwrap();
                ik.solve(m, &base, &target, &mut q).unwrap();
                assert!(q[knee] * sign > 0.3, "{id} {branch:?}: knee {}", q[knee]);
                forward_kinematics(m, &mut d, &base, &q);
                let (dp, dr) = pose_error(&d.frame_placement(m, foot.sole_frame), &target);
                // Tolerance: as for the random targets.
                assert!(dp < 1e-9 && dr < 1e-9, "{id} {branch:?}: {dp:e}, {dr:e}");
            }
        }
    }

    #[test]
    fn an_unreachable_target_is_an_error_with_the_distance_and_the_limits() {
        let m = preset("itu-biped").unwrap();
        let ik = LegIk::new(m, Side::Left).unwrap();
        let leg = *ik.analytic().unwrap();
        let reach = leg.thigh + leg.shank; // 0.80 m on the preset
        let base = Isometry3::identity();
        let mut q = vec![0.0; m.nq()];
        // The straight leg's sole: the hip point, the straight leg below it,
        // then the ankle-to-sole offset (the sole frame has the base's axes).
        let straight = Isometry3::translation(0.0, 0.0, -reach)
            * Isometry3::translation(leg.hip.x, leg.hip.y, leg.hip.z)
            * leg.ankle_in_sole.inverse();
        // 1 mm further than the straight leg.
        let far = Isometry3::translation(0.0, 0.0, -0.001) * straight;
        match ik.solve(m, &base, &far, &mut q) {
            Err(LegIkError::Unreachable { side: Side::Left, distance, min, max }) => {
                // Tolerance: sums of exact decimals, round-off only.
                assert!((distance - (reach + 0.001)).abs() < 1e-12 && min.abs() < 1e-12 && (max - reach).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(q, vec![0.0; m.nq()], "q must be unchanged on an error");
        // Straight, and a round-off overshoot of 1e-13 relative, are solved
        // with a straight leg (angles ≈ √1e-13 ≈ 3e-7 rad at most).
        for overshoot in [0.0, 1e-13 * reach] {
            let t = Isometry3::translation(0.0, 0.0, -overshoot) * straight;
            ik.solve(m, &base, &t, &mut q).unwrap();
            assert!(q.iter().all(|v| v.abs() < 1e-6), "{q:?}");
        }
        // 1e-9 m beyond is not round-off: an error.
        let t = Isometry3::translation(0.0, 0.0, -1e-9) * straight;
        assert!(matches!(ik.solve(m, &base, &t, &mut q), Err(LegIkError::Unreachable { .. })));
        let nan = Isometry3::translation(f64::NAN, 0.0, 0.0);
        assert_eq!(ik.solve(m, &base, &nan, &mut q), Err(LegIkError::NonFinite { side: Side::Left }));
    }

    #[test]
    fn joint_limit_violations_are_reported_not_refused() {
        let m = preset("itu-biped").unwrap();
        let ik = LegIk::new(m, Side::Left).unwrap();
        let mut d = Data::new(m);
        let mut q = vec![0.0; m.nq()];
        let yaw = m.joint_index("l_hip_yaw").unwrap();
        let knee = m.joint_index("l_knee").unwrap();
        q[yaw] = 1.0; // limit ±0.8
        q[knee] = 0.6;
        forward_kinematics(m, &mut d, &Isometry3::identity(), &q);
        let target = d.frame_placement(m, m.foot(Side::Left).unwrap().sole_frame);
        let mut solved = vec![0.0; m.nq()];
        let sol = ik.solve(m, &Isometry3::identity(), &target, &mut solved).unwrap();
        assert_eq!(sol.violations.len(), 1);
        let v = sol.violations.iter().next().unwrap();
        // Tolerance: the closed form recovers the angle to round-off.
        assert_eq!((v.joint, v.lower, v.upper), (yaw, Some(-0.8), Some(0.8)));
        assert!((v.value - 1.0).abs() < 1e-12, "{v:?}");
    }

    /// A small biped whose hip roll axis is 3 cm outboard of the yaw axis
    /// (they do not intersect): not analytic. It also has an arm (a 1 kg
    /// link on a pitch joint on the base) that belongs to no leg.
    pub(crate) fn offset_hip_biped() -> Model {
        let mut b = ModelBuilder::new("offset-hip", "base");
        let inertia = Matrix3::identity() * 1e-3;
        b.link(LinkSpec { name: "base".into(), mass: 5.0, com: Vector3::new(0.0, 0.0, 0.05), inertia });
        b.link(LinkSpec { name: "arm".into(), mass: 1.0, com: Vector3::new(0.0, 0.0, -0.2), inertia });
        b.joint(JointSpec {
            name: "arm_pitch".into(),
            kind: JointKind::Revolute,
            parent: "base".into(),
            child: "arm".into(),
            placement: Isometry3::translation(0.0, 0.15, 0.1),
            axis: Vector3::y(),
            limits: JointLimits::default(),
        });
        for (side, y) in [(Side::Left, 1.0), (Side::Right, -1.0)] {
            let p = if side == Side::Left { "l_" } else { "r_" };
            let chain = [
                ("hip_yaw", Isometry3::translation(0.0, 0.08 * y, -0.03), Vector3::z()),
                ("hip_roll", Isometry3::translation(0.0, 0.03 * y, -0.04), Vector3::x()),
                ("hip_pitch", Isometry3::identity(), Vector3::y()),
                ("knee", Isometry3::translation(0.0, 0.0, -0.3), Vector3::y()),
                ("ankle_pitch", Isometry3::translation(0.0, 0.0, -0.28), Vector3::y()),
                ("ankle_roll", Isometry3::identity(), Vector3::x()),
            ];
            let mut parent = "base".to_string();
            for (name, placement, axis) in chain {
                let link = format!("{p}{name}_link");
                b.link(LinkSpec { name: link.clone(), mass: 0.5, com: Vector3::new(0.0, 0.0, -0.1), inertia });
                b.joint(JointSpec {
                    name: format!("{p}{name}"),
                    kind: JointKind::Revolute,
                    parent: std::mem::replace(&mut parent, link.clone()),
                    child: link,
                    placement,
                    axis,
                    limits: JointLimits::default(),
                });
            }
            b.foot(FootSpec {
                side,
                link: parent,
                frame: format!("{p}sole"),
                placement: Isometry3::translation(0.0, 0.0, -0.05),
                polygon: vec![
                    Point2::new(0.1, 0.04),
                    Point2::new(-0.05, 0.04),
                    Point2::new(-0.05, -0.04),
                    Point2::new(0.1, -0.04),
                ],
            });
        }
        b.build().unwrap()
    }

    /// DLS converges to 1e-10 (its tolerance), checked to 1e-9 m / 1e-9 rad
    /// by an independent FK of the whole model.
    #[test]
    fn dls_solves_a_leg_whose_hip_axes_do_not_intersect() {
        let m = offset_hip_biped();
        let mut d = Data::new(&m);
        let mut next = weyl(0.1);
        for side in Side::BOTH {
            let ik = LegIk::new(&m, side).unwrap();
            assert!(ik.analytic().is_none());
            assert_eq!(ik.not_analytic_reason(), Some("the three hip axes do not intersect in one point"));
            let mut worst_iterations = 0;
            for _ in 0..50 {
                // Targets from a bent-knee pose with every joint moved by up to ±0.3 rad.
                let bent = [0.0, 0.0, -0.4, 0.8, -0.4, 0.0];
                let mut q = vec![0.0; m.nq()];
                for (&j, b) in ik.joints().iter().zip(bent) {
                    q[j] = b + 0.3 * next();
                }
                let base = Isometry3::translation(0.1 * next(), 0.1 * next(), 0.7);
                forward_kinematics(&m, &mut d, &base, &q);
                let target = d.frame_placement(&m, m.foot(side).unwrap().sole_frame);
                // Start from the bent pose, not from the answer.
                let mut solved = vec![0.0; m.nq()];
                for (&j, b) in ik.joints().iter().zip(bent) {
                    solved[j] = b;
                }
                let sol = ik.solve(&m, &base, &target, &mut solved).unwrap();
                let LegIkMethod::Dls { iterations, position_error, orientation_error } = sol.method else {
                    panic!("{sol:?}")
                };
                assert!(position_error < 1e-10 && orientation_error < 1e-10);
                worst_iterations = worst_iterations.max(iterations);
                forward_kinematics(&m, &mut d, &base, &solved);
                let (dp, dr) = pose_error(&d.frame_placement(&m, m.foot(side).unwrap().sole_frame), &target);
                assert!(dp < 1e-9 && dr < 1e-9, "{side:?}: {dp:e} m, {dr:e} rad");
            }
            eprintln!("offset-hip {side:?}: DLS took at most {worst_iterations} iterations");
            assert!(worst_iterations <= 30, "{side:?}: {worst_iterations} iterations");
        }
    }

    /// From a nearby start DLS finds the analytic (forward-knee) solution:
    /// agreement to 1e-8 rad (DLS stops at a 1e-10 pose error; the leg
    /// Jacobian's smallest singular value, ≈ 0.05 here, turns that into
    /// ≤ 2e-9 rad).
    #[test]
    fn dls_and_the_closed_form_agree_on_both_presets() {
        for id in ["forrest", "itu-biped"] {
            let m = preset(id).unwrap();
            let mut d = Data::new(m);
            let mut next = weyl(0.7);
            for side in Side::BOTH {
                let analytic = LegIk::new(m, side).unwrap();
                let dls = LegIk::dls(m, side, LegIkConfig::default()).unwrap();
                for _ in 0..20 {
                    let q = random_leg_q(m, &mut next);
                    let base = Isometry3::translation(0.0, 0.0, 0.9);
                    forward_kinematics(m, &mut d, &base, &q);
                    let target = d.frame_placement(m, m.foot(side).unwrap().sole_frame);
                    let mut qa = vec![0.0; m.nq()];
                    analytic.solve(m, &base, &target, &mut qa).unwrap();
                    let mut qd: Vec<f64> = q.iter().map(|v| v + 0.1 * next()).collect();
                    let sol = dls.solve(m, &base, &target, &mut qd).unwrap();
                    assert!(matches!(sol.method, LegIkMethod::Dls { .. }));
                    for &j in analytic.joints() {
                        assert!((qa[j] - qd[j]).abs() < 1e-8, "{id} {side:?} joint {j}: {} vs {}", qa[j], qd[j]);
                    }
                }
            }
        }
    }

    #[test]
    fn dls_reports_the_residual_when_the_target_is_out_of_reach() {
        let m = offset_hip_biped();
        let ik = LegIk::new(&m, Side::Left).unwrap();
        let mut q = vec![0.0; m.nq()];
        let base = Isometry3::translation(0.0, 0.0, 0.7);
        // The leg spans at most 0.07 + 0.58 + 0.05 = 0.70 m below the base; ask for 1 m.
        let target = Isometry3::translation(0.0, 0.11, -0.3);
        match ik.solve(&m, &base, &target, &mut q) {
            Err(LegIkError::NotConverged { iterations, position_error, .. }) => {
                assert_eq!(iterations, 100);
                // At best the straight leg ends 0.30 m short (1.0 − 0.70).
                assert!(position_error > 0.29, "{position_error}");
            }
            other => panic!("{other:?}"),
        }
    }
}
