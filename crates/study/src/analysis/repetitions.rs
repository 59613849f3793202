//! Repetitions of a flexion-extension movement: each swing up to a peak of
//! flexion and back, found with hysteresis so that tremor and noise
//! smaller than the prominence never count.

use jointlab_fusion::AngleSeries;

/// How big and how far apart a repetition must be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RepetitionParams {
    /// A peak must rise this far above the troughs on both sides, deg.
    pub prominence_deg: f64,
    /// Peaks closer than this are one repetition, s.
    pub min_period_s: f64,
}

impl Default for RepetitionParams {
    fn default() -> Self {
        Self {
            prominence_deg: 15.0,
            min_period_s: 0.4,
        }
    }
}

/// One repetition: from the trough before to the trough after its peak.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Repetition {
    pub start_s: f64,
    pub peak_s: f64,
    pub end_s: f64,
    /// The flexion at the peak, deg.
    pub peak_deg: f64,
    /// The lower of the two troughs, deg.
    pub trough_deg: f64,
}

impl Repetition {
    /// From trough to peak, deg.
    pub fn amplitude_deg(&self) -> f64 {
        self.peak_deg - self.trough_deg
    }
}

/// Mean and sample standard deviation of a set of values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeakStats {
    pub count: usize,
    pub mean: f64,
    /// 0 for fewer than two values.
    pub sd: f64,
}

impl PeakStats {
    pub fn of(values: impl IntoIterator<Item = f64>) -> Option<PeakStats> {
        let values: Vec<f64> = values.into_iter().collect();
        if values.is_empty() {
            return None;
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let sd = if values.len() < 2 {
            0.0
        } else {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
        };
        Some(PeakStats {
            count: values.len(),
            mean,
            sd,
        })
    }
}

/// The repetitions of `series`, in time order.
///
/// A turning-point walk with hysteresis: the signal must fall by the
/// prominence from a running maximum before that maximum is taken as a
/// peak, and rise by it from a running minimum before that is a trough.
pub fn detect(series: &AngleSeries, params: &RepetitionParams) -> Vec<Repetition> {
    #[derive(PartialEq)]
    enum Seeking {
        Peak,
        Trough,
    }
    let samples = &series.samples;
    let Some(first) = samples.first() else {
        return Vec::new();
    };
    // Turning points (time, value, is_peak), alternating.
    let mut turns: Vec<(f64, f64, bool)> = Vec::new();
    let mut seeking = Seeking::Peak;
    let (mut min_t, mut min_v) = (first.time_s, first.flexion_deg);
    let (mut max_t, mut max_v) = (first.time_s, first.flexion_deg);
    for s in samples {
        let (t, v) = (s.time_s, s.flexion_deg);
        if !v.is_finite() {
            continue;
        }
        match seeking {
            Seeking::Peak => {
                if v > max_v {
                    (max_t, max_v) = (t, v);
                }
                if v < min_v && max_v - min_v < params.prominence_deg {
                    // Still below the prominence: the trough moves down with the signal.
                    (min_t, min_v) = (t, v);
                    (max_t, max_v) = (t, v);
                }
                if max_v - v >= params.prominence_deg && max_v - min_v >= params.prominence_deg {
                    turns.push((min_t, min_v, false));
                    turns.push((max_t, max_v, true));
                    seeking = Seeking::Trough;
                    (min_t, min_v) = (t, v);
                }
            }
            Seeking::Trough => {
                if v < min_v {
                    (min_t, min_v) = (t, v);
                }
                if v - min_v >= params.prominence_deg {
                    seeking = Seeking::Peak;
                    (max_t, max_v) = (t, v);
                }
            }
        }
    }
    if seeking == Seeking::Trough {
        turns.push((min_t, min_v, false));
    }
    let mut reps: Vec<Repetition> = Vec::new();
    // turns = [trough, peak, trough, peak, ..., (trough)]: repetition k
    // runs from turns[2k] over the peak turns[2k+1] to turns[2k+2].
    for k in (0..turns.len().saturating_sub(1)).step_by(2) {
        let (t0, v0, _) = turns[k];
        let (tp, vp, _) = turns[k + 1];
        let (t1, v1) = turns.get(k + 2).map_or((tp, vp), |&(t, v, _)| (t, v));
        let rep = Repetition {
            start_s: t0,
            peak_s: tp,
            end_s: t1,
            peak_deg: vp,
            trough_deg: v0.min(v1),
        };
        match reps.last_mut() {
            Some(last) if rep.peak_s - last.peak_s < params.min_period_s => {
                if rep.peak_deg > last.peak_deg {
                    last.peak_deg = rep.peak_deg;
                    last.peak_s = rep.peak_s;
                }
                last.end_s = rep.end_s;
            }
            _ => reps.push(rep),
        }
    }
    reps
}

#[cfg(test)]
mod tests {
    use super::*;
    use jointlab_fusion::AngleSample;

    fn series(f: impl Fn(f64) -> f64, seconds: f64) -> AngleSeries {
        AngleSeries {
            samples: (0..(seconds * 100.0) as usize)
                .map(|k| {
                    let t = k as f64 / 100.0;
                    AngleSample {
                        time_s: t,
                        flexion_deg: f(t),
                        deviation_deg: 0.0,
                    }
                })
                .collect(),
            ..Default::default()
        }
    }

    #[test]
    fn counts_each_swing_and_reads_its_peak() {
        // Five swings of 0.5 Hz between -20 and 40 deg, with small tremor.
        let s = series(
            |t| 10.0 - 30.0 * (std::f64::consts::PI * t).cos() + 2.0 * (40.0 * t).sin(),
            10.0,
        );
        let reps = detect(&s, &RepetitionParams::default());
        assert_eq!(reps.len(), 5, "{reps:?}");
        for r in &reps {
            assert!((r.peak_deg - 40.0).abs() < 2.5, "{r:?}");
            assert!((r.amplitude_deg() - 60.0).abs() < 5.0, "{r:?}");
        }
        let stats = PeakStats::of(reps.iter().map(|r| r.peak_deg)).unwrap();
        assert!(
            (stats.mean - 40.0).abs() < 2.5 && stats.sd < 2.0,
            "{stats:?}"
        );
    }

    #[test]
    fn tremor_and_a_still_wrist_are_not_repetitions() {
        let s = series(|t| 5.0 * (20.0 * t).sin(), 10.0);
        assert!(detect(&s, &RepetitionParams::default()).is_empty());
        assert!(detect(&series(|_| 30.0, 5.0), &RepetitionParams::default()).is_empty());
    }

    #[test]
    fn stats_of_known_values() {
        let s = PeakStats::of([2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
        assert_eq!(s.mean, 5.0);
        assert!((s.sd - 2.138).abs() < 1e-3);
        assert!(PeakStats::of([]).is_none());
    }
}
