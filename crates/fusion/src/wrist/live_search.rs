//! The search from every direction ([`super::search`]), causal: for a live
//! stream whose motion no mounting near the contract's explains (sensors
//! strapped on any way). The recent pairs are kept, 20 a second for the
//! last two minutes; a search on them runs one start's quick fit a pair,
//! so no packet pays for all 169 (they take 1.7 s at 100 Hz), and a
//! mounting it finds comes with the heading tracked under it up to the
//! newest pair.
//!
//! A search on the first seconds of motion can identify axes that are
//! wrong: on the simulated free wrist strapped on any way, 13 s of motion
//! gave a fit of 1.8 deg residual with the axes 60 deg off, and 30 s the
//! right ones (0.6 deg). So a mounting is adopted only once a second
//! search, [`CONFIRM_S`] later on the larger window, finds the same axes.
//! A search that does not identify them is tried again, on more motion,
//! every [`RETRY_S`].

use super::axes::{AxisEstimate, AxisParams};
use super::combine::{Combiner, ForearmAt};
use super::mounting::Mounting;
use super::search::{primed_heading, MountingSearch};
use super::sensor::SensorEstimate;
use super::WristParams;
use alloc::collections::VecDeque;
use alloc::vec::Vec;

/// Pairs kept at most this often, ms: the search's own screening stride.
const STRIDE_MS: f64 = 50.0;
/// The window kept, ms.
const WINDOW_MS: f64 = 120_000.0;
/// A search that did not identify the axes is tried again this much later, s.
const RETRY_S: f64 = 30.0;
/// A search that did is checked by another this much later, s.
const CONFIRM_S: f64 = 10.0;
/// The two searches' axes agree within this, deg.
const AGREE_WITHIN_DEG: f64 = 5.0;

type Pair = (SensorEstimate, ForearmAt);

#[derive(Clone, Debug)]
pub struct LiveSearch {
    params: WristParams,
    recent: VecDeque<Pair>,
    /// The search running, with the pairs it began on.
    job: Option<(Vec<Pair>, MountingSearch)>,
    /// No search starts before this, ms.
    next_start_ms: f64,
    /// The last search ended with the axes not identified because the
    /// motion did not turn the joint about both of them: no mounting can
    /// be told from any other on it.
    unexcited: bool,
    /// The last search's axes, awaiting a second search's agreement.
    unconfirmed: Option<AxisEstimate>,
    /// Whether a search ever identified the axes.
    found: bool,
}

impl LiveSearch {
    pub fn new(params: WristParams) -> Self {
        Self {
            params,
            recent: VecDeque::new(),
            job: None,
            next_start_ms: f64::NEG_INFINITY,
            unexcited: false,
            unconfirmed: None,
            found: false,
        }
    }

    /// Whether a search found the mounting in use.
    pub fn found(&self) -> bool {
        self.found
    }

    /// Whether the stream awaits a search's mounting: one is `wanted`,
    /// none has been found, and the motion may yet show one. Where it
    /// cannot (the last search found the joint turned about one axis
    /// only), the mounting in use is as good a guess as any other, and the
    /// stream gives its angles, saying the mounting is not identified.
    pub fn pending(&self, wanted: bool) -> bool {
        wanted && !self.found && !self.unexcited
    }

    /// Keeps the pair, steps a running search, and starts one when it is
    /// `wanted` (the mounting in use does not explain the motion) and due.
    /// A mounting found, with the heading offset under it at this pair, rad.
    ///
    /// `fits`: the mounting in use explains the motion. Then nothing is
    /// kept (a search running is dropped), so a session whose sensors sit
    /// as the contract says holds no pairs once its first verdict is in
    /// (kept, the live view's four sensors grew the wasm memory by 1.2 MB).
    pub fn observe(
        &mut self,
        hand: &SensorEstimate,
        forearm: &ForearmAt,
        wanted: bool,
        fits: bool,
    ) -> Option<(Mounting, f64)> {
        if fits {
            if !self.recent.is_empty() || self.job.is_some() {
                self.recent = VecDeque::new();
                self.job = None;
                self.unconfirmed = None;
            }
            return None;
        }
        let due = self
            .recent
            .back()
            .is_none_or(|(h, _)| hand.own_ms - h.own_ms >= STRIDE_MS);
        if due {
            self.recent.push_back((*hand, *forearm));
            while self
                .recent
                .front()
                .is_some_and(|(h, _)| hand.own_ms - h.own_ms > WINDOW_MS)
            {
                self.recent.pop_front();
            }
        }
        if let Some((pairs, search)) = self.job.as_mut() {
            let fit = search.step(pairs)?;
            self.job = None;
            self.unexcited =
                !fit.identified && fit.excitation < AxisParams::default().min_excitation;
            if !fit.identified {
                self.unconfirmed = None;
                return None;
            }
            let confirmed = self
                .unconfirmed
                .is_some_and(|earlier| earlier.same_axes(&fit, AGREE_WITHIN_DEG));
            if !confirmed {
                self.unconfirmed = Some(fit);
                self.next_start_ms = hand.own_ms + CONFIRM_S * 1000.0;
                return None;
            }
            self.found = true;
            return Some((fit.mounting, self.heading_now(fit.mounting)?));
        }
        if wanted && hand.own_ms >= self.next_start_ms {
            self.next_start_ms = hand.own_ms + RETRY_S * 1000.0;
            let pairs: Vec<Pair> = self.recent.iter().copied().collect();
            let search = MountingSearch::new(&pairs, &self.params);
            self.job = Some((pairs, search));
        }
        None
    }

    /// The heading offset at the newest pair under `mounting`: primed at
    /// the window's start ([`primed_heading`]), then tracked through it.
    fn heading_now(&self, mounting: Mounting) -> Option<f64> {
        let pairs: Vec<Pair> = self.recent.iter().copied().collect();
        let start = primed_heading(&pairs, &self.params, mounting)?;
        let mut combiner = Combiner::new(self.params, mounting).with_heading(start);
        for (h, f) in &pairs {
            combiner.track_heading(h, f);
        }
        combiner.heading_rad()
    }
}
