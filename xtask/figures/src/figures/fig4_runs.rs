//! The runs behind the ch. 4 figures: every shipped search scenario flown by the tree planner
//! and by random search over many seeds (in parallel), cached so that the figures that share
//! runs (4-7/4-8, 4-13 to 4-17) compute them once; the statistics over seeds; and the chart
//! both planners' curves share (one hue per planner: the mean over seeds as a line on top of
//! the band of the smallest and largest seed, and seed 0's run dashed, the one run the thesis
//! draws).

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

use anyhow::{Context as _, Result, bail};
use rayon::prelude::*;
use uavplan_mission::SearchScenario;
use uavplan_search_track::{PlannerKind, SearchSimulation, StepRecord, TargetClass};

use super::statistics::Summary;
use crate::chart::{Band, LineChart, RGBColor, Series, SeriesLabelPosition, Style};
use crate::{Context, ReportRow, Verdict};

/// Seeds of a full run (the issue asks for at least 20) and of a quick one.
const SEEDS: u64 = 20;
const QUICK_SEEDS: u64 = 4;

/// The tree planner's hue (blue) and random search's (vermillion) in every ch. 4 chart.
pub(crate) const TREE_COLOUR: RGBColor = RGBColor(0, 114, 178);
pub(crate) const RANDOM_COLOUR: RGBColor = RGBColor(213, 94, 0);

/// One step of one run: the simulation's record, and what the figures count from the
/// targets' true kind beside their classification and tracking.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Step {
    pub(crate) record: StepRecord,
    /// Static targets classified static: the right call (Fig. 4-15).
    pub(crate) static_called_static: usize,
    /// Moving targets classified static: a wrong call, which `record.classified_static`
    /// counts too.
    pub(crate) moving_called_static: usize,
    /// Static targets classified moving: the other wrong call.
    pub(crate) static_called_moving: usize,
    /// Moving targets tracked in this step (`record.tracked` counts static ones too).
    pub(crate) moving_tracked: usize,
}

impl Step {
    fn of(simulation: &SearchSimulation, record: StepRecord) -> Step {
        let mut step = Step {
            record,
            static_called_static: 0,
            moving_called_static: 0,
            static_called_moving: 0,
            moving_tracked: 0,
        };
        for target in simulation.targets() {
            match (target.moving, target.class) {
                (false, Some(TargetClass::Static)) => step.static_called_static += 1,
                (true, Some(TargetClass::Static)) => step.moving_called_static += 1,
                (false, Some(TargetClass::Moving)) => step.static_called_moving += 1,
                _ => {}
            }
            if target.moving && target.tracked {
                step.moving_tracked += 1;
            }
        }
        step
    }
}

/// The records of every seed of one scenario and planner.
pub(crate) struct Runs {
    /// `records[seed][step]`, step 0 (the start) to the last.
    pub(crate) records: Vec<Vec<Step>>,
    /// The number of targets.
    pub(crate) targets: usize,
    /// Of them, static.
    pub(crate) static_targets: usize,
    /// The steps of the scenario, which a full run flies (the thesis's run length).
    pub(crate) full_steps: u64,
}

/// How a target tracked again treats what its fan raised while it was not.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Reacquisition {
    /// As the scenario says (the shipped ones: the cells clear only as the sensor sweeps
    /// them).
    AsScenario,
    /// The cells go back to where they were before the fan raised them
    /// (`SpreadingParameters::clear_on_reacquire`, sec. 4.4.3's "cleared up").
    Clears,
}

type Key = (&'static str, bool, bool, Reacquisition);

fn cache() -> &'static Mutex<HashMap<Key, Arc<Runs>>> {
    static CACHE: OnceLock<Mutex<HashMap<Key, Arc<Runs>>>> = OnceLock::new();
    CACHE.get_or_init(Mutex::default)
}

/// The shipped search scenario `name` (e.g. `fig4-5`).
pub(crate) fn scenario(name: &str) -> Result<SearchScenario> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/search")
        .join(format!("{name}.ron"));
    Ok(SearchScenario::load(&path)?)
}

/// The steps a run of `scenario` takes: the scenario's, or a fifth of them when quick.
pub(crate) fn steps(scenario: &SearchScenario, ctx: &Context) -> u64 {
    if ctx.quick {
        (scenario.steps / 5).max(1)
    } else {
        scenario.steps
    }
}

/// The runs of scenario `name` with `planner` (cached).
pub(crate) fn runs(name: &'static str, planner: PlannerKind, ctx: &Context) -> Result<Arc<Runs>> {
    runs_with(name, planner, Reacquisition::AsScenario, ctx)
}

/// The runs of scenario `name` with `planner` and `reacquisition` (cached).
pub(crate) fn runs_with(
    name: &'static str,
    planner: PlannerKind,
    reacquisition: Reacquisition,
    ctx: &Context,
) -> Result<Arc<Runs>> {
    let key = (name, planner == PlannerKind::Tree, ctx.quick, reacquisition);
    if let Some(runs) = cache().lock().expect("no panic while locked").get(&key) {
        return Ok(Arc::clone(runs));
    }
    let mut scenario = scenario(name)?;
    if reacquisition == Reacquisition::Clears {
        scenario.parameters.spreading.clear_on_reacquire = true;
    }
    let world = scenario.world();
    let steps = steps(&scenario, ctx);
    let seeds = if ctx.quick { QUICK_SEEDS } else { SEEDS };
    let records = (0..seeds)
        .into_par_iter()
        .map(|seed| {
            let mut simulation =
                SearchSimulation::new(&world, &scenario.parameters, planner, seed)?;
            let mut record = vec![Step::of(&simulation, simulation.record())];
            for _ in 0..steps {
                let step = simulation.advance();
                record.push(Step::of(&simulation, step));
            }
            Ok(record)
        })
        .collect::<Result<Vec<_>>>()
        .with_context(|| format!("running {name}"))?;
    let static_targets = world
        .targets
        .iter()
        .filter(|t| matches!(t.motion, uavplan_search_track::Motion::Static(_)))
        .count();
    let runs = Arc::new(Runs {
        records,
        targets: world.targets.len(),
        static_targets,
        full_steps: scenario.steps,
    });
    cache()
        .lock()
        .expect("no panic while locked")
        .insert(key, Arc::clone(&runs));
    Ok(runs)
}

impl Runs {
    /// The spread over seeds of `value` at every step.
    pub(crate) fn per_step(&self, value: impl Fn(&Step) -> f64) -> Vec<Summary> {
        let steps = self.records[0].len();
        (0..steps)
            .map(|k| {
                let values: Vec<f64> = self.records.iter().map(|r| value(&r[k])).collect();
                Summary::of(&values)
            })
            .collect()
    }

    /// The spread over seeds of `value` of each seed's whole record.
    pub(crate) fn per_seed(&self, value: impl Fn(&[Step]) -> f64) -> Summary {
        let values: Vec<f64> = self.records.iter().map(|r| value(r)).collect();
        Summary::of(&values)
    }

    /// The number of seeds.
    pub(crate) fn seeds(&self) -> usize {
        self.records.len()
    }

    /// The steps of each seed's run (its records but the start).
    pub(crate) fn steps(&self) -> usize {
        self.records[0].len() - 1
    }

    /// The note that opens a quick run's report rows, or nothing: where the run stops, and
    /// that the full run measures at the thesis's step.
    pub(crate) fn quick_note(&self, ctx: &Context) -> String {
        if ctx.quick {
            format!(
                "quick run: {} seeds, stops at step {} of the thesis's {}, not comparable (the full run, {SEEDS} seeds, measures at the thesis's step); ",
                self.seeds(),
                self.steps(),
                self.full_steps
            )
        } else {
            String::new()
        }
    }
}

/// Every `stride`-th point of a per-step curve, and the last, as (step, value).
pub(crate) fn thinned(values: &[f64], stride: usize) -> Vec<(f64, f64)> {
    let last = values.len().saturating_sub(1);
    values
        .iter()
        .enumerate()
        .filter(|(k, _)| k % stride.max(1) == 0 || *k == last)
        .map(|(k, &v)| (k as f64, v))
        .collect()
}

/// The stride that leaves about 100 points of a curve of `steps` steps.
pub(crate) fn stride(steps: usize) -> usize {
    (steps / 100).max(1)
}

/// Adds one planner's curve to `chart`: the band from the smallest to the largest seed, and
/// the mean over seeds as a solid line (add every band before the means, so that the means
/// are drawn on top). Values are `scale`d.
pub(crate) fn with_band(
    chart: LineChart,
    name: &str,
    curve: &[Summary],
    colour: RGBColor,
    scale: f64,
) -> LineChart {
    let stride = stride(curve.len());
    let band = curve
        .iter()
        .enumerate()
        .filter(|(k, _)| k % stride == 0 || *k + 1 == curve.len())
        .map(|(k, s)| (k as f64, scale * s.min, scale * s.max))
        .collect();
    chart.band(Band::new(
        format!("{name}, min-max of {} seeds", curve[0].count),
        band,
        colour,
    ))
}

/// Adds one planner's mean over seeds as a solid line of `colour`, `scale`d.
pub(crate) fn with_mean(
    chart: LineChart,
    name: &str,
    curve: &[Summary],
    colour: RGBColor,
    scale: f64,
) -> LineChart {
    let values: Vec<f64> = curve.iter().map(|s| scale * s.mean).collect();
    chart.series(
        Series::new(
            format!("{name}, mean of {} seeds", curve[0].count),
            thinned(&values, stride(curve.len())),
        )
        .style(Style::Line)
        .colour(colour)
        .width(3),
    )
}

/// The CSV of per-step spreads: `step`, then `<name>_mean`, `_sd`, `_min`, `_max` of each
/// named curve, `scale`d.
pub(crate) fn curves_csv<Name: AsRef<str>>(curves: &[(Name, &[Summary])], scale: f64) -> String {
    let mut header = vec!["step".to_owned()];
    for (name, _) in curves {
        for statistic in ["mean", "sd", "min", "max"] {
            header.push(format!("{}_{statistic}", name.as_ref()));
        }
    }
    let steps = curves.iter().map(|(_, c)| c.len()).min().unwrap_or(0);
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    crate::csv::to_string(
        &header,
        (0..steps).map(|k| {
            let mut row = vec![k.to_string()];
            for (_, curve) in curves {
                let s = curve[k];
                for v in [s.mean, s.sd, s.min, s.max] {
                    row.push(format!("{:.4}", scale * v));
                }
            }
            row
        }),
    )
}

/// The y axis of a [`TreeAgainstRandom::curve_figure`]: its label, the physical maximum
/// (after scaling: 100 for an uncertainty in percent, the number of targets for a count),
/// a reference line with its label (the total to reach), and the corner where the legend
/// leaves the curves alone (none: under the axis).
pub(crate) struct Axis<'a> {
    pub(crate) label: &'a str,
    pub(crate) max: f64,
    pub(crate) line: Option<(f64, String)>,
    pub(crate) legend: Option<SeriesLabelPosition>,
}

impl Axis<'_> {
    /// An axis of mean uncertainty in percent, 0 to 100, for curves that fall (the legend
    /// goes top right).
    pub(crate) fn uncertainty_percent() -> Axis<'static> {
        Axis {
            label: "mean uncertainty (%)",
            max: 100.0,
            line: None,
            legend: Some(SeriesLabelPosition::UpperRight),
        }
    }

    /// An axis of a count that rises to `total` (0 to a little above it, with a line at it;
    /// rising curves leave no corner free in both quick and full runs, so the legend goes
    /// under the axis).
    pub(crate) fn count<'a>(label: &'a str, total: usize, line_label: String) -> Axis<'a> {
        Axis {
            label,
            max: total as f64 + 0.5,
            line: Some((total as f64, line_label)),
            legend: None,
        }
    }
}

/// The tree planner's and random search's runs of one scenario: what every comparison figure
/// of ch. 4 plots and reports side by side.
pub(crate) struct TreeAgainstRandom {
    pub(crate) tree: Arc<Runs>,
    pub(crate) random: Arc<Runs>,
}

impl TreeAgainstRandom {
    /// Both planners' runs of scenario `name` (cached).
    pub(crate) fn of(name: &'static str, ctx: &Context) -> Result<TreeAgainstRandom> {
        TreeAgainstRandom::with(name, Reacquisition::AsScenario, ctx)
    }

    /// Both planners' runs of scenario `name` with `reacquisition` (cached).
    pub(crate) fn with(
        name: &'static str,
        reacquisition: Reacquisition,
        ctx: &Context,
    ) -> Result<TreeAgainstRandom> {
        Ok(TreeAgainstRandom {
            tree: runs_with(name, PlannerKind::Tree, reacquisition, ctx)?,
            random: runs_with(name, PlannerKind::Random, reacquisition, ctx)?,
        })
    }

    /// A chart and CSV of `value` against the step for both planners ([`Curves::chart`],
    /// [`Curves::named`]), each `scale`d (100 for percent).
    pub(crate) fn curve_figure(
        &self,
        title: &str,
        axis: Axis<'_>,
        value: impl Fn(&Step) -> f64 + Copy,
        scale: f64,
    ) -> Result<(String, String)> {
        let curves = self.curves(value);
        let svg = curves.chart(title, &axis, scale).to_svg()?;
        Ok((svg, curves_csv(&curves.named(""), scale)))
    }

    /// Both planners' curves of `value` against the step.
    pub(crate) fn curves(&self, value: impl Fn(&Step) -> f64 + Copy) -> Curves {
        let seed_0 = |runs: &Runs| -> Vec<Summary> {
            runs.records.first().map_or(Vec::new(), |record| {
                record.iter().map(|s| Summary::of(&[value(s)])).collect()
            })
        };
        Curves {
            tree: self.tree.per_step(value),
            random: self.random.per_step(value),
            tree_seed_0: seed_0(&self.tree),
            random_seed_0: seed_0(&self.random),
        }
    }

    /// `tree (random)`: the spread over seeds of `value` of each seed's whole record, for the
    /// tree planner and in brackets for random search, as [`describe`] writes them.
    pub(crate) fn describe_per_seed(
        &self,
        value: impl Fn(&[Step]) -> f64 + Copy,
        scale: f64,
        digits: usize,
        unit: &str,
    ) -> String {
        format!(
            "{} ({})",
            describe(self.tree.per_seed(value), scale, digits, unit),
            describe(self.random.per_seed(value), scale, digits, unit)
        )
    }
}

/// Both planners' curves of one quantity against the step: the spread over seeds at each
/// step, and seed 0's run (the one run the thesis draws).
pub(crate) struct Curves {
    tree: Vec<Summary>,
    random: Vec<Summary>,
    tree_seed_0: Vec<Summary>,
    random_seed_0: Vec<Summary>,
}

impl Curves {
    /// The chart: the mean over seeds on top of the band of the smallest and largest seed,
    /// and seed 0's run dashed, each `scale`d.
    pub(crate) fn chart(&self, title: &str, axis: &Axis<'_>, scale: f64) -> LineChart {
        let mut chart = LineChart::new(title, "step", axis.label)
            .y_min(0.0)
            .y_max(axis.max);
        chart = match &axis.legend {
            Some(corner) => chart.legend(corner.clone()),
            None => chart.legend_below(),
        };
        chart = with_band(chart, "tree", &self.tree, TREE_COLOUR, scale);
        chart = with_band(chart, "random", &self.random, RANDOM_COLOUR, scale);
        // The thesis draws one run: seed 0's, thin and dashed, under the means (the mean over
        // seeds averages its swings away).
        for (name, run, colour) in [
            ("tree", &self.tree_seed_0, TREE_COLOUR),
            ("random", &self.random_seed_0, RANDOM_COLOUR),
        ] {
            let points: Vec<(f64, f64)> = run
                .iter()
                .enumerate()
                .map(|(step, s)| (step as f64, scale * s.mean))
                .collect();
            chart = chart.series(
                Series::new(format!("{name}, one run (seed 0)"), points)
                    .style(Style::Dashed)
                    .colour(colour)
                    .width(1),
            );
        }
        chart = with_mean(chart, "tree", &self.tree, TREE_COLOUR, scale);
        chart = with_mean(chart, "random", &self.random, RANDOM_COLOUR, scale);
        if let Some((y, label)) = &axis.line {
            chart = chart.horizontal_line(*y, label.clone());
        }
        chart
    }

    /// The curves as [`curves_csv`] takes them: `<prefix>tree`, `<prefix>random`,
    /// `<prefix>tree_seed_0` and `<prefix>random_seed_0`.
    pub(crate) fn named(&self, prefix: &str) -> Vec<(String, &[Summary])> {
        [
            ("tree", &self.tree),
            ("random", &self.random),
            ("tree_seed_0", &self.tree_seed_0),
            ("random_seed_0", &self.random_seed_0),
        ]
        .into_iter()
        .map(|(name, curve)| (format!("{prefix}{name}"), curve.as_slice()))
        .collect()
    }

    /// The lowest and highest value the chart draws (the bands' edges and seed 0's runs),
    /// `scale`d: for charts beside it to share its scale ([`LineChart::y_covers`]).
    pub(crate) fn span(&self, scale: f64) -> (f64, f64) {
        [
            &self.tree,
            &self.random,
            &self.tree_seed_0,
            &self.random_seed_0,
        ]
        .into_iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), s| {
            (low.min(scale * s.min), high.max(scale * s.max))
        })
    }
}

/// `mean +- sd [min, max]` of a spread, each `scale`d, with `digits` decimals and `unit`.
pub(crate) fn describe(spread: Summary, scale: f64, digits: usize, unit: &str) -> String {
    format!(
        "{:.digits$}{unit} +- {:.digits$} [{:.digits$}, {:.digits$}]",
        scale * spread.mean,
        scale * spread.sd,
        scale * spread.min,
        scale * spread.max
    )
}

/// The first step of each seed's run at which `reached` holds, for the seeds that reach it.
pub(crate) fn first_steps(runs: &Runs, reached: impl Fn(&Step) -> bool) -> Vec<f64> {
    runs.records
        .iter()
        .filter_map(|r| r.iter().find(|s| reached(s)).map(|s| s.record.step as f64))
        .collect()
}

/// The first step of each seed's run at which `reached` holds, described over the seeds
/// that reach it, with how many never do by the run's last step.
pub(crate) fn describe_first_step(runs: &Runs, reached: impl Fn(&Step) -> bool) -> String {
    let firsts = first_steps(runs, reached);
    let never = runs.seeds() - firsts.len();
    let never = if never == 0 {
        String::new()
    } else {
        format!(
            "; never by step {} in {never} of {}",
            runs.steps(),
            runs.seeds()
        )
    };
    if firsts.is_empty() {
        format!("never by step {} ({} seeds)", runs.steps(), runs.seeds())
    } else {
        format!(
            "step {} over {} seed{}{never}",
            describe(Summary::of(&firsts), 1.0, 0, ""),
            firsts.len(),
            if firsts.len() == 1 { "" } else { "s" }
        )
    }
}

/// The rows as the report takes them: each why-cell, built of clauses that each end in "; ",
/// rid of the last separator; and in a quick run every verdict "no comparison", since its
/// values are at another step than the thesis's.
pub(crate) fn finished_rows(ctx: &Context, rows: Vec<ReportRow>) -> Vec<ReportRow> {
    rows.into_iter()
        .map(|mut row| {
            row.why_differs = row.why_differs.trim_end_matches("; ").to_owned();
            if ctx.quick {
                row.verdict = Verdict::NoComparison;
            }
            row
        })
        .collect()
}

/// "step N (thesis: step T)": where a row's value of `runs` is read, beside where the
/// thesis reads its own.
pub(crate) fn measured_at(runs: &Runs, thesis_step: u64) -> String {
    format!("step {} (thesis: step {thesis_step})", runs.steps())
}

/// The note of a row whose full-run value a quick run quotes. In a quick run: `quoted`, the
/// full run's value written down here, and the command that measures it again. In a full run
/// nothing, once the quote is checked against what the run measured (`ours`, then `place`:
/// where it was read, such as `at step 500`): a model that changed under a quote fails the
/// full run with both values, so no quick run quotes a stale value.
pub(crate) fn full_run_note(
    ctx: &Context,
    id: &str,
    quoted: &str,
    ours: &str,
    place: &str,
) -> Result<String> {
    if ctx.quick {
        return Ok(format!(
            "full run (`cargo xtask reproduce-figures --only {id}`, which checks this value): {quoted}; "
        ));
    }
    let measured = if place.is_empty() {
        ours.to_owned()
    } else {
        format!("{ours} {place}")
    };
    if quoted != measured {
        bail!(
            "{id}: the quick run quotes \"{quoted}\" as a row's full-run value, but this full run \
             measures \"{measured}\": write the new value into the quote \
             (xtask/figures/src/figures/fig4_*.rs)"
        );
    }
    Ok(String::new())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn context(quick: bool) -> Context {
        Context {
            quick,
            out_dir: std::env::temp_dir(),
        }
    }

    /// A quick run quotes; a full run checks the quote and fails, naming both values, on a
    /// stale one.
    #[test]
    fn a_full_run_fails_on_a_stale_quote() {
        let quoted = "8.0 +- 0.2 [7.0, 8.0] by step 500";
        let quick = full_run_note(&context(true), "fig4-8", quoted, "6.0", "by step 100").unwrap();
        assert!(
            quick.contains(quoted) && quick.contains("--only fig4-8"),
            "{quick}"
        );
        let full = context(false);
        let ours = "8.0 +- 0.2 [7.0, 8.0]";
        assert_eq!(
            full_run_note(&full, "fig4-8", quoted, ours, "by step 500").unwrap(),
            ""
        );
        let stale = full_run_note(
            &full,
            "fig4-8",
            quoted,
            "7.9 +- 0.3 [7.0, 8.0]",
            "by step 500",
        )
        .unwrap_err()
        .to_string();
        assert!(
            stale.starts_with("fig4-8: the quick run quotes \"8.0 +- 0.2 [7.0, 8.0] by step 500\"")
                && stale.contains("measures \"7.9 +- 0.3 [7.0, 8.0] by step 500\""),
            "{stale}"
        );
        assert!(full_run_note(&full, "fig4-8", quoted, ours, "").is_err());
    }
}
