//! The accuracy benchmark's timing table: each real recording's output
//! against its truth shifted in time. A shift every method shares, the
//! open peers' included, is the rig's own timing (its sensors' filters,
//! the truth's clock against the sensors'), which no method can remove:
//! it says how much of a real row's error is timing.

use jointlab_fusion::AngleSample;
use jointlab_score::{
    best_time_shift, either_sign, negated, rmse_offset_free_shifted, TruthSample,
};

/// The shifts tried: up to this far either way, s ...
const MAX_SHIFT_S: f64 = 0.05;
/// ... in steps of this, s.
const STEP_S: f64 = 0.001;

/// The rows, collected as the benchmark runs the methods.
#[derive(Default)]
pub struct TimingTable {
    rows: Vec<String>,
}

impl TimingTable {
    /// A method's output on a trial (`sign_free`: scored either sign, as
    /// the main table scores it).
    pub fn add(
        &mut self,
        trial: &str,
        method: &str,
        output: &[AngleSample],
        truth: &[TruthSample],
        sign_free: bool,
    ) {
        let turned: Vec<AngleSample>;
        let output = if sign_free && either_sign(output, truth, 0.0).1 < 0.0 {
            turned = negated(output);
            &turned
        } else {
            output
        };
        let at_zero = rmse_offset_free_shifted(output, truth, 0.0);
        let row = match (at_zero, best_time_shift(output, truth, MAX_SHIFT_S, STEP_S)) {
            (Some(at_zero), Some((shift_s, rmse))) => format!(
                "| {trial} | {method} | {at_zero:.2} | {:+.0} | {rmse:.2} |",
                shift_s * 1000.0
            ),
            _ => format!("| {trial} | {method} | - | - | - |"),
        };
        self.rows.push(row);
    }

    /// The table, after a line that says how to read it; nothing without rows.
    pub fn print(&self) {
        if self.rows.is_empty() {
            return;
        }
        println!();
        println!(
            "Timing: the real recordings' outputs against the truth read later by a shift (within {:.0} ms either way, in {:.0} ms steps; truth interpolated, offset-free RMSE, deg). A negative shift: the output lags the truth. A shift all methods share is the rig's timing.",
            MAX_SHIFT_S * 1000.0,
            STEP_S * 1000.0
        );
        println!();
        println!("| recording | method | RMSE offset-free | best shift, ms | RMSE offset-free at the shift |");
        println!("| --- | --- | ---: | ---: | ---: |");
        for row in &self.rows {
            println!("{row}");
        }
    }
}
