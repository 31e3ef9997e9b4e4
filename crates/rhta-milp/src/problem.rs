//! The task-assignment problem: vehicles, targets and the travel distances between them,
//! validated, with the targets no vehicle can ever serve screened out and explained.

use std::collections::{BTreeMap, HashMap};

use serde::{Deserialize, Serialize};
use uavplan_costmap::{CostMap, NodeKey};

use crate::RhtaError;

/// The vehicle kind of [`VehicleSpec::new`].
pub const DEFAULT_KIND: &str = "uav";

/// One vehicle of the team.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleSpec {
    /// Unique among the vehicles.
    pub id: u32,
    /// The cost-map node it starts from: usually `NodeKey::Vehicle(id)`; a vehicle that is
    /// replanned mid-mission may stand at a target it has just visited.
    pub start: NodeKey,
    /// Speed in distance units per second (`> 0`, finite).
    pub speed: f64,
    /// Its type, which a target may demand (see [`TargetSpec::kinds`]).
    pub kind: String,
    /// The time, in seconds, from which it can move (`>= 0`, finite).
    pub available_at: f64,
}

impl VehicleSpec {
    /// A vehicle of kind [`DEFAULT_KIND`] at its own cost-map node, available at time 0.
    pub fn new(id: u32, speed: f64) -> VehicleSpec {
        VehicleSpec {
            id,
            start: NodeKey::Vehicle(id),
            speed,
            kind: DEFAULT_KIND.to_owned(),
            available_at: 0.0,
        }
    }
}

/// A closed interval of mission time, in seconds: a vehicle that comes before `open`
/// loiters until `open`; one that cannot come by `close` may not visit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeWindow {
    /// The earliest visit time.
    pub open: f64,
    /// The latest visit time.
    pub close: f64,
}

/// A precedence: the target carrying it may be visited only if `target` is visited too,
/// and at least `gap` seconds later (by any vehicle).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AfterTarget {
    /// The id of the target visited first.
    pub target: u32,
    /// The minimum time between the two visits (`>= 0`, finite).
    pub gap: f64,
}

/// One target.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TargetSpec {
    /// Unique among the targets; its cost-map node is `NodeKey::Target(id)`.
    pub id: u32,
    /// What visiting it is worth at the planning moment (`>= 0`, finite); the score of a
    /// visit at time `t` is `value * discount^(t - t0)`, `t0` the problem's
    /// [`Problem::planning_time`].
    pub value: f64,
    /// The vehicle kinds that may visit it; any vehicle when empty.
    pub kinds: Vec<String>,
    /// When it may be visited; any time when `None`.
    pub window: Option<TimeWindow>,
    /// The targets that must be visited before it, each with a minimum gap.
    pub after: Vec<AfterTarget>,
}

impl TargetSpec {
    /// A target any vehicle may visit at any time.
    pub fn new(id: u32, value: f64) -> TargetSpec {
        TargetSpec {
            id,
            value,
            kinds: Vec::new(),
            window: None,
            after: Vec::new(),
        }
    }
}

/// Why a target is not in the plan. [`UnassignedReason::code`] is its machine name (the
/// `docs/rhta.md` code, also the serde tag), `Display` the same in words.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "reason", content = "target")]
pub enum UnassignedReason {
    /// The team has no vehicles at all.
    NoVehicles,
    /// No vehicle is of a kind the target allows.
    NoCapableVehicle,
    /// No vehicle of an allowed kind can reach it in the cost map.
    Unreachable,
    /// No vehicle of an allowed kind can arrive before its window closes (counting the
    /// "after" gaps in front of it).
    WindowImpossible,
    /// A target it must follow can never be visited (the id of that target).
    PredecessorUnservable(u32),
    /// It could have been served, but once the other targets were committed no vehicle
    /// could still make it in time. (A target the planner saw no score in, worth 0 or so
    /// far off that its discount underflows, is still visited when a vehicle can make it.)
    NotReached,
}

impl UnassignedReason {
    /// The machine name of the reason, as `docs/rhta.md` lists it: `no_vehicles`,
    /// `no_capable_vehicle`, `unreachable`, `window_impossible`, `predecessor_unservable`,
    /// `not_reached`.
    pub fn code(&self) -> &'static str {
        match self {
            UnassignedReason::NoVehicles => "no_vehicles",
            UnassignedReason::NoCapableVehicle => "no_capable_vehicle",
            UnassignedReason::Unreachable => "unreachable",
            UnassignedReason::WindowImpossible => "window_impossible",
            UnassignedReason::PredecessorUnservable(_) => "predecessor_unservable",
            UnassignedReason::NotReached => "not_reached",
        }
    }
}

impl std::fmt::Display for UnassignedReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UnassignedReason::NoVehicles => write!(f, "no vehicles"),
            UnassignedReason::NoCapableVehicle => write!(f, "no vehicle of an allowed kind"),
            UnassignedReason::Unreachable => write!(f, "no allowed vehicle can reach it"),
            UnassignedReason::WindowImpossible => {
                write!(f, "no allowed vehicle can arrive before its window closes")
            }
            UnassignedReason::PredecessorUnservable(id) => {
                write!(f, "it must follow target {id}, which cannot be visited")
            }
            UnassignedReason::NotReached => {
                write!(
                    f,
                    "no vehicle could still make it after the other commitments"
                )
            }
        }
    }
}

/// A validated task-assignment problem: the specs, the travel distances among them (from the
/// cost map), and which targets can be served at all.
///
/// Internally vehicles and targets are numbered by their position in the input lists.
#[derive(Clone, Debug)]
pub struct Problem {
    pub(crate) vehicles: Vec<VehicleSpec>,
    pub(crate) targets: Vec<TargetSpec>,
    /// `start_distance[v][j]`: from vehicle `v`'s start to target `j`; infinite when
    /// unreachable.
    pub(crate) start_distance: Vec<Vec<f64>>,
    /// `target_distance[i][j]`: from target `i` to target `j`; infinite when unreachable.
    pub(crate) target_distance: Vec<Vec<f64>>,
    /// `capable[v][j]`: vehicle `v` is of a kind target `j` allows.
    pub(crate) capable: Vec<Vec<bool>>,
    /// For each target, its predecessors (index, gap).
    pub(crate) predecessors: Vec<Vec<(usize, f64)>>,
    /// For each target, the targets that must follow it.
    pub(crate) successors: Vec<Vec<usize>>,
    /// Why a target can never be served; `None` for a servable one.
    pub(crate) unservable: Vec<Option<UnassignedReason>>,
    /// See [`Problem::planning_time`].
    pub(crate) planning_time: f64,
}

impl Problem {
    /// Builds the problem on a cost map: the distance from each vehicle's start node and
    /// each target to each target is the cost map's shortest-path length.
    ///
    /// Errors: a vehicle's start node or a target missing from the cost map, and everything
    /// [`Problem::new`] reports.
    pub fn from_cost_map(
        costs: &CostMap,
        vehicles: Vec<VehicleSpec>,
        targets: Vec<TargetSpec>,
    ) -> Result<Problem, RhtaError> {
        let known: std::collections::HashSet<NodeKey> = costs.terminals().into_iter().collect();
        for vehicle in &vehicles {
            if !known.contains(&vehicle.start) {
                return Err(RhtaError::NotInCostMap(vehicle.start));
            }
        }
        for target in &targets {
            if !known.contains(&NodeKey::Target(target.id)) {
                return Err(RhtaError::NotInCostMap(NodeKey::Target(target.id)));
            }
        }
        Problem::new(vehicles, targets, |from, to| costs.cost(from, to))
    }

    /// Builds the problem on any distance function: `distance(from, to)` is the travel
    /// length from a vehicle's start node or `NodeKey::Target(i)` to `NodeKey::Target(j)`
    /// (`i != j`): `Some` of a finite length `>= 0`, or `None` when there is no path, the
    /// one way to say "unreachable" (a target no allowed vehicle reaches is then
    /// [`UnassignedReason::Unreachable`]).
    ///
    /// Errors (each naming the entity): duplicate ids; a speed, availability time, value,
    /// window or gap that is negative, zero where it must be positive, or not finite; an
    /// "after" constraint naming an unknown target or the target itself; a cycle of
    /// "after" constraints; a distance that is `Some` of a NaN, negative or infinite value
    /// ([`RhtaError::InvalidDistance`], naming the pair and the value). A target that no
    /// vehicle can ever serve is not an error: see [`Problem::unservable`].
    pub fn new(
        vehicles: Vec<VehicleSpec>,
        targets: Vec<TargetSpec>,
        distance: impl Fn(NodeKey, NodeKey) -> Option<f64>,
    ) -> Result<Problem, RhtaError> {
        validate_vehicles(&vehicles)?;
        let index = validate_targets(&targets)?;
        let predecessors: Vec<Vec<(usize, f64)>> = targets
            .iter()
            .map(|t| t.after.iter().map(|a| (index[&a.target], a.gap)).collect())
            .collect();
        let mut successors = vec![Vec::new(); targets.len()];
        for (j, preds) in predecessors.iter().enumerate() {
            for &(k, _) in preds {
                successors[k].push(j);
            }
        }
        let order = topological_order(&targets, &predecessors)?;
        // `None` is "unreachable" (infinite); any other value must be a length.
        let length = |from: NodeKey, to: NodeKey| match distance(from, to) {
            None => Ok(f64::INFINITY),
            Some(d) if d.is_finite() && d >= 0.0 => Ok(d),
            Some(value) => Err(RhtaError::InvalidDistance { from, to, value }),
        };
        let start_distance = vehicles
            .iter()
            .map(|v| {
                targets
                    .iter()
                    .map(|t| length(v.start, NodeKey::Target(t.id)))
                    .collect::<Result<Vec<f64>, RhtaError>>()
            })
            .collect::<Result<Vec<Vec<f64>>, RhtaError>>()?;
        let target_distance = targets
            .iter()
            .map(|a| {
                targets
                    .iter()
                    .map(|b| {
                        if a.id == b.id {
                            Ok(0.0)
                        } else {
                            length(NodeKey::Target(a.id), NodeKey::Target(b.id))
                        }
                    })
                    .collect::<Result<Vec<f64>, RhtaError>>()
            })
            .collect::<Result<Vec<Vec<f64>>, RhtaError>>()?;
        let capable = vehicles
            .iter()
            .map(|v| {
                targets
                    .iter()
                    .map(|t| t.kinds.is_empty() || t.kinds.contains(&v.kind))
                    .collect()
            })
            .collect();
        // The planning moment: no vehicle moves before it (see `planning_time`).
        let planning_time = vehicles
            .iter()
            .map(|v| v.available_at)
            .reduce(f64::min)
            .unwrap_or(0.0);
        let mut problem = Problem {
            planning_time,
            vehicles,
            targets,
            start_distance,
            target_distance,
            capable,
            predecessors,
            successors,
            unservable: Vec::new(),
        };
        problem.unservable = problem.screen(&order);
        Ok(problem)
    }

    /// The vehicles, in input order.
    pub fn vehicles(&self) -> &[VehicleSpec] {
        &self.vehicles
    }

    /// The targets, in input order.
    pub fn targets(&self) -> &[TargetSpec] {
        &self.targets
    }

    /// The planning moment, in mission seconds: the earliest availability of a vehicle (0
    /// without vehicles). Scores are measured from it: a visit at time `t` scores
    /// `value * discount^(t - planning_time)`, so a visit at the planning moment scores its
    /// full value. A mission replan makes each vehicle available at the replan's time, or
    /// later if it has not launched yet, so this is the replan's time (at a scenario's
    /// start 0) unless every vehicle launches later: then the first launch.
    ///
    /// Any other origin would multiply every score of a solve by one constant and leave
    /// every choice the same; this one keeps the factors in `(0, 1]` and clear of underflow
    /// however late in a mission the plan is made (`0.995^150000` is 0 in `f64`).
    pub fn planning_time(&self) -> f64 {
        self.planning_time
    }

    /// The discount factor of a visit at `time`: `discount^(time - planning_time)`.
    pub(crate) fn discount_factor(&self, time: f64, discount: f64) -> f64 {
        discount.powf(time - self.planning_time)
    }

    /// The score of a visit to target `j` (index) at `time`: its value times
    /// its discount factor (ref. \[15\]'s `value * lambda^t`, `t` from the planning
    /// moment).
    pub(crate) fn visit_score(&self, j: usize, time: f64, discount: f64) -> f64 {
        self.targets[j].value * self.discount_factor(time, discount)
    }

    /// The targets no vehicle can ever serve, by id, with the reason.
    pub fn unservable(&self) -> Vec<(u32, UnassignedReason)> {
        self.targets
            .iter()
            .zip(&self.unservable)
            .filter_map(|(t, r)| r.map(|r| (t.id, r)))
            .collect()
    }

    /// The travel time, in seconds, of vehicle `vehicle` (an index into
    /// [`Problem::vehicles`]) from target `from` (an index into [`Problem::targets`]; `None`
    /// for the vehicle's start) to target `to`; infinite when the cost map has no path.
    ///
    /// # Panics
    ///
    /// When an index is not below the number of vehicles or targets (these are indices in
    /// the lists the problem was made from, not ids).
    pub fn travel_time(&self, vehicle: usize, from: Option<usize>, to: usize) -> f64 {
        match from {
            None => self.start_travel(vehicle, to),
            Some(i) => self.target_travel(vehicle, i, to),
        }
    }

    /// Whether vehicle `vehicle` (index) is of a kind target `target` (index) allows.
    ///
    /// # Panics
    ///
    /// When an index is not below the number of vehicles or targets (indices, not ids).
    pub fn may_visit(&self, vehicle: usize, target: usize) -> bool {
        self.capable[vehicle][target]
    }

    /// The travel time of vehicle `v` (index) from its start to target `j` (index).
    pub(crate) fn start_travel(&self, v: usize, j: usize) -> f64 {
        self.start_distance[v][j] / self.vehicles[v].speed
    }

    /// The travel time of vehicle `v` from target `i` to target `j` (indices).
    pub(crate) fn target_travel(&self, v: usize, i: usize, j: usize) -> f64 {
        self.target_distance[i][j] / self.vehicles[v].speed
    }

    /// The index of the target with this id.
    pub(crate) fn target_index(&self, id: u32) -> Option<usize> {
        self.targets.iter().position(|t| t.id == id)
    }

    /// The index of the vehicle with this id.
    pub(crate) fn vehicle_index(&self, id: u32) -> Option<usize> {
        self.vehicles.iter().position(|v| v.id == id)
    }

    /// The window of target `j` as `(open, close)`, `(-inf, +inf)` without one.
    pub(crate) fn window(&self, j: usize) -> (f64, f64) {
        self.targets[j]
            .window
            .map_or((f64::NEG_INFINITY, f64::INFINITY), |w| (w.open, w.close))
    }

    /// Decides which targets can never be served, in topological order of the "after"
    /// constraints: an empty team, kind, reachability, then the earliest possible arrival (direct from the
    /// best start, never earlier than the window opens or a predecessor's earliest arrival
    /// plus the gap) against the window's close.
    fn screen(&self, order: &[usize]) -> Vec<Option<UnassignedReason>> {
        let n = self.targets.len();
        let mut reason = vec![None; n];
        let mut earliest = vec![f64::INFINITY; n];
        for &j in order {
            if self.vehicles.is_empty() {
                reason[j] = Some(UnassignedReason::NoVehicles);
                continue;
            }
            let (open, close) = self.window(j);
            let capable: Vec<usize> = (0..self.vehicles.len())
                .filter(|&v| self.capable[v][j])
                .collect();
            if capable.is_empty() {
                reason[j] = Some(UnassignedReason::NoCapableVehicle);
                continue;
            }
            let direct = capable
                .iter()
                .map(|&v| self.vehicles[v].available_at + self.start_travel(v, j))
                .fold(f64::INFINITY, f64::min);
            if !direct.is_finite() {
                reason[j] = Some(UnassignedReason::Unreachable);
                continue;
            }
            let mut at = direct.max(open);
            for &(k, gap) in &self.predecessors[j] {
                if reason[k].is_some() {
                    reason[j] = Some(UnassignedReason::PredecessorUnservable(self.targets[k].id));
                    break;
                }
                at = at.max(earliest[k] + gap);
            }
            if reason[j].is_some() {
                continue;
            }
            if at > close + crate::TIME_TOLERANCE {
                reason[j] = Some(UnassignedReason::WindowImpossible);
                continue;
            }
            earliest[j] = at;
        }
        reason
    }
}

fn validate_vehicles(vehicles: &[VehicleSpec]) -> Result<(), RhtaError> {
    let mut seen = std::collections::HashSet::new();
    for v in vehicles {
        if !seen.insert(v.id) {
            return Err(RhtaError::DuplicateVehicle(v.id));
        }
        if !(v.speed.is_finite() && v.speed > 0.0) {
            return Err(RhtaError::InvalidVehicle {
                id: v.id,
                field: "speed",
                value: v.speed,
                requirement: "finite and > 0",
            });
        }
        if !(v.available_at.is_finite() && v.available_at >= 0.0) {
            return Err(RhtaError::InvalidVehicle {
                id: v.id,
                field: "available_at",
                value: v.available_at,
                requirement: "finite and >= 0",
            });
        }
    }
    Ok(())
}

/// The largest value a target may have: far above any mission's (the thesis's are 100), and
/// small enough that the values of any number of targets a MILP can hold sum to a finite
/// score.
pub const MAX_VALUE: f64 = 1e12;

fn validate_targets(targets: &[TargetSpec]) -> Result<HashMap<u32, usize>, RhtaError> {
    let mut index = HashMap::new();
    for (j, t) in targets.iter().enumerate() {
        if index.insert(t.id, j).is_some() {
            return Err(RhtaError::DuplicateTarget(t.id));
        }
    }
    for t in targets {
        let invalid = |field, value, requirement| RhtaError::InvalidTarget {
            id: t.id,
            field,
            value,
            requirement,
        };
        // Bounded so that the score, a sum of values, stays finite (and the MILP's numbers
        // sane): a returned schedule must pass `verify`.
        if !(t.value.is_finite() && (0.0..=MAX_VALUE).contains(&t.value)) {
            return Err(invalid(
                "value",
                t.value,
                "finite, >= 0 and <= MAX_VALUE (1e12)",
            ));
        }
        if let Some(w) = t.window {
            // Times start at 0 (availability times are >= 0): a window before it is a slip.
            if !(w.open.is_finite() && w.open >= 0.0) {
                return Err(invalid("window.open", w.open, "finite and >= 0"));
            }
            if !(w.close.is_finite() && w.close >= 0.0) {
                return Err(invalid("window.close", w.close, "finite and >= 0"));
            }
            if w.close < w.open {
                return Err(RhtaError::EmptyWindow {
                    id: t.id,
                    open: w.open,
                    close: w.close,
                });
            }
        }
        for a in &t.after {
            if a.target == t.id {
                return Err(RhtaError::AfterItself(t.id));
            }
            if !index.contains_key(&a.target) {
                return Err(RhtaError::UnknownAfterTarget {
                    target: t.id,
                    after: a.target,
                });
            }
            if !(a.gap.is_finite() && a.gap >= 0.0) {
                return Err(invalid("after.gap", a.gap, "finite and >= 0"));
            }
        }
    }
    Ok(index)
}

/// The targets in an order where every predecessor comes first; a cycle is an error that
/// lists the targets on it.
fn topological_order(
    targets: &[TargetSpec],
    predecessors: &[Vec<(usize, f64)>],
) -> Result<Vec<usize>, RhtaError> {
    // Depth-first search with colours: 0 new, 1 on the stack, 2 done.
    let n = targets.len();
    let mut colour = vec![0u8; n];
    let mut order = Vec::with_capacity(n);
    let mut parent: BTreeMap<usize, usize> = BTreeMap::new();
    for root in 0..n {
        if colour[root] != 0 {
            continue;
        }
        let mut stack = vec![(root, 0usize)];
        colour[root] = 1;
        while let Some(&mut (node, ref mut next)) = stack.last_mut() {
            if let Some(&(pred, _)) = predecessors[node].get(*next) {
                *next += 1;
                match colour[pred] {
                    0 => {
                        colour[pred] = 1;
                        parent.insert(pred, node);
                        stack.push((pred, 0));
                    }
                    1 => {
                        // `pred` is on the stack: the cycle runs from `pred` down to `node`.
                        let mut cycle = vec![targets[node].id];
                        let mut at = node;
                        while at != pred {
                            at = parent[&at];
                            cycle.push(targets[at].id);
                        }
                        cycle.reverse();
                        return Err(RhtaError::CyclicAfter(cycle));
                    }
                    _ => {}
                }
            } else {
                colour[node] = 2;
                order.push(node);
                stack.pop();
            }
        }
    }
    Ok(order)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line_problem(targets: Vec<TargetSpec>) -> Result<Problem, RhtaError> {
        // Targets on a line at x = id; the vehicle at x = 0.
        Problem::new(vec![VehicleSpec::new(1, 1.0)], targets, |from, to| {
            let x = |k: NodeKey| match k {
                NodeKey::Target(id) => f64::from(id),
                _ => 0.0,
            };
            Some((x(from) - x(to)).abs())
        })
    }

    fn after(target: u32, gap: f64) -> AfterTarget {
        AfterTarget { target, gap }
    }

    #[test]
    fn a_cycle_of_after_constraints_is_an_error_that_lists_it() {
        let mut a = TargetSpec::new(1, 1.0);
        let mut b = TargetSpec::new(2, 1.0);
        let mut c = TargetSpec::new(3, 1.0);
        a.after.push(after(3, 0.0));
        b.after.push(after(1, 0.0));
        c.after.push(after(2, 0.0));
        let error = line_problem(vec![a, b, c]).unwrap_err();
        let RhtaError::CyclicAfter(mut cycle) = error.clone() else {
            panic!("{error:?}");
        };
        cycle.sort();
        assert_eq!(cycle, vec![1, 2, 3]);
        assert!(error.to_string().contains("cycle"), "{error}");
    }

    #[test]
    fn bad_numbers_and_unknown_ids_name_the_entity() {
        let mut t = TargetSpec::new(4, -1.0);
        let e = line_problem(vec![t.clone()]).unwrap_err();
        assert!(e.to_string().starts_with("target 4: value"), "{e}");
        // Values whose sum overflows would give an infinite score that `verify` refuses.
        t.value = 1e308;
        let e = line_problem(vec![t.clone()]).unwrap_err();
        assert!(e.to_string().contains("<= MAX_VALUE (1e12)"), "{e}");
        t.value = MAX_VALUE;
        assert!(line_problem(vec![t.clone()]).is_ok());
        t.value = 1.0;
        // Times start at 0.
        for (open, close, field) in [(-10.0, -5.0, "window.open"), (0.0, -5.0, "window.close")] {
            t.window = Some(TimeWindow { open, close });
            let e = line_problem(vec![t.clone()]).unwrap_err();
            assert!(
                e.to_string().starts_with(&format!("target 4: {field}")),
                "{e}"
            );
        }
        t.window = None;
        t.after.push(after(9, 1.0));
        assert_eq!(
            line_problem(vec![t.clone()]).unwrap_err(),
            RhtaError::UnknownAfterTarget {
                target: 4,
                after: 9
            }
        );
        t.after = vec![after(4, 0.0)];
        assert_eq!(
            line_problem(vec![t.clone()]).unwrap_err(),
            RhtaError::AfterItself(4)
        );
        t.after.clear();
        t.window = Some(TimeWindow {
            open: 5.0,
            close: 2.0,
        });
        assert!(matches!(
            line_problem(vec![t]).unwrap_err(),
            RhtaError::EmptyWindow { id: 4, .. }
        ));
        let slow = Problem::new(vec![VehicleSpec::new(2, 0.0)], vec![], |_, _| None);
        assert!(
            slow.unwrap_err()
                .to_string()
                .starts_with("vehicle 2: speed")
        );
        let twice = Problem::new(
            vec![VehicleSpec::new(2, 1.0), VehicleSpec::new(2, 1.0)],
            vec![],
            |_, _| None,
        );
        assert_eq!(twice.unwrap_err(), RhtaError::DuplicateVehicle(2));
        let twice = line_problem(vec![TargetSpec::new(1, 1.0), TargetSpec::new(1, 2.0)]);
        assert_eq!(twice.unwrap_err(), RhtaError::DuplicateTarget(1));
    }

    #[test]
    fn targets_no_vehicle_can_serve_are_screened_with_the_reason() {
        let mut wrong_kind = TargetSpec::new(1, 1.0);
        wrong_kind.kinds = vec!["rover".into()];
        let mut too_late = TargetSpec::new(5, 1.0);
        too_late.window = Some(TimeWindow {
            open: 0.0,
            close: 4.0,
        });
        let mut follower = TargetSpec::new(2, 1.0);
        follower.after.push(after(1, 0.0));
        // Reachable at t = 3, but only 10 s after target 3 (reached at t = 3 at best).
        let mut gapped = TargetSpec::new(6, 1.0);
        gapped.after.push(after(3, 10.0));
        gapped.window = Some(TimeWindow {
            open: 0.0,
            close: 12.0,
        });
        let problem = line_problem(vec![
            wrong_kind,
            follower,
            TargetSpec::new(3, 1.0),
            too_late,
            gapped,
        ])
        .unwrap();
        assert_eq!(
            problem.unservable(),
            vec![
                (1, UnassignedReason::NoCapableVehicle),
                (2, UnassignedReason::PredecessorUnservable(1)),
                (5, UnassignedReason::WindowImpossible),
                (6, UnassignedReason::WindowImpossible),
            ]
        );
        let unreachable = Problem::new(
            vec![VehicleSpec::new(1, 1.0)],
            vec![TargetSpec::new(1, 1.0)],
            |_, _| None,
        )
        .unwrap();
        assert_eq!(
            unreachable.unservable(),
            vec![(1, UnassignedReason::Unreachable)]
        );
    }

    #[test]
    fn a_distance_that_is_not_a_length_is_an_error_naming_the_pair() {
        // They were taken for "unreachable": `Ok`, and every target "no allowed vehicle
        // can reach it".
        for bad in [f64::NAN, -5.0, f64::INFINITY] {
            let result = Problem::new(
                vec![VehicleSpec::new(1, 1.0)],
                vec![TargetSpec::new(1, 1.0), TargetSpec::new(2, 1.0)],
                |from, to| match (from, to) {
                    (NodeKey::Target(1), NodeKey::Target(2)) => Some(bad),
                    _ => Some(3.0),
                },
            );
            let error = result.unwrap_err();
            let RhtaError::InvalidDistance { from, to, value } = error else {
                panic!("{bad}: {error:?}");
            };
            assert_eq!((from, to), (NodeKey::Target(1), NodeKey::Target(2)));
            assert!(value.total_cmp(&bad).is_eq(), "{value} for {bad}");
            let text = error.to_string();
            assert!(
                text.starts_with(&format!("the distance from target 1 to target 2 is {bad}")),
                "{text}"
            );
        }
        // From a vehicle's start too.
        let error = Problem::new(
            vec![VehicleSpec::new(7, 1.0)],
            vec![TargetSpec::new(1, 1.0)],
            |_, _| Some(-1.0),
        )
        .unwrap_err();
        assert!(matches!(
            error,
            RhtaError::InvalidDistance {
                from: NodeKey::Vehicle(7),
                to: NodeKey::Target(1),
                ..
            }
        ));
    }

    #[test]
    fn without_vehicles_every_target_is_screened_as_such() {
        // Not "no vehicle of an allowed kind": the target allows any kind.
        let mut follower = TargetSpec::new(2, 1.0);
        follower.after.push(after(1, 0.0));
        let problem = Problem::new(
            Vec::new(),
            vec![TargetSpec::new(1, 1.0), follower],
            |_, _| Some(1.0),
        )
        .unwrap();
        assert_eq!(
            problem.unservable(),
            vec![
                (1, UnassignedReason::NoVehicles),
                (2, UnassignedReason::NoVehicles)
            ]
        );
        assert_eq!(problem.planning_time(), 0.0);
    }

    #[test]
    fn the_planning_moment_is_the_first_availability() {
        let mut late = VehicleSpec::new(1, 1.0);
        late.available_at = 300.0;
        let mut later = VehicleSpec::new(2, 1.0);
        later.available_at = 450.0;
        let problem = Problem::new(vec![later, late], Vec::new(), |_, _| None).unwrap();
        assert_eq!(problem.planning_time(), 300.0);
    }

    #[test]
    fn every_reason_has_its_documented_code() {
        let cases = [
            (UnassignedReason::NoVehicles, "no_vehicles"),
            (UnassignedReason::NoCapableVehicle, "no_capable_vehicle"),
            (UnassignedReason::Unreachable, "unreachable"),
            (UnassignedReason::WindowImpossible, "window_impossible"),
            (
                UnassignedReason::PredecessorUnservable(17),
                "predecessor_unservable",
            ),
            (UnassignedReason::NotReached, "not_reached"),
        ];
        for (reason, code) in cases {
            assert_eq!(reason.code(), code);
        }
    }
}
