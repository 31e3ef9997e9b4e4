//! Snapshots of what `uavplan search --format json` prints for 30-step runs of every shipped
//! search scenario (`scenarios/search/*.ron`), with the tree planner and with random search.

use std::path::Path;

use uavplan::search::{PlannerArg, search_run};
use uavplan_mission::SearchScenario;
use uavplan_tests::rounded;

const STEPS: u64 = 30;

fn document(path: &Path, planner: PlannerArg) -> serde_json::Value {
    let scenario = SearchScenario::load(path).expect("shipped search scenarios are valid");
    let run = search_run(&scenario, planner, STEPS, 0, &[]).expect("the run starts");
    rounded(serde_json::to_value(run.doc).unwrap(), 6)
}

fn snapshot_name(path: &Path, what: &str) -> String {
    format!("{}-{what}", path.file_stem().unwrap().to_string_lossy())
}

#[test]
fn short_tree_runs_of_every_search_scenario() {
    insta::glob!("../scenarios/search", "*.ron", |path| {
        insta::assert_json_snapshot!(
            snapshot_name(path, "search-tree"),
            document(path, PlannerArg::Tree)
        );
    });
}

#[test]
fn short_random_runs_of_every_search_scenario() {
    insta::glob!("../scenarios/search", "*.ron", |path| {
        insta::assert_json_snapshot!(
            snapshot_name(path, "search-random"),
            document(path, PlannerArg::Random)
        );
    });
}

#[test]
fn a_run_is_the_same_twice_and_keeps_its_invariants() {
    insta::glob!("../scenarios/search", "*.ron", |path| {
        let first = document(path, PlannerArg::Tree);
        assert_eq!(
            first,
            document(path, PlannerArg::Tree),
            "{}",
            path.display()
        );
        let steps = first["steps"].as_array().unwrap();
        assert_eq!(steps.len() as u64, STEPS + 1);
        for step in steps {
            let u = step["mean_uncertainty"].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&u));
        }
    });
}
