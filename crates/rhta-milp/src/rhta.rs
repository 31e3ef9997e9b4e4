//! The receding-horizon loop: solve a horizon, commit each vehicle's first target, move
//! the vehicles there, and solve again until every reachable target is assigned.

use std::collections::HashMap;
use std::time::Instant;

use crate::milp::{fallback_record, solve_horizon};
use crate::petal::{EnumerationStop, enumerate};
use crate::state::PlanState;
use crate::{
    Assignment, PetalSet, Problem, RhtaError, RhtaOptions, SolveRecord, Unassigned,
    UnassignedReason, VehiclePlan,
};

/// Each vehicle's planned but uncommitted visits: (target, arrival).
type Remainder = Vec<Vec<(usize, f64)>>;

/// Receding Horizon Task Assignment of `problem` (thesis sec. 1.1.2; `docs/rhta.md`).
///
/// Each horizon enumerates the petals of at most [`RhtaOptions::horizon`] targets, solves
/// the horizon MILP on HiGHS (warm-started from the previous horizon's remaining plan),
/// commits the first target of every chosen petal at its scheduled arrival and advances
/// those vehicles. The loop ends when no vehicle can visit any open target; targets the
/// MILPs saw no score in (worth 0, or far enough off for the discount to underflow) are
/// then visited greedily, so every target a vehicle can still make is visited.
/// [`RhtaOptions::time_limit`] bounds each horizon, its enumeration included. HiGHS
/// failing, or the limit running out before a horizon has a choice (in the enumeration or
/// the first MILP), is not an error: that horizon falls back to the previous remaining plan
/// or a greedy round, with a `tracing::warn!`, and its record says
/// [`SolveStatus::Fallback`](crate::SolveStatus::Fallback).
///
/// Errors: invalid options; [`RhtaError::TooManyPetals`], as soon as one vehicle has more
/// petals than [`RhtaOptions::max_petals`].
pub fn plan(problem: &Problem, options: &RhtaOptions) -> Result<Assignment, RhtaError> {
    options.validate()?;
    let mut state = PlanState::new(problem);
    let mut solves = Vec::new();
    let mut remainder: Remainder = vec![Vec::new(); problem.vehicles.len()];
    while !state.open_targets(problem).is_empty() {
        let started = Instant::now();
        // The horizon's time limit counts from here: the enumeration and every MILP round.
        let petals = match enumerate(
            problem,
            &state,
            options.horizon,
            options,
            options.deadline(started),
        ) {
            Ok(petals) if petals.is_empty() => break,
            Ok(petals) => petals,
            Err(EnumerationStop::TooManyPetals { error, .. }) => return Err(error),
            // Nothing to solve in the time left: the fallback below.
            Err(EnumerationStop::Deadline) => PetalSet::default(),
        };
        let mut next: Remainder = vec![Vec::new(); problem.vehicles.len()];
        let mut visits = Vec::new();
        let solved = if petals.is_empty() {
            Err("the petal enumeration did not finish within the time limit".to_owned())
        } else {
            let warm = warm_start(&petals, &remainder);
            solve_horizon(problem, &state, &petals, warm.as_deref(), options, started)
        };
        let record = match solved {
            Ok(choice) => {
                for (c, &p) in choice.chosen.iter().enumerate() {
                    let petal = &petals.petals[p];
                    let times = &choice.times[c];
                    visits.push((petal.vehicle, petal.targets[0], times[0]));
                    next[petal.vehicle] = petal.targets[1..]
                        .iter()
                        .copied()
                        .zip(times[1..].iter().copied())
                        .collect();
                }
                choice.record(petals.len(), started)
            }
            Err(why) => {
                let planned = remainder.iter().any(|r| !r.is_empty());
                tracing::warn!(
                    horizon = solves.len() + 1,
                    "task assignment horizon failed ({why}); falling back to {}",
                    if planned {
                        "the previous plan"
                    } else {
                        "a greedy round"
                    }
                );
                if planned {
                    for (v, planned) in remainder.iter().enumerate() {
                        if let Some((&(j, t), rest)) = planned.split_first() {
                            visits.push((v, j, t));
                            next[v] = rest.to_vec();
                        }
                    }
                } else {
                    visits = crate::greedy::greedy_round(problem, &state, options.discount);
                }
                fallback_record(petals.len(), started)
            }
        };
        solves.push(record);
        if visits.is_empty() {
            break;
        }
        state.commit(problem, &visits);
        remainder = next;
    }
    visit_what_scored_nothing(problem, &mut state, options.discount);
    Ok(assemble(problem, &state, options.discount, solves))
}

/// Visits, greedily, every open target a vehicle can still make once the planner is done.
///
/// The MILP gains nothing from a petal that scores 0 (a target worth 0, or one so far past
/// the planning moment that its discount underflows), so it may leave such targets out
/// and then choose no petal at all. A visit never lowers the score (it comes after the
/// vehicle's committed ones), so they are visited here, and `not_reached` stays true: no
/// vehicle could still make it. Greedy rounds take only targets whose predecessors are
/// visited, so they leave no obligation behind.
pub(crate) fn visit_what_scored_nothing(problem: &Problem, state: &mut PlanState, discount: f64) {
    let before = state.open_targets(problem).len();
    crate::greedy::greedy_until_done(problem, state, discount);
    let visited = before - state.open_targets(problem).len();
    if visited > 0 {
        tracing::debug!(visited, "targets that scored nothing visited greedily");
    }
}

/// The previous horizon's remaining plan as petal indices of the new horizon, when every
/// remaining visit sequence is a petal (or a petal of the same targets in the same order of
/// preference, for sets whose order does not matter to the MILP).
fn warm_start(petals: &PetalSet, remainder: &Remainder) -> Option<Vec<usize>> {
    let mut start = Vec::new();
    for (v, planned) in remainder.iter().enumerate() {
        if planned.is_empty() {
            continue;
        }
        let sequence: Vec<usize> = planned.iter().map(|&(j, _)| j).collect();
        let mut set = sequence.clone();
        set.sort_unstable();
        let same_set = |targets: &[usize]| {
            let mut other = targets.to_vec();
            other.sort_unstable();
            other == set
        };
        let found = petals
            .petals
            .iter()
            .position(|p| p.vehicle == v && p.targets == sequence)
            .or_else(|| {
                petals
                    .petals
                    .iter()
                    .position(|p| p.vehicle == v && same_set(&p.targets))
            })?;
        start.push(found);
    }
    (!start.is_empty()).then_some(start)
}

/// The earliest arrival at each committed visit, in the committed orders: the least times
/// with each arrival no earlier than the one before plus the travel (the vehicle's
/// availability plus its start travel for the first), its window's opening, and each
/// predecessor's arrival plus the gap; never later than the committed time, which holds all
/// of these. A committed time may be later: a follower committed behind its predecessor's
/// plan of that horizon waits for it, and a later horizon may plan the predecessor sooner
/// (the follower then came 40 s later than the mission flew it, and the score said less).
fn earliest_arrivals(problem: &Problem, state: &PlanState) -> Vec<Vec<f64>> {
    let place: HashMap<usize, (usize, usize)> = state
        .sequences
        .iter()
        .enumerate()
        .flat_map(|(v, visits)| {
            visits
                .iter()
                .enumerate()
                .map(move |(i, &(j, _))| (j, (v, i)))
        })
        .collect();
    let mut arrivals: Vec<Vec<f64>> = state
        .sequences
        .iter()
        .map(|visits| vec![f64::NEG_INFINITY; visits.len()])
        .collect();
    // From below, each pass raises the times towards the least ones that hold every bound;
    // the bounds chain through at most every visit once.
    for _ in 0..=place.len() {
        let mut changed = false;
        for (v, visits) in state.sequences.iter().enumerate() {
            for (i, &(j, committed)) in visits.iter().enumerate() {
                let mut t = match i {
                    0 => problem.vehicles[v].available_at + problem.start_travel(v, j),
                    _ => arrivals[v][i - 1] + problem.target_travel(v, visits[i - 1].0, j),
                };
                t = t.max(problem.window(j).0);
                for &(k, gap) in &problem.predecessors[j] {
                    if let Some(&(w, x)) = place.get(&k) {
                        t = t.max(arrivals[w][x] + gap);
                    }
                }
                let t = t.min(committed);
                if t != arrivals[v][i] {
                    arrivals[v][i] = t;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    arrivals
}

/// The assignment of the committed visits in `state`, each at its earliest arrival in the
/// committed orders ([`earliest_arrivals`]).
pub(crate) fn assemble(
    problem: &Problem,
    state: &PlanState,
    discount: f64,
    solves: Vec<SolveRecord>,
) -> Assignment {
    let arrivals = earliest_arrivals(problem, state);
    let vehicles = problem
        .vehicles
        .iter()
        .zip(&state.sequences)
        .zip(&arrivals)
        .map(|((vehicle, visits), arrivals)| VehiclePlan {
            id: vehicle.id,
            targets: visits.iter().map(|&(j, _)| problem.targets[j].id).collect(),
            arrivals: arrivals.clone(),
        })
        .collect();
    let score = state
        .sequences
        .iter()
        .flatten()
        .zip(arrivals.iter().flatten())
        .map(|(&(j, _), &t)| problem.visit_score(j, t, discount))
        // From +0: an empty `sum` of floats is -0, which would print as "-0.000".
        .fold(0.0, |total, score| total + score);
    let unassigned = (0..problem.targets.len())
        .filter(|&j| state.committed[j].is_none())
        .map(|j| Unassigned {
            id: problem.targets[j].id,
            reason: problem.unservable[j].unwrap_or(UnassignedReason::NotReached),
        })
        .collect();
    Assignment {
        vehicles,
        score,
        discount,
        unassigned,
        solves,
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;
    use crate::SolveStatus;
    use crate::testing::plane_problem;
    use crate::{AfterTarget, TargetSpec, TimeWindow, VehicleSpec, exact, verify};

    fn vehicle(id: u32) -> VehicleSpec {
        VehicleSpec::new(id, 1.0)
    }

    fn planned(assignment: &Assignment) -> Vec<(u32, Vec<u32>)> {
        assignment
            .vehicles
            .iter()
            .map(|v| (v.id, v.targets.clone()))
            .collect()
    }

    /// A target at `at` worth `value`, only for vehicles of `kinds` (any when empty), after
    /// each `(target, gap)` of `after`.
    fn target_at(
        id: u32,
        value: f64,
        kinds: &[&str],
        after: &[(u32, f64)],
        at: (f64, f64),
    ) -> (TargetSpec, (f64, f64)) {
        let mut spec = TargetSpec::new(id, value);
        spec.kinds = kinds.iter().map(|&k| k.to_owned()).collect();
        spec.after = after
            .iter()
            .map(|&(target, gap)| AfterTarget { target, gap })
            .collect();
        (spec, at)
    }

    /// [`check`], and every target assigned.
    fn check_all_assigned(problem: &Problem, options: &RhtaOptions) {
        let assignment = check(problem, options);
        assert!(
            assignment.unassigned.is_empty(),
            "{:?}",
            planned(&assignment)
        );
    }

    fn check(problem: &Problem, options: &RhtaOptions) -> Assignment {
        let assignment = plan(problem, options).expect("plans");
        assert_eq!(assignment.discount, options.discount);
        let problems = verify(problem, &assignment);
        assert!(problems.is_empty(), "{problems:#?}");
        assignment
    }

    #[test]
    fn each_vehicle_takes_its_near_targets_in_order() {
        let problem = plane_problem(
            vec![(vehicle(1), (0.0, 0.0)), (vehicle(2), (100.0, 0.0))],
            vec![
                (TargetSpec::new(1, 100.0), (0.0, 10.0)),
                (TargetSpec::new(2, 100.0), (0.0, 20.0)),
                (TargetSpec::new(3, 100.0), (100.0, 10.0)),
                (TargetSpec::new(4, 100.0), (100.0, 20.0)),
            ],
        );
        let assignment = check(&problem, &RhtaOptions::default());
        assert_eq!(planned(&assignment), vec![(1, vec![1, 2]), (2, vec![3, 4])]);
        assert_eq!(assignment.vehicles[0].arrivals, vec![10.0, 20.0]);
        assert!(
            assignment
                .solves
                .iter()
                .all(|s| s.status == SolveStatus::Optimal)
        );
        // Two horizons: the first commits targets 1 and 3, the second 2 and 4.
        assert_eq!(assignment.solves.len(), 2);
    }

    #[test]
    fn a_vehicle_left_idle_keeps_its_cost_to_go() {
        // Vehicle 1 reaches target 2 at t = 44 by way of target 1; slow vehicle 2 only at
        // t = 64.4. The empty petal earned no cost-to-go, so giving vehicle 2 a petal paid
        // it a second estimate of the future (33.9, for going back to target 1, which
        // vehicle 1 visits) on top of vehicle 1's (44.1, for target 2 itself): the MILP chose
        // [1] and [2] (objective 273.5 against 226.4), and the plan scored 302.0 instead of
        // the optimal 310.6.
        let problem = plane_problem(
            vec![
                (vehicle(1), (0.0, 0.0)),
                (VehicleSpec::new(2, 0.75), (20.0, 0.0)),
                (VehicleSpec::new(3, 0.75), (35.0, 0.0)),
            ],
            vec![
                (TargetSpec::new(1, 120.0), (0.0, 7.0)),
                (TargetSpec::new(2, 110.0), (0.0, 44.0)),
                (TargetSpec::new(3, 70.0), (35.0, 15.0)),
                (TargetSpec::new(4, 50.0), (40.0, 20.0)),
            ],
        );
        let options = RhtaOptions::default();
        let assignment = check(&problem, &options);
        assert_eq!(
            planned(&assignment),
            vec![(1, vec![1, 2]), (2, vec![]), (3, vec![3, 4])]
        );
        let best = exact(&problem, &options).unwrap();
        assert!((assignment.score - best.score).abs() <= 1e-9 * best.score);
    }

    #[test]
    fn a_target_that_demands_a_kind_gets_that_kind_even_from_afar() {
        let mut rover = vehicle(2);
        rover.kind = "rover".into();
        let mut ground = TargetSpec::new(1, 100.0);
        ground.kinds = vec!["rover".into()];
        let problem = plane_problem(
            vec![(vehicle(1), (0.0, 0.0)), (rover, (50.0, 0.0))],
            vec![(ground, (0.0, 5.0))],
        );
        let assignment = check(&problem, &RhtaOptions::default());
        assert_eq!(planned(&assignment), vec![(1, vec![]), (2, vec![1])]);
    }

    #[test]
    fn an_early_vehicle_loiters_until_the_window_opens() {
        let mut late = TargetSpec::new(1, 100.0);
        late.window = Some(TimeWindow {
            open: 30.0,
            close: 40.0,
        });
        let problem = plane_problem(
            vec![(vehicle(1), (0.0, 0.0))],
            vec![
                (late, (0.0, 10.0)),
                (TargetSpec::new(2, 100.0), (0.0, 20.0)),
            ],
        );
        let assignment = check(&problem, &RhtaOptions::default());
        // Target 2 first (t = 20), back to target 1 at 30: or target 1 at 30 then 2 at 40.
        let v = &assignment.vehicles[0];
        let at_1 = v.arrivals[v.targets.iter().position(|&t| t == 1).unwrap()];
        assert_eq!(at_1, 30.0);
        assert_eq!(v.targets, vec![2, 1]);
    }

    #[test]
    fn a_vehicle_loiters_for_an_after_gap_on_another_vehicles_target() {
        let mut second = TargetSpec::new(2, 100.0);
        second.after.push(AfterTarget {
            target: 1,
            gap: 15.0,
        });
        let problem = plane_problem(
            vec![(vehicle(1), (0.0, 0.0)), (vehicle(2), (100.0, 0.0))],
            vec![
                (TargetSpec::new(1, 100.0), (0.0, 10.0)),
                (second, (100.0, 5.0)),
            ],
        );
        for options in [RhtaOptions::with_horizon(1), RhtaOptions::default()] {
            let assignment = check(&problem, &options);
            assert_eq!(planned(&assignment), vec![(1, vec![1]), (2, vec![2])]);
            assert_eq!(assignment.vehicles[1].arrivals, vec![25.0]);
        }
    }

    #[test]
    fn a_wait_behind_a_wait_is_found_by_the_evaluated_rounds() {
        // Target 4 must follow target 2 by 10 s, and target 2 follows target 1 by 60 s, so 4
        // cannot be visited before t = 90, although vehicle 2 reaches 2 at t = 10 on its own.
        // The prior cut of "4 after 2" only knows that own arrival (4 not before t = 20), so
        // the MILP first gives vehicle 3 the order [4, 5]; its evaluation at the true times
        // adds a loss cut, and the next round takes [5, 4].
        let mut second = TargetSpec::new(2, 100.0);
        second.after.push(AfterTarget {
            target: 1,
            gap: 60.0,
        });
        let mut third = TargetSpec::new(4, 100.0);
        third.after.push(AfterTarget {
            target: 2,
            gap: 10.0,
        });
        let problem = plane_problem(
            vec![
                (VehicleSpec::new(1, 0.5), (0.0, 0.0)),
                (vehicle(2), (50.0, 0.0)),
                (vehicle(3), (100.0, 0.0)),
            ],
            vec![
                (TargetSpec::new(1, 100.0), (0.0, 10.0)),
                (second, (50.0, 10.0)),
                (third, (100.0, 10.0)),
                (TargetSpec::new(5, 100.0), (100.0, 60.0)),
            ],
        );
        let options = RhtaOptions {
            discount: 0.98,
            ..RhtaOptions::default()
        };
        let best = exact(&problem, &options).unwrap();
        assert!(verify(&problem, &best).is_empty());
        assert_eq!(best.vehicles[2].targets, vec![5, 4]);
        assert!(best.solves[0].rounds > 1, "{:?}", best.solves);
        let rhta = check(
            &problem,
            &RhtaOptions {
                horizon: 4,
                ..options
            },
        );
        assert!((rhta.score - best.score).abs() <= 1e-9 * best.score);
    }

    #[test]
    fn waiting_for_another_vehicle_is_scored_at_the_true_arrival() {
        // Vehicle 2 can visit target 2 (worth more, but not before t = 80: 60 s after
        // vehicle 1 reaches target 1 at t = 20) then 3, or 3 then 2. At their own arrival
        // times [2, 3] scores more; with the wait, [3, 2] does. The prior loss cut of
        // "2 after 1" tells the MILP so before any round.
        let mut gated = TargetSpec::new(2, 100.0);
        gated.after.push(AfterTarget {
            target: 1,
            gap: 60.0,
        });
        let problem = plane_problem(
            vec![
                (VehicleSpec::new(1, 0.5), (0.0, 0.0)),
                (vehicle(2), (50.0, 0.0)),
            ],
            vec![
                (TargetSpec::new(1, 100.0), (0.0, 10.0)),
                (gated, (50.0, 10.0)),
                (TargetSpec::new(3, 80.0), (60.0, 0.0)),
            ],
        );
        let options = RhtaOptions {
            discount: 0.98,
            ..RhtaOptions::default()
        };
        let best = exact(&problem, &options).unwrap();
        assert!(verify(&problem, &best).is_empty());
        assert_eq!(best.vehicles[1].targets, vec![3, 2]);
        assert_eq!(best.solves[0].rounds, 1, "{:?}", best.solves);
        let rhta = check(
            &problem,
            &RhtaOptions {
                horizon: 3,
                ..options
            },
        );
        assert!((rhta.score - best.score).abs() <= 1e-9 * best.score);
    }

    #[test]
    fn a_zero_time_limit_falls_back_to_greedy_and_still_plans() {
        let problem = plane_problem(
            vec![(vehicle(1), (0.0, 0.0))],
            vec![
                (TargetSpec::new(1, 100.0), (0.0, 10.0)),
                (TargetSpec::new(2, 100.0), (0.0, 20.0)),
            ],
        );
        let options = RhtaOptions {
            time_limit: Some(Duration::ZERO),
            ..RhtaOptions::default()
        };
        let assignment = check(&problem, &options);
        assert_eq!(planned(&assignment), vec![(1, vec![1, 2])]);
        // Not even the petals are enumerated: the limit counts from the horizon's start.
        assert!(
            assignment
                .solves
                .iter()
                .all(|s| s.status == SolveStatus::Fallback && s.petals == 0),
            "{:?}",
            assignment.solves
        );
    }

    /// Five targets at one place, a chain of "after"s with a zero gap (14, then 8 five
    /// seconds on, then 18). Horizon 1 committed 18 to vehicle 1 while 8 was on vehicle 2's
    /// petal; horizon 2 gave 8 to vehicle 1 after 18, at the same instant, which the time
    /// rows allow: the mission's vehicle then waited at 18 for its own next visit, for ever.
    #[test]
    fn a_predecessor_never_follows_its_follower_on_one_vehicle() {
        let mut slow = VehicleSpec::new(1, 0.5);
        slow.kind = "rover".into();
        let here = (50.0, 50.0);
        let problem = plane_problem(
            vec![(slow, here), (vehicle(2), (50.0, 60.0))],
            // In id order, as the mission builds its problems.
            vec![
                target_at(1, 100.0, &["rover"], &[], (50.0, 60.0)),
                target_at(8, 100.0, &[], &[(14, 5.0)], here),
                target_at(14, 50.0, &[], &[], here),
                target_at(17, 0.0, &[], &[], here),
                target_at(18, 150.0, &[], &[(8, 0.0)], here),
            ],
        );
        let options = RhtaOptions {
            discount: 1.0,
            ..RhtaOptions::default()
        };
        // `check` verifies that the orders and the "after"s have no cycle.
        check_all_assigned(&problem, &options);
    }

    /// Four targets at the vehicles' place with zero gaps: 7 after 13 and 10, 13 after 4.
    /// With m = 3, vehicle 1 was given [13] and vehicle 2 [10, 7, 4], all at t = 0: the
    /// times hold, but 13 waits for 4, which comes after 7, which waits for 13 (a cycle
    /// through a committed visit and another vehicle, which no check of one vehicle sees).
    #[test]
    fn the_visits_order_has_no_cycle_through_other_vehicles() {
        let mut rover = VehicleSpec::new(1, 1.0);
        rover.kind = "rover".into();
        let here = (50.0, 50.0);
        let problem = plane_problem(
            vec![(rover, here), (vehicle(2), here)],
            vec![
                target_at(4, 28.0, &[], &[], here),
                target_at(7, 52.0, &["uav"], &[(13, 0.0), (10, 0.0)], here),
                target_at(10, 97.0, &["uav"], &[], here),
                target_at(13, 54.0, &["rover"], &[(4, 0.0)], here),
            ],
        );
        let options = RhtaOptions {
            horizon: 3,
            ..RhtaOptions::default()
        };
        // `check` verifies that the orders and the "after"s have no cycle.
        check_all_assigned(&problem, &options);
    }

    /// Horizon 1 planned target 28 on vehicle 4 at 183.7 and committed its follower 26 (18 s
    /// after it) at 201.7; horizon 2 gave 28 to vehicle 3 at 141, and 26 kept 201.7 though
    /// 159 was open: the plan said 245.86 where the flight earned 250.20.
    #[test]
    fn committed_visits_come_at_their_earliest_in_the_committed_orders() {
        let kind = |id: u32, kind: &str| {
            let mut spec = VehicleSpec::new(id, 1.0);
            spec.kind = kind.into();
            spec
        };
        let mut uav_only = TargetSpec::new(22, 150.0);
        uav_only.kinds = vec!["uav".into()];
        let mut follower = TargetSpec::new(26, 50.0);
        follower.after = vec![AfterTarget {
            target: 28,
            gap: 18.0,
        }];
        let mut windowed = TargetSpec::new(28, 50.0);
        windowed.window = Some(TimeWindow {
            open: 141.0,
            close: 267.0,
        });
        let problem = plane_problem(
            vec![
                (kind(1, "rover"), (30.0, 90.0)),
                (kind(3, "uav"), (50.0, 50.0)),
                (kind(4, "rover"), (70.0, 20.0)),
            ],
            vec![
                (TargetSpec::new(12, 100.0), (10.0, 0.0)),
                (uav_only, (30.0, 30.0)),
                (follower, (20.0, 40.0)),
                (windowed, (90.0, 90.0)),
            ],
        );
        let assignment = check(&problem, &RhtaOptions::default());
        let arrival = |id: u32| {
            assignment
                .vehicles
                .iter()
                .find_map(|v| {
                    let at = v.targets.iter().position(|&t| t == id)?;
                    Some(v.arrivals[at])
                })
                .expect("visited")
        };
        assert_eq!(arrival(26), arrival(28) + 18.0, "{:?}", assignment.vehicles);
        let best = exact(&problem, &RhtaOptions::default()).unwrap();
        assert!(
            (assignment.score - best.score).abs() < 1e-9,
            "{} against {}",
            assignment.score,
            best.score
        );
    }

    #[test]
    fn targets_left_out_are_reported_with_their_reason() {
        let mut closed = TargetSpec::new(2, 100.0);
        closed.window = Some(TimeWindow {
            open: 0.0,
            close: 5.0,
        });
        let mut tight_a = TargetSpec::new(3, 100.0);
        tight_a.window = Some(TimeWindow {
            open: 0.0,
            close: 12.0,
        });
        let mut tight_b = TargetSpec::new(4, 100.0);
        tight_b.window = Some(TimeWindow {
            open: 0.0,
            close: 12.0,
        });
        // One vehicle cannot make both 3 and 4 by t = 12 (they are 20 apart, 10 away).
        let problem = plane_problem(
            vec![(vehicle(1), (0.0, 0.0))],
            vec![
                (TargetSpec::new(1, 100.0), (0.0, 1.0)),
                (closed, (0.0, 50.0)),
                (tight_a, (-10.0, 0.0)),
                (tight_b, (10.0, 0.0)),
            ],
        );
        let assignment = check(&problem, &RhtaOptions::default());
        let reasons: Vec<(u32, UnassignedReason)> = assignment
            .unassigned
            .iter()
            .map(|u| (u.id, u.reason))
            .collect();
        assert!(reasons.contains(&(2, UnassignedReason::WindowImpossible)));
        assert_eq!(reasons.len(), 2, "{reasons:?}");
        assert!(
            reasons.contains(&(3, UnassignedReason::NotReached))
                || reasons.contains(&(4, UnassignedReason::NotReached))
        );
    }

    #[test]
    fn a_late_pop_up_target_is_visited_and_scored_from_the_planning_moment() {
        // A replan at t = 150000 s (the vehicle is ready then): 0.995^150000 is 0 in f64,
        // so a score from the mission's t = 0 saw nothing in the target and reported it
        // "not reached".
        let mut late = vehicle(1);
        late.available_at = 150_000.0;
        let problem = plane_problem(
            vec![(late, (0.0, 0.0))],
            vec![(TargetSpec::new(3, 5.0), (0.0, 58.0))],
        );
        assert_eq!(problem.planning_time(), 150_000.0);
        let options = RhtaOptions::default();
        for assignment in [
            check(&problem, &options),
            exact(&problem, &options).unwrap(),
        ] {
            assert_eq!(planned(&assignment), vec![(1, vec![3])]);
            assert_eq!(assignment.vehicles[0].arrivals, vec![150_058.0]);
            assert!(assignment.unassigned.is_empty());
            let expected = 5.0 * 0.995f64.powf(58.0);
            assert!(
                (assignment.score - expected).abs() <= 1e-12,
                "{assignment:?}"
            );
        }
    }

    #[test]
    fn moving_the_clock_changes_neither_the_choice_nor_the_score() {
        // The same problem at t = 0 and 10000 s later: every time shifts, nothing else.
        let problem_at = |shift: f64| {
            let mut first = vehicle(1);
            first.available_at = shift;
            let mut second = vehicle(2);
            second.available_at = shift + 5.0;
            let mut windowed = TargetSpec::new(2, 80.0);
            windowed.window = Some(TimeWindow {
                open: shift + 40.0,
                close: shift + 70.0,
            });
            let mut strike = TargetSpec::new(4, 120.0);
            strike.after.push(AfterTarget {
                target: 1,
                gap: 12.0,
            });
            plane_problem(
                vec![(first, (0.0, 0.0)), (second, (60.0, 0.0))],
                vec![
                    (TargetSpec::new(1, 100.0), (0.0, 20.0)),
                    (windowed, (30.0, 30.0)),
                    (TargetSpec::new(3, 60.0), (60.0, 25.0)),
                    (strike, (50.0, 40.0)),
                ],
            )
        };
        let options = RhtaOptions::default();
        let early = check(&problem_at(0.0), &options);
        let late = check(&problem_at(10_000.0), &options);
        assert_eq!(planned(&early), planned(&late));
        for (a, b) in early.vehicles.iter().zip(&late.vehicles) {
            for (&t, &u) in a.arrivals.iter().zip(&b.arrivals) {
                assert!((u - t - 10_000.0).abs() <= 1e-6, "{early:?}\n{late:?}");
            }
        }
        assert!((early.score - late.score).abs() <= 1e-9 * early.score);
        assert!(early.score > 0.0);
    }

    #[test]
    fn targets_that_score_nothing_are_still_visited() {
        // Target 2 is worth nothing, and target 3 is so far off that its discount underflows
        // even from the planning moment (0.995^200000 is 0): the MILPs see no score in
        // either, but a vehicle can make both, so neither is "not reached".
        let problem = plane_problem(
            vec![(vehicle(1), (0.0, 0.0)), (vehicle(2), (0.0, 100.0))],
            vec![
                (TargetSpec::new(1, 100.0), (10.0, 0.0)),
                (TargetSpec::new(2, 0.0), (20.0, 0.0)),
                (TargetSpec::new(3, 50.0), (0.0, 200_100.0)),
            ],
        );
        let options = RhtaOptions::default();
        for assignment in [
            check(&problem, &options),
            exact(&problem, &options).unwrap(),
        ] {
            assert!(assignment.unassigned.is_empty(), "{assignment:?}");
            assert_eq!(assignment.assigned_count(), 3, "{assignment:?}");
            assert!(verify(&problem, &assignment).is_empty());
            assert!((assignment.score - 100.0 * 0.995f64.powf(10.0)).abs() <= 1e-9);
        }
    }

    #[test]
    fn nothing_to_plan_scores_a_positive_zero() {
        // An empty float `sum` is -0, which printed as "score -0.000".
        let problem = plane_problem(vec![(vehicle(1), (0.0, 0.0))], Vec::new());
        let assignment = check(&problem, &RhtaOptions::default());
        assert!(assignment.score == 0.0 && assignment.score.is_sign_positive());
        assert!(assignment.solve_seconds().is_sign_positive());
        assert!(assignment.solves.is_empty());
    }
}
