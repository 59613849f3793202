//! Per-sensor stream statistics of a whole recording (what `jointlab
//! inspect` prints), from one [`StreamTracker`] per sensor.

use crate::packet::SensorId;
use crate::recording::Recording;
use crate::stream::{StreamStats, StreamTracker};
use alloc::vec::Vec;

/// Tracks every sensor of a recording; sensors in ascending id order.
pub fn sensor_stats(recording: &Recording) -> Vec<(SensorId, StreamStats)> {
    let mut trackers: Vec<(SensorId, StreamTracker)> = Vec::new();
    for row in &recording.rows {
        let id = row.packet.id;
        let index = match trackers.iter().position(|(known, _)| *known == id) {
            Some(index) => index,
            None => {
                trackers.push((id, StreamTracker::new()));
                trackers.len() - 1
            }
        };
        trackers[index].1.push(
            row.packet.timestamp_ms,
            row.packet.status.as_ref(),
            row.host_ms,
        );
    }
    trackers.sort_by_key(|(id, _)| *id);
    trackers
        .into_iter()
        .map(|(id, tracker)| (id, tracker.stats()))
        .collect()
}
