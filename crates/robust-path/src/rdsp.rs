//! RDSP, the robust deviation (minimax regret) shortest path (thesis sec. 3.6.1, eq. 3.12),
//! as a MILP on HiGHS, and the exact regret of a given path.
//!
//! For interval costs the regret of a path `P` is largest in the scenario that puts the arcs
//! of `P` at their upper cost and every other arc at its lower cost (Karasan et al., the
//! thesis's ref. \[11\]), so
//! `regret(P) = c_u(P) - (shortest path length in that scenario)`.
//!
//! Eq. 3.12 over directed arcs `(i, j)`, `y` the path and `x_i` the shortest distance from
//! the origin in the scenario `y` defines:
//!
//! ```text
//! min  sum c_u,ij y_ij - x_goal
//! s.t. flow conservation of y from origin to goal,
//!      x_j <= x_i + c_l,ij + (c_u,ij - c_l,ij) y_ij     for every arc (i, j),
//!      x_origin = 0, x >= 0, y binary.
//! ```
//!
//! An undirected arc is one uncertain cost travelled both ways, so both of its directions
//! are in the model and both read the same scenario value: the distance rows of `(i, j)` and
//! `(j, i)` use `y_ij + y_ji`, and `y_ij + y_ji <= 1`. This is exactly the scenario rule
//! above with "the arcs of `P`" meaning its edges. Only nodes that the origin reaches and
//! that reach the goal enter the model, and `x_i` is bounded by the origin's distance to `i`
//! at upper costs (true in every scenario), which keeps the relaxation tight.

use crate::dijkstra::{distances_from, single_pair_distance};
use crate::milp::PathMilp;
use crate::{MilpOptions, MilpRoute, Path, PlanError, UncertainGraph};

/// The maximum regret of `path` over all interval scenarios: its upper cost minus the
/// shortest origin-goal length when its arcs are at upper cost and all others at lower cost.
///
/// # Panics
/// If `path` is not a path of `graph`: it names an arc or a node `graph` does not have.
pub fn robust_deviation(graph: &UncertainGraph, path: &Path) -> f64 {
    let mut on_path = vec![false; graph.arc_count()];
    for &arc in path.arcs() {
        on_path[arc] = true;
    }
    let arcs = graph.arcs();
    let upper: f64 = path.arcs().iter().map(|&a| arcs[a].upper()).sum();
    let scenario = single_pair_distance(graph, path.origin(), path.goal(), |e| {
        let a = e.arc as usize;
        if on_path[a] {
            arcs[a].upper()
        } else {
            arcs[a].lower()
        }
    })
    .expect("scenario costs are valid arc costs")
    .expect("the path itself joins its ends");
    upper - scenario
}

/// RDSP: the path of least maximum regret from `origin` to `goal` (eq. 3.12 on HiGHS).
///
/// The status says whether the path is proved optimal, the time limit stopped HiGHS (with
/// the best path so far, if any, and its gap), or there is no path at all. The route's
/// objective is [`robust_deviation`] of its path.
///
/// Errors: unknown origin or goal; a bad [`MilpOptions::relative_gap`]; HiGHS failing for a
/// reason other than a limit.
pub fn rdsp(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    options: &MilpOptions,
) -> Result<MilpRoute, PlanError> {
    PlanError::check_ends(origin, goal, graph.node_count())?;
    if let Some(route) = MilpRoute::without_model(graph, origin, goal) {
        return Ok(route);
    }
    let bound = distances_from(graph, origin, |e| graph.arc(e.arc as usize).upper())?;
    let mut milp = PathMilp::new(graph, origin, goal);
    let scale = milp.cost_scale();
    let mut distance = vec![None; graph.node_count()];
    for arc in &milp.arcs {
        for node in [arc.from, arc.to] {
            if distance[node].is_none() {
                let max = if node == origin {
                    0.0
                } else {
                    bound[node] / scale
                };
                distance[node] = Some(milp.model.continuous(0.0, max).0);
            }
        }
    }
    let x = |node: usize| distance[node].expect("every model node has a distance variable");
    for k in 0..milp.arcs.len() {
        let arc = milp.arcs[k];
        let data = graph.arc(arc.arc);
        milp.model.objective += (data.upper() / scale) * milp.flow[k];
        // The scenario value of the arc: upper when the path uses it either way.
        let used = milp.used_either_way(k);
        milp.model.constraints.push(
            (x(arc.to) - x(arc.from) - (data.deviation() / scale) * used).leq(data.lower() / scale),
        );
    }
    milp.model.objective -= x(goal);
    milp.solve("RDSP", options, |path| robust_deviation(graph, path))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MilpStatus;

    /// A risky short route (0-1-3), a safe long one (0-2-3), and a cross arc 1-2.
    fn graph(directed: bool) -> UncertainGraph {
        UncertainGraph::from_intervals(
            4,
            directed,
            &[
                (0, 1, 1.0, 4.0),
                (1, 3, 1.0, 1.0),
                (0, 2, 2.0, 2.5),
                (2, 3, 2.0, 2.5),
                (1, 2, 0.5, 0.5),
            ],
        )
        .unwrap()
    }

    fn check(nodes: &[usize], directed: bool, regret: f64) {
        let g = graph(directed);
        let path = Path::from_nodes(&g, nodes.to_vec()).unwrap();
        let got = robust_deviation(&g, &path);
        assert!(
            (got - regret).abs() < 1e-12,
            "{nodes:?}: {got}, want {regret}"
        );
    }

    #[test]
    fn regret_of_given_paths() {
        // 0-1-3 at upper costs 5; then 0-2-1-3 at lower costs is 3.5.
        check(&[0, 1, 3], false, 1.5);
        // 0-2-3 at upper costs 5; then 0-1-3 at lower costs is 2.
        check(&[0, 2, 3], false, 3.0);
        // 0-1-2-3 at upper costs 7; then 0-2-1-3 is 2.5 + 0.5 + 1 = 3.5 (arc 1-2 is on P).
        check(&[0, 1, 2, 3], false, 3.5);
        check(&[0, 2, 1, 3], false, 2.0);
        // Directed, 0-2-1-3 does not exist: 0-1-3 at upper 5 against 0-2-3 at lower 4.
        check(&[0, 1, 3], true, 1.0);
        check(&[0, 1, 2, 3], true, 2.5);
    }

    #[test]
    fn rdsp_finds_the_least_regret() {
        for (directed, regret) in [(false, 1.5), (true, 1.0)] {
            let g = graph(directed);
            let route = rdsp(&g, 0, 3, &MilpOptions::default()).unwrap();
            assert_eq!(route.status, MilpStatus::Optimal);
            assert_eq!(route.path.unwrap().nodes(), &[0, 1, 3]);
            assert!((route.objective.unwrap() - regret).abs() < 1e-9);
        }
    }

    #[test]
    fn trivial_and_missing_paths() {
        let g = graph(true);
        let route = rdsp(&g, 3, 0, &MilpOptions::default()).unwrap();
        assert_eq!(route, MilpRoute::no_path());
        let route = rdsp(&g, 2, 2, &MilpOptions::default()).unwrap();
        assert_eq!(route.objective, Some(0.0));
        let e = rdsp(&g, 0, 9, &MilpOptions::default()).unwrap_err();
        assert!(matches!(e, PlanError::UnknownNode { role: "goal", .. }));
    }
}
