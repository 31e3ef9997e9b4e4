//! Errors of the rover layer: invalid parameters, undecodable packets, and a failed robot link.

use std::time::Duration;

use uavplan_geom::ShortNumber;

/// A model, sensor, filter or follower parameter that cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParameterError {
    /// A parameter that must be positive and finite is not.
    #[error("{name} must be positive and finite, got {}", ShortNumber(*.value))]
    NotPositive {
        /// The parameter's name, as its field is spelled.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter that must be finite (and may be zero or negative) is not.
    #[error("{name} must be finite, got {}", ShortNumber(*.value))]
    NotFinite {
        /// The parameter's name, as its field is spelled.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A probability outside `[0, 1]`.
    #[error("{name} must lie in [0, 1], got {}", ShortNumber(*.value))]
    NotAProbability {
        /// The parameter's name, as its field is spelled.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A path needs at least two waypoints.
    #[error("a path needs at least 2 waypoints, got {count}")]
    PathTooShort {
        /// How many waypoints were given.
        count: usize,
    },
    /// A waypoint repeats the one before it (the segment between them has no direction).
    #[error("waypoint {index} repeats waypoint {}", index - 1)]
    RepeatedWaypoint {
        /// The index of the second of the two equal waypoints.
        index: usize,
    },
    /// A waypoint has a non-finite coordinate.
    #[error("waypoint {index} is not finite")]
    NonFiniteWaypoint {
        /// The index of the waypoint.
        index: usize,
    },
    /// The sensor needs more transmitters in view for a fix than it has at all, so it
    /// would never give one.
    #[error(
        "min_transmitters is {needed} but only {given} transmitters are given: the sensor would never give a fix"
    )]
    TooFewTransmitters {
        /// [`crate::PositioningParams::min_transmitters`].
        needed: usize,
        /// How many transmitters [`crate::PositioningParams::transmitters`] holds.
        given: usize,
    },
}

/// Checks that `value` is positive and finite.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParameterError::NotPositive { name, value })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParameterError::NotFinite { name, value })
    }
}

/// Checks that both coordinates of `point` are finite; `names` are their names.
pub(crate) fn finite_point(
    names: [&'static str; 2],
    point: uavplan_geom::Point,
) -> Result<uavplan_geom::Point, ParameterError> {
    finite(names[0], point.x)?;
    finite(names[1], point.y)?;
    Ok(point)
}

/// Checks that a duration is not zero (a duration cannot be negative or non-finite).
pub(crate) fn nonzero(name: &'static str, value: Duration) -> Result<Duration, ParameterError> {
    if value.is_zero() {
        Err(ParameterError::NotPositive { name, value: 0.0 })
    } else {
        Ok(value)
    }
}

/// A fix or a time step the Kalman filter refuses. The filter is left as it was.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum FilterInputError {
    /// A fix with a non-finite coordinate.
    #[error("fix ({}, {}) is not finite", ShortNumber(*.x), ShortNumber(*.y))]
    NonFiniteFix {
        /// The fix's x.
        x: f64,
        /// The fix's y.
        y: f64,
    },
    /// A time step that is negative or not finite.
    #[error("time step must be finite and non-negative, got {} s", ShortNumber(*.dt))]
    InvalidTimeStep {
        /// The time step in seconds.
        dt: f64,
    },
    /// A finite step whose result does not fit a double (a time step of astronomical
    /// length, or a fix that far away).
    #[error("the {step} would make the filter's state or covariance non-finite")]
    Overflow {
        /// `"prediction"` or `"update"`.
        step: &'static str,
    },
}

/// Why a checksummed frame's payload is not a valid client command or server packet.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PacketError {
    /// The payload is empty: no command number or packet type.
    #[error("empty payload")]
    Empty,
    /// An argument type byte that is none of 0x3B, 0x1B, 0x2B.
    #[error("unknown argument type 0x{type_byte:02X} after command {command}")]
    UnknownArgumentType {
        /// The command number.
        command: u8,
        /// The type byte found.
        type_byte: u8,
    },
    /// The payload's length does not match what its argument type says.
    #[error("command {command}: argument of {expected} bytes expected, {found} found")]
    ArgumentLength {
        /// The command number.
        command: u8,
        /// The bytes the argument type calls for.
        expected: usize,
        /// The bytes present.
        found: usize,
    },
    /// An integer argument whose magnitude does not fit a signed 16-bit integer.
    #[error("command {command}: integer argument {value} does not fit 16 bits")]
    IntegerOutOfRange {
        /// The command number.
        command: u8,
        /// The value the argument carries.
        value: i32,
    },
    /// A command number this codec does not know, or one that takes no such argument.
    #[error("command {command} is unknown or takes another argument")]
    UnknownCommand {
        /// The command number.
        command: u8,
    },
    /// A server information packet shorter than its fixed fields.
    #[error("SIP of {found} bytes, at least {expected} needed")]
    SipTooShort {
        /// The minimum payload length.
        expected: usize,
        /// The payload length found.
        found: usize,
    },
    /// A payload that would not fit in one packet (the byte count is at most 200).
    #[error("payload of {length} bytes does not fit one packet (at most {max})")]
    TooLong {
        /// The payload length.
        length: usize,
        /// The largest payload a packet can carry.
        max: usize,
    },
}

/// Why talking to a robot failed.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    /// The robot sent nothing usable for too long; the link has told it to stop.
    #[error("no {waiting_for} from the robot within {waited:?}; the robot was told to stop")]
    Timeout {
        /// What the link was waiting for.
        waiting_for: &'static str,
        /// How long it waited.
        waited: Duration,
    },
    /// No TCP connection could be made within the link's timeout (nothing answers there).
    #[error("no TCP connection to {address} within {waited:?}")]
    ConnectTimeout {
        /// The address tried.
        address: std::net::SocketAddr,
        /// How long the link waited.
        waited: Duration,
    },
    /// The TCP connection was refused or failed for another reason than a timeout (a port
    /// where nothing listens is refused at once).
    #[error("TCP connection to {address} failed")]
    Connect {
        /// The address tried (the last one, when the name resolved to several).
        address: std::net::SocketAddr,
        /// Why.
        source: std::io::Error,
    },
    /// The address could not be resolved to any socket address.
    #[error("cannot resolve the robot's address {address}")]
    Resolve {
        /// The address as given.
        address: String,
        /// Why.
        source: std::io::Error,
    },
    /// A [`crate::LinkConfig`] that cannot work (a zero timeout, poll or pulse interval).
    #[error("invalid link configuration: {0}")]
    Config(ParameterError),
    /// The byte stream ended (the robot or the simulator closed the connection).
    #[error("the robot closed the connection while the link waited for {waiting_for}")]
    Closed {
        /// What the link was waiting for.
        waiting_for: &'static str,
    },
    /// The byte stream failed.
    #[error("robot link i/o failed: {0}")]
    Io(std::io::Error),
    /// A drive command had a non-finite speed or turn rate.
    #[error(
        "drive command is not finite: speed {}, turn rate {}",
        ShortNumber(*.speed),
        ShortNumber(*.turn_rate)
    )]
    NonFiniteCommand {
        /// The commanded speed in m/s.
        speed: f64,
        /// The commanded turn rate in rad/s.
        turn_rate: f64,
    },
}
