//! The file module: a second wasm beside the app (`index.html` builds it),
//! which the app loads on the first file it writes or reads compressed
//! (`src/study/file_module.rs`): the workbook, the zip bundle, a backup, a
//! `.csv.gz` or zip import. The XLSX, zip, gzip and JSON-lines code lives
//! only here, so the first load does not download it. Values cross as JS
//! objects (`serde-wasm-bindgen`), the files' bytes as `Uint8Array`s.

use jointlab_study::backup::{self, Contents, Header};
use jointlab_study::export::job::Job;
use jointlab_study::import;
use serde::de::DeserializeOwned;
use wasm_bindgen::prelude::{wasm_bindgen, JsValue};

fn from_js<T: DeserializeOwned>(value: JsValue, what: &str) -> Result<T, String> {
    serde_wasm_bindgen::from_value(value)
        .map_err(|e| format!("the {what} did not reach the file module: {e}"))
}

fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, String> {
    serde_wasm_bindgen::to_value(value).map_err(|e| e.to_string())
}

/// Runs one export [`Job`]: the file's bytes, or why there are none.
#[wasm_bindgen]
pub fn run_job(job: JsValue) -> Result<Vec<u8>, String> {
    from_js::<Job>(job, "export")?.run()
}

/// A backup of `contents` ([`backup::write`]): the file's bytes (gzip).
#[wasm_bindgen]
pub fn write_backup(header: JsValue, contents: JsValue) -> Result<Vec<u8>, String> {
    let header: Header = from_js(header, "backup header")?;
    let contents: Contents = from_js(contents, "backup")?;
    Ok(backup::write(&header, &contents))
}

/// A backup's bytes read ([`backup::read`]) and planned into the store's
/// records `here` ([`backup::plan`]): `[contents, plan]`, or why the file
/// cannot be restored.
#[wasm_bindgen]
pub fn load_backup(gzip: &[u8], here: JsValue) -> Result<JsValue, String> {
    let here: Contents = from_js(here, "store's records")?;
    let (_, contents) = backup::read(gzip).map_err(|e| e.to_string())?;
    let plan = backup::plan(&here, &contents);
    to_js(&(contents, plan))
}

/// A `.csv.gz` as a trial of `patient_id` ([`import::import_gzip`]): a
/// `Result` of the import or its error, as a value.
#[wasm_bindgen]
pub fn import_gzip(
    name: &str,
    bytes: &[u8],
    patient_id: u32,
    default_type: &str,
    now_epoch_ms: f64,
) -> Result<JsValue, String> {
    to_js(&import::import_gzip(
        name,
        bytes,
        patient_id,
        default_type,
        now_epoch_ms,
    ))
}

/// A collaborator's zip bundle ([`import::import_bundle`]): a `Result` of
/// its trials or the error, as a value.
#[wasm_bindgen]
pub fn import_bundle(name: &str, bytes: &[u8], now_epoch_ms: f64) -> Result<JsValue, String> {
    to_js(&import::import_bundle(name, bytes, now_epoch_ms))
}

fn main() {}
