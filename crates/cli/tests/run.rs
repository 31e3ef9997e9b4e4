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
        text.starts_with("mission fig2-4\nt=0.0s  replan on start"),
        "{text}"
    );
    // One timeline: the loss, then the replan it causes; every visit in its place.
    assert!(
        text.contains(
            "t=20.0s  vehicle 2 lost (VehicleLost event)\nt=20.0s  replan on VehicleLost(2)"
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
        text.contains(&format!("\nvisited: {visits} targets\nend: complete at t=")),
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

    // The value at fault is written short: -2 as -2, and -1e300 not as 301 digits.
    for (alpha, shown) in [("-2", "-2\n"), ("-1e300", "-1e300\n")] {
        let output = uavplan(&["run", "scenarios/tiny.ron", &format!("--alpha={alpha}")]);
        assert_eq!(output.status.code(), Some(1));
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            stderr.ends_with(&format!("alpha must be finite and >= 0, not {shown}")),
            "{stderr}"
        );
    }

    let output = uavplan(&["run", "scenarios/tiny.ron", "--horizon", "0"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&output.stderr).contains("horizon"));

    let output = uavplan(&["run", "scenarios/tiny.ron", "--time-limit", "0"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&output.stderr).contains("--time-limit"));
}
