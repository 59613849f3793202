//! The guided calibrations: what each one measures from a short still
//! recording, and how the result corrects later trials.
//!
//! - **six-face** (one sensor, each face up in turn, a few seconds each):
//!   accelerometer offset and scale per axis, gyroscope bias;
//! - **table** (both sensors flat on a table): the thesis's `E_table`, the
//!   flexion a method reads when the true angle is zero;
//! - **zero position** (the wrist held where the clinician defines zero):
//!   what is left after the table offset, the thesis's `E_placement`.

use crate::input::{SensorSeries, TwoSensorInput};
use crate::method::{Calibration, Method, RunOptions};
use alloc::vec::Vec;
use core::fmt;
use core::ops::Range;

/// A window is still when each gyroscope axis varies less than this, deg/s (sd).
const STILL_GYRO_SD_DPS: f64 = 1.0;
/// ... and each accelerometer axis less than this, g (sd).
const STILL_ACCEL_SD_G: f64 = 0.02;
/// Stillness is judged on windows of this many samples (0.5 s at 100 Hz).
const WINDOW: usize = 50;
/// A face must be held this long to count, samples (3 s at 100 Hz).
const FACE_SAMPLES: usize = 300;
/// The methods settle over the first 4 s; offsets are read after.
const SETTLE_S: f64 = 4.0;

/// One sensor's corrections: `accel = (raw - offset) / scale`, `gyro = raw - bias`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorCalibration {
    pub accel_offset_g: [f64; 3],
    /// Measured g per true g, per axis (1 for a perfect unit).
    pub accel_scale: [f64; 3],
    pub gyro_bias_dps: [f64; 3],
}

impl Default for SensorCalibration {
    fn default() -> Self {
        Self {
            accel_offset_g: [0.0; 3],
            accel_scale: [1.0; 3],
            gyro_bias_dps: [0.0; 3],
        }
    }
}

impl SensorCalibration {
    /// Corrects a sensor's samples in place.
    pub fn apply(&self, series: &mut SensorSeries) {
        series.calibrate(self);
    }

    /// One specific force corrected, g.
    pub fn accel_g(&self, mut a: [f64; 3]) -> [f64; 3] {
        for ((v, offset), scale) in a.iter_mut().zip(self.accel_offset_g).zip(self.accel_scale) {
            *v = (*v - offset) / scale;
        }
        a
    }

    /// One angular rate corrected, deg/s.
    pub fn gyro_dps(&self, mut g: [f64; 3]) -> [f64; 3] {
        for (v, bias) in g.iter_mut().zip(self.gyro_bias_dps) {
            *v -= bias;
        }
        g
    }
}

/// Why a calibration recording does not give a result.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CalibrationError {
    /// No still stretch long enough.
    NotStill,
    /// Six-face: these faces were never held still (`+x`, `-z`, ...).
    MissingFaces(Vec<&'static str>),
    /// Table or zero: the pair has too little data after the settling time.
    TooShort,
}

impl fmt::Display for CalibrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CalibrationError::NotStill => write!(
                f,
                "the sensors were never still for long enough: hold still and try again"
            ),
            CalibrationError::MissingFaces(faces) => {
                write!(f, "these faces were not held up and still for 3 s: ")?;
                for (k, face) in faces.iter().enumerate() {
                    write!(f, "{}{face}", if k > 0 { ", " } else { "" })?;
                }
                Ok(())
            }
            CalibrationError::TooShort => write!(
                f,
                "the recording is too short: hold the pose for at least 8 s"
            ),
        }
    }
}

fn sd(values: impl Iterator<Item = f64> + Clone) -> f64 {
    let n = values.clone().count() as f64;
    let mean = values.clone().sum::<f64>() / n;
    libm::sqrt(values.map(|v| (v - mean) * (v - mean)).sum::<f64>() / n)
}

/// The still stretches of a sensor (runs of still windows), at least `min_samples` long.
pub fn still_stretches(series: &SensorSeries, min_samples: usize) -> Vec<Range<usize>> {
    let n = series.len();
    let mut out: Vec<Range<usize>> = Vec::new();
    let mut start = 0;
    while start + WINDOW <= n {
        let window = start..start + WINDOW;
        let still = (0..3).all(|k| {
            sd(window.clone().map(|j| series.gyro_dps(j)[k])) < STILL_GYRO_SD_DPS
                && sd(window.clone().map(|j| series.accel_g(j)[k])) < STILL_ACCEL_SD_G
        });
        if still {
            match out.last_mut() {
                Some(last) if last.end == window.start => last.end = window.end,
                _ => out.push(window),
            }
        }
        start += WINDOW;
    }
    out.retain(|r| r.len() >= min_samples);
    out
}

fn mean3(rows: impl ExactSizeIterator<Item = [f64; 3]>) -> [f64; 3] {
    let n = rows.len() as f64;
    let mut m = [0.0; 3];
    for r in rows {
        for k in 0..3 {
            m[k] += r[k] / n;
        }
    }
    m
}

/// Six-face calibration of one sensor: each axis held up and down. An
/// axis's offset is the mean of its up and down readings, its scale half
/// their difference (cross-axis terms cancel: the other axes read zero
/// gravity then). The gyroscope bias is its mean over every still face.
pub fn six_face(series: &SensorSeries) -> Result<SensorCalibration, CalibrationError> {
    let stretches = still_stretches(series, FACE_SAMPLES);
    if stretches.is_empty() {
        return Err(CalibrationError::NotStill);
    }
    // Each face: its mean accel and gyro, with 0.5 s trimmed at both ends.
    let faces: Vec<([f64; 3], [f64; 3], usize)> = stretches
        .iter()
        .map(|r| {
            let trimmed = r.start + WINDOW..r.end - WINDOW;
            (
                mean3(trimmed.clone().map(|j| series.accel_g(j))),
                mean3(trimmed.clone().map(|j| series.gyro_dps(j))),
                trimmed.len(),
            )
        })
        .collect();
    const NAMES: [[&str; 2]; 3] = [["+x", "-x"], ["+y", "-y"], ["+z", "-z"]];
    let mut calibration = SensorCalibration::default();
    let mut missing = Vec::new();
    for (k, names) in NAMES.iter().enumerate() {
        // The face where axis k reads most positive, and most negative.
        let up = faces
            .iter()
            .filter(|f| f.0[k] > 0.8)
            .map(|f| f.0[k])
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))));
        let down = faces
            .iter()
            .filter(|f| f.0[k] < -0.8)
            .map(|f| f.0[k])
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.min(v))));
        match (up, down) {
            (Some(up), Some(down)) => {
                calibration.accel_offset_g[k] = (up + down) / 2.0;
                calibration.accel_scale[k] = (up - down) / 2.0;
            }
            _ => {
                if up.is_none() {
                    missing.push(names[0]);
                }
                if down.is_none() {
                    missing.push(names[1]);
                }
            }
        }
    }
    if !missing.is_empty() {
        return Err(CalibrationError::MissingFaces(missing));
    }
    let total: usize = faces.iter().map(|f| f.2).sum();
    for k in 0..3 {
        calibration.gyro_bias_dps[k] =
            faces.iter().map(|f| f.1[k] * f.2 as f64).sum::<f64>() / total as f64;
    }
    Ok(calibration)
}

/// The flexion `method` reads, on average, over a still pose after the
/// settling time, with `calibration` applied: the table offset (pass no
/// calibration) or the zero offset (pass the table offset).
pub fn still_offset(
    input: &TwoSensorInput,
    method: Method,
    calibration: &Calibration,
) -> Result<f64, CalibrationError> {
    let options = RunOptions {
        calibration: *calibration,
        ..RunOptions::default()
    };
    let series = method.run(input, &options);
    let settled: Vec<f64> = series
        .samples
        .iter()
        .filter(|s| s.time_s > SETTLE_S)
        .map(|s| s.flexion_deg)
        .collect();
    if settled.len() < 300 {
        return Err(CalibrationError::TooShort);
    }
    let hand_still: usize = still_stretches(&input.hand, 100)
        .iter()
        .map(|r| r.len())
        .sum();
    if hand_still * 2 < input.hand.len() {
        return Err(CalibrationError::NotStill);
    }
    Ok(settled.iter().sum::<f64>() / settled.len() as f64)
}
