//! Fig. 3-1 (thesis sec. 3.1): the robust choice. Ignoring the uncertainty, the shortest path
//! crosses a high-risk region; planning with it (ARSP, cost `c + alpha sigma^2`), the vehicle
//! takes a detour. Flown by the mission loop on `scenarios/fig3-1.ron`, nominal against
//! robust, with a sweep of alpha in the CSV.

use anyhow::{Context as _, Result, ensure};
use uavplan_mission::{
    MissionOptions, PanelOptions, PlannedRoute, Scenario, UncertaintyField, run_mission,
    trajectory_svg_with,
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

/// A panel at the first replan as this figure wants it: without its own heading (the grid's
/// caption replaces it) and with a legend of only what it draws (at t = 0 no vehicle has
/// flown, visited a target or been lost).
fn start_panel(scenario: &Scenario, report: &uavplan_mission::MissionReport) -> String {
    let options = PanelOptions {
        heading: false,
        legend_of_what_is_drawn: true,
    };
    trajectory_svg_with(scenario, report, Some(0), options)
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
                    start_panel(&scenario, &nominal.report),
                ),
                (
                    caption(&format!("robust (ARSP, alpha = {ROBUST_ALPHA})"), robust),
                    start_panel(&scenario, &robust.report),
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
            )
            // The shortest of the sweep's routes, and through the region.
            .differs_if(
                nominal.cost.inside <= 0.0
                    || sweep
                        .iter()
                        .any(|(_, run)| run.cost.length < nominal.cost.length - 1e-9),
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
            )
            // Out of the region, and longer than the nominal path.
            .differs_if(robust.cost.inside > 0.0 || robust.cost.length <= nominal.cost.length),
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
