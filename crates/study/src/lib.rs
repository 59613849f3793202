//! # jointlab-study
//!
//! What a study keeps: patients, trial types and trials, and the files that
//! leave the app. Pure: no browser, no files; the app's IndexedDB adapter
//! and the command line drive it.
//!
//! | module | owns |
//! | --- | --- |
//! | [`model`] | the records that are stored (patients, studies, trials, chunks) and their validation |
//! | [`recorder`] | a live trial: raw rows in, one-second chunks and running counts out |
//! | [`analysis`] | repetitions, time beyond thresholds, quality flags in words, the trial report |
//! | [`assemble`] | a stored trial back into a [`Recording`](jointlab_protocol::recording::Recording) |
//! | [`process`] | a trial through a fusion method: its angles and range of motion |
//! | [`rom`] | the range-of-motion summary of an angle series |
//! | [`side`] | the arm a patient has affected and the wrist a trial measured |
//! | [`selection`] | the part of a trial that counts (its trim) |
//! | [`trial_protocol`] | a trial type's instruction, countdown and automatic stop |
//! | [`units`] | each sensor's unit history: what its finished trials showed of its errors |
//! | [`guided`] | the guided calibrations' rules (six-face, table, zero), for the page and the CLI |
//! | [`file_kind`] | what a file brought in is, by its first bytes (zip, gzip, text) |
//! | [`import`] | validating a Recording CSV from disk into a trial and its chunks |
//! | [`backup`] | the whole store in one file, and restoring or merging it |
//! | [`export`] | the Recording, processed and summary CSVs, the XLSX workbook and the zip bundle |
#![forbid(unsafe_code)]

pub mod analysis;
pub mod assemble;
pub mod backup;
pub mod export;
pub mod file_kind;
pub mod guided;
pub mod import;
pub mod markers;
pub mod model;
pub mod normal;
pub mod process;
pub mod recorder;
pub mod rom;
pub mod roster;
pub mod selection;
pub mod side;
pub mod trial_protocol;
pub mod units;
pub mod visit;

pub use model::{
    CalibrationKind, CalibrationRecord, Chunk, DeviationRange, DeviationReading, Gap, Marker,
    MarkerKind, Patient, RadialUlnar, RangeOfMotion, Side, Study, Trial, TrialStatus, TrialType,
    UnitRecord, WristSide,
};
