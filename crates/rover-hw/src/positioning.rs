//! The Indoor Positioning System as a sensor model: noisy position fixes at a fixed rate, and
//! dropouts where a receiver is too close to the transmitters to see them (thesis sec. 5.1.2).

use crate::error::{ParameterError, finite, positive};
use crate::gaussian::standard_normal;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use uavplan_geom::Point;

/// The thesis's accuracy: 0.4 mm at 3 sigma (sec. 5.1.2), so sigma = 0.4 mm / 3 per axis.
pub const IPS_SIGMA: f64 = 0.4e-3 / 3.0;

/// The half-angle of the transmitters' vertically fanned laser beams: +-30 degrees
/// (sec. 5.1.2).
pub const IPS_FAN_HALF_ANGLE: f64 = std::f64::consts::PI / 6.0;

/// Our fix rate, 20 Hz. The thesis gives none; 20 Hz is twice the Pioneer's 10 Hz server
/// information packets, so the filter always has a fresher fix than the odometry.
pub const IPS_PERIOD: f64 = 0.05;

/// One IPS transmitter: where it stands on the floor plan and how high its beams leave it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transmitter {
    /// Floor position in metres.
    pub position: Point,
    /// Height of the beam origin in metres.
    pub height: f64,
}

/// The sensor's parameters. Every field is a choice the thesis leaves open except `sigma`
/// and `fan_half_angle`.
#[derive(Clone, Debug, PartialEq)]
pub struct PositioningParams {
    /// Standard deviation of each coordinate's error, metres ([`IPS_SIGMA`]).
    pub sigma: f64,
    /// Seconds between fixes ([`IPS_PERIOD`]); the sensor itself does not keep time, the
    /// caller samples it at this period.
    pub period: f64,
    /// The transmitters.
    pub transmitters: Vec<Transmitter>,
    /// Height of the receiver on the rover, metres.
    pub receiver_height: f64,
    /// Beam half-angle in elevation ([`IPS_FAN_HALF_ANGLE`]).
    pub fan_half_angle: f64,
    /// How many transmitters a receiver must see for a fix: 2 (sec. 5.1.2).
    pub min_transmitters: usize,
    /// Probability that a fix is lost for any other reason (occlusion, a missed strobe).
    pub random_dropout: f64,
}

impl PositioningParams {
    /// The thesis's sensor with `transmitters`: [`IPS_SIGMA`], [`IPS_PERIOD`],
    /// [`IPS_FAN_HALF_ANGLE`], two transmitters needed, a receiver 0.3 m up, no random
    /// dropouts.
    pub fn thesis(transmitters: Vec<Transmitter>) -> Self {
        Self {
            sigma: IPS_SIGMA,
            period: IPS_PERIOD,
            transmitters,
            receiver_height: 0.3,
            fan_half_angle: IPS_FAN_HALF_ANGLE,
            min_transmitters: 2,
            random_dropout: 0.0,
        }
    }

    /// The same sensor with no dropouts at all: no transmitters needed, no random losses.
    pub fn without_dropouts(mut self) -> Self {
        self.min_transmitters = 0;
        self.random_dropout = 0.0;
        self
    }

    fn validate(&self) -> Result<(), ParameterError> {
        positive("sigma", self.sigma)?;
        positive("period", self.period)?;
        finite("receiver_height", self.receiver_height)?;
        positive("fan_half_angle", self.fan_half_angle)?;
        for transmitter in &self.transmitters {
            finite("transmitter.position.x", transmitter.position.x)?;
            finite("transmitter.position.y", transmitter.position.y)?;
            finite("transmitter.height", transmitter.height)?;
        }
        // Fewer transmitters than a fix needs would drop every fix: the filter would run on
        // its first fix for ever.
        if self.transmitters.len() < self.min_transmitters {
            return Err(ParameterError::TooFewTransmitters {
                needed: self.min_transmitters,
                given: self.transmitters.len(),
            });
        }
        if !(0.0..=1.0).contains(&self.random_dropout) {
            return Err(ParameterError::NotAProbability {
                name: "random_dropout",
                value: self.random_dropout,
            });
        }
        Ok(())
    }
}

/// Why the sensor gave no fix.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dropout {
    /// Fewer transmitters in view than a fix needs (the receiver is too close to the others).
    TooFewTransmitters {
        /// How many the receiver sees.
        visible: usize,
    },
    /// A random loss ([`PositioningParams::random_dropout`]).
    Random,
}

/// The seeded positioning sensor.
#[derive(Clone, Debug)]
pub struct PositioningSensor {
    params: PositioningParams,
    rng: ChaCha8Rng,
}

impl PositioningSensor {
    /// A sensor with `params`, its noise drawn from a ChaCha8 stream seeded with `seed`.
    /// Refused with the field at fault: a `sigma`, `period` or `fan_half_angle` that is not
    /// positive and finite, a non-finite height or transmitter position, a `random_dropout`
    /// outside `[0, 1]`, and fewer `transmitters` than `min_transmitters`
    /// ([`ParameterError::TooFewTransmitters`]; [`PositioningParams::without_dropouts`]
    /// needs none).
    pub fn new(params: PositioningParams, seed: u64) -> Result<Self, ParameterError> {
        params.validate()?;
        Ok(Self {
            params,
            rng: ChaCha8Rng::seed_from_u64(seed),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &PositioningParams {
        &self.params
    }

    /// Whether a receiver at `position` sees `transmitter`: its elevation from the
    /// transmitter, `atan(|dh| / distance)`, is within the beam's half-angle.
    pub fn sees(&self, position: Point, transmitter: &Transmitter) -> bool {
        let distance = (position - transmitter.position).norm();
        let rise = (self.params.receiver_height - transmitter.height).abs();
        rise.atan2(distance) <= self.params.fan_half_angle
    }

    /// How many transmitters a receiver at `position` sees.
    pub fn visible_transmitters(&self, position: Point) -> usize {
        self.params
            .transmitters
            .iter()
            .filter(|t| self.sees(position, t))
            .count()
    }

    /// One fix of the receiver at `true_position`: the position plus independent
    /// N(0, sigma^2) noise on each axis, or why there is none.
    pub fn measure(&mut self, true_position: Point) -> Result<Point, Dropout> {
        let visible = self.visible_transmitters(true_position);
        if visible < self.params.min_transmitters {
            return Err(Dropout::TooFewTransmitters { visible });
        }
        if self.params.random_dropout > 0.0 && self.rng.random::<f64>() < self.params.random_dropout
        {
            return Err(Dropout::Random);
        }
        let sigma = self.params.sigma;
        Ok(Point::new(
            true_position.x + sigma * standard_normal(&mut self.rng),
            true_position.y + sigma * standard_normal(&mut self.rng),
        ))
    }
}
