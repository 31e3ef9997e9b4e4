//! What can go wrong when building or solving a task-assignment problem.

use thiserror::Error;
use uavplan_costmap::NodeKey;
use uavplan_geom::ShortNumber;

/// An error of this crate. Each names the entity or parameter at fault.
///
/// A target that no vehicle can serve is *not* an error: it is reported in
/// [`crate::Assignment::unassigned`] with its [`crate::UnassignedReason`]. A failing HiGHS is
/// not an error either: the planner falls back to a greedy assignment and says so in
/// [`crate::SolveRecord::status`].
#[derive(Clone, Debug, PartialEq, Error)]
pub enum RhtaError {
    /// Two vehicles share an id.
    #[error("vehicle {0} is given twice")]
    DuplicateVehicle(u32),
    /// Two targets share an id.
    #[error("target {0} is given twice")]
    DuplicateTarget(u32),
    /// A vehicle field has a value outside its range.
    #[error("vehicle {id}: {field} = {} is invalid ({requirement})", ShortNumber(*.value))]
    InvalidVehicle {
        /// The vehicle.
        id: u32,
        /// The field at fault.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        requirement: &'static str,
    },
    /// A target field has a value outside its range.
    #[error("target {id}: {field} = {} is invalid ({requirement})", ShortNumber(*.value))]
    InvalidTarget {
        /// The target.
        id: u32,
        /// The field at fault.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        requirement: &'static str,
    },
    /// A target's time window closes before it opens.
    #[error(
        "target {id}: its window closes at {} before it opens at {}",
        ShortNumber(*.close),
        ShortNumber(*.open)
    )]
    EmptyWindow {
        /// The target.
        id: u32,
        /// Opening time.
        open: f64,
        /// Closing time.
        close: f64,
    },
    /// An "after" constraint names a target that does not exist.
    #[error("target {target}: it must follow target {after}, which does not exist")]
    UnknownAfterTarget {
        /// The target carrying the constraint.
        target: u32,
        /// The unknown id it names.
        after: u32,
    },
    /// A target must follow itself.
    #[error("target {0} must be visited after itself")]
    AfterItself(u32),
    /// The "after" constraints form a cycle, so none of its targets can ever be visited.
    #[error("the \"after\" constraints form a cycle: {}", cycle_text(.0))]
    CyclicAfter(Vec<u32>),
    /// The distance function of [`crate::Problem::new`] gave a value that is not a length
    /// (NaN, negative or infinite) for a pair of nodes. An unreachable pair is `None`, not
    /// an infinite `Some`.
    #[error(
        "the distance from {from} to {to} is {} (it must be finite and >= 0, or None for unreachable)",
        ShortNumber(*.value)
    )]
    InvalidDistance {
        /// Where the distance is measured from: a vehicle's start node or a target.
        from: NodeKey,
        /// The target it is measured to.
        to: NodeKey,
        /// The value given.
        value: f64,
    },
    /// A vehicle or target is not a node of the cost map the problem is built from.
    #[error("{0} is not in the cost map")]
    NotInCostMap(NodeKey),
    /// A planner parameter is out of range.
    #[error("{name} = {} is invalid ({requirement})", ShortNumber(*.value))]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        requirement: &'static str,
    },
    /// The cost map refused a generated scene (see [`crate::random_instance()`]).
    #[error("the scene was refused by the cost map: {0}")]
    Scene(String),
    /// Petal enumeration would exceed the limit (a horizon too long for the instance; the
    /// exact baseline on too many targets).
    #[error(
        "vehicle {vehicle}: more than {limit} petals of up to {horizon} targets (max_petals): RHTA needs a shorter horizon, the exact baseline fewer targets"
    )]
    TooManyPetals {
        /// The vehicle whose petals overflowed.
        vehicle: u32,
        /// The horizon (petal length) asked for.
        horizon: usize,
        /// The limit, [`crate::RhtaOptions::max_petals`].
        limit: usize,
    },
}

fn cycle_text(cycle: &[u32]) -> String {
    let mut ids: Vec<String> = cycle.iter().map(|id| format!("target {id}")).collect();
    if let Some(first) = ids.first().cloned() {
        ids.push(first);
    }
    ids.join(" after ")
}
