//! `uavplan robust-path`, `robust-compare` and `gen-graph`: the robust shortest paths of
//! thesis ch. 3 on graph files (`docs/robust-graph-format.md`).

use std::path::{Path as FilePath, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, ValueEnum};
use serde::Serialize;
use uavplan_geom::ShortNumber;
use uavplan_mission::{TextPosition, without_byte_order_mark};
use uavplan_robust_path::generators::{
    MAX_GENERATED_NODES, Thesis36Params, Thesis37Params, thesis_3_6, thesis_3_7,
};
use uavplan_robust_path::{
    FilePart, GraphError, MAX_SAMPLES, MilpOptions, MilpStatus, Path, PlanError, RobustProblem,
    UncertainGraph, arsp_for_beta, arsp_route, bertsimas_sim_pruned, evaluate_paths, nominal_path,
    path_stats, rdsp,
};

use crate::Format;

/// `uavplan robust-path`. One of `--alpha` and `--beta` is needed, which clap's
/// `required_unless_present` would word as "--alpha is required": [`RobustPathArgs::misuse`]
/// says so instead.
#[derive(Debug, Args)]
#[command(
    group(clap::ArgGroup::new("weight").args(["alpha", "beta"])),
    override_usage = "uavplan robust-path <GRAPH> (--alpha <ALPHA> | --beta <BETA>) [OPTIONS]"
)]
pub struct RobustPathArgs {
    /// The graph file (.json or .ron).
    pub graph: PathBuf,
    /// Weight on variance: ARSP minimises mean + alpha * variance (sec. 3.5).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_parser = crate::option_value::non_negative_number
    )]
    pub alpha: Option<f64>,
    /// Confidence weight: alpha is chosen for mean + beta * sigma by eq. 3.11.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_parser = crate::option_value::non_negative_number
    )]
    pub beta: Option<f64>,
    /// Origin node (default: the file's origin).
    #[arg(long)]
    pub from: Option<usize>,
    /// Goal node (default: the file's goal).
    #[arg(long)]
    pub to: Option<usize>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// `uavplan robust-compare`.
#[derive(Debug, Args)]
pub struct RobustCompareArgs {
    /// The graph file (.json or .ron).
    pub graph: PathBuf,
    /// ARSP's weight on variance (the thesis's sec. 3.6.3: 3).
    #[arg(
        long,
        default_value_t = 3.0,
        allow_negative_numbers = true,
        value_parser = crate::option_value::non_negative_number
    )]
    pub alpha: f64,
    /// Bertsimas-Sim's budget of deviating arcs (the thesis: 8).
    #[arg(
        long,
        default_value_t = 8.0,
        allow_negative_numbers = true,
        value_parser = crate::option_value::non_negative_number
    )]
    pub gamma: f64,
    /// Monte Carlo realizations (the thesis: 2000; at most 10^8).
    #[arg(
        long,
        default_value_t = 2000,
        allow_negative_numbers = true,
        value_parser = crate::option_value::whole_number(1..=MAX_SAMPLES)
    )]
    pub samples: usize,
    /// Seed of the realizations.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// RDSP's time limit in seconds.
    #[arg(
        long,
        default_value_t = 60.0,
        allow_negative_numbers = true,
        value_parser = crate::option_value::seconds
    )]
    pub time_limit: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// Which generator `gen-graph` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum GraphKind {
    /// The random graphs of sec. 3.6.3 (Table 3.1 arc counts).
    #[value(name = "thesis-3.6")]
    Thesis36,
    /// The 250-node graph of sec. 3.7.
    #[value(name = "thesis-3.7")]
    Thesis37,
}

/// Graph file formats.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum GraphFormat {
    /// JSON.
    #[default]
    Json,
    /// RON.
    Ron,
}

/// `uavplan gen-graph`.
#[derive(Debug, Args)]
pub struct GenGraphArgs {
    /// Which graph.
    #[arg(long, value_enum)]
    pub kind: GraphKind,
    /// Number of nodes, from 2 to 5000 (thesis-3.6 only, default 50; thesis-3.7 has 250).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_parser = crate::option_value::whole_number(2..=MAX_GENERATED_NODES)
    )]
    pub nodes: Option<usize>,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: GraphFormat,
}

/// The nodes of a `thesis-3.6` graph unless `--nodes` says otherwise.
pub const DEFAULT_NODES: usize = 50;

impl GenGraphArgs {
    /// What is wrong with these options together, which clap cannot see: `--nodes` with a
    /// kind of a fixed size.
    pub fn misuse(&self) -> Option<String> {
        match (self.kind, self.nodes) {
            (GraphKind::Thesis37, Some(_)) => Some(
                "--nodes does not apply to --kind thesis-3.7, which has the thesis's 250 nodes"
                    .to_owned(),
            ),
            _ => None,
        }
    }
}

/// What `robust-path` says without `--alpha` or `--beta`.
const NO_WEIGHT: &str = "one of --alpha or --beta is needed";

impl RobustPathArgs {
    /// What is wrong with these options together, which clap cannot see: neither `--alpha`
    /// nor `--beta` (clap refuses both).
    pub fn misuse(&self) -> Option<String> {
        (self.alpha.is_none() && self.beta.is_none()).then(|| NO_WEIGHT.to_owned())
    }
}

/// Reads a graph file, choosing the parser by extension. Errors name the file and, where
/// they are about one part of it (a syntax error, an arc, a node, the origin or goal), the
/// line and column of that part: `graph.json:12:5: arc 3 (2 -> 3): lower 3 is above upper 1`.
/// When the file is a scenario instead, a last line says which command takes it.
pub fn load_graph(path: &FilePath) -> Result<RobustProblem> {
    crate::noting_other_kind(read_graph(path), path, crate::FileKind::Graph)
}

/// [`load_graph`] without the note.
pub(crate) fn read_graph(path: &FilePath) -> Result<RobustProblem> {
    let bytes =
        std::fs::read(path).with_context(|| format!("{}: cannot read the file", path.display()))?;
    let text = uavplan_mission::utf8_text(bytes)
        .map_err(|error| anyhow::anyhow!("{}:{error}", path.display()))?;
    // Skipped here too, so that the positions found in the text below are the parser's.
    let text = without_byte_order_mark(&text);
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let parsed = match extension.as_deref() {
        Some("json") => RobustProblem::from_json_str(text),
        Some("ron") => RobustProblem::from_ron_str(text),
        _ => bail!(
            "{}: unknown graph format: expected a .json or .ron file",
            path.display()
        ),
    };
    parsed.map_err(|error| {
        // A syntax error carries its position; any other error about one part of the file
        // is found in the text.
        let (position, message) = match &error {
            GraphError::Parse {
                line,
                column,
                message,
                ..
            } => (
                Some(TextPosition {
                    line: *line,
                    column: *column,
                }),
                message.clone(),
            ),
            _ => (
                error.file_part().and_then(|part| match part {
                    FilePart::Arc(index) => TextPosition::of_element(text, "arcs", index),
                    FilePart::Node(index) => TextPosition::of_element(text, "nodes", index),
                    FilePart::Field(field) => TextPosition::of_field(text, field),
                }),
                error.to_string(),
            ),
        };
        let file = path.display();
        match position {
            Some(position) => anyhow!("{file}:{position}: {message}"),
            None => anyhow!("{file}: {message}"),
        }
    })
}

/// A route as `robust-path` prints it.
#[derive(Debug, Serialize)]
pub struct RouteDoc {
    /// Nodes from origin to goal.
    pub path: Vec<usize>,
    /// Mean cost.
    pub mean: f64,
    /// Cost variance.
    pub variance: f64,
    /// ARSP's objective, mean + alpha * variance.
    pub objective: f64,
    /// The alpha used.
    pub alpha: f64,
    /// The beta asked for, when alpha was chosen from it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta: Option<f64>,
}

/// A number of a table or a summary: with a fixed number of decimals while that is short
/// (magnitudes below 1e12), else with an exponent and at most as many decimals, trailing
/// zeros dropped (`8.320636e298`, `1e308`), so that an alpha of 1e308 and the objective it
/// gives are a few characters, not 300 digits. The JSON keeps every digit.
struct Fixed(f64, usize);

impl std::fmt::Display for Fixed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let Fixed(x, decimals) = *self;
        if !x.is_finite() {
            return write!(f, "{}", ShortNumber(x));
        }
        if x.abs() < 1e12 {
            return write!(f, "{x:.decimals$}");
        }
        let text = format!("{x:.decimals$e}");
        let (mantissa, exponent) = text.split_once('e').expect("`e` formatting has an e");
        let mantissa = if mantissa.contains('.') {
            mantissa.trim_end_matches('0').trim_end_matches('.')
        } else {
            mantissa
        };
        write!(f, "{mantissa}e{exponent}")
    }
}

impl RouteDoc {
    /// The route for people: the path, its moments and objective, and where alpha came from
    /// (with `--beta`, also the confidence bound mean + beta * sigma that alpha stands for).
    pub fn text(&self) -> String {
        let mut text = format!(
            "path {:?}\nmean {}  variance {}  objective {}  alpha {}",
            self.path,
            Fixed(self.mean, 6),
            Fixed(self.variance, 6),
            Fixed(self.objective, 6),
            Fixed(self.alpha, 6)
        );
        if let Some(beta) = self.beta {
            text += &format!(
                " (eq. 3.11, for beta {})\nmean + beta * sigma {}",
                ShortNumber(beta),
                Fixed(self.mean + beta * self.variance.sqrt(), 6)
            );
        }
        text
    }
}

/// A planner's error on a graph file, with the file; an alpha or a beta too large for the
/// graph is named as the option it came from.
fn planner_error(error: PlanError, file: &FilePath) -> anyhow::Error {
    let file = file.display();
    match error {
        PlanError::AlphaTooLarge {
            alpha,
            arc,
            from,
            to,
        } => anyhow!(
            "--alpha {} is too large for {file}: the ARSP weight mean + alpha * variance of \
             arc {arc} ({from} -> {to}), or of a path through it, overflows to infinity",
            ShortNumber(alpha)
        ),
        PlanError::BetaTooLarge {
            beta,
            sigma_sum,
            alpha,
        } => anyhow!(
            "--beta {} is too large for {file}: eq. 3.11 gives alpha = beta / (sigma_H + \
             sigma_L) = {} / {} = {}, and ARSP's weight mean + alpha * variance overflows to \
             infinity",
            ShortNumber(beta),
            ShortNumber(beta),
            ShortNumber(sigma_sum),
            ShortNumber(alpha)
        ),
        error => anyhow!(error).context(file.to_string()),
    }
}

/// The error of a goal the origin does not reach, the same for every command.
fn unreachable(file: &FilePath, origin: usize, goal: usize) -> anyhow::Error {
    anyhow!(
        "{}: node {goal} cannot be reached from node {origin}",
        file.display()
    )
}

/// The node `--{option}` names, or `default` without it: refused, with the graph's nodes,
/// unless the graph has it.
fn node_option(
    problem: &RobustProblem,
    file: &FilePath,
    option: &str,
    node: Option<usize>,
    default: usize,
) -> Result<usize> {
    let Some(node) = node else {
        return Ok(default);
    };
    let count = problem.graph().node_count();
    if node < count {
        return Ok(node);
    }
    let nodes = match count {
        0 => "it has none".to_owned(),
        1 => "its only node is 0".to_owned(),
        count => format!("its nodes are 0 to {}", count - 1),
    };
    bail!(
        "--{option} {node} is not a node of {}: {nodes}",
        file.display()
    )
}

/// Runs `robust-path`. A goal the origin does not reach is an error naming both nodes.
pub fn robust_path(args: &RobustPathArgs) -> Result<RouteDoc> {
    let problem = load_graph(&args.graph)?;
    let origin = node_option(&problem, &args.graph, "from", args.from, problem.origin())?;
    let goal = node_option(&problem, &args.graph, "to", args.to, problem.goal())?;
    let graph = problem.graph();
    let failed = |error| planner_error(error, &args.graph);
    let (route, beta) = match (args.alpha, args.beta) {
        (Some(alpha), _) => (
            arsp_route(graph, origin, goal, alpha).map_err(failed)?,
            None,
        ),
        (None, Some(beta)) => (
            arsp_for_beta(graph, origin, goal, beta)
                .map_err(failed)?
                .map(|(_, route)| route),
            Some(beta),
        ),
        (None, None) => bail!(NO_WEIGHT),
    };
    let r = route.ok_or_else(|| unreachable(&args.graph, origin, goal))?;
    Ok(RouteDoc {
        path: r.path.nodes().to_vec(),
        mean: r.mean,
        variance: r.variance,
        objective: r.objective,
        alpha: r.alpha,
        beta,
    })
}

/// One algorithm's line in `robust-compare`.
#[derive(Debug, Serialize)]
pub struct AlgorithmDoc {
    /// Nodes from origin to goal; `null` when the algorithm found none.
    pub path: Option<Vec<usize>>,
    /// The algorithm's own criterion on its path.
    pub objective: Option<f64>,
    /// Monte Carlo mean of the path's cost.
    pub mc_mean: Option<f64>,
    /// Monte Carlo standard deviation of the path's cost.
    pub mc_sd: Option<f64>,
    /// Planning time.
    pub seconds: f64,
    /// For RDSP: how HiGHS ended.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub status: Option<MilpStatus>,
}

/// `robust-compare`'s document (README "Commands" lists its keys).
#[derive(Debug, Serialize)]
pub struct CompareDoc {
    /// Keyed `nominal`, `arsp`, `bertsimas_sim`, `rdsp`.
    pub algorithms: std::collections::BTreeMap<&'static str, AlgorithmDoc>,
    /// Realizations used.
    pub samples: usize,
    /// Seed of the realizations.
    pub seed: u64,
    /// ARSP's weight on variance.
    pub alpha: f64,
    /// Bertsimas-Sim's budget of deviating arcs.
    pub gamma: f64,
    /// RDSP's time limit in seconds.
    pub time_limit: f64,
}

impl CompareDoc {
    /// The table for people: one line per algorithm in the thesis's order, each with its own
    /// criterion, the Monte Carlo moments, the planning time, RDSP's status and the path;
    /// then what each criterion is.
    pub fn text(&self) -> String {
        let mut text = format!(
            "{:<14} {:>10} {:>10} {:>10} {:>10}  {:<10}  path\n",
            "algorithm", "objective", "mc mean", "mc sd", "ms", "status"
        );
        let cell = |v: Option<f64>| v.map_or("-".to_owned(), |v| Fixed(v, 4).to_string());
        for name in ["nominal", "arsp", "bertsimas_sim", "rdsp"] {
            let Some(a) = self.algorithms.get(name) else {
                continue;
            };
            text += &format!(
                "{:<14} {:>10} {:>10} {:>10} {:>10.3}  {:<10}  {}\n",
                name,
                cell(a.objective),
                cell(a.mc_mean),
                cell(a.mc_sd),
                a.seconds * 1e3,
                a.status.map_or(String::new(), |s| s.to_string()),
                a.path
                    .as_ref()
                    .map_or("none".to_owned(), |p| format!("{p:?}")),
            );
        }
        text += &format!(
            "objective, by algorithm: nominal the mean, arsp mean + {} * variance,\n  \
             bertsimas_sim the worst case with {} arcs at their upper bound, rdsp the largest \
             regret\nmc mean, mc sd: of the path's cost over {} realizations\n",
            ShortNumber(self.alpha),
            ShortNumber(self.gamma),
            self.samples
        );
        text
    }
}

/// One algorithm's result before evaluation: name, path, objective, seconds, MILP status.
type Entry = (
    &'static str,
    Option<Path>,
    Option<f64>,
    f64,
    Option<MilpStatus>,
);

fn timed<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let start = Instant::now();
    let value = f();
    (value, start.elapsed().as_secs_f64())
}

/// Runs `robust-compare`. A goal the origin does not reach is an error naming both nodes, as
/// in `robust-path`.
pub fn robust_compare(args: &RobustCompareArgs) -> Result<CompareDoc> {
    let time_limit = crate::seconds_option("time-limit", args.time_limit)?;
    let problem = load_graph(&args.graph)?;
    let (origin, goal) = (problem.origin(), problem.goal());
    let graph: &UncertainGraph = problem.graph();
    let context = || args.graph.display().to_string();
    let failed = |error| planner_error(error, &args.graph);
    let (nominal, t_nominal) = timed(|| nominal_path(graph, origin, goal));
    // Every planner finds a path when the nominal one does: without one there is nothing
    // to compare.
    let nominal = nominal
        .map_err(failed)?
        .ok_or_else(|| unreachable(&args.graph, origin, goal))?;
    let (arsp, t_arsp) = timed(|| arsp_route(graph, origin, goal, args.alpha));
    let arsp = arsp.map_err(failed)?;
    let (bs, t_bs) = timed(|| bertsimas_sim_pruned(graph, origin, goal, args.gamma));
    let bs = bs.map_err(failed)?;
    let options = MilpOptions {
        time_limit: Some(time_limit),
        ..MilpOptions::default()
    };
    let (rd, t_rd) = timed(|| rdsp(graph, origin, goal, &options));
    let rd = rd.map_err(failed)?;

    let entries: Vec<Entry> = vec![
        (
            "nominal",
            Some(nominal.clone()),
            Some(path_stats(graph, &nominal).mean),
            t_nominal,
            None,
        ),
        (
            "arsp",
            arsp.as_ref().map(|r| r.path.clone()),
            arsp.as_ref().map(|r| r.objective),
            t_arsp,
            None,
        ),
        (
            "bertsimas_sim",
            bs.as_ref().map(|r| r.path.clone()),
            bs.as_ref().map(|r| r.objective),
            t_bs,
            None,
        ),
        ("rdsp", rd.path.clone(), rd.objective, t_rd, Some(rd.status)),
    ];
    let found: Vec<Path> = entries.iter().filter_map(|e| e.1.clone()).collect();
    let mut costs = evaluate_paths(graph, &found, args.samples, args.seed)
        .with_context(context)?
        .into_iter();
    let mut algorithms = std::collections::BTreeMap::new();
    for (name, path, objective, seconds, status) in entries {
        let distribution = path.as_ref().and_then(|_| costs.next());
        algorithms.insert(
            name,
            AlgorithmDoc {
                path: path.map(|p| p.nodes().to_vec()),
                objective,
                mc_mean: distribution.as_ref().map(|d| d.mean),
                mc_sd: distribution.as_ref().map(|d| d.sd),
                seconds,
                status,
            },
        );
    }
    Ok(CompareDoc {
        algorithms,
        samples: args.samples,
        seed: args.seed,
        alpha: args.alpha,
        gamma: args.gamma,
        time_limit: args.time_limit,
    })
}

/// Runs `gen-graph`: the generated problem as file text.
pub fn gen_graph(args: &GenGraphArgs) -> Result<String> {
    let problem = match args.kind {
        GraphKind::Thesis36 => {
            let nodes = args.nodes.unwrap_or(DEFAULT_NODES);
            thesis_3_6(&Thesis36Params::new(nodes, args.seed))?
        }
        GraphKind::Thesis37 => {
            if let Some(misuse) = args.misuse() {
                bail!(misuse);
            }
            thesis_3_7(&Thesis37Params::thesis(args.seed))?
        }
    };
    Ok(match args.format {
        GraphFormat::Json => problem.to_json_string()?,
        GraphFormat::Ron => problem.to_ron_string()?,
    })
}

#[cfg(test)]
mod tests {
    use super::Fixed;

    #[test]
    fn fixed_numbers_stay_short() {
        for (x, decimals, text) in [
            (1.5, 6, "1.500000"),
            (0.0, 4, "0.0000"),
            (20_377_068_324.339_73, 6, "20377068324.339729"),
            (1e308, 6, "1e308"),
            (8.320_636_232_438_728e298, 6, "8.320636e298"),
            (-2.5e12, 4, "-2.5e12"),
            (f64::INFINITY, 4, "inf"),
            (f64::NAN, 4, "NaN"),
        ] {
            assert_eq!(Fixed(x, decimals).to_string(), text, "{x:e}");
        }
    }
}
