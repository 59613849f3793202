//! The 5-point Savitzky-Golay smoothing of the gyroscope (eq. 5.3):
//!
//! `w(t) = 0.5 w(t) + 0.3 (w(t+1) + w(t-1)) - 0.05 (w(t+2) + w(t-2))`
//!
//! (the coefficients sum to 1, so a constant passes unchanged). The drift
//! `D_s` of eq. 5.3 is subtracted by the caller. At the two ends, where
//! neighbours are missing, the nearest sample stands in for them (our
//! choice; the thesis does not say).

use alloc::vec::Vec;

/// Eq. 5.3 for the middle of five consecutive samples `[t-2, t-1, t, t+1, t+2]`.
pub fn smooth_centre(w: [f64; 5]) -> f64 {
    0.5 * w[2] + 0.3 * (w[3] + w[1]) - 0.05 * (w[4] + w[0])
}

/// Smooths one axis.
pub fn savitzky_golay_5(w: &[f64]) -> Vec<f64> {
    let n = w.len();
    let at = |i: isize| w[i.clamp(0, n as isize - 1) as usize];
    (0..n as isize)
        .map(|t| smooth_centre([at(t - 2), at(t - 1), at(t), at(t + 1), at(t + 2)]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worked_example() {
        // Middle sample of [0, 10, 20, 30, 100]:
        // 0.5*20 + 0.3*(30+10) - 0.05*(100+0) = 10 + 12 - 5 = 17.
        let out = savitzky_golay_5(&[0.0, 10.0, 20.0, 30.0, 100.0]);
        assert!((out[2] - 17.0).abs() < 1e-12);
        // First sample, ends clamped: 0.5*0 + 0.3*(10+0) - 0.05*(20+0) = 2.
        assert!((out[0] - 2.0).abs() < 1e-12);
    }

    #[test]
    fn constants_pass_and_spikes_shrink() {
        assert!(savitzky_golay_5(&[3.0; 7])
            .iter()
            .all(|v| (v - 3.0).abs() < 1e-12));
        let spike = savitzky_golay_5(&[0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0]);
        assert!((spike[3] - 5.0).abs() < 1e-12);
        assert!(savitzky_golay_5(&[]).is_empty());
    }
}
