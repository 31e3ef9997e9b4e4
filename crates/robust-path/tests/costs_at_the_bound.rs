//! A graph file's costs at their bound (`MAX_COST`) keep every planner finite: a variance
//! of `1e155` overflowed to infinity and ARSP said the goal could not be reached, `1e200` gave
//! Dijkstra a NaN weight, and an arc cost of `1e20` made HiGHS fail while building the RDSP
//! model. Such costs are refused now (unit tests of `graph.rs` and `file.rs`); these are the
//! largest that are accepted, on every planner `robust-compare` runs and on the MILPs.

use uavplan_robust_path::{
    MAX_COST, MilpOptions, MilpStatus, RobustProblem, UncertainGraph, arsp_for_beta, arsp_route,
    bertsimas_sim, bertsimas_sim_milp, bertsimas_sim_pruned, evaluate_paths, minimum_variance_path,
    nominal_path, path_stats, rdsp, robust_cost,
};

/// A chain of `steps` steps from node 0 to node `steps`, each with a wide arc spanning
/// `[0, MAX_COST]` and a narrow one at `MAX_COST / 2` exactly.
fn chain(steps: usize) -> UncertainGraph {
    let arcs: Vec<(usize, usize, f64, f64)> = (0..steps)
        .flat_map(|i| {
            [
                (i, i + 1, 0.0, MAX_COST),
                (i, i + 1, MAX_COST / 2.0, MAX_COST / 2.0),
            ]
        })
        .collect();
    UncertainGraph::from_intervals(steps + 1, false, &arcs).unwrap()
}

#[test]
fn every_planner_is_finite_at_the_largest_costs() {
    let steps = 30;
    let graph = chain(steps);
    let finite = |what: &str, x: f64| assert!(x.is_finite(), "{what} is {x}");

    let nominal = nominal_path(&graph, 0, steps).unwrap().unwrap();
    let quiet = minimum_variance_path(&graph, 0, steps).unwrap().unwrap();
    for path in [&nominal, &quiet] {
        let stats = path_stats(&graph, path);
        finite("a mean", stats.mean);
        finite("a variance", stats.variance);
    }
    let route = arsp_route(&graph, 0, steps, 1.0).unwrap().unwrap();
    finite("the ARSP objective", route.objective);
    // A wide arc at alpha 1 weighs about 8.3e18: ARSP takes every narrow one.
    assert_eq!(route.objective, steps as f64 * MAX_COST / 2.0);
    let (_, route) = arsp_for_beta(&graph, 0, steps, 3.0).unwrap().unwrap();
    finite("the ARSP objective for beta 3", route.objective);

    let gamma = 8.0;
    let exact = bertsimas_sim(&graph, 0, steps, gamma).unwrap().unwrap();
    let pruned = bertsimas_sim_pruned(&graph, 0, steps, gamma)
        .unwrap()
        .unwrap();
    finite("the Bertsimas-Sim objective", exact.objective);
    assert_eq!(exact.objective, robust_cost(&graph, &pruned.path, gamma));

    // HiGHS takes the costs (the RDSP bounds are path lengths of up to 3e11).
    let options = MilpOptions::default();
    let regret = rdsp(&graph, 0, steps, &options).unwrap();
    assert_eq!(regret.status, MilpStatus::Optimal);
    finite("the RDSP regret", regret.objective.unwrap());
    let milp = bertsimas_sim_milp(&graph, 0, steps, gamma, &options).unwrap();
    assert_eq!(milp.status, MilpStatus::Optimal);
    let relative = (milp.objective.unwrap() - exact.objective).abs() / exact.objective;
    assert!(relative < 1e-9, "MILP {:?}", milp.objective);

    let paths = [nominal, quiet, route.path, exact.path, regret.path.unwrap()];
    for distribution in evaluate_paths(&graph, &paths, 100, 0).unwrap() {
        finite("a Monte Carlo mean", distribution.mean);
        finite("a Monte Carlo sd", distribution.sd);
    }
}

/// The RDSP model of a 16-step chain solved in milliseconds at costs of 1 but ran into its
/// time limit at costs of 1e6 and above (HiGHS's absolute tolerances): the MILPs now write
/// the costs in a unit near the largest, so the scale does not matter.
#[test]
fn the_milps_are_optimal_at_every_cost_scale() {
    let steps = 16;
    let options = MilpOptions::default();
    for unit in [1e-300, 1e-6, 1.0, 1e6, MAX_COST] {
        let arcs: Vec<(usize, usize, f64, f64)> = (0..steps)
            .flat_map(|i| [(i, i + 1, 0.0, unit), (i, i + 1, unit / 2.0, unit / 2.0)])
            .collect();
        let graph = UncertainGraph::from_intervals(steps + 1, false, &arcs).unwrap();
        let regret = rdsp(&graph, 0, steps, &options).unwrap();
        assert_eq!(regret.status, MilpStatus::Optimal, "unit {unit}");
        // Every step: either arc has regret unit / 2 against the other.
        let want = steps as f64 * unit / 2.0;
        assert!(
            (regret.objective.unwrap() - want).abs() <= 1e-9 * want,
            "unit {unit}: {:?}",
            regret.objective
        );
        let milp = bertsimas_sim_milp(&graph, 0, steps, 8.0, &options).unwrap();
        let exact = bertsimas_sim(&graph, 0, steps, 8.0).unwrap().unwrap();
        assert_eq!(milp.status, MilpStatus::Optimal, "unit {unit}");
        let z = milp.objective.unwrap();
        assert!(
            (z - exact.objective).abs() <= 1e-9 * exact.objective,
            "unit {unit}: {z}"
        );
    }
}

/// `robust-compare --gamma 1e300` ran; its MILP counterpart handed HiGHS a coefficient of
/// 1e300, which it reads as infinite. A budget above the number of arcs is the same budget.
#[test]
fn a_huge_budget_is_every_arc() {
    let graph = chain(4);
    let options = MilpOptions::default();
    let all = bertsimas_sim_milp(&graph, 0, 4, 8.0, &options).unwrap();
    let huge = bertsimas_sim_milp(&graph, 0, 4, 1e300, &options).unwrap();
    assert_eq!(huge.status, MilpStatus::Optimal);
    assert_eq!(huge.objective, all.objective);
    let combinatorial = bertsimas_sim(&graph, 0, 4, 1e300).unwrap().unwrap();
    assert_eq!(Some(combinatorial.objective), huge.objective);
}

/// The same refusals through the file: the number at fault and the arc.
#[test]
fn a_file_with_costs_beyond_the_bound_is_refused() {
    for (arc, message) in [
        (
            r#"{"from": 0, "to": 1, "lower": 1e155, "upper": 2e155}"#,
            "arc 0 (0 -> 1): lower is 1e155, but arc costs must be at most 1e10",
        ),
        (
            r#"{"from": 0, "to": 1, "lower": 1e20, "upper": 1e20}"#,
            "arc 0 (0 -> 1): lower is 1e20, but arc costs must be at most 1e10",
        ),
        (
            r#"{"from": 0, "to": 1, "mean": 1e300, "sigma": 1e299}"#,
            "arc 0 (0 -> 1): mean is 1e300, but arc costs must be at most 1e10",
        ),
    ] {
        let text = format!(r#"{{"node_count": 2, "origin": 0, "goal": 1, "arcs": [{arc}]}}"#);
        let error = RobustProblem::from_json_str(&text).unwrap_err();
        assert_eq!(error.to_string(), message);
    }
}
