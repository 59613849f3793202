//! One sensor's orientation: its gyroscope's clipped peaks rebuilt
//! ([`super::declip`]), then VQF ([`crate::vqf`]) with the inclination
//! correction made faster while the accelerometer deserves more trust (at
//! rest, in the first seconds, after a gap or a saturation), and the
//! sample's quality flags.

use super::declip::{Declipper, Timed};
use super::lever::LeverArm;
use super::selfcal::{Learner, SelfCalibration};
use super::WristParams;
use crate::input::{SensorSeries, StreamSample};
use crate::output::Quality;
use crate::vqf::{Vqf, STANDARD_GRAVITY_M_S2};
use alloc::vec::Vec;
use glam::{DQuat, DVec3};

const DEG: f64 = core::f64::consts::PI / 180.0;
/// Samples held at the start to learn the sampling interval.
const STARTUP_SAMPLES: usize = 8;
/// Assumed when a stream ends before its interval is known, ms.
const DEFAULT_INTERVAL_MS: f64 = 10.0;
/// Longest time step integrated, s (beyond: a gap, bridged by the accelerometer).
const MAX_STEP_S: f64 = 0.5;

/// One sensor's state at one of its samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorEstimate {
    pub time_s: f64,
    pub own_ms: f64,
    pub aligned_ms: f64,
    /// Sensor to the 6-axis earth frame (z up, heading arbitrary).
    pub orientation: DQuat,
    /// Angular rate with the bias removed, sensor frame, rad/s.
    pub rate_rad_s: DVec3,
    /// The sample's flags, this sensor's alone (never identifying nor
    /// heading-unobserved): `gap` where packets were missing just before
    /// it, `confidence` how settled the estimator is.
    pub quality: Quality,
}

impl SensorEstimate {
    /// The thesis's plane angle about y (`atan2(z, x)` of gravity in the
    /// sensor frame), deg: what the live view shows as the sensor's own angle.
    pub fn about_y_deg(&self) -> f64 {
        let up = self.orientation.inverse() * DVec3::Z;
        libm::atan2(up.z, up.x).to_degrees()
    }
}

/// A whole series through one tracker, forwards: every sample's estimate,
/// in order. What the live view shows for each sensor, for a stored trial.
pub fn track_series(
    series: &SensorSeries,
    params: &WristParams,
    clip_dps: f64,
) -> Vec<SensorEstimate> {
    let mut tracker = SensorTracker::new(*params, clip_dps);
    let mut estimates = Vec::with_capacity(series.len());
    let first_ms = series.aligned().next().unwrap_or(0.0);
    for k in 0..series.len() {
        let sample = series.stream_sample(k);
        let time_s = (sample.aligned_ms - first_ms) / 1000.0;
        tracker.push(sample, time_s, &mut |e| estimates.push(e));
    }
    tracker.flush(&mut |e| estimates.push(e));
    estimates
}

#[derive(Clone, Debug)]
pub struct SensorTracker {
    params: WristParams,
    declipper: Declipper,
    /// Samples held until the sampling interval is known.
    startup: Vec<Timed>,
    vqf: Option<Vqf>,
    interval_ms: f64,
    first_own_ms: f64,
    last_own_ms: f64,
    /// The last sample that followed a blind gap or was saturated, ms.
    last_trouble_ms: Option<f64>,
    ready: Vec<Timed>,
    latest: Option<SensorEstimate>,
    /// The gyroscope bias VQF starts from, rad/s, when known.
    initial_bias_rad_s: Option<DVec3>,
    /// The bias as rest alone gave it: at the last sample at rest, or
    /// else the one VQF started from, rad/s.
    rest_bias_rad_s: DVec3,
    /// The unit's own errors, corrected in every sample (after the
    /// clipped peaks are rebuilt, which works on the raw full scale).
    calibration: SelfCalibration,
    /// The gyroscope's scale learnt from the trial as it goes (the
    /// streaming form), along the axes `calibration` has not shown.
    learner: Option<alloc::boxed::Box<Learner>>,
    /// The accelerometer's lever arm, fitted as the samples come and taken
    /// off each reading ([`Self::taking_off_lever_arm`]).
    lever: Option<LeverArm>,
}

impl SensorTracker {
    /// `clip_dps`: the gyroscope's full scale.
    pub fn new(params: WristParams, clip_dps: f64) -> Self {
        let max_run = (params.declip_max_s * 1000.0 / DEFAULT_INTERVAL_MS) as usize;
        Self {
            params,
            declipper: Declipper::new(clip_dps, max_run),
            startup: Vec::with_capacity(STARTUP_SAMPLES),
            vqf: None,
            interval_ms: DEFAULT_INTERVAL_MS,
            first_own_ms: 0.0,
            last_own_ms: 0.0,
            last_trouble_ms: None,
            ready: Vec::new(),
            latest: None,
            initial_bias_rad_s: None,
            rest_bias_rad_s: DVec3::ZERO,
            calibration: SelfCalibration::default(),
            learner: None,
            lever: None,
        }
    }

    /// Learns the unit's gyroscope scale from the samples as they come
    /// ([`Learner`]).
    pub fn learning(mut self) -> Self {
        let clip_dps = self.declipper.clip_dps();
        self.learner = Some(alloc::boxed::Box::new(Learner::new(clip_dps)));
        self
    }

    /// Corrects every sample by `calibration` (the unit's self-calibration).
    pub fn with_calibration(mut self, calibration: SelfCalibration) -> Self {
        self.calibration = calibration;
        self
    }

    /// Fits the accelerometer's lever arm as the samples come and takes its
    /// acceleration off each reading ([`LeverArm`]).
    pub fn taking_off_lever_arm(mut self) -> Self {
        self.lever = Some(LeverArm::new(self.params.lever));
        self
    }

    /// Starts VQF from a known gyroscope bias (rad/s) instead of zero: the
    /// offline form's later passes start from what an earlier pass learnt.
    pub fn with_initial_bias(mut self, bias_rad_s: DVec3) -> Self {
        self.initial_bias_rad_s = Some(bias_rad_s);
        self.rest_bias_rad_s = bias_rad_s;
        self
    }

    /// VQF's gyroscope bias estimate now, rad/s (zero before it starts).
    pub fn bias_rad_s(&self) -> DVec3 {
        self.vqf.map_or(DVec3::ZERO, |v| v.bias_estimate().0)
    }

    /// The newest estimate.
    pub fn latest(&self) -> Option<&SensorEstimate> {
        self.latest.as_ref()
    }

    /// The sampling interval in use, ms.
    /// Learns the gyroscope's bias at rest only from now on (and, before
    /// the estimator starts, from its start): for a turn about the vertical,
    /// whose bias along it no motion shows. What motion taught of the bias
    /// along the vertical so far is noise, and is undone: the component
    /// goes back to what rest gave (on the real yaw shaft, the live form
    /// read 3.05 deg with it kept, 1.69 with it undone).
    pub fn bias_from_rest_only(&mut self) {
        if !self.params.vqf.motion_bias_est_enabled {
            return;
        }
        self.params.vqf.motion_bias_est_enabled = false;
        let rest = self.rest_bias_rad_s;
        if let Some(vqf) = self.vqf.as_mut() {
            vqf.set_motion_bias_est_enabled(false);
            let up = vqf.quat_6d().inverse() * DVec3::Z;
            let mut state = *vqf.state();
            state.bias_rad_s += up * (rest - state.bias_rad_s).dot(up);
            vqf.set_state(state);
        }
    }

    pub fn interval_ms(&self) -> f64 {
        self.interval_ms
    }

    pub fn push(
        &mut self,
        sample: StreamSample,
        time_s: f64,
        out: &mut impl FnMut(SensorEstimate),
    ) {
        let mut ready = core::mem::take(&mut self.ready);
        self.declipper.push(sample, time_s, &mut |t| ready.push(t));
        for t in ready.drain(..) {
            self.accept(t, out);
        }
        self.ready = ready;
    }

    /// Ends the stream: everything held comes out.
    pub fn flush(&mut self, out: &mut impl FnMut(SensorEstimate)) {
        let mut ready = core::mem::take(&mut self.ready);
        self.declipper.flush(&mut |t| ready.push(t));
        for t in ready.drain(..) {
            self.accept(t, out);
        }
        self.ready = ready;
        if self.vqf.is_none() {
            self.start(out);
        }
    }

    fn accept(&mut self, t: Timed, out: &mut impl FnMut(SensorEstimate)) {
        if self.vqf.is_some() {
            let estimate = self.step(t);
            out(estimate);
            return;
        }
        self.startup.push(t);
        if self.startup.len() >= STARTUP_SAMPLES {
            self.start(out);
        }
    }

    /// Learns the interval from the samples held (their median positive
    /// step), starts VQF and runs them through it.
    fn start(&mut self, out: &mut impl FnMut(SensorEstimate)) {
        let Some(first) = self.startup.first() else {
            return;
        };
        let mut steps: Vec<f64> = self
            .startup
            .windows(2)
            .map(|w| w[1].sample.own_ms - w[0].sample.own_ms)
            .filter(|&d| d > 0.0)
            .collect();
        steps.sort_by(f64::total_cmp);
        self.interval_ms = steps
            .get(steps.len() / 2)
            .copied()
            .unwrap_or(DEFAULT_INTERVAL_MS);
        self.first_own_ms = first.sample.own_ms;
        self.last_own_ms = first.sample.own_ms;
        let mut vqf = Vqf::new(self.params.vqf, self.interval_ms / 1000.0);
        if let Some(bias) = self.initial_bias_rad_s {
            let mut state = *vqf.state();
            state.bias_rad_s = bias;
            // VQF keeps variances in (0.01 deg/s)^2.
            let sigma = self.params.seeded_bias_sigma_dps * 100.0;
            let variance = sigma * sigma;
            state.bias_p = glam::DMat3::from_diagonal(DVec3::splat(variance));
            vqf.set_state(state);
        }
        self.vqf = Some(vqf);
        let held = core::mem::take(&mut self.startup);
        for t in held {
            let estimate = self.step(t);
            out(estimate);
        }
    }

    fn step(&mut self, t: Timed) -> SensorEstimate {
        let p = self.params;
        let s = t.sample;
        let step_ms = s.own_ms - self.last_own_ms;
        self.last_own_ms = s.own_ms;
        let gap = step_ms > p.gap_intervals * self.interval_ms;
        if step_ms >= p.blind_gap_s * 1000.0 || t.saturated {
            self.last_trouble_ms = Some(s.own_ms);
        }
        let since_start_s = (s.own_ms - self.first_own_ms) / 1000.0;
        let since_trouble_s = self
            .last_trouble_ms
            .map_or(f64::INFINITY, |ms| (s.own_ms - ms) / 1000.0);
        let vqf = self.vqf.as_mut().expect("started");
        // Nothing to learn where the unit's history showed every axis.
        let unseen = !self.calibration.gyro_scale_seen.all();
        if let Some(learner) = self.learner.as_mut().filter(|_| unseen) {
            let bias_dps = vqf.bias_estimate().0 / DEG;
            if let Some(scale) = learner.push(s.own_ms / 1000.0, s.accel_g, s.gyro_dps, bias_dps) {
                // An axis the unit's history showed keeps its scale.
                let c = &mut self.calibration;
                c.gyro_scale = DVec3::select(c.gyro_scale_seen, c.gyro_scale, scale);
            }
        }
        let gyr = DVec3::from_array(self.calibration.gyro_dps(s.gyro_dps)) * DEG;
        let mut acc_g = DVec3::from_array(self.calibration.accel_g(s.accel_g));
        let rate = gyr - vqf.bias_estimate().0;
        if let Some(lever) = self.lever.as_mut() {
            let gravity_g = vqf.quat_6d().inverse() * DVec3::Z;
            acc_g -= lever.push(rate, step_ms / 1000.0, acc_g, gravity_g);
        }
        let disturbed = (acc_g.length() - 1.0).abs() > p.disturbance_g;
        let rate_dps = rate.length() / DEG;
        let quiet = !disturbed && rate_dps < p.fast_max_rate_dps;
        let still = rate_dps < p.still_rate_dps && (acc_g.length() - 1.0).abs() < p.still_g;
        // After a saturation the integration has already failed: correct
        // fast even while moving. At the start, only while quiet.
        let recovering = since_trouble_s < p.recovery_s;
        let warming_up = since_start_s < p.warmup_s && quiet;
        let fast = vqf.rest_detected() || still || recovering || warming_up;
        vqf.set_tau_acc_s(if fast {
            p.fast_tau_acc_s
        } else {
            p.vqf.tau_acc_s
        });
        vqf.update_gyr(gyr, (step_ms / 1000.0).clamp(0.0, MAX_STEP_S));
        vqf.update_acc(acc_g * STANDARD_GRAVITY_M_S2);
        if vqf.rest_detected() {
            self.rest_bias_rad_s = vqf.state().bias_rad_s;
        }
        let settled = |since_s: f64| 1.0 - libm::exp(-since_s / p.settle_s);
        let confidence = if t.saturated {
            0.0
        } else {
            settled(since_start_s) * settled(since_trouble_s)
        };
        let estimate = SensorEstimate {
            time_s: t.time_s,
            own_ms: s.own_ms,
            aligned_ms: s.aligned_ms,
            orientation: vqf.quat_6d(),
            rate_rad_s: gyr - vqf.bias_estimate().0,
            quality: Quality {
                rest: vqf.rest_detected(),
                disturbance: disturbed,
                gap,
                saturation: t.saturated,
                confidence,
                heading_unobserved: false,
                identifying: false,
            },
        };
        self.latest = Some(estimate);
        estimate
    }
}
