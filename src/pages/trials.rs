//! The Trials page (a placeholder until its issue lands).

use leptos::prelude::*;

#[component]
pub fn TrialsPage() -> impl IntoView {
    view! {
        <section class="panel" data-testid="page-trials">
            <h2>"Trials"</h2>
            <p>"Recorded trials will be listed here."</p>
        </section>
    }
}
