//! Bertsimas-Sim with bounds: the subproblems of [`crate::bertsimas_sim_lee_kwon`] (or of
//! [`crate::bertsimas_sim()`] for a fractional Gamma), solved only where they could beat the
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
//! The least `G` found so far starts as an upper bound before any subproblem: `Z* <= R(x)`
//! for every path `x`, `R` its worst-case cost ([`crate::robust_cost`], which is the least
//! `f_x(t)` over `t`), so the lower-cost and the upper-cost shortest paths give a `Z` to
//! prune with from the first round on. After each round `Z` also takes `R` of every path
//! found, which is at most its `G`. Neither drops a threshold whose `G` is the optimum,
//! since that `G` is at most any `R`.
//!
//! The potentials are sharpened by a few anchors: forward distances from the origin at up
//! to `ANCHORS` live thresholds; a threshold uses the first anchor at or above it, whose
//! weights are at most its own, so the potential stays consistent and is much closer.
//!
//! The search solves every 16th threshold (`GRID`) and both ends, then repeatedly splits
//! each gap between solved thresholds whose bound does not exceed `Z`, until none is left.
//! A threshold is dropped only when its bound exceeds `Z` strictly, so every threshold whose
//! `G` equals the optimum is solved and the tie rule of `bertsimas_sim` (largest threshold)
//! holds. Each round's subproblems run in parallel and `Z` changes only between rounds, so
//! the work and the answer do not depend on the thread count.

use rayon::prelude::*;

use crate::bertsimas_sim::{full_thresholds, subproblem_weight};
use crate::dijkstra::{distances_from, guided_single_pair_within, single_pair};
use crate::lee_kwon::lee_kwon_thresholds;
use crate::{BertsimasSimRoute, Path, PlanError, UncertainArc, UncertainGraph, robust_cost};

/// Relative slack on the worst-case-cost bounds: `G` and the worst-case cost `R` of the same
/// path are equal in exact arithmetic at the optimum but summed in different orders, so a
/// bound taken from `R` is widened by this much before it may drop a threshold. Far above
/// the rounding of sums of a few thousand costs, far below any difference that matters.
const BOUND_SLACK: f64 = 1e-9;

/// An upper bound from a worst-case cost, widened by [`BOUND_SLACK`].
fn widened(bound: f64) -> f64 {
    bound + BOUND_SLACK * bound.abs()
}

/// How many anchors (forward trees at live thresholds) sharpen the A* potentials.
const ANCHORS: usize = 8;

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
/// [`crate::bertsimas_sim()`] (to rounding), from the Lee-Kwon sequence when Gamma is an
/// integer and from every distinct deviation otherwise. `subproblems` counts the searches
/// started, the three before the first round (lower-cost distances, the two bounding paths)
/// included. None when there is no path.
///
/// Errors: unknown origin or goal; `gamma` negative or not finite.
pub fn bertsimas_sim_pruned(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    gamma: f64,
) -> Result<Option<BertsimasSimRoute>, PlanError> {
    PlanError::check_ends(origin, goal, graph.node_count())?;
    PlanError::check_non_negative("gamma", gamma)?;
    if !graph.connects(origin, goal) {
        return Ok(None);
    }
    let arcs = graph.arcs();
    let mut thresholds: Vec<f64> = if gamma.fract() == 0.0 {
        lee_kwon_thresholds(graph, gamma)
    } else {
        full_thresholds(graph)
    };
    thresholds.sort_by(f64::total_cmp);
    thresholds.dedup();
    let last = thresholds.len() - 1;
    // Lower-cost distances from the origin: SP_l, and the A* potential of every subproblem
    // (a subproblem's weights are at least the lower costs, so it never overestimates).
    let from_origin = distances_from(graph, origin, |e| arcs[e.arc as usize].lower())?;
    let lower_length = from_origin[goal];
    let mut known = vec![Known::Open; thresholds.len()];
    // `cut` bounds Z* from above: the least G solved, and the worst-case costs of the paths
    // seen (first the lower-cost and the upper-cost shortest paths), widened by BOUND_SLACK
    // so that rounding cannot put it below the optimum's own G.
    let mut cut = f64::INFINITY;
    let bounding: [fn(&UncertainArc) -> f64; 2] = [UncertainArc::lower, UncertainArc::upper];
    for weight in bounding {
        if let Some(path) = single_pair(graph, origin, goal, |e| weight(&arcs[e.arc as usize]))? {
            cut = cut.min(widened(robust_cost(graph, &path, gamma)));
        }
    }
    // The lower-cost distances and the two bounding paths.
    let mut subproblems = 3;
    // Sharper A* potentials: forward distances at a few live thresholds (anchors). The
    // weights at an anchor are at most those at any smaller threshold, so its distances are
    // a consistent potential for every threshold up to it; above the last anchor, the
    // lower-cost distances serve.
    let live_end = thresholds
        .iter()
        .rposition(|&t| gamma * t + lower_length <= cut)
        .map_or(0, |k| k + 1);
    let spacing = live_end.div_ceil(ANCHORS).max(1);
    let anchor_indices: Vec<usize> = (1..=ANCHORS)
        .map(|a| (a * spacing).min(live_end).saturating_sub(1))
        .filter(|&k| live_end > 0 && k < live_end)
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let anchor_distances: Vec<Vec<f64>> = anchor_indices
        .par_iter()
        .map(|&k| {
            let t = thresholds[k];
            distances_from(graph, origin, |e| {
                subproblem_weight(&arcs[e.arc as usize], t)
            })
        })
        .collect::<Result<_, _>>()?;
    subproblems += anchor_indices.len();
    // The potential of threshold k: the first anchor at or above it.
    let potential_of = |k: usize| -> &[f64] {
        match anchor_indices.iter().position(|&a| a >= k) {
            Some(a) => &anchor_distances[a],
            None => &from_origin,
        }
    };
    let mut round: Vec<usize> = (0..=last).step_by(GRID).collect();
    if round.last() != Some(&last) {
        round.push(last);
    }
    while !round.is_empty() {
        // A threshold whose own bound already exceeds the cut is not solved; all that is
        // known of it is SP(t) >= SP_l.
        round.retain(|&k| {
            let live = gamma * thresholds[k] + lower_length <= cut;
            if !live {
                known[k] = Known::Above(lower_length);
            }
            live
        });
        subproblems += round.len();
        let results: Vec<Result<Known, PlanError>> = round
            .par_iter()
            .map(|&k| {
                let t = thresholds[k];
                let limit = cut - gamma * t;
                let potential = potential_of(k);
                let found = guided_single_pair_within(
                    graph,
                    origin,
                    goal,
                    limit,
                    |e| subproblem_weight(&arcs[e.arc as usize], t),
                    |node| potential[node],
                )?;
                Ok(match found {
                    Some((length, path)) => Known::Solved(gamma * t + length, path),
                    None => Known::Above(limit),
                })
            })
            .collect();
        for (&k, result) in round.iter().zip(results) {
            let result = result?;
            if let Known::Solved(g, path) = &result {
                cut = cut.min(*g).min(widened(robust_cost(graph, path, gamma)));
            }
            known[k] = result;
        }
        round = next_round(&thresholds, &known, gamma, lower_length, cut);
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

    #[test]
    fn anchored_potentials_and_path_bounds_keep_the_objective() {
        // The benchmark's graph, where the anchors and the worst-case-cost cut do most.
        check(200, 2004, 8.0);
        check(120, 5, 3.0);
        check(80, 6, 8.5);
    }
}
