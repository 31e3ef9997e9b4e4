//! The compact MILP of the Bertsimas-Sim robust counterpart (eq. 3.14), solved on HiGHS: the
//! oracle that the combinatorial algorithm of sec. 3.6.2 is tested against.
//!
//! Dualising the inner maximum of eq. 3.14 (at most Gamma deviations, fractions allowed)
//! gives, with `x` the path over directed arcs, `theta` the dual of the budget and `p_a` one
//! per uncertain arc:
//!
//! ```text
//! min  sum c_l,a x_a + Gamma theta + sum p_a
//! s.t. flow conservation of x from origin to goal,
//!      p_a + theta >= d_a x_a,   p >= 0, theta >= 0, x binary.
//! ```
//!
//! Both directions of an undirected arc share its `p` (the row reads `x_ij + x_ji`, with
//! `x_ij + x_ji <= 1`): the uncertain items are the arcs as given, as in
//! [`crate::bertsimas_sim()`].

use crate::milp::PathMilp;
use crate::{MilpOptions, MilpRoute, PlanError, UncertainGraph, robust_cost};

/// The Bertsimas-Sim robust path from the compact MILP on HiGHS. The route's objective is
/// [`robust_cost`] of its path.
///
/// It is the slow way to the same path: on a graph of sec. 3.6.3 (`thesis_3_6`, 200 nodes,
/// Gamma = 3) a library user measured 21 to 28 s on 2 cores, where
/// [`crate::bertsimas_sim_pruned`] gave the same objective in 4 ms. It is here to check the
/// combinatorial algorithms and for variants they do not cover; bound it with
/// [`MilpOptions::time_limit`] (a `TimeLimit` status then carries the best path found).
///
/// Errors: unknown origin or goal; `gamma` negative or not finite; a bad
/// [`MilpOptions::relative_gap`]; HiGHS failing for a reason other than a limit.
pub fn bertsimas_sim_milp(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    gamma: f64,
    options: &MilpOptions,
) -> Result<MilpRoute, PlanError> {
    PlanError::check_ends(origin, goal, graph.node_count())?;
    PlanError::check_non_negative("gamma", gamma)?;
    if let Some(route) = MilpRoute::without_model(graph, origin, goal) {
        return Ok(route);
    }
    let mut milp = PathMilp::new(graph, origin, goal);
    let scale = milp.cost_scale();
    let (theta, _) = milp.model.continuous(0.0, f64::INFINITY);
    // A path has at most `arc_count` uncertain items, so a larger budget is the same budget;
    // capped, the coefficient stays far below what HiGHS reads as infinite (1e20).
    milp.model.objective += gamma.min(graph.arc_count() as f64) * theta;
    for k in 0..milp.arcs.len() {
        let data = graph.arc(milp.arcs[k].arc);
        milp.model.objective += (data.lower() / scale) * milp.flow[k];
        // The item row is written once, at the first direction of the arc.
        if milp.arcs[k].reverse.is_some_and(|r| r < k) {
            continue;
        }
        let used = milp.used_either_way(k);
        let (protection, _) = milp.model.continuous(0.0, f64::INFINITY);
        milp.model.objective += protection;
        milp.model
            .constraints
            .push((protection + theta).geq((data.deviation() / scale) * used));
    }
    milp.solve("Bertsimas-Sim", options, |path| {
        robust_cost(graph, path, gamma)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MilpStatus;
    use crate::bertsimas_sim;

    #[test]
    fn milp_agrees_with_the_combinatorial_algorithm() {
        for directed in [false, true] {
            let g = UncertainGraph::from_intervals(
                4,
                directed,
                &[
                    (0, 1, 1.0, 5.0),
                    (1, 3, 1.0, 1.5),
                    (0, 2, 2.0, 2.5),
                    (2, 3, 2.0, 2.5),
                    (1, 2, 0.2, 0.3),
                ],
            )
            .unwrap();
            for gamma in [0.0, 0.5, 1.0, 2.0, 5.0] {
                let milp = bertsimas_sim_milp(&g, 0, 3, gamma, &MilpOptions::default()).unwrap();
                let combinatorial = bertsimas_sim(&g, 0, 3, gamma).unwrap().unwrap();
                assert_eq!(milp.status, MilpStatus::Optimal);
                let z = milp.objective.unwrap();
                assert!(
                    (z - combinatorial.objective).abs() < 1e-6,
                    "gamma {gamma}: MILP {z}, combinatorial {}",
                    combinatorial.objective
                );
            }
        }
    }
}
