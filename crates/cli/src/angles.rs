//! `jointlab angles RECORDING.csv [--method thesis|best] [--hand ID] [--forearm ID] [-o OUT.csv] [--history DIR]`

use crate::history::{leave_calibrated_sensors, units_history};
use crate::input::read_input;
use anyhow::{Context, Result};
use jointlab_fusion::{AngleSeries, Method, Roles, RunOptions};
use jointlab_protocol::SensorId;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// A Recording CSV (docs/formats.md), optionally gzip-compressed.
    recording: PathBuf,
    /// `best` (default): the project's most accurate method; `thesis`: the thesis's chapter 5 algorithm.
    #[arg(long, default_value = "best", value_parser = parse_method)]
    method: Method,
    /// The hand sensor's id (overrides the file's `hand=`).
    #[arg(long, value_parser = parse_id)]
    hand: Option<SensorId>,
    /// The forearm sensor's id (overrides the file's `forearm=`).
    #[arg(long, value_parser = parse_id)]
    forearm: Option<SensorId>,
    /// Output CSV (standard output when absent).
    #[arg(short = 'o', long = "out")]
    out: Option<PathBuf>,
    /// Earlier recordings of the same sensors (a folder, searched
    /// recursively): the best methods correct each sensor by what all of
    /// them show of its unit's errors (matched by sensor id; the recording
    /// itself left out).
    #[arg(long, value_name = "DIR")]
    history: Option<PathBuf>,
}

pub fn parse_method(name: &str) -> Result<Method, String> {
    Method::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        format!("unknown method {name:?}; known: {}", names.join(", "))
    })
}

pub fn parse_id(text: &str) -> Result<SensorId, String> {
    SensorId::parse(text.as_bytes())
        .ok_or_else(|| format!("{text:?} is not a two-digit sensor id such as 11"))
}

pub fn run(args: &Args) -> Result<()> {
    if let Some(out) = &args.out {
        crate::input::refuse_overwriting(out, std::slice::from_ref(&args.recording))?;
    }
    // The rows go straight into each sensor's series: they are not kept.
    let (recording, rows) = read_input(&args.recording)?;
    let roles = Roles::resolve_among(
        rows.sensor_ids(),
        &recording.metadata,
        args.hand,
        args.forearm,
    )
    .map_err(|e| anyhow::anyhow!("{}: {e}", args.recording.display()))?;
    // Calibrations recorded in the file's metadata apply (the keys of docs/formats.md).
    let (input, calibration) =
        jointlab_study::process::calibrated_input_of(rows, &recording.metadata, roles)
            .map_err(|e| anyhow::anyhow!("{}: {e}", args.recording.display()))?;
    let mut history = match &args.history {
        Some(dir) => units_history(dir, [roles.hand, roles.forearm], &args.recording)?,
        None => Default::default(),
    };
    leave_calibrated_sensors(&mut history, &recording, roles);
    let options = RunOptions {
        calibration,
        history,
        axes: None,
    };
    let series = args.method.run(&input, &options);
    warn_caveats(&args.recording, &series);
    match &args.out {
        Some(path) => {
            let file = std::fs::File::create(path)
                .with_context(|| format!("{}: cannot create", path.display()))?;
            write_csv(&series, BufWriter::new(file))
                .with_context(|| format!("{}: cannot write", path.display()))
        }
        None => {
            write_csv(&series, BufWriter::new(std::io::stdout().lock())).context("standard output")
        }
    }
}

/// One warning line on standard error for a result the method could not
/// stand behind in full (the exit status stays 0: the angles are written).
/// A live form that never identified the joint wrote no angle at all, and
/// says why.
pub fn warn_caveats(path: &std::path::Path, series: &AngleSeries) {
    let never_identified =
        !series.quality.is_empty() && series.quality.iter().all(|q| q.identifying);
    let labels: Vec<&str> = never_identified
        .then_some(NEVER_IDENTIFIED)
        .into_iter()
        .chain(series.caveats.iter().map(|c| c.label()))
        .collect();
    if !labels.is_empty() {
        eprintln!("warning: {}: {}", path.display(), labels.join("; "));
    }
}

/// The warning for a live form's output with no angle anywhere.
const NEVER_IDENTIFIED: &str =
    "no angle: the joint was never identified (too little motion: flexion, then side to side)";

/// `time_s,flexion_deg,deviation_deg`, ms resolution for time, 0.1 mdeg for
/// angles (empty where not measured, or while the live form is still
/// identifying the joint); from methods that judge their samples, then
/// `rest,disturbance,gap,saturation` (0 or 1) and `confidence` (0 to 1).
pub fn write_csv(series: &AngleSeries, mut out: impl Write) -> std::io::Result<()> {
    let with_quality = series.quality.len() == series.samples.len() && !series.quality.is_empty();
    if with_quality {
        writeln!(
            out,
            "time_s,flexion_deg,deviation_deg,rest,disturbance,gap,saturation,confidence"
        )?;
    } else {
        writeln!(out, "time_s,flexion_deg,deviation_deg")?;
    }
    for (k, s) in series.samples.iter().enumerate() {
        if series.quality.get(k).is_some_and(|q| q.identifying) {
            // Still identifying the joint: no angle, as the live view shows none.
            write!(out, "{:.3},,", s.time_s)?;
        } else if series.caveats.deviation_not_measured {
            write!(out, "{:.3},{:.4},", s.time_s, s.flexion_deg)?;
        } else {
            write!(
                out,
                "{:.3},{:.4},{:.4}",
                s.time_s, s.flexion_deg, s.deviation_deg
            )?;
        }
        if with_quality {
            let q = &series.quality[k];
            write!(
                out,
                ",{},{},{},{},{:.3}",
                u8::from(q.rest),
                u8::from(q.disturbance),
                u8::from(q.gap),
                u8::from(q.saturation),
                q.confidence
            )?;
        }
        writeln!(out)?;
    }
    out.flush()
}
