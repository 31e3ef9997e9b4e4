//! The registry of reproduced figures and tables, in the order `REPORT.md` lists them (thesis
//! order).
//!
//! To add one: write `figures/<id>.rs` (for `fig2-5b`, `fig2_5b.rs`) holding a type that
//! implements [`Figure`], declare it here with `mod fig2_5b;`, and add it to [`all`]. Its `run`
//! should honour [`Context::quick`](crate::Context::quick) and take fixed seeds.

use crate::Figure;

mod fig2_5b;
mod fig4_2;
mod fig4_maps;
mod fig4_moving;
mod fig4_runs;
mod fig4_static;

/// Every reproduced figure, in report order.
pub fn all() -> Vec<Box<dyn Figure>> {
    vec![
        Box::new(fig2_5b::Fig2_5b),
        Box::new(fig4_2::Fig4_2),
        Box::new(fig4_2::Fig4_3),
        Box::new(fig4_maps::Fig4_6),
        Box::new(fig4_static::Fig4_7),
        Box::new(fig4_static::Fig4_8),
        Box::new(fig4_maps::Fig4_12),
        Box::new(fig4_moving::Fig4_13),
        Box::new(fig4_moving::Fig4_14),
        Box::new(fig4_moving::Fig4_15),
        Box::new(fig4_moving::Fig4_16),
        Box::new(fig4_moving::Fig4_17),
        Box::new(fig4_moving::Fig4_18),
    ]
}

#[cfg(test)]
mod tests {
    #[test]
    fn registered_ids_are_unique_and_file_name_safe() {
        crate::run::select(super::all(), None).unwrap();
    }
}
