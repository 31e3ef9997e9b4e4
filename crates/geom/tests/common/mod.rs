//! Strategies shared by the property tests: random convex and star-shaped polygons with
//! integer corners.

use proptest::prelude::*;
use uavplan_geom::{Point, Polygon};

/// Convex hull (Andrew's monotone chain) of integer points, counter-clockwise, no collinear
/// points kept.
fn convex_hull(mut points: Vec<(i32, i32)>) -> Vec<(i32, i32)> {
    points.sort_unstable();
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: (i32, i32), a: (i32, i32), b: (i32, i32)| {
        i64::from(a.0 - o.0) * i64::from(b.1 - o.1) - i64::from(a.1 - o.1) * i64::from(b.0 - o.0)
    };
    let mut hull: Vec<(i32, i32)> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(i32, i32)>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

fn to_polygon(points: &[(i32, i32)]) -> Option<Polygon> {
    Polygon::new(
        points
            .iter()
            .map(|&(x, y)| Point::new(f64::from(x), f64::from(y)))
            .collect(),
    )
    .ok()
}

/// A convex polygon with integer corners inside a 40 x 40 box.
pub(crate) fn convex_polygon() -> impl Strategy<Value = Polygon> {
    prop::collection::vec((0i32..40, 0i32..40), 3..12).prop_filter_map("degenerate hull", |pts| {
        let hull = convex_hull(pts);
        if hull.len() >= 3 {
            to_polygon(&hull)
        } else {
            None
        }
    })
}

/// A star-shaped, possibly non-convex polygon around an integer centre.
pub(crate) fn star_polygon() -> impl Strategy<Value = Polygon> {
    ((5i32..35, 5i32..35), prop::collection::vec(1i32..12, 3..10)).prop_filter_map(
        "not simple",
        |((cx, cy), radii)| {
            let n = radii.len();
            let points: Vec<(i32, i32)> = radii
                .iter()
                .enumerate()
                .map(|(i, &r)| {
                    let angle = std::f64::consts::TAU * i as f64 / n as f64;
                    (
                        cx + (f64::from(r) * angle.cos()).round() as i32,
                        cy + (f64::from(r) * angle.sin()).round() as i32,
                    )
                })
                .collect();
            to_polygon(&points)
        },
    )
}
