//! Builds the visibility graph and cost map of one random benchmark scene and prints the
//! time of each phase, for the large-scene measurement in docs/performance.md (run it under
//! `/usr/bin/time -v` for the peak memory).
//!
//! `cargo run --release -p uavplan-costmap --example build_scene -- 1000`

#![allow(clippy::print_stdout, reason = "the example reports its measurement")]

use std::time::Instant;

use uavplan_costmap::random_scene::{RandomSceneParams, random_scene};
use uavplan_costmap::{CostMap, VisibilityGraph};

fn main() {
    let obstacles: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    let scene = random_scene(&RandomSceneParams::benchmark(obstacles, 2004));
    let start = Instant::now();
    let graph = VisibilityGraph::build(&scene).expect("generated scenes are valid");
    let build = start.elapsed();
    let start = Instant::now();
    let costs = CostMap::compute(&graph);
    let dijkstra = start.elapsed();
    println!(
        "{} obstacles: {} nodes, {} edges; visibility graph {:.3} s, cost map {:.3} s, {} rows",
        scene.obstacles.len(),
        graph.node_count(),
        graph.edge_count(),
        build.as_secs_f64(),
        dijkstra.as_secs_f64(),
        costs.terminals().len()
    );
}
