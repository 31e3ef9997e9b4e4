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
//! [`crate::bertsimas_sim`].

use crate::milp::{MilpModel, flow_constraints, model_arcs, path_in_support, solve};
use crate::{MilpOptions, MilpRoute, MilpStatus, Path, PlanError, UncertainGraph, robust_cost};

/// The Bertsimas-Sim robust path from the compact MILP on HiGHS. The route's objective is
/// [`robust_cost`] of its path.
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
    PlanError::check_node("origin", origin, graph.node_count())?;
    PlanError::check_node("goal", goal, graph.node_count())?;
    PlanError::check_non_negative("gamma", gamma)?;
    if !graph.connects(origin, goal) {
        return Ok(MilpRoute::no_path());
    }
    if origin == goal {
        return Ok(MilpRoute {
            status: MilpStatus::Optimal,
            path: Some(Path::from_parts(vec![origin], vec![])),
            objective: Some(0.0),
            gap: Some(0.0),
        });
    }
    let arcs = model_arcs(graph, origin, goal);
    let mut model = MilpModel::new();
    let (flow, flow_columns): (Vec<_>, Vec<_>) = arcs.iter().map(|_| model.binary()).unzip();
    let (theta, _) = model.continuous(0.0, f64::INFINITY);
    model.objective += gamma * theta;
    for (k, arc) in arcs.iter().enumerate() {
        let data = graph.arc(arc.arc);
        model.objective += data.lower() * flow[k];
        let mut used = good_lp::Expression::from(flow[k]);
        match arc.reverse {
            // The item row is written once, at the first direction of the arc.
            Some(r) if r < k => continue,
            Some(r) => {
                used += flow[r];
                model.constraints.push((flow[k] + flow[r]).leq(1.0));
            }
            None => {}
        }
        let (protection, _) = model.continuous(0.0, f64::INFINITY);
        model.objective += protection;
        model
            .constraints
            .push((protection + theta).geq(data.deviation() * used));
    }
    model
        .constraints
        .extend(flow_constraints(graph, &arcs, &flow, origin, goal));
    let run = solve("Bertsimas-Sim", model, options)?;
    let path = match &run.values {
        Some(values) => Some(
            path_in_support(graph, &arcs, values, &flow_columns, origin, goal).ok_or_else(
                || PlanError::Solver {
                    model: "Bertsimas-Sim",
                    message: "the solution's arcs do not join origin and goal".into(),
                },
            )?,
        ),
        None => None,
    };
    Ok(MilpRoute {
        status: run.status,
        objective: path.as_ref().map(|p| robust_cost(graph, p, gamma)),
        gap: path.as_ref().and(run.gap),
        path,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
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
