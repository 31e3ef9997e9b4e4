//! An uncertain graph from a cost-map visibility graph, with a rule that gives each edge its
//! mean and standard deviation.

use uavplan_costmap::{NodeKey, VisibilityGraph};
use uavplan_geom::Point;

use crate::{ArcCost, ArcInput, GraphError, UncertainGraph};

/// An uncertain graph made from a visibility graph, with what each node stands for: what
/// [`UncertainGraph::from_visibility_graph`] returns.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyedUncertainGraph {
    /// The graph: node `i` is `keys[i]`, placed where the visibility graph has it.
    pub graph: UncertainGraph,
    /// Each node's vehicle, target or corner, in the visibility graph's canonical order.
    pub keys: Vec<NodeKey>,
}

impl KeyedUncertainGraph {
    /// The node of `key`, if the graph has it.
    pub fn node(&self, key: NodeKey) -> Option<usize> {
        // Keys are in canonical (sorted) order.
        self.keys.binary_search(&key).ok()
    }
}

impl UncertainGraph {
    /// The undirected uncertain graph of `visibility`: one node per live node (in canonical
    /// order, see [`NodeKey`]), one arc per edge (in [`VisibilityGraph::edges`] order), with
    /// `(mean, sigma) = rule(a, b, length)` for the edge from `a` to `b`.
    ///
    /// The edges are the visibility graph's, which keeps only the edges a *shortest* path
    /// can use (between convex corners, tangent at both ends; see
    /// `uavplan_costmap::VisibilityGraph`). That loses no shortest path, but when `rule`'s
    /// variance is not proportional to length (a high-uncertainty region beside the
    /// straight line), the robust optimum over every obstacle-free segment may use an edge
    /// that is not here: a robust path planned on this graph is optimal among the paths
    /// along its edges.
    ///
    /// Errors: the rule gives a mean or sigma that [`UncertainGraph::new`] refuses; the error
    /// names the arc by its index in edge order.
    pub fn from_visibility_graph(
        visibility: &VisibilityGraph,
        rule: impl Fn(Point, Point, f64) -> (f64, f64),
    ) -> Result<KeyedUncertainGraph, GraphError> {
        let nodes = visibility.nodes();
        let keys: Vec<NodeKey> = nodes.iter().map(|n| n.0).collect();
        let positions = nodes.iter().map(|n| Some(n.2)).collect();
        let index = |key: NodeKey| keys.binary_search(&key).expect("an edge joins live nodes");
        let arcs = visibility
            .edges()
            .into_iter()
            .map(|(a, b, length)| {
                let (from, to) = (index(a), index(b));
                let (mean, sigma) = rule(nodes[from].2, nodes[to].2, length);
                ArcInput {
                    from,
                    to,
                    cost: ArcCost::Moments { mean, sigma },
                }
            })
            .collect();
        Ok(KeyedUncertainGraph {
            graph: UncertainGraph::new(positions, false, arcs)?,
            keys,
        })
    }
}

#[cfg(test)]
mod tests {
    use uavplan_costmap::Scene;
    use uavplan_geom::Polygon;

    use super::*;
    use crate::arsp_route;

    #[test]
    fn visibility_edges_become_uncertain_arcs() {
        let wall = Polygon::new(vec![
            Point::new(4.0, -1.0),
            Point::new(6.0, -1.0),
            Point::new(6.0, 5.0),
            Point::new(4.0, 5.0),
        ])
        .unwrap();
        let scene = Scene {
            vehicles: vec![(1, Point::new(0.0, 0.0))],
            targets: vec![(7, Point::new(10.0, 0.0))],
            obstacles: vec![(1, wall)],
            bounds: None,
        };
        let visibility = VisibilityGraph::build(&scene).unwrap();
        // Travel below the wall (y < 0) is uncertain.
        let keyed = UncertainGraph::from_visibility_graph(&visibility, |a, b, length| {
            let sigma = if a.y.min(b.y) < 0.0 {
                0.2 * length
            } else {
                0.01 * length
            };
            (length, sigma)
        })
        .unwrap();
        assert_eq!(keyed.graph.node_count(), visibility.node_count());
        assert_eq!(keyed.graph.arc_count(), visibility.edge_count());
        let origin = keyed.node(NodeKey::Vehicle(1)).unwrap();
        let goal = keyed.node(NodeKey::Target(7)).unwrap();
        let nominal = arsp_route(&keyed.graph, origin, goal, 0.0)
            .unwrap()
            .unwrap();
        let robust = arsp_route(&keyed.graph, origin, goal, 10.0)
            .unwrap()
            .unwrap();
        let lowest = |route: &crate::ArspRoute| {
            route
                .path
                .nodes()
                .iter()
                .map(|&n| keyed.graph.position(n).unwrap().y)
                .fold(f64::INFINITY, f64::min)
        };
        // Nominally under the wall (2 m of detour against 10); robustly over it.
        assert!(lowest(&nominal) < 0.0);
        assert_eq!(lowest(&robust), 0.0);
        assert!(robust.mean > nominal.mean && robust.variance < nominal.variance);

        let e =
            UncertainGraph::from_visibility_graph(&visibility, |_, _, l| (l, -1.0)).unwrap_err();
        assert!(matches!(
            e,
            GraphError::Negative {
                arc: 0,
                quantity: "sigma",
                ..
            }
        ));
    }
}
