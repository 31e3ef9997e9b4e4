//! `xtask-figures`: the binary behind `cargo xtask reproduce-figures`; runs the registered
//! figures and prints `REPORT.md`.

// A command-line tool: the report goes to stdout, progress to stderr.
#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Parser;
use xtask_figures::{Context, figures, run};

/// Reproduce the thesis's figures and tables as SVG, CSV and one REPORT.md.
#[derive(Debug, Parser)]
#[command(name = "xtask-figures", version, about)]
struct Args {
    /// Where to write `<id>.svg`, `<id>.csv` and REPORT.md (created if needed).
    #[arg(long, value_name = "DIR", default_value = "target/figures")]
    out: PathBuf,
    /// Smaller runs that finish in minutes, for CI; the numbers are indicative only.
    #[arg(long)]
    quick: bool,
    /// Run only the figure with this id.
    #[arg(long, value_name = "ID")]
    only: Option<String>,
    /// List the registered figures (id and title) and exit.
    #[arg(long)]
    list: bool,
}

fn main() -> ExitCode {
    match try_main(Args::parse()) {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

fn try_main(args: Args) -> Result<ExitCode> {
    let selected = run::select(figures::all(), args.only.as_deref())?;
    if args.list {
        for figure in &selected {
            println!("{}\t{}", figure.id(), figure.title());
        }
        return Ok(ExitCode::SUCCESS);
    }
    let ctx = Context {
        quick: args.quick,
        out_dir: args.out,
    };
    let summary = run::run_figures(&selected, &ctx)?;
    println!("{}", summary.report);
    eprintln!(
        "wrote {}: {} figure(s), {} failed",
        summary.report_path.display(),
        summary.results.len(),
        summary.failures()
    );
    Ok(summary.exit_code())
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    #[test]
    fn cli_definition_is_consistent() {
        super::Args::command().debug_assert();
    }
}
