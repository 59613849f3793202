//! `jointlab bench accuracy`: runs every method on the simulator's replicas
//! of the thesis's chapter 6 experiments, the free-activity and misplacement
//! scenarios, and the real recordings with an encoder gold standard (when
//! the folder is present), and prints one table: method by scenario; then
//! the real recordings' timing, the same recordings with each sensor
//! turned ([`super::turned`]), and the hour-long session's drift.

use super::peers;
use super::timing::TimingTable;
use crate::input::read_recording;
use anyhow::{Context, Result};
use flate2::read::MultiGzDecoder;
use jointlab_fusion::wrist::{self, UnitEvidence, WristParams};
use jointlab_fusion::{
    AngleSample, AngleSeries, Calibration, Method, Roles, RunOptions, TwoSensorInput,
};
use jointlab_protocol::recording::Recording;
use jointlab_protocol::SensorId;
use jointlab_score::{
    either_sign, first_and_last_rmse_deg, score, score_either_sign, Scores, TruthSample,
};
use jointlab_sim::imu::ImuUnit;
use jointlab_sim::{Scenario, Simulator};
use std::io::Read;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// Seed for the simulated scenarios.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Folder of real recordings (`NAME.rec.csv.gz` with `NAME.truth.csv.gz`); skipped when absent.
    #[arg(long, default_value = "../shared/data/real")]
    real: PathBuf,
    /// Also print every plateau reading (the thesis's step tables).
    #[arg(long)]
    detail: bool,
    /// Also run the open peers (VQF, qmt) with this Python (scripts/bench.sh peers passes .venv-peers/bin/python).
    #[arg(long)]
    peers: Option<PathBuf>,
    /// The peers' harness.
    #[arg(long, default_value = "bench/peers/peers.py")]
    peers_script: PathBuf,
}

/// The scenarios scored, with the shortest still stretch that counts as a plateau (s).
const SCENARIOS: &[(&str, f64)] = &[
    ("pan-tilt-250ms", 0.1),
    ("pan-tilt-125ms", 0.08),
    ("butterfly-slow", 0.3),
    ("butterfly-fast", 0.3),
    ("steppers-synchronized", 0.3),
    ("precise", 2.0),
    ("fixed-angle-30", 5.0),
    ("fixed-angle-60", 5.0),
    ("fixed-angle-90", 5.0),
    ("free-wrist", 0.0),
    ("free-wrist-misplaced", 0.0),
    ("free-wrist-poor-moving", 0.0),
    ("free-wrist-unknown-mounting", 0.0),
    ("hinge-any-mounting", 0.0),
    ("deviation-only", 0.0),
    ("hinge-vertical", 0.0),
    ("pendulum-90hz", 0.0),
];

struct Trial {
    name: String,
    recording: Recording,
    truth: Vec<TruthSample>,
    min_plateau_s: f64,
    /// The thesis method's table calibration for these sensors, when known.
    table_offset_deg: Option<f64>,
    /// Whose sensors these are: trials of the same units are each other's
    /// history.
    units: Units,
}

/// The two units a trial was recorded with.
#[derive(Clone, Debug, PartialEq)]
enum Units {
    /// The simulator's, with their error terms (the same for every
    /// scenario of a seed and preset, as real sensors are from trial to
    /// trial).
    Simulated(Vec<(SensorId, ImuUnit)>),
    /// Real sensors, named by the `rig` and `axis` of the recording's
    /// `NAME.json`: recordings that share both were made with the same two
    /// units, their axes labelled alike (`../shared/data/real/README.md`).
    /// A recording without a `rig` is a set of its own.
    Real(String),
}

impl Trial {
    /// A recording of real sensors.
    fn is_real(&self) -> bool {
        matches!(self.units, Units::Real(_))
    }
}

/// The thesis's E_table for the simulated units of `seed`: the mean flexion
/// the thesis method reads with both sensors flat on a table (as the thesis
/// did once per sensor set before its trials).
fn simulated_table_offset(seed: u64) -> Result<f64> {
    let scenario = Scenario::by_name("table-calibration").context("table-calibration scenario")?;
    let out = Simulator::new(scenario, seed).run_to_end();
    let roles = Roles::resolve(&out.recording, None, None)
        .map_err(|e| anyhow::anyhow!("table-calibration: {e}"))?;
    let input = TwoSensorInput::from_recording(&out.recording, roles);
    let series = Method::Thesis.run(&input, &RunOptions::default());
    let n = series.samples.len().max(1) as f64;
    Ok(series.samples.iter().map(|s| s.flexion_deg).sum::<f64>() / n)
}

pub fn run(args: &Args) -> Result<()> {
    let table_offset_deg = simulated_table_offset(args.seed)?;
    eprintln!("thesis method: E_table of the simulated units = {table_offset_deg:+.2} deg (table-calibration, seed {})", args.seed);
    let mut trials = Vec::new();
    for &(name, min_plateau_s) in SCENARIOS {
        let scenario =
            Scenario::by_name(name).context("a scenario the benchmark names is missing")?;
        let simulator = Simulator::new(scenario, args.seed);
        let units = simulator.units();
        let out = simulator.run_to_end();
        let truth = truth_of(&out);
        trials.push(Trial {
            name: name.to_owned(),
            recording: out.recording,
            truth,
            min_plateau_s,
            table_offset_deg: Some(table_offset_deg),
            units: Units::Simulated(units),
        });
    }
    trials.extend(real_trials(&args.real)?);

    let inputs = trials
        .iter()
        .map(|t| {
            let roles = Roles::resolve(&t.recording, None, None)
                .map_err(|e| anyhow::anyhow!("{}: {e}", t.name))?;
            Ok(TwoSensorInput::from_recording(&t.recording, roles))
        })
        .collect::<Result<Vec<_>>>()?;
    let evidence: Vec<[UnitEvidence; 2]> = inputs
        .iter()
        .map(|i| wrist::unit_evidence(i, &WristParams::default()))
        .collect();

    let mut timing = TimingTable::default();
    println!("| scenario | method | RMSE | max | offset | RMSE offset-free | plateau mean | plateau max | plateaus | RMSE offset-free, confidence >= 0.8 | RMSE offset-free, confidence < 0.5 | median confidence |");
    println!("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    for (k, (trial, input)) in trials.iter().zip(&inputs).enumerate() {
        let input = input.clone();
        // The thesis method as published: with its table calibration. Best: none.
        let runs = [
            (
                Method::Thesis,
                Calibration {
                    table_offset_deg: trial.table_offset_deg.unwrap_or(0.0),
                    ..Calibration::default()
                },
            ),
            (Method::Best, Calibration::default()),
            (Method::BestStreaming, Calibration::default()),
            (Method::BestAnyMounting, Calibration::default()),
        ];
        for (method, calibration) in runs {
            let options = RunOptions {
                calibration,
                ..RunOptions::default()
            };
            let (series, identifying) = shown(method.run(&input, &options));
            // An unknown mounting leaves the flexion axis's sign and zero unknown.
            let sign_free = method == Method::BestAnyMounting || series.caveats.sign_unknown;
            let s = if sign_free {
                score_either_sign(&series.samples, &trial.truth, trial.min_plateau_s)
            } else {
                score(&series.samples, &trial.truth, trial.min_plateau_s)
            };
            let mut label = if sign_free {
                format!("{} (sign and offset aside)", method.name())
            } else {
                method.name().to_owned()
            };
            label.push_str(&identifying);
            print_row(&trial.name, &label, &s);
            if trial.is_real() && method != Method::Thesis {
                timing.add(
                    &trial.name,
                    &label,
                    &series.samples,
                    &trial.truth,
                    sign_free,
                );
            }
            println!("{}", by_confidence(&series, &trial.truth, sign_free));
            if args.detail {
                for p in &s.plateaus {
                    println!("|  | plateau {:.1}-{:.1} s | set {:.2} | read {:.2} | err {:+.2} | | | | |", p.start_s, p.end_s, p.set_deg, p.reading_deg, p.reading_deg - p.set_deg);
                }
            }
        }
        let history = history_of(&trials, &evidence, &trial.units, Some(k));
        if history[0].trials > 0 {
            for method in [Method::Best, Method::BestStreaming, Method::BestAnyMounting] {
                let options = RunOptions {
                    history: history.clone(),
                    ..RunOptions::default()
                };
                let (series, identifying) = shown(method.run(&input, &options));
                let sign_free = method == Method::BestAnyMounting || series.caveats.sign_unknown;
                let s = if sign_free {
                    score_either_sign(&series.samples, &trial.truth, trial.min_plateau_s)
                } else {
                    score(&series.samples, &trial.truth, trial.min_plateau_s)
                };
                let aside = if sign_free {
                    " (sign and offset aside)"
                } else {
                    ""
                };
                let others = history[0].trials;
                let label = format!(
                    "{} (units' history: {others} other trial{}){aside}{identifying}",
                    method.name(),
                    if others == 1 { "" } else { "s" }
                );
                print_row(&trial.name, &label, &s);
                println!("{}", by_confidence(&series, &trial.truth, sign_free));
            }
        }
        if let Some(python) = &args.peers {
            for peer in peers::run(python, &args.peers_script, &input)? {
                let mut label = format!("peer {}", peer.name);
                let s = if peer.sign_free {
                    label.push_str(" (sign and offset aside)");
                    score_either_sign(&peer.samples, &trial.truth, trial.min_plateau_s)
                } else {
                    score(&peer.samples, &trial.truth, trial.min_plateau_s)
                };
                print_row(&trial.name, &label, &s);
                println!("  |  |  |");
                if trial.is_real() {
                    timing.add(
                        &trial.name,
                        &label,
                        &peer.samples,
                        &trial.truth,
                        peer.sign_free,
                    );
                }
            }
        }
    }
    println!();
    println!("Units' history: each trial read with what the other trials of the same two units show of their errors (the trial itself left out). The simulator's units are those of the seed; real recordings share units where their `NAME.json` names the same `rig` and `axis` (the same sensors, their axes labelled alike){}.", shared_real_units(&trials));
    timing.print();
    let real: Vec<_> = trials
        .iter()
        .filter(|t| t.is_real())
        .map(|t| (t.name.as_str(), &t.recording, t.truth.as_slice()))
        .collect();
    if !real.is_empty() {
        super::turned::print_table(&real)?;
    }
    session_drift(args.seed, &trials, &evidence)
}

/// What the trials of `units` show of their errors, trial `except` left
/// out (leave-one-out, as a unit's earlier trials would be in use; none
/// when no other trial has those units).
fn history_of(
    trials: &[Trial],
    evidence: &[[UnitEvidence; 2]],
    units: &Units,
    except: Option<usize>,
) -> [UnitEvidence; 2] {
    let mut history: [UnitEvidence; 2] = Default::default();
    for (j, (other, their)) in trials.iter().zip(evidence).enumerate() {
        if Some(j) != except && other.units == *units {
            for (h, e) in history.iter_mut().zip(their) {
                h.merge(e);
            }
        }
    }
    history
}

/// A simulation's truth, as the scoring takes it.
fn truth_of(out: &jointlab_sim::Output) -> Vec<TruthSample> {
    out.truth
        .iter()
        .map(|t| TruthSample {
            time_s: t.time_s,
            flexion_deg: t.flexion_deg,
        })
        .collect()
}

/// The 60-minute session: each method's RMSE over the first and the last 10
/// minutes (drift would make the second larger); the best methods also with
/// the units' history (every benchmark trial of the same units).
fn session_drift(seed: u64, trials: &[Trial], evidence: &[[UnitEvidence; 2]]) -> Result<()> {
    let scenario = Scenario::by_name("session-60min").context("session-60min scenario")?;
    let simulator = Simulator::new(scenario, seed);
    let units = simulator.units();
    let out = simulator.run_to_end();
    let truth = truth_of(&out);
    let roles = Roles::resolve(&out.recording, None, None)
        .map_err(|e| anyhow::anyhow!("session-60min: {e}"))?;
    let input = TwoSensorInput::from_recording(&out.recording, roles);
    let history = history_of(trials, evidence, &Units::Simulated(units), None);
    println!();
    println!("| session-60min | method | RMSE first 10 min | RMSE last 10 min | last / first |");
    println!("| --- | --- | ---: | ---: | ---: |");
    let none: [UnitEvidence; 2] = Default::default();
    let runs = [
        (Method::Thesis, &none),
        (Method::Best, &none),
        (Method::BestStreaming, &none),
        (Method::Best, &history),
        (Method::BestStreaming, &history),
    ];
    for (method, history) in runs {
        let options = RunOptions {
            history: history.clone(),
            ..RunOptions::default()
        };
        let series = method.run(&input, &options);
        let (first, last) = first_and_last_rmse_deg(&series.samples, &truth, 600.0);
        let label = match history[0].trials {
            0 => method.name().to_owned(),
            n => format!("{} (units' history: {n} trials)", method.name()),
        };
        println!(
            "| session-60min | {label} | {first:.2} | {last:.2} | {:.2} |",
            last / first
        );
    }
    Ok(())
}

fn print_row(name: &str, method: &str, s: &Scores) {
    let plateau = |v: f64| {
        if s.plateaus.is_empty() {
            "-".to_owned()
        } else {
            format!("{v:.2}")
        }
    };
    print!(
        "| {name} | {method} | {:.2} | {:.2} | {:+.2} | {:.2} | {} | {} | {} |",
        s.rmse_deg,
        s.max_error_deg,
        s.median_offset_deg,
        s.rmse_offset_free_deg,
        plateau(s.plateau_mean_error_deg()),
        plateau(s.plateau_max_error_deg()),
        s.plateaus.len()
    );
}

/// The samples a method gives an angle for (not those of a live form still
/// identifying the joint), and, when it withheld some, a label's note of
/// how long.
pub(super) fn shown(series: AngleSeries) -> (AngleSeries, String) {
    if !series.quality.iter().any(|q| q.identifying) {
        return (series, String::new());
    }
    let withheld_s: f64 = series
        .samples
        .iter()
        .zip(&series.quality)
        .filter(|(_, q)| q.identifying)
        .map(|(s, _)| s.time_s)
        .fold(0.0, f64::max);
    let (samples, quality) = series
        .samples
        .iter()
        .zip(&series.quality)
        .filter(|(_, q)| !q.identifying)
        .map(|(s, q)| (*s, *q))
        .unzip();
    let note = format!(" (no angle while identifying, to {withheld_s:.1} s)");
    (
        AngleSeries {
            samples,
            quality,
            caveats: series.caveats,
        },
        note,
    )
}

/// The offset-free RMSE of the samples with confidence at least 0.8 and
/// under 0.5 (each with the whole series' offset and sign taken out: a
/// constant that only a pose can show is not the confidence's to
/// predict), and the median confidence: whether the confidence predicts
/// the error. Blank cells for a method that does not judge its samples.
fn by_confidence(series: &AngleSeries, truth: &[TruthSample], sign_free: bool) -> String {
    if series.quality.len() != series.samples.len() || series.quality.is_empty() {
        return "  |  |  |".to_owned();
    }
    // The sign the whole score chose, and its offset: each subset is read as the whole is.
    let (whole, sign) = if sign_free {
        either_sign(&series.samples, truth, 0.0)
    } else {
        (score(&series.samples, truth, 0.0), 1.0)
    };
    let subset = |keep: &dyn Fn(f64) -> bool| {
        let samples: Vec<AngleSample> = series
            .samples
            .iter()
            .zip(&series.quality)
            .filter(|(_, q)| keep(q.confidence))
            .map(|(s, _)| AngleSample {
                flexion_deg: sign * s.flexion_deg - whole.median_offset_deg,
                ..*s
            })
            .collect();
        if samples.is_empty() {
            "-".to_owned()
        } else {
            format!("{:.2}", score(&samples, truth, 0.0).rmse_deg)
        }
    };
    let mut confidences: Vec<f64> = series.quality.iter().map(|q| q.confidence).collect();
    confidences.sort_by(f64::total_cmp);
    format!(
        " {} | {} | {:.2} |",
        subset(&|c| c >= 0.8),
        subset(&|c| c < 0.5),
        confidences[confidences.len() / 2]
    )
}

/// Real recordings in `dir`, each with its truth; none when `dir` is absent.
fn real_trials(dir: &Path) -> Result<Vec<Trial>> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        eprintln!("note: {} not found: real recordings skipped", dir.display());
        return Ok(Vec::new());
    };
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|f| f.strip_suffix(".rec.csv.gz").map(str::to_owned))
        .collect();
    names.sort();
    let mut trials = Vec::new();
    for name in names {
        let recording = read_recording(&dir.join(format!("{name}.rec.csv.gz")))?;
        let truth_path = dir.join(format!("{name}.truth.csv.gz"));
        let mut text = String::new();
        MultiGzDecoder::new(
            std::fs::File::open(&truth_path)
                .with_context(|| format!("{}: cannot open", truth_path.display()))?,
        )
        .read_to_string(&mut text)
        .with_context(|| format!("{}: cannot read", truth_path.display()))?;
        let truth = parse_truth(&text).with_context(|| truth_path.display().to_string())?;
        let units = real_units(&dir.join(format!("{name}.json")), &name)?;
        trials.push(Trial {
            name: format!("real {name}"),
            recording,
            truth,
            min_plateau_s: 0.0,
            table_offset_deg: None,
            units,
        });
    }
    Ok(trials)
}

/// The real recordings that share their units, as `: a and b; c and d`
/// (empty when none do).
fn shared_real_units(trials: &[Trial]) -> String {
    let mut groups: Vec<(&Units, Vec<&str>)> = Vec::new();
    for t in trials.iter().filter(|t| t.is_real()) {
        let name = t.name.trim_start_matches("real ");
        match groups.iter_mut().find(|(u, _)| **u == t.units) {
            Some((_, names)) => names.push(name),
            None => groups.push((&t.units, vec![name])),
        }
    }
    let shared: Vec<String> = groups
        .into_iter()
        .filter(|(_, names)| names.len() > 1)
        .map(|(_, names)| names.join(" and "))
        .collect();
    if shared.is_empty() {
        String::new()
    } else {
        format!(": {}", shared.join("; "))
    }
}

/// The units of the real recording `name`, from its description at `path`
/// ([`Units::Real`]).
fn real_units(path: &Path, name: &str) -> Result<Units> {
    let own = || Units::Real(name.to_owned());
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(own());
    };
    let described: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
    let field = |key: &str| described.get(key).and_then(|v| v.as_str()).unwrap_or("");
    Ok(match field("rig") {
        "" => own(),
        rig => Units::Real(format!("{rig}; axis {}", field("axis"))),
    })
}

/// `time_s,flexion_deg,deviation_deg` lines after a header.
pub fn parse_truth(text: &str) -> Result<Vec<TruthSample>> {
    text.lines()
        .enumerate()
        .skip(1)
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(k, line)| {
            let mut fields = line.split(',');
            let mut next = || -> Result<f64> {
                fields
                    .next()
                    .and_then(|f| f.trim().parse().ok())
                    .with_context(|| format!("line {}: expected time_s,flexion_deg,...", k + 1))
            };
            Ok(TruthSample {
                time_s: next()?,
                flexion_deg: next()?,
            })
        })
        .collect()
}
