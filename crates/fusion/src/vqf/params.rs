//! VQF's settings, 6-axis part (no magnetometer): the reference
//! implementation's names and defaults, units in the names.

/// Rate-independent settings (time constants in seconds).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VqfParams {
    /// Time constant of the accelerometer low-pass, i.e. of the inclination correction, s.
    pub tau_acc_s: f64,
    /// Estimate the gyroscope bias during motion (from the inclination error).
    pub motion_bias_est_enabled: bool,
    /// Detect rest and estimate the gyroscope bias during it.
    pub rest_bias_est_enabled: bool,
    /// The bias's initial standard deviation, deg/s.
    pub bias_sigma_init_dps: f64,
    /// Time in which the bias's variance grows from 0 to (0.1 deg/s)^2, s.
    pub bias_forgetting_time_s: f64,
    /// Largest bias believed (and largest error used in one update), deg/s.
    pub bias_clip_dps: f64,
    /// The motion update's measurement noise, deg/s.
    pub bias_sigma_motion_dps: f64,
    /// How much weaker the vertical bias component is updated during motion.
    pub bias_vertical_forgetting_factor: f64,
    /// The rest update's measurement noise, deg/s.
    pub bias_sigma_rest_dps: f64,
    /// Rest must last this long before it counts, s.
    pub rest_min_s: f64,
    /// Time constant of the rest detection's low-pass filters, s.
    pub rest_filter_tau_s: f64,
    /// Rest: the gyroscope's deviation from its low-pass within this, deg/s.
    pub rest_th_gyr_dps: f64,
    /// Rest: the accelerometer's deviation from its low-pass within this, m/s^2.
    pub rest_th_acc_m_s2: f64,
}

impl Default for VqfParams {
    /// The reference implementation's defaults.
    fn default() -> Self {
        Self {
            tau_acc_s: 3.0,
            motion_bias_est_enabled: true,
            rest_bias_est_enabled: true,
            bias_sigma_init_dps: 0.5,
            bias_forgetting_time_s: 100.0,
            bias_clip_dps: 2.0,
            bias_sigma_motion_dps: 0.1,
            bias_vertical_forgetting_factor: 0.0001,
            bias_sigma_rest_dps: 0.03,
            rest_min_s: 1.5,
            rest_filter_tau_s: 0.5,
            rest_th_gyr_dps: 2.0,
            rest_th_acc_m_s2: 0.5,
        }
    }
}
