//! Consistency of the Kalman filter: NEES within chi-square bounds over many seeded runs,
//! and the positioning sensor's dropouts.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use uavplan_geom::{Point, Vector};
use uavplan_rover_hw::{
    DriveCommand, Dropout, IPS_SIGMA, KalmanFilter, KalmanParams, Pose, PositioningParams,
    PositioningSensor, Transmitter, Vehicle, VehicleParams,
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
            filter.predict(dt);
            filter.update(Point::new(
                position.x + IPS_SIGMA * normal(&mut rng),
                position.y + IPS_SIGMA * normal(&mut rng),
            ));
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
            filter.predict(period);
            filter.update(sensor.measure(vehicle.pose().position).unwrap());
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
