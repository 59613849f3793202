//! The MPU-9150 error model, from its product specification (the thesis's
//! table 4.1 and the datasheet's noise figures). [`ImuModel`] is the
//! configuration (the distribution units are drawn from); [`ImuUnit`] one
//! drawn unit's fixed errors; [`Imu`] the running state (bias drift,
//! low-pass filter) that turns what the sensor [`Felt`] into raw counts.
//!
//! Conventions: white noise is given as a density `N` (unit/sqrt(Hz)); at
//! the internal rate `fs` its samples have `sigma = N * sqrt(fs)`, so the
//! Allan deviation at `tau` is `N / sqrt(tau)`. The digital low-pass filter
//! is one first-order stage at the 1 kHz internal rate, with the -3 dB
//! bandwidth of the configured DLPF setting.

use crate::kinematics::Felt;
use crate::rng::SimRng;
use glam::{DMat3, DQuat, DVec3};
use jointlab_protocol::Scale;

/// The distribution of units, and the settings in use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuModel {
    /// Gyroscope rate noise density, deg/s/sqrt(Hz) (datasheet: 0.005).
    pub gyro_noise_dps_per_sqrt_hz: f64,
    /// Accelerometer noise density, g/sqrt(Hz) (datasheet: 400 ug/sqrt(Hz)).
    pub accel_noise_g_per_sqrt_hz: f64,
    /// Standard deviation of a unit's zero-rate offset, deg/s (datasheet limit ±20).
    pub gyro_offset_sigma_dps: f64,
    /// Standard deviation of a unit's accelerometer offset, g (datasheet limit ±80 mg x/y, ±150 mg z).
    pub accel_offset_sigma_g: f64,
    /// Standard deviation of the scale-factor error, fraction (datasheet limit ±3 %).
    pub scale_error_sigma: f64,
    /// Standard deviation of each cross-axis coupling, fraction (datasheet: ±2 %).
    pub cross_axis_sigma: f64,
    /// Standard deviation of the accelerometer's common gain error, every
    /// axis alike, fraction (real units: the two OpenAXES sensors read 4.5 %
    /// low in every pose).
    pub accel_gain_sigma: f64,
    /// Zero-rate offset random walk, deg/s/sqrt(s) (temperature and ageing drift).
    pub gyro_bias_walk_dps_per_sqrt_s: f64,
    /// DLPF bandwidth, Hz (the MPU's `DLPF_CFG = 3` is 44 Hz).
    pub dlpf_hz: f64,
    /// Counts per unit at the ranges in use; the i16 limits are the range.
    pub scale: Scale,
    /// Standard deviation of the magnetometer's hard-iron offset, uT.
    pub mag_hard_iron_sigma_ut: f64,
    /// Magnetometer noise, uT RMS per sample.
    pub mag_noise_ut: f64,
}

impl ImuModel {
    /// A typical unit: well inside the datasheet's limits.
    pub const TYPICAL: ImuModel = ImuModel {
        gyro_noise_dps_per_sqrt_hz: 0.005,
        accel_noise_g_per_sqrt_hz: 400e-6,
        gyro_offset_sigma_dps: 1.5,
        accel_offset_sigma_g: 0.02,
        scale_error_sigma: 0.01,
        cross_axis_sigma: 0.005,
        accel_gain_sigma: 0.02,
        gyro_bias_walk_dps_per_sqrt_s: 0.002,
        dlpf_hz: 44.0,
        scale: Scale::THESIS,
        mag_hard_iron_sigma_ut: 20.0,
        mag_noise_ut: 0.6,
    };

    /// A poor unit: at the datasheet's limits, and drifting.
    pub const POOR: ImuModel = ImuModel {
        gyro_noise_dps_per_sqrt_hz: 0.01,
        accel_noise_g_per_sqrt_hz: 600e-6,
        gyro_offset_sigma_dps: 8.0,
        accel_offset_sigma_g: 0.06,
        scale_error_sigma: 0.025,
        cross_axis_sigma: 0.015,
        accel_gain_sigma: 0.04,
        gyro_bias_walk_dps_per_sqrt_s: 0.01,
        dlpf_hz: 44.0,
        scale: Scale::THESIS,
        mag_hard_iron_sigma_ut: 60.0,
        mag_noise_ut: 1.0,
    };

    /// A perfect sensor but for quantisation (for physics tests).
    pub const IDEAL: ImuModel = ImuModel {
        gyro_noise_dps_per_sqrt_hz: 0.0,
        accel_noise_g_per_sqrt_hz: 0.0,
        gyro_offset_sigma_dps: 0.0,
        accel_offset_sigma_g: 0.0,
        scale_error_sigma: 0.0,
        cross_axis_sigma: 0.0,
        accel_gain_sigma: 0.0,
        gyro_bias_walk_dps_per_sqrt_s: 0.0,
        dlpf_hz: 1e9,
        scale: Scale::THESIS,
        mag_hard_iron_sigma_ut: 0.0,
        mag_noise_ut: 0.0,
    };
}

impl Default for ImuModel {
    fn default() -> Self {
        Self::TYPICAL
    }
}

/// One unit's fixed errors, drawn from an [`ImuModel`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuUnit {
    pub gyro_offset_dps: DVec3,
    pub accel_offset_g: DVec3,
    /// Scale and cross-axis errors: measured = matrix * true.
    pub gyro_matrix: DMat3,
    pub accel_matrix: DMat3,
    pub hard_iron_ut: DVec3,
}

impl ImuUnit {
    pub fn draw(model: &ImuModel, rng: &mut SimRng) -> Self {
        let matrix = |rng: &mut SimRng| {
            let mut m = DMat3::IDENTITY;
            for col in 0..3 {
                for row in 0..3 {
                    let sigma = if row == col {
                        model.scale_error_sigma
                    } else {
                        model.cross_axis_sigma
                    };
                    let value = m.col(col)[row] + sigma * rng.normal();
                    m.col_mut(col)[row] = value;
                }
            }
            m
        };
        let gyro_matrix = matrix(rng);
        let accel_matrix = matrix(rng);
        let gyro_offset_dps = rng.normal3(model.gyro_offset_sigma_dps);
        let accel_offset_g = rng.normal3(model.accel_offset_sigma_g);
        let hard_iron_ut = rng.normal3(model.mag_hard_iron_sigma_ut);
        // Drawn last, so that a unit's other errors are those of a model without it.
        let accel_gain = 1.0 + model.accel_gain_sigma * rng.normal();
        Self {
            gyro_offset_dps,
            accel_offset_g,
            gyro_matrix,
            accel_matrix: accel_gain * accel_matrix,
            hard_iron_ut,
        }
    }
}

/// Raw counts as the sensor reads them, plus whether any axis clipped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reading {
    pub accel: [i16; 3],
    pub gyro: [i16; 3],
    pub mag: [i16; 3],
    pub gyro_saturated: bool,
    pub accel_saturated: bool,
}

/// The Earth's field in the world frame, uT (mid-latitude: north is +x, down is -z).
pub const EARTH_FIELD_UT: DVec3 = DVec3::new(20.0, 0.0, -43.0);

/// A running sensor.
#[derive(Clone, Debug)]
pub struct Imu {
    model: ImuModel,
    unit: ImuUnit,
    rng: SimRng,
    /// The zero-rate offset's random-walk part, deg/s.
    bias_walk_dps: DVec3,
    /// Low-pass filter states (deg/s and g), after noise.
    gyro_filtered: DVec3,
    accel_filtered: DVec3,
    orientation: DQuat,
    primed: bool,
}

impl Imu {
    pub fn new(model: ImuModel, unit: ImuUnit, rng: SimRng) -> Self {
        Self {
            model,
            unit,
            rng,
            bias_walk_dps: DVec3::ZERO,
            gyro_filtered: DVec3::ZERO,
            accel_filtered: DVec3::ZERO,
            orientation: DQuat::IDENTITY,
            primed: false,
        }
    }

    pub fn unit(&self) -> &ImuUnit {
        &self.unit
    }

    pub fn model(&self) -> &ImuModel {
        &self.model
    }

    /// Advances the sensor's internal sampling by `dt_s` with what it felt.
    pub fn step(&mut self, felt: &Felt, dt_s: f64) {
        let fs = 1.0 / dt_s;
        let m = &self.model;
        self.bias_walk_dps += self
            .rng
            .normal3(m.gyro_bias_walk_dps_per_sqrt_s * dt_s.sqrt());
        let gyro = self.unit.gyro_matrix * felt.rate_dps
            + self.unit.gyro_offset_dps
            + self.bias_walk_dps
            + self.rng.normal3(m.gyro_noise_dps_per_sqrt_hz * fs.sqrt());
        let accel = self.unit.accel_matrix * felt.specific_force_g
            + self.unit.accel_offset_g
            + self.rng.normal3(m.accel_noise_g_per_sqrt_hz * fs.sqrt());
        let alpha = dlpf_alpha(m.dlpf_hz, dt_s);
        if self.primed {
            self.gyro_filtered += alpha * (gyro - self.gyro_filtered);
            self.accel_filtered += alpha * (accel - self.accel_filtered);
        } else {
            self.gyro_filtered = gyro;
            self.accel_filtered = accel;
            self.primed = true;
        }
        self.orientation = felt.orientation;
    }

    /// The current output registers, in counts.
    pub fn read(&mut self) -> Reading {
        let s = self.model.scale;
        let (gyro, gyro_saturated) = to_counts(self.gyro_filtered * s.gyro_lsb_per_dps);
        let (accel, accel_saturated) = to_counts(self.accel_filtered * s.acc_lsb_per_g);
        let field = self.orientation.inverse() * EARTH_FIELD_UT
            + self.unit.hard_iron_ut
            + self.rng.normal3(self.model.mag_noise_ut);
        let (mag, _) = to_counts(field / s.mag_ut_per_lsb);
        Reading {
            accel,
            gyro,
            mag,
            gyro_saturated,
            accel_saturated,
        }
    }
}

/// The first-order IIR coefficient with a -3 dB point at `cutoff_hz`.
pub fn dlpf_alpha(cutoff_hz: f64, dt_s: f64) -> f64 {
    let rc = 1.0 / (std::f64::consts::TAU * cutoff_hz);
    dt_s / (rc + dt_s)
}

/// The RMS a white noise of `density` has after the DLPF, at internal step `dt_s`.
pub fn filtered_noise_rms(density: f64, cutoff_hz: f64, dt_s: f64) -> f64 {
    let alpha = dlpf_alpha(cutoff_hz, dt_s);
    density / dt_s.sqrt() * (alpha / (2.0 - alpha)).sqrt()
}

fn to_counts(value: DVec3) -> ([i16; 3], bool) {
    let mut clipped = false;
    let counts = value.to_array().map(|v| {
        let rounded = v.round();
        if rounded >= f64::from(i16::MAX) || rounded <= f64::from(i16::MIN) {
            clipped = true;
        }
        rounded.clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16
    });
    (counts, clipped)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn still(orientation: DQuat) -> Felt {
        Felt {
            specific_force_g: orientation.inverse() * DVec3::Z,
            rate_dps: DVec3::ZERO,
            orientation,
        }
    }

    fn record_rest(model: ImuModel, seconds: f64) -> Vec<[f64; 3]> {
        let mut rng = SimRng::new(7, 1);
        let unit = ImuUnit::draw(&model, &mut rng);
        let mut imu = Imu::new(model, unit, SimRng::new(7, 2));
        let felt = still(DQuat::IDENTITY);
        let mut out = Vec::new();
        for k in 0..(seconds * 1000.0) as usize {
            imu.step(&felt, 1e-3);
            if k % 10 == 9 {
                let r = imu.read();
                out.push(r.gyro.map(|c| f64::from(c) / model.scale.gyro_lsb_per_dps));
            }
        }
        out
    }

    /// Overlapping Allan deviation (the low-variance estimator).
    fn allan_deviation(samples: &[f64], dt_s: f64, tau_s: f64) -> f64 {
        let m = (tau_s / dt_s).round() as usize;
        let mut prefix = vec![0.0];
        for x in samples {
            prefix.push(prefix.last().unwrap() + x);
        }
        let mean = |i: usize| (prefix[i + m] - prefix[i]) / m as f64;
        let n = samples.len() - 2 * m;
        let sum: f64 = (0..n).map(|i| (mean(i + m) - mean(i)).powi(2)).sum();
        (sum / (2.0 * n as f64)).sqrt()
    }

    #[test]
    fn rest_noise_rms_and_allan_deviation_match_the_model() {
        // No drift, no offsets: noise only, and a scale that makes counts fine.
        let model = ImuModel {
            gyro_bias_walk_dps_per_sqrt_s: 0.0,
            gyro_offset_sigma_dps: 0.0,
            scale_error_sigma: 0.0,
            cross_axis_sigma: 0.0,
            gyro_noise_dps_per_sqrt_hz: 0.05,
            scale: Scale {
                gyro_lsb_per_dps: 1000.0,
                ..Scale::THESIS
            },
            // At 20 Hz the filter's noise bandwidth (31 Hz) is below the
            // 50 Hz Nyquist of the 100 Hz output, so nothing aliases and the
            // Allan deviation is the density's. (At 44 Hz, aliasing raises
            // the effective density at 100 Hz output by about 10 %.)
            dlpf_hz: 20.0,
            ..ImuModel::TYPICAL
        };
        let samples = record_rest(model, 2000.0);
        let x: Vec<f64> = samples.iter().map(|s| s[0]).collect();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let rms = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64).sqrt();
        let expected_rms = filtered_noise_rms(0.05, 20.0, 1e-3);
        assert!(
            (rms / expected_rms - 1.0).abs() < 0.10,
            "rms {rms} vs {expected_rms}"
        );
        for tau in [1.0, 4.0] {
            let adev = allan_deviation(&x, 0.01, tau);
            let expected = 0.05 / f64::sqrt(tau);
            assert!(
                (adev / expected - 1.0).abs() < 0.10,
                "tau {tau}: {adev} vs {expected}"
            );
        }
    }

    #[test]
    fn bias_drift_grows_as_configured() {
        // Random walk: after T seconds the offset has spread sigma = q * sqrt(T).
        let model = ImuModel {
            gyro_noise_dps_per_sqrt_hz: 0.0,
            gyro_offset_sigma_dps: 0.0,
            gyro_bias_walk_dps_per_sqrt_s: 0.05,
            scale: Scale {
                gyro_lsb_per_dps: 1000.0,
                ..Scale::THESIS
            },
            scale_error_sigma: 0.0,
            cross_axis_sigma: 0.0,
            ..ImuModel::TYPICAL
        };
        let mut spread = Vec::new();
        for seed in 0..60 {
            let mut imu = Imu::new(
                model,
                ImuUnit::draw(&model, &mut SimRng::new(seed, 1)),
                SimRng::new(seed, 2),
            );
            for _ in 0..100_000 {
                imu.step(&still(DQuat::IDENTITY), 1e-3);
            }
            spread.extend(imu.read().gyro.map(|c| f64::from(c) / 1000.0));
        }
        let sigma = (spread.iter().map(|v| v * v).sum::<f64>() / spread.len() as f64).sqrt();
        let expected = 0.05 * 100f64.sqrt();
        assert!(
            (sigma / expected - 1.0).abs() < 0.2,
            "{sigma} vs {expected}"
        );
    }

    #[test]
    fn the_accelerometer_gain_is_drawn_last_with_its_spread() {
        let model = ImuModel {
            scale_error_sigma: 0.0,
            cross_axis_sigma: 0.0,
            accel_gain_sigma: 0.04,
            ..ImuModel::TYPICAL
        };
        let without = ImuModel {
            accel_gain_sigma: 0.0,
            ..model
        };
        let gains: Vec<f64> = (0..2000)
            .map(|k| {
                let unit = ImuUnit::draw(&model, &mut SimRng::new(k, 1));
                let plain = ImuUnit::draw(&without, &mut SimRng::new(k, 1));
                // The other errors are those of the model without a gain.
                assert_eq!(unit.gyro_offset_dps, plain.gyro_offset_dps);
                assert_eq!(unit.accel_offset_g, plain.accel_offset_g);
                assert_eq!(unit.gyro_matrix, plain.gyro_matrix);
                assert_eq!(plain.accel_matrix, DMat3::IDENTITY);
                // Every axis alike: the matrix is the gain times identity.
                let gain = unit.accel_matrix.x_axis.x;
                assert!((unit.accel_matrix - DMat3::IDENTITY * gain)
                    .to_cols_array()
                    .iter()
                    .all(|v| v.abs() < 1e-15));
                gain
            })
            .collect();
        let mean = gains.iter().sum::<f64>() / gains.len() as f64;
        let sd =
            (gains.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / gains.len() as f64).sqrt();
        assert!((mean - 1.0).abs() < 0.004, "mean gain {mean}");
        assert!((sd - 0.04).abs() < 0.004, "gain spread {sd}");
    }

    #[test]
    fn clipping_is_flagged_at_the_range() {
        let model = ImuModel::IDEAL;
        let mut imu = Imu::new(
            model,
            ImuUnit::draw(&model, &mut SimRng::new(1, 1)),
            SimRng::new(1, 2),
        );
        let fast = Felt {
            specific_force_g: DVec3::Z,
            rate_dps: DVec3::new(0.0, 400.0, 0.0),
            orientation: DQuat::IDENTITY,
        };
        imu.step(&fast, 1e-3);
        let r = imu.read();
        assert_eq!(r.gyro[1], i16::MAX);
        assert!(r.gyro_saturated);
        assert_eq!(r.accel[2], 16384);
        assert!(!r.accel_saturated);
    }
}
