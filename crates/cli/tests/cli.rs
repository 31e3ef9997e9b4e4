//! End-to-end tests of the `uavplan` binary: exit codes, error messages, JSON shapes.

mod common;

use common::*;

fn shipped_scenarios() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(root().join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".ron"))
        .map(|n| format!("scenarios/{n}"))
        .collect();
    names.sort();
    assert!(names.len() >= 5);
    names
}

#[test]
fn every_command_works_on_every_shipped_scenario() {
    for scenario in shipped_scenarios() {
        let check = uavplan(&["check", &scenario]);
        assert!(check.status.success(), "{scenario}: {}", stderr(&check));
        assert!(stdout(&check).contains(": ok ("));
        for command in ["visgraph", "costmap"] {
            for format in ["text", "json"] {
                let out = uavplan(&[command, &scenario, "--format", format]);
                assert!(
                    out.status.success(),
                    "{command} {scenario}: {}",
                    stderr(&out)
                );
                assert!(!stdout(&out).is_empty());
            }
        }
        let replay = uavplan(&["replay", &scenario, "--verify", "--format", "json"]);
        assert!(replay.status.success(), "{scenario}: {}", stderr(&replay));
        let report: serde_json::Value = serde_json::from_str(&stdout(&replay)).unwrap();
        for step in report["steps"].as_array().unwrap() {
            assert_eq!(step["equal"], serde_json::Value::Bool(true));
        }
    }
}

#[test]
fn check_names_what_a_scenario_holds_in_words() {
    for (scenario, contents) in [
        ("tiny", "1 vehicle, 2 targets, 1 obstacle, 0 events"),
        (
            "fig3-1",
            "1 vehicle, 1 target, 2 obstacles, 1 uncertainty region, 0 events",
        ),
        (
            "fig5-4",
            "8 vehicles, 26 targets, 5 obstacles, 4 SAM sites, 2 events",
        ),
    ] {
        let path = format!("scenarios/{scenario}.ron");
        let check = uavplan(&["check", &path]);
        assert_eq!(stdout(&check), format!("{path}: ok ({contents})\n"));
    }
    let visgraph = stdout(&uavplan(&["visgraph", "scenarios/tiny.ron"]));
    assert_eq!(
        visgraph.lines().next(),
        Some("7 nodes (1 vehicle, 2 targets, 4 convex corners), 12 edges")
    );
}

#[test]
fn visgraph_json_has_the_documented_shape() {
    let out = uavplan(&["visgraph", "scenarios/tiny.ron", "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let nodes = doc["nodes"].as_array().unwrap();
    assert_eq!(nodes[0]["kind"], "vehicle");
    assert!(
        nodes
            .iter()
            .any(|n| n["kind"] == "corner" && n["id"].is_u64())
    );
    for edge in doc["edges"].as_array().unwrap() {
        let edge = edge.as_array().unwrap();
        let (a, b) = (edge[0].as_u64().unwrap(), edge[1].as_u64().unwrap());
        assert!(a < b && (b as usize) < nodes.len());
        let (pa, pb) = (&nodes[a as usize], &nodes[b as usize]);
        let dx = pa["x"].as_f64().unwrap() - pb["x"].as_f64().unwrap();
        let dy = pa["y"].as_f64().unwrap() - pb["y"].as_f64().unwrap();
        assert!((dx.hypot(dy) - edge[2].as_f64().unwrap()).abs() < 1e-9);
    }
}

#[test]
fn unreachable_pairs_are_null_not_infinity() {
    let out = uavplan(&[
        "costmap",
        "crates/cli/tests/data/walled-in.ron",
        "--format",
        "json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let keys: Vec<String> = doc["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| format!("{}{}", n["kind"].as_str().unwrap(), n["id"]))
        .collect();
    assert_eq!(keys, ["vehicle1", "target1", "target2"]);
    assert!(doc["cost"][0][1].as_f64().unwrap() > 0.0);
    assert!(doc["cost"][0][2].is_null());
    assert!(doc["paths"][0][2].is_null());
    assert!(doc["cost"][2][2].as_f64() == Some(0.0));
    let text = uavplan(&["costmap", "crates/cli/tests/data/walled-in.ron"]);
    assert!(stdout(&text).contains('-'));
}

/// An event that changes nothing takes no incremental time: its speedup is `-`, not the
/// 300-digit quotient of a division by the smallest positive number.
#[test]
fn a_replay_step_with_nothing_to_update_has_no_speedup() {
    let out = uavplan(&["replay", "crates/cli/tests/data/lost-in-popup.ron"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let step = text
        .lines()
        .find(|line| line.contains("VehicleLost(1)"))
        .unwrap_or_else(|| panic!("no VehicleLost(1) step in\n{text}"));
    let columns: Vec<&str> = step.split_whitespace().collect();
    assert_eq!(columns[6], "-", "{step}");
    assert!(text.contains("nothing to update"), "{text}");
}

/// A scenario without events printed the table's header and nothing under it.
#[test]
fn a_replay_without_events_says_so() {
    let out = uavplan(&["replay", "scenarios/tiny.ron", "--verify"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.ends_with("\nno events: nothing to replay (the scenario's `events` list is empty)\n"),
        "{text}"
    );
    assert!(!text.contains("speedup"), "{text}");
}

/// Each bad file fails with exit 1 and the message that names file, line and fault.
#[test]
fn bad_scenarios_fail_with_located_errors() {
    let cases = [
        ("bad-syntax.ron", "bad-syntax.ron:"),
        ("bad-misspelt-field.ron", "bad-misspelt-field.ron:"),
        (
            "bad-self-intersecting.ron",
            "bad-self-intersecting.ron:7:5: obstacle",
        ),
        ("bad-entities.ron", "inside obstacle 1"),
        ("bad-events.ron", "bad-events.ron:"),
        ("bad-obstacles.json", "bad-obstacles.json:"),
    ];
    for (file, expected) in cases {
        let path = format!("crates/mission/tests/data/{file}");
        for command in ["check", "visgraph", "costmap", "replay"] {
            let out = uavplan(&[command, &path]);
            assert_eq!(out.status.code(), Some(1), "{command} {file}");
            assert!(
                stdout(&out).is_empty(),
                "{command} {file}: nothing on stdout"
            );
            let err = stderr(&out);
            assert!(err.starts_with("error: "), "{err}");
            assert!(err.contains(expected), "{command} {file}: {err}");
        }
    }
}

#[test]
fn missing_files_and_unknown_formats_are_named() {
    let out = uavplan(&["check", "scenarios/no-such-file.ron"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("scenarios/no-such-file.ron"));
    let out = uavplan(&["check", "Cargo.toml"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("Cargo.toml"), "{}", stderr(&out));
    let out = uavplan(&["visgraph", "scenarios/tiny.ron", "--format", "yaml"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn search_runs_each_shipped_search_scenario_and_rejects_other_files() {
    for scenario in ["fig4-5", "fig4-11", "fig4-18"] {
        let path = format!("scenarios/search/{scenario}.ron");
        let out = uavplan(&[
            "search", &path, "--steps", "15", "--seed", "3", "--format", "json",
        ]);
        assert!(out.status.success(), "{path}: {}", stderr(&out));
        let doc: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
        let steps = doc["steps"].as_array().unwrap();
        assert_eq!(steps.len(), 16, "step 0 and 15 steps");
        for step in steps {
            let u = step["mean_uncertainty"].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&u));
        }
        // Deterministic for a seed.
        let again = uavplan(&[
            "search", &path, "--steps", "15", "--seed", "3", "--format", "json",
        ]);
        assert_eq!(stdout(&again), stdout(&out));
    }
    // Each kind of scenario given to the other kind's command: the error, then a note
    // naming the command that takes it.
    let wrong = uavplan(&["search", "scenarios/fig2-4.ron"]);
    assert_eq!(wrong.status.code(), Some(1));
    assert!(
        stderr(&wrong).contains("scenarios/fig2-4.ron:"),
        "{}",
        stderr(&wrong)
    );
    assert!(
        stderr(&wrong).ends_with(
            "\nnote: scenarios/fig2-4.ron is a mission scenario: `uavplan run scenarios/fig2-4.ron` flies it\n"
        ),
        "{}",
        stderr(&wrong)
    );
    let search = "scenarios/search/fig4-5.ron";
    for args in [
        &["run", search][..],
        &["check", search],
        &["rover", search, "--alpha", "1"],
    ] {
        let wrong = uavplan(args);
        assert_eq!(wrong.status.code(), Some(1), "{args:?}");
        assert!(
            stderr(&wrong).ends_with(&format!(
                "\nnote: {search} is a search scenario (thesis ch. 4): `uavplan search {search}` runs it\n"
            )),
            "{args:?}: {}",
            stderr(&wrong)
        );
    }
    // A search scenario with a problem, or a mission scenario with one, given to the other
    // kind's command: the note says which command lists its problems.
    let faulty = std::env::temp_dir().join(format!("uavplan-faulty-{}.ron", std::process::id()));
    let text = std::fs::read_to_string(root().join(search)).unwrap();
    assert!(text.contains("prior: 0.5"));
    std::fs::write(&faulty, text.replace("prior: 0.5", "prior: 0.9")).unwrap();
    let faulty = faulty.to_str().unwrap();
    let wrong = uavplan(&["check", faulty]);
    assert!(
        stderr(&wrong).ends_with(&format!(
            "\nnote: {faulty} reads as a search scenario (thesis ch. 4) with problems: `uavplan search {faulty}` lists them\n"
        )),
        "{}",
        stderr(&wrong)
    );
    let text = std::fs::read_to_string(root().join("scenarios/tiny.ron")).unwrap();
    assert!(text.contains("speed: "));
    std::fs::write(faulty, text.replacen("speed: ", "speed: -", 1)).unwrap();
    let wrong = uavplan(&["search", faulty]);
    assert!(
        stderr(&wrong).ends_with(&format!(
            "\nnote: {faulty} reads as a mission scenario with problems: `uavplan check {faulty}` lists them\n"
        )),
        "{}",
        stderr(&wrong)
    );
    std::fs::remove_file(faulty).unwrap();
    // A file that is neither gets no note.
    let path = std::env::temp_dir().join(format!("uavplan-neither-{}.ron", std::process::id()));
    std::fs::write(&path, "(\n  name: \"neither\",\n)\n").unwrap();
    for command in ["search", "run"] {
        let neither = uavplan(&[command, path.to_str().unwrap()]);
        assert_eq!(neither.status.code(), Some(1));
        assert!(
            stderr(&neither).contains("missing field"),
            "{}",
            stderr(&neither)
        );
        assert!(!stderr(&neither).contains("note:"), "{}", stderr(&neither));
    }
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn robust_commands_on_a_generated_graph() {
    let dir = std::env::temp_dir().join(format!("uavplan-robust-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let graph = dir.join("g30.json");
    let generated = uavplan(&[
        "gen-graph",
        "--kind",
        "thesis-3.6",
        "--nodes",
        "30",
        "--seed",
        "4",
    ]);
    assert!(generated.status.success(), "{}", stderr(&generated));
    std::fs::write(&graph, &generated.stdout).unwrap();
    let graph = graph.to_str().unwrap();

    let out = uavplan(&["robust-path", graph, "--alpha", "3", "--format", "json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let route: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let path = route["path"].as_array().unwrap();
    assert_eq!(path.first().unwrap(), 0);
    assert_eq!(path.last().unwrap(), 29);
    let (mean, variance, objective) = (
        route["mean"].as_f64().unwrap(),
        route["variance"].as_f64().unwrap(),
        route["objective"].as_f64().unwrap(),
    );
    assert!((mean + 3.0 * variance - objective).abs() < 1e-9);

    // With --beta, the text says where alpha came from and the bound it stands for.
    let json = uavplan(&["robust-path", graph, "--beta", "1.5", "--format", "json"]);
    let route: serde_json::Value = serde_json::from_str(&stdout(&json)).unwrap();
    let text = uavplan(&["robust-path", graph, "--beta", "1.5"]);
    assert!(text.status.success(), "{}", stderr(&text));
    let text = stdout(&text);
    let lines: Vec<&str> = text.lines().collect();
    let f = |key: &str| route[key].as_f64().unwrap();
    assert_eq!(
        lines[1],
        format!(
            "mean {:.6}  variance {:.6}  objective {:.6}  alpha {:.6} (eq. 3.11, for beta 1.5)",
            f("mean"),
            f("variance"),
            f("objective"),
            f("alpha")
        )
    );
    assert_eq!(
        lines[2],
        format!(
            "mean + beta * sigma {:.6}",
            f("mean") + 1.5 * f("variance").sqrt()
        )
    );

    let out = uavplan(&[
        "robust-compare",
        graph,
        "--samples",
        "200",
        "--format",
        "json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    for name in ["nominal", "arsp", "bertsimas_sim", "rdsp"] {
        let a = &doc["algorithms"][name];
        assert!(a["mc_sd"].as_f64().unwrap() >= 0.0, "{name}");
        assert!(a["seconds"].as_f64().unwrap() >= 0.0, "{name}");
    }
    assert_eq!(doc["algorithms"]["rdsp"]["status"], "optimal");
    assert_eq!(
        (doc["alpha"].as_f64(), doc["gamma"].as_f64()),
        (Some(3.0), Some(8.0))
    );

    // The table: the thesis's order, each line ending in its path, then the legend.
    let out = uavplan(&["robust-compare", graph, "--samples", "200"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("algorithm") && lines[0].ends_with("status      path"));
    for (line, name) in lines[1..5]
        .iter()
        .zip(["nominal", "arsp", "bertsimas_sim", "rdsp"])
    {
        assert!(line.starts_with(name), "{line}");
        let path: Vec<u64> = doc["algorithms"][name]["path"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_u64().unwrap())
            .collect();
        assert!(line.ends_with(&format!("{path:?}")), "{line}");
    }
    assert!(lines[4].contains("  optimal  "), "{}", lines[4]);
    assert!(
        lines[5].contains("arsp mean + 3 * variance"),
        "{}",
        lines[5]
    );
    assert!(
        lines[6].contains("with 8 arcs at their upper bound"),
        "{}",
        lines[6]
    );
    assert_eq!(
        lines[7],
        "mc mean, mc sd: of the path's cost over 200 realizations"
    );

    // Negative numbers are values (refused with a reason, not taken for flags), and a bad
    // value is a usage error naming the option, before the file is read or a planner runs.
    for (args, expected) in [
        (
            &["robust-path", graph, "--alpha", "-1"][..],
            "error: invalid value '-1' for '--alpha <ALPHA>': must be a finite number >= 0\n",
        ),
        (
            &["robust-compare", graph, "--time-limit", "-1"][..],
            "error: invalid value '-1' for '--time-limit <TIME_LIMIT>': must be a number of \
             seconds > 0\n",
        ),
        (
            &["robust-compare", graph, "--time-limit", "NaN"][..],
            "error: invalid value 'NaN' for '--time-limit <TIME_LIMIT>': must be a number of \
             seconds > 0\n",
        ),
        (
            &["robust-compare", graph, "--time-limit", "1e300"][..],
            "error: invalid value '1e300' for '--time-limit <TIME_LIMIT>': must be a number of \
             seconds > 0 and below 1.8e19, the longest duration\n",
        ),
        // Realizations the evaluation could not hold.
        (
            &["robust-compare", graph, "--samples", "4294967296"][..],
            "error: invalid value '4294967296' for '--samples <SAMPLES>': must be a whole number \
             from 1 to 100000000\n",
        ),
    ] {
        let out = uavplan(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(
            stderr(&out).starts_with(expected),
            "{args:?}: {}",
            stderr(&out)
        );
    }

    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        "{\"nodes\": [[0, 0], [1, 0]],\n \"arcs\": [\n  {\"from\": 0, \"to\": 1, \"lower\": 1, \"upper\": 2},\n  {\"from\": 0, \"to\": 1, \"lower\": 2, \"upper\": 1}\n ],\n \"origin\": 0, \"goal\": 1}",
    )
    .unwrap();
    let out = uavplan(&["robust-path", bad.to_str().unwrap(), "--alpha", "1"]);
    assert_eq!(out.status.code(), Some(1));
    // The file, the line and column of the arc at fault, and the arc.
    assert!(
        stderr(&out).contains("bad.json:4:3: arc 1 (0 -> 1): lower 2 is above upper 1"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Spawns `uavplan args` with stdout a pipe whose reader reads `read` bytes and goes away;
/// returns the exit status and stderr.
fn with_reader_gone_after(args: &[&str], read: usize) -> (std::process::ExitStatus, String) {
    use std::io::Read as _;
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_uavplan"))
        .args(args)
        .current_dir(root())
        .env_remove("RUST_LOG")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let mut stdout = child.stdout.take().expect("piped");
    let mut bytes = vec![0; read];
    stdout.read_exact(&mut bytes).expect("the command prints");
    drop(stdout);
    let output = child.wait_with_output().expect("the binary ends");
    (output.status, stderr(&output))
}

/// `uavplan gen-graph ... | head -1` and `uavplan search ... | head -1` panicked ("failed
/// printing to stdout: Broken pipe", exit 101): a reader that stops early, at once or after a
/// byte, now ends every command of `lib.rs`, `search.rs` and `robust.rs` quietly, as it ended
/// `visgraph --format json`.
#[test]
fn a_reader_that_stops_early_ends_the_command_quietly() {
    let dir = std::env::temp_dir().join(format!("uavplan-pipe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let graph = dir.join("g.json");
    let generated = uavplan(&["gen-graph", "--kind", "thesis-3.6", "--nodes", "20"]);
    std::fs::write(&graph, &generated.stdout).unwrap();
    let graph = graph.to_str().unwrap();
    let search = "scenarios/search/fig4-5.ron";
    let commands: [&[&str]; 17] = [
        &["run", "scenarios/tiny.ron"],
        &["assign", "scenarios/fig2-4.ron"],
        &[
            "rover",
            "scenarios/fig5-5.ron",
            "--alpha",
            "0",
            "--link",
            "in-process",
        ],
        &[
            "rover",
            "scenarios/fig5-5.ron",
            "--alpha",
            "0",
            "--link",
            "in-process",
            "--format",
            "json",
        ],
        &["gen-graph", "--kind", "thesis-3.7"],
        &["gen-graph", "--kind", "thesis-3.6", "--format", "ron"],
        &["search", search, "--format", "json"],
        &["search", search, "--steps", "30"],
        &["check", "scenarios/tiny.ron"],
        &["visgraph", "scenarios/fig2-4.ron"],
        &["visgraph", "scenarios/fig2-4.ron", "--format", "json"],
        &["costmap", "scenarios/fig2-4.ron"],
        &["replay", "scenarios/fig2-4.ron"],
        &["robust-path", graph, "--alpha", "1"],
        &["robust-path", graph, "--beta", "1", "--format", "json"],
        &["robust-compare", graph, "--samples", "50"],
        &[
            "robust-compare",
            graph,
            "--samples",
            "50",
            "--format",
            "json",
        ],
    ];
    for args in commands {
        for read in [0, 1] {
            let (status, stderr) = with_reader_gone_after(args, read);
            assert!(
                status.success() && !stderr.contains("panicked"),
                "{args:?}, reader gone after {read} bytes: {status}\n{stderr}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// docs/mission.md says `RUST_LOG=info` shows the loop's log, but no subscriber was
/// installed and nothing was logged. Without `RUST_LOG`, stderr stays empty.
#[test]
fn rust_log_shows_the_mission_loops_log_and_nothing_without_it() {
    let run = |rust_log: Option<&str>| {
        let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_uavplan"));
        command
            .args(["run", "scenarios/tiny.ron"])
            .current_dir(root());
        match rust_log {
            Some(filter) => command.env("RUST_LOG", filter),
            None => command.env_remove("RUST_LOG"),
        };
        command.output().expect("the binary runs")
    };
    let logged = run(Some("info"));
    assert!(logged.status.success(), "{}", stderr(&logged));
    let log = stderr(&logged);
    // The mission loop's `tracing::info!` at every replan.
    assert!(
        log.lines()
            .any(|line| line.contains("INFO uavplan_mission") && line.contains("replanned")),
        "{log}"
    );
    assert!(stdout(&logged).starts_with("mission tiny\n"));
    // The filter is RUST_LOG's: another crate's events only.
    let other = run(Some("uavplan_rhta=info"));
    assert!(
        !stderr(&other).contains("uavplan_mission"),
        "{}",
        stderr(&other)
    );
    for quiet in [run(None), run(Some(""))] {
        assert!(quiet.status.success());
        assert_eq!(stderr(&quiet), "");
        assert!(stdout(&quiet).starts_with("mission tiny\n"));
    }
}

/// A bad numeric option was refused by the library after the file was read, so that
/// `run scenarios/tiny.ron --alpha -1` blamed the file, and each command worded it its own
/// way (`nodes is 0`, `alpha is -1, but ...`, `--horizon must be ...`). Now every one is a
/// usage error naming the option and the value, in clap's words, before any file is read.
#[test]
fn a_bad_option_value_is_a_usage_error_naming_the_option() {
    let tiny = "scenarios/tiny.ron";
    let rover = "scenarios/fig5-5.ron";
    let search = "scenarios/search/fig4-5.ron";
    // The graph file does not exist: the value is refused before it would be read.
    let graph = "no-such-graph.json";
    let non_negative = "must be a finite number >= 0";
    let seconds = "must be a number of seconds > 0";
    let cases: [(&[&str], &str, &str, &str); 27] = [
        (
            &["run", tiny, "--alpha"],
            "-1",
            "--alpha <ALPHA>",
            non_negative,
        ),
        (
            &["run", tiny, "--alpha"],
            "-1e300",
            "--alpha <ALPHA>",
            non_negative,
        ),
        (
            &["run", tiny, "--alpha"],
            "inf",
            "--alpha <ALPHA>",
            non_negative,
        ),
        (
            &["run", tiny, "--horizon"],
            "0",
            "--horizon <HORIZON>",
            "must be a whole number >= 1",
        ),
        (
            &["run", tiny, "--discount"],
            "1.5",
            "--discount <DISCOUNT>",
            "must be a number > 0 and <= 1",
        ),
        (
            &["run", tiny, "--time-limit"],
            "0",
            "--time-limit <TIME_LIMIT>",
            seconds,
        ),
        (
            &["assign", tiny, "--horizon"],
            "-2",
            "--horizon <HORIZON>",
            "must be a whole number >= 1",
        ),
        (
            &["assign", tiny, "--discount"],
            "0",
            "--discount <DISCOUNT>",
            "must be a number > 0 and <= 1",
        ),
        (
            &["assign", tiny, "--time-limit"],
            "NaN",
            "--time-limit <TIME_LIMIT>",
            seconds,
        ),
        (
            &["rover", rover, "--alpha"],
            "-1",
            "--alpha <ALPHA>",
            non_negative,
        ),
        (
            &["rover", rover, "--alpha", "1", "--turn-radius"],
            "0",
            "--turn-radius <METRES>",
            "must be a finite number > 0",
        ),
        (
            &["rover", rover, "--alpha", "1", "--clearance"],
            "-0.5",
            "--clearance <METRES>",
            non_negative,
        ),
        (
            &["rover", rover, "--alpha", "1", "--timeout"],
            "-1",
            "--timeout <SECONDS>",
            seconds,
        ),
        (
            &["rover", rover, "--alpha", "1", "--timeout"],
            "1e-12",
            "--timeout <SECONDS>",
            "must be a number of seconds of at least 1e-9 (a nanosecond)",
        ),
        (
            &["robust-path", graph, "--alpha"],
            "-1",
            "--alpha <ALPHA>",
            non_negative,
        ),
        (
            &["robust-path", graph, "--beta"],
            "NaN",
            "--beta <BETA>",
            non_negative,
        ),
        (
            &["robust-compare", graph, "--alpha"],
            "-3",
            "--alpha <ALPHA>",
            non_negative,
        ),
        (
            &["robust-compare", graph, "--gamma"],
            "-1",
            "--gamma <GAMMA>",
            non_negative,
        ),
        (
            &["robust-compare", graph, "--samples"],
            "0",
            "--samples <SAMPLES>",
            "must be a whole number from 1 to 100000000",
        ),
        (
            &["gen-graph", "--kind", "thesis-3.6", "--nodes"],
            "0",
            "--nodes <NODES>",
            "must be a whole number from 2 to 5000",
        ),
        (
            &["gen-graph", "--kind", "thesis-3.6", "--nodes"],
            "1",
            "--nodes <NODES>",
            "must be a whole number from 2 to 5000",
        ),
        (
            &["gen-graph", "--kind", "thesis-3.6", "--nodes"],
            "20000000",
            "--nodes <NODES>",
            "must be a whole number from 2 to 5000",
        ),
        (
            &["gen-graph", "--kind", "thesis-3.6", "--nodes"],
            "-5",
            "--nodes <NODES>",
            "must be a whole number from 2 to 5000",
        ),
        (
            &["robust-compare", graph, "--samples"],
            "-1",
            "--samples <SAMPLES>",
            "must be a whole number from 1 to 100000000",
        ),
        (
            &["search", search, "--steps"],
            "-1",
            "--steps <STEPS>",
            "must be a whole number from 1 to 1000000",
        ),
        (
            &["search", search, "--steps"],
            "0",
            "--steps <STEPS>",
            "must be a whole number from 1 to 1000000",
        ),
        (
            &["search", search, "--steps"],
            "99999999999999999999",
            "--steps <STEPS>",
            "must be a whole number from 1 to 1000000",
        ),
    ];
    for (args, value, option, requirement) in cases {
        let mut args = args.to_vec();
        args.push(value);
        let out = uavplan(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stdout(&out).is_empty(), "{args:?}");
        let first = stderr(&out).lines().next().unwrap_or_default().to_owned();
        assert_eq!(
            first,
            format!("error: invalid value '{value}' for '{option}': {requirement}"),
            "{args:?}"
        );
    }
    // The edges of each range are values.
    for args in [
        &[
            "run",
            tiny,
            "--alpha",
            "0",
            "--discount",
            "1",
            "--horizon",
            "1",
        ][..],
        &["run", tiny, "--alpha", "-0", "--time-limit", "0.5"],
        &["gen-graph", "--kind", "thesis-3.6", "--nodes", "2"],
        &["search", search, "--steps", "1"],
    ] {
        let out = uavplan(args);
        assert!(out.status.success(), "{args:?}: {}", stderr(&out));
    }
}

/// `gen-graph --kind thesis-3.7 --nodes 10` ignored --nodes, and `search --steps 20
/// --heatmaps 5,100 --out DIR` drew no heat map at step 100 and said nothing (now a usage
/// error: `tests/search.rs`).
#[test]
fn an_option_that_cannot_apply_is_refused() {
    let out = uavplan(&["gen-graph", "--kind", "thesis-3.7", "--nodes", "10"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stdout(&out).is_empty());
    assert!(
        stderr(&out).starts_with(
            "error: --nodes does not apply to --kind thesis-3.7, which has the thesis's 250 \
             nodes\n\nUsage: uavplan gen-graph "
        ),
        "{}",
        stderr(&out)
    );
    // Without --nodes, thesis-3.6 still has 50 nodes.
    let doc = json(&uavplan(&["gen-graph", "--kind", "thesis-3.6"]));
    assert_eq!(doc["nodes"].as_array().unwrap().len(), 50);

    let dir = std::env::temp_dir().join(format!("uavplan-heatmaps-{}", std::process::id()));
    let out_dir = dir.to_str().unwrap();
    let search = "scenarios/search/fig4-5.ron";
    let out = uavplan(&["search", search, "--heatmaps", "501", "--out", out_dir]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        stderr(&out),
        format!(
            "error: --heatmaps asks for step 501, but the run ends at step 500 (the steps of \
             {search})\n"
        )
    );
    assert!(!dir.exists(), "nothing is written");
    // Heat maps are drawn only into --out.
    let out = uavplan(&["search", search, "--steps", "5", "--heatmaps", "5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--out <DIR>"), "{}", stderr(&out));
    // The last step itself is a heat map's.
    let out = uavplan(&[
        "search",
        search,
        "--steps",
        "5",
        "--heatmaps",
        "0,5",
        "--out",
        out_dir,
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(dir.join("heatmap-5.svg").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `robust-path` and `robust-compare` given a scenario refused it with the parse error
/// alone; `check`, `run` and `search` gave a graph file the same. Each now ends with the note
/// that `check` and `search` give a scenario of the other kind.
#[test]
fn a_file_of_another_kind_is_noted_with_the_command_that_takes_it() {
    let mission = "scenarios/fig5-5.ron";
    let search = "scenarios/search/fig4-5.ron";
    let mission_note =
        format!("\nnote: {mission} is a mission scenario: `uavplan run {mission}` flies it\n");
    let search_note = format!(
        "\nnote: {search} is a search scenario (thesis ch. 4): `uavplan search {search}` runs it\n"
    );
    for (args, note) in [
        (&["robust-path", mission, "--alpha", "1"][..], &mission_note),
        (&["robust-compare", mission], &mission_note),
        (&["robust-path", search, "--beta", "1"], &search_note),
        (&["robust-compare", search], &search_note),
    ] {
        let out = uavplan(args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let error = stderr(&out);
        assert!(
            error.starts_with(&format!("error: {}:", args[1])),
            "{error}"
        );
        assert!(error.ends_with(note.as_str()), "{args:?}: {error}");
    }

    let dir = std::env::temp_dir().join(format!("uavplan-kinds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for extension in ["json", "ron"] {
        let graph = dir.join(format!("g.{extension}"));
        let generated = uavplan(&["gen-graph", "--kind", "thesis-3.6", "--format", extension]);
        std::fs::write(&graph, &generated.stdout).unwrap();
        let graph = graph.to_str().unwrap();
        for command in ["check", "run", "search"] {
            let out = uavplan(&[command, graph]);
            assert_eq!(out.status.code(), Some(1), "{command} {graph}");
            assert!(
                stderr(&out).ends_with(&format!(
                    "\nnote: {graph} is a robust graph file (thesis ch. 3): `uavplan robust-path \
                     {graph} --alpha A` plans on it\n"
                )),
                "{command}: {}",
                stderr(&out)
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `robust-path --to 999` on a 50-node graph said `(0..50)`, and without --alpha or --beta
/// it said only that --alpha was required.
#[test]
fn robust_path_says_which_nodes_and_weights_it_takes() {
    let dir = std::env::temp_dir().join(format!("uavplan-nodes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let graph = dir.join("g50.json");
    let generated = uavplan(&["gen-graph", "--kind", "thesis-3.6"]);
    std::fs::write(&graph, &generated.stdout).unwrap();
    let graph = graph.to_str().unwrap();
    for (option, node) in [("--to", "999"), ("--from", "50")] {
        let out = uavplan(&["robust-path", graph, "--alpha", "1", option, node]);
        assert_eq!(out.status.code(), Some(1));
        assert_eq!(
            stderr(&out),
            format!("error: {option} {node} is not a node of {graph}: its nodes are 0 to 49\n")
        );
    }
    let out = uavplan(&[
        "robust-path",
        graph,
        "--alpha",
        "1",
        "--from",
        "49",
        "--to",
        "0",
    ]);
    let route = json(&uavplan(&[
        "robust-path",
        graph,
        "--alpha",
        "1",
        "--from",
        "49",
        "--to",
        "0",
        "--format",
        "json",
    ]));
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(route["path"][0], 49);

    let out = uavplan(&["robust-path", graph]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).starts_with(
            "error: one of --alpha or --beta is needed\n\nUsage: uavplan robust-path <GRAPH> \
             (--alpha <ALPHA> | --beta <BETA>)"
        ),
        "{}",
        stderr(&out)
    );
    let out = uavplan(&["robust-path", graph, "--alpha", "1", "--beta", "1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("cannot be used with"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An error written to a stderr that cannot take it (`2>/dev/full`) made `eprintln!` panic,
/// and the command exited 101, a panic's code: it exits 1, its own.
#[cfg(target_os = "linux")]
#[test]
fn an_error_to_a_full_stderr_still_exits_with_its_code() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .expect("Linux has /dev/full");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_uavplan"))
        .args(["check", "scenarios/no-such.ron"])
        .current_dir(root())
        .env_remove("RUST_LOG")
        .stderr(full)
        .status()
        .expect("the binary runs");
    assert_eq!(status.code(), Some(1));
}
