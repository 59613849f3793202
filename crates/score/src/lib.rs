//! # jointlab-score
//!
//! Scoring a method's output against a ground truth, as the accuracy
//! benchmark reports it: RMSE, maximum error, RMSE with the median offset
//! removed (real sensors are never mounted exactly parallel), and for step
//! tests the readings on each plateau against its set angle (the thesis's
//! tables 6.1, 6.2, 6.4 and 6.6).

#![forbid(unsafe_code)]

use jointlab_fusion::AngleSample;

/// One truth sample on the contract's time base.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TruthSample {
    pub time_s: f64,
    pub flexion_deg: f64,
}

/// A plateau: the truth held still at `set_deg` from `start_s` to `end_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plateau {
    pub start_s: f64,
    pub end_s: f64,
    pub set_deg: f64,
    /// The method's mean over the plateau's middle half.
    pub reading_deg: f64,
}

/// The scores of one method on one trial (degrees).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scores {
    /// Output samples matched to a truth sample.
    pub matched: usize,
    pub rmse_deg: f64,
    pub max_error_deg: f64,
    /// The median of (output - truth).
    pub median_offset_deg: f64,
    pub rmse_offset_free_deg: f64,
    pub plateaus: Vec<Plateau>,
}

impl Scores {
    /// Mean of |reading - set| over the plateaus (0 when there are none).
    pub fn plateau_mean_error_deg(&self) -> f64 {
        if self.plateaus.is_empty() {
            return 0.0;
        }
        self.plateaus
            .iter()
            .map(|p| (p.reading_deg - p.set_deg).abs())
            .sum::<f64>()
            / self.plateaus.len() as f64
    }

    pub fn plateau_max_error_deg(&self) -> f64 {
        self.plateaus
            .iter()
            .map(|p| (p.reading_deg - p.set_deg).abs())
            .fold(0.0, f64::max)
    }
}

/// The scores of `output` or of its negation, whichever has the smaller
/// offset-free RMSE: for methods that cannot know the flexion axis's sign
/// (an unknown mounting). Where the truth moves less than
/// [`STILL_TRUTH_SD_DEG`] (a fixed angle), offset aside either sign fits
/// it, and the smaller RMSE decides.
pub fn score_either_sign(
    output: &[AngleSample],
    truth: &[TruthSample],
    min_plateau_s: f64,
) -> Scores {
    either_sign(output, truth, min_plateau_s).0
}

/// [`score_either_sign`]'s scores and the sign it chose (1 or -1), so that
/// a part of `output` can be read as the whole was.
pub fn either_sign(
    output: &[AngleSample],
    truth: &[TruthSample],
    min_plateau_s: f64,
) -> (Scores, f64) {
    let as_is = score(output, truth, min_plateau_s);
    let other = score(&negated(output), truth, min_plateau_s);
    let flip = if standard_deviation(truth.iter().map(|t| t.flexion_deg)) < STILL_TRUTH_SD_DEG {
        other.rmse_deg < as_is.rmse_deg
    } else {
        other.rmse_offset_free_deg < as_is.rmse_offset_free_deg
    };
    if flip {
        (other, -1.0)
    } else {
        (as_is, 1.0)
    }
}

/// A truth whose flexion's standard deviation is under this, deg, is
/// still: it cannot tell a method's sign, offset aside.
pub const STILL_TRUTH_SD_DEG: f64 = 1.0;

fn standard_deviation(values: impl Iterator<Item = f64> + Clone) -> f64 {
    let n = values.clone().count().max(1) as f64;
    let mean = values.clone().sum::<f64>() / n;
    (values.map(|v| (v - mean) * (v - mean)).sum::<f64>() / n).sqrt()
}

/// `output` with flexion's sign turned.
pub fn negated(output: &[AngleSample]) -> Vec<AngleSample> {
    output
        .iter()
        .map(|a| AngleSample {
            flexion_deg: -a.flexion_deg,
            ..*a
        })
        .collect()
}

/// The RMSE, deg, over the first and over the last `window_s` of a long
/// session (the truth's time span): drift shows as the second grown
/// against the first.
pub fn first_and_last_rmse_deg(
    output: &[AngleSample],
    truth: &[TruthSample],
    window_s: f64,
) -> (f64, f64) {
    let last_from_s = truth.last().map_or(0.0, |t| t.time_s) - window_s;
    let rmse_deg = |within: &dyn Fn(f64) -> bool| {
        let window: Vec<AngleSample> = output
            .iter()
            .filter(|a| within(a.time_s))
            .copied()
            .collect();
        score(&window, truth, 0.0).rmse_deg
    };
    (
        rmse_deg(&|t| (0.0..window_s).contains(&t)),
        rmse_deg(&|t| t >= last_from_s),
    )
}

/// Scores `output` against `truth`, matching samples by time (to 0.5 ms).
/// Plateaus are runs where the truth stays within 0.01 deg for at least
/// `min_plateau_s` (0 disables them).
pub fn score(output: &[AngleSample], truth: &[TruthSample], min_plateau_s: f64) -> Scores {
    let mut errors = Vec::with_capacity(output.len());
    let mut j = 0;
    let mut pairs = Vec::with_capacity(output.len());
    for o in output {
        while j < truth.len() && truth[j].time_s < o.time_s - 5e-4 {
            j += 1;
        }
        if j < truth.len() && (truth[j].time_s - o.time_s).abs() <= 5e-4 {
            errors.push(o.flexion_deg - truth[j].flexion_deg);
            pairs.push((o.time_s, o.flexion_deg));
        }
    }
    let mut scores = Scores {
        matched: errors.len(),
        ..Scores::default()
    };
    if errors.is_empty() {
        return scores;
    }
    let n = errors.len() as f64;
    scores.rmse_deg = (errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
    scores.max_error_deg = errors.iter().map(|e| e.abs()).fold(0.0, f64::max);
    (scores.median_offset_deg, scores.rmse_offset_free_deg) = offset_free(&errors);
    if min_plateau_s > 0.0 {
        scores.plateaus = plateaus(truth, min_plateau_s)
            .into_iter()
            .filter_map(|(start_s, end_s, set_deg)| {
                let quarter = (end_s - start_s) / 4.0;
                let inside: Vec<f64> = pairs
                    .iter()
                    .filter(|(t, _)| *t >= start_s + quarter && *t <= end_s - quarter)
                    .map(|(_, v)| *v)
                    .collect();
                (!inside.is_empty()).then(|| Plateau {
                    start_s,
                    end_s,
                    set_deg,
                    reading_deg: inside.iter().sum::<f64>() / inside.len() as f64,
                })
            })
            .collect();
    }
    scores
}

/// How far apart in time `output` and `truth` fit best: the shift (s)
/// within `max_shift_s`, in steps of `step_s`, at which the output at `t`
/// matches the truth at `t + shift` with the smallest offset-free RMSE,
/// and that RMSE (deg). A negative shift: the output lags the truth. The
/// truth is interpolated between its samples; output samples whose
/// shifted time falls outside the truth's span are left out.
///
/// A method cannot remove such a shift when it is the rig's (its sensors'
/// filters, or the clock of the truth against the sensors' clock): it
/// says how much of an error is timing.
pub fn best_time_shift(
    output: &[AngleSample],
    truth: &[TruthSample],
    max_shift_s: f64,
    step_s: f64,
) -> Option<(f64, f64)> {
    let steps = (max_shift_s / step_s).round() as i64;
    (-steps..=steps)
        .filter_map(|k| {
            let shift_s = k as f64 * step_s;
            Some((shift_s, rmse_offset_free_shifted(output, truth, shift_s)?))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The offset-free RMSE (median offset) of `output` against the truth
/// read `shift_s` later; `None` when no sample falls within the truth.
pub fn rmse_offset_free_shifted(
    output: &[AngleSample],
    truth: &[TruthSample],
    shift_s: f64,
) -> Option<f64> {
    let (first, last) = (truth.first()?.time_s, truth.last()?.time_s);
    let mut j = 0;
    let mut errors = Vec::with_capacity(output.len());
    for o in output {
        let t = o.time_s + shift_s;
        if !(first..=last).contains(&t) {
            continue;
        }
        while j + 1 < truth.len() && truth[j + 1].time_s < t {
            j += 1;
        }
        let (a, b) = (truth[j], truth[(j + 1).min(truth.len() - 1)]);
        let f = if b.time_s > a.time_s {
            ((t - a.time_s) / (b.time_s - a.time_s)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        errors.push(o.flexion_deg - (a.flexion_deg + f * (b.flexion_deg - a.flexion_deg)));
    }
    (!errors.is_empty()).then(|| offset_free(&errors).1)
}

/// The median of `errors` (not empty) and their RMSE about it, deg.
fn offset_free(errors: &[f64]) -> (f64, f64) {
    let mut sorted = errors.to_vec();
    sorted.sort_by(f64::total_cmp);
    let m = sorted[sorted.len() / 2];
    let n = errors.len() as f64;
    (
        m,
        (errors.iter().map(|e| (e - m) * (e - m)).sum::<f64>() / n).sqrt(),
    )
}

/// Runs of a still truth, as (start s, end s, value).
fn plateaus(truth: &[TruthSample], min_s: f64) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    let mut start = 0;
    for k in 1..=truth.len() {
        let ends =
            k == truth.len() || (truth[k].flexion_deg - truth[start].flexion_deg).abs() > 0.01;
        if ends {
            let (a, b) = (truth[start], truth[k - 1]);
            if b.time_s - a.time_s >= min_s {
                out.push((a.time_s, b.time_s, a.flexion_deg));
            }
            start = k;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_delayed_output_is_found_at_its_delay() {
        let truth: Vec<TruthSample> = (0..3000)
            .map(|k| {
                let time_s = k as f64 * 0.01;
                TruthSample {
                    time_s,
                    flexion_deg: 60.0 * (time_s * 2.0).sin(),
                }
            })
            .collect();
        // The output reads the truth 7 ms late, 3 deg off.
        let output: Vec<AngleSample> = truth
            .iter()
            .map(|t| AngleSample {
                time_s: t.time_s,
                flexion_deg: 3.0 + 60.0 * ((t.time_s - 0.007) * 2.0).sin(),
                deviation_deg: 0.0,
            })
            .collect();
        let at_zero = rmse_offset_free_shifted(&output, &truth, 0.0).unwrap();
        assert!(at_zero > 0.5, "{at_zero}");
        let (shift_s, rmse) = best_time_shift(&output, &truth, 0.05, 0.001).unwrap();
        assert!((shift_s + 0.007).abs() < 1e-9, "{shift_s}");
        assert!(rmse < 0.01, "{rmse}");
    }

    use super::*;

    fn series(values: &[(f64, f64)]) -> (Vec<AngleSample>, Vec<TruthSample>) {
        let out = values
            .iter()
            .map(|&(t, v)| AngleSample {
                time_s: t,
                flexion_deg: v,
                deviation_deg: 0.0,
            })
            .collect();
        let truth = values
            .iter()
            .map(|&(t, _)| TruthSample {
                time_s: t,
                flexion_deg: 10.0,
            })
            .collect();
        (out, truth)
    }

    #[test]
    fn either_sign_takes_the_negation_only_where_it_scores_better() {
        // A moving truth: the negated output fits it, offset aside.
        let truth: Vec<TruthSample> = (0..100)
            .map(|k| TruthSample {
                time_s: k as f64 * 0.01,
                flexion_deg: k as f64,
            })
            .collect();
        let negated: Vec<AngleSample> = truth
            .iter()
            .map(|t| AngleSample {
                time_s: t.time_s,
                flexion_deg: 5.0 - t.flexion_deg,
                deviation_deg: 0.0,
            })
            .collect();
        let (s, sign) = either_sign(&negated, &truth, 0.0);
        assert_eq!(sign, -1.0);
        assert!(s.rmse_offset_free_deg < 1e-9);
        // A still truth: either sign fits offset aside, so the reading as
        // it is, right but for noise, is kept.
        let (out, still) = series(&[(0.0, 10.1), (0.01, 9.9), (0.02, 10.0), (0.03, 10.05)]);
        let (s, sign) = either_sign(&out, &still, 0.0);
        assert_eq!(sign, 1.0);
        assert!(s.rmse_deg < 0.1, "{s:?}");
    }

    #[test]
    fn rmse_max_and_offset_free_by_hand() {
        // Errors 1, 1, 1, 4: RMSE sqrt(19/4), max 4, median (upper) 1, offset-free sqrt(9/4) = 1.5.
        let (out, truth) = series(&[(0.0, 11.0), (0.01, 11.0), (0.02, 11.0), (0.03, 14.0)]);
        let s = score(&out, &truth, 0.0);
        assert_eq!(s.matched, 4);
        assert!((s.rmse_deg - (19.0f64 / 4.0).sqrt()).abs() < 1e-12);
        assert_eq!(s.max_error_deg, 4.0);
        assert_eq!(s.median_offset_deg, 1.0);
        assert!((s.rmse_offset_free_deg - 1.5).abs() < 1e-12);
    }

    #[test]
    fn plateau_readings_use_the_middle_half() {
        let (out, truth) = series(&[
            (0.0, 50.0),
            (0.1, 11.0),
            (0.2, 11.0),
            (0.3, 12.0),
            (0.4, 50.0),
        ]);
        let s = score(&out, &truth, 0.3);
        assert_eq!(s.plateaus.len(), 1);
        let p = s.plateaus[0];
        assert_eq!((p.start_s, p.end_s, p.set_deg), (0.0, 0.4, 10.0));
        // Middle half: 0.1..=0.3 -> mean of 11, 11, 12.
        assert!((p.reading_deg - 34.0 / 3.0).abs() < 1e-12);
        assert!((s.plateau_mean_error_deg() - 4.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn unmatched_times_are_skipped() {
        let out = [AngleSample {
            time_s: 5.0,
            flexion_deg: 1.0,
            deviation_deg: 0.0,
        }];
        assert_eq!(
            score(
                &out,
                &[TruthSample {
                    time_s: 0.0,
                    flexion_deg: 0.0
                }],
                0.0
            )
            .matched,
            0
        );
    }
}
