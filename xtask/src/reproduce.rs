//! `cargo xtask reproduce-figures`: installs the prerequisites, then runs the `xtask-figures`
//! binary in release mode and forwards its exit code.

use std::path::Path;
use std::process::ExitCode;

use anyhow::Result;

use crate::{command, prereqs};

/// Regenerates the figures into `out` (relative to the workspace root unless absolute).
pub(crate) fn run(root: &Path, quick: bool, only: Option<&str>, out: &Path) -> Result<ExitCode> {
    prereqs::run(prereqs::Need::Build)?;
    let mut figures = command::cargo();
    figures
        .current_dir(root)
        .args(["run", "--release", "-p", "xtask-figures", "--", "--out"])
        .arg(out);
    if quick {
        figures.arg("--quick");
    }
    if let Some(id) = only {
        figures.args(["--only", id]);
    }
    let exit = command::status(&mut figures)?;
    Ok(command::forwarded_exit_code(exit))
}
