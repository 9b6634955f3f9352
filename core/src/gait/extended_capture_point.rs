//! `extended_capture_point`: Zhu & Thomas 2023's extended capture-point generator
//! (Zhu & Thomas 2023, §5, eqs 37–48).
//!
//! The walk is a chain of transfers of the ZMP and the capture point from
//! one point to the next: the midpoint of the initial sole centres → the
//! first stance centre → each following stance centre → the midpoint of
//! the final sole centres. In each transfer from P0 to P2 the ZMP
//! (eq 43) ramps from P0 to P1 over T1, holds P1 over T2 and ramps from P1
//! to P2 over T3, with P1 chosen so that the capture point, which starts
//! the transfer on P0, ends it exactly on P2 (eq 47 → eq 48). The capture
//! point and the ZMP therefore coincide at the start and end of every
//! transfer.
//!
//! Mapping onto the support timeline: a transfer from a stance centre
//! spans that foot's single support and the double support after it;
//! T1 + T2 is the single support (P1 must be reached while only the stance
//! foot is down) and T3 the double support (the ZMP moves to the next foot
//! while both are down). T1 defaults to the double-support duration (Fig.
//! 14 draws T1 ≈ T3), capped at half the single support. The first
//! transfer fills the initial double support with T1 = T3 = a quarter of
//! it. The last transfer ends halfway through the final double support;
//! for the rest of it the ZMP holds the final midpoint, where the capture
//! point already is, so the CoM settles (it only converges to ξ
//! exponentially, and would otherwise still be moving at the end).
//!
//! **Readings verified** (tests): eq 43 uses phase-local time (t − t0,
//! t − t2); with global time the ZMP jumps between phases and the capture
//! point misses P2. Eq 46 is the solution of ξ̇ = ω(ξ − p) for that ZMP
//! with local time. Eq 48 as printed, with ζ0 = P0, gives the same P1 as
//! solving eq 47 (ξ(end) = P2) directly. The CoM comes from eq 45 (the LIPM
//! closed form, [`super::pendulum`]) starting at rest on P0, which is the
//! same motion as integrating eq 41 (ẋ = −ω(x − ξ)) because the start
//! satisfies it.
//!
//! **Height** (§5: "the CoM height only decreased from its initial
//! position to a constant value"): optionally the CoM starts at a given
//! height and moves to the walking height z_c during the initial double
//! support along the C2 quintic blend; the horizontal dynamics keep
//! ω = √(g/z_c) (eq 39: the vertical force F_az realises ż, z̈ and the
//! extended ZMP's height absorbs it), so the ground ZMP implied by the
//! motion departs from the reference while the height changes — the plan's
//! diagnostics show by how much.

use super::footsteps::FootstepPlan;
use super::pendulum::{Segment, SegmentChain, capture_point};
use super::reference::{Soles, index, midpoint, placements_per_phase};
use super::timeline::{Support, Timeline};
use crate::model::Side;

/// Settings of the extended capture-point generator.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EcpParams {
    /// T1 \[s\]: the ramp from P0 to P1 at the start of each single
    /// support; default the double-support duration (capped at half the
    /// single support).
    pub ramp_in: Option<f64>,
}

/// One transfer: the ZMP from P0 via P1 to P2 over sample ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transfer {
    /// First sample of T1, T2, T3 and one past the last of T3.
    pub bounds: [usize; 4],
    /// Start point P0 \[m\].
    pub p0: [f64; 2],
    /// The solved intermediate ZMP P1 \[m\] (eq 48).
    pub p1: [f64; 2],
    /// End point P2 \[m\].
    pub p2: [f64; 2],
}

/// The generator's output.
#[derive(Debug, Clone, PartialEq)]
pub struct EcpPattern {
    /// The transfers, in time order.
    pub transfers: Vec<Transfer>,
    /// Closed-form CoM segments covering every sample (three per transfer).
    pub segments: Vec<Segment>,
}

/// Eq 48 as printed: P1 from ζ0, P0, P2 and the phase durations.
pub fn eq48_p1(omega: f64, zeta0: f64, p0: f64, p2: f64, t1: f64, t2: f64, t3: f64) -> f64 {
    let e123 = (omega * (t1 + t2 + t3)).exp();
    let e23 = (omega * (t2 + t3)).exp();
    let e3 = (omega * t3).exp();
    let den = t1 * e3 + t3 * e23 - t3 * e123 - t1;
    -(zeta0 * omega * t1 * t3 * e123 + p0 * t3 * (e123 - e23 - omega * t1 * e123)) / den - p2 * t1 * (1.0 - e3) / den
}

/// The capture point at the end of a transfer with intermediate ZMP `p1`
/// (eqs 43 and 46 with phase-local time).
fn end_capture_point(omega: f64, xi0: f64, p0: f64, p1: f64, p2: f64, t: [f64; 3]) -> f64 {
    let xi = capture_point(omega, p0, (p1 - p0) / t[0], xi0, t[0]);
    let xi = capture_point(omega, p1, 0.0, xi, t[1]);
    capture_point(omega, p1, (p2 - p1) / t[2], xi, t[2])
}

/// Runs the generator on a checked `plan` sampled by `timeline`.
pub fn extended_capture_point(
    plan: &FootstepPlan,
    timeline: &Timeline,
    soles: &Soles,
    omega: f64,
    params: EcpParams,
) -> EcpPattern {
    let dt = timeline.dt;
    let placements = placements_per_phase(plan, timeline);
    let phases = &timeline.phases;
    let last = phases.len() - 1;
    let mid =
        |i: usize| midpoint(soles.centre(&placements[i][0], Side::Left), soles.centre(&placements[i][1], Side::Right));
    // Transfer windows: (T1 start, T2 start, T3 start, end) and P0, P2.
    let mut windows: Vec<([usize; 4], [f64; 2], [f64; 2])> = Vec::new();
    let first = &phases[0];
    let quarter = (first.len() / 4).max(1);
    let p_first = if last > 0 {
        match phases[1].support {
            Support::Single(side) => soles.centre(&placements[1][index(side)], side),
            Support::Double => mid(1),
        }
    } else {
        mid(0)
    };
    // The timeline guarantees at least four samples here.
    windows.push(([first.start, first.start + quarter, first.end - quarter, first.end], mid(0), p_first));
    let mut from = p_first;
    for i in (1..last).step_by(2) {
        let (ss, ds) = (&phases[i], &phases[i + 1]);
        let to = if i + 1 == last {
            mid(last)
        } else {
            match phases[i + 2].support {
                Support::Single(side) => soles.centre(&placements[i + 2][index(side)], side),
                Support::Double => mid(i + 2),
            }
        };
        // The last transfer uses the first half of the final double support;
        // the ZMP then rests on the final midpoint with the capture point.
        let end = if i + 1 == last { ds.start + ds.len() / 2 } else { ds.end };
        let t1_default = end - ss.end;
        let t1 = params.ramp_in.map_or(t1_default, |t| (t / dt).round() as usize).clamp(1, (ss.len() / 2).max(1));
        windows.push(([ss.start, ss.start + t1, ss.end, end], from, to));
        from = to;
    }

    let start = mid(0);
    let mut chain = SegmentChain::new(omega, dt, start, [0.0; 2]);
    let mut transfers = Vec::with_capacity(windows.len());
    for (bounds, p0, p2) in windows {
        let t = [0, 1, 2].map(|j| (bounds[j + 1] - bounds[j]) as f64 * dt);
        // The capture point of the CoM as propagated (equal to P0 up to
        // round-off): solving from it keeps round-off from accumulating
        // through the LIPM's unstable mode.
        let (x, v) = chain.state();
        let xi = [0, 1].map(|a| x[a] + v[a] / omega);
        let mut p1 = [0.0; 2];
        for a in 0..2 {
            // ξ_end is affine in P1: solve ξ_end(P1) = P2 from two evaluations.
            let e0 = end_capture_point(omega, xi[a], p0[a], 0.0, p2[a], t);
            let e1 = end_capture_point(omega, xi[a], p0[a], 1.0, p2[a], t);
            p1[a] = (p2[a] - e0) / (e1 - e0);
        }
        chain.push_ramp((bounds[0], bounds[1], bounds[1]), p0, p1);
        chain.push(bounds[1], bounds[2], p1, [0.0; 2]);
        chain.push_ramp((bounds[2], bounds[3], bounds[3]), p1, p2);
        transfers.push(Transfer { bounds, p0, p1, p2 });
    }
    // Rest: the ZMP holds the final point, where the capture point already
    // is, and the CoM converges to it (ẋ = −ω(x − ξ)) until the end.
    if let Some(t) = transfers.last()
        && t.bounds[3] < timeline.samples
    {
        chain.push(t.bounds[3], timeline.samples, t.p2, [0.0; 2]);
    }
    EcpPattern { transfers, segments: chain.segments }
}

/// The CoM height at sample `k` when it moves from `initial` to `walking`
/// over samples `[0, n)` along the quintic blend: (z, ż, z̈).
pub fn height(initial: f64, walking: f64, n: usize, dt: f64, k: usize) -> (f64, f64, f64) {
    if k >= n || n == 0 {
        return (walking, 0.0, 0.0);
    }
    let duration = n as f64 * dt;
    let tau = k as f64 / n as f64;
    let (s, ds, dds) = (
        super::swing::blend(tau),
        30.0 * tau * tau * (1.0 - tau) * (1.0 - tau),
        60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau),
    );
    let dz = walking - initial;
    (initial + dz * s, dz * ds / duration, dz * dds / (duration * duration))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq 48 as printed equals the direct solution of eq 47 (ξ(end) = P2),
    /// and the capture point of that P1 lands on P2 to 1e-9 m.
    #[test]
    fn eq48_matches_the_direct_solution_and_lands_on_p2() {
        let omega = (9.80665f64 / 0.8).sqrt();
        for (p0, p2, t) in [(0.0, 0.2, [0.2, 0.6, 0.2]), (0.1, -0.1, [0.05, 0.7, 0.25]), (0.3, 0.5, [0.3, 0.3, 0.3])] {
            let e0 = end_capture_point(omega, p0, p0, 0.0, p2, t);
            let e1 = end_capture_point(omega, p0, p0, 1.0, p2, t);
            let p1 = (p2 - e0) / (e1 - e0);
            let printed = eq48_p1(omega, p0, p0, p2, t[0], t[1], t[2]);
            assert!((p1 - printed).abs() < 1e-9 * (1.0 + p1.abs()), "{p1} vs eq 48 {printed}");
            assert!((end_capture_point(omega, p0, p0, p1, p2, t) - p2).abs() < 1e-9);
        }
    }

    /// The P1 of eq 48, fed to a numerical integration of ξ̇ = ω(ξ − p(t))
    /// with the three-phase ZMP of eq 43 (RK4, 1e-5 s steps: error ~1e-15
    /// per step, amplified at most e^{ωT} ≈ 100 over the transfer), brings
    /// the capture point from P0 to P2 within 1e-9 m.
    #[test]
    fn eq48_p1_lands_on_p2_under_numerical_integration() {
        let omega = (9.80665f64 / 0.8).sqrt();
        let (p0, p2, t) = (0.05, 0.25, [0.2, 0.6, 0.2]);
        let p1 = eq48_p1(omega, p0, p0, p2, t[0], t[1], t[2]);
        let zmp = |time: f64| {
            if time < t[0] {
                p0 + (p1 - p0) * time / t[0]
            } else if time < t[0] + t[1] {
                p1
            } else {
                p1 + (p2 - p1) * (time - t[0] - t[1]) / t[2]
            }
        };
        let f = |time: f64, xi: f64| omega * (xi - zmp(time));
        let (h, mut xi): (f64, f64) = (1e-5, p0);
        let steps = ((t[0] + t[1] + t[2]) / h).round() as usize;
        for i in 0..steps {
            let time = i as f64 * h;
            let k1 = f(time, xi);
            let k2 = f(time + h / 2.0, xi + h / 2.0 * k1);
            let k3 = f(time + h / 2.0, xi + h / 2.0 * k2);
            let k4 = f(time + h, xi + h * k3);
            xi += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        assert!((xi - p2).abs() < 1e-9, "ξ(end) = {xi}, P2 = {p2}");
    }

    /// With global time in eq 43 (k·t + p0 evaluated at t = t0 + τ) the
    /// ZMP is discontinuous at the start of the first ramp unless t0 = 0,
    /// and the capture point misses P2: the local-time reading is the one
    /// that works.
    #[test]
    fn global_time_in_eq43_misses_p2() {
        let omega = (9.80665f64 / 0.8).sqrt();
        let (p0, p2, t, t0) = (0.0, 0.2, [0.2, 0.6, 0.2], 2.0);
        let p1 = eq48_p1(omega, p0, p0, p2, t[0], t[1], t[2]);
        let k1 = (p1 - p0) / t[0];
        // Global time: the first ramp starts at k1·t0 + p0 instead of p0.
        let shifted = p0 + k1 * t0;
        let xi = capture_point(omega, shifted, k1, p0, t[0]);
        let xi = capture_point(omega, p1, 0.0, xi, t[1]);
        let k2 = (p2 - p1) / t[2];
        let xi = capture_point(omega, p1 + k2 * (t0 + t[0] + t[1]), k2, xi, t[2]);
        assert!((xi - p2).abs() > 0.01, "global time should miss P2, got {xi}");
    }

    #[test]
    fn height_blend_starts_and_ends_at_rest() {
        let (z0, z1, n, dt) = (0.9, 0.8, 200, 0.005);
        assert_eq!(height(z0, z1, n, dt, 0), (0.9, 0.0, 0.0));
        assert_eq!(height(z0, z1, n, dt, n), (0.8, 0.0, 0.0));
        let (z, v, _) = height(z0, z1, n, dt, n / 2);
        assert!((z - 0.85).abs() < 1e-12 && v < 0.0);
    }
}
