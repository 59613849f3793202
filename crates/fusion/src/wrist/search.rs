//! The joint's axes from the motion: refined from a start, or searched
//! from every direction; and a pass's heading primed from what follows.

use crate::wrist::axes::{self, AxisEstimate, AxisFit, AxisParams, AxisSample};
use crate::wrist::combine::{Combiner, ForearmAt};
use crate::wrist::mounting::Mounting;
use crate::wrist::sensor::SensorEstimate;
use crate::wrist::WristParams;
use alloc::vec::Vec;
use glam::DVec3;

/// How far the heading is tracked ahead before being carried back to a
/// pass's start, s.
const PRIME_S: f64 = 60.0;

/// The heading offset at the first pair, as the tracker finds it when it
/// has followed the first [`PRIME_S`] and comes back. The first pair's
/// guess, no offset, is near when the sensors sit roughly as the contract
/// mounts them (both earth frames start from similar sensor poses). Mounted
/// in any way, they start with unrelated headings: on the benchmark's
/// random mountings the guess read the hand upside down (flexion -180,
/// deviation 50 where the truth was 0 and 0), a still start gave the
/// tracker no motion to leave it by, and it took 10 s of motion and more
/// to reach the truth.
pub(crate) fn primed_heading(
    pairs: &[(SensorEstimate, ForearmAt)],
    params: &WristParams,
    mounting: Mounting,
) -> Option<f64> {
    let first_ms = pairs.first()?.0.own_ms;
    let count = pairs
        .iter()
        .take_while(|(h, _)| (h.own_ms - first_ms).abs() <= PRIME_S * 1000.0)
        .count();
    let ahead = &pairs[..count];
    let mut forward = Combiner::new(*params, mounting);
    for (h, f) in ahead {
        forward.track_heading(h, f);
    }
    let mut back = Combiner::new(*params, mounting).with_heading(forward.heading_rad()?);
    for (h, f) in ahead.iter().rev() {
        back.track_heading(h, f);
    }
    back.heading_rad()
}

/// Samples the axis fit uses, ms apart: about 10 a second.
const AXIS_FIT_STRIDE_MS: f64 = 100.0;

/// The search from every direction first fits on samples this far apart.
const AXIS_SEARCH_STRIDE_MS: f64 = 250.0;

/// The search's first fits track each candidate's heading on pairs this
/// far apart, ms: the heading follows with a time constant of a second
/// ([`WristParams::heading_tau_s`]), which 20 pairs a second resolve.
const SCREEN_TRACK_MS: f64 = 50.0;

/// A second solution within this of the best one's residual makes it ambiguous, deg.
const AMBIGUOUS_WITHIN_DEG: f64 = 0.3;

/// Confident pairs, `stride_ms` apart, with the heading tracked under `mounting`.
fn axis_samples(
    pairs: &[(SensorEstimate, ForearmAt)],
    params: &WristParams,
    mounting: Mounting,
    stride_ms: f64,
) -> Vec<AxisSample> {
    let mut thinning = AxisThinning::with_stride(params, mounting, stride_ms);
    pairs.iter().for_each(|pair| thinning.push(pair));
    thinning.samples
}

/// The axis fit's samples taken from a pass as it goes: confident pairs,
/// a stride apart, with the heading tracked under a mounting.
pub(crate) struct AxisThinning {
    combiner: Combiner,
    start: Mounting,
    stride_ms: f64,
    next_ms: f64,
    samples: Vec<AxisSample>,
}

impl AxisThinning {
    /// For the fit from `start` ([`refine_axes`]).
    pub(crate) fn new(params: &WristParams, start: Mounting) -> Self {
        Self::with_stride(params, start, AXIS_FIT_STRIDE_MS)
    }

    fn with_stride(params: &WristParams, start: Mounting, stride_ms: f64) -> Self {
        Self {
            combiner: Combiner::new(*params, start),
            start,
            stride_ms,
            next_ms: f64::NEG_INFINITY,
            samples: Vec::new(),
        }
    }

    pub(crate) fn push(&mut self, (h, f): &(SensorEstimate, ForearmAt)) {
        let confidence = self.combiner.track_heading(h, f);
        if h.own_ms >= self.next_ms && confidence > 0.5 {
            self.next_ms = h.own_ms + self.stride_ms;
            self.samples.push(AxisSample {
                time_s: h.own_ms / 1000.0,
                forearm: f.orientation,
                hand: h.orientation,
                heading_rad: self.combiner.heading_rad().unwrap_or(0.0),
            });
        }
    }

    /// The fit from the start on the samples taken ([`refine_axes`]).
    pub(crate) fn estimate(&self) -> AxisEstimate {
        axes::estimate(&self.samples, self.start, &AxisParams::default())
    }
}

/// The axis fit from `start` (the knots start from the heading tracked
/// with `start`'s axes and are fitted with the axes).
pub(crate) fn refine_axes(
    pairs: &[(SensorEstimate, ForearmAt)],
    params: &WristParams,
    start: Mounting,
) -> AxisEstimate {
    let mut thinning = AxisThinning::new(params, start);
    pairs.iter().for_each(|pair| thinning.push(pair));
    thinning.estimate()
}

/// The search from every direction: a quick fit from each start on sparse
/// samples, the best refined, its zeros set at the middle of the motion
/// ([`axes::centred`]). Two different solutions that fit about as well
/// make the result ambiguous, so not identified.
pub(crate) fn search_axes(
    pairs: &[(SensorEstimate, ForearmAt)],
    params: &WristParams,
) -> AxisEstimate {
    let mut search = MountingSearch::new(pairs, params);
    loop {
        if let Some(found) = search.step(pairs) {
            return found;
        }
    }
}

/// [`search_axes`] in steps (one start's quick fit, or one Gauss-Newton
/// step of the refinement), so a live stream spreads the search over its
/// packets.
#[derive(Clone, Debug)]
pub(crate) struct MountingSearch {
    params: WristParams,
    /// The pairs the quick fits track their headings on, [`SCREEN_TRACK_MS`] apart.
    screen: Vec<(SensorEstimate, ForearmAt)>,
    starts: Vec<Mounting>,
    fits: Vec<AxisEstimate>,
    /// The refinement under way, once every start is fitted: its quick
    /// fit's residual, deg, and the fit.
    refining: Option<(f64, AxisFit)>,
    /// The starts still to refine should this one fail, best last (the
    /// next to pop).
    to_refine: Vec<AxisEstimate>,
    /// Another start with other axes fits as well as the best.
    ambiguous: bool,
    /// The best refinement so far.
    refined: Option<AxisEstimate>,
}

/// Starts refined at most, should a refinement fit worse than its quick fit.
const MAX_REFINED: usize = 3;

/// Starts whose mountings differ by less than this are the same start, deg.
const SAME_START_DEG: f64 = 20.0;

impl MountingSearch {
    pub(crate) fn new(pairs: &[(SensorEstimate, ForearmAt)], params: &WristParams) -> Self {
        let mut next_ms = f64::NEG_INFINITY;
        let screen = pairs
            .iter()
            .filter(|(h, _)| {
                let due = h.own_ms >= next_ms;
                if due {
                    next_ms = h.own_ms + SCREEN_TRACK_MS;
                }
                due
            })
            .copied()
            .collect();
        let starts = candidate_mountings();
        Self {
            params: *params,
            screen,
            fits: Vec::with_capacity(starts.len()),
            starts,
            refining: None,
            to_refine: Vec::new(),
            ambiguous: false,
            refined: None,
        }
    }

    /// The next piece of the search on `pairs` (the same at every step):
    /// its result once it is done.
    ///
    /// The result is the best start refined, or, where no start identified
    /// the axes (each start's quick fit sees a quarter of the samples, so
    /// on a short window none may), the fit from the nominal mounting;
    /// either, once identified, with its zeros centred. A refinement that
    /// fits worse than its quick fit (the heading tracked under a start's
    /// zeros can lead the full fit astray) hands over to the next best
    /// start, up to [`MAX_REFINED`] in all, and the best refinement stands.
    pub(crate) fn step(&mut self, pairs: &[(SensorEstimate, ForearmAt)]) -> Option<AxisEstimate> {
        let params = self.params;
        if let Some(&start) = self.starts.get(self.fits.len()) {
            let quick = AxisParams {
                iterations: 8,
                ..AxisParams::default()
            };
            let samples = axis_samples(&self.screen, &params, start, AXIS_SEARCH_STRIDE_MS);
            self.fits.push(axes::estimate(&samples, start, &quick));
            return None;
        }
        if self.refining.is_none() && self.refined.is_none() {
            self.plan_refinements();
        }
        let Some((quick_deg, fit)) = self.refining.as_mut() else {
            let start = self
                .to_refine
                .pop()
                .map_or(Mounting::NOMINAL, |b| b.mounting);
            let quick_deg = self
                .fits
                .iter()
                .find(|f| f.mounting == start)
                .map_or(f64::INFINITY, |f| f.residual_deg);
            let samples = axis_samples(pairs, &params, start, AXIS_FIT_STRIDE_MS);
            self.refining = Some((
                quick_deg,
                AxisFit::new(samples, start, AxisParams::default()),
            ));
            return None;
        };
        if !fit.step() {
            return None;
        }
        let mut refined = fit.result();
        let held = refined.residual_deg <= *quick_deg + AMBIGUOUS_WITHIN_DEG;
        self.refining = None;
        if self
            .refined
            .is_none_or(|r| refined.residual_deg < r.residual_deg)
        {
            self.refined = Some(refined);
        }
        if !held && !self.to_refine.is_empty() {
            return None;
        }
        refined = self.refined.take()?;
        if refined.identified {
            let samples = axis_samples(pairs, &params, refined.mounting, AXIS_FIT_STRIDE_MS);
            refined.mounting = axes::centred(refined.mounting, &samples);
        }
        if self.ambiguous {
            refined.ambiguous = true;
            refined.identified = false;
        }
        // Ready for another search on other pairs.
        self.to_refine.clear();
        Some(refined)
    }

    /// The starts to refine, the best last, and whether another start with
    /// other axes fits as well as the best.
    fn plan_refinements(&mut self) {
        self.fits
            .sort_by(|a, b| a.residual_deg.total_cmp(&b.residual_deg));
        let best = self.fits.iter().find(|f| f.identified).copied();
        // Any fit as good, identified or not (a flat direction is a
        // family of solutions), with other axes: the motion cannot
        // tell them apart.
        self.ambiguous = best.is_some_and(|best| {
            self.fits.iter().any(|f| {
                f.residual_deg <= best.residual_deg + AMBIGUOUS_WITHIN_DEG
                    && !f.same_axes(&best, 10.0)
            })
        });
        let mut chosen: Vec<AxisEstimate> = Vec::new();
        for f in self.fits.iter().filter(|f| f.identified) {
            if chosen.len() == MAX_REFINED {
                break;
            }
            if !chosen.iter().any(|c| same_start(c.mounting, f.mounting)) {
                chosen.push(*f);
            }
        }
        chosen.reverse();
        self.to_refine = chosen;
    }
}

/// Two mountings within [`SAME_START_DEG`] of each other, both sensors.
fn same_start(a: Mounting, b: Mounting) -> bool {
    let within = |p: glam::DQuat, q: glam::DQuat| p.angle_between(q) < SAME_START_DEG.to_radians();
    within(a.hand, b.hand) && within(a.forearm, b.forearm)
}

/// Starting mountings for an unknown mounting: each sensor's joint axis
/// along one of 13 directions (the cube's axes, face and body diagonals;
/// a sign is no matter, the fit turns it), every combination.
fn candidate_mountings() -> Vec<Mounting> {
    let mut directions = Vec::new();
    for x in -1i8..=1 {
        for y in -1i8..=1 {
            for z in -1i8..=1 {
                let v = DVec3::new(x as f64, y as f64, z as f64);
                // One of each ± pair: the first non-zero component positive.
                let first = [x, y, z].into_iter().find(|&c| c != 0);
                if first == Some(1) {
                    directions.push(v.normalize());
                }
            }
        }
    }
    let mut out = Vec::with_capacity(directions.len() * directions.len());
    for &j1 in &directions {
        for &j2 in &directions {
            out.push(Mounting::from_axes(j1, j2));
        }
    }
    out
}
