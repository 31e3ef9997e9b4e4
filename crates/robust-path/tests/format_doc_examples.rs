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
