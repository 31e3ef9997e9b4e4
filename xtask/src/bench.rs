//! `cargo xtask bench`: runs criterion benchmarks and summarises their medians as Markdown tables
//! with the speed-up ratios the thesis argues about (incremental against from-scratch cost maps).
//!
//! Convention shared with the benchmark authors: criterion groups are named `<bench>-<event>`
//! (`costmap-pop_up_obstacle`), function ids are among [`KNOWN_FUNCTIONS`], and the parameter is
//! the problem size (for the cost map, the obstacle count). Criterion then writes
//! `<criterion dir>/<group>/<function>/<param>/new/estimates.json`, whose `median.point_estimate`
//! is in nanoseconds.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

use anyhow::{Context as _, Result, bail};

use crate::{command, prereqs};

/// The function ids in the order their columns appear; any others follow, sorted.
const KNOWN_FUNCTIONS: [&str; 5] = [
    "incremental",
    "scratch",
    "refresh",
    "full_dijkstra",
    "oracle",
];

/// The ratio columns: (numerator, denominator), shown when some row has both.
const RATIOS: [(&str, &str); 3] = [
    ("scratch", "incremental"),
    ("full_dijkstra", "refresh"),
    ("oracle", "scratch"),
];

/// The package whose bench target `name` is: `uavplan-NAME`, except where a crate's name is
/// longer than its benchmark's.
fn bench_package(name: &str) -> String {
    match name {
        "search" => "uavplan-search-track".to_owned(),
        "robust" => "uavplan-robust-path".to_owned(),
        "rhta" => "uavplan-rhta".to_owned(),
        other => format!("uavplan-{other}"),
    }
}

/// Runs the benchmarks, then prints and writes the summary.
pub(crate) fn run(root: &Path, name: Option<&str>, criterion_args: &[String]) -> Result<()> {
    // The mission, rhta and robust benchmarks link HiGHS, which builds with cmake and libclang.
    prereqs::run(prereqs::Need::Build)?;
    let started = SystemTime::now();
    let mut bench = command::cargo();
    bench.current_dir(root).arg("bench");
    match name {
        Some(name) => {
            bench.args(["-p", &bench_package(name), "--bench", name]);
        }
        // Bench targets only: criterion's arguments would confuse libtest's harness.
        None => {
            bench.args(["--workspace", "--benches"]);
        }
    }
    if !criterion_args.is_empty() {
        bench.arg("--").args(criterion_args);
    }
    command::run(&mut bench)?;

    let criterion_dir = criterion_dir(root);
    // Coarse file-system clocks: accept files written slightly before we started.
    let since = started.checked_sub(Duration::from_secs(2));
    let mut results = collect(&criterion_dir, since)?;
    if let Some(name) = name {
        let prefix = format!("{name}-");
        results.retain(|result| result.group == name || result.group.starts_with(&prefix));
    }
    if results.is_empty() {
        bail!(
            "the benchmarks wrote no fresh results under {}{}",
            criterion_dir.display(),
            name.map(|name| format!(" for groups named `{name}-*`"))
                .unwrap_or_default()
        );
    }
    let markdown = render(&results, param_label(name));
    println!();
    println!("{markdown}");
    let report = root.join("target").join(match name {
        Some(name) => format!("bench-{name}.md"),
        None => "bench.md".to_owned(),
    });
    fs::create_dir_all(report.parent().unwrap_or(root))?;
    fs::write(&report, &markdown).with_context(|| format!("writing {}", report.display()))?;
    println!("written {}", report.display());
    Ok(())
}

fn param_label(name: Option<&str>) -> &'static str {
    match name {
        Some("costmap") => "obstacles",
        _ => "param",
    }
}

/// Where criterion writes: `$CRITERION_HOME`, else `<target dir>/criterion`.
fn criterion_dir(root: &Path) -> PathBuf {
    if let Some(home) = std::env::var_os("CRITERION_HOME") {
        return root.join(home);
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| root.join("target"), |dir| root.join(dir));
    target.join("criterion")
}

/// One benchmark's median.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BenchResult {
    pub(crate) group: String,
    pub(crate) function: String,
    /// Empty when the benchmark has no parameter.
    pub(crate) param: String,
    pub(crate) median_ns: f64,
}

/// Reads every `new/estimates.json` under `dir` (written at or after `since`, when given).
pub(crate) fn collect(dir: &Path, since: Option<SystemTime>) -> Result<Vec<BenchResult>> {
    let mut estimate_files = Vec::new();
    if dir.is_dir() {
        find_estimates(dir, &mut estimate_files)?;
    }
    estimate_files.sort();
    let mut results = Vec::new();
    for file in estimate_files {
        if let Some(since) = since {
            let modified = fs::metadata(&file)?.modified()?;
            if modified < since {
                continue;
            }
        }
        results.push(read_result(dir, &file)?);
    }
    Ok(results)
}

fn find_estimates(dir: &Path, found: &mut Vec<PathBuf>) -> Result<()> {
    for entry in fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))? {
        let path = entry?.path();
        if path.is_dir() {
            // Criterion's HTML reports hold no estimates.
            if path.file_name().is_some_and(|name| name != "report") {
                find_estimates(&path, found)?;
            }
        } else if path
            .file_name()
            .is_some_and(|name| name == "estimates.json")
            && path
                .parent()
                .and_then(Path::file_name)
                .is_some_and(|name| name == "new")
        {
            found.push(path);
        }
    }
    Ok(())
}

fn read_result(criterion_dir: &Path, estimates: &Path) -> Result<BenchResult> {
    let text = fs::read_to_string(estimates)
        .with_context(|| format!("reading {}", estimates.display()))?;
    let json: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("parsing {}", estimates.display()))?;
    let median_ns = json
        .pointer("/median/point_estimate")
        .and_then(serde_json::Value::as_f64)
        .with_context(|| format!("{} has no median.point_estimate", estimates.display()))?;

    // `new/benchmark.json` holds the ids as written, before criterion made them file names.
    let new_dir = estimates.parent().unwrap_or(criterion_dir);
    let ids = fs::read_to_string(new_dir.join("benchmark.json"))
        .ok()
        .and_then(|text| serde_json::from_str::<serde_json::Value>(&text).ok())
        .and_then(|json| {
            let id = |key: &str| {
                json.get(key)
                    .and_then(serde_json::Value::as_str)
                    .map(str::to_owned)
            };
            Some((id("group_id")?, id("function_id"), id("value_str")))
        });
    let (group, function, param) = match ids {
        Some((group, function, param)) => (
            group,
            function.unwrap_or_else(|| "time".to_owned()),
            param.unwrap_or_default(),
        ),
        None => ids_from_path(criterion_dir, new_dir)?,
    };
    Ok(BenchResult {
        group,
        function,
        param,
        median_ns,
    })
}

/// `<group>[/<function>[/<param>]]/new`, read back from the directory names.
fn ids_from_path(criterion_dir: &Path, new_dir: &Path) -> Result<(String, String, String)> {
    let bench_dir = new_dir.parent().unwrap_or(new_dir);
    let relative = bench_dir.strip_prefix(criterion_dir).unwrap_or(bench_dir);
    let parts: Vec<String> = relative
        .components()
        .map(|part| part.as_os_str().to_string_lossy().into_owned())
        .collect();
    match parts.as_slice() {
        [group] => Ok((group.clone(), "time".to_owned(), String::new())),
        [group, function] => Ok((group.clone(), function.clone(), String::new())),
        [group, function, param] => Ok((group.clone(), function.clone(), param.clone())),
        _ => bail!(
            "unexpected criterion layout at {}: want <group>/<function>/<param>/new",
            new_dir.display()
        ),
    }
}

/// The Markdown summary: one table per family of groups (the part of the group name before its
/// first `-`), one row per (group, parameter).
pub(crate) fn render(results: &[BenchResult], param_label: &str) -> String {
    let mut families: BTreeMap<&str, Vec<&BenchResult>> = BTreeMap::new();
    for result in results {
        let family = result.group.split('-').next().unwrap_or(&result.group);
        families.entry(family).or_default().push(result);
    }
    let mut out = String::new();
    for (family, results) in families {
        if !out.is_empty() {
            out.push('\n');
        }
        out.push_str(&format!(
            "## {family}\n\nMedian time per run (criterion).\n\n"
        ));
        out.push_str(&render_table(&results, param_label));
    }
    out
}

fn render_table(results: &[&BenchResult], param_label: &str) -> String {
    // (group, param) -> function -> median
    let mut rows: BTreeMap<(String, ParamKey), BTreeMap<&str, f64>> = BTreeMap::new();
    let mut functions = BTreeSet::new();
    for result in results {
        rows.entry((result.group.clone(), ParamKey::new(&result.param)))
            .or_default()
            .insert(&result.function, result.median_ns);
        functions.insert(result.function.as_str());
    }
    let mut columns: Vec<&str> = KNOWN_FUNCTIONS
        .iter()
        .copied()
        .filter(|function| functions.contains(function))
        .collect();
    columns.extend(
        functions
            .iter()
            .filter(|function| !KNOWN_FUNCTIONS.contains(function)),
    );
    let ratios: Vec<(&str, &str)> = RATIOS
        .iter()
        .copied()
        .filter(|(top, bottom)| {
            rows.values()
                .any(|medians| medians.contains_key(top) && medians.contains_key(bottom))
        })
        .collect();

    let mut header = vec!["group".to_owned(), param_label.to_owned()];
    header.extend(columns.iter().map(|column| (*column).to_owned()));
    header.extend(
        ratios
            .iter()
            .map(|(top, bottom)| format!("{top} / {bottom}")),
    );
    let mut table = markdown_row(&header);
    table.push_str(&markdown_row(&vec!["---".to_owned(); header.len()]));
    for ((group, param), medians) in &rows {
        let mut cells = vec![group.clone(), param.text.clone()];
        for column in &columns {
            cells.push(
                medians
                    .get(column)
                    .map_or_else(|| "-".to_owned(), |&ns| human_time(ns)),
            );
        }
        for (top, bottom) in &ratios {
            cells.push(match (medians.get(top), medians.get(bottom)) {
                (Some(&top), Some(&bottom)) if bottom > 0.0 => ratio(top / bottom),
                _ => "-".to_owned(),
            });
        }
        table.push_str(&markdown_row(&cells));
    }
    table
}

fn markdown_row(cells: &[String]) -> String {
    format!("| {} |\n", cells.join(" | "))
}

/// A parameter that sorts numerically when it is a number (10 before 100), after them as text.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct ParamKey {
    /// The parameter's value, or +infinity when it is no number.
    number: NumberKey,
    text: String,
}

impl ParamKey {
    fn new(text: &str) -> Self {
        let number = text
            .parse::<f64>()
            .ok()
            .filter(|value| value.is_finite())
            .unwrap_or(f64::INFINITY);
        Self {
            number: NumberKey(number),
            text: text.to_owned(),
        }
    }
}

/// An `f64` that orders totally, for sorting.
#[derive(Debug, Clone, Copy, PartialEq)]
struct NumberKey(f64);

impl Eq for NumberKey {}

impl PartialOrd for NumberKey {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for NumberKey {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// Three significant figures.
fn significant(value: f64) -> String {
    if value >= 100.0 {
        format!("{value:.0}")
    } else if value >= 10.0 {
        format!("{value:.1}")
    } else {
        format!("{value:.2}")
    }
}

/// A duration in nanoseconds, in the unit that keeps it between 1 and 1000.
fn human_time(ns: f64) -> String {
    if ns < 1e3 {
        format!("{} ns", significant(ns))
    } else if ns < 1e6 {
        format!("{} µs", significant(ns / 1e3))
    } else if ns < 1e9 {
        format!("{} ms", significant(ns / 1e6))
    } else {
        format!("{} s", significant(ns / 1e9))
    }
}

fn ratio(value: f64) -> String {
    format!("{}×", significant(value))
}

#[cfg(test)]
mod tests {
    use super::*;

    struct ScratchDir(PathBuf);

    impl ScratchDir {
        fn new(name: &str) -> Self {
            let dir =
                std::env::temp_dir().join(format!("xtask-bench-{name}-{}", std::process::id()));
            let _ = fs::remove_dir_all(&dir);
            fs::create_dir_all(&dir).unwrap();
            Self(dir)
        }

        fn estimate(&self, bench: &str, median_ns: f64) {
            let dir = self.0.join(bench).join("new");
            fs::create_dir_all(&dir).unwrap();
            let json = format!(
                r#"{{"mean":{{"point_estimate":{}}},"median":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":1.0,"upper_bound":2.0}},"point_estimate":{median_ns},"standard_error":1.0}}}}"#,
                median_ns * 1.1
            );
            fs::write(dir.join("estimates.json"), json).unwrap();
        }
    }

    impl Drop for ScratchDir {
        fn drop(&mut self) {
            let _ = fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn summarises_fake_criterion_results() {
        let dir = ScratchDir::new("summary");
        dir.estimate("costmap-pop_up_obstacle/incremental/100", 150_000.0);
        dir.estimate("costmap-pop_up_obstacle/scratch/100", 1_600_000.0);
        dir.estimate("costmap-pop_up_obstacle/incremental/10", 12_345.0);
        dir.estimate("costmap-pop_up_obstacle/scratch/10", 98_000.0);
        dir.estimate("costmap-pop_up_obstacle/oracle/10", 2.5e9);
        dir.estimate("costmap-vehicle_moved/refresh/10", 800.0);
        dir.estimate("costmap-vehicle_moved/full_dijkstra/10", 4_000.0);
        // Criterion's own directories hold no results of their own.
        fs::create_dir_all(dir.0.join("report")).unwrap();
        fs::create_dir_all(dir.0.join("costmap-vehicle_moved/refresh/10/base")).unwrap();

        let results = collect(&dir.0, None).unwrap();
        assert_eq!(results.len(), 7);
        let markdown = render(&results, "obstacles");
        let expected = "\
## costmap

Median time per run (criterion).

| group | obstacles | incremental | scratch | refresh | full_dijkstra | oracle | scratch / incremental | full_dijkstra / refresh | oracle / scratch |
| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |
| costmap-pop_up_obstacle | 10 | 12.3 µs | 98.0 µs | - | - | 2.50 s | 7.94× | - | 25510× |
| costmap-pop_up_obstacle | 100 | 150 µs | 1.60 ms | - | - | - | 10.7× | - | - |
| costmap-vehicle_moved | 10 | - | - | 800 ns | 4.00 µs | - | - | 5.00× | - |
";
        assert_eq!(markdown, expected);
    }

    #[test]
    fn benchmark_json_ids_win_over_directory_names() {
        let dir = ScratchDir::new("ids");
        dir.estimate("costmap-build/incremental/3", 1.0);
        fs::write(
            dir.0.join("costmap-build/incremental/3/new/benchmark.json"),
            r#"{"group_id":"costmap-build","function_id":"incremental","value_str":"3 obstacles/x","throughput":null}"#,
        )
        .unwrap();
        dir.estimate("arsp-random_graph", 42.0);
        let results = collect(&dir.0, None).unwrap();
        assert_eq!(
            results,
            [
                BenchResult {
                    group: "arsp-random_graph".into(),
                    function: "time".into(),
                    param: String::new(),
                    median_ns: 42.0,
                },
                BenchResult {
                    group: "costmap-build".into(),
                    function: "incremental".into(),
                    param: "3 obstacles/x".into(),
                    median_ns: 1.0,
                },
            ]
        );
        let markdown = render(&results, "param");
        assert!(markdown.starts_with("## arsp\n"), "{markdown}");
        assert!(markdown.contains("\n## costmap\n"), "{markdown}");
    }

    #[test]
    fn stale_results_are_left_out() {
        let dir = ScratchDir::new("stale");
        dir.estimate("costmap-build/scratch/1", 1.0);
        let future = SystemTime::now() + Duration::from_secs(3600);
        assert_eq!(collect(&dir.0, Some(future)).unwrap(), []);
        assert_eq!(collect(&dir.0.join("absent"), None).unwrap(), []);
    }

    #[test]
    fn a_broken_estimate_names_its_file() {
        let dir = ScratchDir::new("broken");
        let new = dir.0.join("g/f/1/new");
        fs::create_dir_all(&new).unwrap();
        fs::write(new.join("estimates.json"), r#"{"mean":{}}"#).unwrap();
        let error = collect(&dir.0, None).unwrap_err().to_string();
        assert!(
            error.contains("estimates.json has no median.point_estimate"),
            "{error}"
        );
    }

    #[test]
    fn bench_names_map_to_their_packages() {
        assert_eq!(bench_package("costmap"), "uavplan-costmap");
        assert_eq!(bench_package("search"), "uavplan-search-track");
        assert_eq!(bench_package("robust"), "uavplan-robust-path");
        assert_eq!(bench_package("rhta"), "uavplan-rhta");
    }

    #[test]
    fn human_units() {
        assert_eq!(human_time(0.5), "0.50 ns");
        assert_eq!(human_time(999.0), "999 ns");
        assert_eq!(human_time(1_000.0), "1.00 µs");
        assert_eq!(human_time(45_600_000.0), "45.6 ms");
        assert_eq!(human_time(3.3e9), "3.30 s");
        assert_eq!(ratio(10.0 / 3.0), "3.33×");
    }

    #[test]
    fn params_sort_numerically_then_as_text() {
        let mut keys: Vec<ParamKey> = ["100", "small", "9", "", "10"]
            .into_iter()
            .map(ParamKey::new)
            .collect();
        keys.sort();
        let texts: Vec<&str> = keys.iter().map(|key| key.text.as_str()).collect();
        assert_eq!(texts, ["9", "10", "100", "", "small"]);
    }
}
