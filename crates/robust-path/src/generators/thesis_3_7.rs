//! The 250-node example of thesis sec. 3.7: travel times of about 0.19 on every arc, ten
//! times the usual uncertainty on the arcs through a few regions.

use rand::RngExt;
use uavplan_geom::{Aabb, Point};

use super::connect::segment_meets_box;
use super::unit_square::{check_node_count, unit_square_problem};
use crate::graph::SQRT_3;
use crate::{ArcCost, PlanError, RobustProblem};

/// What [`thesis_3_7`] generates. [`Thesis37Params::thesis`] gives the thesis's numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Thesis37Params {
    /// Number of nodes, origin and goal included (at least 2).
    pub nodes: usize,
    /// Number of (undirected) arcs.
    pub arcs: usize,
    /// Centre of the mean arc cost (0.19).
    pub mean_centre: f64,
    /// Half-width of the mean arc cost (0.0285): means are uniform on centre -+ this.
    pub mean_half_width: f64,
    /// Base standard deviation `sigma` (0.0089).
    pub sigma: f64,
    /// Largest relative extra `Delta sigma / sigma` (0.05): sigma is `sigma (1 + u)`, `u`
    /// uniform on `[0, this)`.
    pub sigma_extra: f64,
    /// Factor on sigma for the uncertain arcs (10).
    pub uncertain_factor: f64,
    /// Regions of high uncertainty: an arc that meets one is uncertain.
    pub regions: Vec<Aabb>,
    /// Seed: the same parameters give the same graph.
    pub seed: u64,
}

impl Thesis37Params {
    /// The thesis's numbers (250 nodes, means 0.19 -+ 0.0285, sigma 0.0089 (1 + up to 5%),
    /// ten times on uncertain arcs) and our layout: 1300 arcs, so that a path from corner to
    /// corner takes about 16 arcs as the thesis's (2.97 / 0.19), and three 0.2-wide squares
    /// of high uncertainty along the diagonal, which the nominal path tends to cross and a
    /// robust path can go around.
    ///
    /// With seed 1 the graph behaves like the thesis's (Table 3.3): 4 distinct ARSP paths
    /// for alpha in [0, 50], the last with about 85% less standard deviation for about 2%
    /// more mean.
    pub fn thesis(seed: u64) -> Thesis37Params {
        let square = |x: f64, y: f64, half: f64| Aabb {
            min: Point::new(x - half, y - half),
            max: Point::new(x + half, y + half),
        };
        Thesis37Params {
            nodes: 250,
            arcs: 1300,
            mean_centre: 0.19,
            mean_half_width: 0.0285,
            sigma: 0.0089,
            sigma_extra: 0.05,
            uncertain_factor: 10.0,
            regions: vec![
                square(0.25, 0.25, 0.1),
                square(0.5, 0.5, 0.1),
                square(0.75, 0.75, 0.1),
            ],
            seed,
        }
    }
}

/// The random graph of sec. 3.7.
///
/// - Nodes: the origin, node 0, at (0, 0); the goal, the last node, at (1, 1); the others
///   uniform in the unit square.
/// - Arcs, undirected: the same connection rule as [`super::thesis_3_6()`].
/// - Costs, as moments: the mean is uniform on `mean_centre -+ mean_half_width`, whatever the
///   arc's length (it is a travel time); sigma is `sigma (1 + u)`, times `uncertain_factor`
///   for an arc meeting a region. The thesis's numbers allow a uniform cost to dip below zero
///   by a hair (a mean of 0.1615 with sigma 0.0935); such a mean is raised to `sqrt(3) sigma`.
///
/// The thesis does not give the graph's layout or its regions (Fig. 3-11 only draws them), so
/// [`Thesis37Params::thesis`] chooses them.
///
/// Errors: fewer than 2 nodes; a cost parameter negative or not finite.
pub fn thesis_3_7(params: &Thesis37Params) -> Result<RobustProblem, PlanError> {
    check_node_count(params.nodes)?;
    for (name, value) in [
        ("mean_centre", params.mean_centre),
        ("mean_half_width", params.mean_half_width),
        ("sigma", params.sigma),
        ("sigma_extra", params.sigma_extra),
        ("uncertain_factor", params.uncertain_factor),
    ] {
        PlanError::check_non_negative(name, value)?;
    }
    Ok(unit_square_problem(
        params.nodes,
        params.arcs,
        params.seed,
        |rng, from, to| {
            let uncertain = params
                .regions
                .iter()
                .any(|&r| segment_meets_box(from, to, r));
            let mean =
                params.mean_centre + params.mean_half_width * (2.0 * rng.random::<f64>() - 1.0);
            let mut sigma = params.sigma * (1.0 + params.sigma_extra * rng.random::<f64>());
            if uncertain {
                sigma *= params.uncertain_factor;
            }
            ArcCost::Moments {
                mean: mean.max(SQRT_3 * sigma),
                sigma,
            }
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_numbers() {
        let params = Thesis37Params::thesis(1);
        let problem = thesis_3_7(&params).unwrap();
        let g = problem.graph();
        assert_eq!((g.node_count(), g.arc_count()), (250, 1300));
        assert_eq!(g.position(problem.goal()), Some(Point::new(1.0, 1.0)));
        let mut uncertain = 0;
        for arc in g.arcs() {
            assert!((0.19 - 0.0285..=0.19 + 0.0285).contains(&arc.mean()));
            let base = arc.sigma() / 0.0089;
            if base > 2.0 {
                uncertain += 1;
                assert!((10.0..10.5).contains(&base), "sigma factor {base}");
            } else {
                assert!((1.0..1.05).contains(&base), "sigma factor {base}");
            }
        }
        assert!(
            uncertain > 50 && uncertain < 500,
            "{uncertain} uncertain arcs"
        );
        assert_eq!(problem, thesis_3_7(&params).unwrap());
    }

    #[test]
    fn seed_1_has_four_arsp_paths_like_table_3_3() {
        let problem = thesis_3_7(&Thesis37Params::thesis(1)).unwrap();
        let g = problem.graph();
        let mut paths: Vec<crate::Path> = Vec::new();
        for step in 0..=200 {
            let alpha = 0.25 * step as f64;
            let path = crate::arsp(g, problem.goal(), alpha)
                .unwrap()
                .path_from(problem.origin())
                .unwrap();
            if paths.last() != Some(&path) {
                paths.push(path);
            }
        }
        assert_eq!(paths.len(), 4);
        let first = crate::path_stats(g, &paths[0]);
        let last = crate::path_stats(g, &paths[3]);
        assert!(last.sigma() < 0.2 * first.sigma());
        assert!(last.mean < 1.05 * first.mean);
    }
}
