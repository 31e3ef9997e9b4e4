//! Figs. 4-7 and 4-8 (sec. 4.3.3): mean uncertainty and targets found over 500 steps of the
//! static scenario, tree planner against random search, over many seeds.

use anyhow::Result;

use super::fig4_runs::{
    Axis, Runs, Step, TreeAgainstRandom, finished_rows, full_run_note, measured_at,
};
use crate::{Context, Figure, FigureOutput, ReportRow};

/// Fig. 4-7.
pub(crate) struct Fig4_7;

/// Fig. 4-8.
pub(crate) struct Fig4_8;

const SCENARIO: &str = "fig4-5";

/// The thesis reads Figs. 4-7 and 4-8 at the end of its 500-step run.
const THESIS_STEP: u64 = 500;

/// The full run's values (20 seeds, step 500), measured once with
/// `cargo xtask reproduce-figures --only fig4-7` (and `fig4-8`); quick rows quote them, and
/// a full run checks them ([`full_run_note`]).
const FULL_UNCERTAINTY: &str = "10.8% +- 0.3 [10.4, 11.2] (24.2% +- 2.1 [20.3, 29.3]) at step 500";
const FULL_FOUND: &str = "8.0 +- 0.2 [7.0, 8.0] (5.9 +- 1.1 [4.0, 8.0]) by step 500";
const FULL_ALL_FOUND: &str = "19 of 20 (1 of 20) by step 500";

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
            Axis::uncertainty_percent(),
            |s| s.record.mean_uncertainty,
            100.0,
        )?;
        let end = |r: &[Step]| r.last().map_or(0.0, |s| s.record.mean_uncertainty);
        let ours = both.describe_per_seed(end, 100.0, 1, "%");
        let at = format!("at step {}", tree.steps());
        let rows = vec![ReportRow::new(
            format!(
                "Fig. 4-7 mean uncertainty at {}, tree (random); mean +- sd [min, max] over {} seeds",
                measured_at(tree, THESIS_STEP),
                tree.seeds()
            ),
            "7.5% (random 23%) at step 500, one run",
            ours.clone(),
            format!(
                "{}the footprint width (18 cells) is ours, calibrated so that random search lands near the thesis's 23%; \
                 the tree ends above the thesis's 7.5% in every seed, a gap we have not explained (the \
                 objectives' regions and normalisation are our reading of eq. 4.5-4.11, docs/search-track.md); {}",
                tree.quick_note(ctx),
                full_run_note(ctx, self.id(), FULL_UNCERTAINTY, &ours, &at)?,
            ),
        )
        // The thesis's one run of each planner within our seeds' range.
        .differs_if({
            let (tree_end, random_end) = (tree.per_seed(end), both.random.per_seed(end));
            !((tree_end.min..=tree_end.max).contains(&0.075)
                && (random_end.min..=random_end.max).contains(&0.23))
        })];
        Ok(FigureOutput {
            svg,
            csv,
            rows: finished_rows(ctx, rows),
        })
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
        let all = tree.targets;
        let (svg, csv) = both.curve_figure(
            self.title(),
            Axis::count("targets found", all, format!("all {all} targets")),
            |s| s.record.found as f64,
            1.0,
        )?;
        let found = |r: &[Step]| r.last().map_or(0.0, |s| s.record.found as f64);
        let all_found = |runs: &Runs| {
            runs.records
                .iter()
                .filter(|r| r.last().is_some_and(|s| s.record.found == all))
                .count()
        };
        let by = format!("by step {}", tree.steps());
        let ours_found = both.describe_per_seed(found, 1.0, 1, "");
        let ours_all_found = format!(
            "{} of {} ({} of {})",
            all_found(tree),
            tree.seeds(),
            all_found(random),
            random.seeds()
        );
        let rows = vec![
            ReportRow::new(
                format!(
                    "Fig. 4-8 targets found by {}, of {all}, tree (random)",
                    measured_at(tree, THESIS_STEP)
                ),
                "8 (random 6) by step 500, one run",
                ours_found.clone(),
                format!(
                    "{}a target read as a miss three times in a row can be passed over; {}",
                    tree.quick_note(ctx),
                    full_run_note(ctx, self.id(), FULL_FOUND, &ours_found, &by)?,
                ),
            )
            // The thesis's one run of each planner within our seeds' range.
            .differs_if({
                let (tree_found, random_found) = (tree.per_seed(found), random.per_seed(found));
                !((tree_found.min..=tree_found.max).contains(&8.0)
                    && (random_found.min..=random_found.max).contains(&6.0))
            }),
            ReportRow::new(
                format!(
                    "Fig. 4-8 seeds in which every target is found by {}, tree (random)",
                    measured_at(tree, THESIS_STEP)
                ),
                "- (its one run: tree yes, random no)",
                ours_all_found.clone(),
                format!(
                    "{}{}",
                    tree.quick_note(ctx),
                    full_run_note(ctx, self.id(), FULL_ALL_FOUND, &ours_all_found, &by)?
                ),
            ),
        ];
        Ok(FigureOutput {
            svg,
            csv,
            rows: finished_rows(ctx, rows),
        })
    }
}
