//! The page in a real browser: a headless Chromium driven through chromedriver (WebDriver) with
//! fantoccini, against the router serving a copy of the shipped scenarios on 127.0.0.1. One
//! person's session on fig2-4: open it, fly it, kill a vehicle and add a target on the map while
//! it runs, save it under a new name, reload the page and open it again; then a scenario designed
//! from a blank one. Every step asserts what the page shows, and that the page raised no
//! JavaScript error (the page's `uavplanErrors`).
//!
//! Screenshots of the steps go to `target/browser-screenshots/`. The test needs `chromium` and
//! `chromedriver` on `PATH`; `cargo xtask prereqs` (and so `cargo xtask test`) installs them, and
//! without them the test fails saying so.

use std::collections::BTreeSet;
use std::net::{SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use fantoccini::actions::{InputSource, MOUSE_BUTTON_LEFT, MouseActions, PointerAction};
use fantoccini::elements::Element;
use fantoccini::{Client, ClientBuilder, Locator};
use serde_json::{Value, json};
use uavplan_mission::{Event, Scenario};

/// How long any one condition may take to come true. Generous: a debug build on a loaded
/// two-core machine plans fig2-4 in well under a second, but the browser shares those cores.
const TIMEOUT: Duration = Duration::from_secs(40);
/// How often a condition is polled.
const POLL: Duration = Duration::from_millis(50);

/// The Chromium and chromedriver executables on `PATH` (the names `cargo xtask prereqs` looks
/// for); panics naming `cargo xtask prereqs` when one is missing.
fn browser_tools() -> (PathBuf, PathBuf) {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let find = |names: &[&str]| {
        std::env::split_paths(&path)
            .flat_map(|dir| names.iter().map(move |name| dir.join(name)))
            .find(|candidate| candidate.is_file())
    };
    let chromium = find(&["chromium", "chromium-browser"]);
    let chromedriver = find(&["chromedriver"]);
    match (chromium, chromedriver) {
        (Some(chromium), Some(chromedriver)) => (chromium, chromedriver),
        (chromium, chromedriver) => panic!(
            "the browser tests need chromium and chromedriver on PATH (chromium: {}, \
             chromedriver: {}); run `cargo xtask prereqs` to install them \
             (Debian packages chromium and chromium-driver)",
            chromium.map_or("missing".into(), |p| p.display().to_string()),
            chromedriver.map_or("missing".into(), |p| p.display().to_string()),
        ),
    }
}

/// The workspace's target directory (the parent of `CARGO_TARGET_TMPDIR`).
fn target_dir() -> PathBuf {
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    tmp.parent().unwrap_or(tmp).to_path_buf()
}

/// A chromedriver child process in a process group of its own; dropping it kills the group,
/// so the browsers it started go with it even when the test panics.
struct Chromedriver {
    child: Child,
    url: String,
}

impl Chromedriver {
    fn start(chromedriver: &Path) -> Chromedriver {
        use std::os::unix::process::CommandExt as _;
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .and_then(|listener| listener.local_addr())
            .expect("a free port for chromedriver")
            .port();
        let log = Path::new(env!("CARGO_TARGET_TMPDIR")).join("chromedriver.log");
        let child = Command::new(chromedriver)
            .arg(format!("--port={port}"))
            .arg(format!("--log-path={}", log.display()))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .process_group(0)
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {}: {e}", chromedriver.display()));
        let driver = Chromedriver {
            child,
            url: format!("http://127.0.0.1:{port}"),
        };
        let address = SocketAddr::from(([127, 0, 0, 1], port));
        let deadline = Instant::now() + TIMEOUT;
        while TcpStream::connect_timeout(&address, POLL).is_err() {
            assert!(
                Instant::now() < deadline,
                "chromedriver did not listen on {address} within {TIMEOUT:?} (log: {})",
                log.display()
            );
            std::thread::sleep(POLL);
        }
        driver
    }
}

impl Drop for Chromedriver {
    fn drop(&mut self) {
        // The whole group: chromedriver and every browser process it started.
        let group = format!("-{}", self.child.id());
        let killed = Command::new("kill")
            .args(["-KILL", "--", &group])
            .status()
            .is_ok_and(|status| status.success());
        if !killed {
            let _ = self.child.kill();
        }
        let _ = self.child.wait();
    }
}

/// A fresh copy of the shipped `scenarios/*.ron`, so that saves leave the real folder alone,
/// and a search scenario, which the Open list marks.
fn scenario_folder() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("browser-scenarios-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    for entry in std::fs::read_dir(&shipped).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|ext| ext == "ron") {
            std::fs::copy(&path, dir.join(path.file_name().unwrap())).unwrap();
        }
    }
    std::fs::copy(
        shipped.join("search/fig4-5.ron"),
        dir.join("search-fig4-5.ron"),
    )
    .unwrap();
    dir
}

/// The page's server on a free loopback port.
async fn serve(dir: &Path) -> SocketAddr {
    let app = uavplan_gui::router(dir).unwrap();
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let address = listener.local_addr().unwrap();
    tokio::spawn(async move { axum::serve(listener, app).await.unwrap() });
    address
}

/// A WebDriver session on headless Chromium.
async fn open_browser(driver: &Chromedriver, chromium: &Path) -> Client {
    let mut capabilities = serde_json::Map::new();
    capabilities.insert(
        "goog:chromeOptions".to_owned(),
        json!({
            "binary": chromium,
            "args": ["--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                     "--window-size=1280,900"],
        }),
    );
    // Plain http to the local chromedriver: no TLS.
    let connector = hyper_util::client::legacy::connect::HttpConnector::new();
    ClientBuilder::new(connector)
        .capabilities(capabilities)
        .connect(&driver.url)
        .await
        .unwrap_or_else(|e| {
            panic!(
                "no WebDriver session from chromedriver at {}: {e}",
                driver.url
            )
        })
}

/// The browser, with the helpers the steps share.
struct Page {
    client: Client,
    base: String,
    shots: PathBuf,
}

impl Page {
    /// Runs `script` (a function body) in the page and returns its value.
    async fn js(&self, script: &str) -> Value {
        self.client
            .execute(script, Vec::new())
            .await
            .unwrap_or_else(|e| panic!("script failed: {e}\n{script}"))
    }

    /// Polls `script` until it returns something other than `null` or `false`, and returns
    /// that; panics naming `what` (with the page's messages) after [`TIMEOUT`].
    /// Waits until the page has the whole run: after an event it first shows the run up to
    /// the event, and marks the body `planning` until the rest arrives.
    async fn wait_for_the_whole_run(&self) {
        self.wait_for(
            "the rest of the run",
            "return !document.body.classList.contains('planning');",
        )
        .await;
    }

    async fn wait_for(&self, what: &str, script: &str) -> Value {
        let deadline = Instant::now() + TIMEOUT;
        loop {
            let value = self.js(script).await;
            if !matches!(value, Value::Null | Value::Bool(false)) {
                return value;
            }
            if Instant::now() > deadline {
                let messages = self.text("#messages").await;
                let errors = self.errors().await;
                self.screenshot("timeout").await;
                panic!(
                    "waited {TIMEOUT:?} for {what}; the page says {messages:?}; its errors: \
                     {errors:?}; see target/browser-screenshots/timeout.png"
                );
            }
            tokio::time::sleep(POLL).await;
        }
    }

    async fn find(&self, css: &str) -> Element {
        self.client
            .find(Locator::Css(css))
            .await
            .unwrap_or_else(|e| panic!("no element {css}: {e}"))
    }

    async fn click(&self, css: &str) {
        self.find(css)
            .await
            .click()
            .await
            .unwrap_or_else(|e| panic!("cannot click {css}: {e}"));
    }

    async fn text(&self, css: &str) -> String {
        match self.client.find(Locator::Css(css)).await {
            Ok(element) => element.text().await.unwrap_or_default(),
            Err(_) => String::new(),
        }
    }

    /// The simulated time the page's clock shows.
    async fn clock(&self) -> f64 {
        let text = self.text("#clock").await;
        text.trim_start_matches("t = ")
            .trim_end_matches(" s")
            .parse()
            .unwrap_or_else(|e| panic!("the clock shows {text:?}: {e}"))
    }

    /// Clicks Step and waits for the clock to show 5 simulated seconds more.
    async fn step(&self) {
        let before = self.clock().await;
        self.click("#step").await;
        self.wait_for(
            "Step to add 5 simulated seconds",
            &format!(
                "return Math.abs(parseFloat(document.getElementById('clock').textContent.slice(4)) \
                 - {}) < 0.11;",
                before + 5.0
            ),
        )
        .await;
    }

    /// A real mouse click (pointer down and up) on the map at world point `(x, y)`.
    async fn click_world(&self, x: f64, y: f64) {
        self.clicks_at_world(x, y, 1).await;
    }

    /// Draws a polygon with `tool`: a click at each corner, a double click at the last.
    async fn polygon(&self, tool: &str, corners: &[(f64, f64)]) {
        self.click(tool).await;
        let (&(x, y), first) = corners.split_last().expect("corners");
        for &(cx, cy) in first {
            self.click_world(cx, cy).await;
        }
        self.double_click_world(x, y).await;
    }

    /// Types `value` into the input `id` of the side panel and lets the page take it.
    async fn set_field(&self, id: &str, value: &str) {
        self.js(&format!(
            "const input = document.getElementById({id:?});
             input.value = {value:?};
             input.dispatchEvent(new Event('change'));
             return null;"
        ))
        .await;
    }

    /// A real double click on the map at world point `(x, y)`.
    async fn double_click_world(&self, x: f64, y: f64) {
        self.clicks_at_world(x, y, 2).await;
    }

    async fn clicks_at_world(&self, x: f64, y: f64, clicks: usize) {
        let at = self
            .js(&format!(
                "const svg = document.getElementById('map');
                 const world = document.getElementById('world');
                 const top = Number(world.getAttribute('y')), h = Number(world.getAttribute('height'));
                 // The page draws y upward inside the world rectangle.
                 const p = new DOMPoint({x}, 2 * top + h - {y}).matrixTransform(svg.getScreenCTM());
                 return [p.x, p.y];"
            ))
            .await;
        let (px, py) = (at[0].as_f64().unwrap(), at[1].as_f64().unwrap());
        let mut mouse = MouseActions::new("mouse".to_owned()).then(PointerAction::MoveTo {
            duration: None,
            x: px.round(),
            y: py.round(),
        });
        for _ in 0..clicks {
            mouse = mouse
                .then(PointerAction::Down {
                    button: MOUSE_BUTTON_LEFT,
                })
                .then(PointerAction::Up {
                    button: MOUSE_BUTTON_LEFT,
                });
        }
        self.client
            .perform_actions(mouse)
            .await
            .unwrap_or_else(|e| panic!("cannot click the map at ({x}, {y}): {e}"));
    }

    async fn screenshot(&self, name: &str) {
        if let Ok(png) = self.client.screenshot().await {
            std::fs::create_dir_all(&self.shots).unwrap();
            std::fs::write(self.shots.join(format!("{name}.png")), png).unwrap();
        }
    }

    async fn errors(&self) -> Vec<String> {
        let errors = self
            .js("return window.uavplanErrors || ['no uavplanErrors: index.html did not run'];")
            .await;
        serde_json::from_value(errors).unwrap_or_default()
    }

    async fn assert_no_errors(&self, step: &str) {
        let errors = self.errors().await;
        assert!(
            errors.is_empty(),
            "JavaScript errors after {step}: {errors:#?}"
        );
    }

    /// Chooses `file` in the scenario select, as a person does, and waits until it is drawn
    /// and checked.
    async fn open_scenario(&self, file: &str) {
        self.wait_for(
            &format!("{file} in the scenario select"),
            &format!(
                "return !!document.querySelector('#scenario-select option[value=\"{file}\"]');"
            ),
        )
        .await;
        self.find("#scenario-select")
            .await
            .select_by_value(file)
            .await
            .unwrap();
        self.wait_for(
            &format!("{file} opened and checked"),
            &format!(
                "return document.getElementById('save-name').value === '{file}'
                    && document.getElementById('messages').textContent.includes('Scenario is valid.');"
            ),
        )
        .await;
    }

    /// The number of replans in the timeline.
    async fn replan_count(&self) -> usize {
        let count = self.js("return document.querySelectorAll('#timeline li.replan').length;");
        count.await.as_u64().unwrap() as usize
    }

    /// The triggers of the timeline's replans, in order.
    async fn triggers(&self) -> Vec<String> {
        let triggers = self.js(
            "return [...document.querySelectorAll('#timeline li.replan .trigger')]
                 .map((e) => e.textContent.replace(/^t = [0-9.]+ s — /, ''));",
        );
        serde_json::from_value(triggers.await).unwrap()
    }

    /// What the map and the panel show of the scenario in design mode.
    async fn design_view(&self) -> DesignView {
        let view = self
            .js("return {
                   entities: [...document.querySelectorAll('#map [data-kind]')].map((e) => e.id),
                   events: [...document.querySelectorAll('#events li')].map((e) => e.textContent),
                   stats: document.getElementById('stats').textContent,
                   name: document.getElementById('scenario-name').value,
                 };")
            .await;
        DesignView {
            entities: serde_json::from_value(view["entities"].clone()).unwrap(),
            events: serde_json::from_value(view["events"].clone()).unwrap(),
            stats: view["stats"].as_str().unwrap().to_owned(),
            name: view["name"].as_str().unwrap().to_owned(),
        }
    }
}

/// The scenario as the page shows it before a run.
#[derive(Debug, PartialEq)]
struct DesignView {
    /// The ids of the map's entities (`vehicle-1`, `target-3`, ...).
    entities: BTreeSet<String>,
    /// The event list, as displayed.
    events: Vec<String>,
    stats: String,
    name: String,
}

fn ids(prefix: &str, ids: &[u32]) -> Vec<String> {
    ids.iter().map(|id| format!("{prefix}-{id}")).collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_session_on_fig2_4_in_a_real_browser() {
    let (chromium, chromedriver) = browser_tools();
    let dir = scenario_folder();
    let address = serve(&dir).await;
    let driver = Chromedriver::start(&chromedriver);
    let client = open_browser(&driver, &chromium).await;
    let page = Page {
        client: client.clone(),
        base: format!("http://{address}/"),
        shots: target_dir().join("browser-screenshots"),
    };
    // Only this run's pictures.
    let _ = std::fs::remove_dir_all(&page.shots);
    // The steps run in a task of their own so that the session is closed even when one fails.
    let folder = dir.clone();
    let steps = tokio::spawn(async move {
        let replans_flown = fly_fig2_4(&page).await;
        let replans_killed = kill_a_vehicle_on_the_map(&page, replans_flown).await;
        add_a_target_on_the_map(&page, replans_killed).await;
        save_reload_and_reopen(&page, &folder).await;
        design_a_scenario_from_scratch(&page).await;
        time_fig5_4(&page).await;
        robust_beside_nominal(&page).await;
        the_error_collector_sees_an_uncaught_error(&page).await;
    })
    .await;
    let _ = client.close().await;
    drop(driver);
    if let Err(failure) = steps {
        std::panic::resume_unwind(failure.into_panic());
    }
    // Kept when a step failed, to look at what was saved.
    let _ = std::fs::remove_dir_all(&dir);
}

/// Opens fig2-4 from the select, runs it, pauses, steps; returns the number of replans.
async fn fly_fig2_4(page: &Page) -> usize {
    page.client.goto(&page.base).await.unwrap();
    page.open_scenario("fig2-4.ron").await;
    // The search scenario is listed, marked, with why as its tooltip.
    let marked = page
        .js("const o = document.querySelector('#scenario-select option[value=\"search-fig4-5.ron\"]');
             return [o.textContent, o.title.includes('uavplan search')];")
        .await;
    assert_eq!(marked, json!(["search-fig4-5.ron (search scenario)", true]));
    let view = page.design_view().await;
    assert_eq!(view.stats, "4 vehicles, 11 targets, 3 obstacles, 9 events");
    let mut expected: BTreeSet<String> = BTreeSet::new();
    expected.extend(ids("vehicle", &[1, 2, 3, 4]));
    expected.extend(ids("target", &[1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 13]));
    expected.extend(ids("obstacle", &[1, 2, 3]));
    assert_eq!(view.entities, expected, "the map of fig2-4 before the run");
    assert_eq!(view.events.len(), 9, "{:?}", view.events);
    page.screenshot("01-open-fig2-4").await;
    page.assert_no_errors("opening fig2-4").await;

    // Run at 1x (so that the pause comes long before the loss of vehicle 2 at t = 20 s, however
    // slow the machine): the server flies the mission, the page plays it.
    page.find("#speed")
        .await
        .select_by_value("1")
        .await
        .unwrap();
    page.click("#run").await;
    page.wait_for(
        "the run to play past t = 0.5 s",
        "return document.querySelectorAll('#timeline li.replan').length > 0
             && parseFloat(document.getElementById('clock').textContent.slice(4)) > 0.5;",
    )
    .await;
    page.click("#pause").await;
    page.wait_for(
        "the pause to stop the clock",
        "return document.getElementById('pause').disabled;",
    )
    .await;
    page.step().await;
    let replans = page.replan_count().await;
    let triggers = page.triggers().await;
    assert_eq!(
        triggers.first().map(String::as_str),
        Some("start"),
        "{triggers:?}"
    );
    assert!(
        triggers.iter().any(|t| t == "VehicleLost(2)"),
        "the scenario's own loss at t = 20 s: {triggers:?}"
    );
    // Before t = 20 s every vehicle flies its plan.
    for vehicle in 1..=4 {
        page.find(&format!("#plan-{vehicle}")).await;
    }
    page.screenshot("02-fig2-4-running").await;
    page.assert_no_errors("running fig2-4").await;
    replans
}

/// Kills vehicle 3 with the kill tool, clicking its marker; returns the number of replans.
async fn kill_a_vehicle_on_the_map(page: &Page, replans_before: usize) -> usize {
    page.click("#kill-tool").await;
    page.wait_for(
        "the kill tool to be active",
        "return document.getElementById('kill-tool').classList.contains('active');",
    )
    .await;
    page.click("#vehicle-3").await;
    page.wait_for(
        "a replan triggered by the loss of vehicle 3, and its plan gone",
        "return [...document.querySelectorAll('#timeline li.replan .trigger')]
                 .some((e) => e.textContent.endsWith('VehicleLost(3)'))
             && !document.getElementById('plan-3')
             && document.getElementById('vehicle-3').classList.contains('lost');",
    )
    .await;
    // The page shows the run up to the kill first, then the whole run once it is planned.
    page.wait_for_the_whole_run().await;
    let replans = page.replan_count().await;
    assert!(
        replans > replans_before,
        "{replans} replans after the kill, {replans_before} before"
    );
    for vehicle in [1, 2, 4] {
        page.find(&format!("#plan-{vehicle}")).await;
    }
    let events = page.design_view().await.events;
    assert!(
        events.iter().any(|e| e.contains("VehicleLost(3)")),
        "{events:?}"
    );
    page.screenshot("03-vehicle-3-lost").await;
    page.assert_no_errors("killing vehicle 3").await;
    replans
}

/// Five simulated seconds on, pops up a target with the add-target tool, clicking the map, and
/// checks that a vehicle takes it.
async fn add_a_target_on_the_map(page: &Page, replans_before: usize) {
    // Later than the kill, so that the pop-up is a replan of its own.
    page.step().await;
    page.click("#add-target-tool").await;
    page.click_world(50.0, 80.0).await;
    // fig2-4's targets go up to 17 (with those its events pop up): the new one is 18.
    page.wait_for(
        "a replan triggered by target 18 and a vehicle assigned to it",
        "return [...document.querySelectorAll('#timeline li.replan')]
                 .some((li) => li.querySelector('.trigger').textContent.endsWith('PopUpTarget(18)')
                     && /V[0-9]+: [T0-9 ]*T18\\b/.test(li.querySelector('.assignment').textContent))
             && document.getElementById('target-18')
             && document.querySelector('#map text.order[data-target=\"18\"]');",
    )
    .await;
    page.wait_for_the_whole_run().await;
    let replans = page.replan_count().await;
    assert!(
        replans > replans_before,
        "{replans} replans after the pop-up, {replans_before} before"
    );
    page.screenshot("04-target-18-added").await;
    page.assert_no_errors("adding target 18").await;
}

/// Saves under a new name, checks the file, reloads the page, opens the file again and
/// compares what the page shows, then flies it again and compares the replans.
async fn save_reload_and_reopen(page: &Page, dir: &Path) {
    let triggers = page.triggers().await;
    page.click("#stop").await;
    page.wait_for(
        "design mode",
        "return document.querySelectorAll('#timeline li').length === 0
             && document.getElementById('stop').disabled;",
    )
    .await;
    let before = page.design_view().await;
    assert_eq!(
        before.stats,
        "4 vehicles, 11 targets, 3 obstacles, 11 events"
    );

    let file = "browser-session.ron";
    let name = page.find("#save-name").await;
    name.clear().await.unwrap();
    name.send_keys(file).await.unwrap();
    page.click("#save").await;
    page.wait_for(
        "the save",
        &format!(
            "return document.getElementById('messages').textContent.includes('Saved as {file}.');"
        ),
    )
    .await;
    page.assert_no_errors("saving").await;

    let saved = Scenario::load(&dir.join(file))
        .unwrap_or_else(|e| panic!("the saved {file} does not load: {e}"));
    assert!(
        saved
            .events
            .iter()
            .any(|e| matches!(e.event, Event::VehicleLost(3))),
        "{:?}",
        saved.events
    );
    let popped = saved
        .events
        .iter()
        .find_map(|e| match &e.event {
            Event::PopUpTarget(target) if target.id == 18 => Some(target.clone()),
            _ => None,
        })
        .expect("target 18 in the saved events");
    // Where the click landed, to the map's resolution (a screen pixel is about 0.13 m here).
    assert!(
        (popped.position.0 - 50.0).abs() < 0.5 && (popped.position.1 - 80.0).abs() < 0.5,
        "target 18 at {:?}, clicked at (50, 80)",
        popped.position
    );

    page.client.refresh().await.unwrap();
    page.open_scenario(file).await;
    let after = page.design_view().await;
    assert_eq!(after, before, "{file} reopened after a reload");

    page.click("#run").await;
    page.wait_for(
        "the reopened scenario's run",
        &format!(
            "return document.querySelectorAll('#timeline li.replan').length === {};",
            triggers.len()
        ),
    )
    .await;
    assert_eq!(
        page.triggers().await,
        triggers,
        "the replans of the reopened run"
    );
    page.click("#pause").await;
    page.screenshot("05-reopened-and-flown").await;
    page.assert_no_errors("reopening").await;
}

/// A blank scenario built with the design tools (a vehicle, a target, an obstacle closed with a
/// double click, a SAM site, an uncertainty region), checked, flown; then another scenario
/// opened.
/// Page script: `hit(a, b)`, whether two `getBBox()` boxes overlap.
const BOXES_MEET: &str = "const hit = (a, b) => a.x < b.x + b.width && b.x < a.x + a.width
    && a.y < b.y + b.height && b.y < a.y + a.height;";

async fn design_a_scenario_from_scratch(page: &Page) {
    page.click("#new").await;
    page.wait_for(
        "a blank scenario",
        "return document.getElementById('stats').textContent
             === '0 vehicles, 0 targets, 0 obstacles, 0 events';",
    )
    .await;
    page.click("#tool-vehicle").await;
    page.click_world(20.0, 10.0).await;
    page.click("#tool-target").await;
    page.click_world(80.0, 80.0).await;
    page.polygon(
        "#tool-obstacle",
        &[(40.0, 40.0), (60.0, 40.0), (60.0, 60.0), (40.0, 60.0)],
    )
    .await;
    // A SAM site (it shares the obstacles' ids) and an uncertainty region closed the same way.
    page.click("#tool-sam").await;
    page.click_world(80.0, 20.0).await;
    page.polygon(
        "#tool-region",
        &[(10.0, 70.0), (30.0, 70.0), (30.0, 90.0), (10.0, 90.0)],
    )
    .await;
    page.wait_for(
        "the designed scenario, checked",
        "return document.getElementById('stats').textContent
             === '1 vehicle, 1 target, 1 obstacle, 1 SAM site, 1 uncertainty region, 0 events'
             && document.getElementById('obstacle-1').getAttribute('points').split(' ').length === 4
             && document.getElementById('sam-2')
             && document.getElementById('region-1').getAttribute('points').split(' ').length === 4
             && document.getElementById('messages').textContent.includes('Scenario is valid.');",
    )
    .await;
    // A vehicle just below and right of the target: its name's first place (upper left)
    // would cover the target's marker, so it goes to the next free one.
    page.click("#tool-vehicle").await;
    page.click_world(81.5, 78.5).await;
    page.wait_for(
        "vehicle 2's name clear of target 1's marker and name",
        &format!(
            "{BOXES_MEET}
             const text = (s) => [...document.querySelectorAll('#map text.label')]
                 .find((t) => t.textContent === s);
             const name = text('V2'), marker = document.getElementById('target-1');
             return !!name && !!marker && !hit(name.getBBox(), marker.getBBox())
                 && !hit(name.getBBox(), text('T1').getBBox());"
        ),
    )
    .await;
    // The target's "after" field: a target the scenario never has is refused by the check,
    // with the check's message; clearing it makes the scenario valid again.
    page.click("#tool-select").await;
    page.click("#target-1").await;
    page.set_field("f-after", "9+5").await;
    page.wait_for(
        "the check to refuse an after constraint on a missing target",
        "return document.getElementById('messages').textContent
             .includes('comes after target 9, which the scenario never has');",
    )
    .await;
    page.set_field("f-after", "").await;
    page.wait_for(
        "the scenario valid again",
        "return document.getElementById('messages').textContent.includes('Scenario is valid.');",
    )
    .await;
    // A second target just below and left of the first, where the first's number would go.
    page.click("#tool-target").await;
    page.click_world(76.5, 76.5).await;
    page.click("#run").await;
    page.wait_for(
        "the designed scenario's run",
        "return document.querySelectorAll('#timeline li.replan').length === 1
             && document.getElementById('plan-1')
             && !document.getElementById('export-run').disabled;",
    )
    .await;
    let clear = page
        .js(&format!(
            "{BOXES_MEET}
             const boxes = (css) => [...document.querySelectorAll(css)].map((e) => e.getBBox());
             const numbers = boxes('#map text.order');
             const others = boxes('#map polygon.target').concat(boxes('#layer-tlabels text'));
             return [numbers.length, numbers.every((n, i) => others.every((o) => !hit(n, o))
                 && numbers.every((m, j) => i === j || !hit(n, m)))];"
        ))
        .await;
    assert_eq!(
        clear,
        serde_json::json!([2, true]),
        "[the targets' numbers, whether they are clear of the targets, their names and each other]"
    );
    page.wait_for(
        "the designed run's summary, counted in words",
        "return document.getElementById('messages').textContent.includes('; 1 replan, 2 visits (value 200.0, ');",
    )
    .await;
    page.click("#pause").await;
    page.screenshot("06-designed-and-flown").await;
    page.assert_no_errors("designing a scenario").await;

    // Regression: the run stayed after another scenario was opened, and Export run exported it.
    page.open_scenario("tiny.ron").await;
    let export_run = page.find("#export-run").await;
    assert!(
        !export_run.is_enabled().await.unwrap(),
        "Export run is enabled with no run of tiny.ron"
    );
    page.assert_no_errors("opening tiny.ron").await;
}

/// fig5-4 at 100x with its 8 vehicles moving, and vehicle 1 killed on the map: writes what
/// the page measured of itself (`window.uavplanTimings`: its work per frame, and the time from
/// the kill's click to its replan on the map) to `target/browser-screenshots/fig5-4-timings.json`
/// and prints it. A measurement for a person to read (this test's server is a debug build),
/// not an assertion on time.
async fn time_fig5_4(page: &Page) {
    page.open_scenario("fig5-4.ron").await;
    page.js(
        "const speed = document.getElementById('speed');
         speed.value = '100';
         speed.dispatchEvent(new Event('change'));
         window.uavplanTimings = { frames: 0, maxFrameMs: 0, framesOver50: 0, totalFrameMs: 0, replanMs: [], maxRedrawMs: 0 };
         return null;",
    )
    .await;
    page.click("#run").await;
    page.wait_for(
        "fig5-4 planned and 120 frames played",
        "return !document.body.classList.contains('planning')
             && window.uavplanTimings.frames >= 120;",
    )
    .await;
    page.click("#kill-tool").await;
    page.click("#vehicle-1").await;
    page.wait_for(
        "the replan of vehicle 1's loss on fig5-4",
        "return [...document.querySelectorAll('#timeline li.replan .trigger')]
                 .some((e) => e.textContent.endsWith('VehicleLost(1)'))
             && !document.getElementById('plan-1');",
    )
    .await;
    page.wait_for_the_whole_run().await;
    page.screenshot("07-fig5-4-vehicle-1-lost").await;
    let timings = page.js("return window.uavplanTimings;").await;
    assert_eq!(
        timings["replanMs"].as_array().map(Vec::len),
        Some(1),
        "one kill timed: {timings}"
    );
    let text = serde_json::to_string_pretty(&timings).unwrap();
    std::fs::write(page.shots.join("fig5-4-timings.json"), &text).unwrap();
    #[expect(
        clippy::print_stdout,
        reason = "the measurement is for a person to read"
    )]
    {
        println!("fig5-4 in the page: {text}");
    }
    page.click("#pause").await;
    page.assert_no_errors("fig5-4 at 100x").await;
}

/// fig3-1 with robust planning on: the robust plan goes around the high-risk region and the
/// nominal path of the same plan, drawn beside it, goes through.
async fn robust_beside_nominal(page: &Page) {
    page.open_scenario("fig3-1.ron").await;
    page.click("#robust").await;
    page.click("#run").await;
    page.wait_for(
        "the robust plan of fig3-1 with its nominal twin",
        "const robust = document.getElementById('plan-1');
         const nominal = document.getElementById('nominal-1');
         return !document.body.classList.contains('planning') && robust && nominal
             && robust.getAttribute('points') !== nominal.getAttribute('points');",
    )
    .await;
    page.click("#pause").await;
    page.screenshot("08-fig3-1-robust-and-nominal").await;
    page.click("#robust").await;
    page.assert_no_errors("robust planning on fig3-1").await;
}

/// The assertions that the page raised no error mean something only if an error is seen. The
/// error comes from a script of the page's own origin, as app.js's would (the browser hides the
/// message of an error thrown by a WebDriver script).
async fn the_error_collector_sees_an_uncaught_error(page: &Page) {
    page.js(
        "const script = document.createElement('script');
         script.textContent = \"setTimeout(() => { throw new Error('thrown on purpose by the test'); });\";
         document.head.append(script);
         return null;",
    )
    .await;
    page.wait_for(
        "the page's uavplanErrors to record an uncaught error",
        "return window.uavplanErrors.some((e) => e.includes('thrown on purpose by the test'));",
    )
    .await;
}
