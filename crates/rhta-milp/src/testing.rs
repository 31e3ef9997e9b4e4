//! Small hand-made problems for the unit tests: points in the plane, straight-line travel.

use uavplan_costmap::NodeKey;

use crate::{Problem, TargetSpec, VehicleSpec};

/// A problem whose vehicles start at the given points and whose targets stand at the given
/// points, with Euclidean distances (no obstacles).
pub(crate) fn plane_problem(
    vehicles: Vec<(VehicleSpec, (f64, f64))>,
    targets: Vec<(TargetSpec, (f64, f64))>,
) -> Problem {
    let vehicle_at: Vec<(u32, (f64, f64))> = vehicles.iter().map(|(v, p)| (v.id, *p)).collect();
    let target_at: Vec<(u32, (f64, f64))> = targets.iter().map(|(t, p)| (t.id, *p)).collect();
    let position = |key: NodeKey| match key {
        NodeKey::Vehicle(id) => vehicle_at.iter().find(|v| v.0 == id).map(|v| v.1),
        NodeKey::Target(id) => target_at.iter().find(|t| t.0 == id).map(|t| t.1),
        NodeKey::Corner { .. } => None,
    };
    Problem::new(
        vehicles.into_iter().map(|v| v.0).collect(),
        targets.into_iter().map(|t| t.0).collect(),
        |a, b| {
            let (p, q) = (position(a)?, position(b)?);
            Some(((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt())
        },
    )
    .expect("a valid test problem")
}
