//! ARSP, the Approximate Robust Shortest Path (thesis sec. 3.5): Dijkstra on
//! `c-bar + alpha sigma^2`, run from the goal, carrying each node's path mean and variance.

use serde::Serialize;

use crate::dijkstra::{Direction, Step, Stop, search};
use crate::{Path, PlanError, ShortestPathTree, UncertainGraph};

/// ARSP's labels for every node: its successor towards the goal, `D`, `M` and `V`.
#[derive(Clone, Debug, PartialEq)]
pub struct ArspTree {
    alpha: f64,
    tree: ShortestPathTree,
    mean: Vec<f64>,
    variance: Vec<f64>,
}

/// One ARSP answer: the path from an origin and its labels.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ArspRoute {
    /// The path, origin first.
    pub path: Path,
    /// The alpha it was planned with.
    pub alpha: f64,
    /// `D`: the path's `sum (c-bar + alpha sigma^2)`, the minimum over all paths.
    pub objective: f64,
    /// `M`: the path's mean cost.
    pub mean: f64,
    /// `V`: the path's cost variance (arcs independent).
    pub variance: f64,
}

impl ArspTree {
    /// The weight on variance the tree was built with.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// The goal (root of the tree).
    pub fn goal(&self) -> usize {
        self.tree.goal()
    }

    /// The plain tree: `D` labels and successors.
    pub fn tree(&self) -> &ShortestPathTree {
        &self.tree
    }

    /// `D_j`: the least `sum (c-bar + alpha sigma^2)` from `node` to the goal; None where the
    /// goal cannot be reached.
    pub fn objective(&self, node: usize) -> Option<f64> {
        self.tree.distance(node)
    }

    /// `M_j`: mean cost of the tree path from `node`; None where the goal cannot be reached.
    pub fn mean(&self, node: usize) -> Option<f64> {
        self.objective(node).map(|_| self.mean[node])
    }

    /// `V_j`: cost variance of the tree path from `node`; None where the goal cannot be
    /// reached.
    pub fn variance(&self, node: usize) -> Option<f64> {
        self.objective(node).map(|_| self.variance[node])
    }

    /// The successor of `node` towards the goal, and the arc to it.
    pub fn successor(&self, node: usize) -> Option<Step> {
        self.tree.successor(node)
    }

    /// The ARSP path from `origin` to the goal; None when there is none.
    pub fn path_from(&self, origin: usize) -> Option<Path> {
        self.tree.path_from(origin)
    }

    /// The ARSP path from `origin` with its `D`, `M` and `V`; None when there is none.
    pub fn route_from(&self, origin: usize) -> Option<ArspRoute> {
        let path = self.path_from(origin)?;
        Some(ArspRoute {
            path,
            alpha: self.alpha,
            objective: self.objective(origin)?,
            mean: self.mean[origin],
            variance: self.variance[origin],
        })
    }
}

/// ARSP towards `goal` with weight `alpha` on variance (thesis sec. 3.5, with the label update
/// of SPEC "Chapter 3": `D_j = min(D_j, D_i + c-bar_ij + alpha sigma_ij^2)`, and on an update
/// `M_j = M_i + c-bar_ij`, `V_j = V_i + sigma_ij^2`). `alpha = 0` is the nominal path.
///
/// `M` and `V` are exact for the returned paths: they are summed along the tree path.
///
/// Errors: `goal` is not a node; `alpha` is negative or not finite; `alpha` so large that
/// the weight of a node's best path overflows ([`PlanError::AlphaTooLarge`]: with it the node
/// would look unreachable).
pub fn arsp(graph: &UncertainGraph, goal: usize, alpha: f64) -> Result<ArspTree, PlanError> {
    arsp_search(graph, goal, alpha, Stop::NEVER)
}

/// [`arsp()`] with a stop: with `Stop::at(origin)`, the labels of the origin and of its tree
/// path are final (they are settled before it), which is all a route needs.
fn arsp_search(
    graph: &UncertainGraph,
    goal: usize,
    alpha: f64,
    stop: Stop,
) -> Result<ArspTree, PlanError> {
    PlanError::check_node("goal", goal, graph.node_count())?;
    PlanError::check_non_negative("alpha", alpha)?;
    let n = graph.node_count();
    let arcs = graph.arcs();
    let mut mean = vec![0.0; n];
    let mut variance = vec![0.0; n];
    let tree = search(
        graph,
        goal,
        Direction::TowardsRoot,
        stop,
        |e| e.mean + alpha * e.variance,
        |j, step| {
            // Step 6b's update, written once, from j's final successor i (settled before
            // j, so M_i and V_i are final): the same numbers as updating on every
            // improvement, at a cost per node instead of per improving arc.
            if let Some((i, a)) = step {
                let arc = &arcs[a];
                mean[j] = mean[i] + arc.mean();
                variance[j] = variance[i] + arc.variance();
            }
        },
    )
    .map_err(|error| match error {
        // The graph's costs are bounded (MAX_COST), so alpha is what overflowed.
        PlanError::WeightOverflow { arc, from, to } => PlanError::AlphaTooLarge {
            alpha,
            arc,
            from,
            to,
        },
        error => error,
    })?;
    Ok(ArspTree {
        alpha,
        tree,
        mean,
        variance,
    })
}

/// The ARSP path from `origin` to `goal` with its labels; None when there is none. The search
/// stops once the origin is settled.
///
/// Errors: those of [`arsp()`], [`PlanError::AlphaTooLarge`] only when the origin's best path
/// is what overflows.
pub fn arsp_route(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    alpha: f64,
) -> Result<Option<ArspRoute>, PlanError> {
    PlanError::check_node("origin", origin, graph.node_count())?;
    Ok(arsp_search(graph, goal, alpha, Stop::at(origin))?.route_from(origin))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path_stats;

    /// Two parallel routes 0 -> 2: a short risky one via 1 and a longer safe one via 3.
    fn two_routes() -> UncertainGraph {
        UncertainGraph::from_moments(
            4,
            false,
            &[
                (0, 1, 1.0, 0.5),
                (1, 2, 1.0, 0.5),
                (0, 3, 1.2, 0.1),
                (3, 2, 1.2, 0.1),
            ],
        )
        .unwrap()
    }

    fn check(alpha: f64, nodes: &[usize], objective: f64) {
        let g = two_routes();
        let route = arsp_route(&g, 0, 2, alpha).unwrap().unwrap();
        assert_eq!(route.path.nodes(), nodes, "alpha {alpha}");
        assert!(
            (route.objective - objective).abs() < 1e-12,
            "D {}",
            route.objective
        );
        let stats = path_stats(&g, &route.path);
        assert_eq!(stats.mean, route.mean);
        assert_eq!(stats.variance, route.variance);
    }

    #[test]
    fn alpha_trades_mean_for_variance() {
        check(0.0, &[0, 1, 2], 2.0);
        // Via 1: 2 + 0.5 alpha; via 3: 2.4 + 0.02 alpha; they cross at alpha = 0.8333.
        check(0.5, &[0, 1, 2], 2.25);
        check(1.0, &[0, 3, 2], 2.42);
        check(100.0, &[0, 3, 2], 4.4);
    }

    #[test]
    fn every_node_gets_labels() {
        let g = two_routes();
        let tree = arsp(&g, 2, 1.0).unwrap();
        assert_eq!(tree.objective(2), Some(0.0));
        assert_eq!(tree.successor(2), None);
        assert_eq!(tree.successor(1).map(|s| s.node), Some(2));
        assert_eq!(tree.mean(3), Some(1.2));
        assert!((tree.variance(0).unwrap() - 0.02).abs() < 1e-15);
    }

    /// `alpha 1e308` made `mean + alpha * variance` infinite, and ARSP said the goal could not
    /// be reached: now it says alpha is too large, and only when the overflow hides a node.
    #[test]
    fn an_alpha_that_overflows_is_named() {
        // 0 -> 1 with variance 4, 2 -> 1 with variance 0.01.
        let g =
            UncertainGraph::from_moments(3, true, &[(0, 1, 10.0, 2.0), (2, 1, 10.0, 0.1)]).unwrap();
        let e = arsp_route(&g, 0, 1, 1e308).unwrap_err();
        assert_eq!(
            e.to_string(),
            "alpha 1e308 is too large for this graph: the ARSP weight mean + alpha * variance \
             of arc 0 (0 -> 1), or of a path through it, overflows to infinity"
        );
        assert!(matches!(
            arsp(&g, 1, 1e308),
            Err(PlanError::AlphaTooLarge { arc: 0, .. })
        ));
        // From node 2 the weight is 1e306: the route stands.
        let route = arsp_route(&g, 2, 1, 1e308).unwrap().unwrap();
        assert_eq!(route.path.nodes(), &[2, 1]);
        assert!(route.objective.is_finite());
    }

    #[test]
    fn bad_alpha_and_unreachable_goal() {
        let g = two_routes();
        let e = arsp(&g, 2, -1.0).unwrap_err();
        assert_eq!(e.to_string(), "alpha is -1, but it must be finite and >= 0");
        let e = arsp(&g, 2, f64::NAN).unwrap_err();
        assert!(matches!(
            e,
            PlanError::InvalidParameter { name: "alpha", .. }
        ));
        let directed = UncertainGraph::from_moments(2, true, &[(0, 1, 1.0, 0.1)]).unwrap();
        assert_eq!(arsp_route(&directed, 1, 0, 1.0).unwrap(), None);
        assert_eq!(arsp(&directed, 0, 1.0).unwrap().mean(1), None);
    }
}
