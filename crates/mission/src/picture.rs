//! SVG pictures of a mission run: the team's trajectories and plans at a replan or at the
//! end (the panels of thesis Fig. 2-4), and the time of each replan's phases (Figs. 2-2, 2-5).
//!
//! The pictures are hand-written SVG strings, so the crate needs no drawing library; the
//! caller writes them where it wants. They are deterministic: the same inputs give the same
//! bytes, every coordinate written with two decimals.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

use uavplan_geom::ShortNumber;

use crate::{
    Assigner, Event, LeftOutReason, MissionEnd, MissionReport, Position, ReplanRecord, SamRisk,
    Scenario, Visit,
};

/// The Okabe-Ito palette (readable by colour-blind readers), with Tol's wine in the place of
/// its black, too near [`TARGET_COLOUR`]; vehicles cycle through it.
const PALETTE: [&str; 8] = [
    "#0072b2", "#e69f00", "#009e73", "#cc79a7", "#d55e00", "#56b4e9", "#882255", "#b8a600",
];

/// The colour of a target still to visit, its mark and its name.
const TARGET_COLOUR: &str = "#222222";

/// The colour of the slashed ring of a target left out of a plan: a dark red, for what an
/// engineer must look at. Its id stays in [`TARGET_COLOUR`], which reads over a no-fly site.
const LEFT_OUT_COLOUR: &str = "#b2182b";

/// The colour of each phase of a replan in [`timing_svg`], in [`phase_names`] order.
const PHASE_COLOURS: [&str; 4] = ["#0072b2", "#56b4e9", "#e69f00", "#009e73"];

/// The phases of a replan, in the order of their bars in [`timing_svg`] (left to right),
/// the assignment's named by the report's assigner.
fn phase_names(assigner: Assigner) -> [&'static str; 4] {
    let assignment = match assigner {
        Assigner::Rhta => "assignment (RHTA)",
        Assigner::Greedy => "assignment (greedy)",
        Assigner::Exact => "assignment (exact)",
    };
    ["visibility graph", "Dijkstra", assignment, "paths"]
}

/// The scenario's name as a picture's title writes it: with the planner of `report`, where
/// it is not the default one (RHTA with nominal paths), so that pictures of runs that differ
/// only in `--assigner` or `--alpha` tell which is which: `fig2-4 (greedy, alpha = 1)`.
fn titled_name(name: &str, report: &MissionReport) -> String {
    let mut planner = Vec::new();
    if report.assigner != Assigner::Rhta {
        planner.push(report.assigner.name().to_owned());
    }
    if let Some(alpha) = report.alpha {
        planner.push(format!("alpha = {}", ShortNumber(alpha)));
    }
    if planner.is_empty() {
        name.to_owned()
    } else {
        format!("{name} ({})", planner.join(", "))
    }
}

/// The longer side of the world, in pixels.
const PLOT_SIDE: f64 = 560.0;
/// Room for the title above the world.
const TITLE_ROOM: f64 = 48.0;
/// Margin left and below the world.
const MARGIN: f64 = 24.0;
/// Width of the legend column right of the world.
const LEGEND_WIDTH: f64 = 190.0;

/// The colour of a robust run's nominal paths, drawn under its robust routes.
const NOMINAL_GREY: &str = "#8c8c8c";

/// The paint of a white halo round a text (its stroke painted under its fill).
const HALO: &str =
    "stroke=\"white\" stroke-width=\"3\" stroke-linejoin=\"round\" paint-order=\"stroke\"";

/// One panel of thesis Fig. 2-4: the world at replan `replan` of `report` (`Some(k)`, the
/// k-th replan from 0) with every vehicle's flight so far and the routes that replan planned,
/// or at the end of the mission (`None`) with the whole flights and no plans.
///
/// The panel shows the world rectangle; the obstacles standing at that time (the initial ones
/// and those popped up, less those removed, by the scenario's events up to and including that
/// time); the SAM sites (no-fly sites filled red, risk sites shaded and hatched) as the
/// 16-sided polygons the planner uses; the uncertainty regions; the targets (found and not
/// visited: filled; visited: hollow grey; left out: a dark red slashed ring; each with its
/// id), over the flights; each vehicle's flown trajectory in its colour with a hollow square
/// where it is, over the targets and wide enough that a target it stands on shows inside it; a
/// cross where a vehicle was lost; for a replan, each planned route dashed in the vehicle's colour with
/// its targets numbered in visiting order (in a white halo), and with robust planning each
/// route's nominal path thin, dashed and grey under it where the two differ. Regions and risk
/// sites are shaded on one scale, darker for a larger sigma, and the legend shows the
/// lightest and darkest shade of each kind.
///
/// A target left out is one the replan could not assign (its [`ReplanRecord::unassigned`]:
/// unreachable, a window no vehicle can make, a predecessor not found yet, ...) or, at the
/// end, one the mission never visited ([`MissionReport::unassigned`], less those a mission
/// still in flight may yet visit); its mark's tooltip says why, and so does a note under the
/// legend (the panel's left-out targets by reason), and the legend keys the mark on every panel
/// of a run that leaves a target out.
///
/// The title numbers the replan `k` from 0, as `uavplan run --out` names its file
/// `replan-<k>.svg`. `report` must come from `scenario`. A replan index past the last is
/// drawn as the end of the mission.
///
/// ```
/// use uavplan_mission::{MissionOptions, Scenario, run_mission, trajectory_svg};
///
/// let scenario = Scenario::from_ron_str(r#"(
///   name: "one target",
///   world: (min: (0.0, 0.0), max: (100.0, 100.0)),
///   vehicles: [(id: 1, position: (10.0, 5.0), speed: 1.0)],
///   targets: [(id: 1, position: (50.0, 80.0), value: 100.0)],
/// )"#, "example.ron")?;
/// let report = run_mission(&scenario, &MissionOptions::default())?;
/// let svg = trajectory_svg(&scenario, &report, Some(0));
/// assert!(svg.starts_with("<svg") && svg.contains("class=\"route\""));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn trajectory_svg(
    scenario: &Scenario,
    report: &MissionReport,
    replan: Option<usize>,
) -> String {
    trajectory_svg_with(scenario, report, replan, PanelOptions::default())
}

/// How [`trajectory_svg_with`] draws a panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PanelOptions {
    /// The panel's own heading (scenario, replan, time, trigger); a figure of several
    /// panels that captions them itself leaves it out.
    pub heading: bool,
    /// A legend of only the marks this panel draws (no "visited target" before a visit, no
    /// "vehicle lost" before a loss, "vehicle N" for a vehicle that has not flown yet);
    /// otherwise every kind of mark, the same legend on every panel of a run.
    pub legend_of_what_is_drawn: bool,
}

impl Default for PanelOptions {
    /// A heading and the full legend: [`trajectory_svg`]'s panels.
    fn default() -> Self {
        PanelOptions {
            heading: true,
            legend_of_what_is_drawn: false,
        }
    }
}

/// [`trajectory_svg`] with [`PanelOptions`].
///
/// ```
/// use uavplan_mission::{MissionOptions, PanelOptions, Scenario, run_mission, trajectory_svg_with};
///
/// let scenario = Scenario::from_ron_str(r#"(
///   name: "one target",
///   world: (min: (0.0, 0.0), max: (100.0, 100.0)),
///   vehicles: [(id: 1, position: (10.0, 5.0), speed: 1.0)],
///   targets: [(id: 1, position: (50.0, 80.0), value: 100.0)],
/// )"#, "example.ron")?;
/// let report = run_mission(&scenario, &MissionOptions::default())?;
/// let options = PanelOptions { heading: false, legend_of_what_is_drawn: true };
/// let svg = trajectory_svg_with(&scenario, &report, Some(0), options);
/// assert!(!svg.contains("class=\"title\"") && !svg.contains("vehicle lost"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn trajectory_svg_with(
    scenario: &Scenario,
    report: &MissionReport,
    replan: Option<usize>,
    options: PanelOptions,
) -> String {
    let record = replan.and_then(|k| report.replans.get(k).map(|r| (k, r)));
    let time = record.map_or(report.end_time, |(_, r)| r.time);
    // The visits before the panel: a replan's shows those flown on earlier plans (a target
    // visited at the time of replan k, right after it, is still to visit on k's), the end's
    // all of them.
    let visits: Vec<&Visit> = report
        .visited
        .iter()
        .filter(|v| record.is_none_or(|(k, _)| v.plan < k))
        .collect();
    // The start replan comes before every event, those at t = 0 too.
    let world = if replan == Some(0) {
        WorldAt::new(scenario, f64::NEG_INFINITY)
    } else {
        WorldAt::new(scenario, time)
    };
    // A panel without its heading starts at the margin.
    let top = if options.heading { TITLE_ROOM } else { MARGIN };
    let frame = Frame::new(scenario, top);
    let colours = vehicle_colours(scenario, report);
    // With robust planning, the nominal paths of the same plan, where they differ.
    let nominal: Vec<(u32, &[Position])> = record
        .iter()
        .flat_map(|(_, r)| &r.routes)
        .filter_map(|route| {
            let nominal = route.nominal_waypoints.as_deref()?;
            (nominal.len() >= 2 && nominal != route.waypoints).then_some((route.vehicle, nominal))
        })
        .collect();
    let left_out = left_out_targets(report, record.map(|(_, r)| r));
    let marked = marked_left_out(&visits, &world, &left_out);
    let note = left_out_note(&marked);
    let drawn = options
        .legend_of_what_is_drawn
        .then(|| Drawn::at(report, time, &visits, &marked));
    let legend = legend_entries(
        scenario,
        &colours,
        Planned {
            routes: record.is_some(),
            nominal: !nominal.is_empty(),
            left_out: leaves_targets_out(report),
        },
        drawn.as_ref(),
    );
    let mut svg = String::new();

    // As tall as the world, or as the legend if it is taller: the legend's rows, the scale
    // bar under them and the note of why targets are left out under that.
    let legend_height =
        frame.top + 8.0 + 20.0 * (legend.len() + 1) as f64 + note_height(note.len()) + MARGIN;
    let (width, height) = (frame.width + LEGEND_WIDTH, frame.height.max(legend_height));
    open_svg(&mut svg, width, height);
    svg.push_str(
        "<defs><pattern id=\"uavplan-risk-hatch\" patternUnits=\"userSpaceOnUse\" width=\"8\" \
         height=\"8\" patternTransform=\"rotate(45)\"><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"8\" \
         stroke=\"#d55e00\" stroke-width=\"2\"/></pattern></defs>\n",
    );
    let _ = writeln!(
        svg,
        "<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"white\"/>",
        num(width),
        num(height)
    );
    let title = match record {
        Some((k, r)) => format!(
            "{}: replan {k} at t = {:.1} s ({})",
            titled_name(&scenario.name, report),
            r.time,
            r.trigger
        ),
        None => format!(
            "{}: end of mission at t = {:.1} s ({})",
            titled_name(&scenario.name, report),
            report.end_time,
            match report.end {
                MissionEnd::Complete => "complete",
                MissionEnd::AllVehiclesLost => "all vehicles lost",
                MissionEnd::InFlight => "in flight",
            }
        ),
    };
    if options.heading {
        // 16 px, smaller (down to 10) where a long trigger would run past the picture.
        let room = width - 2.0 * MARGIN;
        let size = (room / (0.55 * title.chars().count() as f64)).clamp(10.0, 16.0);
        let _ = writeln!(
            svg,
            "<text class=\"title\" x=\"{}\" y=\"28\" font-size=\"{}\">{}</text>",
            num(MARGIN),
            size.floor(),
            xml_escape(&title)
        );
    }

    // The world rectangle.
    let (x0, y0) = frame.px(scenario.world.min);
    let (x1, y1) = frame.px(scenario.world.max);
    let world_box = format!(
        "x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"",
        num(x0),
        num(y1),
        num(x1 - x0),
        num(y0 - y1)
    );
    let _ = writeln!(
        svg,
        "<rect class=\"world\" {world_box} fill=\"#fbfbf8\" stroke=\"#444\" stroke-width=\"1\"/>"
    );

    // Areas may reach past the border (an obstacle closes it there, a no-fly disc may cross
    // it): they are drawn within the world, as the vehicles see them.
    let _ = writeln!(
        svg,
        "<clipPath id=\"world-clip\"><rect {world_box}/></clipPath>\n\
         <g class=\"areas\" clip-path=\"url(#world-clip)\">"
    );
    draw_uncertainty(&mut svg, scenario, &frame);
    draw_sam_sites(&mut svg, scenario, &world, &frame);
    for vertices in world.obstacles.values() {
        let _ = writeln!(
            svg,
            "<polygon class=\"obstacle\" points=\"{}\" fill=\"#9a9a9a\" stroke=\"#333\" \
             stroke-width=\"1\"/>",
            frame.points(vertices)
        );
    }
    // The border again, over the areas that cover its inner half.
    let _ = writeln!(
        svg,
        "</g>\n<rect class=\"world-border\" {world_box} fill=\"none\" stroke=\"#444\" \
         stroke-width=\"1\"/>"
    );
    let marks = mark_boxes(report, &visits, &world, &frame, time);
    label_sigmas(&mut svg, scenario, &world, &frame, &marks);

    // The planned routes under the flown trajectories, so that a flown leg stays visible, and
    // the nominal paths under the routes.
    for (vehicle, points) in &nominal {
        let _ = writeln!(
            svg,
            "<polyline class=\"nominal\" data-vehicle=\"{vehicle}\" points=\"{}\" fill=\"none\" \
             stroke=\"{NOMINAL_GREY}\" stroke-width=\"1\" stroke-dasharray=\"3 3\"/>",
            frame.points(points)
        );
    }
    if let Some((_, record)) = record {
        for route in &record.routes {
            let colour = vehicle_colour(&colours, route.vehicle);
            if route.waypoints.len() >= 2 {
                let _ = writeln!(
                    svg,
                    "<polyline class=\"route\" data-vehicle=\"{}\" points=\"{}\" fill=\"none\" \
                     stroke=\"{colour}\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>",
                    route.vehicle,
                    frame.points(&route.waypoints)
                );
            }
            for (order, target) in route.targets.iter().enumerate() {
                if let Some(position) = world.current_position(*target) {
                    let (x, y) = frame.px(position);
                    // A white halo sets the number off the lines and areas under it.
                    let _ = writeln!(
                        svg,
                        "<text class=\"order\" x=\"{}\" y=\"{}\" font-size=\"12\" \
                         font-weight=\"bold\" fill=\"{colour}\" {HALO}>{}</text>",
                        num(x - 14.0),
                        num(y - 7.0),
                        order + 1
                    );
                }
            }
        }
    }

    // The flights under the targets, and the vehicles' marks over both: a vehicle's square
    // is hollow and wider than a target's mark, so that a target it stands on (the last it
    // visited, at the end) shows inside it.
    draw_flights(&mut svg, report, &colours, &frame, time);
    draw_targets(&mut svg, &visits, &world, &frame, &left_out);
    draw_vehicle_marks(&mut svg, report, &colours, &frame, time);
    draw_legend(&mut svg, &legend, &frame);
    draw_left_out_note(&mut svg, &note, &frame, legend.len());
    svg.push_str("</svg>\n");
    svg
}

/// The timing plot of a mission run: where each replan's time goes. Per replan, numbered from
/// 0 as the replans' panels and with its mission time under the number, four bars side by
/// side, one per phase (visibility graph, Dijkstra, assignment, paths), on a
/// logarithmic time axis: the cost map's phases take microseconds where the assignment's
/// MILPs take milliseconds, and on a linear axis they would not show. A black line across the
/// bars marks the replan's total, written above it. Every phase's bar is at least
/// 2 pixels tall: a phase of no time, or of less than the axis's bottom, is a stub
/// that tall. The tick labels carry their unit (ns, µs, ms, s). The legend gives each phase's
/// time over the whole run and its share of the run's planning time; each bar's tooltip its
/// time and its share of its replan, each replan's the trigger and the total.
///
/// ```
/// use uavplan_mission::{MissionOptions, Scenario, run_mission, timing_svg};
///
/// let scenario = Scenario::from_ron_str(r#"(
///   name: "one target",
///   world: (min: (0.0, 0.0), max: (100.0, 100.0)),
///   vehicles: [(id: 1, position: (10.0, 5.0), speed: 1.0)],
///   targets: [(id: 1, position: (50.0, 80.0), value: 100.0)],
/// )"#, "example.ron")?;
/// let svg = timing_svg(&run_mission(&scenario, &MissionOptions::default())?);
/// assert!(svg.starts_with("<svg") && svg.contains("Dijkstra"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn timing_svg(report: &MissionReport) -> String {
    let phases: Vec<[f64; 4]> = report
        .replans
        .iter()
        .map(|r| {
            let s = &r.seconds;
            [s.visibility, s.dijkstra, s.assignment, s.paths]
                .map(|v| if v.is_finite() { v.max(0.0) } else { 0.0 })
        })
        .collect();
    let totals: Vec<f64> = phases.iter().map(|p| p.iter().sum()).collect();
    let smallest = phases
        .iter()
        .flatten()
        .copied()
        .filter(|&seconds| seconds > 0.0)
        .fold(f64::INFINITY, f64::min);
    let longest = totals.iter().copied().fold(0.0, f64::max);
    let (low, high) = log_decades(smallest, longest);
    let (left, right, plot_top, plot_bottom) = (80.0, 220.0, 50.0, 60.0);
    let plot_width = (TIMING_SLOT * phases.len() as f64).max(240.0);
    let plot_height = 300.0;
    let bottom = plot_top + plot_height;
    let width = left + plot_width + right;
    let height = plot_top + plot_height + plot_bottom;
    // Decade `low` (in seconds) at the bottom, decade `high` at the top.
    let y_of = |seconds: f64| {
        let share = (seconds.log10() - f64::from(low)) / f64::from(high - low);
        bottom - plot_height * share.clamp(0.0, 1.0)
    };
    let bar_top = |seconds: f64| {
        if seconds > 0.0 {
            y_of(seconds).min(bottom - MIN_BAR)
        } else {
            bottom - MIN_BAR
        }
    };

    let mut svg = String::new();
    open_svg(&mut svg, width, height);
    let _ = writeln!(
        svg,
        "<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"white\"/>",
        num(width),
        num(height)
    );
    let _ = writeln!(
        svg,
        "<text class=\"title\" x=\"{}\" y=\"28\" font-size=\"16\">{}: planning time per \
         replan</text>",
        num(left),
        xml_escape(&titled_name(&report.scenario, report))
    );
    let phase_names = phase_names(report.assigner);

    // Axes, with a labelled line at every decade and a tick at each of its multiples.
    let _ = writeln!(
        svg,
        "<line x1=\"{l}\" y1=\"{t}\" x2=\"{l}\" y2=\"{b}\" stroke=\"#333\"/>\n<line x1=\"{l}\" \
         y1=\"{b}\" x2=\"{r}\" y2=\"{b}\" stroke=\"#333\"/>",
        l = num(left),
        t = num(plot_top),
        b = num(bottom),
        r = num(left + plot_width)
    );
    for decade in low..=high {
        let value = 10f64.powi(decade);
        let y = num(y_of(value));
        let _ = writeln!(
            svg,
            "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#ddd\"/>\n<text x=\"{}\" \
             y=\"{}\" font-size=\"12\" text-anchor=\"end\">{}</text>",
            num(left),
            num(left + plot_width),
            num(left - 6.0),
            num(y_of(value) + 4.0),
            duration_label(value)
        );
        if decade < high {
            for multiple in 2..=9 {
                let y = num(y_of(f64::from(multiple) * value));
                let _ = writeln!(
                    svg,
                    "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#999\"/>",
                    num(left - 3.0),
                    num(left)
                );
            }
        }
    }
    let _ = writeln!(
        svg,
        "<text class=\"axis\" x=\"18\" y=\"{}\" font-size=\"13\" text-anchor=\"middle\" \
         transform=\"rotate(-90 18 {})\">planning time (log scale)</text>",
        num(plot_top + plot_height / 2.0),
        num(plot_top + plot_height / 2.0)
    );
    let _ = writeln!(
        svg,
        "<text class=\"axis\" x=\"{}\" y=\"{}\" font-size=\"13\" text-anchor=\"middle\">replan \
         (mission time)</text>",
        num(left + plot_width / 2.0),
        num(height - 12.0)
    );
    if phases.is_empty() {
        let _ = writeln!(
            svg,
            "<text x=\"{}\" y=\"{}\" font-size=\"13\" text-anchor=\"middle\">no replans</text>",
            num(left + plot_width / 2.0),
            num(plot_top + plot_height / 2.0)
        );
    }

    let bars_width = 4.0 * BAR_WIDTH + 3.0 * BAR_GAP;
    for (index, ((record, times), &total)) in
        report.replans.iter().zip(&phases).zip(&totals).enumerate()
    {
        let centre = left + TIMING_SLOT * (index as f64 + 0.5);
        let bars_left = centre - bars_width / 2.0;
        let _ = writeln!(
            svg,
            "<g class=\"replan\"><title>replan {index} at t = {:.1} s: {}; total {}</title>",
            record.time,
            xml_escape(&record.trigger),
            duration_label(total)
        );
        for (phase, &seconds) in times.iter().enumerate() {
            let y = bar_top(seconds);
            let _ = writeln!(
                svg,
                "<rect class=\"phase\" data-phase=\"{}\" x=\"{}\" y=\"{}\" width=\"{}\" \
                 height=\"{}\" fill=\"{}\"><title>replan {index}, {}: {} ({} of the \
                 replan)</title></rect>",
                phase_names[phase],
                num(bars_left + (BAR_WIDTH + BAR_GAP) * phase as f64),
                num(y),
                num(BAR_WIDTH),
                num(bottom - y),
                PHASE_COLOURS[phase],
                phase_names[phase],
                duration_label(seconds),
                xml_escape(&share_label(seconds, total))
            );
        }
        let _ = writeln!(
            svg,
            "<text x=\"{x}\" y=\"{}\" font-size=\"12\" text-anchor=\"middle\">{index}</text>\n\
             <text x=\"{x}\" y=\"{}\" font-size=\"10\" text-anchor=\"middle\">t={:.0}</text>",
            num(bottom + 16.0),
            num(bottom + 29.0),
            record.time,
            x = num(centre)
        );
        if total > 0.0 {
            let y = y_of(total);
            let _ = writeln!(
                svg,
                "<line class=\"total\" x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" \
                 stroke=\"{TARGET_COLOUR}\" stroke-width=\"2\"/>\n<text class=\"total\" \
                 x=\"{}\" y=\"{}\" font-size=\"10\" text-anchor=\"middle\">{}</text>",
                num(bars_left - 4.0),
                num(bars_left + bars_width + 4.0),
                num(centre),
                num(y - 5.0),
                duration_label(total),
                y = num(y)
            );
        }
        svg.push_str("</g>\n");
    }

    // The legend, the phases in the order of their bars, each with its time over the run.
    let legend_x = left + plot_width + 20.0;
    let run_total: f64 = totals.iter().sum();
    for (phase, name) in phase_names.iter().enumerate() {
        let y = plot_top + 10.0 + 36.0 * phase as f64;
        let seconds: f64 = phases.iter().map(|times| times[phase]).sum();
        let _ = writeln!(
            svg,
            "<rect x=\"{}\" y=\"{}\" width=\"14\" height=\"14\" fill=\"{}\"/>\n<text x=\"{x}\" \
             y=\"{}\" font-size=\"13\">{name}</text>\n<text x=\"{x}\" y=\"{}\" font-size=\"11\" \
             fill=\"#555\">{} in all, {}</text>",
            num(legend_x),
            num(y),
            PHASE_COLOURS[phase],
            num(y + 12.0),
            num(y + 26.0),
            duration_label(seconds),
            xml_escape(&share_label(seconds, run_total)),
            x = num(legend_x + 20.0)
        );
    }
    let y = plot_top + 10.0 + 36.0 * phase_names.len() as f64;
    let _ = writeln!(
        svg,
        "<line x1=\"{}\" y1=\"{line}\" x2=\"{}\" y2=\"{line}\" stroke=\"{TARGET_COLOUR}\" \
         stroke-width=\"2\"/>\n<text x=\"{}\" y=\"{}\" font-size=\"13\">total of a replan</text>",
        num(legend_x - 2.0),
        num(legend_x + 16.0),
        num(legend_x + 20.0),
        num(y + 12.0),
        line = num(y + 7.0)
    );
    let floor = 10f64.powi(low);
    if phases.iter().flatten().any(|&seconds| seconds <= floor) {
        let _ = writeln!(
            svg,
            "<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"#555\">a {} px stub: 0 or under \
             {}</text>",
            num(legend_x),
            num(y + 36.0),
            tick_label(MIN_BAR),
            duration_label(floor)
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// The width of a replan's place on the timing plot's replan axis, in pixels.
const TIMING_SLOT: f64 = 64.0;
/// The width of a phase's bar on the timing plot, and the gap between two, in pixels.
const BAR_WIDTH: f64 = 10.0;
const BAR_GAP: f64 = 2.0;
/// The height, in pixels, of the shortest bar of the timing plot: a phase of no time, or of
/// less than the bottom of the axis, still shows.
const MIN_BAR: f64 = 2.0;
/// The most decades the timing plot's axis spans; a phase shorter than its bottom is a stub.
const MAX_DECADES: i32 = 10;

/// The decades (powers of ten of seconds) at the bottom and the top of the timing plot's
/// axis: from at least 0.3 of a decade below `smallest` (the shortest phase, so that its bar
/// stands 9 px or more) to the first at or above `longest` (the longest replan); at least 2
/// decades, at most [`MAX_DECADES`]. Without a time, 1 µs to 1 s.
fn log_decades(smallest: f64, longest: f64) -> (i32, i32) {
    if !(longest > 0.0 && longest.is_finite()) {
        return (-6, 0);
    }
    let high = longest.log10().ceil() as i32;
    let low = if smallest > 0.0 && smallest.is_finite() {
        (smallest.log10() - 0.3).floor() as i32
    } else {
        high - 2
    };
    (low.min(high - 2).max(high - MAX_DECADES), high)
}

/// A duration with its unit, to three significant digits, in the largest of s, ms, µs and
/// ns that makes it at least 1 (`850 µs`, `31.7 ms`, `1 s`; a duration under a nanosecond in
/// ns); `0 s` for none.
fn duration_label(seconds: f64) -> String {
    if !(seconds > 0.0 && seconds.is_finite()) {
        return "0 s".to_owned();
    }
    // Rounded first, so that 999.7 ms is written 1 s. A value of three significant digits
    // under 1 is at most 0.999: one at 0.9995 or more is 1, less the rounding of the division.
    let step = 10f64.powf(seconds.log10().floor() - 2.0);
    let rounded = (seconds / step).round() * step;
    let units = [(1.0, "s"), (1e-3, "ms"), (1e-6, "\u{b5}s"), (1e-9, "ns")];
    let (scale, unit) = units
        .into_iter()
        .find(|&(scale, _)| rounded / scale >= 0.9995)
        .unwrap_or((1e-9, "ns"));
    let value = rounded / scale;
    let decimals = if value >= 99.95 {
        0
    } else if value >= 9.995 {
        1
    } else {
        2
    };
    let text = format!("{value:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    format!("{text} {unit}")
}

/// `part` as a percentage of `whole`, with one decimal (a phase of 99.8 % is not all of it);
/// `< 0.1 %` for a sliver (escape it for SVG); `0 %` for none.
fn share_label(part: f64, whole: f64) -> String {
    if !(part > 0.0 && whole > 0.0) {
        return "0 %".to_owned();
    }
    let percent = 100.0 * part / whole;
    if percent < 0.05 {
        "< 0.1 %".to_owned()
    } else {
        format!("{percent:.1} %")
    }
}

/// The world at one mission time, as the scenario's events have made it.
struct WorldAt {
    /// Obstacles standing, by id (no-fly SAM sites are not among them).
    obstacles: BTreeMap<u32, Vec<Position>>,
    /// Ids removed by a `RemoveObstacle` and not popped up again (lifts no-fly SAM sites).
    removed_obstacles: BTreeSet<u32>,
    /// Every target found so far, one entry per appearance (a target removed and popped up
    /// again under its id has two), in the order they appeared.
    targets: Vec<TargetLife>,
}

/// One appearance of a target: from the start or its pop-up, until its removal or its next
/// pop-up (visits are not events: a visited target's life goes on).
struct TargetLife {
    id: u32,
    position: Position,
    from: f64,
    until: Option<f64>,
}

impl WorldAt {
    /// The world after every event at or before `time` (the events of a replan's moment fire
    /// before it; for the start's replan, which comes before any, `time` is minus infinity).
    fn new(scenario: &Scenario, time: f64) -> WorldAt {
        let mut world = WorldAt {
            obstacles: scenario
                .obstacles
                .iter()
                .map(|o| (o.id, o.vertices.clone()))
                .collect(),
            removed_obstacles: BTreeSet::new(),
            targets: scenario
                .targets
                .iter()
                .map(|t| TargetLife {
                    id: t.id,
                    position: t.position,
                    from: f64::NEG_INFINITY,
                    until: None,
                })
                .collect(),
        };
        for timed in scenario.events.iter().filter(|e| e.time <= time) {
            match &timed.event {
                Event::PopUpObstacle(obstacle) => {
                    world
                        .obstacles
                        .insert(obstacle.id, obstacle.vertices.clone());
                    world.removed_obstacles.remove(&obstacle.id);
                }
                Event::RemoveObstacle(id) => {
                    world.obstacles.remove(id);
                    world.removed_obstacles.insert(*id);
                }
                Event::PopUpTarget(target) => {
                    world.end_life(target.id, timed.time);
                    world.targets.push(TargetLife {
                        id: target.id,
                        position: target.position,
                        from: timed.time,
                        until: None,
                    });
                }
                Event::RemoveTarget(id) => world.end_life(*id, timed.time),
                Event::VehicleLost(_) | Event::VehicleMoved { .. } => {}
            }
        }
        world
    }

    fn end_life(&mut self, id: u32, time: f64) {
        for life in &mut self.targets {
            if life.id == id && life.until.is_none() {
                life.until = Some(time);
            }
        }
    }

    /// Where target `id` is now: its latest appearance.
    fn current_position(&self, id: u32) -> Option<Position> {
        self.targets
            .iter()
            .rev()
            .find(|life| life.id == id)
            .map(|life| life.position)
    }
}

/// World coordinates to pixels: the world scaled to fit [`PLOT_SIDE`], y pointing up.
struct Frame {
    min: Position,
    max_y: f64,
    scale: f64,
    /// Room above the world: for the heading, or the margin alone.
    top: f64,
    /// The width and height of the picture without the legend.
    width: f64,
    height: f64,
}

impl Frame {
    /// The world of `scenario` below `top` pixels of room.
    fn new(scenario: &Scenario, top: f64) -> Frame {
        let (min, max) = (scenario.world.min, scenario.world.max);
        let span = (max.0 - min.0).max(max.1 - min.1);
        let scale = if span > 0.0 && span.is_finite() {
            PLOT_SIDE / span
        } else {
            1.0
        };
        Frame {
            min,
            max_y: max.1,
            scale,
            top,
            width: 2.0 * MARGIN + (max.0 - min.0) * scale,
            height: top + MARGIN + (max.1 - min.1) * scale,
        }
    }

    fn px(&self, p: Position) -> (f64, f64) {
        (
            MARGIN + (p.0 - self.min.0) * self.scale,
            self.top + (self.max_y - p.1) * self.scale,
        )
    }

    /// An SVG `points` list.
    fn points(&self, positions: &[Position]) -> String {
        let mut text = String::new();
        for (i, &p) in positions.iter().enumerate() {
            let (x, y) = self.px(p);
            if i > 0 {
                text.push(' ');
            }
            let _ = write!(text, "{},{}", num(x), num(y));
        }
        text
    }
}

/// Each vehicle's colour: the scenario's vehicles in id order, then any other in the report.
fn vehicle_colours(scenario: &Scenario, report: &MissionReport) -> BTreeMap<u32, &'static str> {
    let ids: BTreeSet<u32> = scenario
        .vehicles
        .iter()
        .map(|v| v.id)
        .chain(report.trajectories.iter().map(|t| t.vehicle))
        .collect();
    ids.into_iter()
        .enumerate()
        .map(|(i, id)| (id, PALETTE[i % PALETTE.len()]))
        .collect()
}

/// Vehicle `id`'s colour of [`vehicle_colours`] (black for one not among them).
fn vehicle_colour(colours: &BTreeMap<u32, &'static str>, id: u32) -> &'static str {
    colours.get(&id).copied().unwrap_or("#000000")
}

/// The sigmas of the risk SAM sites.
fn risk_sigmas(scenario: &Scenario) -> impl Iterator<Item = f64> + '_ {
    scenario
        .sam_sites
        .iter()
        .filter_map(|site| match site.risk {
            SamRisk::Risk { sigma } => Some(sigma),
            SamRisk::NoFly => None,
        })
}

/// The largest sigma of the uncertainty regions and risk SAM sites together: the top of the
/// one scale that both are shaded on.
fn strongest_sigma(scenario: &Scenario) -> f64 {
    scenario
        .uncertain_areas()
        .into_iter()
        .map(|(_, sigma)| sigma)
        .filter(|s| s.is_finite())
        .fold(0.0, f64::max)
}

/// The fill opacity of an area of `sigma`, darker for a larger sigma: from 0.12 (sigma 0) to
/// 0.5 (`strongest`, the largest of the picture's areas). Every picture of uncertain areas
/// shades them so (the mission's panels, the rover's, Fig. 5-5's key).
pub fn sigma_opacity(sigma: f64, strongest: f64) -> f64 {
    let share = if strongest > 0.0 && sigma.is_finite() {
        (sigma / strongest).clamp(0.0, 1.0)
    } else {
        0.0
    };
    0.12 + 0.38 * share
}

/// The paint of an uncertainty region of this fill opacity (the legend's swatch too).
fn region_paint(opacity: f64) -> String {
    format!(
        "fill=\"#7b3294\" fill-opacity=\"{}\" stroke=\"#7b3294\" stroke-dasharray=\"5 3\" \
         stroke-width=\"1\"",
        num(opacity)
    )
}

/// The paint of a risk SAM site's shade of this fill opacity, under its hatch.
fn risk_paint(opacity: f64) -> String {
    format!(
        "fill=\"#d55e00\" fill-opacity=\"{}\" stroke=\"none\"",
        num(opacity)
    )
}

/// The paint of a risk SAM site's hatch, over its shade.
const RISK_HATCH: &str = "fill=\"url(#uavplan-risk-hatch)\" stroke=\"#d55e00\" stroke-width=\"1\"";

fn draw_uncertainty(svg: &mut String, scenario: &Scenario, frame: &Frame) {
    let strongest = strongest_sigma(scenario);
    for region in &scenario.uncertainty_regions {
        let _ = writeln!(
            svg,
            "<polygon class=\"uncertainty\" points=\"{}\" {}/>",
            frame.points(&region.vertices),
            region_paint(sigma_opacity(region.sigma, strongest))
        );
    }
}

/// The sigmas of the uncertainty regions and of the risk SAM sites, each where it is clear of
/// the obstacles and no-fly sites standing and of the `marks` ([`mark_boxes`]; see
/// [`label_spot`]); drawn after the obstacles, so on top.
fn label_sigmas(
    svg: &mut String,
    scenario: &Scenario,
    world: &WorldAt,
    frame: &Frame,
    marks: &[[Position; 4]],
) {
    let no_fly: Vec<Vec<Position>> = scenario
        .sam_sites
        .iter()
        .filter(|site| site.risk == SamRisk::NoFly && !world.removed_obstacles.contains(&site.id))
        .map(|site| site.vertices())
        .collect();
    let outside = scenario.world.surround();
    let keep_out: Vec<&[Position]> = world
        .obstacles
        .values()
        .chain(&no_fly)
        .chain(&outside)
        .map(Vec::as_slice)
        .chain(marks.iter().map(|mark| &mark[..]))
        .collect();
    let mut label = |vertices: &[Position], colour: &str, sigma: f64| {
        if vertices.is_empty() {
            return;
        }
        let half_width = label_half_width(&sigma_label(sigma), 11.0) / frame.scale;
        let spot = label_spot(vertices, &keep_out, half_width);
        write_sigma(svg, frame.px(spot), colour, sigma);
    };
    for region in &scenario.uncertainty_regions {
        label(&region.vertices, "#4a1d5a", region.sigma);
    }
    for site in &scenario.sam_sites {
        if let SamRisk::Risk { sigma } = site.risk {
            label(&site.vertices(), "#7a3500", sigma);
        }
    }
}

/// `σ=0.4`, as the pictures write a sigma (an SVG entity for the sigma).
fn sigma_label(sigma: f64) -> String {
    format!("&#963;={}", tick_label(sigma))
}

/// A sigma's label in `colour`, 11 px, centred on the pixel `(x, y)`.
fn write_sigma(svg: &mut String, (x, y): (f64, f64), colour: &str, sigma: f64) {
    let _ = writeln!(
        svg,
        "<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"{colour}\" \
         text-anchor=\"middle\">{}</text>",
        num(x),
        num(y + 4.0),
        sigma_label(sigma)
    );
}

/// About half the width, in pixels, of `label` (its entities counted as one character)
/// written at `font_size` in a sans-serif font, with a little room either side: what
/// [`label_spot`] wants, divided by the picture's pixels per world unit.
///
/// ```
/// use uavplan_mission::label_half_width;
///
/// // Six characters ("σ=0.45") at 12 px: 6 x 0.55 x 12 / 2, and 3 px to spare.
/// assert!((label_half_width("&#963;=0.45", 12.0) - 22.8).abs() < 1e-9);
/// ```
pub fn label_half_width(label: &str, font_size: f64) -> f64 {
    let mut characters = 0;
    let mut rest = label;
    while let Some(c) = rest.chars().next() {
        rest = match (c, rest.find(';')) {
            ('&', Some(end)) => &rest[end + 1..],
            _ => &rest[c.len_utf8()..],
        };
        characters += 1;
    }
    // A sans-serif digit is some 0.55 em wide.
    characters as f64 * 0.55 * font_size / 2.0 + 3.0
}

fn draw_sam_sites(svg: &mut String, scenario: &Scenario, world: &WorldAt, frame: &Frame) {
    let strongest = strongest_sigma(scenario);
    for site in &scenario.sam_sites {
        let points = frame.points(&site.vertices());
        match site.risk {
            SamRisk::NoFly => {
                if world.removed_obstacles.contains(&site.id) {
                    continue;
                }
                let _ = writeln!(
                    svg,
                    "<polygon class=\"sam-no-fly\" points=\"{points}\" fill=\"#d62728\" \
                     fill-opacity=\"0.8\" stroke=\"#8b0000\" stroke-width=\"1\"/>"
                );
            }
            SamRisk::Risk { sigma } => {
                // Shaded by sigma on the regions' scale; the hatch tells it from a region.
                let _ = writeln!(
                    svg,
                    "<polygon class=\"sam-risk\" points=\"{points}\" {}/>\n<polygon \
                     points=\"{points}\" {RISK_HATCH}/>",
                    risk_paint(sigma_opacity(sigma, strongest))
                );
            }
        }
    }
}

/// The targets a panel shows, with where they are and whether they are visited, by id, given
/// the visits before the panel (`visits`): each appearance that is live, or was visited, and
/// not those removed without a visit. A target visited, then moved (removed and popped up
/// again under its id), shows twice: visited where it was, and where it is now, to be visited
/// again.
fn shown_targets(visits: &[&Visit], world: &WorldAt) -> Vec<(u32, Position, bool)> {
    let mut visited = vec![false; world.targets.len()];
    for visit in visits {
        // A visit at the moment of a removal came first: events fire after the visits.
        let life = world.targets.iter().position(|life| {
            life.id == visit.target
                && life.from <= visit.time
                && life.until.is_none_or(|until| visit.time <= until)
        });
        if let Some(life) = life {
            visited[life] = true;
        }
    }
    let mut shown: Vec<(u32, Position, bool)> = world
        .targets
        .iter()
        .zip(visited)
        .filter(|(life, is_visited)| *is_visited || life.until.is_none())
        .map(|(life, is_visited)| (life.id, life.position, is_visited))
        .collect();
    shown.sort_by_key(|&(id, _, _)| id);
    shown
}

/// The boxes, in world units, of the marks a panel at `time` writes a label beside, for the
/// sigma labels to keep clear of: each target shown (its dot, its id right below it and its
/// order number on a route left above it) and each vehicle (its square or cross and its name
/// right above it). The offsets are those the targets, the vehicles and the route
/// numbers draw with (`draw_targets`, `draw_vehicle_marks`), in pixels; a character is some
/// 6.5 px at 11 px.
fn mark_boxes(
    report: &MissionReport,
    visits: &[&Visit],
    world: &WorldAt,
    frame: &Frame,
    time: f64,
) -> Vec<[Position; 4]> {
    let digits = |id: u32| id.to_string().len() as f64;
    // A box of pixel offsets (left, right, up, down) round a world point.
    let boxed = |p: Position, (left, right, up, down): (f64, f64, f64, f64)| {
        let s = frame.scale;
        let (x0, x1) = (p.0 - left / s, p.0 + right / s);
        let (y0, y1) = (p.1 - down / s, p.1 + up / s);
        [
            Position(x0, y0),
            Position(x1, y0),
            Position(x1, y1),
            Position(x0, y1),
        ]
    };
    let targets = shown_targets(visits, world)
        .into_iter()
        .map(|(id, p, _)| boxed(p, (16.0, 7.0 + 6.5 * digits(id), 20.0, 14.0)));
    // The square with its edge, and the name above its right corner (11 px tall).
    let square = VEHICLE_HALF_SIDE + VEHICLE_EDGE / 2.0;
    let vehicles = report.trajectories.iter().filter_map(|trajectory| {
        let &p = flown_until(&trajectory.points, time).last()?;
        Some(boxed(
            p,
            (
                square,
                VEHICLE_HALF_SIDE + 3.0 + 6.5 * (1.0 + digits(trajectory.vehicle)),
                VEHICLE_HALF_SIDE + 1.0 + 11.0,
                square,
            ),
        ))
    });
    targets.chain(vehicles).collect()
}

/// The targets a panel marks as left out, by id, with why in words: those that replan
/// `record` could not assign, or at the end (`None`) those the mission never visited, less
/// those a mission still in flight may yet visit.
fn left_out_targets(
    report: &MissionReport,
    record: Option<&ReplanRecord>,
) -> BTreeMap<u32, String> {
    record
        .map_or(&report.unassigned, |r| &r.unassigned)
        .iter()
        .filter(|u| !matches!(u.reason, LeftOutReason::InFlight))
        .map(|u| (u.target, u.reason.to_string()))
        .collect()
}

/// The targets a panel draws with the left-out mark, with why: those shown, not visited (by
/// `visits`, those before the panel), that `left_out` names; by id.
fn marked_left_out<'a>(
    visits: &[&Visit],
    world: &WorldAt,
    left_out: &'a BTreeMap<u32, String>,
) -> Vec<(u32, &'a str)> {
    shown_targets(visits, world)
        .into_iter()
        .filter(|&(_, _, is_visited)| !is_visited)
        .filter_map(|(id, _, _)| Some((id, left_out.get(&id)?.as_str())))
        .collect()
}

/// The font size and line height of the note of why targets are left out, pixels, and the
/// most characters of a line (some 0.55 em each, across the legend's column).
const NOTE_FONT: f64 = 11.0;
const NOTE_LINE: f64 = 14.0;
const NOTE_CHARACTERS: usize = ((LEGEND_WIDTH - 8.0) / (0.55 * NOTE_FONT)) as usize;

/// The note under the legend of why the `marked` targets ([`marked_left_out`]) are left out,
/// as lines: a heading, then each reason after the ids of the targets it leaves out (in the
/// order of their first id), broken at spaces into lines of at most [`NOTE_CHARACTERS`];
/// nothing when none is. Each line with whether it continues the one before (drawn indented).
fn left_out_note(marked: &[(u32, &str)]) -> Vec<(String, bool)> {
    let mut reasons: Vec<(&str, Vec<u32>)> = Vec::new();
    for &(id, reason) in marked {
        match reasons.iter_mut().find(|(r, _)| *r == reason) {
            Some((_, ids)) => ids.push(id),
            None => reasons.push((reason, vec![id])),
        }
    }
    if reasons.is_empty() {
        return Vec::new();
    }
    let mut lines = vec![("why targets are left out:".to_owned(), false)];
    for (reason, ids) in reasons {
        let ids: Vec<String> = ids.iter().map(u32::to_string).collect();
        let text = format!("{}: {reason}", ids.join(", "));
        let mut line = String::new();
        let mut first = true;
        for word in text.split_whitespace() {
            if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > NOTE_CHARACTERS
            {
                lines.push((std::mem::take(&mut line), !first));
                first = false;
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
        lines.push((line, !first));
    }
    lines
}

/// The height the note of `lines` lines takes under the scale bar, pixels.
fn note_height(lines: usize) -> f64 {
    if lines == 0 {
        0.0
    } else {
        8.0 + NOTE_LINE * lines as f64
    }
}

/// The note ([`left_out_note`]) under the legend of `rows` rows and its scale bar.
fn draw_left_out_note(svg: &mut String, note: &[(String, bool)], frame: &Frame, rows: usize) {
    let x = frame.width + 4.0;
    // The scale bar's row, then a gap.
    let top = frame.top + 8.0 + 20.0 * (rows + 1) as f64 + 8.0;
    for (index, (line, continued)) in note.iter().enumerate() {
        let _ = writeln!(
            svg,
            "<text class=\"left-out-note\" x=\"{}\" y=\"{}\" font-size=\"{}\" fill=\"{}\">{}</text>",
            num(if *continued { x + 10.0 } else { x }),
            num(top + NOTE_LINE * index as f64),
            num(NOTE_FONT),
            if index == 0 {
                LEFT_OUT_COLOUR
            } else {
                TARGET_COLOUR
            },
            xml_escape(line)
        );
    }
}

/// Whether some panel of the run marks a target left out: a replan left one out, or the
/// mission ended without visiting one.
fn leaves_targets_out(report: &MissionReport) -> bool {
    report.replans.iter().any(|r| !r.unassigned.is_empty())
        || !left_out_targets(report, None).is_empty()
}

/// The mark of a target left out, centred on `(x, y)`: a ring with a slash through it (as a
/// "no entry" sign), filled white and in a white halo so that it reads over any area.
fn left_out_mark(x: f64, y: f64) -> String {
    format!(
        "<circle cx=\"{x}\" cy=\"{y}\" r=\"5.5\" fill=\"white\" stroke=\"white\" \
         stroke-width=\"5\"/>\n<circle cx=\"{x}\" cy=\"{y}\" r=\"5.5\" fill=\"white\" \
         stroke=\"{LEFT_OUT_COLOUR}\" stroke-width=\"2\"/>\n<path d=\"M{} {} L{} {}\" \
         stroke=\"{LEFT_OUT_COLOUR}\" stroke-width=\"2\"/>",
        num(x - 3.9),
        num(y + 3.9),
        num(x + 3.9),
        num(y - 3.9),
        x = num(x),
        y = num(y)
    )
}

/// Each target shown: filled, hollow grey if visited (by `visits`, those before the panel),
/// or with [`left_out_mark`] (and why, as its tooltip) if `left_out` names it and it is not
/// visited; and its id.
fn draw_targets(
    svg: &mut String,
    visits: &[&Visit],
    world: &WorldAt,
    frame: &Frame,
    left_out: &BTreeMap<u32, String>,
) {
    for (id, position, is_visited) in shown_targets(visits, world) {
        let (x, y) = frame.px(position);
        if let Some(reason) = left_out.get(&id).filter(|_| !is_visited) {
            let _ = writeln!(
                svg,
                "<g class=\"target left-out\" data-target=\"{id}\"><title>target {id} left \
                 out: {}</title>\n{}</g>\n<text x=\"{}\" y=\"{}\" font-size=\"11\" \
                 fill=\"{TARGET_COLOUR}\">{id}</text>",
                xml_escape(reason),
                left_out_mark(x, y),
                num(x + TARGET_LABEL_DX),
                num(y + 12.0)
            );
            continue;
        }
        let (class, fill, stroke) = if is_visited {
            ("target visited", "none", "#8c8c8c")
        } else {
            ("target", TARGET_COLOUR, TARGET_COLOUR)
        };
        let _ = writeln!(
            svg,
            "<circle class=\"{class}\" data-target=\"{id}\" cx=\"{}\" cy=\"{}\" r=\"5\" \
             fill=\"{fill}\" stroke=\"{stroke}\" stroke-width=\"1.5\"/>\n<text x=\"{}\" y=\"{}\" \
             font-size=\"11\" fill=\"{stroke}\">{id}</text>",
            num(x),
            num(y),
            num(x + TARGET_LABEL_DX),
            num(y + 12.0)
        );
    }
}

/// How far right of its target a target's id is written: clear of a vehicle's square on the
/// target (half its side and half its edge) by 1.5 px.
const TARGET_LABEL_DX: f64 = VEHICLE_HALF_SIDE + VEHICLE_EDGE / 2.0 + 1.5;

/// Half the side of a vehicle's square, in pixels, and the width of its edge: the square's
/// inside (half a side less half the edge) clears a target's mark (radius 5, edge 1.5), so
/// that a target under a vehicle still shows.
const VEHICLE_HALF_SIDE: f64 = 8.0;
const VEHICLE_EDGE: f64 = 2.5;

/// Each vehicle's flight by `time`, in its colour.
fn draw_flights(
    svg: &mut String,
    report: &MissionReport,
    colours: &BTreeMap<u32, &'static str>,
    frame: &Frame,
    time: f64,
) {
    for trajectory in &report.trajectories {
        let colour = vehicle_colour(colours, trajectory.vehicle);
        let flown = flown_until(&trajectory.points, time);
        // The flight, cut where a `VehicleMoved` event put the vehicle elsewhere (two
        // recorded points of the same time); each such jump is drawn thin and dotted.
        let mut piece_start = 0;
        for k in 1..=flown.len() {
            let jump = k < flown.len() && is_jump(&trajectory.points, k);
            if k == flown.len() || jump {
                if k - piece_start >= 2 {
                    let _ = writeln!(
                        svg,
                        "<polyline class=\"flown\" data-vehicle=\"{}\" points=\"{}\" \
                         fill=\"none\" stroke=\"{colour}\" stroke-width=\"2.5\" \
                         stroke-linejoin=\"round\"/>",
                        trajectory.vehicle,
                        frame.points(&flown[piece_start..k])
                    );
                }
                piece_start = k;
            }
            if jump {
                let _ = writeln!(
                    svg,
                    "<polyline class=\"moved\" data-vehicle=\"{}\" points=\"{}\" fill=\"none\" \
                     stroke=\"{colour}\" stroke-width=\"1.5\" {MOVED_DASH}/>",
                    trajectory.vehicle,
                    frame.points(&flown[k - 1..=k])
                );
            }
        }
    }
}

/// Where each vehicle is at `time`: a hollow square, or a cross where it was lost; and its
/// name.
fn draw_vehicle_marks(
    svg: &mut String,
    report: &MissionReport,
    colours: &BTreeMap<u32, &'static str>,
    frame: &Frame,
    time: f64,
) {
    let lost: BTreeSet<u32> = report
        .lost
        .iter()
        .filter(|l| l.time <= time)
        .map(|l| l.vehicle)
        .collect();
    for trajectory in &report.trajectories {
        let colour = vehicle_colour(colours, trajectory.vehicle);
        let Some(&last) = flown_until(&trajectory.points, time).last() else {
            continue;
        };
        let (x, y) = frame.px(last);
        if lost.contains(&trajectory.vehicle) {
            let _ = writeln!(
                svg,
                "<path class=\"lost\" data-vehicle=\"{}\" d=\"M{} {} L{} {} M{} {} L{} {}\" \
                 stroke=\"{colour}\" stroke-width=\"3\"/>",
                trajectory.vehicle,
                num(x - 7.0),
                num(y - 7.0),
                num(x + 7.0),
                num(y + 7.0),
                num(x - 7.0),
                num(y + 7.0),
                num(x + 7.0),
                num(y - 7.0)
            );
        } else {
            let _ = writeln!(
                svg,
                "<rect class=\"vehicle\" data-vehicle=\"{}\" x=\"{}\" y=\"{}\" width=\"{side}\" \
                 height=\"{side}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"{}\"/>",
                trajectory.vehicle,
                num(x - VEHICLE_HALF_SIDE),
                num(y - VEHICLE_HALF_SIDE),
                num(VEHICLE_EDGE),
                side = num(2.0 * VEHICLE_HALF_SIDE)
            );
        }
        let _ = writeln!(
            svg,
            "<text x=\"{}\" y=\"{}\" font-size=\"11\" font-weight=\"bold\" fill=\"{colour}\" {HALO}>V{}\
             </text>",
            num(x + VEHICLE_HALF_SIDE + 3.0),
            num(y - VEHICLE_HALF_SIDE - 1.0),
            trajectory.vehicle
        );
    }
}

/// The dash of a jump by a `VehicleMoved` event, in the panels and their legend.
const MOVED_DASH: &str = "stroke-dasharray=\"1 4\" stroke-linecap=\"round\"";

/// Whether recorded points `k - 1` and `k` of a trajectory are a jump: the same time, two
/// places (a `VehicleMoved` event), not a flight.
fn is_jump(points: &[(f64, Position)], k: usize) -> bool {
    matches!((points.get(k - 1), points.get(k)), (Some(a), Some(b)) if a.0 == b.0 && a.1 != b.1)
}

/// The points flown by `time`, ending where the vehicle is at `time` (straight flight between
/// recorded points).
fn flown_until(points: &[(f64, Position)], time: f64) -> Vec<Position> {
    let mut flown: Vec<Position> = points
        .iter()
        .take_while(|(t, _)| *t <= time)
        .map(|&(_, p)| p)
        .collect();
    let done = flown.len();
    if done > 0
        && let (Some(&(t0, p0)), Some(&(t1, p1))) = (points.get(done - 1), points.get(done))
        && t1 > t0
    {
        let share = (time - t0) / (t1 - t0);
        if share > 0.0 {
            flown.push(Position(
                p0.0 + (p1.0 - p0.0) * share,
                p0.1 + (p1.1 - p0.1) * share,
            ));
        }
    }
    flown
}

/// A symbol of the legend.
enum Symbol {
    /// A line of this colour: solid (a flight), dashed (a plan) or thin and finely dashed (a
    /// nominal path).
    Line(&'static str, Stroke),
    /// A target marker, filled or hollow.
    Dot(bool),
    /// The mark of a target left out.
    LeftOut,
    /// The cross of a lost vehicle.
    Cross,
    /// A rectangle with these paint attributes.
    Swatch(String),
    /// A risk SAM site's swatch: a rectangle with these paint attributes under the hatch.
    Hatched(String),
}

/// How a legend's line is drawn.
#[derive(Clone, Copy)]
enum Stroke {
    Solid,
    Dashed,
    Fine,
    /// A jump by a `VehicleMoved` event.
    Moved,
}

impl Symbol {
    /// The symbol's SVG, its left end at `x`, centred on `y`.
    fn svg(&self, x: f64, y: f64) -> String {
        match self {
            Symbol::Line(colour, stroke) => format!(
                "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"{colour}\" {}/>",
                num(x),
                num(x + 22.0),
                match stroke {
                    Stroke::Solid => "stroke-width=\"2.5\"".to_owned(),
                    Stroke::Dashed => "stroke-width=\"2.5\" stroke-dasharray=\"6 4\"".to_owned(),
                    Stroke::Fine => "stroke-width=\"1\" stroke-dasharray=\"3 3\"".to_owned(),
                    Stroke::Moved => format!("stroke-width=\"1.5\" {MOVED_DASH}"),
                },
                y = num(y)
            ),
            Symbol::Dot(filled) => format!(
                "<circle cx=\"{}\" cy=\"{}\" r=\"5\" {}/>",
                num(x + 11.0),
                num(y),
                if *filled {
                    "fill=\"#222\""
                } else {
                    "fill=\"none\" stroke=\"#8c8c8c\" stroke-width=\"1.5\""
                }
            ),
            Symbol::LeftOut => left_out_mark(x + 11.0, y),
            Symbol::Cross => format!(
                "<path d=\"M{} {} L{} {} M{} {} L{} {}\" stroke=\"#444\" stroke-width=\"3\"/>",
                num(x + 5.0),
                num(y - 6.0),
                num(x + 17.0),
                num(y + 6.0),
                num(x + 5.0),
                num(y + 6.0),
                num(x + 17.0),
                num(y - 6.0)
            ),
            Symbol::Swatch(paint) => format!(
                "<rect x=\"{}\" y=\"{}\" width=\"22\" height=\"12\" {paint}/>",
                num(x),
                num(y - 6.0)
            ),
            Symbol::Hatched(paint) => format!(
                "<rect x=\"{x}\" y=\"{y}\" width=\"22\" height=\"12\" {paint}/>\n<rect \
                 x=\"{x}\" y=\"{y}\" width=\"22\" height=\"12\" {RISK_HATCH}/>",
                x = num(x),
                y = num(y - 6.0)
            ),
        }
    }
}

/// What of the plans a legend keys (with a legend of only what is drawn, [`Drawn`] has the
/// last word).
struct Planned {
    /// The panel draws planned routes (it is a replan's).
    routes: bool,
    /// It draws nominal paths under them.
    nominal: bool,
    /// Some panel of the run marks a target left out ([`leaves_targets_out`]): the full
    /// legend keys the mark on every panel of such a run, and only of such a run.
    left_out: bool,
}

/// The legend's rows: each vehicle; the planned routes and the nominal paths if drawn; the
/// markers; and each kind of area the scenario has, an uncertain kind with its lightest and
/// darkest shade.
fn legend_entries(
    scenario: &Scenario,
    colours: &BTreeMap<u32, &'static str>,
    planned: Planned,
    drawn: Option<&Drawn>,
) -> Vec<(Symbol, String)> {
    let mut entries: Vec<(Symbol, String)> = colours
        .iter()
        .map(|(&id, &colour)| {
            let flown = drawn.is_none_or(|d| d.flown.contains(&id));
            (
                Symbol::Line(colour, Stroke::Solid),
                if flown {
                    format!("vehicle {id}, flown")
                } else {
                    format!("vehicle {id}")
                },
            )
        })
        .collect();
    if planned.routes {
        entries.push((
            Symbol::Line("#444", Stroke::Dashed),
            "planned route (1, 2, ...)".to_owned(),
        ));
    }
    if planned.nominal {
        entries.push((
            Symbol::Line(NOMINAL_GREY, Stroke::Fine),
            "nominal path, same order".to_owned(),
        ));
    }
    let moved = scenario
        .events
        .iter()
        .any(|e| matches!(e.event, Event::VehicleMoved { .. }));
    if moved && drawn.is_none_or(|d| d.jump) {
        entries.push((
            Symbol::Line("#444", Stroke::Moved),
            "moved by an event".to_owned(),
        ));
    }
    entries.push((Symbol::Dot(true), "target".to_owned()));
    if drawn.is_none_or(|d| d.visit) {
        entries.push((Symbol::Dot(false), "visited target".to_owned()));
    }
    if planned.left_out && drawn.is_none_or(|d| d.left_out) {
        entries.push((Symbol::LeftOut, "target left out".to_owned()));
    }
    if drawn.is_none_or(|d| d.loss) {
        entries.push((Symbol::Cross, "vehicle lost".to_owned()));
    }
    entries.push((
        Symbol::Swatch("fill=\"#9a9a9a\" stroke=\"#333\"".to_owned()),
        "obstacle".to_owned(),
    ));
    if scenario.sam_sites.iter().any(|s| s.is_no_fly()) {
        entries.push((
            Symbol::Swatch("fill=\"#d62728\" fill-opacity=\"0.8\"".to_owned()),
            "SAM site, no-fly".to_owned(),
        ));
    }
    // The lightest and the darkest shade of each kind of uncertain area, with its sigma.
    let strongest = strongest_sigma(scenario);
    let sigmas = scenario.uncertainty_regions.iter().map(|r| r.sigma);
    for sigma in shade_range(sigmas) {
        entries.push((
            Symbol::Swatch(region_paint(sigma_opacity(sigma, strongest))),
            format!("uncertain region, \u{3c3}={}", tick_label(sigma)),
        ));
    }
    for sigma in shade_range(risk_sigmas(scenario)) {
        entries.push((
            Symbol::Hatched(risk_paint(sigma_opacity(sigma, strongest))),
            format!("SAM site, risk, \u{3c3}={}", tick_label(sigma)),
        ));
    }
    entries
}

/// What a panel at some time draws of the marks that come and go: for a legend of only
/// those ([`PanelOptions::legend_of_what_is_drawn`]).
struct Drawn {
    /// The vehicles that have flown a leg.
    flown: BTreeSet<u32>,
    /// Whether any target has been visited.
    visit: bool,
    /// Whether any vehicle has been lost.
    loss: bool,
    /// Whether any vehicle has been moved by an event.
    jump: bool,
    /// Whether a target shown is marked left out ([`marked_left_out`]).
    left_out: bool,
}

impl Drawn {
    /// What a panel at `time` draws, after `visits`, of which `marked` ([`marked_left_out`])
    /// with the left-out mark.
    fn at(report: &MissionReport, time: f64, visits: &[&Visit], marked: &[(u32, &str)]) -> Drawn {
        Drawn {
            left_out: !marked.is_empty(),
            flown: report
                .trajectories
                .iter()
                .filter(|t| flown_until(&t.points, time).len() >= 2)
                .map(|t| t.vehicle)
                .collect(),
            visit: !visits.is_empty(),
            loss: report.lost.iter().any(|l| l.time <= time),
            jump: report.trajectories.iter().any(|t| {
                (1..t.points.len()).any(|k| t.points[k].0 <= time && is_jump(&t.points, k))
            }),
        }
    }
}

fn draw_legend(svg: &mut String, entries: &[(Symbol, String)], frame: &Frame) {
    let x = frame.width + 4.0;
    for (row, (symbol, label)) in entries.iter().enumerate() {
        let y = frame.top + 8.0 + 20.0 * row as f64;
        let _ = writeln!(
            svg,
            "{}\n<text x=\"{}\" y=\"{}\" font-size=\"12\">{}</text>",
            symbol.svg(x, y),
            num(x + 30.0),
            num(y + 4.0),
            xml_escape(label)
        );
    }
    // The scale bar: a round length of the world, at most 80 px.
    let length = scale_bar_length(frame.scale);
    let (y, end) = (
        frame.top + 8.0 + 20.0 * entries.len() as f64,
        x + length * frame.scale,
    );
    let _ = writeln!(
        svg,
        "<path class=\"scale\" d=\"M{x0} {top} V{bottom} H{end} V{top}\" fill=\"none\" \
         stroke=\"#333\" stroke-width=\"1.5\"/>\n<text x=\"{}\" y=\"{}\" \
         font-size=\"12\">{} m</text>",
        num(end + 8.0),
        num(y + 4.0),
        tick_label(length),
        x0 = num(x),
        top = num(y - 4.0),
        bottom = num(y + 3.0),
        end = num(end),
    );
}

/// The longest round length (1, 2 or 5 times a power of ten) of at most 80 px at `scale` px
/// a metre.
fn scale_bar_length(scale: f64) -> f64 {
    let most = 80.0 / scale;
    let power = 10f64.powf(most.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * power)
        .find(|&length| length <= most)
        .unwrap_or(power)
}

/// The smallest and the largest of `sigmas` (finite ones), or the one value if they are all
/// the same; nothing for none.
fn shade_range(sigmas: impl Iterator<Item = f64>) -> Vec<f64> {
    let (low, high) = sigmas
        .filter(|s| s.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), s| {
            (low.min(s), high.max(s))
        });
    if low > high {
        Vec::new()
    } else if tick_label(low) == tick_label(high) {
        vec![high]
    } else {
        vec![low, high]
    }
}

/// Where to write the label of a region (an uncertainty region's sigma, say) so that it can
/// be read: the centre of a label `half_width` either side of the spot (world units), inside
/// `region` and outside every polygon of `keep_out` (obstacles, no-fly sites: whatever is
/// drawn over the region). Among the centres of a 24 x 24 grid over the region's bounding box
/// that are inside the region and clear of `keep_out`, those whose label's two ends and
/// centre lie farthest inside (within a tenth of the most room; for a label that fits
/// nowhere, the one where it sticks out least), and of those the one nearest the mean of the
/// region's vertices. When there is none (the region is covered, or not a valid polygon), the
/// mean of its vertices.
///
/// ```
/// use uavplan_mission::{Position, label_spot};
///
/// // A 10 x 2 strip with an obstacle over its left half: the label goes in the right half.
/// let strip = [Position(0.0, 0.0), Position(10.0, 0.0), Position(10.0, 2.0), Position(0.0, 2.0)];
/// let obstacle = [Position(-1.0, -1.0), Position(5.0, -1.0), Position(5.0, 3.0), Position(-1.0, 3.0)];
/// let Position(x, y) = label_spot(&strip, &[&obstacle[..]], 1.5);
/// assert!(x > 6.5 && x < 8.5 && (y - 1.0).abs() < 0.1);
/// ```
pub fn label_spot(region: &[Position], keep_out: &[&[Position]], half_width: f64) -> Position {
    const CELLS: usize = 24;
    let fallback = centroid(region).unwrap_or(Position(0.0, 0.0));
    let polygon = |vertices: &[Position]| {
        uavplan_geom::Polygon::new(vertices.iter().map(Position::point).collect()).ok()
    };
    let Some(area) = polygon(region) else {
        return fallback;
    };
    let others: Vec<uavplan_geom::Polygon> = keep_out.iter().filter_map(|v| polygon(v)).collect();
    // How far q lies inside the region and clear of the others; negative where it is not.
    let room = |q: uavplan_geom::Point| {
        others
            .iter()
            .map(|o| o.signed_distance(q))
            .fold(-area.signed_distance(q), f64::min)
    };
    let aabb = area.aabb();
    let (width, height) = (aabb.max.x - aabb.min.x, aabb.max.y - aabb.min.y);
    let half = uavplan_geom::Point::new(half_width.max(0.0), 0.0).coords;
    // Each free grid point with its label's room.
    let mut spots: Vec<(f64, uavplan_geom::Point)> = Vec::new();
    for i in 0..CELLS {
        for j in 0..CELLS {
            let p = uavplan_geom::Point::new(
                aabb.min.x + width * (i as f64 + 0.5) / CELLS as f64,
                aabb.min.y + height * (j as f64 + 0.5) / CELLS as f64,
            );
            let centre = room(p);
            if centre > 0.0 {
                spots.push((room(p - half).min(centre).min(room(p + half)), p));
            }
        }
    }
    let Some(most) = spots.iter().map(|s| s.0).reduce(f64::max) else {
        return fallback;
    };
    // Rooms within a tenth of the most are as good: of those, the spot nearest the vertex
    // mean, so that a label stays central where the region allows (a label that fits
    // nowhere takes the spot where it sticks out least).
    let good = if most > 0.0 { 0.9 * most } else { most };
    let mean = fallback.point();
    let nearest = spots
        .iter()
        .filter(|s| s.0 >= good)
        .map(|s| ((s.1.x - mean.x).hypot(s.1.y - mean.y), s.1))
        .reduce(|a, b| if b.0 < a.0 { b } else { a });
    nearest.map_or(fallback, |(_, p)| Position(p.x, p.y))
}

/// The mean of a polygon's vertices (inside for the convex regions people draw).
fn centroid(vertices: &[Position]) -> Option<Position> {
    if vertices.is_empty() {
        return None;
    }
    let n = vertices.len() as f64;
    let (x, y) = vertices
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p.0, y + p.1));
    Some(Position(x / n, y / n))
}

/// Starts an SVG document of `width` by `height` pixels (its `<svg>` element, left open).
fn open_svg(svg: &mut String, width: f64, height: f64) {
    let _ = writeln!(
        svg,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" \
         font-family=\"sans-serif\">",
        num(width),
        num(height),
        num(width),
        num(height)
    );
}

/// A coordinate with two decimals (never `-0.00`; a non-finite value as 0).
fn num(value: f64) -> String {
    if !value.is_finite() {
        return "0".to_owned();
    }
    let text = format!("{value:.2}");
    if text == "-0.00" {
        "0.00".to_owned()
    } else {
        text
    }
}

/// A value for a label: at most three decimals, without trailing zeros.
fn tick_label(value: f64) -> String {
    let text = num_with(value, 3);
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text {
        "" | "-0" => "0".to_owned(),
        text => text.to_owned(),
    }
}

fn num_with(value: f64, decimals: usize) -> String {
    if value.is_finite() {
        format!("{value:.decimals$}")
    } else {
        "0".to_owned()
    }
}

/// Text safe inside an SVG element or attribute: the five XML specials escaped, and each
/// character XML 1.0 does not allow at all (the control characters but tab, line feed and
/// carriage return, and U+FFFE and U+FFFF; a scenario named "a\u{1}b" made every picture
/// of it unreadable) replaced by U+FFFD.
pub fn xml_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\t' | '\n' | '\r' => out.push(c),
            c if c.is_control() && u32::from(c) < 0x20 => out.push('\u{fffd}'),
            '\u{fffe}' | '\u{ffff}' => out.push('\u{fffd}'),
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{
        Frame, LEFT_OUT_COLOUR, MARGIN, MIN_BAR, NOTE_CHARACTERS, PanelOptions, TITLE_ROOM,
        centroid, duration_label, label_half_width, label_spot, left_out_note, log_decades, num,
        scale_bar_length, share_label, timing_svg, trajectory_svg, trajectory_svg_with, xml_escape,
    };
    use crate::{
        Assigner, MissionOptions, MissionReport, MissionState, Position, ReplanSeconds, Scenario,
        run_mission,
    };

    /// Two vehicles (the second slow, so that the first gets both targets), two targets
    /// beyond an obstacle, every kind of area; vehicle 2 is lost at t=10 and an obstacle pops
    /// up at t=30.
    const SCENARIO: &str = r#"(
      name: "picture test",
      world: (min: (0.0, 0.0), max: (100.0, 100.0)),
      vehicles: [
        (id: 1, position: (10.0, 5.0), speed: 1.0),
        (id: 2, position: (90.0, 5.0), speed: 0.1),
      ],
      targets: [
        (id: 1, position: (50.0, 80.0), value: 100.0),
        (id: 2, position: (20.0, 90.0), value: 100.0),
      ],
      obstacles: [(id: 1, vertices: [(20.0, 20.0), (60.0, 20.0), (60.0, 40.0), (20.0, 40.0)])],
      uncertainty_regions: [
        (id: 1, vertices: [(70.0, 50.0), (90.0, 50.0), (90.0, 70.0), (70.0, 70.0)], sigma: 0.5),
      ],
      sam_sites: [
        (id: 7, position: (85.0, 90.0), radius: 5.0),
        (id: 8, position: (10.0, 60.0), radius: 4.0, risk: Risk(sigma: 0.4)),
      ],
      events: [
        (time: 10.0, event: VehicleLost(2)),
        (time: 30.0, event: PopUpObstacle((id: 9, vertices: [(70.0, 75.0), (80.0, 75.0), (80.0, 85.0)]))),
      ],
    )"#;

    fn run(text: &str) -> (Scenario, MissionReport) {
        run_with(text, None)
    }

    fn run_with(text: &str, alpha: Option<f64>) -> (Scenario, MissionReport) {
        let scenario = Scenario::from_ron_str(text, "picture.ron").unwrap();
        let options = MissionOptions {
            alpha,
            ..MissionOptions::default()
        };
        let report = run_mission(&scenario, &options).unwrap();
        (scenario, report)
    }

    /// The value of attribute `name` in the first tag of `svg` that contains `marker`.
    fn attribute<'a>(svg: &'a str, marker: &str, name: &str) -> &'a str {
        let at = svg.find(marker).unwrap_or_else(|| panic!("no {marker}"));
        let tag = &svg[svg[..at].rfind('<').unwrap_or(0)..];
        let tag = &tag[..tag.find('>').unwrap()];
        let key = format!(" {name}=\"");
        let start = tag
            .find(&key)
            .unwrap_or_else(|| panic!("no {name} in {tag}"))
            + key.len();
        &tag[start..start + tag[start..].find('"').unwrap()]
    }

    /// Checks that every element is closed in order, and returns the element names seen.
    fn assert_well_formed(svg: &str) -> Vec<String> {
        assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(120)]);
        assert!(svg.trim_end().ends_with("</svg>"));
        let mut open: Vec<String> = Vec::new();
        let mut names = Vec::new();
        let mut rest = svg;
        while let Some(start) = rest.find('<') {
            let end = start + rest[start..].find('>').expect("every tag is closed by >");
            let tag = &rest[start + 1..end];
            assert!(!tag.contains('<'), "a `<` inside a tag: {tag}");
            if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(open.pop().as_deref(), Some(name), "mismatched </{name}>");
            } else {
                let name = tag.split_whitespace().next().unwrap().trim_end_matches('/');
                names.push(name.to_owned());
                if !tag.ends_with('/') {
                    open.push(name.to_owned());
                }
            }
            let text = &rest[end + 1
                ..rest[end + 1..]
                    .find('<')
                    .map_or(rest.len(), |n| end + 1 + n)];
            assert!(
                !text.contains('>') && !text.contains('&') || entities_only(text),
                "{text}"
            );
            rest = &rest[end + 1..];
        }
        assert!(open.is_empty(), "unclosed: {open:?}");
        assert_eq!(names.iter().filter(|n| *n == "svg").count(), 1);
        names
    }

    /// Whether every `&` of `text` starts an entity.
    fn entities_only(text: &str) -> bool {
        text.match_indices('&').all(|(i, _)| {
            let tail = &text[i..];
            ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;", "&#"]
                .iter()
                .any(|e| tail.starts_with(e))
        }) && !text.contains('>')
    }

    /// Vehicle 7's route was black, beside targets drawn in near-black: every vehicle's
    /// colour is now far from the targets' (by more than a fifth of the RGB cube's diagonal).
    #[test]
    fn no_vehicle_is_drawn_in_the_targets_colour() {
        let rgb = |hex: &str| -> [f64; 3] {
            let channel =
                |k: usize| f64::from(u8::from_str_radix(&hex[1 + 2 * k..3 + 2 * k], 16).unwrap());
            [channel(0), channel(1), channel(2)]
        };
        let target = rgb(super::TARGET_COLOUR);
        for colour in super::PALETTE {
            let c = rgb(colour);
            let distance = (0..3)
                .map(|k| (c[k] - target[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(
                distance > 0.2 * 255.0 * 3f64.sqrt(),
                "{colour} is {distance:.0} from the targets'"
            );
        }
    }

    #[test]
    fn every_panel_and_the_timing_plot_are_well_formed() {
        let (scenario, report) = run(SCENARIO);
        for k in 0..report.replans.len() {
            assert_well_formed(&trajectory_svg(&scenario, &report, Some(k)));
        }
        let end = assert_well_formed(&trajectory_svg(&scenario, &report, None));
        assert!(end.iter().any(|n| n == "polyline"));
        let timing = assert_well_formed(&timing_svg(&report));
        assert_eq!(
            timing.iter().filter(|n| *n == "rect").count(),
            // Background, four phases per replan, four legend swatches.
            1 + 4 * report.replans.len() + 4
        );
    }

    #[test]
    fn the_first_replan_shows_the_planned_route_numbered() {
        let (scenario, report) = run(SCENARIO);
        let svg = trajectory_svg(&scenario, &report, Some(0));
        let route = &report.replans[0].routes[0];
        assert_eq!(route.vehicle, 1);
        assert_eq!(route.targets.len(), 2, "{route:?}");
        let points = Frame::new(&scenario, TITLE_ROOM).points(&route.waypoints);
        assert!(
            svg.contains(&format!(
                "<polyline class=\"route\" data-vehicle=\"1\" points=\"{points}\""
            )),
            "{svg}"
        );
        // The world is 100 m on 560 px: target 1 at (50, 80) is at pixel (304, 160).
        assert!(points.contains("304.00,160.00"), "{points}");
        assert!(svg.contains(">1</text>") && svg.contains(">2</text>"));
        assert!(svg.contains("replan 0 at t = 0.0 s (start)"));
        // The end of the mission plans nothing.
        let end = trajectory_svg(&scenario, &report, None);
        assert!(!end.contains("class=\"route\""));
        assert!(end.contains("end of mission"));
    }

    /// Every panel has a scale bar under its legend: a round length of at most 80 px.
    #[test]
    fn panels_have_a_scale_bar() {
        // 100 m on 560 px is 5.6 px a metre: 10 m is 56 px, 20 m would be 112.
        assert_eq!(scale_bar_length(5.6), 10.0);
        assert_eq!(scale_bar_length(0.056), 1000.0);
        assert_eq!(scale_bar_length(0.02), 2000.0);
        assert_eq!(scale_bar_length(30.0), 2.0);
        assert_eq!(scale_bar_length(1000.0), 0.05);
        let (scenario, report) = run(SCENARIO);
        let svg = trajectory_svg(&scenario, &report, Some(0));
        assert!(svg.contains("class=\"scale\""), "{svg}");
        assert!(svg.contains(">10 m</text>"));
        let d = attribute(&svg, "class=\"scale\"", "d");
        let numbers: Vec<f64> = d
            .split(|c: char| !(c.is_ascii_digit() || c == '.'))
            .filter_map(|n| n.parse().ok())
            .collect();
        // M x top V bottom H end V top: the bar is end - x = 56 px long.
        assert!((numbers[3] - numbers[0] - 56.0).abs() < 1e-9, "{d}");
    }

    /// A `VehicleMoved` event is a jump, drawn thin and dotted, not a flight: the vehicle
    /// flew from (10, 10) towards (10, 90) for 20 s, to (10, 30), and was put at (60, 30). The
    /// trajectory had no point where it was (it drew a flight from the start to (60, 30)).
    #[test]
    fn a_moved_vehicle_jumps() {
        let (scenario, report) = run(r#"(
          name: "moved",
          world: (min: (0.0, 0.0), max: (100.0, 100.0)),
          vehicles: [(id: 1, position: (10.0, 10.0), speed: 1.0)],
          targets: [(id: 1, position: (10.0, 90.0), value: 100.0)],
          events: [(time: 20.0, event: VehicleMoved(id: 1, position: (60.0, 30.0)))],
        )"#);
        let points = &report.trajectories[0].points;
        let at_20: Vec<Position> = points
            .iter()
            .filter(|(t, _)| *t == 20.0)
            .map(|&(_, p)| p)
            .collect();
        assert_eq!(at_20, [Position(10.0, 30.0), Position(60.0, 30.0)]);
        let frame = Frame::new(&scenario, TITLE_ROOM);
        let end = trajectory_svg(&scenario, &report, None);
        let polylines = |class: &str| -> Vec<String> {
            end.lines()
                .filter(|l| l.starts_with(&format!("<polyline class=\"{class}\"")))
                .map(|l| attribute(l, "<polyline", "points").to_owned())
                .collect()
        };
        let jump = frame.points(&[Position(10.0, 30.0), Position(60.0, 30.0)]);
        assert_eq!(polylines("moved"), [jump]);
        let flown = polylines("flown");
        assert_eq!(flown.len(), 2, "{flown:?}");
        assert!(flown[0].ends_with(&frame.points(&[Position(10.0, 30.0)])));
        assert!(flown[1].starts_with(&frame.points(&[Position(60.0, 30.0)])));
        assert!(end.contains("moved by an event"));
        // Before the move no jump is drawn, nor keyed in a legend of what is drawn.
        let options = PanelOptions {
            heading: true,
            legend_of_what_is_drawn: true,
        };
        let start = trajectory_svg_with(&scenario, &report, Some(0), options);
        assert!(!start.contains("class=\"moved\"") && !start.contains("moved by an event"));
    }

    /// A target visited, then moved under its id, is drawn visited where it was and live
    /// where it went (the new one was drawn as visited, the first visit not at all).
    #[test]
    fn a_target_visited_then_moved_shows_both_lives() {
        let (scenario, report) = run(r#"(
          name: "visited then moved",
          world: (min: (0.0, 0.0), max: (100.0, 100.0)),
          vehicles: [(id: 1, position: (10.0, 10.0), speed: 1.0)],
          targets: [(id: 2, position: (10.0, 30.0), value: 100.0)],
          events: [
            (time: 40.0, event: RemoveTarget(2)),
            (time: 40.0, event: PopUpTarget((id: 2, position: (60.0, 30.0), value: 100.0))),
          ],
        )"#);
        let visits: Vec<(u32, f64)> = report.visited.iter().map(|v| (v.target, v.time)).collect();
        assert_eq!(visits, [(2, 20.0), (2, 90.0)]);
        let circles = |svg: &str| -> Vec<(String, String)> {
            svg.lines()
                .filter(|l| l.starts_with("<circle class=\"target"))
                .map(|l| {
                    let class = l.split('"').nth(1).unwrap().to_owned();
                    (class, attribute(l, "<circle", "cx").to_owned())
                })
                .collect()
        };
        let frame = Frame::new(&scenario, TITLE_ROOM);
        let x = |p: f64| num(frame.px(Position(p, 30.0)).0);
        let moved = trajectory_svg(&scenario, &report, Some(1));
        assert_eq!(report.replans[1].time, 40.0);
        assert_eq!(
            circles(&moved),
            [
                ("target visited".to_owned(), x(10.0)),
                ("target".to_owned(), x(60.0))
            ]
        );
        assert_eq!(
            circles(&trajectory_svg(&scenario, &report, None)),
            [
                ("target visited".to_owned(), x(10.0)),
                ("target visited".to_owned(), x(60.0))
            ]
        );
    }

    #[test]
    fn areas_are_drawn_within_the_world() {
        let (scenario, report) = run(SCENARIO);
        let svg = trajectory_svg(&scenario, &report, None);
        let open = svg
            .find("<g class=\"areas\" clip-path=\"url(#world-clip)\">")
            .unwrap();
        let close = open + svg[open..].find("</g>").unwrap();
        assert!(svg.find("<clipPath id=\"world-clip\">").unwrap() < open);
        let obstacles: Vec<usize> = svg
            .match_indices("class=\"obstacle\"")
            .map(|m| m.0)
            .collect();
        assert!(!obstacles.is_empty());
        assert!(obstacles.iter().all(|&at| open < at && at < close));
    }

    #[test]
    fn obstacles_targets_and_losses_follow_the_panel_time() {
        let (scenario, report) = run(SCENARIO);
        let times: Vec<f64> = report.replans.iter().map(|r| r.time).collect();
        assert_eq!(times, [0.0, 10.0, 30.0]);
        let start = trajectory_svg(&scenario, &report, Some(0));
        let lost = trajectory_svg(&scenario, &report, Some(1));
        let popped = trajectory_svg(&scenario, &report, Some(2));
        let end = trajectory_svg(&scenario, &report, None);
        let obstacles = |svg: &str| svg.matches("class=\"obstacle\"").count();
        assert_eq!(
            [&start, &lost, &popped, &end].map(|s| obstacles(s)),
            [1, 1, 2, 2]
        );
        let crosses = |svg: &str| svg.matches("class=\"lost\" data-vehicle=\"2\"").count();
        assert_eq!([&start, &lost, &end].map(|s| crosses(s)), [0, 1, 1]);
        // Vehicle 1 visits both targets by the end: hollow there, filled at the start.
        assert_eq!(report.visited.len(), 2, "{report:?}");
        assert_eq!(start.matches("class=\"target visited\"").count(), 0);
        assert_eq!(end.matches("class=\"target visited\"").count(), 2);
        assert_eq!(end.matches("class=\"target\" ").count(), 0);
        // Every kind of area is drawn.
        for class in ["uncertainty", "sam-no-fly", "sam-risk", "world"] {
            assert!(start.contains(&format!("class=\"{class}\"")), "{class}");
        }
    }

    /// The phases' bars of replan group `group` of a timing plot: `(x, y, height)` each.
    fn phase_bars(group: &str) -> Vec<(f64, f64, f64)> {
        group
            .lines()
            .filter(|l| l.starts_with("<rect class=\"phase\""))
            .map(|l| {
                let value =
                    |name: &str| -> f64 { attribute(l, "class=\"phase\"", name).parse().unwrap() };
                (value("x"), value("y"), value("height"))
            })
            .collect()
    }

    /// The cost map's phases take microseconds and the assignment milliseconds: on the old
    /// linear stacked bar a 2 µs phase of a 20 ms replan was 0.02 px tall. Now each phase of
    /// each replan has a bar of its own, side by side, on a log axis: each well visible, in the
    /// order of the times, a phase of no time a stub; the total's line above the bars.
    #[test]
    fn every_phase_of_every_replan_has_a_visible_bar() {
        let (_, mut report) = run(SCENARIO);
        let seconds = [
            [2e-6, 5e-6, 0.02, 1e-5],
            [4e-5, 3e-6, 0.004, 0.0],
            [1e-4, 2e-5, 0.021, 7e-6],
        ];
        assert_eq!(report.replans.len(), seconds.len());
        for (replan, &[visibility, dijkstra, assignment, paths]) in
            report.replans.iter_mut().zip(&seconds)
        {
            replan.seconds = ReplanSeconds {
                visibility,
                dijkstra,
                assignment,
                paths,
            };
        }
        let svg = timing_svg(&report);
        assert_well_formed(&svg);
        let groups: Vec<&str> = svg
            .split("<g class=\"replan\">")
            .skip(1)
            .map(|group| &group[..group.find("</g>").unwrap()])
            .collect();
        assert_eq!(groups.len(), seconds.len());
        for (group, times) in groups.iter().zip(&seconds) {
            let bars = phase_bars(group);
            assert_eq!(bars.len(), 4, "{group}");
            for (k, (&(x, y, height), &time)) in bars.iter().zip(times).enumerate() {
                // A phase of microseconds stands 8 px or more; one of no time is a stub.
                if time > 0.0 {
                    assert!(height >= 8.0, "{time} s: {height} px\n{group}");
                } else {
                    assert_eq!(height, MIN_BAR);
                }
                // Side by side on one baseline, not stacked.
                assert!((y + height - (bars[0].1 + bars[0].2)).abs() < 0.01);
                if let Some(&(next_x, _, _)) = bars.get(k + 1) {
                    assert!(x + 10.0 <= next_x, "{x} and {next_x}");
                }
            }
            for (a, &time_a) in times.iter().enumerate() {
                for (b, &time_b) in times.iter().enumerate() {
                    if time_a < time_b {
                        assert!(bars[a].2 < bars[b].2, "{times:?}: {bars:?}");
                    }
                }
            }
            let total: f64 = times.iter().sum();
            let line: f64 = attribute(group, "line class=\"total\"", "y1")
                .parse()
                .unwrap();
            assert!(bars.iter().all(|&(_, y, _)| line < y), "{group}");
            assert!(group.contains(&format!(">{}</text>", duration_label(total))));
        }
        // Over the run: 45 ms of the 45.187 ms in the assignment.
        assert!(svg.contains(">45 ms in all, 99.6 %</text>"), "{svg}");
        assert!(
            svg.contains(">17 \u{b5}s in all, &lt; 0.1 %</text>"),
            "{svg}"
        );
        assert!(svg.contains(">a 2 px stub: 0 or under 1 \u{b5}s</text>"));
        assert!(svg.contains(">1 \u{b5}s</text>") && svg.contains(">100 ms</text>"));
        // Untimed, every bar is a stub, and the plot still draws.
        let untimed = timing_svg(&report.untimed());
        assert_well_formed(&untimed);
        let bars = phase_bars(&untimed);
        assert_eq!(bars.len(), 12);
        assert!(bars.iter().all(|&(_, _, height)| height == MIN_BAR));
        assert!(!untimed.contains("class=\"total\""));
    }

    /// Target 2 is walled in from the start and target 3's window closes before a vehicle
    /// can get there; at t=10 walls pop up round target 4, which vehicle 2 flew to.
    const LEFT_OUT: &str = r#"(
      name: "left out",
      world: (min: (0.0, 0.0), max: (100.0, 100.0)),
      vehicles: [
        (id: 1, position: (10.0, 5.0), speed: 1.0),
        (id: 2, position: (90.0, 5.0), speed: 1.0),
      ],
      targets: [
        (id: 1, position: (50.0, 80.0), value: 100.0),
        (id: 2, position: (80.0, 50.0), value: 100.0),
        (id: 3, position: (20.0, 60.0), value: 100.0, window: (open: 0.0, close: 5.0)),
        (id: 4, position: (60.0, 40.0), value: 100.0),
      ],
      obstacles: [
        (id: 1, vertices: [(70.0, 40.0), (90.0, 40.0), (90.0, 43.0), (70.0, 43.0)]),
        (id: 2, vertices: [(70.0, 57.0), (90.0, 57.0), (90.0, 60.0), (70.0, 60.0)]),
        (id: 3, vertices: [(70.0, 40.0), (73.0, 40.0), (73.0, 60.0), (70.0, 60.0)]),
        (id: 4, vertices: [(87.0, 40.0), (90.0, 40.0), (90.0, 60.0), (87.0, 60.0)]),
      ],
      events: [
        (time: 10.0, event: PopUpObstacle((id: 5, vertices: [(50.0, 30.0), (70.0, 30.0), (70.0, 33.0), (50.0, 33.0)]))),
        (time: 10.0, event: PopUpObstacle((id: 6, vertices: [(50.0, 47.0), (70.0, 47.0), (70.0, 50.0), (50.0, 50.0)]))),
        (time: 10.0, event: PopUpObstacle((id: 7, vertices: [(50.0, 30.0), (53.0, 30.0), (53.0, 50.0), (50.0, 50.0)]))),
        (time: 10.0, event: PopUpObstacle((id: 8, vertices: [(67.0, 30.0), (70.0, 30.0), (70.0, 50.0), (67.0, 50.0)]))),
      ],
    )"#;

    /// The ids of the targets of `svg` drawn with the mark `<tag class="CLASS"`.
    fn targets_drawn(svg: &str, tag_and_class: &str) -> Vec<u32> {
        let marker = format!("{tag_and_class} data-target=\"");
        svg.match_indices(&marker)
            .map(|(at, _)| {
                let id = &svg[at + marker.len()..];
                id[..id.find('"').unwrap()].parse().unwrap()
            })
            .collect()
    }

    /// A target that pops up where a vehicle stands is visited at the time of the replan that
    /// assigned it, right after it: that replan's panel numbers it on its route, to visit, as
    /// it was then (it was drawn visited already), and the end's shows it visited.
    #[test]
    fn a_target_visited_right_after_its_replan_is_still_to_visit_on_its_panel() {
        let (scenario, report) = run(r#"(
  name: "here",
  world: (min: (0.0, 0.0), max: (100.0, 100.0)),
  vehicles: [(id: 1, position: (10.0, 10.0), speed: 1.0)],
  targets: [(id: 1, position: (90.0, 10.0), value: 100.0)],
  events: [(time: 20.0, event: PopUpTarget((id: 2, position: (30.0, 10.0), value: 100.0)))],
)"#);
        let visit = report
            .visited
            .iter()
            .find(|v| v.target == 2)
            .expect("visited");
        assert_eq!(
            (visit.time, visit.plan, report.replans[1].time),
            (20.0, 1, 20.0)
        );
        let to_visit = |svg: &str| targets_drawn(svg, "<circle class=\"target\"");
        let visited = |svg: &str| targets_drawn(svg, "<circle class=\"target visited\"");
        let options = PanelOptions {
            heading: true,
            legend_of_what_is_drawn: true,
        };
        let popped = trajectory_svg_with(&scenario, &report, Some(1), options);
        let end = trajectory_svg(&scenario, &report, None);
        assert_eq!((to_visit(&popped), visited(&popped)), (vec![1, 2], vec![]));
        assert!(!popped.contains(">visited target<"), "{popped}");
        assert_eq!((to_visit(&end), visited(&end)), (vec![], vec![1, 2]));
    }

    /// A target the assignment could not take was drawn as one still to plan: now it has its
    /// own mark, a slashed ring whose tooltip says why, in the panel of each replan that left
    /// it out and at the end, and the legend keys it.
    #[test]
    fn targets_left_out_get_their_own_mark() {
        let (scenario, report) = run(LEFT_OUT);
        let unassigned = |k: usize| -> Vec<u32> {
            report.replans[k]
                .unassigned
                .iter()
                .map(|u| u.target)
                .collect()
        };
        assert_eq!((unassigned(0), unassigned(1)), (vec![2, 3], vec![2, 3, 4]));
        let left_out = |svg: &str| targets_drawn(svg, "<g class=\"target left-out\"");
        let to_visit = |svg: &str| targets_drawn(svg, "<circle class=\"target\"");
        let start = trajectory_svg(&scenario, &report, Some(0));
        let walled = trajectory_svg(&scenario, &report, Some(1));
        let end = trajectory_svg(&scenario, &report, None);
        assert_eq!(
            (left_out(&start), to_visit(&start)),
            (vec![2, 3], vec![1, 4])
        );
        assert_eq!(
            (left_out(&walled), to_visit(&walled)),
            (vec![2, 3, 4], vec![1])
        );
        assert_eq!((left_out(&end), to_visit(&end)), (vec![2, 3, 4], vec![]));
        assert_eq!(targets_drawn(&end, "<circle class=\"target visited\""), [1]);
        assert!(start.contains(
            "<g class=\"target left-out\" data-target=\"2\"><title>target 2 left out: no \
             allowed vehicle can reach it</title>"
        ));
        assert!(start.contains(
            "<title>target 3 left out: no allowed vehicle can arrive before its window \
             closes</title>"
        ));
        // The mark is centred on the target; the legend's key is the same mark.
        let (x, y) = Frame::new(&scenario, TITLE_ROOM).px(Position(80.0, 50.0));
        let ring = format!(
            "<circle cx=\"{}\" cy=\"{}\" r=\"5.5\" fill=\"white\" stroke=\"{LEFT_OUT_COLOUR}\"",
            num(x),
            num(y)
        );
        assert!(start.contains(&ring), "{start}");
        for (svg, marks) in [(&start, 2), (&walled, 3), (&end, 3)] {
            assert!(svg.contains(">target left out</text>"));
            let rings = format!("stroke=\"{LEFT_OUT_COLOUR}\" stroke-width=\"2\"/>\n<path");
            assert_eq!(svg.matches(&rings).count(), marks + 1);
            assert_well_formed(svg);
        }
        // A run that leaves nothing out keys no such mark.
        let (scenario, report) = run(SCENARIO);
        assert!(report.replans.iter().all(|r| r.unassigned.is_empty()));
        for k in [Some(0), None] {
            assert!(!trajectory_svg(&scenario, &report, k).contains("left out"));
        }
    }

    /// Only the walls popped up at t=10 leave target 4 out. The full legend keys the mark on
    /// every panel of the run, a legend of what is drawn only where it is drawn; and a mission
    /// still in flight marks what its last replan left out, not what it may yet visit.
    #[test]
    fn the_left_out_mark_is_keyed_where_it_is_drawn() {
        let text = LEFT_OUT
            .replace("(id: 2, position: (80.0, 50.0), value: 100.0),", "")
            .replace(
                "(id: 3, position: (20.0, 60.0), value: 100.0, window: (open: 0.0, close: 5.0)),",
                "",
            );
        assert_ne!(text, LEFT_OUT);
        let (scenario, report) = run(&text);
        assert!(report.replans[0].unassigned.is_empty());
        let options = PanelOptions {
            heading: true,
            legend_of_what_is_drawn: true,
        };
        let keyed = |svg: &str| svg.contains(">target left out</text>");
        assert!(keyed(&trajectory_svg(&scenario, &report, Some(0))));
        assert!(!keyed(&trajectory_svg_with(
            &scenario,
            &report,
            Some(0),
            options
        )));
        let walled = trajectory_svg_with(&scenario, &report, Some(1), options);
        assert!(keyed(&walled));
        assert_eq!(targets_drawn(&walled, "<g class=\"target left-out\""), [4]);

        let (scenario, _) = run(LEFT_OUT);
        let in_flight = MissionState::start(&scenario, &MissionOptions::default())
            .unwrap()
            .report();
        let end = trajectory_svg(&scenario, &in_flight, None);
        assert!(end.contains("(in flight)</text>"));
        assert_eq!(targets_drawn(&end, "<g class=\"target left-out\""), [2, 3]);
        assert_eq!(targets_drawn(&end, "<circle class=\"target\""), [1, 4]);
    }

    /// The lines of the note under the legend, and their `y`.
    fn note_lines(svg: &str) -> Vec<(String, f64)> {
        svg.lines()
            .filter(|l| l.starts_with("<text class=\"left-out-note\""))
            .map(|l| {
                let text = &l[l.find('>').unwrap() + 1..l.find("</text>").unwrap()];
                let y = attribute(l, "<text", "y").parse().unwrap();
                (text.to_owned(), y)
            })
            .collect()
    }

    /// Why a target is left out was only in its mark's tooltip: now a note under the legend
    /// says it on the picture, the targets of one reason together, and the picture is tall
    /// enough for it.
    #[test]
    fn the_reasons_for_leaving_targets_out_are_written_under_the_legend() {
        let (scenario, report) = run(LEFT_OUT);
        let walled = trajectory_svg(&scenario, &report, Some(1));
        let lines: Vec<String> = note_lines(&walled).into_iter().map(|l| l.0).collect();
        assert_eq!(
            lines,
            [
                "why targets are left out:",
                "2, 4: no allowed vehicle can",
                "reach it",
                "3: no allowed vehicle can",
                "arrive before its window",
                "closes",
            ],
            "{walled}"
        );
        let height: f64 = attribute(&walled, "<svg", "height").parse().unwrap();
        let (_, last) = *note_lines(&walled).last().unwrap();
        assert!(last + 4.0 < height, "{last} in {height}");
        // Under the scale bar, continued lines indented.
        let scale = walled.find("class=\"scale\"").unwrap();
        assert!(scale < walled.find("class=\"left-out-note\"").unwrap());
        let xs: Vec<f64> = walled
            .lines()
            .filter(|l| l.starts_with("<text class=\"left-out-note\""))
            .map(|l| attribute(l, "<text", "x").parse().unwrap())
            .collect();
        assert!(xs[2] > xs[1] && xs[1] == xs[0] && xs[3] == xs[0], "{xs:?}");
        // A panel names only the targets it marks: at the start, target 4 is still planned.
        let start = trajectory_svg(&scenario, &report, Some(0));
        let start_lines: Vec<String> = note_lines(&start).into_iter().map(|l| l.0).collect();
        assert_eq!(start_lines[1..3], ["2: no allowed vehicle can", "reach it"]);
        assert!(
            !start_lines.iter().any(|l| l.contains('4')),
            "{start_lines:?}"
        );
        // A run that leaves nothing out has no note.
        let (scenario, report) = run(SCENARIO);
        assert!(note_lines(&trajectory_svg(&scenario, &report, None)).is_empty());
    }

    #[test]
    fn the_note_breaks_long_reasons_at_spaces() {
        assert!(left_out_note(&[]).is_empty());
        let long = "vehicle 12 reached it at t=1234.567, after its window closed at 1000";
        let note = left_out_note(&[(7, long), (9, "no vehicle got to it"), (8, long)]);
        assert_eq!(note[0], ("why targets are left out:".to_owned(), false));
        assert!(note[1].0.starts_with("7, 8: vehicle 12") && !note[1].1);
        assert!(
            note.iter()
                .all(|(l, _)| l.chars().count() <= NOTE_CHARACTERS)
        );
        let joined: Vec<&str> = note[1..note.len() - 1]
            .iter()
            .map(|l| l.0.as_str())
            .collect();
        assert_eq!(joined.join(" "), format!("7, 8: {long}"));
        assert!(note[2..note.len() - 1].iter().all(|l| l.1));
        assert_eq!(
            note.last().unwrap(),
            &("9: no vehicle got to it".to_owned(), false)
        );
    }

    /// At the end a vehicle stands on the last target it visited, and its white square hid
    /// the target's mark: now the square is hollow, drawn after the targets and wide enough
    /// that the mark shows inside it.
    #[test]
    fn a_target_under_a_vehicle_shows_inside_its_square() {
        let (scenario, report) = run(SCENARIO);
        let end = trajectory_svg(&scenario, &report, None);
        let value = |line: &str, name: &str| -> f64 { attribute(line, "<", name).parse().unwrap() };
        let squares: Vec<(usize, &str)> = end
            .lines()
            .enumerate()
            .filter(|(_, l)| l.starts_with("<rect class=\"vehicle\""))
            .collect();
        let lines: Vec<&str> = end.lines().collect();
        let marks: Vec<(usize, &str)> = lines
            .iter()
            .copied()
            .enumerate()
            .filter(|(_, l)| l.starts_with("<circle class=\"target"))
            .collect();
        let mut under = 0;
        for &(square_line, square) in &squares {
            assert_eq!(attribute(square, "<rect", "fill"), "none");
            let half = value(square, "width") / 2.0;
            let inside = half - value(square, "stroke-width") / 2.0;
            let centre = (value(square, "x") + half, value(square, "y") + half);
            for &(mark_line, mark) in &marks {
                if (value(mark, "cx"), value(mark, "cy")) != centre {
                    continue;
                }
                under += 1;
                assert!(mark_line < square_line, "the target is drawn first");
                let outside = value(mark, "r") + value(mark, "stroke-width") / 2.0;
                assert!(
                    outside < inside,
                    "{outside} reaches the square's edge {inside}"
                );
                // The target's id, on the next line, starts right of the square's edge.
                let label = lines[mark_line + 1];
                let edge = centre.0 + half + value(square, "stroke-width") / 2.0;
                assert!(
                    value(label, "x") > edge,
                    "the id at {} is inside the square's edge {edge}: {label}",
                    value(label, "x")
                );
            }
        }
        assert!(under >= 1, "no vehicle ends on a target:\n{end}");
    }

    #[test]
    fn the_pictures_are_deterministic() {
        let (scenario, report) = run(SCENARIO);
        let (_, again) = run(SCENARIO);
        for k in [Some(0), Some(2), None] {
            assert_eq!(
                trajectory_svg(&scenario, &report, k),
                trajectory_svg(&scenario, &again, k)
            );
        }
        assert_eq!(timing_svg(&report), timing_svg(&report));
    }

    #[test]
    fn names_and_triggers_are_escaped() {
        let text = SCENARIO.replace("picture test", "a<b> & \\\"c\\\"\\u{1}");
        let (scenario, report) = run(&text);
        assert_eq!(scenario.name, "a<b> & \"c\"\u{1}");
        for svg in [
            trajectory_svg(&scenario, &report, Some(0)),
            timing_svg(&report),
        ] {
            assert!(
                svg.contains("a&lt;b&gt; &amp; &quot;c&quot;\u{fffd}"),
                "{svg}"
            );
            assert!(!svg.contains("a<b>") && !svg.contains('\u{1}'));
            assert_well_formed(&svg);
        }
        assert_eq!(xml_escape("'&'"), "&apos;&amp;&apos;");
        assert_eq!(xml_escape("a\u{1}b\tc\u{ffff}"), "a\u{fffd}b\tc\u{fffd}");
    }

    #[test]
    fn numbers_are_fixed_precision_and_axes_round_up() {
        assert_eq!(num(-0.0001), "0.00");
        assert_eq!(num(1.0 / 3.0), "0.33");
        assert_eq!(num(f64::NAN), "0");
        assert_eq!(duration_label(0.0), "0 s");
        assert_eq!(duration_label(f64::NAN), "0 s");
        assert_eq!(duration_label(8.4951e-4), "850 \u{b5}s");
        assert_eq!(duration_label(0.031_66), "31.7 ms");
        assert_eq!(duration_label(0.9997), "1 s");
        assert_eq!(duration_label(1e-5), "10 \u{b5}s");
        assert_eq!(duration_label(1.25), "1.25 s");
        assert_eq!(duration_label(2e-10), "0.2 ns");
        assert_eq!(share_label(1.0, 3.0), "33.3 %");
        assert_eq!(share_label(998.0, 1000.0), "99.8 %");
        assert_eq!(share_label(1.0, 4000.0), "< 0.1 %");
        assert_eq!(share_label(0.0, 1.0), "0 %");
        // The axis runs from 0.3 decade or more below the shortest phase to the first decade
        // at or above the longest replan.
        assert_eq!(log_decades(2e-6, 0.031), (-6, -1));
        assert_eq!(log_decades(1.5e-6, 0.031), (-7, -1));
        assert_eq!(log_decades(0.01, 0.02), (-3, -1));
        assert_eq!(log_decades(1e-12, 2.0), (-9, 1));
        assert_eq!(log_decades(f64::INFINITY, 0.0), (-6, 0));
    }

    /// The timing plot said "assignment (RHTA)" whatever the assigner, and no title told a
    /// greedy or robust run's pictures from the default run's.
    #[test]
    fn pictures_name_the_planner_where_it_is_not_the_default() {
        let scenario = Scenario::from_ron_str(SCENARIO, "picture.ron").unwrap();
        let fly = |assigner, alpha| {
            let options = MissionOptions {
                assigner,
                alpha,
                ..MissionOptions::default()
            };
            run_mission(&scenario, &options).unwrap()
        };
        let default = fly(Assigner::Rhta, None);
        assert!(timing_svg(&default).contains(">assignment (RHTA)</text>"));
        assert!(
            trajectory_svg(&scenario, &default, None).contains(">picture test: end of mission")
        );
        let greedy = fly(Assigner::Greedy, Some(1.0));
        let timing = timing_svg(&greedy);
        assert!(timing.contains(">assignment (greedy)</text>"), "{timing}");
        assert!(!timing.contains("RHTA"), "{timing}");
        assert!(timing.contains(">picture test (greedy, alpha = 1): planning time per replan<"));
        let panel = trajectory_svg(&scenario, &greedy, Some(1));
        assert!(panel.contains(">picture test (greedy, alpha = 1): replan 1 at t = 10.0 s"));
        let exact = fly(Assigner::Exact, None);
        assert!(timing_svg(&exact).contains(">assignment (exact)</text>"));
        assert!(trajectory_svg(&scenario, &exact, None).contains(">picture test (exact): end of"));
    }

    /// The start's replan comes before the events at t = 0: its panel drew an obstacle that
    /// pops up at t = 0, with the straight route through it.
    #[test]
    fn the_start_panel_shows_no_obstacle_of_an_event_at_t_0() {
        let (scenario, report) = run(r#"(
            name: "t0",
            world: (min: (0.0, 0.0), max: (100.0, 100.0)),
            vehicles: [(id: 1, position: (10.0, 50.0), speed: 1.0)],
            targets: [(id: 1, position: (90.0, 50.0), value: 100.0)],
            events: [(time: 0.0, event: PopUpObstacle((id: 1, vertices: [(40.0, 40.0), (60.0, 40.0), (60.0, 60.0), (40.0, 60.0)])))],
        )"#);
        assert_eq!(report.replans.len(), 2);
        let grey = |k: usize| {
            trajectory_svg(&scenario, &report, Some(k))
                .matches("fill=\"#9a9a9a\"")
                .count()
        };
        // The legend's swatch, and the obstacle once it is there.
        assert_eq!((grey(0), grey(1)), (1, 2));
    }

    /// Replan k is `replan-<k>.svg` of `uavplan run --out`: its panel and its bar in the
    /// timing plot are numbered k, from 0 (the start).
    #[test]
    fn replans_are_numbered_from_0_as_their_files() {
        let (scenario, report) = run(SCENARIO);
        assert_eq!(report.replans.len(), 3);
        let titles = [
            "replan 0 at t = 0.0 s (start)",
            "replan 1 at t = 10.0 s (VehicleLost(2))",
            "replan 2 at t = 30.0 s (PopUpObstacle(9))",
        ];
        for (k, title) in titles.iter().enumerate() {
            let svg = trajectory_svg(&scenario, &report, Some(k));
            assert!(
                svg.contains(&format!("picture test: {title}</text>")),
                "{k}"
            );
        }
        let timing = timing_svg(&report);
        for k in 0..3 {
            assert!(
                timing.contains(&format!("<title>replan {k} at t = ")),
                "{timing}"
            );
        }
        assert!(!timing.contains("<title>replan 3 at"));
        // Each bar's number is the first text of its group.
        let numbers: Vec<&str> = timing
            .split("<g class=\"replan\">")
            .skip(1)
            .map(|group| {
                let text = &group[group.find("</title>\n<rect").unwrap()..];
                let text = &text[text.find("text-anchor=\"middle\">").unwrap() + 21..];
                &text[..text.find('<').unwrap()]
            })
            .collect();
        assert_eq!(numbers, ["0", "1", "2"]);
    }

    /// Risk SAM sites of sigma 0.55 and 0.05 (as in a user's scenario) are shaded on the
    /// regions' scale, the largest sigma of both the darkest, and hatched over the shade; the
    /// legend shows the lightest and the darkest shade of each kind, with its sigma.
    #[test]
    fn risk_sites_are_shaded_by_sigma_on_the_regions_scale() {
        let text = r#"(
          name: "shading",
          world: (min: (0.0, 0.0), max: (100.0, 100.0)),
          vehicles: [(id: 1, position: (5.0, 5.0), speed: 1.0)],
          targets: [(id: 1, position: (95.0, 95.0), value: 10.0)],
          sam_sites: [
            (id: 1, position: (20.0, 70.0), radius: 10.0, risk: Risk(sigma: 0.55)),
            (id: 2, position: (50.0, 70.0), radius: 10.0, risk: Risk(sigma: 0.05)),
          ],
          uncertainty_regions: [
            (id: 1, vertices: [(10.0, 10.0), (30.0, 10.0), (30.0, 30.0), (10.0, 30.0)], sigma: 0.05),
            (id: 2, vertices: [(40.0, 10.0), (60.0, 10.0), (60.0, 30.0), (40.0, 30.0)], sigma: 0.1),
          ],
        )"#;
        let (scenario, report) = run(text);
        let svg = trajectory_svg(&scenario, &report, Some(0));
        let opacities = |class: &str| -> Vec<&str> {
            svg.match_indices(&format!("class=\"{class}\""))
                .map(|(at, _)| attribute(&svg[at..], "points=", "fill-opacity"))
                .collect()
        };
        // 0.12 + 0.38 * sigma / 0.55.
        assert_eq!(opacities("sam-risk"), ["0.50", "0.15"]);
        assert_eq!(opacities("uncertainty"), ["0.15", "0.19"]);
        // Each site's hatch lies over its shade.
        assert_eq!(
            svg.matches("class=\"sam-risk\"").count(),
            svg.matches("<polygon points=").count()
        );
        assert!(svg.contains("fill=\"url(#uavplan-risk-hatch)\""));
        for (label, opacity) in [
            ("uncertain region, \u{3c3}=0.05", "0.15"),
            ("uncertain region, \u{3c3}=0.1", "0.19"),
            ("SAM site, risk, \u{3c3}=0.05", "0.15"),
            ("SAM site, risk, \u{3c3}=0.55", "0.50"),
        ] {
            let at = svg.find(&format!(">{label}</text>")).expect(label);
            let swatch = &svg[svg[..at].rfind("<rect").unwrap()..at];
            // A risk site's swatch is its shade, then the hatch over it.
            let shade = if label.starts_with("SAM") {
                &svg[svg[..svg[..at].rfind("<rect").unwrap()]
                    .rfind("<rect")
                    .unwrap()..]
            } else {
                swatch
            };
            assert!(
                shade.contains(&format!("fill-opacity=\"{opacity}\"")),
                "{label}: {shade}"
            );
        }
        assert!(!svg.contains("fill-opacity=\"0.3\""));
        assert_well_formed(&svg);
    }

    /// A robust run's panel draws each nominal path that differs from the robust route thin,
    /// dashed and grey, under the route, with a legend entry; a nominal run has none.
    #[test]
    fn a_robust_panel_draws_the_nominal_paths_under_the_routes() {
        // The straight way to the target crosses a strong region; obstacle corners above it
        // give a detour.
        let text = r#"(
          name: "detour",
          world: (min: (0.0, 0.0), max: (100.0, 100.0)),
          vehicles: [(id: 1, position: (10.0, 50.0), speed: 1.0)],
          targets: [(id: 1, position: (90.0, 50.0), value: 10.0)],
          obstacles: [(id: 1, vertices: [(45.0, 70.0), (55.0, 70.0), (55.0, 75.0), (45.0, 75.0)])],
          uncertainty_regions: [
            (id: 1, vertices: [(30.0, 30.0), (70.0, 30.0), (70.0, 68.0), (30.0, 68.0)], sigma: 0.5),
          ],
        )"#;
        let (scenario, robust) = run_with(text, Some(1.0));
        let route = &robust.replans[0].routes[0];
        let nominal = route.nominal_waypoints.as_ref().unwrap();
        assert_ne!(*nominal, route.waypoints, "{route:?}");
        let svg = trajectory_svg(&scenario, &robust, Some(0));
        let frame = Frame::new(&scenario, TITLE_ROOM);
        let line = format!(
            "<polyline class=\"nominal\" data-vehicle=\"1\" points=\"{}\" fill=\"none\" \
             stroke=\"#8c8c8c\" stroke-width=\"1\" stroke-dasharray=\"3 3\"/>",
            frame.points(nominal)
        );
        let at = svg.find(&line).expect("the nominal path is drawn");
        assert!(at < svg.find("class=\"route\"").unwrap());
        assert!(svg.contains(">nominal path, same order</text>"));
        // The end plans nothing, and a nominal run has no nominal paths beside its own.
        assert!(!trajectory_svg(&scenario, &robust, None).contains("nominal"));
        let (_, nominal_run) = run_with(text, None);
        assert!(!trajectory_svg(&scenario, &nominal_run, Some(0)).contains("nominal"));
    }

    /// Order numbers wear a white halo, so that they read over lines and areas and do not
    /// look like the target ids (plain text); vehicle names wear one too.
    #[test]
    fn order_numbers_have_a_white_halo() {
        let (scenario, report) = run(SCENARIO);
        let svg = trajectory_svg(&scenario, &report, Some(0));
        assert_eq!(attribute(&svg, "class=\"order\"", "paint-order"), "stroke");
        assert_eq!(attribute(&svg, "class=\"order\"", "stroke"), "white");
        // A target's id is the text after its marker.
        let marker = svg.find("data-target=\"1\"").unwrap();
        let id = &svg[marker..];
        let id = &id[id.find("<text").unwrap()..id.find("</text>").unwrap()];
        assert!(id.ends_with(">1") && !id.contains("paint-order"), "{id}");
        // A vehicle's name wears one too: it reads over an obstacle it flies beside.
        let end = svg.find(">V1</text>").unwrap();
        let name = &svg[svg[..end].rfind("<text").unwrap()..end];
        assert!(name.contains("paint-order=\"stroke\""), "{name}");
    }

    /// A legend longer than the world is tall makes the picture taller, not cut off.
    #[test]
    fn a_long_legend_fits_in_the_picture() {
        let (scenario, report) = run(r#"(
          name: "strip",
          world: (min: (0.0, 0.0), max: (100.0, 10.0)),
          vehicles: [(id: 1, position: (5.0, 5.0), speed: 1.0)],
          targets: [(id: 1, position: (95.0, 5.0), value: 10.0)],
        )"#);
        let svg = trajectory_svg(&scenario, &report, Some(0));
        let height: f64 = attribute(&svg, "<svg", "height").parse().unwrap();
        // The world is 56 px tall; the legend has 6 rows of 20 px.
        assert!(Frame::new(&scenario, TITLE_ROOM).height < 48.0 + 8.0 + 20.0 * 6.0);
        let last = svg.find(">vehicle lost</text>").unwrap();
        let y: f64 = attribute(&svg[svg[..last].rfind("<text").unwrap()..], "<text", "y")
            .parse()
            .unwrap();
        assert!(y + 4.0 < height, "{y} in {height}");
    }

    fn polygon(vertices: &[Position]) -> uavplan_geom::Polygon {
        uavplan_geom::Polygon::new(vertices.iter().map(Position::point).collect()).unwrap()
    }

    /// The middle, in pixels, of the sigma label `σ=<sigma>` (its baseline is 4 px below
    /// it), which must come after the obstacles.
    fn sigma_label_at(svg: &str, sigma: &str) -> (f64, f64) {
        let label = svg
            .find(&format!(">&#963;={sigma}</text>"))
            .expect("the sigma is written");
        assert!(svg.rfind("class=\"obstacle\"").unwrap() < label);
        let tag = &svg[svg[..label].rfind("<text").unwrap()..label];
        let attribute = |name: &str| -> f64 {
            let start = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            tag[start..start + tag[start..].find('"').unwrap()]
                .parse()
                .unwrap()
        };
        (attribute("x"), attribute("y") - 4.0)
    }

    /// A region's sigma is written clear of a target (its dot and id) at the region's centre.
    #[test]
    fn a_sigma_keeps_clear_of_a_target_in_its_region() {
        // Target 3 at the centre of region 1 ((70, 50) to (90, 70)).
        let text = SCENARIO.replace(
            "(id: 2, position: (20.0, 90.0), value: 100.0),",
            "(id: 2, position: (20.0, 90.0), value: 100.0),\n        \
             (id: 3, position: (80.0, 60.0), value: 100.0),",
        );
        assert_ne!(text, SCENARIO);
        let (scenario, report) = run(&text);
        let svg = trajectory_svg(&scenario, &report, Some(0));
        let (x, y) = sigma_label_at(&svg, "0.5");
        let frame = Frame::new(&scenario, TITLE_ROOM);
        let (tx, ty) = frame.px(Position(80.0, 60.0));
        let half_width = label_half_width("&#963;=0.5", 11.0);
        // The label's ends and middle are all outside the target's dot and id.
        for end in [x - half_width, x, x + half_width] {
            assert!(
                !(tx - 6.0..=tx + 14.0).contains(&end) || !(ty - 6.0..=ty + 14.0).contains(&y),
                "({end}, {y}) is on target 3 at ({tx}, {ty})"
            );
        }
        let (left, top) = frame.px(Position(70.0, 70.0));
        let (right, bottom) = frame.px(Position(90.0, 50.0));
        assert!((left..=right).contains(&x) && (top..=bottom).contains(&y));
    }

    /// A panel without its heading, with a legend of only what it draws; and a heading
    /// that would run past the picture is set smaller.
    #[test]
    fn panel_options_drop_the_heading_and_what_is_not_drawn() {
        let (scenario, report) = run(SCENARIO);
        let options = PanelOptions {
            heading: false,
            legend_of_what_is_drawn: true,
        };
        let start = trajectory_svg_with(&scenario, &report, Some(0), options);
        assert!(!start.contains("class=\"title\""));
        // Without the heading's room: the world starts at the margin, the picture is shorter.
        let with_heading = trajectory_svg(&scenario, &report, Some(0));
        let height = |svg: &str| -> f64 {
            let start = svg.find("height=\"").unwrap() + 8;
            svg[start..start + svg[start..].find('"').unwrap()]
                .parse()
                .unwrap()
        };
        assert_eq!(height(&with_heading) - height(&start), TITLE_ROOM - MARGIN);
        assert!(!start.contains(">visited target<") && !start.contains(">vehicle lost<"));
        assert!(start.contains(">vehicle 1<") && !start.contains("flown"));
        // At the end vehicle 2 is lost and target 1 visited: both are in the legend.
        let end = trajectory_svg_with(&scenario, &report, None, options);
        assert!(end.contains(">vehicle lost<") && end.contains(">visited target<"));
        assert!(end.contains(">vehicle 1, flown<"));
        // The default is trajectory_svg's panel.
        assert_eq!(
            trajectory_svg_with(&scenario, &report, Some(0), PanelOptions::default()),
            trajectory_svg(&scenario, &report, Some(0))
        );
        let title_size = |svg: &str| -> f64 {
            let tag = &svg[svg.find("<text class=\"title\"").unwrap()..];
            let start = tag.find("font-size=\"").unwrap() + 11;
            tag[start..start + tag[start..].find('"').unwrap()]
                .parse()
                .unwrap()
        };
        assert_eq!(
            title_size(&trajectory_svg(&scenario, &report, Some(0))),
            16.0
        );
        let mut long = scenario.clone();
        long.name = "a scenario with a name long enough to run past the picture's width".repeat(2);
        let size = title_size(&trajectory_svg(&long, &report, Some(0)));
        assert!((10.0..16.0).contains(&size), "{size}");
    }

    /// A risk SAM site's sigma is written where an obstacle over the site's centre does not
    /// hide it, after the obstacles (so on top).
    #[test]
    fn a_risk_sites_sigma_keeps_clear_of_an_obstacle_over_its_centre() {
        // Obstacle 2 covers the middle of risk site 8 (centre (10, 60), radius 4).
        let text = SCENARIO.replace(
            "(60.0, 40.0), (20.0, 40.0)])]",
            "(60.0, 40.0), (20.0, 40.0)]), \
             (id: 2, vertices: [(7.0, 57.0), (13.0, 57.0), (13.0, 63.0), (7.0, 63.0)])]",
        );
        assert_ne!(text, SCENARIO);
        let (scenario, report) = run(&text);
        let svg = trajectory_svg(&scenario, &report, Some(0));
        let (x, y) = sigma_label_at(&svg, "0.4");
        let frame = Frame::new(&scenario, TITLE_ROOM);
        let (left, bottom) = frame.px(Position(7.0, 57.0));
        let (right, top) = frame.px(Position(13.0, 63.0));
        let (cx, cy) = frame.px(Position(10.0, 60.0));
        let radius = 4.0 * frame.scale;
        assert!(
            !(left..=right).contains(&x) || !(top..=bottom).contains(&y),
            "({x}, {y}) is under the obstacle"
        );
        assert!(
            (x - cx).hypot(y - cy) < radius,
            "({x}, {y}) is outside the site"
        );
    }

    /// In the rover scenario two of the three regions' vertex means lie under an obstacle
    /// (the regions reach into them); every label spot is inside its region and clear of
    /// both obstacles.
    #[test]
    fn label_spots_keep_clear_of_obstacles() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/fig5-5.ron");
        let scenario = Scenario::load(std::path::Path::new(path)).unwrap();
        let obstacles: Vec<uavplan_geom::Polygon> = scenario
            .obstacles
            .iter()
            .map(|o| polygon(&o.vertices))
            .collect();
        let keep_out: Vec<&[Position]> = scenario
            .obstacles
            .iter()
            .map(|o| o.vertices.as_slice())
            .collect();
        let covered = |p: Position| obstacles.iter().any(|o| o.contains_strictly(p.point()));
        let mut hidden_means = 0;
        for region in &scenario.uncertainty_regions {
            hidden_means += usize::from(covered(centroid(&region.vertices).unwrap()));
            let spot = label_spot(&region.vertices, &keep_out, 0.3);
            assert!(
                polygon(&region.vertices).contains_strictly(spot.point()),
                "{spot:?}"
            );
            assert!(!covered(spot), "region {}: {spot:?}", region.id);
        }
        assert_eq!(hidden_means, 2);
    }

    /// A region wholly under an obstacle, or not a polygon, gets its vertex mean.
    #[test]
    fn a_covered_region_falls_back_to_its_vertex_mean() {
        let square = [
            Position(0.0, 0.0),
            Position(2.0, 0.0),
            Position(2.0, 2.0),
            Position(0.0, 2.0),
        ];
        let cover = [
            Position(-1.0, -1.0),
            Position(3.0, -1.0),
            Position(3.0, 3.0),
            Position(-1.0, 3.0),
        ];
        assert_eq!(label_spot(&square, &[&cover[..]], 0.5), Position(1.0, 1.0));
        let line = [Position(0.0, 0.0), Position(2.0, 0.0), Position(4.0, 0.0)];
        assert_eq!(label_spot(&line, &[], 0.5), Position(2.0, 0.0));
    }

    #[test]
    fn a_label_stays_in_the_world_where_its_region_reaches_past_the_border() {
        let world = crate::World {
            min: Position(0.0, 0.0),
            max: Position(100.0, 100.0),
        };
        // Mostly outside: the vertex mean is at x = 115.
        let region = [
            Position(90.0, 40.0),
            Position(140.0, 40.0),
            Position(140.0, 60.0),
            Position(90.0, 60.0),
        ];
        let outside = world.surround();
        let keep_out: Vec<&[Position]> = outside.iter().map(Vec::as_slice).collect();
        let Position(x, y) = label_spot(&region, &keep_out, 2.0);
        assert!(
            (90.0..=98.0).contains(&x) && (40.0..=60.0).contains(&y),
            "({x}, {y})"
        );
        assert!(label_spot(&region, &[], 2.0).0 > 100.0);
    }
}

#[cfg(test)]
mod label_properties {
    use super::label_spot;
    use crate::Position;
    use proptest::prelude::*;

    fn rectangle((x, y, w, h): (f64, f64, f64, f64)) -> [Position; 4] {
        [
            Position(x, y),
            Position(x + w, y),
            Position(x + w, y + h),
            Position(x, y + h),
        ]
    }

    fn inside(r: &[Position; 4], p: Position) -> bool {
        p.0 > r[0].0 && p.0 < r[2].0 && p.1 > r[0].1 && p.1 < r[2].1
    }

    proptest! {
        /// Whenever a grid point is free the spot is inside the region and outside the
        /// obstacle (else it is the region's centre); and a region the obstacle misses gets a
        /// spot at least half its shorter side, less half a grid cell, from its edges.
        #[test]
        fn the_spot_is_in_the_region_and_clear_of_the_obstacle(
            region in (0.0f64..50.0, 0.0f64..50.0, 1.0f64..30.0, 1.0f64..30.0),
            obstacle in (0.0f64..60.0, 0.0f64..60.0, 1.0f64..30.0, 1.0f64..30.0),
        ) {
            let (r, o) = (rectangle(region), rectangle(obstacle));
            let spot = label_spot(&r, &[&o[..]], 0.0);
            let centre = Position(region.0 + region.2 / 2.0, region.1 + region.3 / 2.0);
            let free = r[0].0 >= o[2].0 || r[2].0 <= o[0].0 || r[0].1 >= o[2].1 || r[2].1 <= o[0].1;
            // The grid's centres, as label_spot lays them over the region.
            let cell = |k: usize, start: f64, side: f64| start + side * (k as f64 + 0.5) / 24.0;
            // Free: off the obstacle's closed box (a point on its edge has no room).
            let any_free = (0..24).any(|i| {
                (0..24).any(|j| {
                    let (x, y) = (cell(i, region.0, region.2), cell(j, region.1, region.3));
                    x < o[0].0 || x > o[2].0 || y < o[0].1 || y > o[2].1
                })
            });
            if !any_free {
                prop_assert!((spot.0 - centre.0).abs() < 1e-9 && (spot.1 - centre.1).abs() < 1e-9);
            } else {
                prop_assert!(inside(&r, spot), "{:?} not in {:?}", spot, r);
                prop_assert!(!inside(&o, spot), "{:?} in {:?}", spot, o);
            }
            if free {
                let clearance = (spot.0 - r[0].0).min(r[2].0 - spot.0).min(spot.1 - r[0].1).min(r[2].1 - spot.1);
                prop_assert!(clearance >= region.2.min(region.3) / 2.0 * (1.0 - 1.0 / 24.0) - 1e-9);
            }
        }
    }
}
