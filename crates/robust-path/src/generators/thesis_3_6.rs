//! The random graphs of thesis sec. 3.6.3: nodes in the unit square, arcs whose cost ranges
//! from their length (in the thesis's cost unit, [`THESIS_3_6_COST_PER_LENGTH`]) up to ten
//! times it inside a region of high uncertainty.

use rand::RngExt;
use uavplan_geom::{Aabb, Point};

use super::connect::segment_meets_box;
use super::unit_square::{check_node_count, unit_square_problem};
use crate::{ArcCost, PlanError, RobustProblem};

/// Table 3.1: node count and mean arc count of the thesis's random graphs.
pub const TABLE_3_1: [(usize, usize); 6] = [
    (50, 262),
    (80, 466),
    (110, 625),
    (140, 746),
    (170, 1162),
    (200, 1609),
];

/// Cost of one unit of length in the graphs of sec. 3.6.3: an arc's lower cost is this times
/// its length.
///
/// Calibrated, not read: the thesis says only that an arc's cost is uniform on
/// `[c_l, gamma c_l]`, and SPEC reads `c_l` as the arc's length. But its Table 3.2 nominal
/// means (3.53 to 4.39, average 3.93 over 8 graphs of 200 nodes) are about 2.08 times what
/// unit-square lengths give on such graphs (1.89 on average over 128 of ours, from (0, 0) to
/// (1, 1)). The scale matters because alpha has the unit 1/cost: on lengths, `alpha = 3`
/// weighs variance half as much as the thesis's did, and ARSP barely leaves the nominal path
/// (sd -2% against the thesis's -8.92%). With the factor, which was fitted to the nominal
/// mean alone, the other numbers of Table 3.2 that depend on the scale land near the thesis's:
/// nominal sd 0.13 (thesis 0.08 to 0.24, average 0.14), ARSP sd -4% to -6% for +0.1% mean
/// over 64 graphs (thesis, 8 graphs: -8.92% for +0.29%, with a spread of 0 to -27%).
/// Bertsimas-Sim and RDSP do not depend on the scale (their choice is invariant under it).
pub const THESIS_3_6_COST_PER_LENGTH: f64 = 2.08;

/// The square of high uncertainty, (0.4, 0.5)-(0.8, 0.9).
pub fn high_uncertainty_region() -> Aabb {
    Aabb {
        min: Point::new(0.4, 0.5),
        max: Point::new(0.8, 0.9),
    }
}

/// The arc count for `nodes` nodes: Table 3.1's mean where the table has the size; between
/// its sizes, linear interpolation (rounded); outside them, the average degree of the nearest
/// end (262/50 below, 1609/200 above). Always at least `nodes - 1`, at most all pairs.
pub fn table_3_1_arc_count(nodes: usize) -> usize {
    let (first, last) = (TABLE_3_1[0], TABLE_3_1[TABLE_3_1.len() - 1]);
    let count = if nodes <= first.0 {
        (first.1 as f64 * nodes as f64 / first.0 as f64).round() as usize
    } else if nodes >= last.0 {
        (last.1 as f64 * nodes as f64 / last.0 as f64).round() as usize
    } else {
        let k = TABLE_3_1
            .iter()
            .position(|&(n, _)| n >= nodes)
            .expect("inside the table");
        let ((n0, a0), (n1, a1)) = (TABLE_3_1[k - 1], TABLE_3_1[k]);
        let t = (nodes - n0) as f64 / (n1 - n0) as f64;
        (a0 as f64 + t * (a1 as f64 - a0 as f64)).round() as usize
    };
    count.clamp(nodes.saturating_sub(1), nodes * nodes.saturating_sub(1) / 2)
}

/// What [`thesis_3_6`] generates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thesis36Params {
    /// Number of nodes, origin and goal included (at least 2).
    pub nodes: usize,
    /// Number of (undirected) arcs.
    pub arcs: usize,
    /// Lower cost per unit of length (positive; 1 gives plain lengths).
    pub cost_per_length: f64,
    /// Seed: the same parameters give the same graph.
    pub seed: u64,
}

impl Thesis36Params {
    /// `nodes` nodes with [`table_3_1_arc_count`] arcs, costs in the thesis's unit
    /// ([`THESIS_3_6_COST_PER_LENGTH`]).
    pub fn new(nodes: usize, seed: u64) -> Thesis36Params {
        Thesis36Params {
            nodes,
            arcs: table_3_1_arc_count(nodes),
            cost_per_length: THESIS_3_6_COST_PER_LENGTH,
            seed,
        }
    }
}

/// A random graph of sec. 3.6.3.
///
/// - Nodes: the origin, node 0, at (0, 0); the goal, the last node, at (1, 1); the others
///   uniform in the unit square. (The thesis does not place the origin and goal; opposite
///   corners make every path cross the square, as in sec. 3.7.)
/// - Arcs, undirected: the Euclidean minimum spanning tree, then the shortest other pairs
///   until `arcs` (see [`super::spanning_tree_plus_shortest_pairs`]), so the graph is
///   connected and the count is exact.
/// - Costs: lower = `cost_per_length` * length (see [`THESIS_3_6_COST_PER_LENGTH`] for why
///   the thesis's unit is not the plain length); upper = gamma * lower with gamma uniform on
///   [1, 10] for an arc that meets the [`high_uncertainty_region`] and on [1, 3] elsewhere
///   (SPEC "Chapter 3").
///
/// Errors: fewer than 2 nodes; `cost_per_length` not positive and finite.
pub fn thesis_3_6(params: &Thesis36Params) -> Result<RobustProblem, PlanError> {
    check_node_count(params.nodes)?;
    if !(params.cost_per_length.is_finite() && params.cost_per_length > 0.0) {
        return Err(PlanError::InvalidParameter {
            name: "cost_per_length",
            value: params.cost_per_length,
            requirement: "finite and > 0",
        });
    }
    let region = high_uncertainty_region();
    Ok(unit_square_problem(
        params.nodes,
        params.arcs,
        params.seed,
        |rng, from, to| {
            let lower = params.cost_per_length * (from - to).norm();
            let spread = if segment_meets_box(from, to, region) {
                10.0
            } else {
                3.0
            };
            let gamma = rng.random_range(1.0..=spread);
            ArcCost::Interval {
                lower,
                upper: gamma * lower,
            }
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(nodes: usize, arcs: usize) {
        assert_eq!(table_3_1_arc_count(nodes), arcs, "{nodes} nodes");
    }

    #[test]
    fn arc_counts_follow_table_3_1() {
        for (n, a) in TABLE_3_1 {
            check(n, a);
        }
        check(65, 364);
        check(300, 2414);
        check(20, 105);
        // 52 by degree, but 10 nodes have only 45 pairs.
        check(10, 45);
        check(3, 3);
        check(1, 0);
    }

    #[test]
    fn graphs_are_seeded_connected_and_uncertain_in_the_square() {
        let params = Thesis36Params::new(50, 3);
        let problem = thesis_3_6(&params).unwrap();
        assert_eq!(problem, thesis_3_6(&params).unwrap());
        let g = problem.graph();
        assert_eq!((g.node_count(), g.arc_count()), (50, 262));
        assert_eq!(g.position(0), Some(Point::new(0.0, 0.0)));
        assert_eq!(g.position(49), Some(Point::new(1.0, 1.0)));
        assert!(g.connects(problem.origin(), problem.goal()));
        for arc in g.arcs() {
            let ratio = arc.upper() / arc.lower();
            let (p, q) = (
                g.position(arc.from()).unwrap(),
                g.position(arc.to()).unwrap(),
            );
            let limit = if segment_meets_box(p, q, high_uncertainty_region()) {
                10.0
            } else {
                3.0
            };
            assert!((1.0..=limit + 1e-12).contains(&ratio), "ratio {ratio}");
        }
        assert_ne!(problem, thesis_3_6(&Thesis36Params::new(50, 4)).unwrap());
        assert!(thesis_3_6(&Thesis36Params::new(1, 0)).is_err());
        // The pair list is O(n^2): refused before it is allocated.
        let too_many = thesis_3_6(&Thesis36Params::new(
            super::super::MAX_GENERATED_NODES + 1,
            0,
        ));
        assert_eq!(
            too_many.unwrap_err().to_string(),
            "nodes is 5001, but it must be from 2 to 5000"
        );
    }

    #[test]
    fn lower_costs_are_lengths_in_the_cost_unit() {
        let mut params = Thesis36Params::new(40, 9);
        let thesis = thesis_3_6(&params).unwrap();
        params.cost_per_length = 1.0;
        let plain = thesis_3_6(&params).unwrap();
        for (scaled, arc) in thesis.graph().arcs().iter().zip(plain.graph().arcs()) {
            let g = plain.graph();
            let length = (g.position(arc.from()).unwrap() - g.position(arc.to()).unwrap()).norm();
            assert!((arc.lower() - length).abs() <= 1e-15 * length.max(1.0));
            let ratio = scaled.lower() / arc.lower();
            assert!(
                (ratio - THESIS_3_6_COST_PER_LENGTH).abs() < 1e-12,
                "ratio {ratio}"
            );
            // The same gamma: the scale changes the unit, not the shape of the uncertainty.
            let gammas = (scaled.upper() / scaled.lower(), arc.upper() / arc.lower());
            assert!((gammas.0 - gammas.1).abs() < 1e-12);
        }
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            params.cost_per_length = bad;
            assert!(thesis_3_6(&params).is_err(), "{bad}");
        }
    }
}
