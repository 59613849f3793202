//! The patient form, for a new patient or to edit one: a study code is
//! required; name, date of birth, affected side and notes are optional and
//! stay on this device.

use crate::study::StudyState;
use jointlab_study::{Patient, Side};
use leptos::prelude::*;

#[component]
pub fn PatientForm(
    on_done: Callback<()>,
    #[prop(optional)] editing: Option<Patient>,
) -> impl IntoView {
    let study = expect_context::<StudyState>();
    let start = editing.clone().unwrap_or_else(|| Patient::with_code(""));
    let (code, set_code) = signal(start.code.clone());
    let (name, set_name) = signal(start.name.clone().unwrap_or_default());
    let (birth, set_birth) = signal(start.birth_date.clone().unwrap_or_default());
    let (side, set_side) = signal(
        start
            .side
            .map(|s| s.label().to_string())
            .unwrap_or_default(),
    );
    let (notes, set_notes) = signal(start.notes.clone());
    let current_side = side.get_untracked();
    let (error, set_error) = signal(None::<String>);
    let save = move |e: leptos::ev::SubmitEvent| {
        e.prevent_default();
        let optional = |s: String| Some(s.trim().to_string()).filter(|s| !s.is_empty());
        // An edit keeps the record's id, study and creation time.
        let mut patient = editing.clone().unwrap_or_else(|| Patient::with_code(""));
        patient.code = code.get_untracked().trim().to_string();
        patient.name = optional(name.get_untracked());
        patient.birth_date = optional(birth.get_untracked());
        patient.side = Side::from_label(&side.get_untracked());
        patient.notes = notes.get_untracked();
        if let Err(e) = patient.validate(&study.patients.get_untracked()) {
            set_error.set(Some(e.to_string()));
            return;
        }
        leptos::task::spawn_local(async move {
            match study.save_patient(patient).await {
                Ok(_) => on_done.run(()),
                Err(e) => set_error.set(Some(e)),
            }
        });
    };
    view! {
        <form class="patient-form" data-testid="patient-form" on:submit=save>
            <label>"Study code or pseudonym (required) "
                <input type="text" required data-testid="patient-code" maxlength="40" prop:value=code on:input=move |e| set_code.set(event_target_value(&e)) />
            </label>
            <fieldset>
                <legend>"Optional, kept only on this device"</legend>
                <label>"Name " <input type="text" data-testid="patient-name" autocomplete="off" prop:value=name on:input=move |e| set_name.set(event_target_value(&e)) /></label>
                <label>"Date of birth " <input type="date" data-testid="patient-birth" prop:value=birth on:input=move |e| set_birth.set(event_target_value(&e)) /></label>
                <label>"Affected side "
                    <select data-testid="patient-side" on:change=move |e| set_side.set(event_target_value(&e))>
                        <option value="">"—"</option>
                        {Side::ALL.into_iter().map(|s| view! { <option value=s.label() selected=current_side == s.label()>{s.label()}</option> }).collect_view()}
                    </select>
                </label>
                <label class="block">"Notes " <textarea data-testid="patient-notes" rows="2" prop:value=notes on:input=move |e| set_notes.set(event_target_value(&e))></textarea></label>
            </fieldset>
            <p class="error" role="alert" data-testid="patient-error">{move || error.get().unwrap_or_default()}</p>
            <button type="submit" data-testid="patient-save">"Save patient"</button>
            <button type="button" on:click=move |_| on_done.run(())>"Cancel"</button>
        </form>
    }
}
