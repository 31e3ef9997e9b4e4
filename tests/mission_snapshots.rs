//! Snapshots of the replan timeline that `uavplan run --horizon 1` flies for every shipped
//! scenario, and `uavplan run --assigner greedy`: the triggers, the assignments, the visits,
//! what they earned and what was left (never the measured seconds).
//!
//! A snapshot must not depend on the machine, so every MILP must be solved to optimality
//! (the test fails otherwise), with a time limit no solve comes near. The horizon is 1 to keep
//! these runs short in the unoptimised test build and the MILPs small (fewer ties between
//! equally good choices); `uavplan run`'s default m = 2 is covered by the CLI tests and the
//! figures.

use serde_json::Value;
use uavplan::run::run_document;
use uavplan_mission::{Assigner, MissionOptions, Scenario, run_mission};
use uavplan_rhta::RhtaOptions;
use uavplan_tests::rounded;

/// The run's JSON document without its seconds, times rounded.
fn timeline(scenario: &Scenario, options: &MissionOptions) -> Value {
    let report = run_mission(scenario, options).expect("shipped scenarios fly");
    for replan in &report.replans {
        for solve in &replan.solves {
            assert_eq!(
                solve.status.as_str(),
                "optimal",
                "{}: a snapshot must not depend on the machine",
                scenario.name
            );
        }
    }
    let mut doc = serde_json::to_value(run_document(&report)).unwrap();
    for replan in doc["replans"].as_array_mut().unwrap() {
        replan.as_object_mut().unwrap().remove("seconds");
    }
    rounded(doc, 6)
}

/// The default options at horizon 1, with this alpha.
fn options(alpha: Option<f64>) -> MissionOptions {
    MissionOptions {
        alpha,
        // A limit no solve comes near on any machine, so that none stops at it.
        rhta: RhtaOptions {
            time_limit: Some(std::time::Duration::from_secs(600)),
            ..RhtaOptions::with_horizon(1)
        },
        ..MissionOptions::default()
    }
}

#[test]
fn mission_timeline_of_every_shipped_scenario() {
    insta::glob!("../scenarios", "*.ron", |path| {
        let scenario = Scenario::load(path).unwrap();
        let name = format!("{}-mission", path.file_stem().unwrap().to_string_lossy());
        insta::assert_json_snapshot!(name, timeline(&scenario, &options(None)));
    });
}

#[test]
fn greedy_mission_timeline_of_every_shipped_scenario() {
    insta::glob!("../scenarios", "*.ron", |path| {
        let scenario = Scenario::load(path).unwrap();
        let options = MissionOptions {
            assigner: Assigner::Greedy,
            ..options(None)
        };
        let name = format!(
            "{}-mission-greedy",
            path.file_stem().unwrap().to_string_lossy()
        );
        insta::assert_json_snapshot!(name, timeline(&scenario, &options));
    });
}

#[test]
fn robust_mission_timeline_of_every_scenario_with_uncertainty() {
    // Scenarios with uncertainty regions or risk SAM sites; elsewhere alpha changes nothing.
    insta::glob!("../scenarios", "*.ron", |path| {
        let scenario = Scenario::load(path).unwrap();
        let field = uavplan_mission::UncertaintyField::of_scenario(&scenario).unwrap();
        if field.is_empty() {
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
