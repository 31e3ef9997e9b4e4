//! The low-level controller: pure pursuit along a waypoint path, with the curvature held to
//! the vehicle's minimum turning radius, reporting the cross-track error.
//!
//! Why pure pursuit: the planner's paths are polylines whose corners a constant-speed vehicle
//! cannot fly exactly. Dubins segments would fly them "optimally" but need the exact pose,
//! and replanning the fillet on every noisy estimate makes the command chatter; pure pursuit
//! steers towards a point one lookahead ahead on the path, is a smooth function of the pose,
//! recovers from any offset, and saturating its curvature at `1 / min_turn_radius` keeps
//! every command flyable. With a lookahead of at least the turning radius it does not
//! oscillate on straight legs (Coulter, "Implementation of the Pure Pursuit Path Tracking
//! Algorithm", CMU-RI-TR-92-01). The price is a rounded corner, which the cross-track error
//! reports.

use crate::error::{ParameterError, positive};
use crate::vehicle::{DriveCommand, Pose, VehicleParams};
use uavplan_geom::{Point, Vector};

/// The follower's tuning.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FollowerParams {
    /// Distance along the path from the rover's projection to the point it steers at, metres.
    pub lookahead: f64,
    /// The path is done when the rover comes this close to its last waypoint, metres: its
    /// pose does, or the straight move from the pose before passes that close (so that a
    /// rover sampled once a cycle cannot step over the goal). A rover anywhere else keeps
    /// being steered to the goal, whichever side of it it is on.
    pub goal_tolerance: f64,
}

/// The largest goal tolerance [`FollowerParams::for_vehicle`] gives, metres: a tenth of the
/// default 0.5 m turning radius. A tenth of a 100 m radius was 10 m, and a drive ended,
/// "at the goal", as soon as its last leg began.
pub const MAX_GOAL_TOLERANCE: f64 = 0.05;

/// The smallest goal tolerance [`FollowerParams::for_vehicle`] gives, metres: some 75 sigmas
/// of the thesis's positioning system. A tenth of a 1 mm radius was 0.1 mm, under the
/// sensor's noise, and the rover circled the goal until its budget ran out.
pub const MIN_GOAL_TOLERANCE: f64 = 0.01;

/// The shortest lookahead [`FollowerParams::for_vehicle`] gives, in control cycles of travel
/// at cruise speed. A lookahead within a cycle or two of the rover is reached, and passed,
/// between two commands: at a 1 mm turning radius (a 2 mm lookahead) the rover spun at its
/// start instead of driving a straight line.
pub const MIN_LOOKAHEAD_CYCLES: f64 = 4.0;

impl FollowerParams {
    /// Our tuning for `vehicle` commanded every `period` seconds: a lookahead of twice the
    /// turning radius, and at least [`MIN_LOOKAHEAD_CYCLES`] cycles of travel; a goal
    /// tolerance of a tenth of the radius, within [`MIN_GOAL_TOLERANCE`] and
    /// [`MAX_GOAL_TOLERANCE`].
    pub fn for_vehicle(vehicle: &VehicleParams, period: f64) -> Self {
        let cycles = MIN_LOOKAHEAD_CYCLES * vehicle.speed * period;
        Self {
            lookahead: (2.0 * vehicle.min_turn_radius).max(cycles),
            goal_tolerance: (0.1 * vehicle.min_turn_radius)
                .clamp(MIN_GOAL_TOLERANCE, MAX_GOAL_TOLERANCE),
        }
    }
}

/// What the follower decided for one pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FollowerOutput {
    /// The command, already within the vehicle's limits; [`DriveCommand::STOP`] once done.
    pub command: DriveCommand,
    /// Distance from the rover to the path segment it is on, metres.
    pub cross_track: f64,
    /// The index of that segment (from waypoint `segment` to `segment + 1`).
    pub segment: usize,
    /// Whether the goal is reached.
    pub finished: bool,
}

/// A pure-pursuit follower of one waypoint path.
#[derive(Clone, Debug, PartialEq)]
pub struct PathFollower {
    path: Vec<Point>,
    vehicle: VehicleParams,
    params: FollowerParams,
    segment: usize,
    finished: bool,
    /// The position of the last pose commanded, for the goal test.
    previous: Option<Point>,
}

/// The closest point of segment `a`-`b` to `p`, as the parameter `t` (unclamped) and the
/// distance to the clamped point.
fn project(p: Point, a: Point, b: Point) -> (f64, f64) {
    let ab = b - a;
    let t = (p - a).dot(&ab) / ab.norm_squared();
    let closest = a + ab * t.clamp(0.0, 1.0);
    (t, (p - closest).norm())
}

/// The distance from `p` to the segment `a`-`b` (a point when `a == b`).
fn distance_to_segment(p: Point, a: Point, b: Point) -> f64 {
    if a == b {
        (p - a).norm()
    } else {
        project(p, a, b).1
    }
}

impl PathFollower {
    /// A follower of `path` for `vehicle`. The path needs two or more finite waypoints, no
    /// two successive ones equal.
    pub fn new(
        path: Vec<Point>,
        vehicle: VehicleParams,
        params: FollowerParams,
    ) -> Result<Self, ParameterError> {
        if path.len() < 2 {
            return Err(ParameterError::PathTooShort { count: path.len() });
        }
        for (index, point) in path.iter().enumerate() {
            if !(point.x.is_finite() && point.y.is_finite()) {
                return Err(ParameterError::NonFiniteWaypoint { index });
            }
            if index > 0 && path[index - 1] == *point {
                return Err(ParameterError::RepeatedWaypoint { index });
            }
        }
        positive("lookahead", params.lookahead)?;
        positive("goal_tolerance", params.goal_tolerance)?;
        Ok(Self {
            path,
            vehicle,
            params,
            segment: 0,
            finished: false,
            previous: None,
        })
    }

    /// The path.
    pub fn path(&self) -> &[Point] {
        &self.path
    }

    /// Whether the goal has been reached.
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// The command for a rover at `pose`.
    ///
    /// Once the rover is on the last segment and comes within
    /// [`FollowerParams::goal_tolerance`] of the goal (this pose, or the move from the last
    /// pose to this one), the follower is finished and commands [`DriveCommand::STOP`] from
    /// then on. A rover that passes the goal further off, or stands beyond the end of the
    /// path, is steered back to it: on the final approach, a goal inside the rover's
    /// turning circle (which no flyable arc reaches) is left straight ahead until a
    /// flyable arc reaches it, so the rover loops back instead of circling round the goal
    /// for ever. The caller bounds the drive ([`crate::drive_path`]'s `max_cycles`).
    pub fn command(&mut self, pose: Pose) -> FollowerOutput {
        let position = pose.position;
        let last = self.path.len() - 2;
        // Move on to the next segment once past this one's end, or once the next one is the
        // nearer: a rover rounding a corner inside never projects past the corner.
        while self.segment < last {
            let (t, here) = project(
                position,
                self.path[self.segment],
                self.path[self.segment + 1],
            );
            let (_, next) = project(
                position,
                self.path[self.segment + 1],
                self.path[self.segment + 2],
            );
            if t >= 1.0 || next < here {
                self.segment += 1;
            } else {
                break;
            }
        }
        let (a, b) = (self.path[self.segment], self.path[self.segment + 1]);
        let (t, cross_track) = project(position, a, b);
        let goal = self.path[self.path.len() - 1];
        let previous = self.previous.replace(position).unwrap_or(position);
        if self.segment == last
            && distance_to_segment(goal, previous, position) <= self.params.goal_tolerance
        {
            self.finished = true;
        }
        if self.finished {
            return FollowerOutput {
                command: DriveCommand::STOP,
                cross_track,
                segment: self.segment,
                finished: true,
            };
        }
        let target = self.lookahead_point(a + (b - a) * t.clamp(0.0, 1.0));
        let curvature = self.pursuit_curvature(pose, target, target == goal);
        let command = self.vehicle.limit(DriveCommand {
            speed: self.vehicle.speed,
            turn_rate: curvature * self.vehicle.speed,
        });
        FollowerOutput {
            command,
            cross_track,
            segment: self.segment,
            finished: false,
        }
    }

    /// The point `lookahead` metres along the path from `start`, which lies on the current
    /// segment; the goal when the path ends sooner.
    fn lookahead_point(&self, start: Point) -> Point {
        let mut remaining = self.params.lookahead;
        let mut from = start;
        for &to in &self.path[self.segment + 1..] {
            let length = (to - from).norm();
            if length >= remaining {
                return from + (to - from) * (remaining / length);
            }
            remaining -= length;
            from = to;
        }
        from
    }

    /// Pure pursuit: the arc through the rover, tangent to its heading, that reaches `target`
    /// has curvature `2 y / d^2` (`y` the target's lateral offset in the rover's frame, `d` its
    /// distance). A target behind the rover gets the tightest turn towards it.
    ///
    /// When `target` is the goal itself and lies inside the tightest turning circle on its
    /// side (`2 |y| > d^2 / R_min`, ahead or behind), the tightest turn would circle round
    /// it for ever: no flyable arc reaches it. The rover then drives straight on, which
    /// takes it out of the circle, and turns back once an arc reaches the goal. A target
    /// along the path (the lookahead point) keeps the saturated turn: that is how a corner
    /// is rounded.
    fn pursuit_curvature(&self, pose: Pose, target: Point, target_is_goal: bool) -> f64 {
        let offset: Vector = target - pose.position;
        let (sin, cos) = pose.heading.sin_cos();
        let ahead = offset.x * cos + offset.y * sin;
        let lateral = -offset.x * sin + offset.y * cos;
        let max = self.vehicle.max_curvature();
        let distance_squared = offset.norm_squared();
        if distance_squared == 0.0 {
            return 0.0;
        }
        if target_is_goal && 2.0 * lateral.abs() > distance_squared * max {
            return 0.0;
        }
        if ahead < 0.0 {
            return if lateral < 0.0 { -max } else { max };
        }
        (2.0 * lateral / distance_squared).clamp(-max, max)
    }
}
