//! `cargo xtask test`: what CI runs, step by step (prerequisites, every test, the doc tests
//! and tidy), stopping at the first step that fails. The quick figure reproduction is one of
//! the tests (`xtask/figures/tests/quick_reproduction.rs`): run as its own `cargo run`, it
//! would resolve the build dependencies' features differently and build HiGHS again.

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
    Step {
        name,
        action: Box::new(move || {
            let mut cargo = command::cargo();
            cargo.current_dir(root).args(args);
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
                "tidy",
            ]
        );
    }
}
