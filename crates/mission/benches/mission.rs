//! Criterion benchmarks of the mission loop on the shipped scenarios: per replan after the
//! start, the cost map's time (visibility graph and Dijkstra) and the whole replan's time
//! (cost map, assignment, paths), with the cost map updated incrementally and from scratch.
//!
//! Group names follow `cargo xtask bench mission`: `mission-costmap` and `mission-replan`,
//! functions `incremental` and `scratch`, parameter = the scenario. Each iteration flies the
//! whole mission and reports, through `iter_custom`, the mean per-replan time of the phase it
//! measures, as the mission loop's own clocks measured it (the initial build is always from
//! scratch, so it is left out). Every benchmark checks once that both modes plan the same.
//! `mission-kill` times the planning behind the GUI's answer to a killed vehicle.

use std::path::Path;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use uavplan_mission::{
    CostMapMode, Event, MissionOptions, MissionReport, MissionState, ReplanSeconds, Scenario,
    TimedEvent, run_mission,
};

const SCENARIOS: [&str; 3] = ["fig2-4", "city-40", "fig5-4"];

fn load(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(format!("{name}.ron"));
    Scenario::load(&path).expect("shipped scenarios load")
}

fn fly(scenario: &Scenario, costmap: CostMapMode) -> MissionReport {
    let options = MissionOptions {
        costmap,
        ..MissionOptions::default()
    };
    run_mission(scenario, &options).expect("shipped scenarios fly")
}

/// The mean over the replans after the start of `phase`.
fn per_replan(report: &MissionReport, phase: Phase) -> Duration {
    let later = &report.replans[1..];
    let total: f64 = later.iter().map(|r| phase(&r.seconds)).sum();
    Duration::from_secs_f64(total / later.len().max(1) as f64)
}

/// A phase of a replan, as a function of its seconds.
type Phase = fn(&ReplanSeconds) -> f64;

fn bench(c: &mut Criterion) {
    let phases: [(&str, Phase); 2] = [
        ("mission-costmap", ReplanSeconds::cost_map),
        ("mission-replan", ReplanSeconds::total),
    ];
    for (group_name, phase) in phases {
        let mut group = c.benchmark_group(group_name);
        group.sample_size(10);
        group.measurement_time(Duration::from_secs(5));
        for name in SCENARIOS {
            let scenario = load(name);
            let assignments = |r: &MissionReport| -> Vec<_> {
                r.replans.iter().map(|r| r.assignment.clone()).collect()
            };
            assert_eq!(
                assignments(&fly(&scenario, CostMapMode::Incremental)),
                assignments(&fly(&scenario, CostMapMode::Scratch)),
                "{name}: both modes plan the same"
            );
            for (function, mode) in [
                ("incremental", CostMapMode::Incremental),
                ("scratch", CostMapMode::Scratch),
            ] {
                group.bench_function(BenchmarkId::new(function, name), |b| {
                    b.iter_custom(|iterations| {
                        (0..iterations)
                            .map(|_| per_replan(&fly(&scenario, mode), phase))
                            .sum()
                    });
                });
            }
        }
        group.finish();
    }
}

/// The planning behind the GUI's answer to a killed vehicle (`crates/gui`, `POST /api/run`
/// with `until`): a vehicle of fig5-4 is lost a second after the middle moment of the
/// mission, and the mission is flown through the kill's replan, either resumed from the state
/// the server kept (`resume`) or from the start (`from-start`, what a server without kept
/// states does). Group `mission-kill`.
fn bench_kill(c: &mut Criterion) {
    let scenario = load("fig5-4");
    let options = MissionOptions::default();
    let mut kept = MissionState::start(&scenario, &options).expect("fig5-4 starts");
    let moments = {
        let mut probe = kept.clone();
        let mut n = 0;
        while probe.step().expect("fig5-4 flies") {
            n += 1;
        }
        n
    };
    for _ in 0..moments / 2 {
        kept.step().expect("fig5-4 flies");
    }
    let vehicle = kept.live_vehicles()[0];
    let kill = TimedEvent {
        time: kept.now() + 1.0,
        event: Event::VehicleLost(vehicle),
    };
    let time = kill.time;
    let through_the_kill = |mut state: MissionState| {
        state
            .add_event(kill.clone())
            .expect("the kill is after the state");
        while state.next_moment().is_some_and(|t| t <= time) {
            state.step().expect("fig5-4 flies");
        }
        let last = state.replans().last().expect("replans").trigger.clone();
        assert_eq!(last, format!("VehicleLost({vehicle})"));
        state
    };
    let start = MissionState::start(&scenario, &options).expect("fig5-4 starts");
    let mut group = c.benchmark_group("mission-kill");
    group.sample_size(10);
    group.bench_function(BenchmarkId::new("resume", "fig5-4"), |b| {
        b.iter(|| through_the_kill(kept.clone()));
    });
    group.bench_function(BenchmarkId::new("from-start", "fig5-4"), |b| {
        b.iter(|| through_the_kill(start.clone()));
    });
    group.finish();
}

criterion_group!(benches, bench, bench_kill);
criterion_main!(benches);
