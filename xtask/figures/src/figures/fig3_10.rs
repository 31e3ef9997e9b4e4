//! Fig. 3-10 (sec. 3.6.3): planning time of ARSP against nominal Dijkstra on random graphs of
//! 300 nodes, (a) per graph and (b) their ratio, whose average the thesis puts at 2.1.

use std::hint::black_box;

use anyhow::Result;
use uavplan_robust_path::generators::{Thesis36Params, thesis_3_6};
use uavplan_robust_path::{arsp, nominal_tree};

use super::statistics::{Summary, median};
use super::table3_2::{ALPHA, interleaved_medians};
use crate::{Context, Figure, FigureOutput, ReportRow, chart, csv};

/// Fig. 3-10.
pub(crate) struct Fig3_10;

const NODES: usize = 300;
const SEED_BASE: u64 = 300_000;

impl Figure for Fig3_10 {
    fn id(&self) -> &'static str {
        "fig3-10"
    }

    fn title(&self) -> &'static str {
        "Fig. 3-10: planning time of ARSP (alpha = 3) against nominal Dijkstra, 300 nodes"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let (graphs, rounds, batch) = if ctx.quick { (5, 5, 5) } else { (50, 15, 20) };
        let mut times = Vec::with_capacity(graphs);
        for graph in 0..graphs {
            let problem = thesis_3_6(&Thesis36Params::new(NODES, SEED_BASE + graph as u64))?;
            let (g, goal) = (problem.graph(), problem.goal());
            let medians = interleaved_medians(
                rounds,
                batch,
                &mut [
                    &mut || {
                        black_box(nominal_tree(black_box(g), goal)?);
                        Ok(())
                    },
                    &mut || {
                        black_box(arsp(black_box(g), goal, ALPHA)?);
                        Ok(())
                    },
                ],
            )?;
            times.push((medians[0], medians[1]));
        }
        let ratios: Vec<f64> = times.iter().map(|&(d, a)| a / d).collect();
        let micro = |s: f64| s * 1e6;
        let svg = chart::line_chart(
            self.title(),
            "graph",
            "time (microseconds)",
            &[
                (
                    "Dijkstra (nominal)",
                    times
                        .iter()
                        .enumerate()
                        .map(|(i, t)| ((i + 1) as f64, micro(t.0)))
                        .collect(),
                ),
                (
                    "ARSP",
                    times
                        .iter()
                        .enumerate()
                        .map(|(i, t)| ((i + 1) as f64, micro(t.1)))
                        .collect(),
                ),
            ],
        )?;
        let csv = csv::to_string(
            &["graph", "seed", "dijkstra_us", "arsp_us", "ratio"],
            times.iter().zip(&ratios).enumerate().map(|(i, (t, r))| {
                vec![
                    (i + 1).to_string(),
                    (SEED_BASE + i as u64).to_string(),
                    format!("{:.3}", micro(t.0)),
                    format!("{:.3}", micro(t.1)),
                    format!("{r:.4}"),
                ]
            }),
        );
        let summary = Summary::of(&ratios);
        let quick = if ctx.quick {
            "quick run: 5 graphs, unoptimised build; "
        } else {
            ""
        };
        let rows = vec![ReportRow::new(
            format!(
                "Fig. 3-10(b) ARSP time over Dijkstra's, {NODES} nodes, mean over {graphs} graphs"
            ),
            "2.1 (average ratio)",
            format!(
                "{:.3} (median {:.3}, sd {:.3}, range {:.3}-{:.3}); Dijkstra {:.1} us, ARSP {:.1} us (medians)",
                summary.mean,
                median(ratios.clone()),
                summary.sd,
                summary.min,
                summary.max,
                micro(median(times.iter().map(|t| t.0).collect())),
                micro(median(times.iter().map(|t| t.1).collect())),
            ),
            format!(
                "{quick}ARSP is the same heap Dijkstra with two more labels (M and V) per node; \
                 the thesis does not say how its ARSP was implemented"
            ),
        )];
        Ok(FigureOutput { svg, csv, rows })
    }
}
