//! Fig. 3-9 (sec. 3.6.3): planning time of the four planners against graph size (the thesis
//! plots the mean; we take the median over graphs), from the shared experiment of
//! [`super::table3_2`], and the growth exponent of each fitted by least squares on log time
//! against log size, with its standard error; each curve drawn beside a guide of the growth
//! the thesis fitted (N^2, N^2, N^5, N^6) from the curve's first point.

use anyhow::{Result, ensure};

use super::statistics::median;
use super::table3_2::{Experiment, GraphRun, Planner, experiment};
use crate::chart::{LineChart, Series, Style, palette};
use crate::{Context, Figure, FigureOutput, ReportRow, csv};

/// Fig. 3-9.
pub(crate) struct Fig3_9;

/// The exponent `k` of `t = a N^k` fitted by least squares on `(ln N, ln t)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct GrowthFit {
    pub(crate) exponent: f64,
    /// The slope's standard error from the residuals; None from two sizes, which any line
    /// fits exactly.
    pub(crate) standard_error: Option<f64>,
    /// How many sizes the fit saw.
    pub(crate) sizes: usize,
}

impl GrowthFit {
    /// Whether the exponent is within two standard errors of 0: the time does not grow
    /// measurably with the size.
    pub(crate) fn nearly_constant(&self) -> bool {
        self.standard_error
            .is_some_and(|error| self.exponent.abs() <= 2.0 * error)
    }

    /// The report cell: "N^1.33 +- 0.05", "nearly constant (N^0.12 +- 0.30)", or
    /// "N^2.02 (2 sizes only, no error estimate)".
    pub(crate) fn describe(&self) -> String {
        match self.standard_error {
            None => format!(
                "N^{:.2} ({} sizes only, no error estimate)",
                self.exponent, self.sizes
            ),
            Some(error) if self.nearly_constant() => {
                format!("nearly constant (N^{:.2} +- {error:.2})", self.exponent)
            }
            Some(error) => format!("N^{:.2} +- {error:.2}", self.exponent),
        }
    }

    /// The legend's short form: "N^1.3", "nearly constant", "N^2.0 (2 sizes)".
    pub(crate) fn legend(&self) -> String {
        if self.nearly_constant() {
            "nearly constant".to_owned()
        } else if self.standard_error.is_none() {
            format!("N^{:.1} ({} sizes)", self.exponent, self.sizes)
        } else {
            format!("N^{:.1}", self.exponent)
        }
    }
}

/// Fits `t = a N^k` to `points` (size, time).
///
/// Fails on fewer than two distinct sizes or a size or time that is not positive.
pub(crate) fn growth_fit(points: &[(f64, f64)]) -> Result<GrowthFit> {
    ensure!(
        points.iter().all(|&(n, t)| n > 0.0 && t > 0.0),
        "growth fit: sizes and times must be positive"
    );
    let logs: Vec<(f64, f64)> = points.iter().map(|&(n, t)| (n.ln(), t.ln())).collect();
    let count = logs.len() as f64;
    let mean_x = logs.iter().map(|p| p.0).sum::<f64>() / count;
    let mean_y = logs.iter().map(|p| p.1).sum::<f64>() / count;
    let sxx: f64 = logs.iter().map(|p| (p.0 - mean_x).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|p| (p.0 - mean_x) * (p.1 - mean_y)).sum();
    ensure!(sxx > 0.0, "growth fit: needs at least two distinct sizes");
    let exponent = sxy / sxx;
    let standard_error = (logs.len() > 2).then(|| {
        let residuals: f64 = logs
            .iter()
            .map(|p| (p.1 - mean_y - exponent * (p.0 - mean_x)).powi(2))
            .sum();
        (residuals / (count - 2.0) / sxx).sqrt()
    });
    Ok(GrowthFit {
        exponent,
        standard_error,
        sizes: logs.len(),
    })
}

/// The thesis's growth `t = a N^exponent` through the first of `points` (size, time), at each
/// of their sizes: the guide a measured curve is read against on a log-log chart, where it is
/// a straight line of slope `exponent`.
fn thesis_guide(points: &[(f64, f64)], exponent: f64) -> Vec<(f64, f64)> {
    let Some(&(first_size, first_time)) = points.first() else {
        return Vec::new();
    };
    points
        .iter()
        .map(|&(size, _)| (size, first_time * (size / first_size).powf(exponent)))
        .collect()
}

/// Which curve of Fig. 3-9: a planner, or the unpruned Bertsimas-Sim timed beside them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Curve {
    Planner(Planner),
    BertsimasSimEveryD,
}

impl Curve {
    const ALL: [Curve; 5] = [
        Curve::Planner(Planner::Nominal),
        Curve::Planner(Planner::Arsp),
        Curve::Planner(Planner::Rdsp),
        Curve::Planner(Planner::BertsimasSim),
        Curve::BertsimasSimEveryD,
    ];

    fn name(self) -> &'static str {
        match self {
            Curve::Planner(Planner::BertsimasSim) => "Bertsimas-Sim (pruned)",
            Curve::Planner(planner) => planner.name(),
            Curve::BertsimasSimEveryD => "Bertsimas-Sim (every d)",
        }
    }

    /// The exponent the thesis fitted (sec. 3.6.3).
    fn thesis_exponent(self) -> f64 {
        match self {
            Curve::Planner(Planner::Nominal | Planner::Arsp) => 2.0,
            Curve::Planner(Planner::Rdsp) => 5.0,
            Curve::Planner(Planner::BertsimasSim) | Curve::BertsimasSimEveryD => 6.0,
        }
    }

    /// Seconds of one run on one graph; None where it did not run.
    fn seconds(self, run: &GraphRun) -> Option<f64> {
        match self {
            Curve::Planner(planner) => run.outcomes.get(&planner).map(|o| o.seconds),
            Curve::BertsimasSimEveryD => Some(run.bertsimas_sim_full_seconds),
        }
    }

    /// Nominal subproblems solved on one graph, for the two Bertsimas-Sim curves.
    fn subproblems(self, run: &GraphRun) -> Option<usize> {
        match self {
            Curve::Planner(Planner::BertsimasSim) => Some(run.bertsimas_sim_subproblems.0),
            Curve::BertsimasSimEveryD => Some(run.bertsimas_sim_subproblems.1),
            Curve::Planner(_) => None,
        }
    }
}

/// One point of a curve: the medians over the graphs of one size.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Point {
    nodes: usize,
    seconds: f64,
    subproblems: Option<f64>,
}

/// The points of `curve`, one per size it ran at. The median over graphs: one graph's run
/// caught by load from other processes must not bend the curve.
fn points(experiment: &Experiment, curve: Curve) -> Vec<Point> {
    experiment
        .sizes
        .iter()
        .filter_map(|&nodes| {
            let runs = experiment.of_size(nodes);
            let seconds: Vec<f64> = runs.iter().filter_map(|r| curve.seconds(r)).collect();
            if seconds.is_empty() {
                return None;
            }
            let subproblems: Vec<f64> = runs
                .iter()
                .filter_map(|r| curve.subproblems(r))
                .map(|count| count as f64)
                .collect();
            Some(Point {
                nodes,
                seconds: median(seconds),
                subproblems: (!subproblems.is_empty()).then(|| median(subproblems)),
            })
        })
        .collect()
}

impl Figure for Fig3_9 {
    fn id(&self) -> &'static str {
        "fig3-9"
    }

    fn title(&self) -> &'static str {
        "Fig. 3-9: planning time of the four planners against graph size (log-log, median over graphs)"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let experiment = experiment(ctx.quick)?;
        let curves: Vec<(Curve, Vec<Point>)> = Curve::ALL
            .iter()
            .map(|&curve| (curve, points(&experiment, curve)))
            .collect();
        // Log-log: a power law t = a N^k is a straight line of slope k, given in the legend;
        // beside each curve, dashed in its colour, the thesis's growth from its first point.
        // The legend goes below: each curve on the left, its guide on the right.
        let mut chart = LineChart::new(
            self.title(),
            "graph size N (nodes)",
            "planning time (ms), median over graphs",
        )
        .log_x()
        .log_y()
        .legend_below();
        let mut lines = Vec::new();
        let mut rows = Vec::new();
        let note = experiment.quick_note();
        let in_ms = |points: &[(f64, f64)]| points.iter().map(|&(n, t)| (n, 1e3 * t)).collect();
        for (index, (curve, points)) in curves.iter().enumerate() {
            let xy: Vec<(f64, f64)> = points.iter().map(|p| (p.nodes as f64, p.seconds)).collect();
            let fit = growth_fit(&xy)?;
            let guide = thesis_guide(&xy, curve.thesis_exponent());
            chart = chart
                .series(
                    Series::new(format!("{}: {}", curve.name(), fit.legend()), in_ms(&xy))
                        .colour(palette(index)),
                )
                .series(
                    Series::new(
                        format!(
                            "thesis: N^{}, from our first point",
                            curve.thesis_exponent()
                        ),
                        in_ms(&guide),
                    )
                    .style(Style::Dashed)
                    .colour(palette(index))
                    .width(1),
                );
            for (point, &(_, guide_seconds)) in points.iter().zip(&guide) {
                lines.push(vec![
                    curve.name().to_owned(),
                    point.nodes.to_string(),
                    format!("{:.3e}", point.seconds),
                    point
                        .subproblems
                        .map_or(String::new(), |count| format!("{count}")),
                    format!("{:.3}", fit.exponent),
                    fit.standard_error
                        .map_or(String::new(), |error| format!("{error:.3}")),
                    curve.thesis_exponent().to_string(),
                    format!("{guide_seconds:.3e}"),
                ]);
            }
            let sizes = format!(
                "{}-{} nodes{}",
                points.first().map_or(0, |p| p.nodes),
                points.last().map_or(0, |p| p.nodes),
                if fit.sizes == 2 { ", 2 sizes only" } else { "" }
            );
            rows.push(
                ReportRow::new(
                    format!(
                        "Fig. 3-9 growth exponent of {}'s time ({sizes})",
                        curve.name()
                    ),
                    format!("N^{}", curve.thesis_exponent()),
                    fit.describe(),
                    format!("{note}{}", growth_why(*curve, &fit, points)),
                )
                // Within two standard errors of the thesis's exponent agrees.
                .differs_if(fit.standard_error.is_none_or(|error| {
                    (fit.exponent - curve.thesis_exponent()).abs() > 2.0 * error
                })),
            );
        }
        let svg = chart.to_svg()?;
        let csv = csv::to_string(
            &[
                "planner",
                "nodes",
                "median_seconds",
                "median_subproblems",
                "fitted_exponent",
                "exponent_standard_error",
                "thesis_exponent",
                "thesis_guide_seconds",
            ],
            lines,
        );
        // Ratios to ARSP at the smallest and largest size, as the thesis quotes them.
        let at = |curve: Curve, nodes: usize| {
            curves
                .iter()
                .find(|(c, _)| *c == curve)
                .and_then(|(_, points)| points.iter().find(|p| p.nodes == nodes))
                .copied()
        };
        for (nodes, thesis, thesis_ratios) in [
            (50, "10x and 1000x", (10.0, 1000.0)),
            (200, "100x and 10,000x", (100.0, 10_000.0)),
        ] {
            let arsp = at(Curve::Planner(Planner::Arsp), nodes);
            let ratio = |curve| match (at(curve, nodes), arsp) {
                (Some(t), Some(a)) => Some(t.seconds / a.seconds),
                _ => None,
            };
            let cell = |curve| ratio(curve).map_or("not run".to_owned(), |r| format!("{r:.0}x"));
            let rdsp = Curve::Planner(Planner::Rdsp);
            let pruned = Curve::Planner(Planner::BertsimasSim);
            let every_d = Curve::BertsimasSimEveryD;
            let reversed = matches!(
                (ratio(rdsp), ratio(pruned), ratio(every_d)),
                (Some(r), Some(p), Some(e)) if r > p && r > e
            );
            let rdsp_why = match (at(rdsp, nodes), arsp) {
                (Some(rdsp_point), Some(arsp_point)) => format!(
                    "{}RDSP is one MILP (eq. 3.12) on HiGHS, a solver run of {:.1} ms (model \
                     building, presolve, branch and bound) against a compiled ARSP of {:.1} us",
                    if reversed {
                        "the thesis's order is reversed: "
                    } else {
                        ""
                    },
                    1e3 * rdsp_point.seconds,
                    1e6 * arsp_point.seconds,
                ),
                _ => format!(
                    "RDSP is run only up to {} nodes in this run",
                    experiment.rdsp_max_nodes
                ),
            };
            let bertsimas_why = match at(every_d, nodes) {
                Some(Point {
                    seconds,
                    subproblems: Some(subproblems),
                    ..
                }) => format!(
                    "our Bertsimas-Sim solves each nominal subproblem ({subproblems:.0} for \
                     every d) with a heap Dijkstra of {:.1} us, where the thesis wrote both \
                     planners in ILOG CPLEX with Concert Technology (sec. 3.6.3), so its \
                     Bertsimas-Sim paid solver overhead on each of its |A| + 1 subproblems (or \
                     on one large model)",
                    1e6 * seconds / subproblems
                ),
                _ => String::new(),
            };
            let why = [rdsp_why, bertsimas_why]
                .into_iter()
                .filter(|part| !part.is_empty())
                .collect::<Vec<_>>()
                .join("; ");
            rows.push(ReportRow::new(
                format!(
                    "Fig. 3-9 RDSP and Bertsimas-Sim (pruned; every d) time over ARSP's, {nodes} nodes"
                ),
                thesis,
                format!(
                    "RDSP {}, Bertsimas-Sim {} (pruned), {} (every d)",
                    cell(rdsp),
                    cell(pruned),
                    cell(every_d)
                ),
                format!("{note}{why}"),
            )
            // Within a factor of 3 of the thesis's ratio, each of RDSP and Bertsimas-Sim
            // (every d, the method the thesis describes), agrees.
            .differs_if(
                [(ratio(rdsp), thesis_ratios.0), (ratio(every_d), thesis_ratios.1)]
                    .iter()
                    .any(|&(ours, thesis)| {
                        ours.is_none_or(|ours| !(thesis / 3.0..=thesis * 3.0).contains(&ours))
                    }),
            ));
        }
        Ok(FigureOutput { svg, csv, rows })
    }
}

/// Why a curve's growth differs from the thesis's exponent.
fn growth_why(curve: Curve, fit: &GrowthFit, points: &[Point]) -> String {
    let subproblems = |point: Option<&Point>| {
        point
            .and_then(|p| p.subproblems)
            .map_or("?".to_owned(), |count| format!("{count:.0}"))
    };
    let (first, last) = (points.first(), points.last());
    let span = format!(
        "{} at {} nodes, {} at {}",
        subproblems(first),
        first.map_or(0, |p| p.nodes),
        subproblems(last),
        last.map_or(0, |p| p.nodes)
    );
    match curve {
        Curve::Planner(Planner::Nominal | Planner::Arsp) => {
            "binary-heap Dijkstra is O(|A| log |N|) and |A| grows about as N^1.2 in Table 3.1, \
             against the thesis's O(N^2) array version; times of microseconds on a shared \
             machine are noisy (medians of interleaved rounds)"
                .to_owned()
        }
        Curve::Planner(Planner::Rdsp) => {
            let sizes = if fit.standard_error.is_none() {
                format!(
                    "fitted from the {} sizes RDSP runs at in this run, a line through two \
                     points with no error estimate; ",
                    fit.sizes
                )
            } else {
                String::new()
            };
            format!("{sizes}one MILP (eq. 3.12) on HiGHS; the thesis's CPLEX of 2004 grew as N^5")
        }
        Curve::BertsimasSimEveryD => format!(
            "one heap Dijkstra of O(|A| log |N|) per distinct deviation plus one (median \
             subproblems: {span}), so |A|^2 log |N|: about N^2.7 expected from Table 3.1's \
             arc counts (a least-squares fit over its six sizes)"
        ),
        Curve::Planner(Planner::BertsimasSim) => format!(
            "exact bounds prune the subproblems (median: {span}, of |A| + 1 = one per distinct \
             deviation plus one), and A* with anchored potentials keeps each search short; the \
             thesis solved all |A| + 1"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exponent_of_a_power_law_is_recovered() {
        let points: Vec<(f64, f64)> = [50.0, 80.0, 110.0, 200.0]
            .iter()
            .map(|&n: &f64| (n, 3e-7 * n.powf(2.5)))
            .collect();
        let fit = growth_fit(&points).unwrap();
        assert!((fit.exponent - 2.5).abs() < 1e-12);
        assert!(fit.standard_error.unwrap() < 1e-6);
        assert_eq!(fit.describe(), "N^2.50 +- 0.00");
        // Noise that multiplies by a constant changes only the prefactor.
        let scaled: Vec<(f64, f64)> = points.iter().map(|&(n, t)| (n, 7.0 * t)).collect();
        assert!((growth_fit(&scaled).unwrap().exponent - 2.5).abs() < 1e-12);
    }

    /// The guide starts at the measured first point and grows as the thesis's power: its
    /// fitted exponent is the thesis's, whatever the curve does.
    #[test]
    fn the_thesis_guide_grows_from_the_first_point() {
        let measured = [(50.0, 2e-3), (80.0, 3e-3), (200.0, 9e-3)];
        let guide = thesis_guide(&measured, 5.0);
        assert_eq!(guide[0], measured[0]);
        assert_eq!(
            guide.iter().map(|p| p.0).collect::<Vec<_>>(),
            [50.0, 80.0, 200.0]
        );
        assert!((guide[2].1 - 2e-3 * 4_f64.powi(5)).abs() < 1e-12);
        assert!((growth_fit(&guide).unwrap().exponent - 5.0).abs() < 1e-12);
        assert!(thesis_guide(&[], 2.0).is_empty());
    }

    #[test]
    fn a_fit_needs_two_sizes_and_positive_values() {
        assert!(growth_fit(&[(50.0, 1.0), (50.0, 2.0)]).is_err());
        assert!(growth_fit(&[(50.0, 0.0), (80.0, 2.0)]).is_err());
        let fit = growth_fit(&[(10.0, 1.0), (100.0, 10.0)]).unwrap();
        assert!((fit.exponent - 1.0).abs() < 1e-12);
        assert_eq!(fit.standard_error, None);
        assert!(!fit.nearly_constant());
        assert_eq!(fit.describe(), "N^1.00 (2 sizes only, no error estimate)");
        assert_eq!(fit.legend(), "N^1.0 (2 sizes)");
    }

    #[test]
    fn a_flat_noisy_curve_is_nearly_constant() {
        // Times that go up and down by 20% about a constant.
        let fit = growth_fit(&[(50.0, 1.2), (80.0, 0.8), (110.0, 1.2), (200.0, 0.9)]).unwrap();
        assert!(fit.nearly_constant(), "{fit:?}");
        assert!(fit.describe().starts_with("nearly constant (N^"));
        assert_eq!(fit.legend(), "nearly constant");
    }
}
