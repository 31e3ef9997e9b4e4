//! What a search mission is made of: the world (grid, prior map, UAVs, targets) and the
//! planner's parameters, with the thesis's values and our documented defaults
//! (`docs/search-track.md`), and their validation.

use crate::grid::{Grid, Position};
use crate::uncertainty::UncertaintyMeasure;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::fmt;

/// The world of a search mission: the grid, what is believed before the start, the team and
/// the (hidden) targets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchWorld {
    /// The grid of 1 x 1 cells.
    pub grid: Grid,
    /// P of every cell outside the discs at the start (0.5: nothing known).
    pub prior: f64,
    /// Regions believed likely to hold targets (the circles of Figs. 4-5 and 4-11).
    pub discs: Vec<PriorDisc>,
    /// The team at the start.
    pub uavs: Vec<UavStart>,
    /// The targets: the truth, hidden from the planner.
    pub targets: Vec<TargetSpec>,
}

/// The most paths the waypoint tree may have, m^N_p (the thesis's: 3^3 = 27). A review's
/// probe (release build, one UAV) planned 9^4 = 6,561 paths in 33 ms a step, 9^5 = 59,049 in
/// 346 ms and 9^6 = 531,441 in 3.0 s with 161 MB; 9^8, which validation allowed before, would
/// take minutes and some 13 GB a step.
pub const MAX_TREE_PATHS: u64 = 100_000;

/// The most cells a grid may have (2,000 x 2,000, the thesis's 100 x 100 four hundred times
/// over). The simulation keeps some 45 bytes a cell (the probability and uncertainty maps,
/// their caches, the tree's stamps), so this is some 180 MB; 10,000 x 10,000, which
/// validation allowed before, took 4.4 GB before the first step.
pub const MAX_CELLS: usize = 4_000_000;

/// The least non-zero `max_turn`, radians per step: a UAV circling at it closes its circle
/// in some 6,300 steps, which [`crate::is_viable`] walks for every leaf (at
/// 1e-300 the count overflowed, and at 1e-9 it was billions of steps).
pub const MIN_TURN: f64 = 1e-3;

/// A disc of prior belief: cells whose centre is within `radius` of `center` start at
/// `probability`. A disc with `growth > 0` stands for a moving target of unknown heading
/// (sec. 4.4.3): its radius grows by `growth` per step, and its cells drift back towards
/// `probability`, until its target is found ("the circles ... grow radially in all
/// directions before Targets 7, 8, and 9 are found"): the target `target` names, wherever it
/// is confirmed, or without a `target`, any target confirmed inside the disc.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PriorDisc {
    /// Centre.
    pub center: Position,
    /// Radius at the start, cells.
    pub radius: f64,
    /// P of its cells at the start.
    pub probability: f64,
    /// Radial growth per step (0: a static prior).
    #[serde(default)]
    pub growth: f64,
    /// The id of the target the disc stands for: the disc stops growing when that target is
    /// found, inside the disc or out of it (a moving target may have driven far out of it by
    /// then). `None`: when any target is found inside the disc.
    #[serde(default)]
    pub target: Option<u32>,
}

/// A UAV at the start of the mission.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UavStart {
    /// Position.
    pub position: Position,
    /// Heading, radians counter-clockwise from +x.
    pub heading: f64,
}

/// One target of the truth.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetSpec {
    /// Unique among the targets.
    pub id: u32,
    /// How it moves.
    pub motion: Motion,
}

/// How a target moves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Motion {
    /// It stays at this position.
    Static(Position),
    /// It drives along a road (sec. 4.4.3).
    Road(Road),
}

/// A piecewise-linear road driven back and forth at `speed` cells per step, the target's
/// position perturbed each step by a uniform offset of at most `noise` in x and in y.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Road {
    /// At least two points; the target starts at the first.
    pub waypoints: Vec<Position>,
    /// Cells per step (the thesis: 1 to 3).
    pub speed: f64,
    /// Bound of the perturbation, cells.
    #[serde(default)]
    pub noise: f64,
}

/// How the objectives are normalised over the candidates of one UAV (the thesis says only
/// "normalized").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Normalisation {
    /// J / max |J| over the candidates: an objective that hardly varies hardly counts.
    #[default]
    Max,
    /// (J - min) / (max - min): every objective spans [0, 1], however small its spread.
    MinMax,
}

/// How the UAVs' choices are combined (J5 and the sharing of swept cells).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Cooperation {
    /// UAVs plan one after another in team order; each sees the paths already chosen this
    /// step (for J5) and does not count cells those paths will sweep (for J1, J3).
    #[default]
    Sequential,
    /// Each UAV plans alone; J5 sees the others' straight-ahead predictions only.
    Independent,
}

/// The tracking model of sec. 4.4 (eq. 4.12-4.14). Absent: all targets are assumed static
/// (sec. 4.3) and nothing is tracked.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackingParameters {
    /// A found target within this distance of a UAV is tracked (thesis: 10).
    pub range: f64,
    /// Tracked steps after which a target is classified static or moving (thesis: 4).
    pub classify_after: u32,
    /// A target whose fitted speed is below this (cells per step) is classified static.
    pub static_speed: f64,
    /// The speed assumed for a target before it is measured ("a certain speed from initial
    /// estimates"): the middle of the thesis's 1-3.
    pub prior_speed: f64,
    /// The speed error epsilon_v when a target is first found (half of 1-3).
    pub initial_speed_error: f64,
    /// The heading error epsilon_theta when first found: pi, nothing known.
    pub initial_heading_error: f64,
    /// Per tracked step, both errors are multiplied by this (eq. 4.12: they shrink).
    pub shrink: f64,
    /// Per untracked step, both errors grow by this fraction (eq. 4.13: d eps / dt = g eps).
    pub growth: f64,
    /// The smallest speed error tracking can reach.
    pub min_speed_error: f64,
    /// The smallest heading error tracking can reach.
    pub min_heading_error: f64,
    /// Measured positions kept for the straight-line fit of velocity and heading.
    pub fit_window: usize,
    /// h(d) of eq. 4.14 is max(0, 1 - d / attraction_range).
    pub attraction_range: f64,
}

impl Default for TrackingParameters {
    fn default() -> Self {
        TrackingParameters {
            range: 10.0,
            classify_after: 4,
            static_speed: 0.5,
            prior_speed: 2.0,
            initial_speed_error: 1.0,
            initial_heading_error: PI,
            shrink: 0.6,
            growth: 0.05,
            min_speed_error: 0.2,
            min_heading_error: 0.1,
            fit_window: 6,
            attraction_range: 20.0,
        }
    }
}

/// How the probability of an untracked target spreads over its predicted fan (Figs. 4-9,
/// 4-10) and over a growing prior disc.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpreadingParameters {
    /// Each step a fan cell of density d moves its P a fraction `rate * d` of the way to
    /// `level`.
    pub rate: f64,
    /// What fan cells drift towards: high uncertainty, and enough belief that one detection
    /// (zeta = 0.75) confirms the target again (0.7 -> 0.875 >= Gamma).
    pub level: f64,
    /// The fan stops growing at this range, cells.
    pub max_range: f64,
    /// Added to both ends of the fan's range for the target's position noise, cells.
    pub margin: f64,
    /// When a UAV tracks the target again, every cell its fan raised since the target was
    /// last tracked loses the fan's share: its odds P / (1 - P) are divided by the factor the
    /// fan multiplied them by (its raises, and its pulls down to the level from above). Eq. 4.1 multiplies the odds by each reading's
    /// likelihood ratio, so this is exact: the cell ends where the sensor's readings alone
    /// would have taken it (nothing else touched: where it was; a confirmed cell stays). The
    /// target is found again, so "the regions of suspicious presence ... are cleared up"
    /// (sec. 4.4.3). `false`: the cells clear only as the sensor sweeps them.
    pub clear_on_reacquire: bool,
}

impl Default for SpreadingParameters {
    fn default() -> Self {
        SpreadingParameters {
            rate: 0.05,
            level: 0.7,
            max_range: 15.0,
            margin: 2.0,
            clear_on_reacquire: false,
        }
    }
}

/// The planner's parameters. `SearchParameters::default()` is sec. 4.3.3's list plus our
/// defaults for what the thesis leaves open; a scenario file writes only what differs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SearchParameters {
    /// v dt: the distance a UAV flies per step (thesis: 5).
    pub step_length: f64,
    /// theta_max: the largest heading change per step, radians (thesis: pi/12, pi/7.2).
    pub max_turn: f64,
    /// m: headings per step, evenly spread over [-theta_max, theta_max] (thesis: 3).
    pub headings: usize,
    /// N_p: depth of the waypoint tree (thesis: 3).
    pub planning_horizon: usize,
    /// N_e: steps executed before planning again, 1 <= N_e <= N_p (thesis: 1).
    pub execution_horizon: usize,
    /// zeta: sensor accuracy (thesis: 0.75).
    pub sensor_accuracy: f64,
    /// Gamma: P at which a target is confirmed (thesis: 0.85).
    pub confirmation_threshold: f64,
    /// w1..w5 (static, eq. 4.11) or w1..w6 (eq. 4.15); a missing w6 is 0.
    pub weights: Vec<f64>,
    /// Width of the swept rectangle R of Fig. 4-4, cells.
    pub footprint_width: f64,
    /// Radius of the look-ahead sector S of Fig. 4-4, cells.
    pub look_ahead_radius: f64,
    /// Half-angle of the look-ahead sector, radians.
    pub look_ahead_half_angle: f64,
    /// U by eq. 4.3 or 4.4.
    pub uncertainty: UncertaintyMeasure,
    /// How objectives are normalised over the candidates.
    pub normalisation: Normalisation,
    /// How the UAVs' choices are combined.
    pub cooperation: Cooperation,
    /// f(d, theta) of eq. 4.10 is min(d / D, 1) + c theta / pi; this is D, cells.
    pub cooperation_distance: f64,
    /// The c of f(d, theta).
    pub cooperation_heading_weight: f64,
    /// Sec. 4.4's tracking model; `None` assumes every target static (sec. 4.3).
    pub tracking: Option<TrackingParameters>,
    /// How untracked targets spread (used with `tracking` and growing discs).
    pub spreading: SpreadingParameters,
}

impl Default for SearchParameters {
    fn default() -> Self {
        SearchParameters {
            step_length: 5.0,
            max_turn: PI / 12.0,
            headings: 3,
            planning_horizon: 3,
            execution_horizon: 1,
            sensor_accuracy: 0.75,
            confirmation_threshold: 0.85,
            weights: vec![0.1, 0.13, 0.17, 0.18, 0.18],
            footprint_width: 18.0,
            look_ahead_radius: 15.0,
            look_ahead_half_angle: PI / 4.0,
            uncertainty: UncertaintyMeasure::Quadratic,
            normalisation: Normalisation::Max,
            cooperation: Cooperation::Sequential,
            cooperation_distance: 30.0,
            cooperation_heading_weight: 0.5,
            tracking: None,
            spreading: SpreadingParameters::default(),
        }
    }
}

impl SearchParameters {
    /// Sec. 4.4.3's parameters for search and track of moving targets (Figs. 4-11 to 4-18):
    /// the UAVs turn up to theta_max = pi/7.2 per step, the six weights of eq. 4.15 are
    /// w = [0.12 0.15 0.13 0.17 0.23 0.2], and the tracking model is on with its defaults
    /// (tracking range 10, 4 tracked steps to classify a target). The rest is
    /// [`SearchParameters::default`], as in the thesis's list.
    ///
    /// ```
    /// use uavplan_search_track::SearchParameters;
    ///
    /// let parameters = SearchParameters::moving_targets();
    /// assert_eq!(parameters.weight(6), 0.2);
    /// assert_eq!(parameters.tracking.as_ref().map(|t| t.classify_after), Some(4));
    /// assert_eq!(parameters.planning_horizon, SearchParameters::default().planning_horizon);
    /// ```
    pub fn moving_targets() -> SearchParameters {
        SearchParameters {
            max_turn: PI / 7.2,
            weights: vec![0.12, 0.15, 0.13, 0.17, 0.23, 0.2],
            tracking: Some(TrackingParameters::default()),
            ..SearchParameters::default()
        }
    }

    /// Weight `i` (1-based, as in eq. 4.15); 0 when not given.
    pub fn weight(&self, i: usize) -> f64 {
        self.weights.get(i - 1).copied().unwrap_or(0.0)
    }
}

/// The part of a search mission a [`ConfigProblem`] is about; indices are positions in the
/// lists as written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConfigPart {
    /// The grid.
    Grid,
    /// The background prior.
    Prior,
    /// An entry of `discs`.
    Disc {
        /// Its position in the list.
        index: usize,
    },
    /// The team as a whole (`uavs`).
    Team,
    /// An entry of `uavs`.
    Uav {
        /// Its position in the list.
        index: usize,
    },
    /// An entry of `targets`.
    Target {
        /// Its id.
        id: u32,
        /// Its position in the list.
        index: usize,
    },
    /// The planner's parameters.
    Parameters {
        /// The field at fault, as a dotted path within the parameters (`max_turn`,
        /// `tracking.range`); for a problem with two fields of a block, the block
        /// (`spreading`, `tracking`).
        field: &'static str,
    },
}

impl fmt::Display for ConfigPart {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigPart::Grid => write!(f, "grid"),
            ConfigPart::Prior => write!(f, "prior"),
            ConfigPart::Disc { index } => write!(f, "disc {index}"),
            ConfigPart::Team => write!(f, "uavs"),
            ConfigPart::Uav { index } => write!(f, "uav {index}"),
            ConfigPart::Target { id, .. } => write!(f, "target {id}"),
            ConfigPart::Parameters { .. } => write!(f, "parameters"),
        }
    }
}

/// One thing wrong with a search mission; displays as `part: message`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConfigProblem {
    /// What is at fault.
    pub part: ConfigPart,
    /// What is wrong with it.
    pub message: String,
}

impl fmt::Display for ConfigProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.part, self.message)
    }
}

/// Why a simulation could not be set up.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SearchError {
    /// The world or the parameters break a rule; every problem is listed.
    #[error("invalid search mission: {}", problems.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "))]
    Invalid {
        /// Every problem found.
        problems: Vec<ConfigProblem>,
    },
}

fn probability(x: f64) -> bool {
    (0.0..=1.0).contains(&x)
}

/// Every problem of `world` with `parameters`, in the order grid, prior, discs, UAVs,
/// targets, parameters; empty when the mission can run.
pub fn validate(world: &SearchWorld, parameters: &SearchParameters) -> Vec<ConfigProblem> {
    let mut problems = Vec::new();
    let mut report = |part, message: String| problems.push(ConfigProblem { part, message });
    let grid = world.grid;
    if grid.width == 0 || grid.height == 0 || grid.width > 10_000 || grid.height > 10_000 {
        report(
            ConfigPart::Grid,
            format!(
                "width and height must be in 1..=10000, not {} x {}",
                grid.width, grid.height
            ),
        );
    } else if grid.cells() > MAX_CELLS {
        report(
            ConfigPart::Grid,
            format!(
                "width x height must be at most {MAX_CELLS} cells (some 45 bytes each), not \
                 {} x {} = {}",
                grid.width,
                grid.height,
                grid.cells()
            ),
        );
    }
    // Eq. 4.8 confirms a cell at P >= Gamma: a prior that high "finds" a target where no UAV
    // has looked.
    let gamma = parameters.confirmation_threshold;
    let confirms = |p: f64| probability(gamma) && p >= gamma;
    if !probability(world.prior) {
        report(
            ConfigPart::Prior,
            format!("must be in [0, 1], not {:?}", world.prior),
        );
    } else if confirms(world.prior) {
        report(
            ConfigPart::Prior,
            format!(
                "{:?} is at or above confirmation_threshold {gamma:?}: every target would count as found \
                 before a UAV looks",
                world.prior
            ),
        );
    }
    for (index, disc) in world.discs.iter().enumerate() {
        let part = ConfigPart::Disc { index };
        if !disc.center.is_finite() {
            report(part, format!("center {} must be finite", disc.center));
        }
        if !(disc.radius.is_finite() && disc.radius > 0.0) {
            report(
                part,
                format!("radius must be finite and > 0, not {:?}", disc.radius),
            );
        }
        if !probability(disc.probability) {
            report(
                part,
                format!("probability must be in [0, 1], not {:?}", disc.probability),
            );
        } else if confirms(disc.probability) {
            report(
                part,
                format!(
                    "probability {:?} is at or above confirmation_threshold {gamma:?}: a target inside \
                     would count as found before a UAV looks",
                    disc.probability
                ),
            );
        }
        if !(disc.growth.is_finite() && disc.growth >= 0.0) {
            report(
                part,
                format!("growth must be finite and >= 0, not {:?}", disc.growth),
            );
        }
        if let Some(id) = disc.target
            && !world.targets.iter().any(|target| target.id == id)
        {
            report(part, format!("target {id} is not one of the targets"));
        }
    }
    if world.uavs.is_empty() {
        report(ConfigPart::Team, "the team has no UAV".to_owned());
    }
    for (index, uav) in world.uavs.iter().enumerate() {
        let part = ConfigPart::Uav { index };
        if !uav.position.is_finite() || !grid.contains(uav.position) {
            report(
                part,
                format!("position {} is outside the world", uav.position),
            );
        }
        if !uav.heading.is_finite() {
            report(
                part,
                format!("heading must be finite, not {:?}", uav.heading),
            );
        }
    }
    let mut ids = std::collections::BTreeMap::new();
    for (index, target) in world.targets.iter().enumerate() {
        let part = ConfigPart::Target {
            id: target.id,
            index,
        };
        if let Some(first) = ids.insert(target.id, index) {
            report(
                part,
                format!("duplicate id: also target number {first} of the list"),
            );
        }
        match &target.motion {
            Motion::Static(position) => {
                if !position.is_finite() || !grid.contains(*position) {
                    report(part, format!("position {position} is outside the world"));
                }
            }
            Motion::Road(road) => {
                if road.waypoints.len() < 2 {
                    report(part, "a road needs at least two waypoints".to_owned());
                } else if road.waypoints.iter().all(|&w| w == road.waypoints[0]) {
                    // A target that moves nowhere would still be counted as moving.
                    report(
                        part,
                        format!(
                            "the road has length 0: every waypoint is {}",
                            road.waypoints[0]
                        ),
                    );
                }
                for (k, &point) in road.waypoints.iter().enumerate() {
                    if !point.is_finite() || !grid.contains(point) {
                        report(
                            part,
                            format!("road waypoint {k} {point} is outside the world"),
                        );
                    }
                }
                // A step longer than the world is no motion anyone could track, and at 1e300
                // cells a step the distance along the road lost every digit: the target
                // never left its start.
                let larger_side = grid.width.max(grid.height) as f64;
                if !(road.speed.is_finite() && road.speed > 0.0 && road.speed <= larger_side) {
                    report(
                        part,
                        format!(
                            "speed must be finite, > 0 and <= {larger_side:?} (the world's \
                             larger side, cells per step), not {:?}",
                            road.speed
                        ),
                    );
                }
                // Noise beyond the world's larger side moves a target no further (it is held
                // to the world), and a noise of 1e308 overflows the draw's range.
                let largest_noise = larger_side;
                if !(road.noise.is_finite() && (0.0..=largest_noise).contains(&road.noise)) {
                    report(
                        part,
                        format!(
                            "noise must be finite, >= 0 and <= {largest_noise:?} (the world's \
                             larger side), not {:?}",
                            road.noise
                        ),
                    );
                }
            }
        }
    }
    let p = parameters;
    let mut parameter = |ok: bool, field: &'static str, message: String| {
        if !ok {
            report(ConfigPart::Parameters { field }, message);
        }
    };
    let positive = |x: f64| x.is_finite() && x > 0.0;
    parameter(
        positive(p.step_length),
        "step_length",
        format!(
            "step_length must be finite and > 0, not {:?}",
            p.step_length
        ),
    );
    parameter(
        p.max_turn == 0.0 || (MIN_TURN..=PI).contains(&p.max_turn),
        "max_turn",
        format!(
            "max_turn must be 0 or in [{MIN_TURN:?}, pi], not {:?}",
            p.max_turn
        ),
    );
    parameter(
        (1..=9).contains(&p.headings),
        "headings",
        format!("headings (m) must be in 1..=9, not {}", p.headings),
    );
    parameter(
        (1..=8).contains(&p.planning_horizon),
        "planning_horizon",
        format!(
            "planning_horizon (N_p) must be in 1..=8, not {}",
            p.planning_horizon
        ),
    );
    // m^N_p paths per UAV per step: 9^8 (43 million) took minutes and gigabytes a step.
    let paths = (p.headings as u64).saturating_pow(p.planning_horizon as u32);
    parameter(
        !((1..=9).contains(&p.headings) && (1..=8).contains(&p.planning_horizon))
            || paths <= MAX_TREE_PATHS,
        "planning_horizon",
        format!(
            "headings^planning_horizon (m^N_p, the waypoint tree's paths) must be at most \
             {MAX_TREE_PATHS}, not {}^{} = {paths}",
            p.headings, p.planning_horizon
        ),
    );
    parameter(
        (1..=p.planning_horizon.max(1)).contains(&p.execution_horizon),
        "execution_horizon",
        format!(
            "execution_horizon (N_e) must be in 1..=N_p = {}, not {}",
            p.planning_horizon, p.execution_horizon
        ),
    );
    // Eq. 4.1 with zeta < 0.5 reads a detection as evidence of absence; 0.5 learns nothing.
    parameter(
        p.sensor_accuracy > 0.5 && p.sensor_accuracy <= 1.0,
        "sensor_accuracy",
        format!(
            "sensor_accuracy must be in (0.5, 1] (at 0.5 a reading says nothing, below it \
             a detection lowers P), not {:?}",
            p.sensor_accuracy
        ),
    );
    parameter(
        probability(p.confirmation_threshold),
        "confirmation_threshold",
        format!(
            "confirmation_threshold must be in [0, 1], not {:?}",
            p.confirmation_threshold
        ),
    );
    parameter(
        (5..=6).contains(&p.weights.len()) && p.weights.iter().all(|&w| probability(w)),
        "weights",
        format!(
            "weights must be 5 or 6 numbers in [0, 1], not {:?}",
            p.weights
        ),
    );
    for (name, value) in [
        ("footprint_width", p.footprint_width),
        ("look_ahead_radius", p.look_ahead_radius),
        ("cooperation_distance", p.cooperation_distance),
    ] {
        parameter(
            positive(value),
            name,
            format!("{name} must be finite and > 0, not {value:?}"),
        );
    }
    parameter(
        p.look_ahead_half_angle.is_finite() && (0.0..=PI).contains(&p.look_ahead_half_angle),
        "look_ahead_half_angle",
        format!(
            "look_ahead_half_angle must be in [0, pi], not {:?}",
            p.look_ahead_half_angle
        ),
    );
    parameter(
        p.cooperation_heading_weight.is_finite() && p.cooperation_heading_weight >= 0.0,
        "cooperation_heading_weight",
        format!(
            "cooperation_heading_weight must be finite and >= 0, not {:?}",
            p.cooperation_heading_weight
        ),
    );
    let s = &p.spreading;
    parameter(
        probability(s.rate) && probability(s.level),
        "spreading",
        format!(
            "spreading rate and level must be in [0, 1], not {:?} and {:?}",
            s.rate, s.level
        ),
    );
    parameter(
        p.tracking.is_none() || !probability(s.level) || !confirms(s.level),
        "spreading",
        format!(
            "spreading level {:?} is at or above confirmation_threshold {gamma:?}: an untracked \
             target's fan would confirm targets where no UAV looks",
            s.level
        ),
    );
    parameter(
        positive(s.max_range) && s.margin.is_finite() && s.margin >= 0.0,
        "spreading",
        format!(
            "spreading max_range must be > 0 and margin >= 0, not {:?} and {:?}",
            s.max_range, s.margin
        ),
    );
    if let Some(t) = &p.tracking {
        for (name, field, value) in [
            ("range", "tracking.range", t.range),
            (
                "attraction_range",
                "tracking.attraction_range",
                t.attraction_range,
            ),
            (
                "initial_heading_error",
                "tracking.initial_heading_error",
                t.initial_heading_error,
            ),
            (
                "min_heading_error",
                "tracking.min_heading_error",
                t.min_heading_error,
            ),
        ] {
            parameter(
                positive(value),
                field,
                format!("tracking {name} must be finite and > 0, not {value:?}"),
            );
        }
        for (name, field, value) in [
            ("static_speed", "tracking.static_speed", t.static_speed),
            ("prior_speed", "tracking.prior_speed", t.prior_speed),
            (
                "initial_speed_error",
                "tracking.initial_speed_error",
                t.initial_speed_error,
            ),
            (
                "min_speed_error",
                "tracking.min_speed_error",
                t.min_speed_error,
            ),
            ("growth", "tracking.growth", t.growth),
        ] {
            parameter(
                value.is_finite() && value >= 0.0,
                field,
                format!("tracking {name} must be finite and >= 0, not {value:?}"),
            );
        }
        parameter(
            t.shrink.is_finite() && (0.0..=1.0).contains(&t.shrink),
            "tracking.shrink",
            format!("tracking shrink must be in [0, 1], not {:?}", t.shrink),
        );
        parameter(
            t.classify_after >= 1 && t.fit_window >= 2,
            "tracking",
            format!(
                "tracking classify_after must be >= 1 and fit_window >= 2, not {} and {}",
                t.classify_after, t.fit_window
            ),
        );
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_sec_4_3_3() {
        let p = SearchParameters::default();
        assert_eq!((p.step_length, p.headings, p.planning_horizon), (5.0, 3, 3));
        assert_eq!(p.weight(5), 0.18);
        assert_eq!(p.weight(6), 0.0);
    }

    #[test]
    fn every_problem_is_reported() {
        let world = SearchWorld {
            grid: Grid {
                width: 10,
                height: 10,
            },
            prior: 1.5,
            discs: vec![],
            uavs: vec![UavStart {
                position: Position(11.0, 0.0),
                heading: 0.0,
            }],
            targets: vec![
                TargetSpec {
                    id: 1,
                    motion: Motion::Static(Position(1.0, 1.0)),
                },
                TargetSpec {
                    id: 1,
                    motion: Motion::Road(Road {
                        waypoints: vec![Position(1.0, 1.0)],
                        speed: 0.0,
                        noise: 0.0,
                    }),
                },
            ],
        };
        let parameters = SearchParameters {
            execution_horizon: 4,
            ..SearchParameters::default()
        };
        let text: Vec<String> = validate(&world, &parameters)
            .iter()
            .map(ToString::to_string)
            .collect();
        assert_eq!(
            text,
            [
                "prior: must be in [0, 1], not 1.5",
                "uav 0: position (11.0, 0.0) is outside the world",
                "target 1: duplicate id: also target number 0 of the list",
                "target 1: a road needs at least two waypoints",
                "target 1: speed must be finite, > 0 and <= 10.0 (the world's larger side, cells per step), not 0.0",
                "parameters: execution_horizon (N_e) must be in 1..=N_p = 3, not 4",
            ]
        );
    }

    /// A road noise of 1e308 validated and then overflowed the first draw (a panic); a
    /// max_turn of 1e-300 overflowed the viability walk's count; a disc could name a target
    /// that is not there.
    #[test]
    fn numbers_that_break_the_simulation_are_refused() {
        let world = SearchWorld {
            grid: Grid {
                width: 10,
                height: 20,
            },
            prior: 0.5,
            discs: vec![PriorDisc {
                center: Position(5.0, 5.0),
                radius: 2.0,
                probability: 0.6,
                growth: 0.1,
                target: Some(9),
            }],
            uavs: vec![UavStart {
                position: Position(1.0, 1.0),
                heading: 0.0,
            }],
            targets: vec![TargetSpec {
                id: 1,
                motion: Motion::Road(Road {
                    waypoints: vec![Position(1.0, 1.0), Position(8.0, 1.0)],
                    speed: 1e300,
                    noise: 1e308,
                }),
            }],
        };
        let parameters = SearchParameters {
            max_turn: 1e-300,
            ..SearchParameters::default()
        };
        let text: Vec<String> = validate(&world, &parameters)
            .iter()
            .map(ToString::to_string)
            .collect();
        assert_eq!(
            text,
            [
                "disc 0: target 9 is not one of the targets",
                "target 1: speed must be finite, > 0 and <= 20.0 (the world's larger side, cells per step), not 1e300",
                "target 1: noise must be finite, >= 0 and <= 20.0 (the world's larger side), not 1e308",
                "parameters: max_turn must be 0 or in [0.001, pi], not 1e-300",
            ]
        );
        // A grid is held to MAX_CELLS in all, each side within its range.
        let mut wide = world.clone();
        wide.grid = Grid {
            width: 10_000,
            height: 401,
        };
        let text: Vec<String> = validate(&wide, &SearchParameters::default())
            .iter()
            .map(ToString::to_string)
            .collect();
        assert!(
            text.contains(&"grid: width x height must be at most 4000000 cells (some 45 bytes each), not 10000 x 401 = 4010000".to_owned()),
            "{text:?}"
        );
        wide.grid.height = 400;
        assert!(
            !validate(&wide, &SearchParameters::default())
                .iter()
                .any(|p| p.part == ConfigPart::Grid),
            "10000 x 400 is within the bound"
        );
        // The waypoint tree is held to 100,000 paths.
        let huge = SearchParameters {
            headings: 9,
            planning_horizon: 8,
            execution_horizon: 1,
            ..SearchParameters::default()
        };
        let text: Vec<String> = validate(&world, &huge)
            .iter()
            .map(ToString::to_string)
            .collect();
        assert!(
            text.contains(&"parameters: headings^planning_horizon (m^N_p, the waypoint tree's paths) must be at most 100000, not 9^8 = 43046721".to_owned()),
            "{text:?}"
        );
        // At the bounds, nothing is refused.
        let mut world = world;
        world.discs[0].target = Some(1);
        if let Motion::Road(road) = &mut world.targets[0].motion {
            road.noise = 20.0;
            road.speed = 20.0;
        }
        for max_turn in [0.0, MIN_TURN, PI] {
            let parameters = SearchParameters {
                max_turn,
                ..SearchParameters::default()
            };
            assert!(validate(&world, &parameters).is_empty(), "{max_turn}");
        }
    }

    /// A prior, a disc or a fan's level at or above Gamma would confirm cells no UAV has seen.
    #[test]
    fn beliefs_that_confirm_unseen_cells_are_refused() {
        let world = SearchWorld {
            grid: Grid {
                width: 10,
                height: 10,
            },
            prior: 0.9,
            discs: vec![PriorDisc {
                center: Position(5.0, 5.0),
                radius: 2.0,
                probability: 0.85,
                growth: 0.0,
                target: None,
            }],
            uavs: vec![UavStart {
                position: Position(1.0, 1.0),
                heading: 0.0,
            }],
            targets: vec![],
        };
        let mut parameters = SearchParameters::moving_targets();
        parameters.spreading.level = 0.9;
        let text: Vec<String> = validate(&world, &parameters)
            .iter()
            .map(ToString::to_string)
            .collect();
        assert_eq!(
            text,
            [
                "prior: 0.9 is at or above confirmation_threshold 0.85: every target would count as found before a UAV looks",
                "disc 0: probability 0.85 is at or above confirmation_threshold 0.85: a target inside would count as found before a UAV looks",
                "parameters: spreading level 0.9 is at or above confirmation_threshold 0.85: an untracked target's fan would confirm targets where no UAV looks",
            ]
        );
        // Below Gamma, or a fan level without the tracking model (no fans), is fine.
        let world = SearchWorld {
            prior: 0.84,
            discs: vec![],
            ..world
        };
        parameters.tracking = None;
        assert!(validate(&world, &parameters).is_empty());
    }

    /// An empty team is the `uavs` list's problem, not the grid's; a road of length 0 and a
    /// sensor no better than a coin are refused.
    #[test]
    fn an_empty_team_a_road_of_length_zero_and_a_blind_sensor_are_refused() {
        let world = SearchWorld {
            grid: Grid {
                width: 10,
                height: 10,
            },
            prior: 0.5,
            discs: vec![],
            uavs: vec![],
            targets: vec![TargetSpec {
                id: 1,
                motion: Motion::Road(Road {
                    waypoints: vec![Position(2.0, 2.0), Position(2.0, 2.0)],
                    speed: 1.0,
                    noise: 0.0,
                }),
            }],
        };
        let problems = validate(&world, &SearchParameters::default());
        let text: Vec<String> = problems.iter().map(ToString::to_string).collect();
        assert_eq!(
            text,
            [
                "uavs: the team has no UAV",
                "target 1: the road has length 0: every waypoint is (2.0, 2.0)",
            ]
        );
        assert_eq!(problems[0].part, ConfigPart::Team);
        for (zeta, ok) in [(0.3, false), (0.5, false), (0.51, true), (1.0, true)] {
            let parameters = SearchParameters {
                sensor_accuracy: zeta,
                ..SearchParameters::default()
            };
            let refused = validate(&world, &parameters).iter().any(|p| {
                p.part
                    == ConfigPart::Parameters {
                        field: "sensor_accuracy",
                    }
            });
            assert_eq!(refused, !ok, "zeta {zeta}");
        }
    }
}
