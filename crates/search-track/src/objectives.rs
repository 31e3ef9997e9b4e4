//! The objective functions' shared pieces (sec. 4.3.2, 4.4.2): the cooperation term
//! f(d, theta) of eq. 4.10, the tracking attraction h(d) of eq. 4.14, and the normalisation
//! and weighting of eq. 4.11 and 4.15.

use crate::config::{Normalisation, SearchParameters};
use std::f64::consts::PI;

/// The number of objectives, J1..J6.
pub const OBJECTIVE_COUNT: usize = 6;

/// J1..J6 of one candidate, unnormalised (index 0 is J1).
pub type ObjectiveValues = [f64; OBJECTIVE_COUNT];

/// f(d, theta) of eq. 4.10: min(d / D, 1) + c theta / pi, non-decreasing in the distance d and
/// the heading difference theta (in [0, pi]). Saturating in d: once UAVs are D apart, pushing
/// them further apart buys nothing and would fight the search terms.
pub fn cooperation_value(
    distance: f64,
    heading_difference: f64,
    parameters: &SearchParameters,
) -> f64 {
    (distance / parameters.cooperation_distance).min(1.0)
        + parameters.cooperation_heading_weight * heading_difference.abs().min(PI) / PI
}

/// h(d) of eq. 4.14: max(0, 1 - d / range), non-increasing in the distance d from a waypoint
/// to a target's predicted position.
pub fn track_attraction(distance: f64, range: f64) -> f64 {
    (1.0 - distance / range).max(0.0)
}

/// Normalises one objective's values over the candidates, in place.
pub fn normalise(values: &mut [f64], how: Normalisation) {
    match how {
        Normalisation::Max => {
            let largest = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for value in values.iter_mut() {
                *value = if largest > 0.0 { *value / largest } else { 0.0 };
            }
        }
        Normalisation::MinMax => {
            let (low, high) = values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                    (l.min(v), h.max(v))
                });
            let span = high - low;
            for value in values.iter_mut() {
                *value = if span > 0.0 {
                    (*value - low) / span
                } else {
                    0.0
                };
            }
        }
    }
}

/// Eq. 4.11 / 4.15: the weighted sum of the normalised objectives of every candidate.
pub fn weighted_scores(candidates: &[ObjectiveValues], parameters: &SearchParameters) -> Vec<f64> {
    let mut scores = vec![0.0; candidates.len()];
    let mut column = vec![0.0; candidates.len()];
    for objective in 0..OBJECTIVE_COUNT {
        let weight = parameters.weight(objective + 1);
        if weight == 0.0 {
            continue;
        }
        for (value, candidate) in column.iter_mut().zip(candidates) {
            *value = candidate[objective];
        }
        normalise(&mut column, parameters.normalisation);
        for (score, value) in scores.iter_mut().zip(&column) {
            *score += weight * value;
        }
    }
    scores
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalisations() {
        let mut values = [2.0, 4.0, 3.0];
        normalise(&mut values, Normalisation::Max);
        assert_eq!(values, [0.5, 1.0, 0.75]);
        let mut values = [2.0, 4.0, 3.0];
        normalise(&mut values, Normalisation::MinMax);
        assert_eq!(values, [0.0, 1.0, 0.5]);
        let mut flat = [3.0, 3.0];
        normalise(&mut flat, Normalisation::MinMax);
        assert_eq!(flat, [0.0, 0.0]);
        let mut zeros = [0.0, 0.0];
        normalise(&mut zeros, Normalisation::Max);
        assert_eq!(zeros, [0.0, 0.0]);
    }

    #[test]
    fn f_and_h_are_monotone() {
        let p = SearchParameters::default();
        assert!(cooperation_value(10.0, 0.1, &p) < cooperation_value(20.0, 0.1, &p));
        assert!(cooperation_value(10.0, 0.1, &p) < cooperation_value(10.0, 0.5, &p));
        assert_eq!(
            cooperation_value(40.0, 0.0, &p),
            cooperation_value(80.0, 0.0, &p)
        );
        assert!(track_attraction(1.0, 20.0) > track_attraction(5.0, 20.0));
        assert_eq!(track_attraction(30.0, 20.0), 0.0);
    }

    #[test]
    fn weights_pick_the_winner() {
        let p = SearchParameters {
            weights: vec![1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            ..SearchParameters::default()
        };
        let scores = weighted_scores(
            &[
                [1.0, 9.0, 0.0, 0.0, 0.0, 0.0],
                [2.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            ],
            &p,
        );
        assert!(scores[1] > scores[0]);
    }
}
