//! Figs. 3-7, 3-8 and 3-14 to 3-17 (sec. 3.6.3): for one graph size, the mean and sd of each
//! planner's path cost and their change from nominal Dijkstra, from the shared experiment
//! of [`super::table3_2`].

use anyhow::Result;

use super::figure_label;
use super::table3_2::{
    ARSP_SCALE_WHY, Planner, change_row, distribution_chart, experiment, nominal_cost_summaries,
    nominal_differs, thesis_change, thesis_nominal,
};
use crate::{Context, Figure, FigureOutput, ReportRow, csv};

/// One cost-distribution figure: its id, title and graph size.
pub(crate) struct CostFigure {
    id: &'static str,
    title: &'static str,
    nodes: usize,
}

impl CostFigure {
    /// Fig. 3-7: 110 nodes.
    pub(crate) const FIG_3_7: CostFigure = CostFigure {
        id: "fig3-7",
        title: "Fig. 3-7: cost change from nominal, 110 nodes (ARSP, RDSP, Bertsimas-Sim)",
        nodes: 110,
    };
    /// Fig. 3-8: 200 nodes.
    pub(crate) const FIG_3_8: CostFigure = CostFigure {
        id: "fig3-8",
        title: "Fig. 3-8: cost change from nominal, 200 nodes (ARSP, RDSP, Bertsimas-Sim)",
        nodes: 200,
    };
    /// Fig. 3-14: 50 nodes.
    pub(crate) const FIG_3_14: CostFigure = CostFigure {
        id: "fig3-14",
        title: "Fig. 3-14: cost change from nominal, 50 nodes (ARSP, RDSP, Bertsimas-Sim)",
        nodes: 50,
    };
    /// Fig. 3-15: 80 nodes.
    pub(crate) const FIG_3_15: CostFigure = CostFigure {
        id: "fig3-15",
        title: "Fig. 3-15: cost change from nominal, 80 nodes (ARSP, RDSP, Bertsimas-Sim)",
        nodes: 80,
    };
    /// Fig. 3-16: 140 nodes.
    pub(crate) const FIG_3_16: CostFigure = CostFigure {
        id: "fig3-16",
        title: "Fig. 3-16: cost change from nominal, 140 nodes (ARSP, RDSP, Bertsimas-Sim)",
        nodes: 140,
    };
    /// Fig. 3-17: 170 nodes.
    pub(crate) const FIG_3_17: CostFigure = CostFigure {
        id: "fig3-17",
        title: "Fig. 3-17: cost change from nominal, 170 nodes (ARSP, RDSP, Bertsimas-Sim)",
        nodes: 170,
    };
}

impl Figure for CostFigure {
    fn id(&self) -> &'static str {
        self.id
    }

    fn title(&self) -> &'static str {
        self.title
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let experiment = experiment(ctx.quick)?;
        let runs = experiment.of_size(self.nodes);
        anyhow::ensure!(!runs.is_empty(), "no graphs of {} nodes", self.nodes);
        // The title less its list of planners, which the chart's columns name.
        let heading = self.title.split(" (").next().unwrap_or(self.title);
        let svg = distribution_chart(self.title, heading, &runs)?;
        let mut lines = Vec::new();
        for run in &runs {
            for planner in Planner::ALL {
                let (Some(outcome), Some((dm, ds))) =
                    (run.outcomes.get(&planner), run.change(planner))
                else {
                    continue;
                };
                lines.push(vec![
                    (run.index + 1).to_string(),
                    run.seed.to_string(),
                    planner.name().to_owned(),
                    format!("{:.4}", outcome.mean),
                    format!("{:.4}", outcome.sd),
                    format!("{dm:.3}"),
                    format!("{ds:.3}"),
                    outcome.arcs.to_string(),
                ]);
            }
        }
        let csv = csv::to_string(
            &[
                "graph",
                "seed",
                "planner",
                "mean",
                "sd",
                "mean_change_percent",
                "sd_change_percent",
                "path_arcs",
            ],
            lines,
        );
        let note = experiment.quick_note();
        let thesis = |planner| {
            if self.nodes == 200 {
                thesis_change(planner)
            } else {
                "plotted, not printed".to_owned()
            }
        };
        let label = figure_label(self.title);
        let (means, sds) = nominal_cost_summaries(&runs);
        let mut rows = vec![
            ReportRow::new(
                format!(
                    "{label} nominal mean and sd of path cost, {} nodes",
                    self.nodes
                ),
                if self.nodes == 200 {
                    thesis_nominal()
                } else {
                    "plotted, not printed".to_owned()
                },
                format!(
                    "mean {:.3} [{:.3}, {:.3}], sd {:.4} [{:.4}, {:.4}]",
                    means.mean, means.min, means.max, sds.mean, sds.min, sds.max,
                ),
                note.trim_end_matches("; ").to_owned(),
            )
            // At 200 nodes, our averages against Table 3.2's ranges; elsewhere nothing to compare.
            .differs_if(nominal_differs(means, sds)),
        ];
        for planner in Planner::ROBUST {
            let why = if planner == Planner::Arsp {
                ARSP_SCALE_WHY
            } else {
                ""
            };
            let row = change_row(
                &format!(
                    "{label} {} change from nominal, {} nodes",
                    planner.name(),
                    self.nodes
                ),
                thesis(planner),
                planner,
                &runs,
                &note,
                why,
                self.nodes == 200,
            );
            rows.push(row);
        }
        Ok(FigureOutput { svg, csv, rows })
    }
}
