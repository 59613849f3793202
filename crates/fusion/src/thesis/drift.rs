//! The static-drift average (section 5.3.4): the gyroscope's offset,
//! estimated while the sensor is still at the start of a trial, as the mean
//! of `m` window means.
//!
//! The thesis writes each window as a sum from `i` to `i + 100` (101 terms)
//! followed by `%`; we read it as the mean of 100 samples. Windows start at
//! `n`, `n + r + 100`, `n + 2(r + 100)`, ... A recording too short for all
//! `m` windows uses the full windows it has, and one shorter than a window
//! the mean of all its samples.

use super::ThesisParams;

/// The per-axis static drift, deg/s.
pub fn static_drift(gyro_dps: &[[f64; 3]], params: &ThesisParams) -> [f64; 3] {
    let len = params.drift_window_samples.max(1);
    let stride = len + params.drift_gap;
    let mean = |window: &[[f64; 3]]| -> [f64; 3] {
        let mut sum = [0.0; 3];
        for g in window {
            for k in 0..3 {
                sum[k] += g[k];
            }
        }
        let n = window.len().max(1) as f64;
        sum.map(|s| s / n)
    };
    let mut total = [0.0; 3];
    let mut windows = 0usize;
    for j in 0..params.drift_windows {
        let start = params.drift_start + j * stride;
        let Some(window) = gyro_dps.get(start..start + len) else {
            break;
        };
        let m = mean(window);
        for k in 0..3 {
            total[k] += m[k];
        }
        windows += 1;
    }
    if windows == 0 {
        return mean(gyro_dps.get(params.drift_start..).unwrap_or(gyro_dps));
    }
    total.map(|t| t / windows as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;

    #[test]
    fn averages_the_window_means() {
        // Windows of 2 samples, 2 windows, 1 sample skipped between:
        // samples 0,1 (mean 1.5) and 3,4 (mean 4.5); mean of means 3.0.
        let gyro: Vec<[f64; 3]> = [1.0, 2.0, 100.0, 4.0, 5.0, 100.0]
            .iter()
            .map(|&v| [v, -v, 0.0])
            .collect();
        let params = ThesisParams {
            drift_windows: 2,
            drift_window_samples: 2,
            drift_gap: 1,
            ..ThesisParams::default()
        };
        assert_eq!(static_drift(&gyro, &params), [3.0, -3.0, 0.0]);
    }

    #[test]
    fn a_short_recording_uses_what_it_has() {
        let gyro = [[2.0, 0.0, 0.0], [4.0, 0.0, 0.0]];
        assert_eq!(static_drift(&gyro, &ThesisParams::default())[0], 3.0);
        let none: [[f64; 3]; 0] = [];
        assert_eq!(static_drift(&none, &ThesisParams::default()), [0.0; 3]);
    }
}
