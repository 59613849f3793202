//! A guided calibration's steps in time: the countdown, the capture (how
//! long each kind holds still), and what the page says at each moment.

use jointlab_study::CalibrationKind;

/// The countdown before a capture, s.
pub(super) const COUNTDOWN_S: f64 = 3.0;
/// How long each face is held in the six-face calibration, s.
const FACE_S: f64 = 9.0;
const FACES: [&str; 6] = [
    "flat, face up (z up)",
    "upside down (z down)",
    "on its left edge (y up)",
    "on its right edge (y down)",
    "standing on its back end (x up)",
    "standing on its front end (x down)",
];

pub(super) fn capture_s(kind: CalibrationKind) -> f64 {
    match kind {
        CalibrationKind::Table => 12.0,
        CalibrationKind::Zero => 10.0,
        CalibrationKind::SixFace => FACE_S * 6.0,
    }
}

/// What the page is doing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Phase {
    Idle,
    Countdown { until_ms: f64 },
    Capturing { started_ms: f64 },
}

/// What the page says at `now_ms` in `phase` of a `kind` calibration.
pub(super) fn prompt(phase: Phase, kind: CalibrationKind, now_ms: f64) -> String {
    match phase {
        Phase::Idle => String::new(),
        Phase::Countdown { until_ms } => format!(
            "Get ready: {:.0}",
            ((until_ms - now_ms) / 1000.0).ceil().max(1.0)
        ),
        Phase::Capturing { started_ms } => {
            let t = (now_ms - started_ms) / 1000.0;
            let left = (capture_s(kind) - t).max(0.0);
            match kind {
                CalibrationKind::SixFace => {
                    let face = ((t / FACE_S).floor() as usize).min(5);
                    format!(
                        "Face {} of 6: {}. Hold still ({:.0} s left)",
                        face + 1,
                        FACES[face],
                        left
                    )
                }
                _ => format!("Hold still ({left:.0} s left)"),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_prompt_counts_down_then_walks_the_six_faces() {
        assert_eq!(prompt(Phase::Idle, CalibrationKind::Table, 0.0), "");
        let ready = Phase::Countdown { until_ms: 3000.0 };
        assert_eq!(prompt(ready, CalibrationKind::Table, 500.0), "Get ready: 3");
        let capture = Phase::Capturing { started_ms: 0.0 };
        assert_eq!(
            prompt(capture, CalibrationKind::Table, 2000.0),
            "Hold still (10 s left)"
        );
        assert_eq!(
            prompt(capture, CalibrationKind::SixFace, 10_000.0),
            "Face 2 of 6: upside down (z down). Hold still (44 s left)"
        );
    }
}
