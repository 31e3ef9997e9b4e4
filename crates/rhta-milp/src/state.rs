//! Where the receding-horizon loop stands: each vehicle's position and ready time, the
//! committed visits, and the obligations those commitments leave behind.

use crate::Problem;

/// Where a vehicle is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum At {
    /// At its start node.
    Start,
    /// At a target it has been committed to (index).
    Target(usize),
}

/// The planning state between two horizons.
#[derive(Clone, Debug)]
pub(crate) struct PlanState {
    /// Each vehicle's position.
    pub(crate) at: Vec<At>,
    /// Each vehicle's ready time (its last committed arrival, or its availability).
    pub(crate) ready: Vec<f64>,
    /// Each target's committed visit: (vehicle, arrival time).
    pub(crate) committed: Vec<Option<(usize, f64)>>,
    /// Each target's latest allowed arrival: its window's close, tightened when a target
    /// that must follow it was committed first (its arrival minus the gap).
    pub(crate) deadline: Vec<f64>,
    /// Targets that must still be visited because a committed target follows them.
    pub(crate) must_visit: Vec<bool>,
    /// Each vehicle's committed visits, in order: (target, arrival).
    pub(crate) sequences: Vec<Vec<(usize, f64)>>,
}

impl PlanState {
    /// The state at the start of the mission.
    pub(crate) fn new(problem: &Problem) -> PlanState {
        let n = problem.targets.len();
        PlanState {
            at: vec![At::Start; problem.vehicles.len()],
            ready: problem.vehicles.iter().map(|v| v.available_at).collect(),
            committed: vec![None; n],
            deadline: (0..n).map(|j| problem.window(j).1).collect(),
            must_visit: vec![false; n],
            sequences: vec![Vec::new(); problem.vehicles.len()],
        }
    }

    /// Whether target `j` is still to be assigned: servable and not committed.
    pub(crate) fn is_open(&self, problem: &Problem, j: usize) -> bool {
        self.committed[j].is_none() && problem.unservable[j].is_none()
    }

    /// The open targets, in input order.
    pub(crate) fn open_targets(&self, problem: &Problem) -> Vec<usize> {
        (0..problem.targets.len())
            .filter(|&j| self.is_open(problem, j))
            .collect()
    }

    /// Travel time of vehicle `v` from its current position to target `j`.
    pub(crate) fn travel(&self, problem: &Problem, v: usize, j: usize) -> f64 {
        match self.at[v] {
            At::Start => problem.start_travel(v, j),
            At::Target(i) => problem.target_travel(v, i, j),
        }
    }

    /// Open targets whose timing depends on another open target (an open predecessor or an
    /// open successor): the petals through them must keep every visiting order, because
    /// another vehicle's petal can change when they are visited.
    pub(crate) fn timing_sensitive(&self, problem: &Problem) -> Vec<bool> {
        (0..problem.targets.len())
            .map(|j| {
                self.is_open(problem, j)
                    && (problem.predecessors[j]
                        .iter()
                        .any(|&(k, _)| self.is_open(problem, k))
                        || problem.successors[j]
                            .iter()
                            .any(|&k| self.is_open(problem, k)))
            })
            .collect()
    }

    /// Commits the visits of one horizon: `(vehicle, target, arrival)`, at most one per
    /// vehicle. Then records the obligations: an open predecessor of a committed target
    /// must still be visited, by the committed arrival minus the gap.
    pub(crate) fn commit(&mut self, problem: &Problem, visits: &[(usize, usize, f64)]) {
        for &(v, j, t) in visits {
            self.committed[j] = Some((v, t));
            self.at[v] = At::Target(j);
            self.ready[v] = t;
            self.sequences[v].push((j, t));
            self.must_visit[j] = false;
        }
        for &(_, j, t) in visits {
            for &(k, gap) in &problem.predecessors[j] {
                if self.committed[k].is_none() {
                    self.must_visit[k] = true;
                    self.deadline[k] = self.deadline[k].min(t - gap);
                }
            }
        }
    }
}
