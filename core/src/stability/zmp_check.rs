//! Is a point (a ZMP, a centre of pressure, a capture point) inside the
//! support polygon in force, and by how much — for one point or a time
//! series against a polygon per sample.
//!
//! The margin is the signed distance to the polygon ([`margin`]): inside,
//! the distance to the nearest edge; outside, minus the distance to the
//! polygon. A required margin turns it into a verdict: every sample's
//! margin ≥ the requirement. For a capture point, inside means the robot
//! can come to rest without taking a step (its ZMP can be put on it).
//! Time outside is the number of samples with a negative margin times dt.

use super::polygon::margin;
use crate::cancel::{Cancel, Cancelled};
use nalgebra::Point2;

/// The check of a series against its polygons.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesCheck {
    /// Signed margin per sample \[m\].
    pub margins: Vec<f64>,
    /// Nearest edge per sample (index into that sample's polygon).
    pub edges: Vec<usize>,
    /// The worst (smallest) margin, its sample and edge.
    pub worst: (f64, usize, usize),
    /// Samples with a negative margin.
    pub samples_outside: usize,
    /// With a required margin: whether every margin meets it.
    pub passes: Option<bool>,
}

/// Checks `points[k]` against `polygons[polygon_of_sample[k]]`. Lengths
/// must agree and the indices be valid (the API checks both); an empty
/// polygon gives −∞ (never inside). An empty series gives an empty check.
/// Polls `cancel` at every sample.
pub fn check_series(
    points: &[Point2<f64>],
    polygon_of_sample: &[usize],
    polygons: &[Vec<Point2<f64>>],
    required_margin: Option<f64>,
    cancel: &Cancel,
) -> Result<SeriesCheck, Cancelled> {
    let n = points.len();
    let mut check = SeriesCheck {
        margins: Vec::with_capacity(n),
        edges: Vec::with_capacity(n),
        worst: (f64::INFINITY, 0, 0),
        samples_outside: 0,
        passes: None,
    };
    for (p, &i) in points.iter().zip(polygon_of_sample) {
        cancel.check()?;
        let (d, edge) = margin(p, &polygons[i]).map_or((f64::NEG_INFINITY, 0), |m| (m.distance, m.edge));
        check.margins.push(d);
        check.edges.push(edge);
        if d < 0.0 {
            check.samples_outside += 1;
        }
    }
    if n > 0 {
        // The first sample of a plateau, so that round-off cannot move it.
        let k = crate::gait::plan::first_extreme(&check.margins, |a, b| a < b);
        check.worst = (check.margins[k], k, check.edges[k]);
    }
    check.passes = required_margin.map(|r| check.margins.iter().all(|&d| d >= r));
    Ok(check)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point2<f64> {
        Point2::new(x, y)
    }

    /// A 0.2 × 0.1 m sole and a ZMP walking out of it along x: margins by
    /// hand (distance to the nearest side inside, to the polygon outside).
    #[test]
    fn a_series_walking_out_of_a_sole() {
        let sole = vec![p(0.0, 0.0), p(0.2, 0.0), p(0.2, 0.1), p(0.0, 0.1)];
        let points: Vec<_> = [0.1, 0.17, 0.2, 0.23, 0.26].iter().map(|&x| p(x, 0.05)).collect();
        let c = check_series(&points, &[0; 5], &[sole], Some(0.02), Cancel::never()).unwrap();
        let expected = [0.05, 0.03, 0.0, -0.03, -0.06];
        for (m, e) in c.margins.iter().zip(expected) {
            assert!((m - e).abs() < 1e-15, "{m} vs {e}");
        }
        assert_eq!(c.samples_outside, 2);
        assert_eq!((c.worst.1, c.worst.2), (4, 1));
        assert_eq!(c.passes, Some(false));
        let inside = check_series(
            &points[..2],
            &[0, 0],
            &[vec![p(0.0, 0.0), p(0.2, 0.0), p(0.2, 0.1), p(0.0, 0.1)]],
            Some(0.02),
            Cancel::never(),
        )
        .unwrap();
        assert_eq!(inside.passes, Some(true));
    }

    #[test]
    fn per_sample_polygons_and_degenerate_ones() {
        let a = vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)];
        let segment = vec![p(0.0, 0.0), p(1.0, 0.0)];
        let c = check_series(
            &[p(0.5, 0.5), p(0.5, 0.0), p(0.5, 0.5)],
            &[0, 1, 2],
            &[a, segment, vec![]],
            None,
            Cancel::never(),
        )
        .unwrap();
        assert_eq!(c.margins[0], 0.5);
        assert_eq!(c.margins[1], 0.0);
        assert_eq!(c.margins[2], f64::NEG_INFINITY);
        assert_eq!(c.passes, None);
    }
}
