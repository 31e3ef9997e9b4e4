//! How much of a segment lies inside a polygon: the measure that turns an uncertainty region
//! into the variance of the arcs that cross it.

use crate::{Point, Polygon};

impl Polygon {
    /// The length of the part of segment `a`-`b` that lies in the polygon's open interior.
    ///
    /// The segment is cut at every point where it meets the boundary; each piece is wholly
    /// inside, wholly outside, or runs along an edge, and its midpoint says which. A piece
    /// along an edge is not inside, so a path that skirts a region gathers none of it. Works
    /// for non-convex polygons, where a segment may enter and leave several times.
    ///
    /// ```
    /// use uavplan_geom::{Point, Polygon};
    ///
    /// let square = Polygon::new(vec![
    ///     Point::new(0.0, 0.0),
    ///     Point::new(2.0, 0.0),
    ///     Point::new(2.0, 2.0),
    ///     Point::new(0.0, 2.0),
    /// ])?;
    /// let inside = square.length_inside(Point::new(-1.0, 1.0), Point::new(3.0, 1.0));
    /// assert!((inside - 2.0).abs() < 1e-12);
    /// # Ok::<(), uavplan_geom::PolygonError>(())
    /// ```
    pub fn length_inside(&self, a: Point, b: Point) -> f64 {
        let length = (b - a).norm();
        if length == 0.0 || !self.aabb().may_intersect_segment(a, b) {
            return 0.0;
        }
        let mut cuts = vec![0.0, 1.0];
        let direction = b - a;
        for (p, q) in self.edges() {
            let edge = q - p;
            let denominator = direction.perp(&edge);
            let offset = p - a;
            if denominator != 0.0 {
                let t = offset.perp(&edge) / denominator;
                let u = offset.perp(&direction) / denominator;
                if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
                    cuts.push(t);
                }
            } else if offset.perp(&direction) == 0.0 {
                // Collinear: the edge's end points cut the segment where they lie on it.
                let squared = direction.norm_squared();
                for end in [p, q] {
                    let t = (end - a).dot(&direction) / squared;
                    if (0.0..=1.0).contains(&t) {
                        cuts.push(t);
                    }
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        cuts.windows(2)
            .filter(|w| w[1] > w[0])
            .filter(|w| self.contains_strictly(a + direction * (0.5 * (w[0] + w[1]))))
            .map(|w| (w[1] - w[0]) * length)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use crate::test_shapes::{p, poly as polygon};
    use proptest::prelude::*;

    fn assert_close(found: f64, expected: f64) {
        assert!((found - expected).abs() < 1e-12, "{found} != {expected}");
    }

    #[test]
    fn square() {
        let square = polygon(&[(0., 0.), (2., 0.), (2., 2.), (0., 2.)]);
        // Through, half in, wholly in, outside, along an edge, through a corner only.
        assert_close(square.length_inside(p(-1., 1.), p(3., 1.)), 2.0);
        assert_close(square.length_inside(p(1., 1.), p(3., 1.)), 1.0);
        assert_close(square.length_inside(p(0.5, 0.5), p(1.5, 0.5)), 1.0);
        assert_close(square.length_inside(p(3., 0.), p(3., 2.)), 0.0);
        assert_close(square.length_inside(p(-1., 0.), p(3., 0.)), 0.0);
        assert_close(square.length_inside(p(1., 3.), p(3., 1.)), 0.0);
        assert_close(square.length_inside(p(1., 1.), p(1., 1.)), 0.0);
        let diagonal = square.length_inside(p(-1., -1.), p(3., 3.));
        assert!((diagonal - 8f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn non_convex_polygon_is_entered_twice() {
        // A U open at the top: the horizontal line y = 3 crosses both arms.
        let u = polygon(&[
            (0., 0.),
            (5., 0.),
            (5., 4.),
            (4., 4.),
            (4., 1.),
            (1., 1.),
            (1., 4.),
            (0., 4.),
        ]);
        assert_close(u.length_inside(p(-1., 3.), p(6., 3.)), 2.0);
        // Along the inner edge y = 1 between the arms: on the boundary, not inside.
        assert_close(u.length_inside(p(1., 1.), p(4., 1.)), 0.0);
        // Through the corner of an arm and on along the arm's top.
        assert_close(u.length_inside(p(-1., 4.), p(6., 4.)), 0.0);
    }

    proptest! {
        /// Splitting a segment anywhere splits its inside length: the measure is additive.
        #[test]
        fn additive_under_subdivision(
            ax in -3.0..6.0f64, ay in -3.0..6.0f64,
            bx in -3.0..6.0f64, by in -3.0..6.0f64,
            s in 0.0..1.0f64,
        ) {
            let u = polygon(&[(0., 0.), (5., 0.), (5., 4.), (4., 4.), (4., 1.), (1., 1.), (1., 4.), (0., 4.)]);
            let (a, b) = (p(ax, ay), p(bx, by));
            let m = a + (b - a) * s;
            let whole = u.length_inside(a, b);
            let parts = u.length_inside(a, m) + u.length_inside(m, b);
            prop_assert!((whole - parts).abs() < 1e-9, "{whole} vs {parts}");
            prop_assert!(whole >= 0.0 && whole <= (b - a).norm() + 1e-12);
        }

        /// Inside a convex polygon the inside length of a chord between two interior points
        /// is its whole length.
        #[test]
        fn chords_of_a_convex_polygon_are_inside(
            ax in 0.01..1.99f64, ay in 0.01..1.99f64,
            bx in 0.01..1.99f64, by in 0.01..1.99f64,
        ) {
            let square = polygon(&[(0., 0.), (2., 0.), (2., 2.), (0., 2.)]);
            let (a, b) = (p(ax, ay), p(bx, by));
            prop_assert!((square.length_inside(a, b) - (b - a).norm()).abs() < 1e-12);
        }
    }
}
