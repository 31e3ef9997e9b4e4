//! Running the selected figures: each under a progress bar, each failure (error or panic)
//! recorded without stopping the others, each output written atomically, then `REPORT.md`.

use std::collections::BTreeSet;
use std::fs;
use std::io::IsTerminal as _;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::{Context as _, Result, bail};
use indicatif::{ProgressBar, ProgressStyle};

use uavplan_mission::write_atomically;

use crate::report::{self, FigureResult};
use crate::{Context, Figure, ReportRow};

/// The figures to run: all of `registry`, or the one whose id is `only`.
///
/// Fails on an unknown `only` (listing the known ids), and on a registry whose ids repeat or
/// are not file-name safe (ASCII letters, digits, `-`, `_` and `.`).
pub fn select(registry: Vec<Box<dyn Figure>>, only: Option<&str>) -> Result<Vec<Box<dyn Figure>>> {
    let mut seen = BTreeSet::new();
    for figure in &registry {
        let id = figure.id();
        let safe = !id.is_empty()
            && !id.starts_with('.')
            && id
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
        if !safe {
            bail!(
                "figure id `{id}` is not file-name safe: use ASCII letters, digits, `-`, `_`, `.`"
            );
        }
        if !seen.insert(id) {
            bail!("figure id `{id}` is registered twice");
        }
    }
    let Some(only) = only else {
        return Ok(registry);
    };
    let known: Vec<&str> = registry.iter().map(|figure| figure.id()).collect();
    let known_list = if known.is_empty() {
        "none are registered yet".to_owned()
    } else {
        format!("known ids: {}", known.join(", "))
    };
    let selected: Vec<Box<dyn Figure>> = registry
        .into_iter()
        .filter(|figure| figure.id() == only)
        .collect();
    if selected.is_empty() {
        bail!("unknown figure id `{only}`; {known_list}");
    }
    Ok(selected)
}

/// What a run produced.
#[derive(Debug)]
pub struct RunSummary {
    /// One result per figure, in the order they ran.
    pub results: Vec<FigureResult>,
    /// Where `REPORT.md` was written.
    pub report_path: PathBuf,
    /// Its text.
    pub report: String,
}

impl RunSummary {
    /// How many figures failed.
    pub fn failures(&self) -> usize {
        self.results
            .iter()
            .filter(|result| result.outcome.is_err())
            .count()
    }

    /// The process exit code: 0 when every figure succeeded, else 1.
    pub fn exit_code(&self) -> ExitCode {
        if self.failures() == 0 {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        }
    }
}

/// Runs `figures` in order into `ctx.out_dir` (created if needed): writes `<id>.svg` and
/// `<id>.csv` for each that succeeds, then `REPORT.md` for all. A figure that fails or panics
/// is reported as failed and the others still run; only an unwritable `REPORT.md` is an error.
/// Prints one line per finished figure to stderr, so that logs without a terminal show progress.
#[expect(
    clippy::print_stderr,
    reason = "the per-figure lines are the runner's progress report"
)]
pub fn run_figures(figures: &[Box<dyn Figure>], ctx: &Context) -> Result<RunSummary> {
    fs::create_dir_all(&ctx.out_dir)
        .with_context(|| format!("creating {}", ctx.out_dir.display()))?;
    let bar = progress_bar(figures.len());
    let mut results = Vec::with_capacity(figures.len());
    for figure in figures {
        let id = figure.id();
        bar.set_message(id);
        let started = Instant::now();
        let outcome = run_one(figure.as_ref(), ctx);
        let seconds = started.elapsed().as_secs_f64();
        bar.suspend(|| match &outcome {
            Ok(rows) => eprintln!("{id}: ok in {seconds:.1} s ({} report rows)", rows.len()),
            Err(error) => eprintln!("{id}: FAILED in {seconds:.1} s: {error}"),
        });
        bar.inc(1);
        results.push(FigureResult {
            id,
            title: figure.title(),
            outcome,
        });
    }
    bar.finish_and_clear();

    let report = report::render(&results, ctx.quick);
    let report_path = ctx.out_dir.join("REPORT.md");
    write_file(&report_path, &report)?;
    Ok(RunSummary {
        results,
        report_path,
        report,
    })
}

/// A bar on a terminal; hidden otherwise (CI logs get the per-figure lines only).
fn progress_bar(len: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len as u64);
    let style =
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    bar.enable_steady_tick(Duration::from_millis(200));
    bar
}

/// Runs one figure and writes its files; any error or panic becomes the failure message.
fn run_one(figure: &dyn Figure, ctx: &Context) -> Result<Vec<ReportRow>, String> {
    let output = match panic::catch_unwind(AssertUnwindSafe(|| figure.run(ctx))) {
        Ok(Ok(output)) => output,
        Ok(Err(error)) => return Err(format!("{error:#}")),
        Err(payload) => return Err(format!("panicked: {}", panic_message(payload.as_ref()))),
    };
    let id = figure.id();
    write_file(&ctx.out_dir.join(format!("{id}.svg")), &output.svg)
        .and_then(|()| write_file(&ctx.out_dir.join(format!("{id}.csv")), &output.csv))
        .map_err(|error| format!("{error:#}"))?;
    Ok(output.rows)
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(message) = payload.downcast_ref::<&str>() {
        (*message).to_owned()
    } else if let Some(message) = payload.downcast_ref::<String>() {
        message.clone()
    } else {
        "(no message)".to_owned()
    }
}

/// Writes `contents` to `path` through [`write_atomically`]: a reader sees the old file or the
/// whole new one.
fn write_file(path: &Path, contents: &str) -> Result<()> {
    write_atomically(path, contents.as_bytes())
        .with_context(|| format!("writing {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FigureOutput;

    /// A figure that answers what it is told to, for exercising the runner.
    struct Scripted {
        id: &'static str,
        behaviour: Behaviour,
    }

    enum Behaviour {
        Succeed,
        Fail,
        Panic,
    }

    impl Figure for Scripted {
        fn id(&self) -> &'static str {
            self.id
        }

        fn title(&self) -> &'static str {
            "Scripted figure"
        }

        fn run(&self, ctx: &Context) -> anyhow::Result<FigureOutput> {
            match self.behaviour {
                Behaviour::Succeed => Ok(FigureOutput {
                    svg: format!("<svg id=\"{}\"/>", self.id),
                    csv: crate::csv::to_string(&["quick"], [[ctx.quick.to_string()]]),
                    rows: vec![
                        ReportRow::new(format!("{} item", self.id), "1.0", "1.1", "rounding")
                            .differs_if(false),
                    ],
                }),
                Behaviour::Fail => Err(anyhow::anyhow!("solver gave up").context("solving")),
                Behaviour::Panic => panic!("index out of bounds"),
            }
        }
    }

    fn scripted(id: &'static str, behaviour: Behaviour) -> Box<dyn Figure> {
        Box::new(Scripted { id, behaviour })
    }

    struct ScratchDir(PathBuf);

    impl ScratchDir {
        fn new(name: &str) -> Self {
            let dir =
                std::env::temp_dir().join(format!("xtask-figures-{name}-{}", std::process::id()));
            let _ = fs::remove_dir_all(&dir);
            Self(dir)
        }
    }

    impl Drop for ScratchDir {
        fn drop(&mut self) {
            let _ = fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn a_failing_figure_is_reported_and_the_others_still_run() {
        let dir = ScratchDir::new("run");
        let figures = vec![
            scripted("b-first", Behaviour::Succeed),
            scripted("a-fails", Behaviour::Fail),
            scripted("c-panics", Behaviour::Panic),
            scripted("d-last", Behaviour::Succeed),
        ];
        let ctx = Context {
            quick: true,
            out_dir: dir.0.join("nested/out"),
        };
        let summary = run_figures(&figures, &ctx).unwrap();

        assert_eq!(summary.failures(), 2);
        assert_eq!(summary.exit_code(), ExitCode::FAILURE);
        let ids: Vec<&str> = summary.results.iter().map(|result| result.id).collect();
        assert_eq!(
            ids,
            ["b-first", "a-fails", "c-panics", "d-last"],
            "registry order"
        );

        let report = fs::read_to_string(ctx.out_dir.join("REPORT.md")).unwrap();
        assert_eq!(report, summary.report);
        let rows: Vec<&str> = report
            .lines()
            .filter(|line| line.starts_with("| "))
            .skip(2)
            .collect();
        assert_eq!(
            rows,
            [
                "| b-first | b-first item | 1.0 | 1.1 | agrees | rounding |",
                "| a-fails | Scripted figure |  | FAILED: solving: solver gave up | - |  |",
                "| c-panics | Scripted figure |  | FAILED: panicked: index out of bounds | - |  |",
                "| d-last | d-last item | 1.0 | 1.1 | agrees | rounding |",
            ]
        );
        assert!(report.contains("Mode: quick"));

        assert_eq!(
            fs::read_to_string(ctx.out_dir.join("d-last.svg")).unwrap(),
            "<svg id=\"d-last\"/>"
        );
        assert_eq!(
            fs::read_to_string(ctx.out_dir.join("b-first.csv")).unwrap(),
            "quick\ntrue\n"
        );
        assert!(!ctx.out_dir.join("a-fails.svg").exists());
        let leftovers: Vec<PathBuf> = fs::read_dir(&ctx.out_dir)
            .unwrap()
            .map(|entry| entry.unwrap().path())
            .filter(|path| path.extension().is_some_and(|ext| ext == "tmp"))
            .collect();
        assert_eq!(leftovers, Vec::<PathBuf>::new());
    }

    #[test]
    fn all_succeeding_exits_zero_and_an_empty_registry_too() {
        let dir = ScratchDir::new("ok");
        let ctx = Context {
            quick: false,
            out_dir: dir.0.clone(),
        };
        let summary = run_figures(&[scripted("only", Behaviour::Succeed)], &ctx).unwrap();
        assert_eq!(summary.exit_code(), ExitCode::SUCCESS);
        let summary = run_figures(&[], &ctx).unwrap();
        assert_eq!(summary.exit_code(), ExitCode::SUCCESS);
        assert!(summary.report.contains("No figures are registered yet."));
    }

    #[test]
    fn only_selects_one_figure_or_lists_the_known_ids() {
        let registry = || {
            vec![
                scripted("fig2-5b", Behaviour::Succeed),
                scripted("table3-2", Behaviour::Succeed),
            ]
        };
        let selected = select(registry(), Some("table3-2")).unwrap();
        assert_eq!(selected.len(), 1);
        assert_eq!(selected[0].id(), "table3-2");
        assert_eq!(select(registry(), None).unwrap().len(), 2);

        let error = select(registry(), Some("fig9-9"))
            .err()
            .unwrap()
            .to_string();
        assert_eq!(
            error,
            "unknown figure id `fig9-9`; known ids: fig2-5b, table3-2"
        );
        let error = select(Vec::new(), Some("fig2-5b"))
            .err()
            .unwrap()
            .to_string();
        assert_eq!(
            error,
            "unknown figure id `fig2-5b`; none are registered yet"
        );
    }

    #[test]
    fn a_registry_with_bad_or_repeated_ids_is_rejected() {
        let twice = vec![
            scripted("x", Behaviour::Succeed),
            scripted("x", Behaviour::Fail),
        ];
        assert!(
            select(twice, None)
                .err()
                .unwrap()
                .to_string()
                .contains("registered twice")
        );
        let unsafe_id = vec![scripted("../escape", Behaviour::Succeed)];
        assert!(
            select(unsafe_id, None)
                .err()
                .unwrap()
                .to_string()
                .contains("not file-name safe")
        );
    }
}
