//! Fig. 3-10 (sec. 3.6.3): planning time of ARSP against nominal Dijkstra on random graphs of
//! 300 nodes, (a) per graph and (b) their ratio, whose average the thesis puts at 2.1.

use std::hint::black_box;

use anyhow::Result;
use uavplan_robust_path::generators::{Thesis36Params, thesis_3_6};
use uavplan_robust_path::{arsp, nominal_tree};

use super::fig2_mission::panel_grid;
use super::statistics::{Summary, median};
use super::table3_2::{ALPHA, interleaved_medians};
use crate::chart::{LineChart, Series, Style, XTicks, palette};
use crate::{Context, Figure, FigureOutput, ReportRow, build_profile, csv};

/// Fig. 3-10.
pub(crate) struct Fig3_10;

const NODES: usize = 300;
const SEED_BASE: u64 = 300_000;
/// The thesis's average ratio of ARSP's time to Dijkstra's (sec. 3.6.3, Fig. 3-10(b)).
const THESIS_RATIO: f64 = 2.1;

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
        let summary = Summary::of(&ratios);
        // Points on whole-number ticks: the graphs are categories, not a sequence.
        let per_graph = |f: &dyn Fn(usize) -> f64| {
            (0..times.len())
                .map(|i| ((i + 1) as f64, f(i)))
                .collect::<Vec<_>>()
        };
        let panel_a = LineChart::new(
            "(a) planning time per graph",
            "graph",
            "time (microseconds)",
        )
        .x_ticks(XTicks::Integers)
        .y_min(0.0)
        .series(
            Series::new("Dijkstra (nominal)", per_graph(&|i| micro(times[i].0)))
                .style(Style::Points)
                .colour(palette(0)),
        )
        .series(
            Series::new("ARSP", per_graph(&|i| micro(times[i].1)))
                .style(Style::Points)
                .colour(palette(1)),
        )
        .to_svg()?;
        // The thesis's panel (b): the ratio per graph, its average as a dotted line, which is
        // the number it quotes (2.1).
        let panel_b = LineChart::new("(b) ARSP time over Dijkstra's", "graph", "ratio")
            .x_ticks(XTicks::Integers)
            .y_min(0.0)
            .series(
                Series::new("ratio", per_graph(&|i| ratios[i]))
                    .style(Style::Points)
                    .colour(palette(2)),
            )
            .horizontal_line(summary.mean, format!("mean {:.2}", summary.mean))
            .horizontal_line(THESIS_RATIO, format!("thesis {THESIS_RATIO}"))
            .to_svg()?;
        let svg = panel_grid(
            self.title(),
            &[(String::new(), panel_a), (String::new(), panel_b)],
            1,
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
        let quick = if ctx.quick {
            format!("quick run: {graphs} graphs, {}; ", build_profile())
        } else {
            String::new()
        };
        let rows = vec![ReportRow::new(
            format!(
                "Fig. 3-10(b) ARSP time over Dijkstra's, {NODES} nodes, mean over {graphs} graphs"
            ),
            format!("{THESIS_RATIO} (average ratio)"),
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
                 the thesis does not say how its ARSP was implemented; within a quarter of the \
                 thesis's ratio agrees (a ratio of two times on different machines and code)"
            ),
        )
        .differs_if((summary.mean / THESIS_RATIO - 1.0).abs() > 0.25)];
        Ok(FigureOutput { svg, csv, rows })
    }
}
