//! A set of obstacle polygons with a bounding-volume hierarchy for visibility queries.

use crate::{Bvh, Point, Polygon, segment_enters_interior};

/// Obstacles indexed for fast visibility and containment queries.
///
/// Obstacles may touch or overlap each other. Indices are positions in the vector given to
/// [`Obstacles::new`].
#[derive(Clone, Debug, Default)]
pub struct Obstacles {
    polygons: Vec<Polygon>,
    /// By index: whether the polygon is convex.
    convex: Vec<bool>,
    bvh: Bvh,
}

impl Obstacles {
    /// Indexes `polygons`.
    pub fn new(polygons: Vec<Polygon>) -> Obstacles {
        let convex = polygons.iter().map(Polygon::is_convex).collect();
        let mut obstacles = Obstacles {
            polygons,
            convex,
            bvh: Bvh::default(),
        };
        obstacles.rebuild_bvh();
        obstacles
    }

    /// Inserts `polygon` as obstacle number `index`, shifting the later ones up by one, and
    /// re-indexes: the other polygons are kept, not copied.
    ///
    /// # Panics
    /// If `index > self.len()`.
    pub fn insert(&mut self, index: usize, polygon: Polygon) {
        self.convex.insert(index, polygon.is_convex());
        self.polygons.insert(index, polygon);
        self.rebuild_bvh();
    }

    /// Removes obstacle number `index`, shifting the later ones down by one, and re-indexes.
    ///
    /// # Panics
    /// If `index >= self.len()`.
    pub fn remove(&mut self, index: usize) -> Polygon {
        self.convex.remove(index);
        let polygon = self.polygons.remove(index);
        self.rebuild_bvh();
        polygon
    }

    fn rebuild_bvh(&mut self) {
        let boxes: Vec<_> = self.polygons.iter().map(Polygon::aabb).collect();
        self.bvh = Bvh::new(&boxes);
    }

    /// Whether obstacle `index` is convex (panics when `index >= len()`).
    pub fn is_convex(&self, index: usize) -> bool {
        self.convex[index]
    }

    /// The polygons, in index order.
    pub fn polygons(&self) -> &[Polygon] {
        &self.polygons
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.polygons.len()
    }

    /// Whether there is no obstacle.
    pub fn is_empty(&self) -> bool {
        self.polygons.is_empty()
    }

    /// Whether `p` and `q` see each other: the segment between them passes through the
    /// interior of no obstacle. A point that is not finite sees nothing: no exact answer
    /// exists for it, and "visible" would let a path through.
    pub fn is_visible(&self, p: Point, q: Point) -> bool {
        is_finite(p) && is_finite(q) && self.any_blocker(p, q).is_none()
    }

    /// An obstacle whose interior the segment `p-q` passes through, if any: whichever the
    /// search meets first (nearer boxes are tried first, but it need not be the first along
    /// the segment).
    ///
    /// `p` and `q` must be finite (a debug build panics otherwise; see
    /// [`Obstacles::is_visible`], which answers for any point).
    pub fn any_blocker(&self, p: Point, q: Point) -> Option<usize> {
        debug_assert!(
            is_finite(p) && is_finite(q),
            "any_blocker takes finite points, not {p:?} and {q:?}"
        );
        self.any_blocker_but(p, q, &[])
    }

    /// [`Obstacles::any_blocker`], testing no obstacle whose index is in `skip`.
    pub(crate) fn any_blocker_but(&self, p: Point, q: Point, skip: &[usize]) -> Option<usize> {
        let mut blocker = None;
        self.bvh.any_along_segment(p, q, |i| {
            if !skip.contains(&i) && segment_enters_interior(p, q, &self.polygons[i]) {
                blocker = Some(i);
                true
            } else {
                false
            }
        });
        blocker
    }

    /// The obstacles whose open interior contains `p`.
    pub fn containing(&self, p: Point) -> Vec<usize> {
        let mut inside = Vec::new();
        self.bvh.for_each_containing(p, |i| {
            if self.polygons[i].contains_strictly(p) {
                inside.push(i);
            }
        });
        inside.sort_unstable();
        inside
    }
}

/// Whether both coordinates of `p` are finite.
pub(crate) fn is_finite(p: Point) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A NaN or infinite end "saw" straight through a square (the exact predicates have no
    /// answer for it): it sees nothing now, through the view too.
    #[test]
    fn a_point_that_is_not_finite_sees_nothing() {
        let obstacles = Obstacles::new(vec![square(1.0, 0.0, 1.0)]);
        let clear = Point::new(0.0, 5.0);
        for bad in [
            Point::new(f64::NAN, 0.5),
            Point::new(f64::INFINITY, 0.5),
            Point::new(0.0, f64::NEG_INFINITY),
        ] {
            for (p, q) in [(bad, Point::new(5.0, 0.5)), (clear, bad)] {
                assert!(!obstacles.is_visible(p, q), "{p:?} {q:?}");
                assert!(!obstacles.view_from(p).sees(q, &[]), "{p:?} {q:?}");
            }
        }
        assert!(obstacles.is_visible(clear, Point::new(5.0, 5.0)));
    }

    fn square(x: f64, y: f64, side: f64) -> Polygon {
        Polygon::new(vec![
            Point::new(x, y),
            Point::new(x + side, y),
            Point::new(x + side, y + side),
            Point::new(x, y + side),
        ])
        .unwrap()
    }

    #[test]
    fn visibility_agrees_with_testing_every_polygon() {
        let polygons: Vec<Polygon> = (0..25)
            .map(|i| square((i % 5) as f64 * 3.0, (i / 5) as f64 * 3.0, 1.5))
            .collect();
        let obstacles = Obstacles::new(polygons.clone());
        let probes: Vec<Point> = (0..30)
            .map(|i| Point::new((i * 7 % 16) as f64, (i * 11 % 16) as f64 - 0.25))
            .collect();
        for &a in &probes {
            for &b in &probes {
                let brute = polygons
                    .iter()
                    .all(|poly| !segment_enters_interior(a, b, poly));
                assert_eq!(obstacles.is_visible(a, b), brute, "{a:?} {b:?}");
            }
        }
    }

    #[test]
    fn inserting_and_removing_answers_as_a_fresh_index() {
        let mut polygons: Vec<Polygon> = (0..6)
            .map(|i| square((i % 3) as f64 * 3.0, (i / 3) as f64 * 3.0, 1.5))
            .collect();
        let mut obstacles = Obstacles::new(polygons.clone());
        let triangle = Polygon::new(vec![
            Point::new(1.0, 1.0),
            Point::new(4.0, 2.0),
            Point::new(2.0, 5.0),
        ])
        .unwrap();
        let l_shape = Polygon::new(vec![
            Point::new(7.0, 7.0),
            Point::new(9.0, 7.0),
            Point::new(9.0, 8.0),
            Point::new(8.0, 8.0),
            Point::new(8.0, 9.0),
            Point::new(7.0, 9.0),
        ])
        .unwrap();
        let probes: Vec<Point> = (0..20)
            .map(|i| Point::new((i * 7 % 11) as f64 - 0.25, (i * 5 % 11) as f64))
            .collect();
        let same = |obstacles: &Obstacles, polygons: &[Polygon]| {
            let fresh = Obstacles::new(polygons.to_vec());
            assert_eq!(obstacles.polygons(), fresh.polygons());
            for index in 0..polygons.len() {
                assert_eq!(obstacles.is_convex(index), fresh.is_convex(index));
            }
            for &a in &probes {
                assert_eq!(obstacles.containing(a), fresh.containing(a));
                for &b in &probes {
                    assert_eq!(obstacles.any_blocker(a, b), fresh.any_blocker(a, b));
                }
            }
        };
        for (index, polygon) in [(2, triangle), (7, l_shape)] {
            obstacles.insert(index, polygon.clone());
            polygons.insert(index, polygon);
            same(&obstacles, &polygons);
        }
        for index in [0, 6, 3] {
            assert_eq!(obstacles.remove(index), polygons.remove(index));
            same(&obstacles, &polygons);
        }
    }

    #[test]
    fn overlapping_obstacles_and_containment() {
        let obstacles = Obstacles::new(vec![square(0., 0., 2.), square(1., 1., 2.)]);
        assert_eq!(obstacles.containing(Point::new(1.5, 1.5)), vec![0, 1]);
        assert_eq!(obstacles.containing(Point::new(0.5, 0.5)), vec![0]);
        assert!(obstacles.containing(Point::new(2.0, 2.0)).len() == 1);
        // The corner (2, 2) of the first square lies inside the second: it sees nothing
        // through the second square's interior.
        assert!(!obstacles.is_visible(Point::new(2., 2.), Point::new(5., 5.)));
        assert!(Obstacles::default().is_visible(Point::new(0., 0.), Point::new(1., 1.)));
    }
}
