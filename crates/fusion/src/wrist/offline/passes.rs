//! Each sensor's estimator over the whole trial: the end biases, the
//! backward pass from them, the forward pass from what it found, each
//! hand estimate paired with the forearm at its instant as the two
//! estimators go, so a pass holds a few estimates, not the trial's.

use crate::input::{SensorSeries, StreamSample, TwoSensorInput};
use crate::wrist::combine::ForearmAt;
use crate::wrist::selfcal::SelfCalibration;
use crate::wrist::sensor::{SensorEstimate, SensorTracker};
use crate::wrist::WristParams;
use alloc::collections::VecDeque;
use alloc::vec::Vec;
use glam::DVec3;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Direction {
    Forward,
    Backward,
}

/// A pair as a pass gives it: the hand's estimate and the forearm at its instant.
pub(super) type Pair = (SensorEstimate, ForearmAt);

/// The two passes over a trial, run as often as their users need them:
/// each run gives the same pairs. The backward pass starts from each
/// gyroscope's bias at the trial's end; the forward pass from the bias
/// the backward one found at the start.
pub(super) struct Passes<'a> {
    input: &'a TwoSensorInput,
    params: WristParams,
    calibrations: [SelfCalibration; 2],
    end_biases: [DVec3; 2],
    start_biases: [DVec3; 2],
}

impl<'a> Passes<'a> {
    /// Learns the end biases, and the start biases from each sensor's
    /// estimator run backwards alone (a bias needs no pairs).
    pub(super) fn new(
        input: &'a TwoSensorInput,
        params: &WristParams,
        calibrations: &[SelfCalibration; 2],
    ) -> Self {
        let mut passes = Passes {
            input,
            params: *params,
            calibrations: *calibrations,
            end_biases: end_biases(input, params, calibrations),
            start_biases: [DVec3::ZERO; 2],
        };
        passes.start_biases = [0, 1].map(|k| {
            let mut feed = passes.feed(k, Direction::Backward);
            while feed.next().is_some() {}
            -feed.tracker.bias_rad_s()
        });
        passes
    }

    /// The backward pass, each pair to `pair` in reverse time order.
    pub(super) fn backward(&self, pair: &mut impl FnMut(&Pair)) {
        sensor_pass(self, Direction::Backward, pair);
    }

    /// The forward pass, each pair to `pair` in time order.
    pub(super) fn forward(&self, pair: &mut impl FnMut(&Pair)) {
        sensor_pass(self, Direction::Forward, pair);
    }

    /// Sensor `k`'s (0 hand, 1 forearm) estimates in `direction`, from
    /// the bias the pass in that direction starts with.
    fn feed(&self, k: usize, direction: Direction) -> EstimateFeed<'a> {
        let bias = match direction {
            // Backwards, time runs from the end: the bias is negated.
            Direction::Backward => -self.end_biases[k],
            Direction::Forward => self.start_biases[k],
        };
        let clip_dps = crate::wrist::gyro_clip_dps(&self.input.scale);
        EstimateFeed {
            series: [&self.input.hand, &self.input.forearm][k],
            tracker: SensorTracker::new(self.params, clip_dps)
                .with_calibration(self.calibrations[k])
                .with_initial_bias(bias),
            direction,
            pushed: 0,
            made: VecDeque::new(),
            flushed: false,
        }
    }

    /// Both passes' pairs, each in its own time order: [forward, backward].
    pub(super) fn collect(&self) -> (Vec<Pair>, Vec<Pair>) {
        let mut backward = Vec::with_capacity(self.pair_count());
        self.backward(&mut |p| backward.push(*p));
        let mut forward = Vec::with_capacity(self.pair_count());
        self.forward(&mut |p| forward.push(*p));
        (forward, backward)
    }

    /// How many pairs a pass gives: one per hand sample, none without a forearm.
    pub(super) fn pair_count(&self) -> usize {
        if self.input.forearm.is_empty() {
            0
        } else {
            self.input.hand.len()
        }
    }

    /// The same passes with other estimator settings.
    pub(super) fn with_params(&self, params: &WristParams) -> Passes<'a> {
        Passes::new(self.input, params, &self.calibrations)
    }
}

/// A sensor's estimates in the pass's order, made as they are asked for.
struct EstimateFeed<'a> {
    series: &'a SensorSeries,
    tracker: SensorTracker,
    direction: Direction,
    /// Samples pushed so far.
    pushed: usize,
    made: VecDeque<SensorEstimate>,
    flushed: bool,
}

impl EstimateFeed<'_> {
    fn next(&mut self) -> Option<SensorEstimate> {
        while self.made.is_empty() && !self.flushed {
            let made = &mut self.made;
            if self.pushed < self.series.len() {
                let k = match self.direction {
                    Direction::Forward => self.pushed,
                    Direction::Backward => self.series.len() - 1 - self.pushed,
                };
                self.pushed += 1;
                let sample = take(self.series, k, self.direction);
                self.tracker.push(sample, 0.0, &mut |e| made.push_back(e));
            } else {
                self.tracker.flush(&mut |e| made.push_back(e));
                self.flushed = true;
            }
        }
        self.made.pop_front()
    }
}

/// Pairs each hand estimate, as the hand's estimator gives them, with the
/// forearm at its instant: interpolated between the forearm estimates
/// around it on the common time base, held at the ends.
struct Pairer<'a> {
    forearm: EstimateFeed<'a>,
    /// The last forearm estimate before the hand's instant.
    before: Option<SensorEstimate>,
    /// The first at or after it (`None` past the forearm's end).
    after: Option<SensorEstimate>,
}

impl Pairer<'_> {
    fn pair(&mut self, h: SensorEstimate) -> Pair {
        while let Some(a) = self.after.filter(|a| a.aligned_ms < h.aligned_ms) {
            self.before = Some(a);
            self.after = self.forearm.next();
        }
        let at = match (self.before, self.after) {
            (Some(a), Some(b)) => {
                let f = if b.aligned_ms > a.aligned_ms {
                    (h.aligned_ms - a.aligned_ms) / (b.aligned_ms - a.aligned_ms)
                } else {
                    1.0
                };
                ForearmAt::between(&a, &b, f)
            }
            (Some(e), None) | (None, Some(e)) => ForearmAt::from_estimate(&e, e.orientation),
            (None, None) => unreachable!("a pairer starts with a forearm estimate"),
        };
        (h, at)
    }
}

/// Each sensor's estimator over its series in the given direction, from
/// the pass's biases, every pair to `pair`. Backwards, time runs from the
/// end: times negated, rates negated, the same filter.
fn sensor_pass(passes: &Passes, direction: Direction, pair: &mut impl FnMut(&Pair)) {
    let mut forearm = passes.feed(1, direction);
    let Some(first) = forearm.next() else {
        return;
    };
    let mut pairer = Pairer {
        forearm,
        before: None,
        after: Some(first),
    };
    // The hand's estimator, fed in the pass's order with each sample's output time.
    let EstimateFeed {
        series: hand,
        mut tracker,
        ..
    } = passes.feed(0, direction);
    let first_ms = hand.timestamp_ms.first().copied().unwrap_or(0);
    let mut emit = |e: SensorEstimate| pair(&pairer.pair(e));
    let mut push = |k: usize| {
        let time_s = (hand.timestamp_ms[k] - first_ms) as f64 / 1000.0;
        tracker.push(take(hand, k, direction), time_s, &mut emit);
    };
    match direction {
        Direction::Forward => (0..hand.len()).for_each(&mut push),
        Direction::Backward => (0..hand.len()).rev().for_each(&mut push),
    }
    tracker.flush(&mut emit);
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
            gyro_dps: series.gyro_dps((k + 1).min(series.len() - 1)).map(|v| -v),
            ..s
        },
    }
}
