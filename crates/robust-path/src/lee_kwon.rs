//! The reduced Bertsimas-Sim sequence of Lee and Kwon (4OR, 2014): with an integer budget,
//! about `(n - Gamma) / 2 + 2` nominal subproblems give the same objective as the `n + 1`
//! of sec. 3.6.2.
//!
//! Why it is exact. Sort the `n` deviations `d_1 >= ... >= d_n`, set `d_{n+1} = 0`. For a
//! fixed path `x`, `f_x(t) = Gamma t + sum_j x_j (c_l,j + max(d_j - t, 0))` is piecewise
//! linear in `t` with slope `Gamma - #{j in x : d_j > t}`, an integer when Gamma is.
//! - For `l < Gamma` every slope on `[d_Gamma, d_l]` is at least 1, so
//!   `f_x(d_l) >= f_x(d_Gamma)`: indices below Gamma can be dropped (Alvarez-Miranda et al.).
//! - Take an index `l` with neighbours, so `d_{l-1} >= d_l >= d_{l+1}`, and let `s` be the
//!   slope on `[d_l, d_{l-1}]`. The slope on `[d_{l+1}, d_l]` is at least `s - 1` (it loses
//!   at most item `l`). If `s <= 0`, `f_x(d_{l-1}) <= f_x(d_l)`; otherwise `s >= 1`, the
//!   lower slope is `>= 0` and `f_x(d_{l+1}) <= f_x(d_l)`. With `x` optimal at `d_l`, this
//!   gives `G^l >= min(G^{l-1}, G^{l+1})`: an index whose two neighbours are kept can go.
//!
//! Hence only `l = Gamma, Gamma + 2, Gamma + 4, ...` and `l = n + 1` are needed.

use crate::bertsimas_sim::solve_thresholds;
use crate::{BertsimasSimRoute, PlanError, UncertainGraph};

/// The 1-based indices `l` of the sorted deviations whose subproblems Lee and Kwon keep, for
/// `n` items and integer budget `gamma`.
pub(crate) fn lee_kwon_indices(n: usize, gamma: usize) -> Vec<usize> {
    if gamma == 0 {
        // Every slope is <= 0: the largest threshold (lower costs only) is best.
        return vec![1];
    }
    let mut indices: Vec<usize> = (gamma..=n).step_by(2).collect();
    indices.push(n + 1);
    indices
}

/// The thresholds `d_l` of the Lee-Kwon indices for an integer `gamma` (0 for `l = n + 1`).
pub(crate) fn lee_kwon_thresholds(graph: &UncertainGraph, gamma: f64) -> Vec<f64> {
    let mut deviations: Vec<f64> = graph.arcs().iter().map(|a| a.deviation()).collect();
    deviations.sort_by(|a, b| b.total_cmp(a));
    let n = deviations.len();
    let budget = (gamma as usize).min(n + 1);
    lee_kwon_indices(n, budget)
        .into_iter()
        .map(|l| if l <= n { deviations[l - 1] } else { 0.0 })
        .collect()
}

/// Bertsimas-Sim through the reduced sequence of Lee and Kwon: the same objective as
/// [`crate::bertsimas_sim()`] from about half the subproblems (see the module docs for why).
/// The path may differ from `bertsimas_sim`'s when several paths share the objective.
///
/// Errors: unknown origin or goal; `gamma` not a non-negative integer (the reduction needs
/// integer slopes).
pub fn bertsimas_sim_lee_kwon(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    gamma: f64,
) -> Result<Option<BertsimasSimRoute>, PlanError> {
    if !(gamma.is_finite() && gamma >= 0.0 && gamma.fract() == 0.0) {
        return Err(PlanError::InvalidParameter {
            name: "gamma",
            value: gamma,
            requirement: "a non-negative integer for the Lee-Kwon sequence",
        });
    }
    let thresholds = lee_kwon_thresholds(graph, gamma);
    solve_thresholds(graph, origin, goal, gamma, thresholds)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bertsimas_sim;

    fn check(n: usize, gamma: usize, want: &[usize]) {
        assert_eq!(lee_kwon_indices(n, gamma), want);
    }

    #[test]
    fn every_other_index_from_gamma() {
        check(10, 3, &[3, 5, 7, 9, 11]);
        check(10, 4, &[4, 6, 8, 10, 11]);
        check(10, 10, &[10, 11]);
        check(10, 11, &[11]);
        check(10, 0, &[1]);
        check(0, 1, &[1]);
    }

    #[test]
    fn same_objective_as_the_full_sequence() {
        let g = UncertainGraph::from_intervals(
            5,
            false,
            &[
                (0, 1, 1.0, 5.0),
                (1, 4, 1.0, 1.5),
                (0, 2, 2.0, 2.5),
                (2, 4, 2.0, 2.5),
                (0, 3, 1.5, 3.0),
                (3, 4, 1.5, 3.5),
            ],
        )
        .unwrap();
        for gamma in 0..=4 {
            let full = bertsimas_sim(&g, 0, 4, gamma as f64).unwrap().unwrap();
            let reduced = bertsimas_sim_lee_kwon(&g, 0, 4, gamma as f64)
                .unwrap()
                .unwrap();
            assert!(
                (full.objective - reduced.objective).abs() < 1e-12,
                "gamma {gamma}"
            );
            assert!(reduced.subproblems <= full.subproblems);
        }
        let e = bertsimas_sim_lee_kwon(&g, 0, 4, 1.5).unwrap_err();
        assert!(matches!(
            e,
            PlanError::InvalidParameter { name: "gamma", .. }
        ));
    }
}
