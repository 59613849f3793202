//! "Back up": shown on every page when this browser's last backup (or,
//! before any, its first patient) is older than the days set in Settings.
//! A browser wiped, replaced or shared loses what only it holds.

use crate::components::Page;
use crate::store::settings;
use crate::study::StudyState;
use leptos::prelude::*;

const DAY_MS: f64 = 86_400_000.0;

#[component]
pub fn BackupReminder(set_page: WriteSignal<Page>) -> impl IntoView {
    let study = expect_context::<StudyState>();
    let (last, set_last) = signal(settings::last_backup_epoch_ms());
    let (days, set_days) = signal(settings::backup_remind_days());
    // A backup written or the interval changed (in this tab): look again.
    let listener = window_event_listener_untyped(settings::BACKUP_CHANGED, move |_| {
        set_last.set(settings::last_backup_epoch_ms());
        set_days.set(settings::backup_remind_days());
    });
    on_cleanup(move || listener.remove());
    // Days are counted from the last backup, or, before the first, from
    // the first patient's creation: a new clinic is not nagged on day one.
    let due = move || {
        let days = days.get();
        let first_patient = study
            .patients
            .with(|p| p.iter().map(|p| p.created_epoch_ms).reduce(f64::min))?;
        let since = last.get().unwrap_or(first_patient);
        let age = ((crate::study::epoch_ms() - since) / DAY_MS).floor();
        if days == 0 || age < days as f64 {
            return None;
        }
        Some(match last.get() {
            None => format!("Nothing in this browser has been backed up, and its first patient is {age} days old."),
            Some(_) => format!("The last backup of this browser is {age} days old."),
        })
    };
    view! {
        {move || due().map(|text| view! {
            <div class="update-banner" role="status" data-testid="backup-reminder">
                {text}" "
                <button type="button" data-testid="backup-reminder-open" on:click=move |_| set_page.set(Page::Settings)>"Back up in Settings"</button>
            </div>
        })}
    }
}
