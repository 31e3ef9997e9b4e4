//! The documented example parses, and random scenarios survive RON and JSON round trips
//! with the scanner finding every list element of the written text.

use proptest::prelude::*;
use uavplan_mission::{
    AfterTarget, Event, Obstacle, Position, SamRisk, SamSite, Scenario, Target, TextPosition,
    TimeWindow, TimedEvent, UncertaintyRegion, Vehicle, World,
};

/// The example of `docs/scenario-format.md`: the contract of the format.
const DOCUMENTED_EXAMPLE: &str = r#"(
  name: "example",
  world: (min: (0.0, 0.0), max: (100.0, 100.0)),
  vehicles: [(id: 1, position: (10.0, 5.0), speed: 0.25)],
  targets: [(id: 1, position: (50.0, 80.0), value: 100.0)],
  obstacles: [(id: 1, vertices: [(20.0, 20.0), (30.0, 20.0), (30.0, 30.0), (20.0, 30.0)])],
  events: [
    (time: 12.0, event: VehicleLost(1)),
    (time: 30.0, event: PopUpTarget((id: 14, position: (70.0, 60.0), value: 100.0))),
    (time: 40.0, event: VehicleMoved(id: 1, position: (12.0, 9.0))),
  ],
)
"#;

#[test]
fn documented_example_parses() {
    let scenario: Scenario = ron::from_str(DOCUMENTED_EXAMPLE).unwrap();
    let expected = Scenario {
        name: "example".into(),
        world: World {
            min: Position(0.0, 0.0),
            max: Position(100.0, 100.0),
        },
        vehicles: vec![Vehicle::new(1, Position(10.0, 5.0), 0.25)],
        targets: vec![Target::new(1, Position(50.0, 80.0), 100.0)],
        obstacles: vec![Obstacle {
            id: 1,
            vertices: vec![
                Position(20.0, 20.0),
                Position(30.0, 20.0),
                Position(30.0, 30.0),
                Position(20.0, 30.0),
            ],
        }],
        sam_sites: vec![],
        uncertainty_regions: vec![],
        events: vec![
            TimedEvent {
                time: 12.0,
                event: Event::VehicleLost(1),
            },
            TimedEvent {
                time: 30.0,
                event: Event::PopUpTarget(Target::new(14, Position(70.0, 60.0), 100.0)),
            },
            TimedEvent {
                time: 40.0,
                event: Event::VehicleMoved {
                    id: 1,
                    position: Position(12.0, 9.0),
                },
            },
        ],
    };
    assert_eq!(scenario, expected);
    // It parses, but it moves vehicle 1 after losing it, which validation reports.
    let error = Scenario::from_ron_str(DOCUMENTED_EXAMPLE, "example.ron").unwrap_err();
    assert_eq!(
        error.to_string(),
        "example.ron:10:5: event 2 at t=40: vehicle 1 is not in the scenario at that time"
    );
    // Losing another vehicle instead makes it valid.
    let valid = DOCUMENTED_EXAMPLE
        .replace(
            "speed: 0.25)]",
            "speed: 0.25), (id: 2, position: (90.0, 5.0), speed: 0.25)]",
        )
        .replace("VehicleLost(1)", "VehicleLost(2)");
    Scenario::from_ron_str(&valid, "example.ron").unwrap();
}

#[test]
fn documented_example_in_json() {
    let from_ron: Scenario = ron::from_str(DOCUMENTED_EXAMPLE).unwrap();
    let json = from_ron.to_json_string().unwrap();
    assert!(
        json.contains(r#""position": ["#),
        "positions are JSON arrays: {json}"
    );
    assert!(json.contains(r#""VehicleMoved": {"#), "{json}");
    assert!(json.contains(r#""VehicleLost": 1"#), "{json}");
    let from_json: Scenario = serde_json::from_str(&json).unwrap();
    assert_eq!(from_json, from_ron);
}

#[test]
fn omitted_obstacles_and_events_default_to_empty() {
    let text =
        r#"(name: "n", world: (min: (0.0, 0.0), max: (1.0, 1.0)), vehicles: [], targets: [])"#;
    let scenario = Scenario::from_ron_str(text, "n.ron").unwrap();
    assert!(scenario.obstacles.is_empty() && scenario.events.is_empty());
}

#[test]
fn whole_numbers_may_omit_the_decimal_point() {
    let text = r#"(name: "n", world: (min: (0, 0), max: (10, 10)), vehicles: [(id: 1, position: (1, 2), speed: 1)], targets: [])"#;
    let scenario = Scenario::from_ron_str(text, "n.ron").unwrap();
    assert_eq!(scenario.vehicles[0].position, Position(1.0, 2.0));
    let json = r#"{"name": "n", "world": {"min": [0, 0], "max": [10, 10]}, "vehicles": [{"id": 1, "position": [1, 2], "speed": 1}], "targets": []}"#;
    assert_eq!(Scenario::from_json_str(json, "n.json").unwrap(), scenario);
}

fn position() -> impl Strategy<Value = Position> {
    (any::<f64>(), any::<f64>())
        .prop_filter("finite", |(x, y)| x.is_finite() && y.is_finite())
        .prop_map(|(x, y)| Position(x, y))
}

fn target() -> impl Strategy<Value = Target> {
    (
        any::<u32>(),
        position(),
        any::<f64>().prop_filter("finite", |v| v.is_finite()),
    )
        .prop_map(|(id, position, value)| Target::new(id, position, value))
        .prop_flat_map(|target| {
            (
                Just(target),
                prop::collection::vec("[a-z]{1,6}", 0..3),
                prop::option::of((0.0..1e4f64, 0.0..1e4f64)),
                prop::collection::vec((any::<u32>(), 0.0..1e3f64), 0..3),
            )
        })
        .prop_map(|(mut target, kinds, window, after)| {
            target.kinds = kinds;
            target.window = window.map(|(open, close)| TimeWindow { open, close });
            target.after = after
                .into_iter()
                .map(|(target, gap)| AfterTarget { target, gap })
                .collect();
            target
        })
}

fn sam_site() -> impl Strategy<Value = SamSite> {
    (
        any::<u32>(),
        position(),
        0.0..1e3f64,
        prop::option::of(0.0..10.0f64),
    )
        .prop_map(|(id, position, radius, sigma)| SamSite {
            id,
            position,
            radius,
            risk: sigma.map_or(SamRisk::NoFly, |sigma| SamRisk::Risk { sigma }),
        })
}

fn uncertainty_region() -> impl Strategy<Value = UncertaintyRegion> {
    (
        any::<u32>(),
        prop::collection::vec(position(), 0..6),
        0.0..10.0f64,
    )
        .prop_map(|(id, vertices, sigma)| UncertaintyRegion {
            id,
            vertices,
            sigma,
        })
}

fn obstacle() -> impl Strategy<Value = Obstacle> {
    (any::<u32>(), prop::collection::vec(position(), 0..6))
        .prop_map(|(id, vertices)| Obstacle { id, vertices })
}

fn event() -> impl Strategy<Value = Event> {
    prop_oneof![
        obstacle().prop_map(Event::PopUpObstacle),
        any::<u32>().prop_map(Event::RemoveObstacle),
        target().prop_map(Event::PopUpTarget),
        any::<u32>().prop_map(Event::RemoveTarget),
        any::<u32>().prop_map(Event::VehicleLost),
        (any::<u32>(), position()).prop_map(|(id, position)| Event::VehicleMoved { id, position }),
    ]
}

/// Random scenarios, not necessarily valid: the round trip is about the format only.
fn scenario() -> impl Strategy<Value = Scenario> {
    let vehicle = (
        any::<u32>(),
        position(),
        0.0..1e3f64,
        "[a-z]{1,6}",
        0.0..1e4f64,
    )
        .prop_map(|(id, position, speed, kind, available_at)| Vehicle {
            id,
            position,
            speed,
            kind,
            available_at,
        });
    let timed = (0.0..1e6f64, event()).prop_map(|(time, event)| TimedEvent { time, event });
    (
        any::<String>(),
        position(),
        position(),
        prop::collection::vec(vehicle, 0..4),
        prop::collection::vec(target(), 0..4),
        prop::collection::vec(obstacle(), 0..4),
        prop::collection::vec(timed, 0..6),
        prop::collection::vec(sam_site(), 0..3),
        prop::collection::vec(uncertainty_region(), 0..3),
    )
        .prop_map(
            |(name, min, max, vehicles, targets, obstacles, events, sam_sites, regions)| Scenario {
                name,
                world: World { min, max },
                vehicles,
                targets,
                obstacles,
                sam_sites,
                uncertainty_regions: regions,
                events,
            },
        )
}

/// Checks that the scanner finds exactly `len` elements of `field` in `text`, in order.
fn elements_are_found(
    text: &str,
    field: &str,
    len: usize,
    opening: char,
) -> Result<(), TestCaseError> {
    let lines: Vec<&str> = text.lines().collect();
    let mut previous: Option<TextPosition> = None;
    for k in 0..len {
        let found = TextPosition::of_element(text, field, k);
        let found = found.ok_or_else(|| TestCaseError::fail(format!("{field}[{k}] not found")))?;
        let at = lines[found.line - 1].chars().nth(found.column - 1);
        prop_assert_eq!(at, Some(opening), "{}[{}] at {}", field, k, found);
        prop_assert!(previous < Some(found));
        previous = Some(found);
    }
    prop_assert_eq!(TextPosition::of_element(text, field, len), None);
    Ok(())
}

proptest! {
    #[test]
    fn ron_round_trip(scenario in scenario()) {
        let text = scenario.to_ron_string().unwrap();
        let back: Scenario = ron::from_str(&text).unwrap();
        prop_assert_eq!(&back, &scenario);
        elements_are_found(&text, "vehicles", scenario.vehicles.len(), '(')?;
        elements_are_found(&text, "targets", scenario.targets.len(), '(')?;
        elements_are_found(&text, "obstacles", scenario.obstacles.len(), '(')?;
        elements_are_found(&text, "events", scenario.events.len(), '(')?;
        if !scenario.sam_sites.is_empty() {
            elements_are_found(&text, "sam_sites", scenario.sam_sites.len(), '(')?;
        }
        if !scenario.uncertainty_regions.is_empty() {
            let len = scenario.uncertainty_regions.len();
            elements_are_found(&text, "uncertainty_regions", len, '(')?;
        }
    }

    #[test]
    fn json_round_trip(scenario in scenario()) {
        let text = scenario.to_json_string().unwrap();
        let back: Scenario = serde_json::from_str(&text).unwrap();
        prop_assert_eq!(&back, &scenario);
        elements_are_found(&text, "vehicles", scenario.vehicles.len(), '{')?;
        elements_are_found(&text, "events", scenario.events.len(), '{')?;
    }
}

#[test]
fn unwrap_variant_newtypes_extension_is_accepted() {
    let text = DOCUMENTED_EXAMPLE.replace(
        "PopUpTarget((id: 14, position: (70.0, 60.0), value: 100.0))",
        "PopUpTarget(id: 14, position: (70.0, 60.0), value: 100.0)",
    );
    let text = format!("#![enable(unwrap_variant_newtypes)]\n{text}");
    let unwrapped: Scenario = ron::from_str(&text).unwrap();
    let plain: Scenario = ron::from_str(DOCUMENTED_EXAMPLE).unwrap();
    assert_eq!(unwrapped, plain);
    // The attribute line shifts the example's invalid event one line down.
    let error = Scenario::from_ron_str(&text, "x.ron").unwrap_err();
    assert_eq!(
        error.to_string(),
        "x.ron:11:5: event 2 at t=40: vehicle 1 is not in the scenario at that time"
    );
}
