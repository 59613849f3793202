//! The methods offered by name (`jointlab angles --method NAME`).

use crate::input::TwoSensorInput;
use crate::output::AngleSeries;
use crate::thesis::{self, ThesisParams};
use crate::wrist::{self, AxisSearch, UnitEvidence, WristParams};

/// Offsets from the guided calibrations, in the contract's sign (the
/// flexion the method reads in the calibration pose), and the user's word
/// on which way flexion runs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Calibration {
    /// Both sensors flat on a table: the thesis's `E_table`.
    pub table_offset_deg: f64,
    /// A defined zero position: the thesis's `E_placement`.
    pub zero_offset_deg: f64,
    /// The user's "this is flexion", for the wrist methods: `Some(true)`
    /// when the method's flexion runs the other way (it is negated before
    /// the offsets are taken off), `Some(false)` when the user confirmed
    /// it; `None` when the user said nothing. Either answer settles
    /// [`Caveat::SignUnknown`](crate::Caveat::SignUnknown); where zero
    /// lies stays unknown ([`Caveat::ZeroUnknown`](crate::Caveat::ZeroUnknown)).
    pub flexion_reversed: Option<bool>,
}

impl Calibration {
    /// Applies the user's "this is flexion" to a wrist method's series:
    /// negates flexion where it runs the other way, and trades "sign
    /// unknown" for "zero unknown" (the user told the sign, not the zero).
    pub fn apply_flexion_sign(&self, series: &mut AngleSeries) {
        let Some(reversed) = self.flexion_reversed else {
            return;
        };
        if reversed {
            for s in &mut series.samples {
                s.flexion_deg = -s.flexion_deg;
            }
        }
        if series.caveats.sign_unknown {
            series.caveats.sign_unknown = false;
            series.caveats.zero_unknown = true;
        }
    }
}

/// What a run takes besides the recording; the default is an uncalibrated
/// first trial with the method's own axis fit.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// The guided calibrations' offsets and the user's word on the sign.
    pub calibration: Calibration,
    /// What earlier trials of the same units showed of their errors
    /// ([hand, forearm], [`wrist::unit_evidence`]); the thesis method has
    /// no use for it.
    pub history: [UnitEvidence; 2],
    /// The axis fit of the offline wrist methods, in place of the
    /// method's own (`best`: from the nominal mounting; `best-any-mounting`:
    /// from every direction). `None` keeps the method's.
    pub axes: Option<AxisSearch>,
}

/// A joint-angle method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The thesis's chapter 5 algorithm, faithfully.
    Thesis,
    /// The project's most accurate method: [`crate::wrist`], offline form.
    Best,
    /// The same, causal: what the live view shows.
    BestStreaming,
    /// The offline form for sensors strapped on in any orientation: the
    /// joint's axes searched from every direction.
    BestAnyMounting,
}

impl Method {
    pub const ALL: [Method; 4] = [
        Method::Thesis,
        Method::Best,
        Method::BestStreaming,
        Method::BestAnyMounting,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Method::Thesis => "thesis",
            Method::Best => "best",
            Method::BestStreaming => "best-streaming",
            Method::BestAnyMounting => "best-any-mounting",
        }
    }

    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Runs the method on a whole trial.
    pub fn run(self, input: &TwoSensorInput, options: &RunOptions) -> AngleSeries {
        let calibration = &options.calibration;
        let wrist_run = |search: AxisSearch| {
            let search = options.axes.unwrap_or(search);
            wrist::run(input, &WristParams::default(), search, &options.history).0
        };
        let mut series = match self {
            Method::Thesis => {
                let params = ThesisParams {
                    table_offset_deg: calibration.table_offset_deg,
                    placement_offset_deg: calibration.zero_offset_deg,
                    ..ThesisParams::default()
                };
                return thesis::run(input, &params);
            }
            Method::Best => wrist_run(AxisSearch::Nominal),
            Method::BestAnyMounting => wrist_run(AxisSearch::Any),
            Method::BestStreaming => {
                wrist::run_streaming(input, &WristParams::default(), &options.history)
            }
        };
        calibration.apply_flexion_sign(&mut series);
        for s in &mut series.samples {
            s.flexion_deg -= calibration.table_offset_deg + calibration.zero_offset_deg;
        }
        series
    }
}
