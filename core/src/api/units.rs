//! The units a reply names beside a number whose unit depends on the joint
//! or the actuator it belongs to (a revolute joint's angle in rad, a
//! prismatic one's length in m): one closed set, so the schema lists them.

use crate::model::JointKind;
use serde::{Deserialize, Serialize};

/// A unit named in a reply.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub enum Unit {
    /// An angle (radian).
    #[serde(rename = "rad")]
    Radian,
    /// A length (metre).
    #[serde(rename = "m")]
    Metre,
    /// A torque (newton metre).
    #[serde(rename = "N·m")]
    NewtonMetre,
    /// A force (newton).
    #[serde(rename = "N")]
    Newton,
    /// An angular speed (radian per second).
    #[serde(rename = "rad/s")]
    RadianPerSecond,
    /// A linear speed (metre per second).
    #[serde(rename = "m/s")]
    MetrePerSecond,
    /// A ratio of two like quantities (a duty cycle).
    #[serde(rename = "fraction")]
    Fraction,
}

impl Unit {
    /// A joint position's unit.
    pub fn position(kind: JointKind) -> Unit {
        match kind {
            JointKind::Revolute => Unit::Radian,
            JointKind::Prismatic => Unit::Metre,
        }
    }

    /// A joint effort's unit.
    pub fn effort(kind: JointKind) -> Unit {
        match kind {
            JointKind::Revolute => Unit::NewtonMetre,
            JointKind::Prismatic => Unit::Newton,
        }
    }

    /// A joint speed's unit.
    pub fn speed(kind: JointKind) -> Unit {
        match kind {
            JointKind::Revolute => Unit::RadianPerSecond,
            JointKind::Prismatic => Unit::MetrePerSecond,
        }
    }
}
