//! The range-of-motion summary of a trial, in both planes.

use crate::side::WristSide;
use jointlab_fusion::AngleSeries;
use serde::{Deserialize, Serialize};

/// Range of motion over a trial in both planes, degrees (contract sign:
/// flexion positive).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RangeOfMotion {
    /// The largest flexion reached.
    pub max_flexion_deg: f64,
    /// The largest extension reached, as a positive number of degrees
    /// (0 when the wrist never went past neutral into extension).
    pub max_extension_deg: f64,
    /// From the most extended to the most flexed, degrees.
    pub range_deg: f64,
    /// The method that produced the angles (`best`, `thesis`).
    pub method: String,
    /// Deviation's extremes; `None` where it was not measured (see
    /// [`Self::deviation_not_measured`]) or for a range stored before
    /// deviation was summarised.
    #[serde(default)]
    pub deviation: Option<DeviationRange>,
    /// The method measured flexion alone (the joint turned in one plane,
    /// a hinge was fitted): no deviation figure exists.
    #[serde(default)]
    pub deviation_not_measured: bool,
    /// What the method could not tell from the trial (a mounting not
    /// identified, a sign or a zero unknown), one sentence each: said
    /// wherever these figures are shown.
    #[serde(default)]
    pub caveats: Vec<String>,
    /// The trial's quality flags (data missing, loss, saturation, a slip,
    /// too short, interrupted), one sentence each, from the whole trial.
    #[serde(default)]
    pub flags: Vec<String>,
}

/// Deviation's extremes, degrees, by the sign the angles carry: positive
/// about the forearm sensor's dorsal (+z) axis, the thumb side on a right
/// hand and the little finger's on a left one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeviationRange {
    /// The largest positive deviation (0 if it never went positive).
    pub max_positive_deg: f64,
    /// The largest negative deviation, as a positive number of degrees.
    pub max_negative_deg: f64,
    /// From the most negative to the most positive (the arc).
    pub range_deg: f64,
}

/// A trial's deviation as a clinician reads it: named radial and ulnar
/// when the side is known, else why there is no such figure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DeviationReading {
    /// Named for the wrist measured; with the arc, deg.
    Named(RadialUlnar, f64),
    /// Measured, but the trial does not say which wrist: its extremes
    /// cannot be named radial or ulnar.
    SideUnknown(DeviationRange),
    /// The method measured flexion alone (a hinge fit).
    NotMeasured,
    /// A range stored before deviation was summarised.
    NotSummarised,
}

impl DeviationReading {
    /// In words, for a spreadsheet's column and a report.
    pub fn status(&self) -> &'static str {
        match self {
            DeviationReading::Named(..) => "measured",
            DeviationReading::SideUnknown(_) => {
                "side not recorded: radial and ulnar cannot be named"
            }
            DeviationReading::NotMeasured => {
                "not measured: the wrist turned in one plane (hinge only)"
            }
            DeviationReading::NotSummarised => "not summarised: reopen or re-import the trial",
        }
    }

    /// The arc, deg, where deviation was measured.
    pub fn range_deg(&self) -> Option<f64> {
        match self {
            DeviationReading::Named(_, range) => Some(*range),
            DeviationReading::SideUnknown(d) => Some(d.range_deg),
            _ => None,
        }
    }

    /// Radial and ulnar deviation, where they can be named.
    pub fn named(&self) -> Option<RadialUlnar> {
        match self {
            DeviationReading::Named(n, _) => Some(*n),
            _ => None,
        }
    }
}

impl RangeOfMotion {
    /// Deviation as read for the `side` wrist.
    pub fn deviation_for(&self, side: Option<WristSide>) -> DeviationReading {
        match (self.deviation, side) {
            _ if self.deviation_not_measured => DeviationReading::NotMeasured,
            (None, _) => DeviationReading::NotSummarised,
            (Some(d), Some(side)) => DeviationReading::Named(d.named(side), d.range_deg),
            (Some(d), None) => DeviationReading::SideUnknown(d),
        }
    }
}

/// Deviation named for the side measured, degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadialUlnar {
    /// The largest deviation towards the thumb.
    pub radial_deg: f64,
    /// The largest deviation towards the little finger.
    pub ulnar_deg: f64,
}

impl DeviationRange {
    /// Radial and ulnar deviation of the `side` wrist: positive is radial
    /// on a right hand and ulnar on a left one.
    pub fn named(&self, side: WristSide) -> RadialUlnar {
        let (radial_deg, ulnar_deg) = match side {
            WristSide::Right => (self.max_positive_deg, self.max_negative_deg),
            WristSide::Left => (self.max_negative_deg, self.max_positive_deg),
        };
        RadialUlnar {
            radial_deg,
            ulnar_deg,
        }
    }
}

/// The smallest and largest of the finite values, if any.
fn extremes(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc: Option<(f64, f64)>, v| {
            Some(acc.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))))
        })
}

impl RangeOfMotion {
    /// Maximum flexion, maximum extension and their span, and deviation's
    /// extremes where the method measured it; `None` for an empty series.
    /// `method` names what produced the angles.
    pub fn of(series: &AngleSeries, method: &str) -> Option<RangeOfMotion> {
        let (lo, hi) = extremes(series.samples.iter().map(|s| s.flexion_deg))?;
        let deviation_not_measured = series.caveats.deviation_not_measured;
        let deviation = extremes(series.samples.iter().map(|s| s.deviation_deg))
            .filter(|_| !deviation_not_measured)
            .map(|(lo, hi)| DeviationRange {
                max_positive_deg: hi.max(0.0),
                max_negative_deg: (-lo).max(0.0),
                range_deg: hi - lo,
            });
        Some(RangeOfMotion {
            max_flexion_deg: hi.max(0.0),
            max_extension_deg: (-lo).max(0.0),
            range_deg: hi - lo,
            method: method.into(),
            deviation,
            deviation_not_measured,
            caveats: series
                .caveats
                .iter()
                .map(|c| c.sentence().to_string())
                .collect(),
            flags: Vec::new(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use jointlab_fusion::AngleSample;

    fn series(flexion: &[f64]) -> AngleSeries {
        with_deviation(flexion, &vec![0.0; flexion.len()])
    }

    fn with_deviation(flexion: &[f64], deviation: &[f64]) -> AngleSeries {
        AngleSeries {
            samples: flexion
                .iter()
                .zip(deviation)
                .enumerate()
                .map(|(k, (&f, &d))| AngleSample {
                    time_s: k as f64 * 0.01,
                    flexion_deg: f,
                    deviation_deg: d,
                })
                .collect(),
            ..Default::default()
        }
    }

    #[test]
    fn deviation_is_read_off_both_sides_and_named_for_the_wrist() {
        let rom = RangeOfMotion::of(
            &with_deviation(&[0.0, 10.0, 5.0], &[0.0, 18.0, -31.0]),
            "best",
        )
        .unwrap();
        let d = rom.deviation.unwrap();
        assert_eq!(
            (d.max_positive_deg, d.max_negative_deg, d.range_deg),
            (18.0, 31.0, 49.0)
        );
        // Positive is towards the thumb on a right hand only.
        assert_eq!(WristSide::Right.name_deviation(18.0), ("radial", 18.0));
        assert_eq!(WristSide::Right.name_deviation(-31.0), ("ulnar", 31.0));
        assert_eq!(WristSide::Left.name_deviation(18.0), ("ulnar", 18.0));
        assert_eq!(WristSide::Left.name_deviation(-31.0), ("radial", 31.0));
        let right = d.named(WristSide::Right);
        assert_eq!((right.radial_deg, right.ulnar_deg), (18.0, 31.0));
        let left = d.named(WristSide::Left);
        assert_eq!((left.radial_deg, left.ulnar_deg), (31.0, 18.0));
    }

    #[test]
    fn a_hinge_fit_gives_no_deviation_figure() {
        let mut s = with_deviation(&[0.0, 40.0], &[f64::NAN, f64::NAN]);
        s.caveats.deviation_not_measured = true;
        let rom = RangeOfMotion::of(&s, "best").unwrap();
        assert!(rom.deviation_not_measured);
        assert_eq!(rom.deviation, None);
        assert_eq!(rom.range_deg, 40.0);
        // Even where the method left numbers in the column.
        let mut s = with_deviation(&[0.0, 40.0], &[3.0, -2.0]);
        s.caveats.deviation_not_measured = true;
        assert_eq!(RangeOfMotion::of(&s, "best").unwrap().deviation, None);
    }

    #[test]
    fn flexion_and_extension_are_read_off_both_sides_of_neutral() {
        let rom = RangeOfMotion::of(&series(&[0.0, 35.0, -20.0, 10.0]), "best").unwrap();
        assert_eq!(
            (rom.max_flexion_deg, rom.max_extension_deg, rom.range_deg),
            (35.0, 20.0, 55.0)
        );
        let rom = RangeOfMotion::of(&series(&[10.0, 40.0]), "best").unwrap();
        assert_eq!(
            (rom.max_flexion_deg, rom.max_extension_deg, rom.range_deg),
            (40.0, 0.0, 30.0)
        );
        assert!(RangeOfMotion::of(&series(&[]), "best").is_none());
    }
}
