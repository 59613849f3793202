//! The adapter to the file module (`src/bin/jointlab-files.rs`): a second
//! wasm, loaded on the first workbook, zip, backup or compressed import,
//! that writes and reads those files. Values cross as JS objects
//! (`serde-wasm-bindgen`), bytes as `Uint8Array`s.

use jointlab_study::backup::{Contents, Header, Plan};
use jointlab_study::export::job::Job;
use jointlab_study::import::{ImportError, Imported};
use serde::de::DeserializeOwned;
use serde::Serialize;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

#[wasm_bindgen(module = "/src/study/file_module.js")]
extern "C" {
    #[wasm_bindgen(catch, js_name = callFileModule)]
    async fn call_file_module(name: String, args: js_sys::Array) -> Result<JsValue, JsValue>;
}

/// What went wrong, in words: the module did not load, or it threw.
fn message(error: JsValue) -> String {
    error
        .dyn_ref::<js_sys::Error>()
        .map(|e| String::from(e.message()))
        .or_else(|| error.as_string())
        .unwrap_or_else(|| "the file module failed".into())
}

fn to_js<T: Serialize>(value: &T) -> JsValue {
    // The app's records are plain data: they always become JS values.
    serde_wasm_bindgen::to_value(value).unwrap_or(JsValue::UNDEFINED)
}

fn from_js<T: DeserializeOwned>(value: JsValue) -> Result<T, String> {
    serde_wasm_bindgen::from_value(value)
        .map_err(|e| format!("the file module's answer does not read: {e}"))
}

async fn call(name: &str, args: &[JsValue]) -> Result<JsValue, String> {
    let args: js_sys::Array = args.iter().collect();
    call_file_module(name.into(), args).await.map_err(message)
}

fn bytes(value: JsValue) -> Result<Vec<u8>, String> {
    value
        .dyn_into::<js_sys::Uint8Array>()
        .map(|b| b.to_vec())
        .map_err(|_| "the file module returned no file".into())
}

/// The export's file.
pub async fn export(job: &Job) -> Result<Vec<u8>, String> {
    bytes(call("run_job", &[to_js(job)]).await?)
}

/// A backup of `contents`: the file's bytes (gzip).
pub async fn write_backup(header: &Header, contents: &Contents) -> Result<Vec<u8>, String> {
    bytes(call("write_backup", &[to_js(header), to_js(contents)]).await?)
}

/// A backup's bytes (gzip) read, and the plan of its restore into the
/// store's records `here`.
pub async fn load_backup(gzip: &[u8], here: &Contents) -> Result<(Contents, Plan), String> {
    let gzip = js_sys::Uint8Array::from(gzip);
    from_js(call("load_backup", &[gzip.into(), to_js(here)]).await?)
}

/// The error of an import the module could not run.
fn unrun(name: &str, message: String) -> ImportError {
    ImportError {
        file: name.into(),
        line: None,
        message,
    }
}

/// A `.csv.gz` as a trial of `patient_id`.
pub async fn import_gzip(
    name: &str,
    gzip: &[u8],
    patient_id: u32,
    default_type: &str,
    now_epoch_ms: f64,
) -> Result<Imported, ImportError> {
    let args = [
        JsValue::from_str(name),
        js_sys::Uint8Array::from(gzip).into(),
        patient_id.into(),
        JsValue::from_str(default_type),
        now_epoch_ms.into(),
    ];
    let answer = call("import_gzip", &args)
        .await
        .map_err(|e| unrun(name, e))?;
    from_js::<Result<Imported, ImportError>>(answer).map_err(|e| unrun(name, e))?
}

/// A collaborator's zip bundle: its trials.
pub async fn import_bundle(
    name: &str,
    zip: &[u8],
    now_epoch_ms: f64,
) -> Result<Vec<Imported>, ImportError> {
    let args = [
        JsValue::from_str(name),
        js_sys::Uint8Array::from(zip).into(),
        now_epoch_ms.into(),
    ];
    let answer = call("import_bundle", &args)
        .await
        .map_err(|e| unrun(name, e))?;
    from_js::<Result<Vec<Imported>, ImportError>>(answer).map_err(|e| unrun(name, e))?
}
