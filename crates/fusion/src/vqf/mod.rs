//! VQF, Laidig and Seel's Versatile Quaternion-based Filter (Information
//! Fusion 91, 2023), 6-axis part: strapdown integration of the gyroscope,
//! an inclination correction from the accelerometer low-passed in an
//! almost-inertial frame (linear accelerations average out there, gravity
//! does not), rest detection, and a Kalman filter for the gyroscope bias
//! during rest and during motion.
//!
//! Written from the paper and the reference implementation's
//! documentation, in its units (rad/s, m/s^2) and with its parameter names,
//! so it can be checked against the reference's outputs: the golden vectors
//! in `tests/golden/` come from PyPI's `vqf` (see `bench/peers/`).
//!
//! Settings ([`VqfParams`]), coefficients ([`VqfCoefficients`]) and state
//! ([`VqfState`]) are apart, as in the reference. The gyroscope step takes
//! its own time step, so gaps and jitter integrate correctly; the filters
//! run at the nominal sampling time.

mod coefficients;
mod lowpass;
mod params;
mod state;

pub use coefficients::VqfCoefficients;
pub use lowpass::{Butterworth, LowPass};
pub use params::VqfParams;
pub use state::VqfState;

use glam::{DMat3, DQuat, DVec3};

const DEG: f64 = core::f64::consts::PI / 180.0;

/// Standard gravity, m/s^2: VQF and its peers take accelerations in m/s^2,
/// the recordings count in g.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

pub(crate) fn square(x: f64) -> f64 {
    x * x
}

/// The estimator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vqf {
    params: VqfParams,
    coefficients: VqfCoefficients,
    state: VqfState,
    /// The inclination correction's time constant now, s (the settings' `tau_acc_s` unless changed).
    tau_acc_s: f64,
}

impl Vqf {
    /// For samples `ts_s` apart.
    pub fn new(params: VqfParams, ts_s: f64) -> Self {
        let coefficients = VqfCoefficients::new(&params, ts_s);
        Self {
            params,
            coefficients,
            state: VqfState::new(coefficients.bias_p0),
            tau_acc_s: params.tau_acc_s,
        }
    }

    /// Changes the inclination correction's time constant from the next
    /// sample on, continuing from the current low-passed value. An
    /// extension of the reference (which fixes it): a caller may trust the
    /// accelerometer more when it knows there is no linear acceleration
    /// (rest) or the strapdown integration has just failed (a saturated
    /// gyroscope). The motion bias estimate keeps the settings' value.
    pub fn set_tau_acc_s(&mut self, tau_s: f64) {
        if tau_s == self.tau_acc_s {
            return;
        }
        self.tau_acc_s = tau_s;
        self.coefficients.acc_lp = Butterworth::new(tau_s, self.coefficients.ts_s);
        let output = self.state.last_acc_lp.to_array();
        self.state.acc_lp.retune(output, &self.coefficients.acc_lp);
    }

    /// Stops (or resumes) the bias estimate during motion from the next
    /// sample on; the estimate at rest goes on. An extension of the
    /// reference: a caller that learns the motion cannot show the bias
    /// along some axis (a turn about the vertical) keeps the motion's
    /// noise out of it.
    pub fn set_motion_bias_est_enabled(&mut self, enabled: bool) {
        self.params.motion_bias_est_enabled = enabled;
    }

    pub fn params(&self) -> &VqfParams {
        &self.params
    }

    pub fn coefficients(&self) -> &VqfCoefficients {
        &self.coefficients
    }

    pub fn state(&self) -> &VqfState {
        &self.state
    }

    /// Restores a saved state.
    pub fn set_state(&mut self, state: VqfState) {
        self.state = state;
    }

    /// One sample at the nominal sampling time: gyroscope rad/s, accelerometer m/s^2.
    pub fn update(&mut self, gyr_rad_s: DVec3, acc_m_s2: DVec3) {
        self.update_gyr(gyr_rad_s, self.coefficients.ts_s);
        self.update_acc(acc_m_s2);
    }

    /// Sensor to 6-axis earth frame (z up, heading arbitrary).
    pub fn quat_6d(&self) -> DQuat {
        self.state.acc_quat * self.state.gyr_quat
    }

    /// Bias estimate, rad/s, and its uncertainty in the worst direction, rad/s.
    pub fn bias_estimate(&self) -> (DVec3, f64) {
        let p = self.state.bias_p;
        // Gershgorin: the largest absolute row sum bounds the largest eigenvalue.
        let rows = p.transpose();
        let largest = [rows.x_axis, rows.y_axis, rows.z_axis]
            .iter()
            .map(|r| r.abs().element_sum())
            .fold(0.0, f64::max)
            .min(self.coefficients.bias_p0);
        (self.state.bias_rad_s, libm::sqrt(largest) * DEG / 100.0)
    }

    pub fn rest_detected(&self) -> bool {
        self.state.rest_detected
    }

    /// The gyroscope step over `dt_s`: rest detection, bias removal, integration.
    pub fn update_gyr(&mut self, gyr: DVec3, dt_s: f64) {
        let c = &self.coefficients;
        let p = &self.params;
        let s = &mut self.state;
        if p.rest_bias_est_enabled {
            let lp = DVec3::from_array(s.rest_gyr_lp.step(
                gyr.to_array(),
                &c.rest_gyr_lp,
                p.rest_filter_tau_s,
                c.ts_s,
            ));
            let squared_deviation = (gyr - lp).length_squared();
            let bias_clip = p.bias_clip_dps * DEG;
            if squared_deviation >= square(p.rest_th_gyr_dps * DEG)
                || lp.abs().max_element() > bias_clip
            {
                s.rest_s = 0.0;
                s.rest_detected = false;
            }
            s.rest_last_gyr_lp = lp;
            s.rest_last_squared_deviations[0] = squared_deviation;
        }
        let rate = gyr - s.bias_rad_s;
        let norm = rate.length();
        if norm > f64::EPSILON {
            let half = norm * dt_s / 2.0;
            let k = libm::sin(half) / norm;
            let step = DQuat::from_xyzw(k * rate.x, k * rate.y, k * rate.z, libm::cos(half));
            s.gyr_quat = (s.gyr_quat * step).normalize();
        }
    }

    /// The accelerometer step: rest detection, inclination correction, bias update.
    pub fn update_acc(&mut self, acc: DVec3) {
        if acc == DVec3::ZERO {
            return;
        }
        let c = self.coefficients;
        let p = self.params;
        let ts = c.ts_s;
        let s = &mut self.state;
        if p.rest_bias_est_enabled {
            let lp = DVec3::from_array(s.rest_acc_lp.step(
                acc.to_array(),
                &c.rest_acc_lp,
                p.rest_filter_tau_s,
                ts,
            ));
            let squared_deviation = (acc - lp).length_squared();
            if squared_deviation >= square(p.rest_th_acc_m_s2) {
                s.rest_s = 0.0;
                s.rest_detected = false;
            } else {
                s.rest_s += ts;
                if s.rest_s >= p.rest_min_s {
                    s.rest_detected = true;
                }
            }
            s.rest_last_squared_deviations[1] = squared_deviation;
        }

        // The accelerometer in the almost-inertial frame, low-passed, then
        // into the 6-axis earth frame.
        let acc_inertial = s.gyr_quat * acc;
        s.last_acc_lp = DVec3::from_array(s.acc_lp.step(
            acc_inertial.to_array(),
            &c.acc_lp,
            self.tau_acc_s,
            ts,
        ));
        let acc_earth = (s.acc_quat * s.last_acc_lp).normalize_or_zero();

        // The smallest rotation that takes it to vertical.
        let qw = libm::sqrt((acc_earth.z + 1.0) / 2.0);
        let correction = if qw > 1e-6 {
            DQuat::from_xyzw(0.5 * acc_earth.y / qw, -0.5 * acc_earth.x / qw, 0.0, qw)
        } else {
            DQuat::from_xyzw(1.0, 0.0, 0.0, 0.0)
        };
        s.acc_quat = (correction * s.acc_quat).normalize();
        s.last_acc_corr_rate_rad_s = libm::acos(acc_earth.z.clamp(-1.0, 1.0)) / ts;

        if p.motion_bias_est_enabled || p.rest_bias_est_enabled {
            self.update_bias(acc_earth);
        }
    }

    /// The bias Kalman filter: at rest the low-passed gyroscope measures the
    /// bias; in motion the inclination correction's rate does, for the two
    /// horizontal components (the vertical one only weakly).
    fn update_bias(&mut self, acc_earth: DVec3) {
        let c = self.coefficients;
        let p = self.params;
        let ts = c.ts_s;
        let bias_clip = p.bias_clip_dps * DEG;
        let q6 = self.quat_6d();
        let s = &mut self.state;
        let bias = s.bias_rad_s;

        let r = DMat3::from_quat(q6);
        let rb = r * bias;
        let r_rows = r.transpose().to_cols_array(); // row-major, as the reference filters it
        let r_lp = s
            .motion_bias_r_lp
            .step(r_rows, &c.motion_bias_lp, p.tau_acc_s, ts);
        let bias_lp = s
            .motion_bias_lp
            .step([rb.x, rb.y], &c.motion_bias_lp, p.tau_acc_s, ts);

        let measurement = if s.rest_detected && p.rest_bias_est_enabled {
            Some((
                s.rest_last_gyr_lp - bias,
                DMat3::IDENTITY,
                DVec3::splat(c.bias_rest_w),
            ))
        } else if p.motion_bias_est_enabled {
            let r_lp = DMat3::from_cols_array(&r_lp).transpose();
            let rb_lp = r_lp * bias;
            Some((
                DVec3::new(
                    -acc_earth.y / ts + bias_lp[0] - rb_lp.x,
                    acc_earth.x / ts + bias_lp[1] - rb_lp.y,
                    -rb_lp.z,
                ),
                r_lp,
                DVec3::new(c.bias_motion_w, c.bias_motion_w, c.bias_vertical_w),
            ))
        } else {
            None
        };

        // Predict: the variance grows (also without a measurement), up to its start value.
        for i in 0..3 {
            if s.bias_p.col(i)[i] < c.bias_p0 {
                s.bias_p.col_mut(i)[i] += c.bias_v;
            }
        }
        if let Some((e, h, w)) = measurement {
            let e = e.clamp(DVec3::splat(-bias_clip), DVec3::splat(bias_clip));
            let pk = s.bias_p;
            let k =
                pk * h.transpose() * (DMat3::from_diagonal(w) + h * pk * h.transpose()).inverse();
            s.bias_rad_s = (bias + k * e).clamp(DVec3::splat(-bias_clip), DVec3::splat(bias_clip));
            s.bias_p = pk - k * h * pk;
        }
    }
}
