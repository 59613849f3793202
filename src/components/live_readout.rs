//! The live readout: flexion and deviation large, in a clinician's words
//! (flexion or extension; radial or ulnar for the wrist chosen), the
//! method's confidence and joint model, the peak hold, "Zero here", the
//! caveats, and a full-screen view for reading across the room. A lost
//! sensor or receiver takes the numbers away and says why.

use crate::live::controller::{LiveController, Source};
use crate::live::peaks::PeakHold;
use jointlab_fusion::wrist::JointModel;
use jointlab_study::{DeviationRange, WristSide};
use leptos::prelude::*;

#[component]
pub fn LiveReadout() -> impl IntoView {
    let controller = expect_context::<LiveController>();
    let rec = expect_context::<crate::study::RecordingController>();
    let snapshot = controller.snapshot;
    // Each piece of the snapshot the page shows, passed on (and written to
    // the page) only when it changes.
    let latest = Memo::new(move |_| snapshot.with(|s| s.latest));
    let latest = move || latest.get();
    let has_latest = Memo::new(move |_| latest().is_some());
    let quality = Memo::new(move |_| snapshot.with(|s| s.latest_quality));
    let quality = move || quality.get();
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
            quality()
                .map(|q| describe_quality(q, caveats.get().confidence_cap()))
                .unwrap_or_default()
        }
    });
    let confidence = Memo::new(move |_| {
        quality()
            .map(|q| format!("{:.2}", q.confidence))
            .unwrap_or_default()
    });
    let lost = move || lost.get();
    // Deviation in a clinician's words: named radial or ulnar for the wrist
    // chosen; nothing where the joint is a hinge or no angle is shown.
    let deviation = Memo::new(move |_| {
        if lost().is_some() || identifying() {
            return None;
        }
        let a = latest()?;
        Some(live_deviation(a.deviation_deg, model(), rec.side.get()))
    });
    // A hinge about the contract's deviation axis may be either movement:
    // the number is not named as flexion then.
    let flexion_name = Memo::new(move |_| match latest() {
        Some(_) if lost().is_none() && !identifying() && caveats.get().flexion_or_deviation => {
            "flexion or deviation: cannot tell"
        }
        Some(a) if lost().is_none() && !identifying() => {
            if a.flexion_deg >= 0.0 {
                "flexion"
            } else {
                "extension"
            }
        }
        _ => "",
    });
    let (sign_message, set_sign_message) = signal(None::<String>);
    let peaks = Memo::new(move |_| snapshot.with(|s| s.peaks));
    let peaks_text = Memo::new(move |_| describe_peaks(peaks.get(), model(), rec.side.get()));
    let readout = NodeRef::<leptos::html::Div>::new();
    let full_screen = move |_| {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            return;
        };
        if document.fullscreen_element().is_some() {
            document.exit_fullscreen();
        } else if let Some(el) = readout.get_untracked() {
            let _ = el.request_fullscreen();
        }
    };
    view! {
        <div class="live-readout" node_ref=readout data-testid="live-readout">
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
            <span class="live-plane" data-testid="live-flexion-name" title="Positive: flexion, negative: extension">{move || flexion_name.get()}</span>
            <span class="live-label">"Deviation"</span>
            <span class="live-angle live-deviation" data-testid="live-deviation"
                class:provisional=move || deviation.get().is_none()
                data-deviation-deg=move || latest().map(|a| format!("{:.2}", a.deviation_deg)).unwrap_or_default()>
                {move || deviation.get().map_or_else(|| "--".to_owned(), |d| d.value)}
            </span>
            <span class="live-plane" data-testid="live-deviation-name">{move || deviation.get().map(|d| d.name).unwrap_or_default()}</span>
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
                <button type="button" data-testid="this-is-flexion"
                    title="Press with the wrist flexed towards the palm: the sign of the angle is set by it, for the live view and the next trials"
                    hidden=move || !caveats.get().sign_unknown && controller.flexion_reversed.get().is_none()
                    disabled=move || !has_latest.get() || identifying() || lost().is_some() || rec.is_recording_now()
                    on:click=move |_| set_sign_message.set(Some(match controller.this_is_flexion() {
                        Ok(_) => "Flexion set: it reads positive now. Where zero lies is still not known (Zero here sets it).".to_owned(),
                        Err(why) => why,
                    }))>"This is flexion"</button>
                <span class="muted" role="status" data-testid="live-sign-message">{move || sign_message.get().unwrap_or_default()}</span>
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
            <p class="live-peaks">
                <span data-testid="live-peaks"
                    data-max-flexion-deg=move || peaks.get().max_flexion_deg().map(|v| format!("{v:.2}")).unwrap_or_default()
                    data-max-extension-deg=move || peaks.get().max_extension_deg().map(|v| format!("{v:.2}")).unwrap_or_default()>
                    {move || peaks_text.get()}
                </span>
                " "
                <button type="button" class="small" data-testid="peaks-reset" on:click=move |_| controller.reset_peaks()>"Reset peaks"</button>
                " "
                <button type="button" class="small" data-testid="live-fullscreen" on:click=full_screen title="Show the readout on the whole screen (Escape to leave)">"Full screen"</button>
            </p>
        </div>
    }
}

/// The peak hold in words: the most flexed and extended, and deviation's
/// extremes named for `side` (unnamed without one, absent for a hinge).
fn describe_peaks(peaks: PeakHold, model: JointModel, side: Option<WristSide>) -> String {
    let (Some(flexion), Some(extension)) = (peaks.max_flexion_deg(), peaks.max_extension_deg())
    else {
        return "Peak hold: no angle yet".into();
    };
    let mut text = format!("Peak hold: flexion {flexion:.1}°, extension {extension:.1}°");
    match (peaks.deviation_deg, side) {
        _ if model == JointModel::Hinge => {}
        (Some((lo, hi)), Some(side)) => {
            let named = DeviationRange {
                max_positive_deg: hi.max(0.0),
                max_negative_deg: (-lo).max(0.0),
                range_deg: hi - lo,
            }
            .named(side);
            text.push_str(&format!(
                ", radial {:.1}°, ulnar {:.1}°",
                named.radial_deg, named.ulnar_deg
            ));
        }
        (Some((lo, hi)), None) => {
            text.push_str(&format!(", deviation {hi:+.1}° / {lo:+.1}°"));
        }
        (None, _) => {}
    }
    text
}

/// The live deviation as the page shows it.
#[derive(Clone, Debug, PartialEq)]
struct LiveDeviation {
    /// The number (or "not measured").
    value: String,
    /// `radial`, `ulnar`, or what is missing to name it.
    name: String,
}

/// A signed deviation, deg, named for `side` under the joint `model`.
fn live_deviation(deviation_deg: f64, model: JointModel, side: Option<WristSide>) -> LiveDeviation {
    if model == JointModel::Hinge || !deviation_deg.is_finite() {
        return LiveDeviation {
            value: "not measured".into(),
            name: "hinge: flexion only".into(),
        };
    }
    match side {
        Some(side) => {
            let (name, size) = side.name_deviation(deviation_deg);
            LiveDeviation {
                value: format!("{size:.1}°"),
                name: name.into(),
            }
        }
        None => LiveDeviation {
            value: format!("{deviation_deg:+.1}°"),
            name: "choose the wrist to name it radial or ulnar".into(),
        },
    }
}

/// `text` with its first letter in capitals.
fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
}

/// The latest angle's quality in words: the confidence, and what lowers
/// it; "settling" while it is under what the caveats allow (`cap`: an
/// unknown zero or sign holds it at 70 % for good, which is no settling).
fn describe_quality(q: jointlab_fusion::Quality, cap: f64) -> String {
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
    let settling = if q.confidence < 0.8_f64.min(cap) - 1e-9 {
        ", settling"
    } else {
        ""
    };
    let mut text = format!("Confidence {:.0} %{settling}", q.confidence * 100.0);
    if !notes.is_empty() {
        text.push_str(" · ");
        text.push_str(&notes.join(", "));
    }
    text
}
