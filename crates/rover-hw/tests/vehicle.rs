//! Property tests of the vehicle model: the turning radius is never violated.

use proptest::prelude::*;
use uavplan_rover_hw::{DriveCommand, Pose, Vehicle, VehicleParams, wrap_angle};

/// Relative slack for floating-point rounding in the arc geometry.
const ROUNDING: f64 = 1e-9;

proptest! {
    #[test]
    fn every_step_is_an_arc_no_tighter_than_the_minimum_radius(
        speed in 0.05f64..2.0,
        radius in 0.1f64..5.0,
        heading in -4.0f64..4.0,
        steps in prop::collection::vec((-3.0f64..3.0, -50.0f64..50.0, 0.001f64..0.5), 1..40),
    ) {
        let params = VehicleParams::new(speed, radius).unwrap();
        let mut vehicle = Vehicle::new(params, Pose::new(1.0, -2.0, heading));
        for (speed_asked, turn_asked, dt) in steps {
            let before = vehicle.pose();
            let flown = vehicle.step(DriveCommand { speed: speed_asked, turn_rate: turn_asked }, dt);
            let after = vehicle.pose();
            prop_assert!(flown.speed >= 0.0 && flown.speed <= speed);
            prop_assert!(flown.turn_rate.abs() <= flown.speed / radius * (1.0 + ROUNDING));
            let arc = flown.speed * dt;
            let turned = wrap_angle(after.heading - before.heading).abs();
            // Turning by `turned` along an arc of length `arc` means a radius arc / turned.
            prop_assert!(turned * radius <= arc * (1.0 + ROUNDING) + 1e-15,
                "turned {turned} over {arc} m with radius {radius}");
            // The chord of that arc: 2 R sin(turned / 2), or the arc itself when straight.
            let chord = (after.position - before.position).norm();
            let expected = if flown.turn_rate == 0.0 {
                arc
            } else {
                let r = flown.speed / flown.turn_rate.abs();
                2.0 * r * (flown.turn_rate.abs() * dt / 2.0).sin().abs()
            };
            prop_assert!((chord - expected).abs() <= 1e-9 * (1.0 + arc), "chord {chord} vs {expected}");
        }
    }
}

#[test]
fn a_full_circle_at_the_tightest_turn_returns_home_with_the_minimum_radius() {
    let params = VehicleParams::new(0.25, 0.5).unwrap();
    let mut vehicle = Vehicle::new(params, Pose::new(0.0, 0.0, 0.0));
    let period = std::f64::consts::TAU * 0.5 / 0.25;
    let mut farthest: f64 = 0.0;
    for _ in 0..1000 {
        vehicle.step(
            DriveCommand {
                speed: 1.0,
                turn_rate: 100.0,
            },
            period / 1000.0,
        );
        farthest = farthest.max(vehicle.pose().position.coords.norm());
    }
    assert!(vehicle.pose().position.coords.norm() < 1e-9);
    assert!((farthest - 1.0).abs() < 1e-4, "diameter {farthest}");
}

#[test]
fn bad_limits_name_the_parameter() {
    assert_eq!(
        VehicleParams::new(0.25, -1.0).unwrap_err().to_string(),
        "min_turn_radius must be positive and finite, got -1"
    );
}

#[test]
fn non_finite_commands_stop_the_vehicle() {
    let params = VehicleParams::new(0.25, 0.5).unwrap();
    assert_eq!(
        params.limit(DriveCommand {
            speed: f64::NAN,
            turn_rate: 0.0
        }),
        DriveCommand::STOP
    );
}
