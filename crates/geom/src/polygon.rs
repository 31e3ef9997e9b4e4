//! Simple polygons, validated and stored counter-clockwise, with exact point location.

use crate::predicates::{
    Orientation, on_closed_collinear, orientation, segments_intersect, strictly_between_collinear,
};
use crate::{Aabb, Point, ShortNumber};

/// Why a list of vertices is not a valid obstacle polygon.
///
/// Vertex and edge numbers are 0-based positions in the list as it was given (edge `i` runs
/// from vertex `i` to vertex `i + 1`, wrapping around).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PolygonError {
    /// Fewer than three vertices.
    #[error("a polygon needs at least 3 vertices, this one has {count}")]
    TooFewVertices {
        /// How many vertices were given.
        count: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error(
        "vertex {vertex} has a non-finite coordinate ({}, {})",
        ShortNumber(*.x),
        ShortNumber(*.y)
    )]
    NonFinite {
        /// The vertex at fault.
        vertex: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// Two consecutive vertices coincide, which leaves an edge of zero length. The last and
    /// the first are consecutive too: a ring closed by repeating its first vertex (as GeoJSON
    /// writes it) is refused, with a word on why.
    #[error(
        "vertices {vertex} and {next} coincide, leaving an edge of zero length{}",
        if *next == 0 {
            " (the last vertex joins the first by itself: do not repeat the first at the end)"
        } else {
            ""
        }
    )]
    RepeatedVertex {
        /// The first of the two vertices.
        vertex: usize,
        /// The vertex after it.
        next: usize,
    },
    /// All vertices lie on one line.
    #[error("the polygon has zero area: all its vertices lie on one line")]
    ZeroArea,
    /// Two edges touch or cross somewhere other than at their shared vertex.
    #[error("edges {first} and {second} intersect: the polygon is not simple")]
    SelfIntersecting {
        /// The lower-numbered edge.
        first: usize,
        /// The higher-numbered edge.
        second: usize,
    },
}

/// Where a point lies relative to a polygon.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointLocation {
    /// In the open interior.
    Inside,
    /// At the stored (counter-clockwise) vertex with this index.
    AtVertex(usize),
    /// In the relative interior of the stored edge with this index (from vertex `i` to `i + 1`).
    OnEdge(usize),
    /// In the open exterior.
    Outside,
}

impl PointLocation {
    /// Whether the point is on the boundary (a vertex or an edge).
    pub fn is_on_boundary(self) -> bool {
        matches!(self, PointLocation::AtVertex(_) | PointLocation::OnEdge(_))
    }
}

/// A simple polygon with at least three vertices and non-zero area, stored counter-clockwise.
///
/// Collinear (straight) vertices are allowed; they are never convex corners.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    vertices: Vec<Point>,
    aabb: Aabb,
    /// `true` when the input was clockwise and has been reversed.
    reversed: bool,
}

impl Polygon {
    /// Validates `vertices` and stores them counter-clockwise.
    ///
    /// The check for simplicity compares every pair of edges, so it costs O(V^2) for V
    /// vertices; obstacle polygons are small.
    pub fn new(vertices: Vec<Point>) -> Result<Self, PolygonError> {
        let n = vertices.len();
        if n < 3 {
            return Err(PolygonError::TooFewVertices { count: n });
        }
        if let Some((vertex, p)) = vertices
            .iter()
            .enumerate()
            .find(|(_, p)| !p.x.is_finite() || !p.y.is_finite())
        {
            return Err(PolygonError::NonFinite {
                vertex,
                x: p.x,
                y: p.y,
            });
        }
        for i in 0..n {
            if vertices[i] == vertices[(i + 1) % n] {
                return Err(PolygonError::RepeatedVertex {
                    vertex: i,
                    next: (i + 1) % n,
                });
            }
        }
        let (a, b) = (vertices[0], vertices[1]);
        if vertices
            .iter()
            .all(|&c| orientation(a, b, c) == Orientation::Collinear)
        {
            return Err(PolygonError::ZeroArea);
        }
        check_simple(&vertices)?;
        let reversed = signed_orientation(&vertices) == Orientation::Clockwise;
        let mut vertices = vertices;
        if reversed {
            vertices.reverse();
        }
        let aabb = Aabb::from_points(&vertices);
        Ok(Polygon {
            vertices,
            aabb,
            reversed,
        })
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always `false`: a valid polygon has at least three vertices.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Vertex `i` of the stored list; panics when `i >= len()`, like slice indexing.
    pub fn vertex(&self, i: usize) -> Point {
        self.vertices[i]
    }

    /// The stored index of the vertex given as `input_index` in the list passed to
    /// [`Polygon::new`] (the list is reversed when it was clockwise). Panics when
    /// `input_index >= len()` (it returned the index itself, or wrapped round).
    pub fn stored_index(&self, input_index: usize) -> usize {
        assert!(
            input_index < self.len(),
            "vertex {input_index} is not one of the polygon's {}",
            self.len()
        );
        if self.reversed {
            self.len() - 1 - input_index
        } else {
            input_index
        }
    }

    /// The index in the list passed to [`Polygon::new`] of stored vertex `i`.
    pub fn input_index(&self, stored: usize) -> usize {
        // Reversal is its own inverse.
        self.stored_index(stored)
    }

    /// The vertices before and after stored vertex `i` (panics when `i >= len()`).
    pub fn neighbours(&self, i: usize) -> (Point, Point) {
        let n = self.len();
        (self.vertices[(i + n - 1) % n], self.vertices[(i + 1) % n])
    }

    /// The edges as `(start, end)` pairs, counter-clockwise.
    pub fn edges(&self) -> impl Iterator<Item = (Point, Point)> + '_ {
        let n = self.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }

    /// Axis-aligned bounding box.
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }

    /// Area by the shoelace formula (positive).
    pub fn area(&self) -> f64 {
        let twice: f64 = self
            .edges()
            .map(|(a, b)| a.x * b.y - b.x * a.y)
            .sum::<f64>();
        twice / 2.0
    }

    /// Whether stored vertex `i` is a convex corner: a strict left turn. Only convex corners
    /// can lie on a shortest path that avoids the interior. Panics when `i >= len()`.
    pub fn is_convex_corner(&self, i: usize) -> bool {
        let (prev, next) = self.neighbours(i);
        orientation(prev, self.vertices[i], next) == Orientation::CounterClockwise
    }

    /// Whether the polygon is convex: no vertex is reflex (straight vertices allowed).
    pub fn is_convex(&self) -> bool {
        (0..self.len()).all(|i| {
            let (prev, next) = self.neighbours(i);
            orientation(prev, self.vertices[i], next) != Orientation::Clockwise
        })
    }

    /// Stored indices of the convex corners.
    pub fn convex_corners(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&i| self.is_convex_corner(i))
    }

    /// Exact location of `p`: inside, on a vertex, on an edge, or outside (a point that is
    /// not finite is outside).
    pub fn locate(&self, p: Point) -> PointLocation {
        if !self.aabb.contains(p) {
            return PointLocation::Outside;
        }
        let n = self.len();
        let mut winding = 0i32;
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            if p == a {
                return PointLocation::AtVertex(i);
            }
            let side = orientation(a, b, p);
            if side == Orientation::Collinear && strictly_between_collinear(a, b, p) {
                return PointLocation::OnEdge(i);
            }
            // Winding number with the half-open rule on y (Sunday's algorithm).
            if a.y <= p.y {
                if b.y > p.y && side == Orientation::CounterClockwise {
                    winding += 1;
                }
            } else if b.y <= p.y && side == Orientation::Clockwise {
                winding -= 1;
            }
        }
        if winding != 0 {
            PointLocation::Inside
        } else {
            PointLocation::Outside
        }
    }

    /// Whether `p` lies in the open interior.
    pub fn contains_strictly(&self, p: Point) -> bool {
        self.locate(p) == PointLocation::Inside
    }

    /// The Euclidean distance from `p` to the nearest point of the boundary (0 on it), inside
    /// or out.
    ///
    /// ```
    /// use uavplan_geom::{Point, Polygon};
    ///
    /// let square = Polygon::new(vec![
    ///     Point::new(0.0, 0.0),
    ///     Point::new(4.0, 0.0),
    ///     Point::new(4.0, 4.0),
    ///     Point::new(0.0, 4.0),
    /// ])?;
    /// assert_eq!(square.boundary_distance(Point::new(1.0, 2.0)), 1.0);
    /// assert_eq!(square.boundary_distance(Point::new(7.0, 8.0)), 5.0);
    /// # Ok::<(), uavplan_geom::PolygonError>(())
    /// ```
    pub fn boundary_distance(&self, p: Point) -> f64 {
        self.edges()
            .map(|(a, b)| {
                let ab = b - a;
                // The segment's point nearest p: its parameter along ab, clamped to [0, 1].
                let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
                nalgebra::distance(&p, &(a + ab * t))
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// How far `p` lies from the boundary, negative inside: [`Polygon::boundary_distance`],
    /// negated where the polygon [contains `p` strictly](Polygon::contains_strictly).
    ///
    /// ```
    /// use uavplan_geom::{Point, Polygon};
    ///
    /// let square = Polygon::new(vec![
    ///     Point::new(0.0, 0.0),
    ///     Point::new(4.0, 0.0),
    ///     Point::new(4.0, 4.0),
    ///     Point::new(0.0, 4.0),
    /// ])?;
    /// assert_eq!(square.signed_distance(Point::new(1.0, 2.0)), -1.0);
    /// assert_eq!(square.signed_distance(Point::new(7.0, 8.0)), 5.0);
    /// # Ok::<(), uavplan_geom::PolygonError>(())
    /// ```
    pub fn signed_distance(&self, p: Point) -> f64 {
        let d = self.boundary_distance(p);
        if self.contains_strictly(p) { -d } else { d }
    }

    /// Whether direction `towards - vertex(i)`, leaving stored vertex `i`, points strictly into
    /// the interior (the open angular wedge between the two edges at that vertex).
    pub fn points_inward_at_vertex(&self, i: usize, towards: Point) -> bool {
        let (prev, next) = self.neighbours(i);
        let v = self.vertices[i];
        let left_of_next = orientation(v, next, towards) == Orientation::CounterClockwise;
        let right_of_prev = orientation(v, prev, towards) == Orientation::Clockwise;
        match orientation(prev, v, next) {
            // Convex or straight vertex: the interior wedge is at most a half-plane.
            Orientation::CounterClockwise | Orientation::Collinear => left_of_next && right_of_prev,
            // Reflex vertex: the wedge is wider than a half-plane.
            Orientation::Clockwise => left_of_next || right_of_prev,
        }
    }

    /// Whether direction `towards - p`, leaving a point `p` in the interior of stored edge
    /// `i`, points strictly into the interior.
    pub fn points_inward_at_edge(&self, i: usize, towards: Point) -> bool {
        let a = self.vertices[i];
        let b = self.vertices[(i + 1) % self.len()];
        orientation(a, b, towards) == Orientation::CounterClockwise
    }

    /// The polygon with `f` applied to every vertex, validated again.
    pub fn map_vertices(&self, f: impl Fn(Point) -> Point) -> Result<Polygon, PolygonError> {
        Polygon::new(self.vertices.iter().map(|&p| f(p)).collect())
    }
}

/// Orientation of a simple polygon: the turn at its lowest (then leftmost) vertex.
fn signed_orientation(vertices: &[Point]) -> Orientation {
    let n = vertices.len();
    let lowest = (0..n)
        .min_by(|&i, &j| {
            let (a, b) = (vertices[i], vertices[j]);
            a.y.total_cmp(&b.y).then(a.x.total_cmp(&b.x))
        })
        .unwrap_or(0);
    let prev = vertices[(lowest + n - 1) % n];
    let next = vertices[(lowest + 1) % n];
    orientation(prev, vertices[lowest], next)
}

fn check_simple(vertices: &[Point]) -> Result<(), PolygonError> {
    let n = vertices.len();
    let edge = |i: usize| (vertices[i], vertices[(i + 1) % n]);
    for i in 0..n {
        let (a, b) = edge(i);
        for j in (i + 1)..n {
            let (c, d) = edge(j);
            let adjacent_after = j == i + 1;
            let adjacent_before = i == 0 && j == n - 1;
            let fault = if adjacent_after {
                // Edges a-b and b-d share b: they fold onto each other when d lies back on a-b
                // or a lies on b-d.
                folds(a, b, d)
            } else if adjacent_before {
                // Edges a-b and c-a share a.
                folds(b, a, c)
            } else {
                segments_intersect(a, b, c, d)
            };
            if fault {
                return Err(PolygonError::SelfIntersecting {
                    first: i,
                    second: j,
                });
            }
        }
    }
    Ok(())
}

/// Edges `x-shared` and `shared-y` overlap beyond their shared vertex.
fn folds(x: Point, shared: Point, y: Point) -> bool {
    orientation(x, shared, y) == Orientation::Collinear
        && (on_closed_collinear(shared, x, y) || on_closed_collinear(shared, y, x))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly(points: &[(f64, f64)]) -> Result<Polygon, PolygonError> {
        Polygon::new(points.iter().map(|&(x, y)| Point::new(x, y)).collect())
    }

    #[test]
    fn validation_errors_name_the_fault() {
        assert_eq!(
            poly(&[(0., 0.), (1., 0.)]),
            Err(PolygonError::TooFewVertices { count: 2 })
        );
        assert!(matches!(
            poly(&[(0., 0.), (f64::NAN, 0.), (1., 1.)]),
            Err(PolygonError::NonFinite { vertex: 1, .. })
        ));
        assert_eq!(
            poly(&[(0., 0.), (1., 0.), (1., 0.), (0., 1.)]),
            Err(PolygonError::RepeatedVertex { vertex: 1, next: 2 })
        );
        // A closed ring, the first vertex repeated at the end, is told why.
        let closed = poly(&[(0., 0.), (1., 0.), (1., 1.), (0., 0.)]).unwrap_err();
        assert_eq!(closed, PolygonError::RepeatedVertex { vertex: 3, next: 0 });
        assert_eq!(
            closed.to_string(),
            "vertices 3 and 0 coincide, leaving an edge of zero length (the last vertex joins \
             the first by itself: do not repeat the first at the end)"
        );
        assert_eq!(
            PolygonError::RepeatedVertex { vertex: 1, next: 2 }.to_string(),
            "vertices 1 and 2 coincide, leaving an edge of zero length"
        );
        assert_eq!(
            poly(&[(0., 0.), (1., 1.), (2., 2.)]),
            Err(PolygonError::ZeroArea)
        );
        // A bow tie: edges 0 and 2 cross.
        assert_eq!(
            poly(&[(0., 0.), (1., 1.), (1., 0.), (0., 1.)]),
            Err(PolygonError::SelfIntersecting {
                first: 0,
                second: 2
            })
        );
        // A spike folding back on itself.
        assert!(matches!(
            poly(&[(0., 0.), (2., 0.), (1., 0.), (1., 1.)]),
            Err(PolygonError::SelfIntersecting { .. })
        ));
    }

    /// A vertex the polygon does not have: it returned 99 for a square given
    /// counter-clockwise (and wrapped round for one given clockwise).
    #[test]
    #[should_panic(expected = "vertex 99 is not one of the polygon's 4")]
    fn a_stored_index_of_no_vertex_panics() {
        let square = poly(&[(0., 0.), (1., 0.), (1., 1.), (0., 1.)]).unwrap();
        let _ = square.stored_index(99);
    }

    #[test]
    fn clockwise_input_is_stored_counter_clockwise() {
        let square = poly(&[(0., 0.), (0., 1.), (1., 1.), (1., 0.)]).unwrap();
        assert!(square.area() > 0.0);
        assert_eq!(square.vertex(square.stored_index(1)), Point::new(0., 1.));
        assert_eq!(square.input_index(square.stored_index(3)), 3);
        assert_eq!(square.convex_corners().count(), 4);
    }

    #[test]
    fn reflex_and_straight_vertices_are_not_convex() {
        // An L shape with a straight vertex at (1, 0).
        let l = poly(&[
            (0., 0.),
            (1., 0.),
            (2., 0.),
            (2., 1.),
            (1., 1.),
            (1., 2.),
            (0., 2.),
        ])
        .unwrap();
        let convex: Vec<Point> = l.convex_corners().map(|i| l.vertex(i)).collect();
        assert_eq!(convex.len(), 5);
        assert!(!convex.contains(&Point::new(1., 0.)));
        assert!(!convex.contains(&Point::new(1., 1.)));
    }

    #[test]
    fn locate_distinguishes_interior_boundary_exterior() {
        let square = poly(&[(0., 0.), (2., 0.), (2., 2.), (0., 2.)]).unwrap();
        assert_eq!(square.locate(Point::new(1., 1.)), PointLocation::Inside);
        assert_eq!(
            square.locate(Point::new(0., 0.)),
            PointLocation::AtVertex(0)
        );
        assert_eq!(square.locate(Point::new(1., 0.)), PointLocation::OnEdge(0));
        assert_eq!(square.locate(Point::new(3., 1.)), PointLocation::Outside);
        // A point level with a vertex, outside: the half-open rule must not count it.
        assert_eq!(square.locate(Point::new(-1., 2.)), PointLocation::Outside);
    }

    #[test]
    fn inward_directions_at_vertices() {
        let square = poly(&[(0., 0.), (2., 0.), (2., 2.), (0., 2.)]).unwrap();
        assert!(square.points_inward_at_vertex(0, Point::new(1., 1.)));
        assert!(!square.points_inward_at_vertex(0, Point::new(1., 0.)));
        assert!(!square.points_inward_at_vertex(0, Point::new(-1., -1.)));
        assert!(square.points_inward_at_edge(0, Point::new(1., 1.)));
        assert!(!square.points_inward_at_edge(0, Point::new(5., 0.)));
    }

    #[test]
    fn boundary_distance_to_edges_and_vertices() {
        // An L: the reflex corner (1, 1) and the notch between the arms.
        let l = poly(&[(0., 0.), (2., 0.), (2., 1.), (1., 1.), (1., 2.), (0., 2.)]).unwrap();
        assert_eq!(l.boundary_distance(Point::new(0.5, 0.5)), 0.5);
        assert_eq!(l.boundary_distance(Point::new(1.5, 0.5)), 0.5);
        assert_eq!(l.boundary_distance(Point::new(1., 0.)), 0.);
        assert_eq!(l.boundary_distance(Point::new(5., 0.5)), 3.);
        // In the notch: an edge of the reflex corner, then the corner itself.
        assert_eq!(l.boundary_distance(Point::new(1.5, 1.5)), 0.5);
        assert_eq!(l.boundary_distance(Point::new(2., 2.)), 1.);
        assert_eq!(l.boundary_distance(Point::new(4., 5.)), 18f64.sqrt());
    }
}

#[cfg(test)]
mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The distance is never more than to any vertex, is zero on every edge, and is
        /// reached: some edge has a point exactly that far.
        #[test]
        fn boundary_distance_is_the_nearest_edge_point(
            (w, h) in (0.5f64..20.0, 0.5f64..20.0),
            (x, y) in (-30.0f64..30.0, -30.0f64..30.0),
            along in 0.0f64..1.0,
        ) {
            let rect = Polygon::new(vec![
                Point::new(0.0, 0.0),
                Point::new(w, 0.0),
                Point::new(w, h),
                Point::new(0.0, h),
            ]).unwrap();
            let p = Point::new(x, y);
            let d = rect.boundary_distance(p);
            for &v in rect.vertices() {
                prop_assert!(d <= nalgebra::distance(&p, &v));
            }
            // For a rectangle the distance has a closed form.
            let (dx, dy) = ((x - w / 2.0).abs() - w / 2.0, (y - h / 2.0).abs() - h / 2.0);
            let expected = if dx <= 0.0 && dy <= 0.0 {
                -dx.max(dy)
            } else {
                dx.max(0.0).hypot(dy.max(0.0))
            };
            prop_assert!((d - expected).abs() < 1e-9, "{} against {}", d, expected);
            let on_edge = Point::new(w * along, 0.0);
            prop_assert!(rect.boundary_distance(on_edge) < 1e-12);
        }
    }
}
