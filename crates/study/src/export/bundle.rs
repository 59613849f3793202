//! A zip of a patient's trials for collaborators: each trial's Recording
//! CSV and processed CSV, the summary, and a note on the convention.

use super::CONVENTION;
use serde::{Deserialize, Serialize};
use std::io::{Cursor, Write};
use zip::write::SimpleFileOptions;
use zip::ZipWriter;

/// A file to put in the bundle: every file the app bundles is text (CSV).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Entry {
    /// Path inside the zip, `/`-separated.
    pub path: String,
    /// The file's contents, UTF-8.
    pub text: String,
}

/// The zip's bytes: `entries`, plus `README.txt`.
pub fn bundle(entries: &[Entry]) -> zip::result::ZipResult<Vec<u8>> {
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("README.txt", options)?;
    writeln!(
        zip,
        "JointLab export\n\nrecordings/: raw Recording CSVs (the format of JointLab's docs/formats.md), times relative to each trial's start\n\
processed/: angles per trial (time_s,flexion_deg,deviation_deg)\nsummary.csv: one row per trial\n\nAngle convention: {CONVENTION}"
    )?;
    for e in entries {
        zip.start_file(e.path.as_str(), options)?;
        zip.write_all(e.text.as_bytes())?;
    }
    Ok(zip.finish()?.into_inner())
}
