//! A cost map is exact for one version of one graph: it refuses a delta skipped, repeated or
//! of another graph, and a path or table read against another graph, instead of answering
//! from trees that no longer fit.

use uavplan_costmap::{CostMap, NodeKey, Scene, VisibilityGraph, WorldChange};
use uavplan_geom::{Point, Polygon};

fn scene() -> Scene {
    let square = Polygon::new(vec![
        Point::new(4.0, -1.0),
        Point::new(6.0, -1.0),
        Point::new(6.0, 1.0),
        Point::new(4.0, 1.0),
    ])
    .expect("a square");
    Scene {
        vehicles: vec![(1, Point::new(0.0, 0.0))],
        targets: vec![(1, Point::new(10.0, 0.0)), (2, Point::new(5.0, 5.0))],
        obstacles: vec![(1, square)],
        bounds: None,
    }
}

fn moved(x: f64) -> WorldChange {
    WorldChange::VehicleMoved {
        id: 1,
        position: Point::new(x, -3.0),
    }
}

#[test]
fn every_build_and_update_gives_a_new_version_and_a_refused_change_none() {
    let mut graph = VisibilityGraph::build(&scene()).unwrap();
    let again = VisibilityGraph::build(&scene()).unwrap();
    assert_ne!(
        graph.version(),
        again.version(),
        "two builds share a version"
    );
    let built = graph.version();
    let delta = graph.apply(&moved(1.0)).unwrap();
    assert_eq!(delta.versions(), (built, graph.version()));
    assert_ne!(graph.version(), built);
    let version = graph.version();
    let inside = WorldChange::VehicleMoved {
        id: 1,
        position: Point::new(5.0, 0.0),
    };
    assert!(graph.apply(&inside).is_err());
    assert_eq!(graph.version(), version);
}

#[test]
fn deltas_in_order_refresh_the_map_and_a_clone_shares_the_version_until_updated() {
    let graph = VisibilityGraph::build(&scene()).unwrap();
    let mut costs = CostMap::to_targets(&graph);
    assert_eq!(costs.version(), graph.version());
    // The map follows a clone of its graph: they were the same graph until the update.
    let mut copy = graph.clone();
    for x in [1.0, 2.0, 3.0] {
        let delta = copy.apply(&moved(x)).unwrap();
        costs.refresh(&copy, &delta);
    }
    assert_eq!(costs.version(), copy.version());
    let rebuilt = CostMap::to_targets(&VisibilityGraph::build(&copy.scene()).unwrap());
    assert!(costs.agrees_with(&rebuilt));
    let path = costs
        .path(&copy, NodeKey::Vehicle(1), NodeKey::Target(1))
        .unwrap();
    assert_eq!(path.waypoints.first(), Some(&Point::new(3.0, -3.0)));
}

#[test]
#[should_panic(expected = "give every delta once, in order")]
fn a_skipped_delta_is_refused() {
    let mut graph = VisibilityGraph::build(&scene()).unwrap();
    let mut costs = CostMap::compute(&graph);
    let _skipped = graph.apply(&moved(1.0)).unwrap();
    let delta = graph.apply(&moved(2.0)).unwrap();
    costs.refresh(&graph, &delta);
}

#[test]
#[should_panic(expected = "give every delta once, in order")]
fn a_delta_given_twice_is_refused() {
    let mut graph = VisibilityGraph::build(&scene()).unwrap();
    let mut costs = CostMap::compute(&graph);
    let delta = graph.apply(&moved(1.0)).unwrap();
    costs.refresh(&graph, &delta);
    costs.refresh(&graph, &delta);
}

#[test]
#[should_panic(expected = "give every delta once, in order")]
fn a_delta_with_another_graph_is_refused() {
    let mut graph = VisibilityGraph::build(&scene()).unwrap();
    let other = VisibilityGraph::build(&scene()).unwrap();
    let mut costs = CostMap::compute(&graph);
    let delta = graph.apply(&moved(1.0)).unwrap();
    costs.refresh(&other, &delta);
}

#[test]
#[should_panic(expected = "refresh the map with the graph's deltas first")]
fn a_path_on_an_updated_graph_is_refused() {
    let mut graph = VisibilityGraph::build(&scene()).unwrap();
    let costs = CostMap::to_targets(&graph);
    graph.apply(&moved(1.0)).unwrap();
    let _ = costs.path(&graph, NodeKey::Vehicle(1), NodeKey::Target(1));
}

#[test]
#[should_panic(expected = "refresh the map with the graph's deltas first")]
fn a_table_on_another_graph_is_refused() {
    let graph = VisibilityGraph::build(&scene()).unwrap();
    let other = VisibilityGraph::build(&scene()).unwrap();
    let _ = CostMap::compute(&graph).table(&other);
}
