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
    /// settle after the start, a gap or a saturation, where the pose
    /// leaves the relative heading unobserved for long, and throughout a
    /// recording whose mounting could not be identified.
    pub confidence: f64,
    /// The relative heading is not seen here (the joint's axis near
    /// vertical): the angle rests on the gyroscopes alone and may drift.
    pub heading_unobserved: bool,
}

/// What a method could not tell from a whole recording. Each is said in
/// words ([`Caveats::sentences`]) wherever the recording's angles appear.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Caveats {
    /// Neither the contract's mounting nor any other fits the motion: the
    /// angles are the nominal mounting's, and may be far off.
    pub mounting_not_identified: bool,
    /// The joint turned about one axis only (a hinge model was fitted):
    /// deviation is not measured, and its column holds no number.
    pub deviation_not_measured: bool,
    /// The sensors are not mounted as the contract says: which way is
    /// flexion, and where zero lies, cannot come from the data.
    pub sign_unknown: bool,
    /// For much of the recording the joint's axis was near vertical, where
    /// gravity cannot show the sensors' relative heading: the angle rests
    /// on the gyroscopes, and its error grows with time.
    pub heading_unobservable: bool,
}

impl Caveats {
    /// Each caveat that applies, as a short label and a sentence for a clinician.
    pub fn sentences(&self) -> impl Iterator<Item = (&'static str, &'static str)> {
        [
            (self.mounting_not_identified, "mounting not identified", "mounting not identified: the sensors' placement could not be worked out from this motion, so the angles may be far off; record again with the sensors placed as shown, or move the wrist in both planes"),
            (self.deviation_not_measured, "hinge only: deviation not measured", "hinge only: deviation not measured: the wrist turned in one plane only, so only flexion and extension were measured"),
            (self.sign_unknown, "sign unknown", "sign unknown: the sensors are not placed as shown, so which way is flexion and where zero lies cannot be told; the range is right, its direction and zero are not known (zero is where the measurement began)"),
            (self.heading_unobservable, "heading unobservable", "heading unobservable: the joint's axis was near vertical, where gravity cannot correct the sensors, so the angle drifts with time"),
        ]
        .into_iter()
        .filter(|(applies, _, _)| *applies)
        .map(|(_, label, sentence)| (label, sentence))
    }

    pub fn any(&self) -> bool {
        self.sentences().next().is_some()
    }
}

/// A method's output for a whole trial.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AngleSeries {
    pub samples: Vec<AngleSample>,
    /// One per sample from methods that judge their samples; empty from the others.
    pub quality: Vec<Quality>,
    /// What the method could not tell from the recording.
    pub caveats: Caveats,
}
