//! The rule that turns a scenario's regions of uncertainty into the uncertainty of each arc
//! of the visibility graph, for robust planning with ARSP (thesis sec. 3.1 and 3.5).
//!
//! An arc's mean cost is its length. Each region (an [`UncertaintyRegion`], or a SAM site
//! with [`SamRisk::Risk`]) has a standard deviation `sigma` of cost per unit length: a
//! length `l` of the arc inside the region adds `sigma * l` to the arc's standard deviation.
//! Within one arc the stretches are fully correlated (one arc is one flight through the
//! weather or the threat), and different arcs are independent, as ARSP assumes (thesis
//! sec. 3.2). Overlapping regions add their sigmas. Running along a region's edge is not
//! inside it.
//!
//! Like every uncertain arc of `uavplan-robust-path`, the cost is read as uniform on
//! `mean -+ sqrt(3) sigma`, which must not go below zero: so a region's sigma is at most
//! [`MAX_SIGMA`] (`1/sqrt(3)`, checked by the scenario validation), and where overlapping
//! regions would add up to more, an arc's sigma is capped at `length * MAX_SIGMA`.

use uavplan_costmap::VisibilityGraph;
use uavplan_geom::{Point, Polygon, PolygonError};
use uavplan_robust_path::{GraphError, KeyedUncertainGraph, UncertainGraph};

use crate::{SamRisk, Scenario, UncertaintyRegion};

/// The largest sigma per unit length: `1/sqrt(3)`, at which the uniform cost of an arc
/// wholly inside the region spans `[0, 2 * length]`.
pub const MAX_SIGMA: f64 = 0.577_350_269_189_625_8;

/// The regions of uncertainty of a world, as polygons with their sigma per unit length.
///
/// ```
/// use uavplan_geom::{Point, Polygon};
/// use uavplan_mission::UncertaintyField;
///
/// let square = Polygon::new(vec![
///     Point::new(0.0, 0.0),
///     Point::new(2.0, 0.0),
///     Point::new(2.0, 2.0),
///     Point::new(0.0, 2.0),
/// ])?;
/// let field = UncertaintyField::new(vec![(square, 0.25)]);
/// // 2 units inside at sigma 0.25 per unit: standard deviation 0.5, variance 0.25.
/// let sigma = field.sigma(Point::new(-1.0, 1.0), Point::new(3.0, 1.0));
/// assert!((sigma - 0.5).abs() < 1e-12);
/// # Ok::<(), uavplan_geom::PolygonError>(())
/// ```
#[derive(Clone, Debug, Default)]
pub struct UncertaintyField {
    regions: Vec<(Polygon, f64)>,
}

impl UncertaintyField {
    /// A field of these `(polygon, sigma)` regions. Sigmas are taken as given: the scenario
    /// validation checks they are finite and in `[0, MAX_SIGMA]`.
    pub fn new(regions: Vec<(Polygon, f64)>) -> UncertaintyField {
        UncertaintyField { regions }
    }

    /// The field of a scenario: its uncertainty regions, then its risk SAM sites. An invalid
    /// polygon is returned as the error of that region or site (the loaders validate first).
    pub fn of_scenario(scenario: &Scenario) -> Result<UncertaintyField, (u32, PolygonError)> {
        let regions = scenario
            .uncertainty_regions
            .iter()
            .map(|r: &UncertaintyRegion| r.polygon().map(|p| (p, r.sigma)).map_err(|e| (r.id, e)));
        let sam_sites = scenario
            .sam_sites
            .iter()
            .filter_map(|site| match site.risk {
                SamRisk::NoFly => None,
                SamRisk::Risk { sigma } => {
                    Some(site.polygon().map(|p| (p, sigma)).map_err(|e| (site.id, e)))
                }
            });
        Ok(UncertaintyField {
            regions: regions.chain(sam_sites).collect::<Result<_, _>>()?,
        })
    }

    /// Whether no region adds any uncertainty.
    pub fn is_empty(&self) -> bool {
        self.regions.iter().all(|(_, sigma)| *sigma == 0.0)
    }

    /// The regions, as `(polygon, sigma)`.
    pub fn regions(&self) -> &[(Polygon, f64)] {
        &self.regions
    }

    /// The standard deviation of the cost of the arc `a`-`b`: the sum over regions of sigma
    /// times the length of the arc inside the region, capped at `MAX_SIGMA` times the arc's
    /// length.
    pub fn sigma(&self, a: Point, b: Point) -> f64 {
        let sum: f64 = self
            .regions
            .iter()
            .map(|(polygon, sigma)| sigma * polygon.length_inside(a, b))
            .sum();
        sum.min(MAX_SIGMA * (b - a).norm())
    }

    /// The variance of the cost of the arc `a`-`b`: [`UncertaintyField::sigma`] squared.
    pub fn variance(&self, a: Point, b: Point) -> f64 {
        self.sigma(a, b).powi(2)
    }

    /// The mean and standard deviation of the arc `a`-`b` of length `length`.
    pub fn moments(&self, a: Point, b: Point, length: f64) -> (f64, f64) {
        (length, self.sigma(a, b))
    }

    /// The visibility graph with every edge made uncertain by this rule, for ARSP.
    pub fn uncertain_graph(
        &self,
        graph: &VisibilityGraph,
    ) -> Result<KeyedUncertainGraph, GraphError> {
        UncertainGraph::from_visibility_graph(graph, |a, b, length| self.moments(a, b, length))
    }
}

#[cfg(test)]
mod tests {
    use super::UncertaintyField;
    use crate::Scenario;
    use proptest::prelude::*;
    use uavplan_geom::{Point, Polygon};

    fn square(x0: f64, y0: f64, side: f64) -> Polygon {
        Polygon::new(vec![
            Point::new(x0, y0),
            Point::new(x0 + side, y0),
            Point::new(x0 + side, y0 + side),
            Point::new(x0, y0 + side),
        ])
        .unwrap()
    }

    #[test]
    fn overlapping_regions_add_and_edges_do_not_count() {
        let field =
            UncertaintyField::new(vec![(square(0., 0., 2.), 0.1), (square(1., 0., 2.), 0.2)]);
        // y = 1 from x = -1 to 4: 2 inside the first (sigma 0.1), 2 inside the second (0.2).
        let s = field.sigma(Point::new(-1., 1.), Point::new(4., 1.));
        assert!((s - (0.1 * 2.0 + 0.2 * 2.0)).abs() < 1e-12);
        let v = field.variance(Point::new(-1., 1.), Point::new(4., 1.));
        assert!((v - s * s).abs() < 1e-12);
        // Where overlapping sigmas add past the cap, the arc's sigma is capped.
        let field =
            UncertaintyField::new(vec![(square(0., 0., 2.), 0.5), (square(0., 0., 2.), 0.5)]);
        let capped = field.sigma(Point::new(0.5, 1.), Point::new(1.5, 1.));
        assert_eq!(capped, super::MAX_SIGMA);
        // Along the bottom edge of both: nothing.
        assert_eq!(field.variance(Point::new(-1., 0.), Point::new(4., 0.)), 0.0);
        assert!(!field.is_empty());
        assert!(UncertaintyField::new(vec![(square(0., 0., 1.), 0.0)]).is_empty());
    }

    #[test]
    fn risk_sam_sites_are_regions_and_no_fly_sites_are_not() {
        let text = r#"(
            name: "sam",
            world: (min: (0.0, 0.0), max: (100.0, 100.0)),
            vehicles: [(id: 1, position: (5.0, 50.0), speed: 1.0)],
            targets: [(id: 1, position: (95.0, 50.0), value: 1.0)],
            sam_sites: [
                (id: 10, position: (30.0, 50.0), radius: 5.0, risk: Risk(sigma: 0.2)),
                (id: 11, position: (70.0, 80.0), radius: 5.0),
            ],
            uncertainty_regions: [
                (id: 1, vertices: [(50.0, 40.0), (60.0, 40.0), (60.0, 60.0), (50.0, 60.0)], sigma: 0.1),
            ],
        )"#;
        let scenario = Scenario::from_ron_str(text, "sam.ron").unwrap();
        let field = UncertaintyField::of_scenario(&scenario).unwrap();
        assert_eq!(field.regions().len(), 2);
        // Through the risk disc's centre (its polygon's inscribed circle has radius 5 and the
        // x-axis runs through two vertices at the circumradius) and across the square.
        let circumradius = 5.0 / (std::f64::consts::PI / 16.0).cos();
        let sigma = field.sigma(Point::new(5., 50.), Point::new(95., 50.));
        assert!(
            (sigma - (0.2 * 2.0 * circumradius + 0.1 * 10.0)).abs() < 1e-9,
            "{sigma}"
        );
        // The no-fly site is an obstacle of the initial scene, under its own id.
        let scene = scenario.initial_scene().unwrap();
        assert_eq!(
            scene
                .obstacles
                .iter()
                .map(|(id, _)| *id)
                .collect::<Vec<_>>(),
            [11]
        );
    }

    proptest! {
        /// The standard deviation is additive along an arc, and never above the cap.
        #[test]
        fn sigma_is_additive_and_capped(
            ax in -1.0..4.0f64, ay in -1.0..4.0f64,
            bx in -1.0..4.0f64, by in -1.0..4.0f64,
            s in 0.0..1.0f64,
        ) {
            let field =
                UncertaintyField::new(vec![(square(0., 0., 2.), 0.2), (square(1., 1., 2.), 0.3)]);
            let (a, b) = (Point::new(ax, ay), Point::new(bx, by));
            let m = a + (b - a) * s;
            let whole = field.sigma(a, b);
            prop_assert!((whole - field.sigma(a, m) - field.sigma(m, b)).abs() < 1e-9);
            prop_assert!(whole <= super::MAX_SIGMA * (b - a).norm() + 1e-12);
        }
    }
}
