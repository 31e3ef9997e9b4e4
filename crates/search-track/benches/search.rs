//! Criterion benchmarks of search and track: a 1000-step run of 3 UAVs on the 100 x 100 grid
//! with m = 3 and N_p = 3 (the bound: under 0.5 s on one core) and N_p = 5 (under
//! 5 s), with static targets and with moving ones, and random search for scale.
//!
//! Groups follow `cargo xtask bench`: `search-<what>`, function = planner, parameter = N_p.
//! Every benchmark checks its answer once before it is timed: the run keeps the world's
//! edges and the tree planner ends less uncertain than random search.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::f64::consts::{FRAC_PI_4, PI};
use std::hint::black_box;
use std::time::Duration;
use uavplan_search_track::{
    Grid, Motion, PlannerKind, Position, PriorDisc, Road, SearchParameters, SearchSimulation,
    SearchWorld, StepRecord, TargetSpec, TrackingParameters, UavStart,
};

const STEPS: u64 = 1000;
const SEED: u64 = 2004;

/// The thesis's shape: 100 x 100, 3 UAVs from the bottom-left corner, prior discs, 8 static
/// targets, and with `moving` 3 of them on roads instead.
fn world(moving: bool) -> SearchWorld {
    let mut targets: Vec<TargetSpec> = [
        (28.5, 66.5),
        (34.5, 74.5),
        (72.5, 78.5),
        (78.5, 26.5),
        (70.5, 34.5),
        (42.5, 37.5),
        (15.5, 90.5),
        (90.5, 55.5),
    ]
    .iter()
    .enumerate()
    .map(|(i, &(x, y))| TargetSpec {
        id: i as u32 + 1,
        motion: Motion::Static(Position(x, y)),
    })
    .collect();
    if moving {
        for (k, waypoints) in [
            vec![
                Position(12.0, 55.0),
                Position(35.0, 60.0),
                Position(55.0, 80.0),
            ],
            vec![
                Position(60.0, 42.0),
                Position(75.0, 55.0),
                Position(95.0, 50.0),
            ],
            vec![
                Position(40.0, 12.0),
                Position(45.0, 30.0),
                Position(30.0, 45.0),
            ],
        ]
        .into_iter()
        .enumerate()
        {
            targets[5 + k].motion = Motion::Road(Road {
                waypoints,
                speed: 1.0 + k as f64,
                noise: 0.5,
            });
        }
    }
    SearchWorld {
        grid: Grid {
            width: 100,
            height: 100,
        },
        prior: 0.5,
        discs: vec![
            PriorDisc {
                center: Position(30.0, 70.0),
                radius: 12.0,
                probability: 0.6,
                growth: 0.0,
                target: None,
            },
            PriorDisc {
                center: Position(75.0, 30.0),
                radius: 12.0,
                probability: 0.6,
                growth: 0.0,
                target: None,
            },
        ],
        uavs: [(3.0, 3.0), (6.0, 3.0), (3.0, 6.0)]
            .iter()
            .map(|&(x, y)| UavStart {
                position: Position(x, y),
                heading: FRAC_PI_4,
            })
            .collect(),
        targets,
    }
}

fn parameters(horizon: usize, moving: bool) -> SearchParameters {
    if moving {
        SearchParameters {
            planning_horizon: horizon,
            max_turn: PI / 7.2,
            weights: vec![0.12, 0.15, 0.13, 0.17, 0.23, 0.2],
            tracking: Some(TrackingParameters::default()),
            ..SearchParameters::default()
        }
    } else {
        SearchParameters {
            planning_horizon: horizon,
            ..SearchParameters::default()
        }
    }
}

fn run(
    world: &SearchWorld,
    parameters: &SearchParameters,
    planner: PlannerKind,
) -> Vec<StepRecord> {
    let mut simulation = SearchSimulation::new(world, parameters, planner, SEED).unwrap();
    let records = simulation.run(STEPS);
    assert!(
        simulation
            .uavs()
            .iter()
            .all(|u| world.grid.contains(u.position))
    );
    records
}

fn thousand_steps(c: &mut Criterion) {
    for (group_name, moving) in [("search-static", false), ("search-moving", true)] {
        let world = world(moving);
        let mut group = c.benchmark_group(group_name);
        group
            .sample_size(10)
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(8));
        let random = run(&world, &parameters(3, moving), PlannerKind::Random);
        group.bench_function(BenchmarkId::new("random", 3), |b| {
            b.iter(|| {
                run(
                    black_box(&world),
                    &parameters(3, moving),
                    PlannerKind::Random,
                )
            })
        });
        for horizon in [3, 5] {
            let parameters = parameters(horizon, moving);
            // Check the answer once: after 1000 steps the tree is less uncertain than random
            // search (averaged over the second half, where moving targets keep it in motion).
            let tree = run(&world, &parameters, PlannerKind::Tree);
            let late = |r: &[StepRecord]| {
                r[r.len() / 2..]
                    .iter()
                    .map(|s| s.mean_uncertainty)
                    .sum::<f64>()
                    / (r.len() - r.len() / 2) as f64
            };
            assert!(
                late(&tree) < late(&random),
                "{group_name} N_p = {horizon}: tree {} against random {}",
                late(&tree),
                late(&random)
            );
            group.bench_function(BenchmarkId::new("tree", horizon), |b| {
                b.iter(|| run(black_box(&world), &parameters, PlannerKind::Tree))
            });
        }
        group.finish();
    }
}

criterion_group!(benches, thousand_steps);
criterion_main!(benches);
