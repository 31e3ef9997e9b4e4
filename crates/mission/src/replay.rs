//! Replaying a scenario's events on the cost map, incrementally and from scratch, with the
//! time of each phase (thesis sec. 2.3, Fig. 2-5(b)).

use std::collections::BTreeSet;
use std::time::Instant;

use serde::Serialize;
use uavplan_costmap::{
    CostMap, CostmapError, GraphDelta, NodeKey, RefreshStats, VisibilityGraph, WorldChange,
};

use crate::Scenario;

/// Seconds spent in the two phases of a cost-map computation (thesis sec. 2.2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PhaseSeconds {
    /// Building or updating the visibility graph.
    pub visibility: f64,
    /// Dijkstra from every vehicle and target, or the refresh of the affected rows.
    pub dijkstra: f64,
}

impl PhaseSeconds {
    /// Both phases together: the cost-map time of Fig. 2-5(b).
    pub fn total(&self) -> f64 {
        self.visibility + self.dijkstra
    }
}

/// One event: what updating the cost map for it cost each way.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReplayStep {
    /// Mission time of the event.
    pub time: f64,
    /// The event, as a `Kind(id)` label.
    pub event: String,
    /// Incremental update of the graph, then refresh of the cost map.
    pub incremental: PhaseSeconds,
    /// Rebuild of the graph from scratch, then Dijkstra from every vehicle and target.
    pub scratch: PhaseSeconds,
    /// What the refresh did (both refreshes, when vehicles were lost first).
    pub refresh: RefreshStats,
    /// The vehicles strictly inside an obstacle as it pops up, lost with it (as in the
    /// mission loop) by an update of their own before the obstacle's, both in this step.
    pub lost_vehicles: Vec<u32>,
    /// The event names a vehicle this replay lost with a popped-up obstacle before (a
    /// `VehicleLost` or `VehicleMoved` that the mission loop ignores too): nothing changed.
    pub ignored: bool,
    /// Edges the update added.
    pub edges_added: usize,
    /// Edges the update removed.
    pub edges_removed: usize,
    /// Nodes of the graph after the event.
    pub nodes: usize,
    /// Edges of the graph after the event.
    pub edges: usize,
    /// With verification: whether the incremental graph and cost map equal the scratch ones.
    pub equal: Option<bool>,
}

/// The whole replay.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReplayReport {
    /// The first plan, before the mission starts (always from scratch, as in the thesis).
    pub initial: PhaseSeconds,
    /// One step per event, in file order.
    pub steps: Vec<ReplayStep>,
}

impl ReplayReport {
    /// Whether every verified step was equal.
    pub fn all_equal(&self) -> bool {
        self.steps.iter().all(|s| s.equal != Some(false))
    }

    /// The steps grouped into replans: one per distinct event time, as the BRAIN replans
    /// once for the events it learns at one moment (thesis sec. 2.3). A replan's
    /// incremental time is the sum over its events; its scratch time is one rebuild of the
    /// state after its last event.
    pub fn replans(&self) -> Vec<Replan> {
        let mut replans: Vec<Replan> = Vec::new();
        for step in &self.steps {
            match replans.last_mut() {
                Some(last) if last.time == step.time => {
                    last.events.push(step.event.clone());
                    last.incremental.visibility += step.incremental.visibility;
                    last.incremental.dijkstra += step.incremental.dijkstra;
                    last.scratch = step.scratch;
                }
                _ => replans.push(Replan {
                    time: step.time,
                    events: vec![step.event.clone()],
                    incremental: step.incremental,
                    scratch: step.scratch,
                }),
            }
        }
        replans
    }
}

/// The events of one moment and what the replan's cost map cost each way.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Replan {
    /// Mission time.
    pub time: f64,
    /// The events, as `Kind(id)` labels, in file order.
    pub events: Vec<String>,
    /// Sum of the incremental updates of the events.
    pub incremental: PhaseSeconds,
    /// One rebuild of the state after the last event.
    pub scratch: PhaseSeconds,
}

/// Why a replay could not run.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// An obstacle is not a valid polygon (the scenario was not validated).
    #[error("obstacle {0}: {1}")]
    Polygon(u32, uavplan_geom::PolygonError),
    /// The cost map refused the scenario or an event.
    #[error(transparent)]
    Costmap(#[from] CostmapError),
}

/// Applies the scenario's events in file order (validated files are in time order) and times
/// the cost map each way: the incremental update of the graph and refresh of the map, and a
/// rebuild of both from scratch. With `verify`, also compares the two after each event
/// (outside the timed sections).
///
/// Nothing flies: each vehicle stays where it starts, or where a `VehicleMoved` put it. A
/// vehicle strictly inside an obstacle when it pops up is lost with it, as in the mission
/// loop ([`ReplayStep::lost_vehicles`]).
pub fn replay(scenario: &Scenario, verify: bool) -> Result<ReplayReport, ReplayError> {
    let scene = scenario
        .initial_scene()
        .map_err(|(id, e)| ReplayError::Polygon(id, e))?;
    let start = Instant::now();
    let mut graph = VisibilityGraph::build(&scene)?;
    let visibility = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let mut costs = CostMap::compute(&graph);
    let initial = PhaseSeconds {
        visibility,
        dijkstra: start.elapsed().as_secs_f64(),
    };
    let mut steps = Vec::with_capacity(scenario.events.len());
    // Vehicles lost with a popped-up obstacle.
    let mut lost: BTreeSet<u32> = BTreeSet::new();
    for timed in &scenario.events {
        let change = timed
            .event
            .world_change()
            .map_err(|(id, e)| ReplayError::Polygon(id, e))?;
        let lost_vehicles = match &change {
            WorldChange::PopUpObstacle { polygon, .. } => graph
                .nodes()
                .into_iter()
                .filter_map(|(key, _, position)| match key {
                    NodeKey::Vehicle(id) if polygon.contains_strictly(position) => Some(id),
                    _ => None,
                })
                .collect(),
            _ => Vec::new(),
        };
        // The mission loop ignores an event of a vehicle it has lost already; so does this.
        let ignored = match &change {
            WorldChange::VehicleLost(id) | WorldChange::VehicleMoved { id, .. } => {
                lost.contains(id)
            }
            _ => false,
        };
        lost.extend(&lost_vehicles);
        let mut incremental = PhaseSeconds::default();
        let mut refresh = RefreshStats::default();
        let (mut edges_added, mut edges_removed) = (0, 0);
        let mut timed_update =
            |update: &dyn Fn(&mut VisibilityGraph) -> Result<GraphDelta, CostmapError>| {
                let start = Instant::now();
                let delta = update(&mut graph)?;
                incremental.visibility += start.elapsed().as_secs_f64();
                let start = Instant::now();
                let stats = costs.refresh(&graph, &delta);
                incremental.dijkstra += start.elapsed().as_secs_f64();
                refresh.recomputed += stats.recomputed;
                refresh.repaired += stats.repaired;
                refresh.relabelled += stats.relabelled;
                refresh.dropped += stats.dropped;
                edges_added += delta.added_edges.len();
                edges_removed += delta.removed_edges.len();
                Ok::<(), CostmapError>(())
            };
        if !lost_vehicles.is_empty() {
            let keys: Vec<NodeKey> = lost_vehicles
                .iter()
                .map(|&id| NodeKey::Vehicle(id))
                .collect();
            timed_update(&|graph| graph.update_terminals(&keys, &[]))?;
        }
        if !ignored {
            timed_update(&|graph| graph.apply(&change))?;
        }

        let current = graph.scene();
        let start = Instant::now();
        let rebuilt = VisibilityGraph::build(&current)?;
        let visibility = start.elapsed().as_secs_f64();
        let start = Instant::now();
        let recomputed = CostMap::compute(&rebuilt);
        let scratch = PhaseSeconds {
            visibility,
            dijkstra: start.elapsed().as_secs_f64(),
        };
        let equal = verify.then(|| graph.same_as(&rebuilt) && costs.agrees_with(&recomputed));
        steps.push(ReplayStep {
            time: timed.time,
            event: timed.event.label(),
            incremental,
            scratch,
            refresh,
            lost_vehicles,
            ignored,
            edges_added,
            edges_removed,
            nodes: graph.node_count(),
            edges: graph.edge_count(),
            equal,
        });
    }
    Ok(ReplayReport { initial, steps })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENARIO: &str = r#"(
      name: "replay",
      world: (min: (0.0, 0.0), max: (40.0, 40.0)),
      vehicles: [(id: 1, position: (2.0, 2.0), speed: 1.0), (id: 2, position: (30.0, 2.0), speed: 1.0)],
      targets: [(id: 1, position: (20.0, 35.0), value: 1.0)],
      obstacles: [(id: 1, vertices: [(10.0, 10.0), (25.0, 10.0), (25.0, 20.0), (10.0, 20.0)])],
      events: [
        (time: 5.0, event: VehicleLost(2)),
        (time: 9.0, event: RemoveTarget(1)),
        (time: 9.0, event: PopUpTarget((id: 2, position: (20.0, 30.0), value: 1.0))),
        (time: 12.0, event: RemoveObstacle(1)),
      ],
    )"#;

    #[test]
    fn every_event_is_a_verified_step_and_replans_group_by_time() {
        let scenario = Scenario::from_ron_str(SCENARIO, "replay.ron").unwrap();
        let report = replay(&scenario, true).unwrap();
        let labels: Vec<&str> = report.steps.iter().map(|s| s.event.as_str()).collect();
        assert_eq!(
            labels,
            [
                "VehicleLost(2)",
                "RemoveTarget(1)",
                "PopUpTarget(2)",
                "RemoveObstacle(1)"
            ]
        );
        assert!(report.all_equal());
        assert!(report.steps.iter().all(|s| s.equal == Some(true)));
        // A lost vehicle only erases: its edges go, none come.
        assert_eq!(report.steps[0].edges_added, 0);
        assert!(report.steps[0].edges_removed > 0);
        // Without the obstacle, only the vehicle and the target remain, joined directly.
        assert_eq!((report.steps[3].nodes, report.steps[3].edges), (2, 1));
        let replans = report.replans();
        assert_eq!(replans.len(), 3);
        assert_eq!(replans[1].events, ["RemoveTarget(1)", "PopUpTarget(2)"]);
        assert_eq!(replans[1].scratch, report.steps[2].scratch);
    }

    /// A vehicle under a popped-up obstacle is lost with it, as in the mission loop (the
    /// replay stopped with "vehicle 2 lies inside obstacle 9").
    #[test]
    fn a_vehicle_under_a_popped_up_obstacle_is_lost_with_it() {
        let text = SCENARIO.replace(
            "(time: 12.0, event: RemoveObstacle(1)),",
            "(time: 12.0, event: RemoveObstacle(1)),\n\
             (time: 15.0, event: PopUpObstacle((id: 9, vertices: [(0.0, 0.0), (5.0, 0.0), (5.0, 5.0), (0.0, 5.0)]))),",
        );
        let scenario = Scenario::from_ron_str(&text, "replay.ron").unwrap();
        let report = replay(&scenario, true).unwrap();
        let last = report.steps.last().unwrap();
        assert_eq!(last.event, "PopUpObstacle(9)");
        assert_eq!(last.lost_vehicles, [1]);
        assert_eq!(last.equal, Some(true));
        // Left: target 2 and the obstacle's four corners, which the target sees two of.
        assert_eq!((last.nodes, last.edges), (5, 6));
        assert!(
            last.edges_removed >= 1,
            "the vehicle's edge to the target went"
        );
        assert!(report.steps[..4].iter().all(|s| s.lost_vehicles.is_empty()));
        assert!(report.steps.iter().all(|s| !s.ignored));
        // A later event of the lost vehicle changes nothing (it stopped the replay with
        // "vehicle 1 is not a node").
        let later = text.replace(
            "(5.0, 5.0), (0.0, 5.0)]))),",
            "(5.0, 5.0), (0.0, 5.0)]))),\n(time: 20.0, event: VehicleMoved(id: 1, position: (30.0, 30.0))),",
        );
        let scenario = Scenario::from_ron_str(&later, "replay.ron").unwrap();
        let report = replay(&scenario, true).unwrap();
        let moved = report.steps.last().unwrap();
        assert_eq!(moved.event, "VehicleMoved(1)");
        assert!(moved.ignored && moved.equal == Some(true));
        assert_eq!((moved.edges_added, moved.edges_removed), (0, 0));
    }

    #[test]
    fn unverified_replays_say_nothing_about_equality() {
        let scenario = Scenario::from_ron_str(SCENARIO, "replay.ron").unwrap();
        let report = replay(&scenario, false).unwrap();
        assert!(report.steps.iter().all(|s| s.equal.is_none()));
        assert!(report.all_equal());
    }
}
