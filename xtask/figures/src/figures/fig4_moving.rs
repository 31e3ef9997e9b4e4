//! Figs. 4-13 to 4-18 (sec. 4.4.3): search and track with moving targets. Mean uncertainty,
//! targets found, static targets classified and the tracking history over 1000 steps of the
//! Fig. 4-11 scenario (3 moving targets), and the uncertainty with 4 moving targets
//! (Fig. 4-18); tree planner against random search, over many seeds.

use anyhow::Result;
use uavplan_search_track::{PlannerKind, StepRecord};

use super::fig4_runs::{TreeAgainstRandom, describe, runs, stride, thinned};
use super::figure_label;
use super::statistics::Summary;
use crate::{Context, Figure, FigureOutput, ReportRow, chart, csv};

/// Fig. 4-13.
pub(crate) struct Fig4_13;
/// Fig. 4-14.
pub(crate) struct Fig4_14;
/// Fig. 4-15.
pub(crate) struct Fig4_15;
/// Fig. 4-16.
pub(crate) struct Fig4_16;
/// Fig. 4-17.
pub(crate) struct Fig4_17;
/// Fig. 4-18.
pub(crate) struct Fig4_18;

const THREE_MOVING: &str = "fig4-11";
const FOUR_MOVING: &str = "fig4-18";

/// The second half of a run, where the thesis reads its steady state.
fn second_half(records: &[StepRecord]) -> &[StepRecord] {
    &records[records.len() / 2..]
}

/// The spread over time of one seed's mean uncertainty in the second half of its run: its
/// mean is where the run settles (the level), its sd how much it oscillates.
fn settling(records: &[StepRecord]) -> Summary {
    let uncertainty: Vec<f64> = second_half(records)
        .iter()
        .map(|s| s.mean_uncertainty)
        .collect();
    Summary::of(&uncertainty)
}

/// The uncertainty figure of a moving-target scenario and its settling rows.
fn uncertainty_figure(
    title: &str,
    name: &'static str,
    thesis_level: &str,
    ctx: &Context,
) -> Result<FigureOutput> {
    let both = TreeAgainstRandom::of(name, ctx)?;
    let (svg, csv) =
        both.curve_figure(title, "mean uncertainty (%)", |r| r.mean_uncertainty, 100.0)?;
    let figure = figure_label(title);
    let rows = vec![
        ReportRow::new(
            format!(
                "{figure} steady-state mean uncertainty (second half), tree (random); over {} seeds",
                both.tree.seeds()
            ),
            thesis_level.to_owned(),
            both.describe_per_seed(|r| settling(r).mean, 100.0, 1, "%"),
            format!(
                "{}the spreading model of an untracked target (rate 0.05 towards P = 0.7 over a fan \
                 of at most 15 cells) is ours: the thesis gives its shape, not its size",
                both.tree.quick_note(ctx)
            ),
        ),
        ReportRow::new(
            format!(
                "{figure} oscillation: sd over time of the uncertainty (second half), tree (random)"
            ),
            "tree settles, random oscillates with large amplitude",
            both.describe_per_seed(|r| settling(r).sd, 100.0, 1, " pts"),
            "",
        ),
    ];
    Ok(FigureOutput { svg, csv, rows })
}

impl Figure for Fig4_13 {
    fn id(&self) -> &'static str {
        "fig4-13"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-13: mean uncertainty with 3 moving targets, tree against random"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        uncertainty_figure(
            self.title(),
            THREE_MOVING,
            "settles near 30% (random: no settling)",
            ctx,
        )
    }
}

impl Figure for Fig4_18 {
    fn id(&self) -> &'static str {
        "fig4-18"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-18: mean uncertainty with 4 moving targets, tree against random"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        uncertainty_figure(self.title(), FOUR_MOVING, "settles near 35%", ctx)
    }
}

/// The first step at which `reached` holds, or the run's length when it never does.
fn first_step(records: &[StepRecord], reached: impl Fn(&StepRecord) -> bool) -> f64 {
    records
        .iter()
        .find(|r| reached(r))
        .map_or(records.len() as f64, |r| r.step as f64)
}

impl Figure for Fig4_14 {
    fn id(&self) -> &'static str {
        "fig4-14"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-14: targets found with 3 moving targets, tree against random"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let both = TreeAgainstRandom::of(THREE_MOVING, ctx)?;
        let (svg, csv) =
            both.curve_figure(self.title(), "targets found", |r| r.found as f64, 1.0)?;
        let all = both.tree.targets;
        let when = |r: &[StepRecord]| first_step(r, |s| s.found == all);
        let found = |r: &[StepRecord]| r.last().map_or(0.0, |s| s.found as f64);
        let rows = vec![
            ReportRow::new(
                format!("Fig. 4-14 targets found at the end, of {all}, tree (random)"),
                "all (random: all, later)",
                both.describe_per_seed(found, 1.0, 1, ""),
                both.tree.quick_note(ctx),
            ),
            ReportRow::new(
                "Fig. 4-14 step at which every target is found (run length if never), tree (random)",
                "about 500 (random: later)",
                both.describe_per_seed(when, 1.0, 0, ""),
                both.tree.quick_note(ctx),
            ),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}

impl Figure for Fig4_15 {
    fn id(&self) -> &'static str {
        "fig4-15"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-15: static targets classified, tree against random"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let both = TreeAgainstRandom::of(THREE_MOVING, ctx)?;
        let (svg, csv) = both.curve_figure(
            self.title(),
            "static targets classified",
            |r| r.classified_static as f64,
            1.0,
        )?;
        let statics = both.tree.static_targets;
        let when = |r: &[StepRecord]| first_step(r, |s| s.classified_static >= statics);
        let rows = vec![ReportRow::new(
            format!(
                "Fig. 4-15 step at which all {statics} static targets are classified (run length if never), tree (random)"
            ),
            "earlier for the tree (curve only)",
            both.describe_per_seed(when, 1.0, 0, ""),
            format!(
                "{}a moving target seen only while it turns back at a road's end can be classified static",
                both.tree.quick_note(ctx)
            ),
        )];
        Ok(FigureOutput { svg, csv, rows })
    }
}

/// The tracking history of one planner: seed 0's signal with its uncertainty (as the thesis
/// shows one run), and the share of steps with a target tracked over all seeds.
fn tracking_figure(title: &str, planner: PlannerKind, ctx: &Context) -> Result<FigureOutput> {
    let all = runs(THREE_MOVING, planner, ctx)?;
    let run = &all.records[0];
    let stride = stride(run.len()) / 2;
    let signal: Vec<f64> = run
        .iter()
        .map(|r| f64::from(u8::from(r.tracked > 0)))
        .collect();
    let uncertainty: Vec<f64> = run.iter().map(|r| r.mean_uncertainty).collect();
    let svg = chart::line_chart(
        title,
        "step",
        "tracked (1 = a target under track); mean uncertainty",
        &[
            ("tracked, seed 0", thinned(&signal, stride.max(1))),
            (
                "mean uncertainty, seed 0",
                thinned(&uncertainty, stride.max(1)),
            ),
        ],
    )?;
    let csv = csv::to_string(
        &["step", "tracked_targets", "mean_uncertainty"],
        run.iter().map(|r| {
            [
                r.step.to_string(),
                r.tracked.to_string(),
                format!("{:.4}", r.mean_uncertainty),
            ]
        }),
    );
    let share =
        all.per_seed(|r| r.iter().filter(|s| s.tracked > 0).count() as f64 / r.len() as f64);
    let figure = figure_label(title);
    let rows = vec![ReportRow::new(
        format!(
            "{figure} share of steps with a target under track, over {} seeds",
            all.seeds()
        ),
        "tree: frequent after step 300; random: rare, long gaps (curve only)",
        describe(share, 100.0, 1, "%"),
        all.quick_note(ctx),
    )];
    Ok(FigureOutput { svg, csv, rows })
}

impl Figure for Fig4_16 {
    fn id(&self) -> &'static str {
        "fig4-16"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-16: tracking history of the tree planner, with its uncertainty"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        tracking_figure(self.title(), PlannerKind::Tree, ctx)
    }
}

impl Figure for Fig4_17 {
    fn id(&self) -> &'static str {
        "fig4-17"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-17: tracking history of random search, with its uncertainty"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        tracking_figure(self.title(), PlannerKind::Random, ctx)
    }
}
