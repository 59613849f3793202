//! A per-sensor 6-axis orientation estimator: gyroscope strapdown
//! integration, corrected towards gravity by an accelerometer that is
//! low-pass filtered in the earth frame (the idea of Laidig and Seel's VQF:
//! linear accelerations average out there, gravity does not), with rest
//! detection and gyroscope bias estimation at rest.
//!
//! Settings ([`OrientationParams`]), state ([`OrientationEstimator`]) and
//! per-sample flags ([`OrientationSample`]) are kept apart. All time
//! constants are in seconds, so the filter behaves the same at 50 or 200 Hz.
//! Heading is not observable without a magnetometer: it drifts with the
//! z-axis gyroscope bias, and the two-sensor method removes it.

use glam::{DQuat, DVec3};

/// Settings, rate-independent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientationParams {
    /// Time constant of the inclination correction, s.
    pub tau_acc_s: f64,
    /// Low-pass time constant of the earth-frame accelerometer, s.
    pub tau_acc_lowpass_s: f64,
    /// Faster correction for the first seconds, so a moving start converges, s.
    pub tau_acc_start_s: f64,
    /// How long the start phase lasts, s.
    pub start_phase_s: f64,
    /// Rest: gyroscope within this of its bias, deg/s ...
    pub rest_gyro_dps: f64,
    /// ... and the accelerometer within this of its recent mean, g ...
    pub rest_acc_g: f64,
    /// ... for at least this long, s.
    pub rest_min_s: f64,
    /// Time constant of the bias estimate while at rest, s.
    pub bias_tau_s: f64,
    /// Largest bias believed at the first rest, deg/s (a slow steady turn is not rest).
    pub max_bias_dps: f64,
    /// At later rests, the gyroscope's mean must lie this close to the bias known, deg/s.
    pub rest_bias_change_dps: f64,
    /// Time constant of the bias correction during motion, s (from the
    /// inclination error: only the two horizontal components are observable).
    pub motion_bias_tau_s: f64,
}

impl Default for OrientationParams {
    fn default() -> Self {
        Self {
            tau_acc_s: 3.0,
            tau_acc_lowpass_s: 0.3,
            tau_acc_start_s: 0.3,
            start_phase_s: 1.5,
            rest_gyro_dps: 2.0,
            rest_acc_g: 0.03,
            rest_min_s: 1.0,
            bias_tau_s: 2.0,
            max_bias_dps: 10.0,
            rest_bias_change_dps: 1.0,
            motion_bias_tau_s: 6.0,
        }
    }
}

/// One sample's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientationSample {
    /// Sensor frame to earth frame (earth z up, heading arbitrary).
    pub orientation: DQuat,
    /// The sensor was judged at rest.
    pub rest: bool,
    /// The accelerometer's magnitude was far from 1 g (fast motion, a knock).
    pub disturbed: bool,
    /// An axis was at the gyroscope's range limit.
    pub saturated: bool,
}

/// The running estimator; `Clone` saves and restores its state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientationEstimator {
    params: OrientationParams,
    q: DQuat,
    bias_dps: DVec3,
    acc_earth_lp: DVec3,
    acc_mean: DVec3,
    gyro_mean: DVec3,
    /// Time the sensor has been steady, s.
    steady_s: f64,
    /// Samples averaged into the bias in the current rest.
    rest_samples: f64,
    /// A rest has been seen, so the bias is known.
    bias_known: bool,
    /// Time left of fast correction (the start, or after saturation), s.
    fast_left_s: f64,
    initialized: bool,
}

impl OrientationEstimator {
    pub fn new(params: OrientationParams) -> Self {
        Self {
            params,
            q: DQuat::IDENTITY,
            bias_dps: DVec3::ZERO,
            acc_earth_lp: DVec3::Z,
            acc_mean: DVec3::Z,
            gyro_mean: DVec3::ZERO,
            steady_s: 0.0,
            rest_samples: 0.0,
            bias_known: false,
            fast_left_s: params.start_phase_s,
            initialized: false,
        }
    }

    /// The current gyroscope bias estimate, deg/s.
    pub fn bias_dps(&self) -> DVec3 {
        self.bias_dps
    }

    pub fn orientation(&self) -> DQuat {
        self.q
    }

    /// One sample: rates in deg/s, specific force in g, `dt_s` since the
    /// previous sample (0 for a duplicate; a gap just integrates longer),
    /// and the gyroscope's range (deg/s) to detect saturation.
    pub fn update(
        &mut self,
        gyro_dps: [f64; 3],
        accel_g: [f64; 3],
        dt_s: f64,
        saturation_dps: f64,
    ) -> OrientationSample {
        let gyro = DVec3::from_array(gyro_dps);
        let acc = DVec3::from_array(accel_g);
        let saturated = gyro_dps.iter().any(|g| g.abs() >= saturation_dps);
        if !self.initialized {
            self.q = inclination(acc);
            self.acc_mean = acc;
            self.gyro_mean = gyro;
            self.initialized = true;
            return OrientationSample {
                orientation: self.q,
                rest: false,
                disturbed: false,
                saturated,
            };
        }
        let p = self.params;
        let dt = dt_s.clamp(0.0, 0.5);
        // After saturation the integration has lost rotation: correct fast for a while.
        self.fast_left_s = if saturated {
            p.start_phase_s
        } else {
            (self.fast_left_s - dt).max(0.0)
        };
        let fast = self.fast_left_s > 0.0;

        // Rest: both sensors steady around their recent means, and the
        // gyroscope's mean small enough to be a bias rather than a turn.
        let k_mean = smoothing(dt, 0.5);
        self.acc_mean += (acc - self.acc_mean) * k_mean;
        self.gyro_mean += (gyro - self.gyro_mean) * k_mean;
        let steady = (gyro - self.gyro_mean).abs().max_element() < p.rest_gyro_dps
            && (acc - self.acc_mean).abs().max_element() < p.rest_acc_g
            && if self.bias_known {
                (self.gyro_mean - self.bias_dps).abs().max_element() < p.rest_bias_change_dps
            } else {
                self.gyro_mean.abs().max_element() < p.max_bias_dps
            };
        self.steady_s = if steady { self.steady_s + dt } else { 0.0 };
        let rest = self.steady_s >= p.rest_min_s;
        if rest {
            // A running mean over the rest (capped, so a long rest still follows drift).
            let cap = (p.bias_tau_s / dt.max(1e-4)).max(1.0);
            self.rest_samples = (self.rest_samples + 1.0).min(cap);
            self.bias_dps += (gyro - self.bias_dps) / self.rest_samples;
            self.bias_known = true;
        } else {
            self.rest_samples = 0.0;
        }

        // Strapdown integration.
        let omega = (gyro - self.bias_dps) * (core::f64::consts::PI / 180.0);
        let angle = omega.length() * dt;
        if angle > 0.0 {
            self.q = (self.q * DQuat::from_axis_angle(omega / omega.length(), angle)).normalize();
        }

        // The accelerometer in the earth frame, low-passed; its tilt from z is the inclination error.
        let norm = acc.length();
        let disturbed = (norm - 1.0).abs() > 0.2;
        if norm > 0.1 {
            self.acc_earth_lp +=
                (self.q * acc - self.acc_earth_lp) * smoothing(dt, p.tau_acc_lowpass_s);
        }
        let tau = if fast { p.tau_acc_start_s } else { p.tau_acc_s };
        let measured_up = self.acc_earth_lp.normalize_or_zero();
        if measured_up != DVec3::ZERO {
            // Rotate the estimate so that the measured up moves towards earth z.
            let axis = measured_up.cross(DVec3::Z);
            let error = libm::asin(axis.length().clamp(-1.0, 1.0));
            if error > 1e-12 {
                let axis = axis / axis.length();
                let correction = DQuat::from_axis_angle(axis, error * smoothing(dt, tau));
                self.q = (correction * self.q).normalize();
                self.acc_earth_lp = correction * self.acc_earth_lp;
                if !rest && !disturbed && !fast {
                    // The integral part of a critically damped loop: a steady
                    // inclination error is a gyroscope bias.
                    let ki = 1.0 / (4.0 * p.tau_acc_s * p.motion_bias_tau_s);
                    let error_sensor = self.q.inverse() * (axis * error);
                    self.bias_dps -= error_sensor * (ki * dt * 180.0 / core::f64::consts::PI);
                }
            }
        }
        OrientationSample {
            orientation: self.q,
            rest,
            disturbed,
            saturated,
        }
    }
}

/// Exponential smoothing factor for a step `dt` and time constant `tau` (rate-independent).
fn smoothing(dt: f64, tau: f64) -> f64 {
    if tau <= 0.0 {
        1.0
    } else {
        1.0 - libm::exp(-dt / tau)
    }
}

/// The orientation with the given up-vector (sensor frame) and zero heading.
fn inclination(acc: DVec3) -> DQuat {
    let up = acc.normalize_or_zero();
    if up == DVec3::ZERO {
        return DQuat::IDENTITY;
    }
    DQuat::from_rotation_arc(up, DVec3::Z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_rest_it_finds_the_inclination_and_the_bias() {
        let tilt = DQuat::from_rotation_x(0.4) * DQuat::from_rotation_y(-0.3);
        let acc = tilt.inverse() * DVec3::Z;
        let mut e = OrientationEstimator::new(OrientationParams::default());
        let bias = [0.5, -1.0, 0.8];
        for _ in 0..2000 {
            e.update(bias, acc.to_array(), 0.01, 250.0);
        }
        let up = e.orientation().inverse() * DVec3::Z;
        assert!(up.angle_between(acc) < 1e-3, "{up} vs {acc}");
        assert!(
            (e.bias_dps() - DVec3::from_array(bias)).length() < 0.01,
            "{}",
            e.bias_dps()
        );
    }

    #[test]
    fn a_pure_rotation_is_integrated() {
        let mut e = OrientationEstimator::new(OrientationParams::default());
        // Flat, then 90 deg about x in 1 s at 90 deg/s (gravity moves accordingly).
        e.update([0.0; 3], [0.0, 0.0, 1.0], 0.01, 250.0);
        for k in 1..=100 {
            let q = DQuat::from_rotation_x((0.9 * k as f64).to_radians());
            e.update(
                [90.0, 0.0, 0.0],
                (q.inverse() * DVec3::Z).to_array(),
                0.01,
                250.0,
            );
        }
        let expected = DQuat::from_rotation_x(90f64.to_radians());
        assert!(e.orientation().angle_between(expected) < 0.5f64.to_radians());
    }

    #[test]
    fn time_constants_are_rate_independent() {
        let acc = (DQuat::from_rotation_y(0.5).inverse() * DVec3::Z).to_array();
        let settle = |dt: f64| {
            let mut e = OrientationEstimator::new(OrientationParams::default());
            e.update([0.0; 3], [0.0, 0.0, 1.0], dt, 250.0);
            let n = (3.0 / dt) as usize;
            for _ in 0..n {
                e.update([0.0; 3], acc, dt, 250.0);
            }
            (e.orientation().inverse() * DVec3::Z).angle_between(DVec3::from_array(acc))
        };
        let (a, b) = (settle(0.02), settle(0.005));
        assert!((a - b).abs() < 0.01, "50 Hz {a} vs 200 Hz {b}");
    }
}
