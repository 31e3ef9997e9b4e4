//! The planner's parameters, with their defaults and their checks.

use std::time::{Duration, Instant};

use crate::RhtaError;

/// Parameters of [`crate::plan`] and [`crate::exact()`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RhtaOptions {
    /// The horizon m: the most targets in one petal (`>= 1`; [`crate::exact()`] ignores it).
    /// Default 2, the thesis's recommended trade-off (sec. 1.1.2).
    pub horizon: usize,
    /// The time discount lambda in (0, 1]: a visit `t` seconds after the planning moment
    /// ([`crate::Problem::planning_time`]) scores `value * lambda^t`. Default 0.995 per
    /// second.
    pub discount: f64,
    /// Weight of the cost-to-go in [0, 1] (see `docs/rhta.md`): each petal also earns this
    /// share of the best discounted value its vehicle could still collect after the petal,
    /// counted from what its vehicle could collect from where it stands (the empty petal's).
    /// 0 turns the cost-to-go off; it is always off once the horizon covers every
    /// remaining target. Default 0.5.
    pub cost_to_go: f64,
    /// Wall-clock limit of one horizon (of [`crate::plan`]) or of the whole call (of
    /// [`crate::exact()`]): the petal enumeration, building the MILPs and every cut round
    /// together. Past it a horizon uses the best choice found
    /// ([`SolveStatus::TimeLimit`](crate::SolveStatus::TimeLimit)), or, with none (the
    /// enumeration or the first MILP unfinished), falls back
    /// ([`SolveStatus::Fallback`](crate::SolveStatus::Fallback)); see `docs/rhta.md`. It is
    /// kept to within a small margin: what HiGHS takes to notice its own limit, the
    /// evaluation of the last choice, and the fallback's greedy rounds. `None` for no
    /// limit. Default 10 s.
    pub time_limit: Option<Duration>,
    /// Relative MIP gap at which HiGHS may call a horizon optimal. Default 1e-6.
    pub relative_gap: f64,
    /// Most MILP rounds per horizon that the timing cuts may take (see `docs/rhta.md`).
    /// Default 200.
    pub max_cut_rounds: usize,
    /// Most petals per vehicle and horizon: the enumeration stops as soon as one vehicle
    /// has more, and planning gives up with [`RhtaError::TooManyPetals`] (it is a memory
    /// bound, and a sign that the horizon is too long for the instance). Default 2 000 000.
    pub max_petals: usize,
}

impl Default for RhtaOptions {
    fn default() -> Self {
        RhtaOptions {
            horizon: 2,
            discount: 0.995,
            cost_to_go: 0.5,
            time_limit: Some(Duration::from_secs(10)),
            relative_gap: 1e-6,
            max_cut_rounds: 200,
            max_petals: 2_000_000,
        }
    }
}

impl RhtaOptions {
    /// The defaults with another horizon.
    pub fn with_horizon(horizon: usize) -> RhtaOptions {
        RhtaOptions {
            horizon,
            ..RhtaOptions::default()
        }
    }

    /// The moment the time limit of a solve begun at `started` runs out; `None` without a
    /// limit (or with one too far off to represent).
    pub(crate) fn deadline(&self, started: Instant) -> Option<Instant> {
        self.time_limit.and_then(|limit| started.checked_add(limit))
    }

    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<(), RhtaError> {
        let invalid = |name, value, requirement| {
            Err(RhtaError::InvalidParameter {
                name,
                value,
                requirement,
            })
        };
        if self.horizon == 0 {
            return invalid("horizon", 0.0, ">= 1");
        }
        if !(self.discount > 0.0 && self.discount <= 1.0) {
            return invalid("discount", self.discount, "in (0, 1]");
        }
        if !(0.0..=1.0).contains(&self.cost_to_go) {
            return invalid("cost_to_go", self.cost_to_go, "in [0, 1]");
        }
        if !(self.relative_gap.is_finite() && self.relative_gap >= 0.0) {
            return invalid("relative_gap", self.relative_gap, "finite and >= 0");
        }
        if self.max_cut_rounds == 0 {
            return invalid("max_cut_rounds", 0.0, ">= 1");
        }
        if self.max_petals == 0 {
            return invalid("max_petals", 0.0, ">= 1");
        }
        Ok(())
    }
}
