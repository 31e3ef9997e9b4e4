//! The `uavplan` command line: glue between the planning crates and the terminal. It parses
//! arguments, loads scenarios, calls the libraries and formats their results; it holds no
//! planning logic.
//!
//! The JSON documents it prints are built by [`output`], so tests can snapshot exactly what a
//! user sees.

#![allow(
    clippy::print_stdout,
    clippy::print_stderr,
    reason = "a command line prints its results and its errors"
)]

pub mod assign;
pub mod gui;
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
use clap::{Parser, Subcommand, ValueEnum};
use uavplan_costmap::{CostMap, VisibilityGraph};
use uavplan_geom::ShortNumber;
use uavplan_mission::{Scenario, SearchScenario};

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
    match run(&cli.command) {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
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
/// file is a search scenario instead, a last line says which command takes it.
fn load(path: &Path) -> Result<Scenario> {
    noting_other_kind(Scenario::load(path), || {
        SearchScenario::load(path).is_ok().then(|| {
            format!(
                "{0} is a search scenario (thesis ch. 4): `uavplan search {0}` runs it",
                path.display()
            )
        })
    })
}

/// Loads a search scenario, with the note of [`load`] the other way round.
fn load_search(path: &Path) -> Result<SearchScenario> {
    noting_other_kind(SearchScenario::load(path), || {
        Scenario::load(path).is_ok().then(|| {
            format!(
                "{0} is a mission scenario: `uavplan run {0}` flies it",
                path.display()
            )
        })
    })
}

/// A load's error with a last line `note: ...` when `other_kind` finds the file to be the
/// other kind of scenario.
fn noting_other_kind<T, E>(
    loaded: std::result::Result<T, E>,
    other_kind: impl FnOnce() -> Option<String>,
) -> Result<T>
where
    E: std::fmt::Display + Into<anyhow::Error>,
{
    loaded.map_err(|error| match other_kind() {
        Some(note) => anyhow!("{error}\nnote: {note}"),
        None => error.into(),
    })
}

fn graph_of(scenario: &Scenario, path: &Path) -> Result<VisibilityGraph> {
    let scene = scenario
        .initial_scene()
        .map_err(|(id, e)| anyhow::anyhow!("obstacle {id}: {e}"))
        .with_context(|| path.display().to_string())?;
    VisibilityGraph::build(&scene).with_context(|| path.display().to_string())
}

fn print_json(value: &impl serde::Serialize) -> Result<()> {
    use std::io::Write as _;
    let text = serde_json::to_string_pretty(value)?;
    match writeln!(std::io::stdout().lock(), "{text}") {
        // A reader that stops early (`| head`) is not an error of ours.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => Ok(other?),
    }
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
            println!("{}: ok ({})", path.display(), contents(&scenario));
        }
        Command::Visgraph {
            scenario: path,
            format,
        } => {
            let scenario = load(path)?;
            let graph = graph_of(&scenario, path)?;
            match format {
                Format::Json => print_json(&output::visgraph_document(&graph))?,
                Format::Text => print!("{}", output::visgraph_text(&graph)),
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
                Format::Text => print!("{}", output::costmap_text(&costs, &graph)),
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
                Format::Text => print!("{}", output::replay_text(&report)),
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
        Command::RobustPath(args) => match robust::robust_path(args)? {
            Some(route) => match args.format {
                Format::Json => print_json(&route)?,
                Format::Text => println!("{}", route.text()),
            },
            None => {
                eprintln!(
                    "error: {}: the goal cannot be reached from the origin",
                    args.graph.display()
                );
                return Ok(ExitCode::FAILURE);
            }
        },
        Command::RobustCompare(args) => {
            let doc = robust::robust_compare(args)?;
            match args.format {
                Format::Json => print_json(&doc)?,
                Format::Text => print!("{}", doc.text()),
            }
        }
        Command::GenGraph(args) => println!("{}", robust::gen_graph(args)?),
        Command::Rover(args) => return rover::run(args),
        Command::Assign(args) => return assign::run(args),
        Command::Gui(args) => return gui::run(args),
        Command::Run(args) => return run::run(args),
    }
    Ok(ExitCode::SUCCESS)
}
