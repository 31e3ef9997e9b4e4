//! `robust-path` and `robust-compare` on the graph files of a user walkthrough: a huge
//! `node_count`, arc costs too large for the planners, an unreachable goal, a beta or an alpha
//! too large for the graph, and numbers of hundreds of digits.

mod common;

use std::path::PathBuf;

use common::*;

/// A directory of its own for one test's graph files.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("uavplan-robust-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `text` as `name` in `dir`; returns its path as text.
fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}

/// Runs `args` and checks that it fails with exit 1 and exactly `message` on stderr.
fn fails_with(args: &[&str], message: &str) {
    let out = uavplan(args);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
    assert_eq!(stderr(&out), format!("error: {message}\n"), "{args:?}");
    assert!(stdout(&out).is_empty(), "{args:?}: {}", stdout(&out));
}

/// Two parallel arcs from 0 to 1: a `[1, 2]` and a `[2.5, 3.2]`, both of small variance.
const TWO_ARCS: &str = r#"{"node_count": 2, "origin": 0, "goal": 1, "arcs": [
  {"from": 0, "to": 1, "lower": 1, "upper": 2},
  {"from": 0, "to": 1, "lower": 2.5, "upper": 3.2}
]}"#;

/// `node_count: 100000000000` aborted both commands ("memory allocation of 2400000000000
/// bytes failed", exit 134), and `18446744073709551615` panicked with a capacity overflow.
#[test]
fn a_huge_node_count_is_refused_with_its_position() {
    let dir = scratch("nodes");
    for count in ["100000000000", "18446744073709551615"] {
        let graph = write(
            &dir,
            "hugenode.json",
            &format!(
                "{{\"origin\": 0, \"goal\": 1,\n \"node_count\": {count},\n \"arcs\": \
                 [{{\"from\": 0, \"to\": 1, \"lower\": 1, \"upper\": 2}}]}}"
            ),
        );
        let message = format!(
            "{graph}:2:16: node_count is {count}, but a graph may have at most 10000000 nodes"
        );
        fails_with(&["robust-path", &graph, "--alpha", "1"], &message);
        fails_with(&["robust-compare", &graph], &message);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Costs the format took: `1e155` overflowed the variance ("the goal cannot be reached from
/// the origin"), `1e200` and `mean 1e300` gave "arc 0 (0 -> 1) has weight NaN; Dijkstra needs
/// weights >= 0", and `1e20` made robust-compare's HiGHS fail "while building model".
#[test]
fn costs_beyond_the_bound_are_refused_with_the_arc() {
    let dir = scratch("costs");
    for (cost, message) in [
        (r#""lower": 1e155, "upper": 2e155"#, "lower is 1e155"),
        (r#""lower": 1e200, "upper": 1e201"#, "lower is 1e200"),
        (r#""mean": 1e300, "sigma": 1e299"#, "mean is 1e300"),
        (r#""lower": 1e20, "upper": 1e20"#, "lower is 1e20"),
        (r#""lower": 1, "upper": 2e10"#, "upper is 20000000000"),
    ] {
        let graph = write(
            &dir,
            "big.json",
            &format!(
                "{{\"node_count\": 2, \"origin\": 0, \"goal\": 1, \"arcs\": [\n  \
                 {{\"from\": 0, \"to\": 1, \"lower\": 1, \"upper\": 2}},\n  \
                 {{\"from\": 0, \"to\": 1, {cost}}}\n]}}"
            ),
        );
        let message =
            format!("{graph}:3:3: arc 1 (0 -> 1): {message}, but arc costs must be at most 1e10");
        fails_with(&["robust-path", &graph, "--alpha", "0"], &message);
        fails_with(&["robust-path", &graph, "--alpha", "1"], &message);
        fails_with(&["robust-compare", &graph], &message);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// robust-compare printed `none` and `-` rows and exited 0 where robust-path failed, and
/// robust-path said "the goal cannot be reached from the origin" whatever --from and --to.
#[test]
fn an_unreachable_goal_is_an_error_naming_both_nodes() {
    let dir = scratch("nopath");
    let graph = write(
        &dir,
        "nopath.json",
        r#"{"node_count": 3, "origin": 0, "goal": 2, "directed": true,
            "arcs": [{"from": 0, "to": 1, "lower": 1, "upper": 2}]}"#,
    );
    let not_from = |origin: usize, goal: usize| {
        format!("{graph}: node {goal} cannot be reached from node {origin}")
    };
    fails_with(&["robust-path", &graph, "--alpha", "1"], &not_from(0, 2));
    fails_with(&["robust-path", &graph, "--beta", "1"], &not_from(0, 2));
    fails_with(
        &[
            "robust-path",
            &graph,
            "--alpha",
            "1",
            "--from",
            "1",
            "--to",
            "2",
        ],
        &not_from(1, 2),
    );
    fails_with(
        &[
            "robust-path",
            &graph,
            "--alpha",
            "1",
            "--from",
            "1",
            "--to",
            "0",
        ],
        &not_from(1, 0),
    );
    for format in ["text", "json"] {
        fails_with(
            &["robust-compare", &graph, "--format", format],
            &not_from(0, 2),
        );
    }
    // The way that exists still plans.
    let route = json(&uavplan(&[
        "robust-path",
        &graph,
        "--alpha",
        "1",
        "--to",
        "1",
        "--format",
        "json",
    ]));
    assert_eq!(route["path"], serde_json::json!([0, 1]));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--beta 1e308` said "g.json: alpha is inf, but it must be finite and >= 0", blaming the
/// file and an option not given. Over the whole range --beta takes, the command plans with
/// short numbers or names --beta.
#[test]
fn every_beta_plans_or_names_beta() {
    let dir = scratch("beta");
    let graph = write(&dir, "g.json", TWO_ARCS);
    let max = f64::MAX.to_string();
    for beta in [
        "0",
        "1e-300",
        "1",
        "1e10",
        "1e200",
        "1e300",
        "4.9e307",
        "1e308",
        max.as_str(),
    ] {
        let out = uavplan(&["robust-path", &graph, "--beta", beta]);
        let text = stdout(&out);
        match out.status.code() {
            Some(0) => {
                for line in text.lines() {
                    assert!(line.len() < 120, "--beta {beta}: {line}");
                }
                let route = json(&uavplan(&[
                    "robust-path",
                    &graph,
                    "--beta",
                    beta,
                    "--format",
                    "json",
                ]));
                for key in ["mean", "variance", "objective", "alpha", "beta"] {
                    assert!(
                        route[key].as_f64().unwrap().is_finite(),
                        "--beta {beta}: {key}"
                    );
                }
            }
            Some(1) => {
                let shown = beta.parse::<f64>().unwrap();
                let prefix = format!(
                    "error: --beta {} is too large for {graph}: eq. 3.11 gives alpha = beta / \
                     (sigma_H + sigma_L) = ",
                    uavplan_geom::ShortNumber(shown)
                );
                assert!(
                    stderr(&out).starts_with(&prefix),
                    "--beta {beta}: {}",
                    stderr(&out)
                );
                assert!(!stderr(&out).contains(&format!("{graph}: alpha")));
            }
            code => panic!("--beta {beta}: exit {code:?}: {}", stderr(&out)),
        }
    }
    // The two ends: the largest beta is too large here, a beta of 1e300 is not.
    fails_with(
        &["robust-path", &graph, "--beta", "1e308"],
        &format!(
            "--beta 1e308 is too large for {graph}: eq. 3.11 gives alpha = beta / (sigma_H + \
             sigma_L) = 1e308 / 0.490747728811182 = inf, and ARSP's weight mean + alpha * \
             variance overflows to infinity"
        ),
    );
    let text = stdout(&uavplan(&["robust-path", &graph, "--beta", "1e300"]));
    assert_eq!(
        text,
        "path [0, 1]\nmean 2.850000  variance 0.040833  objective 8.320636e298  alpha \
         2.037707e300 (eq. 3.11, for beta 1e300)\nmean + beta * sigma 2.020726e299\n"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An alpha whose weights overflow made ARSP's goal look unreachable: both commands name
/// --alpha.
#[test]
fn an_alpha_too_large_for_the_graph_names_alpha() {
    let dir = scratch("alpha");
    // Variance 4 on the only arc: 1e308 * 4 overflows.
    let graph = write(
        &dir,
        "wide.json",
        r#"{"node_count": 2, "origin": 0, "goal": 1,
            "arcs": [{"from": 0, "to": 1, "mean": 10, "sigma": 2}]}"#,
    );
    let message = format!(
        "--alpha 1e308 is too large for {graph}: the ARSP weight mean + alpha * variance of arc \
         0 (0 -> 1), or of a path through it, overflows to infinity"
    );
    fails_with(&["robust-path", &graph, "--alpha", "1e308"], &message);
    fails_with(
        &[
            "robust-compare",
            &graph,
            "--alpha",
            "1e308",
            "--samples",
            "10",
        ],
        &message,
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--alpha 1e308` printed its objective and alpha in 300 digits, and robust-compare's
/// table and legend did the same for `--alpha 1e300` and `--gamma 1e300`; the JSON keeps
/// every digit.
#[test]
fn huge_numbers_are_printed_short() {
    let dir = scratch("short");
    let graph = write(&dir, "g.json", TWO_ARCS);
    let out = uavplan(&["robust-path", &graph, "--alpha", "1e308"]);
    assert_eq!(
        stdout(&out),
        "path [0, 1]\nmean 2.850000  variance 0.040833  objective 4.083333e306  alpha 1e308\n",
        "{}",
        stderr(&out)
    );
    let route = json(&uavplan(&[
        "robust-path",
        &graph,
        "--alpha",
        "1e308",
        "--format",
        "json",
    ]));
    assert_eq!(route["alpha"].as_f64(), Some(1e308));

    let args = [
        "robust-compare",
        &graph,
        "--alpha",
        "1e300",
        "--gamma",
        "1e300",
        "--samples",
        "10",
    ];
    let out = uavplan(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    for line in text.lines() {
        assert!(line.len() < 100, "{line}");
    }
    assert!(text.contains("arsp mean + 1e300 * variance"), "{text}");
    assert!(text.contains("the worst case with 1e300 arcs"), "{text}");
    assert!(
        text.lines().nth(2).unwrap().contains(" 4.0833e298 "),
        "{text}"
    );
    let doc = json(&uavplan(&[&args[..], &["--format", "json"]].concat()));
    assert_eq!(doc["alpha"].as_f64(), Some(1e300));
    assert_eq!(doc["gamma"].as_f64(), Some(1e300));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// robust-compare's JSON had no `seed` or `time_limit`, and its keys were documented
/// nowhere: every key it prints is in README's description of the command.
#[test]
fn robust_compare_json_says_what_ran_and_is_documented() {
    let dir = scratch("keys");
    let graph = write(&dir, "g.json", TWO_ARCS);
    let doc = json(&uavplan(&[
        "robust-compare",
        &graph,
        "--samples",
        "10",
        "--seed",
        "7",
        "--time-limit",
        "5",
        "--format",
        "json",
    ]));
    assert_eq!(doc["seed"], 7);
    assert_eq!(doc["time_limit"].as_f64(), Some(5.0));
    assert_eq!(doc["samples"], 10);
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let start = readme
        .find("- `robust-compare GRAPH")
        .expect("README lists robust-compare");
    let entry = &readme[start..start + readme[start..].find("\n\n").unwrap()];
    assert!(entry.contains("[--time-limit 60]"), "{entry}");
    let mut keys: Vec<String> = doc.as_object().unwrap().keys().cloned().collect();
    for (name, algorithm) in doc["algorithms"].as_object().unwrap() {
        keys.push(name.clone());
        keys.extend(algorithm.as_object().unwrap().keys().cloned());
    }
    for key in keys {
        assert!(
            entry.contains(&format!("\"{key}\"")),
            "README does not name {key}: {entry}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
