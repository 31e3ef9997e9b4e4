//! The Kalman filter that estimates a rover's position and velocity from positioning fixes
//! (thesis sec. 5.1.1): a constant-velocity model driven by white-noise acceleration.

use crate::error::{FilterInputError, ParameterError, finite_point, positive};
use nalgebra::{Matrix2, Matrix2x4, Matrix4, Vector2, Vector4};
use uavplan_geom::{Point, Vector};

/// The filter's noise model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KalmanParams {
    /// Power spectral density of the white-noise acceleration on each axis, m^2/s^3.
    pub acceleration_psd: f64,
    /// Standard deviation of each fix coordinate, metres.
    pub measurement_sigma: f64,
    /// Standard deviation of the initial velocity guess (zero), m/s.
    pub initial_velocity_sigma: f64,
}

impl KalmanParams {
    /// Our rover tuning. A rover at 0.25 m/s on a 0.5 m radius turns with a lateral
    /// acceleration of v^2/R = 0.125 m/s^2; a psd of 0.01 m^2/s^3 lets the velocity wander by
    /// about that over a second, so turns do not bias the estimate. The measurement sigma
    /// is the IPS's ([`crate::IPS_SIGMA`]); the initial velocity sigma covers the cruise speed.
    pub fn rover() -> Self {
        Self {
            acceleration_psd: 0.01,
            measurement_sigma: crate::IPS_SIGMA,
            initial_velocity_sigma: 0.5,
        }
    }

    fn validate(&self) -> Result<(), ParameterError> {
        positive("acceleration_psd", self.acceleration_psd)?;
        positive("measurement_sigma", self.measurement_sigma)?;
        positive("initial_velocity_sigma", self.initial_velocity_sigma)?;
        Ok(())
    }
}

/// State `[x, y, vx, vy]` and its covariance.
#[derive(Clone, Debug, PartialEq)]
pub struct KalmanFilter {
    params: KalmanParams,
    state: Vector4<f64>,
    covariance: Matrix4<f64>,
}

/// The measurement matrix: a fix sees position only.
fn observation() -> Matrix2x4<f64> {
    Matrix2x4::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0)
}

impl KalmanFilter {
    /// A filter started at `first_fix` with zero velocity. A non-finite `first_fix` is a
    /// [`ParameterError::NotFinite`] naming `first_fix.x` or `first_fix.y`.
    pub fn new(params: KalmanParams, first_fix: Point) -> Result<Self, ParameterError> {
        params.validate()?;
        finite_point(["first_fix.x", "first_fix.y"], first_fix)?;
        let position_variance = params.measurement_sigma.powi(2);
        let velocity_variance = params.initial_velocity_sigma.powi(2);
        Ok(Self {
            params,
            state: Vector4::new(first_fix.x, first_fix.y, 0.0, 0.0),
            covariance: Matrix4::from_diagonal(&Vector4::new(
                position_variance,
                position_variance,
                velocity_variance,
                velocity_variance,
            )),
        })
    }

    /// The estimated position.
    pub fn position(&self) -> Point {
        Point::new(self.state[0], self.state[1])
    }

    /// The estimated velocity.
    pub fn velocity(&self) -> Vector {
        Vector::new(self.state[2], self.state[3])
    }

    /// The state `[x, y, vx, vy]`.
    pub fn state(&self) -> Vector4<f64> {
        self.state
    }

    /// The state covariance.
    pub fn covariance(&self) -> Matrix4<f64> {
        self.covariance
    }

    /// Propagates the estimate `dt` seconds: `x <- F x`, `P <- F P F^T + Q`, with
    /// `F = [[I, dt I], [0, I]]` and the discretised white-noise-acceleration
    /// `Q = q [[dt^3/3 I, dt^2/2 I], [dt^2/2 I, dt I]]`. A zero `dt` does nothing.
    ///
    /// A negative or non-finite `dt` is refused ([`FilterInputError::InvalidTimeStep`]), and
    /// so is one so long that the covariance would overflow
    /// ([`FilterInputError::Overflow`]); either way the filter is left as it was.
    pub fn predict(&mut self, dt: f64) -> Result<(), FilterInputError> {
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(FilterInputError::InvalidTimeStep { dt });
        }
        if dt == 0.0 {
            return Ok(());
        }
        let mut transition = Matrix4::identity();
        transition[(0, 2)] = dt;
        transition[(1, 3)] = dt;
        let q = self.params.acceleration_psd;
        let (q11, q12, q22) = (q * dt.powi(3) / 3.0, q * dt.powi(2) / 2.0, q * dt);
        #[rustfmt::skip]
        let process = Matrix4::new(
            q11, 0.0, q12, 0.0,
            0.0, q11, 0.0, q12,
            q12, 0.0, q22, 0.0,
            0.0, q12, 0.0, q22,
        );
        let state = transition * self.state;
        let covariance = transition * self.covariance * transition.transpose() + process;
        self.commit("prediction", state, covariance)
    }

    /// Folds in one fix and returns its normalised innovation squared (NIS; chi-square with
    /// 2 degrees of freedom when the filter is consistent). Uses the Joseph form, which
    /// keeps the covariance symmetric and positive with millimetre-scale variances.
    ///
    /// A fix with a non-finite coordinate is refused ([`FilterInputError::NonFiniteFix`]),
    /// and so is one whose update would overflow ([`FilterInputError::Overflow`]); either
    /// way the filter is left as it was, so one bad fix cannot poison it.
    pub fn update(&mut self, fix: Point) -> Result<f64, FilterInputError> {
        if !(fix.x.is_finite() && fix.y.is_finite()) {
            return Err(FilterInputError::NonFiniteFix { x: fix.x, y: fix.y });
        }
        let h = observation();
        let r = Matrix2::identity() * self.params.measurement_sigma.powi(2);
        let innovation = Vector2::new(fix.x, fix.y) - h * self.state;
        let s = h * self.covariance * h.transpose() + r;
        // S = H P H^T + R with R positive definite is invertible while P is finite.
        let Some(s_inv) = s.try_inverse() else {
            return Err(FilterInputError::Overflow { step: "update" });
        };
        let gain = self.covariance * h.transpose() * s_inv;
        let state = self.state + gain * innovation;
        let i_kh = Matrix4::identity() - gain * h;
        let covariance = i_kh * self.covariance * i_kh.transpose() + gain * r * gain.transpose();
        let nis = (innovation.transpose() * s_inv * innovation)[(0, 0)];
        if !nis.is_finite() {
            return Err(FilterInputError::Overflow { step: "update" });
        }
        self.commit("update", state, (covariance + covariance.transpose()) * 0.5)?;
        Ok(nis)
    }

    /// Takes `state` and `covariance` if every entry is finite; otherwise keeps the old ones.
    fn commit(
        &mut self,
        step: &'static str,
        state: Vector4<f64>,
        covariance: Matrix4<f64>,
    ) -> Result<(), FilterInputError> {
        if state.iter().chain(covariance.iter()).all(|v| v.is_finite()) {
            self.state = state;
            self.covariance = covariance;
            Ok(())
        } else {
            Err(FilterInputError::Overflow { step })
        }
    }

    /// The normalised estimation error squared against the truth,
    /// `e^T P^-1 e` with `e = truth - estimate`: chi-square with 4 degrees of freedom when
    /// the filter is consistent.
    pub fn nees(&self, true_position: Point, true_velocity: Vector) -> f64 {
        let truth = Vector4::new(
            true_position.x,
            true_position.y,
            true_velocity.x,
            true_velocity.y,
        );
        let error = truth - self.state;
        match self.covariance.try_inverse() {
            Some(inverse) => (error.transpose() * inverse * error)[(0, 0)],
            None => f64::INFINITY,
        }
    }
}
