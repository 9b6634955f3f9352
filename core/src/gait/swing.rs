//! Foot trajectories: stance feet stay put; a swing foot travels from its
//! lift-off placement to its target along a C2 path.
//!
//! With τ = (k − k_lift) / (k_touch − k_lift) ∈ \[0, 1\]:
//! - horizontal position and yaw: `start + (target − start)·s(τ)` with the
//!   quintic `s = 10τ³ − 15τ⁴ + 6τ⁵` (s′ = s″ = 0 at both ends);
//! - height: `z = 64 h τ³ (1 − τ)³`, zero with zero velocity and
//!   acceleration at lift-off and touch-down, apex h at τ = ½ (Şanlıtürk & Kocabaş 2024:
//!   h = 0.075 m);
//! - yaw is interpolated along the shorter way round.
//!
//! So position, velocity and acceleration are continuous: the foot leaves
//! and meets the ground at rest.

use super::footsteps::{FootPlacement, FootstepPlan};
use super::timeline::{Support, Timeline};
use crate::model::Side;
use std::f64::consts::PI;

/// A foot's pose at one sample: sole origin \[m, world\] and yaw \[rad\];
/// the sole stays level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootPose {
    /// x \[m\].
    pub x: f64,
    /// y \[m\].
    pub y: f64,
    /// Height above the ground \[m\].
    pub z: f64,
    /// Yaw \[rad\].
    pub yaw: f64,
}

/// The quintic blend s(τ), zero first and second derivative at 0 and 1.
pub fn blend(tau: f64) -> f64 {
    tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau)
}

/// The swing height profile 64 h τ³(1 − τ)³.
pub fn lift(tau: f64, height: f64) -> f64 {
    let u = tau * (1.0 - tau);
    64.0 * height * u * u * u
}

/// Writes both feet's poses at every sample into `left` and `right`
/// (cleared first).
pub fn foot_trajectories(
    plan: &FootstepPlan,
    timeline: &Timeline,
    step_height: f64,
    left: &mut Vec<FootPose>,
    right: &mut Vec<FootPose>,
) {
    left.clear();
    right.clear();
    let mut current = [plan.initial(Side::Left), plan.initial(Side::Right)];
    let at_rest = |p: &FootPlacement| FootPose { x: p.x, y: p.y, z: 0.0, yaw: p.yaw };
    for phase in &timeline.phases {
        let swing = match (phase.support, phase.step) {
            (Support::Single(_), Some(k)) => Some(&plan.steps[k]),
            _ => None,
        };
        for k in phase.start..phase.end {
            for (i, side) in Side::BOTH.into_iter().enumerate() {
                let pose = match swing {
                    Some(step) if step.swing == side => {
                        let tau = (k - phase.start) as f64 / phase.len() as f64;
                        let (from, to) = (current[i], step.target);
                        let s = blend(tau);
                        let dyaw = wrap(to.yaw - from.yaw);
                        FootPose {
                            x: from.x + (to.x - from.x) * s,
                            y: from.y + (to.y - from.y) * s,
                            z: lift(tau, step_height),
                            yaw: from.yaw + dyaw * s,
                        }
                    }
                    _ => at_rest(&current[i]),
                };
                if i == 0 { left.push(pose) } else { right.push(pose) }
            }
        }
        if let Some(step) = swing {
            current[if step.swing == Side::Left { 0 } else { 1 }] = step.target;
        }
    }
}

/// An angle wrapped into (−π, π].
pub fn wrap(a: f64) -> f64 {
    let r = a.rem_euclid(2.0 * PI);
    if r > PI { r - 2.0 * PI } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Derivatives of the profiles by central differences (h = 1e-4, error
    /// O(h²) ≈ 1e-8 relative to the O(10) derivatives): zero at both ends.
    #[test]
    fn profiles_are_c2_with_the_apex_in_the_middle() {
        let h = 1e-4;
        let d1 = |f: &dyn Fn(f64) -> f64, t: f64| (f(t + h) - f(t - h)) / (2.0 * h);
        let d2 = |f: &dyn Fn(f64) -> f64, t: f64| (f(t + h) - 2.0 * f(t) + f(t - h)) / (h * h);
        // Extend the profiles as constants outside [0, 1], as the foot rests there.
        let s = |t: f64| blend(t.clamp(0.0, 1.0));
        let z = |t: f64| lift(t.clamp(0.0, 1.0), 0.075);
        for t in [0.0, 1.0] {
            assert!(d1(&s, t).abs() < 1e-6 && d2(&s, t).abs() < 1e-3, "s at {t}");
            assert!(d1(&z, t).abs() < 1e-6 && d2(&z, t).abs() < 1e-3, "z at {t}");
        }
        assert_eq!(blend(0.0), 0.0);
        assert_eq!(blend(1.0), 1.0);
        assert!((lift(0.5, 0.075) - 0.075).abs() < 1e-15);
        assert!((0..=100).all(|i| lift(i as f64 / 100.0, 0.075) <= 0.075 + 1e-15));
    }

    #[test]
    fn yaw_takes_the_short_way_round() {
        assert!((wrap(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert!((wrap(-0.1) + 0.1).abs() < 1e-15);
    }
}
