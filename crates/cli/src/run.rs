//! `uavplan run`: flies a scenario through the mission loop (thesis Fig. 2-1) and prints the
//! timeline of replans (trigger, assignment, phase times), the visits and what was left; with
//! `--out`, the trajectory panels of Fig. 2-4 and the timing plot as SVG.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use crate::Format;
use crate::assign::RhtaArgs;
use crate::output::count;
use anyhow::{Context, Result};
use clap::ValueEnum;
use serde::Serialize;
use uavplan_mission::{
    CostMapMode, LostVehicle, MissionEnd, MissionOptions, MissionReport, ReplanSeconds,
    UnassignedTarget, Visit, run_mission, timing_svg, trajectory_svg, write_atomically,
};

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
    #[arg(long, allow_negative_numbers = true)]
    pub alpha: Option<f64>,
    /// Horizon, discount and time limit of the task assignment.
    #[command(flatten)]
    pub rhta: RhtaArgs,
    /// Write `replan-<k>.svg` (the team and its plans at each replan), `final.svg` and
    /// `timing.svg` into this directory.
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
    /// Each replan.
    pub replans: Vec<ReplanDoc<'a>>,
    /// Each visit.
    pub visited: &'a [Visit],
    /// The ids of the targets never visited.
    pub unassigned: Vec<u32>,
    /// Why each was not.
    pub unassigned_reasons: &'a [UnassignedTarget],
    /// The vehicles lost.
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
    /// RHTA's score.
    pub score: f64,
}

/// The document `--format json` prints.
pub fn run_document(report: &MissionReport) -> RunDoc<'_> {
    RunDoc {
        scenario: &report.scenario,
        replans: report
            .replans
            .iter()
            .map(|r| ReplanDoc {
                time: r.time,
                trigger: &r.trigger,
                assignment: &r.assignment,
                seconds: r.seconds,
                solves: r.solves.iter().map(|s| s.status.as_str()).collect(),
                score: r.score,
            })
            .collect(),
        visited: &report.visited,
        unassigned: report.unassigned.iter().map(|u| u.target).collect(),
        unassigned_reasons: &report.unassigned,
        lost: &report.lost,
        end: report.end,
        end_time: report.end_time,
    }
}

/// The timeline for people: the replans, the losses and the visits in time order (at one
/// moment a loss, then a visit, then the replan that follows them), then how many targets
/// were visited, those never visited and the end.
pub fn run_text(report: &MissionReport) -> String {
    let mut text = format!("mission {}\n", report.scenario);
    let mut losses = report.lost.iter().peekable();
    let mut visits = report.visited.iter().peekable();
    // Writes the losses and visits up to `time`, in time order (a loss first at a tie).
    let mut catch_up = |text: &mut String, time: f64| loop {
        let loss = losses.peek().filter(|l| l.time <= time).map(|l| l.time);
        let visit = visits.peek().filter(|v| v.time <= time).map(|v| v.time);
        match (loss, visit) {
            (Some(l), v) if v.is_none_or(|v| l <= v) => {
                write_loss(text, losses.next().expect("peeked"));
            }
            (_, Some(_)) => {
                let visit = visits.next().expect("peeked");
                let _ = writeln!(
                    text,
                    "t={:.1}s  target {} visited by vehicle {}",
                    visit.time, visit.target, visit.vehicle
                );
            }
            _ => break,
        }
    };
    for replan in &report.replans {
        catch_up(&mut text, replan.time);
        let s = replan.seconds;
        let _ = writeln!(
            text,
            "t={:.1}s  replan on {}  (visibility {:.2} ms, dijkstra {:.2} ms, assignment {:.2} ms, paths {:.2} ms)",
            replan.time,
            replan.trigger,
            s.visibility * 1e3,
            s.dijkstra * 1e3,
            s.assignment * 1e3,
            s.paths * 1e3
        );
        for (vehicle, targets) in &replan.assignment {
            let targets: Vec<String> = targets.iter().map(u32::to_string).collect();
            let _ = writeln!(text, "  vehicle {vehicle}: [{}]", targets.join(", "));
        }
        for unassigned in &replan.unassigned {
            let _ = writeln!(
                text,
                "  target {} unassigned: {}",
                unassigned.target, unassigned.reason
            );
        }
    }
    catch_up(&mut text, f64::INFINITY);
    let _ = writeln!(text, "visited: {}", count(report.visited.len(), "target"));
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

fn write_loss(text: &mut String, lost: &LostVehicle) {
    let _ = writeln!(
        text,
        "t={:.1}s  vehicle {} lost ({})",
        lost.time, lost.vehicle, lost.cause
    );
}

/// Runs `uavplan run`.
pub fn run(args: &RunArgs) -> Result<ExitCode> {
    let rhta = args.rhta.options()?;
    let scenario = crate::load(&args.scenario)?;
    let options = MissionOptions {
        costmap: args.costmap.into(),
        alpha: args.alpha,
        rhta,
    };
    let report =
        run_mission(&scenario, &options).with_context(|| args.scenario.display().to_string())?;
    if let Some(directory) = &args.out {
        std::fs::create_dir_all(directory)
            .with_context(|| format!("cannot create {}", directory.display()))?;
        let write = |name: String, svg: String| {
            let path = directory.join(name);
            write_atomically(&path, svg.as_bytes())
                .with_context(|| format!("cannot write {}", path.display()))
        };
        for k in 0..report.replans.len() {
            write(
                format!("replan-{k}.svg"),
                trajectory_svg(&scenario, &report, Some(k)),
            )?;
        }
        write(
            "final.svg".to_owned(),
            trajectory_svg(&scenario, &report, None),
        )?;
        write("timing.svg".to_owned(), timing_svg(&report))?;
    }
    match args.format {
        Format::Json => crate::print_json(&run_document(&report))?,
        Format::Text => print!("{}", run_text(&report)),
    }
    Ok(ExitCode::SUCCESS)
}
