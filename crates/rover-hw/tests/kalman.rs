//! Consistency of the Kalman filter: NEES within chi-square bounds over many seeded runs,
//! and the positioning sensor's dropouts.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use uavplan_rover_hw::{
    DriveCommand, Dropout, FilterInputError, IPS_SIGMA, KalmanFilter, KalmanParams, ParameterError,
    Point, Pose, PositionTracker, PositioningParams, PositioningSensor, SimulatedRover,
    Transmitter, Vector, Vehicle, VehicleParams,
};

/// A standard normal sample (Box-Muller), for the test's own truth model.
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The chi-square quantile with `dof` degrees of freedom at standard normal quantile `z`
/// (Wilson-Hilferty; accurate to well under 1% for hundreds of degrees of freedom).
fn chi_square_quantile(dof: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * dof);
    dof * (1.0 - a + z * a.sqrt()).powi(3)
}

/// The two-sided 99.9% bounds on the mean NEES of `runs` runs of a `dim`-state filter. Each
/// checkpoint is its own test, so the bound is wide enough that five of them pass together
/// for a consistent filter, and narrow enough (about 12% of the mean for 400 runs) that
/// a filter whose noise is off by a factor of 1.5 fails (checked below).
fn mean_nees_bounds(runs: usize, dim: usize) -> (f64, f64) {
    let dof = (runs * dim) as f64;
    const Z_9995: f64 = 3.290_527;
    (
        chi_square_quantile(dof, -Z_9995) / runs as f64,
        chi_square_quantile(dof, Z_9995) / runs as f64,
    )
}

const CHECKPOINTS: [usize; 5] = [1, 5, 20, 50, 100];

/// The mean NEES over 400 seeded runs at each of [`CHECKPOINTS`], of a filter tuned with
/// `params` on truth drawn from the filter model with the rover's noise, and the bounds.
fn mean_nees(params: KalmanParams) -> (Vec<f64>, (f64, f64)) {
    let truth = KalmanParams::rover();
    let (runs, steps, dt) = (400, 100, 0.05_f64);
    let checkpoints = CHECKPOINTS;
    let mut sums = vec![0.0; checkpoints.len()];
    let q = truth.acceleration_psd;
    for run in 0..runs {
        let mut rng = ChaCha8Rng::seed_from_u64(1000 + run as u64);
        // Truth from the filter's own model: per axis [p, v] driven by the discretised
        // white-noise acceleration, Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]] (Cholesky below).
        let l11 = (q * dt.powi(3) / 3.0).sqrt();
        let l21 = q * dt.powi(2) / 2.0 / l11;
        let l22 = (q * dt - l21 * l21).sqrt();
        let mut position = Point::new(0.0, 0.0);
        let v0 = truth.initial_velocity_sigma;
        let mut velocity = Vector::new(v0 * normal(&mut rng), v0 * normal(&mut rng));
        let first_fix = Point::new(IPS_SIGMA * normal(&mut rng), IPS_SIGMA * normal(&mut rng));
        let mut filter = KalmanFilter::new(params, first_fix).unwrap();
        for step in 1..=steps {
            for axis in 0..2 {
                let (w1, w2) = (normal(&mut rng), normal(&mut rng));
                position[axis] += velocity[axis] * dt + l11 * w1;
                velocity[axis] += l21 * w1 + l22 * w2;
            }
            filter.predict(dt).unwrap();
            filter
                .update(Point::new(
                    position.x + IPS_SIGMA * normal(&mut rng),
                    position.y + IPS_SIGMA * normal(&mut rng),
                ))
                .unwrap();
            if let Some(i) = checkpoints.iter().position(|&c| c == step) {
                sums[i] += filter.nees(position, velocity);
            }
        }
    }
    (
        sums.iter().map(|s| s / runs as f64).collect(),
        mean_nees_bounds(runs, 4),
    )
}

#[test]
fn nees_is_chi_square_over_many_seeded_runs_of_the_filter_model() {
    let (means, (low, high)) = mean_nees(KalmanParams::rover());
    for (checkpoint, mean) in CHECKPOINTS.iter().zip(means) {
        assert!(
            (low..=high).contains(&mean),
            "step {checkpoint}: mean NEES {mean} outside [{low}, {high}]"
        );
    }
}

#[test]
fn the_nees_check_catches_a_filter_that_trusts_its_fixes_too_much() {
    let overconfident = KalmanParams {
        measurement_sigma: IPS_SIGMA / 1.5,
        ..KalmanParams::rover()
    };
    let (means, (_, high)) = mean_nees(overconfident);
    assert!(
        means.iter().any(|&mean| mean > high),
        "means {means:?} all within {high}"
    );
}

/// On the real vehicle (constant speed, turning at the tightest radius half the time), the
/// filter's velocity is accurate and its NEES stays under the upper bound: the process noise
/// covers the turns.
#[test]
fn on_the_turning_vehicle_the_filter_is_not_overconfident() {
    let vehicle_params = VehicleParams::new(0.25, 0.5).unwrap();
    let params = KalmanParams::rover();
    let (runs, steps) = (40, 200);
    let mut nees_sum = 0.0;
    let mut worst_velocity_error: f64 = 0.0;
    for run in 0..runs {
        let mut vehicle = Vehicle::new(vehicle_params, Pose::new(0.0, 0.0, 0.3));
        let mut sensor =
            PositioningSensor::new(PositioningParams::thesis(vec![]).without_dropouts(), run)
                .unwrap();
        let mut filter = KalmanFilter::new(params, vehicle.pose().position).unwrap();
        let period = sensor.params().period;
        let mut command = DriveCommand {
            speed: 0.25,
            turn_rate: 0.0,
        };
        for step in 0..steps {
            // Alternate 2 s straight and 2 s at the tightest left turn.
            command.turn_rate = if (step / 40) % 2 == 1 { 0.5 } else { 0.0 };
            vehicle.step(command, period);
            filter.predict(period).unwrap();
            filter
                .update(sensor.measure(vehicle.pose().position).unwrap())
                .unwrap();
            if step >= 100 {
                let velocity = vehicle.velocity(command);
                worst_velocity_error =
                    worst_velocity_error.max((filter.velocity() - velocity).norm());
                if step == steps - 1 {
                    nees_sum += filter.nees(vehicle.pose().position, velocity);
                }
            }
        }
    }
    let (_, high) = mean_nees_bounds(runs as usize, 4);
    let mean = nees_sum / runs as f64;
    assert!(mean <= high, "mean NEES {mean} above {high}");
    assert!(
        worst_velocity_error < 0.03,
        "velocity error {worst_velocity_error} m/s"
    );
}

#[test]
fn a_receiver_close_under_a_transmitter_drops_out() {
    let transmitters = vec![
        Transmitter {
            position: Point::new(0.0, 0.0),
            height: 2.0,
        },
        Transmitter {
            position: Point::new(10.0, 0.0),
            height: 2.0,
        },
    ];
    let mut sensor = PositioningSensor::new(PositioningParams::thesis(transmitters), 3).unwrap();
    // 1.7 m below a beam that fans +-30 degrees: blind within 1.7 / tan(30) = 2.94 m.
    assert_eq!(
        sensor.measure(Point::new(1.0, 0.0)),
        Err(Dropout::TooFewTransmitters { visible: 1 })
    );
    let fix = sensor.measure(Point::new(5.0, 0.0)).unwrap();
    assert!((fix - Point::new(5.0, 0.0)).norm() < 5.0 * IPS_SIGMA);
}

#[test]
fn fixes_have_the_thesis_accuracy_and_are_deterministic_for_a_seed() {
    let params = PositioningParams::thesis(vec![]).without_dropouts();
    let mut a = PositioningSensor::new(params.clone(), 9).unwrap();
    let mut b = PositioningSensor::new(params, 9).unwrap();
    let truth = Point::new(1.0, 2.0);
    let n = 20_000;
    let mut square_sum = 0.0;
    for _ in 0..n {
        let fix = a.measure(truth).unwrap();
        assert_eq!(Ok(fix), b.measure(truth));
        square_sum += (fix - truth).norm_squared();
    }
    let sigma = (square_sum / (2.0 * n as f64)).sqrt();
    // 0.4 mm at 3 sigma.
    assert!(
        (sigma * 3.0 - 0.4e-3).abs() < 0.02 * 0.4e-3,
        "3 sigma = {} m",
        sigma * 3.0
    );
}

#[test]
fn random_dropouts_happen_at_their_rate() {
    let mut params = PositioningParams::thesis(vec![]).without_dropouts();
    params.random_dropout = 0.25;
    let mut sensor = PositioningSensor::new(params, 4).unwrap();
    let lost = (0..10_000)
        .filter(|_| sensor.measure(Point::new(0.0, 0.0)) == Err(Dropout::Random))
        .count();
    assert!((2_300..2_700).contains(&lost), "{lost} of 10000 lost");
}

/// `KalmanFilter::new(.., Point::new(NaN, 0.0))` was Ok, and one NaN fix or time step left
/// the state NaN for good.
#[test]
fn non_finite_inputs_are_refused_and_leave_the_filter_as_it_was() {
    let nan = f64::NAN;
    assert!(matches!(
        KalmanFilter::new(KalmanParams::rover(), Point::new(nan, 0.0)),
        Err(ParameterError::NotFinite {
            name: "first_fix.x",
            ..
        })
    ));
    let error = KalmanFilter::new(KalmanParams::rover(), Point::new(0.0, f64::INFINITY))
        .unwrap_err()
        .to_string();
    assert_eq!(error, "first_fix.y must be finite, got inf");

    let mut filter = KalmanFilter::new(KalmanParams::rover(), Point::new(1.0, 2.0)).unwrap();
    filter.predict(0.05).unwrap();
    filter.update(Point::new(1.0, 2.0)).unwrap();
    let before = filter.clone();
    assert!(matches!(
        filter.update(Point::new(nan, 0.0)),
        Err(FilterInputError::NonFiniteFix { .. })
    ));
    for dt in [nan, f64::INFINITY, -0.1] {
        assert!(matches!(
            filter.predict(dt),
            Err(FilterInputError::InvalidTimeStep { .. })
        ));
    }
    // Finite, but the covariance would overflow.
    assert_eq!(
        filter.predict(1e300),
        Err(FilterInputError::Overflow { step: "prediction" })
    );
    assert_eq!(filter, before);
    filter.predict(0.0).unwrap();
    assert_eq!(filter, before);
    // The filter still works.
    filter.predict(0.05).unwrap();
    let nis = filter.update(Point::new(1.0, 2.0)).unwrap();
    assert!(nis.is_finite() && filter.position().x.is_finite());
}

/// A NaN position handed to the tracker is a lost fix, not a poisoned filter; a NaN start,
/// or a vehicle at a NaN pose, is refused.
#[test]
fn the_tracker_and_the_simulated_rover_refuse_non_finite_positions() {
    let sensor =
        || PositioningSensor::new(PositioningParams::thesis(vec![]).without_dropouts(), 5).unwrap();
    let start = Point::new(1.0, 2.0);
    let mut tracker = PositionTracker::new(sensor(), KalmanParams::rover(), start).unwrap();
    let estimate = tracker.observe(Point::new(f64::NAN, 2.0), 0.05);
    assert!((estimate - start).norm() < 0.01, "{estimate:?}");
    let estimate = tracker.observe(start, f64::NAN);
    assert!((estimate - start).norm() < 0.01, "{estimate:?}");
    assert_eq!(tracker.fix_counts(), (1, 1));
    assert!(tracker.filter().position().x.is_finite());
    assert!(matches!(
        PositionTracker::new(sensor(), KalmanParams::rover(), Point::new(0.0, f64::NAN)),
        Err(ParameterError::NotFinite {
            name: "start.y",
            ..
        })
    ));
    let params = VehicleParams::new(0.25, 0.5).unwrap();
    for (pose, field) in [
        (Pose::new(f64::NAN, 0.0, 0.0), "vehicle.pose.position.x"),
        (
            Pose::new(0.0, f64::INFINITY, 0.0),
            "vehicle.pose.position.y",
        ),
        (Pose::new(0.0, 0.0, f64::NAN), "vehicle.pose.heading"),
    ] {
        let error =
            SimulatedRover::new(Vehicle::new(params, pose), sensor(), KalmanParams::rover())
                .unwrap_err();
        assert!(
            matches!(error, ParameterError::NotFinite { name, .. } if name == field),
            "{error}"
        );
    }
}

/// `PositioningSensor::new(PositioningParams::thesis(vec![]), 1)` was Ok: a sensor that
/// needs two transmitters and has none, which never gives a fix.
#[test]
fn a_sensor_with_fewer_transmitters_than_a_fix_needs_is_refused() {
    let error = PositioningSensor::new(PositioningParams::thesis(vec![]), 1).unwrap_err();
    assert_eq!(
        error,
        ParameterError::TooFewTransmitters {
            needed: 2,
            given: 0
        }
    );
    assert!(
        error
            .to_string()
            .starts_with("min_transmitters is 2 but only 0 transmitters")
    );
    let one = vec![Transmitter {
        position: Point::new(0.0, 0.0),
        height: 2.0,
    }];
    assert!(PositioningSensor::new(PositioningParams::thesis(one.clone()), 1).is_err());
    assert!(PositioningSensor::new(PositioningParams::thesis(one).without_dropouts(), 1).is_ok());
}
