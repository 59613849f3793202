//! The Calibrate page: three guided calibrations, each with a diagram, a
//! 3 s countdown and a capture from the live sensors (the choice is fixed
//! while one runs, and Cancel drops it); the result is stored
//! per sensor (six-face) or per pair (table, zero) and goes into the
//! metadata of every trial recorded after it.

mod diagram;
mod phase;
mod stored;

use crate::clock::now_ms;
use crate::live::controller::{LiveController, Source};
use crate::study::{epoch_ms, RecordingController, StudyState};
use diagram::Diagram;
use jointlab_fusion::{Roles, TwoSensorInput};
use jointlab_protocol::recording::{Recording, Row};
use jointlab_protocol::SensorId;
use jointlab_study::guided;
use jointlab_study::{CalibrationKind, CalibrationRecord};
use leptos::prelude::*;
use phase::{capture_s, prompt, Phase, COUNTDOWN_S};
use stored::{describe, StoredCalibrations, UnitHistories};

/// Works out a calibration from captured rows, by the rules of
/// [`jointlab_study::guided`].
fn compute(
    kind: CalibrationKind,
    rows: Vec<Row>,
    roles: Roles,
    sensor: SensorId,
    stored: &[CalibrationRecord],
    flexion_reversed: Option<bool>,
) -> Result<CalibrationRecord, String> {
    let recording = Recording {
        rows,
        ..Recording::default()
    };
    let now = epoch_ms();
    match kind {
        CalibrationKind::SixFace => {
            let one = Roles {
                hand: sensor,
                forearm: sensor,
            };
            let input = TwoSensorInput::from_recording(&recording, one);
            let c = guided::six_face(&input.hand)?;
            Ok(guided::sensor_record(sensor, &c, now))
        }
        CalibrationKind::Table | CalibrationKind::Zero => {
            let (hand, forearm) = (roles.hand, roles.forearm);
            let mut input = TwoSensorInput::from_recording(&recording, roles);
            guided::apply_six_face(stored, &mut input, hand, forearm)?;
            let table = guided::stored_table_offset(stored, hand, forearm);
            // Measured in the sign the live view shows (the user's "this is flexion").
            let offset = guided::pair_offset(kind, &input, table, flexion_reversed)?;
            Ok(guided::pair_record(kind, hand, forearm, offset, now))
        }
    }
}

#[component]
pub fn CalibratePage() -> impl IntoView {
    let study = expect_context::<StudyState>();
    let rec = expect_context::<RecordingController>();
    let live = expect_context::<LiveController>();
    let (kind, set_kind) = signal(CalibrationKind::Table);
    let (sensor, set_sensor) = signal(None::<SensorId>);
    let (phase, set_phase) = signal(Phase::Idle);
    let (clock_ms, set_clock_ms) = signal(0.0_f64);
    let (result, set_result) = signal(None::<String>);
    let sensors = move || {
        live.snapshot
            .with(|s| s.sensors.iter().map(|v| v.id).collect::<Vec<_>>())
    };

    let finish = move || {
        let rows = rec.take_capture();
        set_phase.set(Phase::Idle);
        let roles = live.snapshot.with_untracked(|s| s.roles);
        let chosen = sensor.get_untracked().or_else(|| roles.map(|r| r.hand));
        let (Some(roles), Some(chosen)) = (
            roles.or(chosen.map(|c| Roles {
                hand: c,
                forearm: c,
            })),
            chosen,
        ) else {
            set_result.set(Some(
                "No sensor was streaming: connect the receiver or start the demo.".into(),
            ));
            return;
        };
        let stored = study.calibrations.get_untracked();
        match compute(
            kind.get_untracked(),
            rows,
            roles,
            chosen,
            &stored,
            live.flexion_reversed.get_untracked(),
        ) {
            Ok(record) => {
                let text = format!(
                    "Saved: {} calibration, {}.",
                    record.kind.label(),
                    describe(&record)
                );
                leptos::task::spawn_local(async move {
                    let Some(store) = study.store() else { return };
                    match store.save_calibration(&record).await {
                        Ok(()) => set_result.set(Some(text)),
                        Err(e) => set_result.set(Some(e.to_string())),
                    }
                    study.reload().await;
                });
            }
            Err(e) => set_result.set(Some(format!("Not saved: {e}"))),
        }
    };
    let ticker = set_interval_with_handle(
        move || {
            let now = now_ms();
            set_clock_ms.set(now);
            match phase.get_untracked() {
                Phase::Countdown { until_ms } if now >= until_ms => {
                    rec.start_capture();
                    set_phase.set(Phase::Capturing { started_ms: now });
                }
                Phase::Capturing { started_ms }
                    if now - started_ms >= capture_s(kind.get_untracked()) * 1000.0 =>
                {
                    finish()
                }
                _ => {}
            }
        },
        std::time::Duration::from_millis(100),
    );
    if let Ok(handle) = ticker {
        on_cleanup(move || handle.clear());
    }
    let start = move |_| {
        if live.source.get_untracked() == Source::None {
            set_result.set(Some(
                "Connect the receiver or start the demo first: a calibration needs live sensors."
                    .into(),
            ));
            return;
        }
        set_result.set(None);
        set_phase.set(Phase::Countdown {
            until_ms: now_ms() + COUNTDOWN_S * 1000.0,
        });
    };
    let running = move || phase.get() != Phase::Idle;
    // Called off: the capture is dropped, nothing is stored.
    let cancel = move |_| {
        if phase.get_untracked() == Phase::Idle {
            return;
        }
        if matches!(phase.get_untracked(), Phase::Capturing { .. }) {
            let _ = rec.take_capture();
        }
        set_phase.set(Phase::Idle);
        set_result.set(Some("Calibration cancelled: nothing was saved.".into()));
    };
    let prompt_text = move || prompt(phase.get(), kind.get(), clock_ms.get());
    view! {
        <section class="panel" data-testid="page-calibrate">
            <h2>"Calibrate"</h2>
            <fieldset class="toolbar">
                <legend>"Calibration"</legend>
                {[CalibrationKind::Table, CalibrationKind::Zero, CalibrationKind::SixFace].into_iter().map(|k| view! {
                    <label class="inline">
                        <input type="radio" name="calibration-kind" data-testid=format!("calibration-{}", k.label().replace(' ', "-"))
                            prop:checked=move || kind.get() == k disabled=running on:change=move |_| set_kind.set(k) />
                        {k.label()}
                    </label>
                }).collect_view()}
            </fieldset>
            {move || view! { <Diagram kind=kind.get() /> }}
            <Show when=move || kind.get() == CalibrationKind::SixFace>
                <label>"Sensor "
                    <select data-testid="calibration-sensor" disabled=running on:change=move |e| set_sensor.set(SensorId::parse(event_target_value(&e).as_bytes()))>
                        <option value="">"(the hand sensor)"</option>
                        {move || sensors().into_iter().map(|id| view! { <option value=id.to_string()>{id.to_string()}</option> }).collect_view()}
                    </select>
                </label>
            </Show>
            <div class="toolbar">
                <button type="button" data-testid="calibrate-start" disabled=running on:click=start>"Start (3 s countdown)"</button>
                <button type="button" data-testid="calibrate-cancel" disabled=move || !running() on:click=cancel>"Cancel"</button>
                <span class="timer" data-testid="calibrate-prompt" aria-live="polite">{prompt_text}</span>
            </div>
            <p class="message" role="status" data-testid="calibrate-result">{move || result.get().unwrap_or_default()}</p>
            <StoredCalibrations />
            <UnitHistories />
        </section>
    }
}
