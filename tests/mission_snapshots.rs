//! Snapshots of the replan timeline that `uavplan run` flies for every shipped scenario: the
//! triggers, the assignments, the visits and what was left (never the measured seconds).

use serde_json::Value;
use uavplan::run::run_document;
use uavplan_mission::{MissionOptions, Scenario, run_mission};
use uavplan_tests::rounded;

/// The run's JSON document without its seconds, times rounded.
fn timeline(scenario: &Scenario, options: &MissionOptions) -> Value {
    let report = run_mission(scenario, options).expect("shipped scenarios fly");
    let mut doc = serde_json::to_value(run_document(&report)).unwrap();
    for replan in doc["replans"].as_array_mut().unwrap() {
        replan.as_object_mut().unwrap().remove("seconds");
    }
    rounded(doc, 6)
}

#[test]
fn mission_timeline_of_every_shipped_scenario() {
    insta::glob!("../scenarios", "*.ron", |path| {
        let scenario = Scenario::load(path).unwrap();
        let name = format!("{}-mission", path.file_stem().unwrap().to_string_lossy());
        insta::assert_json_snapshot!(name, timeline(&scenario, &MissionOptions::default()));
    });
}

#[test]
fn robust_mission_timeline_of_every_scenario_with_uncertainty() {
    insta::glob!("../scenarios", "*.ron", |path| {
        let scenario = Scenario::load(path).unwrap();
        if scenario.uncertainty_regions.is_empty() && scenario.sam_sites.is_empty() {
            return;
        }
        let options = MissionOptions {
            alpha: Some(1.0),
            ..MissionOptions::default()
        };
        let name = format!(
            "{}-mission-alpha-1",
            path.file_stem().unwrap().to_string_lossy()
        );
        insta::assert_json_snapshot!(name, timeline(&scenario, &options));
    });
}
