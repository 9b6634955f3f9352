//! gaitlab-core: the numerical core of gaitlab, a calculator for people who
//! design and program walking robots.
//!
//! Everything here is pure computation: no I/O, no clock, no environment, no
//! randomness, and no panics on input (ARCHITECTURE.md, "core"). The robot
//! [`model::Model`] is built once, validated, and never modified; per-call
//! scratch lives in [`model::Data`] (Pinocchio's Model/Data split).
//!
//! Units are SI and angles are radians throughout. Frames follow ROS REP 103:
//! world x forward, y left, z up, gravity along −z.
//!
//! Modules:
//! - [`model`]: the kinematic tree with a floating base, its builder and
//!   validation, the built-in presets and URDF import;
//! - [`kinematics`]: forward kinematics, centre of mass and its Jacobian,
//!   frame Jacobians, leg IK and CoM inverse kinematics (CCGD and Newton);
//! - [`dynamics`]: floating-base recursive Newton–Euler (inverse dynamics),
//!   the contact-wrench split between the feet, centroidal momentum;
//! - [`gait`]: footstep plans and the five pattern generators (LIPM, ZMP
//!   preview control, capture point, extended capture point, ZMP QP), swing
//!   trajectories and joint trajectories by CoM IK;
//! - [`stability`]: support polygons, ZMP and capture-point margins, the
//!   multibody ZMP, F/T-sensor ZMP, static stability on slopes, friction,
//!   push recovery;
//! - [`actuation`]: drive models (gear, ball-screw knee, two-slider
//!   parallel ankle, linear actuator on a link, direct servo) mapping joint
//!   torque and speed to the actuator's and back, with efficiencies and
//!   reflected inertia, the actuator catalogue and actuator sizing;
//! - [`parallelogram`]: the planar parallelogram biped of Virgala et al.
//!   2022 (its own model: kinematics, slopes, static gait, turning, loads);
//! - [`cancel`]: the caller's cooperative stop token every long loop polls;
//! - [`api`]: the only serializable types — the versioned wire contract — and
//!   one pure function per API operation.

pub mod actuation;
pub mod api;
pub mod cancel;
pub mod dynamics;
pub mod gait;
pub mod kinematics;
pub mod model;
pub mod parallelogram;
pub mod stability;

/// Standard gravity [m/s²], positive; gravity acts along world −z.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// [`STANDARD_GRAVITY`], for the wire types' `#[serde(default = …)]`.
pub(crate) fn standard_gravity() -> f64 {
    STANDARD_GRAVITY
}
