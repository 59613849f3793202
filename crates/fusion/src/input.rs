//! A recording's two sensor streams, ready for a method: roles assigned,
//! timestamps unwrapped, counts converted to g and deg/s, and both clocks
//! mapped onto one time base (the protocol crate's [`ClockFit`]: host times
//! when every row has one, else both streams aligned on their first samples).

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;
use jointlab_protocol::recording::{key, Recording};
use jointlab_protocol::{ClockFit, Scale, SensorId, StreamTracker};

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
        let found = recording.sensor_ids();
        let hand = hand.or(recording.metadata.hand());
        let forearm = forearm.or(recording.metadata.forearm());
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

/// One sensor's samples in arrival order, in physical units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SensorSeries {
    pub id: Option<SensorId>,
    /// The sensor's own counter, unwrapped, ms.
    pub timestamp_ms: Vec<i64>,
    /// The same instants on the common time base, ms.
    pub aligned_ms: Vec<f64>,
    /// Specific force, g.
    pub accel_g: Vec<[f64; 3]>,
    /// Angular rate, deg/s.
    pub gyro_dps: Vec<[f64; 3]>,
    /// The own times (unwrapped, ms) of the packets the sensor's firmware
    /// flagged as an IMU error ([`jointlab_protocol::Status::IMU_ERROR`]):
    /// left out of the series, since their values repeat the last good read.
    pub imu_error_ms: Vec<i64>,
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
    /// Sample `k` as a streaming method takes it.
    pub fn stream_sample(&self, k: usize) -> StreamSample {
        StreamSample {
            own_ms: self.timestamp_ms[k] as f64,
            aligned_ms: self.aligned_ms[k],
            accel_g: self.accel_g[k],
            gyro_dps: self.gyro_dps[k],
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
        let scale = recording.metadata.scale();
        let all_host = recording.rows.iter().all(|r| r.host_ms.is_some());
        let series = |id: SensorId| {
            let mut tracker = StreamTracker::new();
            // Sized once: a grown vector holds up to twice what it needs.
            let n = recording.rows.iter().filter(|r| r.packet.id == id).count();
            let mut s = SensorSeries {
                id: Some(id),
                timestamp_ms: Vec::with_capacity(n),
                accel_g: Vec::with_capacity(n),
                gyro_dps: Vec::with_capacity(n),
                ..SensorSeries::default()
            };
            let mut pairs = Vec::new();
            for row in recording.rows.iter().filter(|r| r.packet.id == id) {
                let tracked = tracker.push(
                    row.packet.timestamp_ms,
                    row.packet.status.as_ref(),
                    row.host_ms,
                );
                if let Some(host) = row.host_ms {
                    pairs.push((tracked.time_ms as f64, host));
                }
                let imu_error = row
                    .packet
                    .status
                    .is_some_and(|st| st.flags & jointlab_protocol::Status::IMU_ERROR != 0);
                if imu_error {
                    s.imu_error_ms.push(tracked.time_ms);
                    continue;
                }
                s.timestamp_ms.push(tracked.time_ms);
                s.accel_g.push(scale.accel_g(row.packet.accel));
                s.gyro_dps.push(scale.gyro_dps(row.packet.gyro));
            }
            let fit = match (all_host, ClockFit::fit(pairs)) {
                (true, Some(fit)) => fit,
                _ => ClockFit::first_sample(s.timestamp_ms.first().copied().unwrap_or(0) as f64),
            };
            s.aligned_ms = s
                .timestamp_ms
                .iter()
                .map(|&t| fit.to_host_ms(t as f64))
                .collect();
            s
        };
        TwoSensorInput {
            hand: series(roles.hand),
            forearm: series(roles.forearm),
            scale,
        }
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
