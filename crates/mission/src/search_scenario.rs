//! Search-and-track scenario files (thesis ch. 4): a grid world, prior discs, the team, the
//! hidden targets (static or on roads), the planner's parameters and the number of steps,
//! read from RON or JSON into `uavplan-search-track`'s types, with errors that name the file,
//! line and column like [`Scenario::load`](crate::Scenario::load).
//!
//! This is a file kind of its own, not the ch. 2 [`Scenario`](crate::Scenario):
//!
//! ```
//! use uavplan_mission::SearchScenario;
//!
//! let text = r#"(
//!   name: "tiny",
//!   steps: 20,
//!   grid: (width: 30, height: 30),
//!   discs: [(center: (15.0, 15.0), radius: 5.0, probability: 0.6)],
//!   uavs: [(position: (2.0, 2.0), heading: 0.785)],
//!   targets: [
//!     (id: 1, motion: Static((16.0, 14.0))),
//!     (id: 2, motion: Road((waypoints: [(5.0, 25.0), (25.0, 25.0)], speed: 2.0, noise: 0.5))),
//!   ],
//!   parameters: (max_turn: 0.436),
//! )"#;
//! let scenario = SearchScenario::from_ron_str(text, "tiny.ron")?;
//! assert_eq!(scenario.world().targets.len(), 2);
//! assert_eq!(scenario.parameters.step_length, 5.0);
//!
//! let bad = text.replace("(2.0, 2.0)", "(31.0, 2.0)");
//! let error = SearchScenario::from_ron_str(&bad, "bad.ron").unwrap_err();
//! assert_eq!(error.to_string(), "bad.ron:6:10: uav 0: position (31.0, 2.0) is outside the world");
//! # Ok::<(), uavplan_mission::SearchScenarioError>(())
//! ```

use crate::load::{
    FieldPrefix, Format, InvalidDisplay, ReadFailure, deserialize, read_text, sort_by_position,
    without_byte_order_mark,
};
use crate::locate::TextPosition;
use crate::validate::{MAX_COORDINATE, is_within_coordinate_range, too_far_out};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::io;
use std::path::{Path, PathBuf};
use uavplan_geom::ShortNumber;
use uavplan_search_track::{
    ConfigPart, ConfigProblem, Grid, PriorDisc, SearchParameters, SearchWorld, TargetSpec,
    UavStart, validate,
};

/// A search-and-track scenario, as its file writes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchScenario {
    /// A human-readable name.
    pub name: String,
    /// How many steps the mission runs (thesis: 500 static, 1000 moving).
    pub steps: u64,
    /// The grid of 1 x 1 cells.
    pub grid: Grid,
    /// P outside the discs at the start (0.5 when omitted).
    #[serde(default = "one_half")]
    pub prior: f64,
    /// Prior high-probability discs (none when omitted).
    #[serde(default)]
    pub discs: Vec<PriorDisc>,
    /// The team.
    pub uavs: Vec<UavStart>,
    /// The hidden targets.
    pub targets: Vec<TargetSpec>,
    /// What differs from [`SearchParameters::default`] (sec. 4.3.3's values).
    #[serde(default)]
    pub parameters: SearchParameters,
}

fn one_half() -> f64 {
    0.5
}

/// The part of a search scenario a [`SearchProblem`] is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SearchPart {
    /// The `steps` field.
    Steps,
    /// A part of the world or the parameters.
    Config(ConfigPart),
}

impl fmt::Display for SearchPart {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SearchPart::Steps => write!(f, "steps"),
            SearchPart::Config(part) => write!(f, "{part}"),
        }
    }
}

/// One thing wrong with a search scenario; displays as `part: message`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SearchProblem {
    /// What is at fault.
    pub part: SearchPart,
    /// What is wrong with it.
    pub message: String,
    /// Where the part is written, when read from text.
    pub location: Option<TextPosition>,
}

impl fmt::Display for SearchProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.part, self.message)
    }
}

/// Why a search scenario could not be loaded. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum SearchScenarioError {
    /// The extension is neither `.ron` nor `.json`.
    #[error("{}: unknown scenario format: expected a .ron or .json file", file.display())]
    UnknownFormat {
        /// The file.
        file: PathBuf,
    },
    /// The path is a directory.
    #[error("{}: is a directory, not a scenario file (.ron or .json)", file.display())]
    Directory {
        /// The directory.
        file: PathBuf,
    },
    /// The file could not be read.
    #[error("{}: cannot read the file", file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// What the operating system said.
        source: io::Error,
    },
    /// The text is not a search scenario: bad syntax, a missing or misspelt field, a value of
    /// the wrong type.
    #[error("{}:{line}:{column}: {}{message}", file.display(), FieldPrefix(field))]
    Parse {
        /// The file.
        file: PathBuf,
        /// Line of the fault, from 1.
        line: usize,
        /// Column of the fault, from 1.
        column: usize,
        /// The field the parser was in, as far as it had read (`uavs[0]`); `None` at the top
        /// level. A field the message names itself is not repeated here.
        field: Option<String>,
        /// The parser's message, or a clearer one where it would mislead ([`deserialize`]).
        message: String,
    },
    /// The scenario parsed but breaks rules; one line per problem.
    #[error("{}", InvalidDisplay { file, problems })]
    Invalid {
        /// The file.
        file: PathBuf,
        /// Every problem, located in the text.
        problems: Vec<SearchProblem>,
    },
}

impl crate::load::Located for SearchProblem {
    fn location(&self) -> Option<TextPosition> {
        self.location
    }
}

impl SearchScenario {
    /// The most steps a scenario may run (`steps` is in `1..=MAX_STEPS`).
    pub const MAX_STEPS: u64 = 1_000_000;

    /// The world the simulation runs in.
    pub fn world(&self) -> SearchWorld {
        SearchWorld {
            grid: self.grid,
            prior: self.prior,
            discs: self.discs.clone(),
            uavs: self.uavs.clone(),
            targets: self.targets.clone(),
        }
    }

    /// Every problem of the scenario (unlocated), or `Ok`: `uavplan-search-track`'s rules,
    /// and that the prior discs, the one thing whose coordinates are not held to the grid,
    /// stay within +-1e9 like a mission scenario's (see `docs/scenario-format.md`).
    pub fn validate(&self) -> Result<(), Vec<SearchProblem>> {
        let mut problems = Vec::new();
        if !(1..=SearchScenario::MAX_STEPS).contains(&self.steps) {
            problems.push(SearchProblem {
                part: SearchPart::Steps,
                message: format!(
                    "must be in 1..={}, not {}",
                    SearchScenario::MAX_STEPS,
                    self.steps
                ),
                location: None,
            });
        }
        problems.extend(validate(&self.world(), &self.parameters).into_iter().map(
            |ConfigProblem { part, message }| SearchProblem {
                part: SearchPart::Config(part),
                message,
                location: None,
            },
        ));
        for (index, disc) in self.discs.iter().enumerate() {
            let mut report = |message: String| {
                problems.push(SearchProblem {
                    part: SearchPart::Config(ConfigPart::Disc { index }),
                    message,
                    location: None,
                });
            };
            // Non-finite centres and radii are search-track's to report.
            let center = disc.center;
            if center.is_finite() && !is_within_coordinate_range(center.0, center.1) {
                report(too_far_out(format_args!(
                    "center ({}, {})",
                    ShortNumber(center.0),
                    ShortNumber(center.1)
                )));
            }
            if disc.radius.is_finite() && disc.radius > MAX_COORDINATE {
                report(format!(
                    "radius must be at most 1e9 (a million kilometres), not {}",
                    ShortNumber(disc.radius)
                ));
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems)
        }
    }

    /// Reads and validates the search scenario in `path`, as RON or JSON by its extension.
    pub fn load(path: &Path) -> Result<SearchScenario, SearchScenarioError> {
        if path.is_dir() {
            return Err(SearchScenarioError::Directory {
                file: path.to_owned(),
            });
        }
        let (text, format) = read_text(path).map_err(|failure| match failure {
            ReadFailure::UnknownFormat => SearchScenarioError::UnknownFormat {
                file: path.to_owned(),
            },
            ReadFailure::Read(source) => SearchScenarioError::Read {
                file: path.to_owned(),
                source,
            },
            ReadFailure::NotUtf8(_, error) => SearchScenarioError::Parse {
                file: path.to_owned(),
                line: error.line,
                column: error.column,
                field: None,
                message: error.message,
            },
        })?;
        SearchScenario::parse(&text, format, path)
    }

    /// Parses and validates a RON search scenario; `origin` names it in errors.
    pub fn from_ron_str(
        text: &str,
        origin: impl AsRef<Path>,
    ) -> Result<SearchScenario, SearchScenarioError> {
        SearchScenario::parse(text, Format::Ron, origin.as_ref())
    }

    /// Parses and validates a search scenario in `format`; `origin` names it in errors. A
    /// leading byte order mark is skipped; the problems are sorted by where they are written.
    pub fn parse(
        text: &str,
        format: Format,
        origin: &Path,
    ) -> Result<SearchScenario, SearchScenarioError> {
        let text = without_byte_order_mark(text);
        let scenario: SearchScenario =
            deserialize(text, format).map_err(|error| SearchScenarioError::Parse {
                file: origin.to_owned(),
                line: error.line,
                column: error.column,
                field: error.field,
                message: error.message,
            })?;
        scenario.validate().map_err(|problems| {
            let mut problems: Vec<SearchProblem> = problems
                .into_iter()
                .map(|problem| SearchProblem {
                    location: locate(text, &problem),
                    ..problem
                })
                .collect();
            sort_by_position(&mut problems);
            SearchScenarioError::Invalid {
                file: origin.to_owned(),
                problems,
            }
        })?;
        Ok(scenario)
    }
}

/// Where `problem`'s part is written in `text`: a `parameters` problem at the field it names
/// when the text writes it, else at the nearest block around it that the text writes.
fn locate(text: &str, problem: &SearchProblem) -> Option<TextPosition> {
    match problem.part {
        SearchPart::Steps => TextPosition::of_field(text, "steps"),
        SearchPart::Config(part) => match part {
            ConfigPart::Grid => TextPosition::of_field(text, "grid"),
            ConfigPart::Team => TextPosition::of_field(text, "uavs"),
            ConfigPart::Prior => TextPosition::of_field(text, "prior"),
            ConfigPart::Disc { index } => TextPosition::of_element(text, "discs", index),
            ConfigPart::Uav { index } => TextPosition::of_element(text, "uavs", index),
            ConfigPart::Target { index, .. } => TextPosition::of_element(text, "targets", index),
            ConfigPart::Parameters { field } => {
                let path: Vec<&str> = std::iter::once("parameters")
                    .chain(field.split('.'))
                    .collect();
                (1..=path.len())
                    .rev()
                    .find_map(|depth| TextPosition::of_path(text, &path[..depth]))
            }
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const VALID: &str = r#"(
  name: "ok",
  steps: 10,
  grid: (width: 20, height: 20),
  uavs: [(position: (1.0, 1.0), heading: 0.0)],
  targets: [(id: 1, motion: Static((5.0, 5.0)))],
)"#;

    /// Parses `text` as `format` from origin `bad.ron`/`bad.json` and checks the error's
    /// Display (empty: no error).
    fn check(format: Format, text: &str, expected: &str) {
        let origin = match format {
            Format::Ron => "bad.ron",
            Format::Json => "bad.json",
        };
        let found = match SearchScenario::parse(text, format, Path::new(origin)) {
            Ok(_) => String::new(),
            Err(error) => error.to_string(),
        };
        assert_eq!(found, expected, "for {text}");
    }

    /// An empty team is located at the `uavs` list (it was reported as the grid's).
    #[test]
    fn an_empty_team_is_located_at_its_list() {
        check(
            Format::Ron,
            &VALID.replace("uavs: [(position: (1.0, 1.0), heading: 0.0)]", "uavs: []"),
            "bad.ron:5:9: uavs: the team has no UAV",
        );
    }

    #[test]
    fn a_minimal_scenario_takes_the_thesis_defaults() {
        check(Format::Ron, VALID, "");
        let scenario = SearchScenario::from_ron_str(VALID, "ok.ron").unwrap();
        assert_eq!(scenario.prior, 0.5);
        assert_eq!(scenario.parameters, SearchParameters::default());
    }

    #[test]
    fn parse_errors_have_a_position() {
        check(
            Format::Ron,
            &VALID.replace("heading", "headin"),
            "bad.ron:5:33: uavs[0]: Unexpected field named `headin` in `UavStart`, expected either `position` or `heading` instead",
        );
        check(
            Format::Ron,
            &VALID.replace("],\n)", "],\n  parameters: (zeta: 0.7),\n)"),
            "bad.ron:7:16: parameters: Unexpected field named `zeta` in `SearchParameters`, expected one of `step_length`, `max_turn`, `headings`, `planning_horizon`, `execution_horizon`, `sensor_accuracy`, `confirmation_threshold`, `weights`, `footprint_width`, `look_ahead_radius`, `look_ahead_half_angle`, `uncertainty`, `normalisation`, `cooperation`, `cooperation_distance`, `cooperation_heading_weight`, `tracking`, or `spreading` instead",
        );
        check(
            Format::Json,
            "{\"name\": \"x\",\n \"steps\": 1, \"grid\": {\"width\": 5}}",
            "bad.json:2:33: grid: missing field `height`",
        );
    }

    /// The messages of a scenario file's parse errors are a search scenario's too: the
    /// bounds of an integer, an optional value's `Some`.
    #[test]
    fn parse_errors_say_how_to_write_the_value() {
        check(
            Format::Ron,
            &VALID.replace("steps: 10", "steps: -10"),
            "bad.ron:3:10: steps: must be a whole number from 0 to 18446744073709551615, not -10",
        );
        check(
            Format::Ron,
            &VALID.replace(
                "],\n)",
                "],\n  parameters: (tracking: Some(range: 5.0)),\n)",
            ),
            "bad.ron:7:31: parameters.tracking: `Some(...)` holds the whole value, in its own \
             brackets: write `Some((range: ...))`, or the value alone, `(range: ...)`",
        );
    }

    #[test]
    fn validation_problems_are_located() {
        let text = VALID
            .replace("steps: 10", "steps: 0")
            .replace("(5.0, 5.0)", "(5.0, 50.0)")
            .replace("],\n)", "],\n  parameters: (headings: 0),\n)");
        check(
            Format::Ron,
            &text,
            "bad.ron:3:10: steps: must be in 1..=1000000, not 0\n\
             bad.ron:6:13: target 1: position (5.0, 50.0) is outside the world\n\
             bad.ron:7:26: parameters: headings (m) must be in 1..=9, not 0",
        );
    }

    /// `parameters` problems pointed at the `(` of `parameters` (line 9), not at the field
    /// at fault (`max_turn: 10.0` on line 12).
    #[test]
    fn a_parameters_problem_is_located_at_its_field() {
        let text = VALID.replace(
            "],\n)",
            "],\n  prior: 0.5,\n  discs: [],\n  parameters: (\n    headings: 3,\n    \
             planning_horizon: 0,\n    max_turn: 10.0,\n    sensor_accuracy: 7.5,\n    \
             tracking: Some((range: -1.0)),\n    spreading: (rate: 2.0),\n  ),\n)",
        );
        check(
            Format::Ron,
            &text,
            "bad.ron:11:23: parameters: planning_horizon (N_p) must be in 1..=8, not 0\n\
             bad.ron:12:15: parameters: max_turn must be 0 or in [0.001, pi], not 10.0\n\
             bad.ron:13:22: parameters: sensor_accuracy must be in (0.5, 1] (at 0.5 a reading says nothing, below it a detection lowers P), not 7.5\n\
             bad.ron:14:28: parameters: tracking range must be finite and > 0, not -1.0\n\
             bad.ron:15:16: parameters: spreading rate and level must be in [0, 1], not 2.0 and 0.7",
        );
        // JSON: the same fields, the same rule.
        let json = "{\"name\": \"x\", \"steps\": 1, \"grid\": {\"width\": 5, \"height\": 5},\n \
                    \"uavs\": [{\"position\": [1, 1], \"heading\": 0}], \"targets\": [],\n \
                    \"parameters\": {\"weights\": [2],\n  \"tracking\": {\"shrink\": 3}}}";
        check(
            Format::Json,
            json,
            "bad.json:3:28: parameters: weights must be 5 or 6 numbers in [0, 1], not [2.0]\n\
             bad.json:4:26: parameters: tracking shrink must be in [0, 1], not 3.0",
        );
        // A field the text does not write: the block around it.
        let unwritten = SearchProblem {
            part: SearchPart::Config(ConfigPart::Parameters {
                field: "execution_horizon",
            }),
            message: "execution_horizon (N_e) must be in 1..=N_p = 3, not 4".to_owned(),
            location: None,
        };
        assert_eq!(
            locate(&text, &unwritten),
            Some(TextPosition {
                line: 9,
                column: 15
            })
        );
    }

    /// Every `parameters` problem search-track can give names a field of the scenario's
    /// `parameters` (or a block of them), and the message is about that field.
    #[test]
    fn every_parameters_message_names_a_field() {
        use uavplan_search_track::{SpreadingParameters, TrackingParameters};
        let bad = SearchParameters {
            step_length: -1.0,
            max_turn: 9.0,
            headings: 0,
            planning_horizon: 0,
            execution_horizon: 5,
            sensor_accuracy: 2.0,
            confirmation_threshold: 2.0,
            weights: vec![],
            footprint_width: -1.0,
            look_ahead_radius: -1.0,
            look_ahead_half_angle: 9.0,
            cooperation_distance: -1.0,
            cooperation_heading_weight: -1.0,
            tracking: Some(TrackingParameters {
                range: -1.0,
                classify_after: 0,
                static_speed: -1.0,
                prior_speed: -1.0,
                initial_speed_error: -1.0,
                initial_heading_error: -1.0,
                shrink: 2.0,
                growth: -1.0,
                min_speed_error: -1.0,
                min_heading_error: -1.0,
                fit_window: 0,
                attraction_range: -1.0,
            }),
            spreading: SpreadingParameters {
                rate: 2.0,
                level: 2.0,
                max_range: -1.0,
                margin: -1.0,
                clear_on_reacquire: true,
            },
            ..SearchParameters::default()
        };
        let scenario = SearchScenario {
            parameters: bad,
            ..SearchScenario::from_ron_str(VALID, "ok.ron").unwrap()
        };
        let written = serde_json::json!({ "parameters": scenario.parameters });
        let problems = scenario.validate().unwrap_err();
        let mut fields = 0;
        for problem in &problems {
            let SearchPart::Config(ConfigPart::Parameters { field }) = problem.part else {
                continue;
            };
            let value = std::iter::once("parameters")
                .chain(field.split('.'))
                .try_fold(&written, |value, field| value.get(field));
            assert!(value.is_some(), "{field} from {problem}");
            // The message names the field as a user reads it: `tracking range`.
            assert!(
                problem.message.starts_with(&field.replace('.', " ")),
                "{field} from {problem}"
            );
            fields += usize::from(!["tracking", "spreading"].contains(&field));
        }
        assert_eq!(problems.len(), 26, "{problems:#?}");
        // All but the three messages about two fields name one.
        assert_eq!(fields, 23);
    }

    #[test]
    fn a_directory_is_not_a_scenario_file() {
        let directory = std::env::temp_dir();
        let error = SearchScenario::load(&directory).unwrap_err();
        assert_eq!(
            error.to_string(),
            format!(
                "{}: is a directory, not a scenario file (.ron or .json)",
                directory.display()
            )
        );
    }

    #[test]
    fn a_leading_byte_order_mark_is_skipped() {
        check(Format::Ron, &format!("\u{feff}{VALID}"), "");
        check(
            Format::Json,
            "\u{feff}{\"name\": \"x\", \"steps\": 1, \"grid\": {\"width\": 5, \"height\": 5}, \"uavs\": [{\"position\": [1, 1], \"heading\": 0}], \"targets\": []}",
            "",
        );
        check(
            Format::Ron,
            &format!("\u{feff}{}", VALID.replace("steps: 10", "steps: 0")),
            "bad.ron:3:10: steps: must be in 1..=1000000, not 0",
        );
    }

    #[test]
    fn disc_coordinates_are_within_a_million_kilometres_and_problems_are_in_file_order() {
        let with_discs = |discs: &str| VALID.replace("],\n)", &format!("],\n  discs: {discs},\n)"));
        check(
            Format::Ron,
            &with_discs("[(center: (-1e9, 1e9), radius: 1e9, probability: 0.5)]"),
            "",
        );
        // The disc is written after the target, so its problems come after the target's,
        // though search-track finds them first.
        check(
            Format::Ron,
            &with_discs("[(center: (1e299, 1e299), radius: 1e300, probability: 0.5)]")
                .replace("(5.0, 5.0)", "(5.0, 50.0)"),
            "bad.ron:6:13: target 1: position (5.0, 50.0) is outside the world\n\
             bad.ron:7:11: disc 0: center (1e299, 1e299) is too far out: coordinates must be within +-1e9 (a million kilometres)\n\
             bad.ron:7:11: disc 0: radius must be at most 1e9 (a million kilometres), not 1e300",
        );
        // Numbers as messages write them (`ShortNumber`): `10000000000`, not `10000000000.0`.
        check(
            Format::Ron,
            &with_discs("[(center: (1.5e9, 0.0), radius: 1e10, probability: 0.5)]"),
            "bad.ron:7:11: disc 0: center (1500000000, 0) is too far out: coordinates must be within +-1e9 (a million kilometres)\n\
             bad.ron:7:11: disc 0: radius must be at most 1e9 (a million kilometres), not 10000000000",
        );
    }

    #[test]
    fn unknown_extensions_and_missing_files_name_the_file() {
        let error = SearchScenario::load(Path::new("s/x.yaml")).unwrap_err();
        assert_eq!(
            error.to_string(),
            "s/x.yaml: unknown scenario format: expected a .ron or .json file"
        );
        let error = SearchScenario::load(Path::new("does/not/exist.ron")).unwrap_err();
        assert_eq!(
            error.to_string(),
            "does/not/exist.ron: cannot read the file"
        );
    }

    #[test]
    fn the_shipped_search_scenarios_load() {
        let directory = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/search");
        let mut names = Vec::new();
        for entry in std::fs::read_dir(&directory).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "ron") {
                let scenario = SearchScenario::load(&path).unwrap();
                assert!(!scenario.uavs.is_empty());
                names.push(path.file_stem().unwrap().to_string_lossy().into_owned());
            }
        }
        names.sort();
        assert_eq!(names, ["fig4-11", "fig4-18", "fig4-5"]);
    }
}
