//! Criterion benchmarks of the robust planners on the random graphs of thesis sec. 3.6.3:
//! nominal Dijkstra against ARSP from 50 to 300 nodes (Fig. 3-10), Bertsimas-Sim at 200
//! nodes, RDSP on HiGHS at 50, 110 and 200 nodes beside ARSP (Fig. 3-9), and the Monte Carlo
//! evaluation of Table 3.2.
//!
//! Group names follow `cargo xtask bench robust`: `robust-<what>`, functions `dijkstra`,
//! `arsp`, `bertsimas_sim`, `lee_kwon`, `pruned`, `rdsp`, `evaluate_paths`, parameter = node
//! count.
//! Every benchmark checks its answer once before it is timed.

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use uavplan_robust_path::generators::{Thesis36Params, thesis_3_6};
use uavplan_robust_path::{
    MilpOptions, MilpStatus, RobustProblem, arsp, bertsimas_sim, bertsimas_sim_lee_kwon,
    bertsimas_sim_pruned, evaluate_paths, nominal_path, nominal_tree, path_stats, rdsp,
    robust_deviation,
};

const SEED: u64 = 2004;
/// The thesis's alpha and Gamma (sec. 3.6.3).
const ALPHA: f64 = 3.0;
const GAMMA: f64 = 8.0;

fn problem(nodes: usize) -> RobustProblem {
    thesis_3_6(&Thesis36Params::new(nodes, SEED)).expect("valid parameters")
}

/// A group for the slower planners: 10 samples, 0.5 s of warm-up, 3 s of measurement.
fn slow_group<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    group
}

/// Times ARSP with [`ALPHA`] on `problem`, the baseline every group is read against.
fn bench_arsp(group: &mut BenchmarkGroup<'_, WallTime>, nodes: usize, problem: &RobustProblem) {
    group.bench_with_input(BenchmarkId::new("arsp", nodes), problem, |b, p| {
        b.iter(|| arsp(black_box(p.graph()), p.goal(), ALPHA).unwrap())
    });
}

fn arsp_against_dijkstra(c: &mut Criterion) {
    let mut group = c.benchmark_group("robust-arsp");
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for nodes in [50, 100, 150, 200, 250, 300] {
        let problem = problem(nodes);
        let (graph, origin, goal) = (problem.graph(), problem.origin(), problem.goal());
        // ARSP with alpha = 0 is nominal Dijkstra, and its labels are the path's moments.
        let nominal = nominal_tree(graph, goal).unwrap();
        let zero = arsp(graph, goal, 0.0).unwrap();
        assert_eq!(zero.tree(), &nominal);
        let route = arsp(graph, goal, ALPHA)
            .unwrap()
            .route_from(origin)
            .unwrap();
        let stats = path_stats(graph, &route.path);
        assert_eq!((stats.mean, stats.variance), (route.mean, route.variance));
        assert!((route.objective - (route.mean + ALPHA * route.variance)).abs() < 1e-9);

        group.bench_with_input(BenchmarkId::new("dijkstra", nodes), &problem, |b, p| {
            b.iter(|| nominal_tree(black_box(p.graph()), p.goal()).unwrap())
        });
        bench_arsp(&mut group, nodes, &problem);
    }
    group.finish();
}

fn bertsimas_sim_at_200(c: &mut Criterion) {
    let mut group = slow_group(c, "robust-bertsimas_sim");
    let nodes = 200;
    let problem = problem(nodes);
    let (graph, origin, goal) = (problem.graph(), problem.origin(), problem.goal());
    let full = bertsimas_sim(graph, origin, goal, GAMMA).unwrap().unwrap();
    let reduced = bertsimas_sim_lee_kwon(graph, origin, goal, GAMMA)
        .unwrap()
        .unwrap();
    let pruned = bertsimas_sim_pruned(graph, origin, goal, GAMMA)
        .unwrap()
        .unwrap();
    assert!((full.objective - reduced.objective).abs() < 1e-9);
    assert!((full.objective - pruned.objective).abs() < 1e-9);
    assert!(reduced.subproblems < full.subproblems);
    assert!(pruned.subproblems < reduced.subproblems);
    group.bench_with_input(
        BenchmarkId::new("bertsimas_sim", nodes),
        &problem,
        |b, p| b.iter(|| bertsimas_sim(black_box(p.graph()), p.origin(), p.goal(), GAMMA).unwrap()),
    );
    group.bench_with_input(BenchmarkId::new("lee_kwon", nodes), &problem, |b, p| {
        b.iter(|| {
            bertsimas_sim_lee_kwon(black_box(p.graph()), p.origin(), p.goal(), GAMMA).unwrap()
        })
    });
    group.bench_with_input(BenchmarkId::new("pruned", nodes), &problem, |b, p| {
        b.iter(|| bertsimas_sim_pruned(black_box(p.graph()), p.origin(), p.goal(), GAMMA).unwrap())
    });
    bench_arsp(&mut group, nodes, &problem);
    group.finish();
}

fn rdsp_small(c: &mut Criterion) {
    let mut group = slow_group(c, "robust-rdsp");
    let options = MilpOptions::default();
    for nodes in [50, 110, 200] {
        let problem = problem(nodes);
        let (graph, origin, goal) = (problem.graph(), problem.origin(), problem.goal());
        let route = rdsp(graph, origin, goal, &options).unwrap();
        assert_eq!(route.status, MilpStatus::Optimal);
        // No path regrets less than the minimax-regret path; the nominal one is no better.
        let nominal = nominal_path(graph, origin, goal).unwrap().unwrap();
        assert!(route.objective.unwrap() <= robust_deviation(graph, &nominal) + 1e-9);
        group.bench_with_input(BenchmarkId::new("rdsp", nodes), &problem, |b, p| {
            b.iter(|| rdsp(black_box(p.graph()), p.origin(), p.goal(), &options).unwrap())
        });
        // ARSP on the same graph, for the RDSP / ARSP ratio the thesis quotes.
        bench_arsp(&mut group, nodes, &problem);
    }
    group.finish();
}

fn monte_carlo_at_200(c: &mut Criterion) {
    let mut group = slow_group(c, "robust-monte_carlo");
    let nodes = 200;
    let problem = problem(nodes);
    let (graph, origin, goal) = (problem.graph(), problem.origin(), problem.goal());
    let paths = vec![
        nominal_path(graph, origin, goal).unwrap().unwrap(),
        arsp(graph, goal, ALPHA).unwrap().path_from(origin).unwrap(),
    ];
    let costs = evaluate_paths(graph, &paths, 2000, SEED).unwrap();
    for (path, cost) in paths.iter().zip(&costs) {
        // 2000 uniform sums: the sample mean is within 5 standard errors of the true mean.
        let stats = path_stats(graph, path);
        assert!((cost.mean - stats.mean).abs() < 5.0 * stats.sigma() / 2000f64.sqrt() + 1e-12);
    }
    group.bench_with_input(
        BenchmarkId::new("evaluate_paths", nodes),
        &paths,
        |b, paths| b.iter(|| evaluate_paths(black_box(graph), paths, 2000, SEED).unwrap()),
    );
    group.finish();
}

criterion_group!(
    benches,
    arsp_against_dijkstra,
    bertsimas_sim_at_200,
    rdsp_small,
    monte_carlo_at_200
);
criterion_main!(benches);
