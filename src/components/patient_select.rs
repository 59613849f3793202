//! The patient chooser the Live and Trials pages share: study codes only
//! (names stay hidden), bound to the selected patient.

use crate::study::StudyState;
use leptos::prelude::*;

#[component]
pub fn PatientSelect(
    #[prop(into)] testid: String,
    #[prop(into, optional)] disabled: Signal<bool>,
) -> impl IntoView {
    let study = expect_context::<StudyState>();
    view! {
        <label>
            "Patient "
            <select data-testid=testid disabled=disabled on:change=move |e| study.select(event_target_value(&e).parse().ok())>
                <option value="" selected=move || study.selected.get().is_none()>"(choose)"</option>
                {move || study.patients.get().into_iter().map(|p| {
                    let id = p.id.unwrap_or(0);
                    view! { <option value=id.to_string() selected=move || study.selected.get() == Some(id)>{p.code.clone()}</option> }
                }).collect_view()}
            </select>
        </label>
    }
}
