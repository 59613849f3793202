//! The range-of-motion summary of a trial's flexion.

use crate::model::RangeOfMotion;
use jointlab_fusion::AngleSeries;

impl RangeOfMotion {
    /// Maximum flexion, maximum extension and their span; `None` for an
    /// empty series. `method` names what produced the angles.
    pub fn of(series: &AngleSeries, method: &str) -> Option<RangeOfMotion> {
        let (lo, hi) = series
            .samples
            .iter()
            .map(|s| s.flexion_deg)
            .filter(|f| f.is_finite())
            .fold(None, |acc: Option<(f64, f64)>, f| {
                Some(acc.map_or((f, f), |(lo, hi)| (lo.min(f), hi.max(f))))
            })?;
        Some(RangeOfMotion {
            max_flexion_deg: hi.max(0.0),
            max_extension_deg: (-lo).max(0.0),
            range_deg: hi - lo,
            method: method.into(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use jointlab_fusion::AngleSample;

    fn series(flexion: &[f64]) -> AngleSeries {
        AngleSeries {
            samples: flexion
                .iter()
                .enumerate()
                .map(|(k, &f)| AngleSample {
                    time_s: k as f64 * 0.01,
                    flexion_deg: f,
                    deviation_deg: 0.0,
                })
                .collect(),
            ..Default::default()
        }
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
