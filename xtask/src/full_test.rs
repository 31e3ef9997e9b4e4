//! `cargo xtask test`: what CI runs, step by step (prerequisites, every test, the doc tests,
//! the docs built with warnings as errors, and tidy), stopping at the first step that fails.
//! The quick figure reproduction is one of the tests
//! (`xtask/figures/tests/quick_reproduction.rs`): run as its own `cargo run`, it would resolve
//! the build dependencies' features differently and build HiGHS again.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context as _, Result};

use crate::{command, prereqs, tidy};

/// One step of the run: its name (printed and named on failure) and what it does.
struct Step<'a> {
    name: &'static str,
    action: Box<dyn Fn() -> Result<()> + 'a>,
}

fn cargo_step<'a>(root: &'a Path, name: &'static str, args: &'static [&'static str]) -> Step<'a> {
    cargo_step_with_env(root, name, args, &[])
}

fn cargo_step_with_env<'a>(
    root: &'a Path,
    name: &'static str,
    args: &'static [&'static str],
    env: &'static [(&'static str, &'static str)],
) -> Step<'a> {
    Step {
        name,
        action: Box::new(move || {
            let mut cargo = command::cargo();
            cargo.current_dir(root).args(args).envs(env.iter().copied());
            command::run(&mut cargo)
        }),
    }
}

fn steps(root: &Path) -> Vec<Step<'_>> {
    vec![
        Step {
            name: "prereqs",
            action: Box::new(|| prereqs::run(prereqs::Need::Tests)),
        },
        cargo_step(
            root,
            "cargo test --workspace --all-targets",
            &["test", "--workspace", "--all-targets"],
        ),
        cargo_step(
            root,
            "cargo test --workspace --doc",
            &["test", "--workspace", "--doc"],
        ),
        // A broken intra-doc link or a malformed doc comment fails here, not in a reader's
        // browser. The examples are among the targets so that the dev-dependencies count in
        // feature resolution as in the steps above: otherwise `syn` is built with fewer
        // features, and so bindgen and HiGHS's build script again (8 minutes). `--bin xtask`:
        // the one binary without a library of its name (`--bins` would write the other
        // binaries' pages over their libraries').
        cargo_step_with_env(
            root,
            "cargo doc --workspace --no-deps",
            &[
                "doc",
                "--workspace",
                "--no-deps",
                "--lib",
                "--examples",
                "--bin",
                "xtask",
            ],
            &[("RUSTDOCFLAGS", "-D warnings")],
        ),
        Step {
            name: "tidy",
            action: Box::new(move || tidy::run(root)),
        },
    ]
}

/// Runs every step in order and fails, naming the step, at the first that fails.
pub(crate) fn run(root: &Path) -> Result<()> {
    let steps = steps(root);
    let count = steps.len();
    let start = Instant::now();
    for (index, step) in steps.iter().enumerate() {
        println!();
        println!("==> [{}/{count}] {}", index + 1, step.name);
        let step_start = Instant::now();
        (step.action)().with_context(|| format!("step `{}` failed", step.name))?;
        println!(
            "==> [{}/{count}] {} passed in {}",
            index + 1,
            step.name,
            minutes_and_seconds(step_start.elapsed().as_secs())
        );
    }
    println!();
    println!(
        "==> all {count} steps passed in {}",
        minutes_and_seconds(start.elapsed().as_secs())
    );
    Ok(())
}

/// `754` as `12 min 34 s`: how long a step took, read at a glance.
fn minutes_and_seconds(seconds: u64) -> String {
    match seconds / 60 {
        0 => format!("{seconds} s"),
        minutes => format!("{minutes} min {} s", seconds % 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_in_minutes_and_seconds() {
        assert_eq!(minutes_and_seconds(0), "0 s");
        assert_eq!(minutes_and_seconds(59), "59 s");
        assert_eq!(minutes_and_seconds(60), "1 min 0 s");
        assert_eq!(minutes_and_seconds(754), "12 min 34 s");
    }

    #[test]
    fn steps_are_in_ci_order() {
        let root = Path::new("/nowhere");
        let names: Vec<&str> = steps(root).iter().map(|step| step.name).collect();
        assert_eq!(
            names,
            [
                "prereqs",
                "cargo test --workspace --all-targets",
                "cargo test --workspace --doc",
                "cargo doc --workspace --no-deps",
                "tidy",
            ]
        );
    }
}
