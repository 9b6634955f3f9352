//! A hobby servo driving its joint directly (Virgala et al. 2022's HS-645MG ankle
//! joints and HS-82MG foot pads): the servo horn is the joint.
//!
//! ```text
//! θ_servo = q − offset,   ω_servo = q̇,   τ_servo = τ,   J_reflected = J_servo
//! ```
//!
//! The servo's gearbox losses are inside its rating (a servo is rated at
//! the horn), so the drive itself is lossless. The servo's torque, speed
//! and travel ratings are the catalogue's job.

use super::{ActuatorLoad, ActuatorState, DriveError, DriveParam, Efficiency, JointState, LimitFlags};

/// A direct servo's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ServoParams {
    /// Joint position at which the servo is at its centre \[rad\]: the
    /// servo angle is `q − mounting_offset_rad`. Default 0.
    pub mounting_offset_rad: f64,
}

/// A validated direct servo.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ServoDrive {
    params: ServoParams,
}

impl ServoDrive {
    /// Checks the offset is finite.
    pub fn new(params: ServoParams) -> Result<ServoDrive, DriveError> {
        let value = params.mounting_offset_rad;
        if !value.is_finite() {
            return Err(DriveError::Parameter { field: DriveParam::MountingOffset, value, expected: "finite" });
        }
        Ok(ServoDrive { params })
    }

    /// The parameters.
    pub fn params(&self) -> &ServoParams {
        &self.params
    }

    /// Joint → servo: the same speed and torque; servo angle `q − offset`.
    pub fn to_actuator(&self, joint: JointState) -> Result<ActuatorState, DriveError> {
        super::check_joint(&joint)?;
        let position = joint.position - self.params.mounting_offset_rad;
        super::ratio_to_actuator(1.0, Efficiency::IDEAL, joint, position, LimitFlags::default())
    }

    /// Servo → joint at joint position `position` \[rad\].
    pub fn to_joint(&self, position: f64, servo: ActuatorLoad) -> Result<JointState, DriveError> {
        super::check_load(position, &servo)?;
        super::ratio_to_joint(1.0, Efficiency::IDEAL, position, servo)
    }

    /// The servo's output-side inertia `inertia` \[kg·m²\], as it is.
    pub fn reflected_inertia(&self, inertia: f64) -> Result<f64, DriveError> {
        super::check_inertia(inertia)?;
        Ok(inertia)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Virgala et al. 2022 §7: the HS-645MG's largest load is 585 N·mm = 0.585 N·m; a
    /// direct servo sees exactly that, at the joint's speed, with the
    /// angle shifted by the mounting offset (0.2 rad here); the inverse
    /// map gives the joint back.
    #[test]
    fn identity_with_offset() {
        let s = ServoDrive::new(ServoParams { mounting_offset_rad: 0.2 }).unwrap();
        let joint = JointState { position: 0.5, velocity: -1.5, effort: 0.585 };
        let a = s.to_actuator(joint).unwrap();
        assert_eq!((a.velocity, a.effort), (-1.5, 0.585));
        assert!((a.position - 0.3).abs() < 1e-15 && !a.limits.any());
        assert_eq!(a.power(), joint.power());
        assert_eq!(s.to_joint(0.5, a.load()).unwrap(), joint);
        assert_eq!(s.reflected_inertia(2e-6).unwrap(), 2e-6);
        assert!(ServoDrive::new(ServoParams { mounting_offset_rad: f64::NAN }).is_err());
    }
}
