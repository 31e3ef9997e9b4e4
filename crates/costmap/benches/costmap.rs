//! Criterion benchmarks of the cost map on random scenes of 5 to 200 obstacles (4 vehicles,
//! 20 targets): the scratch build, and per event the incremental update against a rebuild and
//! the cost-map refresh against a full Dijkstra recomputation.
//!
//! Group names follow `cargo xtask bench costmap`: `costmap-<event>`, functions
//! `incremental`, `scratch`, `refresh`, `full_dijkstra`, `oracle`, parameter = obstacles.
//! Every benchmark checks its answer once before it is timed.

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::time::Duration;
use uavplan_costmap::random_scene::{RandomSceneParams, random_change, random_scene};
use uavplan_costmap::{CostMap, VisibilityGraph, WorldChange};

const SIZES: [usize; 5] = [5, 25, 50, 100, 200];
const SEED: u64 = 2004;

fn event_name(change: &WorldChange) -> &'static str {
    match change {
        WorldChange::PopUpObstacle { .. } => "pop_up_obstacle",
        WorldChange::RemoveObstacle(_) => "remove_obstacle",
        WorldChange::PopUpTarget { .. } => "pop_up_target",
        WorldChange::RemoveTarget(_) => "remove_target",
        WorldChange::VehicleLost(_) => "vehicle_lost",
        WorldChange::VehicleMoved { .. } => "vehicle_moved",
    }
}

/// One change of each kind that is valid for `graph`, drawn with a fixed seed.
fn one_change_of_each_kind(graph: &VisibilityGraph) -> Vec<WorldChange> {
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let mut next_id = 10_000;
    let mut found: Vec<WorldChange> = Vec::new();
    while found.len() < 6 {
        let change = random_change(graph, &mut rng, &mut next_id);
        if !found.iter().any(|c| event_name(c) == event_name(&change)) {
            found.push(change);
        }
    }
    found.sort_by_key(event_name);
    found
}

fn build(c: &mut Criterion) {
    let mut group = c.benchmark_group("costmap-build");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for n in SIZES {
        let scene = random_scene(&RandomSceneParams::benchmark(n, SEED));
        let graph = VisibilityGraph::build(&scene).unwrap();
        if n <= 50 {
            assert!(graph.same_as(&VisibilityGraph::build_naive(&scene).unwrap()));
            group.bench_with_input(BenchmarkId::new("oracle", n), &scene, |b, s| {
                b.iter(|| VisibilityGraph::build_naive(black_box(s)).unwrap())
            });
        }
        group.bench_with_input(BenchmarkId::new("scratch", n), &scene, |b, s| {
            b.iter(|| VisibilityGraph::build(black_box(s)).unwrap())
        });
        group.bench_with_input(BenchmarkId::new("full_dijkstra", n), &graph, |b, g| {
            b.iter(|| CostMap::compute(black_box(g)))
        });
    }
    group.finish();
}

fn events(c: &mut Criterion) {
    for n in SIZES {
        let scene = random_scene(&RandomSceneParams::benchmark(n, SEED));
        let graph = VisibilityGraph::build(&scene).unwrap();
        let costs = CostMap::compute(&graph);
        for change in one_change_of_each_kind(&graph) {
            let mut group = c.benchmark_group(format!("costmap-{}", event_name(&change)));
            group
                .sample_size(10)
                .warm_up_time(Duration::from_millis(500))
                .measurement_time(Duration::from_secs(2));
            // Check the answer once: incremental == rebuild, refresh == recomputation.
            let mut updated = graph.clone();
            let delta = updated.apply(&change).unwrap();
            let after = updated.scene();
            let rebuilt = VisibilityGraph::build(&after).unwrap();
            assert!(updated.same_as(&rebuilt), "{change:?}");
            let mut refreshed = costs.clone();
            refreshed.refresh(&updated, &delta);
            assert!(refreshed.agrees_with(&CostMap::compute(&updated)));

            group.bench_function(BenchmarkId::new("incremental", n), |b| {
                b.iter_batched(
                    || graph.clone(),
                    // The updated graph is returned, so that its drop is not timed.
                    |mut g| {
                        let delta = g.apply(black_box(&change)).unwrap();
                        (g, delta)
                    },
                    BatchSize::LargeInput,
                )
            });
            group.bench_function(BenchmarkId::new("scratch", n), |b| {
                b.iter(|| VisibilityGraph::build(black_box(&after)).unwrap())
            });
            group.bench_function(BenchmarkId::new("refresh", n), |b| {
                b.iter_batched(
                    || costs.clone(),
                    |mut map| {
                        let stats = map.refresh(black_box(&updated), black_box(&delta));
                        (map, stats)
                    },
                    BatchSize::LargeInput,
                )
            });
            group.bench_function(BenchmarkId::new("full_dijkstra", n), |b| {
                b.iter(|| CostMap::compute(black_box(&updated)))
            });
            group.finish();
        }
    }
}

criterion_group!(benches, build, events);
criterion_main!(benches);
