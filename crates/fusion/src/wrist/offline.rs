//! The wrist method on a whole trial: the streaming form run three times.
//! A first forward pass (the sensors alone) learns each gyroscope's bias by
//! the trial's end; a
//! backward pass (time reversed, so the trial's end is its start) starts
//! from that bias and learns it at the trial's start; a second forward pass
//! starts from there. The last two are blended sample by sample by their
//! confidence. Each pass is weakest where it has just started or just come
//! out of a gap or a saturation; the other is then usually at its best, so
//! the start-up transient and the recovery after a clipped burst mostly
//! disappear, and neither pass starts with an unknown bias.

use super::sensor::SensorTracker;
use super::stream::{WristSample, WristStream};
use super::WristParams;
use crate::angles::wrap_180;
use crate::input::{SensorSeries, StreamSample, TwoSensorInput};
use crate::output::{AngleSeries, Quality};
use alloc::vec::Vec;
use glam::DVec3;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Direction {
    Forward,
    Backward,
}

/// The streaming form over the whole trial, in arrival order.
pub fn run_streaming(input: &TwoSensorInput, params: &WristParams) -> Vec<WristSample> {
    pass(input, params, Direction::Forward, None).0
}

/// The offline form.
pub fn run(input: &TwoSensorInput, params: &WristParams) -> AngleSeries {
    let end_biases = end_biases(input, params);
    let (backward, start_biases) = pass(
        input,
        params,
        Direction::Backward,
        Some(end_biases.map(|b| -b)),
    );
    let (forward, _) = pass(
        input,
        params,
        Direction::Forward,
        Some(start_biases.map(|b| -b)),
    );
    let mut series = AngleSeries {
        samples: Vec::with_capacity(forward.len()),
        quality: Vec::with_capacity(forward.len()),
    };
    for (f, b) in forward.iter().zip(&backward) {
        let (wf, wb) = (f.quality.confidence + 1e-6, b.quality.confidence + 1e-6);
        // The passes unwrap from opposite ends: bring the backward one to the forward one's turn.
        let flexion_b = f.angle.flexion_deg + wrap_180(b.angle.flexion_deg - f.angle.flexion_deg);
        let blend = |x: f64, y: f64| (wf * x + wb * y) / (wf + wb);
        let mut angle = f.angle;
        angle.flexion_deg = blend(f.angle.flexion_deg, flexion_b);
        angle.deviation_deg = blend(f.angle.deviation_deg, b.angle.deviation_deg);
        series.samples.push(angle);
        series.quality.push(Quality {
            rest: f.quality.rest || b.quality.rest,
            confidence: f.quality.confidence.max(b.quality.confidence),
            ..f.quality
        });
    }
    series
}

/// Each gyroscope's bias at the trial's end, from a forward pass of the
/// sensors alone (no pairing needed for that).
fn end_biases(input: &TwoSensorInput, params: &WristParams) -> [DVec3; 2] {
    let clip_dps = super::gyro_clip_dps(&input.scale);
    [&input.hand, &input.forearm].map(|series| {
        let mut tracker = SensorTracker::new(*params, clip_dps);
        for k in 0..series.len() {
            tracker.push(series.stream_sample(k), 0.0, &mut |_| {});
        }
        tracker.flush(&mut |_| {});
        tracker.bias_rad_s()
    })
}

/// One pass, from the given [hand, forearm] gyroscope biases when known
/// (rad/s, in the pass's own time direction): its outputs in hand-sample order and the
/// biases it ends with. Backwards, time runs from the end: times negated,
/// rates negated, the same filter.
fn pass(
    input: &TwoSensorInput,
    params: &WristParams,
    direction: Direction,
    initial_biases: Option<[DVec3; 2]>,
) -> (Vec<WristSample>, [DVec3; 2]) {
    let (hand, forearm) = (&input.hand, &input.forearm);
    if hand.is_empty() || forearm.is_empty() {
        return (Vec::new(), initial_biases.unwrap_or([DVec3::ZERO; 2]));
    }
    let clip_dps = super::gyro_clip_dps(&input.scale);
    let mut stream = WristStream::new(*params, clip_dps);
    if let Some([hand_bias, forearm_bias]) = initial_biases {
        stream = stream.with_initial_biases(hand_bias, forearm_bias);
    }
    let times: Vec<f64> = input.hand_time_s().collect();
    let mut out = Vec::with_capacity(hand.len());
    let take = |series: &SensorSeries, k: usize| {
        let s = series.stream_sample(k);
        match direction {
            Direction::Forward => s,
            // A gyroscope sample is the rate over the interval that ends at
            // it: going backwards, the step that arrives at sample k is
            // turned by sample k + 1's rate.
            Direction::Backward => StreamSample {
                own_ms: -s.own_ms,
                aligned_ms: -s.aligned_ms,
                gyro_dps: series.gyro_dps[(k + 1).min(series.len() - 1)].map(|v| -v),
                ..s
            },
        }
    };
    // Both streams merged by their common time base.
    let order = merged_order(hand, forearm);
    let mut feed = |&(is_hand, k): &(bool, usize)| {
        if is_hand {
            stream.push_hand(take(hand, k), times[k], &mut |w| out.push(w));
        } else {
            stream.push_forearm(take(forearm, k), &mut |w| out.push(w));
        }
    };
    match direction {
        Direction::Forward => order.iter().for_each(&mut feed),
        Direction::Backward => order.iter().rev().for_each(&mut feed),
    }
    stream.flush(&mut |w| out.push(w));
    if direction == Direction::Backward {
        out.reverse();
    }
    let biases = [stream.hand.bias_rad_s(), stream.forearm.bias_rad_s()];
    (out, biases)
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
