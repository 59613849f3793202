//! Collaborators' files: a zip bundle another site exported (this app's
//! "Export all (zip)"), and a single gzip-compressed Recording CSV.
//!
//! A bundle is read whole and every recording in it validated before
//! anything is stored: it imports whole or not at all. Each trial names
//! its patient by the code in its `patient=` line; nothing else about the
//! patient is taken or invented.

use super::{FileImport, ImportError, Imported, MAX_IMPORT_BYTES};
use crate::{Marker, MarkerKind};
use flate2::read::GzDecoder;
use std::io::{Cursor, Read};

/// Bytes fed to an import at a time.
const PIECE_BYTES: usize = 1 << 20;

fn whole(file: &str, message: impl Into<String>) -> ImportError {
    ImportError {
        file: file.into(),
        line: None,
        message: message.into(),
    }
}

/// Feeds `reader` to an import of `name` in pieces, at most
/// [`MAX_IMPORT_BYTES`] of it.
fn import_from(
    name: &str,
    reader: impl Read,
    patient_id: u32,
    default_type: &str,
    now_epoch_ms: f64,
) -> Result<Imported, ImportError> {
    let mut import = FileImport::start(name, 0)?;
    let mut reader = reader.take(MAX_IMPORT_BYTES + 1);
    let mut piece = vec![0u8; PIECE_BYTES];
    let mut total = 0u64;
    loop {
        let n = reader.read(&mut piece).map_err(|_| {
            whole(
                name,
                "the compressed data is damaged or cut short: nothing was imported",
            )
        })?;
        if n == 0 {
            break;
        }
        total += n as u64;
        if total > MAX_IMPORT_BYTES {
            return Err(whole(
                name,
                format!(
                    "it decompresses to more than {} MB, which the app does not import; read it with the jointlab command line",
                    MAX_IMPORT_BYTES / 1_000_000
                ),
            ));
        }
        import.feed(&piece[..n])?;
    }
    import.finish(patient_id, default_type, now_epoch_ms)
}

/// A gzip-compressed Recording CSV (`.csv.gz`), decompressed as it is read.
pub fn import_gzip(
    file_name: &str,
    bytes: &[u8],
    patient_id: u32,
    default_type: &str,
    now_epoch_ms: f64,
) -> Result<Imported, ImportError> {
    if !crate::file_kind::is_gzip(bytes) {
        return Err(whole(file_name, "this is not a gzip-compressed file"));
    }
    import_from(
        file_name,
        GzDecoder::new(bytes),
        patient_id,
        default_type,
        now_epoch_ms,
    )
}

/// Every recording of a zip bundle (`recordings/*.csv`), validated, with
/// its markers from the bundle's angles file beside it
/// (`processed/NAME_angles.csv`, `# marker=` lines). Each names its
/// patient ([`Imported::patient_code`]); its `patient_id` is 0 until the
/// app finds or makes the patient.
pub fn import_bundle(
    file_name: &str,
    bytes: &[u8],
    now_epoch_ms: f64,
) -> Result<Vec<Imported>, ImportError> {
    let mut zip = zip::ZipArchive::new(Cursor::new(bytes)).map_err(|_| {
        whole(
            file_name,
            "this is not a zip, or the zip is damaged or cut short: nothing was imported",
        )
    })?;
    let names: Vec<String> = zip
        .file_names()
        .filter_map(|n| n.ok().map(|n| n.into_owned()))
        .collect();
    let mut recordings: Vec<&String> = names
        .iter()
        .filter(|n| n.starts_with("recordings/") && n.ends_with(".csv"))
        .collect();
    recordings.sort();
    if recordings.is_empty() {
        return Err(whole(
            file_name,
            "this zip holds no recordings (a JointLab bundle has recordings/*.csv): nothing was imported",
        ));
    }
    let mut out = Vec::with_capacity(recordings.len());
    for path in recordings {
        let name = format!("{file_name}: {path}");
        let entry = zip
            .by_name(path)
            .map_err(|_| whole(&name, "cannot be read from the zip"))?;
        if entry.size() > MAX_IMPORT_BYTES {
            FileImport::start(&name, entry.size())?;
        }
        let mut imported = import_from(&name, entry, 0, "Imported", now_epoch_ms)?;
        if imported.patient_code.is_none() {
            return Err(whole(
                &name,
                "it has no patient= line, so its patient is unknown: import it on that patient's Trials page",
            ));
        }
        imported.trial.source = format!("bundle {file_name}: {path}");
        let stem = path
            .trim_start_matches("recordings/")
            .trim_end_matches(".csv");
        if let Ok(mut angles) = zip.by_name(&format!("processed/{stem}_angles.csv")) {
            let mut text = String::new();
            if angles
                .by_ref()
                .take(MAX_IMPORT_BYTES)
                .read_to_string(&mut text)
                .is_ok()
            {
                imported.trial.markers = markers(&text);
            }
        }
        out.push(imported);
    }
    Ok(out)
}

/// The markers of an angles file's `# marker=AT_s,KIND,LABEL` lines.
fn markers(angles_csv: &str) -> Vec<Marker> {
    angles_csv
        .lines()
        .take_while(|l| l.starts_with('#'))
        .filter_map(|l| {
            let value = l.strip_prefix("# marker=")?;
            let mut parts = value.splitn(3, ',');
            let at_s = parts
                .next()?
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())?;
            let kind = match parts.next()?.trim() {
                "repetition" => MarkerKind::Repetition,
                "tap" => MarkerKind::Tap,
                _ => MarkerKind::Event,
            };
            let label = parts.next().unwrap_or_default().trim();
            // The label is the kind's own name when the marker had no text.
            let text = if label == kind.label() { "" } else { label };
            Some(Marker {
                at_s,
                kind,
                text: text.to_string(),
            })
        })
        .collect()
}
