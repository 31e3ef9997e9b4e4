//! Receding Horizon Task Assignment (RHTA) on HiGHS: which vehicle visits which targets, in
//! which order, with vehicle capabilities, time windows and "after" constraints (thesis
//! sec. 1.1.2, its ref. \[15\]; SPEC "Task assignment (RHTA)"; `docs/rhta.md`).
//!
//! A [`Problem`] is built from the cost map of thesis ch. 2 ([`Problem::from_cost_map`])
//! and plain entity specs ([`VehicleSpec`], [`TargetSpec`]). A *petal* ([`Petal`]) is an
//! ordered visit of at most m targets by one vehicle, scored `sum value * lambda^t` at its
//! arrival times, `t` measured from the planning moment ([`Problem::planning_time`]). [`plan`] runs RHTA: per horizon one MILP picks a petal per vehicle (the
//! empty one allowed), each target at most once, timing constraints enforced exactly
//! (loitering allowed); the first target of each chosen petal is committed, the vehicles
//! move there, and the loop repeats until no reachable target is left. [`exact()`] is the
//! full-permutation baseline, [`greedy()`] the fallback, [`verify()`] an independent checker
//! of any schedule, and [`random_instance()`] a seeded generator.
//!
//! Every horizon has a time limit, which its petal enumeration counts against; a limit
//! returns the best choice found ([`SolveStatus::TimeLimit`]), and a limit with no choice
//! yet or a failing HiGHS falls back to a greedy choice with a `tracing::warn!`
//! ([`SolveStatus::Fallback`]). Targets that are left out are listed in
//! [`Assignment::unassigned`] with their [`UnassignedReason`].
//!
//! The crate re-exports what a caller needs to build a problem, so that depending on
//! `uavplan-rhta` alone is enough for the common case: [`NodeKey`] (the nodes of
//! [`Problem::new`]'s distance function and of [`VehicleSpec::start`]), and for
//! [`Problem::from_cost_map`] the cost map of a scene ([`CostMap`], [`VisibilityGraph`],
//! [`Scene`], [`CostmapError`]) and its geometry ([`Point`], [`Polygon`],
//! [`PolygonError`]). The rest of `uavplan-costmap` and `uavplan-geom` (incremental cost
//! maps, random scenes, grown obstacles) needs those crates.
//!
//! ```
//! use uavplan_rhta::{
//!     AfterTarget, CostMap, Point, Polygon, Problem, RhtaOptions, Scene, TargetSpec,
//!     VehicleSpec, VisibilityGraph, plan, verify,
//! };
//!
//! let wall = Polygon::new(vec![
//!     Point::new(4.0, 2.0),
//!     Point::new(6.0, 2.0),
//!     Point::new(6.0, 8.0),
//!     Point::new(4.0, 8.0),
//! ])?;
//! let scene = Scene {
//!     vehicles: vec![(1, Point::new(0.0, 0.0)), (2, Point::new(10.0, 0.0))],
//!     targets: vec![
//!         (1, Point::new(0.0, 10.0)),
//!         (2, Point::new(10.0, 10.0)),
//!         (3, Point::new(5.0, 12.0)),
//!     ],
//!     obstacles: vec![(1, wall)],
//!     bounds: None,
//! };
//! let costs = CostMap::compute(&VisibilityGraph::build(&scene)?);
//! let mut strike = TargetSpec::new(3, 100.0);
//! // Target 3 may be visited only 5 s after target 1 (say, once its defences are down).
//! strike.after.push(AfterTarget { target: 1, gap: 5.0 });
//! let problem = Problem::from_cost_map(
//!     &costs,
//!     vec![VehicleSpec::new(1, 1.0), VehicleSpec::new(2, 1.0)],
//!     vec![TargetSpec::new(1, 100.0), TargetSpec::new(2, 100.0), strike],
//! )?;
//! let options = RhtaOptions::default(); // m = 2, lambda = 0.995
//! let assignment = plan(&problem, &options)?;
//! assert_eq!(assignment.assigned_count(), 3);
//! assert!(assignment.unassigned.is_empty());
//! assert!(verify(&problem, &assignment).is_empty()); // under `assignment.discount`
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod assignment;
mod error;
mod exact;
mod greedy;
mod milp;
mod options;
mod petal;
mod problem;
mod random_instance;
mod rhta;
mod schedule;
mod state;
#[cfg(test)]
mod testing;
mod verify;

pub use assignment::{Assignment, SolveRecord, SolveStatus, Unassigned, VehiclePlan};
pub use error::RhtaError;
pub use exact::exact;
pub use greedy::greedy;
pub use options::RhtaOptions;
pub use petal::{Petal, PetalSet};
pub use problem::{
    AfterTarget, DEFAULT_KIND, MAX_VALUE, Problem, TargetSpec, TimeWindow, UnassignedReason,
    VehicleSpec,
};
pub use random_instance::{RandomInstance, RandomInstanceParams, random_instance};
pub use rhta::plan;
pub use schedule::TIME_TOLERANCE;
pub use verify::verify;

pub use uavplan_costmap::{CostMap, CostmapError, NodeKey, Scene, VisibilityGraph};
pub use uavplan_geom::{Point, Polygon, PolygonError};
