//! What a user walkthrough found wrong in loading and validation, each kept as the file that
//! showed it (`tests/walkthrough/`), with what loading it now gives.

use std::path::Path;
use uavplan_mission::{Event, SamRisk, Scenario, SearchScenario};

/// Loads `tests/walkthrough/{name}` (relative to the package, where cargo runs the tests).
fn load(name: &str) -> Result<Scenario, String> {
    Scenario::load(&Path::new("tests/walkthrough").join(name)).map_err(|e| e.to_string())
}

/// Checks that `tests/walkthrough/{name}` fails with exactly `expected`.
fn check_error(name: &str, expected: &str) {
    assert_eq!(load(name).unwrap_err(), expected.trim(), "for {name}");
}

#[test]
fn a_popup_at_t100_over_where_vehicle_2_started_is_not_refused() {
    // Vehicle 2 left its start square long before t=100.
    let scenario = load("popup-later-over-a-vehicle-start.json").unwrap();
    assert!(matches!(scenario.events[0].event, Event::PopUpObstacle(_)));
}

#[test]
fn a_popup_over_where_a_vehicle_may_be_is_left_to_the_mission_loop() {
    // Vehicle 1 is inside obstacle 1 at t=40 in the user's run; validation cannot know it.
    assert!(load("popup-over-where-a-vehicle-flies.ron").is_ok());
}

#[test]
fn a_popup_at_t0_over_a_vehicle_start_is_refused() {
    check_error(
        "popup-at-the-start-over-a-vehicle.json",
        "tests/walkthrough/popup-at-the-start-over-a-vehicle.json:12:5: event 0 at t=0: obstacle 2: covers vehicle 2 at (90.0, 10.0)",
    );
}

#[test]
fn coordinates_of_1e300_are_refused_before_the_cost_map_overflows() {
    check_error(
        "huge-coordinates.ron",
        "tests/walkthrough/huge-coordinates.ron:3:10: world: max (1e300, 1e300) is too far out: coordinates must be within +-1e9 (a million kilometres)\n\
         tests/walkthrough/huge-coordinates.ron:4:14: vehicle 1: speed must be finite and >= 0.001, not 1e-300\n\
         tests/walkthrough/huge-coordinates.ron:5:13: target 1: value must be finite, >= 0 and <= 1e12, not 1e300",
    );
}

#[test]
fn a_leading_byte_order_mark_is_skipped() {
    let scenario = load("byte-order-mark.ron").unwrap();
    assert_eq!(scenario.name, "example");
    let scenario = load("byte-order-mark.json").unwrap();
    assert_eq!(scenario.name, "walk-s3 json");
    let search =
        SearchScenario::load(Path::new("tests/walkthrough/byte-order-mark-search.ron")).unwrap();
    assert_eq!(search.name, "bom search");
    // The search parameters' optional `tracking` is written without `Some` there too.
    assert_eq!(search.parameters.tracking.unwrap().range, 10.0);
}

#[test]
fn a_window_without_some_parses() {
    let scenario = load("window-without-some.ron").unwrap();
    let windows: Vec<_> = scenario
        .targets
        .iter()
        .map(|t| t.window.map(|w| (w.open, w.close)))
        .collect();
    assert_eq!(
        windows,
        [
            Some((100.0, 200.0)),
            None,
            None,
            Some((0.0, 20.0)),
            None,
            None
        ]
    );
}

#[test]
fn a_risk_written_risk_0_4_names_the_right_form() {
    check_error(
        "risk-without-field-name.ron",
        "tests/walkthrough/risk-without-field-name.ron:22:58: sam_sites[1].risk: Risk takes a named field: write `Risk(sigma: 0.4)`, not `Risk(0.4)`",
    );
    let fixed = std::fs::read_to_string("tests/walkthrough/risk-without-field-name.ron")
        .unwrap()
        .replace("Risk(0.4)", "Risk(sigma: 0.4)");
    let scenario = Scenario::from_ron_str(&fixed, "fixed.ron").unwrap();
    assert_eq!(scenario.sam_sites[1].risk, SamRisk::Risk { sigma: 0.4 });
}

#[test]
fn bad_after_constraints_are_listed_where_the_file_writes_them() {
    // Found after the SAM site and the region; written before them.
    check_error(
        "problems-in-file-order.ron",
        "
tests/walkthrough/problems-in-file-order.ron:7:5: target 2: comes after target 9, which the scenario never has
tests/walkthrough/problems-in-file-order.ron:9:5: target 4: gap after target 8 must be finite, >= 0 and <= 1e12, not -1.0
tests/walkthrough/problems-in-file-order.ron:9:5: target 4: comes after target 8, which the scenario never has
tests/walkthrough/problems-in-file-order.ron:11:15: SAM site 5: radius must be finite and > 0, not 0.0
tests/walkthrough/problems-in-file-order.ron:12:25: uncertainty region 1: sigma must be finite and in [0, 0.57735] (1/sqrt(3): a uniform cost around the length stays >= 0), not 0.9
",
    );
}
