//! `cargo xtask tidy`: the workspace's house rules as checks that read the tree: crate layering
//! (SPEC.md "Layers"), the `//!` header of every source file, no `#[ignore]`d test, no error
//! that shows its cause both in its message and as its `source()`, and no error message that
//! writes a float plainly (`{}` prints `1e300` as 301 digits; `uavplan_geom::ShortNumber`
//! does not).
//!
//! Each check reports every offender, not just the first. The same checks run as `#[test]`s of
//! this crate, so `cargo test --workspace` enforces them too.

use std::collections::BTreeMap;
use std::fmt;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result, bail};

/// One broken rule, at a file (and a line, when we know it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Problem {
    /// Relative to the workspace root.
    pub(crate) path: PathBuf,
    pub(crate) line: Option<usize>,
    pub(crate) message: String,
}

impl Problem {
    fn new(path: &Path, line: Option<usize>, message: impl Into<String>) -> Self {
        Self {
            path: path.to_path_buf(),
            line,
            message: message.into(),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{line}: {}", self.path.display(), self.message),
            None => write!(f, "{}: {}", self.path.display(), self.message),
        }
    }
}

/// A check of the whole tree: every problem it finds, or why it could not look.
type Check = fn(&Path) -> Result<Vec<Problem>>;

/// Runs every check on the tree at `root` and fails when any finds a problem.
pub(crate) fn run(root: &Path) -> Result<()> {
    let checks: [(&str, Check); 5] = [
        ("layering", layering_problems),
        ("headers", header_problems),
        ("no #[ignore]", ignore_problems),
        ("error causes once", error_cause_problems),
        ("floats in messages", float_format_problems),
    ];
    let mut total = 0;
    for (name, check) in checks {
        let problems = check(root).with_context(|| format!("tidy check `{name}` could not run"))?;
        if problems.is_empty() {
            println!("tidy: {name}: ok");
        } else {
            println!("tidy: {name}: {} problem(s)", problems.len());
            for problem in &problems {
                println!("  {problem}");
            }
        }
        total += problems.len();
    }
    if total > 0 {
        bail!("tidy found {total} problem(s)");
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Layering

/// Which workspace packages a package may depend on.
#[derive(Debug, Clone, Copy)]
enum MayUse {
    Only(&'static [&'static str]),
    Anything,
}

const GEOM: &str = "uavplan-geom";
const COSTMAP: &str = "uavplan-costmap";
const ROBUST_PATH: &str = "uavplan-robust-path";
const RHTA: &str = "uavplan-rhta";
const SEARCH_TRACK: &str = "uavplan-search-track";
const ROVER_HW: &str = "uavplan-rover-hw";
const MISSION: &str = "uavplan-mission";
const GUI: &str = "uavplan-gui";

/// The layer table of SPEC.md "Layers": each package and the workspace packages it may use, in
/// `[dependencies]`, `[dev-dependencies]` and `[build-dependencies]` alike.
const LAYERS: &[(&str, MayUse)] = &[
    (GEOM, MayUse::Only(&[])),
    (COSTMAP, MayUse::Only(&[GEOM])),
    (ROBUST_PATH, MayUse::Only(&[GEOM, COSTMAP])),
    (RHTA, MayUse::Only(&[GEOM, COSTMAP, ROBUST_PATH])),
    (SEARCH_TRACK, MayUse::Only(&[GEOM])),
    (ROVER_HW, MayUse::Only(&[GEOM])),
    (
        MISSION,
        MayUse::Only(&[GEOM, COSTMAP, ROBUST_PATH, RHTA, SEARCH_TRACK, ROVER_HW]),
    ),
    (
        GUI,
        MayUse::Only(&[
            GEOM,
            COSTMAP,
            ROBUST_PATH,
            RHTA,
            SEARCH_TRACK,
            ROVER_HW,
            MISSION,
        ]),
    ),
    (
        "uavplan",
        MayUse::Only(&[
            GEOM,
            COSTMAP,
            ROBUST_PATH,
            RHTA,
            SEARCH_TRACK,
            ROVER_HW,
            MISSION,
            GUI,
        ]),
    ),
    ("uavplan-tests", MayUse::Anything),
    ("xtask-figures", MayUse::Anything),
    // xtask must build before the system prerequisites of the others are installed.
    ("xtask", MayUse::Only(&[])),
];

fn layer_of(package: &str) -> Option<MayUse> {
    LAYERS
        .iter()
        .find(|(name, _)| *name == package)
        .map(|&(_, may_use)| may_use)
}

/// Whether a dependency is on a package of this workspace.
fn is_workspace_package(package: &str) -> bool {
    package.starts_with("uavplan") || layer_of(package).is_some()
}

/// The manifests the layering check reads, relative to the root: every `crates/*/Cargo.toml`,
/// then `tests/`, `xtask/` and `xtask/figures/`. A directory under `crates/` without a manifest is
/// a problem of its own.
fn manifest_paths(root: &Path) -> Result<(Vec<PathBuf>, Vec<Problem>)> {
    let mut manifests = Vec::new();
    let mut problems = Vec::new();
    let crates = root.join("crates");
    let mut crate_dirs: Vec<PathBuf> = fs::read_dir(&crates)
        .with_context(|| format!("reading {}", crates.display()))?
        .filter_map(Result::ok)
        .map(|entry| entry.path())
        .filter(|path| path.is_dir())
        .collect();
    crate_dirs.sort();
    for dir in crate_dirs {
        let manifest = dir.join("Cargo.toml");
        let relative = relative_to(root, &manifest);
        if manifest.is_file() {
            manifests.push(relative);
        } else {
            problems.push(Problem::new(
                &relative,
                None,
                "missing: every directory under crates/ is a workspace member",
            ));
        }
    }
    for fixed in [
        "tests/Cargo.toml",
        "xtask/Cargo.toml",
        "xtask/figures/Cargo.toml",
    ] {
        if root.join(fixed).is_file() {
            manifests.push(PathBuf::from(fixed));
        } else {
            problems.push(Problem::new(Path::new(fixed), None, "missing"));
        }
    }
    Ok((manifests, problems))
}

/// The layering check on the tree at `root`.
pub(crate) fn layering_problems(root: &Path) -> Result<Vec<Problem>> {
    let workspace_manifest = fs::read_to_string(root.join("Cargo.toml"))
        .with_context(|| format!("reading {}", root.join("Cargo.toml").display()))?;
    let workspace_deps = workspace_dependency_packages(&workspace_manifest)
        .context("parsing the workspace's Cargo.toml")?;
    let (manifests, mut problems) = manifest_paths(root)?;
    for relative in manifests {
        let text = fs::read_to_string(root.join(&relative))
            .with_context(|| format!("reading {}", relative.display()))?;
        problems.extend(check_manifest(&relative, &text, &workspace_deps));
    }
    Ok(problems)
}

/// For each `[workspace.dependencies]` key, the package it names (its `package = ...` or itself).
fn workspace_dependency_packages(workspace_manifest: &str) -> Result<BTreeMap<String, String>> {
    let table: toml::Table = workspace_manifest.parse()?;
    let mut packages = BTreeMap::new();
    if let Some(deps) = table
        .get("workspace")
        .and_then(|workspace| workspace.get("dependencies"))
        .and_then(toml::Value::as_table)
    {
        for (key, spec) in deps {
            packages.insert(key.clone(), renamed_package(spec).unwrap_or(key).to_owned());
        }
    }
    Ok(packages)
}

fn renamed_package(spec: &toml::Value) -> Option<&str> {
    spec.get("package").and_then(toml::Value::as_str)
}

/// One dependency of a manifest: the table it sits in, the key it is written under, and the
/// package it names.
struct Dependency {
    section: String,
    key: String,
    package: String,
}

const DEPENDENCY_SECTIONS: [&str; 3] = ["dependencies", "dev-dependencies", "build-dependencies"];

fn dependencies(
    manifest: &toml::Table,
    workspace_deps: &BTreeMap<String, String>,
) -> Vec<Dependency> {
    let mut sections: Vec<(String, &toml::Table)> = Vec::new();
    for section in DEPENDENCY_SECTIONS {
        if let Some(deps) = manifest.get(section).and_then(toml::Value::as_table) {
            sections.push((section.to_owned(), deps));
        }
    }
    if let Some(targets) = manifest.get("target").and_then(toml::Value::as_table) {
        for (target, tables) in targets {
            for section in DEPENDENCY_SECTIONS {
                if let Some(deps) = tables.get(section).and_then(toml::Value::as_table) {
                    sections.push((format!("target.{target}.{section}"), deps));
                }
            }
        }
    }
    let mut found = Vec::new();
    for (section, deps) in sections {
        for (key, spec) in deps {
            let inherits = spec
                .get("workspace")
                .and_then(toml::Value::as_bool)
                .unwrap_or(false);
            let package = match renamed_package(spec) {
                Some(package) => package.to_owned(),
                None if inherits => workspace_deps
                    .get(key)
                    .cloned()
                    .unwrap_or_else(|| key.clone()),
                None => key.clone(),
            };
            found.push(Dependency {
                section: section.clone(),
                key: key.clone(),
                package,
            });
        }
    }
    found
}

/// The layering problems of one manifest, given the packages `[workspace.dependencies]` names.
fn check_manifest(
    path: &Path,
    text: &str,
    workspace_deps: &BTreeMap<String, String>,
) -> Vec<Problem> {
    let manifest: toml::Table = match text.parse() {
        Ok(manifest) => manifest,
        Err(error) => {
            return vec![Problem::new(path, None, format!("not valid TOML: {error}"))];
        }
    };
    let Some(package) = manifest
        .get("package")
        .and_then(|package| package.get("name"))
        .and_then(toml::Value::as_str)
    else {
        return vec![Problem::new(path, None, "no [package] name")];
    };
    let Some(may_use) = layer_of(package) else {
        return vec![Problem::new(
            path,
            None,
            format!(
                "unknown package `{package}`: add it to the layer table in xtask/src/tidy.rs \
                 (and to SPEC.md \"Layers\")"
            ),
        )];
    };
    let MayUse::Only(allowed) = may_use else {
        return Vec::new();
    };
    dependencies(&manifest, workspace_deps)
        .into_iter()
        .filter(|dep| {
            is_workspace_package(&dep.package) && !allowed.contains(&dep.package.as_str())
        })
        .map(|dep| {
            let may = if allowed.is_empty() {
                "no workspace crate".to_owned()
            } else {
                allowed.join(", ")
            };
            Problem::new(
                path,
                line_of_key(text, &dep.section, &dep.key),
                format!(
                    "`{package}` may not depend on `{}` (in [{}]); its layer may use: {may}",
                    dep.package, dep.section
                ),
            )
        })
        .collect()
}

/// The 1-based line where `key` is written in `[section]` (or as `[section.key]`), found by
/// reading the text, since the parsed table keeps no positions.
fn line_of_key(text: &str, section: &str, key: &str) -> Option<usize> {
    let section_header = format!("[{section}]");
    let own_table = format!("[{section}.{key}]");
    let mut in_section = false;
    for (index, line) in text.lines().enumerate() {
        let trimmed = line.trim();
        if trimmed.starts_with('[') {
            if trimmed == own_table {
                return Some(index + 1);
            }
            in_section = trimmed == section_header;
            continue;
        }
        let key_here = trimmed
            .strip_prefix(key)
            .is_some_and(|rest| rest.starts_with([' ', '=', '.', '\t']));
        if in_section && key_here {
            return Some(index + 1);
        }
    }
    None
}

// ---------------------------------------------------------------------------------------------
// Source files

/// The directories whose `.rs` files the header and `#[ignore]` checks read.
const SOURCE_ROOTS: [&str; 3] = ["crates", "xtask", "tests"];

/// This file, which must spell `#[ignore]` to look for it.
const TIDY_SELF: &str = "xtask/src/tidy.rs";

/// Every `.rs` file under the source roots, relative to `root`, sorted. Skips build output
/// (`target/`), hidden directories and fuzzing corpora and artifacts.
pub(crate) fn source_files(root: &Path) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for source_root in SOURCE_ROOTS {
        let dir = root.join(source_root);
        if dir.is_dir() {
            collect_rs_files(root, &dir, &mut files)?;
        }
    }
    files.sort();
    Ok(files)
}

fn collect_rs_files(root: &Path, dir: &Path, files: &mut Vec<PathBuf>) -> Result<()> {
    let entries = fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))?;
    for entry in entries {
        let entry = entry.with_context(|| format!("reading {}", dir.display()))?;
        let path = entry.path();
        let file_type = entry.file_type()?;
        if file_type.is_dir() {
            if !is_skipped_dir(&path) {
                collect_rs_files(root, &path, files)?;
            }
        } else if file_type.is_file() && path.extension().is_some_and(|ext| ext == "rs") {
            files.push(relative_to(root, &path));
        }
    }
    Ok(())
}

fn is_skipped_dir(path: &Path) -> bool {
    let name = path
        .file_name()
        .map(|name| name.to_string_lossy().into_owned())
        .unwrap_or_default();
    let parent_is_fuzz = path
        .parent()
        .and_then(Path::file_name)
        .is_some_and(|parent| parent == "fuzz");
    name == "target"
        || name.starts_with('.')
        || (parent_is_fuzz && (name == "corpus" || name == "artifacts"))
}

/// The header check of one file: its first non-blank line must be a `//!` line saying what the
/// file is.
fn check_header(path: &Path, text: &str) -> Option<Problem> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    match text
        .lines()
        .enumerate()
        .find(|(_, line)| !line.trim().is_empty())
    {
        Some((_, line)) if line.trim_start().starts_with("//!") => None,
        Some((index, _)) => Some(Problem::new(
            path,
            Some(index + 1),
            "the first line must be a `//!` comment saying what this file is",
        )),
        None => Some(Problem::new(
            path,
            None,
            "empty file: it needs a `//!` line saying what it is",
        )),
    }
}

/// The `#[ignore]` check of one file: STYLE.md allows no ignored test.
fn check_no_ignore(path: &Path, text: &str) -> Vec<Problem> {
    text.lines()
        .enumerate()
        .filter(|(_, line)| {
            let compact: String = line.chars().filter(|c| !c.is_whitespace()).collect();
            !compact.starts_with("//")
                && (compact.contains("#[ignore]")
                    || compact.contains("#[ignore=")
                    || (compact.contains("#[cfg_attr(") && compact.contains(",ignore")))
        })
        .map(|(index, _)| {
            Problem::new(
                path,
                Some(index + 1),
                "`#[ignore]`: STYLE.md allows no ignored test; fix or delete the test",
            )
        })
        .collect()
}

/// The header check on the tree at `root`.
pub(crate) fn header_problems(root: &Path) -> Result<Vec<Problem>> {
    source_file_problems(root, Files::All, |path, text| {
        check_header(path, text).into_iter().collect()
    })
}

/// The `#[ignore]` check on the tree at `root`.
pub(crate) fn ignore_problems(root: &Path) -> Result<Vec<Problem>> {
    source_file_problems(root, Files::ButTidy, check_no_ignore)
}

/// Which source files a check reads.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Files {
    All,
    /// All but this file, whose tests hold offenders on purpose.
    ButTidy,
}

/// `check` run on the source files of the tree at `root`, with their paths relative to it.
fn source_file_problems(
    root: &Path,
    files: Files,
    check: impl Fn(&Path, &str) -> Vec<Problem>,
) -> Result<Vec<Problem>> {
    let mut problems = Vec::new();
    for relative in source_files(root)? {
        if files == Files::ButTidy && relative == Path::new(TIDY_SELF) {
            continue;
        }
        let text = read_source(root, &relative)?;
        problems.extend(check(&relative, &text));
    }
    Ok(problems)
}

/// One `thiserror` variant: its `#[error(...)]` attribute and what follows it.
struct ErrorVariant {
    /// The attribute's first line, from 1.
    line: usize,
    /// The attribute, its lines joined, up to its closing `)]`.
    attribute: String,
    /// The variant's name and fields, without their doc comments: up to the next variant's
    /// attribute or the end of the enum.
    variant: String,
}

/// Every `#[error(...)]` variant of a file's text, in order.
fn error_variants(text: &str) -> Vec<ErrorVariant> {
    let lines: Vec<&str> = text.lines().collect();
    let mut variants = Vec::new();
    let mut index = 0;
    while index < lines.len() {
        let Some(start) = lines[index].find("#[error(") else {
            index += 1;
            continue;
        };
        let line = index + 1;
        let mut attribute = lines[index][start..].to_owned();
        while !attribute.contains(")]") && index + 1 < lines.len() {
            index += 1;
            attribute.push_str(lines[index]);
        }
        let mut variant = String::new();
        index += 1;
        while index < lines.len() {
            let line = lines[index].trim_start();
            if line.starts_with("#[error(") || line == "}" {
                break;
            }
            if !line.starts_with("//") {
                variant.push_str(line);
                variant.push('\n');
            }
            index += 1;
        }
        variants.push(ErrorVariant {
            line,
            attribute,
            variant,
        });
    }
    variants
}

/// The error-cause check of one file: a `thiserror` variant whose cause is its `source()`
/// (`#[from]`, `#[source]` or a field named `source`) must not also write that cause in its
/// message, or whoever prints the error with its chain (the CLI does) reads the cause twice.
/// Either the message names the cause and the variant gives no source (a `From` by hand), or
/// the message leaves it out, or the variant is `#[error(transparent)]`.
fn check_error_causes(path: &Path, text: &str) -> Vec<Problem> {
    error_variants(text)
        .into_iter()
        .filter_map(|error| {
            let field = source_field(&error.variant)?;
            message_writes(&error.attribute, &field).then(|| {
                Problem::new(
                    path,
                    Some(error.line),
                    format!(
                        "the message writes `{field}`, which is also the variant's `source()`: \
                         the cause would be read twice; drop it from the message, or write the \
                         `From` by hand and give no source"
                    ),
                )
            })
        })
        .collect()
}

/// The float check of one file: a `thiserror` message writes a float field through
/// `uavplan_geom::ShortNumber` (an argument such as `ShortNumber(*.value)`), with `{:?}` or
/// with an exponent, not plainly: `{}` prints `1e300` as 301 digits, and the value at fault
/// in a message is often an absurd one. A precision (`{:.3}`) passes: it is chosen for a
/// measured number, whose size the program bounds.
fn check_float_formats(path: &Path, text: &str) -> Vec<Problem> {
    let mut problems = Vec::new();
    for error in error_variants(text) {
        let floats = float_fields(&error.variant);
        if floats.is_empty() {
            continue;
        }
        let (format, arguments) = split_attribute(&error.attribute);
        let arguments = top_level_items(arguments);
        let mut positional = 0;
        for (name, spec) in placeholders(format) {
            let field = if name.is_empty() {
                positional += 1;
                match arguments.get(positional - 1) {
                    Some(argument) => argument.trim().trim_start_matches('.').to_owned(),
                    None => continue,
                }
            } else {
                name.to_owned()
            };
            let readable = spec.ends_with(['?', 'e', 'E']) || spec.contains('.');
            if !readable && floats.contains(&field) {
                problems.push(Problem::new(
                    path,
                    Some(error.line),
                    format!(
                        "the message writes the float `{field}` as {{{name}{}{spec}}}: a huge \
                         value would print in full; write `ShortNumber(*.{field})` or `:?`",
                        if spec.is_empty() { "" } else { ":" }
                    ),
                ));
            }
        }
    }
    problems
}

/// An `#[error(...)]` attribute's format string and the arguments after it (with their
/// leading comma).
fn split_attribute(attribute: &str) -> (&str, &str) {
    match attribute.find('"') {
        Some(open) => {
            let rest = &attribute[open + 1..];
            let mut escaped = false;
            let close = rest
                .char_indices()
                .find(|&(_, c)| {
                    let closes = c == '"' && !escaped;
                    escaped = c == '\\' && !escaped;
                    closes
                })
                .map_or(rest.len(), |(at, _)| at);
            (&rest[..close], &rest[(close + 1).min(rest.len())..])
        }
        None => ("", attribute),
    }
}

/// The placeholders of a format string, as (argument name, format spec): `{}` is `("", "")`,
/// `{x:?}` is `("x", "?")`; `{{` is no placeholder.
fn placeholders(format: &str) -> Vec<(&str, &str)> {
    let mut found = Vec::new();
    let mut rest = format;
    while let Some(open) = rest.find('{') {
        if rest[open + 1..].starts_with('{') {
            rest = &rest[open + 2..];
            continue;
        }
        let Some(close) = rest[open..].find('}') else {
            break;
        };
        let inside = &rest[open + 1..open + close];
        found.push(inside.split_once(':').unwrap_or((inside, "")));
        rest = &rest[open + close + 1..];
    }
    found
}

/// The items of a comma-separated list, split at the commas outside any `<>`, `()`, `[]` or
/// `{}`, up to a closing bracket at the top level. Empty items (a leading comma) are dropped.
/// The `>` of an arrow (`fn(f64) -> f64`) closes nothing, nor does one with no `<` open (a
/// comparison among format arguments).
fn top_level_items(list: &str) -> Vec<&str> {
    let (mut items, mut depth, mut angles, mut start) = (Vec::new(), 0_i32, 0_i32, 0);
    let mut previous = ' ';
    for (at, c) in list.char_indices() {
        match c {
            '<' => {
                depth += 1;
                angles += 1;
            }
            '>' if previous != '-' && angles > 0 => {
                depth -= 1;
                angles -= 1;
            }
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' if depth == 0 => {
                items.push(&list[start..at]);
                start = list.len();
                break;
            }
            ')' | ']' | '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&list[start..at]);
                start = at + 1;
            }
            _ => {}
        }
        previous = c;
    }
    if start < list.len() {
        items.push(&list[start..]);
    }
    items.retain(|item| !item.trim().is_empty());
    items
}

/// The fields of a variant whose type is `f64` or `f32`: a tuple variant's by index, else by
/// name.
fn float_fields(variant: &str) -> Vec<String> {
    let Some(open) = variant.find(['(', '{']) else {
        return Vec::new();
    };
    let tuple = variant[open..].starts_with('(');
    top_level_items(&variant[open + 1..])
        .into_iter()
        .enumerate()
        .filter_map(|(index, field)| {
            // Past the field's attributes (`#[source]`), if any.
            let field = field.rsplit(']').next().unwrap_or(field);
            if tuple {
                return matches!(field.trim(), "f64" | "f32").then(|| index.to_string());
            }
            let (name, ty) = field.split_once(':')?;
            let name = name.trim().trim_start_matches("pub ").trim();
            matches!(ty.trim(), "f64" | "f32").then(|| name.to_owned())
        })
        .collect()
}

/// Whether an `#[error(...)]` attribute writes `field`: as `{field}` or `{field:...}` in its
/// format string, or as `.field` among the arguments after it (where a `.0` is not a
/// precision).
fn message_writes(attribute: &str, field: &str) -> bool {
    let (format, arguments) = split_attribute(attribute);
    let is_identifier = |c: char| c.is_alphanumeric() || c == '_';
    format.contains(&format!("{{{field}}}"))
        || format.contains(&format!("{{{field}:"))
        || arguments
            .match_indices(&format!(".{field}"))
            .any(|(at, found)| {
                let before = arguments[..at].chars().next_back();
                let after = arguments[at + found.len()..].chars().next();
                !before.is_some_and(is_identifier) && !after.is_some_and(is_identifier)
            })
}

/// The field a `thiserror` variant gives as its `source()`: for a tuple variant, the index of
/// its `#[from]` or `#[source]` field; else the named field marked so or called `source`.
fn source_field(variant: &str) -> Option<String> {
    let marked = ["#[from]", "#[source]"];
    if let Some(open) = variant.find('(')
        && variant[..open]
            .chars()
            .all(|c| c.is_alphanumeric() || c == '_')
    {
        return top_level_items(&variant[open + 1..])
            .iter()
            .position(|field| {
                marked
                    .iter()
                    .any(|mark| field.trim_start().starts_with(mark))
            })
            .map(|index| index.to_string());
    }
    let mut after_mark = false;
    for line in variant.lines() {
        let line = line.trim();
        if marked.iter().any(|mark| line.starts_with(mark)) {
            after_mark = true;
        }
        let declaration = marked.iter().fold(line, |rest, mark| {
            rest.trim_start_matches(mark).trim_start()
        });
        let Some((name, _)) = declaration.split_once(':') else {
            continue;
        };
        let name = name.trim().trim_start_matches("pub ").trim();
        if !name.is_empty()
            && name.chars().all(|c| c.is_alphanumeric() || c == '_')
            && (after_mark || name == "source")
        {
            return Some(name.to_owned());
        }
    }
    None
}

/// The error-cause check on the tree at `root`.
pub(crate) fn error_cause_problems(root: &Path) -> Result<Vec<Problem>> {
    source_file_problems(root, Files::ButTidy, check_error_causes)
}

/// The float check on the tree at `root`.
pub(crate) fn float_format_problems(root: &Path) -> Result<Vec<Problem>> {
    source_file_problems(root, Files::ButTidy, check_float_formats)
}

fn read_source(root: &Path, relative: &Path) -> Result<String> {
    let bytes =
        fs::read(root.join(relative)).with_context(|| format!("reading {}", relative.display()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

fn relative_to(root: &Path, path: &Path) -> PathBuf {
    path.strip_prefix(root).unwrap_or(path).to_path_buf()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_split_past_arrows_and_comparisons() {
        assert_eq!(
            top_level_items("f: fn(f64) -> f64, map: HashMap<u32, f64>, value: f64 } rest"),
            [
                "f: fn(f64) -> f64",
                " map: HashMap<u32, f64>",
                " value: f64 "
            ]
        );
        assert_eq!(
            top_level_items("a > b, ShortNumber(*.x))"),
            ["a > b", " ShortNumber(*.x)"]
        );
        assert_eq!(
            float_fields("Bad { f: fn(f64) -> f64, value: f64 }"),
            ["value"]
        );
    }

    fn workspace_deps() -> BTreeMap<String, String> {
        workspace_dependency_packages(
            r#"
            [workspace]
            members = ["crates/*"]
            [workspace.dependencies]
            uavplan-geom = { path = "crates/geom" }
            uavplan-costmap = { path = "crates/costmap" }
            mission = { package = "uavplan-mission", path = "crates/mission" }
            anyhow = "1"
            "#,
        )
        .unwrap()
    }

    fn check(text: &str) -> Vec<String> {
        check_manifest(Path::new("crates/x/Cargo.toml"), text, &workspace_deps())
            .into_iter()
            .map(|problem| problem.to_string())
            .collect()
    }

    #[test]
    fn a_manifest_that_follows_its_layer_passes() {
        let problems = check(
            r#"
            [package]
            name = "uavplan-costmap"
            [dependencies]
            uavplan-geom.workspace = true
            anyhow.workspace = true
            thiserror = "2"
            [dev-dependencies]
            uavplan-geom = { workspace = true, features = ["serde"] }
            "#,
        );
        assert_eq!(problems, Vec::<String>::new());
    }

    #[test]
    fn a_dependency_on_a_higher_layer_fails_with_its_line() {
        let problems = check(
            "[package]\nname = \"uavplan-geom\"\n\n[dependencies]\nuavplan-costmap.workspace = true\n",
        );
        assert_eq!(
            problems,
            [
                "crates/x/Cargo.toml:5: `uavplan-geom` may not depend on `uavplan-costmap` (in \
              [dependencies]); its layer may use: no workspace crate"
            ]
        );
    }

    #[test]
    fn dev_dependencies_follow_the_same_rule_and_every_offender_is_reported() {
        let problems = check(
            r#"
            [package]
            name = "uavplan-costmap"
            [dependencies]
            uavplan-search-track = { path = "../search-track" }
            [dev-dependencies]
            uavplan-geom.workspace = true
            mission.workspace = true
            [target.'cfg(unix)'.dev-dependencies.uavplan-gui]
            path = "../gui"
            "#,
        );
        assert_eq!(problems.len(), 3, "{problems:#?}");
        assert!(problems[0].contains("`uavplan-search-track` (in [dependencies])"));
        assert!(problems[1].contains("`uavplan-mission` (in [dev-dependencies])"));
        assert!(problems[2].contains("`uavplan-gui`"));
    }

    #[test]
    fn a_renamed_dependency_is_judged_by_its_package() {
        let problems = check(
            r#"
            [package]
            name = "uavplan-rover-hw"
            [dependencies]
            geometry = { package = "uavplan-geom", path = "../geom" }
            planner = { package = "uavplan-rhta", path = "../rhta-milp" }
            "#,
        );
        assert_eq!(problems.len(), 1, "{problems:#?}");
        assert!(problems[0].contains("may not depend on `uavplan-rhta`"));
    }

    #[test]
    fn tests_and_figures_may_use_anything_but_xtask_nothing() {
        for name in ["uavplan-tests", "xtask-figures"] {
            let text = format!(
                "[package]\nname = \"{name}\"\n[dependencies]\nuavplan.workspace = true\n\
                 uavplan-gui.workspace = true\n"
            );
            assert_eq!(check(&text), Vec::<String>::new(), "{name}");
        }
        let problems =
            check("[package]\nname = \"xtask\"\n[dependencies]\nuavplan-geom.workspace = true\n");
        assert_eq!(problems.len(), 1);
    }

    #[test]
    fn an_unknown_package_must_be_added_to_the_table() {
        let problems = check("[package]\nname = \"uavplan-weather\"\n");
        assert_eq!(problems.len(), 1);
        assert!(problems[0].contains("add it to the layer table in xtask/src/tidy.rs"));
    }

    #[test]
    fn a_broken_manifest_is_a_problem_not_a_crash() {
        assert!(check("[package\nname = ")[0].contains("not valid TOML"));
        assert!(check("[dependencies]\n")[0].contains("no [package] name"));
    }

    #[test]
    fn every_layer_may_use_only_packages_of_the_table() {
        for (package, may_use) in LAYERS {
            if let MayUse::Only(allowed) = may_use {
                for dep in *allowed {
                    assert!(layer_of(dep).is_some(), "{package} may use unknown {dep}");
                    assert_ne!(dep, package, "{package} may use itself");
                }
            }
        }
    }

    fn header(text: &str) -> Option<String> {
        check_header(Path::new("crates/x/src/lib.rs"), text).map(|problem| problem.to_string())
    }

    #[test]
    fn headers() {
        assert_eq!(header("//! The cost map.\nfn f() {}\n"), None);
        assert_eq!(header("\n\n   //! Indented, after blank lines.\n"), None);
        assert_eq!(header("\u{feff}//! After a byte-order mark.\n"), None);
        assert_eq!(
            header("\n#![allow(missing_docs)]\n//! Too late.\n").as_deref(),
            Some(
                "crates/x/src/lib.rs:2: the first line must be a `//!` comment saying what this \
                 file is"
            )
        );
        assert!(header("// A plain comment.\n").is_some());
        assert!(header("/// An item doc.\nfn f() {}\n").is_some());
        assert!(header("\n  \n").unwrap().contains("empty file"));
    }

    #[test]
    fn ignored_tests_are_found_with_their_lines() {
        let text = "//! Tests.\n#[test]\n#[ignore]\nfn a() {}\n# [ ignore = \"slow\" ]\nfn b() {}\n\
                    #[cfg_attr(miri, ignore)]\nfn c() {}\n// #[ignore] in a comment is fine\n\
                    #[test]\nfn ignore_me_is_a_fine_name() {}\n";
        let lines: Vec<Option<usize>> = check_no_ignore(Path::new("tests/t.rs"), text)
            .into_iter()
            .map(|problem| problem.line)
            .collect();
        assert_eq!(lines, [Some(3), Some(5), Some(7)]);
    }

    struct ScratchTree(PathBuf);

    impl ScratchTree {
        fn new(name: &str) -> Self {
            let dir =
                std::env::temp_dir().join(format!("xtask-tidy-{name}-{}", std::process::id()));
            let _ = fs::remove_dir_all(&dir);
            fs::create_dir_all(&dir).unwrap();
            Self(dir)
        }

        fn write(&self, relative: &str, text: &str) {
            let path = self.0.join(relative);
            fs::create_dir_all(path.parent().unwrap()).unwrap();
            fs::write(path, text).unwrap();
        }
    }

    impl Drop for ScratchTree {
        fn drop(&mut self) {
            let _ = fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn the_source_walk_skips_build_output_and_fuzz_corpora() {
        let tree = ScratchTree::new("walk");
        tree.write("crates/geom/src/lib.rs", "//! Geometry.\n");
        tree.write("crates/geom/src/bad.rs", "fn no_header() {}\n");
        tree.write("crates/geom/target/debug/build/out.rs", "generated\n");
        tree.write("crates/geom/fuzz/corpus/seed.rs", "data\n");
        tree.write(
            "crates/geom/fuzz/fuzz_targets/polygon.rs",
            "fn no_header() {}\n",
        );
        tree.write("tests/it.rs", "//! Integration.\n#[ignore]\n");
        tree.write("xtask/src/tidy.rs", "//! Tidy.\n#[ignore]\n");
        tree.write("crates/geom/README.md", "not rust\n");

        let files = source_files(&tree.0).unwrap();
        let files: Vec<&str> = files.iter().map(|path| path.to_str().unwrap()).collect();
        assert_eq!(
            files,
            [
                "crates/geom/fuzz/fuzz_targets/polygon.rs",
                "crates/geom/src/bad.rs",
                "crates/geom/src/lib.rs",
                "tests/it.rs",
                "xtask/src/tidy.rs",
            ]
        );
        let headers: Vec<String> = header_problems(&tree.0)
            .unwrap()
            .into_iter()
            .map(|problem| problem.path.display().to_string())
            .collect();
        assert_eq!(
            headers,
            [
                "crates/geom/fuzz/fuzz_targets/polygon.rs",
                "crates/geom/src/bad.rs"
            ]
        );
        let ignores: Vec<String> = ignore_problems(&tree.0)
            .unwrap()
            .into_iter()
            .map(|problem| problem.to_string())
            .collect();
        assert_eq!(ignores.len(), 1);
        assert!(ignores[0].starts_with("tests/it.rs:2: "));
    }

    #[test]
    fn the_layering_walk_reports_a_crate_dir_without_manifest() {
        let tree = ScratchTree::new("layers");
        tree.write("Cargo.toml", "[workspace]\nmembers = [\"crates/*\"]\n");
        tree.write(
            "crates/geom/Cargo.toml",
            "[package]\nname = \"uavplan-geom\"\n",
        );
        tree.write("crates/half-done/src/lib.rs", "//! Soon.\n");
        tree.write("tests/Cargo.toml", "[package]\nname = \"uavplan-tests\"\n");
        tree.write("xtask/Cargo.toml", "[package]\nname = \"xtask\"\n");
        tree.write(
            "xtask/figures/Cargo.toml",
            "[package]\nname = \"xtask-figures\"\n",
        );
        let problems: Vec<String> = layering_problems(&tree.0)
            .unwrap()
            .into_iter()
            .map(|problem| problem.to_string())
            .collect();
        assert_eq!(problems.len(), 1, "{problems:#?}");
        assert!(problems[0].starts_with("crates/half-done/Cargo.toml: missing"));
    }

    fn assert_tidy(problems: Result<Vec<Problem>>, what: &str) {
        let problems = problems.unwrap();
        let listed: Vec<String> = problems.iter().map(ToString::to_string).collect();
        assert!(
            problems.is_empty(),
            "{what}: {} problem(s):\n{}",
            problems.len(),
            listed.join("\n")
        );
    }

    fn real_root() -> PathBuf {
        crate::command::workspace_root()
    }

    #[test]
    fn real_tree_follows_the_layering() {
        assert_tidy(layering_problems(&real_root()), "layering");
    }

    #[test]
    fn real_tree_source_files_have_headers() {
        assert_tidy(header_problems(&real_root()), "headers");
    }

    #[test]
    fn real_tree_has_no_ignored_tests() {
        assert_tidy(ignore_problems(&real_root()), "no #[ignore]");
    }

    #[test]
    fn real_tree_shows_each_error_cause_once() {
        assert_tidy(error_cause_problems(&real_root()), "error causes once");
    }

    /// The lines `check` reports on `text`, in order.
    fn problem_lines(check: fn(&Path, &str) -> Vec<Problem>, text: &str) -> Vec<Option<usize>> {
        check(Path::new("e.rs"), text)
            .into_iter()
            .map(|problem| problem.line)
            .collect()
    }

    fn cause_lines(text: &str) -> Vec<Option<usize>> {
        problem_lines(check_error_causes, text)
    }

    #[test]
    fn a_cause_in_the_message_and_the_source_is_found() {
        let text = r#"
pub enum E {
    /// From.
    #[error("cost map: {0}")]
    Costmap(#[from] CostmapError),
    /// Named source.
    #[error("obstacle {id}: {source}")]
    Obstacle {
        /// The obstacle (or a SAM site): a doc comment with a colon.
        id: u32,
        /// What is wrong.
        source: PolygonError,
    },
    /// Marked field, message over two lines.
    #[error(
        "link at {address}: {why:?}"
    )]
    Link {
        address: String,
        #[source]
        why: LinkError,
    },
    /// Positional argument.
    #[error("read: {}", .0)]
    Read(#[source] io::Error),
    /// The source is the second field.
    #[error("obstacle {0}: {1}")]
    Polygon(u32, #[source] PolygonError),
    /// The source is the second field, after a type with a comma.
    #[error("{1}")]
    Map(HashMap<u32, f64>, #[source] io::Error),
}
"#;
        assert_eq!(
            cause_lines(text),
            [Some(4), Some(7), Some(15), Some(24), Some(27), Some(30)]
        );
    }

    #[test]
    fn a_cause_in_one_place_only_passes() {
        let text = r#"
pub enum E {
    /// Message only: no source.
    #[error("cost map: {0}")]
    Costmap(CostmapError),
    /// Source only.
    #[error("{}: cannot read the file", file.display())]
    Read {
        file: PathBuf,
        source: io::Error,
    },
    /// Transparent.
    #[error(transparent)]
    Graph(#[from] GraphError),
    /// A field in the message that is not the source.
    #[error("obstacle {id} is invalid")]
    Obstacle {
        /// The obstacle: its id.
        id: u32,
        #[source]
        error: PolygonError,
    },
    /// Tuple with two fields, the message the first.
    #[error("obstacle {0}: {1}")]
    Polygon(u32, PolygonError),
    /// The source second, the message the first, with a precision.
    #[error("{0:.0} m: cannot read {}", .10)]
    Far(f64, #[source] io::Error, HashMap<u32, f64>),
}
"#;
        assert_eq!(cause_lines(text), Vec::<Option<usize>>::new());
    }

    #[test]
    fn real_tree_writes_floats_readably() {
        assert_tidy(float_format_problems(&real_root()), "floats in messages");
    }

    fn float_lines(text: &str) -> Vec<Option<usize>> {
        problem_lines(check_float_formats, text)
    }

    #[test]
    fn a_float_written_plainly_is_found() {
        let text = r#"
pub enum E {
    /// Named, plain.
    #[error("alpha is {alpha}, but it must be >= 0")]
    Alpha { alpha: f64 },
    /// Tuple, with a width.
    #[error("speed {0:>8} of vehicle {1}")]
    Speed(f64, u32),
    /// Positional argument, the second field.
    #[error("vehicle {}: radius {}", .0, .1)]
    Radius(u32, f32),
    /// Over lines, the second of two floats.
    #[error(
        "window {open:?}..{close}"
    )]
    Window {
        /// Opens.
        open: f64,
        /// Closes.
        pub close: f64,
    },
}
"#;
        assert_eq!(float_lines(text), [Some(4), Some(7), Some(10), Some(13)]);
    }

    #[test]
    fn a_float_written_with_debug_or_an_exponent_passes() {
        let text = r#"
pub enum E {
    /// Debug.
    #[error("alpha is {alpha:?}, but it must be >= 0 (given {given})")]
    Alpha { alpha: f64, given: String },
    /// Exponent, and an integer written plainly.
    #[error("speed {0:e} of vehicle {1}, {{literal}}")]
    Speed(f64, u32),
    /// A precision.
    #[error("stopped {distance:.3} m away")]
    Stopped { distance: f64 },
    /// Positional argument with Debug; the plain one is the integer.
    #[error("vehicle {}: radius {:?}", .0, .1)]
    Radius(u32, f32),
    /// A float that is the source's, not the message's.
    #[error("cannot read {}", path.display())]
    Read { path: PathBuf, at: f64 },
}
"#;
        assert_eq!(float_lines(text), Vec::<Option<usize>>::new());
    }
}
