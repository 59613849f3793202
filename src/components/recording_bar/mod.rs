//! The recording bar on the Live page: patient, the wrist measured, trial type, countdown,
//! `record` / `stop` (focus goes to Stop after Record; Escape calls a
//! countdown off), the trial timer, markers (buttons, or the keys M for a
//! repetition and T for the tap) and notes.

mod choices;
mod markers;

use super::{PatientSelect, SideSelect};
use crate::live::controller::{LiveController, Source};
use crate::study::recording::TrialRequest;
use crate::study::{RecordingController, RecordingState, StudyState};
use choices::{CountdownSelect, TrialTypeSelect};
use leptos::prelude::*;
use markers::{use_marker_keys, MarkerBar};

/// `mm:ss` (or `-ss` during the countdown).
pub(super) fn clock(seconds: f64) -> String {
    if seconds < 0.0 {
        return format!("-{:.0}", (-seconds).ceil());
    }
    let s = seconds.floor() as u64;
    format!("{:02}:{:02}", s / 60, s % 60)
}

/// The next trial as the user set it up, or why it cannot start (in words).
fn trial_request(
    study: StudyState,
    rec: RecordingController,
    live: LiveController,
    trial_type: String,
) -> Result<TrialRequest, String> {
    if let Some(id) = rec.recording_elsewhere.get_untracked() {
        return Err(format!(
            "Trial {id} is being recorded in another tab or window: stop it there first."
        ));
    }
    let known = |id: u32| {
        study
            .patients
            .with_untracked(|p| p.iter().any(|p| p.id == Some(id)))
    };
    let patient_id = rec.patient.get_untracked().filter(|&id| known(id)).ok_or(
        "Choose the patient this trial is for first (or create one on the Patients page).",
    )?;
    let source = match live.source.get_untracked() {
        Source::Demo => "demo",
        Source::Serial => "serial",
        Source::None => {
            return Err(
                "Connect the receiver or start the demo first: there is no data to record.".into(),
            )
        }
    };
    let protocol = study.trial_type_protocol(&trial_type);
    // The trial type's default roles when both its sensors are streaming, else the live pair.
    let roles = live.snapshot.with_untracked(|s| {
        study
            .trial_type_roles(&trial_type)
            .filter(|r| s.sensor(r.hand).is_some() && s.sensor(r.forearm).is_some())
            .or(s.roles)
    });
    Ok(TrialRequest {
        patient_id,
        trial_type,
        roles,
        source: source.into(),
        side: rec.side.get_untracked(),
        flexion_reversed: live.flexion_reversed.get_untracked(),
        zero_offset_deg: live.zero_here_deg.get_untracked(),
        protocol,
    })
}

#[component]
pub fn RecordingBar() -> impl IntoView {
    let study = expect_context::<StudyState>();
    let rec = expect_context::<RecordingController>();
    let live = expect_context::<LiveController>();
    // Kept by the controller, so they survive a visit to another page.
    let trial_type = rec.trial_type;
    let countdown_s = rec.countdown_s;
    let busy = move || rec.state.get() != RecordingState::Idle;

    // The trial type the next trial is of: the chosen one, else the study's first.
    let chosen_type = move || {
        let chosen = trial_type.get_untracked();
        if chosen.is_empty() {
            study
                .trial_types()
                .first()
                .cloned()
                .unwrap_or_else(|| "Trial".into())
        } else {
            chosen
        }
    };
    // A trial type's protocol sets the countdown (the user may change it).
    let protocol = Memo::new(move |_| {
        trial_type.track();
        study.studies.track();
        study.trial_type_protocol(&chosen_type())
    });
    Effect::new(move |_| {
        let seconds = protocol.with(|p| f64::from(p.countdown_s));
        if rec.state.get_untracked() == RecordingState::Idle {
            countdown_s.set(seconds);
        }
    });
    let elsewhere = rec.recording_elsewhere;
    let stop_button = NodeRef::<leptos::html::Button>::new();
    let start = move |_| match trial_request(study, rec, live, chosen_type()) {
        Ok(request) => {
            rec.record(request, countdown_s.get_untracked());
            // The next key press is most likely Stop: focus goes there once
            // the button is enabled (after this render).
            request_animation_frame(move || {
                if let Some(button) = stop_button.get_untracked() {
                    let _ = button.focus();
                }
            });
        }
        Err(why) => rec.message.set(Some(why)),
    };
    use_marker_keys(rec);

    view! {
        <section class="recording-bar" aria-label="Recording">
            <h3>"Record a trial"</h3>
            <Show when=move || elsewhere.get().is_some()>
                <p class="warning" role="alert" data-testid="recording-elsewhere">
                    {move || format!("Trial {} is being recorded in another tab or window of JointLab. Recording is possible in one place at a time.", elsewhere.get().unwrap_or(0))}
                </p>
            </Show>
            <div class="toolbar">
                <PatientSelect testid="record-patient" value=rec.patient on_choose=move |id| rec.choose_patient(id) disabled=Signal::derive(busy) />
                <SideSelect testid="record-side" value=rec.side on_choose=move |side| rec.side.set(side) disabled=Signal::derive(busy) />
                <TrialTypeSelect trial_type=trial_type names=Signal::derive(move || study.trial_types()) disabled=Signal::derive(busy) />
                <CountdownSelect countdown_s=countdown_s protocol=protocol disabled=Signal::derive(busy) />
                <button type="button" class="record" data-testid="record" disabled=move || busy() || elsewhere.get().is_some() on:click=start>"● Record"</button>
                <button type="button" data-testid="stop" node_ref=stop_button disabled=move || !busy() on:click=move |_| rec.stop() title="Stop (Escape during the countdown)">"■ Stop"</button>
                <span class="timer" data-testid="record-timer" aria-live="off">{move || if busy() { clock(rec.elapsed_s.get()) } else { "--:--".into() }}</span>
                <span
                    data-testid="record-samples"
                    data-samples=move || rec.samples.get().to_string()
                    data-stored=move || rec.stored_samples.get().to_string()
                >
                    {move || if busy() { format!("{} samples ({} stored)", rec.samples.get(), rec.stored_samples.get()) } else { String::new() }}
                </span>
            </div>
            <MarkerBar />
            <p class="muted" data-testid="record-protocol" hidden=busy>
                {move || protocol.with(|p| p.summary().map(|s| format!("This trial type's protocol: {s}.")).unwrap_or_default())}
            </p>
            <label class="block">
                "Notes"
                <textarea data-testid="record-notes" rows="2" prop:value=move || rec.notes.get() on:input=move |e| rec.notes.set(event_target_value(&e))></textarea>
            </label>
            <p class="message" data-testid="record-message" role="status" aria-live="polite">{move || rec.message.get().unwrap_or_default()}</p>
        </section>
    }
}
