//! The link to a Pioneer-class robot over any byte stream (a serial port, or TCP to
//! MobileSim/AMRISim or to [`crate::SimulatedRobotServer`]): the SYNC handshake, OPEN, ENABLE,
//! velocity commands, PULSE, poses from server information packets, and timeouts.

use crate::error::{LinkError, ParameterError, nonzero};
use crate::protocol::sip::POSITION_MASK;
use crate::protocol::{Command, FrameDecoder, ServerPacket, Sip};
use crate::rover::Rover;
use crate::vehicle::{DriveCommand, Pose};
use std::fmt::Display;
use std::io::{ErrorKind, Read, Write};
use std::net::{TcpStream, ToSocketAddrs};
use std::time::{Duration, Instant};

/// How the link waits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LinkConfig {
    /// How long to wait for a handshake reply or an information packet before giving up
    /// (and telling the robot to stop).
    pub timeout: Duration,
    /// Send a PULSE when nothing else was sent for this long, so that the firmware's
    /// watchdog (about 2 s) does not stop the robot.
    pub pulse_interval: Duration,
    /// The read timeout set on a TCP stream by [`PioneerLink::connect_tcp`]: how often the
    /// link checks its own deadline.
    pub poll: Duration,
}

impl LinkConfig {
    /// Checks that no duration is zero (a zero timeout would give up before the first read;
    /// a zero poll cannot be set on a socket). The error names the field.
    pub fn validate(&self) -> Result<(), ParameterError> {
        nonzero("timeout", self.timeout)?;
        nonzero("pulse_interval", self.pulse_interval)?;
        nonzero("poll", self.poll)?;
        Ok(())
    }
}

impl Default for LinkConfig {
    /// 1 s timeout (ten missed information packets), a pulse every 1 s, 10 ms polling.
    fn default() -> Self {
        Self {
            timeout: Duration::from_secs(1),
            pulse_interval: Duration::from_secs(1),
            poll: Duration::from_millis(10),
        }
    }
}

/// Odometry unwrapping: XPOS and YPOS are 15 bits and roll over; successive deltas are
/// taken modulo 2^15 into `[-2^14, 2^14)`, which holds while the robot moves less than
/// 16 m between packets.
#[derive(Clone, Copy, Debug, Default)]
struct Unwrapped {
    last: Option<(u16, u16)>,
    x_mm: i64,
    y_mm: i64,
}

fn signed_15(delta: i64) -> i64 {
    (delta + 0x4000).rem_euclid(0x8000) - 0x4000
}

impl Unwrapped {
    fn update(&mut self, sip: &Sip) {
        let (x, y) = (sip.x & POSITION_MASK, sip.y & POSITION_MASK);
        match self.last {
            None => {
                self.x_mm = signed_15(i64::from(x));
                self.y_mm = signed_15(i64::from(y));
            }
            Some((last_x, last_y)) => {
                self.x_mm += signed_15(i64::from(x) - i64::from(last_x));
                self.y_mm += signed_15(i64::from(y) - i64::from(last_y));
            }
        }
        self.last = Some((x, y));
    }
}

/// A connected robot.
pub struct PioneerLink<S: Read + Write> {
    stream: S,
    decoder: FrameDecoder,
    config: LinkConfig,
    last_sent: Instant,
    odometry: Unwrapped,
    robot_identity: Vec<String>,
    malformed: u64,
    /// Information packets the last `read_pose` took.
    sips_in_last_read: usize,
    /// The turn rate asked for and not yet sent, deg/s ([`turn_rate_argument`]).
    turn_rate_owed: f64,
    closed: bool,
    /// Switches the stream between blocking (with its read timeout) and non-blocking reads,
    /// for taking what has already arrived without waiting; `None` for a stream that
    /// cannot (then only what was read before is drained).
    set_nonblocking: Option<fn(&S, bool) -> std::io::Result<()>>,
}

impl PioneerLink<TcpStream> {
    /// Connects over TCP (MobileSim listens on port 8101) and sets the stream's read
    /// timeout to `config.poll`. Each address `address` resolves to is tried in turn, each
    /// for at most `config.timeout`. Every error names the address:
    /// - a name that does not resolve is [`LinkError::Resolve`], with `address` as given;
    /// - an address where nothing answers within the timeout is
    ///   [`LinkError::ConnectTimeout`] rather than a hang;
    /// - a refused connection (a port where nothing listens) or any other failure to
    ///   connect is [`LinkError::Connect`];
    ///
    /// the last address tried names the error when there are several. A `config` that
    /// [`LinkConfig::validate`] refuses is [`LinkError::Config`], before any connection.
    pub fn connect_tcp(
        address: impl ToSocketAddrs + Display,
        config: LinkConfig,
    ) -> Result<Self, LinkError> {
        config.validate().map_err(LinkError::Config)?;
        let resolve_error = |source| LinkError::Resolve {
            address: address.to_string(),
            source,
        };
        let candidates = address.to_socket_addrs().map_err(resolve_error)?;
        let mut last_error = None;
        for candidate in candidates {
            match TcpStream::connect_timeout(&candidate, config.timeout) {
                Ok(stream) => {
                    stream
                        .set_read_timeout(Some(config.poll))
                        .map_err(LinkError::Io)?;
                    stream.set_nodelay(true).map_err(LinkError::Io)?;
                    return Self::open(stream, config, Some(TcpStream::set_nonblocking));
                }
                Err(e) if matches!(e.kind(), ErrorKind::TimedOut | ErrorKind::WouldBlock) => {
                    last_error = Some(LinkError::ConnectTimeout {
                        address: candidate,
                        waited: config.timeout,
                    });
                }
                Err(source) => {
                    last_error = Some(LinkError::Connect {
                        address: candidate,
                        source,
                    })
                }
            }
        }
        Err(last_error.unwrap_or_else(|| {
            resolve_error(std::io::Error::new(
                ErrorKind::AddrNotAvailable,
                "the address resolves to no socket address",
            ))
        }))
    }
}

impl<S: Read + Write> PioneerLink<S> {
    /// Runs the handshake (SYNC0, SYNC1, SYNC2, each answered by its echo), then OPEN and
    /// ENABLE. The stream should have a read timeout shorter than `config.timeout`
    /// (a read that blocks forever cannot be timed out). A `config` that
    /// [`LinkConfig::validate`] refuses is [`LinkError::Config`].
    ///
    /// Over a stream of unknown type the link cannot read without waiting, so
    /// [`Rover::read_pose`] drains only the bytes it has already read;
    /// [`PioneerLink::connect_tcp`] drains the socket as well.
    pub fn connect(stream: S, config: LinkConfig) -> Result<Self, LinkError> {
        Self::open(stream, config, None)
    }

    /// [`PioneerLink::connect`], with a way to switch the stream to non-blocking reads.
    fn open(
        stream: S,
        config: LinkConfig,
        set_nonblocking: Option<fn(&S, bool) -> std::io::Result<()>>,
    ) -> Result<Self, LinkError> {
        config.validate().map_err(LinkError::Config)?;
        let mut link = Self {
            stream,
            decoder: FrameDecoder::new(),
            config,
            last_sent: Instant::now(),
            odometry: Unwrapped::default(),
            robot_identity: Vec::new(),
            malformed: 0,
            sips_in_last_read: 0,
            turn_rate_owed: 0.0,
            closed: false,
            set_nonblocking,
        };
        for (step, command, waiting_for) in [
            (0, Command::Sync0, "SYNC0 echo"),
            (1, Command::Sync1, "SYNC1 echo"),
            (2, Command::Sync2, "SYNC2 echo"),
        ] {
            link.send_command(command)?;
            let rest = link.wait_for(waiting_for, |packet| match packet {
                ServerPacket::SyncReply { step: got, rest } if got == step => Some(rest),
                _ => None,
            })?;
            if step == 2 {
                link.robot_identity = rest
                    .split(|b| *b == 0)
                    .filter(|s| !s.is_empty())
                    .map(|s| String::from_utf8_lossy(s).into_owned())
                    .collect();
            }
        }
        link.send_command(Command::Open)?;
        link.send_command(Command::Enable(true))?;
        Ok(link)
    }

    /// The robot's name, class and subclass from the SYNC2 reply.
    pub fn robot_identity(&self) -> &[String] {
        &self.robot_identity
    }

    /// Frames with a good checksum whose contents did not parse, plus the decoder's counts.
    pub fn malformed_packets(&self) -> u64 {
        self.malformed
    }

    /// The decoder's counts of frames and of skipped bytes.
    pub fn decoder_stats(&self) -> crate::protocol::DecoderStats {
        self.decoder.stats()
    }

    /// Sends one command.
    pub fn send_command(&mut self, command: Command) -> Result<(), LinkError> {
        self.stream
            .write_all(&command.encode())
            .map_err(LinkError::Io)?;
        self.stream.flush().map_err(LinkError::Io)?;
        self.last_sent = Instant::now();
        Ok(())
    }

    /// Stops the robot and sends CLOSE. Dropping the link does the same, ignoring errors.
    pub fn close(mut self) -> Result<(), LinkError> {
        self.closed = true;
        self.send_command(Command::Vel(0))?;
        self.send_command(Command::RVel(0))?;
        self.send_command(Command::Close)
    }

    /// Tells the robot to stop, ignoring failures: used on the way out of an error.
    fn stop_best_effort(&mut self) {
        let _ = self.send_command(Command::Vel(0));
        let _ = self.send_command(Command::RVel(0));
    }

    /// Reads until `want` accepts a packet, or the timeout passes.
    fn wait_for<T>(
        &mut self,
        waiting_for: &'static str,
        mut want: impl FnMut(ServerPacket) -> Option<T>,
    ) -> Result<T, LinkError> {
        let start = Instant::now();
        let mut buffer = [0u8; 512];
        loop {
            while let Some(payload) = self.decoder.next_frame() {
                match ServerPacket::decode(&payload) {
                    Ok(packet) => {
                        if let Some(found) = want(packet) {
                            return Ok(found);
                        }
                    }
                    Err(_) => self.malformed += 1,
                }
            }
            let waited = start.elapsed();
            if waited >= self.config.timeout {
                self.stop_best_effort();
                return Err(LinkError::Timeout {
                    waiting_for,
                    waited,
                });
            }
            if self.last_sent.elapsed() >= self.config.pulse_interval {
                self.send_command(Command::Pulse)?;
            }
            match self.stream.read(&mut buffer) {
                Ok(0) => {
                    self.stop_best_effort();
                    return Err(LinkError::Closed { waiting_for });
                }
                Ok(n) => self.decoder.push(&buffer[..n]),
                Err(e)
                    if matches!(
                        e.kind(),
                        ErrorKind::WouldBlock | ErrorKind::TimedOut | ErrorKind::Interrupted
                    ) => {}
                Err(e) => {
                    self.stop_best_effort();
                    return Err(LinkError::Io(e));
                }
            }
        }
    }
}

impl<S: Read + Write> PioneerLink<S> {
    /// Pushes into the decoder every byte that has already arrived, without waiting: reads
    /// in non-blocking mode until the stream has nothing more. Without a non-blocking mode
    /// it reads nothing. An end of stream is left for the next blocking read to report.
    fn read_available(&mut self) -> Result<(), LinkError> {
        let Some(set_nonblocking) = self.set_nonblocking else {
            return Ok(());
        };
        set_nonblocking(&self.stream, true).map_err(LinkError::Io)?;
        let mut buffer = [0u8; 4096];
        let result = loop {
            match self.stream.read(&mut buffer) {
                Ok(0) => break Ok(()),
                Ok(n) => self.decoder.push(&buffer[..n]),
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {
                    break Ok(());
                }
                Err(e) => break Err(e),
            }
        };
        let restored = set_nonblocking(&self.stream, false);
        if let Err(e) = result.and(restored) {
            self.stop_best_effort();
            return Err(LinkError::Io(e));
        }
        Ok(())
    }

    /// Moves the odometry on by one information packet and returns the pose it gives.
    fn take_sip(&mut self, sip: Sip) -> Pose {
        self.odometry.update(&sip);
        Pose::new(
            self.odometry.x_mm as f64 / 1000.0,
            self.odometry.y_mm as f64 / 1000.0,
            sip.heading_radians(),
        )
    }
}

impl<S: Read + Write> Drop for PioneerLink<S> {
    fn drop(&mut self) {
        if !self.closed {
            self.stop_best_effort();
            let _ = self.send_command(Command::Close);
        }
    }
}

/// Metres to the VEL argument (mm/s), rounded and saturated.
fn velocity_argument(speed: f64) -> i16 {
    (speed * 1000.0)
        .round()
        .clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16
}

/// Radians per second to the RVEL argument, in whole deg/s, with the rate the earlier
/// commands owe (`owed`, deg/s) added and what this one leaves owing put back: error
/// diffusion, so that over the cycles the robot turns through the angle asked. Truncated
/// towards zero, a rate under 1 deg/s (a 14.3 m turning radius at 0.25 m/s) was never sent
/// and the robot drove straight; now a command may turn up to 1 deg/s tighter than asked,
/// for a cycle, and what is owed is always under 1 deg/s.
fn turn_rate_argument(turn_rate: f64, owed: &mut f64) -> i16 {
    let wanted = turn_rate.to_degrees() + *owed;
    let sent = wanted
        .trunc()
        .clamp(f64::from(i16::MIN), f64::from(i16::MAX));
    *owed = (wanted - sent).clamp(-1.0, 1.0);
    sent as i16
}

impl<S: Read + Write> Rover for PioneerLink<S> {
    /// Sends VEL (mm/s) then RVEL (deg/s).
    fn send(&mut self, command: DriveCommand) -> Result<(), LinkError> {
        if !(command.speed.is_finite() && command.turn_rate.is_finite()) {
            return Err(LinkError::NonFiniteCommand {
                speed: command.speed,
                turn_rate: command.turn_rate,
            });
        }
        if command == DriveCommand::STOP {
            // A stop owes nothing: the next drive starts afresh.
            self.turn_rate_owed = 0.0;
        }
        let turn_rate = turn_rate_argument(command.turn_rate, &mut self.turn_rate_owed);
        self.send_command(Command::Vel(velocity_argument(command.speed)))?;
        self.send_command(Command::RVel(turn_rate))
    }

    /// The newest pose: every information packet that has already arrived is taken (the
    /// odometry sees each one) and the last complete one gives the pose, so a controller
    /// that paused does not act on stale packets; when none has arrived it waits for the
    /// next. The pose is the robot's odometry, unwrapped, in metres and radians.
    fn read_pose(&mut self) -> Result<Pose, LinkError> {
        self.sips_in_last_read = 0;
        self.read_available()?;
        let mut newest = None;
        let mut taken = 0;
        while let Some(payload) = self.decoder.next_frame() {
            match ServerPacket::decode(&payload) {
                Ok(ServerPacket::Sip(sip)) => {
                    newest = Some(self.take_sip(sip));
                    taken += 1;
                }
                Ok(_) => {}
                Err(_) => self.malformed += 1,
            }
        }
        if let Some(pose) = newest {
            self.sips_in_last_read = taken;
            return Ok(pose);
        }
        let sip = self.wait_for("server information packet", |packet| match packet {
            ServerPacket::Sip(sip) => Some(sip),
            _ => None,
        })?;
        self.sips_in_last_read = 1;
        Ok(self.take_sip(sip))
    }

    fn poses_in_last_read(&self) -> usize {
        self.sips_in_last_read
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn odometry_unwraps_across_the_15_bit_roll_over() {
        let mut odometry = Unwrapped::default();
        let sip = |x: u16, y: u16| Sip {
            motor_status: 3,
            x,
            y,
            heading: 0,
            left_velocity: 0,
            right_velocity: 0,
            battery: 120,
            stall_and_bumpers: 0,
            control: 0,
            flags: 0,
            compass: 0,
            sonar: vec![],
            rest: vec![],
        };
        odometry.update(&sip(32_760, 5));
        assert_eq!((odometry.x_mm, odometry.y_mm), (-8, 5));
        odometry.update(&sip(3, 32_767));
        assert_eq!((odometry.x_mm, odometry.y_mm), (3, -1));
    }

    #[test]
    fn turn_rates_carry_what_whole_degrees_leave_and_speeds_round_to_nearest() {
        let mut owed = 0.0;
        assert_eq!(turn_rate_argument(0.4999, &mut owed), 28);
        assert!((owed - (0.4999_f64.to_degrees() - 28.0)).abs() < 1e-12);
        let mut owed = 0.0;
        assert_eq!(turn_rate_argument(-0.4999, &mut owed), -28);
        // 0.6 deg/s, which truncation sent as 0 every time: 0 or 1, 6 degrees in 10 cycles
        // (give or take the one owed).
        let mut owed = 0.0;
        let slow = 0.6_f64.to_radians();
        let sent: Vec<i16> = (0..10)
            .map(|_| turn_rate_argument(slow, &mut owed))
            .collect();
        assert!(sent.iter().all(|&s| s == 0 || s == 1), "{sent:?}");
        assert!(matches!(sent.iter().sum::<i16>(), 5 | 6), "{sent:?}");
        assert_eq!(velocity_argument(0.2496), 250);
        assert_eq!(velocity_argument(1e9), i16::MAX);
    }

    proptest::proptest! {
        /// Over any run of commands within RVEL's range, the whole degrees sent add up to
        /// the rate asked for, within 1 deg/s.
        #[test]
        fn the_turn_sent_adds_up_to_the_turn_asked(
            rates in proptest::collection::vec(-100.0..100.0_f64, 1..200),
        ) {
            let mut owed = 0.0;
            let (mut asked, mut sent) = (0.0, 0.0);
            for rate in rates {
                asked += rate;
                sent += f64::from(turn_rate_argument(rate.to_radians(), &mut owed));
                proptest::prop_assert!((asked - sent).abs() < 1.0 + 1e-9, "{asked} {sent}");
            }
        }
    }
}
