//! The Settings page: the serial baud rate (the thesis's dongle: 115200)
//! and the study's trial types.

use crate::components::TrialTypesEditor;
use crate::live::controller::LiveController;
use leptos::prelude::*;

/// Baud rates a USB-serial dongle commonly uses.
const BAUD_RATES: [u32; 6] = [9_600, 38_400, 57_600, 115_200, 230_400, 500_000];

#[component]
pub fn SettingsPage() -> impl IntoView {
    let controller = expect_context::<LiveController>();
    view! {
        <section class="panel" data-testid="page-settings">
            <h2>"Settings"</h2>
            <label for="baud">"Receiver baud rate "</label>
            <select id="baud" data-testid="baud" on:change=move |e| {
                if let Ok(baud) = event_target_value(&e).parse() {
                    controller.baud.set(baud);
                }
            }>
                {BAUD_RATES
                    .into_iter()
                    .map(|b| view! { <option value=b.to_string() selected=move || controller.baud.get() == b>{b.to_string()}</option> })
                    .collect_view()}
            </select>
            <p class="muted">"Applies the next time the receiver is connected."</p>
            <TrialTypesEditor />
        </section>
    }
}
