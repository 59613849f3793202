//! One sensor's samples: kept as the sensor sent them (or in units, when
//! built sample by sample), read in g, deg/s and ms on the common time base.

use crate::calibration::SensorCalibration;
use alloc::vec::Vec;
use jointlab_protocol::{ClockFit, Scale, SensorId};

/// One sensor's samples in arrival order, read in physical units.
///
/// A series built from a recording keeps each sample as it came (its
/// counts, 20 bytes) and converts it when read; one built sample by
/// sample ([`SensorSeries::push`]) keeps the units given.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SensorSeries {
    pub id: Option<SensorId>,
    /// The sensor's own counter, unwrapped, ms.
    pub timestamp_ms: Vec<i64>,
    clock: Clock,
    values: Values,
    /// The own times (unwrapped, ms) of the packets the sensor's firmware
    /// flagged as an IMU error ([`jointlab_protocol::Status::IMU_ERROR`]):
    /// left out of the series, since their values repeat the last good read.
    pub imu_error_ms: Vec<i64>,
}

/// How a series' own times map onto the common time base.
#[derive(Clone, Debug, PartialEq)]
enum Clock {
    /// The clock fit of the recording.
    Fit(ClockFit),
    /// Each sample's time given.
    Times(Vec<f64>),
}

impl Default for Clock {
    fn default() -> Self {
        Clock::Times(Vec::new())
    }
}

/// A series' samples.
#[derive(Clone, Debug, PartialEq)]
enum Values {
    /// As the sensor sent them: accelerometer then gyroscope counts,
    /// converted by the scale and then corrected by the calibration.
    Counts {
        counts: Vec<[i16; 6]>,
        scale: Scale,
        calibration: Option<SensorCalibration>,
    },
    /// In units: g and deg/s.
    Units {
        accel_g: Vec<[f64; 3]>,
        gyro_dps: Vec<[f64; 3]>,
    },
}

impl Default for Values {
    fn default() -> Self {
        Values::Units {
            accel_g: Vec::new(),
            gyro_dps: Vec::new(),
        }
    }
}

/// One sample as a streaming method takes it, in units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StreamSample {
    /// The sensor's own counter, unwrapped, ms (for the integration's time steps).
    pub own_ms: f64,
    /// The same instant on the common time base, ms (for pairing the sensors).
    pub aligned_ms: f64,
    /// Specific force, g.
    pub accel_g: [f64; 3],
    /// Angular rate, deg/s.
    pub gyro_dps: [f64; 3],
}

impl SensorSeries {
    /// An empty series of counts, its times on the sensor's own clock.
    pub(super) fn of_counts(id: SensorId) -> Self {
        SensorSeries {
            id: Some(id),
            timestamp_ms: Vec::new(),
            clock: Clock::Fit(ClockFit::first_sample(0.0)),
            values: Values::Counts {
                counts: Vec::new(),
                scale: Scale::default(),
                calibration: None,
            },
            imu_error_ms: Vec::new(),
        }
    }

    /// Appends a sample as the sensor sent it: own time (ms, unwrapped),
    /// accelerometer and gyroscope counts. Only a series of counts takes them.
    pub(super) fn push_counts(&mut self, own_ms: i64, accel: [i16; 3], gyro: [i16; 3]) {
        let Values::Counts { counts, .. } = &mut self.values else {
            panic!("a series in units takes no counts");
        };
        let ([ax, ay, az], [gx, gy, gz]) = (accel, gyro);
        self.timestamp_ms.push(own_ms);
        counts.push([ax, ay, az, gx, gy, gz]);
    }

    /// Ends a series of counts: read in `scale`, timed by `clock`.
    pub(super) fn finish_counts(&mut self, scale: Scale, clock: ClockFit) {
        self.clock = Clock::Fit(clock);
        if let Values::Counts {
            scale: of, counts, ..
        } = &mut self.values
        {
            *of = scale;
            counts.shrink_to_fit();
        }
        self.timestamp_ms.shrink_to_fit();
    }

    /// Appends a sample in units: own time (ms), time on the common base
    /// (ms), specific force (g), angular rate (deg/s). A series built
    /// from counts takes no units.
    pub fn push(&mut self, own_ms: i64, aligned_ms: f64, accel_g: [f64; 3], gyro_dps: [f64; 3]) {
        let Values::Units {
            accel_g: accels,
            gyro_dps: gyros,
        } = &mut self.values
        else {
            panic!("a series of counts takes no samples in units");
        };
        let Clock::Times(times) = &mut self.clock else {
            panic!("a series timed by a clock fit takes no times");
        };
        self.timestamp_ms.push(own_ms);
        times.push(aligned_ms);
        accels.push(accel_g);
        gyros.push(gyro_dps);
    }

    /// Corrects every sample by a unit's calibration, applied after the
    /// ones already applied.
    pub fn calibrate(&mut self, with: &SensorCalibration) {
        match &mut self.values {
            Values::Counts {
                calibration: calibration @ None,
                ..
            } => *calibration = Some(*with),
            Values::Counts { .. } => {
                // A second calibration: the samples are taken to units first.
                self.values = Values::Units {
                    accel_g: (0..self.len()).map(|k| self.accel_g(k)).collect(),
                    gyro_dps: (0..self.len()).map(|k| self.gyro_dps(k)).collect(),
                };
                self.calibrate(with);
            }
            Values::Units { accel_g, gyro_dps } => {
                accel_g.iter_mut().for_each(|a| *a = with.accel_g(*a));
                gyro_dps.iter_mut().for_each(|g| *g = with.gyro_dps(*g));
            }
        }
    }

    /// Sample `k`'s specific force, g.
    pub fn accel_g(&self, k: usize) -> [f64; 3] {
        match &self.values {
            Values::Counts {
                counts,
                scale,
                calibration,
            } => {
                let [x, y, z, ..] = counts[k];
                let a = scale.accel_g([x, y, z]);
                calibration.map_or(a, |c| c.accel_g(a))
            }
            Values::Units { accel_g, .. } => accel_g[k],
        }
    }

    /// Sample `k`'s angular rate, deg/s.
    pub fn gyro_dps(&self, k: usize) -> [f64; 3] {
        match &self.values {
            Values::Counts {
                counts,
                scale,
                calibration,
            } => {
                let [.., x, y, z] = counts[k];
                let g = scale.gyro_dps([x, y, z]);
                calibration.map_or(g, |c| c.gyro_dps(g))
            }
            Values::Units { gyro_dps, .. } => gyro_dps[k],
        }
    }

    /// Sample `k`'s instant on the common time base, ms.
    pub fn aligned_ms(&self, k: usize) -> f64 {
        match &self.clock {
            Clock::Fit(fit) => fit.to_host_ms(self.timestamp_ms[k] as f64),
            Clock::Times(times) => times[k],
        }
    }

    /// Every sample's specific force, g, in order.
    pub fn accels(&self) -> impl ExactSizeIterator<Item = [f64; 3]> + '_ {
        (0..self.len()).map(|k| self.accel_g(k))
    }

    /// Every sample's angular rate, deg/s, in order.
    pub fn gyros(&self) -> impl ExactSizeIterator<Item = [f64; 3]> + '_ {
        (0..self.len()).map(|k| self.gyro_dps(k))
    }

    /// Every sample's instant on the common time base, ms, in order.
    pub fn aligned(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        (0..self.len()).map(|k| self.aligned_ms(k))
    }

    /// Sample `k` as a streaming method takes it.
    pub fn stream_sample(&self, k: usize) -> StreamSample {
        StreamSample {
            own_ms: self.timestamp_ms[k] as f64,
            aligned_ms: self.aligned_ms(k),
            accel_g: self.accel_g(k),
            gyro_dps: self.gyro_dps(k),
        }
    }

    pub fn len(&self) -> usize {
        self.timestamp_ms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.timestamp_ms.is_empty()
    }
}
