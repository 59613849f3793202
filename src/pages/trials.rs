//! The Trials page: a patient's trials, their exports (one by one, or all
//! as a summary CSV, a workbook or a zip), imports, and the storage used.

use crate::components::{PatientSelect, TrialCompare, TrialList, TrialView, VisitReport};
use crate::study::StudyState;
use jointlab_study::assemble::Disclosure;
use leptos::prelude::*;

fn megabytes(bytes: f64) -> String {
    format!("{:.1} MB", bytes / 1_000_000.0)
}

#[component]
pub fn TrialsPage() -> impl IntoView {
    let study = expect_context::<StudyState>();
    let (disclosure, set_disclosure) = signal(Disclosure::default());
    let (report_open, set_report_open) = signal(false);
    // Fresh from the store each time the page opens (another tab may have written).
    leptos::task::spawn_local(async move { study.reload_trials().await });
    let patient = move || study.patient();
    let on_files = move |e: leptos::ev::Event| {
        let Some(patient_id) = study.selected.get_untracked() else {
            return;
        };
        study.import_files(Some(patient_id), crate::study::imports::take_files(&e));
    };
    view! {
        <section class="panel" data-testid="page-trials">
            <h2>"Trials"</h2>
            <div class="toolbar">
                <PatientSelect testid="trials-patient" value=study.selected on_choose=move |id| study.select(id) />
                <label class="inline">
                    <input type="checkbox" data-testid="export-identifying" on:change=move |e| set_disclosure.set(Disclosure { identifying: event_target_checked(&e) }) />
                    " Include names and dates in exports"
                </label>
            </div>
            <Show when=move || patient().is_some() fallback=|| view! { <p class="muted">"Choose a patient, or create one on the Patients page."</p> }>
                <div class="toolbar">
                    <button type="button" data-testid="export-summary" on:click=move |_| if let Some(id) = study.selected.get_untracked() { study.export_summary(id, disclosure.get_untracked()) }>"Summary CSV"</button>
                    <button type="button" data-testid="export-xlsx" on:click=move |_| if let Some(id) = study.selected.get_untracked() { study.export_workbook(id, disclosure.get_untracked()) }>"Excel workbook"</button>
                    <button type="button" data-testid="export-zip" on:click=move |_| if let Some(id) = study.selected.get_untracked() { study.export_bundle(id, disclosure.get_untracked()) }>"Zip of all trials"</button>
                    <button type="button" data-testid="visit-report-open" on:click=move |_| { study.open_trial.set(None); set_report_open.update(|o| *o = !*o) }>
                        {move || if report_open.get() { "Close the visit report" } else { "Visit report" }}
                    </button>
                    <label class="file-button">
                        "Import recordings "
                        <input type="file" accept=".csv,.txt,.gz,.zip,text/csv,text/plain" multiple data-testid="import-file" on:change=on_files />
                    </label>
                    {move || study.import_progress.get().map(|(name, fraction)| view! {
                        <span class="inline" role="status" data-testid="import-progress">
                            {format!("Importing {name}: {:.0} % ", fraction * 100.0)}
                            <progress max="1" value=fraction.to_string() aria-label=format!("Importing {name}")></progress>
                        </span>
                    })}
                </div>
                <Show when=move || report_open.get() && study.open_trial.with(Option::is_none)>
                    <VisitReport />
                </Show>
                {move || study.open_trial.get().map(|t| view! {
                    <div class="toolbar no-print"><button type="button" data-testid="trial-view-close" on:click=move |_| study.open_trial.set(None)>"Close the trial view"</button></div>
                    <TrialView trial=t />
                })}
                {move || {
                    let ids = study.compare.get();
                    (ids.len() >= 2).then(|| {
                        let trials: Vec<_> = study.trials.get_untracked().into_iter().filter(|t| t.id.is_some_and(|id| ids.contains(&id))).collect();
                        view! { <TrialCompare trials /> }
                    })
                }}
                <TrialList disclosure />
            </Show>
            <p class="message" role="status" data-testid="trials-message">{move || study.message.get().unwrap_or_default()}</p>
            <p class="muted" data-testid="storage-usage">
                {move || study.storage.get().map(|s| format!(
                    "Stored on this device: {} of {} available{}.",
                    megabytes(s.usage_bytes),
                    megabytes(s.quota_bytes),
                    if s.persisted { ", kept even when space runs low" } else { "; the browser may clear it when space runs low" },
                )).unwrap_or_default()}
            </p>
        </section>
    }
}
