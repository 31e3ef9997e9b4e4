//! The `uavplan` command line: glue between the planning crates and the terminal. It parses
//! arguments, loads scenarios, calls the libraries and formats their results; it holds no
//! planning logic.
//!
//! The JSON documents it prints are built by [`output`], so tests can snapshot exactly what a
//! user sees. Command output goes to stdout through `print_text`, so that a reader that stops
//! early (`| head`) ends the command quietly.

#![allow(clippy::print_stderr, reason = "a command line prints its errors")]

/// `eprintln!`, but a stderr that cannot be written (`2>/dev/full`) is let be: a message about
/// a failure must not fail itself (`eprintln!` panics, and the command exited 101, a panic's
/// code, instead of its own).
macro_rules! eprintln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

pub mod assign;
pub mod gui;
mod out_dir;
pub mod output;
pub mod robust;
pub mod rover;
pub mod run;
pub mod search;

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Context, Result, anyhow, bail};
use clap::error::ErrorKind;
use clap::{CommandFactory as _, Parser, Subcommand, ValueEnum};
use uavplan_costmap::{CostMap, VisibilityGraph};
use uavplan_geom::ShortNumber;
use uavplan_mission::{Scenario, SearchScenario};

pub(crate) use out_dir::{check_out_directory, remove_earlier_pictures, write_out_files};

/// Robust multi-UAV planning: scenarios, visibility graphs and cost maps.
#[derive(Debug, Parser)]
#[command(name = "uavplan", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Output format.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// For people.
    #[default]
    Text,
    /// For machines.
    Json,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate a scenario file: exit 0, or print every problem and exit 1.
    Check {
        /// The scenario (.ron or .json).
        scenario: PathBuf,
    },
    /// Build the visibility graph of a scenario's initial state.
    Visgraph {
        /// The scenario (.ron or .json).
        scenario: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value_t)]
        format: Format,
    },
    /// Compute the cost map among the vehicles and targets of a scenario's initial state.
    Costmap {
        /// The scenario (.ron or .json).
        scenario: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value_t)]
        format: Format,
    },
    /// Apply the scenario's events to the cost map, incrementally and from scratch, and time
    /// each; with --verify, exit 1 if they ever differ.
    Replay {
        /// The scenario (.ron or .json).
        scenario: PathBuf,
        /// Compare the incremental result with the rebuild after every step.
        #[arg(long)]
        verify: bool,
        /// Output format.
        #[arg(long, value_enum, default_value_t)]
        format: Format,
    },
    /// Run a search-and-track mission (thesis ch. 4) and print its curves; with --out, write
    /// heat maps of the probability map and an animation.
    Search(search::SearchArgs),
    /// Plan a robust shortest path with ARSP on a graph file (thesis sec. 3.5).
    RobustPath(robust::RobustPathArgs),
    /// Compare nominal Dijkstra, ARSP, Bertsimas-Sim and RDSP on a graph file, each evaluated
    /// by Monte Carlo (thesis sec. 3.6.3).
    RobustCompare(robust::RobustCompareArgs),
    /// Generate one of the thesis's random uncertain graphs (secs. 3.6.3, 3.7) as a graph file.
    GenGraph(robust::GenGraphArgs),
    /// Plan with ARSP on a rover scenario and drive the rover along the path, simulated or
    /// over a Pioneer link (thesis sec. 5.2, Fig. 5-5); with --out, draw the run.
    Rover(rover::RoverArgs),
    /// Assign the targets of a scenario's start to its vehicles with RHTA (or the exact
    /// baseline) and print each vehicle's targets, arrival times, the score and every solve.
    Assign(assign::AssignArgs),
    /// Serve the scenario GUI: design a scenario, fly it, inject events, watch the team
    /// replan, in a browser (thesis sec. 5.1.3).
    Gui(gui::GuiArgs),
    /// Fly a scenario through the mission loop: replan at every event (cost map, task
    /// assignment, paths) and print the timeline; with --out, draw it.
    Run(run::RunArgs),
}

/// Runs the command line on `args` (the first is the program name); errors go to stderr.
pub fn main_with_args(args: impl IntoIterator<Item = OsString>) -> ExitCode {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(error) => {
            // Help and version are not failures; clap knows which is which.
            let _ = error.print();
            return if error.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    if let Some(error) = misuse(&cli.command) {
        let _ = error.print();
        return ExitCode::from(2);
    }
    match run(&cli.command) {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

/// Logs the libraries' `tracing` events (the mission loop's replans and faults, ...) to
/// stderr, filtered by `RUST_LOG` (`info`, `uavplan_mission=debug`, ...). Without `RUST_LOG`,
/// or with it empty, nothing is logged and stderr holds only the errors.
pub fn install_logging() {
    use std::io::IsTerminal as _;
    if std::env::var_os("RUST_LOG").is_none_or(|value| value.is_empty()) {
        return;
    }
    let filter = match tracing_subscriber::EnvFilter::try_from_default_env() {
        Ok(filter) => filter,
        Err(error) => {
            eprintln!("warning: RUST_LOG: {error}; nothing is logged");
            return;
        }
    };
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .try_init();
}

/// What clap cannot check: an option that does not apply to another's value, or a choice of
/// options one of which must be given. A usage error like clap's own, with the subcommand's
/// usage.
fn misuse(command: &Command) -> Option<clap::Error> {
    let (name, kind, message) = match command {
        Command::GenGraph(args) => ("gen-graph", ErrorKind::ArgumentConflict, args.misuse()?),
        Command::RobustPath(args) => (
            "robust-path",
            ErrorKind::MissingRequiredArgument,
            args.misuse()?,
        ),
        Command::Search(args) => ("search", ErrorKind::ArgumentConflict, args.misuse()?),
        _ => return None,
    };
    let mut cli = Cli::command();
    cli.build();
    let subcommand = cli
        .find_subcommand_mut(name)
        .expect("misuse names a subcommand of Cli");
    Some(subcommand.error(kind, message))
}

/// The parsers of numeric option values (`#[arg(value_parser = ...)]`). A bad value is a
/// usage error (exit 2) that names the option and the value, in one wording for every option:
/// `error: invalid value '-1' for '--alpha <ALPHA>': must be a finite number >= 0`. The
/// libraries check their parameters again, for their other callers.
pub mod option_value {
    use std::fmt::Display;
    use std::num::{IntErrorKind, ParseIntError};
    use std::ops::RangeInclusive;
    use std::str::FromStr;
    use std::time::Duration;

    /// A finite number >= 0 (an alpha, a beta, a gamma, a clearance).
    pub fn non_negative_number(text: &str) -> Result<f64, String> {
        match text.parse::<f64>() {
            // `abs` makes -0 a plain 0, so that it is not echoed as `-0`.
            Ok(x) if x.is_finite() && x >= 0.0 => Ok(x.abs()),
            _ => Err("must be a finite number >= 0".to_owned()),
        }
    }

    /// A finite number > 0 (a turning radius).
    pub fn positive_number(text: &str) -> Result<f64, String> {
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
            _ => Err("must be a finite number > 0".to_owned()),
        }
    }

    /// A number in (0, 1] (RHTA's discount).
    pub fn fraction(text: &str) -> Result<f64, String> {
        match text.parse::<f64>() {
            Ok(x) if x > 0.0 && x <= 1.0 => Ok(x),
            _ => Err("must be a number > 0 and <= 1".to_owned()),
        }
    }

    /// A number of seconds > 0 that a [`Duration`] holds (a time limit, a timeout), of at
    /// least its one nanosecond (`1e-12` became a zero duration, which the link refused
    /// after the run began).
    pub fn seconds(text: &str) -> Result<f64, String> {
        match text.parse::<f64>() {
            Ok(x) if x > 0.0 && x < 1e-9 => {
                Err("must be a number of seconds of at least 1e-9 (a nanosecond)".to_owned())
            }
            Ok(x) if Duration::try_from_secs_f64(x).is_ok_and(|d| !d.is_zero()) => Ok(x),
            Ok(x) if x > 0.0 => Err(format!(
                "must be a number of seconds > 0 and below {:.1e}, the longest duration",
                Duration::MAX.as_secs_f64()
            )),
            _ => Err("must be a number of seconds > 0".to_owned()),
        }
    }

    /// The integer types of numeric options, for [`whole_number`].
    pub trait WholeNumber:
        FromStr<Err = ParseIntError> + PartialOrd + Display + Copy + Send + Sync + 'static
    {
        /// The largest value of the type.
        const MAX: Self;
    }

    impl WholeNumber for u64 {
        const MAX: u64 = u64::MAX;
    }

    impl WholeNumber for usize {
        const MAX: usize = usize::MAX;
    }

    /// A whole number in `range` (a horizon, a count of nodes, steps or samples): refused
    /// with `must be a whole number >= 1`, or `... from 1 to 100000000` when the range ends
    /// below the type's largest value or the value is above that.
    pub fn whole_number<T: WholeNumber>(
        range: RangeInclusive<T>,
    ) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static {
        let (min, max) = (*range.start(), *range.end());
        move |text: &str| match text.parse::<T>() {
            Ok(n) if min <= n && n <= max => Ok(n),
            parsed => {
                let overflow = matches!(&parsed, Err(e) if *e.kind() == IntErrorKind::PosOverflow);
                Err(if max < T::MAX || overflow {
                    format!("must be a whole number from {min} to {max}")
                } else {
                    format!("must be a whole number >= {min}")
                })
            }
        }
    }
}

/// The value of option `--{option}`, a number of seconds, as a duration: refused with the
/// option's name unless it is positive and finite and a [`Duration`] can hold it.
fn seconds_option(option: &str, seconds: f64) -> Result<Duration> {
    if !(seconds.is_finite() && seconds > 0.0) {
        bail!(
            "--{option} must be a positive number of seconds, not {}",
            ShortNumber(seconds)
        );
    }
    Duration::try_from_secs_f64(seconds)
        .map_err(|_| anyhow!("--{option} is {seconds:e} seconds, more than a duration holds"))
}

/// Loads a mission scenario. The error already names the file, line and column; when the
/// file is of another kind, a last line says which command takes it ([`noting_other_kind`]).
fn load(path: &Path) -> Result<Scenario> {
    noting_other_kind(Scenario::load(path), path, FileKind::Mission)
}

/// Loads a search scenario, with the note of [`load`].
fn load_search(path: &Path) -> Result<SearchScenario> {
    noting_other_kind(SearchScenario::load(path), path, FileKind::Search)
}

/// The kinds of file the commands read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FileKind {
    /// A mission scenario (`run`, `check`, `assign`, `rover`, ...).
    Mission,
    /// A search scenario (`search`).
    Search,
    /// A robust graph file (`robust-path`, `robust-compare`).
    Graph,
}

/// What a file is as a file of one kind.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Reading {
    /// A good file of the kind.
    Good,
    /// It parses as the kind, but breaks its rules.
    Faulty,
    /// Not of the kind.
    Neither,
}

impl FileKind {
    const ALL: [FileKind; 3] = [FileKind::Mission, FileKind::Search, FileKind::Graph];

    /// What `path` is as a file of this kind, read once: good, parsed but breaking its rules,
    /// or neither (a graph file is good or neither: its reader does not tell them apart).
    fn read_as(self, path: &Path) -> Reading {
        let faulty = |invalid: bool| {
            if invalid {
                Reading::Faulty
            } else {
                Reading::Neither
            }
        };
        match self {
            FileKind::Mission => match Scenario::load(path) {
                Ok(_) => Reading::Good,
                Err(e) => faulty(matches!(e, uavplan_mission::ScenarioError::Invalid { .. })),
            },
            FileKind::Search => match SearchScenario::load(path) {
                Ok(_) => Reading::Good,
                Err(e) => faulty(matches!(
                    e,
                    uavplan_mission::SearchScenarioError::Invalid { .. }
                )),
            },
            FileKind::Graph => match robust::read_graph(path) {
                Ok(_) => Reading::Good,
                Err(_) => Reading::Neither,
            },
        }
    }

    /// What `path`, a file that parses as this kind but breaks its rules, is, and the command
    /// that lists its problems.
    fn faulty_note(self, path: &Path) -> String {
        let shown = path.display();
        match self {
            FileKind::Mission => format!(
                "{shown} reads as a mission scenario with problems: `uavplan check {shown}` lists \
                 them"
            ),
            FileKind::Search => format!(
                "{shown} reads as a search scenario (thesis ch. 4) with problems: `uavplan search \
                 {shown}` lists them"
            ),
            FileKind::Graph => self.note(path),
        }
    }

    /// What `path`, a file of this kind, is, and the command that takes it.
    fn note(self, path: &Path) -> String {
        let path = path.display();
        match self {
            FileKind::Mission => {
                format!("{path} is a mission scenario: `uavplan run {path}` flies it")
            }
            FileKind::Search => format!(
                "{path} is a search scenario (thesis ch. 4): `uavplan search {path}` runs it"
            ),
            FileKind::Graph => format!(
                "{path} is a robust graph file (thesis ch. 3): `uavplan robust-path {path} \
                 --alpha A` plans on it"
            ),
        }
    }
}

/// A load of a `wanted` file's error, with a last line `note: ...` when the file is a good
/// file of another kind.
fn noting_other_kind<T, E>(
    loaded: std::result::Result<T, E>,
    path: &Path,
    wanted: FileKind,
) -> Result<T>
where
    E: std::fmt::Display + Into<anyhow::Error>,
{
    loaded.map_err(|error| {
        let readings: Vec<(FileKind, Reading)> = FileKind::ALL
            .into_iter()
            .filter(|&kind| kind != wanted)
            .map(|kind| (kind, kind.read_as(path)))
            .collect();
        let first = |wanted: Reading| readings.iter().find(|(_, r)| *r == wanted);
        if let Some((kind, _)) = first(Reading::Good) {
            anyhow!("{error}\nnote: {}", kind.note(path))
        } else if let Some((kind, _)) = first(Reading::Faulty) {
            anyhow!("{error}\nnote: {}", kind.faulty_note(path))
        } else {
            error.into()
        }
    })
}

fn graph_of(scenario: &Scenario, path: &Path) -> Result<VisibilityGraph> {
    let scene = scenario
        .initial_scene()
        .map_err(|(id, e)| anyhow::anyhow!("obstacle {id}: {e}"))
        .with_context(|| path.display().to_string())?;
    VisibilityGraph::build(&scene).with_context(|| path.display().to_string())
}

/// Writes a command's output to stdout: the one way the commands print. A reader that stops
/// early (`| head`) is not an error of ours: the command ends as if it had read everything.
pub(crate) fn print_text(text: &str) -> Result<()> {
    use std::io::Write as _;
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        written => written.context("cannot write to stdout"),
    }
}

/// Writes `value` as pretty JSON and a newline, through [`print_text`].
pub(crate) fn print_json(value: &impl serde::Serialize) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value)?;
    text.push('\n');
    print_text(&text)
}

/// What a scenario holds, as `uavplan check` names it: `3 vehicles, 1 target, 0 obstacles,
/// 2 SAM sites, 2 events` (SAM sites and uncertainty regions only when it has some).
fn contents(scenario: &Scenario) -> String {
    use output::count;
    let mut parts = vec![
        count(scenario.vehicles.len(), "vehicle"),
        count(scenario.targets.len(), "target"),
        count(scenario.obstacles.len(), "obstacle"),
    ];
    if !scenario.sam_sites.is_empty() {
        parts.push(count(scenario.sam_sites.len(), "SAM site"));
    }
    if !scenario.uncertainty_regions.is_empty() {
        parts.push(count(
            scenario.uncertainty_regions.len(),
            "uncertainty region",
        ));
    }
    parts.push(count(scenario.events.len(), "event"));
    parts.join(", ")
}

/// Runs one command.
pub fn run(command: &Command) -> Result<ExitCode> {
    match command {
        Command::Check { scenario: path } => {
            let scenario = load(path)?;
            print_text(&format!(
                "{}: ok ({})\n",
                path.display(),
                contents(&scenario)
            ))?;
        }
        Command::Visgraph {
            scenario: path,
            format,
        } => {
            let scenario = load(path)?;
            let graph = graph_of(&scenario, path)?;
            match format {
                Format::Json => print_json(&output::visgraph_document(&graph))?,
                Format::Text => print_text(&output::visgraph_text(&graph))?,
            }
        }
        Command::Costmap {
            scenario: path,
            format,
        } => {
            let scenario = load(path)?;
            let graph = graph_of(&scenario, path)?;
            let costs = CostMap::compute(&graph);
            match format {
                Format::Json => print_json(&output::costmap_document(&costs, &graph))?,
                Format::Text => print_text(&output::costmap_text(&costs, &graph))?,
            }
        }
        Command::Replay {
            scenario: path,
            verify,
            format,
        } => {
            let scenario = load(path)?;
            let report = uavplan_mission::replay(&scenario, *verify)
                .with_context(|| path.display().to_string())?;
            match format {
                Format::Json => print_json(&report)?,
                Format::Text => print_text(&output::replay_text(&report))?,
            }
            if !report.all_equal() {
                eprintln!(
                    "error: {}: the incremental cost map differs from the rebuild",
                    path.display()
                );
                return Ok(ExitCode::FAILURE);
            }
        }
        Command::Search(args) => return search::run(args),
        Command::RobustPath(args) => match (robust::robust_path(args)?, args.format) {
            (route, Format::Json) => print_json(&route)?,
            (route, Format::Text) => print_text(&format!("{}\n", route.text()))?,
        },
        Command::RobustCompare(args) => {
            let doc = robust::robust_compare(args)?;
            match args.format {
                Format::Json => print_json(&doc)?,
                Format::Text => print_text(&doc.text())?,
            }
        }
        Command::GenGraph(args) => print_text(&format!("{}\n", robust::gen_graph(args)?))?,
        Command::Rover(args) => return rover::run(args),
        Command::Assign(args) => return assign::run(args),
        Command::Gui(args) => return gui::run(args),
        Command::Run(args) => return run::run(args),
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::option_value::*;

    /// Each parser on each text: the value, or the requirement it states.
    fn check<T: PartialEq + std::fmt::Debug>(
        parser: impl Fn(&str) -> Result<T, String>,
        cases: &[(&str, Result<T, &str>)],
    ) {
        for (text, expected) in cases {
            let got = parser(text);
            assert_eq!(
                got.as_ref().map_err(String::as_str),
                expected.as_ref().map_err(|e| *e),
                "{text:?}"
            );
        }
    }

    #[test]
    fn numbers_are_refused_with_the_requirement() {
        let non_negative = "must be a finite number >= 0";
        check(
            non_negative_number,
            &[
                ("0", Ok(0.0)),
                ("2.5", Ok(2.5)),
                ("1e3", Ok(1000.0)),
                ("-1", Err(non_negative)),
                ("NaN", Err(non_negative)),
                ("inf", Err(non_negative)),
                ("x", Err(non_negative)),
                ("", Err(non_negative)),
            ],
        );
        // -0 is 0, not echoed as -0.
        assert!(non_negative_number("-0").unwrap().is_sign_positive());
        let positive = "must be a finite number > 0";
        check(
            positive_number,
            &[
                ("0.1", Ok(0.1)),
                ("0", Err(positive)),
                ("-0", Err(positive)),
                ("inf", Err(positive)),
            ],
        );
        let fraction_of_one = "must be a number > 0 and <= 1";
        check(
            fraction,
            &[
                ("1", Ok(1.0)),
                ("0.5", Ok(0.5)),
                ("0", Err(fraction_of_one)),
                ("1.0001", Err(fraction_of_one)),
                ("NaN", Err(fraction_of_one)),
            ],
        );
        let too_long = "must be a number of seconds > 0 and below 1.8e19, the longest duration";
        check(
            seconds,
            &[
                ("0.5", Ok(0.5)),
                ("1e18", Ok(1e18)),
                ("0", Err("must be a number of seconds > 0")),
                ("NaN", Err("must be a number of seconds > 0")),
                ("1e300", Err(too_long)),
                ("inf", Err(too_long)),
            ],
        );
    }

    #[test]
    fn whole_numbers_state_their_range() {
        check(
            whole_number(2..=usize::MAX),
            &[
                ("2", Ok(2)),
                ("250", Ok(250)),
                ("1", Err("must be a whole number >= 2")),
                ("-3", Err("must be a whole number >= 2")),
                ("2.5", Err("must be a whole number >= 2")),
                (
                    "99999999999999999999",
                    Err("must be a whole number from 2 to 18446744073709551615"),
                ),
            ],
        );
        check(
            whole_number(1..=100_u64),
            &[
                ("100", Ok(100)),
                ("101", Err("must be a whole number from 1 to 100")),
                ("0", Err("must be a whole number from 1 to 100")),
            ],
        );
    }
}
