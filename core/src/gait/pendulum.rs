//! The linear inverted pendulum in closed form, with a ZMP that moves
//! linearly in time: the one solution every analytic generator is made of.
//!
//! Per horizontal axis, with ω = √(g / z_c):
//! `ẍ = ω² (x − p(τ))`, `p(τ) = p₀ + k τ` on τ ∈ \[0, T\]. The solution
//! from (x₀, v₀) is
//!
//! `x(τ) = p₀ + kτ + (x₀ − p₀) cosh ωτ + (v₀ − k) sinh(ωτ) / ω`,
//! `ẋ(τ) = k + (x₀ − p₀) ω sinh ωτ + (v₀ − k) cosh ωτ`,
//! `ẍ(τ) = ω² (x(τ) − p(τ))`,
//!
//! (Şanlıtürk & Kocabaş 2024 eqs 12–13 with a moving ZMP; Zhu & Thomas 2023 eq 45 is this with
//! phase-local time τ = t − t_phase). The capture point ξ = x + ẋ/ω obeys
//! `ξ̇ = ω (ξ − p)`, so `ξ(τ) = p₀ + kτ + k/ω + (ξ₀ − p₀ − k/ω) e^{ωτ}`
//! (Zhu & Thomas 2023 eq 46 with local time). The tests check both against a
//! numerical integration.
//!
//! A [`Segment`] is this solution for both axes over a range of samples;
//! clients can evaluate it at any time inside its range.

/// The closed-form motion of both axes over samples `[start, end)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// First sample.
    pub start: usize,
    /// One past the last sample.
    pub end: usize,
    /// ZMP at the segment start \[m\], x and y.
    pub zmp: [f64; 2],
    /// ZMP velocity \[m/s\], x and y.
    pub zmp_rate: [f64; 2],
    /// CoM position at the segment start \[m\].
    pub com: [f64; 2],
    /// CoM velocity at the segment start \[m/s\].
    pub com_velocity: [f64; 2],
}

/// Position, velocity and acceleration of one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisState {
    /// Position \[m\].
    pub x: f64,
    /// Velocity \[m/s\].
    pub v: f64,
    /// Acceleration \[m/s²\].
    pub a: f64,
}

/// The axis state after time `tau` \[s\] from (x0, v0) with ZMP p0 + k·τ.
pub fn evaluate(omega: f64, p0: f64, k: f64, x0: f64, v0: f64, tau: f64) -> AxisState {
    let (s, c) = ((omega * tau).sinh(), (omega * tau).cosh());
    let p = p0 + k * tau;
    let x = p + (x0 - p0) * c + (v0 - k) * s / omega;
    let v = k + (x0 - p0) * omega * s + (v0 - k) * c;
    AxisState { x, v, a: omega * omega * (x - p) }
}

/// The capture point after time `tau` from ξ0 with ZMP p0 + k·τ.
pub fn capture_point(omega: f64, p0: f64, k: f64, xi0: f64, tau: f64) -> f64 {
    p0 + k * tau + k / omega + (xi0 - p0 - k / omega) * (omega * tau).exp()
}

impl Segment {
    /// The state of `axis` (0 = x, 1 = y) at time `tau` after the start.
    pub fn at(&self, omega: f64, axis: usize, tau: f64) -> AxisState {
        evaluate(omega, self.zmp[axis], self.zmp_rate[axis], self.com[axis], self.com_velocity[axis], tau)
    }

    /// The ZMP of `axis` at time `tau` after the start.
    pub fn zmp_at(&self, axis: usize, tau: f64) -> f64 {
        self.zmp[axis] + self.zmp_rate[axis] * tau
    }

    /// The segment's duration \[s\] at sample period `dt`.
    pub fn duration(&self, dt: f64) -> f64 {
        (self.end - self.start) as f64 * dt
    }
}

/// Builds segments one after the other, carrying the CoM state across.
#[derive(Debug, Clone)]
pub struct SegmentChain {
    /// Pendulum constant ω \[1/s\].
    pub omega: f64,
    /// Sample period \[s\].
    pub dt: f64,
    /// The segments so far.
    pub segments: Vec<Segment>,
    com: [f64; 2],
    com_velocity: [f64; 2],
}

impl SegmentChain {
    /// A chain starting at CoM position `com` and velocity `com_velocity`.
    pub fn new(omega: f64, dt: f64, com: [f64; 2], com_velocity: [f64; 2]) -> SegmentChain {
        SegmentChain { omega, dt, segments: Vec::new(), com, com_velocity }
    }

    /// The CoM state (position, velocity) at the end of the chain.
    pub fn state(&self) -> ([f64; 2], [f64; 2]) {
        (self.com, self.com_velocity)
    }

    /// Replaces the CoM velocity at the end of the chain (capture-point
    /// generators re-anchor it on their planned capture point: the LIPM's
    /// unstable mode would otherwise amplify round-off by e^{ωt}).
    pub fn set_velocity(&mut self, com_velocity: [f64; 2]) {
        self.com_velocity = com_velocity;
    }

    /// The state `(x, v)` of `axis` after a segment of `samples` samples
    /// with ZMP `zmp + zmp_rate·τ`, starting from the chain's end state,
    /// without adding it.
    pub fn peek(&self, axis: usize, samples: usize, zmp: f64, zmp_rate: f64) -> (f64, f64) {
        let s = evaluate(self.omega, zmp, zmp_rate, self.com[axis], self.com_velocity[axis], samples as f64 * self.dt);
        (s.x, s.v)
    }

    /// Appends a segment over samples `[start, end)` whose ZMP goes
    /// linearly from `from` to `to`, reaching it at sample `reach` (`end`,
    /// or `end − 1` for a segment that ends at the plan's last sample).
    pub fn push_ramp(&mut self, (start, end, reach): (usize, usize, usize), from: [f64; 2], to: [f64; 2]) {
        let duration = (reach - start) as f64 * self.dt;
        let rate = [0, 1].map(|i| (to[i] - from[i]) / duration);
        self.push(start, end, from, rate);
    }

    /// Appends a segment with ZMP `zmp + zmp_rate·τ` over `[start, end)`.
    pub fn push(&mut self, start: usize, end: usize, zmp: [f64; 2], zmp_rate: [f64; 2]) {
        let seg = Segment { start, end, zmp, zmp_rate, com: self.com, com_velocity: self.com_velocity };
        let duration = seg.duration(self.dt);
        for axis in 0..2 {
            let s = seg.at(self.omega, axis, duration);
            self.com[axis] = s.x;
            self.com_velocity[axis] = s.v;
        }
        self.segments.push(seg);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// RK4 on ẍ = ω²(x − p0 − kτ) with 1e-5 s steps has error O(h⁴) far
    /// below 1e-9 m over a second; the closed form must agree to 1e-9.
    #[test]
    fn closed_form_matches_numerical_integration() {
        let (omega, p0, k, x0, v0, t) = ((9.80665f64 / 0.8).sqrt(), 0.05, 0.2, -0.03, 0.1, 1.0);
        let f = |tau: f64, x: f64, v: f64| (v, omega * omega * (x - p0 - k * tau));
        let (mut x, mut v, h): (f64, f64, f64) = (x0, v0, 1e-5);
        for i in 0..(t / h).round() as usize {
            let tau = i as f64 * h;
            let (k1x, k1v) = f(tau, x, v);
            let (k2x, k2v) = f(tau + h / 2.0, x + h / 2.0 * k1x, v + h / 2.0 * k1v);
            let (k3x, k3v) = f(tau + h / 2.0, x + h / 2.0 * k2x, v + h / 2.0 * k2v);
            let (k4x, k4v) = f(tau + h, x + h * k3x, v + h * k3v);
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        let closed = evaluate(omega, p0, k, x0, v0, t);
        assert!((closed.x - x).abs() < 1e-9 && (closed.v - v).abs() < 1e-9, "{closed:?} vs {x} {v}");
        // The capture point of the closed form obeys its own closed form.
        let xi = capture_point(omega, p0, k, x0 + v0 / omega, t);
        assert!((xi - (closed.x + closed.v / omega)).abs() < 1e-12);
    }
}
