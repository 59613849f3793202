//! Backing up the whole store to one file and restoring it: the app's
//! side of [`jointlab_study::backup`] (the store read and written, the
//! file handed to and taken from the browser).

use crate::store::{settings, Store};
use jointlab_study::backup::{self, Contents, Header, Plan, Write};

/// The backup file's extension.
pub const EXTENSION: &str = "jlbackup";

/// A written backup: its file name and size in bytes.
pub struct Written {
    pub name: String,
    pub bytes: usize,
    pub records: u64,
}

/// Writes every record of `store` and this device's settings to one file,
/// sealed under `passphrase` when it is not empty, and offers it as a
/// download; `progress` hears the fraction of trials read from the store.
pub async fn write(
    store: &Store,
    passphrase: &str,
    mut progress: impl FnMut(f64),
) -> Result<Written, String> {
    let mut records = store.records().await.map_err(|e| e.to_string())?;
    let now = super::epoch_ms();
    let header = Header {
        format: backup::FORMAT.into(),
        version: backup::VERSION,
        schema: crate::store::SCHEMA_VERSION,
        created_epoch_ms: now,
        app: env!("CARGO_PKG_VERSION").into(),
    };
    let trials = records.trials.len().max(1) as f64;
    for (k, id) in records.trials.iter().filter_map(|t| t.id).enumerate() {
        let chunks = store.chunks(id).await.map_err(|e| e.to_string())?;
        records.chunks.insert(id, chunks);
        progress((k + 1) as f64 / trials);
    }
    records.settings = settings::backed_up();
    let mut bytes = super::file_module::write_backup(&header, &records).await?;
    if !passphrase.is_empty() {
        bytes = super::crypto::seal(passphrase, &bytes).await?;
    }
    let name = format!("jointlab-backup-{}.{EXTENSION}", super::local_date(now));
    super::download::save(&name, "application/octet-stream", &bytes)?;
    settings::set_last_backup_epoch_ms(now);
    Ok(Written {
        name,
        bytes: bytes.len(),
        records: records.records(),
    })
}

/// A backup read and compared with the store: what restoring it writes.
pub struct Loaded {
    pub backup: Contents,
    pub plan: Plan,
}

/// Reads `file` (opened with `passphrase` if it is encrypted) and plans its
/// restore into `store`; nothing is written yet.
pub async fn load(file: &web_sys::File, passphrase: &str, store: &Store) -> Result<Loaded, String> {
    let name = file.name();
    let bytes = super::file_read::bytes_of(file)
        .await
        .ok_or_else(|| format!("{name}: the file could not be read"))?;
    let gzip = super::crypto::open(&bytes, passphrase)
        .await
        .map_err(|e| format!("{name}: {e}"))?;
    drop(bytes);
    let mut here = store.records().await.map_err(|e| e.to_string())?;
    here.settings = settings::backed_up();
    let (backup, plan) = super::file_module::load_backup(&gzip, &here)
        .await
        .map_err(|e| format!("{name}: {e}"))?;
    Ok(Loaded { backup, plan })
}

/// Stores `writes` (the plan's, and the conflicts the user settled for the
/// backup), telling `progress` the fraction done; how many were written.
pub async fn apply(
    store: &Store,
    writes: &[Write],
    backup: &Contents,
    mut progress: impl FnMut(f64),
) -> Result<usize, String> {
    let total = writes.len().max(1) as f64;
    for (k, write) in writes.iter().enumerate() {
        match write {
            Write::Setting(s) => settings::restore(s),
            Write::Trial { backup_id, .. } => {
                let chunks = backup.chunks.get(backup_id).map_or(&[][..], Vec::as_slice);
                store
                    .restore(write, chunks)
                    .await
                    .map_err(|e| e.to_string())?;
            }
            _ => store.restore(write, &[]).await.map_err(|e| e.to_string())?,
        }
        progress((k + 1) as f64 / total);
    }
    Ok(writes.len())
}
