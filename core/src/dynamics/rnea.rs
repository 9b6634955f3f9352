//! Inverse dynamics of the tree: the recursive Newton–Euler algorithm
//! (RNEA), fixed base and floating base with external wrenches.
//!
//! # The two passes
//!
//! The **forward pass** is [`crate::dynamics::forward_motion`]
//! (`motion.rs`): every body's placement, angular velocity `ω_b` and
//! acceleration `ω̇_b`, and the classical acceleration `c̈_b` of its centre of
//! mass, all in the world frame. It is not repeated here; this module adds
//! the **backward pass** (Featherstone, *Rigid Body Dynamics Algorithms*,
//! 2008, §5.3, Table 5.1, written with classical vectors in the world frame;
//! Pinocchio's `rnea`, `algorithm/rnea.hxx`, does the same in local spatial
//! vectors).
//!
//! Gravity `g⃗ = −g ẑ` (g > 0) is added body by body here, so the forward pass
//! is run **without** [`crate::dynamics::BaseMotion::with_gravity`] and one
//! forward pass serves both this backward pass and the momentum rates of
//! [`crate::stability::multibody_zmp`]. Per body b (mass `m_b`, inertia about
//! its CoM in the world `I_bʷ = R_b I_b R_bᵀ`), the wrench it needs for its
//! motion, about the base origin `o₀`:
//! ```text
//! f_b = m_b (c̈_b − g⃗)
//! n_b = (c_b − o₀) × f_b + I_bʷ ω̇_b + ω_b × I_bʷ ω_b
//! ```
//! External wrenches `(f_e, n_e)` acting on body b at a frame with origin
//! `p_e` (world axes, moment about `p_e`: a ground reaction on a sole) are
//! subtracted: `f_b −= f_e`, `n_b −= n_e + (p_e − o₀) × f_e`. Then, from the
//! last body down (bodies are in topological order), each body's
//! accumulated wrench is the wrench its parent joint transmits, and
//! ```text
//! revolute  j (axis u through o_b):  τ_j = u · (n_b − (o_b − o₀) × f_b)   [N·m]
//! prismatic j (axis u):              τ_j = u · f_b                       [N]
//! f_parent += f_b,  n_parent += n_b
//! ```
//! What reaches the base, `(f_0, n_0)` about `o₀`, is the wrench that would
//! have to act on the base from outside for the motion to happen: for a fixed
//! base, the wrench the mount supplies; for a floating base, the **residual**
//! — zero when the external wrenches are consistent with the motion
//! (Pinocchio's first six entries of `tau` for a free-flyer, there expressed
//! in the local base frame: [`SpatialWrench::in_frame`]).
//!
//! Moments are accumulated about the base origin rather than the world
//! origin so that the round-off does not grow with the distance walked.
//!
//! # The ground wrench
//!
//! Summed over the whole tree the backward pass gives Newton–Euler for the
//! robot: with no external wrench, `(f_0, n_0)` is the rate of change of the
//! momentum minus gravity, `(Ṗ − M g⃗, L̇ − M c × g⃗)`, which is exactly the
//! wrench the ground must supply ([`required_ground_wrench`], which reuses
//! [`crate::stability::multibody_zmp::contact_wrench`]). Distributing that
//! wrench over the feet is [`crate::dynamics::contact`]; feeding the feet's
//! shares back as external wrenches makes the residual vanish.
//!
//! # What is taken from Zhu & Thomas 2023
//!
//! Zhu & Thomas (Robotics 2023, 12, 82), §4.4, writes the same
//! Newton–Euler recursion for FORREST: eqs 22–29 are the forward pass of
//! `motion.rs` (angular velocity, the link-origin and CoM accelerations; the
//! split of eqs 23, 26 into base-acceleration terms and the starred rest is
//! only needed there because the base acceleration is an unknown), and
//! eqs 30–31 are the per-link Newton and Euler equations used above (with
//! `Σ_k F_i^k` the forces from the parent and the children and `m_i g` the
//! weight). The paper then stacks all links' equations with the unknown base
//! acceleration and interaction forces into one linear system (eqs 32, 36),
//! because its ankle and knee drives are **passive, elastic closed chains**
//! (eqs 18–21: the passive joints' rates from the active ones; eqs 33–35:
//! zero moment about passive axes, free spherical joints, spring-only slider
//! forces). gaitlab's model has no closed chains and no passive joints — every
//! joint of the tree is actuated, the drives are sized separately
//! (`actuation/`) — so eqs 18–21 and 33–36 are not modelled: with the base
//! motion given (from the gait) and the contact wrenches given (from
//! [`crate::dynamics::contact`], eqs 54–56), the tree's Newton–Euler equations
//! are solved recursively instead of as one linear system, in O(n).
//!
//! # Checked against
//!
//! Identities (tests below): with `q̇ = q̈ = 0` the torques equal the gravity
//! torques `M g ∂c_z/∂q` from the CoM Jacobian; with no external wrench the
//! base wrench equals the required ground wrench (momentum rates minus
//! gravity); with the wrench split over the feet the residual is zero. And
//! Pinocchio 4.1.0 (PyPI `pin`), on FORREST built independently from Table 4
//! by `tests/reference/pinocchio_forrest.py`, and on `tests/data/biped12.urdf`
//! as Pinocchio's URDF parser reads it; the script's outputs
//! `tests/reference/pinocchio_forrest.json` and `pinocchio_biped12.json` are
//! committed (largest difference 1.7e-13 N·m).
//!
//! Units: N, N·m, m, rad, s. Nothing is allocated per call.

use crate::dynamics::{BaseMotion, MotionData, forward_motion};
use crate::model::{Data, JointKind, Model};
use crate::stability::multibody_zmp::{ContactWrench, contact_wrench};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

/// A force and a moment (world axes unless said otherwise) about a point
/// stated where it is returned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialWrench {
    /// Force \[N\].
    pub force: Vector3<f64>,
    /// Moment \[N·m\].
    pub moment: Vector3<f64>,
}

impl SpatialWrench {
    /// The zero wrench.
    pub fn zero() -> SpatialWrench {
        SpatialWrench { force: Vector3::zeros(), moment: Vector3::zeros() }
    }

    /// The same wrench about a point displaced by `offset` \[m\] from the
    /// current one: `n' = n − offset × f`.
    pub fn shifted(&self, offset: &Vector3<f64>) -> SpatialWrench {
        SpatialWrench { force: self.force, moment: self.moment - offset.cross(&self.force) }
    }

    /// The wrench's components in a frame of orientation `rotation` (world
    /// from frame), about the same point: `(Rᵀ f, Rᵀ n)`.
    pub fn in_frame(&self, rotation: &UnitQuaternion<f64>) -> SpatialWrench {
        SpatialWrench {
            force: rotation.inverse_transform_vector(&self.force),
            moment: rotation.inverse_transform_vector(&self.moment),
        }
    }

    /// `max(|f|, |n|)` \[N | N·m\].
    pub fn max_norm(&self) -> f64 {
        self.force.norm().max(self.moment.norm())
    }
}

impl From<ContactWrench> for SpatialWrench {
    fn from(w: ContactWrench) -> SpatialWrench {
        SpatialWrench { force: w.force, moment: w.moment }
    }
}

/// A wrench the environment applies to the robot at a frame (a sole): the
/// force and the moment about the frame's origin, both in **world** axes
/// (the ground reaction on a foot: `f_z > 0` pushes the foot up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExternalWrench {
    /// Index into [`Model::frames`] (e.g. [`crate::model::Foot::sole_frame`]).
    pub frame: usize,
    /// Force on the robot (world) \[N\].
    pub force: Vector3<f64>,
    /// Moment on the robot about the frame origin (world axes) \[N·m\].
    pub moment: Vector3<f64>,
}

impl ExternalWrench {
    /// A wrench at the frame called `name` (`None` if the model has no such
    /// frame).
    pub fn at(model: &Model, name: &str, force: Vector3<f64>, moment: Vector3<f64>) -> Option<ExternalWrench> {
        let frame = model.frames().iter().position(|f| f.name == name)?;
        Some(ExternalWrench { frame, force, moment })
    }
}

/// A wrench the environment applies to body `body` at the body's frame
/// origin `o_b`: the force and the moment about `o_b`, both in **world**
/// axes. The same as an [`ExternalWrench`] at a frame placed at the body
/// origin; for wrenches on links that carry no named frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyWrench {
    /// Index into [`Model::bodies`].
    pub body: usize,
    /// Force on the robot (world) \[N\].
    pub force: Vector3<f64>,
    /// Moment on the robot about the body origin (world axes) \[N·m\].
    pub moment: Vector3<f64>,
}

/// Working memory of RNEA for one [`Model`]: the forward pass's
/// [`MotionData`] and the backward pass's per-body wrenches. Sized once by
/// [`RneaData::new`]; per-sample calls then allocate nothing (Pinocchio's
/// `Data`).
#[derive(Debug, Clone, PartialEq)]
pub struct RneaData {
    /// Body velocities and accelerations of the last forward pass (world).
    pub motion: MotionData,
    /// Per body, the force its parent joint transmits after the last
    /// backward pass (world) \[N\].
    pub joint_force: Vec<Vector3<f64>>,
    /// Per body, the moment its parent joint transmits, about the base
    /// origin (world) \[N·m\].
    pub joint_moment: Vec<Vector3<f64>>,
}

impl RneaData {
    /// Scratch sized for `model`.
    pub fn new(model: &Model) -> RneaData {
        let nb = model.bodies().len();
        RneaData {
            motion: MotionData::new(model),
            joint_force: vec![Vector3::zeros(); nb],
            joint_moment: vec![Vector3::zeros(); nb],
        }
    }
}

/// `I_bʷ w = R_b (I_b (R_bᵀ w))`.
fn world_inertia_times(model: &Model, data: &Data, b: usize, w: &Vector3<f64>) -> Vector3<f64> {
    let rotation = &data.body_placements[b].rotation;
    rotation * (model.bodies()[b].inertia * rotation.inverse_transform_vector(w))
}

/// The backward pass of RNEA on the motion of the last
/// [`forward_motion`] call into `rnea.motion` (run **without** gravity
/// folded in), under gravity `gravity` \[m/s², positive, along −z\], with
/// `external` wrenches on the robot. Writes each joint's torque \[N·m\]
/// (revolute, about its axis) or force \[N\] (prismatic, along it) into
/// `tau_out` (length `model.nq()`), and returns the wrench that would have
/// to act on the base (world axes, about the base origin): the mount's
/// wrench for a fixed base, the residual for a floating one. Allocates
/// nothing.
///
/// # Panics
/// If `tau_out.len() != model.nq()`, `rnea` was made for another model or
/// an external wrench names a frame the model does not have: caller bugs.
pub fn rnea_backward(
    model: &Model,
    data: &Data,
    rnea: &mut RneaData,
    gravity: f64,
    external: &[ExternalWrench],
    tau_out: &mut [f64],
) -> SpatialWrench {
    rnea_backward_with_body_wrenches(model, data, rnea, gravity, external, &[], tau_out)
}

/// [`rnea_backward`] with, besides the `external` wrenches at frames,
/// wrenches `at_bodies` at body origins ([`BodyWrench`]), subtracted the
/// same way: `f_b −= f_e`, `n_b −= n_e + (o_b − o₀) × f_e`. Allocates
/// nothing.
///
/// # Panics
/// As [`rnea_backward`], and on a body wrench naming a body the model does
/// not have.
pub fn rnea_backward_with_body_wrenches(
    model: &Model,
    data: &Data,
    rnea: &mut RneaData,
    gravity: f64,
    external: &[ExternalWrench],
    at_bodies: &[BodyWrench],
    tau_out: &mut [f64],
) -> SpatialWrench {
    assert_eq!(tau_out.len(), model.nq(), "tau_out has {} entries, the model {} joints", tau_out.len(), model.nq());
    assert_eq!(rnea.joint_force.len(), model.bodies().len(), "RNEA data was made for another model");
    let o0 = data.body_placements[0].translation.vector;
    let lift = Vector3::z() * gravity;
    let motion = &rnea.motion;
    for (b, body) in model.bodies().iter().enumerate() {
        let f = (motion.com_acceleration[b] + lift) * body.mass;
        let w = &motion.angular_velocity[b];
        let n = (data.body_coms[b].coords - o0).cross(&f)
            + world_inertia_times(model, data, b, &motion.angular_acceleration[b])
            + w.cross(&world_inertia_times(model, data, b, w));
        rnea.joint_force[b] = f;
        rnea.joint_moment[b] = n;
    }
    for e in external {
        let frame = &model.frames()[e.frame];
        let p = data.frame_placement(model, e.frame).translation.vector - o0;
        rnea.joint_force[frame.body] -= e.force;
        rnea.joint_moment[frame.body] -= e.moment + p.cross(&e.force);
    }
    for e in at_bodies {
        let p = data.body_placements[e.body].translation.vector - o0;
        rnea.joint_force[e.body] -= e.force;
        rnea.joint_moment[e.body] -= e.moment + p.cross(&e.force);
    }
    // Each moving joint's projected torque goes to its coordinate, a mimic
    // joint's times its multiplier (τ_source += multiplier · τ_mimic,
    // Pinocchio 3 mimic joints).
    tau_out.fill(0.0);
    for (m, joint) in model.moving_joints().iter().enumerate().rev() {
        let (b, p) = (joint.child, joint.parent);
        let c = model.coordinate(m);
        let placement = &data.body_placements[b];
        let axis = placement.rotation * joint.axis.into_inner();
        let (f, n) = (rnea.joint_force[b], rnea.joint_moment[b]);
        tau_out[c.index] += c.multiplier
            * match joint.kind {
                JointKind::Revolute => axis.dot(&(n - (placement.translation.vector - o0).cross(&f))),
                JointKind::Prismatic => axis.dot(&f),
            };
        rnea.joint_force[p] += f;
        rnea.joint_moment[p] += n;
    }
    SpatialWrench { force: rnea.joint_force[0], moment: rnea.joint_moment[0] }
}

/// Fixed-base RNEA: the base frame is the world frame and does not move;
/// joint positions `q` \[rad | m\], velocities `qd` and accelerations `qdd`
/// (each of length `model.nq()`), gravity `gravity` \[m/s², positive, along
/// world −z, i.e. the base's −z\]. Writes the joint torques \[N·m | N\]
/// into `tau_out` and returns the wrench the mount exerts on the base (about
/// the base origin). For a base fixed elsewhere, call [`rnea_floating`] with
/// [`BaseMotion::at_rest`] and no external wrench. Allocates nothing.
///
/// # Panics
/// On vectors of the wrong length or scratch made for another model.
#[allow(clippy::too_many_arguments)] // Pinocchio's signature: model, data, q, v, a, gravity, out
pub fn rnea_fixed(
    model: &Model,
    data: &mut Data,
    rnea: &mut RneaData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: f64,
    tau_out: &mut [f64],
) -> SpatialWrench {
    let base = BaseMotion::at_rest(Isometry3::identity());
    forward_motion(model, data, &mut rnea.motion, &base, q, qd, qdd);
    rnea_backward(model, data, rnea, gravity, &[], tau_out)
}

/// Floating-base RNEA: the base moves as `base` prescribes (pose, velocity
/// and classical acceleration in the world, [`BaseMotion`]), the joints as
/// `q`, `qd`, `qdd`, under gravity `gravity` \[m/s², positive, along −z\],
/// with `external` wrenches on the robot (the ground reactions at the
/// soles). Writes the joint torques \[N·m | N\] into `tau_out` and returns
/// the base wrench residual (world axes, about the base origin): zero when
/// the external wrenches are the ones the motion needs. Allocates nothing.
///
/// # Panics
/// On vectors of the wrong length, scratch made for another model, or an
/// external wrench at a frame the model does not have.
#[allow(clippy::too_many_arguments)] // Pinocchio's signature: model, data, q, v, a, fext, out
pub fn rnea_floating(
    model: &Model,
    data: &mut Data,
    rnea: &mut RneaData,
    base: &BaseMotion,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: f64,
    external: &[ExternalWrench],
    tau_out: &mut [f64],
) -> SpatialWrench {
    forward_motion(model, data, &mut rnea.motion, base, q, qd, qdd);
    rnea_backward(model, data, rnea, gravity, external, tau_out)
}

/// The total wrench the ground must supply for the motion of the last
/// forward pass into `rnea.motion` (without gravity folded in), under
/// gravity `gravity` \[m/s², positive, along −z\]: `Ṗ − M g⃗` and
/// `L̇_O − M c × g⃗`, world axes, **about the world origin**
/// ([`crate::stability::multibody_zmp::contact_wrench`]). Allocates nothing.
pub fn required_ground_wrench(model: &Model, data: &Data, rnea: &RneaData, gravity: f64) -> SpatialWrench {
    contact_wrench(model, data, &rnea.motion, gravity).into()
}

/// The base origin of the last forward pass (world) \[m\]: the point
/// [`rnea_backward`]'s base wrench is about.
pub fn base_origin(data: &Data) -> Point3<f64> {
    Point3::from(data.body_placements[0].translation.vector)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::STANDARD_GRAVITY as G;
    use crate::dynamics::motion::tests::{SmoothMotion, telescopic_biped};
    use crate::kinematics::{center_of_mass, com_jacobian};
    use crate::model::presets::{PRESETS, preset};
    use nalgebra::{Quaternion, Translation3};
    use serde_json::Value;

    fn models() -> Vec<Model> {
        let mut all: Vec<Model> = PRESETS.iter().map(|p| preset(p.id).unwrap().clone()).collect();
        all.push(telescopic_biped());
        all
    }

    /// With q̇ = q̈ = 0 and the base fixed, RNEA is the gravity torque
    /// `∂V/∂q` with `V = M g c_z`: `τ_j = M g J_com[z, 6 + j]`, from the CoM
    /// Jacobian of `kinematics/com.rs` (an independent route: subtree
    /// masses and first moments, no recursion of wrenches). The mount's
    /// wrench is the weight, `(0, 0, M g)`, with moment `(c − o₀) × (0, 0, M g)`.
    /// Both sides are a few dozen products of numbers of order 10–100:
    /// 1e-10 N·m is round-off with margin.
    #[test]
    fn at_rest_the_torques_are_the_gravity_torques() {
        for model in models() {
            let mut data = Data::new(&model);
            let mut rnea = RneaData::new(&model);
            let nq = model.nq();
            let zero = vec![0.0; nq];
            let mut tau = vec![0.0; nq];
            for s in 0..4 {
                let q: Vec<f64> = (0..nq).map(|i| 0.5 * ((i + 5 * s) as f64 * 0.9).sin()).collect();
                let mount = rnea_fixed(&model, &mut data, &mut rnea, &q, &zero, &zero, G, &mut tau);
                let c = center_of_mass(&model, &mut data);
                com_jacobian(&model, &mut data);
                let weight = model.total_mass() * G;
                for (j, t) in tau.iter().enumerate() {
                    let want = weight * data.com_jacobian[(2, 6 + j)];
                    assert!((t - want).abs() < 1e-10, "{} q{s} joint {j}: {t} vs {want}", model.name());
                }
                assert!(tau.iter().any(|t| t.abs() > 0.1), "{}: gravity must load some joint", model.name());
                let lift = Vector3::new(0.0, 0.0, weight);
                assert!((mount.force - lift).norm() < 1e-10);
                assert!((mount.moment - c.coords.cross(&lift)).norm() < 1e-10, "{}", model.name());
            }
        }
    }

    /// Floating base, no external wrench: the base residual is the whole
    /// robot's Newton–Euler, i.e. the ground wrench of
    /// [`required_ground_wrench`] (momentum rates minus gravity, computed by
    /// `multibody_zmp.rs` about the world origin) shifted to the base
    /// origin. Then applying exactly that wrench at one sole (any split
    /// would do) leaves no residual. Along a smooth motion on both presets
    /// and the telescopic model; 1e-9 N / N·m (terms of order 10³).
    #[test]
    fn the_base_wrench_is_the_momentum_rate_minus_gravity_and_vanishes_with_it_applied() {
        for model in models() {
            let smooth = SmoothMotion::new(&model);
            let (mut data, mut rnea) = (Data::new(&model), RneaData::new(&model));
            let mut tau = vec![0.0; model.nq()];
            let mut tau_split = vec![0.0; model.nq()];
            for t in [0.0, 0.4, 1.3] {
                let (q, qd, qdd) = smooth.joints(t);
                let base = smooth.base(t);
                let residual = rnea_floating(&model, &mut data, &mut rnea, &base, &q, &qd, &qdd, G, &[], &mut tau);
                let required = required_ground_wrench(&model, &data, &rnea, G);
                let o0 = base_origin(&data).coords;
                let want = required.shifted(&o0);
                let e = (residual.force - want.force).norm().max((residual.moment - want.moment).norm());
                assert!(e < 1e-9, "{} t = {t}: {residual:?} vs {want:?}", model.name());
                assert!(required.max_norm() > 10.0);

                // The required wrench split 70/30 between the soles (moments
                // about each sole origin) — consistent, so no residual.
                let soles: Vec<usize> = model.feet().iter().map(|f| f.sole_frame).collect();
                let ext: Vec<ExternalWrench> = soles
                    .iter()
                    .zip([0.7, 0.3])
                    .map(|(&frame, share)| {
                        let p = data.frame_placement(&model, frame).translation.vector;
                        let part = SpatialWrench { force: required.force * share, moment: required.moment * share };
                        let at = part.shifted(&p);
                        ExternalWrench { frame, force: at.force, moment: at.moment }
                    })
                    .collect();
                let r = rnea_floating(&model, &mut data, &mut rnea, &base, &q, &qd, &qdd, G, &ext, &mut tau_split);
                assert!(r.max_norm() < 1e-9, "{} t = {t}: residual {r:?}", model.name());
                assert!(tau.iter().zip(&tau_split).any(|(a, b)| (a - b).abs() > 1e-3), "contacts load the legs");
            }
        }
    }

    /// Floating-base RNEA with the base fixed at the identity and at rest is
    /// fixed-base RNEA, joint by joint (the same arithmetic).
    #[test]
    fn a_floating_base_held_still_is_a_fixed_base() {
        let model = preset("forrest").unwrap();
        let smooth = SmoothMotion::new(model);
        let (mut data, mut rnea) = (Data::new(model), RneaData::new(model));
        let (q, qd, qdd) = smooth.joints(0.7);
        let (mut a, mut b) = (vec![0.0; 12], vec![0.0; 12]);
        let mount = rnea_fixed(model, &mut data, &mut rnea, &q, &qd, &qdd, G, &mut a);
        let still = BaseMotion::at_rest(Isometry3::identity());
        let residual = rnea_floating(model, &mut data, &mut rnea, &still, &q, &qd, &qdd, G, &[], &mut b);
        assert_eq!(a, b);
        assert_eq!(mount, residual);
    }

    /// The power balance of the joints: along a motion with the base fixed,
    /// `Σ τ_j q̇_j = dE/dt` (kinetic plus potential energy), differentiated
    /// numerically (central differences, step 1e-5 s: truncation ≈ 1e-10 ×
    /// |E‴|, round-off ≈ 1e-16 |E| / h ≈ 1e-10 W): 1e-6 W. An identity
    /// that involves every velocity-dependent term.
    #[test]
    fn joint_power_is_the_rate_of_mechanical_energy() {
        for model in models() {
            let smooth = SmoothMotion::new(&model);
            let (mut data, mut rnea) = (Data::new(&model), RneaData::new(&model));
            let energy = |t: f64, data: &mut Data, rnea: &mut RneaData| {
                let (q, qd, qdd) = smooth.joints(t);
                let still = BaseMotion::at_rest(Isometry3::identity());
                forward_motion(&model, data, &mut rnea.motion, &still, &q, &qd, &qdd);
                let mut e = 0.0;
                for (b, body) in model.bodies().iter().enumerate() {
                    let v = rnea.motion.com_velocity[b];
                    let w = rnea.motion.angular_velocity[b];
                    e += 0.5 * body.mass * v.norm_squared() + 0.5 * w.dot(&world_inertia_times(&model, data, b, &w));
                    e += body.mass * G * data.body_coms[b].z;
                }
                e
            };
            let h = 1e-5;
            let mut tau = vec![0.0; model.nq()];
            for t in [0.2, 1.1] {
                let rate = (energy(t + h, &mut data, &mut rnea) - energy(t - h, &mut data, &mut rnea)) / (2.0 * h);
                let (q, qd, qdd) = smooth.joints(t);
                rnea_fixed(&model, &mut data, &mut rnea, &q, &qd, &qdd, G, &mut tau);
                let power: f64 = tau.iter().zip(&qd).map(|(t, v)| t * v).sum();
                assert!((power - rate).abs() < 1e-6, "{} t = {t}: {power} W vs dE/dt {rate} W", model.name());
                assert!(power.abs() > 0.1, "{}: the motion does work", model.name());
            }
        }
    }

    /// A wrench at a body origin is the same wrench at any frame of that
    /// body once its moment is carried to the frame origin: a sole frame's
    /// external wrench and the foot body's [`BodyWrench`] with
    /// `n_b = n_F + (p_F − o_b) × f` give the same torques and residual.
    /// Same arithmetic up to the order of two cross products: 1e-10.
    #[test]
    fn a_body_wrench_is_a_frame_wrench_moved_to_the_body_origin() {
        for model in models() {
            let smooth = SmoothMotion::new(&model);
            let (mut data, mut rnea) = (Data::new(&model), RneaData::new(&model));
            let (q, qd, qdd) = smooth.joints(0.9);
            let base = smooth.base(0.9);
            forward_motion(&model, &mut data, &mut rnea.motion, &base, &q, &qd, &qdd);
            let foot = &model.feet()[0];
            let frame = foot.sole_frame;
            let body = model.frames()[frame].body;
            let (force, moment) = (Vector3::new(12.0, -30.0, 250.0), Vector3::new(3.0, -7.0, 1.5));
            let p = data.frame_placement(&model, frame).translation.vector;
            let o = data.body_placements[body].translation.vector;
            let at_body = BodyWrench { body, force, moment: moment + (p - o).cross(&force) };
            let (mut a, mut b, mut none) = (vec![0.0; model.nq()], vec![0.0; model.nq()], vec![0.0; model.nq()]);
            let ext = [ExternalWrench { frame, force, moment }];
            let ra = rnea_backward(&model, &data, &mut rnea, G, &ext, &mut a);
            let rb = rnea_backward_with_body_wrenches(&model, &data, &mut rnea, G, &[], &[at_body], &mut b);
            rnea_backward(&model, &data, &mut rnea, G, &[], &mut none);
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() < 1e-10, "{}: {x} vs {y}", model.name());
            }
            assert!((ra.force - rb.force).norm() < 1e-10 && (ra.moment - rb.moment).norm() < 1e-10);
            assert!(a.iter().zip(&none).any(|(x, y)| (x - y).abs() > 1e-2), "the wrench loads the leg");
        }
    }

    // ---- Pinocchio reference --------------------------------------------------------------------

    const PINOCCHIO_FORREST: &str = include_str!("../../../tests/reference/pinocchio_forrest.json");

    fn floats(v: &Value) -> Vec<f64> {
        v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
    }

    fn vector(v: &Value) -> Vector3<f64> {
        let x = floats(v);
        assert_eq!(x.len(), 3);
        Vector3::new(x[0], x[1], x[2])
    }

    /// Runs every case of a reference JSON written by
    /// `tests/reference/pinocchio_forrest.py` through our RNEA and returns the
    /// largest difference (see [`matches_pinocchio_on_forrest`] for the
    /// conventions and the tolerance).
    fn compare_with_pinocchio(model: &Model, json: &str) -> f64 {
        let reference: Value = serde_json::from_str(json).unwrap();
        assert_eq!(reference["gravity"].as_f64().unwrap(), G);
        assert_eq!(reference["pinocchio_version"].as_str().unwrap(), "4.1.0");
        let order: Vec<usize> = reference["joint_names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| model.joint_index(n.as_str().unwrap()).unwrap())
            .collect();
        assert_eq!(order.len(), model.nq());
        let ours = |pin: &[f64]| {
            let mut v = vec![0.0; model.nq()];
            for (k, &j) in order.iter().enumerate() {
                v[j] = pin[k];
            }
            v
        };
        let (mut data, mut rnea) = (Data::new(model), RneaData::new(model));
        let mut tau = vec![0.0; model.nq()];
        let mut worst: f64 = 0.0;
        let mut check = |what: &str, got: &[f64], want: &[f64]| {
            assert_eq!(got.len(), want.len(), "{what}");
            for (k, (a, b)) in got.iter().zip(want).enumerate() {
                let e = (a - b).abs();
                assert!(e < 1e-9, "{}: {what}[{k}]: ours {a} vs Pinocchio {b} (error {e:e})", model.name());
                worst = worst.max(e);
            }
        };
        let cases = reference["cases"].as_array().unwrap();
        assert!(cases.len() >= 4);
        for case in cases {
            let name = case["name"].as_str().unwrap();
            let (q, qd, qdd) = (ours(&floats(&case["q"])), ours(&floats(&case["v"])), ours(&floats(&case["a"])));
            let zero = vec![0.0; model.nq()];

            rnea_fixed(model, &mut data, &mut rnea, &q, &qd, &qdd, G, &mut tau);
            check(&format!("{name}: fixed tau"), &tau, &ours(&floats(&case["fixed"]["tau"])));
            rnea_fixed(model, &mut data, &mut rnea, &q, &zero, &zero, G, &mut tau);
            check(&format!("{name}: gravity"), &tau, &ours(&floats(&case["fixed"]["gravity"])));

            let fl = &case["floating"];
            let b = &fl["base"];
            let quat = floats(&b["quaternion_xyzw"]);
            let rotation = UnitQuaternion::from_quaternion(Quaternion::new(quat[3], quat[0], quat[1], quat[2]));
            let base = BaseMotion {
                placement: Isometry3::from_parts(Translation3::from(vector(&b["position"])), rotation),
                linear_velocity: vector(&b["linear_velocity"]),
                angular_velocity: vector(&b["angular_velocity"]),
                linear_acceleration: vector(&b["linear_acceleration"]),
                angular_acceleration: vector(&b["angular_acceleration"]),
            };
            let external: Vec<ExternalWrench> = fl["external"]
                .as_array()
                .unwrap()
                .iter()
                .map(|w| {
                    let frame = w["frame"].as_str().unwrap();
                    ExternalWrench::at(model, frame, vector(&w["force"]), vector(&w["moment"])).unwrap()
                })
                .collect();
            assert_eq!(external.len(), 2);
            for (key, ext) in [("tau", &[][..]), ("tau_with_external", &external[..])] {
                let want = floats(&fl[key]);
                let residual = rnea_floating(model, &mut data, &mut rnea, &base, &q, &qd, &qdd, G, ext, &mut tau);
                let local = residual.in_frame(&base.placement.rotation);
                let base6: Vec<f64> = local.force.iter().chain(local.moment.iter()).copied().collect();
                check(&format!("{name}: free-flyer {key} (base wrench, local)"), &base6, &want[..6]);
                check(&format!("{name}: free-flyer {key} (joints)"), &tau, &ours(&want[6..]));
            }
        }
        worst
    }

    /// Our RNEA against Pinocchio 4.1.0's on FORREST, which
    /// `tests/reference/pinocchio_forrest.py` builds independently from
    /// Zhu & Thomas 2023's Table 4 (see its header for the readings and the
    /// conventions). Per case: fixed-base RNEA and generalised gravity, and
    /// free-flyer RNEA without and with external wrenches at both soles.
    ///
    /// Conventions converted here: Pinocchio's joints are matched by name;
    /// its free-flyer input was converted by the script from our
    /// world-frame classical base motion (`v = (Rᵀ v₀, Rᵀ ω₀)`,
    /// `a = (Rᵀ (a₀ − ω₀ × v₀), Rᵀ ω̇₀)`, the JSON keeps both); the first six
    /// entries of its free-flyer `tau` are the base wrench in the **local**
    /// base frame about the base origin, which is our residual expressed in
    /// the base frame ([`SpatialWrench::in_frame`]).
    ///
    /// Tolerance 1e-9 (N·m, N): both sides evaluate the same equations in
    /// double precision on numbers of order 1–100 (torques up to ~400 N·m,
    /// lever arms ≤ 1 m, rates ≤ 10), with different but equally
    /// well-conditioned operation orders (Pinocchio's local spatial algebra,
    /// our world-frame classical vectors): the round-off is ≈ 100 ε × 400 ≈
    /// 1e-11, and the JSON holds every number to 17 significant digits.
    /// Any modelling difference (an inertia, a lever arm, a frame) shows at
    /// 1e-3 or more. Measured: 1.7e-13.
    #[test]
    fn matches_pinocchio_on_forrest() {
        let worst = compare_with_pinocchio(preset("forrest").unwrap(), PINOCCHIO_FORREST);
        eprintln!("RNEA vs Pinocchio 4.1.0 on FORREST: worst difference {worst:.1e}");
    }

    const PINOCCHIO_BIPED12: &str = include_str!("../../../tests/reference/pinocchio_biped12.json");
    const BIPED12_URDF: &str = include_str!("../../../tests/data/biped12.urdf");

    /// The same comparison on `tests/data/biped12.urdf`, read by our URDF
    /// import (fixed joints merged into their parents, the IMU's
    /// mass lumped into the pelvis with a product of inertia) and by
    /// Pinocchio's own URDF parser: RNEA and the import checked together.
    /// Same tolerance.
    #[test]
    fn matches_pinocchio_on_the_urdf_biped() {
        use crate::model::urdf::{UrdfFoot, import};
        let feet = [
            UrdfFoot { side: crate::model::Side::Left, link: "l_sole".into(), sole: None },
            UrdfFoot { side: crate::model::Side::Right, link: "r_sole".into(), sole: None },
        ];
        let (model, _) =
            import(BIPED12_URDF, &feet, None, &crate::model::urdf::TEST_CAPS, &Default::default()).unwrap();
        let worst = compare_with_pinocchio(&model, PINOCCHIO_BIPED12);
        eprintln!("RNEA vs Pinocchio 4.1.0 on biped12.urdf: worst difference {worst:.1e}");
    }
}
