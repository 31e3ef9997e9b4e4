//! Fig. 3-1 (thesis sec. 3.1): the robust choice. Ignoring the uncertainty, the shortest path
//! crosses a high-risk region; planning with it (ARSP, cost `c + alpha sigma^2`), the vehicle
//! takes a detour. Flown by the mission loop on `scenarios/fig3-1.ron`, nominal against
//! robust, with a sweep of alpha in the CSV.

use anyhow::{Context as _, Result, ensure};
use uavplan_mission::{
    MissionOptions, PlannedRoute, Scenario, UncertaintyField, run_mission, trajectory_svg,
};

use super::fig2_mission::{load_scenario, panel_grid};
use crate::{Context, Figure, FigureOutput, ReportRow, csv};

/// The figure.
pub(crate) struct Fig3_1;

/// The alpha of the robust panel.
const ROBUST_ALPHA: f64 = 0.5;

/// The alphas of the sweep in the CSV (`None`: the nominal planner).
const SWEEP: [Option<f64>; 9] = [
    None,
    Some(0.0),
    Some(0.02),
    Some(0.05),
    Some(0.1),
    Some(0.2),
    Some(ROBUST_ALPHA),
    Some(1.0),
    Some(2.0),
];

/// What a planned route is worth under the scenario's uncertainty.
struct RouteCost {
    length: f64,
    variance: f64,
    /// Length flown strictly inside a region of uncertainty.
    inside: f64,
}

/// The first route planned for vehicle 1, and its cost: the variance summed over its arcs by
/// the scenario's rule (the nominal planner does not report one).
fn plan(scenario: &Scenario, field: &UncertaintyField, alpha: Option<f64>) -> Result<PlanRun> {
    let options = MissionOptions {
        alpha,
        ..MissionOptions::default()
    };
    let report = run_mission(scenario, &options)
        .with_context(|| format!("flying fig3-1 with alpha {alpha:?}"))?;
    let route: PlannedRoute = report
        .replans
        .first()
        .and_then(|r| r.routes.iter().find(|r| r.vehicle == 1))
        .cloned()
        .context("the first replan plans vehicle 1")?;
    ensure!(
        route.targets == [1],
        "vehicle 1 should go to target 1: {route:?}"
    );
    let arcs = route
        .waypoints
        .windows(2)
        .map(|w| (w[0].point(), w[1].point()));
    let mut cost = RouteCost {
        length: 0.0,
        variance: 0.0,
        inside: 0.0,
    };
    for (a, b) in arcs {
        cost.length += (b - a).norm();
        cost.variance += field.variance(a, b);
        cost.inside += field
            .regions()
            .iter()
            .map(|(polygon, _)| polygon.length_inside(a, b))
            .sum::<f64>();
    }
    if alpha.is_some() {
        // ARSP's own V label must agree with the rule summed over the arcs.
        ensure!(
            (cost.variance - route.variance).abs() <= 1e-9 * (1.0 + route.variance),
            "ARSP's variance {} differs from the arcs' {}",
            route.variance,
            cost.variance
        );
    }
    Ok(PlanRun {
        report,
        route,
        cost,
    })
}

struct PlanRun {
    report: uavplan_mission::MissionReport,
    route: PlannedRoute,
    cost: RouteCost,
}

/// Legend rows of [`trajectory_svg`] that name what a plan at the start never draws: no
/// vehicle has flown, visited a target or been lost at t = 0.
const NOT_DRAWN_AT_START: [&str; 2] = ["visited target", "vehicle lost"];

/// Pitch of [`trajectory_svg`]'s legend rows, in pixels.
const LEGEND_ROW: f64 = 20.0;

/// A panel of [`trajectory_svg`] at the first replan made fit for this figure: without its
/// heading (`<scenario>: replan 0 at t = 0.0 s (start)`, which the grid's caption replaces),
/// without the legend rows of [`NOT_DRAWN_AT_START`] (the rows below move up), and with the
/// vehicle's row saying only which colour is the vehicle's (nothing is flown yet).
///
/// trajectory_svg has no options for its heading and legend, so this edits its output: each
/// legend row is a symbol line and then a `<text x=".." y=".." font-size="12">label</text>`
/// line, to the end of the document. Fails, naming what it missed, when the output is not of
/// that shape, so that a change there shows here rather than as a wrong legend.
fn start_panel(svg: &str) -> Result<String> {
    let mut lines: Vec<String> = svg.lines().map(str::to_owned).collect();
    let title = lines
        .iter()
        .position(|line| line.starts_with("<text class=\"title\""))
        .context("trajectory_svg: no heading to remove")?;
    lines.remove(title);
    let vehicle_label = "font-size=\"12\">vehicle 1, flown</text>";
    let first_label = lines
        .iter()
        .position(|line| line.ends_with(vehicle_label))
        .context("trajectory_svg: no legend row for vehicle 1")?;
    ensure!(
        first_label > 0,
        "trajectory_svg: a legend row with no symbol"
    );
    let legend_x = lines[first_label]
        .strip_prefix("<text x=\"")
        .and_then(|rest| rest.split('"').next())
        .context("trajectory_svg: a legend label without x")?
        .to_owned();
    let label_prefix = format!("<text x=\"{legend_x}\" ");
    let end = lines
        .iter()
        .rposition(|line| line == "</svg>")
        .context("trajectory_svg: no end of document")?;
    let legend = &lines[first_label - 1..end];
    ensure!(
        legend.len().is_multiple_of(2),
        "trajectory_svg: the legend is not pairs of symbol and label lines"
    );
    let mut rows: Vec<(String, String)> = Vec::new();
    for pair in legend.chunks(2) {
        ensure!(
            pair[1].starts_with(&label_prefix) && pair[1].contains("font-size=\"12\">"),
            "trajectory_svg: `{}` is not a legend label",
            pair[1]
        );
        rows.push((pair[0].clone(), pair[1].clone()));
    }
    let label_of = |line: &str| {
        line.rsplit_once("\">")
            .and_then(|(_, rest)| rest.strip_suffix("</text>"))
            .unwrap_or_default()
            .to_owned()
    };
    for name in NOT_DRAWN_AT_START {
        ensure!(
            rows.iter().any(|(_, label)| label_of(label) == name),
            "trajectory_svg: no legend row `{name}` to remove"
        );
    }
    let mut kept = Vec::new();
    let mut removed = 0;
    for (symbol, label) in rows {
        if NOT_DRAWN_AT_START.contains(&label_of(&label).as_str()) {
            removed += 1;
            continue;
        }
        let label = label.replace(vehicle_label, "font-size=\"12\">vehicle 1</text>");
        if removed == 0 {
            kept.push(symbol);
            kept.push(label);
        } else {
            kept.push(format!(
                "<g transform=\"translate(0,-{})\">\n{symbol}\n{label}\n</g>",
                LEGEND_ROW * removed as f64
            ));
        }
    }
    lines.splice(first_label - 1..end, kept);
    let mut out = lines.join("\n");
    out.push('\n');
    Ok(out)
}

fn alpha_text(alpha: Option<f64>) -> String {
    alpha.map_or("none (nominal)".to_owned(), |a| a.to_string())
}

impl Figure for Fig3_1 {
    fn id(&self) -> &'static str {
        "fig3-1"
    }

    fn title(&self) -> &'static str {
        "Fig. 3-1: nominal against robust path past a high-risk region"
    }

    fn run(&self, _ctx: &Context) -> Result<FigureOutput> {
        let scenario = load_scenario("fig3-1")?;
        let field = UncertaintyField::of_scenario(&scenario)
            .map_err(|(id, e)| anyhow::anyhow!("region {id}: {e}"))?;
        let sweep = SWEEP
            .iter()
            .map(|&alpha| plan(&scenario, &field, alpha).map(|run| (alpha, run)))
            .collect::<Result<Vec<_>>>()?;
        let find = |alpha: Option<f64>| {
            sweep
                .iter()
                .find(|(a, _)| *a == alpha)
                .map(|(_, run)| run)
                .context("the sweep holds it")
        };
        let (nominal, robust) = (find(None)?, find(Some(ROBUST_ALPHA))?);

        let caption = |name: &str, run: &PlanRun| {
            format!(
                "{name}: {:.1} m, sd {:.2}, {:.1} m inside the region",
                run.cost.length,
                run.cost.variance.sqrt(),
                run.cost.inside
            )
        };
        let svg = panel_grid(
            self.title(),
            &[
                (
                    caption("nominal (shortest path)", nominal),
                    start_panel(&trajectory_svg(&scenario, &nominal.report, Some(0)))?,
                ),
                (
                    caption(&format!("robust (ARSP, alpha = {ROBUST_ALPHA})"), robust),
                    start_panel(&trajectory_svg(&scenario, &robust.report, Some(0)))?,
                ),
            ],
            2,
        )?;
        let csv = csv::to_string(
            &[
                "alpha",
                "length_m",
                "variance",
                "sd",
                "inside_region_m",
                "waypoints",
            ],
            sweep.iter().map(|(alpha, run)| {
                vec![
                    alpha.map_or("none".to_owned(), |a| a.to_string()),
                    format!("{:.3}", run.cost.length),
                    format!("{:.3}", run.cost.variance),
                    format!("{:.3}", run.cost.variance.sqrt()),
                    format!("{:.3}", run.cost.inside),
                    run.route
                        .waypoints
                        .iter()
                        .map(|p| format!("({:.1} {:.1})", p.0, p.1))
                        .collect::<Vec<_>>()
                        .join(" "),
                ]
            }),
        );
        let first_detour = sweep
            .iter()
            .find(|(alpha, run)| alpha.is_some() && run.cost.inside == 0.0)
            .map_or("none of the sweep".to_owned(), |(alpha, _)| {
                alpha_text(*alpha)
            });
        let rows = vec![
            ReportRow::new(
                "Fig. 3-1 nominal path: length, sd, length inside the high-risk region",
                "the shortest path, through the high-risk region",
                format!(
                    "{:.1} m, sd {:.2} (variance {:.1}), {:.1} m inside",
                    nominal.cost.length,
                    nominal.cost.variance.sqrt(),
                    nominal.cost.variance,
                    nominal.cost.inside
                ),
                "",
            ),
            ReportRow::new(
                format!("Fig. 3-1 robust path (ARSP, alpha = {ROBUST_ALPHA}): the same"),
                "a detour round the high-risk region",
                format!(
                    "{:.1} m (+{:.1}%), sd {:.2} (variance {:.1}), {:.1} m inside",
                    robust.cost.length,
                    100.0 * (robust.cost.length / nominal.cost.length - 1.0),
                    robust.cost.variance.sqrt(),
                    robust.cost.variance,
                    robust.cost.inside
                ),
                "",
            ),
            ReportRow::new(
                "Fig. 3-1 smallest alpha of the sweep that avoids the region",
                "(not in the thesis: \"the choice depends on the trade-off\")",
                first_detour,
                "our own layout (scenarios/fig3-1.ron); the thesis gives no coordinates",
            ),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PANEL: &str = "<svg xmlns=\"http://www.w3.org/2000/svg\">
<text class=\"title\" x=\"24.00\" y=\"28\" font-size=\"16\">fig3-1: replan 0 at t = 0.0 s (start)</text>
<text class=\"order\" x=\"542.00\" y=\"209.00\" font-size=\"12\">1</text>
<line x1=\"612.00\" y1=\"56.00\"/>
<text x=\"642.00\" y=\"60.00\" font-size=\"12\">vehicle 1, flown</text>
<circle cx=\"623.00\" cy=\"96.00\" r=\"5\" fill=\"#222\"/>
<text x=\"642.00\" y=\"100.00\" font-size=\"12\">target</text>
<circle cx=\"623.00\" cy=\"116.00\" r=\"5\" fill=\"none\"/>
<text x=\"642.00\" y=\"120.00\" font-size=\"12\">visited target</text>
<path d=\"M617.00 130.00\"/>
<text x=\"642.00\" y=\"140.00\" font-size=\"12\">vehicle lost</text>
<rect x=\"612.00\" y=\"150.00\"/>
<text x=\"642.00\" y=\"160.00\" font-size=\"12\">obstacle</text>
</svg>";

    #[test]
    fn the_start_panel_loses_its_heading_and_the_rows_of_what_is_not_drawn() {
        let panel = start_panel(PANEL).unwrap();
        assert!(!panel.contains("class=\"title\""));
        assert!(!panel.contains("visited target") && !panel.contains("vehicle lost"));
        assert!(!panel.contains("flown") && panel.contains(">vehicle 1</text>"));
        // The rows above the removed ones stay; the obstacle's moves up by two rows.
        assert!(panel.contains(">target</text>\n<g transform=\"translate(0,-40)\">"));
        assert!(panel.contains("font-size=\"12\">obstacle</text>\n</g>"));
        // The route's order label, which also has font-size 12, is not a legend row.
        assert!(panel.contains("class=\"order\""));
        assert!(panel.trim_end().ends_with("</svg>"));
    }

    #[test]
    fn a_panel_of_another_shape_is_an_error_that_says_what_is_missing() {
        let error = start_panel(&PANEL.replace(">vehicle lost<", ">lost<")).unwrap_err();
        assert!(error.to_string().contains("no legend row `vehicle lost`"));
        let error = start_panel(&PANEL.replace("class=\"title\" ", "")).unwrap_err();
        assert!(error.to_string().contains("no heading"));
    }
}
