//! End-to-end tests of `uavplan run`: the JSON contract on the shipped scenarios, the same
//! plan either cost-map mode, the pictures of `--out`, and clear errors.

mod common;

use common::*;

use serde_json::Value;

/// The document without its measured seconds.
fn without_seconds(mut doc: Value) -> Value {
    for replan in doc["replans"].as_array_mut().unwrap() {
        replan.as_object_mut().unwrap().remove("seconds");
    }
    doc
}

#[test]
fn fig2_4_runs_to_the_json_contract_and_either_mode_plans_the_same() {
    let incremental = json(&uavplan(&[
        "run",
        "scenarios/fig2-4.ron",
        "--format",
        "json",
    ]));
    let replans = incremental["replans"].as_array().unwrap();
    assert_eq!(replans.len(), 6);
    for replan in replans {
        assert!(replan["time"].is_number());
        assert!(replan["trigger"].is_string());
        assert!(replan["assignment"].is_object());
        for phase in ["visibility", "dijkstra", "assignment", "paths"] {
            assert!(replan["seconds"][phase].as_f64().unwrap() >= 0.0);
        }
    }
    assert_eq!(replans[1]["trigger"], "VehicleLost(2)");
    assert!(replans[1]["assignment"].get("2").is_none());
    assert!(replans[0]["assignment"]["1"].is_array());
    let visited = incremental["visited"].as_array().unwrap();
    assert_eq!(visited.len(), 15);
    for visit in visited {
        assert!(visit["target"].is_u64() && visit["vehicle"].is_u64() && visit["time"].is_number());
    }
    assert_eq!(incremental["unassigned"], Value::Array(Vec::new()));

    let scratch = json(&uavplan(&[
        "run",
        "scenarios/fig2-4.ron",
        "--costmap",
        "scratch",
        "--format",
        "json",
    ]));
    assert_eq!(without_seconds(incremental), without_seconds(scratch));
}

#[test]
fn text_output_is_the_timeline() {
    let output = uavplan(&["run", "scenarios/fig2-4.ron", "--horizon", "1"]);
    assert!(output.status.success());
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        text.starts_with("mission fig2-4\nt=0.0s  replan 0 on start"),
        "{text}"
    );
    // One timeline: the loss, then the replan it causes; every visit in its place.
    assert!(
        text.contains(
            "t=20.0s  vehicle 2 lost (VehicleLost event)\nt=20.0s  replan 1 on VehicleLost(2)"
        ),
        "{text}"
    );
    let times: Vec<f64> = text
        .lines()
        .filter_map(|line| line.strip_prefix("t=")?.split_once("s  "))
        .map(|(time, _)| time.parse().unwrap())
        .collect();
    assert!(times.is_sorted(), "{times:?}");
    let visits = text.matches(" visited by vehicle ").count();
    assert!(visits > 10, "{text}");
    assert!(
        text.contains(&format!("\nvisited: {visits} targets, value 1500 (")),
        "{text}"
    );
    assert!(
        text.contains(" discounted to the start, 0.995 per second)\nend: complete at t="),
        "{text}"
    );
}

#[test]
fn each_assigner_flies_and_the_document_says_what_the_visits_earned() {
    let mut earned = Vec::new();
    for assigner in ["rhta", "greedy", "exact"] {
        let doc = json(&uavplan(&[
            "run",
            "scenarios/tiny.ron",
            "--assigner",
            assigner,
            "--format",
            "json",
        ]));
        assert_eq!(doc["assigner"], assigner);
        let visited = doc["visited"].as_array().unwrap();
        let value: f64 = visited.iter().map(|v| v["value"].as_f64().unwrap()).sum();
        let discounted: f64 = visited
            .iter()
            .map(|v| v["value"].as_f64().unwrap() * 0.995f64.powf(v["time"].as_f64().unwrap()))
            .sum();
        assert_eq!(doc["earned"]["value"].as_f64().unwrap(), value);
        assert!((doc["earned"]["discounted"].as_f64().unwrap() - discounted).abs() < 1e-9);
        assert_eq!(doc["earned"]["discount"].as_f64().unwrap(), 0.995);
        assert!(doc["replans"][0]["fallback"].is_null());
        earned.push(doc["earned"]["discounted"].as_f64().unwrap());
    }
    // No events: each flies its first plan, and none beats the exact one (which HiGHS
    // proves optimal to a relative gap of 1e-6).
    let at_least = |other: f64| earned[2] >= other * (1.0 - 1e-6);
    assert!(at_least(earned[0]) && at_least(earned[1]), "{earned:?}");

    let text = String::from_utf8_lossy(
        &uavplan(&["run", "scenarios/tiny.ron", "--assigner", "greedy"]).stdout,
    )
    .into_owned();
    assert!(
        text.starts_with("mission tiny (assigner: greedy)\n"),
        "{text}"
    );
}

#[test]
fn out_writes_a_panel_per_replan_the_final_panel_and_the_timing_plot() {
    let directory = std::env::temp_dir().join(format!("uavplan-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&directory);
    let out = directory.to_str().unwrap();
    let output = uavplan(&["run", "scenarios/fig2-4.ron", "--out", out]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let mut names: Vec<String> = std::fs::read_dir(&directory)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut expected: Vec<String> = (0..6).map(|k| format!("replan-{k}.svg")).collect();
    expected.extend(["final.svg".to_owned(), "timing.svg".to_owned()]);
    expected.sort();
    assert_eq!(names, expected);
    for name in names {
        let svg = std::fs::read_to_string(directory.join(&name)).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
    }
    std::fs::remove_dir_all(&directory).unwrap();
}

#[test]
fn robust_runs_take_an_alpha() {
    let doc = json(&uavplan(&[
        "run",
        "scenarios/all-events.ron",
        "--alpha",
        "0.5",
        "--format",
        "json",
    ]));
    assert!(!doc["replans"].as_array().unwrap().is_empty());
}

#[test]
fn bad_input_is_a_clear_error() {
    let output = uavplan(&["run", "scenarios/no-such.ron"]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("scenarios/no-such.ron"), "{stderr}");

    // A bad option value is a usage error naming the option and the value as given: -2 as
    // -2, and -1e300 not as 301 digits.
    for (alpha, shown) in [("-2", "'-2'"), ("-1e300", "'-1e300'")] {
        let output = uavplan(&["run", "scenarios/tiny.ron", &format!("--alpha={alpha}")]);
        assert_eq!(output.status.code(), Some(2));
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            stderr.starts_with(&format!(
                "error: invalid value {shown} for '--alpha <ALPHA>': must be a finite number >= 0\n"
            )),
            "{stderr}"
        );
    }

    let output = uavplan(&["run", "scenarios/tiny.ron", "--horizon", "0"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("--horizon"));

    let output = uavplan(&["run", "scenarios/tiny.ron", "--time-limit", "0"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("--time-limit"));
}

/// A fresh directory for one test's `--out`, empty.
fn out_directory(name: &str) -> std::path::PathBuf {
    let directory = std::env::temp_dir().join(format!("uavplan-run-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&directory);
    std::fs::create_dir_all(&directory).unwrap();
    directory
}

/// A user's `--out` into the folder of an earlier run with more replans left that run's
/// last `replan-<k>.svg` beside the new ones. Now the folder holds one run: the pictures
/// named exactly `replan-<k>.svg` past this run's count go, and nothing else is touched.
#[test]
fn out_into_an_earlier_runs_folder_leaves_only_this_runs_pictures() {
    let directory = out_directory("stale");
    let kept = [
        "replan-06.svg",
        "replan-6.svg.bak",
        "replan-x.svg",
        "notes.txt",
    ];
    for name in ["replan-5.svg", "replan-6.svg", "replan-17.svg"]
        .iter()
        .chain(&kept)
    {
        std::fs::write(directory.join(name), "from an earlier run").unwrap();
    }
    let output = uavplan(&[
        "run",
        "scenarios/fig2-4.ron",
        "--out",
        directory.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let mut expected: Vec<String> = (0..6).map(|k| format!("replan-{k}.svg")).collect();
    expected.extend(["final.svg", "timing.svg"].map(str::to_owned));
    expected.extend(kept.map(str::to_owned));
    expected.sort();
    assert_eq!(names_in(&directory), expected);
    for name in kept {
        assert_eq!(
            std::fs::read_to_string(directory.join(name)).unwrap(),
            "from an earlier run"
        );
    }
    assert!(
        std::fs::read_to_string(directory.join("replan-5.svg"))
            .unwrap()
            .starts_with("<svg")
    );
    assert!(
        stderr(&output).contains("replan-6.svg, replan-17.svg"),
        "{}",
        stderr(&output)
    );
    // What it wrote, in one line (it said nothing).
    assert!(
        stderr(&output).starts_with(&format!(
            "note: wrote 8 pictures to {}: replan-0.svg to replan-5.svg, final.svg, timing.svg\n",
            directory.display()
        )),
        "{}",
        stderr(&output)
    );
    std::fs::remove_dir_all(&directory).unwrap();
}

/// `mkdir -p out5/final.svg; uavplan run s1.ron --out out5` wrote replan-0..4.svg, then
/// failed on final.svg: a partial folder. Every destination is checked before anything is
/// written, and an `--out` that is a file is refused as not a directory.
#[test]
fn out_checks_every_destination_before_writing_anything() {
    let directory = out_directory("blocked");
    std::fs::create_dir(directory.join("final.svg")).unwrap();
    std::fs::write(directory.join("replan-9.svg"), "from an earlier run").unwrap();
    let output = uavplan(&[
        "run",
        "scenarios/fig2-4.ron",
        "--out",
        directory.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("final.svg: it is a directory"),
        "{}",
        stderr(&output)
    );
    assert_eq!(names_in(&directory), ["final.svg", "replan-9.svg"]);

    let file = directory.join("replan-9.svg");
    let output = uavplan(&[
        "run",
        "scenarios/fig2-4.ron",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).ends_with("replan-9.svg: not a directory\n"),
        "{}",
        stderr(&output)
    );
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        "from an earlier run"
    );
    assert_eq!(names_in(&directory), ["final.svg", "replan-9.svg"]);
    std::fs::remove_dir_all(&directory).unwrap();
}

/// replan-0.svg was titled "replan 1", and the timing plot numbered its bars from 1: the
/// pictures and the text number replan k as its file `replan-<k>.svg`, from 0.
#[test]
fn replans_are_numbered_as_their_files() {
    let directory = out_directory("numbers");
    let output = uavplan(&[
        "run",
        "scenarios/fig2-4.ron",
        "--out",
        directory.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let read = |name: &str| std::fs::read_to_string(directory.join(name)).unwrap();
    assert!(read("replan-0.svg").contains("fig2-4: replan 0 at t = 0.0 s (start)</text>"));
    assert!(read("replan-1.svg").contains("fig2-4: replan 1 at t = 20.0 s (VehicleLost(2))"));
    let timing = read("timing.svg");
    assert!(timing.contains("<title>replan 0 at t = 0.0 s: start;"));
    assert!(timing.contains("<title>replan 5 at ") && !timing.contains("<title>replan 6 at "));
    let text = stdout(&output);
    assert!(
        text.contains("t=20.0s  replan 1 on VehicleLost(2)  (visibility "),
        "{text}"
    );
    std::fs::remove_dir_all(&directory).unwrap();
}

/// A user's scenario (kept as it was): vehicle 2 is lost at t=0. Its loss was printed
/// before the start replan, which still lists it, then came a second t=0 replan on the
/// loss. A loss line comes right before the replan it asked for.
const LOST_AT_THE_START: &str = r#"(
  name: "s5",
  world: (min: (0, 0), max: (100, 100)),
  vehicles: [(id: 1, position: (5, 5), speed: 1), (id: 2, position: (95, 5), speed: 1)],
  targets: [(id: 1, position: (50, 50), value: 10)],
  events: [
    (time: 0, event: VehicleLost(2)),
    (time: 0, event: PopUpTarget((id: 2, position: (60, 60), value: 5))),
    (time: 1e6, event: PopUpTarget((id: 3, position: (10, 90), value: 5))),
    
  ],
)"#;

#[test]
fn a_loss_at_the_start_comes_right_before_the_replan_it_asks_for() {
    let directory = out_directory("lost-at-start");
    let path = directory.join("s5_no.ron");
    std::fs::write(&path, LOST_AT_THE_START).unwrap();
    let path = path.to_str().unwrap();
    let output = uavplan(&["run", path]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.starts_with("mission s5\nt=0.0s  replan 0 on start  ("),
        "{text}"
    );
    assert!(
        text.contains(
            "  vehicle 2: []\nt=0.0s  vehicle 2 lost (VehicleLost event)\n\
             t=0.0s  replan 1 on VehicleLost(2), PopUpTarget(2)  ("
        ),
        "{text}"
    );
    assert_eq!(text.matches(" lost (").count(), 1, "{text}");
    let doc = json(&uavplan(&["run", path, "--format", "json"]));
    assert_eq!(doc["lost"][0]["replan"], 1);
    std::fs::remove_dir_all(&directory).unwrap();
}

/// The last vehicle's loss, which no replan follows, ends the timeline.
#[test]
fn the_last_vehicles_loss_ends_the_timeline() {
    let directory = out_directory("all-lost");
    let path = directory.join("all-lost.ron");
    let scenario = LOST_AT_THE_START.replace(
        "(time: 1e6, event: PopUpTarget",
        "(time: 30, event: VehicleLost(1)),\n    (time: 1e6, event: PopUpTarget",
    );
    std::fs::write(&path, scenario).unwrap();
    let path = path.to_str().unwrap();
    let output = uavplan(&["run", path]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.contains("t=30.0s  vehicle 1 lost (VehicleLost event)\nvisited: 0 targets\n"),
        "{text}"
    );
    let doc = json(&uavplan(&["run", path, "--format", "json"]));
    assert_eq!(doc["lost"][0]["replan"], 1);
    assert_eq!(doc["lost"][1]["replan"], Value::Null);
    std::fs::remove_dir_all(&directory).unwrap();
}

/// `--time-limit 0.001` showed ordinary plans: only the JSON had the solves' statuses. A
/// replan whose solves are not all optimal says how they ended.
#[test]
fn text_names_the_solves_that_were_not_optimal() {
    let scenario =
        uavplan_mission::Scenario::load(&common::root().join("scenarios/all-events.ron")).unwrap();
    let mut report =
        uavplan_mission::run_mission(&scenario, &uavplan_mission::MissionOptions::default())
            .unwrap();
    let text = uavplan::run::run_text(&report);
    assert!(!text.contains("solves:"), "{text}");
    let solve = report.replans[1].solves[0];
    report.replans[1].solves = [
        uavplan_rhta::SolveStatus::Fallback,
        uavplan_rhta::SolveStatus::Optimal,
        uavplan_rhta::SolveStatus::TimeLimit,
        uavplan_rhta::SolveStatus::Fallback,
    ]
    .map(|status| uavplan_rhta::SolveRecord { status, ..solve })
    .to_vec();
    let text = uavplan::run::run_text(&report);
    let block = &text[text.find("on PopUpObstacle(3)").unwrap()..];
    let block = &block[..block.find("\nt=").unwrap()];
    assert!(
        block.ends_with("\n  solves: 1 optimal, 2 fallback, 1 time limit"),
        "{block}"
    );
    assert_eq!(text.matches("solves:").count(), 1, "{text}");
}

/// A target removed by an event was in neither "visited" nor "never visited". A target
/// moved under its own id (removed, then popped up again) is not removed.
#[test]
fn removed_targets_are_in_the_end_summary() {
    let output = uavplan(&["run", "scenarios/fig2-4.ron"]);
    let text = stdout(&output);
    assert!(
        text.contains(
            "\nremoved: target 8 at t=80.0s\nremoved: target 10 at t=80.0s\nvisited: 15 targets, value 1500 ("
        ),
        "{text}"
    );
    let doc = json(&uavplan(&[
        "run",
        "scenarios/all-events.ron",
        "--format",
        "json",
    ]));
    assert_eq!(
        doc["removed"],
        serde_json::json!([{"target": 2, "time": 60.0}])
    );
    let visited: Vec<u64> = doc["visited"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["target"].as_u64().unwrap())
        .collect();
    assert!(visited.contains(&3), "{visited:?}");
}

/// `run --alpha A` showed nothing of the robust planning. The header names alpha; each
/// route line and each JSON route has its mean and variance; the pictures draw the nominal
/// paths under the robust routes.
#[test]
fn robust_runs_show_alpha_and_each_routes_mean_and_variance() {
    let directory = out_directory("robust");
    let output = uavplan(&[
        "run",
        "scenarios/fig3-1.ron",
        "--alpha",
        "1",
        "--out",
        directory.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.starts_with("mission fig3-1 (robust paths: ARSP, alpha = 1)\n"),
        "{text}"
    );
    let route = text
        .lines()
        .find(|l| l.starts_with("  vehicle 1: [1]"))
        .unwrap();
    assert!(
        route.contains("  mean ") && route.contains(", variance "),
        "{text}"
    );
    let panel = std::fs::read_to_string(directory.join("replan-0.svg")).unwrap();
    assert!(panel.contains("class=\"nominal\""));
    assert!(panel.contains(">nominal path, same order</text>"));

    let doc = json(&uavplan(&[
        "run",
        "scenarios/fig3-1.ron",
        "--alpha",
        "1",
        "--format",
        "json",
    ]));
    assert_eq!(doc["alpha"], 1.0);
    let routes = doc["replans"][0]["routes"].as_array().unwrap();
    assert_eq!(routes[0]["vehicle"], 1);
    assert!(routes[0]["mean"].as_f64().unwrap() > 0.0);
    assert!(routes[0]["variance"].as_f64().unwrap() >= 0.0);
    // Without --alpha: no alpha, and the text's route lines are as before.
    let nominal = stdout(&uavplan(&["run", "scenarios/fig3-1.ron"]));
    assert!(nominal.starts_with("mission fig3-1\n") && !nominal.contains("  mean "));
    std::fs::remove_dir_all(&directory).unwrap();
}

/// The text `uavplan run` prints for the scenario `text`, written to a file of its own
/// first; the run must succeed.
fn run_text_of(name: &str, text: &str) -> String {
    let path = out_directory(name).join(format!("{name}.ron"));
    std::fs::write(&path, text).unwrap();
    let output = uavplan(&["run", path.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    stdout(&output)
}

#[test]
fn the_value_earned_is_written_as_the_scenario_writes_values() {
    let text = run_text_of(
        "value-sum",
        r#"(
  name: "sum",
  world: (min: (0.0, 0.0), max: (20.0, 20.0)),
  vehicles: [(id: 1, position: (0.0, 0.0), speed: 1.0)],
  targets: [(id: 1, position: (5.0, 0.0), value: 0.1), (id: 2, position: (10.0, 0.0), value: 0.2)],
)"#,
    );
    // 0.1 + 0.2 is 0.30000000000000004 in floating point.
    assert!(text.contains("\nvisited: 2 targets, value 0.3 ("), "{text}");
}

/// A target that pops up where a vehicle stands is visited at once, at the time of the replan
/// that assigned it: the visit was printed before that replan.
#[test]
fn a_visit_comes_after_the_replan_that_assigned_it() {
    let text = run_text_of(
        "visit-after-replan",
        r#"(
  name: "here",
  world: (min: (0.0, 0.0), max: (100.0, 100.0)),
  vehicles: [(id: 1, position: (10.0, 10.0), speed: 1.0)],
  targets: [(id: 1, position: (90.0, 10.0), value: 100.0)],
  events: [(time: 20.0, event: PopUpTarget((id: 2, position: (30.0, 10.0), value: 100.0)))],
)"#,
    );
    let replan = text
        .find("t=20.0s  replan 1 on PopUpTarget(2)")
        .expect("the replan");
    let visit = text
        .find("t=20.0s  target 2 visited by vehicle 1")
        .expect("the visit");
    assert!(replan < visit, "{text}");
}

/// A target moved to where its vehicle stands (removed and popped up again under its id) is
/// visited twice, the second time at the replan that assigned it again, and after it: the
/// timeline, ordering by which targets had been planned, printed it before.
#[test]
fn a_second_visit_of_an_id_comes_after_the_replan_that_assigned_it_again() {
    let text = run_text_of(
        "visit-again-after-replan",
        r#"(
  name: "again",
  world: (min: (0.0, 0.0), max: (100.0, 100.0)),
  vehicles: [(id: 1, position: (10.0, 10.0), speed: 1.0)],
  targets: [(id: 1, position: (20.0, 10.0), value: 100.0)],
  events: [
    (time: 30.0, event: RemoveTarget(1)),
    (time: 30.0, event: PopUpTarget((id: 1, position: (20.0, 10.0), value: 100.0))),
  ],
)"#,
    );
    let first = text
        .find("t=10.0s  target 1 visited by vehicle 1")
        .expect("the first visit");
    let replan = text.find("t=30.0s  replan 1 on ").expect("the replan");
    let second = text
        .find("t=30.0s  target 1 visited by vehicle 1")
        .expect("the second visit");
    assert!(first < replan && replan < second, "{text}");
}

/// A file that is not UTF-8 said only "cannot read the file: stream did not contain valid
/// UTF-8": now the line and column of the first byte that is not, for every kind of file.
#[test]
fn text_that_is_not_utf8_is_located() {
    let directory = out_directory("not-utf8");
    let cases: [(&str, &str, &[u8], &str); 4] = [
        (
            "run",
            "x.ron",
            b"(\n  name: \"a\xffb\",",
            "x.ron:2:11: not UTF-8 text (byte 0xFF)",
        ),
        (
            "search",
            "x.ron",
            b"(name: \xfe",
            "x.ron:1:8: not UTF-8 text (byte 0xFE)",
        ),
        (
            "robust-path",
            "g.json",
            b"{\n\n \xc3(",
            "g.json:3:2: not UTF-8 text (byte 0xC3)",
        ),
        (
            "run",
            "u16.ron",
            b"\xff\xfe(\0n\0",
            "u16.ron:1:1: not UTF-8 text: it starts as UTF-16 does; save it as UTF-8",
        ),
    ];
    for (command, name, bytes, expected) in cases {
        let path = directory.join(name);
        std::fs::write(&path, bytes).unwrap();
        let path = path.to_str().unwrap();
        let output = if command == "robust-path" {
            uavplan(&[command, path, "--alpha", "1"])
        } else {
            uavplan(&[command, path])
        };
        assert_eq!(output.status.code(), Some(1), "{command} {name}");
        let stderr = stderr(&output);
        assert!(stderr.contains(expected), "{command} {name}: {stderr}");
    }
    std::fs::remove_dir_all(&directory).unwrap();
}
