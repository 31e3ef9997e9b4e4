//! The search sensor (sec. 4.2.1, Fig. 4-4): each step it reads every cell of the rectangle
//! swept between two waypoints; a cell holding a target is reported with probability zeta, an
//! empty cell falsely with probability 1 - zeta; each reading updates the map by eq. 4.1.

use crate::grid::{Grid, Position};
use crate::probability_map::ProbabilityMap;
use crate::regions::for_footprint_cells;
use rand::{Rng, RngExt};

/// The sensor: accuracy and footprint width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorModel {
    /// zeta, the probability of a correct reading.
    pub accuracy: f64,
    /// Width of the swept rectangle, cells.
    pub footprint_width: f64,
}

impl SensorModel {
    /// Reads every cell swept from `from` to `to` and updates `map`; `occupied(cell)` says
    /// whether a target is truly in the cell. Cells are read in index order, one random draw
    /// each, so a seed gives one result.
    pub fn sweep(
        &self,
        map: &mut ProbabilityMap,
        from: Position,
        to: Position,
        occupied: impl Fn(usize) -> bool,
        rng: &mut impl Rng,
    ) {
        let grid: Grid = map.grid();
        let zeta = self.accuracy;
        for_footprint_cells(&grid, from, to, self.footprint_width, |cell| {
            let report_probability = if occupied(cell) { zeta } else { 1.0 - zeta };
            let detected = rng.random_bool(report_probability.clamp(0.0, 1.0));
            map.update(cell, zeta, detected);
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_perfect_sensor_finds_the_target_and_clears_the_rest() {
        let grid = Grid {
            width: 10,
            height: 10,
        };
        let mut map = ProbabilityMap::uniform(grid, 0.5);
        let sensor = SensorModel {
            accuracy: 0.999,
            footprint_width: 2.0,
        };
        let target = grid.cell_of(Position(3.5, 5.5)).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        sensor.sweep(
            &mut map,
            Position(0.0, 5.0),
            Position(5.0, 5.0),
            |c| c == target,
            &mut rng,
        );
        assert!(map.get(target) > 0.99);
        let swept: Vec<usize> = (0..grid.cells()).filter(|&c| map.get(c) != 0.5).collect();
        assert_eq!(swept.len(), 10);
        assert!(swept.iter().all(|&c| c == target || map.get(c) < 0.01));
    }
}
