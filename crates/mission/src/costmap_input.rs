//! The scenario seen by the planner: its initial scene and its events as the cost map's world
//! changes, and the areas it fears and those it keeps out of, for pictures.

use uavplan_costmap::{Scene, WorldChange};
use uavplan_geom::{Point, Polygon, PolygonError};

use crate::{Event, Obstacle, Position, SamRisk, SamSite, Scenario, UncertaintyRegion};

impl Obstacle {
    /// The obstacle as a validated polygon.
    pub fn polygon(&self) -> Result<Polygon, PolygonError> {
        Polygon::new(self.vertices.iter().map(|v| v.point()).collect())
    }
}

impl UncertaintyRegion {
    /// The region as a validated polygon.
    pub fn polygon(&self) -> Result<Polygon, PolygonError> {
        Polygon::new(self.vertices.iter().map(|v| v.point()).collect())
    }
}

impl SamSite {
    /// How many sides the polygon of a SAM site's disc has.
    pub const POLYGON_SIDES: usize = 16;

    /// The vertices of the regular polygon that the planner uses for the disc: 16 sides,
    /// circumscribed about the circle (its edges touch it), so that it covers the whole disc.
    pub fn vertices(&self) -> Vec<Position> {
        let n = Self::POLYGON_SIDES;
        let step = std::f64::consts::TAU / n as f64;
        let circumradius = self.radius / (step / 2.0).cos();
        (0..n)
            .map(|k| {
                let angle = step * k as f64;
                Position(
                    self.position.0 + circumradius * angle.cos(),
                    self.position.1 + circumradius * angle.sin(),
                )
            })
            .collect()
    }

    /// The disc as a validated polygon (see [`SamSite::vertices`]).
    pub fn polygon(&self) -> Result<Polygon, PolygonError> {
        Polygon::new(self.vertices().iter().map(Position::point).collect())
    }

    /// Whether the planner treats the site as an obstacle.
    pub fn is_no_fly(&self) -> bool {
        self.risk == SamRisk::NoFly
    }
}

impl Scenario {
    /// What is known at the start, as the cost map's input: the obstacles, then the no-fly
    /// SAM sites as obstacles under their own ids.
    ///
    /// Call on a validated scenario (the loaders validate): an invalid polygon is returned as
    /// the error of that obstacle or site.
    pub fn initial_scene(&self) -> Result<Scene, (u32, PolygonError)> {
        let sam_sites = self.sam_sites.iter().filter(|s| s.is_no_fly());
        let obstacles = self
            .obstacles
            .iter()
            .map(|o| o.polygon().map(|p| (o.id, p)).map_err(|e| (o.id, e)))
            .chain(sam_sites.map(|s| s.polygon().map(|p| (s.id, p)).map_err(|e| (s.id, e))))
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
            bounds: Some(self.world.bounds()),
        })
    }

    /// The areas that make travel uncertain, as `(vertices, sigma)`: each uncertainty region,
    /// then each risk SAM site (as [`SamSite::vertices`]), in the file's order. The areas the
    /// cost rule reads ([`crate::UncertaintyField::of_scenario`]), for pictures.
    pub fn uncertain_areas(&self) -> Vec<(Vec<Position>, f64)> {
        let regions = self
            .uncertainty_regions
            .iter()
            .map(|region| (region.vertices.clone(), region.sigma));
        let sites = self.sam_sites.iter().filter_map(|site| match site.risk {
            SamRisk::Risk { sigma } => Some((site.vertices(), sigma)),
            SamRisk::NoFly => None,
        });
        regions.chain(sites).collect()
    }

    /// The areas no path may cross, as their vertices: each obstacle known at the start, then
    /// each no-fly SAM site; [`Scenario::initial_scene`]'s obstacles, for pictures.
    pub fn keep_out_areas(&self) -> Vec<Vec<Position>> {
        let sites = self.sam_sites.iter().filter(|site| site.is_no_fly());
        self.obstacles
            .iter()
            .map(|o| o.vertices.clone())
            .chain(sites.map(SamSite::vertices))
            .collect()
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
