//! End-to-end tests of `uavplan assign`: the JSON contract, schedules that keep every
//! capability, window and "after" constraint of the shipped scenarios, the exact baseline,
//! and bad input.

mod common;

use common::*;
use serde_json::Value;
use uavplan_mission::Scenario;

/// Writes `text` as a scenario file in a fresh directory of the system's temporary folder.
fn scenario_file(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("uavplan-assign-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.ron"));
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

fn ids(values: &Value) -> Vec<u64> {
    values
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect()
}

/// Checks `doc` against the scenario's start: the JSON shape of the issue, every initial
/// target assigned once or listed unassigned, kinds, windows and "after" gaps kept at the
/// reported arrivals, and the reported score equal to the sum of discounted values, each
/// arrival measured from the planning moment (the first vehicle's availability); and its
/// solves: none when `greedy`, else at least one, each with a known status.
fn check_schedule(path: &str, doc: &Value, discount: f64, greedy: bool) {
    let scenario = Scenario::load(&root().join(path)).unwrap();
    let planning_time = scenario
        .vehicles
        .iter()
        .map(|v| v.available_at)
        .fold(f64::INFINITY, f64::min);
    let mut arrival = std::collections::BTreeMap::new();
    let mut score = 0.0;
    for plan in doc["vehicles"].as_array().unwrap() {
        let id = plan["id"].as_u64().unwrap() as u32;
        let vehicle = scenario.vehicles.iter().find(|v| v.id == id).unwrap();
        let targets = ids(&plan["targets"]);
        let arrivals: Vec<f64> = plan["arrivals"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t.as_f64().unwrap())
            .collect();
        assert_eq!(targets.len(), arrivals.len(), "{path}: vehicle {id}");
        assert!(
            arrivals.windows(2).all(|w| w[0] <= w[1]),
            "{path}: {arrivals:?}"
        );
        for (&target, &t) in targets.iter().zip(&arrivals) {
            let spec = scenario
                .targets
                .iter()
                .find(|s| u64::from(s.id) == target)
                .unwrap();
            assert!(
                spec.kinds.is_empty() || spec.kinds.contains(&vehicle.kind),
                "{path}: vehicle {id} may not visit target {target}"
            );
            assert!(t >= vehicle.available_at, "{path}: vehicle {id} at {t}");
            if let Some(window) = spec.window {
                assert!(
                    t >= window.open - 1e-6 && t <= window.close + 1e-6,
                    "{path}: target {target} at {t}, window {window:?}"
                );
            }
            assert!(
                arrival.insert(target, t).is_none(),
                "{path}: {target} twice"
            );
            score += spec.value * discount.powf(t - planning_time);
        }
    }
    for spec in &scenario.targets {
        let Some(&t) = arrival.get(&u64::from(spec.id)) else {
            continue;
        };
        for after in &spec.after {
            let first = arrival
                .get(&u64::from(after.target))
                .unwrap_or_else(|| panic!("{path}: {} without {}", spec.id, after.target));
            assert!(
                t >= first + after.gap - 1e-6,
                "{path}: target {} at {t}, {} at {first}, gap {}",
                spec.id,
                after.target,
                after.gap
            );
        }
    }
    let unassigned = ids(&doc["unassigned"]);
    assert_eq!(
        arrival.len() + unassigned.len(),
        scenario.targets.len(),
        "{path}: every target is assigned or listed"
    );
    assert!(unassigned.iter().all(|id| !arrival.contains_key(id)));
    let reported = doc["score"].as_f64().unwrap();
    assert!(
        (reported - score).abs() <= 1e-9 * score.max(1.0),
        "{reported} vs {score}"
    );
    let solves = doc["solves"].as_array().unwrap();
    // Every MILP assigner solves at least once; the greedy one never.
    assert_eq!(solves.is_empty(), greedy, "{path}: {solves:?}");
    for solve in solves {
        assert!(solve["seconds"].as_f64().unwrap() >= 0.0);
        let status = solve["status"].as_str().unwrap();
        assert!(
            ["optimal", "time_limit", "fallback"].contains(&status),
            "{status}"
        );
    }
}

#[test]
fn shipped_scenarios_get_feasible_schedules_in_the_json_contract() {
    for path in [
        "scenarios/fig2-4.ron",
        "scenarios/fig5-4.ron",
        "scenarios/tiny.ron",
    ] {
        let doc = json(&uavplan(&["assign", path, "--format", "json"]));
        check_schedule(path, &doc, 0.995, false);
        assert!(doc["unassigned"].as_array().unwrap().is_empty(), "{path}");
    }
}

#[test]
fn strike_targets_wait_for_their_reconnaissance() {
    // fig5-4: 12, 14, 16 and 18 only for strike vehicles (3 and 6), each 20-25 s after its
    // reconnaissance target; check_schedule checks the gaps, this that they are all flown.
    let doc = json(&uavplan(&[
        "assign",
        "scenarios/fig5-4.ron",
        "--format",
        "json",
        "--discount",
        "0.99",
    ]));
    check_schedule("scenarios/fig5-4.ron", &doc, 0.99, false);
    for plan in doc["vehicles"].as_array().unwrap() {
        let strike = [3, 6].contains(&plan["id"].as_u64().unwrap());
        for target in ids(&plan["targets"]) {
            if [12, 14, 16, 18].contains(&target) {
                assert!(strike, "{plan}");
            }
        }
    }
}

#[test]
fn the_exact_baseline_equals_rhta_with_the_whole_horizon_and_beats_a_short_one() {
    let path = "scenarios/touching-obstacles.ron";
    let exact = json(&uavplan(&["assign", path, "--exact", "--format", "json"]));
    check_schedule(path, &exact, 0.995, false);
    assert_eq!(exact["solves"].as_array().unwrap().len(), 1);
    let whole = json(&uavplan(&[
        "assign",
        path,
        "--horizon",
        "8",
        "--format",
        "json",
    ]));
    let short = json(&uavplan(&[
        "assign",
        path,
        "--horizon",
        "1",
        "--format",
        "json",
    ]));
    let score = |doc: &Value| doc["score"].as_f64().unwrap();
    assert!((score(&exact) - score(&whole)).abs() <= 1e-5 * score(&exact));
    assert!(score(&short) <= score(&exact) * (1.0 + 1e-9));
    // --exact is --assigner exact; the greedy baseline solves no MILP and scores no more.
    let named = json(&uavplan(&[
        "assign",
        path,
        "--assigner",
        "exact",
        "--format",
        "json",
    ]));
    assert_eq!(score(&named), score(&exact));
    let greedy = json(&uavplan(&[
        "assign",
        path,
        "--assigner",
        "greedy",
        "--format",
        "json",
    ]));
    check_schedule(path, &greedy, 0.995, true);
    assert!(score(&greedy) <= score(&exact) * (1.0 + 1e-9));
    let both = uavplan(&["assign", path, "--exact", "--assigner", "greedy"]);
    assert_eq!(both.status.code(), Some(2), "{}", stderr(&both));
}

#[test]
fn text_output_lists_each_vehicle_with_its_arrivals() {
    let output = uavplan(&["assign", "scenarios/tiny.ron"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.starts_with("vehicle 1: [2 at 60.5s, 1 at 108.7s]\n"),
        "{text}"
    );
    assert!(text.contains("score 94.908\n"), "{text}");
    assert!(text.contains("2 solves in "), "{text}");
}

#[test]
fn targets_no_vehicle_can_serve_are_reported_with_the_reason() {
    let path = scenario_file(
        "unservable",
        r#"(
  name: "no rover",
  world: (min: (0.0, 0.0), max: (20.0, 20.0)),
  vehicles: [(id: 1, position: (2.0, 2.0), speed: 1.0)],
  targets: [
    (id: 1, position: (16.0, 16.0), value: 100.0),
    (id: 2, position: (4.0, 17.0), value: 50.0, kinds: ["rover"]),
    (id: 3, position: (10.0, 17.0), value: 50.0, after: [(target: 2, gap: 1.0)]),
    (id: 4, position: (12.0, 3.0), value: 50.0, window: Some((open: 0.0, close: 1.0))),
  ],
)"#,
    );
    let doc = json(&uavplan(&["assign", &path, "--format", "json"]));
    assert_eq!(ids(&doc["unassigned"]), vec![2, 3, 4]);
    // The machine code in `reason` (docs/rhta.md), the words beside it.
    assert_eq!(
        doc["unassigned_reasons"],
        serde_json::json!([
            {"target": 2, "reason": "no_capable_vehicle",
             "explanation": "no vehicle of an allowed kind"},
            {"target": 3, "reason": "predecessor_unservable",
             "explanation": "it must follow target 2, which cannot be visited", "predecessor": 2},
            {"target": 4, "reason": "window_impossible",
             "explanation": "no allowed vehicle can arrive before its window closes"},
        ])
    );
    assert_eq!(ids(&doc["vehicles"][0]["targets"]), vec![1]);
    let text = stdout(&uavplan(&["assign", &path]));
    assert!(
        text.contains("target 2 unassigned: no vehicle of an allowed kind\n"),
        "{text}"
    );
}

#[test]
fn a_target_that_waits_for_a_pop_up_gives_the_mission_code() {
    let path = scenario_file(
        "waits",
        r#"(
  name: "waits",
  world: (min: (0.0, 0.0), max: (100.0, 100.0)),
  vehicles: [(id: 1, position: (0.0, 0.0), speed: 1.0)],
  targets: [(id: 1, position: (0.0, 10.0), value: 10.0, after: [(target: 2, gap: 5.0)])],
  events: [(time: 30.0, event: PopUpTarget((id: 2, position: (0.0, 40.0), value: 1.0)))],
)"#,
    );
    let doc = json(&uavplan(&["assign", &path, "--format", "json"]));
    assert_eq!(
        doc["unassigned_reasons"],
        serde_json::json!([{"target": 1, "reason": "predecessor_not_found",
            "explanation": "it must follow target 2, which is not found yet", "predecessor": 2}])
    );
}

#[test]
fn a_target_far_into_the_mission_is_assigned_and_scored_from_the_planning_moment() {
    // The walkthrough's late pop-up (/tmp/walk/s5_150000.ron), as `assign` sees it: the
    // only vehicle is ready at t = 150000 s. The score was value * 0.995^t with t from the
    // mission's start, 0 in f64 there, and the target was reported "not reached".
    let path = scenario_file(
        "late",
        r#"(
  name: "late",
  world: (min: (0, 0), max: (100, 100)),
  vehicles: [(id: 1, position: (10, 32), speed: 1, available_at: 150000)],
  targets: [(id: 3, position: (10, 90), value: 5)],
)"#,
    );
    for args in [vec![], vec!["--exact"]] {
        let mut all = vec!["assign", path.as_str(), "--format", "json"];
        all.extend(args);
        let doc = json(&uavplan(&all));
        check_schedule(&path, &doc, 0.995, false);
        assert!(doc["unassigned"].as_array().unwrap().is_empty(), "{doc}");
        assert_eq!(ids(&doc["vehicles"][0]["targets"]), vec![3]);
        let score = doc["score"].as_f64().unwrap();
        assert!((score - 5.0 * 0.995f64.powf(58.0)).abs() < 1e-9, "{doc}");
    }
}

#[test]
fn nothing_to_assign_prints_zero_and_no_dangling_colon() {
    let path = scenario_file(
        "no-targets",
        r#"(
  name: "no targets",
  world: (min: (0, 0), max: (100, 100)),
  vehicles: [(id: 1, position: (5, 5), speed: 1)],
  targets: [],
)"#,
    );
    let output = uavplan(&["assign", &path]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(stdout(&output), "vehicle 1: []\nscore 0.000\n0 solves\n");
    let output = uavplan(&["assign", &path, "--format", "json"]);
    let text = stdout(&output);
    assert!(!text.contains("-0"), "{text}");
    let doc = json(&output);
    assert_eq!(doc["score"], serde_json::json!(0.0));
    assert_eq!(doc["solves"], serde_json::json!([]));
}

#[test]
fn a_scenario_without_vehicles_says_there_are_none() {
    let path = scenario_file(
        "no-vehicles",
        r#"(
  name: "no vehicles",
  world: (min: (0, 0), max: (100, 100)),
  vehicles: [],
  targets: [(id: 1, position: (50, 50), value: 10)],
)"#,
    );
    let output = uavplan(&["assign", &path]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(
        stdout(&output),
        "score 0.000\ntarget 1 unassigned: no vehicles\n0 solves\n"
    );
    let doc = json(&uavplan(&["assign", &path, "--format", "json"]));
    assert_eq!(
        doc["unassigned_reasons"],
        serde_json::json!([{"target": 1, "reason": "no_vehicles", "explanation": "no vehicles"}])
    );
}

#[test]
fn bad_input_is_a_clear_error() {
    let cycle = scenario_file(
        "cycle",
        r#"(
  name: "cycle",
  world: (min: (0.0, 0.0), max: (20.0, 20.0)),
  vehicles: [(id: 1, position: (2.0, 2.0), speed: 1.0)],
  targets: [
    (id: 1, position: (16.0, 16.0), value: 100.0, after: [(target: 2, gap: 1.0)]),
    (id: 2, position: (4.0, 17.0), value: 50.0, after: [(target: 1, gap: 1.0)]),
  ],
)"#,
    );
    let cases: [(Vec<&str>, String); 2] = [
        (
            vec!["assign", &cycle],
            format!(
                "{cycle}:6:5: target 1: the after constraints form a cycle through targets 1, 2"
            ),
        ),
        (
            vec!["assign", "scenarios/none.ron"],
            "scenarios/none.ron: cannot read the file".to_owned(),
        ),
    ];
    for (args, message) in cases {
        let output = uavplan(&args);
        assert_eq!(output.status.code(), Some(1), "{args:?}");
        assert!(
            stderr(&output).contains(&message),
            "{args:?}: {}",
            stderr(&output)
        );
        assert!(stdout(&output).is_empty(), "{args:?}");
    }
    // A bad option value is a usage error that names the option and the value.
    let usage_errors = [
        (
            vec!["assign", "scenarios/tiny.ron", "--horizon", "0"],
            "error: invalid value '0' for '--horizon <HORIZON>': must be a whole number >= 1",
        ),
        (
            vec!["assign", "scenarios/tiny.ron", "--discount", "1.5"],
            "error: invalid value '1.5' for '--discount <DISCOUNT>': must be a number > 0 and <= 1",
        ),
        (
            vec!["assign", "scenarios/tiny.ron", "--time-limit", "0"],
            "error: invalid value '0' for '--time-limit <TIME_LIMIT>': must be a number of \
             seconds > 0",
        ),
    ];
    for (args, message) in usage_errors {
        let output = uavplan(&args);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        assert!(
            stderr(&output).starts_with(&format!("{message}\n")),
            "{args:?}: {}",
            stderr(&output)
        );
        assert!(stdout(&output).is_empty(), "{args:?}");
    }
}
