//! The path follower driving the simulated rover (vehicle, IPS, Kalman filter) along paths.

use uavplan_geom::Point;
use uavplan_rover_hw::{
    FollowerParams, KalmanParams, ParameterError, PathFollower, Pose, PositioningParams,
    PositioningSensor, SimulatedRover, Vehicle, VehicleParams, drive_path,
};

fn rover(start: Pose, seed: u64) -> (SimulatedRover, VehicleParams) {
    let params = VehicleParams::new(0.25, 0.5).unwrap();
    let sensor =
        PositioningSensor::new(PositioningParams::thesis(vec![]).without_dropouts(), seed).unwrap();
    (
        SimulatedRover::new(Vehicle::new(params, start), sensor, KalmanParams::rover()).unwrap(),
        params,
    )
}

/// Drives `path` from `start` and returns (finished, max cross-track, distance to goal).
fn check(path: &[(f64, f64)], start: Pose, seed: u64) -> (bool, f64, f64) {
    let (mut rover, params) = rover(start, seed);
    let points: Vec<Point> = path.iter().map(|&(x, y)| Point::new(x, y)).collect();
    let goal = points[points.len() - 1];
    let mut follower =
        PathFollower::new(points, params, FollowerParams::for_vehicle(&params)).unwrap();
    let report = drive_path(&mut rover, &mut follower, 20_000).unwrap();
    (
        report.finished,
        report.max_cross_track,
        (rover.true_pose().position - goal).norm(),
    )
}

#[test]
fn a_straight_leg_is_flown_on_the_line() {
    let (finished, cross_track, miss) =
        check(&[(0.0, 0.0), (5.0, 0.0)], Pose::new(0.0, 0.0, 0.0), 1);
    assert!(finished);
    assert!(cross_track < 1e-3, "cross-track {cross_track}");
    assert!(miss < 0.06, "missed the goal by {miss}");
}

#[test]
fn an_offset_start_converges_to_the_line() {
    let (mut rover, params) = rover(Pose::new(0.0, 0.8, 0.0), 2);
    let path = vec![Point::new(0.0, 0.0), Point::new(8.0, 0.0)];
    let mut follower =
        PathFollower::new(path, params, FollowerParams::for_vehicle(&params)).unwrap();
    let report = drive_path(&mut rover, &mut follower, 20_000).unwrap();
    assert!(report.finished);
    let late = &report.poses[report.poses.len() * 3 / 4..];
    assert!(
        late.iter().all(|p| p.position.y.abs() < 0.01),
        "did not settle on the line"
    );
}

#[test]
fn right_angle_corners_are_rounded_within_the_turning_radius() {
    let path = [(0.0, 0.0), (3.0, 0.0), (3.0, 3.0), (0.0, 3.0)];
    let (finished, cross_track, miss) = check(&path, Pose::new(0.0, 0.0, 0.0), 3);
    assert!(finished);
    // A 90 degree corner at radius R is cut by at most R (sqrt 2 - 1) ~ 0.21 m; pure
    // pursuit with a 1 m lookahead cuts more, but stays within the turning radius.
    assert!(cross_track < 0.5, "cross-track {cross_track}");
    assert!(miss < 0.06, "missed the goal by {miss}");
}

#[test]
fn a_goal_behind_the_rover_is_reached_by_turning_round() {
    let (finished, _, miss) = check(&[(0.0, 0.0), (-3.0, 0.0)], Pose::new(0.0, 0.0, 0.0), 4);
    assert!(finished);
    assert!(miss < 0.06, "missed the goal by {miss}");
}

#[test]
fn bad_paths_are_refused_with_the_waypoint_at_fault() {
    let params = VehicleParams::new(0.25, 0.5).unwrap();
    let tuning = FollowerParams::for_vehicle(&params);
    let p = |x: f64, y: f64| Point::new(x, y);
    assert_eq!(
        PathFollower::new(vec![p(0.0, 0.0)], params, tuning),
        Err(ParameterError::PathTooShort { count: 1 })
    );
    assert_eq!(
        PathFollower::new(vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 0.0)], params, tuning),
        Err(ParameterError::RepeatedWaypoint { index: 2 })
    );
    assert_eq!(
        PathFollower::new(vec![p(0.0, 0.0), p(f64::NAN, 0.0)], params, tuning),
        Err(ParameterError::NonFiniteWaypoint { index: 1 })
    );
}
