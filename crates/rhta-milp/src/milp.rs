//! One horizon's MILP on HiGHS: choose at most one petal per vehicle and each target at
//! most once, with precedence rows for "after" constraints and timing cuts for the waits
//! between vehicles, to maximise score plus cost-to-go.
//!
//! ```text
//! max  sum_p (s_p + g_p) x_p  -  sum_q L_q
//! s.t. sum_{p of v} x_p <= 1                      every vehicle v (no petal = empty petal)
//!      sum_{p ∋ j} x_p <= 1   (= 1 if j must be visited)          every open target j
//!      sum_{p ∋ b} x_p <= sum_{p ∋ a} x_p          every "b after a", a and b open
//!      L_q >= loss_c (x_q + sum_{p in P_c} x_p - |P_c|)            every loss cut c of q
//!      sum_{p in P_c} x_p <= |P_c| - 1                       every conflict cut c
//!      x binary, L >= 0
//! ```
//!
//! `s_p` scores petal `p` at its own arrival times. When it waits for a target on another
//! petal its true score is lower, and the difference is not linear in any time variable
//! (it is `value * discount^(t - t0)`, `t0` the planning moment). So the waits are handled lazily and exactly: each round's
//! choice is evaluated by [`crate::schedule::earliest_schedule`]; a choice that deadlocks or
//! misses a window gets a conflict cut on the petals that cause it, and a petal that loses
//! score `loss` to waiting for petals `P` gets a loss cut (it loses at least that much
//! whenever those petals are chosen with it, because adding petals only adds constraints).
//! The model's value is then an upper bound of the true value of every choice, exact on the
//! ones evaluated; the rounds stop when the model's optimum is a choice already evaluated
//! (or no better than the best one found), which is therefore optimal. Loss cuts that need
//! no evaluation ([`prior_loss_cuts`]) are there from the first round, and the arrival-time
//! rows ([`TimingColumns`]) join once a choice has conflicted.

use std::collections::BTreeSet;
use std::time::Instant;

use good_lp::{
    Expression, ProblemVariables, SolverModel, Variable, solvers::highs::highs, variable,
};
use highs::{HighsModelStatus, HighsSolutionStatus};

use crate::schedule::{Schedule, earliest_schedule};
use crate::state::PlanState;
use crate::{PetalSet, Problem, RhtaOptions, SolveRecord, SolveStatus};

/// The solved horizon: the chosen petals (indices into the set) and their true schedule.
#[derive(Clone, Debug)]
pub(crate) struct HorizonChoice {
    pub(crate) chosen: Vec<usize>,
    pub(crate) times: Vec<Vec<f64>>,
    pub(crate) status: SolveStatus,
    pub(crate) rounds: usize,
    pub(crate) gap: Option<f64>,
}

impl HorizonChoice {
    /// The record of a horizon solved with this choice from `petals` columns, begun at
    /// `started`.
    pub(crate) fn record(&self, petals: usize, started: Instant) -> SolveRecord {
        SolveRecord {
            seconds: started.elapsed().as_secs_f64(),
            status: self.status,
            petals,
            rounds: self.rounds,
            gap: self.gap,
        }
    }
}

/// The record of a horizon whose MILP failed, begun at `started`: it fell back.
pub(crate) fn fallback_record(petals: usize, started: Instant) -> SolveRecord {
    SolveRecord {
        seconds: started.elapsed().as_secs_f64(),
        status: SolveStatus::Fallback,
        petals,
        rounds: 0,
        gap: None,
    }
}

/// A loss cut: each petal `q` of `group` (petals of `vehicle`, with a loss each) loses at
/// least its loss when, from every group of `others`, some petal is chosen. Its row is
///
/// ```text
/// L_v >= sum_{q in group} loss_q x_q + most (sum_{P in others} sum_{p in P} x_p - |others|)
/// ```
///
/// with `most` the largest `loss_q`: with `q` and all of `others` chosen the right side is
/// `loss_q`, and with any of them missing it is at most 0 (one petal per vehicle).
#[derive(Clone, Debug)]
struct LossCut {
    vehicle: usize,
    group: Vec<(usize, f64)>,
    others: Vec<Vec<usize>>,
}

impl LossCut {
    /// A cut of one loss for every petal of `group`: the form the evaluated rounds find.
    fn uniform(vehicle: usize, group: Vec<usize>, others: Vec<Vec<usize>>, loss: f64) -> LossCut {
        LossCut {
            vehicle,
            group: group.into_iter().map(|q| (q, loss)).collect(),
            others,
        }
    }

    /// The largest loss of the group.
    fn most(&self) -> f64 {
        self.group.iter().map(|&(_, loss)| loss).fold(0.0, f64::max)
    }

    /// The loss it charges petal `p`, if `p` is in its group.
    fn loss_of(&self, p: usize) -> Option<f64> {
        self.group
            .iter()
            .find(|&&(q, _)| q == p)
            .map(|&(_, loss)| loss)
    }
}

/// The petals of `petals.petals[chosen]`'s vehicle that begin with its first `length`
/// targets.
fn prefix_group(petals: &PetalSet, chosen: usize, length: usize) -> Vec<usize> {
    let model = &petals.petals[chosen];
    let prefix = &model.targets[..length];
    (0..petals.len())
        .filter(|&p| {
            let petal = &petals.petals[p];
            petal.vehicle == model.vehicle && petal.targets.starts_with(prefix)
        })
        .collect()
}

/// Whether the choice holds a petal of every group.
fn holds_all(groups: &[Vec<usize>], chosen: &[usize]) -> bool {
    groups
        .iter()
        .all(|group| group.iter().any(|p| chosen.contains(p)))
}

/// How one HiGHS run ended.
struct Run {
    status: SolveStatus,
    values: Option<Vec<f64>>,
    gap: Option<f64>,
}

/// Solves one horizon. `warm` is a feasible choice to start HiGHS from (the previous
/// horizon's remaining plan). `Err` holds why no feasible choice came out of HiGHS.
pub(crate) fn solve_horizon(
    problem: &Problem,
    state: &PlanState,
    petals: &PetalSet,
    warm: Option<&[usize]>,
    options: &RhtaOptions,
    started: Instant,
) -> Result<HorizonChoice, String> {
    let deadline = options.deadline(started);
    let scale = petals
        .petals
        .iter()
        .map(|p| p.objective().abs())
        .fold(0.0f64, f64::max)
        .max(f64::MIN_POSITIVE);
    let tolerance = 1e-9 * scale;
    let mut loss_cuts: Vec<LossCut> = prior_loss_cuts(problem, state, petals, options, tolerance);
    let mut conflict_cuts: Vec<Vec<Vec<usize>>> = Vec::new();
    let mut best: Option<(f64, Vec<usize>, Schedule)> = None;
    let mut warm: Option<Vec<usize>> = warm.map(<[usize]>::to_vec);
    let mut last_gap = None;
    let mut limited = false;
    let mut rounds = 0;
    // The arrival-time rows cost HiGHS several times the plain model, and most horizons
    // never meet a conflict, so they join only once a choice has conflicted.
    let mut timing_rows = false;
    for round in 1..=options.max_cut_rounds {
        rounds = round;
        if deadline.is_some_and(|d| Instant::now() >= d) {
            limited = true;
            break;
        }
        let run = run_highs(
            problem,
            state,
            petals,
            &loss_cuts,
            &conflict_cuts,
            warm.as_deref(),
            scale,
            options,
            deadline,
            timing_rows,
        )?;
        last_gap = run.gap;
        let Some(values) = run.values else {
            limited = true;
            break;
        };
        let chosen: Vec<usize> = (0..petals.len()).filter(|&p| values[p] > 0.5).collect();
        let chosen_petals: Vec<&crate::Petal> = chosen.iter().map(|&p| &petals.petals[p]).collect();
        let model_value = model_value(petals, &loss_cuts, &chosen);
        let mut new_cut = false;
        match earliest_schedule(problem, state, &chosen_petals, options.discount) {
            Err(conflict) if conflict.prefixes.is_empty() => {
                return Err("HiGHS chose a target without one it must follow".to_owned());
            }
            Err(conflict) => {
                let cut: Vec<Vec<usize>> = conflict
                    .prefixes
                    .iter()
                    .map(|&(c, length)| prefix_group(petals, chosen[c], length))
                    .collect();
                if !conflict_cuts.contains(&cut) {
                    conflict_cuts.push(cut);
                    new_cut = true;
                }
                timing_rows = true;
            }
            Ok(schedule) => {
                let true_value: f64 = chosen
                    .iter()
                    .zip(&schedule.loss)
                    .map(|(&p, loss)| petals.petals[p].objective() - loss)
                    .sum();
                for (c, &p) in chosen.iter().enumerate() {
                    let charged = charged_loss(&loss_cuts, p, &chosen);
                    if schedule.loss[c] > charged + tolerance {
                        loss_cuts.push(LossCut::uniform(
                            petals.petals[p].vehicle,
                            prefix_group(petals, p, schedule.losing_prefix[c]),
                            schedule.depends_on[c]
                                .iter()
                                .map(|&(o, length)| prefix_group(petals, chosen[o], length))
                                .collect(),
                            schedule.loss[c],
                        ));
                        new_cut = true;
                    }
                }
                if best.as_ref().is_none_or(|b| true_value > b.0) {
                    best = Some((true_value, chosen.clone(), schedule));
                }
            }
        }
        let best_value = best.as_ref().map_or(f64::NEG_INFINITY, |b| b.0);
        let proven = !new_cut || model_value <= best_value + tolerance;
        if run.status == SolveStatus::TimeLimit {
            limited = true;
            break;
        }
        if proven {
            break;
        }
        if round == options.max_cut_rounds {
            limited = true;
        }
        warm = best.as_ref().map(|b| b.1.clone());
    }
    let Some((_, chosen, schedule)) = best else {
        return Err(if limited {
            "no feasible choice before the limit".to_owned()
        } else {
            "HiGHS returned no feasible choice".to_owned()
        });
    };
    Ok(HorizonChoice {
        rounds,
        chosen,
        times: schedule.times,
        status: if limited {
            SolveStatus::TimeLimit
        } else {
            SolveStatus::Optimal
        },
        gap: last_gap,
    })
}

/// Feeding levels of the prior loss cuts: each "b after a" pair and vehicle gets up to
/// this many cuts.
const PRIOR_LEVELS: usize = 4;

/// Loss cuts known before any round, one family per open "b after a" (gap `g`) and
/// vehicle `v` that has petals through b: whenever a petal of another vehicle that reaches
/// a no sooner than `τ` (on its own) is chosen, a is visited at `τ` or later (waiting only
/// delays), so b at `τ + g` or later, and each petal `q` of `v` through b loses at least
/// what that push costs b and the targets after it (each pushed to at least `τ + g` plus
/// the travel from b, where that is later than its own arrival). `τ` runs over quantiles of
/// the feeding petals' own arrivals at a.
///
/// These are valid loss cuts (lower bounds of the true loss, which is what every cut is),
/// so the rounds stay exact; they only give HiGHS the waits between vehicles up front,
/// which saves most of the rounds when strike petals wait for reconnaissance petals.
fn prior_loss_cuts(
    problem: &Problem,
    state: &PlanState,
    petals: &PetalSet,
    options: &RhtaOptions,
    tolerance: f64,
) -> Vec<LossCut> {
    // Where each target is visited: (petal, position in it), petals in order.
    let mut visits_of: Vec<Vec<(usize, usize)>> = vec![Vec::new(); problem.targets.len()];
    for (p, petal) in petals.petals.iter().enumerate() {
        for (i, &t) in petal.targets.iter().enumerate() {
            visits_of[t].push((p, i));
        }
    }
    // The loss of petal q if it cannot reach its target at `position` before `earliest`:
    // that target and every later one are pushed at least to `earliest` plus the travel
    // from it (a loiter in the petal's own times may absorb some of the push).
    let pushed_loss = |q: usize, position: usize, earliest: f64| {
        let petal = &petals.petals[q];
        let mut at = earliest;
        let mut loss = 0.0;
        for i in position..petal.targets.len() {
            if i > position {
                at += problem.target_travel(petal.vehicle, petal.targets[i - 1], petal.targets[i]);
            }
            let own = petal.arrivals[i];
            if at <= own {
                break;
            }
            let j = petal.targets[i];
            loss += problem.visit_score(j, own, options.discount)
                - problem.visit_score(j, at, options.discount);
        }
        loss
    };
    let mut cuts = Vec::new();
    for b in 0..problem.targets.len() {
        if !state.is_open(problem, b) {
            continue;
        }
        for &(a, gap) in &problem.predecessors[b] {
            if !state.is_open(problem, a) {
                continue;
            }
            let feeding: Vec<(usize, usize, f64)> = visits_of[a]
                .iter()
                .map(|&(r, i)| {
                    let petal = &petals.petals[r];
                    (r, petal.vehicle, petal.arrivals[i])
                })
                .collect();
            for v in 0..problem.vehicles.len() {
                let waiting: Vec<(usize, usize)> = visits_of[b]
                    .iter()
                    .copied()
                    .filter(|&(q, _)| petals.petals[q].vehicle == v)
                    .collect();
                let others: Vec<(usize, f64)> = feeding
                    .iter()
                    .filter(|&&(_, u, _)| u != v)
                    .map(|&(r, _, t)| (r, t))
                    .collect();
                if waiting.is_empty() || others.is_empty() {
                    continue;
                }
                for tau in lower_quantiles(others.iter().map(|&(_, t)| t)) {
                    let group: Vec<(usize, f64)> = waiting
                        .iter()
                        .map(|&(q, i)| (q, pushed_loss(q, i, tau + gap)))
                        .filter(|&(_, loss)| loss > tolerance)
                        .collect();
                    if group.is_empty() {
                        continue;
                    }
                    cuts.push(LossCut {
                        vehicle: v,
                        group,
                        others: vec![
                            others
                                .iter()
                                .filter(|&&(_, t)| t >= tau)
                                .map(|&(r, _)| r)
                                .collect(),
                        ],
                    });
                }
            }
        }
    }
    cuts
}

/// Up to [`PRIOR_LEVELS`] distinct quantiles of `times`, from the smallest value up.
fn lower_quantiles(times: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut sorted: Vec<f64> = times.collect();
    sorted.sort_by(f64::total_cmp);
    let last = sorted.len() - 1;
    let mut levels: Vec<f64> = (0..PRIOR_LEVELS)
        .map(|k| sorted[(k * last).div_ceil(PRIOR_LEVELS)])
        .collect();
    levels.dedup();
    levels
}

/// The largest loss cut of petal `p` that applies to the choice `chosen`.
fn charged_loss(cuts: &[LossCut], p: usize, chosen: &[usize]) -> f64 {
    cuts.iter()
        .filter(|c| holds_all(&c.others, chosen))
        .filter_map(|c| c.loss_of(p))
        .fold(0.0, f64::max)
}

/// The model's objective at the choice `chosen`, unscaled.
fn model_value(petals: &PetalSet, cuts: &[LossCut], chosen: &[usize]) -> f64 {
    chosen
        .iter()
        .map(|&p| petals.petals[p].objective() - charged_loss(cuts, p, chosen))
        .sum()
}

/// Builds the model with the cuts so far and runs HiGHS on it, until `deadline` at the
/// latest: HiGHS's time limit is what is left once the model is built (building a model of
/// many petals takes a while), and a model built after the deadline is not run (no
/// values, [`SolveStatus::TimeLimit`]).
#[allow(clippy::too_many_arguments)]
fn run_highs(
    problem: &Problem,
    state: &PlanState,
    petals: &PetalSet,
    loss_cuts: &[LossCut],
    conflict_cuts: &[Vec<Vec<usize>>],
    warm: Option<&[usize]>,
    scale: f64,
    options: &RhtaOptions,
    deadline: Option<Instant>,
    timing_rows: bool,
) -> Result<Run, String> {
    let mut variables = ProblemVariables::new();
    let x: Vec<Variable> = (0..petals.len())
        .map(|_| variables.add(variable().binary()))
        .collect();
    // One L variable per vehicle that has loss cuts, after the x columns: the loss of the
    // vehicle's chosen petal, the largest of its cuts that apply (one petal per vehicle, so
    // no loss is counted twice).
    let cut_vehicles: BTreeSet<usize> = loss_cuts.iter().map(|c| c.vehicle).collect();
    let cut_vehicles: Vec<usize> = cut_vehicles.into_iter().collect();
    // L_v never needs to exceed the largest cut loss of its vehicle (a tight bound helps
    // HiGHS's presolve and relaxation).
    let charge: Vec<Variable> = cut_vehicles
        .iter()
        .map(|&v| {
            let most = loss_cuts
                .iter()
                .filter(|c| c.vehicle == v)
                .map(|c| c.most() / scale)
                .fold(0.0, f64::max);
            variables.add(variable().min(0.0).max(most))
        })
        .collect();
    let mut charge_of: Vec<Option<Variable>> = vec![None; problem.vehicles.len()];
    for (&v, &l) in cut_vehicles.iter().zip(&charge) {
        charge_of[v] = Some(l);
    }
    let timing = timing_rows
        .then(|| TimingColumns::new(problem, state, petals, &mut variables))
        .flatten();
    let mut objective = Expression::from(0.0);
    for (p, petal) in petals.petals.iter().enumerate() {
        objective += (petal.objective() / scale) * x[p];
    }
    for &l in &charge {
        objective -= l;
    }
    let mut constraints = Vec::new();
    let mut per_vehicle: Vec<Expression> = vec![Expression::from(0.0); problem.vehicles.len()];
    let mut per_target: Vec<Expression> = vec![Expression::from(0.0); problem.targets.len()];
    let mut touched = vec![false; problem.targets.len()];
    for (p, petal) in petals.petals.iter().enumerate() {
        per_vehicle[petal.vehicle] += x[p];
        for &j in &petal.targets {
            per_target[j] += x[p];
            touched[j] = true;
        }
    }
    for expression in per_vehicle {
        constraints.push(expression.leq(1.0));
    }
    for j in 0..problem.targets.len() {
        if !state.is_open(problem, j) {
            continue;
        }
        if state.must_visit[j] {
            constraints.push(per_target[j].clone().eq(1.0));
        } else if touched[j] {
            constraints.push(per_target[j].clone().leq(1.0));
        }
        for &(k, _) in &problem.predecessors[j] {
            if touched[j] && state.is_open(problem, k) {
                constraints.push((per_target[j].clone() - per_target[k].clone()).leq(0.0));
            }
        }
    }
    for cut in loss_cuts {
        let Some(l) = charge_of[cut.vehicle] else {
            continue;
        };
        let most = cut.most() / scale;
        let mut charged = Expression::from(0.0);
        for &(q, loss) in &cut.group {
            charged += (loss / scale) * x[q];
        }
        for &o in cut.others.iter().flatten() {
            charged += most * x[o];
        }
        constraints.push((l - charged).geq(-most * cut.others.len() as f64));
    }
    for cut in conflict_cuts {
        let mut all = Expression::from(0.0);
        for &p in cut.iter().flatten() {
            all += x[p];
        }
        constraints.push(all.leq(cut.len() as f64 - 1.0));
    }
    if let Some(timing) = &timing {
        constraints.extend(timing.rows(problem, state, petals, &x));
    }
    let columns = petals.len() + charge.len() + timing.as_ref().map_or(0, |t| t.count);
    let mut model = variables.maximise(objective).using(highs);
    for constraint in constraints {
        model.add_constraint(constraint);
    }
    let mut highs_model = model.try_into_inner().map_err(|e| e.to_string())?;
    highs_model
        .try_set_option("mip_rel_gap", options.relative_gap)
        .map_err(|e| format!("mip_rel_gap: {e:?}"))?;
    highs_model
        .try_set_option("mip_abs_gap", 1e-7)
        .map_err(|e| format!("mip_abs_gap: {e:?}"))?;
    // HiGHS's presolve finds little to remove in a set packing over petals and costs most of
    // the solve: without it the first horizon of scenarios/fig5-4.ron takes 0.2 s instead of
    // 0.5 s, and the exact baseline of a 5-vehicle, 12-target instance 2.5 s instead of 22 s.
    highs_model
        .try_set_option("presolve", "off")
        .map_err(|e| format!("presolve: {e:?}"))?;
    let mut warm_started = false;
    if let Some(warm) = warm {
        let warm_petals: Vec<&crate::Petal> = warm.iter().map(|&p| &petals.petals[p]).collect();
        // The start's times are its earliest schedule; a choice without one is no start.
        if let Ok(schedule) = earliest_schedule(problem, state, &warm_petals, options.discount) {
            let mut start = vec![0.0; columns];
            for &p in warm {
                start[p] = 1.0;
            }
            for (i, &v) in cut_vehicles.iter().enumerate() {
                if let Some(&q) = warm.iter().find(|&&q| petals.petals[q].vehicle == v) {
                    start[petals.len() + i] = charged_loss(loss_cuts, q, warm) / scale;
                }
            }
            if let Some(timing) = &timing {
                for (petal, times) in warm_petals.iter().zip(&schedule.times) {
                    for (&j, &t) in petal.targets.iter().zip(times) {
                        if let Some(column) = timing.column[j] {
                            start[petals.len() + charge.len() + column] = t;
                        }
                    }
                }
            }
            // A start HiGHS refuses only costs it the head start.
            match highs_model.try_set_solution(Some(&start), None, None, None) {
                Ok(()) => warm_started = true,
                Err(e) => tracing::debug!("HiGHS refused the warm start: {e:?}"),
            }
        }
    }
    // HiGHS's feasibility jump is a search for a first incumbent, run before the branch and
    // bound; a warm start is one already, as long as the rows added since it was chosen
    // allow it (when they do not, the start is of no use, and only speed is at stake).
    // `cargo bench -p uavplan-rhta --bench rhta`, one run each: with it always on,
    // `plan_m2` of fig2-4 took 37.4 ms and of fig5-4 335 ms; off after an accepted start,
    // 22.0 ms and 306 ms. Off everywhere, fig2-4 took 19.0 ms but fig5-4 359 ms: on
    // fig5-4's first horizon (3,276 columns, no start) the heuristic pays for itself.
    if warm_started {
        highs_model
            .try_set_option("mip_heuristic_run_feasibility_jump", false)
            .map_err(|e| format!("mip_heuristic_run_feasibility_jump: {e:?}"))?;
    }
    if let Some(deadline) = deadline {
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Ok(Run {
                status: SolveStatus::TimeLimit,
                values: None,
                gap: None,
            });
        }
        highs_model
            .try_set_option("time_limit", left.as_secs_f64())
            .map_err(|e| format!("time_limit: {e:?}"))?;
    }
    let solved = highs_model.try_solve().map_err(|e| format!("{e:?}"))?;
    let status = match solved.status() {
        HighsModelStatus::Optimal
        | HighsModelStatus::ObjectiveBound
        | HighsModelStatus::ObjectiveTarget => SolveStatus::Optimal,
        HighsModelStatus::ReachedTimeLimit
        | HighsModelStatus::ReachedIterationLimit
        | HighsModelStatus::ReachedSolutionLimit
        | HighsModelStatus::ReachedInterrupt
        | HighsModelStatus::ReachedMemoryLimit => SolveStatus::TimeLimit,
        other => return Err(format!("HiGHS model status {other:?}")),
    };
    if solved.primal_solution_status() != HighsSolutionStatus::Feasible {
        if status == SolveStatus::Optimal {
            return Err("HiGHS: optimal status without a solution".to_owned());
        }
        return Ok(Run {
            status,
            values: None,
            gap: None,
        });
    }
    let solution = solved.get_solution();
    let values = solution.columns().to_vec();
    if values.len() != columns {
        return Err(format!(
            "HiGHS: {} columns for {columns} variables",
            values.len(),
        ));
    }
    let gap = solved.mip_gap();
    Ok(Run {
        status,
        values: Some(values),
        gap: gap.is_finite().then(|| gap.max(0.0)),
    })
}

/// The arrival-time columns of a horizon with timing-sensitive targets, which make the MILP
/// reject every choice that misses a window or deadlocks (big-M rows), so that the cut
/// rounds only have to price the waits. Without timing-sensitive targets no choice can
/// conflict and there are none.
///
/// ```text
/// t_j >= sum_{p ∋ j} a_pj x_p                       own arrival (travel, windows, loiter)
/// t_j >= t_h + travel_v(h, j) - M (1 - y_vhj)      y_vhj: petals of v visiting h then j
/// t_b >= t_a + gap - M (1 - sum_{p ∋ b} x_p)        every "b after a", both open
/// t_j <= deadline_j + M (1 - sum_{p ∋ j} x_p)       finite deadlines
/// ```
///
/// The least solution is the earliest schedule of the chosen petals, which is bounded by
/// the latest petal arrival plus, per vehicle, its longest petal's travel, plus every gap
/// (a longest path uses each petal's travel and each gap at most once); `M` is twice that.
struct TimingColumns {
    /// The time column of each target (offset after the x and L columns), if it has one.
    column: Vec<Option<usize>>,
    variables: Vec<Variable>,
    count: usize,
    big_m: f64,
}

impl TimingColumns {
    fn new(
        problem: &Problem,
        state: &PlanState,
        petals: &PetalSet,
        variables: &mut ProblemVariables,
    ) -> Option<TimingColumns> {
        let sensitive = state.timing_sensitive(problem);
        if !sensitive.iter().any(|&s| s) {
            return None;
        }
        let mut column = vec![None; problem.targets.len()];
        let mut vars = Vec::new();
        for petal in &petals.petals {
            for &j in &petal.targets {
                if column[j].is_none() {
                    column[j] = Some(vars.len());
                    vars.push(variables.add(variable().min(0.0)));
                }
            }
        }
        let latest = petals
            .petals
            .iter()
            .filter_map(|p| p.arrivals.last().copied())
            .fold(0.0f64, f64::max);
        let mut longest_travel = vec![0.0f64; problem.vehicles.len()];
        for petal in &petals.petals {
            let travel: f64 = petal
                .targets
                .windows(2)
                .map(|w| problem.target_travel(petal.vehicle, w[0], w[1]))
                .sum();
            longest_travel[petal.vehicle] = longest_travel[petal.vehicle].max(travel);
        }
        let gaps: f64 = (0..problem.targets.len())
            .filter(|&j| state.is_open(problem, j))
            .flat_map(|j| problem.predecessors[j].iter())
            .filter(|&&(k, _)| state.is_open(problem, k))
            .map(|&(_, gap)| gap)
            .sum();
        let big_m = 2.0 * (latest + longest_travel.iter().sum::<f64>() + gaps) + 1.0;
        Some(TimingColumns {
            count: vars.len(),
            column,
            variables: vars,
            big_m,
        })
    }

    fn time(&self, j: usize) -> Option<Variable> {
        self.column[j].map(|c| self.variables[c])
    }

    fn rows(
        &self,
        problem: &Problem,
        state: &PlanState,
        petals: &PetalSet,
        x: &[Variable],
    ) -> Vec<good_lp::Constraint> {
        let n = problem.targets.len();
        let m = self.big_m;
        let mut own: Vec<Expression> = vec![Expression::from(0.0); n];
        let mut visited: Vec<Expression> = vec![Expression::from(0.0); n];
        let mut consecutive: std::collections::BTreeMap<(usize, usize, usize), Expression> =
            Default::default();
        for (p, petal) in petals.petals.iter().enumerate() {
            for (i, (&j, &a)) in petal.targets.iter().zip(&petal.arrivals).enumerate() {
                own[j] += a * x[p];
                visited[j] += x[p];
                if i > 0 {
                    *consecutive
                        .entry((petal.vehicle, petal.targets[i - 1], j))
                        .or_insert_with(|| Expression::from(0.0)) += x[p];
                }
            }
        }
        let mut rows = Vec::new();
        for j in 0..n {
            let Some(t) = self.time(j) else { continue };
            rows.push((t - own[j].clone()).geq(0.0));
            let deadline = state.deadline[j];
            if deadline.is_finite() {
                rows.push((t + m * visited[j].clone()).leq(deadline + crate::TIME_TOLERANCE + m));
            }
            for &(k, gap) in &problem.predecessors[j] {
                if let Some(tk) = self.time(k) {
                    rows.push((t - tk - m * visited[j].clone()).geq(gap - m));
                }
            }
        }
        for ((v, h, j), y) in consecutive {
            if let (Some(th), Some(tj)) = (self.time(h), self.time(j)) {
                let travel = problem.target_travel(v, h, j);
                rows.push((tj - th - m * y).geq(travel - m));
            }
        }
        rows
    }
}
