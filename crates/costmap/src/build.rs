//! Building the visibility graph from scratch: the fast builder and the plain oracle.

use uavplan_geom::{Obstacles, Polygon, is_within_coordinate_range, segment_enters_interior};

use crate::graph::{GraphVersion, Node, corner_nodes, tangent_at_both};
use crate::parallel::flat_map_range;
use crate::{CostmapError, NodeIndex, NodeKey, Scene, VisibilityGraph};

impl VisibilityGraph {
    /// Builds the graph of `scene` from scratch.
    ///
    /// Every pair of nodes is considered, in parallel (rayon); the tangency test discards most
    /// pairs at the cost of two orientation tests. The rest are tested from the view of their
    /// first node ([`uavplan_geom::View`], made once per node), which settles most obstacles
    /// with a few comparisons and skips the convex obstacles of corner ends (an edge tangent
    /// at a corner of a convex obstacle cannot enter it).
    pub fn build(scene: &Scene) -> Result<VisibilityGraph, CostmapError> {
        let mut graph = VisibilityGraph::with_nodes(scene)?;
        let n = graph.slots.len() as NodeIndex;
        let pairs = (n as usize) * (n as usize) / 2;
        let edges = flat_map_range(n, pairs, |a| {
            let graph = &graph;
            let view = graph.obstacles.view_from(graph.node(a).position);
            ((a + 1)..n).filter_map(move |b| graph.edge_allowed_in(&view, a, b).then_some((a, b)))
        });
        for (a, b) in edges {
            graph.add_edge(a, b);
        }
        graph.version = GraphVersion::new();
        Ok(graph)
    }

    /// The test oracle: the same graph by the plainest method, O(N^2 V) for N nodes and V
    /// obstacle vertices, every pair against every obstacle, no spatial index, one thread.
    pub fn build_naive(scene: &Scene) -> Result<VisibilityGraph, CostmapError> {
        let mut graph = VisibilityGraph::with_nodes(scene)?;
        let n = graph.slots.len() as NodeIndex;
        for a in 0..n {
            for b in (a + 1)..n {
                let (na, nb) = (graph.node(a), graph.node(b));
                let visible = graph
                    .obstacles
                    .polygons()
                    .iter()
                    .all(|polygon| !segment_enters_interior(na.position, nb.position, polygon));
                if visible && tangent_at_both(na, nb) {
                    graph.add_edge(a, b);
                }
            }
        }
        graph.version = GraphVersion::new();
        Ok(graph)
    }

    /// A graph holding the scene's obstacles and nodes, without edges; validates the scene.
    fn with_nodes(scene: &Scene) -> Result<VisibilityGraph, CostmapError> {
        let mut graph = VisibilityGraph::default();
        if let Some(bounds) = scene.bounds {
            let corner_in_range = |p: uavplan_geom::Point| is_within_coordinate_range(p.x, p.y);
            if !(corner_in_range(bounds.min)
                && corner_in_range(bounds.max)
                && bounds.min.x <= bounds.max.x
                && bounds.min.y <= bounds.max.y)
            {
                return Err(CostmapError::InvalidBounds(bounds));
            }
            graph.bounds = Some(bounds);
        }
        let mut by_id: Vec<&(u32, Polygon)> = scene.obstacles.iter().collect();
        by_id.sort_by_key(|(id, _)| *id);
        if let Some(pair) = by_id.windows(2).find(|pair| pair[0].0 == pair[1].0) {
            return Err(CostmapError::DuplicateObstacle(pair[0].0));
        }
        for (id, polygon) in &by_id {
            VisibilityGraph::check_obstacle_range(*id, polygon)?;
        }
        graph.obstacle_ids = by_id.iter().map(|(id, _)| *id).collect();
        graph.obstacles =
            Obstacles::new(by_id.iter().map(|(_, polygon)| polygon.clone()).collect());
        let mut terminals: Vec<(NodeKey, uavplan_geom::Point)> = scene
            .vehicles
            .iter()
            .map(|&(id, p)| (NodeKey::Vehicle(id), p))
            .chain(
                scene
                    .targets
                    .iter()
                    .map(|&(id, p)| (NodeKey::Target(id), p)),
            )
            .collect();
        terminals.sort_by_key(|t| t.0);
        for pair in terminals.windows(2) {
            if pair[0].0 == pair[1].0 {
                return Err(CostmapError::DuplicateNode(pair[0].0));
            }
        }
        for &(key, position) in &terminals {
            graph.check_free(key, position)?;
        }
        for (key, position) in terminals {
            graph.insert_node(Node::terminal(key, position));
        }
        let corners: Vec<Node> = graph
            .polygons()
            .flat_map(|(id, polygon)| corner_nodes(id, polygon, graph.bounds))
            .collect();
        for corner in corners {
            graph.insert_node(corner);
        }
        graph.index_corners();
        Ok(graph)
    }
}
