//! Criterion benchmarks of the task assignment: the full RHTA of `scenarios/fig2-4.ron`
//! (4 vehicles, 17 targets, m = 2; goal < 0.2 s) and `scenarios/fig5-4.ron` (8 vehicles,
//! 26 targets, timing constraints, m = 2; goal < 1 s), the first horizon's petal
//! enumeration, and the exact baseline on a random 3-vehicle, 7-target instance with time
//! windows.
//!
//! Group `rhta`, functions `plan_m2`, `petals_m2`, `exact`, parameter = instance. Every
//! benchmark checks its answer (a feasible schedule, every servable target assigned, RHTA
//! no better than exact) before it is timed.

mod scenario_file;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use uavplan_rhta::{
    PetalSet, Problem, RandomInstanceParams, RhtaOptions, SolveStatus, exact, plan,
    random_instance, verify,
};

fn scenario(name: &str) -> Problem {
    scenario_file::load(&format!(
        "{}/../../scenarios/{name}.ron",
        env!("CARGO_MANIFEST_DIR")
    ))
}

fn check_plan(name: &str, problem: &Problem, options: &RhtaOptions) {
    let assignment = plan(problem, options).unwrap();
    let problems = verify(problem, &assignment);
    assert!(problems.is_empty(), "{name}: {problems:#?}");
    assert!(
        assignment
            .unassigned
            .iter()
            .all(|u| problem.unservable().iter().any(|s| s.0 == u.id)),
        "{name}: servable targets left out: {:?}",
        assignment.unassigned
    );
}

fn rhta(c: &mut Criterion) {
    let mut group = c.benchmark_group("rhta");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    let options = RhtaOptions::default();
    for name in ["fig2-4", "fig5-4"] {
        let problem = scenario(name);
        check_plan(name, &problem, &options);
        group.bench_with_input(BenchmarkId::new("plan_m2", name), &problem, |b, p| {
            b.iter(|| plan(black_box(p), &options).unwrap())
        });
        group.bench_with_input(BenchmarkId::new("petals_m2", name), &problem, |b, p| {
            b.iter(|| PetalSet::initial(black_box(p), &options).unwrap())
        });
    }
    // Windows but no "after" constraints: with them the exact MILP needs many timing-cut
    // rounds and may not finish (docs/rhta.md), and this check needs the proven optimum, so
    // it runs without a time limit; only the timed runs below keep it.
    let small = random_instance(&RandomInstanceParams {
        vehicles: 3,
        targets: 7,
        obstacles: 5,
        kinds: 1,
        windows: 0.3,
        after: 0,
        seed: 2004,
    })
    .problem()
    .unwrap();
    let unlimited = RhtaOptions {
        time_limit: None,
        ..options
    };
    let best = exact(&small, &unlimited).unwrap();
    assert!(best.solves.iter().all(|s| s.status == SolveStatus::Optimal));
    assert!(verify(&small, &best).is_empty());
    assert!(plan(&small, &options).unwrap().score <= best.score * (1.0 + 1e-9));
    group.bench_with_input(BenchmarkId::new("exact", "random-3x7"), &small, |b, p| {
        b.iter(|| exact(black_box(p), &options).unwrap())
    });
    group.finish();
}

criterion_group!(benches, rhta);
criterion_main!(benches);
