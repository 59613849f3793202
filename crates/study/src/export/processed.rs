//! One trial's angles as CSV: `time_s,flexion_deg,deviation_deg` (the
//! command line's columns), after header lines that say what they mean.

use super::{TrialRef, CONVENTION, UNITS};
use crate::assemble::Disclosure;
use jointlab_fusion::{AngleSeries, Method};
use std::fmt::Write;

/// The processed CSV text of `series`, the trial's angles as
/// [`crate::process::counted_angles`] gives them (cut to its selection).
pub fn processed_csv(
    t: TrialRef<'_>,
    method: Method,
    series: &AngleSeries,
    disclosure: Disclosure,
) -> String {
    let mut out = String::with_capacity(series.samples.len() * 28 + 1024);
    let _ = writeln!(out, "# jointlab processed trial");
    let _ = writeln!(out, "# patient={}", t.patient_code);
    let _ = writeln!(out, "# trial_type={}", t.trial.trial_type);
    if let Some(side) = t.trial.side {
        let _ = writeln!(out, "# side={}", side.label());
    }
    if disclosure.identifying {
        if let Some(at) = &t.identity.started_at {
            let _ = writeln!(out, "# started_at={at}");
        }
    }
    let _ = writeln!(
        out,
        "# method={} (jointlab-fusion {})",
        method.name(),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(out, "# convention={CONVENTION}");
    let _ = writeln!(out, "# units={UNITS}");
    // What the method could not tell, one line each; an empty deviation
    // cell is a deviation not measured.
    // The rows below are the part of the trial that counts.
    if let Some(selection) = t.trial.selection() {
        let _ = writeln!(
            out,
            "# {}={}",
            jointlab_protocol::recording::key::SELECTION_S,
            selection.value()
        );
    }
    for sentence in series.caveats.iter().map(|c| c.sentence()) {
        let _ = writeln!(out, "# caveat={sentence}");
    }
    // The trial's markers, as the trial view lists them; its notes (free
    // text, which may name anyone) only when identifying.
    if let Some(notes) = t.trial.notes_line().filter(|_| disclosure.identifying) {
        let _ = writeln!(out, "# notes={notes}");
    }
    for m in &t.trial.markers {
        let _ = writeln!(
            out,
            "# marker={:.3},{},{}",
            m.at_s,
            m.kind.label(),
            m.label().replace(',', ";")
        );
    }
    out.push_str("time_s,flexion_deg,deviation_deg\n");
    for s in &series.samples {
        if series.caveats.deviation_not_measured {
            let _ = writeln!(out, "{:.3},{:.4},", s.time_s, s.flexion_deg);
        } else {
            let _ = writeln!(
                out,
                "{:.3},{:.4},{:.4}",
                s.time_s, s.flexion_deg, s.deviation_deg
            );
        }
    }
    out
}
