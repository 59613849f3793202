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
//! placed roughly as the contract says), from every direction for an
//! unknown mounting. An estimate the motion did not show is not used. A
//! mounting found from every direction has its zeros set at the motion's
//! middle ([`axes::centred`]) and each pass's heading primed from what
//! follows (`primed_heading`).

use super::axes::{self, AxisEstimate, AxisParams, AxisSample};
use super::combine::{Combiner, ForearmAt};
use super::hinge::{self, HeadingFilter, HeadingStep, HingeAxes, HingeFit, HingeSample};
use super::mounting::Mounting;
use super::selfcal::{SelfCalibration, UnitEvidence};
use super::sensor::{SensorEstimate, SensorTracker};
use super::stream::WristStream;
use super::watch::NOMINAL_WITHIN_DEG;
use super::WristParams;
use crate::angles::wrap_180;
use crate::input::{SensorSeries, StreamSample, TwoSensorInput};
use crate::output::{AngleSample, AngleSeries, Caveats, Quality, WristSample};
use crate::vqf::VqfParams;
use alloc::vec::Vec;
use glam::{DQuat, DVec3};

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

#[derive(Clone, Copy, PartialEq, Eq)]
enum Direction {
    Forward,
    Backward,
}

/// The streaming form over the whole trial, in arrival order, each sensor
/// corrected from the start by what earlier trials of the same unit showed
/// of its errors ([hand, forearm], [`unit_evidence`]; empty evidence
/// corrects nothing); the caveats are those of the model it ended on. It
/// fits nothing itself: a fit from the poses seen so far needs 15 to 30 s
/// before it corrects more than it tilts, and on a trial of a few minutes
/// that start decides the error.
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
        .with_calibrations(calibrations);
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
    let (forward_pairs, backward_pairs) = paired_passes(input, params, &calibrations);
    let hinge = fit_hinge(&forward_pairs);
    if search != AxisSearch::None && hinge.is_hinge() {
        let model = HingeModel::of(&hinge, &forward_pairs);
        if model.vertical {
            // About a vertical axis the motion shows no heading, so no
            // gyroscope bias along it either: what the estimators learnt of
            // it in motion is noise (0.1 deg/s on the real yaw shaft, whose
            // raw rates drift 0.02 deg/s). Their biases come from rest alone.
            let rest_only = WristParams {
                vqf: VqfParams {
                    motion_bias_est_enabled: false,
                    ..params.vqf
                },
                ..*params
            };
            let (forward_pairs, backward_pairs) = paired_passes(input, &rest_only, &calibrations);
            return (hinge_series(&forward_pairs, &backward_pairs, &model), None);
        }
        if !model.near_nominal {
            return (hinge_series(&forward_pairs, &backward_pairs, &model), None);
        }
    }
    let mut caveats = Caveats {
        deviation_not_measured: hinge.is_hinge(),
        ..Caveats::default()
    };
    let fit = match search {
        AxisSearch::None => None,
        AxisSearch::Nominal => {
            let nominal = refine_axes(&forward_pairs, params, Mounting::NOMINAL);
            // The contract's mounting fits when the motion pinned axes near
            // it, or, where it pinned some directions only, when the
            // contract's axes explain the motion as well as a universal
            // joint must (the fit's drift along unseen directions is no
            // evidence against them).
            let near = |axis: DVec3, nominal: DVec3| {
                axis.dot(nominal).abs() >= libm::cos(NOMINAL_WITHIN_DEG.to_radians())
            };
            let fits = if nominal.identified {
                near(nominal.mounting.flexion_axis(), DVec3::Y)
                    && near(nominal.mounting.deviation_axis(), DVec3::Z)
            } else {
                nominal.residual_at(Mounting::NOMINAL) <= AxisParams::default().max_residual_deg
            };
            if fits || hinge.is_hinge() {
                Some(nominal)
            } else {
                let any = search_axes(&forward_pairs, params);
                caveats.sign_unknown = any.identified;
                caveats.mounting_not_identified = !any.identified;
                Some(if any.identified { any } else { nominal })
            }
        }
        AxisSearch::Any => Some(search_axes(&forward_pairs, params)),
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

/// Pairs the hinge fit takes at most (about one every 100 ms of a 10-minute trial).
const HINGE_FIT_SAMPLES: usize = 6000;

/// The hinge fit on the pass's pairs, thinned.
fn fit_hinge(pairs: &[(SensorEstimate, ForearmAt)]) -> HingeFit {
    let stride = pairs.len().div_ceil(HINGE_FIT_SAMPLES).max(1);
    let samples: Vec<HingeSample> = pairs
        .iter()
        .step_by(stride)
        .map(|(h, f)| HingeSample::of_pair(h, f))
        .collect();
    hinge::fit_axes(&samples)
}

/// A hinge's axes made ready for its angle.
struct HingeModel {
    axes: HingeAxes,
    /// The axes lie near the contract's flexion axis ([`super::watch::near_nominal`]).
    near_nominal: bool,
    /// The axis is within [`hinge::VERTICAL_DEG`] of vertical most of the time.
    vertical: bool,
}

/// The first seconds whose poses set a forearm axis the motion did not
/// show, s.
const FOREARM_AXIS_FROM_S: f64 = 5.0;

impl HingeModel {
    fn of(fit: &HingeFit, pairs: &[(SensorEstimate, ForearmAt)]) -> Self {
        // The first seconds' poses set a forearm axis the motion did not show.
        let first_ms = pairs.first().map_or(0.0, |(h, _)| h.own_ms);
        let start: Vec<HingeSample> = pairs
            .iter()
            .take_while(|(h, _)| (h.own_ms - first_ms).abs() <= FOREARM_AXIS_FROM_S * 1000.0)
            .map(|(h, f)| HingeSample::of_pair(h, f))
            .collect();
        let HingeAxes { forearm, hand } = super::watch::hinge_axes(fit, &start);
        let near_nominal = super::watch::near_nominal(fit, &HingeAxes { forearm, hand });
        let HingeAxes { forearm, hand } = if near_nominal {
            super::watch::contract_signs(HingeAxes { forearm, hand })
        } else {
            HingeAxes { forearm, hand }
        };
        let vertical_z = libm::cos(hinge::VERTICAL_DEG.to_radians());
        let vertical = pairs
            .iter()
            .filter(|(_, f)| (f.orientation * forearm).z.abs() >= vertical_z)
            .count()
            * 2
            > pairs.len();
        Self {
            axes: HingeAxes { forearm, hand },
            near_nominal,
            vertical,
        }
    }
}

/// The hinge's angle at every hand sample: each pass's own, blended by
/// confidence as the two-axis model's are ([`blend`]).
fn hinge_series(
    forward: &[(SensorEstimate, ForearmAt)],
    backward: &[(SensorEstimate, ForearmAt)],
    model: &HingeModel,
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
    series.caveats = Caveats {
        deviation_not_measured: true,
        sign_unknown: !model.near_nominal,
        heading_unobservable: model.vertical,
        ..Caveats::default()
    };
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
    model: &HingeModel,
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
    let vertical_z = libm::cos(hinge::VERTICAL_DEG.to_radians());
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
                    heading_unobserved: (f.orientation * axes.forearm).z.abs() >= vertical_z,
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

/// The pairs of the backward pass (from each gyroscope's bias at the
/// trial's end) and of the forward pass after it (from the bias the
/// backward one found at the start), [forward, backward].
#[allow(clippy::type_complexity)]
fn paired_passes(
    input: &TwoSensorInput,
    params: &WristParams,
    calibrations: &[SelfCalibration; 2],
) -> (
    Vec<(SensorEstimate, ForearmAt)>,
    Vec<(SensorEstimate, ForearmAt)>,
) {
    let end_biases = end_biases(input, params, calibrations);
    let backward = sensor_pass(
        input,
        params,
        calibrations,
        Direction::Backward,
        Some(end_biases.map(|b| -b)),
    );
    // A pass keeps its pairs alone (the hand's estimates are paired as
    // they come, the forearm's dropped after): a trial's memory is its pairs.
    let forward = sensor_pass(
        input,
        params,
        calibrations,
        Direction::Forward,
        Some(backward.biases.map(|b| -b)),
    );
    (forward.pairs, backward.pairs)
}

/// The two passes blended by confidence.
fn blend(forward: &[WristSample], backward: &[WristSample]) -> AngleSeries {
    let mut series = AngleSeries {
        samples: Vec::with_capacity(forward.len()),
        quality: Vec::with_capacity(forward.len()),
        caveats: Caveats::default(),
    };
    for (f, b) in forward.iter().zip(backward) {
        let (wf, wb) = (f.quality.confidence + 1e-6, b.quality.confidence + 1e-6);
        // The passes unwrap from opposite ends: bring the backward one to the forward one's turn.
        let flexion_b = f.angle.flexion_deg + wrap_180(b.angle.flexion_deg - f.angle.flexion_deg);
        let mix = |x: f64, y: f64| (wf * x + wb * y) / (wf + wb);
        let mut angle = f.angle;
        angle.flexion_deg = mix(f.angle.flexion_deg, flexion_b);
        angle.deviation_deg = mix(f.angle.deviation_deg, b.angle.deviation_deg);
        series.samples.push(angle);
        series.quality.push(Quality {
            rest: f.quality.rest || b.quality.rest,
            confidence: f.quality.confidence.max(b.quality.confidence),
            ..f.quality
        });
    }
    series
}

/// One pass: each hand estimate paired with the forearm at its instant,
/// in the pass's time order.
struct SensorPass {
    pairs: Vec<(SensorEstimate, ForearmAt)>,
    /// [hand, forearm] biases at the pass's end, rad/s (pass time direction).
    biases: [DVec3; 2],
}

/// Pairs each hand estimate, as the hand's estimator gives them, with the
/// forearm at its instant: interpolated between the forearm estimates
/// around it on the common time base, held at the ends.
struct Pairer<'a> {
    forearm: &'a [SensorEstimate],
    next: usize,
}

impl Pairer<'_> {
    fn pair(&mut self, h: SensorEstimate) -> (SensorEstimate, ForearmAt) {
        let forearm = self.forearm;
        while self.next < forearm.len() && forearm[self.next].aligned_ms < h.aligned_ms {
            self.next += 1;
        }
        let at = match self.next {
            0 => ForearmAt::from_estimate(&forearm[0], forearm[0].orientation),
            next if next == forearm.len() => {
                let last = &forearm[next - 1];
                ForearmAt::from_estimate(last, last.orientation)
            }
            next => {
                let (a, b) = (&forearm[next - 1], &forearm[next]);
                let f = if b.aligned_ms > a.aligned_ms {
                    (h.aligned_ms - a.aligned_ms) / (b.aligned_ms - a.aligned_ms)
                } else {
                    1.0
                };
                ForearmAt::between(a, b, f)
            }
        };
        (h, at)
    }
}

/// What the trial shows of each unit's errors, [hand, forearm]
/// ([`super::selfcal`]), each gyroscope's bias first taken as the
/// estimator finds it at the trial's end.
pub fn unit_evidence(input: &TwoSensorInput, params: &WristParams) -> [UnitEvidence; 2] {
    let clip_dps = super::gyro_clip_dps(&input.scale);
    let guesses = end_biases(input, params, &[SelfCalibration::default(); 2]);
    [(&input.hand, guesses[0]), (&input.forearm, guesses[1])]
        .map(|(series, bias_rad_s)| UnitEvidence::of_series(series, clip_dps, bias_rad_s / DEG))
}

/// Each sensor's estimator over its series in the given direction, from
/// the given [hand, forearm] biases when known. Backwards, time runs from
/// the end: times negated, rates negated, the same filter.
fn sensor_pass(
    input: &TwoSensorInput,
    params: &WristParams,
    calibrations: &[SelfCalibration; 2],
    direction: Direction,
    initial_biases: Option<[DVec3; 2]>,
) -> SensorPass {
    let clip_dps = super::gyro_clip_dps(&input.scale);
    let times: Vec<f64> = input.hand_time_s().collect();
    let tracker = |calibration: SelfCalibration, initial: Option<DVec3>| {
        let tracker = SensorTracker::new(*params, clip_dps).with_calibration(calibration);
        match initial {
            Some(bias) => tracker.with_initial_bias(bias),
            None => tracker,
        }
    };
    // The forearm's estimates are kept; the hand's are paired as they come.
    let mut forearm_tracker = tracker(calibrations[1], initial_biases.map(|b| b[1]));
    let mut forearm = Vec::with_capacity(input.forearm.len());
    track_pass(
        &input.forearm,
        &mut forearm_tracker,
        None,
        direction,
        &mut |e| forearm.push(e),
    );
    let mut hand_tracker = tracker(calibrations[0], initial_biases.map(|b| b[0]));
    let mut pairs = Vec::with_capacity(input.hand.len());
    if !forearm.is_empty() {
        let mut pairer = Pairer {
            forearm: &forearm,
            next: 0,
        };
        track_pass(
            &input.hand,
            &mut hand_tracker,
            Some(&times),
            direction,
            &mut |e| pairs.push(pairer.pair(e)),
        );
    }
    SensorPass {
        pairs,
        biases: [hand_tracker.bias_rad_s(), forearm_tracker.bias_rad_s()],
    }
}

/// Each sample of `series` in the pass's order through `tracker` (the
/// hand's with its output times), every estimate to `emit`.
fn track_pass(
    series: &SensorSeries,
    tracker: &mut SensorTracker,
    times: Option<&[f64]>,
    direction: Direction,
    emit: &mut impl FnMut(SensorEstimate),
) {
    let mut feed = |k: usize| {
        let time_s = times.map_or(0.0, |t| t[k]);
        tracker.push(take(series, k, direction), time_s, emit);
    };
    match direction {
        Direction::Forward => (0..series.len()).for_each(&mut feed),
        Direction::Backward => (0..series.len()).rev().for_each(&mut feed),
    }
    tracker.flush(emit);
}

/// The first pass needs only the biases at the trial's end: it runs over
/// the last this many seconds of each sensor (VQF learns a bias in less).
const END_BIAS_SPAN_S: f64 = 120.0;

/// Each gyroscope's bias at the trial's end, rad/s.
fn end_biases(
    input: &TwoSensorInput,
    params: &WristParams,
    calibrations: &[SelfCalibration; 2],
) -> [DVec3; 2] {
    let clip_dps = super::gyro_clip_dps(&input.scale);
    [
        (&input.hand, calibrations[0]),
        (&input.forearm, calibrations[1]),
    ]
    .map(|(series, calibration)| {
        let end_ms = series.timestamp_ms.last().copied().unwrap_or(0);
        let span_ms = (END_BIAS_SPAN_S * 1000.0) as i64;
        let first = series
            .timestamp_ms
            .partition_point(|&t| t < end_ms - span_ms);
        let mut tracker = SensorTracker::new(*params, clip_dps).with_calibration(calibration);
        for k in first..series.len() {
            tracker.push(series.stream_sample(k), 0.0, &mut |_| {});
        }
        tracker.flush(&mut |_| {});
        tracker.bias_rad_s()
    })
}

/// Sample `k` as the pass in `direction` takes it.
fn take(series: &SensorSeries, k: usize, direction: Direction) -> StreamSample {
    let s = series.stream_sample(k);
    match direction {
        Direction::Forward => s,
        // A gyroscope sample is the rate over the interval that ends at it:
        // going backwards, the step that arrives at sample k is turned by
        // sample k + 1's rate.
        Direction::Backward => StreamSample {
            own_ms: -s.own_ms,
            aligned_ms: -s.aligned_ms,
            gyro_dps: series.gyro_dps[(k + 1).min(series.len() - 1)].map(|v| -v),
            ..s
        },
    }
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

/// How far the heading is tracked ahead before being carried back to a
/// pass's start, s.
const PRIME_S: f64 = 60.0;

/// The heading offset at the first pair, as the tracker finds it when it
/// has followed the first [`PRIME_S`] and comes back. The first pair's
/// guess, no offset, is near when the sensors sit roughly as the contract
/// mounts them (both earth frames start from similar sensor poses). Mounted
/// in any way, they start with unrelated headings: on the benchmark's
/// random mountings the guess read the hand upside down (flexion -180,
/// deviation 50 where the truth was 0 and 0), a still start gave the
/// tracker no motion to leave it by, and it took 10 s of motion and more
/// to reach the truth.
fn primed_heading(
    pairs: &[(SensorEstimate, ForearmAt)],
    params: &WristParams,
    mounting: Mounting,
) -> Option<f64> {
    let first_ms = pairs.first()?.0.own_ms;
    let count = pairs
        .iter()
        .take_while(|(h, _)| (h.own_ms - first_ms).abs() <= PRIME_S * 1000.0)
        .count();
    let ahead = &pairs[..count];
    let mut forward = Combiner::new(*params, mounting);
    for (h, f) in ahead {
        forward.combine(h, f);
    }
    let mut back = Combiner::new(*params, mounting).with_heading(forward.heading_rad()?);
    for (h, f) in ahead.iter().rev() {
        back.combine(h, f);
    }
    back.heading_rad()
}

/// Samples the axis fit uses, ms apart: about 10 a second.
const AXIS_FIT_STRIDE_MS: f64 = 100.0;
/// The search from every direction first fits on samples this far apart.
const AXIS_SEARCH_STRIDE_MS: f64 = 250.0;
/// The search's first fits track each candidate's heading on pairs this
/// far apart, ms: the heading follows with a time constant of a second
/// ([`WristParams::heading_tau_s`]), which 20 pairs a second resolve.
const SCREEN_TRACK_MS: f64 = 50.0;
const DEG: f64 = core::f64::consts::PI / 180.0;
/// A second solution within this of the best one's residual makes it ambiguous, deg.
const AMBIGUOUS_WITHIN_DEG: f64 = 0.3;

/// Confident pairs, `stride_ms` apart, with the heading tracked under `mounting`.
fn axis_samples(
    pairs: &[(SensorEstimate, ForearmAt)],
    params: &WristParams,
    mounting: Mounting,
    stride_ms: f64,
) -> Vec<AxisSample> {
    let mut combiner = Combiner::new(*params, mounting);
    let mut next_ms = f64::NEG_INFINITY;
    let mut samples = Vec::new();
    for (h, f) in pairs {
        let confidence = combiner.track_heading(h, f);
        if h.own_ms >= next_ms && confidence > 0.5 {
            next_ms = h.own_ms + stride_ms;
            samples.push(AxisSample {
                time_s: h.own_ms / 1000.0,
                forearm: f.orientation,
                hand: h.orientation,
                heading_rad: combiner.heading_rad().unwrap_or(0.0),
            });
        }
    }
    samples
}

/// The axis fit from `start` (the knots start from the heading tracked
/// with `start`'s axes and are fitted with the axes).
fn refine_axes(
    pairs: &[(SensorEstimate, ForearmAt)],
    params: &WristParams,
    start: Mounting,
) -> AxisEstimate {
    let samples = axis_samples(pairs, params, start, AXIS_FIT_STRIDE_MS);
    axes::estimate(&samples, start, &AxisParams::default())
}

/// The search from every direction: a quick fit from each start on sparse
/// samples, the best refined, its zeros set at the middle of the motion
/// ([`axes::centred`]). Two different solutions that fit about as well
/// make the result ambiguous, so not identified.
fn search_axes(pairs: &[(SensorEstimate, ForearmAt)], params: &WristParams) -> AxisEstimate {
    let quick = AxisParams {
        iterations: 8,
        ..AxisParams::default()
    };
    let mut next_ms = f64::NEG_INFINITY;
    let screen: Vec<(SensorEstimate, ForearmAt)> = pairs
        .iter()
        .filter(|(h, _)| {
            let due = h.own_ms >= next_ms;
            if due {
                next_ms = h.own_ms + SCREEN_TRACK_MS;
            }
            due
        })
        .copied()
        .collect();
    let mut fits: Vec<AxisEstimate> = candidate_mountings()
        .into_iter()
        .map(|start| {
            let samples = axis_samples(&screen, params, start, AXIS_SEARCH_STRIDE_MS);
            axes::estimate(&samples, start, &quick)
        })
        .collect();
    fits.sort_by(|a, b| a.residual_deg.total_cmp(&b.residual_deg));
    let Some(best) = fits.iter().find(|f| f.identified).copied() else {
        return refine_axes(pairs, params, Mounting::NOMINAL);
    };
    // Any fit as good, identified or not (a flat direction is a family of
    // solutions), with other axes: the motion cannot tell them apart.
    let ambiguous = fits.iter().any(|f| {
        f.residual_deg <= best.residual_deg + AMBIGUOUS_WITHIN_DEG && !f.same_axes(&best, 10.0)
    });
    let mut refined = refine_axes(pairs, params, best.mounting);
    let samples = axis_samples(pairs, params, refined.mounting, AXIS_FIT_STRIDE_MS);
    refined.mounting = axes::centred(refined.mounting, &samples);
    if ambiguous {
        refined.ambiguous = true;
        refined.identified = false;
    }
    refined
}

/// Starting mountings for an unknown mounting: each sensor's joint axis
/// along one of 13 directions (the cube's axes, face and body diagonals;
/// a sign is no matter, the fit turns it), every combination.
fn candidate_mountings() -> Vec<Mounting> {
    let mut directions = Vec::new();
    for x in -1i8..=1 {
        for y in -1i8..=1 {
            for z in -1i8..=1 {
                let v = DVec3::new(x as f64, y as f64, z as f64);
                // One of each ± pair: the first non-zero component positive.
                let first = [x, y, z].into_iter().find(|&c| c != 0);
                if first == Some(1) {
                    directions.push(v.normalize());
                }
            }
        }
    }
    let mut out = Vec::with_capacity(directions.len() * directions.len());
    for &j1 in &directions {
        for &j2 in &directions {
            out.push(Mounting::from_axes(j1, j2));
        }
    }
    out
}

/// (is hand, index) for every sample, in order of the common time base.
fn merged_order(hand: &SensorSeries, forearm: &SensorSeries) -> Vec<(bool, usize)> {
    let mut order = Vec::with_capacity(hand.len() + forearm.len());
    let (mut i, mut j) = (0, 0);
    while i < hand.len() || j < forearm.len() {
        let hand_first =
            j == forearm.len() || (i < hand.len() && hand.aligned_ms[i] <= forearm.aligned_ms[j]);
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
