//! Bertsimas-Sim with bounds: the subproblems of [`crate::bertsimas_sim_lee_kwon`] (or of
//! [`crate::bertsimas_sim`] for a fractional Gamma), solved only where they could beat the
//! best `G` found so far. Same objective, a fraction of the work.
//!
//! With thresholds `t_0 < t_1 < ... < t_K`, `G(t) = Gamma t + SP(t)` and `SP(t)` the shortest
//! path under `c_l + max(d - t, 0)`, which only falls as `t` grows:
//! - for every `t_k` strictly between two solved thresholds `t_i < t_j`,
//!   `G(t_k) >= Gamma t_{i+1} + SP(t_j)`, and always `G(t_k) >= Gamma t_k + SP_l`, with
//!   `SP_l` the shortest path at lower costs;
//! - within a subproblem, the search (from the goal) may stop as soon as every unsettled
//!   label exceeds `Z - Gamma t`, `Z` the least `G` found so far, since that subproblem can
//!   no longer reach `Z`; its `SP(t)` is then known to exceed the cut.
//!
//! Each subproblem is an A* search guided by the lower-cost distance from the origin, a
//! consistent potential because every subproblem weight is at least the lower cost; with the
//! cut, it settles only nodes through which a path could still beat `Z`.
//!
//! The search solves every 16th threshold (`GRID`) and both ends, then repeatedly splits
//! each gap between solved thresholds whose bound does not exceed `Z`, until none is left.
//! A threshold is dropped only when its bound exceeds `Z` strictly, so every threshold whose
//! `G` equals the optimum is solved and the tie rule of `bertsimas_sim` (largest threshold)
//! holds. Each round's subproblems run in parallel and `Z` changes only between rounds, so
//! the work and the answer do not depend on the thread count.

use rayon::prelude::*;

use crate::dijkstra::{distances_from, guided_single_pair_within};
use crate::lee_kwon::lee_kwon_thresholds;
use crate::{BertsimasSimRoute, Path, PlanError, UncertainGraph};

/// Spacing of the first round of solved thresholds.
const GRID: usize = 16;

/// What is known of one threshold's subproblem.
#[derive(Clone, Debug)]
enum Known {
    /// Not solved yet.
    Open,
    /// Solved: `G` and its path.
    Solved(f64, Path),
    /// Cut short: `SP(t)` exceeds this.
    Above(f64),
}

impl Known {
    /// A lower bound of `SP(t)` (None when not solved).
    fn shortest_path_bound(&self, gamma: f64, t: f64) -> Option<f64> {
        match self {
            Known::Open => None,
            Known::Solved(g, _) => Some(g - gamma * t),
            Known::Above(cut) => Some(*cut),
        }
    }
}

/// Bertsimas-Sim with bound pruning (see the module docs): the objective of
/// [`crate::bertsimas_sim`] (to rounding), from the Lee-Kwon sequence when Gamma is an
/// integer and from every distinct deviation otherwise. `subproblems` counts the searches
/// started, the one at lower costs included. None when there is no path.
///
/// Errors: unknown origin or goal; `gamma` negative or not finite.
pub fn bertsimas_sim_pruned(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    gamma: f64,
) -> Result<Option<BertsimasSimRoute>, PlanError> {
    PlanError::check_node("origin", origin, graph.node_count())?;
    PlanError::check_node("goal", goal, graph.node_count())?;
    PlanError::check_non_negative("gamma", gamma)?;
    if !graph.connects(origin, goal) {
        return Ok(None);
    }
    let arcs = graph.arcs();
    let mut thresholds: Vec<f64> = if gamma.fract() == 0.0 {
        lee_kwon_thresholds(graph, gamma)
    } else {
        let mut all: Vec<f64> = arcs.iter().map(|a| a.deviation()).collect();
        all.push(0.0);
        all
    };
    thresholds.sort_by(f64::total_cmp);
    thresholds.dedup();
    let last = thresholds.len() - 1;
    // Lower-cost distances from the origin: SP_l, and the A* potential of every subproblem
    // (a subproblem's weights are at least the lower costs, so it never overestimates).
    let from_origin = distances_from(graph, origin, |e| arcs[e.arc as usize].lower())?;
    let lower_length = from_origin[goal];
    let mut known = vec![Known::Open; thresholds.len()];
    let mut best = f64::INFINITY;
    let mut subproblems = 1;
    let mut round: Vec<usize> = (0..=last).step_by(GRID).collect();
    if round.last() != Some(&last) {
        round.push(last);
    }
    while !round.is_empty() {
        // A threshold whose own bound already exceeds the best is not solved; all that is
        // known of it is SP(t) >= SP_l.
        round.retain(|&k| {
            let live = gamma * thresholds[k] + lower_length <= best;
            if !live {
                known[k] = Known::Above(lower_length);
            }
            live
        });
        subproblems += round.len();
        let cut = best;
        let results: Vec<Result<Known, PlanError>> = round
            .par_iter()
            .map(|&k| {
                let t = thresholds[k];
                let limit = cut - gamma * t;
                let found = guided_single_pair_within(
                    graph,
                    origin,
                    goal,
                    limit,
                    |e| {
                        let arc = &arcs[e.arc as usize];
                        arc.lower() + (arc.deviation() - t).max(0.0)
                    },
                    |node| from_origin[node],
                )?;
                Ok(match found {
                    Some((length, path)) => Known::Solved(gamma * t + length, path),
                    None => Known::Above(limit),
                })
            })
            .collect();
        for (&k, result) in round.iter().zip(results) {
            let result = result?;
            if let Known::Solved(g, _) = result {
                best = best.min(g);
            }
            known[k] = result;
        }
        round = next_round(&thresholds, &known, gamma, lower_length, best);
    }
    let mut winner: Option<(f64, usize)> = None;
    for (k, entry) in known.iter().enumerate() {
        if let Known::Solved(g, _) = entry
            && winner.is_none_or(|(w, _)| *g <= w)
        {
            // Increasing thresholds and `<=`: the largest threshold among equal G wins.
            winner = Some((*g, k));
        }
    }
    Ok(winner.map(|(objective, k)| {
        let Known::Solved(_, path) = known[k].clone() else {
            unreachable!("the winner was solved")
        };
        BertsimasSimRoute {
            path,
            gamma,
            objective,
            threshold: thresholds[k],
            subproblems,
        }
    }))
}

/// The middle of every gap between known thresholds whose bound does not exceed `best`.
fn next_round(
    thresholds: &[f64],
    known: &[Known],
    gamma: f64,
    lower_length: f64,
    best: f64,
) -> Vec<usize> {
    let mut round = Vec::new();
    let mut left: Option<usize> = None;
    for (j, entry) in known.iter().enumerate() {
        let Some(right_bound) = entry.shortest_path_bound(gamma, thresholds[j]) else {
            continue;
        };
        if let Some(i) = left
            && j > i + 1
        {
            let first = i + 1;
            let bound = (gamma * thresholds[first] + right_bound)
                .max(gamma * thresholds[first] + lower_length);
            if bound <= best {
                round.push(first + (j - first) / 2);
            }
        }
        left = Some(j);
    }
    round
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bertsimas_sim;
    use crate::generators::{Thesis36Params, thesis_3_6};

    fn check(nodes: usize, seed: u64, gamma: f64) {
        let problem = thesis_3_6(&Thesis36Params::new(nodes, seed)).unwrap();
        let (g, o, t) = (problem.graph(), problem.origin(), problem.goal());
        let full = bertsimas_sim(g, o, t, gamma).unwrap().unwrap();
        let pruned = bertsimas_sim_pruned(g, o, t, gamma).unwrap().unwrap();
        assert!(
            (full.objective - pruned.objective).abs() <= 1e-12 * full.objective,
            "{nodes} nodes, gamma {gamma}: {} against {}",
            pruned.objective,
            full.objective
        );
        assert!(pruned.subproblems < full.subproblems);
    }

    #[test]
    fn same_objective_with_fewer_subproblems() {
        check(30, 1, 8.0);
        check(30, 2, 2.5);
        check(50, 3, 0.0);
        check(50, 4, 8.0);
    }
}
