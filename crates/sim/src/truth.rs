//! The contract's angles (`docs/formats.md`) from the true relative
//! rotation: `R_rel = Ry(-flexion) * Rz(deviation) * Rx(axial)`, the
//! rotation from the forearm frame to the hand frame, expressed in the
//! forearm frame.
//!
//! Deviation is positive for a rotation of the hand about the forearm's
//! `+z` (dorsal) axis, which moves the hand's distal end (`-x`) towards the
//! forearm's `-y`. With `y = z × x`, `-y` is the thumb side (radial) for a
//! right hand, the little-finger side (ulnar) for a left hand.

use glam::{DMat3, DQuat};

/// Flexion, deviation and axial rotation, in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointAngles {
    pub flexion_deg: f64,
    pub deviation_deg: f64,
    pub axial_deg: f64,
}

/// Decomposes a relative rotation (forearm frame to hand frame) into the
/// contract's angles, each in (-180, 180]; see [`Unwrapper`] for continuity.
pub fn decompose(relative: DQuat) -> JointAngles {
    let m = DMat3::from_quat(relative);
    // R = Ry(a) Rz(d) Rx(x) with a = -flexion. Its first column is
    // (cos a cos d, sin d, -sin a cos d); its second row is
    // (sin d, cos d cos x, -cos d sin x).
    let c0 = m.x_axis;
    let deviation = c0.y.clamp(-1.0, 1.0).asin();
    let a = (-c0.z).atan2(c0.x);
    let axial = (-m.z_axis.y).atan2(m.y_axis.y);
    JointAngles {
        flexion_deg: (-a).to_degrees(),
        deviation_deg: deviation.to_degrees(),
        axial_deg: axial.to_degrees(),
    }
}

/// The rotation for given angles (the inverse of [`decompose`]).
pub fn compose(angles: JointAngles) -> DQuat {
    DQuat::from_rotation_y(-angles.flexion_deg.to_radians())
        * DQuat::from_rotation_z(angles.deviation_deg.to_radians())
        * DQuat::from_rotation_x(angles.axial_deg.to_radians())
}

/// Keeps an angle continuous in time: each new reading is moved by whole
/// turns to the value nearest the previous one (so 240 deg stays 240 deg).
#[derive(Clone, Copy, Debug, Default)]
pub struct Unwrapper {
    last_deg: Option<f64>,
}

impl Unwrapper {
    pub fn unwrap(&mut self, wrapped_deg: f64) -> f64 {
        let value = match self.last_deg {
            None => wrapped_deg,
            Some(last) => last + wrap_180(wrapped_deg - last),
        };
        self.last_deg = Some(value);
        value
    }
}

/// Wraps an angle into [-180, 180).
pub fn wrap_180(deg: f64) -> f64 {
    (deg + 180.0).rem_euclid(360.0) - 180.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compose_and_decompose_are_inverse() {
        for (f, d, x) in [
            (30.0, 0.0, 0.0),
            (-70.0, 20.0, 5.0),
            (120.0, -35.0, -10.0),
            (0.0, 0.0, 0.0),
        ] {
            let angles = decompose(compose(JointAngles {
                flexion_deg: f,
                deviation_deg: d,
                axial_deg: x,
            }));
            assert!((angles.flexion_deg - f).abs() < 1e-9, "{f} -> {angles:?}");
            assert!((angles.deviation_deg - d).abs() < 1e-9);
            assert!((angles.axial_deg - x).abs() < 1e-9);
        }
    }

    #[test]
    fn positive_flexion_moves_the_distal_direction_towards_the_palm() {
        let hand_distal = compose(JointAngles {
            flexion_deg: 30.0,
            deviation_deg: 0.0,
            axial_deg: 0.0,
        }) * -glam::DVec3::X;
        assert!(hand_distal.z < 0.0, "{hand_distal}"); // palm is -z
    }

    #[test]
    fn unwrapping_follows_past_180() {
        let mut u = Unwrapper::default();
        let values: Vec<f64> = [170.0, 179.0, -179.0, -160.0, 170.0]
            .iter()
            .map(|&v| u.unwrap(v))
            .collect();
        assert_eq!(values, [170.0, 179.0, 181.0, 200.0, 170.0]);
    }
}
