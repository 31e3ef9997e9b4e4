//! The task assignment's two studies (issue 4; thesis sec. 1.1.2 chooses m = 2 without a
//! table): `rhta-horizon`, RHTA's score loss against the exact baseline and its solve time
//! for m = 1..4 on random instances, and `rhta-scale`, RHTA's solve time against the
//! problem's size up to the Fig. 5-4 scenario.

use std::time::{Duration, Instant};

use anyhow::{Context as _, Result, ensure};
use rayon::prelude::*;
use uavplan_mission::{MissionOptions, start_assignment_problem};
use uavplan_rhta::{
    Assignment, Problem, RandomInstanceParams, RhtaOptions, SolveStatus, exact, plan,
    random_instance,
};

use super::fig2_mission::load_scenario;
use super::statistics::{mean, median};
use crate::{Context, Figure, FigureOutput, ReportRow, chart, csv};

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

/// `f` and its wall-clock seconds.
fn timed<T>(f: impl FnOnce() -> Result<T>) -> Result<(T, f64)> {
    let start = Instant::now();
    let value = f()?;
    Ok((value, start.elapsed().as_secs_f64()))
}

/// `rhta-horizon`.
pub(crate) struct RhtaHorizon;

/// One instance of the horizon study: the exact score and time, and per horizon the loss
/// (percent of the exact score) and the time.
struct HorizonRow {
    seed: u64,
    exact_score: f64,
    exact_seconds: f64,
    loss_percent: Vec<f64>,
    seconds: Vec<f64>,
    unproven: usize,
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
        // vehicle) to seconds in an unoptimised build.
        let (instances, vehicles, targets) = if ctx.quick { (3, 4, 8) } else { (20, 5, 12) };
        let exact_options = RhtaOptions {
            time_limit: Some(Duration::from_secs(600)),
            ..RhtaOptions::default()
        };
        let rows: Vec<HorizonRow> = (0..instances)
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
                let mut row = HorizonRow {
                    seed,
                    exact_score: best.score,
                    exact_seconds,
                    loss_percent: Vec::new(),
                    seconds: Vec::new(),
                    unproven: unproven(&best),
                };
                for m in HORIZONS {
                    let (assignment, seconds) =
                        timed(|| Ok(plan(&problem, &RhtaOptions::with_horizon(m))?))?;
                    row.unproven += unproven(&assignment);
                    row.loss_percent
                        .push(100.0 * (best.score - assignment.score) / best.score);
                    row.seconds.push(seconds);
                }
                Ok(row)
            })
            .collect::<Result<_>>()?;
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
        // Loss bars, with each horizon's median solve time in its label.
        let labels: Vec<String> = HORIZONS
            .iter()
            .zip(&times)
            .map(|(m, t)| format!("m = {m} ({:.0} ms)", 1e3 * median(t.clone())))
            .collect();
        let svg = chart::grouped_bar_chart(
            self.title(),
            &labels,
            &[
                (
                    "mean",
                    losses.iter().map(|l| mean(l.iter().copied())).collect(),
                ),
                (
                    "worst",
                    losses
                        .iter()
                        .map(|l| l.iter().copied().fold(0.0, f64::max))
                        .collect(),
                ),
            ],
            "score loss against the exact assignment (%)",
        )?;
        let mut headers = vec!["seed".to_owned(), "exact_score".into(), "exact_s".into()];
        for m in HORIZONS {
            headers.push(format!("loss_pct_m{m}"));
            headers.push(format!("seconds_m{m}"));
        }
        let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
        let csv = csv::to_string(
            &header_refs,
            rows.iter().map(|r| {
                let mut cells = vec![
                    r.seed.to_string(),
                    format!("{:.4}", r.exact_score),
                    format!("{:.4}", r.exact_seconds),
                ];
                for k in 0..HORIZONS.len() {
                    cells.push(format!("{:.4}", r.loss_percent[k]));
                    cells.push(format!("{:.5}", r.seconds[k]));
                }
                cells
            }),
        );
        let quick = if ctx.quick {
            format!(
                "quick run: {instances} instances of {vehicles} vehicles and {targets} targets, \
                 unoptimised build; "
            )
        } else {
            String::new()
        };
        let mut report = Vec::new();
        for (k, m) in HORIZONS.iter().enumerate() {
            report.push(ReportRow::new(
                format!(
                    "RHTA m = {m}: score loss vs exact, {instances} random instances \
                     ({vehicles} vehicles, {targets} targets, 5 obstacles)"
                ),
                if *m == 2 {
                    "m = 2 recommended (sec. 1.1.2), no table"
                } else {
                    "-"
                },
                format!(
                    "mean {:.2}%, worst {:.2}%, median solve {:.1} ms",
                    mean(losses[k].iter().copied()),
                    losses[k].iter().copied().fold(0.0, f64::max),
                    1e3 * median(times[k].clone())
                ),
                format!("{quick}every solve proven optimal; the thesis gives no numbers"),
            ));
        }
        report.push(ReportRow::new(
            format!("Exact baseline solve time, {instances} instances"),
            "-",
            format!(
                "median {:.2} s, max {:.2} s",
                median(rows.iter().map(|r| r.exact_seconds).collect()),
                rows.iter().map(|r| r.exact_seconds).fold(0.0, f64::max)
            ),
            format!("{quick}one MILP over every target set of every vehicle"),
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

/// One solve of the scale study.
struct ScaleRow {
    instance: String,
    vehicles: usize,
    targets: usize,
    timing: bool,
    seconds: f64,
    horizons: usize,
    unproven: usize,
}

/// RHTA at m = 2 on `problem`, timed.
fn scale_row(instance: String, problem: &Problem, timing: bool) -> Result<ScaleRow> {
    let (assignment, seconds) = timed(|| Ok(plan(problem, &RhtaOptions::default())?))?;
    Ok(ScaleRow {
        instance,
        vehicles: problem.vehicles().len(),
        targets: problem.targets().len(),
        timing,
        seconds,
        horizons: assignment.solves.len(),
        unproven: unproven(&assignment),
    })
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
        "RHTA (m = 2) solve time against problem size, up to the Fig. 5-4 scenario"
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
                scale_row(format!("random seed {seed}"), &problem, timing)
            })
            .collect::<Result<_>>()?;
        for name in ["fig2-4", "fig5-4"] {
            rows.push(scale_row(name.to_owned(), &scenario_problem(name)?, true)?);
        }
        let family = |timing: bool| -> Vec<(f64, f64)> {
            sizes
                .iter()
                .map(|&(_, t)| {
                    let seconds: Vec<f64> = rows
                        .iter()
                        .filter(|r| r.timing == timing && r.targets == t && r.instance != "fig5-4")
                        .filter(|r| r.instance.starts_with("random"))
                        .map(|r| r.seconds)
                        .collect();
                    (t as f64, 1e3 * median(seconds))
                })
                .collect()
        };
        let shipped: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| !r.instance.starts_with("random"))
            .map(|r| (r.targets as f64, 1e3 * r.seconds))
            .collect();
        let svg = chart::line_chart(
            self.title(),
            "targets (vehicles = targets / 3, up to 8)",
            "solve time (ms), median",
            &[
                ("random, no timing", family(false)),
                ("random, kinds + windows + after", family(true)),
                ("shipped scenarios (fig2-4, fig5-4)", shipped),
            ],
        )?;
        let csv = csv::to_string(
            &[
                "instance", "vehicles", "targets", "timing", "seconds", "horizons", "unproven",
            ],
            rows.iter().map(|r| {
                vec![
                    r.instance.clone(),
                    r.vehicles.to_string(),
                    r.targets.to_string(),
                    r.timing.to_string(),
                    format!("{:.5}", r.seconds),
                    r.horizons.to_string(),
                    r.unproven.to_string(),
                ]
            }),
        );
        let quick = if ctx.quick {
            "quick run: sizes up to 4 x 12, one seed, unoptimised build; "
        } else {
            ""
        };
        let fig5_4 = rows
            .iter()
            .find(|r| r.instance == "fig5-4")
            .expect("fig5-4 is always run");
        let largest = sizes.last().expect("at least one size").1;
        let mut report = vec![ReportRow::new(
            "RHTA m = 2 on scenarios/fig5-4.ron (8 vehicles, 26 targets, 5 obstacles, 4 SAM \
             sites, timing)",
            "solved in the GUI of sec. 5.1.3; no time given",
            format!(
                "{:.2} s over {} horizons, {} not proven optimal",
                fig5_4.seconds, fig5_4.horizons, fig5_4.unproven
            ),
            format!("{quick}goal of issue 4: under 1 s on 2 cores (release build)"),
        )];
        for timing in [false, true] {
            let at_largest: Vec<&ScaleRow> = rows
                .iter()
                .filter(|r| {
                    r.instance.starts_with("random") && r.timing == timing && r.targets == largest
                })
                .collect();
            report.push(ReportRow::new(
                format!(
                    "RHTA m = 2, random {} targets{}",
                    largest,
                    if timing {
                        ", kinds + windows + after"
                    } else {
                        ""
                    }
                ),
                "-",
                format!(
                    "median {:.1} ms over {} seeds, {} solves not proven optimal",
                    1e3 * median(at_largest.iter().map(|r| r.seconds).collect()),
                    at_largest.len(),
                    at_largest.iter().map(|r| r.unproven).sum::<usize>()
                ),
                format!("{quick}a solve not proven optimal reached the 10 s horizon limit"),
            ));
        }
        Ok(FigureOutput {
            svg,
            csv,
            rows: report,
        })
    }
}
