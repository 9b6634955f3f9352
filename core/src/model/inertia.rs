//! Rigid-body inertia: physical-validity checks, lumping of two bodies, and
//! the solid-cuboid formula the presets use.
//!
//! A rotational inertia `I` about the centre of mass \[kg·m²\] is physical
//! when it is symmetric, positive semi-definite, and its principal moments
//! satisfy the triangle inequality `I₁ + I₂ ≥ I₃` (each moment is an integral
//! of squared distances, `I₁ = ∫(y² + z²) dm`, and `I₁ + I₂ − I₃ = 2∫z² dm ≥ 0`).
//!
//! An inertia that is not physical (URDF exports often have one: a CAD
//! tensor about the wrong point, a rounded moment) can be kept as given,
//! repaired or refused ([`InertiaPolicy`]). The repair ([`repair_inertia`])
//! works in the tensor's eigenbasis, keeping its principal axes: negative
//! principal moments are raised to 0, then, when the largest moment still
//! exceeds the sum of the other two by `e = I₃ − I₁ − I₂ > 0`, the moment
//! vector is projected onto the plane `I₁ + I₂ = I₃` along its normal
//! (1, 1, −1): `e/3` is added to I₁ and I₂ and taken from I₃. That
//! projection is the nearest valid tensor with the same axes in the
//! Frobenius norm (for a tensor with no negative moment), and it keeps the
//! moments' order and their sum minus `e/3`.
//!
//! Lumping (used when URDF fixed joints are merged): masses add, the centre
//! of mass is the mass-weighted mean, and each inertia is rotated into the
//! common frame (`R I Rᵀ`) and moved to the common centre of mass by the
//! parallel-axis theorem `I + m (|d|² 1 − d dᵀ)`.

use nalgebra::{Matrix3, Rotation3, SymmetricEigen, Vector3};

/// Relative tolerance of the symmetry, semi-definiteness and triangle
/// checks, scaled by the trace: round-off in a CAD export is accepted, a
/// wrong sign or a swapped moment is not.
const RELATIVE_TOLERANCE: f64 = 1e-9;

/// Absolute floor of the tolerance \[kg·m²\], for point masses.
const ABSOLUTE_TOLERANCE: f64 = 1e-12;

/// What to do with an inertia that is finite and symmetric but not
/// physical (a negative principal moment, or the triangle inequality
/// violated).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InertiaPolicy {
    /// Refuse it.
    #[default]
    Strict,
    /// Keep it as given (the CoM and kinematics do not use inertias; the
    /// dynamics use it as it is).
    Keep,
    /// Replace it by [`repair_inertia`]'s nearest valid tensor.
    Repair,
}

/// Why an inertia is not valid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InertiaProblem {
    /// An entry is NaN or infinite.
    NonFinite,
    /// The largest `|I − Iᵀ|` entry \[kg·m²\].
    Asymmetric(f64),
    /// The most negative principal moment \[kg·m²\].
    NotSemiDefinite(f64),
    /// The sorted principal moments `I₁ ≤ I₂ ≤ I₃` \[kg·m²\], with `I₁ + I₂ < I₃`.
    Triangle([f64; 3]),
}

impl InertiaProblem {
    /// Whether the tensor is a well-formed symmetric matrix that only fails
    /// the physical checks (what [`InertiaPolicy`] decides about).
    pub fn is_physical(&self) -> bool {
        matches!(self, InertiaProblem::NotSemiDefinite(_) | InertiaProblem::Triangle(_))
    }
}

impl std::fmt::Display for InertiaProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            InertiaProblem::NonFinite => write!(f, "inertia has a non-finite entry"),
            InertiaProblem::Asymmetric(a) => write!(f, "inertia is not symmetric (largest |I − Iᵀ| entry {a:e})"),
            InertiaProblem::NotSemiDefinite(m) => {
                write!(f, "inertia is not positive semi-definite (principal moment {m:e} kg·m²)")
            }
            InertiaProblem::Triangle([a, b, c]) => write!(
                f,
                "principal moments {a:e}, {b:e}, {c:e} kg·m² violate the triangle inequality I₁ + I₂ ≥ I₃ by {:.3e} kg·m² ({:.2} % of I₃)",
                c - a - b,
                100.0 * (c - a - b) / c
            ),
        }
    }
}

/// The first reason `inertia` is not finite, symmetric, positive
/// semi-definite and within the triangle inequality, if any.
pub fn inertia_problem(inertia: &Matrix3<f64>) -> Option<InertiaProblem> {
    if inertia.iter().any(|v| !v.is_finite()) {
        return Some(InertiaProblem::NonFinite);
    }
    let tol = RELATIVE_TOLERANCE * inertia.trace().abs() + ABSOLUTE_TOLERANCE;
    let asym = (inertia - inertia.transpose()).abs().max();
    if asym > tol {
        return Some(InertiaProblem::Asymmetric(asym));
    }
    let mut moments = SymmetricEigen::new(*inertia).eigenvalues;
    moments.as_mut_slice().sort_by(f64::total_cmp);
    if moments[0] < -tol {
        return Some(InertiaProblem::NotSemiDefinite(moments[0]));
    }
    if moments[0] + moments[1] < moments[2] - tol {
        return Some(InertiaProblem::Triangle([moments[0], moments[1], moments[2]]));
    }
    None
}

/// Checks that `inertia` is finite, symmetric, positive semi-definite and
/// satisfies the triangle inequality; the error says which and by how much.
pub fn check_inertia(inertia: &Matrix3<f64>) -> Result<(), String> {
    inertia_problem(inertia).map_or(Ok(()), |p| Err(p.to_string()))
}

/// The nearest valid inertia to a symmetric, finite `inertia` with the same
/// principal axes (module doc): negative moments raised to 0, then the
/// moments projected onto `I₁ + I₂ ≥ I₃`. A valid inertia comes back as it
/// was (up to the eigendecomposition's round-off).
pub fn repair_inertia(inertia: &Matrix3<f64>) -> Matrix3<f64> {
    let sym = (inertia + inertia.transpose()) * 0.5;
    let eig = SymmetricEigen::new(sym);
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let mut m = order.map(|k| eig.eigenvalues[k].max(0.0));
    let excess = m[2] - m[0] - m[1];
    if excess > 0.0 {
        m[0] += excess / 3.0;
        m[1] += excess / 3.0;
        m[2] -= excess / 3.0;
    }
    let mut moments = Vector3::zeros();
    for (slot, &k) in order.iter().enumerate() {
        moments[k] = m[slot];
    }
    let v = &eig.eigenvectors;
    let repaired = v * Matrix3::from_diagonal(&moments) * v.transpose();
    (repaired + repaired.transpose()) * 0.5
}

/// Inertia about the centre of mass of a solid cuboid of mass `mass` \[kg\]
/// and edge lengths `size` \[m\] along its frame's axes:
/// `Ixx = m (y² + z²) / 12`, and cyclically.
pub fn cuboid(mass: f64, size: [f64; 3]) -> Matrix3<f64> {
    let [x, y, z] = size.map(|s| s * s);
    Matrix3::from_diagonal(&Vector3::new(y + z, x + z, x + y)) * (mass / 12.0)
}

/// The inertia `inertia` (about the centre of mass of a body of mass `mass`)
/// expressed about a point displaced by `offset` from that centre of mass:
/// the parallel-axis theorem `I + m (|d|² 1 − d dᵀ)`.
pub fn shift(inertia: &Matrix3<f64>, mass: f64, offset: &Vector3<f64>) -> Matrix3<f64> {
    inertia + mass * (Matrix3::identity() * offset.norm_squared() - offset * offset.transpose())
}

/// Mass, centre of mass and inertia about it of a single body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass \[kg\].
    pub mass: f64,
    /// Centre of mass \[m\].
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass \[kg·m²\].
    pub inertia: Matrix3<f64>,
}

impl MassProperties {
    /// A body with no mass.
    pub const ZERO: MassProperties = MassProperties {
        mass: 0.0,
        com: Vector3::new(0.0, 0.0, 0.0),
        inertia: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// These properties expressed in a frame in which this body's frame has
    /// rotation `rotation` and origin `translation`.
    pub fn transformed(&self, rotation: &Rotation3<f64>, translation: &Vector3<f64>) -> Self {
        let r = rotation.matrix();
        MassProperties { mass: self.mass, com: r * self.com + translation, inertia: r * self.inertia * r.transpose() }
    }

    /// One rigid body made of `self` and `other`, both in the same frame.
    pub fn lumped_with(&self, other: &MassProperties) -> MassProperties {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return MassProperties::ZERO;
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let inertia =
            shift(&self.inertia, self.mass, &(self.com - com)) + shift(&other.inertia, other.mass, &(other.com - com));
        MassProperties { mass, com, inertia }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuboid_satisfies_the_checks_and_the_triangle_limit_of_a_plate() {
        assert!(check_inertia(&cuboid(2.0, [0.1, 0.2, 0.3])).is_ok());
        // A thin plate is the triangle inequality's equality case: Izz = Ixx + Iyy.
        let plate = cuboid(1.0, [0.3, 0.2, 0.0]);
        assert!((plate[(2, 2)] - plate[(0, 0)] - plate[(1, 1)]).abs() < 1e-15);
        assert!(check_inertia(&plate).is_ok());
    }

    #[test]
    fn rejects_each_kind_of_unphysical_inertia() {
        let neg = Matrix3::from_diagonal(&Vector3::new(-0.1, 0.2, 0.2));
        assert!(check_inertia(&neg).unwrap_err().contains("semi-definite"));
        let tri = Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, 0.05));
        assert!(check_inertia(&tri).unwrap_err().contains("triangle"));
        let mut asym = Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.1));
        asym[(0, 1)] = 0.01;
        assert!(check_inertia(&asym).unwrap_err().contains("symmetric"));
    }

    /// The repair of a triangle violation is the projection onto the
    /// plane I₁ + I₂ = I₃: diag(0.01, 0.01, 0.05) has excess 0.03, so
    /// 0.01 is added to the two small moments and taken from the large one,
    /// also when the tensor is given in a rotated frame (its axes are kept).
    /// No valid tensor with those axes is nearer (sampled on the plane and
    /// around the result): 1e-15 is round-off of an eigendecomposition of
    /// numbers ≈ 0.05.
    #[test]
    fn the_repair_projects_onto_the_valid_moments_and_keeps_the_axes() {
        let tri = Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, 0.05));
        let expected = Matrix3::from_diagonal(&Vector3::new(0.02, 0.02, 0.04));
        assert!((repair_inertia(&tri) - expected).abs().max() < 1e-15);
        assert!(check_inertia(&repair_inertia(&tri)).is_ok());
        let r = Rotation3::from_euler_angles(0.3, -0.7, 1.1);
        let rotated = r.matrix() * tri * r.matrix().transpose();
        let repaired = repair_inertia(&rotated);
        assert!((repaired - r.matrix() * expected * r.matrix().transpose()).abs().max() < 1e-15);
        let distance = (repaired - rotated).norm();
        for (a, b) in [(0.0, 0.0), (0.001, -0.001), (-0.002, 0.0005), (0.01, 0.02)] {
            // Other tensors with the same axes and I₁ + I₂ = I₃.
            let m = Vector3::new(0.02 + a, 0.02 + b, 0.04 + a + b);
            let other = r.matrix() * Matrix3::from_diagonal(&m) * r.matrix().transpose();
            assert!((other - rotated).norm() >= distance - 1e-15, "{a}, {b}");
        }
        // A negative moment is raised to 0 (then the triangle holds: 0 + 0.2 ≥ 0.2).
        let neg = Matrix3::from_diagonal(&Vector3::new(-0.1, 0.2, 0.2));
        assert!((repair_inertia(&neg) - Matrix3::from_diagonal(&Vector3::new(0.0, 0.2, 0.2))).abs().max() < 1e-15);
        // A valid tensor is left as it is.
        let ok = cuboid(2.0, [0.1, 0.2, 0.3]);
        assert!((repair_inertia(&ok) - ok).abs().max() < 1e-15);
    }

    /// Two equal cuboids side by side along x lump into one cuboid twice as
    /// long: the lumped inertia must equal the closed form of the long one.
    #[test]
    fn lumping_two_halves_gives_the_whole_cuboid() {
        let half = |x: f64| MassProperties {
            mass: 1.0,
            com: Vector3::new(x, 0.0, 0.0),
            inertia: cuboid(1.0, [0.1, 0.2, 0.3]),
        };
        let whole = half(-0.05).lumped_with(&half(0.05));
        assert_eq!(whole.mass, 2.0);
        assert!(whole.com.norm() < 1e-15);
        let expected = cuboid(2.0, [0.2, 0.2, 0.3]);
        assert!((whole.inertia - expected).abs().max() < 1e-15);
    }
}
