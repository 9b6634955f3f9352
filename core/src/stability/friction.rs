//! The friction-cone check of a contact force: does it stay inside the
//! Coulomb cone, and by how much.
//!
//! For a contact with unit normal `n` (out of the ground, into the foot)
//! and a force `f` the ground applies to the foot:
//!
//! ```text
//! f_n = f · n,    f_t = |f − f_n n|,
//! holds  ⇔  f_n > 0  and  f_t ≤ μ f_n,
//! margin (force) = μ f_n − f_t  [N],    utilisation = f_t / (μ f_n)  [1].
//! ```
//!
//! The cone is the exact (circular) Coulomb cone, not a linearised pyramid.
//! A non-positive normal force is no contact: the verdict is
//! [`FrictionVerdict::NoContact`], the force margin `μ f_n − f_t` is still
//! reported (it is ≤ −f_t, at most 0) and the utilisation is `None` (it has
//! no meaning without a normal force). The normal defaults to world +z
//! ([`friction_check_flat`]); on a slope, pass the slope normal.
//!
//! The friction coefficient is a parameter. Virgala et al. 2022 (§7.2, the SolidWorks
//! Motion simulation of walking on an 8° slope) takes the static coefficient
//! of rubber on dry concrete, 0.8 ([`RUBBER_ON_DRY_CONCRETE`]).
//!
//! Units: newtons; μ and the utilisation are dimensionless.

use nalgebra::Vector3;
use std::fmt;

/// Static friction coefficient of rubber on dry concrete, as Virgala et al. 2022 uses
/// it for its inclined-plane simulation (§7.2, its ref. 42).
pub const RUBBER_ON_DRY_CONCRETE: f64 = 0.8;

/// Whether the force stays in the cone.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrictionVerdict {
    /// `f_n > 0` and `f_t ≤ μ f_n`: the contact sticks.
    Holds,
    /// `f_n > 0` and `f_t > μ f_n`: the contact slips.
    Slips,
    /// `f_n ≤ 0`: the ground would have to pull; there is no contact.
    NoContact,
}

/// The check of one contact force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionCheck {
    /// The verdict.
    pub verdict: FrictionVerdict,
    /// Normal force `f · n` \[N\] (positive pushes the foot out of the ground).
    pub normal_force: f64,
    /// Magnitude of the tangential force \[N\].
    pub tangential_force: f64,
    /// `μ f_n − f_t` \[N\]: positive inside the cone.
    pub margin: f64,
    /// `f_t / (μ f_n)` \[1\]: below 1 inside the cone; `None` without
    /// contact.
    pub utilisation: Option<f64>,
}

impl FrictionCheck {
    /// True when the contact holds.
    pub fn holds(&self) -> bool {
        self.verdict == FrictionVerdict::Holds
    }
}

/// What is wrong with an input.
#[derive(Debug, Clone, PartialEq)]
pub enum FrictionError {
    /// The force is not finite.
    Force,
    /// The normal is not finite or has zero length.
    Normal,
    /// μ is not finite and > 0.
    Coefficient {
        /// The value given.
        value: f64,
    },
}

impl fmt::Display for FrictionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Force => write!(f, "the contact force is not finite"),
            Self::Normal => write!(f, "the contact normal must be finite and non-zero"),
            Self::Coefficient { value } => write!(f, "the friction coefficient must be finite and > 0, got {value}"),
        }
    }
}

impl std::error::Error for FrictionError {}

/// Checks `force` \[N\] (the ground's force on the foot) against the cone
/// of coefficient `mu` about `normal` (any length > 0; normalised here).
pub fn friction_check(force: &Vector3<f64>, normal: &Vector3<f64>, mu: f64) -> Result<FrictionCheck, FrictionError> {
    if !force.iter().all(|x| x.is_finite()) {
        return Err(FrictionError::Force);
    }
    let length = normal.norm();
    if !(normal.iter().all(|x| x.is_finite()) && length > 0.0 && length.is_finite()) {
        return Err(FrictionError::Normal);
    }
    if !(mu.is_finite() && mu > 0.0) {
        return Err(FrictionError::Coefficient { value: mu });
    }
    let n = normal / length;
    let normal_force = force.dot(&n);
    let tangential_force = (force - n * normal_force).norm();
    let margin = mu * normal_force - tangential_force;
    let (verdict, utilisation) = if normal_force > 0.0 {
        let verdict = if margin >= 0.0 { FrictionVerdict::Holds } else { FrictionVerdict::Slips };
        (verdict, Some(tangential_force / (mu * normal_force)))
    } else {
        (FrictionVerdict::NoContact, None)
    };
    let check = FrictionCheck { verdict, normal_force, tangential_force, margin, utilisation };
    // A finite force, a unit normal and a finite μ give finite numbers,
    // except `μ f_n` overflowing for forces near f64::MAX.
    let finite = margin.is_finite() && utilisation.is_none_or(f64::is_finite);
    if finite { Ok(check) } else { Err(FrictionError::Force) }
}

/// [`friction_check`] on level ground: the normal is world +z.
pub fn friction_check_flat(force: &Vector3<f64>, mu: f64) -> Result<FrictionCheck, FrictionError> {
    friction_check(force, &Vector3::z(), mu)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Level ground, μ = 0.8, f = (30, 40, 100) N: f_n = 100 N,
    /// f_t = √(30² + 40²) = 50 N, margin = 80 − 50 = 30 N,
    /// utilisation = 50/80 = 0.625. Round-off only (1e-12).
    #[test]
    fn inside_the_cone_by_hand() {
        let c = friction_check_flat(&Vector3::new(30.0, 40.0, 100.0), RUBBER_ON_DRY_CONCRETE).unwrap();
        assert_eq!(c.verdict, FrictionVerdict::Holds);
        assert!((c.normal_force - 100.0).abs() < 1e-12 && (c.tangential_force - 50.0).abs() < 1e-12);
        assert!((c.margin - 30.0).abs() < 1e-12 && (c.utilisation.unwrap() - 0.625).abs() < 1e-12);
    }

    /// f = (60, 80, 100) N: f_t = 100 N > 80 N, margin −20 N, utilisation
    /// 1.25. On the cone's surface (f_t = μ f_n = 80 N) the contact holds
    /// with margin 0.
    #[test]
    fn outside_and_on_the_cone_by_hand() {
        let c = friction_check_flat(&Vector3::new(60.0, 80.0, 100.0), 0.8).unwrap();
        assert_eq!(c.verdict, FrictionVerdict::Slips);
        assert!((c.margin + 20.0).abs() < 1e-12 && (c.utilisation.unwrap() - 1.25).abs() < 1e-12);
        let edge = friction_check_flat(&Vector3::new(80.0, 0.0, 100.0), 0.8).unwrap();
        assert!(edge.holds() && edge.margin.abs() < 1e-12);
    }

    /// On a slope of φ with the normal (−sin φ, 0, cos φ), the weight of a
    /// standing body, f = (0, 0, W), has f_n = W cos φ and f_t = W sin φ:
    /// it holds exactly up to tan φ = μ. W = 100 N, φ = 0.5 rad:
    /// f_n = 87.758 N, f_t = 47.943 N, margin = 0.8·87.758 − 47.943
    /// = 22.264 N. Just past atan 0.8 it slips.
    #[test]
    fn on_a_slope_the_weight_holds_up_to_atan_mu() {
        let slope_normal = |phi: f64| Vector3::new(-phi.sin(), 0.0, phi.cos());
        let w = Vector3::new(0.0, 0.0, 100.0);
        let c = friction_check(&w, &slope_normal(0.5), 0.8).unwrap();
        let (fn_, ft) = (100.0 * 0.5f64.cos(), 100.0 * 0.5f64.sin());
        assert!((c.normal_force - fn_).abs() < 1e-12 && (c.tangential_force - ft).abs() < 1e-12);
        assert!((c.margin - (0.8 * fn_ - ft)).abs() < 1e-12 && c.holds());
        let limit = 0.8f64.atan();
        assert!(friction_check(&w, &slope_normal(limit - 1e-9), 0.8).unwrap().holds());
        assert_eq!(friction_check(&w, &slope_normal(limit + 1e-9), 0.8).unwrap().verdict, FrictionVerdict::Slips);
        // The normal's length does not matter.
        assert_eq!(friction_check(&w, &(slope_normal(0.5) * 3.0), 0.8).unwrap().verdict, c.verdict);
    }

    /// A pulling or zero normal force is no contact, with no utilisation;
    /// bad inputs are errors.
    #[test]
    fn no_contact_and_bad_inputs() {
        let c = friction_check_flat(&Vector3::new(3.0, 4.0, -10.0), 0.8).unwrap();
        assert_eq!(c.verdict, FrictionVerdict::NoContact);
        assert_eq!(c.utilisation, None);
        assert!((c.margin - (-8.0 - 5.0)).abs() < 1e-12);
        assert_eq!(friction_check_flat(&Vector3::zeros(), 0.8).unwrap().verdict, FrictionVerdict::NoContact);
        assert_eq!(friction_check_flat(&Vector3::new(f64::NAN, 0.0, 1.0), 0.8), Err(FrictionError::Force));
        assert_eq!(friction_check(&Vector3::z(), &Vector3::zeros(), 0.8), Err(FrictionError::Normal));
        assert_eq!(friction_check_flat(&Vector3::z(), 0.0), Err(FrictionError::Coefficient { value: 0.0 }));
    }
}
