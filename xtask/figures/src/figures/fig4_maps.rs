//! Figs. 4-6 and 4-12: the initial probability maps of the static and the moving-target
//! scenarios, as the heat maps of `uavplan search --out` at step 0: the (hidden, so not yet
//! found) targets, the moving targets' roads and the UAVs' start, axes in cells and a colour
//! bar of P.

use anyhow::Result;
use uavplan::search::{Snapshot, heatmap_svg, roads};
use uavplan_mission::SearchScenario;
use uavplan_search_track::{PlannerKind, SearchSimulation, UncertaintyMap};

use super::fig4_runs::scenario;
use crate::{Context, Figure, FigureOutput, ReportRow, csv};

/// Fig. 4-6.
pub(crate) struct Fig4_6;

/// Fig. 4-12.
pub(crate) struct Fig4_12;

/// The heat map of the scenario's map at the start (drawn as `uavplan search --out` draws
/// its heat maps), its CSV (one row per cell) and the mean uncertainty.
fn initial_map(scenario: &SearchScenario, title: &str) -> Result<(String, String, f64)> {
    let simulation = SearchSimulation::new(
        &scenario.world(),
        &scenario.parameters,
        PlannerKind::Tree,
        0,
    )?;
    let map = simulation.map();
    let snapshot = Snapshot {
        step: 0,
        map: map.clone(),
        uavs: simulation.uavs().to_vec(),
        targets: simulation.targets(),
    };
    let svg = heatmap_svg(&snapshot, &roads(scenario), title);
    let grid = map.grid();
    let csv = csv::to_string(
        &["x", "y", "p"],
        map.values().iter().enumerate().map(|(cell, &p)| {
            [
                (cell % grid.width).to_string(),
                (cell / grid.width).to_string(),
                format!("{p:.4}"),
            ]
        }),
    );
    let mean = UncertaintyMap::of(map, scenario.parameters.uncertainty).mean();
    Ok((svg, csv, mean))
}

impl Figure for Fig4_6 {
    fn id(&self) -> &'static str {
        "fig4-6"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-6: initial probability map of the static scenario (Fig. 4-5)"
    }

    fn run(&self, _ctx: &Context) -> Result<FigureOutput> {
        let (svg, csv, mean) = initial_map(&scenario("fig4-5")?, self.title())?;
        let rows =
            vec![ReportRow::new(
            "Fig. 4-6/4-7 mean uncertainty at the start",
            "99.5%",
            format!("{:.1}%", 100.0 * mean),
            "our own layout of four prior discs at P = 0.6 (only their area sets the level); \
             within 1 point agrees",
        )
        .differs_if((100.0 * mean - 99.5).abs() > 1.0)];
        Ok(FigureOutput { svg, csv, rows })
    }
}

impl Figure for Fig4_12 {
    fn id(&self) -> &'static str {
        "fig4-12"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-12: initial probability map of the moving-target scenario (Fig. 4-11)"
    }

    fn run(&self, _ctx: &Context) -> Result<FigureOutput> {
        let (svg, csv, mean) = initial_map(&scenario("fig4-11")?, self.title())?;
        let rows = vec![
            ReportRow::new(
                "Fig. 4-12/4-13 mean uncertainty at the start",
                "about 100% (curve only)",
                format!("{:.1}%", 100.0 * mean),
                "\"about\", read off a curve from 0 to 100%: within 2 points agrees",
            )
            .differs_if(100.0 * mean < 98.0),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}
