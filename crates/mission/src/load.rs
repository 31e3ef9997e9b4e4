//! Reading and writing scenario files (RON or JSON, chosen by extension), with errors that
//! name the file, line and column.

mod requested;

use crate::locate::{
    LastToken, TextIndex, TextPosition, Unclosed, closing, is_identifier_char, offset_of,
    position_of, skip_blanks, unclosed_bracket, unclosed_comment,
};
use crate::scenario::Scenario;
use crate::validate::{EntityRef, ScenarioProblem};
use requested::{IntegerType, Recording, Requested};
use serde::de::DeserializeOwned;
use serde_path_to_error::{Path as FieldPath, Segment};
use std::cell::Cell;
use std::fmt;
use std::io::{self, Write as _};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The text formats a scenario can be written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Rusty Object Notation, extension `.ron`: the format of the shipped scenarios.
    Ron,
    /// JSON, extension `.json`, in serde's representation of the same structure.
    Json,
}

impl Format {
    /// The format named by the extension of `path` (`.ron` or `.json`, in any case).
    pub fn from_path(path: &Path) -> Option<Format> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "ron" => Some(Format::Ron),
            "json" => Some(Format::Json),
            _ => None,
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Ron => "RON",
            Format::Json => "JSON",
        })
    }
}

/// Why a scenario could not be loaded or saved. Every variant names the file (for text that
/// came from elsewhere, the origin name given to the parser).
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The extension is neither `.ron` nor `.json`.
    #[error("{}: unknown scenario format: expected a .ron or .json file", file.display())]
    UnknownFormat {
        /// The file.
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
    /// The file could not be written.
    #[error("{}: cannot write the file", file.display())]
    Write {
        /// The file.
        file: PathBuf,
        /// What the operating system said.
        source: io::Error,
    },
    /// The scenario could not be turned into text.
    #[error("{}: cannot write the scenario as {format}: {message}", file.display())]
    Serialize {
        /// The file.
        file: PathBuf,
        /// The format it was to be written in.
        format: Format,
        /// The serializer's message.
        message: String,
    },
    /// The text is not a scenario in the format: bad syntax, a missing or misspelt field,
    /// a value of the wrong type.
    #[error("{}:{line}:{column}: {}{message}", file.display(), FieldPrefix(field))]
    Parse {
        /// The file.
        file: PathBuf,
        /// The format it was read as.
        format: Format,
        /// Line of the fault, from 1.
        line: usize,
        /// Column of the fault, from 1.
        column: usize,
        /// The field the parser was in, as far as it had read (`vehicles[0].id`, `events[2]`);
        /// `None` at the top level. A field the message names itself is not repeated here.
        field: Option<String>,
        /// The parser's message, or a clearer one where it would mislead ([`deserialize`]).
        message: String,
    },
    /// The scenario parsed but breaks validation rules; one line per problem.
    #[error("{}", InvalidDisplay { file, problems })]
    Invalid {
        /// The file.
        file: PathBuf,
        /// Every problem found, each with its location in the text when it was found.
        problems: Vec<ScenarioProblem>,
    },
}

impl ScenarioError {
    /// The file (or origin name) the error is about.
    pub fn file(&self) -> &Path {
        match self {
            ScenarioError::UnknownFormat { file }
            | ScenarioError::Read { file, .. }
            | ScenarioError::Write { file, .. }
            | ScenarioError::Serialize { file, .. }
            | ScenarioError::Parse { file, .. }
            | ScenarioError::Invalid { file, .. } => file,
        }
    }
}

/// A validation problem that may know where in the file it is written.
pub(crate) trait Located: fmt::Display {
    /// Line and column of the entity at fault, when found in the text.
    fn location(&self) -> Option<TextPosition>;
}

impl Located for ScenarioProblem {
    fn location(&self) -> Option<TextPosition> {
        self.location
    }
}

/// Displays validation problems as `file:line:column: problem` lines (scenario files and
/// search-scenario files alike).
pub(crate) struct InvalidDisplay<'a, P> {
    pub(crate) file: &'a Path,
    pub(crate) problems: &'a [P],
}

impl<P: Located> fmt::Display for InvalidDisplay<'_, P> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, problem) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            match problem.location() {
                Some(location) => write!(f, "{}:{location}: {problem}", self.file.display())?,
                None => write!(f, "{}: {problem}", self.file.display())?,
            }
        }
        Ok(())
    }
}

impl Scenario {
    /// Reads and validates the scenario in `path`, as RON or JSON by its extension.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let (text, format) = read_text(path).map_err(|failure| match failure {
            ReadFailure::UnknownFormat => ScenarioError::UnknownFormat {
                file: path.to_owned(),
            },
            ReadFailure::Read(source) => ScenarioError::Read {
                file: path.to_owned(),
                source,
            },
            ReadFailure::NotUtf8(format, error) => ScenarioError::Parse {
                file: path.to_owned(),
                format,
                line: error.line,
                column: error.column,
                field: None,
                message: error.message,
            },
        })?;
        Scenario::parse(&text, format, path)
    }

    /// Parses and validates a RON scenario; `origin` names it in errors (a file name, or
    /// something like `<stdin>`).
    pub fn from_ron_str(text: &str, origin: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        Scenario::parse(text, Format::Ron, origin.as_ref())
    }

    /// Parses and validates a JSON scenario; `origin` names it in errors.
    pub fn from_json_str(text: &str, origin: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        Scenario::parse(text, Format::Json, origin.as_ref())
    }

    /// Parses and validates a scenario in `format`; `origin` names it in errors. A leading
    /// byte order mark is skipped.
    pub fn parse(text: &str, format: Format, origin: &Path) -> Result<Scenario, ScenarioError> {
        let text = without_byte_order_mark(text);
        let scenario: Scenario =
            deserialize(text, format).map_err(|error| ScenarioError::Parse {
                file: origin.to_owned(),
                format,
                line: error.line,
                column: error.column,
                field: error.field,
                message: error.message,
            })?;
        scenario
            .validate()
            .map_err(|problems| ScenarioError::Invalid {
                file: origin.to_owned(),
                problems: locate_problems(text, problems),
            })?;
        Ok(scenario)
    }

    /// The scenario as pretty-printed RON in the style of the shipped scenarios (one line per
    /// vehicle, target, obstacle and event), which [`Scenario::from_ron_str`] reads back to an
    /// equal value.
    pub fn to_ron_string(&self) -> Result<String, ron::Error> {
        let config = ron::ser::PrettyConfig::new().depth_limit(2).indentor("  ");
        let mut text = ron::ser::to_string_pretty(self, config)?;
        text.push('\n');
        Ok(text)
    }

    /// The scenario as pretty-printed JSON. JSON has no NaN or infinity: serde_json writes
    /// them as `null`, which does not read back (a valid scenario has none).
    pub fn to_json_string(&self) -> Result<String, serde_json::Error> {
        let mut text = serde_json::to_string_pretty(self)?;
        text.push('\n');
        Ok(text)
    }

    /// Writes the scenario to `path`, as pretty RON or JSON by its extension.
    ///
    /// The text goes to a temporary file in the same directory, which is then renamed over
    /// `path`, so a reader sees either the old file or the whole new one. The scenario is not
    /// validated: a scenario being designed may be saved half-finished.
    pub fn save(&self, path: &Path) -> Result<(), ScenarioError> {
        let format = Format::from_path(path).ok_or_else(|| ScenarioError::UnknownFormat {
            file: path.to_owned(),
        })?;
        let serialize_error = |message: String| ScenarioError::Serialize {
            file: path.to_owned(),
            format,
            message,
        };
        let text = match format {
            Format::Ron => self
                .to_ron_string()
                .map_err(|e| serialize_error(e.to_string()))?,
            Format::Json => self
                .to_json_string()
                .map_err(|e| serialize_error(e.to_string()))?,
        };
        write_atomically(path, text.as_bytes()).map_err(|source| ScenarioError::Write {
            file: path.to_owned(),
            source,
        })
    }
}

/// Why a file's text could not be had ([`read_text`]).
pub(crate) enum ReadFailure {
    /// The extension is neither `.ron` nor `.json`.
    UnknownFormat,
    /// The file could not be read.
    Read(io::Error),
    /// The file, of the format, is not UTF-8 text: where it stops being ([`utf8_text`]).
    NotUtf8(Format, SyntaxError),
}

/// The text of `path` and its format, by the extension (checked before the file is read).
pub(crate) fn read_text(path: &Path) -> Result<(String, Format), ReadFailure> {
    let format = Format::from_path(path).ok_or(ReadFailure::UnknownFormat)?;
    let bytes = std::fs::read(path).map_err(ReadFailure::Read)?;
    let text = utf8_text(bytes).map_err(|error| ReadFailure::NotUtf8(format, error))?;
    Ok((text, format))
}

/// `bytes` as text, or where it stops being UTF-8: the line and column of the first byte
/// that is not, and a message that says so (and, for a file that starts with UTF-16's byte
/// order mark, that it looks like UTF-16). A file read with `read_to_string` said only
/// "stream did not contain valid UTF-8".
///
/// ```
/// use uavplan_mission::utf8_text;
///
/// let error = utf8_text(b"(name: \"x\",\n world: \xff)".to_vec()).unwrap_err();
/// assert_eq!(error.to_string(), "2:9: not UTF-8 text (byte 0xFF)");
/// ```
pub fn utf8_text(bytes: Vec<u8>) -> Result<String, SyntaxError> {
    String::from_utf8(bytes).map_err(|error| {
        let bytes = error.as_bytes();
        let valid = error.utf8_error().valid_up_to();
        let before = std::str::from_utf8(&bytes[..valid]).expect("valid up to here");
        let position = position_of(before, before.len());
        let message = if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
            "not UTF-8 text: it starts as UTF-16 does; save it as UTF-8".to_owned()
        } else {
            format!("not UTF-8 text (byte 0x{:02X})", bytes[valid])
        };
        SyntaxError {
            line: position.line,
            column: position.column,
            field: None,
            message,
        }
    })
}

/// Where and why a text is not a value of the type it was read as ([`deserialize`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SyntaxError {
    /// Line of the fault, from 1.
    pub line: usize,
    /// Column of the fault, from 1.
    pub column: usize,
    /// The field the parser was in, as far as it had read (`vehicles[0].id`); `None` at the
    /// top level. A field the message names itself is not repeated here.
    pub field: Option<String>,
    /// The parser's message, or a clearer one where it would mislead, without a position.
    pub message: String,
}

impl SyntaxError {
    /// The field and the message, without the position: `vehicles[0].speed: Expected float`.
    pub fn described(&self) -> String {
        format!("{}{}", FieldPrefix(&self.field), self.message)
    }
}

impl fmt::Display for SyntaxError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.described())
    }
}

impl std::error::Error for SyntaxError {}

/// `text` without its leading UTF-8 byte order mark, if it has one. Some Windows editors
/// write one; neither parser skips it, and an editor does not show it, so a column counted
/// after it is the column the user sees.
pub fn without_byte_order_mark(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Deserializes `text` as `format`, with the position and the field of the fault on error:
/// what the scenario loaders use, for any other value read from a text (the GUI's request
/// bodies).
///
/// RON is read with the `implicit_some` extension, so an optional field may be written as its
/// bare value (`window: (open: 10, close: 20)`) as well as `Some(...)`.
///
/// Where RON's message would mislead, it is replaced: an integer out of bounds gets its type's
/// bounds, a bracket left open is named, an optional value's odd `Some` gets how to write it,
/// and a few more (`docs/scenario-format.md`, "Errors").
///
/// ```
/// use uavplan_mission::{Format, deserialize};
///
/// #[derive(serde::Deserialize)]
/// struct Request {
///     horizon: usize,
/// }
/// let error = deserialize::<Request>("{\"horizon\": -2}", Format::Json).err().unwrap();
/// assert_eq!(error.field.as_deref(), Some("horizon"));
/// assert_eq!(error.to_string(), "1:14: horizon: invalid value: integer `-2`, expected usize");
/// ```
pub fn deserialize<T: DeserializeOwned>(text: &str, format: Format) -> Result<T, SyntaxError> {
    match format {
        Format::Ron => {
            let options = ron::Options::default()
                .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
            let requested = Cell::new(Requested::default());
            let mut deserializer = ron::Deserializer::from_str_with_options(text, &options)
                .map_err(|error| ron_syntax_error(text, &error, None, Requested::default()))?;
            let value =
                serde_path_to_error::deserialize(Recording::new(&mut deserializer, &requested))
                    .map_err(|error| {
                        let path = error.path().clone();
                        let error = deserializer.span_error(error.into_inner());
                        ron_syntax_error(text, &error, Some(&path), requested.get())
                    })?;
            deserializer.end().map_err(|error| {
                let error = deserializer.span_error(error);
                ron_syntax_error(text, &error, None, Requested::default())
            })?;
            Ok(value)
        }
        Format::Json => {
            let json_error = |error: serde_json::Error, path: Option<&FieldPath>| {
                let (line, column) = (error.line(), error.column());
                // serde_json appends the position to its message; we put it in front.
                let message = error.to_string();
                let suffix = format!(" at line {line} column {column}");
                let message = json_message(message.strip_suffix(&suffix).unwrap_or(&message));
                SyntaxError {
                    line,
                    column: column.max(1),
                    field: field_path(path, &message),
                    message,
                }
            };
            let mut deserializer = serde_json::Deserializer::from_str(text);
            let value = serde_path_to_error::deserialize(&mut deserializer).map_err(|error| {
                let path = error.path().clone();
                json_error(error.into_inner(), Some(&path))
            })?;
            deserializer
                .end()
                .map_err(|error| json_error(error, None))?;
            Ok(value)
        }
    }
}

/// The path of the field the parser was in (`vehicles[0].id`), as far as it is known: a
/// syntax error inside a value whose key was not read yet ends the path there. A last field
/// or variant `message` names already (an unknown field, `sped`) is left off the path; an
/// error at the top level has none.
fn field_path(path: Option<&FieldPath>, message: &str) -> Option<String> {
    field_path_of(&known_segments(path), message)
}

/// The segments of `path` up to the first that serde_path_to_error could not name.
fn known_segments(path: Option<&FieldPath>) -> Vec<&Segment> {
    path.into_iter()
        .flatten()
        .take_while(|segment| !matches!(segment, Segment::Unknown))
        .collect()
}

/// [`field_path`] of known segments.
fn field_path_of(known: &[&Segment], message: &str) -> Option<String> {
    let named_in_message = |segment: &Segment| match segment {
        Segment::Map { key } => message.contains(&format!("`{key}`")),
        Segment::Enum { variant } => message.contains(&format!("`{variant}")),
        _ => false,
    };
    let shown = match known.split_last() {
        Some((last, rest)) if named_in_message(last) => rest,
        _ => known,
    };
    let mut text = String::new();
    for segment in shown {
        match segment {
            Segment::Seq { index } => text.push_str(&format!("[{index}]")),
            named => {
                if !text.is_empty() {
                    text.push('.');
                }
                text.push_str(&named.to_string());
            }
        }
    }
    (!text.is_empty()).then_some(text)
}

/// A RON error as a [`SyntaxError`]: where the fault is, the field, and the message, in the
/// file's words where ron's own would mislead ([`ron_fault`]).
fn ron_syntax_error(
    text: &str,
    error: &ron::error::SpannedError,
    path: Option<&FieldPath>,
    requested: Requested,
) -> SyntaxError {
    let fault = ron_fault(text, error, requested);
    let field = fault.field.clone().map(|key| Segment::Map { key });
    let mut segments = known_segments(path);
    if fault.no_entry_begun && matches!(segments.last(), Some(Segment::Seq { .. })) {
        // The list's next entry, which the parser was about to read, is not there: the path
        // ends at the list.
        segments.pop();
    }
    segments.extend(&field);
    SyntaxError {
        line: fault.position.line,
        column: fault.position.column,
        field: field_path_of(&segments, &fault.message),
        message: fault.message,
    }
}

/// Where a RON error is and what to say of it.
struct RonFault {
    position: TextPosition,
    message: String,
    /// The fault stands where a list's next entry or its `]` goes, so the entry the parser
    /// was about to read is not in the file.
    no_entry_begun: bool,
    /// The field whose value is at fault, when ron failed after reading it, so that the
    /// path ends at the field's struct.
    field: Option<String>,
}

/// Where `error` is, and its message, ron's or a better one:
///
/// - an integer out of bounds, or a decimal where a whole number goes, gets the bounds of the
///   type it was read as (the field's, or its suffix's in `300u8`), and its position is that
///   of its sign;
/// - a position in the blank before the value at fault (ron starts some spans there) moves to
///   the value;
/// - where the parser wanted a separator or a closing bracket (not a value of some type), a
///   closing bracket of the wrong kind, a field name where a list's next entry goes, or a
///   list's next entry where a struct's next field goes, says which bracket is still open; so
///   does the end of the file with one open ([`unclosed_bracket`]);
/// - an optional value's `Some` written oddly (`some(...)`, `Some(open: ...)`) says how to
///   write it;
/// - otherwise [`ron_message`].
fn ron_fault(text: &str, error: &ron::error::SpannedError, requested: Requested) -> RonFault {
    let position = |p: ron::error::Position| TextPosition {
        line: p.line,
        column: p.col,
    };
    let (start, end) = (position(error.span.start), position(error.span.end));
    let plain = |position: TextPosition, message: String| RonFault {
        position,
        message,
        no_entry_begun: false,
        field: None,
    };
    let whole_number = |integer: IntegerType, written: &str| {
        let (min, max) = integer.bounds();
        format!("must be a whole number from {min} to {max}, not {written}")
    };
    // At the comment, not at a bracket the end of the file left open (`value: 50.0 /* ...`
    // blamed the target's `(`).
    if matches!(error.code, ron::Error::UnclosedBlockComment)
        && let Some(at) = unclosed_comment(text)
    {
        return plain(
            at,
            "this `/*` comment is not closed by the end of the file: a `*/` may be missing"
                .to_owned(),
        );
    }
    if matches!(error.code, ron::Error::IntegerOutOfBounds)
        && let Some((at, written)) = integer_literal(text, start, end)
    {
        match written.find(['i', 'u']) {
            // No digit of any base is an `i` or a `u`: one of them starts a type suffix,
            // which ron read the number as.
            Some(suffix_at) => {
                if let Some(suffix) = IntegerType::of_suffix(&written[suffix_at..]) {
                    let (min, max) = suffix.bounds();
                    let suffix = &written[suffix_at..];
                    return plain(
                        at,
                        format!(
                            "`{written}` does not fit its suffix's type, {suffix}, which holds \
                             {min} to {max}: write the number without the suffix"
                        ),
                    );
                }
            }
            None => {
                if let Some(integer) = requested.integer {
                    return plain(at, whole_number(integer, written));
                }
            }
        }
    }
    if matches!(error.code, ron::Error::InvalidIntegerDigit { .. })
        && let Some(integer) = requested.integer
        && let Some((at, written)) = integer_literal(text, start, end)
    {
        // `id: 1e3`: ron read a whole number and found a letter in it.
        return plain(at, whole_number(integer, written));
    }
    // After the last value in brackets (`RemoveTarget(8.5)`, `ids: [1.5]`) ron wants the
    // closing bracket where a comma goes elsewhere.
    if matches!(
        error.code,
        ron::Error::ExpectedComma
            | ron::Error::ExpectedStructLikeEnd
            | ron::Error::ExpectedArrayEnd
    ) && let Some(integer) = requested.integer
        && let Some((at, written, field)) = decimal_read_as_integer(text, start)
    {
        // `id: 1.5`: ron read the whole number 1 and found `.` where a comma goes.
        return RonFault {
            field,
            ..plain(at, whole_number(integer, written))
        };
    }
    let at = skip_blanks(text, start, end);
    let structural = matches!(
        error.code,
        ron::Error::ExpectedComma
            | ron::Error::ExpectedArrayEnd
            | ron::Error::ExpectedStructLikeEnd
            | ron::Error::ExpectedMapEnd
    );
    let entry_expected = matches!(
        error.code,
        ron::Error::ExpectedComma
            | ron::Error::ExpectedArrayEnd
            | ron::Error::ExpectedDifferentStructName { .. }
            | ron::Error::ExpectedNamedStructLike(_)
            | ron::Error::ExpectedStructLike
    );
    // A struct's next field name: after the comma that ends a field, a closing bracket of
    // another kind is the struct's `)` missing.
    let field_expected = matches!(error.code, ron::Error::ExpectedIdentifier);
    let what = |bracket: char| match bracket {
        '[' => "the list".to_owned(),
        _ => format!("the `{bracket}`"),
    };
    let unclosed = match unclosed_bracket(text, at) {
        Some(Unclosed::ClosedByAnother {
            open,
            at: opened_at,
            found,
        }) if structural || entry_expected || field_expected => Some((
            open,
            format!(
                "{} opened at {opened_at} is not closed before this `{found}`: a `{}` may be \
                 missing, or the `{found}` is one too many",
                what(open),
                closing(open)
            ),
        )),
        Some(Unclosed::FieldInList { at: opened_at }) if entry_expected => Some((
            '[',
            format!(
                "the list opened at {opened_at} is not closed before here: a `]` may be missing"
            ),
        )),
        Some(Unclosed::EntryInStruct { at: opened_at })
            if matches!(
                error.code,
                ron::Error::ExpectedIdentifier | ron::Error::ExpectedComma
            ) =>
        {
            Some((
                '(',
                format!(
                    "the `(` opened at {opened_at} is not closed before this `(`, which begins \
                     the list's next entry: a `)` may be missing"
                ),
            ))
        }
        Some(Unclosed::AtEnd {
            open,
            at: opened_at,
            error_at,
        }) if match error_at {
            LastToken::Past => true,
            LastToken::Bracket => structural || entry_expected,
            LastToken::Value => structural,
        } =>
        {
            Some((
                open,
                format!(
                    "{} opened at {opened_at} is not closed by the end of the file: a `{}` may \
                     be missing",
                    what(open),
                    closing(open)
                ),
            ))
        }
        _ => None,
    };
    if let Some((bracket, message)) = unclosed {
        return RonFault {
            position: at,
            message,
            no_entry_begun: bracket == '[',
            field: None,
        };
    }
    if requested.in_option
        && let Some(message) = option_message(text, at)
    {
        return plain(at, message);
    }
    plain(at, ron_message(text, error))
}

/// The number literal whose digits ron's span `start..end` begins in, as written: from its
/// sign and base prefix (which ron's span leaves out) to its end, a fraction or exponent
/// included (`-1.5`, `4294967296.5`), and a type suffix (`300u8`, which ron read as that
/// type, not the field's); `None` where no number stands there.
fn integer_literal(
    text: &str,
    start: TextPosition,
    end: TextPosition,
) -> Option<(TextPosition, &str)> {
    let mut start = offset_of(text, start).min(offset_of(text, end));
    // The span of a suffixed literal's error starts at its suffix: back to its digits.
    start -= text[..start].len()
        - text[..start]
            .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '.'))
            .len();
    if ["0x", "0o", "0b"]
        .iter()
        .any(|prefix| text[..start].ends_with(prefix))
    {
        start -= 2;
    }
    if text[..start].ends_with(['-', '+']) {
        start -= 1;
    }
    let mut end = start;
    let mut previous = '\0';
    for c in text[start..].chars() {
        let sign_of_exponent = matches!(c, '+' | '-') && matches!(previous, 'e' | 'E');
        let first_sign = end == start && matches!(c, '+' | '-');
        if !(c.is_ascii_alphanumeric() || matches!(c, '_' | '.') || sign_of_exponent || first_sign)
        {
            break;
        }
        previous = c;
        end += c.len_utf8();
    }
    let written = &text[start..end];
    let has_digit = written.chars().any(|c| c.is_ascii_digit());
    has_digit.then(|| (position_of(text, start), written))
}

/// A decimal number (`1.5`) where ron, reading a whole number, stopped at the `.` at
/// `stop`: the number as written ([`integer_literal`]), and the name of the field it is the
/// value of (`id` in `id: 1.5`), if any.
fn decimal_read_as_integer(
    text: &str,
    stop: TextPosition,
) -> Option<(TextPosition, &str, Option<String>)> {
    let stop = offset_of(text, stop);
    let after = text[stop..].strip_prefix('.')?;
    let before = &text[..stop];
    let digits = before.len()
        - before
            .trim_end_matches(|c: char| c.is_ascii_digit() || c == '_')
            .len();
    if digits == 0 || !after.starts_with(|c: char| c.is_ascii_digit()) {
        return None;
    }
    let digits_start = position_of(text, stop - digits);
    let (at, written) = integer_literal(text, digits_start, digits_start)?;
    let before_value = text[..offset_of(text, at)].trim_end();
    let field = before_value
        .strip_suffix(':')
        .map(|name| trailing_identifier(name.trim_end()).to_owned());
    Some((at, written, field.filter(|name| !name.is_empty())))
}

/// The identifier `text` ends with (`PopUpTarget` of `event: PopUpTarget`), maybe empty.
fn trailing_identifier(text: &str) -> &str {
    &text[text.trim_end_matches(is_identifier_char).len()..]
}

/// How to write an optional value, when what stands at `at`, where an `Option`'s content
/// failed to parse, shows its `Some` or `None` written oddly: `some(...)` or `NONE`, the
/// content of `Some(...)` without its own brackets (`Some(open: 10, close: 20)` for a struct),
/// or `Some` without brackets.
fn option_message(text: &str, at: TextPosition) -> Option<String> {
    let offset = offset_of(text, at);
    let (before, rest) = text.split_at(offset);
    let word: String = rest
        .chars()
        .take_while(|&c| c.is_alphanumeric() || c == '_')
        .collect();
    if word.eq_ignore_ascii_case("some") && word != "Some" {
        return Some(format!(
            "`{word}` is not `Some`: write `Some(...)`, with a capital S, or the value alone"
        ));
    }
    if word.eq_ignore_ascii_case("none") && word != "None" {
        return Some(format!(
            "`{word}` is not `None`: write `None`, with a capital N"
        ));
    }
    let ends_with_some = |text: &str| {
        text.trim_end()
            .strip_suffix("Some")
            .is_some_and(|rest| !rest.ends_with(|c: char| c.is_alphanumeric() || c == '_'))
    };
    let before = before.trim_end();
    if let Some(inside) = before.strip_suffix('(')
        && ends_with_some(inside)
        && !word.is_empty()
        && rest[word.len()..].trim_start().starts_with(':')
    {
        return Some(format!(
            "`Some(...)` holds the whole value, in its own brackets: write \
             `Some(({word}: ...))`, or the value alone, `({word}: ...)`"
        ));
    }
    if ends_with_some(before) {
        return Some(
            "`Some` takes its value in brackets: write `Some(...)`, or the value alone".to_owned(),
        );
    }
    None
}

/// Shows a parse error's field as the prefix of its message: `vehicles[0].id: `, or nothing.
pub(crate) struct FieldPrefix<'a>(pub(crate) &'a Option<String>);

impl fmt::Display for FieldPrefix<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(field) => write!(f, "{field}: "),
            None => Ok(()),
        }
    }
}

/// ron's message for `error`, or a better one where ron's misleads: where ron suggests a raw
/// identifier for a number (`Risk(0.4)`, a SAM site's risk without its field name; a tuple
/// where a struct goes; a number where a variant's name goes).
fn ron_message(text: &str, error: &ron::error::SpannedError) -> String {
    if let ron::Error::SuggestRawIdentifier(found) = &error.code
        && found.parse::<f64>().is_ok()
        && text_before(text, error.span.start)
            .trim_end()
            .strip_suffix('(')
            .is_some_and(|before| {
                let before = before.trim_end();
                before
                    .strip_suffix("Risk")
                    .is_some_and(|rest| !rest.ends_with(|c: char| c.is_alphanumeric() || c == '_'))
            })
    {
        return format!(
            "Risk takes a named field: write `Risk(sigma: {found})`, not `Risk({found})`"
        );
    }
    let before = text_before(text, error.span.start);
    if let ron::Error::ExpectedDifferentStructName { expected, found } = &error.code
        && let Some(inside) = before.trim_end().strip_suffix('(')
        && let variant = trailing_identifier(inside.trim_end())
        && !variant.is_empty()
        && text[before.len()..]
            .trim_start()
            .strip_prefix(found.as_str())
            .is_some_and(|rest| rest.trim_start().starts_with(':'))
    {
        // `PopUpTarget(id: 14, ...)`: the variant's brackets taken for the struct's.
        return format!(
            "`{variant}(...)` holds a whole {expected}, in its own brackets: write \
             `{variant}(({found}: ...))`"
        );
    }
    if let ron::Error::SuggestRawIdentifier(found) = &error.code
        && found.parse::<f64>().is_ok()
    {
        // ron reads the number as a name: of a field, after `(` or `,` (a tuple written
        // where a struct goes, `window: (60.0, 300.0)`), or of a variant (`risk: 0.4`).
        return if before.trim_end().ends_with(['(', ',']) {
            format!(
                "the fields here are written by name (`name: value`), not as a bare value `{found}`"
            )
        } else {
            format!("the name of a variant is expected here, not the number `{found}`")
        };
    }
    error.code.to_string()
}

/// serde_json's `message`, or a better one where it leaves the user guessing: `{"Risk": 0.4}`,
/// a SAM site's risk written without its field name, is "expected struct variant".
fn json_message(message: &str) -> String {
    if message.ends_with("expected struct variant SamRisk::Risk")
        && let Some(found) = message.split('`').nth(1)
        && found.parse::<f64>().is_ok()
    {
        return format!(
            "Risk takes a named field: write `{{\"Risk\": {{\"sigma\": {found}}}}}`, not \
             `{{\"Risk\": {found}}}`"
        );
    }
    message.to_owned()
}

/// The part of `text` before ron's `position` (1-based line, 1-based column in characters).
fn text_before(text: &str, position: ron::error::Position) -> &str {
    let position = TextPosition {
        line: position.line,
        column: position.col,
    };
    &text[..offset_of(text, position)]
}

/// Sorts validation problems into the order a user reads the file in: by line and column,
/// those without a position last, and otherwise as found.
pub(crate) fn sort_by_position<P: Located>(problems: &mut [P]) {
    problems.sort_by_key(|problem| {
        let location = problem.location();
        (location.is_none(), location)
    });
}

/// Fills in where each problem's entity is written in `text`, and sorts the problems by
/// where they are written ([`sort_by_position`]).
fn locate_problems(text: &str, mut problems: Vec<ScenarioProblem>) -> Vec<ScenarioProblem> {
    if problems.is_empty() {
        return problems;
    }
    let mut index = TextIndex::new(text);
    for problem in &mut problems {
        problem.location = match problem.entity {
            EntityRef::World => index.field("world"),
            EntityRef::Vehicle { index: i, .. } => index.element("vehicles", i),
            EntityRef::Target { index: i, .. } => index.element("targets", i),
            EntityRef::Obstacle { index: i, .. } => index.element("obstacles", i),
            EntityRef::SamSite { index: i, .. } => index.element("sam_sites", i),
            EntityRef::UncertaintyRegion { index: i, .. } => {
                index.element("uncertainty_regions", i)
            }
            EntityRef::Event { index: i, .. } => index.element("events", i),
        };
    }
    sort_by_position(&mut problems);
    problems
}

/// A hidden name beside `path` that no other call of this process gives: `.NAME.PID-N.SUFFIX`
/// (the pid tells processes apart, the count the calls of one). `None` for a path that names
/// no file. Temporary files of [`write_atomically`] and of the CLI's `--out` are named so.
pub fn hidden_sibling(path: &Path, suffix: &str) -> Option<PathBuf> {
    static CALLS: AtomicU64 = AtomicU64::new(0);
    let name = path.file_name()?;
    let directory = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    let mut hidden = std::ffi::OsString::from(".");
    hidden.push(name);
    hidden.push(format!(
        ".{}-{}.{suffix}",
        std::process::id(),
        CALLS.fetch_add(1, Ordering::Relaxed)
    ));
    Some(directory.join(hidden))
}

/// Writes `bytes` to a fresh temporary file beside `path`, flushes it to disk, and renames it
/// over `path`, so a reader sees the old file or the whole new one, never half of it.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let temporary = hidden_sibling(path, "tmp")
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the path names no file"))?;
    let written = (|| {
        let mut file = std::fs::File::create(&temporary)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&temporary, path)
    })();
    if written.is_err() {
        // Best effort: the error that matters is the one being returned.
        let _ = std::fs::remove_file(&temporary);
    }
    written
}

#[cfg(test)]
mod tests {
    use super::*;

    const VALID: &str = r#"(
  name: "ok",
  world: (min: (0.0, 0.0), max: (10.0, 10.0)),
  vehicles: [(id: 1, position: (1.0, 1.0), speed: 1.0)],
  targets: [(id: 1, position: (9.0, 9.0), value: 1.0)],
)"#;

    /// Parses `text` as `format` from origin `bad.ron` or `bad.json` and checks the error's
    /// Display (empty: no error).
    fn check(format: Format, text: &str, expected: &str) {
        let origin = match format {
            Format::Ron => "bad.ron",
            Format::Json => "bad.json",
        };
        let found = match Scenario::parse(text, format, Path::new(origin)) {
            Ok(_) => String::new(),
            Err(error) => error.to_string(),
        };
        assert_eq!(found, expected, "for {text}");
    }

    #[test]
    fn ron_parse_errors_have_a_position() {
        check(Format::Ron, VALID, "");
        check(
            Format::Ron,
            &VALID.replace("speed", "sped"),
            "bad.ron:4:44: vehicles[0]: Unexpected field named `sped` in `Vehicle`, expected one of `id`, `position`, `speed`, `kind`, or `available_at` instead",
        );
    }

    #[test]
    fn parse_errors_name_the_field_at_fault() {
        // Into lists, structs and an event's variant, in both formats.
        check(
            Format::Ron,
            &VALID.replace(
                "(id: 1, position: (9.0, 9.0)",
                "(id: -1, position: (9.0, 9.0)",
            ),
            "bad.ron:5:18: targets[0].id: must be a whole number from 0 to 4294967295, not -1",
        );
        check(
            Format::Ron,
            &VALID.replace(
                "\n)",
                "\n  events: [(time: 1.0, event: PopUpTarget((id: 2, position: (5.0, \"a\"))))],\n)",
            ),
            "bad.ron:6:67: events[0].event.PopUpTarget.position[1]: Expected float",
        );
        check(
            Format::Json,
            r#"{"name": "x", "world": {"min": [0.0, 0.0], "max": [1.0, true]}}"#,
            "bad.json:1:60: world.max[1]: invalid type: boolean `true`, expected f64",
        );
        // Unknown fields of an event's or a risk's own fields are refused too.
        check(
            Format::Ron,
            &VALID.replace(
                "\n)",
                "\n  events: [(time: 1.0, event: VehicleMoved(id: 1, position: (5.0, 5.0), sped: 2))],\n)",
            ),
            "bad.ron:6:73: events[0].event.VehicleMoved: Unexpected field named `sped` in `VehicleMoved`, expected either `id` or `position` instead",
        );
        // A number where a variant's name goes.
        check(
            Format::Ron,
            &VALID.replace(
                "\n)",
                "\n  sam_sites: [(id: 5, position: (5.0, 5.0), radius: 1.0, risk: 0.4)],\n)",
            ),
            "bad.ron:6:64: sam_sites[0].risk: the name of a variant is expected here, not the number `0.4`",
        );
        // A tuple where a struct goes, a decimal where a whole number goes: said in words.
        check(
            Format::Ron,
            &VALID.replace("value: 1.0)]", "value: 1.0, window: (60.0, 300.0))]"),
            "bad.ron:5:64: targets[0].window: the fields here are written by name (`name: value`), not as a bare value `60.0`",
        );
        check(
            Format::Ron,
            &VALID.replace(
                "(id: 1, position: (1.0, 1.0)",
                "(id: 1.5, position: (1.0, 1.0)",
            ),
            "bad.ron:4:19: vehicles[0].id: must be a whole number from 0 to 4294967295, not 1.5",
        );
        check(
            Format::Ron,
            &VALID.replace(
                "(id: 1, position: (1.0, 1.0)",
                "(id: 1e3, position: (1.0, 1.0)",
            ),
            "bad.ron:4:19: vehicles[0].id: must be a whole number from 0 to 4294967295, not 1e3",
        );
        // The last value in brackets: ron wants the bracket where a comma goes elsewhere.
        for (variant, written) in [("RemoveTarget", "8.5"), ("VehicleLost", "1e3")] {
            let event = format!("{variant}({written})");
            check(
                Format::Ron,
                &VALID.replace(
                    "\n)",
                    &format!("\n  events: [(time: 1.0, event: {event})],\n)"),
                ),
                &format!(
                    "bad.ron:6:{}: events[0].event.{variant}: must be a whole number from 0 to \
                     4294967295, not {written}",
                    32 + variant.len()
                ),
            );
        }
        // A pop-up event's struct written without its own brackets.
        check(
            Format::Ron,
            &VALID.replace(
                "\n)",
                "\n  events: [(time: 1.0, event: PopUpTarget(id: 2, position: (5.0, 5.0), value: 1.0))],\n)",
            ),
            "bad.ron:6:43: events[0].event: `PopUpTarget(...)` holds a whole Target, in its own \
             brackets: write `PopUpTarget((id: ...))`",
        );
        // A syntax error before the key is read ends the path at what holds it.
        check(
            Format::Ron,
            &VALID.replace("position: (1.0, 1.0),", "position: (1.0, 1.0)"),
            "bad.ron:4:43: vehicles[0]: Expected comma",
        );
    }

    /// ron's "Integer is out of bounds" said neither the bounds nor the number, and pointed
    /// past a minus sign.
    #[test]
    fn an_integer_out_of_bounds_gives_the_bounds_of_its_type() {
        check(
            Format::Ron,
            &VALID.replace("(id: 1, position: (1.0", "(id: 4294967296, position: (1.0"),
            "bad.ron:4:19: vehicles[0].id: must be a whole number from 0 to 4294967295, not 4294967296",
        );
        check(
            Format::Ron,
            &VALID.replace(
                "(id: 1, position: (1.0",
                "(id: 0x1_0000_0000, position: (1.0",
            ),
            "bad.ron:4:19: vehicles[0].id: must be a whole number from 0 to 4294967295, not 0x1_0000_0000",
        );
        check(
            Format::Ron,
            &VALID.replace(
                "\n)",
                "\n  events: [(time: 1.0, event: RemoveTarget(-1))],\n)",
            ),
            "bad.ron:6:44: events[0].event.RemoveTarget: must be a whole number from 0 to 4294967295, not -1",
        );
        check(
            Format::Ron,
            &VALID.replace(
                "value: 1.0)]",
                "value: 1.0, after: [(target: -2, gap: 0.0)])]",
            ),
            "bad.ron:5:72: targets[0].after[0].target: must be a whole number from 0 to 4294967295, not -2",
        );
        // The number is quoted as written, a fraction included; one with a type suffix was
        // read as that type, whose bounds ron's message does not give either.
        check(
            Format::Ron,
            &VALID.replace("(id: 1, position: (1.0", "(id: -1.5, position: (1.0"),
            "bad.ron:4:19: vehicles[0].id: must be a whole number from 0 to 4294967295, not -1.5",
        );
        check(
            Format::Ron,
            &VALID.replace(
                "(id: 1, position: (1.0",
                "(id: 4294967296.5, position: (1.0",
            ),
            "bad.ron:4:19: vehicles[0].id: must be a whole number from 0 to 4294967295, not \
             4294967296.5",
        );
        check(
            Format::Ron,
            &VALID.replace("(id: 1, position: (1.0", "(id: 300u8, position: (1.0"),
            "bad.ron:4:19: vehicles[0].id: `300u8` does not fit its suffix's type, u8, which \
             holds 0 to 255: write the number without the suffix",
        );
        // The bounds are the type's, signed or not, for any value read.
        #[derive(Debug, serde::Deserialize)]
        struct Small {
            #[expect(dead_code, reason = "only its bounds are tested")]
            small: i8,
        }
        let error = deserialize::<Small>("(small: -129)", Format::Ron).unwrap_err();
        assert_eq!(
            error.to_string(),
            "1:9: small: must be a whole number from -128 to 127, not -129"
        );
    }

    /// ron starts the span of some type errors at the blank before the value, one column
    /// early, or at the end of the line before.
    #[test]
    fn a_wrong_value_is_located_where_it_begins() {
        check(
            Format::Ron,
            &VALID.replace("speed: 1.0)]", "speed:\n    \"fast\")]"),
            "bad.ron:5:5: vehicles[0].speed: Expected float",
        );
        check(
            Format::Ron,
            &VALID.replace(
                "(id: 1, position: (1.0",
                "(id: /* one */ \"x\", position: (1.0",
            ),
            "bad.ron:4:29: vehicles[0].id: Expected integer",
        );
    }

    /// A list whose `]` was missing was reported at an entry it does not have: `vehicles[3]:
    /// Expected struct `Vehicle` but found `targets``, for a list of three.
    #[test]
    fn a_missing_closing_bracket_names_the_open_list() {
        let three = |last: &str| {
            VALID.replace(
                "  vehicles: [(id: 1, position: (1.0, 1.0), speed: 1.0)],\n",
                &format!(
                    "  vehicles: [\n    (id: 1, position: (1.0, 1.0), speed: 1.0),\n    \
                     (id: 2, position: (2.0, 1.0), speed: 1.0),\n    \
                     (id: 3, position: (3.0, 1.0), speed: 1.0){last}\n\n"
                ),
            )
        };
        let unclosed = "bad.ron:9:3: vehicles: the list opened at 4:13 is not closed before here: \
                        a `]` may be missing";
        check(Format::Ron, &three(","), unclosed);
        check(Format::Ron, &three(""), unclosed);
        check(Format::Ron, &three("],"), "");
        check(
            Format::Ron,
            &VALID.replace("value: 1.0)],", "value: 1.0),"),
            "bad.ron:6:1: targets: the list opened at 5:12 is not closed before this `)`: a `]` \
             may be missing, or the `)` is one too many",
        );
        check(
            Format::Ron,
            &VALID.replace("speed: 1.0)],", "speed: 1.0],"),
            "bad.ron:4:54: vehicles[0]: the `(` opened at 4:14 is not closed before this `]`: a \
             `)` may be missing, or the `]` is one too many",
        );
        // An entry's `)` missing before the next entry, with or without its comma.
        let entry_unclosed = "bad.ron:7:5: vehicles[1]: the `(` opened at 6:5 is not closed \
                              before this `(`, which begins the list's next entry: a `)` may be \
                              missing";
        for (from, to) in [
            ("speed: 1.0),\n    (id: 3", "speed: 1.0,\n    (id: 3"),
            ("speed: 1.0),\n    (id: 3", "speed: 1.0\n    (id: 3"),
        ] {
            let text = three("],").replacen(from, to, 1);
            check(Format::Ron, &text, entry_unclosed);
        }
        // An entry's `)` missing before the list's `]`, with the comma after its last field.
        check(
            Format::Ron,
            &VALID.replace("speed: 1.0)],", "speed: 1.0,],"),
            "bad.ron:4:55: vehicles[0]: the `(` opened at 4:14 is not closed before this `]`: a \
             `)` may be missing, or the `]` is one too many",
        );
        // One `)` too many.
        check(
            Format::Ron,
            &VALID.replace("speed: 1.0)],", "speed: 1.0))],"),
            "bad.ron:4:55: vehicles: the list opened at 4:13 is not closed before this `)`: a `]` \
             may be missing, or the `)` is one too many",
        );
        // A comma missing between two fields is still that.
        check(
            Format::Ron,
            &VALID.replace("(1.0, 1.0), speed", "(1.0, 1.0) speed"),
            "bad.ron:4:43: vehicles[0]: Expected comma",
        );
        // A value missing, an entry's brackets left out, a string list holding a field: the
        // brackets are fine, and ron's message stays.
        check(
            Format::Ron,
            &VALID.replace("value: 1.0)", "value: )"),
            "bad.ron:5:50: targets[0].value: Expected float",
        );
        check(
            Format::Ron,
            &VALID.replace(
                "[(id: 1, position: (1.0, 1.0), speed: 1.0)]",
                "[id: 1, position: (1.0, 1.0), speed: 1.0]",
            ),
            "bad.ron:4:14: vehicles[0]: Expected struct `Vehicle` but found `id`",
        );
        check(
            Format::Ron,
            &VALID.replace("value: 1.0)", "value: 1.0, kinds: [kind: \"uav\"])"),
            "bad.ron:5:63: targets[0].kinds[0]: Expected string",
        );
    }

    #[test]
    fn a_file_that_ends_with_a_bracket_open_names_it() {
        // The last `)` missing; a list left open at the end; a `Some(` at the very end.
        check(
            Format::Ron,
            VALID.trim_end_matches(')'),
            "bad.ron:6:1: the `(` opened at 1:1 is not closed by the end of the file: a `)` may \
             be missing",
        );
        check(
            Format::Ron,
            &VALID[..VALID.find("  targets").unwrap()].replace("speed: 1.0)],", "speed: 1.0),"),
            "bad.ron:5:1: vehicles: the list opened at 4:13 is not closed by the end of the file: \
             a `]` may be missing",
        );
        check(
            Format::Ron,
            &VALID[..VALID.find(")],\n)").unwrap()]
                .replace("value: 1.0", "value: 1.0, window: Some("),
            "bad.ron:5:67: targets[0].window: the `(` opened at 5:67 is not closed by the end of \
             the file: a `)` may be missing",
        );
        // A wrong last value is that, not the bracket.
        check(
            Format::Ron,
            "(name: \"x\", world: 3",
            "bad.ron:1:20: world: Expected opening `(` for struct `World`",
        );
        // A comment the end leaves open is that (the target's `(` was blamed), nested too.
        check(
            Format::Ron,
            &VALID.replace("value: 1.0", "value: 1.0 /* more /* and */ to come"),
            "bad.ron:5:54: targets[0]: this `/*` comment is not closed by the end of the file: \
             a `*/` may be missing",
        );
    }

    #[test]
    fn json_parse_errors_have_a_position() {
        check(
            Format::Json,
            "{\n  \"name\": \"x\",\n  \"world\": {\"min\": [0.0, 0.0], \"max\": [1.0, 1.0]},\n  \"vehicles\": [], \"targets\": [], \"oops\": 1\n}",
            "bad.json:4:39: unknown field `oops`, expected one of `name`, `world`, `vehicles`, `targets`, `obstacles`, `sam_sites`, `uncertainty_regions`, `events`",
        );
        check(
            Format::Json,
            "{\"name\": ",
            "bad.json:1:9: name: EOF while parsing a value",
        );
    }

    #[test]
    fn validation_problems_are_located() {
        let text = VALID
            .replace("speed: 1.0", "speed: 0.0")
            .replace("max: (10.0, 10.0)", "max: (10.0, 0.0)");
        check(
            Format::Ron,
            &text,
            "bad.ron:3:10: world: min (0.0, 0.0) must be below and to the left of max (10.0, 0.0)\n\
             bad.ron:4:14: vehicle 1: speed must be finite and >= 0.001, not 0.0",
        );
    }

    #[test]
    fn a_leading_byte_order_mark_is_skipped() {
        check(Format::Ron, &format!("\u{feff}{VALID}"), "");
        let json = "\u{feff}{\"name\": \"ok\", \"world\": {\"min\": [0, 0], \"max\": [10, 10]}, \"vehicles\": [], \"targets\": []}";
        check(Format::Json, json, "");
        // Positions are counted after the mark, as an editor shows them.
        check(
            Format::Ron,
            "\u{feff}(name: \"x\", world: (min: (0, 0), max: (0, 0)), vehicles: [], targets: [])",
            "bad.ron:1:20: world: min (0.0, 0.0) must be below and to the left of max (0.0, 0.0)",
        );
        check(
            Format::Ron,
            "(name: 1)",
            "bad.ron:1:8: name: Expected string",
        );
        check(
            Format::Ron,
            "\u{feff}(name: 1)",
            "bad.ron:1:8: name: Expected string",
        );
        check(
            Format::Ron,
            &format!("\u{feff}{}", VALID.replace("speed", "sped")),
            "bad.ron:4:44: vehicles[0]: Unexpected field named `sped` in `Vehicle`, expected one of `id`, `position`, `speed`, `kind`, or `available_at` instead",
        );
        check(
            Format::Ron,
            &format!("\u{feff}{}", VALID.replace("speed: 1.0", "speed: 0.0")),
            "bad.ron:4:14: vehicle 1: speed must be finite and >= 0.001, not 0.0",
        );
    }

    #[test]
    fn an_optional_field_may_be_written_without_some() {
        let with_window = |window: &str| {
            VALID.replace(
                "value: 1.0)",
                &format!("value: 1.0,\n    window: {window})"),
            )
        };
        for window in ["(open: 100, close: 200)", "Some((open: 100, close: 200))"] {
            let scenario = Scenario::from_ron_str(&with_window(window), "w.ron").unwrap();
            assert_eq!(
                scenario.targets[0].window,
                Some(crate::TimeWindow {
                    open: 100.0,
                    close: 200.0
                }),
                "{window}"
            );
        }
        let scenario = Scenario::from_ron_str(&with_window("None"), "w.ron").unwrap();
        assert_eq!(scenario.targets[0].window, None);
        // Errors inside the bare value keep their position.
        check(
            Format::Ron,
            &with_window("(open: 100, clse: 200)"),
            "bad.ron:6:25: targets[0].window: Unexpected field named `clse` in `TimeWindow`, expected either `open` or `close` instead",
        );
        check(
            Format::Ron,
            &with_window("(open: 300, close: 200)"),
            "bad.ron:5:13: target 1: window closes at 200.0 before it opens at 300.0",
        );
    }

    /// An optional value's `Some` written oddly got ron's message about the value's type:
    /// ``Expected struct `TimeWindow` but found `some` ``.
    #[test]
    fn an_oddly_written_some_says_how_to_write_it() {
        let with_window = |window: &str| {
            VALID.replace(
                "value: 1.0)",
                &format!("value: 1.0,\n    window: {window})"),
            )
        };
        check(
            Format::Ron,
            &with_window("some((open: 100, close: 200))"),
            "bad.ron:6:13: targets[0].window: `some` is not `Some`: write `Some(...)`, with a capital S, or the value alone",
        );
        check(
            Format::Ron,
            &with_window("NONE"),
            "bad.ron:6:13: targets[0].window: `NONE` is not `None`: write `None`, with a capital N",
        );
        check(
            Format::Ron,
            &with_window("Some(open: 100, close: 200)"),
            "bad.ron:6:18: targets[0].window: `Some(...)` holds the whole value, in its own brackets: \
             write `Some((open: ...))`, or the value alone, `(open: ...)`",
        );
        check(
            Format::Ron,
            &with_window("Some 3"),
            "bad.ron:6:18: targets[0].window: `Some` takes its value in brackets: write `Some(...)`, or the value alone",
        );
        // Where no option goes, ron's message stays.
        check(
            Format::Ron,
            &VALID.replace("world: (min", "world: some(min"),
            "bad.ron:3:10: world: Expected struct `World` but found `some`",
        );
    }

    #[test]
    fn a_json_risk_without_its_field_name_says_how_to_write_it() {
        check(
            Format::Json,
            r#"{"name": "x", "world": {"min": [0, 0], "max": [10, 10]}, "vehicles": [], "targets": [],
 "sam_sites": [{"id": 5, "position": [5, 5], "radius": 1, "risk": {"Risk": 0.4}}]}"#,
            r#"bad.json:2:78: sam_sites[0].risk.Risk: Risk takes a named field: write `{"Risk": {"sigma": 0.4}}`, not `{"Risk": 0.4}`"#,
        );
    }

    #[test]
    fn a_risk_without_its_field_name_says_how_to_write_it() {
        let with_risk = |risk: &str| {
            VALID.replace(
                "  targets",
                &format!(
                    "  sam_sites: [(id: 5, position: (5.0, 5.0), radius: 1.0, risk: {risk})],\n  targets"
                ),
            )
        };
        check(Format::Ron, &with_risk("Risk(sigma: 0.4)"), "");
        check(
            Format::Ron,
            &with_risk("Risk(0.4)"),
            "bad.ron:5:69: sam_sites[0].risk: Risk takes a named field: write `Risk(sigma: 0.4)`, not `Risk(0.4)`",
        );
        check(
            Format::Ron,
            &with_risk("Risk( -1 )"),
            "bad.ron:5:70: sam_sites[0].risk: Risk takes a named field: write `Risk(sigma: -1)`, not `Risk(-1)`",
        );
        // Other misspellings keep ron's message.
        check(
            Format::Ron,
            &with_risk("Risk(sgma: 0.4)"),
            "bad.ron:5:69: sam_sites[0].risk.Risk: Unexpected field named `sgma` in `Risk`, expected `sigma` instead",
        );
    }

    #[test]
    fn problems_come_in_the_order_of_the_file() {
        // Target 2's bad `after` is found after the SAM site's problem but written before it.
        let text = VALID
            .replace(
                "value: 1.0)]",
                "value: 1.0),\n    (id: 2, position: (8.0, 8.0), value: 1.0, after: [(target: 7, gap: 0.0)])]",
            )
            .replace(
                "  targets",
                "  sam_sites: [(id: 5, position: (5.0, 5.0), radius: 0.0)],\n  targets",
            );
        check(
            Format::Ron,
            &text,
            "bad.ron:5:15: SAM site 5: radius must be finite and > 0, not 0.0\n\
             bad.ron:7:5: target 2: comes after target 7, which the scenario never has",
        );
    }

    #[test]
    fn formats_come_from_extensions() {
        assert_eq!(Format::from_path(Path::new("a/b.RON")), Some(Format::Ron));
        assert_eq!(Format::from_path(Path::new("b.json")), Some(Format::Json));
        assert_eq!(Format::from_path(Path::new("b.yaml")), None);
        assert_eq!(Format::from_path(Path::new("ron")), None);
        let error = Scenario::load(Path::new("scenarios/x.yaml")).unwrap_err();
        assert_eq!(
            error.to_string(),
            "scenarios/x.yaml: unknown scenario format: expected a .ron or .json file"
        );
        let error = Scenario::load(Path::new("does/not/exist.ron")).unwrap_err();
        assert_eq!(
            error.to_string(),
            "does/not/exist.ron: cannot read the file"
        );
        assert!(
            matches!(error, ScenarioError::Read { source, .. } if source.kind() == io::ErrorKind::NotFound)
        );
    }

    #[test]
    fn save_then_load_in_both_formats() {
        let scenario = Scenario::from_ron_str(VALID, "valid.ron").unwrap();
        let directory =
            std::env::temp_dir().join(format!("uavplan-mission-save-{}", std::process::id()));
        std::fs::create_dir_all(&directory).unwrap();
        for name in ["s.ron", "s.json"] {
            let path = directory.join(name);
            scenario.save(&path).unwrap();
            // Saving again replaces the file.
            scenario.save(&path).unwrap();
            assert_eq!(Scenario::load(&path).unwrap(), scenario);
        }
        let mut names: Vec<_> = std::fs::read_dir(&directory)
            .unwrap()
            .map(|entry| entry.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        assert_eq!(
            names,
            ["s.json", "s.ron"],
            "no temporary file is left behind"
        );
        let error = scenario.save(&directory.join("missing/s.ron")).unwrap_err();
        assert!(matches!(error, ScenarioError::Write { .. }));
        assert!(matches!(
            scenario.save(&directory.join("s.txt")),
            Err(ScenarioError::UnknownFormat { .. })
        ));
        std::fs::remove_dir_all(&directory).unwrap();
    }
}
