//! The choice of alpha for a confidence beta (thesis sec. 3.4): the minimum-variance path
//! (eq. 3.8), the two-point linearisation of the square root (eq. 3.9-3.11), and ARSP run
//! with the alpha it gives.

use serde::Serialize;

use crate::dijkstra::single_pair;
use crate::{ArspRoute, Path, PlanError, UncertainGraph, arsp_route, nominal_path, path_stats};

/// The minimum-variance path from `origin` to `goal` (eq. 3.8: Dijkstra on `sigma^2`); None
/// when there is no path. Its variance is the limit of ARSP's as alpha grows; its path is
/// ARSP's limit only when one path has the least variance: among paths of equal variance
/// it is any one, not the one of least mean that ARSP at a large alpha takes (all
/// zero-variance paths tie, whatever their lengths). Eq. 3.11 reads only its sigma.
pub fn minimum_variance_path(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
) -> Result<Option<Path>, PlanError> {
    single_pair(graph, origin, goal, |e| e.variance)
}

/// Alpha for confidence `beta` (eq. 3.11): `beta (sigma_H - sigma_L) / (sigma_H^2 - sigma_L^2)`,
/// computed as `beta / (sigma_H + sigma_L)`.
///
/// `sigma_high` is the standard deviation of the nominal path, `sigma_low` that of the
/// minimum-variance path. Eq. 3.11 is the slope of the chord of `sqrt` between
/// `sigma_L^2` and `sigma_H^2`; the simplified form is that slope wherever eq. 3.11 is
/// defined, and at `sigma_H = sigma_L` it is the chord's limit, the tangent of `sqrt` at
/// `sigma_H^2`. So equal sigmas need no special case, except both zero: then the nominal
/// path has no variance at all, it already minimises `c-bar + beta sigma`, and this returns
/// 0 (plan nominally) instead of an infinite weight.
///
/// # Panics
/// If `beta` or a sigma is negative or NaN ([`arsp_for_beta`] refuses such a beta with a
/// typed error first).
pub fn alpha_from_beta(beta: f64, sigma_high: f64, sigma_low: f64) -> f64 {
    assert!(
        beta >= 0.0 && sigma_high >= 0.0 && sigma_low >= 0.0,
        "alpha_from_beta takes beta and sigmas >= 0, not {beta}, {sigma_high} and {sigma_low}"
    );
    let sum = sigma_high + sigma_low;
    if sum > 0.0 { beta / sum } else { 0.0 }
}

/// How alpha was chosen for one origin, goal and beta.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlphaChoice {
    /// The confidence parameter asked for.
    pub beta: f64,
    /// The alpha of eq. 3.11.
    pub alpha: f64,
    /// Standard deviation of the nominal path.
    pub sigma_high: f64,
    /// Standard deviation of the minimum-variance path.
    pub sigma_low: f64,
    /// The nominal path (mean costs).
    pub nominal: Path,
    /// The minimum-variance path (eq. 3.8).
    pub minimum_variance: Path,
}

/// The alpha of eq. 3.11 for `beta`, from the nominal and the minimum-variance paths; None when
/// there is no path.
///
/// Errors: unknown origin or goal; `beta` negative or not finite; `beta` so large that the
/// alpha of eq. 3.11 is infinite ([`PlanError::BetaTooLarge`]).
pub fn choose_alpha(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    beta: f64,
) -> Result<Option<AlphaChoice>, PlanError> {
    PlanError::check_non_negative("beta", beta)?;
    let Some(nominal) = nominal_path(graph, origin, goal)? else {
        return Ok(None);
    };
    let Some(minimum_variance) = minimum_variance_path(graph, origin, goal)? else {
        return Ok(None);
    };
    let sigma_high = path_stats(graph, &nominal).sigma();
    let sigma_low = path_stats(graph, &minimum_variance).sigma();
    let alpha = alpha_from_beta(beta, sigma_high, sigma_low);
    if !alpha.is_finite() {
        return Err(PlanError::BetaTooLarge {
            beta,
            sigma_sum: sigma_high + sigma_low,
            alpha,
        });
    }
    Ok(Some(AlphaChoice {
        beta,
        alpha,
        sigma_high,
        sigma_low,
        nominal,
        minimum_variance,
    }))
}

/// ARSP for confidence `beta`: [`choose_alpha`], then [`arsp_route`] with that alpha. Returns
/// the choice and the route; None when there is no path.
///
/// Errors: those of [`choose_alpha`]; [`PlanError::BetaTooLarge`] also when the alpha is
/// finite but ARSP's weights overflow with it.
pub fn arsp_for_beta(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    beta: f64,
) -> Result<Option<(AlphaChoice, ArspRoute)>, PlanError> {
    let Some(choice) = choose_alpha(graph, origin, goal, beta)? else {
        return Ok(None);
    };
    let route = arsp_route(graph, origin, goal, choice.alpha).map_err(|error| match error {
        PlanError::AlphaTooLarge { alpha, .. } => PlanError::BetaTooLarge {
            beta,
            sigma_sum: choice.sigma_high + choice.sigma_low,
            alpha,
        },
        error => error,
    })?;
    Ok(route.map(|route| (choice, route)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::performance_index;

    /// A negative beta gave a negative alpha, NaN passed through.
    #[test]
    #[should_panic(expected = "alpha_from_beta takes beta and sigmas >= 0, not -1, 1 and 0")]
    fn a_negative_beta_is_refused() {
        let _ = alpha_from_beta(-1.0, 1.0, 0.0);
    }

    fn check(beta: f64, sigma_high: f64, sigma_low: f64, alpha: f64) {
        let got = alpha_from_beta(beta, sigma_high, sigma_low);
        assert!((got - alpha).abs() < 1e-12, "got {got}, want {alpha}");
        if sigma_high != sigma_low {
            // Eq. 3.11 as printed.
            let printed =
                beta * (sigma_high - sigma_low) / (sigma_high.powi(2) - sigma_low.powi(2));
            assert!((got - printed).abs() < 1e-12);
        }
    }

    #[test]
    fn alpha_is_the_chord_slope_times_beta() {
        check(1.0, 0.3, 0.1, 2.5);
        check(2.0, 0.5, 0.5, 2.0);
        check(1.0, 0.0, 0.0, 0.0);
        check(0.0, 0.3, 0.1, 0.0);
    }

    /// `--beta 1e308` gave an infinite alpha, refused as "alpha is inf, but it must be finite
    /// and >= 0", which names a parameter the caller never gave: the error is about beta.
    #[test]
    fn a_beta_too_large_for_the_graph_is_named() {
        // sigma_H + sigma_L = 0.2: alpha = 5e308 is infinite.
        let g = UncertainGraph::from_moments(2, true, &[(0, 1, 1.0, 0.1)]).unwrap();
        let e = arsp_for_beta(&g, 0, 1, 1e308).unwrap_err();
        assert_eq!(
            e.to_string(),
            "beta 1e308 is too large for this origin and goal: eq. 3.11 gives alpha = beta / \
             (sigma_H + sigma_L) = 1e308 / 0.2 = inf, and ARSP's weight mean + alpha * \
             variance overflows to infinity"
        );
        assert!(matches!(
            choose_alpha(&g, 0, 1, 1e308),
            Err(PlanError::BetaTooLarge { .. })
        ));
        // sigma_H + sigma_L = 8: alpha = 1.25e307 is finite, but times the variance 16 it
        // is not.
        let g = UncertainGraph::from_moments(2, true, &[(0, 1, 10.0, 4.0)]).unwrap();
        let e = arsp_for_beta(&g, 0, 1, 1e308).unwrap_err();
        assert_eq!(
            e,
            PlanError::BetaTooLarge {
                beta: 1e308,
                sigma_sum: 8.0,
                alpha: 1.25e307
            }
        );
        // A beta whose weights stay finite plans, however large.
        let (choice, route) = arsp_for_beta(&g, 0, 1, 1e307).unwrap().unwrap();
        assert_eq!(choice.alpha, 1.25e306);
        assert!(route.objective.is_finite());
    }

    #[test]
    fn robust_path_beats_nominal_on_the_index() {
        // Short risky route via 1, long safe route via 3.
        let g = UncertainGraph::from_moments(
            4,
            false,
            &[
                (0, 1, 1.0, 0.5),
                (1, 2, 1.0, 0.5),
                (0, 3, 1.2, 0.1),
                (3, 2, 1.2, 0.1),
            ],
        )
        .unwrap();
        let (choice, route) = arsp_for_beta(&g, 0, 2, 1.0).unwrap().unwrap();
        assert_eq!(choice.nominal.nodes(), &[0, 1, 2]);
        assert_eq!(choice.minimum_variance.nodes(), &[0, 3, 2]);
        assert!((choice.sigma_high - 0.5f64.sqrt()).abs() < 1e-12);
        assert!((choice.sigma_low - 0.02f64.sqrt()).abs() < 1e-12);
        assert_eq!(route.path.nodes(), &[0, 3, 2]);
        assert!(
            performance_index(&g, &route.path, 1.0) < performance_index(&g, &choice.nominal, 1.0)
        );
        let e = choose_alpha(&g, 0, 2, -1.0).unwrap_err();
        assert!(matches!(
            e,
            PlanError::InvalidParameter { name: "beta", .. }
        ));
    }
}
