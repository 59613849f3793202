//! The report's header: trial, patient, when, how long, and the wrist
//! measured (editable once the trial is stored; printed as words).

use super::super::SideSelect;
use crate::study::{local_time, StudyState};
use jointlab_study::{Trial, WristSide};
use leptos::prelude::*;

/// `text` with its first letter in capitals.
fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
}

/// The header of `trial`; `side` is the wrist as stored (a change is
/// saved here, and kept only once saved).
#[component]
pub(super) fn ReportHeader(trial: Trial, side: RwSignal<Option<WristSide>>) -> impl IntoView {
    let study = expect_context::<StudyState>();
    let patient_code = study
        .patient_untracked(trial.patient_id)
        .map(|p| p.code)
        .unwrap_or_default();
    let (message, set_message) = signal(None::<String>);
    let trial_id = trial.id.unwrap_or(0);
    let choose_side = move |chosen: Option<WristSide>| {
        leptos::task::spawn_local(async move {
            match study.set_trial_side(trial_id, chosen).await {
                Ok(saved) => {
                    side.set(saved.side);
                    set_message.set(Some("Side saved.".into()));
                }
                Err(e) => {
                    side.set(side.get_untracked());
                    set_message.set(Some(format!("The side was not changed: {e}")));
                }
            }
        });
    };
    let recording = trial.status == jointlab_study::TrialStatus::Recording;
    view! {
        <header class="report-header">
            <h3>{format!("Trial {} · {}", trial_id, trial.trial_type)}</h3>
            <p>
                "Patient " <strong data-testid="report-patient">{patient_code}</strong>
                {format!(" · recorded {} · {:.1} s · {} samples", local_time(trial.started_epoch_ms), trial.duration_s, trial.samples)}
            </p>
            <p>
                <span class="print-only" data-testid="report-side">{move || side.get().map_or_else(|| "Wrist not recorded".to_owned(), |s| format!("{} wrist", capitalised(s.label())))}</span>
                <span class="no-print"><SideSelect testid="trial-side" value=side on_choose=choose_side disabled=recording /></span>
                " "<span class="muted no-print" role="status" data-testid="trial-side-message">{move || message.get().unwrap_or_default()}</span>
            </p>
        </header>
    }
}
