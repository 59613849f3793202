//! The relative heading from the wrist's kinematic constraint. Without a
//! magnetometer each sensor's heading is arbitrary and drifts. The wrist is
//! a two-degree-of-freedom joint: hand and forearm do not turn about the
//! hand's long axis relative to each other. So the heading offset `delta`
//! between the two earth frames is the one that makes the axial angle of
//! `R_rel = R_forearm^T Rz(delta) R_hand` zero (after Laidig et al.'s
//! heading correction for 2-DoF joints). Each sample takes a Newton step
//! towards it, followed with time constant `tau_s` and weighted by how
//! strongly the pose constrains the heading (not at all when both long
//! axes are vertical).

use glam::DQuat;

/// Axial angle per heading angle (deg per rad) under which a pose is taken
/// not to constrain the heading (0.09 deg per deg).
const MIN_SLOPE: f64 = 5.0;
/// Largest heading change one sample may make, rad.
const MAX_STEP_RAD: f64 = 0.05;
/// How long an unconstrained heading keeps its confidence, s (a gyroscope
/// bias error of 0.1 deg/s turns it by 3 deg in this time).
const UNOBSERVED_S: f64 = 30.0;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HeadingTracker {
    delta_rad: Option<f64>,
    unobserved_s: f64,
}

/// The axial angle of `forearm^T Rz(delta) hand`, deg
/// ([`crate::angles::decompose`]'s third angle, from the two matrix entries
/// it needs), and its slope in `delta`, deg per rad. The product is
/// `cos(delta/2) P + sin(delta/2) Q` with `P = forearm^T hand` and
/// `Q = forearm^T k hand` (`k` the unit quaternion about z), so both come
/// from one sine and cosine and the entries' derivatives in closed form
/// (the hot path: every sample of every pass and of the axis search).
fn axial_and_slope(forearm: DQuat, hand: DQuat, delta: f64) -> (f64, f64) {
    let turned_back = forearm.inverse();
    let p = turned_back * hand;
    let q = turned_back * (DQuat::from_xyzw(0.0, 0.0, 1.0, 0.0) * hand);
    let (sin, cos) = libm::sincos(delta / 2.0);
    let r = p * cos + q * sin;
    let dr = (q * cos - p * sin) * 0.5;
    // Row 1 of the rotation matrix: entries (1, 1) and (1, 2), and their derivatives.
    let m11 = 1.0 - 2.0 * (r.x * r.x + r.z * r.z);
    let m12 = 2.0 * (r.y * r.z - r.w * r.x);
    let dm11 = -4.0 * (r.x * dr.x + r.z * dr.z);
    let dm12 = 2.0 * (dr.y * r.z + r.y * dr.z - dr.w * r.x - r.w * dr.x);
    // d atan2(y, x) = (x dy - y dx) / (x² + y²), with y = -m12 and x = m11.
    let slope = (-m11 * dm12 + m12 * dm11) / (m11 * m11 + m12 * m12);
    (libm::atan2(-m12, m11).to_degrees(), slope.to_degrees())
}

/// One Newton step towards zero axial angle and its weight; `None` where
/// the pose does not constrain the heading.
fn newton_step(forearm: DQuat, hand: DQuat, delta: f64) -> Option<(f64, f64)> {
    let (a, slope) = axial_and_slope(forearm, hand, delta);
    if slope.abs() < MIN_SLOPE {
        return None;
    }
    Some((-(a / slope), (slope.abs() / 57.3).min(1.0)))
}

impl HeadingTracker {
    /// A tracker whose heading offset is already known, rad (an offline
    /// pass primed by a look at what follows).
    pub fn starting_at(delta_rad: f64) -> Self {
        Self {
            delta_rad: Some(delta_rad),
            unobserved_s: 0.0,
        }
    }

    /// The heading offset after the sample `dt_s` after the last, rad.
    pub fn update(&mut self, forearm: DQuat, hand: DQuat, dt_s: f64, tau_s: f64) -> f64 {
        let Some(delta) = self.delta_rad.as_mut() else {
            // The first sample: solve outright.
            let mut delta = 0.0;
            for _ in 0..20 {
                if let Some((step, _)) = newton_step(forearm, hand, delta) {
                    delta += step.clamp(-0.5, 0.5);
                }
            }
            self.delta_rad = Some(delta);
            return delta;
        };
        match newton_step(forearm, hand, *delta) {
            Some((step, weight)) => {
                let gain = weight * (1.0 - libm::exp(-dt_s / tau_s));
                *delta += (step * gain).clamp(-MAX_STEP_RAD, MAX_STEP_RAD);
                self.unobserved_s = 0.0;
            }
            None => self.unobserved_s += dt_s,
        }
        *delta
    }

    /// The heading offset, rad, once the first sample has set it.
    pub fn delta_rad(&self) -> Option<f64> {
        self.delta_rad
    }

    /// 0 to 1: falls while poses leave the heading unconstrained.
    pub fn confidence(&self) -> f64 {
        libm::exp(-self.unobserved_s / UNOBSERVED_S)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angles::decompose;

    #[test]
    fn finds_the_heading_offset_that_removes_the_axial_angle() {
        // The hand's earth frame is turned 40 deg from the forearm's; the wrist is flexed 30 deg.
        let forearm = DQuat::from_rotation_x(0.3);
        let relative = DQuat::from_rotation_y(-30f64.to_radians());
        let hand = DQuat::from_rotation_z(-40f64.to_radians()) * forearm * relative;
        let mut tracker = HeadingTracker::default();
        let delta = tracker.update(forearm, hand, 0.01, 1.0);
        assert!(
            (delta.to_degrees() - 40.0).abs() < 1e-6,
            "{}",
            delta.to_degrees()
        );
        let angles = decompose(forearm.inverse() * DQuat::from_rotation_z(delta) * hand);
        assert!((angles.flexion_deg - 30.0).abs() < 1e-6, "{angles:?}");
    }

    #[test]
    fn the_fast_axial_angle_is_decomposes_and_its_slope_the_difference_quotients() {
        let forearm = DQuat::from_euler(glam::EulerRot::ZYX, 0.3, -0.7, 1.1);
        let hand = DQuat::from_euler(glam::EulerRot::XYZ, -0.2, 0.5, 2.0);
        let axial = |delta: f64| {
            decompose(forearm.inverse() * DQuat::from_rotation_z(delta) * hand).axial_deg
        };
        for delta in [-2.0, 0.0, 0.4, 3.0] {
            let (a, slope) = axial_and_slope(forearm, hand, delta);
            assert!((a - axial(delta)).abs() < 1e-9);
            let h = 1e-5;
            let quotient = (axial(delta + h) - axial(delta - h)) / (2.0 * h);
            assert!(
                (slope - quotient).abs() < 1e-5 * quotient.abs().max(1.0),
                "{slope} against {quotient}"
            );
        }
    }
}
