//! What a planner returns: each vehicle's visits and arrival times, the score, the targets
//! left out and why, and a record of every solve.

use serde::Serialize;

use crate::UnassignedReason;

/// A complete task assignment.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Assignment {
    /// Every vehicle of the problem, in input order, with its visits (possibly none).
    pub vehicles: Vec<VehiclePlan>,
    /// Sum over the visits of `value * discount^(arrival - t0)`: measured from the planning
    /// moment `t0` ([`crate::Problem::planning_time`]), where a visit scores its full value.
    pub score: f64,
    /// The discount lambda the score is measured with: the planner's
    /// [`RhtaOptions::discount`](crate::RhtaOptions::discount). [`crate::verify()`] checks
    /// the score under it.
    pub discount: f64,
    /// Every target not visited, in input order, with the reason.
    pub unassigned: Vec<Unassigned>,
    /// One record per horizon (one in all for [`crate::exact()`]).
    pub solves: Vec<SolveRecord>,
}

impl Assignment {
    /// How many targets are visited.
    pub fn assigned_count(&self) -> usize {
        self.vehicles.iter().map(|v| v.targets.len()).sum()
    }

    /// Total wall-clock time of the solves, in seconds.
    pub fn solve_seconds(&self) -> f64 {
        // From +0, as the score: an empty `sum` is -0.
        self.solves.iter().fold(0.0, |total, s| total + s.seconds)
    }
}

/// One vehicle's visits.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VehiclePlan {
    /// The vehicle's id.
    pub id: u32,
    /// The targets it visits, by id, in order.
    pub targets: Vec<u32>,
    /// Its arrival time at each, in seconds (after any loiter).
    pub arrivals: Vec<f64>,
}

/// A target that is not visited.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Unassigned {
    /// The target's id.
    pub id: u32,
    /// Why it is not visited.
    pub reason: UnassignedReason,
}

/// How one horizon's solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SolveStatus {
    /// HiGHS proved the horizon's choice optimal (within the relative gap).
    Optimal,
    /// The time limit (or the cut-round limit) stopped the solve; the best feasible choice
    /// found was used.
    TimeLimit,
    /// HiGHS failed or found no feasible choice in time, or the time limit ran out before
    /// the petal enumeration finished (then [`SolveRecord::petals`] is 0): the previous
    /// horizon's remaining plan, or else a greedy choice, was used (logged with
    /// `tracing::warn!`); or the exact baseline stopped (as for `TimeLimit`) with a best
    /// choice below the greedy plan, which it kept (logged with `tracing::info!`).
    Fallback,
}

impl SolveStatus {
    /// The status as the JSON output spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            SolveStatus::Optimal => "optimal",
            SolveStatus::TimeLimit => "time_limit",
            SolveStatus::Fallback => "fallback",
        }
    }
}

/// The record of one horizon's solve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SolveRecord {
    /// Wall-clock seconds of the horizon: petal enumeration and every MILP round.
    pub seconds: f64,
    /// How it ended.
    pub status: SolveStatus,
    /// MILP petal columns (non-empty petals); 0 when the enumeration did not finish.
    pub petals: usize,
    /// MILP rounds (1 unless timing cuts were added).
    pub rounds: usize,
    /// The relative MIP gap HiGHS reported for the last round, when it reported one.
    pub gap: Option<f64>,
}
