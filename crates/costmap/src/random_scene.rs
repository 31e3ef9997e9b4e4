//! Seeded random scenes and change sequences, for benchmarks and property tests.
//!
//! Obstacles are convex polygons of 3 to 8 vertices around random centres, kept apart by
//! their bounding circles so that vehicles and targets fit between them; the world grows
//! with the square root of the obstacle count so the density stays the same (about 5% of the
//! area covered: 4.8 to 5.3% over 20 seeds at each of 5 to 200 obstacles). Vehicles start
//! along the bottom edge, targets anywhere free.

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use uavplan_geom::{Point, Polygon};

use crate::{Scene, VisibilityGraph, WorldChange};

/// What to generate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RandomSceneParams {
    /// Number of obstacles.
    pub obstacles: usize,
    /// Number of vehicles.
    pub vehicles: usize,
    /// Number of targets.
    pub targets: usize,
    /// Seed of the generator: the same parameters give the same scene.
    pub seed: u64,
}

impl RandomSceneParams {
    /// The benchmark shape of issue "cost map": 4 vehicles, 20 targets.
    pub fn benchmark(obstacles: usize, seed: u64) -> RandomSceneParams {
        RandomSceneParams {
            obstacles,
            vehicles: 4,
            targets: 20,
            seed,
        }
    }

    /// Side of the square world.
    pub fn world_size(&self) -> f64 {
        100.0 * ((self.obstacles.max(1) as f64) / 25.0).sqrt()
    }
}

/// Obstacle radius range (bounding circle), in world units.
const RADIUS: (f64, f64) = (2.0, 5.0);

/// A random scene: ids 1..=n for each kind.
pub fn random_scene(params: &RandomSceneParams) -> Scene {
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let size = params.world_size();
    let mut discs: Vec<(Point, f64)> = Vec::new();
    let mut obstacles = Vec::new();
    let mut attempts = 0usize;
    while obstacles.len() < params.obstacles && attempts < params.obstacles * 200 {
        attempts += 1;
        let radius = rng.random_range(RADIUS.0..RADIUS.1);
        let centre = Point::new(
            rng.random_range(radius..size - radius),
            rng.random_range(radius + 0.1 * size..size - radius),
        );
        // A gap of one unit between obstacles.
        if discs
            .iter()
            .any(|&(c, r)| (c - centre).norm() < r + radius + 1.0)
        {
            continue;
        }
        if let Some(polygon) = random_convex_polygon(&mut rng, centre, radius) {
            discs.push((centre, radius));
            obstacles.push((obstacles.len() as u32 + 1, polygon));
        }
    }
    let free =
        |p: Point, discs: &[(Point, f64)]| discs.iter().all(|&(c, r)| (c - p).norm() > r + 0.5);
    let vehicles = (0..params.vehicles)
        .map(|i| {
            let x = size * (i as f64 + 1.0) / (params.vehicles as f64 + 1.0);
            (i as u32 + 1, Point::new(x, 0.02 * size))
        })
        .collect();
    let mut targets = Vec::new();
    while targets.len() < params.targets {
        let p = Point::new(
            rng.random_range(0.0..size),
            rng.random_range(0.1 * size..size),
        );
        if free(p, &discs) {
            targets.push((targets.len() as u32 + 1, p));
        }
    }
    Scene {
        vehicles,
        targets,
        obstacles,
        bounds: None,
    }
}

/// A convex polygon: `3..=8` vertices at sorted random angles on a circle, rounded to
/// 1/1024 so scenes print and parse back exactly.
fn random_convex_polygon(rng: &mut impl Rng, centre: Point, radius: f64) -> Option<Polygon> {
    let n = rng.random_range(3..=8);
    let mut angles: Vec<f64> = (0..n)
        .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    let round = |v: f64| (v * 1024.0).round() / 1024.0;
    let vertices: Vec<Point> = angles
        .iter()
        .map(|a| {
            Point::new(
                round(centre.x + radius * a.cos()),
                round(centre.y + radius * a.sin()),
            )
        })
        .collect();
    let polygon = Polygon::new(vertices).ok()?;
    // Reject slivers: at least a fifth of the circle's area.
    (polygon.area() > 0.2 * std::f64::consts::PI * radius * radius).then_some(polygon)
}

/// A random change that is valid for `graph`'s current scene (ids above 10 000 for
/// popped-up entities, so they never clash with generated ones). Positions are drawn in the
/// scene's bounds when it has them; popped-up obstacles may reach past them.
pub fn random_change(
    graph: &VisibilityGraph,
    rng: &mut impl Rng,
    next_id: &mut u32,
) -> WorldChange {
    let scene = graph.scene();
    let size = scene
        .obstacles
        .iter()
        .flat_map(|(_, p)| p.vertices().iter().map(|v| v.x.max(v.y)))
        .chain(scene.targets.iter().map(|t| t.1.x.max(t.1.y)))
        .fold(10.0, f64::max);
    let (low, high) = scene
        .bounds
        .map_or((Point::new(0.0, 0.0), Point::new(size, size)), |b| {
            (b.min, b.max)
        });
    let free_point = |rng: &mut dyn rand::Rng| loop {
        let p = Point::new(
            rng.random_range(low.x..high.x),
            rng.random_range(low.y..high.y),
        );
        if scene
            .obstacles
            .iter()
            .all(|(_, poly)| !poly.contains_strictly(p))
        {
            return p;
        }
    };
    loop {
        let kind = rng.random_range(0..6);
        match kind {
            0 => {
                let centre = Point::new(
                    rng.random_range(low.x..high.x),
                    rng.random_range(low.y..high.y),
                );
                let radius = rng.random_range(RADIUS.0..RADIUS.1);
                let Some(polygon) = random_convex_polygon(rng, centre, radius) else {
                    continue;
                };
                let swallows = scene
                    .vehicles
                    .iter()
                    .chain(&scene.targets)
                    .any(|&(_, p)| polygon.contains_strictly(p));
                if swallows {
                    continue;
                }
                *next_id += 1;
                return WorldChange::PopUpObstacle {
                    id: *next_id,
                    polygon,
                };
            }
            1 if !scene.obstacles.is_empty() => {
                let i = rng.random_range(0..scene.obstacles.len());
                return WorldChange::RemoveObstacle(scene.obstacles[i].0);
            }
            2 => {
                *next_id += 1;
                let position = free_point(rng);
                return WorldChange::PopUpTarget {
                    id: *next_id,
                    position,
                };
            }
            3 if !scene.targets.is_empty() => {
                let i = rng.random_range(0..scene.targets.len());
                return WorldChange::RemoveTarget(scene.targets[i].0);
            }
            4 if scene.vehicles.len() > 1 => {
                let i = rng.random_range(0..scene.vehicles.len());
                return WorldChange::VehicleLost(scene.vehicles[i].0);
            }
            5 if !scene.vehicles.is_empty() => {
                let i = rng.random_range(0..scene.vehicles.len());
                let position = free_point(rng);
                return WorldChange::VehicleMoved {
                    id: scene.vehicles[i].0,
                    position,
                };
            }
            _ => continue,
        }
    }
}
