//! The store read whole for a backup, and a restore's writes, each record
//! in one transaction (a trial with all its chunks, or nothing).

use super::operations::{being_recorded, chunks_of, Result, Store};
use super::schema::{CALIBRATIONS, CHUNKS, PATIENTS, STUDIES, TRIALS, UNITS};
use indexed_db_futures::prelude::*;
use indexed_db_futures::transaction::TransactionMode;
use jointlab_study::backup::{Contents, Write};
use jointlab_study::{Chunk, Trial, TrialStatus};

impl Store {
    /// Every record but the chunks (a restore's plan needs no samples).
    pub async fn records(&self) -> Result<Contents> {
        Ok(Contents {
            studies: self.studies().await?,
            patients: self.patients().await?,
            trials: self.all_trials().await?,
            calibrations: self.calibrations().await?,
            units: self.units().await?,
            ..Contents::default()
        })
    }

    /// Stores one write of a restore. A trial's `chunks` replace any under
    /// its key; a trial being recorded is never replaced.
    pub async fn restore(&self, write: &Write, chunks: &[Chunk]) -> Result<()> {
        match write {
            Write::Study(s) => self.replace(STUDIES, s).await,
            Write::Patient(p) => self.replace(PATIENTS, p).await,
            Write::Calibration(c) => self.replace(CALIBRATIONS, c).await,
            Write::Unit(u) => self.replace(UNITS, u).await,
            Write::Trial { trial, .. } => self.restore_trial(trial, chunks).await,
            Write::Setting(_) => Ok(()), // this device's settings: not in the database
        }
    }

    async fn restore_trial(&self, trial: &Trial, chunks: &[Chunk]) -> Result<()> {
        let Some(id) = trial.id else {
            return Ok(());
        };
        let tx = self
            .db()
            .transaction([TRIALS, CHUNKS])
            .with_mode(TransactionMode::Readwrite)
            .build()?;
        let trials = tx.object_store(TRIALS)?;
        let stored: Option<Trial> = trials.get(id).serde()?.await?;
        if stored.is_some_and(|t| t.status == TrialStatus::Recording) {
            return Err(being_recorded(id, "nothing was restored over it"));
        }
        let chunk_store = tx.object_store(CHUNKS)?;
        chunk_store
            .delete::<[u32; 2], _>(chunks_of(id))
            .primitive()?
            .await?;
        trials.put(trial).serde()?.await?;
        for c in chunks {
            let mut c = c.clone();
            c.trial_id = id;
            chunk_store.put(&c).serde()?;
        }
        tx.commit().await?;
        Ok(())
    }
}
