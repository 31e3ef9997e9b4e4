//! What a reproduced figure is: the [`Figure`] trait, the [`Context`] it runs in and the
//! [`FigureOutput`] it returns.

use std::path::PathBuf;

/// One figure or table of the thesis that we reproduce.
pub trait Figure {
    /// A short, file-name-safe id such as `fig2-5b` or `table3-2`: the output files are
    /// `<id>.svg` and `<id>.csv`, and `--only <id>` selects it.
    fn id(&self) -> &'static str;

    /// What the figure shows, e.g. "Fig. 2-5(b): planning time per replan".
    fn title(&self) -> &'static str;

    /// Computes the figure. Must be deterministic: every random thing takes a fixed seed.
    fn run(&self, ctx: &Context) -> anyhow::Result<FigureOutput>;
}

/// How the figures are run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Context {
    /// Smaller runs (fewer graphs, instances, realizations, seeds or steps; REPORT.md's header
    /// lists them) that finish in seconds, for CI; their numbers are indicative only.
    pub quick: bool,
    /// Where the outputs go; a figure that wants to write extra files may write them here, named
    /// `<id>-*`.
    pub out_dir: PathBuf,
}

/// The build these figures run in, for the report rows that give times: "release build"
/// under `cargo xtask reproduce-figures` (`cargo run --release`), or the test profile's
/// unoptimised workspace crates under `cargo test` (`tests/quick_reproduction.rs`).
pub fn build_profile() -> &'static str {
    if cfg!(debug_assertions) {
        "test build (workspace crates unoptimised)"
    } else {
        "release build"
    }
}

/// What a figure produced.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FigureOutput {
    /// The figure as an SVG document (see [`crate::chart`]).
    pub svg: String,
    /// The data behind it, as CSV with a header line (see [`crate::csv::to_string`]).
    pub csv: String,
    /// The numbers to compare with the thesis, in the order the report lists them.
    pub rows: Vec<ReportRow>,
}

/// One line of `REPORT.md`: a number of the thesis beside ours.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ReportRow {
    /// What is compared, e.g. "Fig. 2-5(b) cost-map time reduction".
    pub item: String,
    /// The thesis's value, e.g. "-90% (1.6 s -> 0.15 s)".
    pub thesis: String,
    /// Our value, in the same form.
    pub ours: String,
    /// One line on why they differ, or empty when they agree.
    pub why_differs: String,
    /// Whether ours bears the thesis's value out.
    pub verdict: Verdict,
}

/// What a [`ReportRow`] says of the thesis's value.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord)]
pub enum Verdict {
    /// Ours bears the thesis's value or claim out (within the spread the row gives).
    Agrees,
    /// Ours differs from the thesis's value, or supports its claim only weakly; the row says
    /// why.
    Differs,
    /// What the thesis shows is not in our results.
    NotReproduced,
    /// Nothing to compare: the thesis gives no value (or only a curve), or an absolute time
    /// of its own machine.
    NoComparison,
    /// The thesis gives a value or a claim, but the row's code does not compare ours with it:
    /// what a row says until its figure decides ([`ReportRow::differs_if`],
    /// [`ReportRow::with_verdict`]), so that no row agrees by default.
    #[default]
    NotJudged,
}

impl Verdict {
    /// The word the report writes.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Agrees => "agrees",
            Verdict::Differs => "differs",
            Verdict::NotReproduced => "NOT REPRODUCED",
            Verdict::NoComparison => "no comparison",
            Verdict::NotJudged => "not judged",
        }
    }
}

impl ReportRow {
    /// A row from its four cells. Its verdict is [`Verdict::NoComparison`] when the thesis
    /// cell gives no value ("-", "(not in the thesis ...)", "not reported ...", "plotted, not
    /// printed"), else [`Verdict::NotJudged`] until the figure compares ours with the
    /// thesis's ([`ReportRow::differs_if`], [`ReportRow::with_verdict`]).
    pub fn new(
        item: impl Into<String>,
        thesis: impl Into<String>,
        ours: impl Into<String>,
        why_differs: impl Into<String>,
    ) -> Self {
        let thesis: String = thesis.into();
        let no_value = thesis == "-"
            || [
                "- ",
                "(not in the thesis",
                "not reported",
                "plotted, not printed",
            ]
            .iter()
            .any(|start| thesis.starts_with(start));
        Self {
            item: item.into(),
            thesis,
            ours: ours.into(),
            why_differs: why_differs.into(),
            verdict: if no_value {
                Verdict::NoComparison
            } else {
                Verdict::NotJudged
            },
        }
    }

    /// The row with this verdict.
    pub fn with_verdict(mut self, verdict: Verdict) -> Self {
        self.verdict = verdict;
        self
    }

    /// The row judged by the comparison `differs` of ours with the thesis's: [`Verdict::Differs`]
    /// when it holds, else [`Verdict::Agrees`]. A row with nothing to compare stays so.
    pub fn differs_if(self, differs: bool) -> Self {
        if self.verdict == Verdict::NoComparison {
            self
        } else if differs {
            self.with_verdict(Verdict::Differs)
        } else {
            self.with_verdict(Verdict::Agrees)
        }
    }
}
