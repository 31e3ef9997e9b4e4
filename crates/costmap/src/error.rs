//! Errors of the cost map: changes that do not fit the current scene.

use crate::NodeKey;
use uavplan_geom::ShortNumber;

/// Why a scene or a change was refused. The graph is left unchanged.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CostmapError {
    /// Two vehicles, two targets or two obstacles share an id.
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
