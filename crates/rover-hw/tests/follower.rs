//! The path follower driving the simulated rover (vehicle, IPS, Kalman filter) along paths.

use uavplan_rover_hw::{
    DriveCommand, FollowerParams, IPS_PERIOD, KalmanParams, ParameterError, PathFollower, Point,
    Pose, PositioningParams, PositioningSensor, SimulatedRover, Vehicle, VehicleParams, drive_path,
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
    let mut follower = PathFollower::new(
        points,
        params,
        FollowerParams::for_vehicle(&params, IPS_PERIOD),
    )
    .unwrap();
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
    let mut follower = PathFollower::new(
        path,
        params,
        FollowerParams::for_vehicle(&params, IPS_PERIOD),
    )
    .unwrap();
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
    let tuning = FollowerParams::for_vehicle(&params, IPS_PERIOD);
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

/// On (0,0)-(10,0), `command(Pose::new(10.5, 3.0, 0.0))` said finished, with a stop command
/// and a cross-track of 3.04 m: being past the end of the last leg counted as the goal
/// however far to the side. So did (20, 3), 10.4 m from the goal.
#[test]
fn past_the_end_but_off_the_goal_is_not_finished() {
    let params = VehicleParams::new(0.25, 0.5).unwrap();
    let path = vec![Point::new(0.0, 0.0), Point::new(10.0, 0.0)];
    for (x, y) in [(10.5, 3.0), (20.0, 3.0), (20.0, 0.01), (10.2, 0.06)] {
        let mut follower = PathFollower::new(
            path.clone(),
            params,
            FollowerParams::for_vehicle(&params, IPS_PERIOD),
        )
        .unwrap();
        let output = follower.command(Pose::new(x, y, 0.0));
        assert!(!output.finished, "({x}, {y}) finished");
        assert!(!follower.is_finished());
        assert_ne!(output.command, DriveCommand::STOP, "({x}, {y})");
    }
    // From the reviewer's pose the rover is steered back and reaches the goal.
    let (finished, _, miss) = check(&[(0.0, 0.0), (10.0, 0.0)], Pose::new(10.5, 3.0, 0.0), 6);
    assert!(finished);
    assert!(miss < 0.07, "missed the goal by {miss}");
}

/// A rover whose move between two cycles steps over the goal, within the tolerance of it,
/// has reached it, though neither pose is within the tolerance.
#[test]
fn a_move_that_steps_over_the_goal_finishes() {
    let params = VehicleParams::new(0.25, 0.5).unwrap();
    let path = vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)];
    let tuning = FollowerParams::for_vehicle(&params, IPS_PERIOD);
    assert_eq!(tuning.goal_tolerance, 0.05);
    let mut follower = PathFollower::new(path.clone(), params, tuning).unwrap();
    assert!(!follower.command(Pose::new(0.9, 0.04, 0.0)).finished);
    let output = follower.command(Pose::new(1.1, 0.04, 0.0));
    assert!(output.finished);
    assert_eq!(output.command, DriveCommand::STOP);
    // The same move 6 cm to the side of the goal misses it.
    let mut follower = PathFollower::new(path, params, tuning).unwrap();
    assert!(!follower.command(Pose::new(0.9, 0.06, 0.0)).finished);
    assert!(!follower.command(Pose::new(1.1, 0.06, 0.0)).finished);
}

/// A goal inside the turning circle on the final approach: the tightest turn towards it
/// circles round it for ever, 9 cm or more away, and never comes within the tolerance.
/// The follower drives on until an arc reaches the goal, and loops back.
#[test]
fn a_goal_inside_the_turning_circle_is_reached_by_looping_back() {
    for (start, seed) in [
        (Pose::new(9.9, 0.2, 0.0), 7),
        (Pose::new(10.1, 0.1, 0.0), 8),
        (Pose::new(9.95, -0.15, 0.3), 9),
    ] {
        let (finished, _, miss) = check(&[(0.0, 0.0), (10.0, 0.0)], start, seed);
        assert!(finished, "from {start:?}");
        assert!(miss < 0.07, "from {start:?}: missed the goal by {miss}");
    }
}

/// A drive that runs out of cycles says it did not finish.
#[test]
fn a_drive_cut_short_by_its_budget_is_not_finished() {
    let (mut rover, params) = rover(Pose::new(0.0, 0.0, 0.0), 10);
    let path = vec![Point::new(0.0, 0.0), Point::new(5.0, 0.0)];
    let mut follower = PathFollower::new(
        path,
        params,
        FollowerParams::for_vehicle(&params, IPS_PERIOD),
    )
    .unwrap();
    let report = drive_path(&mut rover, &mut follower, 100).unwrap();
    assert!(!report.finished);
    assert_eq!(report.poses.len(), 100);
    assert!(!follower.is_finished());
}

#[test]
fn the_tuning_follows_the_radius_within_its_floors_and_ceiling() {
    let tuning = |speed: f64, radius: f64| {
        FollowerParams::for_vehicle(&VehicleParams::new(speed, radius).unwrap(), IPS_PERIOD)
    };
    let tolerance = |radius: f64| tuning(0.25, radius).goal_tolerance;
    assert_eq!(tolerance(0.2), 0.1 * 0.2);
    assert_eq!(tolerance(0.5), uavplan_rover_hw::MAX_GOAL_TOLERANCE);
    // A 100 m radius gave 10 m: the drive "arrived" as soon as its last leg began.
    assert_eq!(tolerance(100.0), 0.05);
    // A 1 mm radius gave 0.1 mm, under the IPS noise.
    assert_eq!(tolerance(0.001), uavplan_rover_hw::MIN_GOAL_TOLERANCE);
    // The lookahead: twice the radius, and at least four cycles of travel (it was 2 mm).
    assert_eq!(tuning(0.25, 0.5).lookahead, 1.0);
    let cycles = uavplan_rover_hw::MIN_LOOKAHEAD_CYCLES * 0.25 * IPS_PERIOD;
    assert_eq!(tuning(0.25, 0.001).lookahead, cycles);
    assert_eq!(tuning(5.0, 0.02).lookahead, 4.0 * 5.0 * IPS_PERIOD);
}
