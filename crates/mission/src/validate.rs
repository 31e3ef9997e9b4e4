//! Validation of a scenario: numbers, ids, obstacle polygons, positions against the world
//! and the obstacles, and the event timeline simulated against the live sets of ids.

use crate::locate::TextPosition;
use crate::scenario::{Event, Obstacle, Position, Scenario, Target, World};
use std::collections::BTreeMap;
use std::fmt;
use uavplan_geom::Polygon;

/// The part of a scenario that a [`Problem`] is about.
///
/// Indices are 0-based positions in the scenario's lists, as written in the file; they are
/// what locates the entity in the file's text when the id is duplicated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EntityRef {
    /// The `world` rectangle.
    World,
    /// An entry of `vehicles`.
    Vehicle {
        /// Its id.
        id: u32,
        /// Its position in the list.
        index: usize,
    },
    /// An entry of `targets`.
    Target {
        /// Its id.
        id: u32,
        /// Its position in the list.
        index: usize,
    },
    /// An entry of `obstacles`.
    Obstacle {
        /// Its id.
        id: u32,
        /// Its position in the list.
        index: usize,
    },
    /// An entry of `events`.
    Event {
        /// Its position in the list.
        index: usize,
        /// Its time, as written.
        time: f64,
    },
}

impl fmt::Display for EntityRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EntityRef::World => write!(f, "world"),
            EntityRef::Vehicle { id, .. } => write!(f, "vehicle {id}"),
            EntityRef::Target { id, .. } => write!(f, "target {id}"),
            EntityRef::Obstacle { id, .. } => write!(f, "obstacle {id}"),
            EntityRef::Event { index, time } => write!(f, "event {index} at t={time}"),
        }
    }
}

/// One thing wrong with a scenario.
///
/// Displays as `entity: message`, for example
/// `obstacle 3: edges 0 and 2 intersect: the polygon is not simple`.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// What is at fault.
    pub entity: EntityRef,
    /// What is wrong with it, as a sentence fragment without the entity.
    pub message: String,
    /// Where the entity is written, when the scenario was read from text (filled in by the
    /// loaders; [`Scenario::validate`] leaves it `None`).
    pub location: Option<TextPosition>,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.entity, self.message)
    }
}

impl Scenario {
    /// Checks everything that `docs/scenario-format.md` lists under "Validation" and returns
    /// every problem found, in the order world, vehicles, targets, obstacles, events.
    pub fn validate(&self) -> Result<(), Vec<Problem>> {
        let problems = Checker::default().run(self);
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems)
        }
    }
}

/// The obstacles alive at some moment, by id; `None` for one whose polygon is invalid (its id
/// is live, but it takes no part in position checks).
type LiveObstacles = BTreeMap<u32, Option<Polygon>>;

#[derive(Default)]
struct Checker {
    problems: Vec<Problem>,
}

impl Checker {
    fn report(&mut self, entity: EntityRef, message: impl Into<String>) {
        self.problems.push(Problem {
            entity,
            message: message.into(),
            location: None,
        });
    }

    fn run(mut self, scenario: &Scenario) -> Vec<Problem> {
        let world = self.check_world(&scenario.world);

        // Obstacle polygons are needed by the vehicle and target checks, but their problems
        // are reported after them, in file order.
        let (polygons, mut polygon_problems): (Vec<Option<Polygon>>, Vec<Vec<Problem>>) = scenario
            .obstacles
            .iter()
            .enumerate()
            .map(|(index, obstacle)| {
                let entity = EntityRef::Obstacle {
                    id: obstacle.id,
                    index,
                };
                let mut checker = Checker::default();
                let polygon = checker.check_obstacle(entity, "", obstacle, world);
                (polygon, checker.problems)
            })
            .unzip();
        let mut live_obstacles = LiveObstacles::new();
        for (obstacle, polygon) in scenario.obstacles.iter().zip(polygons) {
            live_obstacles.entry(obstacle.id).or_insert(polygon);
        }

        let mut live_vehicles = BTreeMap::new();
        let mut first_index = BTreeMap::new();
        for (index, vehicle) in scenario.vehicles.iter().enumerate() {
            let entity = EntityRef::Vehicle {
                id: vehicle.id,
                index,
            };
            self.check_duplicate(entity, "vehicle", &mut first_index, vehicle.id, index);
            self.check_position(entity, "", vehicle.position, world, &live_obstacles);
            if !(vehicle.speed.is_finite() && vehicle.speed > 0.0) {
                let speed = vehicle.speed;
                self.report(
                    entity,
                    format!("speed must be finite and > 0, not {speed:?}"),
                );
            }
            live_vehicles.entry(vehicle.id).or_insert(vehicle.position);
        }

        let mut live_targets = BTreeMap::new();
        let mut first_index = BTreeMap::new();
        for (index, target) in scenario.targets.iter().enumerate() {
            let entity = EntityRef::Target {
                id: target.id,
                index,
            };
            self.check_duplicate(entity, "target", &mut first_index, target.id, index);
            self.check_target(entity, "", target, world, &live_obstacles);
            live_targets.entry(target.id).or_insert(target.position);
        }

        let mut first_index = BTreeMap::new();
        for (index, obstacle) in scenario.obstacles.iter().enumerate() {
            let entity = EntityRef::Obstacle {
                id: obstacle.id,
                index,
            };
            self.check_duplicate(entity, "obstacle", &mut first_index, obstacle.id, index);
            self.problems.append(&mut polygon_problems[index]);
        }

        let mut timeline = Timeline {
            world,
            vehicles: live_vehicles,
            targets: live_targets,
            obstacles: live_obstacles,
        };
        let mut previous: Option<(usize, f64)> = None;
        let mut order_reported = false;
        for (index, timed) in scenario.events.iter().enumerate() {
            let time = timed.time;
            let entity = EntityRef::Event { index, time };
            if !(time.is_finite() && time >= 0.0) {
                self.report(
                    entity,
                    format!("time must be finite and >= 0, not {time:?}"),
                );
            } else {
                if let Some((previous_index, previous_time)) = previous
                    && time < previous_time
                    && !order_reported
                {
                    self.report(
                        entity,
                        format!(
                            "comes after event {previous_index} at t={previous_time}: \
                             events must be in non-decreasing time order"
                        ),
                    );
                    order_reported = true;
                }
                previous = Some((index, time));
            }
            self.apply_event(entity, &timed.event, &mut timeline);
        }
        self.problems
    }

    /// Checks the world rectangle; returns it when it is usable for containment checks.
    fn check_world(&mut self, world: &World) -> Option<World> {
        let mut usable = true;
        for (name, corner) in [("min", world.min), ("max", world.max)] {
            if !corner.is_finite() {
                self.report(EntityRef::World, format!("{name} {corner} is not finite"));
                usable = false;
            }
        }
        if usable && !(world.min.0 < world.max.0 && world.min.1 < world.max.1) {
            self.report(
                EntityRef::World,
                format!(
                    "min {} must be below and to the left of max {}",
                    world.min, world.max
                ),
            );
            usable = false;
        }
        usable.then_some(*world)
    }

    /// Reports `id` at `index` if an earlier entry of the same list has it.
    fn check_duplicate(
        &mut self,
        entity: EntityRef,
        kind: &str,
        first_index: &mut BTreeMap<u32, usize>,
        id: u32,
        index: usize,
    ) {
        match first_index.get(&id) {
            Some(&first) => self.report(
                entity,
                format!("duplicate id: the {kind} at index {first} has id {id} too"),
            ),
            None => {
                first_index.insert(id, index);
            }
        }
    }

    /// Checks that `position` is finite, inside the world (closed) and not strictly inside
    /// any live obstacle. `prefix` names the inner entity when `entity` is an event.
    fn check_position(
        &mut self,
        entity: EntityRef,
        prefix: &str,
        position: Position,
        world: Option<World>,
        obstacles: &LiveObstacles,
    ) {
        if !position.is_finite() {
            self.report(entity, format!("{prefix}position {position} is not finite"));
            return;
        }
        if let Some(world) = world
            && !world.contains(position)
        {
            self.report(
                entity,
                format!(
                    "{prefix}position {position} is outside the world {}-{}",
                    world.min, world.max
                ),
            );
            return;
        }
        let point = position.point();
        let inside: Vec<String> = obstacles
            .iter()
            .filter(|(_, polygon)| polygon.as_ref().is_some_and(|p| p.contains_strictly(point)))
            .map(|(id, _)| id.to_string())
            .collect();
        match inside.len() {
            0 => {}
            1 => self.report(
                entity,
                format!(
                    "{prefix}position {position} is inside obstacle {}",
                    inside[0]
                ),
            ),
            _ => self.report(
                entity,
                format!(
                    "{prefix}position {position} is inside obstacles {}",
                    inside.join(", ")
                ),
            ),
        }
    }

    fn check_target(
        &mut self,
        entity: EntityRef,
        prefix: &str,
        target: &Target,
        world: Option<World>,
        obstacles: &LiveObstacles,
    ) {
        self.check_position(entity, prefix, target.position, world, obstacles);
        if !(target.value.is_finite() && target.value >= 0.0) {
            let value = target.value;
            self.report(
                entity,
                format!("{prefix}value must be finite and >= 0, not {value:?}"),
            );
        }
    }

    /// Validates the polygon of `obstacle` and that its vertices lie in the world; returns
    /// the polygon when it is valid.
    fn check_obstacle(
        &mut self,
        entity: EntityRef,
        prefix: &str,
        obstacle: &Obstacle,
        world: Option<World>,
    ) -> Option<Polygon> {
        let points = obstacle.vertices.iter().map(Position::point).collect();
        let polygon = match Polygon::new(points) {
            Ok(polygon) => polygon,
            Err(error) => {
                self.report(entity, format!("{prefix}{error}"));
                return None;
            }
        };
        if let Some(world) = world {
            for (k, &vertex) in obstacle.vertices.iter().enumerate() {
                if !world.contains(vertex) {
                    self.report(
                        entity,
                        format!(
                            "{prefix}vertex {k} {vertex} is outside the world {}-{}",
                            world.min, world.max
                        ),
                    );
                }
            }
        }
        Some(polygon)
    }

    /// Applies one event to the live sets, reporting what is wrong with it.
    fn apply_event(&mut self, entity: EntityRef, event: &Event, timeline: &mut Timeline) {
        let not_live =
            |kind: &str, id: u32| format!("{kind} {id} is not in the scenario at that time");
        let already_live =
            |kind: &str, id: u32| format!("{kind} {id} is already in the scenario at that time");
        match event {
            Event::PopUpObstacle(obstacle) => {
                let id = obstacle.id;
                let duplicate = timeline.obstacles.contains_key(&id);
                if duplicate {
                    self.report(entity, already_live("obstacle", id));
                }
                let prefix = format!("obstacle {id}: ");
                let polygon = self.check_obstacle(entity, &prefix, obstacle, timeline.world);
                if let Some(polygon) = &polygon {
                    let covered = timeline
                        .vehicles
                        .iter()
                        .map(|(id, p)| ("vehicle", id, p))
                        .chain(timeline.targets.iter().map(|(id, p)| ("target", id, p)));
                    for (kind, covered_id, position) in covered {
                        if position.is_finite() && polygon.contains_strictly(position.point()) {
                            self.report(
                                entity,
                                format!("{prefix}covers {kind} {covered_id} at {position}"),
                            );
                        }
                    }
                }
                if !duplicate {
                    timeline.obstacles.insert(id, polygon);
                }
            }
            Event::RemoveObstacle(id) => {
                if timeline.obstacles.remove(id).is_none() {
                    self.report(entity, not_live("obstacle", *id));
                }
            }
            Event::PopUpTarget(target) => {
                let id = target.id;
                let duplicate = timeline.targets.contains_key(&id);
                if duplicate {
                    self.report(entity, already_live("target", id));
                }
                let prefix = format!("target {id}: ");
                self.check_target(entity, &prefix, target, timeline.world, &timeline.obstacles);
                if !duplicate {
                    timeline.targets.insert(id, target.position);
                }
            }
            Event::RemoveTarget(id) => {
                if timeline.targets.remove(id).is_none() {
                    self.report(entity, not_live("target", *id));
                }
            }
            Event::VehicleLost(id) => {
                if timeline.vehicles.remove(id).is_none() {
                    self.report(entity, not_live("vehicle", *id));
                }
            }
            Event::VehicleMoved { id, position } => {
                let prefix = format!("vehicle {id}: ");
                match timeline.vehicles.get_mut(id) {
                    Some(live) => *live = *position,
                    None => self.report(entity, not_live("vehicle", *id)),
                }
                self.check_position(
                    entity,
                    &prefix,
                    *position,
                    timeline.world,
                    &timeline.obstacles,
                );
            }
        }
    }
}

/// The live sets of ids while the events are simulated in order.
struct Timeline {
    world: Option<World>,
    vehicles: BTreeMap<u32, Position>,
    targets: BTreeMap<u32, Position>,
    obstacles: LiveObstacles,
}

#[cfg(test)]
mod tests {
    use crate::Scenario;

    /// A valid scenario to edit: world 0..100, vehicle 1 at (10, 5), targets 1 and 2,
    /// obstacle 1 the square 20..30.
    const BASE: &str = r#"(
        name: "base",
        world: (min: (0.0, 0.0), max: (100.0, 100.0)),
        vehicles: [(id: 1, position: (10.0, 5.0), speed: 0.25)],
        targets: [(id: 1, position: (50.0, 80.0), value: 100.0), (id: 2, position: (60.0, 80.0), value: 100.0)],
        obstacles: [(id: 1, vertices: [(20.0, 20.0), (30.0, 20.0), (30.0, 30.0), (20.0, 30.0)])],
        events: [],
    )"#;

    /// Validates `BASE` with the field `field` replaced by `value`, and checks that the
    /// problems, one per line as `entity: message`, are exactly `expected` (empty: valid).
    fn check_field(field: &str, value: &str, expected: &str) {
        let start = BASE.find(&format!("{field}: ")).expect("field in BASE");
        let end = start + BASE[start..].find(",\n").expect("end of field");
        let text = format!("{}{field}: {value}{}", &BASE[..start], &BASE[end..]);
        check(&text, expected);
    }

    /// Validates `text` and checks that the problems are exactly `expected`.
    fn check(text: &str, expected: &str) {
        let scenario: Scenario = ron::from_str(text).expect("test scenario parses");
        let found = match scenario.validate() {
            Ok(()) => String::new(),
            Err(problems) => problems
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join("\n"),
        };
        assert_eq!(found, expected.trim(), "in scenario {text}");
    }

    #[test]
    fn base_is_valid() {
        check(BASE, "");
    }

    #[test]
    fn world() {
        check_field(
            "world",
            "(min: (0.0, 0.0), max: (100.0, 0.0))",
            "world: min (0.0, 0.0) must be below and to the left of max (100.0, 0.0)",
        );
        check_field(
            "world",
            "(min: (0.0, NaN), max: (100.0, inf))",
            "world: min (0.0, NaN) is not finite\nworld: max (100.0, inf) is not finite",
        );
        // With no usable world, nothing is outside it.
        check_field(
            "world",
            "(min: (100.0, 100.0), max: (0.0, 0.0))",
            "world: min (100.0, 100.0) must be below and to the left of max (0.0, 0.0)",
        );
    }

    #[test]
    fn vehicles() {
        check_field(
            "vehicles",
            "[(id: 1, position: (10.0, 5.0), speed: 0.0)]",
            "vehicle 1: speed must be finite and > 0, not 0.0",
        );
        check_field(
            "vehicles",
            "[(id: 1, position: (10.0, 5.0), speed: inf)]",
            "vehicle 1: speed must be finite and > 0, not inf",
        );
        check_field(
            "vehicles",
            "[(id: 1, position: (10.0, -5.0), speed: 1.0)]",
            "vehicle 1: position (10.0, -5.0) is outside the world (0.0, 0.0)-(100.0, 100.0)",
        );
        check_field(
            "vehicles",
            "[(id: 1, position: (NaN, 5.0), speed: 1.0)]",
            "vehicle 1: position (NaN, 5.0) is not finite",
        );
        check_field(
            "vehicles",
            "[(id: 1, position: (25.0, 25.0), speed: 1.0)]",
            "vehicle 1: position (25.0, 25.0) is inside obstacle 1",
        );
        check_field(
            "vehicles",
            "[(id: 7, position: (1.0, 1.0), speed: 1.0), (id: 7, position: (2.0, 1.0), speed: 1.0)]",
            "vehicle 7: duplicate id: the vehicle at index 0 has id 7 too",
        );
    }

    #[test]
    fn boundaries_are_allowed() {
        // On the world's border, on an obstacle's edge and at its corner.
        check_field(
            "vehicles",
            "[(id: 1, position: (0.0, 100.0), speed: 1.0), (id: 2, position: (25.0, 20.0), speed: 1.0), (id: 3, position: (30.0, 30.0), speed: 1.0)]",
            "",
        );
        check_field(
            "obstacles",
            "[(id: 1, vertices: [(0.0, 0.0), (100.0, 0.0), (0.0, 3.0)])]",
            "",
        );
    }

    #[test]
    fn targets() {
        check_field(
            "targets",
            "[(id: 1, position: (50.0, 80.0), value: -1.0)]",
            "target 1: value must be finite and >= 0, not -1.0",
        );
        check_field(
            "targets",
            "[(id: 1, position: (50.0, 80.0), value: 0.0)]",
            "",
        );
        check_field(
            "targets",
            "[(id: 1, position: (50.0, 80.0), value: NaN)]",
            "target 1: value must be finite and >= 0, not NaN",
        );
        check_field(
            "targets",
            "[(id: 2, position: (150.0, 80.0), value: 1.0)]",
            "target 2: position (150.0, 80.0) is outside the world (0.0, 0.0)-(100.0, 100.0)",
        );
        check_field(
            "targets",
            "[(id: 2, position: (21.0, 29.0), value: 1.0)]",
            "target 2: position (21.0, 29.0) is inside obstacle 1",
        );
        check_field(
            "targets",
            "[(id: 2, position: (1.0, 1.0), value: 1.0), (id: 3, position: (1.0, 2.0), value: 1.0), (id: 2, position: (1.0, 3.0), value: 1.0)]",
            "target 2: duplicate id: the target at index 0 has id 2 too",
        );
    }

    #[test]
    fn obstacles() {
        check_field(
            "obstacles",
            "[(id: 3, vertices: [(20.0, 20.0), (30.0, 30.0), (30.0, 20.0), (20.0, 30.0)])]",
            "obstacle 3: edges 0 and 2 intersect: the polygon is not simple",
        );
        check_field(
            "obstacles",
            "[(id: 3, vertices: [(20.0, 20.0), (30.0, 20.0)])]",
            "obstacle 3: a polygon needs at least 3 vertices, this one has 2",
        );
        check_field(
            "obstacles",
            "[(id: 3, vertices: [(20.0, 20.0), (30.0, 20.0), (30.0, 20.0), (20.0, 30.0)])]",
            "obstacle 3: vertices 1 and 2 coincide, leaving an edge of zero length",
        );
        check_field(
            "obstacles",
            "[(id: 3, vertices: [(20.0, 20.0), (30.0, 30.0), (40.0, 40.0)])]",
            "obstacle 3: the polygon has zero area: all its vertices lie on one line",
        );
        check_field(
            "obstacles",
            "[(id: 3, vertices: [(20.0, 20.0), (inf, 30.0), (40.0, 40.0)])]",
            "obstacle 3: vertex 1 has a non-finite coordinate (inf, 30)",
        );
        check_field(
            "obstacles",
            "[(id: 3, vertices: [(90.0, 90.0), (110.0, 90.0), (110.0, 110.0), (90.0, 100.0)])]",
            "obstacle 3: vertex 1 (110.0, 90.0) is outside the world (0.0, 0.0)-(100.0, 100.0)\n\
             obstacle 3: vertex 2 (110.0, 110.0) is outside the world (0.0, 0.0)-(100.0, 100.0)",
        );
        check_field(
            "obstacles",
            "[(id: 3, vertices: [(40.0, 40.0), (45.0, 40.0), (45.0, 45.0)]), (id: 3, vertices: [(60.0, 40.0), (65.0, 40.0), (65.0, 45.0)])]",
            "obstacle 3: duplicate id: the obstacle at index 0 has id 3 too",
        );
        // Overlapping and touching obstacles are fine; a vehicle inside both is reported once.
        check_field(
            "obstacles",
            "[(id: 4, vertices: [(0.0, 0.0), (20.0, 0.0), (20.0, 20.0), (0.0, 20.0)]), (id: 5, vertices: [(5.0, 0.0), (40.0, 0.0), (5.0, 10.0)]), (id: 6, vertices: [(20.0, 20.0), (30.0, 20.0), (30.0, 30.0)])]",
            "vehicle 1: position (10.0, 5.0) is inside obstacles 4, 5",
        );
    }

    #[test]
    fn every_problem_is_reported() {
        check_field(
            "vehicles",
            "[(id: 1, position: (25.0, 25.0), speed: -1.0), (id: 1, position: (-1.0, 5.0), speed: 1.0)]",
            "vehicle 1: position (25.0, 25.0) is inside obstacle 1\n\
             vehicle 1: speed must be finite and > 0, not -1.0\n\
             vehicle 1: duplicate id: the vehicle at index 0 has id 1 too\n\
             vehicle 1: position (-1.0, 5.0) is outside the world (0.0, 0.0)-(100.0, 100.0)",
        );
    }

    /// Checks `BASE` with these events.
    fn check_events(events: &str, expected: &str) {
        check_field("events", events, expected);
    }

    #[test]
    fn event_times() {
        check_events(
            "[(time: -1.0, event: VehicleLost(1))]",
            "event 0 at t=-1: time must be finite and >= 0, not -1.0",
        );
        check_events(
            "[(time: NaN, event: VehicleLost(1))]",
            "event 0 at t=NaN: time must be finite and >= 0, not NaN",
        );
        // Equal times are in order; only the first event out of order is named.
        check_events(
            "[(time: 5.0, event: RemoveTarget(1)), (time: 5.0, event: RemoveTarget(2)), (time: 3.0, event: PopUpTarget((id: 1, position: (1.0, 1.0), value: 1.0))), (time: 1.0, event: VehicleLost(1))]",
            "event 2 at t=3: comes after event 1 at t=5: events must be in non-decreasing time order",
        );
    }

    #[test]
    fn events_refer_to_live_ids() {
        check_events(
            "[(time: 1.0, event: RemoveTarget(9))]",
            "event 0 at t=1: target 9 is not in the scenario at that time",
        );
        check_events(
            "[(time: 1.0, event: RemoveObstacle(2))]",
            "event 0 at t=1: obstacle 2 is not in the scenario at that time",
        );
        check_events(
            "[(time: 1.0, event: VehicleLost(1)), (time: 2.0, event: VehicleLost(1))]",
            "event 1 at t=2: vehicle 1 is not in the scenario at that time",
        );
        check_events(
            "[(time: 1.0, event: VehicleLost(1)), (time: 2.0, event: VehicleMoved(id: 1, position: (1.0, 1.0)))]",
            "event 1 at t=2: vehicle 1 is not in the scenario at that time",
        );
        check_events(
            "[(time: 1.0, event: PopUpTarget((id: 2, position: (1.0, 1.0), value: 1.0)))]",
            "event 0 at t=1: target 2 is already in the scenario at that time",
        );
        check_events(
            "[(time: 1.0, event: PopUpObstacle((id: 1, vertices: [(40.0, 40.0), (45.0, 40.0), (45.0, 45.0)])))]",
            "event 0 at t=1: obstacle 1 is already in the scenario at that time",
        );
    }

    #[test]
    fn removed_ids_may_come_back() {
        // A moved target is a removal plus a pop-up, here under the same id.
        check_events(
            "[(time: 1.0, event: RemoveTarget(1)), (time: 1.0, event: PopUpTarget((id: 1, position: (55.0, 85.0), value: 100.0))), (time: 2.0, event: RemoveObstacle(1)), (time: 3.0, event: PopUpObstacle((id: 1, vertices: [(40.0, 40.0), (45.0, 40.0), (45.0, 45.0)])))]",
            "",
        );
    }

    #[test]
    fn event_positions() {
        check_events(
            "[(time: 1.0, event: PopUpTarget((id: 3, position: (25.0, 25.0), value: -2.0)))]",
            "event 0 at t=1: target 3: position (25.0, 25.0) is inside obstacle 1\n\
             event 0 at t=1: target 3: value must be finite and >= 0, not -2.0",
        );
        check_events(
            "[(time: 1.0, event: VehicleMoved(id: 1, position: (101.0, 5.0)))]",
            "event 0 at t=1: vehicle 1: position (101.0, 5.0) is outside the world (0.0, 0.0)-(100.0, 100.0)",
        );
        // Against the obstacles live at that time: inside obstacle 1 only once it is back.
        check_events(
            "[(time: 1.0, event: RemoveObstacle(1)), (time: 2.0, event: VehicleMoved(id: 1, position: (25.0, 25.0))), (time: 3.0, event: VehicleMoved(id: 1, position: (10.0, 5.0))), (time: 4.0, event: PopUpObstacle((id: 1, vertices: [(20.0, 20.0), (30.0, 20.0), (30.0, 30.0), (20.0, 30.0)]))), (time: 5.0, event: VehicleMoved(id: 1, position: (25.0, 25.0)))]",
            "event 4 at t=5: vehicle 1: position (25.0, 25.0) is inside obstacle 1",
        );
    }

    #[test]
    fn popped_up_obstacles() {
        check_events(
            "[(time: 1.0, event: PopUpObstacle((id: 2, vertices: [(40.0, 70.0), (70.0, 70.0), (70.0, 90.0), (40.0, 90.0)])))]",
            "event 0 at t=1: obstacle 2: covers target 1 at (50.0, 80.0)\n\
             event 0 at t=1: obstacle 2: covers target 2 at (60.0, 80.0)",
        );
        check_events(
            "[(time: 1.0, event: PopUpObstacle((id: 2, vertices: [(0.0, 0.0), (20.0, 0.0), (0.0, 20.0)])))]",
            "event 0 at t=1: obstacle 2: covers vehicle 1 at (10.0, 5.0)",
        );
        // A removed target is not covered.
        check_events(
            "[(time: 1.0, event: RemoveTarget(1)), (time: 1.0, event: RemoveTarget(2)), (time: 2.0, event: PopUpObstacle((id: 2, vertices: [(40.0, 70.0), (70.0, 70.0), (70.0, 90.0), (40.0, 90.0)])))]",
            "",
        );
        check_events(
            "[(time: 1.0, event: PopUpObstacle((id: 2, vertices: [(40.0, 40.0), (50.0, 50.0), (50.0, 40.0), (40.0, 50.0)])))]",
            "event 0 at t=1: obstacle 2: edges 0 and 2 intersect: the polygon is not simple",
        );
        check_events(
            "[(time: 1.0, event: PopUpObstacle((id: 2, vertices: [(90.0, 40.0), (120.0, 40.0), (90.0, 50.0)])))]",
            "event 0 at t=1: obstacle 2: vertex 1 (120.0, 40.0) is outside the world (0.0, 0.0)-(100.0, 100.0)",
        );
        // A popped-up obstacle blocks later pop-ups.
        check_events(
            "[(time: 1.0, event: PopUpObstacle((id: 2, vertices: [(40.0, 40.0), (50.0, 40.0), (50.0, 50.0), (40.0, 50.0)]))), (time: 2.0, event: PopUpTarget((id: 3, position: (45.0, 45.0), value: 1.0)))]",
            "event 1 at t=2: target 3: position (45.0, 45.0) is inside obstacle 2",
        );
    }
}
