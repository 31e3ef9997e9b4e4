//! End-to-end tests of the Pioneer link against the simulated robot server on loopback TCP.

use std::time::Duration;
use uavplan_geom::Point;
use uavplan_rover_hw::protocol::Command;
use uavplan_rover_hw::{
    FollowerParams, LinkConfig, LinkError, PathFollower, PioneerLink, Rover, ServerConfig,
    SimulatedRobotServer, VehicleParams, drive_path,
};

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
    let mut follower =
        PathFollower::new(path, vehicle, FollowerParams::for_vehicle(&vehicle)).unwrap();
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
    assert!(
        matches!(&error, LinkError::Io(e) if e.kind() == std::io::ErrorKind::ConnectionRefused),
        "{error}"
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
