//! Zhu & Thomas 2023's ball-screw knee (FORREST, §3.2 and §4.2, eqs 1–9): a motor
//! turns a ball screw of pitch p whose nut pushes, through a compression
//! spring, on a rod between a pivot A on the thigh and a pivot B on the
//! calf.
//!
//! In the knee frame O (the knee axis at the origin, the thigh fixed), the
//! calf pivot moves with the knee angle q4 (eqs 1–2):
//!
//! ```text
//! A = (0.235, 0.065) m,   B = (−0.08, 0.065) m at q4 = 0,   B* = R(q4) B
//! ℓ(q4)  = |AB*|                                   screw length
//! h      = 2η/ℓ,  η = √(s(s−|OA|)(s−|OB*|)(s−ℓ)),  s = (|OA|+|OB*|+ℓ)/2     (eq 5)
//! J_AB   = dℓ/dq4 = (A × B*)/ℓ,   |J_AB| = h                                (eq 9)
//! q19    = atan2(x_A − x_B*, y_A − y_B*),   q20 = q19 − q4                  (eqs 3–4)
//! ω_k    = ω_m p / (2π h)       (eq 6 in SI: eq 6's n_m p / (60 h) has n_m in rpm)
//! τ_k    = 2π τ_m h / p         (eq 7, ideal; here with η_f or η_b)
//! F      = τ_k / J_AB = 2π τ_m / p                 screw axial force (ideal)
//! k_k    = k_s J_AB² = k_s h²   (eq 8: k_s h / J_AB⁻¹ with J_AB = h)
//! ```
//!
//! The ratio motor angle per knee angle is `N = 2π J_AB / p`; the motor
//! angle reported is `2π (ℓ(q4) − ℓ(0)) / p` (positive extends the screw),
//! and the rotor inertia J_m appears at the knee as `N² J_m`.
//!
//! **Eq 8, derived.** With the motor locked, the nut is fixed on the screw
//! and a knee rotation δq changes the pivot distance by δℓ = J_AB δq, all
//! of it taken by the spring: δF = −k_s J_AB δq. The knee torque is
//! τ = F J_AB, so the restoring stiffness is
//! `k = −dτ/dq = k_s J_AB² − F dJ_AB/dq`. Eq 8 is the first term (no
//! spring preload, F = 0); [`BallScrewKnee::stiffness_under_load`] adds
//! the second, with `dJ_AB/dq = (A·B*)/ℓ − (A × B*)²/ℓ³`.
//!
//! **The peak near 60°.** h is the height of the triangle O–A–B* over AB*;
//! with a = |OA| = 0.24382 m > b = |OB| = 0.10308 m it is largest, h = b,
//! when the angle at B* is a right angle (cos ∠AOB* = b/a). For these
//! points that is at **q4 = −1.0551 rad = −60.45°** (60.45° of flexion),
//! where the knee torque (∝ h) and stiffness (∝ h²) peak at
//! 2π τ_m b/p and k_s b² = 786 N·m/rad and the speed (∝ 1/h) is lowest:
//! the paper's "highest at 60°" holds, with the flexion sign below.
//!
//! **Readings of the paper** (all readings of the papers: docs/papers.md):
//! - With R(q4) counter-clockwise as printed, flexion is a **negative**
//!   q4: only then does h peak near 60° of flexion (for positive q4 the
//!   peak would sit at +169.5°). gaitlab's FORREST preset also has knee
//!   flexion negative, so the preset's knee angle is q4.
//! - The text says the thigh lies along y, but A = (0.235, 0.065) puts the
//!   thigh along +x (0.235 m along a 0.405 m thigh) with both pivots
//!   0.065 m to one side of the leg: the numbers are used as printed.
//! - Eq 3 is read as `atan2(Δx, Δy)`: the angle of AB* from the y axis.
//! - Eq 6 is right for n_m in rpm (n_m/60 rev/s × p = nut speed); its SI
//!   form is above. Eqs 6–7 have no efficiency; a ball screw has one, so
//!   the default here is [`BALL_SCREW_EFFICIENCY`] and the paper's curves
//!   are reproduced with [`Efficiency::IDEAL`].
//! - **Dead centres.** A, O and B* are collinear at q4 = −125.44°
//!   (−2.1894 rad) and q4 = +54.56°: the screw cannot drive the knee
//!   beyond, so the drive works in the open range (−2.1894, 0.9522) rad
//!   ([`BallScrewKnee::working_range`]). The FORREST preset's chosen knee
//!   limit of −2.2 rad lies 0.6° past the flexion dead centre.
//! - **Table 2** (knee: 195 N·m, 15.8 rpm) is read as the rating at the
//!   lever arm's peak, where the torque is highest and the speed lowest;
//!   it implies a motor (with whatever gearing precedes the screw) of
//!   1.204 N·m and 268 rad/s = 2558 rpm through an ideal screw
//!   ([`BallScrewKnee::motor_limits_from_rating`]).
//! - **The spring** (§3.2: 74 N/mm, 1800 N max): 195 N·m at h = 0.10308 m
//!   needs 1892 N of screw force, 5 % over the spring's 1800 N, which
//!   caps the knee at 185.5 N·m. The "33 J" the spring is said to absorb
//!   is the kinetic energy of 30 kg at 1.5 m/s (33.75 J); 1800 N on
//!   74 N/mm stores ½F²/k = 21.9 J.
//! - The screw's travel is not given: [`KneeParams::screw_length_range_m`]
//!   is optional (no travel check by default).

use super::triangle::{self, Triangle};
use super::{ActuatorLoad, ActuatorState, DriveError, DriveParam, Efficiency, JointState, LimitFlags};
use std::f64::consts::PI;

/// Thigh pivot A in the knee frame \[m\] (Zhu & Thomas 2023 eq 1).
pub const FORREST_THIGH_POINT_M: [f64; 2] = [0.235, 0.065];
/// Calf pivot B at q4 = 0 \[m\] (Zhu & Thomas 2023 eq 1).
pub const FORREST_CALF_POINT_M: [f64; 2] = [-0.08, 0.065];
/// Ball-screw pitch \[m\]: 4 mm (Zhu & Thomas 2023 §3.1–3.2).
pub const FORREST_SCREW_PITCH_M: f64 = 0.004;
/// Knee spring stiffness \[N/m\]: 74 N/mm (Zhu & Thomas 2023 §3.2).
pub const FORREST_KNEE_SPRING_N_PER_M: f64 = 74_000.0;
/// Knee spring's maximum force \[N\] (Zhu & Thomas 2023 §3.2).
pub const FORREST_KNEE_SPRING_MAX_FORCE_N: f64 = 1800.0;
/// Knee maximum torque \[N·m\] (Zhu & Thomas 2023 Table 2).
pub const FORREST_KNEE_MAX_TORQUE_NM: f64 = 195.0;
/// Knee maximum speed \[rad/s\]: 15.8 rpm (Zhu & Thomas 2023 Table 2).
pub const FORREST_KNEE_MAX_SPEED_RAD_S: f64 = 15.8 * PI / 30.0;
/// Ball-screw efficiency, 90 % both ways: ball-screw catalogues quote
/// about 90 % or more in either direction at usual lead angles; Zhu & Thomas 2023
/// gives none. Assumed, not measured.
pub const BALL_SCREW_EFFICIENCY: Efficiency = Efficiency { forward: 0.9, backward: 0.9 };

/// The knee drive's parameters. [`Default`] is FORREST.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KneeParams {
    /// Thigh pivot A in the knee frame \[m\].
    pub thigh_point_m: [f64; 2],
    /// Calf pivot B at q4 = 0 in the knee frame \[m\].
    pub calf_point_m: [f64; 2],
    /// Screw pitch p (lead per revolution) \[m\].
    pub screw_pitch_m: f64,
    /// Series spring stiffness k_s \[N/m\], ≥ 0.
    pub spring_stiffness_n_per_m: f64,
    /// The spring's maximum force \[N\]: a larger screw force sets
    /// [`LimitFlags::force`].
    pub spring_max_force_n: f64,
    /// Screw efficiency (motoring, back-driven).
    pub efficiency: Efficiency,
    /// Shortest and longest pivot distance |AB*| the screw allows \[m\];
    /// `None`: no travel check (the paper gives none).
    pub screw_length_range_m: Option<[f64; 2]>,
}

impl Default for KneeParams {
    fn default() -> KneeParams {
        KneeParams {
            thigh_point_m: FORREST_THIGH_POINT_M,
            calf_point_m: FORREST_CALF_POINT_M,
            screw_pitch_m: FORREST_SCREW_PITCH_M,
            spring_stiffness_n_per_m: FORREST_KNEE_SPRING_N_PER_M,
            spring_max_force_n: FORREST_KNEE_SPRING_MAX_FORCE_N,
            efficiency: BALL_SCREW_EFFICIENCY,
            screw_length_range_m: None,
        }
    }
}

/// The knee linkage at one angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KneeGeometry {
    /// B* = R(q4) B \[m\] (eq 2).
    pub calf_point_m: [f64; 2],
    /// ℓ = |AB*| \[m\].
    pub screw_length_m: f64,
    /// h by Heron's formula \[m\] (eq 5). Within ~1e-8 m of a dead centre
    /// Heron loses digits (a flat triangle's area is the root of its
    /// sides' round-off); the maps use the well-conditioned J_AB.
    pub lever_arm_m: f64,
    /// J_AB = dℓ/dq4 \[m/rad\] (eq 9), signed: positive where the screw
    /// lengthens as q4 grows (all of FORREST's working range).
    pub screw_jacobian_m: f64,
    /// dJ_AB/dq4 \[m/rad²\].
    pub screw_jacobian_rate_m: f64,
    /// q19, the screw's angle at the thigh pivot \[rad\] (eq 3).
    pub thigh_pivot_angle_rad: f64,
    /// q20 = q19 − q4, its angle at the calf pivot \[rad\] (eq 4).
    pub calf_pivot_angle_rad: f64,
}

/// A motor's peak torque and speed at the screw input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorLimits {
    /// Peak torque \[N·m\].
    pub torque_nm: f64,
    /// Peak speed \[rad/s\].
    pub speed_rad_s: f64,
}

/// Where the lever arm peaks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeverArmPeak {
    /// Knee angle q4 \[rad\].
    pub position_rad: f64,
    /// h there \[m\].
    pub lever_arm_m: f64,
}

/// One sample of Zhu & Thomas 2023's Fig. 8: what the knee can do at one angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KneeCurvePoint {
    /// Knee angle q4 \[rad\].
    pub position_rad: f64,
    /// h \[m\].
    pub lever_arm_m: f64,
    /// Largest knee torque at the motor's peak torque, motoring
    /// (`2π τ_m h η_f / p`) \[N·m\].
    pub max_torque_nm: f64,
    /// Largest knee speed at the motor's peak speed (`ω_m p / (2π h)`)
    /// \[rad/s\].
    pub max_speed_rad_s: f64,
    /// k_s h² \[N·m/rad\] (eq 8).
    pub stiffness_nm_per_rad: f64,
    /// The knee torque at the spring's maximum force, `F_max h` \[N·m\].
    pub spring_limited_torque_nm: f64,
}

/// A validated ball-screw knee.
#[derive(Debug, Clone, PartialEq)]
pub struct BallScrewKnee {
    params: KneeParams,
    triangle: Triangle,
    length_at_zero: f64,
}

impl BallScrewKnee {
    /// Checks the parameters: pivots finite, off the knee axis and not
    /// collinear with it at q4 = 0; pitch > 0; stiffness ≥ 0; spring
    /// force > 0; efficiencies in (0, 1]; a screw range, if any, with
    /// 0 < min < max.
    pub fn new(params: KneeParams) -> Result<BallScrewKnee, DriveError> {
        let triangle =
            Triangle::new(params.thigh_point_m, params.calf_point_m, DriveParam::ThighPoint, DriveParam::CalfPoint)?;
        super::positive(params.screw_pitch_m, DriveParam::ScrewPitch)?;
        let k = params.spring_stiffness_n_per_m;
        if !(k.is_finite() && k >= 0.0) {
            return Err(DriveError::Parameter {
                field: DriveParam::SpringStiffness,
                value: k,
                expected: "finite and ≥ 0",
            });
        }
        super::positive(params.spring_max_force_n, DriveParam::SpringMaxForce)?;
        params.efficiency.validate(DriveParam::Efficiency)?;
        if let Some([lo, hi]) = params.screw_length_range_m {
            super::positive(lo, DriveParam::ScrewLengthRange)?;
            if !(hi.is_finite() && hi > lo) {
                return Err(DriveError::Parameter {
                    field: DriveParam::ScrewLengthRange,
                    value: hi,
                    expected: "a maximum above the minimum",
                });
            }
        }
        let length_at_zero = triangle.pose(0.0).length;
        Ok(BallScrewKnee { params, triangle, length_at_zero })
    }

    /// FORREST's knee ([`KneeParams::default`]).
    pub fn forrest() -> BallScrewKnee {
        BallScrewKnee::new(KneeParams::default()).expect("FORREST's knee parameters are valid")
    }

    /// The parameters.
    pub fn params(&self) -> &KneeParams {
        &self.params
    }

    /// The linkage at knee angle `q` \[rad\] (any angle, dead centres
    /// included: h = 0 there).
    pub fn geometry(&self, q: f64) -> Result<KneeGeometry, DriveError> {
        if !q.is_finite() {
            return Err(DriveError::NonFinite { field: "position" });
        }
        let pose = self.triangle.pose(q);
        let [xa, ya] = self.params.thigh_point_m;
        let [xb, yb] = pose.moving;
        let q19 = (xa - xb).atan2(ya - yb);
        Ok(KneeGeometry {
            calf_point_m: pose.moving,
            screw_length_m: pose.length,
            lever_arm_m: triangle::heron_height(&self.triangle, &pose),
            screw_jacobian_m: pose.jacobian(),
            screw_jacobian_rate_m: pose.jacobian_rate(),
            thigh_pivot_angle_rad: q19,
            calf_pivot_angle_rad: q19 - q,
        })
    }

    /// The open range between the dead centres \[rad\]: (−2.1894, 0.9522)
    /// for FORREST.
    pub fn working_range(&self) -> [f64; 2] {
        self.triangle.working_range()
    }

    /// Where h peaks (closed form; see the module doc).
    pub fn max_lever_arm(&self) -> LeverArmPeak {
        let (position_rad, lever_arm_m) = self.triangle.max_lever_arm();
        LeverArmPeak { position_rad, lever_arm_m }
    }

    /// J_AB at `q`, checked against the dead centres.
    fn working_jacobian(&self, q: f64) -> Result<f64, DriveError> {
        if !q.is_finite() {
            return Err(DriveError::NonFinite { field: "position" });
        }
        self.triangle.working_jacobian(q, &self.triangle.pose(q))
    }

    /// Motor angle per knee angle `N = 2π J_AB / p` \[rad/rad\] at `q`.
    pub fn ratio(&self, q: f64) -> Result<f64, DriveError> {
        Ok(2.0 * PI * self.working_jacobian(q)? / self.params.screw_pitch_m)
    }

    /// The ideal screw axial force `τ / J_AB` \[N\] for knee torque `torque`
    /// \[N·m\] at `q` (positive pushes the pivots apart).
    pub fn screw_force(&self, q: f64, torque: f64) -> Result<f64, DriveError> {
        if !torque.is_finite() {
            return Err(DriveError::NonFinite { field: "torque" });
        }
        super::finite(torque / self.working_jacobian(q)?, "screw force")
    }

    /// Eq 8: `k_s J_AB²` \[N·m/rad\], the knee's stiffness with the motor
    /// locked and no spring preload.
    pub fn stiffness(&self, q: f64) -> Result<f64, DriveError> {
        let g = self.geometry(q)?;
        Ok(self.params.spring_stiffness_n_per_m * g.screw_jacobian_m.powi(2))
    }

    /// The stiffness with the screw carrying axial force `screw_force_n`
    /// \[N\] (positive pushing the pivots apart): `k_s J_AB² − F dJ_AB/dq`
    /// (module doc).
    pub fn stiffness_under_load(&self, q: f64, screw_force_n: f64) -> Result<f64, DriveError> {
        if !screw_force_n.is_finite() {
            return Err(DriveError::NonFinite { field: "screw_force_n" });
        }
        let g = self.geometry(q)?;
        let k = self.params.spring_stiffness_n_per_m * g.screw_jacobian_m.powi(2);
        super::finite(k - screw_force_n * g.screw_jacobian_rate_m, "stiffness")
    }

    /// Knee → motor: eqs 6–7 inverted, with the screw's efficiency. Sets
    /// [`LimitFlags::force`] when the ideal screw force exceeds the
    /// spring's maximum, [`LimitFlags::travel`] when ℓ leaves
    /// [`KneeParams::screw_length_range_m`].
    pub fn to_actuator(&self, joint: JointState) -> Result<ActuatorState, DriveError> {
        super::check_joint(&joint)?;
        let q = joint.position;
        let pose = self.triangle.pose(q);
        let j = self.triangle.working_jacobian(q, &pose)?;
        let ratio = 2.0 * PI * j / self.params.screw_pitch_m;
        let limits = LimitFlags {
            travel: self.params.screw_length_range_m.is_some_and(|[lo, hi]| pose.length < lo || pose.length > hi),
            force: (joint.effort / j).abs() > self.params.spring_max_force_n,
        };
        let position = 2.0 * PI * (pose.length - self.length_at_zero) / self.params.screw_pitch_m;
        super::ratio_to_actuator(ratio, self.params.efficiency, joint, position, limits)
    }

    /// Motor → knee at knee angle `position` \[rad\] (eqs 6–7).
    pub fn to_joint(&self, position: f64, motor: ActuatorLoad) -> Result<JointState, DriveError> {
        super::check_load(position, &motor)?;
        super::ratio_to_joint(self.ratio(position)?, self.params.efficiency, position, motor)
    }

    /// The rotor inertia `rotor_inertia` \[kg·m²\] seen at the knee, `N² J_m`
    /// \[kg·m²\].
    pub fn reflected_inertia(&self, q: f64, rotor_inertia: f64) -> Result<f64, DriveError> {
        super::check_inertia(rotor_inertia)?;
        super::finite(self.ratio(q)?.powi(2) * rotor_inertia, "reflected inertia")
    }

    /// The motor limits a joint rating implies when read, like Table 2, as
    /// the peak torque and the lowest peak speed, both at the lever arm's
    /// peak, through an ideal screw: `τ_m = τ p / (2π h*)`,
    /// `ω_m = q̇ 2π h* / p`. [`FORREST_KNEE_MAX_TORQUE_NM`] and
    /// [`FORREST_KNEE_MAX_SPEED_RAD_S`] give 1.204 N·m and 267.9 rad/s.
    pub fn motor_limits_from_rating(&self, torque_nm: f64, speed_rad_s: f64) -> MotorLimits {
        let n = 2.0 * PI * self.max_lever_arm().lever_arm_m / self.params.screw_pitch_m;
        MotorLimits { torque_nm: torque_nm / n, speed_rad_s: speed_rad_s * n }
    }

    /// Zhu & Thomas 2023's Fig. 8 as data: [`KneeCurvePoint`]s at `samples` ≥ 2
    /// evenly spaced knee angles from `range[0]` to `range[1]` \[rad\], both
    /// inside [`BallScrewKnee::working_range`], for a motor with limits
    /// `motor`.
    pub fn curve(
        &self,
        motor: MotorLimits,
        range: [f64; 2],
        samples: usize,
    ) -> Result<Vec<KneeCurvePoint>, DriveError> {
        super::positive(motor.torque_nm, DriveParam::MotorTorque)?;
        super::positive(motor.speed_rad_s, DriveParam::MotorSpeed)?;
        if samples < 2 {
            return Err(DriveError::Parameter {
                field: DriveParam::Samples,
                value: samples as f64,
                expected: "at least 2",
            });
        }
        let p = self.params.screw_pitch_m;
        let step = (range[1] - range[0]) / (samples - 1) as f64;
        (0..samples)
            .map(|i| {
                let q = if i + 1 == samples { range[1] } else { range[0] + i as f64 * step };
                let j = self.working_jacobian(q)?.abs();
                let h = triangle::heron_height(&self.triangle, &self.triangle.pose(q));
                Ok(KneeCurvePoint {
                    position_rad: q,
                    lever_arm_m: h,
                    max_torque_nm: 2.0 * PI * motor.torque_nm * j * self.params.efficiency.forward / p,
                    max_speed_rad_s: super::finite(motor.speed_rad_s * p / (2.0 * PI * j), "max speed")?,
                    stiffness_nm_per_rad: self.params.spring_stiffness_n_per_m * j * j,
                    spring_limited_torque_nm: self.params.spring_max_force_n * j,
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::PowerFlow;

    fn ideal_knee() -> BallScrewKnee {
        BallScrewKnee::new(KneeParams { efficiency: Efficiency::IDEAL, ..KneeParams::default() }).unwrap()
    }

    /// At q4 = 0 both pivots are 0.065 m above the x axis: AB is parallel
    /// to it, ℓ = 0.235 + 0.08 = 0.315 m and the height over AB is
    /// h = 0.065 m. A × B = 0.235·0.065 − 0.065·(−0.08) = 0.020475 m², so
    /// J_AB = 0.020475/0.315 = +0.065 m (the screw lengthens as q4
    /// grows). Eq 3: atan2(0.315, 0) = π/2 = q19 = q20.
    #[test]
    fn zero_pose_by_hand() {
        let g = BallScrewKnee::forrest().geometry(0.0).unwrap();
        assert!((g.screw_length_m - 0.315).abs() < 1e-15 && (g.lever_arm_m - 0.065).abs() < 1e-15);
        assert!((g.screw_jacobian_m - 0.065).abs() < 1e-15);
        assert!(
            (g.thigh_pivot_angle_rad - PI / 2.0).abs() < 1e-15 && (g.calf_pivot_angle_rad - PI / 2.0).abs() < 1e-15
        );
    }

    /// Heron's h (eq 5) equals the cross-product distance |A × B*|/ℓ of O
    /// from the line AB*: to 1e-14 m across the working range at least
    /// 0.01 rad from the dead centres, to 1e-8 m at them, where Heron's
    /// formula is ill-conditioned (the area of a flat triangle is the root
    /// of a difference of its sides' round-off, ~√(ε a b) ≈ 2e-9 m).
    #[test]
    fn heron_equals_the_cross_product_distance() {
        let knee = BallScrewKnee::forrest();
        let [lo, hi] = knee.working_range();
        for i in 0..=400 {
            let q = lo + (hi - lo) * i as f64 / 400.0;
            let g = knee.geometry(q).unwrap();
            let [xa, ya] = FORREST_THIGH_POINT_M;
            let [xb, yb] = g.calf_point_m;
            let distance = (xa * yb - ya * xb).abs() / g.screw_length_m;
            let tolerance = if q - lo < 0.01 || hi - q < 0.01 { 1e-8 } else { 1e-14 };
            assert!((g.lever_arm_m - distance).abs() < tolerance, "q = {q}: {} vs {distance}", g.lever_arm_m);
            assert!((distance - g.screw_jacobian_m.abs()).abs() < 1e-15);
        }
    }

    /// J_AB = dℓ/dq4 and its rate against central differences of ℓ and of
    /// J_AB (step 1e-6 rad: truncation ~1e-13, round-off ~1e-10).
    #[test]
    fn screw_jacobian_matches_finite_differences() {
        let knee = BallScrewKnee::forrest();
        let eps = 1e-6;
        for q in [-2.1, -1.6, -1.0551, -0.6, -0.2, 0.0, 0.4, 0.9] {
            let g = knee.geometry(q).unwrap();
            let (gp, gm) = (knee.geometry(q + eps).unwrap(), knee.geometry(q - eps).unwrap());
            let fd = (gp.screw_length_m - gm.screw_length_m) / (2.0 * eps);
            assert!((g.screw_jacobian_m - fd).abs() < 1e-9, "q = {q}: {} vs {fd}", g.screw_jacobian_m);
            let fd_rate = (gp.screw_jacobian_m - gm.screw_jacobian_m) / (2.0 * eps);
            assert!((g.screw_jacobian_rate_m - fd_rate).abs() < 1e-9, "q = {q}");
        }
    }

    /// Eqs 6–7 by hand at q4 = 0 (h = 0.065 m, p = 4 mm), ideal screw:
    /// τ_m = 1 N·m gives τ_k = 2π·0.065/0.004 = 102.10 N·m; ω_m = 100 rad/s
    /// gives q̇_k = 100·0.004/(2π·0.065) = 0.97942 rad/s — eq 6 as printed
    /// with n_m = 100·60/(2π) = 954.93 rpm gives the same.
    #[test]
    fn eqs_6_and_7_by_hand() {
        let knee = ideal_knee();
        let j = knee.to_joint(0.0, ActuatorLoad { velocity: 100.0, effort: 1.0 }).unwrap();
        assert!((j.effort - 2.0 * PI * 0.065 / 0.004).abs() < 1e-10 && (j.effort - 102.1018).abs() < 1e-4);
        assert!((j.velocity - 0.979415).abs() < 1e-6);
        let rpm = 100.0 * 60.0 / (2.0 * PI);
        assert!((j.velocity - rpm * 0.004 / (60.0 * 0.065)).abs() < 1e-12);
    }

    /// The paper's claim, checked: h (hence torque and stiffness) peaks
    /// where the angle at B* is right, cos∠AOB* = |OB|/|OA|:
    /// q4* = atan2(0.065, 0.235) + acos(0.103078/0.243824)
    ///       − atan2(0.065, −0.08) = 0.26975 + 1.13441 − 2.45928
    ///     = −1.05512 rad = −60.45°, h* = |OB| = 0.103078 m,
    /// k* = 74000·0.103078² = 786.25 N·m/rad. The sampled curve (0.05°
    /// steps over 0…−120°) has its torque and stiffness maxima and its
    /// speed minimum there, within one step; |q4*| is within 0.5° of the
    /// paper's 60°.
    #[test]
    fn torque_and_stiffness_peak_at_60_degrees_of_flexion() {
        let knee = ideal_knee();
        let peak = knee.max_lever_arm();
        let expected =
            0.065f64.atan2(0.235) + (0.08f64.hypot(0.065) / 0.235f64.hypot(0.065)).acos() - 0.065f64.atan2(-0.08);
        assert!((peak.position_rad - expected).abs() < 1e-14 && (peak.position_rad + 1.05512).abs() < 1e-5);
        assert!((peak.lever_arm_m - 0.08f64.hypot(0.065)).abs() < 1e-15);
        assert!((peak.position_rad.to_degrees() + 60.0).abs() < 0.5);

        let motor = knee.motor_limits_from_rating(FORREST_KNEE_MAX_TORQUE_NM, FORREST_KNEE_MAX_SPEED_RAD_S);
        let samples = 2401;
        let curve = knee.curve(motor, [-120f64.to_radians(), 0.0], samples).unwrap();
        let step = 120f64.to_radians() / (samples - 1) as f64;
        let argmax = |f: &dyn Fn(&KneeCurvePoint) -> f64| {
            curve.iter().max_by(|a, b| f(a).total_cmp(&f(b))).map(|p| p.position_rad).unwrap()
        };
        assert!((argmax(&|p| p.max_torque_nm) - peak.position_rad).abs() <= step);
        assert!((argmax(&|p| p.stiffness_nm_per_rad) - peak.position_rad).abs() <= step);
        assert!((argmax(&|p| -p.max_speed_rad_s) - peak.position_rad).abs() <= step);
        let k_max = curve.iter().map(|p| p.stiffness_nm_per_rad).fold(0.0, f64::max);
        assert!((k_max - 786.25).abs() < 0.01, "{k_max}");
        // At the peak the curve gives back Table 2: 195 N·m and 15.8 rpm.
        let top = knee.curve(motor, [peak.position_rad, peak.position_rad + 1e-3], 2).unwrap()[0];
        assert!((top.max_torque_nm - 195.0).abs() < 1e-9);
        assert!((top.max_speed_rad_s * 30.0 / PI - 15.8).abs() < 1e-9);
        // Straight (q4 = 0) the knee is 0.103078/0.065 = 1.586 times faster
        // and weaker: 122.96 N·m, 25.06 rpm.
        let straight = curve[samples - 1];
        assert!((straight.max_torque_nm - 195.0 * 0.065 / peak.lever_arm_m).abs() < 1e-9);
    }

    /// Table 2 (195 N·m, 15.8 rpm at the peak lever arm) implies a motor of
    /// τ_m = 195·0.004/(2π·0.103078) = 1.2043 N·m and
    /// ω_m = 1.65457·2π·0.103078/0.004 = 267.90 rad/s = 2558 rpm.
    #[test]
    fn table_2_implies_the_motor() {
        let m = BallScrewKnee::forrest().motor_limits_from_rating(195.0, 15.8 * PI / 30.0);
        assert!((m.torque_nm - 1.20433).abs() < 1e-4 && (m.speed_rad_s - 267.90).abs() < 0.01);
        assert!((m.speed_rad_s * 30.0 / PI - 2558.3).abs() < 0.1);
    }

    /// §3.2's spring: at the peak lever arm 195 N·m needs
    /// 195/0.103078 = 1891.8 N > 1800 N (the force flag is set); the
    /// spring caps the knee at 1800·0.103078 = 185.54 N·m. Its energy at
    /// 1800 N is ½·1800²/74000 = 21.89 J, not the 33 J claimed (that is
    /// ½·30 kg·(1.5 m/s)² = 33.75 J).
    #[test]
    fn spring_limits_regression_paper_numbers() {
        let knee = BallScrewKnee::forrest();
        let peak = knee.max_lever_arm();
        let f = knee.screw_force(peak.position_rad, 195.0).unwrap();
        assert!((f - 1891.8).abs() < 0.1);
        let a = knee.to_actuator(JointState { position: peak.position_rad, velocity: 0.0, effort: 195.0 }).unwrap();
        assert!(a.limits.force && !a.limits.travel);
        let ok = knee.to_actuator(JointState { position: peak.position_rad, velocity: 0.0, effort: 185.0 }).unwrap();
        assert!(!ok.limits.force);
        assert!((1800.0 * peak.lever_arm_m - 185.54).abs() < 0.01);
        let energy = 0.5 * 1800f64.powi(2) / FORREST_KNEE_SPRING_N_PER_M;
        assert!((energy - 21.89).abs() < 0.01 && (0.5 * 30.0 * 1.5f64.powi(2) - 33.75).abs() < 1e-12);
    }

    /// Eq 8 by hand at q4 = 0: k = 74000·0.065² = 312.65 N·m/rad. Under a
    /// screw force F the stiffness k_s J² − F J' matches a central
    /// difference of −τ(q) with τ = (F − k_s(ℓ(q) − ℓ(q₀))) J(q).
    #[test]
    fn stiffness_by_hand_and_under_load() {
        let knee = BallScrewKnee::forrest();
        assert!((knee.stiffness(0.0).unwrap() - 312.65).abs() < 1e-9);
        let (q0, f0, eps) = (-0.8, 1200.0, 1e-6);
        let l0 = knee.geometry(q0).unwrap().screw_length_m;
        let tau = |q: f64| {
            let g = knee.geometry(q).unwrap();
            (f0 - FORREST_KNEE_SPRING_N_PER_M * (g.screw_length_m - l0)) * g.screw_jacobian_m
        };
        let fd = -(tau(q0 + eps) - tau(q0 - eps)) / (2.0 * eps);
        let k = knee.stiffness_under_load(q0, f0).unwrap();
        assert!((k - fd).abs() < 1e-4, "{k} vs {fd}");
        assert!((k - knee.stiffness(q0).unwrap()).abs() > 1.0, "the load term matters");
    }

    /// Power through the screw (η = 0.9): motoring, the motor gives
    /// P/0.9; back-driven it takes P·0.9; the inverse map returns the
    /// knee's torque and speed. N at q4 = 0 is 2π·0.065/0.004 = 102.10, so
    /// a rotor of 1e-4 kg·m² weighs 102.10²·1e-4 = 1.0425 kg·m² at the knee.
    #[test]
    fn power_consistency_and_reflected_inertia() {
        let knee = BallScrewKnee::forrest();
        for (q, v, t) in [(-1.0, 1.2, 80.0), (-1.0, 1.2, -80.0), (-0.3, -2.0, 40.0), (-2.0, 0.5, 10.0)] {
            let joint = JointState { position: q, velocity: v, effort: t };
            let m = knee.to_actuator(joint).unwrap();
            let p = joint.power();
            let (expected, flow) =
                if p >= 0.0 { (p / 0.9, PowerFlow::Motoring) } else { (p * 0.9, PowerFlow::BackDriven) };
            assert!((m.power() - expected).abs() < 1e-9 && m.flow == flow, "{q} {v} {t}");
            let back = knee.to_joint(q, m.load()).unwrap();
            assert!((back.effort - t).abs() < 1e-9 && (back.velocity - v).abs() < 1e-12);
        }
        let n = 2.0 * PI * 0.065 / 0.004;
        assert!((knee.reflected_inertia(0.0, 1e-4).unwrap() - n * n * 1e-4).abs() < 1e-12);
        assert!((n * n * 1e-4 - 1.0425).abs() < 1e-4);
        // The motor angle follows the screw length: 2π Δℓ/p.
        let a = knee.to_actuator(JointState { position: -1.0, velocity: 0.0, effort: 0.0 }).unwrap();
        let dl = knee.geometry(-1.0).unwrap().screw_length_m - 0.315;
        assert!((a.position - 2.0 * PI * dl / 0.004).abs() < 1e-9 && a.position < 0.0);
    }

    /// The dead centres: A, O, B* collinear at q4 = −θ₀ = −2.18943 rad
    /// (−125.44°) and π − θ₀ = +0.95217 rad (+54.56°), with
    /// θ₀ = atan2(0.065, −0.08) − atan2(0.065, 0.235). The preset's −2.2 rad limit is past the
    /// first: an error, not a number.
    #[test]
    fn dead_centres_regression_preset_knee_limit() {
        let knee = BallScrewKnee::forrest();
        let [lo, hi] = knee.working_range();
        assert!((lo + 2.18943).abs() < 1e-5 && (hi - 0.95217).abs() < 1e-5);
        assert!((lo.to_degrees() + 125.44).abs() < 0.01);
        assert!(
            knee.geometry(lo).unwrap().screw_jacobian_m.abs() < 1e-15 && knee.geometry(lo).unwrap().lever_arm_m < 1e-8
        );
        let at = |q: f64| knee.to_actuator(JointState { position: q, velocity: 0.1, effort: 10.0 });
        assert!(matches!(at(-2.2), Err(DriveError::DeadCentre { .. })));
        assert!(matches!(at(lo), Err(DriveError::DeadCentre { .. })));
        assert!(at(lo + 1e-3).is_ok());
        assert!(matches!(
            knee.curve(MotorLimits { torque_nm: 1.0, speed_rad_s: 1.0 }, [-2.2, 0.0], 10),
            Err(DriveError::DeadCentre { .. })
        ));
    }

    /// A screw travel, when given, flags poses outside it; bad parameters
    /// and inputs are errors.
    #[test]
    fn travel_flag_and_bad_input() {
        let knee =
            BallScrewKnee::new(KneeParams { screw_length_range_m: Some([0.2, 0.3]), ..KneeParams::default() }).unwrap();
        let at = |q: f64| knee.to_actuator(JointState { position: q, velocity: 0.0, effort: 1.0 }).unwrap();
        assert!(at(0.0).limits.travel && !at(-1.0).limits.travel);
        let bad = |p: KneeParams| BallScrewKnee::new(p).is_err();
        assert!(bad(KneeParams { screw_pitch_m: 0.0, ..KneeParams::default() }));
        assert!(bad(KneeParams { calf_point_m: [0.47, 0.13], ..KneeParams::default() }));
        assert!(bad(KneeParams { screw_length_range_m: Some([0.3, 0.2]), ..KneeParams::default() }));
        assert!(bad(KneeParams { spring_stiffness_n_per_m: -1.0, ..KneeParams::default() }));
        assert_eq!(knee.geometry(f64::NAN), Err(DriveError::NonFinite { field: "position" }));
    }
}
