//! The waypoint-tree planner of sec. 4.1 (Fig. 4-1): from its state each UAV may take `m`
//! headings within +- theta_max per step; every path of the tree of depth N_p is scored by
//! J1..J6 (eq. 4.5-4.10, 4.14), normalised over the paths and weighted (eq. 4.11, 4.15), and
//! the best one is returned for the UAV to fly its first N_e steps.
//!
//! The world's edges are kept by pruning: a path with a node outside the world is no
//! candidate, and paths whose leaf can still circle at the largest turn without leaving the
//! world (a *viable* leaf) are preferred, so a UAV never flies into a corner it cannot turn
//! out of. When no path stays inside (only possible from a start at the border), the UAV takes
//! the heading towards the middle of the world and is kept at its edge.

use crate::config::{Cooperation, SearchParameters};
use crate::grid::{Grid, Position, wrap_angle};
use crate::objectives::{ObjectiveValues, cooperation_value, track_attraction, weighted_scores};
use crate::regions::{for_footprint_cells, for_sector_cells};
use serde::Serialize;
use std::f64::consts::TAU;

/// Where a UAV is and where it points.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct UavState {
    /// Position.
    pub position: Position,
    /// Heading, radians in (-pi, pi].
    pub heading: f64,
}

impl UavState {
    /// The state after turning by `turn` and flying `length`.
    pub fn next(self, turn: f64, length: f64) -> UavState {
        let heading = wrap_angle(self.heading + turn);
        UavState {
            position: self.position.advanced(heading, length),
            heading,
        }
    }
}

/// The `m` heading changes of one step, evenly spread over `[-max_turn, max_turn]`, straightest
/// first (so that ties go to the straighter path); `[0]` for `m = 1`.
pub fn heading_offsets(m: usize, max_turn: f64) -> Vec<f64> {
    let mut offsets: Vec<f64> = if m <= 1 {
        vec![0.0]
    } else {
        (0..m)
            .map(|k| -max_turn + 2.0 * max_turn * k as f64 / (m - 1) as f64)
            .collect()
    };
    offsets.sort_by(|a, b| a.abs().total_cmp(&b.abs()).then(a.total_cmp(b)));
    offsets
}

/// Whether from `state` the UAV can circle for ever at the largest turn, one way or the other,
/// without leaving the world: then it can always stay inside.
pub fn is_viable(grid: &Grid, state: UavState, parameters: &SearchParameters) -> bool {
    let turn = parameters.max_turn;
    if turn <= 0.0 || parameters.headings < 2 {
        return false;
    }
    let steps = ((TAU / turn).ceil() as usize).saturating_add(1);
    [turn, -turn].into_iter().any(|signed| {
        let mut s = state;
        (0..steps).all(|_| {
            s = s.next(signed, parameters.step_length);
            grid.contains(s.position)
        })
    })
}

/// A target the planner may track (J6): its predicted position at each depth of the tree and
/// the uncertainty its fan would gain in one untracked step.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackView {
    /// Predicted position now (index 0) and after each step of the horizon.
    pub predicted: Vec<Position>,
    /// The summed increase of U over its one-step fan if left untracked (the second term of
    /// eq. 4.14, with the sign made a loss).
    pub loss: f64,
}

/// Per-cell stamps of the cells already claimed by UAVs that planned earlier this step.
#[derive(Clone, Debug, Default)]
pub struct ClaimedCells {
    stamps: Vec<u32>,
    round: u32,
}

impl ClaimedCells {
    /// No cell claimed, for a grid of `cells` cells.
    pub fn new(cells: usize) -> ClaimedCells {
        ClaimedCells {
            stamps: vec![0; cells],
            round: 1,
        }
    }

    /// Forgets every claim.
    pub fn clear(&mut self) {
        self.round = self.round.wrapping_add(1);
        if self.round == 0 {
            self.stamps.iter_mut().for_each(|s| *s = 0);
            self.round = 1;
        }
    }

    /// Claims `cell`.
    pub fn claim(&mut self, cell: usize) {
        self.stamps[cell] = self.round;
    }

    /// Whether `cell` is claimed.
    pub fn is_claimed(&self, cell: usize) -> bool {
        self.stamps[cell] == self.round
    }
}

/// What the planner reads: the maps of this step and the tracked targets.
#[derive(Clone, Copy, Debug)]
pub struct PlanningContext<'a> {
    /// The grid.
    pub grid: Grid,
    /// The parameters.
    pub parameters: &'a SearchParameters,
    /// Per cell, U(k) - E[U(k+1)] of one reading: the summand of J1.
    pub reading_gain: &'a [f64],
    /// Per cell, U(k): the summand of J2.
    pub uncertainty: &'a [f64],
    /// Per cell, (1 - chi) P: the summand of J3 and J4.
    pub unconfirmed_probability: &'a [f64],
    /// The targets to consider for J6.
    pub tracks: &'a [TrackView],
}

/// A scored path of the tree.
#[derive(Clone, Debug)]
struct Candidate {
    nodes: Vec<UavState>,
    objectives: ObjectiveValues,
    viable: bool,
}

/// The best path of the tree for UAV `me` of `team` (N_p states after the current one, or a
/// single state when no path stays in the world). `plans[l]` is the path UAV `l` already chose
/// this step, if any; `claimed` holds the cells their paths sweep.
pub fn plan_tree(
    context: &PlanningContext<'_>,
    me: usize,
    team: &[UavState],
    plans: &[Option<Vec<UavState>>],
    claimed: &ClaimedCells,
) -> Vec<UavState> {
    let parameters = context.parameters;
    let offsets = heading_offsets(parameters.headings, parameters.max_turn);
    let mut search = TreeSearch {
        context,
        me,
        team,
        plans,
        claimed,
        offsets: &offsets,
        path: Vec::with_capacity(parameters.planning_horizon),
        candidates: Vec::new(),
    };
    search.expand(team[me], [0.0; 6]);
    let mut candidates = search.candidates;
    if candidates.iter().any(|c| c.viable) {
        candidates.retain(|c| c.viable);
    }
    if candidates.is_empty() {
        return vec![fallback_step(&context.grid, team[me], parameters, &offsets)];
    }
    let values: Vec<ObjectiveValues> = candidates.iter().map(|c| c.objectives).collect();
    let scores = weighted_scores(&values, parameters);
    // The first best wins: candidates are generated straightest first.
    let mut best = 0;
    for (index, &score) in scores.iter().enumerate() {
        if score > scores[best] {
            best = index;
        }
    }
    candidates.swap_remove(best).nodes
}

/// The step towards the middle of the world, kept inside it.
pub(crate) fn fallback_step(
    grid: &Grid,
    state: UavState,
    parameters: &SearchParameters,
    offsets: &[f64],
) -> UavState {
    let middle = grid.middle();
    let mut best: Option<UavState> = None;
    for &offset in offsets {
        let next = state.next(offset, parameters.step_length);
        if best.is_none_or(|b| next.position.distance(middle) < b.position.distance(middle)) {
            best = Some(next);
        }
    }
    let mut step = best.unwrap_or(state);
    step.position = grid.clamp(step.position);
    step
}

struct TreeSearch<'a, 'b> {
    context: &'b PlanningContext<'a>,
    me: usize,
    team: &'b [UavState],
    plans: &'b [Option<Vec<UavState>>],
    claimed: &'b ClaimedCells,
    offsets: &'b [f64],
    path: Vec<UavState>,
    candidates: Vec<Candidate>,
}

impl TreeSearch<'_, '_> {
    fn expand(&mut self, state: UavState, so_far: ObjectiveValues) {
        let parameters = self.context.parameters;
        let depth = self.path.len();
        if depth == parameters.planning_horizon {
            let mut objectives = so_far;
            let (j2, j4) = self.look_ahead(state);
            objectives[1] = j2;
            objectives[3] = j4;
            self.candidates.push(Candidate {
                nodes: self.path.clone(),
                objectives,
                viable: is_viable(&self.context.grid, state, parameters),
            });
            return;
        }
        for &offset in self.offsets {
            let next = state.next(offset, parameters.step_length);
            if !self.context.grid.contains(next.position) {
                continue;
            }
            let mut objectives = so_far;
            let (j1, j3) = self.immediate(state.position, next.position);
            objectives[0] += j1;
            objectives[2] += j3;
            objectives[4] += self.cooperation(next, depth + 1);
            objectives[5] += self.tracking(next, depth + 1);
            self.path.push(next);
            self.expand(next, objectives);
            self.path.pop();
        }
    }

    /// J1 (eq. 4.5) and J3 (eq. 4.7) over the rectangle swept from `from` to `to`.
    fn immediate(&self, from: Position, to: Position) -> (f64, f64) {
        let context = self.context;
        let (mut j1, mut j3) = (0.0, 0.0);
        for_footprint_cells(
            &context.grid,
            from,
            to,
            context.parameters.footprint_width,
            |cell| {
                if !self.claimed.is_claimed(cell) {
                    j1 += context.reading_gain[cell];
                    j3 += context.unconfirmed_probability[cell];
                }
            },
        );
        (j1, j3)
    }

    /// J2 (eq. 4.6) and J4 (eq. 4.9) over the look-ahead sector beyond a leaf.
    fn look_ahead(&self, leaf: UavState) -> (f64, f64) {
        let context = self.context;
        let parameters = context.parameters;
        let (mut j2, mut j4) = (0.0, 0.0);
        for_sector_cells(
            &context.grid,
            leaf.position,
            leaf.heading,
            parameters.look_ahead_radius,
            parameters.look_ahead_half_angle,
            |cell| {
                j2 += context.uncertainty[cell];
                j4 += context.unconfirmed_probability[cell];
            },
        );
        (j2, j4)
    }

    /// One node's share of J5 (eq. 4.10): f of its distance and heading difference to every
    /// other UAV at the same depth (its chosen path, or straight ahead when it has none yet).
    fn cooperation(&self, node: UavState, depth: usize) -> f64 {
        let parameters = self.context.parameters;
        let mut total = 0.0;
        for (l, other) in self.team.iter().enumerate() {
            if l == self.me {
                continue;
            }
            let planned = match parameters.cooperation {
                Cooperation::Sequential => self.plans.get(l).and_then(Option::as_ref),
                Cooperation::Independent => None,
            };
            let at_depth = planned
                .and_then(|nodes| nodes.get(depth - 1).or(nodes.last()).copied())
                .unwrap_or_else(|| other.next(0.0, parameters.step_length * depth as f64));
            let distance = node.position.distance(at_depth.position);
            let heading = wrap_angle(node.heading - at_depth.heading).abs();
            total += cooperation_value(distance, heading, parameters);
        }
        total
    }

    /// One node's share of J6 (eq. 4.14): for every target within reach, h of the distance to
    /// its prediction, less its fan's uncertainty gain when the node is out of tracking range.
    fn tracking(&self, node: UavState, depth: usize) -> f64 {
        let Some(tracking) = &self.context.parameters.tracking else {
            return 0.0;
        };
        let me = self.team[self.me].position;
        let mut total = 0.0;
        for track in self.context.tracks {
            if track.predicted[0].distance(me) > tracking.attraction_range {
                continue;
            }
            let predicted = track.predicted[depth.min(track.predicted.len() - 1)];
            let distance = node.position.distance(predicted);
            total += track_attraction(distance, tracking.attraction_range);
            if distance > tracking.range {
                total -= track.loss;
            }
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn offsets_are_straightest_first() {
        assert_eq!(heading_offsets(1, 0.3), [0.0]);
        assert_eq!(heading_offsets(3, 0.3), [0.0, -0.3, 0.3]);
        assert_eq!(heading_offsets(2, 0.3), [-0.3, 0.3]);
    }

    #[test]
    fn viability_needs_room_to_circle() {
        let grid = Grid {
            width: 100,
            height: 100,
        };
        let p = SearchParameters::default();
        let middle = UavState {
            position: Position(50.0, 50.0),
            heading: 0.0,
        };
        assert!(is_viable(&grid, middle, &p));
        let at_the_wall = UavState {
            position: Position(98.0, 50.0),
            heading: 0.0,
        };
        assert!(!is_viable(&grid, at_the_wall, &p));
        let along_the_wall = UavState {
            position: Position(98.0, 50.0),
            heading: PI / 2.0,
        };
        assert!(is_viable(&grid, along_the_wall, &p));
    }
}
