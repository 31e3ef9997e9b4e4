//! Property tests of the search-and-track invariants: the update rules (eq. 4.1 raises P on a
//! detection and lowers it on a miss when zeta > 0.5; U is symmetric about 0.5 and peaks
//! there), the heading limit, the world's edges, and determinism for a seed.

use proptest::prelude::*;
use uavplan_search_track::{
    Grid, Motion, PlannerKind, Position, PriorDisc, Road, SearchParameters, SearchSimulation,
    SearchWorld, TargetSpec, TrackingParameters, UavStart, UncertaintyMeasure, bayes_update,
    wrap_angle,
};

/// The largest rounding error of a heading difference, radians.
const ANGLE_TOLERANCE: f64 = 1e-9;

proptest! {
    #[test]
    fn eq_4_1_moves_p_towards_the_reading(p in 0.001f64..0.999, zeta in 0.5001f64..0.999) {
        prop_assert!(bayes_update(p, zeta, true) > p);
        prop_assert!(bayes_update(p, zeta, false) < p);
        let up = bayes_update(p, zeta, true);
        prop_assert!((0.0..=1.0).contains(&up));
    }

    #[test]
    fn uncertainty_is_symmetric_and_peaks_at_one_half(p in 0.0f64..=1.0) {
        for measure in [UncertaintyMeasure::Quadratic, UncertaintyMeasure::Shannon] {
            let (u, mirrored) = (measure.of(p), measure.of(1.0 - p));
            prop_assert!((u - mirrored).abs() < 1e-12, "{measure:?}: U({p}) = {u}, U(1-p) = {mirrored}");
            prop_assert!(u <= measure.of(0.5) + 1e-12);
            prop_assert!((0.0..=1.0 + 1e-12).contains(&u));
        }
    }
}

fn mission() -> impl Strategy<Value = (SearchWorld, SearchParameters)> {
    let uav = (0.0f64..=30.0, 0.0f64..=30.0, -4.0f64..4.0).prop_map(|(x, y, heading)| UavStart {
        position: Position(x, y),
        heading,
    });
    (
        prop::collection::vec(uav, 1..4),
        1usize..=4,
        1usize..=3,
        0.05f64..1.0,
        2.0f64..8.0,
        any::<bool>(),
    )
        .prop_map(
            |(uavs, headings, horizon, max_turn, step_length, tracking)| {
                let world = SearchWorld {
                    grid: Grid {
                        width: 30,
                        height: 30,
                    },
                    prior: 0.5,
                    discs: vec![PriorDisc {
                        center: Position(15.0, 15.0),
                        radius: 5.0,
                        probability: 0.7,
                        growth: 0.2,
                        target: None,
                    }],
                    uavs,
                    targets: vec![
                        TargetSpec {
                            id: 1,
                            motion: Motion::Static(Position(20.5, 10.5)),
                        },
                        TargetSpec {
                            id: 2,
                            motion: Motion::Road(Road {
                                waypoints: vec![Position(2.0, 28.0), Position(28.0, 20.0)],
                                speed: 1.5,
                                noise: 0.5,
                            }),
                        },
                    ],
                };
                let parameters = SearchParameters {
                    step_length,
                    max_turn,
                    headings,
                    planning_horizon: horizon,
                    execution_horizon: 1,
                    footprint_width: 4.0,
                    look_ahead_radius: 6.0,
                    weights: vec![0.12, 0.15, 0.13, 0.17, 0.23, 0.2],
                    tracking: tracking.then(TrackingParameters::default),
                    ..SearchParameters::default()
                };
                (world, parameters)
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn uavs_keep_the_heading_limit_and_the_world(
        (world, parameters) in mission(),
        seed in any::<u64>(),
        random in any::<bool>(),
    ) {
        let planner = if random { PlannerKind::Random } else { PlannerKind::Tree };
        let mut simulation = SearchSimulation::new(&world, &parameters, planner, seed).unwrap();
        let mut previous = simulation.uavs().to_vec();
        for _ in 0..25 {
            let record = simulation.advance();
            prop_assert!((0.0..=1.0).contains(&record.mean_uncertainty));
            for (before, after) in previous.iter().zip(simulation.uavs()) {
                prop_assert!(world.grid.contains(after.position), "{after:?} left the world");
                let turn = wrap_angle(after.heading - before.heading).abs();
                prop_assert!(
                    turn <= parameters.max_turn + ANGLE_TOLERANCE,
                    "turned {turn} > {} from {before:?} to {after:?}", parameters.max_turn
                );
            }
            previous = simulation.uavs().to_vec();
        }
        for target in simulation.targets() {
            prop_assert!(world.grid.contains(target.position));
        }
    }

    #[test]
    fn a_seed_gives_one_run(
        (world, parameters) in mission(),
        seed in any::<u64>(),
        random in any::<bool>(),
    ) {
        let planner = if random { PlannerKind::Random } else { PlannerKind::Tree };
        let run = || {
            let mut simulation = SearchSimulation::new(&world, &parameters, planner, seed).unwrap();
            let records = simulation.run(20);
            (records, simulation.uavs().to_vec(), simulation.map().clone(), simulation.targets())
        };
        prop_assert_eq!(run(), run());
    }
}
