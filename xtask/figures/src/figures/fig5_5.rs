//! Fig. 5-5: the rover experiment of thesis sec. 5.2. ARSP on `scenarios/fig5-5.ron` with
//! alpha = 0, 0.1 and 0.5 picks the short (high uncertainty), medium and long (low
//! uncertainty) routes; each path is driven by the simulated rover through the simulated robot
//! server over loopback TCP (the Pioneer protocol), as `uavplan rover --link sim` does.

use std::path::PathBuf;

use anyhow::{Context as _, Result, ensure};
use uavplan::rover::{scenario_svg, scenario_svg_size};
use uavplan_mission::{
    RoverLink, RoverRunOptions, RoverRunReport, Scenario, run_rover, sigma_opacity,
};

use crate::{Context, Figure, FigureOutput, ReportRow, Verdict, csv};

/// The figure.
pub(crate) struct Fig5_5;

/// The thesis's alphas and the route each picks (sec. 5.2).
const PANELS: [(f64, &str, &str); 3] = [
    (0.0, "b", "short"),
    (0.1, "c", "medium"),
    (0.5, "d", "long"),
];

/// Pixels per panel across.
const PANEL_WIDTH: f64 = 440.0;

fn scenario_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig5-5.ron")
}

/// The name of a run's route: the distinct routes ARSP picks over alpha, by length.
fn route_name(report: &RoverRunReport) -> String {
    let plan = &report.plan;
    match (plan.route_count, plan.route_index) {
        (3, 0) => "short".to_owned(),
        (3, 1) => "medium".to_owned(),
        (3, 2) => "long".to_owned(),
        (count, index) => format!("route {} of {count}", index + 1),
    }
}

/// Height of the key under the panels: a metre scale and the shading of each sigma.
const KEY_HEIGHT: f64 = 64.0;

/// The sigmas of the scenario's shaded areas (uncertainty regions and risk SAM sites), in
/// increasing order, each once.
fn sigmas(scenario: &Scenario) -> Vec<f64> {
    let mut sigmas: Vec<f64> = scenario
        .uncertain_areas()
        .into_iter()
        .map(|(_, sigma)| sigma)
        .collect();
    sigmas.sort_by(f64::total_cmp);
    sigmas.dedup();
    sigmas
}

/// The key under the panels, its top at `y`: a scale bar of whole metres as drawn in the
/// panels (`metre` pixels each), and a swatch of each sigma as `scenario_svg` shades it
/// ([`sigma_opacity`]).
fn key_svg(scenario: &Scenario, metre: f64, x: f64, y: f64) -> String {
    let mut svg = String::new();
    // The scale: the largest whole number of metres up to about a fifth of a panel.
    let metres = ((0.2 * PANEL_WIDTH / metre).floor()).max(1.0);
    let bar = metres * metre;
    let (bar_y, text_y) = (y + 22.0, y + 40.0);
    svg.push_str(&format!(
        r##"<g font-family="sans-serif" font-size="13"><path d="M{x:.1},{:.1} v6 h{bar:.1} v-6" fill="none" stroke="#000000" stroke-width="1.5"/><text x="{:.1}" y="{text_y:.1}" text-anchor="middle">{metres} m</text>"##,
        bar_y - 6.0,
        x + bar / 2.0
    ));
    let sigmas = sigmas(scenario);
    let most = sigmas.last().copied().unwrap_or(0.0);
    let mut at = x + bar + 40.0;
    svg.push_str(&format!(
        r##"<text x="{at:.1}" y="{:.1}">&#963; (sd of cost per metre), shading as in the panels:</text>"##,
        y + 14.0
    ));
    for sigma in &sigmas {
        let opacity = sigma_opacity(*sigma, most);
        svg.push_str(&format!(
            r##"<rect x="{at:.1}" y="{:.1}" width="28" height="16" fill="#d55e00" fill-opacity="{opacity:.2}" stroke="#d55e00"/><text x="{:.1}" y="{text_y:.1}">&#963; = {sigma}</text>"##,
            y + 26.0,
            at + 34.0
        ));
        at += 120.0;
    }
    svg.push_str(&format!(
        r##"<rect x="{at:.1}" y="{:.1}" width="28" height="16" fill="#606060" stroke="#303030"/><text x="{:.1}" y="{text_y:.1}">obstacle</text><circle cx="{:.1}" cy="{:.1}" r="6" fill="#009e73"/><text x="{:.1}" y="{text_y:.1}">start</text><rect x="{:.1}" y="{:.1}" width="12" height="12" fill="#cc0000"/><text x="{:.1}" y="{text_y:.1}">goal</text></g>"##,
        y + 26.0,
        at + 34.0,
        at + 110.0,
        y + 34.0,
        at + 120.0,
        at + 165.0,
        y + 28.0,
        at + 183.0
    ));
    svg
}

/// The four panels, two by two, and a key under them, as one SVG document.
fn panels_svg(scenario: &Scenario, runs: &[RoverRunReport]) -> String {
    let (w, h) = scenario_svg_size(scenario, PANEL_WIDTH, false);
    let gap = 16.0;
    let (width, height) = (2.0 * w + 3.0 * gap, 2.0 * h + 3.0 * gap + 28.0 + KEY_HEIGHT);
    let mut svg = format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}"><rect width="100%" height="100%" fill="#ffffff"/><text x="{gap}" y="22" font-family="sans-serif" font-size="16">Fig. 5-5: ARSP on the rover testbed (blue dashed: plan; black: driven over the simulated Pioneer link)</text>"##
    );
    let mut panels = vec![scenario_svg(
        scenario,
        None,
        "(a) The scenario",
        PANEL_WIDTH,
        false,
    )];
    for (run, (alpha, letter, _)) in runs.iter().zip(PANELS) {
        let title = format!(
            "({letter}) alpha = {alpha}: {} route, {:.2} m, variance {:.1} m^2",
            route_name(run),
            run.plan.length,
            run.plan.variance
        );
        panels.push(scenario_svg(
            scenario,
            Some(run),
            &title,
            PANEL_WIDTH,
            false,
        ));
    }
    for (index, panel) in panels.iter().enumerate() {
        let (column, row) = ((index % 2) as f64, (index / 2) as f64);
        let (x, y) = (gap + column * (w + gap), 28.0 + gap + row * (h + gap));
        // A nested <svg> element is placed by its x and y attributes.
        let body =
            panel
                .trim_end()
                .replacen("<svg ", &format!(r#"<svg x="{x:.0}" y="{y:.0}" "#), 1);
        svg.push_str(&body);
    }
    // The panels draw the world at PANEL_WIDTH pixels across its width.
    let metre = PANEL_WIDTH / (scenario.world.max.0 - scenario.world.min.0);
    svg.push_str(&key_svg(scenario, metre, gap, 28.0 + gap + 2.0 * (h + gap)));
    svg.push_str("</svg>\n");
    svg
}

impl Figure for Fig5_5 {
    fn id(&self) -> &'static str {
        "fig5-5"
    }

    fn title(&self) -> &'static str {
        "Fig. 5-5: the rover experiment, ARSP with alpha = 0, 0.1, 0.5"
    }

    fn run(&self, _ctx: &Context) -> Result<FigureOutput> {
        // The drive runs in real time at 20 times the robot's (two to three seconds a run),
        // so the quick run is the full run.
        let scenario = Scenario::load(&scenario_path())?;
        let mut runs = Vec::new();
        for (alpha, _, _) in PANELS {
            let options = RoverRunOptions::new(alpha, RoverLink::SimulatedServer);
            let run = run_rover(&scenario, &options)
                .with_context(|| format!("fig5-5: alpha = {alpha}"))?;
            runs.push(run);
        }
        ensure!(
            runs.iter()
                .all(|r| r.link.server.is_some_and(|s| s.closed_by_client)),
            "fig5-5: a simulated robot server was not closed by its client"
        );
        let svg = panels_svg(&scenario, &runs);
        let csv = csv::to_string(
            &[
                "alpha",
                "route",
                "route_index",
                "length_m",
                "mean",
                "variance",
                "objective",
                "regions",
                "max_cross_track_m",
                "mean_cross_track_m",
                "distance_to_goal_m",
                "closest_obstacle_m",
                "drive_s",
                "frames",
            ],
            runs.iter().map(|run| {
                let regions: Vec<String> =
                    run.plan.regions.iter().map(|r| r.id.to_string()).collect();
                vec![
                    run.plan.alpha.to_string(),
                    route_name(run),
                    run.plan.route_index.to_string(),
                    format!("{:.4}", run.plan.length),
                    format!("{:.4}", run.plan.mean),
                    format!("{:.4}", run.plan.variance),
                    format!("{:.4}", run.plan.objective),
                    regions.join(" "),
                    format!("{:.4}", run.drive.max_cross_track),
                    format!("{:.4}", run.drive.mean_cross_track),
                    format!("{:.4}", run.drive.distance_to_goal),
                    run.drive
                        .closest_obstacle
                        .map_or(String::new(), |c| format!("{:.4}", c.distance)),
                    format!("{:.1}", run.drive.duration),
                    run.link.frames.to_string(),
                ]
            }),
        );
        let mut rows = Vec::new();
        for (run, (alpha, letter, thesis_route)) in runs.iter().zip(PANELS) {
            let ours = route_name(run);
            let cell = format!(
                "{ours}: {:.2} m, variance {:.2} m^2, max cross-track {:.3} m",
                run.plan.length, run.plan.variance, run.drive.max_cross_track
            );
            let why = if ours == thesis_route {
                String::new()
            } else {
                format!("ARSP picked the {ours} route; the scenario's sigmas need retuning")
            };
            rows.push(
                ReportRow::new(
                    format!("Fig. 5-5({letter}) route at alpha = {alpha}"),
                    format!("{thesis_route} route"),
                    cell,
                    why,
                )
                .differs_if(ours != thesis_route),
            );
        }
        let worst = runs
            .iter()
            .map(|r| r.drive.max_cross_track)
            .fold(0.0, f64::max);
        // How deep the rounded corners cut into an obstacle. The thesis says nothing of a
        // clearance; we plan without one here (`uavplan rover --clearance` plans with one).
        let deepest = runs
            .iter()
            .filter_map(|r| r.drive.closest_obstacle)
            .map(|c| -c.distance)
            .fold(0.0, f64::max);
        rows.push(
            ReportRow::new(
                "Fig. 5-5 drive",
                "hardware: a Pioneer rover with the IPS and a Kalman filter",
                format!(
                    "simulated Pioneer over loopback TCP, IPS model and Kalman filter; max \
                 cross-track {worst:.3} m; {}",
                    if deepest > 0.0 {
                        format!(
                            "the rounded corners cut up to {deepest:.3} m into an obstacle tip: \
                         planned without a clearance (the thesis says nothing of one); \
                         `uavplan rover --clearance` keeps one"
                        )
                    } else {
                        "the drives keep clear of every obstacle".to_owned()
                    }
                ),
                "no rover hardware here: the simulated robot server speaks the same Pioneer \
             protocol; the layout is our own (the thesis gives no coordinates)",
            )
            .with_verdict(Verdict::NoComparison),
        );
        Ok(FigureOutput { svg, csv, rows })
    }
}
