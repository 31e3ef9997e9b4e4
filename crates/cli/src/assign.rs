//! `uavplan assign`: the task assignment of a scenario's start (thesis sec. 1.1.2), by RHTA
//! or by the greedy or exact baseline, printed as each vehicle's targets and arrival times, the score,
//! the targets left out and why, and a record of every MILP solve.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::ValueEnum;
use serde::Serialize;
use uavplan_mission::{
    Assigner, LeftOutReason, MissionOptions, UnassignedTarget, start_assignment_problem,
};
use uavplan_rhta::{Assignment, RhtaOptions, SolveStatus, VehiclePlan};

use crate::Format;

/// The task-assignment parameters that `uavplan assign` and `uavplan run` share.
#[derive(Debug, clap::Args)]
pub struct RhtaArgs {
    /// RHTA's horizon m: the most targets in one petal.
    #[arg(
        long,
        default_value_t = RhtaOptions::default().horizon,
        allow_negative_numbers = true,
        value_parser = crate::option_value::whole_number(1..=usize::MAX)
    )]
    pub horizon: usize,
    /// RHTA's time discount lambda per second, in (0, 1].
    #[arg(
        long,
        default_value_t = RhtaOptions::default().discount,
        allow_negative_numbers = true,
        value_parser = crate::option_value::fraction
    )]
    pub discount: f64,
    /// Time limit of each horizon's MILP, in seconds.
    #[arg(
        long,
        default_value_t = 10.0,
        allow_negative_numbers = true,
        value_parser = crate::option_value::seconds
    )]
    pub time_limit: f64,
}

impl RhtaArgs {
    /// The options these arguments ask for; errors name the argument at fault.
    pub fn options(&self) -> Result<RhtaOptions> {
        let time_limit = crate::seconds_option("time-limit", self.time_limit)?;
        if self.horizon == 0 {
            bail!("--horizon must be at least 1");
        }
        if !(self.discount > 0.0 && self.discount <= 1.0) {
            bail!("--discount must be in (0, 1], not {}", self.discount);
        }
        Ok(RhtaOptions {
            horizon: self.horizon,
            discount: self.discount,
            time_limit: Some(time_limit),
            ..RhtaOptions::default()
        })
    }
}

/// The task assigner (`run`: of every replan).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum AssignerArg {
    /// RHTA: petals of up to --horizon targets, one MILP per horizon (the thesis's).
    #[default]
    Rhta,
    /// The greedy baseline: each vehicle takes its best next target, round by round.
    Greedy,
    /// The exact baseline: one MILP over every ordered subset of targets (small problems
    /// only: past its petal cap, `assign` stops with the error and a replan of `run` falls
    /// back to greedy, saying why).
    Exact,
}

impl From<AssignerArg> for Assigner {
    fn from(assigner: AssignerArg) -> Assigner {
        match assigner {
            AssignerArg::Rhta => Assigner::Rhta,
            AssignerArg::Greedy => Assigner::Greedy,
            AssignerArg::Exact => Assigner::Exact,
        }
    }
}

/// The arguments of `uavplan assign`.
#[derive(Debug, clap::Args)]
pub struct AssignArgs {
    /// The scenario (.ron or .json).
    pub scenario: PathBuf,
    /// The assigner: RHTA, or the greedy or the exact baseline.
    #[arg(long, value_enum, default_value_t)]
    pub assigner: AssignerArg,
    /// The same as --assigner exact: the exact full-permutation baseline (small scenarios
    /// only; --horizon is then ignored).
    #[arg(long, conflicts_with = "assigner")]
    pub exact: bool,
    /// Horizon, discount and time limit.
    #[command(flatten)]
    pub rhta: RhtaArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// The JSON document of an assignment.
#[derive(Debug, Serialize)]
pub struct AssignDoc<'a> {
    /// Every vehicle with its targets in order and its arrival time at each.
    pub vehicles: &'a [VehiclePlan],
    /// Sum over the visits of `value * lambda^arrival`, arrivals from the planning moment
    /// (the first vehicle's availability, at the start 0).
    pub score: f64,
    /// The ids of the targets not assigned.
    pub unassigned: Vec<u32>,
    /// Why each was not.
    pub unassigned_reasons: Vec<ReasonDoc>,
    /// One record per MILP solve (one per horizon; one in all with the exact assigner, none
    /// with greedy).
    pub solves: Vec<SolveDoc>,
}

/// One solve in the JSON document.
#[derive(Debug, Serialize)]
pub struct SolveDoc {
    /// Wall-clock seconds: petal enumeration and every MILP round.
    pub seconds: f64,
    /// `optimal`, `time_limit` or `fallback`.
    pub status: &'static str,
    /// MILP petal columns.
    pub petals: usize,
    /// MILP rounds (more than 1 when timing cuts were added).
    pub rounds: usize,
}

/// Why a target was left out, as the JSON documents of `assign` and `run` give it: the
/// reason's machine code in `reason` ([`LeftOutReason::code`]: task assignment's codes of
/// `docs/rhta.md`, and the mission loop's of `docs/mission.md`) and the same in words in
/// `explanation`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ReasonDoc {
    /// The target.
    pub target: u32,
    /// The machine code of the reason.
    pub reason: &'static str,
    /// The reason in words.
    pub explanation: String,
    /// The target it must follow, for `predecessor_unservable` and `predecessor_not_found`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub predecessor: Option<u32>,
}

impl ReasonDoc {
    /// The document of one left-out target.
    pub fn of(unassigned: &UnassignedTarget) -> ReasonDoc {
        ReasonDoc {
            target: unassigned.target,
            reason: unassigned.reason.code(),
            explanation: unassigned.reason.to_string(),
            predecessor: unassigned.reason.predecessor(),
        }
    }
}

/// The targets left out of `assignment`, with those kept out of the problem itself,
/// sorted by id.
pub fn left_out(assignment: &Assignment, kept_out: &[UnassignedTarget]) -> Vec<UnassignedTarget> {
    let mut all: Vec<UnassignedTarget> = kept_out.to_vec();
    all.extend(assignment.unassigned.iter().map(|u| UnassignedTarget {
        target: u.id,
        reason: LeftOutReason::Assignment(u.reason),
    }));
    all.sort_by_key(|u| u.target);
    all
}

/// The document `--format json` prints.
pub fn assign_document<'a>(
    assignment: &'a Assignment,
    kept_out: &[UnassignedTarget],
) -> AssignDoc<'a> {
    let reasons = left_out(assignment, kept_out);
    AssignDoc {
        vehicles: &assignment.vehicles,
        score: assignment.score,
        unassigned: reasons.iter().map(|u| u.target).collect(),
        unassigned_reasons: reasons.iter().map(ReasonDoc::of).collect(),
        solves: assignment
            .solves
            .iter()
            .map(|s| SolveDoc {
                seconds: s.seconds,
                status: s.status.as_str(),
                petals: s.petals,
                rounds: s.rounds,
            })
            .collect(),
    }
}

/// The assignment for people.
pub fn assign_text(assignment: &Assignment, kept_out: &[UnassignedTarget]) -> String {
    let mut text = String::new();
    for vehicle in &assignment.vehicles {
        let visits: Vec<String> = vehicle
            .targets
            .iter()
            .zip(&vehicle.arrivals)
            .map(|(target, t)| format!("{target} at {t:.1}s"))
            .collect();
        let _ = writeln!(text, "vehicle {}: [{}]", vehicle.id, visits.join(", "));
    }
    let _ = writeln!(text, "score {:.3}", assignment.score);
    for unassigned in left_out(assignment, kept_out) {
        let _ = writeln!(
            text,
            "target {} unassigned: {}",
            unassigned.target, unassigned.reason
        );
    }
    let statuses: Vec<&str> = assignment
        .solves
        .iter()
        .map(|s| s.status.as_str())
        .collect();
    let solves = crate::output::count(assignment.solves.len(), "solve");
    if statuses.is_empty() {
        let _ = writeln!(text, "{solves}");
    } else {
        let _ = writeln!(
            text,
            "{solves} in {:.3} s: {}",
            assignment.solve_seconds(),
            statuses.join(", ")
        );
    }
    let of_status = |status: SolveStatus| {
        assignment
            .solves
            .iter()
            .filter(|s| s.status == status)
            .count()
    };
    let (stopped, fell_back) = (
        of_status(SolveStatus::TimeLimit),
        of_status(SolveStatus::Fallback),
    );
    // "the solve", "all 3 solves", "1 of the 5 solves".
    let which = |count: usize| match (count, statuses.len()) {
        (1, 1) => "the solve".to_owned(),
        (count, all) if count == all => format!("all {all} solves"),
        (count, all) => format!("{count} of the {all} solves"),
    };
    if fell_back > 0 {
        let _ = writeln!(
            text,
            "note: {} fell back (the time limit ran out before any MILP choice, or HiGHS \
             failed): {}, but the previous plan's or greedy's; --time-limit gives each solve \
             more time",
            which(fell_back),
            if fell_back == statuses.len() {
                "the plan is not the MILP's"
            } else {
                "those horizons are not the MILP's choice"
            }
        );
    }
    if stopped > 0 {
        let _ = writeln!(
            text,
            "note: {} stopped at the time limit, with the best choice found, not proven optimal",
            which(stopped)
        );
    }
    text
}

/// Runs `uavplan assign`.
pub fn run(args: &AssignArgs) -> Result<ExitCode> {
    let rhta = args.rhta.options()?;
    let scenario = crate::load(&args.scenario)?;
    let context = || args.scenario.display().to_string();
    let options = MissionOptions {
        rhta,
        ..MissionOptions::default()
    };
    let (problem, kept_out) =
        start_assignment_problem(&scenario, &options).with_context(context)?;
    let assigner = if args.exact {
        Assigner::Exact
    } else {
        args.assigner.into()
    };
    let assignment = assigner.assign(&problem, &rhta).with_context(context)?;
    match args.format {
        Format::Json => crate::print_json(&assign_document(&assignment, &kept_out))?,
        Format::Text => crate::print_text(&assign_text(&assignment, &kept_out))?,
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use serde_json::json;
    use uavplan_mission::{MissionOptions, Scenario, run_mission};
    use uavplan_rhta::UnassignedReason;

    use super::*;

    fn reasons(unassigned: &[UnassignedTarget]) -> serde_json::Value {
        serde_json::to_value(unassigned.iter().map(ReasonDoc::of).collect::<Vec<_>>()).unwrap()
    }

    #[test]
    fn a_solve_that_fell_back_or_stopped_at_the_limit_is_said_in_words() {
        let record = |status| uavplan_rhta::SolveRecord {
            seconds: 1.0,
            status,
            petals: 10,
            rounds: 1,
            gap: None,
        };
        let text = |statuses: &[SolveStatus]| {
            let assignment = Assignment {
                vehicles: Vec::new(),
                score: 0.0,
                discount: 0.995,
                unassigned: Vec::new(),
                solves: statuses.iter().map(|&s| record(s)).collect(),
            };
            let text = assign_text(&assignment, &[]);
            text.lines()
                .filter(|line| line.starts_with("note: "))
                .map(|line| line.split(" (").next().unwrap().split(',').next().unwrap())
                .map(str::to_owned)
                .collect::<Vec<_>>()
        };
        assert_eq!(text(&[SolveStatus::Optimal]), Vec::<String>::new());
        assert_eq!(
            text(&[SolveStatus::Fallback]),
            ["note: the solve fell back"]
        );
        assert_eq!(
            text(&[
                SolveStatus::TimeLimit,
                SolveStatus::Fallback,
                SolveStatus::TimeLimit
            ]),
            [
                "note: 1 of the 3 solves fell back",
                "note: 2 of the 3 solves stopped at the time limit",
            ]
        );
        assert_eq!(
            text(&[SolveStatus::TimeLimit, SolveStatus::TimeLimit]),
            ["note: all 2 solves stopped at the time limit"]
        );
    }

    #[test]
    fn a_run_gives_each_reason_as_a_code_with_its_words() {
        // Target 2 is walled in (unreachable at the start's replan); the only vehicle is
        // lost before it reaches target 1.
        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/walled-in.ron"),
        )
        .unwrap()
        .replacen(
            "  obstacles: [",
            "  events: [(time: 1.0, event: VehicleLost(1))],\n  obstacles: [",
            1,
        );
        let scenario = Scenario::from_ron_str(&text, "walled-in.ron").unwrap();
        let report = run_mission(&scenario, &MissionOptions::default()).unwrap();
        let doc = serde_json::to_value(crate::run::run_document(&report)).unwrap();
        assert_eq!(
            doc["unassigned_reasons"],
            json!([
                {"target": 1, "reason": "all_vehicles_lost",
                 "explanation": "every vehicle was lost"},
                {"target": 2, "reason": "unreachable",
                 "explanation": "no allowed vehicle can reach it"},
            ])
        );
    }

    #[test]
    fn the_mission_loops_own_reasons_get_their_codes() {
        let left = |target, reason| UnassignedTarget { target, reason };
        assert_eq!(
            reasons(&[
                left(1, LeftOutReason::NotVisited),
                left(2, LeftOutReason::InFlight),
                left(
                    3,
                    LeftOutReason::WindowMissed {
                        vehicle: 4,
                        time: 12.5,
                        close: 12.0
                    }
                ),
                left(4, LeftOutReason::PredecessorNotFound(9)),
                left(
                    5,
                    LeftOutReason::Assignment(UnassignedReason::PredecessorUnservable(8))
                ),
            ]),
            json!([
                {"target": 1, "reason": "not_visited", "explanation": "no vehicle got to it"},
                {"target": 2, "reason": "in_flight", "explanation": "not visited yet"},
                {"target": 3, "reason": "window_missed",
                 "explanation": "vehicle 4 reached it at t=12.500, after its window closed at 12"},
                {"target": 4, "reason": "predecessor_not_found", "predecessor": 9,
                 "explanation": "it must follow target 9, which is not found yet"},
                {"target": 5, "reason": "predecessor_unservable", "predecessor": 8,
                 "explanation": "it must follow target 8, which cannot be visited"},
            ])
        );
    }
}
