//! Figs. 4-6 and 4-12: the initial probability maps of the static and the moving-target
//! scenarios, as heat maps with the (hidden) targets and the UAVs' start.

use std::fmt::Write as _;

use anyhow::Result;
use uavplan_mission::SearchScenario;
use uavplan_search_track::{Motion, PlannerKind, SearchSimulation, UncertaintyMap};

use super::fig4_runs::scenario;
use crate::{Context, Figure, FigureOutput, ReportRow, csv};

/// Fig. 4-6.
pub(crate) struct Fig4_6;

/// Fig. 4-12.
pub(crate) struct Fig4_12;

/// Pixels per cell.
const SCALE: f64 = 5.0;

/// Grey from white (P = 0.5 or less) to black (P = 1), as the thesis's maps.
fn shade(p: f64) -> String {
    let v = (255.0 * (1.0 - 2.0 * (p - 0.5).max(0.0))).round() as u8;
    let low = (255.0 - 120.0 * 2.0 * (0.5 - p).max(0.0)).round() as u8;
    if p < 0.5 {
        format!("#{low:02x}{low:02x}ff")
    } else {
        format!("#{v:02x}{v:02x}{v:02x}")
    }
}

/// The heat map of the scenario's map at the start, and its CSV (one row per cell).
fn initial_map(scenario: &SearchScenario, title: &str) -> Result<(String, String, f64)> {
    let simulation = SearchSimulation::new(
        &scenario.world(),
        &scenario.parameters,
        PlannerKind::Tree,
        0,
    )?;
    let map = simulation.map();
    let grid = map.grid();
    let (w, h) = (grid.width as f64 * SCALE, grid.height as f64 * SCALE);
    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{}" viewBox="0 0 {w} {}"><text x="4" y="18" font-family="sans-serif" font-size="15">{title}</text><g transform="translate(0,28)">"#,
        h + 28.0,
        h + 28.0
    );
    for (cell, &p) in map.values().iter().enumerate() {
        let (i, j) = (cell % grid.width, cell / grid.width);
        let _ = write!(
            svg,
            r#"<rect x="{}" y="{}" width="{SCALE}" height="{SCALE}" fill="{}"/>"#,
            i as f64 * SCALE,
            h - (j + 1) as f64 * SCALE,
            shade(p)
        );
    }
    for target in &scenario.targets {
        let (position, colour) = match &target.motion {
            Motion::Static(p) => (*p, "#d55e00"),
            Motion::Road(road) => {
                let points: Vec<String> = road
                    .waypoints
                    .iter()
                    .map(|p| format!("{:.1},{:.1}", p.0 * SCALE, h - p.1 * SCALE))
                    .collect();
                let _ = write!(
                    svg,
                    r##"<polyline points="{}" fill="none" stroke="#0072b2" stroke-width="2" stroke-dasharray="6 4"/>"##,
                    points.join(" ")
                );
                (road.waypoints[0], "#0072b2")
            }
        };
        let (x, y) = (position.0 * SCALE, h - position.1 * SCALE);
        let _ = write!(
            svg,
            r#"<rect x="{:.1}" y="{:.1}" width="10" height="10" fill="{colour}"/><text x="{:.1}" y="{:.1}" font-family="sans-serif" font-size="13">{}</text>"#,
            x - 5.0,
            y - 5.0,
            x + 7.0,
            y - 7.0,
            target.id
        );
    }
    for uav in &scenario.uavs {
        let _ = write!(
            svg,
            r##"<circle cx="{:.1}" cy="{:.1}" r="5" fill="#009e73"/>"##,
            uav.position.0 * SCALE,
            h - uav.position.1 * SCALE
        );
    }
    svg.push_str("</g></svg>\n");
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
        let rows = vec![ReportRow::new(
            "Fig. 4-6/4-7 mean uncertainty at the start",
            "99.5%",
            format!("{:.1}%", 100.0 * mean),
            "our own layout of four prior discs at P = 0.6",
        )];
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
        let rows = vec![ReportRow::new(
            "Fig. 4-12/4-13 mean uncertainty at the start",
            "about 100% (curve only)",
            format!("{:.1}%", 100.0 * mean),
            "",
        )];
        Ok(FigureOutput { svg, csv, rows })
    }
}
