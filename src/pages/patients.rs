//! The Patients page (a placeholder until its issue lands).

use leptos::prelude::*;

#[component]
pub fn PatientsPage() -> impl IntoView {
    view! {
        <section class="panel" data-testid="page-patients">
            <h2>"Patients"</h2>
            <p>"Patients and their study codes will be listed here."</p>
        </section>
    }
}
