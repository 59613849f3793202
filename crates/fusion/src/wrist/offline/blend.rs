//! The two passes blended sample by sample by their confidence.

use crate::angles::wrap_180;
use crate::output::{AngleSample, AngleSeries, Caveats, Quality, WristSample};
use alloc::vec::Vec;

/// What the blend takes of a backward pass's sample.
#[derive(Clone, Copy)]
pub(super) struct Blended {
    flexion_deg: f64,
    deviation_deg: f64,
    confidence: f64,
    rest: bool,
}

impl Blended {
    pub(super) fn of(w: &WristSample) -> Self {
        Self {
            flexion_deg: w.angle.flexion_deg,
            deviation_deg: w.angle.deviation_deg,
            confidence: w.quality.confidence,
            rest: w.quality.rest,
        }
    }

    /// The forward sample `f` and this backward one blended by confidence.
    pub(super) fn blend(&self, f: &WristSample) -> (AngleSample, Quality) {
        let (wf, wb) = (f.quality.confidence + 1e-6, self.confidence + 1e-6);
        // The passes unwrap from opposite ends: bring the backward one to the forward one's turn.
        let flexion_b = f.angle.flexion_deg + wrap_180(self.flexion_deg - f.angle.flexion_deg);
        let mix = |x: f64, y: f64| (wf * x + wb * y) / (wf + wb);
        let mut angle = f.angle;
        angle.flexion_deg = mix(f.angle.flexion_deg, flexion_b);
        angle.deviation_deg = mix(f.angle.deviation_deg, self.deviation_deg);
        let quality = Quality {
            rest: f.quality.rest || self.rest,
            confidence: f.quality.confidence.max(self.confidence),
            ..f.quality
        };
        (angle, quality)
    }
}

/// The two passes blended by confidence.
pub(super) fn blend(forward: &[WristSample], backward: &[WristSample]) -> AngleSeries {
    let mut series = AngleSeries {
        samples: Vec::with_capacity(forward.len()),
        quality: Vec::with_capacity(forward.len()),
        caveats: Caveats::default(),
    };
    for (f, b) in forward.iter().zip(backward) {
        let (angle, quality) = Blended::of(b).blend(f);
        series.samples.push(angle);
        series.quality.push(quality);
    }
    series
}
