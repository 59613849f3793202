//! `--history DIR`: what earlier recordings of the same sensors show of
//! their units' errors (each accelerometer's offsets and scale, each
//! gyroscope's scale), pooled per sensor id, so that a trial is corrected
//! by all of them ([`jointlab_fusion::wrist::UnitEvidence`]).

use crate::input::{read_recording, recordings_under};
use anyhow::Result;
use jointlab_fusion::wrist::{self, UnitEvidence, WristParams};
use jointlab_fusion::{Roles, TwoSensorInput};
use jointlab_protocol::SensorId;
use rayon::prelude::*;
use std::path::Path;

/// The evidence for `ids` ([hand, forearm]) in the recordings under `dir`,
/// `skip` left out (the trial being processed). A sensor counts wherever
/// it was worn, hand or forearm. A file that cannot be read is named on
/// standard error and left out.
pub fn units_history(dir: &Path, ids: [SensorId; 2], skip: &Path) -> Result<[UnitEvidence; 2]> {
    let skip = skip.canonicalize().ok();
    let files: Vec<_> = recordings_under(dir)?
        .into_iter()
        .filter(|f| f.canonicalize().ok() != skip)
        .collect();
    let found: Vec<Vec<(SensorId, UnitEvidence)>> = files
        .par_iter()
        .map(|path| match evidence_of(path) {
            Ok(found) => found,
            Err(e) => {
                eprintln!("note: left out of the history: {e:#}");
                Vec::new()
            }
        })
        .collect();
    let mut history: [UnitEvidence; 2] = Default::default();
    for (id, evidence) in found.iter().flatten() {
        for (wanted, h) in ids.iter().zip(&mut history) {
            if id == wanted {
                h.merge(evidence);
            }
        }
    }
    for (id, h) in ids.iter().zip(&history) {
        eprintln!("history: sensor {id} from {} recording(s)", h.trials);
    }
    Ok(history)
}

/// Each sensor of a recording's pair with what the recording shows of it.
fn evidence_of(path: &Path) -> Result<Vec<(SensorId, UnitEvidence)>> {
    let recording = read_recording(path)?;
    let roles = Roles::resolve(&recording, None, None)
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    let input = TwoSensorInput::from_recording(&recording, roles);
    let [hand, forearm] = wrist::unit_evidence(&input, &WristParams::default());
    Ok(vec![(roles.hand, hand), (roles.forearm, forearm)])
}
