//! The exact baseline: the full-permutation MILP, one petal per vehicle over every ordered
//! subset of the targets, solved once. It measures what RHTA's short horizon loses.

use std::time::Instant;

use crate::milp::{fallback_record, solve_horizon};
use crate::petal::enumerate;
use crate::state::PlanState;
use crate::{Assignment, Problem, RhtaError, RhtaOptions};

/// The optimal assignment of `problem`: the horizon MILP with petals as long as the number
/// of servable targets and no cost-to-go, so its optimum is the best plan of all
/// (`docs/rhta.md`). [`RhtaOptions::horizon`] and [`RhtaOptions::cost_to_go`] are ignored.
///
/// Only small instances are practical: dominance keeps one order per target set, except
/// for sets through targets with "after" constraints, and [`RhtaOptions::max_petals`] caps
/// the enumeration. HiGHS failing falls back to [`crate::greedy()`] with a `tracing::warn!`
/// and a [`SolveStatus::Fallback`](crate::SolveStatus::Fallback) record.
///
/// Errors: invalid options; [`RhtaError::TooManyPetals`].
pub fn exact(problem: &Problem, options: &RhtaOptions) -> Result<Assignment, RhtaError> {
    options.validate()?;
    let mut state = PlanState::new(problem);
    let open = state.open_targets(problem).len();
    let started = Instant::now();
    let petals = enumerate(problem, &state, open.max(1), options)?;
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
    Ok(crate::rhta::assemble(
        problem,
        &state,
        options.discount,
        vec![record],
    ))
}
