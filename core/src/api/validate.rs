//! The one validator of a request's numbers: finite, positive, at least a
//! value, or within a range, with a 422 that names the field, the value
//! and what is allowed ("-1 is not allowed at /push/impulse_ns: give a
//! finite number ≥ 0 N·s").
//!
//! A [`Bound`] is an interval `lo < v ≤ hi` or `lo ≤ v ≤ hi`; `hi` may be
//! infinite ("a finite number > 0"), `lo` minus infinity (any finite
//! number). The physical ranges a request may set (gravity, friction,
//! sample period) are `Bound`s in [`super::limits`], next to the caps the
//! spec lists. Arrays of numbers are checked with [`finite`] and
//! [`finite_points`], which point at the first bad element.
//!
//! JSON cannot carry NaN or infinity (serde_json refuses them and numbers
//! beyond f64), so for the HTTP and WASM paths these checks are about range;
//! the finite part guards the Rust callers of `core::api`.

use super::Problem;

/// A number's allowed interval, for a 422 that states it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bound {
    /// Lowest value (minus infinity: unbounded below).
    pub lo: f64,
    /// Whether `lo` itself is excluded.
    pub lo_open: bool,
    /// Highest value, included (infinity: unbounded above).
    pub hi: f64,
    /// The unit, for the message (`""` if none).
    pub unit: &'static str,
    /// What the bound means, added to the message (`""` if nothing).
    pub note: &'static str,
}

/// Any finite number.
pub(crate) const FINITE: Bound = Bound::at_least(f64::NEG_INFINITY, "");

impl Bound {
    /// `(0, ∞)` in `unit`.
    pub(crate) const fn positive(unit: &'static str) -> Bound {
        Bound { lo: 0.0, lo_open: true, hi: f64::INFINITY, unit, note: "" }
    }

    /// `[0, ∞)` in `unit`.
    pub(crate) const fn non_negative(unit: &'static str) -> Bound {
        Bound::at_least(0.0, unit)
    }

    /// `[lo, ∞)` in `unit`.
    pub(crate) const fn at_least(lo: f64, unit: &'static str) -> Bound {
        Bound { lo, lo_open: false, hi: f64::INFINITY, unit, note: "" }
    }

    /// `(lo, hi]` or `[lo, hi]` in `unit`.
    pub(crate) const fn range(lo: f64, lo_open: bool, hi: f64, unit: &'static str) -> Bound {
        Bound { lo, lo_open, hi, unit, note: "" }
    }

    /// The same bound with `note` added to its message.
    pub(crate) const fn meaning(self, note: &'static str) -> Bound {
        Bound { note, ..self }
    }

    /// Whether `v` is finite and inside.
    pub(crate) fn admits(&self, v: f64) -> bool {
        let above = if self.lo_open { v > self.lo } else { v >= self.lo };
        v.is_finite() && above && v <= self.hi
    }

    /// `Ok(v)` if admitted, else a 422 at `pointer` saying what is allowed.
    pub(crate) fn check(&self, pointer: &str, v: f64) -> Result<f64, Problem> {
        if self.admits(v) {
            return Ok(v);
        }
        Err(Problem::invalid(pointer, format!("{} is not allowed: give {}", short(v), self.allowed())))
    }

    /// [`Bound::check`] of an optional number; `None` passes.
    pub(crate) fn check_opt(&self, pointer: &str, v: Option<f64>) -> Result<Option<f64>, Problem> {
        v.map(|v| self.check(pointer, v)).transpose()
    }

    /// "a finite number in (0, 100] m/s²", "a finite number > 0 V", …
    fn allowed(&self) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        let note = if self.note.is_empty() { String::new() } else { format!(" ({})", self.note) };
        let what = match (self.lo.is_finite(), self.hi.is_finite()) {
            (false, false) => "a finite number".to_string(),
            (true, false) => format!("a finite number {} {}{unit}", if self.lo_open { ">" } else { "≥" }, self.lo),
            (false, true) => format!("a finite number ≤ {}{unit}", self.hi),
            (true, true) => {
                format!("a finite number in {}{}, {}]{unit}", if self.lo_open { "(" } else { "[" }, self.lo, self.hi)
            }
        };
        what + &note
    }
}

/// `Ok` if every value is finite, else a 422 at `{pointer}/{i}` of the
/// first that is not.
pub(crate) fn finite(pointer: &str, values: &[f64]) -> Result<(), Problem> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(Problem::invalid(format!("{pointer}/{i}"), "must be a finite number")),
        None => Ok(()),
    }
}

/// `Ok` if every coordinate of every point is finite, else a 422 at
/// `{pointer}/{k}/{i}` of the first that is not.
pub(crate) fn finite_points<const N: usize>(pointer: &str, points: &[[f64; N]]) -> Result<(), Problem> {
    for (k, p) in points.iter().enumerate() {
        finite(&format!("{pointer}/{k}"), p)?;
    }
    Ok(())
}

/// A number for a message: `1e308` rather than its 309 digits.
pub(crate) fn short(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) { format!("{v:e}") } else { format!("{v}") }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(b: Bound, v: f64) -> String {
        let p = b.check("/x", v).err().map(|p| serde_json::to_value(&p).unwrap_or_default());
        p.and_then(|p| p["errors"][0]["message"].as_str().map(str::to_string)).unwrap_or_default()
    }

    #[test]
    fn each_shape_of_bound_admits_its_interval_and_says_it() {
        let p = Bound::positive("V");
        assert!(p.admits(1e-300) && !p.admits(0.0) && !p.admits(f64::INFINITY) && !p.admits(f64::NAN));
        assert_eq!(message(p, 0.0), "0 is not allowed: give a finite number > 0 V");
        let n = Bound::non_negative("N·s");
        assert!(n.admits(0.0) && !n.admits(-1e-300));
        assert_eq!(message(n, -1.0), "-1 is not allowed: give a finite number ≥ 0 N·s");
        let s = Bound::at_least(1.0, "").meaning("1 = no margin");
        assert!(s.admits(1.0) && !s.admits(0.999));
        assert_eq!(message(s, 0.5), "0.5 is not allowed: give a finite number ≥ 1 (1 = no margin)");
        let r = Bound::range(0.0, true, 100.0, "m/s²");
        assert!(r.admits(100.0) && !r.admits(100.000_001) && !r.admits(0.0));
        assert_eq!(message(r, 1e308), "1e308 is not allowed: give a finite number in (0, 100] m/s²");
        assert!(FINITE.admits(-1e308) && !FINITE.admits(f64::NEG_INFINITY));
        assert_eq!(message(FINITE, f64::NAN), "NaN is not allowed: give a finite number");
        assert_eq!(Bound::positive("").check_opt("/x", None).ok(), Some(None));
    }

    #[test]
    fn array_checks_point_at_the_first_bad_element() {
        let at = |r: Result<(), Problem>| {
            r.err().map(|p| serde_json::to_value(&p).unwrap_or_default()["errors"][0]["pointer"].clone())
        };
        assert_eq!(at(finite("/q", &[0.0, 1.0])), None);
        assert_eq!(at(finite("/q", &[0.0, f64::NAN, f64::INFINITY])), Some("/q/1".into()));
        assert_eq!(at(finite_points("/p", &[[0.0, 0.0], [1.0, f64::NEG_INFINITY]])), Some("/p/1/1".into()));
    }
}
