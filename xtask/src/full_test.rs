//! `cargo xtask test`: what CI runs, step by step (prerequisites, every test, the doc tests
//! and tidy), stopping at the first step that fails. The quick figure reproduction is one of
//! the tests (`xtask/figures/tests/quick_reproduction.rs`): run as its own `cargo run`, it
//! would resolve the build dependencies' features differently and build HiGHS again.

use std::path::Path;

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
    for (index, step) in steps.iter().enumerate() {
        println!();
        println!("==> [{}/{count}] {}", index + 1, step.name);
        (step.action)().with_context(|| format!("step `{}` failed", step.name))?;
    }
    println!();
    println!("==> all {count} steps passed");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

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
