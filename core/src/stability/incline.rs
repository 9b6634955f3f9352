//! Static stability on an inclined plane: the centre of gravity (CoG)
//! projected along gravity into the support polygon on a slope of angle φ
//! in the walking direction, the slopes at which the pose tips over or
//! slips, and Virgala et al. 2022's CoG shift (eq 55).
//!
//! # Frames and the sign of φ
//!
//! Everything is in the **slope frame**: x along the slope in the walking
//! direction, y to the left along the slope, z normal to the slope, the
//! soles on z = 0. The slope tilts about y only (Virgala et al. 2022's "inclination of
//! the plane in the walking direction"). **φ > 0 is walking uphill**: the
//! slope frame is the world rotated by −φ about world y, its x axis points
//! up the slope, and gravity in the slope frame is
//!
//! ```text
//! ĝ = (−sin φ, 0, −cos φ)   (unit; magnitude g plays no part in static stability)
//! ```
//!
//! Virgala et al. 2022 leaves the sign undefined: its eq 20 rotates the slope frame g0
//! by −φ about the gravity-aligned gG, so for its φ > 0 the g0 x axis points
//! downhill, while §7 calls its +8° slope "uphill". Here the paper's φ is
//! our −φ. The paper is planar with x forward and y normal to the slope (and
//! its z lateral, to the right): paper (x, y, z) = ours (x, z, −y).
//!
//! # What is computed
//!
//! - The projection of the CoG `c = (x_c, y_c, h)` (h > 0 its height above
//!   the slope) along ĝ onto z = 0: `p = (x_c − h tan φ, y_c)`.
//! - Its signed margin in the support polygon (the convex hull of the given
//!   points) with [`margin`]: Virgala et al. 2022 §6's "degree of static stability",
//!   the smallest distance of the projection from the boundary.
//! - Eq 55's shift: `x_N = y_T tan φ_paper` with `y_T = h` is how far the
//!   slope moves the projection along the paper's x (downhill for its
//!   φ > 0); the paper subtracts it from the CoG's x (eq 65). In our sign
//!   the CoG must move by `cog_shift = h tan φ` along +x (forward, uphill,
//!   when walking uphill) to keep its projection where it is on flat ground.
//! - The tip-over slopes. As φ varies the projection runs along the line
//!   y = y_c. The line cuts the convex polygon in a segment
//!   `[x_min, x_max]` (closed form: the intersections of the line with the
//!   edges), and the projection stays in it while
//!   `(x_c − x_max)/h ≤ tan φ ≤ (x_c − x_min)/h`. So the pose tips over
//!   **backwards** (down an uphill slope) at `φ_back = atan((x_c − x_min)/h)`
//!   and **forwards** at `φ_fwd = atan((x_c − x_max)/h)` (negative for a CoG
//!   above the polygon: downhill). For a rectangle this is
//!   `atan((x_edge − x_c)/h)` per edge. No root finding is needed for any
//!   convex polygon. If the line misses the polygon (the CoG is outside
//!   laterally) no slope in the walking direction helps: no tip slopes.
//! - The slip limit. At rest the ground's total reaction is the weight; its
//!   tangential to normal ratio on the slope is |tan φ|, so the pose slips
//!   when |tan φ| > μ: `φ_slip = atan μ` either way. (One coefficient for
//!   every contact; how the load splits between two feet is not modelled.)
//! - The standing range: `[max(φ_fwd, −φ_slip), min(φ_back, φ_slip)]` with
//!   the limit that binds at each end. For a pose that stands on flat ground
//!   the upper end is the steepest uphill slope it stands on, the lower end
//!   (negative) the steepest downhill slope.
//!
//! Units: metres, radians; μ is dimensionless.

use super::polygon::{GEOMETRY_TOLERANCE, convex_hull, margin, signed_area};
use nalgebra::{Point2, Point3, Vector3};
use std::f64::consts::FRAC_PI_2;
use std::fmt;

/// A pose on a slope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InclineInput<'a> {
    /// The CoG in the slope frame \[m\]; `z` is its height above the slope,
    /// > 0.
    pub cog: Point3<f64>,
    /// The support polygon's points in the slope plane \[m\] (any order; the
    /// convex hull is used).
    pub support: &'a [Point2<f64>],
    /// Slope angle φ \[rad\], > 0 walking uphill, |φ| < π/2.
    pub slope: f64,
    /// Static friction coefficient μ, > 0 (Virgala et al. 2022: 0.8,
    /// [`super::friction::RUBBER_ON_DRY_CONCRETE`]).
    pub friction: f64,
}

/// Which limit a slope runs into.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlopeLimitKind {
    /// The projection reaches the polygon's front boundary: tips forwards.
    TipForward,
    /// The projection reaches the polygon's rear boundary: tips backwards.
    TipBackward,
    /// |tan φ| reaches μ: slides.
    Slip,
}

/// A limiting slope and what limits it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlopeLimit {
    /// The slope \[rad\] (> 0 uphill).
    pub slope: f64,
    /// The limit that binds.
    pub binding: SlopeLimitKind,
}

/// The slopes at which the pose tips over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipSlopes {
    /// φ at which it tips forwards (the least standing φ) \[rad\].
    pub forward: f64,
    /// φ at which it tips backwards (the greatest standing φ) \[rad\].
    pub backward: f64,
}

/// The slopes on which the pose stands: `lowest ≤ φ ≤ highest`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StandingRange {
    /// The lower end (the steepest downhill slope when it is negative).
    pub lowest: SlopeLimit,
    /// The upper end (the steepest uphill slope when it is positive).
    pub highest: SlopeLimit,
}

/// The static check of a pose on a slope.
#[derive(Debug, Clone, PartialEq)]
pub struct InclineCheck {
    /// Gravity's unit direction in the slope frame, (−sin φ, 0, −cos φ).
    pub gravity_direction: Vector3<f64>,
    /// The CoG projected along gravity onto the slope \[m\].
    pub projection: Point2<f64>,
    /// The projection's signed margin in the hull \[m\] (positive inside).
    pub margin: f64,
    /// The hull edge nearest the projection (from `hull[i]` to `hull[i + 1]`).
    pub nearest_edge: usize,
    /// The support polygon used: the hull of the input, counter-clockwise.
    pub hull: Vec<Point2<f64>>,
    /// Eq 55 in our sign: `h tan φ` \[m\], how far along +x the CoG must move
    /// to keep its flat-ground projection.
    pub cog_shift: f64,
    /// The tip-over slopes; `None` when the CoG is outside the polygon
    /// laterally (no slope in the walking direction brings it in).
    pub tip_slopes: Option<TipSlopes>,
    /// `atan μ` \[rad\]: the pose slides on steeper slopes either way.
    pub slip_limit: f64,
    /// The slopes it stands on; `None` when there are none.
    pub standing_range: Option<StandingRange>,
    /// The projection is outside the polygon at this slope.
    pub tips_over: bool,
    /// |tan φ| > μ at this slope.
    pub slips: bool,
    /// Neither: the pose stands at this slope.
    pub stands: bool,
}

/// What is wrong with an input.
#[derive(Debug, Clone, PartialEq)]
pub enum InclineError {
    /// A number is NaN or infinite.
    NonFinite {
        /// The input.
        field: InclineInputName,
    },
    /// The CoG is not above the slope (its z must be > 0) \[m\].
    CogHeight {
        /// The value given.
        value: f64,
    },
    /// |φ| must be below π/2 \[rad\].
    Slope {
        /// The value given.
        value: f64,
    },
    /// μ must be > 0.
    Friction {
        /// The value given.
        value: f64,
    },
    /// The support points span no area (fewer than three non-collinear).
    DegenerateSupport,
}

/// The inputs of [`incline_check`], for the error that names one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InclineInputName {
    /// The CoG.
    Cog,
    /// The support points.
    Support,
    /// The slope angle.
    Slope,
    /// The friction coefficient.
    Friction,
}

impl InclineInputName {
    /// Its name in messages.
    pub fn name(self) -> &'static str {
        match self {
            InclineInputName::Cog => "cog",
            InclineInputName::Support => "support",
            InclineInputName::Slope => "slope",
            InclineInputName::Friction => "friction",
        }
    }
}

impl fmt::Display for InclineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite { field } => write!(f, "{} is not finite", field.name()),
            Self::CogHeight { value } => write!(f, "the CoG must be above the slope (z > 0), got z = {value} m"),
            Self::Slope { value } => write!(f, "the slope angle must be within (−π/2, π/2), got {value} rad"),
            Self::Friction { value } => write!(f, "the friction coefficient must be > 0, got {value}"),
            Self::DegenerateSupport => write!(f, "the support polygon has no area"),
        }
    }
}

impl std::error::Error for InclineError {}

/// The static check of a pose on a slope (see the module doc).
pub fn incline_check(input: &InclineInput) -> Result<InclineCheck, InclineError> {
    let InclineInput { cog, support, slope: phi, friction: mu } = *input;
    if !cog.coords.iter().all(|x| x.is_finite()) {
        return Err(InclineError::NonFinite { field: InclineInputName::Cog });
    }
    if !support.iter().all(|p| p.x.is_finite() && p.y.is_finite()) {
        return Err(InclineError::NonFinite { field: InclineInputName::Support });
    }
    if !phi.is_finite() {
        return Err(InclineError::NonFinite { field: InclineInputName::Slope });
    }
    if !mu.is_finite() {
        return Err(InclineError::NonFinite { field: InclineInputName::Friction });
    }
    let h = cog.z;
    if h <= 0.0 {
        return Err(InclineError::CogHeight { value: h });
    }
    if phi.abs() >= FRAC_PI_2 {
        return Err(InclineError::Slope { value: phi });
    }
    if mu <= 0.0 {
        return Err(InclineError::Friction { value: mu });
    }
    let hull = convex_hull(support);
    if hull.len() < 3 || signed_area(&hull) <= GEOMETRY_TOLERANCE {
        return Err(InclineError::DegenerateSupport);
    }

    let (s, c) = phi.sin_cos();
    let gravity_direction = Vector3::new(-s, 0.0, -c);
    let cog_shift = h * phi.tan();
    let projection = Point2::new(cog.x - cog_shift, cog.y);
    // The hull has at least three vertices: margin is Some.
    let m = margin(&projection, &hull).ok_or(InclineError::DegenerateSupport)?;
    let slip_limit = mu.atan();
    let tip_slopes = chord(&hull, cog.y).map(|(x_min, x_max)| TipSlopes {
        forward: ((cog.x - x_max) / h).atan(),
        backward: ((cog.x - x_min) / h).atan(),
    });
    let standing_range = tip_slopes.and_then(|t| {
        let lowest = if t.forward >= -slip_limit {
            SlopeLimit { slope: t.forward, binding: SlopeLimitKind::TipForward }
        } else {
            SlopeLimit { slope: -slip_limit, binding: SlopeLimitKind::Slip }
        };
        let highest = if t.backward <= slip_limit {
            SlopeLimit { slope: t.backward, binding: SlopeLimitKind::TipBackward }
        } else {
            SlopeLimit { slope: slip_limit, binding: SlopeLimitKind::Slip }
        };
        (lowest.slope <= highest.slope).then_some(StandingRange { lowest, highest })
    });
    let tips_over = m.distance < 0.0;
    let slips = phi.abs() > slip_limit;
    Ok(InclineCheck {
        gravity_direction,
        projection,
        margin: m.distance,
        nearest_edge: m.edge,
        hull,
        cog_shift,
        tip_slopes,
        slip_limit,
        standing_range,
        tips_over,
        slips,
        stands: !tips_over && !slips,
    })
}

/// Where the line y = `y` cuts the convex polygon: `(x_min, x_max)`, or
/// `None` when it misses it.
fn chord(polygon: &[Point2<f64>], y: f64) -> Option<(f64, f64)> {
    let n = polygon.len();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        let (a, b) = (&polygon[i], &polygon[(i + 1) % n]);
        let (da, db) = (a.y - y, b.y - y);
        if da == 0.0 {
            (lo, hi) = (lo.min(a.x), hi.max(a.x));
        }
        if da * db < 0.0 {
            let x = a.x + da / (a.y - b.y) * (b.x - a.x);
            (lo, hi) = (lo.min(x), hi.max(x));
        }
    }
    (lo <= hi).then_some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point2<f64> {
        Point2::new(x, y)
    }

    /// A box-shaped foot 0.2 m long (x ∈ [−0.1, 0.1]) and 0.3 m wide.
    fn foot() -> Vec<Point2<f64>> {
        vec![p(-0.1, -0.15), p(0.1, -0.15), p(0.1, 0.15), p(-0.1, 0.15)]
    }

    fn check(cog: [f64; 3], slope: f64) -> InclineCheck {
        let support = foot();
        incline_check(&InclineInput { cog: Point3::from(cog), support: &support, slope, friction: 0.8 }).unwrap()
    }

    /// A box 0.2 m long, 0.3 m wide and 0.3 m tall, CoG at its centre
    /// (0.15 m up): it tips when the CoG is above the rear edge,
    /// tan φ = 0.1/0.15, φ = atan(2/3) = 0.5880026035 rad (33.69°), either
    /// way; atan 0.8 = 0.6747 rad is steeper, so tipping binds. A flat box
    /// (CoG 0.05 m up) would tip only at atan 2 = 1.107 rad: slipping binds.
    /// Closed forms, round-off only (1e-12 rad).
    #[test]
    fn tipping_angle_of_a_box_by_hand() {
        let c = check([0.0, 0.0, 0.15], 0.0);
        let t = c.tip_slopes.unwrap();
        assert!((t.backward - 0.5880026035475676).abs() < 1e-12 && (t.forward + 0.5880026035475676).abs() < 1e-12);
        let r = c.standing_range.unwrap();
        assert_eq!((r.lowest.binding, r.highest.binding), (SlopeLimitKind::TipForward, SlopeLimitKind::TipBackward));
        assert!(c.stands && (c.margin - 0.1).abs() < 1e-15);
        let flat = check([0.0, 0.0, 0.05], 0.0);
        assert!((flat.tip_slopes.unwrap().backward - 1.1071487177940904).abs() < 1e-12);
        let r = flat.standing_range.unwrap();
        assert_eq!(r.highest, SlopeLimit { slope: 0.8f64.atan(), binding: SlopeLimitKind::Slip });
        assert_eq!(r.lowest, SlopeLimit { slope: -(0.8f64.atan()), binding: SlopeLimitKind::Slip });
    }

    /// CoG 0.03 m ahead of the box's centre, 0.15 m up, on a 0.3 rad
    /// uphill slope: the projection is at x = 0.03 − 0.15 tan 0.3
    /// = −0.0164004 m, 0.0835996 m from the rear edge (hull edge 3, from
    /// (−0.1, 0.15) to (−0.1, −0.15)); it tips backwards at
    /// atan(0.13/0.15) = 0.71409 rad — past atan 0.8 = 0.67474, so slip
    /// binds uphill — and forwards at −atan(0.07/0.15) = −0.43663 rad.
    #[test]
    fn off_centre_cog_on_a_slope_by_hand() {
        let c = check([0.03, 0.0, 0.15], 0.3);
        assert!((c.projection.x + 0.01640043744144349).abs() < 1e-15 && c.projection.y == 0.0);
        assert!((c.margin - 0.08359956255855652).abs() < 1e-15 && c.nearest_edge == 3, "{c:?}");
        assert_eq!(c.hull[3], p(-0.1, 0.15));
        let g = c.gravity_direction;
        assert!((g.x + 0.3f64.sin()).abs() < 1e-15 && g.y == 0.0 && (g.z + 0.3f64.cos()).abs() < 1e-15);
        let t = c.tip_slopes.unwrap();
        assert!((t.backward - 0.714090698612158).abs() < 1e-12 && (t.forward + 0.4366271598135414).abs() < 1e-12);
        let r = c.standing_range.unwrap();
        assert_eq!(r.highest.binding, SlopeLimitKind::Slip);
        assert_eq!(r.lowest.binding, SlopeLimitKind::TipForward);
        assert!(c.stands);
    }

    /// Eq 55 against the paper's own rotation (eq 20): with h = y_T = 0.3 m
    /// on Virgala et al. 2022's 8° slope (φ_paper = 8° = 0.13963 rad, downhill in its
    /// eq 20 reading; ours φ = −φ_paper), x_N = 0.3 tan 8° = 0.0421623 m.
    /// Projecting the paper's CoG (x_T, y_T) along gravity rotated into g0
    /// by eq 20's matrix lands at x_T + x_N, our projection; moving the CoG
    /// by our cog_shift (= −x_N) puts it back over x_T. 1e-15 m.
    #[test]
    fn eq_55_numerically() {
        let phi_paper: f64 = 0.13962634015954636; // Virgala et al. 2022 §7.2 slope, 8° in radians
        let (x_t, y_t) = (0.02, 0.3);
        let x_n = y_t * phi_paper.tan();
        assert!((x_n - 0.04216225041071744).abs() < 1e-15);
        // Eq 20: G_{0,gG} = Rz(−φ) maps g0 coordinates to gG (y up); gravity
        // (0, −1) in gG is Gᵀ (0, −1) in g0.
        let (s, c) = (-phi_paper).sin_cos();
        let g = nalgebra::Matrix2::new(c, -s, s, c);
        let g0 = g.transpose() * nalgebra::Vector2::new(0.0, -1.0);
        let t = -y_t / g0[1];
        let x_paper = x_t + t * g0[0];
        assert!((x_paper - (x_t + x_n)).abs() < 1e-15, "{x_paper}");
        let ours = check([x_t, 0.0, y_t], -phi_paper);
        assert!((ours.projection.x - x_paper).abs() < 1e-15);
        assert!((ours.cog_shift + x_n).abs() < 1e-15);
        let shifted = check([x_t + ours.cog_shift, 0.0, y_t], -phi_paper);
        assert!((shifted.projection.x - x_t).abs() < 1e-15);
    }

    /// The slip limit is atan μ = atan 0.8 = 0.6747409422 rad (38.66°): a
    /// squat pose that does not tip stands just below it and slips just
    /// above, either way.
    #[test]
    fn slip_limit_is_atan_mu() {
        let limit = 0.6747409422235527;
        let below = check([0.0, 0.0, 0.02], limit - 1e-9);
        assert!((below.slip_limit - limit).abs() < 1e-15 && below.stands);
        let above = check([0.0, 0.0, 0.02], limit + 1e-9);
        assert!(above.slips && !above.tips_over && !above.stands);
        assert!(check([0.0, 0.0, 0.02], -limit - 1e-9).slips);
    }

    /// A general convex polygon (a skewed hexagon, given with an inner
    /// point and out of order): at each tip slope the projection is on the
    /// boundary (|margin| < 1e-12 m) and a hair beyond it is outside.
    /// Laterally outside, no slope helps.
    #[test]
    fn tip_slopes_of_a_general_polygon_are_on_its_boundary() {
        let support =
            [p(0.12, 0.02), p(-0.08, -0.06), p(0.0, 0.0), p(0.05, -0.09), p(-0.1, 0.05), p(0.02, 0.1), p(0.1, -0.05)];
        let at = |slope: f64, y: f64| {
            incline_check(&InclineInput { cog: Point3::new(0.01, y, 0.4), support: &support, slope, friction: 5.0 })
                .unwrap()
        };
        let t = at(0.0, 0.03).tip_slopes.unwrap();
        for (phi, beyond) in [(t.backward, t.backward + 1e-6), (t.forward, t.forward - 1e-6)] {
            assert!(at(phi, 0.03).margin.abs() < 1e-12, "{phi}: {}", at(phi, 0.03).margin);
            assert!(at(beyond, 0.03).tips_over);
        }
        assert!(t.backward > 0.0 && t.forward < 0.0);
        let outside = at(0.0, 0.2);
        assert!(outside.tip_slopes.is_none() && outside.standing_range.is_none() && outside.tips_over);
    }

    /// A CoG 0.15 m ahead of the box's centre, 0.3 m up, falls on flat
    /// ground but stands uphill: it tips forwards below
    /// atan((0.15 − 0.1)/0.3) = 0.16515 rad and backwards above
    /// atan(0.25/0.3) = 0.69474 rad, past the slip limit atan 0.8 = 0.67474
    /// rad, which binds. The range need not contain 0.
    #[test]
    fn a_leaning_pose_stands_only_uphill() {
        let c = check([0.15, 0.0, 0.3], 0.0);
        assert!(c.tips_over && !c.stands);
        let r = c.standing_range.unwrap();
        assert!((r.lowest.slope - (0.05f64 / 0.3).atan()).abs() < 1e-12);
        assert_eq!(r.lowest.binding, SlopeLimitKind::TipForward);
        assert!((c.tip_slopes.unwrap().backward - (0.25f64 / 0.3).atan()).abs() < 1e-12);
        assert_eq!(r.highest, SlopeLimit { slope: 0.8f64.atan(), binding: SlopeLimitKind::Slip });
        assert!(check([0.15, 0.0, 0.3], 0.4).stands);
        assert!(check([0.15, 0.0, 0.3], 0.1).tips_over);
    }

    #[test]
    fn bad_inputs_are_errors() {
        let support = foot();
        let input = |cog: [f64; 3], slope, friction| InclineInput {
            cog: Point3::from(cog),
            support: &support,
            slope,
            friction,
        };
        let err = |i: InclineInput| incline_check(&i).unwrap_err();
        assert_eq!(err(input([0.0, 0.0, 0.0], 0.0, 0.8)), InclineError::CogHeight { value: 0.0 });
        assert_eq!(err(input([0.0, 0.0, 0.1], 1.6, 0.8)), InclineError::Slope { value: 1.6 });
        assert_eq!(err(input([0.0, 0.0, 0.1], 0.0, 0.0)), InclineError::Friction { value: 0.0 });
        assert_eq!(
            err(input([f64::NAN, 0.0, 0.1], 0.0, 0.8)),
            InclineError::NonFinite { field: InclineInputName::Cog }
        );
        let line = [p(0.0, 0.0), p(0.1, 0.0), p(0.2, 0.0)];
        let degenerate = InclineInput { cog: Point3::new(0.0, 0.0, 0.1), support: &line, slope: 0.0, friction: 0.8 };
        assert_eq!(incline_check(&degenerate).unwrap_err(), InclineError::DegenerateSupport);
    }
}
