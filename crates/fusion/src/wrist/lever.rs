//! The accelerometer's lever arm, learnt as the samples come: where the
//! sensor sits from the point it turns about, whose tangential and
//! centripetal acceleration (`dw x r + w x (w x r)`) the accelerometer
//! reads on top of gravity. The causal form takes it off each reading
//! before the inclination correction, which would otherwise lean on it as
//! if it were gravity (an arm waved about the shoulder with the wrist
//! locked: the offline form cancels most of that error by pairing its
//! passes, the causal form cannot).
//!
//! The arm is fitted by recursive least squares to the reading less
//! gravity as the estimator has it, both high-passed: what is slower than
//! `high_pass_s` also holds the estimator's own inclination error, which
//! the motion's acceleration causes and which would pull the arm with it.
//! A limb's pivot moves (between the elbow and the shoulder), so one arm
//! explains only part of its motion: the acceleration taken off is the
//! arm's, scaled by the share of the high-passed reading it has explained
//! so far (near 1 on a rig turning about a fixed point, a few tenths for
//! free motion, near 0 where nothing turns fast enough to show an arm).

use glam::{DMat3, DVec3};

use crate::vqf::STANDARD_GRAVITY_M_S2;

/// Settings of the lever arm's fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeverParams {
    /// The prior's standard deviation on each component of the arm, m
    /// (centred on zero; the same as the offline self-calibration's).
    pub prior_sd_m: f64,
    /// What is slower than this is left out of the fit, s: well under the
    /// causal form's inclination time constant, so that little of the
    /// estimator's own correction is in what is fitted.
    pub high_pass_s: f64,
    /// The reading's noise and misfit per axis, m/s^2 (about 0.02 g).
    pub noise_m_s2: f64,
    /// The angular acceleration, a difference of rates, is smoothed over
    /// this, s (a few samples).
    pub angular_accel_s: f64,
}

impl Default for LeverParams {
    fn default() -> Self {
        Self {
            prior_sd_m: 0.3,
            high_pass_s: 0.2,
            noise_m_s2: 0.2,
            angular_accel_s: 0.03,
        }
    }
}

/// The fit in progress ([`LeverArm::push`] once per sample).
#[derive(Clone, Debug)]
pub struct LeverArm {
    params: LeverParams,
    /// The arm, m (sensor frame), and its information (the inverse of
    /// its covariance), 1/m^2: kept rather than the covariance, so that a
    /// sample costs one inversion.
    arm_m: DVec3,
    information: DMat3,
    /// The last rate, rad/s, and the angular acceleration, rad/s^2.
    last_rate: Option<DVec3>,
    angular_accel: DVec3,
    /// The regressors and the reading, low-passed (their high-passed
    /// parts are what is fitted).
    slow_lever: DMat3,
    slow_reading_m_s2: DVec3,
    /// The high-passed reading's squared sum, and its residuals' under the
    /// arm as it stood before each sample, (m/s^2)^2.
    reading_energy: f64,
    residual_energy: f64,
}

impl LeverArm {
    pub fn new(params: LeverParams) -> Self {
        let prior = params.prior_sd_m * params.prior_sd_m;
        Self {
            params,
            arm_m: DVec3::ZERO,
            information: DMat3::from_diagonal(DVec3::splat(1.0 / prior)),
            last_rate: None,
            angular_accel: DVec3::ZERO,
            slow_lever: DMat3::ZERO,
            slow_reading_m_s2: DVec3::ZERO,
            reading_energy: 0.0,
            residual_energy: 0.0,
        }
    }

    /// One sample: the rate (rad/s, bias taken off), the step since the
    /// last (s), the reading and gravity as the estimator has it (both g,
    /// sensor frame). Returns the acceleration to take off the reading, g.
    pub fn push(&mut self, rate: DVec3, step_s: f64, reading_g: DVec3, gravity_g: DVec3) -> DVec3 {
        let p = self.params;
        let step_s = step_s.max(1e-3);
        if let Some(last) = self.last_rate {
            let raw = (rate - last) / step_s;
            self.angular_accel +=
                (raw - self.angular_accel) * (step_s / p.angular_accel_s).min(1.0);
        }
        self.last_rate = Some(rate);
        let lever = lever_matrix(rate, self.angular_accel);
        let reading_m_s2 = (reading_g - gravity_g) * STANDARD_GRAVITY_M_S2;
        let follow = (step_s / p.high_pass_s).min(1.0);
        self.slow_lever += (lever - self.slow_lever) * follow;
        self.slow_reading_m_s2 += (reading_m_s2 - self.slow_reading_m_s2) * follow;
        let (h, y) = (
            lever - self.slow_lever,
            reading_m_s2 - self.slow_reading_m_s2,
        );
        let residual = y - h * self.arm_m;
        self.reading_energy += y.length_squared();
        self.residual_energy += residual.length_squared();
        // Three rows at once, in information form; it holds the prior, so
        // it is always invertible.
        let noise = p.noise_m_s2 * p.noise_m_s2;
        self.information += h.transpose() * h / noise;
        self.arm_m += self.information.inverse() * h.transpose() * residual / noise;
        lever * self.arm_m * self.explained() / STANDARD_GRAVITY_M_S2
    }

    /// The share of the high-passed reading the arm has explained so far,
    /// each sample judged by the arm fitted before it (0 to 1).
    pub fn explained(&self) -> f64 {
        if self.reading_energy > 0.0 {
            (1.0 - self.residual_energy / self.reading_energy).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

/// The matrix that takes a lever arm, m, to its acceleration, m/s^2:
/// `[w]x [w]x + [dw]x` (rate, rad/s; angular acceleration, rad/s^2).
pub(super) fn lever_matrix(rate: DVec3, angular_accel: DVec3) -> DMat3 {
    cross_matrix(rate) * cross_matrix(rate) + cross_matrix(angular_accel)
}

/// `[v]x`: the matrix of `w -> v x w`.
pub(super) fn cross_matrix(v: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, v.z, -v.y),
        DVec3::new(-v.z, 0.0, v.x),
        DVec3::new(v.y, -v.x, 0.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;
    use glam::DQuat;

    const STEP_S: f64 = 0.01;

    /// A sensor swinging about a fixed point `arm_m` away (sensor frame)
    /// about two axes at once, 20 s at 100 Hz; gravity known exactly.
    /// Each sample's (rate, reading, gravity, the arm's true acceleration), g.
    fn swinging(arm_m: DVec3) -> Vec<(DVec3, DVec3, DVec3, DVec3)> {
        let rate_at = |t: f64| {
            DVec3::new(
                2.0 * libm::sin(2.1 * t),
                0.0,
                3.0 * libm::sin(1.3 * t + 0.4),
            )
        };
        let mut orientation = DQuat::IDENTITY;
        let mut last_rate = rate_at(0.0);
        (0..2000)
            .map(|k| {
                let rate = rate_at(k as f64 * STEP_S);
                let angular_accel = (rate - last_rate) / STEP_S;
                last_rate = rate;
                orientation = (orientation * DQuat::from_scaled_axis(rate * STEP_S)).normalize();
                let gravity = orientation.inverse() * DVec3::Z;
                let own = lever_matrix(rate, angular_accel) * arm_m / STANDARD_GRAVITY_M_S2;
                (rate, gravity + own, gravity, own)
            })
            .collect()
    }

    #[test]
    fn a_sensor_swung_about_a_fixed_point_learns_its_arm_and_takes_its_acceleration_off() {
        let arm_m = DVec3::new(-0.2, 0.05, 0.1);
        let mut lever = LeverArm::new(LeverParams::default());
        let mut left_g = 0.0;
        let mut own_g = 0.0;
        for (k, (rate, reading, gravity, own)) in swinging(arm_m).into_iter().enumerate() {
            let taken = lever.push(rate, STEP_S, reading, gravity);
            if k >= 1000 {
                left_g += (own - taken).length_squared();
                own_g += own.length_squared();
            }
        }
        assert!(
            (lever.arm_m - arm_m).length() < 0.01,
            "arm {:?}",
            lever.arm_m
        );
        assert!(lever.explained() > 0.9, "explained {}", lever.explained());
        // Over the second half, under a tenth of the arm's acceleration is left.
        assert!(left_g < 0.01 * own_g, "left {left_g} of {own_g}");
    }

    #[test]
    fn readings_no_arm_explains_take_little_off() {
        // The same swing, but what the accelerometer reads beyond gravity
        // does not follow the rate (a pivot that moves on its own).
        let mut lever = LeverArm::new(LeverParams::default());
        let mut taken_g = 0.0;
        let mut extra_g = 0.0;
        for (k, (rate, _, gravity, _)) in swinging(DVec3::ZERO).into_iter().enumerate() {
            let t = k as f64 * STEP_S;
            let extra = DVec3::new(0.1 * libm::sin(7.0 * t), 0.0, 0.1 * libm::cos(5.0 * t));
            let taken = lever.push(rate, STEP_S, gravity + extra, gravity);
            taken_g += taken.length_squared();
            extra_g += extra.length_squared();
        }
        assert!(lever.explained() < 0.2, "explained {}", lever.explained());
        assert!(taken_g < 0.05 * extra_g, "took {taken_g} of {extra_g}");
    }
}
