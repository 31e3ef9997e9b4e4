//! The Bertsimas-Sim robust shortest path with budget Gamma (thesis sec. 3.6.2, eq. 3.14): one
//! nominal Dijkstra per distinct deviation `d = c_u - c_l`, plus `d = 0`, in parallel; the
//! best `G^m` wins.
//!
//! The uncertain items are the arcs as given: for an undirected graph, an edge. A simple path
//! uses each edge at most once, so this is the same as counting directed arcs.

use rayon::prelude::*;
use serde::Serialize;

use crate::dijkstra::single_pair;
use crate::{Path, PlanError, UncertainArc, UncertainGraph};

/// The Bertsimas-Sim answer for one origin, goal and Gamma.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BertsimasSimRoute {
    /// The robust path, origin first.
    pub path: Path,
    /// The budget: how many arcs may deviate to their upper cost (fractions allowed).
    pub gamma: f64,
    /// `Z* = G^{m*}`: the least worst-case cost over every path, which equals
    /// [`robust_cost`] of `path`.
    pub objective: f64,
    /// The deviation `d_{m*}` whose subproblem won.
    pub threshold: f64,
    /// How many nominal subproblems were solved.
    pub subproblems: usize,
}

/// The worst-case cost of `path` when at most `gamma` of its arcs deviate (eq. 3.14's inner
/// maximum): the sum of its lower costs plus its `floor(gamma)` largest deviations plus
/// `gamma - floor(gamma)` times the next one.
///
/// # Panics
/// If `path` names an arc `graph` does not have, or `gamma` is negative or NaN (the planners
/// refuse such a budget with a typed error before they call this).
pub fn robust_cost(graph: &UncertainGraph, path: &Path, gamma: f64) -> f64 {
    assert!(
        gamma >= 0.0,
        "robust_cost takes a budget gamma >= 0, not {gamma}"
    );
    let mut deviations: Vec<f64> = path
        .arcs()
        .iter()
        .map(|&a| graph.arc(a).deviation())
        .collect();
    deviations.sort_by(|a, b| b.total_cmp(a));
    let lower: f64 = path.arcs().iter().map(|&a| graph.arc(a).lower()).sum();
    let mut budget = gamma;
    let mut worst = 0.0;
    for d in deviations {
        if budget <= 0.0 {
            break;
        }
        worst += budget.min(1.0) * d;
        budget -= 1.0;
    }
    lower + worst
}

/// Bertsimas-Sim (sec. 3.6.2): for each threshold `d_m` among the distinct deviations and 0,
/// `G^m = Gamma d_m + min over paths of sum (c_l + max(d - d_m, 0))`, one Dijkstra each, run in
/// parallel with rayon; the least `G^m` (the largest threshold among equals) wins. None when
/// there is no path.
///
/// Errors: unknown origin or goal; `gamma` negative or not finite.
pub fn bertsimas_sim(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    gamma: f64,
) -> Result<Option<BertsimasSimRoute>, PlanError> {
    solve_thresholds(graph, origin, goal, gamma, full_thresholds(graph))
}

/// The thresholds of the full sequence of sec. 3.6.2: every arc's deviation, then 0 (neither
/// sorted nor made distinct).
pub(crate) fn full_thresholds(graph: &UncertainGraph) -> Vec<f64> {
    let mut thresholds: Vec<f64> = graph.arcs().iter().map(|a| a.deviation()).collect();
    thresholds.push(0.0);
    thresholds
}

/// The weight of `arc` in the subproblem of threshold `d_m`: `c_l + max(d - d_m, 0)`.
pub(crate) fn subproblem_weight(arc: &UncertainArc, threshold: f64) -> f64 {
    arc.lower() + (arc.deviation() - threshold).max(0.0)
}

/// Solves the subproblem of every threshold (sorted, made distinct) and keeps the best.
pub(crate) fn solve_thresholds(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    gamma: f64,
    mut thresholds: Vec<f64>,
) -> Result<Option<BertsimasSimRoute>, PlanError> {
    PlanError::check_ends(origin, goal, graph.node_count())?;
    PlanError::check_non_negative("gamma", gamma)?;
    if !graph.connects(origin, goal) {
        return Ok(None);
    }
    thresholds.sort_by(|a, b| b.total_cmp(a));
    thresholds.dedup();
    let arcs = graph.arcs();
    let results: Vec<Result<Option<(f64, Path)>, PlanError>> = thresholds
        .par_iter()
        .map(|&threshold| {
            let path = single_pair(graph, origin, goal, |e| {
                subproblem_weight(&arcs[e.arc as usize], threshold)
            })?;
            Ok(path.map(|path| {
                let cost: f64 = path
                    .arcs()
                    .iter()
                    .map(|&a| subproblem_weight(&arcs[a], threshold))
                    .sum();
                (gamma * threshold + cost, path)
            }))
        })
        .collect();
    let mut best: Option<(f64, f64, Path)> = None;
    for (result, &threshold) in results.into_iter().zip(&thresholds) {
        if let Some((g, path)) = result? {
            // Thresholds run from largest to smallest, so a strict `<` keeps the largest
            // threshold among equal G: the same choice whatever the thread count.
            if best.as_ref().is_none_or(|b| g < b.0) {
                best = Some((g, threshold, path));
            }
        }
    }
    Ok(best.map(|(objective, threshold, path)| BertsimasSimRoute {
        path,
        gamma,
        objective,
        threshold,
        subproblems: thresholds.len(),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A NaN budget returned a cost (5 on a path whose deviations the budget cannot count).
    #[test]
    #[should_panic(expected = "robust_cost takes a budget gamma >= 0, not NaN")]
    fn robust_cost_refuses_a_budget_that_is_not_one() {
        let g = graph();
        let path = Path::from_nodes(&g, vec![0, 1, 3]).unwrap();
        let _ = robust_cost(&g, &path, f64::NAN);
    }

    /// A risky short route (0-1-3) against a safe long one (0-2-3); undirected.
    fn graph() -> UncertainGraph {
        UncertainGraph::from_intervals(
            4,
            false,
            &[
                (0, 1, 1.0, 5.0),
                (1, 3, 1.0, 1.5),
                (0, 2, 2.0, 2.5),
                (2, 3, 2.0, 2.5),
            ],
        )
        .unwrap()
    }

    fn check(gamma: f64, nodes: &[usize], objective: f64) {
        let g = graph();
        let route = bertsimas_sim(&g, 0, 3, gamma).unwrap().unwrap();
        assert_eq!(route.path.nodes(), nodes, "gamma {gamma}");
        assert!(
            (route.objective - objective).abs() < 1e-12,
            "Z {}",
            route.objective
        );
        assert!((robust_cost(&g, &route.path, gamma) - objective).abs() < 1e-12);
        // Distinct deviations 4 and 0.5, plus 0.
        assert_eq!(route.subproblems, 3);
    }

    #[test]
    fn budget_buys_robustness() {
        // Gamma 0: lower costs, 2 against 4.
        check(0.0, &[0, 1, 3], 2.0);
        // Gamma 0.2: 2 + 0.2*4 = 2.8 against 4 + 0.2*0.5 = 4.1.
        check(0.2, &[0, 1, 3], 2.8);
        // Gamma 1: 2 + 4 = 6 against 4.5.
        check(1.0, &[0, 2, 3], 4.5);
        check(2.0, &[0, 2, 3], 5.0);
    }

    #[test]
    fn robust_cost_takes_the_largest_deviations() {
        let g = graph();
        let path = Path::from_nodes(&g, vec![0, 1, 3]).unwrap();
        assert_eq!(robust_cost(&g, &path, 0.0), 2.0);
        assert_eq!(robust_cost(&g, &path, 1.0), 6.0);
        assert_eq!(robust_cost(&g, &path, 1.5), 6.25);
        assert_eq!(robust_cost(&g, &path, 9.0), 6.5);
    }

    #[test]
    fn no_path_and_bad_gamma() {
        let g = UncertainGraph::from_intervals(3, true, &[(0, 1, 1.0, 2.0)]).unwrap();
        assert_eq!(bertsimas_sim(&g, 1, 0, 1.0).unwrap(), None);
        let e = bertsimas_sim(&g, 0, 1, -1.0).unwrap_err();
        assert_eq!(e.to_string(), "gamma is -1, but it must be finite and >= 0");
    }
}
