//! `--history`: what recordings of the same sensors show of their units'
//! errors (each accelerometer's offsets and scale, each gyroscope's
//! scale), pooled per sensor id, so that a trial is corrected by all of
//! them ([`jointlab_fusion::wrist::UnitEvidence`]). `angles` takes them from
//! a folder; `summary` from the folder it summarises, each file's from the
//! others.

use crate::input::{read_input, recordings_under};
use anyhow::Result;
use jointlab_fusion::wrist::UnitEvidence;
use jointlab_fusion::Roles;
use jointlab_protocol::recording::Recording;
use jointlab_protocol::SensorId;
use jointlab_study::process::sensor_key;
use jointlab_study::units::evidence_of_input;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Each file's sensors with what the file shows of them (none for a file
/// that cannot be read: it is named on standard error).
pub type FoundEvidence = Vec<Vec<(SensorId, UnitEvidence)>>;

/// The evidence of every file, in parallel.
pub fn evidence_of_files(files: &[PathBuf]) -> FoundEvidence {
    files
        .par_iter()
        .map(|path| match evidence_of(path) {
            Ok(found) => found,
            Err(e) => {
                eprintln!("note: left out of the history: {e:#}");
                Vec::new()
            }
        })
        .collect()
}

/// The evidence for `ids` ([hand, forearm]) in the recordings under `dir`,
/// `skip` left out (the trial being processed). A sensor counts wherever
/// it was worn, hand or forearm.
pub fn units_history(dir: &Path, ids: [SensorId; 2], skip: &Path) -> Result<[UnitEvidence; 2]> {
    let skip = skip.canonicalize().ok();
    let files: Vec<_> = recordings_under(dir)?
        .into_iter()
        .filter(|f| f.canonicalize().ok() != skip)
        .collect();
    let history = pooled(&evidence_of_files(&files), ids, None);
    for (id, h) in ids.iter().zip(&history) {
        eprintln!("history: sensor {id} from {} recording(s)", h.trials);
    }
    Ok(history)
}

/// The evidence for `ids` in `found`, file `except` left out.
pub fn pooled(
    found: &FoundEvidence,
    ids: [SensorId; 2],
    except: Option<usize>,
) -> [UnitEvidence; 2] {
    let mut history: [UnitEvidence; 2] = Default::default();
    for (_, file) in found.iter().enumerate().filter(|(k, _)| Some(*k) != except) {
        for (id, evidence) in file {
            for (wanted, h) in ids.iter().zip(&mut history) {
                if id == wanted {
                    h.merge(evidence);
                }
            }
        }
    }
    history
}

/// A sensor the recording's six-face calibration corrects is corrected by
/// that, not by its history (which is of raw readings): its history is
/// dropped.
pub fn leave_calibrated_sensors(
    history: &mut [UnitEvidence; 2],
    recording: &Recording,
    roles: Roles,
) {
    for (id, h) in [roles.hand, roles.forearm].iter().zip(history) {
        if recording.metadata.get(&sensor_key(*id)).is_some() {
            *h = UnitEvidence::default();
        }
    }
}

/// Each sensor of a recording's pair with what the recording shows of it.
fn evidence_of(path: &Path) -> Result<Vec<(SensorId, UnitEvidence)>> {
    let (recording, rows) = read_input(path)?;
    let roles = Roles::resolve_among(rows.sensor_ids(), &recording.metadata, None, None)
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    let input = rows.into_input(recording.metadata.scale(), roles);
    Ok(evidence_of_input(&input, roles).into())
}
