//! Property tests of `Polygon::grown`: the grown polygon holds every point within the margin
//! of the polygon, its outline lies between the margin and 2% more from it, and a convex
//! polygon always grows.

mod common;

use common::{convex_polygon, star_polygon};
use proptest::prelude::*;
use uavplan_geom::{Point, PointLocation, Polygon};

/// How far `q` is from the polygon: 0 inside, the distance to its boundary outside.
fn distance(polygon: &Polygon, q: Point) -> f64 {
    polygon.signed_distance(q).max(0.0)
}

fn check(polygon: &Polygon, margin: f64, probes: &[(f64, f64)]) -> Result<(), TestCaseError> {
    let grown = match polygon.grown(margin) {
        Ok(grown) => grown,
        Err(error) => {
            prop_assert!(
                !polygon.is_convex(),
                "a convex polygon did not grow: {error}"
            );
            return Ok(());
        }
    };
    let slack = 1e-9 * (1.0 + margin);
    for &v in grown.vertices() {
        let d = distance(polygon, v);
        prop_assert!(
            d >= margin - slack && d <= margin / (std::f64::consts::PI / 16.0).cos() + slack,
            "grown vertex {v} is {d} from the polygon, margin {margin}"
        );
    }
    for &v in polygon.vertices() {
        prop_assert_eq!(grown.locate(v), PointLocation::Inside);
    }
    // Random points, and points just inside the margin round every corner (the arcs).
    let round_corners = polygon.vertices().iter().flat_map(|&v| {
        (0..16).map(move |k| {
            let angle = std::f64::consts::TAU * f64::from(k) / 16.0;
            v + 0.999 * margin * uavplan_geom::Vector::new(angle.cos(), angle.sin())
        })
    });
    for q in probes
        .iter()
        .map(|&(x, y)| Point::new(x, y))
        .chain(round_corners)
    {
        if distance(polygon, q) < margin - slack {
            prop_assert!(
                grown.locate(q) != PointLocation::Outside,
                "{q} is {} from the polygon, margin {margin}, but outside the grown one",
                distance(polygon, q)
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn a_convex_polygon_grown_holds_its_margin(
        polygon in convex_polygon(),
        margin in 0.01f64..5.0,
        probes in prop::collection::vec((-6.0f64..46.0, -6.0f64..46.0), 200),
    ) {
        check(&polygon, margin, &probes)?;
    }

    #[test]
    fn a_star_polygon_grown_holds_its_margin_or_folds(
        polygon in star_polygon(),
        margin in 0.01f64..3.0,
        probes in prop::collection::vec((-6.0f64..46.0, -6.0f64..46.0), 200),
    ) {
        check(&polygon, margin, &probes)?;
    }
}
