//! The frame shared by the random graphs of secs. 3.6.3 and 3.7: seeded nodes in the unit
//! square from the origin's corner to the goal's, joined by
//! [`spanning_tree_plus_shortest_pairs`], each arc costed by the generator's own rule.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use uavplan_geom::Point;

use super::connect::spanning_tree_plus_shortest_pairs;
use crate::{ArcCost, ArcInput, PlanError, RobustProblem, UncertainGraph};

/// The most nodes a unit-square graph may have. Its connection rule looks at every pair
/// ([`spanning_tree_plus_shortest_pairs`] sorts them by length: O(n^2) memory, some 300 MB at
/// 5,000 nodes, 1.2 GB at 10,000); the thesis's graphs have at most 300.
pub const MAX_GENERATED_NODES: usize = 5_000;

// `check_node_count`'s message writes the bound out.
const _: () = assert!(MAX_GENERATED_NODES == 5_000);

/// Checks that a unit-square graph has room for its origin and goal (at least 2 nodes) and
/// at most [`MAX_GENERATED_NODES`].
pub(super) fn check_node_count(nodes: usize) -> Result<(), PlanError> {
    if !(2..=MAX_GENERATED_NODES).contains(&nodes) {
        return Err(PlanError::InvalidParameter {
            name: "nodes",
            value: nodes as f64,
            requirement: "from 2 to 5000",
        });
    }
    Ok(())
}

/// A seeded random graph in the unit square, undirected, from node 0 to the last node.
///
/// - Nodes: the origin, node 0, at (0, 0); the goal, node `nodes - 1`, at (1, 1); the others
///   uniform in the unit square, drawn first from the generator seeded with `seed`.
/// - Arcs: [`spanning_tree_plus_shortest_pairs`] up to `arcs`, each costed in order by
///   `cost(rng, from, to)` with the same generator and the positions of its ends.
///
/// `nodes` must pass [`check_node_count`] and `cost` must give valid costs.
pub(super) fn unit_square_problem(
    nodes: usize,
    arcs: usize,
    seed: u64,
    mut cost: impl FnMut(&mut ChaCha8Rng, Point, Point) -> ArcCost,
) -> RobustProblem {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut points = vec![Point::new(0.0, 0.0)];
    for _ in 1..nodes - 1 {
        points.push(Point::new(rng.random::<f64>(), rng.random::<f64>()));
    }
    points.push(Point::new(1.0, 1.0));
    let arcs = spanning_tree_plus_shortest_pairs(&points, arcs)
        .into_iter()
        .map(|(from, to)| ArcInput {
            from,
            to,
            cost: cost(&mut rng, points[from], points[to]),
        })
        .collect();
    let graph = UncertainGraph::new(points.into_iter().map(Some).collect(), false, arcs)
        .expect("generated costs are valid");
    RobustProblem::new(graph, 0, nodes - 1).expect("origin and goal are nodes")
}
