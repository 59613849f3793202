//! The Settings page: the serial baud rate (the thesis's dongle: 115200),
//! the printed report's clinic and clinician, the study's trial types,
//! backup and restore, and deleting everything.

use crate::components::TrialTypesEditor;
use crate::live::controller::LiveController;
use leptos::prelude::*;

use crate::live::serial::BAUD_RATES;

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
                    crate::store::settings::set_baud(baud);
                }
            }>
                {BAUD_RATES
                    .into_iter()
                    .map(|b| view! { <option value=b.to_string() selected=move || controller.baud.get() == b>{b.to_string()}</option> })
                    .collect_view()}
            </select>
            <p class="muted">"Kept on this device; applies the next time a receiver is chosen (the project's own receiver: 500000). A receiver reopened on page load uses the rate it last opened at."</p>
            <ReportHeaderForm />
            <TrialTypesEditor />
            <crate::components::BackupPanel />
            <DeleteEverything />
        </section>
    }
}

/// The clinic and clinician the printed visit report names.
#[component]
fn ReportHeaderForm() -> impl IntoView {
    use crate::store::settings::{report_header, set_report_header, ReportHeader};
    let saved = report_header();
    let (clinic, set_clinic) = signal(saved.clinic);
    let (clinician, set_clinician) = signal(saved.clinician);
    let (message, set_message) = signal(None::<&'static str>);
    let save = move |_| {
        set_report_header(&ReportHeader {
            clinic: clinic.get_untracked(),
            clinician: clinician.get_untracked(),
        });
        set_message.set(Some("Saved on this device."));
    };
    view! {
        <section aria-label="Report header">
            <h3>"Printed report"</h3>
            <p>
                <label>"Clinic " <input type="text" data-testid="settings-clinic" maxlength="120" prop:value=clinic on:input=move |e| set_clinic.set(event_target_value(&e)) /></label>
                " "
                <label>"Clinician " <input type="text" data-testid="settings-clinician" maxlength="120" prop:value=clinician on:input=move |e| set_clinician.set(event_target_value(&e)) /></label>
                " "
                <button type="button" data-testid="settings-report-save" on:click=save>"Save"</button>
                " "<span class="muted" role="status" data-testid="settings-report-message">{move || message.get().unwrap_or_default()}</span>
            </p>
            <p class="muted">"Printed at the top of the visit report only; kept on this device and in no export."</p>
        </section>
    }
}

/// Deletes all data on this device, after a confirmation.
#[component]
fn DeleteEverything() -> impl IntoView {
    let study = expect_context::<crate::study::StudyState>();
    let rec = expect_context::<crate::study::RecordingController>();
    let (confirming, set_confirming) = signal(false);
    // Nothing is deleted while a trial is being recorded, here or in another tab.
    let recording = move || rec.is_recording_now() || rec.recording_elsewhere.get().is_some();
    view! {
        <section aria-label="Delete all data">
            <h3>"Data on this device"</h3>
            <p class="muted">"Patients, trials, calibrations and trial types are kept only in this browser (see Privacy under About)."</p>
            <Show when=move || confirming.get() fallback=move || view! {
                <button type="button" class="danger" data-testid="delete-all" disabled=recording on:click=move |_| set_confirming.set(true)>"Delete everything on this device"</button>
                <Show when=recording><span class="muted">" A trial is being recorded: stop it first."</span></Show>
            }>
                <p role="alert">"Delete every patient, trial and calibration on this device? This cannot be undone; export first what you need."</p>
                <button type="button" class="danger" data-testid="delete-all-confirm" disabled=recording on:click=move |_| if !recording() { study.delete_everything() }>"Yes, delete everything"</button>
                <button type="button" on:click=move |_| set_confirming.set(false)>"Keep my data"</button>
            </Show>
        </section>
    }
}
