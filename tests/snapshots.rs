//! Snapshots of what `uavplan visgraph` and `uavplan costmap` print for every shipped
//! scenario, and a check that replaying each scenario's events incrementally gives what a
//! rebuild gives.

use std::path::Path;

use uavplan::output::{costmap_document, visgraph_document};
use uavplan_costmap::{CostMap, VisibilityGraph};
use uavplan_mission::Scenario;
use uavplan_tests::rounded;

fn graph(path: &Path) -> VisibilityGraph {
    let scenario = Scenario::load(path).expect("shipped scenarios are valid");
    VisibilityGraph::build(&scenario.initial_scene().expect("valid obstacles"))
        .expect("valid scene")
}

fn snapshot_name(path: &Path, what: &str) -> String {
    format!("{}-{what}", path.file_stem().unwrap().to_string_lossy())
}

#[test]
fn visibility_graph_of_every_shipped_scenario() {
    insta::glob!("../scenarios", "*.ron", |path| {
        let doc = serde_json::to_value(visgraph_document(&graph(path))).unwrap();
        insta::assert_json_snapshot!(snapshot_name(path, "visgraph"), rounded(doc, 6));
    });
}

#[test]
fn cost_map_of_every_shipped_scenario() {
    insta::glob!("../scenarios", "*.ron", |path| {
        let graph = graph(path);
        let doc =
            serde_json::to_value(costmap_document(&CostMap::compute(&graph), &graph)).unwrap();
        insta::assert_json_snapshot!(snapshot_name(path, "costmap"), rounded(doc, 6));
    });
}

#[test]
fn replaying_every_shipped_scenario_matches_a_rebuild() {
    insta::glob!("../scenarios", "*.ron", |path| {
        let scenario = Scenario::load(path).unwrap();
        let report = uavplan_mission::replay(&scenario, true).unwrap();
        assert!(report.all_equal(), "{}", path.display());
        assert_eq!(report.steps.len(), scenario.events.len());
    });
}
