//! The visibility predicate: does a segment pass through the interior of a polygon?
//!
//! SPEC "Chapter 2": two points see each other when the segment between them does not pass
//! through the interior of any obstacle; touching a corner or running along an edge is
//! allowed. The test below is exact (it only uses exact orientations and coordinate
//! comparisons).
//!
//! Why it is complete: if the open segment `p-q` meets the interior at some point `x`, walk
//! from `x` towards `p` until the boundary is first met, at `y`. Either `y` is `p` itself
//! (then `p` is on the boundary and the segment leaves it inwards, or `p` is inside), or `y`
//! is in the open segment: on an edge's relative interior, where the segment crosses the edge
//! properly, or at a vertex, where the segment leaves the vertex into the interior wedge.
//! Each of these four cases is tested.

use crate::polygon::PointLocation;
use crate::predicates::{Orientation, orientation, strictly_between_collinear};
use crate::{Point, Polygon};

/// Whether the segment `p-q` passes through the open interior of `polygon`.
///
/// A segment that only touches the boundary (a vertex, or along an edge) does not.
/// A degenerate segment (`p == q`) enters the interior when the point is inside.
pub fn segment_enters_interior(p: Point, q: Point, polygon: &Polygon) -> bool {
    if p == q {
        return polygon.contains_strictly(p);
    }
    let vertices = polygon.vertices();
    let n = vertices.len();
    // The side of each vertex of the line `p-q`, each computed once: the side of an edge's
    // end is the side of the next edge's start.
    let first_side = orientation(p, q, vertices[0]);
    let mut side_a = first_side;
    for i in 0..n {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        let side_b = if i + 1 == n {
            first_side
        } else {
            orientation(p, q, b)
        };
        if side_a.sign() * side_b.sign() < 0 {
            let side_p = orientation(a, b, p);
            let side_q = orientation(a, b, q);
            if side_p.sign() * side_q.sign() < 0 {
                // A proper crossing of an edge always enters the interior.
                return true;
            }
        }
        if side_a == Orientation::Collinear
            && strictly_between_collinear(p, q, a)
            && (polygon.points_inward_at_vertex(i, q) || polygon.points_inward_at_vertex(i, p))
        {
            return true;
        }
        side_a = side_b;
    }
    endpoint_enters(p, q, polygon) || endpoint_enters(q, p, polygon)
}

/// Whether the segment, leaving `from` towards `towards`, starts inside the polygon.
fn endpoint_enters(from: Point, towards: Point, polygon: &Polygon) -> bool {
    match polygon.locate(from) {
        PointLocation::Inside => true,
        PointLocation::AtVertex(i) => polygon.points_inward_at_vertex(i, towards),
        PointLocation::OnEdge(i) => polygon.points_inward_at_edge(i, towards),
        PointLocation::Outside => false,
    }
}

/// How many units in the last place [`within_rounding_outside`] looks at, along each axis:
/// a point interpolated on a segment lies within a few of the exact segment.
pub const ROUNDING_ULPS: u32 = 4;

/// `p` if no polygon of `polygons` holds it strictly inside; else a point at most
/// [`ROUNDING_ULPS`] units in the last place from it along each axis that none does, the
/// first by the larger of its two offsets and then their sum, if there is one (`None`: `p`
/// lies deeper inside, or on a seam two polygons share, where no point off the seam is
/// outside both).
///
/// A point on a polygon's side, computed in floating point (a vehicle's position in
/// mid-flight along an edge of the visibility graph), can round a hair inside; this is the
/// one tolerance that takes such a point back out.
///
/// ```
/// use uavplan_geom::{Point, Polygon, within_rounding_outside};
///
/// let triangle = Polygon::new(vec![
///     Point::new(20.0, 20.0),
///     Point::new(80.0, 31.0),
///     Point::new(50.0, 80.0),
/// ])?;
/// // A point interpolated on the side (20, 20)-(80, 31) that rounds inside.
/// let a = Point::new(20.0, 20.0);
/// let on_side = a + (Point::new(80.0, 31.0) - a) * (5.0 / 61.0);
/// assert!(triangle.contains_strictly(on_side));
/// let out = within_rounding_outside(on_side, [&triangle].into_iter()).unwrap();
/// assert!(!triangle.contains_strictly(out) && (out - on_side).norm() < 1e-13);
/// # Ok::<(), uavplan_geom::PolygonError>(())
/// ```
pub fn within_rounding_outside<'a>(
    p: Point,
    polygons: impl Iterator<Item = &'a Polygon> + Clone,
) -> Option<Point> {
    let outside = |q: Point| polygons.clone().all(|o| !o.contains_strictly(q));
    if outside(p) {
        return Some(p);
    }
    let shifted = |x: f64, steps: i32| {
        (0..steps.unsigned_abs()).fold(x, |x, _| {
            if steps > 0 {
                x.next_up()
            } else {
                x.next_down()
            }
        })
    };
    let reach = ROUNDING_ULPS as i32;
    let mut offsets: Vec<(i32, i32)> = (-reach..=reach)
        .flat_map(|dx| (-reach..=reach).map(move |dy| (dx, dy)))
        .filter(|&offset| offset != (0, 0))
        .collect();
    offsets.sort_by_key(|&(dx, dy)| (dx.abs().max(dy.abs()), dx.abs() + dy.abs()));
    offsets
        .into_iter()
        .map(|(dx, dy)| Point::new(shifted(p.x, dx), shifted(p.y, dy)))
        .find(|&q| outside(q))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_shapes::{p, poly, u_shape};

    /// One case: segment, polygon, expected "enters the interior".
    fn check(polygon: &Polygon, a: (f64, f64), b: (f64, f64), enters: bool) {
        let (a, b) = (p(a.0, a.1), p(b.0, b.1));
        assert_eq!(
            segment_enters_interior(a, b, polygon),
            enters,
            "{a:?} -> {b:?}"
        );
        assert_eq!(
            segment_enters_interior(b, a, polygon),
            enters,
            "{b:?} -> {a:?}"
        );
    }

    #[test]
    fn square_cases() {
        let sq = poly(&[(0., 0.), (2., 0.), (2., 2.), (0., 2.)]);
        check(&sq, (-1., 1.), (3., 1.), true); // straight through
        check(&sq, (0., 0.), (2., 2.), true); // diagonal, corner to corner
        check(&sq, (0., 0.), (2., 0.), false); // along an edge
        check(&sq, (-1., 0.), (3., 0.), false); // along an edge, beyond both corners
        check(&sq, (-1., -1.), (3., 3.), true); // through two corners and the interior
        check(&sq, (-1., 1.), (1., 3.), false); // touches the corner (0, 2) only
        check(&sq, (1., 0.), (1., -3.), false); // from an edge outwards
        check(&sq, (1., 0.), (1., 3.), true); // from an edge inwards
        check(&sq, (0.5, 0.5), (1.5, 1.5), true); // wholly inside
        check(&sq, (3., 3.), (4., 5.), false); // far away
        check(&sq, (1., 1.), (1., 1.), true); // a point inside
        check(&sq, (5., 1.), (5., 1.), false); // a point outside
    }

    #[test]
    fn reflex_vertex_cases() {
        let u = u_shape();
        check(&u, (1., 2.), (2., 2.), false); // across the open mouth
        check(&u, (1., 1.), (2., 1.), false); // along the floor of the notch
        check(&u, (0., 1.), (3., 1.), true); // through both arms
        check(&u, (1., 1.), (0., 0.), true); // from a reflex corner into the body
        check(&u, (1., 1.), (1.5, 3.), false); // from a reflex corner out of the notch
        check(&u, (0., 2.), (3., 2.), false); // along both arms' tops and across the mouth
    }
}
