//! What the settings become at one sampling time: filter coefficients and
//! the bias Kalman filter's noise terms. Read-only once made.
//!
//! The Kalman filter works in units of (0.01 deg/s)^2 for its variances, as
//! the reference does, which keeps the numbers near 1.

use super::lowpass::Butterworth;
use super::params::VqfParams;
use super::square;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VqfCoefficients {
    /// Sampling time, s.
    pub ts_s: f64,
    /// The inclination correction's low-pass (its time constant may be
    /// changed in use: [`super::Vqf::set_tau_acc_s`]).
    pub acc_lp: Butterworth,
    /// The motion bias estimate's low-passes, always at `tau_acc_s` of the settings.
    pub motion_bias_lp: Butterworth,
    pub rest_gyr_lp: Butterworth,
    pub rest_acc_lp: Butterworth,
    /// Initial bias variance, and its ceiling.
    pub bias_p0: f64,
    /// Process noise added each sample.
    pub bias_v: f64,
    pub bias_motion_w: f64,
    pub bias_vertical_w: f64,
    pub bias_rest_w: f64,
}

impl VqfCoefficients {
    pub fn new(params: &VqfParams, ts_s: f64) -> Self {
        let bias_v = square(0.1f64 * 100.0) * ts_s / params.bias_forgetting_time_s;
        let p_motion = square(params.bias_sigma_motion_dps * 100.0);
        let bias_motion_w = p_motion * p_motion / bias_v + p_motion;
        let p_rest = square(params.bias_sigma_rest_dps * 100.0);
        Self {
            ts_s,
            acc_lp: Butterworth::new(params.tau_acc_s, ts_s),
            motion_bias_lp: Butterworth::new(params.tau_acc_s, ts_s),
            rest_gyr_lp: Butterworth::new(params.rest_filter_tau_s, ts_s),
            rest_acc_lp: Butterworth::new(params.rest_filter_tau_s, ts_s),
            bias_p0: square(params.bias_sigma_init_dps * 100.0),
            bias_v,
            bias_motion_w,
            bias_vertical_w: bias_motion_w / params.bias_vertical_forgetting_factor.max(1e-10),
            bias_rest_w: p_rest * p_rest / bias_v + p_rest,
        }
    }
}
