//! The database's shape, version by version. A schema change is a new
//! step here, never an edit of an old one: a browser that has version 1
//! runs step 2 on its next visit and keeps every record.
//!
//! Object stores change in `upgradeneeded` (the only place they can);
//! record rewrites run right after the open, in an ordinary transaction,
//! and are idempotent, so one interrupted half-way simply runs again.

use indexed_db_futures::database::Database;
use indexed_db_futures::prelude::*;
use indexed_db_futures::KeyPath;

/// The database every tab of the app opens.
pub const DB_NAME: &str = "jointlab";
/// The newest schema.
pub const SCHEMA_VERSION: u32 = 4;

pub const PATIENTS: &str = "patients";
pub const TRIALS: &str = "trials";
pub const CHUNKS: &str = "chunks";
/// Added in version 2.
pub const STUDIES: &str = "studies";
/// Added in version 3: guided calibrations by key (`six-face:11`, `table:11-12`).
pub const CALIBRATIONS: &str = "calibrations";
/// Added in version 4: what each sensor's trials showed of its unit's
/// errors, by sensor id (`11`).
pub const UNITS: &str = "units";
/// Trials by patient.
pub const TRIALS_BY_PATIENT: &str = "by_patient";

/// Creates the object stores of every version after `old_version`, up to `new_version`.
pub fn upgrade(
    db: &Database,
    old_version: u32,
    new_version: u32,
) -> indexed_db_futures::Result<()> {
    if old_version < 1 && new_version >= 1 {
        db.create_object_store(PATIENTS)
            .with_key_path(KeyPath::One("id"))
            .with_auto_increment(true)
            .build()?;
        let trials = db
            .create_object_store(TRIALS)
            .with_key_path(KeyPath::One("id"))
            .with_auto_increment(true)
            .build()?;
        trials
            .create_index(TRIALS_BY_PATIENT, KeyPath::One("patient_id"))
            .build()?;
        db.create_object_store(CHUNKS)
            .with_key_path(KeyPath::Sequence(["trial_id", "seq"].into_iter().collect()))
            .build()?;
    }
    if old_version < 2 && new_version >= 2 {
        db.create_object_store(STUDIES)
            .with_key_path(KeyPath::One("id"))
            .with_auto_increment(true)
            .build()?;
    }
    if old_version < 3 && new_version >= 3 {
        db.create_object_store(CALIBRATIONS)
            .with_key_path(KeyPath::One("key"))
            .build()?;
    }
    if old_version < 4 && new_version >= 4 {
        db.create_object_store(UNITS)
            .with_key_path(KeyPath::One("sensor"))
            .build()?;
    }
    Ok(())
}
