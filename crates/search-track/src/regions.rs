//! The regions the planner sums over (Fig. 4-4): the rectangle a sensor sweeps between two
//! waypoints, the look-ahead sector beyond a leaf of the tree, and the predicted fan of an
//! untracked target (Figs. 4-9, 4-10) with its probability shape.
//!
//! A cell belongs to a region when its centre does.

use crate::grid::{Grid, Position, wrap_angle};
use std::f64::consts::PI;

/// Calls `visit(cell)` for every cell of the rectangle of width `width` swept from `from` to
/// `to` (the immediate-gain region R of Fig. 4-4).
///
/// The rectangle is half-open along the track (`from` in, `to` out), so that the rectangles of
/// consecutive straight steps do not share cells. A step of zero length sweeps the square of
/// side `width` around `from`.
pub fn for_footprint_cells(
    grid: &Grid,
    from: Position,
    to: Position,
    width: f64,
    mut visit: impl FnMut(usize),
) {
    let half = width / 2.0;
    let length = from.distance(to);
    if length <= 0.0 {
        grid.for_cells_in_box(
            Position(from.0 - half, from.1 - half),
            Position(from.0 + half, from.1 + half),
            |cell, _| visit(cell),
        );
        return;
    }
    let (ux, uy) = ((to.0 - from.0) / length, (to.1 - from.1) / length);
    // The box around the rectangle: its four corners.
    let (nx, ny) = (-uy * half, ux * half);
    let xs = [from.0 + nx, from.0 - nx, to.0 + nx, to.0 - nx];
    let ys = [from.1 + ny, from.1 - ny, to.1 + ny, to.1 - ny];
    let min = Position(
        xs.iter().copied().fold(f64::INFINITY, f64::min),
        ys.iter().copied().fold(f64::INFINITY, f64::min),
    );
    let max = Position(
        xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ys.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    grid.for_cells_in_box(min, max, |cell, centre| {
        let (dx, dy) = (centre.0 - from.0, centre.1 - from.1);
        let along = dx * ux + dy * uy;
        let across = dx * uy - dy * ux;
        if (0.0..length).contains(&along) && across.abs() <= half {
            visit(cell);
        }
    });
}

/// Calls `visit(cell)` for every cell of the circular sector of radius `radius` and half-angle
/// `half_angle` whose apex is `apex`, opening along `heading` (the look-ahead region S of
/// Fig. 4-4). The apex cell itself is left out: it was swept on the way there.
pub fn for_sector_cells(
    grid: &Grid,
    apex: Position,
    heading: f64,
    radius: f64,
    half_angle: f64,
    mut visit: impl FnMut(usize),
) {
    let (hx, hy) = (heading.cos(), heading.sin());
    let half_angle = half_angle.min(PI);
    let cos_half = half_angle.cos();
    let radius_squared = radius * radius;
    let (min, max) = sector_bounds(apex, heading, radius, half_angle);
    grid.for_cells_in_box(min, max, |cell, centre| {
        let (dx, dy) = (centre.0 - apex.0, centre.1 - apex.1);
        let squared = dx * dx + dy * dy;
        if squared > radius_squared || squared < 0.25 {
            return;
        }
        // The angle to the heading is within half_angle: cos >= cos_half, compared squared
        // (with the signs) to avoid a square root.
        let dot = dx * hx + dy * hy;
        let inside = if half_angle >= PI {
            true
        } else if cos_half >= 0.0 {
            dot >= 0.0 && dot * dot >= cos_half * cos_half * squared
        } else {
            dot >= 0.0 || dot * dot <= cos_half * cos_half * squared
        };
        if inside {
            visit(cell);
        }
    });
}

/// The axis-aligned box around a sector: its apex, the ends of its two edges and the points of
/// its arc that are extreme along an axis.
fn sector_bounds(
    apex: Position,
    heading: f64,
    radius: f64,
    half_angle: f64,
) -> (Position, Position) {
    if half_angle >= PI / 2.0 {
        return (
            Position(apex.0 - radius, apex.1 - radius),
            Position(apex.0 + radius, apex.1 + radius),
        );
    }
    let mut points = vec![
        apex,
        apex.advanced(heading - half_angle, radius),
        apex.advanced(heading + half_angle, radius),
    ];
    for axis in [0.0, PI / 2.0, PI, -PI / 2.0] {
        if wrap_angle(axis - heading).abs() <= half_angle {
            points.push(apex.advanced(axis, radius));
        }
    }
    let min = Position(
        points.iter().map(|p| p.0).fold(f64::INFINITY, f64::min),
        points.iter().map(|p| p.1).fold(f64::INFINITY, f64::min),
    );
    let max = Position(
        points.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max),
        points.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max),
    );
    (min, max)
}

/// Where an untracked target may be `steps` after it was last measured (Fig. 4-9): distance
/// from the last measured position in `[min_range, max_range]`, direction within
/// `half_angle` of `heading`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fan {
    /// The last measured position (x0, y0).
    pub origin: Position,
    /// The nominal heading, radians.
    pub heading: f64,
    /// The half-width of the heading interval, radians; pi or more is every direction.
    pub half_angle: f64,
    /// The nearest distance from the origin.
    pub min_range: f64,
    /// The farthest distance from the origin.
    pub max_range: f64,
}

impl Fan {
    /// The probability shape of Fig. 4-10 at `p`, in [0, 1]: 1 on the nominal prediction,
    /// falling linearly to 0 at the fan's edges in range and in heading; 0 outside the fan.
    pub fn density(&self, p: Position) -> f64 {
        let (dx, dy) = (p.0 - self.origin.0, p.1 - self.origin.1);
        let range = dx.hypot(dy);
        if range < self.min_range || range > self.max_range {
            return 0.0;
        }
        let middle = (self.min_range + self.max_range) / 2.0;
        let half_depth = ((self.max_range - self.min_range) / 2.0).max(0.5);
        let along = (1.0 - (range - middle).abs() / half_depth).max(0.0);
        let across = if self.half_angle >= PI || range < 0.5 {
            1.0
        } else {
            let off = wrap_angle(dy.atan2(dx) - self.heading).abs();
            if off > self.half_angle {
                return 0.0;
            }
            1.0 - off / self.half_angle.max(1e-3)
        };
        // Never exactly 0 inside: the whole fan is reachable.
        (along * across).max(0.05)
    }

    /// Calls `visit(cell, density)` for every cell of the fan (density > 0).
    pub fn for_cells(&self, grid: &Grid, mut visit: impl FnMut(usize, f64)) {
        let r = self.max_range;
        grid.for_cells_in_box(
            Position(self.origin.0 - r, self.origin.1 - r),
            Position(self.origin.0 + r, self.origin.1 + r),
            |cell, centre| {
                let density = self.density(centre);
                if density > 0.0 {
                    visit(cell, density);
                }
            },
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GRID: Grid = Grid {
        width: 20,
        height: 20,
    };

    fn cells(visit: impl FnOnce(&mut dyn FnMut(usize))) -> Vec<usize> {
        let mut found = Vec::new();
        visit(&mut |c| found.push(c));
        found.sort_unstable();
        found
    }

    #[test]
    fn a_straight_footprint_is_length_times_width() {
        let found =
            cells(|v| for_footprint_cells(&GRID, Position(5.0, 5.0), Position(10.0, 5.0), 4.0, v));
        assert_eq!(found.len(), 5 * 4);
        // Consecutive steps share nothing.
        let next =
            cells(|v| for_footprint_cells(&GRID, Position(10.0, 5.0), Position(15.0, 5.0), 4.0, v));
        assert!(found.iter().all(|c| !next.contains(c)));
    }

    #[test]
    fn footprints_are_clipped_to_the_world() {
        let found =
            cells(|v| for_footprint_cells(&GRID, Position(0.0, 0.0), Position(0.0, 5.0), 4.0, v));
        assert_eq!(found.len(), 5 * 2);
    }

    #[test]
    fn a_sector_opens_along_its_heading() {
        let found = cells(|v| for_sector_cells(&GRID, Position(10.0, 10.0), 0.0, 5.0, PI / 4.0, v));
        assert!(!found.is_empty());
        for cell in found {
            let centre = GRID.centre(cell);
            assert!(centre.0 > 10.0, "{centre:?}");
            assert!((centre.1 - 10.0).abs() <= centre.0 - 10.0 + 1e-9);
        }
    }

    #[test]
    fn a_sector_holds_exactly_the_cells_within_its_angle() {
        for (heading, half_angle) in [(0.3, 0.7), (2.0, 0.2), (-1.2, 1.9), (3.0, PI)] {
            let apex = Position(9.3, 10.6);
            let found = cells(|v| for_sector_cells(&GRID, apex, heading, 7.0, half_angle, v));
            let expected: Vec<usize> = (0..GRID.cells())
                .filter(|&c| {
                    let centre = GRID.centre(c);
                    let (dx, dy) = (centre.0 - apex.0, centre.1 - apex.1);
                    let distance = dx.hypot(dy);
                    let off = wrap_angle(dy.atan2(dx) - heading).abs();
                    (0.5..=7.0).contains(&distance) && off <= half_angle + 1e-12
                })
                .collect();
            assert_eq!(
                found, expected,
                "heading {heading}, half-angle {half_angle}"
            );
        }
    }

    #[test]
    fn the_fan_peaks_on_the_prediction() {
        let fan = Fan {
            origin: Position(0.0, 0.0),
            heading: 0.0,
            half_angle: 0.5,
            min_range: 2.0,
            max_range: 6.0,
        };
        assert_eq!(fan.density(Position(4.0, 0.0)), 1.0);
        assert!(fan.density(Position(5.0, 0.5)) < 1.0);
        assert_eq!(fan.density(Position(0.0, 4.0)), 0.0);
        assert_eq!(fan.density(Position(7.0, 0.0)), 0.0);
    }
}
