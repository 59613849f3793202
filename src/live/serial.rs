//! The Web Serial adapter: the only code that talks to `navigator.serial`.
//! It uses only the standard surface (`requestPort`, `getPorts`, `open`,
//! `readable`, `close`, `getInfo`, `connect`/`disconnect` events), so a
//! test may stand in an object of the same shape.
//!
//! Bytes go straight to the caller (and from there into the protocol
//! crate's decoder); nothing is parsed here.

use js_sys::{Reflect, Uint8Array};
use std::cell::Cell;
use std::rc::Rc;
use wasm_bindgen::{JsCast, JsValue};
use web_sys::{
    ReadableStreamDefaultReader, Serial, SerialOptions, SerialPort, SerialPortFilter,
    SerialPortRequestOptions,
};

/// The usual USB-serial chips of Arduino-style dongles: (vendor, product).
pub const USB_FILTERS: &[(u16, Option<u16>)] = &[
    (0x2341, None),         // Arduino
    (0x2A03, None),         // Arduino (.org)
    (0x1A86, Some(0x7523)), // CH340
    (0x10C4, Some(0xEA60)), // CP210x
    (0x0403, Some(0x6001)), // FTDI
];

/// The default baud rate of the thesis's dongle.
pub const DEFAULT_BAUD: u32 = 115_200;

/// Baud rates a USB-serial dongle commonly uses (the project's own: 500000).
pub const BAUD_RATES: [u32; 6] = [9_600, 38_400, 57_600, 115_200, 230_400, 500_000];

/// Every failure, in words a clinician can act on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SerialError {
    NotSupported,
    Cancelled,
    Busy(String),
    Lost(String),
}

impl SerialError {
    pub fn message(&self) -> String {
        match self {
            SerialError::NotSupported => "This browser cannot talk to the receiver: Web Serial is missing. Use Google Chrome or Microsoft Edge (version 89 or later) on a Chromebook, Windows, macOS or Linux computer. You can still try JointLab with the demo sensors.".to_owned(),
            SerialError::Cancelled => "No port was chosen. Plug in the receiver, press Connect, and pick it in the list.".to_owned(),
            SerialError::Busy(detail) => format!("The port could not be opened: it may be in use by another program or tab, or permission was refused ({detail})."),
            SerialError::Lost(detail) => format!("The receiver was disconnected ({detail}). Plug it back in: JointLab reconnects by itself."),
        }
    }
}

fn describe(error: &JsValue) -> (String, String) {
    let name = Reflect::get(error, &"name".into())
        .ok()
        .and_then(|v| v.as_string())
        .unwrap_or_default();
    let message = Reflect::get(error, &"message".into())
        .ok()
        .and_then(|v| v.as_string())
        .unwrap_or_else(|| format!("{error:?}"));
    (name, message)
}

/// `navigator.serial`, if this browser has it.
pub fn serial() -> Result<Serial, SerialError> {
    let navigator = web_sys::window()
        .ok_or(SerialError::NotSupported)?
        .navigator();
    let value =
        Reflect::get(&navigator, &"serial".into()).map_err(|_| SerialError::NotSupported)?;
    if value.is_undefined() || value.is_null() {
        return Err(SerialError::NotSupported);
    }
    Ok(value.unchecked_into())
}

/// Opens the browser's port picker (filtered to the usual chips unless `show_all`).
pub async fn request_port(show_all: bool) -> Result<SerialPort, SerialError> {
    let serial = serial()?;
    let options = SerialPortRequestOptions::new();
    if !show_all {
        let filters: Vec<SerialPortFilter> = USB_FILTERS
            .iter()
            .map(|&(vendor, product)| {
                let filter = SerialPortFilter::new();
                filter.set_usb_vendor_id(vendor);
                if let Some(product) = product {
                    filter.set_usb_product_id(product);
                }
                filter
            })
            .collect();
        options.set_filters(&filters);
    }
    // Awaited untyped and cast unchecked: a test's stand-in port is a plain object.
    let promise: js_sys::Promise = serial.request_port_with_options(&options).unchecked_into();
    let port: JsValue = wasm_bindgen_futures::JsFuture::from(promise)
        .await
        .map_err(|e| {
            let (name, message) = describe(&e);
            if name == "NotFoundError" || name == "AbortError" {
                SerialError::Cancelled
            } else {
                SerialError::Busy(message)
            }
        })?;
    Ok(port.unchecked_into())
}

/// A port's USB vendor and product ids, `2341:0043`: what the baud rate
/// it was last opened at is remembered by; `None` for a port without them.
pub fn port_key(port: &SerialPort) -> Option<String> {
    let info = port.get_info();
    Some(format!(
        "{:04x}:{:04x}",
        info.get_usb_vendor_id()?,
        info.get_usb_product_id()?
    ))
}

/// Ports this site was already granted (reopened without asking).
pub async fn granted_ports() -> Vec<SerialPort> {
    let Ok(serial) = serial() else {
        return Vec::new();
    };
    let promise: js_sys::Promise = serial.get_ports().unchecked_into();
    match wasm_bindgen_futures::JsFuture::from(promise).await {
        Ok(ports) => js_sys::Array::from(&ports)
            .iter()
            .map(|p| p.unchecked_into())
            .collect(),
        Err(_) => Vec::new(),
    }
}

pub async fn open(port: &SerialPort, baud: u32) -> Result<(), SerialError> {
    let promise: js_sys::Promise = port.open(&SerialOptions::new(baud)).unchecked_into();
    wasm_bindgen_futures::JsFuture::from(promise)
        .await
        .map(|_| ())
        .map_err(|e| SerialError::Busy(describe(&e).1))
}

/// The reader of an open port (it holds the stream's lock until released).
pub fn reader(port: &SerialPort) -> ReadableStreamDefaultReader {
    port.readable().get_reader().unchecked_into()
}

/// Cancels `reader`: a read waiting on a silent port ends at once.
pub async fn cancel(reader: &ReadableStreamDefaultReader) {
    let _ = wasm_bindgen_futures::JsFuture::from(reader.cancel()).await;
}

/// Reads `reader` until the stream ends, `stop` is set, or the device
/// goes away; each chunk goes to `on_bytes`. Releases the reader's lock
/// either way.
pub async fn read_loop(
    reader: ReadableStreamDefaultReader,
    stop: Rc<Cell<bool>>,
    mut on_bytes: impl FnMut(&[u8]),
) -> Result<(), SerialError> {
    let result = loop {
        if stop.get() {
            let _ = wasm_bindgen_futures::JsFuture::from(reader.cancel()).await;
            break Ok(());
        }
        match wasm_bindgen_futures::JsFuture::from(reader.read()).await {
            Ok(chunk) => {
                let done = Reflect::get(&chunk, &"done".into())
                    .ok()
                    .and_then(|v| v.as_bool())
                    .unwrap_or(true);
                if done {
                    break Ok(());
                }
                if let Ok(value) = Reflect::get(&chunk, &"value".into()) {
                    if let Some(bytes) = value.dyn_ref::<Uint8Array>() {
                        on_bytes(&bytes.to_vec());
                    }
                }
            }
            Err(e) => break Err(SerialError::Lost(describe(&e).1)),
        }
    };
    reader.release_lock();
    result
}

/// Closes a port; the browser's reason when it will not (a port already
/// gone closes without one).
pub async fn close(port: &SerialPort) -> Result<(), String> {
    let promise: js_sys::Promise = port.close().unchecked_into();
    wasm_bindgen_futures::JsFuture::from(promise)
        .await
        .map(|_| ())
        .map_err(|e| describe(&e).1)
}

/// Calls `on_change(connected)` on the `connect` and `disconnect` events.
pub fn on_connection_change(on_change: impl Fn(bool) + 'static) {
    let Ok(serial) = serial() else { return };
    let on_change = Rc::new(on_change);
    for (event, connected) in [("connect", true), ("disconnect", false)] {
        let handler = on_change.clone();
        let closure = wasm_bindgen::closure::Closure::<dyn Fn(web_sys::Event)>::new(move |_| {
            handler(connected)
        });
        let _ = serial.add_event_listener_with_callback(event, closure.as_ref().unchecked_ref());
        closure.forget();
    }
}
