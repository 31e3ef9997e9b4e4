//! End-to-end tests of `uavplan rover`: a run over loopback TCP, the JSON and the picture,
//! and the errors of a bad scenario, a bad `--link` and a robot that is not there.

mod common;

use common::*;
use std::path::PathBuf;

fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("uavplan-rover-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_run_over_loopback_tcp_prints_the_route_and_draws_it() {
    let out = scratch_dir("good");
    let output = uavplan(&[
        "rover",
        "scenarios/fig5-5.ron",
        "--alpha",
        "0.1",
        "--format",
        "json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    let path = doc["path"].as_array().unwrap();
    assert_eq!(path[0], serde_json::json!([1.0, 0.8]));
    assert_eq!(path[path.len() - 1], serde_json::json!([4.0, 7.4]));
    let number = |key: &str| {
        doc[key]
            .as_f64()
            .unwrap_or_else(|| panic!("{key} is not a number"))
    };
    // The medium route: through region 2 only, the second of three by length.
    assert_eq!(doc["route_index"], 1);
    assert_eq!(doc["route_count"], 3);
    assert_eq!(doc["regions"][0]["id"], 2);
    assert_eq!(doc["regions"].as_array().unwrap().len(), 1);
    assert!((number("length") - number("mean")).abs() < 1e-9);
    assert!(number("variance") > 0.0);
    let cross_track = number("max_cross_track");
    assert!(cross_track > 0.0 && cross_track < 0.2, "{cross_track}");
    assert!(number("distance_to_goal") < 0.1);
    // Planned with no clearance, the rounded drive cuts into obstacle 1's tip.
    assert_eq!(doc["clearance"], 0.0);
    assert_eq!(doc["closest_obstacle"]["id"], 1);
    assert!(doc["closest_obstacle"]["distance"].as_f64().unwrap() < 0.0);
    assert_eq!(doc["link"], "sim");
    let stats = &doc["link_stats"];
    assert_eq!(stats["bad_frames"], 0);
    assert_eq!(stats["server"]["closed_by_client"], true);
    assert!(stats["frames"].as_u64().unwrap() > 100);
    let trajectory = doc["trajectory"].as_array().unwrap();
    assert!(trajectory.len() > 100);
    let svg = std::fs::read_to_string(out.join("rover.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    // Three regions, two obstacles, the plan and the trajectory.
    assert_eq!(svg.matches("<polygon").count(), 5);
    assert_eq!(svg.matches("<polyline").count(), 2);
    // Every region's sigma, after the obstacles (so on top), and the legend line.
    assert_eq!(svg.matches("&#963;=").count(), 3);
    assert!(svg.rfind("fill=\"#606060\"") < svg.find("&#963;="));
    assert!(svg.contains("blue dashed: planned path; black: driven; green: start; red: goal"));
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn the_in_process_rover_prints_text() {
    let output = uavplan(&[
        "rover",
        "scenarios/fig5-5.ron",
        "--alpha",
        "0",
        "--link",
        "in-process",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.starts_with("fig5-5: alpha 0, link in-process\n"),
        "{text}"
    );
    assert!(text.contains("route 1 of 3 (by length)"), "{text}");
    assert!(text.contains("region 1 (sigma 0.45)"), "{text}");
    assert!(
        text.contains("obstacle 2: the drive came within 0.150 m of it, the nearest\n"),
        "{text}"
    );
}

#[test]
fn a_clearance_keeps_the_drive_clear_and_is_drawn() {
    let out = scratch_dir("clearance");
    let run = |format: &str| {
        let output = uavplan(&[
            "rover",
            "scenarios/fig5-5.ron",
            "--alpha",
            "0.5",
            "--clearance",
            "0.15",
            "--link",
            "in-process",
            "--format",
            format,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(output.status.success(), "{}", stderr(&output));
        stdout(&output)
    };
    let text = run("text");
    assert!(
        text.starts_with("fig5-5: alpha 0.5, clearance 0.15 m, link in-process\n"),
        "{text}"
    );
    // The straight lane is closed: two routes left.
    assert!(text.contains("route 2 of 2 (by length)"), "{text}");
    assert!(
        text.contains("obstacle 2: the drive came within 0.0"),
        "{text}"
    );
    let doc: serde_json::Value = serde_json::from_str(&run("json")).unwrap();
    assert_eq!(doc["clearance"], 0.15);
    assert!(doc["closest_obstacle"]["distance"].as_f64().unwrap() > 0.0);
    let svg = std::fs::read_to_string(out.join("rover.svg")).unwrap();
    // Both obstacles grown, dashed, and said so in the title and the legend.
    assert_eq!(svg.matches("stroke-dasharray=\"4 3\"").count(), 2);
    assert!(svg.contains("alpha = 0.5, clearance 0.15 m (route 2 of 2"));
    assert!(svg.contains("grey dashed: clearance; "));
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn an_obstacle_too_near_for_the_clearance_is_named() {
    let output = uavplan(&[
        "rover",
        "scenarios/fig5-5.ron",
        "--alpha",
        "0",
        "--clearance",
        "1.2",
        "--link",
        "in-process",
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert_eq!(
        stderr(&output),
        "error: scenarios/fig5-5.ron: vehicle 1 at (1, 0.8) is within the clearance (1.2 m) \
         of obstacle 1\n"
    );
}

#[test]
fn a_scenario_that_is_not_a_rover_experiment_is_refused() {
    let output = uavplan(&["rover", "scenarios/fig2-4.ron", "--alpha", "0.1"]);
    assert_eq!(output.status.code(), Some(1));
    let error = stderr(&output);
    assert!(
        error.contains("scenarios/fig2-4.ron")
            && error.contains("needs exactly one vehicle (the rover's start); the scenario has 4"),
        "{error}"
    );
    let output = uavplan(&["rover", "scenarios/fig5-5.ron", "--alpha", "-1"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).starts_with(
            "error: invalid value '-1' for '--alpha <ALPHA>': must be a finite number >= 0\n"
        ),
        "{}",
        stderr(&output)
    );
    let output = uavplan(&["rover", "scenarios/no-such-file.ron", "--alpha", "0"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(stderr(&output).contains("no-such-file.ron"));
}

#[test]
fn a_bad_link_is_a_usage_error() {
    for bad in ["serial", "tcp://localhost", "tcp://localhost:port"] {
        let output = uavplan(&[
            "rover",
            "scenarios/fig5-5.ron",
            "--alpha",
            "0",
            "--link",
            bad,
        ]);
        assert_eq!(output.status.code(), Some(2), "{bad}");
        let error = stderr(&output);
        assert!(
            error.contains("--link") && error.contains(&format!("`{bad}`")),
            "{error}"
        );
    }
}

#[test]
fn a_bad_rover_parameter_is_named_once() {
    // A negative number is the option's value, not an unknown flag; the refusal is a usage
    // error that names the option and the value, once.
    let output = uavplan(&[
        "rover",
        "scenarios/fig5-5.ron",
        "--alpha",
        "1",
        "--turn-radius",
        "-1",
        "--link",
        "in-process",
    ]);
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(
        stderr(&output),
        "error: invalid value '-1' for '--turn-radius <METRES>': must be a finite number > 0\n\n\
         For more information, try '--help'.\n"
    );
}

#[test]
fn no_robot_at_the_address_is_a_connection_error() {
    // A port where nothing listens: bound, then closed.
    let address = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap();
    let link = format!("tcp://{address}");
    let output = uavplan(&[
        "rover",
        "scenarios/fig5-5.ron",
        "--alpha",
        "0",
        "--link",
        &link,
    ]);
    assert_eq!(output.status.code(), Some(1));
    let error = stderr(&output);
    assert!(
        error.contains(&format!("cannot connect to the robot at {address}"))
            && error.to_lowercase().contains("refused"),
        "{error}"
    );
}

#[test]
fn a_robot_that_never_answers_is_a_timeout() {
    // A listener that accepts connections (the kernel does, from its backlog) and says nothing.
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let address = listener.local_addr().unwrap();
    let link = format!("tcp://{address}");
    let output = uavplan(&[
        "rover",
        "scenarios/fig5-5.ron",
        "--alpha",
        "0",
        "--link",
        &link,
        "--timeout",
        "0.3",
    ]);
    drop(listener);
    assert_eq!(output.status.code(), Some(1));
    let error = stderr(&output);
    assert!(
        error.contains(&format!("cannot connect to the robot at {address}"))
            && error.contains("no SYNC0 echo from the robot within"),
        "{error}"
    );
}

/// An `--out` under a file can never be made: it was found after the drive (a real robot's
/// drive), when the picture was to be written. It is said before, and nothing is printed.
#[test]
fn an_out_under_a_file_is_refused_before_the_drive() {
    let dir = scratch_dir("out-under-file");
    let file = dir.join("afile");
    std::fs::write(&file, "mine").unwrap();
    let out = file.join("sub");
    let output = uavplan(&[
        "rover",
        "scenarios/fig5-5.ron",
        "--alpha",
        "0.1",
        "--link",
        "in-process",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert!(stdout(&output).is_empty(), "{}", stdout(&output));
    assert!(
        stderr(&output).contains("afile/sub: Not a directory"),
        "{}",
        stderr(&output)
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
    std::fs::remove_dir_all(&dir).unwrap();
}
