//! The wrist method, causal: samples in as they arrive, angles out as soon
//! as both sensors' estimates around a hand sample are known. The delay is
//! the forearm's next sample (at most `forearm_wait_s`, after which the
//! forearm is carried forward by its own rate) plus, around a clipped
//! gyroscope peak, the time to bridge it (at most `declip_max_s`).

use super::axes::AxisSample;
use super::carry::CarriedZero;
use super::combine::{Combiner, ForearmAt};
use super::live_search::LiveSearch;
use super::mounting::Mounting;
use super::refit::AxisRefit;
use super::selfcal::SelfCalibration;
use super::sensor::{SensorEstimate, SensorTracker};
use super::watch::{JointModel, ModelWatch, IDENTIFYING_CONFIDENCE};
use super::WristParams;
use crate::input::StreamSample;
use crate::output::{Caveats, WristSample, UNIDENTIFIED_CONFIDENCE, ZERO_UNKNOWN_CONFIDENCE};
use alloc::collections::VecDeque;
use alloc::vec::Vec;
use glam::DQuat;

/// Forearm estimates kept for pairing.
const FOREARM_KEPT: usize = 256;
/// Hand estimates held at most while no forearm estimate exists at all.
const MAX_WAITING_UNPAIRED: usize = 50;

#[derive(Clone, Debug)]
pub struct WristStream {
    params: WristParams,
    pub hand: SensorTracker,
    pub forearm: SensorTracker,
    /// Hand estimates waiting for the forearm, oldest first.
    waiting: VecDeque<SensorEstimate>,
    /// Recent forearm estimates, oldest first.
    forearm_recent: VecDeque<SensorEstimate>,
    combiner: Combiner,
    /// The causal axis fit, unless the mounting was given.
    refit: Option<AxisRefit>,
    /// The search from every direction, unless the mounting was given.
    search: Option<LiveSearch>,
    /// Which joint model the angles follow ([`super::watch`]).
    watch: ModelWatch,
    /// The refit turned the mounting from the contract's further than
    /// leaves the zero known ([`Mounting::zero_known`]), in two adoptions
    /// running (one early fit on a few seconds can be that far off alone).
    zero_unknown: bool,
    /// Adoptions running whose mounting leaves the zero unknown.
    turned_adoptions: u8,
    /// Added to the two-axis model's angles across refits ([`CarriedZero`]).
    carried: CarriedZero,
    scratch: Vec<SensorEstimate>,
}

impl WristStream {
    /// `clip_dps`: the gyroscopes' full scale; the sensors as the contract mounts them.
    /// The axes are refitted as the motion shows them (`refit.rs`).
    pub fn new(params: WristParams, clip_dps: f64) -> Self {
        let mut stream = Self::with_mounting(params, clip_dps, Mounting::NOMINAL);
        stream.refit = Some(AxisRefit::default());
        stream.search = Some(LiveSearch::new(params));
        stream
    }

    /// With the sensors mounted as `mounting` says (an axis calibration's
    /// result), kept as it is.
    pub fn with_mounting(params: WristParams, clip_dps: f64, mounting: Mounting) -> Self {
        let causal = params.causal();
        Self {
            params,
            hand: SensorTracker::new(causal, clip_dps),
            forearm: SensorTracker::new(causal, clip_dps),
            waiting: VecDeque::new(),
            forearm_recent: VecDeque::new(),
            combiner: Combiner::new(params, mounting),
            refit: None,
            search: None,
            watch: ModelWatch::default(),
            zero_unknown: false,
            turned_adoptions: 0,
            carried: CarriedZero::default(),
            scratch: Vec::new(),
        }
    }

    /// Corrects each sensor's samples by its unit's calibration, [hand,
    /// forearm], from the unit's history (its earlier trials' evidence:
    /// [`super::selfcal::UnitEvidence::calibration`]). Where a calibration
    /// knows the gyroscope's scale on some axis, the accelerometer's lever
    /// arm is fitted and taken off too
    /// ([`SensorTracker::taking_off_lever_arm`]); not elsewhere: with the
    /// scale unknown, the estimator's gravity errs in step with the rate,
    /// which the arm's acceleration also follows, and the fit takes one for
    /// the other (the simulated butterfly-fast trial, a unit's first, read
    /// worse on every seed).
    pub fn with_calibrations(mut self, calibrations: [SelfCalibration; 2]) -> Self {
        let tracked = |tracker: SensorTracker, calibration: SelfCalibration| {
            let knows_gyro = calibration.gyro_scale_seen.any();
            let tracker = tracker.with_calibration(calibration);
            if knows_gyro {
                tracker.taking_off_lever_arm()
            } else {
                tracker
            }
        };
        let [hand, forearm] = calibrations;
        self.hand = tracked(self.hand, hand);
        self.forearm = tracked(self.forearm, forearm);
        self
    }

    /// Learns each unit's gyroscope scale from the trial as it goes (the
    /// self-calibration's learner), along the axes its history
    /// ([`Self::with_calibrations`]) has not shown: all three on a unit's
    /// first trial. An axis the history showed keeps its scale: a fit from
    /// this trial's first blocks would only move it (on the simulated
    /// units' steppers trials, merging the two read up to 15 % worse). A
    /// history that never showed an axis (a shaft turning too fast for any
    /// gentle block) leaves it to this trial, as a first trial would.
    pub fn learning_unseen_scales(mut self) -> Self {
        self.hand = self.hand.learning();
        self.forearm = self.forearm.learning();
        self
    }

    /// A hand sample; `time_s` is its output time.
    pub fn push_hand(
        &mut self,
        sample: StreamSample,
        time_s: f64,
        out: &mut impl FnMut(WristSample),
    ) {
        let mut ready = core::mem::take(&mut self.scratch);
        self.hand.push(sample, time_s, &mut |e| ready.push(e));
        self.waiting.extend(ready.drain(..));
        self.scratch = ready;
        self.release(false, out);
    }

    pub fn push_forearm(&mut self, sample: StreamSample, out: &mut impl FnMut(WristSample)) {
        let mut ready = core::mem::take(&mut self.scratch);
        self.forearm.push(sample, 0.0, &mut |e| ready.push(e));
        for e in ready.drain(..) {
            if self.forearm_recent.len() == FOREARM_KEPT {
                self.forearm_recent.pop_front();
            }
            self.forearm_recent.push_back(e);
        }
        self.scratch = ready;
        self.release(false, out);
    }

    /// Ends both streams and emits every hand sample still held.
    pub fn flush(&mut self, out: &mut impl FnMut(WristSample)) {
        let mut ready = core::mem::take(&mut self.scratch);
        self.forearm.flush(&mut |e| ready.push(e));
        self.forearm_recent.extend(ready.drain(..));
        self.hand.flush(&mut |e| ready.push(e));
        self.waiting.extend(ready.drain(..));
        self.scratch = ready;
        self.release(true, out);
    }

    /// Emits the waiting hand samples whose forearm is known (or, at the
    /// end, or after waiting too long, carried forward).
    fn release(&mut self, ending: bool, out: &mut impl FnMut(WristSample)) {
        let wait_ms = self.params.forearm_wait_s * 1000.0;
        while let Some(&hand) = self.waiting.front() {
            let newest_ms = self
                .waiting
                .back()
                .map_or(hand.aligned_ms, |h| h.aligned_ms);
            let waited_long = ending || newest_ms - hand.aligned_ms > wait_ms;
            let Some(forearm) = self.forearm_at(&hand, waited_long) else {
                if self.forearm_recent.is_empty() && self.waiting.len() > MAX_WAITING_UNPAIRED {
                    // No forearm at all yet: nothing to pair with.
                    self.waiting.pop_front();
                    continue;
                }
                return;
            };
            self.waiting.pop_front();
            let raw = self.combiner.combine(&hand, &forearm);
            let mut sample = self.carried(raw);
            self.refit_axes(&hand, &forearm, &raw);
            self.watch.observe(&hand, &forearm);
            if self.watch.caveats().heading_unobservable {
                self.hand.bias_from_rest_only();
                self.forearm.bias_from_rest_only();
            }
            // Two axes turning, and no universal joint from the mounting
            // in use explains it: the mounting is not known, and a search
            // from every direction is wanted.
            let two_axes = self.watch.model() == JointModel::Wrist;
            let verdict = self.refit.as_ref().and_then(|r| r.mounting_fits());
            let wanted = two_axes && verdict == Some(false);
            if self.search_axes(&hand, &forearm, wanted, verdict == Some(true)) {
                // This pair under the mounting found.
                sample = self.combine_carried(&hand, &forearm);
            }
            let unfit =
                two_axes && self.refit.as_ref().and_then(|r| r.mounting_fits()) == Some(false);
            let searching = self.search.as_ref().is_some_and(|s| s.pending(unfit));
            self.watch.set_mounting_not_identified(unfit && !searching);
            self.zero_unknown =
                self.refit.is_some() && two_axes && !self.searched() && self.turned_adoptions >= 2;
            if unfit {
                sample.quality.confidence = sample.quality.confidence.min(UNIDENTIFIED_CONFIDENCE);
            } else if self.zero_unknown
                || (self.refit.is_some() && !self.combiner.mounting().zero_known())
            {
                // The confidence falls with the first such fit; the words
                // wait for a second to agree.
                sample.quality.confidence = sample.quality.confidence.min(ZERO_UNKNOWN_CONFIDENCE);
            }
            // The two-axis model gives no angle before the first axis fit's
            // verdict on the mounting, nor, where it does not fit, before
            // a search's. A hinge needs neither.
            let awaiting_axes = searching
                || two_axes
                    && self
                        .refit
                        .as_ref()
                        .is_some_and(|r| r.mounting_fits().is_none());
            if awaiting_axes {
                sample.quality.confidence = sample.quality.confidence.min(IDENTIFYING_CONFIDENCE);
                sample.quality.identifying = true;
            }
            match self.watch.model() {
                JointModel::Identifying => {
                    sample.quality.confidence =
                        sample.quality.confidence.min(IDENTIFYING_CONFIDENCE);
                    sample.quality.identifying = true;
                }
                JointModel::Wrist => {}
                JointModel::Hinge => {
                    if let Some(reading) = self.watch.hinge_reading(&hand, &forearm) {
                        sample.angle.flexion_deg = reading.flexion_deg;
                        sample.angle.deviation_deg = 0.0;
                        sample.quality.confidence = hand.quality.confidence
                            * forearm.quality.confidence
                            * reading.heading_confidence;
                        sample.quality.heading_unobserved = reading.heading_unobserved;
                    }
                }
            }
            // The model's caveats hold the confidence down (a sign unknown:
            // the angle may be mirrored), whatever the model set it to.
            sample.quality.confidence = sample
                .quality
                .confidence
                .min(self.caveats().confidence_cap());
            out(sample);
        }
    }

    /// The joint model the angles follow now.
    pub fn model(&self) -> JointModel {
        self.watch.model()
    }

    /// What the stream cannot tell, as far as its model knows now.
    pub fn caveats(&self) -> Caveats {
        let watched = self.watch.caveats();
        Caveats {
            zero_unknown: self.zero_unknown,
            sign_unknown: watched.sign_unknown || self.searched(),
            ..watched
        }
    }

    /// The mounting in use was found by the search from every direction:
    /// flexion's sign is not known.
    fn searched(&self) -> bool {
        self.search.as_ref().is_some_and(LiveSearch::found)
    }

    /// Steps the search from every direction; adopts what it finds, with
    /// the refit from then on anchored there. Whether it adopted one.
    fn search_axes(
        &mut self,
        hand: &SensorEstimate,
        forearm: &ForearmAt,
        wanted: bool,
        fits: bool,
    ) -> bool {
        let Some(search) = self.search.as_mut() else {
            return false;
        };
        let Some((mounting, heading_rad)) = search.observe(hand, forearm, wanted, fits) else {
            return false;
        };
        self.combiner = Combiner::new(self.params, mounting).with_heading(heading_rad);
        self.refit = Some(AxisRefit::anchored(mounting));
        self.turned_adoptions = 0;
        // A mounting from every direction: its own zero (and sign) from here.
        self.carried = CarriedZero::default();
        true
    }

    /// The combiner's angles for this pair, with the carried offsets.
    fn combine_carried(&mut self, hand: &SensorEstimate, forearm: &ForearmAt) -> WristSample {
        let raw = self.combiner.combine(hand, forearm);
        self.carried(raw)
    }

    /// `raw` with the carried offsets added.
    fn carried(&self, mut raw: WristSample) -> WristSample {
        raw.angle = self.carried.apply(raw.angle);
        raw
    }

    /// Offers a confident pair to the axis fit; adopts what it finds.
    fn refit_axes(&mut self, hand: &SensorEstimate, forearm: &ForearmAt, sample: &WristSample) {
        let Some(refit) = self.refit.as_mut() else {
            return;
        };
        let Some(heading_rad) = self.combiner.heading_rad() else {
            return;
        };
        if sample.quality.confidence < 0.5 {
            return;
        }
        let pair = AxisSample {
            time_s: hand.own_ms / 1000.0,
            forearm: forearm.orientation,
            hand: hand.orientation,
            heading_rad,
        };
        if let Some(mounting) = refit.observe(pair, self.combiner.mounting()) {
            let combiner = &self.combiner;
            self.carried
                .adopt(&combiner.mounting(), &mounting, &sample.angle, || {
                    // The same pair under the new mounting.
                    let mut probe = combiner.clone();
                    probe.set_mounting(mounting);
                    probe.combine(hand, forearm).angle
                });
            self.combiner.set_mounting(mounting);
            self.turned_adoptions = if mounting.zero_known() {
                0
            } else {
                self.turned_adoptions.saturating_add(1)
            };
        }
    }

    /// The forearm at the hand sample's instant: interpolated between the
    /// estimates around it, held before the first, or (when `carry` says
    /// the wait is over) carried forward from the newest by its rate.
    fn forearm_at(&mut self, hand: &SensorEstimate, carry: bool) -> Option<ForearmAt> {
        let t = hand.aligned_ms;
        let next = self.forearm_recent.iter().position(|f| f.aligned_ms >= t);
        match next {
            Some(0) => {
                let first = &self.forearm_recent[0];
                Some(ForearmAt::from_estimate(first, first.orientation))
            }
            Some(j) => {
                // Later hand samples never need what lies before `j - 1`.
                self.forearm_recent.drain(..j - 1);
                let (a, b) = (&self.forearm_recent[0], &self.forearm_recent[1]);
                let f = if b.aligned_ms > a.aligned_ms {
                    (t - a.aligned_ms) / (b.aligned_ms - a.aligned_ms)
                } else {
                    1.0
                };
                Some(ForearmAt::between(a, b, f))
            }
            None if carry => {
                let last = self.forearm_recent.back()?;
                let ahead_s = ((t - last.aligned_ms) / 1000.0).min(self.params.forearm_wait_s);
                let turn = last.rate_rad_s * ahead_s;
                let orientation = (last.orientation * DQuat::from_scaled_axis(turn)).normalize();
                let mut at = ForearmAt::from_estimate(last, orientation);
                at.quality.gap |=
                    t - last.aligned_ms > self.params.gap_intervals * self.forearm.interval_ms();
                Some(at)
            }
            None => None,
        }
    }
}
