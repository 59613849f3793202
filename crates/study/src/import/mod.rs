//! A Recording CSV from disk (bare thesis-format files included) made into
//! a trial and its chunks, after checking all of it: an import either
//! stores a whole, valid trial or nothing.

use crate::model::{Chunk, Trial, TrialStatus};
use crate::process;
use jointlab_protocol::recording::{key, ChunkedReader, Recording, RecordingWriter, Row};
use jointlab_protocol::summary::sensor_stats;
use serde::{Deserialize, Serialize};
use std::fmt;

mod bundle;
pub use bundle::{import_bundle, import_gzip};

/// More malformed rows than this fraction of all data rows, and the file
/// is not taken for a recording.
pub const MAX_MALFORMED_FRACTION: f64 = 0.05;
/// Rows per stored chunk of an imported trial.
pub const ROWS_PER_CHUNK: usize = 1000;

/// Why a file was not imported: the file, the line (1-based) when one is to blame, and what.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ImportError {
    pub file: String,
    pub line: Option<u64>,
    pub message: String,
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}, line {line}: {}", self.file, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

/// A validated file, ready to store: the trial (without ids) and its chunks
/// (`trial_id` 0 until the store assigns one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Imported {
    pub trial: Trial,
    pub chunks: Vec<Chunk>,
    /// Things worth telling that did not stop the import (a few malformed rows).
    pub warnings: Vec<String>,
    /// The patient the file names (its `patient=` line), if it does.
    pub patient_code: Option<String>,
}

/// The largest file the app imports, bytes: about five hours of two
/// sensors, and what a browser tab that may be recording can hold parsed.
/// The command line reads larger files.
pub const MAX_IMPORT_BYTES: u64 = 256 * 1024 * 1024;

/// A file being imported, read in pieces: the browser reads a file in
/// slices, so that a recording in progress keeps its share of the tab and
/// the file is never held whole.
pub struct FileImport {
    file: String,
    reader: ChunkedReader,
}

impl FileImport {
    /// Starts the import of `file_name`, `size` bytes long; a file over
    /// [`MAX_IMPORT_BYTES`] is refused before any of it is read.
    pub fn start(file_name: &str, size: u64) -> Result<Self, ImportError> {
        if size > MAX_IMPORT_BYTES {
            return Err(ImportError {
                file: file_name.into(),
                line: None,
                message: format!(
                    "the file is {:.0} MB and the app imports files up to {} MB; \
                     read it with the jointlab command line, or split it",
                    size as f64 / 1e6,
                    MAX_IMPORT_BYTES / 1_000_000
                ),
            });
        }
        Ok(Self {
            file: file_name.into(),
            reader: ChunkedReader::default(),
        })
    }

    /// Reads the file's next piece.
    pub fn feed(&mut self, piece: &[u8]) -> Result<(), ImportError> {
        let fed = self.reader.feed(piece);
        self.not_text()?;
        fed.map_err(|e| self.error(Some(e.line), e.message))
    }

    /// Validates the whole file as a trial of `patient_id`; the trial type
    /// is the file's `trial_type=` metadata, else `default_type`.
    pub fn finish(
        mut self,
        patient_id: u32,
        default_type: &str,
        now_epoch_ms: f64,
    ) -> Result<Imported, ImportError> {
        let ended = self.reader.end();
        self.not_text()?;
        ended.map_err(|e| self.error(Some(e.line), e.message))?;
        let Self { file, reader } = self;
        let recording = reader
            .finish()
            .expect("the file's last line was read by `end`");
        validate(&file, recording, patient_id, default_type, now_epoch_ms)
    }

    fn not_text(&self) -> Result<(), ImportError> {
        match self.reader.first_line_not_text() {
            Some(_) => Err(self.error(
                None,
                "this is not a text file (a Recording CSV is plain text)".into(),
            )),
            None => Ok(()),
        }
    }

    fn error(&self, line: Option<u64>, message: String) -> ImportError {
        ImportError {
            file: self.file.clone(),
            line,
            message,
        }
    }
}

/// Validates `bytes` (the file `file_name`) as a trial of `patient_id`.
/// The trial type is the file's `trial_type=` metadata, else `default_type`.
pub fn import(
    file_name: &str,
    bytes: &[u8],
    patient_id: u32,
    default_type: &str,
    now_epoch_ms: f64,
) -> Result<Imported, ImportError> {
    let mut file = FileImport::start(file_name, bytes.len() as u64)?;
    file.feed(bytes)?;
    file.finish(patient_id, default_type, now_epoch_ms)
}

/// The trial and chunks of a parsed file, after checking all of it.
fn validate(
    file_name: &str,
    recording: Recording,
    patient_id: u32,
    default_type: &str,
    now_epoch_ms: f64,
) -> Result<Imported, ImportError> {
    let error = |line: Option<u64>, message: String| ImportError {
        file: file_name.into(),
        line,
        message,
    };
    // A calibration processing could not read would fail every time the
    // trial is opened or exported: refused now, with its key.
    process::check_calibrations(&recording.metadata).map_err(|e| error(None, e))?;
    let side = process::wrist_side(&recording.metadata).map_err(|e| error(None, e))?;
    let malformed = recording.malformed.total();
    let data_rows = recording.rows.len() as u64 + malformed;
    if let Some((reason, line)) = recording.main_problem() {
        if recording.rows.is_empty() || malformed as f64 > MAX_MALFORMED_FRACTION * data_rows as f64
        {
            return Err(error(
                line,
                format!(
                    "{reason}; {malformed} of {data_rows} data rows are not well formed ({}), so this is not read as a recording",
                    recording.malformed.describe()
                ),
            ));
        }
    }
    if recording.rows.is_empty() {
        return Err(error(
            None,
            "no data rows: a recording needs at least one sensor line".into(),
        ));
    }
    let mut warnings = Vec::new();
    if malformed > 0 {
        let lines: Vec<String> = recording
            .malformed_lines
            .iter()
            .take(5)
            .map(|(line, reason)| format!("line {line} ({reason})"))
            .collect();
        warnings.push(format!(
            "{file_name}: {malformed} malformed rows skipped: {}",
            lines.join(", ")
        ));
    }
    let stats = sensor_stats(&recording);
    let duration_s = match (
        recording.rows.first().and_then(|r| r.host_ms),
        recording.rows.last().and_then(|r| r.host_ms),
    ) {
        (Some(a), Some(b)) if b >= a => (b - a) / 1000.0,
        _ => stats.iter().map(|(_, s)| s.span_ms).max().unwrap_or(0) as f64 / 1000.0,
    };
    let meta = &recording.metadata;
    let mut trial = Trial::new(
        patient_id,
        meta.get(key::TRIAL_TYPE).unwrap_or(default_type),
        TrialStatus::Imported,
        now_epoch_ms,
        &format!("file {file_name}"),
    );
    trial.duration_s = duration_s;
    trial.samples = recording.rows.len() as u64;
    trial.lost = stats.iter().map(|(_, s)| s.lost).sum();
    trial.malformed = malformed;
    trial.hand = meta.hand();
    trial.forearm = meta.forearm();
    trial.notes = meta.get(key::NOTES).unwrap_or_default().into();
    trial.side = side;
    // What an export of this app wrote of the trial record itself.
    trial.gaps = meta.get(key::GAPS).map(parse_gaps).unwrap_or_default();
    trial.was_interrupted = meta.get(key::INTERRUPTED) == Some("true");
    // The file's own metadata, less what the trial record holds itself.
    trial.metadata = meta
        .entries
        .iter()
        .filter(|(k, _)| {
            !matches!(
                k.as_str(),
                key::HAND
                    | key::FOREARM
                    | key::TRIAL_TYPE
                    | key::NOTES
                    | key::STATUS
                    | key::PATIENT
                    | key::GAPS
                    | key::INTERRUPTED
                    | key::SIDE
            )
        })
        .cloned()
        .collect();
    // Host times relative to the first row's, as a live trial stores them:
    // a file's own origin may be a wall clock, which dates the trial.
    let origin_ms = recording.rows.iter().find_map(|r| r.host_ms);
    let chunks: Vec<Chunk> = recording
        .rows
        .chunks(ROWS_PER_CHUNK)
        .enumerate()
        .map(|(seq, rows)| {
            let mut writer = RecordingWriter::rows_only(String::new());
            for row in rows {
                let row = Row {
                    host_ms: row.host_ms.zip(origin_ms).map(|(h, o)| relative_ms(h, o)),
                    ..*row
                };
                writer
                    .write_row(&row)
                    .expect("writing to a String cannot fail");
            }
            Chunk {
                trial_id: 0,
                seq: seq as u32,
                rows: rows.len() as u32,
                text: writer.into_inner(),
            }
        })
        .collect();
    trial.chunks = chunks.len() as u32;
    trial.rom = process::range_of_motion(&trial, &recording);
    let patient_code = meta
        .get("patient")
        .map(|c| c.trim().to_string())
        .filter(|c| !c.is_empty());
    Ok(Imported {
        trial,
        chunks,
        warnings,
        patient_code,
    })
}

/// The gaps of an export's `gaps=` line (`AT_s+LENGTH_s` joined by `;`);
/// an entry that is not two finite, non-negative numbers is left out.
fn parse_gaps(value: &str) -> Vec<crate::Gap> {
    value
        .split(';')
        .filter_map(|entry| {
            let (at, length) = entry.trim().split_once('+')?;
            let number = |t: &str| {
                t.trim()
                    .trim_end_matches('s')
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite() && *v >= 0.0)
            };
            Some(crate::Gap {
                at_s: number(at)?,
                length_s: number(length)?,
            })
        })
        .collect()
}

/// `host_ms` from `origin_ms`, to the microsecond (a browser's clock
/// gives no finer), so the text stays short: 10 ms, not 10.000000000005821.
fn relative_ms(host_ms: f64, origin_ms: f64) -> f64 {
    ((host_ms - origin_ms) * 1000.0).round() / 1000.0
}
