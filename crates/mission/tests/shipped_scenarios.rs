//! Every scenario shipped in `scenarios/` loads and validates, and each keeps the shape its
//! comments promise.

use std::path::{Path, PathBuf};
use uavplan_mission::{Event, Scenario, SearchScenario};
use uavplan_search_track::SearchParameters;

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn load(name: &str) -> Scenario {
    let path = scenarios_dir().join(name);
    Scenario::load(&path).unwrap_or_else(|error| panic!("{error}"))
}

#[test]
fn every_shipped_scenario_validates() {
    let mut loaded = Vec::new();
    for entry in std::fs::read_dir(scenarios_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron" || e == "json") {
            if let Err(error) = Scenario::load(&path) {
                panic!("{error}");
            }
            loaded.push(path.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
    loaded.sort();
    for expected in [
        "all-events.ron",
        "city-40.ron",
        "fig2-4.ron",
        "tiny.ron",
        "touching-obstacles.ron",
    ] {
        assert!(
            loaded.iter().any(|l| l == expected),
            "{expected} in {loaded:?}"
        );
    }
}

#[test]
fn fig2_4_follows_the_thesis() {
    let scenario = load("fig2-4.ron");
    assert_eq!(scenario.vehicles.len(), 4);
    assert!(scenario.vehicles.iter().all(|v| v.speed == 0.25));
    assert_eq!(scenario.obstacles.len(), 3);
    let known: Vec<u32> = scenario.targets.iter().map(|t| t.id).collect();
    assert_eq!(known, [1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 13]);
    // The events in the thesis's order: vehicle 2 lost; 8 and 10 moved to 9 and 11;
    // 14 and 15 found; 16 found; 17 found.
    let events: Vec<&Event> = scenario.events.iter().map(|e| &e.event).collect();
    let popped = |event: &Event| match event {
        Event::PopUpTarget(target) => Some(target.id),
        _ => None,
    };
    assert_eq!(events[0], &Event::VehicleLost(2));
    assert_eq!(events[1], &Event::RemoveTarget(8));
    assert_eq!(popped(events[2]), Some(9));
    assert_eq!(events[3], &Event::RemoveTarget(10));
    assert_eq!(popped(events[4]), Some(11));
    let later: Vec<Option<u32>> = events[5..].iter().map(|e| popped(e)).collect();
    assert_eq!(later, [Some(14), Some(15), Some(16), Some(17)]);
    // 17 targets in all.
    let mut all = known;
    all.extend(events.iter().filter_map(|e| popped(e)));
    all.sort_unstable();
    assert_eq!(all, (1..=17).collect::<Vec<u32>>());
    // Vehicles start at the bottom, below the obstacles, which are below the targets.
    let vehicles_top = scenario
        .vehicles
        .iter()
        .map(|v| v.position.1)
        .fold(f64::MIN, f64::max);
    let obstacle_ys = scenario
        .obstacles
        .iter()
        .flat_map(|o| o.vertices.iter().map(|v| v.1));
    let (obstacles_bottom, obstacles_top) =
        obstacle_ys.fold((f64::MAX, f64::MIN), |(lo, hi), y| (lo.min(y), hi.max(y)));
    let targets_bottom = scenario
        .targets
        .iter()
        .map(|t| t.position.1)
        .fold(f64::MAX, f64::min);
    assert!(vehicles_top < obstacles_bottom && obstacles_top < targets_bottom);
}

#[test]
fn tiny_is_tiny() {
    let scenario = load("tiny.ron");
    assert_eq!(
        (
            scenario.vehicles.len(),
            scenario.targets.len(),
            scenario.obstacles.len()
        ),
        (1, 2, 1)
    );
}

#[test]
fn all_events_has_every_event_kind() {
    let scenario = load("all-events.ron");
    let mut kinds: Vec<&str> = scenario.events.iter().map(|e| e.event.kind()).collect();
    kinds.sort_unstable();
    kinds.dedup();
    assert_eq!(kinds.len(), 6, "{kinds:?}");
}

#[test]
fn touching_obstacles_touch_overlap_and_bend() {
    let scenario = load("touching-obstacles.ron");
    let polygons: Vec<uavplan_geom::Polygon> = scenario
        .obstacles
        .iter()
        .map(|o| {
            uavplan_geom::Polygon::new(o.vertices.iter().map(|v| v.point()).collect()).unwrap()
        })
        .collect();
    // Some obstacle is non-convex.
    assert!(
        polygons
            .iter()
            .any(|p| p.convex_corners().count() < p.len())
    );
    // Some target lies on an obstacle's boundary.
    assert!(scenario.targets.iter().any(|t| {
        polygons
            .iter()
            .any(|p| p.locate(t.position.point()).is_on_boundary())
    }));
    // Obstacles 2 and 3 overlap: a point inside both.
    let both = uavplan_geom::Point::new(27.5, 17.5);
    assert!(polygons[1].contains_strictly(both) && polygons[2].contains_strictly(both));
}

#[test]
fn city_40_has_40_separate_blocks() {
    let scenario = load("city-40.ron");
    assert_eq!(scenario.obstacles.len(), 40);
    assert_eq!(scenario.vehicles.len(), 4);
    assert_eq!(scenario.targets.len(), 20);
    assert!((4..=10).contains(&scenario.events.len()));
    let boxes: Vec<uavplan_geom::Aabb> = scenario
        .obstacles
        .iter()
        .map(|o| {
            uavplan_geom::Polygon::new(o.vertices.iter().map(|v| v.point()).collect())
                .unwrap()
                .aabb()
        })
        .collect();
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            assert!(!a.intersects(*b), "blocks overlap or touch: {a:?} {b:?}");
        }
    }
}

/// The moving-target search scenarios write sec. 4.4.3's parameters out (theta_max to six
/// digits): they are `SearchParameters::moving_targets()`.
#[test]
fn the_moving_target_searches_use_the_moving_target_parameters() {
    for name in ["fig4-11.ron", "fig4-18.ron"] {
        let path = scenarios_dir().join("search").join(name);
        let scenario = SearchScenario::load(&path).unwrap_or_else(|error| panic!("{error}"));
        let mut parameters = scenario.parameters;
        let preset = SearchParameters::moving_targets();
        assert!(
            (parameters.max_turn - preset.max_turn).abs() < 1e-6,
            "{name}"
        );
        parameters.max_turn = preset.max_turn;
        assert_eq!(parameters, preset, "{name}");
    }
}
