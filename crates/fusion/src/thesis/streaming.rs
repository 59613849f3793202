//! The thesis method, causal: samples in as they arrive, angles out as soon
//! as the algorithm allows, for the live view.
//!
//! It is the offline algorithm step for step, with two differences forced by
//! causality, both documented here:
//! - the static drift is the offline drift average ([`super::drift`]) of
//!   the samples so far, until its windows (4 x 100 samples) are complete;
//!   from then on it is exactly the offline value, so after the first 4 s
//!   (and the filter's short memory) the output equals the offline output;
//! - each output waits for two later gyroscope samples (the centred
//!   Savitzky-Golay filter: 20 ms at 100 Hz) and for the first forearm
//!   sample at or after it (the next-point interpolation).
//!
//! Times: `own_ms` is the sensor's unwrapped counter (for the filter's
//! `dt`), `aligned_ms` the common time base (for the interpolation), and
//! `time_s` the contract's output time, passed through.

use super::{complementary, drift, projection, savgol, ThesisParams};
use crate::output::AngleSample;
use alloc::collections::VecDeque;
use alloc::vec::Vec;

pub use crate::input::StreamSample;

/// One sensor's filtered plane angles at one instant (thesis sign).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneSample {
    pub aligned_ms: f64,
    /// The output time of the sample (hand samples only).
    pub time_s: f64,
    pub about_y_deg: f64,
    pub about_z_deg: f64,
}

/// Steps 2 to 5 for one sensor, causal.
#[derive(Clone, Debug)]
pub struct SensorFilter {
    params: ThesisParams,
    /// Gyroscope samples kept until the drift windows are complete.
    drift_samples: Vec<[f64; 3]>,
    drift: [f64; 3],
    drift_fixed: bool,
    /// The last five raw samples (with their output times), oldest first.
    window: VecDeque<(StreamSample, f64)>,
    state: Option<FilterState>,
}

#[derive(Clone, Copy, Debug)]
struct FilterState {
    own_ms: f64,
    plane_y: f64,
    plane_z: f64,
    sigma_y: f64,
    sigma_z: f64,
}

impl SensorFilter {
    pub fn new(params: ThesisParams) -> Self {
        Self {
            params,
            drift_samples: Vec::new(),
            drift: [0.0; 3],
            drift_fixed: false,
            window: VecDeque::with_capacity(6),
            state: None,
        }
    }

    /// The sensor's latest filtered angle, if any.
    pub fn latest(&self) -> Option<(f64, f64)> {
        self.state.map(|s| (s.sigma_y, s.sigma_z))
    }

    /// Adds a sample; returns the filtered angles of the sample two back,
    /// when the centred smoothing has what it needs.
    pub fn push(&mut self, sample: StreamSample, time_s: f64) -> Option<PlaneSample> {
        self.note_drift(&sample);
        if self.window.is_empty() {
            // The offline filter clamps at the start: the first sample stands in for two before it.
            self.window.push_back((sample, time_s));
            self.window.push_back((sample, time_s));
        }
        self.window.push_back((sample, time_s));
        if self.window.len() > 5 {
            self.window.pop_front();
        }
        if self.window.len() < 5 {
            return None;
        }
        Some(self.filter_centre())
    }

    /// Ends the stream: the last two samples, smoothed with the end clamped.
    pub fn flush(&mut self) -> [Option<PlaneSample>; 2] {
        let mut out = [None, None];
        for slot in &mut out {
            let Some(&last) = self.window.back() else {
                break;
            };
            if self.window.len() < 5 {
                break;
            }
            self.window.push_back(last);
            self.window.pop_front();
            *slot = Some(self.filter_centre());
        }
        out
    }

    fn note_drift(&mut self, sample: &StreamSample) {
        if self.drift_fixed {
            return;
        }
        let p = &self.params;
        let stride = p.drift_window_samples + p.drift_gap;
        let needed =
            p.drift_start + p.drift_windows.saturating_sub(1) * stride + p.drift_window_samples;
        self.drift_samples.push(sample.gyro_dps);
        self.drift = drift::static_drift(&self.drift_samples, p);
        if self.drift_samples.len() >= needed {
            self.drift_fixed = true;
            self.drift_samples = Vec::new();
        }
    }

    fn filter_centre(&mut self) -> PlaneSample {
        let w: [(StreamSample, f64); 5] = core::array::from_fn(|i| self.window[i]);
        let drift = self.drift;
        let smooth = |k: usize| savgol::smooth_centre(w.map(|(s, _)| s.gyro_dps[k])) - drift[k];
        let (centre, time_s) = w[2];
        let planes = projection::plane_angles(centre.accel_g);
        // The flexion plane (x-z) and, as in the offline form, the deviation plane turned to match the z rate.
        let (plane_y, plane_z) = (planes.zx_deg, -planes.yx_deg);
        let p = &self.params;
        let next = match self.state {
            None => FilterState {
                own_ms: centre.own_ms,
                plane_y,
                plane_z,
                sigma_y: plane_y,
                sigma_z: plane_z,
            },
            Some(s) => {
                let plane_y =
                    projection::fix_sign_flip(s.plane_y, plane_y, p.sign_flip_threshold_deg);
                let plane_z =
                    projection::fix_sign_flip(s.plane_z, plane_z, p.sign_flip_threshold_deg);
                let dt = (centre.own_ms - s.own_ms) / 1000.0;
                let step = |sigma: f64, plane: f64, rate: f64| {
                    let increment = complementary::increment_deg(rate, dt, p.max_gap_ms);
                    complementary::complementary_step(sigma, increment, plane)
                };
                FilterState {
                    own_ms: centre.own_ms,
                    plane_y,
                    plane_z,
                    sigma_y: step(s.sigma_y, plane_y, smooth(1)),
                    sigma_z: step(s.sigma_z, plane_z, smooth(2)),
                }
            }
        };
        self.state = Some(next);
        PlaneSample {
            aligned_ms: centre.aligned_ms,
            time_s,
            about_y_deg: next.sigma_y,
            about_z_deg: next.sigma_z,
        }
    }
}

/// The two-sensor stream: hand and forearm filters, and the next-point
/// interpolation of the forearm onto each hand sample.
#[derive(Clone, Debug)]
pub struct ThesisStream {
    params: ThesisParams,
    pub hand: SensorFilter,
    pub forearm: SensorFilter,
    /// Hand samples waiting for a forearm sample at or after them.
    waiting: VecDeque<PlaneSample>,
    /// Recent forearm samples, oldest first (those a waiting hand sample may still need).
    forearm_recent: VecDeque<PlaneSample>,
}

/// Hand samples held at most while the forearm is silent; older ones are
/// emitted against the last forearm value.
const MAX_WAITING: usize = 50;
/// Forearm samples kept for the interpolation.
const MAX_FOREARM_KEPT: usize = 256;

impl ThesisStream {
    pub fn new(params: ThesisParams) -> Self {
        Self {
            params,
            hand: SensorFilter::new(params),
            forearm: SensorFilter::new(params),
            waiting: VecDeque::new(),
            forearm_recent: VecDeque::new(),
        }
    }

    /// A hand sample; `time_s` is its output time.
    pub fn push_hand(
        &mut self,
        sample: StreamSample,
        time_s: f64,
        out: &mut impl FnMut(AngleSample),
    ) {
        if let Some(p) = self.hand.push(sample, time_s) {
            self.waiting.push_back(p);
            self.release(out);
        }
    }

    pub fn push_forearm(&mut self, sample: StreamSample, out: &mut impl FnMut(AngleSample)) {
        if let Some(p) = self.forearm.push(sample, 0.0) {
            self.note_forearm(p);
            self.release(out);
        }
    }

    /// Ends both streams and emits everything still held.
    pub fn flush(&mut self, out: &mut impl FnMut(AngleSample)) {
        for p in self.forearm.flush().into_iter().flatten() {
            self.note_forearm(p);
        }
        for p in self.hand.flush().into_iter().flatten() {
            self.waiting.push_back(p);
        }
        self.release(out);
        while let Some(h) = self.waiting.pop_front() {
            let forearm = self
                .forearm_recent
                .back()
                .map_or((h.about_y_deg, h.about_z_deg), |f| {
                    (f.about_y_deg, f.about_z_deg)
                });
            out(self.combine(&h, forearm));
        }
    }

    fn note_forearm(&mut self, p: PlaneSample) {
        self.forearm_recent.push_back(p);
        if self.forearm_recent.len() > MAX_FOREARM_KEPT {
            self.forearm_recent.pop_front();
        }
    }

    /// Emits every waiting hand sample whose forearm bracket is known.
    fn release(&mut self, out: &mut impl FnMut(AngleSample)) {
        while let Some(&h) = self.waiting.front() {
            let Some(latest) = self.forearm_recent.back().copied() else {
                if self.waiting.len() > MAX_WAITING {
                    self.waiting.pop_front();
                }
                return;
            };
            // The first forearm sample at or after the hand time: the "closest next point".
            let next = self
                .forearm_recent
                .iter()
                .position(|f| f.aligned_ms >= h.aligned_ms);
            let forearm = match next {
                Some(0) => {
                    // Before the first forearm sample: its value holds (as offline).
                    let first = self.forearm_recent[0];
                    (first.about_y_deg, first.about_z_deg)
                }
                Some(j) => {
                    let (a, b) = (self.forearm_recent[j - 1], self.forearm_recent[j]);
                    let f = if b.aligned_ms > a.aligned_ms {
                        (h.aligned_ms - a.aligned_ms) / (b.aligned_ms - a.aligned_ms)
                    } else {
                        1.0
                    };
                    // Later hand samples never need what lies before `a`.
                    self.forearm_recent.drain(..j - 1);
                    (
                        a.about_y_deg + f * (b.about_y_deg - a.about_y_deg),
                        a.about_z_deg + f * (b.about_z_deg - a.about_z_deg),
                    )
                }
                None if self.waiting.len() > MAX_WAITING => {
                    (latest.about_y_deg, latest.about_z_deg)
                }
                None => return,
            };
            self.waiting.pop_front();
            out(self.combine(&h, forearm));
        }
    }

    fn combine(&self, hand: &PlaneSample, forearm: (f64, f64)) -> AngleSample {
        let no_offsets = ThesisParams {
            table_offset_deg: 0.0,
            placement_offset_deg: 0.0,
            ..self.params
        };
        AngleSample {
            time_s: hand.time_s,
            flexion_deg: super::final_angle(hand.about_y_deg, forearm.0, &self.params),
            deviation_deg: super::final_angle(hand.about_z_deg, forearm.1, &no_offsets),
        }
    }
}
