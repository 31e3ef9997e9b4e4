//! The greedy assignment: the planner's fallback when HiGHS fails, and a baseline.
//!
//! Each round gives every vehicle at most one more target, best discounted score first,
//! among the targets whose predecessors are all visited already (so a greedy round never
//! leaves an obligation behind).

use crate::state::PlanState;
use crate::{Assignment, Problem, RhtaError, RhtaOptions, TIME_TOLERANCE};

/// One greedy round from `state`: `(vehicle, target, arrival)` visits, at most one per
/// vehicle and per target.
pub(crate) fn greedy_round(
    problem: &Problem,
    state: &PlanState,
    discount: f64,
) -> Vec<(usize, usize, f64)> {
    let mut candidates: Vec<(f64, usize, usize, f64)> = Vec::new();
    for v in 0..problem.vehicles.len() {
        for j in state.open_targets(problem) {
            if !problem.capable[v][j] {
                continue;
            }
            let mut arrival =
                (state.ready[v] + state.travel(problem, v, j)).max(problem.window(j).0);
            let mut ready = true;
            for &(k, gap) in &problem.predecessors[j] {
                match state.committed[k] {
                    Some((_, t)) => arrival = arrival.max(t + gap),
                    None => ready = false,
                }
            }
            if ready && arrival.is_finite() && arrival <= state.deadline[j] + TIME_TOLERANCE {
                let score = problem.visit_score(j, arrival, discount);
                candidates.push((score, v, j, arrival));
            }
        }
    }
    // Best score first; ties by vehicle and target index, so the result is deterministic.
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut vehicle_used = vec![false; problem.vehicles.len()];
    let mut target_used = vec![false; problem.targets.len()];
    let mut visits = Vec::new();
    for (_, v, j, arrival) in candidates {
        if !vehicle_used[v] && !target_used[j] {
            vehicle_used[v] = true;
            target_used[j] = true;
            visits.push((v, j, arrival));
        }
    }
    visits
}

/// Greedy rounds from `state` until no vehicle can visit anything more.
pub(crate) fn greedy_until_done(problem: &Problem, state: &mut PlanState, discount: f64) {
    loop {
        let visits = greedy_round(problem, state, discount);
        if visits.is_empty() {
            return;
        }
        state.commit(problem, &visits);
    }
}

/// The greedy assignment of the whole problem (no MILP; `solves` is empty). Only
/// [`RhtaOptions::discount`] matters.
pub fn greedy(problem: &Problem, options: &RhtaOptions) -> Result<Assignment, RhtaError> {
    options.validate()?;
    let mut state = PlanState::new(problem);
    greedy_until_done(problem, &mut state, options.discount);
    Ok(crate::rhta::assemble(
        problem,
        &state,
        options.discount,
        Vec::new(),
    ))
}
