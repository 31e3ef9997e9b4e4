//! Growing a polygon by a margin: the obstacle a vehicle of that half-width (plus a safety
//! distance) must keep its centre out of, as a planner inflates obstacles before it plans.

use std::f64::consts::PI;

use crate::predicates::{Orientation, orientation};
use crate::{Point, Polygon, ShortNumber, Vector};

/// The widest turn one side of a grown corner's arc takes: 22.5 degrees, so a full turn
/// has 16 sides, like a SAM site's disc.
const MAX_ARC_STEP: f64 = PI / 8.0;

/// Margins at most this fraction of the polygon's largest coordinate (in absolute value) are
/// below what its coordinates resolve, give or take a few thousand units in the last place:
/// the polygon comes back as it is.
const NEGLIGIBLE_MARGIN: f64 = 1e-12;

/// Why a polygon cannot be grown by a margin.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GrowError {
    /// The margin is negative, NaN or infinite.
    #[error("the margin is {}, but it must be finite and >= 0", ShortNumber(*.0))]
    InvalidMargin(f64),
    /// A notch of the polygon is narrower than twice the margin, so the grown outline would
    /// fold over itself.
    #[error(
        "a margin of {} is too wide for the polygon's notches: the grown outline would fold \
         over itself",
        ShortNumber(*.0)
    )]
    Folds(f64),
    /// The margin is so large beside the polygon that floats cannot hold the grown outline:
    /// its coordinates overflow, or no longer resolve the polygon's edges.
    #[error(
        "a margin of {} is too large beside the polygon for floats to hold the grown outline",
        ShortNumber(*.0)
    )]
    TooLarge(f64),
}

impl Polygon {
    /// The polygon grown by `margin`: it holds every point within `margin` of this one (the
    /// Minkowski sum with a disc of that radius), up to rounding. Each edge moves out by
    /// `margin`; each convex corner becomes an arc, drawn as sides tangent to the disc
    /// around the corner, each turning at most 22.5 degrees (so the outline lies at most
    /// `margin / cos(11.25 deg)`, 2% more, from the polygon); at a reflex corner the two
    /// moved edges meet. A margin of 0 gives the polygon back, and so does a margin too small
    /// for its coordinates to resolve (at most `1e-12` of the largest of them in absolute
    /// value: `1e-6` at a million).
    ///
    /// A non-convex polygon whose notches are narrower than twice the margin would fold over
    /// itself: that is an error ([`GrowError::Folds`]), not a wrong outline.
    ///
    /// ```
    /// use uavplan_geom::{Point, PointLocation, Polygon};
    ///
    /// let square = Polygon::new(vec![
    ///     Point::new(0.0, 0.0),
    ///     Point::new(1.0, 0.0),
    ///     Point::new(1.0, 1.0),
    ///     Point::new(0.0, 1.0),
    /// ])?;
    /// let grown = square.grown(0.25)?;
    /// // Four points round each corner: a quarter turn in steps of 22.5 degrees.
    /// assert_eq!(grown.len(), 16);
    /// assert_eq!(grown.locate(Point::new(1.2, 0.5)), PointLocation::Inside);
    /// assert_eq!(grown.locate(Point::new(1.3, 0.5)), PointLocation::Outside);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn grown(&self, margin: f64) -> Result<Polygon, GrowError> {
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(GrowError::InvalidMargin(margin));
        }
        let scale = self
            .vertices()
            .iter()
            .fold(0.0_f64, |most, v| most.max(v.x.abs()).max(v.y.abs()));
        if margin <= NEGLIGIBLE_MARGIN * scale {
            return Ok(self.clone());
        }
        let n = self.len();
        let direction = |i: usize| -> Vector {
            let (a, b) = (self.vertex(i), self.vertex((i + 1) % n));
            (b - a).normalize()
        };
        // The outward normal of a counter-clockwise edge is its direction turned clockwise.
        let outward = |d: Vector| Vector::new(d.y, -d.x);
        // Per stored vertex, its points of the outline, in order.
        let mut corners: Vec<Vec<Point>> = Vec::with_capacity(n);
        for i in 0..n {
            let (previous, next) = self.neighbours(i);
            let v = self.vertex(i);
            let (d_in, d_out) = (direction((i + n - 1) % n), direction(i));
            let (n_in, n_out) = (outward(d_in), outward(d_out));
            corners.push(match orientation(previous, v, next) {
                Orientation::CounterClockwise => {
                    // Convex: the arc from n_in to n_out, as the sides tangent to the disc at
                    // k + 1 equally spaced angles; consecutive tangents meet at the middle
                    // angles, margin / cos(step / 2) from the corner. The first and last
                    // points lie on the moved edges.
                    let turn = d_in.perp(&d_out).atan2(d_in.dot(&d_out));
                    let k = (turn / MAX_ARC_STEP).ceil().max(1.0);
                    let step = turn / k;
                    let radius = margin / (step / 2.0).cos();
                    let start = n_in.y.atan2(n_in.x);
                    (0..k as usize)
                        .map(|j| {
                            let angle = start + (j as f64 + 0.5) * step;
                            v + radius * Vector::new(angle.cos(), angle.sin())
                        })
                        .collect()
                }
                // Reflex: where the two moved edges meet (the mitre point, which lies
                // margin from both edges' lines).
                Orientation::Clockwise => {
                    vec![v + margin * (n_in + n_out) / (1.0 + n_in.dot(&n_out))]
                }
                // Straight: the vertex moved out.
                Orientation::Collinear => vec![v + margin * n_in],
            });
        }
        // A convex polygon has no notch to close: an outline that fails below is rounding, from
        // a margin that swamps the polygon.
        let failed = if self.is_convex() {
            GrowError::TooLarge(margin)
        } else {
            GrowError::Folds(margin)
        };
        // Each moved edge must still run the way its edge does: where it turns round, a notch
        // has closed.
        for i in 0..n {
            let (Some(&from), Some(&to)) = (corners[i].last(), corners[(i + 1) % n].first()) else {
                unreachable!("every corner gives at least one point");
            };
            if (to - from).dot(&direction(i)) <= 0.0 {
                return Err(failed);
            }
        }
        let outline: Vec<Point> = corners.into_iter().flatten().collect();
        if outline
            .iter()
            .any(|p| !(p.x.is_finite() && p.y.is_finite()))
        {
            return Err(GrowError::TooLarge(margin));
        }
        Polygon::new(outline).map_err(|_| failed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::PointLocation;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    /// An L: a 2 x 2 square without its top right 1 x 1 quarter (one reflex corner, at
    /// (1, 1)).
    fn l_shape() -> Polygon {
        Polygon::new(vec![
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(2.0, 1.0),
            p(1.0, 1.0),
            p(1.0, 2.0),
            p(0.0, 2.0),
        ])
        .unwrap()
    }

    /// A convex polygon has no notch to fold: a margin below its coordinates' resolution gave
    /// `Folds` (1e-20 on a unit square, 1e-12 on a square a million out), and so did one that
    /// swamps it (1e200 on a unit square).
    #[test]
    fn negligible_and_overflowing_margins_are_not_folds() {
        let square = |at: f64, side: f64| {
            Polygon::new(vec![
                Point::new(at, at),
                Point::new(at + side, at),
                Point::new(at + side, at + side),
                Point::new(at, at + side),
            ])
            .unwrap()
        };
        for margin in [1e-20, 1e-100, 1e-300, 1e-13] {
            assert_eq!(
                square(0.0, 1.0).grown(margin),
                Ok(square(0.0, 1.0)),
                "{margin}"
            );
        }
        let far = square(1e6, 100.0);
        assert_eq!(far.grown(1e-12), Ok(far.clone()));
        assert_eq!(far.grown(1e-6), Ok(far.clone()));
        // Just past the negligible: grown for real, 16 vertices.
        assert_eq!(far.grown(1e-5).unwrap().len(), 16);
        assert_eq!(square(0.0, 1.0).grown(1e-11).unwrap().len(), 16);
        assert_eq!(
            square(0.0, 1.0).grown(1e200),
            Err(GrowError::TooLarge(1e200))
        );
        assert_eq!(
            GrowError::TooLarge(1e200).to_string(),
            "a margin of 1e200 is too large beside the polygon for floats to hold the grown outline"
        );
    }

    #[test]
    fn a_convex_corner_becomes_an_arc_and_a_reflex_corner_a_mitre() {
        let grown = l_shape().grown(0.2).unwrap();
        // Five convex corners of 90 degrees, four arc sides each (k = 4, 22.5 degrees), and
        // one mitre point.
        assert_eq!(grown.len(), 5 * 4 + 1);
        let mitre = p(1.2, 1.2);
        assert!(
            grown.vertices().iter().any(|v| (v - mitre).norm() < 1e-12),
            "{:?}",
            grown.vertices()
        );
        // The outline is no nearer than the margin to the L, nor farther than 2% more.
        let l = l_shape();
        for &v in grown.vertices() {
            let d = l.boundary_distance(v);
            assert!(
                d >= 0.2 - 1e-12 && d <= 0.2 / (PI / 16.0).cos() + 1e-12,
                "{v}: {d}"
            );
        }
        assert_eq!(grown.locate(p(1.1, 1.1)), PointLocation::Inside);
        assert_eq!(grown.locate(p(1.3, 1.3)), PointLocation::Outside);
        assert_eq!(grown.locate(p(-0.19, 1.0)), PointLocation::Inside);
        assert_eq!(grown.locate(p(-0.21, 1.0)), PointLocation::Outside);
    }

    #[test]
    fn zero_gives_the_polygon_back_and_bad_margins_are_refused() {
        assert_eq!(l_shape().grown(0.0), Ok(l_shape()));
        for bad in [-0.1, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                l_shape().grown(bad),
                Err(GrowError::InvalidMargin(_))
            ));
        }
        assert_eq!(
            l_shape().grown(-0.1).unwrap_err().to_string(),
            "the margin is -0.1, but it must be finite and >= 0"
        );
    }

    #[test]
    fn a_notch_narrower_than_twice_the_margin_is_an_error() {
        // A U: two 1-wide arms 0.4 apart.
        let u = Polygon::new(vec![
            p(0.0, 0.0),
            p(2.4, 0.0),
            p(2.4, 3.0),
            p(1.4, 3.0),
            p(1.4, 1.0),
            p(1.0, 1.0),
            p(1.0, 3.0),
            p(0.0, 3.0),
        ])
        .unwrap();
        assert!(u.grown(0.19).is_ok());
        // The notch's moved bottom edge would run backwards.
        assert_eq!(u.grown(0.21), Err(GrowError::Folds(0.21)));
        // A U whose arms hook towards each other, leaving a 0.2 gap above a 1-wide notch:
        // every moved edge runs its edge's way, but the hooks' outlines cross.
        let hooked = Polygon::new(vec![
            p(0.0, 0.0),
            p(3.0, 0.0),
            p(3.0, 3.0),
            p(1.6, 3.0),
            p(1.6, 2.8),
            p(2.0, 2.8),
            p(2.0, 1.0),
            p(1.0, 1.0),
            p(1.0, 2.8),
            p(1.4, 2.8),
            p(1.4, 3.0),
            p(0.0, 3.0),
        ])
        .unwrap();
        assert!(hooked.grown(0.09).is_ok());
        assert_eq!(hooked.grown(0.15), Err(GrowError::Folds(0.15)));
    }

    #[test]
    fn a_sharp_convex_corner_gets_more_arc_sides() {
        // A thin triangle: its tip turns by nearly 180 degrees, its base corners by about 90.
        let thin = Polygon::new(vec![p(0.0, 0.0), p(10.0, 0.5), p(0.0, 1.0)]).unwrap();
        let grown = thin.grown(0.1).unwrap();
        // The turns sum to 360 degrees: at least 16 arc sides and at most 16 + 3.
        assert!((16..=19).contains(&grown.len()), "{}", grown.len());
    }
}
