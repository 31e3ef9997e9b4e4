//! The graph file format (JSON or RON, `docs/robust-graph-format.md`): text to
//! [`RobustProblem`] and back. This crate reads no files: callers pass the text.

use ron::extensions::Extensions;
use serde::{Deserialize, Serialize};
use serde_path_to_error::{Path as FieldPath, Segment};
use uavplan_geom::Point;

use crate::{ArcCost, ArcInput, GraphError, MAX_NODES, RobustProblem, UncertainGraph};

/// The file as serde sees it.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GraphFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    nodes: Option<Vec<[f64; 2]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    node_count: Option<usize>,
    #[serde(default)]
    directed: bool,
    origin: usize,
    goal: usize,
    arcs: Vec<ArcRecord>,
}

/// One arc as serde sees it: an interval or moments.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ArcRecord {
    from: usize,
    to: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    lower: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    upper: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mean: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sigma: Option<f64>,
}

impl RobustProblem {
    /// Parses a graph file in JSON. Errors give the line and column of a syntax or shape
    /// error, with the field at fault (`arcs[2].lower: ...`), or name the arc (or node) at
    /// fault.
    ///
    /// A leading UTF-8 byte order mark is skipped (some Windows editors write one), and
    /// columns on the first line are counted after it, as an editor shows them.
    pub fn from_json_str(text: &str) -> Result<RobustProblem, GraphError> {
        let text = without_byte_order_mark(text);
        let json_error = |e: serde_json::Error, path: Option<&FieldPath>| {
            let message = e.to_string();
            // serde_json appends " at line L column C"; the error carries them already.
            let message = match message.rfind(" at line ") {
                Some(at) => message[..at].to_string(),
                None => message,
            };
            GraphError::Parse {
                format: "JSON",
                line: e.line().max(1),
                // serde_json says column 0 before the line's first character (an empty text).
                column: e.column().max(1),
                message: with_field(path, &in_file_words(&message)),
            }
        };
        let mut deserializer = serde_json::Deserializer::from_str(text);
        let file: GraphFile = serde_path_to_error::deserialize(&mut deserializer).map_err(|e| {
            let path = e.path().clone();
            json_error(e.into_inner(), Some(&path))
        })?;
        deserializer.end().map_err(|e| json_error(e, None))?;
        file.into_problem()
    }

    /// Parses a graph file in RON (optional fields may be written without `Some(..)`).
    /// Errors give the line and column, with the field at fault, as [`Self::from_json_str`]'s;
    /// a leading byte order mark is skipped as there.
    pub fn from_ron_str(text: &str) -> Result<RobustProblem, GraphError> {
        let text = without_byte_order_mark(text);
        let options = ron::Options::default().with_default_extension(Extensions::IMPLICIT_SOME);
        let ron_error = |e: ron::error::SpannedError, path: Option<&FieldPath>| {
            if let Some(fault) = misread_whole_number(text, &e) {
                return GraphError::Parse {
                    format: "RON",
                    line: fault.at.line,
                    column: fault.at.col,
                    message: format!(
                        "{}: must be a whole number (0, 1, 2, ...), not {}",
                        field_path(path, fault.field),
                        fault.written
                    ),
                };
            }
            let at = ron_position(text, &e.span);
            GraphError::Parse {
                format: "RON",
                line: at.line,
                column: at.col,
                message: with_field(path, &in_file_words(&e.code.to_string())),
            }
        };
        let mut deserializer = ron::Deserializer::from_str_with_options(text, &options)
            .map_err(|e| ron_error(e, None))?;
        let file: GraphFile = serde_path_to_error::deserialize(&mut deserializer).map_err(|e| {
            let path = e.path().clone();
            let e = deserializer.span_error(e.into_inner());
            ron_error(e, Some(&path))
        })?;
        deserializer
            .end()
            .map_err(|e| ron_error(deserializer.span_error(e), None))?;
        file.into_problem()
    }

    /// The problem as pretty JSON. Arcs keep the form they were given in (interval or
    /// moments). Positions are written when every node has one; otherwise only the node
    /// count is.
    pub fn to_json_string(&self) -> Result<String, GraphError> {
        serde_json::to_string_pretty(&GraphFile::from_problem(self)).map_err(|e| {
            GraphError::Write {
                format: "JSON",
                message: e.to_string(),
            }
        })
    }

    /// The problem as pretty RON (one arc per line), with the same choices as
    /// [`Self::to_json_string`].
    pub fn to_ron_string(&self) -> Result<String, GraphError> {
        let config = ron::ser::PrettyConfig::new()
            .depth_limit(2)
            .indentor("  ")
            .extensions(Extensions::IMPLICIT_SOME);
        ron::ser::to_string_pretty(&GraphFile::from_problem(self), config).map_err(|e| {
            GraphError::Write {
                format: "RON",
                message: e.to_string(),
            }
        })
    }
}

/// `text` without its leading UTF-8 byte order mark, if it has one (as the mission's
/// scenario files, `uavplan_mission::without_byte_order_mark`, which this crate is below).
fn without_byte_order_mark(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// A parser's message in the file's words: RON and serde_json name the serde types
/// (``missing field named `origin` in `GraphFile` ``, `expected struct ArcRecord`), which a
/// reader of the file has never seen. Only those phrases are replaced, so that a word of the
/// file quoted in the message (a misspelt field) stays as written.
fn in_file_words(message: &str) -> String {
    [
        ("struct `GraphFile`", "the graph file"),
        ("struct GraphFile", "the graph file"),
        (" in `GraphFile`", " in the graph file"),
        ("struct `ArcRecord`", "an arc"),
        ("struct ArcRecord", "an arc"),
        (" in `ArcRecord`", " in an arc"),
    ]
    .iter()
    .fold(message.to_owned(), |message, (serde, file)| {
        message.replace(serde, file)
    })
}

/// Where a RON error is: the start of ron's span, or its end when the span is blank. ron
/// starts the span of some errors (a value of the wrong type) at the blank before the value
/// at fault, one column early or at the end of the line before; the value begins where the
/// blank ends.
fn ron_position(text: &str, span: &ron::error::Span) -> ron::error::Position {
    let (start, end) = (offset_of(text, &span.start), offset_of(text, &span.end));
    if start < end && text[start..end].trim().is_empty() {
        span.end
    } else {
        span.start
    }
}

/// The byte offset of a line and column (counted in characters, from 1) in `text`; the end
/// of the text for a position past it.
fn offset_of(text: &str, position: &ron::error::Position) -> usize {
    let (mut line, mut column) = (1, 1);
    for (offset, c) in text.char_indices() {
        if (line, column) >= (position.line, position.col) {
            return offset;
        }
        if c == '\n' {
            (line, column) = (line + 1, 1);
        } else {
            column += 1;
        }
    }
    text.len()
}

/// The line and column of a byte offset in `text`.
fn position_of(text: &str, offset: usize) -> ron::error::Position {
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |newline| newline + 1);
    ron::error::Position {
        line: before.matches('\n').count() + 1,
        col: before[line_start..].chars().count() + 1,
    }
}

/// The fields of a graph file that hold a whole number: a node count or a node's index.
const WHOLE_NUMBER_FIELDS: [&str; 5] = ["node_count", "origin", "goal", "from", "to"];

/// A decimal or negative number where a whole number goes.
struct MisreadWholeNumber<'t> {
    field: &'t str,
    written: &'t str,
    /// Where the number begins, its sign included.
    at: ron::error::Position,
}

/// A decimal (`0.5`, `1e3`) or a negative number written as the value of one of the
/// [`WHOLE_NUMBER_FIELDS`]. ron reads a decimal's leading digits as the whole number and
/// then stops at the `.` or the `e` (wanting a comma, a closing bracket, or another digit),
/// and reads `-1` as out of bounds: its own message names neither the field nor the number.
fn misread_whole_number<'t>(
    text: &'t str,
    error: &ron::error::SpannedError,
) -> Option<MisreadWholeNumber<'t>> {
    if !matches!(
        error.code,
        ron::Error::ExpectedComma
            | ron::Error::ExpectedStructLikeEnd
            | ron::Error::ExpectedArrayEnd
            | ron::Error::IntegerOutOfBounds
            | ron::Error::InvalidIntegerDigit { .. }
    ) {
        return None;
    }
    let stop = offset_of(text, &error.span.start);
    let in_number = |c: char| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '+' | '-');
    let start = text[..stop].trim_end_matches(in_number).len();
    let end = text[stop..]
        .find(|c: char| !in_number(c))
        .map_or(text.len(), |length| stop + length);
    let written = &text[start..end];
    let numeric = written
        .trim_start_matches(['-', '+'])
        .starts_with(|c: char| c.is_ascii_digit());
    if !numeric || !(written.starts_with('-') || written.contains(['.', 'e', 'E'])) {
        return None;
    }
    let name = text[..start].trim_end().strip_suffix(':')?.trim_end();
    let field = &name[name
        .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_')
        .len()..];
    WHOLE_NUMBER_FIELDS
        .contains(&field)
        .then(|| MisreadWholeNumber {
            field,
            written,
            at: position_of(text, start),
        })
}

/// `message` after the path of the field the parser was in (`arcs[2].lower: Expected
/// float`), as far as it had read: the path ends before a part it could not name, and before
/// a last field the message names itself (an unknown field, `` `uper` ``). An error at the
/// top level, or outside any value, is the message alone.
fn with_field(path: Option<&FieldPath>, message: &str) -> String {
    let known = known_segments(path);
    let shown = match known.split_last() {
        Some((Segment::Map { key }, rest)) if message.contains(&format!("`{key}`")) => rest,
        _ => &known[..],
    };
    let field = written_path(shown);
    if field.is_empty() {
        message.to_owned()
    } else {
        format!("{field}: {message}")
    }
}

/// The path to `field`, a field whose value the parser had read when it failed: the path
/// it was in (`arcs[0]`, or nothing at the top level), with `field` after it unless it ends
/// there already.
fn field_path(path: Option<&FieldPath>, field: &str) -> String {
    let known = known_segments(path);
    let written = written_path(&known);
    match known.last() {
        Some(Segment::Map { key }) if key == field => written,
        Some(_) => format!("{written}.{field}"),
        None => field.to_owned(),
    }
}

/// The segments of `path` up to the first the parser could not name.
fn known_segments(path: Option<&FieldPath>) -> Vec<&Segment> {
    path.into_iter()
        .flatten()
        .take_while(|segment| !matches!(segment, Segment::Unknown))
        .collect()
}

/// Segments as a file's reader writes them: `arcs[2].lower`.
fn written_path(segments: &[&Segment]) -> String {
    let mut field = String::new();
    for segment in segments {
        match segment {
            Segment::Seq { index } => field.push_str(&format!("[{index}]")),
            named => {
                if !field.is_empty() {
                    field.push('.');
                }
                field.push_str(&named.to_string());
            }
        }
    }
    field
}

impl GraphFile {
    fn into_problem(self) -> Result<RobustProblem, GraphError> {
        let positions = match (self.nodes, self.node_count) {
            (Some(nodes), None) => nodes
                .into_iter()
                .map(|[x, y]| Some(Point::new(x, y)))
                .collect(),
            // Checked before the allocation: a count of 1e11 would otherwise abort the
            // process with a failed allocation of terabytes.
            (None, Some(count)) if count > MAX_NODES => {
                return Err(GraphError::TooManyNodes {
                    field: "node_count",
                    node_count: count,
                });
            }
            (None, Some(count)) => vec![None; count],
            (Some(_), Some(_)) => return Err(GraphError::BothNodeFields),
            (None, None) => return Err(GraphError::NoNodeFields),
        };
        let arcs = self
            .arcs
            .into_iter()
            .enumerate()
            .map(|(index, record)| record.into_input(index))
            .collect::<Result<Vec<_>, _>>()?;
        let graph = UncertainGraph::new(positions, self.directed, arcs)?;
        RobustProblem::new(graph, self.origin, self.goal)
    }

    fn from_problem(problem: &RobustProblem) -> GraphFile {
        let graph = problem.graph();
        let all_placed: Option<Vec<[f64; 2]>> = graph
            .positions()
            .iter()
            .map(|p| p.map(|p| [p.x, p.y]))
            .collect();
        let (nodes, node_count) = match all_placed {
            Some(nodes) if !nodes.is_empty() => (Some(nodes), None),
            _ => (None, Some(graph.node_count())),
        };
        let arcs = graph
            .arcs()
            .iter()
            .map(|arc| {
                let mut record = ArcRecord {
                    from: arc.from(),
                    to: arc.to(),
                    lower: None,
                    upper: None,
                    mean: None,
                    sigma: None,
                };
                match arc.given() {
                    ArcCost::Interval { lower, upper } => {
                        record.lower = Some(lower);
                        record.upper = Some(upper);
                    }
                    ArcCost::Moments { mean, sigma } => {
                        record.mean = Some(mean);
                        record.sigma = Some(sigma);
                    }
                }
                record
            })
            .collect();
        GraphFile {
            nodes,
            node_count,
            directed: graph.is_directed(),
            origin: problem.origin(),
            goal: problem.goal(),
            arcs,
        }
    }
}

impl ArcRecord {
    fn into_input(self, arc: usize) -> Result<ArcInput, GraphError> {
        let cost = match (self.lower, self.upper, self.mean, self.sigma) {
            (Some(lower), Some(upper), None, None) => ArcCost::Interval { lower, upper },
            (None, None, Some(mean), Some(sigma)) => ArcCost::Moments { mean, sigma },
            (lower, upper, mean, sigma) => {
                let present: Vec<&str> = [
                    ("lower", lower),
                    ("upper", upper),
                    ("mean", mean),
                    ("sigma", sigma),
                ]
                .iter()
                .filter(|(_, v)| v.is_some())
                .map(|(name, _)| *name)
                .collect();
                return Err(GraphError::ArcCostFields {
                    arc,
                    from: self.from,
                    to: self.to,
                    found: if present.is_empty() {
                        "none".to_string()
                    } else {
                        present.join(", ")
                    },
                });
            }
        };
        Ok(ArcInput {
            from: self.from,
            to: self.to,
            cost,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FilePart;

    fn check_json(text: &str, expect: Result<(usize, usize), &str>) {
        match (RobustProblem::from_json_str(text), expect) {
            (Ok(problem), Ok((nodes, arcs))) => {
                assert_eq!(problem.graph().node_count(), nodes);
                assert_eq!(problem.graph().arc_count(), arcs);
                let again = RobustProblem::from_json_str(&problem.to_json_string().unwrap());
                assert_eq!(again.unwrap(), problem);
                let ron = RobustProblem::from_ron_str(&problem.to_ron_string().unwrap());
                assert_eq!(ron.unwrap(), problem);
            }
            (Err(e), Err(message)) => assert_eq!(e.to_string(), message),
            (got, want) => panic!("got {got:?}, want {want:?}"),
        }
    }

    #[test]
    fn the_documented_shape() {
        check_json(
            r#"{"nodes":[[0,0],[1,0],[1,1]],
                "arcs":[{"from":0,"to":1,"lower":1,"upper":2},
                        {"from":1,"to":2,"mean":1.5,"sigma":0.1}],
                "directed":false,"origin":0,"goal":2}"#,
            Ok((3, 2)),
        );
        check_json(
            r#"{"node_count":2,"arcs":[{"from":0,"to":1,"lower":1,"upper":1}],
                "origin":1,"goal":0}"#,
            Ok((2, 1)),
        );
    }

    /// Numbers read back exactly from JSON too (serde_json's default parser rounds about one
    /// number in five by an ulp: this upper came back as ...895).
    #[test]
    fn json_reads_back_the_numbers_it_wrote() {
        let upper = 0.21188820511242898;
        let graph = UncertainGraph::from_intervals(2, false, &[(0, 1, 0.1, upper)]).unwrap();
        let problem = RobustProblem::new(graph, 0, 1).unwrap();
        let back = RobustProblem::from_json_str(&problem.to_json_string().unwrap()).unwrap();
        assert_eq!(back.graph().arc(0).upper().to_bits(), upper.to_bits());
        assert_eq!(back, problem);
    }

    #[test]
    fn a_byte_order_mark_is_skipped_and_columns_count_after_it() {
        let json = r#"{"node_count":2,"arcs":[{"from":0,"to":1,"lower":1,"upper":1}],"origin":0,"goal":1}"#;
        let ron =
            "(node_count: 2, arcs: [(from: 0, to: 1, lower: 1, upper: 1)], origin: 0, goal: 1)";
        let plain = RobustProblem::from_json_str(json).unwrap();
        assert_eq!(
            RobustProblem::from_json_str(&format!("\u{feff}{json}")).unwrap(),
            plain
        );
        assert_eq!(
            RobustProblem::from_ron_str(&format!("\u{feff}{ron}")).unwrap(),
            plain
        );
        let bad = RobustProblem::from_json_str("\u{feff}{\"node_count\": x}").unwrap_err();
        assert_eq!(
            bad.to_string(),
            "JSON line 1, column 16: node_count: expected value"
        );
        let bad = RobustProblem::from_ron_str("\u{feff}(node_count: x)").unwrap_err();
        assert!(
            bad.to_string()
                .starts_with("RON line 1, column 14: node_count: "),
            "{bad}"
        );
    }

    #[test]
    fn errors_name_the_arc_or_the_position() {
        check_json(
            r#"{"node_count":2,"arcs":[{"from":0,"to":1,"lower":3,"upper":1}],"origin":0,"goal":1}"#,
            Err("arc 0 (0 -> 1): lower 3 is above upper 1"),
        );
        check_json(
            r#"{"node_count":2,"arcs":[{"from":0,"to":1,"lower":1,"upper":1},
                {"from":0,"to":1,"lower":1,"mean":1}],"origin":0,"goal":1}"#,
            Err(
                "arc 1 (0 -> 1): give either \"lower\" and \"upper\" or \"mean\" and \
                 \"sigma\"; found lower, mean",
            ),
        );
        check_json(
            r#"{"node_count":2,"arcs":[{"from":0,"to":3,"lower":1,"upper":1}],"origin":0,"goal":1}"#,
            Err("arc 0 names node 3, but the graph's nodes are 0 to 1"),
        );
        check_json(
            r#"{"node_count":2,"arcs":[],"origin":0,"goal":5}"#,
            Err("the goal is node 5, but the graph's nodes are 0 to 1"),
        );
        check_json(
            r#"{"arcs":[],"origin":0,"goal":0}"#,
            Err("give either \"nodes\" (a list of [x, y]) or \"node_count\"; found neither"),
        );
        check_json(
            "{\"node_count\":2,\n \"arcs\":[{\"from\":0,\"to\":1,\"uper\":1}],\"origin\":0,\"goal\":1}",
            Err(
                "JSON line 2, column 32: arcs[0]: unknown field `uper`, expected one of `from`, \
                 `to`, `lower`, `upper`, `mean`, `sigma`",
            ),
        );
        // serde_json says column 0 for an empty text; columns count from 1.
        check_json("", Err("JSON line 1, column 1: EOF while parsing a value"));
    }

    #[test]
    fn every_refusal_of_a_file_says_which_part_it_is_about() {
        let arcs =
            |arcs: &str| format!(r#"{{"node_count":3,"arcs":[{arcs}],"origin":0,"goal":1}}"#);
        let ok = r#"{"from":0,"to":1,"lower":1,"upper":2}"#;
        for (bad, why) in [
            (r#"{"from":0,"to":7,"lower":1,"upper":2}"#, "unknown node"),
            (r#"{"from":2,"to":2,"lower":1,"upper":2}"#, "self-loop"),
            (r#"{"from":0,"to":1,"lower":-1,"upper":2}"#, "negative"),
            (
                r#"{"from":0,"to":1,"lower":3,"upper":2}"#,
                "lower above upper",
            ),
            (
                r#"{"from":0,"to":1,"mean":1,"sigma":1}"#,
                "uniform below zero",
            ),
            (r#"{"from":0,"to":1,"lower":1}"#, "cost fields"),
        ] {
            let error =
                RobustProblem::from_json_str(&arcs(&format!("{ok},{ok},{bad}"))).unwrap_err();
            assert_eq!(error.file_part(), Some(FilePart::Arc(2)), "{why}: {error}");
        }
        let error = RobustProblem::from_ron_str(
            "(nodes: [(0.0, 0.0), (1.0, 0.0), (inf, 0.0)], origin: 0, goal: 1, arcs: [])",
        )
        .unwrap_err();
        assert_eq!(error.file_part(), Some(FilePart::Node(2)), "{error}");
        let error =
            RobustProblem::from_json_str(r#"{"node_count":2,"arcs":[],"origin":4,"goal":1}"#)
                .unwrap_err();
        assert_eq!(
            error.file_part(),
            Some(FilePart::Field("origin")),
            "{error}"
        );
        let error = RobustProblem::from_json_str(
            r#"{"nodes":[[0,0]],"node_count":1,"arcs":[],"origin":0,"goal":0}"#,
        )
        .unwrap_err();
        assert_eq!(
            error.file_part(),
            Some(FilePart::Field("node_count")),
            "{error}"
        );
        for text in [r#"{"arcs":[],"origin":0,"goal":0}"#, "{"] {
            let error = RobustProblem::from_json_str(text).unwrap_err();
            assert_eq!(error.file_part(), None, "{error}");
        }
    }

    /// `node_count: 100000000000` aborted the command with a failed allocation of 2.4 TB, and
    /// `node_count: 18446744073709551615` panicked with a capacity overflow: the count is
    /// checked before anything is allocated.
    #[test]
    fn a_huge_node_count_is_refused_before_it_is_allocated() {
        for count in [100_000_000_000_usize, usize::MAX, MAX_NODES + 1] {
            let text = format!(
                r#"{{"node_count": {count}, "origin": 0, "goal": 1,
                    "arcs": [{{"from": 0, "to": 1, "lower": 1, "upper": 2}}]}}"#
            );
            let error = RobustProblem::from_json_str(&text).unwrap_err();
            assert_eq!(
                error.to_string(),
                format!("node_count is {count}, but a graph may have at most 10000000 nodes")
            );
            assert_eq!(error.file_part(), Some(FilePart::Field("node_count")));
            let ron = format!("(node_count: {count}, origin: 0, goal: 1, arcs: [])");
            let error = RobustProblem::from_ron_str(&ron).unwrap_err();
            assert_eq!(error.file_part(), Some(FilePart::Field("node_count")));
        }
    }

    /// The parsers' messages named the serde types: "missing field named `origin` in
    /// `GraphFile`", "expected struct ArcRecord".
    #[test]
    fn parse_errors_speak_of_the_file_and_its_arcs() {
        for (text, message) in [
            (
                "(node_count: 2, goal: 1, arcs: [])",
                "Unexpected missing field named `origin` in the graph file",
            ),
            (
                "(node_count: 2, origin: 0, goal: 1, arcs: [(from: 0, to: 1, lowr: 1)])",
                "arcs[0]: Unexpected field named `lowr` in an arc, expected one of `from`, \
                 `to`, `lower`, `upper`, `mean`, or `sigma` instead",
            ),
            (
                "(node_count: 2, origin: 0, goal: 1, arcs: [(to: 1, lower: 1, upper: 2)])",
                "arcs[0]: Unexpected missing field named `from` in an arc",
            ),
            ("[1]", "Expected opening `(` for the graph file"),
            (
                "GraphFile(origin: 0)",
                "Unexpected missing field named `goal` in the graph file",
            ),
            (
                "(GraphFile: 1, node_count: 2, origin: 0, goal: 1, arcs: [])",
                "Unexpected field named `GraphFile` in the graph file, expected one of \
                 `nodes`, `node_count`, `directed`, `origin`, `goal`, or `arcs` instead",
            ),
            (
                "(node_count: 2, origin: 0, goal: 1, arcs: [Bar(from: 0, to: 1)])",
                "arcs[0]: Expected an arc but found `Bar`",
            ),
        ] {
            match RobustProblem::from_ron_str(text) {
                Err(GraphError::Parse { message: got, .. }) => assert_eq!(got, message, "{text}"),
                other => panic!("{text}: {other:?}"),
            }
        }
        for (text, message) in [
            ("1", "invalid type: integer `1`, expected the graph file"),
            (
                r#"{"node_count": 2, "origin": 0, "goal": 1, "arcs": [1]}"#,
                "arcs[0]: invalid type: integer `1`, expected an arc",
            ),
        ] {
            match RobustProblem::from_json_str(text) {
                Err(GraphError::Parse { message: got, .. }) => assert_eq!(got, message, "{text}"),
                other => panic!("{text}: {other:?}"),
            }
        }
    }

    /// A value of the wrong type deep in the file was reported by its position alone, at
    /// the blank before it (`RON line 2, column 70: Expected float`): the message now names
    /// the field, as a scenario file's does, and the position is the value's.
    #[test]
    fn parse_errors_name_the_field_at_fault() {
        let ron = |text: &str| RobustProblem::from_ron_str(text).unwrap_err().to_string();
        let json = |text: &str| RobustProblem::from_json_str(text).unwrap_err().to_string();
        assert_eq!(
            ron(
                "(node_count: 2, origin: 0, goal: 1,\n arcs: [(from: 0, to: 1, lower: 1, upper: 2), (from: 1, to: 0, lower: \"a\", upper: 2)])"
            ),
            "RON line 2, column 71: arcs[1].lower: Expected float",
        );
        assert_eq!(
            ron("(nodes: [(0.0, 0.0), (1.0, x)], origin: 0, goal: 1, arcs: [])"),
            "RON line 1, column 28: nodes[1][1]: Expected float",
        );
        assert_eq!(
            ron("(node_count: 2, origin: 0, goal: 1,\n  directed:\n    1, arcs: [])"),
            "RON line 3, column 5: directed: Expected boolean",
        );
        assert_eq!(
            json(r#"{"nodes": [[0, 0], [1, true]], "origin": 0, "goal": 1, "arcs": []}"#),
            "JSON line 1, column 27: nodes[1][1]: invalid type: boolean `true`, expected f64",
        );
        assert_eq!(
            json(r#"{"node_count": 2, "origin": 0, "goal": 1, "arcs": [{"from": 0, "to": -1}]}"#),
            "JSON line 1, column 71: arcs[0].to: invalid value: integer `-1`, expected usize",
        );
        // Outside any field, and at the top level, there is none to name.
        assert_eq!(
            json(r#"{"node_count": 2, "origin": 0, "goal": 1, "arcs": []} x"#),
            "JSON line 1, column 55: trailing characters",
        );
        assert_eq!(
            ron("(node_count: 2, origin: 0, goal: 1, arcs: []) x"),
            "RON line 1, column 47: Non-whitespace trailing characters",
        );
        assert_eq!(
            json("1"),
            "JSON line 1, column 1: invalid type: integer `1`, expected the graph file",
        );
    }

    #[test]
    fn a_decimal_or_negative_node_number_is_named_with_its_field() {
        let ron = |text: &str| RobustProblem::from_ron_str(text).unwrap_err().to_string();
        let whole = "must be a whole number (0, 1, 2, ...)";
        for (text, said) in [
            (
                "(node_count: 2, origin: 0.5, goal: 1, arcs: [])",
                format!("RON line 1, column 25: origin: {whole}, not 0.5"),
            ),
            (
                "(node_count: 2, origin: -1, goal: 1, arcs: [])",
                format!("RON line 1, column 25: origin: {whole}, not -1"),
            ),
            (
                "(node_count: 2.5, origin: 0, goal: 1, arcs: [])",
                format!("RON line 1, column 14: node_count: {whole}, not 2.5"),
            ),
            (
                "(node_count: 2, origin: 0, goal: 1,\n arcs: [(from: 0.0, to: 1, lower: 1, upper: 2)])",
                format!("RON line 2, column 16: arcs[0].from: {whole}, not 0.0"),
            ),
            (
                "(node_count: 2, origin: 0, goal: 1, arcs: [(from: 0, lower: 1, upper: 2, to: 1.5)])",
                format!("RON line 1, column 78: arcs[0].to: {whole}, not 1.5"),
            ),
            (
                "(node_count: 2, origin: 0, goal: 1, arcs: [(from: 1e3, to: 1, lower: 1, upper: 2)])",
                format!("RON line 1, column 51: arcs[0].from: {whole}, not 1e3"),
            ),
        ] {
            assert_eq!(ron(text), said, "{text}");
        }
        // A decimal where a decimal goes is no fault, and a field that is not a whole
        // number keeps ron's own message.
        assert!(
            RobustProblem::from_ron_str(
                "(node_count: 2, origin: 0, goal: 1, arcs: [(from: 0, to: 1, lower: 1.5, upper: 2)])"
            )
            .is_ok()
        );
        assert_eq!(
            ron("(node_count: 2, origin: 0, goal: 1, directed: 1.5, arcs: [])"),
            "RON line 1, column 47: directed: Expected boolean"
        );
    }

    #[test]
    fn ron_reads_without_some() {
        let problem = RobustProblem::from_ron_str(
            "(node_count: 2, origin: 0, goal: 1, directed: true,
              arcs: [(from: 0, to: 1, mean: 2.0, sigma: 0.5)])",
        )
        .unwrap();
        assert!(problem.graph().is_directed());
        assert_eq!(problem.graph().arc(0).mean(), 2.0);
        let e = RobustProblem::from_ron_str("(node_count: 2,\n  origin: x)").unwrap_err();
        assert!(
            matches!(
                e,
                GraphError::Parse {
                    format: "RON",
                    line: 2,
                    ..
                }
            ),
            "{e}"
        );
    }
}
