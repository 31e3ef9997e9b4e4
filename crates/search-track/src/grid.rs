//! The search area: a grid of 1 x 1 cells over `[0, width] x [0, height]` (thesis sec. 4.2),
//! and the points that live in it.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A point of the plane in cell units, `(x, y)`: RON `(10.0, 5.0)`, JSON `[10.0, 5.0]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Position(pub f64, pub f64);

impl Position {
    /// The distance to `other`.
    pub fn distance(self, other: Position) -> f64 {
        (self.0 - other.0).hypot(self.1 - other.1)
    }

    /// The point `length` away along `heading` (radians, counter-clockwise from +x).
    pub fn advanced(self, heading: f64, length: f64) -> Position {
        Position(
            self.0 + length * heading.cos(),
            self.1 + length * heading.sin(),
        )
    }

    /// Whether both coordinates are finite.
    pub fn is_finite(self) -> bool {
        self.0.is_finite() && self.1.is_finite()
    }
}

/// Writes `(x, y)` as a scenario file does.
impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({:?}, {:?})", self.0, self.1)
    }
}

/// The grid: `width x height` cells of side 1; cell `(i, j)` covers `[i, i+1) x [j, j+1)` and
/// has index `j * width + i`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// Number of columns (cells along x).
    pub width: usize,
    /// Number of rows (cells along y).
    pub height: usize,
}

impl Grid {
    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.width * self.height
    }

    /// Whether `p` lies in the closed world rectangle `[0, width] x [0, height]`.
    pub fn contains(&self, p: Position) -> bool {
        (0.0..=self.width as f64).contains(&p.0) && (0.0..=self.height as f64).contains(&p.1)
    }

    /// `p` moved to the nearest point of the world rectangle.
    pub fn clamp(&self, p: Position) -> Position {
        Position(
            p.0.clamp(0.0, self.width as f64),
            p.1.clamp(0.0, self.height as f64),
        )
    }

    /// The index of the cell holding `p` (a point on the far border belongs to the last
    /// cell), or `None` outside the world.
    pub fn cell_of(&self, p: Position) -> Option<usize> {
        if !self.contains(p) {
            return None;
        }
        let i = (p.0.floor() as usize).min(self.width - 1);
        let j = (p.1.floor() as usize).min(self.height - 1);
        Some(j * self.width + i)
    }

    /// The centre of cell `index` (row by row from the bottom, as [`Grid::cell_of`]).
    ///
    /// # Panics
    /// If `index` is not a cell of the grid (`index >= self.cells()`): there is no such cell,
    /// and its "centre" would lie outside the world.
    pub fn centre(&self, index: usize) -> Position {
        assert!(
            index < self.cells(),
            "cell {index} is not in a {} x {} grid",
            self.width,
            self.height
        );
        Position(
            (index % self.width) as f64 + 0.5,
            (index / self.width) as f64 + 0.5,
        )
    }

    /// The centre of the world.
    pub fn middle(&self) -> Position {
        Position(self.width as f64 / 2.0, self.height as f64 / 2.0)
    }

    /// Calls `visit(index, centre)` for every cell whose centre lies in the axis-aligned box
    /// `[min, max]`, clipped to the grid, row by row.
    pub(crate) fn for_cells_in_box(
        &self,
        min: Position,
        max: Position,
        mut visit: impl FnMut(usize, Position),
    ) {
        // Cell i has centre i + 0.5: it lies in [a, b] when ceil(a - 0.5) <= i <= floor(b - 0.5).
        let range = |low: f64, high: f64, cells: usize| {
            let first = (low - 0.5).ceil().max(0.0);
            let last = (high - 0.5).floor().min(cells as f64 - 1.0);
            if first > last || !first.is_finite() || !last.is_finite() {
                None
            } else {
                Some((first as usize, last as usize))
            }
        };
        let (Some((i0, i1)), Some((j0, j1))) = (
            range(min.0, max.0, self.width),
            range(min.1, max.1, self.height),
        ) else {
            return;
        };
        for j in j0..=j1 {
            for i in i0..=i1 {
                visit(j * self.width + i, Position(i as f64 + 0.5, j as f64 + 0.5));
            }
        }
    }
}

/// `angle` wrapped to `(-pi, pi]`.
pub fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let wrapped = angle.rem_euclid(TAU);
    if wrapped > PI { wrapped - TAU } else { wrapped }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_and_centres() {
        let grid = Grid {
            width: 4,
            height: 3,
        };
        assert_eq!(grid.cell_of(Position(0.0, 0.0)), Some(0));
        assert_eq!(grid.cell_of(Position(3.5, 2.5)), Some(11));
        assert_eq!(grid.cell_of(Position(4.0, 3.0)), Some(11));
        assert_eq!(grid.cell_of(Position(4.01, 1.0)), None);
        assert_eq!(grid.centre(5), Position(1.5, 1.5));
        let mut seen = Vec::new();
        grid.for_cells_in_box(Position(0.6, -5.0), Position(2.5, 0.5), |c, _| seen.push(c));
        assert_eq!(seen, [1, 2]);
    }

    #[test]
    #[should_panic(expected = "cell 99 is not in a 2 x 2 grid")]
    fn a_centre_beyond_the_grid_panics() {
        let _ = Grid {
            width: 2,
            height: 2,
        }
        .centre(99);
    }

    #[test]
    fn angles_wrap() {
        use std::f64::consts::PI;
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle(2.5 * PI) - PI / 2.0).abs() < 1e-12);
    }
}
