//! The quick reproduction (`cargo xtask reproduce-figures --quick`) as a test, so that
//! `cargo test --workspace --all-targets` runs it with the features that step already
//! resolved: run on its own (`cargo run -p xtask-figures`), cargo resolves the build
//! dependencies' features differently and builds HiGHS a second time.
//!
//! The figures, their CSVs and `REPORT.md` go to `target/figures-quick/` for a person to
//! look at.

use std::path::Path;

use xtask_figures::{Context, figures, run};

#[test]
fn every_figure_reproduces_in_quick_mode() {
    let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("the target directory holds tmp/")
        .join("figures-quick");
    let ctx = Context {
        quick: true,
        out_dir: out_dir.clone(),
    };
    let registry = figures::all();
    let ids: Vec<&str> = registry.iter().map(|figure| figure.id()).collect();
    let summary = run::run_figures(&registry, &ctx).expect("REPORT.md is written");
    let failed: Vec<String> = summary
        .results
        .iter()
        .filter_map(|result| {
            let error = result.outcome.as_ref().err()?;
            Some(format!("{}: {error:#}", result.id))
        })
        .collect();
    assert!(failed.is_empty(), "figures failed:\n{}", failed.join("\n"));
    assert_eq!(summary.results.len(), ids.len());
    for id in ids {
        for extension in ["svg", "csv"] {
            let file = out_dir.join(format!("{id}.{extension}"));
            let size = std::fs::metadata(&file).map(|m| m.len()).unwrap_or(0);
            assert!(size > 0, "{} is missing or empty", file.display());
        }
        assert!(summary.report.contains(id), "REPORT.md does not name {id}");
    }
}
