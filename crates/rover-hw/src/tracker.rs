//! A rover's position estimate from the IPS and the Kalman filter (thesis sec. 5.1.1): once
//! per sensor period the sensor measures the true position (or drops out), and the filter
//! turns the fixes into the position the controller sees.

use crate::error::{ParameterError, finite_point};
use crate::kalman::{KalmanFilter, KalmanParams};
use crate::positioning::PositioningSensor;
use uavplan_geom::Point;

/// The positioning sensor and the filter behind it, with the count of fixes received and
/// lost. Used by the simulated rover and by a robot link whose odometry is measured by the
/// IPS model.
///
/// ```
/// use uavplan_rover_hw::{
///     KalmanParams, Point, PositionTracker, PositioningParams, PositioningSensor,
/// };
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
    /// start where the sensor drops out still starts exactly. A non-finite `start` is a
    /// [`ParameterError::NotFinite`] naming `start.x` or `start.y`.
    pub fn new(
        sensor: PositioningSensor,
        filter: KalmanParams,
        start: Point,
    ) -> Result<Self, ParameterError> {
        finite_point(["start.x", "start.y"], start)?;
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
    ///
    /// Nothing non-finite reaches the filter: a `period` that is negative or not finite
    /// counts as no time at all, and a fix the filter refuses (a non-finite `truth` gives a
    /// non-finite fix) counts as lost, among the dropouts of [`Self::fix_counts`].
    pub fn observe(&mut self, truth: Point, period: f64) -> Point {
        if period.is_finite() && period > 0.0 {
            self.since_fix += period;
        }
        let fix = self.sensor.measure(truth).ok().and_then(|fix| {
            // Predict over the whole gap since the last fix: one prediction per fix keeps
            // the filter's time step equal to the one its process noise was sized for. A
            // copy takes both steps, so a refused fix leaves the filter as it was.
            let mut updated = self.filter.clone();
            updated.predict(self.since_fix).ok()?;
            updated.update(fix).ok()?;
            Some(updated)
        });
        match fix {
            Some(updated) => {
                self.filter = updated;
                self.since_fix = 0.0;
                self.fixes += 1;
            }
            None => self.dropouts += 1,
        }
        // Between fixes the position is the filter's prediction from its last update (or
        // the last estimate, should even that overflow).
        let mut predicted = self.filter.clone();
        match predicted.predict(self.since_fix) {
            Ok(()) => predicted.position(),
            Err(_) => self.filter.position(),
        }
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
