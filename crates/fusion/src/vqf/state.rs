//! Everything VQF remembers between samples. `Copy`: saving and restoring
//! an estimator is copying this.

use super::lowpass::LowPass;
use glam::{DMat3, DQuat, DVec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VqfState {
    /// Strapdown integration of the gyroscope: sensor to the almost-inertial frame.
    pub gyr_quat: DQuat,
    /// Inclination correction: the almost-inertial frame to the 6-axis earth frame.
    pub acc_quat: DQuat,
    pub rest_detected: bool,
    /// The last low-passed accelerometer in the almost-inertial frame, m/s^2.
    pub last_acc_lp: DVec3,
    pub acc_lp: LowPass<3>,
    /// The inclination correction's last angular rate, rad/s (large: a disturbance).
    pub last_acc_corr_rate_rad_s: f64,
    /// Gyroscope bias, rad/s.
    pub bias_rad_s: DVec3,
    /// Its covariance, (0.01 deg/s)^2.
    pub bias_p: DMat3,
    pub motion_bias_r_lp: LowPass<9>,
    pub motion_bias_lp: LowPass<2>,
    /// Squared deviations of gyroscope (rad/s)^2 and accelerometer (m/s^2)^2 from their low-passes.
    pub rest_last_squared_deviations: [f64; 2],
    /// How long rest has lasted, s.
    pub rest_s: f64,
    /// The gyroscope's last low-passed value, rad/s.
    pub rest_last_gyr_lp: DVec3,
    pub rest_gyr_lp: LowPass<3>,
    pub rest_acc_lp: LowPass<3>,
}

impl VqfState {
    pub fn new(bias_p0: f64) -> Self {
        Self {
            gyr_quat: DQuat::IDENTITY,
            acc_quat: DQuat::IDENTITY,
            rest_detected: false,
            last_acc_lp: DVec3::ZERO,
            acc_lp: LowPass::default(),
            last_acc_corr_rate_rad_s: 0.0,
            bias_rad_s: DVec3::ZERO,
            bias_p: DMat3::from_diagonal(DVec3::splat(bias_p0)),
            motion_bias_r_lp: LowPass::default(),
            motion_bias_lp: LowPass::default(),
            rest_last_squared_deviations: [0.0; 2],
            rest_s: 0.0,
            rest_last_gyr_lp: DVec3::ZERO,
            rest_gyr_lp: LowPass::default(),
            rest_acc_lp: LowPass::default(),
        }
    }
}
