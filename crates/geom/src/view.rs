//! The obstacles as one point sees them: many visibility tests from the same point.
//!
//! A [`View`] is made once per viewpoint `p` ([`Obstacles::view_from`]). For each obstacle
//! whose bounding box does not hold `p`, it keeps the *cone* the obstacle fills as seen from
//! `p`: an axis that separates `p` from the box, the near and far faces of the box across
//! that axis, and the least and greatest slope, relative to the axis, of the obstacle's
//! vertices. A segment `p-q` is then settled against that obstacle with a few comparisons:
//!
//! - `q` is not past the box's near face: the segment stays on `p`'s side of the box and
//!   cannot enter the obstacle (an exact comparison of coordinates);
//! - the slope of `q` lies outside the cone's, by more than a relative margin that bounds
//!   the rounding of the slopes: the ray from `p` through `q` misses the convex hull of the
//!   vertices, so the segment misses the obstacle;
//! - for a convex obstacle, the slope of `q` lies strictly inside the cone (by the same
//!   margin) and `q` is past the box's far face: the ray runs through the obstacle's interior
//!   (every direction strictly inside the cone of a convex body does) and the segment covers
//!   all of the ray's part in it, so the obstacle blocks.
//!
//! Anything else (a slope within the margin of the cone's edge, `q` between the faces, a
//! non-convex obstacle inside its cone, or `p` within the obstacle's box) goes to the exact
//! test, [`segment_enters_interior`]. Every answer is therefore the exact one of
//! [`Obstacles::is_visible`]: the margin only decides which pairs the exact test sees.
//! From a vehicle or target, most of a scene's obstacles are settled by the comparisons.
//!
//! The cones cost O(V) to make and a test looks at every one, where the bounding-volume
//! hierarchy behind [`Obstacles::is_visible`] looks only at the obstacles along the segment.
//! So a scene of more than [`MAX_CONES`] obstacles gets no cones: its view tests through the
//! hierarchy (`cargo xtask bench costmap`: the cones win up to 50 obstacles and lose from 100,
//! see `docs/performance.md`).

use crate::obstacles::is_finite;
use crate::{Obstacles, Point, Polygon, Vector, segment_enters_interior};

/// Relative margin on slopes, far above their rounding error (a few units in the last
/// place; see the module docs). Like [`crate::aabb::BROAD_PHASE_MARGIN`] it only decides
/// which tests the exact predicate sees.
pub const SLOPE_MARGIN: f64 = 1e-12;

/// The most obstacles a [`View`] keeps cones for; with more, it tests through the
/// bounding-volume hierarchy.
pub const MAX_CONES: usize = 48;

/// What one viewpoint knows of every obstacle, for [`View::sees`].
#[derive(Clone, Debug)]
pub struct View<'a> {
    obstacles: &'a Obstacles,
    from: Point,
    /// Whether `from` is finite: a viewpoint that is not sees nothing.
    from_is_finite: bool,
    /// One per obstacle, in index order (`None` when the viewpoint lies in the obstacle's
    /// closed bounding box: every segment that may cross the box is tested exactly); none at
    /// all when there are more than [`MAX_CONES`] obstacles.
    cones: Vec<Option<Cone>>,
}

/// An obstacle as the viewpoint sees it.
#[derive(Clone, Copy, Debug)]
struct Cone {
    /// The separating axis: 0 for x, 1 for y.
    axis: usize,
    /// `+1` when the obstacle lies on the side of larger coordinates along the axis.
    sign: f64,
    /// The signed coordinate (`sign * x` or `sign * y`) of the box's near and far faces.
    near: f64,
    far: f64,
    /// The least and greatest slope of the vertices in the axis frame.
    slope_min: f64,
    slope_max: f64,
    convex: bool,
}

/// How a cone settles one segment.
enum Verdict {
    Clear,
    Blocked,
    Unsure,
}

impl Obstacles {
    /// Prepares the visibility tests from `from` to many points: O(V) for V obstacle
    /// vertices, after which most tests are settled with a few comparisons per obstacle.
    ///
    /// ```
    /// use uavplan_geom::{Obstacles, Point, Polygon};
    ///
    /// let square = Polygon::new(vec![
    ///     Point::new(2.0, -1.0),
    ///     Point::new(4.0, -1.0),
    ///     Point::new(4.0, 1.0),
    ///     Point::new(2.0, 1.0),
    /// ])?;
    /// let obstacles = Obstacles::new(vec![square]);
    /// let view = obstacles.view_from(Point::new(0.0, 0.0));
    /// assert!(!view.sees(Point::new(6.0, 0.0), &[])); // straight through the square
    /// assert!(view.sees(Point::new(6.0, 3.0), &[])); // above it
    /// assert!(view.sees(Point::new(4.0, 2.0), &[])); // past its corner (2, 1)
    /// # Ok::<(), uavplan_geom::PolygonError>(())
    /// ```
    pub fn view_from(&self, from: Point) -> View<'_> {
        let cones = if self.len() <= MAX_CONES {
            self.polygons()
                .iter()
                .enumerate()
                .map(|(index, polygon)| Cone::of(polygon, self.is_convex(index), from))
                .collect()
        } else {
            Vec::new()
        };
        View {
            obstacles: self,
            from,
            from_is_finite: is_finite(from),
            cones,
        }
    }
}

impl View<'_> {
    /// Whether the viewpoint sees `q`, testing no obstacle whose index is in `skip`: with an
    /// empty `skip`, exactly [`Obstacles::is_visible`]`(from, q)`.
    ///
    /// `skip` is for a caller that knows the segment cannot enter some obstacles, such as
    /// the cost map, whose edges are tangent at every corner they meet: a line through a
    /// corner of a convex obstacle that leaves both its neighbours on one side supports the
    /// obstacle, so the segment cannot enter it.
    ///
    /// A viewpoint or `q` that is not finite sees nothing (as [`Obstacles::is_visible`]).
    pub fn sees(&self, q: Point, skip: &[usize]) -> bool {
        if !(self.from_is_finite && is_finite(q)) {
            return false;
        }
        if self.cones.len() < self.obstacles.len() {
            return self.obstacles.any_blocker_but(self.from, q, skip).is_none();
        }
        let d = q - self.from;
        for (index, cone) in self.cones.iter().enumerate() {
            let verdict = cone
                .as_ref()
                .map_or(Verdict::Unsure, |cone| cone.verdict(q, d));
            match verdict {
                Verdict::Clear => {}
                Verdict::Blocked => {
                    if !skip.contains(&index) {
                        return false;
                    }
                }
                Verdict::Unsure => {
                    if !skip.contains(&index)
                        && segment_enters_interior(self.from, q, &self.obstacles.polygons()[index])
                    {
                        return false;
                    }
                }
            }
        }
        true
    }
}

impl Cone {
    /// The cone of `polygon` from `from`; `None` when `from` lies in its closed box.
    fn of(polygon: &Polygon, convex: bool, from: Point) -> Option<Cone> {
        let aabb = polygon.aabb();
        // The separating axis with the widest gap, for the best-conditioned slopes.
        let gaps = [
            (aabb.min.x - from.x, 0, 1.0, aabb.min.x, aabb.max.x),
            (from.x - aabb.max.x, 0, -1.0, aabb.max.x, aabb.min.x),
            (aabb.min.y - from.y, 1, 1.0, aabb.min.y, aabb.max.y),
            (from.y - aabb.max.y, 1, -1.0, aabb.max.y, aabb.min.y),
        ];
        let widest = gaps
            .into_iter()
            .filter(|g| g.0 > 0.0)
            .max_by(|a, b| a.0.total_cmp(&b.0));
        let (_, axis, sign, near, far) = widest?;
        let mut slope_min = f64::INFINITY;
        let mut slope_max = f64::NEG_INFINITY;
        for &v in polygon.vertices() {
            let (along, across) = frame(axis, sign, v - from);
            let slope = across / along;
            slope_min = slope_min.min(slope);
            slope_max = slope_max.max(slope);
        }
        Some(Cone {
            axis,
            sign,
            near: sign * near,
            far: sign * far,
            slope_min,
            slope_max,
            convex,
        })
    }

    fn verdict(&self, q: Point, d: Vector) -> Verdict {
        let axis = self.axis;
        let coordinate = self.sign * q[axis];
        if coordinate <= self.near {
            return Verdict::Clear;
        }
        // `q` is past the near face, so `along` > 0.
        let (along, across) = frame(axis, self.sign, d);
        let slope = across / along;
        let below = slope - self.slope_min;
        let above = self.slope_max - slope;
        let margin_min = SLOPE_MARGIN * (slope.abs() + self.slope_min.abs()) + f64::MIN_POSITIVE;
        let margin_max = SLOPE_MARGIN * (slope.abs() + self.slope_max.abs()) + f64::MIN_POSITIVE;
        if below < -margin_min || above < -margin_max {
            Verdict::Clear
        } else if self.convex && below > margin_min && above > margin_max && coordinate > self.far {
            Verdict::Blocked
        } else {
            Verdict::Unsure
        }
    }
}

/// `d` in the frame of a separating axis: the component along the axis (towards the
/// obstacle) and across it (a quarter turn counter-clockwise of the axis). Only negations
/// and swaps, so exact.
fn frame(axis: usize, sign: f64, d: Vector) -> (f64, f64) {
    if axis == 0 {
        (sign * d.x, sign * d.y)
    } else {
        (sign * d.y, -sign * d.x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_shapes::{p, poly, u_shape};

    /// Every probe against every probe, as viewpoint and as target.
    fn agrees_everywhere(obstacles: &Obstacles, probes: &[Point]) {
        for &a in probes {
            let view = obstacles.view_from(a);
            for &b in probes {
                assert_eq!(
                    view.sees(b, &[]),
                    obstacles.is_visible(a, b),
                    "{a:?} -> {b:?}"
                );
            }
        }
    }

    /// Points on a grid that hits the squares' corners, edges and diagonals exactly.
    fn grid() -> Vec<Point> {
        (0..13)
            .flat_map(|i| (0..13).map(move |j| p(i as f64 * 0.5 - 1.0, j as f64 * 0.5 - 1.0)))
            .collect()
    }

    #[test]
    fn agrees_with_the_exact_test_on_degenerate_alignments() {
        let obstacles = Obstacles::new(vec![
            poly(&[(0., 0.), (2., 0.), (2., 2.), (0., 2.)]),
            poly(&[(3., 1.), (4., 1.), (4., 4.), (3., 4.)]),
            // Overlaps the first square.
            poly(&[(1., 1.), (2.5, 1.5), (1.5, 2.5)]),
        ]);
        agrees_everywhere(&obstacles, &grid());
    }

    #[test]
    fn agrees_with_the_exact_test_for_a_non_convex_obstacle() {
        // A U opening upwards: inside its cone, a ray may pass through the notch.
        let u = u_shape();
        assert!(!u.is_convex());
        let obstacles = Obstacles::new(vec![u]);
        agrees_everywhere(&obstacles, &grid());
        // From far above, straight down into the notch: clear to its floor.
        let view = obstacles.view_from(p(1.5, 10.0));
        assert!(view.sees(p(1.5, 1.0), &[]));
        assert!(!view.sees(p(1.5, -1.0), &[]));
    }

    #[test]
    fn a_view_of_many_obstacles_agrees_too() {
        // More obstacles than get cones: the view tests through the hierarchy.
        let squares: Vec<Polygon> = (0..=MAX_CONES)
            .map(|i| {
                let (x, y) = ((i % 7) as f64 * 1.5, (i / 7) as f64 * 1.5);
                poly(&[(x, y), (x + 1., y), (x + 1., y + 1.), (x, y + 1.)])
            })
            .collect();
        let obstacles = Obstacles::new(squares);
        assert!(obstacles.view_from(p(0., 0.)).cones.is_empty());
        agrees_everywhere(&obstacles, &grid());
        // Skipping still skips.
        let view = obstacles.view_from(p(-0.5, 0.5));
        assert!(!view.sees(p(1.25, 0.5), &[]));
        assert!(view.sees(p(1.25, 0.5), &[0]));
    }

    #[test]
    fn skipped_obstacles_are_not_tested() {
        let obstacles = Obstacles::new(vec![poly(&[(1., -1.), (2., -1.), (2., 1.), (1., 1.)])]);
        let view = obstacles.view_from(p(0., 0.));
        assert!(!view.sees(p(3., 0.), &[]));
        assert!(view.sees(p(3., 0.), &[0]));
        // Unsure cases are skipped too: the far corner, through the interior.
        assert!(!view.sees(p(2., 0.5), &[]));
        assert!(view.sees(p(2., 0.5), &[0]));
    }
}
