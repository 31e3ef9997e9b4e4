//! The scenario model: the world, the team, the targets, the obstacles, the SAM sites and
//! regions of uncertainty, and the timeline of events, exactly as a scenario file writes them.

use serde::{Deserialize, Serialize};
use std::fmt;
use uavplan_geom::Aabb;

/// A whole scenario: what is known at the start and what happens later.
///
/// The fields mirror the file format (see `docs/scenario-format.md`); a field that the file
/// misspells is a parse error, not silently ignored. A value of this type has not necessarily
/// been validated: [`Scenario::validate`] checks it, and the loaders call it for you.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A human-readable name, used in reports and plots.
    pub name: String,
    /// The rectangle that everything lives in.
    pub world: World,
    /// The team at the start of the mission.
    pub vehicles: Vec<Vehicle>,
    /// The targets known at the start of the mission.
    pub targets: Vec<Target>,
    /// The obstacles known at the start of the mission (none when the file omits the field).
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Surface-to-air missile sites (thesis sec. 5.1.3): no-fly discs, which the planner
    /// treats as obstacles, or risk discs, which make crossing arcs uncertain (none when
    /// omitted).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sam_sites: Vec<SamSite>,
    /// Regions where travel is uncertain (thesis sec. 3.1, Fig. 3-1; none when omitted).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub uncertainty_regions: Vec<UncertaintyRegion>,
    /// What changes during the mission, in non-decreasing time order (none when omitted).
    #[serde(default)]
    pub events: Vec<TimedEvent>,
}

/// The world: the closed axis-aligned rectangle from `min` (lower left) to `max` (upper right).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct World {
    /// Lower-left corner.
    pub min: Position,
    /// Upper-right corner.
    pub max: Position,
}

impl World {
    /// Whether `p` lies in the closed rectangle (the border belongs to the world).
    pub fn contains(&self, p: Position) -> bool {
        self.min.0 <= p.0 && p.0 <= self.max.0 && self.min.1 <= p.1 && p.1 <= self.max.1
    }

    /// Four rectangles round the world, their inner sides on its border and as wide as its
    /// larger side: the outside as keep-out areas (for [`crate::label_spot`], so that a label
    /// stays in the world where its region reaches past the border).
    pub fn surround(&self) -> [Vec<Position>; 4] {
        let (Position(x0, y0), Position(x1, y1)) = (self.min, self.max);
        let f = (x1 - x0).max(y1 - y0);
        let rectangle = |a: f64, b: f64, c: f64, d: f64| {
            vec![
                Position(a, b),
                Position(c, b),
                Position(c, d),
                Position(a, d),
            ]
        };
        [
            rectangle(x0 - f, y0 - f, x1 + f, y0),
            rectangle(x0 - f, y1, x1 + f, y1 + f),
            rectangle(x0 - f, y0, x0, y1),
            rectangle(x1, y0, x1 + f, y1),
        ]
    }

    /// The rectangle as the cost map's bounds: paths stay in it.
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: self.min.point(),
            max: self.max.point(),
        }
    }
}

/// A point of the plane, `(x, y)` in metres: RON `(10.0, 5.0)`, JSON `[10.0, 5.0]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Position(pub f64, pub f64);

impl Position {
    /// The same point as a geometry point.
    pub fn point(&self) -> uavplan_geom::Point {
        uavplan_geom::Point::new(self.0, self.1)
    }

    /// Whether both coordinates are finite numbers.
    pub fn is_finite(&self) -> bool {
        self.0.is_finite() && self.1.is_finite()
    }
}

/// Writes `(x, y)` the way a scenario file does, with `Debug` float formatting so that
/// `10.0` reads as `10.0` and `NaN` as `NaN`.
impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({:?}, {:?})", self.0, self.1)
    }
}

/// One UAV of the team.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Unique among the vehicles.
    pub id: u32,
    /// Where it starts.
    pub position: Position,
    /// Nominal speed in metres per second (the thesis's rovers: 0.25).
    pub speed: f64,
    /// Its type, which targets may demand (`"uav"` when omitted).
    #[serde(
        default = "default_vehicle_kind",
        skip_serializing_if = "is_default_vehicle_kind"
    )]
    pub kind: String,
    /// The mission time, in seconds, from which it can fly (0 when omitted).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub available_at: f64,
}

impl Vehicle {
    /// A vehicle of the default kind, available from the start.
    pub fn new(id: u32, position: Position, speed: f64) -> Vehicle {
        Vehicle {
            id,
            position,
            speed,
            kind: default_vehicle_kind(),
            available_at: 0.0,
        }
    }
}

/// The kind a vehicle has when its file does not say.
pub const DEFAULT_VEHICLE_KIND: &str = "uav";

fn default_vehicle_kind() -> String {
    DEFAULT_VEHICLE_KIND.to_owned()
}

fn is_default_vehicle_kind(kind: &str) -> bool {
    kind == DEFAULT_VEHICLE_KIND
}

fn is_zero(value: &f64) -> bool {
    *value == 0.0
}

/// A target to visit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// Unique among the targets.
    pub id: u32,
    /// Where it is.
    pub position: Position,
    /// What visiting it is worth to the task assignment (any unit; `>= 0`).
    pub value: f64,
    /// The vehicle kinds that may visit it; any vehicle when empty or omitted.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub kinds: Vec<String>,
    /// When it may be visited; any time when omitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window: Option<TimeWindow>,
    /// Targets that must be visited before this one, each with a minimum gap between the
    /// two visits (thesis sec. 5.1.3, "timing constraints"; none when omitted).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub after: Vec<AfterTarget>,
}

impl Target {
    /// A target any vehicle may visit at any time.
    pub fn new(id: u32, position: Position, value: f64) -> Target {
        Target {
            id,
            position,
            value,
            kinds: Vec::new(),
            window: None,
            after: Vec::new(),
        }
    }
}

/// A closed interval of mission time, in seconds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeWindow {
    /// The earliest visit time; a vehicle that comes sooner loiters.
    pub open: f64,
    /// The latest visit time.
    pub close: f64,
}

/// A precedence: the target that carries it is visited at least `gap` seconds after `target`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AfterTarget {
    /// The id of the target to visit first.
    pub target: u32,
    /// The minimum time between the two visits, in seconds (`>= 0`).
    pub gap: f64,
}

/// A surface-to-air missile site: a disc of threat around a position.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamSite {
    /// Unique among the SAM sites; a no-fly site's id is also an obstacle id (the two share
    /// one id space, so `RemoveObstacle(id)` can lift it).
    pub id: u32,
    /// The centre of the disc.
    pub position: Position,
    /// The radius of the disc (`> 0`).
    pub radius: f64,
    /// What the site does to a path (`NoFly` when omitted).
    #[serde(default)]
    pub risk: SamRisk,
}

/// What a SAM site does to paths that cross it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum SamRisk {
    /// No path may enter the disc: the planner sees it as an obstacle.
    #[default]
    NoFly,
    /// Paths may cross the disc at a risk: the disc is an uncertainty region with this
    /// standard deviation per unit length (see [`UncertaintyRegion::sigma`]).
    Risk {
        /// Standard deviation of cost per unit length crossed.
        sigma: f64,
    },
}

/// A region where the cost of travel is uncertain: a simple polygon and the standard
/// deviation it adds per unit length of path inside it.
///
/// An arc that runs a length `l` inside the region gains `sigma * l` of standard deviation
/// (see [`crate::UncertaintyField`] and `docs/scenario-format.md`, "Uncertainty").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintyRegion {
    /// Unique among the uncertainty regions.
    pub id: u32,
    /// The polygon, its vertices in either orientation.
    pub vertices: Vec<Position>,
    /// Standard deviation of cost per unit length inside, in `[0, 1/sqrt(3)]`: a length `l`
    /// inside has standard deviation `sigma * l`.
    pub sigma: f64,
}

/// An obstacle: a simple polygon, its vertices in either orientation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Unique among the obstacles.
    pub id: u32,
    /// The corners in order around the polygon; the last is joined to the first.
    pub vertices: Vec<Position>,
}

/// An event and the mission time at which it happens.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimedEvent {
    /// Seconds from the start of the mission.
    pub time: f64,
    /// What happens.
    pub event: Event,
}

/// A change to the scenario during the mission (thesis sec. 2.1 and 2.2).
///
/// A target whose position is updated is written as a [`Event::RemoveTarget`] followed by an
/// [`Event::PopUpTarget`], as in thesis sec. 2.3.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Event {
    /// A new obstacle appears.
    PopUpObstacle(Obstacle),
    /// The obstacle with this id disappears.
    RemoveObstacle(u32),
    /// A new target is found.
    PopUpTarget(Target),
    /// The target with this id is gone (visited by someone else, or no longer of interest).
    RemoveTarget(u32),
    /// The vehicle with this id is destroyed or out of contact; planning forgets it.
    VehicleLost(u32),
    /// The vehicle with this id is now at `position`.
    VehicleMoved {
        /// The vehicle.
        id: u32,
        /// Where it is now.
        position: Position,
    },
}

impl Event {
    /// A short name of the event kind, as the file spells it.
    pub fn kind(&self) -> &'static str {
        match self {
            Event::PopUpObstacle(_) => "PopUpObstacle",
            Event::RemoveObstacle(_) => "RemoveObstacle",
            Event::PopUpTarget(_) => "PopUpTarget",
            Event::RemoveTarget(_) => "RemoveTarget",
            Event::VehicleLost(_) => "VehicleLost",
            Event::VehicleMoved { .. } => "VehicleMoved",
        }
    }
}
