//! What a clinician reads off a trial, computed from its angles and raw
//! rows: repetitions, time beyond thresholds, quality flags in plain words,
//! and the report that gathers them (shown by the app, written by
//! `jointlab summary`).

pub mod quality;
pub mod repetitions;
pub mod report;
pub mod thresholds;

pub use quality::{Flag, FlagKind};
pub use repetitions::{PeakStats, Repetition, RepetitionParams};
pub use report::TrialReport;
pub use thresholds::TimeBeyond;

/// `m:ss` for a time in seconds, as the flags and tables print it.
pub fn clock(seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    format!("{}:{:02}", s / 60, s % 60)
}
