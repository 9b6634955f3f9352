//! `capture_point`: the "traditional" capture-point generator (Englsberger
//! et al. 2011, "Bipedal walking control based on Capture Point dynamics";
//! Zhu & Thomas 2023 compares against it).
//!
//! The ZMP is constant per step: at the midpoint of the initial sole
//! centres during the initial double support; on the stance sole's centre
//! from each lift-off until the next lift-off (its single support and the
//! double support after it, while that foot is still down); at the midpoint
//! of the final sole centres during the final double support.
//!
//! The capture point ξ is planned **backwards** from the end, where it
//! rests on the final ZMP: over a piece of duration T with constant ZMP p,
//! `ξ_start = p + (ξ_end − p) e^{−ωT}` (the solution of ξ̇ = ω(ξ − p)).
//! The CoM follows from `ẋ = −ω (x − ξ)` (Zhu & Thomas 2023 eq 41) starting at the
//! midpoint of the initial sole centres: its initial velocity is
//! ω(ξ(0) − x(0)), generally not zero — the traditional generator does not
//! start from rest (reported in the diagnostics). Because ẋ = −ω(x − ξ)
//! holds at the start, the LIPM closed form with that initial velocity is
//! the same motion, so the CoM is returned as [`Segment`]s; each piece's
//! initial velocity is re-derived from the planned ξ so that round-off,
//! which the LIPM's unstable mode amplifies by e^{ωt}, cannot accumulate.

use super::footsteps::FootstepPlan;
use super::pendulum::{Segment, SegmentChain};
use super::reference::{Soles, index, midpoint, placements_per_phase};
use super::timeline::{Support, Timeline};
use crate::model::Side;

/// Runs the generator on a checked `plan` sampled by `timeline`.
pub fn capture_point(plan: &FootstepPlan, timeline: &Timeline, soles: &Soles, omega: f64) -> Vec<Segment> {
    let placements = placements_per_phase(plan, timeline);
    let mid =
        |i: usize| midpoint(soles.centre(&placements[i][0], Side::Left), soles.centre(&placements[i][1], Side::Right));
    // Constant-ZMP pieces (start, end, zmp).
    let phases = &timeline.phases;
    let last = phases.len() - 1;
    let mut pieces = vec![(phases[0].start, phases[0].end, mid(0))];
    for (i, phase) in phases.iter().enumerate() {
        if let Support::Single(side) = phase.support {
            let end = if i + 1 == last { phase.end } else { phases[i + 1].end };
            pieces.push((phase.start, end, soles.centre(&placements[i][index(side)], side)));
        }
    }
    if last > 0 {
        pieces.push((phases[last].start, phases[last].end, mid(last)));
    }
    // Backwards: ξ at the start of each piece.
    let dt = timeline.dt;
    let mut xi_start = vec![[0.0; 2]; pieces.len()];
    let mut xi = pieces[pieces.len() - 1].2;
    for (j, &(start, end, p)) in pieces.iter().enumerate().rev() {
        let decay = (-omega * (end - start) as f64 * dt).exp();
        xi = [0, 1].map(|a| p[a] + (xi[a] - p[a]) * decay);
        xi_start[j] = xi;
    }
    let mut chain = SegmentChain::new(omega, dt, mid(0), [0.0; 2]);
    for (&(start, end, p), xi) in pieces.iter().zip(&xi_start) {
        // ẋ = −ω(x − ξ) at every piece start: the same motion as the
        // propagated LIPM state, without the round-off the unstable mode
        // would amplify over a long plan.
        let (x, _) = chain.state();
        chain.set_velocity([0, 1].map(|a| omega * (xi[a] - x[a])));
        chain.push(start, end, p, [0.0; 2]);
    }
    chain.segments
}
