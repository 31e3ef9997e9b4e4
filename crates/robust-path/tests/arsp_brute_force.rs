//! ARSP is optimal for `c-bar + alpha sigma^2` against brute force over every simple path,
//! from every node, and its M and V are exactly the returned path's mean and variance.

mod common;

use common::{close, simple_paths, small_graph, sum};
use proptest::prelude::*;
use uavplan_robust_path::{arsp, arsp_route, minimum_variance_path, nominal_path, path_stats};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn arsp_is_optimal_with_exact_moments(
        (graph, _, goal) in small_graph(8, 16),
        alpha in prop_oneof![Just(0.0), 0.0..20.0f64],
    ) {
        let tree = arsp(&graph, goal, alpha).unwrap();
        let weight = |a: usize| graph.arc(a).mean() + alpha * graph.arc(a).variance();
        for origin in 0..graph.node_count() {
            let paths = simple_paths(&graph, origin, goal, 100_000).unwrap();
            let best = paths.iter().map(|p| sum(p, weight)).fold(f64::INFINITY, f64::min);
            // The route's search stops at the origin; the tree's runs on: the same route.
            prop_assert_eq!(arsp_route(&graph, origin, goal, alpha).unwrap(), tree.route_from(origin));
            match tree.route_from(origin) {
                None => prop_assert!(paths.is_empty(), "ARSP found no path from {}", origin),
                Some(route) => {
                    prop_assert!(close(route.objective, best),
                        "from {}: D {} but brute force {}", origin, route.objective, best);
                    prop_assert!(close(sum(&route.path, weight), route.objective));
                    let stats = path_stats(&graph, &route.path);
                    // Bit for bit: both sum from the goal backwards.
                    prop_assert_eq!(stats.mean, route.mean);
                    prop_assert_eq!(stats.variance, route.variance);
                    prop_assert_eq!(route.path.goal(), goal);
                }
            }
        }
    }

    #[test]
    fn nominal_and_minimum_variance_are_the_extremes(
        (graph, origin, goal) in small_graph(8, 16),
    ) {
        let paths = simple_paths(&graph, origin, goal, 100_000).unwrap();
        let nominal = nominal_path(&graph, origin, goal).unwrap();
        let quiet = minimum_variance_path(&graph, origin, goal).unwrap();
        prop_assert_eq!(nominal.is_none(), paths.is_empty());
        prop_assert_eq!(quiet.is_none(), paths.is_empty());
        if let (Some(nominal), Some(quiet)) = (nominal, quiet) {
            let least_mean = paths.iter().map(|p| path_stats(&graph, p).mean)
                .fold(f64::INFINITY, f64::min);
            let least_variance = paths.iter().map(|p| path_stats(&graph, p).variance)
                .fold(f64::INFINITY, f64::min);
            prop_assert!(close(path_stats(&graph, &nominal).mean, least_mean));
            prop_assert!(close(path_stats(&graph, &quiet).variance, least_variance));
        }
    }
}
