//! The runs behind the ch. 4 figures: every shipped search scenario flown by the tree planner
//! and by random search over many seeds (in parallel), cached so that the figures that share
//! runs (4-7/4-8, 4-13 to 4-17) compute them once; and the statistics over seeds.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

use anyhow::{Context as _, Result};
use rayon::prelude::*;
use uavplan_mission::SearchScenario;
use uavplan_search_track::{PlannerKind, SearchSimulation, StepRecord};

use super::statistics::Summary;
use crate::Context;

/// Seeds of a full run (the issue asks for at least 20) and of a quick one.
const SEEDS: u64 = 20;
const QUICK_SEEDS: u64 = 4;

/// The records of every seed of one scenario and planner.
pub(crate) struct Runs {
    /// `records[seed][step]`, step 0 (the start) to the last.
    pub(crate) records: Vec<Vec<StepRecord>>,
    /// The number of targets.
    pub(crate) targets: usize,
    /// Of them, static.
    pub(crate) static_targets: usize,
}

type Key = (&'static str, bool, bool);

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
    let key = (name, planner == PlannerKind::Tree, ctx.quick);
    if let Some(runs) = cache().lock().expect("no panic while locked").get(&key) {
        return Ok(Arc::clone(runs));
    }
    let scenario = scenario(name)?;
    let world = scenario.world();
    let steps = steps(&scenario, ctx);
    let seeds = if ctx.quick { QUICK_SEEDS } else { SEEDS };
    let records = (0..seeds)
        .into_par_iter()
        .map(|seed| {
            let mut simulation =
                SearchSimulation::new(&world, &scenario.parameters, planner, seed)?;
            Ok(simulation.run(steps))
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
    });
    cache()
        .lock()
        .expect("no panic while locked")
        .insert(key, Arc::clone(&runs));
    Ok(runs)
}

impl Runs {
    /// The spread over seeds of `value` at every step.
    pub(crate) fn per_step(&self, value: impl Fn(&StepRecord) -> f64) -> Vec<Summary> {
        let steps = self.records[0].len();
        (0..steps)
            .map(|k| {
                let values: Vec<f64> = self.records.iter().map(|r| value(&r[k])).collect();
                Summary::of(&values)
            })
            .collect()
    }

    /// The spread over seeds of `value` of each seed's whole record.
    pub(crate) fn per_seed(&self, value: impl Fn(&[StepRecord]) -> f64) -> Summary {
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

    /// The note that opens a quick run's report rows, or nothing.
    pub(crate) fn quick_note(&self, ctx: &Context) -> String {
        if ctx.quick {
            format!(
                "quick run: {} seeds, {} steps, not comparable; ",
                self.seeds(),
                self.steps()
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

/// The tree planner's and random search's runs of one scenario: what every comparison figure
/// of ch. 4 plots and reports side by side.
pub(crate) struct TreeAgainstRandom {
    pub(crate) tree: Arc<Runs>,
    pub(crate) random: Arc<Runs>,
}

impl TreeAgainstRandom {
    /// Both planners' runs of scenario `name` (cached).
    pub(crate) fn of(name: &'static str, ctx: &Context) -> Result<TreeAgainstRandom> {
        Ok(TreeAgainstRandom {
            tree: runs(name, PlannerKind::Tree, ctx)?,
            random: runs(name, PlannerKind::Random, ctx)?,
        })
    }

    /// A chart and CSV of `value` against the step for both planners: the mean over seeds and
    /// the band of the smallest and largest seed, each `scale`d (100 for percent).
    pub(crate) fn curve_figure(
        &self,
        title: &str,
        y_label: &str,
        value: impl Fn(&StepRecord) -> f64 + Copy,
        scale: f64,
    ) -> Result<(String, String)> {
        let tree_curve = self.tree.per_step(value);
        let random_curve = self.random.per_step(value);
        let stride = stride(tree_curve.len());
        let line = |curve: &[Summary], pick: fn(&Summary) -> f64| {
            let values: Vec<f64> = curve.iter().map(|s| scale * pick(s)).collect();
            thinned(&values, stride)
        };
        let seeds = self.tree.seeds();
        let svg = crate::chart::line_chart(
            title,
            "step",
            y_label,
            &[
                (
                    format!("tree, mean of {seeds} seeds"),
                    line(&tree_curve, |s| s.mean),
                ),
                ("tree, min".to_owned(), line(&tree_curve, |s| s.min)),
                ("tree, max".to_owned(), line(&tree_curve, |s| s.max)),
                (
                    format!("random, mean of {seeds} seeds"),
                    line(&random_curve, |s| s.mean),
                ),
                ("random, min".to_owned(), line(&random_curve, |s| s.min)),
                ("random, max".to_owned(), line(&random_curve, |s| s.max)),
            ],
        )?;
        let csv = crate::csv::to_string(
            &[
                "step",
                "tree_mean",
                "tree_sd",
                "tree_min",
                "tree_max",
                "random_mean",
                "random_sd",
                "random_min",
                "random_max",
            ],
            tree_curve
                .iter()
                .zip(&random_curve)
                .enumerate()
                .map(|(k, (t, r))| {
                    let mut row = vec![k.to_string()];
                    for s in [t, r] {
                        for v in [s.mean, s.sd, s.min, s.max] {
                            row.push(format!("{:.4}", scale * v));
                        }
                    }
                    row
                }),
        );
        Ok((svg, csv))
    }

    /// `tree (random)`: the spread over seeds of `value` of each seed's whole record, for the
    /// tree planner and in brackets for random search, as [`describe`] writes them.
    pub(crate) fn describe_per_seed(
        &self,
        value: impl Fn(&[StepRecord]) -> f64 + Copy,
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
