//! A rover's position estimate from the IPS and the Kalman filter (thesis sec. 5.1.1): once
//! per sensor period the sensor measures the true position (or drops out), and the filter
//! turns the fixes into the position the controller sees.

use crate::error::ParameterError;
use crate::kalman::{KalmanFilter, KalmanParams};
use crate::positioning::PositioningSensor;
use uavplan_geom::Point;

/// The positioning sensor and the filter behind it, with the count of fixes received and
/// lost. Used by the simulated rover and by a robot link whose odometry is measured by the
/// IPS model.
///
/// ```
/// use uavplan_geom::Point;
/// use uavplan_rover_hw::{KalmanParams, PositionTracker, PositioningParams, PositioningSensor};
///
/// let sensor = PositioningSensor::new(PositioningParams::thesis(vec![]).without_dropouts(), 7)?;
/// let start = Point::new(1.0, 2.0);
/// let mut tracker = PositionTracker::new(sensor, KalmanParams::rover(), start)?;
/// let estimate = tracker.observe(start, 0.25);
/// assert!((estimate - start).norm() < 0.1);
/// assert_eq!(tracker.fix_counts(), (1, 0));
/// # Ok::<(), uavplan_rover_hw::ParameterError>(())
/// ```
#[derive(Clone, Debug)]
pub struct PositionTracker {
    sensor: PositioningSensor,
    filter: KalmanFilter,
    since_fix: f64,
    fixes: u64,
    dropouts: u64,
}

impl PositionTracker {
    /// A tracker whose filter starts at `start` (the true position) with zero velocity, so a
    /// start where the sensor drops out still starts exactly.
    pub fn new(
        sensor: PositioningSensor,
        filter: KalmanParams,
        start: Point,
    ) -> Result<Self, ParameterError> {
        Ok(Self {
            sensor,
            filter: KalmanFilter::new(filter, start)?,
            since_fix: 0.0,
            fixes: 0,
            dropouts: 0,
        })
    }

    /// One sensor cycle, `period` seconds after the last: measures `truth` and returns the
    /// position estimate.
    pub fn observe(&mut self, truth: Point, period: f64) -> Point {
        self.since_fix += period;
        match self.sensor.measure(truth) {
            Ok(fix) => {
                // Predict over the whole gap since the last fix: one prediction per fix keeps
                // the filter's time step equal to the one its process noise was sized for.
                self.filter.predict(self.since_fix);
                self.filter.update(fix);
                self.since_fix = 0.0;
                self.fixes += 1;
            }
            Err(_) => self.dropouts += 1,
        }
        // Between fixes the position is the filter's prediction from its last update.
        let mut predicted = self.filter.clone();
        predicted.predict(self.since_fix);
        predicted.position()
    }

    /// The sensor.
    pub fn sensor(&self) -> &PositioningSensor {
        &self.sensor
    }

    /// The filter, as of the last fix.
    pub fn filter(&self) -> &KalmanFilter {
        &self.filter
    }

    /// Fixes received and lost so far.
    pub fn fix_counts(&self) -> (u64, u64) {
        (self.fixes, self.dropouts)
    }
}
