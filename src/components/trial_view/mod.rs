//! One trial, as a clinician reads it: the wrist measured (editable),
//! flexion and deviation over time (best method) with the markers, zoom
//! and pan; the part that counts (trim); the range of motion in both planes; the repetitions with mean
//! and SD; time beyond thresholds; the quality flags in words; and, under
//! "About this measurement", the method, the angle convention, each
//! sensor's own angle and the thesis method beside the best. Prints as a
//! report.

mod about;
mod figures;
mod header;
mod markers;
mod selection;
mod window;

use super::trace_plot::{Band, PlotData, Trace, TracePlot, COLOURS};
use crate::study::StudyState;
use about::AboutMeasurement;
use figures::ReportFigures;
use header::ReportHeader;
use jointlab_fusion::wrist::{self, WristParams};
use jointlab_fusion::{AngleSeries, Method, RunOptions, SensorSeries, TwoSensorInput};
use jointlab_study::analysis::report::{ReportParams, TrialReport};
use jointlab_study::normal::{normal, Measure};
use jointlab_study::selection::Selection;
use jointlab_study::{assemble, process, Marker, Trial};
use leptos::prelude::*;
use markers::MarkerList;
use selection::SelectionControls;
use window::WindowToolbar;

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
        let options = RunOptions {
            calibration,
            ..RunOptions::default()
        };
        let best = Method::Best.run(&input, &options);
        let thesis = Method::Thesis.run(&input, &options);
        // Both sensors on the common time base (each has its own clock),
        // from the first hand sample, as the flexion's time axis.
        let first_ms = input.hand.aligned().next().unwrap_or(0.0);
        let clip_dps = wrist::gyro_clip_dps(&input.scale);
        let own = |s: &SensorSeries| -> Vec<(f64, f64)> {
            wrist::track_series(s, &WristParams::default(), clip_dps)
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

fn deviation_points(series: &AngleSeries) -> Vec<(f64, f64)> {
    series
        .samples
        .iter()
        .map(|s| (s.time_s, s.deviation_deg))
        .collect()
}

/// The normal flexion-extension range as a band: from the normal
/// extension (negative) to the normal flexion, with its source.
pub(crate) fn normal_flexion_band() -> Option<Band> {
    let (flexion, extension) = (normal(Measure::Flexion)?, normal(Measure::Extension)?);
    Some(Band {
        from: -extension.normal_deg,
        to: flexion.normal_deg,
        label: format!("normal flexion-extension ({})", flexion.citation()),
    })
}

pub(super) fn points(series: &AngleSeries) -> Vec<(f64, f64)> {
    series
        .samples
        .iter()
        .map(|s| (s.time_s, s.flexion_deg))
        .collect()
}

/// The main plot of the best method's angles over `(from_s, to_s)`, with
/// the `markers` lines.
fn main_plot(
    best: &AngleSeries,
    (from_s, to_s): (f64, f64),
    markers: Vec<(f64, String)>,
) -> PlotData {
    let mut traces = vec![Trace {
        label: "flexion (+) / extension (−)".into(),
        colour: COLOURS[0],
        points: points(best),
    }];
    if !best.caveats.deviation_not_measured {
        traces.push(Trace {
            label: "deviation".into(),
            colour: COLOURS[2],
            points: deviation_points(best),
        });
    }
    PlotData {
        traces,
        band: normal_flexion_band(),
        markers,
        from_s,
        to_s,
        y_label: "degrees".into(),
    }
}

/// The plot's marker lines: the stored markers, and the ends of the part
/// that counts.
fn marker_lines(markers: &[Marker], selection: Option<Selection>) -> Vec<(f64, String)> {
    let mut lines: Vec<(f64, String)> = markers.iter().map(|m| (m.at_s, m.label())).collect();
    if let Some(s) = selection {
        lines.push((s.from_s(), "counted from".into()));
        lines.push((s.to_s(), "counted to".into()));
    }
    lines
}

#[component]
pub fn TrialView(trial: Trial) -> impl IntoView {
    let study = expect_context::<StudyState>();
    let analysis = RwSignal::new_local(None::<TrialAnalysis>);
    let (error, set_error) = signal(None::<String>);
    // The time-beyond thresholds, deg (the user sets them).
    let flex_threshold = RwSignal::new(30.0_f64);
    let ext_threshold = RwSignal::new(30.0_f64);
    let window = RwSignal::new((0.0_f64, trial.duration_s.max(1.0)));
    // The wrist measured: editable in the header once the trial is stored.
    let side = RwSignal::new(trial.side);
    let trial_id = trial.id.unwrap_or(0);
    let recording = trial.status == jointlab_study::TrialStatus::Recording;
    {
        let trial = trial.clone();
        leptos::task::spawn_local(async move {
            match TrialAnalysis::load(&study, &trial).await {
                Ok(a) => {
                    let end = a.best.samples.last().map_or(1.0, |s| s.time_s.max(1.0));
                    window.set((0.0, end));
                    analysis.set(Some(a));
                }
                Err(e) => set_error.set(Some(format!("This trial cannot be processed: {e}"))),
            }
        });
    }
    // The part that counts: the figures below are of it alone.
    let selection = RwSignal::new(trial.selection());
    let trial_for_report = trial.clone();
    let report = Memo::new(move |_| {
        let selection = selection.get();
        let params = ReportParams {
            flexion_threshold_deg: flex_threshold.get(),
            extension_threshold_deg: ext_threshold.get(),
            ..ReportParams::default()
        };
        analysis.with(|a| {
            a.as_ref().map(|a| {
                let counted = selection.map(|s| s.apply(&a.best));
                TrialReport::new(
                    Some(&trial_for_report),
                    &a.input,
                    counted.as_ref().unwrap_or(&a.best),
                    Method::Best,
                    &params,
                )
            })
        })
    });
    // The markers as stored (edits change them), and as the plot labels them.
    let mut sorted = trial.markers.clone();
    sorted.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
    let markers = RwSignal::new(sorted);
    let plot = Signal::derive(move || {
        let lines = markers.with(|list| marker_lines(list, selection.get()));
        analysis.with(|a| {
            a.as_ref().map_or_else(PlotData::default, |a| {
                main_plot(&a.best, window.get(), lines)
            })
        })
    });
    let end_s = Signal::derive(move || {
        analysis.with(|a| {
            a.as_ref()
                .and_then(|a| a.best.samples.last())
                .map_or(1.0, |s| s.time_s.max(1.0))
        })
    });
    let notes = if trial.notes.trim().is_empty() {
        "No notes.".to_string()
    } else {
        trial.notes.clone()
    };
    let window_read = window.read_only();
    view! {
        <article class="trial-view" data-testid="trial-view">
            <ReportHeader trial=trial side />
            <p class="error" role="alert">{move || error.get().unwrap_or_default()}</p>
            <WindowToolbar window end_s />
            <TracePlot data=plot label="Flexion and deviation over time; marker lines in orange, labelled" />
            <SelectionControls trial_id selection window=window_read analysis editable=!recording />
            <section class="report-notes" data-testid="trial-notes-and-markers">
                <h4>"Notes and markers"</h4>
                <p data-testid="trial-notes">{notes}</p>
                <MarkerList trial_id markers editable=!recording />
            </section>
            <ReportFigures report side flex_threshold ext_threshold />
            <AboutMeasurement analysis window=window_read />
        </article>
    }
}
