//! The axis fit ([`super::axes`]), causal, for the streaming form: the
//! recent pairs are kept (10 a second, the last `window_s`), the fit is
//! rerun every `every_s` from the mounting in use, one Gauss-Newton step per
//! pair offered (so no packet pays for a whole fit: the live view's frames
//! stay short), and its result adopted when the motion showed the axes. A
//! live session thus corrects misplaced sensors within a minute or two of
//! varied motion, with no calibration step.

use super::axes::{AxisFit, AxisParams, AxisSample};
use super::mounting::Mounting;
use alloc::collections::VecDeque;

/// Samples kept at most this often, s.
const STRIDE_S: f64 = 0.1;
/// Fits are not trusted beyond this from the anchor's axes, deg.
const MAX_FROM_NOMINAL_DEG: f64 = 35.0;
/// The largest residual that still counts as the universal joint, deg.
/// Above the offline fit's 3 deg: causal orientations are rougher (no
/// backward pass, the bias still being learnt), so the same joint fits
/// less tightly. Poor units with a moving start fit at 3.1 to 3.9 deg and
/// were never adopted at 3; the nominal-distance check above still guards.
const MAX_RESIDUAL_DEG: f64 = 4.5;

/// The fewest samples (10 s of confident motion) whose fit says whether
/// the mounting in use fits.
const MIN_SAMPLES: usize = 100;

#[derive(Clone, Debug)]
pub struct AxisRefit {
    samples: VecDeque<AxisSample>,
    window_s: f64,
    every_s: f64,
    next_fit_s: Option<f64>,
    params: AxisParams,
    /// The fit in progress, with the mounting it started from.
    fit: Option<(AxisFit, Mounting)>,
    /// The last finished fit's verdict on the mounting in use.
    fits: Option<bool>,
    /// The mounting the fits must stay near: the contract's, or one a
    /// search from every direction found ([`Self::anchored`]).
    anchor: Mounting,
}

impl Default for AxisRefit {
    fn default() -> Self {
        Self {
            samples: VecDeque::new(),
            window_s: 300.0,
            every_s: 10.0,
            next_fit_s: None,
            params: AxisParams {
                iterations: 6,
                max_residual_deg: MAX_RESIDUAL_DEG,
                ..AxisParams::default()
            },
            fit: None,
            fits: None,
            anchor: Mounting::NOMINAL,
        }
    }
}

impl AxisRefit {
    /// Refitting near `anchor`, a mounting a search found to fit (so the
    /// verdict starts as fitting). An adopted fit keeps the anchor's turns
    /// about its axes, which set the angles' zeros.
    pub fn anchored(anchor: Mounting) -> Self {
        Self {
            fits: Some(true),
            anchor,
            ..Self::default()
        }
    }

    /// Whether the last finished fit found the motion explained by a
    /// universal joint near the anchor (`None` before the first).
    pub fn mounting_fits(&self) -> Option<bool> {
        self.fits
    }

    /// A confident pair (sensor orientations and the heading in use); a new
    /// mounting when a fit found one.
    pub fn observe(&mut self, sample: AxisSample, current: Mounting) -> Option<Mounting> {
        if self
            .samples
            .back()
            .is_some_and(|s| (sample.time_s - s.time_s).abs() < STRIDE_S)
        {
            return None;
        }
        self.samples.push_back(sample);
        while self
            .samples
            .front()
            .is_some_and(|s| (sample.time_s - s.time_s).abs() > self.window_s)
        {
            self.samples.pop_front();
        }
        if let Some((fit, started_from)) = self.fit.as_mut() {
            if !fit.step() {
                return None;
            }
            let result = fit.result();
            let started_from = *started_from;
            let moved_meanwhile = started_from != current;
            self.fit = None;
            let plausible = |axis: glam::DVec3, nominal: glam::DVec3| {
                axis.angle_between(nominal).to_degrees() < MAX_FROM_NOMINAL_DEG
            };
            // Whether a universal joint near the anchor explains the
            // motion: not when none does, nor when the motion pins one far
            // from it (unexcited directions may wander: no matter).
            let anchor = self.anchor;
            let near = plausible(result.mounting.flexion_axis(), anchor.flexion_axis())
                && plausible(result.mounting.deviation_axis(), anchor.deviation_axis());
            // Where the motion pinned some directions only, the mounting in
            // use fits when it explains the motion as well as the fit does
            // along them ([`super::axes::AxisEstimate::residual_at`]).
            // Too few samples give no verdict yet.
            if result.samples >= MIN_SAMPLES {
                self.fits = Some(if result.identified {
                    result.residual_deg <= MAX_RESIDUAL_DEG && near
                } else {
                    result.residual_at(started_from) <= MAX_RESIDUAL_DEG
                });
            }
            // A mounting set meanwhile by someone else wins.
            return (result.identified && !moved_meanwhile && near)
                .then(|| self.keeping_anchor_zeros(result.mounting));
        }
        // The first fit as soon as the window can give a verdict; then on schedule.
        let due = match self.next_fit_s {
            None => self.samples.len() >= MIN_SAMPLES,
            Some(t) => sample.time_s >= t,
        };
        if !due {
            return None;
        }
        self.next_fit_s = Some(sample.time_s + self.every_s);
        let window = self.samples.iter().copied().collect();
        self.fit = Some((AxisFit::new(window, current, self.params), current));
        None
    }

    /// `fitted`'s axes, each frame turned from the anchor's by the
    /// smallest rotation onto them (the contract's anchor: `fitted` itself).
    fn keeping_anchor_zeros(&self, fitted: Mounting) -> Mounting {
        let anchor = self.anchor;
        if anchor == Mounting::NOMINAL {
            return fitted;
        }
        let onto = |from: glam::DVec3, to: glam::DVec3| glam::DQuat::from_rotation_arc(from, to);
        Mounting {
            forearm: (onto(anchor.flexion_axis(), fitted.flexion_axis()) * anchor.forearm)
                .normalize(),
            hand: (onto(anchor.deviation_axis(), fitted.deviation_axis()) * anchor.hand)
                .normalize(),
        }
    }
}
