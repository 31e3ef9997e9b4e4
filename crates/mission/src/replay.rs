//! Replaying a scenario's events on the cost map, incrementally and from scratch, with the
//! time of each phase (thesis sec. 2.3, Fig. 2-5(b)).

use std::time::Instant;

use serde::Serialize;
use uavplan_costmap::{CostMap, CostmapError, RefreshStats, VisibilityGraph};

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

/// One replan: the events that happened at one time, and what updating the cost map for them
/// cost each way.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReplayStep {
    /// Mission time of the events.
    pub time: f64,
    /// The events, as `Kind(id)` labels, in file order.
    pub events: Vec<String>,
    /// Incremental update of the graph, then refresh of the cost map.
    pub incremental: PhaseSeconds,
    /// Rebuild of the graph from scratch, then Dijkstra from every vehicle and target.
    pub scratch: PhaseSeconds,
    /// What the refresh did.
    pub refresh: RefreshStats,
    /// Nodes and edges of the graph after the step.
    pub nodes: usize,
    /// Edges after the step.
    pub edges: usize,
    /// With verification: whether the incremental graph and cost map equal the scratch ones.
    pub equal: Option<bool>,
}

/// The whole replay.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReplayReport {
    /// The first plan, before the mission starts (always from scratch, as in the thesis).
    pub initial: PhaseSeconds,
    /// One step per distinct event time.
    pub steps: Vec<ReplayStep>,
}

impl ReplayReport {
    /// Whether every verified step was equal.
    pub fn all_equal(&self) -> bool {
        self.steps.iter().all(|s| s.equal != Some(false))
    }
}

/// Why a replay could not run.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// An obstacle is not a valid polygon (the scenario was not validated).
    #[error("obstacle {0}: {1}")]
    Polygon(u32, uavplan_geom::PolygonError),
    /// The cost map refused the scenario or an event.
    #[error("{0}")]
    Costmap(#[from] CostmapError),
}

/// Applies the scenario's events in time order, grouping events of equal time into one
/// replan, and times the cost map each way. With `verify`, also compares the incremental
/// result with the scratch one after each step (outside the timed sections).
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
    let mut steps = Vec::new();
    let mut index = 0;
    while index < scenario.events.len() {
        let time = scenario.events[index].time;
        let group: Vec<_> = scenario.events[index..]
            .iter()
            .take_while(|e| e.time == time)
            .collect();
        index += group.len();
        let changes = group
            .iter()
            .map(|e| e.event.world_change())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|(id, e)| ReplayError::Polygon(id, e))?;

        let mut incremental = PhaseSeconds::default();
        let mut refresh = RefreshStats::default();
        for change in &changes {
            let start = Instant::now();
            let delta = graph.apply(change)?;
            incremental.visibility += start.elapsed().as_secs_f64();
            let start = Instant::now();
            let stats = costs.refresh(&graph, &delta);
            incremental.dijkstra += start.elapsed().as_secs_f64();
            refresh.recomputed += stats.recomputed;
            refresh.repaired += stats.repaired;
            refresh.dropped += stats.dropped;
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
            time,
            events: group.iter().map(|e| e.event.label()).collect(),
            incremental,
            scratch,
            refresh,
            nodes: graph.node_count(),
            edges: graph.edge_count(),
            equal,
        });
    }
    Ok(ReplayReport { initial, steps })
}
