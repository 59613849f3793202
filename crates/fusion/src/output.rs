//! What every method produces: one sample per received hand-sensor sample,
//! in time order, on the contract's time base; and, from methods that know
//! it, how far each sample can be trusted.

use alloc::vec::Vec;

/// One output sample.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AngleSample {
    /// The hand sample's own timestamp, unwrapped, seconds since the first hand sample.
    pub time_s: f64,
    /// Flexion (+) / extension (-), degrees, unwrapped (continuous in time).
    pub flexion_deg: f64,
    /// Deviation about the dorsal axis, degrees (sign: see docs/formats.md).
    pub deviation_deg: f64,
}

/// What a method knows about one output sample besides its angles.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
    /// The live form is still finding out how the joint moves: it gives
    /// no angle here (its number is a placeholder no output shows).
    pub identifying: bool,
}

impl Quality {
    /// Both sensors' flags as the pair's: at rest where both are;
    /// disturbed, gapped, saturated, unobserved or identifying where either
    /// is; the confidences multiplied.
    pub fn of_pair(hand: &Quality, forearm: &Quality) -> Quality {
        Quality {
            rest: hand.rest && forearm.rest,
            disturbance: hand.disturbance || forearm.disturbance,
            gap: hand.gap || forearm.gap,
            saturation: hand.saturation || forearm.saturation,
            confidence: hand.confidence * forearm.confidence,
            heading_unobserved: hand.heading_unobserved || forearm.heading_unobserved,
            identifying: hand.identifying || forearm.identifying,
        }
    }

    /// The same flags, the confidence multiplied by `factor` (0 to 1).
    pub fn times_confidence(self, factor: f64) -> Quality {
        Quality {
            confidence: self.confidence * factor,
            ..self
        }
    }
}

/// One output of a wrist method: the angles of a hand sample and what is
/// known of them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WristSample {
    pub angle: AngleSample,
    pub quality: Quality,
}

/// One thing a method could not tell from a recording, said in words
/// ([`Caveat::sentence`]) wherever the recording's angles appear.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Caveat {
    /// Neither the contract's mounting nor any other fits the motion: the
    /// angles are the nominal mounting's, and may be far off.
    MountingNotIdentified,
    /// The joint turned about one axis only (a hinge model was fitted):
    /// deviation is not measured, and its column holds no number.
    DeviationNotMeasured,
    /// The hinge's axis lies where the contract's mounting puts deviation's
    /// (the hand's z): a deviation test at that mounting, or flexion at
    /// another, and no motion tells which. The angle is in the flexion
    /// column.
    FlexionOrDeviation,
    /// The sensors are not mounted as the contract says: which way is
    /// flexion, and where zero lies, cannot come from the data.
    SignUnknown,
    /// The sensors sit turned from the contract's mounting, as the motion
    /// showed: how far each is turned about the joint's own axes (where
    /// the angles read zero) no motion shows, so the zero is not known.
    ZeroUnknown,
    /// For much of the recording the joint's axis was near vertical, where
    /// gravity cannot show the sensors' relative heading: the angle rests
    /// on the gyroscopes, and its error grows with time.
    HeadingUnobservable,
}

impl Caveat {
    pub const ALL: [Caveat; 6] = [
        Caveat::MountingNotIdentified,
        Caveat::DeviationNotMeasured,
        Caveat::FlexionOrDeviation,
        Caveat::SignUnknown,
        Caveat::ZeroUnknown,
        Caveat::HeadingUnobservable,
    ];

    /// A short label, as the command line's warning names it.
    pub fn label(self) -> &'static str {
        match self {
            Caveat::MountingNotIdentified => "mounting not identified",
            Caveat::DeviationNotMeasured => "hinge only: deviation not measured",
            Caveat::FlexionOrDeviation => "flexion or deviation: cannot tell",
            Caveat::SignUnknown => "sign unknown",
            Caveat::ZeroUnknown => "zero unknown",
            Caveat::HeadingUnobservable => "heading unobservable",
        }
    }

    /// The label with what it means for the numbers, for a clinician.
    pub fn sentence(self) -> &'static str {
        match self {
            Caveat::MountingNotIdentified => "mounting not identified: the sensors' placement could not be worked out from this motion, so the angles may be far off; record again with the sensors placed as shown, or move the wrist in both planes",
            Caveat::DeviationNotMeasured => "hinge only: deviation not measured: the wrist turned in one plane only, so only flexion and extension were measured",
            Caveat::FlexionOrDeviation => "flexion or deviation: cannot tell: the wrist turned about the axis that is side-to-side deviation with the sensors placed as shown, and no motion tells that from flexion with the sensors placed another way; the angle is shown as flexion, but if the sensors sat as shown it is the range of side-to-side deviation",
            Caveat::SignUnknown => "sign unknown: the sensors are not placed as shown, so which way is flexion and where zero lies cannot be told; the range is right, its direction and zero are not known (zero is where the measurement began)",
            Caveat::ZeroUnknown => "zero unknown: the sensors sit turned from the placement shown, so where the wrist reads zero is not known; the range is right, the angles may be offset (a zero calibration sets it)",
            Caveat::HeadingUnobservable => "heading unobservable: the joint's axis was near vertical, where gravity cannot correct the sensors, so the angle drifts with time",
        }
    }
}

/// What a method could not tell from a whole recording: a set of [`Caveat`]s.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
// A caveat a stored record predates reads as not said.
#[cfg_attr(feature = "serde", serde(default))]
pub struct Caveats {
    pub mounting_not_identified: bool,
    pub deviation_not_measured: bool,
    pub flexion_or_deviation: bool,
    pub sign_unknown: bool,
    pub zero_unknown: bool,
    pub heading_unobservable: bool,
}

impl Caveats {
    /// Whether `caveat` applies.
    pub fn has(&self, caveat: Caveat) -> bool {
        match caveat {
            Caveat::MountingNotIdentified => self.mounting_not_identified,
            Caveat::DeviationNotMeasured => self.deviation_not_measured,
            Caveat::FlexionOrDeviation => self.flexion_or_deviation,
            Caveat::SignUnknown => self.sign_unknown,
            Caveat::ZeroUnknown => self.zero_unknown,
            Caveat::HeadingUnobservable => self.heading_unobservable,
        }
    }

    /// Each caveat that applies, in [`Caveat::ALL`]'s order.
    pub fn iter(&self) -> impl Iterator<Item = Caveat> + '_ {
        Caveat::ALL.into_iter().filter(|c| self.has(*c))
    }

    pub fn any(&self) -> bool {
        self.iter().next().is_some()
    }

    /// The highest confidence any sample may have under these caveats: an
    /// unidentified mounting's angles may be far off; a hinge that may be
    /// deviation may be another movement than its column says; an unknown
    /// sign or zero leaves the angle's changes right but the angle itself
    /// mirrored or offset, so no sample counts as high.
    pub fn confidence_cap(&self) -> f64 {
        if self.mounting_not_identified {
            UNIDENTIFIED_CONFIDENCE
        } else if self.flexion_or_deviation {
            FLEXION_OR_DEVIATION_CONFIDENCE
        } else if self.sign_unknown || self.zero_unknown {
            ZERO_UNKNOWN_CONFIDENCE
        } else {
            1.0
        }
    }
}

/// The highest confidence of any sample of a recording whose mounting
/// could not be identified.
pub const UNIDENTIFIED_CONFIDENCE: f64 = 0.3;

/// The highest confidence of any sample of a hinge that may be deviation
/// ([`Caveat::FlexionOrDeviation`]): under the bench's low band (0.5),
/// since the number may be another movement than the one it is shown as.
pub const FLEXION_OR_DEVIATION_CONFIDENCE: f64 = 0.4;

/// The highest confidence of any sample whose zero or sign is not known
/// ([`Caveat::ZeroUnknown`], [`Caveat::SignUnknown`]): the angle's changes
/// are right, the angle itself may be offset or mirrored, so no sample
/// counts as high.
pub const ZERO_UNKNOWN_CONFIDENCE: f64 = 0.7;

/// A method's output for a whole trial.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AngleSeries {
    pub samples: Vec<AngleSample>,
    /// One per sample from methods that judge their samples; empty from the others.
    pub quality: Vec<Quality>,
    /// What the method could not tell from the recording.
    pub caveats: Caveats,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sensor(rest: bool, trouble: bool, confidence: f64) -> Quality {
        Quality {
            rest,
            disturbance: trouble,
            gap: trouble,
            saturation: trouble,
            confidence,
            heading_unobserved: false,
            identifying: false,
        }
    }

    #[test]
    fn a_pair_rests_where_both_do_and_is_troubled_where_either_is() {
        let calm = sensor(true, false, 0.5);
        let knocked = sensor(false, true, 0.8);
        let pair = Quality::of_pair(&calm, &knocked);
        assert!(!pair.rest && pair.disturbance && pair.gap && pair.saturation);
        assert_eq!(pair.confidence, 0.4);
        let both_calm = Quality::of_pair(&calm, &calm).times_confidence(0.5);
        assert!(both_calm.rest && !both_calm.disturbance && !both_calm.gap);
        assert_eq!(both_calm.confidence, 0.125);
    }
}
