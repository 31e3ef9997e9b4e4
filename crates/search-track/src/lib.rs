//! Cooperative search and track by a team of UAVs (thesis ch. 4): a shared probability map
//! of target presence over a grid, updated by a noisy sensor (eq. 4.1), its uncertainty
//! (eq. 4.3, 4.4), a waypoint-tree planner that trades search against tracking (eq. 4.5-4.15),
//! moving targets on roads whose untracked probability spreads over a predicted fan
//! (sec. 4.4), and the random-search baseline.
//!
//! Everything the thesis leaves open is a named parameter of [`SearchParameters`] with a
//! documented default; `docs/search-track.md` gives each one and why. Every run is
//! deterministic for its seed, and no UAV ever leaves the world.
//!
//! ```
//! use uavplan_search_track::{
//!     Grid, Motion, PlannerKind, Position, PriorDisc, SearchParameters, SearchSimulation,
//!     SearchWorld, TargetSpec, UavStart,
//! };
//!
//! let world = SearchWorld {
//!     grid: Grid { width: 40, height: 40 },
//!     prior: 0.5,
//!     discs: vec![PriorDisc { center: Position(20.0, 20.0), radius: 6.0, probability: 0.6, growth: 0.0, target: None }],
//!     uavs: vec![UavStart { position: Position(2.0, 2.0), heading: 0.785 }],
//!     targets: vec![TargetSpec { id: 1, motion: Motion::Static(Position(21.0, 19.0)) }],
//! };
//! let mut run = SearchSimulation::new(&world, &SearchParameters::default(), PlannerKind::Tree, 7)?;
//! let records = run.run(40);
//! assert_eq!(records.len(), 41);
//! assert!(records[40].mean_uncertainty < records[0].mean_uncertainty);
//! assert!(run.uavs().iter().all(|u| world.grid.contains(u.position)));
//! # Ok::<(), uavplan_search_track::SearchError>(())
//! ```

mod config;
mod grid;
mod objectives;
mod probability_map;
mod random_search;
mod regions;
mod sensor;
mod simulation;
mod targets;
mod tracking;
mod uncertainty;
mod waypoint_tree;

pub use config::{
    ConfigPart, ConfigProblem, Cooperation, MAX_CELLS, MAX_TREE_PATHS, MIN_TURN, Motion,
    Normalisation, PriorDisc, Road, SearchError, SearchParameters, SearchWorld,
    SpreadingParameters, TargetSpec, TrackingParameters, UavStart, validate,
};
pub use grid::{Grid, Position, wrap_angle};
pub use objectives::{
    OBJECTIVE_COUNT, ObjectiveValues, cooperation_value, normalise, track_attraction,
    weighted_scores,
};
pub use probability_map::{ProbabilityMap, bayes_update, detection_probability, is_confirmed};
pub use random_search::plan_random;
pub use regions::{Fan, for_footprint_cells, for_sector_cells};
pub use sensor::SensorModel;
pub use simulation::{PlannerKind, SearchSimulation, StepRecord, TargetStatus};
pub use targets::TargetState;
pub use tracking::{TargetClass, TrackEstimate};
pub use uncertainty::{UncertaintyMap, UncertaintyMeasure};
pub use waypoint_tree::{
    ClaimedCells, PlanningContext, TrackView, UavState, heading_offsets, is_viable, plan_tree,
};
