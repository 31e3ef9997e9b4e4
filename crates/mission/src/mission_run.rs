//! The mission loop, the thesis's BRAIN (Fig. 1-1, Fig. 2-1): the team flies its plan in
//! simulated time, the world changes, and every change asks for a replan: the cost map is
//! updated (incrementally or from scratch, thesis sec. 2.2), RHTA reassigns the targets, and
//! the path planner gives each vehicle its waypoints (the cost map's shortest paths, or ARSP's
//! robust ones with an alpha, thesis sec. 3.5).
//!
//! What the loop decides where the thesis is silent (see `docs/mission.md`):
//! - Replans happen at the start and at each moment at which scenario events fire (all the
//!   events of one moment make one replan). A visit does not replan: RHTA's plan already
//!   orders every reachable target, so the vehicle flies on to its next one.
//! - A vehicle flies its waypoints at its speed; it visits a target when it gets there, once
//!   the target's window is open and every target it must follow has been visited with the
//!   gap; until then it loiters at the target. A vehicle that would get there after the
//!   window closes skips it, and the target is reported as missed.
//! - At a replan each vehicle is where it has flown to (the cost map sees a moved vehicle). A
//!   vehicle strictly inside an obstacle that pops up is lost with it.
//! - A visited target's "after" constraints are met: its followers get their gap as the
//!   opening of their window. An "after" naming a target that is removed without a visit is
//!   dropped; one naming a target that has not popped up yet keeps its follower out of the
//!   plan until it does.
//! - With an alpha, the distances that RHTA sees are ARSP's `mean + alpha * variance` (the
//!   arc variances of [`UncertaintyField`]), and each leg is ARSP's path; the flight time is
//!   still the path's length over the speed.

use std::collections::{BTreeMap, BTreeSet, HashMap, VecDeque};
use std::sync::Arc;
use std::time::Instant;

use serde::{Deserialize, Serialize};
use uavplan_costmap::{
    CostMap, CostmapError, GraphDelta, NodeKey, Scene, VisibilityGraph, WorldChange,
};
use uavplan_geom::{Point, Polygon, ShortNumber, segment_enters_interior, within_rounding_outside};
use uavplan_rhta::{
    Assignment, Problem, RhtaError, RhtaOptions, SolveRecord, SolveStatus, TargetSpec,
    UnassignedReason, VehicleSpec,
};
use uavplan_robust_path::{ArspTree, KeyedUncertainGraph, arsp};

use crate::{Event, Position, Scenario, Target, TimedEvent, UncertaintyField, Vehicle};

/// How the cost map is brought up to date at a replan.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CostMapMode {
    /// Update the visibility graph for each change and repair the affected rows of the cost
    /// map (thesis sec. 2.2).
    #[default]
    Incremental,
    /// Rebuild the visibility graph and run Dijkstra from every target (the same map the
    /// incremental mode keeps, `CostMap::to_targets`), or with `--alpha` ARSP's trees.
    Scratch,
}

/// The task assigner a replan calls. All three take the same problem and
/// [`RhtaOptions`], so a mission flown with each compares them in the loop, by what the
/// visits earned ([`MissionReport::earned`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Assigner {
    /// RHTA ([`uavplan_rhta::plan`]): petals of up to [`RhtaOptions::horizon`] targets, one
    /// MILP per horizon (the thesis's planner).
    #[default]
    Rhta,
    /// The greedy baseline ([`uavplan_rhta::greedy`]): round by round, each vehicle takes
    /// its best next target. No MILP.
    Greedy,
    /// The exact baseline ([`uavplan_rhta::exact`]): one MILP over every ordered subset of
    /// the targets. Only small problems are practical: past [`RhtaOptions::max_petals`] it
    /// fails and the replan falls back to greedy ([`ReplanRecord::fallback`]); at
    /// [`RhtaOptions::time_limit`] before any choice it falls back to greedy itself (a
    /// fallback solve).
    Exact,
}

impl Assigner {
    /// Its name on the command line and in the JSON: `rhta`, `greedy` or `exact`.
    pub fn name(self) -> &'static str {
        match self {
            Assigner::Rhta => "rhta",
            Assigner::Greedy => "greedy",
            Assigner::Exact => "exact",
        }
    }

    /// The assignment of `problem` by this assigner, without the mission's fallback: an
    /// assigner that fails (the exact one past its petal cap, say) returns its error.
    pub fn assign(self, problem: &Problem, options: &RhtaOptions) -> Result<Assignment, RhtaError> {
        match self {
            Assigner::Rhta => uavplan_rhta::plan(problem, options),
            Assigner::Greedy => uavplan_rhta::greedy(problem, options),
            Assigner::Exact => uavplan_rhta::exact(problem, options),
        }
    }
}

impl std::fmt::Display for Assigner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The parameters of a mission run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MissionOptions {
    /// How the cost map is updated.
    pub costmap: CostMapMode,
    /// `None`: nominal shortest paths. `Some(alpha)`: ARSP with this alpha (`>= 0`).
    pub alpha: Option<f64>,
    /// The task assigner of every replan.
    pub assigner: Assigner,
    /// The task assignment's parameters (horizon, discount, time limit).
    pub rhta: RhtaOptions,
}

impl Default for MissionOptions {
    fn default() -> Self {
        MissionOptions {
            costmap: CostMapMode::Incremental,
            alpha: None,
            assigner: Assigner::Rhta,
            rhta: RhtaOptions::default(),
        }
    }
}

/// Seconds spent in each phase of one replan.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ReplanSeconds {
    /// Building or updating the visibility graph.
    pub visibility: f64,
    /// The cost map's Dijkstra runs (or their refresh), or ARSP's trees.
    pub dijkstra: f64,
    /// RHTA.
    pub assignment: f64,
    /// Extracting each vehicle's waypoints.
    pub paths: f64,
}

impl ReplanSeconds {
    /// The whole replan.
    pub fn total(&self) -> f64 {
        self.visibility + self.dijkstra + self.assignment + self.paths
    }

    /// The cost map's part: visibility graph and Dijkstra (thesis Fig. 2-2).
    pub fn cost_map(&self) -> f64 {
        self.visibility + self.dijkstra
    }
}

/// One vehicle's plan as a replan made it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlannedRoute {
    /// The vehicle.
    pub vehicle: u32,
    /// Its targets, in visiting order.
    pub targets: Vec<u32>,
    /// RHTA's planned visit time of each target.
    pub arrivals: Vec<f64>,
    /// The waypoints, from the vehicle's position through every target.
    pub waypoints: Vec<Position>,
    /// The route's length.
    pub length: f64,
    /// The route's cost variance (0 without uncertainty regions).
    pub variance: f64,
    /// With robust planning ([`MissionOptions::alpha`]): the nominal waypoints through the
    /// same targets in the same order (each leg the shortest path, regions ignored), to show
    /// beside the robust ones; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nominal_waypoints: Option<Vec<Position>>,
}

/// A target that a replan could not assign, or that the mission ended without visiting.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct UnassignedTarget {
    /// The target.
    pub target: u32,
    /// Why (in JSON, in words: its `Display`).
    #[serde(serialize_with = "in_words")]
    pub reason: LeftOutReason,
}

/// Why a target was left unvisited: task assignment's reason, or one of the mission loop's
/// own. [`LeftOutReason::code`] is the machine name, `Display` the same in words.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LeftOutReason {
    /// Task assignment could not give it to any vehicle.
    Assignment(UnassignedReason),
    /// It must follow a target that has not popped up yet (that target's id).
    PredecessorNotFound(u32),
    /// A vehicle reached it after its window closed.
    WindowMissed {
        /// The vehicle.
        vehicle: u32,
        /// When it got there.
        time: f64,
        /// When the window closed.
        close: f64,
    },
    /// Every vehicle was lost.
    AllVehiclesLost,
    /// The mission ended without a visit.
    NotVisited,
    /// The mission stopped (at its time limit) before a visit.
    InFlight,
}

impl LeftOutReason {
    /// The machine name: task assignment's (`docs/rhta.md`), or `predecessor_not_found`,
    /// `window_missed`, `all_vehicles_lost`, `not_visited`, `in_flight` (`docs/mission.md`).
    pub fn code(&self) -> &'static str {
        match self {
            LeftOutReason::Assignment(reason) => reason.code(),
            LeftOutReason::PredecessorNotFound(_) => "predecessor_not_found",
            LeftOutReason::WindowMissed { .. } => "window_missed",
            LeftOutReason::AllVehiclesLost => "all_vehicles_lost",
            LeftOutReason::NotVisited => "not_visited",
            LeftOutReason::InFlight => "in_flight",
        }
    }

    /// The target it must follow, when that is the reason.
    pub fn predecessor(&self) -> Option<u32> {
        match *self {
            LeftOutReason::Assignment(UnassignedReason::PredecessorUnservable(id))
            | LeftOutReason::PredecessorNotFound(id) => Some(id),
            _ => None,
        }
    }
}

impl std::fmt::Display for LeftOutReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            LeftOutReason::Assignment(reason) => reason.fmt(f),
            LeftOutReason::PredecessorNotFound(id) => {
                write!(f, "it must follow target {id}, which is not found yet")
            }
            LeftOutReason::WindowMissed {
                vehicle,
                time,
                close,
            } => write!(
                f,
                "vehicle {vehicle} reached it at t={time:.3}, after its window closed at {}",
                ShortNumber(close)
            ),
            LeftOutReason::AllVehiclesLost => f.write_str("every vehicle was lost"),
            LeftOutReason::NotVisited => f.write_str("no vehicle got to it"),
            LeftOutReason::InFlight => f.write_str("not visited yet"),
        }
    }
}

fn in_words<S: serde::Serializer>(
    reason: &LeftOutReason,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    serializer.collect_str(reason)
}

/// One replan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReplanRecord {
    /// Mission time.
    pub time: f64,
    /// What asked for it: `start`, or the labels of the events of that moment.
    pub trigger: String,
    /// Each live vehicle's targets, in order.
    pub assignment: BTreeMap<u32, Vec<u32>>,
    /// Each live vehicle's route.
    pub routes: Vec<PlannedRoute>,
    /// The targets left out, with why.
    pub unassigned: Vec<UnassignedTarget>,
    /// The assignment's total score, as its assigner measures it (from the replan's time).
    pub score: f64,
    /// Time of each phase.
    pub seconds: ReplanSeconds,
    /// The assigner's MILP solves (none for the greedy one).
    pub solves: Vec<SolveRecord>,
    /// Why the replan fell back to the greedy assignment, when its assigner returned an error
    /// (say, the exact assigner's petals past [`RhtaOptions::max_petals`]): the assigner and
    /// its error. Its [`ReplanRecord::solves`] then end with a [`SolveStatus::Fallback`]
    /// record, timing the greedy assignment. A fallback inside the assigner (a time limit
    /// reached before any choice, HiGHS failing: `docs/rhta.md`, "Robustness") is only a
    /// fallback solve; this stays `None`.
    pub fallback: Option<String>,
    /// Nodes and edges of the visibility graph.
    pub graph_size: (usize, usize),
}

/// A target visited.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Visit {
    /// The target.
    pub target: u32,
    /// The vehicle.
    pub vehicle: u32,
    /// Mission time of the visit.
    pub time: f64,
    /// The target's value.
    pub value: f64,
    /// The replan whose plan the vehicle flew (its index in [`MissionReport::replans`]): a
    /// visit at the time of a replan came after it exactly when this is that replan.
    pub plan: usize,
}

/// What a mission's visits earned.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Earned {
    /// The sum of the visited targets' values.
    pub value: f64,
    /// The same, each visit discounted to the mission's start as RHTA scores a visit:
    /// `value * discount^time` ([`RhtaOptions::discount`], time in seconds from 0).
    pub discounted: f64,
    /// The discount used.
    pub discount: f64,
}

impl Earned {
    /// What `visits` earned, discounted by `discount` per second from time 0.
    pub fn of(visits: &[Visit], discount: f64) -> Earned {
        // Folds from +0 (an empty `sum` of floats is -0).
        Earned {
            value: visits.iter().fold(0.0, |sum, v| sum + v.value),
            discounted: visits
                .iter()
                .fold(0.0, |sum, v| sum + v.value * discount.powf(v.time)),
            discount,
        }
    }
}

/// A vehicle lost during the mission.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LostVehicle {
    /// The vehicle.
    pub vehicle: u32,
    /// Mission time.
    pub time: f64,
    /// Why: a `VehicleLost` event, or the obstacle that popped up over it.
    pub cause: String,
    /// The replan the loss asked for (its index in [`MissionReport::replans`]: the replan of
    /// the events of that moment); `None` when no vehicle was left to replan for.
    pub replan: Option<usize>,
}

/// How the mission ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MissionEnd {
    /// Every vehicle finished its plan and no event was left.
    Complete,
    /// The last vehicle was lost.
    AllVehiclesLost,
    /// Not ended: the report of a [`MissionState`] still in flight, up to its clock.
    InFlight,
}

/// Where a vehicle was, over the mission.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Trajectory {
    /// The vehicle.
    pub vehicle: u32,
    /// `(time, position)` at the start, at every waypoint passed, at every replan, and at
    /// the end (or its loss); straight flight in between, except between two points of the
    /// same time: there a `VehicleMoved` event put the vehicle elsewhere.
    pub points: Vec<(f64, Position)>,
}

/// Everything a mission run did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MissionReport {
    /// The scenario's name.
    pub scenario: String,
    /// Every replan, in time order.
    pub replans: Vec<ReplanRecord>,
    /// Every visit, in time order.
    pub visited: Vec<Visit>,
    /// The targets never visited, with why (those removed by an event are in `removed`).
    pub unassigned: Vec<UnassignedTarget>,
    /// The targets removed by a `RemoveTarget` event before any vehicle visited them, and not
    /// popped up again (a target moved under its own id is not removed): the mission time of
    /// the event, by target id.
    pub removed: BTreeMap<u32, f64>,
    /// The vehicles lost.
    pub lost: Vec<LostVehicle>,
    /// The alpha of robust planning ([`MissionOptions::alpha`]); `None` for nominal paths.
    pub alpha: Option<f64>,
    /// The task assigner of the replans ([`MissionOptions::assigner`]).
    pub assigner: Assigner,
    /// What the visits earned.
    pub earned: Earned,
    /// How it ended.
    pub end: MissionEnd,
    /// Mission time of the end: the last visit, event or loss. A mission ends when its last
    /// vehicle is lost (at the start, with no vehicle at all), and the events after that
    /// never happen: the report knows nothing of them.
    pub end_time: f64,
    /// Each vehicle's flight, by id.
    pub trajectories: Vec<Trajectory>,
}

impl MissionReport {
    /// The report with every measured second set to zero (each replan's phases and each of
    /// RHTA's solves): what the same scenario and options must give again, in either
    /// cost-map mode.
    ///
    /// ```
    /// # use uavplan_mission::{CostMapMode, MissionOptions, Scenario, run_mission};
    /// # let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/tiny.ron");
    /// let scenario = Scenario::load(path.as_ref())?;
    /// let incremental = run_mission(&scenario, &MissionOptions::default())?;
    /// let scratch = run_mission(
    ///     &scenario,
    ///     &MissionOptions { costmap: CostMapMode::Scratch, ..MissionOptions::default() },
    /// )?;
    /// assert_eq!(incremental.untimed(), scratch.untimed());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn untimed(&self) -> MissionReport {
        let mut report = self.clone();
        for replan in &mut report.replans {
            replan.seconds = ReplanSeconds::default();
            for solve in &mut replan.solves {
                solve.seconds = 0.0;
            }
        }
        report
    }
}

/// Why a mission could not run.
#[derive(Debug, thiserror::Error)]
pub enum MissionError {
    /// A polygon of the scenario is invalid (the scenario was not validated).
    #[error("obstacle, SAM site or region {0}: {1}")]
    Polygon(u32, uavplan_geom::PolygonError),
    /// The cost map refused the world.
    #[error("cost map: {0}")]
    Costmap(CostmapError),
    /// The task assignment refused the problem.
    #[error("task assignment: {0}")]
    Assignment(RhtaError),
    /// The robust planner refused the graph.
    #[error("robust path: {0}")]
    Robust(String),
    /// A parameter is out of range.
    #[error("{0}")]
    Options(String),
}

from_causes!(MissionError {
    Costmap(CostmapError),
    Assignment(RhtaError),
});

/// Slack on time comparisons (seconds): float sums of leg times may land a hair past a
/// window's close.
const TIME_SLACK: f64 = 1e-6;

/// Flies `scenario` from the start to the end of its plan and events. Deterministic: the same
/// scenario and options give the same replans, visits and trajectories (only the measured
/// seconds differ).
///
/// ```
/// use uavplan_mission::{MissionOptions, Scenario, run_mission};
///
/// let scenario = Scenario::from_ron_str(r#"(
///   name: "two targets",
///   world: (min: (0.0, 0.0), max: (100.0, 100.0)),
///   vehicles: [(id: 1, position: (10.0, 5.0), speed: 1.0)],
///   targets: [
///     (id: 1, position: (50.0, 80.0), value: 100.0),
///     (id: 2, position: (90.0, 80.0), value: 100.0),
///   ],
///   obstacles: [(id: 1, vertices: [(20.0, 20.0), (60.0, 20.0), (60.0, 40.0), (20.0, 40.0)])],
///   events: [(time: 30.0, event: RemoveTarget(2))],
/// )"#, "example.ron")?;
/// let report = run_mission(&scenario, &MissionOptions::default())?;
/// assert_eq!(report.replans.len(), 2);
/// assert_eq!(report.replans[1].trigger, "RemoveTarget(2)");
/// assert_eq!(report.visited.len(), 1);
/// assert_eq!(report.visited[0].target, 1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run_mission(
    scenario: &Scenario,
    options: &MissionOptions,
) -> Result<MissionReport, MissionError> {
    let mut mission = MissionState::start(scenario, options)?;
    while mission.step()? {}
    Ok(mission.report())
}

/// A mission in flight, one moment at a time: what [`run_mission`] flies to the end. It can be
/// cloned, to fly another future from the same moment, and the events it has not fired yet can
/// be replaced: a user changing the world while it flies, as the GUI does. Flying a state to
/// the end gives what [`run_mission`] gives for its scenario with the events it ended with.
///
/// ```
/// use uavplan_mission::{Event, MissionOptions, MissionState, Scenario, TimedEvent, run_mission};
///
/// let mut scenario = Scenario::from_ron_str(r#"(
///   name: "two vehicles",
///   world: (min: (0.0, 0.0), max: (100.0, 100.0)),
///   vehicles: [
///     (id: 1, position: (10.0, 5.0), speed: 1.0),
///     (id: 2, position: (90.0, 5.0), speed: 1.0),
///   ],
///   targets: [
///     (id: 1, position: (10.0, 80.0), value: 100.0),
///     (id: 2, position: (90.0, 80.0), value: 100.0),
///   ],
/// )"#, "example.ron")?;
/// let options = MissionOptions::default();
/// let mut mission = MissionState::start(&scenario, &options)?;
/// assert_eq!(mission.replans().len(), 1);
///
/// // While it flies, vehicle 2 is lost at t = 20: vehicle 1 takes both targets.
/// let mut events = mission.scenario().events.clone();
/// events.push(TimedEvent { time: 20.0, event: Event::VehicleLost(2) });
/// mission.set_events(events.clone())?;
/// while mission.step()? {}
/// let report = mission.report();
/// assert_eq!(report.replans[1].trigger, "VehicleLost(2)");
/// assert_eq!(report.visited.len(), 2);
///
/// scenario.events = events;
/// let whole = run_mission(&scenario, &options)?;
/// assert_eq!(whole.visited, report.visited);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct MissionState {
    mission: Mission,
    /// Whether the last [`MissionState::step`] found nothing left to fly.
    over: bool,
}

impl MissionState {
    /// The mission at time 0, after its start replan.
    pub fn start(
        scenario: &Scenario,
        options: &MissionOptions,
    ) -> Result<MissionState, MissionError> {
        check_options(options)?;
        let mut mission = Mission::new(scenario.clone(), *options)?;
        mission.replan("start".to_owned())?;
        Ok(MissionState {
            mission,
            over: false,
        })
    }

    /// Flies to the next moment (the next visits, or the next events), handles it and
    /// replans; `false`, and nothing done, when nothing is left to fly.
    pub fn step(&mut self) -> Result<bool, MissionError> {
        if !self.over && !self.mission.step()? {
            self.over = true;
        }
        Ok(!self.over)
    }

    /// The time of the moment the next [`MissionState::step`] flies to; `None` when
    /// nothing is left to fly.
    pub fn next_moment(&self) -> Option<f64> {
        if self.over {
            return None;
        }
        self.mission.next_moment().map(|moment| moment.time)
    }

    /// The mission time.
    pub fn now(&self) -> f64 {
        self.mission.now
    }

    /// Every replan so far, in time order.
    pub fn replans(&self) -> &[ReplanRecord] {
        &self.mission.replans
    }

    /// The scenario as flown, with the events set last.
    pub fn scenario(&self) -> &Scenario {
        &self.mission.scenario
    }

    /// How many of the scenario's events have fired.
    pub fn fired_events(&self) -> usize {
        self.mission.next_event
    }

    /// Replaces the scenario's events. The ones already fired must stay, first and unchanged;
    /// the others must be in time order and not before [`MissionState::now`]. On error
    /// nothing changes.
    pub fn set_events(&mut self, events: Vec<TimedEvent>) -> Result<(), MissionError> {
        let fired = self.mission.next_event;
        if events.get(..fired) != Some(&self.mission.scenario.events[..fired]) {
            return Err(MissionError::Options(format!(
                "the {fired} event{} fired by t = {} cannot change",
                if fired == 1 { "" } else { "s" },
                self.now()
            )));
        }
        if let Some(early) = events[fired..].iter().find(|e| e.time < self.now()) {
            return Err(MissionError::Options(format!(
                "event {} at t = {} is before the mission time {}",
                early.event.label(),
                early.time,
                self.now()
            )));
        }
        if events.windows(2).any(|w| w[1].time < w[0].time) {
            return Err(MissionError::Options(
                "events must be in non-decreasing time order".to_owned(),
            ));
        }
        self.mission.scenario.events = events;
        self.over = false;
        Ok(())
    }

    /// Adds one event, after the scenario's events of its time; as [`MissionState::set_events`],
    /// it may not be before [`MissionState::now`].
    pub fn add_event(&mut self, event: TimedEvent) -> Result<(), MissionError> {
        let mut events = self.mission.scenario.events.clone();
        let at = events.partition_point(|e| e.time <= event.time);
        events.insert(at, event);
        self.set_events(events)
    }

    /// The vehicles still flying, by id.
    pub fn live_vehicles(&self) -> Vec<u32> {
        self.mission.vehicles.keys().copied().collect()
    }

    /// The report of what was flown: [`MissionEnd::InFlight`], ending now, until
    /// [`MissionState::step`] has found nothing left to fly.
    pub fn report(&self) -> MissionReport {
        self.mission.report(self.over)
    }
}

/// The task assignment that [`run_mission`]'s first replan solves: the scenario's vehicles
/// and initial targets on its initial cost map (ARSP's `mean + alpha * variance` with
/// [`MissionOptions::alpha`]), and the targets kept out of it with the reason (those that
/// must follow a target that pops up later). `uavplan assign` solves it with any
/// [`RhtaOptions`].
///
/// ```
/// use uavplan_mission::{MissionOptions, Scenario, start_assignment_problem};
///
/// let scenario = Scenario::from_ron_str(r#"(
///   name: "two targets",
///   world: (min: (0.0, 0.0), max: (100.0, 100.0)),
///   vehicles: [(id: 1, position: (10.0, 5.0), speed: 1.0)],
///   targets: [
///     (id: 1, position: (50.0, 80.0), value: 100.0),
///     (id: 2, position: (90.0, 80.0), value: 100.0),
///   ],
/// )"#, "example.ron")?;
/// let (problem, left_out) = start_assignment_problem(&scenario, &MissionOptions::default())?;
/// let assignment = uavplan_rhta::plan(&problem, &uavplan_rhta::RhtaOptions::default())?;
/// assert_eq!(assignment.vehicles[0].targets, vec![1, 2]);
/// assert!(left_out.is_empty());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn start_assignment_problem(
    scenario: &Scenario,
    options: &MissionOptions,
) -> Result<(Problem, Vec<UnassignedTarget>), MissionError> {
    check_options(options)?;
    let mut mission = Mission::new(scenario.clone(), *options)?;
    mission.update_cost_map(&mut ReplanSeconds::default())?;
    mission.problem()
}

fn check_options(options: &MissionOptions) -> Result<(), MissionError> {
    if let Some(alpha) = options.alpha
        && !(alpha.is_finite() && alpha >= 0.0)
    {
        return Err(MissionError::Options(format!(
            "alpha must be finite and >= 0, not {}",
            ShortNumber(alpha)
        )));
    }
    options.rhta.validate()?;
    Ok(())
}

/// A live vehicle and where its plan takes it.
#[derive(Clone)]
struct LiveVehicle {
    spec: Vehicle,
    position: Point,
    /// Where the straight flight to the next waypoint began: the position at the last
    /// replan, or the last waypoint reached. The vehicle is on the segment from it to the
    /// next waypoint (in exact terms; `position` is that point rounded).
    segment_start: Point,
    /// The legs still to fly: each the waypoints to one target, the target last.
    legs: VecDeque<Leg>,
}

#[derive(Clone)]
struct Leg {
    target: u32,
    waypoints: VecDeque<Point>,
}

impl LiveVehicle {
    /// The length still to fly on the current leg.
    fn remaining_length(&self) -> f64 {
        let Some(leg) = self.legs.front() else {
            return 0.0;
        };
        let mut at = self.position;
        let mut length = 0.0;
        for &p in &leg.waypoints {
            length += (p - at).norm();
            at = p;
        }
        length
    }

    /// Puts the vehicle at `point`, a point of its path known exactly (its start, a
    /// waypoint, a visited target, where an event moved it): the straight flight from there
    /// to its next waypoint begins there.
    fn place(&mut self, point: Point) {
        self.position = point;
        self.segment_start = point;
    }

    /// Flies from `from` to `to` (mission times) along the current leg, stopping at its
    /// target; records each waypoint passed.
    ///
    /// A point in mid-segment is rounded, and along an obstacle's side (which the visibility
    /// graph's edges may follow) it can round a hair inside: it is moved out within
    /// rounding ([`within_rounding_outside`]), and where no point near it is outside every
    /// obstacle (a seam two obstacles share, of zero width) the vehicle stays where it was,
    /// a point known to be outside: it loses the progress of this flight's last stretch.
    fn advance<'a>(
        &mut self,
        from: f64,
        to: f64,
        trajectory: &mut Vec<(f64, Position)>,
        obstacles: impl Iterator<Item = &'a Polygon> + Clone,
    ) {
        let start = from.max(self.spec.available_at);
        if to <= start {
            return;
        }
        let Some(leg) = self.legs.front_mut() else {
            return;
        };
        let mut budget = (to - start) * self.spec.speed;
        let mut clock = start;
        while let Some(&next) = leg.waypoints.front() {
            let step = (next - self.position).norm();
            if step <= budget {
                budget -= step;
                clock += step / self.spec.speed;
                // `place`, with the leg borrowed.
                self.position = next;
                self.segment_start = next;
                leg.waypoints.pop_front();
                trajectory.push((clock, position_of(next)));
            } else {
                let along = self.position + (next - self.position) * (budget / step);
                if let Some(free) = within_rounding_outside(along, obstacles) {
                    self.position = free;
                }
                break;
            }
        }
    }

    /// Whether the vehicle flies along a side of `polygon` rather than into it: its
    /// current segment does not enter the polygon's interior (exactly), though its rounded
    /// position may lie a hair inside.
    fn flies_along(&self, polygon: &Polygon) -> bool {
        self.legs
            .front()
            .and_then(|leg| leg.waypoints.front())
            .is_some_and(|&next| !segment_enters_interior(self.segment_start, next, polygon))
    }
}

fn position_of(p: Point) -> Position {
    Position(p.x, p.y)
}

/// The cost map in use: nominal (the cost map's table) or robust (one ARSP tree per target).
#[derive(Clone)]
enum Costs {
    Nominal(CostMap),
    Robust {
        graph: KeyedUncertainGraph,
        trees: HashMap<NodeKey, ArspTree>,
    },
}

impl Costs {
    fn distance(&self, from: NodeKey, to: NodeKey) -> Option<f64> {
        match self {
            Costs::Nominal(costs) => costs.cost(from, to),
            Costs::Robust { graph, trees } => trees.get(&to)?.objective(graph.node(from)?),
        }
    }

    /// The waypoints from `from` to `to`, both ends included, with the length and variance.
    fn route(
        &self,
        visibility: &VisibilityGraph,
        field: &UncertaintyField,
        from: NodeKey,
        to: NodeKey,
    ) -> Option<(Vec<Point>, f64, f64)> {
        match self {
            Costs::Nominal(costs) => {
                let path = costs.path(visibility, from, to)?;
                // The nominal path ignores the regions, but still crosses them.
                let variance = path
                    .waypoints
                    .windows(2)
                    .map(|w| field.variance(w[0], w[1]))
                    .sum();
                Some((path.waypoints, path.length, variance))
            }
            Costs::Robust { graph, trees } => {
                let tree = trees.get(&to)?;
                let origin = graph.node(from)?;
                let path = tree.path_from(origin)?;
                let waypoints: Vec<Point> = path
                    .nodes()
                    .iter()
                    .map(|&n| {
                        graph
                            .graph
                            .position(n)
                            .expect("visibility nodes have positions")
                    })
                    .collect();
                let length = waypoints.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
                Some((waypoints, length, tree.variance(origin)?))
            }
        }
    }
}

/// The next moment of a flight: when, and the vehicles' visit times.
struct Moment {
    time: f64,
    /// Each vehicle that can visit the target of its current leg, with when.
    visits: Vec<(u32, f64)>,
    /// The earliest of those.
    first_visit: Option<f64>,
}

#[derive(Clone)]
struct Mission {
    /// The scenario as flown: its events are the ones [`MissionState::set_events`] set last.
    scenario: Scenario,
    options: MissionOptions,
    field: UncertaintyField,
    now: f64,
    next_event: usize,
    vehicles: BTreeMap<u32, LiveVehicle>,
    targets: BTreeMap<u32, Target>,
    obstacles: BTreeMap<u32, Polygon>,
    /// Targets visited, with the time.
    visit_times: BTreeMap<u32, f64>,
    /// Targets that can no longer be visited (window missed), with why.
    missed: BTreeMap<u32, LeftOutReason>,
    /// The visibility graph and the costs on it; `None` until the first replan builds them.
    /// Shared between the clones of a state (the GUI keeps one per moment) until a replan
    /// changes them.
    planning: Option<Arc<(VisibilityGraph, Costs)>>,
    /// Changes the cost map has not seen yet (incremental mode).
    pending: Vec<WorldChange>,
    replans: Vec<ReplanRecord>,
    visits: Vec<Visit>,
    /// Targets removed by an event before a visit, with the time.
    removed: BTreeMap<u32, f64>,
    lost: Vec<LostVehicle>,
    trajectories: BTreeMap<u32, Vec<(f64, Position)>>,
}

/// One incremental update of the graph, timed as visibility, then the refresh of the nominal
/// costs after it, timed as Dijkstra (robust costs are recomputed after all the updates).
fn timed_update(
    graph: &mut VisibilityGraph,
    costs: &mut Costs,
    seconds: &mut ReplanSeconds,
    update: impl FnOnce(&mut VisibilityGraph) -> Result<GraphDelta, CostmapError>,
) -> Result<(), MissionError> {
    let start = Instant::now();
    let delta = update(graph)?;
    seconds.visibility += start.elapsed().as_secs_f64();
    if let Costs::Nominal(costs) = costs {
        let start = Instant::now();
        costs.refresh(graph, &delta);
        seconds.dijkstra += start.elapsed().as_secs_f64();
    }
    Ok(())
}

impl Mission {
    fn new(scenario: Scenario, options: MissionOptions) -> Result<Self, MissionError> {
        let scene = scenario
            .initial_scene()
            .map_err(|(id, e)| MissionError::Polygon(id, e))?;
        let field = UncertaintyField::of_scenario(&scenario)
            .map_err(|(id, e)| MissionError::Polygon(id, e))?;
        let vehicles = scenario
            .vehicles
            .iter()
            .map(|v| {
                let live = LiveVehicle {
                    spec: v.clone(),
                    position: v.position.point(),
                    segment_start: v.position.point(),
                    legs: VecDeque::new(),
                };
                (v.id, live)
            })
            .collect();
        let trajectories = scenario
            .vehicles
            .iter()
            .map(|v| (v.id, vec![(0.0, v.position)]))
            .collect();
        let targets = scenario.targets.iter().map(|t| (t.id, t.clone())).collect();
        Ok(Mission {
            scenario,
            options,
            field,
            now: 0.0,
            next_event: 0,
            vehicles,
            targets,
            obstacles: scene.obstacles.into_iter().collect(),
            visit_times: BTreeMap::new(),
            missed: BTreeMap::new(),
            planning: None,
            pending: Vec::new(),
            replans: Vec::new(),
            visits: Vec::new(),
            removed: BTreeMap::new(),
            lost: Vec::new(),
            trajectories,
        })
    }

    fn scene(&self) -> Scene {
        Scene {
            vehicles: self
                .vehicles
                .iter()
                .map(|(&id, v)| (id, v.position))
                .collect(),
            targets: self
                .targets
                .iter()
                .map(|(&id, t)| (id, t.position.point()))
                .collect(),
            obstacles: self
                .obstacles
                .iter()
                .map(|(&id, p)| (id, p.clone()))
                .collect(),
            bounds: Some(self.scenario.world.bounds()),
        }
    }

    /// The time at which each vehicle visits the target of its current leg, if it can
    /// (`None`: it has no leg, or it waits for a target it must follow).
    fn visit_time(&self, vehicle: &LiveVehicle) -> Option<f64> {
        let leg = vehicle.legs.front()?;
        let depart = self.now.max(vehicle.spec.available_at);
        let mut time = depart + vehicle.remaining_length() / vehicle.spec.speed;
        let target = self.targets.get(&leg.target)?;
        if let Some(window) = target.window {
            time = time.max(window.open);
        }
        for after in &target.after {
            if let Some(&visited) = self.visit_times.get(&after.target) {
                time = time.max(visited + after.gap);
            } else if self.targets.contains_key(&after.target) {
                return None;
            }
        }
        Some(time)
    }

    /// Flies to the next moment (the next visits, or the next events) and handles it, with
    /// its replan; `false` when there is none (every vehicle lost, or nothing left to do).
    fn step(&mut self) -> Result<bool, MissionError> {
        let Some(Moment {
            time,
            visits,
            first_visit: visit_time,
        }) = self.next_moment()
        else {
            return Ok(false);
        };
        self.advance_to(time.max(self.now));
        if visit_time.is_some_and(|v| v <= time) {
            for (vehicle, at) in visits {
                if at <= time {
                    self.visit(vehicle);
                }
            }
        } else {
            self.fire_events()?;
        }
        Ok(true)
    }

    /// The next moment; `None` when nothing is left to fly.
    fn next_moment(&self) -> Option<Moment> {
        if self.vehicles.is_empty() {
            return None;
        }
        let event_time = self.scenario.events.get(self.next_event).map(|e| e.time);
        let visits: Vec<(u32, f64)> = self
            .vehicles
            .values()
            .filter_map(|v| self.visit_time(v).map(|t| (v.spec.id, t)))
            .collect();
        let visit_time = visits.iter().map(|&(_, t)| t).min_by(f64::total_cmp);
        let time = match (visit_time, event_time) {
            (None, None) => return None,
            (Some(v), Some(e)) => v.min(e),
            (Some(t), None) | (None, Some(t)) => t,
        };
        Some(Moment {
            time: time.max(self.now),
            visits,
            first_visit: visit_time,
        })
    }

    fn advance_to(&mut self, time: f64) {
        for (id, vehicle) in &mut self.vehicles {
            let trajectory = self
                .trajectories
                .get_mut(id)
                .expect("every vehicle has one");
            vehicle.advance(self.now, time, trajectory, self.obstacles.values());
        }
        self.now = time;
    }

    /// The vehicle is at the target of its current leg, the target is ready: visits it
    /// (or skips it if its window has closed).
    fn visit(&mut self, vehicle_id: u32) {
        let vehicle = self
            .vehicles
            .get_mut(&vehicle_id)
            .expect("visiting vehicles are live");
        let leg = vehicle
            .legs
            .pop_front()
            .expect("a visiting vehicle has a leg");
        let Some(target) = self.targets.remove(&leg.target) else {
            return;
        };
        // The flight there may end a rounding error short: the vehicle is at the target.
        vehicle.place(target.position.point());
        if let Some(trajectory) = self.trajectories.get_mut(&vehicle_id)
            && trajectory.last().is_none_or(|&(_, p)| p != target.position)
        {
            trajectory.push((self.now, target.position));
        }
        // A predecessor missed since this plan was made (a missed visit makes no replan):
        // the target can no longer be visited after it.
        let unfollowable = target.after.iter().find(|a| self.was_missed(a.target));
        if let Some(after) = unfollowable {
            tracing::warn!(
                target = target.id,
                vehicle = vehicle_id,
                time = self.now,
                predecessor = after.target,
                "the target it must follow was missed: the target is missed too"
            );
            self.missed.insert(
                target.id,
                LeftOutReason::Assignment(UnassignedReason::PredecessorUnservable(after.target)),
            );
        } else if let Some(window) = target.window
            && self.now > window.close + TIME_SLACK
        {
            tracing::warn!(
                target = target.id,
                vehicle = vehicle_id,
                time = self.now,
                "the vehicle came after the target's window closed: the target is missed"
            );
            self.missed.insert(
                target.id,
                LeftOutReason::WindowMissed {
                    vehicle: vehicle_id,
                    time: self.now,
                    close: window.close,
                },
            );
        } else {
            // An `after` naming the id is met by its first visit: a target popped up again
            // under the id and visited once more does not move its followers' windows.
            self.visit_times.entry(target.id).or_insert(self.now);
            self.visits.push(Visit {
                target: target.id,
                vehicle: vehicle_id,
                time: self.now,
                value: target.value,
                plan: self
                    .replans
                    .len()
                    .checked_sub(1)
                    .expect("visits follow the start's replan"),
            });
        }
        self.pending.push(WorldChange::RemoveTarget(target.id));
    }

    /// Applies every event of the next event time, then replans, unless none of them
    /// changed the world (a target removed after its visit, a vehicle lost twice): then the
    /// plan stands.
    fn fire_events(&mut self) -> Result<(), MissionError> {
        let time = self.scenario.events[self.next_event].time;
        let mut labels = Vec::new();
        let mut changed = false;
        while let Some(timed) = self.scenario.events.get(self.next_event)
            && timed.time == time
        {
            let event = timed.event.clone();
            self.next_event += 1;
            labels.push(event.label());
            changed |= self.apply(&event)?;
        }
        if !changed {
            tracing::info!(
                time,
                events = %labels.join(", "),
                "the events change nothing the plan knows: no replan"
            );
            return Ok(());
        }
        if self.vehicles.is_empty() {
            tracing::warn!(time, "every vehicle is lost: the mission ends");
            let unmade = Some(self.replans.len());
            for lost in self.lost.iter_mut().filter(|l| l.replan == unmade) {
                lost.replan = None;
            }
            return Ok(());
        }
        self.replan(labels.join(", "))
    }

    /// Applies `event` to the world; whether it changed anything.
    fn apply(&mut self, event: &Event) -> Result<bool, MissionError> {
        let pending = self.pending.len();
        let moved = match event {
            Event::PopUpObstacle(obstacle) => {
                let polygon = obstacle
                    .polygon()
                    .map_err(|e| MissionError::Polygon(obstacle.id, e))?;
                // A vehicle on the new obstacle's side, inside it only by rounding, stays:
                // moved out within rounding, or, on a seam with another obstacle, back to
                // where its flight along the side began.
                let mut covered = Vec::new();
                for (&id, vehicle) in &mut self.vehicles {
                    if !polygon.contains_strictly(vehicle.position) {
                        continue;
                    }
                    let all = self.obstacles.values().chain(std::iter::once(&polygon));
                    match within_rounding_outside(vehicle.position, all) {
                        Some(free) => vehicle.position = free,
                        None if vehicle.flies_along(&polygon) => {
                            vehicle.position = vehicle.segment_start;
                        }
                        None => covered.push(id),
                    }
                }
                for id in covered {
                    tracing::warn!(
                        vehicle = id,
                        obstacle = obstacle.id,
                        "vehicle inside a popped-up obstacle is lost"
                    );
                    self.lose(
                        id,
                        format!("inside obstacle {} when it popped up", obstacle.id),
                    );
                }
                self.obstacles.insert(obstacle.id, polygon.clone());
                self.pending.push(WorldChange::PopUpObstacle {
                    id: obstacle.id,
                    polygon,
                });
                false
            }
            Event::RemoveObstacle(id) => {
                if self.obstacles.remove(id).is_some() {
                    self.pending.push(WorldChange::RemoveObstacle(*id));
                }
                false
            }
            Event::PopUpTarget(target) => {
                if let std::collections::btree_map::Entry::Vacant(entry) =
                    self.targets.entry(target.id)
                {
                    entry.insert(target.clone());
                    // Popped up again under its id: moved, no longer removed or missed.
                    self.removed.remove(&target.id);
                    self.missed.remove(&target.id);
                    self.pending.push(WorldChange::PopUpTarget {
                        id: target.id,
                        position: target.position.point(),
                    });
                }
                false
            }
            Event::RemoveTarget(id) => {
                if self.targets.remove(id).is_some() {
                    self.removed.insert(*id, self.now);
                    self.pending.push(WorldChange::RemoveTarget(*id));
                } else {
                    tracing::debug!(target = id, "removed target was already visited or missed");
                }
                false
            }
            Event::VehicleLost(id) => {
                if self.vehicles.contains_key(id) {
                    tracing::info!(
                        vehicle = id,
                        time = self.now,
                        "vehicle lost: its targets go back to the pool"
                    );
                    self.lose(*id, "VehicleLost event".to_owned());
                }
                false
            }
            Event::VehicleMoved { id, position } => {
                if let Some(vehicle) = self.vehicles.get_mut(id) {
                    if let Some(trajectory) = self.trajectories.get_mut(id) {
                        // Where it was, then where it is, at the same time: a jump, not a
                        // flight (the trajectory had only the last waypoint passed).
                        let here = position_of(vehicle.position);
                        if trajectory.last() != Some(&(self.now, here)) {
                            trajectory.push((self.now, here));
                        }
                        trajectory.push((self.now, *position));
                    }
                    vehicle.place(position.point());
                    vehicle.legs.clear();
                    true
                } else {
                    false
                }
            }
        };
        // A change the cost map takes, or a vehicle moved (which it finds for itself).
        Ok(moved || self.pending.len() > pending)
    }

    fn lose(&mut self, id: u32, cause: String) {
        if let Some(vehicle) = self.vehicles.remove(&id) {
            if let Some(trajectory) = self.trajectories.get_mut(&id) {
                trajectory.push((self.now, position_of(vehicle.position)));
            }
            // Losses come from the events of a moment, whose replan is the next one (unless
            // no vehicle is left: `fire_events` takes the index back then).
            self.lost.push(LostVehicle {
                vehicle: id,
                time: self.now,
                cause,
                replan: Some(self.replans.len()),
            });
            self.pending.push(WorldChange::VehicleLost(id));
        }
    }

    /// Brings the cost map up to date, assigns the targets and plans each vehicle's path.
    fn replan(&mut self, trigger: String) -> Result<(), MissionError> {
        let mut seconds = ReplanSeconds::default();
        for (id, vehicle) in &self.vehicles {
            if let Some(trajectory) = self.trajectories.get_mut(id)
                && trajectory.last().is_none_or(|&(t, _)| t < self.now)
            {
                trajectory.push((self.now, position_of(vehicle.position)));
            }
        }
        self.update_cost_map(&mut seconds)?;

        let start = Instant::now();
        let (problem, mut left_out) = self.problem()?;
        let assigner = self.options.assigner;
        let mut fallback = None;
        let assignment = match assigner.assign(&problem, &self.options.rhta) {
            Ok(assignment) => assignment,
            Err(error) if assigner != Assigner::Greedy => {
                tracing::warn!(%error, %assigner, "the assigner failed: falling back to the greedy assignment");
                let greedy_start = Instant::now();
                let mut assignment = uavplan_rhta::greedy(&problem, &self.options.rhta)?;
                assignment.solves.push(SolveRecord {
                    seconds: greedy_start.elapsed().as_secs_f64(),
                    status: SolveStatus::Fallback,
                    petals: 0,
                    rounds: 0,
                    gap: None,
                });
                fallback = Some(format!("{assigner}: {error}"));
                assignment
            }
            Err(error) => return Err(error.into()),
        };
        seconds.assignment = start.elapsed().as_secs_f64();

        let start = Instant::now();
        let routes = self.plan_routes(&assignment);
        seconds.paths = start.elapsed().as_secs_f64();

        left_out.extend(assignment.unassigned.iter().map(|u| UnassignedTarget {
            target: u.id,
            reason: LeftOutReason::Assignment(u.reason),
        }));
        left_out.sort_by_key(|u| u.target);
        let record = ReplanRecord {
            time: self.now,
            trigger,
            assignment: routes
                .iter()
                .map(|r| (r.vehicle, r.targets.clone()))
                .collect(),
            routes,
            unassigned: left_out,
            score: assignment.score,
            seconds,
            solves: assignment.solves.clone(),
            fallback,
            graph_size: self.planning.as_deref().map_or((0, 0), |(graph, _)| {
                (graph.node_count(), graph.edge_count())
            }),
        };
        tracing::info!(
            time = record.time,
            trigger = %record.trigger,
            seconds = record.seconds.total(),
            "replanned"
        );
        self.replans.push(record);
        Ok(())
    }

    fn update_cost_map(&mut self, seconds: &mut ReplanSeconds) -> Result<(), MissionError> {
        let kept = self.planning.take().map(Arc::unwrap_or_clone);
        let (graph, mut costs) = match kept {
            Some((graph, costs)) if self.options.costmap == CostMapMode::Incremental => {
                let pending = std::mem::take(&mut self.pending);
                match self.incremental_update(graph, costs, pending, seconds) {
                    Ok(updated) => updated,
                    // The changes of a moment in an order the graph refuses (a vehicle moved
                    // by an event into room an obstacle removed at that moment leaves, from a
                    // place an obstacle popped up over at that moment): the world itself is
                    // valid, so a rebuild takes it.
                    Err(MissionError::Costmap(error)) => {
                        tracing::warn!(
                            %error,
                            time = self.now,
                            "the incremental cost map cannot take this moment's changes in \
                             order: rebuilt from scratch"
                        );
                        *seconds = ReplanSeconds::default();
                        return self.rebuild_cost_map(seconds);
                    }
                    Err(error) => return Err(error),
                }
            }
            // The first replan, or every replan from scratch.
            _ => return self.rebuild_cost_map(seconds),
        };
        if self.options.alpha.is_some() {
            let start = Instant::now();
            costs = self.robust_costs(&graph)?;
            seconds.dijkstra = start.elapsed().as_secs_f64();
        }
        self.planning = Some(Arc::new((graph, costs)));
        Ok(())
    }

    /// The cost map built from the scene, as the first replan and every replan from
    /// scratch do.
    fn rebuild_cost_map(&mut self, seconds: &mut ReplanSeconds) -> Result<(), MissionError> {
        self.pending.clear();
        let scene = self.scene();
        let start = Instant::now();
        let graph = VisibilityGraph::build(&scene)?;
        seconds.visibility = start.elapsed().as_secs_f64();
        let start = Instant::now();
        let costs = if self.options.alpha.is_some() {
            self.robust_costs(&graph)?
        } else {
            Costs::Nominal(CostMap::to_targets(&graph))
        };
        seconds.dijkstra = start.elapsed().as_secs_f64();
        self.planning = Some(Arc::new((graph, costs)));
        Ok(())
    }

    /// The kept graph and costs brought up to date by `pending`, the world's changes since
    /// the last replan, and the vehicles' moves.
    fn incremental_update(
        &self,
        mut graph: VisibilityGraph,
        mut costs: Costs,
        pending: Vec<WorldChange>,
        seconds: &mut ReplanSeconds,
    ) -> Result<(VisibilityGraph, Costs), MissionError> {
        // Every vehicle that has moved since the cost map last saw it.
        let mut moves: Vec<(u32, Point)> = self
            .vehicles
            .iter()
            .filter(|(id, vehicle)| {
                graph
                    .index(NodeKey::Vehicle(**id))
                    .and_then(|slot| graph.position(slot))
                    .is_some_and(|p| p != vehicle.position)
            })
            .map(|(&id, vehicle)| (id, vehicle.position))
            .collect();
        // Visits and losses are gathered into one update with the moves. The moves go before
        // the first popped-up obstacle (it may cover where a vehicle was at the last replan,
        // which the graph still holds), those to places free then; the others, and all of
        // them when nothing pops up, after the last other change (an obstacle removed at
        // this moment may free a vehicle's new place). Any other change is applied in its
        // turn.
        let mut removed = Vec::new();
        for change in pending {
            match change {
                WorldChange::RemoveTarget(id) => removed.push(NodeKey::Target(id)),
                WorldChange::VehicleLost(id) => removed.push(NodeKey::Vehicle(id)),
                change => {
                    let now_moved: Vec<(u32, Point)> =
                        if matches!(change, WorldChange::PopUpObstacle { .. }) {
                            let free_now = |&(_, p): &(u32, Point)| {
                                graph.polygons().all(|(_, o)| !o.contains_strictly(p))
                            };
                            let (now, later) = moves.into_iter().partition(free_now);
                            moves = later;
                            now
                        } else {
                            Vec::new()
                        };
                    if !removed.is_empty() || !now_moved.is_empty() {
                        timed_update(&mut graph, &mut costs, seconds, |graph| {
                            graph.update_terminals(&removed, &now_moved)
                        })?;
                        removed.clear();
                    }
                    timed_update(&mut graph, &mut costs, seconds, |graph| {
                        graph.apply(&change)
                    })?;
                }
            }
        }
        if !removed.is_empty() || !moves.is_empty() {
            timed_update(&mut graph, &mut costs, seconds, |graph| {
                graph.update_terminals(&removed, &moves)
            })?;
        }
        Ok((graph, costs))
    }

    /// ARSP's trees, one rooted at each live target, on the graph made uncertain by the
    /// scenario's regions.
    fn robust_costs(&self, visibility: &VisibilityGraph) -> Result<Costs, MissionError> {
        let alpha = self.options.alpha.unwrap_or(0.0);
        let graph = self
            .field
            .uncertain_graph(visibility)
            .map_err(|e| MissionError::Robust(e.to_string()))?;
        let trees = self
            .targets
            .keys()
            .map(|&id| {
                let key = NodeKey::Target(id);
                let goal = graph.node(key).expect("live targets are graph nodes");
                arsp(&graph.graph, goal, alpha)
                    .map(|tree| (key, tree))
                    .map_err(|e| MissionError::Robust(e.to_string()))
            })
            .collect::<Result<_, _>>()?;
        Ok(Costs::Robust { graph, trees })
    }

    /// The assignment problem of this moment, and the live targets kept out of it.
    fn problem(&self) -> Result<(Problem, Vec<UnassignedTarget>), MissionError> {
        let vehicles = self
            .vehicles
            .values()
            .map(|v| VehicleSpec {
                id: v.spec.id,
                start: NodeKey::Vehicle(v.spec.id),
                speed: v.spec.speed,
                kind: v.spec.kind.clone(),
                available_at: v.spec.available_at.max(self.now),
            })
            .collect();
        let future: BTreeSet<u32> = self.scenario.events[self.next_event..]
            .iter()
            .filter_map(|e| match &e.event {
                Event::PopUpTarget(t) => Some(t.id),
                _ => None,
            })
            .collect();
        let mut left_out: BTreeMap<u32, LeftOutReason> = BTreeMap::new();
        let mut targets = Vec::new();
        for target in self.targets.values() {
            // A predecessor visited already opens the window instead (`target_spec`), even
            // if a target of its id pops up again later.
            let waits_for = target.after.iter().find(|a| {
                !self.targets.contains_key(&a.target)
                    && !self.visit_times.contains_key(&a.target)
                    && future.contains(&a.target)
            });
            // One whose window closed and was not visited can no longer be followed.
            let missed = target.after.iter().find(|a| self.was_missed(a.target));
            let reason = if let Some(after) = waits_for {
                LeftOutReason::PredecessorNotFound(after.target)
            } else if let Some(after) = missed {
                LeftOutReason::Assignment(UnassignedReason::PredecessorUnservable(after.target))
            } else {
                match self.target_spec(target) {
                    Ok(spec) => {
                        targets.push(spec);
                        continue;
                    }
                    Err(reason) => reason,
                }
            };
            left_out.insert(target.id, reason);
        }
        // Targets that must follow one left out are left out too: planned without their
        // "after", they were visited before it, or waited for it at their place for ever.
        // A follower of one that waits for a target not found yet waits for that one too.
        loop {
            let before = left_out.len();
            targets.retain(|spec| {
                let Some(after) = spec.after.iter().find(|a| left_out.contains_key(&a.target))
                else {
                    return true;
                };
                let reason = match left_out[&after.target] {
                    LeftOutReason::PredecessorNotFound(first) => {
                        LeftOutReason::PredecessorNotFound(first)
                    }
                    _ => LeftOutReason::Assignment(UnassignedReason::PredecessorUnservable(
                        after.target,
                    )),
                };
                left_out.insert(spec.id, reason);
                false
            });
            if left_out.len() == before {
                break;
            }
        }
        let left_out = left_out
            .into_iter()
            .map(|(target, reason)| UnassignedTarget { target, reason })
            .collect();
        let (_, costs) = self
            .planning
            .as_deref()
            .expect("the cost map is built before planning");
        let problem = Problem::new(vehicles, targets, |from, to| costs.distance(from, to))?;
        Ok((problem, left_out))
    }

    /// Whether target `id` was missed (reached after its window closed) and is neither
    /// visited nor live again: what follows it can no longer be visited.
    fn was_missed(&self, id: u32) -> bool {
        self.missed.contains_key(&id)
            && !self.visit_times.contains_key(&id)
            && !self.targets.contains_key(&id)
    }

    /// A live target as RHTA sees it now: visited predecessors become the opening of its
    /// window; removed ones are dropped. A window the gap after a visited predecessor closes
    /// is the reason it is left out (it was made an instant past the close, where a vehicle
    /// could wait for it: RHTA sent one, and the visit was missed).
    fn target_spec(&self, target: &Target) -> Result<TargetSpec, LeftOutReason> {
        let mut spec = TargetSpec::new(target.id, target.value);
        spec.kinds = target.kinds.clone();
        let mut open = target.window.map(|w| w.open);
        let close = target.window.map_or(f64::MAX, |w| w.close);
        for after in &target.after {
            if let Some(&visited) = self.visit_times.get(&after.target) {
                open = Some(open.unwrap_or(0.0).max(visited + after.gap));
            } else if self.targets.contains_key(&after.target) {
                spec.after.push(uavplan_rhta::AfterTarget {
                    target: after.target,
                    gap: after.gap,
                });
            }
        }
        // Within the visits' slack of the close it can still be made (a predecessor flown a
        // rounding error later than planned).
        if open.is_some_and(|open| open > close + TIME_SLACK) {
            return Err(LeftOutReason::Assignment(
                UnassignedReason::WindowImpossible,
            ));
        }
        spec.window = open.map(|open| uavplan_rhta::TimeWindow {
            open,
            close: close.max(open),
        });
        Ok(spec)
    }

    /// Each vehicle's legs from the assignment; records the routes.
    fn plan_routes(&mut self, assignment: &Assignment) -> Vec<PlannedRoute> {
        let plans: HashMap<u32, &uavplan_rhta::VehiclePlan> =
            assignment.vehicles.iter().map(|p| (p.id, p)).collect();
        let (graph, costs) = self
            .planning
            .as_deref()
            .expect("the cost map is built before planning");
        // Robust planning shows the nominal paths of the same plan beside its own.
        let nominal = matches!(costs, Costs::Robust { .. }).then(|| CostMap::to_targets(graph));
        let mut routes = Vec::new();
        for (&id, vehicle) in &mut self.vehicles {
            vehicle.legs.clear();
            // Its new legs start here.
            vehicle.place(vehicle.position);
            let mut route = PlannedRoute {
                vehicle: id,
                targets: Vec::new(),
                arrivals: Vec::new(),
                waypoints: vec![position_of(vehicle.position)],
                length: 0.0,
                variance: 0.0,
                nominal_waypoints: nominal
                    .as_ref()
                    .map(|_| vec![position_of(vehicle.position)]),
            };
            let mut from = NodeKey::Vehicle(id);
            if let Some(plan) = plans.get(&id) {
                for (&target, &arrival) in plan.targets.iter().zip(&plan.arrivals) {
                    let to = NodeKey::Target(target);
                    let Some((waypoints, length, variance)) =
                        costs.route(graph, &self.field, from, to)
                    else {
                        tracing::warn!(
                            vehicle = id,
                            target,
                            "no path to an assigned target: the rest of the plan is dropped"
                        );
                        break;
                    };
                    route.targets.push(target);
                    route.arrivals.push(arrival);
                    route.length += length;
                    route.variance += variance;
                    route
                        .waypoints
                        .extend(waypoints.iter().skip(1).map(|&p| position_of(p)));
                    if let (Some(nominal), Some(shown)) = (&nominal, &mut route.nominal_waypoints) {
                        // The robust path exists, so the nominal one does (same graph).
                        if let Some(path) = nominal.path(graph, from, to) {
                            shown.extend(path.waypoints.iter().skip(1).map(|&p| position_of(p)));
                        }
                    }
                    vehicle.legs.push_back(Leg {
                        target,
                        waypoints: waypoints.into_iter().skip(1).collect(),
                    });
                    from = to;
                }
            }
            routes.push(route);
        }
        routes
    }

    /// The report of what was flown: how it ended if `over` (nothing left to fly), else
    /// [`MissionEnd::InFlight`], ending now. Clones only what the report holds.
    fn report(&self, over: bool) -> MissionReport {
        let end = if !over {
            MissionEnd::InFlight
        } else if self.vehicles.is_empty() && !self.lost.is_empty() {
            MissionEnd::AllVehiclesLost
        } else {
            MissionEnd::Complete
        };
        // Events after the last vehicle's loss never happen: the mission ended before them.
        let end_time = self
            .visits
            .iter()
            .map(|v| v.time)
            .chain(self.lost.iter().map(|l| l.time))
            .fold(self.now, f64::max);
        let trajectories = self
            .trajectories
            .iter()
            .map(|(&vehicle, points)| {
                let mut points = points.clone();
                // A live vehicle's flight ends where it is now.
                if let Some(live) = self.vehicles.get(&vehicle) {
                    let here = position_of(live.position);
                    if points.last().is_none_or(|&(_, p)| p != here) {
                        points.push((self.now, here));
                    }
                }
                Trajectory { vehicle, points }
            })
            .collect();
        let last_reasons: BTreeMap<u32, LeftOutReason> = self
            .replans
            .last()
            .map(|r| r.unassigned.iter().map(|u| (u.target, u.reason)).collect())
            .unwrap_or_default();
        let mut unassigned: Vec<UnassignedTarget> = self
            .targets
            .keys()
            .map(|&id| UnassignedTarget {
                target: id,
                reason: last_reasons.get(&id).copied().unwrap_or(match end {
                    MissionEnd::AllVehiclesLost => LeftOutReason::AllVehiclesLost,
                    MissionEnd::Complete => LeftOutReason::NotVisited,
                    MissionEnd::InFlight => LeftOutReason::InFlight,
                }),
            })
            .chain(
                self.missed
                    .iter()
                    .map(|(&target, &reason)| UnassignedTarget { target, reason }),
            )
            .collect();
        unassigned.sort_by_key(|u| u.target);
        MissionReport {
            scenario: self.scenario.name.clone(),
            replans: self.replans.clone(),
            visited: self.visits.clone(),
            unassigned,
            removed: self.removed.clone(),
            lost: self.lost.clone(),
            alpha: self.options.alpha,
            assigner: self.options.assigner,
            earned: Earned::of(&self.visits, self.options.rhta.discount),
            end,
            end_time,
            trajectories,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A target reached after its window closed is missed; what follows it can no longer be
    /// visited. The plans' own flights do not miss windows (a miss is the loop's guard
    /// against a flight later than its plan), so the miss is set here by hand: the follower
    /// is left out at the next replan, and a vehicle that reaches it on a plan made before
    /// the miss misses it too. Both were planned and visited as if nothing had happened.
    #[test]
    fn the_followers_of_a_missed_target_are_missed_too() {
        let scenario = Scenario::from_ron_str(
            r#"(
  name: "missed",
  world: (min: (0.0, 0.0), max: (100.0, 100.0)),
  vehicles: [(id: 1, position: (0.0, 0.0), speed: 1.0)],
  targets: [
    (id: 1, position: (0.0, 10.0), value: 1.0),
    (id: 2, position: (0.0, 20.0), value: 1.0, after: [(target: 1, gap: 0.0)]),
  ],
)"#,
            "missed.ron",
        )
        .unwrap();
        let mut mission = Mission::new(scenario, MissionOptions::default()).unwrap();
        mission
            .update_cost_map(&mut ReplanSeconds::default())
            .unwrap();
        let window_missed = LeftOutReason::WindowMissed {
            vehicle: 1,
            time: 10.0,
            close: 5.0,
        };
        mission.targets.remove(&1);
        mission.missed.insert(1, window_missed);
        let unservable = LeftOutReason::Assignment(UnassignedReason::PredecessorUnservable(1));
        let (problem, left_out) = mission.problem().unwrap();
        assert_eq!(problem.targets().len(), 0);
        assert_eq!(
            left_out,
            [UnassignedTarget {
                target: 2,
                reason: unservable,
            }]
        );
        // The older plan: vehicle 1 at target 2, its leg there.
        let vehicle = mission.vehicles.get_mut(&1).unwrap();
        vehicle.place(Point::new(0.0, 20.0));
        vehicle.legs.push_back(Leg {
            target: 2,
            waypoints: VecDeque::from([Point::new(0.0, 20.0)]),
        });
        mission.visit(1);
        assert!(mission.visits.is_empty());
        assert_eq!(mission.missed.get(&2), Some(&unservable));
        // A missed target that pops up again (moved) is live and followable again.
        let target = Target {
            id: 1,
            position: Position(0.0, 30.0),
            value: 1.0,
            kinds: Vec::new(),
            window: None,
            after: Vec::new(),
        };
        mission.apply(&Event::PopUpTarget(target)).unwrap();
        assert!(!mission.was_missed(1));
    }
}
