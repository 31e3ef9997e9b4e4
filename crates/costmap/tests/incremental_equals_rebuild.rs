//! Property tests: after any sequence of changes, the incremental graph equals a rebuild
//! from scratch edge for edge, the fast builder equals the plain oracle, and the refreshed
//! cost map equals a full recomputation.

use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use uavplan_costmap::random_scene::{RandomSceneParams, random_change, random_scene};
use uavplan_costmap::{CostMap, NodeKey, Scene, VisibilityGraph, WorldChange};
use uavplan_geom::{Aabb, Point, Polygon};

/// Applies `changes` one by one and checks every invariant after each.
fn check_sequence(scene: &Scene, changes: impl Fn(&VisibilityGraph, usize) -> Option<WorldChange>) {
    let mut graph = VisibilityGraph::build(scene).expect("valid scene");
    let oracle = VisibilityGraph::build_naive(scene).expect("valid scene");
    assert!(
        graph.same_as(&oracle),
        "fast builder differs from the oracle"
    );
    let mut costs = CostMap::compute(&graph);
    let mut to_targets = CostMap::to_targets(&graph);
    let mut step = 0;
    while let Some(change) = changes(&graph, step) {
        step += 1;
        let version = graph.version();
        let delta = match graph.apply(&change) {
            Ok(delta) => delta,
            // A change the scene refuses must leave the graph as it was, version and all.
            Err(_) => {
                let rebuilt = VisibilityGraph::build(&graph.scene()).expect("scene stays valid");
                assert!(graph.same_as(&rebuilt), "refused change altered the graph");
                assert_eq!(
                    graph.version(),
                    version,
                    "refused change gave a new version"
                );
                continue;
            }
        };
        costs.refresh(&graph, &delta);
        to_targets.refresh(&graph, &delta);
        let current = graph.scene();
        let rebuilt = VisibilityGraph::build(&current).expect("scene stays valid");
        assert!(
            graph.same_as(&rebuilt),
            "after {change:?}: incremental graph differs from a rebuild\nonly incremental: {:?}\nonly rebuild: {:?}",
            graph
                .edge_set()
                .difference(&rebuilt.edge_set())
                .collect::<Vec<_>>(),
            rebuilt
                .edge_set()
                .difference(&graph.edge_set())
                .collect::<Vec<_>>(),
        );
        let full = CostMap::compute(&graph);
        assert!(
            costs.agrees_with(&full),
            "after {change:?}: refreshed cost map differs"
        );
        assert!(
            to_targets.agrees_with(&CostMap::to_targets(&graph)),
            "after {change:?}: refreshed map to the targets differs"
        );
        check_to_targets(&graph, &to_targets, &full);
    }
}

/// A map to the targets gives every cost to a target that the full map gives (the graph is
/// undirected), no cost to a vehicle, and paths from the start to the target of that length.
fn check_to_targets(graph: &VisibilityGraph, to_targets: &CostMap, full: &CostMap) {
    for from in full.terminals() {
        for to in full.terminals() {
            let ours = to_targets.cost(from, to);
            if matches!(to, NodeKey::Vehicle(_)) {
                assert_eq!(
                    ours, None,
                    "{from} to {to}: a map to the targets has no tree there"
                );
                continue;
            }
            match (ours, full.cost(from, to)) {
                (None, None) => {}
                (Some(x), Some(y)) => assert!(
                    (x - y).abs() <= 1e-12 * x.max(y).max(1.0),
                    "{from} to {to}: {x} against {y}"
                ),
                (x, y) => panic!("{from} to {to}: {x:?} against {y:?}"),
            }
            if let Some(path) = to_targets.path(graph, from, to) {
                if let Some(bounds) = graph.bounds() {
                    assert!(
                        path.waypoints.iter().all(|&p| bounds.contains(p)),
                        "{from} to {to}: the path {:?} leaves the bounds {bounds:?}",
                        path.waypoints
                    );
                }
                assert_eq!(path.nodes.first(), Some(&from));
                assert_eq!(path.nodes.last(), Some(&to));
                let length: f64 = path
                    .waypoints
                    .windows(2)
                    .map(|w| (w[1] - w[0]).norm())
                    .sum();
                assert!((length - path.length).abs() <= 1e-9 * path.length.max(1.0));
            }
        }
    }
}

/// `steps` random changes of `scene`, drawn from `seed`, through [`check_sequence`].
fn check_random_sequence(scene: &Scene, seed: u64, steps: usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut next_id = 10_000;
    let rng = std::cell::RefCell::new(&mut rng);
    let next_id = std::cell::RefCell::new(&mut next_id);
    check_sequence(scene, |graph, step| {
        (step < steps).then(|| random_change(graph, *rng.borrow_mut(), *next_id.borrow_mut()))
    });
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Random scenes and random event sequences (all six kinds).
    #[test]
    fn random_event_sequences(seed in any::<u64>(), obstacles in 0usize..14, steps in 1usize..10) {
        let params = RandomSceneParams { obstacles, vehicles: 3, targets: 5, seed };
        check_random_sequence(&random_scene(&params), seed ^ 0x5eed, steps);
    }

    /// The same in a bounded world: obstacles pop up across its border, and no path leaves it.
    #[test]
    fn random_event_sequences_in_bounds(seed in any::<u64>(), obstacles in 0usize..14, steps in 1usize..10) {
        let params = RandomSceneParams { obstacles, vehicles: 3, targets: 5, seed };
        let size = params.world_size();
        let scene = Scene {
            bounds: Some(Aabb { min: Point::new(0.0, 0.0), max: Point::new(size, size) }),
            ..random_scene(&params)
        };
        check_random_sequence(&scene, seed ^ 0xb0d5, steps);
    }
}

/// A rectangle with integer corners.
fn rect(x: i32, y: i32, w: i32, h: i32) -> Polygon {
    let (x0, y0, x1, y1) = (
        f64::from(x),
        f64::from(y),
        f64::from(x + w),
        f64::from(y + h),
    );
    Polygon::new(vec![
        Point::new(x0, y0),
        Point::new(x1, y0),
        Point::new(x1, y1),
        Point::new(x0, y1),
    ])
    .expect("a rectangle is valid")
}

/// Degenerate scenes: rectangles on a small integer grid that touch, share corners and
/// overlap; vehicles and targets on grid points, so on edges and corners too.
/// A change drawn on the grid: kind, x, y, width, height.
type GridEvent = (u8, i32, i32, i32, i32);

fn grid_scene() -> impl Strategy<Value = (Scene, Vec<GridEvent>)> {
    let rects = prop::collection::vec((0i32..8, 0i32..8, 1i32..4, 1i32..4), 0..6);
    let points = prop::collection::vec((0i32..11, 0i32..11), 2..8);
    let events = prop::collection::vec((0u8..6, 0i32..8, 0i32..8, 1i32..4, 1i32..4), 1..8);
    (rects, points, events).prop_map(|(rects, points, events)| {
        let obstacles: Vec<(u32, Polygon)> = rects
            .iter()
            .enumerate()
            .map(|(i, &(x, y, w, h))| (i as u32 + 1, rect(x, y, w, h)))
            .collect();
        let free = |p: Point| obstacles.iter().all(|(_, poly)| !poly.contains_strictly(p));
        let mut vehicles = Vec::new();
        let mut targets = Vec::new();
        for (i, &(x, y)) in points.iter().enumerate() {
            let p = Point::new(f64::from(x), f64::from(y));
            if !free(p) {
                continue;
            }
            if i % 2 == 0 {
                vehicles.push((i as u32 + 1, p));
            } else {
                targets.push((i as u32 + 1, p));
            }
        }
        (
            Scene {
                vehicles,
                targets,
                obstacles,
                bounds: None,
            },
            events,
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Touching, overlapping, collinear: every degeneracy the grid can make.
    #[test]
    fn degenerate_grid_sequences((scene, events) in grid_scene()) {
        check_sequence(&scene, |graph, step| {
            let &(kind, x, y, w, h) = events.get(step)?;
            let current = graph.scene();
            let point = Point::new(f64::from(x), f64::from(y));
            let pick = |ids: Vec<u32>| ids.get((x + y) as usize % ids.len().max(1)).copied();
            Some(match kind {
                0 => WorldChange::PopUpObstacle { id: 100 + step as u32, polygon: rect(x, y, w, h) },
                1 => WorldChange::RemoveObstacle(pick(current.obstacles.iter().map(|o| o.0).collect()).unwrap_or(999)),
                2 => WorldChange::PopUpTarget { id: 100 + step as u32, position: point },
                3 => WorldChange::RemoveTarget(pick(current.targets.iter().map(|t| t.0).collect()).unwrap_or(999)),
                4 => WorldChange::VehicleLost(pick(current.vehicles.iter().map(|v| v.0).collect()).unwrap_or(999)),
                _ => WorldChange::VehicleMoved {
                    id: pick(current.vehicles.iter().map(|v| v.0).collect()).unwrap_or(999),
                    position: point,
                },
            })
        });
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Removing targets and a vehicle and moving other vehicles, all in one update, gives
    /// the graph of a rebuild and, through one refresh, the cost maps of a full
    /// recomputation; a batch with a bad entry changes nothing.
    #[test]
    fn batched_terminal_updates(
        seed in any::<u64>(),
        obstacles in 0usize..14,
        moved in 1usize..4,
        visited in 0usize..4,
        lose_one in any::<bool>(),
    ) {
        let params = RandomSceneParams { obstacles, vehicles: 4, targets: 5, seed };
        let scene = random_scene(&params);
        let mut graph = VisibilityGraph::build(&scene).expect("valid scene");
        let mut costs = CostMap::compute(&graph);
        let mut to_targets = CostMap::to_targets(&graph);
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xba7c);
        // Free places to move to, drawn over the scene's extent.
        let size = params.world_size();
        let mut moves = Vec::new();
        for &(id, _) in scene.vehicles.iter().take(moved) {
            let position = loop {
                let p = Point::new(rng.random_range(0.0..size), rng.random_range(0.0..size));
                if scene.obstacles.iter().all(|(_, poly)| !poly.contains_strictly(p)) {
                    break p;
                }
            };
            moves.push((id, position));
        }
        let mut removed: Vec<NodeKey> =
            scene.targets.iter().take(visited).map(|t| NodeKey::Target(t.0)).collect();
        if lose_one {
            removed.push(NodeKey::Vehicle(scene.vehicles[3].0));
        }
        let before = graph.edge_set();
        // The same vehicle twice, an unknown one, a vehicle both lost and moved, a corner
        // removed as if it were a terminal: refused, nothing changed.
        let (id, position) = moves[0];
        prop_assert!(graph.update_terminals(&removed, &[moves[0], (id, position)]).is_err());
        prop_assert!(graph.update_terminals(&removed, &[moves[0], (99_999, position)]).is_err());
        prop_assert!(graph.update_terminals(&[NodeKey::Vehicle(id)], &moves).is_err());
        if let Some(corner) = graph.nodes().into_iter().map(|n| n.0).find(|key| !key.is_terminal()) {
            prop_assert!(graph.update_terminals(&[corner], &moves).is_err());
        }
        prop_assert_eq!(graph.edge_set(), before);
        let delta = graph.update_terminals(&removed, &moves).expect("free places");
        costs.refresh(&graph, &delta);
        let stats = to_targets.refresh(&graph, &delta);
        let rebuilt = VisibilityGraph::build(&graph.scene()).expect("scene stays valid");
        prop_assert!(graph.same_as(&rebuilt), "batched update differs from a rebuild");
        prop_assert!(costs.agrees_with(&CostMap::compute(&graph)), "refreshed cost map differs");
        // Moved and removed vehicles and targets cost a map to the targets no Dijkstra.
        prop_assert_eq!(stats.recomputed, 0);
        prop_assert_eq!(stats.dropped, visited);
        prop_assert!(
            to_targets.agrees_with(&CostMap::to_targets(&graph)),
            "refreshed map to the targets differs"
        );
    }
}
