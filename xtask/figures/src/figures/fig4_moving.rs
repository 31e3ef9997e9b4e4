//! Figs. 4-13 to 4-18 (sec. 4.4.3): search and track with moving targets. Mean uncertainty,
//! targets found, static targets classified and the tracking history over 1000 steps of the
//! Fig. 4-11 scenario (3 moving targets), and the uncertainty with 4 moving targets
//! (Fig. 4-18); tree planner against random search, over many seeds.

use anyhow::Result;
use uavplan_search_track::PlannerKind;

use super::fig2_mission::panel_grid;
use super::fig4_runs::{
    Axis, Curves, RANDOM_COLOUR, Reacquisition, Runs, Step, TREE_COLOUR, TreeAgainstRandom,
    curves_csv, describe, describe_first_step, finished_rows, first_steps, full_run_note,
    measured_at, runs, stride, thinned, with_band, with_mean,
};
use super::figure_label;
use super::statistics::Summary;
use crate::chart::{LineChart, Series, Style, palette};
use crate::{Context, Figure, FigureOutput, ReportRow, Verdict, csv};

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

/// The thesis's runs of sec. 4.4.3 are 1000 steps long.
const THESIS_STEPS: u64 = 1000;

/// The step after which the thesis reads the tree's tracking as frequent (Fig. 4-16).
const THESIS_TRACKING_FROM: usize = 300;

/// A moving target tracked again after at least this many steps with none tracked is a
/// re-acquisition after a long gap, where the thesis sees the uncertainty drop.
const LONG_GAP: usize = 20;

/// The steps over which the change after a re-acquisition is measured.
const DROP_STEPS: usize = 6;

/// How many times the tree's swing random search's must be to show the thesis's contrast
/// ("no clear convergence ... oscillates with large amplitudes"), which it gives no number for.
const CONTRAST: f64 = 1.5;

/// The first step at which something holds, tree against random search (Figs. 4-14 and
/// 4-15): each one's steps over the seeds that get there, the tree's lead in standard errors
/// of the difference of the two means, and how many seeds of each never get there.
#[derive(Clone, Copy)]
struct FirstSteps {
    tree: Summary,
    random: Summary,
    lead: f64,
    tree_never: usize,
    random_never: usize,
}

impl FirstSteps {
    fn of(tree: &Runs, random: &Runs, reached: impl Fn(&Step) -> bool) -> FirstSteps {
        let (tree_firsts, random_firsts) = (
            Summary::of(&first_steps(tree, &reached)),
            Summary::of(&first_steps(random, &reached)),
        );
        FirstSteps {
            tree: tree_firsts,
            random: random_firsts,
            lead: tree_firsts.standard_errors_to(&random_firsts),
            tree_never: tree.seeds() - tree_firsts.count,
            random_never: random.seeds() - random_firsts.count,
        }
    }

    /// Clearly earlier for the tree: it gets there in some seed, and random search in none,
    /// or the tree leads by APART standard errors with no more seeds that never get there.
    fn clearly_earlier_for_the_tree(&self) -> bool {
        self.tree.count > 0
            && (self.random.count == 0
                || (self.lead >= APART && self.tree_never <= self.random_never))
    }
}

/// How far, in points, the tree's steady-state level may lie from the thesis's (30% with
/// three moving targets, 35% with four) and agree: a sixth of the thesis's 30%, beside the
/// 1-2 points its seeds' mean levels spread by.
const LEVEL_TOLERANCE: f64 = 5.0;

/// How many standard errors of the difference of two means make a difference shown, in the
/// tracking histories' marks (Figs. 4-16 and 4-17).
const APART: f64 = 2.0;

/// `x` rounded to one decimal, as the rows print it, so that a mark's words follow the
/// number shown.
fn as_printed(x: f64) -> f64 {
    (10.0 * x).round() / 10.0
}

/// The second half of a run, where the thesis reads its steady state.
fn second_half(records: &[Step]) -> &[Step] {
    &records[records.len() / 2..]
}

/// The straight line fitted by least squares to one seed's mean uncertainty over the second
/// half of its run, as (its change from the half's first step to its last, the sd of the
/// uncertainty about it): the drift of a curve that has not settled, and its oscillation.
fn trend_and_oscillation(records: &[Step]) -> (f64, f64) {
    let half = second_half(records);
    let n = half.len() as f64;
    let ys: Vec<f64> = half.iter().map(|s| s.record.mean_uncertainty).collect();
    let mean_x = (n - 1.0) / 2.0;
    let mean_y = ys.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, y) in ys.iter().enumerate() {
        let dx = i as f64 - mean_x;
        sxy += dx * (y - mean_y);
        sxx += dx * dx;
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let residual = ys
        .iter()
        .enumerate()
        .map(|(i, y)| (y - mean_y - slope * (i as f64 - mean_x)).powi(2))
        .sum::<f64>()
        / n;
    (slope * (n - 1.0), residual.sqrt())
}

/// The sd over time of one seed's mean uncertainty in the second half, trend included.
fn raw_sd(records: &[Step]) -> f64 {
    let values: Vec<f64> = second_half(records)
        .iter()
        .map(|s| s.record.mean_uncertainty)
        .collect();
    Summary::of(&values).sd
}

/// The thesis's mechanism for random search's swings: "a significant drop in uncertainty"
/// when a target is tracked again, larger after a long gap; measured over the steps from
/// some step on of every seed, in percentage points.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Reacquisitions {
    /// How many times a moving target was tracked again after [`LONG_GAP`] or more steps
    /// with none tracked.
    events: usize,
    /// The mean change of the uncertainty over [`DROP_STEPS`] steps from the step before one.
    after: f64,
    /// The change over any [`DROP_STEPS`] steps: its mean and its sd, the spread a drop must
    /// stand out of ([`Reacquisitions::stands_out`]).
    baseline: f64,
    window_sd: f64,
}

impl Reacquisitions {
    /// The re-acquisitions of `runs` from step `from` of each seed's run on.
    fn of(runs: &Runs, from: usize) -> Reacquisitions {
        let (mut after, mut windows) = (Vec::new(), Vec::new());
        for record in &runs.records {
            let mut gap = 0;
            for k in 1..record.len() {
                let tracked = record[k].moving_tracked > 0;
                if k >= from && k + DROP_STEPS <= record.len() {
                    let change = 100.0
                        * (record[k - 1 + DROP_STEPS].record.mean_uncertainty
                            - record[k - 1].record.mean_uncertainty);
                    windows.push(change);
                    if tracked && gap >= LONG_GAP {
                        after.push(change);
                    }
                }
                gap = if tracked { 0 } else { gap + 1 };
            }
        }
        let windows = Summary::of(&windows);
        Reacquisitions {
            events: after.len(),
            after: Summary::of(&after).mean,
            baseline: windows.mean,
            window_sd: windows.sd,
        }
    }

    /// Over the second half of each seed's run, where the thesis reads its steady state.
    fn second_half(runs: &Runs) -> Reacquisitions {
        Reacquisitions::of(runs, runs.records.first().map_or(0, |r| r.len() / 2))
    }

    /// Whether the drop after a re-acquisition is the thesis's "significant drop", one a
    /// run's curve shows: below the change over any [`DROP_STEPS`] steps by more than the sd
    /// of those changes.
    fn stands_out(&self) -> bool {
        self.events > 0 && self.after - self.baseline < -self.window_sd
    }
}

/// What differs between the two uncertainty figures: the scenario, the thesis's cells, a
/// scenario whose tree oscillation the thesis compares this one's with, and the full run's
/// values (quick rows quote them; a full run checks them, see [`full_run_note`]).
struct UncertaintyFigure {
    scenario: &'static str,
    thesis_level: &'static str,
    thesis_oscillation: &'static str,
    /// Fig. 4-18 oscillates more than Fig. 4-13 (with one moving target fewer).
    more_than: Option<&'static str>,
    full_level: &'static str,
    full_oscillation: &'static str,
    /// The full run's oscillation and level when a target tracked again clears its fan.
    full_cleared: &'static str,
    /// The level the thesis's tree settles at, percent.
    thesis_level_percent: f64,
}

/// The uncertainty figure of a moving-target scenario and its settling rows.
fn uncertainty_figure(
    title: &str,
    id: &str,
    spec: &UncertaintyFigure,
    ctx: &Context,
) -> Result<FigureOutput> {
    let both = TreeAgainstRandom::of(spec.scenario, ctx)?;
    let cleared = TreeAgainstRandom::with(spec.scenario, Reacquisition::Clears, ctx)?;
    // (a) the scenario as it ships, the thesis's figure; (b) the clearing runs of the last
    // row, on the same scale.
    let uncertainty = |s: &Step| s.record.mean_uncertainty;
    let (ours_curves, cleared_curves) = (both.curves(uncertainty), cleared.curves(uncertainty));
    let (low, high) = {
        let (a, b) = (ours_curves.span(100.0), cleared_curves.span(100.0));
        (a.0.min(b.0), a.1.max(b.1))
    };
    let axis = Axis::uncertainty_percent();
    let panel = |curves: &Curves, caption: &str| {
        curves
            .chart(caption, &axis, 100.0)
            .y_covers(low, high)
            .to_svg()
    };
    let svg = panel_grid(
        &format!("{title}; (a) as the scenario ships, (b) with clear_on_reacquire"),
        &[
            (
                String::new(),
                panel(
                    &ours_curves,
                    "(a) as shipped: the fans' cells clear as the sensor sweeps them",
                )?,
            ),
            (
                String::new(),
                panel(
                    &cleared_curves,
                    "(b) clear_on_reacquire: a target tracked again clears its fan",
                )?,
            ),
        ],
        2,
    )?;
    let csv = curves_csv(
        &[ours_curves.named(""), cleared_curves.named("clearing_")].concat(),
        100.0,
    );
    let figure = figure_label(title);
    let (tree, random) = (&both.tree, &both.random);
    let half = format!("steps {}-{}", tree.steps() / 2, tree.steps());
    let drift = |r: &[Step]| trend_and_oscillation(r).0;
    let (tree_osc, random_osc) = (
        tree.per_seed(oscillation).mean,
        random.per_seed(oscillation).mean,
    );
    let ratio = random_osc / tree_osc;
    let Reacquisitions {
        events,
        after,
        baseline,
        ..
    } = Reacquisitions::second_half(random);
    let (tree_drift, random_drift) = (tree.per_seed(drift).mean, random.per_seed(drift).mean);
    let direction = if ratio > 1.1 {
        "in the thesis's direction, but not the large amplitude it describes"
    } else {
        "no more than the tree's"
    };
    let verdict = format!(
        "NOT REPRODUCED: the central contrast of sec. 4.4.3 (the tree settles, random search does not and swings widely) \
         does not show. Over {half} both curves still drift, on average by {:+.1} (tree) and {:+.1} (random) points, and \
         about its trend random search's curve swings by {:.1} points (sd) against the tree's {:.1}: {ratio:.1} times as \
         much, {direction}. ",
        100.0 * tree_drift,
        100.0 * random_drift,
        100.0 * random_osc,
        100.0 * tree_osc,
    );
    let fewer = match spec.more_than {
        Some(other) => {
            let other_tree = runs(other, PlannerKind::Tree, ctx)?;
            let other_osc = other_tree.per_seed(oscillation).mean;
            format!(
                "With one moving target fewer (Fig. 4-13) the tree swings by {:.1} points, so here it swings {}. ",
                100.0 * other_osc,
                if tree_osc > other_osc {
                    "more, as the thesis says"
                } else {
                    "no more, unlike the thesis"
                }
            )
        }
        None => String::new(),
    };
    let ours_level = both.describe_per_seed(level, 100.0, 1, "%");
    let ours_oscillation = format!(
        "{}; trend left in: {}",
        both.describe_per_seed(oscillation, 100.0, 1, " pts"),
        both.describe_per_seed(raw_sd, 100.0, 1, " pts"),
    );
    let over = format!("over {half}");
    let tree_level = 100.0 * tree.per_seed(level).mean;
    let level_gap = tree_level - spec.thesis_level_percent;
    let level_differs = level_gap.abs() > LEVEL_TOLERANCE;
    let level_verdict = if level_differs {
        format!(
            "the tree settles {:.1} points {} the thesis's {:.0}% (the bar: {LEVEL_TOLERANCE:.0} points); ",
            level_gap.abs(),
            if level_gap < 0.0 { "below" } else { "above" },
            spec.thesis_level_percent
        )
    } else {
        String::new()
    };
    let cleared_row = cleared_row(&both, &cleared, spec, title, id, ctx)?;
    let rows = vec![
        ReportRow::new(
            format!(
                "{figure} steady-state mean uncertainty: each seed's mean over {half} (thesis: the level its 1000-step run settles at), tree (random); over {} seeds",
                tree.seeds()
            ),
            spec.thesis_level,
            ours_level.clone(),
            format!(
                "{}{level_verdict}neither of our curves is flat over {half}: each seed's straight-line trend there moves {} (random {}) points; \
                 the spreading model of an untracked target (rate 0.05 towards P = 0.7 over a fan \
                 of at most 15 cells) is ours: the thesis gives its shape, not its size; {}",
                tree.quick_note(ctx),
                describe(tree.per_seed(drift), 100.0, 1, ""),
                describe(random.per_seed(drift), 100.0, 1, ""),
                full_run_note(ctx, id, spec.full_level, &ours_level, &over)?,
            ),
        )
        .differs_if(level_differs),
        ReportRow::new(
            format!(
                "{figure} oscillation: sd of each seed's uncertainty about its straight-line trend over {half}, tree (random); \
                 then the sd with the trend left in"
            ),
            spec.thesis_oscillation,
            ours_oscillation.clone(),
            format!(
                "{}{verdict}{fewer}The sd with the trend left in mostly measures the drift of curves still falling, so we \
                 remove a straight line fitted per seed (not to the mean over seeds, which would average swings away). Our \
                 random search is the thesis's as it describes it (each step one of the m headings, uniformly; it tracks whatever \
                 comes within range), but the thesis's mechanism for its swings, \"a significant drop in uncertainty when any \
                 target gets tracked ... more significant when there is a large time gap\", is weak in our model: tracking again \
                 stops a target's fan from spreading, and its cells clear only as the sensor sweeps them (the next row \
                 clears them when the target is tracked again). After the {events} \
                 times random search tracked a moving target again after {LONG_GAP} or more steps with none tracked, the \
                 uncertainty changed by {after:+.2} points over the next {DROP_STEPS} steps, against {baseline:+.2} over any \
                 {DROP_STEPS} steps; {}",
                tree.quick_note(ctx),
                full_run_note(ctx, id, spec.full_oscillation, &ours_oscillation, &over)?,
            ),
        )
        .with_verdict(Verdict::NotReproduced),
        cleared_row,
    ];
    Ok(FigureOutput {
        svg,
        csv,
        rows: finished_rows(ctx, rows),
    })
}

/// Each seed's mean uncertainty over the second half of its run.
fn level(records: &[Step]) -> f64 {
    let half = second_half(records);
    half.iter().map(|s| s.record.mean_uncertainty).sum::<f64>() / half.len() as f64
}

/// Each seed's sd about its straight-line trend over the second half.
fn oscillation(records: &[Step]) -> f64 {
    trend_and_oscillation(records).1
}

/// The row of the thesis's mechanism for random search's swings, switched on: a target
/// tracked again clears what its fan raised while it was not (sec. 4.4.3, "the regions of
/// suspicious presence of the targets are being cleared up"): the runs `cleared`, drawn as
/// the figure's panel (b). `ours` are the scenario's own runs, without it, to compare with.
fn cleared_row(
    ours: &TreeAgainstRandom,
    cleared: &TreeAgainstRandom,
    spec: &UncertaintyFigure,
    title: &str,
    id: &str,
    ctx: &Context,
) -> Result<ReportRow> {
    let half = format!(
        "steps {}-{}",
        cleared.tree.steps() / 2,
        cleared.tree.steps()
    );
    let mean = |runs: &Runs, value: fn(&[Step]) -> f64| 100.0 * runs.per_seed(value).mean;
    // Rounded as printed, so that the words and the verdict follow the number shown; a tree
    // that does not swing at all leaves no ratio (0: no contrast claimed).
    let tree_swing = mean(&cleared.tree, oscillation);
    let ratio = if tree_swing > 0.0 {
        (100.0 * mean(&cleared.random, oscillation) / tree_swing).round() / 100.0
    } else {
        0.0
    };
    let Reacquisitions {
        events,
        after,
        baseline,
        ..
    } = Reacquisitions::second_half(&cleared.random);
    let after_ours = Reacquisitions::second_half(&ours.random).after;
    let drift = |runs: &Runs| mean(runs, |r| trend_and_oscillation(r).0);
    let lead = |both: &TreeAgainstRandom| mean(&both.random, level) - mean(&both.tree, level);
    let value = format!(
        "{}; level {}",
        cleared.describe_per_seed(oscillation, 100.0, 1, " pts"),
        cleared.describe_per_seed(level, 100.0, 1, "%"),
    );
    let (lead_cleared, lead_ours) = (lead(cleared), lead(ours));
    let swings = if ratio >= CONTRAST {
        "the contrast the thesis draws in the swings"
    } else {
        "not the contrast the thesis draws"
    };
    let drop = if events == 0 {
        format!(
            "random search never tracked a moving target again after {LONG_GAP} or more steps with none tracked"
        )
    } else {
        format!(
            "after the {events} times random search tracked a moving target again after {LONG_GAP} or more steps with \
             none tracked, the uncertainty changed by {after:+.2} points over the next {DROP_STEPS} steps (without it \
             {after_ours:+.2}; over any {DROP_STEPS} steps {baseline:+.2})"
        )
    };
    let (tree_drift, random_drift) = (drift(&cleared.tree), drift(&cleared.random));
    let still = if tree_drift.abs().max(random_drift.abs()) > 2.0 {
        "the curves still drift"
    } else {
        "the curves hardly drift"
    };
    let level_change = |runs: &Runs, before: &Runs| mean(runs, level) - mean(before, level);
    let (tree_fall, random_fall) = (
        level_change(&cleared.tree, &ours.tree),
        level_change(&cleared.random, &ours.random),
    );
    let levels = format!(
        "the clearing moves the tree's level by {tree_fall:+.1} points, to {:.1}% (thesis: about {:.0}%), and random \
         search's by {random_fall:+.1}",
        mean(&cleared.tree, level),
        spec.thesis_level_percent,
    );
    let lead_words = |lead: f64| {
        if lead >= 0.0 {
            format!("{lead:.1} points above the tree")
        } else {
            format!("{:.1} points below the tree", -lead)
        }
    };
    let goes = if lead_ours <= 0.0 {
        "which our runs without it do not show either"
    } else if lead_cleared < lead_ours / 2.0 {
        "the contrast our runs without it do show, mostly goes"
    } else {
        "the contrast our runs without it do show, stays"
    };
    let (tree_cleared, tree_ours) = (mean(&cleared.tree, level), mean(&ours.tree, level));
    let thesis = spec.thesis_level_percent;
    let keep = if (tree_ours - thesis).abs() < (tree_cleared - thesis).abs() {
        format!(
            "The shipped scenarios keep it off: without it the tree settles nearer the thesis's level, at {tree_ours:.1}%"
        )
    } else {
        format!(
            "The shipped scenarios keep it off, though with it the tree settles nearer the thesis's level ({tree_ours:.1}% \
             without it)"
        )
    };
    let why = format!(
        "{}with the thesis's mechanism on (`spreading.clear_on_reacquire`: a target tracked again takes its fan's \
         share off every cell the fan raised, keeping what the sensor measured there since): {drop}, and random search \
         swings {ratio:.2} times as much as the tree, {swings} (we take {CONTRAST} times or more for it). But {still} over {half} ({tree_drift:+.1} and \
         {random_drift:+.1} points), and {levels}: random search ends {} with it and {} without it, so the tree's lead \
         in level, {goes}. {keep}; {}",
        ours.tree.quick_note(ctx),
        lead_words(lead_cleared),
        lead_words(lead_ours),
        full_run_note(ctx, id, spec.full_cleared, &value, &format!("over {half}"))?,
    );
    let verdict = if ratio >= CONTRAST {
        Verdict::Differs
    } else {
        Verdict::NotReproduced
    };
    Ok(ReportRow::new(
        format!(
            "{} oscillation when a target tracked again clears what its fan raised (panel (b); CSV columns \
             clearing_*): sd about each seed's trend over {half}, tree (random); then each seed's mean level",
            figure_label(title)
        ),
        spec.thesis_oscillation,
        value,
        why,
    )
    .with_verdict(verdict))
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
            self.id(),
            &UncertaintyFigure {
                scenario: THREE_MOVING,
                thesis_level: "settles near 30% (random: no clear convergence)",
                thesis_oscillation: "tree settles; random: no clear convergence, oscillates with large amplitude (curve only)",
                more_than: None,
                full_level: "12.4% +- 1.2 [10.1, 14.9] (32.9% +- 1.9 [29.0, 36.0]) over steps 500-1000",
                full_oscillation: "1.4 pts +- 0.5 [0.7, 2.5] (1.9 pts +- 0.7 [1.0, 3.4]); trend left in: 3.2 pts +- 0.8 [1.6, 4.8] (3.2 pts +- 1.1 [1.6, 5.3]) over steps 500-1000",
                full_cleared: "1.8 pts +- 0.6 [1.1, 2.9] (3.5 pts +- 0.6 [2.6, 4.9]); level 7.4% +- 1.0 [5.6, 9.8] (15.0% +- 1.8 [11.7, 17.9]) over steps 500-1000",
                thesis_level_percent: 30.0,
            },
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
        uncertainty_figure(
            self.title(),
            self.id(),
            &UncertaintyFigure {
                scenario: FOUR_MOVING,
                thesis_level: "settles near 35% (random: not at a constant level)",
                thesis_oscillation: "tree settles, oscillating more than with 3 moving targets; random does not keep a \
                                     constant level (curve only)",
                more_than: Some(THREE_MOVING),
                full_level: "16.4% +- 1.5 [12.9, 19.3] (37.1% +- 2.5 [31.2, 41.0]) over steps 500-1000",
                full_oscillation: "1.6 pts +- 0.6 [0.9, 2.8] (2.0 pts +- 0.6 [1.1, 3.1]); trend left in: 3.8 pts +- 0.9 [1.9, 5.2] (3.1 pts +- 1.2 [1.1, 5.6]) over steps 500-1000",
                full_cleared: "2.2 pts +- 0.4 [1.3, 2.8] (3.7 pts +- 0.5 [2.8, 4.8]); level 8.5% +- 0.6 [7.2, 9.2] (17.1% +- 1.6 [14.7, 20.2]) over steps 500-1000",
                thesis_level_percent: 35.0,
            },
            ctx,
        )
    }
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
        let (tree, random) = (&both.tree, &both.random);
        let all = tree.targets;
        let (svg, csv) = both.curve_figure(
            self.title(),
            Axis::count("targets found", all, format!("all {all} targets")),
            |s| s.record.found as f64,
            1.0,
        )?;
        let found = |r: &[Step]| r.last().map_or(0.0, |s| s.record.found as f64);
        let every = |s: &Step| s.record.found == all;
        let earlier = FirstSteps::of(tree, random, every);
        let FirstSteps {
            tree: firsts,
            random: random_firsts,
            lead,
            tree_never,
            random_never,
        } = earlier;
        let weakly = !earlier.clearly_earlier_for_the_tree();
        // Without a seed of each that finds every target there is no lead to measure (and
        // NaN is not clear support).
        let support = if firsts.count == 0 {
            "the tree finds every target in no seed; ".to_owned()
        } else if random_firsts.count == 0 {
            "random search finds every target in no seed; ".to_owned()
        } else {
            format!(
                "the tree finds every target {:.0} steps earlier on average, {lead:.1} \
                 standard errors of the difference, and misses one in {tree_never} of {} seeds \
                 against random search's {random_never}: {} support for \"at an earlier \
                 stage\"; ",
                random_firsts.mean - firsts.mean,
                tree.seeds(),
                if weakly { "weak" } else { "clear" },
            )
        };
        let short = if tree.steps() < 500 {
            "the thesis's step 500 is past this run's end, so a seed that finds every target later shows as never; "
                .to_owned()
        } else if (firsts.min..=firsts.max).contains(&500.0) {
            format!(
                "the thesis's one run (about step 500) lies within our seeds' range ({:.0} to {:.0}); ",
                firsts.min, firsts.max
            )
        } else {
            format!(
                "the thesis's one run (about step 500) lies outside our seeds' range ({:.0} to {:.0}); ",
                firsts.min, firsts.max
            )
        };
        let ours_found = both.describe_per_seed(found, 1.0, 1, "");
        let ours_first = format!(
            "{} ({})",
            describe_first_step(tree, every),
            describe_first_step(random, every)
        );
        let rows = vec![
            ReportRow::new(
                format!(
                    "Fig. 4-14 targets found by {}, of {all}, tree (random)",
                    measured_at(tree, THESIS_STEPS)
                ),
                "all (random: all, later)",
                ours_found.clone(),
                format!(
                    "{}{}",
                    tree.quick_note(ctx),
                    full_run_note(
                        ctx,
                        self.id(),
                        "9.0 +- 0.0 [9.0, 9.0] (8.9 +- 0.2 [8.0, 9.0]) by step 1000",
                        &ours_found,
                        &format!("by step {}", tree.steps()),
                    )?
                ),
            )
            // The tree finds every target in every seed, random search in some (the
            // thesis's one run of it did).
            .differs_if(
                !(tree.per_seed(found).min == all as f64 && random.per_seed(found).max == all as f64),
            ),
            ReportRow::new(
                "Fig. 4-14 first step at which every target is found, tree (random)",
                "about step 500 (random: later)",
                ours_first.clone(),
                format!(
                    "{}{support}{short}{}",
                    tree.quick_note(ctx),
                    full_run_note(
                        ctx,
                        self.id(),
                        "step 385 +- 186 [118, 860] over 20 seeds (step 485 +- 236 [171, 951] over 19 seeds; never by step 1000 in 1 of 20)",
                        &ours_first,
                        "",
                    )?
                ),
            )
            .differs_if(weakly),
        ];
        Ok(FigureOutput {
            svg,
            csv,
            rows: finished_rows(ctx, rows),
        })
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
        let (tree, random) = (&both.tree, &both.random);
        let statics = tree.static_targets;
        let correct = |s: &Step| s.static_called_static as f64;
        let moving_called_static = |s: &Step| s.moving_called_static as f64;
        let static_called_moving = |s: &Step| s.static_called_moving as f64;
        let curves = [
            ("tree_static_called_static", tree.per_step(correct)),
            (
                "tree_moving_called_static",
                tree.per_step(moving_called_static),
            ),
            (
                "tree_static_called_moving",
                tree.per_step(static_called_moving),
            ),
            ("random_static_called_static", random.per_step(correct)),
            (
                "random_moving_called_static",
                random.per_step(moving_called_static),
            ),
            (
                "random_static_called_moving",
                random.per_step(static_called_moving),
            ),
        ];
        let mut chart = LineChart::new(
            self.title(),
            "step",
            "targets classified static (dashed: wrongly)",
        )
        .y_min(0.0)
        .y_max(statics as f64 + 0.5)
        .legend_below()
        .horizontal_line(statics as f64, format!("all {statics} static targets"));
        chart = with_band(
            chart,
            "tree, static called static",
            &curves[0].1,
            TREE_COLOUR,
            1.0,
        );
        chart = with_band(
            chart,
            "random, static called static",
            &curves[3].1,
            RANDOM_COLOUR,
            1.0,
        );
        for (name, index, colour) in [
            ("tree, moving targets called static", 1, TREE_COLOUR),
            ("random, moving targets called static", 4, RANDOM_COLOUR),
        ] {
            let curve = &curves[index].1;
            let values: Vec<f64> = curve.iter().map(|s| s.mean).collect();
            chart = chart.series(
                Series::new(
                    format!("{name}, mean"),
                    thinned(&values, stride(curve.len())),
                )
                .style(Style::Dashed)
                .colour(colour),
            );
        }
        chart = with_mean(
            chart,
            "tree, static called static",
            &curves[0].1,
            TREE_COLOUR,
            1.0,
        );
        chart = with_mean(
            chart,
            "random, static called static",
            &curves[3].1,
            RANDOM_COLOUR,
            1.0,
        );
        let svg = chart.to_svg()?;
        let named: Vec<(&str, &[Summary])> = curves
            .iter()
            .map(|(name, curve)| (*name, curve.as_slice()))
            .collect();
        let csv = curves_csv(&named, 1.0);

        let all_correct = |s: &Step| s.static_called_static == statics;
        let wrong = |runs: &Runs| {
            let last = |r: &[Step]| *r.last().expect("a run has its start");
            let moving = runs.per_seed(|r| last(r).moving_called_static as f64);
            let statics = runs.per_seed(|r| last(r).static_called_moving as f64);
            let seeds = runs
                .records
                .iter()
                .filter(|r| {
                    let s = last(r);
                    s.moving_called_static + s.static_called_moving > 0
                })
                .count();
            format!(
                "{:.2} moving called static, {:.2} static called moving (mean per seed), in {seeds} of {} seeds",
                moving.mean,
                statics.mean,
                runs.seeds()
            )
        };
        let ours_first = format!(
            "{} ({})",
            describe_first_step(tree, all_correct),
            describe_first_step(random, all_correct)
        );
        let ours_wrong = format!("{} ({})", wrong(tree), wrong(random));
        // Earlier for the tree, as Fig. 4-14's row weighs it.
        let first_steps = FirstSteps::of(tree, random, all_correct);
        let earlier = first_steps.clearly_earlier_for_the_tree();
        let FirstSteps {
            tree: firsts,
            random: random_firsts,
            lead,
            tree_never,
            random_never,
        } = first_steps;
        let lead_words = if firsts.count > 0 && random_firsts.count > 0 {
            format!(
                "the tree gets there {:.0} steps earlier on average, {lead:.1} standard errors of the difference \
                 (the bar: {APART:.0}), and never in {tree_never} of {} seeds against random search's {random_never}; ",
                random_firsts.mean - firsts.mean,
                tree.seeds()
            )
        } else {
            String::new()
        };
        let rows = vec![
            ReportRow::new(
                format!(
                    "Fig. 4-15 first step at which all {statics} static targets are classified static (correctly), tree (random)"
                ),
                "earlier for the tree (curve only)",
                ours_first.clone(),
                format!(
                    "{}{lead_words}{}",
                    tree.quick_note(ctx),
                    full_run_note(
                        ctx,
                        self.id(),
                        "step 391 +- 195 [163, 868] over 20 seeds (step 537 +- 235 [213, 974] over 18 seeds; never by step 1000 in 2 of 20)",
                        &ours_first,
                        "",
                    )?
                ),
            )
            .differs_if(!earlier),
            ReportRow::new(
                format!(
                    "Fig. 4-15 wrong classifications at {}, tree (random)",
                    measured_at(tree, THESIS_STEPS)
                ),
                "- (not reported)",
                ours_wrong.clone(),
                format!(
                    "{}a moving target seen only while it turns back at a road's end can be classified static; \
                     the solid curves count correct calls only, the dashed ones moving targets called static; {}",
                    tree.quick_note(ctx),
                    full_run_note(
                        ctx,
                        self.id(),
                        "0.00 moving called static, 0.00 static called moving (mean per seed), in 0 of 20 seeds (0.00 moving called static, 0.00 static called moving (mean per seed), in 0 of 20 seeds) at step 1000",
                        &ours_wrong,
                        &format!("at step {}", tree.steps()),
                    )?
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

/// The share of each seed's steps, from `from` on, in which `tracked` holds.
fn share(runs: &Runs, from: usize, tracked: impl Fn(&Step) -> bool) -> Summary {
    runs.per_seed(|r| {
        let window = &r[from.min(r.len() - 1)..];
        window.iter().filter(|s| tracked(s)).count() as f64 / window.len() as f64
    })
}

/// The longest stretch of each seed's steps, from `from` on, with no moving target tracked.
fn longest_gap(runs: &Runs, from: usize) -> Summary {
    runs.per_seed(|r| {
        let (mut longest, mut gap) = (0, 0);
        for s in &r[from.min(r.len() - 1)..] {
            gap = if s.moving_tracked > 0 { 0 } else { gap + 1 };
            longest = longest.max(gap);
        }
        f64::from(longest)
    })
}

/// The tracking history of one planner: seed 0's signal with its uncertainty (as the thesis
/// shows one run), and the share of steps with a target tracked over all seeds; `full` is the
/// full run's row value, which quick runs quote ([`full_run_note`]).
fn tracking_figure(
    title: &str,
    id: &str,
    planner: PlannerKind,
    full: &str,
    ctx: &Context,
) -> Result<FigureOutput> {
    let all = runs(THREE_MOVING, planner, ctx)?;
    let run = &all.records[0];
    let (planner_name, colour, other, other_name) = match planner {
        PlannerKind::Tree => (
            "tree planner",
            TREE_COLOUR,
            PlannerKind::Random,
            "random search",
        ),
        PlannerKind::Random => (
            "random search",
            RANDOM_COLOUR,
            PlannerKind::Tree,
            "the tree planner",
        ),
    };
    let other = runs(THREE_MOVING, other, ctx)?;
    // The signals as rows of dots under the curve (which never falls below 20% in these
    // runs): one dot per tracked step, so gaps show as gaps.
    let (any_level, moving_level) = (7.0, 3.0);
    let signal = |level: f64, tracked: fn(&Step) -> bool| -> Vec<(f64, f64)> {
        run.iter()
            .filter(|s| tracked(s))
            .map(|s| (s.record.step as f64, level))
            .collect()
    };
    let uncertainty: Vec<f64> = run
        .iter()
        .map(|s| 100.0 * s.record.mean_uncertainty)
        .collect();
    let mut chart = LineChart::new(title, "step", "mean uncertainty (%)")
        .y_min(0.0)
        .y_max(100.0)
        .series(
            Series::new(
                format!("steps with any target under track (dots at {any_level})"),
                signal(any_level, |s| s.record.tracked > 0),
            )
            .style(Style::Points)
            .colour(palette(7))
            .width(1),
        )
        .series(
            Series::new(
                format!("steps with a moving target under track (dots at {moving_level})"),
                signal(moving_level, |s| s.moving_tracked > 0),
            )
            .style(Style::Points)
            .colour(palette(2))
            .width(1),
        );
    chart = chart.series(
        Series::new(
            format!("{planner_name}: mean uncertainty, seed 0"),
            thinned(&uncertainty, 1),
        )
        .style(Style::Line)
        .colour(colour),
    );
    let svg = chart.to_svg()?;
    let csv = csv::to_string(
        &[
            "step",
            "tracked_targets",
            "tracked_moving_targets",
            "mean_uncertainty_percent",
        ],
        run.iter().map(|s| {
            [
                s.record.step.to_string(),
                s.record.tracked.to_string(),
                s.moving_tracked.to_string(),
                format!("{:.4}", 100.0 * s.record.mean_uncertainty),
            ]
        }),
    );
    let from = if all.steps() > THESIS_TRACKING_FROM {
        THESIS_TRACKING_FROM + 1
    } else {
        1
    };
    let window = format!("steps {from}-{}", all.steps());
    let window_note = if from == 1 {
        format!(
            "the thesis's window (after step {THESIS_TRACKING_FROM}) is past this run's end, so this is the whole run; "
        )
    } else {
        String::new()
    };
    let any = share(&all, from, |s| s.record.tracked > 0);
    let moving = share(&all, from, |s| s.moving_tracked > 0);
    let gap = longest_gap(&all, from);
    let contrast = format!(
        "for comparison, {other_name} has a moving target under track on {:.0}% of these steps, longest gap {:.0} steps; ",
        100.0 * share(&other, from, |s| s.moving_tracked > 0).mean,
        longest_gap(&other, from).mean
    );
    let figure = figure_label(title);
    let thesis = match planner {
        PlannerKind::Tree => {
            "\"a more efficient tracking history\", \"the fluctuation in information is small \
             after step 300\" (curve only)"
        }
        PlannerKind::Random => {
            "\"a large time gap between two consecutive track[s]\", with a significant drop \
             in uncertainty at each, \"a large fluctuation in information\" (curve only)"
        }
    };
    let reason = match planner {
        PlannerKind::Tree => String::new(),
        PlannerKind::Random => format!(
            "random search has a target under track on {:.0}% of these steps, and few long gaps between tracks, because our signal counts \
             every found target within tracking range (10 cells) of a UAV, the 6 static ones too (the thesis's \"the target \
             is being tracked by any of the UAVs\" does not say whether static ones count): three UAVs flying at random \
             over the 100 x 100 world pass that close to one of 9 found targets often. A moving target is under track on \
             {:.0}% of the steps, with long stretches without one (the thesis's long gaps); ",
            100.0 * any.mean,
            100.0 * moving.mean
        ),
    };
    let ours = format!(
        "any {}; moving {}; longest gap {} steps",
        describe(any, 100.0, 1, "%"),
        describe(moving, 100.0, 1, "%"),
        describe(gap, 1.0, 0, "")
    );
    // Each planner's history against the thesis's marks of it.
    let (verdict, marks) = match planner {
        PlannerKind::Tree => tree_history(&all, &other, from),
        PlannerKind::Random => random_history(&all, &other, from),
    };
    let over = format!("over {window}");
    let row = ReportRow::new(
        format!(
            "{figure} {planner_name} only: share of {window} with a target under track (any; a moving one), \
             and the longest stretch with no moving target under track; over {} seeds",
            all.seeds()
        ),
        thesis,
        ours.clone(),
        format!(
            "{}{window_note}{reason}{contrast}{marks}{}",
            all.quick_note(ctx),
            full_run_note(ctx, id, full, &ours, &over)?
        ),
    );
    let rows = vec![row.with_verdict(verdict)];
    Ok(FigureOutput {
        svg,
        csv,
        rows: finished_rows(ctx, rows),
    })
}

/// How many times the tree's swing about its trend random search's is (each the mean over
/// seeds of [`oscillation`]), rounded to two decimals as the rows print it, so that the words
/// follow the number shown.
fn swing_ratio(random: &Runs, tree: &Runs) -> f64 {
    let swing = |runs: &Runs| runs.per_seed(oscillation).mean;
    (100.0 * swing(random) / swing(tree)).round() / 100.0
}

/// The verdict of `marks`, each shown or not: all shown agrees, none not reproduced, else
/// differs.
fn verdict_of(marks: &[bool]) -> Verdict {
    match marks.iter().filter(|&&m| m).count() {
        n if n == marks.len() => Verdict::Agrees,
        0 => Verdict::NotReproduced,
        _ => Verdict::Differs,
    }
}

/// The thesis's two marks of the tree planner's tracking history (Fig. 4-16, sec. 4.4.3),
/// each against a stated bar, from step `from` on of `tree`'s runs against `random`'s: "a more
/// efficient tracking history" (a moving target under track on more of the steps, and a
/// shorter longest stretch without one, each by 2 standard errors of the difference), and
/// "the fluctuation in information is small" (random search swings at least [`CONTRAST`]
/// times as much about its trend, the bar of Figs. 4-13 and 4-17). The verdict as
/// [`verdict_of`], and the row's clause that says so, ending in "; ".
fn tree_history(tree: &Runs, random: &Runs, from: usize) -> (Verdict, String) {
    let shown = |yes: bool| if yes { "shown" } else { "not shown" };
    let moving = |runs: &Runs| share(runs, from, |s| s.moving_tracked > 0);
    let more_tracked = as_printed(moving(random).standard_errors_to(&moving(tree)));
    let shorter_gap =
        as_printed(longest_gap(tree, from).standard_errors_to(&longest_gap(random, from)));
    let efficient = more_tracked >= APART && shorter_gap >= APART;
    let ratio = swing_ratio(random, tree);
    let small = ratio >= CONTRAST;
    let clause = format!(
        "against the thesis's two marks of the tree's history, each with a bar (both shown: agrees; none: not \
         reproduced; else differs): (1) a more efficient tracking history: a moving target under track on more \
         of these steps than random search, {more_tracked:.1} standard errors of the difference, and a longest \
         stretch without one shorter, by {shorter_gap:.1} (the bar: {APART} each): {}; (2) a small fluctuation: about \
         its straight-line trend over the second half of its run random search swings {ratio:.2} times as much as \
         the tree (the bar: {CONTRAST}, as for Figs. 4-13 and 4-17): {}; ",
        shown(efficient),
        shown(small),
    );
    (verdict_of(&[efficient, small]), clause)
}

/// The thesis's three marks of random search's tracking history (Fig. 4-17, sec. 4.4.3), each
/// against a stated bar, from step `from` on of `random`'s runs (and the `tree`'s, to compare
/// with): long gaps between tracks, a significant drop in uncertainty at each re-acquisition,
/// and a large fluctuation. The verdict: all three shown agrees, none not reproduced, else
/// differs; and the row's clause that says so, ending in "; ".
fn random_history(random: &Runs, tree: &Runs, from: usize) -> (Verdict, String) {
    let shown = |yes: bool| if yes { "shown" } else { "not shown" };
    let (gap, tree_gap) = (longest_gap(random, from), longest_gap(tree, from));
    let apart = tree_gap.standard_errors_to(&gap);
    let apart = as_printed(apart);
    let long_gaps = apart >= APART;
    let drop = Reacquisitions::of(random, from);
    let significant = drop.stands_out();
    let drop_words = if drop.events == 0 {
        format!(
            "random search never tracked a moving target again after {LONG_GAP} or more steps with none tracked"
        )
    } else {
        format!(
            "after the {} times random search tracked a moving target again after {LONG_GAP} or more steps with none \
             tracked, the uncertainty changed by {:+.2} points over the next {DROP_STEPS} steps, against {:+.2} over \
             any {DROP_STEPS} steps, whose changes spread by {:.2} (sd; the bar: a drop below that mean by more than \
             the sd, one that stands out of a run's curve)",
            drop.events, drop.after, drop.baseline, drop.window_sd
        )
    };
    let ratio = swing_ratio(random, tree);
    let large = ratio >= CONTRAST;
    let verdict = verdict_of(&[long_gaps, significant, large]);
    let clause = format!(
        "against the thesis's three marks of random search's history, each with a bar (all three shown: agrees; \
         none: not reproduced; else differs): (1) long \
         gaps: its longest stretch with no moving target under track is {:.0} steps on average against the tree's \
         {:.0}, {apart:.1} standard errors of the difference longer (the bar: {APART}): {}; (2) a significant drop at \
         each re-acquisition: {drop_words}: {}; (3) a large fluctuation: about its straight-line trend over the \
         second half of its run it swings {ratio:.2} times as much as the tree (the bar: {CONTRAST}, as for Fig. \
         4-13): {}; ",
        gap.mean,
        tree_gap.mean,
        shown(long_gaps),
        shown(significant),
        shown(large),
    );
    (verdict, clause)
}

impl Figure for Fig4_16 {
    fn id(&self) -> &'static str {
        "fig4-16"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-16: tracking history of the tree planner, with its uncertainty"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        tracking_figure(
            self.title(),
            self.id(),
            PlannerKind::Tree,
            "any 65.8% +- 3.5 [58.0, 70.0]; moving 44.9% +- 3.0 [39.0, 49.9]; longest gap 27 +- 8 [15, 40] steps over steps 301-1000",
            ctx,
        )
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
        tracking_figure(
            self.title(),
            self.id(),
            PlannerKind::Random,
            "any 48.6% +- 2.8 [43.1, 52.6]; moving 19.8% +- 2.9 [14.4, 23.3]; longest gap 56 +- 19 [37, 116] steps over steps 301-1000",
            ctx,
        )
    }
}

#[cfg(test)]
mod tests {
    use uavplan_search_track::StepRecord;

    use super::{Reacquisitions, Runs, Step, Verdict, random_history, tree_history};

    /// Runs of one step record per (mean uncertainty, a moving target tracked) of each seed.
    fn runs(seeds: Vec<Vec<(f64, bool)>>) -> Runs {
        let records = seeds
            .into_iter()
            .map(|steps| {
                steps
                    .into_iter()
                    .enumerate()
                    .map(|(k, (mean_uncertainty, tracked))| Step {
                        record: StepRecord {
                            step: k as u64,
                            mean_uncertainty,
                            found: 0,
                            classified: 0,
                            classified_static: 0,
                            tracked: usize::from(tracked),
                        },
                        static_called_static: 0,
                        moving_called_static: 0,
                        static_called_moving: 0,
                        moving_tracked: usize::from(tracked),
                    })
                    .collect()
            })
            .collect();
        Runs {
            records,
            targets: 1,
            static_targets: 0,
            full_steps: 400,
        }
    }

    /// Four seeds of random search as the thesis tells it: a moving target tracked every
    /// 50 to 53 steps, the uncertainty rising 0.05 points a step in between and falling back
    /// at each track (`sawtooth`), or staying level but for a 0.02-point flicker.
    fn random_search(sawtooth: bool) -> Runs {
        runs(
            (0..4)
                .map(|seed| {
                    let period = 50 + seed;
                    (0..400)
                        .map(|k| {
                            let since = k % period;
                            let u = if sawtooth {
                                0.6 + 0.0005 * since as f64
                            } else {
                                0.6 + 0.0002 * (k % 2) as f64
                            };
                            (u, k > 0 && since == 0)
                        })
                        .collect()
                })
                .collect(),
        )
    }

    /// The tree as the thesis tells it: a target under track every step, the uncertainty
    /// falling smoothly.
    fn tree() -> Runs {
        runs(
            (0..4)
                .map(|_| {
                    (0..400)
                        .map(|k| (0.6 - 0.0001 * k as f64 + 0.0002 * (k % 2) as f64, true))
                        .collect()
                })
                .collect(),
        )
    }

    /// A drop after a re-acquisition counts only where it stands out of the changes over
    /// any six steps by more than their sd; a level curve's does not.
    #[test]
    fn a_drop_counts_where_it_exceeds_the_spread_of_the_curve() {
        let drops = Reacquisitions::of(&random_search(true), 1);
        assert_eq!(drops.events, 7 + 7 + 7 + 7, "{drops:?}");
        assert!(
            drops.after < -2.0 && drops.baseline.abs() < 0.2,
            "{drops:?}"
        );
        assert!(drops.stands_out(), "{drops:?}");
        let level = Reacquisitions::of(&random_search(false), 1);
        assert_eq!(level.events, drops.events);
        assert!(!level.stands_out(), "{level:?}");
        // No re-acquisition at all: nothing to stand out.
        assert!(!Reacquisitions::of(&tree(), 1).stands_out());
    }

    /// Random search that shows all three marks against a tree that shows none agrees; the
    /// same search against itself shows only the drop, and differs; a level search against
    /// itself shows none.
    #[test]
    fn the_random_history_verdict_takes_all_three_marks() {
        let (verdict, clause) = random_history(&random_search(true), &tree(), 1);
        assert_eq!(verdict, Verdict::Agrees, "{clause}");
        assert_eq!(clause.matches(": shown").count(), 3, "{clause}");
        let sawtooth = random_search(true);
        let (verdict, clause) = random_history(&sawtooth, &sawtooth, 1);
        assert_eq!(verdict, Verdict::Differs, "{clause}");
        assert!(
            clause.contains("(the bar: 2): not shown")
                && clause.contains("one that stands out of a run's curve): shown")
                && clause.contains("swings 1.00 times as much as the tree"),
            "{clause}"
        );
        let level = random_search(false);
        let (verdict, clause) = random_history(&level, &level, 1);
        assert_eq!(verdict, Verdict::NotReproduced, "{clause}");
        assert!(clause.ends_with("; "), "{clause}");
    }

    /// The tree as the thesis tells it, against random search with its sawtooth, shows both
    /// marks; against itself, neither.
    #[test]
    fn the_tree_history_verdict_takes_both_marks() {
        let (verdict, clause) = tree_history(&tree(), &random_search(true), 1);
        assert_eq!(verdict, Verdict::Agrees, "{clause}");
        assert_eq!(clause.matches(": shown").count(), 2, "{clause}");
        let (verdict, clause) = tree_history(&tree(), &tree(), 1);
        assert_eq!(verdict, Verdict::NotReproduced, "{clause}");
        assert!(clause.contains("swings 1.00 times as much"), "{clause}");
        assert!(clause.ends_with("; "), "{clause}");
    }
}
