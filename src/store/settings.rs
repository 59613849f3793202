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
