//! An in-process simulated Pioneer robot server on loopback TCP, for tests: it answers the
//! handshake, obeys OPEN, ENABLE, VEL, RVEL, PULSE and CLOSE, integrates the commanded
//! unicycle exactly, and sends information packets. It binds 127.0.0.1 only, serves one
//! client, and stops by itself (after CLOSE, end of stream, or `max_duration`).

use crate::error::{ParameterError, finite, finite_point, nonzero, positive};
use crate::protocol::sip::{HEADING_UNITS_PER_TURN, POSITION_MASK};
use crate::protocol::{
    ClientPacket, Command, DecoderStats, FrameDecoder, Phase, ServerPacket, Sip,
};
use crate::vehicle::{Pose, integrate_arc};
use std::io::{ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How the simulated robot behaves.
#[derive(Clone, Debug, PartialEq)]
pub struct ServerConfig {
    /// Real time between information packets (the firmware's default is 100 ms).
    pub sip_period: Duration,
    /// Simulated seconds per real second, so tests run a long drive quickly.
    pub time_scale: f64,
    /// The server ends after this much real time whatever happens.
    pub max_duration: Duration,
    /// Stop sending information packets after this many (to test timeouts); commands are
    /// still read and recorded.
    pub silent_after_sips: Option<u32>,
    /// The robot stops when no command arrives for this long in real time (the firmware's
    /// watchdog).
    pub watchdog: Duration,
    /// Where the robot starts (its odometry origin is (0, 0), so positions are reported
    /// relative to the origin of this pose's frame).
    pub start: Pose,
}

impl ServerConfig {
    /// Checks that the robot can run: `sip_period` and `watchdog` not zero, `time_scale`
    /// positive and finite, and `start` finite. The error names the field.
    pub fn validate(&self) -> Result<(), ParameterError> {
        nonzero("sip_period", self.sip_period)?;
        positive("time_scale", self.time_scale)?;
        nonzero("watchdog", self.watchdog)?;
        finite_point(
            ["start.position.x", "start.position.y"],
            self.start.position,
        )?;
        finite("start.heading", self.start.heading)?;
        Ok(())
    }
}

impl Default for ServerConfig {
    /// 100 ms packets in real time, 10 s at most, watchdog 2 s, start at the origin facing +x.
    fn default() -> Self {
        Self {
            sip_period: Duration::from_millis(100),
            time_scale: 1.0,
            max_duration: Duration::from_secs(10),
            silent_after_sips: None,
            watchdog: Duration::from_secs(2),
            start: Pose::new(0.0, 0.0, 0.0),
        }
    }
}

/// What the server saw, returned when it stops.
#[derive(Clone, Debug, PartialEq)]
pub struct ServerReport {
    /// Every command received after the handshake, in order.
    pub commands: Vec<Command>,
    /// Information packets sent.
    pub sips_sent: u32,
    /// The commands that arrived after the server went silent.
    pub commands_after_silence: Vec<Command>,
    /// Where the simulated robot ended.
    pub final_pose: Pose,
    /// The server's decoder counts.
    pub decoder: DecoderStats,
    /// Whether a client connected and completed the handshake.
    pub handshake_done: bool,
    /// Whether the client sent CLOSE.
    pub closed_by_client: bool,
}

/// A running simulated robot server.
pub struct SimulatedRobotServer {
    address: SocketAddr,
    handle: JoinHandle<ServerReport>,
    /// Set by [`SimulatedRobotServer::stop`]: the server stops at its next poll.
    stop: Arc<AtomicBool>,
}

impl SimulatedRobotServer {
    /// Binds 127.0.0.1 on a free port and serves one client in a thread.
    ///
    /// A configuration [`ServerConfig::validate`] refuses is an error of kind
    /// [`ErrorKind::InvalidInput`] whose inner error is that [`ParameterError`]
    /// (`error.get_ref()` and `downcast_ref::<ParameterError>()` give it back); nothing is
    /// bound then.
    pub fn start(config: ServerConfig) -> std::io::Result<Self> {
        config
            .validate()
            .map_err(|e| std::io::Error::new(ErrorKind::InvalidInput, e))?;
        let listener = TcpListener::bind("127.0.0.1:0")?;
        let address = listener.local_addr()?;
        listener.set_nonblocking(true)?;
        let stop = Arc::new(AtomicBool::new(false));
        let told = Arc::clone(&stop);
        let handle = std::thread::spawn(move || serve(listener, config, &told));
        Ok(Self {
            address,
            handle,
            stop,
        })
    }

    /// Where to connect.
    pub fn address(&self) -> SocketAddr {
        self.address
    }

    /// Tells the server to stop within a poll (a few milliseconds), whether or not a client
    /// came, and returns its report: for a client that failed before it connected, which
    /// [`SimulatedRobotServer::join`] would wait for until `max_duration`.
    pub fn stop(self) -> ServerReport {
        self.stop.store(true, Ordering::Relaxed);
        self.join()
    }

    /// Waits for the server to stop and returns its report (a default report if its
    /// thread panicked, which it does not by construction).
    pub fn join(self) -> ServerReport {
        self.handle.join().unwrap_or_else(|_| ServerReport {
            commands: Vec::new(),
            sips_sent: 0,
            commands_after_silence: Vec::new(),
            final_pose: Pose::new(f64::NAN, f64::NAN, 0.0),
            decoder: DecoderStats::default(),
            handshake_done: false,
            closed_by_client: false,
        })
    }
}

/// The robot's state as the server integrates it.
struct Robot {
    pose: Pose,
    speed: f64,
    turn_rate: f64,
    enabled: bool,
}

impl Robot {
    fn sip(&self) -> Sip {
        let x_mm = (self.pose.position.x * 1000.0).round() as i64;
        let y_mm = (self.pose.position.y * 1000.0).round() as i64;
        let units =
            (self.pose.heading / std::f64::consts::TAU * f64::from(HEADING_UNITS_PER_TURN)).round();
        let wheel = (self.speed * 1000.0).round() as i16;
        Sip {
            motor_status: if self.speed != 0.0 || self.turn_rate != 0.0 {
                3
            } else {
                2
            },
            x: (x_mm.rem_euclid(0x8000) as u16) & POSITION_MASK,
            y: (y_mm.rem_euclid(0x8000) as u16) & POSITION_MASK,
            heading: units as i16,
            left_velocity: wheel,
            right_velocity: wheel,
            battery: 130,
            stall_and_bumpers: 0,
            control: units as i16,
            flags: u16::from(self.enabled),
            compass: 0,
            sonar: Vec::new(),
            rest: Vec::new(),
        }
    }
}

fn serve(listener: TcpListener, config: ServerConfig, stop: &AtomicBool) -> ServerReport {
    let started = Instant::now();
    let deadline = started + config.max_duration;
    let mut report = ServerReport {
        commands: Vec::new(),
        sips_sent: 0,
        commands_after_silence: Vec::new(),
        final_pose: config.start,
        decoder: DecoderStats::default(),
        handshake_done: false,
        closed_by_client: false,
    };
    let Some(mut stream) = accept_before(&listener, deadline, stop) else {
        return report;
    };
    let mut robot = Robot {
        pose: config.start,
        speed: 0.0,
        turn_rate: 0.0,
        enabled: false,
    };
    let mut decoder = FrameDecoder::new();
    let mut buffer = [0u8; 512];
    let mut phase = Phase::Sync;
    let mut next_sync = 0u8;
    let mut open = false;
    let mut last_command = Instant::now();
    let mut next_sip = Instant::now() + config.sip_period;
    let dt = config.sip_period.as_secs_f64() * config.time_scale;
    'serve: while Instant::now() < deadline && !stop.load(Ordering::Relaxed) {
        match stream.read(&mut buffer) {
            Ok(0) => break,
            Ok(n) => decoder.push(&buffer[..n]),
            Err(e)
                if matches!(
                    e.kind(),
                    ErrorKind::WouldBlock | ErrorKind::TimedOut | ErrorKind::Interrupted
                ) => {}
            Err(_) => break,
        }
        while let Some(payload) = decoder.next_frame() {
            let Ok(packet) = ClientPacket::decode(&payload) else {
                continue;
            };
            let Ok(command) = Command::from_packet(&packet, phase) else {
                continue;
            };
            last_command = Instant::now();
            let silent = config
                .silent_after_sips
                .is_some_and(|n| report.sips_sent >= n);
            match command {
                Command::Sync0 | Command::Sync1 | Command::Sync2 => {
                    let step = match command {
                        Command::Sync0 => 0,
                        Command::Sync1 => 1,
                        _ => 2,
                    };
                    // A SYNC out of order restarts the handshake, as the firmware does.
                    next_sync = if step == next_sync {
                        step + 1
                    } else {
                        u8::from(step == 0)
                    };
                    let rest = if step == 2 {
                        b"SimRobot\0Pioneer\0p3dx-sim\0".to_vec()
                    } else {
                        Vec::new()
                    };
                    let reply = ServerPacket::SyncReply { step, rest };
                    if send(&mut stream, &reply).is_err() {
                        break 'serve;
                    }
                    if next_sync == 3 {
                        phase = Phase::Connected;
                        report.handshake_done = true;
                    }
                    continue;
                }
                Command::Open => open = true,
                Command::Close => {
                    report.commands.push(command);
                    report.closed_by_client = true;
                    break 'serve;
                }
                Command::Enable(on) => robot.enabled = on,
                Command::Vel(mm_per_s) => robot.speed = f64::from(mm_per_s) / 1000.0,
                Command::RVel(deg_per_s) => robot.turn_rate = f64::from(deg_per_s).to_radians(),
                Command::Pulse => {}
            }
            report.commands.push(command);
            if silent {
                report.commands_after_silence.push(command);
            }
        }
        if last_command.elapsed() >= config.watchdog {
            robot.speed = 0.0;
            robot.turn_rate = 0.0;
        }
        if open && Instant::now() >= next_sip {
            next_sip += config.sip_period;
            if robot.enabled {
                robot.pose = integrate_arc(robot.pose, robot.speed, robot.turn_rate, dt);
            }
            let silent = config
                .silent_after_sips
                .is_some_and(|n| report.sips_sent >= n);
            if !silent {
                if send(&mut stream, &ServerPacket::Sip(robot.sip())).is_err() {
                    break;
                }
                report.sips_sent += 1;
            }
        }
    }
    report.final_pose = robot.pose;
    report.decoder = decoder.stats();
    report
}

fn send(stream: &mut TcpStream, packet: &ServerPacket) -> std::io::Result<()> {
    let bytes = packet.encode().map_err(std::io::Error::other)?;
    stream.write_all(&bytes)
}

/// Accepts one client before `deadline` (or `stop`), polling the non-blocking listener.
fn accept_before(
    listener: &TcpListener,
    deadline: Instant,
    stop: &AtomicBool,
) -> Option<TcpStream> {
    while Instant::now() < deadline && !stop.load(Ordering::Relaxed) {
        match listener.accept() {
            Ok((stream, _)) => {
                // A short read timeout makes the serve loop poll; the OS socket is blocking.
                stream.set_nonblocking(false).ok()?;
                stream
                    .set_read_timeout(Some(Duration::from_millis(2)))
                    .ok()?;
                stream.set_nodelay(true).ok()?;
                return Some(stream);
            }
            Err(e) if e.kind() == ErrorKind::WouldBlock => {
                std::thread::sleep(Duration::from_millis(2))
            }
            Err(_) => return None,
        }
    }
    None
}
