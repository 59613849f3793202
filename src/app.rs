//! The app shell: header, navigation, and the current page.

use crate::components::{
    nav, AboutPanel, BackupReminder, NavBar, Page, RecordingBanner, UpdateBanner,
};
use crate::live::controller::LiveController;
use crate::pages::{
    calibrate::CalibratePage, live::LivePage, patients::PatientsPage, settings::SettingsPage,
    trials::TrialsPage,
};
use crate::study::{RecordingController, StudyState};
use leptos::prelude::*;

#[component]
pub fn App() -> impl IntoView {
    // The store, the recording and the live connection live as long as the
    // app, whichever page is shown.
    let study = StudyState::start();
    let recording = RecordingController::new(study);
    recording.watch_other_tabs();
    provide_context(study);
    provide_context(recording);
    provide_context(LiveController::start(recording));
    let (page, set_page) = signal(nav::first_page());
    nav::follow_addresses(page, set_page);
    // Pages may send the user elsewhere (a patient's trials, say).
    provide_context(set_page);
    view! {
        <header class="app-header">
            <h1 data-testid="app-title">"JointLab"</h1>
            <NavBar page set_page />
        </header>
        <UpdateBanner />
        <RecordingBanner />
        <BackupReminder set_page />
        <main class="app-main">
            {move || match page.get() {
                Page::Patients => view! { <PatientsPage /> }.into_any(),
                Page::Live => view! { <LivePage /> }.into_any(),
                Page::Trials => view! { <TrialsPage /> }.into_any(),
                Page::Calibrate => view! { <CalibratePage /> }.into_any(),
                Page::Settings => view! { <SettingsPage /> }.into_any(),
                Page::About => view! { <AboutPanel /> }.into_any(),
            }}
        </main>
    }
}
