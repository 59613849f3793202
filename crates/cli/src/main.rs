//! `jointlab`: the native command line for researchers with many trials
//! (`contracts.md` section 4). Each subcommand is a thin adapter from files
//! to the pure crates; errors are one line on standard error, exit code 1.

mod input;
mod inspect;
mod simulate;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Wrist-angle tools for JointLab recordings.
#[derive(Parser)]
#[command(name = "jointlab", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Per-sensor stream statistics: packets, loss, bursts, duplicates, rate, jitter.
    Inspect(inspect::Args),
    /// Simulated sensors on the thesis's rigs or a moving wrist: a recording and its truth.
    Simulate(simulate::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Inspect(args) => inspect::run(&args),
        Command::Simulate(args) => simulate::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            // `{:#}` joins the context chain on one line: "file: line 3: ...".
            eprintln!("jointlab: {error:#}");
            ExitCode::FAILURE
        }
    }
}
