//! The app's side of patients and trials: the state the pages share, the
//! recording in progress, and the files handed to the browser. The records
//! and every rule about them are in `jointlab-study`; storage is `crate::store`.

pub mod backup;
pub mod crypto;
pub mod download;
pub mod exports;
pub mod file_module;
pub mod file_read;
pub mod imports;
pub mod liveness;
pub mod recording;
pub mod state;

pub use recording::{RecordingController, RecordingState};
pub use state::StudyState;

/// Wall-clock ms since 1970.
pub fn epoch_ms() -> f64 {
    js_sys::Date::now()
}

/// `2026-12-13T10:00:00Z` for a wall-clock time.
pub fn iso_time(epoch_ms: f64) -> String {
    let iso: String = js_sys::Date::new(&epoch_ms.into()).to_iso_string().into();
    // Whole seconds are enough for a trial's start.
    match iso.split_once('.') {
        Some((head, _)) => format!("{head}Z"),
        None => iso,
    }
}

/// `2026-12-13` in the browser's own time zone.
pub fn local_date(epoch_ms: f64) -> String {
    let d = js_sys::Date::new(&epoch_ms.into());
    format!(
        "{:04}-{:02}-{:02}",
        d.get_full_year(),
        d.get_month() + 1,
        d.get_date()
    )
}

/// `2026-12-13 10:00` in the browser's own time zone (what the trial list shows).
pub fn local_time(epoch_ms: f64) -> String {
    let d = js_sys::Date::new(&epoch_ms.into());
    format!(
        "{} {:02}:{:02}",
        local_date(epoch_ms),
        d.get_hours(),
        d.get_minutes()
    )
}
