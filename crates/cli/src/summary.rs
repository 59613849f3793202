//! `jointlab summary DIR [-o OUT.csv] [--method NAME] [--jobs N] [--history]`: every
//! recording under a folder, on all cores, into one summary CSV: per trial
//! the range of motion, the repetitions, time beyond thresholds, the quality
//! flags and the method. A file that cannot be read gets a row with its error.

use crate::angles::parse_method;
use crate::history::{evidence_of_files, leave_calibrated_sensors, pooled, FoundEvidence};
use crate::input::{read_input, recordings_under};
use anyhow::{Context, Result};
use jointlab_fusion::{Method, Roles, RunOptions};
use jointlab_study::analysis::report::{ReportParams, TrialReport};
use jointlab_study::selection::Selection;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// A folder of Recording CSVs (`.csv`, `.csv.gz`), searched recursively;
    /// the simulator's `*.truth.csv` files are skipped.
    dir: PathBuf,
    /// Output CSV (standard output when absent).
    #[arg(short = 'o', long = "out")]
    out: Option<PathBuf>,
    #[arg(long, default_value = "best", value_parser = parse_method)]
    method: Method,
    /// Worker threads, 1 to 256 (default: every core).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
    jobs: Option<u16>,
    /// Time beyond this flexion is reported, deg (0 to 180).
    #[arg(long, default_value_t = 30.0, value_parser = parse_threshold, allow_hyphen_values = true)]
    flexion_threshold: f64,
    /// Time beyond this extension is reported, deg (0 to 180).
    #[arg(long, default_value_t = 30.0, value_parser = parse_threshold, allow_hyphen_values = true)]
    extension_threshold: f64,
    /// Correct each recording's sensors by what the folder's other
    /// recordings show of them (their units' history, matched by sensor id).
    #[arg(long)]
    history: bool,
}

const COLUMNS: [&str; 25] = [
    "file",
    "method",
    "duration_s",
    "selection_s",
    "hand",
    "forearm",
    "samples",
    "loss_percent",
    "max_flexion_deg",
    "max_extension_deg",
    "range_deg",
    "side",
    "max_radial_deg",
    "max_ulnar_deg",
    "deviation_range_deg",
    "deviation",
    "repetitions",
    "rep_peak_mean_deg",
    "rep_peak_sd_deg",
    "flexed_s",
    "extended_s",
    "flags",
    "flag_details",
    "error",
    "seconds",
];

/// One summary row, its cells set by column name.
struct Row(Vec<String>);

impl Row {
    fn new() -> Self {
        Self(vec![String::new(); COLUMNS.len()])
    }

    fn set(&mut self, name: &str, value: impl Into<String>) {
        self.0[column(name)] = value.into();
    }
}

/// The position of the column called `name` in [`COLUMNS`].
fn column(name: &str) -> usize {
    COLUMNS
        .iter()
        .position(|c| *c == name)
        .expect("a summary column")
}

/// One file's row; `history`: every file's evidence, this one's at `k`.
fn summarise(
    path: &Path,
    root: &Path,
    method: Method,
    params: &ReportParams,
    history: Option<(&FoundEvidence, usize)>,
) -> Vec<String> {
    let started = Instant::now();
    let name = path
        .strip_prefix(root)
        .unwrap_or(path)
        .display()
        .to_string();
    let mut row = Row::new();
    row.set("file", name);
    row.set("method", method.name());
    let result = (|| -> Result<()> {
        // The rows go straight into each sensor's series: they are not kept.
        let (recording, rows) = read_input(path)?;
        let roles = Roles::resolve_among(rows.sensor_ids(), &recording.metadata, None, None)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let stats = rows.stats();
        let (input, calibration) =
            jointlab_study::process::calibrated_input_of(rows, &recording.metadata, roles)
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        let side = jointlab_study::process::wrist_side(&recording.metadata)
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        let mut units = history.map_or_else(Default::default, |(found, k)| {
            pooled(found, [roles.hand, roles.forearm], Some(k))
        });
        leave_calibrated_sensors(&mut units, &recording, roles);
        let selection = Selection::of(&recording.metadata)
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        let options = RunOptions {
            calibration,
            history: units,
            axes: None,
        };
        let series = method.run(&input, &options);
        let series = match selection {
            Some(s) => {
                row.set("selection_s", s.value());
                s.apply(&series)
            }
            None => series,
        };
        let report = TrialReport::new(None, &input, &series, method, params);
        let (packets, lost) = stats
            .iter()
            .fold((0, 0), |(p, l), (_, s)| (p + s.packets, l + s.lost));
        let f2 = |v: f64| format!("{v:.2}");
        row.set("duration_s", f2(report.duration_s));
        row.set("hand", roles.hand.to_string());
        row.set("forearm", roles.forearm.to_string());
        row.set("samples", packets.to_string());
        row.set(
            "loss_percent",
            f2(if packets + lost == 0 {
                0.0
            } else {
                100.0 * lost as f64 / (packets + lost) as f64
            }),
        );
        row.set("side", side.map(|s| s.label()).unwrap_or_default());
        if let Some(rom) = &report.rom {
            row.set("max_flexion_deg", f2(rom.max_flexion_deg));
            row.set("max_extension_deg", f2(rom.max_extension_deg));
            row.set("range_deg", f2(rom.range_deg));
            let deviation = rom.deviation_for(side);
            if let Some(named) = deviation.named() {
                row.set("max_radial_deg", f2(named.radial_deg));
                row.set("max_ulnar_deg", f2(named.ulnar_deg));
            }
            if let Some(range) = deviation.range_deg() {
                row.set("deviation_range_deg", f2(range));
            }
            row.set("deviation", deviation.status());
        }
        row.set("repetitions", report.repetitions.len().to_string());
        if let Some(p) = report.peaks {
            row.set("rep_peak_mean_deg", f2(p.mean));
            row.set("rep_peak_sd_deg", f2(p.sd));
        }
        row.set("flexed_s", f2(report.time_beyond.flexed_s));
        row.set("extended_s", f2(report.time_beyond.extended_s));
        let mut kinds: Vec<&str> = report.flags.iter().map(|f| f.kind.label()).collect();
        kinds.dedup();
        row.set("flags", kinds.join(" "));
        row.set(
            "flag_details",
            report
                .flags
                .iter()
                .map(|f| f.text.as_str())
                .collect::<Vec<_>>()
                .join(" | "),
        );
        Ok(())
    })();
    if let Err(e) = result {
        row.set("error", format!("{e:#}"));
    }
    row.set("seconds", format!("{:.3}", started.elapsed().as_secs_f64()));
    row.0
}

pub fn run(args: &Args) -> Result<()> {
    let files = recordings_under(&args.dir)?;
    if let Some(out) = &args.out {
        crate::input::refuse_overwriting(out, &files)?;
    }
    let params = ReportParams {
        flexion_threshold_deg: args.flexion_threshold,
        extension_threshold_deg: args.extension_threshold,
        ..ReportParams::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.map_or(0, usize::from))
        .build()
        .context("cannot start the worker threads")?;
    let started = Instant::now();
    let rows: Vec<Vec<String>> = pool.install(|| {
        let found = args.history.then(|| evidence_of_files(&files));
        files
            .par_iter()
            .enumerate()
            .map(|(k, path)| {
                let history = found.as_ref().map(|f| (f, k));
                summarise(path, &args.dir, args.method, &params, history)
            })
            .collect()
    });
    let elapsed = started.elapsed().as_secs_f64();
    let out: Box<dyn std::io::Write> = match &args.out {
        Some(path) => Box::new(
            std::fs::File::create(path)
                .with_context(|| format!("{}: cannot create", path.display()))?,
        ),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(COLUMNS)?;
    for row in &rows {
        writer.write_record(row)?;
    }
    writer.flush()?;
    let error = column("error");
    let failed = rows.iter().filter(|r| !r[error].is_empty()).count();
    eprintln!(
        "jointlab: {} recordings in {elapsed:.2} s ({:.1} trials/s on {} threads){}",
        rows.len(),
        rows.len() as f64 / elapsed.max(1e-9),
        pool.current_num_threads(),
        if failed > 0 {
            format!("; {failed} could not be read (see the error column)")
        } else {
            String::new()
        }
    );
    Ok(())
}

/// A threshold in degrees: a finite number from 0 to 180.
fn parse_threshold(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && (0.0..=180.0).contains(&v) => Ok(v),
        _ => Err(format!("{text:?} is not an angle from 0 to 180 degrees")),
    }
}
