//! Kinematics: where every body is, where the centre of mass is, and how it
//! moves with the base and the joints.

mod com;
pub mod com_ik;
mod forward;
mod frame_jacobian;
pub mod leg_ik;

pub use com::{center_of_mass, com_jacobian};
pub use com_ik::ComIk;
pub use forward::{forward_kinematics, joint_motion};
pub use frame_jacobian::{frame_jacobian_columns_to, frame_jacobian_to, point_jacobian_to};
pub use leg_ik::LegIk;
