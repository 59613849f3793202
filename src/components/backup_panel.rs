//! Backup and restore on the Settings page: the whole store to one file
//! (sealed under a passphrase if one is given), restored into an empty
//! browser or merged into a used one with each conflict shown for the user
//! to decide, and the reminder's interval.

use crate::store::settings;
use crate::study::backup::{self as app_backup, Loaded};
use crate::study::{RecordingController, StudyState};
use jointlab_study::backup::Write;
use leptos::prelude::*;
use std::rc::Rc;

#[component]
pub fn BackupPanel() -> impl IntoView {
    view! {
        <section aria-label="Backup and restore">
            <h3>"Backup and restore"</h3>
            <p class="muted">"One file holds every study, patient, trial with its samples, calibration, unit history and setting of this browser. Keep it where the clinic keeps patient records: it holds identities. A passphrase encrypts it (AES-GCM); without the passphrase it cannot be restored."</p>
            <BackupWrite />
            <BackupRestore />
            <ReminderSetting />
        </section>
    }
}

/// A `<progress>` for a fraction while one is running.
#[component]
fn Progress(
    fraction: RwSignal<Option<f64>>,
    testid: &'static str,
    label: &'static str,
) -> impl IntoView {
    view! {
        <Show when=move || fraction.get().is_some()>
            <progress data-testid=testid aria-label=label max="1" prop:value=move || fraction.get().unwrap_or(0.0)></progress>
        </Show>
    }
}

#[component]
fn BackupWrite() -> impl IntoView {
    let study = expect_context::<StudyState>();
    let (passphrase, set_passphrase) = signal(String::new());
    let progress = RwSignal::new(None::<f64>);
    let message = RwSignal::new(None::<String>);
    let start = move |_| {
        let Some(store) = study.store() else { return };
        if progress.get_untracked().is_some() {
            return;
        }
        progress.set(Some(0.0));
        message.set(None);
        leptos::task::spawn_local(async move {
            let written = app_backup::write(&store, &passphrase.get_untracked(), |f| {
                progress.set(Some(f))
            })
            .await;
            progress.set(None);
            message.set(Some(match written {
                Ok(w) => format!(
                    "Backed up {} records to {} ({:.1} MB){}.",
                    w.records,
                    w.name,
                    w.bytes as f64 / 1e6,
                    if passphrase.get_untracked().is_empty() {
                        ", not encrypted"
                    } else {
                        ", encrypted"
                    }
                ),
                Err(e) => format!("Not backed up: {e}"),
            }));
        });
    };
    view! {
        <p>
            <label>"Passphrase (optional) " <input type="password" autocomplete="new-password" data-testid="backup-passphrase" prop:value=passphrase on:input=move |e| set_passphrase.set(event_target_value(&e)) /></label>
            " "
            <button type="button" data-testid="backup-write" disabled=move || progress.get().is_some() on:click=start>"Back up everything"</button>
            " "<Progress fraction=progress testid="backup-progress" label="Backup written" />
            " "<span role="status" data-testid="backup-message">{move || message.get().unwrap_or_default()}</span>
        </p>
    }
}

#[component]
fn BackupRestore() -> impl IntoView {
    let study = expect_context::<StudyState>();
    let rec = expect_context::<RecordingController>();
    let recording = move || rec.is_recording_now() || rec.recording_elsewhere.get().is_some();
    let (passphrase, set_passphrase) = signal(String::new());
    let file = RwSignal::new_local(None::<web_sys::File>);
    let progress = RwSignal::new(None::<f64>);
    let message = RwSignal::new(None::<String>);
    let loaded = RwSignal::new_local(None::<Rc<Loaded>>);
    // Per conflict: true takes the backup's version.
    let take = RwSignal::new(Vec::<bool>::new());

    let apply = move |loaded: Rc<Loaded>, take: Vec<bool>| {
        let Some(store) = study.store() else { return };
        progress.set(Some(0.0));
        leptos::task::spawn_local(async move {
            let plan = &loaded.plan;
            let chosen: Vec<Write> = plan
                .conflicts
                .iter()
                .zip(&take)
                .filter(|(_, t)| **t)
                .map(|(c, _)| c.take_backup.clone())
                .collect();
            let writes: Vec<Write> = plan
                .writes
                .iter()
                .cloned()
                .chain(chosen.iter().cloned())
                .collect();
            let done =
                app_backup::apply(&store, &writes, &loaded.backup, |f| progress.set(Some(f))).await;
            progress.set(None);
            study.reload().await;
            message.set(Some(match done {
                Ok(_) => format!(
                    "Restored: {} new records, {} already here unchanged, {} conflicts ({} taken from the backup, {} kept as they were).",
                    plan.writes.len(),
                    plan.identical,
                    plan.conflicts.len(),
                    chosen.len(),
                    plan.conflicts.len() - chosen.len()
                ),
                Err(e) => format!("The restore stopped: {e}. What was restored before it is kept; restoring the file again adds the rest."),
            }));
        });
    };

    let start = move |_| {
        let (Some(store), Some(f)) = (study.store(), file.get_untracked()) else {
            message.set(Some("Choose a backup file first.".into()));
            return;
        };
        message.set(Some("Reading the backup…".into()));
        loaded.set(None);
        leptos::task::spawn_local(async move {
            match app_backup::load(&f, &passphrase.get_untracked(), &store).await {
                Err(e) => message.set(Some(format!("Nothing was restored. {e}"))),
                Ok(l) => {
                    let l = Rc::new(l);
                    if l.plan.conflicts.is_empty() {
                        message.set(None);
                        apply(l, Vec::new());
                    } else {
                        take.set(vec![false; l.plan.conflicts.len()]);
                        message.set(Some(format!(
                            "{} records differ between this browser and the backup: choose for each, then Apply.",
                            l.plan.conflicts.len()
                        )));
                        loaded.set(Some(l));
                    }
                }
            }
        });
    };

    view! {
        <p>
            <label>"Backup file " <input type="file" accept=format!(".{}", app_backup::EXTENSION) data-testid="restore-file" on:change=move |e| {
                let input: web_sys::HtmlInputElement = event_target(&e);
                file.set(input.files().and_then(|f| f.get(0)));
            } /></label>
            " "
            <label>"Its passphrase " <input type="password" autocomplete="off" data-testid="restore-passphrase" prop:value=passphrase on:input=move |e| set_passphrase.set(event_target_value(&e)) /></label>
            " "
            <button type="button" data-testid="restore-start" disabled=move || recording() || progress.get().is_some() on:click=start>"Restore"</button>
            <Show when=recording><span class="muted">" A trial is being recorded: restore after it."</span></Show>
            " "<Progress fraction=progress testid="restore-progress" label="Backup restored" />
        </p>
        <p role="status" data-testid="restore-message">{move || message.get().unwrap_or_default()}</p>
        {move || loaded.get().map(|l| view! { <ConflictList loaded=l.clone() take on_apply=move |choices| { loaded.set(None); apply(l.clone(), choices) } on_cancel=move || { loaded.set(None); message.set(Some("Nothing was restored.".into())) } /> })}
    }
}

/// Each conflict with its two choices, then Apply or Cancel.
#[component]
fn ConflictList(
    loaded: Rc<Loaded>,
    take: RwSignal<Vec<bool>>,
    on_apply: impl Fn(Vec<bool>) + 'static,
    on_cancel: impl Fn() + 'static,
) -> impl IntoView {
    let rows = loaded
        .plan
        .conflicts
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let name = format!("conflict-{k}");
            let set = move |v: bool| take.update(|t| t[k] = v);
            view! {
                <li data-testid=name.clone()>
                    <strong>{c.what.clone()}</strong>" differs in "{c.fields.join(", ")}": "
                    <label><input type="radio" name=name.clone() data-testid=format!("{name}-keep") checked=move || !take.get()[k] on:change=move |_| set(false) />" keep this browser's"</label>" "
                    <label><input type="radio" name=name.clone() data-testid=format!("{name}-take") checked=move || take.get()[k] on:change=move |_| set(true) />" take the backup's"</label>
                </li>
            }
        })
        .collect_view();
    view! {
        <div data-testid="restore-conflicts">
            <ul>{rows}</ul>
            <button type="button" data-testid="restore-apply" on:click=move |_| on_apply(take.get_untracked())>"Apply"</button>
            " "
            <button type="button" data-testid="restore-cancel" on:click=move |_| on_cancel()>"Cancel"</button>
        </div>
    }
}

#[component]
fn ReminderSetting() -> impl IntoView {
    let days = RwSignal::new(settings::backup_remind_days());
    let last = settings::last_backup_epoch_ms();
    view! {
        <p>
            <label>"Remind me when the last backup is older than "
                <input type="number" min="0" max="365" step="1" data-testid="backup-remind-days" prop:value=move || days.get().to_string() on:change=move |e| {
                    if let Ok(d) = event_target_value(&e).trim().parse::<u32>() {
                        let d = d.min(365);
                        days.set(d);
                        settings::set_backup_remind_days(d);
                    }
                } />
                " days (0: never)."</label>
            " "<span class="muted" data-testid="backup-last">{match last {
                Some(t) => format!("Last backup from this browser: {}.", crate::study::local_date(t)),
                None => "No backup from this browser yet.".into(),
            }}</span>
        </p>
    }
}
