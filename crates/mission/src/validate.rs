//! Validation of a scenario: numbers, ids, obstacle polygons, positions against the world
//! and the obstacles, and the event timeline simulated against the live sets of ids.

use crate::locate::TextPosition;
use crate::scenario::{Event, Position, SamRisk, SamSite, Scenario, Target, World};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use uavplan_geom::{Polygon, ShortNumber};

/// How far from the origin a coordinate may be, in metres ([`uavplan_geom::MAX_COORDINATE`],
/// which says why). The world's corners and the polygons' vertices are held to this bound, and
/// every position must lie in the world.
pub const MAX_COORDINATE: f64 = uavplan_geom::MAX_COORDINATE;

/// The problem of `what` (a named point) beyond [`MAX_COORDINATE`].
pub(crate) fn too_far_out(what: impl fmt::Display) -> String {
    format!("{what} is too far out: coordinates must be within +-1e9 (a million kilometres)")
}

pub(crate) use uavplan_geom::is_within_coordinate_range;

/// The latest time a scenario may state, in seconds: an event's time, a vehicle's
/// `available_at`, a window's ends, a gap after a target. Some 31,700 years, far beyond any
/// mission, so that the times a mission reports stay numbers of a few digits (a time of
/// 1e300 would print as 301 of them).
pub const MAX_TIME: f64 = 1e12;

/// The least speed of a vehicle, in metres per second: a millimetre a second. With every
/// coordinate within [`MAX_COORDINATE`], such a vehicle crosses any world within some 3e12 s,
/// where a speed of 1e-300 would take 1e309 s, beyond any `f64`.
pub const MIN_SPEED: f64 = 1e-3;

/// Whether `time` is a time a scenario may state: finite, at least 0 and at most [`MAX_TIME`].
fn is_stated_time(time: f64) -> bool {
    (0.0..=MAX_TIME).contains(&time)
}

/// The part of a scenario that a [`ScenarioProblem`] is about.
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
    /// An entry of `sam_sites`.
    SamSite {
        /// Its id.
        id: u32,
        /// Its position in the list.
        index: usize,
    },
    /// An entry of `uncertainty_regions`.
    UncertaintyRegion {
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
            EntityRef::SamSite { id, .. } => write!(f, "SAM site {id}"),
            EntityRef::UncertaintyRegion { id, .. } => write!(f, "uncertainty region {id}"),
            EntityRef::Event { index, time } => {
                write!(f, "event {index} at t={}", Time(*time))
            }
        }
    }
}

/// One thing wrong with a scenario.
///
/// Displays as `entity: message`, for example
/// `obstacle 3: edges 0 and 2 intersect: the polygon is not simple`.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioProblem {
    /// What is at fault.
    pub entity: EntityRef,
    /// What is wrong with it, as a sentence fragment without the entity.
    pub message: String,
    /// Where the entity is written, when the scenario was read from text (filled in by the
    /// loaders; [`Scenario::validate`] leaves it `None`).
    pub location: Option<TextPosition>,
}

impl fmt::Display for ScenarioProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.entity, self.message)
    }
}

/// From this magnitude up, validation messages write a number with an exponent. Every bound
/// they state is at most this ([`uavplan_rhta::MAX_VALUE`], a target's value; coordinates
/// are held to 1e9), so a number this large is the absurd one at fault, and sixteen digits
/// of it (`5000000000000000.0`, as `{:?}` writes `5e15`) only hide its size.
const EXPONENT_FROM: f64 = 1e12;

/// Whether `x` is written with an exponent: from [`EXPONENT_FROM`] up, and below `1e-4` as
/// `{:?}` and [`ShortNumber`] do.
fn wants_exponent(x: f64) -> bool {
    x != 0.0 && x.is_finite() && !(1e-4..EXPONENT_FROM).contains(&x.abs())
}

/// A number as validation messages write it: as a scenario file does (`{:?}`: `10.0`,
/// `-0.25`, `NaN`, `inf`), with an exponent from [`EXPONENT_FROM`] up (`5e15`) and below
/// `1e-4` (`2.5e-7`). Either way the text reads back as the same number.
struct Number(f64);

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if wants_exponent(self.0) {
            fmt::LowerExp::fmt(&self.0, f)
        } else {
            fmt::Debug::fmt(&self.0, f)
        }
    }
}

/// A position as validation messages write it: `(10.0, 5.0)`, each coordinate a [`Number`]
/// (`(5e15, 0.0)`, where the position's own `Display` writes every digit).
struct Coordinates(Position);

impl fmt::Display for Coordinates {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {})", Number(self.0.0), Number(self.0.1))
    }
}

/// An event's time as its label writes it (`t=5`, `t=1.5`): a [`ShortNumber`], with the
/// exponent from [`EXPONENT_FROM`] up like [`Number`] (`t=5e15`).
struct Time(f64);

impl fmt::Display for Time {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if wants_exponent(self.0) {
            fmt::LowerExp::fmt(&self.0, f)
        } else {
            fmt::Display::fmt(&ShortNumber(self.0), f)
        }
    }
}

impl Scenario {
    /// Checks everything that `docs/scenario-format.md` lists under "Validation" and returns
    /// every problem found, unlocated, in the order world, vehicles, targets, obstacles, SAM
    /// sites, uncertainty regions, the targets' `after` constraints, events. The loaders
    /// locate them in the text and sort them by line and column.
    pub fn validate(&self) -> Result<(), Vec<ScenarioProblem>> {
        let problems = Checker::default().run(self);
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems)
        }
    }
}

/// The obstacles alive at some moment, by id, with what kind of entity each is
/// (`"obstacle"` or `"SAM site"`); `None` for one whose polygon is invalid (its id is live,
/// but it takes no part in position checks).
type LiveObstacles = BTreeMap<u32, (&'static str, Option<Polygon>)>;

#[derive(Default)]
struct Checker {
    problems: Vec<ScenarioProblem>,
    /// The kinds of the scenario's vehicles, for the targets' kinds.
    vehicle_kinds: BTreeSet<String>,
}

impl Checker {
    fn report(&mut self, entity: EntityRef, message: impl Into<String>) {
        self.problems.push(ScenarioProblem {
            entity,
            message: message.into(),
            location: None,
        });
    }

    fn run(mut self, scenario: &Scenario) -> Vec<ScenarioProblem> {
        let world = self.check_world(&scenario.world);

        // Obstacle polygons are needed by the vehicle and target checks, but their problems
        // are reported after them, in file order.
        let (polygons, mut polygon_problems): (Vec<Option<Polygon>>, Vec<Vec<ScenarioProblem>>) =
            scenario
                .obstacles
                .iter()
                .enumerate()
                .map(|(index, obstacle)| {
                    let entity = EntityRef::Obstacle {
                        id: obstacle.id,
                        index,
                    };
                    let mut checker = Checker::default();
                    let polygon = checker.check_polygon(entity, "", &obstacle.vertices, world);
                    (polygon, checker.problems)
                })
                .unzip();
        let mut live_obstacles = LiveObstacles::new();
        for (obstacle, polygon) in scenario.obstacles.iter().zip(polygons) {
            live_obstacles
                .entry(obstacle.id)
                .or_insert(("obstacle", polygon));
        }
        // No-fly SAM sites are obstacles to the planner, under their own ids. A site at fault
        // (a radius of 2e9, a centre outside the world; a no-fly site with an obstacle's id
        // is not among the live obstacles either) has no disc, like an obstacle whose
        // polygon is invalid: it is reported once, for its fault, not also for every vehicle
        // and target its disc would cover.
        let obstacle_ids: BTreeSet<u32> = live_obstacles.keys().copied().collect();
        let (discs, mut sam_problems): (Vec<Option<Polygon>>, Vec<Vec<ScenarioProblem>>) = scenario
            .sam_sites
            .iter()
            .enumerate()
            .map(|(index, site)| {
                let entity = EntityRef::SamSite { id: site.id, index };
                let mut checker = Checker::default();
                let disc = checker.check_sam_site(entity, site, world, &obstacle_ids);
                (disc, checker.problems)
            })
            .unzip();
        for (site, disc) in scenario.sam_sites.iter().zip(discs) {
            if site.is_no_fly() && !obstacle_ids.contains(&site.id) {
                live_obstacles.entry(site.id).or_insert(("SAM site", disc));
            }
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
            if !(vehicle.speed.is_finite() && vehicle.speed >= MIN_SPEED) {
                let speed = vehicle.speed;
                self.report(
                    entity,
                    format!(
                        "speed must be finite and >= {}, not {}",
                        Number(MIN_SPEED),
                        Number(speed)
                    ),
                );
            }
            if vehicle.kind.trim().is_empty() {
                self.report(entity, "kind must not be empty");
            }
            self.vehicle_kinds.insert(vehicle.kind.clone());
            if !is_stated_time(vehicle.available_at) {
                let time = vehicle.available_at;
                self.report(
                    entity,
                    format!(
                        "available_at must be finite, >= 0 and <= {}, not {}",
                        Number(MAX_TIME),
                        Number(time)
                    ),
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

        let mut first_index = BTreeMap::new();
        for (index, site) in scenario.sam_sites.iter().enumerate() {
            let entity = EntityRef::SamSite { id: site.id, index };
            self.check_duplicate(entity, "SAM site", &mut first_index, site.id, index);
            self.problems.append(&mut sam_problems[index]);
        }

        let mut first_index = BTreeMap::new();
        for (index, region) in scenario.uncertainty_regions.iter().enumerate() {
            let entity = EntityRef::UncertaintyRegion {
                id: region.id,
                index,
            };
            self.check_duplicate(
                entity,
                "uncertainty region",
                &mut first_index,
                region.id,
                index,
            );
            self.check_polygon(entity, "", &region.vertices, world);
            self.check_sigma(entity, region.sigma);
        }

        self.check_precedences(scenario);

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
            if !is_stated_time(time) {
                self.report(
                    entity,
                    format!(
                        "time must be finite, >= 0 and <= {}, not {}",
                        Number(MAX_TIME),
                        Number(time)
                    ),
                );
            } else {
                if let Some((previous_index, previous_time)) = previous
                    && time < previous_time
                    && !order_reported
                {
                    self.report(
                        entity,
                        format!(
                            "comes after event {previous_index} at t={}: \
                             events must be in non-decreasing time order",
                            Time(previous_time)
                        ),
                    );
                    order_reported = true;
                }
                previous = Some((index, time));
            }
            self.apply_event(entity, time, &timed.event, &mut timeline);
        }
        self.problems
    }

    /// Checks the world rectangle; returns it when it is usable for containment checks.
    fn check_world(&mut self, world: &World) -> Option<World> {
        let mut usable = true;
        for (name, corner) in [("min", world.min), ("max", world.max)] {
            if !corner.is_finite() {
                self.report(
                    EntityRef::World,
                    format!("{name} {} is not finite", Coordinates(corner)),
                );
                usable = false;
            } else if !is_within_coordinate_range(corner.0, corner.1) {
                // Still usable: what lies outside it is worth reporting too.
                self.report(
                    EntityRef::World,
                    too_far_out(format_args!("{name} {}", Coordinates(corner))),
                );
            }
        }
        if usable && !(world.min.0 < world.max.0 && world.min.1 < world.max.1) {
            self.report(
                EntityRef::World,
                format!(
                    "min {} must be below and to the left of max {}",
                    Coordinates(world.min),
                    Coordinates(world.max)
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
            self.report(
                entity,
                format!("{prefix}position {} is not finite", Coordinates(position)),
            );
            return;
        }
        if let Some(world) = world
            && !world.contains(position)
        {
            self.report(
                entity,
                format!(
                    "{prefix}position {} is outside the world {}-{}",
                    Coordinates(position),
                    Coordinates(world.min),
                    Coordinates(world.max)
                ),
            );
            return;
        }
        let point = position.point();
        let inside: Vec<(&str, u32)> = obstacles
            .iter()
            .filter(|(_, (_, polygon))| {
                polygon.as_ref().is_some_and(|p| p.contains_strictly(point))
            })
            .map(|(id, (kind, _))| (*kind, *id))
            .collect();
        let list = |items: &[(&str, u32)]| {
            items
                .iter()
                .map(|(kind, id)| format!("{kind} {id}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let what = match inside.as_slice() {
            [] => return,
            [_] => list(&inside),
            _ if inside.iter().all(|(kind, _)| *kind == "obstacle") => {
                let ids: Vec<String> = inside.iter().map(|(_, id)| id.to_string()).collect();
                format!("obstacles {}", ids.join(", "))
            }
            _ => list(&inside),
        };
        self.report(
            entity,
            format!(
                "{prefix}position {} is inside {what}",
                Coordinates(position)
            ),
        );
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
        if !(target.value.is_finite() && (0.0..=uavplan_rhta::MAX_VALUE).contains(&target.value)) {
            let (value, max) = (target.value, uavplan_rhta::MAX_VALUE);
            self.report(
                entity,
                format!(
                    "{prefix}value must be finite, >= 0 and <= {max:e}, not {}",
                    Number(value)
                ),
            );
        }
        if target.kinds.iter().any(|kind| kind.trim().is_empty()) {
            self.report(entity, format!("{prefix}kinds must not hold an empty name"));
        }
        // A kind no vehicle has is allowed (the target is then left out, with its reason),
        // but one that is a vehicle's kind but for its case is a slip.
        for kind in &target.kinds {
            if let Some(vehicles) = self
                .vehicle_kinds
                .iter()
                .find(|v| *v != kind && v.eq_ignore_ascii_case(kind))
                .filter(|_| !self.vehicle_kinds.contains(kind))
            {
                let message = format!(
                    "{prefix}kind {kind:?} is no vehicle's, but {vehicles:?} is: kinds are \
                     case-sensitive"
                );
                self.report(entity, message);
            }
        }
        if let Some(window) = target.window {
            let (open, close) = (window.open, window.close);
            if !(is_stated_time(open) && close.is_finite() && close <= MAX_TIME) {
                self.report(
                    entity,
                    format!(
                        "{prefix}window must be finite, open at >= 0 and close at <= {}, not \
                         {}..{}",
                        Number(MAX_TIME),
                        Number(open),
                        Number(close)
                    ),
                );
            } else if close < open {
                self.report(
                    entity,
                    format!(
                        "{prefix}window closes at {} before it opens at {}",
                        Number(close),
                        Number(open)
                    ),
                );
            }
        }
        for after in &target.after {
            if after.target == target.id {
                self.report(entity, format!("{prefix}cannot come after itself"));
            }
            if !is_stated_time(after.gap) {
                let gap = after.gap;
                self.report(
                    entity,
                    format!(
                        "{prefix}gap after target {} must be finite, >= 0 and <= {}, not {}",
                        after.target,
                        Number(MAX_TIME),
                        Number(gap)
                    ),
                );
            }
        }
    }

    /// Checks a SAM site's numbers and, for a no-fly site, that its id is not an obstacle's.
    /// Returns the polygon of its disc when its position and radius pass.
    fn check_sam_site(
        &mut self,
        entity: EntityRef,
        site: &SamSite,
        world: Option<World>,
        obstacle_ids: &BTreeSet<u32>,
    ) -> Option<Polygon> {
        let problems_before = self.problems.len();
        let no_obstacles = LiveObstacles::new();
        self.check_position(entity, "", site.position, world, &no_obstacles);
        let radius = site.radius;
        if !(radius.is_finite() && radius > 0.0) {
            self.report(
                entity,
                format!("radius must be finite and > 0, not {}", Number(radius)),
            );
        } else if radius > MAX_COORDINATE {
            // The disc's corners are coordinates too (see MAX_COORDINATE).
            self.report(
                entity,
                format!(
                    "radius must be at most 1e9 (a million kilometres), not {}",
                    Number(radius)
                ),
            );
        }
        let disc = (self.problems.len() == problems_before)
            .then(|| site.polygon().ok())
            .flatten();
        match site.risk {
            SamRisk::Risk { sigma } => self.check_sigma(entity, sigma),
            SamRisk::NoFly if obstacle_ids.contains(&site.id) => self.report(
                entity,
                format!(
                    "id {} is an obstacle's too: no-fly SAM sites and obstacles share one id space",
                    site.id
                ),
            ),
            SamRisk::NoFly => {}
        }
        disc
    }

    fn check_sigma(&mut self, entity: EntityRef, sigma: f64) {
        if !(sigma.is_finite() && (0.0..=crate::uncertainty::MAX_SIGMA).contains(&sigma)) {
            self.report(
                entity,
                format!(
                    "sigma must be finite and in [0, 0.57735] (1/sqrt(3): a uniform cost \
                     around the length stays >= 0), not {}",
                    Number(sigma)
                ),
            );
        }
    }

    /// Checks that every `after` names a target of the scenario (known at the start or popped
    /// up later) and that the precedences have no cycle.
    fn check_precedences(&mut self, scenario: &Scenario) {
        let popped_up = scenario.events.iter().filter_map(|e| match &e.event {
            Event::PopUpTarget(target) => Some(target),
            _ => None,
        });
        let mut precedences: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
        let all_targets: Vec<&Target> = scenario.targets.iter().chain(popped_up).collect();
        let known: BTreeSet<u32> = all_targets.iter().map(|t| t.id).collect();
        for (index, target) in scenario.targets.iter().enumerate() {
            let entity = EntityRef::Target {
                id: target.id,
                index,
            };
            for after in &target.after {
                if !known.contains(&after.target) {
                    self.report(
                        entity,
                        format!(
                            "comes after target {}, which the scenario never has",
                            after.target
                        ),
                    );
                }
            }
        }
        for target in &all_targets {
            let before = precedences.entry(target.id).or_default();
            before.extend(
                target
                    .after
                    .iter()
                    .map(|a| a.target)
                    .filter(|&id| id != target.id),
            );
        }
        if let Some(cycle) = find_cycle(&precedences) {
            let (index, id) = scenario
                .targets
                .iter()
                .enumerate()
                .find(|(_, t)| cycle.contains(&t.id))
                .map_or((0, cycle[0]), |(index, t)| (index, t.id));
            let names: Vec<String> = cycle.iter().map(u32::to_string).collect();
            self.report(
                EntityRef::Target { id, index },
                format!(
                    "the after constraints form a cycle through targets {}: none can go first",
                    names.join(", ")
                ),
            );
        }
        for (index, timed) in scenario.events.iter().enumerate() {
            let Event::PopUpTarget(target) = &timed.event else {
                continue;
            };
            let entity = EntityRef::Event {
                index,
                time: timed.time,
            };
            for after in target.after.iter().filter(|a| !known.contains(&a.target)) {
                self.report(
                    entity,
                    format!(
                        "target {}: comes after target {}, which the scenario never has",
                        target.id, after.target
                    ),
                );
            }
        }
    }

    /// Validates the polygon of an obstacle or region and that it meets the world; returns the
    /// polygon when it is valid.
    fn check_polygon(
        &mut self,
        entity: EntityRef,
        prefix: &str,
        vertices: &[Position],
        world: Option<World>,
    ) -> Option<Polygon> {
        let points = vertices.iter().map(Position::point).collect();
        let polygon = match Polygon::new(points) {
            Ok(polygon) => polygon,
            Err(error) => {
                self.report(entity, format!("{prefix}{error}"));
                return None;
            }
        };
        for (k, &vertex) in vertices.iter().enumerate() {
            if !is_within_coordinate_range(vertex.0, vertex.1) {
                self.report(
                    entity,
                    too_far_out(format_args!("{prefix}vertex {k} {}", Coordinates(vertex))),
                );
            }
        }
        // It may reach past the border (an obstacle then closes the border there), but not
        // lie wholly outside (its box does not meet the world): a mistake, not a part of it.
        if let Some(world) = world.filter(|w| !w.bounds().intersects(polygon.aabb())) {
            self.report(
                entity,
                format!(
                    "{prefix}lies wholly outside the world {}-{}",
                    Coordinates(world.min),
                    Coordinates(world.max)
                ),
            );
        }
        Some(polygon)
    }

    /// Applies one event, at `time`, to the live sets, reporting what is wrong with it.
    fn apply_event(
        &mut self,
        entity: EntityRef,
        time: f64,
        event: &Event,
        timeline: &mut Timeline,
    ) {
        let not_live =
            |kind: &str, id: u32| format!("{kind} {id} is not in the scenario at that time");
        let already_live =
            |kind: &str, id: u32| format!("{kind} {id} is already in the scenario at that time");
        match event {
            Event::PopUpObstacle(obstacle) => {
                let id = obstacle.id;
                let holder = timeline.obstacles.get(&id).map(|(kind, _)| *kind);
                let duplicate = holder.is_some();
                match holder {
                    Some("SAM site") => self.report(
                        entity,
                        format!(
                            "obstacle {id}: id {id} is a no-fly SAM site's, in the scenario at that \
                             time: no-fly SAM sites and obstacles share one id space"
                        ),
                    ),
                    Some(_) => self.report(entity, already_live("obstacle", id)),
                    None => {}
                }
                let prefix = format!("obstacle {id}: ");
                let polygon =
                    self.check_polygon(entity, &prefix, &obstacle.vertices, timeline.world);
                if let Some(polygon) = &polygon {
                    // Targets stay where the file puts them. Vehicles stand where the file
                    // puts them only at t = 0, before anyone moves; later they are wherever
                    // the plan took them, which validation cannot know, and the mission loop
                    // loses one caught inside (docs/mission.md, "Faults").
                    let vehicles_known = time <= 0.0;
                    let covered = timeline
                        .vehicles
                        .iter()
                        .filter(|_| vehicles_known)
                        .map(|(id, p)| ("vehicle", id, p))
                        .chain(timeline.targets.iter().map(|(id, p)| ("target", id, p)));
                    for (kind, covered_id, position) in covered {
                        if position.is_finite() && polygon.contains_strictly(position.point()) {
                            self.report(
                                entity,
                                format!(
                                    "{prefix}covers {kind} {covered_id} at {}",
                                    Coordinates(*position)
                                ),
                            );
                        }
                    }
                }
                if !duplicate {
                    timeline.obstacles.insert(id, ("obstacle", polygon));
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

/// A cycle of the precedence graph (`target -> the targets it comes after`), if any, as the
/// targets on it in order, starting from the smallest id on it. Depth first, on a stack of
/// its own: a chain of 100,000 "after"s overflowed the thread's stack when it recursed.
fn find_cycle(precedences: &BTreeMap<u32, Vec<u32>>) -> Option<Vec<u32>> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        Open,
        Done,
    }
    let before = |node: u32| -> &[u32] { precedences.get(&node).map_or(&[], Vec::as_slice) };
    let mut marks: BTreeMap<u32, Mark> = BTreeMap::new();
    for &root in precedences.keys() {
        if marks.contains_key(&root) {
            continue;
        }
        // The open path from `root`, each node with the index of its next precedence.
        let mut path: Vec<(u32, usize)> = vec![(root, 0)];
        marks.insert(root, Mark::Open);
        while let Some((node, next)) = path.last_mut() {
            let Some(&child) = before(*node).get(*next) else {
                marks.insert(*node, Mark::Done);
                path.pop();
                continue;
            };
            *next += 1;
            match marks.get(&child) {
                Some(Mark::Done) => {}
                Some(Mark::Open) => {
                    let start = path
                        .iter()
                        .position(|&(n, _)| n == child)
                        .expect("open nodes are on the path");
                    let mut cycle: Vec<u32> = path[start..].iter().map(|&(n, _)| n).collect();
                    let smallest = (0..cycle.len())
                        .min_by_key(|&i| cycle[i])
                        .expect("non-empty");
                    cycle.rotate_left(smallest);
                    return Some(cycle);
                }
                None => {
                    marks.insert(child, Mark::Open);
                    path.push((child, 0));
                }
            }
        }
    }
    None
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
    use std::collections::BTreeMap;

    use super::find_cycle;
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
            "vehicle 1: speed must be finite and >= 0.001, not 0.0",
        );
        check_field(
            "vehicles",
            "[(id: 1, position: (10.0, 5.0), speed: inf)]",
            "vehicle 1: speed must be finite and >= 0.001, not inf",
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
            "target 1: value must be finite, >= 0 and <= 1e12, not -1.0",
        );
        check_field(
            "targets",
            "[(id: 1, position: (50.0, 80.0), value: 0.0)]",
            "",
        );
        check_field(
            "targets",
            "[(id: 1, position: (50.0, 80.0), value: NaN)]",
            "target 1: value must be finite, >= 0 and <= 1e12, not NaN",
        );
        // RHTA's bound: values that add up to an infinite score are refused here, located,
        // not at the first replan.
        check_field(
            "targets",
            "[(id: 1, position: (50.0, 80.0), value: 1e13)]",
            "target 1: value must be finite, >= 0 and <= 1e12, not 1e13",
        );
        check_field(
            "targets",
            "[(id: 1, position: (50.0, 80.0), value: 1e12)]",
            "",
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
    fn vehicle_kinds_and_availability() {
        check_field(
            "vehicles",
            r#"[(id: 1, position: (10.0, 5.0), speed: 1.0, kind: "rover", available_at: 30.0)]"#,
            "",
        );
        check_field(
            "vehicles",
            r#"[(id: 1, position: (10.0, 5.0), speed: 1.0, kind: " ", available_at: -1.0)]"#,
            "vehicle 1: kind must not be empty\n\
             vehicle 1: available_at must be finite, >= 0 and <= 1e12, not -1.0",
        );
    }

    #[test]
    fn a_target_kind_that_is_a_vehicle_kind_but_for_its_case_is_named() {
        let scenario = BASE.replace(
            "speed: 0.25)]",
            r#"speed: 0.25, kind: "UAV"), (id: 2, position: (12.0, 5.0), speed: 0.25, kind: "strike")]"#,
        );
        let with_kinds = |kinds: &str| {
            scenario.replace(
                "(id: 1, position: (50.0, 80.0), value: 100.0)",
                &format!("(id: 1, position: (50.0, 80.0), value: 100.0, kinds: {kinds})"),
            )
        };
        check(
            &with_kinds(r#"["uav", "strike"]"#),
            r#"target 1: kind "uav" is no vehicle's, but "UAV" is: kinds are case-sensitive"#,
        );
        // A kind no vehicle has in any case is allowed: the target is left out, with why.
        check(&with_kinds(r#"["UAV", "bomber"]"#), "");
    }

    #[test]
    fn target_timing_and_kinds() {
        check_field(
            "targets",
            r#"[(id: 1, position: (50.0, 80.0), value: 1.0, kinds: ["uav"], window: Some((open: 10.0, close: 20.0))), (id: 2, position: (60.0, 80.0), value: 1.0, after: [(target: 1, gap: 5.0)])]"#,
            "",
        );
        check_field(
            "targets",
            r#"[(id: 1, position: (50.0, 80.0), value: 1.0, kinds: [""], window: Some((open: 20.0, close: 10.0)), after: [(target: 1, gap: -1.0), (target: 9, gap: 0.0)])]"#,
            "target 1: kinds must not hold an empty name\n\
             target 1: window closes at 10.0 before it opens at 20.0\n\
             target 1: cannot come after itself\n\
             target 1: gap after target 1 must be finite, >= 0 and <= 1e12, not -1.0\n\
             target 1: comes after target 9, which the scenario never has",
        );
        check_field(
            "targets",
            "[(id: 1, position: (50.0, 80.0), value: 1.0, window: Some((open: -1.0, close: inf)))]",
            "target 1: window must be finite, open at >= 0 and close at <= 1e12, not -1.0..inf",
        );
    }

    #[test]
    fn precedence_cycles_are_reported_once() {
        check_field(
            "targets",
            "[(id: 1, position: (50.0, 80.0), value: 1.0, after: [(target: 3, gap: 0.0)]), (id: 2, position: (60.0, 80.0), value: 1.0, after: [(target: 1, gap: 0.0)])]",
            "target 1: comes after target 3, which the scenario never has",
        );
        // 1 after 3 (popped up later), 3 after 2, 2 after 1.
        check(
            &BASE
                .replace(
                    "value: 100.0), (id: 2",
                    "value: 100.0, after: [(target: 3, gap: 1.0)]), (id: 2",
                )
                .replace(
                    "(60.0, 80.0), value: 100.0)",
                    "(60.0, 80.0), value: 100.0, after: [(target: 1, gap: 1.0)])",
                )
                .replace(
                    "events: [],",
                    "events: [(time: 5.0, event: PopUpTarget((id: 3, position: (70.0, 80.0), value: 1.0, after: [(target: 2, gap: 0.0), (target: 8, gap: 0.0)])))],",
                ),
            "target 1: the after constraints form a cycle through targets 1, 3, 2: none can go first\n\
             event 0 at t=5: target 3: comes after target 8, which the scenario never has",
        );
    }

    /// A chain of 100,000 "after"s (a 7 MB file, or a 1 MB body the GUI checks) overflowed
    /// the stack of the recursive search, and the process aborted.
    #[test]
    fn a_long_chain_of_afters_is_searched_without_recursion() {
        let n = 200_000;
        let mut chain: BTreeMap<u32, Vec<u32>> = (0..n).map(|i| (i, vec![i + 1])).collect();
        assert_eq!(find_cycle(&chain), None);
        chain.insert(n, vec![5]);
        let cycle = find_cycle(&chain).expect("the cycle back to 5");
        assert_eq!(
            (cycle.len(), cycle[0], cycle[cycle.len() - 1]),
            (n as usize - 4, 5, n)
        );
    }

    #[test]
    fn sam_sites_and_uncertainty_regions() {
        let with = |sites: &str, regions: &str| {
            BASE.replace(
                "events: [],",
                &format!("sam_sites: {sites},\n uncertainty_regions: {regions},\n events: [],"),
            )
        };
        // A region may reach past the border, not beyond +-1e9.
        check(
            &with(
                "[]",
                "[(id: 4, vertices: [(90.0, 90.0), (1e300, 90.0), (90.0, 95.0)], sigma: 0.1)]",
            ),
            "uncertainty region 4: vertex 1 (1e300, 90.0) is too far out: coordinates must be within +-1e9 (a million kilometres)",
        );
        check(
            &with(
                "[(id: 7, position: (50.0, 50.0), radius: 5.0), (id: 8, position: (80.0, 50.0), radius: 5.0, risk: Risk(sigma: 0.5))]",
                "[(id: 1, vertices: [(0.0, 40.0), (10.0, 40.0), (10.0, 50.0)], sigma: 0.5)]",
            ),
            "",
        );
        // A no-fly site covers target 2 and takes obstacle 1's id; a risk site covers nothing.
        check(
            &with(
                "[(id: 1, position: (60.0, 82.0), radius: 4.0), (id: 1, position: (150.0, 50.0), radius: 0.0, risk: Risk(sigma: -1.0)), (id: 5, position: (50.0, 80.0), radius: 2.0, risk: Risk(sigma: 0.3))]",
                "[(id: 1, vertices: [(0.0, 40.0), (10.0, 40.0), (10.0, 50.0)], sigma: NaN), (id: 1, vertices: [(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)], sigma: 0.0)]",
            ),
            "SAM site 1: id 1 is an obstacle's too: no-fly SAM sites and obstacles share one id space\n\
             SAM site 1: duplicate id: the SAM site at index 0 has id 1 too\n\
             SAM site 1: position (150.0, 50.0) is outside the world (0.0, 0.0)-(100.0, 100.0)\n\
             SAM site 1: radius must be finite and > 0, not 0.0\n\
             SAM site 1: sigma must be finite and in [0, 0.57735] (1/sqrt(3): a uniform cost around the length stays >= 0), not -1.0\n\
             uncertainty region 1: sigma must be finite and in [0, 0.57735] (1/sqrt(3): a uniform cost around the length stays >= 0), not NaN\n\
             uncertainty region 1: duplicate id: the uncertainty region at index 0 has id 1 too\n\
             uncertainty region 1: the polygon has zero area: all its vertices lie on one line",
        );
        check(
            &with("[(id: 9, position: (60.0, 82.0), radius: 4.0)]", "[]"),
            "target 2: position (60.0, 80.0) is inside SAM site 9",
        );
        // A no-fly site is an obstacle of the timeline: it can be removed, and then its id
        // can pop up again as an obstacle.
        check(
            &with("[(id: 9, position: (60.0, 50.0), radius: 4.0)]", "[]").replace(
                "events: [],",
                "events: [(time: 1.0, event: RemoveObstacle(9)), (time: 2.0, event: PopUpObstacle((id: 9, vertices: [(40.0, 40.0), (45.0, 40.0), (45.0, 45.0)])))],",
            ),
            "",
        );
    }

    /// A SAM site whose disc is at fault reported every vehicle and target its disc covers,
    /// before its own fault (a vehicle comes before the site in the file).
    #[test]
    fn a_sam_site_at_fault_is_reported_once() {
        let site = |position: &str, radius: &str| {
            BASE.replace(
                "events: [],",
                &format!(
                    "sam_sites: [(id: 9, position: {position}, radius: {radius})],\n events: [],"
                ),
            )
        };
        check(
            &site("(50.0, 50.0)", "2e9"),
            "SAM site 9: radius must be at most 1e9 (a million kilometres), not 2000000000.0",
        );
        check(
            &site("(50.0, 500.0)", "1000.0"),
            "SAM site 9: position (50.0, 500.0) is outside the world (0.0, 0.0)-(100.0, 100.0)",
        );
        // A site of its own valid covers what it covers.
        check(
            &site("(50.0, 50.0)", "1000.0"),
            "vehicle 1: position (10.0, 5.0) is inside SAM site 9\n\
             target 1: position (50.0, 80.0) is inside SAM site 9\n\
             target 2: position (60.0, 80.0) is inside SAM site 9",
        );
    }

    /// `{:?}` writes every digit up to 1e16: a target's value of 5e15 was
    /// `5000000000000000.0`.
    #[test]
    fn large_numbers_are_written_with_an_exponent() {
        check_field(
            "targets",
            "[(id: 1, position: (50.0, 80.0), value: 5e15), (id: 2, position: (60.0, 80.0), value: 1.5e13)]",
            "target 1: value must be finite, >= 0 and <= 1e12, not 5e15\n\
             target 2: value must be finite, >= 0 and <= 1e12, not 1.5e13",
        );
        check_field(
            "vehicles",
            "[(id: 1, position: (5e15, 5.0), speed: 1.0), (id: 2, position: (999999999999.0, 5.0), speed: 1.0)]",
            "vehicle 1: position (5e15, 5.0) is outside the world (0.0, 0.0)-(100.0, 100.0)\n\
             vehicle 2: position (999999999999.0, 5.0) is outside the world (0.0, 0.0)-(100.0, 100.0)",
        );
        check_field(
            "world",
            "(min: (0.0, 0.0), max: (1e13, 100.0))",
            "world: max (1e13, 100.0) is too far out: coordinates must be within +-1e9 (a million kilometres)",
        );
        check_events(
            "[(time: 5e15, event: RemoveTarget(7)), (time: 1e12, event: RemoveTarget(8))]",
            "event 0 at t=5e15: time must be finite, >= 0 and <= 1e12, not 5e15\n\
             event 0 at t=5e15: target 7 is not in the scenario at that time\n\
             event 1 at t=1e12: target 8 is not in the scenario at that time",
        );
        check_field(
            "vehicles",
            "[(id: 1, position: (10.0, 5.0), speed: 1.0, available_at: -1e12)]",
            "vehicle 1: available_at must be finite, >= 0 and <= 1e12, not -1e12",
        );
    }

    /// A time of 1e300 or a speed of 1e-300 validated, and the mission's report wrote its
    /// times in 301 digits.
    #[test]
    fn times_and_speeds_are_bounded() {
        check_field(
            "vehicles",
            "[(id: 1, position: (10.0, 5.0), speed: 1e-300, available_at: 1e300), \
             (id: 2, position: (20.0, 5.0), speed: 0.001, available_at: 1e12)]",
            "vehicle 1: speed must be finite and >= 0.001, not 1e-300\n\
             vehicle 1: available_at must be finite, >= 0 and <= 1e12, not 1e300",
        );
        check_field(
            "targets",
            "[(id: 1, position: (50.0, 80.0), value: 1.0, window: Some((open: 0.0, close: 1e13))), \
             (id: 2, position: (60.0, 80.0), value: 1.0, after: [(target: 1, gap: 1e300)]), \
             (id: 3, position: (70.0, 80.0), value: 1.0, window: Some((open: 1e12, close: 1e12)))]",
            "target 1: window must be finite, open at >= 0 and close at <= 1e12, not 0.0..1e13\n\
             target 2: gap after target 1 must be finite, >= 0 and <= 1e12, not 1e300",
        );
        check_events(
            "[(time: 1e12, event: RemoveTarget(1)), (time: 1e300, event: VehicleLost(1))]",
            "event 1 at t=1e300: time must be finite, >= 0 and <= 1e12, not 1e300",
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
        // An obstacle may reach past the border (it closes the border there), not lie beyond it.
        check_field(
            "obstacles",
            "[(id: 3, vertices: [(90.0, 90.0), (110.0, 90.0), (110.0, 110.0), (90.0, 100.0)])]",
            "",
        );
        check_field(
            "obstacles",
            "[(id: 3, vertices: [(101.0, 90.0), (110.0, 90.0), (110.0, 110.0)])]",
            "obstacle 3: lies wholly outside the world (0.0, 0.0)-(100.0, 100.0)",
        );
        check_field(
            "obstacles",
            "[(id: 3, vertices: [(90.0, 90.0), (2e9, 90.0), (90.0, 95.0)])]",
            "obstacle 3: vertex 1 (2000000000.0, 90.0) is too far out: coordinates must be within +-1e9 (a million kilometres)",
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
             vehicle 1: speed must be finite and >= 0.001, not -1.0\n\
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
            "event 0 at t=-1: time must be finite, >= 0 and <= 1e12, not -1.0",
        );
        check_events(
            "[(time: NaN, event: VehicleLost(1))]",
            "event 0 at t=NaN: time must be finite, >= 0 and <= 1e12, not NaN",
        );
        // A huge time is written short, not as 301 digits.
        check_events(
            "[(time: -1e300, event: VehicleLost(1))]",
            "event 0 at t=-1e300: time must be finite, >= 0 and <= 1e12, not -1e300",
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
        // An id taken by a no-fly SAM site says so: it read as an obstacle of that id.
        check_field(
            "events",
            "[(time: 1.0, event: PopUpObstacle((id: 10, vertices: [(40.0, 40.0), (45.0, 40.0), (45.0, 45.0)])))],\n        sam_sites: [(id: 10, position: (80.0, 20.0), radius: 5.0)]",
            "event 0 at t=1: obstacle 10: id 10 is a no-fly SAM site's, in the scenario at that time: no-fly SAM sites and obstacles share one id space",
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
             event 0 at t=1: target 3: value must be finite, >= 0 and <= 1e12, not -2.0",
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
    fn popped_up_obstacles_cover_vehicles_only_before_anyone_moves() {
        // At t = 0 vehicle 1 is known to stand at its start, (10, 5), which the triangle
        // covers; at t = 1 it may be anywhere, and the mission loop loses it if it is inside.
        let triangle = "PopUpObstacle((id: 2, vertices: [(0.0, 0.0), (20.0, 0.0), (0.0, 20.0)]))";
        check_events(
            &format!("[(time: 0.0, event: {triangle})]"),
            "event 0 at t=0: obstacle 2: covers vehicle 1 at (10.0, 5.0)",
        );
        check_events(&format!("[(time: 1.0, event: {triangle})]"), "");
        // Where a vehicle moves to at t = 0 is where it stands then.
        check_events(
            &format!(
                "[(time: 0.0, event: VehicleMoved(id: 1, position: (50.0, 50.0))), (time: 0.0, event: {triangle})]"
            ),
            "",
        );
        check_events(
            "[(time: 0.0, event: VehicleMoved(id: 1, position: (50.0, 50.0))), (time: 0.0, event: PopUpObstacle((id: 2, vertices: [(45.0, 45.0), (60.0, 45.0), (45.0, 60.0)])))]",
            "event 1 at t=0: obstacle 2: covers vehicle 1 at (50.0, 50.0)",
        );
        // Targets do not move: they are checked at any time.
        check_events(
            "[(time: 100.0, event: PopUpObstacle((id: 2, vertices: [(45.0, 75.0), (58.0, 75.0), (45.0, 88.0)])))]",
            "event 0 at t=100: obstacle 2: covers target 1 at (50.0, 80.0)",
        );
    }

    #[test]
    fn coordinates_are_within_a_million_kilometres() {
        check_field("world", "(min: (-1e9, -1e9), max: (1e9, 1e9))", "");
        // The walkthrough's world: the target is inside it, so only the world is at fault.
        check(
            &BASE
                .replace("max: (100.0, 100.0)", "max: (1e300, 1e300)")
                .replace("(60.0, 80.0)", "(1e299, 1e299)"),
            "world: max (1e300, 1e300) is too far out: coordinates must be within +-1e9 (a million kilometres)",
        );
        check_field(
            "world",
            "(min: (-1000000001.0, 0.0), max: (100.0, 100.0))",
            "world: min (-1000000001.0, 0.0) is too far out: coordinates must be within +-1e9 (a million kilometres)",
        );
        let site = |radius: &str| {
            BASE.replace(
                "events: [],",
                &format!("sam_sites: [(id: 7, position: (50.0, 50.0), radius: {radius}, risk: Risk(sigma: 0.1))],\n events: [],"),
            )
        };
        check(&site("1e9"), "");
        check(
            &site("1e300"),
            "SAM site 7: radius must be at most 1e9 (a million kilometres), not 1e300",
        );
    }

    #[test]
    fn popped_up_obstacles() {
        check_events(
            "[(time: 1.0, event: PopUpObstacle((id: 2, vertices: [(40.0, 70.0), (70.0, 70.0), (70.0, 90.0), (40.0, 90.0)])))]",
            "event 0 at t=1: obstacle 2: covers target 1 at (50.0, 80.0)\n\
             event 0 at t=1: obstacle 2: covers target 2 at (60.0, 80.0)",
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
            "",
        );
        check_events(
            "[(time: 1.0, event: PopUpObstacle((id: 2, vertices: [(-30.0, 40.0), (-20.0, 40.0), (-20.0, 50.0)])))]",
            "event 0 at t=1: obstacle 2: lies wholly outside the world (0.0, 0.0)-(100.0, 100.0)",
        );
        check_events(
            "[(time: 1.0, event: PopUpObstacle((id: 2, vertices: [(-3e9, 40.0), (20.0, 40.0), (20.0, 50.0)])))]",
            "event 0 at t=1: obstacle 2: vertex 0 (-3000000000.0, 40.0) is too far out: coordinates must be within +-1e9 (a million kilometres)",
        );
        // A popped-up obstacle blocks later pop-ups.
        check_events(
            "[(time: 1.0, event: PopUpObstacle((id: 2, vertices: [(40.0, 40.0), (50.0, 40.0), (50.0, 50.0), (40.0, 50.0)]))), (time: 2.0, event: PopUpTarget((id: 3, position: (45.0, 45.0), value: 1.0)))]",
            "event 1 at t=2: target 3: position (45.0, 45.0) is inside obstacle 2",
        );
    }
}
