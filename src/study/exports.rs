//! The files a user takes away or brings in, built from the store by
//! `jointlab-study` and handed to [`download::save`](super::download::save).

use super::{download, file_module, iso_time, StudyState};
use crate::store::Store;
use jointlab_fusion::Method;
use jointlab_study::assemble::{self, Disclosure, Identity};
use jointlab_study::export::job::{Job, WorkbookJob};
use jointlab_study::export::{bundle, file_stem, processed, safe_name, summary, TrialRef};
use jointlab_study::{process, Patient, Trial};
use leptos::prelude::*;

/// What an export needs about a trial's patient.
fn identity(patient: &Patient, trial: &Trial) -> Identity {
    Identity {
        name: patient.name.clone().filter(|n| !n.trim().is_empty()),
        birth_date: patient.birth_date.clone().filter(|d| !d.is_empty()),
        started_at: Some(iso_time(trial.started_epoch_ms)),
    }
}

async fn recording_text(
    store: &Store,
    patient: &Patient,
    trial: &Trial,
    disclosure: Disclosure,
) -> Result<String, String> {
    let id = trial.id.ok_or("the trial has no id")?;
    let chunks = store.chunks(id).await.map_err(|e| e.to_string())?;
    let meta = assemble::metadata(trial, &patient.code, disclosure, &identity(patient, trial));
    assemble::recording_csv(&meta, trial, &chunks).map_err(|e| e.to_string())
}

/// The processed angles of the part of a trial that counts (best method),
/// or why there are none.
async fn angles(store: &Store, trial: &Trial) -> Result<jointlab_fusion::AngleSeries, String> {
    let id = trial.id.ok_or("the trial has no id")?;
    let chunks = store.chunks(id).await.map_err(|e| e.to_string())?;
    let recording = assemble::recording(trial, &chunks).map_err(|e| e.to_string())?;
    process::counted_angles(trial, &recording, Method::Best)
}

/// A patient's trials, with what their files need to say about each.
struct PatientTrials {
    store: Store,
    patient: Patient,
    trials: Vec<Trial>,
    identities: Vec<Identity>,
}

impl PatientTrials {
    async fn load(state: &StudyState, patient_id: u32) -> Result<PatientTrials, String> {
        let (store, patient) = state.context(patient_id)?;
        let trials = store
            .trials_of(patient_id)
            .await
            .map_err(|e| e.to_string())?;
        let identities = trials.iter().map(|t| identity(&patient, t)).collect();
        Ok(PatientTrials {
            store,
            patient,
            trials,
            identities,
        })
    }

    fn refs(&self) -> Vec<TrialRef<'_>> {
        self.trials
            .iter()
            .zip(&self.identities)
            .map(|(trial, identity)| TrialRef {
                trial,
                patient_code: &self.patient.code,
                identity,
            })
            .collect()
    }
}

impl StudyState {
    fn report(&self, result: Result<String, String>) {
        self.message.set(Some(match result {
            Ok(done) => done,
            Err(e) => format!("Export failed: {e}"),
        }));
    }

    fn context(&self, patient_id: u32) -> Result<(Store, Patient), String> {
        let store = self.store().ok_or("storage is not open")?;
        let patient = self
            .patient_untracked(patient_id)
            .ok_or("the patient is gone")?;
        Ok((store, patient))
    }

    /// The trial's Recording CSV (docs/formats.md), rows exactly as stored.
    pub fn export_recording(&self, trial: Trial, disclosure: Disclosure) {
        let state = *self;
        leptos::task::spawn_local(async move {
            let result = async {
                let (store, patient) = state.context(trial.patient_id)?;
                let text = recording_text(&store, &patient, &trial, disclosure).await?;
                let name = format!("{}.csv", file_stem(&patient.code, &trial));
                download::save(&name, "text/csv", text.as_bytes())?;
                Ok(format!("Saved {name}."))
            }
            .await;
            state.report(result);
        });
    }

    /// The trial's angles with units and convention.
    pub fn export_processed(&self, trial: Trial, disclosure: Disclosure) {
        let state = *self;
        leptos::task::spawn_local(async move {
            let result = async {
                let (store, patient) = state.context(trial.patient_id)?;
                let series = angles(&store, &trial).await?;
                let ident = identity(&patient, &trial);
                let t = TrialRef {
                    trial: &trial,
                    patient_code: &patient.code,
                    identity: &ident,
                };
                let text = processed::processed_csv(t, Method::Best, &series, disclosure);
                let name = format!("{}_angles.csv", file_stem(&patient.code, &trial));
                download::save(&name, "text/csv", text.as_bytes())?;
                Ok(format!("Saved {name}."))
            }
            .await;
            state.report(result);
        });
    }

    /// One row per trial of the patient.
    pub fn export_summary(&self, patient_id: u32, disclosure: Disclosure) {
        let state = *self;
        leptos::task::spawn_local(async move {
            let result = async {
                let p = PatientTrials::load(&state, patient_id).await?;
                let text = summary::summary_csv(&p.refs(), disclosure);
                let name = format!("{}_summary.csv", safe_name(&p.patient.code));
                download::save(&name, "text/csv", text.as_bytes())?;
                Ok(format!("Saved {name}."))
            }
            .await;
            state.report(result);
        });
    }

    /// The workbook: a summary sheet and each trial's angles.
    pub fn export_workbook(&self, patient_id: u32, disclosure: Disclosure) {
        let state = *self;
        leptos::task::spawn_local(async move {
            let result = async {
                let p = PatientTrials::load(&state, patient_id).await?;
                let mut series = Vec::new();
                for t in &p.trials {
                    series.push(angles(&p.store, t).await.ok());
                }
                let job = Job::Workbook(WorkbookJob {
                    patient_code: p.patient.code.clone(),
                    trials: p.trials.iter().cloned().zip(p.identities).collect(),
                    angles: series,
                    method_name: Method::Best.name().into(),
                    disclosure,
                });
                let bytes = file_module::export(&job).await?;
                let name = format!("{}.xlsx", safe_name(&p.patient.code));
                download::save(
                    &name,
                    "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet",
                    &bytes,
                )?;
                Ok(format!("Saved {name}."))
            }
            .await;
            state.report(result);
        });
    }

    /// A zip of every trial of the patient: raw, processed, summary.
    pub fn export_bundle(&self, patient_id: u32, disclosure: Disclosure) {
        let state = *self;
        leptos::task::spawn_local(async move {
            let result = async {
                let p = PatientTrials::load(&state, patient_id).await?;
                let mut entries = Vec::new();
                for t in p.refs() {
                    let stem = file_stem(&p.patient.code, t.trial);
                    let raw = recording_text(&p.store, &p.patient, t.trial, disclosure).await?;
                    entries.push(bundle::Entry {
                        path: format!("recordings/{stem}.csv"),
                        text: raw,
                    });
                    if let Ok(series) = angles(&p.store, t.trial).await {
                        let text = processed::processed_csv(t, Method::Best, &series, disclosure);
                        entries.push(bundle::Entry {
                            path: format!("processed/{stem}_angles.csv"),
                            text,
                        });
                    }
                }
                entries.push(bundle::Entry {
                    path: "summary.csv".into(),
                    text: summary::summary_csv(&p.refs(), disclosure),
                });
                let bytes = file_module::export(&Job::Bundle(entries)).await?;
                let name = format!("{}_trials.zip", safe_name(&p.patient.code));
                download::save(&name, "application/zip", &bytes)?;
                Ok(format!("Saved {name} ({} trials).", p.trials.len()))
            }
            .await;
            state.report(result);
        });
    }
}
