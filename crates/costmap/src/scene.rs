//! The input of the cost map: a scene of vehicles, targets and obstacles, and its changes.

use uavplan_geom::{Aabb, Point, Polygon};

/// Vehicles, targets and obstacles at one moment, each with its id.
///
/// Every coordinate lies within [`uavplan_geom::MAX_COORDINATE`] (1e9) of the origin, and a
/// vehicle or target outside every obstacle's interior; the graph refuses a scene that breaks
/// either. Paths may touch obstacle corners and run along obstacle edges, so two obstacles
/// that only touch leave a zero-width seam a path may follow, along their shared edge or
/// through a shared corner: to close a wall, let its pieces overlap.
///
/// A scene may have `bounds`, the world's rectangle: the vehicles and targets lie in it
/// (closed), and the corners of obstacles strictly outside it are not nodes, so every path
/// stays in it (a segment between two points of a box stays in the box). An obstacle may reach
/// past the bounds: that closes the border where it does, as overlapping pieces close a wall.
/// One whose side lies on the bounds leaves that side a seam, as touching obstacles do.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Vehicle ids and positions.
    pub vehicles: Vec<(u32, Point)>,
    /// Target ids and positions.
    pub targets: Vec<(u32, Point)>,
    /// Obstacle ids and polygons. Obstacles may touch (leaving a seam, see above) or overlap.
    pub obstacles: Vec<(u32, Polygon)>,
    /// The world's rectangle, if paths must stay in one (see above); `None` for the whole
    /// plane.
    pub bounds: Option<Aabb>,
}

/// One change of the world, as listed in thesis sec. 2.1.
///
/// A target whose position is updated (thesis sec. 2.3, item 2) is a [`WorldChange::RemoveTarget`]
/// followed by a [`WorldChange::PopUpTarget`].
#[derive(Clone, Debug, PartialEq)]
pub enum WorldChange {
    /// A new obstacle is found.
    PopUpObstacle {
        /// Its id, not in use.
        id: u32,
        /// Its shape.
        polygon: Polygon,
    },
    /// An obstacle is not there after all (or a SAM site was cleared).
    RemoveObstacle(u32),
    /// A new target is found.
    PopUpTarget {
        /// Its id, not in use.
        id: u32,
        /// Where it is.
        position: Point,
    },
    /// A target was visited or is not there.
    RemoveTarget(u32),
    /// A vehicle is destroyed or out of contact.
    VehicleLost(u32),
    /// A vehicle has moved.
    VehicleMoved {
        /// The vehicle's id.
        id: u32,
        /// Where it is now.
        position: Point,
    },
}
