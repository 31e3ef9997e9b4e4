//! Fig. 3-9 (sec. 3.6.3): planning time of the four planners against graph size (the thesis
//! plots the mean; we take the median over graphs), from the shared experiment of
//! [`super::table3_2`], and the growth exponent of each fitted by least squares on log time
//! against log size.

use anyhow::{Result, ensure};

use super::statistics::median;
use super::table3_2::{Experiment, Planner, experiment};
use crate::{Context, Figure, FigureOutput, ReportRow, chart, csv};

/// Fig. 3-9.
pub(crate) struct Fig3_9;

/// The exponent `k` of `t = a N^k` fitted by least squares on `(ln N, ln t)`.
///
/// Fails on fewer than two distinct sizes or a size or time that is not positive.
pub(crate) fn growth_exponent(points: &[(f64, f64)]) -> Result<f64> {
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
    Ok(sxy / sxx)
}

/// The series of Fig. 3-9: name, the thesis's exponent, and (size, seconds) points, the
/// seconds the median over the graphs of that size.
/// One curve of Fig. 3-9: name, the thesis's exponent, and (size, seconds) points.
type Series = (&'static str, Option<f64>, Vec<(f64, f64)>);

fn series(experiment: &Experiment) -> Vec<Series> {
    let mean_time = |nodes: usize, time: &dyn Fn(&super::table3_2::GraphRun) -> Option<f64>| {
        let times: Vec<f64> = experiment
            .of_size(nodes)
            .into_iter()
            .filter_map(time)
            .collect();
        // The median over graphs: one graph's run caught by load from other processes must
        // not bend the curve.
        (!times.is_empty()).then(|| median(times))
    };
    let mut out = Vec::new();
    let thesis = |planner| match planner {
        Planner::Nominal | Planner::Arsp => 2.0,
        Planner::Rdsp => 5.0,
        Planner::BertsimasSim => 6.0,
    };
    for planner in Planner::ALL {
        let points = experiment
            .sizes
            .iter()
            .filter_map(|&n| {
                mean_time(n, &|r| r.outcomes.get(&planner).map(|o| o.seconds))
                    .map(|t| (n as f64, t))
            })
            .collect();
        let name = match planner {
            Planner::BertsimasSim => "Bertsimas-Sim (pruned)",
            other => other.name(),
        };
        out.push((name, Some(thesis(planner)), points));
    }
    let full = experiment
        .sizes
        .iter()
        .filter_map(|&n| {
            mean_time(n, &|r| Some(r.bertsimas_sim_full_seconds)).map(|t| (n as f64, t))
        })
        .collect();
    out.push(("Bertsimas-Sim (every d)", Some(6.0), full));
    out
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
        let all = series(&experiment);
        let mut chart_series = Vec::new();
        let mut lines = Vec::new();
        let mut rows = Vec::new();
        let note = experiment.quick_note();
        let mut fitted = Vec::new();
        for (name, thesis, points) in &all {
            let exponent = growth_exponent(points)?;
            fitted.push(exponent);
            chart_series.push((
                format!("{name}: N^{exponent:.1}"),
                points
                    .iter()
                    .map(|&(n, t)| (n.log10(), t.log10()))
                    .collect::<Vec<_>>(),
            ));
            for &(n, t) in points {
                lines.push(vec![
                    (*name).to_owned(),
                    format!("{n}"),
                    format!("{t:.3e}"),
                    format!("{exponent:.3}"),
                ]);
            }
            let sizes = format!(
                "{}-{} nodes",
                points.first().map_or(0.0, |p| p.0),
                points.last().map_or(0.0, |p| p.0)
            );
            rows.push(ReportRow::new(
                format!("Fig. 3-9 growth exponent of {name}'s time ({sizes})"),
                thesis.map_or(String::new(), |k| format!("N^{k}")),
                format!("N^{exponent:.2}"),
                format!("{note}{}", growth_why(name)),
            ));
        }
        let svg = chart::line_chart(self.title(), "log10 nodes", "log10 seconds", &chart_series)?;
        let csv = csv::to_string(
            &["planner", "nodes", "median_seconds", "fitted_exponent"],
            lines,
        );
        // Ratios to ARSP at the smallest and largest size, as the thesis quotes them.
        let at = |index: usize, nodes: f64| all[index].2.iter().find(|p| p.0 == nodes).map(|p| p.1);
        for (nodes, thesis) in [(50.0, "10x and 1000x"), (200.0, "100x and 10,000x")] {
            let arsp = at(1, nodes);
            let ratio = |index| match (at(index, nodes), arsp) {
                (Some(t), Some(a)) => format!("{:.0}x", t / a),
                _ => "not run".to_owned(),
            };
            rows.push(ReportRow::new(
                format!("Fig. 3-9 RDSP and Bertsimas-Sim (pruned; every d) time over ARSP's, {nodes} nodes"),
                thesis,
                format!("{} and {}; {}", ratio(2), ratio(3), ratio(4)),
                format!(
                    "{note}HiGHS and compiled Bertsimas-Sim (pruned: exact bounds and A*; every \
                     d: one Dijkstra per deviation) against CPLEX models of 2004; compare growth"
                ),
            ));
        }
        Ok(FigureOutput { svg, csv, rows })
    }
}

fn growth_why(name: &str) -> &'static str {
    if name.starts_with("Dijkstra") || name.starts_with("ARSP") {
        "binary-heap Dijkstra is O(|A| log |N|) and |A| grows about as N^1.2 in Table 3.1, \
         against the thesis's O(N^2) array version; times of microseconds on a shared \
         machine are noisy (medians of interleaved rounds)"
    } else if name.starts_with("RDSP") {
        "HiGHS solves these MILPs (eq. 3.12) in few nodes, so the time grows like the LP \
         rather than like branching; the thesis's CPLEX of 2004 grew as N^5"
    } else if name.contains("every d") {
        "|A| Dijkstras of O(|A| log |N|) each, about N^2.4 expected, on 2 shared cores"
    } else {
        "exact bounds and A* with anchored potentials leave a nearly constant number of \
         short searches"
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
        assert!((growth_exponent(&points).unwrap() - 2.5).abs() < 1e-12);
        // Noise that multiplies by a constant changes only the prefactor.
        let scaled: Vec<(f64, f64)> = points.iter().map(|&(n, t)| (n, 7.0 * t)).collect();
        assert!((growth_exponent(&scaled).unwrap() - 2.5).abs() < 1e-12);
    }

    #[test]
    fn a_fit_needs_two_sizes_and_positive_values() {
        assert!(growth_exponent(&[(50.0, 1.0), (50.0, 2.0)]).is_err());
        assert!(growth_exponent(&[(50.0, 0.0), (80.0, 2.0)]).is_err());
        let k = growth_exponent(&[(10.0, 1.0), (100.0, 10.0)]).unwrap();
        assert!((k - 1.0).abs() < 1e-12);
    }
}
