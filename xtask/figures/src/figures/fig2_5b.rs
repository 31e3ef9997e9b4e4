//! Fig. 2-5(b): cost-map time per replan of the Fig. 2-4 scenario, rebuilt from scratch
//! against updated incrementally (thesis sec. 2.3).

use std::path::PathBuf;

use anyhow::{Context as _, Result};
use uavplan_mission::{Replan, ReplayReport, Scenario, replay};

use crate::{Context, Figure, FigureOutput, ReportRow, chart, csv};

/// The figure.
pub(crate) struct Fig2_5b;

fn scenario_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig2-4.ron")
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        (values[n / 2 - 1] + values[n / 2]) / 2.0
    }
}

/// Per replan: median scratch and incremental cost-map seconds over `reports`.
fn medians(reports: &[ReplayReport]) -> Vec<(f64, f64)> {
    let replans: Vec<Vec<Replan>> = reports.iter().map(ReplayReport::replans).collect();
    (0..replans[0].len())
        .map(|i| {
            let scratch = median(replans.iter().map(|r| r[i].scratch.total()).collect());
            let incremental = median(replans.iter().map(|r| r[i].incremental.total()).collect());
            (scratch, incremental)
        })
        .collect()
}

impl Figure for Fig2_5b {
    fn id(&self) -> &'static str {
        "fig2-5b"
    }

    fn title(&self) -> &'static str {
        "Fig. 2-5(b): cost-map time per replan, scratch against incremental"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let path = scenario_path();
        let scenario = Scenario::load(&path)?;
        // Sub-millisecond phases are noisy: take the median of many replays, after one
        // verified replay that proves the incremental map equals the rebuild at every step.
        let verified = replay(&scenario, true).context("replaying fig2-4")?;
        anyhow::ensure!(
            verified.all_equal(),
            "incremental cost map differs from the rebuild"
        );
        let repeats = if ctx.quick { 7 } else { 101 };
        let reports = (0..repeats)
            .map(|_| replay(&scenario, false))
            .collect::<Result<Vec<_>, _>>()?;
        let per_step = medians(&reports);
        let replans = verified.replans();
        let labels: Vec<String> = replans
            .iter()
            .enumerate()
            .map(|(i, s)| format!("replan {} (t={})", i + 2, s.time))
            .collect();
        let ms = |s: f64| s * 1e3;
        let svg = chart::grouped_bar_chart(
            self.title(),
            &labels,
            &[
                ("from scratch", per_step.iter().map(|s| ms(s.0)).collect()),
                ("incremental", per_step.iter().map(|s| ms(s.1)).collect()),
            ],
            "cost-map time (ms)",
        )?;
        let csv = csv::to_string(
            &[
                "replan",
                "time",
                "events",
                "scratch_ms",
                "incremental_ms",
                "reduction_percent",
            ],
            replans.iter().zip(&per_step).enumerate().map(
                |(i, (step, &(scratch, incremental)))| {
                    vec![
                        (i + 2).to_string(),
                        step.time.to_string(),
                        step.events.join(" "),
                        format!("{:.4}", ms(scratch)),
                        format!("{:.4}", ms(incremental)),
                        format!("{:.1}", 100.0 * (1.0 - incremental / scratch)),
                    ]
                },
            ),
        );
        let mean =
            |f: fn(&(f64, f64)) -> f64| per_step.iter().map(f).sum::<f64>() / per_step.len() as f64;
        let (scratch, incremental) = (mean(|s| s.0), mean(|s| s.1));
        let rows = vec![
            ReportRow::new(
                "Fig. 2-5(b) cost-map time per replan, mean over replans 2-6",
                "1.6 s scratch -> 0.15 s incremental",
                format!(
                    "{:.3} ms scratch -> {:.3} ms incremental",
                    ms(scratch),
                    ms(incremental)
                ),
                "a 2026 CPU and compiled Rust against MATLAB on a Pentium 4; compare the ratio",
            ),
            ReportRow::new(
                "Fig. 2-5(b) cost-map time reduction",
                "-90%",
                format!("{:.0}%", -100.0 * (1.0 - incremental / scratch)),
                "the thesis's replans also move every vehicle, which this replay (scenario \
                 events only, until the mission loop lands) does not; and on 3 obstacles our \
                 scratch build is already fast, so fixed costs weigh more",
            ),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}
