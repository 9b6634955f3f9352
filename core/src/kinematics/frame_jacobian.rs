//! The Jacobian of a named frame (a sole, a sensor).
//!
//! For a frame F fixed to body b, with world origin `p` after
//! [`crate::kinematics::forward_kinematics`], the Jacobian `J` (6 × (6 + nq))
//! maps `[v; ω; q̇]` to the frame's spatial velocity `[ṗ; ω_F]`, both in the
//! world frame (Pinocchio's `LOCAL_WORLD_ALIGNED`). The columns are those of
//! [`crate::kinematics::com_jacobian`]: the base's linear velocity v (of its
//! origin `p₀`) and angular velocity ω, both in the world, then one column per
//! joint. Column by column:
//! - base linear: `[I; 0]`;
//! - base angular: `[−[p − p₀]×; I]` (ω × (p − p₀) and ω itself);
//! - revolute joint j on the path from the base to b, world axis `a` through
//!   its child frame origin `o`: `[a × (p − o); a]`;
//! - prismatic joint on the path: `[a; 0]`;
//! - every other joint: 0 (it does not move the frame);
//! - a mimic joint's column, times its multiplier, is added to its
//!   source's (Pinocchio 3 mimic joints).
//!
//! Units: m/(m/s) and rad/(rad/s) (dimensionless) for the base linear and
//! angular columns, m/rad and rad/rad for a revolute joint, m/m for a
//! prismatic one. Tested against central finite differences of the frame
//! placement on both presets.

use crate::model::{Data, JointKind, Model};
use nalgebra::{Dim, Matrix, Matrix3, Matrix6xX, StorageMut, U6, Vector3};

/// Writes the Jacobian of frame `frame` (an index into [`Model::frames`]) into
/// `out` (6 × (6 + nq)): rows 0–2 the linear velocity of the frame origin and
/// rows 3–5 its angular velocity, both in the world frame; columns as
/// [`Data::com_jacobian`]. Uses the body placements of the last
/// forward-kinematics call; allocates nothing.
///
/// # Panics
/// If `frame` is not a frame of `model` or `out` is not 6 × (6 + nq): both
/// are caller bugs (frame indices come from the model).
pub fn frame_jacobian_to(model: &Model, data: &Data, frame: usize, out: &mut Matrix6xX<f64>) {
    let f = &model.frames()[frame];
    let p = (data.body_placements[f.body] * f.placement).translation.vector;
    point_jacobian_to(model, data, f.body, &p, out);
}

/// The Jacobian of the point of body `body` (an index into
/// [`Model::bodies`]) at world position `p`, rows and columns as
/// [`frame_jacobian_to`]: with `p` the body origin, the Jacobian of the
/// link frame. Allocates nothing.
///
/// # Panics
/// If `body` is not a body of `model` or `out` is not 6 × (6 + nq).
pub fn point_jacobian_to(model: &Model, data: &Data, body: usize, p: &Vector3<f64>, out: &mut Matrix6xX<f64>) {
    assert_eq!(out.ncols(), 6 + model.nq(), "out has {} columns, the model needs 6 + {}", out.ncols(), model.nq());
    let p = *p;
    out.fill(0.0);
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
    let r = p - data.body_placements[0].translation.vector;
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-r.cross_matrix()));
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&Matrix3::identity());
    let joints = model.moving_joints();
    let mut body = body;
    while let Some(m) = model.parent_joint(body) {
        let joint = &joints[m];
        let c = model.coordinate(m);
        let placement = &data.body_placements[joint.child];
        let axis = placement.rotation * joint.axis.into_inner();
        let (linear, angular) = match joint.kind {
            JointKind::Revolute => (axis.cross(&(p - placement.translation.vector)), axis),
            JointKind::Prismatic => (axis, Vector3::zeros()),
        };
        let mut target = out.fixed_view_mut::<3, 1>(0, 6 + c.index);
        target += linear * c.multiplier;
        let mut target = out.fixed_view_mut::<3, 1>(3, 6 + c.index);
        target += angular * c.multiplier;
        body = joint.parent;
    }
}

/// Writes the columns of [`frame_jacobian_to`] for the joints `joints` only,
/// in that order, into `out` (6 × `joints.len()`, e.g. a stack `Matrix6` for
/// a six-joint leg): the hot path of the CoM IK, which needs a leg's square
/// block and nothing else. A joint not on the path from the base to the
/// frame's body gets a zero column. The joints are independent joints
/// (indices into [`Model::joints`]) on a path with no mimic joint (a leg's:
/// the model builder refuses mimic joints on legs).
///
/// # Panics
/// If `frame` or a joint index is out of range, or `out` has not
/// `joints.len()` columns (caller bugs).
pub fn frame_jacobian_columns_to<C: Dim, S: StorageMut<f64, U6, C>>(
    model: &Model,
    data: &Data,
    frame: usize,
    joints: &[usize],
    out: &mut Matrix<f64, U6, C, S>,
) {
    assert_eq!(out.ncols(), joints.len(), "out has {} columns for {} joints", out.ncols(), joints.len());
    let f = &model.frames()[frame];
    let p = (data.body_placements[f.body] * f.placement).translation.vector;
    let all = model.joints();
    for (k, &j) in joints.iter().enumerate() {
        let joint = &all[j];
        // On the path iff the joint's child is the frame's body or one of its ancestors.
        let mut body = Some(f.body);
        while let Some(b) = body.filter(|&b| b > joint.child) {
            body = model.bodies()[b].parent;
        }
        let mut column = out.column_mut(k);
        if body != Some(joint.child) {
            column.fill(0.0);
            continue;
        }
        let placement = &data.body_placements[joint.child];
        let axis = placement.rotation * joint.axis.into_inner();
        let (linear, angular) = match joint.kind {
            JointKind::Revolute => (axis.cross(&(p - placement.translation.vector)), axis),
            JointKind::Prismatic => (axis, Vector3::zeros()),
        };
        column.fixed_rows_mut::<3>(0).copy_from(&linear);
        column.fixed_rows_mut::<3>(3).copy_from(&angular);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::forward_kinematics;
    use crate::model::presets::{PRESETS, preset};
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};

    /// Central differences with step h = 1e-5 have truncation error
    /// O(h² · |p‴|) ≈ 1e-10 for a leg of about 1 m and round-off ≈ 1e-16 / h
    /// ≈ 1e-11: 1e-6 leaves ample margin while catching any wrong sign or
    /// lever arm (those are O(0.1)).
    #[test]
    fn sole_jacobians_match_central_finite_differences_on_both_presets() {
        let h = 1e-5;
        for p in PRESETS {
            let m = preset(p.id).unwrap();
            let mut d = Data::new(m);
            let q: Vec<f64> = (0..m.nq()).map(|i| 0.4 * ((i as f64) * 1.3 + 0.2).sin()).collect();
            let base = Isometry3::from_parts(
                Translation3::new(0.2, 0.1, 0.8),
                UnitQuaternion::from_euler_angles(-0.1, 0.15, 0.7),
            );
            let mut jac = Matrix6xX::zeros(6 + m.nq());
            for foot in m.feet() {
                forward_kinematics(m, &mut d, &base, &q);
                frame_jacobian_to(m, &d, foot.sole_frame, &mut jac);
                let mut worst: f64 = 0.0;
                for k in 0..6 + m.nq() {
                    let mut placed = |s: f64| {
                        let mut q2 = q.clone();
                        let mut b2 = base;
                        match k {
                            0..=2 => b2.translation.vector[k] += s,
                            3..=5 => {
                                b2.rotation = UnitQuaternion::from_scaled_axis(Vector3::ith(k - 3, s)) * b2.rotation
                            }
                            _ => q2[k - 6] += s,
                        }
                        forward_kinematics(m, &mut d, &b2, &q2);
                        d.frame_placement(m, foot.sole_frame)
                    };
                    let (plus, minus) = (placed(h), placed(-h));
                    let linear = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
                    // World-frame angular velocity: log(R₊ R₋ᵀ) / 2h.
                    let angular = (plus.rotation * minus.rotation.inverse()).scaled_axis() / (2.0 * h);
                    let column = jac.column(k);
                    worst = worst
                        .max((linear - column.fixed_rows::<3>(0)).norm())
                        .max((angular - column.fixed_rows::<3>(3)).norm());
                }
                assert!(worst < 1e-6, "{} {:?}: worst column error {worst:e}", p.id, foot.side);
            }
        }
    }

    /// The column subset equals the full Jacobian's columns exactly (same
    /// arithmetic), zero for joints off the path.
    #[test]
    fn the_column_subset_equals_the_full_jacobian_columns() {
        for p in PRESETS {
            let m = preset(p.id).unwrap();
            let mut d = Data::new(m);
            let q: Vec<f64> = (0..m.nq()).map(|i| 0.3 * ((i as f64) * 0.9).cos()).collect();
            forward_kinematics(m, &mut d, &Isometry3::translation(0.1, 0.0, 0.9), &q);
            let mut full = Matrix6xX::zeros(6 + m.nq());
            let all: Vec<usize> = (0..m.nq()).collect();
            let mut part = Matrix6xX::zeros(m.nq());
            for foot in m.feet() {
                frame_jacobian_to(m, &d, foot.sole_frame, &mut full);
                frame_jacobian_columns_to(m, &d, foot.sole_frame, &all, &mut part);
                assert_eq!(part, full.columns(6, m.nq()), "{} {:?}", p.id, foot.side);
                let leg = &m.leg(foot.side).unwrap().joints;
                let mut square = nalgebra::Matrix6::zeros();
                frame_jacobian_columns_to(m, &d, foot.sole_frame, leg, &mut square);
                for (k, &j) in leg.iter().enumerate() {
                    assert_eq!(square.column(k), full.column(6 + j));
                }
            }
        }
    }

    /// The other leg's joints do not move a sole: their columns are exactly
    /// zero (not just small), and the leg's own columns are not.
    #[test]
    fn only_the_path_from_the_base_contributes() {
        let m = preset("forrest").unwrap();
        let mut d = Data::new(m);
        let q: Vec<f64> = (0..m.nq()).map(|i| 0.1 * i as f64).collect();
        forward_kinematics(m, &mut d, &Isometry3::translation(0.0, 0.0, 0.9), &q);
        let mut jac = Matrix6xX::zeros(6 + m.nq());
        for (foot, other) in m.feet().iter().zip(m.legs().iter().rev()) {
            frame_jacobian_to(m, &d, foot.sole_frame, &mut jac);
            for &j in &other.joints {
                assert_eq!(jac.column(6 + j).norm(), 0.0, "joint {j} moves the {:?} sole", foot.side);
            }
            for &j in &m.leg(foot.side).unwrap().joints {
                assert!(jac.column(6 + j).norm() > 1e-3, "joint {j} does not move the {:?} sole", foot.side);
            }
        }
    }
}
