//! Fig. 2-5(b): cost-map time per replan of the Fig. 2-4 scenario, rebuilt from scratch
//! against updated incrementally (thesis sec. 2.3), measured in the mission loop, where each
//! replan also sees every vehicle moved; and the same on the scenario's events alone, drawn
//! beside it in pale bars.

use anyhow::{Context as _, Result};
use uavplan_mission::{Replan, ReplayReport, replay};

use super::fig2_mission::{
    CH2_MACHINES, after_start, fig2_4_flights, load_scenario, ms, replan_label,
};
use super::statistics::{Summary, mean, median};
use crate::chart::{BarChart, Bars, palette};
use crate::{Context, Figure, FigureOutput, ReportRow, Verdict, csv};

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
        // The flights Figs. 2-2 and 2-5(a) use too: one set of times for all three.
        let runs = fig2_4_flights(ctx.quick)?;
        let (report, scratch) = (runs[0].report(), &runs[0].medians);
        let incremental = &runs[1].medians;
        let flights = runs[0].reports.len();
        // The first plan builds the map either way: only the second plan on is compared.
        let compared = 1..scratch.len();
        let labels: Vec<String> = compared
            .clone()
            .map(|i| replan_label(i, report.replans[i].time))
            .collect();
        // The same comparison on the scenario's events alone (no vehicle moves), replayed
        // on the cost map without the rest of the loop: one step per event time, which is
        // one replan of the mission.
        let replays = (0..flights)
            .map(|_| replay(&scenario, false))
            .collect::<Result<Vec<_>, _>>()?;
        let steps: Vec<Vec<Replan>> = replays.iter().map(ReplayReport::replans).collect();
        let replayed =
            |i: usize, f: fn(&Replan) -> f64| median(steps.iter().map(|r| f(&r[i])).collect());
        // Per replan of the mission, the replay step at its time, if any (none at the start).
        let events_only: Vec<Option<(f64, f64)>> = report
            .replans
            .iter()
            .map(|replan| {
                let i = steps[0].iter().position(|step| step.time == replan.time)?;
                Some((
                    replayed(i, |r| r.scratch.total()),
                    replayed(i, |r| r.incremental.total()),
                ))
            })
            .collect();
        anyhow::ensure!(
            compared.clone().all(|i| events_only[i].is_some()),
            "a replan after the start has no event of the scenario at its time"
        );
        // Each measurement a pair of bars, scratch and incremental, in the same two colours:
        // solid for the mission loop, pale for the events only.
        let events_only_ms = |pick: fn((f64, f64)) -> f64| -> Vec<f64> {
            compared
                .clone()
                .filter_map(|i| events_only[i])
                .map(|e| ms(pick(e)))
                .collect()
        };
        let svg = BarChart::new(
            &format!(
                "Fig. 2-5(b): cost-map time per replan after the start, fig2-4, median of \
                 {flights} flights or replays"
            ),
            &labels,
            "cost-map time (ms)",
        )
        .series(
            Bars::new(
                "mission loop, from scratch",
                compared.clone().map(|i| ms(scratch[i].cost_map)).collect(),
            )
            .colour(palette(0)),
        )
        .series(
            Bars::new(
                "mission loop, incremental",
                compared
                    .clone()
                    .map(|i| ms(incremental[i].cost_map))
                    .collect(),
            )
            .colour(palette(1)),
        )
        .series(
            Bars::new(
                "scenario events only (replayed), from scratch",
                events_only_ms(|e| e.0),
            )
            .colour(palette(0))
            .pale(),
        )
        .series(
            Bars::new(
                "scenario events only (replayed), incremental",
                events_only_ms(|e| e.1),
            )
            .colour(palette(1))
            .pale(),
        )
        .to_svg()?;
        let reduction = |scratch: f64, incremental: f64| 100.0 * (1.0 - incremental / scratch);
        let csv = csv::to_string(
            &[
                "replan",
                "time",
                "events",
                "compared",
                "flights",
                "scratch_ms",
                "incremental_ms",
                "saving_percent",
                "events_only_scratch_ms",
                "events_only_incremental_ms",
                "events_only_saving_percent",
            ],
            (0..scratch.len()).map(|i| {
                let (s, inc) = (scratch[i].cost_map, incremental[i].cost_map);
                let mut line = vec![
                    i.to_string(),
                    report.replans[i].time.to_string(),
                    report.replans[i].trigger.clone(),
                    compared.contains(&i).to_string(),
                    flights.to_string(),
                    format!("{:.4}", ms(s)),
                    format!("{:.4}", ms(inc)),
                    format!("{:.1}", reduction(s, inc)),
                ];
                match events_only[i] {
                    Some((s, inc)) => line.extend([
                        format!("{:.4}", ms(s)),
                        format!("{:.4}", ms(inc)),
                        format!("{:.1}", reduction(s, inc)),
                    ]),
                    None => line.extend([String::new(), String::new(), String::new()]),
                }
                line
            }),
        );
        let (replay_scratch, replay_incremental) = (
            mean(compared.clone().filter_map(|i| events_only[i]).map(|e| e.0)),
            mean(compared.clone().filter_map(|i| events_only[i]).map(|e| e.1)),
        );
        // The same rebuild from scratch measured twice, in the loop and in the replay: per
        // replan, the loop's time over the replay's.
        let rebuilds = Summary::of(
            &compared
                .clone()
                .filter_map(|i| Some(scratch[i].cost_map / events_only[i]?.0))
                .collect::<Vec<_>>(),
        );
        let loop_faster = compared
            .clone()
            .filter(|&i| events_only[i].is_some_and(|e| scratch[i].cost_map < e.0))
            .count();
        let scratch_mean = mean(compared.clone().map(|i| scratch[i].cost_map));
        let incremental_mean = mean(compared.clone().map(|i| incremental[i].cost_map));
        let over = after_start(scratch.len());
        let rows = vec![
            ReportRow::new(
                format!(
                    "Fig. 2-5(b) cost-map time per replan, mean over {over}, each the median of \
                     {flights} flights (the flights of Figs. 2-2 and 2-5(a))"
                ),
                "1.6 s scratch -> 0.15 s incremental",
                format!(
                    "{:.3} ms scratch -> {:.3} ms incremental",
                    ms(scratch_mean),
                    ms(incremental_mean)
                ),
                CH2_MACHINES,
            )
            .with_verdict(Verdict::NoComparison),
            ReportRow::new(
                "Fig. 2-5(b) cost-map time reduction, of those means",
                "-90%",
                format!("{:+.0}%", -reduction(scratch_mean, incremental_mean)),
                "on 3 obstacles our scratch build is already fast, so the incremental \
                 update's fixed costs (every live vehicle has moved since the last replan and \
                 is joined again; the map's repair) weigh more",
            )
            // The thesis's 90%: within 5 points agrees (fig2-2's 15 points about its 50%
            // would let a reduction that leaves twice the thesis's 10% agree).
            .differs_if((reduction(scratch_mean, incremental_mean) - 90.0).abs() > 5.0),
            ReportRow::new(
                format!(
                    "Fig. 2-5(b) cost-map time reduction, scenario events only (no vehicle \
                     moves): the cost map alone replayed {flights} times, a measurement apart \
                     from the flights, drawn as the chart's pale bars; mean over {over}; CSV \
                     columns events_only_*"
                ),
                "-90%",
                format!(
                    "{:+.0}% ({:.3} ms -> {:.3} ms)",
                    -reduction(replay_scratch, replay_incremental),
                    ms(replay_scratch),
                    ms(replay_incremental)
                ),
                format!(
                    "the events alone touch few nodes; the moved vehicles are what the loop adds. \
                     Compare each measurement's own pair of bars, not the bars across the two: \
                     the rebuild from scratch of the same obstacles and targets (the vehicles \
                     elsewhere, so not the same graph) takes {:.2} to {:.2} times as long in \
                     the loop as in the replay, replan by replan (mean {:.2}; the loop's is the \
                     faster at {loop_faster} of {} replans). Not measured apart here, but \
                     likely: in the loop each rebuild follows the flight and the last replan's \
                     RHTA solve, which leave the caches cold, where the replay rebuilds step \
                     after step with nothing else between",
                    rebuilds.min, rebuilds.max, rebuilds.mean, rebuilds.count
                ),
            )
            .differs_if((reduction(replay_scratch, replay_incremental) - 90.0).abs() > 5.0),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}
