//! The 3-node example of thesis Fig. 3-3 (sec. 3.3.1): why `c-bar + beta sigma` cannot be
//! propagated by Dijkstra.
//!
//! Two parallel arcs ("path 1" and "path 2") join node 0 to node 1, and one arc ("path 3")
//! joins node 1 to node 2. With `beta = 1`, path 2 is better from node 0 to node 1
//! (`mu_2 + sigma_2 < mu_1 + sigma_1`), but from node 0 to node 2 path 1 is better once
//! `sigma_3 >= 0.025`, because square roots of sums do not add. The thesis gives only that
//! crossover; the means and sigmas below are ours, chosen to put it exactly there.

use crate::{PlanError, RobustProblem, UncertainGraph};

/// The `sigma_3` above which path 1 then path 3 is the better route (thesis Fig. 3-3).
pub const FIG_3_3_CROSSOVER_SIGMA: f64 = 0.025;

/// Mean and sigma of path 1 (arc 0).
const PATH_1: (f64, f64) = (1.0, 0.05);
/// Sigma of path 2 (arc 1); its mean is set so the crossover is [`FIG_3_3_CROSSOVER_SIGMA`].
const PATH_2_SIGMA: f64 = 0.01;
/// Mean of path 3 (arc 2); only its sigma varies.
const PATH_3_MEAN: f64 = 1.0;

/// The graph of Fig. 3-3 with `sigma_3` on the last arc, directed, from node 0 to node 2.
///
/// Arc 0 is path 1 (mean 1, sigma 0.05), arc 1 is path 2 (sigma 0.01, mean
/// `1 + sqrt(0.05^2 + 0.025^2) - sqrt(0.01^2 + 0.025^2)`, about 1.029), arc 2 is path 3
/// (mean 1, sigma `sigma_3`).
///
/// Errors: `sigma_3` negative, not finite, or too large for a non-negative uniform cost.
pub fn fig_3_3(sigma_3: f64) -> Result<RobustProblem, PlanError> {
    PlanError::check_non_negative("sigma_3", sigma_3)?;
    let s = FIG_3_3_CROSSOVER_SIGMA;
    let (mean_1, sigma_1) = PATH_1;
    // At the crossover: mean_1 + sqrt(sigma_1^2 + s^2) = mean_2 + sqrt(sigma_2^2 + s^2).
    let mean_2 = mean_1 + sigma_1.hypot(s) - PATH_2_SIGMA.hypot(s);
    let graph = UncertainGraph::from_moments(
        3,
        true,
        &[
            (0, 1, mean_1, sigma_1),
            (0, 1, mean_2, PATH_2_SIGMA),
            (1, 2, PATH_3_MEAN, sigma_3),
        ],
    )
    .map_err(|_| PlanError::InvalidParameter {
        name: "sigma_3",
        value: sigma_3,
        requirement: "small enough that mean 1 -+ sqrt(3) sigma_3 stays >= 0",
    })?;
    Ok(RobustProblem::new(graph, 0, 2).expect("nodes 0 and 2 exist"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Path, performance_index};

    /// `c-bar + sigma` of the route through arc `first` then arc 2.
    fn index(sigma_3: f64, first: usize) -> f64 {
        let problem = fig_3_3(sigma_3).unwrap();
        let g = problem.graph();
        performance_index(g, &Path::from_arcs(g, 0, vec![first, 2]).unwrap(), 1.0)
    }

    #[test]
    fn path_2_wins_alone_but_path_1_wins_past_the_crossover() {
        let problem = fig_3_3(0.0).unwrap();
        let g = problem.graph();
        let alone = |arc: usize| g.arc(arc).mean() + g.arc(arc).sigma();
        assert!(alone(1) < alone(0));
        assert!(index(0.01, 1) < index(0.01, 0));
        assert!(index(0.04, 0) < index(0.04, 1));
        let at = index(FIG_3_3_CROSSOVER_SIGMA, 0) - index(FIG_3_3_CROSSOVER_SIGMA, 1);
        assert!(at.abs() < 1e-12, "difference at the crossover {at}");
        assert!(fig_3_3(-1.0).is_err());
        assert!(fig_3_3(1.0).is_err());
    }
}
