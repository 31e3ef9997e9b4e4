//! The random-search baseline of sec. 4.3.3: each step a UAV takes one of its `m` headings
//! with equal probability. Like the tree planner it keeps the world's edges: it draws among
//! the headings that leave it able to stay inside, else among those that stay inside.

use crate::config::SearchParameters;
use crate::grid::Grid;
use crate::waypoint_tree::{UavState, fallback_step, heading_offsets, is_viable};
use rand::{Rng, RngExt};

/// The next state of a randomly searching UAV.
pub fn plan_random(
    grid: &Grid,
    state: UavState,
    parameters: &SearchParameters,
    rng: &mut impl Rng,
) -> UavState {
    let offsets = heading_offsets(parameters.headings, parameters.max_turn);
    let next: Vec<UavState> = offsets
        .iter()
        .map(|&offset| state.next(offset, parameters.step_length))
        .filter(|s| grid.contains(s.position))
        .collect();
    let viable: Vec<UavState> = next
        .iter()
        .copied()
        .filter(|&s| is_viable(grid, s, parameters))
        .collect();
    let pool = if viable.is_empty() { &next } else { &viable };
    if pool.is_empty() {
        return fallback_step(grid, state, parameters, &offsets);
    }
    pool[rng.random_range(0..pool.len())]
}
