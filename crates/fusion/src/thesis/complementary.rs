//! The complementary filter with the conditional floating factor (eqs. 5.4
//! to 5.6), and the data-drop protection before it.
//!
//! `s(n+1) = h (s(n) + w(n+1) dt(n)) + l a(n+1)`, with `l = 1 - h`:
//! - if `|w dt| <= |a(n+1) - s(n)|`: `h = 0.95 + 0.05 |w dt| / |a(n+1) - s(n)|` (eq. 5.5);
//! - else `s(n+1) = a(n+1)` (eq. 5.6).
//!
//! `a` is the accelerometer's plane angle, `w` the filtered rate about the
//! plane's normal, `dt(n)` the sensor's own time from sample `n` to `n+1`.
//! Data-drop protection: across an interval longer than `max_gap_ms` the
//! gyroscope increment is ignored (taken as zero). The filter starts at the
//! first accelerometer angle.

use alloc::vec::Vec;

/// The gyroscope increment over `dt_s`, with the data-drop protection:
/// zero across an interval longer than `max_gap_ms`.
pub fn increment_deg(rate_dps: f64, dt_s: f64, max_gap_ms: f64) -> f64 {
    if dt_s * 1000.0 > max_gap_ms {
        0.0
    } else {
        rate_dps * dt_s
    }
}

/// One step of eqs. 5.4 to 5.6: the next filtered angle from the previous
/// one, the gyroscope increment, and the accelerometer's angle now.
pub fn complementary_step(previous_deg: f64, increment_deg: f64, accel_deg: f64) -> f64 {
    let discrepancy = (accel_deg - previous_deg).abs();
    if increment_deg.abs() > discrepancy {
        return accel_deg;
    }
    let h = if discrepancy > 0.0 {
        0.95 + 0.05 * increment_deg.abs() / discrepancy
    } else {
        0.95
    };
    h * (previous_deg + increment_deg) + (1.0 - h) * accel_deg
}

/// Filters one plane; all slices are per sample, `time_s` the sensor's own time.
pub fn complementary_filter(
    accel_deg: &[f64],
    rate_dps: &[f64],
    time_s: &[f64],
    max_gap_ms: f64,
) -> Vec<f64> {
    let n = accel_deg.len().min(rate_dps.len()).min(time_s.len());
    let mut out = Vec::with_capacity(n);
    let Some(&first) = accel_deg.first() else {
        return out;
    };
    out.push(first);
    for k in 1..n {
        let increment = increment_deg(rate_dps[k], time_s[k] - time_s[k - 1], max_gap_ms);
        out.push(complementary_step(out[k - 1], increment, accel_deg[k]));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worked_example_of_eq_5_5() {
        // s(0) = 10. Next: a = 12, w = 50 deg/s, dt = 0.01 s: w dt = 0.5 <= |12 - 10| = 2,
        // h = 0.95 + 0.05 * 0.5 / 2 = 0.9625; s(1) = 0.9625 * 10.5 + 0.0375 * 12 = 10.55625.
        let out = complementary_filter(&[10.0, 12.0], &[0.0, 50.0], &[0.0, 0.01], 30.0);
        assert!((out[1] - 10.55625).abs() < 1e-12, "{}", out[1]);
    }

    #[test]
    fn eq_5_6_snaps_to_the_accelerometer_when_the_gyro_moves_more() {
        // w dt = 1.0 > |10.2 - 10| = 0.2: s(1) = a(1).
        let out = complementary_filter(&[10.0, 10.2], &[0.0, 100.0], &[0.0, 0.01], 30.0);
        assert_eq!(out[1], 10.2);
    }

    #[test]
    fn a_long_gap_ignores_the_gyroscope() {
        // 50 ms gap: the increment 100 * 0.05 = 5 is ignored; h = 0.95 (no increment).
        let out = complementary_filter(&[0.0, 2.0], &[0.0, 100.0], &[0.0, 0.05], 30.0);
        assert!((out[1] - 0.1).abs() < 1e-12, "{}", out[1]);
    }
}
