//! Forward kinematics: every body frame in the world.
//!
//! With the base placement `oM0` given, each body's placement is
//! `oMb = oM_parent · placement_j · motion_j(q_j)` for its parent joint j,
//! in one pass from the base outwards (bodies are topologically ordered).
//! The motion is `Rot(axis, q)` for a revolute joint and
//! `Trans(axis · q)` for a prismatic one. Every moving joint is placed, a
//! mimic joint at its expanded position `multiplier · q[source] + offset`
//! (Pinocchio 3 mimic joints; [`crate::model`]). Positions in metres, angles in
//! radians. Results land in [`Data::body_placements`] and
//! [`Data::body_coms`]; nothing is allocated.

use crate::model::{Data, Joint, JointKind, Model};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};

/// The transform a joint applies at coordinate `q` \[rad | m\].
pub fn joint_motion(joint: &Joint, q: f64) -> Isometry3<f64> {
    match joint.kind {
        JointKind::Revolute => {
            Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&joint.axis, q))
        }
        JointKind::Prismatic => {
            Isometry3::from_parts(Translation3::from(joint.axis.into_inner() * q), UnitQuaternion::identity())
        }
    }
}

/// Places every body of `model` in the world for base placement `base`
/// and joint coordinates `q` (length `model.nq()`), writing
/// `data.body_placements` and `data.body_coms`.
///
/// # Panics
/// If `q.len() != model.nq()` or `data` was made for another model: both
/// are caller bugs, not input errors (the API builds `q` from the model).
pub fn forward_kinematics(model: &Model, data: &mut Data, base: &Isometry3<f64>, q: &[f64]) {
    assert_eq!(q.len(), model.nq(), "q has {} entries, the model {} joints", q.len(), model.nq());
    assert_eq!(data.body_placements.len(), model.bodies().len(), "data was made for another model");
    let bodies = model.bodies();
    data.body_placements[0] = *base;
    data.body_coms[0] = base * Point3::from(bodies[0].com);
    for (m, joint) in model.moving_joints().iter().enumerate() {
        let b = joint.child;
        let position = model.coordinate(m).position(q);
        let placement = data.body_placements[joint.parent] * joint.placement * joint_motion(joint, position);
        data.body_placements[b] = placement;
        data.body_coms[b] = placement * Point3::from(bodies[b].com);
    }
}
