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

    // Negative numbers are values (refused with a reason, not taken for flags); a bad time
    // limit is refused before any planner runs.
    for (args, expected) in [
        (
            &["robust-path", graph, "--alpha", "-1"][..],
            "alpha is -1, but it must be finite and >= 0",
        ),
        (
            &["robust-compare", graph, "--time-limit", "-1"][..],
            "--time-limit must be a positive number of seconds, not -1",
        ),
        (
            &["robust-compare", graph, "--time-limit", "NaN"][..],
            "--time-limit must be a positive number of seconds, not NaN",
        ),
        (
            &["robust-compare", graph, "--time-limit", "1e300"][..],
            "--time-limit is 1e300 seconds, more than a duration holds",
        ),
    ] {
        let out = uavplan(args);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
        assert!(
            stderr(&out).contains(expected),
            "{args:?}: {}",
            stderr(&out)
        );
    }
    // Realizations the evaluation could not hold are a usage error.
    let out = uavplan(&["robust-compare", graph, "--samples", "4294967296"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("4294967296 is not in 1..=100000000"),
        "{}",
        stderr(&out)
    );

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
