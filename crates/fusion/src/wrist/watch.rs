//! The joint model a live stream follows, chosen causally: the hinge fit
//! ([`super::hinge`]) rerun every [`REFIT_S`] on the recent pairs, and,
//! once it finds a hinge, the hinge's angle from then on, near the
//! contract's mounting too (the two-axis model would read a hinge whose
//! axis the still forearm does not show by the contract's axes). Until the
//! first fit the model is not known and the stream says so
//! ([`JointModel::Identifying`]); so too while the fits pin an axis away
//! from the contract's but not yet the hand's well enough to tell a hinge
//! from a wrist (a robot's hinge, sensors strapped on anyhow, takes 10 to
//! 30 s).

use super::combine::ForearmAt;
use super::hinge::{self, HeadingFilter, HingeAxes, HingeFit, HingeSample};
use super::hinge_mounting::{pinned_off_nominal, HingeMounting, VERTICAL_COS};
use super::sensor::SensorEstimate;
use crate::angles::Unwrapper;
use crate::output::Caveats;
use alloc::collections::VecDeque;
use alloc::vec::Vec;
use glam::DQuat;

/// Which model the stream's angles come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JointModel {
    /// Too little motion yet to tell: the angles are the two-axis model's
    /// at the contract's mounting, with their confidence held low.
    #[default]
    Identifying,
    /// The two-axis wrist (flexion and deviation).
    Wrist,
    /// A hinge: flexion alone.
    Hinge,
}

impl JointModel {
    /// For a clinician.
    pub fn describe(self) -> &'static str {
        match self {
            JointModel::Identifying => {
                "identifying the joint: move the wrist (flexion, then side to side)"
            }
            JointModel::Wrist => "wrist model: flexion and deviation",
            JointModel::Hinge => "hinge model: flexion only",
        }
    }
}

/// Pairs kept at most this often, s.
const STRIDE_S: f64 = 0.05;
/// The window the fit sees, s.
const WINDOW_S: f64 = 120.0;
/// A fit is rerun this often, s.
pub const REFIT_S: f64 = 30.0;
/// While the model is not known, a fit that told nothing (the rates agree
/// as a hinge's, the hand's axis not pinned) is rerun this soon, s.
const RETRY_S: f64 = 5.0;
/// A refit takes at most this many of the window's pairs, evenly spread.
const REFIT_SAMPLES: usize = 400;
/// The first fit waits for this many moving pairs (about 8 s of motion).
const FIRST_FIT_MOVING: usize = 160;
/// A pair is moving when either sensor turns faster than this, rad/s (5 deg/s).
const MOVING_RAD_S: f64 = 5.0 * core::f64::consts::PI / 180.0;
/// The largest confidence while identifying.
pub const IDENTIFYING_CONFIDENCE: f64 = 0.3;

/// The hinge's own causal state.
#[derive(Clone, Debug)]
struct LiveHinge {
    axes: HingeAxes,
    near_nominal: bool,
    filter: HeadingFilter,
    reference: Option<DQuat>,
    unwrap: Unwrapper,
    last_ms: Option<f64>,
    /// Since when the heading has gone unread, ms (for the drift's variance).
    unread_since_ms: Option<f64>,
    /// The reading the last hinge state ended on, deg: this one starts there.
    carried_deg: Option<f64>,
    /// Added to every reading, deg (set so the first equals `carried_deg`).
    offset_deg: f64,
    /// The last reading, deg.
    last_deg: Option<f64>,
}

/// The stream's model choice.
#[derive(Clone, Debug, Default)]
pub struct ModelWatch {
    samples: VecDeque<(f64, HingeSample)>,
    moving: usize,
    next_fit_s: Option<f64>,
    model: JointModel,
    caveats: Caveats,
    hinge: Option<LiveHinge>,
    /// The last fit's axes, where the next one starts.
    last_axes: Option<HingeAxes>,
    /// The first pair's time, ms: a heading never read has drifted since.
    first_ms: Option<f64>,
}

/// A hinge angle for one pair: flexion (deg), the heading's confidence, and
/// whether the heading is read here.
pub struct HingeReading {
    pub flexion_deg: f64,
    pub heading_confidence: f64,
    pub heading_unobserved: bool,
}

impl ModelWatch {
    pub fn model(&self) -> JointModel {
        self.model
    }

    pub fn caveats(&self) -> Caveats {
        self.caveats
    }

    /// The two-axis model's fit says the contract's mounting does not
    /// explain the motion (or, again, that it does).
    pub fn set_mounting_not_identified(&mut self, unfit: bool) {
        if self.model == JointModel::Wrist {
            self.caveats.mounting_not_identified = unfit;
        }
    }

    /// Takes one pair; refits when due. The model may change here.
    pub fn observe(&mut self, hand: &SensorEstimate, forearm: &ForearmAt) {
        let time_s = hand.own_ms / 1000.0;
        self.first_ms.get_or_insert(hand.own_ms);
        if self
            .samples
            .back()
            .is_some_and(|(t, _)| (time_s - t).abs() < STRIDE_S)
        {
            return;
        }
        let sample = HingeSample::of_pair(hand, forearm);
        let moving =
            |s: &HingeSample| s.forearm_rate.length().max(s.hand_rate.length()) > MOVING_RAD_S;
        self.moving += usize::from(moving(&sample));
        self.samples.push_back((time_s, sample));
        while self
            .samples
            .front()
            .is_some_and(|(t, _)| (time_s - t).abs() > WINDOW_S)
        {
            if let Some((_, old)) = self.samples.pop_front() {
                self.moving -= usize::from(moving(&old));
            }
        }
        let due = match self.next_fit_s {
            None => self.moving >= FIRST_FIT_MOVING,
            Some(t) => time_s >= t,
        };
        if due {
            let retry = self.model == JointModel::Identifying;
            self.next_fit_s = Some(time_s + REFIT_S);
            let stride = self.samples.len().div_ceil(REFIT_SAMPLES).max(1);
            let window: Vec<HingeSample> = self
                .samples
                .iter()
                .step_by(stride)
                .map(|(_, s)| *s)
                .collect();
            // The grid of starts once; then on from the last fit's axes.
            let fit = match self.last_axes {
                None => hinge::fit_axes(&window),
                Some(axes) => hinge::refit_axes(&window, axes),
            };
            self.last_axes = Some(fit.axes);
            if retry && fit.inconclusive() && pinned_off_nominal(&fit) {
                // Nothing told yet: try again after a little more motion.
                self.next_fit_s = Some(time_s + RETRY_S);
                return;
            }
            self.decide(&fit, &window);
        }
    }

    /// The model the fit supports. A hinge already followed keeps its
    /// state (its reference and heading) while the new axes agree with it.
    fn decide(&mut self, fit: &HingeFit, window: &[HingeSample]) {
        if !fit.is_hinge() {
            // A hinge model already chosen stays until the motion shows a
            // second axis (a pause, or a swing that bends the tilts, is no reason).
            if self.model != JointModel::Hinge || fit.shows_second_axis() {
                self.model = JointModel::Wrist;
                self.caveats = Caveats::default();
                self.hinge = None;
            }
            return;
        }
        let start = &window[..window.len().min(FOREARM_AXIS_SAMPLES)];
        let HingeMounting {
            axes,
            near_nominal,
            caveats,
        } = HingeMounting::of(fit, start, window.iter().map(|s| s.forearm));
        self.caveats = caveats;
        self.model = JointModel::Hinge;
        let same = self.hinge.as_ref().is_some_and(|h| {
            h.axes.forearm.dot(axes.forearm) > SAME_AXIS_COS
                && h.axes.hand.dot(axes.hand) > SAME_AXIS_COS
        });
        if !same {
            // New axes: a new reference, the reading carried on from the
            // last where the zero is the hinge's own.
            let carried_deg = self.hinge.as_ref().and_then(|h| h.last_deg);
            self.hinge = Some(LiveHinge {
                axes,
                near_nominal,
                filter: HeadingFilter::default(),
                reference: None,
                unwrap: Unwrapper::default(),
                last_ms: None,
                // Unread from the start of the stream, not of this model.
                unread_since_ms: self.first_ms,
                carried_deg: carried_deg.filter(|_| !near_nominal),
                offset_deg: 0.0,
                last_deg: None,
            });
        }
    }

    /// The hinge's angle at this pair, once the model is a hinge.
    pub fn hinge_reading(
        &mut self,
        hand: &SensorEstimate,
        forearm: &ForearmAt,
    ) -> Option<HingeReading> {
        let h = self.hinge.as_mut()?;
        let dt_s = h
            .last_ms
            .map_or(0.0, |ms| ((hand.own_ms - ms) / 1000.0).abs());
        h.last_ms = Some(hand.own_ms);
        let a = forearm.orientation * h.axes.forearm;
        let was_observed = h.filter.observed();
        let step = h.filter.update(a, hand.orientation * h.axes.hand, dt_s);
        let delta = if h.filter.observed() {
            step.delta_rad
        } else {
            0.0
        };
        let relative =
            forearm.orientation.inverse() * DQuat::from_rotation_z(delta) * hand.orientation;
        let fresh = !was_observed && h.filter.observed();
        if h.reference.is_none() || (fresh && !h.near_nominal) {
            h.reference = Some(if h.near_nominal {
                DQuat::IDENTITY
            } else {
                relative
            });
            h.unwrap = Unwrapper::default();
            // Where the zero is the hinge's own, it moves with the
            // reference: the reading goes on from the last one.
            if !h.near_nominal {
                h.offset_deg = h.last_deg.or(h.carried_deg).unwrap_or(0.0);
            }
        }
        let reference = h.reference.unwrap_or(DQuat::IDENTITY);
        let theta = hinge::twist_rad(relative * reference.inverse(), h.axes.forearm);
        let variance = if h.filter.observed() {
            step.variance
        } else {
            let since = *h.unread_since_ms.get_or_insert(hand.own_ms);
            hinge::drift_variance((hand.own_ms - since).abs() / 1000.0)
        };
        let flexion_deg = h.unwrap.unwrap(-theta.to_degrees()) + h.offset_deg;
        h.last_deg = Some(flexion_deg);
        Some(HingeReading {
            flexion_deg,
            heading_confidence: hinge::heading_confidence(variance),
            heading_unobserved: a.z.abs() >= VERTICAL_COS,
        })
    }
}

/// A refit within 5 deg of the axes followed keeps the hinge's state.
const SAME_AXIS_COS: f64 = 0.996_194_698_091_745_5;

/// The first pairs whose poses set a forearm axis the motion did not show
/// (5 s).
const FOREARM_AXIS_SAMPLES: usize = 100;
