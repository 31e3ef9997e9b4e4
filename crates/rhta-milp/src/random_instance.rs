//! Seeded random task-assignment instances, for property tests, benchmarks and figures.
//!
//! The geometry is `uavplan_costmap::random_scene` (vehicles along the bottom edge, targets
//! anywhere free, convex obstacles). On top of it: vehicle speeds in [0.8, 1.2] times the
//! world size per 50 s, so crossing the world takes about 50 s; target values in [50, 150];
//! optionally vehicle kinds that half of the targets demand, time windows, and "after"
//! constraints from a lower-numbered to a higher-numbered target (so never a cycle).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use uavplan_costmap::random_scene::{RandomSceneParams, random_scene};
use uavplan_costmap::{CostMap, Scene, VisibilityGraph};

use crate::{AfterTarget, Problem, RhtaError, TargetSpec, TimeWindow, VehicleSpec};

/// What to generate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RandomInstanceParams {
    /// Number of vehicles.
    pub vehicles: usize,
    /// Number of targets.
    pub targets: usize,
    /// Number of obstacles.
    pub obstacles: usize,
    /// Number of vehicle kinds (`kind0`, `kind1`, ...); with more than one, each target
    /// demands one kind with probability 1/2.
    pub kinds: usize,
    /// Fraction of the targets with a time window.
    pub windows: f64,
    /// Number of "after" constraints.
    pub after: usize,
    /// Seed: the same parameters give the same instance.
    pub seed: u64,
}

impl RandomInstanceParams {
    /// The shape of the `rhta-horizon` figure: 5 vehicles, 12 targets, 5 obstacles, no
    /// kinds or timing constraints.
    pub fn horizon_study(seed: u64) -> RandomInstanceParams {
        RandomInstanceParams {
            vehicles: 5,
            targets: 12,
            obstacles: 5,
            kinds: 1,
            windows: 0.0,
            after: 0,
            seed,
        }
    }
}

/// A generated instance: its scene and the entity specs.
#[derive(Clone, Debug)]
pub struct RandomInstance {
    /// The geometry (ids 1..=n of each kind).
    pub scene: Scene,
    /// The vehicles, ids as in the scene.
    pub vehicles: Vec<VehicleSpec>,
    /// The targets, ids as in the scene.
    pub targets: Vec<TargetSpec>,
}

impl RandomInstance {
    /// Builds the visibility graph and cost map of the scene and the problem on them.
    /// Errors: the cost map refusing the scene (reported as [`RhtaError::Scene`]), or the
    /// problem's own validation.
    pub fn problem(&self) -> Result<Problem, RhtaError> {
        let graph =
            VisibilityGraph::build(&self.scene).map_err(|e| RhtaError::Scene(e.to_string()))?;
        let costs = CostMap::compute(&graph);
        Problem::from_cost_map(&costs, self.vehicles.clone(), self.targets.clone())
    }
}

/// A random instance (see the module documentation).
pub fn random_instance(params: &RandomInstanceParams) -> RandomInstance {
    let scene_params = RandomSceneParams {
        obstacles: params.obstacles,
        vehicles: params.vehicles,
        targets: params.targets,
        seed: params.seed,
    };
    let scene = random_scene(&scene_params);
    let size = scene_params.world_size();
    // A different stream than the scene's, from the same seed.
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed ^ 0x5248_5441);
    let kinds = params.kinds.max(1);
    let vehicles: Vec<VehicleSpec> = scene
        .vehicles
        .iter()
        .enumerate()
        .map(|(i, &(id, _))| VehicleSpec {
            kind: format!("kind{}", i % kinds),
            ..VehicleSpec::new(id, rng.random_range(0.8..1.2) * size / 50.0)
        })
        .collect();
    let crossing = 50.0;
    let mut targets: Vec<TargetSpec> = scene
        .targets
        .iter()
        .map(|&(id, _)| {
            let mut target = TargetSpec::new(id, rng.random_range(50.0..150.0f64).round());
            if kinds > 1 && rng.random_bool(0.5) {
                target.kinds = vec![format!("kind{}", rng.random_range(0..kinds))];
            }
            if params.windows > 0.0 && rng.random_bool(params.windows.min(1.0)) {
                let open: f64 = rng.random_range(0.0..crossing);
                let length: f64 = rng.random_range(0.5 * crossing..2.0 * crossing);
                target.window = Some(TimeWindow {
                    open: open.round(),
                    close: (open + length).round(),
                });
            }
            target
        })
        .collect();
    let n = targets.len();
    let mut added = 0;
    let mut attempts = 0;
    while n >= 2 && added < params.after && attempts < 100 * params.after {
        attempts += 1;
        let a = rng.random_range(0..n - 1);
        let b = rng.random_range(a + 1..n);
        let first = targets[a].id;
        if targets[b].after.iter().any(|x| x.target == first) {
            continue;
        }
        let gap: f64 = rng.random_range(0.0..0.3 * crossing);
        targets[b].after.push(AfterTarget {
            target: first,
            gap: gap.round(),
        });
        added += 1;
    }
    RandomInstance {
        scene,
        vehicles,
        targets,
    }
}
