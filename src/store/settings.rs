//! This device's settings, kept in localStorage (small, read before
//! IndexedDB opens: the receiver's baud rate is needed to reopen a
//! granted port on page load).

use gloo_storage::{LocalStorage, Storage};

const BAUD_KEY: &str = "jointlab.baud";

/// The baud rate last chosen on this device, if it is one of `allowed`.
pub fn baud(allowed: &[u32]) -> Option<u32> {
    let baud: u32 = LocalStorage::get(BAUD_KEY).ok()?;
    allowed.contains(&baud).then_some(baud)
}

/// Keeps `baud` for the next page load (a browser refusing storage keeps
/// it for this page only).
pub fn set_baud(baud: u32) {
    let _ = LocalStorage::set(BAUD_KEY, baud);
}

/// The baud rate `port` (its USB ids, [`crate::live::serial::port_key`])
/// was last opened at on this device, if it is one of `allowed`.
pub fn port_baud(port: &str, allowed: &[u32]) -> Option<u32> {
    let baud: u32 = LocalStorage::get(format!("{BAUD_KEY}.{port}")).ok()?;
    allowed.contains(&baud).then_some(baud)
}

/// Keeps the rate `port` opened at, for reopening it on the next page load.
pub fn set_port_baud(port: &str, baud: u32) {
    let _ = LocalStorage::set(format!("{BAUD_KEY}.{port}"), baud);
}

const CLINIC_KEY: &str = "jointlab.clinic";
const CLINICIAN_KEY: &str = "jointlab.clinician";

/// The clinic's name and the clinician's, for the printed report's header
/// (kept on this device; no export carries them).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReportHeader {
    pub clinic: String,
    pub clinician: String,
}

/// The report header last saved on this device.
pub fn report_header() -> ReportHeader {
    ReportHeader {
        clinic: LocalStorage::get(CLINIC_KEY).unwrap_or_default(),
        clinician: LocalStorage::get(CLINICIAN_KEY).unwrap_or_default(),
    }
}

/// Keeps the report header for the next reports.
pub fn set_report_header(header: &ReportHeader) {
    let _ = LocalStorage::set(CLINIC_KEY, header.clinic.trim());
    let _ = LocalStorage::set(CLINICIAN_KEY, header.clinician.trim());
}

const PREFIX: &str = "jointlab.";
const REMIND_DAYS_KEY: &str = "jointlab.backup.remind_days";
const LAST_BACKUP_KEY: &str = "jointlab.backup.last_epoch_ms";
/// Days after a backup before the app reminds the user, unless they set another.
pub const DEFAULT_REMIND_DAYS: u32 = 7;

/// Days after the last backup before the reminder shows; 0: never.
pub fn backup_remind_days() -> u32 {
    LocalStorage::get(REMIND_DAYS_KEY).unwrap_or(DEFAULT_REMIND_DAYS)
}

pub fn set_backup_remind_days(days: u32) {
    let _ = LocalStorage::set(REMIND_DAYS_KEY, days);
    announce_backup_change();
}

/// When this device last wrote a backup, ms since 1970.
pub fn last_backup_epoch_ms() -> Option<f64> {
    LocalStorage::get(LAST_BACKUP_KEY).ok()
}

pub fn set_last_backup_epoch_ms(epoch_ms: f64) {
    let _ = LocalStorage::set(LAST_BACKUP_KEY, epoch_ms);
    announce_backup_change();
}

/// The window event raised when a backup is written or the reminder's
/// interval changes, so that what shows them reads them again.
pub const BACKUP_CHANGED: &str = "jointlab-backup-changed";

fn announce_backup_change() {
    if let Some(w) = web_sys::window() {
        if let Ok(event) = web_sys::Event::new(BACKUP_CHANGED) {
            let _ = w.dispatch_event(&event);
        }
    }
}

/// The app's settings on this device as a backup keeps them (the stored
/// text of each), the time of the last backup left out: it belongs to the device.
pub fn backed_up() -> Vec<jointlab_study::backup::Setting> {
    let storage = LocalStorage::raw();
    let mut out = Vec::new();
    for i in 0..storage.length().unwrap_or(0) {
        let Ok(Some(key)) = storage.key(i) else {
            continue;
        };
        if !key.starts_with(PREFIX) || key == LAST_BACKUP_KEY {
            continue;
        }
        if let Ok(Some(value)) = storage.get_item(&key) {
            out.push(jointlab_study::backup::Setting { key, value });
        }
    }
    out.sort_by(|a, b| a.key.cmp(&b.key));
    out
}

/// Stores a setting from a backup (the app's own keys only).
pub fn restore(setting: &jointlab_study::backup::Setting) {
    if setting.key.starts_with(PREFIX) && setting.key != LAST_BACKUP_KEY {
        let _ = LocalStorage::raw().set_item(&setting.key, &setting.value);
    }
}
