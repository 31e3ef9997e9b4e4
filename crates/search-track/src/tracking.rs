//! What the team knows of a found target (sec. 4.4.1): its last measured position, a
//! straight-line fit of velocity and heading, and their errors, which shrink while the target
//! is tracked (eq. 4.12) and grow exponentially while it is not (eq. 4.13); the predicted fan
//! of Fig. 4-9; and the classification as static or moving.

use crate::config::{SpreadingParameters, TrackingParameters};
use crate::grid::{Position, wrap_angle};
use crate::regions::Fan;
use serde::Serialize;
use std::collections::VecDeque;
use std::f64::consts::PI;

/// The longest gap, in steps, between two measurements of one stretch of track.
const MAX_TRACK_GAP: u64 = 2;

/// What a target was classified as after enough tracking steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum TargetClass {
    /// Its fitted speed is below the static threshold.
    Static,
    /// It moves.
    Moving,
}

/// The team's estimate of one found target.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrackEstimate {
    /// The last measured position (x0, y0).
    pub last_position: Position,
    /// The step of that measurement.
    pub last_step: u64,
    /// Nominal speed v-bar, cells per step.
    pub speed: f64,
    /// Nominal heading theta-bar, radians.
    pub heading: f64,
    /// epsilon_v.
    pub speed_error: f64,
    /// epsilon_theta, at most pi.
    pub heading_error: f64,
    /// Steps in which it was tracked.
    pub tracked_steps: u32,
    /// Set once `tracked_steps` reaches the classification count.
    pub class: Option<TargetClass>,
    #[serde(skip)]
    samples: VecDeque<(u64, Position)>,
}

impl TrackEstimate {
    /// The estimate when the target is found at `position` in step `step`: the prior speed
    /// and errors, no heading.
    pub fn new(step: u64, position: Position, parameters: &TrackingParameters) -> TrackEstimate {
        TrackEstimate {
            last_position: position,
            last_step: step,
            speed: parameters.prior_speed,
            heading: 0.0,
            speed_error: parameters.initial_speed_error,
            heading_error: parameters.initial_heading_error.min(PI),
            tracked_steps: 0,
            class: None,
            samples: VecDeque::from([(step, position)]),
        }
    }

    /// Eq. 4.12: a tracking measurement of the position in step `step`. The velocity and
    /// heading are refitted (least squares over the last measurements), the errors shrink,
    /// and after `classify_after` tracked steps the target is classified.
    pub fn measure(&mut self, step: u64, position: Position, parameters: &TrackingParameters) {
        match self.samples.back() {
            Some(&(last, _)) if last == step => return,
            // A gap breaks the track: a fit across it would mix two stretches of road.
            Some(&(last, _)) if step > last + MAX_TRACK_GAP => self.samples.clear(),
            _ => {}
        }
        self.samples.push_back((step, position));
        while self.samples.len() > parameters.fit_window {
            self.samples.pop_front();
        }
        self.last_position = position;
        self.last_step = step;
        self.tracked_steps += 1;
        if let Some((vx, vy)) = fit_velocity(&self.samples) {
            self.speed = vx.hypot(vy);
            if self.speed > 0.0 {
                self.heading = vy.atan2(vx);
            }
            self.heading_error = (self.heading_error * parameters.shrink)
                .max(parameters.min_heading_error)
                .min(PI);
        }
        self.speed_error = (self.speed_error * parameters.shrink).max(parameters.min_speed_error);
        if self.class.is_none()
            && self.tracked_steps >= parameters.classify_after
            && self.samples.len() >= 2
        {
            self.class = Some(if self.speed < parameters.static_speed {
                TargetClass::Static
            } else {
                TargetClass::Moving
            });
        }
    }

    /// Eq. 4.13: one step without a measurement; both errors grow by the growth fraction,
    /// the heading error to at most pi.
    pub fn coast(&mut self, parameters: &TrackingParameters) {
        let factor = 1.0 + parameters.growth;
        self.speed_error = (self.speed_error * factor).min(parameters.prior_speed * 4.0 + 1.0);
        self.heading_error = (self.heading_error * factor).min(PI);
    }

    /// Whether the team must keep watching it: not (yet) known to be static.
    pub fn may_move(&self) -> bool {
        self.class != Some(TargetClass::Static)
    }

    /// The nominal predicted position in step `step` (eq. 4.13's f(x0, y0, v, theta)). With
    /// no heading known (a heading error of pi: a target found but not yet measured, or one
    /// that has coasted long), the target may have gone any way, and the prediction is the
    /// centre of the fan's ring, its last position: not a drift along a heading of 0.
    pub fn predicted_position(&self, step: u64, spreading: &SpreadingParameters) -> Position {
        if self.heading_error >= PI {
            return self.last_position;
        }
        let t = self.effective_time(step, spreading);
        self.last_position.advanced(self.heading, self.speed * t)
    }

    /// Steps since the last measurement, frozen once the fan reaches its largest range.
    fn effective_time(&self, step: u64, spreading: &SpreadingParameters) -> f64 {
        let t = step.saturating_sub(self.last_step) as f64;
        let reach = self.speed + self.speed_error;
        if reach > 0.0 {
            t.min(((spreading.max_range - spreading.margin) / reach).max(0.0))
        } else {
            t
        }
    }

    /// Fig. 4-9: where the target may be in step `step` if it is left untracked until then.
    pub fn fan(&self, step: u64, spreading: &SpreadingParameters) -> Fan {
        let t = self.effective_time(step, spreading);
        let max_range = ((self.speed + self.speed_error) * t + spreading.margin)
            .min(spreading.max_range)
            .max(spreading.margin);
        let min_range = ((self.speed - self.speed_error) * t - spreading.margin)
            .max(0.0)
            .min(max_range);
        Fan {
            origin: self.last_position,
            heading: wrap_angle(self.heading),
            half_angle: self.heading_error,
            min_range,
            max_range,
        }
    }
}

/// Least-squares velocity (dx/dk, dy/dk) of the samples, or `None` with fewer than two
/// distinct steps.
fn fit_velocity(samples: &VecDeque<(u64, Position)>) -> Option<(f64, f64)> {
    let n = samples.len() as f64;
    if samples.len() < 2 {
        return None;
    }
    let mean_k = samples.iter().map(|s| s.0 as f64).sum::<f64>() / n;
    let mean_x = samples.iter().map(|s| s.1.0).sum::<f64>() / n;
    let mean_y = samples.iter().map(|s| s.1.1).sum::<f64>() / n;
    let mut skk = 0.0;
    let (mut skx, mut sky) = (0.0, 0.0);
    for &(k, p) in samples {
        let dk = k as f64 - mean_k;
        skk += dk * dk;
        skx += dk * (p.0 - mean_x);
        sky += dk * (p.1 - mean_y);
    }
    (skk > 0.0).then(|| (skx / skk, sky / skk))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracking_shrinks_the_errors_and_coasting_grows_them() {
        let parameters = TrackingParameters::default();
        let mut estimate = TrackEstimate::new(0, Position(10.0, 10.0), &parameters);
        for k in 1..=4 {
            estimate.measure(k, Position(10.0 + 2.0 * k as f64, 10.0), &parameters);
        }
        assert!((estimate.speed - 2.0).abs() < 1e-9);
        assert!(estimate.heading.abs() < 1e-9);
        assert_eq!(estimate.class, Some(TargetClass::Moving));
        let (v, theta) = (estimate.speed_error, estimate.heading_error);
        assert!(v < parameters.initial_speed_error && theta < PI);
        estimate.coast(&parameters);
        assert!(estimate.speed_error > v && estimate.heading_error > theta);
        let spreading = SpreadingParameters::default();
        let fan = estimate.fan(7, &spreading);
        let predicted = estimate.predicted_position(7, &spreading);
        assert!((predicted.0 - 24.0).abs() < 1e-9);
        assert_eq!(fan.density(predicted), 1.0);
    }

    /// A target found but not yet measured was predicted to drive east (heading 0) at the
    /// prior speed, and J6 drew the UAVs there.
    #[test]
    fn a_target_of_unknown_heading_is_predicted_where_it_was_seen() {
        let parameters = TrackingParameters::default();
        let spreading = SpreadingParameters::default();
        let estimate = TrackEstimate::new(10, Position(50.0, 50.0), &parameters);
        assert_eq!(estimate.heading_error, PI);
        for step in [10, 11, 13, 40] {
            assert_eq!(
                estimate.predicted_position(step, &spreading),
                Position(50.0, 50.0)
            );
        }
    }

    #[test]
    fn a_target_that_stays_put_is_static() {
        let parameters = TrackingParameters::default();
        let mut estimate = TrackEstimate::new(3, Position(1.0, 1.0), &parameters);
        for k in [5, 6, 12, 13, 20] {
            estimate.measure(k, Position(1.0, 1.0), &parameters);
        }
        assert_eq!(estimate.class, Some(TargetClass::Static));
        assert!(!estimate.may_move());
    }
}
