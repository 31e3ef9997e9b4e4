//! Bertsimas-Sim (sec. 3.6.2) equals its compact MILP on HiGHS, the Lee-Kwon sequence, the
//! pruned sequence, and brute force over every simple path.

mod common;

use common::{close, simple_paths, small_graph};
use proptest::prelude::*;
use uavplan_robust_path::{
    MilpOptions, MilpStatus, Path, UncertainGraph, bertsimas_sim, bertsimas_sim_lee_kwon,
    bertsimas_sim_milp, bertsimas_sim_pruned, robust_cost,
};

/// The worst case of a path with `gamma` deviations, written independently of the crate.
fn worst_case(graph: &UncertainGraph, path: &Path, gamma: usize) -> f64 {
    let mut d: Vec<f64> = path
        .arcs()
        .iter()
        .map(|&a| graph.arc(a).deviation())
        .collect();
    d.sort_by(|a, b| b.total_cmp(a));
    path.arcs()
        .iter()
        .map(|&a| graph.arc(a).lower())
        .sum::<f64>()
        + d.iter().take(gamma).sum::<f64>()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn combinatorial_equals_lee_kwon_pruned_and_brute_force(
        (graph, origin, goal) in small_graph(8, 16),
        gamma in 0usize..6,
    ) {
        let paths = simple_paths(&graph, origin, goal, 100_000).unwrap();
        let full = bertsimas_sim(&graph, origin, goal, gamma as f64).unwrap();
        let reduced = bertsimas_sim_lee_kwon(&graph, origin, goal, gamma as f64).unwrap();
        let pruned = bertsimas_sim_pruned(&graph, origin, goal, gamma as f64).unwrap();
        prop_assert_eq!(full.is_none(), paths.is_empty());
        prop_assert_eq!(reduced.is_none(), paths.is_empty());
        prop_assert_eq!(pruned.is_none(), paths.is_empty());
        if let (Some(full), Some(reduced), Some(pruned)) = (full, reduced, pruned) {
            let best = paths.iter().map(|p| worst_case(&graph, p, gamma))
                .fold(f64::INFINITY, f64::min);
            prop_assert!(close(full.objective, best), "B-S {} brute {}", full.objective, best);
            prop_assert!(close(reduced.objective, best), "L-K {} brute {}", reduced.objective, best);
            prop_assert!(close(robust_cost(&graph, &full.path, gamma as f64), best));
            prop_assert!(close(robust_cost(&graph, &reduced.path, gamma as f64), best));
            prop_assert!(close(pruned.objective, best), "pruned {} brute {}", pruned.objective, best);
            prop_assert!(close(robust_cost(&graph, &pruned.path, gamma as f64), best));
            prop_assert!(reduced.subproblems <= full.subproblems);
        }
    }
}

proptest! {
    // MILPs are slow in debug builds: fewer cases.
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn milp_equals_the_combinatorial_algorithm(
        (graph, origin, goal) in small_graph(8, 16),
        gamma in prop_oneof![0.0..4.0f64, (0u8..4).prop_map(f64::from)],
    ) {
        let milp = bertsimas_sim_milp(&graph, origin, goal, gamma, &MilpOptions::default())
            .unwrap();
        let pruned = bertsimas_sim_pruned(&graph, origin, goal, gamma).unwrap();
        match bertsimas_sim(&graph, origin, goal, gamma).unwrap() {
            None => {
                prop_assert_eq!(milp.status, MilpStatus::NoPath);
                prop_assert!(pruned.is_none());
            }
            Some(route) => {
                prop_assert!(close(pruned.unwrap().objective, route.objective));
                prop_assert_eq!(milp.status, MilpStatus::Optimal);
                let z = milp.objective.unwrap();
                prop_assert!((z - route.objective).abs() <= 1e-6 * (1.0 + z.abs()),
                    "MILP {} combinatorial {}", z, route.objective);
            }
        }
    }
}
