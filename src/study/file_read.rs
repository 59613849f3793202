//! A file's bytes as the browser hands them: the one read every import
//! and restore goes through.

/// The bytes of `blob` (a file, or a slice of one); `None` where the
/// browser could not read it (the file removed or changed since chosen).
pub async fn bytes_of(blob: &web_sys::Blob) -> Option<Vec<u8>> {
    let buffer = wasm_bindgen_futures::JsFuture::from(blob.array_buffer())
        .await
        .ok()?;
    Some(js_sys::Uint8Array::new(&buffer).to_vec())
}
