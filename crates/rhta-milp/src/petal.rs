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

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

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
    /// Its cost-to-go (see `docs/rhta.md`), already weighted, counted from what the
    /// vehicle's empty petal earns (the cost-to-go from where it stands): negative for a
    /// petal that ends where less is left to collect than where the vehicle stands.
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
    /// inspection and benchmarks. [`RhtaOptions::time_limit`](crate::RhtaOptions::time_limit)
    /// does not apply (there is no fallback to turn to). Errors: bad options;
    /// [`RhtaError::TooManyPetals`], as soon as one vehicle has more than
    /// [`RhtaOptions::max_petals`](crate::RhtaOptions::max_petals).
    pub fn initial(problem: &Problem, options: &crate::RhtaOptions) -> Result<PetalSet, RhtaError> {
        options.validate()?;
        let state = PlanState::new(problem);
        enumerate(problem, &state, options.horizon, options, None).map_err(|stop| match stop {
            EnumerationStop::TooManyPetals { error, .. } => error,
            EnumerationStop::Deadline => unreachable!("no deadline was given"),
        })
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

/// Partial petals a vehicle's enumeration processes between two looks at the clock (and at
/// whether a vehicle before it has overflowed): each costs up to one extension per
/// open target, so the clock costs nothing next to them, and a few hundred of them take
/// well under a millisecond.
const LABELS_PER_CHECK: usize = 256;

/// Why an enumeration stopped before it finished.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum EnumerationStop {
    /// A vehicle has more petals than [`crate::RhtaOptions::max_petals`]: the error names
    /// it; `found` is how many it had found when it stopped (the cap plus one).
    TooManyPetals { error: RhtaError, found: usize },
    /// The deadline passed.
    Deadline,
}

/// Enumerates the petals of length `1..=horizon` of every vehicle from `state`.
///
/// Stops as soon as one vehicle holds more than `options.max_petals` petals, or `deadline`
/// passes (checked every [`LABELS_PER_CHECK`] partial petals of each vehicle); the other
/// vehicles' enumerations, in parallel, stop at their next check, except that an overflow
/// stops only the vehicles after it in the problem's order: so the vehicle an overflow names
/// is the first in order whose petals overflow, whatever the threads did (each vehicle
/// before it runs to its end or its own overflow, at most the cap).
pub(crate) fn enumerate(
    problem: &Problem,
    state: &PlanState,
    horizon: usize,
    options: &crate::RhtaOptions,
    deadline: Option<Instant>,
) -> Result<PetalSet, EnumerationStop> {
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
        deadline,
        first_overflow: AtomicUsize::new(usize::MAX),
        past_deadline: AtomicBool::new(false),
    };
    if context.past_deadline() {
        return Err(EnumerationStop::Deadline);
    }
    let vehicles: Vec<usize> = (0..problem.vehicles.len()).collect();
    let work = vehicles.len() * open.len().saturating_pow(horizon.min(3) as u32);
    let per_vehicle: Vec<Result<Vec<Petal>, EnumerationStop>> = if work < PARALLEL_WORK_THRESHOLD {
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
    let mut stop = None;
    for result in per_vehicle {
        match result {
            Ok(more) => petals.extend(more),
            // The vehicle that overflowed is the error, not the deadline or the stop it
            // caused in the others (which report `Deadline`).
            Err(stop @ EnumerationStop::TooManyPetals { .. }) => return Err(stop),
            Err(EnumerationStop::Deadline) => stop = Some(EnumerationStop::Deadline),
        }
    }
    match stop {
        Some(stop) => Err(stop),
        None => Ok(PetalSet { petals }),
    }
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
    deadline: Option<Instant>,
    /// The first vehicle, in order, whose petals overflowed (`usize::MAX`: none yet): the
    /// vehicles after it stop.
    first_overflow: AtomicUsize,
    /// Set when the deadline has passed: every vehicle stops.
    past_deadline: AtomicBool,
}

impl Context<'_> {
    fn past_deadline(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Whether vehicle `v` stops now: a vehicle before it overflowed, or the deadline
    /// passed. An overflow of a vehicle after it does not stop it: it may overflow too, and
    /// then it is the one to name.
    fn should_stop(&self, v: usize) -> bool {
        if self.past_deadline.load(Ordering::Relaxed)
            || self.first_overflow.load(Ordering::Relaxed) < v
        {
            return true;
        }
        if self.past_deadline() {
            self.past_deadline.store(true, Ordering::Relaxed);
            return true;
        }
        false
    }

    /// Records that vehicle `v`'s petals overflowed.
    fn overflowed(&self, v: usize) {
        self.first_overflow.fetch_min(v, Ordering::Relaxed);
    }

    /// The petals of vehicle `v`. `Err(Deadline)` also when a vehicle before it overflowed
    /// (`enumerate` then reports that one).
    fn vehicle_petals(&self, v: usize) -> Result<Vec<Petal>, EnumerationStop> {
        if self.should_stop(v) {
            return Err(EnumerationStop::Deadline);
        }
        let start = Label {
            sequence: Vec::new(),
            arrivals: Vec::new(),
            time: self.state.ready[v],
            score: 0.0,
        };
        // What the vehicle's empty petal (no petal chosen) earns: the cost-to-go from where
        // it stands. Every petal's cost-to-go is counted relative to it (see `petal`).
        let idle_cost_to_go = if self.cost_to_go > 0.0 {
            self.cost_to_go * self.best_next_value(v, &start, &[])
        } else {
            0.0
        };
        let mut layer: Vec<Label> = vec![start];
        // Best petal per set (insensitive sets) and every petal (sensitive sets).
        let mut best: BTreeMap<Vec<u16>, Petal> = BTreeMap::new();
        let mut every: Vec<Petal> = Vec::new();
        // Petals of the finished layers, and of the layer being built: every partial petal
        // is a petal, so their sum is what `max_petals` caps, checked as each one is found.
        let mut labels_seen = 0usize;
        let mut processed = 0usize;
        let too_many = |found| {
            self.overflowed(v);
            EnumerationStop::TooManyPetals {
                error: RhtaError::TooManyPetals {
                    vehicle: self.problem.vehicles[v].id,
                    horizon: self.horizon,
                    limit: self.max_petals,
                },
                found,
            }
        };
        let mut tick = || {
            processed += 1;
            processed.is_multiple_of(LABELS_PER_CHECK) && self.should_stop(v)
        };
        for _ in 0..self.horizon {
            let mut next: BTreeMap<(Vec<u16>, u16), Vec<Label>> = BTreeMap::new();
            let mut held = 0usize;
            let mut stop = None;
            'extend: for label in &layer {
                if tick() {
                    stop = Some(EnumerationStop::Deadline);
                    break;
                }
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
                        held += 1;
                    } else if let Some(displaced) = insert_pareto(labels, extended) {
                        held = held + 1 - displaced;
                    }
                    if labels_seen + held > self.max_petals {
                        stop = Some(too_many(labels_seen + held));
                        break 'extend;
                    }
                }
            }
            if let Some(stop) = stop {
                return Err(abandon(stop, (layer, next, best, every)));
            }
            labels_seen += held;
            layer = Vec::new();
            let mut entries = next.into_iter();
            while let Some(((set, _), labels)) = entries.next() {
                let sensitive = set.iter().any(|&x| self.sensitive[x as usize]);
                let mut labels = labels.into_iter();
                while let Some(label) = labels.next() {
                    if tick() {
                        let work = (entries, labels, layer, best, every);
                        return Err(abandon(EnumerationStop::Deadline, work));
                    }
                    let petal = self.petal(v, &label, &set, idle_cost_to_go);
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
        // A target already in the petal, or committed to this vehicle, that must follow `j`
        // would come before it (at the same instant, with a zero gap and no travel: the
        // vehicle's order is still the order of the visits).
        if label
            .sequence
            .iter()
            .any(|&b| problem.successors[j].contains(&self.open[b as usize]))
            || problem.successors[j]
                .iter()
                .any(|&s| self.state.committed[s].is_some_and(|(w, _)| w == v))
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
            match self.timed_visit(label, k) {
                Some(t) => arrival = arrival.max(t + gap),
                None if !self.state.is_open(problem, k) => return None,
                // `k` is open: another vehicle's petal must visit it first, which the MILP
                // enforces (a precedence row and the timing cuts).
                None => {}
            }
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

    /// When target `k` is visited, where that is timed for a petal at `label`: committed
    /// before this horizon, or earlier in the petal.
    fn timed_visit(&self, label: &Label, k: usize) -> Option<f64> {
        self.state.committed[k].map(|(_, t)| t).or_else(|| {
            label
                .sequence
                .iter()
                .position(|&b| self.open[b as usize] == k)
                .map(|position| label.arrivals[position])
        })
    }

    /// The petal of `label`; `idle_cost_to_go` is the cost-to-go of the vehicle's empty petal, which
    /// the MILP earns when it chooses no petal of `v`: the petal's cost-to-go is counted
    /// relative to it, so that a vehicle is not paid a second estimate of the future only
    /// for being given a target.
    fn petal(&self, v: usize, label: &Label, set: &[u16], idle_cost_to_go: f64) -> Petal {
        let targets: Vec<usize> = label
            .sequence
            .iter()
            .map(|&c| self.open[c as usize])
            .collect();
        let cost_to_go = if self.cost_to_go > 0.0 {
            self.cost_to_go * self.best_next_value(v, label, set) - idle_cost_to_go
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
            let mut arrival = (label.time + travel).max(problem.window(k).0);
            // Its "after" constraints whose predecessor's visit is timed, committed or in the
            // petal: the gap after it. A predecessor still open elsewhere, whose visit is not
            // timed yet, is not waited for, as before (ruling such targets out made RHTA
            // worse on more random instances with "after" constraints than it made it better:
            // 18 against 9 of 60).
            for &(pred, gap) in &problem.predecessors[k] {
                if let Some(t) = self.timed_visit(label, pred) {
                    arrival = arrival.max(t + gap);
                }
            }
            if arrival.is_finite() && arrival <= self.state.deadline[k] + TIME_TOLERANCE {
                best = best.max(problem.visit_score(k, arrival, self.discount));
            }
        }
        best
    }
}

/// `stop`, with the enumeration's partial work freed on the thread pool rather than here:
/// millions of small allocations take a good part of a second to free (0.55 s at the 10 s
/// default limit on a 4-vehicle, 16-target exact baseline), and a stopped enumeration is
/// one whose caller is out of time or about to report an error.
fn abandon(stop: EnumerationStop, work: impl Send + 'static) -> EnumerationStop {
    rayon::spawn(move || drop(work));
    stop
}

/// Adds `label` to a Pareto set of (higher score, earlier arrival) labels: `None` when a
/// label of the set dominates it (it is not added), else how many it displaced.
fn insert_pareto(labels: &mut Vec<Label>, label: Label) -> Option<usize> {
    if labels
        .iter()
        .any(|l| l.score >= label.score && l.time <= label.time)
    {
        return None;
    }
    let before = labels.len();
    labels.retain(|l| !(label.score >= l.score && label.time <= l.time));
    let removed = before - labels.len();
    labels.push(label);
    Some(removed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::plane_problem;
    use crate::{RhtaOptions, TargetSpec, VehicleSpec};

    #[test]
    fn the_petal_cap_stops_the_enumeration_at_once() {
        // Eight targets in a row: 8 petals of one target, 56 of two, 336 of three. The cap
        // was checked once a layer was complete, so a cap of 10 let the whole second
        // layer be built first (and on the exact baseline of 4 vehicles and 16 targets, a
        // cap of 50,000 took 0.4 s, a third of it past the cap).
        let problem = plane_problem(
            vec![(VehicleSpec::new(1, 1.0), (0.0, 0.0))],
            (1..=8)
                .map(|id| (TargetSpec::new(id, 100.0), (f64::from(id), 0.0)))
                .collect(),
        );
        let options = RhtaOptions {
            horizon: 3,
            max_petals: 10,
            ..RhtaOptions::default()
        };
        let state = PlanState::new(&problem);
        let stop = enumerate(&problem, &state, 3, &options, None).unwrap_err();
        assert_eq!(
            stop,
            EnumerationStop::TooManyPetals {
                error: RhtaError::TooManyPetals {
                    vehicle: 1,
                    horizon: 3,
                    limit: 10
                },
                found: 11,
            }
        );
        // At the cap itself, nothing stops.
        let enough = RhtaOptions {
            max_petals: 8 + 56 + 336,
            ..options
        };
        let petals = enumerate(&problem, &state, 3, &enough, None).unwrap();
        assert!(!petals.is_empty());
    }

    /// The cost-to-go waits for a gap after a predecessor in the petal: target 2 must come
    /// 50 s after target 1, so after the petal [1] the best next visit is at t = 60, not at
    /// t = 20 when the vehicle could first reach it (which valued it at its bare arrival).
    #[test]
    fn the_cost_to_go_keeps_the_gap_after_a_predecessor_in_the_petal() {
        let mut follower = TargetSpec::new(2, 100.0);
        follower.after = vec![crate::AfterTarget {
            target: 1,
            gap: 50.0,
        }];
        let problem = plane_problem(
            vec![(VehicleSpec::new(1, 1.0), (0.0, 0.0))],
            vec![
                (TargetSpec::new(1, 100.0), (10.0, 0.0)),
                (follower, (20.0, 0.0)),
                (TargetSpec::new(3, 1.0), (30.0, 0.0)),
            ],
        );
        let options = RhtaOptions {
            horizon: 1,
            ..RhtaOptions::default()
        };
        let state = PlanState::new(&problem);
        let petals = enumerate(&problem, &state, 1, &options, None).unwrap();
        let first = petals
            .petals
            .iter()
            .find(|p| p.targets == [0])
            .expect("the petal [1]");
        let (w, lambda) = (options.cost_to_go, options.discount);
        // What the empty petal earns, from the start: target 1 at t = 10 is the best.
        let idle = w * 100.0 * lambda.powf(10.0);
        let expected = w * 100.0 * lambda.powf(60.0) - idle;
        assert!(
            (first.cost_to_go - expected).abs() < 1e-9,
            "{} against {expected}",
            first.cost_to_go
        );
    }

    /// An overflow stops only the vehicles after it, so that the first vehicle in order to
    /// overflow is the one named, whichever thread got there first (any overflow stopped
    /// every vehicle, and a later vehicle's overflow could stop an earlier one's).
    #[test]
    fn an_overflow_stops_only_the_vehicles_after_it() {
        let problem = plane_problem(
            (1..=3)
                .map(|id| (VehicleSpec::new(id, 1.0), (0.0, f64::from(id))))
                .collect(),
            vec![(TargetSpec::new(1, 100.0), (1.0, 0.0))],
        );
        let state = PlanState::new(&problem);
        let open = state.open_targets(&problem);
        let sensitive = vec![false; open.len()];
        let context = Context {
            problem: &problem,
            state: &state,
            open: &open,
            sensitive: &sensitive,
            horizon: 1,
            discount: 1.0,
            cost_to_go: 0.0,
            max_petals: 10,
            deadline: None,
            first_overflow: AtomicUsize::new(usize::MAX),
            past_deadline: AtomicBool::new(false),
        };
        let stops = || (0..3).map(|v| context.should_stop(v)).collect::<Vec<_>>();
        assert_eq!(stops(), [false, false, false]);
        context.overflowed(1);
        assert_eq!(stops(), [false, false, true]);
        context.overflowed(2);
        assert_eq!(
            stops(),
            [false, false, true],
            "a later overflow changes nothing"
        );
        context.overflowed(0);
        assert_eq!(stops(), [false, true, true]);
        context.past_deadline.store(true, Ordering::Relaxed);
        assert_eq!(stops(), [true, true, true]);
    }

    /// When every vehicle overflows, the error names the first in order, on the parallel
    /// path too.
    #[test]
    fn an_overflow_names_the_first_vehicle_in_order_every_time() {
        let problem = plane_problem(
            (1..=8)
                .map(|id| (VehicleSpec::new(id, 1.0), (0.0, f64::from(id))))
                .collect(),
            (1..=14)
                .map(|id| (TargetSpec::new(id, 100.0), (f64::from(id), 0.0)))
                .collect(),
        );
        let options = RhtaOptions {
            horizon: 3,
            max_petals: 100,
            ..RhtaOptions::default()
        };
        let state = PlanState::new(&problem);
        // 8 vehicles x 14^3 is past the threshold: the parallel path. Each vehicle has one
        // petal per set of up to 3 of the 14 targets, 469, past the cap.
        assert!(8 * 14usize.pow(3) >= PARALLEL_WORK_THRESHOLD);
        for _ in 0..20 {
            match enumerate(&problem, &state, 3, &options, None).unwrap_err() {
                EnumerationStop::TooManyPetals {
                    error: RhtaError::TooManyPetals { vehicle, .. },
                    ..
                } => assert_eq!(vehicle, 1),
                other => panic!("{other:?}"),
            }
        }
    }

    #[test]
    fn a_deadline_stops_the_enumeration() {
        let problem = plane_problem(
            vec![(VehicleSpec::new(1, 1.0), (0.0, 0.0))],
            vec![(TargetSpec::new(1, 100.0), (1.0, 0.0))],
        );
        let state = PlanState::new(&problem);
        let options = RhtaOptions::default();
        let past = Some(Instant::now());
        assert_eq!(
            enumerate(&problem, &state, 2, &options, past).unwrap_err(),
            EnumerationStop::Deadline
        );
    }

    #[test]
    fn tied_petals_are_chosen_the_same_way_every_time() {
        // Two targets of one value at one point: both orders tie. The petals of one set
        // were kept by a hash map's order, which differs between maps, so the plan flipped
        // between [1, 2] and [2, 1] from run to run (and on random scenarios the number of
        // targets a horizon took changed with it).
        let problem = plane_problem(
            vec![(VehicleSpec::new(1, 1.0), (0.0, 0.0))],
            vec![
                (TargetSpec::new(1, 100.0), (5.0, 0.0)),
                (TargetSpec::new(2, 100.0), (5.0, 0.0)),
                (TargetSpec::new(3, 100.0), (5.0, 4.0)),
            ],
        );
        let options = RhtaOptions {
            horizon: 3,
            ..RhtaOptions::default()
        };
        let state = PlanState::new(&problem);
        let first = enumerate(&problem, &state, 3, &options, None)
            .unwrap()
            .petals;
        let plan = crate::plan(&problem, &options).unwrap();
        for _ in 0..40 {
            let again = enumerate(&problem, &state, 3, &options, None)
                .unwrap()
                .petals;
            assert_eq!(again, first);
            assert_eq!(
                crate::plan(&problem, &options).unwrap().vehicles,
                plan.vehicles
            );
        }
    }
}
