//! `uavplan search`: runs a search-and-track scenario (thesis ch. 4) with the tree planner or
//! random search, prints the curves (mean uncertainty, targets found, classified, tracked) as
//! text or JSON, and with `--out` writes heat maps of the probability map and an animated SVG
//! of the run.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::ValueEnum;
use serde::Serialize;
use uavplan_mission::SearchScenario;
use uavplan_search_track::{
    PlannerKind, ProbabilityMap, SearchSimulation, StepRecord, TargetStatus, UavState,
};

use crate::Format;

/// Which planner flies the team.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum PlannerArg {
    /// The waypoint-tree planner (sec. 4.1-4.4).
    #[default]
    Tree,
    /// Uniform random headings (the baseline).
    Random,
}

impl From<PlannerArg> for PlannerKind {
    fn from(planner: PlannerArg) -> PlannerKind {
        match planner {
            PlannerArg::Tree => PlannerKind::Tree,
            PlannerArg::Random => PlannerKind::Random,
        }
    }
}

/// The arguments of `uavplan search`.
#[derive(Debug, clap::Args)]
pub struct SearchArgs {
    /// The search scenario (.ron or .json, e.g. scenarios/search/fig4-5.ron).
    pub scenario: PathBuf,
    /// The planner.
    #[arg(long, value_enum, default_value_t)]
    pub planner: PlannerArg,
    /// Steps to run, at least 1 (default: the scenario's).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_parser = crate::option_value::whole_number(1..=u64::MAX)
    )]
    pub steps: Option<u64>,
    /// Seed of the sensor, the targets' noise and random search.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write heat maps (`heatmap-<step>.svg`) and `animation.svg` into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Steps to draw heat maps at, comma-separated, none beyond the last step (default: the
    /// start, the middle, the end). Needs --out.
    #[arg(long, value_delimiter = ',', value_name = "K,K,...", requires = "out")]
    pub heatmaps: Vec<u64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// `uavplan search --format json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SearchDoc {
    /// The scenario's name.
    pub scenario: String,
    /// `"tree"` or `"random"`.
    pub planner: &'static str,
    /// The seed.
    pub seed: u64,
    /// Step 0 (the start) to the last.
    pub steps: Vec<StepRecord>,
    /// Every target at the end: truth, when found, classification.
    pub targets: Vec<TargetStatus>,
}

/// A run of a scenario, with what `--out` draws.
#[derive(Clone, Debug)]
pub struct SearchRun {
    /// The document.
    pub doc: SearchDoc,
    /// The state at the chosen heat-map steps.
    pub heatmaps: Vec<Snapshot>,
    /// Frames of the animation.
    pub frames: Vec<Frame>,
}

/// The whole map, the team and the targets at one step.
#[derive(Clone, Debug)]
pub struct Snapshot {
    /// The step.
    pub step: u64,
    /// The map.
    pub map: ProbabilityMap,
    /// The team.
    pub uavs: Vec<UavState>,
    /// The targets.
    pub targets: Vec<TargetStatus>,
}

/// One frame of the animation.
#[derive(Clone, Debug)]
pub struct Frame {
    /// The step.
    pub step: u64,
    /// The map, averaged over blocks of cells.
    pub blocks: BlockMap,
    /// The team.
    pub uavs: Vec<UavState>,
    /// The targets.
    pub targets: Vec<TargetStatus>,
}

/// A probability map averaged over square blocks of `block` cells a side.
#[derive(Clone, Debug)]
pub struct BlockMap {
    /// Cells per block side.
    pub block: usize,
    /// Blocks along x.
    pub columns: usize,
    /// Blocks along y.
    pub rows: usize,
    /// Mean P per block, row by row from the bottom.
    pub values: Vec<f64>,
}

impl BlockMap {
    /// `map` averaged over blocks so that neither side has more than `most` blocks.
    pub fn of(map: &ProbabilityMap, most: usize) -> BlockMap {
        let grid = map.grid();
        let block = grid.width.max(grid.height).div_ceil(most.max(1)).max(1);
        let (columns, rows) = (grid.width.div_ceil(block), grid.height.div_ceil(block));
        let mut sums = vec![0.0; columns * rows];
        let mut counts = vec![0usize; columns * rows];
        for (cell, &p) in map.values().iter().enumerate() {
            let (i, j) = (cell % grid.width / block, cell / grid.width / block);
            sums[j * columns + i] += p;
            counts[j * columns + i] += 1;
        }
        let values = sums
            .iter()
            .zip(&counts)
            .map(|(s, &n)| s / n.max(1) as f64)
            .collect();
        BlockMap {
            block,
            columns,
            rows,
            values,
        }
    }
}

/// Frames of the animation at most.
const FRAMES: u64 = 40;

/// Runs `scenario` and collects what the command prints and draws.
pub fn search_run(
    scenario: &SearchScenario,
    planner: PlannerArg,
    steps: u64,
    seed: u64,
    heatmap_steps: &[u64],
) -> Result<SearchRun> {
    let mut simulation = SearchSimulation::new(
        &scenario.world(),
        &scenario.parameters,
        planner.into(),
        seed,
    )?;
    let frame_every = steps.div_ceil(FRAMES).max(1);
    let mut records = vec![simulation.record()];
    let mut heatmaps = Vec::new();
    let mut frames = Vec::new();
    let mut capture = |simulation: &SearchSimulation| {
        let step = simulation.step();
        if heatmap_steps.contains(&step) {
            heatmaps.push(Snapshot {
                step,
                map: simulation.map().clone(),
                uavs: simulation.uavs().to_vec(),
                targets: simulation.targets(),
            });
        }
        if step.is_multiple_of(frame_every) || step == steps {
            frames.push(Frame {
                step,
                blocks: BlockMap::of(simulation.map(), 50),
                uavs: simulation.uavs().to_vec(),
                targets: simulation.targets(),
            });
        }
    };
    capture(&simulation);
    for _ in 0..steps {
        records.push(simulation.advance());
        capture(&simulation);
    }
    Ok(SearchRun {
        doc: SearchDoc {
            scenario: scenario.name.clone(),
            planner: match planner {
                PlannerArg::Tree => "tree",
                PlannerArg::Random => "random",
            },
            seed,
            steps: records,
            targets: simulation.targets(),
        },
        heatmaps,
        frames,
    })
}

/// The text form: a line every tenth of the run, then the targets.
pub fn search_text(doc: &SearchDoc) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{} ({} planner, seed {}): {}",
        doc.scenario,
        doc.planner,
        doc.seed,
        crate::output::count(doc.targets.len(), "target")
    );
    let last = doc.steps.len().saturating_sub(1);
    let every = (last / 10).max(1);
    for (index, record) in doc.steps.iter().enumerate() {
        if index % every == 0 || index == last {
            let _ = writeln!(
                text,
                "step {:>5}: mean uncertainty {:5.1}%, found {}, classified {} ({} static), tracked {}",
                record.step,
                100.0 * record.mean_uncertainty,
                record.found,
                record.classified,
                record.classified_static,
                record.tracked
            );
        }
    }
    for target in &doc.targets {
        let found = target
            .found_at
            .map_or_else(|| "not found".to_owned(), |k| format!("found at step {k}"));
        let class = match target.class {
            Some(class) => format!(", classified {class:?}"),
            None => String::new(),
        };
        let _ = writeln!(
            text,
            "target {} ({}): {found}{class}",
            target.id,
            if target.moving { "moving" } else { "static" }
        );
    }
    text
}

/// The colour of probability `p`: blue at 0, white at 0.5, red at 1.
fn colour(p: f64) -> String {
    let p = p.clamp(0.0, 1.0);
    let (r, g, b) = if p < 0.5 {
        let t = p / 0.5;
        (
            (40.0 + 215.0 * t) as u8,
            (80.0 + 175.0 * t) as u8,
            (200.0 + 55.0 * t) as u8,
        )
    } else {
        let t = (p - 0.5) / 0.5;
        (255, (255.0 - 205.0 * t) as u8, (255.0 - 215.0 * t) as u8)
    };
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// The cell rectangles of a block map, the team and the targets, in a `<g>` whose y axis
/// points up, scaled `scale` pixels per cell.
fn scene_group(
    blocks: &BlockMap,
    uavs: &[UavState],
    targets: &[TargetStatus],
    height: f64,
    scale: f64,
) -> String {
    let mut svg = String::new();
    let size = blocks.block as f64 * scale;
    for (index, &p) in blocks.values.iter().enumerate() {
        let (i, j) = (index % blocks.columns, index / blocks.columns);
        let _ = write!(
            svg,
            r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{}"/>"#,
            i as f64 * size,
            height * scale - (j + 1) as f64 * size,
            size + 0.2,
            size + 0.2,
            colour(p)
        );
    }
    for target in targets {
        let (x, y) = (
            target.position.0 * scale,
            (height - target.position.1) * scale,
        );
        let fill = if target.found_at.is_some() {
            "#000000"
        } else {
            "none"
        };
        let _ = write!(
            svg,
            r##"<rect x="{:.1}" y="{:.1}" width="8" height="8" fill="{fill}" stroke="#000000" stroke-width="1.5"/>"##,
            x - 4.0,
            y - 4.0
        );
    }
    for uav in uavs {
        let (x, y) = (uav.position.0 * scale, (height - uav.position.1) * scale);
        let (dx, dy) = (uav.heading.cos() * 10.0, -uav.heading.sin() * 10.0);
        let _ = write!(
            svg,
            r##"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="#00a050"/><line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{:.1}" stroke="#00a050" stroke-width="2"/>"##,
            x + dx,
            y + dy
        );
    }
    svg
}

/// Room above a heat map: the title line and the key's.
const HEADER: f64 = 40.0;

/// The key under a heat map's title: its colours and marks.
const KEY: &str = r##"<text x="4" y="33" font-family="sans-serif" font-size="11" fill="#404040">P(target): blue 0, white 0.5, red 1; green: UAVs with heading; squares: targets (filled: found)</text>"##;

/// A heat map of `map` at `step` with the team and the targets (found ones filled).
pub fn heatmap_svg(
    map: &ProbabilityMap,
    step: u64,
    uavs: &[UavState],
    targets: &[TargetStatus],
    title: &str,
) -> String {
    let grid = map.grid();
    let scale = 600.0 / grid.width.max(grid.height) as f64;
    let blocks = BlockMap::of(map, usize::MAX);
    let (width, height) = (grid.width as f64 * scale, grid.height as f64 * scale);
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{:.0}" viewBox="0 0 {width:.0} {:.0}"><title>{}</title><text x="4" y="16" font-family="sans-serif" font-size="14">{} - step {step}</text>{KEY}<g transform="translate(0,{HEADER})">{}</g></svg>
"#,
        height + HEADER,
        height + HEADER,
        xml_escape(title),
        xml_escape(title),
        scene_group(&blocks, uavs, targets, grid.height as f64, scale)
    )
}

/// An animated SVG of the frames, one frame per 0.25 s, looping.
pub fn animation_svg(frames: &[Frame], width: usize, height: usize, title: &str) -> String {
    let scale = 600.0 / width.max(height).max(1) as f64;
    let (w, h) = (width as f64 * scale, height as f64 * scale);
    let n = frames.len().max(1);
    let duration = 0.25 * n as f64;
    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{:.0}" viewBox="0 0 {w:.0} {:.0}"><title>{}</title>{KEY}"#,
        h + HEADER,
        h + HEADER,
        xml_escape(title)
    );
    for (index, frame) in frames.iter().enumerate() {
        let start = index as f64 / n as f64;
        let end = (index + 1) as f64 / n as f64;
        // Discrete opacity: visible from its start to the next frame's, hidden otherwise.
        let (values, times) = if index == 0 {
            ("1;0".to_owned(), format!("0;{end:.6}"))
        } else if index + 1 == n {
            ("0;1".to_owned(), format!("0;{start:.6}"))
        } else {
            ("0;1;0".to_owned(), format!("0;{start:.6};{end:.6}"))
        };
        let _ = write!(
            svg,
            r#"<g opacity="{}"><animate attributeName="opacity" calcMode="discrete" values="{values}" keyTimes="{times}" dur="{duration}s" repeatCount="indefinite"/><text x="4" y="16" font-family="sans-serif" font-size="14">{} - step {}</text><g transform="translate(0,{HEADER})">{}</g></g>"#,
            if index == 0 { 1 } else { 0 },
            xml_escape(title),
            frame.step,
            scene_group(
                &frame.blocks,
                &frame.uavs,
                &frame.targets,
                height as f64,
                scale
            )
        );
    }
    svg.push_str("</svg>\n");
    svg
}

fn xml_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Writes `bytes` atomically (mission's [`uavplan_mission::write_atomically`]), naming the
/// file on failure.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    uavplan_mission::write_atomically(path, bytes)
        .with_context(|| format!("{}: cannot write the file", path.display()))
}

/// Runs `uavplan search`.
pub fn run(args: &SearchArgs) -> Result<ExitCode> {
    let scenario = crate::load_search(&args.scenario)?;
    let steps = args.steps.unwrap_or(scenario.steps);
    if let Some(&beyond) = args.heatmaps.iter().find(|&&step| step > steps) {
        let whose = match args.steps {
            Some(_) => format!("--steps {steps}"),
            None => format!("the steps of {}", args.scenario.display()),
        };
        bail!("--heatmaps asks for step {beyond}, but the run ends at step {steps} ({whose})");
    }
    let heatmap_steps = if args.heatmaps.is_empty() {
        vec![0, steps / 2, steps]
    } else {
        args.heatmaps.clone()
    };
    let heatmap_steps = if args.out.is_some() {
        heatmap_steps
    } else {
        Vec::new()
    };
    let run = search_run(&scenario, args.planner, steps, args.seed, &heatmap_steps)
        .with_context(|| args.scenario.display().to_string())?;
    if let Some(directory) = &args.out {
        std::fs::create_dir_all(directory)
            .with_context(|| format!("{}: cannot create the directory", directory.display()))?;
        let title = format!("{} ({})", run.doc.scenario, run.doc.planner);
        for snapshot in &run.heatmaps {
            let svg = heatmap_svg(
                &snapshot.map,
                snapshot.step,
                &snapshot.uavs,
                &snapshot.targets,
                &title,
            );
            let path = directory.join(format!("heatmap-{}.svg", snapshot.step));
            write_atomically(&path, svg.as_bytes())?;
        }
        let grid = scenario.grid;
        let svg = animation_svg(&run.frames, grid.width, grid.height, &title);
        write_atomically(&directory.join("animation.svg"), svg.as_bytes())?;
    }
    match args.format {
        Format::Json => crate::print_json(&run.doc)?,
        Format::Text => crate::print_text(&search_text(&run.doc))?,
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_writes_the_heat_maps_and_the_animation_and_nothing_else() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let directory =
            std::env::temp_dir().join(format!("uavplan-search-out-{}", std::process::id()));
        let args = SearchArgs {
            scenario: root.join("scenarios/search/fig4-11.ron"),
            planner: PlannerArg::Tree,
            steps: Some(12),
            seed: 3,
            out: Some(directory.clone()),
            heatmaps: vec![],
            format: Format::Json,
        };
        assert_eq!(run(&args).unwrap(), ExitCode::SUCCESS);
        let mut names: Vec<String> = std::fs::read_dir(&directory)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(
            names,
            [
                "animation.svg",
                "heatmap-0.svg",
                "heatmap-12.svg",
                "heatmap-6.svg"
            ]
        );
        let animation = std::fs::read_to_string(directory.join("animation.svg")).unwrap();
        assert!(animation.starts_with("<svg") && animation.trim_end().ends_with("</svg>"));
        assert_eq!(animation.matches("<animate ").count(), 13);
        // The key is written once, outside the frames, and in every heat map.
        assert_eq!(animation.matches("P(target): blue 0").count(), 1);
        let heatmap = std::fs::read_to_string(directory.join("heatmap-6.svg")).unwrap();
        assert!(heatmap.contains("- step 6</text>") && heatmap.contains("P(target): blue 0"));
        std::fs::remove_dir_all(&directory).unwrap();
    }

    #[test]
    fn a_bad_search_scenario_is_reported_with_its_place() {
        let directory =
            std::env::temp_dir().join(format!("uavplan-search-bad-{}", std::process::id()));
        std::fs::create_dir_all(&directory).unwrap();
        let path = directory.join("bad.ron");
        std::fs::write(
            &path,
            "(\n  name: \"x\",\n  steps: 5,\n  grid: (width: 10, height: 10),\n  uavs: [(position: (20.0, 1.0), heading: 0.0)],\n  targets: [],\n)",
        )
        .unwrap();
        let args = SearchArgs {
            scenario: path.clone(),
            planner: PlannerArg::Random,
            steps: None,
            seed: 0,
            out: None,
            heatmaps: vec![],
            format: Format::Text,
        };
        let error = run(&args).unwrap_err();
        assert_eq!(
            format!("{error:#}"),
            format!(
                "{}:5:10: uav 0: position (20.0, 1.0) is outside the world",
                path.display()
            )
        );
        std::fs::remove_dir_all(&directory).unwrap();
    }
}
