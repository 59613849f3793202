//! The part of a trial that counts: the clinician trims a trial to its
//! good repetitions, and the range of motion, the repetitions, the
//! time-beyond figures and the processed export use that part alone. The
//! raw samples are never changed, and the angles are always computed over
//! the whole trial (the method learns its sensors' errors from all of it)
//! before the selection is cut out of them.
//!
//! Stored in the trial's metadata as `selection_s=FROM;TO`, seconds on the
//! angles' time axis (from the first hand sample).

use jointlab_fusion::AngleSeries;
use jointlab_protocol::recording::{key, shortened, Metadata};

/// The shortest selection, s: a part shorter than this holds no movement.
pub const MIN_SELECTION_S: f64 = 0.5;

/// A part of a trial, seconds from the first hand sample, `from_s < to_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Selection {
    from_s: f64,
    to_s: f64,
}

impl Selection {
    /// The part from `from_s` to `to_s`; refused unless both are finite,
    /// `from_s` is 0 or later and the part is at least
    /// [`MIN_SELECTION_S`] long.
    pub fn new(from_s: f64, to_s: f64) -> Result<Selection, String> {
        if !(from_s.is_finite() && to_s.is_finite()) {
            return Err("a selection's start and end are numbers of seconds".into());
        }
        if from_s < 0.0 {
            return Err(format!(
                "a selection starts at 0 s or later, not {from_s:.3} s"
            ));
        }
        if to_s - from_s < MIN_SELECTION_S {
            return Err(format!(
                "a selection is at least {MIN_SELECTION_S} s long: {from_s:.3} s to {to_s:.3} s is not"
            ));
        }
        Ok(Selection { from_s, to_s })
    }

    /// The trial's `selection_s=` metadata; `None` where it has none, an
    /// error naming the key where the value is not a selection.
    pub fn of(metadata: &Metadata) -> Result<Option<Selection>, String> {
        let Some(value) = metadata.get(key::SELECTION_S) else {
            return Ok(None);
        };
        let bad = |why: String| {
            format!(
                "metadata {}={:?} is not FROM;TO in seconds: {why}",
                key::SELECTION_S,
                shortened(value)
            )
        };
        let numbers: Vec<f64> = value
            .split(';')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| bad(e.to_string()))?;
        let [from_s, to_s] = numbers.as_slice() else {
            return Err(bad(format!("{} numbers", numbers.len())));
        };
        Selection::new(*from_s, *to_s).map(Some).map_err(bad)
    }

    /// The metadata value, to the millisecond.
    pub fn value(&self) -> String {
        format!("{:.3};{:.3}", self.from_s, self.to_s)
    }

    /// The start, s.
    pub fn from_s(&self) -> f64 {
        self.from_s
    }

    /// The end, s.
    pub fn to_s(&self) -> f64 {
        self.to_s
    }

    /// How long the part is, s.
    pub fn duration_s(&self) -> f64 {
        self.to_s - self.from_s
    }

    /// The samples of `series` from `from_s` to `to_s` inclusive, with
    /// their times as they were and the series' caveats.
    pub fn apply(&self, series: &AngleSeries) -> AngleSeries {
        let inside = |t: f64| (self.from_s..=self.to_s).contains(&t);
        let keep: Vec<bool> = series.samples.iter().map(|s| inside(s.time_s)).collect();
        let samples = series
            .samples
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(s, _)| *s)
            .collect();
        // Quality is one per sample, or empty from methods without it.
        let quality = if series.quality.len() == keep.len() {
            series
                .quality
                .iter()
                .zip(&keep)
                .filter(|(_, k)| **k)
                .map(|(q, _)| *q)
                .collect()
        } else {
            Vec::new()
        };
        AngleSeries {
            samples,
            quality,
            caveats: series.caveats,
        }
    }
}

impl crate::model::Trial {
    /// The trial's selection, `None` where it has none or where the stored
    /// value is not one (every path that stores one checks it first).
    pub fn selection(&self) -> Option<Selection> {
        let mut m = Metadata::default();
        for (k, v) in self.metadata.iter().filter(|(k, _)| k == key::SELECTION_S) {
            m.set(k, v);
        }
        Selection::of(&m).ok().flatten()
    }

    /// Stores `selection` (`None`: the whole trial counts) in the trial's
    /// metadata; the range of motion is the caller's to recompute.
    pub fn set_selection(&mut self, selection: Option<Selection>) {
        self.metadata.retain(|(k, _)| k != key::SELECTION_S);
        if let Some(s) = selection {
            self.metadata.push((key::SELECTION_S.into(), s.value()));
        }
    }
}

/// `series` cut to the selection `metadata` holds, or whole where it holds
/// none.
pub fn counted(series: AngleSeries, metadata: &Metadata) -> Result<AngleSeries, String> {
    Ok(match Selection::of(metadata)? {
        Some(selection) => selection.apply(&series),
        None => series,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use jointlab_fusion::AngleSample;

    fn series(times: &[f64]) -> AngleSeries {
        AngleSeries {
            samples: times
                .iter()
                .map(|&t| AngleSample {
                    time_s: t,
                    flexion_deg: t * 10.0,
                    deviation_deg: 0.0,
                })
                .collect(),
            ..Default::default()
        }
    }

    #[test]
    fn a_selection_keeps_the_samples_inside_it_with_their_times() {
        let s = Selection::new(1.0, 2.0).unwrap();
        let cut = s.apply(&series(&[0.0, 0.5, 1.0, 1.5, 2.0, 2.5]));
        let times: Vec<f64> = cut.samples.iter().map(|s| s.time_s).collect();
        assert_eq!(times, [1.0, 1.5, 2.0]);
        assert_eq!(cut.samples[1].flexion_deg, 15.0);
    }

    #[test]
    fn the_metadata_value_reads_back() {
        let mut m = Metadata::default();
        m.set(
            key::SELECTION_S,
            Selection::new(2.25, 30.5).unwrap().value(),
        );
        assert_eq!(
            Selection::of(&m).unwrap(),
            Some(Selection::new(2.25, 30.5).unwrap())
        );
        assert_eq!(Selection::of(&Metadata::default()).unwrap(), None);
    }

    #[test]
    fn what_is_not_a_selection_is_refused_with_the_key() {
        for value in [
            "1", "1;2;3", "x;2", "5;1", "-1;4", "1;1.2", "NaN;4", "1;inf",
        ] {
            let mut m = Metadata::default();
            m.set(key::SELECTION_S, value);
            let e = Selection::of(&m).unwrap_err();
            assert!(e.contains(key::SELECTION_S), "{value}: {e}");
        }
    }

    #[test]
    fn a_trial_stores_one_selection_and_clears_it() {
        let mut t =
            crate::model::Trial::new(1, "flexion", crate::TrialStatus::Complete, 0.0, "demo");
        t.set_selection(Selection::new(1.0, 3.0).ok());
        t.set_selection(Selection::new(2.0, 4.0).ok());
        assert_eq!(t.selection(), Selection::new(2.0, 4.0).ok());
        assert_eq!(t.metadata.len(), 1);
        t.set_selection(None);
        assert_eq!(t.selection(), None);
        assert!(t.metadata.is_empty());
    }

    #[test]
    fn without_a_selection_the_whole_series_counts() {
        let whole = series(&[0.0, 1.0, 2.0]);
        assert_eq!(counted(whole.clone(), &Metadata::default()).unwrap(), whole);
    }
}
