//! Reading a Recording CSV from disk: plain or gzip-compressed (detected by
//! its magic bytes, whatever the file is called). Errors name the file and,
//! for format errors, the line.

use anyhow::{bail, Context, Result};
use flate2::read::MultiGzDecoder;
use jointlab_fusion::input::InputBuilder;
use jointlab_protocol::recording::{self, ReadError, Recording};
use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

/// The most bytes one recording is read to, once decompressed: about 24
/// hours of two sensors at 100 Hz (some 60 bytes a row). A larger file, or
/// a small one that inflates past it (a gzip bomb), is refused, so its
/// rows never fill the memory.
pub const MAX_RECORDING_BYTES: u64 = 1 << 30;

/// Reads a recording; a file with no data row at all is an error.
pub fn read_recording(path: &Path) -> Result<Recording> {
    read_capped(path, MAX_RECORDING_BYTES)
}

/// Reads a recording's rows in a stream into each sensor's series, as the
/// methods take them; the recording returned holds the rest (metadata,
/// malformed rows) but no rows. A file with no data row is an error.
pub fn read_input(path: &Path) -> Result<(Recording, InputBuilder)> {
    let mut builder = InputBuilder::default();
    let mut rows = 0usize;
    let head = read_capped_with(path, MAX_RECORDING_BYTES, |input| {
        recording::read_rows(input, &mut |row| {
            rows += 1;
            builder.push(&row);
        })
    })?;
    no_rows_is_an_error(path, &head, rows)?;
    Ok((head, builder))
}

fn read_capped(path: &Path, cap: u64) -> Result<Recording> {
    let recording = read_capped_with(path, cap, |input| recording::read(input))?;
    no_rows_is_an_error(path, &recording, recording.rows.len())?;
    Ok(recording)
}

/// `read` over the file, decompressed if it is gzip, cut at `cap` bytes.
fn read_capped_with(
    path: &Path,
    cap: u64,
    read: impl FnOnce(&mut dyn BufRead) -> Result<Recording, ReadError>,
) -> Result<Recording> {
    let shown = path.display();
    let file = File::open(path).with_context(|| format!("{shown}: cannot open"))?;
    let mut reader = BufReader::with_capacity(1 << 16, file);
    let compressed = reader
        .fill_buf()
        .with_context(|| format!("{shown}: cannot read"))?
        .starts_with(&jointlab_study::file_kind::GZIP_MAGIC);
    let input: Box<dyn BufRead> = if compressed {
        Box::new(BufReader::with_capacity(
            1 << 16,
            MultiGzDecoder::new(reader),
        ))
    } else {
        Box::new(reader)
    };
    let mut input = input.take(cap + 1);
    let read = read(&mut input);
    if input.limit() == 0 {
        bail!(
            "{shown}: more than {} MiB{}: not read as one recording (split it, or check it is one)",
            cap >> 20,
            if compressed { " once decompressed" } else { "" }
        );
    }
    let recording = read.map_err(|error| match error {
        ReadError::Io(e) => anyhow::Error::new(e).context(format!("{shown}: cannot read")),
        ReadError::Format(e) => anyhow::anyhow!("{shown}: {e}"),
    })?;
    Ok(recording)
}

/// A recording of no well-formed data row is refused, with what is wrong.
fn no_rows_is_an_error(path: &Path, recording: &Recording, rows: usize) -> Result<()> {
    let shown = path.display();
    if rows == 0 {
        match recording.main_problem() {
            Some((reason, line)) => bail!(
                "{shown}: no well-formed data row in the file: mostly {reason}{} ({})",
                line.map(|l| format!(", first at line {l}"))
                    .unwrap_or_default(),
                recording.malformed.describe()
            ),
            None => bail!("{shown}: no data rows: not a recording"),
        }
    }
    Ok(())
}

/// The recordings under `dir` (`.csv`, `.csv.gz`, searched recursively,
/// symbolic links followed; the simulator's `*.truth.csv` skipped), each
/// file once however many links lead to it, sorted (so the output order is
/// stable). What could not be walked (an unlistable folder, a link loop, a
/// name that is not UTF-8) is said on standard error and skipped: the rest
/// goes on. Only `dir` itself missing or unreadable is an error.
pub fn recordings_under(dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::read_dir(dir).with_context(|| format!("{}: cannot list", dir.display()))?;
    let mut found = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for entry in walkdir::WalkDir::new(dir).follow_links(true) {
        let entry = match entry {
            Ok(entry) => entry,
            Err(e) => {
                let at = e
                    .path()
                    .map_or_else(|| dir.display().to_string(), |p| p.display().to_string());
                if e.loop_ancestor().is_some() {
                    eprintln!("warning: {at}: a link back to a folder above it: not followed");
                } else {
                    eprintln!(
                        "warning: {at}: skipped: {}",
                        e.io_error()
                            .map_or_else(|| e.to_string(), |io| io.to_string())
                    );
                }
                continue;
            }
        };
        if !entry.file_type().is_file() {
            continue;
        }
        let Some(name) = entry.file_name().to_str() else {
            eprintln!(
                "warning: {}: skipped: the file name is not UTF-8",
                entry.path().display()
            );
            continue;
        };
        if (name.ends_with(".csv") || name.ends_with(".csv.gz")) && !name.contains(".truth.csv") {
            // One file reached by two paths counts once.
            let key = entry
                .path()
                .canonicalize()
                .unwrap_or_else(|_| entry.path().to_path_buf());
            if seen.insert(key) {
                found.push(entry.into_path());
            }
        }
    }
    found.sort();
    Ok(found)
}

/// Refuses an output that would replace one of `inputs` (the same file,
/// through a symbolic or a hard link too): the recording would be lost.
pub fn refuse_overwriting(out: &Path, inputs: &[PathBuf]) -> Result<()> {
    for input in inputs {
        if same_file::is_same_file(out, input).unwrap_or(false) {
            bail!(
                "{}: is the recording {} itself: writing there would replace it; choose another output file",
                out.display(),
                input.display()
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn a_file_that_inflates_past_the_cap_is_refused_naming_it() {
        let dir = std::env::temp_dir().join(format!("jointlab-cap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let row = "10,11,1,2,3,4,5,6,7,8,9,10\n";
        let text = format!("{}\n{}", recording::HEADER, row.repeat(100_000));
        let path = dir.join("bomb.csv.gz");
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
        gz.write_all(text.as_bytes()).unwrap();
        let packed = gz.finish().unwrap();
        assert!(
            packed.len() < (1 << 20) / 8,
            "{} bytes packed",
            packed.len()
        );
        std::fs::write(&path, packed).unwrap();
        let err = read_capped(&path, 1 << 20).unwrap_err().to_string();
        assert!(err.contains("more than 1 MiB once decompressed"), "{err}");
        assert!(err.starts_with(&path.display().to_string()), "{err}");
        // The same file under a cap it fits is read whole.
        assert_eq!(read_capped(&path, 4 << 20).unwrap().rows.len(), 100_000);
        let plain = dir.join("big.csv");
        std::fs::write(&plain, &text).unwrap();
        let err = read_capped(&plain, 1 << 20).unwrap_err().to_string();
        assert!(err.contains("more than 1 MiB: not read"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
