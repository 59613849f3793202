//! A recording's two sensor streams, ready for a method: roles assigned,
//! timestamps unwrapped, counts converted to g and deg/s, and both clocks
//! mapped onto one time base (the protocol crate's [`ClockFit`]: host times
//! when every row has one, else both streams aligned on their first samples).

use crate::calibration::SensorCalibration;
use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;
use jointlab_protocol::clock::ClockFitter;
use jointlab_protocol::recording::{key, Metadata, Recording, Row};
use jointlab_protocol::{ClockFit, Scale, SensorId, StreamStats, StreamTracker};

/// Where a sensor of the pair is worn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    Hand,
    Forearm,
}

impl Role {
    /// The word the formats and the messages use: `hand`, `forearm`.
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Hand => key::HAND,
            Role::Forearm => key::FOREARM,
        }
    }
}

impl fmt::Display for Role {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Which sensor is on the hand and which on the forearm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Roles {
    pub hand: SensorId,
    pub forearm: SensorId,
}

/// Why a recording cannot feed a two-sensor method.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InputError {
    /// Fewer than two sensors have data.
    TooFewSensors { found: Vec<SensorId> },
    /// More than two sensors and no roles given.
    AmbiguousRoles { found: Vec<SensorId> },
    /// A role names a sensor with no data in the recording.
    NoDataFor { role: Role, id: SensorId },
    /// Hand and forearm are the same sensor.
    SameSensor(SensorId),
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let list = |ids: &[SensorId]| {
            let mut s = String::new();
            for (k, id) in ids.iter().enumerate() {
                if k > 0 {
                    s.push_str(", ");
                }
                let _ = fmt::Write::write_fmt(&mut s, format_args!("{id}"));
            }
            s
        };
        match self {
            InputError::TooFewSensors { found } if found.is_empty() => write!(f, "no sensor data"),
            InputError::TooFewSensors { found } => write!(f, "two sensors are needed, found only {}", list(found)),
            InputError::AmbiguousRoles { found } => write!(
                f,
                "{} sensors ({}): say which is the hand and which the forearm (metadata hand=/forearm= or --hand/--forearm)",
                found.len(),
                list(found)
            ),
            InputError::NoDataFor { role, id } => write!(f, "the {role} sensor {id} has no data in this recording"),
            InputError::SameSensor(id) => write!(f, "hand and forearm are both sensor {id}"),
        }
    }
}

impl Roles {
    /// Explicit choices first, then the recording's `hand=`/`forearm=`
    /// metadata, then the contract's rule: with exactly two sensors, the
    /// lower id is the hand.
    pub fn resolve(
        recording: &Recording,
        hand: Option<SensorId>,
        forearm: Option<SensorId>,
    ) -> Result<Roles, InputError> {
        Self::resolve_among(recording.sensor_ids(), &recording.metadata, hand, forearm)
    }

    /// The same, from the recording's sensor ids (`found`, ascending) and
    /// its metadata.
    pub fn resolve_among(
        found: Vec<SensorId>,
        metadata: &Metadata,
        hand: Option<SensorId>,
        forearm: Option<SensorId>,
    ) -> Result<Roles, InputError> {
        let hand = hand.or(metadata.hand());
        let forearm = forearm.or(metadata.forearm());
        let other = |id: SensorId| found.iter().copied().find(|&x| x != id);
        let roles = match (hand, forearm) {
            (Some(hand), Some(forearm)) => Roles { hand, forearm },
            _ if found.len() < 2 => return Err(InputError::TooFewSensors { found }),
            (Some(hand), None) if found.len() == 2 => Roles {
                hand,
                forearm: other(hand).unwrap_or(hand),
            },
            (None, Some(forearm)) if found.len() == 2 => Roles {
                hand: other(forearm).unwrap_or(forearm),
                forearm,
            },
            (None, None) if found.len() == 2 => Roles {
                hand: found[0],
                forearm: found[1],
            },
            _ => return Err(InputError::AmbiguousRoles { found }),
        };
        if roles.hand == roles.forearm {
            return Err(InputError::SameSensor(roles.hand));
        }
        for (role, id) in roles.pairs() {
            if !found.contains(&id) {
                return Err(InputError::NoDataFor { role, id });
            }
        }
        Ok(roles)
    }

    /// Each role with its sensor, the hand first.
    pub fn pairs(&self) -> [(Role, SensorId); 2] {
        [(Role::Hand, self.hand), (Role::Forearm, self.forearm)]
    }

    /// The role of sensor `id` (`None`: not in the pair).
    pub fn role_of(&self, id: SensorId) -> Option<Role> {
        self.pairs()
            .into_iter()
            .find_map(|(role, of)| (of == id).then_some(role))
    }
}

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
    fn of_counts(id: SensorId) -> Self {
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

/// Both streams of a trial.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TwoSensorInput {
    pub hand: SensorSeries,
    pub forearm: SensorSeries,
    /// The scales the counts were converted with.
    pub scale: Scale,
}

impl TwoSensorInput {
    /// Extracts, converts and aligns the two sensors of a recording. A
    /// packet its sensor flagged as an IMU error is left out (its time kept
    /// in [`SensorSeries::imu_error_ms`]): its values are not a measurement.
    pub fn from_recording(recording: &Recording, roles: Roles) -> TwoSensorInput {
        let mut builder = InputBuilder::default();
        recording.rows.iter().for_each(|row| builder.push(row));
        builder.into_input(recording.metadata.scale(), roles)
    }

    /// The contract's output time of each hand sample: its own unwrapped
    /// timestamp, seconds since the first hand sample.
    pub fn hand_time_s(&self) -> impl Iterator<Item = f64> + '_ {
        let first = self.hand.timestamp_ms.first().copied().unwrap_or(0);
        self.hand
            .timestamp_ms
            .iter()
            .map(move |&t| (t - first) as f64 / 1000.0)
    }
}

/// Every sensor's series of a recording, built row by row as the file is
/// read, so the rows need not be kept ([`TwoSensorInput::from_recording`]
/// is this over a recording in memory).
#[derive(Clone, Debug)]
pub struct InputBuilder {
    /// In order of first appearance.
    sensors: Vec<SensorBuild>,
    /// Every row so far has a host time.
    all_host: bool,
}

impl Default for InputBuilder {
    fn default() -> Self {
        Self {
            sensors: Vec::new(),
            all_host: true,
        }
    }
}

#[derive(Clone, Debug)]
struct SensorBuild {
    tracker: StreamTracker,
    clock: ClockFitter,
    series: SensorSeries,
}

impl InputBuilder {
    pub fn push(&mut self, row: &Row) {
        let id = row.packet.id;
        let index = match self.sensors.iter().position(|s| s.series.id == Some(id)) {
            Some(index) => index,
            None => {
                self.sensors.push(SensorBuild {
                    tracker: StreamTracker::new(),
                    clock: ClockFitter::default(),
                    series: SensorSeries::of_counts(id),
                });
                self.sensors.len() - 1
            }
        };
        self.all_host &= row.host_ms.is_some();
        let sensor = &mut self.sensors[index];
        let tracked = sensor.tracker.push(
            row.packet.timestamp_ms,
            row.packet.status.as_ref(),
            row.host_ms,
        );
        if let Some(host) = row.host_ms {
            sensor.clock.push(tracked.time_ms as f64, host);
        }
        let imu_error = row
            .packet
            .status
            .is_some_and(|st| st.flags & jointlab_protocol::Status::IMU_ERROR != 0);
        let series = &mut sensor.series;
        if imu_error {
            series.imu_error_ms.push(tracked.time_ms);
            return;
        }
        series.timestamp_ms.push(tracked.time_ms);
        if let Values::Counts { counts, .. } = &mut series.values {
            let ([ax, ay, az], [gx, gy, gz]) = (row.packet.accel, row.packet.gyro);
            counts.push([ax, ay, az, gx, gy, gz]);
        }
    }

    /// The distinct sensor ids so far, in ascending order.
    pub fn sensor_ids(&self) -> Vec<SensorId> {
        let mut ids: Vec<SensorId> = self.sensors.iter().filter_map(|s| s.series.id).collect();
        ids.sort_unstable();
        ids
    }

    /// Each sensor's stream statistics, in ascending id order (what
    /// [`jointlab_protocol::summary::sensor_stats`] gives of the rows).
    pub fn stats(&self) -> Vec<(SensorId, StreamStats)> {
        let mut stats: Vec<(SensorId, StreamStats)> = self
            .sensors
            .iter()
            .filter_map(|s| Some((s.series.id?, s.tracker.stats())))
            .collect();
        stats.sort_by_key(|(id, _)| *id);
        stats
    }

    /// The roles' two series, counts read in `scale`, times on the host's
    /// clock when every row had a host time, else each on its own from its
    /// first sample. A role with no rows gets an empty series.
    pub fn into_input(mut self, scale: Scale, roles: Roles) -> TwoSensorInput {
        let all_host = self.all_host;
        let mut take = |id: SensorId| {
            let Some(index) = self.sensors.iter().position(|s| s.series.id == Some(id)) else {
                return SensorSeries {
                    id: Some(id),
                    ..SensorSeries::of_counts(id)
                };
            };
            let SensorBuild {
                clock, mut series, ..
            } = self.sensors.swap_remove(index);
            let fit = match (all_host, clock.fit()) {
                (true, Some(fit)) => fit,
                _ => {
                    ClockFit::first_sample(series.timestamp_ms.first().copied().unwrap_or(0) as f64)
                }
            };
            series.clock = Clock::Fit(fit);
            if let Values::Counts {
                scale: of, counts, ..
            } = &mut series.values
            {
                *of = scale;
                counts.shrink_to_fit();
            }
            series.timestamp_ms.shrink_to_fit();
            series
        };
        TwoSensorInput {
            hand: take(roles.hand),
            forearm: take(roles.forearm),
            scale,
        }
    }
}
