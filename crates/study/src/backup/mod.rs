//! A backup of the whole store in one file, and restoring it into an empty
//! store or merging it into a used one (`docs/storage.md`).
//!
//! - [`file`]: the file: a gzip of JSON lines (a header, one line per
//!   record, an end line that counts them), optionally sealed in an
//!   [`Envelope`] for AES-GCM under a passphrase (the encryption itself is
//!   the browser's WebCrypto, in the app).
//! - [`merge`]: what restoring a backup into a store writes, and the
//!   conflicts the user must decide. Records are recognised by their
//!   identity, not by their store key (keys are per browser): a study by
//!   its name, a patient by their code, a trial by its patient's code and
//!   the instant it started, a calibration by its key, a unit by its
//!   sensor id, a setting by its name.

mod file;
mod merge;

pub use file::{read, write, BackupError, Contents, Envelope, Header, Setting, FORMAT, VERSION};
pub use merge::{plan, Conflict, Plan, Write};
