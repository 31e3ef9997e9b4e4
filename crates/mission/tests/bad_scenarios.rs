//! The bad scenarios in `tests/data/`, which the CLI's error tests also use, fail to load
//! with exactly these messages: file, line, column and what is wrong.

use std::path::Path;
use uavplan_mission::{Scenario, ScenarioError};

/// Loads `tests/data/{name}` (relative to the package, where cargo runs the tests) and checks
/// the whole Display of the error.
fn check(name: &str, expected: &str) {
    let path = Path::new("tests/data").join(name);
    match Scenario::load(&path) {
        Ok(_) => panic!("{name} loaded without error"),
        Err(error) => assert_eq!(error.to_string(), expected.trim(), "for {name}"),
    }
}

#[test]
fn syntax_errors() {
    check(
        "bad-syntax.ron",
        "tests/data/bad-syntax.ron:6:35: vehicles[0]: Expected comma",
    );
    check(
        "bad-syntax.json",
        "tests/data/bad-syntax.json:4:66: vehicles: trailing comma",
    );
}

#[test]
fn structure_errors() {
    check(
        "bad-misspelt-field.ron",
        "tests/data/bad-misspelt-field.ron:7:36: vehicles[1]: Unexpected field named `sped` in `Vehicle`, \
         expected one of `id`, `position`, `speed`, `kind`, or `available_at` instead",
    );
    check(
        "bad-missing-field.ron",
        "tests/data/bad-missing-field.ron:6:1: Unexpected missing field named `targets` in `Scenario`",
    );
    check(
        "bad-wrong-type.ron",
        "tests/data/bad-wrong-type.ron:5:19: vehicles[0].id: must be a whole number from 0 to 4294967295, not -1",
    );
    check(
        "bad-some.ron",
        "tests/data/bad-some.ron:6:67: targets[0].window: `some` is not `Some`: write `Some(...)`, \
         with a capital S, or the value alone",
    );
}

/// A list of three vehicles without its `]` was reported at a fourth: `vehicles[3]:
/// Expected struct `Vehicle` but found `targets``.
#[test]
fn an_unclosed_list() {
    check(
        "bad-unclosed-list.ron",
        "tests/data/bad-unclosed-list.ron:9:3: vehicles: the list opened at 5:13 is not closed \
         before here: a `]` may be missing",
    );
}

/// The vehicles and the target inside the oversized site were reported first, one line each,
/// and the value as `5000000000000000.0`.
#[test]
fn a_sam_site_too_large_is_reported_once() {
    check(
        "bad-sam-site-too-large.ron",
        "
tests/data/bad-sam-site-too-large.ron:10:13: target 1: value must be finite, >= 0 and <= 1e12, not 5e15
tests/data/bad-sam-site-too-large.ron:11:15: SAM site 7: radius must be at most 1e9 (a million kilometres), not 5e12
",
    );
}

#[test]
fn self_intersecting_obstacle() {
    check(
        "bad-self-intersecting.ron",
        "tests/data/bad-self-intersecting.ron:7:5: obstacle 3: edges 0 and 2 intersect: the polygon is not simple",
    );
}

#[test]
fn inverted_world() {
    check(
        "bad-world.ron",
        "tests/data/bad-world.ron:4:10: world: min (0.0, 100.0) must be below and to the left of max (100.0, 0.0)",
    );
}

#[test]
fn every_bad_entity_is_reported() {
    check(
        "bad-entities.ron",
        "
tests/data/bad-entities.ron:7:5: vehicle 2: position (110.0, 5.0) is outside the world (0.0, 0.0)-(100.0, 100.0)
tests/data/bad-entities.ron:8:5: vehicle 1: duplicate id: the vehicle at index 0 has id 1 too
tests/data/bad-entities.ron:8:5: vehicle 1: speed must be finite and >= 0.001, not 0.0
tests/data/bad-entities.ron:11:5: target 1: position (25.0, 25.0) is inside obstacle 1
tests/data/bad-entities.ron:13:5: target 3: value must be finite, >= 0 and <= 1e12, not -10.0
tests/data/bad-entities.ron:17:5: obstacle 2: lies wholly outside the world (0.0, 0.0)-(100.0, 100.0)
tests/data/bad-entities.ron:18:5: obstacle 3: a polygon needs at least 3 vertices, this one has 2
tests/data/bad-entities.ron:19:5: obstacle 2: duplicate id: the obstacle at index 1 has id 2 too
",
    );
}

#[test]
fn events_against_the_live_ids() {
    check(
        "bad-events.ron",
        "
tests/data/bad-events.ron:18:5: event 1 at t=20: vehicle 2 is not in the scenario at that time
tests/data/bad-events.ron:19:5: event 2 at t=30: target 9 is not in the scenario at that time
tests/data/bad-events.ron:20:5: event 3 at t=30: target 1 is already in the scenario at that time
tests/data/bad-events.ron:21:5: event 4 at t=40: vehicle 1: position (25.0, 25.0) is inside obstacle 1
tests/data/bad-events.ron:22:5: event 5 at t=50: obstacle 2: covers target 2 at (70.0, 80.0)
tests/data/bad-events.ron:23:5: event 6 at t=45: comes after event 5 at t=50: events must be in non-decreasing time order
tests/data/bad-events.ron:24:5: event 7 at t=-5: time must be finite, >= 0 and <= 1e12, not -5.0
tests/data/bad-events.ron:24:5: event 7 at t=-5: obstacle 1 is not in the scenario at that time
",
    );
}

#[test]
fn json_problems_are_located_too() {
    check(
        "bad-obstacles.json",
        "
tests/data/bad-obstacles.json:8:5: obstacle 1: duplicate id: the obstacle at index 0 has id 1 too
tests/data/bad-obstacles.json:8:5: obstacle 1: edges 0 and 2 intersect: the polygon is not simple
tests/data/bad-obstacles.json:11:5: event 0 at t=5: target 2: position (25.0, 25.0) is inside obstacle 1
",
    );
}

#[test]
fn invalid_errors_carry_structured_problems() {
    let error = Scenario::load(Path::new("tests/data/bad-entities.ron")).unwrap_err();
    let ScenarioError::Invalid { file, problems } = error else {
        panic!("expected Invalid, got {error:?}");
    };
    assert_eq!(file, Path::new("tests/data/bad-entities.ron"));
    assert_eq!(problems.len(), 8);
    assert!(problems.iter().all(|p| p.location.is_some()));
}

#[test]
fn every_data_file_is_checked_here() {
    // A new bad file must come with its expected message above.
    let source = include_str!("bad_scenarios.rs");
    for entry in std::fs::read_dir("tests/data").unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        assert!(
            source.contains(&format!("\"{name}\"")),
            "{name} is not checked"
        );
    }
}
