//! End-to-end tests of the Pioneer link against the simulated robot server on loopback TCP.

use std::time::Duration;
use uavplan_rover_hw::protocol::Command;
use uavplan_rover_hw::{
    DriveCommand, FollowerParams, LinkConfig, LinkError, ParameterError, PathFollower, PioneerLink,
    Point, Pose, Rover, ServerConfig, SimulatedRobotServer, VehicleParams, drive_path,
};

/// The robot time between two information packets of [`fast_server`], seconds.
const ROBOT_PERIOD: f64 = 0.1;

/// Packets every 10 ms of real time, each 100 ms of robot time (the firmware's rate).
fn fast_server(silent_after_sips: Option<u32>) -> SimulatedRobotServer {
    SimulatedRobotServer::start(ServerConfig {
        sip_period: Duration::from_millis(10),
        time_scale: 10.0,
        max_duration: Duration::from_secs(20),
        silent_after_sips,
        ..ServerConfig::default()
    })
    .unwrap()
}

fn config() -> LinkConfig {
    LinkConfig {
        timeout: Duration::from_millis(300),
        ..LinkConfig::default()
    }
}

#[test]
fn a_planned_path_is_driven_over_loopback_tcp() {
    let server = fast_server(None);
    let mut link = PioneerLink::connect_tcp(server.address(), config()).unwrap();
    assert_eq!(link.robot_identity(), ["SimRobot", "Pioneer", "p3dx-sim"]);
    let vehicle = VehicleParams::new(0.25, 0.5).unwrap();
    let path = vec![
        Point::new(0.0, 0.0),
        Point::new(1.5, 0.0),
        Point::new(1.5, 1.5),
    ];
    let mut follower = PathFollower::new(
        path,
        vehicle,
        FollowerParams::for_vehicle(&vehicle, ROBOT_PERIOD),
    )
    .unwrap();
    let report = drive_path(&mut link, &mut follower, 1_000).unwrap();
    assert!(report.finished, "did not reach the goal");
    assert!(
        report.max_cross_track < 0.5,
        "cross-track {}",
        report.max_cross_track
    );
    assert!(
        report.mean_cross_track > 0.0 && report.mean_cross_track <= report.max_cross_track,
        "mean cross-track {} against max {}",
        report.mean_cross_track,
        report.max_cross_track
    );
    assert_eq!(link.decoder_stats().bad_checksum, 0);
    link.close().unwrap();
    let seen = server.join();
    assert!(seen.handshake_done && seen.closed_by_client);
    assert_eq!(&seen.commands[..2], &[Command::Open, Command::Enable(true)]);
    assert!(
        seen.commands
            .iter()
            .any(|c| matches!(c, Command::RVel(r) if *r > 0)),
        "never turned left"
    );
    assert!(
        (seen.final_pose.position - Point::new(1.5, 1.5)).norm() < 0.1,
        "ended at {:?}",
        seen.final_pose
    );
}

#[test]
fn a_silent_robot_is_a_timeout_and_is_told_to_stop() {
    let server = fast_server(Some(3));
    let mut link = PioneerLink::connect_tcp(server.address(), config()).unwrap();
    link.send(uavplan_rover_hw::DriveCommand {
        speed: 0.2,
        turn_rate: 0.0,
    })
    .unwrap();
    let mut poses = 0;
    let error = loop {
        match link.read_pose() {
            Ok(_) => poses += 1,
            Err(error) => break error,
        }
        assert!(poses <= 3, "more poses than packets sent");
    };
    assert!(matches!(error, LinkError::Timeout { .. }), "{error}");
    drop(link);
    let seen = server.join();
    assert_eq!(seen.sips_sent, 3);
    assert!(
        seen.commands_after_silence
            .starts_with(&[Command::Vel(0), Command::RVel(0)]),
        "{:?}",
        seen.commands_after_silence
    );
}

#[test]
fn a_closed_port_is_a_connection_error_not_a_hang() {
    // Bind, learn the port, close it: nothing listens there any more.
    let address = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap();
    let error = PioneerLink::connect_tcp(address, config())
        .err()
        .expect("nothing listens");
    // It was `Io`, "robot link i/o failed: Connection refused (os error 111)": no address.
    assert!(
        matches!(&error, LinkError::Connect { address: a, source }
            if *a == address && source.kind() == std::io::ErrorKind::ConnectionRefused),
        "{error}"
    );
    // The cause is the error's source (printed after it by the CLI), not in its message.
    assert_eq!(
        error.to_string(),
        format!("TCP connection to {address} failed")
    );
}

#[test]
fn an_address_that_does_not_resolve_is_named() {
    // No port: refused by the resolver without asking any name server.
    let error = PioneerLink::connect_tcp("robot-without-a-port", config())
        .err()
        .expect("no such address");
    assert!(
        matches!(&error, LinkError::Resolve { address, .. } if address == "robot-without-a-port"),
        "{error}"
    );
    assert_eq!(
        error.to_string(),
        "cannot resolve the robot's address robot-without-a-port"
    );
}

/// `LinkConfig { timeout: 0 }` failed as `Io("cannot set a 0 duration timeout")`.
#[test]
fn a_zero_duration_in_the_link_config_is_a_parameter_error() {
    let server = fast_server(None);
    for (field, broken) in [
        (
            "timeout",
            LinkConfig {
                timeout: Duration::ZERO,
                ..config()
            },
        ),
        (
            "poll",
            LinkConfig {
                poll: Duration::ZERO,
                ..config()
            },
        ),
        (
            "pulse_interval",
            LinkConfig {
                pulse_interval: Duration::ZERO,
                ..config()
            },
        ),
    ] {
        assert_eq!(
            broken.validate(),
            Err(ParameterError::NotPositive {
                name: field,
                value: 0.0
            })
        );
        let error = PioneerLink::connect_tcp(server.address(), broken)
            .err()
            .expect("refused");
        assert!(
            matches!(&error, LinkError::Config(ParameterError::NotPositive { name, .. }) if *name == field),
            "{error}"
        );
        assert_eq!(
            error.to_string(),
            format!("invalid link configuration: {field} must be positive and finite, got 0")
        );
    }
    // The server still serves a client with a good configuration.
    PioneerLink::connect_tcp(server.address(), config())
        .unwrap()
        .close()
        .unwrap();
    assert!(server.join().handshake_done);
}

/// A zero or NaN time scale, or a NaN start, was accepted: the server then reported NaN
/// while the client read (0, 0).
#[test]
fn a_server_config_that_cannot_work_is_refused_with_the_field() {
    let nan = f64::NAN;
    for (field, broken) in [
        (
            "time_scale",
            ServerConfig {
                time_scale: 0.0,
                ..ServerConfig::default()
            },
        ),
        (
            "time_scale",
            ServerConfig {
                time_scale: nan,
                ..ServerConfig::default()
            },
        ),
        (
            "sip_period",
            ServerConfig {
                sip_period: Duration::ZERO,
                ..ServerConfig::default()
            },
        ),
        (
            "watchdog",
            ServerConfig {
                watchdog: Duration::ZERO,
                ..ServerConfig::default()
            },
        ),
        (
            "start.position.x",
            ServerConfig {
                start: Pose::new(nan, 0.0, 0.0),
                ..ServerConfig::default()
            },
        ),
        (
            "start.heading",
            ServerConfig {
                start: Pose::new(0.0, 0.0, f64::INFINITY),
                ..ServerConfig::default()
            },
        ),
    ] {
        let named = |e: &ParameterError| match e {
            ParameterError::NotPositive { name, .. } | ParameterError::NotFinite { name, .. } => {
                *name == field
            }
            _ => false,
        };
        assert!(broken.validate().is_err_and(|e| named(&e)), "{field}");
        let error = SimulatedRobotServer::start(broken).err().expect("refused");
        assert_eq!(error.kind(), std::io::ErrorKind::InvalidInput);
        let inner = error
            .get_ref()
            .and_then(|e| e.downcast_ref::<ParameterError>())
            .expect("a parameter error");
        assert!(named(inner), "{field}: {inner}");
    }
    assert_eq!(ServerConfig::default().validate(), Ok(()));
}

/// After a pause `read_pose` returned the first packet queued while it paused (x = 0.02)
/// rather than the robot's pose then (0.08 on).
#[test]
fn after_a_pause_the_newest_pose_is_read_not_the_oldest() {
    // Robot time is real time here: 10 ms packets, each 10 ms of motion.
    let server = SimulatedRobotServer::start(ServerConfig {
        sip_period: Duration::from_millis(10),
        max_duration: Duration::from_secs(20),
        ..ServerConfig::default()
    })
    .unwrap();
    let mut link = PioneerLink::connect_tcp(server.address(), config()).unwrap();
    link.send(DriveCommand {
        speed: 0.2,
        turn_rate: 0.0,
    })
    .unwrap();
    let before = link.read_pose().unwrap();
    assert!(before.position.x < 0.05, "{before:?}");
    std::thread::sleep(Duration::from_millis(1_000));
    let after = link.read_pose().unwrap();
    // The read took every packet of the pause (about 100), for a filter to step over.
    let taken = link.poses_in_last_read();
    assert!(taken > 1, "{taken} packets in the pause");
    link.send(DriveCommand::STOP).unwrap();
    // The next read waits for a packet newer than the last.
    let next = link.read_pose().unwrap();
    assert!(
        next.position.x >= after.position.x,
        "{next:?} after {after:?}"
    );
    link.close().unwrap();
    let seen = server.join();
    // About 0.2 m in the second; the packets queued early in it were at a few centimetres.
    assert!(after.position.x > 0.15, "{after:?}");
    // The robot stopped a few packets after the read.
    let end = seen.final_pose.position.x;
    assert!(
        end >= after.position.x && end - after.position.x < 0.03,
        "read {after:?}, the robot ended at {end}"
    );
}

#[test]
fn no_robot_at_all_is_a_handshake_timeout() {
    // A listener that accepts and never answers.
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let address = listener.local_addr().unwrap();
    let mut link = PioneerLink::connect_tcp(address, config());
    let error = link
        .as_mut()
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(error.starts_with("no SYNC0 echo from the robot"), "{error}");
    drop(listener);
}

/// A server no client reaches (the client failed first) waited for one until `max_duration`:
/// a run whose link was refused hung for its whole drive budget. `stop` ends it within a
/// poll; the check is only that it comes long before the server's minute (not a speed).
#[test]
fn a_server_told_to_stop_stops_without_a_client() {
    let server = SimulatedRobotServer::start(ServerConfig {
        max_duration: Duration::from_secs(60),
        ..ServerConfig::default()
    })
    .unwrap();
    let started = std::time::Instant::now();
    let report = server.stop();
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "{:?}",
        started.elapsed()
    );
    assert!(!report.handshake_done && report.sips_sent == 0);
}
