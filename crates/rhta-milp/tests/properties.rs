//! Property tests on random small instances: every schedule RHTA or the exact baseline
//! returns is feasible, a target reported `not_reached` really is out of every vehicle's
//! reach after its last visit, RHTA never beats the exact optimum, RHTA with a horizon covering
//! every target equals it, the exact baseline equals brute force over all plans, and at one
//! place with zero gaps the visits' order has no cycle.

use proptest::prelude::*;
use uavplan_rhta::{
    AfterTarget, Assignment, Problem, RandomInstanceParams, RhtaOptions, SolveStatus,
    TIME_TOLERANCE, TargetSpec, UnassignedReason, VehicleSpec, exact, plan, random_instance,
    verify,
};

/// The best score over every plan (each target to a vehicle or to none, every visiting
/// order), each plan flown at its earliest schedule, arrivals measured from the planning
/// moment. Independent of the crate's MILP.
fn brute_force(problem: &Problem, discount: f64) -> f64 {
    let n = problem.targets().len();
    let vehicles = problem.vehicles().len();
    let mut best = 0.0f64;
    let mut owner = vec![0usize; n]; // 0 = nobody, v + 1 = vehicle v
    loop {
        let mut sets: Vec<Vec<usize>> = vec![Vec::new(); vehicles];
        for (j, &o) in owner.iter().enumerate() {
            if o > 0 {
                sets[o - 1].push(j);
            }
        }
        let mut orders = sets.clone();
        permute_all(&mut orders, 0, &mut |sequences| {
            if let Some(score) = evaluate(problem, sequences, discount) {
                best = best.max(score);
            }
        });
        // Next owner vector (base vehicles + 1 counter).
        let mut k = 0;
        loop {
            if k == n {
                return best;
            }
            owner[k] += 1;
            if owner[k] <= vehicles {
                break;
            }
            owner[k] = 0;
            k += 1;
        }
    }
}

/// The targets reported `not_reached` that some vehicle could still visit after its last
/// visit (all their predecessors visited, within their window): each a false reason.
fn reachable_but_not_reached(problem: &Problem, assignment: &Assignment) -> Vec<u32> {
    let targets = problem.targets();
    let index = |id: u32| targets.iter().position(|t| t.id == id).unwrap();
    let mut visit_time = vec![None; targets.len()];
    for plan in &assignment.vehicles {
        for (&id, &t) in plan.targets.iter().zip(&plan.arrivals) {
            visit_time[index(id)] = Some(t);
        }
    }
    let mut false_reasons = Vec::new();
    for u in &assignment.unassigned {
        if u.reason != UnassignedReason::NotReached {
            continue;
        }
        let j = index(u.id);
        let mut ready_after = targets[j].window.map_or(0.0, |w| w.open);
        let mut predecessors_visited = true;
        for a in &targets[j].after {
            match visit_time[index(a.target)] {
                Some(t) => ready_after = ready_after.max(t + a.gap),
                None => predecessors_visited = false,
            }
        }
        if !predecessors_visited {
            continue;
        }
        let close = targets[j].window.map_or(f64::INFINITY, |w| w.close);
        let reachable = assignment.vehicles.iter().enumerate().any(|(v, plan)| {
            let (from, free) = match (plan.targets.last(), plan.arrivals.last()) {
                (Some(&id), Some(&t)) => (Some(index(id)), t),
                _ => (None, problem.vehicles()[v].available_at),
            };
            let arrival = (free + problem.travel_time(v, from, j)).max(ready_after);
            problem.may_visit(v, j) && arrival.is_finite() && arrival <= close + TIME_TOLERANCE
        });
        if reachable {
            false_reasons.push(u.id);
        }
    }
    false_reasons
}

/// Calls `f` with every combination of orders of the vehicles' sequences from `v` on.
fn permute_all(sequences: &mut Vec<Vec<usize>>, v: usize, f: &mut dyn FnMut(&[Vec<usize>])) {
    if v == sequences.len() {
        f(sequences);
        return;
    }
    let len = sequences[v].len();
    permute(sequences, v, 0, len, f);
}

fn permute(
    sequences: &mut Vec<Vec<usize>>,
    v: usize,
    k: usize,
    len: usize,
    f: &mut dyn FnMut(&[Vec<usize>]),
) {
    if k == len {
        permute_all(sequences, v + 1, f);
        return;
    }
    for i in k..len {
        sequences[v].swap(k, i);
        permute(sequences, v, k + 1, len, f);
        sequences[v].swap(k, i);
    }
}

/// The score of flying `sequences` at the earliest times, or `None` if infeasible.
fn evaluate(problem: &Problem, sequences: &[Vec<usize>], discount: f64) -> Option<f64> {
    let targets = problem.targets();
    let n = targets.len();
    let mut visited = vec![false; n];
    for (v, sequence) in sequences.iter().enumerate() {
        for &j in sequence {
            if !problem.may_visit(v, j) {
                return None;
            }
            visited[j] = true;
        }
    }
    let index = |id: u32| targets.iter().position(|t| t.id == id).unwrap();
    for (j, t) in targets.iter().enumerate() {
        if visited[j] && t.after.iter().any(|a| !visited[index(a.target)]) {
            return None;
        }
    }
    // Fixed-point iteration of the earliest times; no convergence means a deadlock cycle.
    let mut time = vec![f64::NEG_INFINITY; n];
    let mut converged = false;
    for _ in 0..=n + 1 {
        let mut changed = false;
        for (v, sequence) in sequences.iter().enumerate() {
            let mut previous: Option<usize> = None;
            let mut at = problem.vehicles()[v].available_at;
            for &j in sequence {
                let mut t = at + problem.travel_time(v, previous, j);
                if let Some(w) = targets[j].window {
                    t = t.max(w.open);
                }
                for a in &targets[j].after {
                    t = t.max(time[index(a.target)] + a.gap);
                }
                if t != time[j] {
                    changed = true;
                    time[j] = t;
                }
                at = t;
                previous = Some(j);
            }
        }
        if !changed {
            converged = true;
            break;
        }
    }
    if !converged {
        return None;
    }
    let mut score = 0.0;
    for j in 0..n {
        if !visited[j] {
            continue;
        }
        if !time[j].is_finite() {
            return None;
        }
        if let Some(w) = targets[j].window
            && time[j] > w.close + TIME_TOLERANCE
        {
            return None;
        }
        score += targets[j].value * discount.powf(time[j] - problem.planning_time());
    }
    Some(score)
}

/// Random instances of up to `vehicles` vehicles, `targets` targets and `after` "after"
/// constraints, with 0-2 obstacles, 1-2 kinds and up to 70% windows.
fn instance(
    vehicles: usize,
    targets: usize,
    after: usize,
) -> impl Strategy<Value = RandomInstanceParams> {
    (
        1usize..=vehicles,
        1usize..=targets,
        0usize..=2,
        1usize..=2,
        0.0f64..0.7,
        0usize..=after,
        any::<u64>(),
    )
        .prop_map(
            |(vehicles, targets, obstacles, kinds, windows, after, seed)| RandomInstanceParams {
                vehicles,
                targets,
                obstacles,
                kinds,
                windows,
                after,
                seed,
            },
        )
}

/// Vehicles and targets all at one place, "after"s with zero gaps (each on targets earlier in
/// the list, so they form no cycle of their own) and kinds: every time of a plan may be 0,
/// and only the order of the visits tells a follower from its predecessor.
fn one_place_instance() -> impl Strategy<Value = Problem> {
    (
        proptest::collection::vec(any::<bool>(), 2..=3),
        proptest::collection::vec((1u32..100, 0u8..3, any::<u8>()), 3..=6),
    )
        .prop_map(|(rovers, targets)| {
            let kind = |rover: bool| if rover { "rover" } else { "uav" };
            let vehicles = rovers
                .iter()
                .enumerate()
                .map(|(v, &rover)| {
                    let mut spec = VehicleSpec::new(v as u32 + 1, 1.0);
                    spec.kind = kind(rover).into();
                    spec
                })
                .collect();
            let id = |i: usize| 3 * i as u32 + 4;
            let targets = targets
                .iter()
                .enumerate()
                .map(|(i, &(value, kinds, mask))| {
                    let mut spec = TargetSpec::new(id(i), f64::from(value));
                    if kinds > 0 {
                        spec.kinds = vec![kind(kinds == 1).into()];
                    }
                    spec.after = (0..i)
                        .filter(|e| mask & (1 << e) != 0)
                        .map(|e| AfterTarget {
                            target: id(e),
                            gap: 0.0,
                        })
                        .collect();
                    spec
                })
                .collect();
            Problem::new(vehicles, targets, |_, _| Some(0.0)).unwrap()
        })
}

fn close(a: f64, b: f64) -> bool {
    // The MILPs stop at a relative gap of 1e-6.
    (a - b).abs() <= 1e-5 * a.abs().max(b.abs()).max(1e-9)
}

proptest! {
    // HiGHS takes tens of milliseconds per cut round on these models (see docs/rhta.md,
    // "Known limits"), so the cases are few and small.
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    #[test]
    fn every_schedule_is_feasible_and_rhta_never_beats_exact(
        params in instance(3, 5, 2),
        m in 1usize..=3,
    ) {
        let problem = random_instance(&params).problem().unwrap();
        let options = RhtaOptions { horizon: m, discount: 0.98, ..RhtaOptions::default() };
        let rhta = plan(&problem, &options).unwrap();
        let violations = verify(&problem, &rhta);
        prop_assert!(violations.is_empty(), "RHTA m = {}: {:#?}\n{:#?}", m, violations, rhta);
        let best = exact(&problem, &options).unwrap();
        let violations = verify(&problem, &best);
        prop_assert!(violations.is_empty(), "exact: {:#?}\n{:#?}", violations, best);
        prop_assert_eq!(rhta.discount, options.discount);
        prop_assert_eq!(best.discount, options.discount);
        for assignment in [&rhta, &best] {
            let false_reasons = reachable_but_not_reached(&problem, assignment);
            prop_assert!(false_reasons.is_empty(), "reachable: {:?}\n{:#?}",
                false_reasons, assignment);
        }
        // The bound needs the exact optimum, not a time-limited incumbent.
        prop_assume!(best.solves.iter().all(|s| s.status == SolveStatus::Optimal));
        prop_assert!(rhta.score <= best.score * (1.0 + 1e-5) + 1e-9,
            "RHTA {} > exact {}", rhta.score, best.score);
    }

    #[test]
    fn rhta_with_the_whole_horizon_equals_exact_equals_brute_force(params in instance(2, 4, 1)) {
        let problem = random_instance(&params).problem().unwrap();
        let options = RhtaOptions {
            horizon: params.targets,
            discount: 0.98,
            ..RhtaOptions::default()
        };
        let best = exact(&problem, &options).unwrap();
        let rhta = plan(&problem, &options).unwrap();
        // Equality needs every solve proven optimal (no time limit reached).
        let optimal =
            |a: &Assignment| a.solves.iter().all(|s| s.status == SolveStatus::Optimal);
        prop_assert!(optimal(&best) && optimal(&rhta), "{:?} {:?}", best.solves, rhta.solves);
        let oracle = brute_force(&problem, options.discount);
        prop_assert!(close(best.score, oracle), "exact {} vs brute force {}", best.score, oracle);
        prop_assert!(close(rhta.score, best.score), "RHTA {} vs exact {}\n{:#?}\n{:#?}",
            rhta.score, best.score, rhta, best);
    }

    /// At one place with zero gaps every time holds at t = 0, but the visits' order may
    /// still have a cycle through two vehicles (vehicle 1's [13], vehicle 2's [10, 7, 4],
    /// with 13 after 4 and 7 after 13: each visit waits for one that waits for it, and the
    /// mission deadlocked). `verify` checks the orders with the "after"s.
    #[test]
    fn at_one_place_the_visits_order_has_no_cycle(
        problem in one_place_instance(),
        m in 1usize..=3,
    ) {
        let options = RhtaOptions { horizon: m, ..RhtaOptions::default() };
        for assignment in [plan(&problem, &options).unwrap(), exact(&problem, &options).unwrap()] {
            let violations = verify(&problem, &assignment);
            prop_assert!(violations.is_empty(), "m = {}: {:#?}\n{:#?}", m, violations, assignment);
        }
    }
}
