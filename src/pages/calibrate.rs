//! The Calibrate page: three guided calibrations, each with a diagram, a
//! 3 s countdown and a capture from the live sensors (the choice is fixed
//! while one runs, and Cancel drops it); the result is stored
//! per sensor (six-face) or per pair (table, zero) and goes into the
//! metadata of every trial recorded after it.

use crate::clock::now_ms;
use crate::live::controller::{LiveController, Source};
use crate::study::{epoch_ms, local_time, RecordingController, StudyState};
use jointlab_fusion::{Roles, TwoSensorInput};
use jointlab_protocol::recording::{Recording, Row};
use jointlab_protocol::SensorId;
use jointlab_study::guided;
use jointlab_study::process::parse_sensor;
use jointlab_study::{CalibrationKind, CalibrationRecord};
use leptos::prelude::*;

/// The countdown before a capture, s.
const COUNTDOWN_S: f64 = 3.0;
/// How long each face is held in the six-face calibration, s.
const FACE_S: f64 = 9.0;
const FACES: [&str; 6] = [
    "flat, face up (z up)",
    "upside down (z down)",
    "on its left edge (y up)",
    "on its right edge (y down)",
    "standing on its back end (x up)",
    "standing on its front end (x down)",
];

fn capture_s(kind: CalibrationKind) -> f64 {
    match kind {
        CalibrationKind::Table => 12.0,
        CalibrationKind::Zero => 10.0,
        CalibrationKind::SixFace => FACE_S * 6.0,
    }
}

/// What the page is doing.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Idle,
    Countdown { until_ms: f64 },
    Capturing { started_ms: f64 },
}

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

fn describe(r: &CalibrationRecord) -> String {
    match (r.kind, r.offset_deg, &r.sensor_calibration) {
        (CalibrationKind::SixFace, _, Some(text)) => match parse_sensor(text) {
            Ok(c) => format!(
                "sensor {}: accelerometer offsets {:.4} / {:.4} / {:.4} g, scales {:.4} / {:.4} / {:.4}; gyroscope bias {:.2} / {:.2} / {:.2} deg/s",
                r.sensor, c.accel_offset_g[0], c.accel_offset_g[1], c.accel_offset_g[2], c.accel_scale[0], c.accel_scale[1], c.accel_scale[2],
                c.gyro_bias_dps[0], c.gyro_bias_dps[1], c.gyro_bias_dps[2]
            ),
            Err(e) => e,
        },
        (_, Some(offset), _) => format!("hand {} / forearm {}: {offset:.2} deg", r.sensor, r.forearm.map(|f| f.to_string()).unwrap_or_default()),
        _ => String::new(),
    }
}

#[component]
fn Diagram(kind: CalibrationKind) -> impl IntoView {
    let (title, body) = match kind {
        CalibrationKind::Table => ("Both sensors flat on a table, side by side, logos up", view! {
            <rect x="10" y="70" width="220" height="8" fill="#8a96a3" />
            <rect x="40" y="52" width="60" height="18" rx="3" fill="#0b5cad" /><text x="70" y="46" text-anchor="middle">"hand"</text>
            <rect x="140" y="52" width="60" height="18" rx="3" fill="#2f6f3e" /><text x="170" y="46" text-anchor="middle">"forearm"</text>
        }.into_any()),
        CalibrationKind::Zero => ("The wrist held at the zero position you define, arm resting", view! {
            <rect x="20" y="55" width="120" height="22" rx="8" fill="#c9b79c" /><text x="80" y="95" text-anchor="middle">"forearm"</text>
            <rect x="140" y="57" width="70" height="18" rx="8" fill="#dcc7a8" /><text x="175" y="95" text-anchor="middle">"hand"</text>
            <rect x="60" y="47" width="40" height="10" rx="2" fill="#2f6f3e" /><rect x="160" y="49" width="30" height="9" rx="2" fill="#0b5cad" />
        }.into_any()),
        CalibrationKind::SixFace => ("One sensor, turned onto each of its six faces and held still", view! {
            <polygon points="90,30 150,30 170,15 110,15" fill="#9cc3ea" /><rect x="90" y="30" width="60" height="50" fill="#0b5cad" />
            <polygon points="150,30 170,15 170,65 150,80" fill="#08457f" /><text x="120" y="60" text-anchor="middle" fill="#fff">"z"</text>
            <text x="200" y="50">"× 6"</text>
        }.into_any()),
    };
    view! {
        <figure class="diagram">
            <svg viewBox="0 0 240 100" width="240" height="100" role="img" aria-label=title>{body}</svg>
            <figcaption>{title}</figcaption>
        </figure>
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
    let prompt = move || {
        let now = clock_ms.get();
        match phase.get() {
            Phase::Idle => String::new(),
            Phase::Countdown { until_ms } => format!(
                "Get ready: {:.0}",
                ((until_ms - now) / 1000.0).ceil().max(1.0)
            ),
            Phase::Capturing { started_ms } => {
                let t = (now - started_ms) / 1000.0;
                let left = (capture_s(kind.get()) - t).max(0.0);
                match kind.get() {
                    CalibrationKind::SixFace => {
                        let face = ((t / FACE_S).floor() as usize).min(5);
                        format!(
                            "Face {} of 6: {}. Hold still ({:.0} s left)",
                            face + 1,
                            FACES[face],
                            left
                        )
                    }
                    _ => format!("Hold still ({left:.0} s left)"),
                }
            }
        }
    };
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
                <span class="timer" data-testid="calibrate-prompt" aria-live="polite">{prompt}</span>
            </div>
            <p class="message" role="status" data-testid="calibrate-result">{move || result.get().unwrap_or_default()}</p>
            <h3>"Stored calibrations"</h3>
            <ul data-testid="calibration-list">
                {move || study.calibrations.get().into_iter().map(|r| view! {
                    <li>{format!("{} ({}): {}", r.kind.label(), local_time(r.measured_epoch_ms), describe(&r))}</li>
                }).collect_view()}
            </ul>
            <p class="muted">"Every trial recorded afterwards carries the calibrations of its sensors and pair in its metadata, and is processed with them."</p>
            <UnitHistories />
        </section>
    }
}

/// Each sensor's self-calibration history (what its finished trials showed
/// of its unit), with a way to forget it: a unit replaced or repaired under
/// the same id must not be corrected by the old one's errors.
#[component]
fn UnitHistories() -> impl IntoView {
    let study = expect_context::<StudyState>();
    let forget = move |sensor: SensorId| {
        let Some(store) = study.store() else { return };
        leptos::task::spawn_local(async move {
            let result = async {
                store.delete_unit(sensor).await?;
                store.units().await
            }
            .await;
            match result {
                Ok(units) => {
                    study.units.set(units);
                    study.message.set(Some(format!(
                        "Sensor {sensor}'s self-calibration history is forgotten."
                    )));
                }
                Err(e) => study.message.set(Some(e.to_string())),
            }
        });
    };
    view! {
        <h3>"Self-calibration histories"</h3>
        <ul data-testid="unit-history-list">
            {move || study.units.get().into_iter().map(|r| {
                let sensor = r.sensor;
                let trials = r.evidence.trials;
                view! {
                    <li>
                        {format!(
                            "Sensor {}: from {trials} trial{} (last {})",
                            r.sensor,
                            if trials == 1 { "" } else { "s" },
                            local_time(r.updated_epoch_ms)
                        )}
                        " "
                        <button type="button" class="small" data-testid=format!("unit-forget-{}", r.sensor) on:click=move |_| forget(sensor)>"Forget"</button>
                    </li>
                }
            }).collect_view()}
        </ul>
        <p class="muted">"Each finished trial adds what it shows of its sensors' accelerometer and gyroscope errors; the live view corrects them by it. Forget a sensor's history when its unit is replaced."</p>
    }
}
