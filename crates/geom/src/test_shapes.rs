//! Shapes shared by the unit tests of this crate.

use crate::{Point, Polygon};

/// A point.
pub(crate) fn p(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

/// A valid polygon from coordinates (panics on an invalid one).
pub(crate) fn poly(points: &[(f64, f64)]) -> Polygon {
    Polygon::new(points.iter().map(|&(x, y)| p(x, y)).collect()).expect("a valid test polygon")
}

/// A U opening upwards, 3 wide and 2 high, with its notch from x = 1 to 2 down to y = 1;
/// (1, 1) and (2, 1) are reflex.
pub(crate) fn u_shape() -> Polygon {
    poly(&[
        (0., 0.),
        (3., 0.),
        (3., 2.),
        (2., 2.),
        (2., 1.),
        (1., 1.),
        (1., 2.),
        (0., 2.),
    ])
}
