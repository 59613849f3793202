//! `jointlab simulate --scenario NAME --seed N -o DIR`: writes
//! `DIR/NAME.rec.csv` (the Recording CSV) and `DIR/NAME.truth.csv`
//! (`time_s,flexion_deg,deviation_deg`); `--list` names the scenarios,
//! with their lengths.

use anyhow::{bail, Context, Result};
use jointlab_sim::{Scenario, Simulator, SCENARIOS};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// List the scenarios and exit.
    #[arg(long)]
    list: bool,
    /// The scenario to run (see --list).
    #[arg(long, required_unless_present = "list")]
    scenario: Option<String>,
    /// Seed: the same seed gives the same bytes.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Stop after this many seconds (default: the scenario's full length;
    /// more than that is refused, since a scenario does not stretch).
    #[arg(long)]
    duration: Option<f64>,
    /// Output folder (created if missing).
    #[arg(short = 'o', long = "out", default_value = ".")]
    out: PathBuf,
}

pub fn run(args: &Args) -> Result<()> {
    if args.list {
        for s in SCENARIOS {
            let length_s = Simulator::new(s, args.seed).duration_s();
            println!("{:<28} {:>6.0} s  {}", s.name, length_s, s.description);
        }
        return Ok(());
    }
    let name = args.scenario.as_deref().unwrap_or_default();
    let Some(scenario) = Scenario::by_name(name) else {
        let names: Vec<&str> = SCENARIOS.iter().map(|s| s.name).collect();
        bail!("unknown scenario {name:?}; known: {}", names.join(", "));
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("{}: cannot create", args.out.display()))?;
    let simulator = Simulator::new(scenario, args.seed);
    let length_s = simulator.duration_s();
    let end_s = match args.duration {
        None => f64::INFINITY,
        Some(d) if d.is_nan() || d <= 0.0 => bail!("--duration {d}: must be a positive number of seconds"),
        Some(d) if d > length_s + 1e-9 => bail!(
            "--duration {d}: scenario {name} lasts {length_s:.1} s and does not stretch; leave \
             --duration out for all of it, or choose a longer scenario (session-60min lasts an hour)"
        ),
        Some(d) => d,
    };
    let output = simulator.run_to(end_s);
    let recording = args.out.join(format!("{name}.rec.csv"));
    let truth = args.out.join(format!("{name}.truth.csv"));
    std::fs::write(&recording, &output.recording_csv)
        .with_context(|| format!("{}: cannot write", recording.display()))?;
    std::fs::write(&truth, &output.truth_csv)
        .with_context(|| format!("{}: cannot write", truth.display()))?;
    eprintln!("wrote {} and {}", recording.display(), truth.display());
    Ok(())
}
