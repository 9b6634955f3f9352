//! Contact wrench distribution: the wrench the ground must supply
//! ([`crate::dynamics::rnea::required_ground_wrench`]) split over the feet in
//! contact, with each foot's centre of pressure (CoP).
//!
//! # Single support
//!
//! The stance foot carries the whole wrench: six equations, six unknowns,
//! no choice. With the required wrench `(f, n_O)` about the world origin and
//! the sole frame at `p` with orientation `R` (z out of the ground into the
//! foot), the foot's wrench about its sole origin is `n_p = n_O − p × f`, in
//! the sole frame `F = Rᵀ f`, `M = Rᵀ n_p`, and its CoP on the sole plane is
//! ```text
//! p_cop = (−M_y / F_z, M_x / F_z)          (sole frame; F_z > 0)
//! τ_z   = M_z − (p_x F_y − p_y F_x)        (free yaw moment about the CoP)
//! ```
//! (Sardain & Bessonnet 2004; on level ground at z = 0 this CoP is the
//! multibody ZMP of [`crate::stability::multibody_zmp`], test
//! `single_support_cop_is_the_multibody_zmp`). Whether the foot can supply it
//! is **reported, not enforced** ([`Realisability`]): the CoP inside the sole
//! polygon, the normal force at least [`ContactParams::min_normal_force`], the
//! tangential force inside the friction pyramid. A motion that fails is not
//! realisable as planned: the foot would tip or slip.
//!
//! # Double support: the QP of Zhu & Thomas 2023, eqs 54–56
//!
//! Zhu & Thomas (Robotics 2023, 12, 82, §6.2) distributes the
//! desired wrench over both feet by a quadratic program: per foot a force
//! `f`, a yaw moment `τ_z` and a CoP `p` (eq 54, the horizontal moments about
//! the CoP zero), minimising `(F_c^d − F_c^opt)ᵀ W (F_c^d − F_c^opt)` (eq 55)
//! with `F_c^opt` the feet's total wrench (eq 56), subject to a minimum
//! normal force, friction and each CoP inside its sole. The CoP makes eq 56
//! bilinear (`f × p`); as usual, the variables here are instead each foot's
//! force `F` and moment `M` about its sole origin, **in its sole frame**, with
//! the CoP constraints linear in them (`M_x = p_y F_z`, `M_y = −p_x F_z`): for
//! every sole edge with outward unit normal `a` and offset `b` (`a · p ≤ b`
//! inside),
//! ```text
//! a · (−M_y, M_x) ≤ b F_z                   (CoP inside the sole)
//! F_z ≥ f_min                               (unilateral, with a margin)
//! u_k · (F_x, F_y) ≤ μ cos(π/K) F_z,  u_k = (cos 2πk/K, sin 2πk/K), k < K
//!                                           (friction pyramid)
//! ```
//! The friction cone `|F_t| ≤ μ F_z` is linearised as a regular K-sided
//! pyramid **inscribed** in it (its edges on the cone, so it is conservative:
//! with the default K = 8 it covers cos(π/8) = 92.4 % of the cone's radius at
//! its narrowest). The yaw moment is free (a torsional friction limit would
//! need the pressure distribution; not modelled).
//!
//! The feet's total about the reference point `r` (the midpoint of the sole
//! origins; world axes) is linear: `f = Σ R_i F_i`,
//! `n_r = Σ (R_i M_i + (p_i − r) × R_i F_i)`. Everything is scaled: forces by
//! `F₀ = max(|f_req|, 1 N)` and moments by `F₀ ℓ` with ℓ =
//! [`ContactParams::moment_arm`] (0.1 m), so the variables are of order 1.
//!
//! The QP is solved in two stages, which keeps both properties eq 55 is
//! after — the required wrench exactly when the feet can supply it, and the
//! closest wrench when they cannot — without the usual trade-off of a single
//! weighted objective (a regulariser small enough not to bias the total
//! leaves the split between the feet ill-determined, one large enough to fix
//! the split biases the total):
//!
//! 1. **Exact**: minimise `|z|²` (the scaled forces and moments: the
//!    minimum-norm split, which shares the load and keeps each CoP near its
//!    sole origin) subject to `Σ = required` (six equalities) and the
//!    constraints above. This is eq 55 in the limit of an infinite weight `W`
//!    with the regulariser choosing among the exact splits. If it solves, the
//!    total is the required wrench to the solver's tolerance.
//! 2. **Closest** (only if 1 is infeasible): eq 55 itself, minimise
//!    `|W^½ (Σ − required)|² + ε |z|²` subject to the constraints, with
//!    `W = diag(w_f I₃, w_m I₃)` on the scaled error (defaults 100 and 1: a
//!    force error of 1 % of `F₀` weighs as much as a moment error of 10 % of
//!    `F₀ ℓ`, i.e. a 1 cm CoP error for ℓ = 0.1 m; so the closest wrench
//!    keeps the force — the CoM's acceleration — to about 2 % and gives up
//!    the moment: with equal weights it would rather inflate the normal
//!    force by half to fake the moment of a ZMP outside the polygon) and ε =
//!    [`ContactParams::regularisation`] (1e-8). If the residual exceeds
//!    [`ContactParams::feasibility_tolerance`] the required wrench is outside
//!    what the feet can supply (the ZMP outside the support polygon, a
//!    friction demand beyond μ, a pull): [`ContactError::Infeasible`], with the
//!    residual and the closest distribution.
//!
//! Solver: Clarabel (interior point), as in [`crate::gait::zmp_qp`]: no time
//! limit (results never depend on the clock), tolerance
//! [`ContactParams::tolerance`] (1e-9), iteration cap 200. The QP path
//! allocates (the solver is built per sample); single support does not.
//!
//! Units: N, N·m, m; world frame REP 103.

use crate::cancel::{Cancel, Cancelled};
use crate::dynamics::rnea::{ExternalWrench, SpatialWrench};
use crate::gait::zmp_qp::SolverReport;
use crate::model::{Data, Model, Side};
use crate::stability::friction::RUBBER_ON_DRY_CONCRETE;
use crate::stability::polygon::{is_strictly_convex_ccw, margin};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Point2, Point3, Vector2, Vector3};
use std::fmt;

/// Default minimum normal force per foot in contact \[N\]: 5 N (≈ 1.5 % of
/// FORREST's weight) keeps a foot that is meant to be on the ground loaded,
/// so its CoP is defined and it does not lift off in the model.
pub const DEFAULT_MIN_NORMAL_FORCE: f64 = 5.0;
/// Default friction coefficient: 0.8, rubber on dry concrete as Virgala et al. 2022
/// takes it ([`RUBBER_ON_DRY_CONCRETE`]).
pub const DEFAULT_FRICTION: f64 = RUBBER_ON_DRY_CONCRETE;
/// Default number of facets of the inscribed friction pyramid.
pub const DEFAULT_FRICTION_FACETS: usize = 8;
/// Default moment scale ℓ \[m\]: 0.1 m, about half a sole's length.
pub const DEFAULT_MOMENT_ARM: f64 = 0.1;
/// Default weight of the scaled force error in the closest-wrench stage
/// (module doc: the force is kept, the moment given up).
pub const DEFAULT_FORCE_WEIGHT: f64 = 100.0;
/// Default weight of the scaled moment error in the closest-wrench stage.
pub const DEFAULT_MOMENT_WEIGHT: f64 = 1.0;
/// Default regulariser of the closest-wrench stage (scaled units).
pub const DEFAULT_REGULARISATION: f64 = 1e-8;
/// Default largest scaled residual still counted as the required wrench
/// (stage 2): 1e-6 of `F₀` (0.3 mN on FORREST), well above the bias
/// `≈ ε |z|` of the regulariser and far below any physical demand.
pub const DEFAULT_FEASIBILITY_TOLERANCE: f64 = 1e-6;
/// Default solver tolerance (Clarabel's feasibility and gap tolerances, on
/// the scaled problem).
pub const DEFAULT_TOLERANCE: f64 = 1e-9;
/// Default interior-point iteration cap (Clarabel's default; these QPs take
/// 6–11 on Zhu & Thomas 2023's walk on FORREST).
pub const DEFAULT_MAX_ITERATIONS: u32 = 200;

/// Settings of the distribution (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactParams {
    /// Minimum normal force per foot \[N\] (≥ 0).
    pub min_normal_force: f64,
    /// Friction coefficient μ (> 0).
    pub friction: f64,
    /// Facets K of the inscribed friction pyramid (≥ 3).
    pub friction_facets: usize,
    /// Moment scale ℓ \[m\] (> 0).
    pub moment_arm: f64,
    /// Weight w_f of the scaled force error in stage 2 (> 0).
    pub force_weight: f64,
    /// Weight w_m of the scaled moment error in stage 2 (> 0).
    pub moment_weight: f64,
    /// Regulariser ε of stage 2 (> 0).
    pub regularisation: f64,
    /// Largest scaled residual of stage 2 still accepted (> 0).
    pub feasibility_tolerance: f64,
    /// Solver tolerance (in (0, 1e-5]).
    pub tolerance: f64,
    /// Iteration cap (≥ 1).
    pub max_iterations: u32,
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams {
            min_normal_force: DEFAULT_MIN_NORMAL_FORCE,
            friction: DEFAULT_FRICTION,
            friction_facets: DEFAULT_FRICTION_FACETS,
            moment_arm: DEFAULT_MOMENT_ARM,
            force_weight: DEFAULT_FORCE_WEIGHT,
            moment_weight: DEFAULT_MOMENT_WEIGHT,
            regularisation: DEFAULT_REGULARISATION,
            feasibility_tolerance: DEFAULT_FEASIBILITY_TOLERANCE,
            tolerance: DEFAULT_TOLERANCE,
            max_iterations: DEFAULT_MAX_ITERATIONS,
        }
    }
}

impl ContactParams {
    /// Every field in range, or the first that is not.
    pub fn check(&self) -> Result<(), ContactError> {
        let bad = |name, value, requirement| Err(ContactError::Parameter { name, value, requirement });
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !(self.min_normal_force.is_finite() && self.min_normal_force >= 0.0) {
            return bad("min_normal_force", self.min_normal_force, "finite and ≥ 0");
        }
        if !positive(self.friction) {
            return bad("friction", self.friction, "finite and > 0");
        }
        if self.friction_facets < 3 {
            return bad("friction_facets", self.friction_facets as f64, "≥ 3");
        }
        for (name, value) in [
            ("moment_arm", self.moment_arm),
            ("force_weight", self.force_weight),
            ("moment_weight", self.moment_weight),
            ("regularisation", self.regularisation),
            ("feasibility_tolerance", self.feasibility_tolerance),
        ] {
            if !positive(value) {
                return bad(name, value, "finite and > 0");
            }
        }
        if !(self.tolerance > 0.0 && self.tolerance <= 1e-5) {
            return bad("tolerance", self.tolerance, "in (0, 1e-5]");
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", 0.0, "≥ 1");
        }
        Ok(())
    }

    /// The inscribed pyramid's bound on `u_k · F_t` per unit normal force,
    /// `μ cos(π/K)`.
    fn pyramid_bound(&self) -> f64 {
        self.friction * (std::f64::consts::PI / self.friction_facets as f64).cos()
    }

    /// Facet direction `u_k`.
    fn facet(&self, k: usize) -> Vector2<f64> {
        let a = 2.0 * std::f64::consts::PI * k as f64 / self.friction_facets as f64;
        Vector2::new(a.cos(), a.sin())
    }
}

/// A foot in contact: its sole frame in the world and its outline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootContact<'a> {
    /// Which foot.
    pub side: Side,
    /// Index of its sole frame in [`Model::frames`].
    pub frame: usize,
    /// Sole frame in the world (origin on the sole, z into the foot).
    pub sole: Isometry3<f64>,
    /// Convex sole polygon in the sole frame, counter-clockwise \[m\].
    pub polygon: &'a [Point2<f64>],
}

impl<'a> FootContact<'a> {
    /// The foot on `side` of `model`, placed by the last forward kinematics
    /// in `data` (`None` if the model has no such foot).
    pub fn of(model: &'a Model, data: &Data, side: Side) -> Option<FootContact<'a>> {
        let foot = model.foot(side)?;
        Some(FootContact {
            side,
            frame: foot.sole_frame,
            sole: data.frame_placement(model, foot.sole_frame),
            polygon: &foot.polygon,
        })
    }
}

/// Which of a foot's (or a distribution's) contact conditions hold, each
/// checked on its constraint row (`a · (−M_y, M_x) − b F_z`, `f_min − F_z`,
/// `u_k · F_t − μ cos(π/K) F_z`) to round-off (1e-12 of the force scale) in
/// single support and to ten times the solver tolerance in a QP solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Realisability {
    /// The CoP is inside the sole polygon (and the normal force positive).
    pub cop_inside: bool,
    /// The normal force is at least [`ContactParams::min_normal_force`].
    pub normal_force: bool,
    /// The tangential force is inside the inscribed friction pyramid.
    pub friction: bool,
}

impl Realisability {
    /// All three hold.
    pub const ALL: Realisability = Realisability { cop_inside: true, normal_force: true, friction: true };

    /// True when the foot can supply its wrench.
    pub fn holds(&self) -> bool {
        self.cop_inside && self.normal_force && self.friction
    }

    fn and(self, other: Realisability) -> Realisability {
        Realisability {
            cop_inside: self.cop_inside && other.cop_inside,
            normal_force: self.normal_force && other.normal_force,
            friction: self.friction && other.friction,
        }
    }
}

/// One foot's share of the ground wrench.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootWrench {
    /// Which foot.
    pub side: Side,
    /// Its sole frame (index into [`Model::frames`]).
    pub frame: usize,
    /// Force of the ground on the foot (world) \[N\].
    pub force: Vector3<f64>,
    /// Moment of the ground on the foot about the sole origin (world axes)
    /// \[N·m\].
    pub moment: Vector3<f64>,
    /// The force in the sole frame \[N\].
    pub force_sole: Vector3<f64>,
    /// The moment about the sole origin in the sole frame \[N·m\].
    pub moment_sole: Vector3<f64>,
    /// Normal force `F_z` (sole frame) \[N\].
    pub normal_force: f64,
    /// CoP in the world \[m\] (`None` without a positive normal force).
    pub cop: Option<Point3<f64>>,
    /// CoP in the sole frame's x–y plane \[m\].
    pub cop_sole: Option<Point2<f64>>,
    /// Free yaw moment about the CoP along the sole normal \[N·m\].
    pub yaw_moment: Option<f64>,
    /// Signed distance of the CoP to the sole outline \[m\], positive inside.
    pub cop_margin: Option<f64>,
    /// Tangential over normal force `|F_t| / F_z` (compare with μ).
    pub friction_ratio: Option<f64>,
    /// Which contact conditions hold.
    pub realisability: Realisability,
}

impl FootWrench {
    /// As an external wrench on the robot for [`crate::dynamics::rnea_floating`].
    pub fn external(&self) -> ExternalWrench {
        ExternalWrench { frame: self.frame, force: self.force, moment: self.moment }
    }

    /// From the sole-frame force and moment, with the conditions checked to
    /// `slack` (scaled by the force scale `f0` and ℓ).
    fn new(
        contact: &FootContact,
        force_sole: Vector3<f64>,
        moment_sole: Vector3<f64>,
        params: &ContactParams,
        slack: f64,
        f0: f64,
    ) -> FootWrench {
        let rotation = &contact.sole.rotation;
        let fz = force_sole.z;
        let (mut cop, mut cop_sole, mut yaw, mut cop_margin, mut ratio) = (None, None, None, None, None);
        // The CoP constraint rows in moment space, a · (−M_y, M_x) ≤ b F_z.
        let edge_excess = sole_half_planes(contact.polygon)
            .map(|(a, b)| a.x * -moment_sole.y + a.y * moment_sole.x - b * fz)
            .fold(f64::NEG_INFINITY, f64::max);
        if fz > 0.0 {
            let p = Point2::new(-moment_sole.y / fz, moment_sole.x / fz);
            cop_sole = Some(p);
            cop = Some(contact.sole * Point3::new(p.x, p.y, 0.0));
            yaw = Some(moment_sole.z - (p.x * force_sole.y - p.y * force_sole.x));
            cop_margin = margin(&p, contact.polygon).map(|m| m.distance);
            ratio = Some(force_sole.xy().norm() / fz);
        }
        let friction_excess = (0..params.friction_facets)
            .map(|k| params.facet(k).dot(&force_sole.xy()) - params.pyramid_bound() * fz)
            .fold(f64::NEG_INFINITY, f64::max);
        let realisability = Realisability {
            cop_inside: fz > 0.0 && edge_excess <= slack * f0 * params.moment_arm,
            normal_force: fz >= params.min_normal_force - slack * f0,
            friction: friction_excess <= slack * f0,
        };
        FootWrench {
            side: contact.side,
            frame: contact.frame,
            force: rotation * force_sole,
            moment: rotation * moment_sole,
            force_sole,
            moment_sole,
            normal_force: fz,
            cop,
            cop_sole,
            yaw_moment: yaw,
            cop_margin,
            friction_ratio: ratio,
            realisability,
        }
    }
}

/// Index of a side in [`ContactDistribution::feet`].
pub fn side_index(side: Side) -> usize {
    match side {
        Side::Left => 0,
        Side::Right => 1,
    }
}

/// The ground wrench split over the feet in contact.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactDistribution {
    /// Per foot (left, right; [`side_index`]), its share, `None` when not
    /// in contact.
    pub feet: [Option<FootWrench>; 2],
    /// The point the wrenches below are about (world) \[m\]: the stance sole
    /// origin in single support, the midpoint of the sole origins in double
    /// support.
    pub reference_point: Point3<f64>,
    /// The required wrench about `reference_point` (world axes).
    pub required: SpatialWrench,
    /// Required minus supplied, about `reference_point` (world axes): zero
    /// in single support and when the QP meets the required wrench.
    pub residual: SpatialWrench,
    /// `|W^½ residual|` in scaled units (module doc).
    pub scaled_residual: f64,
    /// Whether every foot can supply its share (always in a QP solution;
    /// reported in single support).
    pub realisability: Realisability,
    /// The QP solver's report (double support only).
    pub solver: Option<SolverReport>,
}

impl ContactDistribution {
    /// The share of the foot on `side`, if in contact.
    pub fn foot(&self, side: Side) -> Option<&FootWrench> {
        self.feet[side_index(side)].as_ref()
    }

    /// The feet's wrenches as external wrenches on the robot.
    pub fn external(&self) -> [Option<ExternalWrench>; 2] {
        [self.feet[0].map(|f| f.external()), self.feet[1].map(|f| f.external())]
    }

    /// True when the feet supply the required wrench and each can supply its
    /// share.
    pub fn is_realisable(&self) -> bool {
        self.realisability.holds()
    }
}

/// Why the ground wrench cannot be distributed.
#[derive(Debug, Clone, PartialEq)]
pub enum ContactError {
    /// A [`ContactParams`] field is out of range.
    Parameter {
        /// The field.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// No foot is in contact, but the motion needs a ground wrench.
    NoContact,
    /// More than two contacts, or the same side twice.
    Contacts {
        /// What is wrong.
        message: &'static str,
    },
    /// A sole polygon is not finite, strictly convex and counter-clockwise.
    InvalidSole {
        /// Which foot.
        side: Side,
    },
    /// A non-finite number in the required wrench or a sole pose.
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// The feet cannot supply the required wrench (its ZMP outside the
    /// support polygon, too much friction, a pull on the ground).
    Infeasible {
        /// Required minus closest supplied, about the distribution's
        /// reference point (world axes).
        residual: SpatialWrench,
        /// Its scaled norm (module doc).
        scaled_residual: f64,
        /// The closest distribution the feet can supply.
        best: Box<ContactDistribution>,
    },
    /// The solver failed (numerical trouble, iteration cap).
    Solver(SolverReport),
    /// The solver rejected the problem (a bug if it ever happens).
    Setup(String),
    /// The caller's [`Cancel`] was set.
    Cancelled,
}

impl From<Cancelled> for ContactError {
    fn from(_: Cancelled) -> Self {
        Self::Cancelled
    }
}

impl fmt::Display for ContactError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Parameter { name, value, requirement } => write!(f, "{name} must be {requirement}, got {value}"),
            Self::NoContact => write!(f, "no foot is in contact, but the motion needs a ground wrench"),
            Self::Contacts { message } => write!(f, "contacts: {message}"),
            Self::InvalidSole { side } => {
                write!(f, "the {} sole polygon is not finite, strictly convex and counter-clockwise", side.name())
            }
            Self::NonFinite { what } => write!(f, "{what} is not finite"),
            Self::Infeasible { residual, scaled_residual, .. } => write!(
                f,
                "the feet cannot supply the required ground wrench: closest leaves a force of {:.4} N and a moment \
                 of {:.4} N·m (scaled {scaled_residual:.2e})",
                residual.force.norm(),
                residual.moment.norm()
            ),
            Self::Solver(r) => write!(
                f,
                "the contact QP failed: solver status {} after {} iterations (primal residual {:e}, dual residual {:e})",
                r.status, r.iterations, r.primal_residual, r.dual_residual
            ),
            Self::Setup(message) => write!(f, "the QP solver rejected the problem: {message}"),
            Self::Cancelled => Cancelled.fmt(f),
        }
    }
}

impl std::error::Error for ContactError {}

/// Each edge of a CCW polygon as `(a, b)`: outward unit normal `a` and
/// offset `b`, inside `a · p ≤ b`.
fn sole_half_planes(polygon: &[Point2<f64>]) -> impl Iterator<Item = (Vector2<f64>, f64)> + '_ {
    let m = polygon.len();
    (0..m).map(move |i| {
        let (p, q) = (polygon[i], polygon[(i + 1) % m]);
        let t = (q - p).normalize();
        let a = Vector2::new(t.y, -t.x);
        (a, a.dot(&p.coords))
    })
}

fn finite(v: &Vector3<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn check_contacts(contacts: &[FootContact]) -> Result<(), ContactError> {
    if contacts.is_empty() {
        return Err(ContactError::NoContact);
    }
    if contacts.len() > 2 {
        return Err(ContactError::Contacts { message: "at most two feet can be in contact" });
    }
    if contacts.len() == 2 && contacts[0].side == contacts[1].side {
        return Err(ContactError::Contacts { message: "the same foot is listed twice" });
    }
    for c in contacts {
        let pose_finite = finite(&c.sole.translation.vector) && c.sole.rotation.coords.iter().all(|x| x.is_finite());
        if !pose_finite {
            return Err(ContactError::NonFinite { what: "sole pose" });
        }
        if !(c.polygon.iter().all(|v| v.x.is_finite() && v.y.is_finite()) && is_strictly_convex_ccw(c.polygon)) {
            return Err(ContactError::InvalidSole { side: c.side });
        }
    }
    Ok(())
}

/// Distributes `required` — the ground wrench, world axes, **about the world
/// origin** (as [`crate::dynamics::rnea::required_ground_wrench`] gives it) —
/// over `contacts` (one or two feet): the stance foot takes it all in single
/// support (allocates nothing; realisability reported), the two-stage QP
/// splits it in double support (module doc), polling `cancel` once per
/// interior-point iteration (Clarabel's termination callback).
pub fn distribute(
    required: &SpatialWrench,
    contacts: &[FootContact],
    params: &ContactParams,
    cancel: &Cancel,
) -> Result<ContactDistribution, ContactError> {
    params.check()?;
    if !(finite(&required.force) && finite(&required.moment)) {
        return Err(ContactError::NonFinite { what: "required wrench" });
    }
    check_contacts(contacts)?;
    match contacts {
        [one] => Ok(single_support(required, one, params)),
        _ => double_support(required, contacts, params, cancel),
    }
}

/// Single support (module doc): the foot takes the whole wrench.
fn single_support(required: &SpatialWrench, contact: &FootContact, params: &ContactParams) -> ContactDistribution {
    let p = contact.sole.translation.vector;
    let at_sole = required.shifted(&p);
    let local = at_sole.in_frame(&contact.sole.rotation);
    let f0 = required.force.norm().max(1.0);
    // Exact arithmetic: only round-off, 1e-12 of the scales.
    let foot = FootWrench::new(contact, local.force, local.moment, params, 1e-12, f0);
    let mut feet = [None, None];
    feet[side_index(contact.side)] = Some(foot);
    ContactDistribution {
        feet,
        reference_point: Point3::from(p),
        required: at_sole,
        residual: SpatialWrench::zero(),
        scaled_residual: 0.0,
        realisability: foot.realisability,
        solver: None,
    }
}

/// The scaled problem's data.
struct Scaled {
    /// Total-wrench map, 6 × 6n (scaled rows and columns).
    map: DMatrix<f64>,
    /// Required wrench, scaled (6).
    target: DVector<f64>,
    /// Inequalities `G z ≤ h` as triplets and right-hand sides.
    g_rows: Vec<usize>,
    g_cols: Vec<usize>,
    g_vals: Vec<f64>,
    h: Vec<f64>,
}

fn scaled_problem(
    required_r: &SpatialWrench,
    contacts: &[FootContact],
    r: &Point3<f64>,
    params: &ContactParams,
    f0: f64,
) -> Scaled {
    let ell = params.moment_arm;
    let n = contacts.len();
    let mut map = DMatrix::zeros(6, 6 * n);
    let (mut g_rows, mut g_cols, mut g_vals, mut h) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut row = 0;
    let mut push = |entries: &[(usize, f64)], rhs: f64, row: &mut usize| {
        for &(c, v) in entries.iter().filter(|e| e.1 != 0.0) {
            g_rows.push(*row);
            g_cols.push(c);
            g_vals.push(v);
        }
        h.push(rhs);
        *row += 1;
    };
    for (i, c) in contacts.iter().enumerate() {
        let rot: Matrix3<f64> = *c.sole.rotation.to_rotation_matrix().matrix();
        let d = (c.sole.translation.vector - r.coords) / ell;
        let lever = d.cross_matrix() * rot;
        map.fixed_view_mut::<3, 3>(0, 6 * i).copy_from(&rot);
        map.fixed_view_mut::<3, 3>(3, 6 * i).copy_from(&lever);
        map.fixed_view_mut::<3, 3>(3, 6 * i + 3).copy_from(&rot);
        let (fx, fy, fz, mx, my) = (6 * i, 6 * i + 1, 6 * i + 2, 6 * i + 3, 6 * i + 4);
        push(&[(fz, -1.0)], -params.min_normal_force / f0, &mut row);
        let bound = params.pyramid_bound();
        for k in 0..params.friction_facets {
            let u = params.facet(k);
            push(&[(fx, u.x), (fy, u.y), (fz, -bound)], 0.0, &mut row);
        }
        for (a, b) in sole_half_planes(c.polygon) {
            push(&[(mx, a.y), (my, -a.x), (fz, -b / ell)], 0.0, &mut row);
        }
    }
    let target = DVector::from_iterator(
        6,
        (required_r.force / f0).iter().chain((required_r.moment / (f0 * ell)).iter()).copied(),
    );
    Scaled { map, target, g_rows, g_cols, g_vals, h }
}

/// Runs Clarabel on `½ zᵀ P z + qᵀ z` (P given as its dense symmetric
/// matrix; the upper triangle is passed) with `eq` equality rows of
/// `map z = target` first (if any) and the inequalities.
fn clarabel(
    p: &DMatrix<f64>,
    q: &DVector<f64>,
    equality: Option<(&DMatrix<f64>, &DVector<f64>)>,
    s: &Scaled,
    params: &ContactParams,
    cancel: &Cancel,
) -> Result<(Vec<f64>, SolverStatus, SolverReport), ContactError> {
    let nvar = p.ncols();
    let (mut pr, mut pc, mut pv) = (Vec::new(), Vec::new(), Vec::new());
    for c in 0..nvar {
        for r in 0..=c {
            if p[(r, c)] != 0.0 {
                pr.push(r);
                pc.push(c);
                pv.push(p[(r, c)]);
            }
        }
    }
    let p_csc = CscMatrix::new_from_triplets(nvar, nvar, pr, pc, pv);
    let n_eq = equality.map_or(0, |(m, _)| m.nrows());
    let (mut ar, mut ac, mut av) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Vec::with_capacity(n_eq + s.h.len());
    if let Some((m, t)) = equality {
        for r in 0..m.nrows() {
            for c in 0..m.ncols() {
                if m[(r, c)] != 0.0 {
                    ar.push(r);
                    ac.push(c);
                    av.push(m[(r, c)]);
                }
            }
            b.push(t[r]);
        }
    }
    ar.extend(s.g_rows.iter().map(|r| r + n_eq));
    ac.extend_from_slice(&s.g_cols);
    av.extend_from_slice(&s.g_vals);
    b.extend_from_slice(&s.h);
    let a_csc = CscMatrix::new_from_triplets(b.len(), nvar, ar, ac, av);
    let mut cones = Vec::with_capacity(2);
    if n_eq > 0 {
        cones.push(SupportedConeT::ZeroConeT(n_eq));
    }
    cones.push(SupportedConeT::NonnegativeConeT(s.h.len()));
    let settings = DefaultSettings {
        verbose: false,
        max_iter: params.max_iterations,
        time_limit: f64::INFINITY,
        tol_feas: params.tolerance,
        tol_gap_abs: params.tolerance,
        tol_gap_rel: params.tolerance,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p_csc, q.as_slice(), &a_csc, &b, &cones, settings)
        .map_err(|e| ContactError::Setup(e.to_string()))?;
    let token = cancel.clone();
    solver.set_termination_callback(move |_| token.is_cancelled());
    solver.solve();
    let sol = &solver.solution;
    if sol.status == SolverStatus::CallbackTerminated {
        return Err(ContactError::Cancelled);
    }
    let report = SolverReport::of(sol);
    Ok((sol.x.clone(), sol.status, report))
}

/// Double support (module doc): the two-stage QP.
fn double_support(
    required: &SpatialWrench,
    contacts: &[FootContact],
    params: &ContactParams,
    cancel: &Cancel,
) -> Result<ContactDistribution, ContactError> {
    let r =
        Point3::from(contacts.iter().map(|c| c.sole.translation.vector).sum::<Vector3<f64>>() / contacts.len() as f64);
    let required_r = required.shifted(&r.coords);
    let f0 = required.force.norm().max(1.0);
    let s = scaled_problem(&required_r, contacts, &r, params, f0);
    let nvar = 6 * contacts.len();
    let solved = |status: SolverStatus| matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved);

    // Stage 1: exact, minimum norm.
    let p = DMatrix::identity(nvar, nvar) * 2.0;
    let (z, status, report) = clarabel(&p, &DVector::zeros(nvar), Some((&s.map, &s.target)), &s, params, cancel)?;
    if solved(status) && z.iter().all(|v| v.is_finite()) {
        let d = assemble(&z, contacts, &required_r, &r, params, f0, report);
        // Accept only what the solver's tolerance allows (a few hundred
        // times it, on the scaled problem).
        if d.scaled_residual <= 100.0 * params.tolerance.max(1e-12) && d.realisability.holds() {
            return Ok(d);
        }
    }

    // Stage 2: eq 55, the closest wrench.
    let w = DVector::from_iterator(6, [params.force_weight; 3].into_iter().chain([params.moment_weight; 3]));
    let wa = DMatrix::from_diagonal(&w) * &s.map;
    let p = (s.map.transpose() * &wa + DMatrix::identity(nvar, nvar) * params.regularisation) * 2.0;
    let q = -(wa.transpose() * &s.target) * 2.0;
    let (z, status, report) = clarabel(&p, &q, None, &s, params, cancel)?;
    if !(solved(status) && z.iter().all(|v| v.is_finite())) {
        return Err(ContactError::Solver(report));
    }
    let d = assemble(&z, contacts, &required_r, &r, params, f0, report);
    if !d.realisability.holds() {
        return Err(ContactError::Solver(d.solver.unwrap_or_else(|| SolverReport {
            status: "constraint violated".into(),
            iterations: 0,
            objective: f64::NAN,
            primal_residual: f64::NAN,
            dual_residual: f64::NAN,
        })));
    }
    if d.scaled_residual <= params.feasibility_tolerance {
        return Ok(d);
    }
    Err(ContactError::Infeasible { residual: d.residual, scaled_residual: d.scaled_residual, best: Box::new(d) })
}

/// The distribution of the scaled solution `z`.
fn assemble(
    z: &[f64],
    contacts: &[FootContact],
    required_r: &SpatialWrench,
    r: &Point3<f64>,
    params: &ContactParams,
    f0: f64,
    report: SolverReport,
) -> ContactDistribution {
    let ell = params.moment_arm;
    let mut feet = [None, None];
    let mut supplied = SpatialWrench::zero();
    let mut realisability = Realisability::ALL;
    // Constraint slack allowed: ten times the solver tolerance (scaled).
    let slack = 10.0 * params.tolerance;
    for (i, c) in contacts.iter().enumerate() {
        let force = Vector3::new(z[6 * i], z[6 * i + 1], z[6 * i + 2]) * f0;
        let moment = Vector3::new(z[6 * i + 3], z[6 * i + 4], z[6 * i + 5]) * (f0 * ell);
        let foot = FootWrench::new(c, force, moment, params, slack, f0);
        let lever = c.sole.translation.vector - r.coords;
        supplied.force += foot.force;
        supplied.moment += foot.moment + lever.cross(&foot.force);
        realisability = realisability.and(foot.realisability);
        feet[side_index(c.side)] = Some(foot);
    }
    let residual =
        SpatialWrench { force: required_r.force - supplied.force, moment: required_r.moment - supplied.moment };
    let scaled_residual = (params.force_weight * (residual.force / f0).norm_squared()
        + params.moment_weight * (residual.moment / (f0 * ell)).norm_squared())
    .sqrt();
    ContactDistribution {
        feet,
        reference_point: *r,
        required: *required_r,
        residual,
        scaled_residual,
        realisability,
        solver: Some(report),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::STANDARD_GRAVITY as G;
    use crate::dynamics::rnea::{RneaData, required_ground_wrench};
    use crate::dynamics::{BaseMotion, forward_motion};
    use crate::model::presets::preset;
    use crate::stability::multibody_zmp::multibody_zmp;
    use nalgebra::{Translation3, UnitQuaternion};

    /// FORREST's weight \[N\].
    fn weight() -> f64 {
        preset("forrest").unwrap().total_mass() * G
    }

    /// FORREST standing at the zero pose with both soles level on z = 0
    /// (at y = ±0.12 m), the base yawed by `yaw` about the origin.
    fn standing(yaw: f64) -> (Data, &'static Model) {
        let model = preset("forrest").unwrap();
        let mut data = Data::new(model);
        let base = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 0.915),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
        );
        crate::kinematics::forward_kinematics(model, &mut data, &base, &[0.0; 12]);
        (data, model)
    }

    fn both<'a>(model: &'a Model, data: &Data) -> [FootContact<'a>; 2] {
        [FootContact::of(model, data, Side::Left).unwrap(), FootContact::of(model, data, Side::Right).unwrap()]
    }

    /// The ground wrench whose ZMP on z = 0 is `zmp`, with force `force` and
    /// a free yaw moment `yaw_moment`, about the world origin.
    fn wrench_with_zmp(zmp: [f64; 2], force: Vector3<f64>, yaw_moment: f64) -> SpatialWrench {
        let p = Vector3::new(zmp[0], zmp[1], 0.0);
        SpatialWrench { force, moment: Vector3::new(0.0, 0.0, yaw_moment) + p.cross(&force) }
    }

    /// Single support on level ground at z = 0: the stance foot's CoP is the
    /// multibody ZMP of `stability/multibody_zmp.rs`, and its normal force and
    /// free yaw moment are the ZMP's — two derivations of the same point (the
    /// moment balance about the sole origin here, about the world origin
    /// there). FORREST on its left foot (left leg straight, sole level on
    /// z = 0, base yawed by 0.4 rad), the right leg and the base moving.
    /// Same quantities by different association: 1e-12 m.
    #[test]
    fn single_support_cop_is_the_multibody_zmp() {
        let model = preset("forrest").unwrap();
        let (mut data, mut rnea) = (Data::new(model), RneaData::new(model));
        let params = ContactParams::default();
        for (i, yaw) in [0.0, 0.4, -1.1].into_iter().enumerate() {
            let mut q = [0.0; 12];
            let (mut qd, mut qdd) = ([0.0; 12], [0.0; 12]);
            for j in 6..12 {
                q[j] = 0.2 * ((j + i) as f64).sin();
                qd[j] = 0.8 * ((j * 3 + i) as f64).cos();
                qdd[j] = 3.0 * ((j * 7 + i) as f64).sin();
            }
            q[model.joint_index("r_knee").unwrap()] = -0.6;
            let mut base = BaseMotion::at_rest(Isometry3::from_parts(
                Translation3::new(0.3, -0.1, 0.915),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
            ));
            base.linear_acceleration = Vector3::new(0.6, -0.3, 0.4);
            base.linear_velocity = Vector3::new(0.3, 0.05, 0.0);
            base.angular_velocity = Vector3::new(0.0, 0.0, 0.3);
            forward_motion(model, &mut data, &mut rnea.motion, &base, &q, &qd, &qdd);
            let zmp = multibody_zmp(model, &data, &rnea.motion, G).unwrap();
            let required = required_ground_wrench(model, &data, &rnea, G);
            let stance = FootContact::of(model, &data, Side::Left).unwrap();
            assert!(stance.sole.translation.z.abs() < 1e-12, "the stance sole is on the ground");
            let d = distribute(&required, &[stance], &params, Cancel::never()).unwrap();
            assert!(d.solver.is_none() && d.feet[1].is_none());
            let foot = d.foot(Side::Left).unwrap();
            let cop = foot.cop.unwrap();
            assert!((cop.xy() - zmp.point).norm() < 1e-12, "yaw {yaw}: CoP {cop} vs ZMP {}", zmp.point);
            assert!(cop.z.abs() < 1e-12);
            assert!((foot.normal_force - zmp.normal_force).abs() < 1e-9);
            assert!((foot.yaw_moment.unwrap() - zmp.yaw_moment).abs() < 1e-9);
            assert_eq!(d.residual, SpatialWrench::zero());
            // The foot's wrench is the whole required wrench.
            assert!((foot.force - required.force).norm() < 1e-12);
            let about_origin = foot.moment + stance.sole.translation.vector.cross(&foot.force);
            assert!((about_origin - required.moment).norm() < 1e-9);
        }
    }

    /// Single support with the required ZMP 0.3 m ahead of the stance sole:
    /// the foot still takes the whole wrench, and the result says it cannot:
    /// CoP outside by 0.3 − 0.15 = 0.15 m. A pull (f_z < 0) has no CoP.
    #[test]
    fn single_support_reports_an_unrealisable_wrench() {
        let (data, model) = standing(0.0);
        let left = FootContact::of(model, &data, Side::Left).unwrap();
        let params = ContactParams::default();
        let w = weight();
        let ahead = wrench_with_zmp([0.3, 0.12], Vector3::new(0.0, 0.0, w), 0.0);
        let d = distribute(&ahead, &[left], &params, Cancel::never()).unwrap();
        assert!(!d.is_realisable());
        assert_eq!(d.realisability, Realisability { cop_inside: false, normal_force: true, friction: true });
        let foot = d.foot(Side::Left).unwrap();
        assert!((foot.cop_margin.unwrap() + 0.15).abs() < 1e-12, "{:?}", foot.cop_margin);
        let inside = wrench_with_zmp([0.05, 0.1], Vector3::new(0.2 * w, 0.1 * w, w), 3.0);
        assert!(distribute(&inside, &[left], &params, Cancel::never()).unwrap().is_realisable());
        let slipping = wrench_with_zmp([0.05, 0.1], Vector3::new(0.9 * w, 0.0, w), 0.0);
        let d = distribute(&slipping, &[left], &params, Cancel::never()).unwrap();
        assert_eq!(d.realisability, Realisability { cop_inside: true, normal_force: true, friction: false });
        let pull = SpatialWrench { force: Vector3::new(0.0, 0.0, -10.0), moment: Vector3::zeros() };
        let d = distribute(&pull, &[left], &params, Cancel::never()).unwrap();
        let foot = d.foot(Side::Left).unwrap();
        assert!(foot.cop.is_none() && foot.cop_margin.is_none() && !d.realisability.normal_force);
        assert!(!d.realisability.cop_inside);
    }

    /// Double support, feasible: for required wrenches whose ZMP sweeps the
    /// support polygon (between the feet, over one sole, near its toe and its
    /// outer edge, where CoP constraints bind), with horizontal forces and a
    /// yaw moment, and for a yawed stance: the feet's total reproduces the
    /// required wrench to 1e-6 N and N·m (the solver's tolerance 1e-9 on
    /// scaled values of order 1, times the force scale ≈ 320 N, is 3e-7),
    /// every CoP is inside its sole (to 1e-9 m), every normal force at least
    /// the minimum and every friction ratio within μ.
    #[test]
    fn double_support_reproduces_a_feasible_wrench_with_every_cop_inside() {
        let params = ContactParams::default();
        let w = weight();
        let mut worst: f64 = 0.0;
        for yaw in [0.0, 0.7] {
            let (data, model) = standing(yaw);
            let feet = both(model, &data);
            let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
            let cases = [
                ([0.0, 0.0], [0.0, 0.0], 0.0),
                ([0.03, 0.05], [0.1, -0.05], 2.0),
                ([-0.05, -0.1], [-0.05, 0.1], -4.0),
                ([0.14, 0.17], [0.0, 0.0], 0.0),
                ([0.1, -0.17], [0.2, 0.2], 1.0),
                ([-0.085, 0.0], [0.0, 0.3], 0.0),
            ];
            for (zmp_local, horizontal, yaw_moment) in cases {
                let zmp = rot * Vector3::new(zmp_local[0], zmp_local[1], 0.0);
                let force = Vector3::new(horizontal[0] * w, horizontal[1] * w, w * 1.05);
                let required = wrench_with_zmp([zmp.x, zmp.y], force, yaw_moment);
                let d = distribute(&required, &feet, &params, Cancel::never())
                    .unwrap_or_else(|e| panic!("yaw {yaw}, ZMP {zmp_local:?}: {e}"));
                let mut total = SpatialWrench::zero();
                for f in d.feet.iter().flatten() {
                    let p = data.frame_placement(model, f.frame).translation.vector;
                    total.force += f.force;
                    total.moment += f.moment + p.cross(&f.force);
                    assert!(
                        f.cop_margin.unwrap() >= -1e-9,
                        "{zmp_local:?}: {:?} CoP margin {:?}",
                        f.side,
                        f.cop_margin
                    );
                    assert!(f.normal_force >= params.min_normal_force - 1e-6, "{:?}", f.normal_force);
                    assert!(f.friction_ratio.unwrap() <= params.friction + 1e-9);
                }
                let e = (total.force - required.force).norm().max((total.moment - required.moment).norm());
                assert!(e < 1e-6, "yaw {yaw}, ZMP {zmp_local:?}: error {e:e} ({:?})", d.solver);
                worst = worst.max(e);
                assert!(d.residual.max_norm() < 1e-6 && d.is_realisable());
                assert_eq!(d.solver.as_ref().unwrap().status, "Solved");
            }
        }
        eprintln!("double support: worst total-wrench error {worst:.1e} N | N·m");
    }

    /// Midway between the feet with no horizontal force and no yaw moment,
    /// the minimum-norm split is symmetric: half the weight on each foot,
    /// each CoP at its sole origin (to the solver's tolerance, 1e-6).
    #[test]
    fn a_centred_wrench_is_split_evenly() {
        let (data, model) = standing(0.0);
        let w = weight();
        let d = distribute(
            &wrench_with_zmp([0.0, 0.0], Vector3::new(0.0, 0.0, w), 0.0),
            &both(model, &data),
            &ContactParams::default(),
            Cancel::never(),
        )
        .unwrap();
        for f in d.feet.iter().flatten() {
            assert!((f.normal_force - w / 2.0).abs() < 1e-6 * w, "{:?}: {}", f.side, f.normal_force);
            assert!(f.cop_sole.unwrap().coords.norm() < 1e-6, "{:?}", f.cop_sole);
        }
    }

    /// Double support, infeasible: a required ZMP 0.3 m ahead of both soles
    /// (outside the support polygon) is a typed error with the residual and
    /// the closest distribution, whose CoPs are inside their soles (pressed
    /// against the toes). So is a horizontal force beyond the friction
    /// pyramid. The inscribed pyramid is narrowest across a facet (here
    /// along x, μ cos(π/8) = 0.739) and reaches μ along an edge (at π/8):
    /// 0.95 μ is outside along x and inside at π/8.
    #[test]
    fn double_support_outside_the_support_polygon_is_a_typed_error() {
        let (data, model) = standing(0.0);
        let feet = both(model, &data);
        let params = ContactParams::default();
        let w = weight();
        let ahead = wrench_with_zmp([0.3, 0.0], Vector3::new(0.0, 0.0, w), 0.0);
        match distribute(&ahead, &feet, &params, Cancel::never()) {
            Err(ContactError::Infeasible { residual, scaled_residual, best }) => {
                // The closest: CoPs at the toe edge x = 0.15, the moment short by ≈ w · 0.15.
                assert!(scaled_residual > 0.1, "{scaled_residual}");
                assert!((residual.moment.y.abs() - 0.15 * w).abs() < 0.05 * w, "{residual:?}");
                // The force weight keeps the force (module doc: to about 2 %).
                assert!(residual.force.norm() < 0.03 * w, "{residual:?}");
                for f in best.feet.iter().flatten() {
                    assert!(f.cop_margin.unwrap() >= -1e-9 && f.cop_margin.unwrap() < 1e-3, "{f:?}");
                }
                let e = ContactError::Infeasible { residual, scaled_residual, best };
                assert!(e.to_string().contains("cannot supply"), "{e}");
            }
            other => panic!("{other:?}"),
        }
        let mu = params.friction;
        let along = |angle: f64| {
            let t = 0.95 * mu * w;
            wrench_with_zmp([0.0, 0.0], Vector3::new(t * angle.cos(), t * angle.sin(), w), 0.0)
        };
        assert!(matches!(
            distribute(&along(0.0), &feet, &params, Cancel::never()),
            Err(ContactError::Infeasible { .. })
        ));
        let edge = std::f64::consts::PI / params.friction_facets as f64;
        let d = distribute(&along(edge), &feet, &params, Cancel::never()).unwrap();
        assert!(d.residual.max_norm() < 1e-6);
    }

    #[test]
    fn bad_inputs_are_typed_errors() {
        let (data, model) = standing(0.0);
        let feet = both(model, &data);
        let w = SpatialWrench { force: Vector3::new(0.0, 0.0, 300.0), moment: Vector3::zeros() };
        let p = ContactParams::default();
        assert_eq!(distribute(&w, &[], &p, Cancel::never()), Err(ContactError::NoContact));
        assert!(matches!(distribute(&w, &[feet[0], feet[0]], &p, Cancel::never()), Err(ContactError::Contacts { .. })));
        assert!(matches!(
            distribute(&w, &[feet[0], feet[1], feet[0]], &p, Cancel::never()),
            Err(ContactError::Contacts { .. })
        ));
        let nan = SpatialWrench { force: Vector3::new(f64::NAN, 0.0, 1.0), moment: Vector3::zeros() };
        assert_eq!(
            distribute(&nan, &feet, &p, Cancel::never()),
            Err(ContactError::NonFinite { what: "required wrench" })
        );
        let clockwise: Vec<Point2<f64>> = feet[0].polygon.iter().rev().copied().collect();
        let bad_sole = FootContact { polygon: &clockwise, ..feet[0] };
        assert_eq!(
            distribute(&w, &[bad_sole], &p, Cancel::never()),
            Err(ContactError::InvalidSole { side: Side::Left })
        );
        for (params, name) in [
            (ContactParams { friction: 0.0, ..p }, "friction"),
            (ContactParams { friction_facets: 2, ..p }, "friction_facets"),
            (ContactParams { min_normal_force: -1.0, ..p }, "min_normal_force"),
            (ContactParams { moment_arm: f64::NAN, ..p }, "moment_arm"),
            (ContactParams { tolerance: 0.1, ..p }, "tolerance"),
        ] {
            match distribute(&w, &feet, &params, Cancel::never()) {
                Err(ContactError::Parameter { name: got, .. }) => assert_eq!(got, name),
                other => panic!("{name}: {other:?}"),
            }
        }
    }

    /// The double-support QP's only poll is Clarabel's callback: a set
    /// token stops it there ([`ContactError::Cancelled`]); a fresh one
    /// changes nothing. Single support does no iterations and ignores it.
    #[test]
    fn a_set_token_stops_the_double_support_qp() {
        let params = ContactParams::default();
        let (data, model) = standing(0.3);
        let feet = both(model, &data);
        let w = weight();
        let required = wrench_with_zmp([0.03, 0.05], Vector3::new(0.1 * w, -0.05 * w, 1.05 * w), 2.0);
        let cancelled = Cancel::new();
        cancelled.cancel();
        assert_eq!(distribute(&required, &feet, &params, &cancelled), Err(ContactError::Cancelled));
        assert_eq!(
            distribute(&required, &feet, &params, &Cancel::new()),
            distribute(&required, &feet, &params, Cancel::never())
        );
        assert!(distribute(&required, &feet[..1], &params, &cancelled).is_ok());
    }
}
