//! Sec. 3.7, the 250-node example: ARSP with alpha swept over [0, 50], its distinct paths
//! evaluated under 2000 realizations: Table 3.3, Fig. 3-12 (mean against variance of the
//! solutions) and Fig. 3-13 (the distribution of their costs). Computed once per process.

use std::sync::Arc;

use anyhow::{Result, anyhow};
use uavplan_robust_path::generators::{Thesis37Params, thesis_3_7};
use uavplan_robust_path::{
    CostDistribution, Path, PathStats, THESIS_SAMPLES, arsp, evaluate_paths, path_stats,
};

use super::per_mode::PerMode;
use super::statistics::Summary;
use super::table3_2::graphs;
use crate::{Context, Figure, FigureOutput, ReportRow, Verdict, chart, csv};

/// The alpha grid: [0, 50] in steps of 1/8, which holds the thesis's 1.125, 4.5 and 5.625.
const ALPHA_STEP: f64 = 0.125;
const ALPHA_MAX: f64 = 50.0;
/// The graph the figures show (see `Thesis37Params::thesis`: with this seed it behaves like
/// the thesis's).
const SHOWN_SEED: u64 = 1;

/// One row of the thesis's Table 3.3, as printed: alpha, mean, the mean's increase over the
/// nominal path (%), sd, and the sd's reduction (%, printed without a sign); the nominal row
/// prints no percentages.
struct ThesisRow {
    alpha: f64,
    mean: f64,
    mean_increase: &'static str,
    sd: f64,
    sd_reduction: &'static str,
}

/// Table 3.3 of the thesis, its printed numbers quoted rather than recomputed (recomputed
/// from the rounded means and sds, the sd reductions would read 17.07, 56.07 and 83.33).
const THESIS_TABLE_3_3: [ThesisRow; 4] = [
    ThesisRow {
        alpha: 0.0,
        mean: 2.9735,
        mean_increase: "",
        sd: 0.2297,
        sd_reduction: "",
    },
    ThesisRow {
        alpha: 1.125,
        mean: 2.9756,
        mean_increase: "0.07",
        sd: 0.1905,
        sd_reduction: "17.06",
    },
    ThesisRow {
        alpha: 4.5,
        mean: 3.0680,
        mean_increase: "3.18",
        sd: 0.1009,
        sd_reduction: "56.06",
    },
    ThesisRow {
        alpha: 5.625,
        mean: 3.1144,
        mean_increase: "4.74",
        sd: 0.0383,
        sd_reduction: "83.31",
    },
];

impl ThesisRow {
    /// The report cell, in our signs: "alpha 1.125: mean 2.9756 (+0.07%), sd 0.1905
    /// (-17.06%)".
    fn describe(&self) -> String {
        if self.mean_increase.is_empty() {
            format!(
                "alpha {}: mean {:.4}, sd {:.4} (the nominal path; the table prints the sd \
                 reductions without a sign)",
                self.alpha, self.mean, self.sd
            )
        } else {
            format!(
                "alpha {}: mean {:.4} (+{}%), sd {:.4} (-{}%)",
                self.alpha, self.mean, self.mean_increase, self.sd, self.sd_reduction
            )
        }
    }
}

/// One distinct ARSP path of the sweep.
#[derive(Clone, Debug)]
struct Solution {
    /// The least alpha of the grid that gives it.
    alpha: f64,
    path: Path,
    stats: PathStats,
    cost: CostDistribution,
}

/// The sweep on one graph.
#[derive(Debug)]
struct Sweep {
    seed: u64,
    solutions: Vec<Solution>,
}

impl Sweep {
    /// `100 (last - first) / first` of the exact mean and sd (the sums of the arcs' moments).
    fn last_change(&self) -> (f64, f64) {
        let (first, last) = (
            &self.solutions[0].stats,
            &self.solutions[self.solutions.len() - 1].stats,
        );
        (
            percent_change(last.mean, first.mean),
            percent_change(last.sigma(), first.sigma()),
        )
    }
}

/// `100 (x - base) / base`.
fn percent_change(x: f64, base: f64) -> f64 {
    100.0 * (x - base) / base
}

/// The standard error, in percent of the nominal Monte Carlo mean, of the Monte Carlo change
/// of the mean from `nominal` to `other`: the realizations pair up (every path sees the same
/// ones), so it is that of the mean of the paired differences.
fn paired_mean_change_error(nominal: &CostDistribution, other: &CostDistribution) -> f64 {
    let differences: Vec<f64> = other
        .costs
        .iter()
        .zip(&nominal.costs)
        .map(|(o, n)| o - n)
        .collect();
    let count = differences.len();
    if count < 2 {
        return f64::NAN;
    }
    let summary = Summary::of(&differences);
    100.0 * summary.sd / (count as f64).sqrt() / nominal.mean
}

/// The distinct paths, in order of alpha, of ARSP over `alphas` (consecutive repeats merged).
fn distinct_paths(
    alphas: &[f64],
    mut plan: impl FnMut(f64) -> Result<Path>,
) -> Result<Vec<(f64, Path)>> {
    let mut out: Vec<(f64, Path)> = Vec::new();
    for &alpha in alphas {
        let path = plan(alpha)?;
        if out.last().is_none_or(|(_, last)| *last != path) {
            out.push((alpha, path));
        }
    }
    Ok(out)
}

fn sweep(seed: u64, samples: usize) -> Result<Sweep> {
    let problem = thesis_3_7(&Thesis37Params::thesis(seed))?;
    let (graph, origin, goal) = (problem.graph(), problem.origin(), problem.goal());
    let steps = (ALPHA_MAX / ALPHA_STEP).round() as usize;
    let alphas: Vec<f64> = (0..=steps).map(|k| k as f64 * ALPHA_STEP).collect();
    let found = distinct_paths(&alphas, |alpha| {
        arsp(graph, goal, alpha)?
            .path_from(origin)
            .ok_or_else(|| anyhow!("sec. 3.7 graph, seed {seed}: no path"))
    })?;
    let paths: Vec<Path> = found.iter().map(|(_, p)| p.clone()).collect();
    let costs = evaluate_paths(graph, &paths, samples, seed)?;
    let solutions = found
        .into_iter()
        .zip(costs)
        .map(|((alpha, path), cost)| Solution {
            alpha,
            stats: path_stats(graph, &path),
            path,
            cost,
        })
        .collect();
    Ok(Sweep { seed, solutions })
}

/// The sweeps of this mode: the shown graph first, then the others of the spread.
fn sweeps(quick: bool) -> Result<Arc<Vec<Sweep>>> {
    static SWEEPS: PerMode<Vec<Sweep>> = PerMode::new("sweep");
    SWEEPS.get_or_compute(quick, || {
        let (graphs, samples) = if quick {
            (2, 500)
        } else {
            (32, THESIS_SAMPLES)
        };
        (0..graphs)
            .map(|k| sweep(SHOWN_SEED + k as u64, samples))
            .collect()
    })
}

fn quick_note(ctx: &Context) -> &'static str {
    if ctx.quick {
        "quick run: 500 realizations, 2 graphs; "
    } else {
        ""
    }
}

/// Table 3.3.
pub(crate) struct Table3_3;
/// Fig. 3-12.
pub(crate) struct Fig3_12;
/// Fig. 3-13.
pub(crate) struct Fig3_13;

impl Figure for Table3_3 {
    fn id(&self) -> &'static str {
        "table3-3"
    }

    fn title(&self) -> &'static str {
        "Table 3.3: distinct ARSP paths for alpha in [0, 50] on the 250-node graph of sec. 3.7"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let all = sweeps(ctx.quick)?;
        let shown = &all[0];
        let (base, base_mc) = (&shown.solutions[0].stats, &shown.solutions[0].cost);
        let change = percent_change;
        // The nominal path is the baseline, all zeros: the chart shows the robust ones.
        let robust = &shown.solutions[1..];
        let labels: Vec<String> = robust
            .iter()
            .map(|s| format!("alpha = {}", s.alpha))
            .collect();
        let bars = |f: &dyn Fn(&Solution) -> f64| robust.iter().map(f).collect::<Vec<_>>();
        let svg = if robust.is_empty() {
            chart::grouped_bar_chart(
                &format!(
                    "{} (seed {}): only the nominal path",
                    self.title(),
                    shown.seed
                ),
                &["alpha = 0"],
                &[("change", vec![0.0])],
                "change from the nominal path (%)",
            )?
        } else {
            chart::grouped_bar_chart(
                &format!("{} (seed {})", self.title(), shown.seed),
                &labels,
                &[
                    (
                        "mean change, exact",
                        bars(&|s| change(s.stats.mean, base.mean)),
                    ),
                    (
                        "mean change, Monte Carlo",
                        bars(&|s| change(s.cost.mean, base_mc.mean)),
                    ),
                    (
                        "sd change, exact",
                        bars(&|s| change(s.stats.sigma(), base.sigma())),
                    ),
                    (
                        "sd change, Monte Carlo",
                        bars(&|s| change(s.cost.sd, base_mc.sd)),
                    ),
                ],
                "change from the nominal path, alpha = 0 (%)",
            )?
        };
        let mut lines = Vec::new();
        for sweep in all.iter() {
            let (base, base_mc) = (&sweep.solutions[0].stats, &sweep.solutions[0].cost);
            for s in &sweep.solutions {
                lines.push(vec![
                    sweep.seed.to_string(),
                    s.alpha.to_string(),
                    s.path.len().to_string(),
                    format!("{:.4}", s.cost.mean),
                    format!("{:.3}", change(s.cost.mean, base_mc.mean)),
                    format!("{:.3}", paired_mean_change_error(base_mc, &s.cost)),
                    format!("{:.4}", s.cost.sd),
                    format!("{:.3}", change(s.cost.sd, base_mc.sd)),
                    format!("{:.4}", s.stats.mean),
                    format!("{:.3}", change(s.stats.mean, base.mean)),
                    format!("{:.4}", s.stats.sigma()),
                    format!("{:.3}", change(s.stats.sigma(), base.sigma())),
                ]);
            }
        }
        let csv = csv::to_string(
            &[
                "seed",
                "alpha",
                "path_arcs",
                "mc_mean",
                "mc_mean_change_percent",
                "mc_mean_change_standard_error_percent",
                "mc_sd",
                "mc_sd_change_percent",
                "exact_mean",
                "exact_mean_change_percent",
                "exact_sigma",
                "exact_sigma_change_percent",
            ],
            lines,
        );
        let note = quick_note(ctx);
        let samples = base_mc.costs.len();
        let mut rows = vec![
            ReportRow::new(
                format!(
                    "Table 3.3 distinct paths for alpha in [0, 50], seed {}",
                    shown.seed
                ),
                "4 (alpha 0, 1.125, 4.5, 5.625)",
                format!(
                    "{} (alpha {})",
                    shown.solutions.len(),
                    shown
                        .solutions
                        .iter()
                        .map(|s| s.alpha.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                format!(
                    "{note}the thesis's graph and regions are only drawn (Fig. 3-11); ours are \
                 generated with the thesis's numbers (250 nodes, means 0.19 -+ 0.0285, sigma \
                 0.0089, ten times on uncertain arcs) and our own layout of arcs and regions, \
                 so the alphas of the switches differ"
                ),
            )
            // On our own graph only the count of distinct paths compares.
            .differs_if(shown.solutions.len() != THESIS_TABLE_3_3.len()),
        ];
        for (k, s) in shown.solutions.iter().enumerate() {
            let thesis = THESIS_TABLE_3_3
                .get(k)
                .map_or("-".to_owned(), ThesisRow::describe);
            let mc_change = change(s.cost.mean, base_mc.mean);
            let exact_change = change(s.stats.mean, base.mean);
            let ours = if k == 0 {
                format!(
                    "alpha {}: mean {:.4}, sd {:.4} (exact); Monte Carlo {:.4}, {:.4}",
                    s.alpha,
                    s.stats.mean,
                    s.stats.sigma(),
                    s.cost.mean,
                    s.cost.sd
                )
            } else {
                format!(
                    "alpha {}: mean {:.4} ({exact_change:+.2}%), sd {:.4} ({:+.2}%) (exact); \
                     Monte Carlo {:.4} ({mc_change:+.2}%), {:.4} ({:+.2}%)",
                    s.alpha,
                    s.stats.mean,
                    s.stats.sigma(),
                    change(s.stats.sigma(), base.sigma()),
                    s.cost.mean,
                    s.cost.sd,
                    change(s.cost.sd, base_mc.sd)
                )
            };
            let why = if k == 0 {
                format!(
                    "{note}exact: the sums of the arcs' means and variances; the thesis prints \
                     Monte Carlo values of 2000 realizations; ours after \"Monte Carlo\" are of \
                     {samples}"
                )
            } else {
                let error = paired_mean_change_error(base_mc, &s.cost);
                let within = (mc_change - exact_change).abs() <= 2.0 * error;
                format!(
                    "{note}the Monte Carlo change of the mean, {mc_change:+.2}% +- {error:.2} \
                     (paired standard error), is {} of the exact {exact_change:+.2}%",
                    if within {
                        "within noise"
                    } else {
                        "more than two standard errors away"
                    }
                )
            };
            // Another graph (the thesis's is only drawn): the same kind of table, not the
            // same numbers.
            rows.push(
                ReportRow::new(format!("Table 3.3 solution {}", k + 1), thesis, ours, why)
                    .with_verdict(Verdict::NoComparison),
            );
        }
        let counts: Vec<f64> = all.iter().map(|s| s.solutions.len() as f64).collect();
        let count_summary = Summary::of(&counts);
        let means: Vec<f64> = all.iter().map(|s| s.last_change().0).collect();
        let sds: Vec<f64> = all.iter().map(|s| s.last_change().1).collect();
        let last = &THESIS_TABLE_3_3[THESIS_TABLE_3_3.len() - 1];
        rows.push(ReportRow::new(
            format!(
                "Sec. 3.7 over {} from our generator: distinct paths; last path's mean and sd change (exact)",
                graphs(all.len())
            ),
            format!(
                "one graph: {} paths, +{}% mean, -{}% sd",
                THESIS_TABLE_3_3.len(),
                last.mean_increase,
                last.sd_reduction
            ),
            format!(
                "paths {:.1} +- {:.1} [{:.0}, {:.0}] (n = {}); mean {}; sd {}",
                count_summary.mean,
                count_summary.sd,
                count_summary.min,
                count_summary.max,
                count_summary.count,
                Summary::of(&means).describe(2, "%"),
                Summary::of(&sds).describe(2, "%")
            ),
            format!(
                "{note}beyond the thesis: the same generator with other seeds; the thesis's graph taken \
                 as one draw of it, each of its three numbers within our graphs' range agrees"
            ),
        )
        .differs_if({
            let within = |x: f64, values: &[f64]| {
                let range = Summary::of(values);
                (range.min..=range.max).contains(&x)
            };
            let number = |text: &str| text.parse::<f64>().unwrap_or(f64::NAN);
            !(within(THESIS_TABLE_3_3.len() as f64, &counts)
                && within(number(last.mean_increase), &means)
                && within(-number(last.sd_reduction), &sds))
        }));
        Ok(FigureOutput { svg, csv, rows })
    }
}

impl Figure for Fig3_12 {
    fn id(&self) -> &'static str {
        "fig3-12"
    }

    fn title(&self) -> &'static str {
        "Fig. 3-12: mean against variance of the ARSP solutions, alpha in [0, 50] (sec. 3.7)"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let all = sweeps(ctx.quick)?;
        let shown = &all[0];
        let points =
            |f: fn(&Solution) -> (f64, f64)| shown.solutions.iter().map(f).collect::<Vec<_>>();
        let svg = chart::line_chart(
            &format!("{} (seed {})", self.title(), shown.seed),
            "variance of path cost",
            "mean path cost",
            &[
                (
                    "exact (sum of arc moments)",
                    points(|s| (s.stats.variance, s.stats.mean)),
                ),
                ("Monte Carlo", points(|s| (s.cost.sd.powi(2), s.cost.mean))),
            ],
        )?;
        let csv = csv::to_string(
            &[
                "alpha",
                "exact_mean",
                "exact_variance",
                "mc_mean",
                "mc_variance",
            ],
            shown.solutions.iter().map(|s| {
                vec![
                    s.alpha.to_string(),
                    format!("{:.5}", s.stats.mean),
                    format!("{:.6}", s.stats.variance),
                    format!("{:.5}", s.cost.mean),
                    format!("{:.6}", s.cost.sd.powi(2)),
                ]
            }),
        );
        // Along the sweep the mean should rise and the variance fall (sec. 3.7).
        let monotone = shown.solutions.windows(2).all(|w| {
            w[1].stats.mean >= w[0].stats.mean && w[1].stats.variance <= w[0].stats.variance
        });
        let rows = vec![
            ReportRow::new(
                "Fig. 3-12 mean against variance along the sweep",
                "4 solutions; variance falls as the mean rises",
                format!(
                    "{} solutions; {}",
                    shown.solutions.len(),
                    if monotone {
                        "variance falls as the mean rises"
                    } else {
                        "NOT monotone"
                    }
                ),
                quick_note(ctx),
            )
            .differs_if(!monotone),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}

impl Figure for Fig3_13 {
    fn id(&self) -> &'static str {
        "fig3-13"
    }

    fn title(&self) -> &'static str {
        "Fig. 3-13: cost distribution of the ARSP solutions over the realizations (sec. 3.7)"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        const BINS: usize = 40;
        let all = sweeps(ctx.quick)?;
        let shown = &all[0];
        let lower = shown
            .solutions
            .iter()
            .map(|s| s.cost.min)
            .fold(f64::INFINITY, f64::min);
        let upper = shown
            .solutions
            .iter()
            .map(|s| s.cost.max)
            .fold(f64::NEG_INFINITY, f64::max);
        let histograms: Vec<_> = shown
            .solutions
            .iter()
            .map(|s| s.cost.histogram_over(BINS, lower, upper))
            .collect();
        let width = (upper - lower) / BINS as f64;
        let centre = |bin: usize| lower + (bin as f64 + 0.5) * width;
        let series: Vec<(String, Vec<(f64, f64)>)> = shown
            .solutions
            .iter()
            .zip(&histograms)
            .map(|(s, h)| {
                (
                    format!("alpha = {}", s.alpha),
                    h.counts
                        .iter()
                        .enumerate()
                        .map(|(bin, &count)| (centre(bin), count as f64))
                        .collect(),
                )
            })
            .collect();
        let svg = chart::line_chart(
            &format!("{} (seed {})", self.title(), shown.seed),
            "path cost",
            "realizations per bin",
            &series,
        )?;
        let mut headers = vec!["bin_centre".to_owned()];
        headers.extend(shown.solutions.iter().map(|s| format!("alpha_{}", s.alpha)));
        let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
        let csv = csv::to_string(
            &header_refs,
            (0..BINS).map(|bin| {
                let mut line = vec![format!("{:.4}", centre(bin))];
                line.extend(histograms.iter().map(|h| h.counts[bin].to_string()));
                line
            }),
        );
        let (first, last) = (
            &shown.solutions[0].cost,
            &shown.solutions[shown.solutions.len() - 1].cost,
        );
        let rows = vec![
            ReportRow::new(
                "Fig. 3-13 worst realization, nominal against most robust path",
                "the robust path is protected against the worst case",
                format!(
                    "nominal max {:.3}, robust max {:.3} (95th percentile {:.3} against {:.3})",
                    first.max,
                    last.max,
                    first.quantile(0.95),
                    last.quantile(0.95)
                ),
                quick_note(ctx),
            )
            // Protected: its worst and its 95th percentile below the nominal's, over the same
            // realizations.
            .differs_if(!(last.max < first.max && last.quantile(0.95) < first.quantile(0.95))),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use uavplan_robust_path::UncertainGraph;

    #[test]
    fn consecutive_repeats_are_merged() {
        let graph = UncertainGraph::from_intervals(
            3,
            false,
            &[(0, 1, 1.0, 1.0), (1, 2, 1.0, 1.0), (0, 2, 3.0, 3.0)],
        )
        .unwrap();
        let short = Path::from_nodes(&graph, vec![0, 1, 2]).unwrap();
        let long = Path::from_nodes(&graph, vec![0, 2]).unwrap();
        let plan = |alpha: f64| {
            Ok(if alpha < 2.0 {
                short.clone()
            } else {
                long.clone()
            })
        };
        let found = distinct_paths(&[0.0, 1.0, 2.0, 3.0], plan).unwrap();
        assert_eq!(found.len(), 2);
        assert_eq!((found[0].0, found[1].0), (0.0, 2.0));
        assert_eq!(found[1].1, long);
    }
}
