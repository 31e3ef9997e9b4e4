//! `cargo xtask`: the one entry point for developer tasks (prerequisites, tests, tidy checks,
//! benchmarks and the reproduction of the thesis's figures).
//!
//! xtask depends on no workspace crate, so it builds on a fresh machine that still lacks the
//! system tools (cmake, a C++ compiler, libclang) that the HiGHS bindings further up need, and
//! `cargo xtask prereqs` can install them first.

// A developer tool: printing to the terminal is its whole interface.
#![allow(clippy::print_stdout, clippy::print_stderr)]

mod bench;
mod command;
mod full_test;
mod prereqs;
mod reproduce;
mod tidy;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Developer tasks for the uavplan workspace.
#[derive(Debug, Parser)]
#[command(name = "cargo xtask", version, about)]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Debug, Subcommand)]
enum Task {
    /// Check for cmake, a C++ compiler, libclang, chromium and chromedriver; install the missing
    /// ones with apt-get when running as root, otherwise print the command to run and fail.
    Prereqs,
    /// What CI runs: prereqs, every test (the quick figure reproduction among them), the doc tests and tidy.
    Test,
    /// Check the crate layering, the `//!` header of every source file, and that no test is
    /// `#[ignore]`d.
    Tidy,
    /// Run criterion benchmarks and summarise their medians as a Markdown table; installs a
    /// missing build prerequisite (cmake, a C++ compiler, libclang) first, as `prereqs` does.
    ///
    /// `bench NAME` runs `cargo bench -p uavplan-NAME --bench NAME` and summarises the groups
    /// named `NAME-*` into target/bench-NAME.md; `bench` alone runs every benchmark of the
    /// workspace and summarises every group into target/bench.md.
    Bench {
        /// The benchmark to run, e.g. `costmap`.
        name: Option<String>,
        /// Arguments for criterion, after `--` (e.g. `-- --quick` or a filter).
        #[arg(last = true)]
        criterion_args: Vec<String>,
    },
    /// Regenerate the thesis's figures and tables (SVG, CSV and REPORT.md).
    ReproduceFigures {
        /// Smaller runs that finish in minutes; the numbers are indicative only.
        #[arg(long)]
        quick: bool,
        /// Reproduce only the figure with this id (e.g. `fig2-5b`).
        #[arg(long, value_name = "ID")]
        only: Option<String>,
        /// Where to write the figures, relative to the workspace root.
        #[arg(long, value_name = "DIR", default_value = "target/figures")]
        out: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let root = command::workspace_root();
    let result = match cli.task {
        Task::Prereqs => prereqs::run(prereqs::Need::Tests).map(|()| ExitCode::SUCCESS),
        Task::Test => full_test::run(&root).map(|()| ExitCode::SUCCESS),
        Task::Tidy => tidy::run(&root).map(|()| ExitCode::SUCCESS),
        Task::Bench {
            name,
            criterion_args,
        } => bench::run(&root, name.as_deref(), &criterion_args).map(|()| ExitCode::SUCCESS),
        Task::ReproduceFigures { quick, only, out } => {
            reproduce::run(&root, quick, only.as_deref(), &out)
        }
    };
    match result {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    #[test]
    fn cli_definition_is_consistent() {
        super::Cli::command().debug_assert();
    }
}
