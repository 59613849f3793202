//! The visit report's plots: each side's flexion and deviation over the
//! counted part of its trials that day, with the normal flexion-extension
//! band, and a text equivalent of each.

use super::trace_plot::{PlotData, Trace, TracePlot, COLOURS};
use super::trial_view::normal_flexion_band;
use crate::study::StudyState;
use jointlab_fusion::Method;
use jointlab_study::{assemble, process, RangeOfMotion, Trial};
use leptos::prelude::*;

/// The plots of a visit's left and right trials (by id); a side without
/// trials has none.
#[component]
pub fn VisitPlots(left: Vec<u32>, right: Vec<u32>) -> impl IntoView {
    view! {
        <section class="report-figures visit-plots" data-testid="visit-plots">
            {(!left.is_empty()).then(|| view! { <SidePlot side="left" ids=left /> })}
            {(!right.is_empty()).then(|| view! { <SidePlot side="right" ids=right /> })}
        </section>
    }
}

/// One side's trials drawn together, each from its own start.
#[component]
fn SidePlot(side: &'static str, ids: Vec<u32>) -> impl IntoView {
    let study = expect_context::<StudyState>();
    let data = RwSignal::new(PlotData::default());
    let (summary, set_summary) = signal(String::from("loading"));
    let trials: Vec<Trial> = study.trials.with_untracked(|all| {
        all.iter()
            .filter(|t| t.id.is_some_and(|id| ids.contains(&id)))
            .cloned()
            .collect()
    });
    leptos::task::spawn_local(async move {
        match side_plot(&study, &trials).await {
            Ok((plot, text)) => {
                data.set(plot);
                set_summary.set(text);
            }
            Err(e) => set_summary.set(format!("not drawn: {e}")),
        }
    });
    let title = format!("{}{} wrist", side[..1].to_uppercase(), &side[1..]);
    let label = move || format!("{title}: {}", summary.get());
    view! {
        <figure class="visit-plot" data-testid=format!("visit-plot-{side}")>
            <figcaption data-testid="visit-plot-text">{label}</figcaption>
            <TracePlot data=data.into() label=format!("{side} wrist's flexion and deviation over the visit's trials") height=200 />
        </figure>
    }
}

/// The traces of `trials` and their text equivalent.
async fn side_plot(study: &StudyState, trials: &[Trial]) -> Result<(PlotData, String), String> {
    let store = study.store().ok_or("storage is not open")?;
    let mut traces = Vec::new();
    let mut words = Vec::new();
    let (mut from_s, mut to_s) = (f64::INFINITY, f64::NEG_INFINITY);
    for (k, trial) in trials.iter().enumerate() {
        let id = trial.id.ok_or("a trial without an id")?;
        let chunks = store.chunks(id).await.map_err(|e| e.to_string())?;
        let recording = assemble::recording(trial, &chunks).map_err(|e| e.to_string())?;
        let angles = process::counted_angles(trial, &recording, Method::Best)?;
        let flexion: Vec<(f64, f64)> = angles
            .samples
            .iter()
            .map(|s| (s.time_s, s.flexion_deg))
            .collect();
        if let (Some(first), Some(last)) = (flexion.first(), flexion.last()) {
            from_s = from_s.min(first.0);
            to_s = to_s.max(last.0);
        }
        // The same extremes as the visit report's and summary's ranges.
        if let Some(rom) = RangeOfMotion::of(&angles, Method::Best.name()) {
            words.push(format!(
                "trial {id}, flexion up to {:.1}° and extension to {:.1}°",
                rom.max_flexion_deg, rom.max_extension_deg
            ));
        }
        traces.push(Trace {
            label: format!("trial {id} flexion (+) / extension (−)"),
            colour: COLOURS[(2 * k) % COLOURS.len()],
            points: flexion,
        });
        if !angles.caveats.deviation_not_measured {
            traces.push(Trace {
                label: format!("trial {id} deviation"),
                colour: COLOURS[(2 * k + 2) % COLOURS.len()],
                points: angles
                    .samples
                    .iter()
                    .map(|s| (s.time_s, s.deviation_deg))
                    .collect(),
            });
        }
    }
    if traces.is_empty() {
        return Err("no angles".into());
    }
    let plot = PlotData {
        traces,
        band: normal_flexion_band(),
        markers: Vec::new(),
        from_s,
        to_s,
        y_label: "degrees".into(),
    };
    Ok((plot, words.join("; ")))
}
