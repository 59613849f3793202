//! Each sensor's estimator over the whole trial: the end biases, the
//! backward pass from them, the forward pass from what it found, each
//! hand estimate paired with the forearm at its instant.

use crate::input::{SensorSeries, StreamSample, TwoSensorInput};
use crate::wrist::combine::ForearmAt;
use crate::wrist::selfcal::SelfCalibration;
use crate::wrist::sensor::{SensorEstimate, SensorTracker};
use crate::wrist::WristParams;
use alloc::vec::Vec;
use glam::DVec3;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Direction {
    Forward,
    Backward,
}

/// The pairs of the backward pass (from each gyroscope's bias at the
/// trial's end) and of the forward pass after it (from the bias the
/// backward one found at the start), [forward, backward].
#[allow(clippy::type_complexity)]
pub(super) fn paired_passes(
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
    let clip_dps = crate::wrist::gyro_clip_dps(&input.scale);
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
pub(super) fn end_biases(
    input: &TwoSensorInput,
    params: &WristParams,
    calibrations: &[SelfCalibration; 2],
) -> [DVec3; 2] {
    let clip_dps = crate::wrist::gyro_clip_dps(&input.scale);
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
