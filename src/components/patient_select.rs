//! The patient chooser the Live and Trials pages share: study codes only
//! (names stay hidden). It shows `value` and reports a choice through
//! `on_choose`; it never chooses by itself ("(choose)" until someone does).

use crate::study::StudyState;
use leptos::prelude::*;

#[component]
pub fn PatientSelect(
    #[prop(into)] testid: String,
    /// The patient shown as chosen.
    #[prop(into)]
    value: Signal<Option<u32>>,
    /// Called with the patient picked (`None`: "(choose)").
    #[prop(into)]
    on_choose: Callback<Option<u32>>,
    #[prop(into, optional)] disabled: Signal<bool>,
) -> impl IntoView {
    let study = expect_context::<StudyState>();
    view! {
        <label>
            "Patient "
            <select data-testid=testid disabled=disabled on:change=move |e| on_choose.run(event_target_value(&e).parse().ok())>
                <option value="" selected=move || value.get().is_none()>"(choose)"</option>
                {move || study.patients.get().into_iter().map(|p| {
                    let id = p.id.unwrap_or(0);
                    view! { <option value=id.to_string() selected=move || value.get() == Some(id)>{p.code.clone()}</option> }
                }).collect_view()}
            </select>
        </label>
    }
}
