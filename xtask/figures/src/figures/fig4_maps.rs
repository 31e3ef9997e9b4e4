//! Figs. 4-6 and 4-12: the initial probability maps of the static and the moving-target
//! scenarios, as heat maps with the (hidden) targets and the UAVs' start, axes in cells, a
//! colour key of P and a legend of the marks.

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

/// Margins around the map, in pixels: the title above, the axes left and below, the colour
/// key and the legend right.
const TOP: f64 = 44.0;
const LEFT: f64 = 56.0;
const BOTTOM: f64 = 48.0;
const RIGHT: f64 = 250.0;

/// The cells between two axis ticks.
const TICK_CELLS: usize = 20;

const STATIC_COLOUR: &str = "#d55e00";
const MOVING_COLOUR: &str = "#0072b2";
const UAV_COLOUR: &str = "#009e73";

/// Grey from white (P = 0.5) to black (P = 1), as the thesis's maps; below 0.5, white to
/// light blue (P = 0).
fn shade(p: f64) -> String {
    let v = (255.0 * (1.0 - 2.0 * (p - 0.5).max(0.0))).round() as u8;
    let low = (255.0 - 120.0 * 2.0 * (0.5 - p).max(0.0)).round() as u8;
    if p < 0.5 {
        format!("#{low:02x}{low:02x}ff")
    } else {
        format!("#{v:02x}{v:02x}{v:02x}")
    }
}

/// A `<text>` element in the maps' font.
fn text(x: f64, y: f64, size: u32, anchor: &str, content: &str) -> String {
    format!(
        r#"<text x="{x:.1}" y="{y:.1}" font-family="sans-serif" font-size="{size}" text-anchor="{anchor}">{content}</text>"#
    )
}

/// The axes in cells, left and below the map (whose top left corner is at the origin).
fn axes(svg: &mut String, width: usize, height: usize) {
    let (w, h) = (width as f64 * SCALE, height as f64 * SCALE);
    let _ = write!(
        svg,
        r##"<rect x="0" y="0" width="{w}" height="{h}" fill="none" stroke="#000000"/>"##
    );
    for i in (0..=width).step_by(TICK_CELLS) {
        let x = i as f64 * SCALE;
        let _ = write!(
            svg,
            r##"<line x1="{x}" y1="{h}" x2="{x}" y2="{}" stroke="#000000"/>{}"##,
            h + 5.0,
            text(x, h + 19.0, 12, "middle", &i.to_string())
        );
    }
    for j in (0..=height).step_by(TICK_CELLS) {
        let y = h - j as f64 * SCALE;
        let _ = write!(
            svg,
            r##"<line x1="-5" y1="{y}" x2="0" y2="{y}" stroke="#000000"/>{}"##,
            text(-8.0, y + 4.0, 12, "end", &j.to_string())
        );
    }
    svg.push_str(&text(w / 2.0, h + 38.0, 13, "middle", "x (cells)"));
    let _ = write!(
        svg,
        r#"<text x="0" y="0" font-family="sans-serif" font-size="13" text-anchor="middle" transform="translate(-38,{:.1}) rotate(-90)">y (cells)</text>"#,
        h / 2.0
    );
}

/// The colour key (P from 0 at the bottom to 1 at the top) and the legend of the marks (the
/// moving targets' only when there are some), in a column whose top left corner is at the
/// origin.
fn key_and_legend(svg: &mut String, moving_targets: bool) {
    let (bar_width, bar_height, bands) = (18.0, 200.0, 50);
    svg.push_str(&text(0.0, -8.0, 13, "start", "P(target in cell) at step 0"));
    for band in 0..bands {
        // The band's middle P; band 0 is at the top (P = 1).
        let p = 1.0 - (band as f64 + 0.5) / bands as f64;
        let _ = write!(
            svg,
            r#"<rect x="0" y="{:.2}" width="{bar_width}" height="{:.2}" fill="{}"/>"#,
            band as f64 * bar_height / bands as f64,
            bar_height / bands as f64 + 0.3,
            shade(p)
        );
    }
    let _ = write!(
        svg,
        r##"<rect x="0" y="0" width="{bar_width}" height="{bar_height}" fill="none" stroke="#000000"/>"##
    );
    for tick in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let y = bar_height * (1.0 - tick);
        let _ = write!(
            svg,
            r##"<line x1="{bar_width}" y1="{y}" x2="{}" y2="{y}" stroke="#000000"/>{}"##,
            bar_width + 5.0,
            text(bar_width + 8.0, y + 4.0, 12, "start", &tick.to_string())
        );
    }
    let top = bar_height + 36.0;
    let item = |row: usize| top + 22.0 * row as f64;
    let _ = write!(
        svg,
        r#"<rect x="3" y="{:.1}" width="10" height="10" fill="{STATIC_COLOUR}"/>{}"#,
        item(0) - 5.0,
        text(24.0, item(0) + 4.0, 13, "start", "static target (id)")
    );
    let mut row = 1;
    if moving_targets {
        let _ = write!(
            svg,
            r#"<rect x="3" y="{:.1}" width="10" height="10" fill="{MOVING_COLOUR}"/>{}"#,
            item(1) - 5.0,
            text(24.0, item(1) + 4.0, 13, "start", "moving target at step 0")
        );
        let _ = write!(
            svg,
            r#"<line x1="0" y1="{0:.1}" x2="18" y2="{0:.1}" stroke="{MOVING_COLOUR}" stroke-width="2" stroke-dasharray="6 4"/>{1}"#,
            item(2),
            text(
                24.0,
                item(2) + 4.0,
                13,
                "start",
                "its road (back and forth)"
            )
        );
        row = 3;
    }
    let _ = write!(
        svg,
        r#"<circle cx="8" cy="{:.1}" r="5" fill="{UAV_COLOUR}"/>{}"#,
        item(row),
        text(24.0, item(row) + 4.0, 13, "start", "UAV at step 0")
    );
    svg.push_str(&text(
        0.0,
        item(row + 1) + 4.0,
        12,
        "start",
        "targets are hidden from the UAVs",
    ));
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
    let (width, height) = (LEFT + w + RIGHT, TOP + h + BOTTOM);
    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}"><rect width="100%" height="100%" fill="white"/>{}<g transform="translate({LEFT},{TOP})">"#,
        text(8.0, 24.0, 16, "start", title)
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
    axes(&mut svg, grid.width, grid.height);
    for target in &scenario.targets {
        let (position, colour) = match &target.motion {
            Motion::Static(p) => (*p, STATIC_COLOUR),
            Motion::Road(road) => {
                let points: Vec<String> = road
                    .waypoints
                    .iter()
                    .map(|p| format!("{:.1},{:.1}", p.0 * SCALE, h - p.1 * SCALE))
                    .collect();
                let _ = write!(
                    svg,
                    r#"<polyline points="{}" fill="none" stroke="{MOVING_COLOUR}" stroke-width="2" stroke-dasharray="6 4"/>"#,
                    points.join(" ")
                );
                (road.waypoints[0], MOVING_COLOUR)
            }
        };
        let (x, y) = (position.0 * SCALE, h - position.1 * SCALE);
        let _ = write!(
            svg,
            r#"<rect x="{:.1}" y="{:.1}" width="10" height="10" fill="{colour}"/>{}"#,
            x - 5.0,
            y - 5.0,
            text(x + 7.0, y - 7.0, 13, "start", &target.id.to_string())
        );
    }
    for uav in &scenario.uavs {
        let _ = write!(
            svg,
            r#"<circle cx="{:.1}" cy="{:.1}" r="5" fill="{UAV_COLOUR}"/>"#,
            uav.position.0 * SCALE,
            h - uav.position.1 * SCALE
        );
    }
    let _ = write!(
        svg,
        r#"</g><g transform="translate({},{})">"#,
        LEFT + w + 28.0,
        TOP + 20.0
    );
    let moving_targets = scenario
        .targets
        .iter()
        .any(|t| matches!(t.motion, Motion::Road(_)));
    key_and_legend(&mut svg, moving_targets);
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
