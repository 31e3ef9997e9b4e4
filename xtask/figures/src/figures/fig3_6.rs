//! Fig. 3-6 (sec. 3.4): the performance index `c-bar + beta sigma` of the ARSP path, with the
//! alpha of eq. 3.11 for each beta, against that of the nominal path, on random graphs of
//! sec. 3.6.3.

use anyhow::{Result, anyhow};
use uavplan_robust_path::generators::{Thesis36Params, thesis_3_6};
use uavplan_robust_path::{arsp_for_beta, performance_index};

use super::statistics::Summary;
use crate::chart::{LineChart, Series, Style, XTicks, palette};
use crate::{Context, Figure, FigureOutput, ReportRow, csv};

/// Fig. 3-6.
pub(crate) struct Fig3_6;

/// The three confidences (the thesis does not print its values).
const BETAS: [f64; 3] = [1.0, 2.0, 3.0];
const NODES: usize = 200;
/// Seeds apart from the Table 3.2 graphs'.
const SEED_BASE: u64 = 3600;

/// One graph and beta: the nominal and the robust index, and the alpha used.
struct Case {
    graph: usize,
    beta: f64,
    alpha: f64,
    nominal: f64,
    robust: f64,
    /// Whether ARSP returned the nominal path itself.
    same_path: bool,
}

/// Relative difference below which two indices are equal (a tie): the rounding of sums of a
/// few dozen arc costs.
const TIE: f64 = 1e-12;

/// How ARSP's index compares with the nominal path's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Outcome {
    Smaller,
    Tie,
    Larger,
}

impl Case {
    fn outcome(&self) -> Outcome {
        if self.robust > self.nominal * (1.0 + TIE) {
            Outcome::Larger
        } else if self.robust < self.nominal * (1.0 - TIE) {
            Outcome::Smaller
        } else {
            Outcome::Tie
        }
    }

    /// `100 (robust - nominal) / nominal`.
    fn change_percent(&self) -> f64 {
        100.0 * (self.robust - self.nominal) / self.nominal
    }
}

impl Figure for Fig3_6 {
    fn id(&self) -> &'static str {
        "fig3-6"
    }

    fn title(&self) -> &'static str {
        "Fig. 3-6: c + beta sigma of ARSP (alpha of eq. 3.11) against the nominal path"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        // The thesis's 8 graphs, and more in the full run.
        let graphs = if ctx.quick { 8 } else { 64 };
        let mut cases = Vec::new();
        for graph in 0..graphs {
            let problem = thesis_3_6(&Thesis36Params::new(NODES, SEED_BASE + graph as u64))?;
            let (g, origin, goal) = (problem.graph(), problem.origin(), problem.goal());
            for beta in BETAS {
                let (choice, route) = arsp_for_beta(g, origin, goal, beta)?
                    .ok_or_else(|| anyhow!("graph {graph}: no path"))?;
                cases.push(Case {
                    graph,
                    beta,
                    alpha: choice.alpha,
                    nominal: performance_index(g, &choice.nominal, beta),
                    robust: performance_index(g, &route.path, beta),
                    same_path: route.path == choice.nominal,
                });
            }
        }
        // Points, not lines: the graphs are categories. The change from nominal rather than
        // the indices themselves (about 4, apart by a few percent at most), so that a tie
        // shows as a point on the zero line; the betas sit side by side at each graph.
        let shown = graphs.min(8);
        let mut chart = LineChart::new(
            &format!(
                "Fig. 3-6: c + beta sigma of ARSP against the nominal path (first {shown} graphs)"
            ),
            "graph",
            "ARSP - nominal (% of nominal)",
        )
        .x_ticks(XTicks::Integers)
        .horizontal_line(0.0, "nominal path (a tie)");
        for (k, &beta) in BETAS.iter().enumerate() {
            let offset = 0.15 * (k as f64 - 1.0);
            let points = cases
                .iter()
                .filter(|c| c.beta == beta && c.graph < shown)
                .map(|c| ((c.graph + 1) as f64 + offset, c.change_percent()))
                .collect();
            chart = chart.series(
                Series::new(format!("beta = {beta}"), points)
                    .style(Style::Points)
                    .colour(palette(k)),
            );
        }
        let svg = chart.to_svg()?;
        let csv = csv::to_string(
            &[
                "graph",
                "nodes",
                "beta",
                "alpha",
                "nominal_index",
                "arsp_index",
                "change_percent",
                "outcome",
                "same_path",
            ],
            cases.iter().map(|c| {
                vec![
                    (c.graph + 1).to_string(),
                    NODES.to_string(),
                    c.beta.to_string(),
                    format!("{:.4}", c.alpha),
                    format!("{:.6}", c.nominal),
                    format!("{:.6}", c.robust),
                    format!("{:.3}", c.change_percent()),
                    match c.outcome() {
                        Outcome::Smaller => "smaller",
                        Outcome::Tie => "tie",
                        Outcome::Larger => "larger",
                    }
                    .to_owned(),
                    c.same_path.to_string(),
                ]
            }),
        );
        let count = |outcome| cases.iter().filter(|c| c.outcome() == outcome).count();
        let (smaller, ties, worse) = (
            count(Outcome::Smaller),
            count(Outcome::Tie),
            count(Outcome::Larger),
        );
        let ties_on_nominal = cases
            .iter()
            .filter(|c| c.outcome() == Outcome::Tie && c.same_path)
            .count();
        let mut why = Vec::new();
        if ties > 0 {
            why.push(format!(
                "against \"always smaller\": {ties} ties, {} where ARSP returns the nominal \
                 path itself, as it must whenever the nominal path also minimises ARSP's \
                 c + alpha sigma^2; the indices are then equal",
                if ties_on_nominal == ties {
                    "all".to_owned()
                } else {
                    format!("{ties_on_nominal} of them")
                }
            ));
        }
        if worse > 0 {
            why.push(
                "eq. 3.9 replaces sigma by the chord of sqrt between sigma_L^2 and sigma_H^2; \
                 ARSP's path always has its variance between the two (it is no more variable \
                 than the nominal path, which it may only trade length against, and no less \
                 than the minimum-variance path), and there the chord lies below sqrt, which \
                 is concave, exact only at the ends: a path of middling variance looks better \
                 to ARSP than it is, so ARSP can pick one whose true c + beta sigma exceeds \
                 the nominal path's"
                    .to_owned(),
            );
        }
        let mut rows = vec![ReportRow::new(
            format!(
                "Fig. 3-6 ARSP's c + beta sigma against the nominal path's: larger, tied, smaller ({graphs} graphs of {NODES} nodes x 3 betas)"
            ),
            "smaller in every one of 8 x 3 (\"always smaller\")",
            format!(
                "larger in {worse} of {total}, tied in {ties} of {total}, smaller in {smaller} of {total}",
                total = cases.len()
            ),
            why.join("; "),
        )
        .differs_if(worse + ties > 0)];
        for beta in BETAS {
            let changes: Vec<f64> = cases
                .iter()
                .filter(|c| c.beta == beta)
                .map(|c| 100.0 * (c.robust - c.nominal) / c.nominal)
                .collect();
            let summary = Summary::of(&changes);
            rows.push(
                ReportRow::new(
                    format!(
                        "Fig. 3-6 change of c + beta sigma, ARSP against nominal, beta = {beta}"
                    ),
                    "robust below nominal in every case (values not printed)",
                    summary.describe(3, "%"),
                    if summary.max >= 0.0 {
                        "not below nominal on every graph: the row above says why"
                    } else {
                        ""
                    },
                )
                .differs_if(summary.max >= 0.0),
            );
        }
        Ok(FigureOutput { svg, csv, rows })
    }
}
