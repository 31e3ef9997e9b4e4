//! The convex-corner and tangency pruning loses no shortest path: cost-map lengths equal
//! Floyd-Warshall over the unpruned visibility graph of every vertex, vehicle and target.

use proptest::prelude::*;
use uavplan_costmap::random_scene::{RandomSceneParams, random_scene};
use uavplan_costmap::{CostMap, NodeKey, Scene, VisibilityGraph};
use uavplan_geom::{Obstacles, Point};

/// All-pairs shortest lengths over every vertex, vehicle and target, no pruning at all.
fn unpruned_distances(scene: &Scene) -> (Vec<NodeKey>, Vec<Vec<f64>>) {
    let obstacles = Obstacles::new(scene.obstacles.iter().map(|o| o.1.clone()).collect());
    let mut keys = Vec::new();
    let mut points: Vec<Point> = Vec::new();
    for &(id, p) in &scene.vehicles {
        keys.push(NodeKey::Vehicle(id));
        points.push(p);
    }
    for &(id, p) in &scene.targets {
        keys.push(NodeKey::Target(id));
        points.push(p);
    }
    let terminals = points.len();
    for (_, polygon) in &scene.obstacles {
        points.extend(polygon.vertices().iter().copied());
    }
    let n = points.len();
    let mut d = vec![vec![f64::INFINITY; n]; n];
    for i in 0..n {
        d[i][i] = 0.0;
        for j in 0..n {
            if i != j && obstacles.is_visible(points[i], points[j]) {
                d[i][j] = (points[i] - points[j]).norm();
            }
        }
    }
    for k in 0..n {
        for i in 0..n {
            for j in 0..n {
                let via = d[i][k] + d[k][j];
                if via < d[i][j] {
                    d[i][j] = via;
                }
            }
        }
    }
    d.truncate(terminals);
    for row in &mut d {
        row.truncate(terminals);
    }
    (keys, d)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn cost_map_lengths_are_geometric_shortest_paths(seed in any::<u64>(), obstacles in 0usize..10) {
        let scene = random_scene(&RandomSceneParams { obstacles, vehicles: 2, targets: 4, seed });
        let graph = VisibilityGraph::build(&scene).unwrap();
        let costs = CostMap::compute(&graph);
        let (keys, truth) = unpruned_distances(&scene);
        for (i, &a) in keys.iter().enumerate() {
            for (j, &b) in keys.iter().enumerate() {
                let ours = costs.cost(a, b);
                if truth[i][j].is_finite() {
                    let ours = ours.expect("reachable in the unpruned graph");
                    prop_assert!((ours - truth[i][j]).abs() < 1e-9 * truth[i][j].max(1.0), "{a} -> {b}: {ours} vs {}", truth[i][j]);
                } else {
                    prop_assert_eq!(ours, None);
                }
            }
        }
        // Every reported path is made of visible legs and sums to its length.
        let obstacles = Obstacles::new(scene.obstacles.iter().map(|o| o.1.clone()).collect());
        for &a in &keys {
            for &b in &keys {
                if let Some(path) = costs.path(&graph, a, b) {
                    let legs: f64 = path.waypoints.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
                    prop_assert!((legs - path.length).abs() < 1e-9 * legs.max(1.0));
                    prop_assert!(path.waypoints.windows(2).all(|w| obstacles.is_visible(w[0], w[1])));
                    prop_assert_eq!(path.nodes.first(), Some(&a));
                    prop_assert_eq!(path.nodes.last(), Some(&b));
                }
            }
        }
    }
}
