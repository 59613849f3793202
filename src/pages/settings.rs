//! The Settings page (a placeholder until its issue lands).

use leptos::prelude::*;

#[component]
pub fn SettingsPage() -> impl IntoView {
    view! {
        <section class="panel" data-testid="page-settings">
            <h2>"Settings"</h2>
            <p>"Serial port and display settings will be here."</p>
        </section>
    }
}
