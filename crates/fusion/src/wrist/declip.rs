//! Rebuilding a gyroscope's clipped peaks. The MPU-9150 is set to ±250
//! deg/s; a shaken hand exceeds that, and every clipped sample under-reads
//! the rotation, an error the integration keeps. Each clipped run of one
//! axis is bridged by a least-squares parabola through the unclipped samples
//! on either side (a rate's peak is smooth), never below the clip level.
//!
//! Streaming: a sample is released as soon as the run it belongs to has
//! ended and been bridged, so the delay is the run's length plus two
//! samples; a run longer than `max_run` samples is released as clipped.

use crate::input::StreamSample;
use alloc::collections::VecDeque;
use glam::{DMat3, DVec3};

/// One sample on its way through a sensor's pipeline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timed {
    pub sample: StreamSample,
    /// The contract's output time (hand samples), s.
    pub time_s: f64,
    /// Some axis read at the clip level.
    pub saturated: bool,
}

/// Unclipped samples used on each side of a run.
const CONTEXT: usize = 2;
/// A rebuilt peak is believed up to this many times the clip level.
const MAX_PEAK_RATIO: f64 = 2.0;

#[derive(Clone, Debug)]
pub struct Declipper {
    clip_dps: f64,
    max_run: usize,
    /// The last samples released (context for the next run).
    history: VecDeque<Timed>,
    /// Samples held until their run can be bridged.
    pending: VecDeque<Timed>,
}

impl Declipper {
    /// `clip_dps`: the level at which the gyroscope saturates.
    pub fn new(clip_dps: f64, max_run: usize) -> Self {
        Self {
            clip_dps,
            max_run: max_run.max(1),
            history: VecDeque::with_capacity(CONTEXT + 1),
            pending: VecDeque::new(),
        }
    }

    /// The gyroscope's full scale, deg/s.
    pub fn clip_dps(&self) -> f64 {
        self.clip_dps
    }

    fn clipped(&self, value: f64) -> bool {
        value.abs() >= self.clip_dps
    }

    pub fn push(&mut self, sample: StreamSample, time_s: f64, out: &mut impl FnMut(Timed)) {
        let saturated = sample.gyro_dps.iter().any(|&v| self.clipped(v));
        let item = Timed {
            sample,
            time_s,
            saturated,
        };
        if self.pending.is_empty() && !saturated {
            self.release(item, out);
            return;
        }
        self.pending.push_back(item);
        let clean_tail = self
            .pending
            .iter()
            .rev()
            .take_while(|t| !t.saturated)
            .count();
        if clean_tail >= CONTEXT || self.pending.len() > self.max_run + CONTEXT {
            self.bridge_runs();
            while let Some(item) = self.pending.pop_front() {
                self.release(item, out);
            }
        }
    }

    /// Releases everything held (the end of a trial).
    pub fn flush(&mut self, out: &mut impl FnMut(Timed)) {
        self.bridge_runs();
        while let Some(item) = self.pending.pop_front() {
            self.release(item, out);
        }
    }

    fn release(&mut self, item: Timed, out: &mut impl FnMut(Timed)) {
        if self.history.len() == CONTEXT {
            self.history.pop_front();
        }
        self.history.push_back(item);
        out(item);
    }

    /// Bridges every clipped run in `pending` that has clean samples on both sides.
    fn bridge_runs(&mut self) {
        let offset = self.history.len();
        let len = offset + self.pending.len();
        for axis in 0..3 {
            let mut k = offset;
            while k < len {
                if !self.clipped(self.at(k).sample.gyro_dps[axis]) {
                    k += 1;
                    continue;
                }
                let start = k;
                while k < len && self.clipped(self.at(k).sample.gyro_dps[axis]) {
                    k += 1;
                }
                self.bridge(axis, start, k);
            }
        }
    }

    /// Sample `k` of history followed by pending.
    fn at(&self, k: usize) -> &Timed {
        if k < self.history.len() {
            &self.history[k]
        } else {
            &self.pending[k - self.history.len()]
        }
    }

    /// Bridges run `start..end` (indices into history + pending) of one axis.
    fn bridge(&mut self, axis: usize, start: usize, end: usize) {
        let len = self.history.len() + self.pending.len();
        if end - start > self.max_run {
            return;
        }
        let clean = |k: &usize| !self.clipped(self.at(*k).sample.gyro_dps[axis]);
        let before = (start.saturating_sub(CONTEXT)..start).filter(clean);
        let after = (end..(end + CONTEXT).min(len)).filter(clean);
        let points: heapless_points::Points = before.chain(after).collect();
        if points.count < 3 || !points.iter().any(|k| k < start) || !points.iter().any(|k| k >= end)
        {
            return;
        }
        let centre_ms = self.at(start).sample.own_ms;
        let t_s = |this: &Self, k: usize| (this.at(k).sample.own_ms - centre_ms) / 1000.0;
        // Least squares for v = a + b t + c t^2: the normal equations.
        let mut normal = DMat3::ZERO;
        let mut rhs = DVec3::ZERO;
        for k in points.iter() {
            let t = t_s(self, k);
            let basis = DVec3::new(1.0, t, t * t);
            normal += DMat3::from_cols(basis * basis.x, basis * basis.y, basis * basis.z);
            rhs += basis * self.at(k).sample.gyro_dps[axis];
        }
        if normal.determinant().abs() < 1e-18 {
            return;
        }
        let coefficients = normal.inverse() * rhs;
        for k in start..end {
            let tk = t_s(self, k);
            let fitted = coefficients.dot(DVec3::new(1.0, tk, tk * tk));
            let clipped = self.at(k).sample.gyro_dps[axis];
            let magnitude = fitted
                .abs()
                .clamp(self.clip_dps, MAX_PEAK_RATIO * self.clip_dps);
            let value = magnitude.copysign(clipped);
            let slot = k - self.history.len();
            self.pending[slot].sample.gyro_dps[axis] = value;
        }
    }
}

/// A fixed-size list of sample indices (at most `2 * CONTEXT`), so bridging allocates nothing.
mod heapless_points {
    use super::CONTEXT;

    pub struct Points {
        pub indices: [usize; 2 * CONTEXT],
        pub count: usize,
    }

    impl Points {
        pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
            self.indices[..self.count].iter().copied()
        }
    }

    impl FromIterator<usize> for Points {
        fn from_iter<I: IntoIterator<Item = usize>>(iter: I) -> Self {
            let mut points = Points {
                indices: [0; 2 * CONTEXT],
                count: 0,
            };
            for k in iter.into_iter().take(2 * CONTEXT) {
                points.indices[points.count] = k;
                points.count += 1;
            }
            points
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;

    fn sample(k: usize, rate: f64) -> StreamSample {
        StreamSample {
            own_ms: 10.0 * k as f64,
            aligned_ms: 10.0 * k as f64,
            accel_g: [0.0, 0.0, 1.0],
            gyro_dps: [rate, 0.0, 0.0],
        }
    }

    fn run(rates: &[f64], clip: f64) -> Vec<Timed> {
        let mut d = Declipper::new(clip, 12);
        let mut out = Vec::new();
        for (k, &r) in rates.iter().enumerate() {
            d.push(sample(k, r.clamp(-clip, clip)), 0.0, &mut |t| out.push(t));
        }
        d.flush(&mut |t| out.push(t));
        out
    }

    #[test]
    fn rebuilds_a_clipped_sine_peak_and_keeps_order() {
        // 340 deg/s peaks at 6 Hz, sampled at 100 Hz, clipped at 250.
        let truth: Vec<f64> = (0..60)
            .map(|k| 340.0 * (core::f64::consts::TAU * 6.0 * k as f64 * 0.01).sin())
            .collect();
        let out = run(&truth, 250.0);
        assert_eq!(out.len(), truth.len());
        assert!(out
            .windows(2)
            .all(|w| w[0].sample.own_ms < w[1].sample.own_ms));
        let area = |v: &mut dyn Iterator<Item = f64>| v.map(f64::abs).sum::<f64>();
        let lost_clipped = area(&mut truth.iter().map(|&v| v.abs() - v.abs().min(250.0)));
        let lost_rebuilt = area(
            &mut truth
                .iter()
                .zip(&out)
                .map(|(&v, o)| v - o.sample.gyro_dps[0]),
        );
        assert!(
            lost_rebuilt < 0.35 * lost_clipped,
            "clipped lost {lost_clipped:.0}, rebuilt lost {lost_rebuilt:.0} deg/s x samples"
        );
        assert!(out.iter().any(|t| t.saturated));
    }

    #[test]
    fn passes_unclipped_samples_straight_through() {
        let mut d = Declipper::new(250.0, 12);
        let mut out = Vec::new();
        d.push(sample(0, 100.0), 0.0, &mut |t| out.push(t));
        assert_eq!(out.len(), 1, "an unclipped sample is not delayed");
        assert_eq!(out[0].sample.gyro_dps[0], 100.0);
    }

    #[test]
    fn a_run_too_long_to_bridge_stays_clipped() {
        let mut rates = alloc::vec![0.0; 5];
        rates.extend([300.0; 30]);
        rates.extend([0.0; 5]);
        let out = run(&rates, 250.0);
        assert_eq!(out.len(), rates.len());
        assert!(out[5..35]
            .iter()
            .all(|t| t.sample.gyro_dps[0] == 250.0 && t.saturated));
    }
}
