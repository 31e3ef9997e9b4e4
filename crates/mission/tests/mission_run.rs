//! The mission loop end to end: the shipped dynamic scenario, the fault cases of the issue
//! (lost vehicles, all vehicles lost, unreachable targets, an obstacle over a vehicle), the
//! timing and capability constraints at the flown visit times, robust planning, and a
//! property test over random missions.

use std::collections::BTreeMap;
use std::path::Path;

mod common;

use common::shipped;
use proptest::prelude::*;
use uavplan_mission::{
    Assigner, CostMapMode, Event, MissionEnd, MissionOptions, MissionReport, Position, Scenario,
    run_mission,
};
use uavplan_rhta::SolveStatus;

fn parse(text: &str) -> Scenario {
    Scenario::from_ron_str(text, "test.ron").unwrap()
}

fn run(scenario: &Scenario) -> MissionReport {
    run_mission(scenario, &MissionOptions::default()).unwrap()
}

fn with_mode(scenario: &Scenario, costmap: CostMapMode) -> MissionReport {
    let options = MissionOptions {
        costmap,
        ..MissionOptions::default()
    };
    run_mission(scenario, &options).unwrap()
}

#[test]
fn fig2_4_flies_the_thesis_story_the_same_way_incrementally_and_from_scratch() {
    let scenario = shipped("fig2-4.ron");
    let incremental = with_mode(&scenario, CostMapMode::Incremental);
    let scratch = with_mode(&scenario, CostMapMode::Scratch);
    assert_eq!(incremental.untimed(), scratch.untimed());
    assert_eq!(
        incremental.untimed(),
        run(&scenario).untimed(),
        "deterministic"
    );

    let triggers: Vec<&str> = incremental
        .replans
        .iter()
        .map(|r| r.trigger.as_str())
        .collect();
    assert_eq!(
        triggers,
        [
            "start",
            "VehicleLost(2)",
            "RemoveTarget(8), PopUpTarget(9), RemoveTarget(10), PopUpTarget(11)",
            "PopUpTarget(14), PopUpTarget(15)",
            "PopUpTarget(16)",
            "PopUpTarget(17)",
        ]
    );
    // Vehicle 2 is gone from every plan after it is lost; its targets went to others.
    let before = &incremental.replans[0].assignment;
    let after = &incremental.replans[1].assignment;
    assert!(after.get(&2).is_none());
    for target in &before[&2] {
        assert!(after.values().any(|targets| targets.contains(target)));
    }
    // Every target that stays in the scenario is visited once; 8 and 10 moved away.
    let mut visited: Vec<u32> = incremental.visited.iter().map(|v| v.target).collect();
    visited.sort_unstable();
    assert_eq!(
        visited,
        [1, 2, 3, 4, 5, 6, 7, 9, 11, 12, 13, 14, 15, 16, 17]
    );
    assert!(incremental.unassigned.is_empty());
    assert_eq!(incremental.end, MissionEnd::Complete);
    assert!(incremental.visited.iter().all(|v| v.vehicle != 2));
}

#[test]
fn visits_follow_the_flight_at_the_vehicles_speed() {
    let scenario = parse(
        r#"(
        name: "straight",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (0.0, 0.0), speed: 2.0)],
        targets: [(id: 1, position: (30.0, 40.0), value: 10.0), (id: 2, position: (30.0, 100.0), value: 10.0)],
    )"#,
    );
    let report = run(&scenario);
    let times: Vec<(u32, f64)> = report.visited.iter().map(|v| (v.target, v.time)).collect();
    assert_eq!(times, [(1, 25.0), (2, 55.0)]);
    let trajectory = &report.trajectories[0].points;
    assert_eq!(
        trajectory.first().unwrap().1,
        uavplan_mission::Position(0.0, 0.0)
    );
    assert_eq!(
        trajectory.last().unwrap(),
        &(55.0, uavplan_mission::Position(30.0, 100.0))
    );
}

#[test]
fn a_lost_vehicle_gives_its_targets_back_to_the_pool() {
    let scenario = parse(
        r#"(
        name: "lost",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (10.0, 0.0), speed: 1.0), (id: 2, position: (90.0, 0.0), speed: 1.0)],
        targets: [(id: 1, position: (10.0, 50.0), value: 10.0), (id: 2, position: (90.0, 50.0), value: 10.0)],
        events: [(time: 10.0, event: VehicleLost(2))],
    )"#,
    );
    let report = run(&scenario);
    assert_eq!(report.replans[0].assignment[&2], [2]);
    assert_eq!(
        report.replans[1].assignment.keys().collect::<Vec<_>>(),
        [&1]
    );
    assert_eq!(report.visited.len(), 2);
    assert!(report.visited.iter().all(|v| v.vehicle == 1));
    assert_eq!(report.lost.len(), 1);
    assert_eq!((report.lost[0].vehicle, report.lost[0].time), (2, 10.0));
    // The lost vehicle's trajectory ends where it was lost, 10 m up.
    let lost = report.trajectories.iter().find(|t| t.vehicle == 2).unwrap();
    assert_eq!(
        lost.points.last().unwrap(),
        &(10.0, uavplan_mission::Position(90.0, 10.0))
    );
}

/// Events that change nothing the plan knows (a target removed after its visit, a vehicle
/// lost after a popped-up obstacle took it: what validation cannot foresee)
/// replanned as if the world had changed.
#[test]
fn events_that_change_nothing_do_not_replan() {
    let scenario = parse(
        r#"(
        name: "no-op events",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (10.0, 0.0), speed: 1.0), (id: 2, position: (90.0, 5.0), speed: 0.1)],
        targets: [(id: 1, position: (10.0, 20.0), value: 10.0), (id: 2, position: (90.0, 80.0), value: 10.0)],
        events: [
            (time: 5.0, event: PopUpObstacle((id: 1, vertices: [(80.0, 0.2), (99.0, 0.2), (99.0, 10.0), (80.0, 10.0)]))),
            (time: 6.0, event: VehicleLost(2)),
            (time: 30.0, event: RemoveTarget(1)),
        ],
    )"#,
    );
    let report = run(&scenario);
    let triggers: Vec<(f64, &str)> = report
        .replans
        .iter()
        .map(|r| (r.time, r.trigger.as_str()))
        .collect();
    assert_eq!(triggers, [(0.0, "start"), (5.0, "PopUpObstacle(1)")]);
    assert_eq!(report.lost.len(), 1, "{:?}", report.lost);
    assert_eq!(report.visited.len(), 2);
    assert!(
        report
            .visited
            .iter()
            .any(|v| v.target == 1 && v.time < 30.0)
    );
    assert!(report.removed.is_empty(), "target 1 was visited at t=20");
}

#[test]
fn losing_every_vehicle_ends_the_mission_with_a_report() {
    let scenario = parse(
        r#"(
        name: "all lost",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (10.0, 0.0), speed: 1.0)],
        targets: [(id: 1, position: (10.0, 50.0), value: 10.0), (id: 2, position: (90.0, 50.0), value: 10.0)],
        events: [(time: 10.0, event: VehicleLost(1)), (time: 20.0, event: RemoveTarget(2))],
    )"#,
    );
    let report = run(&scenario);
    assert_eq!(report.end, MissionEnd::AllVehiclesLost);
    // It ends with the loss: the removal at 20 s never happens (it said 20 s, and still
    // listed target 2 as lost with the vehicles).
    assert_eq!(report.end_time, 10.0);
    assert!(report.visited.is_empty());
    assert!(report.removed.is_empty());
    let unassigned: Vec<u32> = report.unassigned.iter().map(|u| u.target).collect();
    assert_eq!(unassigned, [1, 2]);
    assert_eq!(report.replans.len(), 1, "no replan without a vehicle");
}

/// A mission without a vehicle ends at its start, before any event.
#[test]
fn a_mission_without_vehicles_ends_at_its_start() {
    let report = run(&parse(
        r#"(
        name: "nobody",
        world: (min: (0.0, 0.0), max: (10.0, 10.0)),
        vehicles: [],
        targets: [(id: 1, position: (5.0, 5.0), value: 1.0)],
        events: [(time: 3.0, event: PopUpTarget((id: 2, position: (6.0, 6.0), value: 1.0)))],
    )"#,
    ));
    assert_eq!(report.end_time, 0.0);
    let unassigned: Vec<u32> = report.unassigned.iter().map(|u| u.target).collect();
    assert_eq!(unassigned, [1]);
}

#[test]
fn an_unreachable_target_is_reported_unassigned_and_the_rest_is_flown() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../cli/tests/data/walled-in.ron"),
    )
    .unwrap();
    let report = run(&parse(&text));
    assert_eq!(report.visited.len(), 1);
    assert_eq!(report.visited[0].target, 1);
    assert_eq!(report.unassigned.len(), 1);
    assert_eq!(report.unassigned[0].target, 2);
    assert_eq!(
        report.unassigned[0].reason.to_string(),
        "no allowed vehicle can reach it"
    );
}

/// A wall across the world between a vehicle and a target, from `bottom` to `top`.
fn across_the_world(bottom: f64, top: f64, popped_up: bool) -> Scenario {
    let wall = format!(
        "(id: 1, vertices: [(45.0, {bottom}), (55.0, {bottom}), (55.0, {top}), (45.0, {top})])"
    );
    let (obstacles, events) = if popped_up {
        (
            String::new(),
            format!("(time: 5.0, event: PopUpObstacle({wall}))"),
        )
    } else {
        (wall, String::new())
    };
    parse(&format!(
        r#"(
        name: "across",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (10.0, 50.0), speed: 1.0)],
        targets: [(id: 1, position: (90.0, 50.0), value: 100.0)],
        obstacles: [{obstacles}],
        events: [{events}],
    )"#
    ))
}

#[test]
fn a_wall_reaching_past_the_border_closes_the_world_and_one_on_it_leaves_a_seam() {
    for popped_up in [false, true] {
        for mode in [CostMapMode::Incremental, CostMapMode::Scratch] {
            // Past the border: no way round (it went round outside the world, or along it).
            let report = with_mode(&across_the_world(-5.0, 105.0, popped_up), mode);
            assert!(report.visited.is_empty(), "{popped_up} {mode:?}");
            assert_eq!(report.unassigned.len(), 1);
            assert_eq!(
                report.unassigned[0].reason.to_string(),
                "no allowed vehicle can reach it"
            );
            // On the border: the border is a seam, as between two touching obstacles.
            let report = with_mode(&across_the_world(0.0, 100.0, popped_up), mode);
            assert_eq!(report.visited.len(), 1, "{popped_up} {mode:?}");
            let route = &report.replans.last().unwrap().routes[0];
            assert!(
                route
                    .waypoints
                    .iter()
                    .all(|p| (0.0..=100.0).contains(&p.0) && (0.0..=100.0).contains(&p.1)),
                "{:?}",
                route.waypoints
            );
        }
    }
}

#[test]
fn the_way_round_a_no_fly_disc_across_the_border_stays_in_the_world() {
    // Over the top of the disc, outside the world, is 89.53 m; under it, 91.55 m.
    let report = run(&parse(
        r#"(
        name: "disc at the border",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (10.0, 100.0), speed: 1.0)],
        targets: [(id: 1, position: (90.0, 100.0), value: 100.0)],
        sam_sites: [(id: 5, position: (50.0, 99.0), radius: 20.0, risk: NoFly)],
    )"#,
    ));
    let route = &report.replans[0].routes[0];
    assert!(
        route.waypoints.iter().all(|p| p.1 <= 100.0),
        "{:?}",
        route.waypoints
    );
    assert!((report.visited[0].time - 91.549).abs() < 1e-3);
}

#[test]
fn an_obstacle_that_pops_up_over_a_vehicle_takes_it() {
    let scenario = parse(
        r#"(
        name: "covered",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (10.0, 0.0), speed: 1.0), (id: 2, position: (90.0, 0.0), speed: 1.0)],
        targets: [(id: 1, position: (10.0, 90.0), value: 10.0)],
        events: [(time: 20.0, event: PopUpObstacle((id: 1, vertices: [(0.0, 15.0), (20.0, 15.0), (20.0, 30.0), (0.0, 30.0)])))],
    )"#,
    );
    let report = run(&scenario);
    assert_eq!(report.lost.len(), 1);
    assert_eq!(report.lost[0].vehicle, 1);
    assert_eq!(report.lost[0].cause, "inside obstacle 1 when it popped up");
    assert_eq!(report.visited.len(), 1);
    assert_eq!(report.visited[0].vehicle, 2);
}

#[test]
fn an_obstacle_that_pops_up_where_a_vehicle_was_at_the_last_replan_is_no_fault() {
    // The cost map still held the vehicle at its start, (10, 10), when the obstacle popped
    // up over it there at t = 20: the incremental update refused the obstacle ("vehicle 1
    // lies inside obstacle 1") although the vehicle was 20 m away by then.
    let scenario = parse(
        r#"(
        name: "where it was",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (10.0, 10.0), speed: 1.0)],
        targets: [(id: 1, position: (90.0, 10.0), value: 100.0)],
        events: [(time: 20.0, event: PopUpObstacle((id: 1, vertices: [(5.0, 5.0), (15.0, 5.0), (15.0, 15.0), (5.0, 15.0)])))],
    )"#,
    );
    let incremental = with_mode(&scenario, CostMapMode::Incremental);
    assert_eq!(
        incremental.untimed(),
        with_mode(&scenario, CostMapMode::Scratch).untimed()
    );
    assert!(incremental.lost.is_empty());
    assert_eq!(incremental.visited.len(), 1);
    assert_eq!(incremental.visited[0].time, 80.0);
}

#[test]
fn a_moment_that_removes_an_obstacle_and_moves_a_vehicle_into_its_room_replans() {
    // At t = 5 obstacle 2 pops up, obstacle 1 goes, and vehicle 1 is moved to (50, 50),
    // inside obstacle 1's square. The moves went into the cost map before the pop-up, while
    // obstacle 1 was still there ("vehicle 1 at (50, 50) lies inside obstacle 1").
    let moment = |pop_up: &str| {
        parse(&format!(
            r#"(
            name: "room",
            world: (min: (0.0, 0.0), max: (100.0, 100.0)),
            vehicles: [(id: 1, position: (10.0, 10.0), speed: 1.0)],
            targets: [(id: 1, position: (90.0, 90.0), value: 100.0)],
            obstacles: [(id: 1, vertices: [(40.0, 40.0), (60.0, 40.0), (60.0, 60.0), (40.0, 60.0)])],
            events: [
                (time: 5.0, event: PopUpObstacle((id: 2, vertices: {pop_up}))),
                (time: 5.0, event: RemoveObstacle(1)),
                (time: 5.0, event: VehicleMoved(id: 1, position: (50.0, 50.0))),
            ],
        )"#
        ))
    };
    // The pop-up elsewhere, then over where the vehicle was at the start: then no order of
    // the changes suits the graph, and the replan rebuilds it.
    for pop_up in [
        "[(70.0, 10.0), (80.0, 10.0), (80.0, 20.0), (70.0, 20.0)]",
        "[(5.0, 5.0), (12.0, 5.0), (12.0, 12.0), (5.0, 12.0)]",
    ] {
        let scenario = moment(pop_up);
        let incremental = with_mode(&scenario, CostMapMode::Incremental);
        assert_eq!(
            incremental.untimed(),
            with_mode(&scenario, CostMapMode::Scratch).untimed(),
            "{pop_up}"
        );
        assert!(incremental.lost.is_empty(), "{pop_up}");
        assert_eq!(incremental.visited.len(), 1, "{pop_up}");
    }
}

#[test]
fn a_vehicle_flying_along_an_obstacle_side_replans_anywhere_on_it() {
    // The leg from (20, 20) to (80, 31) is the triangle's side. A replan in mid-leg put the
    // vehicle at the point interpolated on it, which for most times rounds a hair inside
    // the triangle: the cost map refused it ("vehicle 1 lies inside obstacle 1").
    for time in (1..=45).step_by(2) {
        let scenario = parse(&format!(
            r#"(
            name: "along a side",
            world: (min: (0.0, 0.0), max: (100.0, 100.0)),
            vehicles: [(id: 1, position: (20.0, 20.0), speed: 1.0)],
            targets: [(id: 1, position: (80.0, 31.0), value: 100.0)],
            obstacles: [(id: 1, vertices: [(20.0, 20.0), (80.0, 31.0), (50.0, 80.0)])],
            events: [(time: {time}.0, event: PopUpTarget((id: 2, position: (5.0, 95.0), value: 100.0)))],
        )"#
        ));
        for mode in [CostMapMode::Incremental, CostMapMode::Scratch] {
            let report = run_mission(
                &scenario,
                &MissionOptions {
                    costmap: mode,
                    ..MissionOptions::default()
                },
            )
            .unwrap_or_else(|e| panic!("event at t = {time}, {mode:?}: {e}"));
            assert_eq!(report.visited.len(), 2, "t = {time}");
        }
    }
    // A side popping up along the vehicle's flight line is under the vehicle, not over it.
    let scenario = parse(
        r#"(
        name: "a side pops up under it",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (10.0, 10.0), speed: 1.0)],
        targets: [(id: 1, position: (50.0, 90.0), value: 100.0)],
        events: [(time: 6.0, event: PopUpObstacle((id: 1, vertices: [(10.0, 10.0), (50.0, 90.0), (0.0, 90.0)])))],
    )"#,
    );
    let report = run(&scenario);
    assert!(report.lost.is_empty(), "{:?}", report.lost);
    assert_eq!(report.visited.len(), 1);
}

#[test]
fn a_vehicle_flying_a_seam_two_obstacles_share_replans_and_survives_a_pop_up() {
    // The side (84, 37)-(50, 93) is shared by two triangles: a zero-width seam a path may
    // follow. No point within rounding of a point in mid-seam is outside both, so a replan
    // there was refused ("vehicle 1 lies inside obstacle 1"), and a triangle popping up on
    // the other side of the side a vehicle flies along took it for lost. The vehicle now
    // stays where its flight along the seam began and flies it again.
    let seam = |time: u32, obstacles: &str, event: &str| {
        parse(&format!(
            r#"(
            name: "seam",
            world: (min: (0.0, 0.0), max: (100.0, 100.0)),
            vehicles: [(id: 1, position: (84.0, 37.0), speed: 1.0)],
            targets: [(id: 1, position: (50.0, 93.0), value: 100.0)],
            obstacles: [{obstacles}],
            events: [(time: {time}.0, event: {event})],
        )"#
        ))
    };
    let first = "(id: 1, vertices: [(84.0, 37.0), (50.0, 93.0), (88.0, 72.0)])";
    let second = "(id: 2, vertices: [(84.0, 37.0), (50.0, 93.0), (46.0, 58.0)])";
    let side = (34f64.powi(2) + 56f64.powi(2)).sqrt();
    for time in (1..=61).step_by(4) {
        let replan = seam(
            time,
            &format!("{first}, {second}"),
            "PopUpTarget((id: 2, position: (10.0, 10.0), value: 100.0))",
        );
        for mode in [CostMapMode::Incremental, CostMapMode::Scratch] {
            let report = with_mode(&replan, mode);
            assert_eq!(report.visited.len(), 2, "t = {time}, {mode:?}");
        }
        let pop_up = seam(time, first, &format!("PopUpObstacle({second})"));
        let report = run(&pop_up);
        assert!(report.lost.is_empty(), "t = {time}: {:?}", report.lost);
        // The side again from where the flight along it began: at most the time flown.
        let visit = report.visited[0].time;
        assert!(
            visit >= side - 1e-9 && visit <= side + f64::from(time) + 1e-9,
            "t = {time}: {visit}"
        );
    }
}

#[test]
fn windows_after_constraints_and_kinds_hold_at_the_flown_visits() {
    let scenario = parse(
        r#"(
        name: "timing",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [
            (id: 1, position: (0.0, 0.0), speed: 1.0),
            (id: 2, position: (100.0, 0.0), speed: 1.0, kind: "strike"),
        ],
        targets: [
            (id: 1, position: (0.0, 50.0), value: 10.0),
            (id: 2, position: (100.0, 20.0), value: 10.0, kinds: ["strike"], after: [(target: 1, gap: 40.0)]),
            (id: 3, position: (50.0, 50.0), value: 10.0, window: Some((open: 120.0, close: 400.0))),
        ],
    )"#,
    );
    let report = run(&scenario);
    let at: BTreeMap<u32, (u32, f64)> = report
        .visited
        .iter()
        .map(|v| (v.target, (v.vehicle, v.time)))
        .collect();
    assert_eq!(at.len(), 3);
    // Target 2 waits for target 1 (visited at 50 s) plus 40 s, by the strike vehicle.
    assert_eq!(at[&1].1, 50.0);
    assert_eq!(at[&2], (2, 90.0));
    assert!(at[&3].1 >= 120.0 && at[&3].1 <= 400.0);
}

#[test]
fn a_visited_predecessor_opens_the_window_of_its_follower_at_a_replan() {
    // Target 2 must wait 100 s after target 1; a replan after target 1's visit must carry
    // the constraint as a window opening at 10 + 100.
    let scenario = parse(
        r#"(
        name: "replan after visit",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (0.0, 0.0), speed: 1.0)],
        targets: [
            (id: 1, position: (0.0, 10.0), value: 10.0),
            (id: 2, position: (0.0, 20.0), value: 10.0, after: [(target: 1, gap: 100.0)]),
        ],
        events: [(time: 30.0, event: PopUpTarget((id: 3, position: (50.0, 10.0), value: 1.0)))],
    )"#,
    );
    let report = run(&scenario);
    let target_2 = report.visited.iter().find(|v| v.target == 2).unwrap();
    assert!(target_2.time >= 110.0, "{report:#?}");
    assert_eq!(report.visited.len(), 3);
}

#[test]
fn a_target_that_must_follow_one_not_found_yet_waits_for_it() {
    let scenario = parse(
        r#"(
        name: "waits",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (0.0, 0.0), speed: 1.0)],
        targets: [(id: 1, position: (0.0, 10.0), value: 10.0, after: [(target: 2, gap: 5.0)])],
        events: [(time: 30.0, event: PopUpTarget((id: 2, position: (0.0, 40.0), value: 1.0)))],
    )"#,
    );
    let report = run(&scenario);
    assert!(report.replans[0].assignment[&1].is_empty());
    assert_eq!(report.replans[0].unassigned[0].target, 1);
    assert_eq!(
        report.replans[0].unassigned[0].reason.to_string(),
        "it must follow target 2, which is not found yet"
    );
    let order: Vec<u32> = report.visited.iter().map(|v| v.target).collect();
    assert_eq!(order, [2, 1]);
}

/// Who a report left out, and why, as codes with their predecessor.
fn left_out_at(report: &MissionReport, replan: usize) -> Vec<(u32, &'static str, Option<u32>)> {
    report.replans[replan]
        .unassigned
        .iter()
        .map(|u| (u.target, u.reason.code(), u.reason.predecessor()))
        .collect()
}

/// Target 2 must come 100 s after target 1 and close at 120; target 1 is visited at 50, so
/// 2 cannot be made. At the replan of t = 60 its window became the instant 150, which a
/// vehicle can wait for: one was sent, missed it, and target 3, which must follow 2, was
/// then visited without it.
#[test]
fn a_window_a_predecessors_gap_closes_is_left_out_with_its_followers() {
    let scenario = parse(
        r#"(
        name: "closed by the gap",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [
            (id: 1, position: (0.0, 0.0), speed: 1.0),
            (id: 2, position: (0.0, 100.0), speed: 1.0),
            (id: 3, position: (100.0, 0.0), speed: 1.0),
        ],
        targets: [
            (id: 1, position: (0.0, 50.0), value: 100.0),
            (id: 2, position: (50.0, 50.0), value: 100.0, after: [(target: 1, gap: 100.0)],
             window: Some((open: 0.0, close: 120.0))),
            (id: 3, position: (100.0, 50.0), value: 100.0, after: [(target: 2, gap: 0.0)]),
            (id: 4, position: (100.0, 100.0), value: 100.0),
        ],
        events: [(time: 60.0, event: PopUpTarget((id: 5, position: (90.0, 0.0), value: 1.0)))],
    )"#,
    );
    let report = run(&scenario);
    let expected = [
        (2, "window_impossible", None),
        (3, "predecessor_unservable", Some(2)),
    ];
    assert_eq!(left_out_at(&report, 0), expected);
    assert_eq!(left_out_at(&report, 1), expected);
    let visited: Vec<u32> = report.visited.iter().map(|v| v.target).collect();
    assert!(
        !visited.contains(&2) && !visited.contains(&3),
        "{visited:?}"
    );
}

/// Target 2 must follow target 1, which waits for target 7 (not found until t = 200): 2 was
/// planned without its "after", flown to at once, and its vehicle waited there for 1 until
/// the replan, missing target 3's window.
#[test]
fn a_follower_of_a_target_that_waits_waits_too() {
    let scenario = parse(
        r#"(
        name: "waits in a chain",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (0.0, 0.0), speed: 1.0)],
        targets: [
            (id: 1, position: (0.0, 50.0), value: 100.0, after: [(target: 7, gap: 5.0)]),
            (id: 2, position: (10.0, 50.0), value: 100.0, after: [(target: 1, gap: 5.0)]),
            (id: 3, position: (60.0, 50.0), value: 100.0, window: Some((open: 0.0, close: 150.0))),
        ],
        events: [(time: 200.0, event: PopUpTarget((id: 7, position: (50.0, 50.0), value: 10.0)))],
    )"#,
    );
    let report = run(&scenario);
    assert_eq!(
        left_out_at(&report, 0),
        [
            (1, "predecessor_not_found", Some(7)),
            (2, "predecessor_not_found", Some(7)),
        ]
    );
    let order: Vec<u32> = report.visited.iter().map(|v| v.target).collect();
    assert_eq!(order, [3, 7, 1, 2]);
    assert!(report.unassigned.is_empty(), "{:?}", report.unassigned);
}

/// Five targets at one place with a chain of "after"s and a zero gap: RHTA put target 8
/// after its follower 18 on one vehicle (the same instant), and the vehicle waited at 18 for
/// its own next visit for ever, the mission "complete" with four targets never visited.
#[test]
fn a_zero_gap_chain_at_one_place_is_flown_in_order() {
    let scenario = parse(
        r#"(
        name: "one place",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [
            (id: 1, position: (50.0, 50.0), speed: 0.5, kind: "rover"),
            (id: 2, position: (50.0, 60.0), speed: 1.0),
        ],
        targets: [
            (id: 14, position: (50.0, 50.0), value: 50.0),
            (id: 8, position: (50.0, 50.0), value: 100.0, after: [(target: 14, gap: 5.0)]),
            (id: 18, position: (50.0, 50.0), value: 150.0, after: [(target: 8, gap: 0.0)]),
            (id: 17, position: (50.0, 50.0), value: 0.0),
            (id: 1, position: (50.0, 60.0), value: 100.0, kinds: ["rover"]),
        ],
    )"#,
    );
    let report = run(&scenario);
    assert_eq!(report.visited.len(), 5, "{:?}", report.unassigned);
    let at = |id: u32| report.visited.iter().position(|v| v.target == id).unwrap();
    assert!(at(14) < at(8) && at(8) < at(18));
}

/// A predecessor already visited is not waited for because a target of its id pops up again
/// later: the replans before that pop-up must not depend on it (they dropped the follower as
/// "not found yet").
#[test]
fn a_visited_predecessor_is_not_waited_for_when_its_id_pops_up_again_later() {
    let text = |late_events: &str| {
        format!(
            r#"(
        name: "visited then moved",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (10.0, 10.0), speed: 1.0), (id: 2, position: (90.0, 10.0), speed: 1.0)],
        targets: [
            (id: 1, position: (10.0, 30.0), value: 100.0),
            (id: 3, position: (50.0, 90.0), value: 100.0, after: [(target: 1, gap: 10.0)]),
        ],
        events: [(time: 25.0, event: PopUpTarget((id: 7, position: (95.0, 95.0), value: 10.0))){late_events}],
    )"#
        )
    };
    let moved = run(&parse(&text(
        ", (time: 40.0, event: RemoveTarget(1)),          (time: 45.0, event: PopUpTarget((id: 1, position: (30.0, 10.0), value: 100.0)))",
    )));
    let without = run(&parse(&text("")));
    let first_visit = |report: &MissionReport| {
        report
            .visited
            .iter()
            .find(|v| v.target == 1)
            .map(|v| v.time)
    };
    assert_eq!(first_visit(&moved), Some(20.0));
    // Before the late events the two missions are the same world and plan the same.
    let before = |report: &MissionReport| -> Vec<_> {
        report
            .replans
            .iter()
            .filter(|r| r.time < 40.0)
            .map(|r| (r.assignment.clone(), r.unassigned.clone()))
            .collect()
    };
    assert_eq!(before(&moved), before(&without));
    for replan in &moved.replans {
        assert!(
            replan.unassigned.iter().all(|u| u.target != 3),
            "at {}: {:?}",
            replan.time,
            replan.unassigned
        );
    }
    let visit_of_3 = |report: &MissionReport| {
        report
            .visited
            .iter()
            .find(|v| v.target == 3)
            .map(|v| v.time)
    };
    let (moved, without) = (visit_of_3(&moved).unwrap(), visit_of_3(&without).unwrap());
    assert!((moved - without).abs() < 1e-9, "{moved} against {without}");
}

/// An `after` is met by the predecessor's first visit: a target popped up again under its id
/// and visited once more does not move the follower's window (the second visit's time
/// overwrote the first, and the follower waited for it).
#[test]
fn a_second_visit_of_a_re_popped_id_does_not_move_its_followers_window() {
    let text = |late_events: &str| {
        format!(
            r#"(
        name: "visited, moved, visited again",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (10.0, 10.0), speed: 1.0), (id: 2, position: (90.0, 10.0), speed: 1.0)],
        targets: [
            (id: 1, position: (10.0, 30.0), value: 100.0),
            (id: 3, position: (90.0, 90.0), value: 100.0, after: [(target: 1, gap: 30.0)]),
        ],
        events: [{late_events}],
    )"#
        )
    };
    let moved = run(&parse(&text(
        "(time: 40.0, event: RemoveTarget(1)), \
         (time: 45.0, event: PopUpTarget((id: 1, position: (10.0, 50.0), value: 100.0)))",
    )));
    let visits = |report: &MissionReport, id| -> Vec<f64> {
        report
            .visited
            .iter()
            .filter(|v| v.target == id)
            .map(|v| v.time)
            .collect()
    };
    let again = visits(&moved, 1);
    assert_eq!(again.len(), 2, "{:?}", moved.visited);
    assert_eq!(again[0], 20.0);
    // The second visit opens nothing: target 3 is visited when vehicle 2 gets there, at 80 s
    // (50 s after the first visit, as without the move), not 30 s after the second.
    assert!(again[1] + 30.0 > 80.0, "{again:?}");
    let without = run(&parse(&text("")));
    let (moved, without) = (visits(&moved, 3), visits(&without, 3));
    assert_eq!(moved.len(), 1);
    assert!(
        (moved[0] - without[0]).abs() < 1e-9,
        "{moved:?} against {without:?}"
    );
    assert!((moved[0] - 80.0).abs() < 1e-9, "{moved:?}");
}

#[test]
fn with_an_alpha_the_route_goes_around_the_uncertain_region() {
    let scenario = parse(
        r#"(
        name: "robust",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (50.0, 0.0), speed: 1.0)],
        targets: [(id: 1, position: (50.0, 100.0), value: 10.0)],
        obstacles: [
            (id: 1, vertices: [(0.0, 40.0), (30.0, 40.0), (30.0, 60.0), (0.0, 60.0)]),
            (id: 2, vertices: [(40.0, 40.0), (64.0, 40.0), (64.0, 60.0), (40.0, 60.0)]),
        ],
        uncertainty_regions: [(id: 1, vertices: [(30.0, 30.0), (42.0, 30.0), (42.0, 70.0), (30.0, 70.0)], sigma: 0.5)],
    )"#,
    );
    let nominal = run(&scenario);
    let options = MissionOptions {
        alpha: Some(1.0),
        ..MissionOptions::default()
    };
    let robust = run_mission(&scenario, &options).unwrap();
    let (n, r) = (&nominal.replans[0].routes[0], &robust.replans[0].routes[0]);
    // Nominal: through the gap at x = 30..40 (inside the region). Robust: around obstacle 2.
    assert!(n.length < r.length);
    let uncertain = uavplan_mission::UncertaintyField::of_scenario(&scenario).unwrap();
    let variance = |route: &uavplan_mission::PlannedRoute| -> f64 {
        route
            .waypoints
            .windows(2)
            .map(|w| uncertain.variance(w[0].point(), w[1].point()))
            .sum()
    };
    assert!(variance(n) > 0.0);
    assert_eq!(variance(r), 0.0);
    assert_eq!(r.variance, 0.0);
    assert!((variance(n) - n.variance).abs() < 1e-9 || n.variance == 0.0);
    assert!(robust.visited[0].time > nominal.visited[0].time);
}

#[test]
fn a_milp_that_hits_its_time_limit_still_gives_a_plan_and_the_loop_goes_on() {
    let scenario = shipped("fig2-4.ron");
    let options = MissionOptions {
        rhta: uavplan_rhta::RhtaOptions {
            time_limit: Some(std::time::Duration::from_nanos(1)),
            ..uavplan_rhta::RhtaOptions::default()
        },
        ..MissionOptions::default()
    };
    let report = run_mission(&scenario, &options).unwrap();
    assert_eq!(report.replans.len(), 6);
    let statuses: Vec<&str> = report
        .replans
        .iter()
        .flat_map(|r| r.solves.iter().map(|s| s.status.as_str()))
        .collect();
    assert!(
        statuses.iter().any(|s| *s != "optimal"),
        "a 1 ns limit stops some solve: {statuses:?}"
    );
    // Whatever the solver managed, every target left in the scenario is still flown to.
    assert_eq!(report.visited.len(), 15);
    assert_eq!(report.end, MissionEnd::Complete);
}

#[test]
fn an_exact_assigner_past_its_petal_cap_falls_back_to_greedy_and_says_why() {
    let scenario = shipped("tiny.ron");
    let fly = |assigner, max_petals| {
        let options = MissionOptions {
            assigner,
            rhta: uavplan_rhta::RhtaOptions {
                max_petals,
                ..uavplan_rhta::RhtaOptions::default()
            },
            ..MissionOptions::default()
        };
        run_mission(&scenario, &options).unwrap()
    };
    // One vehicle and two targets: 4 ordered subsets, past a cap of 3.
    let capped = fly(Assigner::Exact, 3);
    let replan = &capped.replans[0];
    let why = replan
        .fallback
        .as_deref()
        .expect("the exact assigner fails");
    assert!(why.starts_with("exact: "), "{why}");
    let statuses: Vec<&str> = replan.solves.iter().map(|s| s.status.as_str()).collect();
    assert_eq!(statuses, ["fallback"]);
    // The greedy plan is flown, as the greedy assigner would fly it.
    let greedy = fly(Assigner::Greedy, 3);
    assert_eq!(capped.visited, greedy.visited);
    assert!(greedy.replans[0].fallback.is_none());
    // Under the cap the exact assigner plans itself.
    let exact = fly(Assigner::Exact, 2_000_000);
    assert!(exact.replans[0].fallback.is_none());
    assert!(
        exact.replans[0]
            .solves
            .iter()
            .all(|s| s.status.as_str() == "optimal")
    );
    assert_eq!(exact.visited.len(), 2);
}

#[test]
fn bad_options_are_errors() {
    let scenario = shipped("tiny.ron");
    let options = MissionOptions {
        alpha: Some(-1.0),
        ..MissionOptions::default()
    };
    let error = run_mission(&scenario, &options).unwrap_err();
    assert_eq!(error.to_string(), "alpha must be finite and >= 0, not -1");
}

/// A random mission: up to 3 vehicles of two kinds, up to 5 targets with random windows,
/// kinds and "after" constraints (only on lower ids, so no cycle), a square obstacle, and
/// a few events: a vehicle lost, and a square popping up between the vehicles and the
/// targets (over a vehicle, where it was, or where it flies).
fn random_mission() -> impl Strategy<Value = String> {
    let vehicle = (0.0..100.0f64, 0.0..15.0f64, 0.5..2.0f64, any::<bool>());
    let target = (
        0.0..100.0f64,
        55.0..100.0f64,
        any::<bool>(),
        prop::option::of((0.0..200.0f64, 0.0..400.0f64)),
        prop::option::of((0usize..5, 0.0..60.0f64)),
    );
    (
        prop::collection::vec(vehicle, 1..4),
        prop::collection::vec(target, 1..6),
        prop::option::of(0.0..200.0f64),
        prop::option::of((1.0..200.0f64, 0.0..80.0f64, 0.0..30.0f64, 2.0..20.0f64)),
    )
        .prop_map(|(vehicles, targets, lose_at, pop_up)| {
            let vehicles: Vec<String> = vehicles
                .iter()
                .enumerate()
                .map(|(i, (x, y, speed, strike))| {
                    let kind = if *strike { r#", kind: "strike""# } else { "" };
                    format!("(id: {}, position: ({x:?}, {y:?}), speed: {speed:?}{kind})", i + 1)
                })
                .collect();
            let targets: Vec<String> = targets
                .iter()
                .enumerate()
                .map(|(i, (x, y, strike, window, after))| {
                    let id = i + 1;
                    let mut text = format!("(id: {id}, position: ({x:?}, {y:?}), value: 10.0");
                    if *strike {
                        text += r#", kinds: ["strike"]"#;
                    }
                    if let Some((open, length)) = window {
                        text += &format!(", window: Some((open: {open:?}, close: {:?}))", open + length);
                    }
                    if let Some((before, gap)) = after
                        && *before + 1 < id
                    {
                        text += &format!(", after: [(target: {}, gap: {gap:?})]", before + 1);
                    }
                    text + ")"
                })
                .collect();
            let mut events: Vec<(f64, String)> = Vec::new();
            match lose_at {
                Some(t) if vehicles.len() > 1 => events.push((t, "VehicleLost(1)".to_owned())),
                _ => {}
            }
            if let Some((t, x, y, side)) = pop_up {
                let (x1, y1) = (x + side, y + side);
                events.push((
                    t,
                    format!(
                        "PopUpObstacle((id: 2, vertices: [({x:?}, {y:?}), ({x1:?}, {y:?}), ({x1:?}, {y1:?}), ({x:?}, {y1:?})]))"
                    ),
                ));
            }
            events.sort_by(|a, b| a.0.total_cmp(&b.0));
            let events: Vec<String> = events
                .iter()
                .map(|(t, event)| format!("(time: {t:?}, event: {event})"))
                .collect();
            let events = format!("[{}]", events.join(", "));
            format!(
                r#"(name: "random", world: (min: (0.0, 0.0), max: (100.0, 100.0)),
                vehicles: [{}], targets: [{}],
                obstacles: [(id: 1, vertices: [(35.0, 20.0), (65.0, 20.0), (65.0, 40.0), (35.0, 40.0)])],
                events: {events})"#,
                vehicles.join(", "),
                targets.join(", ")
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Every flown visit meets its target's kinds, window and "after" gaps; no target is
    /// visited twice; visits are in time order; the modes agree.
    #[test]
    fn every_flown_schedule_is_feasible(text in random_mission()) {
        let scenario = parse(&text);
        let report = run(&scenario);
        let kinds: BTreeMap<u32, &str> =
            scenario.vehicles.iter().map(|v| (v.id, v.kind.as_str())).collect();
        let visits: BTreeMap<u32, (u32, f64)> =
            report.visited.iter().map(|v| (v.target, (v.vehicle, v.time))).collect();
        prop_assert_eq!(visits.len(), report.visited.len(), "a target visited twice");
        prop_assert!(report.visited.windows(2).all(|w| w[0].time <= w[1].time));
        for target in &scenario.targets {
            let Some(&(vehicle, time)) = visits.get(&target.id) else { continue };
            if !target.kinds.is_empty() {
                prop_assert!(target.kinds.iter().any(|k| k == kinds[&vehicle]));
            }
            if let Some(window) = target.window {
                prop_assert!(time >= window.open - 1e-6 && time <= window.close + 1e-6,
                    "target {} at {} outside {:?}", target.id, time, window);
            }
            for after in &target.after {
                if let Some(&(_, before)) = visits.get(&after.target) {
                    prop_assert!(time >= before + after.gap - 1e-6);
                } else {
                    prop_assert!(false, "target {} visited before its predecessor {}", target.id, after.target);
                }
            }
        }
        // Everything not visited is reported, and nothing visited is.
        for target in &scenario.targets {
            let reported = report.unassigned.iter().any(|u| u.target == target.id);
            prop_assert_eq!(reported, !visits.contains_key(&target.id));
        }
        // A MILP stopped by its time limit keeps the best choice found by then, which
        // depends on the machine's speed: only runs whose every solve was proven optimal
        // must agree.
        let scratch = with_mode(&scenario, CostMapMode::Scratch);
        let proven = |report: &MissionReport| {
            report.replans.iter().flat_map(|r| &r.solves).all(|s| s.status == SolveStatus::Optimal)
        };
        if proven(&report) && proven(&scratch) {
            prop_assert_eq!(report.untimed(), scratch.untimed());
        }
    }
}

#[test]
fn every_trajectory_passes_through_the_targets_its_vehicle_visits() {
    for name in [
        "fig2-4.ron",
        "fig5-4.ron",
        "tiny.ron",
        "touching-obstacles.ron",
    ] {
        let scenario = shipped(name);
        let report = run(&scenario);
        let mut positions: BTreeMap<u32, Position> = scenario
            .targets
            .iter()
            .map(|t| (t.id, t.position))
            .collect();
        for timed in &scenario.events {
            if let Event::PopUpTarget(t) = &timed.event {
                positions.insert(t.id, t.position);
            }
        }
        assert!(!report.visited.is_empty(), "{name}");
        for visit in &report.visited {
            let trajectory = report
                .trajectories
                .iter()
                .find(|t| t.vehicle == visit.vehicle)
                .unwrap();
            // At the target by the visit (it may loiter there first), not gone before it.
            let points = &trajectory.points;
            let there = (0..points.len()).any(|i| {
                points[i].1 == positions[&visit.target]
                    && points[i].0 <= visit.time
                    && points.get(i + 1).is_none_or(|next| next.0 >= visit.time)
            });
            assert!(
                there,
                "{name}: vehicle {} visits target {} at t={} but its trajectory is not there \
                 then",
                visit.vehicle, visit.target, visit.time
            );
        }
    }
}

/// fig3-1 flown nominally and robustly (alpha = 1): the short way crosses the high-risk
/// region, the robust one goes around it.
fn fig3_1_nominal_and_robust() -> (MissionReport, MissionReport) {
    let scenario = shipped("fig3-1.ron");
    let robust = run_mission(
        &scenario,
        &MissionOptions {
            alpha: Some(1.0),
            ..MissionOptions::default()
        },
    )
    .unwrap();
    (run(&scenario), robust)
}

#[test]
fn nominal_routes_report_the_variance_of_the_regions_they_cross() {
    let (nominal, robust) = fig3_1_nominal_and_robust();
    let variance = |report: &MissionReport| report.replans[0].routes[0].variance;
    assert!(variance(&nominal) > 1.0, "{}", variance(&nominal));
    assert!(variance(&robust) < 1e-9, "{}", variance(&robust));
}

#[test]
fn robust_routes_carry_the_nominal_paths_of_the_same_plan() {
    // The robust route goes around the region, its nominal twin through it.
    let (nominal, robust) = fig3_1_nominal_and_robust();
    assert!(
        nominal
            .replans
            .iter()
            .flat_map(|r| &r.routes)
            .all(|route| route.nominal_waypoints.is_none())
    );
    let route = &robust.replans[0].routes[0];
    let twin = route.nominal_waypoints.as_ref().expect("a nominal twin");
    assert_eq!(twin.first(), route.waypoints.first());
    assert_eq!(twin.last(), route.waypoints.last());
    assert_ne!(twin, &route.waypoints);
    // The same plan's nominal paths, when the nominal plan is the same, are its paths.
    assert_eq!(nominal.replans[0].routes[0].targets, route.targets);
    assert_eq!(twin, &nominal.replans[0].routes[0].waypoints);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// Without events the team flies its first plan as planned, so the exact assigner's
    /// optimum earns at least what RHTA's and the greedy plans earn, discounted as they
    /// score; and what the report says was earned is the sum over its visits.
    #[test]
    fn the_exact_assigner_earns_the_most_when_nothing_changes(text in random_mission()) {
        let mut scenario = parse(&text);
        scenario.events.clear();
        let fly = |assigner| {
            let options = MissionOptions { assigner, ..MissionOptions::default() };
            run_mission(&scenario, &options).unwrap()
        };
        let exact = fly(Assigner::Exact);
        prop_assert_eq!(exact.assigner, Assigner::Exact);
        prop_assert!(exact.replans[0].solves.iter().all(|s| s.status.as_str() == "optimal"));
        for assigner in [Assigner::Rhta, Assigner::Greedy] {
            let other = fly(assigner);
            prop_assert!(
                // HiGHS proves optimality to a relative gap of 1e-6.
                exact.earned.discounted >= other.earned.discounted * (1.0 - 1e-6),
                "{}: exact earned {} < {}", assigner, exact.earned.discounted, other.earned.discounted
            );
        }
        let values: BTreeMap<u32, f64> = scenario.targets.iter().map(|t| (t.id, t.value)).collect();
        let value: f64 = exact.visited.iter().map(|v| values[&v.target]).sum();
        prop_assert!((exact.earned.value - value).abs() < 1e-9);
        let discounted: f64 = exact.visited.iter().map(|v| v.value * 0.995f64.powf(v.time)).sum();
        prop_assert!((exact.earned.discounted - discounted).abs() < 1e-9);
    }
}
