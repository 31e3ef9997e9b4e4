//! The `Rover` trait (send a command, read a pose), the simulated rover behind it, and the
//! loop that drives any rover along a path with the follower.

use crate::error::{LinkError, ParameterError, finite, finite_point};
use crate::follower::PathFollower;
use crate::kalman::{KalmanFilter, KalmanParams};
use crate::positioning::PositioningSensor;
use crate::tracker::PositionTracker;
use crate::vehicle::{DriveCommand, Pose, Vehicle};

/// A rover a controller can drive: the simulated one or a real robot over a link.
///
/// One control cycle is one [`Rover::read_pose`]: it returns a new pose (the simulation
/// advances one sensor period; a robot link takes the newest information packet that has
/// arrived since the last read, and waits for one only when none has), and the last
/// command sent holds meanwhile.
pub trait Rover {
    /// Sends a command; it holds until the next one.
    fn send(&mut self, command: DriveCommand) -> Result<(), LinkError>;

    /// Returns the newest pose, waiting for one only when none is new since the last read.
    fn read_pose(&mut self) -> Result<Pose, LinkError>;

    /// How many of the robot's pose reports the last [`Rover::read_pose`] took: 1, or more
    /// when the reader fell behind and reports queued up (the pose is the newest of them). A
    /// filter fed once per read advances by that many report periods. A link says 0 before
    /// its first read and after a read that failed.
    fn poses_in_last_read(&self) -> usize {
        1
    }

    /// Stops the rover.
    fn stop(&mut self) -> Result<(), LinkError> {
        self.send(DriveCommand::STOP)
    }
}

/// The simulated rover: the exact vehicle model, the IPS sensor model and the Kalman
/// filter. Its pose is the filter's position with the heading from odometry (which is
/// exact in simulation).
#[derive(Clone, Debug)]
pub struct SimulatedRover {
    vehicle: Vehicle,
    tracker: PositionTracker,
    command: DriveCommand,
}

impl SimulatedRover {
    /// A rover at `vehicle`'s pose. The filter starts from the true position; it needs a
    /// first fix there, so a start where the sensor drops out still starts exactly. A pose
    /// with a non-finite coordinate or heading is a [`ParameterError::NotFinite`] naming
    /// `vehicle.pose.position.x`, `vehicle.pose.position.y` or `vehicle.pose.heading`.
    pub fn new(
        vehicle: Vehicle,
        sensor: PositioningSensor,
        filter: KalmanParams,
    ) -> Result<Self, ParameterError> {
        let pose = vehicle.pose();
        finite_point(
            ["vehicle.pose.position.x", "vehicle.pose.position.y"],
            pose.position,
        )?;
        finite("vehicle.pose.heading", pose.heading)?;
        let tracker = PositionTracker::new(sensor, filter, vehicle.pose().position)?;
        Ok(Self {
            vehicle,
            tracker,
            command: DriveCommand::STOP,
        })
    }

    /// The true pose.
    pub fn true_pose(&self) -> Pose {
        self.vehicle.pose()
    }

    /// The filter.
    pub fn filter(&self) -> &KalmanFilter {
        self.tracker.filter()
    }

    /// Fixes received and lost so far.
    pub fn fix_counts(&self) -> (u64, u64) {
        self.tracker.fix_counts()
    }
}

impl Rover for SimulatedRover {
    fn send(&mut self, command: DriveCommand) -> Result<(), LinkError> {
        if !(command.speed.is_finite() && command.turn_rate.is_finite()) {
            return Err(LinkError::NonFiniteCommand {
                speed: command.speed,
                turn_rate: command.turn_rate,
            });
        }
        self.command = command;
        Ok(())
    }

    fn read_pose(&mut self) -> Result<Pose, LinkError> {
        let period = self.tracker.sensor().params().period;
        self.vehicle.step(self.command, period);
        let position = self.tracker.observe(self.vehicle.pose().position, period);
        Ok(Pose {
            position,
            heading: self.vehicle.pose().heading,
        })
    }
}

/// What [`drive_path`] saw.
#[derive(Clone, Debug, PartialEq)]
pub struct DriveReport {
    /// Every pose read, in order.
    pub poses: Vec<Pose>,
    /// The largest cross-track error reported by the follower, metres.
    pub max_cross_track: f64,
    /// The mean over every pose read of the follower's cross-track error, metres (0 when
    /// no pose was read).
    pub mean_cross_track: f64,
    /// Whether the follower reached the goal, within its
    /// [`crate::FollowerParams::goal_tolerance`]; `false` when the cycle budget ran out
    /// first, wherever the rover was.
    pub finished: bool,
}

/// Drives `rover` with `follower` until the follower reaches the goal or `max_cycles`
/// control cycles have run, whichever comes first, then stops it; so no drive runs for ever,
/// and one that ran out of cycles says so ([`DriveReport::finished`] is `false`).
/// An error from the rover ends the drive (a link stops the robot itself on a timeout).
pub fn drive_path<R: Rover + ?Sized>(
    rover: &mut R,
    follower: &mut PathFollower,
    max_cycles: usize,
) -> Result<DriveReport, LinkError> {
    let mut report = DriveReport {
        poses: Vec::new(),
        max_cross_track: 0.0,
        mean_cross_track: 0.0,
        finished: false,
    };
    let mut cross_track_sum = 0.0;
    for _ in 0..max_cycles {
        let pose = rover.read_pose()?;
        report.poses.push(pose);
        let output = follower.command(pose);
        report.max_cross_track = report.max_cross_track.max(output.cross_track);
        cross_track_sum += output.cross_track;
        if output.finished {
            report.finished = true;
            break;
        }
        rover.send(output.command)?;
    }
    if !report.poses.is_empty() {
        report.mean_cross_track = cross_track_sum / report.poses.len() as f64;
    }
    rover.stop()?;
    Ok(report)
}
