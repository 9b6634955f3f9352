//! Inverse kinematics of the parallelogram biped (Virgala et al. 2022 eqs 39–48):
//! from the base height v_Z, the right sole centre (x_P, y_P) and α, the
//! other coordinates β, v_L, v_P.
//!
//! Three conditions (base height, foot x, foot height) fix three of the
//! four coordinates; the fourth, α, is free — the paper fixes it by the
//! CoG ([`super::place_cog`], [`super::configuration`]). With α given:
//!
//! ```text
//! l cos α + n − v_L = v_Z                      (eqs 39, 44)
//! l sin β − l sin α = x_P                      (eq 41)
//! l cos α − v_L + v_P − l cos β = y_P          (eq 46)
//!
//! β   = asin((x_P + l sin α)/l)                (eq 43)
//! v_L = l cos α + n − v_Z                      (eq 45)
//! v_P = l cos β + n − v_Z + y_P                (eqs 47–48)
//! ```
//!
//! and, the other way, `α = asin((l sin β − x_P)/l)` (eq 42, sign
//! corrected) and `|α| = acos((v_Z + v_L − n)/l)` (eq 40: the sign of α is
//! lost). Both lever angles stay in (−π/2, π/2) (the model's angle range
//! is inside it), so asin's principal branch is the only one.
//!
//! Errors, in the order checked: α outside the angle range
//! ([`ParallelogramError::Limit`] on α); x_P out of the right leg's reach,
//! |sin β| > 1 ([`ParallelogramError::Unreachable`] on x_P, with the
//! reachable `[−l − l sin α, l − l sin α]`); β, v_L, v_P outside their
//! ranges (`Limit` on each).

use super::error::{ParallelogramError, Quantity, finite, within};
use super::forward::Coordinates;
use super::model::ParallelogramModel;

/// Where the right sole is and how high the base: the IK's target.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FootTarget {
    /// x_P: the right sole centre along the ground from the left one \[m\].
    pub x_p: f64,
    /// y_P: its height above the left sole's plane \[m\] (> 0: the right
    /// foot is up, < 0: the left foot is).
    pub y_p: f64,
    /// v_Z: the height of point Z (the base) above the left sole's plane
    /// \[m\].
    pub v_z: f64,
}

impl FootTarget {
    pub(crate) fn check(&self) -> Result<(), ParallelogramError> {
        finite(self.x_p, Quantity::XP)?;
        finite(self.y_p, Quantity::YP)?;
        finite(self.v_z, Quantity::VZ)?;
        Ok(())
    }
}

/// Eqs 43, 45, 48: β, v_L, v_P for `alpha` \[rad\] and `target`, every
/// limit checked (module doc).
pub fn inverse(model: &ParallelogramModel, target: FootTarget, alpha: f64) -> Result<Coordinates, ParallelogramError> {
    target.check()?;
    finite(alpha, Quantity::Alpha)?;
    within(alpha, model.params().angle_range, Quantity::Alpha)?;
    let q = geometry(model, target, alpha)?;
    check_limits(model, &q)?;
    Ok(q)
}

/// Eqs 43, 45, 48 without limits: only |sin β| ≤ 1 is required.
pub(crate) fn geometry(
    model: &ParallelogramModel,
    target: FootTarget,
    alpha: f64,
) -> Result<Coordinates, ParallelogramError> {
    let d = model.params().dimensions;
    let (sa, ca) = alpha.sin_cos();
    let sin_beta = (target.x_p + d.l * sa) / d.l;
    if !(-1.0..=1.0).contains(&sin_beta) {
        return Err(ParallelogramError::Unreachable {
            quantity: Quantity::XP,
            value: target.x_p,
            reachable: [-d.l - d.l * sa, d.l - d.l * sa],
        });
    }
    let beta = sin_beta.asin();
    Ok(Coordinates {
        alpha,
        beta,
        v_l: d.l * ca + d.n - target.v_z,
        v_p: d.l * beta.cos() + d.n - target.v_z + target.y_p,
    })
}

/// Checks `q` against the model's ranges: α and β in the angle range, v_L
/// and v_P in the stroke.
pub fn check_limits(model: &ParallelogramModel, q: &Coordinates) -> Result<(), ParallelogramError> {
    let p = model.params();
    within(finite(q.alpha, Quantity::Alpha)?, p.angle_range, Quantity::Alpha)?;
    within(finite(q.beta, Quantity::Beta)?, p.angle_range, Quantity::Beta)?;
    within(finite(q.v_l, Quantity::VL)?, p.stroke_range, Quantity::VL)?;
    within(finite(q.v_p, Quantity::VP)?, p.stroke_range, Quantity::VP)?;
    Ok(())
}

/// Eq 42 with its sign corrected: `α = asin((l sin β − x_P)/l)` \[rad\].
/// Unreachable x_P (|argument| > 1) is an error with the reachable
/// `[l sin β − l, l sin β + l]`.
pub fn alpha_from_beta(model: &ParallelogramModel, x_p: f64, beta: f64) -> Result<f64, ParallelogramError> {
    finite(x_p, Quantity::XP)?;
    finite(beta, Quantity::Beta)?;
    let l = model.params().dimensions.l;
    let s = (l * beta.sin() - x_p) / l;
    if !(-1.0..=1.0).contains(&s) {
        let lb = l * beta.sin();
        return Err(ParallelogramError::Unreachable {
            quantity: Quantity::XP,
            value: x_p,
            reachable: [lb - l, lb + l],
        });
    }
    Ok(s.asin())
}

/// Eq 40: `|α| = acos((v_Z + v_L − n)/l)` \[rad\], in \[0, π/2\] (cos α ≥ 0).
/// A base height the lever cannot give is an error with the reachable
/// `[n − v_L, n + l − v_L]`.
pub fn alpha_magnitude_from_stroke(model: &ParallelogramModel, v_z: f64, v_l: f64) -> Result<f64, ParallelogramError> {
    finite(v_z, Quantity::VZ)?;
    finite(v_l, Quantity::VL)?;
    let d = model.params().dimensions;
    let c = (v_z + v_l - d.n) / d.l;
    if !(0.0..=1.0).contains(&c) {
        return Err(ParallelogramError::Unreachable {
            quantity: Quantity::VZ,
            value: v_z,
            reachable: [d.n - v_l, d.n + d.l - v_l],
        });
    }
    Ok(c.acos())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parallelogram::forward::forward;
    use std::f64::consts::FRAC_PI_3;

    fn linspace(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
        (0..n).map(move |i| a + (b - a) * i as f64 / (n - 1) as f64)
    }

    /// FK ∘ IK = id over a grid of targets (13 α × 13 x_P × 5 y_P × 5 v_Z
    /// = 4225): every target the IK accepts, FK puts the right sole at
    /// (x_P, y_P) and the base at v_Z to 1e-15 m (a few roundings of
    /// 0.1 m terms, ε·0.1 ≈ 2e-17 m each), with α unchanged. Every target
    /// it refuses is refused for the right reason, checked from eqs
    /// 41–48 directly. At least a quarter of the grid is reachable, so
    /// the sweep is not vacuous.
    #[test]
    fn forward_of_inverse_is_the_identity() {
        let model = ParallelogramModel::preset();
        let (l, n) = (0.1, 0.04);
        let (mut ok, mut total) = (0, 0);
        for alpha in linspace(-FRAC_PI_3, FRAC_PI_3, 13) {
            for x_p in linspace(-0.15, 0.15, 13) {
                for y_p in linspace(-0.04, 0.04, 5) {
                    for v_z in linspace(0.04, 0.16, 5) {
                        total += 1;
                        let target = FootTarget { x_p, y_p, v_z };
                        let sb = (x_p + l * alpha.sin()) / l;
                        let v_l = l * alpha.cos() + n - v_z;
                        match inverse(&model, target, alpha) {
                            Ok(q) => {
                                ok += 1;
                                let back = forward(&model, q, 0.0).unwrap().foot_target();
                                assert!((back.x_p - x_p).abs() < 1e-15, "{back:?} vs {target:?}");
                                assert!((back.y_p - y_p).abs() < 1e-15 && (back.v_z - v_z).abs() < 1e-15);
                                assert_eq!(q.alpha, alpha);
                            }
                            Err(ParallelogramError::Unreachable { quantity: Quantity::XP, value, reachable }) => {
                                assert!(sb.abs() > 1.0 && value == x_p);
                                assert!(x_p < reachable[0] || x_p > reachable[1]);
                            }
                            Err(ParallelogramError::Limit { quantity: Quantity::Beta, value, .. }) => {
                                assert!(sb.abs() <= 1.0 && value.abs() > FRAC_PI_3);
                            }
                            Err(ParallelogramError::Limit { quantity: Quantity::VL, value, .. }) => {
                                assert!((value - v_l).abs() < 1e-15 && !(0.0..=0.1).contains(&v_l));
                            }
                            Err(ParallelogramError::Limit { quantity: Quantity::VP, value, .. }) => {
                                assert!((0.0..=0.1).contains(&v_l) && !(0.0..=0.1).contains(&value));
                                let v_p = l * (1.0 - sb * sb).sqrt() + n - v_z + y_p;
                                assert!((value - v_p).abs() < 1e-15);
                            }
                            Err(e) => panic!("{target:?}, α = {alpha}: unexpected {e}"),
                        }
                    }
                }
            }
        }
        assert!(ok * 4 > total, "only {ok} of {total} reachable");
    }

    /// IK ∘ FK = id over the coordinates within limits (9 α × 9 β × 5 v_L
    /// × 5 v_P): FK's (x_P, y_P, v_Z) and α give back β to 1e-14 rad
    /// (asin's condition number 1/cos β ≤ 2 within ±60°) and v_L, v_P to
    /// 1e-15 m.
    #[test]
    fn inverse_of_forward_is_the_identity() {
        let model = ParallelogramModel::preset();
        for alpha in linspace(-FRAC_PI_3, FRAC_PI_3, 9) {
            for beta in linspace(-FRAC_PI_3, FRAC_PI_3, 9) {
                for v_l in linspace(0.0, 0.1, 5) {
                    for v_p in linspace(0.0, 0.1, 5) {
                        let q = Coordinates { alpha, beta, v_l, v_p };
                        let target = forward(&model, q, 0.0).unwrap().foot_target();
                        // The stroke ends may come back a rounding outside [0, 0.1].
                        let back = geometry(&model, target, alpha).unwrap();
                        assert!((back.beta - beta).abs() < 1e-14, "{q:?} → {back:?}");
                        assert!((back.v_l - v_l).abs() < 1e-15 && (back.v_p - v_p).abs() < 1e-15, "{q:?} → {back:?}");
                    }
                }
            }
        }
    }

    /// Eq 42 corrected returns α; as printed, asin((x_P − l sin β)/l), it
    /// returns −α. Eq 40 returns |α|.
    #[test]
    fn eqs_40_and_42() {
        let model = ParallelogramModel::preset();
        let q = Coordinates { alpha: -0.4, beta: 0.7, v_l: 0.03, v_p: 0.06 };
        let t = forward(&model, q, 0.0).unwrap().foot_target();
        let alpha = alpha_from_beta(&model, t.x_p, q.beta).unwrap();
        assert!((alpha - q.alpha).abs() < 1e-15);
        let printed = ((t.x_p - 0.1 * q.beta.sin()) / 0.1).asin();
        assert!((printed + q.alpha).abs() < 1e-15);
        let magnitude = alpha_magnitude_from_stroke(&model, t.v_z, q.v_l).unwrap();
        assert!((magnitude - 0.4).abs() < 1e-14);
        assert!(matches!(
            alpha_magnitude_from_stroke(&model, 0.2, 0.03),
            Err(ParallelogramError::Unreachable { quantity: Quantity::VZ, .. })
        ));
    }

    /// Unreachable and out-of-limit targets name the quantity, its value
    /// and the allowed range: x_P = 0.25 m with α = 0 needs sin β = 2.5
    /// (reach [−0.1, 0.1] m); x_P = 0.095 needs β = 71.8° > 60°;
    /// v_Z = 0.15 with α = 0 needs v_L = 0.1 + 0.04 − 0.15 = −0.01 m;
    /// y_P = 0.07 with β = 0 needs v_P = 0.1 + 0.04 − 0.1 + 0.07 = 0.11 m.
    #[test]
    fn errors_name_the_quantity() {
        let model = ParallelogramModel::preset();
        let t = FootTarget { x_p: 0.0, y_p: 0.0, v_z: 0.1 };
        let e = inverse(&model, FootTarget { x_p: 0.25, ..t }, 0.0).unwrap_err();
        assert_eq!(e, ParallelogramError::Unreachable { quantity: Quantity::XP, value: 0.25, reachable: [-0.1, 0.1] });
        assert_eq!(
            e.to_string(),
            "x_P = 0.25 m cannot be reached: with the other inputs it must be within [-0.1, 0.1] m"
        );
        let e = inverse(&model, FootTarget { x_p: 0.095, ..t }, 0.0).unwrap_err();
        let ParallelogramError::Limit { quantity: Quantity::Beta, value, range } = e else { panic!("{e}") };
        assert!((value - 0.95f64.asin()).abs() < 1e-15 && range == [-FRAC_PI_3, FRAC_PI_3]);
        assert!(e.to_string().starts_with("β = 1.253"), "{e}");
        let e = inverse(&model, FootTarget { v_z: 0.15, ..t }, 0.0).unwrap_err();
        let ParallelogramError::Limit { quantity: Quantity::VL, value, range } = e else { panic!("{e}") };
        assert!((value + 0.01).abs() < 1e-15 && range == [0.0, 0.1]);
        let e = inverse(&model, FootTarget { y_p: 0.07, ..t }, 0.0).unwrap_err();
        let ParallelogramError::Limit { quantity: Quantity::VP, value, .. } = e else { panic!("{e}") };
        assert!((value - 0.11).abs() < 1e-15);
        assert!(matches!(
            inverse(&model, t, 1.2),
            Err(ParallelogramError::Limit { quantity: Quantity::Alpha, value: 1.2, .. })
        ));
        assert_eq!(
            inverse(&model, FootTarget { y_p: f64::INFINITY, ..t }, 0.0),
            Err(ParallelogramError::NonFinite { quantity: Quantity::YP })
        );
    }
}
