//! The task assignment's two studies (thesis sec. 1.1.2 recommends m = 2, after its ref. [15],
//! without a table): `rhta-horizon`, RHTA's score loss against the exact baseline and its solve time
//! for m = 1..4 on random instances, with the greedy baseline beside them, and `rhta-scale`, RHTA's solve time against the
//! problem's size up to the Fig. 5-4 scenario.

use std::time::{Duration, Instant};

use anyhow::{Context as _, Result, ensure};
use rayon::prelude::*;
use uavplan_mission::{MissionOptions, start_assignment_problem};
use uavplan_rhta::{
    Assignment, Problem, RandomInstanceParams, RhtaOptions, SolveStatus, exact, greedy, plan,
    random_instance,
};

use super::fig2_mission::load_scenario;
use super::fig3_9::growth_fit;
use super::statistics::{Summary, mean, median};
use crate::chart::{LineChart, Series, Style, palette};
use crate::{Context, Figure, FigureOutput, ReportRow, Verdict, build_profile, chart, csv};

/// The horizons compared.
const HORIZONS: [usize; 4] = [1, 2, 3, 4];
const HORIZON_SEED_BASE: u64 = 4_000;
const SCALE_SEED_BASE: u64 = 5_000;

/// How many solves did not prove their horizon optimal.
fn unproven(assignment: &Assignment) -> usize {
    assignment
        .solves
        .iter()
        .filter(|s| s.status != SolveStatus::Optimal)
        .count()
}

/// How many solves the time limit stopped (of the [`unproven`]; the rest fell back).
fn time_limited(assignment: &Assignment) -> usize {
    assignment
        .solves
        .iter()
        .filter(|s| s.status == SolveStatus::TimeLimit)
        .count()
}

/// `f` and its wall-clock seconds.
fn timed<T>(f: impl FnOnce() -> Result<T>) -> Result<(T, f64)> {
    let start = Instant::now();
    let value = f()?;
    Ok((value, start.elapsed().as_secs_f64()))
}

/// `rhta-horizon`.
pub(crate) struct RhtaHorizon;

/// How many times each RHTA solve of the studies is timed; a solve's time is the median.
const TIMING_REPEATS: usize = 3;

/// One instance of the horizon study: the exact score and time, the greedy baseline's loss
/// and time, and per horizon the loss (percent of the exact score), the time (median of
/// [`TIMING_REPEATS`] solves), the horizons RHTA solved and their petal columns.
struct HorizonRow {
    seed: u64,
    exact_score: f64,
    exact_seconds: f64,
    greedy_loss_percent: f64,
    greedy_seconds: f64,
    loss_percent: Vec<f64>,
    seconds: Vec<f64>,
    horizons: Vec<usize>,
    petals: Vec<usize>,
    unproven: usize,
}

/// `mean [min, max]` of some values, scaled, with `decimals` decimals and a unit.
fn mean_and_range(values: &[f64], scale: f64, decimals: usize, unit: &str) -> String {
    let s = Summary::of(values);
    let d = decimals;
    format!(
        "{:.d$}{unit} [{:.d$}, {:.d$}]",
        scale * s.mean,
        scale * s.min,
        scale * s.max
    )
}

/// `median [min, max]` of some values, scaled, with `decimals` decimals and a unit.
fn median_and_range(values: &[f64], scale: f64, decimals: usize, unit: &str) -> String {
    let s = Summary::of(values);
    let d = decimals;
    format!(
        "{:.d$}{unit} [{:.d$}, {:.d$}]",
        scale * median(values.to_vec()),
        scale * s.min,
        scale * s.max
    )
}

impl Figure for RhtaHorizon {
    fn id(&self) -> &'static str {
        "rhta-horizon"
    }

    fn title(&self) -> &'static str {
        "RHTA's horizon m: score loss against the exact assignment (median solve time)"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        // The study: 20 instances of 5 vehicles and 12 targets. The quick run's
        // smaller instances keep the exact baseline (one MILP over every target set of every
        // vehicle) to seconds also in `cargo test`'s unoptimised build.
        let (instances, vehicles, targets) = if ctx.quick { (3, 4, 8) } else { (20, 5, 12) };
        let exact_options = RhtaOptions {
            time_limit: Some(Duration::from_secs(600)),
            ..RhtaOptions::default()
        };
        // The answers (and the exact baseline's one timed solve) in parallel...
        let solved: Vec<(Problem, HorizonRow)> = (0..instances)
            .into_par_iter()
            .map(|i| {
                let seed = HORIZON_SEED_BASE + i;
                let problem = random_instance(&RandomInstanceParams {
                    vehicles,
                    targets,
                    ..RandomInstanceParams::horizon_study(seed)
                })
                .problem()?;
                let (best, exact_seconds) = timed(|| Ok(exact(&problem, &exact_options)?))?;
                let baseline = greedy(&problem, &RhtaOptions::default())?;
                let mut row = HorizonRow {
                    seed,
                    exact_score: best.score,
                    exact_seconds,
                    greedy_loss_percent: 100.0 * (best.score - baseline.score) / best.score,
                    greedy_seconds: 0.0,
                    loss_percent: Vec::new(),
                    seconds: Vec::new(),
                    horizons: Vec::new(),
                    petals: Vec::new(),
                    unproven: unproven(&best),
                };
                for m in HORIZONS {
                    let assignment = plan(&problem, &RhtaOptions::with_horizon(m))?;
                    row.unproven += unproven(&assignment);
                    row.loss_percent
                        .push(100.0 * (best.score - assignment.score) / best.score);
                    row.horizons.push(assignment.solves.len());
                    row.petals
                        .push(assignment.solves.iter().map(|s| s.petals).sum());
                }
                Ok((problem, row))
            })
            .collect::<Result<_>>()?;
        // ... then RHTA's times one solve at a time, so that no other solve shares the cores,
        // the horizons interleaved so that load from other processes hits them alike.
        let mut rows = Vec::with_capacity(solved.len());
        for (problem, mut row) in solved {
            let mut samples = vec![Vec::new(); HORIZONS.len()];
            for _ in 0..TIMING_REPEATS {
                for (k, m) in HORIZONS.iter().enumerate() {
                    let (_, seconds) =
                        timed(|| Ok(plan(&problem, &RhtaOptions::with_horizon(*m))?))?;
                    samples[k].push(seconds);
                }
            }
            row.seconds = samples.into_iter().map(median).collect();
            let mut greedy_samples = Vec::with_capacity(TIMING_REPEATS);
            for _ in 0..TIMING_REPEATS {
                let (_, seconds) = timed(|| Ok(greedy(&problem, &RhtaOptions::default())?))?;
                greedy_samples.push(seconds);
            }
            row.greedy_seconds = median(greedy_samples);
            rows.push(row);
        }
        let unproven: usize = rows.iter().map(|r| r.unproven).sum();
        ensure!(
            unproven == 0,
            "rhta-horizon: {unproven} solves did not prove optimality; the losses would not be \
             against the optimum"
        );
        let column = |k: usize, of: fn(&HorizonRow) -> &Vec<f64>| -> Vec<f64> {
            rows.iter().map(|r| of(r)[k]).collect()
        };
        let losses: Vec<Vec<f64>> = (0..HORIZONS.len())
            .map(|k| column(k, |r| &r.loss_percent))
            .collect();
        let times: Vec<Vec<f64>> = (0..HORIZONS.len())
            .map(|k| column(k, |r| &r.seconds))
            .collect();
        let horizons: Vec<Vec<f64>> = (0..HORIZONS.len())
            .map(|k| rows.iter().map(|r| r.horizons[k] as f64).collect())
            .collect();
        let petals: Vec<Vec<f64>> = (0..HORIZONS.len())
            .map(|k| rows.iter().map(|r| r.petals[k] as f64).collect())
            .collect();
        let greedy_losses: Vec<f64> = rows.iter().map(|r| r.greedy_loss_percent).collect();
        let greedy_time = median(rows.iter().map(|r| r.greedy_seconds).collect());
        // Loss bars, with each horizon's median solve time in its label, and the greedy
        // baseline's last.
        let labels: Vec<String> = HORIZONS
            .iter()
            .zip(&times)
            .map(|(m, t)| format!("m = {m} ({:.1} ms)", 1e3 * median(t.clone())))
            .chain([format!("greedy ({:.2} ms)", 1e3 * greedy_time)])
            .collect();
        let worst = |l: &[f64]| l.iter().copied().fold(0.0, f64::max);
        let svg = chart::grouped_bar_chart(
            &format!(
                "RHTA's horizon m: score loss against the exact assignment, {instances} \
                 instances (median solve time)"
            ),
            &labels,
            &[
                (
                    "mean",
                    losses
                        .iter()
                        .chain([&greedy_losses])
                        .map(|l| mean(l.iter().copied()))
                        .collect(),
                ),
                (
                    "worst",
                    losses
                        .iter()
                        .chain([&greedy_losses])
                        .map(|l| worst(l))
                        .collect(),
                ),
            ],
            "score loss against the exact assignment (%)",
        )?;
        let mut headers = vec![
            "seed".to_owned(),
            "exact_score".into(),
            "exact_s".into(),
            "loss_pct_greedy".into(),
            "seconds_greedy".into(),
        ];
        for m in HORIZONS {
            headers.push(format!("loss_pct_m{m}"));
            headers.push(format!("seconds_m{m}"));
            headers.push(format!("horizons_m{m}"));
            headers.push(format!("petals_m{m}"));
        }
        let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
        let csv = csv::to_string(
            &header_refs,
            rows.iter().map(|r| {
                let mut cells = vec![
                    r.seed.to_string(),
                    format!("{:.4}", r.exact_score),
                    format!("{:.4}", r.exact_seconds),
                    format!("{:.4}", r.greedy_loss_percent),
                    format!("{:.6}", r.greedy_seconds),
                ];
                for k in 0..HORIZONS.len() {
                    cells.push(format!("{:.4}", r.loss_percent[k]));
                    cells.push(format!("{:.5}", r.seconds[k]));
                    cells.push(r.horizons[k].to_string());
                    cells.push(r.petals[k].to_string());
                }
                cells
            }),
        );
        let build = build_profile();
        let setting = if ctx.quick {
            format!(
                "quick run: {instances} instances of {vehicles} vehicles and {targets} targets \
                 (full run: 20 of 5 and 12), {build}; "
            )
        } else {
            format!("{build}; ")
        };
        // What the numbers show, said plainly, each horizon against the one before.
        let mean_loss: Vec<f64> = losses.iter().map(|l| mean(l.iter().copied())).collect();
        let median_time: Vec<f64> = times.iter().map(|t| median(t.clone())).collect();
        let mean_petals: Vec<f64> = petals.iter().map(|p| mean(p.iter().copied())).collect();
        let mean_horizons: Vec<f64> = horizons.iter().map(|h| mean(h.iter().copied())).collect();
        let fastest = (0..HORIZONS.len())
            .min_by(|&a, &b| median_time[a].total_cmp(&median_time[b]))
            .unwrap_or(0);
        // Against "smaller m, less load": m = 1 is not the fastest, or a longer horizon is
        // no slower than the one before. Against m = 2's "best trade-off", a stated bar: it
        // takes off at least three quarters of m = 1's loss, at no more than twice the
        // fastest horizon's median time.
        let differs = |k: usize| match k {
            0 => fastest != 0,
            _ if HORIZONS[k] == 2 => {
                mean_loss[k] > mean_loss[0] / 4.0 || median_time[k] > 2.0 * median_time[fastest]
            }
            _ => median_time[k] <= median_time[k - 1],
        };
        let against_previous = |k: usize| -> String {
            if k == 0 {
                return if fastest == 0 {
                    format!(
                        "m = {} is the fastest here, as the thesis's \"smaller m, less load\" \
                         says. ",
                        HORIZONS[0]
                    )
                } else {
                    format!(
                        "Unlike the thesis's \"smaller m, less load\", m = {} is not the fastest \
                         here: m = {} is, at {:.1} ms (the m = {} row says why). ",
                        HORIZONS[0],
                        HORIZONS[fastest],
                        1e3 * median_time[fastest],
                        HORIZONS[1]
                    )
                };
            }
            let (m, previous) = (HORIZONS[k], HORIZONS[k - 1]);
            let worse: Vec<String> = rows
                .iter()
                .filter(|r| r.loss_percent[k] > r.loss_percent[k - 1] + 1e-9)
                .map(|r| {
                    format!(
                        "seed {}: {:.2}% against {:.2}%",
                        r.seed,
                        r.loss_percent[k],
                        r.loss_percent[k - 1]
                    )
                })
                .collect();
            let loss = if worse.is_empty() {
                format!("m = {m} loses no more than m = {previous} on any instance")
            } else {
                format!(
                    "m = {m} loses more than m = {previous} on {} of {instances} instances ({}){}: \
                     RHTA commits only the first target of each chosen petal and values the rest \
                     with a heuristic cost-to-go, so a longer petal can commit a worse first \
                     target",
                    worse.len(),
                    worse.join("; "),
                    if mean_loss[k] > mean_loss[k - 1] {
                        ", and more on average"
                    } else {
                        ""
                    }
                )
            };
            let faster_on = rows
                .iter()
                .filter(|r| r.seconds[k - 1] > r.seconds[k])
                .count();
            let time = if median_time[k] < median_time[k - 1] {
                let mut text = format!(
                    "m = {m} is faster than m = {previous} ({:.1} against {:.1} ms median; on \
                     {faster_on} of {instances} instances) with more petal columns ({:.0} against \
                     {:.0}) and {:.1} against {:.1} horizons: the time does not follow the petal \
                     count here, where fixed costs per horizon and the machine's load weigh as \
                     much",
                    1e3 * median_time[k],
                    1e3 * median_time[k - 1],
                    mean_petals[k],
                    mean_petals[k - 1],
                    mean_horizons[k],
                    mean_horizons[k - 1]
                );
                if previous == 1 {
                    text.push_str(
                        "; among them HiGHS's feasibility jump (a search for a first incumbent), \
                         which crates/rhta-milp/src/milp.rs skips only on a horizon warm-started \
                         from the previous horizon's unfinished petals, and m = 1 leaves none, so \
                         every m = 1 horizon runs it (the likely cause; not timed apart here)",
                    );
                }
                text
            } else {
                format!(
                    "m = {m} is slower than m = {previous} ({:.1} against {:.1} ms median), with \
                     more petal columns ({:.0} against {:.0}): the thesis's \"smaller m, less \
                     load\" holds from m = {previous} to {m}",
                    1e3 * median_time[k],
                    1e3 * median_time[k - 1],
                    mean_petals[k],
                    mean_petals[k - 1]
                )
            };
            let bar = if m == 2 {
                format!(
                    " Against the thesis's \"best trade-off\", the bar: m = 2 takes off at least \
                     three quarters of m = 1's loss ({:.0}% here) at no more than twice the fastest \
                     horizon's median time ({:.1} times here).",
                    100.0 * (1.0 - mean_loss[k] / mean_loss[0]),
                    median_time[k] / median_time[fastest]
                )
            } else {
                String::new()
            };
            format!("{loss}; {time}.{bar} ")
        };
        let mut report = Vec::new();
        for (k, m) in HORIZONS.iter().enumerate() {
            let thesis = if *m == 2 {
                "m = 2 \"appears to offer the best trade-off\" (sec. 1.1.2, citing ref. [15]); \
                 no table"
            } else {
                "\"reducing m significantly decreases the computational load\" (sec. 1.1.2); no \
                 numbers"
            };
            report.push(
                ReportRow::new(
                    format!(
                        "RHTA m = {m}: score loss vs exact and solve time over {instances} random \
                     instances ({vehicles} vehicles, {targets} targets, 5 obstacles): mean \
                     [min, max] loss, median [min, max] time"
                    ),
                    thesis,
                    format!(
                        "loss {}; solve {}; {:.1} horizons, {:.0} petal columns (means)",
                        mean_and_range(&losses[k], 1.0, 2, "%"),
                        median_and_range(&times[k], 1e3, 1, " ms"),
                        mean_horizons[k],
                        mean_petals[k],
                    ),
                    format!(
                        "{setting}every solve proven optimal; the thesis gives no numbers. {}\
                     {instances} instances are few to rank horizons this close; an instance's \
                     time is the median of {TIMING_REPEATS} solves in a row, one solve at a time \
                     on a shared machine",
                        against_previous(k)
                    ),
                )
                .differs_if(differs(k)),
            );
        }
        let m2 = HORIZONS
            .iter()
            .position(|&m| m == 2)
            .context("rhta-horizon: m = 2 is among the horizons")?;
        let rhta_better = rows
            .iter()
            .filter(|r| r.loss_percent[m2] < r.greedy_loss_percent - 1e-9)
            .count();
        let greedy_better = rows
            .iter()
            .filter(|r| r.greedy_loss_percent < r.loss_percent[m2] - 1e-9)
            .count();
        report.push(ReportRow::new(
            format!(
                "Greedy baseline: score loss vs exact and solve time over the same {instances} \
                 instances: mean [min, max] loss, median [min, max] time"
            ),
            "-",
            format!(
                "loss {}; solve {}",
                mean_and_range(&greedy_losses, 1.0, 2, "%"),
                median_and_range(
                    &rows.iter().map(|r| r.greedy_seconds).collect::<Vec<_>>(),
                    1e3,
                    3,
                    " ms"
                ),
            ),
            format!(
                "{setting}each vehicle takes its best next target by discounted score, round by \
                 round (`uavplan_rhta::greedy`: RHTA's fallback, and `uavplan run --assigner \
                 greedy`); RHTA at m = 2 loses less than greedy on {rhta_better} of {instances} \
                 instances and more on {greedy_better} (mean loss {:.2}% against {:.2}%)",
                mean_loss[m2],
                mean(greedy_losses.iter().copied())
            ),
        ));
        report.push(ReportRow::new(
            format!("Exact baseline solve time, {instances} instances"),
            "-",
            format!(
                "median {:.2} s, max {:.2} s",
                median(rows.iter().map(|r| r.exact_seconds).collect()),
                rows.iter().map(|r| r.exact_seconds).fold(0.0, f64::max)
            ),
            format!(
                "{setting}one MILP over every target set of every vehicle, one solve each, the \
                 instances solved in parallel, one per core"
            ),
        ));
        Ok(FigureOutput {
            svg,
            csv,
            rows: report,
        })
    }
}

/// `rhta-scale`.
pub(crate) struct RhtaScale;

/// The sizes of the scale study, (vehicles, targets), up to Fig. 5-4's.
const SIZES: [(usize, usize); 7] = [(2, 6), (3, 9), (4, 12), (5, 15), (6, 18), (7, 22), (8, 26)];

/// How many times each shipped scenario's start problem is solved and timed.
const SHIPPED_REPEATS: usize = 5;

/// One instance of the scale study: its solve times (one for a random instance, which is
/// solved once, [`SHIPPED_REPEATS`] for a shipped scenario, in order).
struct ScaleRow {
    instance: String,
    vehicles: usize,
    targets: usize,
    timing: bool,
    seconds: Vec<f64>,
    horizons: usize,
    unproven: usize,
    /// Of the unproven horizons, those the time limit stopped.
    time_limited: usize,
}

impl ScaleRow {
    /// The median of its solve times.
    fn median_seconds(&self) -> f64 {
        median(self.seconds.clone())
    }

    fn is_random(&self) -> bool {
        self.instance.starts_with("random")
    }
}

/// RHTA at m = 2 on `problem`, solved and timed `repeats` times.
fn scale_row(
    instance: String,
    problem: &Problem,
    timing: bool,
    repeats: usize,
) -> Result<ScaleRow> {
    let mut seconds = Vec::with_capacity(repeats);
    let mut last = None;
    for _ in 0..repeats.max(1) {
        let (assignment, elapsed) = timed(|| Ok(plan(problem, &RhtaOptions::default())?))?;
        seconds.push(elapsed);
        last = Some(assignment);
    }
    let assignment = last.context("at least one solve")?;
    Ok(ScaleRow {
        instance,
        vehicles: problem.vehicles().len(),
        targets: problem.targets().len(),
        timing,
        seconds,
        horizons: assignment.solves.len(),
        unproven: unproven(&assignment),
        time_limited: time_limited(&assignment),
    })
}

/// The growth of one family's median solve time with its size, read two ways: the fit to
/// every instance's time and the fit to the proven-optimal ones', and the steepest step
/// between two sizes (of the medians of every instance), which one exponent summarises.
struct ScaleGrowth {
    /// (targets, median ms) of every instance, and of the proven-optimal ones only (a size
    /// whose every instance is unproven has no point).
    all: Vec<(f64, f64)>,
    proven: Vec<(f64, f64)>,
    /// The instances, and the unproven ones' sizes.
    instances: usize,
    unproven_sizes: Vec<usize>,
    /// Whether the time limit stopped every unproven horizon (none fell back).
    all_time_limited: bool,
}

impl ScaleGrowth {
    /// The family of random instances `rows` (of one family), at `sizes` (targets).
    fn of(rows: &[&ScaleRow], sizes: &[usize]) -> ScaleGrowth {
        let medians = |proven_only: bool| -> Vec<(f64, f64)> {
            sizes
                .iter()
                .filter_map(|&targets| {
                    let seconds: Vec<f64> = rows
                        .iter()
                        .filter(|r| r.targets == targets && (!proven_only || r.unproven == 0))
                        .map(|r| r.median_seconds())
                        .collect();
                    (!seconds.is_empty()).then(|| (targets as f64, 1e3 * median(seconds)))
                })
                .collect()
        };
        ScaleGrowth {
            all: medians(false),
            proven: medians(true),
            instances: rows.len(),
            unproven_sizes: rows
                .iter()
                .filter(|r| r.unproven > 0)
                .map(|r| r.targets)
                .collect(),
            all_time_limited: rows.iter().all(|r| r.time_limited == r.unproven),
        }
    }

    /// The exponent between each two sizes in a row, as (from, to, exponent).
    fn steps(&self) -> Vec<(f64, f64, f64)> {
        self.all
            .windows(2)
            .map(|pair| {
                let ((n0, t0), (n1, t1)) = (pair[0], pair[1]);
                (n0, n1, (t1 / t0).ln() / (n1 / n0).ln())
            })
            .collect()
    }

    /// The report's cell: the fit to every instance, and without the unproven ones where
    /// there are any.
    fn describe(&self) -> Result<String> {
        let all = growth_fit(&self.all)?;
        let cut = self.unproven_sizes.len();
        if cut == 0 {
            return Ok(format!("{}; every instance proven optimal", all.describe()));
        }
        let without = if self.proven.len() >= 2 {
            growth_fit(&self.proven)?.describe()
        } else {
            "no fit (fewer than two sizes left)".to_owned()
        };
        Ok(format!(
            "{} over every instance; {without} without the {cut} of {} not proven optimal",
            all.describe(),
            self.instances
        ))
    }

    /// The key's short form: the fit to every instance, and without the unproven ones.
    fn legend(&self) -> Result<String> {
        let all = growth_fit(&self.all)?.legend();
        let cut = self.unproven_sizes.len();
        Ok(if cut > 0 && self.proven.len() >= 2 {
            format!(
                "{all} ({} without the {cut} cut)",
                growth_fit(&self.proven)?.legend()
            )
        } else {
            all
        })
    }

    /// What the one exponent hides: the steepest step between two sizes against the others,
    /// and what the unproven instances' times are. The exponent summarises a jump where that
    /// one step makes more than half the whole rise of log time.
    fn why(&self, limit: &str) -> String {
        let steps = self.steps();
        let steepest = steps.iter().copied().max_by(|a, b| a.2.total_cmp(&b.2));
        let uneven = match steepest {
            Some((from, to, exponent)) if steps.len() > 1 => {
                let others = Summary::of(
                    &steps
                        .iter()
                        .filter(|step| step.0 != from)
                        .map(|step| step.2)
                        .collect::<Vec<_>>(),
                );
                let others = if format!("{:.1}", others.min) == format!("{:.1}", others.max) {
                    format!("N^{:.1}", others.min)
                } else {
                    format!("N^{:.1} to N^{:.1}", others.min, others.max)
                };
                // The step's share of the rise of log time, summed over the steps that rise
                // (a power law's steps share it as their log sizes do: 6 to 9 targets, the
                // widest, 28% of 6 to 26); a step that falls takes nothing back, so no share
                // passes 100%.
                let (first, last) = (self.all[0], self.all[self.all.len() - 1]);
                let rise = |(n0, n1, exponent): (f64, f64, f64)| exponent * (n1 / n0).ln();
                let whole: f64 = steps.iter().map(|&step| rise(step).max(0.0)).sum();
                let share = rise((from, to, exponent)) / whole;
                let share = if whole > 0.0 && exponent > 0.0 {
                    format!(
                        "; that step is {:.0}% of the rise of log time from {:.0} to {:.0} \
                         targets (summed over the steps that rise){}",
                        100.0 * share,
                        first.0,
                        last.0,
                        if share > 0.5 {
                            ", so the one exponent summarises a jump more than a power law"
                        } else {
                            ""
                        }
                    )
                } else {
                    String::new()
                };
                format!(
                    "the medians grow from {from:.0} to {to:.0} targets as N^{exponent:.1}, \
                     between the other sizes as {others}{share}"
                )
            }
            _ => String::new(),
        };
        let cut = if self.unproven_sizes.is_empty() {
            String::new()
        } else {
            format!(
                "{} of {} instances were not proven optimal (at {} targets; drawn as black dots, \
                 `unproven` and `time_limited` in the CSV): a horizon {}, so their time holds \
                 a horizon cut short, a floor of what solving it would take, and the fit over \
                 every instance rests on it; the second fit leaves them out",
                self.unproven_sizes.len(),
                self.instances,
                self.unproven_sizes
                    .iter()
                    .map(usize::to_string)
                    .collect::<Vec<_>>()
                    .join(", "),
                if self.all_time_limited {
                    format!("stopped at the {limit} limit")
                } else {
                    format!(
                        "stopped at the {limit} limit or fell back (HiGHS failed or found no \
                         choice in time)"
                    )
                }
            )
        };
        [uneven, cut]
            .into_iter()
            .filter(|part| !part.is_empty())
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// The start problem of a shipped scenario.
fn scenario_problem(name: &str) -> Result<Problem> {
    let scenario = load_scenario(name)?;
    let (problem, _) = start_assignment_problem(&scenario, &MissionOptions::default())
        .with_context(|| format!("the start problem of scenarios/{name}.ron"))?;
    Ok(problem)
}

impl Figure for RhtaScale {
    fn id(&self) -> &'static str {
        "rhta-scale"
    }

    fn title(&self) -> &'static str {
        "RHTA (m = 2) solve time against problem size, up to the Fig. 5-4 scenario (log-log)"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let (sizes, seeds): (&[(usize, usize)], u64) = if ctx.quick {
            (&SIZES[..3], 1)
        } else {
            (&SIZES, 3)
        };
        // Two families: plain targets, and Fig. 5-4's mix of timing (two vehicle kinds, a
        // window on 15% of the targets, one "after" constraint per five targets).
        let jobs: Vec<(usize, usize, bool, u64)> = sizes
            .iter()
            .flat_map(|&(v, t)| (0..seeds).flat_map(move |s| [(v, t, false, s), (v, t, true, s)]))
            .collect();
        let mut rows: Vec<ScaleRow> = jobs
            .par_iter()
            .map(|&(vehicles, targets, timing, s)| {
                let seed = SCALE_SEED_BASE + 100 * targets as u64 + s;
                let problem = random_instance(&RandomInstanceParams {
                    vehicles,
                    targets,
                    obstacles: 5,
                    kinds: if timing { 2 } else { 1 },
                    windows: if timing { 0.15 } else { 0.0 },
                    after: if timing { targets / 5 } else { 0 },
                    seed,
                })
                .problem()?;
                scale_row(format!("random seed {seed}"), &problem, timing, 1)
            })
            .collect::<Result<_>>()?;
        // The shipped scenarios one solve at a time, each several times: a single solve's
        // time on a shared machine is not its time.
        for name in ["fig2-4", "fig5-4"] {
            rows.push(scale_row(
                name.to_owned(),
                &scenario_problem(name)?,
                true,
                SHIPPED_REPEATS,
            )?);
        }
        let targets: Vec<usize> = sizes.iter().map(|&(_, t)| t).collect();
        let family = |timing: bool| -> ScaleGrowth {
            let members: Vec<&ScaleRow> = rows
                .iter()
                .filter(|r| r.is_random() && r.timing == timing)
                .collect();
            ScaleGrowth::of(&members, &targets)
        };
        let limit = RhtaOptions::default()
            .time_limit
            .map_or("no".to_owned(), |limit| {
                format!("{} s", limit.as_secs_f64())
            });
        let shipped: Vec<&ScaleRow> = rows.iter().filter(|r| !r.is_random()).collect();
        let (smallest, largest) = (
            sizes.first().context("at least one size")?,
            sizes.last().context("at least one size")?,
        );
        // Log-log, as Fig. 3-9: a power law t = a N^k is a straight line, its slope k (fitted
        // to the medians, as there) in the key. Each shipped scenario its own dot, not joined:
        // they are separate problems, not a curve. Under the curves, a black dot at each
        // instance not proven optimal (its own time), which the medians include.
        let mut chart = LineChart::new(
            self.title(),
            &format!(
                "targets N (random: {} vehicles x {} targets up to {} x {}; shipped: as in the \
                 key)",
                smallest.0, smallest.1, largest.0, largest.1
            ),
            "solve time (ms), median",
        )
        .log_x()
        .log_y();
        let unproven: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.is_random() && r.unproven > 0)
            .map(|r| (r.targets as f64, 1e3 * r.median_seconds()))
            .collect();
        if !unproven.is_empty() {
            chart = chart.series(
                Series::new(
                    if rows.iter().all(|r| r.time_limited == r.unproven) {
                        format!(
                            "instance not proven optimal: a horizon cut at the {limit} limit \
                             (its own time)"
                        )
                    } else {
                        format!(
                            "instance not proven optimal: a horizon cut at the {limit} limit, or \
                             one that fell back (its own time)"
                        )
                    },
                    unproven,
                )
                .style(Style::Points)
                .colour(palette(7))
                .width(4),
            );
        }
        for (index, (name, timing)) in [
            ("random, no timing", false),
            ("random, kinds + windows + after", true),
        ]
        .into_iter()
        .enumerate()
        {
            let growth = family(timing);
            chart = chart.series(
                Series::new(format!("{name}: {}", growth.legend()?), growth.all)
                    .colour(palette(index)),
            );
        }
        for (index, r) in shipped.iter().enumerate() {
            chart = chart.series(
                Series::new(
                    format!(
                        "scenarios/{}.ron start, {} vehicles (median of {})",
                        r.instance,
                        r.vehicles,
                        r.seconds.len()
                    ),
                    vec![(r.targets as f64, 1e3 * r.median_seconds())],
                )
                .style(Style::Points)
                .colour(palette(2 + index)),
            );
        }
        let svg = chart.to_svg()?;
        let csv = csv::to_string(
            &[
                "instance",
                "vehicles",
                "targets",
                "timing",
                "seconds",
                "solves_timed",
                "first_seconds",
                "min_seconds",
                "max_seconds",
                "horizons",
                "unproven",
                "time_limited",
            ],
            rows.iter().map(|r| {
                let range = Summary::of(&r.seconds);
                vec![
                    r.instance.clone(),
                    r.vehicles.to_string(),
                    r.targets.to_string(),
                    r.timing.to_string(),
                    format!("{:.5}", r.median_seconds()),
                    r.seconds.len().to_string(),
                    format!("{:.5}", r.seconds[0]),
                    format!("{:.5}", range.min),
                    format!("{:.5}", range.max),
                    r.horizons.to_string(),
                    r.unproven.to_string(),
                    r.time_limited.to_string(),
                ]
            }),
        );
        let build = build_profile();
        let setting = if ctx.quick {
            format!(
                "quick run: sizes up to {} x {}, one seed (full run: up to 8 x 26, three seeds), \
                 {build}; ",
                largest.0, largest.1
            )
        } else {
            format!("{build}; ")
        };
        let find = |name: &str| {
            rows.iter()
                .find(|r| r.instance == name)
                .with_context(|| format!("{name} is always run"))
        };
        let times = |r: &ScaleRow| {
            let range = Summary::of(&r.seconds);
            format!(
                "median {:.1} ms of {} solves [{:.1}, {:.1}], the first {:.1} ms",
                1e3 * r.median_seconds(),
                r.seconds.len(),
                1e3 * range.min,
                1e3 * range.max,
                1e3 * r.seconds[0]
            )
        };
        let fig5_4 = find("fig5-4")?;
        let fig2_4 = find("fig2-4")?;
        // The goal set for this problem when RHTA was built (docs/performance.md, "Task
        // assignment (RHTA)"): the Fig. 5-4 start in under 1 s on 2 cores, release build.
        let goal_met = if fig5_4.median_seconds() < 1.0 {
            "met"
        } else {
            "not met"
        };
        let mut report = vec![
            ReportRow::new(
                "RHTA m = 2 on scenarios/fig5-4.ron's start (8 vehicles, 26 targets, 5 \
                 obstacles, 4 SAM sites, timing)",
                "solved in the GUI of sec. 5.1.3; no time given",
                format!(
                    "{}; {} horizons, {} not proven optimal",
                    times(fig5_4),
                    fig5_4.horizons,
                    fig5_4.unproven
                ),
                format!(
                    "{setting}our goal for this problem is a full RHTA solve in under 1 s on 2 \
                     cores in a release build: {goal_met} (median)"
                ),
            )
            .with_verdict(Verdict::NoComparison),
            ReportRow::new(
                format!(
                    "RHTA m = 2 on scenarios/fig2-4.ron's start ({} vehicles, the {} targets \
                     known at the start)",
                    fig2_4.vehicles, fig2_4.targets
                ),
                "-",
                format!(
                    "{}; {} horizons, {} not proven optimal",
                    times(fig2_4),
                    fig2_4.horizons,
                    fig2_4.unproven
                ),
                format!(
                    "{setting}the same problem as fig2-2's replan 0 (the same 11 targets, not \
                     the 17 that the `rhta/plan_m2/fig2-4` benchmark knows at once; the same m = \
                     2 and options), whose assignment phase fig2-2.csv gives as a median over \
                     flights: the two differ by when they ran, not by what they solve. A single \
                     solve's time varies by a factor of several with the load other processes \
                     put on the 2 shared cores: the range here is over {} solves in a row",
                    fig2_4.seconds.len()
                ),
            ),
        ];
        for timing in [false, true] {
            let at_largest: Vec<&ScaleRow> = rows
                .iter()
                .filter(|r| r.is_random() && r.timing == timing && r.targets == largest.1)
                .collect();
            report.push(ReportRow::new(
                format!(
                    "RHTA m = 2, random {} vehicles x {} targets{}",
                    largest.0,
                    largest.1,
                    if timing {
                        ", kinds + windows + after"
                    } else {
                        ""
                    }
                ),
                "-",
                format!(
                    "median {:.1} ms over {} seed{} (one solve each), {} solves not proven \
                     optimal",
                    1e3 * median(at_largest.iter().map(|r| r.median_seconds()).collect()),
                    at_largest.len(),
                    if at_largest.len() == 1 { "" } else { "s" },
                    at_largest.iter().map(|r| r.unproven).sum::<usize>()
                ),
                format!(
                    "{setting}random instances are solved in parallel, one per core; {}",
                    if at_largest.iter().all(|r| r.time_limited == r.unproven) {
                        format!("a solve not proven optimal reached the {limit} horizon limit")
                    } else {
                        format!(
                            "a solve not proven optimal reached the {limit} horizon limit or \
                             fell back (HiGHS failed or found no choice in time)"
                        )
                    }
                ),
            ));
        }
        for (timing, name) in [(false, ""), (true, ", kinds + windows + after")] {
            let growth = family(timing);
            report.push(ReportRow::new(
                format!(
                    "RHTA m = 2 growth of the median solve time with the targets, random \
                     instances{name}, {} to {} targets ({seeds} seed{} a size; the key's fit)",
                    smallest.1,
                    largest.1,
                    if seeds == 1 { "" } else { "s" }
                ),
                "-",
                growth.describe()?,
                format!(
                    "{setting}least squares on log median time against log targets, as Fig. \
                     3-9's{}",
                    match growth.why(&limit) {
                        why if why.is_empty() => String::new(),
                        why => format!("; {why}"),
                    }
                ),
            ));
        }
        Ok(FigureOutput {
            svg,
            csv,
            rows: report,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::{ScaleGrowth, ScaleRow};

    fn row(targets: usize, seconds: f64, unproven: usize) -> ScaleRow {
        ScaleRow {
            instance: format!("random seed {targets}"),
            vehicles: targets / 3,
            targets,
            timing: true,
            seconds: vec![seconds],
            horizons: 3,
            unproven,
            time_limited: unproven,
        }
    }

    /// Times that grow as N^2 but for one instance cut at the limit, which lifts its size's
    /// median (of it and a proven one): both fits are given, the cut instance is counted with
    /// its size, and the jump it makes is named as such.
    /// Medians that fall somewhere: the rising step's share is of the rises alone, so it
    /// stays at most 100%.
    #[test]
    fn a_share_of_the_rise_ignores_steps_that_fall() {
        let rows = [row(6, 0.010, 0), row(9, 0.030, 0), row(12, 0.012, 0)];
        let growth = ScaleGrowth::of(&rows.iter().collect::<Vec<_>>(), &[6, 9, 12]);
        let why = growth.why("10 s");
        assert!(
            why.contains("from 6 to 9 targets as N^2.7")
                && why.contains("that step is 100% of the rise of log time from 6 to 12"),
            "{why}"
        );
    }

    #[test]
    fn a_cut_instance_is_counted_and_fitted_both_ways() {
        let sizes = [6, 9, 12, 15];
        let quadratic = |n: usize| 1e-3 * (n * n) as f64;
        let mut rows: Vec<ScaleRow> = sizes.iter().map(|&n| row(n, quadratic(n), 0)).collect();
        rows.push(row(15, 10.0, 1));
        let members: Vec<&ScaleRow> = rows.iter().collect();
        let growth = ScaleGrowth::of(&members, &sizes);
        assert_eq!(growth.unproven_sizes, [15]);
        assert_eq!(growth.proven.len(), 4);
        let describe = growth.describe().unwrap();
        assert!(
            describe.ends_with("without the 1 of 5 not proven optimal")
                && describe.contains("over every instance; N^2.00 +- 0.00"),
            "{describe}"
        );
        assert!(
            growth
                .legend()
                .unwrap()
                .contains("(N^2.0 without the 1 cut)")
        );
        let why = growth.why("10 s");
        assert!(
            why.contains("from 12 to 15 targets as N^")
                && why.contains("that step is 72% of the rise of log time from 6 to 15")
                && why.contains("summarises a jump")
                && why.contains("1 of 5 instances were not proven optimal (at 15 targets")
                && why.contains("stopped at the 10 s limit"),
            "{why}"
        );
        // Without the cut instance: one fit, no jump, nothing cut.
        rows.pop();
        let members: Vec<&ScaleRow> = rows.iter().collect();
        let growth = ScaleGrowth::of(&members, &sizes);
        assert!(
            growth
                .describe()
                .unwrap()
                .ends_with("; every instance proven optimal")
        );
        let why = growth.why("10 s");
        assert!(
            !why.contains("jump") && !why.contains("not proven"),
            "{why}"
        );
    }
}
