//! The study's trial types, editable: a name and the default hand and
//! forearm sensors for each. Saved only when the whole list is valid.

use crate::study::StudyState;
use jointlab_study::TrialType;
use leptos::prelude::*;

#[component]
pub fn TrialTypesEditor() -> impl IntoView {
    let study = expect_context::<StudyState>();
    // A working copy; the stored list changes only on save.
    let draft = RwSignal::new(Vec::<TrialType>::new());
    let (error, set_error) = signal(None::<String>);
    Effect::new(move |_| {
        let types = study
            .studies
            .with(|s| s.first().map(|s| s.trial_types.clone()).unwrap_or_default());
        draft.set(types);
    });
    let optional = |s: String| Some(s.trim().to_string()).filter(|s| !s.is_empty());
    let save = move |_| {
        let Some(mut current) = study.studies.get_untracked().into_iter().next() else {
            return;
        };
        current.trial_types = draft.get_untracked();
        if let Err(e) = current.validate() {
            set_error.set(Some(e));
            return;
        }
        leptos::task::spawn_local(async move {
            let Some(store) = study.store() else { return };
            match store.save_study(&current).await {
                Ok(_) => {
                    set_error.set(None);
                    study.message.set(Some("Trial types saved.".into()));
                    study.reload().await;
                }
                Err(e) => set_error.set(Some(e.to_string())),
            }
        });
    };
    view! {
        <section aria-label="Trial types" data-testid="trial-types">
            <h3>"Trial types"</h3>
            <table class="trial-list">
                <thead><tr><th scope="col">"Name"</th><th scope="col">"Hand sensor"</th><th scope="col">"Forearm sensor"</th><th scope="col">"Remove"</th></tr></thead>
                <tbody>
                    {move || (0..draft.with(Vec::len)).map(|k| {
                        let get = move |f: fn(&TrialType) -> String| draft.with(|d| d.get(k).map(f).unwrap_or_default());
                        view! {
                            <tr>
                                <td><input type="text" aria-label=format!("Trial type {} name", k + 1) data-testid="trial-type-name" prop:value=move || get(|t| t.name.clone())
                                    on:change=move |e| draft.update(|d| d[k].name = event_target_value(&e).trim().to_string()) /></td>
                                <td><input type="text" size="3" aria-label=format!("Trial type {} hand sensor", k + 1) prop:value=move || get(|t| t.hand.clone().unwrap_or_default())
                                    on:change=move |e| draft.update(|d| d[k].hand = optional(event_target_value(&e))) /></td>
                                <td><input type="text" size="3" aria-label=format!("Trial type {} forearm sensor", k + 1) prop:value=move || get(|t| t.forearm.clone().unwrap_or_default())
                                    on:change=move |e| draft.update(|d| d[k].forearm = optional(event_target_value(&e))) /></td>
                                <td><button type="button" on:click=move |_| draft.update(|d| { d.remove(k); })>"Remove"</button></td>
                            </tr>
                        }
                    }).collect_view()}
                </tbody>
            </table>
            <div class="toolbar">
                <button type="button" data-testid="trial-type-add" on:click=move |_| draft.update(|d| d.push(TrialType { name: format!("Trial type {}", d.len() + 1), hand: Some("11".into()), forearm: Some("12".into()) }))>"Add a trial type"</button>
                <button type="button" data-testid="trial-types-save" on:click=save>"Save trial types"</button>
            </div>
            <p class="error" role="alert" data-testid="trial-types-error">{move || error.get().unwrap_or_default()}</p>
        </section>
    }
}
