//! How much this origin may store and has stored (`navigator.storage`),
//! and the request that the browser keep it under storage pressure.

use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;

/// Bytes used and allowed for this origin.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StorageEstimate {
    pub usage_bytes: f64,
    pub quota_bytes: f64,
    /// Whether the browser promised not to evict the data.
    pub persisted: bool,
}

fn storage() -> Option<web_sys::StorageManager> {
    Some(web_sys::window()?.navigator().storage())
}

async fn call_bool(promise: Result<js_sys::Promise, wasm_bindgen::JsValue>) -> bool {
    match promise {
        Ok(p) => JsFuture::from(p)
            .await
            .ok()
            .and_then(|v| v.as_bool())
            .unwrap_or(false),
        Err(_) => false,
    }
}

/// Asks for persistent storage; the answer says whether it was granted.
pub async fn request_persistence() -> bool {
    match storage() {
        Some(s) => call_bool(s.persist()).await,
        None => false,
    }
}

/// The current usage and quota, if the browser tells.
pub async fn estimate() -> Option<StorageEstimate> {
    let s = storage()?;
    let value = JsFuture::from(s.estimate().ok()?).await.ok()?;
    let e: web_sys::StorageEstimate = value.unchecked_into();
    Some(StorageEstimate {
        usage_bytes: e.get_usage().unwrap_or(0.0),
        quota_bytes: e.get_quota().unwrap_or(0.0),
        persisted: call_bool(s.persisted()).await,
    })
}
