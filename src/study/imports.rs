//! Files brought into the store: Recording CSVs (bare thesis files
//! included) and `.csv.gz` files as trials of the chosen patient, and a
//! collaborator's zip bundle with its trials under the patients it names.
//! Everything is validated in `jointlab_study::import` before a byte is
//! stored; a bad file is named with its line and nothing of it is kept.

use super::file_read::bytes_of;
use super::{epoch_ms, file_module, local_date, StudyState};
use crate::store::Store;
use jointlab_study::file_kind::{FileKind, HEAD_BYTES};
use jointlab_study::import::{self, ImportError, Imported};
use jointlab_study::Patient;
use leptos::prelude::*;

/// What `file` is, by its first bytes ([`FileKind::of`]).
async fn kind(file: &web_sys::File) -> FileKind {
    let head = match file.slice_with_f64_and_f64(0.0, HEAD_BYTES as f64) {
        Ok(slice) => bytes_of(&slice).await.unwrap_or_default(),
        Err(_) => Vec::new(),
    };
    FileKind::of(&head, &file.name())
}

impl StudyState {
    /// Imports files: each CSV (read in slices, since the tab may be
    /// recording) or `.csv.gz` as a trial of `patient_id`, each zip as a
    /// collaborator's bundle. The report names every file.
    pub fn import_files(&self, patient_id: Option<u32>, files: Vec<web_sys::File>) {
        let state = *self;
        leptos::task::spawn_local(async move {
            let Some(store) = state.store() else { return };
            let mut report = Vec::new();
            for file in files {
                let name = file.name();
                let imported = match (kind(&file).await, patient_id) {
                    (FileKind::Bundle, _) => {
                        report.push(state.import_bundle(&store, &file).await);
                        continue;
                    }
                    (_, None) => {
                        report.push(format!("Not imported: {name}: choose the patient it is a trial of first (a zip bundle names its own patients)"));
                        continue;
                    }
                    (FileKind::Gzip, Some(patient)) => {
                        async {
                            let gzip = read_whole(&file).await?;
                            file_module::import_gzip(&name, &gzip, patient, "Imported", epoch_ms())
                                .await
                        }
                        .await
                    }
                    (FileKind::Text, Some(patient)) => read_in_slices(&file, |fraction| {
                        state.import_progress.set(Some((name.clone(), fraction)));
                    })
                    .await
                    .and_then(|f| f.finish(patient, "Imported", epoch_ms())),
                };
                state.import_progress.set(None);
                match imported {
                    Ok(imported) => {
                        match store.import_trial(&imported.trial, &imported.chunks).await {
                            Ok(id) => {
                                report.push(format!(
                                    "{name}: imported as trial {id} ({} samples)",
                                    imported.trial.samples
                                ));
                                report.extend(imported.warnings);
                            }
                            Err(e) => report.push(format!("{name}: {e}")),
                        }
                    }
                    Err(e) => report.push(format!("Not imported: {e}")),
                }
            }
            state.message.set(Some(report.join("\n")));
            state.reload().await;
        });
    }

    /// A collaborator's bundle: every trial under the patient of its code
    /// (made, with only the code and where it came from, when this browser
    /// has none). One line of report.
    async fn import_bundle(&self, store: &Store, file: &web_sys::File) -> String {
        let name = file.name();
        let now = epoch_ms();
        let imported = async {
            let zip = read_whole(file).await?;
            file_module::import_bundle(&name, &zip, now).await
        };
        let trials = match imported.await {
            Ok(trials) => trials,
            Err(e) => return format!("Not imported: {e}"),
        };
        match self.store_bundle(store, &name, trials, now).await {
            Ok((trials, new_patients)) => format!(
                "{name}: {trials} trials imported{}",
                if new_patients.is_empty() {
                    String::new()
                } else {
                    format!(", new patients: {}", new_patients.join(", "))
                }
            ),
            Err(e) => format!("{name}: {e}"),
        }
    }

    async fn store_bundle(
        &self,
        store: &Store,
        name: &str,
        trials: Vec<Imported>,
        now: f64,
    ) -> Result<(usize, Vec<String>), String> {
        let mut patients = store.patients().await.map_err(|e| e.to_string())?;
        let study_id = self
            .studies
            .with_untracked(|s| s.first().and_then(|s| s.id));
        let mut new_patients = Vec::new();
        let count = trials.len();
        for mut imported in trials {
            let code = imported.patient_code.clone().unwrap_or_default();
            let existing = patients
                .iter()
                .find(|p| p.code.trim().eq_ignore_ascii_case(code.trim()))
                .and_then(|p| p.id);
            let patient_id = match existing {
                Some(id) => id,
                None => {
                    let patient = Patient {
                        study_id,
                        notes: format!("Arrived in {name} on {}.", local_date(now)),
                        created_epoch_ms: now,
                        ..Patient::with_code(&code)
                    };
                    let id = store
                        .save_patient(&patient)
                        .await
                        .map_err(|e| e.to_string())?;
                    patients.push(Patient {
                        id: Some(id),
                        ..patient
                    });
                    new_patients.push(code);
                    id
                }
            };
            imported.trial.patient_id = patient_id;
            store
                .import_trial(&imported.trial, &imported.chunks)
                .await
                .map_err(|e| e.to_string())?;
        }
        Ok((count, new_patients))
    }
}

/// The files chosen in a file input's `change` event, the input cleared
/// (so the same file can be chosen again).
pub fn take_files(event: &leptos::ev::Event) -> Vec<web_sys::File> {
    let input: web_sys::HtmlInputElement = event_target(event);
    let files = input
        .files()
        .map(|list| (0..list.length()).filter_map(|k| list.item(k)).collect())
        .unwrap_or_default();
    input.set_value("");
    files
}

/// A whole file (a zip or gzip is read at once), refused by its size
/// first when over the import cap.
async fn read_whole(file: &web_sys::File) -> Result<Vec<u8>, ImportError> {
    let name = file.name();
    import::FileImport::start(&name, file.size() as u64)?;
    bytes_of(file).await.ok_or_else(|| ImportError {
        file: name.clone(),
        line: None,
        message: "the file could not be read".into(),
    })
}

/// Bytes read from a file at a time.
const SLICE_BYTES: f64 = 4.0 * 1024.0 * 1024.0;

/// Reads `file` slice by slice into an import, telling `progress` the
/// fraction read after each slice.
async fn read_in_slices(
    file: &web_sys::File,
    mut progress: impl FnMut(f64),
) -> Result<import::FileImport, import::ImportError> {
    let name = file.name();
    let size = file.size();
    let mut import = import::FileImport::start(&name, size as u64)?;
    let unreadable = || import::ImportError {
        file: name.clone(),
        line: None,
        message: "the file could not be read".into(),
    };
    let mut at = 0.0;
    while at < size {
        let end = (at + SLICE_BYTES).min(size);
        let slice = file
            .slice_with_f64_and_f64(at, end)
            .map_err(|_| unreadable())?;
        let bytes = bytes_of(&slice).await.ok_or_else(unreadable)?;
        import.feed(&bytes)?;
        at = end;
        progress(at / size);
    }
    Ok(import)
}
