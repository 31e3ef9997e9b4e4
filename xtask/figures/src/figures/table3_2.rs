//! The experiment of sec. 3.6.3, run once per process and shared by Table 3.1, Table 3.2,
//! Fig. 3-9 and the cost-distribution figures (Figs. 3-7, 3-8, 3-14 to 3-17): random graphs
//! of every size of Table 3.1, on each nominal Dijkstra, ARSP (alpha = 3), RDSP (eq. 3.12 on
//! HiGHS) and Bertsimas-Sim (Gamma = 8), every path evaluated under the same 2000
//! realizations, every planner timed.

use std::collections::HashMap;
use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Result, anyhow};
use uavplan_robust_path::generators::{TABLE_3_1, Thesis36Params, thesis_3_6};
use uavplan_robust_path::{
    MilpOptions, MilpStatus, Path, THESIS_SAMPLES, arsp, bertsimas_sim, bertsimas_sim_pruned,
    evaluate_paths, nominal_path, nominal_tree, rdsp,
};

use super::fig2_mission::panel_grid;
use super::per_mode::PerMode;
use super::statistics::{Summary, median};
use crate::chart::{LineChart, Series, Style, XTicks, palette};
use crate::{Context, Figure, FigureOutput, ReportRow, Verdict, chart, csv};

/// The thesis's alpha and Gamma (sec. 3.6.3).
pub(crate) const ALPHA: f64 = 3.0;
/// The Bertsimas-Sim budget.
pub(crate) const GAMMA: f64 = 8.0;
/// The thesis's graphs per size.
pub(crate) const THESIS_GRAPHS: usize = 8;

/// The four planners of the comparison, in the thesis's column order, and the unpruned
/// Bertsimas-Sim timed beside them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Planner {
    Nominal,
    Arsp,
    Rdsp,
    BertsimasSim,
}

impl Planner {
    pub(crate) const ALL: [Planner; 4] = [
        Planner::Nominal,
        Planner::Arsp,
        Planner::Rdsp,
        Planner::BertsimasSim,
    ];

    /// The robust planners, each compared against nominal Dijkstra.
    pub(crate) const ROBUST: [Planner; 3] = [Planner::Arsp, Planner::Rdsp, Planner::BertsimasSim];

    pub(crate) fn name(self) -> &'static str {
        match self {
            Planner::Nominal => "Dijkstra (nominal)",
            Planner::Arsp => "ARSP",
            Planner::Rdsp => "RDSP",
            Planner::BertsimasSim => "Bertsimas-Sim",
        }
    }

    fn column(self) -> &'static str {
        match self {
            Planner::Nominal => "nominal",
            Planner::Arsp => "arsp",
            Planner::Rdsp => "rdsp",
            Planner::BertsimasSim => "bertsimas_sim",
        }
    }
}

/// One planner on one graph.
#[derive(Clone, Debug)]
pub(crate) struct Outcome {
    /// Monte Carlo mean of the path's cost.
    pub(crate) mean: f64,
    /// Monte Carlo standard deviation.
    pub(crate) sd: f64,
    /// Arcs on the path.
    pub(crate) arcs: usize,
    /// Seconds per run, the median of interleaved rounds after a warm-up (for RDSP in the
    /// full run, its one run).
    pub(crate) seconds: f64,
    /// The path, for the figures that compare paths.
    pub(crate) path: Path,
}

/// One graph of the experiment.
#[derive(Clone, Debug)]
pub(crate) struct GraphRun {
    pub(crate) nodes: usize,
    /// Index of the graph among those of its size (0-based).
    pub(crate) index: usize,
    pub(crate) seed: u64,
    pub(crate) arcs: usize,
    /// Per planner; RDSP is missing where it was not run (quick runs, large graphs).
    pub(crate) outcomes: HashMap<Planner, Outcome>,
    /// RDSP's status where it ran.
    pub(crate) rdsp_status: Option<MilpStatus>,
    /// Seconds of the unpruned Bertsimas-Sim (one Dijkstra per distinct deviation).
    pub(crate) bertsimas_sim_full_seconds: f64,
    /// Nominal subproblems solved by the pruned Bertsimas-Sim and by the unpruned one (the
    /// distinct deviations plus one): the work behind their times, free of timing noise.
    pub(crate) bertsimas_sim_subproblems: (usize, usize),
    /// Wall-clock seconds of this graph's whole part of the experiment (generation, four
    /// planners once each, Monte Carlo), without the repeated timing runs.
    pub(crate) wall_seconds: f64,
}

impl GraphRun {
    /// `100 (planner - nominal) / nominal` of the mean and of the sd; None where the planner
    /// did not run.
    pub(crate) fn change(&self, planner: Planner) -> Option<(f64, f64)> {
        let nominal = &self.outcomes[&Planner::Nominal];
        let outcome = self.outcomes.get(&planner)?;
        let percent = |x: f64, base: f64| 100.0 * (x - base) / base;
        Some((
            percent(outcome.mean, nominal.mean),
            percent(outcome.sd, nominal.sd),
        ))
    }
}

/// The whole experiment.
#[derive(Debug)]
pub(crate) struct Experiment {
    pub(crate) quick: bool,
    pub(crate) sizes: Vec<usize>,
    pub(crate) graphs_per_size: usize,
    pub(crate) samples: usize,
    /// Largest size RDSP runs on.
    pub(crate) rdsp_max_nodes: usize,
    pub(crate) runs: Vec<GraphRun>,
}

impl Experiment {
    /// The runs of one size, in graph order.
    pub(crate) fn of_size(&self, nodes: usize) -> Vec<&GraphRun> {
        self.runs.iter().filter(|r| r.nodes == nodes).collect()
    }

    /// Wall-clock seconds of the thesis-sized part: the first 8 graphs of each size.
    pub(crate) fn thesis_sized_seconds(&self) -> f64 {
        self.runs
            .iter()
            .filter(|r| r.index < THESIS_GRAPHS)
            .map(|r| r.wall_seconds)
            .sum()
    }

    /// A note for the report rows of a quick run, or nothing.
    pub(crate) fn quick_note(&self) -> String {
        if self.quick {
            format!(
                "quick run ({} graphs per size, {} realizations, RDSP up to {} nodes), \
                 indicative only; ",
                self.graphs_per_size, self.samples, self.rdsp_max_nodes
            )
        } else {
            String::new()
        }
    }
}

/// "1 graph", "2 graphs".
pub(crate) fn graphs(count: usize) -> String {
    if count == 1 {
        "1 graph".to_owned()
    } else {
        format!("{count} graphs")
    }
}

/// The seed of graph `index` of size `nodes`: the same graphs in every run and figure.
pub(crate) fn graph_seed(nodes: usize, index: usize) -> u64 {
    1000 * nodes as u64 + index as u64
}

/// Seconds per run of each of `planners`: the median over `rounds` rounds of `batch` runs
/// each, the planners taking turns within every round, so that load from other processes
/// falls on all of them alike. Each planner first runs once untimed: the first run of a
/// process or on a fresh graph pays for cold caches and first allocations, and with few
/// rounds that one run could set the median.
pub(crate) fn interleaved_medians(
    rounds: usize,
    batch: u32,
    planners: &mut [&mut dyn FnMut() -> Result<()>],
) -> Result<Vec<f64>> {
    let mut samples = vec![Vec::with_capacity(rounds); planners.len()];
    for planner in planners.iter_mut() {
        planner()?;
    }
    for _ in 0..rounds.max(1) {
        for (planner, samples) in planners.iter_mut().zip(samples.iter_mut()) {
            let started = Instant::now();
            for _ in 0..batch.max(1) {
                planner()?;
            }
            samples.push(started.elapsed().as_secs_f64() / f64::from(batch.max(1)));
        }
    }
    Ok(samples.into_iter().map(median).collect())
}

/// The experiment for this mode, computed on first use and shared by every figure of the
/// process.
pub(crate) fn experiment(quick: bool) -> Result<Arc<Experiment>> {
    static EXPERIMENT: PerMode<Experiment> = PerMode::new("experiment");
    EXPERIMENT.get_or_compute(quick, || run_experiment(quick))
}

fn run_experiment(quick: bool) -> Result<Experiment> {
    let sizes: Vec<usize> = TABLE_3_1.iter().map(|&(n, _)| n).collect();
    // The full run averages over twice the thesis's graphs; quick runs (CI, unoptimised
    // workspace crates) keep two per size and RDSP on the small ones.
    let (graphs_per_size, samples, rdsp_max_nodes) = if quick {
        (2, 500, 80)
    } else {
        (2 * THESIS_GRAPHS, THESIS_SAMPLES, 200)
    };
    // RDSP runs once (its time is that run's); the others are timed in repeated rounds.
    let options = MilpOptions::default();
    let mut runs = Vec::new();
    for &nodes in &sizes {
        for index in 0..graphs_per_size {
            let started = Instant::now();
            let seed = graph_seed(nodes, index);
            let problem = thesis_3_6(&Thesis36Params::new(nodes, seed))?;
            let (g, origin, goal) = (problem.graph(), problem.origin(), problem.goal());
            let no_path = || anyhow!("{nodes} nodes, graph {index}: no path");
            let nominal = nominal_path(g, origin, goal)?.ok_or_else(no_path)?;
            let arsp_path = arsp(g, goal, ALPHA)?
                .path_from(origin)
                .ok_or_else(no_path)?;
            let bertsimas = bertsimas_sim_pruned(g, origin, goal, GAMMA)?.ok_or_else(no_path)?;
            let mut paths = vec![
                (Planner::Nominal, nominal),
                (Planner::Arsp, arsp_path),
                (Planner::BertsimasSim, bertsimas.path.clone()),
            ];
            let mut rdsp_status = None;
            let mut rdsp_seconds = 0.0;
            if nodes <= rdsp_max_nodes {
                let rdsp_started = Instant::now();
                let route = rdsp(g, origin, goal, &options)?;
                rdsp_seconds = rdsp_started.elapsed().as_secs_f64();
                rdsp_status = Some(route.status);
                paths.push((Planner::Rdsp, route.path.ok_or_else(no_path)?));
            }
            let pruned_subproblems = bertsimas.subproblems;
            let only_paths: Vec<Path> = paths.iter().map(|(_, p)| p.clone()).collect();
            let costs = evaluate_paths(g, &only_paths, samples, seed)?;
            let wall_seconds = started.elapsed().as_secs_f64();

            // Timing, after the answers: each fast planner as the figures use it (ARSP and
            // Dijkstra build the whole tree from the goal), in interleaved rounds.
            let (rounds, batch) = if quick { (3, 2) } else { (9, 10) };
            let fast = interleaved_medians(
                rounds,
                batch,
                &mut [
                    &mut || {
                        black_box(nominal_tree(g, goal)?);
                        Ok(())
                    },
                    &mut || {
                        black_box(arsp(g, goal, ALPHA)?);
                        Ok(())
                    },
                ],
            )?;
            // After a warm-up, five rounds in the quick run, not one: a single run of a
            // fraction of a millisecond on a shared machine can be several times its median
            // (the quick run's 50-node point once came out at three times the 110-node one).
            // The full run keeps three: its every-d runs take up to a quarter of a second, and
            // its median over 16 graphs per size absorbs an outlier.
            let mut full_subproblems = 0;
            let slow = interleaved_medians(
                if quick { 5 } else { 3 },
                1,
                &mut [
                    &mut || {
                        black_box(bertsimas_sim_pruned(g, origin, goal, GAMMA)?);
                        Ok(())
                    },
                    &mut || {
                        let route = black_box(bertsimas_sim(g, origin, goal, GAMMA)?);
                        full_subproblems = route.map_or(0, |r| r.subproblems);
                        Ok(())
                    },
                ],
            )?;
            // RDSP's answer run above is its warm-up; the quick run, whose RDSP graphs are
            // small, also takes the median of three more runs. The full run keeps the one run
            // (16 graphs per size, and a median over them).
            if quick && nodes <= rdsp_max_nodes {
                rdsp_seconds = interleaved_medians(
                    3,
                    1,
                    &mut [&mut || {
                        black_box(rdsp(g, origin, goal, &options)?);
                        Ok(())
                    }],
                )?[0];
            }
            let (nominal_seconds, arsp_seconds) = (fast[0], fast[1]);
            let (pruned_seconds, full_seconds) = (slow[0], slow[1]);
            let seconds = |planner| match planner {
                Planner::Nominal => nominal_seconds,
                Planner::Arsp => arsp_seconds,
                Planner::Rdsp => rdsp_seconds,
                Planner::BertsimasSim => pruned_seconds,
            };
            let outcomes = paths
                .into_iter()
                .zip(costs)
                .map(|((planner, path), cost)| {
                    let outcome = Outcome {
                        mean: cost.mean,
                        sd: cost.sd,
                        arcs: path.len(),
                        seconds: seconds(planner),
                        path,
                    };
                    (planner, outcome)
                })
                .collect();
            runs.push(GraphRun {
                nodes,
                index,
                seed,
                arcs: g.arc_count(),
                outcomes,
                rdsp_status,
                bertsimas_sim_full_seconds: full_seconds,
                bertsimas_sim_subproblems: (pruned_subproblems, full_subproblems),
                wall_seconds,
            });
        }
    }
    Ok(Experiment {
        quick,
        sizes,
        graphs_per_size,
        samples,
        rdsp_max_nodes,
        runs,
    })
}

/// Table 3.1.
pub(crate) struct Table3_1;

/// Table 3.2.
pub(crate) struct Table3_2;

impl Figure for Table3_1 {
    fn id(&self) -> &'static str {
        "table3-1"
    }

    fn title(&self) -> &'static str {
        "Table 3.1: problem sizes of the random graphs (nodes, mean arc count)"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let experiment = experiment(ctx.quick)?;
        let mut lines = Vec::new();
        let mut ours = Vec::new();
        for &(nodes, thesis_arcs) in &TABLE_3_1 {
            let runs = experiment.of_size(nodes);
            let arcs: Vec<f64> = runs.iter().map(|r| r.arcs as f64).collect();
            let path_arcs: Vec<f64> = runs
                .iter()
                .map(|r| r.outcomes[&Planner::Nominal].arcs as f64)
                .collect();
            let mean_arcs = Summary::of(&arcs).mean;
            let mean_path = Summary::of(&path_arcs).mean;
            ours.push(mean_arcs);
            lines.push(vec![
                nodes.to_string(),
                thesis_arcs.to_string(),
                format!("{mean_arcs:.0}"),
                format!("{:.2}", 2.0 * mean_arcs / nodes as f64),
                format!("{mean_path:.1}"),
                runs.len().to_string(),
            ]);
        }
        let labels: Vec<String> = TABLE_3_1
            .iter()
            .map(|&(n, _)| format!("{n} nodes"))
            .collect();
        let svg = chart::grouped_bar_chart(
            self.title(),
            &labels,
            &[
                (
                    "thesis E(|A|)",
                    TABLE_3_1.iter().map(|&(_, a)| a as f64).collect(),
                ),
                ("ours (mean)", ours.clone()),
            ],
            "arcs",
        )?;
        let csv = csv::to_string(
            &[
                "nodes",
                "thesis_mean_arcs",
                "our_mean_arcs",
                "our_mean_degree",
                "our_nominal_path_arcs",
                "graphs",
            ],
            lines,
        );
        let worst = TABLE_3_1
            .iter()
            .zip(&ours)
            .map(|(&(_, t), &o)| (o - t as f64).abs() / t as f64)
            .fold(0.0, f64::max);
        let rows =
            vec![ReportRow::new(
            "Table 3.1 mean arc count for 50, 80, 110, 140, 170, 200 nodes",
            TABLE_3_1
                .iter()
                .map(|&(_, a)| a.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            format!(
                "{} (largest difference {:.1}%)",
                ours.iter()
                    .map(|a| format!("{a:.0}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                100.0 * worst
            ),
            "the thesis's arc counts vary by graph; our generator (minimum spanning tree, then \
             the shortest remaining pairs) is given the mean and hits it exactly in every graph",
        )
        // Equal by construction: the generator takes these counts.
        .with_verdict(Verdict::NoComparison)];
        Ok(FigureOutput { svg, csv, rows })
    }
}

/// The thesis's Table 3.2 averages (200 nodes, 8 graphs): (mean %, sd %) per robust planner.
pub(crate) fn thesis_table_3_2_average(planner: Planner) -> Option<(f64, f64)> {
    match planner {
        Planner::Nominal => None,
        Planner::Arsp => Some((0.29, -8.92)),
        Planner::Rdsp => Some((0.73, -9.34)),
        Planner::BertsimasSim => Some((3.43, -5.5)),
    }
}

/// Table 3.2's averages of a robust planner as a report cell.
pub(crate) fn thesis_change(planner: Planner) -> String {
    match thesis_table_3_2_average(planner) {
        // As the thesis prints them: Bertsimas-Sim's sd is "5.5%" in the text.
        Some((mean, sd)) => format!("mean {mean:+}%, sd {sd:+}% (average of 8)"),
        None => String::new(),
    }
}

impl Figure for Table3_2 {
    fn id(&self) -> &'static str {
        "table3-2"
    }

    fn title(&self) -> &'static str {
        "Table 3.2: mean and sd of path cost, 200 nodes, nominal / ARSP / RDSP / Bertsimas-Sim"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let experiment = experiment(ctx.quick)?;
        let runs = experiment.of_size(200);
        let mut lines = Vec::new();
        for run in &runs {
            let mut line = vec![(run.index + 1).to_string(), run.seed.to_string()];
            for planner in Planner::ALL {
                match (run.outcomes.get(&planner), run.change(planner)) {
                    (Some(o), Some((dm, ds))) => line.extend([
                        format!("{:.4}", o.mean),
                        format!("{:.4}", o.sd),
                        format!("{dm:.2}"),
                        format!("{ds:.2}"),
                    ]),
                    _ => line.extend([String::new(), String::new(), String::new(), String::new()]),
                }
            }
            lines.push(line);
        }
        let mut headers = vec!["graph".to_owned(), "seed".to_owned()];
        for planner in Planner::ALL {
            for what in ["mean", "sd", "mean_change_percent", "sd_change_percent"] {
                headers.push(format!("{}_{what}", planner.column()));
            }
        }
        let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
        let csv = csv::to_string(&header_refs, lines);
        let svg = distribution_chart(self.title(), "Table 3.2, 200 nodes", &runs)?;

        let note = experiment.quick_note();
        let mut rows = Vec::new();
        let (m, s) = nominal_cost_summaries(&runs);
        rows.push(ReportRow::new(
            "Table 3.2 nominal path: mean cost, sd of cost (range over graphs)",
            format!("{} (8 graphs)", thesis_nominal()),
            format!(
                "mean {:.2}-{:.2}, sd {:.3}-{:.3} ({})",
                m.min,
                m.max,
                s.min,
                s.max,
                graphs(m.count)
            ),
            format!(
                "{note}our graphs' averages (mean {:.2}, sd {:.3}) against the thesis's ranges (the mean's by \
                 calibration, the sd's measured); {COST_SCALE_WHY}",
                m.mean, s.mean
            ),
        )
        .differs_if(nominal_differs(m, s)));
        for planner in Planner::ROBUST {
            let why = match planner {
                Planner::Arsp => format!("{}; and {ARSP_SCALE_WHY}", change_why(planner)),
                _ => change_why(planner).to_owned(),
            };
            rows.push(change_row(
                &format!(
                    "Table 3.2 {} change from nominal, 200 nodes",
                    planner.name()
                ),
                thesis_change(planner),
                planner,
                &runs,
                &note,
                &why,
                true,
            ));
        }
        let keeps = |run: &&&GraphRun| {
            run.outcomes[&Planner::Arsp].path == run.outcomes[&Planner::Nominal].path
        };
        let unchanged = runs.iter().filter(keeps).count();
        let first = runs.iter().filter(|r| r.index < THESIS_GRAPHS);
        let (first_count, first_unchanged) = (first.clone().count(), first.filter(keeps).count());
        rows.push(
            ReportRow::new(
                "Table 3.2 graphs where ARSP keeps the nominal path",
                "2 of 8",
                format!(
                    "{unchanged} of {} ({first_unchanged} of the first {first_count})",
                    runs.len()
                ),
                format!(
                    "{note}the share depends on how often the nominal path crosses the square \
                     of high uncertainty, which the thesis's unstated origin and goal decide; \
                     and {ARSP_SCALE_WHY}"
                ),
            )
            // More than two binomial standard errors from the thesis's share (2 of 8) differs.
            .differs_if({
                let (share, thesis) = (unchanged as f64 / runs.len().max(1) as f64, 0.25);
                let error = (thesis * (1.0 - thesis) / runs.len().max(1) as f64).sqrt();
                (share - thesis).abs() > 2.0 * error
            }),
        );
        let statuses: Vec<MilpStatus> = experiment
            .runs
            .iter()
            .filter_map(|r| r.rdsp_status)
            .collect();
        let optimal = statuses
            .iter()
            .filter(|&&s| s == MilpStatus::Optimal)
            .count();
        rows.push(ReportRow::new(
            "Sec. 3.6.3 experiment wall time: 6 sizes x 8 graphs, 4 planners, Monte Carlo (goal: under 60 s on 2 cores)",
            "not reported (CPLEX on a Pentium 4)",
            format!(
                "{:.1} s for the first {} of each size ({} in all, {:.1} s); RDSP optimal on \
                 {optimal} of {}",
                experiment.thesis_sized_seconds(),
                graphs(THESIS_GRAPHS.min(experiment.graphs_per_size)),
                graphs(experiment.runs.len()),
                experiment.runs.iter().map(|r| r.wall_seconds).sum::<f64>(),
                graphs(statuses.len())
            ),
            format!(
                "{note}{} realizations per graph; timing repetitions for Fig. 3-9 excluded",
                experiment.samples
            ),
        ));
        Ok(FigureOutput { svg, csv, rows })
    }
}

/// Why our costs are on the scale they are (see `THESIS_3_6_COST_PER_LENGTH`).
pub(crate) const COST_SCALE_WHY: &str = "costs in the thesis's unit: an arc's lower cost is \
     2.08 times its length (our cost per unit length, calibrated on this row's mean alone; \
     with plain lengths the means are 1.9 and ARSP at alpha = 3 barely moves, sd -2%); origin \
     (0, 0), goal (1, 1)";

/// How ARSP's change from nominal depends on the calibrated cost scale
/// ([`COST_SCALE_WHY`]).
pub(crate) const ARSP_SCALE_WHY: &str = "ARSP's change depends on the cost scale, which we \
     calibrated: costs, and so their sds, are 2.08 times those of plain lengths, and scaling \
     every cost by k is ARSP at alpha 3k instead of 3 (with plain lengths ARSP barely leaves \
     the nominal path, sd -2%)";

/// Why a robust planner's Table 3.2 average may differ from the thesis's.
fn change_why(planner: Planner) -> &'static str {
    match planner {
        Planner::Nominal => "",
        Planner::Arsp => {
            "within the sampling spread: the thesis's 8 per-graph sd changes run from 0 to -27% \
             (standard error of their mean about 3 points)"
        }
        Planner::Rdsp => {
            "within the spread of per-graph changes; RDSP's choice does not depend on the cost \
             scale"
        }
        Planner::BertsimasSim => {
            "unresolved: ours equals its MILP on HiGHS (tested), and its choice does not depend \
             on the cost scale; the thesis gives no detail of its CPLEX model"
        }
    }
}

/// Table 3.2's ranges of the nominal path's mean and sd of cost over its 8 graphs.
const THESIS_NOMINAL_MEAN: (f64, f64) = (3.53, 4.39);
const THESIS_NOMINAL_SD: (f64, f64) = (0.08, 0.24);

/// Table 3.2's nominal ranges as a report cell: `mean 3.53-4.39, sd 0.08-0.24`.
pub(crate) fn thesis_nominal() -> String {
    format!(
        "mean {}-{}, sd {}-{}",
        THESIS_NOMINAL_MEAN.0, THESIS_NOMINAL_MEAN.1, THESIS_NOMINAL_SD.0, THESIS_NOMINAL_SD.1
    )
}

/// Whether our graphs' average nominal mean and sd lie outside Table 3.2's ranges over its
/// graphs. Only the sd can: the costs' scale is calibrated on the mean ([`COST_SCALE_WHY`]).
pub(crate) fn nominal_differs(means: Summary, sds: Summary) -> bool {
    let within = |x: f64, (low, high): (f64, f64)| (low..=high).contains(&x);
    !(within(means.mean, THESIS_NOMINAL_MEAN) && within(sds.mean, THESIS_NOMINAL_SD))
}

/// The summaries over `runs` of the nominal path's Monte Carlo mean and sd of cost.
pub(crate) fn nominal_cost_summaries(runs: &[&GraphRun]) -> (Summary, Summary) {
    let of = |pick: fn(&Outcome) -> f64| -> Summary {
        let values: Vec<f64> = runs
            .iter()
            .map(|r| pick(&r.outcomes[&Planner::Nominal]))
            .collect();
        Summary::of(&values)
    };
    (of(|o| o.mean), of(|o| o.sd))
}

/// A report row of one robust planner's change from nominal over `runs`, beside Table 3.2's
/// averages; its why is `note` (the quick run's, or empty) and then `why` where the planner
/// ran, or why it did not. With `judged_at_200_nodes` (the row is of Table 3.2's size, so its
/// thesis cell holds the averages) the averages decide its verdict.
pub(crate) fn change_row(
    item: &str,
    thesis: String,
    planner: Planner,
    runs: &[&GraphRun],
    note: &str,
    why: &str,
    judged_at_200_nodes: bool,
) -> ReportRow {
    let changes: Vec<(f64, f64)> = runs.iter().filter_map(|r| r.change(planner)).collect();
    if changes.is_empty() {
        return ReportRow::new(
            item,
            thesis,
            "not run",
            format!("{note}RDSP is run only up to the quick run's size limit"),
        )
        .with_verdict(Verdict::NoComparison);
    }
    let means: Vec<f64> = changes.iter().map(|c| c.0).collect();
    let sds: Vec<f64> = changes.iter().map(|c| c.1).collect();
    let (mean_summary, sd_summary) = (Summary::of(&means), Summary::of(&sds));
    // Each average against the thesis's, as two means apart by more than APART standard
    // errors of their difference: ours over our graphs, the thesis's over its 8, taken to
    // spread as ours do.
    let apart = |ours: Summary, thesis: f64| {
        let error = ours.sd * (1.0 / ours.count.max(1) as f64 + 1.0 / THESIS_GRAPHS as f64).sqrt();
        let gap = (ours.mean - thesis).abs();
        (gap > APART * error, gap / error.max(f64::MIN_POSITIVE))
    };
    let thesis_average = thesis_table_3_2_average(planner).filter(|_| judged_at_200_nodes);
    let judged = thesis_average.map(|(thesis_mean, thesis_sd)| {
        let (mean_apart, mean_errors) = apart(mean_summary, thesis_mean);
        let (sd_apart, sd_errors) = apart(sd_summary, thesis_sd);
        (
            mean_apart || sd_apart,
            format!(
                "the mean change is {mean_errors:.1} and the sd change {sd_errors:.1} standard errors of the \
                 difference from the thesis's (the bar: {APART:.0}; the thesis's 8 graphs taken to spread as ours); "
            ),
        )
    });
    let row = ReportRow::new(
        item,
        thesis,
        format!(
            "mean {}, sd {}",
            mean_summary.describe(2, "%"),
            sd_summary.describe(2, "%")
        ),
        format!(
            "{note}{}{why}",
            judged.as_ref().map_or("", |(_, words)| words.as_str())
        )
        .trim_end_matches("; ")
        .to_owned(),
    );
    match judged {
        Some((differs, _)) => row.differs_if(differs),
        None => row,
    }
}

/// How many standard errors of the difference two means may lie apart and agree.
const APART: f64 = 2.0;

/// The chart of Figs. 3-7, 3-8, 3-14 to 3-17(b) and Table 3.2: per robust planner, the
/// change of mean and of sd from nominal on every graph, and their average over the graphs.
/// Points on a categorical axis rather than bars, so that a change of zero (the planner kept
/// the nominal path) shows as a point on the zero line instead of a bar of no height, which
/// could not be told from a missing one. A planner that did not run at this size (RDSP past
/// the quick run's limit) has no column, and the axis under the columns says so. `heading` is
/// the title without the planners, which the columns name.
fn change_chart(heading: &str, runs: &[&GraphRun]) -> Result<String> {
    let mut columns = Vec::new();
    let mut not_run = Vec::new();
    for planner in Planner::ROBUST {
        let changes: Vec<(f64, f64)> = runs.iter().filter_map(|r| r.change(planner)).collect();
        if changes.is_empty() {
            not_run.push(planner.name());
            continue;
        }
        columns.push((
            format!("{} mean", planner.name()),
            changes.iter().map(|c| c.0).collect(),
        ));
        columns.push((
            format!("{} sd", planner.name()),
            changes.iter().map(|c| c.1).collect(),
        ));
    }
    let chart = LineChart::new(
        &format!("{heading} ({})", graphs(runs.len())),
        &not_run_note(&not_run),
        "change from nominal Dijkstra (%)",
    )
    .horizontal_line(0.0, "nominal");
    column_points(chart, columns)
}

/// `chart` with a categorical axis of `columns` (label, one value per graph): each graph's
/// value as a point, and over them the average as a larger one.
fn column_points(chart: LineChart, columns: Vec<(String, Vec<f64>)>) -> Result<String> {
    let (mut each, mut average) = (Vec::new(), Vec::new());
    for (x, (_, values)) in columns.iter().enumerate() {
        let x = x as f64;
        each.extend(values.iter().map(|&value| (x, value)));
        average.push((x, Summary::of(values).mean));
    }
    let labels = columns.into_iter().map(|(label, _)| label).collect();
    chart
        .x_ticks(XTicks::Labels(labels))
        // The averages first, so that the graphs' smaller points show on top of them.
        .series(
            Series::new("average over graphs", average)
                .style(Style::Points)
                .width(5)
                .colour(palette(1)),
        )
        .series(
            Series::new("each graph", each)
                .style(Style::Points)
                .colour(palette(0)),
        )
        .to_svg()
}

/// The note under a chart's columns on the planners that have none.
fn not_run_note(not_run: &[&str]) -> String {
    if not_run.is_empty() {
        String::new()
    } else {
        format!(
            "{}: full run only (not run at this size in the quick run)",
            not_run.join(", ")
        )
    }
}

/// Panel (a) of Figs. 3-7, 3-8 and 3-14 to 3-17, half of it: per planner, the Monte Carlo
/// mean (`pick` = the mean) or sd of path cost on every graph, and their average. A planner
/// that did not run at this size has no column.
fn cost_chart(
    heading: &str,
    what: &str,
    runs: &[&GraphRun],
    pick: fn(&Outcome) -> f64,
) -> Result<String> {
    let mut columns = Vec::new();
    let mut not_run = Vec::new();
    for planner in Planner::ALL {
        let values: Vec<f64> = runs
            .iter()
            .filter_map(|r| r.outcomes.get(&planner).map(pick))
            .collect();
        if values.is_empty() {
            not_run.push(planner.name());
        } else {
            columns.push((planner.name().to_owned(), values));
        }
    }
    let chart = LineChart::new(
        heading,
        &not_run_note(&not_run),
        &format!("{what} of path cost"),
    );
    column_points(chart, columns)
}

/// The chart of a cost-distribution figure as the thesis draws it (sec. 3.6.3: "the mean
/// and the standard deviation of path cost are plotted for the 4 algorithms", then their
/// change from nominal): (a) the mean and the sd of path cost of each planner on every
/// graph, (b) their change from nominal ([`change_chart`]). `title` heads the figure;
/// `heading` is it without the planners, which the columns name.
pub(crate) fn distribution_chart(title: &str, heading: &str, runs: &[&GraphRun]) -> Result<String> {
    let of = graphs(runs.len());
    let panels = [
        (
            "(a) mean of path cost".to_owned(),
            cost_chart(&format!("{heading}: mean ({of})"), "mean", runs, |o| o.mean)?,
        ),
        (
            "(a) standard deviation of path cost".to_owned(),
            cost_chart(&format!("{heading}: sd ({of})"), "sd", runs, |o| o.sd)?,
        ),
        (
            "(b) change from nominal Dijkstra's".to_owned(),
            change_chart(&format!("{heading}: change from nominal"), runs)?,
        ),
    ];
    panel_grid(title, &panels, 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_averages_are_those_of_table_3_2_rows() {
        // Table 3.2's ARSP sd column: its mean is the -8.92% the text quotes.
        let arsp_sd = [-27.44, -8.47, -13.35, -1.96, 0.0, -11.41, -8.72, 0.0];
        let mean = Summary::of(&arsp_sd).mean;
        assert!((mean - thesis_table_3_2_average(Planner::Arsp).unwrap().1).abs() < 0.005);
    }

    #[test]
    fn graph_counts_agree_in_number() {
        assert_eq!(graphs(1), "1 graph");
        assert_eq!(graphs(2), "2 graphs");
        assert_eq!(graphs(0), "0 graphs");
    }

    #[test]
    fn interleaved_timing_runs_every_planner_every_round() {
        let (mut a, mut b) = (0, 0);
        let seconds = interleaved_medians(
            3,
            4,
            &mut [
                &mut || {
                    a += 1;
                    Ok(())
                },
                &mut || {
                    b += 1;
                    Ok(())
                },
            ],
        )
        .unwrap();
        // One untimed warm-up run each, then 3 rounds of 4.
        assert_eq!((a, b), (13, 13));
        assert!(seconds.len() == 2 && seconds.iter().all(|&s| s >= 0.0));
    }
}
