//! The contract's angles (`docs/formats.md`) from a relative
//! rotation: `R_rel = Ry(-flexion) * Rz(deviation) * Rx(axial)`, forearm
//! frame to hand frame, expressed in the forearm frame; and the unwrapping
//! that keeps flexion continuous (240 deg stays 240 deg).
//!
//! The simulator has its own copy of this decomposition on purpose: its
//! ground truth must not depend on the code it is used to test.

use glam::{DMat3, DQuat};

/// Degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointAngles {
    pub flexion_deg: f64,
    pub deviation_deg: f64,
    pub axial_deg: f64,
}

/// The angles of a relative rotation, each in (-180, 180].
pub fn decompose(relative: DQuat) -> JointAngles {
    let m = DMat3::from_quat(relative);
    // First column: (cos a cos d, sin d, -sin a cos d) with a = -flexion;
    // second row: (sin d, cos d cos x, -cos d sin x).
    let c0 = m.x_axis;
    JointAngles {
        flexion_deg: -libm::atan2(-c0.z, c0.x).to_degrees(),
        deviation_deg: libm::asin(c0.y.clamp(-1.0, 1.0)).to_degrees(),
        axial_deg: libm::atan2(-m.z_axis.y, m.y_axis.y).to_degrees(),
    }
}

/// Moves each reading by whole turns to the value nearest the previous one.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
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

/// Wraps into [-180, 180).
pub fn wrap_180(deg: f64) -> f64 {
    // `rem_euclid` without std.
    let r = libm::fmod(deg + 180.0, 360.0);
    (if r < 0.0 { r + 360.0 } else { r }) - 180.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn compose(f: f64, d: f64, x: f64) -> DQuat {
        DQuat::from_rotation_y(-f.to_radians())
            * DQuat::from_rotation_z(d.to_radians())
            * DQuat::from_rotation_x(x.to_radians())
    }

    #[test]
    fn recovers_the_composed_angles() {
        for (f, d, x) in [(30.0, 0.0, 0.0), (-70.0, 20.0, 5.0), (120.0, -35.0, -10.0)] {
            let a = decompose(compose(f, d, x));
            assert!(
                (a.flexion_deg - f).abs() < 1e-9
                    && (a.deviation_deg - d).abs() < 1e-9
                    && (a.axial_deg - x).abs() < 1e-9,
                "{a:?}"
            );
        }
    }

    #[test]
    fn unwraps_past_180() {
        let mut u = Unwrapper::default();
        let v: [f64; 4] = [179.0, -179.0, -150.0, 170.0].map(|x| u.unwrap(x));
        assert_eq!(v, [179.0, 181.0, 210.0, 170.0]);
    }
}
