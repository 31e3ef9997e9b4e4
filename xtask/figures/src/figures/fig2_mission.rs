//! Figs. 2-2, 2-4 and 2-5(a) (thesis sec. 2.1 and 2.3): the mission loop flown on the dynamic
//! scenario of Fig. 2-4: the cost map's share of each replan's planning time, the trajectory
//! panels, and the total planning time per replan with the cost map rebuilt from scratch
//! against updated incrementally.

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::{Context as _, Result, ensure};
use uavplan_mission::{
    CostMapMode, Event, MissionOptions, MissionReport, ReplanSeconds, Scenario, run_mission,
    trajectory_svg, write_atomically,
};

use super::statistics::{mean, median};
use crate::{Context, Figure, FigureOutput, ReportRow, chart, csv};

/// Fig. 2-2: the cost map's share of the planning time.
pub(crate) struct Fig2_2;
/// Fig. 2-4: the trajectory panels of the dynamic scenario.
pub(crate) struct Fig2_4;
/// Fig. 2-5(a): total planning time per replan, scratch against incremental.
pub(crate) struct Fig2_5a;

/// The scenario `scenarios/<name>.ron` of the workspace.
pub(super) fn load_scenario(name: &str) -> Result<Scenario> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(format!("{name}.ron"));
    Scenario::load(&path).with_context(|| format!("loading {}", path.display()))
}

/// One replan's times: the median of each phase, of the cost map and of the whole, over runs.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct MedianSeconds {
    /// Each phase's median.
    pub(super) phases: ReplanSeconds,
    /// The median of the cost map's part (visibility graph and Dijkstra).
    pub(super) cost_map: f64,
    /// The median of the whole replan.
    pub(super) total: f64,
}

/// Flies `scenario` `repeats` times in each of `modes`, the modes interleaved so that load
/// from other processes hits them alike. Returns, per mode, the first report and each
/// replan's median times. Fails if two runs of one mode plan differently (the loop is
/// deterministic but for the measured seconds).
pub(super) fn timed_runs(
    scenario: &Scenario,
    modes: &[CostMapMode],
    repeats: usize,
) -> Result<Vec<(MissionReport, Vec<MedianSeconds>)>> {
    let mut runs: Vec<Vec<MissionReport>> = vec![Vec::new(); modes.len()];
    for _ in 0..repeats.max(1) {
        for (mode, reports) in modes.iter().zip(&mut runs) {
            let options = MissionOptions {
                costmap: *mode,
                rhta: uavplan_rhta::RhtaOptions::default(),
                ..MissionOptions::default()
            };
            let report = run_mission(scenario, &options)
                .with_context(|| format!("flying {} ({mode:?})", scenario.name))?;
            reports.push(report);
        }
    }
    runs.into_iter()
        .zip(modes)
        .map(|(reports, mode)| {
            let first = &reports[0];
            for other in &reports[1..] {
                ensure!(
                    other.replans.len() == first.replans.len()
                        && other
                            .replans
                            .iter()
                            .zip(&first.replans)
                            .all(|(a, b)| a.assignment == b.assignment),
                    "{} ({mode:?}): two runs planned differently",
                    scenario.name
                );
            }
            let medians = (0..first.replans.len())
                .map(|i| {
                    let of = |f: fn(&ReplanSeconds) -> f64| {
                        median(reports.iter().map(|r| f(&r.replans[i].seconds)).collect())
                    };
                    MedianSeconds {
                        phases: ReplanSeconds {
                            visibility: of(|s| s.visibility),
                            dijkstra: of(|s| s.dijkstra),
                            assignment: of(|s| s.assignment),
                            paths: of(|s| s.paths),
                        },
                        cost_map: of(ReplanSeconds::cost_map),
                        total: of(ReplanSeconds::total),
                    }
                })
                .collect();
            Ok((reports[0].clone(), medians))
        })
        .collect()
}

pub(super) fn ms(seconds: f64) -> f64 {
    seconds * 1e3
}

/// A replan's label on a chart's x axis: its number from 0 (the start), as the panels and
/// `uavplan run --out`'s `replan-<k>.svg` number it.
pub(super) fn replan_label(index: usize, time: f64) -> String {
    format!("{index} (t={time:.0})")
}

/// Text safe inside an SVG element or attribute.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The number in the attribute `name="..."` of an SVG document's root element.
fn root_dimension(svg: &str, name: &str) -> Result<f64> {
    let root = &svg[..svg
        .find('>')
        .context("an SVG document without a root tag")?];
    let key = format!(" {name}=\"");
    let start = root.find(&key).context("the root has no size")? + key.len();
    let end = start + root[start..].find('"').context("an unclosed attribute")?;
    root[start..end]
        .parse()
        .with_context(|| format!("the root's {name} is not a number"))
}

/// One SVG of `panels` (each an SVG document and its caption) in a grid of `columns`, under
/// `title`; each panel is nested as it is, so it keeps its own coordinates.
pub(super) fn panel_grid(
    title: &str,
    panels: &[(String, String)],
    columns: usize,
) -> Result<String> {
    ensure!(!panels.is_empty() && columns > 0, "no panels to lay out");
    let mut cell = (0.0_f64, 0.0_f64);
    for (_, svg) in panels {
        cell.0 = cell.0.max(root_dimension(svg, "width")?);
        cell.1 = cell.1.max(root_dimension(svg, "height")?);
    }
    let (title_room, caption_room) = (40.0, 26.0);
    let rows = panels.len().div_ceil(columns);
    let width = cell.0 * columns.min(panels.len()) as f64;
    let height = title_room + (cell.1 + caption_room) * rows as f64;
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" \
         viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\">\n<rect x=\"0\" \
         y=\"0\" width=\"{width:.0}\" height=\"{height:.0}\" fill=\"white\"/>\n<text x=\"16\" \
         y=\"27\" font-size=\"20\">{}</text>\n",
        escape(title)
    );
    for (index, (caption, svg)) in panels.iter().enumerate() {
        let x = cell.0 * (index % columns) as f64;
        let y = title_room + (cell.1 + caption_room) * (index / columns) as f64;
        out.push_str(&format!(
            "<text x=\"{:.0}\" y=\"{:.0}\" font-size=\"15\" font-weight=\"bold\">{}</text>\n",
            x + 16.0,
            y + 18.0,
            escape(caption)
        ));
        let body = svg
            .strip_prefix("<svg ")
            .context("a panel that is not an SVG document")?;
        out.push_str(&format!(
            "<svg x=\"{x:.0}\" y=\"{:.0}\" {}",
            y + caption_room,
            body.trim_end()
        ));
        out.push('\n');
    }
    out.push_str("</svg>\n");
    Ok(out)
}

impl Figure for Fig2_2 {
    fn id(&self) -> &'static str {
        "fig2-2"
    }

    fn title(&self) -> &'static str {
        "Fig. 2-2: the cost map's share of each replan's planning time (cost map from scratch)"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        // The thesis measured the share before the incremental update existed: the cost map
        // rebuilt at every replan. We show that, and the incremental share beside it.
        let modes = [CostMapMode::Scratch, CostMapMode::Incremental];
        let mut table = Vec::new();
        let mut rows = Vec::new();
        let mut chart_data = None;
        for name in ["fig2-4", "city-40", "fig5-4"] {
            let scenario = load_scenario(name)?;
            // A mission of the bigger scenarios takes seconds (RHTA's MILPs): fewer repeats.
            let repeats = match (ctx.quick, name) {
                (true, "fig2-4") => 3,
                (true, _) => 1,
                (false, "fig2-4") => 9,
                (false, _) => 3,
            };
            let runs = timed_runs(&scenario, &modes, repeats)?;
            let mut shares = Vec::new();
            for ((report, medians), mode) in runs.iter().zip(modes) {
                for (i, (replan, seconds)) in report.replans.iter().zip(medians).enumerate() {
                    table.push(vec![
                        name.to_owned(),
                        format!("{mode:?}").to_lowercase(),
                        (i + 1).to_string(),
                        format!("{:.1}", replan.time),
                        replan.trigger.clone(),
                        format!("{:.4}", ms(seconds.total)),
                        format!("{:.4}", ms(seconds.cost_map)),
                        format!("{:.4}", ms(seconds.phases.assignment)),
                        format!("{:.1}", 100.0 * seconds.cost_map / seconds.total),
                    ]);
                }
                let share = mean(medians.iter().map(|s| s.cost_map / s.total));
                let (cost_map, total) = (
                    mean(medians.iter().map(|s| s.cost_map)),
                    mean(medians.iter().map(|s| s.total)),
                );
                shares.push((share, cost_map, total));
            }
            if name == "fig2-4" {
                let (report, medians) = &runs[0];
                chart_data = Some((
                    report
                        .replans
                        .iter()
                        .enumerate()
                        .map(|(i, r)| replan_label(i, r.time))
                        .collect::<Vec<_>>(),
                    medians.clone(),
                ));
            }
            let size = runs[0].0.replans.first().map_or((0, 0), |r| r.graph_size);
            let ours = format!(
                "{:.1}% from scratch ({:.2} of {:.2} ms), {:.1}% incremental",
                100.0 * shares[0].0,
                ms(shares[0].1),
                ms(shares[0].2),
                100.0 * shares[1].0
            );
            let (thesis, why) = if name == "fig2-4" {
                (
                    "about 50%",
                    "our cost map (exact visibility over convex corners, compiled Rust) takes \
                     about a millisecond on 3 obstacles, while RHTA's MILPs on HiGHS take \
                     the rest; the thesis's MATLAB visibility graph was the slow part",
                )
            } else {
                (
                    "(not in the thesis)",
                    "a bigger world: the cost map's share grows with the obstacles and nodes",
                )
            };
            rows.push(ReportRow::new(
                format!(
                    "Fig. 2-2 cost-map share of planning time, {name} ({} nodes, {} edges), mean \
                     over {} replans",
                    size.0,
                    size.1,
                    runs[0].0.replans.len()
                ),
                thesis,
                ours,
                why,
            ));
        }
        let (labels, medians) = chart_data.context("fig2-4 was flown")?;
        let svg = chart::grouped_bar_chart(
            "Fig. 2-2: planning time and cost-map time per replan, fig2-4, from scratch",
            &labels,
            &[
                (
                    "total planning time",
                    medians.iter().map(|s| ms(s.total)).collect(),
                ),
                (
                    "cost map (visibility + Dijkstra)",
                    medians.iter().map(|s| ms(s.cost_map)).collect(),
                ),
            ],
            "time (ms)",
        )?;
        let csv = csv::to_string(
            &[
                "scenario",
                "costmap",
                "replan",
                "time",
                "trigger",
                "total_ms",
                "costmap_ms",
                "assignment_ms",
                "costmap_share_percent",
            ],
            table,
        );
        Ok(FigureOutput { svg, csv, rows })
    }
}

impl Figure for Fig2_4 {
    fn id(&self) -> &'static str {
        "fig2-4"
    }

    fn title(&self) -> &'static str {
        "Fig. 2-4: the dynamic scenario, the team at each replan and at the end"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let scenario = load_scenario("fig2-4")?;
        let report = run_mission(&scenario, &MissionOptions::default())?;

        // One panel per replan, then the end; each also as its own file. Replans are numbered
        // from 0 (the first plan), as the panels' titles and `uavplan run --out` number them,
        // so that replan k is the thesis's re-assignment k.
        let mut panels = Vec::new();
        for (k, replan) in report.replans.iter().enumerate() {
            panels.push((
                format!("({}) replan {k}: {}", panel_letter(k), replan.trigger),
                trajectory_svg(&scenario, &report, Some(k)),
                format!("{}-replan-{k}.svg", self.id()),
            ));
        }
        panels.push((
            format!(
                "({}) the whole trajectories",
                panel_letter(report.replans.len())
            ),
            trajectory_svg(&scenario, &report, None),
            format!("{}-end.svg", self.id()),
        ));
        for (_, svg, file) in &panels {
            let path = ctx.out_dir.join(file);
            write_atomically(&path, svg.as_bytes())
                .with_context(|| format!("writing {}", path.display()))?;
        }
        let panels: Vec<(String, String)> = panels
            .into_iter()
            .map(|(caption, svg, _)| (caption, svg))
            .collect();
        let svg = panel_grid(self.title(), &panels, 2)?;

        let csv = csv::to_string(
            &[
                "replan",
                "time",
                "trigger",
                "vehicle",
                "targets",
                "route_length_m",
            ],
            report.replans.iter().enumerate().flat_map(|(k, replan)| {
                replan.routes.iter().map(move |route| {
                    vec![
                        k.to_string(),
                        format!("{:.1}", replan.time),
                        replan.trigger.clone(),
                        route.vehicle.to_string(),
                        route
                            .targets
                            .iter()
                            .map(u32::to_string)
                            .collect::<Vec<_>>()
                            .join(" "),
                        format!("{:.2}", route.length),
                    ]
                })
            }),
        );
        Ok(FigureOutput {
            svg,
            csv,
            rows: fig2_4_rows(&scenario, &report),
        })
    }
}

/// The panel letters of Fig. 2-4 start at (b); (a) is the scenario.
fn panel_letter(index: usize) -> char {
    char::from(b'b' + (index % 25) as u8)
}

fn fig2_4_rows(scenario: &Scenario, report: &MissionReport) -> Vec<ReportRow> {
    let found: Vec<u32> = scenario
        .targets
        .iter()
        .map(|t| t.id)
        .chain(scenario.events.iter().filter_map(|e| match &e.event {
            Event::PopUpTarget(t) => Some(t.id),
            _ => None,
        }))
        .collect();
    let removed: Vec<u32> = scenario
        .events
        .iter()
        .filter_map(|e| match e.event {
            Event::RemoveTarget(id) => Some(id),
            _ => None,
        })
        .collect();
    let to_visit = found.iter().filter(|id| !removed.contains(id)).count();
    let visits: BTreeMap<u32, (u32, f64)> = report
        .visited
        .iter()
        .map(|v| (v.target, (v.vehicle, v.time)))
        .collect();
    let lost = report
        .lost
        .iter()
        .map(|l| format!("vehicle {} at t={:.0} s ({})", l.vehicle, l.time, l.cause))
        .collect::<Vec<_>>()
        .join("; ");
    let lost_replan = report
        .replans
        .iter()
        .position(|r| r.trigger.contains("VehicleLost(2)"))
        .filter(|&k| k > 0);
    let lost_targets_moved = lost_replan.map_or(String::new(), |k| {
        let before = report.replans[k - 1]
            .assignment
            .get(&2)
            .cloned()
            .unwrap_or_default();
        format!(
            "; its targets {before:?} go to vehicles {:?} at replan {}",
            before
                .iter()
                .filter_map(|t| report.replans[k]
                    .assignment
                    .iter()
                    .find(|(_, ts)| ts.contains(t))
                    .map(|(v, _)| *v))
                .collect::<Vec<_>>(),
            k
        )
    });
    // Each late target: the replan that found it, the first that assigned it, and its visit.
    let late = [14, 15, 16, 17]
        .iter()
        .map(|&id| {
            let popped = scenario.events.iter().find_map(|e| match &e.event {
                Event::PopUpTarget(t) if t.id == id => Some(e.time),
                _ => None,
            });
            let assigned = report
                .replans
                .iter()
                .position(|r| r.assignment.values().any(|ts| ts.contains(&id)));
            let visit = visits.get(&id).map_or("not visited".to_owned(), |(v, t)| {
                format!("visited by {v} at t={t:.0}")
            });
            match (popped, assigned) {
                (Some(p), Some(k)) => format!(
                    "{id}: found t={p:.0}, assigned at replan {k} (t={:.0}), {visit}",
                    report.replans[k].time
                ),
                _ => format!("{id}: never assigned, {visit}"),
            }
        })
        .collect::<Vec<_>>()
        .join("; ");
    vec![
        ReportRow::new(
            "Fig. 2-4 replans (task assignments)",
            "6: the first plan and re-assignments 1-5",
            report.replans.len().to_string(),
            "",
        ),
        ReportRow::new(
            "Fig. 2-4 targets visited",
            "every target but 8 and 10, whose positions were updated (Fig. 2-4(n))",
            format!(
                "{} of {to_visit} ({:?} unvisited); mission {:?} at t={:.0} s",
                report.visited.len(),
                report
                    .unassigned
                    .iter()
                    .map(|u| u.target)
                    .collect::<Vec<_>>(),
                report.end,
                report.end_time
            ),
            "",
        ),
        ReportRow::new(
            "Fig. 2-4 vehicle 2 lost",
            "soon after the start (re-assignment 1)",
            format!("{lost}{lost_targets_moved}"),
            "",
        ),
        ReportRow::new(
            "Fig. 2-4 targets 14-17 assigned after they appear",
            "14, 15 at re-assignment 3; 16 at 4; 17 at 5",
            late,
            "",
        ),
    ]
}

impl Figure for Fig2_5a {
    fn id(&self) -> &'static str {
        "fig2-5a"
    }

    fn title(&self) -> &'static str {
        "Fig. 2-5(a): total planning time per replan, scratch against incremental"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let scenario = load_scenario("fig2-4")?;
        let repeats = if ctx.quick { 3 } else { 15 };
        let runs = timed_runs(
            &scenario,
            &[CostMapMode::Scratch, CostMapMode::Incremental],
            repeats,
        )?;
        let ((scratch_report, scratch), (incremental_report, incremental)) = (&runs[0], &runs[1]);
        // The same plans either way: the cost maps are equal, so RHTA's problems are too.
        ensure!(
            scratch_report
                .replans
                .iter()
                .zip(&incremental_report.replans)
                .all(|(a, b)| a.assignment == b.assignment),
            "scratch and incremental cost maps planned differently"
        );
        // The first plan builds the cost map either way (thesis: "only the second plan and
        // onward are compared").
        let compared = 1..scratch.len();
        let labels: Vec<String> = compared
            .clone()
            .map(|i| replan_label(i, scratch_report.replans[i].time))
            .collect();
        let svg = chart::grouped_bar_chart(
            "Fig. 2-5(a): total planning time per replan, fig2-4",
            &labels,
            &[
                (
                    "from scratch",
                    compared.clone().map(|i| ms(scratch[i].total)).collect(),
                ),
                (
                    "incremental",
                    compared.clone().map(|i| ms(incremental[i].total)).collect(),
                ),
            ],
            "planning time (ms)",
        )?;
        let csv = csv::to_string(
            &[
                "replan",
                "time",
                "trigger",
                "scratch_total_ms",
                "incremental_total_ms",
                "scratch_costmap_ms",
                "incremental_costmap_ms",
                "assignment_ms",
                "reduction_percent",
            ],
            (0..scratch.len()).map(|i| {
                let replan = &scratch_report.replans[i];
                vec![
                    (i + 1).to_string(),
                    format!("{:.1}", replan.time),
                    replan.trigger.clone(),
                    format!("{:.4}", ms(scratch[i].total)),
                    format!("{:.4}", ms(incremental[i].total)),
                    format!("{:.4}", ms(scratch[i].cost_map)),
                    format!("{:.4}", ms(incremental[i].cost_map)),
                    format!("{:.4}", ms(incremental[i].phases.assignment)),
                    format!(
                        "{:.1}",
                        100.0 * (1.0 - incremental[i].total / scratch[i].total)
                    ),
                ]
            }),
        );
        let scratch_total = mean(compared.clone().map(|i| scratch[i].total));
        let incremental_total = mean(compared.clone().map(|i| incremental[i].total));
        let assignment = mean(compared.clone().map(|i| incremental[i].phases.assignment));
        let rows = vec![
            ReportRow::new(
                format!(
                    "Fig. 2-5(a) total planning time per replan, mean over replans 1-{} (after the start)",
                    scratch.len() - 1
                ),
                "3.3 s scratch -> 1.6 s incremental",
                format!(
                    "{:.2} ms scratch -> {:.2} ms incremental",
                    ms(scratch_total),
                    ms(incremental_total)
                ),
                "a 2026 CPU and compiled Rust against MATLAB on a Pentium 4; compare the ratio",
            ),
            ReportRow::new(
                "Fig. 2-5(a) total planning time reduction",
                "-50%",
                format!("{:.0}%", -100.0 * (1.0 - incremental_total / scratch_total)),
                format!(
                    "RHTA's MILPs ({:.2} ms a replan, the same in both modes) dominate our \
                     replan; the cost map that the incremental update speeds up is a small part \
                     of it (Fig. 2-2)",
                    ms(assignment)
                ),
            ),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}

#[cfg(test)]
mod tests {
    use super::{panel_grid, root_dimension};

    #[test]
    fn panels_are_nested_in_a_grid_with_their_captions() {
        let panel = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100\" height=\"50\" \
                     viewBox=\"0 0 100 50\"><rect/></svg>\n";
        let panels: Vec<(String, String)> = (0..3)
            .map(|i| (format!("panel <{i}>"), panel.to_owned()))
            .collect();
        let grid = panel_grid("three & more", &panels, 2).unwrap();
        assert_eq!(root_dimension(&grid, "width").unwrap(), 200.0);
        // Title, then two rows of caption and panel.
        assert_eq!(root_dimension(&grid, "height").unwrap(), 40.0 + 2.0 * 76.0);
        assert_eq!(grid.matches("<svg").count(), 4);
        assert_eq!(grid.matches("</svg>").count(), 4);
        assert!(grid.contains("<svg x=\"100\" y=\"66\" xmlns="));
        assert!(grid.contains("<svg x=\"0\" y=\"142\" xmlns="));
        assert!(grid.contains("panel &lt;2&gt;") && grid.contains("three &amp; more"));
    }
}
