//! The real recordings with each sensor strapped on another way
//! ([`jointlab_sim::turn`]): a method that works only in the mounting its
//! rig used reads these differently; one that finds the joint from the
//! data reads them as it reads the recordings themselves.

use jointlab_fusion::{AngleSeries, Method, Roles, RunOptions, TwoSensorInput};
use jointlab_protocol::recording::Recording;
use jointlab_score::{score_either_sign, TruthSample};
use jointlab_sim::turn::{turned, TURNS};

use super::accuracy::shown;

/// One line per recording, turn and method: the offset-free RMSE (sign
/// aside: a turned mounting leaves it unknown), where the live form first
/// gives an angle, and the caveats said.
pub fn print_table(trials: &[(&str, &Recording, &[TruthSample])]) -> anyhow::Result<()> {
    println!();
    println!("Turned: the real recordings as if each sensor had been strapped on four other ways (every reading's axes turned by a fixed rotation per sensor, drawn at random once; `crates/sim/src/turn.rs`). Offset-free RMSE with the sign aside, deg, and where each form first gives an angle. A method that finds the joint from the data reads these as it reads the recordings themselves.");
    println!();
    println!("| recording, each sensor turned | turn | method | RMSE offset-free (sign aside) | first angle, s | median confidence | caveats |");
    println!("| --- | ---: | --- | ---: | ---: | ---: | --- |");
    for &(name, recording, truth) in trials {
        let roles =
            Roles::resolve(recording, None, None).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
        for (k, turn) in TURNS.iter().enumerate() {
            let turned = turned(recording, [roles.hand, roles.forearm], *turn);
            let input = TwoSensorInput::from_recording(&turned, roles);
            for method in [Method::Best, Method::BestStreaming] {
                let (series, _) = shown(method.run(&input, &RunOptions::default()));
                print_line(name, k + 1, method, &series, truth);
            }
        }
    }
    Ok(())
}

/// `series`: the samples the method gave an angle for ([`shown`]).
fn print_line(
    name: &str,
    turn: usize,
    method: Method,
    series: &AngleSeries,
    truth: &[TruthSample],
) {
    let caveats: Vec<&str> = series.caveats.iter().map(|c| c.label()).collect();
    let caveats = if caveats.is_empty() {
        "-".to_owned()
    } else {
        caveats.join("; ")
    };
    let Some(first) = series.samples.first() else {
        println!(
            "| {name} | {turn} | {} | no angle | - | - | {caveats} |",
            method.name()
        );
        return;
    };
    let mut confidence: Vec<f64> = series.quality.iter().map(|q| q.confidence).collect();
    confidence.sort_by(f64::total_cmp);
    let median = confidence
        .get(confidence.len() / 2)
        .map_or("-".to_owned(), |c| format!("{c:.2}"));
    let rmse = score_either_sign(&series.samples, truth, 0.0).rmse_offset_free_deg;
    println!(
        "| {name} | {turn} | {} | {rmse:.2} | {:.1} | {median} | {caveats} |",
        method.name(),
        first.time_s
    );
}
