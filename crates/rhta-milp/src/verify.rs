//! An independent check of an assignment against its problem: every capability, window,
//! travel time and "after" gap at the reported arrival times, each target at most once,
//! and the score.

use std::collections::HashMap;

use crate::schedule::on_or_behind_a_cycle;
use crate::{Assignment, Problem, TIME_TOLERANCE};

/// Everything wrong with `assignment` as a plan of `problem`; empty when the schedule is
/// feasible and its score is right under its own [`Assignment::discount`].
///
/// Checked: the discount in (0, 1]; known vehicle and target ids; one arrival per visit;
/// each target visited at most once; the vehicle's kind allowed by the target; each
/// arrival no earlier than the previous one (or the vehicle's availability) plus the
/// travel time; each arrival inside the target's window; each "after" predecessor visited,
/// at least the gap before; no cycle through the vehicles' orders and the "after"s (at one
/// place with zero gaps the times hold, but each visit waits for one that waits for it);
/// every target either visited or listed as unassigned, not
/// both; the score equal to `sum value * discount^(arrival - t0)`, `t0` the
/// [`Problem::planning_time`] (relative 1e-9). Inequalities allow [`TIME_TOLERANCE`].
/// Every comparison fails on NaN: a NaN arrival, score or discount is reported (and a NaN
/// arrival also makes the visits' sum disagree with the score).
///
/// To check a plan against the discount you meant, compare [`Assignment::discount`] with
/// it too: the planners record [`RhtaOptions::discount`](crate::RhtaOptions::discount).
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "every check is `!(what must hold)`, so that NaN fails it"
)]
pub fn verify(problem: &Problem, assignment: &Assignment) -> Vec<String> {
    let discount = assignment.discount;
    let mut problems = Vec::new();
    if !(discount > 0.0 && discount <= 1.0) {
        problems.push(format!("discount {discount} is not in (0, 1]"));
    }
    let mut visit: HashMap<usize, f64> = HashMap::new();
    // Where each visit stands: its vehicle, and its place in that vehicle's order.
    let mut place: HashMap<usize, (usize, usize)> = HashMap::new();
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
        for (order, (&id, &arrival)) in plan.targets.iter().zip(&plan.arrivals).enumerate() {
            let Some(j) = problem.target_index(id) else {
                problems.push(format!("vehicle {}: unknown target {id}", plan.id));
                continue;
            };
            place.insert(j, (v, order));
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
            if !(arrival >= earliest - TIME_TOLERANCE) {
                problems.push(format!(
                    "target {id}: vehicle {} arrives at {arrival} but cannot be there before {earliest}",
                    plan.id
                ));
            }
            let (open, close) = problem.window(j);
            if !(arrival >= open - TIME_TOLERANCE && arrival <= close + TIME_TOLERANCE) {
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
                Some(&t) if !(arrival >= t + gap - TIME_TOLERANCE) => problems.push(format!(
                    "target {id}: arrival {arrival} is less than {gap} after target {pred}'s {t}"
                )),
                Some(_) => {}
            }
        }
    }
    if let Some(cycle) = order_cycle(problem, assignment, &place) {
        let ids: Vec<String> = cycle
            .iter()
            .map(|&j| problem.targets[j].id.to_string())
            .collect();
        problems.push(format!(
            "targets {}: each vehicle's order and the \"after\"s form a cycle: none can be \
             visited first",
            ids.join(", ")
        ));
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
    if !((score - assignment.score).abs() <= 1e-9 * score.abs().max(1.0)) {
        problems.push(format!(
            "score {} but the visits add up to {score}",
            assignment.score
        ));
    }
    problems
}

/// The visited targets on or behind a cycle of the visits' order, if there is one: each
/// vehicle's visit before its next, each predecessor before its follower (indices, by
/// index).
fn order_cycle(
    problem: &Problem,
    assignment: &Assignment,
    place: &HashMap<usize, (usize, usize)>,
) -> Option<Vec<usize>> {
    // The visited targets by index, numbered densely in ascending order.
    let mut visited: Vec<usize> = place.keys().copied().collect();
    visited.sort_unstable();
    let dense: HashMap<usize, usize> = visited.iter().enumerate().map(|(u, &j)| (j, u)).collect();
    let mut edges: Vec<(usize, usize)> = Vec::new();
    for plan in &assignment.vehicles {
        let order: Vec<usize> = plan
            .targets
            .iter()
            .filter_map(|&id| problem.target_index(id))
            .collect();
        edges.extend(
            order
                .windows(2)
                .map(|pair| (dense[&pair[0]], dense[&pair[1]])),
        );
    }
    for (u, &j) in visited.iter().enumerate() {
        for &(k, _) in &problem.predecessors[j] {
            if let Some(&w) = dense.get(&k) {
                edges.push((w, u));
            }
        }
    }
    let left: Vec<usize> = on_or_behind_a_cycle(visited.len(), &edges)
        .into_iter()
        .map(|u| visited[u])
        .collect();
    (!left.is_empty()).then_some(left)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::plane_problem;
    use crate::{RhtaOptions, TargetSpec, VehicleSpec, greedy, plan};

    fn problem() -> Problem {
        plane_problem(
            vec![(VehicleSpec::new(1, 1.0), (0.0, 0.0))],
            vec![
                (TargetSpec::new(1, 100.0), (0.0, 10.0)),
                (TargetSpec::new(2, 100.0), (0.0, 20.0)),
            ],
        )
    }

    /// `verify` of `problem()`'s plan after `change`: what it reports.
    fn check(change: impl FnOnce(&mut Assignment)) -> Vec<String> {
        let problem = problem();
        let mut assignment = plan(&problem, &RhtaOptions::default()).unwrap();
        assert!(verify(&problem, &assignment).is_empty());
        change(&mut assignment);
        verify(&problem, &assignment)
    }

    fn mentions(problems: &[String], what: &str) -> bool {
        problems.iter().any(|p| p.contains(what))
    }

    #[test]
    fn a_nan_score_is_reported() {
        // `(score - NaN).abs() > tolerance` is false, so a NaN score passed.
        let problems = check(|a| a.score = f64::NAN);
        assert!(mentions(&problems, "score NaN"), "{problems:?}");
    }

    #[test]
    fn a_nan_arrival_is_reported_and_so_is_the_score_it_breaks() {
        // The visits' sum became NaN, and the score check let NaN through.
        let problems = check(|a| a.vehicles[0].arrivals[1] = f64::NAN);
        assert!(mentions(&problems, "arrives at NaN"), "{problems:?}");
        assert!(mentions(&problems, "add up to NaN"), "{problems:?}");
    }

    #[test]
    fn a_discount_outside_its_range_or_nan_is_reported() {
        for bad in [f64::NAN, 0.0, -0.5, 1.5, f64::INFINITY] {
            let problems = check(|a| a.discount = bad);
            assert!(
                mentions(&problems, &format!("discount {bad} is not in (0, 1]")),
                "{bad}: {problems:?}"
            );
        }
        // Both NaN: the score is wrong too, however it is computed.
        let problems = check(|a| {
            a.discount = f64::NAN;
            a.score = f64::NAN;
        });
        assert!(mentions(&problems, "score NaN"), "{problems:?}");
    }

    #[test]
    fn the_score_is_checked_under_the_assignments_own_discount() {
        // Before, the caller passed the discount alongside, and a plan made with 0.9
        // checked under the default 0.995 was "wrong".
        let problem = problem();
        let options = RhtaOptions {
            discount: 0.9,
            ..RhtaOptions::default()
        };
        for assignment in [
            plan(&problem, &options).unwrap(),
            crate::exact(&problem, &options).unwrap(),
            greedy(&problem, &options).unwrap(),
        ] {
            assert_eq!(assignment.discount, 0.9);
            assert!(verify(&problem, &assignment).is_empty(), "{assignment:?}");
        }
        let problems = check(|a| a.discount = 0.9);
        assert!(mentions(&problems, "add up to"), "{problems:?}");
    }
}
