//! The sensor panel: one card per sensor with its status light (text and
//! shape as well as colour), role, rate, loss, last seen and battery.

use crate::live::controller::LiveController;
use crate::live::{LinkState, LiveSnapshot, SensorView};
use jointlab_fusion::{Role, Roles};
use jointlab_protocol::SensorId;
use leptos::prelude::*;

#[component]
pub fn SensorPanel(controller: LiveController) -> impl IntoView {
    let snapshot = controller.snapshot;
    let ids = move || snapshot.with(|s| s.sensors.iter().map(|v| v.id).collect::<Vec<_>>());
    view! {
        <section class="sensor-panel" aria-label="Sensors">
            <Show when=move || !ids().is_empty() fallback=|| view! { <p class="muted">"No sensor yet."</p> }>
                <For each=ids key=|id| *id let:id>
                    <SensorCard id controller />
                </For>
            </Show>
        </section>
    }
}

/// A piece of sensor `id`'s view: recomputed at each refresh, passed on
/// (and written to the page) only when it changes.
fn piece<T>(
    snapshot: RwSignal<LiveSnapshot>,
    id: SensorId,
    of: impl Fn(Option<&SensorView>) -> T + Send + Sync + 'static,
) -> Memo<T>
where
    T: PartialEq + Send + Sync + 'static,
{
    Memo::new(move |_| snapshot.with(|s| of(s.sensor(id))))
}

#[component]
fn SensorCard(id: SensorId, controller: LiveController) -> impl IntoView {
    let snapshot = controller.snapshot;
    let state = piece(snapshot, id, |v| v.map_or(LinkState::Offline, |v| v.state));
    let flash = piece(snapshot, id, |v| v.is_some_and(|v| v.flash));
    let role = piece(snapshot, id, |v| {
        v.and_then(|v| v.role).map_or("unassigned", Role::as_str)
    });
    let packets = piece(snapshot, id, |v| v.map_or(0, |v| v.packets));
    let rate = piece(snapshot, id, |v| {
        v.map(|v| format!("{:.1} Hz", v.rate_hz))
            .unwrap_or_default()
    });
    let loss = piece(snapshot, id, |v| {
        v.map(|v| format!("{:.1} %", v.loss_percent))
            .unwrap_or_default()
    });
    let seen = piece(snapshot, id, |v| {
        v.map(|v| format!("{:.1} s ago", v.since_last_ms / 1000.0))
            .unwrap_or_default()
    });
    let battery = piece(snapshot, id, |v| {
        v.and_then(|v| v.battery_percent)
            .map_or("unknown".to_owned(), |b| format!("{b} %"))
    });
    let warnings = piece(snapshot, id, |v| {
        v.map(|v| v.warnings.iter().map(|w| w.describe()).collect::<Vec<_>>())
            .unwrap_or_default()
    });
    let history = piece(snapshot, id, |v| {
        match v.map_or(0, |v| v.calibrated_from_trials) {
            0 => "none yet (after its first trial)".to_owned(),
            1 => "from 1 earlier trial".to_owned(),
            n => format!("from {n} earlier trials"),
        }
    });
    let make_hand = move |_| {
        let forearm =
            snapshot.with_untracked(|s| s.sensors.iter().map(|v| v.id).find(|&other| other != id));
        if let Some(forearm) = forearm {
            controller.set_roles(Some(Roles { hand: id, forearm }));
        }
    };
    view! {
        <article class="sensor-card">
            <div
                class=move || format!("light {} {}", state.get().as_str(), if flash.get() { "flash" } else { "" })
                data-testid=format!("sensor-status-{id}")
                data-state=move || state.get().as_str()
                data-packets=move || packets.get().to_string()
                role="img"
                aria-label=move || format!("sensor {id}: {}", state.get().label())
            >
                <span class="light-shape" aria-hidden="true">{move || match state.get() {
                    LinkState::Online => "●",
                    LinkState::Stale => "◐",
                    LinkState::Offline => "○",
                }}</span>
                <span class="light-text">{move || state.get().label()}</span>
            </div>
            <h3>"Sensor " {id.to_string()}</h3>
            <p class="role">"Role: " <strong>{move || role.get()}</strong></p>
            <ul class="sensor-warnings warning" data-testid=format!("sensor-warnings-{id}") role="status" aria-live="polite" hidden=move || warnings.with(Vec::is_empty)>
                {move || warnings.get().into_iter().map(|w| view! { <li>{w}</li> }).collect_view()}
            </ul>
            <dl class="stats">
                <dt>"Rate"</dt>
                <dd>{move || rate.get()}</dd>
                <dt>"Loss"</dt>
                <dd>{move || loss.get()}</dd>
                <dt>"Last seen"</dt>
                <dd>{move || seen.get()}</dd>
                <dt>"Battery"</dt>
                <dd>{move || battery.get()}</dd>
                <dt>"Self-calibration"</dt>
                <dd data-testid=format!("sensor-history-{id}")>{move || history.get()}</dd>
            </dl>
            <IntervalPlot id controller />
            <button type="button" class="small" on:click=make_hand>"Make this the hand"</button>
        </article>
    }
}

/// Seconds per sample of the sensor's last packets, like the thesis's
/// figures 4.8 to 4.11: a flat line at 0.01 s, with spikes where packets were lost.
#[component]
fn IntervalPlot(id: SensorId, controller: LiveController) -> impl IntoView {
    use super::deferred::DeferredDraw;
    use leptos::html::Canvas;
    let canvas = NodeRef::<Canvas>::new();
    let snapshot = controller.snapshot;
    let deferred = DeferredDraw::default();
    // Redrawn on every 5th refresh (2 Hz): the intervals change slowly, and
    // the main thread stays free for the stream. Each sensor on its own
    // refresh of the five, so eight sensors' plots are not all drawn in one
    // task: 2 x batch + sensor spreads ids 11 to 42 at most two to a refresh.
    // Each drawing is a task of its own, too (see `deferred`).
    let phase = (2 * u32::from(id.batch) + u32::from(id.sensor)) % 5;
    Effect::new(move |refreshes: Option<u32>| {
        snapshot.track();
        let refreshes = refreshes.map_or(0, |n| n.wrapping_add(1));
        if refreshes % 5 == phase {
            deferred.canvas(canvas, move |canvas| {
                snapshot.try_with_untracked(|s| {
                    if let Some(view) = s.sensor(id) {
                        draw_intervals(canvas, &view.intervals_s);
                    }
                });
            });
        }
        refreshes
    });
    view! {
        <canvas node_ref=canvas class="interval-plot" style:height=format!("{INTERVAL_PLOT_HEIGHT}px") aria-label=format!("seconds per sample of sensor {id}")></canvas>
    }
}

/// The seconds-per-sample plot's height, CSS px (its width is the card's).
const INTERVAL_PLOT_HEIGHT: u32 = 90;

/// The seconds-per-sample plot of `intervals_s`, oldest first.
fn draw_intervals(canvas: &web_sys::HtmlCanvasElement, intervals_s: &[f64]) {
    use super::plot_frame::{self, Frame, PlotArea};
    use plotters::prelude::*;
    let Some(backend) = super::sharp_canvas::fit(canvas, INTERVAL_PLOT_HEIGHT) else {
        return;
    };
    let root = backend.into_drawing_area();
    let _ = root.fill(&WHITE);
    let top = intervals_s.iter().copied().fold(0.03f64, f64::max) * 1.1;
    let count = intervals_s.len().max(1);
    let Ok(mut chart) = ChartBuilder::on(&root)
        .margin(4)
        .x_label_area_size(16)
        .y_label_area_size(40)
        .build_cartesian_2d(0..count, 0.0..top)
    else {
        return;
    };
    let Some(ctx) = plot_frame::context(canvas) else {
        return;
    };
    let area = PlotArea::from_pixels(
        chart.plotting_area().get_pixel_range(),
        0.0..count as f64,
        0.0..top,
    );
    let frame = Frame {
        x_desc: "",
        y_desc: "",
        x_ticks: 3,
        y_ticks: 3,
        x_grid: false,
    };
    plot_frame::draw_grid(&ctx, &area, &frame);
    let _ = chart.draw_series(LineSeries::new(
        intervals_s.iter().copied().enumerate(),
        RGBColor(11, 92, 173),
    ));
    let _ = root.present();
    plot_frame::draw_axes(&ctx, &area, &frame);
}
