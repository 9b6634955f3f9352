//! The actuator loads of the parallelogram biped from static and
//! quasi-static equilibrium (Virgala et al. 2022 §7: the paper takes them from a
//! SolidWorks Motion run; here they follow from the model by virtual
//! work).
//!
//! # The equation
//!
//! With one foot on the ground the mechanism has four degrees of freedom,
//! q = (α, β, v_L, v_P), each driven by its own actuator (the two ankle
//! servos and the two linear actuators). Every part but the levers only
//! translates (the parallelograms keep the feet, the upper parts and the
//! base level), so with each part a point mass m_i at its CoG p_i(q) and
//! the levers as thin bars (I = m l²/12 about their middle), d'Alembert's
//! principle gives the generalised force each actuator must supply:
//!
//! ```text
//! Q_j = Σ_i m_i (∂p_i/∂q_j) · (a_i − g)  +  I_N α̈ δ_jα  +  I_N β̈ δ_jβ
//! a_i = J_i q̈ + J̇_i q̇,   g = (−g sin(slope), −g cos(slope)) in g0
//! ```
//!
//! p_i is taken relative to the stance sole (for a right stance, p_i −
//! p_right_sole), so that J_i is the Jacobian with the stance foot fixed.
//! `static` is Q with q̇ = q̈ = 0; `quasi_static` keeps the inertial terms
//! (the motion is slow, the terms are small, and they say how small).
//! Q_α and Q_β are the torques the ankle servos apply to their levers
//! \[N·m\], positive in +α / +β; Q_vL and Q_vP the forces the linear
//! actuators apply \[N\], positive extending.
//!
//! Every point of the chain is, in g0 (the left sole's frame; see
//! [`mod@super::forward`]),
//!
//! ```text
//! p = p₀ + c_α l (−sin α, cos α) + c_β l (sin β, −cos β) + (0, −c_L v_L + c_P v_P)
//! ```
//!
//! with c ∈ {0, ½, 1} per part (the table in [`PART_TERMS`]); J and J̇ q̇
//! follow in closed form. The test `jacobian_matches_finite_differences`
//! checks them against the chain of [`mod@super::forward`].
//!
//! # Double support
//!
//! With both feet down the loop closes through the ground: the right sole
//! is held at (x_P, y_P) by a ground force λ (in g0) and
//! `Q = Q_left_stance − J_Rᵀ λ`, J_R = ∂p_right_sole/∂q. Two of the four
//! actuator efforts are then free — statics cannot say how the robot's
//! weight divides between its feet; the position-controlled servos of a
//! real build decide it by their compliance. We take the split that
//! minimises `Σ (Q_α/l)² + (Q_β/l)² + Q_vL² + Q_vP²` (the torques as forces
//! at the lever's end), which an effort-minimising controller would pick,
//! with both feet needing the same friction ratio (no internal force
//! squeezing the feet together or apart: the tangential forces divide as
//! the normal ones) and both normal forces ≥ 0: one unknown, the right
//! foot's normal force, in closed form and clamped. The single-support
//! samples, where the loads peak, are determinate.
//!
//! # Friction
//!
//! The ground force on each foot in contact gives the friction a foot
//! needs, |F_t|/F_n (on a slope at rest, tan(slope); in double support
//! both feet need the same ratio, above);
//! Virgala et al. 2022 §7.2 uses μ = 0.8 for rubber on dry concrete.
//!
//! Units: N·m, N, m, rad, s. Allocates nothing.

use super::forward::Coordinates;
use super::model::ParallelogramModel;
use crate::STANDARD_GRAVITY as GRAVITY;

/// Which feet are on the ground.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Contact {
    /// Both feet.
    Double,
    /// The left foot only (the right one swings).
    Left,
    /// The right foot only (the left one swings).
    Right,
}

/// How one point of the chain depends on q (module doc): the coefficients
/// of the α term, the β term, v_L and v_P.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terms {
    /// c_α.
    pub alpha: f64,
    /// c_β.
    pub beta: f64,
    /// c_L (v_L lowers the point).
    pub v_l: f64,
    /// c_P (v_P raises it).
    pub v_p: f64,
}

/// The eight parts' terms, in [`super::Part::ALL`] order: the left foot
/// does not move with q; the left lever's middle moves with half of α;
/// U_L with α; Z and H with α and v_L; U_P with α, v_L and v_P; N_P and
/// CH_P with those and half of β, all of β.
pub const PART_TERMS: [Terms; 8] = [
    Terms { alpha: 0.0, beta: 0.0, v_l: 0.0, v_p: 0.0 },
    Terms { alpha: 0.5, beta: 0.0, v_l: 0.0, v_p: 0.0 },
    Terms { alpha: 1.0, beta: 0.0, v_l: 0.0, v_p: 0.0 },
    Terms { alpha: 1.0, beta: 0.0, v_l: 1.0, v_p: 0.0 },
    Terms { alpha: 1.0, beta: 0.0, v_l: 1.0, v_p: 0.0 },
    Terms { alpha: 1.0, beta: 0.0, v_l: 1.0, v_p: 1.0 },
    Terms { alpha: 1.0, beta: 0.5, v_l: 1.0, v_p: 1.0 },
    Terms { alpha: 1.0, beta: 1.0, v_l: 1.0, v_p: 1.0 },
];

/// The right sole centre's terms (eq 11, read): all of α, β, v_L, v_P.
pub const RIGHT_SOLE_TERMS: Terms = Terms { alpha: 1.0, beta: 1.0, v_l: 1.0, v_p: 1.0 };

impl Terms {
    /// ∂p/∂q: columns α, β, v_L, v_P; rows x, z.
    fn jacobian(&self, l: f64, q: &Coordinates) -> [[f64; 4]; 2] {
        let (sa, ca) = q.alpha.sin_cos();
        let (sb, cb) = q.beta.sin_cos();
        [
            [-self.alpha * l * ca, self.beta * l * cb, 0.0, 0.0],
            [-self.alpha * l * sa, self.beta * l * sb, -self.v_l, self.v_p],
        ]
    }

    /// J̇ q̇, the velocity-product part of the acceleration.
    fn bias(&self, l: f64, q: &Coordinates, qd: &Coordinates) -> [f64; 2] {
        let (sa, ca) = q.alpha.sin_cos();
        let (sb, cb) = q.beta.sin_cos();
        let (a2, b2) = (qd.alpha * qd.alpha, qd.beta * qd.beta);
        [self.alpha * l * sa * a2 - self.beta * l * sb * b2, -self.alpha * l * ca * a2 + self.beta * l * cb * b2]
    }

    fn minus(self, o: Terms) -> Terms {
        Terms { alpha: self.alpha - o.alpha, beta: self.beta - o.beta, v_l: self.v_l - o.v_l, v_p: self.v_p - o.v_p }
    }
}

/// The actuator efforts of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Efforts {
    /// The left ankle servo's torque \[N·m\], +α.
    pub alpha: f64,
    /// The right ankle servo's torque \[N·m\], +β.
    pub beta: f64,
    /// The left linear actuator's force \[N\], extending.
    pub v_l: f64,
    /// The right one's \[N\].
    pub v_p: f64,
}

impl Efforts {
    /// As an array α, β, v_L, v_P.
    pub fn to_array(&self) -> [f64; 4] {
        [self.alpha, self.beta, self.v_l, self.v_p]
    }

    fn from_array(a: [f64; 4]) -> Efforts {
        Efforts { alpha: a[0], beta: a[1], v_l: a[2], v_p: a[3] }
    }
}

/// The loads of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// With the motion's inertia (q̇, q̈ as given).
    pub quasi_static: Efforts,
    /// Holding the pose (q̇ = q̈ = 0).
    pub at_rest: Efforts,
    /// The ground force on each foot in g0 \[N\] (x along the ground, z
    /// normal), quasi-static; zero for a foot in the air.
    pub ground_force: [[f64; 2]; 2],
    /// The friction coefficient the feet need, max |F_x|/F_z over the
    /// feet in contact (0 where a foot carries nothing).
    pub friction_needed: f64,
}

/// Loads of the pose `q` with rates `qd` and accelerations `qdd` on a
/// slope \[rad\] (> 0 uphill) with `contact`, under standard gravity.
pub fn loads(
    model: &ParallelogramModel,
    q: &Coordinates,
    qd: &Coordinates,
    qdd: &Coordinates,
    slope: f64,
    contact: Contact,
) -> Loads {
    let zero = Coordinates::default();
    let (dynamic, force_d) = solve(model, q, qd, qdd, slope, contact);
    let (stat, _) = solve(model, q, &zero, &zero, slope, contact);
    let mut friction = 0.0f64;
    for f in &force_d {
        if f[1] > 1e-12 {
            friction = friction.max(f[0].abs() / f[1]);
        }
    }
    Loads { quasi_static: dynamic, at_rest: stat, ground_force: force_d, friction_needed: friction }
}

fn solve(
    model: &ParallelogramModel,
    q: &Coordinates,
    qd: &Coordinates,
    qdd: &Coordinates,
    slope: f64,
    contact: Contact,
) -> (Efforts, [[f64; 2]; 2]) {
    let p = model.params();
    let l = p.dimensions.l;
    let masses = p.masses.to_array();
    let (ss, cs) = slope.sin_cos();
    let g = [-GRAVITY * ss, -GRAVITY * cs];
    let relative = match contact {
        Contact::Right => RIGHT_SOLE_TERMS,
        Contact::Left | Contact::Double => Terms { alpha: 0.0, beta: 0.0, v_l: 0.0, v_p: 0.0 },
    };
    let qdd_a = [qdd.alpha, qdd.beta, qdd.v_l, qdd.v_p];
    let mut tau = [0.0; 4];
    // Σ m (a − g): the force the ground must give.
    let mut total = [0.0; 2];
    for (terms, &m) in PART_TERMS.iter().zip(&masses) {
        let t = terms.minus(relative);
        let j = t.jacobian(l, q);
        let b = t.bias(l, q, qd);
        for r in 0..2 {
            let a = j[r].iter().zip(&qdd_a).map(|(x, y)| x * y).sum::<f64>() + b[r];
            let f = m * (a - g[r]);
            total[r] += f;
            for (k, t) in tau.iter_mut().enumerate() {
                *t += j[r][k] * f;
            }
        }
    }
    let lever = l * l / 12.0;
    tau[0] += p.masses.n_l * lever * qdd.alpha;
    tau[1] += p.masses.n_p * lever * qdd.beta;
    let mut force = [[0.0; 2]; 2];
    match contact {
        Contact::Left => force[0] = total,
        Contact::Right => force[1] = total,
        Contact::Double => {
            let lambda = split(&RIGHT_SOLE_TERMS.jacobian(l, q), &tau, total, l);
            let jr = RIGHT_SOLE_TERMS.jacobian(l, q);
            for (k, t) in tau.iter_mut().enumerate() {
                *t -= jr[0][k] * lambda[0] + jr[1][k] * lambda[1];
            }
            force[1] = lambda;
            force[0] = [total[0] - lambda[0], total[1] - lambda[1]];
        }
    }
    (Efforts::from_array(tau), force)
}

/// The right foot's ground force λ = λ_n (r, 1), r = total_x / total_z,
/// minimising ‖W (τ − J_Rᵀ λ)‖² with W = diag(1/l², 1/l², 1, 1), λ_n
/// within \[0, total_z\] (module doc).
fn split(jr: &[[f64; 4]; 2], tau: &[f64; 4], total: [f64; 2], l: f64) -> [f64; 2] {
    let w = [1.0 / (l * l), 1.0 / (l * l), 1.0, 1.0];
    let r = if total[1] > 0.0 { total[0] / total[1] } else { 0.0 };
    let u: [f64; 4] = std::array::from_fn(|k| jr[0][k] * r + jr[1][k]);
    let uwu: f64 = (0..4).map(|k| u[k] * w[k] * u[k]).sum();
    let uwt: f64 = (0..4).map(|k| u[k] * w[k] * tau[k]).sum();
    let n = if uwu > 0.0 { uwt / uwu } else { 0.5 * total[1] };
    let n = n.clamp(0.0, total[1].max(0.0));
    [r * n, n]
}

/// Where a point with `terms` and constant part `p0` is in g0 (the module
/// doc's form), for the tests and for anyone who wants the same
/// positions as [`mod@super::forward`] without the chain.
pub fn point(terms: &Terms, p0: [f64; 2], l: f64, q: &Coordinates) -> [f64; 2] {
    let (sa, ca) = q.alpha.sin_cos();
    let (sb, cb) = q.beta.sin_cos();
    [
        p0[0] - terms.alpha * l * sa + terms.beta * l * sb,
        p0[1] + terms.alpha * l * ca - terms.beta * l * cb - terms.v_l * q.v_l + terms.v_p * q.v_p,
    ]
}

#[cfg(test)]
mod tests {
    #![allow(clippy::needless_range_loop)] // parts are indexed across parallel tables
    use super::*;
    use crate::parallelogram::forward::{Part, forward};
    use crate::parallelogram::test_model;

    fn q0() -> Coordinates {
        Coordinates { alpha: 0.31, beta: -0.22, v_l: 0.043, v_p: 0.061 }
    }

    /// The constant part p₀ of a part: its position at α = β = 0 with the
    /// v terms removed.
    fn p0(model: &ParallelogramModel, i: usize) -> [f64; 2] {
        let zero = Coordinates { alpha: 0.0, beta: 0.0, v_l: 0.0, v_p: 0.0 };
        let at = forward(model, zero, 0.0).unwrap().ground.parts[i];
        let l = model.params().dimensions.l;
        let t = PART_TERMS[i];
        [at.x, at.z - t.alpha * l + t.beta * l]
    }

    #[test]
    fn terms_reproduce_the_chain() {
        // Same points two ways (closed-form terms vs the SE(2) chain):
        // equal to rounding, 1e-15 m on 0.1 m.
        let m = test_model();
        let l = m.params().dimensions.l;
        let q = q0();
        let pose = forward(&m, q, 0.0).unwrap();
        for i in 0..8 {
            let p = point(&PART_TERMS[i], p0(&m, i), l, &q);
            let c = pose.ground.parts[i];
            assert!((p[0] - c.x).abs() < 1e-15 && (p[1] - c.z).abs() < 1e-15, "{:?}", Part::ALL[i]);
        }
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        // Central differences of the chain, step 1e-6: truncation
        // ~l·h²/6 ≈ 2e-14, rounding ~1e-16/1e-6: agreement to 1e-9.
        let m = test_model();
        let l = m.params().dimensions.l;
        let q = q0();
        let h = 1e-6;
        for i in 0..8 {
            let j = PART_TERMS[i].jacobian(l, &q);
            for k in 0..4 {
                let mut a = [q.alpha, q.beta, q.v_l, q.v_p];
                let mut b = a;
                a[k] += h;
                b[k] -= h;
                let qa = Coordinates { alpha: a[0], beta: a[1], v_l: a[2], v_p: a[3] };
                let qb = Coordinates { alpha: b[0], beta: b[1], v_l: b[2], v_p: b[3] };
                let pa = forward(&m, qa, 0.0).unwrap().ground.parts[i];
                let pb = forward(&m, qb, 0.0).unwrap().ground.parts[i];
                let fd = [(pa.x - pb.x) / (2.0 * h), (pa.z - pb.z) / (2.0 * h)];
                assert!((fd[0] - j[0][k]).abs() < 1e-9 && (fd[1] - j[1][k]).abs() < 1e-9, "part {i} q{k}");
            }
        }
    }

    #[test]
    fn bias_matches_the_second_derivative_along_a_path() {
        // q(t) = q0 + qd t: p''(0) = J̇ q̇ (no q̈). Second central
        // difference, step 1e-4: truncation ~l·|qd|⁴h²/12 ≈ 1e-11, rounding
        // ~1e-16/1e-8: agreement to 1e-6 m/s².
        let m = test_model();
        let l = m.params().dimensions.l;
        let q = q0();
        let qd = Coordinates { alpha: 0.7, beta: -1.1, v_l: 0.02, v_p: -0.03 };
        let h = 1e-4;
        let at = |t: f64| Coordinates {
            alpha: q.alpha + qd.alpha * t,
            beta: q.beta + qd.beta * t,
            v_l: q.v_l + qd.v_l * t,
            v_p: q.v_p + qd.v_p * t,
        };
        for i in 0..8 {
            let b = PART_TERMS[i].bias(l, &q, &qd);
            let p = |t: f64| forward(&m, at(t), 0.0).unwrap().ground.parts[i];
            let (pp, p0, pm) = (p(h), p(0.0), p(-h));
            let fd = [(pp.x - 2.0 * p0.x + pm.x) / (h * h), (pp.z - 2.0 * p0.z + pm.z) / (h * h)];
            assert!((fd[0] - b[0]).abs() < 1e-6 && (fd[1] - b[1]).abs() < 1e-6, "part {i}: {fd:?} vs {b:?}");
        }
    }

    /// Potential energy of the pose relative to the stance sole, for
    /// the virtual-work check.
    fn potential(m: &ParallelogramModel, q: Coordinates, slope: f64, right: bool) -> f64 {
        let pose = forward(m, q, slope).unwrap();
        let origin = if right {
            pose.gravity.joint(crate::parallelogram::Joint::RightSole)
        } else {
            pose.gravity.joint(crate::parallelogram::Joint::LeftSole)
        };
        let masses = m.params().masses.to_array();
        pose.gravity.parts.iter().zip(&masses).map(|(p, mi)| mi * GRAVITY * (p.z - origin.z)).sum()
    }

    #[test]
    fn static_loads_are_the_gradient_of_the_potential() {
        // Q = ∂V/∂q with the stance foot fixed (virtual work), V from the
        // chain in the gravity frame; central differences, step 1e-6:
        // agreement to 1e-7 N·m | N.
        let m = test_model();
        let q = q0();
        let zero = Coordinates::default();
        for (contact, right) in [(Contact::Left, false), (Contact::Right, true)] {
            for slope in [0.0, 0.14, -0.14] {
                let e = loads(&m, &q, &zero, &zero, slope, contact).at_rest.to_array();
                let h = 1e-6;
                for (k, ek) in e.iter().enumerate() {
                    let mut a = [q.alpha, q.beta, q.v_l, q.v_p];
                    let mut b = a;
                    a[k] += h;
                    b[k] -= h;
                    let qa = Coordinates { alpha: a[0], beta: a[1], v_l: a[2], v_p: a[3] };
                    let qb = Coordinates { alpha: b[0], beta: b[1], v_l: b[2], v_p: b[3] };
                    let fd = (potential(&m, qa, slope, right) - potential(&m, qb, slope, right)) / (2.0 * h);
                    assert!((fd - ek).abs() < 1e-7, "{contact:?} slope {slope} q{k}: {fd} vs {ek}");
                }
            }
        }
    }

    #[test]
    fn hand_computed_loads_of_the_upright_pose() {
        // Legs vertical, flat, standing on the left foot: the left
        // actuator carries everything hung below point 3 in tension
        // (extending v_L lowers it: Q_vL < 0, a retracting force), the
        // right one pushes the right leg up at point 4, and the ankles hold no moment
        // (every CoG moves horizontally with α and β, gravity is vertical):
        //   Q_vL = −g (m_Z + m_H + m_UP + m_NP + m_CHP),  Q_vP = g (m_UP + m_NP + m_CHP),  Q_α = Q_β = 0.
        let m = ParallelogramModel::preset();
        let p = m.params();
        let d = p.dimensions;
        let q = Coordinates { alpha: 0.0, beta: 0.0, v_l: 0.05, v_p: 0.05 };
        let zero = Coordinates::default();
        let e = loads(&m, &q, &zero, &zero, 0.0, Contact::Left).at_rest;
        let ms = p.masses;
        let below_z = ms.z + ms.h + ms.u_p + ms.n_p + ms.ch_p;
        // Rounding only: 1e-12 N.
        assert!((e.v_l + GRAVITY * below_z).abs() < 1e-12, "{}", e.v_l);
        assert!((e.v_p - GRAVITY * (ms.u_p + ms.n_p + ms.ch_p)).abs() < 1e-12, "{}", e.v_p);
        assert!(e.alpha.abs() < 1e-12 && e.beta.abs() < 1e-12, "{e:?}");
        // Tilted by α = 0.3 on a +8° slope: the moment about the left
        // ankle pivot of the parts the lever carries, in the gravity
        // frame, by hand: τ_α = Σ m_i g (∂x_G/∂α) with x_G the horizontal
        // position: ∂x/∂α = −c_α l cos α in g0, ∂z/∂α = −c_α l sin α;
        // horizontal x_G = x cos s − z sin s.
        let (alpha, slope) = (0.3, 8f64.to_radians());
        let q = Coordinates { alpha, beta: 0.1, v_l: 0.05, v_p: 0.05 };
        let e = loads(&m, &q, &zero, &zero, slope, Contact::Left).at_rest;
        let above = ms.u_l + ms.z + ms.h + ms.u_p + ms.n_p + ms.ch_p;
        let lever_sum = above + 0.5 * ms.n_l;
        let (dx, dz) = (-d.l * alpha.cos(), -d.l * alpha.sin());
        // V = g Σ m z_G, z_G = x sin s + z cos s.
        let by_hand = GRAVITY * lever_sum * (dx * slope.sin() + dz * slope.cos());
        assert!((e.alpha - by_hand).abs() < 1e-12, "{} vs {by_hand}", e.alpha);
    }

    #[test]
    fn quasi_static_adds_the_inertia() {
        // A pure v_P acceleration with the left foot standing: the right
        // actuator's force grows by (m_UP + m_NP + m_CHP)·v̈_P exactly.
        let m = test_model();
        let ms = m.params().masses;
        let q = q0();
        let zero = Coordinates::default();
        let qdd = Coordinates { v_p: 0.5, ..zero };
        let r = loads(&m, &q, &zero, &qdd, 0.0, Contact::Left);
        let expected = (ms.u_p + ms.n_p + ms.ch_p) * 0.5;
        assert!((r.quasi_static.v_p - r.at_rest.v_p - expected).abs() < 1e-12);
    }

    #[test]
    fn double_support_balances_and_keeps_normals_non_negative() {
        // Ground forces sum to the weight (Newton); the normal forces are
        // ≥ 0; the efforts equal the left-stance ones minus J_Rᵀλ.
        let m = ParallelogramModel::preset();
        let total = m.params().masses.total();
        let zero = Coordinates::default();
        for (alpha, beta) in [(0.2, 0.2), (0.4, -0.3), (-0.3, 0.35)] {
            let q = Coordinates { alpha, beta, v_l: 0.05, v_p: 0.05 };
            let r = loads(&m, &q, &zero, &zero, 0.1, Contact::Double);
            let f = r.ground_force;
            let sum = [f[0][0] + f[1][0], f[0][1] + f[1][1]];
            let w = [-total * -GRAVITY * 0.1f64.sin(), total * GRAVITY * 0.1f64.cos()];
            assert!((sum[0] - w[0]).abs() < 1e-12 && (sum[1] - w[1]).abs() < 1e-12, "{sum:?} vs {w:?}");
            assert!(f[0][1] >= 0.0 && f[1][1] >= 0.0, "{f:?}");
            // At rest on a slope both feet need tan(slope) (no internal force).
            assert!((r.friction_needed - 0.1f64.tan()).abs() < 1e-12, "{}", r.friction_needed);
        }
    }
}
