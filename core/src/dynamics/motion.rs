//! Body velocities and accelerations: the forward pass of the recursive
//! Newton–Euler algorithm (RNEA).
//!
//! Given the base pose, the base's velocity and acceleration and the joint
//! coordinates `q`, rates `q̇` and accelerations `q̈`, [`forward_motion`]
//! places every body (by [`crate::kinematics::forward_kinematics`], into
//! [`Data`]) and computes, from the base outwards, each body's angular
//! velocity and acceleration and the linear velocity and acceleration of its
//! frame origin and of its centre of mass, into [`MotionData`]. It is the
//! first pass of RNEA (Featherstone, *Rigid Body Dynamics Algorithms*, 2008,
//! §5.3, Table 5.1) written with classical (not spatial) vectors in
//! the world frame; the momentum, the ZMP
//! ([`crate::stability::multibody_zmp`]) and RNEA's backward pass are built on
//! it and do not repeat it.
//!
//! # Conventions
//!
//! Every vector is expressed in the **world** frame (REP 103: x forward, y
//! left, z up). The base state is [`BaseMotion`]:
//! - `v₀`: the linear velocity of the base frame's **origin** \[m/s\];
//! - `ω₀`: the base's angular velocity \[rad/s\];
//! - `a₀ = v̇₀`: the (classical) linear acceleration of the base origin,
//!   the second time derivative of its world position \[m/s²\];
//! - `ω̇₀`: the time derivative of `ω₀` \[rad/s²\].
//!
//! This is the base velocity of the CoM and frame Jacobians
//! ([`crate::kinematics::com_jacobian`]: columns 0–2 `v₀`, 3–5 `ω₀`).
//! Accelerations are classical: `a_b` is the second time derivative of the
//! world position of body b's origin `o_b`, `c̈_b` that of its centre of mass
//! `c_b`.
//!
//! # Recursion
//!
//! For body b moved by joint j from its parent p, with `r = o_b − o_p` and
//! `u = R_b · axis_j` the joint axis in the world (fixed in the parent, so
//! `u̇ = ω_p × u`):
//!
//! Revolute (`o_b` is on the axis and fixed in the parent):
//! ```text
//! ω_b = ω_p + u q̇
//! ω̇_b = ω̇_p + ω_p × u q̇ + u q̈
//! v_b = v_p + ω_p × r
//! a_b = a_p + ω̇_p × r + ω_p × (ω_p × r)
//! ```
//! Prismatic (`o_b` slides along u by q):
//! ```text
//! ω_b = ω_p,   ω̇_b = ω̇_p
//! v_b = v_p + ω_p × r + u q̇
//! a_b = a_p + ω̇_p × r + ω_p × (ω_p × r) + 2 ω_p × u q̇ + u q̈
//! ```
//! Centre of mass, `s = c_b − o_b` fixed in body b:
//! ```text
//! ċ_b = v_b + ω_b × s
//! c̈_b = a_b + ω̇_b × s + ω_b × (ω_b × s)
//! ```
//!
//! # Relation to Featherstone's spatial vectors and to Pinocchio
//!
//! Featherstone's spatial velocity of body b at its origin is `(ω_b, v_b)`;
//! his spatial acceleration is **not** the classical one: its linear part is
//! `a_b − ω_b × v_b`. Pinocchio's `data.v[i]` and `data.a[i]` (LOCAL) are
//! therefore `(R_bᵀ v_b, R_bᵀ ω_b)` and `(R_bᵀ (a_b − ω_b × v_b), R_bᵀ ω̇_b)`,
//! and its `getClassicalAcceleration` is `R_bᵀ a_b`.
//!
//! # For RNEA's backward pass
//!
//! Gravity enters as Featherstone's fictitious base acceleration: pass
//! `a₀ + g ẑ` (g > 0; [`BaseMotion::with_gravity`]) and every `c̈_b` becomes
//! `c̈_b − g⃗`, so the net force each body needs is `f_b = m_b c̈_b` and its net
//! moment about its CoM is `n_b = I_bʷ ω̇_b + ω_b × I_bʷ ω_b` with
//! `I_bʷ = R_b I_b R_bᵀ`; summing children into parents from the last body
//! down gives each joint's wrench and `τ_j = u · n` (revolute, moment about
//! `o_b`) or `u · f` (prismatic).
//!
//! Units: m, m/s, m/s², rad/s, rad/s². Tested against second-order finite
//! differences of forward-kinematics positions and orientations along a
//! smooth trajectory, on both presets and on a model with a prismatic joint.
//! Nothing is allocated.

use crate::kinematics::forward_kinematics;
use crate::model::{Data, JointKind, Model};
use nalgebra::{Isometry3, Vector3};

/// The floating base's pose, velocity and acceleration, all in the world
/// frame (see the module doc for the conventions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseMotion {
    /// Base frame in the world (`oM0`).
    pub placement: Isometry3<f64>,
    /// Linear velocity of the base origin `v₀` (world) \[m/s\].
    pub linear_velocity: Vector3<f64>,
    /// Angular velocity `ω₀` (world) \[rad/s\].
    pub angular_velocity: Vector3<f64>,
    /// Linear acceleration of the base origin `a₀ = v̇₀` (world) \[m/s²\].
    pub linear_acceleration: Vector3<f64>,
    /// Angular acceleration `ω̇₀` (world) \[rad/s²\].
    pub angular_acceleration: Vector3<f64>,
}

impl BaseMotion {
    /// The base at `placement`, not moving.
    pub fn at_rest(placement: Isometry3<f64>) -> BaseMotion {
        BaseMotion {
            placement,
            linear_velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
            linear_acceleration: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
        }
    }

    /// The same motion with `gravity` \[m/s², positive, acting along −z\]
    /// folded in as a fictitious upward base acceleration `+g ẑ`
    /// (Featherstone §5.3): every acceleration of the pass then includes
    /// `−g⃗`, which is what RNEA's backward pass wants. Velocities are
    /// unchanged.
    pub fn with_gravity(&self, gravity: f64) -> BaseMotion {
        BaseMotion { linear_acceleration: self.linear_acceleration + Vector3::z() * gravity, ..*self }
    }
}

/// Velocities and accelerations of every body, by [`forward_motion`]: the
/// working memory of RNEA's forward pass for one [`Model`], sized once by
/// [`MotionData::new`] and reused so that per-sample calls allocate nothing.
/// Indexed by body (body 0 is the base); every vector is in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionData {
    /// Angular velocity `ω_b` \[rad/s\].
    pub angular_velocity: Vec<Vector3<f64>>,
    /// Angular acceleration `ω̇_b` \[rad/s²\].
    pub angular_acceleration: Vec<Vector3<f64>>,
    /// Linear velocity of the body frame's origin `v_b` \[m/s\].
    pub origin_velocity: Vec<Vector3<f64>>,
    /// Classical linear acceleration of the body frame's origin `a_b` \[m/s²\].
    pub origin_acceleration: Vec<Vector3<f64>>,
    /// Velocity of the body's centre of mass `ċ_b` \[m/s\].
    pub com_velocity: Vec<Vector3<f64>>,
    /// Acceleration of the body's centre of mass `c̈_b` \[m/s²\].
    pub com_acceleration: Vec<Vector3<f64>>,
}

impl MotionData {
    /// Scratch sized for `model`.
    pub fn new(model: &Model) -> MotionData {
        let nb = model.bodies().len();
        MotionData {
            angular_velocity: vec![Vector3::zeros(); nb],
            angular_acceleration: vec![Vector3::zeros(); nb],
            origin_velocity: vec![Vector3::zeros(); nb],
            origin_acceleration: vec![Vector3::zeros(); nb],
            com_velocity: vec![Vector3::zeros(); nb],
            com_acceleration: vec![Vector3::zeros(); nb],
        }
    }
}

/// The forward pass of RNEA: places every body (forward kinematics into
/// `data.body_placements` and `data.body_coms`), then writes each body's
/// angular velocity and acceleration and the linear velocity and
/// acceleration of its origin and of its centre of mass into `motion`, all
/// in the world frame.
///
/// - `base`: the base pose, velocity and acceleration (world; module doc);
/// - `q`, `qd`, `qdd`: joint positions \[rad | m\], velocities
///   \[rad/s | m/s\] and accelerations \[rad/s² | m/s²\], each of length
///   `model.nq()`.
///
/// Allocates nothing.
///
/// # Panics
/// If a joint vector's length is not `model.nq()`, or `data` or `motion`
/// was made for another model: caller bugs, not input errors.
pub fn forward_motion(
    model: &Model,
    data: &mut Data,
    motion: &mut MotionData,
    base: &BaseMotion,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) {
    let nq = model.nq();
    assert!(
        qd.len() == nq && qdd.len() == nq,
        "qd has {} and qdd {} entries, the model {nq} joints",
        qd.len(),
        qdd.len()
    );
    assert_eq!(motion.angular_velocity.len(), model.bodies().len(), "motion data was made for another model");
    forward_kinematics(model, data, &base.placement, q);

    motion.angular_velocity[0] = base.angular_velocity;
    motion.angular_acceleration[0] = base.angular_acceleration;
    motion.origin_velocity[0] = base.linear_velocity;
    motion.origin_acceleration[0] = base.linear_acceleration;
    for (m, joint) in model.moving_joints().iter().enumerate() {
        let (b, p) = (joint.child, joint.parent);
        // A mimic joint moves at `multiplier` times its source's rate.
        let c = model.coordinate(m);
        let placement = &data.body_placements[b];
        let axis = placement.rotation * joint.axis.into_inner();
        let r = placement.translation.vector - data.body_placements[p].translation.vector;
        let (w, wd) = (motion.angular_velocity[p], motion.angular_acceleration[p]);
        let transport = wd.cross(&r) + w.cross(&w.cross(&r));
        let (v, a) = (motion.origin_velocity[p] + w.cross(&r), motion.origin_acceleration[p] + transport);
        let joint_rate = axis * (c.multiplier * qd[c.index]);
        let joint_acc = axis * (c.multiplier * qdd[c.index]);
        match joint.kind {
            JointKind::Revolute => {
                motion.angular_velocity[b] = w + joint_rate;
                motion.angular_acceleration[b] = wd + w.cross(&joint_rate) + joint_acc;
                motion.origin_velocity[b] = v;
                motion.origin_acceleration[b] = a;
            }
            JointKind::Prismatic => {
                motion.angular_velocity[b] = w;
                motion.angular_acceleration[b] = wd;
                motion.origin_velocity[b] = v + joint_rate;
                motion.origin_acceleration[b] = a + 2.0 * w.cross(&joint_rate) + joint_acc;
            }
        }
    }
    for b in 0..model.bodies().len() {
        let s = data.body_coms[b].coords - data.body_placements[b].translation.vector;
        let (w, wd) = (motion.angular_velocity[b], motion.angular_acceleration[b]);
        motion.com_velocity[b] = motion.origin_velocity[b] + w.cross(&s);
        motion.com_acceleration[b] = motion.origin_acceleration[b] + wd.cross(&s) + w.cross(&w.cross(&s));
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::presets::{PRESETS, preset};
    use crate::model::{FootSpec, JointLimits, JointSpec, LinkSpec, ModelBuilder, Side};
    use nalgebra::{Matrix3, Point2, Translation3, Unit, UnitQuaternion};

    /// A small biped with a skewed revolute hip, a prismatic (telescopic)
    /// shin on a skewed axis and a revolute ankle on the left, one revolute
    /// joint on the right, rotated placements and full (non-diagonal)
    /// inertias: the prismatic branch and every lever arm get exercised.
    pub(crate) fn telescopic_biped() -> Model {
        let inertia = |m: f64, rot: UnitQuaternion<f64>| {
            let d = Matrix3::from_diagonal(&Vector3::new(0.02, 0.03, 0.04)) * m;
            rot.to_rotation_matrix().matrix() * d * rot.to_rotation_matrix().matrix().transpose()
        };
        let link = |name: &str, mass: f64, com: [f64; 3], rot: UnitQuaternion<f64>| LinkSpec {
            name: name.into(),
            mass,
            com: Vector3::from(com),
            inertia: inertia(mass, rot),
        };
        let joint = |name: &str, kind, parent: &str, child: &str, placement, axis: [f64; 3]| JointSpec {
            name: name.into(),
            kind,
            parent: parent.into(),
            child: child.into(),
            placement,
            axis: Vector3::from(axis),
            limits: JointLimits::default(),
        };
        let foot = |side, link: &str| FootSpec {
            side,
            link: link.into(),
            frame: format!("{link}_sole"),
            placement: Isometry3::translation(0.0, 0.0, -0.05),
            polygon: vec![
                Point2::new(0.1, 0.05),
                Point2::new(-0.1, 0.05),
                Point2::new(-0.1, -0.05),
                Point2::new(0.1, -0.05),
            ],
        };
        let tilt = |r: f64, p: f64, y: f64| UnitQuaternion::from_euler_angles(r, p, y);
        let place =
            |x: f64, y: f64, z: f64, rot: UnitQuaternion<f64>| Isometry3::from_parts(Translation3::new(x, y, z), rot);
        let mut b = ModelBuilder::new("telescopic", "base");
        b.link(link("base", 5.0, [0.02, -0.01, 0.05], tilt(0.1, 0.2, 0.3)))
            .link(link("thigh", 2.0, [0.01, 0.02, -0.15], tilt(-0.2, 0.1, 0.0)))
            .link(link("shin", 1.5, [-0.02, 0.0, -0.12], tilt(0.0, 0.3, -0.1)))
            .link(link("l_foot", 0.7, [0.03, 0.0, -0.02], tilt(0.2, 0.0, 0.4)))
            .link(link("r_leg", 2.5, [0.0, -0.02, -0.3], tilt(0.0, 0.0, 0.0)));
        let joints = [
            ("hip", JointKind::Revolute, "base", "thigh", place(0.0, 0.1, -0.05, tilt(0.3, 0.0, 0.2)), [0.2, 1.0, 0.1]),
            (
                "slide",
                JointKind::Prismatic,
                "thigh",
                "shin",
                place(0.01, 0.0, -0.3, tilt(0.0, -0.2, 0.1)),
                [0.1, -0.2, -1.0],
            ),
            (
                "ankle",
                JointKind::Revolute,
                "shin",
                "l_foot",
                place(0.0, 0.02, -0.25, tilt(0.1, 0.1, 0.1)),
                [1.0, 0.3, 0.0],
            ),
            (
                "r_hip",
                JointKind::Revolute,
                "base",
                "r_leg",
                place(0.0, -0.1, -0.05, tilt(0.0, 0.0, -0.3)),
                [0.0, 1.0, 0.0],
            ),
        ];
        for (name, kind, parent, child, placement, axis) in joints {
            b.joint(joint(name, kind, parent, child, placement, axis));
        }
        b.foot(foot(Side::Left, "l_foot")).foot(foot(Side::Right, "r_leg"));
        match b.build() {
            Ok(m) => m,
            Err(problems) => panic!("the test model does not build: {problems:?}"),
        }
    }

    /// A smooth motion at time t \[s\]: per joint `q_j = a_j sin(ω_j t + φ_j)`,
    /// the base translating on sines and rotating as `R(t) = Rot(u₁, θ₁(t)) ·
    /// Rot(u₂, θ₂(t)) · R₀`, with its world angular velocity and acceleration
    /// in closed form:
    /// `ω = u₁ θ̇₁ + R₁ u₂ θ̇₂`, `ω̇ = u₁ θ̈₁ + (u₁ θ̇₁) × (R₁ u₂ θ̇₂) + R₁ u₂ θ̈₂`.
    pub(crate) struct SmoothMotion {
        nq: usize,
    }

    impl SmoothMotion {
        pub(crate) fn new(model: &Model) -> Self {
            SmoothMotion { nq: model.nq() }
        }

        /// `(x, ẋ, ẍ)` of `a sin(w t + f)`.
        fn sine(a: f64, w: f64, f: f64, t: f64) -> (f64, f64, f64) {
            let s = w * t + f;
            (a * s.sin(), a * w * s.cos(), -a * w * w * s.sin())
        }

        pub(crate) fn joints(&self, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
            let (mut q, mut qd, mut qdd) = (vec![0.0; self.nq], vec![0.0; self.nq], vec![0.0; self.nq]);
            for j in 0..self.nq {
                let (x, v, a) = Self::sine(0.2 + 0.03 * j as f64, 1.0 + 0.37 * j as f64, 0.5 * j as f64, t);
                q[j] = x - 0.1;
                qd[j] = v;
                qdd[j] = a;
            }
            (q, qd, qdd)
        }

        pub(crate) fn base(&self, t: f64) -> BaseMotion {
            let mut p = Vector3::new(0.1, -0.05, 0.8);
            let (mut v, mut a) = (Vector3::zeros(), Vector3::zeros());
            for i in 0..3 {
                let (x, xd, xdd) = Self::sine(0.05 + 0.02 * i as f64, 2.0 + i as f64, 0.3 * i as f64, t);
                p[i] += x;
                v[i] = xd;
                a[i] = xdd;
            }
            let u1 = Unit::new_normalize(Vector3::new(0.3, -0.2, 1.0));
            let u2 = Unit::new_normalize(Vector3::new(1.0, 0.5, -0.2));
            let (th1, th1d, th1dd) = Self::sine(0.4, 1.3, 0.2, t);
            let (th2, th2d, th2dd) = Self::sine(0.3, 2.1, -0.4, t);
            let r1 = UnitQuaternion::from_axis_angle(&u1, th1);
            let r2 = UnitQuaternion::from_axis_angle(&u2, th2);
            let r0 = UnitQuaternion::from_euler_angles(0.1, -0.1, 0.4);
            let u2w = r1 * u2.into_inner();
            let w1 = u1.into_inner() * th1d;
            BaseMotion {
                placement: Isometry3::from_parts(Translation3::from(p), r1 * r2 * r0),
                linear_velocity: v,
                angular_velocity: w1 + u2w * th2d,
                linear_acceleration: a,
                angular_acceleration: u1.into_inner() * th1dd + w1.cross(&(u2w * th2d)) + u2w * th2dd,
            }
        }
    }

    fn models() -> Vec<(String, Model)> {
        let mut all: Vec<(String, Model)> =
            PRESETS.iter().filter_map(|p| preset(p.id).map(|m| (p.id.to_string(), m.clone()))).collect();
        all.push(("telescopic".into(), telescopic_biped()));
        all
    }

    /// Velocities and accelerations against central finite differences of
    /// forward kinematics along [`SmoothMotion`]: the five-point (fourth
    /// order) stencils `f′ ≈ (−f₂ + 8f₁ − 8f₋₁ + f₋₂) / 12h` and
    /// `f″ ≈ (−f₂ + 16f₁ − 30f₀ + 16f₋₁ − f₋₂) / 12h²` on the origin and CoM
    /// positions, and on the orientations through `φ_k = log(R(t + kh) R(t)ᵀ)`
    /// (world frame; `φ₀ = 0`, `φ′(0) = ω`, `φ″(0) = ω̇`, since
    /// `ω(t + τ) = J_l(φ) φ′` with `J_l = I + [φ]×/2 + …`). Step h = 1e-3 s:
    /// truncation `h⁴ f⁽⁶⁾ / 90` with `|f⁽⁶⁾|` of order 10⁴ (joint
    /// frequencies up to 5 rad/s, lever arms up to 1 m) is ≈ 1e-10, round-off
    /// `≈ 30 ε |x| / 12h²` ≈ 1e-9. A tolerance of 1e-7 (m/s², rad/s², m/s,
    /// rad/s) catches any wrong term: a missing Coriolis or centripetal term
    /// is O(0.1–1).
    #[test]
    fn accelerations_match_second_differences_of_forward_kinematics() {
        let h = 1e-3;
        let d1 = |f: [Vector3<f64>; 5]| (-f[4] + f[3] * 8.0 - f[1] * 8.0 + f[0]) / (12.0 * h);
        let d2 = |f: [Vector3<f64>; 5]| (-f[4] + f[3] * 16.0 - f[2] * 30.0 + f[1] * 16.0 - f[0]) / (12.0 * h * h);
        for (name, model) in models() {
            let smooth = SmoothMotion::new(&model);
            let mut data = Data::new(&model);
            let mut motion = MotionData::new(&model);
            let nb = model.bodies().len();
            let mut worst: f64 = 0.0;
            for &t in &[0.0, 0.37, 1.21] {
                // FK at t − 2h … t + 2h.
                let mut placements = Vec::new();
                let mut coms = Vec::new();
                for k in -2..=2 {
                    let tk = t + k as f64 * h;
                    let (q, _, _) = smooth.joints(tk);
                    forward_kinematics(&model, &mut data, &smooth.base(tk).placement, &q);
                    placements.push(data.body_placements.clone());
                    coms.push(data.body_coms.clone());
                }
                let (q, qd, qdd) = smooth.joints(t);
                forward_motion(&model, &mut data, &mut motion, &smooth.base(t), &q, &qd, &qdd);
                for b in 0..nb {
                    let pos: [Vector3<f64>; 5] = std::array::from_fn(|k| placements[k][b].translation.vector);
                    let com: [Vector3<f64>; 5] = std::array::from_fn(|k| coms[k][b].coords);
                    let phi: [Vector3<f64>; 5] = std::array::from_fn(|k| {
                        (placements[k][b].rotation * placements[2][b].rotation.inverse()).scaled_axis()
                    });
                    let checks = [
                        (d1(pos), motion.origin_velocity[b]),
                        (d2(pos), motion.origin_acceleration[b]),
                        (d1(com), motion.com_velocity[b]),
                        (d2(com), motion.com_acceleration[b]),
                        (d1(phi), motion.angular_velocity[b]),
                        (d2(phi), motion.angular_acceleration[b]),
                    ];
                    for (i, (fd, got)) in checks.iter().enumerate() {
                        let e = (fd - got).norm();
                        assert!(e < 1e-7, "{name} t = {t} body {b} check {i}: fd {fd:?} vs {got:?} (error {e:e})");
                        worst = worst.max(e);
                    }
                }
                assert!(motion.com_acceleration.iter().any(|a| a.norm() > 0.1), "{name}: the motion is not trivial");
                assert!(motion.angular_acceleration.iter().any(|a| a.norm() > 0.1), "{name}: no rotation");
            }
            eprintln!("{name}: worst difference {worst:.1e}");
        }
    }

    /// At rest (q̇ = q̈ = 0, base still) every velocity and acceleration is
    /// exactly zero; with gravity folded in, every CoM acceleration is
    /// exactly +g ẑ (the transport terms vanish with ω = 0).
    #[test]
    fn a_pose_at_rest_has_no_motion_and_gravity_folds_in_as_a_base_acceleration() {
        let model = preset("forrest").unwrap();
        let mut data = Data::new(model);
        let mut motion = MotionData::new(model);
        let q: Vec<f64> = (0..model.nq()).map(|i| 0.3 * (i as f64).sin()).collect();
        let zero = vec![0.0; model.nq()];
        let base = BaseMotion::at_rest(Isometry3::translation(0.1, 0.2, 0.9));
        forward_motion(model, &mut data, &mut motion, &base, &q, &zero, &zero);
        for b in 0..model.bodies().len() {
            assert_eq!(motion.com_acceleration[b], Vector3::zeros());
            assert_eq!(motion.angular_acceleration[b], Vector3::zeros());
            assert_eq!(motion.com_velocity[b], Vector3::zeros());
        }
        let g = crate::STANDARD_GRAVITY;
        forward_motion(model, &mut data, &mut motion, &base.with_gravity(g), &q, &zero, &zero);
        for b in 0..model.bodies().len() {
            assert_eq!(motion.com_acceleration[b], Vector3::new(0.0, 0.0, g));
        }
    }
}
