//! The scenario GUI of thesis sec. 5.1.3 as a local web application: a page where a user
//! opens or designs a scenario, flies it through the mission loop, kills vehicles and adds
//! targets or obstacles while it runs, and watches every vehicle's plan change.
//!
//! The page holds the scenario being designed (with the events the user injected) and asks
//! the server to check it, save it, or fly it. A run is the mission loop's run of that
//! scenario, so the page's run is the one `uavplan run` flies on the exported scenario. The
//! server keeps its recent flights, state by state: a run asked for again with one more event
//! (a vehicle killed at t = 300 s) resumes from the moment before that event. The page asks
//! for a run as server-sent events: the run up to `until` as soon as it is flown, so that the
//! page shows the replan an event triggers without waiting for the rest of the mission, then
//! the run so far as it flies, then the whole run. Planning runs on tokio's blocking
//! pool, off the async threads; several pages may be open at once (a kept state is only
//! ever cloned), and a save replaces its file atomically.
//!
//! Files: the server reads and writes scenarios only inside the folder it was given. A name
//! is a plain file name ending in `.ron` (letters, digits, `-`, `_`, `.`, at most 128 of
//! them, not starting with `.` and without `..`, so no hidden file and no way out of the
//! folder); anything else, and a symbolic link, are refused.
//!
//! | route | what |
//! | --- | --- |
//! | `GET /` , `/app.js`, `/style.css` | the page (built into the binary) |
//! | `GET /api/scenarios` | `{"scenarios": [file, ...], "unopenable": [{"file": file, "kind": "search" or "invalid", "error": message}, ...]}`: every plain `.ron` name, and those of them that do not open as a mission scenario, with why |
//! | `GET /api/scenarios/{file}` | `{"file": file, "scenario": SCENARIO}` |
//! | `PUT /api/scenarios/{file}` | body `SCENARIO`: validated, then saved as RON, over an earlier file of that name unless it is a search scenario (409); `{"file": file}` |
//! | `POST /api/check` | body `SCENARIO`: `{"ok": bool, "problems": [message, ...]}` |
//! | `POST /api/run` | body `{"scenario": SCENARIO, "alpha": A or null, "assigner": "rhta" or "greedy" or "exact", "horizon": M, "until": T or null, "stream": bool}` (`assigner` optional, `"rhta"` by default): `{"report": REPORT}`, whose `end` is `"in_flight"` when `until` (seconds >= 0) stopped it; with `"stream": true`, server-sent `report` events instead, the run so far as it flies (the first at `until`), the whole run last |
//!
//! `SCENARIO` is the JSON form of [`uavplan_mission::Scenario`] (`docs/scenario-format.md`),
//! `REPORT` of [`uavplan_mission::MissionReport`]. Every error is JSON, `{"error": message}`,
//! with status 400 (bad request), 403 (a link), 404 (no such file or route), 405 (a route
//! without that method), 409 (a save over a search scenario) or 413 (a body over
//! [`BODY_LIMIT`]). A request body that is not
//! what the route takes is named with the line and column of the fault:
//! `request body:LINE:COLUMN: message` (for `/api/run`, in the body as sent, the scenario
//! within it too). `"problems"`, the list of `POST /api/check`'s messages, is there when,
//! and only when, a scenario parsed but failed validation (400 from open, save and run).
//!
//! ```no_run
//! # async fn serve() -> Result<(), Box<dyn std::error::Error>> {
//! let app = uavplan_gui::router(std::path::Path::new("scenarios"))?;
//! let listener = tokio::net::TcpListener::bind("127.0.0.1:8080").await?;
//! axum::serve(listener, app).await?;
//! # Ok(())
//! # }
//! ```

mod flights;

use std::convert::Infallible;
use std::fmt;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{DefaultBodyLimit, FromRef, Path as UrlPath, State};
use axum::http::{Method, StatusCode, Uri, header};
use axum::response::sse::{Event, Sse};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde::{Deserialize, Serialize};
use uavplan_geom::ShortNumber;
use uavplan_mission::{
    Assigner, Format, MissionOptions, MissionReport, Scenario, ScenarioError, SearchScenario,
    TextPosition, utf8_text,
};
use uavplan_rhta::RhtaOptions;

use crate::flights::Flights;

/// The largest request body the server reads, in bytes (1 MiB: the largest shipped
/// scenario is about 10 KiB).
pub const BODY_LIMIT: usize = 1 << 20;

const INDEX_HTML: &str = include_str!("../assets/index.html");
const APP_JS: &str = include_str!("../assets/app.js");
const STYLE_CSS: &str = include_str!("../assets/style.css");

/// Why the server cannot start.
#[derive(Debug, thiserror::Error)]
pub enum GuiError {
    /// The scenario folder does not exist (or cannot be looked at).
    #[error("{}: no such folder of scenarios", .0.display())]
    NoFolder(PathBuf),
    /// The path of the scenario folder is not a folder.
    #[error("{}: not a folder of scenarios but a file", .0.display())]
    NotAFolder(PathBuf),
}

/// The page and its API over the scenarios in `dir`.
///
/// Errors: `dir` does not exist or is not a folder.
pub fn router(dir: &Path) -> Result<Router, GuiError> {
    let canonical = dir
        .canonicalize()
        .map_err(|_| GuiError::NoFolder(dir.to_owned()))?;
    if !canonical.is_dir() {
        return Err(GuiError::NotAFolder(dir.to_owned()));
    }
    let dir = canonical;
    let state = AppState {
        folder: Arc::new(Folder { dir }),
        flights: Arc::new(Flights::default()),
    };
    Ok(Router::new()
        .route(
            "/",
            get(|| async { page(INDEX_HTML, "text/html; charset=utf-8") }),
        )
        .route("/app.js", get(|| async { page(APP_JS, "text/javascript") }))
        .route("/style.css", get(|| async { page(STYLE_CSS, "text/css") }))
        .route("/api/scenarios", get(list))
        .route("/api/scenarios/{file}", get(open).put(save))
        .route("/api/check", post(check))
        .route("/api/run", post(run))
        .fallback(no_route)
        .method_not_allowed_fallback(no_method)
        .layer(DefaultBodyLimit::max(BODY_LIMIT))
        .with_state(state))
}

fn page(body: &'static str, content_type: &'static str) -> Response {
    ([(header::CONTENT_TYPE, content_type)], body).into_response()
}

/// A path no route serves (`/api/nothing`, `/api/scenarios/../s1.ron`): 404, as JSON.
async fn no_route(method: Method, uri: Uri) -> ApiError {
    ApiError::new(
        StatusCode::NOT_FOUND,
        format!(
            "no route {method} {}: the API is /api/scenarios, /api/scenarios/{{file}}, \
             /api/check and /api/run",
            uri.path()
        ),
    )
}

/// A route asked with a method it does not take (`DELETE /api/check`): 405, as JSON.
async fn no_method(method: Method, uri: Uri) -> ApiError {
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        format!("{} does not take {method}", uri.path()),
    )
}

/// What the handlers share: the folder, and the flights kept.
#[derive(Clone)]
struct AppState {
    folder: Arc<Folder>,
    flights: Arc<Flights>,
}

impl FromRef<AppState> for Arc<Folder> {
    fn from_ref(state: &AppState) -> Self {
        Arc::clone(&state.folder)
    }
}

impl FromRef<AppState> for Arc<Flights> {
    fn from_ref(state: &AppState) -> Self {
        Arc::clone(&state.flights)
    }
}

/// The folder the server may read and write.
struct Folder {
    dir: PathBuf,
}

impl Folder {
    /// The path of scenario `file` in the folder, if `file` is a plain scenario name that
    /// is not a link.
    fn resolve(&self, file: &str) -> Result<PathBuf, ApiError> {
        // The rule of the module docs.
        let plain = file.len() > ".ron".len()
            && file.len() <= 128
            && file.ends_with(".ron")
            && !file.starts_with('.')
            && !file.contains("..")
            && file
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
        if !plain {
            return Err(ApiError::new(
                StatusCode::BAD_REQUEST,
                format!(
                    "`{file}` is not a scenario name: a file name in the scenario folder, of \
                     letters, digits, '-', '_' and '.', not starting with '.', ending in .ron"
                ),
            ));
        }
        let path = self.dir.join(file);
        if std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink()) {
            return Err(ApiError::new(
                StatusCode::FORBIDDEN,
                format!("{file} is a link; the server follows no links out of its folder"),
            ));
        }
        Ok(path)
    }
}

/// An error response: `{"error": message, "problems": [...]}`.
#[derive(Debug)]
struct ApiError {
    status: StatusCode,
    error: String,
    problems: Option<Vec<String>>,
}

impl ApiError {
    fn new(status: StatusCode, error: impl Into<String>) -> ApiError {
        ApiError {
            status,
            error: error.into(),
            problems: None,
        }
    }

    /// A scenario that does not parse or does not validate.
    fn scenario(error: ScenarioError) -> ApiError {
        let problems = match &error {
            ScenarioError::Invalid { problems, .. } => {
                Some(problems.iter().map(|p| p.to_string()).collect())
            }
            _ => None,
        };
        ApiError {
            status: StatusCode::BAD_REQUEST,
            error: error.to_string(),
            problems,
        }
    }
}

#[derive(Serialize)]
struct ErrorBody<'a> {
    error: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    problems: Option<&'a [String]>,
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = ErrorBody {
            error: &self.error,
            problems: self.problems.as_deref(),
        };
        (self.status, Json(body)).into_response()
    }
}

/// The origin that errors in a request body are named by.
const BODY: &str = "request body";

/// A 400 about the request body, at `position`: `request body:LINE:COLUMN: message`.
fn body_error(position: TextPosition, message: impl fmt::Display) -> ApiError {
    ApiError::new(
        StatusCode::BAD_REQUEST,
        format!("{BODY}:{position}: {message}"),
    )
}

/// The request body as text, with the body-size and encoding errors as JSON errors.
fn body_text(body: Result<Bytes, BytesRejection>) -> Result<String, ApiError> {
    let bytes = body.map_err(|rejection| {
        let status = rejection.status();
        let error = if status == StatusCode::PAYLOAD_TOO_LARGE {
            format!("the request body is over the limit of {BODY_LIMIT} bytes")
        } else {
            rejection.body_text()
        };
        ApiError::new(status, error)
    })?;
    utf8_text(bytes.to_vec()).map_err(|error| {
        let position = TextPosition {
            line: error.line,
            column: error.column,
        };
        body_error(position, error.message)
    })
}

/// `position` in a text that begins at `start` of another: where it is in the other.
fn shifted(position: TextPosition, start: TextPosition) -> TextPosition {
    if position.line == 1 {
        TextPosition {
            line: start.line,
            column: start.column + position.column - 1,
        }
    } else {
        TextPosition {
            line: start.line + position.line - 1,
            column: position.column,
        }
    }
}

/// The scenario of a `POST /api/run` body `text`, validated, with its errors located in
/// `text` itself: the scenario's own text is cut out of the body and parsed, the positions
/// of its errors moved to where that text begins, and a parse error's field put under
/// `scenario`.
fn parse_scenario_within(text: &str) -> Result<Scenario, ApiError> {
    // The body has parsed, so its `scenario` field is written, and is one JSON value.
    let start = TextPosition::of_field(text, "scenario")
        .ok_or_else(|| ApiError::new(StatusCode::BAD_REQUEST, format!("{BODY}: no scenario")))?;
    let offset = start.offset_in(text);
    let mut values =
        serde_json::Deserializer::from_str(&text[offset..]).into_iter::<serde::de::IgnoredAny>();
    let _ = values.next();
    let scenario_text = &text[offset..offset + values.byte_offset()];
    Scenario::from_json_str(scenario_text, BODY).map_err(|error| {
        let error = match error {
            ScenarioError::Parse {
                file,
                format,
                line,
                column,
                field,
                message,
            } => {
                let at = shifted(TextPosition { line, column }, start);
                // The field's path from the body, which holds the scenario under `scenario`.
                let field = Some(match field {
                    Some(field) => format!("scenario.{field}"),
                    None => "scenario".to_owned(),
                });
                ScenarioError::Parse {
                    file,
                    format,
                    line: at.line,
                    column: at.column,
                    field,
                    message,
                }
            }
            ScenarioError::Invalid { file, problems } => ScenarioError::Invalid {
                file,
                problems: problems
                    .into_iter()
                    .map(|problem| uavplan_mission::ScenarioProblem {
                        location: problem.location.map(|at| shifted(at, start)),
                        ..problem
                    })
                    .collect(),
            },
            other => other,
        };
        ApiError::scenario(error)
    })
}

/// A scenario from JSON text, validated; errors name `origin`, the line and the column.
fn parse_scenario(text: &str, origin: &str) -> Result<Scenario, ApiError> {
    Scenario::from_json_str(text, origin).map_err(ApiError::scenario)
}

#[derive(Serialize)]
struct ListBody {
    scenarios: Vec<String>,
    unopenable: Vec<Unopenable>,
}

/// A file of the list that does not open as a mission scenario, and why.
#[derive(Serialize)]
struct Unopenable {
    file: String,
    /// `"search"`: a search scenario (thesis ch. 4); `"invalid"`: neither kind.
    kind: &'static str,
    /// What opening it answers.
    error: String,
}

async fn list(State(folder): State<Arc<Folder>>) -> Result<Json<ListBody>, ApiError> {
    tokio::task::spawn_blocking(move || folder.list())
        .await
        .map_err(|e| {
            ApiError::new(
                StatusCode::INTERNAL_SERVER_ERROR,
                format!("the listing stopped: {e}"),
            )
        })?
        .map(Json)
}

impl Folder {
    /// Every plain scenario name of the folder, each file read, so that those that do not
    /// open are marked.
    fn list(&self) -> Result<ListBody, ApiError> {
        let entries = std::fs::read_dir(&self.dir).map_err(|e| {
            ApiError::new(
                StatusCode::INTERNAL_SERVER_ERROR,
                format!("cannot read the scenario folder: {e}"),
            )
        })?;
        let mut scenarios: Vec<String> = entries
            .filter_map(Result::ok)
            .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
            .filter_map(|e| e.file_name().into_string().ok())
            .filter(|name| self.resolve(name).is_ok())
            .collect();
        scenarios.sort();
        let unopenable = scenarios
            .iter()
            .filter_map(|file| {
                let error = self.read(file).err()?;
                let kind = if error.search { "search" } else { "invalid" };
                Some(Unopenable {
                    file: file.clone(),
                    kind,
                    error: error.error.error,
                })
            })
            .collect();
        Ok(ListBody {
            scenarios,
            unopenable,
        })
    }

    /// Scenario `file` of the folder, read and validated; the error of a search scenario
    /// ends with a note saying so.
    fn read(&self, file: &str) -> Result<Scenario, Unread> {
        let unread = |error| Unread {
            error,
            search: false,
        };
        let path = self.resolve(file).map_err(unread)?;
        if !path.is_file() {
            return Err(unread(ApiError::new(
                StatusCode::NOT_FOUND,
                format!("no scenario {file} in the folder"),
            )));
        }
        let text = std::fs::read_to_string(&path).map_err(|e| {
            unread(ApiError::new(
                StatusCode::BAD_REQUEST,
                format!("{file}: {e}"),
            ))
        })?;
        Scenario::from_ron_str(&text, file).map_err(|error| {
            let mut error = ApiError::scenario(error);
            let search = SearchScenario::from_ron_str(&text, file).is_ok();
            if search {
                error.error.push_str(&format!(
                    "\nnote: {file} is a search scenario (thesis ch. 4), which the GUI does not \
                     fly: `uavplan search {}` runs it",
                    path.display()
                ));
            }
            Unread { error, search }
        })
    }
}

/// Why a file of the folder did not open: the error, and whether the file is a search
/// scenario.
struct Unread {
    error: ApiError,
    search: bool,
}

#[derive(Serialize)]
struct OpenBody {
    file: String,
    scenario: Scenario,
}

async fn open(
    State(folder): State<Arc<Folder>>,
    UrlPath(file): UrlPath<String>,
) -> Result<Json<OpenBody>, ApiError> {
    let scenario = folder.read(&file).map_err(|unread| unread.error)?;
    Ok(Json(OpenBody { file, scenario }))
}

#[derive(Serialize)]
struct SavedBody {
    file: String,
}

async fn save(
    State(folder): State<Arc<Folder>>,
    UrlPath(file): UrlPath<String>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Json<SavedBody>, ApiError> {
    let path = folder.resolve(&file)?;
    let scenario = parse_scenario(&body_text(body)?, BODY)?;
    // A search scenario is not one the GUI edits: saving over it would lose it.
    if path.is_file()
        && let Err(Unread { search: true, .. }) = folder.read(&file)
    {
        return Err(ApiError::new(
            StatusCode::CONFLICT,
            format!(
                "{file} is a search scenario (thesis ch. 4), which the GUI does not edit: save \
                 the mission scenario under another name"
            ),
        ));
    }
    if path.is_dir() {
        return Err(ApiError::new(
            StatusCode::CONFLICT,
            format!("{file} is a directory in the folder: save the scenario under another name"),
        ));
    }
    // The server's own path stays out of the message: the folder's name for it is `file`.
    scenario.save(&path).map_err(|error| {
        let reason = match error {
            ScenarioError::Write { source, .. } => format!("cannot write the file: {source}"),
            other => other.to_string(),
        };
        ApiError::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("{file}: {reason}"),
        )
    })?;
    tracing::info!(%file, "scenario saved");
    Ok(Json(SavedBody { file }))
}

#[derive(Serialize)]
struct CheckBody {
    ok: bool,
    problems: Vec<String>,
}

async fn check(body: Result<Bytes, BytesRejection>) -> Result<Json<CheckBody>, ApiError> {
    match parse_scenario(&body_text(body)?, BODY) {
        Ok(_) => Ok(Json(CheckBody {
            ok: true,
            problems: Vec::new(),
        })),
        Err(ApiError {
            problems: Some(problems),
            ..
        }) => Ok(Json(CheckBody {
            ok: false,
            problems,
        })),
        Err(other) => Err(other),
    }
}

/// The body of `POST /api/run`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RunRequest {
    /// Required here; read from the body's own text ([`parse_scenario_within`]), so that its
    /// errors are located in the body.
    #[serde(rename = "scenario")]
    _scenario: serde::de::IgnoredAny,
    #[serde(default)]
    alpha: Option<f64>,
    /// `"rhta"` (the default, also for `null`), `"greedy"` or `"exact"` (read apart so that a
    /// wrong one is named).
    #[serde(default)]
    assigner: Option<serde_json::Value>,
    #[serde(default = "default_horizon")]
    horizon: usize,
    /// Fly only through the moments at or before this time (a number of seconds; read
    /// apart so that a wrong one is named). With `stream`, the first report is sent there.
    #[serde(default)]
    until: Option<serde_json::Value>,
    /// Answer with server-sent events: the run so far as it flies, then the whole run.
    #[serde(default)]
    stream: bool,
}

/// How often a streamed run sends the run so far, after its first report.
const PROGRESS_EVERY: Duration = Duration::from_millis(250);

fn default_horizon() -> usize {
    RhtaOptions::default().horizon
}

#[derive(Serialize)]
struct RunBody {
    report: MissionReport,
}

async fn run(
    State(flights): State<Arc<Flights>>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let text = body_text(body)?;
    let request: RunRequest = uavplan_mission::deserialize(&text, Format::Json).map_err(|e| {
        body_error(
            TextPosition {
                line: e.line,
                column: e.column,
            },
            e.described(),
        )
    })?;
    // A 400 about one field of the body, at the field.
    let field_error = |field: &str, message: String| {
        let at =
            TextPosition::of_field(&text, field).unwrap_or(TextPosition { line: 1, column: 1 });
        body_error(at, message)
    };
    let until = match &request.until {
        None | Some(serde_json::Value::Null) => None,
        Some(value) => Some(
            value
                .as_f64()
                .filter(|t| t.is_finite() && *t >= 0.0)
                .ok_or_else(|| {
                    field_error(
                        "until",
                        format!("until must be a number of seconds >= 0, not {value}"),
                    )
                })?,
        ),
    };
    let assigner = match &request.assigner {
        None | Some(serde_json::Value::Null) => Assigner::default(),
        Some(value) => serde_json::from_value(value.clone()).map_err(|_| {
            field_error(
                "assigner",
                format!("assigner must be \"rhta\", \"greedy\" or \"exact\", not {value}"),
            )
        })?,
    };
    if let Some(alpha) = request.alpha
        && !(alpha.is_finite() && alpha >= 0.0)
    {
        return Err(field_error(
            "alpha",
            format!(
                "alpha must be a number >= 0 or null, not {}",
                ShortNumber(alpha)
            ),
        ));
    }
    let rhta = RhtaOptions {
        horizon: request.horizon,
        ..RhtaOptions::default()
    };
    rhta.validate()
        .map_err(|e| field_error("horizon", e.to_string()))?;
    let scenario = parse_scenario_within(&text)?;
    let options = MissionOptions {
        alpha: request.alpha,
        assigner,
        rhta,
        ..MissionOptions::default()
    };
    if request.stream {
        return Ok(stream_run(flights, scenario, options, until).into_response());
    }
    let report = tokio::task::spawn_blocking(move || flights.fly(&scenario, &options, until))
        .await
        .map_err(|e| {
            ApiError::new(
                StatusCode::INTERNAL_SERVER_ERROR,
                format!("the planner stopped: {e}"),
            )
        })?
        .map_err(|e| ApiError::new(StatusCode::BAD_REQUEST, e.to_string()))?;
    Ok(Json(RunBody { report }).into_response())
}

/// A run as server-sent events, flown on the blocking pool: `report` events with the body of
/// a plain run, the first when the flight passes `until` (or after the start replan), then
/// the run so far every [`PROGRESS_EVERY`], and the whole run last; or one `error` event
/// (`{"error": message}`). A page that goes away stops the flight (what was flown is kept).
fn stream_run(
    flights: Arc<Flights>,
    scenario: Scenario,
    options: MissionOptions,
    until: Option<f64>,
) -> Sse<impl futures_util::Stream<Item = Result<Event, Infallible>>> {
    let (sender, receiver) = tokio::sync::mpsc::channel::<Event>(2);
    tokio::task::spawn_blocking(move || {
        let send = |report: MissionReport| {
            let event = Event::default()
                .event("report")
                .json_data(RunBody { report })
                .expect("a report serializes");
            sender.blocking_send(event).is_ok()
        };
        let mut last_sent: Option<Instant> = None;
        let flown = flights.fly_watched(&scenario, &options, until, |state| {
            let Some(next) = state.next_moment() else {
                // The end: its report is sent below.
                return ControlFlow::Continue(());
            };
            let due = match last_sent {
                None => until.is_none_or(|until| next > until),
                Some(sent) => sent.elapsed() >= PROGRESS_EVERY,
            };
            if due {
                if !send(state.report()) {
                    return ControlFlow::Break(());
                }
                last_sent = Some(Instant::now());
            }
            ControlFlow::Continue(())
        });
        match flown {
            Ok(report) => {
                send(report);
            }
            Err(error) => {
                let event = Event::default()
                    .event("error")
                    .json_data(serde_json::json!({ "error": error.to_string() }))
                    .expect("an error serializes");
                let _gone = sender.blocking_send(event);
            }
        }
    });
    let events = futures_util::stream::unfold(receiver, |mut receiver| async move {
        let event = receiver.recv().await?;
        Some((Ok(event), receiver))
    });
    Sse::new(events)
}
