//! A recording's two sensor streams, ready for a method: roles assigned,
//! timestamps unwrapped, counts converted to g and deg/s, and both clocks
//! mapped onto one time base (the protocol crate's [`ClockFit`](jointlab_protocol::ClockFit): host times
//! when every row has one, else both streams aligned on their first samples).
//!
//! | file | owns |
//! | --- | --- |
//! | `roles.rs` | which sensor is the hand and which the forearm |
//! | `series.rs` | one sensor's samples, kept compactly, read in units |
//! | `build.rs` | the series of a recording, built row by row as it is read |

mod build;
mod roles;
mod series;

pub use build::InputBuilder;
pub use roles::{InputError, Role, Roles};
pub use series::{SensorSeries, StreamSample};

use jointlab_protocol::recording::Recording;
use jointlab_protocol::Scale;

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
