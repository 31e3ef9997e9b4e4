//! RDSP (eq. 3.12 on HiGHS) equals enumeration of every simple path on graphs of up to 12
//! nodes, with each path's regret computed by the worst-case scenario rule of sec. 3.6.1.

mod common;

use common::{bellman_ford, simple_paths, small_graph, sum};
use proptest::prelude::*;
use std::time::Duration;
use uavplan_robust_path::generators::{Thesis36Params, thesis_3_6};
use uavplan_robust_path::{MilpOptions, MilpStatus, Path, UncertainGraph, rdsp, robust_deviation};

/// The regret of `path`: its upper cost minus the shortest path with its arcs at upper cost
/// and the others at lower cost (Bellman-Ford, independent of the crate).
fn regret(graph: &UncertainGraph, path: &Path) -> f64 {
    let on = |a: usize| path.arcs().contains(&a);
    let scenario = bellman_ford(graph, path.origin(), path.goal(), |a| {
        if on(a) {
            graph.arc(a).upper()
        } else {
            graph.arc(a).lower()
        }
    });
    sum(path, |a| graph.arc(a).upper()) - scenario
}

proptest! {
    // MILPs are slow in debug builds: few cases, graphs up to 12 nodes.
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn rdsp_equals_enumeration((graph, origin, goal) in small_graph(12, 20)) {
        let Some(paths) = simple_paths(&graph, origin, goal, 5_000) else {
            return Err(TestCaseError::reject("too many simple paths"));
        };
        let route = rdsp(&graph, origin, goal, &MilpOptions::default()).unwrap();
        if paths.is_empty() {
            prop_assert_eq!(route.status, MilpStatus::NoPath);
            prop_assert!(route.path.is_none());
            return Ok(());
        }
        let best = paths.iter().map(|p| regret(&graph, p)).fold(f64::INFINITY, f64::min);
        prop_assert_eq!(route.status, MilpStatus::Optimal);
        let path = route.path.unwrap();
        let exact = regret(&graph, &path);
        prop_assert!((robust_deviation(&graph, &path) - exact).abs() < 1e-9);
        prop_assert!((route.objective.unwrap() - exact).abs() < 1e-9);
        prop_assert!((exact - best).abs() <= 1e-6 * (1.0 + best.abs()),
            "RDSP regret {} but enumeration {}", exact, best);
    }
}

/// A time limit HiGHS cannot meet is a status, not an error.
#[test]
fn time_limit_is_a_status() {
    let problem = thesis_3_6(&Thesis36Params::new(80, 1)).unwrap();
    let options = MilpOptions {
        time_limit: Some(Duration::ZERO),
        ..MilpOptions::default()
    };
    let route = rdsp(problem.graph(), problem.origin(), problem.goal(), &options).unwrap();
    assert_eq!(route.status, MilpStatus::TimeLimit);
    if let Some(path) = &route.path {
        assert_eq!(
            route.objective,
            Some(robust_deviation(problem.graph(), path))
        );
    } else {
        assert_eq!((route.objective, route.gap), (None, None));
    }
}
