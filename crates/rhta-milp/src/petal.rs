//! Petal enumeration: every ordered visit of at most m open targets a vehicle may make from
//! where it stands, with its arrival times and its discounted score.
//!
//! The enumeration is a dynamic programme over (set visited, last target). Two orders of
//! the same set that end at the same target are compared by score and arrival: the one
//! that scores no more *and* arrives no sooner can be dropped, because everything after it
//! (the later arrivals, the window checks, the cost-to-go) only gets worse with a later
//! arrival. Only the best order of each set becomes a MILP column: the MILP sees a set, a
//! score and a first target. Sets through timing-sensitive targets (see
//! `PlanState::timing_sensitive`) keep every order: another vehicle's visit may delay
//! them, and which order suffers least depends on the other petals.

use std::collections::HashMap;

use rayon::prelude::*;

use crate::state::{At, PlanState};
use crate::{Problem, RhtaError, TIME_TOLERANCE};

/// One petal: an ordered visit of targets by one vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct Petal {
    /// The vehicle, as an index into [`Problem::vehicles`].
    pub vehicle: usize,
    /// The targets in visiting order, as indices into [`Problem::targets`].
    pub targets: Vec<usize>,
    /// The arrival time at each, counting loiter for windows and for predecessors already
    /// committed or earlier in the petal (not for predecessors on other vehicles' petals:
    /// the MILP's timing cuts account for those).
    pub arrivals: Vec<f64>,
    /// Sum of `value * discount^(arrival - t0)` over its targets, `t0` the
    /// [`Problem::planning_time`].
    pub score: f64,
    /// Its cost-to-go (see `docs/rhta.md`), already weighted.
    pub cost_to_go: f64,
}

impl Petal {
    /// What the MILP maximises for this petal: score plus cost-to-go.
    pub fn objective(&self) -> f64 {
        self.score + self.cost_to_go
    }
}

/// The petals of one horizon, grouped by vehicle.
#[derive(Clone, Debug, Default)]
pub struct PetalSet {
    /// All petals, vehicle by vehicle (input order).
    pub petals: Vec<Petal>,
}

impl PetalSet {
    /// The petals of the first horizon of `problem` (every vehicle at its start), for
    /// inspection and benchmarks. Errors: bad options; [`RhtaError::TooManyPetals`].
    pub fn initial(problem: &Problem, options: &crate::RhtaOptions) -> Result<PetalSet, RhtaError> {
        options.validate()?;
        let state = PlanState::new(problem);
        enumerate(problem, &state, options.horizon, options)
    }

    /// How many petals there are.
    pub fn len(&self) -> usize {
        self.petals.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.petals.is_empty()
    }
}

/// A partial petal during the enumeration.
#[derive(Clone, Debug)]
struct Label {
    /// Local indices (into the open list) in visiting order.
    sequence: Vec<u16>,
    arrivals: Vec<f64>,
    /// Arrival at the last target.
    time: f64,
    score: f64,
}

/// Work (vehicles times candidate extensions) below which enumeration stays on one thread.
const PARALLEL_WORK_THRESHOLD: usize = 20_000;

/// Enumerates the petals of length `1..=horizon` of every vehicle from `state`.
pub(crate) fn enumerate(
    problem: &Problem,
    state: &PlanState,
    horizon: usize,
    options: &crate::RhtaOptions,
) -> Result<PetalSet, RhtaError> {
    let open = state.open_targets(problem);
    let horizon = horizon.min(open.len());
    if horizon == 0 {
        return Ok(PetalSet::default());
    }
    let sensitive_all = state.timing_sensitive(problem);
    let sensitive: Vec<bool> = open.iter().map(|&j| sensitive_all[j]).collect();
    // The cost-to-go values what lies beyond the horizon; when the horizon covers every
    // open target there is nothing beyond it.
    let cost_to_go = if horizon < open.len() {
        options.cost_to_go
    } else {
        0.0
    };
    let context = Context {
        problem,
        state,
        open: &open,
        sensitive: &sensitive,
        horizon,
        discount: options.discount,
        cost_to_go,
        max_petals: options.max_petals,
    };
    let vehicles: Vec<usize> = (0..problem.vehicles.len()).collect();
    let work = vehicles.len() * open.len().saturating_pow(horizon.min(3) as u32);
    let per_vehicle: Vec<Result<Vec<Petal>, RhtaError>> = if work < PARALLEL_WORK_THRESHOLD {
        vehicles
            .iter()
            .map(|&v| context.vehicle_petals(v))
            .collect()
    } else {
        vehicles
            .par_iter()
            .map(|&v| context.vehicle_petals(v))
            .collect()
    };
    let mut petals = Vec::new();
    for result in per_vehicle {
        petals.extend(result?);
    }
    Ok(PetalSet { petals })
}

struct Context<'a> {
    problem: &'a Problem,
    state: &'a PlanState,
    open: &'a [usize],
    sensitive: &'a [bool],
    horizon: usize,
    discount: f64,
    cost_to_go: f64,
    max_petals: usize,
}

impl Context<'_> {
    fn vehicle_petals(&self, v: usize) -> Result<Vec<Petal>, RhtaError> {
        let start = Label {
            sequence: Vec::new(),
            arrivals: Vec::new(),
            time: self.state.ready[v],
            score: 0.0,
        };
        let mut layer: Vec<Label> = vec![start];
        // Best petal per set (insensitive sets) and every petal (sensitive sets).
        let mut best: HashMap<Vec<u16>, Petal> = HashMap::new();
        let mut every: Vec<Petal> = Vec::new();
        let mut labels_seen = 0usize;
        for _ in 0..self.horizon {
            let mut next: HashMap<(Vec<u16>, u16), Vec<Label>> = HashMap::new();
            for label in &layer {
                for c in 0..self.open.len() as u16 {
                    let Some(extended) = self.extend(v, label, c) else {
                        continue;
                    };
                    let mut set = extended.sequence.clone();
                    set.sort_unstable();
                    let sensitive = set.iter().any(|&x| self.sensitive[x as usize]);
                    let labels = next.entry((set, c)).or_default();
                    if sensitive {
                        labels.push(extended);
                    } else {
                        insert_pareto(labels, extended);
                    }
                }
            }
            layer = Vec::new();
            for ((set, _), labels) in next {
                let sensitive = set.iter().any(|&x| self.sensitive[x as usize]);
                for label in labels {
                    labels_seen += 1;
                    if labels_seen > self.max_petals {
                        return Err(RhtaError::TooManyPetals {
                            vehicle: self.problem.vehicles[v].id,
                            horizon: self.horizon,
                            limit: self.max_petals,
                        });
                    }
                    let petal = self.petal(v, &label, &set);
                    if sensitive {
                        every.push(petal);
                    } else {
                        match best.get(&set) {
                            Some(b) if b.objective() >= petal.objective() => {}
                            _ => {
                                best.insert(set.clone(), petal);
                            }
                        }
                    }
                    layer.push(label);
                }
            }
            if layer.is_empty() {
                break;
            }
        }
        let mut petals: Vec<Petal> = best.into_values().chain(every).collect();
        // A canonical order, so that results do not depend on hashing.
        petals.sort_by(|a, b| a.targets.cmp(&b.targets));
        Ok(petals)
    }

    /// `label` followed by open target `c` (local index), if vehicle `v` may do that.
    fn extend(&self, v: usize, label: &Label, c: u16) -> Option<Label> {
        let problem = self.problem;
        let j = self.open[c as usize];
        if !problem.capable[v][j] || label.sequence.contains(&c) {
            return None;
        }
        // A target already in the petal that must follow `j` would come before it.
        if label
            .sequence
            .iter()
            .any(|&b| problem.successors[j].contains(&self.open[b as usize]))
        {
            return None;
        }
        let travel = match label.sequence.last() {
            None => self.state.travel(problem, v, j),
            Some(&last) => problem.target_travel(v, self.open[last as usize], j),
        };
        let (open_time, _) = problem.window(j);
        let mut arrival = (label.time + travel).max(open_time);
        for &(k, gap) in &problem.predecessors[j] {
            if let Some((_, t)) = self.state.committed[k] {
                arrival = arrival.max(t + gap);
            } else if let Some(position) = label
                .sequence
                .iter()
                .position(|&b| self.open[b as usize] == k)
            {
                arrival = arrival.max(label.arrivals[position] + gap);
            } else if !self.state.is_open(problem, k) {
                return None;
            }
            // Otherwise `k` is open: another vehicle's petal must visit it first, which
            // the MILP enforces (a precedence row and the timing cuts).
        }
        if !arrival.is_finite() || arrival > self.state.deadline[j] + TIME_TOLERANCE {
            return None;
        }
        let mut next = label.clone();
        next.sequence.push(c);
        next.arrivals.push(arrival);
        next.time = arrival;
        next.score += problem.visit_score(j, arrival, self.discount);
        Some(next)
    }

    fn petal(&self, v: usize, label: &Label, set: &[u16]) -> Petal {
        let targets: Vec<usize> = label
            .sequence
            .iter()
            .map(|&c| self.open[c as usize])
            .collect();
        let cost_to_go = if self.cost_to_go > 0.0 {
            self.cost_to_go * self.best_next_value(v, label, set)
        } else {
            0.0
        };
        Petal {
            vehicle: v,
            targets,
            arrivals: label.arrivals.clone(),
            score: label.score,
            cost_to_go,
        }
    }

    /// The best discounted value vehicle `v` could collect with one more visit after the
    /// petal: over the open targets outside it that `v` may visit, the score of the arrival
    /// straight from the petal's end (loitering for the window), if within
    /// the window.
    fn best_next_value(&self, v: usize, label: &Label, set: &[u16]) -> f64 {
        let problem = self.problem;
        let last = label.sequence.last().map(|&c| self.open[c as usize]);
        let mut best = 0.0f64;
        for (c, &k) in self.open.iter().enumerate() {
            if !problem.capable[v][k] || set.binary_search(&(c as u16)).is_ok() {
                continue;
            }
            let travel = match last {
                Some(i) => problem.target_travel(v, i, k),
                None => match self.state.at[v] {
                    At::Start => problem.start_travel(v, k),
                    At::Target(i) => problem.target_travel(v, i, k),
                },
            };
            let arrival = (label.time + travel).max(problem.window(k).0);
            if arrival.is_finite() && arrival <= self.state.deadline[k] + TIME_TOLERANCE {
                best = best.max(problem.visit_score(k, arrival, self.discount));
            }
        }
        best
    }
}

/// Adds `label` to a Pareto set of (higher score, earlier arrival) labels.
fn insert_pareto(labels: &mut Vec<Label>, label: Label) {
    if labels
        .iter()
        .any(|l| l.score >= label.score && l.time <= label.time)
    {
        return;
    }
    labels.retain(|l| !(label.score >= l.score && label.time <= l.time));
    labels.push(label);
}
