//! The mission loop: plan (tree or random), fly, move the targets, sense, track, confirm,
//! spread the untracked targets' probability, and record the curves of Figs. 4-7, 4-8 and
//! 4-13 to 4-18. One seed gives one run.

use crate::config::{
    Cooperation, PriorDisc, SearchError, SearchParameters, SearchWorld, TrackingParameters,
    validate,
};
use crate::grid::{Grid, Position};
use crate::probability_map::{ProbabilityMap, is_confirmed};
use crate::random_search::plan_random;
use crate::regions::{Fan, for_footprint_cells};
use crate::sensor::SensorModel;
use crate::targets::TargetState;
use crate::tracking::{TargetClass, TrackEstimate};
use crate::waypoint_tree::{ClaimedCells, PlanningContext, TrackView, UavState, plan_tree};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::collections::{BTreeMap, VecDeque};

/// Which planner flies the team.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub enum PlannerKind {
    /// The waypoint tree of sec. 4.1-4.4.
    #[default]
    Tree,
    /// Uniform random headings (the baseline of sec. 4.3.3).
    Random,
}

/// One point of the curves: the state after step `step` (step 0 is the start).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepRecord {
    /// The step.
    pub step: u64,
    /// Mean U over the cells, in [0, 1] (Figs. 4-7, 4-13, 4-18).
    pub mean_uncertainty: f64,
    /// Targets confirmed so far (Figs. 4-8, 4-14).
    pub found: usize,
    /// Targets classified static or moving so far.
    pub classified: usize,
    /// Of them, classified static (Fig. 4-15).
    pub classified_static: usize,
    /// Targets tracked in this step (Figs. 4-16, 4-17).
    pub tracked: usize,
}

/// What is known of one target, with the truth beside it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TargetStatus {
    /// Its id.
    pub id: u32,
    /// Its true position.
    pub position: Position,
    /// Whether it truly moves.
    pub moving: bool,
    /// The step it was confirmed in.
    pub found_at: Option<u64>,
    /// Whether a UAV tracks it in this step.
    pub tracked: bool,
    /// Its classification, once made.
    pub class: Option<TargetClass>,
    /// The team's estimate of it (last measured position, fitted speed and heading, their
    /// errors), from the step it was found on; always `None` without the tracking model
    /// ([`crate::SearchParameters::tracking`]), which assumes every target static.
    pub estimate: Option<TrackEstimate>,
}

#[derive(Clone, Debug)]
struct DiscState {
    disc: PriorDisc,
    radius: f64,
    growing: bool,
}

/// A running search mission.
#[derive(Clone, Debug)]
pub struct SearchSimulation {
    grid: Grid,
    parameters: SearchParameters,
    planner: PlannerKind,
    map: ProbabilityMap,
    uavs: Vec<UavState>,
    queues: Vec<VecDeque<UavState>>,
    targets: Vec<TargetState>,
    found_at: Vec<Option<u64>>,
    tracks: Vec<Option<TrackEstimate>>,
    tracked_now: Vec<bool>,
    /// Per target, with [`crate::SpreadingParameters::clear_on_reacquire`]: every cell its fan
    /// raised since it was last tracked, with the factor the fan multiplied its odds by.
    raised_by_fan: Vec<BTreeMap<usize, f64>>,
    discs: Vec<DiscState>,
    step: u64,
    sensor_rng: ChaCha8Rng,
    target_rng: ChaCha8Rng,
    planner_rng: ChaCha8Rng,
    claimed: ClaimedCells,
    /// The P each cell's cached values below were computed from (NaN: not yet).
    cached_probability: Vec<f64>,
    reading_gain: Vec<f64>,
    uncertainty: Vec<f64>,
    unconfirmed: Vec<f64>,
}

impl SearchSimulation {
    /// The mission at step 0, or every problem of the world and parameters.
    pub fn new(
        world: &SearchWorld,
        parameters: &SearchParameters,
        planner: PlannerKind,
        seed: u64,
    ) -> Result<SearchSimulation, SearchError> {
        let problems = validate(world, parameters);
        if !problems.is_empty() {
            return Err(SearchError::Invalid { problems });
        }
        let grid = world.grid;
        let mut map = ProbabilityMap::uniform(grid, world.prior);
        for disc in &world.discs {
            paint_disc(&mut map, disc.center, disc.radius, |_| disc.probability);
        }
        // Independent streams: the sensor's draws do not shift when the planner's do.
        let stream = |n: u64| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(n);
            rng
        };
        let cells = grid.cells();
        let mut simulation = SearchSimulation {
            grid,
            parameters: parameters.clone(),
            planner,
            map,
            uavs: world
                .uavs
                .iter()
                .map(|u| UavState {
                    position: u.position,
                    heading: crate::grid::wrap_angle(u.heading),
                })
                .collect(),
            queues: vec![VecDeque::new(); world.uavs.len()],
            targets: world.targets.iter().map(TargetState::new).collect(),
            found_at: vec![None; world.targets.len()],
            tracks: vec![None; world.targets.len()],
            tracked_now: vec![false; world.targets.len()],
            raised_by_fan: vec![BTreeMap::new(); world.targets.len()],
            discs: world
                .discs
                .iter()
                .map(|d| DiscState {
                    disc: d.clone(),
                    radius: d.radius,
                    growing: d.growth > 0.0,
                })
                .collect(),
            step: 0,
            sensor_rng: stream(1),
            target_rng: stream(2),
            planner_rng: stream(3),
            claimed: ClaimedCells::new(cells),
            cached_probability: vec![f64::NAN; cells],
            reading_gain: vec![0.0; cells],
            uncertainty: vec![0.0; cells],
            unconfirmed: vec![0.0; cells],
        };
        simulation.refresh_cells();
        Ok(simulation)
    }

    /// Runs `steps` steps and returns the records of step 0 to `steps`.
    pub fn run(&mut self, steps: u64) -> Vec<StepRecord> {
        let mut records = vec![self.record()];
        for _ in 0..steps {
            records.push(self.advance());
        }
        records
    }

    /// The steps done so far.
    pub fn step(&self) -> u64 {
        self.step
    }

    /// The shared probability map.
    pub fn map(&self) -> &ProbabilityMap {
        &self.map
    }

    /// The team.
    pub fn uavs(&self) -> &[UavState] {
        &self.uavs
    }

    /// The parameters.
    pub fn parameters(&self) -> &SearchParameters {
        &self.parameters
    }

    /// Every target, by list order.
    pub fn targets(&self) -> Vec<TargetStatus> {
        self.targets
            .iter()
            .enumerate()
            .map(|(i, t)| TargetStatus {
                id: t.id,
                position: t.position,
                moving: t.is_moving(),
                found_at: self.found_at[i],
                tracked: self.tracked_now[i],
                class: self.tracks[i].as_ref().and_then(|e| e.class),
                estimate: self.tracks[i].clone(),
            })
            .collect()
    }

    /// The curves' point for the current state.
    pub fn record(&self) -> StepRecord {
        let classes = || self.tracks.iter().flatten().filter_map(|e| e.class);
        StepRecord {
            step: self.step,
            // The cache is refreshed at the end of every step (and at the start).
            mean_uncertainty: self.uncertainty.iter().sum::<f64>()
                / self.uncertainty.len().max(1) as f64,
            found: self.found_at.iter().flatten().count(),
            classified: classes().count(),
            classified_static: classes().filter(|&c| c == TargetClass::Static).count(),
            tracked: self.tracked_now.iter().filter(|&&t| t).count(),
        }
    }

    /// One step of the mission; returns its record.
    pub fn advance(&mut self) -> StepRecord {
        if self.queues.iter().any(VecDeque::is_empty) {
            self.plan();
        }
        let before: Vec<UavState> = self.uavs.clone();
        for (uav, queue) in self.uavs.iter_mut().zip(&mut self.queues) {
            let mut next = queue.pop_front().unwrap_or(*uav);
            // The planners keep inside already; this makes it an invariant.
            next.position = self.grid.clamp(next.position);
            *uav = next;
        }
        for target in &mut self.targets {
            target.step(&self.grid, &mut self.target_rng);
        }
        let occupied: Vec<usize> = self
            .targets
            .iter()
            .filter_map(|t| self.grid.cell_of(t.position))
            .collect();
        let sensor = SensorModel {
            accuracy: self.parameters.sensor_accuracy,
            footprint_width: self.parameters.footprint_width,
        };
        for (from, to) in before.iter().zip(&self.uavs) {
            sensor.sweep(
                &mut self.map,
                from.position,
                to.position,
                |cell| occupied.contains(&cell),
                &mut self.sensor_rng,
            );
        }
        self.step += 1;
        if let Some(tracking) = self.parameters.tracking.clone() {
            self.track(&tracking);
        }
        self.confirm();
        if self.parameters.tracking.is_some() {
            self.spread_fans();
        }
        self.spread_discs();
        self.refresh_cells();
        self.record()
    }

    /// Fills the queue of every UAV whose queue is empty.
    fn plan(&mut self) {
        let parameters = &self.parameters;
        let execute = parameters.execution_horizon;
        match self.planner {
            PlannerKind::Random => {
                for (uav, queue) in self.uavs.iter().zip(&mut self.queues) {
                    if queue.is_empty() {
                        queue.push_back(plan_random(
                            &self.grid,
                            *uav,
                            parameters,
                            &mut self.planner_rng,
                        ));
                    }
                }
            }
            PlannerKind::Tree => {
                self.refresh_cells();
                let parameters = &self.parameters;
                let tracks = self.track_views();
                let context = PlanningContext {
                    grid: self.grid,
                    parameters,
                    reading_gain: &self.reading_gain,
                    uncertainty: &self.uncertainty,
                    unconfirmed_probability: &self.unconfirmed,
                    tracks: &tracks,
                };
                self.claimed.clear();
                let mut plans: Vec<Option<Vec<UavState>>> = vec![None; self.uavs.len()];
                for me in 0..self.uavs.len() {
                    if !self.queues[me].is_empty() {
                        continue;
                    }
                    let path = plan_tree(&context, me, &self.uavs, &plans, &self.claimed);
                    if parameters.cooperation == Cooperation::Sequential {
                        let mut from = self.uavs[me].position;
                        for node in &path {
                            for_footprint_cells(
                                &self.grid,
                                from,
                                node.position,
                                parameters.footprint_width,
                                |cell| self.claimed.claim(cell),
                            );
                            from = node.position;
                        }
                    }
                    self.queues[me].extend(path.iter().take(execute).copied());
                    plans[me] = Some(path);
                }
            }
        }
    }

    /// Recomputes the per-cell summands of the objectives where P changed since last time.
    fn refresh_cells(&mut self) {
        let measure = self.parameters.uncertainty;
        let zeta = self.parameters.sensor_accuracy;
        let gamma = self.parameters.confirmation_threshold;
        for (cell, &p) in self.map.values().iter().enumerate() {
            // Bitwise equality: the cache holds exactly the P it was computed from.
            if self.cached_probability[cell].to_bits() == p.to_bits() {
                continue;
            }
            self.cached_probability[cell] = p;
            self.uncertainty[cell] = measure.of(p);
            self.reading_gain[cell] = measure.expected_reduction(p, zeta);
            self.unconfirmed[cell] = if is_confirmed(p, gamma) { 0.0 } else { p };
        }
    }

    /// The targets J6 considers: found, not known to be static.
    fn track_views(&self) -> Vec<TrackView> {
        let Some(tracking) = &self.parameters.tracking else {
            return Vec::new();
        };
        let spreading = &self.parameters.spreading;
        let horizon = self.parameters.planning_horizon as u64;
        self.tracks
            .iter()
            .flatten()
            .filter(|e| e.may_move())
            .map(|estimate| {
                let predicted = (0..=horizon)
                    .map(|q| estimate.predicted_position(self.step + q, spreading))
                    .collect();
                // The fan one step from now, with the errors one step grown.
                let mut coasted = estimate.clone();
                coasted.coast(tracking);
                let fan = coasted.fan(self.step + 1, spreading);
                let measure = self.parameters.uncertainty;
                let mut loss = 0.0;
                fan.for_cells(&self.grid, |cell, density| {
                    let p = self.map.get(cell);
                    let relaxed = p + spreading.rate * density * (spreading.level - p);
                    loss += measure.of(relaxed) - measure.of(p);
                });
                TrackView {
                    predicted,
                    loss: loss.max(0.0),
                }
            })
            .collect()
    }

    /// Eq. 4.12/4.13: found targets within tracking range of a UAV are measured; the others'
    /// errors grow. A target tracked again clears what its fan raised while it was not
    /// ([`crate::SpreadingParameters::clear_on_reacquire`]).
    fn track(&mut self, tracking: &TrackingParameters) {
        let gamma = self.parameters.confirmation_threshold;
        for (i, target) in self.targets.iter().enumerate() {
            let Some(estimate) = &mut self.tracks[i] else {
                self.tracked_now[i] = false;
                continue;
            };
            let in_range = self
                .uavs
                .iter()
                .any(|u| u.position.distance(target.position) <= tracking.range);
            self.tracked_now[i] = in_range;
            if in_range {
                // Empty unless `clear`: only then is the fan's factor recorded. Eq. 4.1
                // multiplies a cell's odds by each reading's likelihood ratio, so dividing the
                // odds by the fan's factor takes off exactly its share and keeps every reading.
                for (cell, factor) in std::mem::take(&mut self.raised_by_fan[i]) {
                    let p = self.map.get(cell);
                    if !is_confirmed(p, gamma) {
                        self.map.set(cell, without_factor(p, factor));
                    }
                }
                estimate.measure(self.step, target.position, tracking);
                // The tracking sensor sees it: its cell is confirmed.
                if let Some(cell) = self.grid.cell_of(target.position) {
                    self.map.set(cell, self.map.get(cell).max(gamma));
                }
            } else if estimate.may_move() {
                estimate.coast(tracking);
            }
        }
    }

    /// Eq. 4.8: a target whose cell reaches Gamma is found.
    fn confirm(&mut self) {
        let gamma = self.parameters.confirmation_threshold;
        for (i, target) in self.targets.iter().enumerate() {
            if self.found_at[i].is_some() {
                continue;
            }
            let Some(cell) = self.grid.cell_of(target.position) else {
                continue;
            };
            if !is_confirmed(self.map.get(cell), gamma) {
                continue;
            }
            self.found_at[i] = Some(self.step);
            if let Some(tracking) = &self.parameters.tracking {
                self.tracks[i] = Some(TrackEstimate::new(self.step, target.position, tracking));
            }
            for disc in &mut self.discs {
                let its_target = match disc.disc.target {
                    Some(id) => id == target.id,
                    None => disc.disc.center.distance(target.position) <= disc.radius,
                };
                if disc.growing && its_target {
                    disc.growing = false;
                }
            }
        }
    }

    /// Figs. 4-9/4-10: every found target that may move and is not tracked pulls the cells
    /// of its fan towards the spreading level, in proportion to the fan's density.
    fn spread_fans(&mut self) {
        let spreading = self.parameters.spreading.clone();
        let fans: Vec<(usize, Fan)> = self
            .tracks
            .iter()
            .zip(&self.tracked_now)
            .enumerate()
            .filter_map(|(i, (estimate, &tracked))| match estimate {
                Some(e) if !tracked && e.may_move() => Some((i, e.fan(self.step, &spreading))),
                _ => None,
            })
            .collect();
        for (i, fan) in fans {
            let map = &mut self.map;
            let raised = &mut self.raised_by_fan[i];
            fan.for_cells(&self.grid, |cell, density| {
                let p = map.get(cell);
                let spread = p + spreading.rate * density * (spreading.level - p);
                map.set(cell, spread);
                // The fan's factor on the odds, for clear_on_reacquire: its raises, and its
                // pulls down towards the level from above, are all undone.
                if spreading.clear_on_reacquire && spread != p {
                    let factor = raised.entry(cell).or_insert(1.0);
                    *factor = if p > 0.0 {
                        *factor * (odds(spread) / odds(p))
                    } else {
                        f64::INFINITY
                    };
                }
            });
        }
    }

    /// Growing prior discs (moving targets of unknown heading, sec. 4.4.3) widen and pull
    /// their cells back towards their probability, until a target is found inside.
    fn spread_discs(&mut self) {
        let rate = self.parameters.spreading.rate;
        for disc in &mut self.discs {
            if !disc.growing {
                continue;
            }
            // A disc grows to the largest fan range at most (or stays as large as it began).
            let largest = disc.disc.radius.max(self.parameters.spreading.max_range);
            disc.radius = (disc.radius + disc.disc.growth).min(largest);
            let level = disc.disc.probability;
            paint_disc(&mut self.map, disc.disc.center, disc.radius, |p| {
                p + rate * (level - p)
            });
        }
    }
}

/// The odds `p / (1 - p)` of a probability below 1.
fn odds(p: f64) -> f64 {
    p / (1.0 - p)
}

/// Sets every cell whose centre is within `radius` of `center` to `value(P)`.
fn paint_disc(map: &mut ProbabilityMap, center: Position, radius: f64, value: impl Fn(f64) -> f64) {
    let grid = map.grid();
    grid.for_cells_in_box(
        Position(center.0 - radius, center.1 - radius),
        Position(center.0 + radius, center.1 + radius),
        |cell, centre| {
            if centre.distance(center) <= radius {
                let p = map.get(cell);
                map.set(cell, value(p));
            }
        },
    );
}

/// The probability `p` with a fan's `factor` on its odds taken off (Eq. 4.1 multiplies the
/// odds by each reading's likelihood ratio, so dividing by the fan's factor keeps every
/// reading). A factor of infinity is a raise from P = 0, undone back to 0; a factor of 0 a
/// pull down from P = 1, undone back to 1. Where a certain reading since (a perfect sensor,
/// `sensor_accuracy` 1) meets a certain raise or pull the other way (0 / 0 or infinity /
/// infinity on the odds), the reading stands: `p` is kept.
fn without_factor(p: f64, factor: f64) -> f64 {
    let cleared = odds(p) / factor;
    if cleared.is_nan() {
        p
    } else if cleared.is_infinite() {
        1.0
    } else {
        cleared / (1.0 + cleared)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{Motion, Road, TargetSpec, UavStart};

    /// One UAV in a corner, one target on a road across the middle.
    fn one_road_target() -> SearchWorld {
        SearchWorld {
            grid: Grid {
                width: 60,
                height: 60,
            },
            prior: 0.2,
            discs: vec![],
            uavs: vec![UavStart {
                position: Position(3.0, 3.0),
                heading: 0.0,
            }],
            targets: vec![TargetSpec {
                id: 1,
                motion: Motion::Road(Road {
                    waypoints: vec![Position(30.5, 30.5), Position(30.5, 55.5)],
                    speed: 1.0,
                    noise: 0.0,
                }),
            }],
        }
    }

    /// One UAV far from one found moving target that it has lost sight of.
    fn lost_target(clear_on_reacquire: bool) -> SearchSimulation {
        let world = one_road_target();
        let mut parameters = SearchParameters::moving_targets();
        parameters.spreading.clear_on_reacquire = clear_on_reacquire;
        let mut simulation =
            SearchSimulation::new(&world, &parameters, PlannerKind::Tree, 1).unwrap();
        let tracking = parameters.tracking.clone().unwrap();
        simulation.found_at[0] = Some(0);
        simulation.tracks[0] = Some(TrackEstimate::new(0, Position(30.5, 30.5), &tracking));
        simulation
    }

    /// Spreads the lost target's fan for `steps` steps, then puts the UAV on the target and
    /// tracks: the map before the fan, after it, and after the target is tracked again.
    fn spread_then_reacquire(simulation: &mut SearchSimulation, steps: u64) -> [Vec<f64>; 3] {
        let tracking = simulation.parameters.tracking.clone().unwrap();
        let before = simulation.map.values().to_vec();
        for _ in 0..steps {
            simulation.step += 1;
            simulation.track(&tracking);
            simulation.spread_fans();
        }
        let spread = simulation.map.values().to_vec();
        simulation.uavs[0].position = simulation.targets[0].position;
        simulation.track(&tracking);
        [before, spread, simulation.map.values().to_vec()]
    }

    /// A disc that stands for a moving target stops growing when its target is found, far
    /// out of the disc too: it kept pulling its cells back towards its probability for the
    /// rest of the mission, since a target on a long road is seldom found inside its disc.
    #[test]
    fn a_disc_stops_growing_when_its_target_is_found_outside_it() {
        let grown = |target: Option<u32>| {
            let mut world = one_road_target();
            world.discs = vec![PriorDisc {
                center: Position(30.5, 30.5),
                radius: 8.0,
                probability: 0.7,
                growth: 0.1,
                target,
            }];
            let parameters = SearchParameters::moving_targets();
            let mut simulation =
                SearchSimulation::new(&world, &parameters, PlannerKind::Tree, 1).unwrap();
            // The target has driven 20 cells up its road, out of the disc, and is seen.
            simulation.targets[0].position = Position(30.5, 50.5);
            let cell = simulation
                .grid
                .cell_of(simulation.targets[0].position)
                .unwrap();
            simulation.map.set(cell, 0.95);
            simulation.confirm();
            assert_eq!(simulation.found_at[0], Some(0));
            simulation.discs[0].growing
        };
        assert!(!grown(Some(1)));
        // A disc that names no target stops only for a target found inside it.
        assert!(grown(None));
    }

    /// With a perfect sensor, a cell that the fan pulled down from P = 1 and the sensor then
    /// read empty came back as NaN (0 / 0 on the odds), and so did any other cell pulled
    /// down from 1.
    #[test]
    fn taking_a_fans_factor_off_keeps_a_probability() {
        assert_eq!(without_factor(0.0, 0.0), 0.0);
        assert_eq!(without_factor(1.0, f64::INFINITY), 1.0);
        assert_eq!(without_factor(0.4, 0.0), 1.0);
        assert_eq!(without_factor(0.4, f64::INFINITY), 0.0);
        assert!((without_factor(0.5, 2.0) - 1.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn a_target_tracked_again_clears_what_its_fan_raised() {
        let mut simulation = lost_target(true);
        let gamma = simulation.parameters.confirmation_threshold;
        let [before, spread, after] = spread_then_reacquire(&mut simulation, 20);
        let raised: Vec<usize> = (0..before.len())
            .filter(|&c| spread[c] > before[c])
            .collect();
        assert!(raised.len() > 50, "the fan raised {} cells", raised.len());
        let target_cell = simulation
            .grid
            .cell_of(simulation.targets[0].position)
            .unwrap();
        for c in 0..before.len() {
            if c == target_cell {
                // The tracking sensor confirms the target's own cell.
                assert!(after[c] >= gamma);
            } else {
                let back = (after[c] - before[c]).abs();
                assert!(
                    back < 1e-12,
                    "cell {c}: {} after the fan, {} after",
                    spread[c],
                    after[c]
                );
            }
        }
        assert!(simulation.raised_by_fan[0].is_empty());
    }

    /// What the sensor found in a raised cell, up or down, outlives the clearing: it takes
    /// off only the fan's share, exactly (eq. 4.1 and the clearing both act on the odds).
    #[test]
    fn clearing_keeps_what_the_sensor_measured() {
        let mut simulation = lost_target(true);
        let tracking = simulation.parameters.tracking.clone().unwrap();
        let zeta = simulation.parameters.sensor_accuracy;
        let before = simulation.map.values().to_vec();
        for _ in 0..10 {
            simulation.step += 1;
            simulation.track(&tracking);
            simulation.spread_fans();
        }
        // Two cells the fan raised and will spread over again next step.
        let spreading = simulation.parameters.spreading.clone();
        let next_fan = simulation.tracks[0]
            .as_ref()
            .unwrap()
            .fan(simulation.step + 1, &spreading);
        let mut cells = Vec::new();
        next_fan.for_cells(&simulation.grid, |cell, density| {
            if density > 0.5 && simulation.raised_by_fan[0].contains_key(&cell) {
                cells.push(cell);
            }
        });
        let (detected, missed) = (cells[0], cells[cells.len() - 1]);
        // Two detections take the first above the level, which the fan then pulls down; one
        // miss lowers the other, which the fan raises again.
        let readings = [(detected, vec![true, true]), (missed, vec![false])];
        for (cell, seen) in &readings {
            for &reading in seen {
                let p = simulation.map.get(*cell);
                simulation
                    .map
                    .set(*cell, crate::bayes_update(p, zeta, reading));
            }
        }
        assert!(simulation.map.get(detected) > spreading.level);
        let high = simulation.map.get(detected);
        simulation.step += 1;
        simulation.track(&tracking);
        simulation.spread_fans();
        assert!(simulation.map.get(detected) < high, "the fan pulls it down");
        simulation.uavs[0].position = simulation.targets[0].position;
        simulation.track(&tracking);
        // Exactly where the readings alone take the P the cell had before the fan.
        for (cell, seen) in &readings {
            let alone = seen.iter().fold(before[*cell], |p, &reading| {
                crate::bayes_update(p, zeta, reading)
            });
            let p = simulation.map.get(*cell);
            assert!((p - alone).abs() < 1e-12, "{p} against {alone}");
        }
    }

    #[test]
    fn without_clearing_the_raised_cells_stay_and_nothing_is_recorded() {
        let mut kept = lost_target(false);
        let [before, spread, after] = spread_then_reacquire(&mut kept, 20);
        let raised = (0..before.len()).filter(|&c| spread[c] > before[c]);
        assert!(raised.clone().count() > 50);
        assert!(raised.into_iter().all(|c| after[c] >= spread[c]));
        let mut kept = lost_target(false);
        let tracking = kept.parameters.tracking.clone().unwrap();
        kept.step += 1;
        kept.track(&tracking);
        kept.spread_fans();
        assert!(kept.raised_by_fan[0].is_empty());
    }
}
