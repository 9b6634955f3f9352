//! The stable configuration on a slope (Virgala et al. 2022 §6.1–6.2, eqs 55–78):
//! α, β, v_L, v_P such that the CoG's vertical projection falls on a
//! desired point of the support sole, by the paper's two-pass method or
//! by an exact solve.
//!
//! # The condition
//!
//! On a slope the CoG (x_c, y_c in g0) must sit ahead of the desired
//! ground point x_T by its height times the slope (eq 55,
//! `x_N = y_T tan φ`, in our sign `−y_T tan(slope)`), so that the vertical
//! through it meets the support sole's plane z = z_s at x_T:
//!
//! ```text
//! x_c − (y_c − z_s) tan(slope) = x_T             z_s = 0 (left sole), y_P (right sole)
//! ```
//!
//! With eq 54's `m x_c = k_0 + k_foot x_P − B l sin α` and eq 63's
//! `m y_c = C + D l cos α` this is, in the paper's φ = −slope and with
//! `A = tan φ`:
//!
//! ```text
//! B l sin α = E + A C + A D l cos α                                  (eq 71)
//! sin α − G cos α = H,   G = A D / B,   H = (E + A C) / (B l)         (eqs 72–75)
//! A = tan φ (66)   B (67)   C = c_0 + c_p v_P + c_z v_Z + k_foot y_P − m z_s (68)
//! D (69)           E = k_0 + k_foot x_P − m x_T (70)
//! ```
//!
//! C holds v_P, which depends on α: `v_P = n − v_Z + y_P + √(l² − (x_P + l sin α)²)`
//! (eq 64, read). Eq 75's real solutions are
//!
//! ```text
//! α = atan G + asin(H / √(1 + G²))          (the branch eq 78 gives; used)
//! α = atan G + π − asin(H / √(1 + G²))      (the other; |α| > π/2 unless G is large)
//! ```
//!
//! when |H| ≤ √(1 + G²), and none otherwise ([`solve_sin_minus_g_cos`]).
//!
//! # The two methods
//!
//! - **Two-pass** (§6.2): pass 1 solves eq 75 with v_P = 0 in C, then
//!   β, v_L, v_P by eqs 43, 45, 48; pass 2 solves it again with pass 1's
//!   v_P, then β, v_L, v_P. Two closed forms, no iteration. On flat
//!   ground A = 0 and both passes are eq 54: exact.
//! - **Exact**: the same condition with v_P(α) kept, solved for α by a
//!   bracketed Newton–bisection on the CoG of the full chain
//!   ([`mod@super::forward`]), residual `r(α) = (x_c − x_T) cos(slope) −
//!   (y_c − z_s) sin(slope)` (the horizontal offset of the CoG from the
//!   desired point, in gG). The bracket is the α interval on which α and
//!   β are both within the model's angle range
//!   (`sin α ∈ [sin β_min − x_P/l, sin β_max − x_P/l] ∩ [sin α_min, sin α_max]`).
//!   **Why it converges:** r is continuous there (sin, cos, asin of
//!   arguments inside their domains), so a sign change at the ends holds a
//!   root; every iteration keeps a sign-changing bracket and either takes
//!   the Newton step (analytic r′, below) when it falls inside the bracket
//!   and at least halves the previous step, or bisects. The bracket never
//!   grows, bisection alone would reach 4ε in about 55 steps, and near a
//!   simple root Newton converges quadratically: 1–4 iterations from the
//!   two-pass start (below). It stops when a step is below 4ε·(1 + |α|) rad,
//!   which moves the CoG by less than (B l/m)·2e-15 ≈ 1e-16 m.
//!   **Why the root is unique:**
//!   `r′ = −(l/m)[B cos α cos(slope) − sin(slope)(D sin α + c_p cos α tan β)]`,
//!   and since D + c_p ≤ B, r′ < 0 whenever
//!   `|tan(slope)| < cos²θ / sin θ` for |α|, |β| ≤ θ: for the preset's
//!   θ = 60° any slope below 16.1°. If the ends do not bracket a root, the
//!   geometric α interval (|sin β| ≤ 1, |α| < π/2) is searched too, so that
//!   a root outside the ranges is reported as the α or β it needs
//!   ([`ParallelogramError::Limit`]); with none there either, x_T is
//!   [`ParallelogramError::Unreachable`] with the projections the ranges
//!   allow.
//!
//! # The deviations, measured (the paper claims "±1 mm" after pass 1 and
//! "within ±0.1 mm" after pass 2)
//!
//! The deviation is `projection − x_T` along the support sole's plane
//! ([`Configuration::cog_deviation`]; times cos(slope) it is the horizontal
//! miss). Measured on the preset (test `two_pass_deviations_against_the_paper`)
//! at the standing base height ([`super::model::PRESET_BASE_HEIGHT_M`],
//! 0.09 m above the support sole) over slopes −8°…+8° in 1° steps, with
//! x_P ∈ {−40, −20, 0, 20, 40} mm and: the left foot standing, the right
//! one down or lifted 20 mm, x_T ∈ {−5, 0, 5} mm; the right foot standing,
//! the left one down or lifted 20 mm, x_T = x_P; both down with x_T = x_P/2
//! (45 poses per slope, v_P from 6 to 70 mm):
//!
//! | slope | pass 1 | pass 2 | exact |
//! | --- | --- | --- | --- |
//! | ±1° | 0.138 mm | 0.23 µm | |
//! | ±4° | 0.553 mm | 3.7 µm | |
//! | −8° | 1.112 mm | 15.0 µm | |
//! | +8° | 1.112 mm | 14.1 µm | |
//! | all | 1.112 mm | 15.0 µm | 2.1e-17 m |
//!
//! Pass 1's deviation is to first order the neglected term,
//! `c_p v_P tan(slope)/m` (c_p/m = 0.113 here; 70 mm of v_P at 8° gives
//! 1.11 mm): the paper's "±1 mm" is right for strokes of this size, and
//! grows with v_P — with where the actuator's zero is. Pass 2 leaves
//! 1.4 % of it (the change of v_P between the passes), 15 µm: well inside
//! the paper's "±0.1 mm". The exact solve takes 1–3 iterations from the
//! two-pass start on these poses (4 at most on the test model up to ±12°).
//!
//! Units: metres, radians; the slope is ours (> 0 uphill, the paper's −φ).

use super::error::{ParallelogramError, Quantity, check_slope, finite};
use super::forward::{Coordinates, Pose, ground_points, pose};
use super::inverse::{FootTarget, check_limits, geometry};
use super::model::ParallelogramModel;
use crate::model::Side;
use std::f64::consts::{FRAC_PI_2, PI};

/// Iterations the exact solve may take before it reports
/// [`ParallelogramError::NotConverged`]; bisection alone needs about 55.
pub const EXACT_MAX_ITERATIONS: u32 = 200;

/// How to solve for α on a slope.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// The paper's two closed-form passes (§6.2).
    TwoPass,
    /// The exact condition, by bracketed Newton–bisection.
    Exact,
}

/// What a configuration is solved for (§6.2's inputs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConfigurationInput {
    /// x_P: the right sole centre along the ground from the left one \[m\].
    pub x_p: f64,
    /// y_P: its height above the left sole's plane \[m\].
    pub y_p: f64,
    /// v_Z: the base height above the left sole's plane \[m\].
    pub v_z: f64,
    /// x_T: where the CoG's vertical projection should meet the support
    /// sole's plane, as a ground x from the left sole centre \[m\].
    pub x_t: f64,
    /// The slope in the walking direction \[rad\], > 0 uphill, |slope| < π/2
    /// (the paper's φ is −slope).
    pub slope: f64,
    /// The foot whose sole plane the projection is onto: `Left` is the
    /// paper's (g0's x axis); `Right` is the plane z = y_P, for a stance
    /// on the right foot with the left one lifted.
    pub support: Side,
}

impl ConfigurationInput {
    /// The IK's part of it.
    pub fn target(&self) -> FootTarget {
        FootTarget { x_p: self.x_p, y_p: self.y_p, v_z: self.v_z }
    }

    fn check(&self) -> Result<(), ParallelogramError> {
        self.target().check()?;
        finite(self.x_t, Quantity::XT)?;
        check_slope(self.slope)?;
        Ok(())
    }

    /// z_s, the support sole's plane in g0 \[m\].
    fn support_height(&self) -> f64 {
        match self.support {
            Side::Left => 0.0,
            Side::Right => self.y_p,
        }
    }
}

/// Eqs 66–70 and 73–74 for one pass, in the paper's sign (A = tan φ =
/// −tan(slope)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlopeCoefficients {
    /// A = tan φ (eq 66).
    pub a: f64,
    /// B \[kg\] (eq 67).
    pub b: f64,
    /// C \[kg·m\] (eq 68, minus m z_s for a right stance).
    pub c: f64,
    /// D \[kg\] (eq 69).
    pub d: f64,
    /// E \[kg·m\] (eq 70).
    pub e: f64,
    /// G = A D / B (eq 73).
    pub g: f64,
    /// H = (E + A C)/(B l) (eq 74).
    pub h: f64,
}

/// Eqs 66–74 for `input` with the right stroke taken as `v_p` \[m\].
pub fn slope_coefficients(model: &ParallelogramModel, input: &ConfigurationInput, v_p: f64) -> SlopeCoefficients {
    let s = model.sums();
    let l = model.params().dimensions.l;
    let a = -input.slope.tan();
    let c = s.c_0 + s.c_p * v_p + s.c_z * input.v_z + s.k_foot * input.y_p - s.total * input.support_height();
    let e = s.k_0 + s.k_foot * input.x_p - s.total * input.x_t;
    SlopeCoefficients { a, b: s.b, c, d: s.d, e, g: a * s.d / s.b, h: (e + a * c) / (s.b * l) }
}

/// The real solutions of `sin α − G cos α = H` (eq 75) \[rad\]:
/// `[atan G + asin(H/√(1+G²)), atan G + π − asin(H/√(1+G²))]`, the second
/// wrapped into (−π, π]; `None` when |H| > √(1 + G²). The first is the
/// branch eq 78 (read) evaluates to.
pub fn solve_sin_minus_g_cos(g: f64, h: f64) -> Option<[f64; 2]> {
    let r = 1.0f64.hypot(g);
    if !(-r..=r).contains(&h) {
        return None;
    }
    let gamma = g.atan();
    let s = (h / r).clamp(-1.0, 1.0).asin();
    let mut other = gamma + PI - s;
    if other > PI {
        other -= 2.0 * PI;
    }
    Some([gamma + s, other])
}

/// How a configuration was found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MethodDetail {
    /// The two-pass method.
    TwoPass {
        /// The configuration after pass 1 (v_P neglected), limits not
        /// checked.
        first_pass: Coordinates,
        /// The CoG deviation after pass 1 and after pass 2 \[m\] (the second
        /// is [`Configuration::cog_deviation`]).
        pass_deviations: [f64; 2],
    },
    /// The exact solve.
    Exact {
        /// Newton–bisection iterations.
        iterations: u32,
    },
}

/// A solved configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    /// α, β, v_L, v_P, within the model's ranges.
    pub coordinates: Coordinates,
    /// Every point in g0 and gG, and the CoG.
    pub pose: Pose,
    /// Where the CoG's vertical meets the support sole's plane, as a ground
    /// x \[m\] ([`Pose::cog_projection`]).
    pub cog_projection: f64,
    /// `cog_projection − x_T` \[m\].
    pub cog_deviation: f64,
    /// Method-specific results.
    pub detail: MethodDetail,
}

/// Solves the configuration for `input` by `method`: α from the CoG
/// condition, β, v_L, v_P by the IK, every limit checked, the pose and the
/// CoG's deviation. Allocates nothing.
pub fn configuration(
    model: &ParallelogramModel,
    input: &ConfigurationInput,
    method: Method,
) -> Result<Configuration, ParallelogramError> {
    input.check()?;
    let (q, detail) = match method {
        Method::TwoPass => {
            let [first, second] = two_pass(model, input)?;
            check_limits(model, &second)?;
            let d1 = pose(model, first, input.slope).cog_projection(input.support) - input.x_t;
            let d2 = pose(model, second, input.slope).cog_projection(input.support) - input.x_t;
            (second, MethodDetail::TwoPass { first_pass: first, pass_deviations: [d1, d2] })
        }
        Method::Exact => {
            let (q, iterations) = exact(model, input)?;
            check_limits(model, &q)?;
            (q, MethodDetail::Exact { iterations })
        }
    };
    let pose = pose(model, q, input.slope);
    let cog_projection = pose.cog_projection(input.support);
    Ok(Configuration { coordinates: q, pose, cog_projection, cog_deviation: cog_projection - input.x_t, detail })
}

/// One pass: eq 75 for the v_P given, the branch in (−π/2, π/2).
fn pass_alpha(model: &ParallelogramModel, input: &ConfigurationInput, v_p: f64) -> Result<f64, ParallelogramError> {
    let k = slope_coefficients(model, input, v_p);
    let branch = solve_sin_minus_g_cos(k.g, k.h).and_then(|[a1, a2]| {
        if a1.abs() < FRAC_PI_2 {
            Some(a1)
        } else if a2.abs() < FRAC_PI_2 {
            Some(a2)
        } else {
            None
        }
    });
    branch.ok_or_else(|| {
        // x_T = (E + m x_T + A C − B l H)/m with |H| ≤ √(1 + G²).
        let s = model.sums();
        let bl = k.b * model.params().dimensions.l * 1.0f64.hypot(k.g);
        let centre = (k.e + s.total * input.x_t + k.a * k.c) / s.total;
        let half = bl / s.total;
        ParallelogramError::Unreachable {
            quantity: Quantity::XT,
            value: input.x_t,
            reachable: [centre - half, centre + half],
        }
    })
}

/// The two passes (§6.2): [after pass 1, after pass 2], limits unchecked.
fn two_pass(model: &ParallelogramModel, input: &ConfigurationInput) -> Result<[Coordinates; 2], ParallelogramError> {
    let target = input.target();
    let first = geometry(model, target, pass_alpha(model, input, 0.0)?)?;
    let second = geometry(model, target, pass_alpha(model, input, first.v_p)?)?;
    Ok([first, second])
}

/// β, v_L, v_P for α with sin β clamped to \[−1, 1\] (inside a bracket it
/// is there up to rounding).
fn coordinates_at(model: &ParallelogramModel, target: FootTarget, alpha: f64) -> Coordinates {
    let d = model.params().dimensions;
    let (sa, ca) = alpha.sin_cos();
    let beta = ((target.x_p + d.l * sa) / d.l).clamp(-1.0, 1.0).asin();
    Coordinates { alpha, beta, v_l: d.l * ca + d.n - target.v_z, v_p: d.l * beta.cos() + d.n - target.v_z + target.y_p }
}

/// The exact condition's residual r(α) \[m\] (from the chain's CoG) and its
/// analytic derivative r′(α) \[m/rad\] (module doc).
fn residual(model: &ParallelogramModel, input: &ConfigurationInput, alpha: f64) -> (f64, f64) {
    let q = coordinates_at(model, input.target(), alpha);
    let cog = ground_points(model, q).cog;
    let (sp, cp) = input.slope.sin_cos();
    let r = (cog.x - input.x_t) * cp - (cog.z - input.support_height()) * sp;
    let s = model.sums();
    let l = model.params().dimensions.l;
    let (sa, ca) = alpha.sin_cos();
    let dx = -s.b * l * ca / s.total;
    let dz = (-s.d * l * sa - s.c_p * l * ca * q.beta.tan()) / s.total;
    (r, dx * cp - dz * sp)
}

/// The α interval `[asin(max(lo…)), asin(min(hi…))]` on which
/// `sin α ∈ [s_lo, s_hi]` and `sin β ∈ [t_lo, t_hi]`, or `None`.
fn alpha_interval(x_p: f64, l: f64, sin_alpha: [f64; 2], sin_beta: [f64; 2]) -> Option<[f64; 2]> {
    let lo = sin_alpha[0].max(sin_beta[0] - x_p / l);
    let hi = sin_alpha[1].min(sin_beta[1] - x_p / l);
    (lo <= hi).then(|| [lo.asin(), hi.asin()])
}

/// The exact solve (module doc): α and the iteration count.
fn exact(model: &ParallelogramModel, input: &ConfigurationInput) -> Result<(Coordinates, u32), ParallelogramError> {
    let p = model.params();
    let l = p.dimensions.l;
    let [a_min, a_max] = p.angle_range;
    let limits = [a_min.sin(), a_max.sin()];
    let Some([lo, hi]) = alpha_interval(input.x_p, l, limits, limits) else {
        return Err(ParallelogramError::Unreachable {
            quantity: Quantity::XP,
            value: input.x_p,
            reachable: [l * (limits[0] - limits[1]), l * (limits[1] - limits[0])],
        });
    };
    let f = |alpha: f64| residual(model, input, alpha);
    let start = two_pass(model, input).map(|[_, second]| second.alpha).unwrap_or(0.5 * (lo + hi));
    let (f_lo, f_hi) = (f(lo).0, f(hi).0);
    let alpha_and_iterations = if f_lo * f_hi <= 0.0 {
        newton_bisection(f, [lo, hi], [f_lo, f_hi], start)?
    } else {
        // No root with α and β in range: is there one outside?
        let Some([g_lo, g_hi]) = alpha_interval(input.x_p, l, [-1.0, 1.0], [-1.0, 1.0]) else {
            return Err(unreachable_cog(input, f_lo, f_hi));
        };
        let (fg_lo, fg_hi) = (f(g_lo).0, f(g_hi).0);
        if fg_lo * f_lo <= 0.0 {
            newton_bisection(f, [g_lo, lo], [fg_lo, f_lo], start)?
        } else if f_hi * fg_hi <= 0.0 {
            newton_bisection(f, [hi, g_hi], [f_hi, fg_hi], start)?
        } else {
            return Err(unreachable_cog(input, f_lo, f_hi));
        }
    };
    let (alpha, iterations) = alpha_and_iterations;
    Ok((coordinates_at(model, input.target(), alpha), iterations))
}

/// x_T unreachable: the projections at the bracket's ends, from r = d cos(slope).
fn unreachable_cog(input: &ConfigurationInput, f_lo: f64, f_hi: f64) -> ParallelogramError {
    let c = input.slope.cos();
    let (a, b) = (input.x_t + f_lo / c, input.x_t + f_hi / c);
    ParallelogramError::Unreachable { quantity: Quantity::XT, value: input.x_t, reachable: [a.min(b), a.max(b)] }
}

/// Safeguarded Newton (Numerical Recipes' rtsafe) on `f` returning (value,
/// derivative), in `bracket` whose end values `ends` differ in sign.
fn newton_bisection(
    f: impl Fn(f64) -> (f64, f64),
    bracket: [f64; 2],
    ends: [f64; 2],
    start: f64,
) -> Result<(f64, u32), ParallelogramError> {
    let [a, b] = bracket;
    if ends[0] == 0.0 {
        return Ok((a, 0));
    }
    if ends[1] == 0.0 {
        return Ok((b, 0));
    }
    let (mut neg, mut pos) = if ends[0] < 0.0 { (a, b) } else { (b, a) };
    let (lo, hi) = (a.min(b), a.max(b));
    let mut x = if start > lo && start < hi { start } else { 0.5 * (lo + hi) };
    let mut last_step = hi - lo;
    let mut step = last_step;
    let mut value = f64::NAN;
    for iteration in 1..=EXACT_MAX_ITERATIONS {
        let (fx, dfx) = f(x);
        value = fx;
        if fx == 0.0 {
            return Ok((x, iteration));
        }
        if fx < 0.0 {
            neg = x;
        } else {
            pos = x;
        }
        let (lo, hi) = (neg.min(pos), neg.max(pos));
        let tolerance = 4.0 * f64::EPSILON * (1.0 + x.abs());
        let usable = dfx.is_finite() && dfx != 0.0;
        let newton_step = fx / dfx;
        if usable && newton_step.abs() <= tolerance {
            // x is an end of the bracket now, so this last correction
            // (below 4ε) is taken as is.
            return Ok(((x - newton_step).clamp(lo, hi), iteration));
        }
        let newton = x - newton_step;
        let take_newton = usable && newton > lo && newton < hi && 2.0 * newton_step.abs() <= last_step.abs();
        last_step = step;
        let next = if take_newton { newton } else { 0.5 * (lo + hi) };
        step = next - x;
        if step.abs() <= tolerance || hi - lo <= tolerance {
            return Ok((next, iteration));
        }
        x = next;
    }
    Err(ParallelogramError::NotConverged { iterations: EXACT_MAX_ITERATIONS, residual: value })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parallelogram::model::PRESET_BASE_HEIGHT_M;
    use crate::parallelogram::test_model;
    use nalgebra::Complex;

    /// The base [`PRESET_BASE_HEIGHT_M`] above the support sole's plane.
    fn input(x_p: f64, y_p: f64, x_t: f64, slope_deg: f64, support: Side) -> ConfigurationInput {
        let base = PRESET_BASE_HEIGHT_M;
        let v_z = if support == Side::Right { base + y_p } else { base };
        ConfigurationInput { x_p, y_p, v_z, x_t, slope: slope_deg.to_radians(), support }
    }

    /// Eq 78 as printed: `−log(−(H − √(−G² + H² − 1))(G − i)/((G² + 1) i))`.
    fn eq78_printed(g: f64, h: f64) -> Complex<f64> {
        let i = Complex::new(0.0, 1.0);
        let root = Complex::new(-g * g + h * h - 1.0, 0.0).sqrt();
        -(-(Complex::new(h, 0.0) - root) * (Complex::new(g, 0.0) - i) / (Complex::new(g * g + 1.0, 0.0) * i)).ln()
    }

    /// Eq 78 read: `−i log(−(H − √(−G² + H² − 1))(G − i)/(G² + 1))`.
    fn eq78_read(g: f64, h: f64) -> Complex<f64> {
        let i = Complex::new(0.0, 1.0);
        let root = Complex::new(-g * g + h * h - 1.0, 0.0).sqrt();
        -i * (-(Complex::new(h, 0.0) - root) * (Complex::new(g, 0.0) - i) / Complex::new(g * g + 1.0, 0.0)).ln()
    }

    /// The real closed form solves eq 75 (both branches, residual 4e-15:
    /// a few roundings of terms up to 1 + |G| ≤ 2.5, angles up to π)
    /// and equals eq 78 (read, complex arithmetic) to 1e-14 wherever
    /// |H| ≤ √(1 + G²) (1e-7 within 1e-12 of the boundary, where the
    /// branches meet); eq 78 as printed is the imaginary number
    /// i(π/2 − α) there. Where |H| > √(1 + G²) there is no real solution
    /// and eq 78 is not real (|Im| > 1e-5 at least 1e-9 beyond the
    /// boundary). Grid: G ∈ [−1.5, 1.5] (41
    /// values), H ∈ [−2, 2] (81).
    #[test]
    fn eq_78_agrees_with_the_real_closed_form() {
        let (mut real, mut complex) = (0, 0);
        for i in 0..41 {
            let g = -1.5 + 3.0 * i as f64 / 40.0;
            for j in 0..81 {
                let h = -2.0 + 4.0 * j as f64 / 80.0;
                match solve_sin_minus_g_cos(g, h) {
                    Some([a1, a2]) => {
                        real += 1;
                        for a in [a1, a2] {
                            assert!((a.sin() - g * a.cos() - h).abs() < 4e-15, "G = {g}, H = {h}, α = {a}");
                        }
                        // Where the branches meet (|H| = √(1 + G²)) α goes like the
                        // root of the distance from it: a rounding of H moves it by
                        // √(2ε) ≈ 2e-8.
                        let tol = if h.abs() > 1.0f64.hypot(g) * (1.0 - 1e-12) { 1e-7 } else { 1e-14 };
                        let read = eq78_read(g, h);
                        assert!((read.re - a1).abs() < tol && read.im.abs() < tol, "G = {g}, H = {h}: {read}");
                        if a1.abs() < FRAC_PI_2 - 1e-9 {
                            let printed = eq78_printed(g, h);
                            assert!(
                                printed.re.abs() < tol && (printed.im - (FRAC_PI_2 - a1)).abs() < tol,
                                "G = {g}, H = {h}: {printed} α = {a1}"
                            );
                        }
                    }
                    None => {
                        complex += 1;
                        assert!(h.abs() > 1.0f64.hypot(g));
                        if h.abs() > 1.0f64.hypot(g) * (1.0 + 1e-9) {
                            assert!(eq78_read(g, h).im.abs() > 1e-5, "G = {g}, H = {h}");
                        }
                    }
                }
            }
        }
        assert!(real > 1000 && complex > 500, "{real} {complex}");
    }

    /// On flat ground both methods give eq 54's α and the CoG lands on x_T
    /// to 1e-16 m; the two passes agree exactly (G = 0, C plays no part).
    #[test]
    fn flat_ground_is_exact_for_both_methods() {
        let model = test_model();
        for (x_p, x_t) in [(0.0, 0.0), (0.04, 0.01), (-0.03, -0.02), (0.02, 0.02)] {
            let inp = input(x_p, 0.01, x_t, 0.0, Side::Left);
            let alpha = crate::parallelogram::alpha_for_cog(&model, x_p, x_t).unwrap();
            for method in [Method::TwoPass, Method::Exact] {
                let c = configuration(&model, &inp, method).unwrap();
                assert!(c.cog_deviation.abs() < 1e-16, "{method:?}: {}", c.cog_deviation);
                assert!((c.coordinates.alpha - alpha).abs() < 1e-15);
                if let MethodDetail::TwoPass { first_pass, pass_deviations } = c.detail {
                    assert_eq!(first_pass.alpha, c.coordinates.alpha);
                    assert!(pass_deviations[0].abs() < 1e-16);
                }
            }
        }
    }

    /// The exact method's CoG projects along gravity onto the desired
    /// point: in gG the CoG's x equals that of (x_T, z_s) to 1e-16 m (a
    /// few roundings of 0.1 m terms; the solve stops at 4ε in α), over
    /// slopes −12°…12°, both stances and a grid of poses on the
    /// asymmetric test model. Checked in the gravity frame, not through
    /// the deviation the solver reports. Newton from the two-pass start
    /// needs at most 4 iterations here.
    #[test]
    fn exact_cog_projects_onto_the_desired_point() {
        let model = test_model();
        let mut solved = 0;
        let mut most_iterations = 0;
        for slope_deg in [-12.0, -8.0, -3.0, 0.0, 2.0, 8.0, 12.0] {
            for x_p in [-0.03, 0.0, 0.03] {
                for (y_p, support) in [(0.0, Side::Left), (0.02, Side::Left), (-0.02, Side::Right), (0.0, Side::Right)]
                {
                    for x_t in [-0.01, 0.0, 0.015] {
                        let x_t = if support == Side::Right { x_p + x_t } else { x_t };
                        let inp = input(x_p, y_p, x_t, slope_deg, support);
                        let c = configuration(&model, &inp, Method::Exact).unwrap();
                        solved += 1;
                        let z_s = if support == Side::Right { y_p } else { 0.0 };
                        let desired = super::super::SagittalPoint::new(x_t, z_s).rotated(inp.slope);
                        let miss = c.pose.gravity.cog.x - desired.x;
                        assert!(miss.abs() < 1e-16, "{inp:?}: {miss}");
                        assert!(c.cog_deviation.abs() < 1e-16);
                        let MethodDetail::Exact { iterations } = c.detail else { unreachable!() };
                        most_iterations = most_iterations.max(iterations);
                    }
                }
            }
        }
        assert_eq!(solved, 252);
        assert!(most_iterations <= 4, "{most_iterations}");
    }

    /// The analytic r′(α) the Newton step uses matches a central
    /// difference of r (step 1e-6 rad: truncation ~1e-14, round-off
    /// ~1e-11 m/rad).
    #[test]
    fn residual_derivative_matches_finite_differences() {
        let model = test_model();
        let inp = input(0.03, 0.015, 0.005, 8.0, Side::Left);
        let eps = 1e-6;
        for alpha in [-0.8, -0.3, 0.0, 0.2, 0.6] {
            let (_, d) = residual(&model, &inp, alpha);
            let fd = (residual(&model, &inp, alpha + eps).0 - residual(&model, &inp, alpha - eps).0) / (2.0 * eps);
            assert!((d - fd).abs() < 1e-10, "α = {alpha}: {d} vs {fd}");
        }
    }

    /// The paper's two-pass claims, measured on the preset (the module
    /// doc's table and poses): |pass-1 deviation| ≤ 1.12 mm (the paper's
    /// "±1 mm", just over at ±8°), |pass-2 deviation| ≤ 15.1 µm (well
    /// inside its "±0.1 mm"), pass 2 never worse than pass 1, and the exact
    /// method ≤ 1e-16 m. The bounds are the measured maxima (1.1123 mm,
    /// 15.03 µm) rounded up; pass 1 must also exceed 1 mm somewhere, so the
    /// sweep does reach the paper's ±1 mm regime.
    #[test]
    fn two_pass_deviations_against_the_paper() {
        let model = ParallelogramModel::preset();
        let mut poses = Vec::new();
        for x_p in [-0.04, -0.02, 0.0, 0.02, 0.04] {
            for x_t in [-0.005, 0.0, 0.005] {
                for y_p in [0.0, 0.02] {
                    poses.push((x_p, y_p, x_t, Side::Left));
                }
            }
            for y_p in [0.0, -0.02] {
                poses.push((x_p, y_p, x_p, Side::Right));
            }
            poses.push((x_p, 0.0, 0.5 * x_p, Side::Left));
        }
        let (mut worst1, mut worst2, mut worst_exact) = (0.0f64, 0.0f64, 0.0f64);
        for k in -8..=8 {
            let (mut row1, mut row2) = (0.0f64, 0.0f64);
            for &(x_p, y_p, x_t, support) in &poses {
                let inp = input(x_p, y_p, x_t, k as f64, support);
                let c = configuration(&model, &inp, Method::TwoPass).unwrap_or_else(|e| panic!("{inp:?}: {e}"));
                let MethodDetail::TwoPass { pass_deviations: [d1, d2], .. } = c.detail else { unreachable!() };
                assert!(d2.abs() <= d1.abs(), "{inp:?}: {d1} {d2}");
                row1 = row1.max(d1.abs());
                row2 = row2.max(d2.abs());
                let e = configuration(&model, &inp, Method::Exact).unwrap();
                worst_exact = worst_exact.max(e.cog_deviation.abs());
            }
            eprintln!("slope {k:+}°: pass 1 {:.4} mm, pass 2 {:.5} mm", row1 * 1e3, row2 * 1e3);
            worst1 = worst1.max(row1);
            worst2 = worst2.max(row2);
        }
        eprintln!("worst: pass 1 {worst1:e} m, pass 2 {worst2:e} m, exact {worst_exact:e} m");
        assert!(worst1 <= 1.12e-3 && worst1 > 1.0e-3, "{worst1}");
        assert!(worst2 <= 15.1e-6, "{worst2}");
        assert!(worst_exact <= 1e-16, "{worst_exact}");
    }

    /// Uphill the CoG moves forward of the left sole centre, downhill
    /// back, by its height times the slope (eq 55 in our sign:
    /// x_c = y_c tan(slope) for x_T = 0), so α is smaller uphill than on
    /// flat ground and larger downhill (x_c falls as α grows, eq 54).
    #[test]
    fn uphill_moves_the_cog_forward() {
        let model = ParallelogramModel::preset();
        let flat = configuration(&model, &input(0.0, 0.0, 0.0, 0.0, Side::Left), Method::Exact).unwrap();
        for deg in [-8.0f64, 8.0] {
            let c = configuration(&model, &input(0.0, 0.0, 0.0, deg, Side::Left), Method::Exact).unwrap();
            let cog = c.pose.ground.cog;
            assert!((cog.x - cog.z * deg.to_radians().tan()).abs() < 1e-16);
            assert!(cog.x * deg > 0.0 && (c.coordinates.alpha - flat.coordinates.alpha) * deg < 0.0);
            // 8° with the CoG about 88 mm up: about 12 mm.
            assert!((cog.x.abs() - 0.0124).abs() < 0.001, "{}", cog.x);
        }
    }

    /// Unreachable and out-of-range inputs are errors naming the quantity,
    /// the same through both methods where both see them: x_T far ahead →
    /// x_T with the reachable interval (the exact one from the ranges,
    /// the two-pass one from eq 75); a pose needing too much stroke → v_P;
    /// a right foot out of reach → x_P; a vertical slope → slope.
    #[test]
    fn errors_name_the_quantity() {
        let model = ParallelogramModel::preset();
        let far = input(0.0, 0.0, 0.2, 8.0, Side::Left);
        for method in [Method::TwoPass, Method::Exact] {
            let e = configuration(&model, &far, method).unwrap_err();
            let ParallelogramError::Unreachable { quantity: Quantity::XT, value, reachable } = e else {
                panic!("{method:?}: {e}")
            };
            assert!(value == 0.2 && reachable[1] < 0.2 && reachable[0] < reachable[1], "{e}");
        }
        let high = input(0.0, 0.08, 0.0, 5.0, Side::Left);
        for method in [Method::TwoPass, Method::Exact] {
            let e = configuration(&model, &high, method).unwrap_err();
            assert!(matches!(e, ParallelogramError::Limit { quantity: Quantity::VP, .. }), "{method:?}: {e}");
        }
        let wide = input(0.3, 0.0, 0.0, 0.0, Side::Left);
        for method in [Method::TwoPass, Method::Exact] {
            let e = configuration(&model, &wide, method).unwrap_err();
            assert!(matches!(e, ParallelogramError::Unreachable { quantity: Quantity::XP, .. }), "{method:?}: {e}");
        }
        // Reachable geometrically but only with α beyond 60°: both name α.
        let back = input(0.0, 0.0, -0.055, 0.0, Side::Left);
        for method in [Method::TwoPass, Method::Exact] {
            let e = configuration(&model, &back, method).unwrap_err();
            assert!(matches!(e, ParallelogramError::Limit { quantity: Quantity::Alpha, .. }), "{method:?}: {e}");
        }
        let e = configuration(&model, &input(0.0, 0.0, 0.0, 90.0, Side::Left), Method::Exact).unwrap_err();
        assert!(matches!(e, ParallelogramError::OutOfRange { quantity: Quantity::Slope, .. }));
        let nan = ConfigurationInput { x_t: f64::NAN, ..far };
        assert_eq!(
            configuration(&model, &nan, Method::Exact),
            Err(ParallelogramError::NonFinite { quantity: Quantity::XT })
        );
    }

    /// Huge, tiny and boundary inputs never give NaN or a panic: every
    /// result is either an error or a configuration of finite numbers.
    #[test]
    fn extreme_inputs_give_errors_or_finite_results() {
        let model = ParallelogramModel::preset();
        let values = [-1e308, -1e3, -0.1, -1e-300, 0.0, 1e-300, 0.05, 1e3, 1e308];
        let slopes = [-FRAC_PI_2 + 1e-9, -0.5, 0.0, 0.3, FRAC_PI_2 - 1e-9];
        for &x_p in &values {
            for &y_p in &values {
                for &v_z in &[0.1, 1e308, -1e308] {
                    for &x_t in &values {
                        for &slope in &slopes {
                            for method in [Method::TwoPass, Method::Exact] {
                                let inp = ConfigurationInput { x_p, y_p, v_z, x_t, slope, support: Side::Left };
                                if let Ok(c) = configuration(&model, &inp, method) {
                                    let q = c.coordinates;
                                    assert!(
                                        [q.alpha, q.beta, q.v_l, q.v_p, c.cog_deviation, c.cog_projection]
                                            .iter()
                                            .all(|v| v.is_finite())
                                    );
                                    assert!(c.pose.gravity.parts.iter().all(|p| p.x.is_finite() && p.z.is_finite()));
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// The solved configuration and its error are plain data (`Copy`): a
    /// call owns no heap memory, so a gait can solve per sample without
    /// allocating.
    #[test]
    fn results_are_plain_data() {
        fn copy<T: Copy>() {}
        copy::<Configuration>();
        copy::<ConfigurationInput>();
        copy::<Pose>();
    }
}
