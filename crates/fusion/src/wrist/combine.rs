//! From a pair of sensor estimates at one hand sample to the output: the
//! mounting applied (sensor frames to the joint's frames), the relative
//! heading from the 2-DoF constraint ([`super::heading`]), the contract's
//! decomposition with flexion unwrapped, and the sample's quality. Shared
//! by the streaming and the offline forms; each pairs the sensors its own
//! way and hands the pairs here in time order.

use super::heading::HeadingTracker;
use super::mounting::Mounting;
use super::sensor::SensorEstimate;
use super::WristParams;
use crate::angles::{decompose, Unwrapper};
use crate::output::{AngleSample, Quality, WristSample};
use glam::{DQuat, DVec3};

/// The forearm at a hand sample's instant (interpolated or carried).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForearmAt {
    /// Sensor to the 6-axis earth frame.
    pub orientation: DQuat,
    /// Angular rate with the bias removed, sensor frame, rad/s.
    pub rate_rad_s: DVec3,
    /// The forearm sensor's flags at that instant.
    pub quality: Quality,
}

impl ForearmAt {
    /// Estimate `e`'s flags with an orientation of the caller's.
    pub fn from_estimate(e: &SensorEstimate, orientation: DQuat) -> Self {
        Self {
            orientation,
            rate_rad_s: e.rate_rad_s,
            quality: e.quality,
        }
    }

    /// Between estimates `a` and `b`, a fraction `f` of the way.
    pub fn between(a: &SensorEstimate, b: &SensorEstimate, f: f64) -> Self {
        let mut at = Self::from_estimate(b, a.orientation.slerp(b.orientation, f));
        at.rate_rad_s = a.rate_rad_s.lerp(b.rate_rad_s, f);
        at.quality.saturation |= a.quality.saturation;
        at.quality.rest &= a.quality.rest;
        at.quality.confidence = at.quality.confidence.min(a.quality.confidence);
        at
    }
}

#[derive(Clone, Debug)]
pub struct Combiner {
    params: WristParams,
    mounting: Mounting,
    heading: HeadingTracker,
    flexion: Unwrapper,
    last_own_ms: Option<f64>,
}

impl Combiner {
    pub fn new(params: WristParams, mounting: Mounting) -> Self {
        Self {
            params,
            mounting,
            heading: HeadingTracker::default(),
            flexion: Unwrapper::default(),
            last_own_ms: None,
        }
    }

    /// The same, its heading offset starting at `delta_rad` instead of
    /// being solved from the first pair.
    pub fn with_heading(mut self, delta_rad: f64) -> Self {
        self.heading = HeadingTracker::starting_at(delta_rad);
        self
    }

    /// The mounting in use.
    pub fn mounting(&self) -> Mounting {
        self.mounting
    }

    /// Uses another mounting from the next pair on (the heading follows).
    pub fn set_mounting(&mut self, mounting: Mounting) {
        self.mounting = mounting;
    }

    /// The heading offset now, rad.
    pub fn heading_rad(&self) -> Option<f64> {
        self.heading.delta_rad()
    }

    /// The heading alone, as [`Self::combine`] tracks it, for a caller
    /// that needs no angle (the axis search): the pair's confidence.
    pub fn track_heading(&mut self, hand: &SensorEstimate, forearm: &ForearmAt) -> f64 {
        self.step_heading(hand, forearm);
        self.pair_quality(hand, forearm).confidence
    }

    /// The pair's flags, its confidence the sensors' times the heading's.
    fn pair_quality(&self, hand: &SensorEstimate, forearm: &ForearmAt) -> Quality {
        Quality::of_pair(&hand.quality, &forearm.quality)
            .times_confidence(self.heading.confidence())
    }

    /// The pair in the joint's frames and the heading offset after it, rad.
    fn step_heading(&mut self, hand: &SensorEstimate, forearm: &ForearmAt) -> (DQuat, DQuat, f64) {
        let dt_s = self
            .last_own_ms
            .map_or(0.0, |ms| ((hand.own_ms - ms) / 1000.0).abs());
        self.last_own_ms = Some(hand.own_ms);
        let forearm_joint = forearm.orientation * self.mounting.forearm;
        let hand_joint = hand.orientation * self.mounting.hand;
        let delta = self
            .heading
            .update(forearm_joint, hand_joint, dt_s, self.params.heading_tau_s);
        (forearm_joint, hand_joint, delta)
    }

    pub fn combine(&mut self, hand: &SensorEstimate, forearm: &ForearmAt) -> WristSample {
        let (forearm_joint, hand_joint, delta) = self.step_heading(hand, forearm);
        let angles =
            decompose(forearm_joint.inverse() * DQuat::from_rotation_z(delta) * hand_joint);
        WristSample {
            angle: AngleSample {
                time_s: hand.time_s,
                flexion_deg: self.flexion.unwrap(angles.flexion_deg),
                deviation_deg: angles.deviation_deg,
            },
            quality: self.pair_quality(hand, forearm),
        }
    }
}
