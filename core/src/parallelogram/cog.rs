//! Placing the CoG on flat ground (Virgala et al. 2022 eqs 49–54): α from the
//! desired CoG x-position x_T, then β, v_L, v_P by the IK.
//!
//! With the part CoGs of eqs 12–19 (see [`mod@super::forward`]) and
//! `l sin β = x_P + l sin α` (eq 53):
//!
//! ```text
//! m x_T = Σ m_i x_i                                                          (eqs 49–50)
//!       = h m − ch_x (m_CHL + m_CHP) − u_x (m_UL + m_UP) − z_x m_Z − h_x m_H
//!         − l sin α (m_NL/2 + m_UL + m_Z + m_H + m_UP + m_NP + m_CHP)
//!         + l sin β (m_NP/2 + m_CHP)                                         (eq 51)
//!       = k_0 + k_foot x_P − B l sin α                                       (eqs 52–53)
//! α     = asin(E / (B l)),   E = k_0 + k_foot x_P − m x_T                    (eq 54)
//!
//! m y_T = n m − ch_y (m_CHL + m_CHP) − z_y m_Z + h_y m_H − u_y (m_UL + m_UP)
//!         + l cos α (m_NL/2 + m_UL + m_H + m_Z + m_UP + m_NP + m_CHP)
//!         − v_L (m_H + m_Z + m_UP + m_NP + m_CHP) + v_P (m_UP + m_NP + m_CHP)
//!         − l cos β (m_NP/2 + m_CHP)                                         (eq 58)
//!       = C + D l cos α,   C = c_0 + c_p v_P + c_z v_Z + k_foot y_P           (eqs 59–63)
//! ```
//!
//! (B, D, k_0, k_foot, c_0, c_p, c_z: [`super::MassSums`].) The CoG's x
//! depends on α and x_P only — not on v_L, v_P or y_P — so on flat
//! ground eq 54 places it exactly, as §6.2 says ("corresponds to the
//! required value after the first recalculation").
//!
//! A target outside `[(k_0 + k_foot x_P − B l)/m, (k_0 + k_foot x_P + B l)/m]`
//! (|sin α| > 1) is [`ParallelogramError::Unreachable`] on x_T; one that
//! needs α, β or a stroke outside its range is
//! [`ParallelogramError::Limit`] on that coordinate.

use super::error::{ParallelogramError, Quantity, finite};
use super::forward::{Coordinates, SagittalPoint};
use super::inverse::{FootTarget, inverse};
use super::model::ParallelogramModel;

/// Eqs 51 and 58: the total CoG in g0 of configuration `q`, as the paper
/// sums it (equal to [`mod@super::forward`]'s `ground.cog`) \[m\].
pub fn cog_closed_form(model: &ParallelogramModel, q: &Coordinates) -> SagittalPoint {
    let p = model.params();
    let (d, o, m) = (p.dimensions, p.cog_offsets, p.masses);
    let s = model.sums();
    let (sa, ca) = q.alpha.sin_cos();
    let (sb, cb) = q.beta.sin_cos();
    let x = s.k_0 - d.l * sa * (m.n_l / 2.0 + m.u_l + m.z + m.h + m.u_p + m.n_p + m.ch_p)
        + d.l * sb * (m.n_p / 2.0 + m.ch_p);
    let y = d.n * s.total - o.ch_y * (m.ch_l + m.ch_p) - q.v_l * (m.h + m.z + m.u_p + m.n_p + m.ch_p)
        + o.h_y * m.h
        + d.l * ca * (m.n_l / 2.0 + m.u_l + m.h + m.z + m.u_p + m.n_p + m.ch_p)
        - o.z_y * m.z
        - o.u_y * (m.u_l + m.u_p)
        + q.v_p * (m.u_p + m.n_p + m.ch_p)
        - d.l * cb * (m.n_p / 2.0 + m.ch_p);
    SagittalPoint { x: x / s.total, z: y / s.total }
}

/// Eq 63: m y_T = C + D l cos α for a configuration with base height v_Z,
/// right sole height y_P and right stroke v_P \[m\] (divided by m).
pub fn cog_height(model: &ParallelogramModel, alpha: f64, v_z: f64, y_p: f64, v_p: f64) -> f64 {
    let s = model.sums();
    let c = s.c_0 + s.c_p * v_p + s.c_z * v_z + s.k_foot * y_p;
    (c + s.d * model.params().dimensions.l * alpha.cos()) / s.total
}

/// Eq 54: α \[rad\] that puts the CoG at x = `x_t` with the right sole at
/// `x_p` \[m\]. No limit is checked; |sin α| > 1 is an error on x_T.
pub fn alpha_for_cog(model: &ParallelogramModel, x_p: f64, x_t: f64) -> Result<f64, ParallelogramError> {
    finite(x_p, Quantity::XP)?;
    finite(x_t, Quantity::XT)?;
    let s = model.sums();
    let bl = s.b * model.params().dimensions.l;
    let free = s.k_0 + s.k_foot * x_p;
    let sin_alpha = (free - s.total * x_t) / bl;
    if !(-1.0..=1.0).contains(&sin_alpha) {
        return Err(ParallelogramError::Unreachable {
            quantity: Quantity::XT,
            value: x_t,
            reachable: [(free - bl) / s.total, (free + bl) / s.total],
        });
    }
    Ok(sin_alpha.asin())
}

/// Eq 54, then eqs 43, 45, 48: the configuration with the right sole and
/// the base at `target` and the CoG at x = `x_t` \[m\] on flat ground,
/// every limit checked.
pub fn place_cog(model: &ParallelogramModel, target: FootTarget, x_t: f64) -> Result<Coordinates, ParallelogramError> {
    target.check()?;
    let alpha = alpha_for_cog(model, target.x_p, x_t)?;
    inverse(model, target, alpha)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parallelogram::forward::forward;
    use crate::parallelogram::inverse::geometry;
    use crate::parallelogram::test_model;

    /// Eqs 51 and 58 (summed by hand in the paper) equal the chain's CoG
    /// (eqs 12–19 through the SE(2) products) to 1e-16 m, on a model whose
    /// offsets and masses are all distinct and non-zero (so a wrong sign
    /// on any term shows), over a grid of coordinates; eq 63 (v_L and
    /// cos β eliminated) equals it too.
    #[test]
    fn closed_forms_equal_the_chain() {
        let model = test_model();
        for alpha in [-0.9, -0.3, 0.0, 0.4, 1.0] {
            for beta in [-1.0, -0.2, 0.5, 0.8] {
                for (v_l, v_p) in [(0.01, 0.07), (0.05, 0.0), (0.09, 0.03)] {
                    let q = Coordinates { alpha, beta, v_l, v_p };
                    let pose = forward(&model, q, 0.0).unwrap();
                    let c = cog_closed_form(&model, &q);
                    assert!((c.x - pose.ground.cog.x).abs() < 1e-16 && (c.z - pose.ground.cog.z).abs() < 1e-16);
                    let t = pose.foot_target();
                    let y = cog_height(&model, alpha, t.v_z, t.y_p, v_p);
                    assert!((y - pose.ground.cog.z).abs() < 1e-16, "{y} vs {}", pose.ground.cog.z);
                }
            }
        }
    }

    /// Eq 54 places the CoG exactly: FK's CoG x equals x_T to 1e-16 m
    /// (round-off of 0.1 m terms) over a grid of x_P, x_T, y_P, v_Z,
    /// and the CoG does not depend on y_P or v_Z.
    #[test]
    fn eq_54_places_the_cog_to_round_off() {
        let model = test_model();
        let mut solved = 0;
        for x_p in [-0.06, -0.03, 0.0, 0.02, 0.05] {
            for x_t in [-0.03, -0.01, 0.0, 0.015, 0.03] {
                for (y_p, v_z) in [(0.0, 0.1), (0.02, 0.11), (-0.015, 0.09)] {
                    let target = FootTarget { x_p, y_p, v_z };
                    let alpha = alpha_for_cog(&model, x_p, x_t).unwrap();
                    let Ok(q) = geometry(&model, target, alpha) else { continue };
                    solved += 1;
                    let cog = forward(&model, q, 0.0).unwrap().ground.cog;
                    assert!((cog.x - x_t).abs() < 1e-16, "{target:?} x_T = {x_t}: {}", cog.x);
                }
            }
        }
        assert!(solved >= 60, "{solved}");
    }

    /// Preset, by hand: CoG over the left sole centre (x_T = 0) with the
    /// feet together (x_P = 0): sin α = k_0/(B l), k_0 = h m − ch_x·2m_CH
    /// = 0.01·0.902 − 0.01·0.228 = 0.00674 kg·m, B l = 0.0622 kg·m, so
    /// α = asin(0.108360) = 0.108573 rad: the ankle pivot is 10 mm ahead
    /// of the sole centre and the upper body must sit 10.8 mm behind it.
    #[test]
    fn preset_standing_pose_by_hand() {
        let model = ParallelogramModel::preset();
        let alpha = alpha_for_cog(&model, 0.0, 0.0).unwrap();
        assert!((alpha - (0.00674f64 / 0.0622).asin()).abs() < 1e-15);
        assert!((alpha - 0.108573).abs() < 1e-6);
        let q = place_cog(&model, FootTarget { x_p: 0.0, y_p: 0.0, v_z: 0.1 }, 0.0).unwrap();
        assert!((q.beta - alpha).abs() < 1e-15, "feet together: the legs are parallel");
        assert!((q.v_l - (0.1 * alpha.cos() - 0.06)).abs() < 1e-15 && (q.v_p - q.v_l).abs() < 1e-16);
    }

    /// A CoG target beyond reach names x_T and the reachable interval:
    /// with x_P = 0, [(0.00674 − 0.0622)/0.902, (0.00674 + 0.0622)/0.902]
    /// = [−0.061486, 0.076430] m; x_T = −0.055 m is within it but needs
    /// sin α = (0.00674 + 0.902·0.055)/0.0622 = 0.906, α = 65° > 60°: α is
    /// named.
    #[test]
    fn unreachable_cog_names_x_t() {
        let model = ParallelogramModel::preset();
        let t = FootTarget { x_p: 0.0, y_p: 0.0, v_z: 0.1 };
        let e = place_cog(&model, t, 0.1).unwrap_err();
        let ParallelogramError::Unreachable { quantity: Quantity::XT, value, reachable } = e else { panic!("{e}") };
        assert_eq!(value, 0.1);
        assert!((reachable[0] + 0.061486).abs() < 1e-6 && (reachable[1] - 0.076430).abs() < 1e-6);
        let e = place_cog(&model, t, -0.055).unwrap_err();
        assert!(matches!(e, ParallelogramError::Limit { quantity: Quantity::Alpha, .. }), "{e}");
    }
}
