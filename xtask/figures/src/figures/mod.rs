//! The registry of reproduced figures and tables, in the order `REPORT.md` lists them (thesis
//! order).
//!
//! To add one: write `figures/<id>.rs` (for `fig2-5b`, `fig2_5b.rs`) holding a type that
//! implements [`Figure`], declare it here with `mod fig2_5b;`, and add it to [`all`]. Its `run`
//! should honour [`Context::quick`](crate::Context::quick) and take fixed seeds.

use crate::Figure;

mod fig2_5b;

/// Every reproduced figure, in report order.
pub fn all() -> Vec<Box<dyn Figure>> {
    vec![Box::new(fig2_5b::Fig2_5b)]
}

#[cfg(test)]
mod tests {
    #[test]
    fn registered_ids_are_unique_and_file_name_safe() {
        crate::run::select(super::all(), None).unwrap();
    }
}
