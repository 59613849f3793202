//! The Calibrate page: three guided calibrations, each with a diagram, a
//! 3 s countdown and a capture from the live sensors (the choice is fixed
//! while one runs, and Cancel drops it); the result is stored
//! per sensor (six-face) or per pair (table, zero) and goes into the
//! metadata of every trial recorded after it.

mod capture;
mod diagram;
mod phase;
mod stored;

use crate::live::controller::LiveController;
use capture::Capture;
use diagram::Diagram;
use jointlab_protocol::SensorId;
use jointlab_study::CalibrationKind;
use leptos::prelude::*;
use stored::{StoredCalibrations, UnitHistories};

#[component]
pub fn CalibratePage() -> impl IntoView {
    let live = expect_context::<LiveController>();
    let capture = Capture::new();
    let (kind, running) = (capture.kind, move || capture.running());
    let sensors = move || {
        live.snapshot
            .with(|s| s.sensors.iter().map(|v| v.id).collect::<Vec<_>>())
    };
    let ticker = set_interval_with_handle(
        move || capture.tick(),
        std::time::Duration::from_millis(100),
    );
    if let Ok(handle) = ticker {
        on_cleanup(move || handle.clear());
    }
    view! {
        <section class="panel" data-testid="page-calibrate">
            <h2>"Calibrate"</h2>
            <fieldset class="toolbar">
                <legend>"Calibration"</legend>
                {[CalibrationKind::Table, CalibrationKind::Zero, CalibrationKind::SixFace].into_iter().map(|k| view! {
                    <label class="inline">
                        <input type="radio" name="calibration-kind" data-testid=format!("calibration-{}", k.label().replace(' ', "-"))
                            prop:checked=move || kind.get() == k disabled=running on:change=move |_| kind.set(k) />
                        {k.label()}
                    </label>
                }).collect_view()}
            </fieldset>
            {move || view! { <Diagram kind=kind.get() /> }}
            <Show when=move || kind.get() == CalibrationKind::SixFace>
                <label>"Sensor "
                    <select data-testid="calibration-sensor" disabled=running on:change=move |e| capture.sensor.set(SensorId::parse(event_target_value(&e).as_bytes()))>
                        <option value="">"(the hand sensor)"</option>
                        {move || sensors().into_iter().map(|id| view! { <option value=id.to_string()>{id.to_string()}</option> }).collect_view()}
                    </select>
                </label>
            </Show>
            <div class="toolbar">
                <button type="button" data-testid="calibrate-start" disabled=running on:click=move |_| capture.start()>"Start (3 s countdown)"</button>
                <button type="button" data-testid="calibrate-cancel" disabled=move || !running() on:click=move |_| capture.cancel()>"Cancel"</button>
                <span class="timer" data-testid="calibrate-prompt" aria-live="polite">{move || capture.prompt()}</span>
            </div>
            <p class="message" role="status" data-testid="calibrate-result">{move || capture.result()}</p>
            <StoredCalibrations />
            <UnitHistories />
        </section>
    }
}
