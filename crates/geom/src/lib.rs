//! Geometry kernel of uavplan: points, validated polygons, exact predicates and the
//! visibility test that the cost map is built on.
//!
//! Every predicate here is *exact*: orientation tests use Shewchuk's adaptive-precision
//! `orient2d` (the [`robust`] crate), so no tolerance is needed to decide whether a segment
//! touches a corner, runs along an edge or crosses an interior. The only inexact step is
//! broad-phase culling, which is conservative by construction (see [`aabb::BROAD_PHASE_MARGIN`]):
//! it may keep an obstacle it could have culled, never the reverse.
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
pub mod obstacles;
pub mod polygon;
pub mod predicates;
pub mod visibility;

pub use aabb::Aabb;
pub use bvh::Bvh;
pub use obstacles::Obstacles;
pub use polygon::{PointLocation, Polygon, PolygonError};
pub use predicates::{Orientation, orientation};
pub use visibility::segment_enters_interior;

/// A point of the plane, in world units (metres in the thesis's scenarios).
pub type Point = nalgebra::Point2<f64>;

/// A displacement in the plane.
pub type Vector = nalgebra::Vector2<f64>;
