//! `rhta-mission`: the task assigner in the mission loop. The shipped dynamic scenarios flown
//! with RHTA (the thesis's planner, m = 2) and with the greedy and the exact baselines in its
//! place (`uavplan run --assigner`), each measured by what its visits earned, discounted to
//! the start as RHTA scores a visit. The thesis gives no such comparison.

use std::time::Instant;

use anyhow::{Context as _, Result, ensure};
use uavplan_mission::{Assigner, MissionOptions, MissionReport, run_mission};

use super::fig2_mission::load_scenario;
use crate::{Context, Figure, FigureOutput, ReportRow, build_profile, chart, csv};

/// The figure.
pub(crate) struct RhtaMission;

/// The scenarios flown.
const SCENARIOS: [&str; 2] = ["fig2-4", "fig5-4"];

/// The assigners, in the chart's order.
const ASSIGNERS: [Assigner; 3] = [Assigner::Rhta, Assigner::Greedy, Assigner::Exact];

/// One flight: its report and its wall time.
struct Flight {
    assigner: Assigner,
    report: MissionReport,
    seconds: f64,
}

impl Flight {
    /// The replans that fell back to greedy because the assigner failed.
    fn fallbacks(&self) -> usize {
        self.report
            .replans
            .iter()
            .filter(|r| r.fallback.is_some())
            .count()
    }
}

impl Figure for RhtaMission {
    fn id(&self) -> &'static str {
        "rhta-mission"
    }

    fn title(&self) -> &'static str {
        "RHTA in the mission loop against the greedy and exact baselines: what the visits earned"
    }

    /// The same in the quick run: the slowest flight, the exact assigner on fig5-4, takes
    /// seconds (its petal enumeration runs to the cap at two replans).
    fn run(&self, _ctx: &Context) -> Result<FigureOutput> {
        let mut flights: Vec<(&str, Vec<Flight>)> = Vec::new();
        for name in SCENARIOS {
            let scenario = load_scenario(name)?;
            let mut of_scenario = Vec::new();
            for assigner in ASSIGNERS {
                let options = MissionOptions {
                    assigner,
                    ..MissionOptions::default()
                };
                let start = Instant::now();
                let report = run_mission(&scenario, &options)
                    .with_context(|| format!("flying {name} with the {assigner} assigner"))?;
                of_scenario.push(Flight {
                    assigner,
                    report,
                    seconds: start.elapsed().as_secs_f64(),
                });
            }
            flights.push((name, of_scenario));
        }

        // Bars: how far each assigner's discounted earnings fall short of the best of its
        // scenario, in percent of it, so that scenarios of different worth share one axis
        // and differences of a percent show.
        let labels: Vec<String> = flights
            .iter()
            .map(|(name, of)| {
                let best_by: Vec<&str> = of
                    .iter()
                    .filter(|f| f.report.earned.discounted >= best(of) - 1e-9)
                    .map(|f| f.assigner.name())
                    .collect();
                let fell_back: String = of
                    .iter()
                    .filter(|f| f.fallbacks() > 0)
                    .map(|f| {
                        format!(
                            "; {} fell back {}/{}",
                            f.assigner,
                            f.fallbacks(),
                            f.report.replans.len()
                        )
                    })
                    .collect();
                format!(
                    "{name}: best {} {:.1}{fell_back}",
                    best_by.join(" and "),
                    best(of)
                )
            })
            .collect();
        // Every assigner is flown on every scenario, in ASSIGNERS order.
        let series: Vec<(String, Vec<f64>)> = ASSIGNERS
            .iter()
            .enumerate()
            .map(|(k, assigner)| {
                let short = flights
                    .iter()
                    .map(|(_, of)| 100.0 * (best(of) - of[k].report.earned.discounted) / best(of))
                    .collect();
                (assigner.name().to_owned(), short)
            })
            .collect();
        let svg = chart::grouped_bar_chart(
            "What the visits earned, discounted to the start: each assigner short of the \
             scenario's best (no bar: the best)",
            &labels,
            &series,
            "short of the best assigner's earnings (%)",
        )?;

        let csv = csv::to_string(
            &[
                "scenario",
                "assigner",
                "visits",
                "value",
                "discounted",
                "first_plan_score",
                "replans",
                "fallbacks",
                "seconds",
            ],
            flights.iter().flat_map(|(name, of)| {
                of.iter().map(move |f| {
                    vec![
                        (*name).to_owned(),
                        f.assigner.name().to_owned(),
                        f.report.visited.len().to_string(),
                        format!("{:.3}", f.report.earned.value),
                        format!("{:.4}", f.report.earned.discounted),
                        format!("{:.4}", first_plan(&f.report)),
                        f.report.replans.len().to_string(),
                        f.fallbacks().to_string(),
                        format!("{:.6}", f.seconds),
                    ]
                })
            }),
        );

        let build = build_profile();
        let mut rows = Vec::new();
        for (name, of) in &flights {
            let rhta = of
                .iter()
                .find(|f| f.assigner == Assigner::Rhta)
                .context("RHTA is flown on every scenario")?;
            let discount = rhta.report.earned.discount;
            ensure!(
                of.iter().all(|f| f.report.earned.discount == discount),
                "{name}: every flight discounts alike"
            );
            let ours: Vec<String> = of
                .iter()
                .map(|f| {
                    format!(
                        "{} {:.1} ({} visits, first plan {:.1}, flown in {})",
                        f.assigner,
                        f.report.earned.discounted,
                        f.report.visited.len(),
                        first_plan(&f.report),
                        duration(f.seconds)
                    )
                })
                .collect();
            let horizon = MissionOptions::default().rhta.horizon;
            let mut notes = vec![format!(
                "{build}; default options (RHTA m = {horizon}, discount {discount} per second); earned: \
                 each visit's value times discount^t, t from the start; first plan: the score \
                 of the start's plan, as the assigner measured it; the greedy assigner takes each \
                 vehicle's best next target by discounted score, round by round; the exact one \
                 solves one MILP over every ordered subset of targets"
            )];
            let fallbacks: Vec<String> = of
                .iter()
                .filter(|f| f.fallbacks() > 0)
                .map(|f| {
                    format!(
                        "the {} assigner fell back to greedy at {} of {} replans (its error: {})",
                        f.assigner,
                        f.fallbacks(),
                        f.report.replans.len(),
                        f.report
                            .replans
                            .iter()
                            .find_map(|r| r.fallback.as_deref())
                            .unwrap_or_default()
                    )
                })
                .collect();
            notes.extend(fallbacks);
            let greedy = of.iter().find(|f| f.assigner == Assigner::Greedy);
            if let Some(greedy) = greedy {
                let (r, g) = (
                    rhta.report.earned.discounted,
                    greedy.report.earned.discounted,
                );
                notes.push(if r >= g {
                    format!("RHTA earns {:.2}% more than greedy", 100.0 * (r - g) / g)
                } else {
                    format!(
                        "RHTA earns {:.2}% less than greedy: RHTA is a heuristic too (it \
                         commits the first target of each chosen petal and values the rest \
                         with a cost-to-go)",
                        100.0 * (g - r) / g
                    )
                });
            }
            rows.push(ReportRow::new(
                format!("{name}: what the visits earned, discounted to the start, per assigner"),
                "-",
                ours.join("; "),
                notes.join("; "),
            ));
        }
        Ok(FigureOutput { svg, csv, rows })
    }
}

/// The score of the start's plan, as its assigner measured it.
fn first_plan(report: &MissionReport) -> f64 {
    report.replans.first().map_or(0.0, |r| r.score)
}

/// A wall time: milliseconds below a second.
fn duration(seconds: f64) -> String {
    if seconds < 0.01 {
        format!("{:.2} ms", 1e3 * seconds)
    } else if seconds < 1.0 {
        format!("{:.0} ms", 1e3 * seconds)
    } else {
        format!("{seconds:.1} s")
    }
}

/// The best discounted earnings among `flights`.
fn best(flights: &[Flight]) -> f64 {
    flights
        .iter()
        .map(|f| f.report.earned.discounted)
        .fold(0.0, f64::max)
}
