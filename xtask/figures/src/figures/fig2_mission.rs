//! Figs. 2-2, 2-4 and 2-5(a) (thesis sec. 2.1 and 2.3): the mission loop flown on the dynamic
//! scenario of Fig. 2-4: the cost map's share of each replan's planning time, the trajectory
//! panels, and the total planning time per replan with the cost map rebuilt from scratch
//! against updated incrementally.

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context as _, Result, ensure};
use uavplan_mission::{
    CostMapMode, Event, MissionOptions, MissionReport, PanelOptions, ReplanSeconds, Scenario,
    run_mission, trajectory_svg, trajectory_svg_with, write_atomically, xml_escape,
};

use super::per_mode::PerMode;
use super::statistics::{Summary, mean, median};
use crate::chart::{BarChart, Bars};
use crate::{Context, Figure, FigureOutput, ReportRow, Verdict, chart, csv};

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

/// The flights of one cost-map mode: every report, and each replan's median times over them.
pub(super) struct TimedRuns {
    /// One report per flight, in flight order; all plan alike.
    pub(super) reports: Vec<MissionReport>,
    /// Per replan (from 0, the start), the median of each phase over the flights.
    pub(super) medians: Vec<MedianSeconds>,
}

impl TimedRuns {
    /// The first flight's report (the plans, triggers and times of every flight but the
    /// measured seconds).
    pub(super) fn report(&self) -> &MissionReport {
        &self.reports[0]
    }
}

/// Flies `scenario` `repeats` times in each of `modes`, the modes interleaved so that load
/// from other processes hits them alike. Returns, per mode, every report and each replan's
/// median times. Fails if two runs of one mode plan differently (the loop is deterministic
/// but for the measured seconds).
pub(super) fn timed_runs(
    scenario: &Scenario,
    modes: &[CostMapMode],
    repeats: usize,
) -> Result<Vec<TimedRuns>> {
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
            Ok(TimedRuns { reports, medians })
        })
        .collect()
}

/// Flights of `scenarios/fig2-4.ron` per cost-map mode in a quick run and in a full one:
/// sub-millisecond phases are noisy, so many, and their medians.
pub(super) const FIG2_4_FLIGHTS: (usize, usize) = (5, 31);

/// The timed flights of `scenarios/fig2-4.ron`, from scratch then incremental, flown once per
/// mode and process and shared by Figs. 2-2, 2-5(a) and 2-5(b), so that their times of the
/// same thing are the same numbers.
pub(super) fn fig2_4_flights(quick: bool) -> Result<Arc<Vec<TimedRuns>>> {
    static FLIGHTS: PerMode<Vec<TimedRuns>> = PerMode::new("fig2-4 flights");
    FLIGHTS.get_or_compute(quick, || {
        let scenario = load_scenario("fig2-4")?;
        let repeats = if quick {
            FIG2_4_FLIGHTS.0
        } else {
            FIG2_4_FLIGHTS.1
        };
        timed_runs(
            &scenario,
            &[CostMapMode::Scratch, CostMapMode::Incremental],
            repeats,
        )
    })
}

/// What a time comparison with the thesis's chapter 2 rests on, for the rows' "why" column.
pub(super) const CH2_MACHINES: &str = "our machine and compiled Rust against the thesis's \
     (sec. 2.3 names neither its machine nor its language; ch. 3's runs were on a Pentium 4); \
     compare the ratio";

/// "replans 1-5 (numbered from 0, the start, which is not compared)": the replans Fig. 2-5
/// compares.
pub(super) fn after_start(replans: usize) -> String {
    format!(
        "replans 1-{} (numbered from 0, the start, which is not compared)",
        replans - 1
    )
}

pub(super) fn ms(seconds: f64) -> f64 {
    seconds * 1e3
}

/// A replan's label on a chart's x axis: its number from 0 (the start), as the panels and
/// `uavplan run --out`'s `replan-<k>.svg` number it.
pub(super) fn replan_label(index: usize, time: f64) -> String {
    format!("{index} (t={time:.0})")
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

/// Font size and line height of a panel caption, in pixels.
const CAPTION_FONT: f64 = 15.0;
const CAPTION_LINE: f64 = 19.0;

/// `caption` broken into lines of at most `width` pixels at the caption font (its own line
/// breaks kept), at spaces; a word longer than a line stays whole.
fn wrap_caption(caption: &str, width: f64) -> Vec<String> {
    // A generous estimate of a bold sans-serif character's width, so that lines fit.
    let most = ((width / (0.62 * CAPTION_FONT)) as usize).max(10);
    let mut lines = Vec::new();
    for paragraph in caption.lines() {
        let mut line = String::new();
        for word in paragraph.split_whitespace() {
            if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > most {
                lines.push(std::mem::take(&mut line));
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
        if !line.is_empty() {
            lines.push(line);
        }
    }
    lines
}

/// One SVG of `panels` (each an SVG document and its caption) in a grid of `columns`, under
/// `title`; each panel is nested as it is, so it keeps its own coordinates. Captions are
/// wrapped to the panel's width (and may hold line breaks); empty captions take no room.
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
    let captions: Vec<Vec<String>> = panels
        .iter()
        .map(|(caption, _)| wrap_caption(caption, cell.0 - 32.0))
        .collect();
    let most_lines = captions.iter().map(Vec::len).max().unwrap_or(0);
    let title_room = 40.0;
    let caption_room = if most_lines == 0 {
        0.0
    } else {
        26.0 + CAPTION_LINE * (most_lines - 1) as f64
    };
    let rows = panels.len().div_ceil(columns);
    let width = cell.0 * columns.min(panels.len()) as f64;
    let height = title_room + (cell.1 + caption_room) * rows as f64;
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" \
         viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\">\n<rect x=\"0\" \
         y=\"0\" width=\"{width:.0}\" height=\"{height:.0}\" fill=\"white\"/>\n<text x=\"16\" \
         y=\"27\" font-size=\"20\">{}</text>\n",
        xml_escape(title)
    );
    for (index, ((_, svg), lines)) in panels.iter().zip(&captions).enumerate() {
        let x = cell.0 * (index % columns) as f64;
        let y = title_room + (cell.1 + caption_room) * (index / columns) as f64;
        for (line_index, line) in lines.iter().enumerate() {
            out.push_str(&format!(
                "<text x=\"{:.0}\" y=\"{:.0}\" font-size=\"{CAPTION_FONT:.0}\" \
                 font-weight=\"bold\">{}</text>\n",
                x + 16.0,
                y + 18.0 + CAPTION_LINE * line_index as f64,
                xml_escape(line)
            ));
        }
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

/// The cost map's share of one mode's planning time over the replans of a flight (each
/// replan's medians), and its times.
#[derive(Clone, Copy, Debug, PartialEq)]
struct CostMapShare {
    /// The mean of the replans' shares: each replan weighs alike.
    mean_of_shares: f64,
    /// The mean cost-map, total and assignment time of a replan.
    cost_map: f64,
    total: f64,
    assignment: f64,
}

impl CostMapShare {
    fn of(medians: &[MedianSeconds]) -> CostMapShare {
        CostMapShare {
            mean_of_shares: mean(medians.iter().map(|s| s.cost_map / s.total)),
            cost_map: mean(medians.iter().map(|s| s.cost_map)),
            total: mean(medians.iter().map(|s| s.total)),
            assignment: mean(medians.iter().map(|s| s.phases.assignment)),
        }
    }

    /// The share of the summed times: each replan weighs by its time.
    fn of_sums(&self) -> f64 {
        self.cost_map / self.total
    }

    /// Why the two shares differ, where they do by more than a quarter of the larger, from
    /// the replans (`medians`, these shares' own): the longest replan's weight in the sum and
    /// its own share.
    fn why_they_differ(&self, medians: &[MedianSeconds]) -> Option<String> {
        let (mean_of_shares, of_sums) = (self.mean_of_shares, self.of_sums());
        if (mean_of_shares - of_sums).abs() <= 0.25 * mean_of_shares.max(of_sums) {
            return None;
        }
        let (index, longest) = medians
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total.total_cmp(&b.1.total))?;
        let summed: f64 = medians.iter().map(|s| s.total).sum();
        Some(format!(
            "the mean of the replans' shares ({:.1}% from scratch) weighs each replan alike, \
             the share of the summed times ({:.1}%) each by its time: the longest, replan \
             {index}, is {:.0}% of the summed time, with a share of {:.1}%",
            100.0 * self.mean_of_shares,
            100.0 * self.of_sums(),
            100.0 * longest.total / summed,
            100.0 * longest.cost_map / longest.total
        ))
    }
}

/// The CSV lines of one scenario's flights in Fig. 2-2: one per mode and replan (from 0).
fn fig2_2_lines(name: &str, mode: CostMapMode, runs: &TimedRuns) -> Vec<Vec<String>> {
    runs.report()
        .replans
        .iter()
        .zip(&runs.medians)
        .enumerate()
        .map(|(i, (replan, seconds))| {
            vec![
                name.to_owned(),
                format!("{mode:?}").to_lowercase(),
                i.to_string(),
                format!("{:.1}", replan.time),
                replan.trigger.clone(),
                runs.reports.len().to_string(),
                format!("{:.4}", ms(seconds.total)),
                format!("{:.4}", ms(seconds.cost_map)),
                format!("{:.4}", ms(seconds.phases.visibility)),
                format!("{:.4}", ms(seconds.phases.dijkstra)),
                format!("{:.4}", ms(seconds.phases.assignment)),
                format!("{:.1}", 100.0 * seconds.cost_map / seconds.total),
            ]
        })
        .collect()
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
        // Per scenario: its label on chart (c) and its mean share in each mode.
        let mut shares_by_scenario: Vec<(String, [f64; 2])> = Vec::new();
        let fig2_4 = fig2_4_flights(ctx.quick)?;
        for name in ["fig2-4", "city-40", "fig5-4"] {
            // fig2-4's flights are shared with Fig. 2-5; a mission of the bigger scenarios
            // takes seconds (RHTA's MILPs): fewer flights.
            let own;
            let runs: &[TimedRuns] = if name == "fig2-4" {
                &fig2_4
            } else {
                own = timed_runs(&load_scenario(name)?, &modes, if ctx.quick { 1 } else { 3 })?;
                &own
            };
            let mut shares = Vec::new();
            for (flights, mode) in runs.iter().zip(modes) {
                table.extend(fig2_2_lines(name, mode, flights));
                shares.push(CostMapShare::of(&flights.medians));
            }
            let (scratch, incremental) = (shares[0], shares[1]);
            let report = runs[0].report();
            let size = report.replans.first().map_or((0, 0), |r| r.graph_size);
            shares_by_scenario.push((
                format!("{name} ({} nodes)", size.0),
                [
                    100.0 * scratch.mean_of_shares,
                    100.0 * incremental.mean_of_shares,
                ],
            ));
            let ours = format!(
                "mean of the replans' shares {:.1}% from scratch, {:.1}% incremental; share of \
                 the summed times {:.1}% from scratch (cost map {:.3} of {:.2} ms a replan), \
                 {:.1}% incremental",
                100.0 * scratch.mean_of_shares,
                100.0 * incremental.mean_of_shares,
                100.0 * scratch.of_sums(),
                ms(scratch.cost_map),
                ms(scratch.total),
                100.0 * incremental.of_sums()
            );
            let (thesis, why) = if name == "fig2-4" {
                (
                    "about 50%".to_owned(),
                    format!(
                        "our cost map (exact visibility over convex corners, compiled Rust) \
                         takes {:.3} ms a replan from scratch on 3 obstacles, RHTA's MILPs on \
                         HiGHS {:.2} ms; in the thesis the cost map took as long as the rest \
                         (\"a limiting factor\", sec. 2.1), by means it does not describe",
                        ms(scratch.cost_map),
                        ms(scratch.assignment)
                    ),
                )
            } else {
                (
                    "(not in the thesis)".to_owned(),
                    "a bigger world: the cost map's share grows with the obstacles and nodes"
                        .to_owned(),
                )
            };
            let replans = report.replans.len();
            rows.push(
                ReportRow::new(
                    format!(
                        "Fig. 2-2 cost-map share of planning time, {name} ({} nodes, {} edges), \
                         over replans 0-{} (all {replans}; 0 is the start), each the median of \
                         {} flight{}: the mean of the replans' shares (chart (c)), then the \
                         share of their summed times",
                        size.0,
                        size.1,
                        replans - 1,
                        runs[0].reports.len(),
                        if runs[0].reports.len() == 1 { "" } else { "s" }
                    ),
                    thesis,
                    ours,
                    match scratch.why_they_differ(&runs[0].medians) {
                        Some(differ) => format!("{why}; {differ}"),
                        None => why,
                    },
                )
                // The thesis's "about 50%": within 15 points, both ways, agrees.
                .differs_if(
                    name == "fig2-4"
                        && [scratch.mean_of_shares, scratch.of_sums()]
                            .iter()
                            .any(|share| (100.0 * share - 50.0).abs() > 15.0),
                ),
            );
        }

        // (a) and (b): fig2-4 from scratch, per replan; (c) the share of every scenario.
        let scratch = &fig2_4[0];
        let medians = &scratch.medians;
        let labels: Vec<String> = scratch
            .report()
            .replans
            .iter()
            .zip(medians)
            .enumerate()
            .map(|(i, (r, s))| {
                format!(
                    "{}: {:.1}%",
                    replan_label(i, r.time),
                    100.0 * s.cost_map / s.total
                )
            })
            .collect();
        let flights = scratch.reports.len();
        let total = chart::grouped_bar_chart(
            &format!(
                "(a) fig2-4 from scratch: planning time per replan (label: cost-map share), \
                 median of {flights}"
            ),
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
        let cost_map = chart::grouped_bar_chart(
            &format!(
                "(b) fig2-4 from scratch: the cost map alone, per replan, median of {flights}"
            ),
            &labels,
            &[
                (
                    "visibility graph",
                    medians.iter().map(|s| ms(s.phases.visibility)).collect(),
                ),
                (
                    "Dijkstra (cost-map rows)",
                    medians.iter().map(|s| ms(s.phases.dijkstra)).collect(),
                ),
            ],
            "time (ms)",
        )?;
        // The thesis's share (sec. 2.1, fig2-4 from scratch) as a line over fig2-4's bars; ours
        // are so much lower that the labels give them too.
        let share_labels: Vec<String> = shares_by_scenario
            .iter()
            .map(|(label, [scratch, incremental])| {
                format!("{label}: {scratch:.1}% / {incremental:.1}%")
            })
            .collect();
        let shares = BarChart::new(
            "(c) cost-map share of planning time, mean of the replans' shares (label: scratch \
             / incremental)",
            &share_labels,
            "share of planning time (%)",
        )
        .series(Bars::new(
            "from scratch",
            shares_by_scenario.iter().map(|(_, s)| s[0]).collect(),
        ))
        .series(Bars::new(
            "incremental",
            shares_by_scenario.iter().map(|(_, s)| s[1]).collect(),
        ))
        // The thesis's 50% is of the Fig. 2-4 scenario (the first group) alone.
        .group_line(0, 50.0, "thesis, from scratch: about 50%")
        .to_svg()?;
        let svg = panel_grid(
            "Fig. 2-2: the cost map's share of planning time; (a), (b) fig2-4 per replan, cost \
             map from scratch; (c) three scenarios, both modes",
            &[
                (String::new(), total),
                (String::new(), cost_map),
                (String::new(), shares),
            ],
            2,
        )?;
        let csv = csv::to_string(
            &[
                "scenario",
                "costmap",
                "replan",
                "time",
                "trigger",
                "flights",
                "total_ms",
                "costmap_ms",
                "visibility_ms",
                "dijkstra_ms",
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
        // so that replan k is the thesis's re-assignment k. Our panel of replan k shows both
        // halves of the thesis's pair for that assignment: the team when the request is sent
        // (left, Fig. 2-4(b), (d), ...) and the plan it got (right, (c), (e), ...).
        let mut panels = Vec::new();
        for (k, replan) in report.replans.iter().enumerate() {
            let trigger = if k == 0 {
                "the start".to_owned()
            } else {
                format!("after {}", replan.trigger)
            };
            panels.push((
                format!(
                    "({}) replan {k}, t = {:.0} s: {trigger} ({})",
                    panel_letter(k),
                    replan.time,
                    thesis_panels(k)
                ),
                Some(k),
                format!("{}-replan-{k}.svg", self.id()),
            ));
        }
        panels.push((
            format!(
                "({}) the end, t = {:.0} s ({:?}): the whole trajectories (thesis Fig. 2-4(n))",
                panel_letter(report.replans.len()),
                report.end_time,
                report.end
            ),
            None,
            format!("{}-end.svg", self.id()),
        ));
        for (_, replan, file) in &panels {
            let path = ctx.out_dir.join(file);
            write_atomically(
                &path,
                trajectory_svg(&scenario, &report, *replan).as_bytes(),
            )
            .with_context(|| format!("writing {}", path.display()))?;
        }
        // In the grid each caption replaces its panel's own heading, which says the same.
        let without_heading = PanelOptions {
            heading: false,
            ..PanelOptions::default()
        };
        let panels: Vec<(String, String)> = panels
            .into_iter()
            .map(|(caption, replan, _)| {
                let svg = trajectory_svg_with(&scenario, &report, replan, without_heading);
                (caption, svg)
            })
            .collect();
        let svg = panel_grid(
            "Fig. 2-4: the dynamic scenario at each replan (solid: flown so far; dashed: the \
             plan it got) and at the end",
            &panels,
            2,
        )?;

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

/// Our panel letters of Fig. 2-4: (a) for replan 0, then one per panel in order.
fn panel_letter(index: usize) -> char {
    char::from(b'a' + (index % 26) as u8)
}

/// The thesis's pair of panels for replan `k`: Fig. 2-4(b), (c) for the first plan up to
/// (l), (m) for re-assignment 5; (a) is its scenario alone and (n) the whole trajectories.
fn thesis_panels(k: usize) -> String {
    if k <= 5 {
        let left = char::from(b'b' + 2 * k as u8);
        let right = char::from(b'c' + 2 * k as u8);
        format!("thesis Fig. 2-4({left}), ({right})")
    } else {
        "no thesis panel".to_owned()
    }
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
    // The first replan that assigned each late target (replan k is the thesis's
    // re-assignment k, the start being 0).
    let first_assigned: Vec<Option<usize>> = [14, 15, 16, 17]
        .iter()
        .map(|id| {
            report
                .replans
                .iter()
                .position(|r| r.assignment.values().any(|ts| ts.contains(id)))
        })
        .collect();
    // Every target found but 8 and 10, each visited once.
    let visited: BTreeSet<u32> = report.visited.iter().map(|v| v.target).collect();
    let expected: BTreeSet<u32> = found
        .iter()
        .copied()
        .filter(|id| ![8, 10].contains(id))
        .collect();
    let every_other_visited = visited == expected && report.visited.len() == expected.len();
    // Each late target: the replan that found it, the first that assigned it, and its visit.
    let late = [14, 15, 16, 17]
        .iter()
        .zip(&first_assigned)
        .map(|(&id, &assigned)| {
            let popped = scenario.events.iter().find_map(|e| match &e.event {
                Event::PopUpTarget(t) if t.id == id => Some(e.time),
                _ => None,
            });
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
    let end_panel = panel_letter(report.replans.len());
    vec![
        ReportRow::new(
            "Fig. 2-4 replans (task assignments), numbered from 0 (the start)",
            "6: the first plan and re-assignments 1-5",
            format!(
                "{}: replan 0 (the start) and replans 1-{}",
                report.replans.len(),
                report.replans.len().saturating_sub(1)
            ),
            "",
        )
        .differs_if(report.replans.len() != 6),
        ReportRow::new(
            format!("Fig. 2-4 targets visited (our panel ({end_panel}), the whole trajectories)"),
            "every target but 8 and 10, whose positions were updated (thesis Fig. 2-4(n))",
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
        )
        .differs_if(!every_other_visited),
        ReportRow::new(
            "Fig. 2-4 vehicle 2 lost",
            "soon after the start (re-assignment 1)",
            format!("{lost}{lost_targets_moved}"),
            "",
        )
        .differs_if(lost_replan != Some(1)),
        ReportRow::new(
            "Fig. 2-4 targets 14-17 assigned after they appear",
            "14, 15 at re-assignment 3; 16 at 4; 17 at 5",
            late,
            "",
        )
        .differs_if(first_assigned != [Some(3), Some(3), Some(4), Some(5)]),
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
        let runs = fig2_4_flights(ctx.quick)?;
        let (scratch_runs, incremental_runs) = (&runs[0], &runs[1]);
        let (scratch_report, scratch) = (scratch_runs.report(), &scratch_runs.medians);
        let incremental = &incremental_runs.medians;
        // The same plans either way: the cost maps are equal, so RHTA's problems are too.
        ensure!(
            scratch_report
                .replans
                .iter()
                .zip(&incremental_runs.report().replans)
                .all(|(a, b)| a.assignment == b.assignment),
            "scratch and incremental cost maps planned differently"
        );
        // The first plan builds the cost map either way (thesis: "only the second plan and
        // onward are compared").
        let compared = 1..scratch.len();
        let flights = scratch_runs.reports.len();
        let labels: Vec<String> = compared
            .clone()
            .map(|i| replan_label(i, scratch_report.replans[i].time))
            .collect();
        let svg = chart::grouped_bar_chart(
            &format!(
                "Fig. 2-5(a): total planning time per replan after the start, fig2-4, median of \
                 {flights} flights"
            ),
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
        let reduction = |i: usize| 100.0 * (1.0 - incremental[i].total / scratch[i].total);
        let csv = csv::to_string(
            &[
                "replan",
                "time",
                "trigger",
                "compared",
                "flights",
                "scratch_total_ms",
                "incremental_total_ms",
                "scratch_costmap_ms",
                "incremental_costmap_ms",
                "scratch_assignment_ms",
                "incremental_assignment_ms",
                "saving_percent",
            ],
            (0..scratch.len()).map(|i| {
                let replan = &scratch_report.replans[i];
                vec![
                    i.to_string(),
                    format!("{:.1}", replan.time),
                    replan.trigger.clone(),
                    compared.contains(&i).to_string(),
                    flights.to_string(),
                    format!("{:.4}", ms(scratch[i].total)),
                    format!("{:.4}", ms(incremental[i].total)),
                    format!("{:.4}", ms(scratch[i].cost_map)),
                    format!("{:.4}", ms(incremental[i].cost_map)),
                    format!("{:.4}", ms(scratch[i].phases.assignment)),
                    format!("{:.4}", ms(incremental[i].phases.assignment)),
                    format!("{:.1}", reduction(i)),
                ]
            }),
        );
        let scratch_total = mean(compared.clone().map(|i| scratch[i].total));
        let incremental_total = mean(compared.clone().map(|i| incremental[i].total));
        let assignment = (
            mean(compared.clone().map(|i| scratch[i].phases.assignment)),
            mean(compared.clone().map(|i| incremental[i].phases.assignment)),
        );
        let saved = mean(
            compared
                .clone()
                .map(|i| scratch[i].cost_map - incremental[i].cost_map),
        );
        // The noise: the reduction replan by replan (of the medians), and flight by flight
        // (flight k from scratch against flight k incremental, flown one after the other).
        let per_replan = Summary::of(&compared.clone().map(reduction).collect::<Vec<_>>());
        let flight_mean = |report: &MissionReport| {
            mean(compared.clone().map(|i| report.replans[i].seconds.total()))
        };
        let per_flight: Vec<f64> = scratch_runs
            .reports
            .iter()
            .zip(&incremental_runs.reports)
            .map(|(s, i)| 100.0 * (1.0 - flight_mean(i) / flight_mean(s)))
            .collect();
        let per_flight = Summary::of(&per_flight);
        let scratch_spread = Summary::of(
            &scratch_runs
                .reports
                .iter()
                .map(|r| ms(flight_mean(r)))
                .collect::<Vec<_>>(),
        );
        let reduction_total = 100.0 * (1.0 - incremental_total / scratch_total);
        let rows = vec![
            ReportRow::new(
                format!(
                    "Fig. 2-5(a) total planning time per replan, mean over {}, each the median \
                     of {flights} flights",
                    after_start(scratch.len())
                ),
                "3.3 s scratch -> 1.6 s incremental",
                format!(
                    "{:.2} ms scratch -> {:.2} ms incremental",
                    ms(scratch_total),
                    ms(incremental_total)
                ),
                CH2_MACHINES,
            )
            .with_verdict(Verdict::NoComparison),
            ReportRow::new(
                "Fig. 2-5(a) total planning time reduction, of those means; its spread replan \
                 by replan and flight by flight",
                "-50%",
                format!(
                    "{:+.0}%; per replan {:+.1}% to {:+.1}%; per flight pair {:+.1}% +- {:.1} \
                     [{:+.1}, {:+.1}] (n = {})",
                    -reduction_total,
                    -per_replan.max,
                    -per_replan.min,
                    -per_flight.mean,
                    per_flight.sd,
                    -per_flight.max,
                    -per_flight.min,
                    per_flight.count
                ),
                format!(
                    "{}: the incremental update saves {:.3} ms of cost map a replan (Fig. \
                     2-5(b)), while a flight's mean planning time from scratch varies by {:.2} \
                     ms (sd over {} flights, range {:.2}-{:.2} ms); RHTA's MILPs, the same \
                     problems in both modes, are nearly all of our replan (Fig. 2-2): {:.3} ms \
                     a replan from scratch, {:.3} ms incremental{}",
                    if per_flight.min <= 0.0 && per_flight.max >= 0.0 {
                        "within run-to-run noise (the flight pairs' changes have both signs)"
                    } else {
                        "beyond run-to-run noise (every flight pair changes the same way)"
                    },
                    ms(saved),
                    scratch_spread.sd,
                    scratch_spread.count,
                    scratch_spread.min,
                    scratch_spread.max,
                    ms(assignment.0),
                    ms(assignment.1),
                    if (assignment.0 - assignment.1).abs() > saved.abs() {
                        ", a difference between the modes larger than the cost map's saving"
                    } else {
                        ""
                    }
                ),
            )
            // Within 5 points of the thesis's 50%, as Fig. 2-5(b)'s rows weigh theirs.
            .differs_if((reduction_total - 50.0).abs() > 5.0),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}

#[cfg(test)]
mod tests {
    use super::{CostMapShare, MedianSeconds, panel_grid, root_dimension};

    /// A short replan with a large share and a long one with a small share: the mean of the
    /// shares weighs them alike, the share of the sums by their times, and the row says which
    /// replan pulls the two apart.
    #[test]
    fn the_two_shares_weigh_the_replans_differently() {
        let replan = |cost_map: f64, total: f64| MedianSeconds {
            cost_map,
            total,
            ..MedianSeconds::default()
        };
        let medians = [replan(1.0, 10.0), replan(1.0, 100.0)];
        let share = CostMapShare::of(&medians);
        assert!((share.mean_of_shares - 0.055).abs() < 1e-12);
        assert!((share.of_sums() - 2.0 / 110.0).abs() < 1e-12);
        let why = share.why_they_differ(&medians).unwrap();
        assert!(
            why.contains("(5.5% from scratch)")
                && why.contains("(1.8%)")
                && why.contains("replan 1, is 91% of the summed time, with a share of 1.0%"),
            "{why}"
        );
        // Alike, they need no explaining.
        let alike = [replan(1.0, 10.0), replan(2.0, 20.0)];
        assert_eq!(CostMapShare::of(&alike).why_they_differ(&alike), None);
    }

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
