//! One trial, as a clinician reads it: flexion over time (best method)
//! with each sensor's own angle and the markers, zoom and pan; the range of
//! motion; the repetitions with mean and SD; time beyond thresholds; the
//! quality flags in words; and the thesis method beside the best with
//! their difference. Prints as a report.

use super::trace_plot::{PlotData, Trace, TracePlot, COLOURS};
use crate::study::{local_time, StudyState};
use jointlab_fusion::wrist::{self, WristParams};
use jointlab_fusion::{AngleSeries, Method, SensorSeries, TwoSensorInput};
use jointlab_study::analysis::clock;
use jointlab_study::analysis::report::{ReportParams, TrialReport};
use jointlab_study::export::CONVENTION;
use jointlab_study::{assemble, process, Trial};
use leptos::prelude::*;

/// Everything computed once when a trial opens.
#[derive(Clone)]
pub struct TrialAnalysis {
    pub input: TwoSensorInput,
    pub best: AngleSeries,
    pub thesis: AngleSeries,
    /// Each sensor's own angle about y, (s, deg): the best method's
    /// per-sensor estimator, the one the live view shows, at the offline
    /// form's settings (the live view's runs at the causal form's, see
    /// `WristParams::causal`).
    pub own: [Vec<(f64, f64)>; 2],
}

impl TrialAnalysis {
    /// Loads and processes a stored trial.
    pub async fn load(study: &StudyState, trial: &Trial) -> Result<TrialAnalysis, String> {
        let store = study.store().ok_or("storage is not open")?;
        let chunks = store
            .chunks(trial.id.ok_or("no id")?)
            .await
            .map_err(|e| e.to_string())?;
        let recording = assemble::recording(trial, &chunks).map_err(|e| e.to_string())?;
        let roles = process::roles(trial, &recording)?;
        let (input, calibration) = process::calibrated_input(&recording, roles)?;
        let best = Method::Best.run_calibrated(&input, &calibration);
        let thesis = Method::Thesis.run_calibrated(&input, &calibration);
        // Both sensors on the common time base (each has its own clock),
        // from the first hand sample, as the flexion's time axis.
        let first_ms = input.hand.aligned_ms.first().copied().unwrap_or(0.0);
        let clip_dps = wrist::gyro_clip_dps(&input.scale);
        let own = |s: &SensorSeries| -> Vec<(f64, f64)> {
            wrist::sensor::track_series(s, &WristParams::default(), clip_dps)
                .iter()
                .map(|e| ((e.aligned_ms - first_ms) / 1000.0, e.about_y_deg()))
                .collect()
        };
        Ok(TrialAnalysis {
            own: [own(&input.hand), own(&input.forearm)],
            input,
            best,
            thesis,
        })
    }
}

fn points(series: &AngleSeries) -> Vec<(f64, f64)> {
    series
        .samples
        .iter()
        .map(|s| (s.time_s, s.flexion_deg))
        .collect()
}

#[component]
pub fn TrialView(trial: Trial) -> impl IntoView {
    let study = expect_context::<StudyState>();
    let analysis = RwSignal::new_local(None::<TrialAnalysis>);
    let (error, set_error) = signal(None::<String>);
    let (flex_threshold, set_flex_threshold) = signal(30.0_f64);
    let (ext_threshold, set_ext_threshold) = signal(30.0_f64);
    let (window, set_window) = signal((0.0_f64, trial.duration_s.max(1.0)));
    let patient_code = study
        .patient_untracked(trial.patient_id)
        .map(|p| p.code)
        .unwrap_or_default();
    {
        let trial = trial.clone();
        leptos::task::spawn_local(async move {
            match TrialAnalysis::load(&study, &trial).await {
                Ok(a) => {
                    let end = a.best.samples.last().map_or(1.0, |s| s.time_s.max(1.0));
                    set_window.set((0.0, end));
                    analysis.set(Some(a));
                }
                Err(e) => set_error.set(Some(format!("This trial cannot be processed: {e}"))),
            }
        });
    }
    let trial_for_report = trial.clone();
    let report = Memo::new(move |_| {
        let params = ReportParams {
            flexion_threshold_deg: flex_threshold.get(),
            extension_threshold_deg: ext_threshold.get(),
            ..ReportParams::default()
        };
        analysis.with(|a| {
            a.as_ref().map(|a| {
                TrialReport::new(
                    Some(&trial_for_report),
                    &a.input,
                    &a.best,
                    Method::Best,
                    &params,
                )
            })
        })
    });
    let markers: Vec<(f64, String)> = trial.markers.iter().map(|m| (m.at_s, m.label())).collect();
    let main_plot = Signal::derive(move || {
        let (from_s, to_s) = window.get();
        analysis.with(|a| match a {
            Some(a) => PlotData {
                traces: vec![
                    Trace {
                        label: "flexion (best)".into(),
                        colour: COLOURS[0],
                        points: points(&a.best),
                    },
                    Trace {
                        label: "hand sensor's own angle".into(),
                        colour: COLOURS[1],
                        points: a.own[0].clone(),
                    },
                    Trace {
                        label: "forearm sensor's own angle".into(),
                        colour: COLOURS[2],
                        points: a.own[1].clone(),
                    },
                ],
                markers: markers.clone(),
                from_s,
                to_s,
                y_label: "degrees".into(),
            },
            None => PlotData::default(),
        })
    });
    let difference_plot = Signal::derive(move || {
        let (from_s, to_s) = window.get();
        analysis.with(|a| match a {
            Some(a) => PlotData {
                traces: vec![
                    Trace {
                        label: "thesis method".into(),
                        colour: COLOURS[1],
                        points: points(&a.thesis),
                    },
                    Trace {
                        label: "best method".into(),
                        colour: COLOURS[0],
                        points: points(&a.best),
                    },
                    Trace {
                        label: "best - thesis".into(),
                        colour: COLOURS[5],
                        points: a
                            .best
                            .samples
                            .iter()
                            .zip(&a.thesis.samples)
                            .map(|(b, t)| (b.time_s, b.flexion_deg - t.flexion_deg))
                            .collect(),
                    },
                ],
                markers: Vec::new(),
                from_s,
                to_s,
                y_label: "degrees".into(),
            },
            None => PlotData::default(),
        })
    });
    let end_s = move || {
        analysis.with(|a| {
            a.as_ref()
                .and_then(|a| a.best.samples.last())
                .map_or(1.0, |s| s.time_s.max(1.0))
        })
    };
    let zoom = move |factor: f64| {
        let (from, to) = window.get_untracked();
        let centre = (from + to) / 2.0;
        let half = ((to - from) * factor / 2.0).clamp(0.5, end_s());
        set_window.set((
            (centre - half).max(0.0),
            (centre + half).min(end_s().max(centre + half)),
        ));
    };
    let pan = move |fraction: f64| {
        let (from, to) = window.get_untracked();
        let shift = (to - from) * fraction;
        let shift = shift.clamp(-from, (end_s() - to).max(0.0));
        set_window.set((from + shift, to + shift));
    };
    let number = |e: &leptos::ev::Event| event_target_value(e).parse::<f64>().ok();
    view! {
        <article class="trial-view" data-testid="trial-view">
            <header class="report-header">
                <h3>{format!("Trial {} · {}", trial.id.unwrap_or(0), trial.trial_type)}</h3>
                <p>
                    "Patient " <strong data-testid="report-patient">{patient_code}</strong>
                    {format!(" · recorded {} · {:.1} s · {} samples", local_time(trial.started_epoch_ms), trial.duration_s, trial.samples)}
                </p>
                <p class="muted">{format!("Method: best (JointLab {}), angles: {CONVENTION}", env!("CARGO_PKG_VERSION"))}</p>
            </header>
            <p class="error" role="alert">{move || error.get().unwrap_or_default()}</p>
            <div class="toolbar no-print">
                <button type="button" data-testid="zoom-in" on:click=move |_| zoom(0.5)>"Zoom in"</button>
                <button type="button" data-testid="zoom-out" on:click=move |_| zoom(2.0)>"Zoom out"</button>
                <button type="button" data-testid="pan-left" on:click=move |_| pan(-0.5)>"← Earlier"</button>
                <button type="button" data-testid="pan-right" on:click=move |_| pan(0.5)>"Later →"</button>
                <button type="button" data-testid="zoom-all" on:click=move |_| set_window.set((0.0, end_s()))>"Whole trial"</button>
                <span data-testid="plot-window">{move || { let (a, b) = window.get(); format!("{} to {}", clock(a), clock(b)) }}</span>
                <button type="button" data-testid="print-report" on:click=move |_| { let _ = web_sys::window().map(|w| w.print()); }>"Print report"</button>
            </div>
            <TracePlot data=main_plot label="Flexion over time with each sensor's own angle; marker lines in orange, labelled" />
            <section class="report-notes" data-testid="trial-notes-and-markers">
                <h4>"Notes and markers"</h4>
                <p data-testid="trial-notes">{if trial.notes.trim().is_empty() { "No notes.".to_string() } else { trial.notes.clone() }}</p>
                <ul data-testid="marker-list">
                    {if trial.markers.is_empty() { view! { <li>"No markers."</li> }.into_any() } else {
                        trial.markers.iter().map(|m| view! { <li data-testid="marker-item" data-at-s=format!("{:.3}", m.at_s) data-kind=m.kind.label()>{m.describe()}</li> }).collect_view().into_any()
                    }}
                </ul>
            </section>
            <Show when=move || report.with(Option::is_some) fallback=|| view! { <p class="muted">"Processing…"</p> }>
                {move || report.get().map(|r| {
                    let rom = r.rom.clone();
                    let reps = r.repetitions.clone();
                    view! {
                        <section class="report-figures">
                            <h4>"Range of motion"</h4>
                            <table class="figures" data-testid="rom-table">
                                <tr><th scope="row">"Maximum flexion"</th><td data-testid="rom-flexion">{rom.as_ref().map(|r| format!("{:.1}°", r.max_flexion_deg)).unwrap_or_default()}</td></tr>
                                <tr><th scope="row">"Maximum extension"</th><td data-testid="rom-extension">{rom.as_ref().map(|r| format!("{:.1}°", r.max_extension_deg)).unwrap_or_default()}</td></tr>
                                <tr><th scope="row">"Total range"</th><td data-testid="rom-range">{rom.as_ref().map(|r| format!("{:.1}°", r.range_deg)).unwrap_or_default()}</td></tr>
                            </table>
                            <h4>"Repetitions"</h4>
                            <p data-testid="rep-count" data-count=reps.len().to_string()>
                                {match r.peaks { Some(p) => format!("{} repetitions; peak flexion {:.1}° ± {:.1}° (mean ± SD)", p.count, p.mean, p.sd), None => "No repetition found (a swing of at least 15° up and back).".into() }}
                            </p>
                            <table class="figures">
                                <thead><tr><th scope="col">"#"</th><th scope="col">"Start"</th><th scope="col">"Peak at"</th><th scope="col">"Peak"</th><th scope="col">"Amplitude"</th></tr></thead>
                                <tbody>
                                    {reps.iter().enumerate().map(|(k, rep)| view! {
                                        <tr><td>{k + 1}</td><td>{clock(rep.start_s)}</td><td>{format!("{:.1} s", rep.peak_s)}</td><td>{format!("{:.1}°", rep.peak_deg)}</td><td>{format!("{:.1}°", rep.amplitude_deg())}</td></tr>
                                    }).collect_view()}
                                </tbody>
                            </table>
                            <h4>"Time beyond thresholds"</h4>
                            <p class="no-print">
                                <label>"Flexion beyond " <input type="number" min="0" max="180" step="5" data-testid="threshold-flexion" prop:value=move || flex_threshold.get().to_string() on:change=move |e| if let Some(v) = number(&e) { set_flex_threshold.set(v) } /> "°"</label>
                                " "
                                <label>"Extension beyond " <input type="number" min="0" max="180" step="5" data-testid="threshold-extension" prop:value=move || ext_threshold.get().to_string() on:change=move |e| if let Some(v) = number(&e) { set_ext_threshold.set(v) } /> "°"</label>
                            </p>
                            <p data-testid="time-beyond">{format!(
                                "Flexed beyond {:.0}°: {:.1} s; extended beyond {:.0}°: {:.1} s (of {:.1} s).",
                                r.time_beyond.flexion_threshold_deg, r.time_beyond.flexed_s, r.time_beyond.extension_threshold_deg, r.time_beyond.extended_s, r.time_beyond.total_s
                            )}</p>
                            <h4>"Quality"</h4>
                            <ul data-testid="quality-flags">
                                {if r.flags.is_empty() { view! { <li>"No problem found: no gaps, no saturation, no sign of slipping."</li> }.into_any() } else {
                                    r.flags.iter().map(|f| view! { <li data-kind=f.kind.label()>{f.text.clone()}</li> }).collect_view().into_any()
                                }}
                            </ul>
                        </section>
                    }
                })}
            </Show>
            <h4>"Thesis method beside the best method"</h4>
            <TracePlot data=difference_plot label="The thesis method, the best method and their difference" height=240 />
        </article>
    }
}
