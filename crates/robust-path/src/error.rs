//! Errors of the crate: a graph or file that cannot be accepted, and a query that cannot be run.
//!
//! Every error names the thing at fault: the arc's index in the input list and its end nodes,
//! the node, the parameter, or the position of a parse error.

use std::fmt;

use uavplan_geom::ShortNumber;

use crate::{MAX_COST, MAX_NODES};

/// The nodes of a graph with this many nodes, as an error names them after "but": `the
/// graph's nodes are 0 to 49`, `the graph's only node is 0`, `the graph has no nodes` (the
/// command line's wording for `--from` and `--to`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct NodeRange(pub(crate) usize);

impl fmt::Display for NodeRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            0 => f.write_str("the graph has no nodes"),
            1 => f.write_str("the graph's only node is 0"),
            count => write!(f, "the graph's nodes are 0 to {}", count - 1),
        }
    }
}

/// Why a graph, a problem or a graph file was refused.
///
/// Arcs are named by their 0-based index in the input list (`arcs` of a file) and their
/// `from -> to` end nodes, also 0-based.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GraphError {
    /// An arc names a node that does not exist.
    #[error("arc {arc} names node {node}, but {}", NodeRange(*.node_count))]
    UnknownNode {
        /// The arc's index.
        arc: usize,
        /// The node it names.
        node: usize,
        /// The number of nodes.
        node_count: usize,
    },
    /// An arc joins a node to itself.
    #[error("arc {arc} ({node} -> {node}) is a self-loop")]
    SelfLoop {
        /// The arc's index.
        arc: usize,
        /// The node.
        node: usize,
    },
    /// A cost number is NaN or infinite.
    #[error(
        "arc {arc} ({from} -> {to}): {quantity} is {}, not a finite number",
        ShortNumber(*.value)
    )]
    NonFinite {
        /// The arc's index.
        arc: usize,
        /// Its tail.
        from: usize,
        /// Its head.
        to: usize,
        /// Which number: `lower`, `upper`, `mean`, `sigma`, or the upper end derived from
        /// moments.
        quantity: &'static str,
        /// The value given.
        value: f64,
    },
    /// A cost number above [`MAX_COST`], the bound that keeps every sum the planners form
    /// finite and within what HiGHS takes for a number.
    #[error(
        "arc {arc} ({from} -> {to}): {quantity} is {}, but arc costs must be at most {:e}",
        ShortNumber(*.value),
        MAX_COST
    )]
    CostTooLarge {
        /// The arc's index.
        arc: usize,
        /// Its tail.
        from: usize,
        /// Its head.
        to: usize,
        /// Which number: `lower`, `upper`, `mean`, `sigma`, or the upper end derived from
        /// moments.
        quantity: &'static str,
        /// The value given or derived.
        value: f64,
    },
    /// More nodes than [`MAX_NODES`].
    #[error(
        "{}, but a graph may have at most {MAX_NODES} nodes",
        if *.field == "nodes" {
            format!("nodes lists {} nodes", .node_count)
        } else {
            format!("{} is {}", .field, .node_count)
        }
    )]
    TooManyNodes {
        /// Where the count comes from: `node_count`, or `nodes` (the list of positions).
        field: &'static str,
        /// The number of nodes asked for.
        node_count: usize,
    },
    /// A cost number that must not be negative is.
    #[error(
        "arc {arc} ({from} -> {to}): {quantity} is {}, but it must not be negative",
        ShortNumber(*.value)
    )]
    Negative {
        /// The arc's index.
        arc: usize,
        /// Its tail.
        from: usize,
        /// Its head.
        to: usize,
        /// Which number: `lower`, `mean` or `sigma`.
        quantity: &'static str,
        /// The value given.
        value: f64,
    },
    /// An interval whose lower end is above its upper end.
    #[error(
        "arc {arc} ({from} -> {to}): lower {} is above upper {}",
        ShortNumber(*.lower),
        ShortNumber(*.upper)
    )]
    LowerAboveUpper {
        /// The arc's index.
        arc: usize,
        /// Its tail.
        from: usize,
        /// Its head.
        to: usize,
        /// The lower cost.
        lower: f64,
        /// The upper cost.
        upper: f64,
    },
    /// Moments whose uniform interval `mean -+ sqrt(3) sigma` goes below zero.
    #[error(
        "arc {arc} ({from} -> {to}): mean {} and sigma {} give the uniform interval \
         [{}, {}], which goes below zero; arc costs must not be negative",
        ShortNumber(*.mean),
        ShortNumber(*.sigma),
        ShortNumber(*.lower),
        ShortNumber(*.upper)
    )]
    UniformBelowZero {
        /// The arc's index.
        arc: usize,
        /// Its tail.
        from: usize,
        /// Its head.
        to: usize,
        /// The mean given.
        mean: f64,
        /// The standard deviation given.
        sigma: f64,
        /// `mean - sqrt(3) sigma`.
        lower: f64,
        /// `mean + sqrt(3) sigma`.
        upper: f64,
    },
    /// A node coordinate is NaN or infinite.
    #[error("node {node} has a non-finite position ({}, {})", ShortNumber(*.x), ShortNumber(*.y))]
    NonFinitePosition {
        /// The node.
        node: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// A problem's origin or goal is not a node of its graph.
    #[error("the {role} is node {node}, but {}", NodeRange(*.node_count))]
    UnknownEndpoint {
        /// `origin` or `goal`.
        role: &'static str,
        /// The node given.
        node: usize,
        /// The number of nodes.
        node_count: usize,
    },
    /// A file arc gives neither `lower` and `upper` nor `mean` and `sigma`, or mixes them.
    #[error(
        "arc {arc} ({from} -> {to}): give either \"lower\" and \"upper\" or \"mean\" and \
         \"sigma\"; found {found}"
    )]
    ArcCostFields {
        /// The arc's index.
        arc: usize,
        /// Its tail.
        from: usize,
        /// Its head.
        to: usize,
        /// The cost fields present, e.g. `lower, mean` or `none`.
        found: String,
    },
    /// A file gives both `nodes` and `node_count`.
    #[error("give either \"nodes\" (a list of [x, y]) or \"node_count\"; found both")]
    BothNodeFields,
    /// A file gives neither `nodes` nor `node_count`.
    #[error("give either \"nodes\" (a list of [x, y]) or \"node_count\"; found neither")]
    NoNodeFields,
    /// A file is not valid JSON or RON, or does not have the format's shape.
    #[error("{format} line {line}, column {column}: {message}")]
    Parse {
        /// `JSON` or `RON`.
        format: &'static str,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What the parser says.
        message: String,
    },
    /// Writing a file failed (a value the format cannot hold).
    #[error("cannot write {format}: {message}")]
    Write {
        /// `JSON` or `RON`.
        format: &'static str,
        /// What the writer says.
        message: String,
    },
}

/// The part of a graph file (`docs/robust-graph-format.md`) that a [`GraphError`] is about,
/// for a caller that holds the text and wants to point at a line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilePart {
    /// Element `i` (from 0) of the `arcs` list.
    Arc(usize),
    /// Element `i` (from 0) of the `nodes` list.
    Node(usize),
    /// A top-level field: `origin`, `goal`, `node_count` or `nodes`.
    Field(&'static str),
}

impl GraphError {
    /// Which part of the file the error is about, when it is about one part. `None` for a
    /// parse error (which carries its own line and column), a write error, and a file that
    /// gives neither `nodes` nor `node_count`.
    ///
    /// ```
    /// use uavplan_robust_path::{FilePart, RobustProblem};
    ///
    /// let text = r#"{"node_count": 2, "origin": 0, "goal": 1,
    ///                "arcs": [{"from": 0, "to": 1, "lower": 2, "upper": 1}]}"#;
    /// let error = RobustProblem::from_json_str(text).unwrap_err();
    /// assert_eq!(error.file_part(), Some(FilePart::Arc(0)));
    /// ```
    pub fn file_part(&self) -> Option<FilePart> {
        match *self {
            GraphError::UnknownNode { arc, .. }
            | GraphError::SelfLoop { arc, .. }
            | GraphError::NonFinite { arc, .. }
            | GraphError::CostTooLarge { arc, .. }
            | GraphError::Negative { arc, .. }
            | GraphError::LowerAboveUpper { arc, .. }
            | GraphError::UniformBelowZero { arc, .. }
            | GraphError::ArcCostFields { arc, .. } => Some(FilePart::Arc(arc)),
            GraphError::NonFinitePosition { node, .. } => Some(FilePart::Node(node)),
            GraphError::UnknownEndpoint { role, .. } => Some(FilePart::Field(role)),
            GraphError::TooManyNodes { field, .. } => Some(FilePart::Field(field)),
            // Both were given: point at the second way of giving the nodes.
            GraphError::BothNodeFields => Some(FilePart::Field("node_count")),
            GraphError::NoNodeFields | GraphError::Parse { .. } | GraphError::Write { .. } => None,
        }
    }
}

/// Why a planner could not run on the given query.
///
/// "No path between origin and goal" is not an error: planners return `None` (or a status)
/// for it. A MILP that stops at its time limit is not an error either: see
/// [`crate::MilpStatus`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The origin or goal is not a node of the graph.
    #[error("the {role} is node {node}, but {}", NodeRange(*.node_count))]
    UnknownNode {
        /// `origin` or `goal`.
        role: &'static str,
        /// The node given.
        node: usize,
        /// The number of nodes.
        node_count: usize,
    },
    /// A parameter is out of its range.
    #[error("{name} is {}, but it must be {requirement}", ShortNumber(*.value))]
    InvalidParameter {
        /// The parameter: `alpha`, `beta`, `gamma`, `samples`, ...
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must be, e.g. `finite and >= 0`.
        requirement: &'static str,
    },
    /// A weight function gave a negative or NaN weight, which Dijkstra cannot use.
    #[error(
        "arc {arc} ({from} -> {to}) has weight {}; Dijkstra needs weights >= 0",
        ShortNumber(*.weight)
    )]
    InvalidWeight {
        /// The arc's index.
        arc: usize,
        /// Its tail.
        from: usize,
        /// Its head.
        to: usize,
        /// The weight given.
        weight: f64,
    },
    /// A weight, or the total weight of a path, too large for an `f64`: it would be infinite,
    /// and the node it leads to would look unreachable. Reported only when it hides a node
    /// the search can reach (a graph's own costs are bounded by [`MAX_COST`], so a planner's
    /// parameter, such as a huge alpha, is what makes a weight overflow).
    #[error(
        "the weight of arc {arc} ({from} -> {to}), or of a path through it, is too large for \
         a 64-bit float (it overflows to infinity)"
    )]
    WeightOverflow {
        /// The arc's index.
        arc: usize,
        /// Its tail.
        from: usize,
        /// Its head.
        to: usize,
    },
    /// ARSP's weight `mean + alpha * variance` overflows with this alpha.
    #[error(
        "alpha {} is too large for this graph: the ARSP weight mean + alpha * variance of \
         arc {arc} ({from} -> {to}), or of a path through it, overflows to infinity",
        ShortNumber(*.alpha)
    )]
    AlphaTooLarge {
        /// The alpha given.
        alpha: f64,
        /// The arc's index.
        arc: usize,
        /// Its tail.
        from: usize,
        /// Its head.
        to: usize,
    },
    /// The alpha eq. 3.11 gives for this beta is infinite, or makes ARSP's weights overflow.
    #[error(
        "beta {} is too large for this origin and goal: eq. 3.11 gives alpha = beta / \
         (sigma_H + sigma_L) = {} / {} = {}, and ARSP's weight mean + alpha * variance \
         overflows to infinity",
        ShortNumber(*.beta),
        ShortNumber(*.beta),
        ShortNumber(*.sigma_sum),
        ShortNumber(*.alpha)
    )]
    BetaTooLarge {
        /// The beta given.
        beta: f64,
        /// `sigma_H + sigma_L`: the standard deviations of the nominal and the
        /// minimum-variance paths.
        sigma_sum: f64,
        /// The alpha of eq. 3.11 (possibly infinite).
        alpha: f64,
    },
    /// A node sequence has no arc between two consecutive nodes.
    #[error("step {step} of the path: there is no arc from node {from} to node {to}")]
    NoArc {
        /// 0-based index of the step.
        step: usize,
        /// The node the step leaves.
        from: usize,
        /// The node it should reach.
        to: usize,
    },
    /// An arc sequence does not chain from the origin.
    #[error("step {step} of the path: arc {arc} does not leave node {node}")]
    BrokenPath {
        /// 0-based index of the step.
        step: usize,
        /// The arc given.
        arc: usize,
        /// The node the step should leave.
        node: usize,
    },
    /// HiGHS refused the model or failed while solving it (not a time limit).
    #[error("HiGHS failed on the {model} model: {message}")]
    Solver {
        /// `RDSP` or `Bertsimas-Sim`.
        model: &'static str,
        /// What HiGHS or good_lp says.
        message: String,
    },
}

impl PlanError {
    /// Checks that `origin`, then `goal`, are nodes of a graph with `node_count` nodes.
    pub(crate) fn check_ends(
        origin: usize,
        goal: usize,
        node_count: usize,
    ) -> Result<(), PlanError> {
        PlanError::check_node("origin", origin, node_count)?;
        PlanError::check_node("goal", goal, node_count)
    }

    /// Checks that `node` is a node of a graph with `node_count` nodes.
    pub(crate) fn check_node(
        role: &'static str,
        node: usize,
        node_count: usize,
    ) -> Result<(), PlanError> {
        if node < node_count {
            Ok(())
        } else {
            Err(PlanError::UnknownNode {
                role,
                node,
                node_count,
            })
        }
    }

    /// Checks that a parameter is finite and not negative.
    pub(crate) fn check_non_negative(name: &'static str, value: f64) -> Result<(), PlanError> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(PlanError::InvalidParameter {
                name,
                value,
                requirement: "finite and >= 0",
            })
        }
    }
}
