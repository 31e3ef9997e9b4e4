//! Figs. 4-7 and 4-8 (sec. 4.3.3): mean uncertainty and targets found over 500 steps of the
//! static scenario, tree planner against random search, over many seeds.

use anyhow::Result;
use uavplan_search_track::StepRecord;

use super::fig4_runs::{Runs, TreeAgainstRandom};
use crate::{Context, Figure, FigureOutput, ReportRow};

/// Fig. 4-7.
pub(crate) struct Fig4_7;

/// Fig. 4-8.
pub(crate) struct Fig4_8;

const SCENARIO: &str = "fig4-5";

impl Figure for Fig4_7 {
    fn id(&self) -> &'static str {
        "fig4-7"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-7: mean uncertainty, tree planner against random search (static targets)"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let both = TreeAgainstRandom::of(SCENARIO, ctx)?;
        let tree = &both.tree;
        let (svg, csv) = both.curve_figure(
            self.title(),
            "mean uncertainty (%)",
            |r| r.mean_uncertainty,
            100.0,
        )?;
        let end = |r: &[StepRecord]| r.last().map_or(0.0, |s| s.mean_uncertainty);
        let rows = vec![ReportRow::new(
            format!(
                "Fig. 4-7 mean uncertainty after {} steps, tree (random); mean +- sd [min, max] over {} seeds",
                tree.steps(),
                tree.seeds()
            ),
            "7.5% (random 23%), one run",
            both.describe_per_seed(end, 100.0, 1, "%"),
            format!(
                "{}the footprint width (18 cells) is ours, calibrated so that random search lands near the thesis's 23%; \
                 the tree's remaining gap is the overlap of a 3-step horizon",
                tree.quick_note(ctx)
            ),
        )];
        Ok(FigureOutput { svg, csv, rows })
    }
}

impl Figure for Fig4_8 {
    fn id(&self) -> &'static str {
        "fig4-8"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-8: targets found, tree planner against random search (static targets)"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let both = TreeAgainstRandom::of(SCENARIO, ctx)?;
        let (tree, random) = (&both.tree, &both.random);
        let (svg, csv) =
            both.curve_figure(self.title(), "targets found", |r| r.found as f64, 1.0)?;
        let found = |r: &[StepRecord]| r.last().map_or(0.0, |s| s.found as f64);
        let all = tree.targets as f64;
        let all_found = |runs: &Runs| {
            runs.records
                .iter()
                .filter(|r| r.last().is_some_and(|s| s.found as f64 == all))
                .count()
        };
        let rows = vec![
            ReportRow::new(
                format!(
                    "Fig. 4-8 targets found after {} steps of {}, tree (random)",
                    tree.steps(),
                    tree.targets
                ),
                "8 (random 6), one run",
                both.describe_per_seed(found, 1.0, 1, ""),
                format!(
                    "{}a target read as a miss three times in a row can be passed over",
                    tree.quick_note(ctx)
                ),
            ),
            ReportRow::new(
                "Fig. 4-8 seeds in which every target is found, tree (random)",
                "-",
                format!(
                    "{} of {} ({} of {})",
                    all_found(tree),
                    tree.seeds(),
                    all_found(random),
                    random.seeds()
                ),
                "",
            ),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}
