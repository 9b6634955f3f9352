//! ITU Biped (Şanlıtürk & Kocabaş, *Precise Inverse Kinematic
//! Calculation of the Center of Gravity for Bipedal Walking Robots*,
//! preprint 2024).
//!
//! **Kinematics from DH Table 1** (standard DH, `T = Rz(θ) Tz(d) Tx(a) Rx(α)`,
//! eq 3), rows (θ, d, a, α): (θ0, 0, 0, π/2), (θ1, 0, 0, −π/2),
//! (θ2, 0, l1, 0), (θ3, 0, l2, 0), (θ4, 0, 0, π/2), (θ5, 0, l3, 0); each
//! leg's frame 0 is eq 2's `O_B · [Rz(π/2), (0, ∓y0, −z0)]`. Every link
//! frame here *is* the DH frame after its joint's rotation: joint k+1 sits
//! at `Tz(d_k) Tx(a_k) Rx(α_k)` in link k, rotates about its own z, and the
//! sole frame is row 6's `Tx(l3)` from the last link.
//!
//! The DH zero pose is not a standing pose (the leg points sideways), so
//! the joint coordinate is `q = θ − θ_offset` with offsets (0, −π/2, 0, 0,
//! 0, 0): at q = 0 the leg hangs straight down and the axes are hip yaw
//! +z, hip roll +x, hip pitch +y, knee +y, ankle pitch +y, ankle roll +x
//! (REP 103 positive), so knee flexion is a **positive** angle. The tests
//! compare this model's FK with the DH product of eqs 2–4 and 11 at random
//! configurations. Joint order θ0…θ5 follows Table 1; eqs 5–10 number the
//! same joints θ1…θ6 (their θ4 is the knee).
//!
//! **Numbers the paper does not give, chosen to match its figures and
//! text** (while walking 0.3 m steps, a 0.826 m hip height with the foot as
//! reference and a CoG height of 0.45 m — lower than the hips —, 0.065 m
//! between the feet):
//! - l1 = l2 = 0.42 m (thigh, shank), l3 = 0.07 m (ankle axes to sole):
//!   0.91 m straight-legged hip height, so that the 0.826 m walking hip
//!   height is a bent knee (52°) and the swing leg still reaches the
//!   0.3 m steps' footholds with the pelvis held back over the heavy legs
//!   (the CoM IK of Şanlıtürk & Kocabaş 2024's walk needs 0.80 m hip–ankle at mid-swing).
//!   With 87 % of the mass in the legs — what a CoG 0.38 m below the hips
//!   takes — the pelvis moves up to ≈ 0.18 m behind the CoM at mid-swing,
//!   and the ankles pitch to ≈ ±0.85 rad;
//! - hips at y0 = ±0.0325 m (feet 0.065 m apart, centre to centre), z0 =
//!   0.05 m below the base frame O_B;
//! - masses \[kg\]: pelvis 1.35, per leg hip-yaw link 0.25, hip-roll link
//!   0.25, thigh 1.3, shank 1.6 (knee and ankle servos), ankle link 0.2,
//!   foot 0.9 (with its F/T sensor): 10.35 kg in all. CoMs: pelvis
//!   0.015 m below O_B, thigh 0.17 m and shank 0.21 m below their proximal
//!   joint, foot 0.03 m above the sole and 0.01 m ahead of the ankle. In
//!   the walking posture (hips at 0.826 m, ankles under the hips) the CoG
//!   is then 0.449 m above the soles; standing straight, 0.492 m (tested);
//! - inertias: solid cuboids ([`crate::model::inertia::cuboid`]) of the
//!   link's mass and plausible sizes (in the code);
//! - sole: 0.13 m × 0.055 m, from 0.05 m behind to 0.08 m ahead of the
//!   ankle, centred under it — narrow enough to leave 0.01 m between the
//!   feet at 0.065 m spacing;
//! - position limits \[rad\]: hip yaw ±0.8, hip roll ±0.5, hip pitch
//!   −1.6…0.6, knee 0…2.2, ankle pitch ±0.9, ankle roll ±0.4; velocity and
//!   effort limits are not published and left unset.

use super::{rot_x, rot_y, rot_z, trans};
use crate::model::inertia::cuboid;
use crate::model::{FootSpec, JointKind, JointLimits, JointSpec, LinkSpec, Model, ModelBuilder, Side};
use nalgebra::{Isometry3, Point2, Vector3};
use std::f64::consts::FRAC_PI_2;

/// Thigh length l1 \[m\].
pub const L1: f64 = 0.42;
/// Shank length l2 \[m\].
pub const L2: f64 = 0.42;
/// Ankle axes to sole l3 \[m\].
pub const L3: f64 = 0.07;
/// Lateral hip offset y0 \[m\].
pub const Y0: f64 = 0.0325;
/// Hip point below the base frame z0 \[m\].
pub const Z0: f64 = 0.05;
/// DH α of rows 1…6 \[rad\].
pub const DH_ALPHA: [f64; 6] = [FRAC_PI_2, -FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, 0.0];
/// DH a of rows 1…6 \[m\].
pub const DH_A: [f64; 6] = [0.0, 0.0, L1, L2, 0.0, L3];
/// θ = q + offset \[rad\].
pub const THETA_OFFSET: [f64; 6] = [0.0, -FRAC_PI_2, 0.0, 0.0, 0.0, 0.0];

/// Eq 2's leg base frame 0 in the pelvis frame O_B.
pub fn leg_frame_0(side: Side) -> Isometry3<f64> {
    let y = match side {
        Side::Left => Y0,
        Side::Right => -Y0,
    };
    trans(0.0, y, -Z0) * rot_z(FRAC_PI_2)
}

/// `Tz(d) Tx(a) Rx(α)` of DH row `k` (0-based; d = 0 in every row).
fn dh_fixed(k: usize) -> Isometry3<f64> {
    trans(DH_A[k], 0.0, 0.0) * rot_x(DH_ALPHA[k])
}

struct LinkRow {
    joint: &'static str,
    link: &'static str,
    mass: f64,
    com: [f64; 3],
    size: [f64; 3],
    range: (f64, f64),
}

const LEG: [LinkRow; 6] = [
    LinkRow { joint: "hip_yaw", link: "hip_yaw_link", mass: 0.25, com: [0.0; 3], size: [0.05; 3], range: (-0.8, 0.8) },
    LinkRow {
        joint: "hip_roll",
        link: "hip_roll_link",
        mass: 0.25,
        com: [0.0; 3],
        size: [0.05; 3],
        range: (-0.5, 0.5),
    },
    LinkRow {
        joint: "hip_pitch",
        link: "thigh",
        mass: 1.3,
        com: [0.17, 0.0, 0.0],
        size: [L1, 0.07, 0.07],
        range: (-1.6, 0.6),
    },
    LinkRow {
        joint: "knee",
        link: "shank",
        mass: 1.6,
        com: [0.21, 0.0, 0.0],
        size: [L2, 0.07, 0.07],
        range: (0.0, 2.2),
    },
    LinkRow { joint: "ankle_pitch", link: "ankle_link", mass: 0.2, com: [0.0; 3], size: [0.04; 3], range: (-0.9, 0.9) },
    // Link 6's frame is at the ankle with x down and z forward.
    LinkRow {
        joint: "ankle_roll",
        link: "foot",
        mass: 0.9,
        com: [L3 - 0.03, 0.0, 0.01],
        size: [0.03, 0.055, 0.13],
        range: (-0.4, 0.4),
    },
];

/// Builds the ITU Biped model.
pub fn model() -> Model {
    let mut b = ModelBuilder::new("itu-biped", "pelvis");
    b.link(LinkSpec {
        name: "pelvis".into(),
        mass: 1.35,
        com: Vector3::new(0.0, 0.0, -0.015),
        inertia: cuboid(1.35, [0.10, 0.16, 0.08]),
    });
    for side in Side::BOTH {
        let prefix = match side {
            Side::Left => "l_",
            Side::Right => "r_",
        };
        let mut parent = "pelvis".to_string();
        for (k, row) in LEG.iter().enumerate() {
            let link = format!("{prefix}{}", row.link);
            let mount = if k == 0 { leg_frame_0(side) } else { dh_fixed(k - 1) };
            b.link(LinkSpec {
                name: link.clone(),
                mass: row.mass,
                com: Vector3::from(row.com),
                inertia: cuboid(row.mass, row.size),
            });
            b.joint(JointSpec {
                name: format!("{prefix}{}", row.joint),
                kind: JointKind::Revolute,
                parent: std::mem::replace(&mut parent, link.clone()),
                child: link,
                placement: mount * rot_z(THETA_OFFSET[k]),
                axis: Vector3::z(),
                limits: JointLimits {
                    lower: Some(row.range.0),
                    upper: Some(row.range.1),
                    velocity: None,
                    effort: None,
                },
            });
        }
        b.foot(FootSpec {
            side,
            link: parent,
            frame: format!("{prefix}sole"),
            // Row 6's Tx(l3), then the sole axes: x_s = z6 (forward),
            // y_s = y6, z_s = −x6 (up).
            placement: dh_fixed(5) * rot_y(-FRAC_PI_2),
            polygon: vec![
                Point2::new(0.08, 0.0275),
                Point2::new(-0.05, 0.0275),
                Point2::new(-0.05, -0.0275),
                Point2::new(0.08, -0.0275),
            ],
        });
    }
    b.build().expect("the ITU Biped preset is a valid model")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{center_of_mass, forward_kinematics};
    use crate::model::Data;

    /// Eq 3: the standard DH transform.
    fn dh(theta: f64, d: f64, a: f64, alpha: f64) -> nalgebra::Matrix4<f64> {
        let (st, ct, sa, ca) = (theta.sin(), theta.cos(), alpha.sin(), alpha.cos());
        nalgebra::Matrix4::new(
            ct,
            -st * ca,
            st * sa,
            a * ct, //
            st,
            ct * ca,
            -ct * sa,
            a * st, //
            0.0,
            sa,
            ca,
            d, //
            0.0,
            0.0,
            0.0,
            1.0,
        )
    }

    /// Eqs 2–4 and 11: the sole pose in the pelvis frame from the DH
    /// product, written independently of the model.
    fn dh_sole(side: Side, q: &[f64]) -> nalgebra::Matrix4<f64> {
        let y = if side == Side::Left { Y0 } else { -Y0 };
        let w_o_0 = nalgebra::Matrix4::new(
            0.0, -1.0, 0.0, 0.0, //
            1.0, 0.0, 0.0, y, //
            0.0, 0.0, 1.0, -Z0, //
            0.0, 0.0, 0.0, 1.0,
        );
        let mut t = w_o_0;
        for k in 0..6 {
            t *= dh(q[k] + THETA_OFFSET[k], 0.0, DH_A[k], DH_ALPHA[k]);
        }
        t
    }

    #[test]
    fn fk_equals_the_dh_product_of_table_1() {
        let m = model();
        let mut d = Data::new(&m);
        // A fixed pseudo-random sequence (no RNG in core): a Weyl sequence.
        let mut state = 0.5_f64;
        let mut next = || {
            state = (state + 0.618_033_988_749_894_9) % 1.0;
            2.0 * state - 1.0
        };
        for _ in 0..50 {
            let q: Vec<f64> = (0..12).map(|_| next()).collect();
            forward_kinematics(&m, &mut d, &Isometry3::identity(), &q);
            for (side, qs) in [(Side::Left, &q[0..6]), (Side::Right, &q[6..12])] {
                let foot = m.foot(side).unwrap();
                // Our sole frame is the DH frame 6 rotated by Ry(−π/2);
                // compare positions and the DH frame's axes.
                let ours = d.frame_placement(&m, foot.sole_frame) * rot_y(FRAC_PI_2);
                let theirs = dh_sole(side, qs);
                let diff = (ours.to_homogeneous() - theirs).abs().max();
                assert!(diff < 1e-12, "{side:?} {qs:?}: {diff}");
            }
        }
    }

    /// Standing straight: hips at l1 + l2 + l3 = 0.91 m; CoG by hand
    /// (heights above the soles): pelvis 1.35·0.945, per leg
    /// 0.5·0.91 + 1.3·0.74 + 1.6·0.28 + 0.2·0.07 + 0.9·0.03 = 1.906;
    /// (1.27575 + 2·1.906) / 10.35 = 0.491570 m.
    #[test]
    fn standing_straight_the_hips_are_at_0_91_m_and_the_cog_at_0_492_m() {
        let m = model();
        let mut d = Data::new(&m);
        let base = Isometry3::translation(0.0, 0.0, L1 + L2 + L3 + Z0);
        forward_kinematics(&m, &mut d, &base, &[0.0; 12]);
        for foot in m.feet() {
            let z = d.frame_placement(&m, foot.sole_frame).translation.z;
            assert!(z.abs() < 1e-12, "sole at {z}");
        }
        assert!((d.body_placements[1].translation.z - 0.91).abs() < 1e-12);
        let c = center_of_mass(&m, &mut d);
        assert!((c.z - 5.08775 / 10.35).abs() < 1e-12, "CoG at {}", c.z);
        assert!((m.total_mass() - 10.35).abs() < 1e-12);
    }

    /// Şanlıtürk & Kocabaş 2024's walking posture: hips at 0.826 m with the ankles under
    /// them (thigh and shank at ±α from vertical, cos α = 0.756 / 0.84): the
    /// CoG is at 0.45 m, below the hips, as the paper says (±1 mm: the
    /// masses were chosen to a millimetre; by hand 4.64895 / 10.35 = 0.4492 m).
    #[test]
    fn in_the_walking_posture_the_hips_are_at_0_826_m_and_the_cog_at_0_45_m() {
        let m = model();
        let mut d = Data::new(&m);
        let alpha = ((0.826 - L3) / (L1 + L2)).acos();
        let mut q = [0.0; 12];
        for s in ["l_", "r_"] {
            q[m.joint_index(&format!("{s}hip_pitch")).unwrap()] = -alpha;
            q[m.joint_index(&format!("{s}knee")).unwrap()] = 2.0 * alpha;
            q[m.joint_index(&format!("{s}ankle_pitch")).unwrap()] = -alpha;
        }
        forward_kinematics(&m, &mut d, &Isometry3::translation(0.0, 0.0, 0.826 + Z0), &q);
        for foot in m.feet() {
            let sole = d.frame_placement(&m, foot.sole_frame);
            assert!(sole.translation.z.abs() < 1e-12 && sole.translation.x.abs() < 1e-12);
            assert!(sole.rotation.angle() < 1e-12);
        }
        let c = center_of_mass(&m, &mut d);
        assert!((c.z - 0.45).abs() < 1e-3, "CoG at {}", c.z);
        assert!(c.z < 0.826);
    }

    #[test]
    fn knee_flexion_is_positive() {
        let m = model();
        let mut d = Data::new(&m);
        let mut q = [0.0; 12];
        q[m.joint_index("l_knee").unwrap()] = 0.5;
        forward_kinematics(&m, &mut d, &Isometry3::identity(), &q);
        let sole = d.frame_placement(&m, m.foot(Side::Left).unwrap().sole_frame);
        assert!(sole.translation.x < -0.1, "{}", sole.translation);
    }
}
