//! Fig. 2-5(b): cost-map time per replan of the Fig. 2-4 scenario, rebuilt from scratch
//! against updated incrementally (thesis sec. 2.3), measured in the mission loop, where each
//! replan also sees every vehicle moved.

use anyhow::{Context as _, Result};
use uavplan_mission::{CostMapMode, Replan, ReplayReport, replay};

use super::fig2_mission::{load_scenario, ms, replan_label, timed_runs};
use super::statistics::{mean, median};
use crate::{Context, Figure, FigureOutput, ReportRow, chart, csv};

/// The figure.
pub(crate) struct Fig2_5b;

impl Figure for Fig2_5b {
    fn id(&self) -> &'static str {
        "fig2-5b"
    }

    fn title(&self) -> &'static str {
        "Fig. 2-5(b): cost-map time per replan, scratch against incremental"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let scenario = load_scenario("fig2-4")?;
        // One verified replay first: it proves that the incremental map equals the rebuild
        // after every event.
        let verified = replay(&scenario, true).context("replaying fig2-4")?;
        anyhow::ensure!(
            verified.all_equal(),
            "incremental cost map differs from the rebuild"
        );
        // Sub-millisecond phases are noisy: the median of many missions.
        let repeats = if ctx.quick { 5 } else { 31 };
        let runs = timed_runs(
            &scenario,
            &[CostMapMode::Scratch, CostMapMode::Incremental],
            repeats,
        )?;
        let ((report, scratch), (_, incremental)) = (&runs[0], &runs[1]);
        // The first plan builds the map either way: only the second plan on is compared.
        let compared = 1..scratch.len();
        let labels: Vec<String> = compared
            .clone()
            .map(|i| replan_label(i, report.replans[i].time))
            .collect();
        let svg = chart::grouped_bar_chart(
            self.title(),
            &labels,
            &[
                (
                    "from scratch",
                    compared.clone().map(|i| ms(scratch[i].cost_map)).collect(),
                ),
                (
                    "incremental",
                    compared
                        .clone()
                        .map(|i| ms(incremental[i].cost_map))
                        .collect(),
                ),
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
            compared.clone().map(|i| {
                let (scratch, incremental) = (scratch[i].cost_map, incremental[i].cost_map);
                vec![
                    (i + 1).to_string(),
                    report.replans[i].time.to_string(),
                    report.replans[i].trigger.clone(),
                    format!("{:.4}", ms(scratch)),
                    format!("{:.4}", ms(incremental)),
                    format!("{:.1}", 100.0 * (1.0 - incremental / scratch)),
                ]
            }),
        );
        // The same comparison on the scenario's events alone (no vehicle moves), replayed
        // on the cost map without the rest of the loop.
        let replays = (0..repeats)
            .map(|_| replay(&scenario, false))
            .collect::<Result<Vec<_>, _>>()?;
        let steps: Vec<Vec<Replan>> = replays.iter().map(ReplayReport::replans).collect();
        let replayed = |f: fn(&Replan) -> f64| {
            mean((0..steps[0].len()).map(|i| median(steps.iter().map(|r| f(&r[i])).collect())))
        };
        let (replay_scratch, replay_incremental) = (
            replayed(|r| r.scratch.total()),
            replayed(|r| r.incremental.total()),
        );
        let scratch_mean = mean(compared.clone().map(|i| scratch[i].cost_map));
        let incremental_mean = mean(compared.clone().map(|i| incremental[i].cost_map));
        let rows = vec![
            ReportRow::new(
                format!(
                    "Fig. 2-5(b) cost-map time per replan, mean over replans 1-{} (after the start)",
                    scratch.len() - 1
                ),
                "1.6 s scratch -> 0.15 s incremental",
                format!(
                    "{:.3} ms scratch -> {:.3} ms incremental",
                    ms(scratch_mean),
                    ms(incremental_mean)
                ),
                "a 2026 CPU and compiled Rust against MATLAB on a Pentium 4; compare the ratio",
            ),
            ReportRow::new(
                "Fig. 2-5(b) cost-map time reduction",
                "-90%",
                format!("{:.0}%", -100.0 * (1.0 - incremental_mean / scratch_mean)),
                "on 3 obstacles our scratch build is already fast, so the incremental \
                 update's fixed costs (four moved vehicles at every replan, the map's repair) \
                 weigh more",
            ),
            ReportRow::new(
                "Fig. 2-5(b) cost-map time reduction, scenario events only (no vehicle moves)",
                "-90%",
                format!(
                    "{:.0}% ({:.3} ms -> {:.3} ms)",
                    -100.0 * (1.0 - replay_incremental / replay_scratch),
                    ms(replay_scratch),
                    ms(replay_incremental)
                ),
                "the events alone touch few nodes; the moved vehicles are what the loop adds",
            ),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}
