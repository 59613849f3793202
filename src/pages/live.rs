//! The Live page: connect to the receiver (or start the demo), watch each
//! sensor's status and the wrist angle in real time.

use crate::components::{AnglePlot, RecordingBar, SensorPanel};
use crate::live::controller::{LiveController, Source};
use jointlab_fusion::wrist::JointModel;
use leptos::prelude::*;

#[component]
pub fn LivePage() -> impl IntoView {
    let controller = expect_context::<LiveController>();
    let rec = expect_context::<crate::study::RecordingController>();
    let (show_all, set_show_all) = signal(false);
    let snapshot = controller.snapshot;
    // Each piece of the snapshot the page shows, passed on (and written to
    // the page) only when it changes.
    let latest = Memo::new(move |_| snapshot.with(|s| s.latest));
    let latest = move || latest.get();
    let has_latest = Memo::new(move |_| latest().is_some());
    let quality = Memo::new(move |_| snapshot.with(|s| s.latest_quality));
    let quality = move || quality.get();
    let malformed = Memo::new(move |_| snapshot.with(|s| s.malformed.total()));
    let dongle = Memo::new(move |_| snapshot.with(|s| s.dongle));
    let caveats = Memo::new(move |_| snapshot.with(|s| s.caveats));
    // While the joint is still being identified, no number is shown.
    let identifying = Memo::new(move |_| quality().is_some_and(|q| q.identifying));
    let identifying = move || identifying.get();
    let model = Memo::new(move |_| {
        if identifying() {
            JointModel::Identifying
        } else {
            snapshot.with(|s| s.model)
        }
    });
    let model = move || model.get();
    // A lost receiver or sensor: no number, the reason in its place.
    let lost = Memo::new(move |_| {
        if !has_latest.get() {
            return None;
        }
        if controller.source.get() == Source::None {
            return Some("Receiver disconnected: no data is arriving".to_owned());
        }
        snapshot.with(|s| s.signal_lost())
    });
    let quality_text = Memo::new(move |_| {
        if lost.get().is_some() {
            String::new()
        } else {
            quality().map(describe_quality).unwrap_or_default()
        }
    });
    let confidence = Memo::new(move |_| {
        quality()
            .map(|q| format!("{:.2}", q.confidence))
            .unwrap_or_default()
    });
    let wasm_memory = Memo::new(move |_| {
        snapshot.track();
        wasm_memory_bytes()
    });
    let lost = move || lost.get();
    view! {
        <section class="panel" data-testid="page-live">
            <h2>"Live"</h2>
            <div class="toolbar">
                <button type="button" data-testid="connect" on:click=move |_| controller.connect(show_all.get_untracked())>
                    "Connect receiver"
                </button>
                <label class="inline">
                    <input type="checkbox" data-testid="show-all-devices" prop:checked=show_all on:change=move |e| set_show_all.set(event_target_checked(&e)) />
                    " Show all devices"
                </label>
                <button type="button" data-testid="demo" on:click=move |_| {
                    if controller.source.get_untracked() == Source::Demo { controller.stop_demo() } else { controller.start_demo() }
                }>
                    {move || if controller.source.get() == Source::Demo { "Stop demo" } else { "Start demo" }}
                </button>
                <button type="button" data-testid="disconnect" disabled=move || controller.source.get() != Source::Serial on:click=move |_| controller.disconnect()>
                    "Disconnect"
                </button>
            </div>
            <p class="message" data-testid="connection-message" role="status" aria-live="polite">
                {move || controller.message.get().unwrap_or_default()}
            </p>
            <div class="live-readout">
                <span class="live-label">"Flexion"</span>
                <span
                    class="live-angle"
                    class:provisional=identifying
                    class:lost=move || lost().is_some()
                    data-state=move || if lost().is_some() { "lost" } else if identifying() { "identifying" } else if has_latest.get() { "live" } else { "none" }
                    role=move || lost().is_some().then_some("alert")
                    data-testid="live-angle"
                    data-time-s=move || latest().map(|a| format!("{:.3}", a.time_s)).unwrap_or_default()
                >
                    {move || match latest() {
                        Some(_) if lost().is_some() => lost().unwrap_or_default(),
                        // Not a number to read yet: the reason stands beside it.
                        Some(_) if identifying() => "…".to_owned(),
                        Some(a) => format!("{:.1}°", a.flexion_deg),
                        None => "--".to_owned(),
                    }}
                </span>
                <span class="muted">"(positive: flexion, negative: extension)"</span>
                <span
                    class="live-quality"
                    data-testid="live-quality"
                    data-confidence=move || confidence.get()
                >
                    {move || quality_text.get()}
                </span>
                <span class="live-model" data-testid="live-model" data-model=move || format!("{:?}", model()).to_lowercase() role="status">
                    {move || if has_latest.get() { capitalised(model().describe()) } else { String::new() }}
                </span>
                <span class="live-zero">
                    <button type="button" data-testid="zero-here"
                        title="Make the angle shown now the zero, for the live view and the next trials"
                        disabled=move || !has_latest.get() || identifying() || lost().is_some() || rec.is_recording_now()
                        on:click=move |_| { controller.zero_here(); }>"Zero here"</button>
                    <button type="button" data-testid="zero-clear" hidden=move || controller.zero_here_deg.get().is_none()
                        disabled=move || rec.is_recording_now()
                        on:click=move |_| controller.zero_here_deg.set(None)>"Clear zero"</button>
                    <span class="muted" data-testid="live-offsets"
                        data-offset-deg=move || { let (t, z) = controller.offsets_deg.get(); format!("{:.4}", t + z) }>
                        {move || {
                            let (table, zero) = controller.offsets_deg.get();
                            match controller.zero_here_deg.get() {
                                Some(_) => format!("Zero set here ({zero:+.1}° taken off)"),
                                None if table != 0.0 || zero != 0.0 => format!("Saved calibration applied ({:+.1}° taken off)", table + zero),
                                None => String::new(),
                            }
                        }}
                    </span>
                </span>
                <ul class="live-caveats" data-testid="live-caveats">
                    {move || caveats.get().iter().map(|c| view! { <li>{capitalised(c.sentence())}</li> }).collect_view()}
                </ul>
            </div>
            <RecordingBar />
            <AnglePlot snapshot />
            <SensorPanel controller />
            <p class="muted" data-testid="malformed-count" data-wasm-memory-bytes=move || wasm_memory.get()>
                {move || format!("Malformed lines skipped: {}", malformed.get())}
            </p>
            <p class="muted" data-testid="dongle-report" hidden=move || dongle.get().is_none()>
                {move || dongle.get().map(|d| format!(
                    "Receiver: {} packets received, {} corrupted, {} dropped on the radio link",
                    d.received, d.corrupted, d.dropped
                ))}
            </p>
        </section>
    }
}

/// `text` with its first letter in capitals.
fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
}

/// The latest angle's quality in words: the confidence, and what lowers it.
fn describe_quality(q: jointlab_fusion::Quality) -> String {
    let mut notes = Vec::new();
    if q.saturation {
        notes.push("gyroscope saturated");
    }
    if q.gap {
        notes.push("packets missing");
    }
    if q.disturbance {
        notes.push("accelerating");
    }
    if q.rest {
        notes.push("at rest");
    }
    let settling = if q.confidence < 0.8 { ", settling" } else { "" };
    let mut text = format!("Confidence {:.0} %{settling}", q.confidence * 100.0);
    if !notes.is_empty() {
        text.push_str(" · ");
        text.push_str(&notes.join(", "));
    }
    text
}

/// The wasm module's linear memory, bytes (for the performance test: it must not keep growing).
fn wasm_memory_bytes() -> String {
    use wasm_bindgen::JsCast;
    wasm_bindgen::memory()
        .dyn_into::<js_sys::WebAssembly::Memory>()
        .map(|m| {
            m.buffer()
                .unchecked_into::<js_sys::ArrayBuffer>()
                .byte_length()
                .to_string()
        })
        .unwrap_or_default()
}
