//! Errors of the cost map: changes that do not fit the current scene.

use crate::NodeKey;
use uavplan_geom::{Aabb, ShortNumber};

/// Why a scene or a change was refused. The graph is left unchanged.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CostmapError {
    /// Two vehicles or two targets share an id, or one update lists a vehicle or target
    /// twice.
    #[error("{0} appears twice")]
    DuplicateNode(NodeKey),
    /// Two obstacles share an id.
    #[error("obstacle {0} appears twice")]
    DuplicateObstacle(u32),
    /// A change names an obstacle that is not in the scene.
    #[error("obstacle {0} is not in the scene")]
    UnknownObstacle(u32),
    /// A change names a vehicle or target that is not in the scene.
    #[error("{0} is not in the scene")]
    UnknownNode(NodeKey),
    /// A vehicle or target would lie strictly inside an obstacle.
    #[error(
        "{node} at ({}, {}) lies inside obstacle {obstacle}",
        ShortNumber(*.x),
        ShortNumber(*.y)
    )]
    InsideObstacle {
        /// The vehicle or target.
        node: NodeKey,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
        /// The obstacle around it.
        obstacle: u32,
    },
    /// A vehicle or target lies farther than [`uavplan_geom::MAX_COORDINATE`] from the origin
    /// along x or y (a distance from it could overflow to "unreachable").
    #[error(
        "{node} at ({}, {}) is too far out: coordinates must be within +-1e9",
        ShortNumber(*.x),
        ShortNumber(*.y)
    )]
    OutOfRange {
        /// The vehicle or target.
        node: NodeKey,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// A vertex of an obstacle lies farther than [`uavplan_geom::MAX_COORDINATE`] from the
    /// origin along x or y.
    #[error(
        "obstacle {obstacle} has a vertex at ({}, {}), too far out: coordinates must be within +-1e9",
        ShortNumber(*.x),
        ShortNumber(*.y)
    )]
    ObstacleOutOfRange {
        /// The obstacle.
        obstacle: u32,
        /// The vertex's x coordinate.
        x: f64,
        /// The vertex's y coordinate.
        y: f64,
    },
    /// A vehicle or target lies outside the scene's bounds.
    #[error(
        "{node} at ({}, {}) lies outside the bounds ({}, {})-({}, {})",
        ShortNumber(*.x),
        ShortNumber(*.y),
        ShortNumber(.bounds.min.x),
        ShortNumber(.bounds.min.y),
        ShortNumber(.bounds.max.x),
        ShortNumber(.bounds.max.y)
    )]
    OutsideBounds {
        /// The vehicle or target.
        node: NodeKey,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
        /// The scene's bounds.
        bounds: Aabb,
    },
    /// The scene's bounds are not a box: a corner not finite or beyond
    /// [`uavplan_geom::MAX_COORDINATE`], or its lower corner above or right of its upper one.
    #[error(
        "the bounds ({}, {})-({}, {}) are not a box within +-1e9 with its lower corner first",
        ShortNumber(.0.min.x),
        ShortNumber(.0.min.y),
        ShortNumber(.0.max.x),
        ShortNumber(.0.max.y)
    )]
    InvalidBounds(Aabb),
    /// A coordinate is NaN or infinite.
    #[error("{node} has a non-finite position ({}, {})", ShortNumber(*.x), ShortNumber(*.y))]
    NonFinite {
        /// The vehicle or target.
        node: NodeKey,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
}
