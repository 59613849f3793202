//! The Live page (a placeholder until its issue lands).

use leptos::prelude::*;

#[component]
pub fn LivePage() -> impl IntoView {
    view! {
        <section class="panel" data-testid="page-live">
            <h2>"Live"</h2>
            <p>"Connect the receiver dongle or start the demo to see the sensors and the wrist angle."</p>
        </section>
    }
}
