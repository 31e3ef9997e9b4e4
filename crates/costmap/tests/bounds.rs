//! A scene's bounds: paths stay in them, an obstacle reaching past them closes the border
//! there, one whose side lies on them leaves a seam.

use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use uavplan_costmap::random_scene::{RandomSceneParams, random_scene};
use uavplan_costmap::{CostMap, CostmapError, NodeKey, Scene, VisibilityGraph, WorldChange};
use uavplan_geom::{Aabb, Point, Polygon};

fn rectangle(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
    Polygon::new(vec![
        Point::new(x0, y0),
        Point::new(x1, y0),
        Point::new(x1, y1),
        Point::new(x0, y1),
    ])
    .unwrap()
}

fn world() -> Aabb {
    Aabb {
        min: Point::new(0.0, 0.0),
        max: Point::new(100.0, 100.0),
    }
}

/// A vehicle left of the middle, a target right of it, and `wall` between them.
fn across(wall: Polygon, bounds: Option<Aabb>) -> Scene {
    Scene {
        vehicles: vec![(1, Point::new(10.0, 50.0))],
        targets: vec![(1, Point::new(90.0, 50.0))],
        obstacles: vec![(1, wall)],
        bounds,
    }
}

fn cost(scene: &Scene) -> Option<f64> {
    let graph = VisibilityGraph::build(scene).unwrap();
    CostMap::to_targets(&graph).cost(NodeKey::Vehicle(1), NodeKey::Target(1))
}

#[test]
fn a_wall_reaching_past_the_bounds_closes_the_border() {
    let wall = rectangle(45.0, -10.0, 55.0, 110.0);
    assert_eq!(cost(&across(wall.clone(), Some(world()))), None);
    // Without bounds the path goes round the wall's ends, outside the world.
    assert!(cost(&across(wall, None)).is_some_and(|c| c > 80.0));
}

#[test]
fn a_wall_whose_ends_lie_on_the_bounds_leaves_a_seam_along_them() {
    let wall = rectangle(45.0, 0.0, 55.0, 100.0);
    let graph = VisibilityGraph::build(&across(wall, Some(world()))).unwrap();
    let costs = CostMap::to_targets(&graph);
    let path = costs
        .path(&graph, NodeKey::Vehicle(1), NodeKey::Target(1))
        .expect("the seam along the border is open");
    assert!(path.waypoints.iter().all(|&p| world().contains(p)));
    assert!(path.waypoints.iter().any(|p| p.y == 0.0 || p.y == 100.0));
}

#[test]
fn a_path_round_an_obstacle_past_the_border_stays_in_the_bounds() {
    // The wall reaches past the bottom only: the way round is over its top end.
    let wall = rectangle(45.0, -10.0, 55.0, 80.0);
    let graph = VisibilityGraph::build(&across(wall, Some(world()))).unwrap();
    let path = CostMap::to_targets(&graph)
        .path(&graph, NodeKey::Vehicle(1), NodeKey::Target(1))
        .expect("round the top");
    assert_eq!(
        path.waypoints,
        [
            Point::new(10.0, 50.0),
            Point::new(45.0, 80.0),
            Point::new(55.0, 80.0),
            Point::new(90.0, 50.0),
        ]
    );
    // The wall's corners below the border are not nodes.
    assert_eq!(graph.node_count(), 4);
}

#[test]
fn popping_up_and_removing_a_wall_past_the_border_equals_a_rebuild() {
    let mut scene = across(rectangle(80.0, 80.0, 85.0, 85.0), Some(world()));
    let mut graph = VisibilityGraph::build(&scene).unwrap();
    let mut costs = CostMap::to_targets(&graph);
    let wall = rectangle(45.0, -10.0, 55.0, 110.0);
    let delta = graph
        .apply(&WorldChange::PopUpObstacle {
            id: 2,
            polygon: wall.clone(),
        })
        .unwrap();
    costs.refresh(&graph, &delta);
    scene.obstacles.push((2, wall));
    assert!(graph.same_as(&VisibilityGraph::build(&scene).unwrap()));
    assert_eq!(graph.scene(), scene);
    assert_eq!(costs.cost(NodeKey::Vehicle(1), NodeKey::Target(1)), None);
    let delta = graph.apply(&WorldChange::RemoveObstacle(2)).unwrap();
    costs.refresh(&graph, &delta);
    scene.obstacles.pop();
    assert!(graph.same_as(&VisibilityGraph::build(&scene).unwrap()));
    assert_eq!(
        costs.cost(NodeKey::Vehicle(1), NodeKey::Target(1)),
        Some(80.0)
    );
}

#[test]
fn vehicles_and_targets_outside_the_bounds_are_refused() {
    let mut scene = across(rectangle(45.0, 40.0, 55.0, 60.0), Some(world()));
    scene.targets.push((2, Point::new(100.5, 50.0)));
    let error = VisibilityGraph::build(&scene).unwrap_err();
    assert_eq!(
        error.to_string(),
        "target 2 at (100.5, 50) lies outside the bounds (0, 0)-(100, 100)"
    );
    scene.targets.pop();
    let mut graph = VisibilityGraph::build(&scene).unwrap();
    let version = graph.version();
    let moved = graph.move_vehicles(&[(1, Point::new(-1.0, 50.0))]);
    assert!(matches!(
        moved,
        Err(CostmapError::OutsideBounds {
            node: NodeKey::Vehicle(1),
            ..
        })
    ));
    assert_eq!(graph.version(), version);
    assert!(
        graph
            .apply(&WorldChange::PopUpTarget {
                id: 3,
                position: Point::new(50.0, 100.0),
            })
            .is_ok(),
        "the border is in the bounds"
    );
}

#[test]
fn bounds_that_are_not_a_box_are_refused() {
    for bounds in [
        Aabb {
            min: Point::new(10.0, 0.0),
            max: Point::new(0.0, 10.0),
        },
        Aabb {
            min: Point::new(0.0, 0.0),
            max: Point::new(f64::NAN, 10.0),
        },
        Aabb {
            min: Point::new(-2e9, 0.0),
            max: Point::new(10.0, 10.0),
        },
    ] {
        let scene = Scene {
            bounds: Some(bounds),
            ..Scene::default()
        };
        // Compared by bits: NaN is not equal to itself.
        let refused = VisibilityGraph::build(&scene).unwrap_err();
        assert!(
            matches!(refused, CostmapError::InvalidBounds(b)
                if format!("{b:?}") == format!("{bounds:?}")),
            "{refused:?}"
        );
    }
}

/// A random scene in the bounds `[0, size]^2` with obstacles across its border and some
/// targets on it.
fn scene_across_the_border(seed: u64, obstacles: usize) -> Scene {
    let params = RandomSceneParams {
        obstacles,
        vehicles: 3,
        targets: 6,
        seed,
    };
    let size = params.world_size();
    let mut scene = random_scene(&params);
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xf4a3e);
    // Targets on the border, where they stay free.
    for (k, target) in scene
        .targets
        .iter_mut()
        .enumerate()
        .filter(|(k, _)| k % 2 == 0)
    {
        let p = target.1;
        let on = match k % 4 {
            0 => Point::new(p.x, size),
            _ => Point::new(0.0, p.y),
        };
        if scene
            .obstacles
            .iter()
            .all(|(_, o)| !o.contains_strictly(on))
        {
            target.1 = on;
        }
    }
    // Rectangles centred on the border, some reaching past it, some only touching it.
    for id in 100..104 {
        let along = rng.random_range(0.0..=size);
        let (half_w, half_h) = (rng.random_range(1.0..6.0), rng.random_range(1.0..6.0));
        let touching = rng.random_bool(0.3);
        let (cx, cy, half_w, half_h) = match id % 4 {
            0 => (along, 0.0, half_w, half_h),
            1 => (along, size, half_w, half_h),
            2 => (0.0, along, half_w, half_h),
            _ => (size, along, half_w, half_h),
        };
        let wall = if touching {
            // Its side on the border, inside.
            match id % 4 {
                0 => rectangle(cx - half_w, 0.0, cx + half_w, half_h),
                1 => rectangle(cx - half_w, size - half_h, cx + half_w, size),
                2 => rectangle(0.0, cy - half_h, half_w, cy + half_h),
                _ => rectangle(size - half_w, cy - half_h, size, cy + half_h),
            }
        } else {
            rectangle(cx - half_w, cy - half_h, cx + half_w, cy + half_h)
        };
        let terminals = scene.vehicles.iter().chain(&scene.targets);
        if terminals.clone().all(|&(_, p)| !wall.contains_strictly(p)) {
            scene.obstacles.push((id, wall));
        }
    }
    scene.bounds = Some(Aabb {
        min: Point::new(0.0, 0.0),
        max: Point::new(size, size),
    });
    scene
}

/// `scene` without bounds but walled in by four overlapping frame rectangles whose inner
/// sides lie on the bounds: the plain way to keep paths in a box.
fn framed(scene: &Scene) -> Scene {
    let bounds = scene.bounds.unwrap();
    let (x0, y0, x1, y1) = (bounds.min.x, bounds.min.y, bounds.max.x, bounds.max.y);
    let f = 10.0 * (x1 - x0).max(y1 - y0);
    let mut framed = Scene {
        bounds: None,
        ..scene.clone()
    };
    framed.obstacles.extend([
        (1000, rectangle(x0 - f, y0 - f, x1 + f, y0)),
        (1001, rectangle(x0 - f, y1, x1 + f, y1 + f)),
        (1002, rectangle(x0 - f, y0 - f, x0, y1 + f)),
        (1003, rectangle(x1, y0 - f, x1 + f, y1 + f)),
    ]);
    framed
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// In bounds, every cost is the cost of the same scene walled in by a frame: dropping the
    /// corners outside the bounds loses no path and admits none that leaves them.
    #[test]
    fn bounds_give_the_costs_of_a_frame(seed in any::<u64>(), obstacles in 0usize..10) {
        let scene = scene_across_the_border(seed, obstacles);
        let bounded = VisibilityGraph::build(&scene).unwrap();
        let walled = VisibilityGraph::build(&framed(&scene)).unwrap();
        let (ours, theirs) = (CostMap::to_targets(&bounded), CostMap::to_targets(&walled));
        for from in ours.terminals() {
            for &(id, _) in &scene.targets {
                let to = NodeKey::Target(id);
                match (ours.cost(from, to), theirs.cost(from, to)) {
                    (None, None) => {}
                    (Some(a), Some(b)) => prop_assert!(
                        (a - b).abs() <= 1e-9 * a.max(1.0),
                        "{from} to {to}: {a} in bounds, {b} in the frame"
                    ),
                    (a, b) => prop_assert!(false, "{from} to {to}: {a:?} in bounds, {b:?} in the frame"),
                }
            }
        }
    }
}
