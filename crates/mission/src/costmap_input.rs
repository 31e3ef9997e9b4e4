//! The scenario seen by the cost map: its initial scene and its events as world changes.

use uavplan_costmap::{Scene, WorldChange};
use uavplan_geom::{Point, Polygon, PolygonError};

use crate::{Event, Obstacle, Scenario};

impl Obstacle {
    /// The obstacle as a validated polygon.
    pub fn polygon(&self) -> Result<Polygon, PolygonError> {
        Polygon::new(self.vertices.iter().map(|v| v.point()).collect())
    }
}

impl Scenario {
    /// What is known at the start, as the cost map's input.
    ///
    /// Call on a validated scenario (the loaders validate): an invalid obstacle polygon is
    /// returned as the error of that obstacle.
    pub fn initial_scene(&self) -> Result<Scene, (u32, PolygonError)> {
        let obstacles = self
            .obstacles
            .iter()
            .map(|o| o.polygon().map(|p| (o.id, p)).map_err(|e| (o.id, e)))
            .collect::<Result<_, _>>()?;
        Ok(Scene {
            vehicles: self
                .vehicles
                .iter()
                .map(|v| (v.id, v.position.point()))
                .collect(),
            targets: self
                .targets
                .iter()
                .map(|t| (t.id, t.position.point()))
                .collect(),
            obstacles,
        })
    }
}

impl Event {
    /// The event as a change of the cost map's world.
    pub fn world_change(&self) -> Result<WorldChange, (u32, PolygonError)> {
        Ok(match self {
            Event::PopUpObstacle(o) => WorldChange::PopUpObstacle {
                id: o.id,
                polygon: o.polygon().map_err(|e| (o.id, e))?,
            },
            Event::RemoveObstacle(id) => WorldChange::RemoveObstacle(*id),
            Event::PopUpTarget(t) => WorldChange::PopUpTarget {
                id: t.id,
                position: t.position.point(),
            },
            Event::RemoveTarget(id) => WorldChange::RemoveTarget(*id),
            Event::VehicleLost(id) => WorldChange::VehicleLost(*id),
            Event::VehicleMoved { id, position } => WorldChange::VehicleMoved {
                id: *id,
                position: Point::new(position.0, position.1),
            },
        })
    }
}

impl Event {
    /// A short label naming the event and its entity, like `PopUpTarget(14)`.
    pub fn label(&self) -> String {
        let id = match self {
            Event::PopUpObstacle(o) => o.id,
            Event::PopUpTarget(t) => t.id,
            Event::RemoveObstacle(id)
            | Event::RemoveTarget(id)
            | Event::VehicleLost(id)
            | Event::VehicleMoved { id, .. } => *id,
        };
        format!("{}({id})", self.kind())
    }
}
