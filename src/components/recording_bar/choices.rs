//! The next trial's choices: its trial type and its countdown.

use jointlab_study::trial_protocol::TrialProtocol;
use leptos::prelude::*;

/// The study's trial types; the chosen one in `trial_type`.
#[component]
pub(super) fn TrialTypeSelect(
    trial_type: RwSignal<String>,
    names: Signal<Vec<String>>,
    #[prop(into)] disabled: Signal<bool>,
) -> impl IntoView {
    view! {
        <label>
            "Trial type "
            <select data-testid="record-type" disabled=disabled on:change=move |e| trial_type.set(event_target_value(&e))>
                {move || names.get().into_iter().map(|t| {
                    let value = t.clone();
                    view! { <option value=value.clone() selected=move || trial_type.get() == value>{t}</option> }
                }).collect_view()}
            </select>
        </label>
    }
}

/// The countdown choices, s: none, 3, 5, 10 and the trial type's own.
fn countdown_choices(own_s: f64) -> Vec<f64> {
    let mut choices = vec![0.0, 3.0, 5.0, 10.0];
    if !choices.contains(&own_s) {
        choices.push(own_s);
        choices.sort_by(f64::total_cmp);
    }
    choices
}

/// The countdown before recording starts, s, in `countdown_s`.
#[component]
pub(super) fn CountdownSelect(
    countdown_s: RwSignal<f64>,
    protocol: Memo<TrialProtocol>,
    #[prop(into)] disabled: Signal<bool>,
) -> impl IntoView {
    view! {
        <label>
            "Countdown "
            <select data-testid="record-countdown" disabled=disabled on:change=move |e| countdown_s.set(event_target_value(&e).parse().unwrap_or(0.0))>
                {move || countdown_choices(f64::from(protocol.with(|p| p.countdown_s))).into_iter().map(|s| view! {
                    <option value=s.to_string() selected=move || countdown_s.get() == s>{if s == 0.0 { "none".to_string() } else { format!("{s} s") }}</option>
                }).collect_view()}
            </select>
        </label>
    }
}
