//! The operations the app needs, each one transaction: a chunk and its
//! trial's counts are written together, an import stores a whole trial or
//! nothing, a delete takes the trial's chunks with it.

use super::schema::{
    self, CALIBRATIONS, CHUNKS, PATIENTS, STUDIES, TRIALS, TRIALS_BY_PATIENT, UNITS,
};
use indexed_db_futures::database::Database;
use indexed_db_futures::prelude::*;
use indexed_db_futures::transaction::TransactionMode;
use indexed_db_futures::KeyRange;
use jointlab_protocol::SensorId;
use jointlab_study::{CalibrationRecord, Chunk, Patient, Study, Trial, TrialStatus, UnitRecord};
use std::fmt;

/// A storage failure: what kind, and in words (the browser's own message included).
#[derive(Clone, Debug, PartialEq)]
pub enum StoreError {
    /// The browser refused a write for lack of space (`QuotaExceededError`).
    Quota(String),
    /// A trial being recorded was not deleted or changed; `kept` says
    /// what was spared ("nothing was deleted").
    BeingRecorded { trial_id: u32, kept: &'static str },
    /// A record the model's rules refuse, or one that is gone.
    Refused(String),
    /// Anything else the browser reported.
    Browser(String),
}

impl fmt::Display for StoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StoreError::Quota(m) | StoreError::Refused(m) | StoreError::Browser(m) => {
                f.write_str(m)
            }
            StoreError::BeingRecorded { trial_id, kept } => write!(
                f,
                "trial {trial_id} is being recorded: stop the recording first ({kept})"
            ),
        }
    }
}

impl StoreError {
    /// Whether the browser refused the write for lack of space.
    pub fn is_quota(&self) -> bool {
        matches!(self, StoreError::Quota(_))
    }
}

impl From<indexed_db_futures::error::Error> for StoreError {
    fn from(e: indexed_db_futures::error::Error) -> Self {
        use indexed_db_futures::error::{DomException, Error};
        let message = format!("storage: {e}");
        match &e {
            Error::DomException(DomException::Other(d)) if d.name() == "QuotaExceededError" => {
                StoreError::Quota(message)
            }
            _ => StoreError::Browser(message),
        }
    }
}

impl From<indexed_db_futures::error::OpenDbError> for StoreError {
    fn from(e: indexed_db_futures::error::OpenDbError) -> Self {
        StoreError::Browser(format!("opening the database: {e}"))
    }
}

pub(super) type Result<T> = std::result::Result<T, StoreError>;

/// The refusal to delete or change a trial that is being recorded;
/// `kept` says what was spared ("nothing was deleted").
pub(super) fn being_recorded(trial_id: u32, kept: &'static str) -> StoreError {
    StoreError::BeingRecorded { trial_id, kept }
}

/// An open database.
#[derive(Clone, Debug)]
pub struct Store {
    db: Database,
}

/// The key range of one trial's chunks (`[trial_id, seq]` keys).
pub(super) fn chunks_of(trial_id: u32) -> KeyRange<[u32; 2]> {
    KeyRange::Bound([trial_id, 0], false, [trial_id, u32::MAX], false)
}

impl Store {
    /// Opens the app's database at the newest schema, migrating older ones.
    pub async fn open() -> Result<Store> {
        Self::open_at(schema::DB_NAME, schema::SCHEMA_VERSION).await
    }

    /// Opens `name` at `version` (tests open older versions to check migrations).
    pub async fn open_at(name: &str, version: u32) -> Result<Store> {
        let db = Database::open(name)
            .with_version(version)
            .with_on_upgrade_needed(move |event, db| {
                let old = event.old_version() as u32;
                let new = event.new_version().map_or(version, |v| v as u32);
                schema::upgrade(&db, old, new)
            })
            .await?;
        let store = Store { db };
        if version >= 2 {
            store.migrate_records_to_2().await?;
        }
        Ok(store)
    }

    /// Deletes a database outright (tests).
    pub async fn delete_database(name: &str) -> Result<()> {
        Database::delete_by_name(name)?.await?;
        Ok(())
    }

    pub(super) fn db(&self) -> &Database {
        &self.db
    }

    /// Closes the connection (so another version can open).
    pub fn close(self) {
        self.db.close();
    }

    /// Schema 2 brought studies: there is always one, and every patient belongs to one.
    async fn migrate_records_to_2(&self) -> Result<()> {
        let tx = self
            .db
            .transaction([STUDIES, PATIENTS])
            .with_mode(TransactionMode::Readwrite)
            .build()?;
        let studies = tx.object_store(STUDIES)?;
        let existing: Vec<Study> = studies
            .get_all()
            .serde()?
            .await?
            .collect::<std::result::Result<_, _>>()?;
        let default_id = match existing.first().and_then(|s| s.id) {
            Some(id) => id,
            None => {
                studies
                    .add(Study::default_study())
                    .with_key_type::<u32>()
                    .serde()?
                    .await?
            }
        };
        let patients = tx.object_store(PATIENTS)?;
        let all: Vec<Patient> = patients
            .get_all()
            .serde()?
            .await?
            .collect::<std::result::Result<_, _>>()?;
        for mut p in all.into_iter().filter(|p| p.study_id.is_none()) {
            p.study_id = Some(default_id);
            patients.put(p).serde()?.await?;
        }
        tx.commit().await?;
        Ok(())
    }

    pub async fn studies(&self) -> Result<Vec<Study>> {
        self.all(STUDIES).await
    }

    /// Saves a study (validated first); returns its id.
    pub async fn save_study(&self, study: &Study) -> Result<u32> {
        study.validate().map_err(StoreError::Refused)?;
        self.put_record(STUDIES, study, study.id).await
    }

    pub async fn patients(&self) -> Result<Vec<Patient>> {
        self.all(PATIENTS).await
    }

    /// Saves a patient after checking it against the others; returns its id.
    pub async fn save_patient(&self, patient: &Patient) -> Result<u32> {
        let others = self.patients().await?;
        patient
            .validate(&others)
            .map_err(|e| StoreError::Refused(e.to_string()))?;
        self.put_record(PATIENTS, patient, patient.id).await
    }

    /// Adds (no id yet) or replaces a record; returns its key.
    async fn put_record<T: serde::Serialize>(
        &self,
        store_name: &str,
        value: &T,
        id: Option<u32>,
    ) -> Result<u32> {
        let tx = self
            .db
            .transaction(store_name)
            .with_mode(TransactionMode::Readwrite)
            .build()?;
        let store = tx.object_store(store_name)?;
        let key = match id {
            Some(id) => {
                store.put(value).serde()?.await?;
                id
            }
            None => store.add(value).with_key_type::<u32>().serde()?.await?,
        };
        tx.commit().await?;
        Ok(key)
    }

    /// Deletes a patient with all their trials and chunks; refused while
    /// one of their trials is being recorded.
    pub async fn delete_patient(&self, patient_id: u32) -> Result<()> {
        let trials = self.trials_of(patient_id).await?;
        if let Some(t) = trials.iter().find(|t| t.status == TrialStatus::Recording) {
            return Err(being_recorded(t.id.unwrap_or(0), "nothing was deleted"));
        }
        let tx = self
            .db
            .transaction([PATIENTS, TRIALS, CHUNKS])
            .with_mode(TransactionMode::Readwrite)
            .build()?;
        let chunks = tx.object_store(CHUNKS)?;
        let trial_store = tx.object_store(TRIALS)?;
        for t in trials.iter().filter_map(|t| t.id) {
            chunks
                .delete::<[u32; 2], _>(chunks_of(t))
                .primitive()?
                .await?;
            trial_store.delete(t).primitive()?.await?;
        }
        tx.object_store(PATIENTS)?
            .delete(patient_id)
            .primitive()?
            .await?;
        tx.commit().await?;
        Ok(())
    }

    /// A patient's trials, oldest first.
    pub async fn trials_of(&self, patient_id: u32) -> Result<Vec<Trial>> {
        let tx = self.db.transaction(TRIALS).build()?;
        let store = tx.object_store(TRIALS)?;
        let index = store.index(TRIALS_BY_PATIENT)?;
        Ok(index
            .get_all()
            .with_query(patient_id)
            .serde()?
            .await?
            .collect::<std::result::Result<_, _>>()?)
    }

    /// Every trial, oldest first.
    pub async fn all_trials(&self) -> Result<Vec<Trial>> {
        let tx = self.db.transaction(TRIALS).build()?;
        let store = tx.object_store(TRIALS)?;
        Ok(store
            .get_all()
            .serde()?
            .await?
            .collect::<std::result::Result<_, _>>()?)
    }

    pub async fn trial(&self, trial_id: u32) -> Result<Option<Trial>> {
        let tx = self.db.transaction(TRIALS).build()?;
        let store = tx.object_store(TRIALS)?;
        Ok(store.get(trial_id).serde()?.await?)
    }

    /// Adds a new trial (no chunks yet); returns its id.
    pub async fn add_trial(&self, trial: &Trial) -> Result<u32> {
        self.put_record(TRIALS, trial, None).await
    }

    /// Replaces a trial's record (its chunks are untouched).
    pub async fn save_trial(&self, trial: &Trial) -> Result<()> {
        let id = trial
            .id
            .ok_or_else(|| StoreError::Refused("a trial without an id cannot be updated".into()))?;
        self.put_record(TRIALS, trial, Some(id)).await.map(|_| ())
    }

    /// Changes a stored trial's record with `edit` and returns it as
    /// saved; refused while it is being recorded (the status is read in
    /// the same transaction, so another tab's recording counts too), and
    /// nothing is written when `edit` refuses, with its reason.
    pub async fn edit_trial(
        &self,
        trial_id: u32,
        edit: impl FnOnce(&mut Trial) -> std::result::Result<(), String>,
    ) -> Result<Trial> {
        let tx = self
            .db
            .transaction(TRIALS)
            .with_mode(TransactionMode::Readwrite)
            .build()?;
        let trials = tx.object_store(TRIALS)?;
        let Some(mut trial): Option<Trial> = trials.get(trial_id).serde()?.await? else {
            return Err(StoreError::Refused(format!(
                "trial {trial_id} is no longer stored"
            )));
        };
        if trial.status == TrialStatus::Recording {
            return Err(being_recorded(trial_id, "nothing was changed"));
        }
        edit(&mut trial).map_err(StoreError::Refused)?;
        trial.id = Some(trial_id);
        trials.put(&trial).serde()?.await?;
        tx.commit().await?;
        Ok(trial)
    }

    /// Appends a chunk and saves its trial's new counts, together.
    pub async fn append_chunk(&self, trial: &Trial, chunk: &Chunk) -> Result<()> {
        if trial.id != Some(chunk.trial_id) {
            return Err(StoreError::Refused(format!(
                "chunk {} belongs to trial {}, not to {:?}",
                chunk.seq, chunk.trial_id, trial.id
            )));
        }
        let tx = self
            .db
            .transaction([TRIALS, CHUNKS])
            .with_mode(TransactionMode::Readwrite)
            .build()?;
        tx.object_store(CHUNKS)?.add(chunk).serde()?.await?;
        tx.object_store(TRIALS)?.put(trial).serde()?.await?;
        tx.commit().await?;
        Ok(())
    }

    /// A trial's chunks, in `seq` order.
    pub async fn chunks(&self, trial_id: u32) -> Result<Vec<Chunk>> {
        let tx = self.db.transaction(CHUNKS).build()?;
        let store = tx.object_store(CHUNKS)?;
        Ok(store
            .get_all()
            .with_query::<[u32; 2], _>(chunks_of(trial_id))
            .serde()?
            .await?
            .collect::<std::result::Result<_, _>>()?)
    }

    /// Deletes a trial and its chunks; refused while it is being recorded
    /// (here or in another tab: the status is read in the same transaction).
    pub async fn delete_trial(&self, trial_id: u32) -> Result<()> {
        let tx = self
            .db
            .transaction([TRIALS, CHUNKS])
            .with_mode(TransactionMode::Readwrite)
            .build()?;
        let trial: Option<Trial> = tx.object_store(TRIALS)?.get(trial_id).serde()?.await?;
        if trial.is_some_and(|t| t.status == TrialStatus::Recording) {
            return Err(being_recorded(trial_id, "nothing was deleted"));
        }
        tx.object_store(CHUNKS)?
            .delete::<[u32; 2], _>(chunks_of(trial_id))
            .primitive()?
            .await?;
        tx.object_store(TRIALS)?
            .delete(trial_id)
            .primitive()?
            .await?;
        tx.commit().await?;
        Ok(())
    }

    /// Stores an imported trial and all its chunks, or nothing; returns its id.
    pub async fn import_trial(&self, trial: &Trial, chunks: &[Chunk]) -> Result<u32> {
        let tx = self
            .db
            .transaction([TRIALS, CHUNKS])
            .with_mode(TransactionMode::Readwrite)
            .build()?;
        let id = tx
            .object_store(TRIALS)?
            .add(trial)
            .with_key_type::<u32>()
            .serde()?
            .await?;
        let mut stored = trial.clone();
        stored.id = Some(id);
        tx.object_store(TRIALS)?.put(&stored).serde()?.await?;
        let store = tx.object_store(CHUNKS)?;
        for c in chunks {
            let mut c = c.clone();
            c.trial_id = id;
            store.add(&c).serde()?;
        }
        tx.commit().await?;
        Ok(id)
    }

    /// Every stored calibration.
    pub async fn calibrations(&self) -> Result<Vec<CalibrationRecord>> {
        self.all(CALIBRATIONS).await
    }

    /// Stores a calibration, replacing the one with the same key.
    pub async fn save_calibration(&self, record: &CalibrationRecord) -> Result<()> {
        self.replace(CALIBRATIONS, record).await
    }

    /// What every sensor's trials have shown of its unit.
    pub async fn units(&self) -> Result<Vec<UnitRecord>> {
        self.all(UNITS).await
    }

    /// Stores a sensor's record, replacing the one before.
    pub async fn save_unit(&self, record: &UnitRecord) -> Result<()> {
        self.replace(UNITS, record).await
    }

    /// Forgets a sensor's history (a unit replaced under the same id).
    pub async fn delete_unit(&self, sensor: SensorId) -> Result<()> {
        let tx = self
            .db
            .transaction(UNITS)
            .with_mode(TransactionMode::Readwrite)
            .build()?;
        tx.object_store(UNITS)?
            .delete(sensor.to_string())
            .primitive()?
            .await?;
        tx.commit().await?;
        Ok(())
    }

    /// Every record of the store `name`.
    async fn all<T: serde::de::DeserializeOwned>(&self, name: &str) -> Result<Vec<T>> {
        let tx = self.db.transaction(name).build()?;
        let store = tx.object_store(name)?;
        Ok(store
            .get_all()
            .serde()?
            .await?
            .collect::<std::result::Result<_, _>>()?)
    }

    /// Stores a record of the store `name` under its own key (the store's
    /// key path), replacing the one with the same key.
    pub(super) async fn replace<T: serde::Serialize>(&self, name: &str, record: &T) -> Result<()> {
        let tx = self
            .db
            .transaction(name)
            .with_mode(TransactionMode::Readwrite)
            .build()?;
        tx.object_store(name)?.put(record).serde()?.await?;
        tx.commit().await?;
        Ok(())
    }
}
