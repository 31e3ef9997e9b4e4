//! The reproduction framework behind `cargo xtask reproduce-figures`: each thesis figure or table
//! is a [`Figure`] that computes its data and returns an SVG, a CSV and the report rows that put
//! our numbers beside the thesis's; [`run::run_figures`] writes them all and `REPORT.md`.
//!
//! Figures live in [`figures`], one file each, listed in [`figures::all`]. [`chart`] draws
//! their SVGs and [`csv`] writes their data.

pub mod chart;
pub mod csv;
mod figure;
pub mod figures;
pub mod report;
pub mod run;

pub use figure::{Context, Figure, FigureOutput, ReportRow, Verdict, build_profile};
