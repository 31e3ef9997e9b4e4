//! Path MILPs on HiGHS: the options and status every MILP planner shares, the arc-flow model
//! they are built on, and the run itself (good_lp builds the model; the `highs` binding runs
//! it so the status and the MIP gap can be read).

use std::time::Duration;

use good_lp::{
    Constraint, Expression, ProblemVariables, SolverModel, Variable, solvers::highs::highs,
    variable,
};
use highs::{HighsModelStatus, HighsSolutionStatus};
use serde::Serialize;

use crate::{Path, PlanError, UncertainGraph};

/// Limits of a MILP planner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MilpOptions {
    /// Wall-clock limit of the HiGHS run; None for no limit. Default: 60 s.
    pub time_limit: Option<Duration>,
    /// Relative MIP gap at which HiGHS may call a solution optimal (`mip_rel_gap`).
    /// Default: 1e-6 (HiGHS's own default, 1e-4, is loose enough to return a slightly
    /// worse path than enumeration on small graphs).
    pub relative_gap: f64,
}

impl Default for MilpOptions {
    fn default() -> Self {
        MilpOptions {
            time_limit: Some(Duration::from_secs(60)),
            relative_gap: 1e-6,
        }
    }
}

/// How a MILP planner ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MilpStatus {
    /// HiGHS proved the path optimal (within [`MilpOptions::relative_gap`]).
    Optimal,
    /// HiGHS stopped at the time limit (or another HiGHS limit) before proving optimality.
    /// The result holds the best path found, if any, and the gap.
    TimeLimit,
    /// The goal cannot be reached from the origin (decided before any MILP is built).
    NoPath,
}

impl std::fmt::Display for MilpStatus {
    /// In words: `optimal`, `time limit`, `no path`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            MilpStatus::Optimal => "optimal",
            MilpStatus::TimeLimit => "time limit",
            MilpStatus::NoPath => "no path",
        })
    }
}

/// The answer of a MILP planner.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MilpRoute {
    /// How the run ended.
    pub status: MilpStatus,
    /// The best path found; None for [`MilpStatus::NoPath`] and for a time limit reached
    /// before any path was found.
    pub path: Option<Path>,
    /// The planner's criterion evaluated exactly on `path` (not the solver's rounded
    /// objective): the maximum regret for RDSP, the worst-case cost for Bertsimas-Sim.
    pub objective: Option<f64>,
    /// The relative MIP gap HiGHS reports for the path; None without a path or when HiGHS
    /// reports none.
    pub gap: Option<f64>,
}

impl MilpRoute {
    /// The route of an unreachable goal.
    pub(crate) fn no_path() -> MilpRoute {
        MilpRoute {
            status: MilpStatus::NoPath,
            path: None,
            objective: None,
            gap: None,
        }
    }

    /// The route when no MILP is needed: [`MilpRoute::no_path`] when `origin` does not reach
    /// `goal`, the empty path (optimal, objective and gap 0) when they are the same node;
    /// None when a model must be solved.
    pub(crate) fn without_model(
        graph: &UncertainGraph,
        origin: usize,
        goal: usize,
    ) -> Option<MilpRoute> {
        if !graph.connects(origin, goal) {
            return Some(MilpRoute::no_path());
        }
        (origin == goal).then(|| MilpRoute {
            status: MilpStatus::Optimal,
            path: Some(Path::from_parts(vec![origin], vec![])),
            objective: Some(0.0),
            gap: Some(0.0),
        })
    }
}

/// One direction of travel of an arc in a MILP.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ModelArc {
    pub(crate) from: usize,
    pub(crate) to: usize,
    /// Index of the arc in the graph.
    pub(crate) arc: usize,
    /// For an undirected arc, the index (in the model's list) of the other direction.
    pub(crate) reverse: Option<usize>,
}

/// The arcs a path MILP needs: both directions of every arc between useful nodes (those
/// reachable from the origin that reach the goal, the only nodes an origin-goal path or a
/// scenario's shortest path can visit).
fn model_arcs(graph: &UncertainGraph, origin: usize, goal: usize) -> Vec<ModelArc> {
    let useful = graph.useful_nodes(origin, goal);
    let mut arcs = Vec::new();
    for (index, arc) in graph.arcs().iter().enumerate() {
        if !(useful[arc.from()] && useful[arc.to()]) {
            continue;
        }
        let forward = arcs.len();
        arcs.push(ModelArc {
            from: arc.from(),
            to: arc.to(),
            arc: index,
            reverse: None,
        });
        if !graph.is_directed() {
            arcs[forward].reverse = Some(forward + 1);
            arcs.push(ModelArc {
                from: arc.to(),
                to: arc.from(),
                arc: index,
                reverse: Some(forward),
            });
        }
    }
    arcs
}

/// Flow conservation: one unit leaves `origin` and reaches `goal` along `flow`.
fn flow_constraints(
    graph: &UncertainGraph,
    arcs: &[ModelArc],
    flow: &[Variable],
    origin: usize,
    goal: usize,
) -> Vec<Constraint> {
    let mut balance: Vec<Expression> = vec![Expression::from(0.0); graph.node_count()];
    let mut touched = vec![false; graph.node_count()];
    for (k, arc) in arcs.iter().enumerate() {
        balance[arc.from] += flow[k];
        balance[arc.to] -= flow[k];
        touched[arc.from] = true;
        touched[arc.to] = true;
    }
    balance
        .into_iter()
        .enumerate()
        .filter(|&(node, _)| touched[node])
        .map(|(node, expression)| {
            let supply = if node == origin {
                1.0
            } else if node == goal {
                -1.0
            } else {
                0.0
            };
            expression.eq(supply)
        })
        .collect()
}

/// A simple origin-goal path inside the arcs whose flow is (rounded) 1.
fn path_in_support(
    graph: &UncertainGraph,
    arcs: &[ModelArc],
    values: &[f64],
    flow: &[usize],
    origin: usize,
    goal: usize,
) -> Option<Path> {
    // Breadth-first search over the support, so a cycle the solver left beside the path
    // (possible when it costs nothing) is never followed.
    let mut via: Vec<Option<usize>> = vec![None; graph.node_count()];
    let mut seen = vec![false; graph.node_count()];
    seen[origin] = true;
    let mut queue = std::collections::VecDeque::from([origin]);
    while let Some(node) = queue.pop_front() {
        if node == goal {
            break;
        }
        for (k, arc) in arcs.iter().enumerate() {
            if arc.from == node && values[flow[k]] > 0.5 && !seen[arc.to] {
                seen[arc.to] = true;
                via[arc.to] = Some(k);
                queue.push_back(arc.to);
            }
        }
    }
    if !seen[goal] {
        return None;
    }
    let mut nodes = vec![goal];
    let mut path_arcs = Vec::new();
    let mut at = goal;
    while at != origin {
        let k = via[at]?;
        path_arcs.push(arcs[k].arc);
        at = arcs[k].from;
        nodes.push(at);
    }
    nodes.reverse();
    path_arcs.reverse();
    Some(Path::from_parts(nodes, path_arcs))
}

/// An origin-goal path MILP being built: the [`model_arcs`] and one binary flow variable per
/// model arc, to which a planner adds its own variables, objective terms and rows before
/// [`PathMilp::solve`] adds flow conservation and runs HiGHS.
pub(crate) struct PathMilp<'g> {
    /// The graph the paths run in.
    graph: &'g UncertainGraph,
    /// The directions of travel the model has.
    pub(crate) arcs: Vec<ModelArc>,
    /// `flow[k]`: whether the path takes model arc `k`.
    pub(crate) flow: Vec<Variable>,
    /// The column of each `flow` variable.
    flow_columns: Vec<usize>,
    /// The model, the flow variables already in it.
    pub(crate) model: MilpModel,
    origin: usize,
    goal: usize,
}

impl<'g> PathMilp<'g> {
    /// The flow model of the `origin`-`goal` paths of `graph`.
    pub(crate) fn new(graph: &'g UncertainGraph, origin: usize, goal: usize) -> PathMilp<'g> {
        let arcs = model_arcs(graph, origin, goal);
        let mut model = MilpModel::new();
        let (flow, flow_columns) = arcs.iter().map(|_| model.binary()).unzip();
        PathMilp {
            graph,
            arcs,
            flow,
            flow_columns,
            model,
            origin,
            goal,
        }
    }

    /// The unit a planner writes the model's costs in: the power of two nearest the largest
    /// upper cost of the model's arcs (1 when they are all 0). The planners' criteria are
    /// proportional to the costs, so the model in this unit has the same optimal paths, and
    /// HiGHS's absolute tolerances (1e-7 on a row, 1e-6 on integrality) mean the same at
    /// every cost scale: unscaled, the RDSP model of a 16-step chain with costs of 1e6 ran
    /// into its time limit where costs of 1 solved in milliseconds. A power of two divides
    /// every cost exactly. The route's objective is the criterion of the path in the graph's
    /// own costs, so the unit never shows.
    pub(crate) fn cost_scale(&self) -> f64 {
        let largest = self
            .arcs
            .iter()
            .map(|arc| self.graph.arc(arc.arc).upper())
            .fold(0.0, f64::max);
        if largest > 0.0 {
            // Clamped so that the unit is a normal number, even for subnormal costs.
            2f64.powi(largest.log2().round().clamp(-1000.0, 1000.0) as i32)
        } else {
            1.0
        }
    }

    /// Whether the path uses the arc of model arc `k` either way: `flow[k]`, plus the flow of
    /// the other direction for an undirected arc. At the first of the two directions this
    /// also adds the row `flow[k] + flow[reverse] <= 1`, since a path travels an edge at most
    /// once.
    pub(crate) fn used_either_way(&mut self, k: usize) -> Expression {
        let mut used = Expression::from(self.flow[k]);
        if let Some(r) = self.arcs[k].reverse {
            used += self.flow[r];
            if r > k {
                self.model
                    .constraints
                    .push((self.flow[k] + self.flow[r]).leq(1.0));
            }
        }
        used
    }

    /// Adds flow conservation, solves on HiGHS with the limits of `options` (`name` names the
    /// model in errors) and reads the path off the flow. The route's objective is
    /// `criterion` of that path, its gap HiGHS's.
    pub(crate) fn solve(
        mut self,
        name: &'static str,
        options: &MilpOptions,
        criterion: impl Fn(&Path) -> f64,
    ) -> Result<MilpRoute, PlanError> {
        let (graph, origin, goal) = (self.graph, self.origin, self.goal);
        self.model.constraints.extend(flow_constraints(
            graph, &self.arcs, &self.flow, origin, goal,
        ));
        let run = solve(name, self.model, options)?;
        let path = match &run.values {
            Some(values) => Some(
                path_in_support(graph, &self.arcs, values, &self.flow_columns, origin, goal)
                    .ok_or_else(|| PlanError::Solver {
                        model: name,
                        message: "the solution's arcs do not join origin and goal".into(),
                    })?,
            ),
            None => None,
        };
        Ok(MilpRoute {
            status: run.status,
            objective: path.as_ref().map(criterion),
            gap: path.as_ref().and(run.gap),
            path,
        })
    }
}

/// A model ready for HiGHS: variables in creation order, objective to minimise, rows.
pub(crate) struct MilpModel {
    pub(crate) variables: ProblemVariables,
    pub(crate) count: usize,
    pub(crate) objective: Expression,
    pub(crate) constraints: Vec<Constraint>,
}

impl MilpModel {
    pub(crate) fn new() -> MilpModel {
        MilpModel {
            variables: ProblemVariables::new(),
            count: 0,
            objective: Expression::from(0.0),
            constraints: Vec::new(),
        }
    }

    /// Adds a binary variable; returns it and its column.
    pub(crate) fn binary(&mut self) -> (Variable, usize) {
        self.add(variable().binary())
    }

    /// Adds a continuous variable in `[min, max]`; returns it and its column.
    pub(crate) fn continuous(&mut self, min: f64, max: f64) -> (Variable, usize) {
        self.add(variable().min(min).max(max))
    }

    fn add(&mut self, definition: good_lp::VariableDefinition) -> (Variable, usize) {
        let v = self.variables.add(definition);
        self.count += 1;
        (v, self.count - 1)
    }
}

/// How a HiGHS run ended, with the column values when it has a solution.
pub(crate) struct MilpRun {
    pub(crate) status: MilpStatus,
    pub(crate) values: Option<Vec<f64>>,
    pub(crate) gap: Option<f64>,
}

/// Solves `model` on HiGHS with the limits of `options`.
///
/// good_lp gives HiGHS one column per variable in creation order, so column `k` is the `k`-th
/// variable added through [`MilpModel`] (checked against the column count).
pub(crate) fn solve(
    name: &'static str,
    model: MilpModel,
    options: &MilpOptions,
) -> Result<MilpRun, PlanError> {
    let solver_error = |message: String| PlanError::Solver {
        model: name,
        message,
    };
    if !(options.relative_gap.is_finite() && options.relative_gap >= 0.0) {
        return Err(PlanError::InvalidParameter {
            name: "relative_gap",
            value: options.relative_gap,
            requirement: "finite and >= 0",
        });
    }
    let mut problem = model.variables.minimise(model.objective).using(highs);
    for constraint in model.constraints {
        problem.add_constraint(constraint);
    }
    let mut highs_model = problem
        .try_into_inner()
        .map_err(|e| solver_error(e.to_string()))?;
    if let Some(limit) = options.time_limit {
        highs_model
            .try_set_option("time_limit", limit.as_secs_f64())
            .map_err(|e| solver_error(format!("time_limit: {e:?}")))?;
    }
    highs_model
        .try_set_option("mip_rel_gap", options.relative_gap)
        .map_err(|e| solver_error(format!("mip_rel_gap: {e:?}")))?;
    // HiGHS's feasibility jump (a search for a first incumbent before the branch and bound)
    // does not pay for itself on these path models. `cargo bench -p uavplan-robust-path
    // --bench robust -- robust-rdsp/rdsp`, with it and without: 28.4 and 20.5 ms at 50
    // nodes, 242 and 242 ms at 110, 562 and 471 ms at 200.
    highs_model
        .try_set_option("mip_heuristic_run_feasibility_jump", false)
        .map_err(|e| solver_error(format!("mip_heuristic_run_feasibility_jump: {e:?}")))?;
    let solved = highs_model
        .try_solve()
        .map_err(|e| solver_error(format!("{e:?}")))?;
    let status = match solved.status() {
        HighsModelStatus::Optimal
        | HighsModelStatus::ObjectiveBound
        | HighsModelStatus::ObjectiveTarget => MilpStatus::Optimal,
        HighsModelStatus::ReachedTimeLimit
        | HighsModelStatus::ReachedIterationLimit
        | HighsModelStatus::ReachedSolutionLimit
        | HighsModelStatus::ReachedInterrupt
        | HighsModelStatus::ReachedMemoryLimit => MilpStatus::TimeLimit,
        // The planners only build a model when the origin reaches the goal, so the model
        // always has a path: anything else is a solver failure.
        other => return Err(solver_error(format!("model status {other:?}"))),
    };
    let has_solution = solved.primal_solution_status() == HighsSolutionStatus::Feasible;
    if !has_solution {
        if status == MilpStatus::Optimal {
            return Err(solver_error("optimal status without a solution".into()));
        }
        return Ok(MilpRun {
            status,
            values: None,
            gap: None,
        });
    }
    let values = solved.get_solution().columns().to_vec();
    if values.len() != model.count {
        return Err(solver_error(format!(
            "{} columns for {} variables",
            values.len(),
            model.count
        )));
    }
    let gap = solved.mip_gap();
    Ok(MilpRun {
        status,
        values: Some(values),
        gap: gap.is_finite().then(|| gap.max(0.0)),
    })
}
