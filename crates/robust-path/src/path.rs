//! Paths as arc sequences, their mean and variance under independent arcs, and the
//! performance index `c-bar + beta sigma` (thesis sec. 3.3).

use serde::Serialize;

use crate::{PlanError, UncertainGraph};

/// A walk through a graph: the nodes visited and, between each two, the arc used.
///
/// Parallel arcs make a node sequence ambiguous, so the arcs are part of the path:
/// `arcs()[k]` (an index into [`UncertainGraph::arcs`]) joins `nodes()[k]` to
/// `nodes()[k + 1]`. A path from a node to itself has one node and no arcs.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Path {
    nodes: Vec<usize>,
    arcs: Vec<usize>,
}

impl Path {
    /// Builds a path from parts the caller has already checked.
    pub(crate) fn from_parts(nodes: Vec<usize>, arcs: Vec<usize>) -> Path {
        debug_assert_eq!(nodes.len(), arcs.len() + 1);
        Path { nodes, arcs }
    }

    /// The path that leaves `origin` along `arcs` in order; each arc must leave the node the
    /// previous one reached.
    pub fn from_arcs(
        graph: &UncertainGraph,
        origin: usize,
        arcs: Vec<usize>,
    ) -> Result<Path, PlanError> {
        PlanError::check_node("origin", origin, graph.node_count())?;
        let mut nodes = Vec::with_capacity(arcs.len() + 1);
        nodes.push(origin);
        let mut at = origin;
        for (step, &arc) in arcs.iter().enumerate() {
            let next = graph.arcs().get(arc).map(|a| a.other_end(at));
            match next {
                Some(next) if graph.arc_joins(arc, at, next) => {
                    nodes.push(next);
                    at = next;
                }
                _ => {
                    return Err(PlanError::BrokenPath {
                        step,
                        arc,
                        node: at,
                    });
                }
            }
        }
        Ok(Path { nodes, arcs })
    }

    /// The path through `nodes` in order, taking between each two the arc of smallest mean
    /// (the lowest index among equals). Errors: no nodes, a node the graph does not have
    /// ([`PlanError::UnknownNode`]), or two consecutive nodes with no arc between them.
    pub fn from_nodes(graph: &UncertainGraph, nodes: Vec<usize>) -> Result<Path, PlanError> {
        let Some(&first) = nodes.first() else {
            return Err(PlanError::InvalidParameter {
                name: "path length",
                value: 0.0,
                requirement: "at least one node",
            });
        };
        PlanError::check_node("origin", first, graph.node_count())?;
        for &node in &nodes[1..] {
            PlanError::check_node("path node", node, graph.node_count())?;
        }
        let mut arcs = Vec::with_capacity(nodes.len().saturating_sub(1));
        for (step, pair) in nodes.windows(2).enumerate() {
            let (from, to) = (pair[0], pair[1]);
            let best = graph
                .outgoing(from)
                .filter(|&(n, _)| n == to)
                .map(|(_, a)| a)
                .min_by(|&a, &b| graph.arc(a).mean().total_cmp(&graph.arc(b).mean()));
            match best {
                Some(arc) => arcs.push(arc),
                None => return Err(PlanError::NoArc { step, from, to }),
            }
        }
        Ok(Path { nodes, arcs })
    }

    /// The nodes visited, origin first.
    pub fn nodes(&self) -> &[usize] {
        &self.nodes
    }

    /// The arcs used, as indices into [`UncertainGraph::arcs`].
    pub fn arcs(&self) -> &[usize] {
        &self.arcs
    }

    /// First node.
    pub fn origin(&self) -> usize {
        self.nodes[0]
    }

    /// Last node.
    pub fn goal(&self) -> usize {
        self.nodes[self.nodes.len() - 1]
    }

    /// Number of arcs.
    pub fn len(&self) -> usize {
        self.arcs.len()
    }

    /// Whether the path has no arc (origin == goal).
    pub fn is_empty(&self) -> bool {
        self.arcs.is_empty()
    }
}

/// Mean and variance of a path's cost, arcs independent (thesis sec. 3.5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PathStats {
    /// `M`: the sum of the arcs' means.
    pub mean: f64,
    /// `V`: the sum of the arcs' variances.
    pub variance: f64,
}

impl PathStats {
    /// Standard deviation `sqrt(V)`.
    pub fn sigma(&self) -> f64 {
        self.variance.sqrt()
    }
}

/// Mean and variance of the cost of `path` (arcs independent).
///
/// The sums run from the goal back to the origin, the order in which ARSP accumulates its
/// `M` and `V` labels, so for a path ARSP returns the two agree to the last bit.
///
/// # Panics
/// If `path` names an arc `graph` does not have (a path of another graph).
pub fn path_stats(graph: &UncertainGraph, path: &Path) -> PathStats {
    let mut stats = PathStats {
        mean: 0.0,
        variance: 0.0,
    };
    for &arc in path.arcs().iter().rev() {
        let arc = graph.arc(arc);
        stats.mean += arc.mean();
        stats.variance += arc.variance();
    }
    stats
}

/// The performance index `M + beta sqrt(V)` of `path` (thesis sec. 3.3): for large paths,
/// by the central limit theorem, the cost falls below it with probability about `Phi(beta)`.
///
/// # Panics
/// If `path` names an arc `graph` does not have.
pub fn performance_index(graph: &UncertainGraph, path: &Path, beta: f64) -> f64 {
    let stats = path_stats(graph, path);
    stats.mean + beta * stats.sigma()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn graph() -> UncertainGraph {
        // 0 -> 1 twice (different means), 1 -> 2 once; undirected.
        UncertainGraph::from_moments(
            3,
            false,
            &[(0, 1, 2.0, 0.5), (0, 1, 1.0, 0.1), (2, 1, 3.0, 0.2)],
        )
        .unwrap()
    }

    fn check(nodes: Vec<usize>, expect: Result<(&[usize], f64, f64), &str>) {
        let g = graph();
        match (Path::from_nodes(&g, nodes), expect) {
            (Ok(path), Ok((arcs, mean, variance))) => {
                assert_eq!(path.arcs(), arcs);
                let stats = path_stats(&g, &path);
                assert!((stats.mean - mean).abs() < 1e-12);
                assert!((stats.variance - variance).abs() < 1e-12);
                let again = Path::from_arcs(&g, path.origin(), path.arcs().to_vec()).unwrap();
                assert_eq!(again, path);
            }
            (Err(e), Err(message)) => assert_eq!(e.to_string(), message),
            (got, want) => panic!("got {got:?}, want {want:?}"),
        }
    }

    #[test]
    fn from_nodes_takes_the_cheapest_parallel_arc() {
        check(vec![0, 1, 2], Ok((&[1, 2], 4.0, 0.01 + 0.04)));
        check(vec![2, 1, 0], Ok((&[2, 1], 4.0, 0.05)));
        check(vec![1], Ok((&[], 0.0, 0.0)));
        check(
            vec![0, 2],
            Err("step 0 of the path: there is no arc from node 0 to node 2"),
        );
        check(
            vec![7],
            Err("the origin is node 7, but the graph's nodes are 0 to 2"),
        );
        check(
            vec![0, 9],
            Err("the path node is node 9, but the graph's nodes are 0 to 2"),
        );
    }

    #[test]
    fn from_arcs_checks_the_chain() {
        let g = graph();
        let e = Path::from_arcs(&g, 0, vec![0, 0]).unwrap();
        assert_eq!(e.nodes(), &[0, 1, 0]);
        let e = Path::from_arcs(&g, 2, vec![0]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "step 0 of the path: arc 0 does not leave node 2"
        );
        let e = Path::from_arcs(&g, 0, vec![9]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "step 0 of the path: arc 9 does not leave node 0"
        );
    }

    #[test]
    fn performance_index_adds_beta_sigmas() {
        let g = graph();
        let path = Path::from_nodes(&g, vec![0, 1, 2]).unwrap();
        let index = performance_index(&g, &path, 2.0);
        assert!((index - (4.0 + 2.0 * 0.05f64.sqrt())).abs() < 1e-12);
    }
}
