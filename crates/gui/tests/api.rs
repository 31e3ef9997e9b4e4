//! Every endpoint of the GUI server, with good and bad requests, driven in process through
//! the router (no socket).

use std::path::{Path, PathBuf};

use axum::Router;
use axum::body::Body;
use axum::http::{Method, Request, StatusCode, header};
use http_body_util::BodyExt;
use serde_json::{Value, json};
use tower::ServiceExt;
use uavplan_mission::Scenario;

/// A fresh folder holding copies of the shipped scenarios.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("uavplan-gui-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    for file in ["fig2-4.ron", "tiny.ron", "fig5-4.ron"] {
        std::fs::copy(shipped.join(file), dir.join(file)).unwrap();
    }
    dir
}

fn app(dir: &Path) -> Router {
    uavplan_gui::router(dir).unwrap()
}

/// Sends a request; returns the status, the content type and the body.
async fn send(
    app: &Router,
    method: Method,
    uri: &str,
    body: Option<String>,
) -> (StatusCode, String, String) {
    let request = Request::builder()
        .method(method)
        .uri(uri)
        .header(header::CONTENT_TYPE, "application/json")
        .body(body.map_or_else(Body::empty, Body::from))
        .unwrap();
    let response = app.clone().oneshot(request).await.unwrap();
    let status = response.status();
    let content_type = response
        .headers()
        .get(header::CONTENT_TYPE)
        .map(|v| v.to_str().unwrap().to_owned())
        .unwrap_or_default();
    let bytes = response.into_body().collect().await.unwrap().to_bytes();
    (
        status,
        content_type,
        String::from_utf8(bytes.to_vec()).unwrap(),
    )
}

async fn send_json(
    app: &Router,
    method: Method,
    uri: &str,
    body: Option<Value>,
) -> (StatusCode, Value) {
    let (status, content_type, text) = send(app, method, uri, body.map(|b| b.to_string())).await;
    assert_eq!(content_type, "application/json", "{uri}: {text}");
    (status, serde_json::from_str(&text).unwrap())
}

fn scenario_json(dir: &Path, file: &str) -> Value {
    serde_json::to_value(Scenario::load(&dir.join(file)).unwrap()).unwrap()
}

/// fig2-4 as the page sends it after killing vehicle 1 at t = 50 s.
fn with_vehicle_1_lost_at_50(mut scenario: Value) -> Value {
    let events = scenario["events"].as_array_mut().unwrap();
    let at = events
        .iter()
        .position(|e| e["time"].as_f64().unwrap() > 50.0)
        .unwrap();
    events.insert(at, json!({"time": 50.0, "event": {"VehicleLost": 1}}));
    scenario
}

/// The body of a plain run of `scenario` on a server of its own (nothing kept), over a
/// folder named `name`.
async fn fresh_run(scenario: Value, name: &str) -> Value {
    let (status, body) = send_json(
        &app(&folder(name)),
        Method::POST,
        "/api/run",
        Some(json!({"scenario": scenario})),
    )
    .await;
    assert_eq!(status, StatusCode::OK, "{body}");
    body
}

#[tokio::test]
async fn the_page_and_its_assets_are_served() {
    let dir = folder("page");
    let app = app(&dir);
    let (status, content_type, body) = send(&app, Method::GET, "/", None).await;
    assert_eq!(status, StatusCode::OK);
    assert!(content_type.starts_with("text/html"));
    assert!(body.contains("/app.js"), "{body}");
    let (status, content_type, _) = send(&app, Method::GET, "/app.js", None).await;
    assert_eq!(
        (status, content_type.as_str()),
        (StatusCode::OK, "text/javascript")
    );
    let (status, content_type, _) = send(&app, Method::GET, "/style.css", None).await;
    assert_eq!(
        (status, content_type.as_str()),
        (StatusCode::OK, "text/css")
    );
}

#[tokio::test]
async fn the_folder_is_listed_and_a_scenario_opens() {
    let dir = folder("list");
    std::fs::write(dir.join("notes.txt"), "not a scenario").unwrap();
    let app = app(&dir);
    let (status, body) = send_json(&app, Method::GET, "/api/scenarios", None).await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(
        body,
        json!({"scenarios": ["fig2-4.ron", "fig5-4.ron", "tiny.ron"], "unopenable": []})
    );
    let (status, body) = send_json(&app, Method::GET, "/api/scenarios/fig2-4.ron", None).await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(body["file"], "fig2-4.ron");
    assert_eq!(body["scenario"], scenario_json(&dir, "fig2-4.ron"));
}

/// The Open list showed search scenarios and invalid files like the others, and opening a
/// search scenario said only that its fields were unknown, without the command line's note.
#[tokio::test]
async fn search_scenarios_and_invalid_files_are_marked_and_their_errors_say_why() {
    let dir = folder("marked");
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    std::fs::copy(shipped.join("search/fig4-5.ron"), dir.join("s1.ron")).unwrap();
    std::fs::write(dir.join("broken.ron"), "(\n  name: \"broken\",\n)\n").unwrap();
    let app = app(&dir);
    let (status, body) = send_json(&app, Method::GET, "/api/scenarios", None).await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(
        body["scenarios"],
        json!([
            "broken.ron",
            "fig2-4.ron",
            "fig5-4.ron",
            "s1.ron",
            "tiny.ron"
        ])
    );
    let unopenable = body["unopenable"].as_array().unwrap();
    let marks: Vec<(&str, &str)> = unopenable
        .iter()
        .map(|u| (u["file"].as_str().unwrap(), u["kind"].as_str().unwrap()))
        .collect();
    assert_eq!(marks, [("broken.ron", "invalid"), ("s1.ron", "search")]);
    for u in unopenable {
        let file = u["file"].as_str().unwrap();
        let (status, opened) =
            send_json(&app, Method::GET, &format!("/api/scenarios/{file}"), None).await;
        assert_eq!(status, StatusCode::BAD_REQUEST);
        assert_eq!(
            opened["error"], u["error"],
            "the list says what opening says"
        );
    }
    let search_error = unopenable[1]["error"].as_str().unwrap();
    let canonical = dir.canonicalize().unwrap().join("s1.ron");
    assert!(
        search_error.starts_with("s1.ron:")
            && search_error.ends_with(&format!(
                "\nnote: s1.ron is a search scenario (thesis ch. 4), which the GUI does not \
                 fly: `uavplan search {}` runs it",
                canonical.display()
            )),
        "{search_error}"
    );
    assert!(
        unopenable[0]["error"]
            .as_str()
            .unwrap()
            .contains("missing field")
    );
    assert!(!unopenable[0]["error"].as_str().unwrap().contains("note:"));

    // Saving a mission scenario over the search scenario is refused, and the file stays;
    // over the invalid file it is a save like any other.
    let before = std::fs::read(dir.join("s1.ron")).unwrap();
    let mission = scenario_json(&dir, "tiny.ron");
    let (status, answer) = send_json(
        &app,
        Method::PUT,
        "/api/scenarios/s1.ron",
        Some(mission.clone()),
    )
    .await;
    assert_eq!(status, StatusCode::CONFLICT, "{answer}");
    assert_eq!(
        answer["error"],
        "s1.ron is a search scenario (thesis ch. 4), which the GUI does not edit: save the \
         mission scenario under another name"
    );
    assert_eq!(std::fs::read(dir.join("s1.ron")).unwrap(), before);
    // Over a directory of the folder: 409 too (it was a 500 with the server's path).
    std::fs::create_dir(dir.join("d.ron")).unwrap();
    let (status, answer) = send_json(
        &app,
        Method::PUT,
        "/api/scenarios/d.ron",
        Some(mission.clone()),
    )
    .await;
    assert_eq!(status, StatusCode::CONFLICT, "{answer}");
    assert_eq!(
        answer["error"],
        "d.ron is a directory in the folder: save the scenario under another name"
    );
    assert!(dir.join("d.ron").is_dir());
    let (status, answer) = send_json(
        &app,
        Method::PUT,
        "/api/scenarios/broken.ron",
        Some(mission),
    )
    .await;
    assert_eq!(status, StatusCode::OK, "{answer}");
}

/// Unknown routes answered 404 with an empty body, against "every error is JSON".
#[tokio::test]
async fn unknown_routes_and_methods_are_json_errors() {
    let dir = folder("routes");
    let app = app(&dir);
    for (method, uri, status, error) in [
        (
            Method::GET,
            "/api/nothing",
            StatusCode::NOT_FOUND,
            "no route GET /api/nothing: ",
        ),
        (
            Method::GET,
            "/api/scenarios/../s1.ron",
            StatusCode::NOT_FOUND,
            "no route GET /api/scenarios/../s1.ron: ",
        ),
        (
            Method::POST,
            "/nothing",
            StatusCode::NOT_FOUND,
            "no route POST /nothing: ",
        ),
        (
            Method::DELETE,
            "/api/scenarios/tiny.ron",
            StatusCode::METHOD_NOT_ALLOWED,
            "/api/scenarios/tiny.ron does not take DELETE",
        ),
        (
            Method::GET,
            "/api/run",
            StatusCode::METHOD_NOT_ALLOWED,
            "/api/run does not take GET",
        ),
    ] {
        let (got, body) = send_json(&app, method.clone(), uri, None).await;
        assert_eq!(got, status, "{method} {uri}: {body}");
        assert!(
            body["error"].as_str().unwrap().starts_with(error),
            "{method} {uri}: {body}"
        );
        assert_eq!(body.as_object().unwrap().len(), 1, "{body}");
    }
    assert!(dir.join("tiny.ron").exists());
}

/// Request-body errors came in two forms (`request body:1:12: missing field` and `request
/// body: invalid value ... at line 1 column 1918`), and a run's scenario was placed in a
/// copy of it the user never sent (`request body: scenario:1:9`). Now every one is
/// `request body:LINE:COLUMN: message`, in the body as sent.
#[tokio::test]
async fn request_body_errors_name_the_line_and_column_in_the_body_as_sent() {
    let dir = folder("body-errors");
    let app = app(&dir);
    let error_of = |body: &str| {
        let app = app.clone();
        let body = body.to_owned();
        async move {
            let (status, content_type, text) =
                send(&app, Method::POST, "/api/run", Some(body)).await;
            assert_eq!(
                (status, content_type.as_str()),
                (StatusCode::BAD_REQUEST, "application/json"),
                "{text}"
            );
            serde_json::from_str::<Value>(&text).unwrap()
        }
    };
    for (body, error) in [
        (
            "{\"scenario\": 1, \"x\": 2}",
            "request body:1:19: unknown field `x`, expected one of `scenario`, `alpha`, \
             `assigner`, `horizon`, `until`, `stream`",
        ),
        (
            "{\"horizon\": 2}",
            "request body:1:14: missing field `scenario`",
        ),
        (
            "{\"scenario\": {},\n \"horizon\": -2}",
            "request body:2:14: horizon: invalid value: integer `-2`, expected usize",
        ),
        (
            "{\"horizon\": 2,\n  \"scenario\": {\"name\": 1}}",
            "request body:2:24: scenario.name: invalid type: integer `1`, expected a string",
        ),
        (
            "{\"scenario\": {\"name\": \"x\"}}",
            "request body:1:26: scenario: missing field `world`",
        ),
        (
            "{\"scenario\": {},\n \"assigner\": \"Greedy\"}",
            "request body:2:14: assigner must be \"rhta\", \"greedy\" or \"exact\", not \"Greedy\"",
        ),
        (
            "{\"scenario\": {}, \"assigner\": 1}",
            "request body:1:30: assigner must be \"rhta\", \"greedy\" or \"exact\", not 1",
        ),
    ] {
        let answer = error_of(body).await;
        assert_eq!(answer, json!({"error": error}), "{body}");
    }
    // A scenario that parses but fails validation: located in the pretty body, with the
    // problems.
    let mut scenario = scenario_json(&dir, "tiny.ron");
    scenario["vehicles"][0]["speed"] = json!(-1.0);
    let body = serde_json::to_string_pretty(&json!({"horizon": 2, "scenario": scenario})).unwrap();
    let vehicle_line = body
        .lines()
        .position(|line| line.trim() == "\"vehicles\": [")
        .unwrap()
        + 2;
    let answer = error_of(&body).await;
    let error = answer["error"].as_str().unwrap();
    assert!(
        error.starts_with(&format!("request body:{vehicle_line}:7: vehicle 1: ")),
        "{error}\n{body}"
    );
    assert!(
        answer["problems"][0]
            .as_str()
            .unwrap()
            .starts_with("vehicle 1: ")
    );
    // Check and save read the body as a scenario, in the same form; a parse error has no
    // problems.
    for (method, uri) in [
        (Method::POST, "/api/check"),
        (Method::PUT, "/api/scenarios/x.ron"),
    ] {
        let (status, _, body) = send(&app, method, uri, Some("{\"name\": 1}".to_owned())).await;
        assert_eq!(status, StatusCode::BAD_REQUEST);
        let body: Value = serde_json::from_str(&body).unwrap();
        assert_eq!(
            body,
            json!({"error": "request body:1:10: name: invalid type: integer `1`, expected a string"})
        );
    }
    // Not UTF-8: where the text stops being text.
    let request = Request::builder()
        .method(Method::POST)
        .uri("/api/check")
        .header(header::CONTENT_TYPE, "application/json")
        .body(Body::from(b"{\"name\":\n \"ab\xff\"}".to_vec()))
        .unwrap();
    let response = app.clone().oneshot(request).await.unwrap();
    assert_eq!(response.status(), StatusCode::BAD_REQUEST);
    let bytes = response.into_body().collect().await.unwrap().to_bytes();
    let body: Value = serde_json::from_slice(&bytes).unwrap();
    assert_eq!(
        body,
        json!({"error": "request body:2:5: not UTF-8 text (byte 0xFF)"})
    );
}

#[tokio::test]
async fn the_state_the_page_draws_fig2_4_from() {
    let dir = folder("snapshot");
    let (_, body) = send_json(&app(&dir), Method::GET, "/api/scenarios/fig2-4.ron", None).await;
    insta::assert_json_snapshot!("fig2-4-page-state", body);
}

#[tokio::test]
async fn names_outside_the_folder_and_links_are_refused() {
    let dir = folder("paths");
    let outside = dir.with_extension("outside.ron");
    std::fs::copy(dir.join("tiny.ron"), &outside).unwrap();
    std::os::unix::fs::symlink(&outside, dir.join("link.ron")).unwrap();
    let app = app(&dir);
    for (uri, status, message) in [
        (
            "/api/scenarios/..%2Ftiny.ron",
            StatusCode::BAD_REQUEST,
            "is not a scenario name",
        ),
        (
            "/api/scenarios/%2Fetc%2Fpasswd",
            StatusCode::BAD_REQUEST,
            "is not a scenario name",
        ),
        (
            "/api/scenarios/..",
            StatusCode::BAD_REQUEST,
            "is not a scenario name",
        ),
        (
            "/api/scenarios/notes.txt",
            StatusCode::BAD_REQUEST,
            "is not a scenario name",
        ),
        (
            "/api/scenarios/.hidden.ron",
            StatusCode::BAD_REQUEST,
            "is not a scenario name",
        ),
        (
            "/api/scenarios/link.ron",
            StatusCode::FORBIDDEN,
            "is a link",
        ),
        (
            "/api/scenarios/missing.ron",
            StatusCode::NOT_FOUND,
            "no scenario missing.ron",
        ),
    ] {
        let (got, body) = send_json(&app, Method::GET, uri, None).await;
        assert_eq!(got, status, "{uri}: {body}");
        assert!(
            body["error"].as_str().unwrap().contains(message),
            "{uri}: {body}"
        );
        if status != StatusCode::NOT_FOUND {
            let tiny = scenario_json(&dir, "tiny.ron");
            let (got, _) = send_json(&app, Method::PUT, uri, Some(tiny)).await;
            assert_eq!(got, status, "PUT {uri}");
        }
    }
    // The link is not listed, and nothing was written through it.
    let (_, body) = send_json(&app, Method::GET, "/api/scenarios", None).await;
    assert!(
        !body["scenarios"]
            .as_array()
            .unwrap()
            .contains(&json!("link.ron"))
    );
    assert_eq!(
        std::fs::read_to_string(&outside).unwrap(),
        std::fs::read_to_string(dir.join("tiny.ron")).unwrap()
    );
}

#[tokio::test]
async fn a_saved_scenario_reads_back_and_passes_the_check() {
    let dir = folder("save");
    let app = app(&dir);
    let mut scenario = scenario_json(&dir, "tiny.ron");
    scenario["name"] = json!("tiny, edited");
    scenario["targets"][0]["value"] = json!(250.0);
    let (status, body) = send_json(
        &app,
        Method::PUT,
        "/api/scenarios/edited.ron",
        Some(scenario.clone()),
    )
    .await;
    assert_eq!(
        (status, body),
        (StatusCode::OK, json!({"file": "edited.ron"}))
    );
    let saved = Scenario::load(&dir.join("edited.ron")).expect("a saved file passes the check");
    assert_eq!(serde_json::to_value(&saved).unwrap(), scenario);
    let (_, body) = send_json(&app, Method::GET, "/api/scenarios/edited.ron", None).await;
    assert_eq!(body["scenario"], scenario);
}

#[tokio::test]
async fn invalid_scenarios_are_refused_with_the_checks_messages_and_nothing_is_written() {
    let dir = folder("invalid");
    let app = app(&dir);
    let mut scenario = scenario_json(&dir, "tiny.ron");
    // Target 1 inside the obstacle (7..13 x 7..13).
    scenario["targets"][0]["position"] = json!([10.0, 10.0]);
    let (status, check) = send_json(&app, Method::POST, "/api/check", Some(scenario.clone())).await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(check["ok"], false);
    let problems = check["problems"].as_array().unwrap();
    assert_eq!(problems.len(), 1, "{check}");
    assert!(
        problems[0].as_str().unwrap().starts_with("target 1: "),
        "{check}"
    );
    let (status, body) = send_json(
        &app,
        Method::PUT,
        "/api/scenarios/bad.ron",
        Some(scenario.clone()),
    )
    .await;
    assert_eq!(status, StatusCode::BAD_REQUEST);
    assert_eq!(body["problems"], check["problems"]);
    assert!(!dir.join("bad.ron").exists());
    let before = std::fs::read_to_string(dir.join("tiny.ron")).unwrap();
    let (status, _) = send_json(&app, Method::PUT, "/api/scenarios/tiny.ron", Some(scenario)).await;
    assert_eq!(status, StatusCode::BAD_REQUEST);
    assert_eq!(
        std::fs::read_to_string(dir.join("tiny.ron")).unwrap(),
        before
    );
    // A good scenario checks clean.
    let good = scenario_json(&dir, "tiny.ron");
    let (_, check) = send_json(&app, Method::POST, "/api/check", Some(good)).await;
    assert_eq!(check, json!({"ok": true, "problems": []}));
}

#[tokio::test]
async fn malformed_and_oversized_bodies_are_json_errors() {
    let dir = folder("malformed");
    let app = app(&dir);
    let (status, content_type, text) = send(
        &app,
        Method::POST,
        "/api/check",
        Some("{\"name\": ".to_owned()),
    )
    .await;
    assert_eq!(
        (status, content_type.as_str()),
        (StatusCode::BAD_REQUEST, "application/json")
    );
    let body: Value = serde_json::from_str(&text).unwrap();
    assert!(
        body["error"]
            .as_str()
            .unwrap()
            .starts_with("request body:1:"),
        "{body}"
    );
    let huge = format!("{{\"name\": \"{}\"}}", "x".repeat(uavplan_gui::BODY_LIMIT));
    let (status, content_type, text) = send(&app, Method::POST, "/api/check", Some(huge)).await;
    assert_eq!(
        (status, content_type.as_str()),
        (StatusCode::PAYLOAD_TOO_LARGE, "application/json")
    );
    assert!(text.contains("over the limit"), "{text}");
    let (status, body) =
        send_json(&app, Method::POST, "/api/run", Some(json!({"scenery": 1}))).await;
    assert_eq!(status, StatusCode::BAD_REQUEST);
    assert!(
        body["error"]
            .as_str()
            .unwrap()
            .contains("unknown field `scenery`"),
        "{body}"
    );
}

#[tokio::test]
async fn a_run_flies_the_scenario_and_an_injected_kill_replans() {
    let dir = folder("run");
    let app = app(&dir);
    let scenario = scenario_json(&dir, "fig2-4.ron");
    let (status, body) = send_json(
        &app,
        Method::POST,
        "/api/run",
        Some(json!({"scenario": scenario.clone(), "alpha": null, "horizon": 2})),
    )
    .await;
    assert_eq!(status, StatusCode::OK, "{body}");
    assert_eq!(body["report"]["assigner"], "rhta");
    let (status, greedy) = send_json(
        &app,
        Method::POST,
        "/api/run",
        Some(json!({"scenario": scenario.clone(), "assigner": "greedy"})),
    )
    .await;
    assert_eq!(status, StatusCode::OK, "{greedy}");
    assert_eq!(greedy["report"]["assigner"], "greedy");
    assert!(
        greedy["report"]["replans"][0]["solves"]
            .as_array()
            .unwrap()
            .is_empty()
    );
    let replans = body["report"]["replans"].as_array().unwrap();
    assert_eq!(replans[0]["trigger"], "start");
    assert_eq!(replans[1]["trigger"], "VehicleLost(2)");
    assert!(
        !body["report"]["trajectories"]
            .as_array()
            .unwrap()
            .is_empty()
    );
    // The page kills vehicle 1 at t = 50 by adding the event and flying again.
    let killed = with_vehicle_1_lost_at_50(scenario);
    let (status, body) = send_json(
        &app,
        Method::POST,
        "/api/run",
        Some(json!({"scenario": killed})),
    )
    .await;
    assert_eq!(status, StatusCode::OK, "{body}");
    let replan = body["report"]["replans"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["time"] == 50.0)
        .expect("a replan at the kill");
    assert_eq!(
        (replan["time"].as_f64(), replan["trigger"].as_str()),
        (Some(50.0), Some("VehicleLost(1)"))
    );
    assert!(replan["assignment"].get("1").is_none(), "{replan}");
    assert!(
        replan["routes"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["vehicle"] != 1)
    );
}

/// The page's two requests after a kill: the run up to the kill (`until`), in flight, then
/// the whole run, the same as a fresh server flies it.
#[tokio::test]
async fn until_answers_with_the_run_up_to_a_time() {
    let dir = folder("until");
    let app = app(&dir);
    let scenario = scenario_json(&dir, "fig2-4.ron");
    let (_, whole_before) = send_json(
        &app,
        Method::POST,
        "/api/run",
        Some(json!({"scenario": scenario.clone()})),
    )
    .await;
    assert_eq!(whole_before["report"]["end"], "complete");
    let scenario = with_vehicle_1_lost_at_50(scenario);
    let (status, partial) = send_json(
        &app,
        Method::POST,
        "/api/run",
        Some(json!({"scenario": scenario.clone(), "until": 50.0})),
    )
    .await;
    assert_eq!(status, StatusCode::OK, "{partial}");
    let report = &partial["report"];
    assert_eq!(report["end"], "in_flight");
    assert_eq!(report["end_time"], 50.0);
    let replans = report["replans"].as_array().unwrap();
    assert_eq!(replans.last().unwrap()["trigger"], "VehicleLost(1)");
    assert!(replans.iter().all(|r| r["time"].as_f64().unwrap() <= 50.0));

    let (_, whole) = send_json(
        &app,
        Method::POST,
        "/api/run",
        Some(json!({"scenario": scenario.clone()})),
    )
    .await;
    let fresh = fresh_run(scenario, "until-fresh").await;
    let plan = |body: &Value| -> Vec<Value> {
        body["report"]["replans"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| json!([r["time"], r["trigger"], r["assignment"], r["routes"]]))
            .collect()
    };
    assert_eq!(whole["report"]["end"], "complete");
    assert_eq!(plan(&whole), plan(&fresh));
    assert_eq!(
        whole["report"]["trajectories"],
        fresh["report"]["trajectories"]
    );
    assert_eq!(whole["report"]["visited"], fresh["report"]["visited"]);

    let (status, body) = send_json(
        &app,
        Method::POST,
        "/api/run",
        Some(json!({"scenario": scenario_json(&dir, "tiny.ron"), "until": "soon"})),
    )
    .await;
    assert_eq!(status, StatusCode::BAD_REQUEST, "{body}");
    assert!(body["error"].as_str().unwrap().contains("until"), "{body}");
}

/// `"stream": true`: server-sent `report` events, the first at `until` (in flight, with the
/// kill's replan), the last the whole run, the same as a plain run's.
#[tokio::test]
async fn a_streamed_run_sends_the_run_so_far_then_the_whole_run() {
    let dir = folder("stream");
    let app = app(&dir);
    let scenario = with_vehicle_1_lost_at_50(scenario_json(&dir, "fig2-4.ron"));
    let body = json!({"scenario": scenario.clone(), "until": 50.0, "stream": true});
    let (status, content_type, text) =
        send(&app, Method::POST, "/api/run", Some(body.to_string())).await;
    assert_eq!(status, StatusCode::OK, "{text}");
    assert_eq!(content_type, "text/event-stream");
    let reports: Vec<Value> = text
        .split("\n\n")
        .filter(|block| !block.trim().is_empty())
        .map(|block| {
            assert!(block.starts_with("event: report\n"), "{block}");
            let data = block
                .lines()
                .find_map(|l| l.strip_prefix("data: "))
                .unwrap();
            serde_json::from_str(data).unwrap()
        })
        .collect();
    assert!(reports.len() >= 2, "{} reports", reports.len());
    let first = &reports[0]["report"];
    assert_eq!(first["end"], "in_flight");
    assert_eq!(
        first["replans"].as_array().unwrap().last().unwrap()["trigger"],
        "VehicleLost(1)"
    );
    let last = &reports[reports.len() - 1]["report"];
    assert_eq!(last["end"], "complete");
    let plain = fresh_run(scenario, "stream-plain").await;
    assert_eq!(last["visited"], plain["report"]["visited"]);
    assert_eq!(last["trajectories"], plain["report"]["trajectories"]);

    // A scenario the check refuses is refused before any stream starts.
    let mut bad = scenario_json(&dir, "tiny.ron");
    bad["events"] = json!([{"time": 1.0, "event": {"RemoveTarget": 99}}]);
    let body = json!({"scenario": bad, "stream": true});
    let (status, content_type, text) =
        send(&app, Method::POST, "/api/run", Some(body.to_string())).await;
    assert_eq!(
        (status, content_type.as_str()),
        (StatusCode::BAD_REQUEST, "application/json"),
        "{text}"
    );

    // A run that cannot fly once the stream has started sends one `error` event: an alpha
    // whose weights overflow on the scenario's uncertain arcs.
    let mut uncertain = scenario_json(&dir, "tiny.ron");
    uncertain["uncertainty_regions"] = json!([
        {"id": 1, "vertices": [[0.0, 0.0], [20.0, 0.0], [20.0, 20.0], [0.0, 20.0]], "sigma": 0.5}
    ]);
    let body = json!({"scenario": uncertain, "alpha": 1e308, "stream": true});
    let (status, content_type, text) =
        send(&app, Method::POST, "/api/run", Some(body.to_string())).await;
    assert_eq!(status, StatusCode::OK, "{text}");
    assert_eq!(content_type, "text/event-stream");
    let blocks: Vec<&str> = text
        .split("\n\n")
        .filter(|block| !block.trim().is_empty())
        .collect();
    assert_eq!(blocks.len(), 1, "{text}");
    assert!(blocks[0].starts_with("event: error\n"), "{text}");
    let data = blocks[0]
        .lines()
        .find_map(|l| l.strip_prefix("data: "))
        .unwrap();
    let error: Value = serde_json::from_str(data).unwrap();
    assert!(
        error["error"]
            .as_str()
            .unwrap()
            .starts_with("robust path: alpha 1e308 is too large for this graph"),
        "{text}"
    );
}

#[tokio::test]
async fn runs_at_once_do_not_disturb_each_other() {
    let dir = folder("parallel");
    let app = app(&dir);
    let request = |file: &str| Some(json!({"scenario": scenario_json(&dir, file)}));
    let plan = |body: Value| -> Vec<Value> {
        body["report"]["replans"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["assignment"].clone())
            .collect()
    };
    let alone = plan(
        send_json(&app, Method::POST, "/api/run", request("fig2-4.ron"))
            .await
            .1,
    );
    let (a, b, c) = tokio::join!(
        send_json(&app, Method::POST, "/api/run", request("fig2-4.ron")),
        send_json(&app, Method::POST, "/api/run", request("tiny.ron")),
        send_json(&app, Method::POST, "/api/run", request("fig2-4.ron")),
    );
    assert_eq!(b.0, StatusCode::OK);
    assert_eq!(plan(a.1), alone);
    assert_eq!(plan(c.1), alone);
}

#[tokio::test]
async fn a_run_of_an_invalid_scenario_says_what_is_wrong() {
    let dir = folder("badrun");
    let mut scenario = scenario_json(&dir, "tiny.ron");
    scenario["vehicles"][0]["speed"] = json!(-1.0);
    let (status, body) = send_json(
        &app(&dir),
        Method::POST,
        "/api/run",
        Some(json!({"scenario": scenario})),
    )
    .await;
    assert_eq!(status, StatusCode::BAD_REQUEST);
    assert!(
        body["problems"][0]
            .as_str()
            .unwrap()
            .starts_with("vehicle 1: "),
        "{body}"
    );
}

/// A bad alpha or horizon is named at its place in the body, as a bad `until` is (they
/// came back from the planner without the body's position).
#[tokio::test]
async fn a_bad_alpha_or_horizon_is_named_at_its_place_in_the_body() {
    let dir = folder("badoptions");
    let server = app(&dir);
    let scenario = scenario_json(&dir, "tiny.ron");
    for (field, value, says) in [
        (
            "alpha",
            "-1",
            "request body:1:11: alpha must be a number >= 0 or null, not -1",
        ),
        (
            "horizon",
            "0",
            "request body:1:13: horizon = 0 is invalid (>= 1)",
        ),
    ] {
        let text = format!("{{\"{field}\": {value}, \"scenario\": {scenario}}}");
        let (status, _, answer) = send(&server, Method::POST, "/api/run", Some(text)).await;
        assert_eq!(status, StatusCode::BAD_REQUEST, "{answer}");
        let answer: Value = serde_json::from_str(&answer).unwrap();
        assert_eq!(answer, json!({"error": says}));
    }
}

#[test]
fn a_missing_folder_is_an_error() {
    let error = uavplan_gui::router(Path::new("/nonexistent/scenarios")).unwrap_err();
    assert_eq!(
        error.to_string(),
        "/nonexistent/scenarios: no such folder of scenarios"
    );
    let file = folder("file-not-folder").join("tiny.ron");
    let error = uavplan_gui::router(&file).unwrap_err();
    assert_eq!(
        error.to_string(),
        format!("{}: not a folder of scenarios but a file", file.display())
    );
}

/// `until` without streaming after the whole run had been flown: the server resumed from
/// its kept end and answered `complete` with all 6 replans, whatever `until` was (10, 100,
/// 300, even -5).
#[tokio::test]
async fn until_stops_a_plain_run_after_the_whole_run_was_flown() {
    let dir = folder("until-kept");
    let server = app(&dir);
    let scenario = scenario_json(&dir, "fig2-4.ron");
    let request = |until: Value| json!({"scenario": scenario.clone(), "alpha": null, "horizon": 2, "until": until, "stream": false});
    let (_, whole) = send_json(
        &server,
        Method::POST,
        "/api/run",
        Some(request(Value::Null)),
    )
    .await;
    assert_eq!(whole["report"]["end"], "complete");
    let all = whole["report"]["replans"].as_array().unwrap().len();
    for until in [100.0, 10.0, 300.0, 0.0] {
        let (status, body) = send_json(
            &server,
            Method::POST,
            "/api/run",
            Some(request(json!(until))),
        )
        .await;
        assert_eq!(status, StatusCode::OK, "{body}");
        let report = &body["report"];
        assert_eq!(report["end"], "in_flight", "until {until}");
        let replans = report["replans"].as_array().unwrap();
        assert!(replans.len() < all, "until {until}");
        assert!(
            replans.iter().all(|r| r["time"].as_f64().unwrap() <= until),
            "until {until}"
        );
        // What a server that kept nothing answers.
        let (_, alone) = send_json(
            &app(&folder("until-kept-alone")),
            Method::POST,
            "/api/run",
            Some(request(json!(until))),
        )
        .await;
        assert_eq!(
            report["replans"].as_array().unwrap().len(),
            alone["report"]["replans"].as_array().unwrap().len(),
            "until {until}"
        );
        assert_eq!(
            report["end_time"], alone["report"]["end_time"],
            "until {until}"
        );
        assert_eq!(
            report["visited"], alone["report"]["visited"],
            "until {until}"
        );
    }
    // A negative time is refused, named at its place in the body.
    for (until, shown) in [("-5", "-5"), ("-0.5", "-0.5")] {
        let text = format!("{{\"until\": {until}, \"scenario\": {scenario}}}");
        let (status, content_type, answer) =
            send(&server, Method::POST, "/api/run", Some(text)).await;
        assert_eq!(
            (status, content_type.as_str()),
            (StatusCode::BAD_REQUEST, "application/json")
        );
        let answer: Value = serde_json::from_str(&answer).unwrap();
        assert_eq!(
            answer,
            json!({"error": format!("request body:1:11: until must be a number of seconds >= 0, not {shown}")})
        );
    }
}
