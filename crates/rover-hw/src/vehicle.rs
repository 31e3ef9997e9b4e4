//! The rover's motion model: constant speed with a minimum turning radius (thesis sec. 5.1).

use crate::error::{ParameterError, positive};
use uavplan_geom::{Point, Vector};

/// Where a rover is and which way it points: heading in radians, counter-clockwise from +x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Position in metres.
    pub position: Point,
    /// Heading in radians, counter-clockwise from the +x axis, wrapped to `(-pi, pi]`.
    pub heading: f64,
}

impl Pose {
    /// A pose at `(x, y)` with `heading` (radians, wrapped).
    pub fn new(x: f64, y: f64, heading: f64) -> Self {
        Self {
            position: Point::new(x, y),
            heading: wrap_angle(heading),
        }
    }
}

/// What a low-level controller asks of a rover: forward speed (m/s) and turn rate (rad/s,
/// positive counter-clockwise).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveCommand {
    /// Forward speed in m/s.
    pub speed: f64,
    /// Turn rate in rad/s, positive counter-clockwise.
    pub turn_rate: f64,
}

impl DriveCommand {
    /// Standing still.
    pub const STOP: Self = Self {
        speed: 0.0,
        turn_rate: 0.0,
    };
}

/// The vehicle's limits. The thesis's rovers drive at one constant speed and cannot turn
/// tighter than a minimum radius, so that they behave like UAVs (sec. 5.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleParams {
    /// The cruise speed in m/s; commands above it are clipped to it.
    pub speed: f64,
    /// The minimum turning radius in metres.
    pub min_turn_radius: f64,
}

impl VehicleParams {
    /// Checks both limits are positive and finite.
    pub fn new(speed: f64, min_turn_radius: f64) -> Result<Self, ParameterError> {
        Ok(Self {
            speed: positive("speed", speed)?,
            min_turn_radius: positive("min_turn_radius", min_turn_radius)?,
        })
    }

    /// The largest curvature (1/m) the vehicle can fly.
    pub fn max_curvature(&self) -> f64 {
        1.0 / self.min_turn_radius
    }

    /// The command the vehicle actually flies for `command`: speed clipped to `[0, speed]`,
    /// turn rate clipped so that `|turn_rate| <= speed / min_turn_radius`. A stopped vehicle
    /// cannot turn: turning on the spot would be a zero radius. Non-finite inputs stop it.
    pub fn limit(&self, command: DriveCommand) -> DriveCommand {
        if !command.speed.is_finite() || !command.turn_rate.is_finite() {
            return DriveCommand::STOP;
        }
        let speed = command.speed.clamp(0.0, self.speed);
        let max_rate = speed * self.max_curvature();
        DriveCommand {
            speed,
            turn_rate: command.turn_rate.clamp(-max_rate, max_rate),
        }
    }
}

/// Wraps an angle to `(-pi, pi]`.
pub fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let wrapped = angle.rem_euclid(TAU);
    if wrapped > PI { wrapped - TAU } else { wrapped }
}

/// Integrates the unicycle `x' = v cos(theta), y' = v sin(theta), theta' = omega` exactly over
/// `dt` seconds for a constant `(v, omega)`: a circular arc, or a straight line when
/// `omega` is zero. No limits are applied here.
pub fn integrate_arc(pose: Pose, speed: f64, turn_rate: f64, dt: f64) -> Pose {
    let theta = pose.heading;
    let dtheta = turn_rate * dt;
    // Below this turn the arc formula loses digits to cancellation; the series is exact to
    // double precision there.
    const SMALL_TURN: f64 = 1e-6;
    let displacement = if dtheta.abs() < SMALL_TURN {
        // sin(d)/d and (1 - cos d)/d to second order.
        let along = speed * dt * (1.0 - dtheta * dtheta / 6.0);
        let across = speed * dt * (dtheta / 2.0);
        Vector::new(
            along * theta.cos() - across * theta.sin(),
            along * theta.sin() + across * theta.cos(),
        )
    } else {
        let radius = speed / turn_rate;
        Vector::new(
            radius * ((theta + dtheta).sin() - theta.sin()),
            radius * (theta.cos() - (theta + dtheta).cos()),
        )
    };
    Pose {
        position: pose.position + displacement,
        heading: wrap_angle(theta + dtheta),
    }
}

/// A simulated rover: its limits and its true pose, advanced exactly (no integration step).
#[derive(Clone, Debug, PartialEq)]
pub struct Vehicle {
    params: VehicleParams,
    pose: Pose,
}

impl Vehicle {
    /// A vehicle with `params` standing at `pose`.
    pub fn new(params: VehicleParams, pose: Pose) -> Self {
        Self { params, pose }
    }

    /// The vehicle's limits.
    pub fn params(&self) -> VehicleParams {
        self.params
    }

    /// The true pose.
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// The true velocity (m/s) when flying `command`.
    pub fn velocity(&self, command: DriveCommand) -> Vector {
        let flown = self.params.limit(command);
        Vector::new(self.pose.heading.cos(), self.pose.heading.sin()) * flown.speed
    }

    /// Holds `command` (after [`VehicleParams::limit`]) for `dt` seconds and returns the
    /// command actually flown. The path is an exact arc of radius at least
    /// `min_turn_radius`.
    pub fn step(&mut self, command: DriveCommand, dt: f64) -> DriveCommand {
        let flown = self.params.limit(command);
        if dt.is_finite() && dt > 0.0 {
            self.pose = integrate_arc(self.pose, flown.speed, flown.turn_rate, dt);
        }
        flown
    }
}
