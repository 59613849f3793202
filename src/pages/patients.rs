//! The Patients page: the study's patients by code, searched and sorted
//! (code, last visit, trial count) with each one's trials and last visit,
//! a form for a new one,
//! identifying details only on request, and delete with confirmation.

use crate::components::{Page, PatientForm};
use crate::study::{local_date, RecordingController, StudyState};
use jointlab_study::roster::{self, SortBy};
use leptos::prelude::*;

#[component]
pub fn PatientsPage() -> impl IntoView {
    let study = expect_context::<StudyState>();
    let rec = expect_context::<RecordingController>();
    let set_page = expect_context::<WriteSignal<Page>>();
    let (adding, set_adding) = signal(false);
    let (confirm_delete, set_confirm_delete) = signal(None::<u32>);
    let (editing, set_editing) = signal(None::<jointlab_study::Patient>);
    let show = study.show_identifying;
    let (query, set_query) = signal(String::new());
    let (sort, set_sort) = signal(SortBy::default());
    let rows = Memo::new(move |_| {
        study.patients.with(|patients| {
            study
                .activity
                .with(|a| roster::list(patients, a, &query.get(), show.get(), sort.get()))
        })
    });
    view! {
        <section class="panel" data-testid="page-patients">
            <h2>"Patients"</h2>
            <div class="toolbar">
                <button type="button" data-testid="patient-new" on:click=move |_| set_adding.set(true)>"New patient"</button>
                <label class="inline">"Import a collaborator's bundle (.zip) "
                    <input type="file" accept=".zip,application/zip" multiple data-testid="bundle-import" on:change=move |e| study.import_files(None, crate::study::imports::take_files(&e)) />
                </label>
                <label class="inline">
                    <input type="checkbox" data-testid="show-identifying" prop:checked=show on:change=move |e| show.set(event_target_checked(&e)) />
                    " Show names and dates of birth"
                </label>
            </div>
            <Show when=move || adding.get()>
                <PatientForm on_done=Callback::new(move |_| set_adding.set(false)) />
            </Show>
            {move || editing.get().map(|p| view! {
                <h3>{format!("Edit {}", p.code)}</h3>
                <PatientForm on_done=Callback::new(move |_| set_editing.set(None)) editing=p />
            })}
            <div class="toolbar">
                <label>"Search " <input type="search" data-testid="patient-search" placeholder="code" prop:value=query on:input=move |e| set_query.set(event_target_value(&e)) /></label>
                <label>"Sort by "
                    <select data-testid="patient-sort" on:change=move |e| set_sort.set(SortBy::from_label(&event_target_value(&e)).unwrap_or_default())>
                        {SortBy::ALL.into_iter().map(|s| view! { <option value=s.label() selected=move || sort.get() == s>{s.label()}</option> }).collect_view()}
                    </select>
                </label>
            </div>
            <p class="message" role="status" data-testid="study-message">{move || study.message.get().unwrap_or_default()}</p>
            <ul class="patient-list" data-testid="patient-list">
                <For each=move || rows.get() key=|(p, a)| (p.id, p.code.clone(), p.name.clone(), a.trials, a.last_visit_epoch_ms.map(f64::to_bits)) let:row>
                    {
                        let (patient, activity) = row;
                        let id = patient.id.unwrap_or(0);
                        let visits = match activity.last_visit_epoch_ms {
                            Some(at) => format!("{} trial{} · last visit {}", activity.trials, if activity.trials == 1 { "" } else { "s" }, local_date(at)),
                            None => "no trials yet".to_string(),
                        };
                        let to_edit = patient.clone();
                        let details = format!(
                            "{}{}{}",
                            patient.name.clone().unwrap_or_default(),
                            patient.birth_date.as_ref().map(|d| format!(", born {d}")).unwrap_or_default(),
                            patient.side.map(|s| format!(", affected side: {}", s.label())).unwrap_or_default(),
                        );
                        view! {
                            <li data-testid="patient-item" aria-current=move || (study.selected.get() == Some(id)).then_some("true")>
                                <button type="button" class="link" data-testid="patient-open" on:click=move |_| {
                                    study.select(Some(id));
                                    set_page.set(Page::Trials);
                                }>
                                    <span data-testid="patient-code-text">{patient.code.clone()}</span>
                                </button>
                                <span class="muted" data-testid="patient-activity" data-trials=activity.trials.to_string()>{visits}</span>
                                <span class="muted" data-testid="patient-details" hidden=move || !show.get()>{details.clone()}</span>
                                <button type="button" data-testid="patient-edit" on:click=move |_| set_editing.set(Some(to_edit.clone()))>"Edit"</button>
                                <Show
                                    when=move || confirm_delete.get() == Some(id)
                                    fallback=move || view! { <button type="button" class="danger" data-testid="patient-delete" disabled=move || rec.recording_patient.get() == Some(id) title=move || (rec.recording_patient.get() == Some(id)).then_some("A trial of this patient is being recorded") on:click=move |_| set_confirm_delete.set(Some(id))>"Delete"</button> }
                                >
                                    <span role="alert">"Delete this patient and all their trials? "</span>
                                    <button type="button" data-testid="patient-delete-confirm" on:click=move |_| { study.delete_patient(id); set_confirm_delete.set(None); }>"Yes, delete"</button>
                                    <button type="button" on:click=move |_| set_confirm_delete.set(None)>"Keep"</button>
                                </Show>
                            </li>
                        }
                    }
                </For>
            </ul>
            <Show when=move || !study.patients.with(Vec::is_empty) && rows.with(Vec::is_empty)>
                <p class="muted" data-testid="patient-search-empty">"No patient matches the search."</p>
            </Show>
            <Show when=move || study.is_ready() && study.patients.with(Vec::is_empty)>
                <p class="muted">"No patient yet: add one with New patient."</p>
            </Show>
        </section>
    }
}
