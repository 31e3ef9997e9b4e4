//! The exact baseline: the full-permutation MILP, one petal per vehicle over every ordered
//! subset of the targets, solved once. It measures what RHTA's short horizon loses.

use std::time::Instant;

use crate::milp::{fallback_record, solve_horizon};
use crate::petal::{EnumerationStop, enumerate};
use crate::state::PlanState;
use crate::{Assignment, Problem, RhtaError, RhtaOptions, SolveStatus};

/// The optimal assignment of `problem`: the horizon MILP with petals as long as the number
/// of servable targets and no cost-to-go, so its optimum is the best plan of all
/// (`docs/rhta.md`). [`RhtaOptions::horizon`] and [`RhtaOptions::cost_to_go`] are ignored.
///
/// Only small instances are practical: dominance keeps one order per target set, except
/// for sets through targets with "after" constraints, and [`RhtaOptions::max_petals`] caps
/// the enumeration. [`RhtaOptions::time_limit`] bounds the whole call, the enumeration
/// included: a limit that stops the cut rounds keeps their best choice
/// ([`SolveStatus::TimeLimit`](crate::SolveStatus::TimeLimit), not proven optimal), or the
/// [`crate::greedy()`] plan where that scores more (a
/// [`SolveStatus::Fallback`](crate::SolveStatus::Fallback) record), and
/// a limit reached before any choice (in the enumeration or the first MILP), like HiGHS
/// failing, falls back to [`crate::greedy()`] with a `tracing::warn!` and a
/// [`SolveStatus::Fallback`](crate::SolveStatus::Fallback) record.
///
/// Errors: invalid options; [`RhtaError::TooManyPetals`], as soon as one vehicle has more
/// petals than the cap.
pub fn exact(problem: &Problem, options: &RhtaOptions) -> Result<Assignment, RhtaError> {
    options.validate()?;
    let started = Instant::now();
    let mut state = PlanState::new(problem);
    let open = state.open_targets(problem).len();
    let deadline = options.deadline(started);
    let petals = match enumerate(problem, &state, open.max(1), options, deadline) {
        Ok(petals) => petals,
        Err(EnumerationStop::TooManyPetals { error, .. }) => return Err(error),
        Err(EnumerationStop::Deadline) => {
            tracing::warn!(
                "exact task assignment: the petal enumeration did not finish within the time limit; falling back to greedy"
            );
            crate::greedy::greedy_until_done(problem, &mut state, options.discount);
            return Ok(crate::rhta::assemble(
                problem,
                &state,
                options.discount,
                vec![fallback_record(0, started)],
            ));
        }
    };
    if petals.is_empty() {
        return Ok(crate::rhta::assemble(
            problem,
            &state,
            options.discount,
            Vec::new(),
        ));
    }
    let record = match solve_horizon(problem, &state, &petals, None, options, started) {
        Ok(choice) => {
            let longest = choice
                .chosen
                .iter()
                .map(|&p| petals.petals[p].targets.len())
                .max()
                .unwrap_or(0);
            // Commit position by position, so every predecessor is committed no later than
            // its followers are.
            for i in 0..longest {
                let visits: Vec<(usize, usize, f64)> = choice
                    .chosen
                    .iter()
                    .enumerate()
                    .filter_map(|(c, &p)| {
                        let petal = &petals.petals[p];
                        petal
                            .targets
                            .get(i)
                            .map(|&j| (petal.vehicle, j, choice.times[c][i]))
                    })
                    .collect();
                state.commit(problem, &visits);
            }
            crate::rhta::visit_what_scored_nothing(problem, &mut state, options.discount);
            choice.record(petals.len(), started)
        }
        Err(why) => {
            tracing::warn!("exact task assignment MILP failed ({why}); falling back to greedy");
            crate::greedy::greedy_until_done(problem, &mut state, options.discount);
            fallback_record(petals.len(), started)
        }
    };
    let assignment = crate::rhta::assemble(problem, &state, options.discount, vec![record]);
    // Stopped before its optimum, the MILP's best choice may score less than the greedy
    // plan (a chain of "after"s, with few rounds in the limit): the baseline keeps the better.
    if assignment.solves[0].status == SolveStatus::TimeLimit {
        let greedy = crate::greedy::greedy(problem, options)?;
        if greedy.score > assignment.score {
            tracing::info!(
                exact = assignment.score,
                greedy = greedy.score,
                "exact task assignment stopped at its time limit below the greedy plan: the \
                 greedy plan is kept"
            );
            let mut solves = assignment.solves;
            solves[0].status = SolveStatus::Fallback;
            return Ok(Assignment { solves, ..greedy });
        }
    }
    Ok(assignment)
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;
    use crate::testing::plane_problem;
    use crate::{
        AfterTarget, RandomInstanceParams, SolveStatus, TargetSpec, TimeWindow, VehicleSpec, plan,
        random_instance, verify,
    };

    /// Three vehicles and six targets with a chain of "after"s: stopped after a few cut
    /// rounds (by a 10 s limit, or here by the cap on rounds), the MILP's best choice scored
    /// 80.7 to 81.0 where the greedy plan scores 82.0. The baseline keeps the greedy plan then,
    /// recorded as a fallback.
    #[test]
    fn stopped_before_its_optimum_the_exact_baseline_keeps_a_better_greedy_plan() {
        let vehicle = |id: u32, speed: f64, kind: &str| {
            let mut spec = VehicleSpec::new(id, speed);
            spec.kind = kind.into();
            spec
        };
        let target = |id: u32, value: f64, after: &[(u32, f64)]| {
            let mut spec = TargetSpec::new(id, value);
            spec.after = after
                .iter()
                .map(|&(target, gap)| AfterTarget { target, gap })
                .collect();
            spec
        };
        let mut rover_only = target(10, 55.5, &[]);
        rover_only.kinds = vec!["rover".into()];
        let mut windowed = target(27, 68.8, &[(10, 31.0)]);
        windowed.window = Some(TimeWindow {
            open: 136.0,
            close: 305.0,
        });
        let mut uav_only = target(2, 145.3, &[]);
        uav_only.kinds = vec!["uav".into()];
        let problem = plane_problem(
            vec![
                (vehicle(1, 1.398, "rover"), (78.79, 27.81)),
                (vehicle(2, 1.354, "uav"), (82.97, 55.67)),
                (vehicle(3, 1.494, "uav"), (35.75, 84.22)),
            ],
            vec![
                (uav_only, (22.45, 2.02)),
                (target(7, 54.7, &[(14, 46.0)]), (19.48, 4.12)),
                (target(9, 10.1, &[]), (53.89, 93.29)),
                (rover_only, (56.15, 86.97)),
                (target(14, 1.7, &[(9, 32.0), (10, 52.0)]), (53.78, 52.64)),
                (windowed, (31.07, 74.5)),
            ],
        );
        // One cut round, so that the stop does not depend on the machine: its choice scores
        // less than greedy's plan, which is kept, and the record says so.
        let options = RhtaOptions {
            discount: 0.98,
            time_limit: None,
            max_cut_rounds: 1,
            ..RhtaOptions::default()
        };
        let best = exact(&problem, &options).unwrap();
        assert!(verify(&problem, &best).is_empty());
        let greedy = crate::greedy(&problem, &options).unwrap();
        assert_eq!(best.solves[0].status, SolveStatus::Fallback);
        assert_eq!(best.score, greedy.score);
        assert_eq!(best.vehicles, greedy.vehicles);
    }

    /// The instance of the report: 4 vehicles and 16 targets, whose exact baseline enumerates
    /// more than 2,000,000 petals for vehicle 1 (45 s in a release build). The enumeration
    /// did not count against the time limit, so a 10 s limit took 45 s and ended in
    /// `TooManyPetals`; at 15 targets, 19 s and a `Fallback` after it.
    fn reported_instance() -> Problem {
        random_instance(&RandomInstanceParams {
            vehicles: 4,
            targets: 16,
            ..RandomInstanceParams::horizon_study(3)
        })
        .problem()
        .unwrap()
    }

    fn assert_fell_back_before_any_milp(problem: &Problem, assignment: &Assignment) {
        assert!(verify(problem, assignment).is_empty());
        let record = assignment.solves[0];
        assert_eq!(record.status, SolveStatus::Fallback, "{record:?}");
        // No MILP columns: the enumeration did not finish.
        assert_eq!(record.petals, 0, "{record:?}");
        assert_eq!(
            assignment.assigned_count() + assignment.unassigned.len(),
            problem.targets().len()
        );
    }

    #[test]
    fn a_time_limit_reached_in_the_enumeration_falls_back_to_greedy() {
        let problem = reported_instance();
        let options = RhtaOptions {
            time_limit: Some(Duration::from_millis(200)),
            ..RhtaOptions::default()
        };
        let assignment = exact(&problem, &options).unwrap();
        assert_eq!(assignment.solves.len(), 1);
        assert_fell_back_before_any_milp(&problem, &assignment);
        assert_eq!(assignment.assigned_count(), 16);
        // The same in RHTA's horizons: m = 8 enumerated for 16 s before its fallback.
        let options = RhtaOptions {
            horizon: 8,
            ..options
        };
        let assignment = plan(&problem, &options).unwrap();
        assert_fell_back_before_any_milp(&problem, &assignment);
    }

    #[test]
    fn a_zero_time_limit_enumerates_nothing() {
        let problem = plane_problem(
            vec![(VehicleSpec::new(1, 1.0), (0.0, 0.0))],
            vec![
                (TargetSpec::new(1, 100.0), (0.0, 10.0)),
                (TargetSpec::new(2, 100.0), (0.0, 20.0)),
            ],
        );
        let options = RhtaOptions {
            time_limit: Some(Duration::ZERO),
            ..RhtaOptions::default()
        };
        let assignment = exact(&problem, &options).unwrap();
        assert_fell_back_before_any_milp(&problem, &assignment);
        assert_eq!(assignment.vehicles[0].targets, vec![1, 2]);
    }

    #[test]
    fn the_petal_cap_is_an_error() {
        let options = RhtaOptions {
            max_petals: 50_000,
            ..RhtaOptions::default()
        };
        assert_eq!(
            exact(&reported_instance(), &options).unwrap_err(),
            RhtaError::TooManyPetals {
                vehicle: 1,
                horizon: 16,
                limit: 50_000
            }
        );
    }
}
