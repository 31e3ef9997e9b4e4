//! The rover testbed of thesis ch. 5: a vehicle at constant speed with a minimum turning
//! radius, the Indoor Positioning System as a noisy, dropping-out sensor, the Kalman filter
//! that estimates position and velocity from it, the pure-pursuit follower that turns a
//! waypoint path into flyable commands, and the link to a Pioneer-class robot over the
//! Pioneer client-server protocol (with a simulated robot server for tests).
//!
//! Positions and displacements are [`Point`] and [`Vector`] of `uavplan-geom`, re-exported
//! here so that a user of this crate alone can name them.
//!
//! Every random thing takes a seed. Network and serial I/O happen only in [`link`] and
//! [`sim_server`], and only over streams the caller opens (the server binds 127.0.0.1 only).

pub mod error;
pub mod follower;
mod gaussian;
pub mod kalman;
pub mod link;
pub mod positioning;
pub mod protocol;
pub mod rover;
pub mod sim_server;
pub mod tracker;
pub mod vehicle;

pub use error::{FilterInputError, LinkError, PacketError, ParameterError};
pub use follower::{
    FollowerOutput, FollowerParams, MAX_GOAL_TOLERANCE, MIN_GOAL_TOLERANCE, MIN_LOOKAHEAD_CYCLES,
    PathFollower,
};
pub use kalman::{KalmanFilter, KalmanParams};
pub use link::{LinkConfig, PioneerLink};
pub use positioning::{
    Dropout, IPS_FAN_HALF_ANGLE, IPS_PERIOD, IPS_SIGMA, PositioningParams, PositioningSensor,
    Transmitter,
};
pub use rover::{DriveReport, Rover, SimulatedRover, drive_path};
pub use sim_server::{ServerConfig, ServerReport, SimulatedRobotServer};
pub use tracker::PositionTracker;
pub use uavplan_geom::{Point, Vector};
pub use vehicle::{DriveCommand, Pose, Vehicle, VehicleParams, integrate_arc, wrap_angle};
