//! A stored trial back into one piece: its metadata lines and its chunks
//! in order. The Recording CSV export is this text as is, so it holds the
//! rows exactly as they were stored.

use crate::model::{one_line, Chunk, Gap, Trial};
use jointlab_protocol::recording::{
    has_status_columns, key, Metadata, Recording, RecordingError, HEADER, HEADER_WITH_STATUS,
};
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// What the export says about who and when.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Disclosure {
    /// Names and wall-clock dates go out only when this is set; otherwise
    /// the study code and times relative to the trial's start only.
    pub identifying: bool,
}

/// Identifying details a file may carry on opt-in.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Identity {
    pub name: Option<String>,
    pub birth_date: Option<String>,
    /// The trial's start, `YYYY-MM-DDTHH:MM:SSZ`.
    pub started_at: Option<String>,
}

/// Why the stored chunks do not make a whole trial.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AssembleError {
    /// Chunk `seq` is missing (the record says there are `expected`).
    MissingChunk {
        seq: u32,
        expected: u32,
    },
    Format(RecordingError),
}

impl std::fmt::Display for AssembleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AssembleError::MissingChunk { seq, expected } => {
                write!(f, "chunk {seq} of {expected} is missing from the store")
            }
            AssembleError::Format(e) => write!(f, "stored rows do not read back: {e}"),
        }
    }
}

/// The keys of a trial's own metadata (a file's, its calibrations') that a
/// de-identified export carries, besides `calibration_ID`: what processing
/// needs, nothing that could name or date anyone. An identifying export
/// carries every key the trial holds.
pub const DEIDENTIFIED_KEYS: [&str; 7] = [
    key::ACC_LSB_PER_G,
    key::GYRO_LSB_PER_DPS,
    key::MAG_UT_PER_LSB,
    key::TABLE_OFFSET_DEG,
    key::ZERO_OFFSET_DEG,
    key::FLEXION_SIGN,
    key::SELECTION_S,
];

/// Whether a de-identified export may carry the trial's own `key`.
fn deidentified_key(key: &str) -> bool {
    DEIDENTIFIED_KEYS.contains(&key)
        || key
            .strip_prefix(key::CALIBRATION_PREFIX)
            .is_some_and(|id| jointlab_protocol::SensorId::parse(id.as_bytes()).is_some())
}

/// The trial's metadata lines: the roles and the trial's own keys (only
/// [`DEIDENTIFIED_KEYS`] and the sensor calibrations unless `disclosure`
/// is identifying), then the study's. Notes, names and dates go out only
/// when identifying: notes are free text.
pub fn metadata(
    trial: &Trial,
    patient_code: &str,
    disclosure: Disclosure,
    identity: &Identity,
) -> Metadata {
    let mut m = processing_metadata(trial);
    if !disclosure.identifying {
        m.entries
            .retain(|(k, _)| matches!(k.as_str(), key::HAND | key::FOREARM) || deidentified_key(k));
    }
    m.set(key::PATIENT, one_line(patient_code));
    m.set(key::TRIAL_TYPE, one_line(&trial.trial_type));
    m.set(key::STATUS, trial.status.label());
    if let Some(side) = trial.side {
        m.set(key::SIDE, side.label());
    }
    if trial.was_interrupted {
        m.set(key::INTERRUPTED, "true");
    }
    if !trial.gaps.is_empty() {
        m.set(key::GAPS, gaps_value(&trial.gaps));
    }
    if disclosure.identifying {
        if !trial.notes.trim().is_empty() {
            m.set(key::NOTES, one_line(&trial.notes));
        }
        if let Some(name) = &identity.name {
            m.set(key::PATIENT_NAME, one_line(name));
        }
        if let Some(date) = &identity.birth_date {
            m.set(key::BIRTH_DATE, date);
        }
        if let Some(at) = &identity.started_at {
            m.set(key::STARTED_AT, at);
        }
    }
    m
}

/// What processing needs: the trial's own metadata (calibrations, an
/// imported file's keys) and its roles.
fn processing_metadata(trial: &Trial) -> Metadata {
    let mut m = Metadata::default();
    for (key, value) in &trial.metadata {
        m.set(key, value);
    }
    if let Some(hand) = &trial.hand {
        m.set(key::HAND, hand);
    }
    if let Some(forearm) = &trial.forearm {
        m.set(key::FOREARM, forearm);
    }
    m
}

/// Every gap in one value, as `AT_s+LENGTH_s` entries joined by `;`
/// (a metadata key holds one value, so one key per gap would keep only the last).
fn gaps_value(gaps: &[Gap]) -> String {
    gaps.iter()
        .map(|g| format!("{:.3}s+{:.3}s", g.at_s, g.length_s))
        .collect::<Vec<_>>()
        .join(";")
}

/// The chunks in `seq` order, checked against the trial record.
pub fn ordered<'a>(trial: &Trial, chunks: &'a [Chunk]) -> Result<Vec<&'a Chunk>, AssembleError> {
    let mut sorted: Vec<&Chunk> = chunks.iter().collect();
    sorted.sort_by_key(|c| c.seq);
    for (k, c) in sorted.iter().enumerate() {
        if c.seq != k as u32 {
            return Err(AssembleError::MissingChunk {
                seq: k as u32,
                expected: trial.chunks.max(sorted.len() as u32),
            });
        }
    }
    Ok(sorted)
}

/// The Recording CSV text: metadata, header, every stored row.
pub fn recording_csv(
    metadata: &Metadata,
    trial: &Trial,
    chunks: &[Chunk],
) -> Result<String, AssembleError> {
    let sorted = ordered(trial, chunks)?;
    let size: usize = sorted.iter().map(|c| c.text.len()).sum();
    let mut out = String::with_capacity(size + 512);
    for (key, value) in &metadata.entries {
        let _ = writeln!(out, "# {key}={value}");
    }
    // The sensors' own status columns when any row kept them (v2 lines).
    let status = sorted.iter().any(|c| has_status_columns(&c.text));
    out.push_str(if status { HEADER_WITH_STATUS } else { HEADER });
    out.push('\n');
    for c in sorted {
        out.push_str(&c.text);
    }
    Ok(out)
}

/// The trial as a [`Recording`], for processing.
pub fn recording(trial: &Trial, chunks: &[Chunk]) -> Result<Recording, AssembleError> {
    let text = recording_csv(&processing_metadata(trial), trial, chunks)?;
    Recording::parse(text.as_bytes()).map_err(AssembleError::Format)
}
