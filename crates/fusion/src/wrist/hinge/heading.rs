//! The heading offset between the two sensors' earth frames, read through
//! a hinge's axis, and the angle about the axis.

use super::VERTICAL_DEG;
use glam::{DQuat, DVec3};

const DEG: f64 = core::f64::consts::PI / 180.0;

/// The heading offset between the two earth frames, `delta` (rad): a
/// scalar Kalman filter, a random walk read through the axis's direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingFilter {
    delta_rad: f64,
    variance: f64,
    observed: bool,
}

/// How fast the offset may wander, rad per sqrt(s): the two gyroscopes'
/// residual vertical bias (0.5 deg per sqrt(s): 1.6 deg in 10 s).
const DRIFT_RAD_PER_SQRT_S: f64 = 0.5 * DEG;
/// One sample's reading of the offset with the axis horizontal, rad: its
/// tilt errors and the axis's (samples 10 ms apart share most of them).
const READING_RAD: f64 = 5.0 * DEG;
/// Readings further than this many standard deviations are a transient
/// (a knock, a fast swing) and are skipped.
const GATE_SIGMAS: f64 = 5.0;

impl Default for HeadingFilter {
    fn default() -> Self {
        Self {
            delta_rad: 0.0,
            variance: core::f64::consts::PI * core::f64::consts::PI,
            observed: false,
        }
    }
}

/// One step of the filter, for the smoother.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingStep {
    pub predicted_variance: f64,
    pub delta_rad: f64,
    pub variance: f64,
}

impl HeadingFilter {
    /// The offset after a sample `dt_s` after the last, with the axis in
    /// each earth frame (`forearm`: `R_f j_f`, `hand`: `R_h j_h`).
    pub fn update(&mut self, forearm: DVec3, hand: DVec3, dt_s: f64) -> HeadingStep {
        if self.observed {
            self.variance += DRIFT_RAD_PER_SQRT_S * DRIFT_RAD_PER_SQRT_S * dt_s;
        }
        let predicted_variance = self.variance;
        let horizontal = libm::hypot(forearm.x, forearm.y).min(libm::hypot(hand.x, hand.y));
        if horizontal > libm::sin(VERTICAL_DEG * DEG) {
            let reading = libm::atan2(forearm.y, forearm.x) - libm::atan2(hand.y, hand.x);
            let innovation = crate::angles::wrap_180((reading - self.delta_rad) / DEG) * DEG;
            let noise = (READING_RAD / horizontal) * (READING_RAD / horizontal);
            let total = self.variance + noise;
            if !self.observed || innovation * innovation <= GATE_SIGMAS * GATE_SIGMAS * total {
                let gain = self.variance / total;
                self.delta_rad += gain * innovation;
                self.variance *= 1.0 - gain;
                self.observed = true;
            }
        }
        HeadingStep {
            predicted_variance,
            delta_rad: self.delta_rad,
            variance: self.variance,
        }
    }

    /// Some reading has set the offset.
    pub fn observed(&self) -> bool {
        self.observed
    }
}

/// A forward filter's steps smoothed backwards (Rauch-Tung-Striebel for a
/// random walk): each offset and variance given every reading.
pub fn smooth(steps: &mut [HeadingStep]) {
    for k in (0..steps.len().saturating_sub(1)).rev() {
        let next = steps[k + 1];
        let gain = steps[k].variance / next.predicted_variance.max(1e-300);
        steps[k].delta_rad += gain * (next.delta_rad - steps[k].delta_rad);
        steps[k].variance += gain * gain * (next.variance - next.predicted_variance);
    }
}

/// The turn of `rotation` about `axis` (the twist of its swing-twist
/// decomposition), rad, in (-pi, pi]. An error of `e` in the axis changes
/// it by the order of `e²` only.
pub fn twist_rad(rotation: DQuat, axis: DVec3) -> f64 {
    let along = DVec3::new(rotation.x, rotation.y, rotation.z).dot(axis);
    let turn = 2.0 * libm::atan2(along, rotation.w);
    crate::angles::wrap_180(turn.to_degrees()).to_radians()
}

/// The confidence, 0 to 1, of a heading offset whose variance is
/// `variance` (rad²): 0.5 where its standard deviation is
/// [`CONFIDENT_HEADING_DEG`].
pub fn heading_confidence(variance: f64) -> f64 {
    let ratio = variance / ((CONFIDENT_HEADING_DEG * DEG) * (CONFIDENT_HEADING_DEG * DEG));
    1.0 / (1.0 + ratio)
}

/// The variance a never-read heading offset reaches `t_s` after the zero, rad².
pub fn drift_variance(t_s: f64) -> f64 {
    DRIFT_RAD_PER_SQRT_S * DRIFT_RAD_PER_SQRT_S * t_s
}

/// The heading's standard deviation at which its confidence is 0.5, deg.
pub const CONFIDENT_HEADING_DEG: f64 = 3.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_heading_follows_a_horizontal_axis_and_not_a_vertical_one() {
        let truth = 0.7;
        let hand_axis = DVec3::new(0.2, 0.97, 0.1).normalize();
        let forearm_axis = DQuat::from_rotation_z(truth) * hand_axis;
        let mut filter = HeadingFilter::default();
        for _ in 0..500 {
            filter.update(forearm_axis, hand_axis, 0.01);
        }
        assert!((filter.delta_rad - truth).abs() < 1e-3, "{filter:?}");
        let mut vertical = HeadingFilter::default();
        let up = DVec3::new(0.1, 0.0, 0.995).normalize();
        for _ in 0..500 {
            vertical.update(DQuat::from_rotation_z(truth) * up, up, 0.01);
        }
        assert!(!vertical.observed(), "{vertical:?}");
    }
}
