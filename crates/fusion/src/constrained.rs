//! The two-sensor method with the wrist's kinematic constraint.
//!
//! Each sensor's orientation comes from [`crate::orientation`]; without a
//! magnetometer their headings are arbitrary and drift apart. The wrist is a
//! two-degree-of-freedom joint: hand and forearm do not rotate about the
//! hand's long axis relative to each other. So the heading offset `delta`
//! between the two earth frames is the one that makes the axial angle of
//! `R_rel = R_forearm^T Rz(delta) R_hand` zero (after Laidig et al.'s
//! heading correction for 2-DoF joints). It is found by Newton's method at
//! each sample and followed slowly (time constant `heading_tau_s`),
//! weighted by how well the pose constrains it. Then `R_rel` is decomposed
//! into flexion and deviation (`contracts.md` section 3), flexion unwrapped.
//!
//! Quaternion algebra throughout, so there are no plane projections: no
//! cross-talk from deviation or pronation, no ±180 deg limit, no need for a
//! still start or a table calibration.

use crate::angles::{decompose, Unwrapper};
use crate::input::{SensorSeries, TwoSensorInput};
use crate::orientation::{OrientationEstimator, OrientationParams};
use crate::output::{AngleSample, AngleSeries};
use crate::vqf::{Vqf, VqfParams, STANDARD_GRAVITY_M_S2};
use alloc::vec::Vec;
use glam::DQuat;

/// Which per-sensor orientation estimator feeds the constraint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SensorEstimator {
    /// The project's first estimator ([`crate::orientation`]).
    Own(OrientationParams),
    /// VQF ([`crate::vqf`]), checked against the reference.
    Vqf(VqfParams),
}

/// VQF's settings for the MPU-9150: its gyroscope offsets reach several
/// deg/s, beyond the reference's 2 deg/s bias clip, which would keep rest
/// from ever being detected.
pub fn vqf_params_for_mpu9150() -> VqfParams {
    VqfParams {
        bias_clip_dps: 6.0,
        ..VqfParams::default()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstrainedParams {
    pub estimator: SensorEstimator,
    /// How fast the heading offset follows the constraint, s.
    pub heading_tau_s: f64,
}

impl Default for ConstrainedParams {
    fn default() -> Self {
        Self {
            estimator: SensorEstimator::Own(OrientationParams::default()),
            heading_tau_s: 1.0,
        }
    }
}

/// Orientations of one sensor's samples, by the chosen estimator.
fn orientations(
    series: &SensorSeries,
    estimator: &SensorEstimator,
    saturation_dps: f64,
) -> Vec<DQuat> {
    match estimator {
        SensorEstimator::Own(params) => own_orientations(series, params, saturation_dps),
        SensorEstimator::Vqf(params) => vqf_orientations(series, params),
    }
}

/// VQF at the series' median sampling time; each gyroscope step over its
/// own interval, so gaps and jitter integrate as they happened.
fn vqf_orientations(series: &SensorSeries, params: &VqfParams) -> Vec<DQuat> {
    let ts_s = median_interval_s(&series.timestamp_ms).unwrap_or(0.01);
    let mut vqf = Vqf::new(*params, ts_s);
    let mut previous_ms = None;
    (0..series.len())
        .map(|k| {
            let t = series.timestamp_ms[k] as f64;
            let dt_s = previous_ms.map_or(0.0, |p: f64| ((t - p) / 1000.0).clamp(0.0, 0.5));
            previous_ms = Some(t);
            let gyr = glam::DVec3::from_array(series.gyro_dps[k]) * (core::f64::consts::PI / 180.0);
            let acc = glam::DVec3::from_array(series.accel_g[k]) * STANDARD_GRAVITY_M_S2;
            vqf.update_gyr(gyr, dt_s);
            vqf.update_acc(acc);
            vqf.quat_6d()
        })
        .collect()
}

/// The median of positive sample intervals, s.
fn median_interval_s(timestamps_ms: &[i64]) -> Option<f64> {
    let mut intervals: Vec<i64> = timestamps_ms
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|&d| d > 0)
        .collect();
    if intervals.is_empty() {
        return None;
    }
    let mid = intervals.len() / 2;
    let (_, median, _) = intervals.select_nth_unstable(mid);
    Some(*median as f64 / 1000.0)
}

/// Orientations from the project's first estimator.
fn own_orientations(
    series: &SensorSeries,
    params: &OrientationParams,
    saturation_dps: f64,
) -> Vec<DQuat> {
    let mut estimator = OrientationEstimator::new(*params);
    let mut previous_ms = None;
    (0..series.len())
        .map(|k| {
            let t = series.timestamp_ms[k] as f64;
            let dt = previous_ms.map_or(0.0, |p| (t - p) / 1000.0);
            previous_ms = Some(t);
            estimator
                .update(series.gyro_dps[k], series.accel_g[k], dt, saturation_dps)
                .orientation
        })
        .collect()
}

/// The forearm's orientation at each hand time (slerp between the samples
/// that bracket it on the common time base; the ends hold).
fn forearm_at(times_ms: &[f64], forearm_ms: &[f64], forearm_q: &[DQuat]) -> Vec<DQuat> {
    let n = forearm_ms.len().min(forearm_q.len());
    let mut next = 0;
    times_ms
        .iter()
        .map(|&t| {
            while next < n && forearm_ms[next] < t {
                next += 1;
            }
            match next {
                0 => forearm_q[0],
                _ if next == n => forearm_q[n - 1],
                _ => {
                    let (a, b) = (forearm_ms[next - 1], forearm_ms[next]);
                    let f = if b > a { (t - a) / (b - a) } else { 1.0 };
                    forearm_q[next - 1].slerp(forearm_q[next], f)
                }
            }
        })
        .collect()
}

fn axial_deg(forearm: DQuat, hand: DQuat, delta: f64) -> f64 {
    decompose(forearm.inverse() * DQuat::from_rotation_z(delta) * hand).axial_deg
}

/// One Newton step towards zero axial angle; `None` where the pose does not constrain the heading.
fn heading_step(forearm: DQuat, hand: DQuat, delta: f64) -> Option<(f64, f64)> {
    let h = 1e-3;
    let a = axial_deg(forearm, hand, delta);
    let slope =
        (axial_deg(forearm, hand, delta + h) - axial_deg(forearm, hand, delta - h)) / (2.0 * h);
    // deg of axial per rad of heading: under ~5 (0.09 deg/deg) the heading is barely observable.
    if slope.abs() < 5.0 {
        return None;
    }
    Some((-(a / slope), (slope.abs() / 57.3).min(1.0)))
}

/// The whole method on a trial.
pub fn run(input: &TwoSensorInput, params: &ConstrainedParams) -> AngleSeries {
    if input.hand.is_empty() || input.forearm.is_empty() {
        return AngleSeries::default();
    }
    let saturation_dps = 32767.0 / input.scale.gyro_lsb_per_dps * 0.999;
    let hand_q = orientations(&input.hand, &params.estimator, saturation_dps);
    let forearm_q = orientations(&input.forearm, &params.estimator, saturation_dps);
    let forearm_q = forearm_at(
        &input.hand.aligned_ms,
        &input.forearm.aligned_ms,
        &forearm_q,
    );
    let mut delta = 0.0;
    for _ in 0..20 {
        if let Some((step, _)) = heading_step(forearm_q[0], hand_q[0], delta) {
            delta += step.clamp(-0.5, 0.5);
        }
    }
    let mut flexion = Unwrapper::default();
    let mut previous_ms = input.hand.timestamp_ms[0] as f64;
    let samples = input
        .hand_time_s()
        .enumerate()
        .map(|(k, time_s)| {
            let t = input.hand.timestamp_ms[k] as f64;
            let dt = (t - previous_ms).max(0.0) / 1000.0;
            previous_ms = t;
            if let Some((step, weight)) = heading_step(forearm_q[k], hand_q[k], delta) {
                let gain = weight * (1.0 - libm::exp(-dt / params.heading_tau_s));
                delta += (step * gain).clamp(-0.05, 0.05);
            }
            let angles =
                decompose(forearm_q[k].inverse() * DQuat::from_rotation_z(delta) * hand_q[k]);
            AngleSample {
                time_s,
                flexion_deg: flexion.unwrap(angles.flexion_deg),
                deviation_deg: angles.deviation_deg,
            }
        })
        .collect();
    AngleSeries {
        samples,
        quality: Vec::new(),
    }
}
