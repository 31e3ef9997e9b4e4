//! Fig. 3-6 (sec. 3.4): the performance index `c-bar + beta sigma` of the ARSP path, with the
//! alpha of eq. 3.11 for each beta, against that of the nominal path, on random graphs of
//! sec. 3.6.3.

use anyhow::{Result, anyhow};
use uavplan_robust_path::generators::{Thesis36Params, thesis_3_6};
use uavplan_robust_path::{arsp_for_beta, performance_index};

use super::statistics::Summary;
use crate::{Context, Figure, FigureOutput, ReportRow, chart, csv};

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
                });
            }
        }
        let shown = graphs.min(8);
        let mut series = Vec::new();
        for beta in BETAS {
            for (name, robust) in [("nominal", false), ("ARSP", true)] {
                let points = cases
                    .iter()
                    .filter(|c| c.beta == beta && c.graph < shown)
                    .map(|c| {
                        let y = if robust { c.robust } else { c.nominal };
                        ((c.graph + 1) as f64, y)
                    })
                    .collect();
                series.push((format!("{name}, beta = {beta}"), points));
            }
        }
        let svg = chart::line_chart(
            &format!("{} (first {shown} graphs)", self.title()),
            "graph",
            "c + beta sigma",
            &series,
        )?;
        let csv = csv::to_string(
            &[
                "graph",
                "nodes",
                "beta",
                "alpha",
                "nominal_index",
                "arsp_index",
                "change_percent",
            ],
            cases.iter().map(|c| {
                vec![
                    (c.graph + 1).to_string(),
                    NODES.to_string(),
                    c.beta.to_string(),
                    format!("{:.4}", c.alpha),
                    format!("{:.6}", c.nominal),
                    format!("{:.6}", c.robust),
                    format!("{:.3}", 100.0 * (c.robust - c.nominal) / c.nominal),
                ]
            }),
        );
        let worse = cases
            .iter()
            .filter(|c| c.robust > c.nominal * (1.0 + 1e-12))
            .count();
        let mut rows = vec![ReportRow::new(
            format!(
                "Fig. 3-6 cases where ARSP's c + beta sigma exceeds the nominal path's ({graphs} graphs of {NODES} nodes x 3 betas)"
            ),
            "none of 8 x 3",
            format!("{worse} of {}", cases.len()),
            if worse == 0 {
                String::new()
            } else {
                "the two-point linearisation of eq. 3.9 can misjudge a path whose sigma lies \
                 outside [sigma_L, sigma_H]"
                    .to_owned()
            },
        )];
        for beta in BETAS {
            let changes: Vec<f64> = cases
                .iter()
                .filter(|c| c.beta == beta)
                .map(|c| 100.0 * (c.robust - c.nominal) / c.nominal)
                .collect();
            rows.push(ReportRow::new(
                format!("Fig. 3-6 change of c + beta sigma, ARSP against nominal, beta = {beta}"),
                "robust below nominal in every case (values not printed)",
                Summary::of(&changes).describe(2, "%"),
                "",
            ));
        }
        Ok(FigureOutput { svg, csv, rows })
    }
}
