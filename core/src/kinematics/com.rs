//! Whole-body centre of mass and its Jacobian.
//!
//! Centre of mass: `c = Σ m_b c_b / M` over all bodies, accumulated per
//! subtree in one backward pass (children before parents), which also gives
//! each subtree's mass `M_s` and first moment `Σ m c`.
//!
//! Jacobian `J` with `ċ = J [v; ω; q̇]`, where v and ω are the base's linear
//! and angular velocity in the world frame (the base origin moving with v):
//! - base linear columns: the identity;
//! - base angular columns: `ω × (c − p₀)`, i.e. `−[c − p₀]×`;
//! - revolute joint j with world axis `a` through the child frame origin
//!   `p`: only its subtree moves, so the column is `(M_s / M) a × (c_s − p)`;
//! - prismatic joint: `(M_s / M) a`;
//! - a mimic joint's column, times its multiplier, is added to its
//!   source's (`J_source += multiplier · J_mimic`, Pinocchio 3 mimic
//!   joints), as `q̇_mimic = multiplier · q̇_source`.
//!
//! Units: m per (m/s), m per rad. Tested against central finite
//! differences of [`center_of_mass`].

use crate::model::{Data, JointKind, Model};
use nalgebra::{Matrix3, Point3};

/// Computes the whole-body centre of mass \[m, world\] from the last
/// forward-kinematics call, storing it and the subtree masses and moments
/// in `data`.
pub fn center_of_mass(model: &Model, data: &mut Data) -> Point3<f64> {
    let bodies = model.bodies();
    for (b, body) in bodies.iter().enumerate() {
        data.subtree_mass[b] = body.mass;
        data.subtree_moment[b] = data.body_coms[b].coords * body.mass;
    }
    for b in (1..bodies.len()).rev() {
        if let Some(p) = bodies[b].parent {
            data.subtree_mass[p] += data.subtree_mass[b];
            let moment = data.subtree_moment[b];
            data.subtree_moment[p] += moment;
        }
    }
    data.com = Point3::from(data.subtree_moment[0] / data.subtree_mass[0]);
    data.com
}

/// Fills `data.com_jacobian` (3 × (6 + nq)) from the last
/// [`center_of_mass`] call.
pub fn com_jacobian(model: &Model, data: &mut Data) {
    let total = data.subtree_mass[0];
    let base_origin = data.body_placements[0].translation.vector;
    let r = data.com.coords - base_origin;
    let jac = &mut data.com_jacobian;
    jac.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
    jac.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-r.cross_matrix()));
    jac.columns_mut(6, model.nq()).fill(0.0);
    for (m, joint) in model.moving_joints().iter().enumerate() {
        let b = joint.child;
        let c = model.coordinate(m);
        let placement = &data.body_placements[b];
        let axis = placement.rotation * joint.axis.into_inner();
        let column = match joint.kind {
            JointKind::Revolute => {
                let lever = data.subtree_moment[b] - placement.translation.vector * data.subtree_mass[b];
                axis.cross(&lever) / total
            }
            JointKind::Prismatic => axis * (data.subtree_mass[b] / total),
        };
        let mut target = jac.fixed_view_mut::<3, 1>(0, 6 + c.index);
        target += column * c.multiplier;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::forward_kinematics;
    use crate::model::presets::{PRESETS, preset};
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

    fn com_at(model: &Model, data: &mut Data, base: &Isometry3<f64>, q: &[f64]) -> Vector3<f64> {
        forward_kinematics(model, data, base, q);
        center_of_mass(model, data).coords
    }

    /// Central differences with step h have error O(h²·c‴) ≈ 1e-10 here, and
    /// round-off ≈ 1e-16 / h ≈ 1e-11: 1e-6 leaves three orders of margin.
    #[test]
    fn com_jacobian_matches_central_finite_differences() {
        let h = 1e-5;
        for p in PRESETS {
            let m = preset(p.id).unwrap();
            let mut d = Data::new(m);
            let q: Vec<f64> = (0..m.nq()).map(|i| 0.3 * ((i as f64) * 1.7).sin()).collect();
            let base = Isometry3::from_parts(
                Translation3::new(0.1, -0.2, 0.9),
                UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3),
            );
            forward_kinematics(m, &mut d, &base, &q);
            center_of_mass(m, &mut d);
            com_jacobian(m, &mut d);
            let jac = d.com_jacobian.clone();
            let mut worst: f64 = 0.0;
            for k in 0..6 + m.nq() {
                let perturbed = |s: f64, d: &mut Data| {
                    let mut q2 = q.clone();
                    let mut b2 = base;
                    match k {
                        0..=2 => b2.translation.vector[k] += s,
                        3..=5 => {
                            // A world-frame rotation about the base origin.
                            let w = UnitQuaternion::from_scaled_axis(Vector3::ith(k - 3, s));
                            b2.rotation = w * b2.rotation;
                        }
                        _ => q2[k - 6] += s,
                    }
                    com_at(m, d, &b2, &q2)
                };
                let fd = (perturbed(h, &mut d) - perturbed(-h, &mut d)) / (2.0 * h);
                worst = worst.max((fd - jac.column(k)).norm());
            }
            assert!(worst < 1e-6, "{}: worst column error {worst:e}", p.id);
        }
    }
}
