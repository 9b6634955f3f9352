//! FORREST (Zhu & Thomas, *Mechanical Design of a Biped Robot
//! FORREST and an Extended Capture-Point-Based Walking Pattern Generator*,
//! Robotics 2023, 12, 82).
//!
//! Source of every number:
//! - **Table 4** (kinematic and dynamic parameters): the per-link
//!   transforms `T_i^p`, masses, CoM offsets `r` and diagonal inertias
//!   `I_d`. Each link frame is `T_parent · T_i^p · Rz(q_i)`: every joint
//!   rotates about its own z axis, so every joint axis here is z.
//! - **Table 2**: the joints' maximum torque \[N·m\] and speed \[rpm\],
//!   converted to rad/s (× 2π/60) for the velocity limits.
//!
//! Readings and assumptions (all readings of the papers: docs/papers.md):
//! - Links 1–6 of Table 4 are the floating base (three translations and
//!   three rotations). gaitlab's free-floating base replaces links 1–5 and
//!   link 6 becomes the base link `base`, with x forward, y left, z up.
//!   (Multiplied out, Table 4's fixed rotations of links 1–6 give Rz(π)
//!   relative to the paper's frame 0, so the paper's frame 0 has x
//!   pointing backwards; the legs' ±0.12 m offsets along the base's y and
//!   the foot CoM 0.01 m ahead of the ankle fit x forward in the base.)
//! - `T_trans([0, 0, -0.405])` of links 10/11 and 16/17 is read as 0.405 m
//!   along the parent's **−x** axis, which points straight down at the
//!   zero pose; read literally the knee would sit 0.405 m sideways on the
//!   hip axis. Table 1's 405 mm thigh and calf and the CoM offsets
//!   `[-0.21 0 0]`, `[-0.17 0 0]` agree with −x.
//! - The right leg's transforms equal the left leg's but for the sign of
//!   the hip offset: its joint axes are not mirrored, as printed.
//! - Products of inertia are not given: taken as 0. Links 10 and 16 have
//!   different printed inertias (0.1 vs 0.01): used as printed.
//! - Masses sum to 32.51 kg; Table 1's 35.1 kg includes the knee and ankle
//!   drive systems, which Table 4 leaves out. Table 4 is the model.
//! - Joint axes at the zero pose, in the base frame: hip yaw +z, hip roll
//!   −x, hip pitch −y, knee −y, ankle pitch −y, ankle roll +x. With the
//!   pitch axes along −y a positive hip-pitch angle swings the leg
//!   forward, knee flexion is a **negative** angle, and a positive ankle
//!   pitch lifts the toes.
//! - **Position limits** are not published; chosen as a human-like range:
//!   hip yaw ±0.8, hip roll ±0.5, hip pitch −0.6…1.6, knee −2.2…0,
//!   ankle pitch ±0.8 (Zhu & Thomas 2023's 0.2 m steps at a 0.70 m CoM need
//!   0.75), ankle roll ±0.4 rad.
//! - **Sole** (the paper gives only the 105 mm foot height of Table 1):
//!   the sole frame is 0.105 m below the ankle axes along the foot link's
//!   −x (down), oriented like the base at the zero pose (x forward, z up);
//!   the sole is a 0.24 m × 0.12 m rectangle from 0.09 m behind to 0.15 m
//!   ahead of the ankle, with the ankle above its lateral centre. FORREST's
//!   sprung toe and heel (Fig. 6) are treated as rigid.

use super::{diag, rot_x, rot_y, trans};
use crate::model::{FootSpec, JointKind, JointLimits, JointSpec, LinkSpec, Model, ModelBuilder, Side};
use nalgebra::{Isometry3, Point2, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

/// Lateral offset of each hip from the base origin \[m\] (Table 4, links 7/13).
pub const HIP_OFFSET_Y: f64 = 0.12;
/// Thigh and calf length \[m\] (Table 4, links 10/11 and 16/17; Table 1).
pub const SEGMENT_LENGTH: f64 = 0.405;
/// Ankle axes to sole \[m\] (Table 1, foot height).
pub const FOOT_HEIGHT: f64 = 0.105;

/// rpm → rad/s.
fn rpm(n: f64) -> f64 {
    n * 2.0 * PI / 60.0
}

/// One row of Table 4 for a leg link, plus the joint data of Table 2.
struct Row {
    joint: &'static str,
    link: &'static str,
    transform: Isometry3<f64>,
    mass: f64,
    com: [f64; 3],
    inertia: [f64; 3],
    /// Position limits \[rad\] (chosen; see the module doc).
    range: (f64, f64),
    /// Table 2: max torque \[N·m\] and max speed \[rpm\].
    torque: f64,
    speed_rpm: f64,
}

fn leg_rows(side: Side) -> [Row; 6] {
    let (y, calf_inertia) = match side {
        Side::Left => (HIP_OFFSET_Y, [0.0, 0.1, 0.1]),
        Side::Right => (-HIP_OFFSET_Y, [0.0, 0.01, 0.01]),
    };
    [
        Row {
            joint: "hip_yaw",
            link: "hip_yaw_link",
            transform: trans(0.0, y, 0.0),
            mass: 2.26,
            com: [-0.13, 0.0, 0.02],
            inertia: [0.01, 0.06, 0.05],
            range: (-0.8, 0.8),
            torque: 120.0,
            speed_rpm: 31.9,
        },
        Row {
            joint: "hip_roll",
            link: "hip_roll_link",
            transform: rot_y(-FRAC_PI_2),
            mass: 4.22,
            com: [0.0, 0.0, 0.0],
            inertia: [0.01, 0.01, 0.01],
            range: (-0.5, 0.5),
            torque: 107.0,
            speed_rpm: 19.9,
        },
        Row {
            joint: "hip_pitch",
            link: "thigh",
            transform: rot_x(FRAC_PI_2),
            mass: 4.06,
            com: [-0.21, 0.0, 0.0],
            inertia: [0.01, 0.22, 0.22],
            range: (-0.6, 1.6),
            torque: 315.0,
            speed_rpm: 29.0,
        },
        Row {
            joint: "knee",
            link: "calf",
            transform: trans(-SEGMENT_LENGTH, 0.0, 0.0),
            mass: 1.95,
            com: [-0.17, 0.0, 0.0],
            inertia: calf_inertia,
            range: (-2.2, 0.0),
            torque: 195.0,
            speed_rpm: 15.8,
        },
        Row {
            joint: "ankle_pitch",
            link: "ankle_link",
            transform: trans(-SEGMENT_LENGTH, 0.0, 0.0),
            mass: 0.08,
            com: [0.0, 0.0, 0.0],
            inertia: [0.0, 0.0, 0.0],
            range: (-0.8, 0.8),
            torque: 212.0,
            speed_rpm: 35.0,
        },
        Row {
            joint: "ankle_roll",
            link: "foot",
            transform: rot_x(FRAC_PI_2),
            mass: 1.46,
            com: [-0.07, 0.0, 0.01],
            inertia: [0.01, 0.02, 0.01],
            range: (-0.4, 0.4),
            torque: 138.0,
            speed_rpm: 47.0,
        },
    ]
}

/// Sole outline in the sole frame \[m\]: 0.24 m × 0.12 m, ankle 0.09 m
/// ahead of the heel.
fn sole_polygon() -> Vec<Point2<f64>> {
    vec![Point2::new(0.15, 0.06), Point2::new(-0.09, 0.06), Point2::new(-0.09, -0.06), Point2::new(0.15, -0.06)]
}

/// Sole frame in the foot link frame: 0.105 m along the foot's −x (down),
/// rotated so that the sole's x is the foot's z (forward) and the sole's z
/// is the foot's x (up).
fn sole_placement() -> Isometry3<f64> {
    // The rotation's columns are the sole axes in the foot frame:
    // x_s = (0, 0, 1), y_s = (0, −1, 0), z_s = (1, 0, 0) = Ry(−π/2)·Rx(π).
    trans(-FOOT_HEIGHT, 0.0, 0.0) * rot_y(-FRAC_PI_2) * rot_x(PI)
}

/// Builds the FORREST model.
pub fn model() -> Model {
    let mut b = ModelBuilder::new("forrest", "base");
    b.link(LinkSpec {
        name: "base".into(),
        mass: 4.45,
        com: Vector3::new(0.0, 0.0, 0.44),
        inertia: diag([0.23, 0.18, 0.06]),
    });
    for side in Side::BOTH {
        let prefix = match side {
            Side::Left => "l_",
            Side::Right => "r_",
        };
        let mut parent = "base".to_string();
        for row in leg_rows(side) {
            let link = format!("{prefix}{}", row.link);
            b.link(LinkSpec {
                name: link.clone(),
                mass: row.mass,
                com: Vector3::from(row.com),
                inertia: diag(row.inertia),
            });
            b.joint(JointSpec {
                name: format!("{prefix}{}", row.joint),
                kind: JointKind::Revolute,
                parent: std::mem::replace(&mut parent, link.clone()),
                child: link,
                placement: row.transform,
                axis: Vector3::z(),
                limits: JointLimits {
                    lower: Some(row.range.0),
                    upper: Some(row.range.1),
                    velocity: Some(rpm(row.speed_rpm)),
                    effort: Some(row.torque),
                },
            });
        }
        b.foot(FootSpec {
            side,
            link: parent,
            frame: format!("{prefix}sole"),
            placement: sole_placement(),
            polygon: sole_polygon(),
        });
    }
    b.build().expect("the FORREST preset is a valid model")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{center_of_mass, forward_kinematics};
    use crate::model::Data;

    #[test]
    fn whole_body_mass_is_the_sum_of_table_4() {
        // Table 4: base 4.45; per leg 2.26 + 4.22 + 4.06 + 1.95 + 0.08 + 1.46 = 14.03.
        let expected = 4.45 + 2.0 * (2.26 + 4.22 + 4.06 + 1.95 + 0.08 + 1.46);
        assert!((model().total_mass() - expected).abs() < 1e-12);
        assert!((expected - 32.51).abs() < 1e-12);
    }

    /// Hand calculation at q = 0 with the base at the world origin. Link
    /// CoMs in the world (frames: base and link 7 have the base's axes;
    /// links 9–11 have x up; link 12 has x up and z forward):
    ///
    /// | link | m \[kg\] | CoM (x, z) \[m\] |
    /// |---|---|---|
    /// | 6 base | 4.45 | (0, 0.44) |
    /// | 7 hip yaw | 2.26 | (−0.13, 0.02) |
    /// | 8 hip roll | 4.22 | (0, 0) |
    /// | 9 thigh | 4.06 | (0, −0.21) |
    /// | 10 calf | 1.95 | (0, −0.405 − 0.17 = −0.575) |
    /// | 11 ankle | 0.08 | (0, −0.81) |
    /// | 12 foot | 1.46 | (0.01, −0.81 − 0.07 = −0.88) |
    ///
    /// y cancels between the legs (±0.12). With M = 32.51 kg:
    /// x = 2 (2.26·(−0.13) + 1.46·0.01) / M = −0.5584 / 32.51,
    /// z = (4.45·0.44 + 2 (2.26·0.02 − 4.06·0.21 − 1.95·0.575 − 0.08·0.81
    ///      − 1.46·0.88)) / M = (1.958 − 6.5565) / 32.51 = −4.5985 / 32.51.
    #[test]
    fn com_at_the_zero_configuration_matches_the_hand_calculation() {
        let m = model();
        let mut d = Data::new(&m);
        forward_kinematics(&m, &mut d, &Isometry3::identity(), &[0.0; 12]);
        let c = center_of_mass(&m, &mut d);
        let expected = Vector3::new(-0.5584 / 32.51, 0.0, -4.5985 / 32.51);
        // Tolerance: the hand sums are exact decimals; only f64 round-off remains.
        assert!((c.coords - expected).norm() < 1e-12, "{c} vs {expected}");
    }

    #[test]
    fn the_zero_pose_stands_straight_with_level_soles_0_915_m_below_the_base() {
        let m = model();
        let mut d = Data::new(&m);
        forward_kinematics(&m, &mut d, &Isometry3::identity(), &[0.0; 12]);
        for (foot, y) in m.feet().iter().zip([HIP_OFFSET_Y, -HIP_OFFSET_Y]) {
            let sole = d.frame_placement(&m, foot.sole_frame);
            let expected = Vector3::new(0.0, y, -(2.0 * SEGMENT_LENGTH + FOOT_HEIGHT));
            assert!((sole.translation.vector - expected).norm() < 1e-12);
            assert!(sole.rotation.angle() < 1e-12, "sole is not level: {}", sole.rotation);
        }
    }

    #[test]
    fn joint_axes_at_the_zero_pose_are_as_documented() {
        let m = model();
        let mut d = Data::new(&m);
        forward_kinematics(&m, &mut d, &Isometry3::identity(), &[0.0; 12]);
        let expected = [Vector3::z(), -Vector3::x(), -Vector3::y(), -Vector3::y(), -Vector3::y(), Vector3::x()];
        for leg in m.legs() {
            for (&j, e) in leg.joints.iter().zip(&expected) {
                let axis = d.body_placements[j + 1].rotation * m.joints()[j].axis.into_inner();
                assert!((axis - e).norm() < 1e-12, "{}: {axis}", m.joints()[j].name);
            }
        }
    }

    #[test]
    fn knee_flexion_is_negative_and_moves_the_foot_backwards() {
        let m = model();
        let mut d = Data::new(&m);
        let mut q = [0.0; 12];
        q[m.joint_index("l_knee").unwrap()] = -0.5;
        forward_kinematics(&m, &mut d, &Isometry3::identity(), &q);
        let sole = d.frame_placement(&m, m.foot(Side::Left).unwrap().sole_frame);
        assert!(sole.translation.x < -0.1, "{}", sole.translation);
    }
}
