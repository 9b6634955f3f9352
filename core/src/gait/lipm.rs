//! `lipm`: the 3D linear inverted pendulum with constant CoM height,
//! solved in closed form per support phase (Şanlıtürk & Kocabaş 2024 eqs 12–14; Kajita et
//! al. 2001, "The 3D linear inverted pendulum mode").
//!
//! The ZMP follows the reference of [`super::reference`] on the given
//! footsteps (held on the stance sole's centre in single support, moved
//! linearly between centres in double support, held then moved at the
//! start, moved then held at the end). On each piece i of duration T with
//! ZMP `a + kτ`, the motion with end positions X_i and X_{i+1} is the
//! two-point closed form
//!
//! `x(τ) = a + kτ + (X_i − a) cosh ωτ + β sinh ωτ`,
//! `β = (X_{i+1} − a − kT − (X_i − a) cosh ωT) / sinh ωT`,
//!
//! so its boundary velocities are
//! `v_start = k + ω (X_{i+1} − a − kT − (X_i − a) C) / S` and
//! `v_end = k + ω (C (X_{i+1} − a − kT) − (X_i − a)) / S` (C = cosh ωT,
//! S = sinh ωT).
//!
//! **Boundary conditions**: the CoM is at rest at the first and at the
//! last sample, and its velocity is continuous at every piece boundary.
//! With P pieces that is P + 1 linear equations in the P + 1 boundary
//! positions — a tridiagonal, strictly diagonally dominant system
//! (coth > csch), solved by the Thomas algorithm in O(P). Solving the whole
//! walk as one boundary-value problem, rather than propagating the unstable
//! pendulum forward, keeps every sample exact to round-off however long the
//! walk. The footsteps are not moved; the start position comes out of the
//! solution (a few millimetres from the ZMP when the initial hold is long
//! enough; the diagnostics report the CoM's initial offset).
//!
//! **Relation to Kajita's walking primitives**: in steady walking the
//! solution converges (as e^{−ωt} from the ends) to the periodic walking
//! primitive — for the sagittal axis the periodic cycle, for the lateral
//! axis the antiperiodic one — which with no double support is Kajita's
//! `x̄ = s/2, v̄ = (C + 1)/(T_c S) x̄` and `ȳ = s_y/2,
//! v̄_y = (C − 1)/(T_c S) ȳ` ([`primitive`]; both are tested).

use super::pendulum::{Segment, evaluate};
use super::reference::Ramp;

/// The boundary state (x_b, v_b) of a walking primitive relative to the
/// stance centre at the start of single support: a cycle of `t_ss` single
/// support (ZMP at 0) and a `t_ds` ramp to `d`, periodic (the next cycle
/// starts the same relative to the next foot) or antiperiodic (mirrored,
/// as the lateral motion when the feet alternate sides).
pub fn primitive(omega: f64, t_ss: f64, t_ds: f64, d: f64, antiperiodic: bool) -> (f64, f64) {
    let cycle = |x: f64, v: f64, d: f64| {
        let s = evaluate(omega, 0.0, 0.0, x, v, t_ss);
        let e = evaluate(omega, 0.0, d / t_ds, s.x, s.v, t_ds);
        (e.x, e.v)
    };
    // End state = M s_b + g d; periodic: (M − I) s_b = ((1, 0) − g) d,
    // antiperiodic: (M + I) s_b = ((1, 0) − g) d.
    let (m00, m10) = cycle(1.0, 0.0, 0.0);
    let (m01, m11) = cycle(0.0, 1.0, 0.0);
    let (g0, g1) = cycle(0.0, 0.0, 1.0);
    let sign = if antiperiodic { 1.0 } else { -1.0 };
    let (a, b, c, e) = (m00 + sign, m01, m10, m11 + sign);
    let (r0, r1) = ((1.0 - g0) * d, -g1 * d);
    let det = a * e - b * c;
    ((r0 * e - b * r1) / det, (a * r1 - c * r0) / det)
}

/// Runs the generator on the reference ZMP `ramps` (as
/// [`super::reference::reference_ramps`] makes them, covering every
/// sample; the last ramp ends at the last sample).
pub fn lipm(ramps: &[Ramp], dt: f64, omega: f64) -> Vec<Segment> {
    let p = ramps.len();
    let last = p.saturating_sub(1);
    // Piece durations: the last piece ends at the last sample, one sample
    // before its `end`.
    let duration = |i: usize| (ramps[i].end - ramps[i].start - usize::from(i == last)) as f64 * dt;
    let mut segments: Vec<Segment> = ramps
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let t = duration(i);
            let rate = if t > 0.0 { [0, 1].map(|a| (r.to[a] - r.from[a]) / t) } else { [0.0; 2] };
            Segment { start: r.start, end: r.end, zmp: r.from, zmp_rate: rate, com: [0.0; 2], com_velocity: [0.0; 2] }
        })
        .collect();
    if p == 0 {
        return segments;
    }
    let geometry: Vec<(f64, f64, f64)> = (0..p)
        .map(|i| {
            let t = duration(i).max(dt);
            ((omega * t).cosh(), (omega * t).sinh(), t)
        })
        .collect();
    for axis in 0..2 {
        // Equation j (j = 0..=P) in the boundary positions X_{j−1}, X_j,
        // X_{j+1}: v_end(j − 1) − v_start(j) = 0, with v_end(−1) = 0 and
        // v_start(P) = 0. Written as lower·X_{j−1} + diag·X_j + upper·X_{j+1} = rhs.
        let n = p + 1;
        let (mut lower, mut diag, mut upper, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            if j > 0 {
                // + v_end(j − 1) = k + ω (C (X_j − a − kT) − (X_{j−1} − a)) / S
                let (s, (c, sh, t)) = (&segments[j - 1], geometry[j - 1]);
                let (a, k) = (s.zmp[axis], s.zmp_rate[axis]);
                lower[j] += -omega / sh;
                diag[j] += omega * c / sh;
                rhs[j] -= k + omega * (c * (-a - k * t) + a) / sh;
            }
            if j < p {
                // − v_start(j) = −k − ω (X_{j+1} − a − kT − (X_j − a) C) / S
                let (s, (c, sh, t)) = (&segments[j], geometry[j]);
                let (a, k) = (s.zmp[axis], s.zmp_rate[axis]);
                upper[j] += -omega / sh;
                diag[j] += omega * c / sh;
                rhs[j] += k + omega * (-a - k * t + a * c) / sh;
            }
        }
        let x = thomas(&lower, &diag, &upper, &rhs);
        for (i, seg) in segments.iter_mut().enumerate() {
            let (c, sh, t) = geometry[i];
            let (a, k) = (seg.zmp[axis], seg.zmp_rate[axis]);
            seg.com[axis] = x[i];
            seg.com_velocity[axis] = k + omega * (x[i + 1] - a - k * t - (x[i] - a) * c) / sh;
        }
    }
    segments
}

/// Solves a tridiagonal system (Thomas algorithm; the system here is
/// strictly diagonally dominant, so no pivoting is needed).
fn thomas(lower: &[f64], diag: &[f64], upper: &[f64], rhs: &[f64]) -> Vec<f64> {
    let n = diag.len();
    let (mut c, mut d) = (vec![0.0; n], vec![0.0; n]);
    for i in 0..n {
        let m = diag[i] - if i > 0 { lower[i] * c[i - 1] } else { 0.0 };
        c[i] = upper[i] / m;
        d[i] = (rhs[i] - if i > 0 { lower[i] * d[i - 1] } else { 0.0 }) / m;
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        x[i] = d[i] - if i + 1 < n { c[i] * x[i + 1] } else { 0.0 };
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With (almost) no double support the primitive is Kajita's:
    /// x_b = −s/2 with v̄ = (C + 1)/(T_c S)·s/2, and laterally y_b = s_y/2
    /// with −v̄_y = −(C − 1)/(T_c S)·s_y/2. A 1 µs ramp perturbs the result
    /// by O(1e-6) relative.
    #[test]
    fn primitive_without_double_support_is_kajitas() {
        let (z, g, t): (f64, f64, f64) = (0.8, 9.80665, 0.8);
        let omega = (g / z).sqrt();
        let tc = 1.0 / omega;
        let (c, s) = ((t / tc).cosh(), (t / tc).sinh());
        let (xb, vb) = primitive(omega, t, 1e-6, 0.3, false);
        assert!((xb + 0.15).abs() < 1e-5, "{xb}");
        assert!((vb - (c + 1.0) / (tc * s) * 0.15).abs() < 1e-5, "{vb}");
        let (yb, wb) = primitive(omega, t, 1e-6, 0.2, true);
        assert!((yb - 0.1).abs() < 1e-5, "{yb}");
        assert!((wb + (c - 1.0) / (tc * s) * 0.1).abs() < 1e-5, "{wb}");
    }

    #[test]
    fn thomas_solves_a_small_system() {
        // [[4, 1, 0], [1, 4, 1], [0, 1, 4]] x = [5, 6, 5] → x = (1, 1, 1).
        let x = thomas(&[0.0, 1.0, 1.0], &[4.0, 4.0, 4.0], &[1.0, 1.0, 0.0], &[5.0, 6.0, 5.0]);
        assert!(x.iter().all(|v| (v - 1.0).abs() < 1e-15), "{x:?}");
    }
}
