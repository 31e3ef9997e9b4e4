//! The uncertainty of a cell, U(x, y, k) in [0, 1]: the thesis's quadratic form (eq. 4.3) or
//! the Shannon entropy of ref. \[35\] (eq. 4.4), and the map of it.

use crate::probability_map::{ProbabilityMap, bayes_update, detection_probability};
use serde::{Deserialize, Serialize};

/// How the uncertainty of a cell follows from its probability.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum UncertaintyMeasure {
    /// Eq. 4.3: U = -4 (P^2 - P), the thesis's choice (flatter at both ends than entropy).
    #[default]
    Quadratic,
    /// Eq. 4.4: U = -P log2 P - (1 - P) log2 (1 - P).
    Shannon,
}

impl UncertaintyMeasure {
    /// U of a cell with probability `p`; 1 at `p = 0.5`, 0 at 0 and 1, symmetric about 0.5.
    pub fn of(self, p: f64) -> f64 {
        match self {
            // Eq. 4.3, written as 4 p (1 - p) so that it is exactly symmetric.
            UncertaintyMeasure::Quadratic => 4.0 * p * (1.0 - p),
            // Eq. 4.4, with 0 log 0 = 0.
            UncertaintyMeasure::Shannon => {
                let term = |q: f64| if q > 0.0 { -q * q.log2() } else { 0.0 };
                term(p) + term(1.0 - p)
            }
        }
    }

    /// The expected reduction of U from one reading of a cell with probability `p` by a sensor
    /// of accuracy `zeta`: U(k) - E[U(k+1)], the summand of J1 (eq. 4.5) before the reading
    /// is known. Never negative, since U is concave and P is a martingale.
    pub fn expected_reduction(self, p: f64, zeta: f64) -> f64 {
        let detect = detection_probability(p, zeta);
        let after = detect * self.of(bayes_update(p, zeta, true))
            + (1.0 - detect) * self.of(bayes_update(p, zeta, false));
        (self.of(p) - after).max(0.0)
    }
}

/// U(x, y, k) of every cell of a probability map (eq. 4.3 or 4.4).
#[derive(Clone, Debug, PartialEq)]
pub struct UncertaintyMap {
    values: Vec<f64>,
}

impl UncertaintyMap {
    /// The uncertainty of every cell of `map`.
    pub fn of(map: &ProbabilityMap, measure: UncertaintyMeasure) -> UncertaintyMap {
        UncertaintyMap {
            values: map.values().iter().map(|&p| measure.of(p)).collect(),
        }
    }

    /// Every cell's uncertainty, by cell index.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The mean over the cells, in [0, 1]: the curve of Figs. 4-7, 4-13 and 4-18.
    pub fn mean(&self) -> f64 {
        if self.values.is_empty() {
            0.0
        } else {
            self.values.iter().sum::<f64>() / self.values.len() as f64
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fig_4_3_end_points_and_peak() {
        for measure in [UncertaintyMeasure::Quadratic, UncertaintyMeasure::Shannon] {
            assert_eq!(measure.of(0.0), 0.0);
            assert_eq!(measure.of(1.0), 0.0);
            assert!((measure.of(0.5) - 1.0).abs() < 1e-12);
        }
        // The quadratic is below the entropy everywhere between (Fig. 4-3).
        for k in 1..100 {
            let p = f64::from(k) / 100.0;
            assert!(UncertaintyMeasure::Quadratic.of(p) <= UncertaintyMeasure::Shannon.of(p));
        }
    }

    #[test]
    fn one_reading_of_an_unknown_cell() {
        // From 0.5 with zeta = 0.75 the reading moves P to 0.75 or 0.25, where U = 0.75.
        let gain = UncertaintyMeasure::Quadratic.expected_reduction(0.5, 0.75);
        assert!((gain - 0.25).abs() < 1e-12);
        assert_eq!(
            UncertaintyMeasure::Quadratic.expected_reduction(0.5, 0.5),
            0.0
        );
    }
}
