//! The accelerometer's projected angles on the three planes (eq. 5.2) and
//! the sign-flip rule (section 5.3.3).

use alloc::vec::Vec;

/// One sample's plane angles, degrees in (-180, 180].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneAngles {
    /// `atan2(z, x)`: the x-z plane.
    pub zx_deg: f64,
    /// `atan2(y, x)`: the x-y plane.
    pub yx_deg: f64,
    /// `atan2(z, y)`: the z-y plane.
    pub zy_deg: f64,
}

/// Eq. 5.2 for one sample.
pub fn plane_angles([x, y, z]: [f64; 3]) -> PlaneAngles {
    PlaneAngles {
        zx_deg: libm::atan2(z, x).to_degrees(),
        yx_deg: libm::atan2(y, x).to_degrees(),
        zy_deg: libm::atan2(z, y).to_degrees(),
    }
}

/// Eq. 5.2 for every sample.
pub fn projected_angles(accel_g: &[[f64; 3]]) -> Vec<PlaneAngles> {
    accel_g.iter().map(|&a| plane_angles(a)).collect()
}

/// The sign-flip rule for one sample, given the previous (corrected) one.
pub fn fix_sign_flip(previous_deg: f64, angle_deg: f64, threshold_deg: f64) -> f64 {
    if (angle_deg - previous_deg).abs() > threshold_deg {
        -angle_deg
    } else {
        angle_deg
    }
}

/// The sign-flip rule, in place: when a sample differs from the one before
/// by more than `threshold_deg`, it is negated. "Before" is the previous
/// sample as already corrected (the thesis rewrites the series as it goes).
pub fn fix_sign_flips(angles_deg: &mut [f64], threshold_deg: f64) {
    for n in 1..angles_deg.len() {
        angles_deg[n] = fix_sign_flip(angles_deg[n - 1], angles_deg[n], threshold_deg);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_angles_of_known_vectors() {
        let flat = projected_angles(&[[0.0, 0.0, 1.0]])[0];
        assert_eq!(flat.zx_deg, 90.0);
        // Tilted 30 deg about y, nose up: gravity (-sin 30, 0, cos 30) -> 90 + 30.
        let s = 30f64.to_radians();
        let tilted = projected_angles(&[[-s.sin(), 0.0, s.cos()]])[0];
        assert!((tilted.zx_deg - 120.0).abs() < 1e-9);
        let side = projected_angles(&[[1.0, 1.0, 0.0]])[0];
        assert!((side.yx_deg - 45.0).abs() < 1e-9);
        assert_eq!(side.zy_deg, 0.0);
    }

    #[test]
    fn a_flip_across_180_is_negated() {
        let mut a = [178.0, 179.5, -179.5, -178.0, 10.0];
        fix_sign_flips(&mut a, 270.0);
        // -179.5 is 359 from 179.5: negated to 179.5; then -178 is 357.5 from it: 178.
        assert_eq!(a, [178.0, 179.5, 179.5, 178.0, 10.0]);
    }
}
