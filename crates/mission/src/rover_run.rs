//! The rover experiment of thesis sec. 5.2 (Fig. 5-5): plan a robust path with ARSP on a
//! scenario's uncertain visibility graph, then drive a rover along it through the positioning
//! sensor, the Kalman filter and the pure-pursuit follower, in process or over a Pioneer link.
//!
//! The scenario holds one vehicle (the rover's start) and one target (the goal). Its
//! uncertainty regions make each arc's cost uncertain by [`UncertaintyField`]'s rule; ARSP
//! minimises `c + alpha sigma^2` (SPEC "Chapter 3"). The rover starts at the vehicle, facing
//! along the first leg of the path, and drives at the vehicle's speed with a minimum turning
//! radius ([`RoverRunOptions::min_turn_radius`]).
//!
//! Three links ([`RoverLink`]):
//! - [`RoverLink::InProcess`]: [`SimulatedRover`], the exact vehicle model with the IPS model
//!   and the filter, one control cycle per IPS period;
//! - [`RoverLink::SimulatedServer`]: a [`SimulatedRobotServer`] on loopback TCP, driven
//!   through a [`PioneerLink`];
//! - [`RoverLink::Tcp`]: a [`PioneerLink`] to a robot or simulator (MobileSim, AMRISim) at a
//!   TCP address.
//!
//! A link reports the robot's odometry. We have no IPS on the wire, so the odometry, moved to
//! the scenario's frame (its first pose is the vehicle's start), stands in for the true
//! position, and the IPS model measures it and the filter smooths it, as on the thesis's
//! testbed; over a link one control cycle is one server information packet
//! ([`RoverRunOptions::link_period`] of robot time).

use std::time::Duration;

use serde::Serialize;
use uavplan_costmap::{CostmapError, NodeKey, VisibilityGraph};
use uavplan_geom::{GrowError, Point, Polygon, PolygonError, ShortNumber, Vector};
use uavplan_robust_path::{ArspRoute, GraphError, PlanError, UncertainGraph, arsp, arsp_route};
use uavplan_rover_hw::{
    DriveReport, FollowerParams, KalmanParams, LinkConfig, LinkError, ParameterError, PathFollower,
    PioneerLink, Pose, PositionTracker, PositioningParams, PositioningSensor, Rover, ServerConfig,
    SimulatedRobotServer, SimulatedRover, Transmitter, Vehicle, VehicleParams, drive_path,
    wrap_angle,
};

use crate::{Position, SamRisk, Scenario, UncertaintyField, World};

/// The minimum turning radius of our rovers, metres. The thesis gives none (sec. 5.1 says
/// only that there is one); 0.5 m is a Pioneer-class rover steered like a car.
pub const DEFAULT_MIN_TURN_RADIUS: f64 = 0.5;

/// Robot seconds between the Pioneer firmware's server information packets (its default).
pub const PIONEER_SIP_PERIOD: f64 = 0.1;

/// The alphas over which [`plan_rover_route`] looks for ARSP's distinct routes: 0 and 161
/// values from 1e-4 to 1e4, 20 per decade.
fn route_sweep() -> impl Iterator<Item = f64> {
    std::iter::once(0.0).chain((-80..=80).map(|k| 10f64.powf(f64::from(k) / 20.0)))
}

/// Which rover drives the path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RoverLink {
    /// The simulated rover in this process ([`SimulatedRover`]).
    InProcess,
    /// The simulated robot server on loopback TCP, through the Pioneer link.
    SimulatedServer,
    /// A Pioneer-class robot or simulator at this TCP address (`HOST:PORT`).
    Tcp(String),
}

impl RoverLink {
    /// A short name: `in-process`, `sim` or `tcp://HOST:PORT`.
    pub fn name(&self) -> String {
        match self {
            RoverLink::InProcess => "in-process".to_owned(),
            RoverLink::SimulatedServer => "sim".to_owned(),
            RoverLink::Tcp(address) => format!("tcp://{address}"),
        }
    }
}

/// How the simulated robot server keeps time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServerTiming {
    /// Real time between information packets.
    pub sip_period: Duration,
    /// Robot seconds per real second: `sip_period * time_scale` should be
    /// [`RoverRunOptions::link_period`].
    pub time_scale: f64,
}

impl Default for ServerTiming {
    /// A packet every 5 ms of real time, each 100 ms of robot time (the firmware's rate at
    /// 20 times real time), so a 10 m drive at 0.25 m/s takes 2 s.
    fn default() -> Self {
        Self {
            sip_period: Duration::from_millis(5),
            time_scale: 20.0,
        }
    }
}

/// Everything a run needs besides the scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct RoverRunOptions {
    /// ARSP's weight on variance (`>= 0`; 0 is the nominal shortest path).
    pub alpha: f64,
    /// Which rover drives.
    pub link: RoverLink,
    /// The rover's minimum turning radius, metres.
    pub min_turn_radius: f64,
    /// How far the rover's centre keeps from every obstacle, metres (`>= 0`): the planner
    /// plans round the obstacles grown by it ([`Polygon::grown`]). The thesis plans round
    /// the obstacles as they are (0, our default); a lab run takes the rover's half-width
    /// and a margin for the rounded corners of the drive.
    pub clearance: f64,
    /// Seed of the positioning sensor's noise.
    pub seed: u64,
    /// Timeouts of the Pioneer link.
    pub link_config: LinkConfig,
    /// Timing of the simulated robot server ([`RoverLink::SimulatedServer`] only).
    pub server: ServerTiming,
    /// Robot seconds between two poses over a link (the filter's time step there).
    pub link_period: f64,
}

impl RoverRunOptions {
    /// Our defaults for `alpha` and `link`: [`DEFAULT_MIN_TURN_RADIUS`], no clearance, seed 0,
    /// the link's
    /// default timeouts, [`ServerTiming::default`], [`PIONEER_SIP_PERIOD`].
    pub fn new(alpha: f64, link: RoverLink) -> Self {
        Self {
            alpha,
            link,
            min_turn_radius: DEFAULT_MIN_TURN_RADIUS,
            clearance: 0.0,
            seed: 0,
            link_config: LinkConfig::default(),
            server: ServerTiming::default(),
            link_period: PIONEER_SIP_PERIOD,
        }
    }
}

/// Why the experiment could not run.
#[derive(Debug, thiserror::Error)]
pub enum RoverRunError {
    /// The scenario does not have exactly one vehicle.
    #[error(
        "the rover experiment needs exactly one vehicle (the rover's start); the scenario has {0}"
    )]
    VehicleCount(usize),
    /// The scenario does not have exactly one target.
    #[error("the rover experiment needs exactly one target (the goal); the scenario has {0}")]
    TargetCount(usize),
    /// Alpha is negative or not finite.
    #[error("alpha is {}, but it must be finite and >= 0", ShortNumber(*.0))]
    InvalidAlpha(f64),
    /// An obstacle's polygon is invalid.
    #[error("obstacle {id}: {error}")]
    Obstacle {
        /// The obstacle (or no-fly SAM site).
        id: u32,
        /// What is wrong with it.
        error: PolygonError,
    },
    /// The clearance is negative or not finite.
    #[error("the clearance is {} m, but it must be finite and >= 0", ShortNumber(*.0))]
    InvalidClearance(f64),
    /// An obstacle cannot be grown by the clearance.
    #[error("obstacle {id}: cannot keep the clearance: {error}")]
    Grow {
        /// The obstacle (or no-fly SAM site).
        id: u32,
        /// Why.
        error: GrowError,
    },
    /// The start or the goal is nearer an obstacle than the clearance.
    #[error(
        "{node} at ({}, {}) is within the clearance ({} m) of obstacle {obstacle}",
        ShortNumber(*.x),
        ShortNumber(*.y),
        ShortNumber(*.clearance)
    )]
    WithinClearance {
        /// The vehicle (the start) or the target (the goal).
        node: NodeKey,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
        /// The clearance.
        clearance: f64,
        /// The obstacle (or no-fly SAM site).
        obstacle: u32,
    },
    /// An uncertainty region's polygon is invalid.
    #[error("uncertainty region {id}: {error}")]
    Region {
        /// The region (or risk SAM site).
        id: u32,
        /// What is wrong with it.
        error: PolygonError,
    },
    /// The visibility graph could not be built.
    #[error("visibility graph: {0}")]
    Visibility(CostmapError),
    /// The uncertain graph could not be built.
    #[error("uncertain graph: {0}")]
    UncertainGraph(GraphError),
    /// ARSP refused its input.
    #[error("ARSP: {0}")]
    Plan(PlanError),
    /// The goal is where the rover starts.
    #[error("target {target} is where vehicle {vehicle} starts: there is nothing to drive")]
    GoalAtStart {
        /// The vehicle.
        vehicle: u32,
        /// The target.
        target: u32,
    },
    /// The drive's budget of control cycles is more than a drive may take.
    #[error(
        "the drive may take {cycles:.3e} control cycles ({length:.3e} m at {} m/s), more \
         than the {MAX_DRIVE_CYCLES} a drive may take: every cycle's pose is kept",
        ShortNumber(*.speed)
    )]
    TooLong {
        /// The budget.
        cycles: f64,
        /// The path's length, metres.
        length: f64,
        /// The vehicle's speed, m/s.
        speed: f64,
    },
    /// The goal cannot be reached from the start.
    #[error("no path from vehicle {vehicle} to target {target}")]
    NoPath {
        /// The vehicle.
        vehicle: u32,
        /// The target.
        target: u32,
    },
    /// A rover, sensor, filter or follower parameter is invalid.
    #[error("rover parameters: {0}")]
    Parameter(ParameterError),
    /// The simulated robot server could not start.
    #[error("cannot start the simulated robot server: {0}")]
    Server(std::io::Error),
    /// The link could not be opened (no connection, or no handshake).
    #[error("cannot connect to the robot at {address}")]
    Connect {
        /// Where.
        address: String,
        /// Why (the error's `source()`, with its own cause after it).
        #[source]
        error: LinkError,
    },
    /// The link failed during the drive (a silent robot is a timeout, and it was told to
    /// stop).
    #[error("the robot link failed during the drive: {0}")]
    Link(LinkError),
    /// The rover did not reach the goal within its budget of control cycles.
    #[error(
        "the rover did not reach the goal within {cycles} control cycles; it stopped {distance:.3} m from it"
    )]
    NotFinished {
        /// The budget.
        cycles: usize,
        /// Distance from the last position to the goal, metres.
        distance: f64,
    },
    /// The follower stopped where the position estimate put the rover at the goal, but the
    /// rover truly stopped further off: the estimate had lost it (a stretch without fixes,
    /// then a jump).
    #[error(
        "the rover stopped {distance:.3} m from the goal, beyond the goal tolerance of \
         {} m, where its position estimate put it at the goal: the positioning system \
         had a fix in {fixes} of {cycles} control cycles",
        ShortNumber(*.tolerance)
    )]
    MissedGoal {
        /// Distance from the last true position to the goal, metres.
        distance: f64,
        /// The follower's goal tolerance, metres.
        tolerance: f64,
        /// IPS fixes during the drive.
        fixes: u64,
        /// Control cycles of the drive.
        cycles: usize,
    },
}

/// How far off the position estimate may have been where the follower stopped, for the drive
/// still to count as reaching the goal: 1 cm, some 75 sigmas of the positioning system (with
/// fixes, the filter's error stays under a millimetre). A drive the follower finished that
/// truly stopped further from the goal than the goal tolerance, this, and its last move (the
/// follower stops a rover whose move passes the goal) is [`RoverRunError::MissedGoal`].
pub const ESTIMATE_SLACK: f64 = 0.01;

from_causes!(RoverRunError {
    Visibility(CostmapError),
    UncertainGraph(GraphError),
    Plan(PlanError),
    Parameter(ParameterError),
});

/// How much of a path lies in one uncertainty region or risk SAM site.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RegionCrossing {
    /// Which of the two it is (their ids are of two lists, and may be equal).
    pub kind: RegionKind,
    /// The region's id (an uncertainty region's, or a risk SAM site's).
    pub id: u32,
    /// The region's sigma.
    pub sigma: f64,
    /// Length of the path inside the region, metres.
    pub length_inside: f64,
}

/// What a [`RegionCrossing`] crosses: in JSON `"uncertainty_region"` or `"sam_site"`; in
/// text `region` or `SAM site`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RegionKind {
    /// One of the scenario's `uncertainty_regions`.
    UncertaintyRegion,
    /// One of its `sam_sites`, a risk site (a no-fly site is an obstacle).
    SamSite,
}

impl std::fmt::Display for RegionKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            RegionKind::UncertaintyRegion => "region",
            RegionKind::SamSite => "SAM site",
        })
    }
}

/// The planned path.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RoverPlan {
    /// The alpha it was planned with.
    pub alpha: f64,
    /// The clearance it keeps from the obstacles, metres ([`RoverRunOptions::clearance`]).
    pub clearance: f64,
    /// The waypoints, start first.
    pub waypoints: Vec<Position>,
    /// The polyline's length, metres.
    pub length: f64,
    /// ARSP's `M`: the path's mean cost (its length, by the uncertainty rule).
    pub mean: f64,
    /// ARSP's `V`: the path's cost variance.
    pub variance: f64,
    /// ARSP's `D = M + alpha V`.
    pub objective: f64,
    /// The regions the path enters, in the scenario's order (uncertainty regions, then risk
    /// SAM sites).
    pub regions: Vec<RegionCrossing>,
    /// The index of this path among the distinct routes ARSP picks as alpha sweeps
    /// `{0} u [1e-4, 1e4]`, ordered by length (0 is the shortest, the nominal path).
    pub route_index: usize,
    /// How many distinct routes that sweep finds.
    pub route_count: usize,
}

/// What the drive did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RoverDrive {
    /// The rover's true position (in process) or its odometry in the scenario's frame (over a
    /// link), once per control cycle.
    pub trajectory: Vec<Position>,
    /// The largest cross-track error the follower saw, metres.
    pub max_cross_track: f64,
    /// The mean cross-track error over the control cycles, metres.
    pub mean_cross_track: f64,
    /// The largest distance between the filter's estimate and the true position, metres.
    pub max_estimate_error: f64,
    /// Control cycles run.
    pub cycles: usize,
    /// Robot seconds the drive took.
    pub duration: f64,
    /// Length of the driven trajectory, metres.
    pub driven_length: f64,
    /// Distance from the last position to the goal, metres.
    pub distance_to_goal: f64,
    /// Where the trajectory came nearest an obstacle (or no-fly SAM site), or went deepest
    /// into one; `None` in a scenario without obstacles.
    pub closest_obstacle: Option<ObstacleApproach>,
}

/// How near the driven trajectory came to one obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ObstacleApproach {
    /// The obstacle (or no-fly SAM site).
    pub id: u32,
    /// The least distance from a point of the trajectory to the obstacle, metres; negative
    /// when the trajectory entered it (minus the depth it reached).
    pub distance: f64,
}

/// What went over the link.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct LinkStats {
    /// [`RoverLink::name`].
    pub link: String,
    /// Poses read.
    pub poses: u64,
    /// Positioning fixes received.
    pub fixes: u64,
    /// Positioning fixes lost (a receiver too close to a transmitter, see
    /// [`lab_positioning`]).
    pub dropouts: u64,
    /// The robot's name, class and subclass from the handshake (links only).
    pub robot_identity: Vec<String>,
    /// Frames with a good checksum decoded by the client (links only).
    pub frames: u64,
    /// Frames dropped for a bad checksum, a short or an oversized count (links only).
    pub bad_frames: u64,
    /// Bytes skipped between frames (links only).
    pub garbage_bytes: u64,
    /// Frames that decoded but did not parse (links only).
    pub malformed_packets: u64,
    /// The simulated server's side ([`RoverLink::SimulatedServer`] only).
    pub server: Option<ServerStats>,
}

/// What the simulated robot server saw.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ServerStats {
    /// Information packets it sent.
    pub sips_sent: u32,
    /// Commands it received after the handshake.
    pub commands: usize,
    /// Whether the client closed the connection with CLOSE.
    pub closed_by_client: bool,
    /// Where its robot ended, in the scenario's frame.
    pub final_position: Position,
}

/// The whole run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RoverRunReport {
    /// The scenario's name.
    pub scenario: String,
    /// The plan.
    pub plan: RoverPlan,
    /// The drive.
    pub drive: RoverDrive,
    /// The link.
    pub link: LinkStats,
}

/// The start, the goal and the ids of a rover scenario.
struct Ends {
    vehicle: u32,
    target: u32,
    start: Point,
    goal: Point,
    speed: f64,
}

fn ends(scenario: &Scenario) -> Result<Ends, RoverRunError> {
    let [vehicle] = scenario.vehicles.as_slice() else {
        return Err(RoverRunError::VehicleCount(scenario.vehicles.len()));
    };
    let [target] = scenario.targets.as_slice() else {
        return Err(RoverRunError::TargetCount(scenario.targets.len()));
    };
    if vehicle.position == target.position {
        return Err(RoverRunError::GoalAtStart {
            vehicle: vehicle.id,
            target: target.id,
        });
    }
    Ok(Ends {
        vehicle: vehicle.id,
        target: target.id,
        start: vehicle.position.point(),
        goal: target.position.point(),
        speed: vehicle.speed,
    })
}

/// What the field's regions are, in [`UncertaintyField::of_scenario`]'s order.
fn region_ids(scenario: &Scenario) -> Vec<(RegionKind, u32)> {
    let risk_sites = scenario
        .sam_sites
        .iter()
        .filter(|site| matches!(site.risk, SamRisk::Risk { .. }))
        .map(|site| (RegionKind::SamSite, site.id));
    scenario
        .uncertainty_regions
        .iter()
        .map(|region| (RegionKind::UncertaintyRegion, region.id))
        .chain(risk_sites)
        .collect()
}

/// The uncertain visibility graph of a scenario with its field, and the nodes of its ends.
struct Planning {
    graph: UncertainGraph,
    field: UncertaintyField,
    region_ids: Vec<(RegionKind, u32)>,
    origin: usize,
    goal: usize,
}

fn planning(scenario: &Scenario, ends: &Ends, clearance: f64) -> Result<Planning, RoverRunError> {
    let mut scene = scenario
        .initial_scene()
        .map_err(|(id, error)| RoverRunError::Obstacle { id, error })?;
    for (id, polygon) in &mut scene.obstacles {
        *polygon = polygon
            .grown(clearance)
            .map_err(|error| RoverRunError::Grow { id: *id, error })?;
    }
    let visibility = VisibilityGraph::build(&scene).map_err(|error| match error {
        CostmapError::InsideObstacle {
            node,
            x,
            y,
            obstacle,
        } if clearance > 0.0 => RoverRunError::WithinClearance {
            node,
            x,
            y,
            clearance,
            obstacle,
        },
        error => RoverRunError::Visibility(error),
    })?;
    let field = UncertaintyField::of_scenario(scenario)
        .map_err(|(id, error)| RoverRunError::Region { id, error })?;
    let keyed = field.uncertain_graph(&visibility)?;
    let node = |key| keyed.node(key);
    let no_path = RoverRunError::NoPath {
        vehicle: ends.vehicle,
        target: ends.target,
    };
    let (Some(origin), Some(goal)) = (
        node(NodeKey::Vehicle(ends.vehicle)),
        node(NodeKey::Target(ends.target)),
    ) else {
        return Err(no_path);
    };
    Ok(Planning {
        graph: keyed.graph,
        field,
        region_ids: region_ids(scenario),
        origin,
        goal,
    })
}

fn waypoints(graph: &UncertainGraph, route: &ArspRoute) -> Vec<Point> {
    route
        .path
        .nodes()
        .iter()
        .filter_map(|&node| graph.position(node))
        .collect()
}

fn polyline_length(points: &[Point]) -> f64 {
    // From +0: an empty `sum` of floats is -0, written "-0.000 m driven".
    points
        .windows(2)
        .map(|w| (w[1] - w[0]).norm())
        .fold(0.0, |total, leg| total + leg)
}

/// Plans the ARSP path of a rover scenario (one vehicle, one target) for `alpha`, keeping
/// `clearance` from the obstacles (see [`RoverRunOptions::clearance`]), with its regions and
/// its place among ARSP's distinct routes.
pub fn plan_rover_route(
    scenario: &Scenario,
    alpha: f64,
    clearance: f64,
) -> Result<RoverPlan, RoverRunError> {
    if !(alpha.is_finite() && alpha >= 0.0) {
        return Err(RoverRunError::InvalidAlpha(alpha));
    }
    if !(clearance.is_finite() && clearance >= 0.0) {
        return Err(RoverRunError::InvalidClearance(clearance));
    }
    let ends = ends(scenario)?;
    let planning = planning(scenario, &ends, clearance)?;
    let no_path = || RoverRunError::NoPath {
        vehicle: ends.vehicle,
        target: ends.target,
    };
    let route =
        arsp_route(&planning.graph, planning.origin, planning.goal, alpha)?.ok_or_else(no_path)?;
    let points = waypoints(&planning.graph, &route);
    let regions = planning
        .field
        .regions()
        .iter()
        .zip(&planning.region_ids)
        .filter_map(|((polygon, sigma), &(kind, id))| {
            let length_inside: f64 = points
                .windows(2)
                .map(|w| polygon.length_inside(w[0], w[1]))
                .sum();
            (length_inside > 0.0).then_some(RegionCrossing {
                kind,
                id,
                sigma: *sigma,
                length_inside,
            })
        })
        .collect();
    // The distinct routes of the sweep, by length; ties (equal lengths) by variance.
    let mut routes: Vec<(f64, f64, Vec<usize>)> = Vec::new();
    for sweep_alpha in route_sweep().chain(std::iter::once(alpha)) {
        let tree = arsp(&planning.graph, planning.goal, sweep_alpha)?;
        if let Some(found) = tree.route_from(planning.origin)
            && !routes.iter().any(|r| r.2 == found.path.nodes())
        {
            routes.push((found.mean, found.variance, found.path.nodes().to_vec()));
        }
    }
    routes.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let route_index = routes
        .iter()
        .position(|r| r.2 == route.path.nodes())
        .unwrap_or_default();
    Ok(RoverPlan {
        alpha,
        clearance,
        length: polyline_length(&points),
        waypoints: points.iter().map(|p| Position(p.x, p.y)).collect(),
        mean: route.mean,
        variance: route.variance,
        objective: route.objective,
        regions,
        route_index,
        route_count: routes.len(),
    })
}

/// The positioning system of our lab: two IPS transmitters (the thesis's Fig. 5-1 shows two),
/// 1 m outside the middle of the world's left and right sides, 1.5 m up, with the thesis's
/// accuracy and beam ([`PositioningParams::thesis`]). A receiver within about 2.1 m of a
/// transmitter is under its beam and loses the fix.
pub fn lab_positioning(world: &World) -> PositioningParams {
    let middle = (world.min.1 + world.max.1) / 2.0;
    PositioningParams::thesis(vec![
        Transmitter {
            position: Point::new(world.min.0 - 1.0, middle),
            height: 1.5,
        },
        Transmitter {
            position: Point::new(world.max.0 + 1.0, middle),
            height: 1.5,
        },
    ])
}

/// The most control cycles a drive may take: 10 million, some 6 days of robot time at 50 ms
/// a cycle; every cycle keeps a pose (and a true position), some 400 MB at the most. A valid
/// scenario of a 1e9 m world asked for 1e11 and ran out of memory before it said anything.
pub const MAX_DRIVE_CYCLES: usize = 10_000_000;

/// The budget of control cycles for a path: four times its length at cruise speed, plus a
/// minute; at most [`MAX_DRIVE_CYCLES`].
fn cycle_budget(length: f64, speed: f64, period: f64) -> Result<usize, RoverRunError> {
    let cycles = ((4.0 * length / speed + 60.0) / period).ceil();
    if cycles > MAX_DRIVE_CYCLES as f64 {
        return Err(RoverRunError::TooLong {
            cycles,
            length,
            speed,
        });
    }
    Ok(cycles as usize)
}

/// Records the true pose of the in-process rover after each cycle.
struct RecordedRover {
    rover: SimulatedRover,
    truth: Vec<Point>,
}

impl Rover for RecordedRover {
    fn send(&mut self, command: uavplan_rover_hw::DriveCommand) -> Result<(), LinkError> {
        self.rover.send(command)
    }

    fn read_pose(&mut self) -> Result<Pose, LinkError> {
        let pose = self.rover.read_pose()?;
        self.truth.push(self.rover.true_pose().position);
        Ok(pose)
    }
}

/// A link's odometry moved to the scenario's frame, measured by the IPS model and smoothed by
/// the filter.
struct TrackedLink<'a, L: Rover> {
    link: &'a mut L,
    start: Pose,
    origin: Option<Pose>,
    tracker: PositionTracker,
    period: f64,
    truth: Vec<Point>,
    /// Information packets the reads took, the drive's robot time in periods.
    packets: usize,
}

impl<L: Rover> TrackedLink<'_, L> {
    /// The odometry pose in the scenario's frame: the first pose read is the start.
    fn scenario_pose(&mut self, odometry: Pose) -> Pose {
        let origin = *self.origin.get_or_insert(odometry);
        let turn = self.start.heading - origin.heading;
        let (sin, cos) = turn.sin_cos();
        let d = odometry.position - origin.position;
        let rotated = Vector::new(cos * d.x - sin * d.y, sin * d.x + cos * d.y);
        Pose {
            position: self.start.position + rotated,
            heading: wrap_angle(odometry.heading + turn),
        }
    }
}

impl<L: Rover> Rover for TrackedLink<'_, L> {
    fn send(&mut self, command: uavplan_rover_hw::DriveCommand) -> Result<(), LinkError> {
        self.link.send(command)
    }

    fn read_pose(&mut self) -> Result<Pose, LinkError> {
        let odometry = self.link.read_pose()?;
        let truth = self.scenario_pose(odometry);
        self.truth.push(truth.position);
        // A read that took several queued packets steps the filter over all their periods.
        let packets = self.link.poses_in_last_read().max(1);
        self.packets += packets;
        Ok(Pose {
            position: self
                .tracker
                .observe(truth.position, self.period * packets as f64),
            heading: truth.heading,
        })
    }

    fn poses_in_last_read(&self) -> usize {
        self.link.poses_in_last_read()
    }
}

/// What a drive is measured against: the goal and the follower's tolerance, its budget of
/// control cycles, and the obstacles as they are (not grown by the clearance).
struct Course<'a> {
    goal: Point,
    tolerance: f64,
    budget: usize,
    obstacles: &'a [(u32, Polygon)],
}

/// The drive as the report gives it; it took `periods` control periods of `period` robot
/// seconds (more than its cycles over a link whose reads took queued packets), with `fixes`
/// IPS fixes. A drive the follower finished must truly have stopped at the goal
/// ([`ESTIMATE_SLACK`]): the follower decides on estimates.
fn drive_summary(
    report: &DriveReport,
    truth: &[Point],
    (periods, period): (usize, f64),
    fixes: u64,
    course: &Course<'_>,
) -> Result<RoverDrive, RoverRunError> {
    let last = truth.last().copied().unwrap_or(course.goal);
    let distance_to_goal = (last - course.goal).norm();
    if !report.finished {
        return Err(RoverRunError::NotFinished {
            cycles: course.budget,
            distance: distance_to_goal,
        });
    }
    let last_move = match truth {
        [.., before, last] => (last - before).norm(),
        _ => 0.0,
    };
    if distance_to_goal > course.tolerance + ESTIMATE_SLACK + last_move {
        return Err(RoverRunError::MissedGoal {
            distance: distance_to_goal,
            tolerance: course.tolerance,
            fixes,
            cycles: report.poses.len(),
        });
    }
    let max_estimate_error = report
        .poses
        .iter()
        .zip(truth)
        .map(|(pose, true_position)| (pose.position - true_position).norm())
        .fold(0.0, f64::max);
    Ok(RoverDrive {
        trajectory: truth.iter().map(|p| Position(p.x, p.y)).collect(),
        max_cross_track: report.max_cross_track,
        mean_cross_track: report.mean_cross_track,
        max_estimate_error,
        cycles: report.poses.len(),
        duration: periods as f64 * period,
        driven_length: polyline_length(truth),
        distance_to_goal,
        closest_obstacle: closest_obstacle(course.obstacles, truth),
    })
}

/// The obstacle the trajectory came nearest (or went deepest into), and how near: the
/// signed distance of each point of the trajectory, negative inside. The points are one
/// control cycle apart (a few centimetres at the rover's speed).
fn closest_obstacle(
    obstacles: &[(u32, Polygon)],
    trajectory: &[Point],
) -> Option<ObstacleApproach> {
    obstacles
        .iter()
        .filter_map(|(id, polygon)| {
            trajectory
                .iter()
                .map(|&p| polygon.signed_distance(p))
                .reduce(f64::min)
                .map(|distance| ObstacleApproach { id: *id, distance })
        })
        .reduce(|a, b| if b.distance < a.distance { b } else { a })
}

/// Plans with ARSP and drives the path (see the module's documentation).
pub fn run_rover(
    scenario: &Scenario,
    options: &RoverRunOptions,
) -> Result<RoverRunReport, RoverRunError> {
    let plan = plan_rover_route(scenario, options.alpha, options.clearance)?;
    let ends = ends(scenario)?;
    let vehicle = VehicleParams::new(ends.speed, options.min_turn_radius)?;
    let path: Vec<Point> = plan.waypoints.iter().map(Position::point).collect();
    let first_leg = path[1] - path[0];
    let start = Pose::new(ends.start.x, ends.start.y, first_leg.y.atan2(first_leg.x));
    let sensor = PositioningSensor::new(lab_positioning(&scenario.world), options.seed)?;
    // The control period: one cycle per IPS fix in process, per information packet over a
    // link.
    let period = match options.link {
        RoverLink::InProcess => sensor.params().period,
        RoverLink::SimulatedServer | RoverLink::Tcp(_) => options.link_period,
    };
    let tuning = FollowerParams::for_vehicle(&vehicle, period);
    let tolerance = tuning.goal_tolerance;
    let mut follower = PathFollower::new(path, vehicle, tuning)?;
    // The planner checked them.
    let obstacles = scenario
        .initial_scene()
        .map_err(|(id, error)| RoverRunError::Obstacle { id, error })?
        .obstacles;
    let course = Course {
        goal: ends.goal,
        tolerance,
        budget: cycle_budget(plan.length, vehicle.speed, period)?,
        obstacles: &obstacles,
    };
    let (drive, link) = match &options.link {
        RoverLink::InProcess => {
            let budget = course.budget;
            let rover =
                SimulatedRover::new(Vehicle::new(vehicle, start), sensor, KalmanParams::rover())?;
            let mut recorded = RecordedRover {
                rover,
                truth: Vec::new(),
            };
            let report =
                drive_path(&mut recorded, &mut follower, budget).map_err(RoverRunError::Link)?;
            let (fixes, dropouts) = recorded.rover.fix_counts();
            let periods = (report.poses.len(), period);
            let drive = drive_summary(&report, &recorded.truth, periods, fixes, &course)?;
            let link = LinkStats {
                link: options.link.name(),
                poses: report.poses.len() as u64,
                fixes,
                dropouts,
                ..LinkStats::default()
            };
            (drive, link)
        }
        RoverLink::SimulatedServer => {
            let timing = options.server;
            // Long enough for the whole budget in real time, and a little more.
            let real_budget = course.budget as f64 * timing.sip_period.as_secs_f64() + 5.0;
            let server = SimulatedRobotServer::start(ServerConfig {
                sip_period: timing.sip_period,
                time_scale: timing.time_scale,
                max_duration: Duration::from_secs_f64(real_budget),
                start,
                ..ServerConfig::default()
            })
            .map_err(RoverRunError::Server)?;
            let address = server.address();
            let result = drive_link(
                &address.to_string(),
                options,
                start,
                sensor,
                &mut follower,
                &course,
            );
            // The link is closed (or dropped, which closes it) by now, so the server ends;
            // one the client never reached is told to.
            let seen = if result.is_ok() {
                server.join()
            } else {
                server.stop()
            };
            let (drive, mut link) = result?;
            link.server = Some(ServerStats {
                sips_sent: seen.sips_sent,
                commands: seen.commands.len(),
                closed_by_client: seen.closed_by_client,
                final_position: Position(seen.final_pose.position.x, seen.final_pose.position.y),
            });
            (drive, link)
        }
        RoverLink::Tcp(address) => {
            drive_link(address, options, start, sensor, &mut follower, &course)?
        }
    };
    Ok(RoverRunReport {
        scenario: scenario.name.clone(),
        plan,
        drive,
        link,
    })
}

/// Connects a Pioneer link to `address` and drives the follower's path over it.
fn drive_link(
    address: &str,
    options: &RoverRunOptions,
    start: Pose,
    sensor: PositioningSensor,
    follower: &mut PathFollower,
    course: &Course<'_>,
) -> Result<(RoverDrive, LinkStats), RoverRunError> {
    let connect_error = |error| RoverRunError::Connect {
        address: address.to_owned(),
        error,
    };
    let mut link = PioneerLink::connect_tcp(address, options.link_config).map_err(connect_error)?;
    let mut tracked = TrackedLink {
        link: &mut link,
        start,
        origin: None,
        tracker: PositionTracker::new(sensor, KalmanParams::rover(), start.position)?,
        period: options.link_period,
        truth: Vec::new(),
        packets: 0,
    };
    let report = drive_path(&mut tracked, follower, course.budget).map_err(RoverRunError::Link)?;
    let (fixes, dropouts) = tracked.tracker.fix_counts();
    let truth = std::mem::take(&mut tracked.truth);
    let packets = tracked.packets;
    let decoder = link.decoder_stats();
    let stats = LinkStats {
        link: options.link.name(),
        poses: report.poses.len() as u64,
        fixes,
        dropouts,
        robot_identity: link.robot_identity().to_vec(),
        frames: decoder.frames,
        bad_frames: decoder.bad_checksum + decoder.short + decoder.oversized,
        garbage_bytes: decoder.garbage_bytes,
        malformed_packets: link.malformed_packets(),
        server: None,
    };
    link.close().map_err(RoverRunError::Link)?;
    let drive = drive_summary(
        &report,
        &truth,
        (packets, options.link_period),
        fixes,
        course,
    )?;
    Ok((drive, stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use uavplan_rover_hw::protocol::Command;

    /// A link whose robot drives along x at 0.1 m a packet and is read every third packet.
    struct BehindLink {
        packets: u32,
    }

    impl Rover for BehindLink {
        fn send(&mut self, _: uavplan_rover_hw::DriveCommand) -> Result<(), LinkError> {
            Ok(())
        }

        fn read_pose(&mut self) -> Result<Pose, LinkError> {
            self.packets += 3;
            Ok(Pose::new(0.1 * f64::from(self.packets), 0.0, 0.0))
        }

        fn poses_in_last_read(&self) -> usize {
            3
        }
    }

    /// A read that took three queued packets steps the filter over three periods: its
    /// velocity is the robot's (it was three times as fast, each read one period).
    #[test]
    fn the_filter_steps_over_every_packet_a_read_took() {
        let period = 0.1;
        let start = Pose::new(0.0, 0.0, 0.0);
        let sensor =
            PositioningSensor::new(PositioningParams::thesis(Vec::new()).without_dropouts(), 7)
                .unwrap();
        let mut link = BehindLink { packets: 0 };
        let mut tracked = TrackedLink {
            link: &mut link,
            start,
            origin: None,
            tracker: PositionTracker::new(sensor, KalmanParams::rover(), start.position).unwrap(),
            period,
            truth: Vec::new(),
            packets: 0,
        };
        for _ in 0..60 {
            tracked.read_pose().unwrap();
        }
        assert_eq!(tracked.poses_in_last_read(), 3);
        // The drive's time counts every packet, not every read.
        assert_eq!(tracked.packets, 180);
        let velocity = tracked.tracker.filter().velocity();
        // 0.1 m a packet of 0.1 s: 1 m/s.
        assert!((velocity.x - 1.0).abs() < 0.05, "{velocity:?}");
    }

    fn fig5_5() -> Scenario {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig5-5.ron");
        Scenario::load(&path).unwrap()
    }

    /// A floor of `world` metres (width, height) with vehicle 1 at `start` (0.25 m/s) and
    /// target 2 at `goal`, nothing else.
    fn one_leg(world: (f64, f64), start: (f64, f64), goal: (f64, f64)) -> Scenario {
        Scenario::from_ron_str(
            &format!(
                "(name: \"leg\", world: (min: (0.0, 0.0), max: {world:?}),\n\
                 vehicles: [(id: 1, position: {start:?}, speed: 0.25)],\n\
                 targets: [(id: 2, position: {goal:?}, value: 1.0)])"
            ),
            "leg.ron",
        )
        .unwrap()
    }

    /// The one region a plan crosses.
    fn only_region(plan: &RoverPlan) -> u32 {
        let ids: Vec<u32> = plan.regions.iter().map(|r| r.id).collect();
        assert_eq!(ids.len(), 1, "alpha {}: regions {ids:?}", plan.alpha);
        ids[0]
    }

    #[test]
    fn fig5_5_alpha_0_01_05_pick_short_medium_long_with_margin() {
        let scenario = fig5_5();
        let plans: Vec<RoverPlan> = [0.0, 0.1, 0.5]
            .iter()
            .map(|&alpha| plan_rover_route(&scenario, alpha, 0.0).unwrap())
            .collect();
        let [short, medium, long] = &plans[..] else {
            unreachable!()
        };
        // Short through region 1 (high), medium through 2, long through 3 (low).
        assert_eq!(plans.iter().map(only_region).collect::<Vec<_>>(), [1, 2, 3]);
        assert_eq!(
            plans.iter().map(|p| p.route_index).collect::<Vec<_>>(),
            [0, 1, 2]
        );
        assert!(plans.iter().all(|p| p.route_count == 3));
        assert!(short.length < medium.length && medium.length < long.length);
        assert!(short.variance > medium.variance && medium.variance > long.variance);
        for plan in &plans {
            assert!((plan.length - plan.mean).abs() < 1e-9);
            assert!((plan.objective - plan.mean - plan.alpha * plan.variance).abs() < 1e-9);
        }
        // Where ARSP switches: each thesis alpha sits a factor of two inside its interval.
        let short_to_medium = (medium.length - short.length) / (short.variance - medium.variance);
        let medium_to_long = (long.length - medium.length) / (medium.variance - long.variance);
        assert!(short_to_medium <= 0.1 / 2.0, "{short_to_medium}");
        assert!(medium_to_long >= 0.1 * 2.0, "{medium_to_long}");
        assert!(medium_to_long <= 0.5 / 2.0, "{medium_to_long}");
        // The start and the goal are the path's ends.
        for plan in &plans {
            assert_eq!(plan.waypoints.first(), Some(&Position(1.0, 0.8)));
            assert_eq!(plan.waypoints.last(), Some(&Position(4.0, 7.4)));
        }
    }

    /// A risk SAM site is a region of its sigma to the planner, and a crossing says which
    /// kind of region it crossed.
    #[test]
    fn a_crossing_names_its_kind() {
        use std::f64::consts::PI;
        let mut scenario = fig5_5();
        // Over the goal, so every route ends inside it.
        scenario.sam_sites.push(crate::SamSite {
            id: 9,
            position: Position(4.0, 7.4),
            radius: 0.3,
            risk: SamRisk::Risk { sigma: 0.1 },
        });
        let plan = plan_rover_route(&scenario, 0.1, 0.0).unwrap();
        let crossed: Vec<(RegionKind, u32)> = plan.regions.iter().map(|r| (r.kind, r.id)).collect();
        assert_eq!(
            crossed,
            [(RegionKind::UncertaintyRegion, 2), (RegionKind::SamSite, 9)]
        );
        assert_eq!(plan.regions[1].sigma, 0.1);
        // From the site's 16-gon to its centre: between the inner and the outer radius.
        let inside = plan.regions[1].length_inside;
        assert!((0.3..0.3 / (PI / 16.0).cos()).contains(&inside), "{inside}");
        assert_eq!(RegionKind::SamSite.to_string(), "SAM site");
        assert_eq!(
            serde_json::to_value(plan.regions[1]).unwrap()["kind"],
            "sam_site"
        );
    }

    #[test]
    fn a_scenario_must_have_one_vehicle_one_target_and_a_path() {
        let mut scenario = fig5_5();
        let mut second = scenario.vehicles[0].clone();
        second.id = 2;
        scenario.vehicles.push(second);
        assert!(matches!(
            plan_rover_route(&scenario, 0.1, 0.0),
            Err(RoverRunError::VehicleCount(2))
        ));
        let mut scenario = fig5_5();
        scenario.targets.clear();
        let error = plan_rover_route(&scenario, 0.1, 0.0).unwrap_err();
        assert_eq!(
            error.to_string(),
            "the rover experiment needs exactly one target (the goal); the scenario has 0"
        );
        for alpha in [-0.1, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                plan_rover_route(&fig5_5(), alpha, 0.0),
                Err(RoverRunError::InvalidAlpha(_))
            ));
        }
        // A goal walled in by four overlapping obstacles cannot be reached.
        let mut scenario = fig5_5();
        let goal = scenario.targets[0].position;
        let wall = |id, x0: f64, y0: f64, x1: f64, y1: f64| crate::Obstacle {
            id,
            vertices: vec![
                Position(goal.0 + x0, goal.1 + y0),
                Position(goal.0 + x1, goal.1 + y0),
                Position(goal.0 + x1, goal.1 + y1),
                Position(goal.0 + x0, goal.1 + y1),
            ],
        };
        scenario.obstacles = vec![
            wall(1, -0.4, -0.4, 0.4, -0.3),
            wall(2, 0.3, -0.4, 0.4, 0.4),
            wall(3, -0.4, 0.3, 0.4, 0.4),
            wall(4, -0.4, -0.4, -0.3, 0.4),
        ];
        let error = plan_rover_route(&scenario, 0.1, 0.0).unwrap_err();
        assert_eq!(error.to_string(), "no path from vehicle 1 to target 1");
    }

    /// A route within 2.1 m of a transmitter has no IPS fix (under its beam): the estimate
    /// stayed at the start while the rover drove on, past the goal, then jumped at the first
    /// fix; the follower took the jump for a move across the goal and the drive "reached" it,
    /// 1 m off. Either link.
    #[test]
    fn a_drive_the_estimate_finished_away_from_the_goal_is_an_error() {
        let scenario = one_leg((6.0, 8.0), (0.3, 3.5), (0.3, 4.6));
        for link in [RoverLink::InProcess, RoverLink::SimulatedServer] {
            let error = run_rover(&scenario, &RoverRunOptions::new(0.0, link)).unwrap_err();
            let RoverRunError::MissedGoal {
                distance, fixes, ..
            } = error
            else {
                panic!("{error}");
            };
            assert!(distance > 0.5 && fixes <= 2, "{error}");
            assert!(
                error.to_string().starts_with("the rover stopped 1.0"),
                "{error}"
            );
        }
    }

    /// A goal at the start made the follower refuse its path ("waypoint 1 repeats waypoint
    /// 0"); a drive of 1e11 cycles (a 1e9 m world) ran out of memory before it said anything.
    #[test]
    fn a_drive_with_nothing_to_do_or_too_much_says_so_at_once() {
        let options = RoverRunOptions::new(0.0, RoverLink::InProcess);
        let error = run_rover(&one_leg((6.0, 8.0), (1.0, 1.0), (1.0, 1.0)), &options).unwrap_err();
        assert_eq!(
            error.to_string(),
            "target 2 is where vehicle 1 starts: there is nothing to drive"
        );
        let error = run_rover(&one_leg((1e9, 1e9), (1.0, 1.0), (1e9, 1e9)), &options).unwrap_err();
        assert!(
            matches!(error, RoverRunError::TooLong { cycles, .. } if cycles > 1e11),
            "{error}"
        );
    }

    /// With a 1 mm turning radius the lookahead was 2 mm, less than a cycle's travel, and the
    /// goal tolerance 0.1 mm, under the IPS noise: the rover spun at its start.
    #[test]
    fn an_agile_rover_drives_a_straight_line() {
        let scenario = one_leg((6.0, 8.0), (1.0, 1.0), (5.0, 7.0));
        let options = RoverRunOptions {
            min_turn_radius: 0.001,
            ..RoverRunOptions::new(0.0, RoverLink::InProcess)
        };
        let drive = run_rover(&scenario, &options).unwrap().drive;
        assert!(drive.distance_to_goal < 0.02, "{}", drive.distance_to_goal);
        assert!(drive.max_cross_track < 0.01, "{}", drive.max_cross_track);
        let length = (4.0_f64.powi(2) + 6.0_f64.powi(2)).sqrt();
        assert!(
            drive.driven_length < length + 0.05,
            "{}",
            drive.driven_length
        );
    }

    #[test]
    fn the_in_process_rover_drives_the_medium_route_to_the_goal() {
        let scenario = fig5_5();
        let report =
            run_rover(&scenario, &RoverRunOptions::new(0.1, RoverLink::InProcess)).unwrap();
        assert_eq!(report.plan.route_index, 1);
        let drive = &report.drive;
        assert!(drive.distance_to_goal < 0.1, "{}", drive.distance_to_goal);
        assert!(
            drive.max_cross_track > 0.0 && drive.max_cross_track < 0.2,
            "{}",
            drive.max_cross_track
        );
        assert!(drive.mean_cross_track <= drive.max_cross_track);
        // The filter tracks the IPS fixes to about a millimetre.
        assert!(
            drive.max_estimate_error < 2e-3,
            "{}",
            drive.max_estimate_error
        );
        assert_eq!(drive.trajectory.len(), drive.cycles);
        // About the path's length at 0.25 m/s, one cycle per 50 ms fix.
        let expected = report.plan.length / 0.25;
        assert!(
            (drive.duration - expected).abs() < 0.1 * expected,
            "{}",
            drive.duration
        );
        assert!(drive.driven_length > report.plan.length - 0.1);
        assert_eq!(report.link.link, "in-process");
        assert_eq!(report.link.fixes + report.link.dropouts, report.link.poses);
        assert!(report.link.fixes > 0);
        // Seeded: the same run twice is the same run.
        let again = run_rover(&scenario, &RoverRunOptions::new(0.1, RoverLink::InProcess)).unwrap();
        assert_eq!(again, report);
    }

    /// Pure pursuit rounds the path's corners, so at fig5-5's obstacle tips the drive cuts
    /// into an obstacle; planned with a clearance wider than that rounding it keeps out of
    /// every one, and the straight lane (narrower than twice the clearance) is closed.
    #[test]
    fn a_clearance_keeps_the_drive_out_of_the_obstacles() {
        let scenario = fig5_5();
        let drive = |clearance| {
            let mut options = RoverRunOptions::new(0.5, RoverLink::InProcess);
            options.clearance = clearance;
            run_rover(&scenario, &options).unwrap()
        };
        let touching = drive(0.0);
        let closest = touching.drive.closest_obstacle.unwrap();
        assert_eq!(closest.id, 2);
        assert!(closest.distance < -0.05, "{closest:?}");
        assert_eq!(touching.plan.route_count, 3);
        let clear = drive(0.15);
        assert_eq!(clear.plan.clearance, 0.15);
        let closest = clear.drive.closest_obstacle.unwrap();
        assert!(closest.distance > 0.0, "{closest:?}");
        // The planned path itself keeps the clearance: every waypoint but the ends is a
        // corner of a grown obstacle, 0.15 m from the obstacle or up to 2% more.
        let obstacles = scenario.initial_scene().unwrap().obstacles;
        for waypoint in &clear.plan.waypoints[1..clear.plan.waypoints.len() - 1] {
            let d = obstacles
                .iter()
                .map(|(_, o)| o.boundary_distance(waypoint.point()))
                .fold(f64::INFINITY, f64::min);
            assert!((0.15 - 1e-9..0.154).contains(&d), "{waypoint:?}: {d}");
        }
        assert_eq!(clear.plan.route_count, 2);
        // Nothing to come near: no approach.
        let mut open = scenario.clone();
        open.obstacles.clear();
        let report = run_rover(&open, &RoverRunOptions::new(0.0, RoverLink::InProcess)).unwrap();
        assert_eq!(report.drive.closest_obstacle, None);
    }

    #[test]
    fn a_clearance_that_cannot_be_kept_is_an_error() {
        let scenario = fig5_5();
        for bad in [-0.1, f64::NAN] {
            assert!(matches!(
                plan_rover_route(&scenario, 0.1, bad),
                Err(RoverRunError::InvalidClearance(_))
            ));
        }
        // The start is 1.13 m from both obstacles' bottom corners; the first is named.
        let error = plan_rover_route(&scenario, 0.1, 1.2).unwrap_err();
        assert_eq!(
            error.to_string(),
            "vehicle 1 at (1, 0.8) is within the clearance (1.2 m) of obstacle 1"
        );
        // A U-shaped obstacle whose notch is 0.4 m wide.
        let mut scenario = fig5_5();
        scenario.obstacles = vec![crate::Obstacle {
            id: 5,
            vertices: [
                (2.0, 3.0),
                (4.4, 3.0),
                (4.4, 5.0),
                (3.4, 5.0),
                (3.4, 4.0),
                (3.0, 4.0),
                (3.0, 5.0),
                (2.0, 5.0),
            ]
            .iter()
            .map(|&(x, y)| Position(x, y))
            .collect(),
        }];
        assert!(plan_rover_route(&scenario, 0.1, 0.15).is_ok());
        assert_eq!(
            plan_rover_route(&scenario, 0.1, 0.25)
                .unwrap_err()
                .to_string(),
            "obstacle 5: cannot keep the clearance: a margin of 0.25 is too wide for the \
             polygon's notches: the grown outline would fold over itself"
        );
    }

    #[test]
    fn the_simulated_server_is_driven_over_loopback_tcp() {
        let report = run_rover(
            &fig5_5(),
            &RoverRunOptions::new(0.0, RoverLink::SimulatedServer),
        )
        .unwrap();
        assert_eq!(report.plan.route_index, 0);
        let server = report.link.server.expect("the server's side");
        assert!(server.closed_by_client);
        let goal = Point::new(4.0, 7.4);
        let end = server.final_position.point();
        assert!((end - goal).norm() < 0.1, "the robot ended at {end:?}");
        // The client's trajectory is the robot's odometry, in the scenario's frame.
        let last = report.drive.trajectory.last().unwrap().point();
        assert!((last - end).norm() < 0.05, "{last:?} against {end:?}");
        assert!(
            report.drive.max_cross_track < 0.2,
            "{}",
            report.drive.max_cross_track
        );
        assert_eq!(
            report.link.robot_identity,
            ["SimRobot", "Pioneer", "p3dx-sim"]
        );
        assert_eq!(report.link.bad_frames + report.link.malformed_packets, 0);
        assert!(report.link.frames >= report.link.poses);
    }

    #[test]
    fn a_silent_robot_is_a_timeout_and_is_told_to_stop() {
        let server = SimulatedRobotServer::start(ServerConfig {
            sip_period: Duration::from_millis(5),
            time_scale: 20.0,
            max_duration: Duration::from_secs(20),
            silent_after_sips: Some(10),
            start: Pose::new(1.0, 0.8, 1.0),
            ..ServerConfig::default()
        })
        .unwrap();
        let mut options = RoverRunOptions::new(0.1, RoverLink::Tcp(server.address().to_string()));
        options.link_config.timeout = Duration::from_millis(300);
        let error = run_rover(&fig5_5(), &options).unwrap_err();
        assert!(
            matches!(&error, RoverRunError::Link(LinkError::Timeout { .. })),
            "{error}"
        );
        assert!(
            error.to_string().ends_with("the robot was told to stop"),
            "{error}"
        );
        let seen = server.join();
        assert_eq!(seen.sips_sent, 10);
        // The drive command answering the last packet, then the stop.
        assert!(
            seen.commands_after_silence
                .windows(2)
                .any(|w| w == [Command::Vel(0), Command::RVel(0)]),
            "{:?}",
            seen.commands_after_silence
        );
    }

    #[test]
    fn nothing_at_the_address_is_a_connection_error() {
        let address = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .to_string();
        let error = run_rover(
            &fig5_5(),
            &RoverRunOptions::new(0.0, RoverLink::Tcp(address.clone())),
        )
        .unwrap_err();
        assert!(
            matches!(&error, RoverRunError::Connect { address: a, error: LinkError::Connect { .. } } if *a == address),
            "{error}"
        );
    }
}
