//! The thesis's two-sensor algorithm (chapter 5, section 5.3; steps as in
//! its figure 5.7), faithfully: one step per file, each a named function.
//!
//! Per sensor:
//! 1. raw-count conversion: counts to g and deg/s ([`jointlab_protocol::Scale`],
//!    done by [`crate::input`]), timestamps to seconds;
//! 2. [`drift::static_drift`]: the gyroscope's mean over still windows at the start (5.3.4);
//! 3. [`savgol::savitzky_golay_5`]: the 5-point smoothing of eq. 5.3, minus the drift;
//! 4. [`projection::projected_angles`]: atan2 angles on the three planes (eq. 5.2),
//!    then [`projection::fix_sign_flips`], the > 270 deg rule (5.3.3);
//! 5. [`complementary::complementary_filter`]: the floating-factor filter
//!    (eqs. 5.4 to 5.6), with the data-drop protection.
//!
//! Then [`interpolate::interpolate_next_point`] puts the forearm's angle on the
//! hand's sample times (5.3.6), and [`final_angle`] applies eq. 5.8.
//!
//! Flexion is the rotation about each sensor's y axis, so the x-z plane
//! angle and the y gyroscope. The thesis's sign is opposite to the
//! contract's (its table 6.7 reads negative): the output is negated.
//!
//! The thesis gives no deviation method. As our choice, deviation runs the
//! same filter on the x-y plane with the z gyroscope (the plane angle taken
//! as `atan2(-y, x)`, so that it turns the same way as the z rate). It is
//! only meaningful when gravity lies near that plane, which is one of the
//! method's known weak spots.

pub mod complementary;
pub mod drift;
pub mod interpolate;
pub mod projection;
pub mod savgol;
pub mod streaming;

use crate::input::{SensorSeries, TwoSensorInput};
use crate::output::{AngleSample, AngleSeries};
use alloc::vec::Vec;

/// The algorithm's settings. Defaults are the thesis's choices, or ours
/// where it leaves one open (each documented where it is used).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThesisParams {
    /// Static-drift windows: `m` (the thesis requires more than 3).
    pub drift_windows: usize,
    /// Samples per static-drift window (the thesis sums 100).
    pub drift_window_samples: usize,
    /// First sample of the first window (`n`).
    pub drift_start: usize,
    /// Samples skipped between windows (`r`).
    pub drift_gap: usize,
    /// The sign-flip rule's threshold, degrees (5.3.3).
    pub sign_flip_threshold_deg: f64,
    /// Data-drop protection: a gyroscope increment across a longer interval
    /// is ignored, ms (our choice: 3 nominal periods).
    pub max_gap_ms: f64,
    /// `E_table` in the contract's sign: the flexion this method reads with
    /// both sensors flat on a table (eq. 5.8).
    pub table_offset_deg: f64,
    /// `E_placement` in the contract's sign: the flexion it reads at a
    /// defined zero position, when there is one (eq. 5.8).
    pub placement_offset_deg: f64,
}

impl Default for ThesisParams {
    fn default() -> Self {
        Self {
            drift_windows: 4,
            drift_window_samples: 100,
            drift_start: 0,
            drift_gap: 0,
            sign_flip_threshold_deg: 270.0,
            max_gap_ms: 30.0,
            table_offset_deg: 0.0,
            placement_offset_deg: 0.0,
        }
    }
}

/// One sensor's filtered plane angles (degrees, thesis sign), per sample.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SensorAngles {
    /// Rotation about y (x-z plane): the flexion plane.
    pub about_y_deg: Vec<f64>,
    /// Rotation about z (x-y plane): the deviation plane.
    pub about_z_deg: Vec<f64>,
}

/// Steps 1 to 5 for one sensor.
pub fn sensor_angles(series: &SensorSeries, params: &ThesisParams) -> SensorAngles {
    let time_s: Vec<f64> = series
        .timestamp_ms
        .iter()
        .map(|&t| t as f64 / 1000.0)
        .collect();
    let gyro_dps: Vec<[f64; 3]> = series.gyros().collect();
    let drift = drift::static_drift(&gyro_dps, params);
    let axis = |k: usize| -> Vec<f64> {
        let raw: Vec<f64> = gyro_dps.iter().map(|g| g[k]).collect();
        savgol::savitzky_golay_5(&raw)
            .into_iter()
            .map(|w| w - drift[k])
            .collect()
    };
    let accel_g: Vec<[f64; 3]> = series.accels().collect();
    let planes = projection::projected_angles(&accel_g);
    let mut zx: Vec<f64> = planes.iter().map(|p| p.zx_deg).collect();
    let mut xy: Vec<f64> = planes.iter().map(|p| -p.yx_deg).collect();
    projection::fix_sign_flips(&mut zx, params.sign_flip_threshold_deg);
    projection::fix_sign_flips(&mut xy, params.sign_flip_threshold_deg);
    SensorAngles {
        about_y_deg: complementary::complementary_filter(&zx, &axis(1), &time_s, params.max_gap_ms),
        about_z_deg: complementary::complementary_filter(&xy, &axis(2), &time_s, params.max_gap_ms),
    }
}

/// Eq. 5.8, in the contract's sign: `-(Y1 - Y2')` less the offsets.
pub fn final_angle(hand_deg: f64, forearm_on_hand_times_deg: f64, params: &ThesisParams) -> f64 {
    -(hand_deg - forearm_on_hand_times_deg) - params.table_offset_deg - params.placement_offset_deg
}

/// The whole algorithm on a trial.
pub fn run(input: &TwoSensorInput, params: &ThesisParams) -> AngleSeries {
    if input.hand.is_empty() || input.forearm.is_empty() {
        return AngleSeries::default();
    }
    let hand = sensor_angles(&input.hand, params);
    let forearm = sensor_angles(&input.forearm, params);
    let times: Vec<f64> = input.hand.aligned().collect();
    let forearm_times: Vec<f64> = input.forearm.aligned().collect();
    let forearm_y =
        interpolate::interpolate_next_point(&forearm_times, &forearm.about_y_deg, &times);
    let forearm_z =
        interpolate::interpolate_next_point(&forearm_times, &forearm.about_z_deg, &times);
    let no_offsets = ThesisParams {
        table_offset_deg: 0.0,
        placement_offset_deg: 0.0,
        ..*params
    };
    let samples = input
        .hand_time_s()
        .enumerate()
        .map(|(k, time_s)| AngleSample {
            time_s,
            flexion_deg: final_angle(hand.about_y_deg[k], forearm_y[k], params),
            deviation_deg: final_angle(hand.about_z_deg[k], forearm_z[k], &no_offsets),
        })
        .collect();
    AngleSeries {
        samples,
        quality: Vec::new(),
        caveats: Default::default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn final_angle_negates_the_difference_and_removes_offsets() {
        let params = ThesisParams {
            table_offset_deg: 1.5,
            placement_offset_deg: -0.5,
            ..ThesisParams::default()
        };
        // The hand's plane angle fell 30 deg below the forearm's: 30 deg of flexion, less 1 deg of offsets.
        assert_eq!(final_angle(60.0, 90.0, &params), 29.0);
    }
}

#[cfg(test)]
mod streaming_tests {
    use super::streaming::ThesisStream;
    use super::*;
    use crate::input::SensorSeries;
    use alloc::vec::Vec;

    /// A synthetic trial: still for 5 s, then both sensors swing about y.
    fn series(phase: f64, offset_ms: f64) -> SensorSeries {
        let mut s = SensorSeries::default();
        for k in 0..1500 {
            let t = k as f64 * 10.0;
            let angle = if t < 5000.0 {
                0.0
            } else {
                40.0 * libm::sin((t - 5000.0) / 700.0 + phase)
            };
            let rate = if t < 5000.0 {
                0.0
            } else {
                40.0 / 0.7 * libm::cos((t - 5000.0) / 700.0 + phase)
            };
            let a = (90.0 + angle).to_radians();
            s.push(
                k as i64 * 10,
                t + offset_ms,
                [libm::cos(a), 0.01, libm::sin(a)],
                [0.1, rate + 0.7, -0.2],
            );
        }
        s
    }

    #[test]
    fn streaming_equals_offline_after_the_drift_windows() {
        let input = TwoSensorInput {
            hand: series(0.0, 0.0),
            forearm: series(1.0, 3.0),
            scale: Default::default(),
        };
        let offline = run(&input, &ThesisParams::default());
        let mut stream = ThesisStream::new(ThesisParams::default());
        let mut live = Vec::new();
        let times: Vec<f64> = input.hand_time_s().collect();
        let sample = |s: &SensorSeries, k: usize| s.stream_sample(k);
        for (k, &time_s) in times.iter().enumerate() {
            stream.push_hand(sample(&input.hand, k), time_s, &mut |a| live.push(a));
            stream.push_forearm(sample(&input.forearm, k), &mut |a| live.push(a));
        }
        stream.flush(&mut |a| live.push(a));
        assert_eq!(live.len(), offline.samples.len());
        for (l, o) in live.iter().zip(&offline.samples).skip(600) {
            assert_eq!(l.time_s, o.time_s);
            assert!(
                (l.flexion_deg - o.flexion_deg).abs() < 1e-6,
                "{} vs {} at {}",
                l.flexion_deg,
                o.flexion_deg,
                l.time_s
            );
        }
    }
}
