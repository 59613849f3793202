//! `jointlab inspect RECORDING.csv [--json]`: per-sensor stream statistics.

use crate::input::read_recording;
use anyhow::Result;
use jointlab_protocol::recording::Recording;
use jointlab_protocol::summary::sensor_stats;
use jointlab_protocol::SensorId;
use jointlab_protocol::StreamStats;
use serde_json::{json, Map, Value};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// A Recording CSV (docs/formats.md), optionally gzip-compressed.
    recording: PathBuf,
    /// One JSON object on standard output instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &Args) -> Result<()> {
    let recording = read_recording(&args.recording)?;
    let sensors = sensor_stats(&recording);
    if args.json {
        println!("{}", to_json(&sensors, &recording));
    } else {
        print!("{}", to_table(&sensors, &recording));
    }
    Ok(())
}

/// The JSON of `docs/cli.md` (plus `loss_percent`, `sample_rate_hz`, `backwards`).
fn to_json(sensors: &[(SensorId, StreamStats)], recording: &Recording) -> Value {
    let sensors: Vec<Value> = sensors
        .iter()
        .map(|(id, s)| {
            json!({
                "id": id.to_string(),
                "packets": s.packets,
                "lost": s.lost,
                "bursts": s.bursts,
                "longest_gap_ms": s.longest_gap_ms,
                "duplicates": s.duplicates,
                "rate_hz": round(s.rate_hz, 2),
                "jitter_ms": round(s.jitter_ms, 3),
                "loss_percent": round(s.loss_percent, 3),
                "sample_rate_hz": round(s.sample_rate_hz, 2),
                "backwards": s.backwards,
                "span_s": s.span_ms as f64 / 1000.0,
            })
        })
        .collect();
    let by_reason: Map<String, Value> = recording
        .malformed
        .nonzero()
        .map(|(reason, n)| (reason.key().to_owned(), json!(n)))
        .collect();
    json!({
        "sensors": sensors,
        "malformed": {"total": recording.malformed.total(), "by_reason": by_reason},
    })
}

fn to_table(sensors: &[(SensorId, StreamStats)], recording: &Recording) -> String {
    let mut out = format!(
        "{:<6} {:>9} {:>7} {:>7} {:>7} {:>10} {:>6} {:>8} {:>9} {:>8}\n",
        "sensor",
        "packets",
        "lost",
        "loss%",
        "bursts",
        "gap_ms",
        "dups",
        "rate_hz",
        "jitter_ms",
        "span_s"
    );
    for (id, s) in sensors {
        out += &format!(
            "{:<6} {:>9} {:>7} {:>7.2} {:>7} {:>10.1} {:>6} {:>8.2} {:>9.2} {:>8.1}\n",
            id.to_string(),
            s.packets,
            s.lost,
            s.loss_percent,
            s.bursts,
            s.longest_gap_ms,
            s.duplicates,
            s.rate_hz,
            s.jitter_ms,
            s.span_ms as f64 / 1000.0
        );
    }
    let total = recording.malformed.total();
    out += &format!("malformed lines: {total}");
    if total > 0 {
        // The most frequent reason first: what is mainly wrong.
        let reasons: Vec<String> = recording
            .malformed
            .by_count()
            .into_iter()
            .map(|(r, n)| format!("{} {n}", r.key()))
            .collect();
        out += &format!(" ({})", reasons.join(", "));
        if let Some((reason, line)) = recording.main_problem() {
            out += &format!("; mostly {reason}");
            if let Some(line) = line {
                out += &format!(", first at line {line}");
            }
        }
    }
    out.push('\n');
    out
}

fn round(value: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    (value * scale).round() / scale
}
