//! What is stored: the guided calibrations, in words, and each sensor's
//! self-calibration history.

use crate::study::{local_time, StudyState};
use jointlab_protocol::SensorId;
use jointlab_study::process::parse_sensor;
use jointlab_study::{CalibrationKind, CalibrationRecord};
use leptos::prelude::*;

/// A stored calibration in words.
pub(super) fn describe(r: &CalibrationRecord) -> String {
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

/// The stored guided calibrations, newest last.
#[component]
pub(super) fn StoredCalibrations() -> impl IntoView {
    let study = expect_context::<StudyState>();
    view! {
        <h3>"Stored calibrations"</h3>
        <ul data-testid="calibration-list">
            {move || study.calibrations.get().into_iter().map(|r| view! {
                <li>{format!("{} ({}): {}", r.kind.label(), local_time(r.measured_epoch_ms), describe(&r))}</li>
            }).collect_view()}
        </ul>
        <p class="muted">"Every trial recorded afterwards carries the calibrations of its sensors and pair in its metadata, and is processed with them."</p>
    }
}

/// Each sensor's self-calibration history (what its finished trials showed
/// of its unit), with a way to forget it: a unit replaced or repaired under
/// the same id must not be corrected by the old one's errors.
#[component]
pub(super) fn UnitHistories() -> impl IntoView {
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
