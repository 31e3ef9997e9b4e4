//! Graphs whose arc costs are uncertain: each arc has an interval `[lower, upper]` and the
//! mean and standard deviation that go with it, validated once when the graph is built.

use serde::{Deserialize, Serialize};
use uavplan_geom::Point;

use crate::GraphError;

/// `sqrt(12)`: a uniform variable on `[l, u]` has standard deviation `(u - l) / sqrt(12)`.
const SQRT_12: f64 = 3.464_101_615_137_754_6;
/// `sqrt(3)`: the half-width of a uniform variable is `sqrt(3)` times its standard deviation.
pub(crate) const SQRT_3: f64 = 1.732_050_807_568_877_2;

/// The most nodes a graph may have: ten million.
///
/// Every search allocates a few labels per node (a distance, a step, the M and V of ARSP),
/// and the adjacency rows store node and arc indices as `u32`: ten million nodes is about a
/// gigabyte of planner state, far above any graph of the thesis (250 nodes) or a visibility
/// graph, and far below the `u32` limit. A graph file's `node_count` is checked against it
/// before anything is allocated, so a typo of a few zeros is refused, not an allocation of
/// terabytes.
pub const MAX_NODES: usize = 10_000_000;

/// How far below zero, relative to the mean, the lower bound of moments may round and still
/// be taken as zero: a few units in the last place of the mean.
const ROUNDING_BELOW_ZERO: f64 = 4.0 * f64::EPSILON;

/// The largest arc cost: every `lower`, `upper`, `mean` and `sigma`, given or derived, is at
/// most `1e10`.
///
/// The bound keeps every number the planners derive from the costs finite and within what
/// HiGHS takes for a number, whatever the path: a sigma is at most `1e10 / sqrt(12)`, a
/// variance at most `1e20 / 12`, and a sum of costs or of variances over a path that takes
/// every arc, even all `2^32` arcs the adjacency can index, at most `4.3e19` or `3.6e28`, so
/// no shortest-path label, `M` or `V` overflows. HiGHS reads `1e20` as infinity (the
/// `HiGHS error while building model` of an arc cost of `1e20`) and refuses a matrix entry
/// above `1e15`; the MILPs' coefficients are single costs (at most `1e10`) and their bounds
/// path lengths (below `4.3e19`). It is also ten times the longest arc of a mission
/// scenario, whose coordinates lie within `+-1e9` m (a diagonal of `2.9e9`), so every
/// visibility graph fits. Only a planner's own parameter (a huge alpha or beta) can still
/// make a weight overflow, and the planners then report it
/// ([`crate::PlanError::WeightOverflow`]) instead of a missing path.
pub const MAX_COST: f64 = 1e10;

/// How an arc's uncertain cost was given.
///
/// The other description is derived assuming the cost is uniform on its interval (SPEC
/// "Chapter 3"): from an interval, `mean = (lower + upper) / 2` and
/// `sigma = (upper - lower) / sqrt(12)`; from moments, the interval is
/// `mean -+ sqrt(3) sigma`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum ArcCost {
    /// Lower and upper cost.
    Interval {
        /// The lowest cost the arc can have.
        lower: f64,
        /// The highest cost the arc can have.
        upper: f64,
    },
    /// Mean and standard deviation of the cost.
    Moments {
        /// Expected cost.
        mean: f64,
        /// Standard deviation of the cost.
        sigma: f64,
    },
}

/// An arc as given to [`UncertainGraph::new`]: its end nodes and its cost.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArcInput {
    /// Tail node (for an undirected graph, either end).
    pub from: usize,
    /// Head node.
    pub to: usize,
    /// The uncertain cost.
    pub cost: ArcCost,
}

/// A validated arc: both descriptions of its cost, all finite, non-negative and consistent.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct UncertainArc {
    from: usize,
    to: usize,
    given: ArcCost,
    lower: f64,
    upper: f64,
    mean: f64,
    sigma: f64,
}

impl UncertainArc {
    /// Tail node (for an undirected graph, the end listed first).
    pub fn from(&self) -> usize {
        self.from
    }

    /// Head node.
    pub fn to(&self) -> usize {
        self.to
    }

    /// The cost as it was given.
    pub fn given(&self) -> ArcCost {
        self.given
    }

    /// Lower cost `c_l` (>= 0).
    pub fn lower(&self) -> f64 {
        self.lower
    }

    /// Upper cost `c_u` (>= lower).
    pub fn upper(&self) -> f64 {
        self.upper
    }

    /// Deviation `d = c_u - c_l` (Bertsimas-Sim, sec. 3.6.2).
    pub fn deviation(&self) -> f64 {
        self.upper - self.lower
    }

    /// Mean cost `c-bar` (>= 0).
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// Standard deviation `sigma` (>= 0).
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// Variance `sigma^2`.
    pub fn variance(&self) -> f64 {
        self.sigma * self.sigma
    }

    /// The end of this arc that is not `node` (for an arc leaving or entering `node`).
    pub fn other_end(&self, node: usize) -> usize {
        if self.from == node {
            self.to
        } else {
            self.from
        }
    }
}

/// One entry of an adjacency row: the neighbour, the arc, and the arc's mean and variance
/// copied in, so that Dijkstra on means (or on `mean + alpha variance`) reads its rows
/// sequentially instead of jumping into the arc list.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Neighbour {
    pub(crate) node: u32,
    pub(crate) arc: u32,
    pub(crate) mean: f64,
    pub(crate) variance: f64,
}

/// Outgoing or incoming arcs of every node, in compressed rows: node `i`'s entries are
/// `start[i]..start[i + 1]`, in arc-index order.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Adjacency {
    start: Vec<u32>,
    entries: Vec<Neighbour>,
}

impl Adjacency {
    /// Rows from `(node, neighbour, arc)` triples.
    fn build(
        node_count: usize,
        arcs: &[UncertainArc],
        triples: impl Iterator<Item = (usize, usize, usize)> + Clone,
    ) -> Self {
        let mut start = vec![0u32; node_count + 1];
        for (node, _, _) in triples.clone() {
            start[node + 1] += 1;
        }
        for i in 0..node_count {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut entries = vec![Neighbour::default(); start[node_count] as usize];
        for (node, neighbour, arc) in triples {
            entries[fill[node] as usize] = Neighbour {
                node: neighbour as u32,
                arc: arc as u32,
                mean: arcs[arc].mean,
                variance: arcs[arc].variance(),
            };
            fill[node] += 1;
        }
        Adjacency { start, entries }
    }

    /// The row of `node`.
    #[inline]
    pub(crate) fn of(&self, node: usize) -> &[Neighbour] {
        &self.entries[self.start[node] as usize..self.start[node + 1] as usize]
    }
}

/// A graph with uncertain arc costs (thesis sec. 3.2).
///
/// Nodes are `0..node_count()`, each with an optional position. Arcs keep the order they were
/// given in, and their index in that list is how every result names them. In an undirected
/// graph each arc is an edge that may be travelled both ways at the same uncertain cost (the
/// visibility graph is undirected: SPEC "Chapter 3"); parallel arcs are allowed.
///
/// Validation (in [`UncertainGraph::new`]): at most [`MAX_NODES`] nodes; end nodes exist and
/// differ; every number is finite and at most [`MAX_COST`]; `0 <= lower <= upper` for
/// intervals; `mean >= 0`, `sigma >= 0` and `mean - sqrt(3) sigma >= 0` for moments (costs
/// are times or lengths: a uniform cost that could go negative would also break Dijkstra on
/// lower costs), and the derived upper end at most [`MAX_COST`] too.
#[derive(Clone, Debug, PartialEq)]
pub struct UncertainGraph {
    positions: Vec<Option<Point>>,
    directed: bool,
    arcs: Vec<UncertainArc>,
    outgoing: Adjacency,
    incoming: Adjacency,
}

impl UncertainGraph {
    /// A graph over `nodes` (one optional position each) with the given arcs.
    ///
    /// Errors name the first arc (or node) at fault.
    pub fn new(
        nodes: Vec<Option<Point>>,
        directed: bool,
        arcs: Vec<ArcInput>,
    ) -> Result<UncertainGraph, GraphError> {
        if nodes.len() > MAX_NODES {
            return Err(GraphError::TooManyNodes {
                field: "nodes",
                node_count: nodes.len(),
            });
        }
        for (node, p) in nodes.iter().enumerate() {
            if let Some(p) = p
                && !(p.x.is_finite() && p.y.is_finite())
            {
                return Err(GraphError::NonFinitePosition {
                    node,
                    x: p.x,
                    y: p.y,
                });
            }
        }
        let node_count = nodes.len();
        let arcs = arcs
            .iter()
            .enumerate()
            .map(|(index, input)| validate_arc(index, input, node_count))
            .collect::<Result<Vec<_>, _>>()?;
        let forward = arcs
            .iter()
            .enumerate()
            .map(|(a, arc)| (arc.from, arc.to, a));
        let backward = arcs
            .iter()
            .enumerate()
            .map(|(a, arc)| (arc.to, arc.from, a));
        let (outgoing, incoming) = if directed {
            (
                Adjacency::build(node_count, &arcs, forward),
                Adjacency::build(node_count, &arcs, backward),
            )
        } else {
            let both = arcs
                .iter()
                .enumerate()
                .flat_map(|(a, arc)| [(arc.from, arc.to, a), (arc.to, arc.from, a)]);
            let both = Adjacency::build(node_count, &arcs, both);
            (both.clone(), both)
        };
        Ok(UncertainGraph {
            positions: nodes,
            directed,
            arcs,
            outgoing,
            incoming,
        })
    }

    /// A graph without positions whose arcs are `(from, to, lower, upper)` intervals.
    pub fn from_intervals(
        node_count: usize,
        directed: bool,
        arcs: &[(usize, usize, f64, f64)],
    ) -> Result<UncertainGraph, GraphError> {
        UncertainGraph::without_positions(node_count, directed, arcs, |lower, upper| {
            ArcCost::Interval { lower, upper }
        })
    }

    /// A graph without positions whose arcs are `(from, to, mean, sigma)` moments.
    pub fn from_moments(
        node_count: usize,
        directed: bool,
        arcs: &[(usize, usize, f64, f64)],
    ) -> Result<UncertainGraph, GraphError> {
        UncertainGraph::without_positions(node_count, directed, arcs, |mean, sigma| {
            ArcCost::Moments { mean, sigma }
        })
    }

    /// A graph without positions whose arcs are `(from, to, a, b)`, costed `cost(a, b)`.
    fn without_positions(
        node_count: usize,
        directed: bool,
        arcs: &[(usize, usize, f64, f64)],
        cost: impl Fn(f64, f64) -> ArcCost,
    ) -> Result<UncertainGraph, GraphError> {
        let arcs = arcs
            .iter()
            .map(|&(from, to, a, b)| ArcInput {
                from,
                to,
                cost: cost(a, b),
            })
            .collect();
        UncertainGraph::new(vec![None; node_count], directed, arcs)
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of arcs as given (an undirected arc counts once).
    pub fn arc_count(&self) -> usize {
        self.arcs.len()
    }

    /// Number of directed arcs the planners see (twice [`Self::arc_count`] if undirected).
    pub fn directed_arc_count(&self) -> usize {
        if self.directed {
            self.arcs.len()
        } else {
            2 * self.arcs.len()
        }
    }

    /// Whether arcs may be travelled only from `from` to `to`.
    pub fn is_directed(&self) -> bool {
        self.directed
    }

    /// The position of `node`, if it has one (None also for a node out of range).
    pub fn position(&self, node: usize) -> Option<Point> {
        self.positions.get(node).copied().flatten()
    }

    /// Every node's optional position.
    pub fn positions(&self) -> &[Option<Point>] {
        &self.positions
    }

    /// The arcs, in the order given.
    pub fn arcs(&self) -> &[UncertainArc] {
        &self.arcs
    }

    /// Arc `index` (panics when out of range, like slice indexing).
    pub fn arc(&self, index: usize) -> &UncertainArc {
        &self.arcs[index]
    }

    /// The arcs that can be travelled out of `node`, as `(neighbour, arc index)`, in arc order
    /// (panics when `node` is not a node of the graph).
    pub fn outgoing(&self, node: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.outgoing
            .of(node)
            .iter()
            .map(|e| (e.node as usize, e.arc as usize))
    }

    /// The arcs that can be travelled into `node`, as `(neighbour, arc index)`, in arc order
    /// (panics when `node` is not a node of the graph).
    pub fn incoming(&self, node: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.incoming
            .of(node)
            .iter()
            .map(|e| (e.node as usize, e.arc as usize))
    }

    /// Whether arc `arc` can be travelled from `from` to `to`.
    pub fn arc_joins(&self, arc: usize, from: usize, to: usize) -> bool {
        self.arcs.get(arc).is_some_and(|a| {
            (a.from == from && a.to == to) || (!self.directed && a.from == to && a.to == from)
        })
    }

    pub(crate) fn outgoing_adjacency(&self) -> &Adjacency {
        &self.outgoing
    }

    pub(crate) fn incoming_adjacency(&self) -> &Adjacency {
        &self.incoming
    }

    /// Nodes that can be reached from `origin` (along arcs) and can reach `goal`: the only
    /// nodes an origin-goal path can visit.
    pub(crate) fn useful_nodes(&self, origin: usize, goal: usize) -> Vec<bool> {
        let forward = reach(&self.outgoing, self.node_count(), origin);
        let backward = reach(&self.incoming, self.node_count(), goal);
        forward
            .iter()
            .zip(&backward)
            .map(|(a, b)| *a && *b)
            .collect()
    }

    /// Whether some path leads from `origin` to `goal`.
    pub(crate) fn connects(&self, origin: usize, goal: usize) -> bool {
        reach(&self.outgoing, self.node_count(), origin)[goal]
    }

    /// Whether `target` can be reached from `start` through `adjacency` (one of this graph's
    /// two).
    pub(crate) fn reaches(&self, adjacency: &Adjacency, start: usize, target: usize) -> bool {
        reach(adjacency, self.node_count(), start)[target]
    }
}

/// Nodes reachable from `start` through `adjacency` (breadth-first).
fn reach(adjacency: &Adjacency, node_count: usize, start: usize) -> Vec<bool> {
    let mut seen = vec![false; node_count];
    seen[start] = true;
    let mut queue = vec![start];
    while let Some(node) = queue.pop() {
        for entry in adjacency.of(node) {
            let next = entry.node as usize;
            if !seen[next] {
                seen[next] = true;
                queue.push(next);
            }
        }
    }
    seen
}

/// Checks one input arc and derives the other description of its cost.
fn validate_arc(
    arc: usize,
    input: &ArcInput,
    node_count: usize,
) -> Result<UncertainArc, GraphError> {
    let (from, to) = (input.from, input.to);
    for node in [from, to] {
        if node >= node_count {
            return Err(GraphError::UnknownNode {
                arc,
                node,
                node_count,
            });
        }
    }
    if from == to {
        return Err(GraphError::SelfLoop { arc, node: from });
    }
    // Finite and at most MAX_COST (which also keeps the variance finite).
    let finite = |quantity: &'static str, value: f64| {
        if !value.is_finite() {
            Err(GraphError::NonFinite {
                arc,
                from,
                to,
                quantity,
                value,
            })
        } else if value > MAX_COST {
            Err(GraphError::CostTooLarge {
                arc,
                from,
                to,
                quantity,
                value,
            })
        } else {
            Ok(())
        }
    };
    let non_negative = |quantity: &'static str, value: f64| {
        if value >= 0.0 {
            Ok(())
        } else {
            Err(GraphError::Negative {
                arc,
                from,
                to,
                quantity,
                value,
            })
        }
    };
    let (lower, upper, mean, sigma) = match input.cost {
        ArcCost::Interval { lower, upper } => {
            finite("lower", lower)?;
            finite("upper", upper)?;
            non_negative("lower", lower)?;
            if lower > upper {
                return Err(GraphError::LowerAboveUpper {
                    arc,
                    from,
                    to,
                    lower,
                    upper,
                });
            }
            // Written so that no intermediate sum can overflow.
            let mean = lower + 0.5 * (upper - lower);
            let sigma = (upper - lower) / SQRT_12;
            (lower, upper, mean, sigma)
        }
        ArcCost::Moments { mean, sigma } => {
            finite("mean", mean)?;
            finite("sigma", sigma)?;
            non_negative("mean", mean)?;
            non_negative("sigma", sigma)?;
            let half_width = SQRT_3 * sigma;
            let (mut lower, upper) = (mean - half_width, mean + half_width);
            finite("upper (mean + sqrt(3) sigma)", upper)?;
            // sigma = mean / sqrt(3), the widest interval, gives a lower bound of zero but for
            // rounding (`-1.8e-15` for a mean of 12.38): that much below zero is zero.
            if lower < 0.0 && lower >= -ROUNDING_BELOW_ZERO * mean {
                lower = 0.0;
            }
            if lower < 0.0 {
                return Err(GraphError::UniformBelowZero {
                    arc,
                    from,
                    to,
                    mean,
                    sigma,
                    lower,
                    upper,
                });
            }
            (lower, upper, mean, sigma)
        }
    };
    Ok(UncertainArc {
        from,
        to,
        given: input.cost,
        lower,
        upper,
        mean,
        sigma,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Builds a 3-node undirected graph with one arc and checks the outcome.
    fn check(cost: ArcCost, expect: Result<(f64, f64, f64, f64), &str>) {
        let graph = UncertainGraph::new(
            vec![None; 3],
            false,
            vec![ArcInput {
                from: 0,
                to: 2,
                cost,
            }],
        );
        match (graph, expect) {
            (Ok(g), Ok((lower, upper, mean, sigma))) => {
                let a = g.arc(0);
                assert!((a.lower() - lower).abs() < 1e-12, "lower {}", a.lower());
                assert!((a.upper() - upper).abs() < 1e-12, "upper {}", a.upper());
                assert!((a.mean() - mean).abs() < 1e-12, "mean {}", a.mean());
                assert!((a.sigma() - sigma).abs() < 1e-12, "sigma {}", a.sigma());
                assert_eq!(a.given(), cost);
            }
            (Err(e), Err(message)) => assert_eq!(e.to_string(), message),
            (got, want) => panic!("got {got:?}, want {want:?}"),
        }
    }

    #[test]
    fn interval_gives_uniform_moments() {
        check(
            ArcCost::Interval {
                lower: 1.0,
                upper: 4.0,
            },
            Ok((1.0, 4.0, 2.5, 3.0 / 12f64.sqrt())),
        );
        check(
            ArcCost::Interval {
                lower: 2.0,
                upper: 2.0,
            },
            Ok((2.0, 2.0, 2.0, 0.0)),
        );
    }

    #[test]
    fn moments_give_uniform_interval() {
        let h = 3f64.sqrt() * 0.5;
        check(
            ArcCost::Moments {
                mean: 2.0,
                sigma: 0.5,
            },
            Ok((2.0 - h, 2.0 + h, 2.0, 0.5)),
        );
    }

    #[test]
    fn bad_numbers_name_the_arc() {
        check(
            ArcCost::Interval {
                lower: 3.0,
                upper: 1.0,
            },
            Err("arc 0 (0 -> 2): lower 3 is above upper 1"),
        );
        check(
            ArcCost::Interval {
                lower: f64::NAN,
                upper: 1.0,
            },
            Err("arc 0 (0 -> 2): lower is NaN, not a finite number"),
        );
        check(
            ArcCost::Interval {
                lower: -1.0,
                upper: 1.0,
            },
            Err("arc 0 (0 -> 2): lower is -1, but it must not be negative"),
        );
        check(
            ArcCost::Moments {
                mean: 1.0,
                sigma: -0.1,
            },
            Err("arc 0 (0 -> 2): sigma is -0.1, but it must not be negative"),
        );
        check(
            ArcCost::Moments {
                mean: -1.0,
                sigma: 0.0,
            },
            Err("arc 0 (0 -> 2): mean is -1, but it must not be negative"),
        );
        check(
            ArcCost::Moments {
                mean: 1.0,
                sigma: f64::INFINITY,
            },
            Err("arc 0 (0 -> 2): sigma is inf, not a finite number"),
        );
        // The widest interval, sigma = mean / sqrt(3), starts at zero (or rounds just above
        // it) whatever the rounding; the means of the first six rounded below zero.
        for mean in [12.38, 22.38, 33.7, 55.55, 70.07, 89.9, 1e-300, 1e9] {
            let sigma = mean / 3f64.sqrt();
            let graph = UncertainGraph::from_moments(2, true, &[(0, 1, mean, sigma)])
                .unwrap_or_else(|e| panic!("mean {mean}: {e}"));
            let lower = graph.arc(0).lower();
            assert!(
                (0.0..=ROUNDING_BELOW_ZERO * mean).contains(&lower),
                "mean {mean}: {lower}"
            );
        }
        let e = UncertainGraph::from_moments(2, true, &[(0, 1, 1.0, 1.0)]).unwrap_err();
        assert!(
            matches!(e, GraphError::UniformBelowZero { arc: 0, .. }),
            "{e}"
        );
    }

    /// `lower: 1e155` passed and its variance overflowed, so the goal "could not be reached";
    /// `lower: 1e200` gave a NaN weight at alpha 0, `mean: 1e300` the same, and `lower: 1e20`
    /// made HiGHS fail: every cost above MAX_COST is refused, naming the number.
    #[test]
    fn costs_above_the_bound_are_refused() {
        let interval = |lower, upper| ArcCost::Interval { lower, upper };
        let moments = |mean, sigma| ArcCost::Moments { mean, sigma };
        for (cost, message) in [
            (
                interval(1e155, 2e155),
                "arc 0 (0 -> 2): lower is 1e155, but arc costs must be at most 1e10",
            ),
            (
                interval(1e200, 1e201),
                "arc 0 (0 -> 2): lower is 1e200, but arc costs must be at most 1e10",
            ),
            (
                interval(1.0, 1e20),
                "arc 0 (0 -> 2): upper is 1e20, but arc costs must be at most 1e10",
            ),
            (
                moments(1e300, 1e299),
                "arc 0 (0 -> 2): mean is 1e300, but arc costs must be at most 1e10",
            ),
            (
                moments(1.0, 1e11),
                "arc 0 (0 -> 2): sigma is 100000000000, but arc costs must be at most 1e10",
            ),
            (
                moments(9e9, 1e9),
                "arc 0 (0 -> 2): upper (mean + sqrt(3) sigma) is 10732050807.568878, but arc \
                 costs must be at most 1e10",
            ),
        ] {
            check(cost, Err(message));
        }
        // The bound itself is a cost.
        check(
            interval(MAX_COST, MAX_COST),
            Ok((MAX_COST, MAX_COST, MAX_COST, 0.0)),
        );
        let h = MAX_COST / 2.0;
        check(moments(h, h / SQRT_3), Ok((0.0, MAX_COST, h, h / SQRT_3)));
    }

    #[test]
    fn bad_end_nodes_name_the_arc() {
        let e = UncertainGraph::from_intervals(2, true, &[(0, 1, 1.0, 2.0), (1, 5, 1.0, 2.0)])
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "arc 1 names node 5, but the graph's nodes are 0 to 1"
        );
        let e = UncertainGraph::from_intervals(1, true, &[(0, 1, 1.0, 2.0)]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "arc 0 names node 1, but the graph's only node is 0"
        );
        let e = UncertainGraph::from_intervals(0, true, &[(0, 1, 1.0, 2.0)]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "arc 0 names node 0, but the graph has no nodes"
        );
        let e = UncertainGraph::from_intervals(2, true, &[(1, 1, 1.0, 2.0)]).unwrap_err();
        assert_eq!(e.to_string(), "arc 0 (1 -> 1) is a self-loop");
        let e =
            UncertainGraph::new(vec![Some(Point::new(f64::NAN, 0.0))], true, vec![]).unwrap_err();
        assert_eq!(e.to_string(), "node 0 has a non-finite position (NaN, 0)");
    }

    #[test]
    fn undirected_arcs_go_both_ways() {
        let g = UncertainGraph::from_intervals(3, false, &[(0, 1, 1.0, 2.0), (1, 2, 1.0, 2.0)])
            .unwrap();
        assert_eq!(g.directed_arc_count(), 4);
        assert_eq!(g.outgoing(1).collect::<Vec<_>>(), vec![(0, 0), (2, 1)]);
        assert_eq!(g.incoming(1).collect::<Vec<_>>(), vec![(0, 0), (2, 1)]);
        assert!(g.arc_joins(0, 1, 0));
        assert!(g.connects(2, 0));
    }

    #[test]
    fn directed_arcs_go_one_way() {
        let g =
            UncertainGraph::from_intervals(3, true, &[(0, 1, 1.0, 2.0), (1, 2, 1.0, 2.0)]).unwrap();
        assert_eq!(g.directed_arc_count(), 2);
        assert_eq!(g.outgoing(1).collect::<Vec<_>>(), vec![(2, 1)]);
        assert_eq!(g.incoming(1).collect::<Vec<_>>(), vec![(0, 0)]);
        assert!(!g.arc_joins(0, 1, 0));
        assert!(g.connects(0, 2));
        assert!(!g.connects(2, 0));
        assert_eq!(g.useful_nodes(0, 1), vec![true, true, false]);
    }
}
