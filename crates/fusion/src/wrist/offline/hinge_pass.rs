//! A one-axis joint on a whole trial: the hinge fit on the forward pass's
//! pairs, its axes made ready, and each pass's angle about the axis blended.

use super::blend::blend;
use crate::angles::wrap_180;
use crate::output::{AngleSample, AngleSeries, Quality, WristSample};
use crate::wrist::combine::ForearmAt;
use crate::wrist::hinge::{self, HeadingFilter, HeadingStep, HingeFit, HingeSample};
use crate::wrist::hinge_mounting::{HingeMounting, VERTICAL_COS};
use crate::wrist::sensor::SensorEstimate;
use alloc::vec::Vec;
use glam::DQuat;

/// Pairs the hinge fit takes at most (about one every 100 ms of a 10-minute trial).
const HINGE_FIT_SAMPLES: usize = 6000;

/// The hinge fit on the pass's pairs, thinned.
pub(super) fn fit_hinge(pairs: &[(SensorEstimate, ForearmAt)]) -> HingeFit {
    let mut thinning = HingeThinning::new(pairs.len());
    pairs.iter().for_each(|pair| thinning.push(pair));
    thinning.fit()
}

/// The pairs of a pass the hinge fit takes, as the pass gives them: at
/// most [`HINGE_FIT_SAMPLES`], evenly spaced.
pub(super) struct HingeThinning {
    stride: usize,
    seen: usize,
    expected: usize,
    samples: Vec<HingeSample>,
}

impl HingeThinning {
    /// For a pass of `pairs` pairs.
    pub(super) fn new(pairs: usize) -> Self {
        Self {
            stride: pairs.div_ceil(HINGE_FIT_SAMPLES).max(1),
            seen: 0,
            expected: pairs,
            samples: Vec::with_capacity(pairs.min(HINGE_FIT_SAMPLES)),
        }
    }

    pub(super) fn push(&mut self, (h, f): &(SensorEstimate, ForearmAt)) {
        if self.seen % self.stride == 0 {
            self.samples.push(HingeSample::of_pair(h, f));
        }
        self.seen += 1;
    }

    pub(super) fn fit(self) -> HingeFit {
        debug_assert_eq!(
            self.seen, self.expected,
            "the pass gave another number of pairs"
        );
        hinge::fit_axes(&self.samples)
    }
}

/// The first seconds whose poses set a forearm axis the motion did not
/// show, s.
const FOREARM_AXIS_FROM_S: f64 = 5.0;

/// A hinge's axes made ready for its angle, from the whole trial's pairs.
pub(super) fn hinge_mounting(
    fit: &HingeFit,
    pairs: &[(SensorEstimate, ForearmAt)],
) -> HingeMounting {
    let first_ms = pairs.first().map_or(0.0, |(h, _)| h.own_ms);
    let start: Vec<HingeSample> = pairs
        .iter()
        .take_while(|(h, _)| (h.own_ms - first_ms).abs() <= FOREARM_AXIS_FROM_S * 1000.0)
        .map(|(h, f)| HingeSample::of_pair(h, f))
        .collect();
    HingeMounting::of(fit, &start, pairs.iter().map(|(_, f)| f.orientation))
}

/// The hinge's angle at every hand sample: each pass's own, blended by
/// confidence as the two-axis model's are ([`blend`]).
pub(super) fn hinge_series(
    forward: &[(SensorEstimate, ForearmAt)],
    backward: &[(SensorEstimate, ForearmAt)],
    model: &HingeMounting,
) -> AngleSeries {
    let forward_pass = hinge_pass(forward, model, None);
    let reference = forward_pass.reference;
    let mut backward_pass = hinge_pass(backward, model, Some(reference)).samples;
    backward_pass.reverse();
    // Where the heading is never seen, each pass's zero is its own earth
    // frames' (no reading relates the two): the backward pass is brought to
    // the forward's by their median difference, or the blend's shifting
    // weights would turn that constant into a drift.
    let mut differences: Vec<f64> = forward_pass
        .samples
        .iter()
        .zip(&backward_pass)
        .map(|(f, b)| wrap_180(b.angle.flexion_deg - f.angle.flexion_deg))
        .collect();
    if !differences.is_empty() {
        let middle = differences.len() / 2;
        let (_, median, _) = differences.select_nth_unstable_by(middle, f64::total_cmp);
        let median = *median;
        for b in &mut backward_pass {
            b.angle.flexion_deg -= median;
        }
    }
    let mut series = blend(&forward_pass.samples, &backward_pass);
    if !model.near_nominal {
        // Zero at the trial's start.
        let zero = series.samples.first().map_or(0.0, |s| s.flexion_deg);
        for s in &mut series.samples {
            s.flexion_deg -= zero;
        }
    }
    for s in &mut series.samples {
        s.deviation_deg = 0.0;
    }
    series.caveats = model.caveats;
    let most = series.caveats.confidence_cap();
    for q in &mut series.quality {
        q.confidence = q.confidence.min(most);
    }
    series
}

struct HingePass {
    samples: Vec<WristSample>,
    /// The relative rotation (hand sensor to forearm sensor) the angle is
    /// measured from.
    reference: DQuat,
}

/// One pass's hinge angles: the heading offset filtered forwards and
/// smoothed backwards, flexion the turn about the forearm's axis of the
/// relative rotation since `reference` (the contract's zero, no turn,
/// where the mounting is near nominal; else the pass's most confident
/// pair near the start, or the one given).
fn hinge_pass(
    pairs: &[(SensorEstimate, ForearmAt)],
    model: &HingeMounting,
    reference: Option<DQuat>,
) -> HingePass {
    let axes = model.axes;
    let mut filter = HeadingFilter::default();
    let mut last_ms = pairs.first().map_or(0.0, |(h, _)| h.own_ms);
    let mut steps: Vec<HeadingStep> = pairs
        .iter()
        .map(|(h, f)| {
            let dt_s = ((h.own_ms - last_ms) / 1000.0).abs();
            last_ms = h.own_ms;
            filter.update(
                f.orientation * axes.forearm,
                h.orientation * axes.hand,
                dt_s,
            )
        })
        .collect();
    let observed = filter.observed();
    if observed {
        hinge::smooth(&mut steps);
    }
    let first_ms = pairs.first().map_or(0.0, |(h, _)| h.own_ms);
    let delta_at = |k: usize| if observed { steps[k].delta_rad } else { 0.0 };
    let relative = |k: usize| {
        let (h, f) = &pairs[k];
        f.orientation.inverse() * DQuat::from_rotation_z(delta_at(k)) * h.orientation
    };
    let variance_at = |k: usize| {
        if observed {
            steps[k].variance
        } else {
            // Never seen: the zero is the start's, and the offset wanders from there.
            hinge::drift_variance((pairs[k].0.own_ms - first_ms).abs() / 1000.0)
        }
    };
    let reference = reference.unwrap_or_else(|| {
        if model.near_nominal {
            DQuat::IDENTITY
        } else {
            let span = pairs
                .iter()
                .take_while(|(h, _)| (h.own_ms - first_ms).abs() <= REFERENCE_WITHIN_S * 1000.0)
                .count();
            let confidence = |k: usize| {
                let (h, f) = &pairs[k];
                h.quality.confidence
                    * f.quality.confidence
                    * hinge::heading_confidence(variance_at(k))
            };
            (0..span)
                .max_by(|&a, &b| confidence(a).total_cmp(&confidence(b)))
                .map_or(DQuat::IDENTITY, relative)
        }
    });
    let mut unwrap = crate::angles::Unwrapper::default();
    let samples = pairs
        .iter()
        .enumerate()
        .map(|(k, (h, f))| {
            let theta = hinge::twist_rad(relative(k) * reference.inverse(), axes.forearm);
            WristSample {
                angle: AngleSample {
                    time_s: h.time_s,
                    // The contract's flexion turns the hand about -y.
                    flexion_deg: unwrap.unwrap(-theta.to_degrees()),
                    deviation_deg: 0.0,
                },
                quality: Quality {
                    heading_unobserved: (f.orientation * axes.forearm).z.abs() >= VERTICAL_COS,
                    ..Quality::of_pair(&h.quality, &f.quality)
                        .times_confidence(hinge::heading_confidence(variance_at(k)))
                },
            }
        })
        .collect();
    HingePass { samples, reference }
}

/// The reference pose of an unknown mounting is the most confident pair
/// within this of a pass's start, s.
const REFERENCE_WITHIN_S: f64 = 10.0;
