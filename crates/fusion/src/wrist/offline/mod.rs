//! The wrist method on a whole trial. Each sensor's estimator runs three
//! times: forwards over the last two minutes to learn its gyroscope's bias
//! by the trial's end;
//! backwards in time (the trial's end is its start) from that bias, which
//! learns the bias at the trial's start; and forwards again from there.
//! The last two are paired with the other sensor (interpolated at each hand
//! sample, looking both ways), combined ([`super::combine`]) and blended
//! sample by sample by their confidence: each pass is weakest where it has
//! just started or come out of a gap or a saturation, where the other is
//! usually at its best, and neither starts with an unknown bias.
//!
//! Between pairing and combining, the joint's axes are fitted to the
//! motion ([`super::axes`]): from the nominal mounting for `best` (sensors
//! placed roughly as the contract says), from every direction
//! ([`super::search`], shared with the live form) for an unknown
//! mounting. An estimate the motion did not show is not used. A mounting
//! found from every direction has its zeros set at the motion's middle
//! ([`axes::centred`]) and each pass's heading primed from what follows
//! ([`primed_heading`]).
//!
//! | file | owns |
//! | --- | --- |
//! | `lean.rs` | the common case, a two-axis joint whose nominal mounting fits, with no pairs kept |
//! | `blend.rs` | the two passes blended by confidence |
//! | `passes.rs` | each sensor's estimator over the trial, both ways, and the pairs |
//! | `hinge_pass.rs` | a one-axis joint: its fit, axes and each pass's angle about them |

mod blend;
mod hinge_pass;
mod lean;
mod passes;

use super::axes::{AxisEstimate, AxisParams};
use super::combine::{Combiner, ForearmAt};
use super::hinge_mounting::NOMINAL_WITHIN_DEG;
use super::mounting::Mounting;
use super::search::{primed_heading, refine_axes, search_axes};
use super::selfcal::{SelfCalibration, UnitEvidence};
use super::sensor::SensorEstimate;
use super::stream::WristStream;
use super::WristParams;
use crate::input::{SensorSeries, TwoSensorInput};
use crate::output::{AngleSeries, Caveats, WristSample};
use crate::vqf::VqfParams;
use alloc::vec::Vec;
use blend::blend;
use glam::DVec3;
use hinge_pass::{fit_hinge, hinge_mounting, hinge_series};
use lean::{lean, lean_plan};
use passes::{end_biases, Passes};

const DEG: f64 = core::f64::consts::PI / 180.0;

/// Where the axis fit starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AxisSearch {
    /// Keep the nominal mounting.
    None,
    /// From the nominal mounting (sensors misplaced by up to about 20 deg).
    Nominal,
    /// From every direction (a mounting that is not known at all).
    Any,
}

/// The streaming form over the whole trial, in arrival order, each sensor
/// corrected from the start by what earlier trials of the same unit showed
/// of its errors ([hand, forearm], [`unit_evidence`]; empty evidence
/// corrects nothing); the caveats are those of the model it ended on. It
/// fits no accelerometer itself: a fit from the poses seen so far needs 15
/// to 30 s before it corrects more than it tilts, and on a trial of a few
/// minutes that start decides the error. Each gyroscope's scale it learns
/// as it goes, along the axes the history has not shown.
pub(crate) fn run_streaming(
    input: &TwoSensorInput,
    params: &WristParams,
    history: &[UnitEvidence; 2],
) -> AngleSeries {
    let (hand, forearm) = (&input.hand, &input.forearm);
    if hand.is_empty() || forearm.is_empty() {
        return AngleSeries::default();
    }
    let calibrations = [&history[0], &history[1]].map(|h| h.calibration());
    let mut stream = WristStream::new(*params, super::gyro_clip_dps(&input.scale))
        .with_calibrations(calibrations)
        .learning_unseen_scales();
    let times: Vec<f64> = input.hand_time_s().collect();
    let mut out = Vec::with_capacity(hand.len());
    for (is_hand, k) in merged_order(hand, forearm) {
        if is_hand {
            stream.push_hand(hand.stream_sample(k), times[k], &mut |w| out.push(w));
        } else {
            stream.push_forearm(forearm.stream_sample(k), &mut |w| out.push(w));
        }
    }
    stream.flush(&mut |w| out.push(w));
    AngleSeries {
        samples: out.iter().map(|w| w.angle).collect(),
        quality: out.iter().map(|w| w.quality).collect(),
        caveats: stream.caveats(),
    }
}

/// The offline form with the chosen axis fit, each sensor corrected by
/// what this trial and earlier trials of the same unit ([hand, forearm],
/// [`unit_evidence`]) show of its errors; also the fit (`None` when not
/// searched or the trial is empty).
pub(crate) fn run(
    input: &TwoSensorInput,
    params: &WristParams,
    search: AxisSearch,
    history: &[UnitEvidence; 2],
) -> (AngleSeries, Option<AxisEstimate>) {
    if input.hand.is_empty() || input.forearm.is_empty() {
        return (AngleSeries::default(), None);
    }
    let mut evidence = unit_evidence(input, params);
    for (own, earlier) in evidence.iter_mut().zip(history) {
        own.merge(earlier);
    }
    let calibrations = evidence.map(|e| e.calibration());
    let passes = Passes::new(input, params, &calibrations);
    if search != AxisSearch::Any {
        if let Some(plan) = lean_plan(&passes, params, search) {
            return (lean(&passes, params, &plan), plan.fit);
        }
    }
    run_on_pairs(&passes, params, search)
}

/// The offline form on both passes' pairs held whole: what a hinge, a
/// search and the lean plan's fallbacks need.
fn run_on_pairs(
    passes: &Passes,
    params: &WristParams,
    search: AxisSearch,
) -> (AngleSeries, Option<AxisEstimate>) {
    let (forward_pairs, backward_pairs) = passes.collect();
    let hinge = fit_hinge(&forward_pairs);
    if search != AxisSearch::None && hinge.is_hinge() {
        let model = hinge_mounting(&hinge, &forward_pairs);
        // About a vertical axis the motion shows no heading, so no
        // gyroscope bias along it either: what the estimators learnt of it
        // in motion is noise (0.1 deg/s on the real yaw shaft, whose raw
        // rates drift 0.02 deg/s). Their biases then come from rest alone.
        let (forward_pairs, backward_pairs) = if model.caveats.heading_unobservable {
            let rest_only = WristParams {
                vqf: VqfParams {
                    motion_bias_est_enabled: false,
                    ..params.vqf
                },
                ..*params
            };
            drop((forward_pairs, backward_pairs));
            passes.with_params(&rest_only).collect()
        } else {
            (forward_pairs, backward_pairs)
        };
        return (hinge_series(&forward_pairs, &backward_pairs, &model), None);
    }
    let (fit, fitted) = universal_fit(&forward_pairs, params, search);
    let mut caveats = Caveats {
        // A hinge reaches here only where no axis fit was asked for
        // (`AxisSearch::None`): the two-axis model's deviation is then not
        // measured either.
        deviation_not_measured: hinge.is_hinge(),
        ..fitted
    };
    let mounting = fit
        .filter(|f| f.identified)
        .map_or(Mounting::NOMINAL, |f| f.mounting);
    // A mounting found from every direction leaves the first pair's
    // heading guess (no offset) far off: each pass starts primed instead.
    let primed =
        fit.is_some_and(|f| f.identified) && (search == AxisSearch::Any || caveats.sign_unknown);
    let forward = combine_all(&forward_pairs, params, mounting, primed);
    drop(forward_pairs);
    let mut backward = combine_all(&backward_pairs, params, mounting, primed);
    drop(backward_pairs);
    backward.reverse();
    let mut series = blend(&forward, &backward);
    caveats.zero_unknown = !caveats.sign_unknown && !mounting.zero_known();
    let most = caveats.confidence_cap();
    for q in &mut series.quality {
        q.confidence = q.confidence.min(most);
    }
    series.caveats = caveats;
    (series, fit)
}

/// The universal joint's axes fitted to `forward_pairs` from where `search`
/// says, and what that leaves unknown (a mounting found from every
/// direction: its sign; none found: the mounting).
fn universal_fit(
    forward_pairs: &[(SensorEstimate, ForearmAt)],
    params: &WristParams,
    search: AxisSearch,
) -> (Option<AxisEstimate>, Caveats) {
    let mut caveats = Caveats::default();
    let fit = match search {
        AxisSearch::None => None,
        AxisSearch::Nominal => {
            let nominal = refine_axes(forward_pairs, params, Mounting::NOMINAL);
            if nominal_fits(&nominal) {
                Some(nominal)
            } else {
                let any = search_axes(forward_pairs, params);
                caveats.sign_unknown = any.identified;
                caveats.mounting_not_identified = !any.identified;
                Some(if any.identified { any } else { nominal })
            }
        }
        AxisSearch::Any => Some(search_axes(forward_pairs, params)),
    };
    (fit, caveats)
}

/// The universal joint's axes fitted to a whole trial from where `search`
/// says, whatever joint model its angles follow (a hinge's included: the
/// fit then says the motion shows no mounting); `None` when not searched
/// or the trial is empty.
pub(crate) fn universal_axes(
    input: &TwoSensorInput,
    params: &WristParams,
    search: AxisSearch,
) -> Option<AxisEstimate> {
    if input.hand.is_empty() || input.forearm.is_empty() {
        return None;
    }
    let calibrations = unit_evidence(input, params).map(|e| e.calibration());
    let (forward_pairs, _) = Passes::new(input, params, &calibrations).collect();
    universal_fit(&forward_pairs, params, search).0
}

/// The contract's mounting fits when the motion pinned axes near it, or,
/// where it pinned some directions only, when the contract's axes explain
/// the motion as well as a universal joint must (the fit's drift along
/// unseen directions is no evidence against them).
fn nominal_fits(nominal: &AxisEstimate) -> bool {
    let near = |axis: DVec3, nominal: DVec3| {
        axis.dot(nominal).abs() >= libm::cos(NOMINAL_WITHIN_DEG.to_radians())
    };
    if nominal.identified {
        near(nominal.mounting.flexion_axis(), DVec3::Y)
            && near(nominal.mounting.deviation_axis(), DVec3::Z)
    } else {
        nominal.residual_at(Mounting::NOMINAL) <= AxisParams::default().max_residual_deg
    }
}

/// What the trial shows of each unit's errors, [hand, forearm]
/// (`selfcal`), each gyroscope's bias first taken as the
/// estimator finds it at the trial's end.
pub fn unit_evidence(input: &TwoSensorInput, params: &WristParams) -> [UnitEvidence; 2] {
    let clip_dps = super::gyro_clip_dps(&input.scale);
    let guesses = end_biases(input, params, &[SelfCalibration::default(); 2]);
    [(&input.hand, guesses[0]), (&input.forearm, guesses[1])]
        .map(|(series, bias_rad_s)| UnitEvidence::of_series(series, clip_dps, bias_rad_s / DEG))
}

/// The pairs combined in order, the heading from the first pair's guess
/// or `primed` ([`primed_heading`]).
fn combine_all(
    pairs: &[(SensorEstimate, ForearmAt)],
    params: &WristParams,
    mounting: Mounting,
    primed: bool,
) -> Vec<WristSample> {
    let mut combiner = Combiner::new(*params, mounting);
    if let Some(delta) = primed
        .then(|| primed_heading(pairs, params, mounting))
        .flatten()
    {
        combiner = combiner.with_heading(delta);
    }
    pairs.iter().map(|(h, f)| combiner.combine(h, f)).collect()
}

/// (is hand, index) for every sample, in order of the common time base.
fn merged_order(hand: &SensorSeries, forearm: &SensorSeries) -> Vec<(bool, usize)> {
    let mut order = Vec::with_capacity(hand.len() + forearm.len());
    let (mut i, mut j) = (0, 0);
    while i < hand.len() || j < forearm.len() {
        let hand_first =
            j == forearm.len() || (i < hand.len() && hand.aligned_ms(i) <= forearm.aligned_ms(j));
        if hand_first {
            order.push((true, i));
            i += 1;
        } else {
            order.push((false, j));
            j += 1;
        }
    }
    order
}
