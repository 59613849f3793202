//! Every file that leaves the app. De-identified by default (study code and
//! times relative to each trial's start); names and dates only when the
//! caller passes [`Disclosure`] with `identifying` set.
//!
//! | module | file |
//! | --- | --- |
//! | [`processed`] | one trial's angles, with units and the angle convention in its header lines |
//! | [`summary`] | one row per trial: counts, losses, range of motion |
//! | [`workbook`] | an XLSX workbook (summary sheet, one sheet of angles per trial) |
//! | [`bundle`] | a zip of a patient's trials for collaborators |
//! | [`job`] | the workbook or the zip as one value, for the app's export module |
//!
//! The raw Recording CSV of a trial is [`crate::assemble::recording_csv`].

pub mod bundle;
pub mod job;
pub mod processed;
pub mod summary;
pub mod workbook;

pub use crate::assemble::{Disclosure, Identity};

use crate::model::Trial;

/// The angle convention, as written into processed files (docs/formats.md).
pub const CONVENTION: &str = "JointLab (docs/formats.md): R_rel(forearm sensor -> hand sensor) = Ry(-flexion) * Rz(deviation) * Rx(axial); \
flexion positive towards the palm, extension negative, unwrapped in time; \
deviation positive about the forearm sensor's dorsal z axis (radial on a right hand, ulnar on a left hand)";

/// The units of the processed columns.
pub const UNITS: &str = "time_s: seconds since the first hand sample, on the hand sensor's own clock; flexion_deg, deviation_deg: degrees";

/// A trial with what its files need to know about its patient.
#[derive(Clone, Copy, Debug)]
pub struct TrialRef<'a> {
    pub trial: &'a Trial,
    /// The study code or pseudonym.
    pub patient_code: &'a str,
    pub identity: &'a Identity,
}

/// A file name for a trial: `CODE_trial-ID_type` with only safe characters.
pub fn file_stem(patient_code: &str, trial: &Trial) -> String {
    let id = trial.id.unwrap_or(0);
    safe_name(&format!("{patient_code}_trial-{id}_{}", trial.trial_type))
}

/// Letters, digits, `-` and `_`; anything else becomes `-`, runs collapsed.
pub fn safe_name(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        let c = if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
            c
        } else {
            '-'
        };
        if !(c == '-' && out.ends_with('-')) {
            out.push(c);
        }
    }
    let out = out.trim_matches('-').to_string();
    if out.is_empty() {
        "trial".into()
    } else {
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_names_are_safe() {
        assert_eq!(
            safe_name("CP 01/../<img>_trial-3_Active range"),
            "CP-01-img-_trial-3_Active-range"
        );
        assert_eq!(safe_name("???"), "trial");
    }
}
