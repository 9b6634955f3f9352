//! Every way a dynamics or kinematics primitive request (RNEA, mass matrix,
//! Jacobian) can be wrong gets a 422
//! problem pointing at the field — through core, the HTTP server and the
//! WASM bundle alike.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_tests::{Rejection, assert_rejections};
use serde_json::json;

#[test]
fn every_dynamics_rejection_points_at_its_field_on_all_three_paths() {
    let forrest = json!({"preset": "forrest"});
    let cases: Vec<Rejection> = vec![
        ("rnea: no states", "rnea", json!({"robot": forrest, "states": []}), "/states"),
        ("rnea: states missing", "rnea", json!({"robot": forrest}), "/states"),
        ("rnea: unknown preset", "rnea", json!({"robot": {"preset": "atlas"}, "states": [{}]}), "/robot/preset"),
        (
            "rnea: gravity too big",
            "rnea",
            json!({"robot": forrest, "gravity_mps2": 101.0, "states": [{}]}),
            "/gravity_mps2",
        ),
        (
            "rnea: negative gravity",
            "rnea",
            json!({"robot": forrest, "gravity_mps2": -1.0, "states": [{}]}),
            "/gravity_mps2",
        ),
        ("rnea: bad base kind", "rnea", json!({"robot": forrest, "base": "flying", "states": [{}]}), "/base"),
        (
            "rnea: unknown joint position",
            "rnea",
            json!({"robot": forrest, "states": [{}, {"joint_positions": {"elbow": 0.1}}]}),
            "/states/1/joint_positions/elbow",
        ),
        (
            "rnea: unknown joint velocity",
            "rnea",
            json!({"robot": forrest, "states": [{"joint_velocities": {"elbow": 0.1}}]}),
            "/states/0/joint_velocities/elbow",
        ),
        (
            "rnea: a string acceleration",
            "rnea",
            json!({"robot": forrest, "states": [{"joint_accelerations": {"l_knee": "fast"}}]}),
            "/states/0/joint_accelerations/l_knee",
        ),
        (
            "rnea: a moving fixed base",
            "rnea",
            json!({"robot": forrest, "states": [{"base_motion": {"linear_velocity_mps": [1.0, 0.0, 0.0]}}]}),
            "/states/0/base_motion",
        ),
        (
            "rnea: two orientations",
            "rnea",
            json!({"robot": forrest, "base": "floating",
                   "states": [{"base_motion": {"rpy_rad": [0.0, 0.0, 0.0], "quat_xyzw": [0.0, 0.0, 0.0, 1.0]}}]}),
            "/states/0/base_motion/quat_xyzw",
        ),
        (
            "rnea: not a unit quaternion",
            "rnea",
            json!({"robot": forrest, "base": "floating", "states": [{"base_motion": {"quat_xyzw": [0.0, 0.0, 0.0, 0.0]}}]}),
            "/states/0/base_motion/quat_xyzw",
        ),
        (
            "rnea: a short velocity",
            "rnea",
            json!({"robot": forrest, "base": "floating", "states": [{"base_motion": {"angular_velocity_radps": [0.0, 1.0]}}]}),
            "/states/0/base_motion/angular_velocity_radps",
        ),
        (
            "rnea: a wrench on no link",
            "rnea",
            json!({"robot": forrest, "states": [{"external_wrenches": [{"link": "moon", "force_n": [0.0, 0.0, 1.0]}]}]}),
            "/states/0/external_wrenches/0/link",
        ),
        (
            "rnea: a wrench without force",
            "rnea",
            json!({"robot": forrest, "states": [{"external_wrenches": [{"link": "l_sole"}]}]}),
            "/states/0/external_wrenches/0/force_n",
        ),
        (
            "rnea: an unknown state field",
            "rnea",
            json!({"robot": forrest, "states": [{"q": {"l_knee": 0.1}}]}),
            "/states/0/q",
        ),
        ("mass-matrix: no states", "mass_matrix", json!({"robot": forrest, "states": []}), "/states"),
        (
            "mass-matrix: an acceleration",
            "mass_matrix",
            json!({"robot": forrest, "base": "floating",
                   "states": [{"base_motion": {"angular_acceleration_radps2": [0.0, 1.0, 0.0]}}]}),
            "/states/0/base_motion/angular_acceleration_radps2",
        ),
        (
            "mass-matrix: joint accelerations are not a field",
            "mass_matrix",
            json!({"robot": forrest, "states": [{"joint_accelerations": {"l_knee": 1.0}}]}),
            "/states/0/joint_accelerations",
        ),
        (
            "mass-matrix: unknown joint",
            "mass_matrix",
            json!({"robot": forrest, "states": [{"joint_positions": {"elbow": 1.0}}]}),
            "/states/0/joint_positions/elbow",
        ),
        (
            "mass-matrix: gravity",
            "mass_matrix",
            json!({"robot": forrest, "gravity_mps2": 1e9, "states": [{}]}),
            "/gravity_mps2",
        ),
        ("jacobian: no link", "jacobian", json!({"robot": forrest, "states": [{}]}), "/link"),
        ("jacobian: unknown link", "jacobian", json!({"robot": forrest, "link": "moon", "states": [{}]}), "/link"),
        ("jacobian: no states", "jacobian", json!({"robot": forrest, "link": "l_sole", "states": []}), "/states"),
        (
            "jacobian: bad reference frame",
            "jacobian",
            json!({"robot": forrest, "link": "l_sole", "reference": "pelvis", "states": [{}]}),
            "/reference",
        ),
        (
            "jacobian: a pose for a fixed base",
            "jacobian",
            json!({"robot": forrest, "link": "l_sole", "states": [{"base_pose": {"xyz_m": [0.0, 0.0, 1.0]}}]}),
            "/states/0/base_pose",
        ),
        (
            "jacobian: not a unit quaternion",
            "jacobian",
            json!({"robot": forrest, "link": "l_sole", "base": "floating",
                   "states": [{"base_pose": {"quat_xyzw": [1.0, 1.0, 0.0, 0.0]}}]}),
            "/states/0/base_pose/quat_xyzw",
        ),
    ];
    assert_rejections(&cases);
}
