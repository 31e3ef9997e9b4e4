//! What the planners do on small, hand-made worlds: the tree beats random search on the
//! thesis's static scenario shape, a UAV tracks a target it has found, and a UAV flies to the
//! unexplored side.

use std::f64::consts::FRAC_PI_4;
use uavplan_search_track::{
    ClaimedCells, Cooperation, Grid, Motion, PlannerKind, PlanningContext, Position, PriorDisc,
    Road, SearchParameters, SearchSimulation, SearchWorld, TargetSpec, UavStart, UavState,
    plan_tree,
};

fn static_world() -> SearchWorld {
    SearchWorld {
        grid: Grid {
            width: 60,
            height: 60,
        },
        prior: 0.5,
        discs: vec![PriorDisc {
            center: Position(40.0, 40.0),
            radius: 8.0,
            probability: 0.6,
            growth: 0.0,
            target: None,
        }],
        uavs: vec![
            UavStart {
                position: Position(3.0, 3.0),
                heading: FRAC_PI_4,
            },
            UavStart {
                position: Position(6.0, 3.0),
                heading: FRAC_PI_4,
            },
        ],
        targets: vec![
            TargetSpec {
                id: 1,
                motion: Motion::Static(Position(41.5, 38.5)),
            },
            TargetSpec {
                id: 2,
                motion: Motion::Static(Position(15.5, 45.5)),
            },
        ],
    }
}

#[test]
fn the_tree_reduces_uncertainty_faster_than_random_search() {
    let parameters = SearchParameters {
        footprint_width: 10.0,
        ..SearchParameters::default()
    };
    let final_uncertainty = |planner| {
        (0..4)
            .map(|seed| {
                let mut simulation =
                    SearchSimulation::new(&static_world(), &parameters, planner, seed).unwrap();
                simulation.run(120).last().unwrap().mean_uncertainty
            })
            .sum::<f64>()
            / 4.0
    };
    let (tree, random) = (
        final_uncertainty(PlannerKind::Tree),
        final_uncertainty(PlannerKind::Random),
    );
    assert!(tree < random, "tree {tree} against random {random}");
}

#[test]
fn a_uav_heads_for_the_uncertain_side() {
    // Left half known (P = 0.01), right half unknown: from the middle heading up, the first
    // step turns right (towards +x).
    let grid = Grid {
        width: 40,
        height: 40,
    };
    let parameters = SearchParameters::default();
    let p: Vec<f64> = (0..grid.cells())
        .map(|c| if grid.centre(c).0 < 20.0 { 0.01 } else { 0.5 })
        .collect();
    let uncertainty: Vec<f64> = p.iter().map(|&p| parameters.uncertainty.of(p)).collect();
    let gain: Vec<f64> = p
        .iter()
        .map(|&p| {
            parameters
                .uncertainty
                .expected_reduction(p, parameters.sensor_accuracy)
        })
        .collect();
    let context = PlanningContext {
        grid,
        parameters: &parameters,
        reading_gain: &gain,
        uncertainty: &uncertainty,
        unconfirmed_probability: &p,
        tracks: &[],
    };
    let me = UavState {
        position: Position(20.0, 10.0),
        heading: std::f64::consts::FRAC_PI_2,
    };
    let path = plan_tree(
        &context,
        0,
        &[me],
        &[None],
        &ClaimedCells::new(grid.cells()),
    );
    assert_eq!(path.len(), parameters.planning_horizon);
    assert!(path[0].heading < me.heading, "{path:?}");
    assert!(path.last().unwrap().position.0 > 20.0);
}

#[test]
fn a_found_moving_target_is_tracked_and_classified() {
    let world = SearchWorld {
        grid: Grid {
            width: 60,
            height: 60,
        },
        prior: 0.5,
        discs: vec![PriorDisc {
            center: Position(30.0, 30.0),
            radius: 6.0,
            probability: 0.7,
            growth: 0.1,
            target: None,
        }],
        uavs: vec![UavStart {
            position: Position(30.0, 15.0),
            heading: std::f64::consts::FRAC_PI_2,
        }],
        targets: vec![TargetSpec {
            id: 1,
            motion: Motion::Road(Road {
                waypoints: vec![Position(30.0, 30.0), Position(30.0, 55.0)],
                speed: 1.0,
                noise: 0.2,
            }),
        }],
    };
    let parameters = SearchParameters::moving_targets();
    let mut simulation = SearchSimulation::new(&world, &parameters, PlannerKind::Tree, 3).unwrap();
    let unseen = &simulation.targets()[0];
    assert_eq!((unseen.found_at, &unseen.estimate), (None, &None));
    let records = simulation.run(200);
    let target = &simulation.targets()[0];
    assert!(target.found_at.is_some(), "{records:?}");
    assert!(records.iter().any(|r| r.tracked == 1));
    assert_eq!(records.last().unwrap().classified, 1);
    assert_eq!(records.last().unwrap().classified_static, 0);
    // The team's estimate: the road runs north and south (the target turns back at its
    // end) at 1 cell per step.
    let estimate = target
        .estimate
        .as_ref()
        .expect("a found target has an estimate");
    assert_eq!(estimate.class, target.class);
    assert!(estimate.tracked_steps >= 4, "{estimate:?}");
    assert!((estimate.speed - 1.0).abs() < 0.5, "{estimate:?}");
    assert!(estimate.heading.sin().abs() > 0.85, "{estimate:?}");
    let since = (simulation.step() - estimate.last_step) as f64;
    assert!(
        estimate.last_position.distance(target.position) < since * 1.0 + 2.0,
        "{estimate:?} against {:?}",
        target.position
    );
}

/// Without the tracking model no target has an estimate, found or not.
#[test]
fn the_static_model_keeps_no_estimates() {
    let mut simulation = SearchSimulation::new(
        &static_world(),
        &SearchParameters::default(),
        PlannerKind::Tree,
        1,
    )
    .unwrap();
    simulation.run(300);
    let targets = simulation.targets();
    assert!(targets.iter().any(|t| t.found_at.is_some()));
    assert!(targets.iter().all(|t| t.estimate.is_none()));
}

/// Two UAVs nearly head-on over a uniform map. The first plans the same either way (nothing
/// is planned before it). Planning alone (`Cooperation::Independent`), the second predicts the
/// first straight ahead; planning in turn (`Sequential`, the default), it sees the path the
/// first chose and turns a step further from it: here the two end the step 5.3 cells apart
/// instead of 3.4.
#[test]
fn planning_in_turn_keeps_a_team_apart_where_planning_alone_does_not() {
    let world = SearchWorld {
        grid: Grid {
            width: 80,
            height: 80,
        },
        prior: 0.5,
        discs: vec![],
        uavs: vec![
            UavStart {
                position: Position(40.0, 20.0),
                heading: std::f64::consts::FRAC_PI_2,
            },
            UavStart {
                position: Position(41.0, 28.0),
                heading: -1.2,
            },
        ],
        targets: vec![],
    };
    let first_step = |cooperation| {
        let parameters = SearchParameters {
            cooperation,
            ..SearchParameters::default()
        };
        let mut simulation =
            SearchSimulation::new(&world, &parameters, PlannerKind::Tree, 3).unwrap();
        simulation.run(1);
        let uavs = simulation.uavs();
        (uavs[0], uavs[1])
    };
    let (first_alone, second_alone) = first_step(Cooperation::Independent);
    let (first_in_turn, second_in_turn) = first_step(Cooperation::Sequential);
    assert_eq!(first_alone, first_in_turn);
    assert_ne!(second_alone.heading, second_in_turn.heading);
    let apart_alone = first_alone.position.distance(second_alone.position);
    let apart_in_turn = first_in_turn.position.distance(second_in_turn.position);
    assert!(
        apart_in_turn > apart_alone + 1.0,
        "in turn {apart_in_turn}, alone {apart_alone}"
    );
}
