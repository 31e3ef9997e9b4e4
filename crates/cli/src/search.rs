//! `uavplan search`: runs a search-and-track scenario (thesis ch. 4) with the tree planner or
//! random search, prints the curves (mean uncertainty, targets found, classified, tracked) as
//! text or JSON, and with `--out` writes heat maps of the probability map and an animated SVG
//! of the run.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::ValueEnum;
use serde::Serialize;
use uavplan_mission::{SearchScenario, xml_escape};
use uavplan_search_track::{
    Motion, PlannerKind, ProbabilityMap, Road, SearchSimulation, StepRecord, TargetStatus, UavState,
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
    /// Steps to run, from 1 to 1000000 as in a scenario file (default: the scenario's).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_parser = crate::option_value::whole_number(1..=SearchScenario::MAX_STEPS)
    )]
    pub steps: Option<u64>,
    /// Seed of the sensor, the targets' noise and random search.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write heat maps (`heatmap-<step>.svg`) and `animation.svg` into this directory. Every
    /// picture is drawn and every destination checked before any file is written.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Steps to draw heat maps at, comma-separated, none beyond the last step (default: the
    /// start, the middle, the end). Needs --out. A step past --steps is a usage error (exit
    /// 2); without --steps the last step is the scenario's, known only once the file is read,
    /// so a step past it is an error of the run (exit 1).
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

/// A probability map averaged over square blocks of `block` cells a side (those at the
/// right and top edges cut to the grid).
#[derive(Clone, Debug)]
pub struct BlockMap {
    /// Cells along x.
    pub width: usize,
    /// Cells along y.
    pub height: usize,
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
            width: grid.width,
            height: grid.height,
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

/// The colour of probability `p`: blue at 0, white at 0.5, red at 1, linear in between.
fn colour(p: f64) -> [u8; 3] {
    let p = p.clamp(0.0, 1.0);
    if p < 0.5 {
        let t = p / 0.5;
        [
            (40.0 + 215.0 * t) as u8,
            (80.0 + 175.0 * t) as u8,
            (200.0 + 55.0 * t) as u8,
        ]
    } else {
        let t = (p - 0.5) / 0.5;
        [255, (255.0 - 205.0 * t) as u8, (255.0 - 215.0 * t) as u8]
    }
}

fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// The longest side of the world in a picture, px.
const MAP_SIDE: f64 = 600.0;

/// The smallest square a heat map draws, px: where a cell would be smaller, cells are drawn
/// in blocks of `b x b` with their mean P, `b` the fewest that make a block this wide.
const MIN_CELL_PX: f64 = 2.0;

/// Room above the map: the title line, the key's and the colour bar's name.
const HEADER: f64 = 50.0;

/// Room left of the map, for the y axis's numbers.
const LEFT: f64 = 46.0;

/// Room below the map, for the x axis's numbers.
const BOTTOM: f64 = 26.0;

/// Room right of the map, for the colour bar and its numbers.
const RIGHT: f64 = 84.0;

/// The key under a picture's title: its colours and marks (the roads' only where there are
/// some).
fn key(roads: bool) -> String {
    let marks = if roads {
        "squares: targets by id (black: found, white: not yet); dashed: moving targets' roads"
    } else {
        "squares: targets by id (black: found, white: not yet found)"
    };
    format!(
        r##"<text x="4" y="33" font-family="sans-serif" font-size="11" fill="#404040">green arrows: UAVs; {marks}; axes in cells</text>"##
    )
}

/// The roads of a scenario's moving targets, for [`heatmap_svg`] and [`animation_svg`].
pub fn roads(scenario: &SearchScenario) -> Vec<Road> {
    scenario
        .targets
        .iter()
        .filter_map(|target| match &target.motion {
            Motion::Road(road) => Some(road.clone()),
            Motion::Static(_) => None,
        })
        .collect()
}

/// Where the world of `width x height` cells is drawn: `scale` px per cell, the longest side
/// [`MAP_SIDE`], y up.
#[derive(Clone, Copy, Debug)]
struct Layout {
    width: usize,
    height: usize,
    scale: f64,
}

impl Layout {
    fn of(width: usize, height: usize) -> Layout {
        Layout {
            width,
            height,
            scale: MAP_SIDE / width.max(height).max(1) as f64,
        }
    }

    /// The picture's x of world x.
    fn x(&self, x: f64) -> f64 {
        LEFT + x * self.scale
    }

    /// The picture's y of world y.
    fn y(&self, y: f64) -> f64 {
        HEADER + (self.height as f64 - y) * self.scale
    }

    fn map_width(&self) -> f64 {
        self.width as f64 * self.scale
    }

    fn map_height(&self) -> f64 {
        self.height as f64 * self.scale
    }

    /// The colour bar's height: the map's, within 100 to 300 px.
    fn bar_height(&self) -> f64 {
        self.map_height().clamp(100.0, 300.0)
    }

    /// The whole picture's size.
    fn size(&self) -> (f64, f64) {
        (
            LEFT + self.map_width() + RIGHT,
            HEADER + self.map_height().max(self.bar_height()) + BOTTOM,
        )
    }

    /// The most blocks a side of a heat map has: a block at least [`MIN_CELL_PX`] wide.
    fn heatmap_blocks(&self) -> usize {
        let side = self.width.max(self.height).max(1);
        let block = (MIN_CELL_PX / self.scale).ceil().max(1.0) as usize;
        side.div_ceil(block)
    }
}

/// The opening of a picture: its size, title, key and the colour bar's gradient.
fn svg_open(layout: &Layout, title: &str, roads: bool) -> String {
    let (width, height) = layout.size();
    let stop = |offset: &str, p: f64| {
        format!(
            r#"<stop offset="{offset}" stop-color="{}"/>"#,
            hex(colour(p))
        )
    };
    format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}"><title>{}</title><rect width="{width:.0}" height="{height:.0}" fill="#ffffff"/><defs><linearGradient id="p-scale" x1="0" y1="0" x2="0" y2="1">{}{}{}</linearGradient></defs>{}"##,
        xml_escape(title),
        stop("0", 1.0),
        stop("0.5", 0.5),
        stop("1", 0.0),
        key(roads),
    )
}

/// The title line of a picture at `step`.
fn title_line(title: &str, step: u64) -> String {
    format!(
        r#"<text x="4" y="16" font-family="sans-serif" font-size="14">{} - step {step}</text>"#,
        xml_escape(title)
    )
}

/// Ticks along an axis of `extent` cells: multiples of 1, 2 or 5 times a power of ten, about
/// five of them.
fn ticks(extent: usize) -> Vec<usize> {
    let raw = (extent as f64 / 5.0).max(1.0);
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|&step| step >= raw)
        .unwrap_or(10.0 * power)
        .max(1.0) as usize;
    (0..=extent).step_by(step).collect()
}

/// The frame around the world, the axes' ticks and numbers, and the colour bar with its
/// numbers: what every frame of a picture shares.
fn chrome(layout: &Layout) -> String {
    let mut svg = String::new();
    let (left, top) = (layout.x(0.0), layout.y(layout.height as f64));
    let bottom = layout.y(0.0);
    let _ = write!(
        svg,
        r##"<rect x="{left:.1}" y="{top:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#000000" stroke-width="1"/><g font-family="sans-serif" font-size="10" fill="#404040">"##,
        layout.map_width(),
        layout.map_height()
    );
    for x in ticks(layout.width) {
        let px = layout.x(x as f64);
        let _ = write!(
            svg,
            r##"<line x1="{px:.1}" y1="{bottom:.1}" x2="{px:.1}" y2="{:.1}" stroke="#000000"/><text x="{px:.1}" y="{:.1}" text-anchor="middle">{x}</text>"##,
            bottom + 4.0,
            bottom + 15.0
        );
    }
    for y in ticks(layout.height) {
        let py = layout.y(y as f64);
        let _ = write!(
            svg,
            r##"<line x1="{:.1}" y1="{py:.1}" x2="{left:.1}" y2="{py:.1}" stroke="#000000"/><text x="{:.1}" y="{:.1}" text-anchor="end">{y}</text>"##,
            left - 4.0,
            left - 6.0,
            py + 3.5
        );
    }
    let bar_x = layout.x(layout.width as f64) + 18.0;
    let bar_height = layout.bar_height();
    let _ = write!(
        svg,
        r##"<text x="{bar_x:.1}" y="{:.1}" font-size="11">P(target)</text><rect x="{bar_x:.1}" y="{top:.1}" width="14" height="{bar_height:.1}" fill="url(#p-scale)" stroke="#000000" stroke-width="1"/>"##,
        top - 5.0
    );
    for (p, label) in [(1.0, "1"), (0.5, "0.5"), (0.0, "0")] {
        let py = top + (1.0 - p) * bar_height;
        let _ = write!(
            svg,
            r##"<line x1="{:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#000000"/><text x="{:.1}" y="{:.1}">{label}</text>"##,
            bar_x + 14.0,
            bar_x + 18.0,
            bar_x + 21.0,
            py + 3.5
        );
    }
    svg.push_str("</g>");
    svg
}

/// The squares of a block map: one `<rect>` per run of blocks of one colour along a row.
fn cell_rects(blocks: &BlockMap, layout: &Layout) -> String {
    let mut svg = String::new();
    let block = blocks.block;
    for row in 0..blocks.rows {
        let values = &blocks.values[row * blocks.columns..(row + 1) * blocks.columns];
        let colours: Vec<[u8; 3]> = values.iter().map(|&p| colour(p)).collect();
        let (y0, y1) = (row * block, ((row + 1) * block).min(blocks.height));
        let mut first = 0;
        while first < blocks.columns {
            let fill = colours[first];
            let end = first
                + colours[first..]
                    .iter()
                    .take_while(|&&other| other == fill)
                    .count();
            let (x0, x1) = (first * block, (end * block).min(blocks.width));
            // A little overlap, so that no seam of the background shows between squares.
            let _ = write!(
                svg,
                r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{}"/>"#,
                layout.x(x0 as f64),
                layout.y(y1 as f64),
                (x1 - x0) as f64 * layout.scale + 0.2,
                (y1 - y0) as f64 * layout.scale + 0.2,
                hex(fill)
            );
            first = end;
        }
    }
    svg
}

/// The roads, dashed over a white halo so that they show on every colour of the map.
fn road_lines(roads: &[Road], layout: &Layout) -> String {
    let mut svg = String::new();
    for road in roads {
        let points: Vec<String> = road
            .waypoints
            .iter()
            .map(|p| format!("{:.1},{:.1}", layout.x(p.0), layout.y(p.1)))
            .collect();
        let points = points.join(" ");
        let _ = write!(
            svg,
            r##"<polyline points="{points}" fill="none" stroke="#ffffff" stroke-width="4" stroke-linejoin="round"/><polyline points="{points}" fill="none" stroke="#202020" stroke-width="1.5" stroke-dasharray="6 4" stroke-linejoin="round"/>"##
        );
    }
    svg
}

/// The targets (squares with their ids: black when found, white with a black outline when
/// not yet) and the UAVs (green arrows along their headings).
fn marks(uavs: &[UavState], targets: &[TargetStatus], layout: &Layout) -> String {
    let mut svg = String::new();
    for target in targets {
        let (x, y) = (layout.x(target.position.0), layout.y(target.position.1));
        let (fill, stroke) = if target.found_at.is_some() {
            ("#000000", "#ffffff")
        } else {
            ("#ffffff", "#000000")
        };
        let _ = write!(
            svg,
            r##"<rect x="{:.1}" y="{:.1}" width="10" height="10" fill="{fill}" stroke="{stroke}" stroke-width="1.5"/><text x="{:.1}" y="{:.1}" font-family="sans-serif" font-size="11" fill="#000000" stroke="#ffffff" stroke-width="3" paint-order="stroke">{}</text>"##,
            x - 5.0,
            y - 5.0,
            x + 7.0,
            y - 6.0,
            target.id
        );
    }
    for uav in uavs {
        let (x, y) = (layout.x(uav.position.0), layout.y(uav.position.1));
        // Along the heading, and across it, in the picture (y down).
        let (ux, uy) = (uav.heading.cos(), -uav.heading.sin());
        let (nx, ny) = (-uy, ux);
        let point = |along: f64, across: f64| {
            format!(
                "{:.1},{:.1}",
                x + along * ux + across * nx,
                y + along * uy + across * ny
            )
        };
        let _ = write!(
            svg,
            r##"<polygon points="{} {} {} {}" fill="#00a050" stroke="#003820" stroke-width="1.5" stroke-linejoin="round"/>"##,
            point(11.0, 0.0),
            point(-7.0, 7.0),
            point(-3.0, 0.0),
            point(-7.0, -7.0)
        );
    }
    svg
}

/// A heat map of the snapshot's map with its team and targets and the moving targets'
/// `roads` ([`roads`]), in a frame with axes and a colour bar. Cells narrower than 2 px are
/// drawn in blocks of their mean P, so a heat map has at most `(600 / 2)^2` squares whatever
/// the grid.
pub fn heatmap_svg(snapshot: &Snapshot, roads: &[Road], title: &str) -> String {
    let grid = snapshot.map.grid();
    let layout = Layout::of(grid.width, grid.height);
    let blocks = BlockMap::of(&snapshot.map, layout.heatmap_blocks());
    format!(
        "{}{}{}{}{}{}</svg>\n",
        svg_open(&layout, title, !roads.is_empty()),
        title_line(title, snapshot.step),
        cell_rects(&blocks, &layout),
        road_lines(roads, &layout),
        chrome(&layout),
        marks(&snapshot.uavs, &snapshot.targets, &layout)
    )
}

/// An animated SVG of the frames, one frame per 0.25 s, looping, each with the `roads` over
/// its map and under its marks; the frame, the axes and the colour bar are drawn once, over
/// the frames.
pub fn animation_svg(
    frames: &[Frame],
    roads: &[Road],
    width: usize,
    height: usize,
    title: &str,
) -> String {
    let layout = Layout::of(width, height);
    let n = frames.len().max(1);
    let duration = 0.25 * n as f64;
    let mut svg = svg_open(&layout, title, !roads.is_empty());
    let roads = road_lines(roads, &layout);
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
            r#"<g opacity="{}"><animate attributeName="opacity" calcMode="discrete" values="{values}" keyTimes="{times}" dur="{duration}s" repeatCount="indefinite"/>{}{}{roads}{}</g>"#,
            if index == 0 { 1 } else { 0 },
            title_line(title, frame.step),
            cell_rects(&frame.blocks, &layout),
            marks(&frame.uavs, &frame.targets, &layout)
        );
    }
    svg.push_str(&chrome(&layout));
    svg.push_str("</svg>\n");
    svg
}

/// The steps the heat maps are drawn at: `--heatmaps`, or the start, the middle and the end.
fn heatmap_steps(args: &SearchArgs, steps: u64) -> Vec<u64> {
    if args.out.is_none() {
        Vec::new()
    } else if args.heatmaps.is_empty() {
        let mut chosen = vec![0, steps / 2, steps];
        chosen.dedup();
        chosen
    } else {
        args.heatmaps.clone()
    }
}

/// The names of the files `--out` writes, in the order they are written.
fn picture_names(heatmap_steps: &[u64]) -> Vec<String> {
    let mut names: Vec<String> = heatmap_steps
        .iter()
        .map(|step| format!("heatmap-{step}.svg"))
        .collect();
    names.push("animation.svg".to_owned());
    names
}

impl SearchArgs {
    /// What clap cannot check: a heat map asked for past `--steps`.
    pub fn misuse(&self) -> Option<String> {
        let steps = self.steps?;
        let beyond = self.heatmaps.iter().find(|&&step| step > steps)?;
        Some(format!(
            "--heatmaps asks for step {beyond}, but --steps {steps} ends the run at step {steps}"
        ))
    }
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
    let heatmap_steps = heatmap_steps(args, steps);
    // The destinations are checked before the run too, so that a long run is not flown for
    // nothing; they are checked again before anything is written.
    if let Some(directory) = &args.out {
        crate::check_out_directory(directory, &picture_names(&heatmap_steps))?;
    }
    let run = search_run(&scenario, args.planner, steps, args.seed, &heatmap_steps)
        .with_context(|| args.scenario.display().to_string())?;
    // The result first: the run is done whatever happens to its pictures.
    match args.format {
        Format::Json => crate::print_json(&run.doc)?,
        Format::Text => crate::print_text(&search_text(&run.doc))?,
    }
    if let Some(directory) = &args.out {
        let title = format!("{} ({})", run.doc.scenario, run.doc.planner);
        let roads = roads(&scenario);
        let mut pictures: Vec<(String, String)> = run
            .heatmaps
            .iter()
            .map(|snapshot| {
                (
                    format!("heatmap-{}.svg", snapshot.step),
                    heatmap_svg(snapshot, &roads, &title),
                )
            })
            .collect();
        let grid = scenario.grid;
        pictures.push((
            "animation.svg".to_owned(),
            animation_svg(&run.frames, &roads, grid.width, grid.height, &title),
        ));
        crate::write_out_files(directory, &pictures)?;
        let names: Vec<String> = pictures.into_iter().map(|(name, _)| name).collect();
        let stale = crate::remove_earlier_pictures(directory, "heatmap-", &names)?;
        eprintln!(
            "note: wrote {} to {}: {}",
            crate::output::count(names.len(), "picture"),
            directory.display(),
            names.join(", ")
        );
        if !stale.is_empty() {
            eprintln!(
                "note: removed {} of an earlier run from {}: {}",
                crate::output::count(stale.len(), "heat map"),
                directory.display(),
                stale.join(", ")
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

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
        // The key, the frame and the colour bar are written once, outside the frames, and
        // in every heat map.
        for once in [
            "green arrows: UAVs",
            "url(#p-scale)",
            r##"fill="none" stroke="#000000""##,
        ] {
            assert_eq!(animation.matches(once).count(), 1, "{once}");
        }
        let heatmap = std::fs::read_to_string(directory.join("heatmap-6.svg")).unwrap();
        assert!(heatmap.contains("- step 6</text>") && heatmap.contains("green arrows: UAVs"));
        std::fs::remove_dir_all(&directory).unwrap();
    }

    /// A snapshot of `map` at step 0 with neither UAVs nor targets.
    fn bare(map: ProbabilityMap) -> Snapshot {
        Snapshot {
            step: 0,
            map,
            uavs: vec![],
            targets: vec![],
        }
    }

    /// A map of `width x height` cells whose P varies from cell to cell, so that no two
    /// neighbours share a colour.
    fn varied_map(width: usize, height: usize) -> ProbabilityMap {
        let mut map = ProbabilityMap::uniform(uavplan_search_track::Grid { width, height }, 0.5);
        for cell in 0..width * height {
            map.set(cell, (cell * 7919 % 1013) as f64 / 1012.0);
        }
        map
    }

    /// A 1000 x 1000 grid drew a million `<rect>`s per heat map (66 MB), most under a pixel.
    #[test]
    fn cells_under_two_pixels_are_drawn_in_blocks_of_their_mean() {
        let svg = heatmap_svg(&bare(varied_map(1000, 1000)), &[], "big");
        let squares = svg.matches("<rect").count();
        // 250 x 250 blocks of 4 x 4 cells (2.4 px), and the background, frame and bar.
        assert!(squares <= 250 * 250 + 3, "{squares} squares");
        assert!(squares > 250 * 200, "{squares} squares");
        assert!(svg.len() < 6_000_000, "{} bytes", svg.len());
        assert!(
            svg.contains(r#"width="2.6" height="2.6""#),
            "4 cells of 0.6 px, and the overlap"
        );
        // At 6 px a cell, every cell is its own square.
        let small = heatmap_svg(&bare(varied_map(100, 100)), &[], "small");
        assert_eq!(small.matches("<rect").count(), 100 * 100 + 3);
        // A map of one P is one square per row.
        let flat = ProbabilityMap::uniform(
            uavplan_search_track::Grid {
                width: 1000,
                height: 1000,
            },
            0.5,
        );
        let svg = heatmap_svg(&bare(flat), &[], "flat");
        assert_eq!(svg.matches("<rect").count(), 250 + 3);
    }

    #[test]
    fn blocks_at_the_edges_are_cut_to_the_grid() {
        let map = varied_map(10, 7);
        let blocks = BlockMap::of(&map, 4);
        assert_eq!((blocks.block, blocks.columns, blocks.rows), (3, 4, 3));
        // The last column holds cell 9 only, the top row cell row 6 only.
        let top_right = blocks.values[2 * 4 + 3];
        assert_eq!(top_right, map.get(6 * 10 + 9));
        let layout = Layout::of(10, 7);
        let svg = cell_rects(&blocks, &layout);
        let last = svg.rsplit("<rect").next().unwrap();
        // x = 46 + 9 * 60, 1 cell wide (plus the overlap), 1 cell high at the top.
        assert!(
            last.contains(r#"x="586.0" y="50.0" width="60.2" height="60.2""#),
            "{last}"
        );
    }

    #[test]
    fn targets_have_ids_and_unfound_ones_are_white_squares_outlined_in_black() {
        let map = ProbabilityMap::uniform(
            uavplan_search_track::Grid {
                width: 100,
                height: 50,
            },
            0.5,
        );
        let target = |id, found_at| TargetStatus {
            id,
            position: uavplan_search_track::Position(10.0, 20.0),
            moving: false,
            found_at,
            tracked: false,
            class: None,
            estimate: None,
        };
        let uav = UavState {
            position: uavplan_search_track::Position(50.0, 25.0),
            heading: 0.0,
        };
        let snapshot = Snapshot {
            step: 3,
            map,
            uavs: vec![uav],
            targets: vec![target(7, None), target(8, Some(2))],
        };
        let svg = heatmap_svg(&snapshot, &[], "marks");
        assert!(!svg.contains("<polyline") && !svg.contains("roads"));
        assert!(
            svg.contains(r##"fill="#ffffff" stroke="#000000" stroke-width="1.5"/><text x="113.0" y="224.0" "##),
            "{svg}"
        );
        assert!(svg.contains(r##"paint-order="stroke">7</text>"##));
        assert!(svg.contains(r##"fill="#000000" stroke="#ffffff" stroke-width="1.5"/>"##));
        assert!(svg.contains(r##"paint-order="stroke">8</text>"##));
        // The UAV: an arrow 18 px long pointing along +x from (346, 200).
        assert!(
            svg.contains(r#"<polygon points="357.0,200.0 339.0,207.0 343.0,200.0 339.0,193.0""#),
            "{svg}"
        );
        // Axes every 20 cells along x, every 10 along y; the colour bar from 1 to 0.
        assert!(svg.contains(r#"text-anchor="middle">100</text>"#));
        assert!(svg.contains(r#"text-anchor="end">50</text>"#));
        assert!(svg.contains(">P(target)</text>") && svg.contains(">0.5</text>"));
        assert_eq!(ticks(100), [0, 20, 40, 60, 80, 100]);
        assert_eq!(ticks(50), [0, 10, 20, 30, 40, 50]);
        assert_eq!(ticks(3), [0, 1, 2, 3]);
        assert_eq!(ticks(1000), [0, 200, 400, 600, 800, 1000]);
    }

    /// A moving target's road is drawn dashed over a white halo, named in the key, in the
    /// heat maps and in every frame of the animation.
    #[test]
    fn moving_targets_roads_are_drawn_and_keyed() {
        let grid = uavplan_search_track::Grid {
            width: 100,
            height: 50,
        };
        let road = Road {
            waypoints: vec![
                uavplan_search_track::Position(0.0, 0.0),
                uavplan_search_track::Position(50.0, 25.0),
            ],
            speed: 1.0,
            noise: 0.0,
        };
        let svg = heatmap_svg(
            &bare(ProbabilityMap::uniform(grid, 0.5)),
            std::slice::from_ref(&road),
            "roads",
        );
        // 6 px a cell: (0, 0) is at (46, 350), (50, 25) at (346, 200).
        let points = r#"points="46.0,350.0 346.0,200.0""#;
        assert!(
            svg.contains(&format!(
                r##"<polyline {points} fill="none" stroke="#ffffff" stroke-width="4""##
            )),
            "{svg}"
        );
        assert!(svg.contains(&format!(r##"<polyline {points} fill="none" stroke="#202020" stroke-width="1.5" stroke-dasharray="6 4""##)));
        assert!(svg.contains("dashed: moving targets' roads"));
        // Over the map's squares, under the frame.
        let road_at = svg.find("<polyline").unwrap();
        assert!(svg.find("<rect x=\"46.0\"").unwrap() < road_at);
        assert!(
            road_at
                < svg
                    .find(r##"fill="none" stroke="#000000" stroke-width="1"/>"##)
                    .unwrap()
        );
        let frames = vec![
            Frame {
                step: 0,
                blocks: BlockMap::of(&ProbabilityMap::uniform(grid, 0.5), 50),
                uavs: vec![],
                targets: vec![],
            };
            2
        ];
        let animation = animation_svg(&frames, &[road], grid.width, grid.height, "roads");
        assert_eq!(animation.matches(points).count(), 4);
        assert_eq!(
            animation.matches("dashed: moving targets' roads").count(),
            1
        );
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
