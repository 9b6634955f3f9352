//! The planar triangle a linear element makes with a revolute joint: the
//! joint O at the origin, a point P fixed on the parent link and a point C
//! on the child, at `C*(q) = R(q) C` (R counter-clockwise). The knee's
//! ball screw (Zhu & Thomas 2023 eqs 1–9: P = A, C = B) and a linear actuator on a
//! link share it.
//!
//! ```text
//! ℓ(q)   = |C* − P|                         element length
//! c(q)   = P × C* = P_x C*_y − P_y C*_x      twice the signed area of O, P, C*
//! d(q)   = P · C*
//! J(q)   = dℓ/dq = c / ℓ                     signed lever arm, |J| = h
//! J'(q)  = d²ℓ/dq² = d/ℓ − c²/ℓ³             (dc/dq = P × perp(C*) = P · C*)
//! h(q)   = 2·area(O, P, C*) / ℓ              Heron (eq 5), |h| = |J|
//! ```
//!
//! With a = |OP|, b = |OC| and θ(q) = θ₀ + q the signed angle from OP to
//! OC*, `ℓ² = a² + b² − 2ab cos θ` and `c = ab sin θ`. The lever arm
//! vanishes at the dead centres θ = 0 and θ = ±π; the working range is
//! the open interval between them that contains q = 0 (θ ∈ (0, π) when
//! sin θ₀ > 0, where ℓ grows with q; θ ∈ (−π, 0) otherwise). The lever
//! arm peaks at h = min(a, b) where cos θ = min(a, b)/max(a, b): the
//! angle of the triangle at the shorter arm's end is then a right angle.

use super::DriveError;
use super::DriveParam;
use std::f64::consts::PI;

/// A lever arm below this fraction of a + b counts as a dead centre.
pub(crate) const DEAD_CENTRE_TOLERANCE: f64 = 1e-9;

/// The triangle's fixed data (validated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Triangle {
    /// P, on the parent \[m\].
    pub fixed: [f64; 2],
    /// C at q = 0, on the child \[m\].
    pub moving: [f64; 2],
    /// a = |OP| \[m\].
    pub fixed_radius: f64,
    /// b = |OC| \[m\].
    pub moving_radius: f64,
    /// θ₀ ∈ (−π, π), the signed angle from OP to OC at q = 0 \[rad\].
    pub angle_at_zero: f64,
}

/// The triangle at one joint position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pose {
    /// C* = R(q) C \[m\].
    pub moving: [f64; 2],
    /// ℓ = |C* − P| \[m\].
    pub length: f64,
    /// c = P × C* \[m²\].
    pub cross: f64,
    /// d = P · C* \[m²\].
    pub dot: f64,
}

impl Pose {
    /// J = dℓ/dq = c/ℓ \[m/rad\].
    pub fn jacobian(&self) -> f64 {
        if self.length > 0.0 { self.cross / self.length } else { 0.0 }
    }

    /// J' = d²ℓ/dq² = d/ℓ − c²/ℓ³ \[m/rad²\].
    pub fn jacobian_rate(&self) -> f64 {
        if self.length > 0.0 { self.dot / self.length - self.cross * self.cross / self.length.powi(3) } else { 0.0 }
    }
}

impl Triangle {
    /// Validates the points: finite, neither at the joint, and q = 0 not a
    /// dead centre (O, P, C not collinear).
    pub fn new(
        fixed: [f64; 2],
        moving: [f64; 2],
        fixed_field: DriveParam,
        moving_field: DriveParam,
    ) -> Result<Self, DriveError> {
        for (point, field) in [(fixed, fixed_field), (moving, moving_field)] {
            for value in point {
                if !value.is_finite() {
                    return Err(DriveError::Parameter { field, value, expected: "a finite point" });
                }
            }
            let r = point[0].hypot(point[1]);
            if r <= 0.0 {
                return Err(DriveError::Parameter { field, value: r, expected: "a point away from the joint axis" });
            }
        }
        let (a, b) = (fixed[0].hypot(fixed[1]), moving[0].hypot(moving[1]));
        let cross = fixed[0] * moving[1] - fixed[1] * moving[0];
        let dot = fixed[0] * moving[0] + fixed[1] * moving[1];
        if cross.abs() <= DEAD_CENTRE_TOLERANCE * a * b {
            return Err(DriveError::Parameter {
                field: moving_field,
                value: cross / (a * b),
                expected: "not collinear with the joint and the parent point at q = 0 (a dead centre)",
            });
        }
        Ok(Triangle { fixed, moving, fixed_radius: a, moving_radius: b, angle_at_zero: cross.atan2(dot) })
    }

    /// The triangle at joint position `q` \[rad\].
    pub fn pose(&self, q: f64) -> Pose {
        let (s, c) = q.sin_cos();
        let [bx, by] = self.moving;
        let moving = [c * bx - s * by, s * bx + c * by];
        let [px, py] = self.fixed;
        let length = (moving[0] - px).hypot(moving[1] - py);
        Pose { moving, length, cross: px * moving[1] - py * moving[0], dot: px * moving[0] + py * moving[1] }
    }

    /// +1 when the working branch has θ ∈ (0, π) (ℓ grows with q), −1
    /// when θ ∈ (−π, 0).
    pub fn branch_sign(&self) -> f64 {
        if self.angle_at_zero > 0.0 { 1.0 } else { -1.0 }
    }

    /// The open working range between the dead centres \[rad\].
    pub fn working_range(&self) -> [f64; 2] {
        let t0 = self.angle_at_zero;
        if t0 > 0.0 { [-t0, PI - t0] } else { [-PI - t0, -t0] }
    }

    /// J at `q` if `q` is inside the working range and the lever arm is not
    /// vanishing, else [`DriveError::DeadCentre`].
    pub fn working_jacobian(&self, q: f64, pose: &Pose) -> Result<f64, DriveError> {
        let range = self.working_range();
        let j = pose.jacobian();
        let tolerance = DEAD_CENTRE_TOLERANCE * (self.fixed_radius + self.moving_radius);
        if q > range[0] && q < range[1] && self.branch_sign() * j > tolerance {
            Ok(j)
        } else {
            Err(DriveError::DeadCentre { position: q, range })
        }
    }

    /// The joint position on the working branch where the element has
    /// length `length` \[m\], or `None` when no pose has it.
    pub fn position_for_length(&self, length: f64) -> Option<f64> {
        let (a, b) = (self.fixed_radius, self.moving_radius);
        let cos = (a * a + b * b - length * length) / (2.0 * a * b);
        if !(-1.0..=1.0).contains(&cos) {
            return None;
        }
        Some(self.branch_sign() * cos.acos() - self.angle_at_zero)
    }

    /// The peak of the lever arm on the working branch: (q \[rad\], h \[m\]).
    pub fn max_lever_arm(&self) -> (f64, f64) {
        let (a, b) = (self.fixed_radius, self.moving_radius);
        let theta = (a.min(b) / a.max(b)).acos();
        (self.branch_sign() * theta - self.angle_at_zero, a.min(b))
    }
}

/// The height of the triangle O–P–C* over the side P–C* by Heron's formula
/// (Zhu & Thomas 2023 eq 5): `h = 2η/ℓ`, `η = √(s(s − |OP|)(s − |OC*|)(s − ℓ))`,
/// evaluated in Kahan's ordering (sides sorted, brackets as below) so
/// that thin triangles near a dead centre keep their digits; the product
/// is clamped at 0 against round-off. 0 when ℓ = 0.
pub(crate) fn heron_height(triangle: &Triangle, pose: &Pose) -> f64 {
    let sides = [triangle.fixed_radius, triangle.moving_radius, pose.length];
    let (mut x, mut y, mut z) = (sides[0], sides[1], sides[2]);
    if x < y {
        std::mem::swap(&mut x, &mut y);
    }
    if y < z {
        std::mem::swap(&mut y, &mut z);
    }
    if x < y {
        std::mem::swap(&mut x, &mut y);
    }
    let product = (x + (y + z)) * (z - (x - y)) * (z + (x - y)) * (x + (y - z));
    let area = 0.25 * product.max(0.0).sqrt();
    if pose.length > 0.0 { 2.0 * area / pose.length } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A right angle at C: P = (2, 0), C = (0, 1): ℓ = √5, c = 2,
    /// J = 2/√5 = h (the height over the hypotenuse of a 2-by-1 right
    /// triangle), d = 0, so J' = −c²/ℓ³ = −4/5^{3/2}. θ₀ = π/2, the working
    /// range (−π/2, π/2), and the lever arm peaks at h = 1 where
    /// cos θ = 1/2, q = π/3 − π/2 = −π/6.
    #[test]
    fn right_triangle_by_hand() {
        let t = Triangle::new([2.0, 0.0], [0.0, 1.0], DriveParam::ParentPoint, DriveParam::ChildPoint).unwrap();
        let pose = t.pose(0.0);
        let l = 5f64.sqrt();
        assert!((pose.length - l).abs() < 1e-15 && (pose.jacobian() - 2.0 / l).abs() < 1e-15);
        assert!((heron_height(&t, &pose) - 2.0 / l).abs() < 1e-15);
        assert!((pose.jacobian_rate() + 4.0 / l.powi(3)).abs() < 1e-15);
        let range = t.working_range();
        assert!((range[0] + PI / 2.0).abs() < 1e-15 && (range[1] - PI / 2.0).abs() < 1e-15);
        let (q, h) = t.max_lever_arm();
        assert!((q + PI / 6.0).abs() < 1e-15 && (h - 1.0).abs() < 1e-15);
        assert!((t.pose(q).jacobian() - 1.0).abs() < 1e-15);
        // Lengths map back to positions on the branch.
        let q = t.position_for_length(2.0).unwrap();
        assert!((t.pose(q).length - 2.0).abs() < 1e-14 && q > range[0] && q < range[1]);
        assert_eq!(t.position_for_length(3.5), None);
        assert!(matches!(t.working_jacobian(PI / 2.0, &t.pose(PI / 2.0)), Err(DriveError::DeadCentre { .. })));
    }

    /// The mirror image (C below the line OP) works on the other branch.
    #[test]
    fn negative_branch_mirrors() {
        let t = Triangle::new([2.0, 0.0], [0.0, -1.0], DriveParam::ParentPoint, DriveParam::ChildPoint).unwrap();
        assert_eq!(t.branch_sign(), -1.0);
        let (q, h) = t.max_lever_arm();
        assert!((q - PI / 6.0).abs() < 1e-15 && (h - 1.0).abs() < 1e-15);
        assert!(t.working_jacobian(0.0, &t.pose(0.0)).unwrap() < 0.0);
        let q = t.position_for_length(2.0).unwrap();
        assert!((t.pose(q).length - 2.0).abs() < 1e-14 && q > 0.0, "ℓ falls with q here");
        assert!(Triangle::new([2.0, 0.0], [-1.0, 0.0], DriveParam::ParentPoint, DriveParam::ChildPoint).is_err());
        assert!(Triangle::new([0.0, 0.0], [-1.0, 1.0], DriveParam::ParentPoint, DriveParam::ChildPoint).is_err());
    }
}
