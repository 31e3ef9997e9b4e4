//! The probability map P(x, y, k) of thesis sec. 4.2, its Bayesian update (eq. 4.1) and the
//! confirmation of a target at P >= Gamma (eq. 4.8).

use crate::grid::Grid;

/// Eq. 4.1: the probability of a target in a cell after one sensor reading, from `p` before
/// it, with sensor accuracy `zeta` (eq. 4.2) and reading `detected` (b = 1).
///
/// For `zeta > 0.5` a detection raises `p` and a miss lowers it; `p` = 0 or 1 stays put.
/// Both `p` and `zeta` are probabilities, in [0, 1]; outside, the result is not one (a debug
/// build panics), and [`crate::validate`] holds `zeta` (the parameters' `sensor_accuracy`) to
/// (0.5, 1].
pub fn bayes_update(p: f64, zeta: f64, detected: bool) -> f64 {
    debug_assert!(
        (0.0..=1.0).contains(&p) && (0.0..=1.0).contains(&zeta),
        "bayes_update takes probabilities, not p = {p}, zeta = {zeta}"
    );
    if detected {
        let numerator = zeta * p;
        let denominator = numerator + (1.0 - zeta) * (1.0 - p);
        if denominator > 0.0 {
            numerator / denominator
        } else {
            p
        }
    } else {
        let numerator = (1.0 - zeta) * p;
        let denominator = zeta * (1.0 - p) + numerator;
        if denominator > 0.0 {
            numerator / denominator
        } else {
            p
        }
    }
}

/// The probability that a reading of a cell with probability `p` is a detection: a target is
/// reported with probability `zeta`, an empty cell with `1 - zeta`.
pub fn detection_probability(p: f64, zeta: f64) -> f64 {
    zeta * p + (1.0 - zeta) * (1.0 - p)
}

/// Eq. 4.8: whether a cell with probability `p` holds a confirmed target, chi(x, y) = 1.
pub fn is_confirmed(p: f64, gamma: f64) -> bool {
    p >= gamma
}

/// P(x, y, k) over a [`Grid`]: one probability in [0, 1] per cell, shared by the whole team.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbabilityMap {
    grid: Grid,
    values: Vec<f64>,
}

impl ProbabilityMap {
    /// Every cell at `p`.
    pub fn uniform(grid: Grid, p: f64) -> ProbabilityMap {
        ProbabilityMap {
            grid,
            values: vec![p.clamp(0.0, 1.0); grid.cells()],
        }
    }

    /// The grid.
    pub fn grid(&self) -> Grid {
        self.grid
    }

    /// The probability of cell `index` (row by row from the bottom, as [`Grid::cell_of`]).
    ///
    /// # Panics
    /// If `index` is not a cell of the grid (`index >= grid.cells()`).
    pub fn get(&self, index: usize) -> f64 {
        self.values[index]
    }

    /// Sets the probability of cell `index`, clamped to [0, 1].
    ///
    /// # Panics
    /// If `index` is not a cell of the grid (`index >= grid.cells()`).
    pub fn set(&mut self, index: usize, p: f64) {
        debug_assert!(!p.is_nan(), "a probability of NaN for cell {index}");
        self.values[index] = p.clamp(0.0, 1.0);
    }

    /// Every cell's probability, by cell index (row by row from the bottom).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Eq. 4.1 on cell `index` for one reading.
    pub fn update(&mut self, index: usize, zeta: f64, detected: bool) {
        self.values[index] = bayes_update(self.values[index], zeta, detected);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fig_4_2_repeated_detections_from_one_half() {
        // Fig. 4-2: P(0) = 0.5, zeta = 0.75, b = 1 every step: 0.75, 0.9, 0.964, ...
        let mut p = 0.5;
        let mut gains = Vec::new();
        for _ in 0..5 {
            let next = bayes_update(p, 0.75, true);
            gains.push(next - p);
            p = next;
        }
        assert!((bayes_update(0.5, 0.75, true) - 0.75).abs() < 1e-12);
        assert!((bayes_update(0.75, 0.75, true) - 0.9).abs() < 1e-12);
        assert!(gains.windows(2).all(|w| w[1] < w[0]), "{gains:?}");
    }

    #[test]
    fn a_detection_and_a_miss_cancel() {
        let p = bayes_update(bayes_update(0.3, 0.8, true), 0.8, false);
        assert!((p - 0.3).abs() < 1e-12);
    }

    #[test]
    fn certain_cells_stay_certain() {
        for detected in [false, true] {
            assert_eq!(bayes_update(0.0, 0.75, detected), 0.0);
            assert_eq!(bayes_update(1.0, 0.75, detected), 1.0);
        }
    }
}
