//! An independent check of an assignment against its problem: every capability, window,
//! travel time and "after" gap at the reported arrival times, each target at most once,
//! and the score.

use std::collections::HashMap;

use crate::{Assignment, Problem, TIME_TOLERANCE};

/// Everything wrong with `assignment` as a plan of `problem` under `discount`; empty when
/// the schedule is feasible and its score is right.
///
/// Checked: known vehicle and target ids; one arrival per visit; each target visited at
/// most once; the vehicle's kind allowed by the target; each arrival no earlier than the
/// previous one (or the vehicle's availability) plus the travel time; each arrival inside
/// the target's window; each "after" predecessor visited, at least the gap before; every
/// target either visited or listed as unassigned, not both; the score equal to
/// `sum value * discount^(arrival - t0)`, `t0` the [`Problem::planning_time`] (relative
/// 1e-9). Inequalities allow [`TIME_TOLERANCE`].
pub fn verify(problem: &Problem, assignment: &Assignment, discount: f64) -> Vec<String> {
    let mut problems = Vec::new();
    let mut visit: HashMap<usize, f64> = HashMap::new();
    let mut score = 0.0;
    for plan in &assignment.vehicles {
        let Some(v) = problem.vehicle_index(plan.id) else {
            problems.push(format!("vehicle {}: unknown", plan.id));
            continue;
        };
        if plan.targets.len() != plan.arrivals.len() {
            problems.push(format!(
                "vehicle {}: {} targets but {} arrivals",
                plan.id,
                plan.targets.len(),
                plan.arrivals.len()
            ));
            continue;
        }
        let vehicle = &problem.vehicles[v];
        let mut previous: Option<(usize, f64)> = None;
        for (&id, &arrival) in plan.targets.iter().zip(&plan.arrivals) {
            let Some(j) = problem.target_index(id) else {
                problems.push(format!("vehicle {}: unknown target {id}", plan.id));
                continue;
            };
            if visit.insert(j, arrival).is_some() {
                problems.push(format!("target {id}: visited more than once"));
            }
            if !problem.capable[v][j] {
                problems.push(format!(
                    "target {id}: vehicle {} of kind {:?} may not visit it",
                    plan.id, vehicle.kind
                ));
            }
            let earliest = match previous {
                None => vehicle.available_at + problem.start_travel(v, j),
                Some((i, t)) => t + problem.target_travel(v, i, j),
            };
            // NaN arrivals fail too.
            if arrival.is_nan() || arrival < earliest - TIME_TOLERANCE {
                problems.push(format!(
                    "target {id}: vehicle {} arrives at {arrival} but cannot be there before {earliest}",
                    plan.id
                ));
            }
            let (open, close) = problem.window(j);
            if arrival < open - TIME_TOLERANCE || arrival > close + TIME_TOLERANCE {
                problems.push(format!(
                    "target {id}: arrival {arrival} outside its window [{open}, {close}]"
                ));
            }
            score += problem.visit_score(j, arrival, discount);
            previous = Some((j, arrival));
        }
    }
    for (&j, &arrival) in &visit {
        for &(k, gap) in &problem.predecessors[j] {
            let (id, pred) = (problem.targets[j].id, problem.targets[k].id);
            match visit.get(&k) {
                None => problems.push(format!(
                    "target {id}: visited, but target {pred} it must follow is not"
                )),
                Some(&t) if arrival < t + gap - TIME_TOLERANCE => problems.push(format!(
                    "target {id}: arrival {arrival} is less than {gap} after target {pred}'s {t}"
                )),
                Some(_) => {}
            }
        }
    }
    for u in &assignment.unassigned {
        match problem.target_index(u.id) {
            None => problems.push(format!("unassigned target {}: unknown", u.id)),
            Some(j) if visit.contains_key(&j) => {
                problems.push(format!("target {}: both visited and unassigned", u.id))
            }
            Some(_) => {}
        }
    }
    let listed = visit.len() + assignment.unassigned.len();
    if listed != problem.targets.len() {
        problems.push(format!(
            "{} targets, but {} visited and {} unassigned",
            problem.targets.len(),
            visit.len(),
            assignment.unassigned.len()
        ));
    }
    if (score - assignment.score).abs() > 1e-9 * score.abs().max(1.0) {
        problems.push(format!(
            "score {} but the visits add up to {score}",
            assignment.score
        ));
    }
    problems
}
