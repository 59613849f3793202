//! The markers while a trial records: buttons, the M and T keys, a typed
//! event, and the counts.

use crate::live::controller::LiveController;
use crate::study::{RecordingController, RecordingState};
use jointlab_study::MarkerKind;
use leptos::prelude::*;

/// Marks a repetition on M and a tap on T while recording, unless the
/// user is typing in a field; Escape calls a countdown off. Removed with
/// the calling component.
pub(super) fn use_marker_keys(rec: RecordingController) {
    let keys = window_event_listener(leptos::ev::keydown, move |e| {
        if matches!(rec.state.get_untracked(), RecordingState::Countdown { .. })
            && e.key() == "Escape"
        {
            rec.stop();
            return;
        }
        if !matches!(rec.state.get_untracked(), RecordingState::Recording { .. }) || e.repeat() {
            return;
        }
        let typing = e
            .target()
            .and_then(|t| wasm_bindgen::JsCast::dyn_into::<web_sys::Element>(t).ok())
            .is_some_and(|el| matches!(el.tag_name().as_str(), "INPUT" | "TEXTAREA" | "SELECT"));
        if typing {
            return;
        }
        match e.key().as_str() {
            "m" | "M" => rec.mark(MarkerKind::Repetition, ""),
            "t" | "T" => rec.mark(MarkerKind::Tap, ""),
            _ => {}
        }
    });
    on_cleanup(move || keys.remove());
}

/// The marker buttons and counts, shown while recording.
#[component]
pub(super) fn MarkerBar() -> impl IntoView {
    let rec = expect_context::<RecordingController>();
    let live = expect_context::<LiveController>();
    let recording = move || matches!(rec.state.get(), RecordingState::Recording { .. });
    let (event_text, set_event_text) = signal(String::new());
    let markers = rec.markers;
    view! {
        <div class="toolbar" hidden=move || !recording()>
            <button type="button" data-testid="mark-repetition" on:click=move |_| rec.mark(MarkerKind::Repetition, "")>"Repetition (M)"</button>
            <button type="button" data-testid="mark-tap" on:click=move |_| rec.mark(MarkerKind::Tap, "")>"Tap (T)"</button>
            <label>
                "Event "
                <input type="text" data-testid="mark-text" prop:value=event_text on:input=move |e| set_event_text.set(event_target_value(&e)) />
            </label>
            <button type="button" data-testid="mark-event" on:click=move |_| {
                rec.mark(MarkerKind::Event, &event_text.get_untracked());
                set_event_text.set(String::new());
            }>"Add event"</button>
            <span data-testid="marker-count">{move || format!("{} markers", markers.get())}</span>
            <span data-testid="repetition-count" data-count=move || rec.repetitions.get().0.to_string()>
                {move || {
                    let counted = match rec.repetitions.get() {
                        (n, Some(of)) => format!("{n} of {of} repetitions"),
                        (n, None) => format!("{n} repetitions"),
                    };
                    // Counted on the live angle: none while it is not shown.
                    let shown = live.snapshot.with(|s| {
                        s.latest.is_some() && !s.latest_quality.is_some_and(|q| q.identifying)
                    });
                    if !shown {
                        format!("{counted} (counted once the angle shows)")
                    } else {
                        counted
                    }
                }}
            </span>
        </div>
    }
}
