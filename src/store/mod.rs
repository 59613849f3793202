//! The IndexedDB adapter (via `indexed_db_futures`): patients, studies,
//! trials and their chunks on this device. Thin by design: every record is
//! a `jointlab-study` type, and every rule about what a record may hold
//! lives there.

mod backup;
mod operations;
mod quota;
mod schema;
pub mod settings;

pub use operations::{Store, StoreError};
pub use quota::{estimate, request_persistence, StorageEstimate};
pub use schema::{DB_NAME, SCHEMA_VERSION};
