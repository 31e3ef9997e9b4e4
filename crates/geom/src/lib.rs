//! Geometry kernel of uavplan: points, validated polygons, exact predicates and the
//! visibility test that the cost map is built on.
//!
//! Every predicate here is *exact*: orientation tests use Shewchuk's adaptive-precision
//! `orient2d` (the [`robust`] crate), so no tolerance is needed to decide whether a segment
//! touches a corner, runs along an edge or crosses an interior. Exact, that is, for
//! coordinates whose products of differences neither overflow nor underflow a double: beyond
//! about 1e150 or below about 1e-150 in magnitude `orient2d` overflows or underflows, and the
//! answer may be `Collinear` or a wrong sign. The cost map and the mission hold coordinates to
//! [`MAX_COORDINATE`] (1e9), far inside that range. Four tolerances remain, none
//! in a predicate. Two only decide which tests reach the exact predicate, conservatively:
//! broad-phase boxes (see [`aabb::BROAD_PHASE_MARGIN`]) may keep an obstacle they could have
//! culled, never the reverse, and a [`View`] settles a test by slopes only with a margin
//! ([`view::SLOPE_MARGIN`]) far above their rounding. Two belong to constructions, which
//! compute new points and so round: [`within_rounding_outside`] moves a point computed on a
//! side out of the polygon by at most [`ROUNDING_ULPS`] units in the last place, and
//! [`Polygon::grown`] returns the polygon unchanged for a margin below what its coordinates
//! resolve (a relative 1e-12).
//!
//! ```
//! use uavplan_geom::{Obstacles, Point, Polygon};
//!
//! let square = Polygon::new(vec![
//!     Point::new(0.0, 0.0),
//!     Point::new(1.0, 0.0),
//!     Point::new(1.0, 1.0),
//!     Point::new(0.0, 1.0),
//! ])?;
//! let obstacles = Obstacles::new(vec![square]);
//! // Running along an edge is allowed; the diagonal crosses the interior.
//! assert!(obstacles.is_visible(Point::new(0.0, 0.0), Point::new(1.0, 0.0)));
//! assert!(!obstacles.is_visible(Point::new(0.0, 0.0), Point::new(1.0, 1.0)));
//! # Ok::<(), uavplan_geom::PolygonError>(())
//! ```

pub mod aabb;
pub mod bvh;
pub mod clip;
pub mod grow;
pub mod number;
pub mod obstacles;
pub mod polygon;
pub mod predicates;
#[cfg(test)]
mod test_shapes;
pub mod view;
pub mod visibility;

/// How far from the origin a coordinate may be, in metres, for the crates above that bound
/// their input (the cost map, the mission's scenarios): a million kilometres, far beyond any
/// UAV mission, yet far inside where a distance overflows. A distance is the square root of a
/// sum of squares; with every coordinate within +-1e9 (a SAM site's disc corners within about
/// 2e9) those squares stay below 1e20, while a coordinate of 1e299 squares to infinity and a
/// reachable target becomes unreachable. An f64 near 1e9 still resolves about 1e-7 m.
pub const MAX_COORDINATE: f64 = 1e9;

/// Whether `x` and `y` are both within [`MAX_COORDINATE`] of 0 (false for NaN).
pub fn is_within_coordinate_range(x: f64, y: f64) -> bool {
    x.abs() <= MAX_COORDINATE && y.abs() <= MAX_COORDINATE
}

pub use aabb::Aabb;
pub use bvh::Bvh;
pub use grow::GrowError;
pub use number::ShortNumber;
pub use obstacles::Obstacles;
pub use polygon::{PointLocation, Polygon, PolygonError};
pub use predicates::{Orientation, orientation};
pub use view::View;
pub use visibility::{ROUNDING_ULPS, segment_enters_interior, within_rounding_outside};

/// A point of the plane, in world units (metres in the thesis's scenarios).
pub type Point = nalgebra::Point2<f64>;

/// A displacement in the plane.
pub type Vector = nalgebra::Vector2<f64>;
