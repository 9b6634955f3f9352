//! Dynamics: how the bodies of the tree move (velocities and accelerations),
//! the forces and torques that motion needs, and how the ground supplies
//! them.
//!
//! - [`motion`]: the forward recursion of body velocities and accelerations
//!   from the base motion and `(q, q̇, q̈)` — the first pass of the recursive
//!   Newton–Euler algorithm (Featherstone, *Rigid Body Dynamics Algorithms*,
//!   2008, §5.3; Pinocchio's `forwardKinematics(model, data, q, v, a)`).
//! - [`rnea`]: RNEA's backward pass on it — joint torques for a fixed or a
//!   floating base with external wrenches, the base wrench residual and the
//!   total wrench the ground must supply.
//! - [`crba`]: the joint-space mass matrix `M(q)` by the composite-rigid-body
//!   algorithm (Featherstone 2008, §6.2), fixed or floating base.
//! - [`contact`]: that ground wrench split over the feet in contact (the
//!   stance foot in single support, a small QP in double support; Zhu & Thomas 2023
//!   eqs 54–56), with each foot's CoP.
//! - [`inverse`]: the pipeline for one sample and for a sampled trajectory:
//!   ground wrench → feet → floating-base RNEA → joint torques.
//!
//! The momentum of the whole body, its rate and the multibody ZMP that
//! follow from the forward pass are in [`crate::stability::multibody_zmp`].

pub mod contact;
pub mod crba;
pub mod inverse;
pub mod motion;
pub mod rnea;

pub use motion::{BaseMotion, MotionData, forward_motion};
pub use rnea::{
    BodyWrench, ExternalWrench, RneaData, SpatialWrench, rnea_backward, rnea_backward_with_body_wrenches, rnea_fixed,
    rnea_floating,
};
