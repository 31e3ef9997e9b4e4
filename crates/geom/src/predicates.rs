//! Exact orientation predicate and the collinear helpers built on it.

use crate::Point;

/// On which side of the directed line `a -> b` a third point lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Orientation {
    /// Strictly to the left (a counter-clockwise turn).
    CounterClockwise,
    /// Strictly to the right (a clockwise turn).
    Clockwise,
    /// On the line.
    Collinear,
}

impl Orientation {
    /// `+1`, `-1` or `0`, for sign arithmetic.
    pub fn sign(self) -> i8 {
        match self {
            Orientation::CounterClockwise => 1,
            Orientation::Clockwise => -1,
            Orientation::Collinear => 0,
        }
    }
}

/// The exact orientation of `c` relative to the directed line `a -> b`.
///
/// Uses adaptive-precision arithmetic, so the answer is the true sign of the determinant
/// of the input doubles: no tolerance is involved.
#[inline]
pub fn orientation(a: Point, b: Point, c: Point) -> Orientation {
    let det = robust::orient2d(coord(a), coord(b), coord(c));
    if det > 0.0 {
        Orientation::CounterClockwise
    } else if det < 0.0 {
        Orientation::Clockwise
    } else {
        Orientation::Collinear
    }
}

#[inline]
fn coord(p: Point) -> robust::Coord<f64> {
    robust::Coord { x: p.x, y: p.y }
}

/// For `a`, `b`, `c` known to be collinear: whether `c` lies strictly between `a` and `b`.
///
/// Exact: it compares coordinates only.
pub fn strictly_between_collinear(a: Point, b: Point, c: Point) -> bool {
    if a.x != b.x {
        (a.x < c.x && c.x < b.x) || (b.x < c.x && c.x < a.x)
    } else {
        (a.y < c.y && c.y < b.y) || (b.y < c.y && c.y < a.y)
    }
}

/// Whether the closed segments `a-b` and `c-d` share at least one point. Exact.
pub fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
    let o1 = orientation(a, b, c).sign();
    let o2 = orientation(a, b, d).sign();
    let o3 = orientation(c, d, a).sign();
    let o4 = orientation(c, d, b).sign();
    if o1 * o2 < 0 && o3 * o4 < 0 {
        return true;
    }
    (o1 == 0 && on_closed_collinear(a, b, c))
        || (o2 == 0 && on_closed_collinear(a, b, d))
        || (o3 == 0 && on_closed_collinear(c, d, a))
        || (o4 == 0 && on_closed_collinear(c, d, b))
}

/// For `a`, `b`, `c` known to be collinear: whether `c` lies on the closed segment `a-b`.
pub fn on_closed_collinear(a: Point, b: Point, c: Point) -> bool {
    c == a || c == b || strictly_between_collinear(a, b, c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_shapes::p;

    #[test]
    fn orientation_is_exact_near_degeneracy() {
        // Points that a naive double-precision determinant misclassifies.
        let a = p(0.5, 0.5);
        let b = p(12.0, 12.0);
        let c = p(24.0, 24.0);
        assert_eq!(orientation(a, b, c), Orientation::Collinear);
        let nudged = p(24.0, 24.0 + f64::EPSILON * 16.0);
        assert_eq!(orientation(a, b, nudged), Orientation::CounterClockwise);
    }

    #[test]
    fn crossing_cases() {
        assert!(segments_intersect(
            p(0., 0.),
            p(2., 2.),
            p(0., 2.),
            p(2., 0.)
        ));
        // Touching at an endpoint is an intersection.
        assert!(segments_intersect(
            p(0., 0.),
            p(1., 1.),
            p(1., 1.),
            p(2., 0.)
        ));
        // Collinear overlap.
        assert!(segments_intersect(
            p(0., 0.),
            p(2., 0.),
            p(1., 0.),
            p(3., 0.)
        ));
        assert!(!segments_intersect(
            p(0., 0.),
            p(1., 0.),
            p(2., 0.),
            p(3., 0.)
        ));
        assert!(strictly_between_collinear(p(0., 5.), p(0., 1.), p(0., 3.)));
        assert!(!strictly_between_collinear(p(0., 5.), p(0., 1.), p(0., 5.)));
    }
}
