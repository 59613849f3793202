//! Restoring a backup's [`Contents`] into a store's: what is new is
//! written, what is already there unchanged is left, and what differs is a
//! [`Conflict`] the user decides. Nothing here is written silently over.
//!
//! Store keys are the browser's own counters, so a backup's patient 3 may
//! be another browser's patient 3 and a different person. Records are
//! matched by identity instead (see [`super`]); a new record keeps its
//! backup key when that key is free here (so a restore into an empty store
//! is the store backed up, key for key) and otherwise takes the next free one.

use super::file::{Contents, Setting};
use crate::{CalibrationRecord, Patient, Study, Trial, UnitRecord};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// One record to store, its keys (and those it refers to) already this store's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Write {
    Study(Study),
    Patient(Patient),
    /// A trial with the backup's chunks of `backup_id` (their `trial_id`
    /// to be set to the trial's key); any chunks stored under the key are replaced.
    Trial {
        trial: Box<Trial>,
        backup_id: u32,
    },
    Calibration(CalibrationRecord),
    Unit(Box<UnitRecord>),
    Setting(Setting),
}

/// A record the store and the backup both hold, differently.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Conflict {
    /// The record, in words: `patient P-07`, `trial "Flexion" of P-07 started at 1712345678901`.
    pub what: String,
    /// The fields that differ (the stored names, e.g. `notes`, `side`).
    pub fields: Vec<String>,
    /// What is written when the user takes the backup's version.
    pub take_backup: Write,
}

/// What a restore writes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// New records, in an order that stores what a record refers to first.
    pub writes: Vec<Write>,
    /// Records the store already holds exactly as the backup does.
    pub identical: usize,
    pub conflicts: Vec<Conflict>,
}

impl Plan {
    /// A backup record whose counterpart here differs in `fields` (its
    /// keys left out): identical when none do, else a conflict named
    /// `what` whose backup version writes `take_backup`.
    fn settle(
        &mut self,
        fields: Vec<String>,
        what: impl FnOnce() -> String,
        take_backup: impl FnOnce() -> Write,
    ) {
        if fields.is_empty() {
            self.identical += 1;
        } else {
            self.conflicts.push(Conflict {
                what: what(),
                fields,
                take_backup: take_backup(),
            });
        }
    }
}

/// Keys handed out: a backup's key when free, else one past the highest.
struct Keys {
    taken: BTreeSet<u32>,
}

impl Keys {
    fn new(existing: impl IntoIterator<Item = Option<u32>>) -> Self {
        Keys {
            taken: existing.into_iter().flatten().collect(),
        }
    }

    fn take(&mut self, wanted: Option<u32>) -> u32 {
        let key = match wanted {
            Some(k) if k > 0 && !self.taken.contains(&k) => k,
            _ => self.taken.last().map_or(1, |k| k + 1),
        };
        self.taken.insert(key);
        key
    }
}

/// The top-level fields of two records that differ, `ignored` left out.
fn differing<T: serde::Serialize>(a: &T, b: &T, ignored: &[&str]) -> Vec<String> {
    let (Ok(serde_json::Value::Object(a)), Ok(serde_json::Value::Object(b))) =
        (serde_json::to_value(a), serde_json::to_value(b))
    else {
        return vec!["the record".into()];
    };
    let names: BTreeSet<&String> = a.keys().chain(b.keys()).collect();
    names
        .into_iter()
        .filter(|k| !ignored.contains(&k.as_str()) && a.get(*k) != b.get(*k))
        .cloned()
        .collect()
}

/// What restoring `backup` into a store holding `here` writes.
pub fn plan(here: &Contents, backup: &Contents) -> Plan {
    let mut out = Plan::default();

    // Studies, by name.
    let mut study_keys = Keys::new(here.studies.iter().map(|s| s.id));
    let mut study_map: HashMap<u32, u32> = HashMap::new();
    for s in &backup.studies {
        let key = match here.studies.iter().find(|h| h.name == s.name) {
            Some(h) => {
                let key = h.id.unwrap_or_default();
                let fields = differing(h, s, &["id"]);
                // A new browser's default study, untouched and unused, is
                // not the user's: the backup's version of it is restored.
                let pristine = differing(h, &Study::default_study(), &["id"]).is_empty()
                    && !here.patients.iter().any(|p| p.study_id == h.id);
                let theirs = || {
                    Write::Study(Study {
                        id: Some(key),
                        ..s.clone()
                    })
                };
                if !fields.is_empty() && pristine {
                    out.writes.push(theirs());
                } else {
                    out.settle(fields, || format!("study {:?}", s.name), theirs);
                }
                key
            }
            None => {
                let key = study_keys.take(s.id);
                out.writes.push(Write::Study(Study {
                    id: Some(key),
                    ..s.clone()
                }));
                key
            }
        };
        if let Some(id) = s.id {
            study_map.insert(id, key);
        }
    }

    // Patients, by code (codes are unique, case-insensitive).
    let same_code = |a: &str, b: &str| a.trim().eq_ignore_ascii_case(b.trim());
    let mut patient_keys = Keys::new(here.patients.iter().map(|p| p.id));
    let mut patient_map: HashMap<u32, (u32, String)> = HashMap::new();
    for p in &backup.patients {
        let study_id = p.study_id.and_then(|s| study_map.get(&s).copied());
        let key = match here.patients.iter().find(|h| same_code(&h.code, &p.code)) {
            Some(h) => {
                let key = h.id.unwrap_or_default();
                let fields = differing(h, p, &["id", "study_id"]);
                out.settle(
                    fields,
                    || format!("patient {}", p.code),
                    || {
                        Write::Patient(Patient {
                            id: Some(key),
                            study_id: study_id.or(h.study_id),
                            ..p.clone()
                        })
                    },
                );
                key
            }
            None => {
                let key = patient_keys.take(p.id);
                out.writes.push(Write::Patient(Patient {
                    id: Some(key),
                    study_id,
                    ..p.clone()
                }));
                key
            }
        };
        if let Some(id) = p.id {
            patient_map.insert(id, (key, p.code.clone()));
        }
    }

    // Trials, by their patient's code and the instant they started.
    let here_codes: HashMap<u32, &str> = here
        .patients
        .iter()
        .filter_map(|p| Some((p.id?, p.code.as_str())))
        .collect();
    let mut trial_keys = Keys::new(here.trials.iter().map(|t| t.id));
    for t in &backup.trials {
        let (Some(backup_id), Some((patient_id, code))) = (t.id, patient_map.get(&t.patient_id))
        else {
            continue; // a trial of no patient in the backup: nothing to attach it to
        };
        let existing = here.trials.iter().find(|h| {
            h.started_epoch_ms == t.started_epoch_ms
                && here_codes
                    .get(&h.patient_id)
                    .is_some_and(|c| same_code(c, code))
        });
        match existing {
            Some(h) => {
                let key = h.id.unwrap_or_default();
                let fields = differing(h, t, &["id", "patient_id"]);
                out.settle(
                    fields,
                    || {
                        format!(
                            "trial {:?} of {code} started at {}",
                            t.trial_type, t.started_epoch_ms
                        )
                    },
                    || Write::Trial {
                        trial: Box::new(Trial {
                            id: Some(key),
                            patient_id: *patient_id,
                            ..t.clone()
                        }),
                        backup_id,
                    },
                );
            }
            None => {
                let key = trial_keys.take(Some(backup_id));
                out.writes.push(Write::Trial {
                    trial: Box::new(Trial {
                        id: Some(key),
                        patient_id: *patient_id,
                        ..t.clone()
                    }),
                    backup_id,
                });
            }
        }
    }

    by_key(
        &mut out,
        &here.calibrations,
        &backup.calibrations,
        |c| c.key.clone(),
        |c| format!("calibration {}", c.key),
        Write::Calibration,
    );
    by_key(
        &mut out,
        &here.units,
        &backup.units,
        |u| u.sensor.to_string(),
        |u| format!("unit history of sensor {}", u.sensor),
        |u| Write::Unit(Box::new(u)),
    );
    by_key(
        &mut out,
        &here.settings,
        &backup.settings,
        |s| s.key.clone(),
        |s| format!("setting {}", s.key),
        Write::Setting,
    );
    out
}

/// Records whose key is their identity: new, identical or a conflict.
fn by_key<T: Clone + PartialEq + serde::Serialize>(
    out: &mut Plan,
    here: &[T],
    backup: &[T],
    key: impl Fn(&T) -> String,
    what: impl Fn(&T) -> String,
    write: impl Fn(T) -> Write,
) {
    let here: BTreeMap<String, &T> = here.iter().map(|r| (key(r), r)).collect();
    for b in backup {
        match here.get(&key(b)) {
            Some(h) if *h == b => out.identical += 1,
            Some(h) => {
                let fields = differing(*h, b, &[]);
                out.settle(fields, || what(b), || write(b.clone()))
            }
            None => out.writes.push(write(b.clone())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Chunk, TrialStatus};

    fn store(patient_key: u32, trial_key: u32, code: &str) -> Contents {
        let study = Study {
            id: Some(1),
            ..Study::default_study()
        };
        let patient = Patient {
            id: Some(patient_key),
            study_id: Some(1),
            ..Patient::with_code(code)
        };
        let trial = Trial {
            id: Some(trial_key),
            ..Trial::new(
                patient_key,
                "Flexion",
                TrialStatus::Complete,
                1.7e12,
                "serial",
            )
        };
        let mut chunks = BTreeMap::new();
        chunks.insert(
            trial_key,
            vec![Chunk {
                trial_id: trial_key,
                seq: 0,
                rows: 0,
                text: String::new(),
            }],
        );
        Contents {
            studies: vec![study],
            patients: vec![patient],
            trials: vec![trial],
            chunks,
            ..Contents::default()
        }
    }

    #[test]
    fn into_an_empty_store_everything_is_written_under_its_own_key() {
        let backup = store(4, 12, "P-07");
        let plan = plan(&Contents::default(), &backup);
        assert_eq!(plan.identical, 0);
        assert!(plan.conflicts.is_empty());
        assert_eq!(
            plan.writes,
            vec![
                Write::Study(backup.studies[0].clone()),
                Write::Patient(backup.patients[0].clone()),
                Write::Trial {
                    trial: Box::new(backup.trials[0].clone()),
                    backup_id: 12
                },
            ]
        );
    }

    #[test]
    fn the_same_backup_twice_writes_nothing() {
        let backup = store(4, 12, "P-07");
        let plan = plan(&backup, &backup);
        assert_eq!((plan.writes.len(), plan.identical), (0, 3));
        assert!(plan.conflicts.is_empty());
    }

    #[test]
    fn another_browsers_records_under_the_same_keys_are_added_under_new_ones() {
        let here = store(4, 12, "P-01");
        let backup = store(4, 12, "P-07");
        let plan = plan(&here, &backup);
        // The study is the same (the default); the patient and trial are new.
        assert_eq!(plan.identical, 1);
        let Write::Patient(p) = &plan.writes[0] else {
            panic!("{:?}", plan.writes)
        };
        assert_eq!(
            (p.id, p.code.as_str(), p.study_id),
            (Some(5), "P-07", Some(1))
        );
        let Write::Trial { trial, backup_id } = &plan.writes[1] else {
            panic!("{:?}", plan.writes)
        };
        assert_eq!((trial.id, trial.patient_id, *backup_id), (Some(13), 5, 12));
    }

    #[test]
    fn a_record_changed_on_one_side_is_a_conflict_naming_its_fields() {
        let here = store(4, 12, "P-07");
        let mut backup = store(2, 3, "p-07");
        backup.patients[0].code = "P-07".into();
        backup.patients[0].notes = "left hand splint".into();
        backup.trials[0].notes = "tired".into();
        backup.trials[0].patient_id = 2;
        let plan = plan(&here, &backup);
        assert!(plan.writes.is_empty(), "{:?}", plan.writes);
        assert_eq!(plan.identical, 1);
        let fields: Vec<&[String]> = plan.conflicts.iter().map(|c| &c.fields[..]).collect();
        assert_eq!(
            fields,
            [&["notes".to_string()][..], &["notes".to_string()][..]]
        );
        // Taking the backup's keeps this store's keys.
        let Write::Trial { trial, backup_id } = &plan.conflicts[1].take_backup else {
            panic!()
        };
        assert_eq!((trial.id, trial.patient_id, *backup_id), (Some(12), 4, 3));
        assert_eq!(trial.notes, "tired");
    }

    #[test]
    fn an_untouched_default_study_takes_the_backups_trial_types_and_a_used_one_asks() {
        let mut backup = store(4, 12, "P-07");
        backup.studies[0].trial_types.truncate(2);
        let fresh = Contents {
            studies: vec![Study {
                id: Some(1),
                ..Study::default_study()
            }],
            ..Contents::default()
        };
        let restored = plan(&fresh, &backup);
        assert!(restored.conflicts.is_empty());
        assert_eq!(restored.writes[0], Write::Study(backup.studies[0].clone()));
        // With a patient of its own, the study is the user's: a conflict.
        let used = Contents {
            patients: vec![Patient {
                id: Some(1),
                study_id: Some(1),
                ..Patient::with_code("P-01")
            }],
            ..fresh
        };
        assert_eq!(plan(&used, &backup).conflicts[0].fields, ["trial_types"]);
    }

    #[test]
    fn keyed_records_and_settings_are_new_identical_or_in_conflict() {
        let setting = |k: &str, v: &str| Setting {
            key: k.into(),
            value: v.into(),
        };
        let here = Contents {
            settings: vec![setting("a", "1"), setting("b", "2")],
            ..Contents::default()
        };
        let backup = Contents {
            settings: vec![setting("a", "1"), setting("b", "3"), setting("c", "4")],
            ..Contents::default()
        };
        let plan = plan(&here, &backup);
        assert_eq!(plan.identical, 1);
        assert_eq!(plan.writes, vec![Write::Setting(setting("c", "4"))]);
        assert_eq!(plan.conflicts[0].what, "setting b");
        assert_eq!(plan.conflicts[0].fields, ["value"]);
    }
}
