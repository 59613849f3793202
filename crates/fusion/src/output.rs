//! What every method produces: one sample per received hand-sensor sample,
//! in time order, on the contract's time base.

use alloc::vec::Vec;

/// One output sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngleSample {
    /// The hand sample's own timestamp, unwrapped, seconds since the first hand sample.
    pub time_s: f64,
    /// Flexion (+) / extension (-), degrees, unwrapped (continuous in time).
    pub flexion_deg: f64,
    /// Deviation about the dorsal axis, degrees (sign: see the README's angle convention).
    pub deviation_deg: f64,
}

/// A method's output for a whole trial.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AngleSeries {
    pub samples: Vec<AngleSample>,
}
