//! A backup sealed under a passphrase with the browser's WebCrypto:
//! PBKDF2-SHA-256 to a 256-bit AES-GCM key, a fresh salt and nonce per file
//! ([`jointlab_study::backup::Envelope`] lays the bytes out).

use jointlab_study::backup::Envelope;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_futures::JsFuture;

fn subtle() -> Result<(web_sys::Crypto, web_sys::SubtleCrypto), String> {
    let crypto = web_sys::window()
        .and_then(|w| w.crypto().ok())
        .ok_or("this browser offers no encryption (WebCrypto): use a secure (https) address")?;
    let subtle = crypto.subtle();
    Ok((crypto, subtle))
}

fn object(entries: &[(&str, JsValue)]) -> js_sys::Object {
    let o = js_sys::Object::new();
    for (k, v) in entries {
        let _ = js_sys::Reflect::set(&o, &(*k).into(), v);
    }
    o
}

async fn key(
    passphrase: &str,
    salt: &[u8; 16],
    iterations: u32,
) -> Result<web_sys::CryptoKey, String> {
    let failed = |_| "the browser could not derive a key from the passphrase".to_string();
    let (_, subtle) = subtle()?;
    let raw = js_sys::Uint8Array::from(passphrase.as_bytes());
    let usages = js_sys::Array::of2(&"encrypt".into(), &"decrypt".into());
    let base = subtle
        .import_key_with_str(
            "raw",
            &raw,
            "PBKDF2",
            false,
            &js_sys::Array::of1(&"deriveKey".into()),
        )
        .map_err(failed)?;
    let base: web_sys::CryptoKey = JsFuture::from(base).await.map_err(failed)?.unchecked_into();
    let pbkdf2 = object(&[
        ("name", "PBKDF2".into()),
        ("hash", "SHA-256".into()),
        ("salt", js_sys::Uint8Array::from(&salt[..]).into()),
        ("iterations", iterations.into()),
    ]);
    let aes = object(&[("name", "AES-GCM".into()), ("length", 256.into())]);
    let derived = subtle
        .derive_key_with_object_and_object(&pbkdf2, &base, &aes, false, &usages)
        .map_err(failed)?;
    Ok(JsFuture::from(derived)
        .await
        .map_err(failed)?
        .unchecked_into())
}

fn gcm(nonce: &[u8; 12]) -> js_sys::Object {
    object(&[
        ("name", "AES-GCM".into()),
        ("iv", js_sys::Uint8Array::from(&nonce[..]).into()),
    ])
}

/// `plain` sealed under `passphrase`: the whole encrypted file.
pub async fn seal(passphrase: &str, plain: &[u8]) -> Result<Vec<u8>, String> {
    let (crypto, subtle) = subtle()?;
    let mut salt = [0u8; 16];
    let mut nonce = [0u8; 12];
    crypto
        .get_random_values_with_u8_array(&mut salt)
        .and_then(|_| crypto.get_random_values_with_u8_array(&mut nonce))
        .map_err(|_| "the browser gave no random numbers")?;
    let key = key(passphrase, &salt, Envelope::ITERATIONS).await?;
    let failed = |_| "the browser could not encrypt the backup".to_string();
    let sealed = subtle
        .encrypt_with_object_and_u8_array(&gcm(&nonce), &key, plain)
        .map_err(failed)?;
    let sealed = JsFuture::from(sealed).await.map_err(failed)?;
    let mut out = Envelope::sealed_prefix(Envelope::ITERATIONS, &salt, &nonce);
    out.extend(js_sys::Uint8Array::new(&sealed).to_vec());
    Ok(out)
}

/// The gzip inside `file`: the file itself when it is not encrypted;
/// else opened with `passphrase`, in words when it does not open.
pub async fn open(file: &[u8], passphrase: &str) -> Result<Vec<u8>, String> {
    match Envelope::open(file).map_err(|e| e.to_string())? {
        Envelope::Plain(bytes) => Ok(bytes.to_vec()),
        Envelope::Encrypted {
            iterations,
            salt,
            nonce,
            ciphertext,
        } => {
            if passphrase.is_empty() {
                return Err("this backup is encrypted: enter its passphrase".into());
            }
            let (_, subtle) = subtle()?;
            let key = key(passphrase, salt, iterations).await?;
            let wrong =
                |_| "the passphrase does not open this backup (or the file is damaged)".to_string();
            let plain = subtle
                .decrypt_with_object_and_u8_array(&gcm(nonce), &key, ciphertext)
                .map_err(wrong)?;
            let plain = JsFuture::from(plain).await.map_err(wrong)?;
            Ok(js_sys::Uint8Array::new(&plain).to_vec())
        }
    }
}
