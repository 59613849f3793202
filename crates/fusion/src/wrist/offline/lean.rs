//! The common case in bounded memory: a two-axis joint (or no search)
//! where the contract's mounting fits. The fits take their samples from
//! one forward pass as it goes; the backward pass is combined into the
//! output, and a last forward pass combined and blended into it in place.
//! No pass keeps its pairs.

use super::blend::Blended;
use super::hinge_pass::HingeThinning;
use super::passes::Passes;
use super::{nominal_fits, AxisSearch};
use crate::output::{AngleSeries, Caveats, WristSample};
use crate::wrist::axes::AxisEstimate;
use crate::wrist::combine::Combiner;
use crate::wrist::mounting::Mounting;
use crate::wrist::search::AxisThinning;
use crate::wrist::WristParams;
use alloc::vec::Vec;

/// What the common case settles from one forward pass, streamed: a
/// two-axis joint (or no search) whose nominal fit holds.
pub(super) struct LeanPlan {
    pub(super) fit: Option<AxisEstimate>,
    mounting: Mounting,
    caveats: Caveats,
}

/// The forward pass's pairs, thinned as the hinge and axis fits take
/// them; `None` where the trial needs the pairs whole (a hinge to model,
/// or a mounting to search for).
pub(super) fn lean_plan(
    passes: &Passes,
    params: &WristParams,
    search: AxisSearch,
) -> Option<LeanPlan> {
    let mut hinge_samples = HingeThinning::new(passes.pair_count());
    let mut axis_samples =
        (search == AxisSearch::Nominal).then(|| AxisThinning::new(params, Mounting::NOMINAL));
    passes.forward(&mut |pair| {
        hinge_samples.push(pair);
        if let Some(axis) = axis_samples.as_mut() {
            axis.push(pair);
        }
    });
    let hinge = hinge_samples.fit();
    let fit = match axis_samples {
        None => None,
        Some(_) if hinge.is_hinge() => return None,
        Some(samples) => {
            let nominal = samples.estimate();
            if !nominal_fits(&nominal) {
                return None;
            }
            Some(nominal)
        }
    };
    let mounting = fit
        .filter(|f| f.identified)
        .map_or(Mounting::NOMINAL, |f| f.mounting);
    let caveats = Caveats {
        deviation_not_measured: hinge.is_hinge(),
        zero_unknown: !mounting.zero_known(),
        ..Caveats::default()
    };
    Some(LeanPlan {
        fit,
        mounting,
        caveats,
    })
}

/// The lean plan run: the backward pass combined into the output, then
/// the forward pass combined and blended into it as it goes, so a trial
/// holds one series of samples.
pub(super) fn lean(passes: &Passes, params: &WristParams, plan: &LeanPlan) -> AngleSeries {
    let mut series = AngleSeries {
        samples: Vec::with_capacity(passes.pair_count()),
        quality: Vec::with_capacity(passes.pair_count()),
        caveats: plan.caveats,
    };
    let mut combiner = Combiner::new(*params, plan.mounting);
    passes.backward(&mut |(h, f)| {
        let w = combiner.combine(h, f);
        series.samples.push(w.angle);
        series.quality.push(w.quality);
    });
    series.samples.reverse();
    series.quality.reverse();
    let most = plan.caveats.confidence_cap();
    let mut combiner = Combiner::new(*params, plan.mounting);
    let mut k = 0;
    passes.forward(&mut |(h, f)| {
        let (Some(angle), Some(quality)) = (series.samples.get_mut(k), series.quality.get_mut(k))
        else {
            return;
        };
        let backward = Blended::of(&WristSample {
            angle: *angle,
            quality: *quality,
        });
        let (blended, mut blended_quality) = backward.blend(&combiner.combine(h, f));
        blended_quality.confidence = blended_quality.confidence.min(most);
        (*angle, *quality) = (blended, blended_quality);
        k += 1;
    });
    series
}

#[cfg(test)]
mod tests {
    use super::super::{run_on_pairs, unit_evidence};
    use super::*;
    use crate::input::{Roles, TwoSensorInput};
    use jointlab_sim::{Scenario, Simulator};

    /// The lean plan gives, to the bit, what the same passes give with
    /// their pairs held whole.
    #[test]
    fn the_lean_plan_equals_the_passes_held_whole() {
        let setup = (Scenario::by_name("free-wrist").unwrap().build)(2);
        let out = Simulator::from_setup(setup, 2).run_to_end();
        let roles = Roles::resolve(&out.recording, None, None).unwrap();
        let input = TwoSensorInput::from_recording(&out.recording, roles);
        let params = WristParams::default();
        let calibrations = unit_evidence(&input, &params).map(|e| e.calibration());
        let passes = Passes::new(&input, &params, &calibrations);
        for search in [AxisSearch::None, AxisSearch::Nominal] {
            let plan = lean_plan(&passes, &params, search).expect("the contract's mounting fits");
            let (whole, fit) = run_on_pairs(&passes, &params, search);
            assert_eq!(lean(&passes, &params, &plan), whole, "{search:?}");
            assert_eq!(plan.fit, fit, "{search:?}");
        }
    }
}
