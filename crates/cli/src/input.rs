//! Reading a Recording CSV from disk: plain or gzip-compressed (detected by
//! its magic bytes, whatever the file is called). Errors name the file and,
//! for format errors, the line.

use anyhow::{bail, Context, Result};
use flate2::read::MultiGzDecoder;
use jointlab_protocol::recording::{self, ReadError, Recording};
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];

/// Reads a recording; a file with no data row at all is an error.
pub fn read_recording(path: &Path) -> Result<Recording> {
    let shown = path.display();
    let file = File::open(path).with_context(|| format!("{shown}: cannot open"))?;
    let mut reader = BufReader::with_capacity(1 << 16, file);
    let compressed = reader
        .fill_buf()
        .with_context(|| format!("{shown}: cannot read"))?
        .starts_with(&GZIP_MAGIC);
    let input: Box<dyn BufRead> = if compressed {
        Box::new(BufReader::with_capacity(
            1 << 16,
            MultiGzDecoder::new(reader),
        ))
    } else {
        Box::new(reader)
    };
    let recording = recording::read(input).map_err(|error| match error {
        ReadError::Io(e) => anyhow::Error::new(e).context(format!("{shown}: cannot read")),
        ReadError::Format(e) => anyhow::anyhow!("{shown}: {e}"),
    })?;
    if recording.rows.is_empty() {
        match recording.malformed_lines.first() {
            Some((line, reason)) => bail!(
                "{shown}: line {line}: no well-formed data row in the file (first problem: {reason})"
            ),
            None => bail!("{shown}: no data rows: not a recording"),
        }
    }
    Ok(recording)
}

/// The recordings under `dir` (`.csv`, `.csv.gz`, searched recursively;
/// the simulator's `*.truth.csv` skipped), sorted (so the output order is stable).
pub fn recordings_under(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(folder) = pending.pop() {
        let entries = std::fs::read_dir(&folder)
            .with_context(|| format!("{}: cannot list", folder.display()))?;
        for entry in entries {
            let path = entry
                .with_context(|| format!("{}: cannot list", folder.display()))?
                .path();
            let name = path
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or_default();
            if path.is_dir() {
                pending.push(path);
            } else if (name.ends_with(".csv") || name.ends_with(".csv.gz"))
                && !name.contains(".truth.csv")
            {
                found.push(path);
            }
        }
    }
    found.sort();
    Ok(found)
}
