//! "Update available": shown when a new version of the app has been
//! downloaded by the service worker (`assets/boot.js` announces it). The
//! update is applied only when the user asks, and never while a trial is
//! being recorded: the page reloads to apply it.

use crate::study::{RecordingController, RecordingState};
use leptos::prelude::*;

#[component]
pub fn UpdateBanner() -> impl IntoView {
    let rec = expect_context::<RecordingController>();
    let (available, set_available) = signal(false);
    let listener = window_event_listener_untyped("jointlab-update-available", move |_| {
        set_available.set(true)
    });
    on_cleanup(move || listener.remove());
    let recording = move || rec.state.get() != RecordingState::Idle;
    let apply = move |_| {
        if recording() {
            return;
        }
        if let Some(w) = web_sys::window() {
            if let Ok(f) = js_sys::Reflect::get(&w, &"__jointlabApplyUpdate".into()) {
                if let Some(f) = wasm_bindgen::JsCast::dyn_ref::<js_sys::Function>(&f) {
                    let _ = f.call0(&w);
                }
            }
        }
    };
    view! {
        <Show when=move || available.get()>
            <div class="update-banner" role="status" data-testid="update-available">
                "A new version of JointLab is ready. "
                <button type="button" data-testid="update-apply" disabled=recording on:click=apply>
                    {move || if recording() { "Update after the recording" } else { "Reload to update" }}
                </button>
            </div>
        </Show>
    }
}
