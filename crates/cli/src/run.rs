//! `uavplan run`: flies a scenario through the mission loop (thesis Fig. 2-1) and prints the
//! timeline of replans (trigger, assignment, phase times, solver trouble), the losses and
//! visits, and what was left; with `--out`, the trajectory panels of Fig. 2-4 and the timing
//! plot as SVG.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::Format;
use crate::assign::{AssignerArg, RhtaArgs};
use crate::output::count;
use anyhow::{Context, Result};
use clap::ValueEnum;
use serde::Serialize;
use uavplan_geom::ShortNumber;
use uavplan_mission::{
    Assigner, CostMapMode, Earned, LostVehicle, MissionEnd, MissionOptions, MissionReport,
    ReplanRecord, ReplanSeconds, Scenario, Visit, run_mission, timing_svg, trajectory_svg,
};
use uavplan_rhta::{SolveRecord, SolveStatus};

/// How the cost map is updated at a replan.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum CostMapArg {
    /// Update the graph and repair the affected rows (thesis sec. 2.2).
    #[default]
    Incremental,
    /// Rebuild everything at every replan.
    Scratch,
}

impl From<CostMapArg> for CostMapMode {
    fn from(mode: CostMapArg) -> CostMapMode {
        match mode {
            CostMapArg::Incremental => CostMapMode::Incremental,
            CostMapArg::Scratch => CostMapMode::Scratch,
        }
    }
}

/// The arguments of `uavplan run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scenario (.ron or .json).
    pub scenario: PathBuf,
    /// How the cost map is updated at each replan.
    #[arg(long, value_enum, default_value_t)]
    pub costmap: CostMapArg,
    /// Plan robust paths with ARSP and this alpha (c + alpha sigma^2); nominal without.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_parser = crate::option_value::non_negative_number
    )]
    pub alpha: Option<f64>,
    /// The task assigner of every replan (compare them by what the visits earned).
    #[arg(long, value_enum, default_value_t)]
    pub assigner: AssignerArg,
    /// Horizon, discount and time limit of the task assignment.
    #[command(flatten)]
    pub rhta: RhtaArgs,
    /// Write `replan-<k>.svg` (the team and its plans at replan k, from 0), `final.svg` and
    /// `timing.svg` into this directory, and remove the `replan-<k>.svg` of an earlier run
    /// that this one does not write.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// The JSON document of a run: the contract, then the rest of the report.
#[derive(Debug, Serialize)]
pub struct RunDoc<'a> {
    /// The scenario's name.
    pub scenario: &'a str,
    /// The alpha of robust planning (`--alpha`); `null` for nominal paths.
    pub alpha: Option<f64>,
    /// The task assigner (`--assigner`): `rhta`, `greedy` or `exact`.
    pub assigner: Assigner,
    /// Each replan.
    pub replans: Vec<ReplanDoc<'a>>,
    /// Each visit, with the target's value.
    pub visited: &'a [Visit],
    /// What the visits earned: their values' sum, and the same discounted to the start.
    pub earned: Earned,
    /// The ids of the targets never visited.
    pub unassigned: Vec<u32>,
    /// Why each was not: the reason's code and the same in words.
    pub unassigned_reasons: Vec<crate::assign::ReasonDoc>,
    /// The targets removed by an event before a visit, with the event's time.
    pub removed: Vec<RemovedDoc>,
    /// The vehicles lost, each with the replan it asked for.
    pub lost: &'a [uavplan_mission::LostVehicle],
    /// How the mission ended.
    pub end: MissionEnd,
    /// When.
    pub end_time: f64,
}

/// One replan in the JSON document.
#[derive(Debug, Serialize)]
pub struct ReplanDoc<'a> {
    /// Mission time.
    pub time: f64,
    /// What asked for it.
    pub trigger: &'a str,
    /// Each vehicle's targets in order, keyed by the vehicle's id.
    pub assignment: &'a BTreeMap<u32, Vec<u32>>,
    /// Seconds per phase.
    pub seconds: ReplanSeconds,
    /// Each MILP's status.
    pub solves: Vec<&'static str>,
    /// Why the replan fell back to the greedy assignment (`null` when it did not).
    pub fallback: Option<&'a str>,
    /// The assignment's score, as its assigner measures it (from the replan's time).
    pub score: f64,
    /// Each vehicle's route: its mean cost and variance.
    pub routes: Vec<RouteDoc>,
}

/// One vehicle's route at a replan in the JSON document.
#[derive(Debug, Serialize)]
pub struct RouteDoc {
    /// The vehicle.
    pub vehicle: u32,
    /// The route's mean cost: its length (an arc's mean cost is its length).
    pub mean: f64,
    /// The route's cost variance: the sum of its arcs' (0 outside uncertainty regions).
    pub variance: f64,
}

/// A target removed by an event in the JSON document.
#[derive(Debug, Serialize)]
pub struct RemovedDoc {
    /// The target.
    pub target: u32,
    /// Mission time of the event.
    pub time: f64,
}

/// The document `--format json` prints.
pub fn run_document(report: &MissionReport) -> RunDoc<'_> {
    RunDoc {
        scenario: &report.scenario,
        alpha: report.alpha,
        assigner: report.assigner,
        replans: report
            .replans
            .iter()
            .map(|r| ReplanDoc {
                time: r.time,
                trigger: &r.trigger,
                assignment: &r.assignment,
                seconds: r.seconds,
                solves: r.solves.iter().map(|s| s.status.as_str()).collect(),
                fallback: r.fallback.as_deref(),
                score: r.score,
                routes: r
                    .routes
                    .iter()
                    .map(|route| RouteDoc {
                        vehicle: route.vehicle,
                        mean: route.length,
                        variance: route.variance,
                    })
                    .collect(),
            })
            .collect(),
        visited: &report.visited,
        earned: report.earned,
        unassigned: report.unassigned.iter().map(|u| u.target).collect(),
        unassigned_reasons: report
            .unassigned
            .iter()
            .map(crate::assign::ReasonDoc::of)
            .collect(),
        removed: report
            .removed
            .iter()
            .map(|(&target, &time)| RemovedDoc { target, time })
            .collect(),
        lost: &report.lost,
        end: report.end,
        end_time: report.end_time,
    }
}

/// The timeline for people: the replans, the losses and the visits in time order (each loss
/// just before the replan it asked for, after the visits up to then), then the targets
/// removed by an event, how many were visited, those never visited and the end.
pub fn run_text(report: &MissionReport) -> String {
    let mut text = format!("mission {}", report.scenario);
    if let Some(alpha) = report.alpha {
        let _ = write!(
            text,
            " (robust paths: ARSP, alpha = {})",
            ShortNumber(alpha)
        );
    }
    if report.assigner != Assigner::default() {
        let _ = write!(text, " (assigner: {})", report.assigner);
    }
    text.push('\n');
    let mut visits = report.visited.iter().peekable();
    // The visits that flew a plan before replan `k` (all of them with `usize::MAX`).
    let mut write_visits_before = |text: &mut String, k: usize| {
        while let Some(visit) = visits.next_if(|v| v.plan < k) {
            let _ = writeln!(
                text,
                "t={:.1}s  target {} visited by vehicle {}",
                visit.time, visit.target, visit.vehicle
            );
        }
    };
    for (k, replan) in report.replans.iter().enumerate() {
        write_visits_before(&mut text, k);
        for lost in report.lost.iter().filter(|l| l.replan == Some(k)) {
            write_loss(&mut text, lost);
        }
        write_replan(&mut text, k, replan, report.alpha.is_some());
    }
    write_visits_before(&mut text, usize::MAX);
    // The losses no replan followed: the last vehicles.
    let replans = report.replans.len();
    for lost in &report.lost {
        if lost.replan.is_none_or(|k| k >= replans) {
            write_loss(&mut text, lost);
        }
    }
    for (target, time) in &report.removed {
        let _ = writeln!(text, "removed: target {target} at t={time:.1}s");
    }
    let _ = write!(text, "visited: {}", count(report.visited.len(), "target"));
    let earned = report.earned;
    if !report.visited.is_empty() {
        let _ = write!(
            text,
            ", value {} ({:.1} discounted to the start, {} per second)",
            ShortNumber(significant(earned.value)),
            earned.discounted,
            ShortNumber(earned.discount)
        );
    }
    text.push('\n');
    for unassigned in &report.unassigned {
        let _ = writeln!(
            text,
            "never visited: target {} ({})",
            unassigned.target, unassigned.reason
        );
    }
    let end = match report.end {
        MissionEnd::Complete => "complete",
        MissionEnd::AllVehiclesLost => "every vehicle lost",
        MissionEnd::InFlight => "in flight",
    };
    let _ = writeln!(text, "end: {end} at t={:.1}s", report.end_time);
    text
}

/// `x` to 12 significant digits: a sum of values as the scenario writes them, without the
/// rounding of the additions (`943.59`, not `943.5899999999999`). A sum with more digits
/// than that is rounded in the text; the JSON keeps every digit.
fn significant(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// Replan `k`'s block: its time, trigger, number and phase times; each vehicle's targets
/// (with a robust run, its route's mean and variance); the targets left out; and the solves'
/// statuses when any is not optimal.
fn write_replan(text: &mut String, k: usize, replan: &ReplanRecord, robust: bool) {
    let s = replan.seconds;
    let _ = writeln!(
        text,
        "t={:.1}s  replan {k} on {}  (visibility {:.2} ms, dijkstra {:.2} ms, assignment {:.2} ms, paths {:.2} ms)",
        replan.time,
        replan.trigger,
        s.visibility * 1e3,
        s.dijkstra * 1e3,
        s.assignment * 1e3,
        s.paths * 1e3
    );
    for (vehicle, targets) in &replan.assignment {
        let targets: Vec<String> = targets.iter().map(u32::to_string).collect();
        let _ = write!(text, "  vehicle {vehicle}: [{}]", targets.join(", "));
        let route = replan.routes.iter().find(|r| r.vehicle == *vehicle);
        if let Some(route) = route.filter(|r| robust && !r.targets.is_empty()) {
            let _ = write!(
                text,
                "  mean {:.1}, variance {:.2}",
                route.length, route.variance
            );
        }
        text.push('\n');
    }
    for unassigned in &replan.unassigned {
        let _ = writeln!(
            text,
            "  target {} unassigned: {}",
            unassigned.target, unassigned.reason
        );
    }
    if let Some(statuses) = solve_trouble(&replan.solves) {
        let _ = writeln!(text, "  solves: {statuses}");
    }
    if let Some(why) = &replan.fallback {
        let _ = writeln!(text, "  greedy assignment: {why}");
    }
}

/// How many solves ended in each status, `2 optimal, 3 fallback, 1 time limit`, when any is
/// not optimal; `None` when all are (or there are none).
fn solve_trouble(solves: &[SolveRecord]) -> Option<String> {
    if solves.iter().all(|s| s.status == SolveStatus::Optimal) {
        return None;
    }
    let counts: Vec<String> = [
        (SolveStatus::Optimal, "optimal"),
        (SolveStatus::Fallback, "fallback"),
        (SolveStatus::TimeLimit, "time limit"),
    ]
    .into_iter()
    .filter_map(|(status, name)| {
        let n = solves.iter().filter(|s| s.status == status).count();
        (n > 0).then(|| format!("{n} {name}"))
    })
    .collect();
    Some(counts.join(", "))
}

fn write_loss(text: &mut String, lost: &LostVehicle) {
    let _ = writeln!(
        text,
        "t={:.1}s  vehicle {} lost ({})",
        lost.time, lost.vehicle, lost.cause
    );
}

/// Writes the pictures of `--out` into `directory`: `replan-<k>.svg` for every replan,
/// `final.svg` and `timing.svg`. Every picture is drawn, then all are written or none (each
/// to a temporary file, the earlier files set aside, then all renamed into place:
/// `docs/mission.md`, "Output"), and the `replan-<k>.svg` files of an earlier run with `k`
/// at or past this run's count are removed. Returns the names removed.
pub fn write_pictures(
    directory: &Path,
    scenario: &Scenario,
    report: &MissionReport,
) -> Result<Vec<String>> {
    let replans = report.replans.len();
    let mut pictures: Vec<(String, String)> = (0..replans)
        .map(|k| {
            (
                format!("replan-{k}.svg"),
                trajectory_svg(scenario, report, Some(k)),
            )
        })
        .collect();
    pictures.push((
        "final.svg".to_owned(),
        trajectory_svg(scenario, report, None),
    ));
    pictures.push(("timing.svg".to_owned(), timing_svg(report)));
    crate::write_out_files(directory, &pictures)?;

    let written: Vec<String> = pictures.into_iter().map(|(name, _)| name).collect();
    crate::remove_earlier_pictures(directory, "replan-", &written)
}

/// Runs `uavplan run`.
pub fn run(args: &RunArgs) -> Result<ExitCode> {
    let rhta = args.rhta.options()?;
    let scenario = crate::load(&args.scenario)?;
    let options = MissionOptions {
        costmap: args.costmap.into(),
        alpha: args.alpha,
        assigner: args.assigner.into(),
        rhta,
    };
    // An --out that cannot take the pictures is said before the flight, not after it (and
    // checked again before anything is written).
    if let Some(directory) = &args.out {
        crate::check_out_directory(directory, &[])?;
    }
    let report =
        run_mission(&scenario, &options).with_context(|| args.scenario.display().to_string())?;
    // The timeline first: the mission was flown, whether or not its pictures can be written.
    match args.format {
        Format::Json => crate::print_json(&run_document(&report))?,
        Format::Text => crate::print_text(&run_text(&report))?,
    }
    if let Some(directory) = &args.out {
        let stale = write_pictures(directory, &scenario, &report)?;
        let replans = match report.replans.len() {
            0 => String::new(),
            1 => "replan-0.svg, ".to_owned(),
            n => format!("replan-0.svg to replan-{}.svg, ", n - 1),
        };
        eprintln!(
            "note: wrote {} to {}: {replans}final.svg, timing.svg",
            count(report.replans.len() + 2, "picture"),
            directory.display(),
        );
        if !stale.is_empty() {
            eprintln!(
                "note: removed {} of an earlier run from {}: {}",
                count(stale.len(), "replan picture"),
                directory.display(),
                stale.join(", ")
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
