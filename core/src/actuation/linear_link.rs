//! A linear actuator driving a joint: Virgala et al. 2022's Firgelli L12 on the
//! parallelogram biped's linear link, and the general case of a linear
//! actuator pinned between two links across a revolute joint.
//!
//! **Virgala et al. 2022** (§5 and §7). The generalized
//! coordinates v_L and v_P are "extrusions of Firgelli L12 linear motors"
//! (§5): the base Z hangs v_L below the parallelogram's point 3,
//! `G_Z = G_3 · T(0, −v_L)` (eq 6), and eq 45 gives `v_L = l cos α + n − v_Z`.
//! The linear link is a prismatic joint whose coordinate *is* the
//! actuator's extension, so the joint force along the link is the
//! actuator's rod force and the joint speed its rod speed
//! ([`LinkGeometry::Prismatic`]). §7 checks the largest simulated force,
//! 12 N, against a "maximum working load" of 24.5 N; the ratings are the
//! catalogue's, the stroke is the drive's: the paper names no variant, so
//! the default is the 100 mm stroke the catalogue holds for the L12
//! ([`L12_STROKE_M`], [`L12_CLOSED_LENGTH_M`]: closed length 52 mm +
//! stroke, Actuonix L12 datasheet rev F), the one whose 56 g matches the
//! paper's mass. The paper gives no robot dimensions (n, h, l), so no
//! stroke check of its gait is possible here; v_L must stay in
//! \[0, stroke\].
//!
//! **Revolute joint** ([`LinkGeometry::Revolute`]). The actuator's rear pin
//! P is on the parent, its rod end C on the child (at q = 0), both in the
//! joint's plane with the axis at the origin and q counter-clockwise — the
//! knee's triangle without the screw:
//!
//! ```text
//! ℓ(q) = |R(q) C − P|,            extension e = ℓ − ℓ_closed ∈ [0, stroke]
//! J(q) = dℓ/dq = (P × C*)/ℓ       lever arm [m/rad]
//! ė = J q̇,   F = τ / (J η)  (motoring; × η back-driven),   J_reflected = J² m_rod
//! ```
//!
//! The joint range is where the extension is within the stroke, on the
//! branch between the dead centres (where J = 0) that contains q = 0
//! ([`LinearLink::joint_range`]); beyond a dead centre the mapping is an
//! error. [`LinearLinkParams::l12_crank`] is a plausible mounting, not
//! from a paper. Leaving the stroke is a flag ([`LimitFlags::travel`]),
//! not an error, so a trajectory can be mapped whole and its violations
//! counted.
//!
//! The drive itself is lossless by default: the pins lose little and the
//! actuator's own screw losses are inside its rating at the rod. The L12
//! is self-locking: that is a property of the actuator for the
//! catalogue, not of this linkage.

use super::triangle::Triangle;
use super::{ActuatorLoad, ActuatorState, DriveError, DriveParam, Efficiency, EffortKind, JointState, LimitFlags};
use std::f64::consts::PI;

/// Stroke of the L12 variant the catalogue holds \[m\]: 100 mm.
pub const L12_STROKE_M: f64 = 0.100;
/// Pin-to-pin length of that L12 fully retracted \[m\]: 52 mm + stroke
/// (Actuonix L12 datasheet rev F).
pub const L12_CLOSED_LENGTH_M: f64 = 0.152;
/// Extensions within this of the stroke's ends count as inside \[m\].
const STROKE_TOLERANCE_M: f64 = 1e-12;

/// How the actuator meets the joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinkGeometry {
    /// A prismatic joint whose coordinate is the extension: `e = q +
    /// extension_at_zero_m` (Virgala et al. 2022's v_L and v_P: 0).
    Prismatic {
        /// Extension at q = 0 \[m\].
        extension_at_zero_m: f64,
    },
    /// A revolute joint with the actuator pinned between the links.
    Revolute {
        /// Rear pin P on the parent \[m\], joint axis at the origin.
        parent_point_m: [f64; 2],
        /// Rod-end pin C on the child at q = 0 \[m\].
        child_point_m: [f64; 2],
        /// Pin-to-pin length fully retracted \[m\].
        retracted_length_m: f64,
    },
}

/// A linear link's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearLinkParams {
    /// How the actuator meets the joint.
    pub geometry: LinkGeometry,
    /// The actuator's stroke \[m\].
    pub stroke_m: f64,
    /// The linkage's efficiency (not the actuator's).
    pub efficiency: Efficiency,
}

impl LinearLinkParams {
    /// Virgala et al. 2022's linear link: the L12's extension is the joint coordinate
    /// v_L, over the 100 mm stroke.
    pub fn virgala2022_l12() -> LinearLinkParams {
        LinearLinkParams {
            geometry: LinkGeometry::Prismatic { extension_at_zero_m: 0.0 },
            stroke_m: L12_STROKE_M,
            efficiency: Efficiency::IDEAL,
        }
    }

    /// A plausible revolute mounting of the same L12 (assumed, not from a
    /// paper): the rear pin 0.2 m along the parent, the rod end on a
    /// 0.06 m crank at right angles at q = 0. ℓ(0) = 0.2088 m (extension
    /// 57 mm, near mid-stroke), lever arm 0.0575 m there, joint range
    /// −1.024…0.978 rad (about 115°) between the stroke's ends.
    pub fn l12_crank() -> LinearLinkParams {
        LinearLinkParams {
            geometry: LinkGeometry::Revolute {
                parent_point_m: [0.2, 0.0],
                child_point_m: [0.0, 0.06],
                retracted_length_m: L12_CLOSED_LENGTH_M,
            },
            stroke_m: L12_STROKE_M,
            efficiency: Efficiency::IDEAL,
        }
    }
}

/// What ends a joint range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RangeEnd {
    /// The actuator is fully retracted or fully extended.
    Stroke,
    /// A dead centre (open end: the lever arm vanishes there).
    DeadCentre,
}

/// The joint positions the actuator can reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointRange {
    /// Lowest position \[rad\] or \[m\].
    pub min: f64,
    /// Highest position.
    pub max: f64,
    /// What ends it below.
    pub min_end: RangeEnd,
    /// What ends it above.
    pub max_end: RangeEnd,
}

/// A validated linear link.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearLink {
    params: LinearLinkParams,
    kind: Kind,
}

/// The geometry, validated.
#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Prismatic { extension_at_zero_m: f64 },
    Revolute { triangle: Triangle, retracted_length_m: f64 },
}

impl LinearLink {
    /// Checks the parameters: stroke > 0; for a revolute joint, pins as for
    /// the knee, retracted length > 0 and a stroke that some pose on the
    /// working branch reaches; efficiencies in (0, 1].
    pub fn new(params: LinearLinkParams) -> Result<LinearLink, DriveError> {
        super::positive(params.stroke_m, DriveParam::Stroke)?;
        params.efficiency.validate(DriveParam::Efficiency)?;
        let kind = match params.geometry {
            LinkGeometry::Prismatic { extension_at_zero_m: value } => {
                if !value.is_finite() {
                    return Err(DriveError::Parameter {
                        field: DriveParam::ExtensionAtZero,
                        value,
                        expected: "finite",
                    });
                }
                Kind::Prismatic { extension_at_zero_m: value }
            }
            LinkGeometry::Revolute { parent_point_m, child_point_m, retracted_length_m } => {
                let t = Triangle::new(parent_point_m, child_point_m, DriveParam::ParentPoint, DriveParam::ChildPoint)?;
                super::positive(retracted_length_m, DriveParam::RetractedLength)?;
                let (a, b) = (t.fixed_radius, t.moving_radius);
                if retracted_length_m >= a + b || retracted_length_m + params.stroke_m <= (a - b).abs() {
                    return Err(DriveError::Parameter {
                        field: DriveParam::RetractedLength,
                        value: retracted_length_m,
                        expected: "a stroke that overlaps the pin distances the joint can make, (|a − b|, a + b)",
                    });
                }
                Kind::Revolute { triangle: t, retracted_length_m }
            }
        };
        Ok(LinearLink { params, kind })
    }

    /// Virgala et al. 2022's linear link ([`LinearLinkParams::virgala2022_l12`]).
    pub fn virgala2022_l12() -> LinearLink {
        LinearLink::new(LinearLinkParams::virgala2022_l12()).expect("the Virgala et al. 2022 linear link is valid")
    }

    /// The parameters.
    pub fn params(&self) -> &LinearLinkParams {
        &self.params
    }

    /// Force for a prismatic joint, torque for a revolute one.
    pub fn joint_effort(&self) -> EffortKind {
        match self.params.geometry {
            LinkGeometry::Prismatic { .. } => EffortKind::Force,
            LinkGeometry::Revolute { .. } => EffortKind::Torque,
        }
    }

    /// Extension and d(extension)/dq at `q`.
    fn extension_and_ratio(&self, q: f64) -> Result<(f64, f64), DriveError> {
        if !q.is_finite() {
            return Err(DriveError::NonFinite { field: "position" });
        }
        match &self.kind {
            Kind::Revolute { triangle: t, retracted_length_m } => {
                let pose = t.pose(q);
                let j = t.working_jacobian(q, &pose)?;
                Ok((pose.length - retracted_length_m, j))
            }
            Kind::Prismatic { extension_at_zero_m } => Ok((q + extension_at_zero_m, 1.0)),
        }
    }

    /// The actuator's extension from fully retracted at `q` \[m\].
    pub fn extension(&self, q: f64) -> Result<f64, DriveError> {
        Ok(self.extension_and_ratio(q)?.0)
    }

    /// d(extension)/dq at `q`: 1 for a prismatic joint, the lever arm J
    /// \[m/rad\] for a revolute one.
    pub fn ratio(&self, q: f64) -> Result<f64, DriveError> {
        Ok(self.extension_and_ratio(q)?.1)
    }

    /// The joint positions where the extension is within the stroke (see
    /// the module doc).
    pub fn joint_range(&self) -> JointRange {
        let stroke = self.params.stroke_m;
        match &self.kind {
            Kind::Revolute { triangle: t, retracted_length_m } => {
                let retracted_length_m = *retracted_length_m;
                let sigma = t.branch_sign();
                let t0 = t.angle_at_zero;
                let short = t
                    .position_for_length(retracted_length_m)
                    .map_or((-t0, RangeEnd::DeadCentre), |q| (q, RangeEnd::Stroke));
                let long = t
                    .position_for_length(retracted_length_m + stroke)
                    .map_or((sigma * PI - t0, RangeEnd::DeadCentre), |q| (q, RangeEnd::Stroke));
                let (lo, hi) = if short.0 <= long.0 { (short, long) } else { (long, short) };
                JointRange { min: lo.0, max: hi.0, min_end: lo.1, max_end: hi.1 }
            }
            Kind::Prismatic { extension_at_zero_m } => {
                let e0 = *extension_at_zero_m;
                JointRange { min: -e0, max: stroke - e0, min_end: RangeEnd::Stroke, max_end: RangeEnd::Stroke }
            }
        }
    }

    /// Joint → actuator rod: extension, rod speed and force; the travel
    /// flag is set outside \[0, stroke\].
    pub fn to_actuator(&self, joint: JointState) -> Result<ActuatorState, DriveError> {
        super::check_joint(&joint)?;
        let (extension, ratio) = self.extension_and_ratio(joint.position)?;
        let travel = extension < -STROKE_TOLERANCE_M || extension > self.params.stroke_m + STROKE_TOLERANCE_M;
        let limits = LimitFlags { travel, force: false };
        super::ratio_to_actuator(ratio, self.params.efficiency, joint, extension, limits)
    }

    /// Actuator rod → joint at joint position `position`.
    pub fn to_joint(&self, position: f64, rod: ActuatorLoad) -> Result<JointState, DriveError> {
        super::check_load(position, &rod)?;
        super::ratio_to_joint(self.ratio(position)?, self.params.efficiency, position, rod)
    }

    /// A moving mass `moving_mass` \[kg\] on the rod seen at the joint:
    /// `ratio² m` (\[kg·m²\] revolute, \[kg\] prismatic).
    pub fn reflected_inertia(&self, q: f64, moving_mass: f64) -> Result<f64, DriveError> {
        super::check_inertia(moving_mass)?;
        super::finite(self.ratio(q)?.powi(2) * moving_mass, "reflected inertia")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::PowerFlow;

    /// Virgala et al. 2022: v_L is the extension, so the joint's 12 N (the paper's
    /// largest simulated load) at 10 mm/s is the rod's 12 N at 10 mm/s.
    /// v_L = −1 mm or 101 mm is outside the 100 mm stroke: flagged.
    #[test]
    fn virgala2022_direct_link() {
        let link = LinearLink::virgala2022_l12();
        let joint = JointState { position: 0.03, velocity: 0.01, effort: 12.0 };
        let a = link.to_actuator(joint).unwrap();
        assert_eq!((a.position, a.velocity, a.effort), (0.03, 0.01, 12.0));
        assert!(!a.limits.any() && a.flow == PowerFlow::Motoring);
        let at = |q: f64| link.to_actuator(JointState { position: q, ..joint }).unwrap().limits.travel;
        assert!(at(-0.001) && at(0.101) && !at(0.0) && !at(0.1));
        let r = link.joint_range();
        assert_eq!((r.min, r.max, r.min_end, r.max_end), (0.0, 0.1, RangeEnd::Stroke, RangeEnd::Stroke));
        assert_eq!(link.joint_effort(), EffortKind::Force);
        assert_eq!(link.to_joint(0.03, a.load()).unwrap(), joint);
    }

    /// The crank by hand at q = 0: P = (0.2, 0), C = (0, 0.06):
    /// ℓ = √(0.2² + 0.06²) = 0.208806 m, extension 0.056806 m,
    /// J = 0.2·0.06/0.208806 = 0.0574696 m; 1 N·m at the joint is
    /// 1/0.0574696 = 17.4005 N on the rod; 1 rad/s is 57.47 mm/s.
    #[test]
    fn crank_by_hand() {
        let link = LinearLink::new(LinearLinkParams::l12_crank()).unwrap();
        let a = link.to_actuator(JointState { position: 0.0, velocity: 1.0, effort: 1.0 }).unwrap();
        let l = 0.2f64.hypot(0.06);
        assert!((a.position - (l - 0.152)).abs() < 1e-15 && (a.position - 0.056806).abs() < 1e-6);
        assert!((a.velocity - 0.012 / l).abs() < 1e-15 && (a.effort - 17.4005).abs() < 1e-4);
        assert_eq!(link.joint_effort(), EffortKind::Torque);
    }

    /// The range ends are where the extension is 0 and 100 mm:
    /// cos θ = (0.2² + 0.06² − 0.152²)/(2·0.2·0.06) = 0.85400 → θ = 0.54717,
    /// q = θ − π/2 = −1.02363; cos θ = (0.0436 − 0.252²)/0.024 = −0.82933
    /// → θ = 2.54871, q = 0.97791.
    #[test]
    fn crank_range_by_hand() {
        let link = LinearLink::new(LinearLinkParams::l12_crank()).unwrap();
        let r = link.joint_range();
        assert_eq!((r.min_end, r.max_end), (RangeEnd::Stroke, RangeEnd::Stroke));
        assert!((r.min + 1.02363).abs() < 1e-5 && (r.max - 0.97791).abs() < 1e-5, "{r:?}");
        assert!(link.extension(r.min).unwrap().abs() < 1e-12);
        assert!((link.extension(r.max).unwrap() - 0.1).abs() < 1e-12);
        let flag =
            |q: f64| link.to_actuator(JointState { position: q, velocity: 0.0, effort: 0.0 }).unwrap().limits.travel;
        assert!(!flag(r.min) && !flag(r.max) && flag(r.min - 1e-3) && flag(r.max + 1e-3));
    }

    /// J = dℓ/dq against central differences of the extension (≤ 1e-9).
    #[test]
    fn lever_arm_matches_finite_differences() {
        let link = LinearLink::new(LinearLinkParams::l12_crank()).unwrap();
        let eps = 1e-6;
        for q in [-1.0, -0.5, 0.0, 0.3, 0.9] {
            let fd = (link.extension(q + eps).unwrap() - link.extension(q - eps).unwrap()) / (2.0 * eps);
            assert!((link.ratio(q).unwrap() - fd).abs() < 1e-9, "{q}");
        }
    }

    /// With a lossy linkage (η_f = 0.95, η_b = 0.85) the rod's power is the
    /// joint power / 0.95 when motoring and × 0.85 back-driven; the inverse
    /// returns the joint. A 0.02 kg rod weighs J²·0.02 at the joint.
    #[test]
    fn power_consistency_and_inertia() {
        let params = LinearLinkParams {
            efficiency: Efficiency { forward: 0.95, backward: 0.85 },
            ..LinearLinkParams::l12_crank()
        };
        let link = LinearLink::new(params).unwrap();
        for (v, t) in [(0.5, 0.8), (0.5, -0.8), (-0.2, 0.8), (0.0, -0.3)] {
            let joint = JointState { position: 0.4, velocity: v, effort: t };
            let a = link.to_actuator(joint).unwrap();
            let p = joint.power();
            let expected = if p >= 0.0 { p / 0.95 } else { p * 0.85 };
            assert!((a.power() - expected).abs() < 1e-12, "{v} {t}");
            let back = link.to_joint(0.4, a.load()).unwrap();
            assert!((back.effort - t).abs() < 1e-12 && (back.velocity - v).abs() < 1e-12);
        }
        let j = link.ratio(0.4).unwrap();
        assert!((link.reflected_inertia(0.4, 0.02).unwrap() - j * j * 0.02).abs() < 1e-15);
    }

    /// A stroke longer than the linkage can use ends the range at the dead
    /// centres (P = (0.1, 0), C = (0, 0.05): pin distances 0.05…0.15 m,
    /// stroke 0.04…0.24 m); there the mapping is an error. An actuator
    /// that can never fit is a parameter error.
    #[test]
    fn dead_centres_and_bad_mountings() {
        let geometry =
            LinkGeometry::Revolute { parent_point_m: [0.1, 0.0], child_point_m: [0.0, 0.05], retracted_length_m: 0.04 };
        let link =
            LinearLink::new(LinearLinkParams { geometry, stroke_m: 0.2, efficiency: Efficiency::IDEAL }).unwrap();
        let r = link.joint_range();
        assert_eq!((r.min_end, r.max_end), (RangeEnd::DeadCentre, RangeEnd::DeadCentre));
        assert!((r.min + PI / 2.0).abs() < 1e-15 && (r.max - PI / 2.0).abs() < 1e-15);
        let joint = JointState { position: r.max, velocity: 0.0, effort: 1.0 };
        assert!(matches!(link.to_actuator(joint), Err(DriveError::DeadCentre { .. })));
        let never =
            LinkGeometry::Revolute { parent_point_m: [0.1, 0.0], child_point_m: [0.0, 0.05], retracted_length_m: 0.2 };
        assert!(LinearLink::new(LinearLinkParams { geometry: never, ..LinearLinkParams::l12_crank() }).is_err());
        assert!(LinearLink::new(LinearLinkParams { stroke_m: 0.0, ..LinearLinkParams::virgala2022_l12() }).is_err());
    }
}
