//! The examples of `docs/robust-graph-format.md` parse, and its JSON and RON describe the same
//! problem.

use uavplan_robust_path::{RobustProblem, nominal_path};

const DOC: &str = include_str!("../../../docs/robust-graph-format.md");

/// The body of the first fenced block tagged `tag`.
fn block(tag: &str) -> &'static str {
    let fence = format!("```{tag}\n");
    let start = DOC.find(&fence).expect("the block exists") + fence.len();
    let end = start + DOC[start..].find("```").expect("the block ends");
    &DOC[start..end]
}

#[test]
fn json_and_ron_examples_agree() {
    let json = RobustProblem::from_json_str(block("json")).unwrap();
    let ron = RobustProblem::from_ron_str(block("ron")).unwrap();
    assert_eq!(json, ron);
    assert_eq!(
        (json.graph().node_count(), json.graph().arc_count()),
        (4, 4)
    );
    let path = nominal_path(json.graph(), json.origin(), json.goal()).unwrap();
    assert!(path.is_some());
}

/// The error block of "Errors" showed `[-0.732…, 2.732…]` and `(0..4)` where the library
/// printed every digit and the CLI said `0 to 3`: each documented message is now made by an
/// input and must be in the document verbatim.
#[test]
fn documented_errors_are_the_librarys() {
    let errors = DOC
        .split("A bad arc is named by its index")
        .nth(1)
        .expect("the Errors section");
    let ok = r#"{"from": 0, "to": 1, "lower": 1, "upper": 2}"#;
    let file = |arcs: &[&str], goal: usize| {
        format!(
            r#"{{"node_count": 4, "origin": 0, "goal": {goal}, "arcs": [{}]}}"#,
            arcs.join(", ")
        )
    };
    for text in [
        file(
            &[
                ok,
                ok,
                ok,
                r#"{"from": 2, "to": 3, "lower": 3, "upper": 1}"#,
            ],
            3,
        ),
        file(&[ok, r#"{"from": 0, "to": 1, "lower": 1, "mean": 1}"#], 3),
        file(&[r#"{"from": 0, "to": 1, "mean": 1, "sigma": 1}"#], 3),
        file(
            &[ok, ok, r#"{"from": 1, "to": 3, "lower": 1, "upper": 1e20}"#],
            3,
        ),
        file(&[r#"{"from": 0, "to": 7, "lower": 1, "upper": 2}"#], 3),
        file(&[ok], 9),
        r#"{"node_count": 100000000000, "origin": 0, "goal": 1, "arcs": []}"#.to_owned(),
    ] {
        let message = RobustProblem::from_json_str(&text).unwrap_err().to_string();
        assert!(
            errors.contains(&format!("\n{message}\n")),
            "the document does not show `{message}`"
        );
    }
    for text in [
        "(node_count: 2, goal: 1, arcs: [])",
        "(node_count: 2, origin: 0, goal: 1, arcs: [(from: 0, to: 1, lowr: 1)])",
    ] {
        let message = RobustProblem::from_ron_str(text).unwrap_err().to_string();
        // The prose shows the start of the parser's message, wrapped, without the position
        // and the field (`arcs[0]: `) in front of it.
        let (_, after_position) = message.split_once(": ").unwrap();
        let start: String = after_position
            .strip_prefix("arcs[0]: ")
            .unwrap_or(after_position)
            .chars()
            .take(40)
            .collect();
        let prose = errors.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(
            prose.contains(&start),
            "the document does not show `{message}`"
        );
    }
}
