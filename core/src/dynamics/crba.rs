//! The joint-space mass matrix `M(q)` by the composite-rigid-body algorithm
//! (CRBA; Featherstone, *Rigid Body Dynamics Algorithms*, 2008, §6.2).
//!
//! # Equation
//!
//! The equations of motion are `M(q) ν̇ + h(q, ν) = τ`, with `h` the
//! nonlinear effects (Coriolis, centrifugal, gravity): `h = RNEA(q, ν, 0)`
//! ([`crate::dynamics::rnea`]). Featherstone's CRBA (§6.2, eq 6.22 and
//! Table 6.2) writes `M_ij = S_iᵀ I^c_k S_j` for joints i, j on one path
//! from the base, `k` the deeper of the two, `S` the joints' motion
//! subspaces and `I^c_k` the composite spatial inertia of the subtree that
//! joint k moves; `M_ij = 0` when neither joint is an ancestor of the other.
//!
//! Here, as in the rest of `dynamics/`, every quantity is in **world axes**
//! and spatial vectors are taken **about the base origin `o₀`**, so no
//! coordinate transform is needed between bodies: a motion is `(ω, v)` with
//! `v` the velocity of the point of the body at `o₀`, a force `(n, f)` with
//! `n` the moment about `o₀`. Body b (mass `m`, CoM `c_b`, inertia about its
//! CoM `I_bʷ = R_b I_b R_bᵀ`, `c = c_b − o₀`) has the spatial inertia
//! ```text
//! I_b = [ I_bʷ − m [c]×²   m [c]× ]
//!       [ −m [c]×          m 1    ]
//! ```
//! and `I^c_b` is the sum over the subtree of b. The motion subspaces:
//! revolute joint of world axis `u` through `o_j`: `S = (u, (o_j − o₀) × u)`;
//! prismatic: `S = (0, u)`. A mimic joint's subspace, times its multiplier,
//! is added to its source's coordinate (Pinocchio 3 mimic joints).
//!
//! # Floating base
//!
//! With a floating base the generalised velocity is `ν = (v₀, ω₀, q̇)`: the
//! world-frame linear velocity of the base origin, the world-frame angular
//! velocity (the columns of [`crate::kinematics::com_jacobian`] and the
//! base motion of [`crate::dynamics::BaseMotion`]), then the joints. Their
//! subspaces are `(0, e_k)` and `(e_k, 0)`; the base's acceleration is the
//! classical `(a₀, ω̇₀)`, and the base rows of `M ν̇ + h` are the base
//! wrench of [`crate::dynamics::rnea_floating`]: force, then moment about
//! `o₀`, world axes. (Pinocchio's free-flyer block uses the base's local
//! axes and the spatial acceleration, so its base rows and columns differ
//! by the base rotation.)
//!
//! Units: kg (linear–linear block), kg·m (linear–angular), kg·m² (angular
//! and revolute blocks); a prismatic joint's entries in kg or kg·m.
//!
//! Checked (tests below) against columns of RNEA, `M e_i = RNEA(q, 0, e_i) −
//! RNEA(q, 0, 0)`, fixed and floating, on both presets, a model with a
//! prismatic joint and one with mimic joints, and for symmetry and positive
//! definiteness.

use crate::model::{Data, JointKind, Model};
use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3, Vector6};

/// Working memory of the CRBA for one [`Model`]: one composite inertia per
/// body (world axes, about the base origin). Sized once; calls allocate
/// nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct CrbaData {
    /// Composite spatial inertia of each body's subtree, `(ω, v)` ordering.
    pub composite: Vec<Matrix6<f64>>,
}

impl CrbaData {
    /// Scratch sized for `model`.
    pub fn new(model: &Model) -> CrbaData {
        CrbaData { composite: vec![Matrix6::zeros(); model.bodies().len()] }
    }
}

/// Body b's spatial inertia about `o0`, world axes.
fn spatial_inertia(model: &Model, data: &Data, b: usize, o0: &Vector3<f64>) -> Matrix6<f64> {
    let body = &model.bodies()[b];
    let r = data.body_placements[b].rotation.to_rotation_matrix();
    let inertia: Matrix3<f64> = r.matrix() * body.inertia * r.matrix().transpose();
    let cx = (data.body_coms[b].coords - o0).cross_matrix() * body.mass;
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&(inertia - cx * (data.body_coms[b].coords - o0).cross_matrix()));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&cx);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-cx));
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&(Matrix3::identity() * body.mass));
    out
}

/// A moving joint's motion subspace `(ω, v at o₀)`, world axes.
fn subspace(model: &Model, data: &Data, m: usize, o0: &Vector3<f64>) -> Vector6<f64> {
    let joint = &model.moving_joints()[m];
    let placement = &data.body_placements[joint.child];
    let u = placement.rotation * joint.axis.into_inner();
    let (w, v) = match joint.kind {
        JointKind::Revolute => (u, (placement.translation.vector - o0).cross(&u)),
        JointKind::Prismatic => (Vector3::zeros(), u),
    };
    Vector6::new(w.x, w.y, w.z, v.x, v.y, v.z)
}

/// The base's six subspaces in the order `v₀x, v₀y, v₀z, ω₀x, ω₀y, ω₀z`.
fn base_subspace(k: usize) -> Vector6<f64> {
    let mut s = Vector6::zeros();
    s[if k < 3 { 3 + k } else { k - 3 }] = 1.0;
    s
}

/// Writes the mass matrix at the placements of the last forward-kinematics
/// call into `out`: `nq × nq` for a fixed base (`floating == false`), or
/// `(6 + nq)²` with the base's `(v₀, ω₀)` first (module doc). Allocates
/// nothing.
///
/// # Panics
/// If `out` has the wrong size or `crba` was made for another model: caller
/// bugs.
pub fn mass_matrix_to(model: &Model, data: &Data, crba: &mut CrbaData, floating: bool, out: &mut DMatrix<f64>) {
    let off = if floating { 6 } else { 0 };
    let n = off + model.nq();
    assert_eq!(out.shape(), (n, n), "out is {:?}, the model needs {n} × {n}", out.shape());
    assert_eq!(crba.composite.len(), model.bodies().len(), "CRBA data was made for another model");
    let o0 = data.body_placements[0].translation.vector;
    for (b, composite) in crba.composite.iter_mut().enumerate() {
        *composite = spatial_inertia(model, data, b, &o0);
    }
    for b in (1..model.bodies().len()).rev() {
        if let Some(p) = model.bodies()[b].parent {
            let child = crba.composite[b];
            crba.composite[p] += child;
        }
    }
    out.fill(0.0);
    let joints = model.moving_joints();
    for (m, joint) in joints.iter().enumerate() {
        let cm = model.coordinate(m);
        let f = crba.composite[joint.child] * subspace(model, data, m, &o0) * cm.multiplier;
        // Joint m with itself and with every joint above it on its path.
        let mut ancestor = Some(m);
        while let Some(a) = ancestor {
            let ca = model.coordinate(a);
            let value = subspace(model, data, a, &o0).dot(&f) * ca.multiplier;
            out[(off + ca.index, off + cm.index)] += value;
            if a != m {
                out[(off + cm.index, off + ca.index)] += value;
            }
            ancestor = model.parent_joint(joints[a].parent);
        }
        if floating {
            for k in 0..6 {
                let value = base_subspace(k).dot(&f);
                out[(k, off + cm.index)] += value;
                out[(off + cm.index, k)] += value;
            }
        }
    }
    if floating {
        let whole = crba.composite[0];
        for i in 0..6 {
            for k in 0..6 {
                out[(i, k)] = base_subspace(i).dot(&(whole * base_subspace(k)));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::STANDARD_GRAVITY as G;
    use crate::dynamics::motion::tests::{SmoothMotion, telescopic_biped};
    use crate::dynamics::{BaseMotion, RneaData, rnea_fixed, rnea_floating};
    use crate::kinematics::forward_kinematics;
    use crate::model::presets::{PRESETS, preset};
    use nalgebra::Isometry3;

    fn models() -> Vec<Model> {
        let mut all: Vec<Model> = PRESETS.iter().map(|p| preset(p.id).unwrap().clone()).collect();
        all.push(telescopic_biped());
        // A model with mimic joints (Pinocchio 3 mimic joints): M is on the
        // independent coordinates, a mimic's subspace folded into its source's.
        let feet = [crate::model::Side::Left, crate::model::Side::Right].map(|side| crate::model::urdf::UrdfFoot {
            side,
            link: format!("{}_sole", if side == crate::model::Side::Left { "l" } else { "r" }),
            sole: None,
        });
        let urdf = include_str!("../../../tests/data/biped12_mimic.urdf");
        let (mimic, _) =
            crate::model::urdf::import(urdf, &feet, None, &crate::model::urdf::TEST_CAPS, &Default::default()).unwrap();
        assert!(mimic.has_mimic_joints());
        all.push(mimic);
        all
    }

    /// `RNEA(q, v, a)` as one vector: the base wrench `(f, n)` first when
    /// floating, then the joints.
    fn rnea_vector(model: &Model, base: Option<&BaseMotion>, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        let (mut data, mut rnea) = (Data::new(model), RneaData::new(model));
        let mut tau = vec![0.0; model.nq()];
        match base {
            None => {
                rnea_fixed(model, &mut data, &mut rnea, q, qd, qdd, G, &mut tau);
                tau
            }
            Some(b) => {
                let w = rnea_floating(model, &mut data, &mut rnea, b, q, qd, qdd, G, &[], &mut tau);
                w.force.iter().chain(w.moment.iter()).copied().chain(tau).collect()
            }
        }
    }

    /// Column i of M is `RNEA(q, 0, e_i) − RNEA(q, 0, 0)` (the equations of
    /// motion are linear in the acceleration), fixed base and floating
    /// (there `e_i` is a unit classical base acceleration for i < 6), at
    /// several states of a smooth motion, on both presets, a model with a
    /// prismatic joint and one with mimic joints (`biped12_mimic.urdf`). M
    /// is symmetric to round-off and positive definite (its Cholesky
    /// factorisation exists). Tolerance 1e-9 on entries of
    /// order 0.01–100 (kg, kg·m, kg·m²): the two routes share no code past
    /// forward kinematics, and their round-off is ~1e-13; an error in a
    /// lever arm or a subspace shows at 1e-3 or more.
    #[test]
    fn columns_are_rnea_differences_and_m_is_symmetric_positive_definite() {
        for model in models() {
            let smooth = SmoothMotion::new(&model);
            let nq = model.nq();
            let mut crba = CrbaData::new(&model);
            let mut data = Data::new(&model);
            for t in [0.1, 0.8, 1.7] {
                let (q, _, _) = smooth.joints(t);
                let pose = smooth.base(t).placement;
                for floating in [false, true] {
                    let off = if floating { 6 } else { 0 };
                    let n = off + nq;
                    let placement = if floating { pose } else { Isometry3::identity() };
                    forward_kinematics(&model, &mut data, &placement, &q);
                    let mut m = DMatrix::zeros(n, n);
                    mass_matrix_to(&model, &data, &mut crba, floating, &mut m);
                    let zero = vec![0.0; nq];
                    let still = BaseMotion::at_rest(placement);
                    let base = floating.then_some(&still);
                    let bias = rnea_vector(&model, base, &q, &zero, &zero);
                    for i in 0..n {
                        let mut qdd = vec![0.0; nq];
                        let mut b = still;
                        if i < off {
                            if i < 3 {
                                b.linear_acceleration[i] = 1.0;
                            } else {
                                b.angular_acceleration[i - 3] = 1.0;
                            }
                        } else {
                            qdd[i - off] = 1.0;
                        }
                        let with = rnea_vector(&model, floating.then_some(&b), &q, &zero, &qdd);
                        for r in 0..n {
                            let want = with[r] - bias[r];
                            let got = m[(r, i)];
                            assert!(
                                (got - want).abs() < 1e-9,
                                "{} t {t} floating {floating}: M[{r}, {i}] = {got}, RNEA gives {want}",
                                model.name()
                            );
                        }
                    }
                    assert!((&m - m.transpose()).amax() < 1e-12 * m.amax().max(1.0), "{}: not symmetric", model.name());
                    assert!(
                        m.clone().cholesky().is_some(),
                        "{} floating {floating}: not positive definite",
                        model.name()
                    );
                    if floating {
                        let mass = model.total_mass();
                        for k in 0..3 {
                            assert!((m[(k, k)] - mass).abs() < 1e-12 * mass, "the linear block is the total mass");
                        }
                    }
                }
            }
        }
    }
}
