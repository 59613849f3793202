//! A recording's series built row by row, as the file is read.

use super::{Roles, SensorSeries, TwoSensorInput};
use alloc::vec::Vec;
use jointlab_protocol::clock::ClockFitter;
use jointlab_protocol::recording::Row;
use jointlab_protocol::{ClockFit, Scale, SensorId, StreamStats, StreamTracker};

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
        series.push_counts(tracked.time_ms, row.packet.accel, row.packet.gyro);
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
                return SensorSeries::of_counts(id);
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
            series.finish_counts(scale, fit);
            series
        };
        TwoSensorInput {
            hand: take(roles.hand),
            forearm: take(roles.forearm),
            scale,
        }
    }
}
