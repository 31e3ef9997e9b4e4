//! The registry of reproduced figures and tables, in the order `REPORT.md` lists them (thesis
//! order).
//!
//! To add one: write `figures/<id>.rs` (for `fig2-5b`, `fig2_5b.rs`) holding a type that
//! implements [`Figure`], declare it here with `mod fig2_5b;`, and add it to [`all`]. Its `run`
//! should honour [`Context::quick`](crate::Context::quick) and take fixed seeds.

use crate::Figure;

mod fig2_5b;
mod fig2_mission;
mod fig3_1;
mod fig3_10;
mod fig3_2;
mod fig3_4;
mod fig3_6;
mod fig3_9;
mod fig3_cost;
mod fig4_2;
mod fig4_maps;
mod fig4_moving;
mod fig4_runs;
mod fig4_static;
mod fig5_5;
mod per_mode;
mod rhta;
mod rhta_mission;
mod statistics;
mod table3_2;
mod table3_3;

/// The label a figure's title opens with, before its colon: "Fig. 4-13" of "Fig. 4-13: mean
/// uncertainty ...", for report rows that name the figure.
fn figure_label(title: &str) -> &str {
    title.split(':').next().unwrap_or(title)
}

/// Every reproduced figure, in report order.
pub fn all() -> Vec<Box<dyn Figure>> {
    vec![
        Box::new(fig2_mission::Fig2_2),
        Box::new(fig2_mission::Fig2_4),
        Box::new(fig2_mission::Fig2_5a),
        Box::new(fig2_5b::Fig2_5b),
        Box::new(fig3_1::Fig3_1),
        Box::new(fig3_2::Fig3_2),
        Box::new(fig3_4::Fig3_4),
        Box::new(fig3_6::Fig3_6),
        Box::new(table3_2::Table3_1),
        Box::new(table3_2::Table3_2),
        Box::new(fig3_cost::CostFigure::FIG_3_7),
        Box::new(fig3_cost::CostFigure::FIG_3_8),
        Box::new(fig3_9::Fig3_9),
        Box::new(fig3_10::Fig3_10),
        Box::new(table3_3::Table3_3),
        Box::new(table3_3::Fig3_12),
        Box::new(table3_3::Fig3_13),
        Box::new(fig3_cost::CostFigure::FIG_3_14),
        Box::new(fig3_cost::CostFigure::FIG_3_15),
        Box::new(fig3_cost::CostFigure::FIG_3_16),
        Box::new(fig3_cost::CostFigure::FIG_3_17),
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
        Box::new(fig5_5::Fig5_5),
        Box::new(rhta::RhtaHorizon),
        Box::new(rhta::RhtaScale),
        Box::new(rhta_mission::RhtaMission),
    ]
}

#[cfg(test)]
mod tests {
    #[test]
    fn registered_ids_are_unique_and_file_name_safe() {
        crate::run::select(super::all(), None).unwrap();
    }
}
