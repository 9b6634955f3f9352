//! Gear or harmonic drive: a constant ratio between motor and joint.
//!
//! With ratio N = ω_motor / q̇ (N > 0; a gear that reverses direction is
//! the same drive for sizing):
//!
//! ```text
//! ω_m = N q̇,      θ_m = N q
//! τ_m = τ / (N η_f)      motoring    (τ q̇ ≥ 0)
//! τ_m = τ η_b / N        back-driven (τ q̇ < 0)
//! J_reflected = N² J_m   (rotor and gear input inertia seen at the joint)
//! ```
//!
//! The efficiencies are parameters. [`GearParams::harmonic`] uses
//! [`HARMONIC_DRIVE_EFFICIENCY`], an assumed mid-range value: strain-wave
//! gear efficiency depends strongly on ratio, input speed, load torque
//! and temperature, and is lower back-driven. No seed paper gives one
//! (FORREST's SENSODRIVE hip actuators, Zhu & Thomas 2023 §3.1, have harmonic gears
//! of unpublished ratio); replace it with the catalogue's curve at the
//! operating point.

use super::{ActuatorLoad, ActuatorState, DriveError, DriveParam, Efficiency, JointState, LimitFlags};

/// Assumed efficiency of a harmonic drive: 80 % motoring, 70 %
/// back-driven (see the module doc; not from a catalogue).
pub const HARMONIC_DRIVE_EFFICIENCY: Efficiency = Efficiency { forward: 0.8, backward: 0.7 };

/// A gear drive's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearParams {
    /// Reduction ratio N = ω_motor / q̇ \[1\], > 0.
    pub ratio: f64,
    /// Motoring and back-driven efficiency.
    pub efficiency: Efficiency,
}

impl GearParams {
    /// A lossless gear of ratio `ratio`.
    pub fn ideal(ratio: f64) -> GearParams {
        GearParams { ratio, efficiency: Efficiency::IDEAL }
    }

    /// A harmonic drive of ratio `ratio` with [`HARMONIC_DRIVE_EFFICIENCY`].
    pub fn harmonic(ratio: f64) -> GearParams {
        GearParams { ratio, efficiency: HARMONIC_DRIVE_EFFICIENCY }
    }
}

/// A validated gear drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearDrive {
    params: GearParams,
}

impl GearDrive {
    /// Checks the ratio (finite, > 0) and the efficiencies.
    pub fn new(params: GearParams) -> Result<GearDrive, DriveError> {
        super::positive(params.ratio, DriveParam::Ratio)?;
        params.efficiency.validate(DriveParam::Efficiency)?;
        Ok(GearDrive { params })
    }

    /// The parameters.
    pub fn params(&self) -> &GearParams {
        &self.params
    }

    /// Joint → motor (see the module doc). Motor angle `N q` \[rad\].
    pub fn to_actuator(&self, joint: JointState) -> Result<ActuatorState, DriveError> {
        super::check_joint(&joint)?;
        let n = self.params.ratio;
        super::ratio_to_actuator(n, self.params.efficiency, joint, n * joint.position, LimitFlags::default())
    }

    /// Motor → joint at joint position `position` \[rad\].
    pub fn to_joint(&self, position: f64, motor: ActuatorLoad) -> Result<JointState, DriveError> {
        super::check_load(position, &motor)?;
        super::ratio_to_joint(self.params.ratio, self.params.efficiency, position, motor)
    }

    /// `N² J_m` \[kg·m²\] for a rotor (plus gear input) inertia `rotor_inertia`
    /// \[kg·m²\].
    pub fn reflected_inertia(&self, rotor_inertia: f64) -> Result<f64, DriveError> {
        super::check_inertia(rotor_inertia)?;
        super::finite(self.params.ratio.powi(2) * rotor_inertia, "reflected inertia")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::PowerFlow;

    /// N = 100, η_f = 0.8: τ = 40 N·m at q̇ = 2 rad/s is 80 W at the joint;
    /// the motor turns at 200 rad/s with τ_m = 40/(100·0.8) = 0.5 N·m,
    /// 100 W = 80 W / 0.8. Back-driven (τ = −40 N·m, η_b = 0.7):
    /// τ_m = −40·0.7/100 = −0.28 N·m, −56 W = −80 W × 0.7.
    #[test]
    fn harmonic_drive_by_hand() {
        let g = GearDrive::new(GearParams::harmonic(100.0)).unwrap();
        let m = g.to_actuator(JointState { position: 0.1, velocity: 2.0, effort: 40.0 }).unwrap();
        assert!((m.velocity - 200.0).abs() < 1e-12 && (m.effort - 0.5).abs() < 1e-12);
        assert!((m.position - 10.0).abs() < 1e-12 && (m.power() - 100.0).abs() < 1e-10);
        assert_eq!(m.flow, PowerFlow::Motoring);
        let b = g.to_actuator(JointState { position: 0.1, velocity: 2.0, effort: -40.0 }).unwrap();
        assert!((b.effort + 0.28).abs() < 1e-12 && (b.power() + 56.0).abs() < 1e-10);
        assert_eq!(b.flow, PowerFlow::BackDriven);
        // Holding: zero speed is motoring, τ_m = τ/(N η_f).
        let h = g.to_actuator(JointState { position: 0.0, velocity: 0.0, effort: 40.0 }).unwrap();
        assert!((h.effort - 0.5).abs() < 1e-12 && h.flow == PowerFlow::Motoring);
        // J_m = 1e-5 kg·m² appears as 100² · 1e-5 = 0.1 kg·m².
        assert!((g.reflected_inertia(1e-5).unwrap() - 0.1).abs() < 1e-12);
    }

    /// Motor → joint undoes joint → motor in all four quadrants.
    #[test]
    fn round_trip_in_all_quadrants() {
        let g =
            GearDrive::new(GearParams { ratio: 50.0, efficiency: Efficiency { forward: 0.9, backward: 0.6 } }).unwrap();
        for (v, t) in [(1.0, 3.0), (1.0, -3.0), (-1.0, 3.0), (-1.0, -3.0), (0.0, 3.0)] {
            let joint = JointState { position: 0.2, velocity: v, effort: t };
            let m = g.to_actuator(joint).unwrap();
            let back = g.to_joint(0.2, m.load()).unwrap();
            assert!((back.effort - t).abs() < 1e-12 && (back.velocity - v).abs() < 1e-12, "{v} {t}");
            let expected = if joint.power() >= 0.0 { joint.power() / 0.9 } else { joint.power() * 0.6 };
            assert!((m.power() - expected).abs() < 1e-12);
        }
    }

    /// Bad parameters and inputs are errors.
    #[test]
    fn rejects_bad_input() {
        assert!(matches!(
            GearDrive::new(GearParams::ideal(0.0)),
            Err(DriveError::Parameter { field: DriveParam::Ratio, .. })
        ));
        assert!(GearDrive::new(GearParams::ideal(f64::INFINITY)).is_err());
        let g = GearDrive::new(GearParams::ideal(10.0)).unwrap();
        let nan = JointState { position: 0.0, velocity: f64::NAN, effort: 1.0 };
        assert_eq!(g.to_actuator(nan), Err(DriveError::NonFinite { field: "joint" }));
        assert!(g.reflected_inertia(-1.0).is_err());
    }
}
