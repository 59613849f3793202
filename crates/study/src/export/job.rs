//! The binary exports (the workbook, the zip) as one value each, so the app
//! can hand them (serialised) to its file module: a second wasm it loads on
//! the first such export, which keeps the XLSX and zip writers out of the
//! first load. The module runs [`Job::run`]; native callers may too.

use super::{bundle, workbook, Disclosure, Identity, TrialRef};
use crate::model::Trial;
use jointlab_fusion::AngleSeries;
use serde::{Deserialize, Serialize};

/// One export, with everything it reads.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Job {
    /// [`workbook::workbook`] of a patient's trials.
    Workbook(WorkbookJob),
    /// [`bundle::bundle`] of these files.
    Bundle(Vec<bundle::Entry>),
}

/// What [`workbook::workbook`] reads, owned.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorkbookJob {
    /// The study code or pseudonym.
    pub patient_code: String,
    /// Each trial with what its files may say about its patient.
    pub trials: Vec<(Trial, Identity)>,
    /// `angles[k]` belongs to `trials[k]` (`None`: no pair, no sheet).
    pub angles: Vec<Option<AngleSeries>>,
    pub method_name: String,
    pub disclosure: Disclosure,
}

impl Job {
    /// The file's bytes, or why there are none.
    pub fn run(&self) -> Result<Vec<u8>, String> {
        match self {
            Job::Workbook(job) => {
                let refs: Vec<TrialRef<'_>> = job
                    .trials
                    .iter()
                    .map(|(trial, identity)| TrialRef {
                        trial,
                        patient_code: &job.patient_code,
                        identity,
                    })
                    .collect();
                let angles: Vec<Option<&AngleSeries>> =
                    job.angles.iter().map(Option::as_ref).collect();
                workbook::workbook(&refs, &angles, &job.method_name, job.disclosure)
                    .map_err(|e| e.to_string())
            }
            Job::Bundle(entries) => bundle::bundle(entries).map_err(|e| e.to_string()),
        }
    }
}
