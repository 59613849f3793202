//! What every method produces: one sample per received hand-sensor sample,
//! in time order, on the contract's time base; and, from methods that know
//! it, how far each sample can be trusted.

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

/// What a method knows about one output sample besides its angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quality {
    /// Both sensors at rest (their estimators' rest detection).
    pub rest: bool,
    /// A sensor's accelerometer reads more than gravity (a linear
    /// acceleration or a knock): its inclination is not trusted.
    pub disturbance: bool,
    /// Packets are missing just before this sample, from either sensor.
    pub gap: bool,
    /// A sensor's gyroscope is at its full scale: the rate was clipped.
    pub saturation: bool,
    /// The method's own confidence, 0 (none) to 1: low while its estimators
    /// settle after the start, a gap or a saturation, and where the pose
    /// leaves the relative heading unobserved for long.
    pub confidence: f64,
}

/// A method's output for a whole trial.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AngleSeries {
    pub samples: Vec<AngleSample>,
    /// One per sample from methods that judge their samples; empty from the others.
    pub quality: Vec<Quality>,
}
