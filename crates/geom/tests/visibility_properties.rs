//! Property tests of the visibility predicate: symmetry, edges, diagonals, and invariance
//! under translation and scaling by powers of two.

mod common;

use common::{convex_polygon, star_polygon};
use proptest::prelude::*;
use uavplan_geom::{
    Obstacles, Point, Polygon, ROUNDING_ULPS, segment_enters_interior, within_rounding_outside,
};

fn scene() -> impl Strategy<Value = Vec<Polygon>> {
    prop::collection::vec(prop_oneof![convex_polygon(), star_polygon()], 1..6)
}

/// Probe points: integer points and, to hit corners and edges, polygon vertices.
fn probes(polygons: &[Polygon], seeds: &[(i32, i32)]) -> Vec<Point> {
    let mut points: Vec<Point> = seeds
        .iter()
        .map(|&(x, y)| Point::new(f64::from(x), f64::from(y)))
        .collect();
    for poly in polygons {
        points.extend(poly.vertices().iter().copied());
    }
    points
}

fn transform(polygons: &[Polygon], f: impl Fn(Point) -> Point + Copy) -> Vec<Polygon> {
    polygons
        .iter()
        .map(|p| {
            p.map_vertices(f)
                .expect("exact transforms keep polygons valid")
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn visibility_is_symmetric(
        polygons in scene(),
        seeds in prop::collection::vec((-2i32..42, -2i32..42), 2..8),
    ) {
        let obstacles = Obstacles::new(polygons.clone());
        let points = probes(&polygons, &seeds);
        for &a in &points {
            for &b in &points {
                prop_assert_eq!(obstacles.is_visible(a, b), obstacles.is_visible(b, a));
            }
        }
    }

    /// A view answers every test exactly as the plain test does, from integer points,
    /// corners and points on edges (the degenerate cases the margins must hand on), and
    /// from points at awkward fractions.
    #[test]
    fn a_view_agrees_with_the_plain_test(
        polygons in scene(),
        seeds in prop::collection::vec((-2i32..42, -2i32..42), 2..8),
        fractions in prop::collection::vec((-20.0f64..440.0, -20.0f64..440.0), 0..4),
    ) {
        let obstacles = Obstacles::new(polygons.clone());
        let mut points = probes(&polygons, &seeds);
        for polygon in &polygons {
            points.extend(polygon.edges().map(|(a, b)| Point::from((a.coords + b.coords) / 2.0)));
        }
        points.extend(fractions.iter().map(|&(x, y)| Point::new(x / 10.0, y / 10.0)));
        for &a in &points {
            let view = obstacles.view_from(a);
            for &b in &points {
                prop_assert_eq!(view.sees(b, &[]), obstacles.is_visible(a, b), "{:?} -> {:?}", a, b);
            }
        }
    }

    #[test]
    fn points_of_one_convex_edge_see_each_other(
        polygon in convex_polygon(),
        edge in any::<prop::sample::Index>(),
        s in 0u32..=8,
        t in 0u32..=8,
    ) {
        let i = edge.index(polygon.len());
        let a = polygon.vertex(i);
        let b = polygon.vertex((i + 1) % polygon.len());
        // Eighths of an integer edge are exact in binary floating point.
        let at = |k: u32| a + (b - a) * (f64::from(k) / 8.0);
        prop_assert!(!segment_enters_interior(at(s), at(t), &polygon));
    }

    #[test]
    fn diagonals_of_a_convex_polygon_are_blocked(
        polygon in convex_polygon(),
        first in any::<prop::sample::Index>(),
        gap in any::<prop::sample::Index>(),
    ) {
        let n = polygon.len();
        prop_assume!(n >= 4);
        let i = first.index(n);
        // A non-adjacent vertex: 2 ..= n - 2 steps ahead.
        let j = (i + 2 + gap.index(n - 3)) % n;
        prop_assert!(segment_enters_interior(polygon.vertex(i), polygon.vertex(j), &polygon));
        let obstacles = Obstacles::new(vec![polygon.clone()]);
        prop_assert!(!obstacles.is_visible(polygon.vertex(i), polygon.vertex(j)));
    }

    #[test]
    fn visibility_is_invariant_under_translation_and_power_of_two_scaling(
        polygons in scene(),
        seeds in prop::collection::vec((-2i32..42, -2i32..42), 2..6),
        (dx, dy) in (-1000i32..1000, -1000i32..1000),
        exponent in -20i32..20,
    ) {
        let original = Obstacles::new(polygons.clone());
        let shift = nalgebra::Vector2::new(f64::from(dx), f64::from(dy));
        let scale = 2f64.powi(exponent);
        let moved = |p: Point| p + shift;
        let scaled = move |p: Point| Point::new(p.x * scale, p.y * scale);
        let translated = Obstacles::new(transform(&polygons, moved));
        let rescaled = Obstacles::new(transform(&polygons, scaled));
        let points = probes(&polygons, &seeds);
        for &a in &points {
            for &b in &points {
                let seen = original.is_visible(a, b);
                prop_assert_eq!(translated.is_visible(moved(a), moved(b)), seen);
                prop_assert_eq!(rescaled.is_visible(scaled(a), scaled(b)), seen);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// A point interpolated on a side of one convex polygon is taken outside it within
    /// rounding, and what `within_rounding_outside` returns is always outside every polygon
    /// and within [`ROUNDING_ULPS`] of the point along each axis.
    #[test]
    fn a_point_rounded_on_a_side_is_taken_out_within_rounding(
        polygon in convex_polygon(),
        side in 0usize..16,
        t in 0.0f64..1.0,
        others in scene(),
    ) {
        let n = polygon.len();
        let (a, b) = (polygon.vertex(side % n), polygon.vertex((side + 1) % n));
        let p = a + (b - a) * t;
        let free = within_rounding_outside(p, std::iter::once(&polygon));
        prop_assert!(free.is_some(), "{p:?} on {a:?}-{b:?}");
        let within = |q: Point| {
            let ulps = |x: f64, y: f64| {
                let (lo, hi) = if x <= y { (x, y) } else { (y, x) };
                let mut steps = 0;
                let mut z = lo;
                while z < hi && steps <= ROUNDING_ULPS {
                    z = z.next_up();
                    steps += 1;
                }
                steps
            };
            ulps(q.x, p.x) <= ROUNDING_ULPS && ulps(q.y, p.y) <= ROUNDING_ULPS
        };
        let all: Vec<&Polygon> = others.iter().chain(std::iter::once(&polygon)).collect();
        if let Some(q) = within_rounding_outside(p, all.iter().copied()) {
            prop_assert!(all.iter().all(|o| !o.contains_strictly(q)));
            prop_assert!(within(q));
        }
    }
}
