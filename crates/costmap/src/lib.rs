//! Incremental visibility graph and cost map among vehicles and targets (thesis ch. 2).
//!
//! The cost map is what the task assigner reads: for every ordered pair of vehicles and
//! targets, the length of the shortest obstacle-avoiding path and its waypoints. It is computed
//! in two phases, as in the thesis (sec. 2.2): a [`VisibilityGraph`] over vehicles, targets and
//! obstacle corners, then Dijkstra from every vehicle and target ([`CostMap::compute`]), or
//! from every target only, which is all a task assigner reads ([`CostMap::to_targets`]).
//!
//! Both phases are incremental. [`VisibilityGraph::apply`] updates the graph for one
//! [`WorldChange`] (the six events of sec. 2.1) touching only what sec. 2.2 says the event
//! touches, and returns the [`GraphDelta`]; [`VisibilityGraph::update_terminals`] does the
//! same for a replan's batch of visited targets, lost vehicles and moved vehicles in one
//! pass. [`CostMap::refresh`] then repairs only the Dijkstra rows the delta can affect. After
//! any sequence of changes both equal a rebuild from scratch (property-tested). Every build
//! and update gives the graph a new [`GraphVersion`]; a cost map knows the version it is exact
//! for, and panics when given a delta out of order or a graph it does not belong to, rather
//! than answer from trees that no longer fit.
//!
//! Two choices, both allowed by SPEC "Chapter 2", make the graph smaller than the thesis's
//! without changing any shortest path:
//! - only *convex* corners are nodes (a shortest path never bends at a reflex or straight
//!   vertex);
//! - an edge ending at a corner is kept only when it is *tangent* there: the corner's two
//!   neighbouring vertices lie on one closed side of the edge's line. A shortest path that
//!   bends at a corner is tangent to the obstacle there, so pruning the rest loses nothing.
//!
//! Vehicles and targets are path end points only: a path never passes *through* another
//! vehicle or target, so removing a target never lengthens another pair's path.
//!
//! ```
//! use uavplan_costmap::{CostMap, NodeKey, Scene, VisibilityGraph, WorldChange};
//! use uavplan_geom::{Point, Polygon};
//!
//! let wall = Polygon::new(vec![
//!     Point::new(4.0, -1.0),
//!     Point::new(6.0, -1.0),
//!     Point::new(6.0, 5.0),
//!     Point::new(4.0, 5.0),
//! ])?;
//! let scene = Scene {
//!     vehicles: vec![(1, Point::new(0.0, 0.0))],
//!     targets: vec![(7, Point::new(10.0, 0.0))],
//!     obstacles: vec![(1, wall)],
//!     bounds: None,
//! };
//! let mut graph = VisibilityGraph::build(&scene)?;
//! let mut costs = CostMap::compute(&graph);
//! let around = costs.cost(NodeKey::Vehicle(1), NodeKey::Target(7)).unwrap();
//! assert!(around > 10.0);
//!
//! // The wall turns out not to be there: update incrementally.
//! let delta = graph.apply(&WorldChange::RemoveObstacle(1))?;
//! costs.refresh(&graph, &delta);
//! assert_eq!(costs.cost(NodeKey::Vehicle(1), NodeKey::Target(7)), Some(10.0));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod build;
mod costmap;
mod dijkstra;
mod error;
mod graph;
mod incremental;
mod node;
mod parallel;
pub mod random_scene;
mod scene;

pub use costmap::{CostMap, CostTable, RefreshStats, Roots, TerminalPath};
pub use error::CostmapError;
pub use graph::{Edge, GraphDelta, GraphVersion, VisibilityGraph};
pub use node::{NodeIndex, NodeKey};
pub use scene::{Scene, WorldChange};
