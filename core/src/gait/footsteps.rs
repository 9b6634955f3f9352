//! Footsteps: where each foot lands and when, from walk parameters or
//! given explicitly, and their validation.
//!
//! A footstep plan is the two initial foot placements, a list of steps
//! (which foot swings, where its sole lands, lift-off and touch-down
//! times) and the end time. Placements are on flat ground (z = 0): the
//! sole frame's origin (x, y) \[m, world\] and its yaw \[rad\].
//!
//! From walk parameters (n steps of length L, width w, turn θ per step):
//! the feet start side by side at (0, ±w/2), heading 0. Step k (0-based)
//! turns the heading to ψ_{k+1} = ψ_k + θ and advances the path centre by
//! L along it; the swing foot lands at the centre offset by w/2 to its
//! side (left +, right − along the heading's normal). The last step is a
//! closing step: it lands beside the other foot (no advance, no turn), so
//! the walk ends with the feet side by side, (n − 1)·L ahead. Timing:
//! initial double support T_i, then per step single support T_ss and, but
//! after the last step, double support T_ds; final double support T_f.

use crate::model::Side;
use nalgebra::{Isometry3, Point2, Translation3, UnitQuaternion, Vector2};

/// Most steps in one plan.
pub const MAX_STEPS: usize = 1000;

/// A sole placement on flat ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootPlacement {
    /// Sole frame origin x \[m, world\].
    pub x: f64,
    /// Sole frame origin y \[m, world\].
    pub y: f64,
    /// Yaw about world z \[rad\].
    pub yaw: f64,
}

impl FootPlacement {
    /// The sole frame as a 3D transform (on the ground, level).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(self.x, self.y, 0.0),
            UnitQuaternion::from_euler_angles(0.0, 0.0, self.yaw),
        )
    }

    /// A point given in the sole frame's x–y plane, in world x–y.
    pub fn transform_point(&self, local: &Point2<f64>) -> Point2<f64> {
        let (s, c) = self.yaw.sin_cos();
        Point2::new(self.x + c * local.x - s * local.y, self.y + s * local.x + c * local.y)
    }

    /// The origin as a point.
    pub fn position(&self) -> Point2<f64> {
        Point2::new(self.x, self.y)
    }
}

/// One step: a foot lifts off, swings, and lands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The swinging foot.
    pub swing: Side,
    /// Where its sole lands.
    pub target: FootPlacement,
    /// Lift-off time \[s\].
    pub liftoff: f64,
    /// Touch-down time \[s\].
    pub touchdown: f64,
}

/// Initial feet, steps and end time.
#[derive(Debug, Clone, PartialEq)]
pub struct FootstepPlan {
    /// Initial left sole placement.
    pub initial_left: FootPlacement,
    /// Initial right sole placement.
    pub initial_right: FootPlacement,
    /// The steps, in time order.
    pub steps: Vec<Step>,
    /// End of the plan \[s\] (after the final double support).
    pub end: f64,
}

impl FootstepPlan {
    /// The initial placement of `side`.
    pub fn initial(&self, side: Side) -> FootPlacement {
        match side {
            Side::Left => self.initial_left,
            Side::Right => self.initial_right,
        }
    }

    /// Checks times and numbers; each problem as (step index or `None` for
    /// the plan, field, message).
    pub fn check(&self) -> Vec<(Option<usize>, &'static str, String)> {
        let mut problems = Vec::new();
        for (side, p) in [("initial_left", self.initial_left), ("initial_right", self.initial_right)] {
            if ![p.x, p.y, p.yaw].iter().all(|v| v.is_finite()) {
                problems.push((None, side, format!("{side} placement must be finite")));
            }
        }
        if self.steps.len() > MAX_STEPS {
            problems.push((None, "steps", format!("{} steps; at most {MAX_STEPS} are allowed", self.steps.len())));
            return problems;
        }
        let mut previous_touchdown = 0.0;
        for (i, s) in self.steps.iter().enumerate() {
            if ![s.target.x, s.target.y, s.target.yaw].iter().all(|v| v.is_finite()) {
                problems.push((Some(i), "target", format!("step {i}: target placement must be finite")));
            }
            if !s.liftoff.is_finite() || !s.touchdown.is_finite() {
                problems.push((Some(i), "liftoff_s", format!("step {i}: times must be finite")));
                continue;
            }
            if s.liftoff <= previous_touchdown {
                let what = if i == 0 {
                    "the start (initial double support must be > 0)".to_string()
                } else {
                    format!("step {}'s touch-down at {previous_touchdown} s (double support must be > 0)", i - 1)
                };
                problems.push((
                    Some(i),
                    "liftoff_s",
                    format!("step {i}: lift-off at {} s is not after {what}", s.liftoff),
                ));
            }
            if s.touchdown <= s.liftoff {
                problems.push((
                    Some(i),
                    "touchdown_s",
                    format!("step {i}: touch-down at {} s is not after lift-off at {} s", s.touchdown, s.liftoff),
                ));
            }
            previous_touchdown = s.touchdown;
        }
        if !self.end.is_finite() || self.end <= previous_touchdown {
            problems.push((
                None,
                "end_s",
                format!("the end at {} s is not after the last touch-down at {previous_touchdown} s", self.end),
            ));
        }
        problems
    }
}

/// A straight or turning walk described by a few numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkParameters {
    /// Number of steps (≥ 1; the last one closes the feet).
    pub steps: usize,
    /// Distance between successive footprints along the path \[m\].
    pub step_length: f64,
    /// Lateral distance between the feet \[m\], > 0.
    pub step_width: f64,
    /// Heading change per step \[rad\].
    pub turn: f64,
    /// Single-support duration \[s\], > 0.
    pub single_support: f64,
    /// Double-support duration between steps \[s\], > 0.
    pub double_support: f64,
    /// The foot that swings first.
    pub first_swing: Side,
    /// Double support before the first step \[s\], > 0.
    pub initial_double_support: f64,
    /// Double support after the last step \[s\], > 0.
    pub final_double_support: f64,
}

impl WalkParameters {
    /// A straight walk of `steps` steps of `length` \[m\] with the feet
    /// `width` \[m\] apart, with the timing the examples use where the
    /// papers give none: 0.8 s single and 0.2 s double support (Zhu & Thomas 2023's
    /// 1 s per step), 1 s of double support at both ends, right foot first
    ///.
    pub fn straight(steps: usize, length: f64, width: f64) -> WalkParameters {
        WalkParameters {
            steps,
            step_length: length,
            step_width: width,
            turn: 0.0,
            single_support: 0.8,
            double_support: 0.2,
            first_swing: Side::Right,
            initial_double_support: 1.0,
            final_double_support: 1.0,
        }
    }

    /// Checks the parameters; each problem as (field, message).
    pub fn check(&self) -> Vec<(&'static str, String)> {
        let mut problems = Vec::new();
        if self.steps == 0 || self.steps > MAX_STEPS {
            problems.push(("steps", format!("{} steps; give 1 to {MAX_STEPS}", self.steps)));
        }
        let positive = [
            ("step_width_m", self.step_width),
            ("single_support_s", self.single_support),
            ("double_support_s", self.double_support),
            ("initial_double_support_s", self.initial_double_support),
            ("final_double_support_s", self.final_double_support),
        ];
        for (field, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                problems.push((field, format!("{field} = {v} must be a finite number > 0")));
            }
        }
        for (field, v) in [("step_length_m", self.step_length), ("turn_rad", self.turn)] {
            if !v.is_finite() {
                problems.push((field, format!("{field} must be finite")));
            }
        }
        if self.turn.abs() > std::f64::consts::FRAC_PI_2 {
            problems.push(("turn_rad", format!("turn per step {} rad exceeds ±π/2", self.turn)));
        }
        problems
    }

    /// The footstep plan these parameters describe (see the module doc).
    pub fn plan(&self) -> FootstepPlan {
        let half = self.step_width / 2.0;
        let place = |centre: Vector2<f64>, heading: f64, side: Side| {
            let normal = Vector2::new(-heading.sin(), heading.cos());
            let offset = match side {
                Side::Left => half,
                Side::Right => -half,
            };
            let p = centre + normal * offset;
            FootPlacement { x: p.x, y: p.y, yaw: heading }
        };
        let mut centre = Vector2::zeros();
        let mut heading = 0.0;
        let mut swing = self.first_swing;
        let mut t = self.initial_double_support;
        let mut steps = Vec::with_capacity(self.steps);
        for k in 0..self.steps {
            let closing = k + 1 == self.steps;
            if !closing {
                heading += self.turn;
                centre += Vector2::new(heading.cos(), heading.sin()) * self.step_length;
            }
            let liftoff = t;
            let touchdown = liftoff + self.single_support;
            steps.push(Step { swing, target: place(centre, heading, swing), liftoff, touchdown });
            t = touchdown + self.double_support;
            swing = swing.other();
        }
        let end = steps.last().map_or(self.initial_double_support, |s| s.touchdown) + self.final_double_support;
        FootstepPlan {
            initial_left: place(Vector2::zeros(), 0.0, Side::Left),
            initial_right: place(Vector2::zeros(), 0.0, Side::Right),
            steps,
            end,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn walk(steps: usize, turn: f64) -> WalkParameters {
        WalkParameters {
            steps,
            step_length: 0.3,
            step_width: 0.065,
            turn,
            single_support: 0.8,
            double_support: 0.2,
            first_swing: Side::Right,
            initial_double_support: 1.0,
            final_double_support: 1.0,
        }
    }

    #[test]
    fn a_straight_walk_advances_one_step_length_per_footprint_and_closes() {
        let plan = walk(6, 0.0).plan();
        assert_eq!(plan.steps.len(), 6);
        let xs: Vec<f64> = plan.steps.iter().map(|s| s.target.x).collect();
        for (k, x) in xs.iter().enumerate() {
            let expected = 0.3 * ((k + 1).min(5)) as f64;
            assert!((x - expected).abs() < 1e-12, "step {k}: {x}");
        }
        assert_eq!(plan.steps[0].swing, Side::Right);
        assert_eq!(plan.steps[1].swing, Side::Left);
        assert!((plan.steps[0].target.y + 0.0325).abs() < 1e-15);
        // 1 + 6·0.8 + 5·0.2 + 1 = 7.8 s.
        assert!((plan.end - 7.8).abs() < 1e-12);
        assert!(plan.check().is_empty());
    }

    #[test]
    fn a_turning_walk_keeps_the_step_width_across_the_heading() {
        let plan = walk(5, 0.2).plan();
        let (a, b) = (plan.steps[2].target, plan.steps[3].target);
        assert!((a.yaw - 0.6).abs() < 1e-12 && (b.yaw - 0.8).abs() < 1e-12);
        let last = plan.steps[4].target;
        let prev = plan.steps[3].target;
        // The closing step lands beside the previous one, w apart, same heading.
        assert!(((last.position() - prev.position()).norm() - 0.065).abs() < 1e-12);
        assert_eq!(last.yaw, prev.yaw);
    }

    #[test]
    fn bad_times_are_found_per_step() {
        let mut plan = walk(3, 0.0).plan();
        plan.steps[1].liftoff = plan.steps[0].touchdown; // zero double support
        plan.steps[2].touchdown = plan.steps[2].liftoff - 0.1;
        plan.end = 0.5;
        let fields: Vec<_> = plan.check().into_iter().map(|(i, f, _)| (i, f)).collect();
        assert!(fields.contains(&(Some(1), "liftoff_s")), "{fields:?}");
        assert!(fields.contains(&(Some(2), "touchdown_s")), "{fields:?}");
        assert!(fields.contains(&(None, "end_s")), "{fields:?}");
        let mut w = walk(0, 0.0);
        w.single_support = 0.0;
        let fields: Vec<_> = w.check().into_iter().map(|(f, _)| f).collect();
        assert_eq!(fields, vec!["steps", "single_support_s"]);
    }
}
